//! Evaluation: unfolding a [`Program`] into [`Instances`].
//!
//! The walk is the reference's depth-first one (a placement, its whole
//! subtree, then the next point), so the sequence numbers it writes are the
//! canonical order. The hot loop does one affine multiply, one column scale
//! and three pushes per instance: every part of the placement formula that
//! does not depend on the parent's frame is computed once per
//! (node, parent size) and cached for the whole evaluation.

use std::ops::ControlFlow;

use glam::{Affine3A, Mat4, Vec3, Vec3A};
use rand_core::Rng;

use crate::instances::{InstanceInfo, Instances};
use crate::placement::{local_transform, mesh_transform, spin_about_normal, world_half_extent_squared};
use crate::program::{Alternative, Node, NodeId, Program};
use crate::random::{self, mix, signed_unit, unit};
use crate::{Shape, SurfacePoint};

/// The default instance budget.
pub const DEFAULT_BUDGET: usize = 2_000_000;
/// The default maximum depth (levels of detail below the implicit root).
pub const DEFAULT_MAX_DEPTH: u32 = 32;
/// The largest `max_depth` accepted; deeper requests are clamped to it.
pub const MAX_DEPTH_LIMIT: u32 = 256;

/// How to evaluate a program.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EvalOptions {
    /// Seeds every random stream.
    pub seed: u64,
    /// Details are placed at depths `0 .. max_depth` (0 = on the implicit root).
    pub max_depth: u32,
    /// A placement whose mesh's longest half-extent in world units is below
    /// this is dropped with its whole subtree (0 disables the cut-off).
    pub min_size: f32,
    /// Evaluation stops after this many instances and reports truncation.
    pub budget: usize,
}

impl Default for EvalOptions {
    fn default() -> Self {
        EvalOptions { seed: 0, max_depth: DEFAULT_MAX_DEPTH, min_size: 0.0, budget: DEFAULT_BUDGET }
    }
}

/// What an evaluation did besides making instances.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct EvalReport {
    /// How many instances were made.
    pub instances: usize,
    /// The budget stopped the evaluation; later placements are missing.
    pub truncated: bool,
    /// Some detail was not placed because it lay at `max_depth`.
    pub depth_limited: bool,
    /// How many placements (with their subtrees) the minimum size dropped.
    pub culled_by_size: u64,
}

/// Instances together with the report of the evaluation that made them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Evaluation {
    pub instances: Instances,
    pub report: EvalReport,
}

impl Program {
    /// Evaluates into fresh instances.
    pub fn evaluate(&self, options: &EvalOptions) -> Evaluation {
        let mut instances = Instances::new();
        let report = self.evaluate_into(options, &mut instances);
        Evaluation { instances, report }
    }

    /// Evaluates into `out`, replacing its contents but reusing its
    /// allocations (an editor re-evaluating on every edit should keep one).
    pub fn evaluate_into(&self, options: &EvalOptions, out: &mut Instances) -> EvalReport {
        out.clear();
        let budget = options.budget.min(u32::MAX as usize);
        let max_depth = options.max_depth.min(MAX_DEPTH_LIMIT);
        let min_size = if options.min_size.is_finite() { options.min_size.max(0.0) } else { 0.0 };
        // Reserve once when the count is known; otherwise grow, so that a
        // recursive program trimmed by size never reserves a budget's worth.
        if min_size == 0.0
            && let Some(exact) = exact_counts(self, max_depth)
        {
            for shape in Shape::ALL {
                out.batch_mut(shape).reserve(exact[shape.index()].min(budget as f64) as usize);
            }
        }
        let mut evaluator = Evaluator {
            program: self,
            out,
            seed: options.seed,
            max_depth,
            min_size_squared: min_size * min_size,
            budget,
            cache: vec![Vec::new(); self.nodes().len()],
            cached: Vec::new(),
            scratch: Vec::new(),
            dynamic: Vec::new(),
            report: EvalReport::default(),
        };
        let root = Parent { frame: Affine3A::IDENTITY, size: Vec3::ONE, shape: Shape::Cube, depth: 0, key: 0 };
        for &id in self.roots() {
            if evaluator.place(id, &root).is_break() {
                break;
            }
        }
        let mut report = evaluator.report;
        report.instances = out.len();
        report
    }
}

