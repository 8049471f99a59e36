//! Changes to a document's structure that keep what it means: grouping
//! nodes into a subgraph and ungrouping an instance back into nodes, the
//! exposed parameters of a subgraph (rename, remove, reorder), importing
//! another document's subgraphs, and fragments (nodes with their internal
//! wires, as copied to the clipboard).
//!
//! Every function takes the document by reference and returns a new one or
//! a reason it cannot; the caller's document is never left half-changed.
//!
//! Grouping and ungrouping keep every placement where the nodes involve no
//! randomness. Random streams are keyed per subgraph instance (so that two
//! instances of one subgraph differ, docs/semantics.md), so seeded
//! variation and random picks inside a group are drawn anew.

use std::collections::{BTreeMap, BTreeSet, HashMap};

use serde_json::Value;

use crate::asset::Asset;
use crate::document::{Document, Graph, InstanceNode, Node, NodeKind, ParamDef, ShapeRef, Subgraph, Wire};
use crate::edit::fresh_id;
use crate::expr::{Expr, ExprError, Num};
use crate::json::LoadError;
use crate::problem::Problem;
use crate::validate::{is_identifier, read_names};

/// Why a refactoring cannot be done; the document stays as it was.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RefactorError {
    #[error("select the nodes to group first")]
    NothingSelected,
    #[error("no node `{0}` in the graph")]
    NoSuchNode(String),
    #[error("`{0}` is the root; it cannot go into a subgraph")]
    RootInGroup(String),
    #[error("the selection hangs below several nodes ({}); a subgraph has one input, so group nodes below one node", .0.join(", "))]
    SeveralParents(Vec<String>),
    #[error("`{0}` picks at random among several of the selected nodes; grouping them would make one choice of them")]
    SplitsRandomPick(String),
    #[error("`{0}` picks at random among nodes outside the selection; inside a subgraph it would place all of them")]
    RandomPickLeaves(String),
    #[error("`{from}` wires out of the selection to {} but others to {}; a subgraph's outputs all continue the same way", .to.join(", "), .others.join(", "))]
    DifferentExits { from: String, to: Vec<String>, others: Vec<String> },
    #[error("`{0}` cannot name a parameter: use letters, digits and _ (and not a function's name)")]
    BadParameterName(String),
    #[error("two parameters are named `{0}`")]
    DuplicateParameter(String),
    #[error("`{0}` is not among the grouped nodes")]
    NotGrouped(String),
    #[error("`{node}` has no parameter `{label}`")]
    NoSuchNumber { node: String, label: String },
    #[error("`{label}` of `{node}` is an expression; only a number can become a parameter")]
    ExposedExpression { node: String, label: String },
    #[error("`{0}` is read inside the selection and also chosen as a parameter name")]
    ReadAndExposed(String),
    #[error("grouping would break the document: {0}")]
    WouldBreak(Box<Problem>),
    #[error("`{0}` is not a subgraph instance")]
    NotAnInstance(String),
    #[error(transparent)]
    Asset(#[from] crate::AssetError),
    #[error("`{instance}` instances `{subgraph}`, which does not exist")]
    MissingSubgraph { instance: String, subgraph: String },
    #[error("subgraph `{0}` needs exactly one input to be ungrouped")]
    InputCount(String),
    #[error("inside `{subgraph}`, a values node redefines the parameter `{name}`; rename one of them first")]
    ShadowedParameter { subgraph: String, name: String },
    #[error("`{0}` is one choice of a random pick; its nodes would become several choices")]
    ChoiceWouldSplit(String),
    #[error("inside `{0}`, a random pick leads to the output; ungrouped, it would pick among what follows")]
    RandomPickToOutput(String),
    #[error("subgraph `{subgraph}` has a wire to or from `{node}`, which it does not hold")]
    BrokenWire { subgraph: String, node: String },
    #[error("no subgraph `{0}`")]
    NoSuchSubgraph(String),
    #[error("`{subgraph}` already has a parameter `{name}`")]
    ParameterTaken { subgraph: String, name: String },
    #[error("inside `{subgraph}`, a values node already defines `{name}`")]
    ValueTaken { subgraph: String, name: String },
    #[error("`{subgraph}` has no parameter `{name}`")]
    NoSuchParameter { subgraph: String, name: String },
    #[error(transparent)]
    Expression(#[from] ExprError),
    #[error("the clipboard holds {megabytes} MB of text, more than copied nodes can be")]
    ClipboardTooLarge { megabytes: usize },
    #[error("the clipboard does not hold Greeble nodes ({0})")]
    NotAFragment(&'static str),
    #[error("the copied nodes cannot be read: {0}")]
    UnreadableFragment(Box<LoadError>),
    #[error("the copied fragment holds no nodes to paste")]
    EmptyFragment,
}

/// A number parameter of a node to expose when grouping: the node's id, the
/// parameter's label (from [`NodeKind::numbers_mut`]) and the name the
/// subgraph's parameter gets.
#[derive(Clone, Debug, PartialEq)]
pub struct Exposed {
    pub node: String,
    pub label: String,
    pub name: String,
}

/// What [`group`] made.
#[derive(Clone, Debug, PartialEq)]
pub struct Grouped {
    pub document: Document,
    pub subgraph: String,
    /// The instance node that replaced the nodes in the main graph.
    pub instance: String,
}

/// The `"format"` of a fragment's JSON.
pub const FRAGMENT_FORMAT: &str = "greeble-fragment";

/// Replaces the main-graph nodes `ids` by an instance of a new subgraph
/// named `name` holding them. The wire that entered the selection becomes
/// the subgraph's input, the wires that left it its output; values read from
/// outside become parameters passed by the instance, and each of `exposed`
/// becomes a parameter with the node's current value as its default.
pub fn group(doc: &Document, ids: &[String], name: &str, exposed: &[Exposed]) -> Result<Grouped, RefactorError> {
    let graph = &doc.graph;
    let inside: BTreeSet<&str> = ids.iter().map(String::as_str).collect();
    if inside.is_empty() {
        return Err(RefactorError::NothingSelected);
    }
    for id in &inside {
        match graph.node(id).map(|n| &n.kind) {
            None => return Err(RefactorError::NoSuchNode((*id).to_owned())),
            Some(NodeKind::Root) => return Err(RefactorError::RootInGroup((*id).to_owned())),
            _ => {}
        }
    }
    let is_in = |id: &str| inside.contains(id);
    let entering: Vec<&Wire> = graph.wires.iter().filter(|w| !is_in(&w.from) && is_in(&w.to)).collect();
    let leaving: Vec<&Wire> = graph.wires.iter().filter(|w| is_in(&w.from) && !is_in(&w.to)).collect();
    let parents: BTreeSet<&str> = entering.iter().map(|w| w.from.as_str()).collect();
    if parents.len() > 1 {
        return Err(RefactorError::SeveralParents(parents.into_iter().map(str::to_owned).collect()));
    }
    if let Some(parent) = parents.first()
        && entering.len() > 1
        && matches!(graph.node(parent).map(|n| &n.kind), Some(NodeKind::Random(_)))
    {
        return Err(RefactorError::SplitsRandomPick((*parent).to_owned()));
    }
    // Every node that wires out of the selection must wire to the same nodes,
    // since an instance grafts all it is wired to at each of its outputs.
    let mut exits: BTreeMap<&str, Vec<&str>> = BTreeMap::new();
    for w in &leaving {
        exits.entry(w.from.as_str()).or_default().push(w.to.as_str());
    }
    let targets: Vec<&str> = exits.values().next().cloned().unwrap_or_default();
    if let Some(random) = exits
        .keys()
        .find(|from| targets.len() > 1 && matches!(graph.node(from).map(|n| &n.kind), Some(NodeKind::Random(_))))
    {
        return Err(RefactorError::RandomPickLeaves((*random).to_owned()));
    }
    if let Some((from, other)) = exits.iter().find(|(_, t)| **t != targets) {
        let names = |list: &[&str]| list.iter().map(|s| (*s).to_owned()).collect();
        return Err(RefactorError::DifferentExits {
            from: (*from).to_owned(),
            to: names(other),
            others: names(&targets),
        });
    }

    let subgraph_id = fresh_id(&slug(name, "group"), |id| doc.subgraph(id).is_some());
    let mut inner: Vec<Node> = graph.nodes.iter().filter(|n| is_in(&n.id)).cloned().collect();
    let taken = |id: &str| inside.contains(id);
    let input_id = fresh_id("in", taken);
    let output_id = fresh_id("out", |id| taken(id) || id == input_id);
    let (min_x, max_x, mean_y) = extent(&inner);
    let mut params = Vec::new();
    let mut instance_params = BTreeMap::new();
    for e in exposed {
        if !is_identifier(&e.name) || crate::expr::is_reserved(&e.name) {
            return Err(RefactorError::BadParameterName(e.name.clone()));
        }
        if params.iter().any(|p: &ParamDef| p.name == e.name) {
            return Err(RefactorError::DuplicateParameter(e.name.clone()));
        }
        let node =
            inner.iter_mut().find(|n| n.id == e.node).ok_or_else(|| RefactorError::NotGrouped(e.node.clone()))?;
        let mut numbers = node.kind.numbers_mut();
        let (_, num) = numbers
            .iter_mut()
            .find(|(l, _)| *l == e.label)
            .ok_or_else(|| RefactorError::NoSuchNumber { node: e.node.clone(), label: e.label.clone() })?;
        let Some(default) = num.as_const() else {
            return Err(RefactorError::ExposedExpression { node: e.node.clone(), label: e.label.clone() });
        };
        **num = Num::Expr(Expr::parse(&e.name)?);
        params.push(ParamDef { name: e.name.clone(), default });
    }
    // Values flowing in from outside are passed through parameters of the same name.
    let defined: BTreeSet<&str> = inner
        .iter()
        .filter_map(|n| if let NodeKind::Values(v) = &n.kind { Some(v.variable.as_str()) } else { None })
        .collect();
    let outer_reads: BTreeSet<String> = graph
        .nodes
        .iter()
        .filter(|n| is_in(&n.id))
        .flat_map(|n| read_names(&n.kind))
        .filter(|v| !defined.contains(v))
        .map(str::to_owned)
        .collect();
    for read in outer_reads {
        if params.iter().any(|p| p.name == read) {
            return Err(RefactorError::ReadAndExposed(read));
        }
        params.push(ParamDef { name: read.clone(), default: 0.0 });
        instance_params.insert(read.clone(), Num::Expr(Expr::parse(&read)?));
    }

    inner
        .insert(0, Node { id: input_id.clone(), name: None, position: [min_x - 200.0, mean_y], kind: NodeKind::Input });
    let mut inner_wires: Vec<Wire> = entering.iter().map(|w| Wire::new(&input_id, &w.to)).collect();
    inner_wires.extend(graph.wires.iter().filter(|w| is_in(&w.from) && is_in(&w.to)).cloned());
    if !exits.is_empty() {
        inner.push(Node {
            id: output_id.clone(),
            name: None,
            position: [max_x + 200.0, mean_y],
            kind: NodeKind::Output,
        });
        inner_wires.extend(exits.keys().map(|from| Wire::new(from, &output_id)));
    }

    let mut next = doc.clone();
    let instance_id = fresh_id(&subgraph_id, |id| graph.node(id).is_some_and(|n| !is_in(&n.id)));
    let position = [(min_x + max_x) / 2.0, mean_y];
    let instance = Node {
        id: instance_id.clone(),
        name: Some(name.to_owned()),
        position,
        kind: NodeKind::Instance(InstanceNode { subgraph: subgraph_id.clone(), params: instance_params }),
    };
    let first_index = graph.nodes.iter().position(|n| is_in(&n.id)).unwrap_or(graph.nodes.len());
    next.graph.nodes.retain(|n| !is_in(&n.id));
    next.graph.nodes.insert(first_index.min(next.graph.nodes.len()), instance);
    let mut wires = Vec::new();
    let mut entered = false;
    for w in &graph.wires {
        match (is_in(&w.from), is_in(&w.to)) {
            (false, false) => wires.push(w.clone()),
            (false, true) if !entered => {
                entered = true;
                wires.push(Wire::new(&w.from, &instance_id));
            }
            _ => {}
        }
    }
    wires.extend(targets.iter().map(|to| Wire::new(&instance_id, to)));
    next.graph.wires = wires;
    // Frames follow their nodes: one grouped whole moves into the subgraph;
    // the instance takes the grouped nodes' place in the frame that held
    // the rest of them, when one frame did.
    let grouped: HashMap<String, String> = inside.iter().map(|&id| (id.to_owned(), id.to_owned())).collect();
    let mut inner_graph = Graph { nodes: inner, wires: inner_wires, ..Graph::default() };
    let moved = graph.frames_of_copies(&grouped);
    let moved_nodes: BTreeSet<&str> = moved.iter().flat_map(|f| &f.nodes).map(String::as_str).collect();
    let frame_of = graph.frame_index();
    let holders: BTreeSet<usize> =
        inside.iter().filter(|id| !moved_nodes.contains(*id)).filter_map(|id| frame_of.get(id).copied()).collect();
    let unframed = inside.iter().any(|id| !moved_nodes.contains(*id) && !frame_of.contains_key(id));
    let holder = holders.first().filter(|_| holders.len() == 1 && !unframed).map(|&k| graph.frames[k].id.clone());
    inner_graph.add_frames(moved);
    next.graph.remove_frame_members(|id| inside.contains(id));
    if let Some(frame) = holder.and_then(|id| next.graph.frames.iter_mut().find(|f| f.id == id)) {
        frame.nodes.push(instance_id.clone());
    }
    next.subgraphs.push(Subgraph { id: subgraph_id.clone(), name: name.to_owned(), params, graph: inner_graph });
    if let Some(new_error) = crate::edit::new_errors(&doc.validate(), &next.validate()).next() {
        return Err(RefactorError::WouldBreak(Box::new(new_error.clone())));
    }
    Ok(Grouped { document: next, subgraph: subgraph_id, instance: instance_id })
}

/// Replaces the main-graph instance node `id` by a copy of its subgraph's
/// nodes, with the instance's parameter values written into them. The
/// subgraph stays in the library while anything else still instances it.
pub fn ungroup(doc: &Document, id: &str) -> Result<Document, RefactorError> {
    let graph = &doc.graph;
    let Some(Node { kind: NodeKind::Instance(inst), position, .. }) = graph.node(id) else {
        return Err(RefactorError::NotAnInstance(id.to_owned()));
    };
    let sub = doc
        .subgraph(&inst.subgraph)
        .ok_or_else(|| RefactorError::MissingSubgraph { instance: id.to_owned(), subgraph: inst.subgraph.clone() })?;
    let input = sub
        .graph
        .nodes
        .iter()
        .find(|n| matches!(n.kind, NodeKind::Input))
        .ok_or_else(|| RefactorError::InputCount(sub.name.clone()))?;
    let shadowed = sub.graph.nodes.iter().find_map(|n| match &n.kind {
        NodeKind::Values(v) if sub.params.iter().any(|p| p.name == v.variable) => Some(v.variable.clone()),
        _ => None,
    });
    if let Some(name) = shadowed {
        return Err(RefactorError::ShadowedParameter { subgraph: sub.name.clone(), name });
    }
    if sub.graph.nodes.iter().filter(|n| matches!(n.kind, NodeKind::Input)).count() != 1 {
        return Err(RefactorError::InputCount(sub.name.clone()));
    }
    let parent_random = graph.parents(id).any(|p| matches!(graph.node(p).map(|n| &n.kind), Some(NodeKind::Random(_))));
    if parent_random && sub.graph.children(&input.id).count() > 1 {
        return Err(RefactorError::ChoiceWouldSplit(id.to_owned()));
    }
    let continues = graph.children(id).count() > 1;
    if continues
        && sub.graph.wires.iter().any(|w| {
            kind_is_output(sub, &w.to) && matches!(sub.graph.node(&w.from).map(|n| &n.kind), Some(NodeKind::Random(_)))
        })
    {
        return Err(RefactorError::RandomPickToOutput(sub.name.clone()));
    }
    // Parameters are first renamed to placeholders, then replaced, so that a
    // value reading another parameter's name is not substituted twice.
    let values: Vec<(String, Num)> = sub
        .params
        .iter()
        .map(|p| (p.name.clone(), inst.params.get(&p.name).cloned().unwrap_or(Num::Const(p.default))))
        .collect();
    let placeholders: Vec<(String, Num)> = values
        .iter()
        .enumerate()
        .map(|(i, (name, _))| Ok((name.clone(), Num::Expr(Expr::parse(&format!("greeble_param_{i}"))?))))
        .collect::<Result<_, ExprError>>()?;
    let offset = [position[0] - input.position[0], position[1] - input.position[1]];
    let mut renamed: HashMap<&str, String> = HashMap::new();
    let mut taken: BTreeSet<String> = graph.nodes.iter().map(|n| n.id.clone()).filter(|n| n != id).collect();
    let mut inlined = Vec::new();
    for node in &sub.graph.nodes {
        if matches!(node.kind, NodeKind::Input | NodeKind::Output) {
            continue;
        }
        let new_id = fresh_id(&node.id, |c| taken.contains(c));
        taken.insert(new_id.clone());
        renamed.insert(&node.id, new_id.clone());
        let mut copy = node.clone();
        copy.id = new_id;
        copy.position = [node.position[0] + offset[0], node.position[1] + offset[1]];
        for (_, num) in copy.kind.numbers_mut() {
            for (name, placeholder) in &placeholders {
                *num = num.substitute(name, placeholder)?;
            }
            for (i, (_, value)) in values.iter().enumerate() {
                *num = num.substitute(&format!("greeble_param_{i}"), value)?;
            }
        }
        inlined.push(copy);
    }
    let kind_of = |n: &str| sub.graph.node(n).map(|n| &n.kind);
    let continuation: Vec<&str> = graph.children(id).collect();
    let mut inner_wires = Vec::new();
    let renamed_of = |id: &str| {
        renamed
            .get(id)
            .cloned()
            .ok_or_else(|| RefactorError::BrokenWire { subgraph: sub.name.clone(), node: id.to_owned() })
    };
    for w in &sub.graph.wires {
        match (kind_of(&w.from), kind_of(&w.to)) {
            (Some(NodeKind::Input), _) => {}
            (_, Some(NodeKind::Output)) => {
                let from = renamed_of(&w.from)?;
                inner_wires.extend(continuation.iter().map(|to| Wire::new(&from, to)));
            }
            _ => inner_wires.push(Wire::new(&renamed_of(&w.from)?, &renamed_of(&w.to)?)),
        }
    }
    let entries: Vec<String> = sub.graph.children(&input.id).filter_map(|c| renamed.get(c).cloned()).collect();

    let mut next = doc.clone();
    let index =
        graph.nodes.iter().position(|n| n.id == id).ok_or_else(|| RefactorError::NotAnInstance(id.to_owned()))?;
    next.graph.nodes.splice(index..index + 1, inlined);
    let mut wires = Vec::new();
    for w in &graph.wires {
        if w.to == id {
            wires.extend(entries.iter().map(|e| Wire::new(&w.from, e)));
        } else if w.from != id {
            wires.push(w.clone());
        }
    }
    wires.extend(inner_wires);
    next.graph.wires = wires;
    // Frames follow their nodes: the subgraph's come out with them, and the
    // nodes outside those take the instance's place in its frame.
    let copies: HashMap<String, String> = renamed.iter().map(|(from, to)| ((*from).to_owned(), to.clone())).collect();
    let frames = sub.graph.frames_of_copies(&copies);
    if let Some(k) = next.graph.frame_index().get(id).copied() {
        let in_frames: BTreeSet<&str> = frames.iter().flat_map(|f| &f.nodes).map(String::as_str).collect();
        let rest = sub.graph.nodes.iter().filter_map(|n| renamed.get(n.id.as_str()));
        let rest: Vec<String> = rest.filter(|n| !in_frames.contains(n.as_str())).cloned().collect();
        next.graph.frames[k].nodes.extend(rest);
    }
    next.graph.remove_frame_members(|member| member == id);
    next.graph.add_frames(frames);
    let sub_id = sub.id.clone();
    if !instanced_anywhere(&next, &sub_id) {
        next.subgraphs.retain(|s| s.id != sub_id);
    }
    Ok(next)
}

fn kind_is_output(sub: &Subgraph, id: &str) -> bool {
    matches!(sub.graph.node(id).map(|n| &n.kind), Some(NodeKind::Output))
}

/// Whether any graph of `doc` still has an instance of `subgraph`.
pub fn instanced_anywhere(doc: &Document, subgraph: &str) -> bool {
    std::iter::once(&doc.graph)
        .chain(doc.subgraphs.iter().map(|s| &s.graph))
        .flat_map(|g| &g.nodes)
        .any(|n| matches!(&n.kind, NodeKind::Instance(i) if i.subgraph == subgraph))
}

/// Whether `subgraph` instances itself, directly or through others (it recurses).
pub fn recurses(doc: &Document, subgraph: &str) -> bool {
    let mut seen = BTreeSet::new();
    let mut stack = vec![subgraph];
    while let Some(id) = stack.pop() {
        let Some(sub) = doc.subgraph(id) else { continue };
        for node in &sub.graph.nodes {
            if let NodeKind::Instance(inst) = &node.kind {
                if inst.subgraph == subgraph {
                    return true;
                }
                if seen.insert(inst.subgraph.as_str()) {
                    stack.push(&inst.subgraph);
                }
            }
        }
    }
    false
}

/// The subgraph `id` of `doc`, to change it.
fn subgraph_mut<'d>(doc: &'d mut Document, id: &str) -> Result<&'d mut Subgraph, RefactorError> {
    doc.subgraphs.iter_mut().find(|s| s.id == id).ok_or_else(|| RefactorError::NoSuchSubgraph(id.to_owned()))
}

