//! The start's floor, for `cargo xtask bench-web floor` only (the
//! `start-floor` feature): the page starts this one-panel app instead of
//! the editor, on the same eframe, wgpu, egui setup and fonts, and writes
//! the editor's `first_geometry_ms` field at the start of its second frame,
//! the moment the editor writes it after its first frame with geometry, and
//! `first_geometry_drawn_ms` when the GPU has finished its first frame.
//!
//! What the editor's first frame costs beyond this app is the editor's own
//! work; what this app costs is the stack's, which no change to the editor
//! can take away (docs/performance.md, "The start's floor").

use eframe::egui;

/// A heading and a line of text in one panel; counts its frames.
#[derive(Default)]
pub struct StartFloor {
    frames: u32,
    /// The second frame's start, and when the GPU finished the first
    /// (written by the queue's work-done callback).
    second_frame_at: Option<f64>,
    first_drawn_at: std::sync::Arc<std::sync::Mutex<Option<f64>>>,
    written: bool,
}

impl StartFloor {
    /// With the editor's egui settings ([`crate::app::configure_egui`]).
    pub fn new(cc: &eframe::CreationContext<'_>) -> StartFloor {
        crate::app::configure_egui(&cc.egui_ctx);
        StartFloor::default()
    }
}

impl eframe::App for StartFloor {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        if ui.ctx().current_pass_index() == 0 {
            self.frames += 1;
            if self.frames == 2 {
                self.second_frame_at = Some(crate::files::now_ms());
                // Asked before this frame submits: it ends the first frame.
                if let Some(render_state) = frame.wgpu_render_state() {
                    let drawn = self.first_drawn_at.clone();
                    render_state.queue.on_submitted_work_done(move || {
                        if let Ok(mut drawn) = drawn.lock() {
                            *drawn = Some(crate::files::now_ms());
                        }
                    });
                }
            }
        }
        let drawn = self.first_drawn_at.lock().ok().and_then(|drawn| *drawn);
        if let (Some(second), Some(drawn), false) = (self.second_frame_at, drawn, self.written) {
            self.written = true;
            let timings = web_sys::window().and_then(|w| w.document()).and_then(|d| d.get_element_by_id("timings"));
            if let Some(timings) = timings {
                let json = serde_json::json!({ "first_geometry_ms": second, "first_geometry_drawn_ms": drawn });
                timings.set_text_content(Some(&json.to_string()));
            }
        }
        egui::CentralPanel::default().show(ui, |ui| {
            ui.heading("Greeble");
            ui.label("The start's floor: eframe, wgpu and egui with the editor's fonts, and no editor.");
        });
        // The callback is heard at a poll, and a poll needs a frame.
        if !self.written {
            ui.ctx().request_repaint();
        }
    }
}
