//! The evaluator's shortcuts place what its general walk places.
//!
//! The evaluator takes two shortcuts: the leaves of a tree go through a loop
//! of their own (known points, no children, no variation, no size cut-off),
//! and a deterministic subtree is recorded once and replayed at every
//! placement of its parent. A size cut-off too small to cull anything turns
//! both off, so the general walk must place the same bits in the same order
//! and report the same. Here programs are built node by node, as a document
//! is compiled (`ProgramBuilder`), so that every kind of node and every
//! field a shortcut could mishandle appears: groups, choices, cuts and
//! cycles; every selection, on the primitives and on a mesh, which is also
//! placed; non-default up and size; variation, materials with colour
//! variants and keyed steps. Each program runs under any seed, depth limit
//! and budget, and with an interrupt that stops it at its first or second
//! ask, so that the shortcuts' accounting of the interrupt's ticks is
//! checked as well as their placements.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a test: a failure is a bug to see, with its message")]

use std::sync::Arc;

use glam::{Vec3, vec3};
use greeble::prelude::*;
use greeble::{
    Alternative, EvalReport, Evaluation, Facing, Instances, Material, MeshAsset, MeshId, MeshSource, NodeId, Program,
    ProgramBuilder,
};
use proptest::prelude::*;

/// Placements of one evaluation are capped at this many to find a
/// program's size, so that cases stay quick while still passing the
/// interrupt's ask (every 4096 points) several times.
const SIZE_CAP: usize = 20_000;

const MESH: Shape = Shape::Mesh(MeshId(0));

/// One node of a generated program.
#[derive(Clone, Debug)]
struct NodeSpec {
    /// A detail (most often), a group, a choice or a cut.
    kind: u8,
    shape: u8,
    selection: u8,
    n: u32,
    up: u8,
    size: u8,
    /// Plain, varied, coloured with colour variants, coloured, or keyed.
    twist: u8,
    /// Children (or a choice's alternatives) as offsets after this node,
    /// wrapping around: a wrapped offset refers back, making a cycle.
    children: Vec<u8>,
}

fn node_spec() -> impl Strategy<Value = NodeSpec> {
    (0u8..10, 0u8..4, 0u8..15, 0u32..6, 0u8..5, 0u8..3, 0u8..10, prop::collection::vec(0u8..8, 0..3)).prop_map(
        |(kind, shape, selection, n, up, size, twist, children)| NodeSpec {
            kind,
            shape,
            selection,
            n,
            up,
            size,
            twist,
            children,
        },
    )
}

/// A wedge off the origin and not unit-sized (a box whose top is narrower
/// and shifted), so that fitting it to the unit frame matters: 8 corners,
/// 12 triangles, faces that are not axis-aligned.
fn hull() -> Arc<MeshAsset> {
    let positions = [
        [-2.0, 0.0, -1.0],
        [2.0, 0.0, -1.0],
        [2.0, 0.0, 1.0],
        [-2.0, 0.0, 1.0],
        [-0.5, 1.5, -0.5],
        [1.5, 1.5, -0.5],
        [1.5, 1.5, 0.5],
        [-0.5, 1.5, 0.5],
    ]
    .map(|[x, y, z]: [f32; 3]| [x + 3.0, y + 1.0, z - 2.0]);
    let quads = [[0, 1, 2, 3], [4, 7, 6, 5], [0, 4, 5, 1], [1, 5, 6, 2], [2, 6, 7, 3], [3, 7, 4, 0]];
    let indices: Vec<u32> = quads.iter().flat_map(|&[a, b, c, d]| [a, b, c, a, c, d]).collect();
    Arc::new(
        MeshAsset::new(MeshSource { positions: &positions, indices: &indices, normals: None, polygons: None }).unwrap(),
    )
}

fn selection_of(kind: u8, n: u32) -> Selection {
    let facing = |direction: Vec3, max_angle: f32| Some(Facing { direction, max_angle });
    match kind {
        0 => Selection::Centre,
        1 => Selection::face(Face::Up),
        2 => Selection::cube_faces(Axes::ALL),
        3 => Selection::cylinder_loop(n, 0.3),
        4 => Selection::sphere_loop(n, -0.4),
        5 => Selection::Grid { face: Face::Front, n, m: 3 },
        6 => Selection::Row { axis: Axis::Z, n },
        7 => Selection::scatter(n),
        8 => Selection::Scatter { n: 4 * n, spacing: 0.3, facing: facing(Vec3::Y, 1.0) },
        9 => Selection::Faces { facing: None, min_area: 0.0 },
        10 => Selection::Vertices { facing: facing(vec3(0.0, 1.0, 1.0), 1.2) },
        11 => Selection::Edges { min_angle: greeble::DEFAULT_EDGE_ANGLE, along_edge: n % 2 == 1 },
        // Many points in one selection, so that a leaf loop or a replayed
        // subtree meets the interrupt's ask in its middle.
        _ => Selection::Grid { face: Face::Up, n: 9 * n, m: 9 * n },
    }
}

fn step_of(spec: &NodeSpec) -> Step {
    let shape = [Shape::Cube, Shape::Cylinder, Shape::Sphere, MESH][spec.shape as usize];
    // Up antiparallel to a normal (-Y on an upward face) takes the half-turn.
    let up = [Vec3::X, Vec3::Y, vec3(1.0, 1.0, 0.0), Vec3::NEG_Y, vec3(0.2, -0.3, 0.9)][spec.up as usize];
    let size = [Vec3::ONE, Vec3::splat(0.5), vec3(0.5, 2.0, 1.0)][spec.size as usize];
    let detail = Detail::new(shape, selection_of(spec.selection, spec.n)).scale(vec3(0.6, 0.4, 0.5)).size(size).up(up);
    let coloured = Material { color: Some([0.8, 0.3, 0.1]), roughness: Some(0.4), ..Material::default() };
    let varied = Variation { keep: 0.7, scale_jitter: 0.2, spin_jitter: 0.5, ..Variation::default() };
    match spec.twist {
        6 => detail.vary(varied),
        7 => detail.vary(Variation { hue_jitter: 0.2, value_jitter: 0.3, ..Variation::default() }).material(coloured),
        8 => Step::from(detail).material(coloured),
        9 => Step::from(detail).keyed(0x5eed),
        _ => Step::from(detail),
    }
}

