//! The 3D viewport: greeble-render's renderer drawing into a view texture of
//! its own, copied into egui's pass by a paint callback, an orbit camera
//! driven by mouse and touchpad, the view options (colours, grid, smooth
//! edges, frame all), and picking: what the pointer is over or clicked (see
//! `greeble::pick`).
//!
//! The callback uploads an evaluation by its revision (so nothing is
//! uploaded twice) and records what it drew in [`Shown`], which is what the
//! status line reports, and counts and times the frames in which the view
//! was drawn again rather than copied ([`ViewDraws`]: benchmarks time the
//! view by them, the status line shows the GPU's time for the last).

use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::{Arc, Mutex};

use eframe::egui::{self, Ui};
use eframe::egui_wgpu::{self, CallbackResources, CallbackTrait, ScreenDescriptor};
use greeble::Evaluation;
use greeble_graph::{Edit, Settings};
use greeble_render::{ColorScheme, OrbitCamera, Renderer, ViewStyle, ViewTexture};

use crate::editor::{Editor, Snapshot};
use crate::files::now_ms;

/// Creates the renderer and its view texture in egui's callback resources
/// (once, at start-up), for the first frame: the first frame with instances
/// is drawn with one sample into a plain texture, and the next ones into the
/// sRGB one, smoothed (see [`Paint`]'s `first_frame`), so that the start
/// does not wait for the multisampled textures and pipelines (about 0.12 s
/// of the first frame on SwiftShader) nor for the first use of the sRGB
/// store (about 0.2 s of the GPU process's CPU there).
pub fn install(render_state: &egui_wgpu::RenderState) {
    let smoothed_samples = ViewTexture::samples_on(&render_state.adapter);
    let view = ViewTexture::for_first_frame(&render_state.device, render_state.target_format);
    let renderer = Renderer::new(&render_state.device, view.target_format());
    // A WebGPU browser calls back when the GPU is done; wgpu elsewhere
    // (its GL backend in the browser, every native one) hears it only at a
    // later submission or poll.
    let calls_back =
        cfg!(target_arch = "wasm32") && render_state.adapter.get_info().backend == wgpu::Backend::BrowserWebGpu;
    let resources = Resources { renderer, view, smoothed_samples, hears_at_submissions: !calls_back };
    render_state.renderer.write().callback_resources.insert(resources);
}

/// How often a view whose GPU is heard only at submissions asks for a
/// frame while a draw is unheard, so that its finish is heard this late at most.
const UNHEARD_DRAW_POLL: std::time::Duration = std::time::Duration::from_millis(30);

/// How long after its submission an unheard draw keeps frames coming (a
/// draw of 100k overlapping cubes takes tens of seconds on a software GPU;
/// a GPU that never says, lost, must not keep the app painting).
const UNHEARD_DRAW_PATIENCE_MS: f64 = 120_000.0;

struct Resources {
    renderer: Renderer,
    view: ViewTexture,
    /// The samples per pixel of a view with smoothed edges on this GPU.
    smoothed_samples: u32,
    /// Whether the GPU's finish of a draw is heard only at a later
    /// submission or poll (see [`install`]), so that frames must keep coming.
    hears_at_submissions: bool,
}

/// What the viewport draws, as its last upload left it (written by the
/// paint callback, read by the status line).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Shown {
    /// The evaluation revision on screen.
    pub revision: Option<u64>,
    pub instances: usize,
    pub truncated: bool,
    /// Why the latest evaluation is not drawn (GPU limits or memory).
    pub error: Option<String>,
}

/// The view's draws: how many, and when the GPU finished them (written by
/// the paint callback as it submits one, and by the queue's work-done
/// callback as the GPU finishes it; read by the app's timings).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ViewDraws {
    /// Frames whose callback drew the view again since start-up (the others
    /// copied the last one); the last draw submitted is number `submitted`.
    pub submitted: u64,
    /// The last draw the GPU is known to have finished (0 before the first).
    pub finished: u64,
    /// When it finished, on [`now_ms`]'s clock, as heard: a WebGPU browser
    /// calls back when the GPU is done; elsewhere wgpu hears it at a later
    /// submission or poll, and the view keeps frames coming while a draw is
    /// unheard, so up to a frame and [`UNHEARD_DRAW_POLL`] later.
    pub finished_at: f64,
    /// The GPU's time for that draw: from its submission, or from the finish
    /// of the view's draw before it if the GPU was still busy with that, to
    /// its own finish. Other work queued ahead of it (egui's last frame, a
    /// thumbnail, the uploads submitted with it) counts too: it is what the
    /// view waited for. The interval between updates does not show it where
    /// submitting does not wait (WebGPU), nor where frames are far apart.
    pub gpu_ms: Option<f64>,
    /// When the last draw was submitted.
    pub submitted_at: f64,
    /// A draw whose finish the app waits for (an edit's), and when it came.
    pub watched: Option<u64>,
    pub watched_at: Option<f64>,
}

