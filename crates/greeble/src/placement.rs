//! The placement formula of `docs/semantics.md`:
//!
//! ```text
//! F_D    = F_P * T(S_P o loc) * R(D.up -> nrm) * Sc(D.scale)
//! mesh_D = F_D * Sc(D.size)
//! ```
//!
//! Everything that does not depend on the parent's frame (the part after
//! `F_P`) is the *local* transform; the evaluator computes it once per
//! (node, parent size) and multiplies it into each parent placement.

use glam::{Affine3A, Mat3A, Quat, Vec3, Vec3A};

use crate::{SurfacePoint, selection::Selection};

/// |a x b| <= PARALLEL_EPSILON |a| |b| counts as parallel (the spec's 1e-6).
pub const PARALLEL_EPSILON: f32 = 1e-6;

/// Unit directions whose dot product exceeds this are the same direction to
/// `Quat::from_rotation_arc` (and so to Greeble): no rotation.
const ONE_MINUS_EPS: f32 = 1.0 - 2.0 * f32::EPSILON;

/// The shortest-arc rotation taking direction `from` onto direction `to`.
///
/// When the two are opposite, the shortest arc is not unique and the
/// rotation is half a turn about `half_turn_axis` (the selection's own axis).
/// Where that axis is not perpendicular to `from` a half turn about it cannot
/// reach `to`; then Greeble turns about the part of the axis perpendicular to
/// `from`, or about +Y, then +X, when the axis is parallel to `from`
/// (an extension recorded in `docs/semantics.md`).
pub fn rotation_between(from: Vec3, to: Vec3, half_turn_axis: Vec3) -> Quat {
    RotationFrom::new(from, half_turn_axis).onto(to)
}

/// [`rotation_between`] from one direction onto many: a detail's up vector
/// is normalised once, not once per point (the same rotations, bit for bit).
#[derive(Clone, Copy, Debug)]
pub struct RotationFrom {
    unit: Vec3,
    length: f32,
    half_turn_axis: Vec3,
}

impl RotationFrom {
    pub fn new(from: Vec3, half_turn_axis: Vec3) -> Self {
        let length = from.length();
        Self { unit: from / length, length, half_turn_axis }
    }

    /// The rotation taking the direction onto `to`.
    #[inline]
    pub fn onto(&self, to: Vec3) -> Quat {
        let len_to = to.length();
        if self.length == 0.0 || len_to == 0.0 || !(self.length * len_to).is_finite() {
            return Quat::IDENTITY;
        }
        let (a, b) = (self.unit, to / len_to);
        let cross = a.cross(b);
        if cross.length() <= PARALLEL_EPSILON {
            if a.dot(b) >= 0.0 {
                return Quat::IDENTITY;
            }
            let axis = [self.half_turn_axis, Vec3::Y, Vec3::X]
                .into_iter()
                .map(|axis| axis - a * axis.dot(a))
                .find(|perp| perp.length() > 1e-3)
                .map_or(Vec3::Z, Vec3::normalize);
            return Quat::from_axis_angle(axis, std::f32::consts::PI);
        }
        // `Quat::from_rotation_arc(a, b)` with the cross product above reused
        // (its steps, in its order, so the result is the same).
        let dot = a.dot(b);
        if dot > ONE_MINUS_EPS {
            Quat::IDENTITY
        } else if dot < -ONE_MINUS_EPS {
            Quat::from_axis_angle(a.any_orthonormal_vector(), std::f32::consts::PI)
        } else {
            Quat::from_xyzw(cross.x, cross.y, cross.z, 1.0 + dot).normalize()
        }
    }

