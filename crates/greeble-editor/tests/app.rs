//! The whole app in a harness (no GPU: the viewport says so), for what
//! only the app's arrangement of panels and areas decides.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a test: a failure is a bug to see, with its message")]

use eframe::egui;
use egui_kittest::Harness;
use greeble_editor::app::App;

/// Where the app drew each of `names` in the frame just run.
fn drawn<const N: usize>(harness: &Harness<'static, App>, names: [&str; N]) -> [egui::Rect; N] {
    let layout = greeble_editor::layout::take(&harness.ctx);
    names.map(|name| {
        layout.iter().rev().find(|(n, _)| n == name).map(|(_, r)| *r).unwrap_or_else(|| panic!("{name} was drawn"))
    })
}

fn press(harness: &mut Harness<'static, App>, pos: egui::Pos2, pressed: bool, modifiers: egui::Modifiers) {
    harness.event(egui::Event::PointerButton { pos, button: egui::PointerButton::Primary, pressed, modifiers });
}

fn click(harness: &mut Harness<'static, App>, at: egui::Pos2, modifiers: egui::Modifiers) {
    harness.hover_at(at);
    harness.run_steps(1);
    harness.event(egui::Event::ModifiersChanged(modifiers));
    press(harness, at, true, modifiers);
    press(harness, at, false, modifiers);
    harness.event(egui::Event::ModifiersChanged(egui::Modifiers::NONE));
    harness.run_steps(3);
}

#[test]
fn dragging_a_frames_title_moves_its_nodes_and_not_the_canvas() {
    let mut harness = Harness::builder().with_size(egui::vec2(1280.0, 720.0)).build_eframe(|cc| App::new(cc));
    harness.run_steps(8);
    frame_core_and_root(&mut harness);
    let [title, core, root, deck] = drawn(&harness, ["frame/frame-1", "node/core", "node/root", "node/deck"]);
    let from = title.center();
    harness.hover_at(from);
    harness.run_steps(1);
    press(&mut harness, from, true, egui::Modifiers::NONE);
    harness.run_steps(1);
    for k in 1..=8 {
        harness.hover_at(from + egui::vec2(5.0, 10.0) * k as f32);
        harness.run_steps(1);
    }
    press(&mut harness, from + egui::vec2(40.0, 80.0), false, egui::Modifiers::NONE);
    harness.run_steps(4);
    let [moved_core, moved_root, moved_deck] = drawn(&harness, ["node/core", "node/root", "node/deck"]);
    assert_eq!(moved_deck.min, deck.min, "the canvas did not pan");
    assert!((moved_core.min - core.min - egui::vec2(40.0, 80.0)).length() < 1.0, "{core:?} -> {moved_core:?}");
    assert!((moved_root.min - root.min - egui::vec2(40.0, 80.0)).length() < 1.0, "{root:?} -> {moved_root:?}");
}

/// Frames the nodes `core` and `root` (click, shift-click, Ctrl+J).
fn frame_core_and_root(harness: &mut Harness<'static, App>) {
    let [core] = drawn(harness, ["node/core"]);
    click(harness, core.center(), egui::Modifiers::NONE);
    let [root] = drawn(harness, ["node/root"]);
    click(harness, root.center(), egui::Modifiers::SHIFT);
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::J);
    harness.run_steps(4);
}

/// Presses at `from`, moves by `by` in eight steps, releases.
fn drag(harness: &mut Harness<'static, App>, from: egui::Pos2, by: egui::Vec2) {
    harness.hover_at(from);
    harness.run_steps(1);
    press(harness, from, true, egui::Modifiers::NONE);
    harness.run_steps(1);
    for k in 1..=8 {
        harness.hover_at(from + by * k as f32 / 8.0);
        harness.run_steps(1);
    }
    press(harness, from + by, false, egui::Modifiers::NONE);
    harness.run_steps(4);
}

