//! Every change an artist can make to a document, as data ([`Edit`]), and
//! the one place they are applied ([`Document::apply`]).
//!
//! Applying never changes the document it is given: it returns the next
//! document with what changed ([`Changes`]), the nodes to select
//! afterwards, a summary for people, and the next document's problems
//! when the edit could change them. An edit that would make the graph
//! meaningless in a way it was not before (a cycle, a wire into a root) is
//! refused with the problem it would add ([`EditError::Refused`]); the
//! others (an unconnected node, a value not yet flowing) are normal while
//! building and are reported, not refused. Edits act on one graph: the main
//! graph, or the subgraph named by `scope`.

use std::collections::HashSet;

use crate::asset::Asset;
use crate::document::{Document, Graph, Node, NodeKind, ParamDef, Settings, Wire};
use crate::problem::Problem;
use crate::refactor::{self, Exposed, RefactorError};

/// One user action on the document.
#[derive(Clone, Debug, PartialEq)]
pub enum Edit {
    /// Adds a node; with `from`, also wires it below that node; with `to`,
    /// also wires it above that node (a wire dropped from an input pin).
    AddNode {
        node: Node,
        from: Option<String>,
        to: Option<String>,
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
    /// Removes several wires at once (all the wires of a pin).
    Unwire(Vec<Wire>),
    /// Moves nodes in the graph view (no re-evaluation needed).
    MoveNodes(Vec<(String, [f32; 2])>),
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
    /// Renames the document.
    SetDocumentName(String),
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
    /// Adds imported meshes to the document's assets (ids made unique).
    AddAssets(Vec<Asset>),
    /// Removes an asset no detail places.
    RemoveAsset(String),
    /// Gives every detail that places the asset `id` the shape `with`, then
    /// removes the asset: deleting a mesh that is in use, in one step.
    ReplaceAsset {
        id: String,
        with: crate::document::ShapeRef,
    },
    RenameAsset {
        id: String,
        name: String,
    },
    /// Puts nodes of the graph being edited in a new frame.
    AddFrame {
        title: String,
        nodes: Vec<String>,
    },
    /// Retitles or recolours a frame.
    SetFrame {
        id: String,
        title: String,
        color: crate::material::Srgb,
    },
    /// Removes a frame; its nodes stay where they are.
    RemoveFrame(String),
    AddComment {
        text: String,
        position: [f32; 2],
    },
    SetComment {
        id: String,
        text: String,
    },
    MoveComment {
        id: String,
        position: [f32; 2],
    },
    RemoveComment(String),
}

impl Edit {
    /// What the step is called in the Edit menu ("Undo move").
    pub fn label(&self) -> String {
        match self {
            Edit::AddNode { node, .. } => format!("add {}", node.label()),
            Edit::RemoveNodes(ids) if ids.len() == 1 => format!("delete {}", ids[0]),
            Edit::RemoveNodes(ids) => format!("delete {} nodes", ids.len()),
            Edit::Connect { from, to } => format!("wire {from} to {to}"),
            Edit::Disconnect { from, to } => format!("unwire {from} from {to}"),
            Edit::Unwire(wires) if wires.len() == 1 => format!("unwire {} from {}", wires[0].from, wires[0].to),
            Edit::Unwire(wires) => format!("remove {} wires", wires.len()),
            Edit::MoveNodes(_) => "move".into(),
            Edit::SetKind { id, .. } => format!("edit {id}"),
            Edit::SetName { id, .. } => format!("rename {id}"),
            Edit::Duplicate { .. } => "duplicate".into(),
            Edit::SetSettings(_) => "settings".into(),
            Edit::SetDocumentName(_) => "rename the document".into(),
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
            Edit::AddAssets(assets) if assets.len() == 1 => format!("import {}", assets[0].name),
            Edit::AddAssets(assets) => format!("import {} meshes", assets.len()),
            Edit::RemoveAsset(id) => format!("delete mesh {id}"),
            Edit::ReplaceAsset { id, with } => format!("replace mesh {id} by {with}"),
            Edit::RenameAsset { .. } => "rename mesh".into(),
            Edit::AddFrame { .. } => "frame nodes".into(),
            Edit::SetFrame { .. } => "edit frame".into(),
            Edit::RemoveFrame(_) => "remove frame".into(),
            Edit::AddComment { .. } => "add comment".into(),
            Edit::SetComment { .. } => "edit comment".into(),
            Edit::MoveComment { .. } => "move comment".into(),
            Edit::RemoveComment(_) => "remove comment".into(),
        }
    }

