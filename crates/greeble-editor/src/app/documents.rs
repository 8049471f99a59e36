//! Documents in and out of the app: opening files and share links (an
//! undoable step; a bad one changes nothing), importing another file's
//! subgraphs, saving, exporting and copying a share link.

use eframe::egui;
use greeble_graph::Edit;

use super::App;
use crate::export::{self, ExportOptions};
use crate::files;
use crate::layout;
use crate::notices::Level;

/// A mesh file of several meshes, waiting for the artist to say whether it
/// is one asset or one per mesh.
pub(super) struct PendingImport {
    name: String,
    bytes: Vec<u8>,
    meshes: usize,
}

/// A document waiting for the artist's answer before it opens.
pub(super) struct PendingOpen {
    document: greeble_graph::Document,
    name: String,
}

/// A dialog's widget, recorded in the layout under `name` for automation.
fn named(name: &str, response: egui::Response) -> egui::Response {
    layout::record(&response.ctx, name, response.rect);
    response
}

impl App {
    /// Opens a document from bytes, or imports a mesh file (`.glb`, `.gltf`,
    /// `.obj`) into the current one; on failure what was there stays and a
    /// message says why.
    pub(super) fn open(&mut self, name: &str, bytes: &[u8]) {
        if greeble_import::Format::from_file_name(name).is_some() {
            self.import_mesh(name, bytes);
            return;
        }
        let text = match std::str::from_utf8(bytes) {
            Ok(text) => text,
            Err(_) => {
                let message = format!("Cannot open {name}: the file is not UTF-8 text. Your document is unchanged.");
                self.editor.notify(Level::Error, message);
                return;
            }
        };
        match greeble_graph::Document::from_json(text) {
            Ok(document) => self.open_document(document, name),
            Err(e) => {
                self.editor.notify(Level::Error, format!("Cannot open {name}: {e}. Your document is unchanged."));
            }
        }
    }

    /// Opens `document` (named `name` for people) in place of the current
    /// one, as an undoable step; asks first when the current one has
    /// unsaved changes.
    pub(super) fn open_document(&mut self, document: greeble_graph::Document, name: &str) {
        if self.editor.has_unsaved_changes() {
            self.pending_open = Some(PendingOpen { document, name: name.to_owned() });
            return;
        }
        self.replace_document(document, name);
    }

    fn replace_document(&mut self, document: greeble_graph::Document, name: &str) {
        self.editor.replace(document, &format!("open {name}"));
        self.editor.mark_saved();
        self.editor.notify(Level::Info, format!("opened {name} (Ctrl+Z goes back)"));
        self.viewport.frame_next_evaluation();
        self.graph.frame_readably();
    }

    /// Asks for a file to open (the browser's picker; natively a path).
    pub(super) fn pick_file(&mut self) {
        #[cfg(target_arch = "wasm32")]
        files::pick(&self.inbox, &self.repaint, ".json,application/json");
        #[cfg(not(target_arch = "wasm32"))]
        {
            self.open_path = Some(String::new());
        }
    }

    /// The question before opening over unsaved changes.
    pub(super) fn open_dialog(&mut self, ctx: &egui::Context) {
        let Some(pending) = &self.pending_open else { return };
        let (mut open, mut save_first, mut cancel) = (false, false, false);
        let current = self.editor.document().name.clone();
        egui::Window::new("Open over unsaved changes?")
            .collapsible(false)
            .resizable(false)
            .anchor(egui::Align2::CENTER_CENTER, egui::Vec2::ZERO)
            .show(ctx, |ui| {
                ui.label(format!(
                    "\"{current}\" has changes that are not saved. Opening {} replaces it in this tab; Ctrl+Z brings it back.",
                    pending.name
                ));
                ui.horizontal(|ui| {
                    open = named("open-dialog/Open", ui.button("Open")).clicked();
                    save_first = named("open-dialog/Save", ui.button("Save, then open")).clicked();
                    cancel = named("open-dialog/Cancel", ui.button("Cancel")).clicked();
                });
                cancel |= ui.input(|i| i.key_pressed(egui::Key::Escape));
            });
        if save_first {
            self.save();
        }
        if (open || save_first)
            && let Some(PendingOpen { document, name }) = self.pending_open.take()
        {
            self.replace_document(document, &name);
        } else if cancel {
            self.pending_open = None;
            self.editor.notify(Level::Info, "nothing opened; your document is as it was");
        }
    }

