//! Picking: which instance a ray from the camera hits first, so that the
//! editor can select the node that made what the artist clicked.
//!
//! Each instance's primitive (cube of half-size 1, cylinder of radius 1 along
//! Y from -1 to 1, sphere of radius 1; see `mesh`) is intersected exactly in
//! its own frame: the ray is carried there by the inverse of the instance's
//! matrix, which also handles shear and non-uniform scale. A mesh instance
//! is first tested against its unit box, then against its triangles through
//! the asset's bounding volume hierarchy (built once per asset, on the first
//! pick), so a 500k-triangle hull costs a few dozen box tests. One pass over
//! the instances: about a millisecond per 100k instances, which suits a
//! click or a hover.

use std::sync::Arc;

use glam::{Mat4, Vec3};

use crate::asset::{Bvh, MeshAsset};
use crate::instances::Instances;
use crate::shape::Shape;

/// The nearest instance a ray hits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    pub shape: Shape,
    /// The instance's index in its shape's batch.
    pub index: usize,
    /// The origin (program node) that placed it.
    pub origin: u32,
    /// Where along the ray, in units of `direction`'s length.
    pub t: f32,
}

impl Instances {
    /// The first instance hit by the ray `origin + t * direction`, `t > 0`;
    /// `meshes` is the program's mesh table (mesh instances whose mesh it
    /// lacks are not hit).
    pub fn pick(&self, origin: Vec3, direction: Vec3, meshes: &[Arc<MeshAsset>]) -> Option<Hit> {
        let mut best: Option<Hit> = None;
        for (shape, batch) in self.batches() {
            let mesh = match shape.mesh() {
                Some(id) => match meshes.get(id.0 as usize) {
                    Some(mesh) => Some(mesh.as_ref()),
                    None => continue,
                },
                None => None,
            };
            for (index, (m, info)) in batch.transforms().iter().zip(batch.info()).enumerate() {
                let Some(t) = hit_instance(shape, mesh, m, origin, direction) else { continue };
                if best.is_none_or(|b| t < b.t) {
                    best = Some(Hit { shape, index, origin: info.origin, t });
                }
            }
        }
        best
    }
}

/// Where the ray enters one instance's primitive, if it does.
fn hit_instance(shape: Shape, mesh: Option<&MeshAsset>, m: &Mat4, origin: Vec3, direction: Vec3) -> Option<f32> {
    if m.determinant().abs() < 1e-20 {
        return None;
    }
    let inverse = m.inverse();
    let (o, d) = (inverse.transform_point3(origin), inverse.transform_vector3(direction));
    // t is the same in both frames: the map is affine.
    match shape {
        Shape::Cube => slab(o, d, Vec3::ONE),
        Shape::Sphere => {
            let (a, b, c) = (d.dot(d), o.dot(d), o.dot(o) - 1.0);
            first_root(a, b, c)
        }
        Shape::Cylinder => {
            // The side (x² + z² = 1 between y = ±1), then the caps.
            let (a, b, c) = (d.x * d.x + d.z * d.z, o.x * d.x + o.z * d.z, o.x * o.x + o.z * o.z - 1.0);
            let side = first_root(a, b, c).filter(|t| (o.y + t * d.y).abs() <= 1.0);
            let caps = [-1.0f32, 1.0].into_iter().filter_map(|y| {
                let t = (y - o.y) / d.y;
                let p = o + t * d;
                (t > 0.0 && t.is_finite() && p.x * p.x + p.z * p.z <= 1.0).then_some(t)
            });
            side.into_iter().chain(caps).min_by(f32::total_cmp)
        }
        Shape::Mesh(_) => {
            // Fitted meshes lie inside the unit box: most rays miss it cheaply.
            slab(o, d, Vec3::ONE)?;
            let mesh = mesh?;
            hit_mesh(mesh, mesh.bvh(), o, d)
        }
    }
}

/// The nearest triangle of `mesh` the ray hits (both sides count: an
/// artist clicks what they see, whichever way it was wound).
fn hit_mesh(mesh: &MeshAsset, bvh: &Bvh, o: Vec3, d: Vec3) -> Option<f32> {
    let inverse = d.recip();
    let mut best = f32::INFINITY;
    let mut stack = vec![0u32];
    while let Some(index) = stack.pop() {
        let Some(node) = bvh.nodes.get(index as usize) else { continue };
        let (t0, t1) = ((node.min - o) * inverse, (node.max - o) * inverse);
        let (near, far) = (t0.min(t1).max_element().max(0.0), t0.max(t1).min_element());
        if far < near || near >= best {
            continue;
        }
        if node.count == 0 {
            stack.extend([node.start, node.start + 1]);
            continue;
        }
        let leaf = &bvh.triangles[node.start as usize..(node.start + node.count) as usize];
        for &triangle in leaf {
            if let Some(t) = hit_triangle(mesh.triangle(triangle as usize), o, d)
                && t < best
            {
                best = t;
            }
        }
    }
    best.is_finite().then_some(best)
}

/// Möller–Trumbore: where the ray crosses the triangle, if it does (t > 0).
fn hit_triangle([a, b, c]: [Vec3; 3], o: Vec3, d: Vec3) -> Option<f32> {
    let (e1, e2) = (b - a, c - a);
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-12 {
        return None;
    }
    let inv = 1.0 / det;
    let s = o - a;
    let u = s.dot(p) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = d.dot(q) * inv;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = e2.dot(q) * inv;
    (t > 0.0).then_some(t)
}

