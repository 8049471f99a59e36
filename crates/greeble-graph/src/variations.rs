//! Variations: new documents made from one (or several) by the mutations
//! written down in docs/variations.md: re-seeding the random streams,
//! jittering numbers, and structural changes (a shape swapped, a selection
//! changed, a branch duplicated, removed or swapped, a library subgraph
//! instanced), each kind with a strength. Pins keep nodes and numbers as
//! they are. Several parents are crossed: a branch of one grafted into
//! another.
//!
//! Every variant is checked as the editor would check it (no errors, no
//! selection newly off its parent's surface, evaluated within the budget
//! with instances to show) and a candidate that fails is drawn again.
//!
//! The same parents, seed and settings give the same variants on every
//! platform, byte for byte: the random numbers are integers (SplitMix64),
//! floats only see `+ - * /` and rounding (exact in IEEE arithmetic, unlike
//! `exp` or `sin`, whose last bits differ between libms), and nothing
//! depends on a hash map's order.

use std::collections::{BTreeMap, BTreeSet, HashSet};

use serde::{Deserialize, Serialize};

use crate::compile::Compiled;
use crate::document::{Document, Graph, InstanceNode, Node, NodeKind, SelectionParam, ShapeRef, Wire};
use crate::edit::fresh_id;
use crate::expr::Num;
use crate::index::GraphIndex;
use crate::problem::ProblemKind;

/// At most this many variants are made at once.
pub const MAX_VARIANTS: usize = 256;
/// A variant's candidates are drawn at most this many times.
pub const ATTEMPTS: u64 = 12;
/// Branches of more nodes than this are not duplicated or grafted (a
/// variation is a nudge, not a copy of the document).
const MAX_BRANCH_NODES: usize = 64;
/// How far a number moves at jitter strength 1: up to half its value either way.
const JITTER_RANGE: f64 = 0.5;
/// Structural mutations per variant at structure strength 1.
const MAX_STRUCTURAL: usize = 3;

/// What to vary and how much. Each strength is in [0, 1].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VariationSettings {
    /// How many variants.
    pub count: usize,
    /// The generation's seed: variant `k` draws from its own stream of it.
    pub seed: u64,
    /// The chance that a variant gets a new document seed.
    pub reseed: f64,
    /// The chance that each number changes, and how far (up to ±50% at 1).
    pub jitter: f64,
    /// The chance of a structural mutation (up to three at 1).
    pub structure: f64,
    /// The graph varied: the main graph, or a subgraph by id.
    pub scope: Option<String>,
    pub pins: Pins,
}

impl Default for VariationSettings {
    fn default() -> Self {
        VariationSettings {
            count: 12,
            seed: 1,
            reseed: 0.5,
            jitter: 0.3,
            structure: 0.3,
            scope: None,
            pins: Pins::default(),
        }
    }
}

/// What never changes: whole nodes (their kind, numbers and the wires
/// into them; they are never removed or moved to another parent) and
/// single numbers, by node id and the number's label (`scale`,
/// `selection.n`, `weight 2`: [`NodeKind::numbers_mut`]'s labels).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Pins {
    pub nodes: BTreeSet<String>,
    pub numbers: BTreeSet<(String, String)>,
}

impl Pins {
    pub fn node(&self, id: &str) -> bool {
        self.nodes.contains(id)
    }
    pub fn number(&self, id: &str, label: &str) -> bool {
        self.node(id) || self.numbers.contains(&(id.to_owned(), label.to_owned()))
    }
}