impl ViewDraws {
    /// Counts a draw just submitted at `at`; returns its number.
    fn submit(&mut self, at: f64) -> u64 {
        self.submitted += 1;
        self.submitted_at = at;
        self.submitted
    }

    /// Whether a draw submitted is still unheard at `now`, and not so long
    /// that the GPU is taken never to say.
    fn awaits_word(&self, now: f64) -> bool {
        self.finished < self.submitted && now - self.submitted_at < UNHEARD_DRAW_PATIENCE_MS
    }

    /// The GPU finished draw `number`, submitted at `submitted_at`, heard at `at`.
    fn finish(&mut self, number: u64, submitted_at: f64, at: f64) {
        // A queue runs its submissions in order: a draw queued behind the
        // previous one starts when that one ends.
        let began = if self.finished > 0 { submitted_at.max(self.finished_at) } else { submitted_at };
        self.gpu_ms = Some((at - began).max(0.0));
        self.finished = number;
        self.finished_at = at;
        if self.watched == Some(number) {
            self.watched_at = Some(at);
        }
    }
}

/// The viewport's own state.
pub struct Viewport {
    pub camera: OrbitCamera,
    pub style: ViewStyle,
    /// The instance origin outlined (the active node's).
    pub highlight: Option<u32>,
    /// The placements marked with their points and normals (a selected detail's).
    pub marked: Option<crate::markers::Marked>,
    markers: crate::markers::Markers,
    /// Frame the scene when the next evaluation arrives (after opening a file).
    pub frame_next: bool,
    framed_revision: Option<u64>,
    /// The last hover pick, reused while nothing it depends on moved.
    hovered: Option<(HoverKey, Option<u32>)>,
    shown: Arc<Mutex<Shown>>,
    draws: Arc<Mutex<ViewDraws>>,
    /// Whether the edges are smoothed (anti-aliased with several samples
    /// per pixel where the GPU allows; off, a frame costs less).
    pub smooth_edges: bool,
    /// The samples per pixel of the view's last frame (0 before the first).
    view_samples: Arc<AtomicU32>,
    /// Whether the GPU has finished the first frame with instances (the app
    /// hears it): until then the view keeps that frame's formats, so that
    /// making the next frame's pipelines does not delay it.
    pub first_frame_finished: bool,
}

/// What a hover pick depends on: the pointer, the camera and the instances' revision.
type HoverKey = (egui::Pos2, OrbitCamera, u64);

impl Default for Viewport {
    fn default() -> Self {
        Viewport {
            camera: OrbitCamera::default(),
            style: ViewStyle::default(),
            highlight: None,
            marked: None,
            markers: Default::default(),
            frame_next: true,
            framed_revision: None,
            hovered: None,
            shown: Default::default(),
            draws: Default::default(),
            smooth_edges: true,
            view_samples: Default::default(),
            first_frame_finished: false,
        }
    }
}

/// One frame's draw: uploads the instances if they changed, sets the frame's
/// uniforms and draws it into the view texture (before egui's pass), then
/// copies it into egui's pass.
struct Paint {
    evaluation: Arc<Evaluation>,
    meshes: Arc<Vec<Arc<greeble::MeshAsset>>>,
    materials: Arc<crate::editor::Materials>,
    revision: u64,
    camera: OrbitCamera,
    style: ViewStyle,
    highlight: Option<u32>,
    size: [u32; 2],
    shown: Arc<Mutex<Shown>>,
    draws: Arc<Mutex<ViewDraws>>,
    /// Asked to paint again when the GPU has finished a draw (so that the
    /// app hears it without waiting for input).
    repaint: egui::Context,
    /// Whether the GPU has not yet finished the first frame with instances
    /// (none on screen yet included): the view keeps its first frame's
    /// formats until it has.
    first_frame: bool,
    /// Whether to draw with smoothed edges (the artist's choice) after that.
    smooth_edges: bool,
    view_samples: Arc<AtomicU32>,
}

