//! The editor's panels driven like a person would, through egui_kittest:
//! keys, clicks and typing into widgets found by their labels, and the
//! document checked afterwards.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a test: a failure is a bug to see, with its message")]

use eframe::egui;
use eframe::egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{By, Queryable};
use greeble_editor::editor::Editor;
use greeble_editor::examples::EXAMPLES;
use greeble_editor::graph_view::{GraphView, READABLE_ZOOM};
use greeble_graph::{Document, NodeKind};

fn editor(name: &str) -> Editor {
    Editor::new(Document::from_json(EXAMPLES.iter().find(|(n, _)| *n == name).unwrap().1).unwrap())
}

#[test]
fn a_node_is_added_through_the_searchable_menu() {
    let state = (GraphView::default(), editor("paper-fig3.json"));
    let mut harness = Harness::builder()
        .with_size(egui::vec2(800.0, 600.0))
        .build_ui_state(|ui, (graph, editor): &mut (GraphView, Editor)| graph.show(ui, editor), state);
    harness.run_steps(2);
    harness.hover_at(egui::pos2(400.0, 500.0));
    harness.run_steps(1);
    harness.key_press(egui::Key::Space);
    harness.run_steps(2);
    harness.get_by_role(Role::TextInput).type_text("cylinder");
    harness.run_steps(1);
    harness.key_press(egui::Key::Enter);
    harness.run_steps(2);
    let doc = harness.state().1.document().clone();
    assert_eq!(doc.graph.nodes.len(), 5, "one node added");
    let added = doc.graph.nodes.last().unwrap();
    assert!(matches!(&added.kind, NodeKind::Detail(d) if d.shape == greeble::Shape::Cylinder.into()), "{added:?}");
    assert!(harness.state().1.history().undo_label().unwrap().starts_with("add"), "and it can be undone");
}

#[test]
fn typing_a_name_in_the_properties_changes_the_document() {
    let mut e = editor("paper-fig3.json");
    e.selection_mut().select_only("cube-segment");
    let mut harness = Harness::builder()
        .with_size(egui::vec2(400.0, 700.0))
        .build_ui_state(|ui, editor: &mut Editor| greeble_editor::properties::show(ui, editor), e);
    harness.run_steps(1);
    let field = harness.get_all_by_role(Role::TextInput).next().expect("the name field");
    field.focus();
    harness.run_steps(1);
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    harness.get_all_by_role(Role::TextInput).next().unwrap().type_text("Bolt ring");
    harness.run_steps(2);
    assert_eq!(harness.state().document().graph.node("cube-segment").unwrap().name.as_deref(), Some("Bolt ring"));
}

#[test]
fn the_library_adds_an_instance_below_the_selected_node() {
    let mut e = editor("greebled-tower.json");
    e.selection_mut().select_only("core");
    let thumbnails = std::collections::HashMap::new();
    let mut harness = Harness::builder()
        .with_size(egui::vec2(400.0, 500.0))
        .build_ui_state(move |ui, editor: &mut Editor| greeble_editor::library::show(ui, editor, &thumbnails), e);
    harness.run_steps(1);
    harness.get_all_by_label("Add").next().expect("an Add button per subgraph").click();
    harness.run_steps(2);
    let doc = harness.state().document();
    let added = doc.graph.nodes.last().unwrap();
    assert!(matches!(&added.kind, NodeKind::Instance(i) if i.subgraph == "greeble-box"), "{added:?}");
    assert!(doc.graph.wires.iter().any(|w| w.from == "core" && w.to == added.id));
}

#[test]
fn a_truncated_result_offers_to_raise_the_budget() {
    let mut e = editor("paper-fig3.json");
    let mut settings = e.document().settings.clone();
    settings.budget = 5;
    e.apply(greeble_graph::Edit::SetSettings(settings)).unwrap();
    e.evaluate_if_stale(|| 0.0);
    assert!(e.snapshot().unwrap().evaluation.report.truncated);
    let mut harness = Harness::builder()
        .with_size(egui::vec2(700.0, 200.0))
        .build_ui_state(|ui, editor: &mut Editor| greeble_editor::viewport::limits_notice(ui, editor), e);
    harness.run_steps(1);
    harness.get_by_label("raise the budget to 10").click();
    harness.run_steps(1);
    assert_eq!(harness.state().document().settings.budget, 10);
    harness.state_mut().evaluate_if_stale(|| 0.0);
    assert_eq!(harness.state().snapshot().unwrap().evaluation.instances.len(), 10);
}

