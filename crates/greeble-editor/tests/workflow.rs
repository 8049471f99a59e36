//! The editor's workflow, natively: undo and redo (a drag is one step,
//! memory stays bounded), grouping, subgraphs edited in place, the library's
//! parameters, and pasting.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a test: a failure is a bug to see, with its message")]

use greeble_editor::editor::Editor;
use greeble_editor::examples::EXAMPLES;
use greeble_editor::history::{MAX_ITEMS, MAX_STEPS};
use greeble_editor::templates::Template;
use greeble_graph::{Document, Edit, EditError, NodeKind, Num, RefactorError, Vec3Param};

fn open(name: &str) -> Editor {
    let text = EXAMPLES.iter().find(|(n, _)| *n == name).unwrap().1;
    let mut e = Editor::new(Document::from_json(text).unwrap());
    e.evaluate_if_stale(|| 0.0);
    e
}

fn count(e: &mut Editor) -> usize {
    e.evaluate_if_stale(|| 0.0);
    e.snapshot().unwrap().evaluation.instances.len()
}

/// Sets the uniform scale of a detail node, as a drag value does each frame.
fn set_scale(e: &mut Editor, id: &str, scale: f64) {
    let Some(NodeKind::Detail(mut d)) = e.graph().node(id).map(|n| n.kind.clone()) else { panic!("{id} is a detail") };
    d.scale = Vec3Param::Uniform(Num::Const(scale));
    e.apply(Edit::SetKind { id: id.into(), kind: NodeKind::Detail(d) }).unwrap();
}

fn scale_of(e: &Editor, id: &str) -> Vec3Param {
    let Some(NodeKind::Detail(d)) = e.graph().node(id).map(|n| n.kind.clone()) else { panic!() };
    d.scale
}

#[test]
fn a_parameter_drag_is_one_undo_step() {
    let mut e = open("paper-fig3.json");
    let original = e.save_json();
    for i in 1..=30 {
        set_scale(&mut e, "cube-segment", 0.2 + i as f64 * 0.01);
    }
    e.seal_history();
    assert_eq!(e.history().len(), 1, "thirty frames of one drag");
    assert_eq!(e.history().undo_label(), Some("edit cube-segment"));
    set_scale(&mut e, "cube-segment", 0.9);
    e.seal_history();
    assert_eq!(e.history().len(), 2, "a second drag is a second step");

    assert!(e.undo());
    assert_eq!(scale_of(&e, "cube-segment"), Vec3Param::Uniform(Num::Const(0.5)));
    assert!(e.undo());
    assert_eq!(e.save_json(), original, "back to exactly what was opened");
    assert!(!e.undo(), "nothing more to undo");
    assert!(e.redo());
    assert_eq!(scale_of(&e, "cube-segment"), Vec3Param::Uniform(Num::Const(0.5)));
    assert!(e.redo());
    assert_eq!(scale_of(&e, "cube-segment"), Vec3Param::Uniform(Num::Const(0.9)));
    assert!(!e.redo());
    // A new edit after an undo drops what could have been redone.
    e.undo();
    set_scale(&mut e, "cube-segment", 0.3);
    assert!(!e.redo());
}

#[test]
fn structure_edits_and_opening_a_file_undo() {
    let mut e = open("paper-fig3.json");
    let original = e.save_json();
    assert_eq!(count(&mut e), 13);
    let id = e.new_id("sphere");
    let sphere = Template::detail(greeble::Shape::Sphere).node(id, [700.0, 0.0]);
    e.apply(Edit::AddNode { node: sphere, from: Some("cube-segment".into()), to: None }).unwrap();
    assert_eq!(count(&mut e), 25);
    e.apply(Edit::RemoveNodes(vec!["segment".into()])).unwrap();
    assert_eq!(count(&mut e), 1);
    e.open_json(EXAMPLES.iter().find(|(n, _)| *n == "railing.json").unwrap().1, "open railing").unwrap();
    assert_eq!(e.history().undo_label(), Some("open railing"));
    assert!(e.undo(), "opening over work is undoable");
    assert_eq!(count(&mut e), 1);
    e.undo();
    assert_eq!(count(&mut e), 25);
    e.undo();
    assert_eq!(count(&mut e), 13);
    assert_eq!(e.save_json(), original);
}

