//! Seeded randomness: determinism, independence of unrelated subtrees, and
//! the distributions of keep, jitter, choice and scatter.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a test: a failure is a bug to see, with its message")]

use glam::{Mat4, Vec3};
use greeble::prelude::*;

fn eval(program: &DetailGen<()>, seed: u64) -> greeble::Evaluation {
    program.to_program().unwrap().evaluate(&EvalOptions { seed, ..EvalOptions::default() })
}

fn transforms(out: &greeble::Evaluation, shape: Shape) -> Vec<Mat4> {
    out.instances.batch(shape).transforms().to_vec()
}

/// A root with two subtrees: random cubes on the right, spheres on the left.
fn two_subtrees(sphere_count: u32) -> DetailGen<()> {
    let random_cubes = detail(Detail::new(Shape::Cube, Selection::scatter(40)).scale(0.1).vary(Variation {
        keep: 0.5,
        scale_jitter: 0.3,
        spin_jitter: 1.0,
        ..Variation::default()
    }));
    let spheres = detail((Shape::Sphere, Selection::cylinder_loop(sphere_count, 0.0), 0.2));
    detail(Detail::root(Shape::Cylinder)).then(branch([spheres, random_cubes]))
}

#[test]
fn the_same_seed_gives_the_same_instances_and_another_seed_others() {
    let program = two_subtrees(6);
    assert_eq!(eval(&program, 1), eval(&program, 1));
    assert_ne!(transforms(&eval(&program, 1), Shape::Cube), transforms(&eval(&program, 2), Shape::Cube));
}

#[test]
fn editing_one_subtree_does_not_reroll_another() {
    let before = eval(&two_subtrees(6), 9);
    let after = eval(&two_subtrees(11), 9);
    assert_ne!(transforms(&before, Shape::Sphere), transforms(&after, Shape::Sphere));
    assert_eq!(transforms(&before, Shape::Cube), transforms(&after, Shape::Cube));
    assert!(!transforms(&before, Shape::Cube).is_empty());
}

#[test]
fn keep_keeps_about_that_share_of_points() {
    let share = |keep: f32| {
        let program = detail(Detail::root(Shape::Cube)).then(detail(
            Detail::new(Shape::Cube, Selection::Grid { face: Face::Up, n: 100, m: 100 })
                .vary(Variation { keep, ..Variation::default() }),
        ));
        (eval(&program, 3).instances.len() - 1) as f32 / 10_000.0
    };
    assert_eq!(share(0.0), 0.0);
    assert_eq!(share(1.0), 1.0);
    assert!((share(0.3) - 0.3).abs() < 0.02, "{}", share(0.3));
    // Lowering keep only removes points: the kept set is nested.
    let kept = |keep: f32| {
        let program = detail(Detail::root(Shape::Cube)).then(detail(
            Detail::new(Shape::Cube, Selection::Row { axis: Axis::X, n: 200 })
                .vary(Variation { keep, ..Variation::default() }),
        ));
        transforms(&eval(&program, 5), Shape::Cube)
    };
    let (few, many) = (kept(0.2), kept(0.6));
    assert!(few.iter().all(|m| many.contains(m)));
}

#[test]
fn jitter_stays_within_its_range_and_keeps_the_point() {
    let jitter = Variation { keep: 1.0, scale_jitter: 0.25, spin_jitter: 0.7, ..Variation::default() };
    let program = detail(Detail::root(Shape::Cylinder))
        .then(detail(Detail::new(Shape::Cube, Selection::cylinder_loop(500, 0.0)).scale(0.1).vary(jitter)));
    let plain = detail(Detail::root(Shape::Cylinder))
        .then(detail(Detail::new(Shape::Cube, Selection::cylinder_loop(500, 0.0)).scale(0.1)));
    let (varied, plain) = (transforms(&eval(&program, 4), Shape::Cube), transforms(&eval(&plain, 4), Shape::Cube));
    let mut scales = Vec::new();
    for (v, p) in varied.iter().zip(&plain) {
        assert_eq!(v.w_axis, p.w_axis, "jitter never moves the point");
        let s = v.x_axis.length() / 0.1;
        assert!((0.75 - 1e-5..=1.25 + 1e-5).contains(&s), "{s}");
        // Spin turns about the normal, so `up` (+X) still maps onto it.
        let up = v.x_axis.truncate().normalize();
        assert!(up.abs_diff_eq(p.x_axis.truncate().normalize(), 1e-5));
        scales.push(s);
    }
    let spread = scales.iter().cloned().fold(f32::MIN, f32::max) - scales.iter().cloned().fold(f32::MAX, f32::min);
    assert!(spread > 0.4, "the factors cover the range: {spread}");
    assert!(varied.iter().zip(&plain).any(|(v, p)| !v.y_axis.abs_diff_eq(p.y_axis, 1e-3)), "spin turns");
}