/// Where the parameter `name` of `sub` is in its list.
fn param_index(sub: &Subgraph, name: &str) -> Result<usize, RefactorError> {
    sub.params
        .iter()
        .position(|p| p.name == name)
        .ok_or_else(|| RefactorError::NoSuchParameter { subgraph: sub.name.clone(), name: name.to_owned() })
}

/// Renames the parameter `from` of `subgraph` to `to`: inside it, every
/// expression that reads it, and in every instance, the value passed, so
/// instances stay wired as they were.
pub fn rename_param(doc: &Document, subgraph: &str, from: &str, to: &str) -> Result<Document, RefactorError> {
    if !is_identifier(to) || crate::expr::is_reserved(to) {
        return Err(RefactorError::BadParameterName(to.to_owned()));
    }
    let mut next = doc.clone();
    let sub = subgraph_mut(&mut next, subgraph)?;
    if sub.params.iter().any(|p| p.name == to) {
        return Err(RefactorError::ParameterTaken { subgraph: sub.name.clone(), name: to.to_owned() });
    }
    if sub.graph.nodes.iter().any(|n| matches!(&n.kind, NodeKind::Values(v) if v.variable == to)) {
        return Err(RefactorError::ValueTaken { subgraph: sub.name.clone(), name: to.to_owned() });
    }
    let index = param_index(sub, from)?;
    sub.params[index].name = to.to_owned();
    let replacement = Num::Expr(Expr::parse(to)?);
    for node in &mut sub.graph.nodes {
        for (_, num) in node.kind.numbers_mut() {
            *num = num.substitute(from, &replacement)?;
        }
    }
    for_each_instance(&mut next, subgraph, |inst| {
        if let Some(value) = inst.params.remove(from) {
            inst.params.insert(to.to_owned(), value);
        }
    });
    Ok(next)
}

