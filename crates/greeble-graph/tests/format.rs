//! The JSON format: versions, migration, refusals with clear messages.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a test: a failure is a bug to see, with its message")]

use greeble_graph::{Document, FORMAT_VERSION, LoadError};
use serde_json::json;

#[test]
fn malformed_json_is_a_syntax_error() {
    let err = Document::from_json("{ \"format\": \"greeble\", ").unwrap_err();
    assert!(matches!(err, LoadError::Syntax(_)));
    assert!(err.to_string().starts_with("not valid JSON"), "{err}");
    assert!(matches!(Document::from_json("").unwrap_err(), LoadError::Syntax(_)));
}

#[test]
fn other_json_is_not_greeble() {
    for text in ["[1, 2]", r#"{"nodes": []}"#, r#"{"format": "gltf", "version": 2}"#] {
        let err = Document::from_json(text).unwrap_err();
        assert!(matches!(err, LoadError::NotGreeble(_)), "{text}: {err}");
    }
}

#[test]
fn newer_and_unknown_versions_are_refused_clearly() {
    let newer = json!({ "format": "greeble", "version": FORMAT_VERSION + 1, "nodes": [] }).to_string();
    let err = Document::from_json(&newer).unwrap_err();
    assert!(err.to_string().contains("newer than this Greeble reads"), "{err}");
    for version in [json!(0), json!("2"), json!(1.5), json!(null)] {
        let text = json!({ "format": "greeble", "version": version, "nodes": [] }).to_string();
        let err = Document::from_json(&text).unwrap_err();
        assert!(err.to_string().contains("unknown format version"), "{version}: {err}");
    }
}

#[test]
fn version_1_is_migrated() {
    // Version 1 listed children on each node instead of a wire list.
    let v1 = json!({
        "format": "greeble", "version": 1, "name": "old",
        "nodes": [
            { "id": "root", "kind": "root", "children": ["trunk"] },
            { "id": "trunk", "kind": "detail", "shape": "cylinder", "selection": { "kind": "centre" }, "children": ["ring"] },
            { "id": "ring", "kind": "detail", "shape": "cube", "selection": { "kind": "cylinder_loop", "n": 6, "h": 0 }, "scale": 0.2, "up": [1, 0, 0] }
        ]
    });
    let doc = Document::from_json(&v1.to_string()).unwrap();
    assert_eq!(doc.graph.wires.len(), 2);
    assert_eq!(doc.compile().unwrap().evaluate().instances.len(), 7);
    // Saving writes the current version.
    let saved: serde_json::Value = serde_json::from_str(&doc.to_json()).unwrap();
    assert_eq!(saved["version"], json!(FORMAT_VERSION));
    assert!(saved["nodes"][0].get("children").is_none());
    let bad =
        json!({ "format": "greeble", "version": 1, "nodes": [{ "id": "root", "kind": "root", "children": [3] }] });
    assert!(Document::from_json(&bad.to_string()).unwrap_err().to_string().contains("root"));
}

#[test]
fn saved_json_is_stable_and_readable() {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/examples/paper-fig3.json")).unwrap();
    let doc = Document::from_json(&text).unwrap();
    let saved = doc.to_json();
    // Pretty-printed, top-level fields first, one node field per line.
    let head = format!("{{\n  \"format\": \"greeble\",\n  \"version\": {FORMAT_VERSION},\n");
    assert!(saved.starts_with(&head), "{saved}");
    assert!(saved.contains("\"h\": \"height\""));
    assert_eq!(Document::from_json(&saved).unwrap().to_json(), saved);
}

#[test]
fn unknown_document_fields_are_reported() {
    let text = json!({ "format": "greeble", "version": 2, "nodes": [{ "id": "root", "kind": "root" }], "extra": 1, "settings": { "seed": 1, "speed": 3 } });
    let LoadError::Invalid(p) = Document::from_json(&text.to_string()).unwrap_err() else { panic!() };
    assert!(p.iter().any(|p| p.message.contains("unknown document field `extra`")), "{p:?}");
    assert!(p.iter().any(|p| p.message.contains("speed")));
}

