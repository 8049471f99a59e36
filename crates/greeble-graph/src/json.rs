//! The document's JSON form (`docs/format.md`): reading, with every problem
//! collected and named by its node, and writing, pretty and diff-friendly.
//!
//! Reading is bounded: a text longer than [`MAX_DOCUMENT_BYTES`] is refused
//! before it is parsed, serde_json refuses nesting deeper than 128 levels,
//! and at most [`MAX_LOAD_PROBLEMS`] problems are collected. Everything read
//! can be written back, and what is written reads back equal (numbers and
//! positions are finite; see the round-trip tests and fuzz target).

use serde_json::{Map, Value};

use crate::asset::Asset;
use crate::document::{Document, FORMAT_NAME, FORMAT_VERSION, Graph, Node, NodeKind, Settings, Subgraph};
use crate::migrate;
use crate::problem::{NodeRef, Problem, ProblemKind};

/// The largest document text read (a document holds its meshes, so it may
/// be large; a larger one is refused before parsing).
pub const MAX_DOCUMENT_BYTES: usize = 64 * 1024 * 1024;
/// Loading stops collecting problems after this many (and says how many more there were).
pub const MAX_LOAD_PROBLEMS: usize = 1000;
/// The most characters of any text in a document (a name, an id, an
/// expression, a value's or a parameter's name, a frame's title) but a
/// comment's, an asset's source path and an asset's geometry. Every frame
/// of the editor lays out and draws the names it shows, so without a bound
/// a small share link naming a node with a few million characters (they
/// compress to almost nothing) would hold each frame for seconds.
/// Expressions have the same bound of their own
/// ([`crate::expr::MAX_EXPRESSION_CHARS`]).
pub const MAX_TEXT_CHARS: usize = 1024;
/// The most characters of a comment's text or an asset's source path.
pub const MAX_NOTE_CHARS: usize = 8192;

/// Why a document could not be loaded. Loading never changes anything the
/// caller already has; it either returns a whole document or this.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LoadError {
    /// Larger than [`MAX_DOCUMENT_BYTES`].
    #[error("the document is {} MB, more than the {} MB Greeble opens", .bytes / (1024 * 1024), MAX_DOCUMENT_BYTES / (1024 * 1024))]
    TooLarge { bytes: usize },
    /// The text is not JSON at all.
    #[error("not valid JSON: {0}")]
    Syntax(String),
    /// Not a Greeble document (no or another `"format"`).
    #[error("not a Greeble document: {0}")]
    NotGreeble(String),
    /// A version this build cannot read.
    #[error("{}", version_message(found))]
    UnsupportedVersion { found: Value },
    /// The JSON is a Greeble document, but parts of it are malformed.
    #[error("{}", problems_message(.0))]
    Invalid(Vec<Problem>),
}

fn version_message(found: &Value) -> String {
    match found.as_u64() {
        Some(v) if v > FORMAT_VERSION => format!(
            "this document is format version {v}, newer than this Greeble reads (up to {FORMAT_VERSION}); update Greeble to open it"
        ),
        _ => format!("unknown format version {found}; this Greeble reads versions 1 to {FORMAT_VERSION}"),
    }
}

fn problems_message(problems: &[Problem]) -> String {
    let list: Vec<String> = problems.iter().map(ToString::to_string).collect();
    format!("{} problem(s): {}", problems.len(), list.join("; "))
}

/// Problems found while reading, capped at [`MAX_LOAD_PROBLEMS`].
#[derive(Default)]
struct Problems {
    list: Vec<Problem>,
    more: usize,
}

impl Problems {
    fn push(&mut self, problem: Problem) {
        if self.list.len() < MAX_LOAD_PROBLEMS {
            self.list.push(problem);
        } else {
            self.more += 1;
        }
    }
    fn malformed(&mut self, node: Option<NodeRef>, message: String) {
        self.push(Problem::error(ProblemKind::Malformed, node, message));
    }
    fn unknown_field(&mut self, message: String) {
        self.push(Problem::error(ProblemKind::UnknownField, None, message));
    }
    fn finish(mut self) -> Vec<Problem> {
        if self.more > 0 {
            let message = format!("…and {} more problems", self.more);
            self.list.push(Problem::error(ProblemKind::Malformed, None, message));
        }
        self.list
    }
}

