//! Validation: every kind of problem is found, each naming its node.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a test: a failure is a bug to see, with its message")]

use greeble_graph::{Document, LoadError, Problem, Severity};
use serde_json::{Value, json};

/// A document from node and wire lists (main graph), plus optional subgraphs.
fn doc(nodes: Value, wires: Value, subgraphs: Value) -> Result<Document, LoadError> {
    let text = json!({ "format": "greeble", "version": 2, "name": "t", "nodes": nodes, "wires": wires, "subgraphs": subgraphs });
    Document::from_json(&text.to_string())
}

fn problems(nodes: Value, wires: Value) -> Vec<Problem> {
    doc(nodes, wires, json!([])).expect("loads").validate()
}

fn cube(id: &str, selection: Value) -> Value {
    json!({ "id": id, "kind": "detail", "shape": "cube", "selection": selection })
}

/// The (severity, node, message fragment) of each problem, for asserts.
fn has(problems: &[Problem], severity: Severity, node: &str, fragment: &str) -> bool {
    problems.iter().any(|p| {
        p.severity == severity
            && p.node.as_ref().map(ToString::to_string).as_deref() == Some(node)
            && p.message.contains(fragment)
    })
}

#[test]
fn a_good_document_has_no_problems() {
    let p = problems(
        json!([{ "id": "root", "kind": "root" }, cube("a", json!({"kind": "centre"}))]),
        json!([{ "from": "root", "to": "a" }]),
    );
    assert_eq!(p, vec![]);
}

#[test]
fn dangling_and_wrong_wires_name_their_nodes() {
    let p = problems(
        json!([
            { "id": "root", "kind": "root" },
            cube("a", json!({"kind": "centre"})),
            { "id": "end", "kind": "done" }
        ]),
        json!([
            { "from": "root", "to": "a" },
            { "from": "a", "to": "ghost" },
            { "from": "phantom", "to": "a" },
            { "from": "a", "to": "root" },
            { "from": "a", "to": "end" },
            { "from": "end", "to": "a" },
            { "from": "a", "to": "end" }
        ]),
    );
    assert!(has(&p, Severity::Error, "a", "`ghost`, which does not exist"), "{p:#?}");
    assert!(has(&p, Severity::Error, "a", "`phantom`, which does not exist"));
    assert!(has(&p, Severity::Error, "root", "nothing can be wired into a root"));
    assert!(has(&p, Severity::Error, "end", "a done node cannot be wired"));
    assert!(has(&p, Severity::Warning, "a", "twice"));
    // Errors come before warnings.
    let first_warning = p.iter().position(|p| p.severity == Severity::Warning).unwrap();
    assert!(p[..first_warning].iter().all(Problem::is_error));
}

#[test]
fn cycles_are_errors_but_recursive_subgraphs_are_not() {
    let p = problems(
        json!([{ "id": "root", "kind": "root" }, cube("a", json!({"kind": "face_up"})), cube("b", json!({"kind": "face_up"}))]),
        json!([{ "from": "root", "to": "a" }, { "from": "a", "to": "b" }, { "from": "b", "to": "a" }]),
    );
    assert!(p.iter().any(|p| p.is_error() && p.message.contains("cycle")), "{p:#?}");
    let node = p.iter().find(|p| p.message.contains("cycle")).unwrap().node.clone().unwrap().node;
    assert!(node == "a" || node == "b");

    let recursive = doc(
        json!([{ "id": "root", "kind": "root" }, { "id": "t", "kind": "instance", "subgraph": "tower" }]),
        json!([{ "from": "root", "to": "t" }]),
        json!([{ "id": "tower", "name": "Tower", "params": [],
            "nodes": [{ "id": "in", "kind": "input" }, cube("storey", json!({"kind": "face_up"})), { "id": "again", "kind": "instance", "subgraph": "tower" }],
            "wires": [{ "from": "in", "to": "storey" }, { "from": "storey", "to": "again" }] }]),
    )
    .unwrap();
    assert_eq!(recursive.validate(), vec![]);
    let out = recursive.compile().unwrap().evaluate();
    assert_eq!(out.instances.len(), 32, "one storey per level down to max_depth");
}

