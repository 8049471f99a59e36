//! The editor's state, without any UI, so that its logic is tested
//! natively: the one document, the graph being edited (the main graph or a
//! subgraph opened in place), the selection, the undo history, what the
//! artist is told, and the evaluation shown in the viewport.
//!
//! Every change to the document is an [`Edit`] applied by greeble-graph's
//! `Document::apply`; the editor only records it in the history and keeps
//! its revisions. [`Revisions`] is the one source of change: each consumer
//! (the graph view, the evaluation, autosave, the renderer) compares the
//! revision it last saw with the current one.

use std::collections::HashMap;
use std::sync::Arc;

use greeble::Evaluation;
use greeble_graph::{Document, Edit, EditError, Graph, Node, NodeKind, NodeRef, Problem};
use greeble_worker::{Limits, Outcome};

use crate::history::History;
use crate::notices::{Level, Notice, Notices};
use crate::selection::Selection;

/// Documents opened from links or files evaluate with at most this many
/// instances until the artist raises the budget (a browser tab runs out of
/// memory well before a document's largest allowed budget).
pub const DEFAULT_INSTANCE_ALLOWANCE: u64 = 4_000_000;

/// Counters that say what changed; each bumps when its part does.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Revisions {
    /// Any change of the document (autosave watches it).
    pub document: u64,
    /// Nodes or wires of the graph being edited, or which graph that is (the graph view rebuilds).
    pub structure: u64,
    /// What is placed may have changed (a new evaluation is needed).
    pub evaluation: u64,
}

/// What the viewport shows: one evaluation of one revision.
#[derive(Clone)]
pub struct Snapshot {
    pub evaluation: Arc<Evaluation>,
    /// For each instance origin, the document node that made it.
    pub origins: Arc<Vec<NodeRef>>,
    pub eval_ms: f64,
    /// The evaluation revision it shows (the renderer uploads by it).
    pub revision: u64,
    /// The meshes its mesh instances place (the evaluated document's
    /// assets, in order: the document may have changed since).
    pub meshes: Arc<Vec<Arc<greeble::MeshAsset>>>,
    /// The evaluated program's material table and each mesh's own material.
    pub materials: Arc<Materials>,
    /// How many instances each node made, for the node editor's labels.
    pub counts: Arc<NodeCounts>,
}

/// Instances made per node: by graph (`None`: the main graph, else the
/// subgraph's id), then by node id.
pub type NodeCounts = HashMap<Option<String>, HashMap<String, usize>>;

impl Snapshot {
    /// What an evaluation of revision `revision` shows, the instances
    /// placing `meshes`.
    pub fn new(evaluated: greeble_worker::Evaluated, revision: u64, meshes: Arc<Vec<Arc<greeble::MeshAsset>>>) -> Self {
        // Per node (a node of a subgraph has an origin per instance of it).
        let mut counts: NodeCounts = HashMap::new();
        for (node, &count) in evaluated.origins.iter().zip(&evaluated.origin_counts) {
            if count > 0 {
                let scope = counts.entry(node.subgraph.clone()).or_default();
                *scope.entry(node.node.clone()).or_insert(0) += count;
            }
        }
        Snapshot {
            counts: Arc::new(counts),
            evaluation: Arc::new(evaluated.evaluation),
            origins: Arc::new(evaluated.origins),
            eval_ms: evaluated.eval_ms,
            revision,
            meshes,
            materials: Arc::new(Materials { table: evaluated.materials, of_meshes: evaluated.mesh_materials }),
        }
    }
}

/// The materials an evaluation's instances refer to (see [`greeble::InstanceInfo::material`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Materials {
    pub table: Vec<greeble::Material>,
    pub of_meshes: Vec<greeble::Material>,
}

/// A document to evaluate elsewhere, its evaluation revision and its limits.
pub struct Request {
    pub revision: u64,
    pub document: Document,
    pub limits: Limits,
}

