//! The eframe app: menus, the node editor and the viewport side by side, the
//! properties, library and problems panel, and the status bar; the
//! shortcuts (undo, redo, copy, paste, group), the group dialog, share
//! links and autosave (in the browser).

use eframe::egui::{self, Ui};

use eframe::egui::{Key, KeyboardShortcut, Modifiers};
use greeble_graph::refactor::{self, Exposed};

use crate::examples::EXAMPLES;
use crate::files::{self, Inbox, now_ms};
use crate::graph_view::GraphView;
use crate::state::{Edit, Editor};
use crate::viewport::{self, Viewport};
use crate::{library, properties};

const UNDO: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::Z);
const REDO: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND.plus(Modifiers::SHIFT), Key::Z);
const REDO_Y: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::Y);
const GROUP: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::G);
const UNGROUP: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND.plus(Modifiers::SHIFT), Key::G);

/// The group dialog: the nodes to group, the subgraph's name, and which of
/// their number parameters become exposed parameters (and under what name).
struct GroupDialog {
    ids: Vec<String>,
    name: String,
    choices: Vec<(Exposed, bool)>,
}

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
    /// Libraries picked through File > Import subgraphs.
    imports: Inbox,
    group_dialog: Option<GroupDialog>,
    /// A notice across the top (what autosave restored) until dismissed.
    banner: Option<String>,
    /// The document revision the banner speaks of (a new editor's, 0).
    banner_revision: u64,
    /// The node name under the pointer in the viewport.
    hover: Option<String>,
    thumbnails: crate::thumbnails::Thumbnails,
    /// Natively: the thread evaluating the last request, and where its answer arrives.
    #[cfg(not(target_arch = "wasm32"))]
    evaluating: Option<std::sync::mpsc::Receiver<(u64, greeble_worker::Outcome)>>,
    #[cfg(target_arch = "wasm32")]
    browser: Browser,
}

