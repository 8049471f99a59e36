//! The document artists edit and share: nodes, wires and subgraphs.
//!
//! Its JSON form (`docs/format.md`) has a top-level `"format": "greeble"`
//! and a `"version"`; nodes are objects with a stable `"id"` and a `"kind"`,
//! wires are `{"from", "to"}` pairs listed in branch order. Loading reads
//! each node on its own so that a bad field is reported with the node's id,
//! and collects every such problem before giving up.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

use crate::expr::{Num, Vec3Param};
use crate::migrate;
use crate::problem::{NodeRef, Problem};
use greeble::{Face, Shape};

/// The value of the top-level `"format"` field.
pub const FORMAT_NAME: &str = "greeble";
/// The version this build writes; older ones are migrated on load.
pub const FORMAT_VERSION: u64 = 2;

/// A whole Greeble document.
#[derive(Clone, Debug, PartialEq)]
pub struct Document {
    pub name: String,
    pub settings: Settings,
    /// The main graph, which holds the one root node.
    pub graph: Graph,
    /// Reusable subgraph definitions, instanced by `instance` nodes.
    pub subgraphs: Vec<Subgraph>,
}

/// The largest budget a document may set: each instance costs 76 bytes in
/// memory and more on the GPU, and past this a browser tab runs out of memory.
/// A larger budget is capped (with a warning).
pub const MAX_BUDGET: u64 = 32_000_000;

/// Evaluation settings stored with the document.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Settings {
    pub seed: u64,
    pub max_depth: u32,
    pub min_size: f64,
    pub budget: u64,
}

impl Default for Settings {
    fn default() -> Self {
        let core = greeble::EvalOptions::default();
        Settings {
            seed: core.seed,
            max_depth: core.max_depth,
            min_size: core.min_size as f64,
            budget: core.budget as u64,
        }
    }
}

/// Nodes and the wires between them.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Graph {
    pub nodes: Vec<Node>,
    pub wires: Vec<Wire>,
}

impl Graph {
    /// The node with this id.
    pub fn node(&self, id: &str) -> Option<&Node> {
        self.nodes.iter().find(|n| n.id == id)
    }
    /// The targets of the wires leaving `id`, in branch order.
    pub fn children<'a>(&'a self, id: &'a str) -> impl Iterator<Item = &'a str> + 'a {
        self.wires.iter().filter(move |w| w.from == id).map(|w| w.to.as_str())
    }
    /// The sources of the wires entering `id`.
    pub fn parents<'a>(&'a self, id: &'a str) -> impl Iterator<Item = &'a str> + 'a {
        self.wires.iter().filter(move |w| w.to == id).map(|w| w.from.as_str())
    }
}

/// A reusable piece of graph with exposed parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Subgraph {
    pub id: String,
    pub name: String,
    pub params: Vec<ParamDef>,
    /// Holds one `input` node (where an instance's parent enters) and any
    /// number of `output` nodes (where what follows the instance is grafted).
    pub graph: Graph,
}

/// An exposed parameter of a subgraph, read inside it like a value.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParamDef {
    pub name: String,
    pub default: f64,
}

/// A wire: `to` is placed on every placement (or value) of `from`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wire {
    pub from: String,
    pub to: String,
}

impl Wire {
    pub fn new(from: &str, to: &str) -> Wire {
        Wire { from: from.into(), to: to.into() }
    }
}

/// A node: identity, editor layout, and what it does.
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    /// Unique within its graph and stable across edits (wires, random
    /// streams and highlighting refer to it).
    pub id: String,
    /// A label for people; the id is shown when absent.
    pub name: Option<String>,
    /// Where the editor draws it.
    pub position: [f32; 2],
    pub kind: NodeKind,
}

impl Node {
    pub fn new(id: &str, kind: NodeKind) -> Node {
        Node { id: id.into(), name: None, position: [0.0, 0.0], kind }
    }
    /// The label to show: the name, or else the id.
    pub fn label(&self) -> &str {
        self.name.as_deref().unwrap_or(&self.id)
    }
}