impl Document {
    /// Reads a document, migrating older versions.
    pub fn from_json(text: &str) -> Result<Document, LoadError> {
        if text.len() > MAX_DOCUMENT_BYTES {
            return Err(LoadError::TooLarge { bytes: text.len() });
        }
        let value: Value = serde_json::from_str(text).map_err(|e| LoadError::Syntax(e.to_string()))?;
        let value = migrate::to_current(value)?;
        if let Some((message, node)) = overlong_text(&value) {
            return Err(LoadError::Invalid(vec![Problem::error(ProblemKind::TooLarge, node, message)]));
        }
        read_document(value)
    }

    /// Writes the document as pretty, diff-friendly JSON (one field per line,
    /// nodes and wires in document order).
    pub fn to_json(&self) -> String {
        // Plain data with string keys always serialises; the empty string cannot be reached.
        let pretty = serde_json::to_string_pretty(&Out(self)).unwrap_or_default();
        let mut text = compact_scalar_arrays(&pretty);
        text.push('\n');
        text
    }

    /// The document as compact JSON (one line), for machines: the
    /// evaluation worker and share links.
    pub fn to_compact_json(&self) -> String {
        serde_json::to_string(&Out(self)).unwrap_or_default()
    }

    /// The document as a JSON value (to inspect or change before writing).
    pub fn to_value(&self) -> Value {
        serde_json::to_value(Out(self)).unwrap_or(Value::Null)
    }
}

/// The first text in `value` (a string or an object's key, anywhere in it)
/// longer than [`MAX_TEXT_CHARS`], or than [`MAX_NOTE_CHARS`] for the
/// fields `text` and `source`, as a message naming where it is
/// (`nodes[3].name`), with the node it is in when it is in one. An
/// asset's geometry (base64 in `positions`, `normals`, `indices` and
/// `polygons`) has its own bound, [`crate::MAX_ASSET_BYTES`].
pub(crate) fn overlong_text(value: &Value) -> Option<(String, Option<NodeRef>)> {
    let mut path = Vec::new();
    let (what, chars, max) = find_overlong(value, MAX_TEXT_CHARS, &mut path)?;
    let place = path.iter().enumerate().fold(String::new(), |mut place, (k, step)| {
        match step {
            PathStep::Key(key) if k == 0 => place.push_str(key),
            PathStep::Key(key) => place.push_str(&format!(".{key}")),
            PathStep::Index(index) => place.push_str(&format!("[{index}]")),
        }
        place
    });
    let place = if place.is_empty() { "the document" } else { &place };
    let message = format!("{place}: {what} of {chars} characters, more than the {max} a document allows");
    Some((message, node_of(value, &path)))
}

/// One step of the way to a value inside a document's JSON.
enum PathStep<'v> {
    Key(&'v str),
    Index(usize),
}

/// [`overlong_text`]'s search, depth first, under a bound of `max`: what
/// the text is, its length and its bound, with `path` left leading to it.
fn find_overlong<'v>(
    value: &'v Value,
    max: usize,
    path: &mut Vec<PathStep<'v>>,
) -> Option<(&'static str, usize, usize)> {
    // Bytes bound characters from above: only the texts that may be over are counted.
    let chars_over = |text: &str, max: usize| (text.len() > max).then(|| text.chars().count()).filter(|&n| n > max);
    match value {
        Value::String(text) => chars_over(text, max).map(|chars| ("a text", chars, max)),
        Value::Array(items) => items.iter().enumerate().find_map(|(index, item)| {
            path.push(PathStep::Index(index));
            let found = find_overlong(item, max, path);
            if found.is_none() {
                path.pop();
            }
            found
        }),
        Value::Object(map) => map.iter().find_map(|(key, item)| {
            if let Some(chars) = chars_over(key, MAX_TEXT_CHARS) {
                return Some(("a field name", chars, MAX_TEXT_CHARS));
            }
            let max = match key.as_str() {
                "positions" | "normals" | "indices" | "polygons" => usize::MAX,
                "text" | "source" => MAX_NOTE_CHARS,
                _ => MAX_TEXT_CHARS,
            };
            path.push(PathStep::Key(key));
            let found = find_overlong(item, max, path);
            if found.is_none() {
                path.pop();
            }
            found
        }),
        _ => None,
    }
}