/// A variant and what was done to make it, for people.
#[derive(Clone, Debug, PartialEq)]
pub struct Variant {
    pub document: Document,
    pub changes: Vec<String>,
}

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum VariationError {
    #[error("there is no document to vary")]
    NoParents,
    #[error("at most {MAX_VARIANTS} variants are made at once, not {0}")]
    TooMany(usize),
    #[error("{name} strength {value} is not in [0, 1]")]
    Strength { name: &'static str, value: f64 },
    #[error("there is no subgraph `{0}` to vary")]
    NoSuchScope(String),
    #[error("the document to vary does not evaluate: {0}")]
    Invalid(String),
}

/// `settings.count` variants of `parents` (one: mutated; several: crossed,
/// then mutated). Each parent must evaluate. Each variant is the first of
/// its [`candidate`]s that is [`Quality::acceptable`], else its parent.
pub fn variations(parents: &[Document], settings: &VariationSettings) -> Result<Vec<Variant>, VariationError> {
    let mut variants = Vec::with_capacity(settings.count);
    each_variation(parents, settings, |variant, _, _| {
        variants.push(variant);
        Ok::<(), VariationError>(())
    })?;
    Ok(variants)
}

/// The variants of [`variations`], handed to `each` one at a time in order
/// with the program and evaluation that judged them (so that a caller that
/// draws them does not evaluate them again, and holds one evaluation at a
/// time); an error from `each` stops there.
pub fn each_variation<E: From<VariationError>>(
    parents: &[Document],
    settings: &VariationSettings,
    mut each: impl FnMut(Variant, &Compiled, &greeble::Evaluation) -> Result<(), E>,
) -> Result<(), E> {
    check(parents, settings)?;
    let mut baselines = Vec::with_capacity(parents.len());
    for parent in parents {
        baselines.push(Quality::evaluated(parent).map_err(VariationError::Invalid)?);
    }
    for k in 0..settings.count {
        let which = parent_of(parents, k);
        let parent_quality = &baselines[which].0;
        let made = (0..ATTEMPTS).find_map(|attempt| {
            let variant = candidate(parents, settings, k, attempt);
            let (quality, compiled, evaluation) = Quality::evaluated(&variant.document).ok()?;
            quality.acceptable(parent_quality).then_some((variant, compiled, evaluation))
        });
        match made {
            Some((variant, compiled, evaluation)) => each(variant, &compiled, &evaluation)?,
            None => {
                let (_, compiled, evaluation) = &baselines[which];
                each(unchanged(&parents[which]), compiled, evaluation)?;
            }
        }
    }
    Ok(())
}

/// Why variants of `parents` cannot be made with `settings`, if they cannot.
pub fn check(parents: &[Document], settings: &VariationSettings) -> Result<(), VariationError> {
    check_settings(settings)?;
    if parents.is_empty() {
        return Err(VariationError::NoParents);
    }
    if let Some(id) = settings.scope.as_deref()
        && parents.iter().any(|p| p.subgraph(id).is_none())
    {
        return Err(VariationError::NoSuchScope(id.to_owned()));
    }
    Ok(())
}

/// Which parent variant `k` starts from.
pub fn parent_of(parents: &[Document], k: usize) -> usize {
    k % parents.len().max(1)
}

/// Candidate `attempt` (0 to [`ATTEMPTS`] - 1) for variant `k`: its
/// parent crossed (with several parents) and mutated, from its own random
/// stream. Whether it is kept is [`Quality::acceptable`]'s to say, from its
/// evaluation, which a caller may run elsewhere (the editor's worker).
pub fn candidate(parents: &[Document], settings: &VariationSettings, k: usize, attempt: u64) -> Variant {
    let mut rng = Rng::new(settings.seed, k as u64 * ATTEMPTS + attempt);
    let which = parent_of(parents, k);
    let (mut document, mut changes) = (parents[which].clone(), Vec::new());
    if parents.len() > 1 {
        let other = (which + 1 + rng.below(parents.len() - 1)) % parents.len();
        cross(&mut document, &parents[other], settings.scope.as_deref(), &settings.pins, &mut rng, &mut changes);
    }
    mutate(&mut document, settings, &mut rng, &mut changes);
    Variant { document, changes }
}

/// The variant when no candidate held up: its parent, saying so.
pub fn unchanged(parent: &Document) -> Variant {
    Variant { document: parent.clone(), changes: vec!["unchanged: no mutation drawn kept the document valid".into()] }
}

fn check_settings(settings: &VariationSettings) -> Result<(), VariationError> {
    if settings.count > MAX_VARIANTS {
        return Err(VariationError::TooMany(settings.count));
    }
    for (name, value) in [("reseed", settings.reseed), ("jitter", settings.jitter), ("structure", settings.structure)] {
        if !(0.0..=1.0).contains(&value) {
            return Err(VariationError::Strength { name, value });
        }
    }
    Ok(())
}

/// What a document must keep to be a variant: it evaluates, within the
/// budget, with instances to show, and no more selections off their
/// parents' surfaces than its parent had.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quality {
    pub instances: usize,
    pub unsuited: usize,
}