/// What a node does.
#[derive(Clone, Debug, PartialEq)]
pub enum NodeKind {
    /// The implicit root (world frame, size 1): what it is wired to stands on the world.
    Root,
    Detail(DetailNode),
    /// The paper's `pure_branch`: one open end per value, read downstream by name.
    Values(ValuesNode),
    /// A random pick among the nodes it is wired to, one per placement.
    Random(RandomNode),
    /// Closes the end: nothing is placed below it.
    Done,
    /// An instance of a subgraph.
    Instance(InstanceNode),
    /// Inside a subgraph: the instance's parent.
    Input,
    /// Inside a subgraph: where what follows the instance is grafted.
    Output,
}

impl NodeKind {
    /// Every number parameter of the node with a label that names it
    /// (`scale`, `scale.x`, `selection.n`, `value 2`, `weight 1`, `param length`),
    /// for exposing, substituting and renaming.
    pub fn numbers_mut(&mut self) -> Vec<(String, &mut Num)> {
        fn vec3<'a>(name: &str, v: &'a mut Vec3Param, out: &mut Vec<(String, &'a mut Num)>) {
            match v {
                Vec3Param::Uniform(n) => out.push((name.to_owned(), n)),
                Vec3Param::PerAxis(axes) => {
                    for (axis, n) in ["x", "y", "z"].into_iter().zip(axes.iter_mut()) {
                        out.push((format!("{name}.{axis}"), n));
                    }
                }
            }
        }
        let mut out = Vec::new();
        match self {
            NodeKind::Detail(d) => {
                match &mut d.selection {
                    SelectionParam::CylinderLoop { n, h } => {
                        out.extend([("selection.n".into(), n), ("selection.h".into(), h)])
                    }
                    SelectionParam::SphereLoop { n, p } => {
                        out.extend([("selection.n".into(), n), ("selection.p".into(), p)])
                    }
                    SelectionParam::Grid { n, m, .. } => {
                        out.extend([("selection.n".into(), n), ("selection.m".into(), m)])
                    }
                    SelectionParam::Row { n, .. } | SelectionParam::Scatter { n } => {
                        out.push(("selection.n".into(), n))
                    }
                    _ => {}
                }
                vec3("scale", &mut d.scale, &mut out);
                vec3("size", &mut d.size, &mut out);
                vec3("up", &mut d.up, &mut out);
                let v = &mut d.variation;
                out.extend([
                    ("keep".into(), &mut v.keep),
                    ("scale jitter".into(), &mut v.scale_jitter),
                    ("spin jitter".into(), &mut v.spin_jitter),
                ]);
            }
            NodeKind::Values(v) => match &mut v.values {
                ValueList::List(list) => {
                    out.extend(list.iter_mut().enumerate().map(|(i, n)| (format!("value {}", i + 1), n)))
                }
                ValueList::Range(r) => {
                    out.extend([("from".into(), &mut r.from), ("to".into(), &mut r.to), ("count".into(), &mut r.count)])
                }
            },
            NodeKind::Random(r) => {
                out.extend(r.weights.iter_mut().enumerate().map(|(i, n)| (format!("weight {}", i + 1), n)))
            }
            NodeKind::Instance(i) => out.extend(i.params.iter_mut().map(|(name, n)| (format!("param {name}"), n))),
            NodeKind::Root | NodeKind::Done | NodeKind::Input | NodeKind::Output => {}
        }
        out
    }

    /// The `"kind"` name in JSON.
    pub fn name(&self) -> &'static str {
        match self {
            NodeKind::Root => "root",
            NodeKind::Detail(_) => "detail",
            NodeKind::Values(_) => "values",
            NodeKind::Random(_) => "random",
            NodeKind::Done => "done",
            NodeKind::Instance(_) => "instance",
            NodeKind::Input => "input",
            NodeKind::Output => "output",
        }
    }
}