/// The node that `path` (into a document's JSON) leads into, where the node
/// has an id that is not itself too long.
fn node_of(value: &Value, path: &[PathStep<'_>]) -> Option<NodeRef> {
    let id_of = |node: &Value| -> Option<String> {
        node.get("id").and_then(Value::as_str).filter(|id| id.len() <= MAX_TEXT_CHARS).map(str::to_owned)
    };
    match path {
        [PathStep::Key("nodes"), PathStep::Index(i), ..] => Some(NodeRef::main(&id_of(value.get("nodes")?.get(*i)?)?)),
        [PathStep::Key("subgraphs"), PathStep::Index(j), PathStep::Key("nodes"), PathStep::Index(i), ..] => {
            let subgraph = value.get("subgraphs")?.get(*j)?;
            let node = id_of(subgraph.get("nodes")?.get(*i)?)?;
            Some(NodeRef::new(Some(&id_of(subgraph)?), &node))
        }
        _ => None,
    }
}

/// A node's JSON, as a document writes it.
pub(crate) fn node_value(node: &Node) -> Value {
    serde_json::to_value(NodesOut(std::slice::from_ref(node)))
        .ok()
        .and_then(|mut list| list.get_mut(0).map(Value::take))
        .unwrap_or(Value::Null)
}

/// Writes a document straight to JSON (no intermediate value tree): fields
/// in the format's order, nodes and wires in document order.
struct Out<'d>(&'d Document);

impl serde::Serialize for Out<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let doc = self.0;
        let mut map = s.serialize_map(None)?;
        map.serialize_entry("format", FORMAT_NAME)?;
        map.serialize_entry("version", &FORMAT_VERSION)?;
        map.serialize_entry("name", &doc.name)?;
        map.serialize_entry("settings", &doc.settings)?;
        map.serialize_entry("nodes", &NodesOut(&doc.graph.nodes))?;
        map.serialize_entry("wires", &doc.graph.wires)?;
        if !doc.graph.frames.is_empty() {
            map.serialize_entry("frames", &doc.graph.frames)?;
        }
        if !doc.graph.comments.is_empty() {
            map.serialize_entry("comments", &doc.graph.comments)?;
        }
        if !doc.subgraphs.is_empty() {
            let subgraphs: Vec<SubgraphOut<'_>> = doc.subgraphs.iter().map(SubgraphOut).collect();
            map.serialize_entry("subgraphs", &subgraphs)?;
        }
        if !doc.assets.is_empty() {
            let assets: Vec<serde_json::Value> = doc.assets.iter().map(crate::asset::Asset::to_value).collect();
            map.serialize_entry("assets", &assets)?;
        }
        map.end()
    }
}

struct SubgraphOut<'d>(&'d Subgraph);

impl serde::Serialize for SubgraphOut<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let sub = self.0;
        let mut map = s.serialize_map(None)?;
        map.serialize_entry("id", &sub.id)?;
        map.serialize_entry("name", &sub.name)?;
        map.serialize_entry("params", &sub.params)?;
        map.serialize_entry("nodes", &NodesOut(&sub.graph.nodes))?;
        map.serialize_entry("wires", &sub.graph.wires)?;
        if !sub.graph.frames.is_empty() {
            map.serialize_entry("frames", &sub.graph.frames)?;
        }
        if !sub.graph.comments.is_empty() {
            map.serialize_entry("comments", &sub.graph.comments)?;
        }
        map.end()
    }
}

struct NodesOut<'d>(&'d [Node]);

impl serde::Serialize for NodesOut<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.0.iter().map(|node| NodeOut {
            id: &node.id,
            kind: node.kind.name(),
            name: node.name.as_deref(),
            position: node.position,
            body: match &node.kind {
                NodeKind::Detail(d) => BodyOut::Detail(d),
                NodeKind::Values(v) => BodyOut::Values(v),
                NodeKind::Random(r) => BodyOut::Random(r),
                NodeKind::Instance(i) => BodyOut::Instance(i),
                NodeKind::Root | NodeKind::Done | NodeKind::Input | NodeKind::Output | NodeKind::Reroute => {
                    BodyOut::Nothing(Nothing {})
                }
            },
        }))
    }
}

/// One node: its identity and layout, then its kind's own fields.
#[derive(serde::Serialize)]
struct NodeOut<'d> {
    id: &'d str,
    kind: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    name: Option<&'d str>,
    position: [f32; 2],
    #[serde(flatten)]
    body: BodyOut<'d>,
}

