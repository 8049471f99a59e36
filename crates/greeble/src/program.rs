//! The compiled program: an arena of nodes that the evaluator walks.
//!
//! Both front ends build this: the Rust DSL ([`crate::DetailGen`]) and the
//! graph document (`greeble-graph`). A node may be the child of several
//! parents (the graph's shared continuation) and may refer back to an
//! ancestor (recursion), so a program is a directed graph, not a tree; the
//! evaluator unfolds it, trimmed by depth, size and the instance budget.

use std::sync::Arc;

use crate::asset::MeshAsset;
use crate::material::{COLOR_VARIANTS, colour_variant};
use crate::selection::Surface;
use crate::{MAX_MATERIALS, MAX_SELECTION_POINTS, Material, Selection, Shape, Step, random};

/// The index of a node in its [`Program`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeId(pub u32);

impl NodeId {
    pub const fn index(self) -> usize {
        self.0 as usize
    }
}

/// One alternative of a [`Node::Choice`].
#[derive(Clone, Debug, PartialEq)]
pub struct Alternative {
    /// Relative weight (>= 0; the weights need not sum to 1).
    pub weight: f32,
    /// What this alternative places at the choice's point.
    pub nodes: Vec<NodeId>,
}

/// A program node.
#[derive(Clone, Debug, PartialEq)]
pub enum Node {
    /// Places `step` at every selected point of the parent, then `children`
    /// below each placement.
    Detail {
        step: Step,
        children: Vec<NodeId>,
        /// Reported with every instance this node makes (a document node's
        /// index, or the node's own index for DSL programs).
        origin: u32,
        /// Names this node's random streams (see [`crate::random`]).
        key: u64,
        /// Reported with every instance this node makes: 0 when the step
        /// sets no material, else 1 + its index in [`Program::materials`]
        /// (set by [`ProgramBuilder::finish`]).
        material: u32,
    },
    /// Places `children` at the parent's placement (a `branch`; also the
    /// target of recursive references).
    Group { children: Vec<NodeId> },
    /// Places one alternative, picked per parent placement by weight.
    Choice { alternatives: Vec<Alternative>, key: u64 },
    /// What a front end did not build because a limit cut it (a subgraph
    /// nested past the depth limit). It places nothing; placing it reports
    /// that the cut mattered, naming `origin` ([`crate::EvalReport::cut_at`]).
    Cut { origin: u32 },
}

impl Node {
    fn child_lists(&self) -> impl Iterator<Item = &[NodeId]> {
        let (single, alternatives): (Option<&[NodeId]>, &[Alternative]) = match self {
            Node::Detail { children, .. } | Node::Group { children } => (Some(children), &[]),
            Node::Choice { alternatives, .. } => (None, alternatives),
            Node::Cut { .. } => (None, &[]),
        };
        single.into_iter().chain(alternatives.iter().map(|a| a.nodes.as_slice()))
    }
}

/// A problem found while building a program.
#[derive(Clone, Debug, PartialEq)]
pub struct ProgramError {
    pub node: NodeId,
    /// The node's `origin`, for detail nodes.
    pub origin: Option<u32>,
    pub message: String,
}

impl std::fmt::Display for ProgramError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.origin {
            Some(origin) => write!(f, "program node {} (origin {origin}): {}", self.node.0, self.message),
            None => write!(f, "program node {}: {}", self.node.0, self.message),
        }
    }
}

impl std::error::Error for ProgramError {}

/// A checked program, ready to evaluate.
#[derive(Clone, Debug, Default)]
pub struct Program {
    nodes: Vec<Node>,
    roots: Vec<NodeId>,
    acyclic: bool,
    /// The meshes [`Shape::Mesh`] refers to, by index.
    meshes: Vec<Arc<MeshAsset>>,
    /// The distinct materials the steps set, in the order first set.
    materials: Vec<Material>,
}

/// Programs are equal when their nodes are and they use the same meshes.
impl PartialEq for Program {
    fn eq(&self, other: &Self) -> bool {
        self.nodes == other.nodes
            && self.roots == other.roots
            && self.acyclic == other.acyclic
            && self.meshes.len() == other.meshes.len()
            && self.meshes.iter().zip(&other.meshes).all(|(a, b)| Arc::ptr_eq(a, b))
            && self.materials == other.materials
    }
}