/// A detail step, with parameters that may read values.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DetailNode {
    pub shape: Shape,
    pub selection: SelectionParam,
    #[serde(default = "one")]
    pub scale: Vec3Param,
    #[serde(default = "one")]
    pub size: Vec3Param,
    /// Defaults to +Y, the primitive's own up (the DSL's default is the paper's +X).
    #[serde(default = "plus_y")]
    pub up: Vec3Param,
    #[serde(default, skip_serializing_if = "VariationParam::is_default")]
    pub variation: VariationParam,
    /// Names the node's random streams; defaults to the node's id.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub key: Option<String>,
}

fn one() -> Vec3Param {
    Vec3Param::splat(1.0)
}
fn plus_y() -> Vec3Param {
    Vec3Param::new(0.0, 1.0, 0.0)
}

impl DetailNode {
    /// A detail with scale and size 1 and up +Y.
    pub fn new(shape: Shape, selection: SelectionParam) -> DetailNode {
        DetailNode {
            shape,
            selection,
            scale: one(),
            size: one(),
            up: plus_y(),
            variation: VariationParam::default(),
            key: None,
        }
    }
}

/// Seeded variation of a detail (see `docs/semantics.md`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VariationParam {
    pub keep: Num,
    pub scale_jitter: Num,
    /// Radians.
    pub spin_jitter: Num,
}

impl Default for VariationParam {
    fn default() -> Self {
        VariationParam { keep: Num::Const(1.0), scale_jitter: Num::Const(0.0), spin_jitter: Num::Const(0.0) }
    }
}

impl VariationParam {
    fn is_default(&self) -> bool {
        *self == VariationParam::default()
    }
}

/// A selection whose numbers may read values.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum SelectionParam {
    Centre,
    FaceRight,
    FaceLeft,
    FaceUp,
    FaceDown,
    FaceFront,
    FaceBack,
    /// `axes`: letters from `xyz`, e.g. `"xz"`.
    CubeFaces {
        axes: String,
    },
    CylinderLoop {
        n: Num,
        h: Num,
    },
    /// `p` in radians, 0 = equator.
    SphereLoop {
        n: Num,
        p: Num,
    },
    Grid {
        face: Face,
        n: Num,
        m: Num,
    },
    Row {
        axis: greeble::Axis,
        n: Num,
    },
    Scatter {
        n: Num,
    },
}

/// Values for the open ends of a values node: a JSON list, or
/// `{"from", "to", "count"}` for `count` values evenly spaced from `from` to
/// `to`, both included.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ValueList {
    List(Vec<Num>),
    Range(ValueRange),
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ValueRange {
    pub from: Num,
    pub to: Num,
    pub count: Num,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ValuesNode {
    /// The name downstream expressions read the value by.
    pub variable: String,
    pub values: ValueList,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct RandomNode {
    /// One weight per outgoing wire, in wire order; missing weights are 1.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub weights: Vec<Num>,
    /// Names the node's random stream; defaults to the node's id.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub key: Option<String>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InstanceNode {
    /// The id of the subgraph instanced.
    pub subgraph: String,
    /// Values for its exposed parameters; missing ones take their defaults.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub params: BTreeMap<String, Num>,
}

/// Why a document could not be loaded. Loading never changes anything the
/// caller already has; it either returns a whole document or this.
#[derive(Clone, Debug, PartialEq)]
pub enum LoadError {
    /// The text is not JSON at all.
    Syntax(String),
    /// Not a Greeble document (no or another `"format"`).
    NotGreeble(String),
    /// A version this build cannot read.
    UnsupportedVersion { found: Value },
    /// The JSON is a Greeble document, but parts of it are malformed.
    Invalid(Vec<Problem>),
}

impl std::fmt::Display for LoadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LoadError::Syntax(e) => write!(f, "not valid JSON: {e}"),
            LoadError::NotGreeble(e) => write!(f, "not a Greeble document: {e}"),
            LoadError::UnsupportedVersion { found } => match found.as_u64() {
                Some(v) if v > FORMAT_VERSION => write!(
                    f,
                    "this document is format version {v}, newer than this Greeble reads (up to {FORMAT_VERSION}); update Greeble to open it"
                ),
                _ => write!(f, "unknown format version {found}; this Greeble reads versions 1 to {FORMAT_VERSION}"),
            },
            LoadError::Invalid(problems) => {
                write!(f, "{} problem(s): ", problems.len())?;
                for (i, p) in problems.iter().enumerate() {
                    if i > 0 {
                        f.write_str("; ")?;
                    }
                    write!(f, "{p}")?;
                }
                Ok(())
            }
        }
    }
}