/// The graph view in a harness, with an example open.
fn graph_harness(name: &str) -> Harness<'static, (GraphView, Editor)> {
    let state = (GraphView::default(), editor(name));
    let mut harness = Harness::builder()
        .with_size(egui::vec2(900.0, 600.0))
        .build_ui_state(|ui, (graph, editor): &mut (GraphView, Editor)| graph.show(ui, editor), state);
    harness.run_steps(6);
    harness
}

fn centre_of(harness: &Harness<'static, (GraphView, Editor)>, id: &str) -> egui::Pos2 {
    harness.state().0.node_rect(id).unwrap_or_else(|| panic!("{id} is drawn")).center()
}

#[test]
fn a_document_opens_at_a_readable_zoom_with_its_values_and_counts_on_the_nodes() {
    let mut harness = graph_harness("greebled-tower.json");
    harness.state_mut().1.evaluate_if_stale(|| 0.0);
    harness.run_steps(2);
    let graph = &harness.state().0;
    assert!(graph.zoom() >= READABLE_ZOOM, "node text at least the UI's size: zoom {}", graph.zoom());
    let canvas = egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(900.0, 600.0));
    assert!(canvas.contains_rect(graph.node_rect("root").unwrap()), "the graph's entry is in view");
    // Values on the nodes do not make them overlap their neighbours (the example spaces them 180 apart).
    let ids: Vec<String> = harness.state().1.graph().nodes.iter().map(|n| n.id.clone()).collect();
    for (i, a) in ids.iter().enumerate() {
        for b in &ids[i + 1..] {
            let (ra, rb) = (graph.node_rect(a).unwrap(), graph.node_rect(b).unwrap());
            assert!(!ra.intersects(rb), "{a} {ra:?} overlaps {b} {rb:?}");
        }
    }
    // What each node does, with its values, and what it made.
    harness.get_by_label("cube on cylinder_loop n=14 h=h");
    harness.get_by_label("scale 0.22 - 0.06 * h · size 0.35 × 0.8 × 1");
    harness.get_by_label("h = 8 values from -0.8 to 0.6");
    harness.get_by_label("amount = 0.55 + 0.3 * h");
    harness.get_by_label("112 instances"); // 14 panels on each of 8 levels
    assert_eq!(harness.get_all_by_label("36 instances").count(), 2, "the railing's posts and their caps");
}

#[test]
fn a_graph_too_big_to_read_whole_opens_readable_at_its_entry() {
    // A chain of 40 details 200 units apart: 8,000 units wide.
    let mut nodes = vec![serde_json::json!({ "id": "root", "kind": "root", "position": [0, 0] })];
    let mut wires = Vec::new();
    for i in 0..40 {
        let id = format!("d{i}");
        nodes.push(serde_json::json!({ "id": id, "kind": "detail", "position": [200 * (i + 1), 0],
            "shape": "cube", "selection": { "kind": "face_up" }, "scale": 0.9 }));
        wires.push(
            serde_json::json!({ "from": if i == 0 { "root".to_owned() } else { format!("d{}", i - 1) }, "to": id }),
        );
    }
    let json = serde_json::json!({ "format": "greeble", "version": 4, "name": "long", "nodes": nodes, "wires": wires });
    let state = (GraphView::default(), Editor::new(Document::from_json(&json.to_string()).unwrap()));
    let mut harness = Harness::builder()
        .with_size(egui::vec2(900.0, 600.0))
        .build_ui_state(|ui, (graph, editor): &mut (GraphView, Editor)| graph.show(ui, editor), state);
    harness.run_steps(3);
    let graph = &harness.state().0;
    assert_eq!(graph.zoom(), READABLE_ZOOM, "panning instead of shrinking the text");
    let canvas = egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(900.0, 600.0));
    assert!(canvas.contains_rect(graph.node_rect("root").unwrap()), "the entry is in view");
    assert!(graph.node_rect("d39").is_none_or(|r| !canvas.intersects(r)), "the far end is not");

    // The minimap shows the whole chain; a click at its right end looks there.
    let map = recorded(&harness.ctx, "graph/minimap");
    let far_end = egui::pos2(map.right() - 8.0, map.center().y);
    harness.hover_at(far_end);
    harness.run_steps(1);
    button(&mut harness, far_end, true, egui::Modifiers::NONE);
    button(&mut harness, far_end, false, egui::Modifiers::NONE);
    harness.run_steps(3);
    let graph = &harness.state().0;
    assert_eq!(graph.zoom(), READABLE_ZOOM, "the zoom stays");
    assert!(graph.node_rect("d39").is_some_and(|r| canvas.intersects(r)), "the far end is in view now");
    assert!(graph.node_rect("root").is_none_or(|r| !canvas.intersects(r)), "and the entry out of it");
}

