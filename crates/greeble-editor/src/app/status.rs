//! The status line: one value built once per frame from what the viewport
//! actually shows and what the editor knows, drawn in the status bar and,
//! in the browser, mirrored into the page's `#status` (an aria-live region
//! for screen readers, read by the browser tests) and `#timings` (JSON for
//! benchmarks). It never claims what the viewport does not show.

use eframe::egui::{self, Color32, Ui};

use super::App;
use crate::notices::{Level, Notice};

/// What the status says while the viewport previews a variant.
const PREVIEWING: &str = "previewing a variant (click it to adopt it)";

/// Everything the status line says, gathered at the start of a frame.
pub struct Status {
    /// Instances on screen, when the viewport draws an evaluation.
    pub shown: Option<usize>,
    /// The budget cut what is shown.
    pub truncated: bool,
    pub evaluating: bool,
    /// The viewport shows a variant of the gallery (hovered), not the document.
    pub previewing: bool,
    /// The viewport does not show the document as it is (and why, naming the node).
    pub older: Option<String>,
    /// Instances that could not be drawn (GPU limits or memory).
    pub not_drawn: Option<String>,
    pub eval_ms: Option<f64>,
    /// From the last edit to the frame that shows it, and to the GPU's
    /// finish of the view's draw of it (see `Timing`).
    pub edit_to_frame_ms: Option<f64>,
    pub edit_to_frame_drawn_ms: Option<f64>,
    /// The interval between the last two updates.
    pub frame_ms: f64,
    /// The interval between the GPU's finishing frames.
    pub gpu_frame_ms: Option<f64>,
    /// The UI thread's time for the last frame, its painting included.
    pub ui_ms: Option<f64>,
    /// The GPU's time for the view's last draw (see `ViewDraws::gpu_ms`).
    pub view_gpu_ms: Option<f64>,
    /// How long the newest generation of variants took to make its first
    /// (from asking to the thumbnail's texture).
    pub first_variant_ms: Option<f64>,
    /// When the viewport first showed geometry (in the browser, since the navigation began).
    pub first_geometry_ms: Option<f64>,
    /// When the GPU had finished drawing that frame.
    pub first_geometry_drawn_ms: Option<f64>,
    /// How long the last export took, its files written and offered.
    pub export_ms: Option<f64>,
    /// How many frames ran their UI a second time (egui discarded a pass).
    pub repeated_passes: u64,
    /// How many frames drew the view again (see `ViewDraws::submitted`).
    pub views_drawn: u64,
    /// The samples per pixel of the view's last frame (see `Viewport::view_samples`).
    pub view_samples: u32,
    pub undo_steps: usize,
    pub scope: Option<String>,
    pub banner: Option<String>,
    pub hover: Option<String>,
    pub errors: usize,
    pub warnings: usize,
    pub backend: &'static str,
    pub notice: Option<Notice>,
    /// Evaluation runs off the UI thread.
    pub worker: bool,
    /// The evaluation revision on screen (benchmarks wait for it to change).
    pub revision: Option<u64>,
}

impl Status {
    pub fn gather(app: &App) -> Status {
        let editor = &app.editor;
        let shown = app.viewport.shown();
        let draws = app.viewport.draws();
        let preview = app.gallery.preview();
        let snapshot = app.viewed_snapshot();
        let (shown_count, truncated, eval_ms, revision) = match (&shown.revision, snapshot) {
            (Some(r), Some(s)) if *r == s.revision => {
                (Some(shown.instances), s.evaluation.report.truncated, Some(s.eval_ms), Some(*r))
            }
            (Some(r), _) => (Some(shown.instances), shown.truncated, None, Some(*r)),
            // Without a GPU nothing is drawn; the evaluation is still counted.
            (None, Some(s)) if !app.has_renderer => {
                (Some(s.evaluation.instances.len()), s.evaluation.report.truncated, Some(s.eval_ms), Some(s.revision))
            }
            (None, _) => (None, false, None, None),
        };
        // A result the GPU cannot hold is an error of its own (the problems list shows it first).
        let errors = editor.problems().iter().filter(|p| p.is_error()).count() + usize::from(shown.error.is_some());
        // Evaluating, or the new evaluation is not drawn yet (it is uploaded as this frame paints).
        let evaluating = editor.is_stale() || app.upload_pending(&shown);
        let previewing = preview.is_some();
        // The same words as the notice over the viewport.
        let older = if !evaluating && revision.is_some() { editor.stale_reason() } else { None };
        Status {
            shown: shown_count,
            truncated,
            evaluating,
            previewing,
            older,
            not_drawn: shown.error.clone(),
            eval_ms,
            edit_to_frame_ms: app.timing.edit_to_frame_ms,
            edit_to_frame_drawn_ms: app.timing.edit_to_frame_drawn_ms,
            frame_ms: app.timing.frame_ms,
            gpu_frame_ms: app.timing.gpu_frame_ms,
            ui_ms: app.timing.ui_ms,
            view_gpu_ms: draws.gpu_ms,
            first_variant_ms: app.gallery.generations.last().and_then(|g| g.first_made_ms),
            first_geometry_ms: app.timing.first_geometry_ms,
            first_geometry_drawn_ms: app.timing.first_geometry_drawn_ms(),
            export_ms: app.timing.export_ms,
            repeated_passes: app.timing.repeated_passes,
            views_drawn: draws.submitted,
            view_samples: app.viewport.view_samples(),
            undo_steps: editor.history().len(),
            scope: editor.scope().map(str::to_owned),
            banner: app.banner.clone(),
            hover: app.hover.clone(),
            errors,
            warnings: editor.problems().iter().filter(|p| !p.is_error()).count(),
            backend: app.backend,
            notice: editor.notice().cloned(),
            worker: app.evaluation.off_the_ui_thread(),
            revision,
        }
    }

