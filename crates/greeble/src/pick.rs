//! Picking: which instance a ray from the camera hits first, so that the
//! editor can select the node that made what the artist clicked.
//!
//! Each instance's primitive (cube of half-size 1, cylinder of radius 1 along
//! Y from -1 to 1, sphere of radius 1; see `mesh`) is intersected exactly in
//! its own frame: the ray is carried there by the inverse of the instance's
//! matrix, which also handles shear and non-uniform scale. One pass over the
//! instances, no acceleration structure: about a millisecond per 100k
//! instances, which suits a click or a hover.

use glam::{Mat4, Vec3};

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
    /// The first instance hit by the ray `origin + t * direction`, `t > 0`.
    pub fn pick(&self, origin: Vec3, direction: Vec3) -> Option<Hit> {
        let mut best: Option<Hit> = None;
        for shape in Shape::ALL {
            let batch = self.batch(shape);
            for (index, (m, info)) in batch.transforms().iter().zip(batch.info()).enumerate() {
                let Some(t) = hit_instance(shape, m, origin, direction) else { continue };
                if best.is_none_or(|b| t < b.t) {
                    best = Some(Hit { shape, index, origin: info.origin, t });
                }
            }
        }
        best
    }
}

/// Where the ray enters one instance's primitive, if it does.
fn hit_instance(shape: Shape, m: &Mat4, origin: Vec3, direction: Vec3) -> Option<f32> {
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
    }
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
            InstanceInfo { origin: 1, depth: 1 },
            0,
        );
        instances.batch_mut(Shape::Sphere).push(
            Mat4::from_translation(Vec3::new(0.0, 0.0, -10.0)),
            InstanceInfo { origin: 2, depth: 1 },
            1,
        );
        instances.batch_mut(Shape::Cylinder).push(
            Mat4::from_scale_rotation_translation(
                Vec3::new(0.5, 2.0, 0.5),
                glam::Quat::IDENTITY,
                Vec3::new(3.0, 0.0, -5.0),
            ),
            InstanceInfo { origin: 3, depth: 2 },
            2,
        );
        instances
    }

    #[test]
    fn the_nearest_instance_is_hit() {
        let s = scene();
        let hit = s.pick(Vec3::ZERO, Vec3::NEG_Z).unwrap();
        assert_eq!((hit.shape, hit.origin), (Shape::Cube, 1));
        assert!((hit.t - 4.0).abs() < 1e-5, "the cube's near face is at z = -4: {}", hit.t);
        // From behind the cube, the sphere is first.
        let hit = s.pick(Vec3::new(0.0, 0.0, -7.0), Vec3::NEG_Z).unwrap();
        assert_eq!((hit.shape, hit.origin), (Shape::Sphere, 2));
        assert!((hit.t - 2.0).abs() < 1e-5);
        // The scaled cylinder: radius 0.5 at x = 3, so x = 3.4 hits and 3.6 misses.
        assert_eq!(s.pick(Vec3::new(3.4, 1.9, 0.0), Vec3::NEG_Z).map(|h| h.origin), Some(3));
        assert_eq!(s.pick(Vec3::new(3.6, 0.0, 0.0), Vec3::NEG_Z), None);
        // From above, its cap at y = 2.
        let down = s.pick(Vec3::new(3.0, 10.0, -5.0), Vec3::NEG_Y).unwrap();
        assert!((down.t - 8.0).abs() < 1e-4, "{}", down.t);
        assert_eq!(s.pick(Vec3::ZERO, Vec3::Z), None, "nothing behind the camera");
    }
}