/// The editor's state.
pub struct Editor {
    document: Document,
    /// The problems of the current document: validation's, replaced by the
    /// evaluation's (which adds what only compiling and evaluating see) once
    /// that revision is evaluated.
    document_problems: Vec<Problem>,
    /// Typed fields that do not read (an expression like `0.2 *`): what the
    /// document holds is unchanged, and each such field is an error here
    /// until it is fixed, per (node, field).
    field_problems: Vec<(NodeRef, String, Problem)>,
    /// Every problem shown: the document's, then the fields'.
    problems: Vec<Problem>,
    /// A hash of the document as last saved or opened, to tell unsaved changes.
    saved: u64,
    snapshot: Option<Snapshot>,
    revisions: Revisions,
    /// The evaluation revision last handed out, and whether its answer is still awaited.
    requested: u64,
    in_flight: bool,
    /// The meshes of each revision handed out and not yet answered.
    requested_meshes: Vec<(u64, Arc<Vec<Arc<greeble::MeshAsset>>>)>,
    selection: Selection,
    notices: Notices,
    next_id: u64,
    history: History,
    /// The subgraph being edited in place, or `None` for the main graph.
    scope: Option<String>,
    /// The most instances an evaluation may make, whatever the document asks.
    allowance: u64,
}

impl Editor {
    pub fn new(document: Document) -> Editor {
        let problems = document.validate();
        let saved = content_hash(&document);
        Editor {
            document,
            document_problems: problems.clone(),
            field_problems: Vec::new(),
            problems,
            saved,
            snapshot: None,
            revisions: Revisions { document: 0, structure: 0, evaluation: 1 },
            requested: 0,
            in_flight: false,
            requested_meshes: Vec::new(),
            selection: Selection::default(),
            notices: Notices::default(),
            next_id: 1,
            history: History::default(),
            scope: None,
            allowance: DEFAULT_INSTANCE_ALLOWANCE,
        }
    }

    pub fn document(&self) -> &Document {
        &self.document
    }
    pub fn problems(&self) -> &[Problem] {
        &self.problems
    }
    /// Sets the fields of node `node` (of the graph being edited) that do not
    /// read, as (field label, why); an empty list clears them.
    pub fn set_field_problems(&mut self, node: &str, fields: Vec<(String, String)>) {
        let at = NodeRef::new(self.scope.as_deref(), node);
        let kept = self.field_problems.iter().filter(|(n, _, _)| *n != at).cloned();
        let new = fields.into_iter().map(|(field, why)| {
            let message = format!("{field}: {why} (not applied)");
            let problem = Problem::error(greeble_graph::ProblemKind::Expression, Some(at.clone()), message);
            (at.clone(), field, problem)
        });
        let next: Vec<_> = kept.chain(new).collect();
        if next != self.field_problems {
            self.field_problems = next;
            self.combine_problems();
        }
    }

    /// Whether a field of `node` holds text that does not read.
    pub fn has_field_problem(&self, node: &str) -> bool {
        self.field_problems.iter().any(|(n, _, _)| n.subgraph.as_deref() == self.scope() && n.node == node)
    }

    fn set_document_problems(&mut self, problems: Vec<Problem>) {
        self.document_problems = problems;
        self.combine_problems();
    }

    fn combine_problems(&mut self) {
        // Fields of nodes that are gone no longer matter.
        let doc = &self.document;
        self.field_problems
            .retain(|(n, _, _)| doc.graph_of(n.subgraph.as_deref()).is_some_and(|g| g.node(&n.node).is_some()));
        let mut all = self.document_problems.clone();
        all.extend(self.field_problems.iter().map(|(_, _, p)| p.clone()));
        greeble_graph::problem::sort_for_display(&mut all);
        self.problems = all;
    }

    /// Whether the document changed since it was last saved or opened.
    pub fn has_unsaved_changes(&self) -> bool {
        content_hash(&self.document) != self.saved
    }