#[test]
fn history_memory_is_bounded() {
    let mut e = open("greebled-tower.json");
    for i in 0..(MAX_STEPS + 100) {
        set_scale(&mut e, "panels", 0.1 + (i % 7) as f64 * 0.01);
        e.seal_history();
    }
    assert_eq!(e.history().len(), MAX_STEPS);
    // One node before and after per parameter step, not a document per step.
    assert_eq!(e.history().items(), 2 * MAX_STEPS);
    assert!(e.history().items() <= MAX_ITEMS);
}

#[test]
fn grouping_makes_an_instance_that_can_be_placed_twice_and_undone() {
    let mut e = open("paper-fig3.json");
    e.apply(Edit::Group { ids: vec!["cube-segment".into()], name: "Ring".into(), exposed: vec![] }).unwrap();
    let instance = e.selection().active().expect("the instance is selected").to_owned();
    assert_eq!(count(&mut e), 13, "grouping keeps the placements");
    // A second instance of the new subgraph, passing the height through.
    let mut second = e.instance_node("ring", [600.0, 100.0]).unwrap();
    if let NodeKind::Instance(i) = &mut second.kind {
        i.params.insert("height".into(), Num::Const(0.25));
    }
    e.apply(Edit::AddNode { node: second, from: Some("trunk".into()), to: None }).unwrap();
    assert_eq!(count(&mut e), 13 + 4);
    e.undo();
    e.undo();
    assert_eq!(e.document().subgraphs.len(), 0);
    assert!(e.graph().node("cube-segment").is_some());
    e.redo();
    e.apply(Edit::Ungroup(instance)).unwrap();
    assert!(e.graph().node("cube-segment").is_some());
    assert_eq!(count(&mut e), 13);
}

#[test]
fn a_subgraph_is_edited_in_place() {
    let mut e = open("greebled-tower.json");
    let before = count(&mut e);
    e.enter(Some("greeble-box".into()));
    assert_eq!(e.scope(), Some("greeble-box"));
    assert!(e.graph().node("knobs").is_some());
    e.apply(Edit::RemoveNodes(vec!["knobs".into()])).unwrap();
    assert!(e.document().subgraph("greeble-box").unwrap().graph.node("knobs").is_none());
    assert!(e.document().graph.node("core").is_some(), "the main graph is untouched");
    assert!(count(&mut e) < before, "the knobs are gone from every instance");
    let err = e.apply(Edit::RemoveNodes(vec!["in".into()])).unwrap_err();
    assert_eq!(err, EditError::EntryStays("in".into()));
    e.enter(None);
    assert!(e.graph().node("core").is_some());
    e.undo();
    assert_eq!(count(&mut e), before);
}

#[test]
fn parameters_are_renamed_reordered_and_removed() {
    let mut e = open("greebled-tower.json");
    let before = count(&mut e);
    e.apply(Edit::RenameParam { subgraph: "antenna".into(), from: "taper".into(), to: "narrowing".into() }).unwrap();
    assert_eq!(count(&mut e), before, "instances stay wired");
    e.apply(Edit::AddParam { subgraph: "antenna".into(), name: "spare".into(), default: 1.0 }).unwrap();
    e.apply(Edit::MoveParam { subgraph: "antenna".into(), name: "spare".into(), by: -1 }).unwrap();
    let names: Vec<&str> = e.document().subgraph("antenna").unwrap().params.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["spare", "narrowing"]);
    e.apply(Edit::RemoveParam { subgraph: "antenna".into(), name: "spare".into() }).unwrap();
    assert!(e.apply(Edit::AddParam { subgraph: "antenna".into(), name: "narrowing".into(), default: 0.0 }).is_err());
    assert_eq!(
        e.apply(Edit::DeleteSubgraph("antenna".into())).unwrap_err(),
        EditError::StillInstanced("antenna".into())
    );
}

