//! The menu bar: File, Examples, Edit, Help, the view options, and the
//! document's name.

use eframe::egui::{self, Ui};

use super::App;
use crate::examples::EXAMPLES;
use crate::layout;

/// A menu entry, recorded in the layout as `menu/<path>`.
fn item(ui: &mut Ui, path: &str, button: egui::Button<'_>) -> egui::Response {
    let response = ui.add(button);
    layout::record(ui.ctx(), format!("menu/{path}"), response.rect);
    response
}
#[cfg(target_arch = "wasm32")]
use crate::files;

impl App {
    pub(super) fn menu_bar(&mut self, ui: &mut Ui) {
        egui::MenuBar::new().ui(ui, |ui| {
            let file = ui.menu_button("File", |ui| self.file_menu(ui));
            layout::record(ui.ctx(), "menu/File", file.response.rect);
            let examples = ui.menu_button("Examples", |ui| {
                for (name, text) in EXAMPLES {
                    let stem = name.trim_end_matches(".json");
                    if item(ui, &format!("Examples/{stem}"), egui::Button::new(stem)).clicked() {
                        self.open(name, text.as_bytes());
                        ui.close();
                    }
                }
            });
            layout::record(ui.ctx(), "menu/Examples", examples.response.rect);
            let edit = ui.menu_button("Edit", |ui| self.edit_menu(ui));
            layout::record(ui.ctx(), "menu/Edit", edit.response.rect);
            let help = ui.menu_button("Help", |ui| {
                if item(ui, "Help/Keyboard shortcuts", egui::Button::new("Keyboard shortcuts").shortcut_text("?"))
                    .clicked()
                {
                    self.show_shortcuts = true;
                    ui.close();
                }
            });
            layout::record(ui.ctx(), "menu/Help", help.response.rect);
            ui.separator();
            self.viewport.options(ui);
            ui.separator();
            self.title(ui);
        });
    }

    fn file_menu(&mut self, ui: &mut Ui) {
        if item(ui, "File/New", egui::Button::new("New")).clicked() {
            self.open_document(greeble_graph::Document::new("Untitled"), "a new document");
            ui.close();
        }
        if item(ui, "File/Open", egui::Button::new("Open…").shortcut_text("Ctrl+O")).clicked() {
            self.pick_file();
            ui.close();
        }
        if item(ui, "File/Save", egui::Button::new("Save").shortcut_text("Ctrl+S")).clicked() {
            self.save();
            ui.close();
        }
        let import = item(ui, "File/ImportMesh", egui::Button::new("Import mesh…"));
        if import
            .on_hover_text("add a .glb, .gltf or .obj file's meshes as assets (or drop the file onto the window)")
            .clicked()
        {
            self.pick_mesh();
            ui.close();
        }
        if item(ui, "File/Export", egui::Button::new("Export…")).clicked() {
            self.export_dialog = Some(self.export_dialog.unwrap_or_default());
            ui.close();
        }
        ui.separator();
        #[cfg(target_arch = "wasm32")]
        {
            let import = item(ui, "File/Import", egui::Button::new("Import subgraphs…"));
            if import.on_hover_text("add another Greeble file's subgraphs to the library").clicked() {
                files::pick(&self.imports, ui.ctx(), ".json,application/json");
                ui.close();
            }
        }
        if item(ui, "File/Share", egui::Button::new("Copy share link")).clicked() {
            self.copy_share_link(ui.ctx());
            ui.close();
        }
    }

    /// The document's title, editable in place (it names saves and exports).
    fn title(&mut self, ui: &mut Ui) {
        let mut name = self.editor.document().name.clone();
        let field = ui.add(
            egui::TextEdit::singleline(&mut name)
                .char_limit(greeble_graph::MAX_TEXT_CHARS)
                .desired_width(180.0)
                .hint_text("Untitled")
                .font(egui::TextStyle::Button),
        );
        layout::record(ui.ctx(), "title", field.rect);
        let field = field.on_hover_text("the document's title: it names saved files and exports");
        if field.changed() {
            self.editor.apply_or_report(greeble_graph::Edit::SetDocumentName(name));
        }
    }

    fn edit_menu(&mut self, ui: &mut Ui) {
        let undo = self.editor.history().undo_label().map(|l| format!("Undo {l}"));
        if ui
            .add_enabled(undo.is_some(), egui::Button::new(undo.unwrap_or("Undo".into())).shortcut_text("Ctrl+Z"))
            .clicked()
        {
            self.editor.undo();
            ui.close();
        }
        let redo = self.editor.history().redo_label().map(|l| format!("Redo {l}"));
        let redo_button = egui::Button::new(redo.clone().unwrap_or("Redo".into())).shortcut_text("Ctrl+Shift+Z");
        if ui.add_enabled(redo.is_some(), redo_button).clicked() {
            self.editor.redo();
            ui.close();
        }
        ui.separator();
        if ui.add(egui::Button::new("Copy nodes").shortcut_text("Ctrl+C; paste with Ctrl+V")).clicked() {
            self.copy_nodes(ui.ctx(), false);
            ui.close();
        }
        ui.separator();
        if ui.add(egui::Button::new("Group into subgraph…").shortcut_text("Ctrl+G")).clicked() {
            self.open_group_dialog();
            ui.close();
        }
        if ui.add(egui::Button::new("Ungroup").shortcut_text("Ctrl+Shift+G")).clicked() {
            self.ungroup();
            ui.close();
        }
        if ui.add(egui::Button::new("Frame the selection").shortcut_text("Ctrl+J")).clicked() {
            let nodes = self.editor.selection().nodes().to_vec();
            self.editor.apply_or_report(greeble_graph::Edit::AddFrame { title: "Frame".into(), nodes });
            ui.close();
        }
        ui.separator();
        let variations = item(ui, "Edit/Variations", egui::Button::new("Variations…"));
        if variations.on_hover_text("a gallery of mutated versions of the document to pick from").clicked() {
            self.show_variations = true;
            if self.gallery.generations.is_empty() {
                self.vary_document();
            }
            ui.close();
        }
    }
}