impl Program {
    /// The nodes, indexed by [`NodeId`].
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }
    /// The top-level forest, placed on the implicit root.
    pub fn roots(&self) -> &[NodeId] {
        &self.roots
    }
    /// Whether the program has no recursion (its tree is finite).
    pub fn is_acyclic(&self) -> bool {
        self.acyclic
    }
    pub(crate) fn node(&self, id: NodeId) -> &Node {
        &self.nodes[id.index()]
    }
    /// The mesh table, indexed by [`crate::MeshId`].
    pub fn meshes(&self) -> &[Arc<MeshAsset>] {
        &self.meshes
    }
    /// The material table: an instance whose [`crate::InstanceInfo::material`]
    /// is `k > 0` was made by a step that set `materials()[k - 1]`.
    pub fn materials(&self) -> &[Material] {
        &self.materials
    }
    /// What a selection on a placement of `shape` stands on (the builder
    /// checked that every mesh shape is in the table).
    pub fn surface(&self, shape: Shape) -> Surface<'_> {
        match shape.mesh().and_then(|id| self.meshes.get(id.0 as usize)) {
            Some(mesh) => Surface { shape, mesh },
            None => Surface::primitive(if shape.is_primitive() { shape } else { Shape::Cube }),
        }
    }
}

/// Builds a [`Program`] node by node; children may be set after creation so
/// that recursive references can be tied.
#[derive(Debug, Default)]
pub struct ProgramBuilder {
    nodes: Vec<Node>,
    meshes: Vec<Arc<MeshAsset>>,
}

impl ProgramBuilder {
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a detail node reporting `origin`; its random key comes from the
    /// step's key, or else from its parameters.
    pub fn detail(&mut self, step: Step, origin: Option<u32>) -> NodeId {
        let id = self.next_id();
        let key = step.key.unwrap_or_else(|| step_parameter_key(&step));
        let origin = origin.unwrap_or(id.0);
        self.nodes.push(Node::Detail { step, children: Vec::new(), origin, key, material: 0 });
        id
    }

    /// Adds a mesh to the table, for details to place as [`Shape::Mesh`].
    pub fn mesh(&mut self, mesh: Arc<MeshAsset>) -> crate::MeshId {
        self.meshes.push(mesh);
        crate::MeshId((self.meshes.len() - 1) as u32)
    }

    /// Adds an empty group.
    pub fn group(&mut self) -> NodeId {
        let id = self.next_id();
        self.nodes.push(Node::Group { children: Vec::new() });
        id
    }

    /// Adds a cut: the place where a front end stopped building, reported
    /// with `origin` when an evaluation reaches it.
    pub fn cut(&mut self, origin: u32) -> NodeId {
        let id = self.next_id();
        self.nodes.push(Node::Cut { origin });
        id
    }

    /// Adds a choice without alternatives; `key` names its random stream.
    pub fn choice(&mut self, key: u64) -> NodeId {
        let id = self.next_id();
        self.nodes.push(Node::Choice { alternatives: Vec::new(), key });
        id
    }

    /// Sets the children of a detail or group node.
    ///
    /// # Panics
    /// If `id` is a choice (a builder misuse, not a data error).
    pub fn set_children(&mut self, id: NodeId, new_children: Vec<NodeId>) {
        match &mut self.nodes[id.index()] {
            Node::Detail { children, .. } | Node::Group { children } => *children = new_children,
            Node::Choice { .. } | Node::Cut { .. } => panic!("set_children on a choice or cut; use set_alternatives"),
        }
    }

    /// Sets the alternatives of a choice node.
    ///
    /// # Panics
    /// If `id` is not a choice (a builder misuse, not a data error).
    pub fn set_alternatives(&mut self, id: NodeId, new_alternatives: Vec<Alternative>) {
        match &mut self.nodes[id.index()] {
            Node::Choice { alternatives, .. } => *alternatives = new_alternatives,
            _ => panic!("set_alternatives on a node that is not a choice"),
        }
    }