/// Removes the parameter `name` of `subgraph`; inside, its default takes its place.
pub fn remove_param(doc: &Document, subgraph: &str, name: &str) -> Result<Document, RefactorError> {
    let mut next = doc.clone();
    let sub = subgraph_mut(&mut next, subgraph)?;
    let index = param_index(sub, name)?;
    let default = Num::Const(sub.params.remove(index).default);
    for node in &mut sub.graph.nodes {
        for (_, num) in node.kind.numbers_mut() {
            *num = num.substitute(name, &default)?;
        }
    }
    for_each_instance(&mut next, subgraph, |inst| {
        inst.params.remove(name);
    });
    Ok(next)
}

/// Moves the parameter `name` of `subgraph` one place up (`-1`) or down (`1`).
pub fn move_param(doc: &Document, subgraph: &str, name: &str, by: isize) -> Result<Document, RefactorError> {
    let mut next = doc.clone();
    let sub = subgraph_mut(&mut next, subgraph)?;
    let index = param_index(sub, name)?;
    let target = index as isize + by;
    if target < 0 || target as usize >= sub.params.len() {
        return Ok(next);
    }
    sub.params.swap(index, target as usize);
    Ok(next)
}

fn for_each_instance(doc: &mut Document, subgraph: &str, mut f: impl FnMut(&mut InstanceNode)) {
    let graphs = std::iter::once(&mut doc.graph).chain(doc.subgraphs.iter_mut().map(|s| &mut s.graph));
    for graph in graphs {
        for node in &mut graph.nodes {
            if let NodeKind::Instance(inst) = &mut node.kind
                && inst.subgraph == subgraph
            {
                f(inst);
            }
        }
    }
}