    /// The matrix of [`RotationFrom::onto`]: the same rotation to within
    /// float rounding (at most 2e-6 from the exact one, where the
    /// quaternion's path is up to 1e-5 off near opposite directions), for
    /// less work (one square root and two divisions, where the quaternion
    /// takes three square roots, four divisions and `Mat3A::from_quat`).
    /// This is the hot path of placing points on a mesh, whose normals all
    /// differ (a tenth off a 100k scatter, a fifth off one per face;
    /// `docs/performance.md`).
    ///
    /// With `a` the unit direction and `t` the unnormalised target,
    /// `(a x t, |t| + a . t)` is `|t|` times the half-way quaternion that
    /// `onto` normalises, so it turns the same way; its matrix is
    /// `Mat3A::from_quat`'s with the doubled products divided by its squared
    /// norm. The cases `onto` treats apart (no length, parallel, opposite)
    /// go to `onto` itself, so they stay exactly as they are.
    #[inline]
    pub fn matrix_onto(&self, to: Vec3) -> Mat3A {
        let len_to = to.length();
        let a = self.unit;
        let cross = a.cross(to);
        let dot = a.dot(to);
        let cross_squared = cross.length_squared();
        // `|t| + a . t` cancels as the two turn opposite; there it is taken
        // from `|t|^2 = (a . t)^2 + |a x t|^2` instead, without cancelling.
        // (Both computed and one selected: the sign is random over a mesh, so
        // a branch would mispredict half the time.)
        let w = std::hint::select_unpredictable(dot < 0.0, cross_squared / (len_to - dot), len_to + dot);
        let norm_squared = cross_squared + w * w;
        let ordinary = self.length != 0.0
            && (self.length * len_to).is_finite()
            && cross_squared > (PARALLEL_EPSILON * len_to) * (PARALLEL_EPSILON * len_to)
            && dot.abs() <= ONE_MINUS_EPS * len_to
            && norm_squared.is_normal();
        if !ordinary {
            return Mat3A::from_quat(self.onto(to));
        }
        let s = 2.0 / norm_squared;
        let (x2, y2, z2) = (cross.x * s, cross.y * s, cross.z * s);
        let (xx, xy, xz) = (cross.x * x2, cross.x * y2, cross.x * z2);
        let (yy, yz, zz) = (cross.y * y2, cross.y * z2, cross.z * z2);
        let (wx, wy, wz) = (w * x2, w * y2, w * z2);
        Mat3A::from_cols(
            Vec3A::new(1.0 - (yy + zz), xy + wz, xz - wy),
            Vec3A::new(xy - wz, 1.0 - (xx + zz), yz + wx),
            Vec3A::new(xz + wy, yz - wx, 1.0 - (xx + yy)),
        )
    }
}

/// `T(parent_size o loc) * R(up -> nrm) * Sc(scale)`: the placement of a
/// detail relative to its parent's frame, for each of its points under one
/// parent size.
#[derive(Clone, Copy, Debug)]
pub struct LocalTransform {
    parent_size: Vec3,
    rotation: RotationFrom,
    scale: Vec3,
}

impl LocalTransform {
    pub fn new(parent_size: Vec3, selection: &Selection, up: Vec3, scale: Vec3) -> Self {
        Self { parent_size, rotation: RotationFrom::new(up, selection.half_turn_axis()), scale }
    }

    /// The local transform at `point`.
    #[inline]
    pub fn at(&self, point: &SurfacePoint) -> Affine3A {
        let rotation = self.rotation.matrix_onto(point.normal);
        let scale = self.scale;
        Affine3A {
            matrix3: Mat3A::from_cols(rotation.x_axis * scale.x, rotation.y_axis * scale.y, rotation.z_axis * scale.z),
            translation: (self.parent_size * point.location).into(),
        }
    }
}

/// `frame * Sc(size)`, the mesh's world matrix, without a full multiply.
#[inline]
pub fn mesh_transform(frame: &Affine3A, size: Vec3A) -> Affine3A {
    let m = &frame.matrix3;
    Affine3A {
        matrix3: glam::Mat3A::from_cols(m.x_axis * size.x, m.y_axis * size.y, m.z_axis * size.z),
        translation: frame.translation,
    }
}

/// The largest half-extent of a unit primitive under `mesh`: the length of
/// its longest axis column. Used by the minimum world size cut-off.
#[inline]
pub fn world_half_extent_squared(mesh: &Affine3A) -> f32 {
    let m = &mesh.matrix3;
    m.x_axis.length_squared().max(m.y_axis.length_squared()).max(m.z_axis.length_squared())
}

/// Turns `local` about the point's normal by `angle` radians (spin jitter),
/// keeping its translation.
pub fn spin_about_normal(local: Affine3A, normal: Vec3, angle: f32) -> Affine3A {
    let spin = Affine3A::from_quat(Quat::from_axis_angle(normal.normalize_or(Vec3::Y), angle));
    Affine3A { matrix3: spin.matrix3 * local.matrix3, translation: local.translation }
}
