//! The editor's logic, natively: edits change the one document, invalid
//! ones are refused with a reason, bad files leave the document alone.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a test: a failure is a bug to see, with its message")]

use greeble_editor::editor::Editor;
use greeble_editor::examples::EXAMPLES;
use greeble_editor::templates::Template;
use greeble_graph::{Document, Edit, EditError, NodeKind, Num, ProblemKind, SelectionParam};

fn editor() -> Editor {
    let mut e =
        Editor::new(Document::from_json(EXAMPLES.iter().find(|(n, _)| *n == "paper-fig3.json").unwrap().1).unwrap());
    e.evaluate_if_stale(|| 0.0);
    e
}

fn count(e: &Editor) -> usize {
    e.snapshot().unwrap().evaluation.instances.len()
}

#[test]
fn every_example_is_built_in() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/examples");
    let mut on_disk: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.ends_with(".json"))
        .collect();
    let mut built_in: Vec<String> = EXAMPLES.iter().map(|(n, _)| n.to_string()).collect();
    on_disk.sort();
    built_in.sort();
    assert_eq!(on_disk, built_in);
    for (name, text) in EXAMPLES {
        let doc = Document::from_json(text).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(doc.compile().is_ok(), "{name}");
    }
}

#[test]
fn adding_and_wiring_a_node_changes_the_instances() {
    let mut e = editor();
    assert_eq!(count(&e), 13);
    let id = e.new_id("sphere");
    let node = Template::detail(greeble::Shape::Sphere).node(id.clone(), [700.0, 0.0]);
    e.apply(Edit::AddNode { node, from: Some("cube-segment".into()), to: None }).unwrap();
    assert_eq!(e.selection().active(), Some(id.as_str()));
    assert!(e.is_stale());
    e.evaluate_if_stale(|| 0.0);
    assert_eq!(count(&e), 13 + 12, "a sphere on top of each cube");
    // The document holds it: what is saved is what is seen.
    let saved = Document::from_json(&e.save_json()).unwrap();
    assert!(saved.graph.node(&id).is_some());
    assert!(saved.graph.wires.iter().any(|w| w.from == "cube-segment" && w.to == id));
}

#[test]
fn editing_a_parameter_changes_the_instances() {
    let mut e = editor();
    let Some(NodeKind::Detail(mut d)) = e.document().graph.node("cube-segment").map(|n| n.kind.clone()) else {
        panic!()
    };
    d.selection = SelectionParam::CylinderLoop { n: Num::Const(9.0), h: d.selection_h() };
    e.apply(Edit::SetKind { id: "cube-segment".into(), kind: NodeKind::Detail(d) }).unwrap();
    e.evaluate_if_stale(|| 0.0);
    assert_eq!(count(&e), 1 + 27);
}

trait SelectionH {
    fn selection_h(&self) -> Num;
}
impl SelectionH for greeble_graph::DetailNode {
    fn selection_h(&self) -> Num {
        match &self.selection {
            SelectionParam::CylinderLoop { h, .. } => h.clone(),
            _ => Num::Const(0.0),
        }
    }
}

#[test]
fn invalid_wires_are_refused_with_the_reason() {
    let mut e = editor();
    let before = e.save_json();
    let refused = |err: EditError| match err {
        EditError::Refused(problem) => problem.kind,
        other => panic!("{other}"),
    };
    let err = e.apply(Edit::Connect { from: "cube-segment".into(), to: "trunk".into() }).unwrap_err();
    assert_eq!(refused(err), ProblemKind::Cycle);
    let err = e.apply(Edit::Connect { from: "trunk".into(), to: "root".into() }).unwrap_err();
    assert_eq!(refused(err), ProblemKind::WireIntoEntry);
    let err = e.apply(Edit::RemoveNodes(vec!["root".into()])).unwrap_err();
    assert_eq!(err, EditError::EntryStays("root".into()));
    assert_eq!(e.save_json(), before, "refused edits change nothing");
    assert!(!e.apply_or_report(Edit::Connect { from: "trunk".into(), to: "trunk".into() }));
    assert!(e.notice().unwrap().text.starts_with("refused"), "the artist is told why");
}

#[test]
fn delete_and_duplicate() {
    let mut e = editor();
    e.apply(Edit::Duplicate { ids: vec!["segment".into(), "cube-segment".into()], offset: [40.0, 40.0] }).unwrap();
    let doc = e.document();
    assert_eq!(doc.graph.nodes.len(), 6);
    let copies: Vec<&str> = doc.graph.nodes[4..].iter().map(|n| n.id.as_str()).collect();
    assert!(doc.graph.wires.iter().any(|w| w.from == copies[0] && w.to == copies[1]), "internal wires are copied");
    e.apply(Edit::RemoveNodes(vec!["cube-segment".into()])).unwrap();
    assert!(e.document().graph.wires.iter().all(|w| w.to != "cube-segment"));
    e.evaluate_if_stale(|| 0.0);
    assert_eq!(count(&e), 1);
}