/// Adds the subgraphs of `library` to `doc`. A subgraph identical to one
/// already there is not added twice; one whose id is taken gets a fresh id
/// (and the instances among the imported subgraphs follow). Returns the new
/// document and, for each imported subgraph, its id in it.
pub fn import_subgraphs(doc: &Document, library: &[Subgraph]) -> (Document, Vec<String>) {
    let mut next = doc.clone();
    let mut ids: HashMap<String, String> = HashMap::new();
    let mut added = Vec::new();
    for sub in library {
        if let Some(same) =
            next.subgraphs.iter().find(|s| s.name == sub.name && s.params == sub.params && s.graph == sub.graph)
        {
            ids.insert(sub.id.clone(), same.id.clone());
            continue;
        }
        let id = fresh_id(&sub.id, |c| next.subgraphs.iter().any(|s| s.id == c) || ids.values().any(|v| v == c));
        ids.insert(sub.id.clone(), id.clone());
        let mut copy = sub.clone();
        copy.id = id.clone();
        next.subgraphs.push(copy);
        added.push(id);
    }
    for sub in next.subgraphs.iter_mut().filter(|s| added.contains(&s.id)) {
        for node in &mut sub.graph.nodes {
            if let NodeKind::Instance(inst) = &mut node.kind
                && let Some(id) = ids.get(&inst.subgraph)
            {
                inst.subgraph = id.clone();
            }
        }
    }
    let all: Vec<String> = library.iter().map(|s| ids[&s.id].clone()).collect();
    (next, all)
}