impl std::error::Error for LoadError {}

impl Document {
    /// An empty document holding only a root.
    pub fn new(name: &str) -> Document {
        Document {
            name: name.into(),
            settings: Settings::default(),
            graph: Graph { nodes: vec![Node::new("root", NodeKind::Root)], wires: Vec::new() },
            subgraphs: Vec::new(),
        }
    }

    /// The subgraph with this id.
    pub fn subgraph(&self, id: &str) -> Option<&Subgraph> {
        self.subgraphs.iter().find(|s| s.id == id)
    }

    /// The main graph (`scope` `None`) or the graph of the subgraph `scope`;
    /// `None` when there is no such subgraph.
    pub fn graph_of(&self, scope: Option<&str>) -> Option<&Graph> {
        match scope {
            None => Some(&self.graph),
            Some(id) => self.subgraph(id).map(|s| &s.graph),
        }
    }

    /// [`Document::graph_of`], to change it.
    pub fn graph_of_mut(&mut self, scope: Option<&str>) -> Option<&mut Graph> {
        match scope {
            None => Some(&mut self.graph),
            Some(id) => self.subgraphs.iter_mut().find(|s| s.id == id).map(|s| &mut s.graph),
        }
    }

    /// Reads a document, migrating older versions.
    pub fn from_json(text: &str) -> Result<Document, LoadError> {
        let value: Value = serde_json::from_str(text).map_err(|e| LoadError::Syntax(e.to_string()))?;
        let value = migrate::to_current(value)?;
        read_document(value)
    }

    /// Writes the document as pretty, diff-friendly JSON (one field per line,
    /// nodes and wires in document order).
    pub fn to_json(&self) -> String {
        let pretty = serde_json::to_string_pretty(&self.to_value()).expect("documents always serialise");
        let mut text = compact_scalar_arrays(&pretty);
        text.push('\n');
        text
    }

    /// The document as a JSON value.
    pub fn to_value(&self) -> Value {
        let mut doc = Map::new();
        doc.insert("format".into(), FORMAT_NAME.into());
        doc.insert("version".into(), FORMAT_VERSION.into());
        doc.insert("name".into(), self.name.clone().into());
        doc.insert("settings".into(), serde_json::to_value(&self.settings).expect("settings serialise"));
        write_graph(&self.graph, &mut doc);
        if !self.subgraphs.is_empty() {
            let subgraphs = self.subgraphs.iter().map(|s| {
                let mut sub = Map::new();
                sub.insert("id".into(), s.id.clone().into());
                sub.insert("name".into(), s.name.clone().into());
                sub.insert("params".into(), serde_json::to_value(&s.params).expect("params serialise"));
                write_graph(&s.graph, &mut sub);
                Value::Object(sub)
            });
            doc.insert("subgraphs".into(), Value::Array(subgraphs.collect()));
        }
        Value::Object(doc)
    }
}

/// Puts arrays that hold only numbers and strings (positions, vectors,
/// value lists) on one line: `[0, 1, 0]` reads better than five lines.
fn compact_scalar_arrays(pretty: &str) -> String {
    let bytes = pretty.as_bytes();
    let mut out = String::with_capacity(pretty.len());
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'"' => {
                let end = string_end(bytes, i);
                out.push_str(&pretty[i..end]);
                i = end;
            }
            b'[' => {
                // Find the matching bracket; give up on nesting.
                let mut j = i + 1;
                let mut scalar = true;
                while j < bytes.len() && bytes[j] != b']' {
                    match bytes[j] {
                        b'"' => j = string_end(bytes, j),
                        b'[' | b'{' => {
                            scalar = false;
                            break;
                        }
                        _ => j += 1,
                    }
                }
                if scalar && j < bytes.len() {
                    let items: Vec<&str> =
                        pretty[i + 1..j].split(",\n").map(str::trim).filter(|s| !s.is_empty()).collect();
                    out.push('[');
                    out.push_str(&items.join(", "));
                    out.push(']');
                    i = j + 1;
                } else {
                    out.push('[');
                    i += 1;
                }
            }
            _ => {
                let next = pretty[i..].find(['"', '[']).map_or(bytes.len(), |k| i + k);
                out.push_str(&pretty[i..next]);
                i = next;
            }
        }
    }
    out
}

