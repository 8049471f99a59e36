//! The group dialog: the nodes to group, the subgraph's name, and which of
//! their numbers become exposed parameters (named for people, from the
//! node's name and the parameter; their values become the defaults).

use eframe::egui::{self, Key};
use greeble_graph::Edit;
use greeble_graph::refactor::{self, Exposed};

use super::App;
use crate::notices::Level;

pub(super) struct GroupDialog {
    ids: Vec<String>,
    name: String,
    choices: Vec<(Exposed, bool)>,
}

impl App {
    pub(super) fn open_group_dialog(&mut self) {
        let ids = self.editor.selection().nodes().to_vec();
        if ids.is_empty() {
            self.editor.notify(Level::Warning, "select the nodes to group first");
            return;
        }
        let choices = refactor::exposable(self.editor.graph(), &ids).into_iter().map(|e| (e, false)).collect();
        self.group_dialog = Some(GroupDialog { ids, name: "Group".into(), choices });
    }

    pub(super) fn group_dialog(&mut self, ctx: &egui::Context) {
        let Some(dialog) = &mut self.group_dialog else { return };
        let (mut confirm, mut cancel) = (false, false);
        // Below the menu bar, never over it, and tall enough for its list.
        let top = ctx.content_rect().top() + 40.0;
        egui::Window::new("Group into a subgraph")
            .collapsible(false)
            .resizable(true)
            .default_pos(egui::pos2(ctx.content_rect().center().x - 180.0, top))
            .constrain_to(ctx.content_rect().with_min_y(top - 8.0))
            .show(ctx, |ui| {
                ui.label(format!("{} node(s): {}", dialog.ids.len(), dialog.ids.join(", ")));
                ui.horizontal(|ui| {
                    ui.label("name");
                    ui.add(egui::TextEdit::singleline(&mut dialog.name).char_limit(greeble_graph::MAX_TEXT_CHARS));
                });
                ui.label("Expose as parameters (their values become the defaults):");
                egui::ScrollArea::vertical().max_height(260.0).show(ui, |ui| {
                    for (exposed, checked) in &mut dialog.choices {
                        ui.horizontal(|ui| {
                            ui.checkbox(checked, format!("{} {}", exposed.node, exposed.label));
                            if *checked {
                                ui.add(
                                    egui::TextEdit::singleline(&mut exposed.name)
                                        .char_limit(greeble_graph::MAX_TEXT_CHARS),
                                );
                            }
                        });
                    }
                });
                ui.horizontal(|ui| {
                    confirm = ui.button("Group").clicked();
                    cancel = ui.button("Cancel").clicked();
                });
                confirm |= ui.input(|i| i.key_pressed(Key::Enter));
                cancel |= ui.input(|i| i.key_pressed(Key::Escape));
            });
        if confirm {
            let exposed = dialog.choices.iter().filter(|(_, c)| *c).map(|(e, _)| e.clone()).collect();
            let name = dialog.name.clone();
            let edit = Edit::Group { ids: dialog.ids.clone(), name: name.clone(), exposed };
            if self.editor.apply_or_report(edit) {
                self.editor.notify(Level::Info, format!("grouped into \"{name}\" (in the library)"));
                self.group_dialog = None;
            }
        } else if cancel {
            self.group_dialog = None;
        }
    }

    /// The dialogs over the window: grouping, and natively the Open path.
    pub(super) fn dialogs(&mut self, ctx: &egui::Context) {
        self.group_dialog(ctx);
        self.open_dialog(ctx);
        self.import_dialog(ctx);
        self.export_dialog(ctx);
        let Some(path) = &mut self.open_path else { return };
        let (mut open, mut cancel) = (None, false);
        let window = egui::Window::new("Open a document")
            .collapsible(false)
            .anchor(egui::Align2::CENTER_CENTER, egui::Vec2::ZERO);
        window.show(ctx, |ui| {
            ui.label(
                "Path of a .json document, or of a .glb, .gltf or .obj mesh to import (or drop one onto the window):",
            );
            ui.text_edit_singleline(path);
            ui.horizontal(|ui| {
                if ui.button("Open").clicked() {
                    open = Some(path.clone());
                }
                cancel = ui.button("Cancel").clicked();
            });
        });
        if let Some(path) = open {
            match std::fs::read(&path) {
                Ok(bytes) => self.open(&path, &bytes),
                Err(e) => self.editor.notify(Level::Error, format!("Cannot read {path}: {e}")),
            }
            self.open_path = None;
        } else if cancel {
            self.open_path = None;
        }
    }
}