/// The ids of the subgraphs of `doc` that `nodes` instance, and of those
/// they instance in turn: what a copy of the nodes, or a document made of
/// them, needs of the library.
pub fn subgraphs_instanced_by<'d>(doc: &'d Document, nodes: &[Node]) -> std::collections::HashSet<&'d str> {
    let by_id: HashMap<&str, &Subgraph> = doc.subgraphs.iter().map(|s| (s.id.as_str(), s)).collect();
    let mut needed = std::collections::HashSet::new();
    let instanced = |node: &Node| match &node.kind {
        NodeKind::Instance(inst) => by_id.get(inst.subgraph.as_str()).copied(),
        _ => None,
    };
    let mut queue: Vec<&Subgraph> = nodes.iter().filter_map(instanced).collect();
    while let Some(sub) = queue.pop() {
        if needed.insert(sub.id.as_str()) {
            queue.extend(sub.graph.nodes.iter().filter_map(instanced));
        }
    }
    needed
}

/// The nodes `ids` of `graph`, the wires among them and the subgraphs they
/// instance (and those instance, in turn) as fragment JSON, for the
/// clipboard. Root, input and output nodes are left out: a graph has only one.
pub fn copy_fragment(doc: &Document, graph: &Graph, ids: &[String]) -> Option<String> {
    let nodes: Vec<Node> = graph
        .nodes
        .iter()
        .filter(|n| ids.contains(&n.id) && !matches!(n.kind, NodeKind::Root | NodeKind::Input | NodeKind::Output))
        .cloned()
        .collect();
    if nodes.is_empty() {
        return None;
    }
    let copied: BTreeSet<&str> = nodes.iter().map(|n| n.id.as_str()).collect();
    let wires = graph
        .wires
        .iter()
        .filter(|w| copied.contains(w.from.as_str()) && copied.contains(w.to.as_str()))
        .cloned()
        .collect();
    let needed = subgraphs_instanced_by(doc, &nodes);
    let subgraphs = doc.subgraphs.iter().filter(|s| needed.contains(s.id.as_str())).cloned().collect();
    // The assets the copied nodes place travel with them.
    let placed: Vec<&str> = nodes
        .iter()
        .chain(doc.subgraphs.iter().filter(|s| needed.contains(s.id.as_str())).flat_map(|s| &s.graph.nodes))
        .filter_map(|n| match &n.kind {
            NodeKind::Detail(d) => d.shape.mesh(),
            _ => None,
        })
        .collect();
    let assets = doc.assets.iter().filter(|a| placed.contains(&a.id.as_str())).cloned().collect();
    // The frames copied whole travel with their nodes.
    let frames = graph.frames_of_copies(&copied.iter().map(|&id| (id.to_owned(), id.to_owned())).collect());
    let fragment = Document {
        name: doc.name.clone(),
        settings: doc.settings.clone(),
        graph: Graph { nodes, wires, frames, ..Graph::default() },
        subgraphs,
        assets,
    };
    let mut value = fragment.to_value();
    if let Value::Object(map) = &mut value {
        map.insert("format".into(), FRAGMENT_FORMAT.into());
        map.remove("settings");
    }
    // A JSON value always writes as JSON.
    serde_json::to_string_pretty(&value).ok()
}