    /// Edits of one gesture (dragging a value, typing in a field, moving
    /// nodes) share a key and merge into one undo step.
    pub fn merge_key(&self) -> Option<String> {
        match self {
            Edit::MoveNodes(_) => Some("move".into()),
            Edit::SetKind { id, .. } => Some(format!("kind {id}")),
            Edit::SetName { id, .. } => Some(format!("name {id}")),
            Edit::SetSettings(_) => Some("settings".into()),
            Edit::SetDocumentName(_) => Some("document name".into()),
            Edit::SetParamDefault { subgraph, name, .. } => Some(format!("default {subgraph} {name}")),
            Edit::RenameSubgraph { id, .. } => Some(format!("subgraph name {id}")),
            Edit::RenameAsset { id, .. } => Some(format!("asset name {id}")),
            Edit::SetFrame { id, .. } => Some(format!("frame {id}")),
            Edit::SetComment { id, .. } => Some(format!("comment {id}")),
            Edit::MoveComment { id, .. } => Some(format!("move comment {id}")),
            _ => None,
        }
    }
}

/// What an applied edit changed, so that each consumer does only the work
/// its part needs (the graph view rebuilds on `structure`, the evaluation
/// runs on [`Changes::needs_evaluation`], autosave on any change).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Changes {
    /// Nodes or wires were added or removed.
    pub structure: bool,
    /// What some node does changed.
    pub parameters: bool,
    /// Only where nodes are drawn changed.
    pub layout: bool,
    /// Labels and names changed (nothing placed changes).
    pub names: bool,
    pub settings: bool,
    /// Subgraphs were added, removed or changed.
    pub library: bool,
    /// Assets were added, removed or renamed.
    pub assets: bool,
    /// The whole document was replaced.
    pub replaced: bool,
}

impl Changes {
    /// Whether what is placed may have changed.
    pub fn needs_evaluation(&self) -> bool {
        self.structure || self.parameters || self.settings || self.library || self.assets || self.replaced
    }
    /// Whether the document's problems may have changed.
    pub fn needs_validation(&self) -> bool {
        self.needs_evaluation()
    }
    /// Whether anything changed at all.
    pub fn any(&self) -> bool {
        self.needs_evaluation() || self.layout || self.names
    }
}

/// The result of [`Document::apply`].
#[derive(Clone, Debug)]
pub struct Applied {
    pub document: Document,
    pub changes: Changes,
    /// The nodes to select afterwards; `None` leaves the selection alone.
    pub select: Option<Vec<String>>,
    /// The next document's problems, when the edit could change them.
    pub problems: Option<Vec<Problem>>,
    /// What happened, for people ("deleted cube-1 and cube-2").
    pub summary: String,
}

/// Why an edit was not applied; the document stays as it was.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EditError {
    /// The edit would add this problem, which makes the graph meaningless.
    #[error("refused: {}", .0.message)]
    Refused(Box<Problem>),
    #[error("open the main graph to do this (it works on the main graph's nodes)")]
    MainGraphOnly,
    #[error("the subgraph being edited no longer exists")]
    NoScope,
    #[error("no node `{0}`")]
    NoSuchNode(String),
    #[error("no frame `{0}`")]
    NoSuchFrame(String),
    #[error("no comment `{0}`")]
    NoSuchComment(String),
    #[error("select the nodes to put in a frame first")]
    NothingToFrame,
    #[error("a node with id `{0}` already exists")]
    IdTaken(String),
    #[error("`{0}` is where this graph starts; it stays")]
    EntryStays(String),
    #[error("`{from}` is already wired to `{to}`")]
    AlreadyWired { from: String, to: String },
    #[error("{what} must be a finite number")]
    NotFinite { what: String },
    #[error("`{0}` has no subgraphs to import")]
    NothingToImport(String),
    #[error("a subgraph needs a name")]
    EmptyName,
    #[error("no subgraph `{0}`")]
    NoSuchSubgraph(String),
    #[error("`{0}` is still instanced; delete or ungroup its instances first")]
    StillInstanced(String),
    #[error("`{0}` cannot name a new parameter (taken, or not letters, digits and _)")]
    BadParameterName(String),
    #[error("no parameter `{name}` in `{subgraph}`")]
    NoSuchParameter { subgraph: String, name: String },
    #[error("no mesh `{0}`")]
    NoSuchAsset(String),
    #[error("the mesh `{id}` is placed by {}; give them another shape first", .nodes.join(", "))]
    AssetInUse { id: String, nodes: Vec<String> },
    /// A text longer than a document may hold ([`crate::MAX_TEXT_CHARS`]).
    #[error("refused: {0}")]
    TooLong(String),
    #[error(transparent)]
    Refactor(#[from] RefactorError),
}

