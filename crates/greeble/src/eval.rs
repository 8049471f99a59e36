//! Evaluation: unfolding a [`Program`] into [`Instances`].
//!
//! The walk is the reference's depth-first one (a placement, its whole
//! subtree, then the next point), so the sequence numbers it writes are the
//! canonical order. The hot loop does one affine multiply, one column scale
//! and three pushes per instance: every part of the placement formula that
//! does not depend on the parent's frame is computed once per
//! (node, parent size) and cached for the whole evaluation. Two shortcuts
//! take most placements of a tree: its leaves go through a loop of their
//! own (`Evaluator::place_leaves`), and a deterministic subtree is
//! recorded once and replayed at every placement of its parent
//! (`Plan`), with the same multiplications in the same order as the
//! walk, so the same bits.

use std::ops::ControlFlow;

use glam::{Affine3A, Mat4, Vec3, Vec3A};
use rand_core::Rng;

use crate::instances::{InstanceInfo, Instances};
use crate::material::COLOR_VARIANTS;
use crate::placement::{LocalTransform, mesh_transform, spin_about_normal, world_half_extent_squared};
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
#[serde(default)]
pub struct EvalReport {
    /// How many instances were made.
    pub instances: usize,
    /// The budget stopped the evaluation; later placements are missing.
    pub truncated: bool,
    /// Some detail was not placed because it lay at `max_depth`.
    pub depth_limited: bool,
    /// The `origin` of the first detail the depth limit cut, to name it.
    pub depth_limited_at: Option<u32>,
    /// How many placements (with their subtrees) the minimum size dropped.
    pub culled_by_size: u64,
    /// The caller's interrupt stopped the evaluation (a deadline, a cancel);
    /// the instances made so far are the first placements in canonical order.
    pub interrupted: bool,
    /// The `origin` of the first [`crate::Node::Cut`] placed: a part the
    /// front end did not build was reached.
    pub cut_at: Option<u32>,
}

/// Instances together with the report of the evaluation that made them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Evaluation {
    pub instances: Instances,
    pub report: EvalReport,
}

/// At most this many deterministic local transforms are cached per
/// evaluation (64 bytes each); past it, points are computed as they are placed.
const MAX_CACHED_LOCALS: usize = 1 << 20;

/// The interrupt is asked after every this many points looked at (placed or
/// not), so that even an evaluation that places nothing stays interruptible.
const INTERRUPT_EVERY: u32 = 1 << 12;

