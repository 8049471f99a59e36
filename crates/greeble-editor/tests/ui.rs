//! The editor's panels driven like a person would, through egui_kittest:
//! keys, clicks and typing into widgets found by their labels, and the
//! document checked afterwards.

use eframe::egui;
use eframe::egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use greeble_editor::examples::EXAMPLES;
use greeble_editor::graph_view::GraphView;
use greeble_editor::state::Editor;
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
    assert!(matches!(&added.kind, NodeKind::Detail(d) if d.shape == greeble::Shape::Cylinder), "{added:?}");
    assert!(harness.state().1.history().undo_label().unwrap().starts_with("add"), "and it can be undone");
}

#[test]
fn typing_a_name_in_the_properties_changes_the_document() {
    let mut e = editor("paper-fig3.json");
    e.selected = Some("cube-segment".into());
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
    e.selected = Some("core".into());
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
    e.apply(greeble_editor::state::Edit::SetSettings(settings)).unwrap();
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
