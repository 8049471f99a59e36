//! Compilation of a valid document to a core [`Program`].
//!
//! The graph is unfolded the way the free monad is bound: a values node
//! compiles what follows it once per value, with the value bound to its
//! name; a subgraph instance compiles the subgraph's body with its
//! parameters bound, and the body's `output` nodes continue with what is
//! wired after the instance, back in the caller's values. Compilation is
//! memoised on (node, bound values, instance context, nesting depth), so a
//! node wired below several parents is compiled once and shared.
//! Recursive subgraphs unfold to the document's `max_depth` levels of
//! nesting; deeper instances become cuts that an evaluation reaching them
//! reports ([`Compiled::evaluation_problems`] names the instance). The
//! evaluator's depth and size limits then trim the tree.
//!
//! The walk uses an explicit stack (no recursion, so no graph is too deep
//! for it) and is bounded: at most [`MAX_VISITS`] node visits,
//! [`MAX_PROGRAM_NODES`] program nodes and [`MAX_BINDINGS`] nested values;
//! past a bound it stops with an error naming the node where it stopped.

use std::collections::HashMap;

use glam::Vec3;
use greeble::random::{key_of_str, key_of_words, mix};
use greeble::{
    Alternative, Detail, EvalOptions, Material, MeshId, NodeId, Program, ProgramBuilder, Shape, Step, Variation,
};

use crate::document::{DetailNode, Document, InstanceNode, NodeKind, ShapeRef, ValueList};
use crate::expr::{Num, Vec3Param};
use crate::index::GraphIndex;
use crate::material::{Bound, ColorParam};
use crate::problem::{NodeRef, Problem, ProblemKind, sort_for_display};
use crate::selection::resolve;
use crate::validate::count_from;

/// The most program nodes a document may expand to.
pub const MAX_PROGRAM_NODES: usize = 1 << 18;
/// The most node visits one compilation makes (values multiplied by values
/// multiply the visits even where they place nothing).
pub const MAX_VISITS: usize = 1 << 18;
/// The most values bound at once along one path (values nodes nested in values nodes).
pub const MAX_BINDINGS: usize = 256;

/// A compiled document, ready to evaluate.
#[derive(Clone, Debug)]
pub struct Compiled {
    pub program: Program,
    /// The document's settings as evaluation options.
    pub options: EvalOptions,
    /// For each instance `origin`, the document node that made it.
    pub origins: Vec<NodeRef>,
    /// Each mesh's own material (its asset's, from its file), in the order
    /// of [`Program::meshes`].
    pub mesh_materials: Vec<Material>,
    /// The document's warnings, from validation and compilation (it went ahead regardless).
    pub warnings: Vec<Problem>,
}

impl Compiled {
    /// Evaluates with the document's settings.
    pub fn evaluate(&self) -> greeble::Evaluation {
        self.program.evaluate(&self.options)
    }
    /// The document node behind an instance's `origin`.
    pub fn origin(&self, origin: u32) -> Option<&NodeRef> {
        self.origins.get(origin as usize)
    }

    /// What an evaluation with `report` cut, as warnings naming the node
    /// where the cut happened (nothing is cut silently).
    pub fn evaluation_problems(&self, report: &greeble::EvalReport) -> Vec<Problem> {
        let mut problems = Vec::new();
        if let Some(origin) = report.cut_at {
            let message = format!(
                "subgraph instances nest {} deep here, the depth limit: deeper ones are cut (raise the depth limit to see more)",
                self.options.max_depth.min(greeble::eval::MAX_DEPTH_LIMIT)
            );
            problems.push(Problem::warning(ProblemKind::NestingCut, self.origin(origin).cloned(), message));
        }
        if let Some(origin) = report.depth_limited_at {
            let message = format!(
                "placements {} levels deep, the depth limit, are cut below this node; raise the depth limit to see more",
                self.options.max_depth.min(greeble::eval::MAX_DEPTH_LIMIT)
            );
            problems.push(Problem::warning(ProblemKind::DepthCut, self.origin(origin).cloned(), message));
        }
        problems
    }
}