/// Reads fragment JSON (from [`copy_fragment`]); the error says why the text is not one.
pub fn read_fragment(text: &str) -> Result<Document, RefactorError> {
    if text.len() > crate::share::MAX_LINK_DOCUMENT_BYTES {
        return Err(RefactorError::ClipboardTooLarge { megabytes: text.len() / (1024 * 1024) });
    }
    let mut value: Value =
        serde_json::from_str(text.trim()).map_err(|_| RefactorError::NotAFragment("it is not JSON"))?;
    let Some(map) = value.as_object_mut().filter(|m| m.get("format").and_then(Value::as_str) == Some(FRAGMENT_FORMAT))
    else {
        return Err(RefactorError::NotAFragment("no \"format\": \"greeble-fragment\""));
    };
    map.insert("format".into(), crate::document::FORMAT_NAME.into());
    Document::from_json(&value.to_string()).map_err(|e| RefactorError::UnreadableFragment(Box::new(e)))
}

/// Adds the nodes of `fragment` to `graph` (the main graph, or the subgraph
/// `scope`), moved by `offset`, with ids made unique and the subgraphs they
/// need imported. Returns the new document and the ids of the pasted nodes.
pub fn paste_fragment(
    doc: &Document,
    scope: Option<&str>,
    fragment: &Document,
    offset: [f32; 2],
) -> Result<(Document, Vec<String>), RefactorError> {
    let (mut next, imported) = import_subgraphs(doc, &fragment.subgraphs);
    let asset_ids = import_assets(&mut next, &fragment.assets)?;
    for sub in
        next.subgraphs.iter_mut().filter(|s| imported.contains(&s.id) && !doc.subgraphs.iter().any(|d| d.id == s.id))
    {
        rename_asset_refs(&mut sub.graph.nodes, &asset_ids);
    }
    let sub_ids: HashMap<&str, &String> =
        fragment.subgraphs.iter().map(|s| s.id.as_str()).zip(imported.iter()).collect();
    let graph =
        next.graph_of_mut(scope).ok_or_else(|| RefactorError::NoSuchSubgraph(scope.unwrap_or_default().to_owned()))?;
    let mut taken: std::collections::HashSet<String> = graph.nodes.iter().map(|n| n.id.clone()).collect();
    let mut renamed = HashMap::new();
    let mut pasted = Vec::new();
    for node in &fragment.graph.nodes {
        if matches!(node.kind, NodeKind::Root | NodeKind::Input | NodeKind::Output) {
            continue;
        }
        let id = fresh_id(&node.id, |c| taken.contains(c));
        taken.insert(id.clone());
        let mut copy = node.clone();
        copy.id = id.clone();
        copy.position = [node.position[0] + offset[0], node.position[1] + offset[1]];
        if let NodeKind::Instance(inst) = &mut copy.kind
            && let Some(new) = sub_ids.get(inst.subgraph.as_str())
        {
            inst.subgraph = (*new).clone();
        }
        rename_asset_refs(std::slice::from_mut(&mut copy), &asset_ids);
        renamed.insert(node.id.clone(), id.clone());
        graph.nodes.push(copy);
        pasted.push(id);
    }
    if pasted.is_empty() {
        return Err(RefactorError::EmptyFragment);
    }
    for w in &fragment.graph.wires {
        if let (Some(from), Some(to)) = (renamed.get(&w.from), renamed.get(&w.to)) {
            graph.wires.push(Wire::new(from, to));
        }
    }
    let frames = fragment.graph.frames_of_copies(&renamed);
    graph.add_frames(frames);
    Ok((next, pasted))
}

