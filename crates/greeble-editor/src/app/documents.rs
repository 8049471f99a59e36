//! Documents in and out of the app: opening files and share links (an
//! undoable step; a bad one changes nothing), importing another file's
//! subgraphs, saving, exporting and copying a share link.

use eframe::egui;
use greeble_graph::Edit;

use super::App;
use crate::export::{self, ExportOptions};
use crate::files;
use crate::notices::Level;

impl App {
    /// Opens a document from bytes; on failure the current one stays and a message says why.
    pub(super) fn open(&mut self, name: &str, bytes: &[u8]) {
        let text = match std::str::from_utf8(bytes) {
            Ok(text) => text,
            Err(_) => {
                let message = format!("Cannot open {name}: the file is not UTF-8 text. Your document is unchanged.");
                self.editor.notify(Level::Error, message);
                return;
            }
        };
        match self.editor.open_json(text, &format!("open {name}")) {
            Ok(()) => {
                self.editor.notify(Level::Info, format!("opened {name} (Ctrl+Z goes back)"));
                self.viewport.frame_next_evaluation();
                self.graph.frame_all = true;
            }
            Err(e) => {
                self.editor.notify(Level::Error, format!("Cannot open {name}: {e}. Your document is unchanged."));
            }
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
                let name = document.name.clone();
                self.editor.replace(document, "open share link");
                self.editor.notify(Level::Info, format!("opened the shared document \"{name}\" (Ctrl+Z goes back)"));
                self.viewport.frame_next_evaluation();
                self.graph.frame_all = true;
            }
            Err(e) => {
                self.editor.notify(Level::Error, format!("Cannot open this link: {e}. Your document is unchanged."));
            }
        }
    }

    /// Puts a link holding the document on the clipboard.
    pub(super) fn copy_share_link(&mut self, ctx: &egui::Context) {
        match greeble_graph::share::encode(self.editor.document()) {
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
            Ok(message) => self.editor.notify(Level::Info, message),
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
        let result = export::export(&self.editor, options);
        match result {
            Ok(files_out) => {
                let mut said = Vec::new();
                for file in files_out {
                    match files::save(&file.name, file.mime, &file.bytes) {
                        Ok(message) => said.push(message),
                        Err(e) => {
                            self.editor.notify(Level::Error, e);
                            return;
                        }
                    }
                }
                self.editor.notify(Level::Info, said.join("; "));
            }
            Err(e) => self.editor.notify(Level::Error, e.to_string()),
        }
    }
}
