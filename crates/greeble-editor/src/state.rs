//! The editor's state and every edit an artist can make, without any UI, so
//! that the logic is tested natively. The document of `greeble-graph` is the
//! one source of truth: the node-graph widget and the viewport are views of
//! it, and every change goes through [`Editor::apply`], which is also where
//! undo will hook in (one [`Edit`] per user action).

use std::sync::Arc;

use greeble::Evaluation;
use greeble_graph::{
    DetailNode, Document, Node, NodeKind, Problem, RandomNode, SelectionParam, ValueList, ValuesNode, Wire,
};

/// One user action on the document.
#[derive(Clone, Debug, PartialEq)]
pub enum Edit {
    /// Adds a node; with `from`, also wires it below that node.
    AddNode { node: Node, from: Option<String> },
    /// Removes nodes and every wire touching them.
    RemoveNodes(Vec<String>),
    Connect { from: String, to: String },
    Disconnect { from: String, to: String },
    /// Moves a node in the graph view (no re-evaluation needed).
    MoveNode { id: String, position: [f32; 2] },
    /// Replaces what a node does (its parameters), keeping id and wires.
    SetKind { id: String, kind: NodeKind },
    SetName { id: String, name: Option<String> },
    /// Copies nodes (and the wires among them) with fresh ids, offset.
    Duplicate { ids: Vec<String>, offset: [f32; 2] },
}

/// What the viewport needs from the last evaluation.
#[derive(Clone)]
pub struct Snapshot {
    pub evaluation: Arc<Evaluation>,
    /// Increments with every evaluation, so the renderer uploads once per change.
    pub generation: u64,
    /// For each instance origin, the document node that made it.
    pub origins: Arc<Vec<greeble_graph::NodeRef>>,
    pub eval_ms: f64,
}

/// The editor's state.
pub struct Editor {
    document: Document,
    /// Every validation problem of the current document.
    problems: Vec<Problem>,
    snapshot: Option<Snapshot>,
    generation: u64,
    /// The document changed and has not been evaluated yet.
    stale: bool,
    /// Bumped when nodes or wires change (the graph view rebuilds then).
    structure: u64,
    pub selected: Option<String>,
    /// A message for the artist (errors of refused edits or files).
    pub message: Option<String>,
    next_id: u64,
}

impl Editor {
    pub fn new(document: Document) -> Editor {
        let mut editor = Editor {
            document,
            problems: Vec::new(),
            snapshot: None,
            generation: 0,
            stale: true,
            structure: 0,
            selected: None,
            message: None,
            next_id: 1,
        };
        editor.refresh();
        editor
    }

