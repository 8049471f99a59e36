//! The placement formula on hand-checked cases, and the half-turn rule.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a test: a failure is a bug to see, with its message")]

use glam::{Mat4, Quat, Vec3, vec3};
use greeble::placement::rotation_between;
use greeble::prelude::*;

fn place(program: DetailGen<()>) -> Vec<(Shape, u32, Mat4)> {
    let out = program.to_program().unwrap().evaluate(&EvalOptions::default());
    out.instances.iter_canonical().map(|p| (p.shape, p.depth, p.transform)).collect()
}

fn assert_mat(got: Mat4, expected: Mat4) {
    assert!(got.abs_diff_eq(expected, 1e-6), "\n got {got}\nwant {expected}");
}

#[test]
fn a_root_on_centre_with_up_y_is_the_identity_times_its_size() {
    let got = place(detail(Detail::root(Shape::Cylinder).size(vec3(1.0, 3.0, 1.0))));
    assert_eq!(got.len(), 1);
    assert_eq!(got[0].0, Shape::Cylinder);
    assert_eq!(got[0].1, 0);
    assert_mat(got[0].2, Mat4::from_scale(vec3(1.0, 3.0, 1.0)));
}

#[test]
fn the_semantics_example_gives_one_cylinder_and_six_cubes() {
    let got =
        place(detail(Detail::root(Shape::Cylinder)).then(detail((Shape::Cube, Selection::cylinder_loop(6, 0.0), 0.2))));
    assert_eq!(got.len(), 7);
    assert!(got[1..].iter().all(|(s, d, _)| *s == Shape::Cube && *d == 1));
    // k = 0: on (1, 0, 0) facing +X, which is already `up`: no rotation.
    assert_mat(got[1].2, Mat4::from_translation(Vec3::X) * Mat4::from_scale(Vec3::splat(0.2)));
    // k = 1: a = 60 degrees; turning +X onto (cos a, 0, sin a) is -60 degrees about Y.
    let a = 60f32.to_radians();
    let expected = Mat4::from_translation(vec3(a.cos(), 0.0, a.sin()))
        * Mat4::from_rotation_y(-a)
        * Mat4::from_scale(Vec3::splat(0.2));
    assert_mat(got[2].2, expected);
}

#[test]
fn size_spreads_children_but_only_scale_is_inherited() {
    // A tall root (size y = 3), a cube on its top (scale 0.5, up X turned onto +Y),
    // and a sphere on that cube's right face (scale 0.5, size 2).
    let program = detail(Detail::root(Shape::Cylinder).size(vec3(1.0, 3.0, 1.0)))
        .then(detail(Detail::new(Shape::Cube, Selection::face(Face::Up)).scale(0.5)))
        .then(detail(Detail::new(Shape::Sphere, Selection::face(Face::Right)).scale(0.5).size(2.0)));
    let got = place(program);
    let turn = Mat4::from_rotation_z(std::f32::consts::FRAC_PI_2);
    let cube_frame = Mat4::from_translation(vec3(0.0, 3.0, 0.0)) * turn * Mat4::from_scale(Vec3::splat(0.5));
    assert_mat(got[1].2, cube_frame);
    // The cube's size is 1, so its right face is at (1, 0, 0) in its frame:
    // world (0, 3 + 0.5, 0); the sphere's frame is scaled 0.5 * 0.5, its mesh by 2 more.
    let sphere = cube_frame
        * Mat4::from_translation(Vec3::X)
        * Mat4::from_scale(Vec3::splat(0.5))
        * Mat4::from_scale(Vec3::splat(2.0));
    assert_mat(got[2].2, sphere);
    assert!(got[2].2.w_axis.truncate().abs_diff_eq(vec3(0.0, 3.5, 0.0), 1e-6));
    assert!((got[2].2.x_axis.length() - 0.5).abs() < 1e-6, "0.5 * 0.5 * 2");
}

#[test]
fn a_parent_size_moves_points_but_keeps_normals() {
    let program = detail(Detail::root(Shape::Cube).size(vec3(2.0, 1.0, 1.0))).then(detail((
        Shape::Cube,
        Selection::cylinder_loop(8, 0.0),
        0.1,
    )));
    let got = place(program);
    let a = 45f32.to_radians();
    // Location (2 cos a, 0, sin a); the rotation still faces the unscaled normal (cos a, 0, sin a).
    let expected = Mat4::from_translation(vec3(2.0 * a.cos(), 0.0, a.sin()))
        * Mat4::from_rotation_y(-a)
        * Mat4::from_scale(Vec3::splat(0.1));
    assert_mat(got[2].2, expected);
}