/// The index just past the JSON string starting at `start` (a quote).
fn string_end(bytes: &[u8], start: usize) -> usize {
    let mut j = start + 1;
    while j < bytes.len() {
        match bytes[j] {
            b'\\' => j += 2,
            b'"' => return j + 1,
            _ => j += 1,
        }
    }
    bytes.len()
}

fn write_graph(graph: &Graph, into: &mut Map<String, Value>) {
    into.insert("nodes".into(), Value::Array(graph.nodes.iter().map(node_to_value).collect()));
    into.insert("wires".into(), serde_json::to_value(&graph.wires).expect("wires serialise"));
}

fn node_to_value(node: &Node) -> Value {
    let mut map = Map::new();
    map.insert("id".into(), node.id.clone().into());
    map.insert("kind".into(), node.kind.name().into());
    if let Some(name) = &node.name {
        map.insert("name".into(), name.clone().into());
    }
    map.insert("position".into(), serde_json::json!(node.position));
    let body = match &node.kind {
        NodeKind::Detail(d) => serde_json::to_value(d),
        NodeKind::Values(v) => serde_json::to_value(v),
        NodeKind::Random(r) => serde_json::to_value(r),
        NodeKind::Instance(i) => serde_json::to_value(i),
        NodeKind::Root | NodeKind::Done | NodeKind::Input | NodeKind::Output => Ok(Value::Object(Map::new())),
    }
    .expect("node bodies serialise");
    if let Value::Object(body) = body {
        map.extend(body);
    }
    Value::Object(map)
}

/// Reads a current-version document value, collecting every problem.
fn read_document(value: Value) -> Result<Document, LoadError> {
    let Value::Object(mut doc) = value else { unreachable!("migrate checks for an object") };
    let mut problems = Vec::new();
    doc.remove("format");
    doc.remove("version");
    let name = match doc.remove("name") {
        None => String::new(),
        Some(Value::String(s)) => s,
        Some(other) => {
            problems.push(Problem::error(None, format!("document name must be a string, not {other}")));
            String::new()
        }
    };
    let settings = match doc.remove("settings") {
        None => Settings::default(),
        Some(v) => serde_json::from_value(v).unwrap_or_else(|e| {
            problems.push(Problem::error(None, format!("settings: {e}")));
            Settings::default()
        }),
    };
    let graph = read_graph(&mut doc, None, &mut problems);
    let mut subgraphs = Vec::new();
    match doc.remove("subgraphs") {
        None => {}
        Some(Value::Array(items)) => {
            for (index, item) in items.into_iter().enumerate() {
                if let Some(s) = read_subgraph(item, index, &mut problems) {
                    subgraphs.push(s);
                }
            }
        }
        Some(_) => problems.push(Problem::error(None, "subgraphs must be a list".into())),
    }
    for key in doc.keys() {
        problems.push(Problem::error(None, format!("unknown document field `{key}`")));
    }
    if problems.is_empty() {
        Ok(Document { name, settings, graph, subgraphs })
    } else {
        Err(LoadError::Invalid(problems))
    }
}