/// The program of `specs` (node 0 the root), or `None` where it is not one
/// (a cycle of groups and choices with no detail in it).
fn program_of(specs: &[NodeSpec]) -> Option<Program> {
    let mut builder = ProgramBuilder::new();
    builder.mesh(hull());
    let ids: Vec<NodeId> = specs
        .iter()
        .enumerate()
        .map(|(i, spec)| match spec.kind {
            7 => builder.choice(i as u64),
            8 => builder.cut(i as u32),
            9 => builder.group(),
            _ => builder.detail(step_of(spec), None),
        })
        .collect();
    for (i, spec) in specs.iter().enumerate() {
        let targets: Vec<NodeId> = spec.children.iter().map(|&c| ids[(i + 1 + c as usize) % specs.len()]).collect();
        match spec.kind {
            7 => {
                let weights = [1.0, 0.0, 2.5];
                let alternatives = targets
                    .iter()
                    .enumerate()
                    .map(|(j, &target)| Alternative { weight: weights[j % 3], nodes: vec![target] })
                    .collect();
                builder.set_alternatives(ids[i], alternatives);
            }
            8 => {}
            _ => builder.set_children(ids[i], targets),
        }
    }
    builder.finish(vec![ids[0]]).ok()
}

/// Evaluates with an interrupt that answers "stop" from its ask number
/// `stop_at` on (1 is the first ask), or never.
fn evaluate(program: &Program, options: &EvalOptions, stop_at: Option<u32>) -> Evaluation {
    let mut instances = Instances::new();
    let mut asks = 0;
    let mut interrupt = || {
        asks += 1;
        stop_at.is_some_and(|at| asks >= at)
    };
    let report = program.evaluate_into_interruptible(options, &mut instances, &mut interrupt);
    Evaluation { instances, report }
}

fn same_placements(a: &Instances, b: &Instances) -> Result<(), TestCaseError> {
    for shape in Shape::PRIMITIVES.into_iter().chain([MESH]) {
        let (a, b) = (a.batch(shape), b.batch(shape));
        prop_assert_eq!(a.transform_bytes(), b.transform_bytes(), "{:?}", shape);
        prop_assert_eq!(a.sequence(), b.sequence(), "{:?}", shape);
        prop_assert_eq!(a.info(), b.info(), "{:?}", shape);
    }
    Ok(())
}

proptest! {
    // A failing case shrinks for at most 30 s, so that a failure cannot hold CI.
    #![proptest_config(ProptestConfig { cases: 400, max_shrink_time: 30_000, ..ProptestConfig::default() })]

    #[test]
    fn the_shortcuts_place_what_the_general_walk_does(
        specs in prop::collection::vec(node_spec(), 1..9),
        seed in prop_oneof![Just(0u64), any::<u64>()],
        max_depth in 1u32..7,
        budget_share in prop_oneof![0.0f64..1.0, Just(1.0)],
        stop_at in prop_oneof![Just(None), (1u32..3).prop_map(Some)],
    ) {
        let program = program_of(&specs);
        prop_assume!(program.is_some(), "a cycle of groups and choices with no detail");
        let program = program.unwrap();
        let options = EvalOptions { seed, max_depth, budget: SIZE_CAP, ..EvalOptions::default() };
        // A budget anywhere in the evaluation (or at its end), so that it
        // stops inside leaf loops and replayed subtrees as often as between them.
        let size = program.evaluate(&options).instances.len();
        let options = EvalOptions { budget: (size as f64 * budget_share) as usize, ..options };
        let shortcut = evaluate(&program, &options, stop_at);
        let general = evaluate(&program, &EvalOptions { min_size: 1e-18, ..options }, stop_at);
        prop_assert_eq!(general.report.culled_by_size, 0);
        prop_assert_eq!(shortcut.report, general.report);
        same_placements(&shortcut.instances, &general.instances)?;
    }
}

/// The generator reaches what the property needs: programs that the
/// interrupt stops (in a leaf loop or a replayed subtree, as well as in the
/// general walk), that a cut and the depth limit report, and that place the
/// mesh. A check that the property above is not vacuous.
#[test]
fn the_generated_programs_reach_interrupts_cuts_and_meshes() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::deterministic();
    let specs = prop::collection::vec(node_spec(), 1..9);
    let (mut interrupted, mut cut, mut meshes, mut depth_limited) = (0, 0, 0, 0);
    for _ in 0..160 {
        let Some(program) = program_of(&specs.new_tree(&mut runner).unwrap().current()) else { continue };
        let options = EvalOptions { seed: 7, max_depth: 6, budget: SIZE_CAP, ..EvalOptions::default() };
        let out = evaluate(&program, &options, Some(2));
        let report: EvalReport = out.report;
        interrupted += usize::from(report.interrupted);
        cut += usize::from(report.cut_at.is_some());
        depth_limited += usize::from(report.depth_limited);
        meshes += usize::from(!out.instances.batch(MESH).info().is_empty());
    }
    assert!(
        interrupted >= 5 && cut >= 5 && meshes >= 20 && depth_limited >= 20,
        "{interrupted} interrupted, {cut} cut, {meshes} with the mesh, {depth_limited} depth-limited"
    );
}