/// The texts `edit` writes into the document (names, ids, titles, notes, a
/// node's fields) as JSON, for the bounds that loading applies
/// ([`crate::json::overlong_text`]); `None` for the edits that bring no new
/// text, or whose text was read as a document (Replace, Import, Paste).
fn texts_brought_by(edit: &Edit) -> Option<serde_json::Value> {
    use serde_json::json;
    Some(match edit {
        Edit::AddNode { node, .. } => crate::json::node_value(node),
        Edit::SetKind { id, kind } => {
            crate::json::node_value(&Node { id: id.clone(), name: None, position: [0.0; 2], kind: kind.clone() })
        }
        Edit::SetName { name: Some(name), .. }
        | Edit::SetDocumentName(name)
        | Edit::RenameSubgraph { name, .. }
        | Edit::RenameParam { to: name, .. }
        | Edit::AddParam { name, .. }
        | Edit::RenameAsset { name, .. } => json!({ "name": name }),
        Edit::Group { name, exposed, .. } => {
            json!({ "name": name, "params": exposed.iter().map(|e| &e.name).collect::<Vec<_>>() })
        }
        Edit::AddFrame { title, .. } | Edit::SetFrame { title, .. } => json!({ "title": title }),
        Edit::AddComment { text, .. } | Edit::SetComment { text, .. } => json!({ "text": text }),
        Edit::AddAssets(assets) => {
            json!({ "assets": assets.iter().map(|a| json!({ "id": a.id, "name": a.name, "source": a.source })).collect::<Vec<_>>() })
        }
        _ => return None,
    })
}

/// The errors of `after` that `before` did not have (compared by kind and node).
pub fn new_errors<'a>(before: &'a [Problem], after: &'a [Problem]) -> impl Iterator<Item = &'a Problem> + 'a {
    let known: HashSet<_> = before.iter().filter(|p| p.is_error()).map(Problem::identity).collect();
    after.iter().filter(move |p| p.is_error() && !known.contains(&p.identity()))
}