/// Presses and releases the primary button at `pos` (with `modifiers`), as a mouse does.
fn button(
    harness: &mut Harness<'static, (GraphView, Editor)>,
    pos: egui::Pos2,
    pressed: bool,
    modifiers: egui::Modifiers,
) {
    let button = egui::PointerButton::Primary;
    harness.event(egui::Event::PointerButton { pos, button, pressed, modifiers });
}

/// Clicks the middle of node `id`.
fn click(harness: &mut Harness<'static, (GraphView, Editor)>, id: &str, modifiers: egui::Modifiers) {
    let pos = centre_of(harness, id);
    harness.event(egui::Event::ModifiersChanged(modifiers));
    harness.hover_at(pos);
    harness.run_steps(1);
    button(harness, pos, true, modifiers);
    button(harness, pos, false, modifiers);
    harness.run_steps(1);
    harness.event(egui::Event::ModifiersChanged(egui::Modifiers::NONE));
    harness.run_steps(1);
}

#[test]
fn one_selection_a_click_replaces_a_box_and_delete_removes_only_what_is_selected() {
    let mut harness = graph_harness("paper-fig3.json");
    // Box-select the trunk and the values node (Shift+drag around them).
    let (trunk, segment) = (centre_of(&harness, "trunk"), centre_of(&harness, "segment"));
    let (from, to) = (trunk.min(segment) - egui::vec2(40.0, 40.0), trunk.max(segment) + egui::vec2(40.0, 40.0));
    harness.event(egui::Event::ModifiersChanged(egui::Modifiers::SHIFT));
    harness.hover_at(from);
    harness.run_steps(1);
    button(&mut harness, from, true, egui::Modifiers::SHIFT);
    harness.run_steps(1);
    for k in 1..=4 {
        harness.hover_at(from + (to - from) * (k as f32 / 4.0));
        harness.run_steps(1);
    }
    button(&mut harness, to, false, egui::Modifiers::SHIFT);
    harness.event(egui::Event::ModifiersChanged(egui::Modifiers::NONE));
    harness.run_steps(2);
    assert_eq!(harness.state().1.selection().nodes(), ["trunk", "segment"], "the box selects both");
    // A click on a third node replaces the selection.
    click(&mut harness, "cube-segment", egui::Modifiers::NONE);
    assert_eq!(harness.state().1.selection().nodes(), ["cube-segment"]);
    // Shift+click adds, and the added node is the active one.
    click(&mut harness, "trunk", egui::Modifiers::SHIFT);
    assert_eq!(harness.state().1.selection().nodes(), ["cube-segment", "trunk"]);
    assert_eq!(harness.state().1.selection().active(), Some("trunk"));
    click(&mut harness, "cube-segment", egui::Modifiers::NONE);
    // Delete removes the clicked node only, and says so.
    harness.key_press(egui::Key::Delete);
    harness.run_steps(2);
    let doc = harness.state().1.document();
    assert!(doc.graph.node("cube-segment").is_none());
    assert!(doc.graph.node("trunk").is_some() && doc.graph.node("segment").is_some(), "the boxed nodes stay");
    assert_eq!(harness.state().1.notice().unwrap().text, "deleted cubeSegment", "by the name the artist sees");
}

/// The latest rect recorded under `name` (the layout the app mirrors for automation).
fn recorded(ctx: &egui::Context, name: &str) -> egui::Rect {
    let layout = greeble_editor::layout::take(ctx);
    layout.iter().rev().find(|(n, _)| n == name).map(|(_, r)| *r).unwrap_or_else(|| panic!("{name} was drawn"))
}

#[test]
fn right_clicking_an_input_pin_removes_its_wires_in_one_undo_step_and_says_so() {
    let mut harness = graph_harness("paper-fig3.json");
    let pin = recorded(&harness.ctx, "pin-in/segment").center();
    let steps = harness.state().1.history().len();
    harness.hover_at(pin);
    harness.run_steps(1);
    let button = egui::PointerButton::Secondary;
    let modifiers = egui::Modifiers::NONE;
    harness.event(egui::Event::PointerButton { pos: pin, button, pressed: true, modifiers });
    harness.event(egui::Event::PointerButton { pos: pin, button, pressed: false, modifiers });
    harness.run_steps(2);
    let editor = &harness.state().1;
    assert!(!editor.document().graph.wires.iter().any(|w| w.to == "segment"), "the wire into the pin is gone");
    assert_eq!(editor.document().graph.wires.len(), 2, "and only it");
    assert_eq!(editor.history().len(), steps + 1, "one undo step");
    assert_eq!(editor.notice().unwrap().text, "removed the wire from Cylinder to segment");
    harness.state_mut().1.undo();
    assert_eq!(harness.state().1.document().graph.wires.len(), 3, "one undo brings it back");
}