impl Quality {
    /// Validates, compiles and evaluates `document` here.
    pub fn of(document: &Document) -> Result<Quality, String> {
        Quality::evaluated(document).map(|(quality, _, _)| quality)
    }

    /// [`Quality::of`], with the program and evaluation it judged.
    pub fn evaluated(document: &Document) -> Result<(Quality, Compiled, greeble::Evaluation), String> {
        let problems = document.validate();
        if let Some(error) = problems.iter().find(|p| p.is_error()) {
            return Err(error.message.clone());
        }
        let compiled = document.compile().map_err(|p| p.first().map_or_else(String::new, |p| p.message.clone()))?;
        let evaluation = compiled.evaluate();
        let quality = Quality::judge(&problems, &evaluation.report, document.settings.budget)?;
        Ok((quality, compiled, evaluation))
    }

    /// From a document's validation problems and its evaluation's report
    /// (made anywhere, with the document's own budget `budget`).
    pub fn judge(problems: &[crate::Problem], report: &greeble::EvalReport, budget: u64) -> Result<Quality, String> {
        if let Some(error) = problems.iter().find(|p| p.is_error()) {
            return Err(error.message.clone());
        }
        if report.truncated || report.interrupted {
            return Err(format!("it makes more than its budget of {budget} instances"));
        }
        Ok(Quality::counted(problems, report))
    }

    /// What a parent's variants must keep, counted without judging it: a
    /// parent stands as it is, even when its evaluation was cut short.
    pub fn counted(problems: &[crate::Problem], report: &greeble::EvalReport) -> Quality {
        let unsuited = problems.iter().filter(|p| p.kind == ProblemKind::UnsuitedSelection).count();
        Quality { instances: report.instances, unsuited }
    }

    /// Whether a candidate of this quality may stand for a parent of `parent`'s.
    pub fn acceptable(&self, parent: &Quality) -> bool {
        self.unsuited <= parent.unsuited && (self.instances > 0 || parent.instances == 0)
    }
}

/// Re-seeds, jitters and changes the structure of the scope's graph.
fn mutate(document: &mut Document, settings: &VariationSettings, rng: &mut Rng, changes: &mut Vec<String>) {
    if rng.chance(settings.reseed) {
        document.settings.seed = rng.next() >> 40;
        changes.push(format!("seed {}", document.settings.seed));
    }
    let scope = settings.scope.as_deref();
    let subgraphs: Vec<String> =
        document.subgraphs.iter().map(|s| s.id.clone()).filter(|id| Some(id.as_str()) != scope).collect();
    let meshes: Vec<String> = document.assets.iter().map(|a| a.id.clone()).collect();
    let Some(graph) = document.graph_of_mut(scope) else { return };
    let pins = &settings.pins;
    if settings.jitter > 0.0 {
        jitter(graph, settings.jitter, pins, rng, changes);
    }
    if rng.chance(settings.structure) {
        let count = 1 + (settings.structure * (MAX_STRUCTURAL - 1) as f64 * rng.unit()).round() as usize;
        for _ in 0..count {
            let done = match rng.below(6) {
                0 => swap_shape(graph, &meshes, pins, rng),
                1 => change_selection(graph, pins, rng),
                2 => duplicate_branch(graph, rng),
                3 => remove_branch(graph, pins, rng),
                4 => swap_branches(graph, pins, rng),
                _ => insert_instance(graph, &subgraphs, rng),
            };
            changes.extend(done);
        }
    }
}

/// Whether a number of this label is one the jitter moves, and whether it
/// is a count (a whole number).
fn jitterable(label: &str) -> Option<bool> {
    const COUNTS: [&str; 3] = ["selection.n", "selection.m", "count"];
    const AMOUNTS: [&str; 8] =
        ["scale", "size", "selection.h", "selection.p", "selection.spacing", "keep", "from", "to"];
    const NUMBERED: [&str; 3] = ["weight ", "value ", "param "];
    let base = label.split('.').next().unwrap_or(label);
    if COUNTS.contains(&label) {
        Some(true)
    } else if AMOUNTS.contains(&label) || AMOUNTS.contains(&base) || NUMBERED.iter().any(|p| label.starts_with(p)) {
        Some(false)
    } else {
        None
    }
}