#[test]
fn opposite_directions_turn_half_about_the_selection_axis() {
    // face_left under up +X: half a turn about +Z.
    let got =
        place(detail(Detail::root(Shape::Cube)).then(detail(Detail::new(Shape::Cube, Selection::face(Face::Left)))));
    let expected = Mat4::from_translation(Vec3::NEG_X) * Mat4::from_rotation_z(std::f32::consts::PI);
    assert_mat(got[1].2, expected);
    assert!(got[1].2.y_axis.truncate().abs_diff_eq(Vec3::NEG_Y, 1e-6));

    // cylinder_loop point k = 1 of 2 (a = pi): half a turn about +Y, so +Z goes to -Z
    // and +Y stays: the loop's placements keep turning smoothly around it.
    let got = place(
        detail(Detail::root(Shape::Cylinder)).then(detail(Detail::new(Shape::Cube, Selection::cylinder_loop(2, 0.0)))),
    );
    let m = got[2].2;
    assert!(m.x_axis.truncate().abs_diff_eq(Vec3::NEG_X, 1e-6));
    assert!(m.y_axis.truncate().abs_diff_eq(Vec3::Y, 1e-6));
    assert!(m.z_axis.truncate().abs_diff_eq(Vec3::NEG_Z, 1e-6));

    // sphere_loop point k = 1 of 2: half a turn about +Z, so +Y goes to -Y.
    let got = place(
        detail(Detail::root(Shape::Sphere)).then(detail(Detail::new(Shape::Cube, Selection::sphere_loop(2, 0.0)))),
    );
    let m = got[2].2;
    assert!(m.x_axis.truncate().abs_diff_eq(Vec3::NEG_X, 1e-6));
    assert!(m.y_axis.truncate().abs_diff_eq(Vec3::NEG_Y, 1e-6));
    assert!(m.z_axis.truncate().abs_diff_eq(Vec3::Z, 1e-6));
}

#[test]
fn the_half_turn_rule_in_isolation() {
    let q = rotation_between(Vec3::X, Vec3::NEG_X, Vec3::Y);
    assert!(
        q.abs_diff_eq(Quat::from_rotation_y(std::f32::consts::PI), 1e-6)
            || q.abs_diff_eq(-Quat::from_rotation_y(std::f32::consts::PI), 1e-6)
    );
    // Within the 1e-6 tolerance still counts as opposite.
    let almost = vec3(-1.0, 5e-7, 0.0);
    let q = rotation_between(Vec3::X, almost, Vec3::Z);
    assert!((q * Vec3::Z).abs_diff_eq(Vec3::Z, 1e-6), "turned about Z");
    // Equal directions: the identity. Unnormalised inputs are fine.
    assert_eq!(rotation_between(vec3(2.0, 0.0, 0.0), Vec3::X, Vec3::Z), Quat::IDENTITY);
    // Greeble's extension: the selection's axis parallel to `up` cannot make a half
    // turn onto the normal, so the part of +Y perpendicular to it is used.
    let q = rotation_between(Vec3::Z, Vec3::NEG_Z, Vec3::Z);
    assert!((q * Vec3::Z).abs_diff_eq(Vec3::NEG_Z, 1e-6));
    assert!((q * Vec3::Y).abs_diff_eq(Vec3::Y, 1e-6));
    // Ordinary arcs are the shortest ones.
    let q = rotation_between(Vec3::X, Vec3::Y, Vec3::Z);
    assert!((q * Vec3::X).abs_diff_eq(Vec3::Y, 1e-6));
    assert!((q * Vec3::Z).abs_diff_eq(Vec3::Z, 1e-6));
}

#[test]
fn canonical_order_is_depth_first_and_grouping_is_per_shape() {
    // Root; two cubes on the x faces; under each cube a sphere then a cylinder.
    let program = detail(Detail::root(Shape::Cube))
        .then(detail((Shape::Cube, Selection::cube_faces(Axes::X), 0.5)))
        .then(branch([
            detail((Shape::Sphere, Selection::face(Face::Up), 0.5)),
            detail((Shape::Cylinder, Selection::face(Face::Down), 0.5)),
        ]));
    let got = place(program.clone());
    let shapes: Vec<Shape> = got.iter().map(|g| g.0).collect();
    use Shape::*;
    assert_eq!(shapes, [Cube, Cube, Sphere, Cylinder, Cube, Sphere, Cylinder]);
    let out = program.to_program().unwrap().evaluate(&EvalOptions::default());
    assert_eq!(out.instances.batch(Cube).sequence(), &[0, 1, 4]);
    assert_eq!(out.instances.batch(Sphere).sequence(), &[2, 5]);
    assert_eq!(out.instances.batch(Cylinder).sequence(), &[3, 6]);
    assert_eq!(out.instances.batch(Cube).transform_bytes().len(), 3 * 64);
    let bounds = out.instances.bounds().unwrap();
    assert_eq!(bounds.min, vec3(-1.5, -1.0, -1.0));
    assert_eq!(bounds.max, vec3(1.5, 1.0, 1.0));
}