    pub fn document(&self) -> &Document {
        &self.document
    }
    pub fn problems(&self) -> &[Problem] {
        &self.problems
    }
    /// The problems that concern one main-graph node.
    pub fn problems_of<'a>(&'a self, id: &'a str) -> impl Iterator<Item = &'a Problem> + 'a {
        self.problems.iter().filter(move |p| p.node.as_ref().is_some_and(|n| n.subgraph.is_none() && n.node == id))
    }
    pub fn snapshot(&self) -> Option<&Snapshot> {
        self.snapshot.as_ref()
    }
    pub fn is_stale(&self) -> bool {
        self.stale
    }
    /// Changes whenever nodes or wires are added or removed.
    pub fn structure_version(&self) -> u64 {
        self.structure
    }

    /// Applies an edit. An edit that would make the document invalid in a
    /// way it was not before (a cycle, a wire into a root) is refused with the
    /// reason, and the document stays as it was.
    pub fn apply(&mut self, edit: Edit) -> Result<(), String> {
        let mut next = self.document.clone();
        let structural = !matches!(edit, Edit::MoveNode { .. } | Edit::SetName { .. });
        match edit {
            Edit::AddNode { node, from } => {
                if next.graph.node(&node.id).is_some() {
                    return Err(format!("a node with id `{}` already exists", node.id));
                }
                let id = node.id.clone();
                next.graph.nodes.push(node);
                if let Some(from) = from {
                    next.graph.wires.push(Wire::new(&from, &id));
                }
                self.selected = Some(id);
            }
            Edit::RemoveNodes(ids) => {
                if let Some(root) = ids.iter().find(|id| matches!(next.graph.node(id).map(|n| &n.kind), Some(NodeKind::Root))) {
                    return Err(format!("`{root}` is the root; every document keeps it"));
                }
                next.graph.nodes.retain(|n| !ids.contains(&n.id));
                next.graph.wires.retain(|w| !ids.contains(&w.from) && !ids.contains(&w.to));
                if self.selected.as_ref().is_some_and(|s| ids.contains(s)) {
                    self.selected = None;
                }
            }
            Edit::Connect { from, to } => {
                if next.graph.wires.iter().any(|w| w.from == from && w.to == to) {
                    return Err(format!("`{from}` is already wired to `{to}`"));
                }
                next.graph.wires.push(Wire::new(&from, &to));
            }
            Edit::Disconnect { from, to } => next.graph.wires.retain(|w| !(w.from == from && w.to == to)),
            Edit::MoveNode { id, position } => {
                if let Some(n) = next.graph.nodes.iter_mut().find(|n| n.id == id) {
                    n.position = position;
                }
            }
            Edit::SetKind { id, kind } => match next.graph.nodes.iter_mut().find(|n| n.id == id) {
                Some(n) => n.kind = kind,
                None => return Err(format!("no node `{id}`")),
            },
            Edit::SetName { id, name } => {
                if let Some(n) = next.graph.nodes.iter_mut().find(|n| n.id == id) {
                    n.name = name.filter(|s| !s.trim().is_empty());
                }
            }
            Edit::Duplicate { ids, offset } => {
                let mut renamed = std::collections::HashMap::new();
                for id in &ids {
                    let Some(original) = self.document.graph.node(id).cloned() else { continue };
                    if matches!(original.kind, NodeKind::Root) {
                        continue;
                    }
                    let mut copy = original.clone();
                    copy.id = self.fresh_id(&next, &original.id);
                    copy.position = [copy.position[0] + offset[0], copy.position[1] + offset[1]];
                    renamed.insert(id.clone(), copy.id.clone());
                    next.graph.nodes.push(copy);
                }
                let internal: Vec<Wire> = self
                    .document
                    .graph
                    .wires
                    .iter()
                    .filter_map(|w| Some(Wire::new(renamed.get(&w.from)?, renamed.get(&w.to)?)))
                    .collect();
                next.graph.wires.extend(internal);
            }
        }
        let mut validated = None;
        if structural {
            let before: Vec<String> = self.problems.iter().filter(|p| p.is_error()).map(|p| p.to_string()).collect();
            let after = next.validate();
            if let Some(new_error) = after.iter().filter(|p| p.is_error()).find(|p| !before.contains(&p.to_string())) {
                if refuses(new_error) {
                    return Err(format!("refused: {}", new_error.message));
                }
            }
            self.structure += 1;
            validated = Some(after);
        }
        self.document = next;
        if let Some(problems) = validated {
            self.problems = problems;
            self.stale = true;
        }
        Ok(())
    }

    /// Applies an edit, showing a refusal as the editor's message.
    pub fn apply_or_report(&mut self, edit: Edit) -> bool {
        match self.apply(edit) {
            Ok(()) => true,
            Err(reason) => {
                log::warn!("{reason}");
                self.message = Some(reason);
                false
            }
        }
    }

    /// An id not used in `doc`, based on `base`.
    pub fn fresh_id(&mut self, doc: &Document, base: &str) -> String {
        let stem = base.trim_end_matches(|c: char| c.is_ascii_digit() || c == '-');
        let stem = if stem.is_empty() { "node" } else { stem };
        loop {
            let id = format!("{stem}-{}", self.next_id);
            self.next_id += 1;
            if doc.graph.node(&id).is_none() {
                return id;
            }
        }
    }

    /// Replaces the document with one read from JSON. On any error the
    /// current document stays exactly as it was and the error is returned.
    pub fn open_json(&mut self, text: &str) -> Result<(), String> {
        let document = Document::from_json(text).map_err(|e| e.to_string())?;
        self.document = document;
        self.selected = None;
        self.structure += 1;
        self.refresh();
        Ok(())
    }

    pub fn save_json(&self) -> String {
        self.document.to_json()
    }

    /// The last evaluated instances as a GLB (instanced layout).
    pub fn export_glb(&self) -> Result<Vec<u8>, String> {
        let snapshot = self.snapshot.as_ref().filter(|_| !self.stale).ok_or("the document changed since it was last evaluated")?;
        if self.problems.iter().any(Problem::is_error) {
            return Err("the document has errors; fix them before exporting".into());
        }
        let names: Vec<String> = snapshot.origins.iter().map(ToString::to_string).collect();
        let scene = greeble_gltf::Scene { name: &self.document.name, instances: &snapshot.evaluation.instances, origin_names: &names };
        let mut bytes = Vec::new();
        greeble_gltf::gltf::write_glb(&scene, &Default::default(), &mut bytes).map_err(|e| e.to_string())?;
        Ok(bytes)
    }

    /// Re-validates and marks the document for evaluation.
    fn refresh(&mut self) {
        self.problems = self.document.validate();
        self.stale = true;
    }

    /// Evaluates the document if it changed. Returns whether it did.
    pub fn evaluate_if_stale(&mut self, now_ms: impl Fn() -> f64) -> bool {
        if !self.stale {
            return false;
        }
        self.stale = false;
        let start = now_ms();
        match self.document.compile() {
            Ok(compiled) => {
                let evaluation = compiled.evaluate();
                self.problems = compiled.warnings.clone();
                let eval_ms = now_ms() - start;
                self.generation += 1;
                self.snapshot = Some(Snapshot {
                    evaluation: Arc::new(evaluation),
                    generation: self.generation,
                    origins: Arc::new(compiled.origins.clone()),
                    eval_ms,
                });
            }
            Err(errors) => {
                // Keep showing the last good instances; the problems say why they are old.
                self.problems = errors;
                self.problems.extend(self.document.validate().into_iter().filter(|p| !p.is_error()));
            }
        }
        true
    }

    /// A new instance of the subgraph `subgraph` (its parameters at their defaults).
    pub fn instance_node(&mut self, subgraph: &str, position: [f32; 2]) -> Option<Node> {
        let sub = self.document.subgraph(subgraph)?;
        let (base, name) = (sub.id.clone(), sub.name.clone());
        let doc = self.document.clone();
        let id = self.fresh_id(&doc, &base);
        let kind = NodeKind::Instance(greeble_graph::InstanceNode { subgraph: base, params: Default::default() });
        Some(Node { id, name: Some(name), position, kind })
    }

    /// The instance origin of a main-graph node, for highlighting.
    pub fn origin_of(&self, id: &str) -> Option<u32> {
        let snapshot = self.snapshot.as_ref()?;
        snapshot.origins.iter().position(|n| n.subgraph.is_none() && n.node == id).map(|o| o as u32)
    }
}