impl Document {
    /// Validates and compiles. On failure, every problem comes back (errors
    /// first, then warnings), from validation or from values that only
    /// compilation sees (an expression giving a negative count), each naming
    /// its node: nothing needs validating again.
    pub fn compile(&self) -> Result<Compiled, Vec<Problem>> {
        let problems = self.validate();
        if problems.iter().any(Problem::is_error) {
            return Err(problems);
        }
        let graphs: Vec<(Option<&str>, GraphIndex<'_>)> = std::iter::once((None, &self.graph))
            .chain(self.subgraphs.iter().map(|s| (Some(s.id.as_str()), &s.graph)))
            .map(|(name, graph)| (name, GraphIndex::new(graph)))
            .collect();
        let subgraph_index: HashMap<&str, usize> =
            self.subgraphs.iter().enumerate().map(|(i, s)| (s.id.as_str(), i + 1)).collect();
        let mut compiler = Compiler {
            doc: self,
            graphs: &graphs,
            subgraph_index,
            builder: self.assets.iter().fold(ProgramBuilder::new(), |mut builder, asset| {
                builder.mesh(asset.mesh().clone());
                builder
            }),
            origins: Vec::new(),
            origin_index: HashMap::new(),
            memo: IndexMap::default(),
            envs: Envs::new(),
            frames: Interner::default(),
            errors: Vec::new(),
            max_nesting: self.settings.max_depth.min(greeble::eval::MAX_DEPTH_LIMIT),
            visits: 0,
        };
        let empty = Envs::EMPTY;
        let top = compiler.frames.intern(Frame { graph: 0, instance: usize::MAX, env: empty, parent: 0, key: 0 });
        let Some(root) = graphs[0].1.entry else {
            return Err(problems); // validation reports the missing root
        };
        let roots = compiler.run(Key { graph: 0, node: root, env: empty, frame: top, nesting: 0 });
        let Compiler { errors, origins, builder, .. } = compiler;
        if !errors.is_empty() {
            let mut all = errors;
            all.extend(problems);
            sort_for_display(&mut all);
            return Err(all);
        }
        let program = builder.finish(roots).map_err(|e| {
            let node = e.origin.and_then(|o| origins.get(o as usize).cloned());
            let mut all = vec![Problem::error(ProblemKind::TooLarge, node, e.message)];
            all.extend(problems.iter().cloned());
            all
        })?;
        let s = &self.settings;
        let options = EvalOptions {
            seed: s.seed,
            max_depth: s.max_depth,
            min_size: s.min_size as f32,
            // A document (a file, a share link) cannot ask for more than MAX_BUDGET.
            budget: usize::try_from(s.budget.min(crate::document::MAX_BUDGET)).unwrap_or(usize::MAX),
        };
        let mesh_materials = self.assets.iter().map(crate::Asset::own_material).collect();
        Ok(Compiled { program, options, origins, mesh_materials, warnings: problems })
    }
}

/// Bound values as persistent lists: each environment is its parent plus
/// one binding, stored once and named by its index (0 is the empty one), so
/// that memory grows by one entry per binding made, whatever the nesting.
/// A later binding shadows an earlier one. Each keeps its random key, which
/// folds the bindings' words in binding order (as `key_of_words` over them).
struct Envs {
    entries: Vec<EnvEntry>,
    names: Vec<String>,
    name_ids: HashMap<String, u32>,
    index: IndexMap<(u32, u32, u64), u32>,
}

#[derive(Clone, Copy)]
struct EnvEntry {
    parent: u32,
    name: u32,
    bits: u64,
    key: u64,
    /// How many bindings the environment holds.
    len: u32,
}

impl Envs {
    /// The empty environment.
    const EMPTY: u32 = 0;

    fn new() -> Envs {
        let empty = EnvEntry { parent: 0, name: u32::MAX, bits: 0, key: key_of_words(std::iter::empty()), len: 0 };
        Envs { entries: vec![empty], names: Vec::new(), name_ids: HashMap::new(), index: IndexMap::default() }
    }

