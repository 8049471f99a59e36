//! The shortcuts overlay: every key and gesture the editor answers, by the
//! area it works in. `?` or F1 (or Help › Keyboard shortcuts) opens it;
//! the same key, Escape or its Close button closes it.

use eframe::egui::{self, Key};

use super::App;
use crate::layout;

/// What each area answers: (area, [(keys, what they do)]).
pub const SHORTCUTS: [(&str, &[(&str, &str)]); 3] = [
    (
        "Node editor (pointer over it)",
        &[
            ("Shift+A, Tab or Space", "add a node (type to search, Enter takes the first)"),
            ("drag a wire onto empty space", "add a node that takes the wire, wired"),
            ("click, Shift/Ctrl+click", "select a node, add or remove one"),
            ("Shift+drag on empty space", "select the nodes in a box (Ctrl: remove them)"),
            ("X or Delete", "delete the selected nodes"),
            ("Shift+D", "duplicate the selected nodes"),
            ("Ctrl+J", "put the selected nodes in a frame (drag its title to move them)"),
            ("right-click empty space", "add a node or a comment there"),
            ("Home", "fit the whole graph in view"),
            ("right-click a pin", "remove its wires"),
            ("drag empty space, scroll", "pan"),
            ("Ctrl+scroll, pinch", "zoom"),
        ],
    ),
    (
        "Viewport",
        &[
            ("drag", "orbit"),
            ("right or middle drag, Shift+drag", "pan"),
            ("scroll, pinch", "zoom"),
            ("click an instance", "select the node that placed it"),
            ("F", "frame everything placed"),
        ],
    ),
    (
        "Anywhere",
        &[
            ("Ctrl+Z, Ctrl+Shift+Z or Ctrl+Y", "undo, redo"),
            ("Ctrl+C, Ctrl+X, Ctrl+V", "copy, cut, paste nodes (as JSON)"),
            ("Ctrl+G, Ctrl+Shift+G", "group the selection into a subgraph, ungroup an instance"),
            ("Ctrl+S, Ctrl+O", "save, open"),
            ("? or F1", "this list"),
        ],
    ),
];

impl App {
    /// Opens or closes the overlay on `?` or F1 (not while a field takes the keys).
    pub(super) fn shortcuts_key(&mut self, ctx: &egui::Context) {
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        let toggle = ctx.input(|i| {
            i.key_pressed(Key::F1) || i.events.iter().any(|e| matches!(e, egui::Event::Text(t) if t == "?"))
        });
        if toggle {
            self.show_shortcuts = !self.show_shortcuts;
        } else if self.show_shortcuts && ctx.input(|i| i.key_pressed(Key::Escape)) {
            self.show_shortcuts = false;
        }
    }

    /// The overlay, while it is open.
    pub(super) fn shortcuts_overlay(&mut self, ctx: &egui::Context) {
        if !self.show_shortcuts {
            return;
        }
        let mut close = false;
        let window = egui::Window::new("Keyboard shortcuts")
            .id(egui::Id::new("shortcuts"))
            .collapsible(false)
            .resizable(false)
            .anchor(egui::Align2::CENTER_CENTER, egui::Vec2::ZERO);
        let shown = window.show(ctx, |ui| {
            for (area, keys) in SHORTCUTS {
                ui.strong(area);
                egui::Grid::new(area).num_columns(2).spacing([24.0, 4.0]).show(ui, |ui| {
                    for (keys, what) in keys {
                        ui.monospace(*keys);
                        ui.label(*what);
                        ui.end_row();
                    }
                });
                ui.add_space(8.0);
            }
            let button = ui.button("Close");
            layout::record(ui.ctx(), "shortcuts/close", button.rect);
            close = button.clicked();
        });
        if let Some(shown) = shown {
            layout::record(ctx, "shortcuts", shown.response.rect);
        }
        if close {
            self.show_shortcuts = false;
        }
    }
}