/// Errors that an edit may not introduce (the others, like an unconnected
/// node or a missing value, are normal while building a graph and are shown
/// as badges instead).
fn refuses(problem: &Problem) -> bool {
    let m = &problem.message;
    m.contains("cycle") || m.contains("cannot be wired") || m.contains("nothing can be wired into") || m.contains("wired to itself")
}

/// The kinds of node the add menu offers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Template {
    Cube,
    Cylinder,
    Sphere,
    Values,
    Random,
    Done,
}

impl Template {
    pub const ALL: [Template; 6] = [Template::Cube, Template::Cylinder, Template::Sphere, Template::Values, Template::Random, Template::Done];

    pub fn label(self) -> &'static str {
        match self {
            Template::Cube => "Detail: cube",
            Template::Cylinder => "Detail: cylinder",
            Template::Sphere => "Detail: sphere",
            Template::Values => "Values (pure_branch)",
            Template::Random => "Random pick",
            Template::Done => "Done",
        }
    }

    /// A new node of this template with a fresh id.
    pub fn node(self, editor: &mut Editor, position: [f32; 2]) -> Node {
        let (base, kind) = match self {
            Template::Cube | Template::Cylinder | Template::Sphere => {
                let shape = match self {
                    Template::Cube => greeble::Shape::Cube,
                    Template::Cylinder => greeble::Shape::Cylinder,
                    _ => greeble::Shape::Sphere,
                };
                let mut d = DetailNode::new(shape, SelectionParam::FaceUp);
                d.scale = greeble_graph::Vec3Param::splat(0.3);
                (shape.name(), NodeKind::Detail(d))
            }
            Template::Values => ("values", NodeKind::Values(ValuesNode { variable: "v".into(), values: ValueList::List(vec![0.0.into(), 0.5.into()]) })),
            Template::Random => ("random", NodeKind::Random(RandomNode::default())),
            Template::Done => ("done", NodeKind::Done),
        };
        let doc = editor.document.clone();
        let id = editor.fresh_id(&doc, base);
        Node { id, name: None, position, kind }
    }
}
