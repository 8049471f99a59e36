//! The default colours of Greeble's shapes, shared by everything that
//! shows them (the renderer, the exporters' default materials), so that an
//! export looks like the viewport. Linear RGBA.

use crate::Shape;

/// The colour of a shape when colouring by shape.
pub const fn shape_colour(shape: Shape) -> [f32; 4] {
    match shape {
        Shape::Cube => [0.78, 0.42, 0.16, 1.0],
        Shape::Cylinder => [0.22, 0.50, 0.78, 1.0],
        Shape::Sphere => [0.85, 0.84, 0.78, 1.0],
        // Until meshes bring their own materials: muted tones, one per mesh, cycled.
        Shape::Mesh(crate::MeshId(k)) => MESH[k as usize % MESH.len()],
    }
}

/// The colours of meshes when colouring by shape: mesh k uses `MESH[k % 5]`.
pub const MESH: [[f32; 4]; 5] = [
    [0.60, 0.63, 0.66, 1.0],
    [0.72, 0.58, 0.30, 1.0],
    [0.36, 0.56, 0.48, 1.0],
    [0.62, 0.40, 0.44, 1.0],
    [0.44, 0.48, 0.70, 1.0],
];

/// The colours when colouring by depth, cycled: depth d uses `DEPTH[d % 8]`.
pub const DEPTH: [[f32; 4]; 8] = [
    [0.80, 0.80, 0.80, 1.0],
    [0.85, 0.45, 0.15, 1.0],
    [0.20, 0.55, 0.80, 1.0],
    [0.35, 0.70, 0.30, 1.0],
    [0.80, 0.25, 0.35, 1.0],
    [0.60, 0.40, 0.80, 1.0],
    [0.90, 0.75, 0.20, 1.0],
    [0.25, 0.75, 0.70, 1.0],
];

/// The colour of instances at `depth` when colouring by depth.
pub const fn depth_colour(depth: u32) -> [f32; 4] {
    DEPTH[depth as usize % DEPTH.len()]
}