/// The context a node is placed in: one placement of its parent.
struct Parent {
    /// World from the parent's frame (its carried scale included, its size not).
    frame: Affine3A,
    /// The parent's own size, which spreads the points its children stand on.
    size: Vec3,
    /// The parent's shape (the implicit root counts as a cube).
    shape: Shape,
    /// The depth of details placed on this parent.
    depth: u32,
    /// The parent placement's random key.
    key: u64,
}

/// Cached local transforms of one node for one parent size.
#[derive(Clone, Copy)]
struct CacheEntry {
    parent_size: Vec3,
    start: u32,
    len: u32,
}

/// A point's local transform and normal (the normal for spin jitter).
type Local = (Affine3A, Vec3);

/// The budget was reached.
struct Truncated;

struct Evaluator<'a> {
    program: &'a Program,
    out: &'a mut Instances,
    seed: u64,
    max_depth: u32,
    min_size_squared: f32,
    budget: usize,
    /// Per node, the parent sizes it has been placed under and their locals.
    cache: Vec<Vec<CacheEntry>>,
    cached: Vec<Local>,
    scratch: Vec<SurfacePoint>,
    /// Locals of random selections, used as a stack: each placement appends
    /// its own and removes them when its subtree is done.
    dynamic: Vec<Local>,
    report: EvalReport,
}

impl Evaluator<'_> {
    fn place(&mut self, id: NodeId, parent: &Parent) -> ControlFlow<Truncated> {
        let program = self.program;
        match program.node(id) {
            Node::Group { children } => self.place_all(children, parent),
            Node::Choice { alternatives, key } => {
                let mut rng = random::stream(self.seed, mix(parent.key, *key));
                match pick(alternatives, &mut rng) {
                    Some(alternative) => self.place_all(&alternative.nodes, parent),
                    None => ControlFlow::Continue(()),
                }
            }
            Node::Detail { step, children, origin, key } => {
                if parent.depth >= self.max_depth {
                    self.report.depth_limited = true;
                    return ControlFlow::Continue(());
                }
                let detail = &step.detail;
                let variation = &step.variation;
                let node_key = mix(parent.key, *key);
                let random_points = detail.selection.is_random();
                let (start, len) = if random_points {
                    self.random_locals(id, parent, node_key)
                } else {
                    self.cached_locals(id, parent.size)
                };
                let size = Vec3A::from(detail.size);
                let shape = detail.shape;
                let info = InstanceInfo { origin: *origin, depth: parent.depth };
                let varies = !variation.is_none();
                let mut flow = ControlFlow::Continue(());
                for k in 0..len {
                    let (mut local, normal) =
                        if random_points { self.dynamic[start + k] } else { self.cached[start + k] };
                    // The key is only needed for variation rolls and for the children's streams.
                    let point_key = if varies || !children.is_empty() { mix(node_key, k as u64) } else { 0 };
                    if varies {
                        let mut rng = random::stream(self.seed, point_key);
                        // Always draw all three so that one setting never shifts another's rolls.
                        let (keep_roll, scale_roll, spin_roll) =
                            (unit(&mut rng), signed_unit(&mut rng), signed_unit(&mut rng));
                        if keep_roll >= variation.keep {
                            continue;
                        }
                        if variation.scale_jitter != 0.0 {
                            local.matrix3 *= 1.0 + variation.scale_jitter * scale_roll;
                        }
                        if variation.spin_jitter != 0.0 {
                            local = spin_about_normal(local, normal, variation.spin_jitter * spin_roll);
                        }
                    }
                    let frame = parent.frame * local;
                    let mesh = mesh_transform(&frame, size);
                    if self.min_size_squared > 0.0 && world_half_extent_squared(&mesh) < self.min_size_squared {
                        self.report.culled_by_size += 1;
                        continue;
                    }
                    let sequence = self.out.len();
                    if sequence >= self.budget {
                        self.report.truncated = true;
                        flow = ControlFlow::Break(Truncated);
                        break;
                    }
                    self.out.batch_mut(shape).push(Mat4::from(mesh), info, sequence as u32);
                    if !children.is_empty() {
                        let here = Parent { frame, size: detail.size, shape, depth: parent.depth + 1, key: point_key };
                        if self.place_all(children, &here).is_break() {
                            flow = ControlFlow::Break(Truncated);
                            break;
                        }
                    }
                }
                if random_points {
                    self.dynamic.truncate(start);
                }
                flow
            }
        }
    }

    fn place_all(&mut self, nodes: &[NodeId], parent: &Parent) -> ControlFlow<Truncated> {
        for &child in nodes {
            self.place(child, parent)?;
        }
        ControlFlow::Continue(())
    }

    /// The locals of a deterministic selection under a parent of this size,
    /// computed on first use.
    fn cached_locals(&mut self, id: NodeId, parent_size: Vec3) -> (usize, usize) {
        let entries = &mut self.cache[id.index()];
        if let Some(e) = entries.iter().find(|e| e.parent_size == parent_size) {
            return (e.start as usize, e.len as usize);
        }
        let Node::Detail { step, .. } = self.program.node(id) else { unreachable!("locals of a detail node") };
        let detail = &step.detail;
        let start = self.cached.len();
        self.scratch.clear();
        // Deterministic selections never draw from the stream.
        detail.selection.points_into(Shape::Cube, &mut random::stream(0, 0), &mut self.scratch);
        self.cached.extend(
            self.scratch
                .iter()
                .map(|p| (local_transform(p, parent_size, &detail.selection, detail.up, detail.scale), p.normal)),
        );
        let len = self.cached.len() - start;
        entries.push(CacheEntry { parent_size, start: start as u32, len: len as u32 });
        (start, len)
    }

    /// The locals of a random selection for this one parent placement.
    fn random_locals(&mut self, id: NodeId, parent: &Parent, node_key: u64) -> (usize, usize) {
        let Node::Detail { step, .. } = self.program.node(id) else { unreachable!("locals of a detail node") };
        let detail = &step.detail;
        let mut rng = random::stream(self.seed, mix(node_key, u64::MAX));
        self.scratch.clear();
        detail.selection.points_into(parent.shape, &mut rng, &mut self.scratch);
        let start = self.dynamic.len();
        self.dynamic.extend(
            self.scratch
                .iter()
                .map(|p| (local_transform(p, parent.size, &detail.selection, detail.up, detail.scale), p.normal)),
        );
        (start, self.dynamic.len() - start)
    }
}