/// Adds `assets` to `doc`, each under its own id unless the document
/// already has the same geometry (then that asset is used) or the id is
/// taken by another (then a fresh one). Returns the ids that changed.
pub fn import_assets(doc: &mut Document, assets: &[Asset]) -> Result<HashMap<String, String>, RefactorError> {
    let mut renamed = HashMap::new();
    let mut bytes: usize = doc.assets.iter().map(|a| a.data().bytes()).sum();
    for asset in assets {
        if let Some(same) = doc.assets.iter().find(|a| a.data() == asset.data()) {
            if same.id != asset.id {
                renamed.insert(asset.id.clone(), same.id.clone());
            }
            continue;
        }
        bytes += asset.data().bytes();
        if bytes > crate::MAX_ASSET_BYTES {
            return Err(RefactorError::Asset(crate::AssetError::TooLarge { bytes }));
        }
        let id = fresh_id(&asset.id, |c| doc.assets.iter().any(|a| a.id == c));
        let mut copy = asset.clone();
        if id != asset.id {
            renamed.insert(asset.id.clone(), id.clone());
            copy.id = id;
        }
        doc.assets.push(copy);
    }
    Ok(renamed)
}

/// Points the mesh shapes of `nodes` at the renamed assets.
pub(crate) fn rename_asset_refs(nodes: &mut [Node], renamed: &HashMap<String, String>) {
    for node in nodes {
        if let NodeKind::Detail(d) = &mut node.kind
            && let ShapeRef::Mesh(id) = &mut d.shape
            && let Some(new) = renamed.get(id.as_str())
        {
            *id = new.clone();
        }
    }
}