impl CallbackTrait for Paint {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen: &ScreenDescriptor,
        _encoder: &mut wgpu::CommandEncoder,
        resources: &mut CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let Some(res) = resources.get_mut::<Resources>() else { return Vec::new() };
        if !self.first_frame {
            res.view.set_samples(device, if self.smooth_edges { res.smoothed_samples } else { 1 });
            res.renderer.set_target(device, res.view.target_format());
        }
        self.view_samples.store(res.view.target_format().samples, Ordering::Relaxed);
        res.renderer.set_meshes(device, &self.meshes);
        res.renderer.set_materials(queue, &self.materials.table, &self.materials.of_meshes);
        let result = res.renderer.update_instances(device, queue, &self.evaluation.instances, self.revision);
        if let Ok(mut shown) = self.shown.lock() {
            match result {
                Ok(stats) if !stats.skipped => {
                    *shown = Shown {
                        revision: Some(self.revision),
                        instances: self.evaluation.instances.len(),
                        truncated: self.evaluation.report.truncated,
                        error: None,
                    };
                }
                Ok(_) => {}
                Err(e) => shown.error = Some(e.to_string()),
            }
            if let Some(e) = res.renderer.take_allocation_error() {
                *shown = Shown { error: Some(e.to_string()), ..Shown::default() };
            }
        }
        res.renderer.update_highlight(device, queue, &self.evaluation.instances, self.highlight);
        res.renderer.prepare(queue, &self.camera, self.size, &self.style);
        if res.view.render(device, queue, &res.renderer, self.size) {
            self.time_draw(queue);
        }
        if res.hears_at_submissions && self.draws.lock().is_ok_and(|draws| draws.awaits_word(now_ms())) {
            self.repaint.request_repaint_after(UNHEARD_DRAW_POLL);
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &CallbackResources,
    ) {
        if let Some(res) = resources.get::<Resources>() {
            res.view.present(pass);
        }
    }
}

impl Paint {
    /// Counts the draw just submitted and asks to hear when the GPU has
    /// finished it (the view submits its own commands, so that is this draw).
    fn time_draw(&self, queue: &wgpu::Queue) {
        let submitted_at = now_ms();
        let Ok(number) = self.draws.lock().map(|mut draws| draws.submit(submitted_at)) else { return };
        let (draws, repaint) = (self.draws.clone(), self.repaint.clone());
        queue.on_submitted_work_done(move || {
            if let Ok(mut draws) = draws.lock() {
                draws.finish(number, submitted_at, now_ms());
            }
            repaint.request_repaint();
        });
    }
}

/// Over the viewport when the budget cut the result: how many instances
/// there are, and buttons to raise the budget or the depth limit.
pub fn limits_notice(ui: &mut Ui, editor: &mut Editor) {
    let Some(report) = editor.snapshot().map(|s| s.evaluation.report) else { return };
    if !report.truncated {
        return;
    }
    let settings = editor.document().settings.clone();
    egui::Frame::popup(ui.style()).show(ui, |ui| {
        ui.colored_label(
            egui::Color32::from_rgb(240, 170, 60),
            format!(
                "⚠ Truncated: the budget of {} instances stopped the evaluation; what is drawn is incomplete.",
                report.instances
            ),
        );
        ui.horizontal(|ui| {
            let effective = settings.budget.min(editor.allowance());
            let budget = effective.saturating_mul(2).min(greeble_graph::MAX_BUDGET);
            if budget > effective && ui.button(format!("raise the budget to {budget}")).clicked() {
                raise_budget(editor, budget);
            }
            let depth = settings.max_depth.saturating_mul(2).min(greeble::eval::MAX_DEPTH_LIMIT);
            if depth > settings.max_depth && ui.button(format!("raise the depth limit to {depth}")).clicked() {
                editor.apply_or_report(Edit::SetSettings(Settings { max_depth: depth, ..settings.clone() }));
            }
        });
    });
}