#[derive(serde::Serialize)]
#[serde(untagged)]
enum BodyOut<'d> {
    Detail(&'d crate::document::DetailNode),
    Values(&'d crate::document::ValuesNode),
    Random(&'d crate::document::RandomNode),
    Instance(&'d crate::document::InstanceNode),
    Nothing(Nothing),
}

/// The fields of a kind that has none.
#[derive(serde::Serialize)]
struct Nothing {}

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

/// Reads a current-version document value, collecting every problem.
fn read_document(value: Value) -> Result<Document, LoadError> {
    let Value::Object(mut doc) = value else {
        return Err(LoadError::NotGreeble("the top level is not a JSON object".into()));
    };
    let mut problems = Problems::default();
    doc.remove("format");
    doc.remove("version");
    let name = match doc.remove("name") {
        None => String::new(),
        Some(Value::String(s)) => s,
        Some(other) => {
            problems.malformed(None, format!("document name must be a string, not {other}"));
            String::new()
        }
    };
    let settings = match doc.remove("settings") {
        None => Settings::default(),
        Some(v) => serde_json::from_value(v).unwrap_or_else(|e| {
            problems.malformed(None, format!("settings: {e}"));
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
        Some(_) => problems.malformed(None, "subgraphs must be a list".into()),
    }
    let assets = read_assets(doc.remove("assets"), &mut problems);
    for key in doc.keys() {
        problems.unknown_field(format!("unknown document field `{key}`"));
    }
    let problems = problems.finish();
    if problems.is_empty() {
        Ok(Document { name, settings, graph, subgraphs, assets })
    } else {
        Err(LoadError::Invalid(problems))
    }
}

/// Reads the `assets` list: each asset checked, ids unique, and the
/// geometry of all together within [`crate::MAX_ASSET_BYTES`].
fn read_assets(value: Option<Value>, problems: &mut Problems) -> Vec<Asset> {
    let items = match value {
        None => return Vec::new(),
        Some(Value::Array(items)) => items,
        Some(_) => {
            problems.push(Problem::error(ProblemKind::BadAsset, None, "assets must be a list".into()));
            return Vec::new();
        }
    };
    let mut assets: Vec<Asset> = Vec::new();
    let mut left = crate::MAX_ASSET_BYTES;
    for (index, item) in items.into_iter().enumerate() {
        match Asset::from_value(item, left) {
            Ok(asset) if assets.iter().any(|a| a.id == asset.id) => problems.push(Problem::error(
                ProblemKind::BadAsset,
                None,
                format!("asset `{}`: another asset has the same id", asset.id),
            )),
            Ok(asset) => {
                left = left.saturating_sub(asset.data().bytes());
                assets.push(asset);
            }
            Err((id, message)) => {
                let place = id.map_or(format!("asset {index}"), |id| format!("asset `{id}`"));
                problems.push(Problem::error(ProblemKind::BadAsset, None, format!("{place}: {message}")));
            }
        }
    }
    assets
}

fn read_subgraph(value: Value, index: usize, problems: &mut Problems) -> Option<Subgraph> {
    let Value::Object(mut map) = value else {
        problems.malformed(None, format!("subgraph {index} is not an object"));
        return None;
    };
    let id = match map.remove("id") {
        Some(Value::String(id)) if !id.is_empty() => id,
        _ => {
            problems.malformed(None, format!("subgraph {index} has no string `id`"));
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
            problems.malformed(None, format!("subgraph `{id}` params: {e}"));
            Vec::new()
        }),
    };
    let graph = read_graph(&mut map, Some(&id), problems);
    for key in map.keys() {
        problems.unknown_field(format!("subgraph `{id}`: unknown field `{key}`"));
    }
    Some(Subgraph { id, name, params, graph })
}

fn read_graph(map: &mut Map<String, Value>, subgraph: Option<&str>, problems: &mut Problems) -> Graph {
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
        None => problems.malformed(None, format!("{place}no `nodes` list")),
        Some(_) => problems.malformed(None, format!("{place}`nodes` must be a list")),
    }
    match map.remove("wires") {
        None => {}
        Some(v) => match serde_json::from_value(v) {
            Ok(wires) => graph.wires = wires,
            Err(e) => problems.malformed(None, format!("{place}wires: {e}")),
        },
    }
    if let Some(v) = map.remove("frames") {
        match serde_json::from_value::<Vec<crate::document::Frame>>(v) {
            Ok(frames) => match frames_problem(&frames, graph.nodes.len()) {
                Some(problem) => problems.malformed(None, format!("{place}frames: {problem}")),
                None => graph.frames = frames,
            },
            Err(e) => problems.malformed(None, format!("{place}frames: {e}")),
        }
    }
    if let Some(v) = map.remove("comments") {
        match serde_json::from_value::<Vec<crate::document::Comment>>(v) {
            Ok(comments) if comments.iter().any(|c| !c.position.iter().all(|x| x.is_finite())) => {
                problems.malformed(None, format!("{place}comments: a position must be finite numbers within ±3.4e38"))
            }
            Ok(comments) => graph.comments = comments,
            Err(e) => problems.malformed(None, format!("{place}comments: {e}")),
        }
    }
    graph
}

/// What is wrong with a graph's frames, if anything: a node is in one
/// frame at most, and a frame holds a node (the editor draws every frame
/// around its nodes each frame, so this keeps that work within the graph's
/// size whatever a document lists).
fn frames_problem(frames: &[crate::document::Frame], nodes: usize) -> Option<String> {
    let mut holder: std::collections::HashMap<&str, &str> = std::collections::HashMap::new();
    for frame in frames {
        if frame.nodes.is_empty() {
            return Some(format!("frame `{}` holds no nodes", frame.id));
        }
        for node in &frame.nodes {
            if let Some(first) = holder.insert(node, &frame.id) {
                return Some(if first == frame.id {
                    format!("frame `{}` holds `{node}` twice", frame.id)
                } else {
                    format!(
                        "frame `{}` holds `{node}`, which frame `{first}` holds (a node is in one frame at most)",
                        frame.id
                    )
                });
            }
        }
        if holder.len() > nodes {
            return Some(format!("frame `{}` holds more nodes than the graph's {nodes}", frame.id));
        }
    }
    None
}

#[allow(clippy::result_large_err, reason = "a problem is the error, read once per malformed node")]
fn read_node(value: Value, index: usize, subgraph: Option<&str>) -> Result<Node, Problem> {
    let at_index = || NodeRef::new(subgraph, &format!("#{index}"));
    let Value::Object(mut map) = value else {
        return Err(Problem::error(ProblemKind::Malformed, Some(at_index()), "a node must be an object".into()));
    };
    let id = match map.remove("id") {
        Some(Value::String(id)) if !id.is_empty() => id,
        _ => {
            return Err(Problem::error(ProblemKind::Malformed, Some(at_index()), "the node has no string `id`".into()));
        }
    };
    let here = NodeRef::new(subgraph, &id);
    let fail = |message: String| Problem::error(ProblemKind::Malformed, Some(here.clone()), message);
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
    // A coordinate too large for an f32 reads as infinity, which could not be written back.
    if !position.iter().all(|c| c.is_finite()) {
        return Err(fail("position: the coordinates must be finite numbers within ±3.4e38".into()));
    }
    let body = Value::Object(map);
    let parse = |body: Value| -> Result<NodeKind, serde_json::Error> {
        Ok(match kind_name.as_str() {
            "detail" => NodeKind::Detail(serde_json::from_value(body)?),
            "values" => NodeKind::Values(serde_json::from_value(body)?),
            "random" => NodeKind::Random(serde_json::from_value(body)?),
            "instance" => NodeKind::Instance(serde_json::from_value(body)?),
            "root" | "done" | "input" | "output" | "reroute" => {
                if let Some(key) = body.as_object().and_then(|m| m.keys().next()) {
                    return Err(serde::de::Error::custom(format!(
                        "unknown field `{key}` (a {kind_name} node has none)"
                    )));
                }
                match kind_name.as_str() {
                    "root" => NodeKind::Root,
                    "done" => NodeKind::Done,
                    "input" => NodeKind::Input,
                    "reroute" => NodeKind::Reroute,
                    _ => NodeKind::Output,
                }
            }
            other => {
                return Err(serde::de::Error::custom(format!(
                    "unknown kind `{other}` (expected root, detail, values, random, done, instance, input, output or reroute)"
                )));
            }
        })
    };
    let kind = parse(body).map_err(|e| fail(format!("{kind_name} node: {e}")))?;
    Ok(Node { id, name, position, kind })
}