/// An id made from a name: lower case, letters, digits and dashes
/// (`fallback` when nothing is left).
pub fn slug(name: &str, fallback: &str) -> String {
    let s: String =
        name.trim().chars().map(|c| if c.is_ascii_alphanumeric() { c.to_ascii_lowercase() } else { '-' }).collect();
    let s = s.split('-').filter(|p| !p.is_empty()).collect::<Vec<_>>().join("-");
    if s.is_empty() { fallback.to_owned() } else { s }
}

/// The leftmost and rightmost x and the mean y of some nodes.
fn extent(nodes: &[Node]) -> (f32, f32, f32) {
    let min_x = nodes.iter().map(|n| n.position[0]).fold(f32::INFINITY, f32::min);
    let max_x = nodes.iter().map(|n| n.position[0]).fold(f32::NEG_INFINITY, f32::max);
    let mean_y = nodes.iter().map(|n| n.position[1]).sum::<f32>() / nodes.len().max(1) as f32;
    (min_x, max_x, mean_y)
}

/// Every number of the nodes `ids` of `graph` that could become a parameter
/// when grouping (constants only), named for people from the node's name and
/// the parameter (`ring_count`, `bolt_scale_x`); the names are identifiers,
/// distinct, and never a function's name. Ids not in the graph are skipped.
pub fn exposable(graph: &Graph, ids: &[String]) -> Vec<Exposed> {
    let mut out: Vec<Exposed> = Vec::new();
    let mut taken = std::collections::HashSet::new();
    for id in ids {
        let Some(mut node) = graph.node(id).cloned() else { continue };
        let stem = identifier_from(node.label());
        let selection = match &node.kind {
            NodeKind::Detail(d) => Some(d.selection.clone()),
            _ => None,
        };
        for (label, num) in node.kind.numbers_mut() {
            if num.as_const().is_none() {
                continue;
            }
            let word = parameter_word(&label, selection.as_ref());
            let base = format!("{stem}_{word}");
            let name = if taken.contains(&base) || crate::expr::is_reserved(&base) {
                (2..).map(|i| format!("{base}_{i}")).find(|n| !taken.contains(n)).unwrap_or(base)
            } else {
                base
            };
            taken.insert(name.clone());
            out.push(Exposed { node: id.clone(), label, name });
        }
    }
    out
}

/// A word for a parameter label of [`NodeKind::numbers_mut`].
fn parameter_word(label: &str, selection: Option<&crate::document::SelectionParam>) -> String {
    use crate::document::SelectionParam;
    let word = match (label, selection) {
        ("selection.n", Some(SelectionParam::Grid { .. })) => "columns",
        ("selection.m", Some(SelectionParam::Grid { .. })) => "rows",
        ("selection.n", _) => "count",
        ("selection.h", _) => "height",
        ("selection.p", _) => "latitude",
        (other, _) => return identifier_from(other.strip_prefix("param ").unwrap_or(other)),
    };
    word.to_owned()
}

/// `text` as an identifier: lower case, runs of other characters as `_`,
/// never starting with a digit (`Bolt ring 2` becomes `bolt_ring_2`).
fn identifier_from(text: &str) -> String {
    let lowered: String =
        text.chars().map(|c| if c.is_ascii_alphanumeric() { c.to_ascii_lowercase() } else { '_' }).collect();
    let joined = lowered.split('_').filter(|p| !p.is_empty()).collect::<Vec<_>>().join("_");
    match joined.chars().next() {
        None => "node".into(),
        Some(c) if c.is_ascii_digit() => format!("n_{joined}"),
        Some(_) => joined,
    }
}