/// Over the foot of the viewport when it does not show the document as it
/// is (an error stopped the evaluation, or a field does not read): why, and
/// which node.
pub fn stale_notice(ctx: &egui::Context, viewport: egui::Rect, reason: &str) {
    let area = egui::Area::new(egui::Id::new("stale-notice"))
        .pivot(egui::Align2::CENTER_BOTTOM)
        .fixed_pos(viewport.center_bottom() - egui::vec2(0.0, 12.0))
        .show(ctx, |ui| {
            ui.set_max_width(viewport.width() - 24.0);
            egui::Frame::popup(ui.style()).show(ui, |ui| {
                ui.colored_label(egui::Color32::from_rgb(240, 140, 90), format!("⚠ {reason}"));
            });
        });
    crate::layout::record(ctx, "stale-notice", area.response.rect);
}

/// Over the corner of the viewport when colouring by depth: which colour is
/// which depth below the root.
pub fn depth_legend(ctx: &egui::Context, viewport: egui::Rect) {
    let area = egui::Area::new(egui::Id::new("depth-legend"))
        .pivot(egui::Align2::RIGHT_TOP)
        .fixed_pos(viewport.right_top() + egui::vec2(-8.0, 8.0))
        .show(ctx, |ui| {
            egui::Frame::popup(ui.style()).show(ui, |ui| {
                ui.horizontal(|ui| {
                    ui.label("depth");
                    for (depth, [r, g, b, _]) in greeble::palette::DEPTH.into_iter().enumerate() {
                        let colour = egui::Color32::from(egui::Rgba::from_rgb(r, g, b));
                        ui.label(egui::RichText::new(format!(" {depth} ")).background_color(colour).color(egui::Color32::BLACK));
                    }
                })
                .response
                .on_hover_text("Details on the root are depth 0, their details 1, and so on; depth 8 takes depth 0's colour again.");
            });
        });
    crate::layout::record(ctx, "depth-legend", area.response.rect);
}

/// The artist raised the budget: evaluations may make that many instances,
/// and the document asks for at least that many.
pub fn raise_budget(editor: &mut Editor, budget: u64) {
    editor.allow_instances(editor.allowance().max(budget));
    let settings = editor.document().settings.clone();
    if settings.budget < budget {
        editor.apply_or_report(Edit::SetSettings(Settings { budget, ..settings }));
    }
}

/// Hovering is picked only below this many instances (a click always is).
const HOVER_PICK_LIMIT: usize = 200_000;

/// What the pointer did to the instances this frame: origins of the instances
/// under it, when it is over one.
#[derive(Default)]
pub struct Picks {
    /// A click: `Some(None)` is a click on empty space.
    pub clicked: Option<Option<u32>>,
    pub hovered: Option<u32>,
}

impl Viewport {
    /// What the viewport draws, as of its last upload.
    pub fn shown(&self) -> Shown {
        self.shown.lock().map(|s| s.clone()).unwrap_or_default()
    }

    /// The view's draws since start-up (a frame in which nothing it shows
    /// changed copies the last one instead), and the GPU's time for them.
    pub fn draws(&self) -> ViewDraws {
        self.draws.lock().map(|d| *d).unwrap_or_default()
    }

    /// Watches the next draw (this frame's, if it draws the view): its finish
    /// shows in [`ViewDraws::watched_at`]. Returns whether it is watched.
    pub fn watch_next_draw(&self) -> bool {
        let Ok(mut draws) = self.draws.lock() else { return false };
        draws.watched = Some(draws.submitted + 1);
        draws.watched_at = None;
        true
    }

    /// The samples per pixel the view drew its last frame with (0 before the first).
    pub fn view_samples(&self) -> u32 {
        self.view_samples.load(Ordering::Relaxed)
    }

    /// The instance under a point of the viewport's rect.
    fn pick(&self, snapshot: &Snapshot, rect: egui::Rect, at: egui::Pos2) -> Option<u32> {
        let evaluation = &snapshot.evaluation;
        let bounds = evaluation.instances.bounds()?;
        let radius = bounds.extent().length().max(1e-3);
        let inverse = self.camera.view_projection(rect.width() / rect.height().max(1.0), radius).inverse();
        let ndc =
            glam::vec2((at.x - rect.min.x) / rect.width() * 2.0 - 1.0, 1.0 - (at.y - rect.min.y) / rect.height() * 2.0);
        // From the eye, not the near plane: the renderer's near plane depends on
        // its own scene radius, and nothing in front of the eye is hidden anyway.
        let eye = self.camera.eye();
        let far = inverse.project_point3(ndc.extend(1.0));
        evaluation.instances.pick(eye, far - eye, &snapshot.meshes).map(|hit| hit.origin)
    }