#[test]
fn unknown_fields_and_bad_types_are_reported_per_node() {
    let err = doc(
        json!([
            { "id": "root", "kind": "root" },
            { "id": "a", "kind": "detail", "shape": "cube", "selection": { "kind": "centre" }, "colour": "red" },
            { "id": "b", "kind": "detail", "shape": "pyramid", "selection": { "kind": "centre" } },
            { "id": "c", "kind": "detail", "shape": "cube", "selection": { "kind": "cylinder_loop", "n": 3, "h": "2 *" } },
            { "id": "d", "kind": "gizmo" },
            { "kind": "root" }
        ]),
        json!([]),
        json!([]),
    )
    .unwrap_err();
    let LoadError::Invalid(p) = err else { panic!("{err}") };
    assert!(has(&p, Severity::Error, "a", "unknown field `colour`"), "{p:#?}");
    assert!(has(&p, Severity::Error, "b", "pyramid"));
    assert!(has(&p, Severity::Error, "c", "expression"));
    assert!(has(&p, Severity::Error, "d", "unknown kind `gizmo`"));
    assert!(has(&p, Severity::Error, "#5", "no string `id`"));
    assert_eq!(p.len(), 5);
}

#[test]
fn bad_numbers_are_errors() {
    let p = problems(
        json!([
            { "id": "root", "kind": "root" },
            cube("neg", json!({"kind": "cylinder_loop", "n": -3, "h": 0})),
            cube("frac", json!({"kind": "sphere_loop", "n": 2.5, "p": 0})),
            cube("huge", json!({"kind": "grid", "face": "up", "n": 100000, "m": 100000})),
            { "id": "keep", "kind": "detail", "shape": "cube", "selection": { "kind": "centre" }, "variation": { "keep": 2 } },
            { "id": "up", "kind": "detail", "shape": "cube", "selection": { "kind": "centre" }, "up": 0 },
            { "id": "axes", "kind": "detail", "shape": "cube", "selection": { "kind": "cube_faces", "axes": "xw" } },
            { "id": "count", "kind": "values", "variable": "v", "values": { "from": 0, "to": 1, "count": -1 } }
        ]),
        json!([
            { "from": "root", "to": "neg" }, { "from": "root", "to": "frac" }, { "from": "root", "to": "huge" },
            { "from": "root", "to": "keep" }, { "from": "root", "to": "up" }, { "from": "root", "to": "axes" },
            { "from": "root", "to": "count" }
        ]),
    );
    assert!(has(&p, Severity::Error, "neg", "negative"), "{p:#?}");
    assert!(has(&p, Severity::Error, "frac", "whole number"));
    assert!(has(&p, Severity::Error, "huge", "at most"));
    assert!(has(&p, Severity::Error, "keep", "probability"));
    assert!(has(&p, Severity::Error, "up", "zero vector"));
    assert!(has(&p, Severity::Error, "axes", "xyz"));
    assert!(has(&p, Severity::Error, "count", "negative"));
}

#[test]
fn nan_and_infinity_from_the_api_or_expressions_are_errors() {
    let mut d = doc(
        json!([{ "id": "root", "kind": "root" }, cube("a", json!({"kind": "centre"}))]),
        json!([{ "from": "root", "to": "a" }]),
        json!([]),
    )
    .unwrap();
    if let greeble_graph::NodeKind::Detail(detail) = &mut d.graph.nodes[1].kind {
        detail.scale = greeble_graph::Vec3Param::splat(f64::NAN);
    }
    assert!(has(&d.validate(), Severity::Error, "a", "not a finite number"));
    // An expression can only be judged with its values: compilation reports it.
    let d = doc(
        json!([
            { "id": "root", "kind": "root" },
            { "id": "v", "kind": "values", "variable": "x", "values": [0, 1] },
            { "id": "a", "kind": "detail", "shape": "cube", "selection": { "kind": "centre" }, "scale": "1 / x" },
            { "id": "b", "kind": "detail", "shape": "cube", "selection": { "kind": "cylinder_loop", "n": "x - 3", "h": 0 } }
        ]),
        json!([{ "from": "root", "to": "v" }, { "from": "v", "to": "a" }, { "from": "v", "to": "b" }]),
        json!([]),
    )
    .unwrap();
    assert_eq!(d.validate(), vec![]);
    let errors = d.compile().unwrap_err();
    assert!(has(&errors, Severity::Error, "a", "not a finite"), "{errors:#?}");
    assert!(has(&errors, Severity::Error, "b", "negative"));
}