    /// `env` with `name` bound to `value`.
    fn with(&mut self, env: u32, name: &str, value: f64) -> u32 {
        let name_id = match self.name_ids.get(name) {
            Some(&id) => id,
            None => {
                let id = self.names.len() as u32;
                self.names.push(name.to_owned());
                self.name_ids.insert(name.to_owned(), id);
                id
            }
        };
        let bits = value.to_bits();
        if let Some(&known) = self.index.get(&(env, name_id, bits)) {
            return known;
        }
        let parent = self.entries[env as usize];
        let words = name.bytes().map(u32::from).chain([bits as u32, (bits >> 32) as u32, u32::MAX]);
        let key = words.fold(parent.key, |k, w| mix(k, w as u64));
        let id = self.entries.len() as u32;
        self.entries.push(EnvEntry { parent: env, name: name_id, bits, key, len: parent.len + 1 });
        self.index.insert((env, name_id, bits), id);
        id
    }

    /// The value bound to `name` in `env` (the latest binding).
    fn get(&self, env: u32, name: &str) -> Option<f64> {
        let name = *self.name_ids.get(name)?;
        let mut at = env;
        while at != Self::EMPTY {
            let entry = &self.entries[at as usize];
            if entry.name == name {
                return Some(f64::from_bits(entry.bits));
            }
            at = entry.parent;
        }
        None
    }

    fn key(&self, env: u32) -> u64 {
        self.entries[env as usize].key
    }

    fn len(&self, env: u32) -> u32 {
        self.entries[env as usize].len
    }
}

/// The context of an instance: where its `output` nodes continue.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
struct Frame {
    graph: usize,
    instance: usize,
    /// The caller's environment (interned).
    env: u32,
    parent: u32,
    /// Mixed into the random keys of everything inside the instance, so two
    /// instances of one subgraph side by side vary independently.
    key: u64,
}

/// Values stored once and referred to by index, so memo keys are small.
struct Interner<T> {
    items: Vec<T>,
    index: HashMap<T, u32>,
}

impl<T> Default for Interner<T> {
    fn default() -> Self {
        Interner { items: Vec::new(), index: HashMap::new() }
    }
}

impl<T: Clone + Eq + std::hash::Hash> Interner<T> {
    fn intern(&mut self, item: T) -> u32 {
        if let Some(&i) = self.index.get(&item) {
            return i;
        }
        let i = self.items.len() as u32;
        self.items.push(item.clone());
        self.index.insert(item, i);
        i
    }
    fn get(&self, i: u32) -> &T {
        &self.items[i as usize]
    }
}

/// One node compiled in one context: what the memo is keyed on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
struct Key {
    graph: usize,
    node: usize,
    env: u32,
    frame: u32,
    nesting: u32,
}

/// A fast hasher for the compiler's own small integer keys (indices it made
/// itself, so no input can pick colliding ones): a multiply and a rotate per
/// word, as rustc's FxHasher.
#[derive(Default)]
struct IndexHasher(u64);

impl std::hash::Hasher for IndexHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut word = [0u8; 8];
            word[..chunk.len()].copy_from_slice(chunk);
            self.write_u64(u64::from_le_bytes(word));
        }
    }
    fn write_u32(&mut self, v: u32) {
        self.write_u64(v as u64);
    }
    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(5) ^ v).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
    fn write_usize(&mut self, v: usize) {
        self.write_u64(v as u64);
    }
}

type IndexMap<K, V> = HashMap<K, V, std::hash::BuildHasherDefault<IndexHasher>>;

/// Work on the explicit stack. Each `Visit` leaves exactly one result (the
/// program nodes its node places at one point of its parent) on the result
/// stack; each `Finish` takes the results of the visits it was pushed with.
enum Task {
    Visit(Key),
    /// Concatenates the last `count` results (roots, values, outputs, instances).
    Concat {
        key: Key,
        count: usize,
    },
    /// The last `count` results are the children of the detail `id`.
    Detail {
        key: Key,
        id: NodeId,
        count: usize,
    },
    /// The last results are the alternatives of the choice `id`, one per weight.
    Choice {
        key: Key,
        id: NodeId,
        weights: Vec<f32>,
    },
}

