//! The editor's state and every edit an artist can make, without any UI, so
//! that the logic is tested natively. The document of `greeble-graph` is the
//! one source of truth: the node-graph widget and the viewport are views of
//! it, and every change goes through [`Editor::apply`], which records it in
//! the undo history (one [`Edit`] per user action; a drag merges into one).
//! The artist edits one graph at a time: the main graph, or a subgraph
//! opened in place (the editor's scope).

use std::sync::Arc;

use greeble::Evaluation;
use greeble_graph::refactor::{self, Exposed};
use greeble_graph::{
    DetailNode, Document, Graph, Node, NodeKind, Problem, RandomNode, SelectionParam, Settings, ValueList, ValuesNode,
    Wire,
};

use crate::history::History;

/// One user action on the document.
#[derive(Clone, Debug, PartialEq)]
pub enum Edit {
    /// Adds a node; with `from`, also wires it below that node.
    AddNode {
        node: Node,
        from: Option<String>,
    },
    /// Removes nodes and every wire touching them.
    RemoveNodes(Vec<String>),
    Connect {
        from: String,
        to: String,
    },
    Disconnect {
        from: String,
        to: String,
    },
    /// Moves a node in the graph view (no re-evaluation needed).
    MoveNode {
        id: String,
        position: [f32; 2],
    },
    /// Replaces what a node does (its parameters), keeping id and wires.
    SetKind {
        id: String,
        kind: NodeKind,
    },
    SetName {
        id: String,
        name: Option<String>,
    },
    /// Copies nodes (and the wires among them) with fresh ids, offset.
    Duplicate {
        ids: Vec<String>,
        offset: [f32; 2],
    },
    /// Changes the evaluation settings (seed, depth limit, minimum size, budget).
    SetSettings(Settings),
    /// Replaces the whole document (New, Open, an example, a share link).
    Replace {
        document: Box<Document>,
        label: String,
    },
    /// Groups main-graph nodes into a new subgraph and an instance of it.
    Group {
        ids: Vec<String>,
        name: String,
        exposed: Vec<Exposed>,
    },
    /// Replaces a main-graph instance by its subgraph's nodes.
    Ungroup(String),
    /// Adds the nodes of clipboard fragment JSON to the current graph.
    Paste {
        text: String,
        offset: [f32; 2],
    },
    /// Adds another document's subgraphs to the library.
    Import(Box<Document>),
    RenameSubgraph {
        id: String,
        name: String,
    },
    /// Removes a subgraph that nothing instances.
    DeleteSubgraph(String),
    RenameParam {
        subgraph: String,
        from: String,
        to: String,
    },
    SetParamDefault {
        subgraph: String,
        name: String,
        default: f64,
    },
    AddParam {
        subgraph: String,
        name: String,
        default: f64,
    },
    RemoveParam {
        subgraph: String,
        name: String,
    },
    /// Moves a parameter one place up (-1) or down (1).
    MoveParam {
        subgraph: String,
        name: String,
        by: isize,
    },
}

impl Edit {
    /// What the step is called in the Edit menu ("Undo move").
    fn label(&self) -> String {
        match self {
            Edit::AddNode { node, .. } => format!("add {}", node.label()),
            Edit::RemoveNodes(ids) if ids.len() == 1 => format!("delete {}", ids[0]),
            Edit::RemoveNodes(ids) => format!("delete {} nodes", ids.len()),
            Edit::Connect { from, to } => format!("wire {from} to {to}"),
            Edit::Disconnect { from, to } => format!("unwire {from} from {to}"),
            Edit::MoveNode { .. } => "move".into(),
            Edit::SetKind { id, .. } => format!("edit {id}"),
            Edit::SetName { id, .. } => format!("rename {id}"),
            Edit::Duplicate { .. } => "duplicate".into(),
            Edit::SetSettings(_) => "settings".into(),
            Edit::Replace { label, .. } => label.clone(),
            Edit::Group { name, .. } => format!("group into {name}"),
            Edit::Ungroup(id) => format!("ungroup {id}"),
            Edit::Paste { .. } => "paste".into(),
            Edit::Import(_) => "import subgraphs".into(),
            Edit::RenameSubgraph { .. } => "rename subgraph".into(),
            Edit::DeleteSubgraph(id) => format!("delete subgraph {id}"),
            Edit::RenameParam { to, .. } => format!("rename parameter to {to}"),
            Edit::SetParamDefault { name, .. } => format!("default of {name}"),
            Edit::AddParam { name, .. } => format!("add parameter {name}"),
            Edit::RemoveParam { name, .. } => format!("remove parameter {name}"),
            Edit::MoveParam { name, .. } => format!("move parameter {name}"),
        }
    }

