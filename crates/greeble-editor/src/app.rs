//! The eframe app: menus, the node editor and the viewport side by side, the
//! properties and problems panel, and the status bar.

use eframe::egui::{self, Ui};

use crate::examples::EXAMPLES;
use crate::files::{self, Inbox, now_ms};
use crate::graph_view::GraphView;
use crate::properties;
use crate::state::Editor;
use crate::viewport::{self, Viewport};

pub struct App {
    editor: Editor,
    graph: GraphView,
    viewport: Viewport,
    inbox: Inbox,
    /// When the first edit not yet on screen was made, for edit-to-frame time.
    edit_at: Option<f64>,
    edit_to_frame_ms: Option<f64>,
    last_frame_at: f64,
    frame_ms: f64,
    /// Native only: the path typed into the Open dialog.
    open_path: Option<String>,
    has_renderer: bool,
    /// The graphics API the viewport draws with ("WebGPU", "WebGL2", "Vulkan", …).
    backend: &'static str,
}

impl App {
    pub fn new(cc: &eframe::CreationContext<'_>) -> App {
        let (has_renderer, backend) = match cc.wgpu_render_state.as_ref() {
            Some(render_state) => {
                viewport::install(render_state);
                (true, backend_name(render_state.adapter.get_info().backend))
            }
            None => (false, "no GPU"),
        };
        log::info!("drawing with {backend}");
        cc.egui_ctx.set_theme(egui::Theme::Dark);
        App {
            editor: Editor::new(crate::examples::startup()),
            graph: GraphView::default(),
            viewport: Viewport::default(),
            inbox: Inbox::default(),
            edit_at: None,
            edit_to_frame_ms: None,
            last_frame_at: now_ms(),
            frame_ms: 0.0,
            open_path: None,
            has_renderer,
            backend,
        }
    }

    /// Opens a document from bytes; on failure the current one stays and a message says why.
    fn open(&mut self, name: &str, bytes: &[u8]) {
        let result = std::str::from_utf8(bytes).map_err(|_| "the file is not UTF-8 text".to_owned()).and_then(|text| self.editor.open_json(text, &format!("open {name}")));
        match result {
            Ok(()) => {
                self.editor.message = Some(format!("opened {name}"));
                self.viewport.frame_next = true;
            }
            Err(e) => {
                log::error!("cannot open {name}: {e}");
                self.editor.message = Some(format!("Cannot open {name}: {e}. Your document is unchanged."));
            }
        }
    }

    fn menu(&mut self, ui: &mut Ui) {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                if ui.button("New").clicked() {
                    self.editor.replace(greeble_graph::Document::new("Untitled"), "new document");
                    ui.close();
                }
                if ui.button("Open…").clicked() {
                    #[cfg(target_arch = "wasm32")]
                    files::pick(&self.inbox, ui.ctx());
                    #[cfg(not(target_arch = "wasm32"))]
                    {
                        self.open_path = Some(String::new());
                    }
                    ui.close();
                }
                if ui.button("Save").clicked() {
                    let name = format!("{}.json", file_stem(&self.editor.document().name));
                    self.editor.message = Some(files::save(&name, "application/json", self.editor.save_json().as_bytes()).unwrap_or_else(|e| e));
                    ui.close();
                }
                if ui.button("Export glTF (.glb)").clicked() {
                    let name = format!("{}.glb", file_stem(&self.editor.document().name));
                    self.editor.evaluate_if_stale(now_ms);
                    self.editor.message = Some(match self.editor.export_glb() {
                        Ok(bytes) => files::save(&name, "model/gltf-binary", &bytes).unwrap_or_else(|e| e),
                        Err(e) => e,
                    });
                    ui.close();
                }
            });
            ui.menu_button("Examples", |ui| {
                for (name, text) in EXAMPLES {
                    if ui.button(name.trim_end_matches(".json")).clicked() {
                        self.open(name, text.as_bytes());
                        ui.close();
                    }
                }
            });
            ui.separator();
            self.viewport.options(ui);
            ui.separator();
            ui.label(egui::RichText::new(&self.editor.document().name).strong());
        });
    }

    /// The status line as text, mirrored in the browser into an aria-live
    /// region (for screen readers, and the browser tests).
    #[cfg(target_arch = "wasm32")]
    fn status_text(&self) -> String {
        let mut parts = Vec::new();
        if let Some(s) = self.editor.snapshot() {
            parts.push(format!("{} instances", s.evaluation.report.instances));
            if s.evaluation.report.truncated {
                parts.push("truncated".into());
            }
        }
        let errors = self.editor.problems().iter().filter(|p| p.is_error()).count();
        parts.push(format!("{errors} errors, {} warnings", self.editor.problems().len() - errors));
        parts.push(self.backend.to_owned());
        if let Some(m) = &self.editor.message {
            parts.push(m.clone());
        }
        parts.join(" | ")
    }

    fn status(&mut self, ui: &mut Ui) {
        #[cfg(target_arch = "wasm32")]
        {
            let text = self.status_text();
            if let Some(document) = web_sys::window().and_then(|w| w.document()) {
                if let Some(status) = document.get_element_by_id("status")
                    && status.text_content().as_deref() != Some(text.as_str())
                {
                    status.set_text_content(Some(&text));
                    document.set_title(&format!("Greeble: {}", self.editor.document().name));
                }
            }
        }
        ui.horizontal(|ui| {
            match self.editor.snapshot() {
                Some(s) => {
                    let report = &s.evaluation.report;
                    ui.label(format!("{} instances", report.instances));
                    ui.separator();
                    ui.label(format!("eval {:.1} ms", s.eval_ms));
                    if report.truncated {
                        ui.separator();
                        ui.colored_label(egui::Color32::from_rgb(240, 170, 60), format!("⚠ truncated at the budget of {} instances", self.editor.document().settings.budget));
                    }
                }
                None => {
                    ui.label("no instances yet");
                }
            }
            ui.separator();
            if let Some(ms) = self.edit_to_frame_ms {
                ui.label(format!("edit to frame {ms:.1} ms"));
                ui.separator();
            }
            ui.label(format!("frame {:.1} ms", self.frame_ms));
            let errors = self.editor.problems().iter().filter(|p| p.is_error()).count();
            let warnings = self.editor.problems().len() - errors;
            ui.separator();
            ui.label(format!("{errors} errors, {warnings} warnings"));
            ui.separator();
            ui.label(self.backend);
            if let Some(message) = &self.editor.message {
                ui.separator();
                ui.label(message);
            }
        });
    }
}