impl Document {
    /// Applies `edit` to the graph `scope` names (`None`: the main graph).
    /// `problems` are this document's current problems (to tell which
    /// problems an edit adds).
    pub fn apply(&self, edit: Edit, scope: Option<&str>, problems: &[Problem]) -> Result<Applied, EditError> {
        let mut next = self.clone();
        let mut changes = Changes::default();
        let mut select = None;
        let mut summary = edit.label();
        let main_only = || if scope.is_some() { Err(EditError::MainGraphOnly) } else { Ok(()) };
        // An opened document is taken as it is: its problems are shown, not refused.
        let checked = !matches!(edit, Edit::Replace { .. });
        if let Some((message, _)) = texts_brought_by(&edit).as_ref().and_then(crate::json::overlong_text) {
            return Err(EditError::TooLong(message));
        }
        match edit {
            Edit::AddNode { node, from, to } => {
                let graph = scoped(&mut next, scope)?;
                if graph.node(&node.id).is_some() {
                    return Err(EditError::IdTaken(node.id));
                }
                if let Some(missing) = [&from, &to].into_iter().flatten().find(|id| graph.node(id).is_none()) {
                    return Err(EditError::NoSuchNode(missing.clone()));
                }
                let id = node.id.clone();
                graph.nodes.push(node);
                if let Some(from) = from {
                    graph.wires.push(Wire::new(&from, &id));
                }
                if let Some(to) = to {
                    graph.wires.push(Wire::new(&id, &to));
                }
                select = Some(vec![id]);
                changes.structure = true;
            }
            Edit::RemoveNodes(ids) => {
                let graph = scoped(&mut next, scope)?;
                let gone: HashSet<&str> = ids.iter().map(String::as_str).collect();
                if let Some(entry) = graph
                    .nodes
                    .iter()
                    .find(|n| gone.contains(n.id.as_str()) && matches!(n.kind, NodeKind::Root | NodeKind::Input))
                {
                    return Err(EditError::EntryStays(entry.id.clone()));
                }
                let removed: Vec<String> =
                    graph.nodes.iter().filter(|n| gone.contains(n.id.as_str())).map(|n| n.label().to_owned()).collect();
                graph.remove_nodes(&gone);
                summary = format!("deleted {}", list_for_people(&removed));
                select = Some(Vec::new());
                changes.structure = true;
            }
            Edit::Connect { from, to } => {
                let graph = scoped(&mut next, scope)?;
                for id in [&from, &to] {
                    if graph.node(id).is_none() {
                        return Err(EditError::NoSuchNode(id.clone()));
                    }
                }
                if graph.wires.iter().any(|w| w.from == from && w.to == to) {
                    return Err(EditError::AlreadyWired { from, to });
                }
                graph.wires.push(Wire::new(&from, &to));
                changes.structure = true;
            }
            Edit::Disconnect { from, to } => {
                let graph = scoped(&mut next, scope)?;
                summary = format!("removed the wire from {} to {}", label_in(graph, &from), label_in(graph, &to));
                graph.wires.retain(|w| !(w.from == from && w.to == to));
                changes.structure = true;
            }
            Edit::Unwire(wires) => {
                let gone: HashSet<(&str, &str)> = wires.iter().map(|w| (w.from.as_str(), w.to.as_str())).collect();
                let graph = scoped(&mut next, scope)?;
                graph.wires.retain(|w| !gone.contains(&(w.from.as_str(), w.to.as_str())));
                summary = match wires.as_slice() {
                    [one] => {
                        format!("removed the wire from {} to {}", label_in(graph, &one.from), label_in(graph, &one.to))
                    }
                    many => format!("removed {} wires", many.len()),
                };
                changes.structure = true;
            }
            Edit::MoveNodes(moves) => {
                let graph = scoped(&mut next, scope)?;
                let index: std::collections::HashMap<&str, usize> =
                    graph.nodes.iter().enumerate().map(|(i, n)| (n.id.as_str(), i)).collect();
                let mut targets = Vec::with_capacity(moves.len());
                for (id, position) in &moves {
                    finite_position(position, || format!("the position of `{id}`"))?;
                    targets.push((
                        index.get(id.as_str()).copied().ok_or_else(|| EditError::NoSuchNode(id.clone()))?,
                        *position,
                    ));
                }
                for (i, position) in targets {
                    graph.nodes[i].position = position;
                }
                changes.layout = true;
            }
            Edit::SetKind { id, mut kind } => {
                if let Some((label, _)) =
                    kind.numbers_mut().into_iter().find(|(_, n)| n.as_const().is_some_and(|v| !v.is_finite()))
                {
                    return Err(EditError::NotFinite { what: format!("{label} of `{id}`") });
                }
                match scoped(&mut next, scope)?.nodes.iter_mut().find(|n| n.id == id) {
                    Some(n) => n.kind = kind,
                    None => return Err(EditError::NoSuchNode(id)),
                }
                changes.parameters = true;
            }
            Edit::AddFrame { title, nodes } => {
                let graph = scoped(&mut next, scope)?;
                if let Some(missing) = nodes.iter().find(|id| graph.node(id).is_none()) {
                    return Err(EditError::NoSuchNode(missing.clone()));
                }
                let mut seen = HashSet::new();
                let nodes: Vec<String> = nodes.into_iter().filter(|n| seen.insert(n.clone())).collect();
                if nodes.is_empty() {
                    return Err(EditError::NothingToFrame);
                }
                // The new frame takes its nodes from their old frames.
                let color = crate::document::frame_color();
                graph.add_frames(vec![crate::document::Frame { id: String::new(), title, color, nodes }]);
                changes.layout = true;
            }
            Edit::SetFrame { id, title, color } => {
                let frame = scoped(&mut next, scope)?.frames.iter_mut().find(|f| f.id == id);
                let frame = frame.ok_or(EditError::NoSuchFrame(id))?;
                (frame.title, frame.color) = (title, color);
                changes.names = true;
            }
            Edit::RemoveFrame(id) => {
                if !remove_by_id(&mut scoped(&mut next, scope)?.frames, &id, |f| &f.id) {
                    return Err(EditError::NoSuchFrame(id));
                }
                changes.layout = true;
            }
            Edit::AddComment { text, position } => {
                finite_position(&position, || "the comment's position".into())?;
                let graph = scoped(&mut next, scope)?;
                let id = graph.organisation_id("comment");
                graph.comments.push(crate::document::Comment { id, text, position });
                changes.layout = true;
            }
            Edit::SetComment { id, text } => {
                let comment = scoped(&mut next, scope)?.comments.iter_mut().find(|c| c.id == id);
                comment.ok_or(EditError::NoSuchComment(id))?.text = text;
                changes.names = true;
            }
            Edit::MoveComment { id, position } => {
                finite_position(&position, || format!("the position of `{id}`"))?;
                let comment = scoped(&mut next, scope)?.comments.iter_mut().find(|c| c.id == id);
                comment.ok_or(EditError::NoSuchComment(id))?.position = position;
                changes.layout = true;
            }
            Edit::RemoveComment(id) => {
                if !remove_by_id(&mut scoped(&mut next, scope)?.comments, &id, |c| &c.id) {
                    return Err(EditError::NoSuchComment(id));
                }
                changes.layout = true;
            }
            Edit::SetName { id, name } => {
                match scoped(&mut next, scope)?.nodes.iter_mut().find(|n| n.id == id) {
                    Some(n) => n.name = name.filter(|s| !s.trim().is_empty()),
                    None => return Err(EditError::NoSuchNode(id)),
                }
                changes.names = true;
            }
            Edit::Duplicate { ids, offset } => {
                let graph = scoped(&mut next, scope)?;
                let mut taken: HashSet<String> = graph.nodes.iter().map(|n| n.id.clone()).collect();
                let wanted: HashSet<&str> = ids.iter().map(String::as_str).collect();
                let mut renamed = std::collections::HashMap::new();
                let (mut originals, mut copies) = (Vec::new(), Vec::new());
                for original in graph.nodes.iter().filter(|n| wanted.contains(n.id.as_str())) {
                    if matches!(original.kind, NodeKind::Root | NodeKind::Input) {
                        continue;
                    }
                    let mut copy = original.clone();
                    copy.id = fresh_id(&original.id, |c| taken.contains(c));
                    taken.insert(copy.id.clone());
                    copy.position = [copy.position[0] + offset[0], copy.position[1] + offset[1]];
                    renamed.insert(original.id.clone(), copy.id.clone());
                    originals.push(original.id.clone());
                    copies.push(copy);
                }
                let wires: Vec<Wire> = graph
                    .wires
                    .iter()
                    .filter_map(|w| Some(Wire::new(renamed.get(&w.from)?, renamed.get(&w.to)?)))
                    .collect();
                select = Some(copies.iter().map(|c| c.id.clone()).collect());
                // A frame duplicated whole is copied around the copies; a
                // copy from a frame duplicated in part joins that frame.
                let whole = graph.frames_of_copies(&renamed);
                let in_whole: HashSet<&str> = whole.iter().flat_map(|f| &f.nodes).map(String::as_str).collect();
                let frame_of = graph.frame_index();
                let joined: Vec<(usize, String)> = originals
                    .iter()
                    .zip(&copies)
                    .filter(|(_, copy)| !in_whole.contains(copy.id.as_str()))
                    .filter_map(|(original, copy)| Some((*frame_of.get(original.as_str())?, copy.id.clone())))
                    .collect();
                for (frame, copy) in joined {
                    graph.frames[frame].nodes.push(copy);
                }
                graph.nodes.extend(copies);
                graph.wires.extend(wires);
                graph.add_frames(whole);
                changes.structure = true;
            }
            Edit::SetSettings(settings) => {
                if !settings.min_size.is_finite() {
                    return Err(EditError::NotFinite { what: "the minimum size".into() });
                }
                next.settings = settings;
                changes.settings = true;
            }
            Edit::SetDocumentName(name) => {
                next.name = name;
                changes.names = true;
            }
            Edit::Replace { document, .. } => {
                next = *document;
                select = Some(Vec::new());
                changes.replaced = true;
            }
            Edit::Group { ids, name, exposed } => {
                main_only()?;
                let grouped = refactor::group(&next, &ids, &name, &exposed)?;
                next = grouped.document;
                select = Some(vec![grouped.instance]);
                changes.structure = true;
                changes.library = true;
            }
            Edit::Ungroup(id) => {
                main_only()?;
                next = refactor::ungroup(&next, &id)?;
                select = Some(Vec::new());
                changes.structure = true;
                changes.library = true;
            }
            Edit::Paste { text, offset } => {
                let fragment = refactor::read_fragment(&text)?;
                let (pasted, ids) = refactor::paste_fragment(&next, scope, &fragment, offset)?;
                next = pasted;
                summary = format!("pasted {}", list_for_people(&ids));
                select = Some(ids);
                changes.structure = true;
                changes.library = true;
            }
            Edit::Import(library) => {
                if library.subgraphs.is_empty() {
                    return Err(EditError::NothingToImport(library.name.clone()));
                }
                let known: HashSet<String> = next.subgraphs.iter().map(|s| s.id.clone()).collect();
                next = refactor::import_subgraphs(&next, &library.subgraphs).0;
                // The meshes the imported subgraphs place come with them.
                let renamed = refactor::import_assets(&mut next, &library.assets)?;
                for sub in next.subgraphs.iter_mut().filter(|s| !known.contains(&s.id)) {
                    refactor::rename_asset_refs(&mut sub.graph.nodes, &renamed);
                }
                changes.library = true;
                changes.assets = true;
            }
            Edit::RenameSubgraph { id, name } => {
                match next.subgraphs.iter_mut().find(|s| s.id == id) {
                    Some(s) if !name.trim().is_empty() => s.name = name,
                    Some(_) => return Err(EditError::EmptyName),
                    None => return Err(EditError::NoSuchSubgraph(id)),
                }
                changes.names = true;
            }
            Edit::AddAssets(assets) => {
                let before = next.assets.len();
                refactor::import_assets(&mut next, &assets)?;
                let added: Vec<String> = next.assets[before..].iter().map(|a| a.name.clone()).collect();
                summary = if added.is_empty() {
                    "the document already has these meshes".into()
                } else {
                    format!("imported {}", list_for_people(&added))
                };
                changes.assets = true;
            }
            Edit::RemoveAsset(id) => {
                if next.asset(&id).is_none() {
                    return Err(EditError::NoSuchAsset(id));
                }
                let users: Vec<String> = next
                    .uses_of_asset(&id)
                    .map(|(scope, node)| match scope {
                        Some(sub) => format!("{sub}/{node}"),
                        None => node.to_owned(),
                    })
                    .collect();
                if !users.is_empty() {
                    return Err(EditError::AssetInUse { id, nodes: users });
                }
                next.assets.retain(|a| a.id != id);
                changes.assets = true;
            }
            Edit::ReplaceAsset { id, with } => {
                if next.asset(&id).is_none() {
                    return Err(EditError::NoSuchAsset(id));
                }
                if let Some(other) = with.mesh()
                    && (other == id || next.asset(other).is_none())
                {
                    return Err(EditError::NoSuchAsset(other.to_owned()));
                }
                let graphs = std::iter::once(&mut next.graph).chain(next.subgraphs.iter_mut().map(|s| &mut s.graph));
                let mut replaced = 0;
                for graph in graphs {
                    for node in &mut graph.nodes {
                        if let NodeKind::Detail(d) = &mut node.kind
                            && d.shape.mesh() == Some(id.as_str())
                        {
                            d.shape = with.clone();
                            replaced += 1;
                        }
                    }
                }
                next.assets.retain(|a| a.id != id);
                summary = format!("deleted mesh {id}; {replaced} detail(s) now place {with}");
                changes.assets = true;
                changes.parameters = true;
            }
            Edit::RenameAsset { id, name } => {
                match next.assets.iter_mut().find(|a| a.id == id) {
                    Some(a) if !name.trim().is_empty() => a.name = name,
                    Some(_) => return Err(EditError::EmptyName),
                    None => return Err(EditError::NoSuchAsset(id)),
                }
                changes.names = true;
            }
            Edit::DeleteSubgraph(id) => {
                if refactor::instanced_anywhere(&next, &id) {
                    return Err(EditError::StillInstanced(id));
                }
                next.subgraphs.retain(|s| s.id != id);
                changes.library = true;
            }
            Edit::RenameParam { subgraph, from, to } => {
                next = refactor::rename_param(&next, &subgraph, &from, &to)?;
                changes.library = true;
            }
            Edit::RemoveParam { subgraph, name } => {
                next = refactor::remove_param(&next, &subgraph, &name)?;
                changes.library = true;
            }
            Edit::MoveParam { subgraph, name, by } => {
                next = refactor::move_param(&next, &subgraph, &name, by)?;
                changes.library = true;
            }
            Edit::SetParamDefault { default, .. } if !default.is_finite() => {
                return Err(EditError::NotFinite { what: "a default".into() });
            }
            Edit::SetParamDefault { subgraph, name, default } => {
                let sub = next.subgraphs.iter_mut().find(|s| s.id == subgraph);
                let Some(param) = sub.and_then(|s| s.params.iter_mut().find(|p| p.name == name)) else {
                    return Err(EditError::NoSuchParameter { subgraph, name });
                };
                param.default = default;
                changes.library = true;
            }
            Edit::AddParam { default, .. } if !default.is_finite() => {
                return Err(EditError::NotFinite { what: "a default".into() });
            }
            Edit::AddParam { subgraph, name, default } => {
                let Some(sub) = next.subgraphs.iter_mut().find(|s| s.id == subgraph) else {
                    return Err(EditError::NoSuchSubgraph(subgraph));
                };
                let bad = !crate::validate::is_identifier(&name) || crate::expr::is_reserved(&name);
                if bad || sub.params.iter().any(|p| p.name == name) {
                    return Err(EditError::BadParameterName(name));
                }
                sub.params.push(ParamDef { name, default });
                changes.library = true;
            }
        }
        let problems = if changes.needs_validation() {
            let after = next.validate();
            if checked && let Some(refused) = new_errors(problems, &after).find(|p| p.kind.refuses_edit()) {
                return Err(EditError::Refused(Box::new(refused.clone())));
            }
            Some(after)
        } else {
            None
        };
        Ok(Applied { document: next, changes, select, problems, summary })
    }
}