#[test]
fn choice_picks_by_weight_per_placement() {
    let program = detail(Detail::root(Shape::Cylinder))
        .then(detail((Shape::Cube, Selection::cylinder_loop(3000, 0.0), 0.01)))
        .then(choose([
            (3.0, detail((Shape::Sphere, Selection::face(Face::Right), 0.5))),
            (1.0, detail((Shape::Cylinder, Selection::face(Face::Right), 0.5))),
            (0.0, detail((Shape::Cube, Selection::face(Face::Right), 0.5))),
        ]));
    let out = eval(&program, 21);
    let spheres = out.instances.batch(Shape::Sphere).len() as f32;
    let cylinders = out.instances.batch(Shape::Cylinder).len() as f32 - 1.0;
    assert_eq!(spheres + cylinders, 3000.0, "exactly one alternative per cube");
    assert_eq!(out.instances.batch(Shape::Cube).len(), 3000, "weight 0 is never picked");
    assert!((spheres / 3000.0 - 0.75).abs() < 0.03, "{spheres}");
    // All weights zero: nothing is placed.
    let nothing =
        detail(Detail::root(Shape::Cube)).then(choose([(0.0, detail((Shape::Cube, Selection::Centre, 0.5)))]));
    assert_eq!(eval(&nothing, 0).instances.len(), 1);
}

#[test]
fn scatter_differs_per_placement_but_is_seeded() {
    let program = detail(Detail::root(Shape::Cube))
        .then(detail((Shape::Sphere, Selection::cube_faces(Axes::X), 0.5)))
        .then(detail((Shape::Cube, Selection::scatter(10), 0.05)));
    let out = eval(&program, 77);
    let cubes = transforms(&out, Shape::Cube);
    assert_eq!(cubes.len(), 1 + 20);
    // Each cube sits on the surface of its sphere (radius 0.5 around x = +-1).
    for (i, m) in cubes[1..].iter().enumerate() {
        let centre = if i < 10 { Vec3::X } else { Vec3::NEG_X };
        assert!(((m.w_axis.truncate() - centre).length() - 0.5).abs() < 1e-5);
    }
    let right: Vec<Vec3> = cubes[1..11].iter().map(|m| m.w_axis.truncate() - Vec3::X).collect();
    let left: Vec<Vec3> = cubes[11..].iter().map(|m| m.w_axis.truncate() + Vec3::X).collect();
    assert_ne!(left, right, "each placement draws its own points");
    assert_eq!(out, eval(&program, 77));
}

/// Colour jitter picks one of the step's colour variants per placement,
/// seeded, and moves nothing: the placements are those without it.
#[test]
fn colour_jitter_varies_the_material_per_placement_and_places_the_same() {
    let bolts = |variation: Variation| {
        detail(Detail::root(Shape::Cylinder))
            .then(detail(
                Step::from(Detail::new(Shape::Sphere, Selection::scatter(200)).scale(0.05))
                    .material(greeble::Material { color: Some([0.8, 0.3, 0.1]), ..greeble::Material::default() })
                    .variation(variation),
            ))
            .to_program()
            .unwrap()
    };
    let plain = bolts(Variation { keep: 0.7, ..Variation::default() });
    let varied = bolts(Variation { keep: 0.7, hue_jitter: 0.05, value_jitter: 0.3, ..Variation::default() });
    assert_eq!(plain.materials().len(), 1);
    assert_eq!(varied.materials().len(), greeble::material::COLOR_VARIANTS);
    let options = EvalOptions::default();
    let (a, b) = (plain.evaluate(&options).instances, varied.evaluate(&options).instances);
    let transforms = |i: &greeble::Instances| i.iter_canonical().map(|p| p.transform).collect::<Vec<_>>();
    assert_eq!(transforms(&a), transforms(&b), "the same placements, the same points kept");
    let used: std::collections::BTreeSet<u32> = b.iter_canonical().skip(1).map(|p| p.material).collect();
    assert_eq!(used.into_iter().collect::<Vec<_>>(), (1..=8).collect::<Vec<_>>(), "every variant is used");
    assert!(a.iter_canonical().skip(1).all(|p| p.material == 1));
    assert_eq!(transforms(&b), transforms(&varied.evaluate(&options).instances), "seeded");
}