/// Moves constant numbers within a range relative to their values (an
/// expression stays as written; a count stays whole and at least 1; a
/// fraction kept stays at most 1).
fn jitter(graph: &mut Graph, strength: f64, pins: &Pins, rng: &mut Rng, changes: &mut Vec<String>) {
    let mut moved = 0;
    for node in &mut graph.nodes {
        let id = node.id.clone();
        for (label, num) in node.kind.numbers_mut() {
            let (Some(count), Num::Const(value)) = (jitterable(&label), &*num) else { continue };
            if pins.number(&id, &label) || !rng.chance(strength) || *value == 0.0 {
                continue;
            }
            let factor = 1.0 + strength * JITTER_RANGE * (2.0 * rng.unit() - 1.0);
            let mut next = value * factor;
            next = if count {
                next.round().max(1.0)
            } else {
                // Four decimals: documents stay readable.
                (next * 1e4).round() / 1e4
            };
            if label == "keep" {
                next = next.min(1.0);
            }
            if next != *value {
                *num = Num::Const(next);
                moved += 1;
            }
        }
    }
    if moved > 0 {
        changes.push(format!("{moved} number{} jittered", if moved == 1 { "" } else { "s" }));
    }
}

/// A node and everything below it, in first-reached order (at most
/// `limit` nodes: `None` when there are more).
fn branch(links: &GraphIndex<'_>, top: usize, limit: usize) -> Option<Vec<usize>> {
    let mut seen = BTreeSet::from([top]);
    let mut order = vec![top];
    let mut at = 0;
    while at < order.len() {
        for &c in &links.children[order[at]] {
            if seen.insert(c) {
                order.push(c);
                if order.len() > limit {
                    return None;
                }
            }
        }
        at += 1;
    }
    Some(order)
}

/// The nodes below `top` (and it) that nothing outside reaches: what
/// removing the branch removes.
fn exclusive_branch(links: &GraphIndex<'_>, top: usize, limit: usize) -> Option<Vec<usize>> {
    let all = branch(links, top, limit)?;
    let mut kept: BTreeSet<usize> = BTreeSet::from([top]);
    // In first-reached order a node's parents inside the branch come first
    // unless the branch has a cycle, which validation refuses anyway.
    for &n in &all[1..] {
        if links.parents[n].iter().all(|p| kept.contains(p)) {
            kept.insert(n);
        }
    }
    Some(all.into_iter().filter(|n| kept.contains(n)).collect())
}

/// Nodes a structural change may start from: not the entry, not an output.
fn movable(node: &Node) -> bool {
    !matches!(node.kind, NodeKind::Root | NodeKind::Input | NodeKind::Output)
}

fn swap_shape(graph: &mut Graph, meshes: &[String], pins: &Pins, rng: &mut Rng) -> Option<String> {
    let details: Vec<usize> = (0..graph.nodes.len())
        .filter(|&i| matches!(graph.nodes[i].kind, NodeKind::Detail(_)) && !pins.node(&graph.nodes[i].id))
        .collect();
    let &i = rng.pick(&details)?;
    let node = &mut graph.nodes[i];
    let NodeKind::Detail(detail) = &mut node.kind else { return None };
    let mut shapes: Vec<ShapeRef> = [greeble::Shape::Cube, greeble::Shape::Cylinder, greeble::Shape::Sphere]
        .into_iter()
        .map(ShapeRef::from)
        .collect();
    shapes.extend(meshes.iter().map(|m| ShapeRef::Mesh(m.clone())));
    shapes.retain(|s| *s != detail.shape);
    let shape = rng.pick(&shapes)?.clone();
    let message = format!("`{}`: {} → {}", node.id, detail.shape, shape);
    detail.shape = shape;
    Some(message)
}

/// The shape a node is placed on: its nearest detail above (through values,
/// random picks and reroutes); the root's world counts as a cube.
fn parent_shape(graph: &Graph, links: &GraphIndex<'_>, node: usize) -> Option<greeble::Shape> {
    let mut at = *links.parents[node].first()?;
    for _ in 0..graph.nodes.len() {
        match &graph.nodes[at].kind {
            NodeKind::Detail(d) => return Some(d.shape.kind()),
            NodeKind::Root => return Some(greeble::Shape::Cube),
            NodeKind::Values(_) | NodeKind::Random(_) | NodeKind::Reroute => at = *links.parents[at].first()?,
            _ => return None,
        }
    }
    None
}