/// The graph `scope` names in `next`.
fn scoped<'d>(next: &'d mut Document, scope: Option<&str>) -> Result<&'d mut Graph, EditError> {
    next.graph_of_mut(scope).ok_or(EditError::NoScope)
}

/// `base` if `taken` says it is free, else `stem-2`, `stem-3`, … (its
/// trailing number replaced), the stem cut so that the id stays within
/// [`crate::MAX_TEXT_CHARS`] and the document that gets it can be saved and
/// read again.
pub(crate) fn fresh_id(base: &str, taken: impl Fn(&str) -> bool) -> String {
    if !taken(base) {
        return base.to_owned();
    }
    let stem = base.trim_end_matches(|c: char| c.is_ascii_digit()).trim_end_matches('-');
    let stem = if stem.is_empty() { "node" } else { stem };
    // Room for the dash and any number.
    let stem: String = stem.chars().take(crate::MAX_TEXT_CHARS - 1 - 20).collect();
    // Finitely many ids are taken, so some number is free.
    (2u64..).map(|i| format!("{stem}-{i}")).find(|c| !taken(c)).unwrap_or_else(|| format!("{stem}-{}", u64::MAX))
}

/// A node by the name the artist sees (its id when it has none or is gone).
fn label_in<'a>(graph: &'a Graph, id: &'a str) -> &'a str {
    graph.node(id).map_or(id, |n| n.label())
}

/// `a`, `a and b`, `a, b and c`, or `5 nodes` for long lists.
fn list_for_people(items: &[String]) -> String {
    match items {
        [] => "nothing".into(),
        [one] => one.clone(),
        [a, b] => format!("{a} and {b}"),
        [a, b, c] => format!("{a}, {b} and {c}"),
        many => format!("{} nodes ({}, {}, …)", many.len(), many[0], many[1]),
    }
}

/// A fresh id for a frame or comment of `graph`: `stem-1`, `stem-2`, …
/// A position an edit puts something at must be finite numbers (`what`
/// names it in the error).
fn finite_position(position: &[f32; 2], what: impl FnOnce() -> String) -> Result<(), EditError> {
    if position.iter().all(|c| c.is_finite()) { Ok(()) } else { Err(EditError::NotFinite { what: what() }) }
}

/// Removes the item with this id from a list; false when there is none.
fn remove_by_id<T>(items: &mut Vec<T>, id: &str, id_of: impl Fn(&T) -> &String) -> bool {
    let before = items.len();
    items.retain(|item| id_of(item) != id);
    items.len() != before
}