    /// The line as text, its parts separated by ` | ` (the browser tests read it).
    pub fn text(&self) -> String {
        let mut parts = Vec::new();
        if let Some(n) = self.shown {
            parts.push(format!("{n} instances"));
        }
        if self.truncated {
            parts.push("truncated".into());
        }
        if self.evaluating {
            parts.push("evaluating".into());
        }
        if self.previewing {
            parts.push(PREVIEWING.into());
        }
        if let Some(older) = &self.older {
            parts.push(older.clone());
        }
        if let Some(e) = &self.not_drawn {
            parts.push(format!("not drawn: {e}"));
        }
        parts.push(format!("{} undo steps", self.undo_steps));
        if let Some(scope) = &self.scope {
            parts.push(format!("editing {scope}"));
        }
        if let Some(banner) = &self.banner {
            parts.push(banner.clone());
        }
        if let Some(hover) = &self.hover {
            parts.push(format!("over {hover}"));
        }
        parts.push(format!("{} errors, {} warnings", self.errors, self.warnings));
        parts.push(self.backend.to_owned());
        if let Some(n) = &self.notice {
            parts.push(n.text.clone());
        }
        parts.join(" | ")
    }

    /// Draws the status bar.
    pub fn show(&self, ui: &mut Ui) {
        const WARN: Color32 = Color32::from_rgb(240, 170, 60);
        const ERROR: Color32 = Color32::from_rgb(230, 90, 80);
        ui.horizontal(|ui| {
            match self.shown {
                Some(n) => ui.label(format!("{n} instances")),
                None => ui.label("no instances yet"),
            };
            if let Some(ms) = self.eval_ms {
                ui.separator();
                ui.label(format!("eval {ms:.1} ms"));
            }
            if self.truncated {
                ui.separator();
                ui.colored_label(WARN, "⚠ truncated (see the viewport)");
            }
            if self.evaluating {
                ui.separator();
                ui.add(egui::Spinner::new().size(12.0));
                ui.label("evaluating");
            }
            if self.previewing {
                ui.separator();
                ui.colored_label(WARN, PREVIEWING);
            }
            if let Some(older) = &self.older {
                ui.separator();
                ui.colored_label(WARN, older);
            }
            if let Some(e) = &self.not_drawn {
                ui.separator();
                ui.colored_label(ERROR, format!("not drawn: {e}"));
            }
            ui.separator();
            // The edit on screen once the GPU has drawn it; until then, its frame.
            if let Some(ms) = self.edit_to_frame_drawn_ms.or(self.edit_to_frame_ms) {
                ui.label(format!("edit to frame {ms:.1} ms"));
                ui.separator();
            }
            // What a frame costs, not the interval between frames (which is
            // the time between two inputs when nothing moves): the UI
            // thread's part and the GPU's drawing of the view.
            if let Some(ms) = self.ui_ms {
                ui.label(format!("frame {ms:.1} ms"));
                ui.separator();
            }
            if let Some(ms) = self.view_gpu_ms {
                ui.label(format!("view {ms:.1} ms"));
                ui.separator();
            }
            let counts = format!("{} errors, {} warnings", self.errors, self.warnings);
            if self.errors > 0 {
                ui.colored_label(ERROR, counts)
            } else {
                ui.label(counts)
            };
            ui.separator();
            ui.label(self.backend);
            if let Some(notice) = &self.notice {
                ui.separator();
                match notice.level {
                    Level::Error => ui.colored_label(ERROR, &notice.text),
                    Level::Warning => ui.colored_label(WARN, &notice.text),
                    Level::Info => ui.label(&notice.text),
                };
            }
        });
    }

    /// Writes the line into the page's `#status`, the timings into
    /// `#timings` and where named parts of the UI are into `#layout`.
    #[cfg(target_arch = "wasm32")]
    pub fn mirror_to_page(&self, document: &greeble_graph::Document, layout: &str) {
        let Some(page) = web_sys::window().and_then(|w| w.document()) else { return };
        if let Some(element) = page.get_element_by_id("layout")
            && element.text_content().as_deref() != Some(layout)
        {
            element.set_text_content(Some(layout));
        }
        let text = self.text();
        if let Some(status) = page.get_element_by_id("status")
            && status.text_content().as_deref() != Some(text.as_str())
        {
            status.set_text_content(Some(&text));
            page.set_title(&format!("Greeble: {}", document.name));
        }
        if let Some(timings) = page.get_element_by_id("timings") {
            let json = serde_json::json!({
                "instances": self.shown,
                "generation": self.revision,
                "eval_ms": self.eval_ms,
                "edit_to_frame_ms": self.edit_to_frame_ms,
                "edit_to_frame_drawn_ms": self.edit_to_frame_drawn_ms,
                "frame_ms": self.frame_ms,
                "gpu_frame_ms": self.gpu_frame_ms,
                "ui_ms": self.ui_ms,
                "view_gpu_ms": self.view_gpu_ms,
                "first_variant_ms": self.first_variant_ms,
                "first_geometry_ms": self.first_geometry_ms,
                "first_geometry_drawn_ms": self.first_geometry_drawn_ms,
                "export_ms": self.export_ms,
                "repeated_passes": self.repeated_passes,
                "views_drawn": self.views_drawn,
                "view_samples": self.view_samples,
                "worker": self.worker,
            });
            timings.set_text_content(Some(&json.to_string()));
        }
    }
}