/// The selections a detail may change to, keeping its count where the new
/// one has one.
fn selections(n: f64) -> Vec<SelectionParam> {
    let c = |v: f64| Num::Const(v);
    vec![
        SelectionParam::Centre,
        SelectionParam::FaceUp,
        SelectionParam::FaceFront,
        SelectionParam::CubeFaces { axes: "xyz".into() },
        SelectionParam::CylinderLoop { n: c(n), h: c(0.0) },
        SelectionParam::SphereLoop { n: c(n), p: c(0.0) },
        SelectionParam::Grid {
            face: greeble::Face::Up,
            n: c(n.sqrt().round().max(1.0)),
            m: c(n.sqrt().round().max(1.0)),
        },
        SelectionParam::Row { axis: greeble::Axis::X, n: c(n) },
        SelectionParam::scatter(n),
        SelectionParam::Faces { facing: None, min_area: None },
        SelectionParam::Vertices { facing: None },
        SelectionParam::Edges { min_angle: None, along_edge: false },
    ]
}

fn change_selection(graph: &mut Graph, pins: &Pins, rng: &mut Rng) -> Option<String> {
    let details: Vec<(usize, greeble::Shape)> = {
        let links = GraphIndex::new(graph);
        (0..graph.nodes.len())
            .filter(|&i| matches!(graph.nodes[i].kind, NodeKind::Detail(_)) && !pins.node(&graph.nodes[i].id))
            .filter_map(|i| Some((i, parent_shape(graph, &links, i)?)))
            .collect()
    };
    let &(i, shape) = rng.pick(&details)?;
    let node = &mut graph.nodes[i];
    let NodeKind::Detail(detail) = &mut node.kind else { return None };
    let n = selection_count(&detail.selection).unwrap_or(4.0);
    let mut options = selections(n);
    options.retain(|s| {
        *s != detail.selection && crate::selection::selection_for_check(s).is_some_and(|core| core.suits(shape))
    });
    let selection = rng.pick(&options)?.clone();
    let message = format!("`{}`: {} → {}", node.id, selection_label(&detail.selection), selection_label(&selection));
    detail.selection = selection;
    Some(message)
}

/// How many points a selection asks for, when it says so in a constant.
fn selection_count(selection: &SelectionParam) -> Option<f64> {
    use SelectionParam as S;
    let n = match selection {
        S::CylinderLoop { n, .. } | S::SphereLoop { n, .. } | S::Row { n, .. } | S::Scatter { n, .. } => n,
        S::Grid { n, m, .. } => return Some(n.as_const()? * m.as_const()?),
        _ => return None,
    };
    n.as_const()
}

fn selection_label(selection: &SelectionParam) -> String {
    serde_json::to_value(selection)
        .ok()
        .and_then(|v| v.get("kind").and_then(|k| k.as_str()).map(str::to_owned))
        .unwrap_or_else(|| "selection".into())
}

/// Copies the branch `nodes` (of `from`, the first its top) into `into`
/// with fresh ids and their wires among them, offset by `offset`; returns
/// the copy's top.
fn graft(into: &mut Graph, from: &Graph, nodes: &[usize], offset: [f32; 2]) -> String {
    let mut taken: HashSet<String> = into.nodes.iter().map(|n| n.id.clone()).collect();
    let ids: Vec<String> = nodes.iter().map(|&i| from.nodes[i].id.clone()).collect();
    let fresh: Vec<String> = ids
        .iter()
        .map(|id| {
            let fresh = fresh_id(id, |c| taken.contains(c));
            taken.insert(fresh.clone());
            fresh
        })
        .collect();
    let renamed: BTreeMap<&str, &str> = ids.iter().map(String::as_str).zip(fresh.iter().map(String::as_str)).collect();
    for (&i, id) in nodes.iter().zip(&fresh) {
        let mut copy = from.nodes[i].clone();
        copy.id = id.clone();
        copy.position = [copy.position[0] + offset[0], copy.position[1] + offset[1]];
        into.nodes.push(copy);
    }
    let wires: Vec<Wire> = from
        .wires
        .iter()
        .filter_map(|w| Some(Wire::new(renamed.get(w.from.as_str())?, renamed.get(w.to.as_str())?)))
        .collect();
    into.wires.extend(wires);
    fresh[0].clone()
}