    /// The export dialog: the CLI's choices, and which readers need which.
    pub(super) fn export_dialog(&mut self, ctx: &egui::Context) {
        use crate::export::Format;
        use greeble_gltf::gltf::{Layout, Materials};
        let Some(mut options) = self.export_dialog else { return };
        let (mut export, mut cancel) = (false, false);
        let stem = export::file_stem(&self.editor.document().name);
        let export_window = egui::Window::new("Export")
            .collapsible(false)
            .resizable(false)
            .anchor(egui::Align2::CENTER_CENTER, egui::Vec2::ZERO);
        export_window.show(ctx, |ui| {
            ui.strong("Format");
            named("export/format/glb", ui.radio_value(&mut options.format, Format::Glb, format!("GLB ({stem}.glb)")))
                .on_hover_text("one binary file: three.js, Babylon.js, Godot, Unity, Unreal and Blender open it");
            named("export/format/gltf", ui.radio_value(&mut options.format, Format::Gltf, format!("glTF ({stem}.gltf + {stem}.bin)")))
                .on_hover_text("JSON and a binary buffer beside it: the same content, readable and diffable");
            named("export/format/maya", ui.radio_value(&mut options.format, Format::Maya, format!("Maya script ({stem}.py)")))
                .on_hover_text("the paper's output: run it in Maya's Script Editor, it defines generate()");
            if options.format != Format::Maya {
                ui.separator();
                ui.strong("Layout");
                named("export/layout/instanced", ui.radio_value(&mut options.layout, Layout::Instanced, "instanced (small; EXT_mesh_gpu_instancing)")).on_hover_text(
                    "three.js, Babylon.js and Blender 4.2+ read the instancing extension; readers without it (Blender 3.x) show only the meshes at the origin",
                );
                named("export/layout/nodes", ui.radio_value(&mut options.layout, Layout::Nodes, "one node per placement (any reader)"))
                    .on_hover_text("every reader, Blender 3.x included; larger and slower for many placements");
                ui.separator();
                ui.strong("Colours");
                named("export/colours/material", ui.radio_value(&mut options.materials, Materials::FromDocument, "the nodes' materials"));
                named("export/colours/shape", ui.radio_value(&mut options.materials, Materials::PerShape, "by shape"));
                named("export/colours/depth", ui.radio_value(&mut options.materials, Materials::PerDepth, "by depth"));
            }
            let assets = &self.editor.document().assets;
            if !assets.is_empty() {
                ui.separator();
                ui.strong("Units");
                named("export/units/greeble", ui.radio_value(&mut options.units_of, None, "Greeble's (as the viewport shows)"));
                for (k, asset) in assets.iter().enumerate() {
                    let label = format!("those of {}'s file (lines up with {})", asset.name, if asset.source.is_empty() { "it" } else { &asset.source });
                    named(&format!("export/units/{}", asset.id), ui.radio_value(&mut options.units_of, Some(k), label))
                        .on_hover_text("the export is moved and scaled so that this mesh sits exactly where it is in the file it came from");
                }
            }
            ui.separator();
            ui.horizontal(|ui| {
                export = named("export/Export", ui.button("Export")).clicked();
                cancel = named("export/Cancel", ui.button("Cancel")).clicked();
            });
            export |= ui.input(|i| i.key_pressed(egui::Key::Enter));
            cancel |= ui.input(|i| i.key_pressed(egui::Key::Escape));
        });
        self.export_dialog = Some(options);
        if export {
            self.export_dialog = None;
            self.export(&options);
        } else if cancel {
            self.export_dialog = None;
        }
    }

    /// Imports a mesh file; a file of several meshes asks first whether
    /// they are one asset (a hull in parts) or one each (a kit).
    pub(super) fn import_mesh(&mut self, name: &str, bytes: &[u8]) {
        let meshes = greeble_import::read(name, bytes, greeble_import::Grouping::PerMesh).map_or(1, |m| m.len());
        if meshes > 1 {
            self.pending_import = Some(PendingImport { name: name.to_owned(), bytes: bytes.to_vec(), meshes });
            return;
        }
        self.finish_import(name, bytes, greeble_import::Grouping::WholeFile);
    }

    fn finish_import(&mut self, name: &str, bytes: &[u8], grouping: greeble_import::Grouping) {
        let short = name.rsplit(['/', '\\']).next().unwrap_or(name).to_owned();
        match self.editor.import_mesh(&short, bytes, grouping) {
            Ok(added) if added.is_empty() => {
                self.editor.notify(Level::Info, format!("{short}: the document already has these meshes"));
            }
            Ok(added) => self.editor.notify(
                Level::Info,
                format!(
                    "imported {} from {short}: pick it as a detail's shape, or add it from the add menu (Shift+A); Ctrl+Z undoes",
                    added.join(", ")
                ),
            ),
            Err(message) => self.editor.notify(Level::Error, message),
        }
    }