    /// Draws the viewport filling `ui`, handling camera input; says what was picked.
    pub fn show(&mut self, ui: &mut Ui, snapshot: Option<&Snapshot>) -> Picks {
        let rect = ui.available_rect_before_wrap();
        let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
        let mut picks = Picks::default();
        if let Some(snapshot) = snapshot {
            let evaluation = &snapshot.evaluation;
            if response.clicked()
                && let Some(at) = response.interact_pointer_pos()
            {
                picks.clicked = Some(self.pick(snapshot, rect, at));
            } else if evaluation.instances.len() <= HOVER_PICK_LIMIT
                && !response.dragged()
                && let Some(at) = response.hover_pos()
            {
                // Picked again only when the pointer, the camera or the instances moved.
                let key = (at, self.camera, snapshot.revision);
                picks.hovered = match &self.hovered {
                    Some((k, hit)) if *k == key => *hit,
                    _ => {
                        let hit = self.pick(snapshot, rect, at);
                        self.hovered = Some((key, hit));
                        hit
                    }
                };
            }
        }
        let aspect = rect.width() / rect.height().max(1.0);
        if let Some(snapshot) = snapshot
            && self.frame_next
            && self.framed_revision != Some(snapshot.revision)
            && let Some(bounds) = snapshot.evaluation.instances.bounds()
        {
            self.camera.frame(&bounds, aspect);
            self.frame_next = false;
            self.framed_revision = Some(snapshot.revision);
        }
        // Orbit with the primary button, pan with the secondary or middle one
        // (or Shift + primary), zoom with the wheel or a pinch.
        let delta = response.drag_delta();
        let shift = ui.input(|i| i.modifiers.shift);
        if response.dragged_by(egui::PointerButton::Primary) && !shift {
            self.camera.orbit(glam::vec2(delta.x, delta.y), rect.height());
        } else if response.dragged_by(egui::PointerButton::Secondary)
            || response.dragged_by(egui::PointerButton::Middle)
            || (response.dragged_by(egui::PointerButton::Primary) && shift)
        {
            self.camera.pan(glam::vec2(delta.x, delta.y), rect.height());
        }
        if response.hovered() {
            let (scroll, zoom) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
            if scroll != 0.0 {
                self.camera.dolly((-scroll * 0.002).exp());
            }
            if zoom != 1.0 {
                self.camera.dolly(1.0 / zoom);
            }
            if !ui.ctx().egui_wants_keyboard_input() && ui.input(|i| i.key_pressed(egui::Key::F)) {
                self.frame_all();
            }
        }
        // The background until the first frame is drawn (and with no document).
        let b = greeble_render::BACKGROUND;
        let srgb = egui::Rgba::from_rgb(b.r as f32, b.g as f32, b.b as f32);
        ui.painter_at(rect).rect_filled(rect, 0.0, egui::Color32::from(srgb));
        let Some(snapshot) = snapshot else { return picks };
        // The view texture's size: the pixels egui gives the callback (its
        // edges rounded, as `egui::PaintCallbackInfo::viewport_in_pixels`
        // rounds them), so that the copy maps texel to pixel.
        let ppp = ui.ctx().pixels_per_point();
        let pixels = |from: f32, to: f32| ((to * ppp).round() - (from * ppp).round()).max(1.0) as u32;
        let size = [pixels(rect.min.x, rect.max.x), pixels(rect.min.y, rect.max.y)];
        let paint = Paint {
            evaluation: snapshot.evaluation.clone(),
            meshes: snapshot.meshes.clone(),
            materials: snapshot.materials.clone(),
            revision: snapshot.revision,
            camera: self.camera,
            style: self.style,
            highlight: self.highlight,
            size,
            shown: self.shown.clone(),
            draws: self.draws.clone(),
            repaint: ui.ctx().clone(),
            first_frame: !self.first_frame_finished,
            smooth_edges: self.smooth_edges,
            view_samples: self.view_samples.clone(),
        };
        ui.painter_at(rect).add(egui_wgpu::Callback::new_paint_callback(rect, paint));
        if let Some(marked) = self.marked
            && let Some(bounds) = snapshot.evaluation.instances.bounds()
        {
            let (markers, total) = self.markers.of(snapshot, marked);
            let radius = bounds.extent().length().max(1e-3);
            crate::markers::paint(&ui.painter_at(rect), rect, &self.camera, radius, markers);
            if total > markers.len() {
                let text = format!("points shown on the first {} of {total} placements", markers.len());
                ui.painter_at(rect).text(
                    rect.left_bottom() + egui::vec2(8.0, -8.0),
                    egui::Align2::LEFT_BOTTOM,
                    text,
                    egui::FontId::proportional(12.0),
                    egui::Color32::from_gray(220),
                );
            }
        }
        picks
    }