#[test]
fn the_node_under_the_pointer_is_the_one_whose_instances_light_up() {
    let mut harness = graph_harness("paper-fig3.json");
    let at = centre_of(&harness, "trunk");
    harness.hover_at(at);
    harness.run_steps(2);
    assert_eq!(harness.state().0.hovered(), Some("trunk"));
    harness.hover_at(empty_spot(&harness));
    harness.run_steps(2);
    assert_eq!(harness.state().0.hovered(), None, "over empty canvas, nothing");
}

/// Drags the primary button from `from` to `to` in steps, as a hand does.
/// Drags as a person does in a browser: the press and a first small move
/// arrive in the same frame.
fn drag(harness: &mut Harness<'static, (GraphView, Editor)>, from: egui::Pos2, to: egui::Pos2) {
    drag_moving_first(harness, from, to, 2.0);
}

/// Drags with the press and a first move of `first` points toward `to` in
/// one frame, as a browser reports a quick drag (the harness runs a frame
/// per queued event, so both go into the next frame's input together).
/// egui looks for what is under the pointer at the moved position.
fn drag_moving_first(
    harness: &mut Harness<'static, (GraphView, Editor)>,
    from: egui::Pos2,
    to: egui::Pos2,
    first: f32,
) {
    harness.hover_at(from);
    harness.run_steps(1);
    let (button, modifiers) = (egui::PointerButton::Primary, egui::Modifiers::NONE);
    let first = from + (to - from).normalized() * first;
    let events = &mut harness.input_mut().events;
    events.push(egui::Event::PointerButton { pos: from, button, pressed: true, modifiers });
    events.push(egui::Event::PointerMoved(first));
    harness.run_steps(1);
    for k in 2..=6 {
        harness.hover_at(from + (to - from) * (k as f32 / 6.0));
        harness.run_steps(1);
    }
    harness.event(egui::Event::PointerButton { pos: to, button, pressed: false, modifiers });
    harness.run_steps(3);
}

/// A point of the canvas that no node covers, towards its bottom right.
fn empty_spot(harness: &Harness<'static, (GraphView, Editor)>) -> egui::Pos2 {
    let graph = &harness.state().0;
    let ids: Vec<String> = harness.state().1.graph().nodes.iter().map(|n| n.id.clone()).collect();
    let spot = egui::pos2(820.0, 540.0);
    for id in ids {
        assert!(!graph.node_rect(&id).is_some_and(|r| r.expand(20.0).contains(spot)), "{id} covers the spot");
    }
    spot
}

#[test]
fn a_wire_dropped_on_empty_space_adds_the_node_it_asks_for_wired_to_it() {
    let mut harness = graph_harness("paper-fig3.json");
    let (pin, spot) = (recorded(&harness.ctx, "pin-out/cube-segment").center(), empty_spot(&harness));
    // The drop in graph space, from where the root is drawn.
    let (root, zoom) = (harness.state().0.node_rect("root").unwrap().min, harness.state().0.zoom());
    let drop = egui::pos2(0.0, 0.0) + (spot - root) / zoom;
    drag(&mut harness, pin, spot);
    harness.get_by_label("Add a node below");
    harness.get_by_role(Role::TextInput).type_text("sphere");
    harness.run_steps(1);
    harness.key_press(egui::Key::Enter);
    harness.run_steps(2);
    let editor = &harness.state().1;
    let added = editor.document().graph.nodes.last().unwrap().clone();
    assert!(matches!(&added.kind, NodeKind::Detail(d) if d.shape == greeble::Shape::Sphere.into()), "{added:?}");
    assert!(editor.document().graph.wires.iter().any(|w| w.from == "cube-segment" && w.to == added.id), "wired below");
    // Its input pin where the wire was dropped (the view pans to show all of it).
    let (graph, zoom) = (&harness.state().0, harness.state().0.zoom());
    let node_on_screen = graph.node_rect(&added.id).unwrap().min;
    let pin = recorded(&harness.ctx, &format!("pin-in/{}", added.id)).center();
    let pin = egui::pos2(added.position[0], added.position[1]) + (pin - node_on_screen) / zoom;
    assert!(pin.distance(drop) < 12.0, "its input at the drop: {pin:?}, dropped at {drop:?}");
    assert!(editor.history().undo_label().unwrap().starts_with("add"), "one undo step");

    // From an input pin: a parent, so only nodes with an output are offered.
    let mut harness = graph_harness("paper-fig3.json");
    let (pin, spot) = (recorded(&harness.ctx, "pin-in/cube-segment").center(), empty_spot(&harness));
    drag(&mut harness, pin, spot);
    harness.get_by_label("Add a node above");
    harness.get_by_role(Role::TextInput).type_text("done");
    harness.run_steps(2);
    assert!(harness.query_by_label("Done").is_none(), "Done has no output: it cannot be a parent");
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    harness.get_by_role(Role::TextInput).type_text("values");
    harness.run_steps(1);
    harness.key_press(egui::Key::Enter);
    harness.run_steps(2);
    let doc = harness.state().1.document();
    let added = doc.graph.nodes.last().unwrap();
    assert!(matches!(added.kind, NodeKind::Values(_)), "{added:?}");
    assert!(doc.graph.wires.iter().any(|w| w.from == added.id && w.to == "cube-segment"), "wired above");
}