fn duplicate_branch(graph: &mut Graph, rng: &mut Rng) -> Option<String> {
    let links = GraphIndex::new(graph);
    let tops: Vec<usize> =
        (0..graph.nodes.len()).filter(|&i| movable(&graph.nodes[i]) && !links.parents[i].is_empty()).collect();
    let &top = rng.pick(&tops)?;
    let branch = branch(&links, top, MAX_BRANCH_NODES)?;
    if branch.iter().any(|&i| !movable(&graph.nodes[i])) {
        return None;
    }
    let parent = graph.nodes[links.parents[top][0]].id.clone();
    let source = graph.clone();
    let copy = graft(graph, &source, &branch, [40.0, 40.0]);
    graph.wires.push(Wire::new(&parent, &copy));
    Some(format!("duplicated the branch at `{}`", source.nodes[top].id))
}

fn remove_branch(graph: &mut Graph, pins: &Pins, rng: &mut Rng) -> Option<String> {
    let tops: Vec<usize> = (0..graph.nodes.len()).filter(|&i| movable(&graph.nodes[i])).collect();
    let &top = rng.pick(&tops)?;
    let branch = exclusive_branch(&GraphIndex::new(graph), top, MAX_BRANCH_NODES)?;
    if branch.iter().any(|&i| !movable(&graph.nodes[i]) || pins.node(&graph.nodes[i].id)) {
        return None;
    }
    let gone: Vec<String> = branch.iter().map(|&i| graph.nodes[i].id.clone()).collect();
    let message = format!("removed the branch at `{}`", graph.nodes[top].id);
    graph.remove_nodes(&gone.iter().map(String::as_str).collect());
    Some(message)
}

/// Two branches under different parents trade places (each wire keeps its
/// place in its parent's order).
fn swap_branches(graph: &mut Graph, pins: &Pins, rng: &mut Rng) -> Option<String> {
    let links = GraphIndex::new(graph);
    let tops: Vec<usize> =
        (0..graph.nodes.len()).filter(|&i| movable(&graph.nodes[i]) && links.parents[i].len() == 1).collect();
    let &a = rng.pick(&tops)?;
    let &b = rng.pick(&tops)?;
    let (pa, pb) = (links.parents[a][0], links.parents[b][0]);
    if pa == pb {
        return None;
    }
    // Each branch walked once: neither holds the other or the other's
    // parent, and neither holds a pinned node.
    let (Some(under_a), Some(under_b)) = (branch(&links, a, MAX_BRANCH_NODES), branch(&links, b, MAX_BRANCH_NODES))
    else {
        return None;
    };
    let pinned = |nodes: &[usize]| nodes.iter().any(|&n| pins.node(&graph.nodes[n].id));
    if under_a.contains(&b) || under_a.contains(&pb) || under_b.contains(&a) || under_b.contains(&pa) {
        return None;
    }
    if pinned(&under_a) || pinned(&under_b) {
        return None;
    }
    let (ida, idb) = (graph.nodes[a].id.clone(), graph.nodes[b].id.clone());
    let (ppa, ppb) = (graph.nodes[pa].id.clone(), graph.nodes[pb].id.clone());
    for wire in &mut graph.wires {
        if wire.from == ppa && wire.to == ida {
            wire.to = idb.clone();
        } else if wire.from == ppb && wire.to == idb {
            wire.to = ida.clone();
        }
    }
    Some(format!("swapped the branches at `{ida}` and `{idb}`"))
}