#[test]
fn a_window_over_a_frames_title_is_above_it_and_takes_the_press() {
    let mut harness = Harness::builder().with_size(egui::vec2(1280.0, 720.0)).build_eframe(|cc| App::new(cc));
    harness.run_steps(8);
    frame_core_and_root(&mut harness);
    let [edit] = drawn(&harness, ["menu/Edit"]);
    click(&mut harness, edit.center(), egui::Modifiers::NONE);
    let [entry] = drawn(&harness, ["menu/Edit/Variations"]);
    click(&mut harness, entry.center(), egui::Modifiers::NONE);
    let [title, core] = drawn(&harness, ["frame/frame-1", "node/core"]);
    // Drag the window by its title bar so that its body covers the frame's title.
    let window = harness.ctx.memory(|m| m.area_rect(egui::Id::new("variations"))).expect("the window is open");
    let grip = window.min + egui::vec2(60.0, 12.0);
    drag(&mut harness, grip, title.center() - egui::vec2(0.0, 60.0) - grip);
    let window = harness.ctx.memory(|m| m.area_rect(egui::Id::new("variations"))).unwrap();
    assert!(window.contains(title.center()), "the window {window:?} covers the title {title:?}");
    let top = harness.ctx.layer_id_at(title.center()).expect("something is drawn there");
    assert_eq!(top.id, egui::Id::new("variations"), "the window is drawn above the frame's title");
    // A drag where the title is, under the window, does not move the frame.
    drag(&mut harness, title.center(), egui::vec2(30.0, 40.0));
    let [title_after, core_after] = drawn(&harness, ["frame/frame-1", "node/core"]);
    assert_eq!(core_after.min, core.min, "the framed nodes stayed");
    assert_eq!(title_after.min, title.min);
}

#[test]
fn the_variations_window_makes_the_commands_variants_off_the_ui_thread_and_adopting_one_is_one_undo_step() {
    let mut harness = Harness::builder().with_size(egui::vec2(1280.0, 720.0)).build_eframe(|cc| App::new(cc));
    harness.run_steps(8);
    let original = harness.state().editor().document().clone();
    let [edit] = drawn(&harness, ["menu/Edit"]);
    click(&mut harness, edit.center(), egui::Modifiers::NONE);
    let [entry] = drawn(&harness, ["menu/Edit/Variations"]);
    click(&mut harness, entry.center(), egui::Modifiers::NONE);
    // The variants arrive as the evaluation threads answer.
    let count = harness.state().gallery().settings.count;
    for _ in 0..600 {
        if harness.state().gallery().generations.first().is_some_and(|g| g.made() == count) {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
        harness.run_steps(1);
    }
    let generation = &harness.state().gallery().generations[0];
    assert_eq!(generation.made(), count, "every variant is made");
    // The same variants as `greeble variations` with the generation's settings.
    let expected =
        greeble_graph::variations::variations(std::slice::from_ref(&original), &generation.settings).unwrap();
    for (k, variant) in expected.iter().enumerate() {
        let made = harness.state().gallery().made(0, k).unwrap();
        assert_eq!(made.document.to_json(), variant.document.to_json(), "variant {}", k + 1);
    }
    // Hovering a variant previews it in the viewport; clicking adopts it, as one undo step.
    harness.run_steps(2);
    let [tile] = drawn(&harness, ["variations/variant/3"]);
    harness.hover_at(tile.center());
    harness.run_steps(2);
    let previewed = harness.state().gallery().preview().map(|s| s.revision);
    assert_eq!(previewed, harness.state().gallery().made(0, 2).map(|m| m.snapshot.revision), "variant 3 previewed");
    click(&mut harness, tile.center(), egui::Modifiers::NONE);
    assert_eq!(harness.state().editor().document(), &expected[2].document, "variant 3 adopted");
    assert_eq!(harness.state().editor().history().undo_label(), Some("adopt variant 3"));
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run_steps(3);
    assert_eq!(harness.state().editor().document(), &original, "undo takes it back");
}
