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
//! nesting; the evaluator's depth and size limits then trim the tree.

use std::collections::HashMap;

use glam::Vec3;
use greeble::random::{key_of_str, key_of_words, mix};
use greeble::{Alternative, Detail, EvalOptions, NodeId, Program, ProgramBuilder, Step, Variation};

use crate::document::{DetailNode, Document, Graph, NodeKind, ValueList};
use crate::expr::{Num, Vec3Param};
use crate::problem::{NodeRef, Problem};
use crate::selection::resolve;
use crate::validate::count_from;

/// The most program nodes a document may expand to.
pub const MAX_PROGRAM_NODES: usize = 1 << 18;

/// A compiled document, ready to evaluate.
#[derive(Clone, Debug)]
pub struct Compiled {
    pub program: Program,
    /// The document's settings as evaluation options.
    pub options: EvalOptions,
    /// For each instance `origin`, the document node that made it.
    pub origins: Vec<NodeRef>,
    /// The document's warnings (compilation went ahead regardless).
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
}

impl Document {
    /// Validates and compiles; errors (from validation, or values that only
    /// compilation sees, such as an expression giving a negative count)
    /// come back as problems naming their nodes.
    pub fn compile(&self) -> Result<Compiled, Vec<Problem>> {
        let problems = self.validate();
        if problems.iter().any(Problem::is_error) {
            return Err(problems.into_iter().filter(Problem::is_error).collect());
        }
        let graphs: Vec<Indexed> = std::iter::once((None, &self.graph))
            .chain(self.subgraphs.iter().map(|s| (Some(s.id.as_str()), &s.graph)))
            .map(|(name, graph)| Indexed::new(name, graph))
            .collect();
        let mut compiler = Compiler {
            doc: self,
            graphs: &graphs,
            builder: ProgramBuilder::new(),
            origins: Vec::new(),
            origin_index: HashMap::new(),
            memo: HashMap::new(),
            frames: vec![Frame { graph: 0, instance: usize::MAX, env: Env::default(), parent: 0, key: 0 }],
            frame_index: HashMap::new(),
            errors: Vec::new(),
            max_nesting: self.settings.max_depth.min(greeble::eval::MAX_DEPTH_LIMIT),
        };
        let root = graphs[0].entry.expect("validation guarantees one root");
        let roots = compiler.node(0, root, &Env::default(), 0, 0);
        if !compiler.errors.is_empty() {
            return Err(compiler.errors);
        }
        let origins = compiler.origins;
        let program = compiler.builder.finish(roots).map_err(|e| {
            let node = e.origin.and_then(|o| origins.get(o as usize).cloned());
            vec![Problem::error(node, e.message)]
        })?;
        let s = &self.settings;
        let options = EvalOptions {
            seed: s.seed,
            max_depth: s.max_depth,
            min_size: s.min_size as f32,
            // A document (a file, a share link) cannot ask for more than MAX_BUDGET.
            budget: usize::try_from(s.budget.min(crate::document::MAX_BUDGET)).unwrap_or(usize::MAX),
        };
        Ok(Compiled { program, options, origins, warnings: problems })
    }
}

/// A graph with ids resolved to indices.
struct Indexed<'d> {
    subgraph: Option<&'d str>,
    graph: &'d Graph,
    children: Vec<Vec<usize>>,
    /// The root (main graph) or input (subgraph) node.
    entry: Option<usize>,
}

impl<'d> Indexed<'d> {
    fn new(subgraph: Option<&'d str>, graph: &'d Graph) -> Self {
        let index: HashMap<&str, usize> = graph.nodes.iter().enumerate().map(|(i, n)| (n.id.as_str(), i)).collect();
        let mut children = vec![Vec::new(); graph.nodes.len()];
        for w in &graph.wires {
            if let (Some(&from), Some(&to)) = (index.get(w.from.as_str()), index.get(w.to.as_str())) {
                children[from].push(to);
            }
        }
        let entry = graph.nodes.iter().position(|n| matches!(n.kind, NodeKind::Root | NodeKind::Input));
        Indexed { subgraph, graph, children, entry }
    }
    fn node_ref(&self, node: usize) -> NodeRef {
        NodeRef::new(self.subgraph, &self.graph.nodes[node].id)
    }
}

/// Bound values, in binding order; a later binding shadows an earlier one.
/// Values are kept as bits so that environments can be hashed.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
struct Env(Vec<(String, u64)>);

impl Env {
    fn get(&self, name: &str) -> Option<f64> {
        self.0.iter().rev().find(|(n, _)| n == name).map(|(_, bits)| f64::from_bits(*bits))
    }
    fn with(&self, name: &str, value: f64) -> Env {
        let mut env = self.clone();
        env.0.push((name.to_owned(), value.to_bits()));
        env
    }
    fn key(&self) -> u64 {
        key_of_words(
            self.0
                .iter()
                .flat_map(|(n, bits)| n.bytes().map(u32::from).chain([*bits as u32, (*bits >> 32) as u32, u32::MAX])),
        )
    }
}

