//! Triangle meshes of the primitives, in their unit frames (cube edge 2,
//! cylinder radius 1 and height 2, sphere radius 1), shared by every
//! consumer that needs geometry: the renderer's vertex buffers and the
//! exporters' meshes. Counter-clockwise winding seen from outside (glTF's
//! and wgpu's default front face), unit normals.

use std::f32::consts::{PI, TAU};

use crate::Shape;

/// An indexed triangle mesh.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    pub positions: Vec<[f32; 3]>,
    pub normals: Vec<[f32; 3]>,
    /// Three per triangle.
    pub indices: Vec<u32>,
}

/// How finely curved primitives are cut.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Tessellation {
    /// Segments around the Y axis (cylinder) or the Z-independent longitude (sphere); at least 3.
    pub segments: u32,
    /// Latitude bands of the sphere; at least 2.
    pub rings: u32,
}

impl Tessellation {
    /// For exports: smooth at any size an artist is likely to look at.
    pub const EXPORT: Tessellation = Tessellation { segments: 32, rings: 16 };

    fn clamped(self) -> Tessellation {
        Tessellation { segments: self.segments.max(3), rings: self.rings.max(2) }
    }
}

impl Mesh {
    /// The mesh of a primitive at this tessellation (the cube ignores it).
    /// A [`Shape::Mesh`] has its own mesh ([`crate::MeshAsset::mesh`]); here
    /// it gives the cube of its bounding box.
    pub fn primitive(shape: Shape, tessellation: Tessellation) -> Mesh {
        let t = tessellation.clamped();
        match shape {
            Shape::Cube | Shape::Mesh(_) => cube(),
            Shape::Cylinder => cylinder(t.segments),
            Shape::Sphere => sphere(t.segments, t.rings),
        }
    }

    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    fn vertex(&mut self, position: [f32; 3], normal: [f32; 3]) -> u32 {
        self.positions.push(position);
        self.normals.push(normal);
        (self.positions.len() - 1) as u32
    }

    fn quad(&mut self, a: u32, b: u32, c: u32, d: u32) {
        // a, b, c, d counter-clockwise seen from outside.
        self.indices.extend([a, b, c, a, c, d]);
    }
}

fn cube() -> Mesh {
    let mut mesh = Mesh::default();
    // Each face: its normal and two in-plane axes (u, v) with u x v = normal.
    let faces: [([f32; 3], [f32; 3], [f32; 3]); 6] = [
        ([1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]),
        ([-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]),
        ([0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]),
        ([0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        ([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        ([0.0, 0.0, -1.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
    ];
    for (n, u, v) in faces {
        let corner = |su: f32, sv: f32| {
            [n[0] + su * u[0] + sv * v[0], n[1] + su * u[1] + sv * v[1], n[2] + su * u[2] + sv * v[2]]
        };
        let a = mesh.vertex(corner(-1.0, -1.0), n);
        let b = mesh.vertex(corner(1.0, -1.0), n);
        let c = mesh.vertex(corner(1.0, 1.0), n);
        let d = mesh.vertex(corner(-1.0, 1.0), n);
        mesh.quad(a, b, c, d);
    }
    mesh
}

fn cylinder(segments: u32) -> Mesh {
    let mut mesh = Mesh::default();
    // Angles run so that increasing k turns from +X towards -Z (counter-clockwise seen from +Y).
    let around = |k: u32| {
        let (s, c) = (TAU * k as f32 / segments as f32).sin_cos();
        (c, -s)
    };
    let side = mesh.positions.len() as u32;
    for k in 0..=segments {
        let (x, z) = around(k % segments);
        mesh.vertex([x, -1.0, z], [x, 0.0, z]);
        mesh.vertex([x, 1.0, z], [x, 0.0, z]);
    }
    for k in 0..segments {
        let (b0, t0, b1, t1) = (side + 2 * k, side + 2 * k + 1, side + 2 * k + 2, side + 2 * k + 3);
        mesh.quad(b0, b1, t1, t0);
    }
    for (y, normal) in [(1.0f32, [0.0, 1.0, 0.0]), (-1.0, [0.0, -1.0, 0.0])] {
        let centre = mesh.vertex([0.0, y, 0.0], normal);
        let ring = mesh.positions.len() as u32;
        for k in 0..segments {
            let (x, z) = around(k);
            mesh.vertex([x, y, z], normal);
        }
        for k in 0..segments {
            let (a, b) = (ring + k, ring + (k + 1) % segments);
            if y > 0.0 { mesh.indices.extend([centre, a, b]) } else { mesh.indices.extend([centre, b, a]) }
        }
    }
    mesh
}

fn sphere(segments: u32, rings: u32) -> Mesh {
    let mut mesh = Mesh::default();
    for r in 0..=rings {
        // From the north pole (+Y) down.
        let (sin_t, cos_t) = (PI * r as f32 / rings as f32).sin_cos();
        for k in 0..=segments {
            let (s, c) = (TAU * (k % segments) as f32 / segments as f32).sin_cos();
            let p = [sin_t * c, cos_t, -sin_t * s];
            mesh.vertex(p, p);
        }
    }
    let row = segments + 1;
    for r in 0..rings {
        for k in 0..segments {
            let (a, b) = (r * row + k, r * row + k + 1);
            let (c, d) = ((r + 1) * row + k + 1, (r + 1) * row + k);
            // Skip the degenerate triangles at the poles.
            if r != 0 {
                mesh.indices.extend([a, d, b]);
            }
            if r != rings - 1 {
                mesh.indices.extend([b, d, c]);
            }
        }
    }
    mesh
}