/// Picks an alternative with probability proportional to its weight.
fn pick<'a>(alternatives: &'a [Alternative], rng: &mut impl Rng) -> Option<&'a Alternative> {
    let total: f32 = alternatives.iter().map(|a| a.weight).sum();
    if total <= 0.0 {
        return None;
    }
    let mut roll = unit(rng) * total;
    for alternative in alternatives {
        if roll < alternative.weight {
            return Some(alternative);
        }
        roll -= alternative.weight;
    }
    // Rounding can leave the roll just past the last positive weight.
    alternatives.iter().rev().find(|a| a.weight > 0.0)
}

/// The exact per-shape instance counts (before the budget), when they can be
/// known without evaluating: no choice and no random keep (the caller also
/// requires that the size cut-off is off). Used to reserve the output once.
fn exact_counts(program: &Program, max_depth: u32) -> Option<[f64; Shape::COUNT]> {
    use std::collections::HashMap;
    fn count(
        program: &Program,
        id: NodeId,
        depth: u32,
        max_depth: u32,
        memo: &mut HashMap<(NodeId, u32), Option<[f64; Shape::COUNT]>>,
    ) -> Option<[f64; Shape::COUNT]> {
        if let Some(known) = memo.get(&(id, depth)) {
            return *known;
        }
        let sum = |lists: &[NodeId], depth: u32, memo: &mut HashMap<_, _>| {
            let mut total = [0.0; Shape::COUNT];
            for &c in lists {
                let sub = count(program, c, depth, max_depth, memo)?;
                total.iter_mut().zip(sub).for_each(|(t, s)| *t += s);
            }
            Some(total)
        };
        let result = match program.node(id) {
            Node::Choice { .. } => None,
            Node::Group { children } => sum(children, depth, memo),
            Node::Detail { .. } if depth >= max_depth => Some([0.0; Shape::COUNT]),
            Node::Detail { step, children, .. } => {
                if step.variation.keep < 1.0 {
                    None
                } else {
                    let points = step.detail.selection.point_count() as f64;
                    sum(children, depth + 1, memo).map(|mut below| {
                        below[step.detail.shape.index()] += 1.0;
                        below.map(|c| c * points)
                    })
                }
            }
        };
        memo.insert((id, depth), result);
        result
    }
    let mut memo = HashMap::new();
    let mut total = [0.0; Shape::COUNT];
    for &root in program.roots() {
        let sub = count(program, root, 0, max_depth, &mut memo)?;
        total.iter_mut().zip(sub).for_each(|(t, s)| *t += s);
    }
    Some(total)
}