#[test]
fn malformed_or_newer_files_leave_the_document_alone() {
    let mut e = editor();
    let before = e.save_json();
    for bad in ["{ not json", r#"{"format": "greeble", "version": 99, "nodes": []}"#, r#"{"format": "other"}"#] {
        let err = e.open_json(bad, "open").unwrap_err();
        assert!(!err.to_string().is_empty());
        assert_eq!(e.save_json(), before);
    }
    let err = e.open_json(r#"{"format": "greeble", "version": 99, "nodes": []}"#, "open").unwrap_err();
    assert!(matches!(err, greeble_graph::LoadError::UnsupportedVersion { .. }));
    assert!(err.to_string().contains("newer"), "{err}");
    e.open_json(EXAMPLES[0].1, "open").unwrap();
    e.evaluate_if_stale(|| 0.0);
    assert!(count(&e) > 100);
}

#[test]
fn a_broken_document_keeps_the_last_good_instances() {
    let mut e = editor();
    let Some(NodeKind::Detail(mut d)) = e.document().graph.node("cube-segment").map(|n| n.kind.clone()) else {
        panic!()
    };
    d.scale = greeble_graph::Vec3Param::Uniform(Num::Expr(greeble_graph::Expr::parse("nope * 2").unwrap()));
    e.apply(Edit::SetKind { id: "cube-segment".into(), kind: NodeKind::Detail(d) }).unwrap();
    e.evaluate_if_stale(|| 0.0);
    assert_eq!(count(&e), 13);
    assert!(e.problems_of("cube-segment").any(|p| p.kind == ProblemKind::UnboundValue && p.message.contains("nope")));
    assert!(e.shows_older_result(), "the viewport keeps the last good instances, and says so");
    let reason = e.stale_reason().unwrap();
    assert!(reason.starts_with("Showing the last good result: cubeSegment: "), "names the node: {reason}");
    assert!(reason.contains("nope"), "{reason}");
    // Fixing it clears the notice once the fixed document is evaluated.
    e.undo();
    assert_eq!(e.stale_reason(), None, "the result is not stale while the fix evaluates");
    e.evaluate_if_stale(|| 0.0);
    assert!(!e.shows_older_result());
    assert_eq!(e.stale_reason(), None);
}

#[test]
fn the_selected_node_maps_to_its_instances_origin() {
    let e = editor();
    let origin = e.origin_of("cube-segment").unwrap();
    let instances = &e.snapshot().unwrap().evaluation.instances;
    assert_eq!(instances.batch(greeble::Shape::Cube).info().iter().filter(|i| i.origin == origin).count(), 12);
    let files = greeble_editor::export::export(&e, &Default::default()).unwrap();
    assert_eq!(files[0].bytes.to_vec()[0..4], *b"glTF");
    assert_eq!(files[0].name, "paper-fig-3.glb", "named after the document");
}

#[test]
fn a_subgraph_instance_can_be_added_and_its_parameters_set() {
    let tower = EXAMPLES.iter().find(|(n, _)| *n == "greebled-tower.json").unwrap().1;
    let mut e = Editor::new(Document::from_json(tower).unwrap());
    e.evaluate_if_stale(|| 0.0);
    let before = count(&e);
    let node = e.instance_node("greeble-box", [0.0, 0.0]).expect("the tower has this subgraph");
    let id = node.id.clone();
    e.apply(Edit::AddNode { node, from: Some("core".into()), to: None }).unwrap();
    e.evaluate_if_stale(|| 0.0);
    let with_boxes = count(&e);
    assert!(with_boxes > before, "boxes scattered on the core: {before} -> {with_boxes}");
    // Keeping every box (amount 1) places more than the default 0.6.
    let Some(NodeKind::Instance(mut inst)) = e.document().graph.node(&id).map(|n| n.kind.clone()) else { panic!() };
    inst.params.insert("amount".into(), Num::Const(1.0));
    e.apply(Edit::SetKind { id, kind: NodeKind::Instance(inst) }).unwrap();
    e.evaluate_if_stale(|| 0.0);
    assert!(count(&e) > with_boxes);
    assert!(e.instance_node("no-such-subgraph", [0.0, 0.0]).is_none());
}

#[test]
fn a_selected_details_markers_stand_on_its_points_with_up_turned_onto_the_normal() {
    use greeble_editor::markers::{Marked, Markers};
    let tower = EXAMPLES.iter().find(|(n, _)| *n == "greebled-tower.json").unwrap().1;
    let mut e = Editor::new(Document::from_json(tower).unwrap());
    e.evaluate_if_stale(|| 0.0);
    // The railing posts: 36 points around the deck's top rim, `up` = +X.
    let marked = Marked { origin: e.origin_of("posts").unwrap(), up: glam::Vec3::X };
    let mut markers = Markers::default();
    let (drawn, total) = markers.of(e.snapshot().unwrap(), marked);
    assert_eq!((drawn.len(), total), (36, 36));
    for m in drawn {
        let radial = glam::vec3(m.at.x, 0.0, m.at.z).normalize();
        assert!(m.normal.dot(radial) > 0.9999, "the normal points out of the rim: {m:?}");
        assert!(m.tangent.abs_diff_eq(glam::Vec3::Y, 1e-4), "the posts' own +Y stands upright: {m:?}");
    }
    // Around the rim, evenly: consecutive points 10 degrees apart.
    let angle = |m: &greeble_editor::markers::Marker| m.at.z.atan2(m.at.x);
    let step = (angle(&drawn[1]) - angle(&drawn[0])).rem_euclid(std::f32::consts::TAU);
    assert!((step.to_degrees() - 10.0).abs() < 1e-3, "{}", step.to_degrees());
    // Seen from far out along +X, the posts on the +X half of the rim face the camera, the others are drawn faint.
    let eye = glam::Vec3::X * 100.0;
    let radius = drawn[0].at.x.hypot(drawn[0].at.z);
    for m in drawn.iter().filter(|m| m.at.x.abs() > 0.1 * radius) {
        assert_eq!(m.faces(eye), m.at.x > 0.0, "{m:?}");
    }
    assert!(
        drawn.iter().filter(|m| m.at.x.abs() > 0.1 * radius).count() >= 30,
        "most posts are clear of the silhouette"
    );
}
