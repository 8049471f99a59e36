//! The monad and branch laws of the DSL, and property tests for counts.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a test: a failure is a bug to see, with its message")]

use glam::Mat4;
use greeble::prelude::*;
use proptest::prelude::*;

fn instances(program: &DetailGen<()>) -> Vec<(Shape, u32, Mat4)> {
    let out = program.to_program().unwrap().evaluate(&EvalOptions::default());
    out.instances.iter_canonical().map(|p| (p.shape, p.depth, p.transform)).collect()
}

fn cube(selection: Selection, scale: f32) -> DetailGen<()> {
    detail((Shape::Cube, selection, scale))
}

#[test]
fn pure_is_a_left_and_right_identity_of_bind() {
    let f = |h: f32| detail((Shape::Cube, Selection::cylinder_loop(3, h), 0.2)).map(move |_| h * 2.0);
    assert_eq!(pure(0.25f32).bind(f), f(0.25));
    let m = pure_branch([0.1f32, 0.4]).bind(f);
    assert_eq!(m.clone().bind(pure), m);
}

#[test]
fn bind_is_associative() {
    let m = detail(Detail::root(Shape::Cylinder)).then(pure_branch([-0.5f32, 0.5]));
    let f = |h: f32| detail((Shape::Cube, Selection::cylinder_loop(4, h), 0.3)).then(pure_branch([1u32, 2]));
    let g = |n: u32| detail((Shape::Sphere, Selection::cylinder_loop(n, 0.0), 0.2));
    let left = m.clone().bind(f).bind(g);
    let right = m.bind(|h| f(h).bind(g));
    assert_eq!(left, right);
    assert_eq!(instances(&left).len(), 1 + 2 * 4 + 2 * 4 * (1 + 2), "1 + 2 spheres on each of 8 cubes");
}

#[test]
fn sequencing_is_associative() {
    let a = detail(Detail::root(Shape::Cylinder));
    let b = cube(Selection::cylinder_loop(5, 0.0), 0.3);
    let c = branch([cube(Selection::cube_faces(Axes::X), 0.5), cube(Selection::face(Face::Up), 0.4)]);
    let left = a.clone().then(b.clone()).then(c.clone());
    let right = a.then(b.then(c));
    assert_eq!(left, right);
    assert_eq!(instances(&left), instances(&right));
}

#[test]
fn done_ends_a_branch_and_branch_of_nothing_is_done() {
    let tail = cube(Selection::face(Face::Up), 0.5);
    let program = detail(Detail::root(Shape::Cube))
        .then(branch([cube(Selection::face(Face::Right), 0.5), cube(Selection::face(Face::Left), 0.5).then(done())]))
        .then(tail.clone());
    // The tail goes under the right cube only.
    let got = instances(&program);
    assert_eq!(got.len(), 4);
    assert_eq!(got.iter().filter(|g| g.1 == 2).count(), 1);
    assert_eq!(done::<()>(), branch::<()>([]));
    assert_eq!(done::<()>().then(tail.clone()), done());
    assert!(instances(&done::<()>().then(tail)).is_empty());
}

#[test]
fn branch_keeps_every_open_end_open() {
    let program = detail(Detail::root(Shape::Cube))
        .then(branch([cube(Selection::face(Face::Right), 0.5), pure(())]))
        .then(detail((Shape::Sphere, Selection::face(Face::Up), 0.3)));
    // The sphere is grafted under the right cube and, through the pure end, on the root.
    let got = instances(&program);
    let spheres: Vec<u32> = got.iter().filter(|g| g.0 == Shape::Sphere).map(|g| g.1).collect();
    assert_eq!(spheres, [2, 1]);
}

#[test]
fn values_flow_into_what_follows() {
    let program = detail(Detail::root(Shape::Cylinder))
        .then(pure_branch([2u32, 3]))
        .bind(|n| detail((Shape::Cube, Selection::cylinder_loop(n, 0.0), 0.2)));
    assert_eq!(instances(&program).len(), 1 + 2 + 3);
    assert_eq!(program.open_ends().len(), 2);
}

/// A random finite program together with its expected instance count.
#[derive(Debug, Clone)]
struct Level {
    details: Vec<(u8, u8, u32)>,
}

fn selection_of(kind: u8, n: u32) -> Selection {
    match kind % 6 {
        0 => Selection::Centre,
        1 => Selection::cube_faces(Axes::ALL),
        2 => Selection::cylinder_loop(n, 0.3),
        3 => Selection::sphere_loop(n, -0.4),
        4 => Selection::Grid { face: Face::Front, n, m: 2 },
        _ => Selection::Row { axis: Axis::Z, n },
    }
}

fn shape_of(kind: u8) -> Shape {
    Shape::PRIMITIVES[kind as usize % 3]
}

fn program_of(levels: &[Level]) -> (DetailGen<()>, usize) {
    let mut program = detail(Detail::root(Shape::Cube));
    let (mut total, mut ends) = (1usize, 1usize);
    for level in levels {
        let mut next_ends = 0;
        let gens = level.details.iter().map(|&(shape, sel, n)| {
            let selection = selection_of(sel, n);
            next_ends += selection.point_count().unwrap_or(0) as usize;
            detail((shape_of(shape), selection, 0.5))
        });
        program = program.then(branch(gens.collect::<Vec<_>>()));
        ends *= next_ends;
        total += ends;
    }
    (program, total)
}

fn levels() -> impl Strategy<Value = Vec<Level>> {
    let level = prop::collection::vec((0u8..3, 0u8..6, 0u32..5), 0..3).prop_map(|details| Level { details });
    prop::collection::vec(level, 0..4)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn count_is_the_product_of_selection_counts(levels in levels()) {
        let (program, expected) = program_of(&levels);
        let out = program.to_program().unwrap().evaluate(&EvalOptions::default());
        prop_assert_eq!(out.instances.len(), expected);
        prop_assert_eq!(out.report.instances, expected);
        prop_assert!(!out.report.truncated);
        let by_depth: usize = out.instances.count_by_depth().iter().sum();
        prop_assert_eq!(by_depth, expected);
        // The per-shape layout holds every canonical index exactly once.
        let mut seen: Vec<u32> = Shape::PRIMITIVES.iter().flat_map(|s| out.instances.batch(*s).sequence().to_vec()).collect();
        seen.sort_unstable();
        prop_assert_eq!(seen, (0..expected as u32).collect::<Vec<_>>());
    }

    #[test]
    fn sequencing_is_associative_on_random_programs(a in levels(), b in levels()) {
        let (pa, _) = program_of(&a);
        let (pb, _) = program_of(&b);
        let pb = pb.then(done::<()>());
        let tail = detail((Shape::Sphere, Selection::face(Face::Up), 0.5));
        let left = pa.clone().then(pb.clone()).then(tail.clone());
        let right = pa.then(pb.then(tail));
        prop_assert_eq!(instances(&left), instances(&right));
    }

    #[test]
    fn budget_truncates_to_a_prefix(levels in levels(), budget in 0usize..40) {
        let (program, expected) = program_of(&levels);
        let program = program.to_program().unwrap();
        let full = program.evaluate(&EvalOptions::default());
        let cut = program.evaluate(&EvalOptions { budget, ..EvalOptions::default() });
        prop_assert_eq!(cut.instances.len(), expected.min(budget));
        prop_assert_eq!(cut.report.truncated, expected > budget);
        let prefix: Vec<_> = full.instances.iter_canonical().take(budget).collect();
        prop_assert_eq!(cut.instances.iter_canonical().collect::<Vec<_>>(), prefix);
    }
}