    /// Frames the whole scene when the next frame draws.
    pub fn frame_all(&mut self) {
        self.frame_next = true;
        self.framed_revision = None;
    }

    /// Frames the scene once a newer evaluation than the one shown arrives
    /// (after opening a document).
    pub fn frame_next_evaluation(&mut self) {
        self.frame_next = true;
    }

    /// The view options, for a toolbar.
    pub fn options(&mut self, ui: &mut Ui) {
        ui.label("colour by");
        ui.selectable_value(&mut self.style.colors, ColorScheme::Material, "material");
        ui.selectable_value(&mut self.style.colors, ColorScheme::Shape, "shape");
        ui.selectable_value(&mut self.style.colors, ColorScheme::Depth, "depth");
        ui.checkbox(&mut self.style.grid, "grid");
        let smooth = ui
            .checkbox(&mut self.smooth_edges, "smooth edges")
            .on_hover_text("Anti-aliased edges (four samples per pixel); off, a frame of many instances costs less");
        crate::layout::record(ui.ctx(), "view/smooth-edges", smooth.rect);
        if ui.button("Frame all").on_hover_text("F over the viewport").clicked() {
            self.frame_all();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{UNHEARD_DRAW_PATIENCE_MS, ViewDraws};

    #[test]
    fn a_draw_s_gpu_time_starts_at_its_submission_or_behind_the_draw_before_it() {
        let mut draws = ViewDraws::default();
        assert_eq!(draws.submit(100.0), 1);
        draws.finish(1, 100.0, 340.0);
        assert_eq!((draws.finished, draws.finished_at, draws.gpu_ms), (1, 340.0, Some(240.0)));
        // Submitted while the GPU was idle: from its submission.
        assert_eq!(draws.submit(1000.0), 2);
        draws.finish(2, 1000.0, 1100.0);
        assert_eq!(draws.gpu_ms, Some(100.0));
        // Two queued: the second starts when the first ends.
        let (third, fourth) = (draws.submit(2000.0), draws.submit(2010.0));
        draws.finish(third, 2000.0, 2500.0);
        draws.finish(fourth, 2010.0, 2800.0);
        assert_eq!((draws.submitted, draws.finished, draws.gpu_ms), (4, 4, Some(300.0)));
    }

    #[test]
    fn a_watched_draw_s_finish_is_kept_as_later_ones_come() {
        let mut draws = ViewDraws { submitted: 6, watched: Some(7), ..ViewDraws::default() };
        let (seventh, eighth) = (draws.submit(60.0), draws.submit(70.0));
        draws.finish(6, 0.0, 50.0);
        assert_eq!(draws.watched_at, None);
        draws.finish(seventh, 60.0, 400.0);
        draws.finish(eighth, 70.0, 700.0);
        assert_eq!((draws.watched, draws.watched_at, draws.finished_at), (Some(7), Some(400.0), 700.0));
    }

    #[test]
    fn frames_keep_coming_while_a_draw_is_unheard_and_no_longer_than_the_patience() {
        let mut draws = ViewDraws::default();
        assert!(!draws.awaits_word(0.0), "nothing drawn, nothing to hear");
        let number = draws.submit(1000.0);
        assert!(draws.awaits_word(1030.0));
        assert!(draws.awaits_word(1000.0 + UNHEARD_DRAW_PATIENCE_MS - 1.0));
        assert!(!draws.awaits_word(1000.0 + UNHEARD_DRAW_PATIENCE_MS), "a GPU that never says");
        draws.finish(number, 1000.0, 1200.0);
        assert!(!draws.awaits_word(1300.0));
    }
}
