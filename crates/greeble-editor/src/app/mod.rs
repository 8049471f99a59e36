//! The eframe app: a thin shell that owns the editor's parts and, each
//! frame, runs the background work once ([`App::logic`]: arriving files and
//! links, evaluation scheduling, thumbnails, autosave) and then draws each
//! area with a function of its own (menus, status, panels, dialogs).
//! What each area does lives in its module; the document changes only
//! through the [`Editor`].

mod documents;
mod group_dialog;
mod help;
mod logic;
mod menu;
mod panels;
mod shortcuts;
mod status;
mod timing;
mod variations;

use eframe::egui::{self, Ui};

use crate::editor::Editor;
use crate::evaluation::EvalClient;
use crate::files::{Inbox, now_ms};
use crate::graph_view::GraphView;
use crate::thumbnails::Thumbnails;
use crate::viewport::{self, Viewport};
use timing::Timing;

pub use status::Status;

/// Autosave, share links arriving in the URL, in the browser.
#[cfg(target_arch = "wasm32")]
struct Browser {
    autosave: crate::autosave::Autosave,
    store: crate::web::LocalStore,
    fragments: crate::web::FragmentInbox,
}

pub struct App {
    editor: Editor,
    graph: GraphView,
    viewport: Viewport,
    evaluation: EvalClient,
    thumbnails: Thumbnails,
    /// The variations gallery, and whether its window is open.
    gallery: crate::gallery::Gallery,
    show_variations: bool,
    /// Documents picked or dropped onto the window.
    inbox: Inbox,
    /// Libraries picked through File > Import subgraphs.
    imports: Inbox,
    group_dialog: Option<group_dialog::GroupDialog>,
    /// An export asked for while the document was still evaluating.
    pending_export: Option<crate::export::ExportOptions>,
    /// The export dialog's choices, while it is open.
    export_dialog: Option<crate::export::ExportOptions>,
    /// A document to open once the artist says what to do with unsaved changes.
    pending_open: Option<documents::PendingOpen>,
    /// A mesh file of several meshes, until the artist says how to import it.
    pending_import: Option<documents::PendingImport>,
    /// Wakes the app when something arrives from outside (a picked file),
    /// and lets work be started outside the frame's own pass.
    repaint: egui::Context,
    /// Native only: the path typed into the Open dialog.
    open_path: Option<String>,
    /// A notice across the top (what autosave restored) until dismissed or the first edit.
    banner: Option<String>,
    /// The node name under the pointer in the viewport.
    hover: Option<String>,
    /// Whether the keyboard shortcuts overlay is open.
    show_shortcuts: bool,
    timing: Timing,
    has_renderer: bool,
    /// The GPU device and egui's renderer (for thumbnails), when there is a GPU.
    render_state: Option<eframe::egui_wgpu::RenderState>,
    /// The graphics API the viewport draws with ("WebGPU", "WebGL2", "Vulkan", …).
    backend: &'static str,
    #[cfg(target_arch = "wasm32")]
    browser: Browser,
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
        configure_egui(&cc.egui_ctx);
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
            (document, banner, Browser { autosave, store, fragments: crate::web::FragmentInbox::listen(&cc.egui_ctx) })
        };
        #[allow(unused_mut, reason = "the browser opens a share link before the first frame")]
        let mut app = App {
            editor: Editor::new(document),
            graph: GraphView::default(),
            viewport: Viewport::default(),
            evaluation: EvalClient::new(&cc.egui_ctx),
            thumbnails: Thumbnails::default(),
            gallery: Default::default(),
            show_variations: false,
            inbox: Inbox::default(),
            imports: Inbox::default(),
            group_dialog: None,
            pending_export: None,
            export_dialog: None,
            pending_open: None,
            pending_import: None,
            repaint: cc.egui_ctx.clone(),
            open_path: None,
            banner,
            hover: None,
            show_shortcuts: false,
            timing: Timing::new(now_ms()),
            has_renderer,
            render_state: cc.wgpu_render_state.clone(),
            backend,
            #[cfg(target_arch = "wasm32")]
            browser,
        };
        // The restored document is stored already; a share link in the URL opens over it.
        #[cfg(target_arch = "wasm32")]
        {
            let revision = app.editor.revisions().document;
            app.browser.autosave.mark_written(revision);
            if let Some(fragment) = crate::web::take_fragment() {
                app.open_link(&fragment);
            }
        }
        app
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

/// The editor's egui settings, made before anything is drawn (also by the
/// start's floor, `start_floor.rs`, so that it measures the same setup).
pub fn configure_egui(ctx: &egui::Context) {
    // Light or dark as the system (the browser) prefers, and as it changes.
    ctx.set_theme(egui::ThemePreference::System);
    ctx.set_fonts(crate::fonts::definitions());
    // Labels are not text to select: Ctrl+C copies nodes.
    ctx.all_styles_mut(|style| style.interaction.selectable_labels = false);
}

