//! Recursion, depth and size limits, the instance budget, and bad input.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a test: a failure is a bug to see, with its message")]

use glam::Vec3;
use greeble::prelude::*;
use greeble::{ProgramBuilder, eval::DEFAULT_BUDGET};

fn tower() -> DetailGen<()> {
    detail(Detail::root(Shape::Cube))
        .then(recursive(|me| detail((Shape::Cube, Selection::face(Face::Up), 0.5)).then(me)))
}

#[test]
fn a_recursive_program_is_trimmed_by_depth() {
    let program = tower().to_program().unwrap();
    assert!(!program.is_acyclic());
    let out = program.evaluate(&EvalOptions { max_depth: 6, ..EvalOptions::default() });
    assert_eq!(out.instances.len(), 6);
    assert!(out.report.depth_limited && !out.report.truncated);
    // Each storey stands on the one below at half its scale.
    let sizes: Vec<f32> = out.instances.iter_canonical().map(|p| p.transform.x_axis.length()).collect();
    for (size, expected) in sizes.iter().zip([1.0, 0.5, 0.25, 0.125, 0.0625, 0.03125]) {
        assert!((size - expected).abs() < 1e-6, "{sizes:?}");
    }
}

#[test]
fn a_recursive_program_is_trimmed_by_minimum_size() {
    let out = tower().to_program().unwrap().evaluate(&EvalOptions { min_size: 0.1, ..EvalOptions::default() });
    // Half-extents 1, 0.5, 0.25, 0.125 stay; 0.0625 and its subtree go.
    assert_eq!(out.instances.len(), 4);
    assert_eq!(out.report.culled_by_size, 1);
    assert!(!out.report.depth_limited);
}

#[test]
fn binding_after_recursion_binds_in_every_unfolding() {
    // A chain that may stop at each storey (the pure end), with a sphere bound there.
    let chain = recursive(|me| detail((Shape::Cube, Selection::face(Face::Up), 0.5)).then(branch([me, pure(())])));
    let program =
        detail(Detail::root(Shape::Cube)).then(chain).then(detail((Shape::Sphere, Selection::face(Face::Right), 0.5)));
    let out = program.to_program().unwrap().evaluate(&EvalOptions { max_depth: 4, ..EvalOptions::default() });
    // Cubes at depths 0..3; each cube below the root carries a sphere (if depth allows).
    assert_eq!(out.instances.batch(Shape::Cube).len(), 4);
    assert_eq!(out.instances.batch(Shape::Sphere).len(), 2, "spheres at depth 2 and 3");
}

#[test]
fn an_exploding_tree_stops_at_the_budget() {
    let program = detail(Detail::root(Shape::Cube))
        .then(recursive(|me: DetailGen<()>| detail((Shape::Cube, Selection::cube_faces(Axes::ALL), 0.5)).then(me)));
    let program = program.to_program().unwrap();
    let out = program.evaluate(&EvalOptions { budget: 10_000, ..EvalOptions::default() });
    assert_eq!(out.instances.len(), 10_000);
    assert!(out.report.truncated);
    // The default budget holds with the default depth too (6^32 would never end).
    let out = program.evaluate(&EvalOptions::default());
    assert_eq!(out.instances.len(), DEFAULT_BUDGET);
    assert!(out.report.truncated);
}

#[test]
fn evaluating_into_reuses_the_output() {
    let program = tower().to_program().unwrap();
    let mut out = greeble::Instances::new();
    let options = EvalOptions { max_depth: 3, ..EvalOptions::default() };
    program.evaluate_into(&options, &mut out);
    let report = program.evaluate_into(&options, &mut out);
    assert_eq!(report.instances, 3);
    assert_eq!(out.len(), 3);
}

#[test]
fn bad_numbers_are_refused_when_building() {
    let nan = detail(Detail::new(Shape::Cube, Selection::Centre).scale(f32::NAN));
    let err = nan.to_program().unwrap_err();
    assert!(err.message.contains("scale"), "{err}");
    let inf = detail(Detail::new(Shape::Cube, Selection::cylinder_loop(3, f32::INFINITY)));
    assert!(inf.to_program().is_err());
    let zero_up = detail(Detail::new(Shape::Cube, Selection::Centre).up(Vec3::ZERO));
    assert!(zero_up.to_program().unwrap_err().message.contains("zero"));
    let huge = detail(Detail::new(Shape::Cube, Selection::Grid { face: Face::Up, n: 100_000, m: 100_000 }));
    assert!(huge.to_program().unwrap_err().message.contains("points"));
    let keep =
        detail(Detail::new(Shape::Cube, Selection::Centre).vary(Variation { keep: 1.5, ..Variation::default() }));
    assert!(keep.to_program().is_err());
    let weight = choose([(-1.0, detail((Shape::Cube, Selection::Centre, 1.0)))]);
    assert!(weight.to_program().is_err());
}

#[test]
fn a_cycle_without_a_detail_is_refused() {
    let mut builder = ProgramBuilder::new();
    let a = builder.group();
    let b = builder.group();
    builder.set_children(a, vec![b]);
    builder.set_children(b, vec![a]);
    let err = builder.finish(vec![a]).unwrap_err();
    assert!(err.message.contains("cycle"), "{err}");
    let mut builder = ProgramBuilder::new();
    let a = builder.group();
    builder.set_children(a, vec![greeble::NodeId(9)]);
    assert!(builder.finish(vec![a]).is_err(), "dangling ids are refused");
}

/// An interrupt asked now and then stops the evaluator's shortcuts (the
/// leaf loop, replayed subtrees) at the same point as the general walk: the
/// same placements made before it, whichever ask said stop.
#[test]
fn an_interrupt_stops_the_shortcuts_where_it_stops_the_general_walk() {
    let program = greeble::paper::fig2(200).to_program().unwrap();
    let total = program.evaluate(&EvalOptions::default()).instances.len();
    assert_eq!(total, 1 + 105 * 200);
    for stop_at_ask in 1..=5 {
        let placed = |min_size: f32| {
            let mut asks = 0;
            let mut out = greeble::Instances::new();
            let options = EvalOptions { min_size, ..EvalOptions::default() };
            let report = program.evaluate_into_interruptible(&options, &mut out, &mut || {
                asks += 1;
                asks == stop_at_ask
            });
            assert!(report.interrupted);
            let placements: Vec<_> = out.iter_canonical().map(|p| (p.shape, p.transform)).collect();
            (report.instances, placements)
        };
        let (shortcut, general) = (placed(0.0), placed(1e-18));
        assert!(shortcut.0 > 0 && shortcut.0 < total, "{} of {total}", shortcut.0);
        assert_eq!(shortcut, general, "stopped at ask {stop_at_ask}");
    }
}