/// How the status bar names a wgpu backend.
fn backend_name(backend: wgpu::Backend) -> &'static str {
    match backend {
        wgpu::Backend::BrowserWebGpu => "WebGPU",
        wgpu::Backend::Gl if cfg!(target_arch = "wasm32") => "WebGL2",
        wgpu::Backend::Gl => "OpenGL",
        wgpu::Backend::Vulkan => "Vulkan",
        wgpu::Backend::Metal => "Metal",
        wgpu::Backend::Dx12 => "Direct3D 12",
        wgpu::Backend::Noop => "no GPU",
    }
}

fn file_stem(name: &str) -> String {
    let stem: String = name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '-' { c.to_ascii_lowercase() } else { '-' }).collect();
    if stem.trim_matches('-').is_empty() { "greeble".into() } else { stem }
}

impl eframe::App for App {
    fn ui(&mut self, ui: &mut Ui, _frame: &mut eframe::Frame) {
        let now = now_ms();
        self.frame_ms = now - self.last_frame_at;
        self.last_frame_at = now;
        // Files that arrived: picked, or dropped onto the window.
        let dropped = ui.input(|i| i.raw.dropped_files.clone());
        for file in dropped {
            #[cfg(not(target_arch = "wasm32"))]
            match file.bytes() {
                Ok(bytes) => self.inbox.push(file.path().display().to_string(), bytes),
                Err(e) => self.editor.message = Some(format!("Cannot read the dropped file: {e}")),
            }
            #[cfg(target_arch = "wasm32")]
            {
                let (inbox, ctx) = (self.inbox.clone(), ui.ctx().clone());
                wasm_bindgen_futures::spawn_local(async move {
                    if let Ok(bytes) = file.bytes_async().await {
                        inbox.push(file.path().display().to_string(), bytes);
                        ctx.request_repaint();
                    }
                });
            }
        }
        for (name, bytes) in self.inbox.take() {
            self.open(&name, &bytes);
        }
        // Edits since the last frame are evaluated once, here (coalesced).
        let structure_before = self.editor.structure_version();
        if self.editor.evaluate_if_stale(now_ms) && self.edit_at.is_none() {
            self.edit_at = Some(now);
        }
        egui::Panel::top("menu").show(ui, |ui| self.menu(ui));
        egui::Panel::bottom("status").show(ui, |ui| self.status(ui));
        egui::Panel::right("properties").default_size(300.0).show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                properties::show(ui, &mut self.editor);
                ui.separator();
                ui.strong("Problems");
                let problems: Vec<_> = self.editor.problems().to_vec();
                if problems.is_empty() {
                    ui.weak("none");
                }
                for p in problems {
                    let colour = if p.is_error() { egui::Color32::from_rgb(230, 90, 80) } else { egui::Color32::from_rgb(230, 180, 70) };
                    if ui.add(egui::Label::new(egui::RichText::new(p.to_string()).color(colour)).sense(egui::Sense::click())).clicked()
                        && let Some(node) = p.node.filter(|n| n.subgraph.is_none())
                    {
                        self.editor.selected = Some(node.node);
                    }
                }
            });
        });
        egui::Panel::left("graph").default_size(ui.available_width() * 0.45).resizable(true).show(ui, |ui| {
            self.graph.show(ui, &mut self.editor);
        });
        egui::CentralPanel::default().show(ui, |ui| {
            if !self.has_renderer {
                ui.centered_and_justified(|ui| ui.label("No GPU renderer is available in this browser (neither WebGPU nor WebGL2)."));
                return;
            }
            self.viewport.style.highlight = self.editor.selected.as_deref().and_then(|id| self.editor.origin_of(id));
            let snapshot = self.editor.snapshot().map(|s| (s.evaluation.clone(), s.generation));
            self.viewport.show(ui, snapshot.as_ref().map(|(e, g)| (e, *g)));
        });
        if let Some(path) = &mut self.open_path {
            let mut open = None;
            let mut cancel = false;
            egui::Window::new("Open a document").collapsible(false).show(ui.ctx(), |ui| {
                ui.label("Path of a .json file (or drop one onto the window):");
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
                    Err(e) => self.editor.message = Some(format!("Cannot read {path}: {e}")),
                }
                self.open_path = None;
            } else if cancel {
                self.open_path = None;
            }
        }
        // An edit this frame shows up next frame: keep painting until it has.
        if self.editor.is_stale() || self.editor.structure_version() != structure_before {
            if self.edit_at.is_none() {
                self.edit_at = Some(now);
            }
            ui.ctx().request_repaint();
        } else if let Some(at) = self.edit_at.take() {
            self.edit_to_frame_ms = Some(now_ms() - at);
        }
    }
}