    /// Edits of one gesture (dragging a value, typing in a field, moving
    /// nodes) share a key and merge into one undo step.
    fn merge_key(&self) -> Option<String> {
        match self {
            Edit::MoveNode { .. } => Some("move".into()),
            Edit::SetKind { id, .. } => Some(format!("kind {id}")),
            Edit::SetName { id, .. } => Some(format!("name {id}")),
            Edit::SetSettings(_) => Some("settings".into()),
            Edit::SetParamDefault { subgraph, name, .. } => Some(format!("default {subgraph} {name}")),
            Edit::RenameSubgraph { id, .. } => Some(format!("subgraph name {id}")),
            _ => None,
        }
    }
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
    /// The document revision it shows.
    pub revision: u64,
}

/// A document to evaluate (elsewhere: a web worker), and the revision it is.
pub struct Request {
    pub revision: u64,
    pub document: Document,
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
    history: History,
    /// The subgraph being edited in place, or `None` for the main graph.
    scope: Option<String>,
    /// Bumped on every change of the document (autosave watches it).
    revision: u64,
    /// The revision of an evaluation requested and not yet accepted.
    in_flight: Option<u64>,
    /// Bumped when a change needs a new evaluation (not for moving nodes).
    eval_revision: u64,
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
            history: History::default(),
            scope: None,
            revision: 0,
            in_flight: None,
            eval_revision: 0,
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
    /// The problems that concern one node of the graph being edited.
    pub fn problems_of<'a>(&'a self, id: &'a str) -> impl Iterator<Item = &'a Problem> + 'a {
        self.problems.iter().filter(move |p| p.node.as_ref().is_some_and(|n| n.subgraph == self.scope && n.node == id))
    }
    /// The graph being edited: the main graph, or the subgraph opened in place.
    pub fn graph(&self) -> &Graph {
        self.document.graph_of(self.scope.as_deref()).unwrap_or(&self.document.graph)
    }
    /// The subgraph being edited in place (`None`: the main graph).
    pub fn scope(&self) -> Option<&str> {
        self.scope.as_deref()
    }
    /// Opens a subgraph to edit it in place (`None`: back to the main graph).
    pub fn enter(&mut self, scope: Option<String>) {
        let scope = scope.filter(|s| self.document.subgraph(s).is_some());
        if scope != self.scope {
            self.scope = scope;
            self.selected = None;
            self.structure += 1;
        }
    }
    /// Changes with every change of the document.
    pub fn revision(&self) -> u64 {
        self.revision
    }
    pub fn history(&self) -> &History {
        &self.history
    }
    /// Ends the current gesture: the next edit is a new undo step.
    pub fn seal_history(&mut self) {
        self.history.seal();
    }

    /// Undoes the last step; returns whether there was one.
    pub fn undo(&mut self) -> bool {
        let Some(label) = self.history.undo(&mut self.document) else { return false };
        self.message = Some(format!("undid {label}"));
        self.after_history_step();
        true
    }

    /// Redoes the last undone step; returns whether there was one.
    pub fn redo(&mut self) -> bool {
        let Some(label) = self.history.redo(&mut self.document) else { return false };
        self.message = Some(format!("redid {label}"));
        self.after_history_step();
        true
    }

    fn after_history_step(&mut self) {
        if self.scope.as_deref().is_some_and(|s| self.document.subgraph(s).is_none()) {
            self.scope = None;
        }
        if self.selected.as_deref().is_some_and(|id| self.graph().node(id).is_none()) {
            self.selected = None;
        }
        self.structure += 1;
        self.revision += 1;
        self.refresh();
    }
    pub fn snapshot(&self) -> Option<&Snapshot> {
        self.snapshot.as_ref()
    }
    /// The document changed since its last evaluation was requested, or one is still running.
    pub fn is_stale(&self) -> bool {
        self.stale || self.in_flight.is_some()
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
        // The selection after the edit: applied only if the edit is not refused.
        let mut selection = self.selected.clone();
        let structural = !matches!(edit, Edit::MoveNode { .. } | Edit::SetName { .. } | Edit::RenameSubgraph { .. });
        let (label, merge) = (edit.label(), edit.merge_key());
        // An opened document is taken as it is: its problems are shown, not refused.
        let is_replace = matches!(edit, Edit::Replace { .. });
        let checked = !is_replace;
        let scope = self.scope.clone();
        let main_only = || {
            if scope.is_some() {
                Err("open the main graph to do this (it works on the main graph's nodes)".to_owned())
            } else {
                Ok(())
            }
        };
        match edit {
            Edit::AddNode { node, from } => {
                let graph = scoped(&mut next, &scope)?;
                if graph.node(&node.id).is_some() {
                    return Err(format!("a node with id `{}` already exists", node.id));
                }
                let id = node.id.clone();
                graph.nodes.push(node);
                if let Some(from) = from {
                    graph.wires.push(Wire::new(&from, &id));
                }
                selection = Some(id);
            }
            Edit::RemoveNodes(ids) => {
                let graph = scoped(&mut next, &scope)?;
                if let Some(entry) = ids
                    .iter()
                    .find(|id| matches!(graph.node(id).map(|n| &n.kind), Some(NodeKind::Root | NodeKind::Input)))
                {
                    return Err(format!("`{entry}` is where this graph starts; it stays"));
                }
                graph.nodes.retain(|n| !ids.contains(&n.id));
                graph.wires.retain(|w| !ids.contains(&w.from) && !ids.contains(&w.to));
                if selection.as_ref().is_some_and(|s| ids.contains(s)) {
                    selection = None;
                }
            }
            Edit::Connect { from, to } => {
                let graph = scoped(&mut next, &scope)?;
                if graph.wires.iter().any(|w| w.from == from && w.to == to) {
                    return Err(format!("`{from}` is already wired to `{to}`"));
                }
                graph.wires.push(Wire::new(&from, &to));
            }
            Edit::Disconnect { from, to } => {
                scoped(&mut next, &scope)?.wires.retain(|w| !(w.from == from && w.to == to))
            }
            Edit::MoveNode { id, position } => {
                if let Some(n) = scoped(&mut next, &scope)?.nodes.iter_mut().find(|n| n.id == id) {
                    n.position = position;
                }
            }
            Edit::SetKind { id, mut kind } => {
                if let Some((label, _)) =
                    kind.numbers_mut().into_iter().find(|(_, n)| n.as_const().is_some_and(|v| !v.is_finite()))
                {
                    return Err(format!("{label} of `{id}` must be a finite number"));
                }
                match scoped(&mut next, &scope)?.nodes.iter_mut().find(|n| n.id == id) {
                    Some(n) => n.kind = kind,
                    None => return Err(format!("no node `{id}`")),
                }
            }
            Edit::SetName { id, name } => {
                if let Some(n) = scoped(&mut next, &scope)?.nodes.iter_mut().find(|n| n.id == id) {
                    n.name = name.filter(|s| !s.trim().is_empty());
                }
            }
            Edit::Duplicate { ids, offset } => {
                let source = self.graph().clone();
                let mut renamed = std::collections::HashMap::new();
                let mut copies = Vec::new();
                for id in &ids {
                    let Some(original) = source.node(id) else { continue };
                    if matches!(original.kind, NodeKind::Root | NodeKind::Input) {
                        continue;
                    }
                    let mut copy = original.clone();
                    copy.id = counted_id(&mut self.next_id, scoped(&mut next, &scope)?, &original.id);
                    copy.position = [copy.position[0] + offset[0], copy.position[1] + offset[1]];
                    renamed.insert(id.clone(), copy.id.clone());
                    copies.push(copy);
                }
                let graph = scoped(&mut next, &scope)?;
                graph.nodes.extend(copies);
                graph.wires.extend(
                    source.wires.iter().filter_map(|w| Some(Wire::new(renamed.get(&w.from)?, renamed.get(&w.to)?))),
                );
            }
            Edit::SetSettings(settings) => {
                if !settings.min_size.is_finite() {
                    return Err("the minimum size must be a finite number".into());
                }
                next.settings = settings;
            }
            Edit::Replace { document, .. } => {
                next = *document;
                selection = None;
            }
            Edit::Group { ids, name, exposed } => {
                main_only()?;
                let grouped = refactor::group(&next, &ids, &name, &exposed)?;
                next = grouped.document;
                selection = Some(grouped.instance);
            }
            Edit::Ungroup(id) => {
                main_only()?;
                next = refactor::ungroup(&next, &id)?;
                selection = None;
            }
            Edit::Paste { text, offset } => {
                let fragment = refactor::read_fragment(&text)?;
                let (pasted, ids) = refactor::paste_fragment(&next, scope.as_deref(), &fragment, offset)?;
                next = pasted;
                selection = ids.first().cloned();
            }
            Edit::Import(library) => {
                if library.subgraphs.is_empty() {
                    return Err(format!("`{}` has no subgraphs to import", library.name));
                }
                next = refactor::import_subgraphs(&next, &library.subgraphs).0;
            }
            Edit::RenameSubgraph { id, name } => match next.subgraphs.iter_mut().find(|s| s.id == id) {
                Some(s) if !name.trim().is_empty() => s.name = name,
                Some(_) => return Err("a subgraph needs a name".into()),
                None => return Err(format!("no subgraph `{id}`")),
            },
            Edit::DeleteSubgraph(id) => {
                if refactor::instanced_anywhere(&next, &id) {
                    return Err(format!("`{id}` is still instanced; delete or ungroup its instances first"));
                }
                next.subgraphs.retain(|s| s.id != id);
            }
            Edit::RenameParam { subgraph, from, to } => next = refactor::rename_param(&next, &subgraph, &from, &to)?,
            Edit::RemoveParam { subgraph, name } => next = refactor::remove_param(&next, &subgraph, &name)?,
            Edit::MoveParam { subgraph, name, by } => next = refactor::move_param(&next, &subgraph, &name, by)?,
            Edit::SetParamDefault { default, .. } if !default.is_finite() => {
                return Err("a default must be a finite number".into());
            }
            Edit::SetParamDefault { subgraph, name, default } => {
                let param = next
                    .subgraphs
                    .iter_mut()
                    .find(|s| s.id == subgraph)
                    .and_then(|s| s.params.iter_mut().find(|p| p.name == name));
                param.ok_or_else(|| format!("no parameter `{name}` in `{subgraph}`"))?.default = default;
            }
            Edit::AddParam { default, .. } if !default.is_finite() => {
                return Err("a default must be a finite number".into());
            }
            Edit::AddParam { subgraph, name, default } => {
                let sub = next
                    .subgraphs
                    .iter_mut()
                    .find(|s| s.id == subgraph)
                    .ok_or_else(|| format!("no subgraph `{subgraph}`"))?;
                if !greeble_graph::validate::is_identifier(&name) || sub.params.iter().any(|p| p.name == name) {
                    return Err(format!("`{name}` cannot name a new parameter (taken, or not letters, digits and _)"));
                }
                sub.params.push(greeble_graph::ParamDef { name, default });
            }
        }
        let mut validated = None;
        if structural {
            let before: Vec<String> = self.problems.iter().filter(|p| p.is_error()).map(|p| p.to_string()).collect();
            let after = next.validate();
            if let Some(new_error) = after.iter().filter(|p| p.is_error()).find(|p| !before.contains(&p.to_string()))
                && checked
                && refuses(new_error)
            {
                return Err(format!("refused: {}", new_error.message));
            }
            self.structure += 1;
            validated = Some(after);
        }
        self.selected = selection;
        if is_replace {
            self.scope = None;
        }
        if next == self.document {
            return Ok(());
        }
        self.history.record(&self.document, &next, &label, merge);
        self.document = next;
        self.revision += 1;
        if self.scope.as_deref().is_some_and(|s| self.document.subgraph(s).is_none()) {
            self.scope = None;
        }
        if let Some(problems) = validated {
            self.problems = problems;
            self.mark_stale();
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

    /// A new node id for the graph being edited, based on `base` (`cube-7`).
    pub fn new_id(&mut self, base: &str) -> String {
        let graph = self.document.graph_of(self.scope.as_deref()).unwrap_or(&self.document.graph);
        counted_id(&mut self.next_id, graph, base)
    }

    /// Replaces the document with one read from JSON, as one undoable step
    /// (`label` names it). On any error the current document stays exactly as
    /// it was and the error is returned.
    pub fn open_json(&mut self, text: &str, label: &str) -> Result<(), String> {
        let document = Document::from_json(text).map_err(|e| e.to_string())?;
        self.replace(document, label);
        Ok(())
    }

    /// Replaces the document (undoably) and re-validates it.
    pub fn replace(&mut self, document: Document, label: &str) {
        self.apply(Edit::Replace { document: Box::new(document), label: label.to_owned() })
            .expect("replacing is never refused");
    }

    pub fn save_json(&self) -> String {
        self.document.to_json()
    }

    /// The last evaluated instances as a GLB (instanced layout).
    pub fn export_glb(&self) -> Result<Vec<u8>, String> {
        let snapshot = self
            .snapshot
            .as_ref()
            .filter(|s| s.revision == self.eval_revision)
            .ok_or("the document changed since it was last evaluated")?;
        if self.problems.iter().any(Problem::is_error) {
            return Err("the document has errors; fix them before exporting".into());
        }
        let names: Vec<String> = snapshot.origins.iter().map(ToString::to_string).collect();
        let scene = greeble_gltf::Scene {
            name: &self.document.name,
            instances: &snapshot.evaluation.instances,
            origin_names: &names,
        };
        let mut bytes = Vec::new();
        greeble_gltf::gltf::write_glb(&scene, &Default::default(), &mut bytes).map_err(|e| e.to_string())?;
        Ok(bytes)
    }

    /// Re-validates and marks the document for evaluation.
    fn refresh(&mut self) {
        self.problems = self.document.validate();
        self.mark_stale();
    }

    /// Evaluates the document here and now if it changed. Returns whether it did.
    pub fn evaluate_if_stale(&mut self, now_ms: impl Fn() -> f64) -> bool {
        let Some(request) = self.take_request() else { return false };
        let outcome = greeble_worker::evaluate(&request.document, now_ms);
        self.accept(request.revision, outcome);
        true
    }

    /// Evaluates the current document here unless its evaluation is shown already (before an export).
    pub fn evaluate_current(&mut self, now_ms: impl Fn() -> f64) {
        if self.snapshot.as_ref().is_none_or(|s| s.revision != self.eval_revision) {
            self.mark_stale();
            self.evaluate_if_stale(now_ms);
        }
    }

    fn mark_stale(&mut self) {
        self.stale = true;
        self.eval_revision += 1;
    }

    /// The document to evaluate, when it changed since the last request.
    pub fn take_request(&mut self) -> Option<Request> {
        if !self.stale {
            return None;
        }
        self.stale = false;
        self.in_flight = Some(self.eval_revision);
        Some(Request { revision: self.eval_revision, document: self.document.clone() })
    }

    /// Forgets a request that will never be answered (the worker died): the
    /// document is evaluated again.
    pub fn abandon_request(&mut self) {
        if self.in_flight.take().is_some() {
            self.stale = true;
        }
    }

    /// Takes the outcome of evaluating `revision`. An outcome older than the
    /// one shown is dropped; its problems are kept only while the document
    /// is still that revision.
    pub fn accept(&mut self, revision: u64, outcome: greeble_worker::Outcome) {
        if self.in_flight.is_some_and(|r| r <= revision) {
            self.in_flight = None;
        }
        if self.snapshot.as_ref().is_some_and(|s| s.revision > revision) {
            return;
        }
        if revision == self.eval_revision {
            self.problems = outcome.problems;
        }
        // Without a result, the last good instances stay (the problems say why they are old).
        if let Some(evaluated) = outcome.evaluated {
            self.generation += 1;
            self.snapshot = Some(Snapshot {
                evaluation: Arc::new(evaluated.evaluation),
                generation: self.generation,
                origins: Arc::new(evaluated.origins),
                eval_ms: evaluated.eval_ms,
                revision,
            });
        }
    }

    /// A new instance of the subgraph `subgraph` (its parameters at their defaults).
    pub fn instance_node(&mut self, subgraph: &str, position: [f32; 2]) -> Option<Node> {
        let sub = self.document.subgraph(subgraph)?;
        let (base, name) = (sub.id.clone(), sub.name.clone());
        let id = self.new_id(&base);
        let kind = NodeKind::Instance(greeble_graph::InstanceNode { subgraph: base, params: Default::default() });
        Some(Node { id, name: Some(name), position, kind })
    }

    /// The instance origin of a node of the graph being edited, for highlighting.
    pub fn origin_of(&self, id: &str) -> Option<u32> {
        let snapshot = self.snapshot.as_ref()?;
        snapshot.origins.iter().position(|n| n.subgraph == self.scope && n.node == id).map(|o| o as u32)
    }
}

/// `stem-N` with N from the editor's counter (ids of new nodes never repeat
/// within a session, so an undone node's id is not reused by the next one),
/// skipping ids `graph` already has.
fn counted_id(next_id: &mut u64, graph: &Graph, base: &str) -> String {
    let stem = base.trim_end_matches(|c: char| c.is_ascii_digit() || c == '-');
    let stem = if stem.is_empty() { "node" } else { stem };
    loop {
        let id = format!("{stem}-{next_id}");
        *next_id += 1;
        if graph.node(&id).is_none() {
            return id;
        }
    }
}

/// The graph `scope` names in `next` (the editor keeps its scope valid, so
/// the error is for the impossible case, not a panic).
fn scoped<'d>(next: &'d mut Document, scope: &Option<String>) -> Result<&'d mut Graph, String> {
    next.graph_of_mut(scope.as_deref()).ok_or_else(|| "the subgraph being edited no longer exists".to_owned())
}

/// Errors that an edit may not introduce (the others, like an unconnected
/// node or a missing value, are normal while building a graph and are shown
/// as badges instead).
fn refuses(problem: &Problem) -> bool {
    let m = &problem.message;
    m.contains("cycle")
        || m.contains("cannot be wired")
        || m.contains("nothing can be wired into")
        || m.contains("wired to itself")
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
    pub const ALL: [Template; 6] =
        [Template::Cube, Template::Cylinder, Template::Sphere, Template::Values, Template::Random, Template::Done];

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
            Template::Values => (
                "values",
                NodeKind::Values(ValuesNode {
                    variable: "v".into(),
                    values: ValueList::List(vec![0.0.into(), 0.5.into()]),
                }),
            ),
            Template::Random => ("random", NodeKind::Random(RandomNode::default())),
            Template::Done => ("done", NodeKind::Done),
        };
        let id = editor.new_id(base);
        Node { id, name: None, position, kind }
    }
}