/// At most this many placements are kept in recorded subtrees per
/// evaluation (48 bytes each); past it, subtrees are walked.
const MAX_PLANNED_PLACEMENTS: usize = 1 << 16;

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
        self.evaluate_into_interruptible(options, out, &mut || false)
    }

    /// [`Program::evaluate_into`] that asks `interrupt` every few thousand
    /// points whether to stop (a deadline passed, the user moved on): work
    /// not bounded by the budget (points dropped by `keep` or the minimum
    /// size place nothing) can then still be stopped.
    pub fn evaluate_into_interruptible(
        &self,
        options: &EvalOptions,
        out: &mut Instances,
        interrupt: &mut dyn FnMut() -> bool,
    ) -> EvalReport {
        out.clear();
        let budget = options.budget.min(u32::MAX as usize);
        let max_depth = options.max_depth.min(MAX_DEPTH_LIMIT);
        let min_size = if options.min_size.is_finite() { options.min_size.max(0.0) } else { 0.0 };
        // Reserve once when the count is known; otherwise grow, so that a
        // recursive program trimmed by size never reserves a budget's worth.
        if min_size == 0.0
            && let Some(exact) = exact_counts(self, max_depth)
        {
            for (slot, count) in exact.into_iter().enumerate() {
                if count > 0.0 {
                    out.batch_mut(Shape::from_slot(slot)).reserve(count.min(budget as f64) as usize);
                }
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
            pending: Vec::new(),
            report: EvalReport::default(),
            interrupt,
            until_interrupt: INTERRUPT_EVERY,
            placed: 0,
            plans: vec![Vec::new(); self.nodes().len()],
            recorded: Vec::new(),
            planned: 0,
            frames: Vec::new(),
        };
        let root = Parent { frame: Affine3A::IDENTITY, size: Vec3::ONE, shape: Shape::Cube, depth: 0, key: 0 };
        let _ = evaluator.place_all(self.roots(), &root);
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

/// Cached local transforms of one node for one parent size and shape.
#[derive(Clone, Copy)]
struct CacheEntry {
    parent_size: Vec3,
    parent_shape: Shape,
    start: u32,
    len: u32,
}

/// A point's local transform and normal (the normal for spin jitter).
type Local = (Affine3A, Vec3);

/// Where a detail's points come from for one parent placement.
enum Points {
    /// Deterministic, from the cache.
    Cached { start: usize },
    /// Computed one by one as they are placed: random ones drawn in order
    /// from their stream, deterministic ones when the cache is full. Memory
    /// stays the same whatever the count.
    Computed { stream: rand_pcg::Pcg32, local_at: LocalTransform },
    /// Computed all at once for this placement: the selections whose points
    /// depend on one another (a spaced or filtered scatter) or on the whole
    /// mesh, when they are random or the cache is full. Their locals are
    /// computed in one pass before any is placed: in a loop of their own the
    /// square roots and divisions of one point's rotation overlap the next
    /// point's (about a tenth off a 100k scatter on a mesh).
    Listed { locals: Vec<Local> },
}

/// The points of [`Points`] whose locals are all known before placing:
/// what [`Evaluator::place_leaves`] places.
#[derive(Clone, Copy)]
enum KnownLocals<'a> {
    /// From the evaluator's cache, from `start`.
    Cached {
        start: usize,
    },
    Listed(&'a [Local]),
}

/// What the walk does below one placement of a detail whose subtree is
/// deterministic (no choice, random selection, variation or size cut-off,
/// so nothing in it depends on the placement's key or world size):
/// recorded once per (detail, depth) and replayed at each placement with
/// the same multiplications in the same order, so the same bits.
#[derive(Default)]
struct Plan {
    /// The frames of the subtree's placements that have children, in walk
    /// order: the index of the frame each stands on (0 is the placement
    /// being replayed under, frame `i + 1` is entry `i`) and its local in
    /// the evaluator's cache.
    frames: Vec<(u32, u32)>,
    /// The placements per shape, in walk order.
    shapes: Vec<(Shape, Vec<PlannedPlacement>)>,
    placements: u32,
    /// The points and groups the walk looks at (see [`Evaluator::tick`]).
    ticks: u32,
}

impl Plan {
    /// Counts one point or group looked at; `None` once the subtree is too
    /// big to replay between two interrupt asks.
    fn tick(&mut self) -> Option<()> {
        self.ticks += 1;
        (self.ticks < INTERRUPT_EVERY).then_some(())
    }

    fn add(&mut self, shape: Shape, placement: PlannedPlacement) {
        match self.shapes.iter_mut().find(|(s, _)| *s == shape) {
            Some((_, placements)) => placements.push(placement),
            None => self.shapes.push((shape, vec![placement])),
        }
    }
}

/// What the evaluator knows of the subtree below a detail at one depth.
#[derive(Clone, Copy)]
enum PlanState {
    /// Placed once, not recorded: a subtree placed only once (the root's,
    /// say, which may be most of the tree) would gain nothing from a plan.
    Seen,
    /// Recorded in [`Evaluator::recorded`] at this index.
    Recorded(u32),
    /// It cannot be replayed (or is too big to keep).
    Walked,
}

/// [`PlannedPlacement::local`] of a placement whose frame is its own
/// [`Plan::frames`] entry (it has children).
const OWN_FRAME: u32 = u32::MAX;

/// One placement of a [`Plan`].
#[derive(Clone, Copy)]
struct PlannedPlacement {
    /// The frame it stands on, or its own frame (see [`OWN_FRAME`]).
    on: u32,
    /// Its local in the evaluator's cache, or [`OWN_FRAME`].
    local: u32,
    /// Its place in the subtree's walk order.
    offset: u32,
    size: Vec3A,
    info: InstanceInfo,
}

/// Where a recorded placement stands: the plan's frame index and what
/// [`Parent`] holds besides the frame and key.
struct Site {
    frame: u32,
    size: Vec3,
    shape: Shape,
    depth: u32,
}

/// Why the walk stopped early.
enum Stop {
    /// The budget was reached.
    Budget,
    /// The caller's interrupt asked to stop.
    Interrupted,
}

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
    /// Groups and choices being expanded (see [`Evaluator::expand`]).
    pending: Vec<NodeId>,
    report: EvalReport,
    interrupt: &'a mut dyn FnMut() -> bool,
    /// Points still to look at before the interrupt is asked again.
    until_interrupt: u32,
    /// The placements made so far (`out.len()`, which sums every batch).
    placed: usize,
    /// Per detail, the depths its children have been placed at (in order)
    /// and what is known of their plan there.
    plans: Vec<Vec<(u32, PlanState)>>,
    recorded: Vec<Plan>,
    /// The placements held in `recorded`.
    planned: usize,
    /// The frames of the plan being replayed.
    frames: Vec<Affine3A>,
}

impl Evaluator<'_> {
    /// Places `nodes` (in order) at one placement of their parent.
    fn place_all(&mut self, nodes: &[NodeId], parent: &Parent) -> ControlFlow<Stop> {
        for &id in nodes {
            match self.program.node(id) {
                Node::Detail { .. } => self.place_detail(id, parent)?,
                Node::Group { .. } | Node::Choice { .. } | Node::Cut { .. } => self.expand(id, parent)?,
            }
        }
        ControlFlow::Continue(())
    }

    /// Places a group or choice: its groups and choices are expanded on the
    /// `pending` stack, not by recursion, so the walk recurses once per
    /// level of detail only (at most `max_depth` levels).
    fn expand(&mut self, id: NodeId, parent: &Parent) -> ControlFlow<Stop> {
        let program = self.program;
        let base = self.pending.len();
        self.pending.push(id);
        while self.pending.len() > base {
            let Some(id) = self.pending.pop() else { break };
            let flow = match program.node(id) {
                Node::Group { children } => {
                    self.pending.extend(children.iter().rev());
                    self.tick()
                }
                Node::Choice { alternatives, key } => {
                    let mut rng = random::stream(self.seed, mix(parent.key, *key));
                    if let Some(alternative) = pick(alternatives, &mut rng) {
                        self.pending.extend(alternative.nodes.iter().rev());
                    }
                    self.tick()
                }
                Node::Cut { origin } => {
                    self.report.cut_at.get_or_insert(*origin);
                    ControlFlow::Continue(())
                }
                Node::Detail { .. } => self.place_detail(id, parent),
            };
            if flow.is_break() {
                self.pending.truncate(base);
                return flow;
            }
        }
        ControlFlow::Continue(())
    }

    /// Counts one point or node looked at, and asks the interrupt now and then.
    #[inline]
    fn tick(&mut self) -> ControlFlow<Stop> {
        self.until_interrupt -= 1;
        if self.until_interrupt == 0 {
            return self.ask_interrupt();
        }
        ControlFlow::Continue(())
    }

    #[cold]
    fn ask_interrupt(&mut self) -> ControlFlow<Stop> {
        self.until_interrupt = INTERRUPT_EVERY;
        if (self.interrupt)() {
            self.report.interrupted = true;
            return ControlFlow::Break(Stop::Interrupted);
        }
        ControlFlow::Continue(())
    }

    fn place_detail(&mut self, id: NodeId, parent: &Parent) -> ControlFlow<Stop> {
        let program = self.program;
        let Node::Detail { step, children, origin, key, material } = program.node(id) else {
            return ControlFlow::Continue(());
        };
        if parent.depth >= self.max_depth {
            self.report.depth_limited = true;
            self.report.depth_limited_at.get_or_insert(*origin);
            return ControlFlow::Continue(());
        }
        let detail = &step.detail;
        let variation = &step.variation;
        let node_key = mix(parent.key, *key);
        let selection = &detail.selection;
        let surface = program.surface(parent.shape);
        let list = |stream: &mut rand_pcg::Pcg32| {
            let mut points = Vec::new();
            selection.points_into(surface, stream, &mut points);
            points
        };
        let cached = if selection.is_random() { None } else { self.cached_locals(id, parent.size, parent.shape) };
        let (mut points, len) = match cached {
            Some(entry) => (Points::Cached { start: entry.start as usize }, entry.len as usize),
            None => {
                // Made only here: cached points have theirs (a square root and a
                // division per parent placement, which most often hits the cache).
                let local_at = LocalTransform::new(parent.size, selection, detail.up, detail.scale);
                let key = if selection.is_random() { mix(node_key, u64::MAX) } else { 0 };
                let mut stream = random::stream(if selection.is_random() { self.seed } else { 0 }, key);
                // Random points on a mesh are drawn all at once (see `points_into`).
                let on_mesh = selection.is_random() && !parent.shape.is_primitive();
                if selection.is_pointwise() && !on_mesh {
                    (Points::Computed { stream, local_at }, selection.point_count().unwrap_or(0) as usize)
                } else {
                    let points = list(&mut stream);
                    let locals: Vec<Local> = points.iter().map(|p| (local_at.at(p), p.normal)).collect();
                    let len = locals.len();
                    (Points::Listed { locals }, len)
                }
            }
        };
        let size = Vec3A::from(detail.size);
        let shape = detail.shape;
        let base_info = InstanceInfo { origin: *origin, depth: parent.depth, material: *material };
        let varies = !variation.is_none();
        if children.is_empty() && !varies && self.min_size_squared == 0.0 {
            let known = match &points {
                Points::Cached { start } => Some(KnownLocals::Cached { start: *start }),
                Points::Listed { locals } => Some(KnownLocals::Listed(locals)),
                Points::Computed { .. } => None,
            };
            if let Some(known) = known {
                return self.place_leaves(parent, known, len, shape, size, base_info);
            }
        }
        // A varied colour is one of the step's colour variants, from its first slot.
        let varies_colour = variation.varies_colour() && *material > 0 && step.material.color.is_some();
        for k in 0..len {
            self.tick()?;
            let (mut local, normal) = match &mut points {
                Points::Cached { start } => self.cached[*start + k],
                Points::Computed { stream, local_at } => {
                    let Some(p) = selection.point(k as u32, surface, stream) else { continue };
                    (local_at.at(&p), p.normal)
                }
                Points::Listed { locals } => locals[k],
            };
            let mut info = base_info;
            // The key is only needed for variation rolls and for the children's streams.
            let point_key = if varies || !children.is_empty() { mix(node_key, k as u64) } else { 0 };
            if varies {
                let mut rng = random::stream(self.seed, point_key);
                // Always draw all three so that one setting never shifts another's rolls.
                let (keep_roll, scale_roll, spin_roll) = (unit(&mut rng), signed_unit(&mut rng), signed_unit(&mut rng));
                // Drawn after the others, so that the placements of documents from before colour variation stay.
                let colour_roll = unit(&mut rng);
                if keep_roll >= variation.keep {
                    continue;
                }
                if varies_colour {
                    let variant = ((colour_roll * COLOR_VARIANTS as f32) as u32).min(COLOR_VARIANTS as u32 - 1);
                    info.material = *material + variant;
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
            let sequence = self.placed;
            if sequence >= self.budget {
                self.report.truncated = true;
                return ControlFlow::Break(Stop::Budget);
            }
            self.out.batch_mut(shape).push(Mat4::from(mesh), info, sequence as u32);
            self.placed += 1;
            if !children.is_empty() {
                let here = Parent { frame, size: detail.size, shape, depth: parent.depth + 1, key: point_key };
                self.place_children(id, children, &here)?;
            }
        }
        ControlFlow::Continue(())
    }

    /// [`Evaluator::place_detail`]'s loop for its most common case, the
    /// leaves of a tree (most of its placements): points whose locals are
    /// known (cached or listed), no children, no variation, no size cut-off.
    /// The same placements in the same order, ticks and budget as the
    /// general loop, with what that loop decides per point (the kind of
    /// points, variation, children, the batch) decided once.
    fn place_leaves(
        &mut self,
        parent: &Parent,
        known: KnownLocals<'_>,
        len: usize,
        shape: Shape,
        size: Vec3A,
        info: InstanceInfo,
    ) -> ControlFlow<Stop> {
        let placing = len.min(self.budget.saturating_sub(self.placed));
        let first = self.placed;
        let mut k = 0;
        while k < placing {
            // The points placed before the interrupt is next asked (as
            // `tick` would ask it, at the same point).
            let mut run = (placing - k).min(self.until_interrupt as usize - 1);
            if run == 0 {
                self.tick()?;
                run = 1 + (placing - k - 1).min(self.until_interrupt as usize - 1);
                self.until_interrupt -= (run - 1) as u32;
            } else {
                self.until_interrupt -= run as u32;
            }
            let locals = match known {
                KnownLocals::Cached { start } => &self.cached[start + k..start + k + run],
                KnownLocals::Listed(locals) => &locals[k..k + run],
            };
            let frame = parent.frame;
            let meshes = locals.iter().map(|(local, _)| Mat4::from(mesh_transform(&(frame * *local), size)));
            let sequence = (first + k) as u32..(first + k + run) as u32;
            self.out.batch_mut(shape).extend(meshes, std::iter::repeat_n(info, run), sequence);
            k += run;
        }
        self.placed = first + placing;
        if placing < len {
            self.tick()?;
            self.report.truncated = true;
            return ControlFlow::Break(Stop::Budget);
        }
        ControlFlow::Continue(())
    }

    /// Places `children` at one placement (`here`) of the detail `id`: its
    /// recorded subtree is replayed when there is one that fits in the
    /// budget and ends before the interrupt is next asked; otherwise the
    /// subtree is walked (which then stops where it must).
    fn place_children(&mut self, id: NodeId, children: &[NodeId], here: &Parent) -> ControlFlow<Stop> {
        if let Some(index) = self.plan(id, children, here) {
            let plan = &self.recorded[index];
            if self.placed + plan.placements as usize <= self.budget && plan.ticks < self.until_interrupt {
                self.replay(index, &here.frame);
                return ControlFlow::Continue(());
            }
        }
        self.place_all(children, here)
    }

    /// The recorded subtree below the detail `id` at `here`'s depth,
    /// recorded the second time it is placed.
    fn plan(&mut self, id: NodeId, children: &[NodeId], here: &Parent) -> Option<usize> {
        // The size cut-off depends on the world size, which differs per placement.
        if self.min_size_squared > 0.0 {
            return None;
        }
        // Kept sorted by depth: a recursive detail is placed at up to
        // `max_depth` depths, and this runs at each of its placements.
        let states = &mut self.plans[id.index()];
        let at = match states.binary_search_by_key(&here.depth, |(depth, _)| *depth) {
            Ok(at) => at,
            Err(at) => {
                states.insert(at, (here.depth, PlanState::Seen));
                return None;
            }
        };
        match states[at].1 {
            PlanState::Recorded(index) => return Some(index as usize),
            PlanState::Walked => return None,
            PlanState::Seen => {}
        }
        let mut plan = Plan::default();
        let site = Site { frame: 0, size: here.size, shape: here.shape, depth: here.depth };
        let (state, index) = match self.record_all(children, &site, &mut plan) {
            Some(()) if self.planned + plan.placements as usize <= MAX_PLANNED_PLACEMENTS => {
                self.planned += plan.placements as usize;
                self.recorded.push(plan);
                let index = self.recorded.len() - 1;
                (PlanState::Recorded(index as u32), Some(index))
            }
            _ => (PlanState::Walked, None),
        };
        self.plans[id.index()][at].1 = state;
        index
    }

    /// Records what [`Evaluator::place_all`] does with `nodes` at `site`;
    /// `None` when it cannot be replayed. Bounded: a plan ends before
    /// [`INTERRUPT_EVERY`] ticks, and every placement ticks. What the
    /// subtree reports (a depth limit, a cut) is not recorded: the walk of
    /// its first placement has reported it.
    fn record_all(&mut self, nodes: &[NodeId], site: &Site, plan: &mut Plan) -> Option<()> {
        let program = self.program;
        // In the walk's order: as [`Evaluator::expand`] walks groups, one stack for all of `nodes`.
        let mut pending: Vec<NodeId> = nodes.iter().rev().copied().collect();
        while let Some(id) = pending.pop() {
            match program.node(id) {
                Node::Group { children } => {
                    pending.extend(children.iter().rev());
                    plan.tick()?;
                }
                Node::Choice { .. } => return None,
                Node::Cut { .. } => {}
                Node::Detail { .. } => self.record_detail(id, site, plan)?,
            }
        }
        Some(())
    }

    /// Records what [`Evaluator::place_detail`] does with the detail `id` at `site`.
    fn record_detail(&mut self, id: NodeId, site: &Site, plan: &mut Plan) -> Option<()> {
        let program = self.program;
        let Node::Detail { step, children, origin, material, .. } = program.node(id) else { return Some(()) };
        if site.depth >= self.max_depth {
            return Some(());
        }
        let detail = &step.detail;
        if detail.selection.is_random() || !step.variation.is_none() {
            return None;
        }
        let entry = self.cached_locals(id, site.size, site.shape)?;
        let info = InstanceInfo { origin: *origin, depth: site.depth, material: *material };
        let (shape, size) = (detail.shape, Vec3A::from(detail.size));
        for local in entry.start..entry.start + entry.len {
            plan.tick()?;
            let offset = plan.placements;
            plan.placements += 1;
            if children.is_empty() {
                plan.add(shape, PlannedPlacement { on: site.frame, local, offset, size, info });
            } else {
                plan.frames.push((site.frame, local));
                let own = plan.frames.len() as u32;
                plan.add(shape, PlannedPlacement { on: own, local: OWN_FRAME, offset, size, info });
                let below = Site { frame: own, size: detail.size, shape, depth: site.depth + 1 };
                self.record_all(children, &below, plan)?;
            }
        }
        Some(())
    }

    /// Replays the plan `index` at a placement whose frame is `frame`.
    fn replay(&mut self, index: usize, frame: &Affine3A) {
        let first = self.placed as u32;
        let Evaluator { recorded, frames, cached, out, .. } = self;
        let plan = &recorded[index];
        frames.clear();
        frames.push(*frame);
        for &(on, local) in &plan.frames {
            let frame = frames[on as usize] * cached[local as usize].0;
            frames.push(frame);
        }
        for (shape, placements) in &plan.shapes {
            let meshes = placements.iter().map(|p| {
                let on = frames[p.on as usize];
                let frame = if p.local == OWN_FRAME { on } else { on * cached[p.local as usize].0 };
                Mat4::from(mesh_transform(&frame, p.size))
            });
            let info = placements.iter().map(|p| p.info);
            let sequence = placements.iter().map(|p| first + p.offset);
            out.batch_mut(*shape).extend(meshes, info, sequence);
        }
        self.placed += plan.placements as usize;
        self.until_interrupt -= plan.ticks;
    }

    /// Where the locals of a deterministic selection under a parent of this
    /// size and shape lie in the cache, computed on first use; `None` when
    /// the cache is full (the points are then computed as they are placed).
    fn cached_locals(&mut self, id: NodeId, parent_size: Vec3, parent_shape: Shape) -> Option<CacheEntry> {
        let entries = &mut self.cache[id.index()];
        if let Some(e) = entries.iter().find(|e| e.parent_size == parent_size && e.parent_shape == parent_shape) {
            return Some(*e);
        }
        let Node::Detail { step, .. } = self.program.node(id) else { return None };
        let detail = &step.detail;
        let surface = self.program.surface(parent_shape);
        // A mesh selection's count is the mesh's (its faces are cached on the asset).
        let count = match detail.selection.point_count() {
            Some(count) => count as usize,
            None => surface.mesh.faces().len().max(surface.mesh.vertices().len()).max(surface.mesh.edges().len()),
        };
        if self.cached.len() + count > MAX_CACHED_LOCALS {
            return None;
        }
        let start = self.cached.len();
        self.scratch.clear();
        // Deterministic selections never draw from the stream.
        detail.selection.points_into(surface, &mut random::stream(0, 0), &mut self.scratch);
        let local = LocalTransform::new(parent_size, &detail.selection, detail.up, detail.scale);
        self.cached.extend(self.scratch.iter().map(|p| (local.at(p), p.normal)));
        let entry = CacheEntry { parent_size, parent_shape, start: start as u32, len: self.scratch.len() as u32 };
        entries.push(entry);
        Some(entry)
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

/// The exact per-shape instance counts (before the budget, indexed by
/// [`Shape::slot`]), when they can be known without evaluating: no choice,
/// no random keep and no selection whose count depends on what it stands
/// on (the caller also requires that the size cut-off is off). Used to
/// reserve the output once.
fn exact_counts(program: &Program, max_depth: u32) -> Option<Vec<f64>> {
    use std::collections::HashMap;
    let slots = Shape::PRIMITIVE_COUNT + program.meshes().len();
    let add = |total: &mut Vec<f64>, sub: &[f64]| total.iter_mut().zip(sub).for_each(|(t, s)| *t += s);
    fn count(
        program: &Program,
        id: NodeId,
        depth: u32,
        max_depth: u32,
        slots: usize,
        memo: &mut HashMap<(NodeId, u32), Option<Vec<f64>>>,
    ) -> Option<Vec<f64>> {
        if let Some(known) = memo.get(&(id, depth)) {
            return known.clone();
        }
        let sum = |lists: &[NodeId], depth: u32, memo: &mut HashMap<_, _>| {
            let mut total = vec![0.0; slots];
            for &c in lists {
                let sub: Vec<f64> = count(program, c, depth, max_depth, slots, memo)?;
                total.iter_mut().zip(sub).for_each(|(t, s)| *t += s);
            }
            Some(total)
        };
        let result = match program.node(id) {
            Node::Choice { .. } => None,
            Node::Cut { .. } => Some(vec![0.0; slots]),
            Node::Group { children } => sum(children, depth, memo),
            Node::Detail { .. } if depth >= max_depth => Some(vec![0.0; slots]),
            Node::Detail { step, children, .. } => {
                let selection = &step.detail.selection;
                if step.variation.keep < 1.0 || !selection.is_pointwise() {
                    None
                } else {
                    let points = selection.point_count()? as f64;
                    sum(children, depth + 1, memo).map(|mut below| {
                        below[step.detail.shape.slot()] += 1.0;
                        below.iter_mut().for_each(|c| *c *= points);
                        below
                    })
                }
            }
        };
        memo.insert((id, depth), result.clone());
        result
    }
    let mut memo = HashMap::new();
    let mut total = vec![0.0; slots];
    for &root in program.roots() {
        let sub = count(program, root, 0, max_depth, slots, &mut memo)?;
        add(&mut total, &sub);
    }
    Some(total)
}