/// Reproducible coordinates in [-2, 2] from a xorshift seeded with `state`.
fn coordinates(mut state: u32) -> impl FnMut() -> f32 {
    move || {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        state as f32 / u32::MAX as f32 * 4.0 - 2.0
    }
}

/// `RotationFrom` reuses its cross product and its up vector's length; the
/// rotations must still be glam's shortest arc, bit for bit, on ordinary
/// (non-parallel) pairs of unnormalised vectors.
#[test]
fn the_shortest_arc_is_glams_bit_for_bit() {
    let mut next = coordinates(0x9e37_79b9_u32);
    for _ in 0..10_000 {
        let (from, to) = (vec3(next(), next(), next()), vec3(next(), next(), next()));
        let (a, b) = (from / from.length(), to / to.length());
        if a.cross(b).length() <= greeble::placement::PARALLEL_EPSILON {
            continue;
        }
        let got = rotation_between(from, to, Vec3::Y);
        assert_eq!(got.to_array().map(f32::to_bits), Quat::from_rotation_arc(a, b).to_array().map(f32::to_bits));
    }
}

/// `RotationFrom::matrix_onto` (the placing loop's) is the exact shortest
/// arc to within float rounding on ordinary pairs of unnormalised vectors,
/// and `onto`'s own rotation in the cases `onto` treats apart: parallel,
/// opposite, within the tolerance of either, zero, huge and non-finite.
#[test]
fn the_rotation_matrix_is_the_shortest_arcs() {
    use greeble::placement::RotationFrom;
    let mut next = coordinates(0x2545_f491_u32);
    let mut pairs: Vec<(Vec3, Vec3)> =
        (0..20_000).map(|_| (vec3(next(), next(), next()), vec3(next(), next(), next()))).collect();
    for up in [Vec3::X, Vec3::Y, vec3(0.0, 0.0, 3.0), vec3(1.0, 2.0, -0.5)] {
        let unit = up.normalize();
        let side = unit.any_orthonormal_vector();
        for to in [
            up,
            -up * 2.0,
            unit + side * 4e-7,
            -unit + side * 4e-7,
            unit + side * 3e-4,
            -unit + side * 3e-4,
            unit + side * 2e-3,
            Vec3::ZERO,
            side * 1e30,
            Vec3::splat(f32::NAN),
            Vec3::new(f32::INFINITY, 0.0, 0.0),
        ] {
            pairs.push((up, to));
        }
        pairs.push((Vec3::ZERO, up));
    }
    for (from, to) in pairs {
        for axis in [Vec3::Y, Vec3::Z] {
            let rotation = RotationFrom::new(from, axis);
            let got = rotation.matrix_onto(to);
            let quat = glam::Mat3A::from_quat(rotation.onto(to));
            assert!(got.is_finite(), "{from} -> {to}: {got}");
            // The exact shortest arc, from f64 (where `onto` is not a special case).
            let (a, b) = (from.as_dvec3().normalize(), to.as_dvec3().normalize());
            let exact = glam::DMat3::from_quat(glam::DQuat::from_rotation_arc(a, b));
            let error = |m: glam::Mat3A| {
                (glam::DMat3::from_cols(m.x_axis.as_dvec3(), m.y_axis.as_dvec3(), m.z_axis.as_dvec3()) - exact)
                    .to_cols_array()
                    .iter()
                    .fold(0f64, |e, x| e.max(x.abs()))
            };
            if (from.length() * to.length()).is_finite() && a.cross(b).length() > 1e-6 && a.dot(b).abs() < 1.0 - 1e-6 {
                // Measured: at most 1.8e-6 off (the quaternion's path: 1e-5,
                // near opposite directions, where it cancels).
                assert!(error(got) < 3e-6, "{from} -> {to}: {got} is {:e} off", error(got));
            } else {
                assert!(got.abs_diff_eq(quat, 2e-6), "{from} -> {to}:\n got {got}\nwant {quat}");
            }
        }
    }
}