/// Autosave, share links and the evaluation worker, in the browser.
#[cfg(target_arch = "wasm32")]
struct Browser {
    autosave: crate::autosave::Autosave,
    store: crate::web::LocalStore,
    fragments: crate::web::FragmentInbox,
    /// `None` when the browser gave no worker: evaluation runs on the UI thread.
    worker: Option<crate::web::EvalWorker>,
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
        // Labels are not text to select: Ctrl+C copies nodes.
        cc.egui_ctx.all_styles_mut(|style| style.interaction.selectable_labels = false);
        #[cfg(not(target_arch = "wasm32"))]
        let (document, banner) = (crate::examples::startup(), None);
        // In the browser, the autosaved work (if any) opens instead of the example.
        #[cfg(target_arch = "wasm32")]
        let (document, banner, browser) = {
            let (mut document, mut banner) = (crate::examples::startup(), None);
            let store = crate::web::LocalStore::default();
            let (previous, tab) = crate::web::tab_ids();
            let autosave = crate::autosave::Autosave::new(&tab);
            if let Some(restored) = crate::autosave::restore(&store, previous.as_deref()) {
                let age_s = ((js_sys::Date::now() - restored.saved_at_ms) / 1000.0).max(0.0);
                let whence = if restored.own { "this tab's autosave" } else { "the last autosave" };
                banner = Some(format!("Restored \"{}\" from {whence} ({} ago).", restored.document.name, age(age_s)));
                document = restored.document;
            }
            let worker = crate::web::EvalWorker::start(&cc.egui_ctx);
            if worker.is_none() {
                log::warn!("no web worker: evaluating on the UI thread");
            }
            (
                document,
                banner,
                Browser { autosave, store, fragments: crate::web::FragmentInbox::listen(&cc.egui_ctx), worker },
            )
        };
        let app = App {
            editor: Editor::new(document),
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
            imports: Inbox::default(),
            group_dialog: None,
            banner,
            banner_revision: 0,
            hover: None,
            thumbnails: Default::default(),
            #[cfg(not(target_arch = "wasm32"))]
            evaluating: None,
            #[cfg(target_arch = "wasm32")]
            browser,
        };
        #[cfg(target_arch = "wasm32")]
        let app = app.opened_in_browser();
        app
    }

    /// The restored document is stored already; a share link in the URL opens over it.
    #[cfg(target_arch = "wasm32")]
    fn opened_in_browser(mut self) -> App {
        let revision = self.editor.revision();
        self.browser.autosave.mark_written(revision);
        if let Some(fragment) = crate::web::take_fragment() {
            self.open_link(&fragment);
        }
        self
    }

    /// Takes the worker's answers and starts the next evaluation when the
    /// document changed: in the web worker when there is one, natively in a
    /// thread (the UI never waits for either), else here. Returns whether an
    /// evaluation started.
    #[cfg(not(target_arch = "wasm32"))]
    fn evaluate(&mut self, ctx: &egui::Context) -> bool {
        use std::sync::mpsc::TryRecvError;
        if let Some(answers) = &self.evaluating {
            match answers.try_recv() {
                Ok((revision, outcome)) => self.editor.accept(revision, outcome),
                Err(TryRecvError::Empty) => return false,
                Err(TryRecvError::Disconnected) => self.editor.abandon_request(),
            }
            self.evaluating = None;
        }
        let Some(request) = self.editor.take_request() else { return false };
        let (send, answers) = std::sync::mpsc::channel();
        let ctx = ctx.clone();
        std::thread::spawn(move || {
            let _ = send.send((request.revision, greeble_worker::evaluate(&request.document, now_ms)));
            ctx.request_repaint();
        });
        self.evaluating = Some(answers);
        true
    }

    #[cfg(target_arch = "wasm32")]
    fn evaluate(&mut self, _ctx: &egui::Context) -> bool {
        if let Some(worker) = &mut self.browser.worker {
            let mut unreadable = None;
            for (revision, bytes) in worker.take() {
                match greeble_worker::decode(&bytes) {
                    Ok(outcome) => self.editor.accept(revision, outcome),
                    Err(e) => unreadable = Some(format!("its answer cannot be read: {e}")),
                }
            }
            if let Some(reason) = worker.failure().or(unreadable) {
                log::warn!("evaluating on the UI thread: the worker failed ({reason})");
                self.browser.worker = None;
                self.editor.abandon_request();
            } else {
                if worker.is_busy() {
                    return false;
                }
                let Some(request) = self.editor.take_request() else { return false };
                return match worker.post(request.revision, &request.document.to_json()) {
                    Ok(()) => true,
                    Err(e) => {
                        log::warn!("evaluating on the UI thread: cannot post to the worker ({e})");
                        self.browser.worker = None;
                        self.editor.abandon_request();
                        self.editor.evaluate_if_stale(now_ms)
                    }
                };
            }
        }
        self.editor.evaluate_if_stale(now_ms)
    }

    /// Opens a share link's document as a new, undoable step; a bad link changes nothing.
    #[cfg(target_arch = "wasm32")]
    fn open_link(&mut self, fragment: &str) {
        match greeble_graph::share::decode(fragment) {
            Ok(document) => {
                let name = document.name.clone();
                self.editor.replace(document, "open share link");
                self.editor.message = Some(format!("opened the shared document \"{name}\" (Ctrl+Z goes back)"));
                self.viewport.frame_next = true;
            }
            Err(e) => {
                log::error!("cannot open the share link: {e}");
                self.editor.message = Some(format!("Cannot open this link: {e}. Your document is unchanged."));
            }
        }
    }

    /// Puts a link holding the document on the clipboard.
    fn copy_share_link(&mut self, ctx: &egui::Context) {
        self.editor.message = Some(match greeble_graph::share::encode(self.editor.document()) {
            Ok(fragment) => {
                #[cfg(target_arch = "wasm32")]
                let url = format!("{}#{fragment}", crate::web::page_url());
                #[cfg(not(target_arch = "wasm32"))]
                let url = format!("http://127.0.0.1:8080/#{fragment}");
                ctx.copy_text(url.clone());
                format!("share link copied ({} characters)", url.len())
            }
            Err(e) => e,
        });
    }

    /// The nodes to act on: the canvas's selection, else the selected node.
    fn selection(&self, ctx: &egui::Context) -> Vec<String> {
        let selected = self.graph.selected(ctx);
        if selected.is_empty() { self.editor.selected.iter().cloned().collect() } else { selected }
    }

    fn open_group_dialog(&mut self, ctx: &egui::Context) {
        let ids = self.selection(ctx);
        if ids.is_empty() {
            self.editor.message = Some("select the nodes to group first".into());
            return;
        }
        let mut choices = Vec::new();
        for id in &ids {
            let Some(mut node) = self.editor.graph().node(id).cloned() else { continue };
            for (label, num) in node.kind.numbers_mut() {
                if num.as_const().is_some() {
                    let name = format!("{}_{}", id, label)
                        .chars()
                        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
                        .collect();
                    choices.push((Exposed { node: id.clone(), label, name }, false));
                }
            }
        }
        self.group_dialog = Some(GroupDialog { ids, name: "Group".into(), choices });
    }

    fn group_dialog(&mut self, ctx: &egui::Context) {
        let Some(dialog) = &mut self.group_dialog else { return };
        let (mut confirm, mut cancel) = (false, false);
        egui::Window::new("Group into a subgraph").collapsible(false).resizable(false).show(ctx, |ui| {
            ui.label(format!("{} node(s): {}", dialog.ids.len(), dialog.ids.join(", ")));
            ui.horizontal(|ui| {
                ui.label("name");
                ui.text_edit_singleline(&mut dialog.name);
            });
            ui.label("Expose as parameters (their values become the defaults):");
            egui::ScrollArea::vertical().max_height(220.0).show(ui, |ui| {
                for (exposed, checked) in &mut dialog.choices {
                    ui.horizontal(|ui| {
                        ui.checkbox(checked, format!("{} {}", exposed.node, exposed.label));
                        if *checked {
                            ui.text_edit_singleline(&mut exposed.name);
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
            let edit = Edit::Group { ids: dialog.ids.clone(), name: dialog.name.clone(), exposed };
            if self.editor.apply_or_report(edit) {
                self.editor.message = Some(format!("grouped into \"{}\" (in the library)", dialog.name));
                self.group_dialog = None;
            }
        } else if cancel {
            self.group_dialog = None;
        }
    }

    /// Shortcuts and clipboard events that act on the document. Text fields
    /// keep their own (a focused field gets Ctrl+Z and paste).
    fn shortcuts(&mut self, ctx: &egui::Context) {
        if ctx.memory(|m| m.focused().is_some()) || self.group_dialog.is_some() {
            return;
        }
        // Count the presses: at a low frame rate several arrive in one frame.
        let presses = |shortcuts: &[KeyboardShortcut]| {
            ctx.input_mut(|i| {
                shortcuts.iter().map(|s| i.count_and_consume_key(s.modifiers, s.logical_key)).sum::<usize>()
            })
        };
        for _ in 0..presses(&[REDO, REDO_Y]) {
            if !self.editor.redo() {
                self.editor.message = Some("nothing to redo".into());
            }
        }
        for _ in 0..presses(&[UNDO]) {
            if !self.editor.undo() {
                self.editor.message = Some("nothing to undo".into());
            }
        }
        let (ungroup, group) = ctx.input_mut(|i| (i.consume_shortcut(&UNGROUP), i.consume_shortcut(&GROUP)));
        if ungroup {
            if let Some(id) = self.editor.selected.clone() {
                self.editor.apply_or_report(Edit::Ungroup(id));
            }
        } else if group {
            self.open_group_dialog(ctx);
        }
        let events = ctx.input(|i| i.events.clone());
        for event in events {
            match event {
                egui::Event::Copy | egui::Event::Cut => self.copy_nodes(ctx, matches!(event, egui::Event::Cut)),
                egui::Event::Paste(text) => {
                    let pasted = self.editor.apply_or_report(Edit::Paste { text, offset: [60.0, 60.0] });
                    if pasted {
                        self.editor.message = Some("pasted".into());
                    }
                }
                _ => {}
            }
        }
    }

    /// Puts the selected nodes (with their wires and subgraphs) on the system clipboard as JSON.
    fn copy_nodes(&mut self, ctx: &egui::Context, cut: bool) {
        let ids = self.selection(ctx);
        match refactor::copy_fragment(self.editor.document(), self.editor.graph(), &ids) {
            Some(text) => {
                ctx.copy_text(text);
                self.editor.message = Some(format!("copied {} node(s)", ids.len()));
                if cut {
                    // The graph's start (root or input) is never copied, so it is not cut either.
                    let graph = self.editor.graph();
                    let removable = ids
                        .into_iter()
                        .filter(|id| {
                            graph.node(id).is_some_and(|n| {
                                !matches!(n.kind, greeble_graph::NodeKind::Root | greeble_graph::NodeKind::Input)
                            })
                        })
                        .collect();
                    self.editor.apply_or_report(Edit::RemoveNodes(removable));
                }
            }
            None => self.editor.message = Some("select nodes to copy first".into()),
        }
    }

    /// The chain of nodes from the graph's start down to `node` (first parents).
    fn path_to(graph: &greeble_graph::Graph, node: &str) -> String {
        let mut path = vec![node.to_owned()];
        let mut at = node.to_owned();
        loop {
            let Some(parent) = graph.parents(&at).next().map(str::to_owned) else { break };
            if path.contains(&parent) || path.len() > 64 {
                break;
            }
            path.push(parent.clone());
            at = parent;
        }
        path.reverse();
        path.join(" › ")
    }

    /// Selects the node that made a picked instance (opening its subgraph when it is inside one).
    fn select_origin(&mut self, origin: Option<u32>) {
        let Some(node) = origin.and_then(|o| self.editor.snapshot()?.origins.get(o as usize).cloned()) else {
            self.editor.selected = None;
            return;
        };
        self.editor.enter(node.subgraph.clone());
        let graph = self.editor.graph().clone();
        self.editor.selected = Some(node.node.clone());
        self.graph.frame_node = Some(node.node.clone());
        self.editor.message = Some(format!("picked {}", Self::path_to(&graph, &node.node)));
    }

    fn origin_name(&self, origin: u32) -> Option<String> {
        let node = self.editor.snapshot()?.origins.get(origin as usize)?.clone();
        let doc = self.editor.document();
        let graph = match &node.subgraph {
            Some(s) => &doc.subgraph(s)?.graph,
            None => &doc.graph,
        };
        let label = graph.node(&node.node).map_or(node.node.clone(), |n| n.label().to_owned());
        Some(match &node.subgraph {
            Some(s) => format!("{label} (in {s})"),
            None => label,
        })
    }

    /// Opens a document from bytes; on failure the current one stays and a message says why.
    fn open(&mut self, name: &str, bytes: &[u8]) {
        let result = std::str::from_utf8(bytes)
            .map_err(|_| "the file is not UTF-8 text".to_owned())
            .and_then(|text| self.editor.open_json(text, &format!("open {name}")));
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
                    self.viewport.frame_next = true;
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
                    self.editor.message = Some(
                        files::save(&name, "application/json", self.editor.save_json().as_bytes())
                            .unwrap_or_else(|e| e),
                    );
                    ui.close();
                }
                if ui.button("Export glTF (.glb)").clicked() {
                    let name = format!("{}.glb", file_stem(&self.editor.document().name));
                    self.editor.evaluate_current(now_ms);
                    self.editor.message = Some(match self.editor.export_glb() {
                        Ok(bytes) => files::save(&name, "model/gltf-binary", &bytes).unwrap_or_else(|e| e),
                        Err(e) => e,
                    });
                    ui.close();
                }
                ui.separator();
                #[cfg(target_arch = "wasm32")]
                if ui
                    .button("Import subgraphs…")
                    .on_hover_text("add another Greeble file's subgraphs to the library")
                    .clicked()
                {
                    files::pick(&self.imports, ui.ctx());
                    ui.close();
                }
                if ui.button("Copy share link").clicked() {
                    self.copy_share_link(ui.ctx());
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
            ui.menu_button("Edit", |ui| {
                let undo = self.editor.history().undo_label().map(|l| format!("Undo {l}"));
                if ui
                    .add_enabled(
                        undo.is_some(),
                        egui::Button::new(undo.unwrap_or("Undo".into())).shortcut_text("Ctrl+Z"),
                    )
                    .clicked()
                {
                    self.editor.undo();
                    ui.close();
                }
                let redo = self.editor.history().redo_label().map(|l| format!("Redo {l}"));
                if ui
                    .add_enabled(
                        redo.is_some(),
                        egui::Button::new(redo.unwrap_or("Redo".into())).shortcut_text("Ctrl+Shift+Z"),
                    )
                    .clicked()
                {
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
                    self.open_group_dialog(ui.ctx());
                    ui.close();
                }
                if ui.add(egui::Button::new("Ungroup").shortcut_text("Ctrl+Shift+G")).clicked() {
                    if let Some(id) = self.editor.selected.clone() {
                        self.editor.apply_or_report(Edit::Ungroup(id));
                    }
                    ui.close();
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
        if self.editor.is_stale() {
            parts.push("evaluating".into());
        }
        parts.push(format!("{} undo steps", self.editor.history().len()));
        if let Some(scope) = self.editor.scope() {
            parts.push(format!("editing {scope}"));
        }
        if let Some(banner) = &self.banner {
            parts.push(banner.clone());
        }
        if let Some(hover) = &self.hover {
            parts.push(format!("over {hover}"));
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
                if let Some(timings) = document.get_element_by_id("timings") {
                    let snapshot = self.editor.snapshot();
                    let json = serde_json::json!({
                        "instances": snapshot.map(|s| s.evaluation.report.instances),
                        "generation": snapshot.map(|s| s.generation),
                        "eval_ms": snapshot.map(|s| s.eval_ms),
                        "edit_to_frame_ms": self.edit_to_frame_ms,
                        "frame_ms": self.frame_ms,
                        "worker": self.browser.worker.is_some(),
                    });
                    timings.set_text_content(Some(&json.to_string()));
                }
            }
        }
        ui.horizontal(|ui| {
            match self.editor.snapshot().cloned() {
                Some(s) => {
                    let report = &s.evaluation.report;
                    ui.label(format!("{} instances", report.instances));
                    ui.separator();
                    ui.label(format!("eval {:.1} ms", s.eval_ms));
                    if report.truncated {
                        ui.separator();
                        ui.colored_label(egui::Color32::from_rgb(240, 170, 60), "⚠ truncated (see the viewport)");
                    }
                }
                None => {
                    ui.label("no instances yet");
                }
            }
            if self.editor.is_stale() {
                ui.separator();
                ui.add(egui::Spinner::new().size(12.0));
                ui.label("evaluating");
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

/// A duration for people: "5 s", "3 min", "2 h".
#[cfg(target_arch = "wasm32")]
fn age(seconds: f64) -> String {
    match seconds {
        s if s < 90.0 => format!("{s:.0} s"),
        s if s < 5400.0 => format!("{:.0} min", s / 60.0),
        s => format!("{:.0} h", s / 3600.0),
    }
}

fn file_stem(name: &str) -> String {
    let stem: String = name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() || c == '-' { c.to_ascii_lowercase() } else { '-' })
        .collect();
    if stem.trim_matches('-').is_empty() { "greeble".into() } else { stem }
}

impl eframe::App for App {
    fn ui(&mut self, ui: &mut Ui, frame: &mut eframe::Frame) {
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
        for (name, bytes) in self.imports.take() {
            let library = std::str::from_utf8(bytes.as_slice())
                .map_err(|_| "not UTF-8 text".to_owned())
                .and_then(|t| greeble_graph::Document::from_json(t).map_err(|e| e.to_string()));
            match library {
                Ok(library) => {
                    if self.editor.apply_or_report(Edit::Import(Box::new(library))) {
                        self.editor.message = Some(format!("imported the subgraphs of {name}"));
                    }
                }
                Err(e) => self.editor.message = Some(format!("Cannot import {name}: {e}. Your document is unchanged.")),
            }
        }
        #[cfg(target_arch = "wasm32")]
        if let Some(fragment) = self.browser.fragments.take() {
            self.open_link(&fragment);
        }
        // Edits since the last frame are evaluated once, here (coalesced).
        let structure_before = self.editor.structure_version();
        if self.evaluate(ui.ctx()) && self.edit_at.is_none() {
            self.edit_at = Some(now);
        }
        egui::Panel::top("menu").show(ui, |ui| self.menu(ui));
        // The banner floats over the top of the window (the layout does not
        // jump), until dismissed or the first edit.
        if self.banner.is_some() && self.editor.revision() != self.banner_revision {
            self.banner = None;
        }
        if let Some(banner) = self.banner.clone() {
            egui::Area::new(egui::Id::new("banner")).anchor(egui::Align2::CENTER_TOP, egui::vec2(0.0, 30.0)).show(
                ui.ctx(),
                |ui| {
                    egui::Frame::popup(ui.style()).show(ui, |ui| {
                        ui.horizontal(|ui| {
                            ui.label(egui::RichText::new(banner).color(egui::Color32::from_rgb(140, 200, 255)));
                            if ui.small_button("dismiss").clicked() {
                                self.banner = None;
                            }
                        });
                    });
                },
            );
        }
        egui::Panel::bottom("status").show(ui, |ui| self.status(ui));
        let thumbnails = frame
            .wgpu_render_state()
            .map(|rs| self.thumbnails.update(rs, self.editor.document(), self.editor.revision(), now))
            .unwrap_or_default();
        if self.thumbnails.pending {
            ui.ctx().request_repaint_after(std::time::Duration::from_millis(350));
        }
        egui::Panel::right("properties").default_size(300.0).show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                properties::show(ui, &mut self.editor);
                ui.separator();
                egui::CollapsingHeader::new(egui::RichText::new("Library").strong())
                    .default_open(true)
                    .show(ui, |ui| library::show(ui, &mut self.editor, &thumbnails));
                ui.separator();
                ui.strong("Problems");
                let problems: Vec<_> = self.editor.problems().to_vec();
                if problems.is_empty() {
                    ui.weak("none");
                }
                for p in problems {
                    let colour = if p.is_error() {
                        egui::Color32::from_rgb(230, 90, 80)
                    } else {
                        egui::Color32::from_rgb(230, 180, 70)
                    };
                    if ui
                        .add(
                            egui::Label::new(egui::RichText::new(p.to_string()).color(colour))
                                .sense(egui::Sense::click()),
                        )
                        .on_hover_text("select and frame the node")
                        .clicked()
                        && let Some(node) = p.node
                    {
                        self.editor.enter(node.subgraph.clone());
                        self.editor.selected = Some(node.node.clone());
                        self.graph.frame_node = Some(node.node);
                    }
                }
            });
        });
        egui::Panel::left("graph").default_size(ui.available_width() * 0.45).resizable(true).show(ui, |ui| {
            if let Some(scope) = self.editor.scope().map(str::to_owned) {
                // The breadcrumb back from a subgraph opened in place.
                ui.horizontal(|ui| {
                    if ui.link("Main graph").clicked() {
                        self.editor.enter(None);
                    }
                    let name = self.editor.document().subgraph(&scope).map_or(scope.clone(), |s| s.name.clone());
                    ui.label(format!("› {name} (subgraph: every instance changes)"));
                });
            }
            self.graph.show(ui, &mut self.editor);
        });
        egui::CentralPanel::default().show(ui, |ui| {
            if !self.has_renderer {
                ui.centered_and_justified(|ui| {
                    ui.label("No GPU renderer is available in this browser (neither WebGPU nor WebGL2).")
                });
                return;
            }
            self.viewport.style.highlight = self.editor.selected.as_deref().and_then(|id| self.editor.origin_of(id));
            let snapshot = self.editor.snapshot().map(|s| (s.evaluation.clone(), s.generation));
            let viewport_rect = ui.available_rect_before_wrap();
            let picks = self.viewport.show(ui, snapshot.as_ref().map(|(e, g)| (e, *g)));
            egui::Area::new(egui::Id::new("limits-notice")).fixed_pos(viewport_rect.min + egui::vec2(8.0, 8.0)).show(
                ui.ctx(),
                |ui| {
                    viewport::limits_notice(ui, &mut self.editor);
                },
            );
            if let Some(origin) = picks.clicked {
                self.select_origin(origin);
            }
            self.hover = picks.hovered.and_then(|o| self.origin_name(o));
            if let Some(name) = &self.hover {
                egui::Tooltip::always_open(
                    ui.ctx().clone(),
                    ui.layer_id(),
                    egui::Id::new("pick-hover"),
                    egui::PopupAnchor::Pointer,
                )
                .show(|ui| ui.label(name));
            }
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
        // After the panels, so that the document's copy wins over any widget's.
        self.shortcuts(ui.ctx());
        self.group_dialog(ui.ctx());
        // A gesture (drag, typing in a field) ends when the pointer is up and
        // no field has focus: the next edit is a new undo step.
        if !ui.input(|i| i.pointer.any_down()) && ui.ctx().memory(|m| m.focused().is_none()) {
            self.editor.seal_history();
        }
        #[cfg(target_arch = "wasm32")]
        {
            let Browser { autosave, store, .. } = &mut self.browser;
            let editor = &self.editor;
            // Wall-clock time: slots from other tabs and sessions are compared by it.
            if let Err(e) = autosave.tick(store, editor.revision(), js_sys::Date::now(), || editor.save_json()) {
                self.editor.message = Some(e);
            }
            if autosave.is_pending(self.editor.revision()) {
                ui.ctx()
                    .request_repaint_after(std::time::Duration::from_millis(crate::autosave::DEBOUNCE_MS as u64 + 50));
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