#[test]
fn a_reroute_is_a_small_dot_that_passes_its_wire_through() {
    let mut harness = graph_harness("paper-fig3.json");
    harness.state_mut().1.evaluate_if_stale(|| 0.0);
    let before = harness.state().1.snapshot().unwrap().evaluation.instances.len();
    // A reroute below the trunk, from the add menu.
    harness.state_mut().1.selection_mut().select_only("trunk");
    harness.hover_at(empty_spot(&harness));
    harness.run_steps(1);
    harness.key_press(egui::Key::Space);
    harness.run_steps(2);
    harness.get_by_role(Role::TextInput).type_text("reroute");
    harness.run_steps(1);
    harness.key_press(egui::Key::Enter);
    harness.run_steps(4);
    let dot = harness.state().1.document().graph.nodes.last().unwrap().clone();
    assert_eq!(dot.kind, NodeKind::Reroute);
    let rect = harness.state().0.node_rect(&dot.id).unwrap();
    assert!(rect.width() < 60.0 && rect.height() < 60.0, "a dot, not a node box: {rect:?}");
    // A sphere wired below the dot stands on the trunk, as if wired to it.
    let (pin, spot) = (recorded(&harness.ctx, &format!("pin-out/{}", dot.id)).center(), empty_spot(&harness));
    drag(&mut harness, pin, spot);
    harness.get_by_role(Role::TextInput).type_text("sphere");
    harness.run_steps(1);
    harness.key_press(egui::Key::Enter);
    harness.run_steps(2);
    let editor = &mut harness.state_mut().1;
    editor.evaluate_if_stale(|| 0.0);
    let instances = &editor.snapshot().unwrap().evaluation.instances;
    assert_eq!(instances.len(), before + 1, "one sphere on the trunk's top face");
    let sphere = instances.batch(greeble::Shape::Sphere).transforms()[0];
    let trunk = instances.batch(greeble::Shape::Cylinder).transforms()[0];
    let top = trunk.transform_point3(glam::Vec3::Y);
    assert!(sphere.w_axis.truncate().abs_diff_eq(top, 1e-5), "{sphere:?} on {top:?}");
}