    /// How many nodes have been added.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// Checks every node and returns the program, or the first problem.
    pub fn finish(mut self, roots: Vec<NodeId>) -> Result<Program, ProgramError> {
        let count = self.nodes.len();
        let dangling = |node: NodeId, ids: &[NodeId]| {
            ids.iter().find(|c| c.index() >= count).map(|c| ProgramError {
                node,
                origin: None,
                message: format!("refers to node {} but the program has {count} nodes", c.0),
            })
        };
        if let Some(err) = dangling(NodeId(u32::MAX), &roots) {
            return Err(err);
        }
        for (index, node) in self.nodes.iter().enumerate() {
            let id = NodeId(index as u32);
            for list in node.child_lists() {
                if let Some(err) = dangling(id, list) {
                    return Err(err);
                }
            }
            check_node(id, node, self.meshes.len())?;
        }
        let acyclic = check_cycles(&self.nodes)?;
        let materials = intern_materials(&mut self.nodes)?;
        Ok(Program { nodes: self.nodes, roots, acyclic, meshes: self.meshes, materials })
    }

    #[allow(clippy::expect_used, reason = "2^32 program nodes would need hundreds of GB; front ends cap far below")]
    fn next_id(&self) -> NodeId {
        NodeId(u32::try_from(self.nodes.len()).expect("more than 2^32 program nodes"))
    }
}

/// The random key of a step without an explicit key: a hash of its shape
/// and selection. Scale, size, up and variation are left out so that
/// dragging them never re-rolls the step's own randomness (lowering `keep`
/// then removes points instead of drawing new ones).
fn step_parameter_key(step: &Step) -> u64 {
    let d = &step.detail;
    // A plain scatter keeps the key it had before scatter had options, so
    // that documents place what they placed.
    let selection = match d.selection {
        Selection::Scatter { n, spacing: 0.0, facing: None } => format!("Scatter {{ n: {n} }}"),
        other => format!("{other:?}"),
    };
    random::key_of_str(&format!("{:?}{selection}", d.shape))
}

/// The distinct materials of the detail nodes, each node given its slot;
/// an error past [`MAX_MATERIALS`], naming the node that passed it. A step
/// whose colour varies ([`crate::Variation::varies_colour`]) has its
/// [`COLOR_VARIANTS`] in consecutive slots, the node's slot the first.
fn intern_materials(nodes: &mut [Node]) -> Result<Vec<Material>, ProgramError> {
    let mut table: Vec<Material> = Vec::new();
    for (index, node) in nodes.iter_mut().enumerate() {
        let Node::Detail { step, material, origin, .. } = node else { continue };
        if step.material.is_empty() {
            continue;
        }
        let run: Vec<Material> = match step.material.color {
            Some(color) if step.variation.varies_colour() => (0..COLOR_VARIANTS)
                .map(|k| Material {
                    color: Some(colour_variant(color, k, step.variation.hue_jitter, step.variation.value_jitter)),
                    ..step.material
                })
                .collect(),
            _ => vec![step.material],
        };
        let slot = match table.windows(run.len()).position(|w| w == run.as_slice()) {
            Some(k) => k,
            None if table.len() + run.len() <= MAX_MATERIALS => {
                table.extend_from_slice(&run);
                table.len() - run.len()
            }
            None => {
                return Err(ProgramError {
                    node: NodeId(index as u32),
                    origin: Some(*origin),
                    message: format!("sets a material past the limit of {MAX_MATERIALS} different materials"),
                });
            }
        };
        *material = slot as u32 + 1;
    }
    Ok(table)
}