#[test]
fn every_number_reads_back_exactly() {
    // Found by fuzzing: without exact float parsing the last bit changed on load.
    for value in [-4.590_054_263_841_816_3e-213, 0.1, 1.0 / 3.0, f64::MAX, f64::MIN_POSITIVE, 5e-324] {
        let text = format!(
            r#"{{"format": "greeble", "version": 2, "nodes": [{{"id": "root", "kind": "root"}},
                {{"id": "v", "kind": "values", "variable": "x", "values": [{value:e}]}}]}}"#
        );
        let doc = Document::from_json(&text).unwrap();
        let again = Document::from_json(&doc.to_json()).unwrap();
        assert_eq!(again, doc, "{value:e}");
        let greeble_graph::NodeKind::Values(v) = &doc.graph.nodes[1].kind else { panic!() };
        let greeble_graph::ValueList::List(list) = &v.values else { panic!() };
        assert_eq!(list[0].as_const().map(f64::to_bits), Some(value.to_bits()), "{value:e}");
    }
}

#[test]
fn frames_and_comments_are_saved_checked_and_mean_nothing_to_what_is_placed() {
    let text = json!({ "format": "greeble", "version": 5,
        "nodes": [
            { "id": "root", "kind": "root" },
            { "id": "a", "kind": "detail", "shape": "cube", "selection": { "kind": "centre" } },
            { "id": "b", "kind": "detail", "shape": "sphere", "selection": { "kind": "face_up" }, "scale": 0.3 }
        ],
        "wires": [{ "from": "root", "to": "a" }, { "from": "a", "to": "b" }],
        "frames": [{ "id": "frame-1", "title": "Body \"A\"", "color": "#336699", "nodes": ["a", "b"] }],
        "comments": [{ "id": "comment-1", "text": "two\nlines ✓", "position": [10.5, -20] }] });
    let doc = Document::from_json(&text.to_string()).unwrap();
    assert_eq!(doc.graph.frames[0].nodes, ["a", "b"]);
    assert_eq!(doc.graph.frames[0].color, greeble_graph::Srgb([0x33, 0x66, 0x99]));
    assert_eq!(doc.graph.comments[0].position, [10.5, -20.0]);
    assert_eq!(Document::from_json(&doc.to_json()).unwrap(), doc, "saved and loaded again unchanged");
    // Nothing placed changes without them.
    let mut bare = doc.clone();
    (bare.graph.frames, bare.graph.comments) = (Vec::new(), Vec::new());
    let placed = |d: &Document| d.compile().unwrap().evaluate().instances;
    assert_eq!(placed(&doc), placed(&bare));
    // Deleting a node lets go of it; a frame left empty goes.
    let applied = doc.apply(greeble_graph::Edit::RemoveNodes(vec!["b".into()]), None, &[]).unwrap();
    assert_eq!(applied.document.graph.frames[0].nodes, ["a"]);
    let applied = applied.document.apply(greeble_graph::Edit::RemoveNodes(vec!["a".into()]), None, &[]).unwrap();
    assert!(applied.document.graph.frames.is_empty());
    assert_eq!(applied.document.graph.comments.len(), 1, "comments stay");

    // A frame of a missing node is a warning naming both; a bad field or position is refused, naming it.
    let mut dangling = text.clone();
    dangling["frames"][0]["nodes"] = json!(["a", "ghost"]);
    let problems = Document::from_json(&dangling.to_string()).unwrap().validate();
    assert!(problems.iter().any(|p| !p.is_error() && p.message.contains("`frame-1` holds `ghost`")), "{problems:#?}");
    let mut unknown = text.clone();
    unknown["frames"][0]["colour"] = json!("#ffffff");
    let err = Document::from_json(&unknown.to_string()).unwrap_err().to_string();
    assert!(err.contains("frames") && err.contains("colour"), "{err}");
    let mut far = text.clone();
    far["comments"][0]["position"] = json!([1e39, 0]);
    let err = Document::from_json(&far.to_string()).unwrap_err().to_string();
    assert!(err.contains("comments") && err.contains("finite"), "{err}");
}