#[test]
fn a_frame_moves_its_nodes_and_a_comment_is_added_and_moved() {
    let mut harness = graph_harness("paper-fig3.json");
    harness.state_mut().1.selection_mut().set(vec!["trunk".into(), "segment".into()]);
    harness.hover_at(empty_spot(&harness));
    harness.run_steps(1);
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::J);
    harness.run_steps(3);
    let frame = harness.state().1.graph().frames.first().cloned().expect("a frame of the selection");
    assert_eq!(frame.nodes, ["trunk", "segment"]);
    let at = |h: &Harness<'static, (GraphView, Editor)>, id: &str| h.state().1.graph().node(id).unwrap().position;
    let (trunk, segment, cubes) = (at(&harness, "trunk"), at(&harness, "segment"), at(&harness, "cube-segment"));
    let steps = harness.state().1.history().len();
    // Dragging the frame's title moves its nodes (in graph units), and only them.
    let title = recorded(&harness.ctx, &format!("frame/{}", frame.id)).center();
    let zoom = harness.state().0.zoom();
    let outside = harness.state().0.node_rect("cube-segment").unwrap();
    // Quickly: in the press's frame the pointer is already off the title.
    drag_moving_first(&mut harness, title, title + egui::vec2(60.0, 90.0), 20.0);
    assert_eq!(harness.state().0.node_rect("cube-segment"), Some(outside), "the canvas did not pan");
    let moved = |was: [f32; 2], now: [f32; 2]| egui::vec2(now[0] - was[0], now[1] - was[1]) * zoom;
    let by = moved(trunk, at(&harness, "trunk"));
    assert!((by - egui::vec2(60.0, 90.0)).length() < 2.0, "the trunk moved by {by:?}");
    assert!((moved(segment, at(&harness, "segment")) - by).length() < 0.01, "the segment with it");
    assert_eq!(at(&harness, "cube-segment"), cubes, "the node outside stays");
    assert_eq!(harness.state().1.history().len(), steps + 1, "one undo step");
    harness.state_mut().1.undo();
    assert_eq!((at(&harness, "trunk"), at(&harness, "segment")), (trunk, segment));

    // A comment from the canvas's menu, where it was right-clicked; dragged on.
    let spot = empty_spot(&harness);
    harness.hover_at(spot);
    harness.run_steps(1);
    let (secondary, none) = (egui::PointerButton::Secondary, egui::Modifiers::NONE);
    harness.event(egui::Event::PointerButton { pos: spot, button: secondary, pressed: true, modifiers: none });
    harness.event(egui::Event::PointerButton { pos: spot, button: secondary, pressed: false, modifiers: none });
    harness.run_steps(2);
    harness.get_by_label("Add comment").click();
    harness.run_steps(3);
    let comment = harness.state().1.graph().comments.first().cloned().expect("a comment");
    // At the click, in graph space (from where the root is drawn, at 0, 0: its
    // drawn box starts a few units from its position).
    let root = harness.state().0.node_rect("root").unwrap().min;
    let clicked = egui::Pos2::ZERO + (spot - root) / zoom;
    let placed = egui::pos2(comment.position[0], comment.position[1]);
    assert!(placed.distance(clicked) < 12.0, "placed at the click: {placed:?}, clicked {clicked:?}");
    let note = recorded(&harness.ctx, &format!("comment/{}", comment.id));
    drag_moving_first(&mut harness, note.center(), note.center() - egui::vec2(200.0, 100.0), 20.0);
    assert_eq!(harness.state().0.node_rect("root").unwrap().min, root, "the canvas did not pan");
    let now = harness.state().1.graph().comments[0].position;
    let by = egui::vec2(now[0] - comment.position[0], now[1] - comment.position[1]) * zoom;
    assert!((by + egui::vec2(200.0, 100.0)).length() < 2.0, "the comment moved by {by:?}");
}

/// The properties panel in a harness, with `node` of an example selected.
fn properties_harness(e: Editor, node: &str) -> Harness<'static, Editor> {
    let mut e = e;
    e.selection_mut().select_only(node);
    let mut harness = Harness::builder()
        .with_size(egui::vec2(420.0, 800.0))
        .build_ui_state(|ui, editor: &mut Editor| greeble_editor::properties::show(ui, editor), e);
    harness.run_steps(2);
    harness
}

#[test]
fn counts_are_whole_numbers_and_up_is_a_direction() {
    let mut harness = properties_harness(editor("paper-fig3.json"), "cube-segment");
    harness.get_by_value("4");
    assert!(harness.query_by_value("4.00").is_none(), "no decimals on a count");
    harness.get_by_label("h (-1 to 1)");
    // Up: the paper's +X is marked, and a preset sets the direction in one step.
    harness.get_by_label("-Z").click();
    harness.run_steps(2);
    let up = match &harness.state().document().graph.node("cube-segment").unwrap().kind {
        NodeKind::Detail(d) => d.up.components().map(greeble_graph::Num::as_const),
        other => panic!("{other:?}"),
    };
    assert_eq!(up, [Some(0.0), Some(0.0), Some(-1.0)]);
    assert_eq!(harness.state().history().undo_label(), Some("edit cube-segment"));
}

