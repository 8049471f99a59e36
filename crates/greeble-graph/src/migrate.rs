//! Format versions and the migration of older documents to the current one.
//!
//! History (also in `docs/format.md`):
//! - version 1: the first draft; each node listed its children in a
//!   `"children"` array of ids.
//! - version 2: wires are their own top-level list of `{"from", "to"}`
//!   objects (the editor's sockets and drag-to-wire edit them one at a
//!   time, and diffs show one wire per change).
//! - version 3: documents carry meshes (`assets`), details may
//!   place them (`"shape": {"mesh": ID}`), and the mesh selections
//!   (`faces`, `vertices`, `edges`, scatter's `spacing` and `facing`). A
//!   version 2 document is a version 3 document without any of these, so
//!   its step changes nothing; the version is bumped so that an older
//!   Greeble refuses a document it would misread.
//! - version 4: detail nodes may set a `"material"` (colour, metallic,
//!   roughness, emissive). Like version 3, it only adds a field.
//! - version 5 (current): the `"reroute"` node kind (the node editor's
//!   pass-through dot). It only adds a kind.
//!
//! Each step rewrites the JSON value of version N into version N + 1, so a
//! document of any known version reaches the current one by the same path.

use serde_json::{Map, Value, json};

use crate::document::{FORMAT_NAME, FORMAT_VERSION};
use crate::json::LoadError;
use crate::problem::{NodeRef, Problem, ProblemKind};

/// Checks the format and version, and upgrades `value` to [`FORMAT_VERSION`].
pub fn to_current(value: Value) -> Result<Value, LoadError> {
    let Value::Object(mut doc) = value else {
        return Err(LoadError::NotGreeble("the top level is not a JSON object".into()));
    };
    match doc.get("format") {
        Some(Value::String(f)) if f == FORMAT_NAME => {}
        Some(other) => return Err(LoadError::NotGreeble(format!("\"format\" is {other}, expected \"{FORMAT_NAME}\""))),
        None => return Err(LoadError::NotGreeble(format!("no \"format\" field (expected \"{FORMAT_NAME}\")"))),
    }
    let found = doc.get("version").cloned().unwrap_or(Value::Null);
    let mut version = match found.as_u64() {
        Some(v) if (1..=FORMAT_VERSION).contains(&v) => v,
        _ => return Err(LoadError::UnsupportedVersion { found }),
    };
    while version < FORMAT_VERSION {
        match version {
            1 => v1_children_to_wires(&mut doc)?,
            // Versions 3, 4 and 5 only add fields or kinds (see the module doc).
            2..=4 => {}
            _ => return Err(LoadError::UnsupportedVersion { found: json!(version) }),
        }
        version += 1;
    }
    doc.insert("version".into(), json!(FORMAT_VERSION));
    Ok(Value::Object(doc))
}

/// Version 1 to 2: per-node `"children"` lists become the `"wires"` list.
fn v1_children_to_wires(doc: &mut Map<String, Value>) -> Result<(), LoadError> {
    let mut problems = Vec::new();
    children_to_wires(doc, None, &mut problems);
    if let Some(Value::Array(subgraphs)) = doc.get_mut("subgraphs") {
        for sub in subgraphs.iter_mut().filter_map(Value::as_object_mut) {
            let id = sub.get("id").and_then(Value::as_str).unwrap_or("?").to_owned();
            children_to_wires(sub, Some(&id), &mut problems);
        }
    }
    if problems.is_empty() { Ok(()) } else { Err(LoadError::Invalid(problems)) }
}

fn children_to_wires(graph: &mut Map<String, Value>, subgraph: Option<&str>, problems: &mut Vec<Problem>) {
    let mut wires = Vec::new();
    if let Some(Value::Array(nodes)) = graph.get_mut("nodes") {
        for node in nodes.iter_mut().filter_map(Value::as_object_mut) {
            let Some(children) = node.remove("children") else { continue };
            let id = node.get("id").and_then(Value::as_str).unwrap_or("?").to_owned();
            match children {
                Value::Array(list) if list.iter().all(Value::is_string) => {
                    wires.extend(list.into_iter().map(|to| json!({ "from": id, "to": to })));
                }
                _ => problems.push(Problem::error(
                    ProblemKind::Malformed,
                    Some(NodeRef::new(subgraph, &id)),
                    "version 1 `children` must be a list of node ids".into(),
                )),
            }
        }
    }
    graph.insert("wires".into(), Value::Array(wires));
}