/// The context of an instance: where its `output` nodes continue.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
struct Frame {
    graph: usize,
    instance: usize,
    env: Env,
    parent: u32,
    /// Mixed into the random keys of everything inside the instance, so two
    /// instances of one subgraph side by side vary independently.
    key: u64,
}

type MemoKey = (usize, usize, Env, u32, u32);

struct Compiler<'d> {
    doc: &'d Document,
    graphs: &'d [Indexed<'d>],
    builder: ProgramBuilder,
    origins: Vec<NodeRef>,
    origin_index: HashMap<NodeRef, u32>,
    memo: HashMap<MemoKey, Vec<NodeId>>,
    frames: Vec<Frame>,
    frame_index: HashMap<Frame, u32>,
    errors: Vec<Problem>,
    max_nesting: u32,
}

impl Compiler<'_> {
    /// Compiles node `n` of graph `g`: the program nodes it places at one
    /// point of its parent.
    fn node(&mut self, g: usize, n: usize, env: &Env, frame: u32, nesting: u32) -> Vec<NodeId> {
        let key: MemoKey = (g, n, env.clone(), frame, nesting);
        if let Some(known) = self.memo.get(&key) {
            return known.clone();
        }
        if self.builder.len() > MAX_PROGRAM_NODES {
            if self.errors.is_empty() {
                let at = self.graphs[g].node_ref(n);
                self.errors.push(Problem::error(Some(at), format!("the graph expands to more than {MAX_PROGRAM_NODES} program nodes here (values multiplied by values, or deep recursion)")));
            }
            return Vec::new();
        }
        let graphs = self.graphs;
        let graph = &graphs[g];
        let node = &graph.graph.nodes[n];
        let here = graph.node_ref(n);
        let result = match &node.kind {
            NodeKind::Root | NodeKind::Input => self.children(g, n, env, frame, nesting),
            NodeKind::Done => Vec::new(),
            NodeKind::Detail(d) => match self.step(d, &here, env, frame) {
                Ok(step) => {
                    let origin = self.origin(&here);
                    let id = self.builder.detail(step, Some(origin));
                    self.memo.insert(key.clone(), vec![id]);
                    let children = self.children(g, n, env, frame, nesting);
                    self.builder.set_children(id, children);
                    vec![id]
                }
                Err(message) => self.fail(here, message),
            },
            NodeKind::Values(v) => match values(&v.values, env) {
                Ok(list) => {
                    let mut placed = Vec::new();
                    for value in list {
                        placed.extend(self.children(g, n, &env.with(&v.variable, value), frame, nesting));
                    }
                    placed
                }
                Err(message) => self.fail(here, message),
            },
            NodeKind::Random(r) => {
                let stream = mix(
                    key_of_str(r.key.as_deref().unwrap_or(&here.to_string())),
                    mix(env.key(), self.frames[frame as usize].key),
                );
                let choice = self.builder.choice(stream);
                let mut alternatives = Vec::new();
                for (i, &child) in graph.children[n].iter().enumerate() {
                    let weight = match r.weights.get(i).map(|w| eval(w, env)).unwrap_or(Ok(1.0)) {
                        Ok(w) if w.is_finite() && w >= 0.0 => w as f32,
                        Ok(w) => return self.fail(here, format!("weight {} is {w}, not a finite number >= 0", i + 1)),
                        Err(message) => return self.fail(here, message),
                    };
                    alternatives.push(Alternative { weight, nodes: self.node(g, child, env, frame, nesting) });
                }
                self.builder.set_alternatives(choice, alternatives);
                vec![choice]
            }
            NodeKind::Instance(inst) => {
                if nesting >= self.max_nesting {
                    Vec::new()
                } else {
                    match self.instance_env(inst, env) {
                        Ok(inner_env) => {
                            let sub =
                                1 + self.doc.subgraphs.iter().position(|s| s.id == inst.subgraph).expect("validated");
                            let parent_key = self.frames[frame as usize].key;
                            let inner = self.frame(Frame {
                                graph: g,
                                instance: n,
                                env: env.clone(),
                                parent: frame,
                                key: mix(parent_key, key_of_str(&here.to_string())),
                            });
                            let entry = graphs[sub].entry.expect("validated: one input");
                            self.node(sub, entry, &inner_env, inner, nesting + 1)
                        }
                        Err(message) => self.fail(here, message),
                    }
                }
            }
            NodeKind::Output => {
                if frame == 0 {
                    Vec::new()
                } else {
                    let Frame { graph: caller, instance, env: caller_env, parent, .. } =
                        self.frames[frame as usize].clone();
                    self.children(caller, instance, &caller_env, parent, nesting.saturating_sub(1))
                }
            }
        };
        self.memo.insert(key, result.clone());
        result
    }

    fn children(&mut self, g: usize, n: usize, env: &Env, frame: u32, nesting: u32) -> Vec<NodeId> {
        let mut placed = Vec::new();
        for &child in &self.graphs[g].children[n] {
            placed.extend(self.node(g, child, env, frame, nesting));
        }
        placed
    }

    fn fail(&mut self, at: NodeRef, message: String) -> Vec<NodeId> {
        if !self.errors.iter().any(|e| e.node.as_ref() == Some(&at) && e.message == message) {
            self.errors.push(Problem::error(Some(at), message));
        }
        Vec::new()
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

    fn frame(&mut self, frame: Frame) -> u32 {
        if let Some(&f) = self.frame_index.get(&frame) {
            return f;
        }
        let f = self.frames.len() as u32;
        self.frames.push(frame.clone());
        self.frame_index.insert(frame, f);
        f
    }

    fn instance_env(&self, inst: &crate::document::InstanceNode, env: &Env) -> Result<Env, String> {
        let sub = self.doc.subgraph(&inst.subgraph).expect("validated");
        let mut inner = Env::default();
        for p in &sub.params {
            let value = match inst.params.get(&p.name) {
                Some(n) => eval(n, env)?,
                None => p.default,
            };
            if !value.is_finite() {
                return Err(format!("parameter `{}` is {value}, not a finite number", p.name));
            }
            inner = inner.with(&p.name, value);
        }
        Ok(inner)
    }

    fn step(&self, d: &DetailNode, here: &NodeRef, env: &Env, frame: u32) -> Result<Step, String> {
        let selection = resolve(&d.selection, |n| eval(n, env))?;
        let scale = vec3(&d.scale, "scale", env)?;
        let size = vec3(&d.size, "size", env)?;
        let up = vec3(&d.up, "up", env)?;
        if up == Vec3::ZERO {
            return Err("up is the zero vector".into());
        }
        let scalar = |n: &Num, what: &str| -> Result<f32, String> {
            let v = eval(n, env)?;
            if v.is_finite() { Ok(v as f32) } else { Err(format!("{what} is {v}, not a finite number")) }
        };
        let variation = Variation {
            keep: scalar(&d.variation.keep, "keep")?,
            scale_jitter: scalar(&d.variation.scale_jitter, "scale_jitter")?,
            spin_jitter: scalar(&d.variation.spin_jitter, "spin_jitter")?,
        };
        if !(0.0..=1.0).contains(&variation.keep) {
            return Err(format!("keep {} is not a probability in [0, 1]", variation.keep));
        }
        if !(0.0..1.0).contains(&variation.scale_jitter) {
            return Err(format!("scale_jitter {} is not in [0, 1)", variation.scale_jitter));
        }
        let name = d.key.clone().unwrap_or_else(|| here.to_string());
        let key = mix(key_of_str(&name), mix(env.key(), self.frames[frame as usize].key));
        let detail = Detail { shape: d.shape, selection, scale, size, up };
        Ok(Step { detail, variation, key: Some(key) })
    }
}