/// A problem found while compiling one node: its kind and its words.
type Fail = (ProblemKind, String);

struct Compiler<'d> {
    doc: &'d Document,
    graphs: &'d [(Option<&'d str>, GraphIndex<'d>)],
    /// Subgraph id to its index in `graphs`.
    subgraph_index: HashMap<&'d str, usize>,
    builder: ProgramBuilder,
    origins: Vec<NodeRef>,
    origin_index: HashMap<NodeRef, u32>,
    memo: IndexMap<Key, Vec<NodeId>>,
    envs: Envs,
    frames: Interner<Frame>,
    errors: Vec<Problem>,
    max_nesting: u32,
    visits: usize,
}

impl Compiler<'_> {
    fn node_ref(&self, graph: usize, node: usize) -> NodeRef {
        let (subgraph, index) = &self.graphs[graph];
        NodeRef::new(*subgraph, &index.node(node).id)
    }

    /// Compiles from `start` to the end; the roots of the program.
    fn run(&mut self, start: Key) -> Vec<NodeId> {
        let mut tasks = vec![Task::Visit(start)];
        let mut results: Vec<Vec<NodeId>> = Vec::new();
        while let Some(task) = tasks.pop() {
            match task {
                Task::Visit(key) => {
                    if let Some(known) = self.memo.get(&key) {
                        results.push(known.clone());
                        continue;
                    }
                    self.visits += 1;
                    if self.visits > MAX_VISITS || self.builder.len() > MAX_PROGRAM_NODES {
                        let at = self.node_ref(key.graph, key.node);
                        let message = format!(
                            "the graph expands past the limit here ({MAX_VISITS} steps or {MAX_PROGRAM_NODES} program nodes): values multiplied by values, or deep recursion"
                        );
                        self.errors.push(Problem::error(ProblemKind::TooLarge, Some(at), message));
                        return Vec::new();
                    }
                    if let Err((kind, message)) = self.visit(key, &mut tasks, &mut results) {
                        let at = self.node_ref(key.graph, key.node);
                        if !self.errors.iter().any(|e| e.node.as_ref() == Some(&at) && e.message == message) {
                            self.errors.push(Problem::error(kind, Some(at), message));
                        }
                        if kind == ProblemKind::TooDeep || kind == ProblemKind::TooLarge {
                            return Vec::new();
                        }
                        self.memo.insert(key, Vec::new());
                        results.push(Vec::new());
                    }
                }
                Task::Concat { key, count } => {
                    let placed: Vec<NodeId> = results.drain(results.len() - count..).flatten().collect();
                    self.memo.insert(key, placed.clone());
                    results.push(placed);
                }
                Task::Detail { key, id, count } => {
                    let children: Vec<NodeId> = results.drain(results.len() - count..).flatten().collect();
                    self.builder.set_children(id, children);
                    results.push(vec![id]);
                    self.memo.insert(key, vec![id]);
                }
                Task::Choice { key, id, weights } => {
                    let alternatives: Vec<Alternative> = results
                        .drain(results.len() - weights.len()..)
                        .zip(weights)
                        .map(|(nodes, weight)| Alternative { weight, nodes })
                        .collect();
                    self.builder.set_alternatives(id, alternatives);
                    results.push(vec![id]);
                    self.memo.insert(key, vec![id]);
                }
            }
        }
        results.pop().unwrap_or_default()
    }

    /// Pushes the work for one node: either its result, or a finishing task
    /// followed by the visits it needs (in reverse, so they run in order).
    fn visit(&mut self, key: Key, tasks: &mut Vec<Task>, results: &mut Vec<Vec<NodeId>>) -> Result<(), Fail> {
        let graphs = self.graphs;
        let (_, index) = &graphs[key.graph];
        let node = index.node(key.node);
        let child_keys = |env: u32| {
            index.children[key.node].iter().map(move |&child| Key { node: child, env, ..key }).collect::<Vec<_>>()
        };
        let push_all = |tasks: &mut Vec<Task>, finish: Task, visits: Vec<Key>| {
            tasks.push(finish);
            tasks.extend(visits.into_iter().rev().map(Task::Visit));
        };
        match &node.kind {
            // A reroute passes through: its children stand on what its parent places.
            NodeKind::Root | NodeKind::Input | NodeKind::Reroute => {
                let visits = child_keys(key.env);
                push_all(tasks, Task::Concat { key, count: visits.len() }, visits);
            }
            NodeKind::Done => {
                self.memo.insert(key, Vec::new());
                results.push(Vec::new());
            }
            NodeKind::Detail(d) => {
                let here = self.node_ref(key.graph, key.node);
                let step = self.step(d, &here, key)?;
                let origin = self.origin(&here);
                let id = self.builder.detail(step, Some(origin));
                // Known before its children, so a loop back to it (recursion) refers to it.
                self.memo.insert(key, vec![id]);
                let visits = child_keys(key.env);
                push_all(tasks, Task::Detail { key, id, count: visits.len() }, visits);
            }
            NodeKind::Values(v) => {
                if self.envs.len(key.env) as usize >= MAX_BINDINGS {
                    return Err((ProblemKind::TooDeep, format!("more than {MAX_BINDINGS} values are nested here")));
                }
                let list = values(&v.values, &self.envs, key.env)?;
                let children = index.children[key.node].len();
                if self.visits + list.len().saturating_mul(children) > MAX_VISITS {
                    let message =
                        format!("the graph expands past the limit here ({MAX_VISITS} steps): too many values");
                    return Err((ProblemKind::TooLarge, message));
                }
                let mut visits = Vec::with_capacity(list.len() * children);
                for value in list {
                    let bound = self.envs.with(key.env, &v.variable, value);
                    visits.extend(child_keys(bound));
                }
                push_all(tasks, Task::Concat { key, count: visits.len() }, visits);
            }
            NodeKind::Random(r) => {
                let here = self.node_ref(key.graph, key.node);
                let frame_key = self.frames.get(key.frame).key;
                let stream = mix(
                    key_of_str(r.key.as_deref().unwrap_or(&here.to_string())),
                    mix(self.envs.key(key.env), frame_key),
                );
                let mut weights = Vec::with_capacity(index.children[key.node].len());
                for i in 0..index.children[key.node].len() {
                    let weight = match r.weights.get(i) {
                        Some(w) => eval(w, &self.envs, key.env)?,
                        None => 1.0,
                    };
                    if !(weight.is_finite() && weight >= 0.0) {
                        return Err((
                            ProblemKind::OutOfRange,
                            format!("weight {} is {weight}, not a finite number >= 0", i + 1),
                        ));
                    }
                    weights.push(weight as f32);
                }
                let id = self.builder.choice(stream);
                let visits = child_keys(key.env);
                tasks.push(Task::Choice { key, id, weights });
                tasks.extend(visits.into_iter().rev().map(Task::Visit));
            }
            NodeKind::Instance(inst) => {
                if key.nesting >= self.max_nesting {
                    // Not built; an evaluation that reaches it says so (Compiled::evaluation_problems).
                    let here = self.node_ref(key.graph, key.node);
                    let origin = self.origin(&here);
                    let cut = vec![self.builder.cut(origin)];
                    self.memo.insert(key, cut.clone());
                    results.push(cut);
                    return Ok(());
                }
                let env = self.instance_env(inst, key.env)?;
                let Some(&sub) = self.subgraph_index.get(inst.subgraph.as_str()) else {
                    return Err((ProblemKind::MissingSubgraph, format!("no subgraph `{}`", inst.subgraph)));
                };
                let Some(entry) = graphs[sub].1.entry else {
                    return Err((ProblemKind::EntryNodes, format!("subgraph `{}` has no input", inst.subgraph)));
                };
                let here = self.node_ref(key.graph, key.node);
                let parent_key = self.frames.get(key.frame).key;
                let frame = self.frames.intern(Frame {
                    graph: key.graph,
                    instance: key.node,
                    env: key.env,
                    parent: key.frame,
                    key: mix(parent_key, key_of_str(&here.to_string())),
                });
                let inner = Key { graph: sub, node: entry, env, frame, nesting: key.nesting + 1 };
                push_all(tasks, Task::Concat { key, count: 1 }, vec![inner]);
            }
            NodeKind::Output => {
                if key.frame == 0 {
                    self.memo.insert(key, Vec::new());
                    results.push(Vec::new());
                } else {
                    let Frame { graph, instance, env, parent, .. } = self.frames.get(key.frame).clone();
                    let (_, caller) = &graphs[graph];
                    let nesting = key.nesting.saturating_sub(1);
                    let visits: Vec<Key> = caller.children[instance]
                        .iter()
                        .map(|&child| Key { graph, node: child, env, frame: parent, nesting })
                        .collect();
                    push_all(tasks, Task::Concat { key, count: visits.len() }, visits);
                }
            }
        }
        Ok(())
    }

    fn origin(&mut self, node: &NodeRef) -> u32 {
        if let Some(&o) = self.origin_index.get(node) {
            return o;
        }
        let o = self.origins.len() as u32;
        self.origins.push(node.clone());
        self.origin_index.insert(node.clone(), o);
        o
    }

    /// The environment inside an instance: its subgraph's parameters, bound in order.
    fn instance_env(&mut self, inst: &InstanceNode, env: u32) -> Result<u32, Fail> {
        let Some(sub) = self.doc.subgraph(&inst.subgraph) else {
            return Err((ProblemKind::MissingSubgraph, format!("no subgraph `{}`", inst.subgraph)));
        };
        let mut inner = Envs::EMPTY;
        for p in &sub.params {
            let value = match inst.params.get(&p.name) {
                Some(n) => eval(n, &self.envs, env)?,
                None => p.default,
            };
            if !value.is_finite() {
                return Err((
                    ProblemKind::NotFinite,
                    format!("parameter `{}` is {value}, not a finite number", p.name),
                ));
            }
            inner = self.envs.with(inner, &p.name, value);
        }
        Ok(inner)
    }

    fn step(&self, d: &DetailNode, here: &NodeRef, key: Key) -> Result<Step, Fail> {
        let (envs, env) = (&self.envs, key.env);
        let selection = resolve(&d.selection, |n| eval(n, envs, env))?;
        let scale = vec3(&d.scale, "scale", envs, env)?;
        let size = vec3(&d.size, "size", envs, env)?;
        let up = vec3(&d.up, "up", envs, env)?;
        if up == Vec3::ZERO {
            return Err((ProblemKind::ZeroUp, "up is the zero vector".into()));
        }
        let scalar = |n: &Num, what: &str| -> Result<f32, Fail> {
            let v = eval(n, envs, env)?;
            if v.is_finite() {
                Ok(v as f32)
            } else {
                Err((ProblemKind::NotFinite, format!("{what} is {v}, not a finite number")))
            }
        };
        let variation = Variation {
            keep: scalar(&d.variation.keep, "keep")?,
            scale_jitter: scalar(&d.variation.scale_jitter, "scale_jitter")?,
            spin_jitter: scalar(&d.variation.spin_jitter, "spin_jitter")?,
            hue_jitter: scalar(&d.variation.hue_jitter, "hue_jitter")?,
            value_jitter: scalar(&d.variation.value_jitter, "value_jitter")?,
        };
        if !(0.0..=1.0).contains(&variation.keep) {
            return Err((ProblemKind::OutOfRange, format!("keep {} is not a probability in [0, 1]", variation.keep)));
        }
        if !(0.0..1.0).contains(&variation.scale_jitter) {
            return Err((ProblemKind::OutOfRange, format!("scale_jitter {} is not in [0, 1)", variation.scale_jitter)));
        }
        if !(0.0..=0.5).contains(&variation.hue_jitter) {
            return Err((ProblemKind::OutOfRange, format!("hue_jitter {} is not in [0, 0.5]", variation.hue_jitter)));
        }
        if !(0.0..=1.0).contains(&variation.value_jitter) {
            return Err((ProblemKind::OutOfRange, format!("value_jitter {} is not in [0, 1]", variation.value_jitter)));
        }
        let unit = |n: &Option<Num>, what: &str| -> Result<Option<f32>, Fail> {
            let Some(n) = n else { return Ok(None) };
            let v = scalar(n, what)?;
            Bound::Unit.check(what, f64::from(v)).map(|_| Some(v)).map_err(|m| (ProblemKind::OutOfRange, m))
        };
        let colour = |c: &Option<ColorParam>, emissive: bool| -> Result<Option<[f32; 3]>, Fail> {
            let Some(c) = c else { return Ok(None) };
            let mut values = [0.0; 3];
            for (value, (name, n, bound)) in values.iter_mut().zip(c.channels(emissive).into_iter().flatten()) {
                *value = bound.check(name, f64::from(scalar(n, name)?)).map_err(|m| (ProblemKind::OutOfRange, m))?;
            }
            Ok(Some(c.linear(values)))
        };
        let m = &d.material;
        let material = Material {
            color: colour(&m.color, false)?,
            metallic: unit(&m.metallic, "metallic")?,
            roughness: unit(&m.roughness, "roughness")?,
            emissive: colour(&m.emissive, true)?,
        };
        let name = d.key.clone().unwrap_or_else(|| here.to_string());
        let key = mix(key_of_str(&name), mix(envs.key(env), self.frames.get(key.frame).key));
        let shape = match &d.shape {
            ShapeRef::Primitive(shape) => *shape,
            // Validation checked that the asset exists.
            ShapeRef::Mesh(id) => {
                let index = self.doc.assets.iter().position(|a| &a.id == id).unwrap_or(0);
                Shape::Mesh(MeshId(index as u32))
            }
        };
        let detail = Detail { shape, selection, scale, size, up };
        Ok(Step { detail, variation, material, key: Some(key) })
    }
}

