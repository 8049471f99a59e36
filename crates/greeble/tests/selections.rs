//! Every selection on every shape: point count, locations and normals, as
//! `docs/semantics.md` defines them.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a test: a failure is a bug to see, with its message")]

use glam::{Vec3, vec3};
use greeble::random::stream;
use greeble::{Axes, Axis, Face, Selection, Shape, Surface, SurfacePoint};
use std::f32::consts::{FRAC_PI_2, FRAC_PI_4};

fn points(selection: Selection, parent: Shape) -> Vec<SurfacePoint> {
    let mut out = Vec::new();
    selection.points_into(Surface::primitive(parent), &mut stream(7, 11), &mut out);
    assert_eq!(Some(out.len() as u64), selection.point_count(), "{selection:?} on {parent}");
    out
}

fn assert_close(a: Vec3, b: Vec3) {
    assert!(a.abs_diff_eq(b, 1e-6), "{a} != {b}");
}

fn assert_points(selection: Selection, expected: &[(Vec3, Vec3)]) {
    // Deterministic selections give the same points on every parent.
    for parent in Shape::PRIMITIVES {
        let got = points(selection, parent);
        assert_eq!(got.len(), expected.len(), "{selection:?} on {parent}");
        for (p, (loc, nrm)) in got.iter().zip(expected) {
            assert_close(p.location, *loc);
            assert_close(p.normal, *nrm);
        }
    }
}

#[test]
fn centre_is_the_origin_facing_up() {
    assert_points(Selection::Centre, &[(Vec3::ZERO, Vec3::Y)]);
}

#[test]
fn each_face_is_its_own_normal() {
    let expected = [
        (Face::Right, vec3(1.0, 0.0, 0.0)),
        (Face::Left, vec3(-1.0, 0.0, 0.0)),
        (Face::Up, vec3(0.0, 1.0, 0.0)),
        (Face::Down, vec3(0.0, -1.0, 0.0)),
        (Face::Front, vec3(0.0, 0.0, 1.0)),
        (Face::Back, vec3(0.0, 0.0, -1.0)),
    ];
    for (face, v) in expected {
        assert_points(Selection::face(face), &[(v, v)]);
    }
}

#[test]
fn cube_faces_go_x_y_z_plus_then_minus() {
    assert_points(Selection::cube_faces(Axes::X), &[(Vec3::X, Vec3::X), (Vec3::NEG_X, Vec3::NEG_X)]);
    let all: Vec<_> = [Vec3::X, Vec3::NEG_X, Vec3::Y, Vec3::NEG_Y, Vec3::Z, Vec3::NEG_Z].map(|v| (v, v)).into();
    assert_points(Selection::cube_faces(Axes::ALL), &all);
    // The order is x, y, z whatever order the letters were written in.
    assert_eq!(Axes::parse("zx"), Some(Axes::X | Axes::Z));
    assert_points(
        Selection::cube_faces(Axes::parse("zx").unwrap()),
        &[Vec3::X, Vec3::NEG_X, Vec3::Z, Vec3::NEG_Z].map(|v| (v, v)),
    );
    assert_eq!(Axes::parse(""), None);
    assert_eq!(Axes::parse("xx"), None);
    assert_eq!(Axes::parse("w"), None);
}

#[test]
fn cylinder_loop_has_n_distinct_points_at_height_h() {
    let got = points(Selection::cylinder_loop(4, 0.5), Shape::Cylinder);
    let expected = [
        (vec3(1.0, 0.5, 0.0), vec3(1.0, 0.0, 0.0)),
        (vec3(0.0, 0.5, 1.0), vec3(0.0, 0.0, 1.0)),
        (vec3(-1.0, 0.5, 0.0), vec3(-1.0, 0.0, 0.0)),
        (vec3(0.0, 0.5, -1.0), vec3(0.0, 0.0, -1.0)),
    ];
    for (p, (loc, nrm)) in got.iter().zip(expected) {
        assert_close(p.location, loc);
        assert_close(p.normal, nrm);
    }
    // n distinct points, not the reference's n + 1.
    let six = points(Selection::cylinder_loop(6, -1.0), Shape::Cylinder);
    assert_eq!(six.len(), 6);
    assert!(!six[5].location.abs_diff_eq(six[0].location, 1e-3));
    assert!(six.iter().all(|p| p.location.y == -1.0 && (p.normal.length() - 1.0).abs() < 1e-6));
    assert_eq!(points(Selection::cylinder_loop(0, 0.0), Shape::Cylinder).len(), 0);
}

#[test]
fn sphere_loop_runs_around_z_at_latitude_p() {
    let equator = points(Selection::sphere_loop(4, 0.0), Shape::Sphere);
    let expected = [vec3(1.0, 0.0, 0.0), vec3(0.0, 1.0, 0.0), vec3(-1.0, 0.0, 0.0), vec3(0.0, -1.0, 0.0)];
    for (p, v) in equator.iter().zip(expected) {
        assert_close(p.location, v);
        assert_close(p.normal, v);
    }
    // t = p + pi/2: p = pi/4 gives z = cos(3 pi / 4) = -sqrt(1/2).
    let ring = points(Selection::sphere_loop(8, FRAC_PI_4), Shape::Sphere);
    let h = (0.5f32).sqrt();
    assert_close(ring[0].location, vec3(h, 0.0, -h));
    assert!(ring.iter().all(|p| (p.location.z + h).abs() < 1e-6 && (p.location.length() - 1.0).abs() < 1e-6));
    // p = -pi/2 is the +Z pole (t = 0).
    let pole = points(Selection::sphere_loop(3, -FRAC_PI_2), Shape::Sphere);
    assert!(pole.iter().all(|p| p.location.abs_diff_eq(Vec3::Z, 1e-6)));
}