#[test]
fn reading_a_value_that_does_not_flow_is_an_error() {
    let p = problems(
        json!([
            { "id": "root", "kind": "root" },
            { "id": "h", "kind": "values", "variable": "h", "values": [0.1, 0.2] },
            cube("base", json!({"kind": "centre"})),
            { "id": "reader", "kind": "detail", "shape": "cube", "selection": { "kind": "centre" }, "scale": "h * 2" },
            { "id": "typo", "kind": "detail", "shape": "cube", "selection": { "kind": "centre" }, "scale": "hh" }
        ]),
        // `reader` is below `h` on one path and below `base` (no h) on another.
        json!([
            { "from": "root", "to": "h" }, { "from": "root", "to": "base" },
            { "from": "h", "to": "reader" }, { "from": "base", "to": "reader" }, { "from": "h", "to": "typo" }
        ]),
    );
    assert!(has(&p, Severity::Error, "reader", "reads `h`"), "{p:#?}");
    assert!(has(&p, Severity::Error, "typo", "reads `hh`"));
}

#[test]
fn a_selection_that_does_not_suit_its_parent_warns_naming_both() {
    let p = problems(
        json!([
            { "id": "root", "kind": "root" },
            cube("box", json!({"kind": "centre"})),
            cube("ring", json!({"kind": "cylinder_loop", "n": 6, "h": 0.5}))
        ]),
        json!([{ "from": "root", "to": "box" }, { "from": "box", "to": "ring" }]),
    );
    let w = p.iter().find(|p| p.severity == Severity::Warning && p.message.contains("surface")).expect("a warning");
    assert_eq!(w.node.as_ref().unwrap().node, "ring");
    assert_eq!(w.related.as_ref().unwrap().node, "box");
    assert!(w.message.contains("box") && w.message.contains("cube"));
}

#[test]
fn structure_problems_are_found() {
    // No root, an input outside a subgraph, duplicate ids, an unreachable node.
    let p = problems(
        json!([{ "id": "in", "kind": "input" }, cube("a", json!({"kind": "centre"})), cube("a", json!({"kind": "centre"}))]),
        json!([]),
    );
    assert!(p.iter().any(|p| p.node.is_none() && p.message.contains("exactly one root")));
    assert!(has(&p, Severity::Error, "in", "inside subgraphs"));
    assert!(has(&p, Severity::Error, "a", "same id"));
    let p = problems(json!([{ "id": "root", "kind": "root" }, cube("lonely", json!({"kind": "centre"}))]), json!([]));
    assert!(has(&p, Severity::Warning, "lonely", "not connected"));
    // Instances of missing subgraphs or with unknown parameters.
    let p = doc(
        json!([{ "id": "root", "kind": "root" }, { "id": "i", "kind": "instance", "subgraph": "nope" },
               { "id": "j", "kind": "instance", "subgraph": "s", "params": { "zzz": 1 } }]),
        json!([{ "from": "root", "to": "i" }, { "from": "root", "to": "j" }]),
        json!([{ "id": "s", "name": "S", "params": [{ "name": "a", "default": 1 }], "nodes": [{ "id": "in", "kind": "input" }], "wires": [] }]),
    )
    .unwrap()
    .validate();
    assert!(has(&p, Severity::Error, "i", "`nope`, which does not exist"), "{p:#?}");
    assert!(has(&p, Severity::Error, "j", "no parameter `zzz`"));
}

#[test]
fn problems_inside_subgraphs_name_the_subgraph() {
    let p = doc(
        json!([{ "id": "root", "kind": "root" }, { "id": "i", "kind": "instance", "subgraph": "s" }]),
        json!([{ "from": "root", "to": "i" }]),
        json!([{ "id": "s", "name": "S", "params": [], "nodes": [{ "id": "in", "kind": "input" }, cube("x", json!({"kind": "centre"}))],
                 "wires": [{ "from": "in", "to": "x" }, { "from": "x", "to": "nowhere" }] }]),
    )
    .unwrap()
    .validate();
    assert!(has(&p, Severity::Error, "s/x", "`nowhere`"), "{p:#?}");
    assert_eq!(p[0].to_string(), "error: node `s/x`: a wire goes to `nowhere`, which does not exist");
}