fn check_node(id: NodeId, node: &Node, meshes: usize) -> Result<(), ProgramError> {
    let fail = |origin: Option<u32>, message: String| Err(ProgramError { node: id, origin, message });
    match node {
        Node::Detail { step, origin, .. } => {
            let origin = Some(*origin);
            if let Some(problem) = step.material.problem() {
                return fail(origin, problem);
            }
            let d = &step.detail;
            for (name, v) in [("scale", d.scale), ("size", d.size), ("up", d.up)] {
                if !v.is_finite() {
                    return fail(origin, format!("{name} {v} is not a finite vector"));
                }
            }
            if d.up.length_squared() == 0.0 {
                return fail(origin, "up is the zero vector".into());
            }
            if let Some(mesh) = d.shape.mesh()
                && mesh.0 as usize >= meshes
            {
                return fail(origin, format!("places mesh {} but the program has {meshes} meshes", mesh.0));
            }
            let count = d.selection.point_count().unwrap_or(0);
            if count > MAX_SELECTION_POINTS {
                return fail(
                    origin,
                    format!("the selection yields {count} points; at most {MAX_SELECTION_POINTS} are allowed"),
                );
            }
            let facing_is_finite = |facing: Option<crate::Facing>| {
                facing.is_none_or(|f| f.direction.is_finite() && f.max_angle.is_finite())
            };
            let finite_selection = match d.selection {
                Selection::CylinderLoop { h: x, .. } | Selection::SphereLoop { p: x, .. } => x.is_finite(),
                Selection::Scatter { spacing, facing, .. } => spacing.is_finite() && facing_is_finite(facing),
                Selection::Faces { facing, min_area } => min_area.is_finite() && facing_is_finite(facing),
                Selection::Vertices { facing } => facing_is_finite(facing),
                Selection::Edges { min_angle, .. } => min_angle.is_finite(),
                _ => true,
            };
            if !finite_selection {
                return fail(origin, "the selection's parameter is not a finite number".into());
            }
            let v = &step.variation;
            if !(0.0..=1.0).contains(&v.keep) {
                return fail(origin, format!("keep {} is not a probability in [0, 1]", v.keep));
            }
            if !(0.0..1.0).contains(&v.scale_jitter) {
                return fail(origin, format!("scale jitter {} is not in [0, 1)", v.scale_jitter));
            }
            if !v.spin_jitter.is_finite() {
                return fail(origin, "spin jitter is not a finite number".into());
            }
            if !(0.0..=0.5).contains(&v.hue_jitter) {
                return fail(origin, format!("hue jitter {} is not in [0, 0.5]", v.hue_jitter));
            }
            if !(0.0..=1.0).contains(&v.value_jitter) {
                return fail(origin, format!("value jitter {} is not in [0, 1]", v.value_jitter));
            }
        }
        Node::Group { .. } | Node::Cut { .. } => {}
        Node::Choice { alternatives, .. } => {
            if let Some(a) = alternatives.iter().find(|a| !(a.weight.is_finite() && a.weight >= 0.0)) {
                return fail(None, format!("alternative weight {} is not a finite number >= 0", a.weight));
            }
        }
    }
    Ok(())
}

/// Refuses cycles that pass through no detail (they would place nothing
/// forever without going deeper) and reports whether any cycle exists.
fn check_cycles(nodes: &[Node]) -> Result<bool, ProgramError> {
    #[derive(Clone, Copy, PartialEq)]
    enum Mark {
        New,
        Open,
        Closed,
    }
    let mut mark = vec![Mark::New; nodes.len()];
    let mut acyclic = true;
    // Iterative depth-first search; each frame holds a node and its flattened children.
    for start in 0..nodes.len() {
        if mark[start] != Mark::New {
            continue;
        }
        let mut stack: Vec<(usize, Vec<NodeId>, usize)> = Vec::new();
        let children = |i: usize| nodes[i].child_lists().flatten().copied().collect::<Vec<_>>();
        mark[start] = Mark::Open;
        stack.push((start, children(start), 0));
        while let Some((node, kids, next)) = stack.last_mut() {
            let node = *node;
            if let Some(&child) = kids.get(*next) {
                *next += 1;
                match mark[child.index()] {
                    Mark::New => {
                        mark[child.index()] = Mark::Open;
                        stack.push((child.index(), children(child.index()), 0));
                    }
                    Mark::Open => {
                        acyclic = false;
                        // The cycle is the stack from `child` up to `node`.
                        let from = stack.iter().position(|(n, _, _)| *n == child.index()).unwrap_or(0);
                        let has_detail = stack[from..].iter().any(|(n, _, _)| matches!(nodes[*n], Node::Detail { .. }));
                        if !has_detail {
                            return Err(ProgramError {
                                node: child,
                                origin: None,
                                message: "a cycle of groups and choices with no detail in it".into(),
                            });
                        }
                    }
                    Mark::Closed => {}
                }
            } else {
                mark[node] = Mark::Closed;
                stack.pop();
            }
        }
    }
    Ok(acyclic)
}