impl eframe::App for App {
    fn ui(&mut self, ui: &mut Ui, frame: &mut eframe::Frame) {
        let now = now_ms();
        // Frames, not passes: egui runs a frame's UI again at once when a
        // pass asks to be discarded, and a second pass has nothing of its own
        // to time (its work-done callback would wait for the same submission
        // as the first's, and count one GPU frame twice).
        if ui.ctx().current_pass_index() == 0 {
            if let Some(render_state) = &self.render_state {
                self.timing.time_gpu_frames(&render_state.queue);
            }
            self.timing.frame_ms = now - self.timing.last_frame_at;
            self.timing.last_frame_at = now;
            self.timing.ui_ms = frame.info().cpu_usage.map(|seconds| f64::from(seconds) * 1000.0);
            self.timing.hear_edit_drawn(&self.viewport.draws());
        } else {
            self.timing.repeated_passes += 1;
        }
        let revisions_before = self.editor.revisions();
        // Where things were drawn last frame (for automation), before this frame records anew.
        let layout = crate::layout::take(ui.ctx());
        if let Some((_, graph)) = layout.iter().find(|(name, _)| name == "graph") {
            shortcuts::keep_tab_for_the_graph(ui.ctx(), *graph);
        }
        self.logic(ui.ctx(), now);
        if self.timing.first_geometry_ms.is_none() && self.viewport.shown().instances > 0 {
            self.timing.first_geometry_ms = Some(now);
            self.timing.await_first_geometry_drawn(now);
        }
        self.viewport.first_frame_finished = self.timing.first_frame_finished(now);
        // The callback is heard at a poll, and a poll needs a frame.
        if self.timing.first_geometry_ms.is_some() && !self.viewport.first_frame_finished {
            ui.ctx().request_repaint();
        }
        let status = Status::gather(self);
        // Once a frame: checking the thumbnails frees those of things gone.
        let thumbnails = match &self.render_state {
            Some(render_state) => self.thumbnails.textures(render_state, self.editor.document()),
            None => Default::default(),
        };
        egui::Panel::top("menu").show(ui, |ui| self.menu_bar(ui));
        self.banner(ui.ctx());
        egui::Panel::bottom("status").show(ui, |ui| status.show(ui));
        #[cfg(target_arch = "wasm32")]
        status.mirror_to_page(self.editor.document(), &crate::layout::to_json(&layout));
        #[cfg(not(target_arch = "wasm32"))]
        drop(layout);
        egui::Panel::right("properties").default_size(300.0).show(ui, |ui| self.side_panel(ui, &thumbnails));
        let graph_width = ui.available_width() * 0.45;
        egui::Panel::left("graph").default_size(graph_width).resizable(true).show(ui, |ui| self.graph_panel(ui));
        egui::CentralPanel::default().show(ui, |ui| self.viewport_panel(ui));
        self.dialogs(ui.ctx());
        self.shortcuts_key(ui.ctx());
        self.shortcuts_overlay(ui.ctx());
        self.variations_window(ui.ctx(), &thumbnails);
        // After the panels, so that the document's copy wins over any widget's.
        self.shortcuts(ui.ctx());
        self.end_of_frame(ui, revisions_before, now);
    }
}

impl App {
    /// The editor (for tests, which look at the document as the app leaves it).
    pub fn editor(&self) -> &Editor {
        &self.editor
    }

    /// The variations gallery (for tests).
    pub fn gallery(&self) -> &crate::gallery::Gallery {
        &self.gallery
    }

    /// What the viewport is asked to draw: a hovered variant, or the document's evaluation.
    fn viewed_snapshot(&self) -> Option<&crate::editor::Snapshot> {
        self.gallery.preview().or(self.editor.snapshot())
    }

    /// Whether the viewport, as `shown` leaves it, has an evaluation to
    /// upload and draw as this frame paints (none when the GPU could not
    /// hold the last one).
    fn upload_pending(&self, shown: &viewport::Shown) -> bool {
        self.has_renderer
            && shown.error.is_none()
            && self.viewed_snapshot().is_some_and(|s| shown.revision != Some(s.revision))
    }

    /// Ends a gesture when nothing is held, and keeps painting until an edit is on screen.
    fn end_of_frame(&mut self, ui: &Ui, before: crate::editor::Revisions, now: f64) {
        // A gesture (drag, typing in a field) ends when the pointer is up and
        // no field has focus: the next edit is a new undo step.
        if !ui.input(|i| i.pointer.any_down()) && ui.ctx().memory(|m| m.focused().is_none()) {
            self.editor.seal_history();
        }
        let changed = self.editor.revisions() != before;
        if self.editor.is_stale() || changed {
            self.timing.edit_at.get_or_insert(now);
            ui.ctx().request_repaint();
        } else if let Some(at) = self.timing.edit_at.take() {
            // This frame's painting uploads the new evaluation and draws the
            // view, when it shows the document (not a previewed variant); the
            // GPU's finish of that draw ends the edit.
            let drawing = self.gallery.preview().is_none()
                && self.upload_pending(&self.viewport.shown())
                && self.viewport.watch_next_draw();
            self.timing.edit_shown(at, now_ms(), drawing);
        }
    }
}