fn read_subgraph(value: Value, index: usize, problems: &mut Vec<Problem>) -> Option<Subgraph> {
    let Value::Object(mut map) = value else {
        problems.push(Problem::error(None, format!("subgraph {index} is not an object")));
        return None;
    };
    let id = match map.remove("id") {
        Some(Value::String(id)) if !id.is_empty() => id,
        _ => {
            problems.push(Problem::error(None, format!("subgraph {index} has no string `id`")));
            return None;
        }
    };
    let name = match map.remove("name") {
        Some(Value::String(s)) => s,
        _ => id.clone(),
    };
    let params = match map.remove("params") {
        None => Vec::new(),
        Some(v) => serde_json::from_value(v).unwrap_or_else(|e| {
            problems.push(Problem::error(None, format!("subgraph `{id}` params: {e}")));
            Vec::new()
        }),
    };
    let graph = read_graph(&mut map, Some(&id), problems);
    for key in map.keys() {
        problems.push(Problem::error(None, format!("subgraph `{id}`: unknown field `{key}`")));
    }
    Some(Subgraph { id, name, params, graph })
}

fn read_graph(map: &mut Map<String, Value>, subgraph: Option<&str>, problems: &mut Vec<Problem>) -> Graph {
    let mut graph = Graph::default();
    let place = subgraph.map_or(String::new(), |s| format!("subgraph `{s}`: "));
    match map.remove("nodes") {
        Some(Value::Array(items)) => {
            for (index, item) in items.into_iter().enumerate() {
                match read_node(item, index, subgraph) {
                    Ok(node) => graph.nodes.push(node),
                    Err(problem) => problems.push(problem),
                }
            }
        }
        None => problems.push(Problem::error(None, format!("{place}no `nodes` list"))),
        Some(_) => problems.push(Problem::error(None, format!("{place}`nodes` must be a list"))),
    }
    match map.remove("wires") {
        None => {}
        Some(v) => match serde_json::from_value(v) {
            Ok(wires) => graph.wires = wires,
            Err(e) => problems.push(Problem::error(None, format!("{place}wires: {e}"))),
        },
    }
    graph
}

fn read_node(value: Value, index: usize, subgraph: Option<&str>) -> Result<Node, Problem> {
    let at_index = || NodeRef::new(subgraph, &format!("#{index}"));
    let Value::Object(mut map) = value else {
        return Err(Problem::error(Some(at_index()), "a node must be an object".into()));
    };
    let id = match map.remove("id") {
        Some(Value::String(id)) if !id.is_empty() => id,
        _ => return Err(Problem::error(Some(at_index()), "the node has no string `id`".into())),
    };
    let here = NodeRef::new(subgraph, &id);
    let fail = |message: String| Problem::error(Some(here.clone()), message);
    let kind_name = match map.remove("kind") {
        Some(Value::String(k)) => k,
        _ => return Err(fail("the node has no string `kind`".into())),
    };
    let name = match map.remove("name") {
        None | Some(Value::Null) => None,
        Some(Value::String(s)) => Some(s),
        Some(_) => return Err(fail("`name` must be a string".into())),
    };
    let position = match map.remove("position") {
        None => [0.0, 0.0],
        Some(v) => serde_json::from_value::<[f32; 2]>(v).map_err(|e| fail(format!("position: {e}")))?,
    };
    let body = Value::Object(map);
    let parse = |body: Value| -> Result<NodeKind, serde_json::Error> {
        Ok(match kind_name.as_str() {
            "detail" => NodeKind::Detail(serde_json::from_value(body)?),
            "values" => NodeKind::Values(serde_json::from_value(body)?),
            "random" => NodeKind::Random(serde_json::from_value(body)?),
            "instance" => NodeKind::Instance(serde_json::from_value(body)?),
            "root" | "done" | "input" | "output" => {
                if let Some(key) = body.as_object().and_then(|m| m.keys().next()) {
                    return Err(serde::de::Error::custom(format!(
                        "unknown field `{key}` (a {kind_name} node has none)"
                    )));
                }
                match kind_name.as_str() {
                    "root" => NodeKind::Root,
                    "done" => NodeKind::Done,
                    "input" => NodeKind::Input,
                    _ => NodeKind::Output,
                }
            }
            other => {
                return Err(serde::de::Error::custom(format!(
                    "unknown kind `{other}` (expected root, detail, values, random, done, instance, input or output)"
                )));
            }
        })
    };
    let kind = parse(body).map_err(|e| fail(format!("{kind_name} node: {e}")))?;
    Ok(Node { id, name, position, kind })
}
