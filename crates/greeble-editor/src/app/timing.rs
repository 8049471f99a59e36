//! The app's own timings: frame and edit-to-frame times for the status
//! line and the benchmarks (`#timings`), and when the GPU finished the first
//! frame with instances (the view waits for it before it draws in its later
//! formats, the library's thumbnails before they are made).

use crate::files::now_ms;
use crate::viewport::ViewDraws;

/// How long the view waits for the GPU to finish its first frame with
/// instances before it draws in its later formats anyway.
const FIRST_FRAME_PATIENCE_MS: f64 = 2000.0;

/// How long after the start the library's thumbnails wait for that frame
/// at most (a view that never paints, in a window too small for it, must
/// not keep them away).
pub(super) const THUMBNAILS_WAIT_MS: f64 = 10_000.0;

/// Frame and edit-to-frame times, for the status bar and benchmarks, and
/// when the GPU finished the first frame with instances (the view waits for
/// it before it draws in its later formats).
#[derive(Default)]
pub(super) struct Timing {
    /// When the app was made.
    pub started_at: f64,
    pub last_frame_at: f64,
    /// The interval between the last two updates (benchmarks read it while
    /// the pointer moves; apart, it is the time between two inputs).
    pub frame_ms: f64,
    /// The UI thread's time for the last frame: its UI and its painting
    /// (eframe's `cpu_usage`).
    pub ui_ms: Option<f64>,
    /// When the first edit not yet on screen was made.
    pub edit_at: Option<f64>,
    /// From the last edit to the end of the UI of the frame that shows it
    /// (its painting and the GPU's drawing still to come).
    pub edit_to_frame_ms: Option<f64>,
    /// From the last edit to when the GPU had finished the view's draw that
    /// shows it ([`ViewDraws`]): what the artist waits for. The same as
    /// `edit_to_frame_ms` when that frame had nothing new to draw.
    pub edit_to_frame_drawn_ms: Option<f64>,
    /// When the edit whose view draw is awaited was made (the draw is the
    /// one the view watches: [`ViewDraws::watched`]).
    awaited_edit_at: Option<f64>,
    /// When the viewport first showed instances (in the browser, since the
    /// navigation began): the start of the frame after the one that drew them.
    pub first_geometry_ms: Option<f64>,
    /// How long the last export took, from writing its files to offering
    /// them (in the browser, the `Blob`s and their downloads included).
    pub export_ms: Option<f64>,
    /// How many of the frames so far ran their UI twice (egui discarded the
    /// first pass): the UI's cost counted twice, the GPU's once.
    pub repeated_passes: u64,
    /// When the GPU finished each frame, written by the queue's callbacks.
    gpu: std::sync::Arc<std::sync::Mutex<GpuFinishes>>,
    /// The interval between the GPU's finishing two frames, averaged over
    /// those finished since the last update: what a frame costs the GPU.
    /// `frame_ms`, the interval between updates, does not wait for the GPU
    /// where submitting does not block (WebGPU).
    pub gpu_frame_ms: Option<f64>,
    /// The finishes seen by the last update.
    gpu_seen: GpuFinishes,
    /// How many work-done callbacks have been asked for.
    gpu_asked: u64,
}

/// How many frames the GPU has finished, and when it finished the last.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct GpuFinishes {
    count: u64,
    last_at: f64,
    /// The finish that ends the first frame with instances, once known, and
    /// when it came.
    first_geometry: Option<u64>,
    first_geometry_at: Option<f64>,
}

impl Timing {
    /// The timings of an app made at `started_at`.
    pub fn new(started_at: f64) -> Timing {
        Timing { started_at, last_frame_at: started_at, ..Timing::default() }
    }

    /// Called as a frame starts: asks to hear when the GPU finishes the last
    /// submission before this frame's (the previous frame), and takes the
    /// GPU's frame time from the finishes heard since the last call.
    pub fn time_gpu_frames(&mut self, queue: &eframe::wgpu::Queue) {
        let gpu = self.gpu.clone();
        self.gpu_asked += 1;
        queue.on_submitted_work_done(move || {
            if let Ok(mut finishes) = gpu.lock() {
                let (count, at) = (finishes.count + 1, now_ms());
                if finishes.first_geometry == Some(count) {
                    finishes.first_geometry_at = Some(at);
                }
                finishes.count = count;
                finishes.last_at = at;
            }
        });
        let Ok(now) = self.gpu.lock().map(|f| *f) else { return };
        let seen = std::mem::replace(&mut self.gpu_seen, now);
        if seen.count > 0 && now.count > seen.count {
            self.gpu_frame_ms = Some((now.last_at - seen.last_at) / (now.count - seen.count) as f64);
        }
    }

    /// When the GPU had finished the first frame with instances, as the last
    /// frame's start saw it (the work-done callback is heard at a later
    /// poll). Where the page waits for each frame to be read back (WebGL2 on
    /// a software compositor) this is about `first_geometry_ms`; where
    /// submitting does not wait (WebGPU) it is when the pixels exist.
    pub fn first_geometry_drawn_ms(&self) -> Option<f64> {
        self.gpu_seen.first_geometry_at
    }

    /// Whether the GPU has finished the first frame with instances, or
    /// [`FIRST_FRAME_PATIENCE_MS`] have passed since it was submitted
    /// without a word from the GPU (a frame far larger than a start's,
    /// which should not keep the view unsmoothed that long).
    pub fn first_frame_finished(&self, now: f64) -> bool {
        self.first_geometry_drawn_ms().is_some()
            || self.first_geometry_ms.is_some_and(|submitted| now - submitted > FIRST_FRAME_PATIENCE_MS)
    }