/// The editor draws every frame around its nodes each frame: a document may
/// not make that more work than its graph's size.
#[test]
fn a_node_is_in_one_frame_at_most_and_framing_it_again_takes_it_from_its_old_frame() {
    let doc = |frames: serde_json::Value| {
        json!({ "format": "greeble", "version": 5,
            "nodes": [
                { "id": "root", "kind": "root" },
                { "id": "a", "kind": "detail", "shape": "cube", "selection": { "kind": "centre" } },
                { "id": "b", "kind": "detail", "shape": "sphere", "selection": { "kind": "face_up" } }
            ],
            "wires": [{ "from": "root", "to": "a" }, { "from": "a", "to": "b" }],
            "frames": frames })
        .to_string()
    };
    let refused = |frames: serde_json::Value| Document::from_json(&doc(frames)).unwrap_err().to_string();
    let two = json!([{ "id": "f1", "nodes": ["a"] }, { "id": "f2", "nodes": ["b", "a"] }]);
    let err = refused(two);
    assert!(err.contains("frame `f2` holds `a`, which frame `f1` holds"), "{err}");
    let err = refused(json!([{ "id": "f1", "nodes": ["a", "b", "a"] }]));
    assert!(err.contains("frame `f1` holds `a` twice"), "{err}");
    let err = refused(json!([{ "id": "f1", "nodes": [] }]));
    assert!(err.contains("frame `f1` holds no nodes"), "{err}");
    let ghosts: Vec<String> = (0..4).map(|k| format!("ghost-{k}")).collect();
    let err = refused(json!([{ "id": "f1", "nodes": ghosts }]));
    assert!(err.contains("frame `f1` holds more nodes than the graph's 3"), "{err}");

    // Framing a framed node moves it; the frame left empty goes.
    let framed = Document::from_json(&doc(json!([{ "id": "f1", "nodes": ["a"] }, { "id": "f2", "nodes": ["b"] }])));
    let edit = greeble_graph::Edit::AddFrame { title: "Both".into(), nodes: vec!["a".into(), "b".into(), "a".into()] };
    let applied = framed.unwrap().apply(edit, None, &[]).unwrap().document;
    let frames: Vec<(&str, &[String])> =
        applied.graph.frames.iter().map(|f| (f.id.as_str(), f.nodes.as_slice())).collect();
    assert_eq!(frames, [("frame-1", &["a".to_owned(), "b".to_owned()][..])]);
    assert_eq!(Document::from_json(&applied.to_json()).unwrap(), applied, "and it loads again");
}