#[test]
fn an_expression_that_does_not_read_is_an_error_until_it_is_fixed() {
    let mut harness = properties_harness(editor("paper-fig3.json"), "cube-segment");
    harness.state_mut().evaluate_if_stale(|| 0.0);
    let field = harness.get(By::new().role(Role::TextInput).value("height"));
    field.focus();
    harness.run_steps(1);
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    harness.get(By::new().role(Role::TextInput).value("height")).type_text("0.2 *");
    harness.run_steps(2);
    let editor = harness.state();
    let errors: Vec<String> = editor.problems().iter().filter(|p| p.is_error()).map(|p| p.to_string()).collect();
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert!(errors[0].contains("node `cube-segment`") && errors[0].contains("it ends after `*`"), "{}", errors[0]);
    let reason = editor.stale_reason().expect("the viewport says it shows the value before");
    assert!(reason.starts_with("Showing the value before the edit: cubeSegment: h (-1 to 1): "), "{reason}");
    let kept = match &editor.document().graph.node("cube-segment").unwrap().kind {
        NodeKind::Detail(d) => format!("{:?}", d.selection),
        other => panic!("{other:?}"),
    };
    assert!(kept.contains("height"), "the document keeps the last expression that read: {kept}");
    // Finishing the expression applies it and clears the error.
    harness.get(By::new().role(Role::TextInput).value("0.2 *")).type_text(" height");
    harness.run_steps(2);
    assert!(harness.state().problems().is_empty(), "{:?}", harness.state().problems());
    assert_eq!(harness.state().stale_reason(), None);
}

#[test]
fn a_random_nodes_weights_name_their_wires() {
    let json = r#"{"format":"greeble","version":2,"nodes":[
        {"id":"root","kind":"root"},
        {"id":"pick","kind":"random","weights":[1,3]},
        {"id":"a","kind":"detail","name":"Bolt","shape":"cube","selection":{"kind":"centre"}},
        {"id":"b","kind":"detail","name":"Vent","shape":"sphere","selection":{"kind":"centre"}}],
      "wires":[{"from":"root","to":"pick"},{"from":"pick","to":"a"},{"from":"pick","to":"b"}]}"#;
    let harness = properties_harness(Editor::new(Document::from_json(json).unwrap()), "pick");
    harness.get_by_label("weight → Bolt");
    harness.get_by_label("weight → Vent");
    harness.get_by(|node| node.value().is_some_and(|v| v.parse::<f64>() == Ok(3.0)));
}

#[test]
fn the_roots_properties_edit_the_settings_undoably() {
    let mut harness = properties_harness(editor("paper-fig3.json"), "root");
    let before = harness.state().document().settings.seed;
    assert_ne!(before, 42);
    assert!(harness.query_by_label("This node has no parameters.").is_none());
    let seed = recorded(&harness.ctx, "settings/seed").center();
    harness.hover_at(seed);
    harness.run_steps(1);
    let (button, modifiers) = (egui::PointerButton::Primary, egui::Modifiers::NONE);
    harness.event(egui::Event::PointerButton { pos: seed, button, pressed: true, modifiers });
    harness.event(egui::Event::PointerButton { pos: seed, button, pressed: false, modifiers });
    harness.run_steps(2);
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    harness.event(egui::Event::Text("42".into()));
    harness.run_steps(1);
    harness.key_press(egui::Key::Enter);
    harness.run_steps(2);
    assert_eq!(harness.state().document().settings.seed, 42);
    assert_eq!(harness.state().history().undo_label(), Some("settings"));
    harness.state_mut().undo();
    assert_eq!(harness.state().document().settings.seed, before);
}

#[test]
fn an_imported_mesh_is_in_the_library_and_placed_from_it_and_deleting_it_asks_for_a_replacement() {
    let mut e = editor("paper-fig3.json");
    let hull = std::fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/kit/hull.glb")).unwrap();
    let added = e.import_mesh("hull.glb", &hull, greeble_import::Grouping::WholeFile).unwrap();
    assert_eq!(added, ["hull (282 triangles)"]);
    assert!(e.history().undo_label().unwrap().starts_with("import"), "the import is one undoable step");
    e.undo();
    assert!(e.document().assets.is_empty());
    e.redo();
    assert_eq!(e.document().assets.len(), 1);
    assert!(
        e.import_mesh("broken.glb", b"glTF junk", greeble_import::Grouping::WholeFile)
            .unwrap_err()
            .contains("unchanged")
    );
    e.selection_mut().select_only("trunk");
    let thumbnails = std::collections::HashMap::new();
    let mut harness = Harness::builder()
        .with_size(egui::vec2(400.0, 600.0))
        .build_ui_state(move |ui, editor: &mut Editor| greeble_editor::library::show(ui, editor, &thumbnails), e);
    harness.run_steps(1);
    harness.get_by_label("282 triangles, from hull.glb");
    harness.get_all_by_label("Add").next().expect("the mesh's Add button").click();
    harness.run_steps(2);
    let doc = harness.state().document().clone();
    let placed = doc.graph.nodes.last().unwrap();
    assert!(
        matches!(&placed.kind, NodeKind::Detail(d) if d.shape == greeble_graph::ShapeRef::Mesh("hull".into())),
        "{placed:?}"
    );
    assert!(doc.graph.wires.iter().any(|w| w.from == "trunk" && w.to == placed.id));
    // In use: the delete button asks what its details should place instead.
    harness.get_by_label("🗑…").click();
    harness.run_steps(2);
    harness.get_by_label("cube").click();
    harness.run_steps(2);
    let doc = harness.state().document();
    assert!(doc.assets.is_empty());
    let placed = doc.graph.node(&placed.id).unwrap();
    assert!(matches!(&placed.kind, NodeKind::Detail(d) if d.shape == greeble::Shape::Cube.into()));
}