    /// The question for a mesh file of several meshes.
    pub(super) fn import_dialog(&mut self, ctx: &egui::Context) {
        let Some(pending) = &self.pending_import else { return };
        let mut choice = None;
        let mut cancel = false;
        egui::Window::new(format!("Import {}", pending.name))
            .collapsible(false)
            .resizable(false)
            .anchor(egui::Align2::CENTER_CENTER, egui::Vec2::ZERO)
            .show(ctx, |ui| {
                ui.label(format!("The file holds {} meshes.", pending.meshes));
                ui.horizontal(|ui| {
                    if named("import-dialog/Whole", ui.button("One asset (a model in parts)")).clicked() {
                        choice = Some(greeble_import::Grouping::WholeFile);
                    }
                    if named("import-dialog/PerMesh", ui.button(format!("{} assets (a kit)", pending.meshes))).clicked()
                    {
                        choice = Some(greeble_import::Grouping::PerMesh);
                    }
                    cancel = named("import-dialog/Cancel", ui.button("Cancel")).clicked();
                });
                cancel |= ui.input(|i| i.key_pressed(egui::Key::Escape));
            });
        if let Some(grouping) = choice
            && let Some(PendingImport { name, bytes, .. }) = self.pending_import.take()
        {
            self.finish_import(&name, &bytes, grouping);
        } else if cancel {
            self.pending_import = None;
        }
    }

    /// Asks for a mesh file to import (the browser's picker; natively a path).
    pub(super) fn pick_mesh(&mut self) {
        #[cfg(target_arch = "wasm32")]
        files::pick(&self.inbox, &self.repaint, ".glb,.gltf,.obj");
        #[cfg(not(target_arch = "wasm32"))]
        {
            self.open_path = Some(String::new());
        }
    }

    /// Adds the subgraphs of another document to the library.
    pub(super) fn import_library(&mut self, name: &str, bytes: &[u8]) {
        let library = std::str::from_utf8(bytes)
            .map_err(|_| "not UTF-8 text".to_owned())
            .and_then(|t| greeble_graph::Document::from_json(t).map_err(|e| e.to_string()));
        match library {
            Ok(library) => {
                if self.editor.apply_or_report(Edit::Import(Box::new(library))) {
                    self.editor.notify(Level::Info, format!("imported the subgraphs of {name}"));
                }
            }
            Err(e) => {
                self.editor.notify(Level::Error, format!("Cannot import {name}: {e}. Your document is unchanged."));
            }
        }
    }

    /// Opens a share link's document as a new, undoable step; a bad link changes nothing.
    #[cfg(target_arch = "wasm32")]
    pub(super) fn open_link(&mut self, fragment: &str) {
        match greeble_graph::share::decode(fragment) {
            Ok(document) => {
                let name = format!("the shared document \"{}\"", document.name);
                self.open_document(document, &name);
            }
            Err(e) => {
                self.editor.notify(Level::Error, format!("Cannot open this link: {e}. Your document is unchanged."));
            }
        }
    }

    /// Puts a link holding the document on the clipboard.
    pub(super) fn copy_share_link(&mut self, ctx: &egui::Context) {
        let document = self.editor.document().clone();
        self.copy_share_link_of(ctx, &document);
    }

    /// Puts a link holding `document` on the clipboard (the document, or a variant).
    pub(super) fn copy_share_link_of(&mut self, ctx: &egui::Context, document: &greeble_graph::Document) {
        match greeble_graph::share::encode(document) {
            Ok(fragment) => {
                #[cfg(target_arch = "wasm32")]
                let url = format!("{}#{fragment}", crate::web::page_url());
                #[cfg(not(target_arch = "wasm32"))]
                let url = format!("http://127.0.0.1:8080/#{fragment}");
                ctx.copy_text(url.clone());
                self.editor.notify(Level::Info, format!("share link copied ({} characters)", url.len()));
            }
            Err(e) => self.editor.notify(Level::Error, e.to_string()),
        }
    }

    /// Saves the document as JSON named after it.
    pub(super) fn save(&mut self) {
        let name = format!("{}.json", export::file_stem(&self.editor.document().name));
        match files::save(&name, "application/json", self.editor.save_json().as_bytes()) {
            Ok(message) => {
                self.editor.mark_saved();
                self.editor.notify(Level::Info, message);
            }
            Err(e) => self.editor.notify(Level::Error, e),
        }
    }

    /// Exports the current evaluation; while it is still being evaluated,
    /// the export waits for it.
    pub(super) fn export(&mut self, options: &ExportOptions) {
        if self.editor.current_evaluation().is_none() && self.editor.is_stale() {
            self.pending_export = Some(*options);
            self.editor.notify(Level::Info, "exporting when the evaluation finishes");
            return;
        }
        self.pending_export = None;
        let started = files::now_ms();
        let result = export::export(&self.editor, options);
        match result {
            Ok(files_out) => {
                let mut said = Vec::new();
                for file in files_out {
                    match files::save_chunks(&file.name, file.mime, file.bytes.chunks()) {
                        Ok(message) => said.push(message),
                        Err(e) => {
                            self.editor.notify(Level::Error, e);
                            return;
                        }
                    }
                }
                self.timing.export_ms = Some(files::now_ms() - started);
                self.editor.notify(Level::Info, said.join("; "));
            }
            Err(e) => self.editor.notify(Level::Error, e.to_string()),
        }
    }
}