fn eval(n: &Num, env: &Env) -> Result<f64, String> {
    n.eval(|name| env.get(name))
}

fn vec3(v: &Vec3Param, what: &str, env: &Env) -> Result<Vec3, String> {
    let [x, y, z] = v.components().map(|c| eval(c, env));
    let out = Vec3::new(x? as f32, y? as f32, z? as f32);
    if out.is_finite() { Ok(out) } else { Err(format!("{what} is {out}, not a finite vector")) }
}

/// The values of a values node, in order.
fn values(list: &ValueList, env: &Env) -> Result<Vec<f64>, String> {
    let out = match list {
        ValueList::List(items) => items.iter().map(|n| eval(n, env)).collect::<Result<Vec<_>, _>>()?,
        ValueList::Range(r) => {
            let (from, to) = (eval(&r.from, env)?, eval(&r.to, env)?);
            let count =
                count_from(eval(&r.count, env)?, greeble::MAX_SELECTION_POINTS).map_err(|e| format!("count: {e}"))?;
            match count {
                0 => Vec::new(),
                1 => vec![from],
                _ => (0..count).map(|i| from + (to - from) * i as f64 / (count - 1) as f64).collect(),
            }
        }
    };
    match out.iter().find(|v| !v.is_finite()) {
        Some(bad) => Err(format!("a value is {bad}, not a finite number")),
        None => Ok(out),
    }
}