/// A library of thousands of subgraphs (a document of a few megabytes)
/// draws the rows in view only, and keeps the others' room, so that the
/// scroll bar is as long as the list and scrolling brings its end in view.
#[test]
fn a_library_of_thousands_draws_the_rows_in_view() {
    let mut doc = Document::from_json(EXAMPLES.iter().find(|(n, _)| *n == "paper-fig3.json").unwrap().1).unwrap();
    let template = Document::from_json(EXAMPLES.iter().find(|(n, _)| *n == "greebled-tower.json").unwrap().1)
        .unwrap()
        .subgraphs
        .remove(0);
    for k in 0..5000 {
        doc.subgraphs.push(greeble_graph::Subgraph {
            id: format!("s{k}"),
            name: format!("Subgraph {k}"),
            ..template.clone()
        });
    }
    let state = (Editor::new(doc), 0.0f32);
    let mut harness = Harness::builder().with_size(egui::vec2(300.0, 700.0)).build_ui_state(
        |ui, (editor, height): &mut (Editor, f32)| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                *height = ui
                    .scope(|ui| greeble_editor::library::show(ui, editor, &Default::default()))
                    .response
                    .rect
                    .height();
            });
        },
        state,
    );
    harness.run_steps(2);
    // The rows drawn since the last look (a step may run several passes).
    let drawn = |harness: &Harness<'_, (Editor, f32)>| -> std::collections::BTreeSet<String> {
        greeble_editor::layout::take(&harness.ctx)
            .into_iter()
            .filter_map(|(name, _)| {
                name.strip_prefix("library/").and_then(|n| n.strip_suffix("/name")).map(str::to_owned)
            })
            .collect()
    };
    harness.run_steps(1);
    let first = drawn(&harness);
    assert!(first.contains("s0") && first.len() < 40, "{} rows drawn: {first:?}", first.len());
    let height = harness.state().1;
    assert!(height > 5000.0 * 40.0, "the list keeps every row's room: {height}");
    // Scrolled to its end, the last rows are drawn, and only those.
    harness.hover_at(egui::pos2(150.0, 350.0));
    harness.event(egui::Event::MouseWheel {
        phase: egui::TouchPhase::Move,
        unit: egui::MouseWheelUnit::Page,
        delta: egui::vec2(0.0, -100_000.0),
        modifiers: egui::Modifiers::NONE,
    });
    harness.run_steps(3);
    harness.run_steps(1);
    let last = drawn(&harness);
    assert!(last.contains("s4999") && last.len() < 40, "{} rows drawn: {last:?}", last.len());
}

/// A random node picking among thousands lists their weights by the rows in
/// view only (with the names looked up once, not once per weight).
#[test]
fn a_random_node_of_thousands_of_alternatives_lists_the_weights_in_view() {
    let doc = Document::from_json(&greeble_fuzz::hostile::wide_random(5000)).unwrap();
    let mut e = Editor::new(doc);
    e.selection_mut().select_only("pick");
    let mut harness = Harness::builder().with_size(egui::vec2(300.0, 700.0)).build_ui_state(
        |ui, editor: &mut Editor| {
            egui::ScrollArea::vertical().show(ui, |ui| greeble_editor::properties::show(ui, editor));
        },
        e,
    );
    harness.run_steps(2);
    greeble_editor::layout::take(&harness.ctx);
    harness.run_steps(1);
    // The weights' fields, by their place among the node's wires.
    let weights: std::collections::BTreeSet<usize> = greeble_editor::layout::take(&harness.ctx)
        .into_iter()
        .filter_map(|(name, _)| name.strip_prefix("field/w").and_then(|i| i.parse().ok()))
        .collect();
    assert!(weights.contains(&0) && weights.len() < 60, "{} weights drawn: {weights:?}", weights.len());
    harness.get_by_label("weight → a0");
}