/// Every frame of the editor lays out the names it shows: a document's
/// texts are bounded, so that a share link of a few kilobytes naming a node
/// with millions of characters is refused, naming the place, and an edit
/// cannot bring one in either.
#[test]
fn texts_longer_than_a_document_may_hold_are_refused_naming_the_place() {
    use greeble_graph::{Edit, EditError, MAX_NOTE_CHARS, MAX_TEXT_CHARS};
    let doc = |name: &str, comment: &str| {
        json!({ "format": "greeble", "version": FORMAT_VERSION,
            "nodes": [
                { "id": "root", "kind": "root" },
                { "id": "a", "kind": "detail", "name": name, "shape": "cube", "selection": { "kind": "centre" } }
            ],
            "wires": [{ "from": "root", "to": "a" }],
            "comments": [{ "id": "comment-1", "text": comment, "position": [0, 0] }] })
        .to_string()
    };
    // At the bounds (counted in characters, not bytes), read and saved unchanged.
    let at_bounds = Document::from_json(&doc(&"é".repeat(MAX_TEXT_CHARS), &"✓".repeat(MAX_NOTE_CHARS))).unwrap();
    assert_eq!(Document::from_json(&at_bounds.to_json()).unwrap(), at_bounds);
    let err = Document::from_json(&doc(&"W".repeat(3_000_000), "")).unwrap_err();
    let LoadError::Invalid(problems) = &err else { panic!("{err}") };
    assert_eq!(problems[0].node, Some(greeble_graph::NodeRef::main("a")), "the problem is the node's");
    let err = err.to_string();
    assert!(err.contains("nodes[1].name: a text of 3000000 characters, more than the 1024"), "{err}");
    // In a subgraph, the subgraph's node.
    let tower = include_str!("../../../assets/examples/greebled-tower.json");
    let mut long_in_subgraph: serde_json::Value = serde_json::from_str(tower).unwrap();
    long_in_subgraph["subgraphs"][0]["nodes"][1]["name"] = json!("W".repeat(5000));
    let LoadError::Invalid(problems) = Document::from_json(&long_in_subgraph.to_string()).unwrap_err() else {
        panic!()
    };
    assert_eq!(problems[0].node, Some(greeble_graph::NodeRef::new(Some("greeble-box"), "boxes")), "{problems:?}");
    assert!(problems[0].message.starts_with("subgraphs[0].nodes[1].name: a text of 5000"), "{problems:?}");
    let err = Document::from_json(&doc("a", &"W".repeat(MAX_NOTE_CHARS + 1))).unwrap_err().to_string();
    assert!(err.contains("comments[0].text: a text of 8193 characters"), "{err}");
    // An id, a wire's end and a field's name are texts too.
    let mut long_id: serde_json::Value = serde_json::from_str(&doc("a", "")).unwrap();
    long_id["wires"][0]["to"] = json!("x".repeat(MAX_TEXT_CHARS + 1));
    let err = Document::from_json(&long_id.to_string()).unwrap_err().to_string();
    assert!(err.contains("wires[0].to: a text of 1025 characters"), "{err}");
    let mut long_key: serde_json::Value = serde_json::from_str(&doc("a", "")).unwrap();
    long_key["nodes"][1]["k".repeat(2000)] = json!(1);
    let err = Document::from_json(&long_key.to_string()).unwrap_err().to_string();
    assert!(err.contains("nodes[1]: a field name of 2000 characters"), "{err}");

    // Edits: refused with the reason, the document as it was.
    let at_bounds_name = "n".repeat(MAX_TEXT_CHARS);
    let long = "n".repeat(MAX_TEXT_CHARS + 1);
    let doc = at_bounds;
    let set_name = |name: &str| Edit::SetName { id: "a".into(), name: Some(name.to_owned()) };
    assert!(doc.apply(set_name(&at_bounds_name), None, &[]).is_ok());
    for edit in [
        set_name(&long),
        Edit::SetDocumentName(long.clone()),
        Edit::AddComment { text: "c".repeat(MAX_NOTE_CHARS + 1), position: [0.0, 0.0] },
        Edit::AddFrame { title: long.clone(), nodes: vec!["a".into()] },
    ] {
        let err = doc.apply(edit.clone(), None, &[]).unwrap_err();
        assert!(matches!(&err, EditError::TooLong(m) if m.contains("characters, more than the")), "{edit:?}: {err}");
    }
    let mut node = doc.graph.node("a").unwrap().clone();
    node.id = "b".into();
    node.name = Some(long);
    let err = doc.apply(Edit::AddNode { node, from: None, to: None }, None, &[]).unwrap_err();
    assert!(err.to_string().contains("name: a text of 1025 characters"), "{err}");
    // A copy of a node whose id is at the bound gets an id within it: what
    // an edit makes can be saved and read again.
    let mut node = doc.graph.node("a").unwrap().clone();
    node.id = "i".repeat(MAX_TEXT_CHARS);
    let id = node.id.clone();
    let with_it = doc.apply(Edit::AddNode { node, from: None, to: None }, None, &[]).unwrap().document;
    let copied = with_it.apply(Edit::Duplicate { ids: vec![id], offset: [10.0, 0.0] }, None, &[]).unwrap().document;
    assert_eq!(copied.graph.nodes.len(), 4);
    assert!(copied.graph.nodes.iter().all(|n| n.id.chars().count() <= MAX_TEXT_CHARS));
    assert_eq!(Document::from_json(&copied.to_json()).unwrap(), copied);
}