#[test]
fn pasting_text_that_is_not_a_fragment_is_refused() {
    let mut e = open("paper-fig3.json");
    let before = e.save_json();
    let err = e.apply(Edit::Paste { text: "hello, world".into(), offset: [0.0, 0.0] }).unwrap_err();
    assert!(matches!(err, EditError::Refactor(RefactorError::NotAFragment(_))), "{err}");
    assert!(err.to_string().contains("not hold Greeble nodes"), "{err}");
    assert_eq!(e.save_json(), before);
    let fragment =
        greeble_graph::refactor::copy_fragment(e.document(), e.graph(), &["segment".into(), "cube-segment".into()])
            .unwrap();
    e.apply(Edit::Paste { text: fragment, offset: [0.0, 200.0] }).unwrap();
    e.apply(Edit::Connect { from: "trunk".into(), to: "segment-2".into() }).unwrap();
    assert_eq!(count(&mut e), 25);
}

#[test]
fn a_thumbnail_shows_one_instance_of_its_subgraph() {
    let e = open("greebled-tower.json");
    let placed = |subgraph: &str| {
        let scene = greeble_editor::thumbnails::one_instance(e.document(), subgraph);
        scene.compile().ok().map(|c| c.evaluate().instances.len())
    };
    let antenna = placed("antenna").unwrap();
    assert!(antenna > 3, "the recursive antenna: {antenna}");
    // It carries the subgraphs it needs, not the whole library.
    let library = |subgraph: &str| -> Vec<String> {
        greeble_editor::thumbnails::one_instance(e.document(), subgraph).subgraphs.into_iter().map(|s| s.id).collect()
    };
    assert_eq!(library("antenna"), ["antenna"]);
    assert_eq!(library("greeble-box"), ["greeble-box"]);
    assert!(placed("greeble-box").unwrap() > 0);
    assert!(placed("missing").is_none());
}

#[test]
fn refused_and_empty_edits_leave_selection_and_redo_alone() {
    let mut e = open("paper-fig3.json");
    set_scale(&mut e, "cube-segment", 0.5);
    e.seal_history();
    e.undo();
    e.selection_mut().select_only("trunk");
    // A wire into the root is refused: the selection stays, and redo is still there.
    let id = e.new_id("done");
    let node = Template::done().node(id, [0.0, 0.0]);
    let done = node.id.clone();
    e.apply(Edit::AddNode { node, from: Some("cube-segment".into()), to: None }).unwrap();
    e.undo();
    e.selection_mut().select_only("trunk");
    assert!(e.apply(Edit::Connect { from: "cube-segment".into(), to: "root".into() }).is_err());
    assert_eq!(e.selection().active(), Some("trunk"));
    // Removing a wire that is not there changes nothing and keeps redo.
    e.apply(Edit::Disconnect { from: "trunk".into(), to: "nowhere".into() }).unwrap();
    assert!(e.redo(), "redo survived a no-op edit");
    assert!(e.graph().node(&done).is_some());
    // Non-finite numbers are refused (they could not be saved as JSON).
    let Some(NodeKind::Detail(mut d)) = e.graph().node("trunk").map(|n| n.kind.clone()) else { panic!() };
    d.scale = Vec3Param::Uniform(Num::Const(f64::INFINITY));
    let err = e.apply(Edit::SetKind { id: "trunk".into(), kind: NodeKind::Detail(d) }).unwrap_err();
    assert!(matches!(err, EditError::NotFinite { .. }), "{err}");
    assert!(e.apply(Edit::SetParamDefault { subgraph: "x".into(), name: "y".into(), default: f64::NAN }).is_err());
}