    /// Called in the frame after the first with instances: the callback
    /// this frame asked for (before its own submission) ends that frame.
    pub fn await_first_geometry_drawn(&mut self, now: f64) {
        if self.gpu_asked == 0 {
            return;
        }
        let Ok(mut finishes) = self.gpu.lock() else { return };
        finishes.first_geometry = Some(self.gpu_asked);
        // Heard already (a backend that calls back at once): it is no later than now.
        if finishes.count >= self.gpu_asked {
            finishes.first_geometry_at = Some(now);
        }
    }

    /// The edit made at `edit_at` is shown by the frame whose UI ends at
    /// `shown_at`. `drawing`: this frame's painting draws it into the view
    /// (a new evaluation to show), and [`crate::viewport::Viewport::watch_next_draw`]
    /// watches that draw, whose finish is then awaited ([`Timing::hear_edit_drawn`]).
    pub fn edit_shown(&mut self, edit_at: f64, shown_at: f64, drawing: bool) {
        self.edit_to_frame_ms = Some(shown_at - edit_at);
        self.edit_to_frame_drawn_ms = if drawing { None } else { self.edit_to_frame_ms };
        self.awaited_edit_at = drawing.then_some(edit_at);
    }

    /// Called as a frame starts: takes the awaited edit's draw from the
    /// view's draws once the GPU has finished it (the view keeps frames
    /// coming until it is heard).
    pub fn hear_edit_drawn(&mut self, draws: &ViewDraws) {
        let (Some(edit_at), Some(watched)) = (self.awaited_edit_at, draws.watched) else { return };
        self.edit_to_frame_drawn_ms = match draws.watched_at {
            Some(at) => Some(at - edit_at),
            // The frame that showed the edit did not draw the view (it was
            // not painted): that frame is all there was to wait for.
            None if draws.submitted < watched => self.edit_to_frame_ms,
            None => return,
        };
        self.awaited_edit_at = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn draws(submitted: u64, watched: Option<u64>, watched_at: Option<f64>) -> ViewDraws {
        ViewDraws { submitted, watched, watched_at, ..ViewDraws::default() }
    }

    #[test]
    fn an_edit_ends_when_the_gpu_has_finished_the_draw_that_shows_it() {
        let mut timing = Timing::new(0.0);
        timing.edit_shown(100.0, 130.0, true);
        assert_eq!((timing.edit_to_frame_ms, timing.edit_to_frame_drawn_ms), (Some(30.0), None));
        // Submitted, still drawing.
        timing.hear_edit_drawn(&draws(4, Some(4), None));
        assert_eq!(timing.edit_to_frame_drawn_ms, None);
        // The GPU finished it at 1350: 1250 ms after the edit.
        timing.hear_edit_drawn(&draws(5, Some(4), Some(1350.0)));
        assert_eq!(timing.edit_to_frame_drawn_ms, Some(1250.0));
        assert_eq!(timing.edit_to_frame_ms, Some(30.0));
        // Nothing more to wait for: a later draw's finish changes nothing.
        timing.hear_edit_drawn(&draws(6, Some(6), Some(2000.0)));
        assert_eq!(timing.edit_to_frame_drawn_ms, Some(1250.0));
    }

    #[test]
    fn an_edit_heard_late_is_still_recorded() {
        let mut timing = Timing::new(0.0);
        timing.edit_shown(0.0, 20.0, true);
        for _ in 0..1000 {
            timing.hear_edit_drawn(&draws(1, Some(1), None));
        }
        timing.hear_edit_drawn(&draws(1, Some(1), Some(300_000.0)));
        assert_eq!(timing.edit_to_frame_drawn_ms, Some(300_000.0));
    }

    #[test]
    fn an_edit_with_nothing_new_to_draw_ends_with_its_frame() {
        let mut timing = Timing::new(0.0);
        timing.edit_shown(100.0, 112.0, false);
        assert_eq!(timing.edit_to_frame_drawn_ms, Some(12.0));
        timing.hear_edit_drawn(&draws(3, None, None));
        assert_eq!(timing.edit_to_frame_drawn_ms, Some(12.0));
    }

    #[test]
    fn an_edit_whose_frame_drew_no_view_ends_with_that_frame() {
        let mut timing = Timing::new(0.0);
        timing.edit_shown(100.0, 140.0, true);
        // The view was not painted: draw 8 was never submitted.
        timing.hear_edit_drawn(&draws(7, Some(8), None));
        assert_eq!(timing.edit_to_frame_drawn_ms, Some(40.0));
    }

    #[test]
    fn a_newer_edit_replaces_the_one_awaited() {
        let mut timing = Timing::new(0.0);
        timing.edit_shown(0.0, 10.0, true);
        timing.edit_shown(500.0, 520.0, true);
        // The view watches draw 2 now: draw 1's finish is not the newer edit's.
        timing.hear_edit_drawn(&draws(2, Some(2), None));
        assert_eq!(timing.edit_to_frame_drawn_ms, None);
        timing.hear_edit_drawn(&draws(2, Some(2), Some(900.0)));
        assert_eq!(timing.edit_to_frame_drawn_ms, Some(400.0));
    }
}