    /// The document as it is now counts as saved.
    pub fn mark_saved(&mut self) {
        self.saved = content_hash(&self.document);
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
    pub fn revisions(&self) -> Revisions {
        self.revisions
    }
    pub fn history(&self) -> &History {
        &self.history
    }
    pub fn selection(&self) -> &Selection {
        &self.selection
    }
    /// The selection, to change it (clicks, box selection, picking).
    pub fn selection_mut(&mut self) -> &mut Selection {
        &mut self.selection
    }
    /// The notice to show now.
    pub fn notice(&self) -> Option<&Notice> {
        self.notices.current(self.revisions.document)
    }
    /// Tells the artist something (until the document next changes).
    pub fn notify(&mut self, level: Level, text: impl Into<String>) {
        self.notices.post(level, text, self.revisions.document);
    }
    pub fn dismiss_notice(&mut self) {
        self.notices.dismiss();
    }
    /// The most instances an evaluation may make here.
    pub fn allowance(&self) -> u64 {
        self.allowance
    }
    /// Lets evaluations make up to `instances` (the artist raised the budget).
    pub fn allow_instances(&mut self, instances: u64) {
        if instances != self.allowance {
            self.allowance = instances;
            self.revisions.evaluation += 1;
        }
    }

    /// Opens a subgraph to edit it in place (`None`: back to the main graph).
    pub fn enter(&mut self, scope: Option<String>) {
        let scope = scope.filter(|s| self.document.subgraph(s).is_some());
        if scope != self.scope {
            self.scope = scope;
            self.selection.clear();
            self.revisions.structure += 1;
        }
    }

    /// Ends the current gesture: the next edit is a new undo step.
    pub fn seal_history(&mut self) {
        self.history.seal();
    }

    /// Undoes the last step; returns whether there was one.
    pub fn undo(&mut self) -> bool {
        let Some(label) = self.history.undo(&mut self.document) else { return false };
        self.after_history_step();
        self.notify(Level::Info, format!("undid {label}"));
        true
    }

    /// Redoes the last undone step; returns whether there was one.
    pub fn redo(&mut self) -> bool {
        let Some(label) = self.history.redo(&mut self.document) else { return false };
        self.after_history_step();
        self.notify(Level::Info, format!("redid {label}"));
        true
    }

    fn after_history_step(&mut self) {
        if self.scope.as_deref().is_some_and(|s| self.document.subgraph(s).is_none()) {
            self.scope = None;
        }
        let graph = self.document.graph_of(self.scope.as_deref()).unwrap_or(&self.document.graph);
        self.selection.retain_existing(graph);
        let problems = self.document.validate();
        self.set_document_problems(problems);
        self.revisions.document += 1;
        self.revisions.structure += 1;
        self.revisions.evaluation += 1;
    }

    pub fn snapshot(&self) -> Option<&Snapshot> {
        self.snapshot.as_ref()
    }
    /// The document changed since its last evaluation was requested, or one is still running.
    pub fn is_stale(&self) -> bool {
        self.requested != self.revisions.evaluation || self.in_flight
    }
    /// Whether the snapshot shows an older document than the current one
    /// (still evaluating, or the current one does not evaluate).
    pub fn shows_older_result(&self) -> bool {
        self.snapshot.as_ref().is_some_and(|s| s.revision != self.revisions.evaluation)
    }

    /// Why the viewport does not show the document as it is, naming the
    /// node; `None` while it does (or while a newer result is on its way).
    pub fn stale_reason(&self) -> Option<String> {
        if self.shows_older_result() && !self.is_stale() {
            let reason = match self.document_problems.iter().find(|p| p.is_error()) {
                Some(problem) => self.describe(problem),
                None => "the document has changed".to_owned(),
            };
            return Some(format!("Showing the last good result: {reason}"));
        }
        let (_, _, problem) = self.field_problems.first()?;
        Some(format!("Showing the value before the edit: {}", self.describe(problem)))
    }

    /// A problem in words for the artist: the node by its name, then what is wrong.
    fn describe(&self, problem: &Problem) -> String {
        let Some(at) = &problem.node else { return problem.message.clone() };
        let label = self.document.label_of(at);
        match &at.subgraph {
            Some(subgraph) => format!("{label} (in {subgraph}): {}", problem.message),
            None => format!("{label}: {}", problem.message),
        }
    }

    /// Applies an edit to the graph being edited. An edit that would make
    /// the graph meaningless (a cycle, a wire into the root) is refused with
    /// the reason, and nothing changes.
    pub fn apply(&mut self, edit: Edit) -> Result<(), EditError> {
        let (label, merge) = (edit.label(), edit.merge_key());
        let replaced = matches!(edit, Edit::Replace { .. });
        let applied = self.document.apply(edit, self.scope.as_deref(), &self.problems)?;
        if let Some(select) = applied.select {
            self.selection.set(select);
        }
        if replaced {
            self.scope = None;
        }
        if applied.document == self.document {
            return Ok(());
        }
        self.history.record(&self.document, &applied.document, &label, merge);
        self.document = applied.document;
        self.revisions.document += 1;
        if self.scope.as_deref().is_some_and(|s| self.document.subgraph(s).is_none()) {
            self.scope = None;
        }
        if applied.changes.structure || applied.changes.replaced || applied.changes.library {
            self.revisions.structure += 1;
        }
        if let Some(problems) = applied.problems {
            self.set_document_problems(problems);
        }
        if applied.changes.needs_evaluation() {
            self.revisions.evaluation += 1;
        }
        let graph = self.document.graph_of(self.scope.as_deref()).unwrap_or(&self.document.graph);
        self.selection.retain_existing(graph);
        if applied.changes.structure && !replaced {
            self.notify(Level::Info, applied.summary);
        }
        Ok(())
    }

    /// Applies an edit, telling the artist why when it is refused.
    pub fn apply_or_report(&mut self, edit: Edit) -> bool {
        match self.apply(edit) {
            Ok(()) => true,
            Err(reason) => {
                self.notify(Level::Error, reason.to_string());
                false
            }
        }
    }

    /// A new node id for the graph being edited, based on `base` (`cube-7`).
    /// Ids never repeat within a session, so an undone node's id (and its
    /// random streams) is not reused by the next node.
    pub fn new_id(&mut self, base: &str) -> String {
        let graph = self.document.graph_of(self.scope.as_deref()).unwrap_or(&self.document.graph);
        let stem = base.trim_end_matches(|c: char| c.is_ascii_digit() || c == '-');
        let stem = if stem.is_empty() { "node" } else { stem };
        loop {
            let id = format!("{stem}-{}", self.next_id);
            self.next_id += 1;
            if graph.node(&id).is_none() {
                return id;
            }
        }
    }

    /// Replaces the document with one read from JSON, as one undoable step
    /// (`label` names it). On any error the current document stays exactly as
    /// it was and the error is returned.
    pub fn open_json(&mut self, text: &str, label: &str) -> Result<(), greeble_graph::LoadError> {
        let document = Document::from_json(text)?;
        self.replace(document, label);
        self.mark_saved();
        Ok(())
    }

    /// Replaces the document (undoably).
    pub fn replace(&mut self, document: Document, label: &str) {
        let edit = Edit::Replace { document: Box::new(document), label: label.to_owned() };
        if let Err(e) = self.apply(edit) {
            // Replacing is never refused (opened documents are taken as they are).
            self.notify(Level::Error, e.to_string());
        }
    }

    pub fn save_json(&self) -> String {
        self.document.to_json()
    }

    /// The evaluation of the current document, when the viewport shows it.
    pub fn current_evaluation(&self) -> Option<&Snapshot> {
        self.snapshot.as_ref().filter(|s| s.revision == self.revisions.evaluation)
    }

    /// Evaluates the document here and now if it changed (tests, and the
    /// browser when it gives no worker). Returns whether it did.
    pub fn evaluate_if_stale(&mut self, now_ms: impl Fn() -> f64) -> bool {
        let Some(request) = self.take_request() else { return false };
        let outcome = greeble_worker::evaluate(&request.document, &request.limits, now_ms, None);
        self.accept(request.revision, outcome);
        true
    }

    /// The document to evaluate, when it changed since the last request.
    pub fn take_request(&mut self) -> Option<Request> {
        if self.requested == self.revisions.evaluation {
            return None;
        }
        self.requested = self.revisions.evaluation;
        self.in_flight = true;
        // Answers arrive in order and a newer one replaces an older, so a few entries suffice.
        let meshes = Arc::new(self.document.assets.iter().map(|a| a.mesh().clone()).collect());
        self.requested_meshes.retain(|(r, _)| self.requested - r < 8);
        self.requested_meshes.push((self.requested, meshes));
        let limits = Limits { max_instances: Some(self.allowance), ..Limits::default() };
        Some(Request { revision: self.requested, document: self.document.clone(), limits })
    }

    /// Takes the outcome of evaluating `revision`. An outcome older than the
    /// one shown is dropped; its problems replace the document's only while
    /// the document is still that revision. Without instances (errors, a
    /// stopped evaluation), the last good instances stay.
    pub fn accept(&mut self, revision: u64, outcome: Outcome) {
        if revision == self.requested {
            self.in_flight = false;
        }
        if self.snapshot.as_ref().is_some_and(|s| s.revision > revision) {
            return;
        }
        if revision == self.revisions.evaluation {
            self.set_document_problems(outcome.problems);
        }
        let meshes = self.requested_meshes.iter().find(|(r, _)| *r == revision).map(|(_, m)| m.clone());
        self.requested_meshes.retain(|(r, _)| *r > revision);
        if let Some(evaluated) = outcome.evaluated {
            let meshes =
                meshes.unwrap_or_else(|| Arc::new(self.document.assets.iter().map(|a| a.mesh().clone()).collect()));
            self.snapshot = Some(Snapshot::new(evaluated, revision, meshes));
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

    /// Imports a mesh file's meshes as assets, one undoable step; returns
    /// what was added (names), or why nothing was (the document is unchanged).
    pub fn import_mesh(
        &mut self,
        file_name: &str,
        bytes: &[u8],
        grouping: greeble_import::Grouping,
    ) -> Result<Vec<String>, String> {
        let assets = greeble_import::read_assets(file_name, bytes, grouping)
            .map_err(|e| format!("Cannot import {file_name}: {e}. Your document is unchanged."))?;
        let before = self.document.assets.len();
        self.apply(Edit::AddAssets(assets)).map_err(|e| format!("Cannot import {file_name}: {e}"))?;
        Ok(self.document.assets[before..]
            .iter()
            .map(|a| format!("{} ({} triangles)", a.name, a.triangle_count()))
            .collect())
    }

    /// How many instances a node of the graph being edited made in the
    /// evaluation shown (`None`: none).
    pub fn instance_count(&self, id: &str) -> Option<usize> {
        self.snapshot.as_ref()?.counts.get(&self.scope)?.get(id).copied()
    }

    /// The instance origin of a node of the graph being edited, for highlighting.
    pub fn origin_of(&self, id: &str) -> Option<u32> {
        let snapshot = self.snapshot.as_ref()?;
        snapshot.origins.iter().position(|n| n.subgraph == self.scope && n.node == id).map(|o| o as u32)
    }
}

/// A hash of what a document holds, to tell whether it changed: its
/// compact JSON without the assets' geometry, which edits never change in
/// place (an asset's geometry is shared by every copy, so its address
/// stands for it, and hashing megabytes of meshes every frame is avoided).
fn content_hash(document: &Document) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut hasher = std::collections::hash_map::DefaultHasher::new();
    let bare = Document { assets: Vec::new(), ..document.clone() };
    bare.to_compact_json().hash(&mut hasher);
    for asset in &document.assets {
        (&asset.id, &asset.name, &asset.source, Arc::as_ptr(asset.mesh()) as usize).hash(&mut hasher);
    }
    hasher.finish()
}