#[test]
fn grid_is_cell_centres_on_one_face() {
    let got = points(Selection::Grid { face: Face::Up, n: 2, m: 3 }, Shape::Cube);
    let v = [-2.0 / 3.0, 0.0, 2.0 / 3.0];
    let mut expected = Vec::new();
    for z in v {
        for x in [-0.5, 0.5] {
            expected.push(vec3(x, 1.0, z));
        }
    }
    for (p, e) in got.iter().zip(&expected) {
        assert_close(p.location, *e);
        assert_close(p.normal, Vec3::Y);
    }
    // The right face spans (z, y).
    let right = points(Selection::Grid { face: Face::Right, n: 2, m: 1 }, Shape::Cube);
    assert_close(right[0].location, vec3(1.0, 0.0, -0.5));
    assert_close(right[1].location, vec3(1.0, 0.0, 0.5));
}

#[test]
fn row_is_cell_centres_along_an_axis_facing_up() {
    let got = points(Selection::Row { axis: Axis::X, n: 4 }, Shape::Cube);
    for (p, x) in got.iter().zip([-0.75, -0.25, 0.25, 0.75]) {
        assert_close(p.location, vec3(x, 0.0, 0.0));
        assert_close(p.normal, Vec3::Y);
    }
    let one = points(Selection::Row { axis: Axis::Z, n: 1 }, Shape::Sphere);
    assert_close(one[0].location, Vec3::ZERO);
}

#[test]
fn scatter_points_lie_on_the_parent_surface() {
    let n = 2000;
    for parent in Shape::PRIMITIVES {
        let got = points(Selection::scatter(n), parent);
        for p in &got {
            let l = p.location;
            assert!((p.normal.length() - 1.0).abs() < 1e-5, "{parent}: normal {}", p.normal);
            match parent {
                Shape::Sphere => {
                    assert!((l.length() - 1.0).abs() < 1e-5);
                    assert_close(p.normal, l);
                }
                Shape::Cube => {
                    assert!((l.abs().max_element() - 1.0).abs() < 1e-6, "{l}");
                    assert!(l.abs().cmple(Vec3::splat(1.0 + 1e-6)).all());
                    assert_eq!(p.normal.dot(l), 1.0, "the normal is the face's");
                }
                Shape::Cylinder => {
                    let radial = l.x.hypot(l.z);
                    let on_side = (radial - 1.0).abs() < 1e-5 && l.y.abs() <= 1.0;
                    let on_cap = l.y.abs() == 1.0 && radial <= 1.0 + 1e-6;
                    assert!(on_side || on_cap, "{l}");
                }
                Shape::Mesh(_) => unreachable!("only primitives here"),
            }
        }
        // Uniform by area: on a cube every face gets about a sixth.
        if parent == Shape::Cube {
            for face in Face::ALL {
                let share = got.iter().filter(|p| p.normal == face.normal()).count() as f32 / n as f32;
                assert!((share - 1.0 / 6.0).abs() < 0.04, "{face:?}: {share}");
            }
        }
        if parent == Shape::Cylinder {
            let side = got.iter().filter(|p| p.normal.y == 0.0).count() as f32 / n as f32;
            assert!((side - 2.0 / 3.0).abs() < 0.04, "side share {side}");
        }
    }
    // The same stream gives the same points; another gives others.
    let a = points(Selection::scatter(5), Shape::Sphere);
    let b = points(Selection::scatter(5), Shape::Sphere);
    assert_eq!(a, b);
    let mut c = Vec::new();
    Selection::scatter(5).points_into(Surface::primitive(Shape::Sphere), &mut stream(8, 11), &mut c);
    assert_ne!(a, c);
}

#[test]
fn suitability_flags_selections_off_the_surface() {
    assert!(Selection::cylinder_loop(4, 0.3).suits(Shape::Cylinder));
    assert!(!Selection::cylinder_loop(4, 0.3).suits(Shape::Cube));
    assert!(!Selection::cylinder_loop(4, 0.3).suits(Shape::Sphere));
    assert!(Selection::cylinder_loop(4, 0.0).suits(Shape::Sphere), "the equator lies on the sphere");
    assert!(Selection::sphere_loop(8, 0.2).suits(Shape::Sphere));
    assert!(!Selection::sphere_loop(8, 0.2).suits(Shape::Cube));
    assert!(Selection::Grid { face: Face::Up, n: 3, m: 3 }.suits(Shape::Cube));
    assert!(Selection::Grid { face: Face::Up, n: 3, m: 3 }.suits(Shape::Cylinder), "(2/3, 2/3) is inside the cap");
    assert!(!Selection::Grid { face: Face::Up, n: 4, m: 4 }.suits(Shape::Cylinder), "(3/4, 3/4) is not");
    assert!(Selection::Grid { face: Face::Up, n: 2, m: 1 }.suits(Shape::Cylinder), "(0.5, 0) is inside the cap");
    assert!(!Selection::Grid { face: Face::Right, n: 2, m: 1 }.suits(Shape::Cylinder));
    for shape in Shape::PRIMITIVES {
        assert!(Selection::Centre.suits(shape));
        assert!(Selection::cube_faces(Axes::ALL).suits(shape));
        assert!(Selection::scatter(3).suits(shape));
    }
    assert_eq!(Selection::cylinder_loop(3, 0.0).half_turn_axis(), Vec3::Y);
    assert_eq!(Selection::sphere_loop(3, 0.0).half_turn_axis(), Vec3::Z);
    assert_eq!(Selection::face(Face::Left).half_turn_axis(), Vec3::Z);
}