/// A parameter's value in `env`; an unbound name (which validation rules
/// out) is reported like validation reports it.
fn eval(n: &Num, envs: &Envs, env: u32) -> Result<f64, Fail> {
    n.eval(|name| envs.get(env, name)).map_err(|e| (ProblemKind::UnboundValue, e.to_string()))
}

fn vec3(v: &Vec3Param, what: &str, envs: &Envs, env: u32) -> Result<Vec3, Fail> {
    let [x, y, z] = v.components().map(|c| eval(c, envs, env));
    let out = Vec3::new(x? as f32, y? as f32, z? as f32);
    if out.is_finite() {
        Ok(out)
    } else {
        Err((ProblemKind::NotFinite, format!("{what} is {out}, not a finite vector")))
    }
}

/// The values of a values node, in order.
fn values(list: &ValueList, envs: &Envs, env: u32) -> Result<Vec<f64>, Fail> {
    let out = match list {
        ValueList::List(items) => items.iter().map(|n| eval(n, envs, env)).collect::<Result<Vec<_>, _>>()?,
        ValueList::Range(r) => {
            let (from, to) = (eval(&r.from, envs, env)?, eval(&r.to, envs, env)?);
            let count = count_from(eval(&r.count, envs, env)?, greeble::MAX_SELECTION_POINTS)
                .map_err(|e| (ProblemKind::BadCount, format!("count: {e}")))?;
            match count {
                0 => Vec::new(),
                1 => vec![from],
                _ => (0..count).map(|i| from + (to - from) * i as f64 / (count - 1) as f64).collect(),
            }
        }
    };
    match out.iter().find(|v| !v.is_finite()) {
        Some(bad) => Err((ProblemKind::NotFinite, format!("a value is {bad}, not a finite number"))),
        None => Ok(out),
    }
}