/// The smallest positive root of a t² + 2 b t + c, if any.
fn first_root(a: f32, b: f32, c: f32) -> Option<f32> {
    if a <= 0.0 {
        return None;
    }
    let disc = b * b - a * c;
    if disc < 0.0 {
        return None;
    }
    let s = disc.sqrt();
    [(-b - s) / a, (-b + s) / a].into_iter().find(|t| *t > 0.0)
}

/// Where the ray enters the box |p| <= half (or 0 from inside).
fn slab(o: Vec3, d: Vec3, half: Vec3) -> Option<f32> {
    let inv = d.recip();
    let (t0, t1) = ((-half - o) * inv, (half - o) * inv);
    let near = t0.min(t1).max_element();
    let far = t0.max(t1).min_element();
    (far >= near.max(0.0) && far > 0.0).then_some(near.max(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::instances::InstanceInfo;

    fn scene() -> Instances {
        let mut instances = Instances::new();
        instances.batch_mut(Shape::Cube).push(
            Mat4::from_translation(Vec3::new(0.0, 0.0, -5.0)),
            InstanceInfo { origin: 1, depth: 1, material: 0 },
            0,
        );
        instances.batch_mut(Shape::Sphere).push(
            Mat4::from_translation(Vec3::new(0.0, 0.0, -10.0)),
            InstanceInfo { origin: 2, depth: 1, material: 0 },
            1,
        );
        instances.batch_mut(Shape::Cylinder).push(
            Mat4::from_scale_rotation_translation(
                Vec3::new(0.5, 2.0, 0.5),
                glam::Quat::IDENTITY,
                Vec3::new(3.0, 0.0, -5.0),
            ),
            InstanceInfo { origin: 3, depth: 2, material: 0 },
            2,
        );
        instances
    }

    impl Instances {
        fn _pick(&self, origin: Vec3, direction: Vec3) -> Option<Hit> {
            self.pick(origin, direction, &[])
        }
    }

    #[test]
    fn a_mesh_instance_is_hit_on_its_triangles_not_its_box() {
        // A thin tilted plate: its box is large, its triangles are not where the box is.
        let positions = [[-1.0, -1.0, -1.0], [1.0, -1.0, -1.0], [1.0, 1.0, 1.0], [-1.0, 1.0, 1.0]];
        let indices = [0, 1, 2, 0, 2, 3];
        let plate = crate::MeshAsset::new(crate::MeshSource {
            positions: &positions,
            indices: &indices,
            normals: None,
            polygons: None,
        })
        .unwrap();
        let meshes = [Arc::new(plate)];
        let mut instances = Instances::new();
        let shape = Shape::Mesh(crate::MeshId(0));
        instances.batch_mut(shape).push(
            Mat4::from_translation(Vec3::new(0.0, 0.0, -5.0)),
            InstanceInfo { origin: 7, depth: 0, material: 0 },
            0,
        );
        // Straight down -Z through the centre: the plate (the plane y = z) is met at z = -5.
        let hit = instances.pick(Vec3::new(0.0, 0.0, 0.0), Vec3::NEG_Z, &meshes).unwrap();
        assert_eq!((hit.shape, hit.origin), (shape, 7));
        assert!((hit.t - 5.0).abs() < 1e-4, "{}", hit.t);
        // At y = 0.5 the plate is at local z = 0.5, so 0.5 nearer than the centre.
        let hit = instances.pick(Vec3::new(0.0, 0.5, 0.0), Vec3::NEG_Z, &meshes).unwrap();
        assert!((hit.t - 4.5).abs() < 1e-4, "{}", hit.t);
        // Through the box beside the plate, parallel to it: the box is hit, the plate is not.
        assert_eq!(instances.pick(Vec3::new(0.0, 0.5, -5.0), Vec3::new(0.0, 1.0, 1.0), &meshes), None);
        // Without its mesh, the instance is not hit.
        assert_eq!(instances.pick(Vec3::ZERO, Vec3::NEG_Z, &[]), None);
    }

    #[test]
    fn the_nearest_instance_is_hit() {
        let s = scene();
        let hit = s._pick(Vec3::ZERO, Vec3::NEG_Z).unwrap();
        assert_eq!((hit.shape, hit.origin), (Shape::Cube, 1));
        assert!((hit.t - 4.0).abs() < 1e-5, "the cube's near face is at z = -4: {}", hit.t);
        // From behind the cube, the sphere is first.
        let hit = s._pick(Vec3::new(0.0, 0.0, -7.0), Vec3::NEG_Z).unwrap();
        assert_eq!((hit.shape, hit.origin), (Shape::Sphere, 2));
        assert!((hit.t - 2.0).abs() < 1e-5);
        // The scaled cylinder: radius 0.5 at x = 3, so x = 3.4 hits and 3.6 misses.
        assert_eq!(s._pick(Vec3::new(3.4, 1.9, 0.0), Vec3::NEG_Z).map(|h| h.origin), Some(3));
        assert_eq!(s._pick(Vec3::new(3.6, 0.0, 0.0), Vec3::NEG_Z), None);
        // From above, its cap at y = 2.
        let down = s._pick(Vec3::new(3.0, 10.0, -5.0), Vec3::NEG_Y).unwrap();
        assert!((down.t - 8.0).abs() < 1e-4, "{}", down.t);
        assert_eq!(s._pick(Vec3::ZERO, Vec3::Z), None, "nothing behind the camera");
    }
}