fn insert_instance(graph: &mut Graph, subgraphs: &[String], rng: &mut Rng) -> Option<String> {
    let subgraph = rng.pick(subgraphs)?.clone();
    let parents: Vec<usize> =
        (0..graph.nodes.len()).filter(|&i| matches!(graph.nodes[i].kind, NodeKind::Detail(_))).collect();
    let &parent = rng.pick(&parents)?;
    let taken: HashSet<String> = graph.nodes.iter().map(|n| n.id.clone()).collect();
    let id = fresh_id(&subgraph, |c| taken.contains(c));
    let at = graph.nodes[parent].position;
    let kind = NodeKind::Instance(InstanceNode { subgraph: subgraph.clone(), params: BTreeMap::new() });
    let parent_id = graph.nodes[parent].id.clone();
    graph.nodes.push(Node { id: id.clone(), name: None, position: [at[0] + 200.0, at[1] + 60.0], kind });
    graph.wires.push(Wire::new(&parent_id, &id));
    Some(format!("an instance of `{subgraph}` below `{parent_id}`"))
}

/// Crosses `document` with `other`: a branch of `other`'s graph replaces
/// one of `document`'s (the assets and subgraphs it uses come along when
/// `document` lacks them).
fn cross(
    document: &mut Document,
    other: &Document,
    scope: Option<&str>,
    pins: &Pins,
    rng: &mut Rng,
    changes: &mut Vec<String>,
) {
    let Some(donor) = other.graph_of(scope) else { return };
    let donors: Vec<usize> = (0..donor.nodes.len()).filter(|&i| movable(&donor.nodes[i])).collect();
    let Some(&top) = rng.pick(&donors) else { return };
    let Some(branch) = branch(&GraphIndex::new(donor), top, MAX_BRANCH_NODES) else { return };
    if branch.iter().any(|&i| !movable(&donor.nodes[i])) {
        return;
    }
    // What the branch uses that the document lacks.
    let mut meshes = BTreeSet::new();
    let mut subgraphs = BTreeSet::new();
    for &i in &branch {
        match &donor.nodes[i].kind {
            NodeKind::Detail(d) => meshes.extend(d.shape.mesh().map(str::to_owned)),
            NodeKind::Instance(inst) => {
                subgraphs.insert(inst.subgraph.clone());
            }
            _ => {}
        }
    }
    for mesh in meshes {
        if document.asset(&mesh).is_none()
            && let Some(asset) = other.asset(&mesh)
        {
            document.assets.push(asset.clone());
        }
    }
    for id in subgraphs {
        if document.subgraph(&id).is_none()
            && let Some(sub) = other.subgraph(&id)
        {
            document.subgraphs.push(sub.clone());
        }
    }
    let Some(graph) = document.graph_of_mut(scope) else { return };
    let links = GraphIndex::new(graph);
    let replaced: Vec<usize> =
        (0..graph.nodes.len()).filter(|&i| movable(&graph.nodes[i]) && !links.parents[i].is_empty()).collect();
    let Some(&old) = rng.pick(&replaced) else { return };
    let Some(gone) = exclusive_branch(&links, old, MAX_BRANCH_NODES) else { return };
    if gone.iter().any(|&i| !movable(&graph.nodes[i]) || pins.node(&graph.nodes[i].id)) {
        return;
    }
    let parent = graph.nodes[links.parents[old][0]].id.clone();
    let old_id = graph.nodes[old].id.clone();
    let at = graph.nodes[old].position;
    let from = donor.nodes[top].position;
    let gone: Vec<String> = gone.iter().map(|&i| graph.nodes[i].id.clone()).collect();
    graph.remove_nodes(&gone.iter().map(String::as_str).collect());
    let copy = graft(graph, donor, &branch, [at[0] - from[0], at[1] - from[1]]);
    graph.wires.push(Wire::new(&parent, &copy));
    changes.push(format!("the branch at `{old_id}` replaced by `{}` from the other parent", donor.nodes[top].id));
}

/// SplitMix64: integer random numbers, the same everywhere.
struct Rng(u64);

impl Rng {
    /// Stream `stream` of `seed`.
    fn new(seed: u64, stream: u64) -> Rng {
        let mut rng = Rng(seed ^ stream.wrapping_mul(0xA076_1D64_78BD_642F));
        rng.next();
        rng
    }

    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }

    fn chance(&mut self, p: f64) -> bool {
        p > 0.0 && self.unit() < p
    }

    /// Uniform in 0..n (n > 0).
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }

    fn pick<'a, T>(&mut self, items: &'a [T]) -> Option<&'a T> {
        (!items.is_empty()).then(|| &items[self.below(items.len())])
    }
}
