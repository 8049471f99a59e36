//! The app's background work, once per frame and in one place: files and
//! share links that arrived, the evaluation client's answers and the next
//! job (the document first, then library thumbnails), and autosave.

use eframe::egui;

use super::App;
use crate::evaluation::{Job, Purpose};
use crate::notices::Level;

impl App {
    pub(super) fn logic(&mut self, ctx: &egui::Context, now: f64) {
        self.receive_files(ctx);
        self.evaluate(ctx, now);
        if let Some(options) = self.pending_export
            && !self.editor.is_stale()
        {
            self.export(&options);
        }
        if self.banner.is_some() && self.editor.revisions().document != 0 {
            self.banner = None;
        }
        #[cfg(target_arch = "wasm32")]
        {
            if let Some(fragment) = self.browser.fragments.take() {
                self.open_link(&fragment);
            }
            let super::Browser { autosave, store, .. } = &mut self.browser;
            let editor = &self.editor;
            let revision = editor.revisions().document;
            // Wall-clock time: slots from other tabs and sessions are compared by it.
            if let Err(e) = autosave.tick(store, revision, js_sys::Date::now(), || editor.save_json()) {
                self.editor.notify(Level::Error, e);
            }
            if autosave.is_pending(revision) {
                let wait = crate::autosave::DEBOUNCE_MS as u64 + 50;
                ctx.request_repaint_after(std::time::Duration::from_millis(wait));
            }
        }
    }

    /// Files dropped onto the window or picked, and libraries to import.
    fn receive_files(&mut self, ctx: &egui::Context) {
        let dropped = ctx.input(|i| i.raw.dropped_files.clone());
        for file in dropped {
            #[cfg(not(target_arch = "wasm32"))]
            match file.bytes() {
                Ok(bytes) => self.inbox.push(file.path().display().to_string(), bytes),
                Err(e) => self.editor.notify(Level::Error, format!("Cannot read the dropped file: {e}")),
            }
            #[cfg(target_arch = "wasm32")]
            {
                let (inbox, ctx) = (self.inbox.clone(), ctx.clone());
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
            self.import_library(&name, &bytes);
        }
    }

    /// Takes the evaluation client's answer and starts the next job.
    fn evaluate(&mut self, ctx: &egui::Context, now: f64) {
        if let Some(answer) = self.evaluation.poll(now) {
            self.take_answer(answer, now);
        }
        self.start_next_job(ctx, now);
        if self.thumbnails.pending {
            ctx.request_repaint_after(std::time::Duration::from_millis(350));
        }
    }

    /// Starts the next job when the client is idle: the document first,
    /// then variants, then library thumbnails. Also called where work is
    /// asked for mid-frame (a generation started), so that it need not wait
    /// for the next frame.
    pub(super) fn start_next_job(&mut self, ctx: &egui::Context, now: f64) {
        if self.evaluation.is_busy() {
            return;
        }
        let job = if let Some(request) = self.editor.take_request() {
            Some(Job {
                purpose: Purpose::Document(request.revision),
                document: request.document,
                limits: request.limits,
            })
        } else if let Some(job) = self.gallery.next_job(self.editor.allowance()) {
            Some(job)
        } else if self.has_renderer && !self.first_frame_pending(now) {
            self.thumbnails.next_job(self.editor.document(), self.editor.revisions().document, now)
        } else {
            None
        };
        if let Some(job) = job
            && let Some(answer) = self.evaluation.start(job, now)
        {
            // Answered at once (on the UI thread, when the browser gave no worker).
            self.take_answer(answer, now);
            ctx.request_repaint();
        }
    }

    /// Whether the document's first instances are still to be drawn, or to
    /// be finished by the GPU, early in the start: library thumbnails wait
    /// for that frame, since their renderer's first pipelines and draws
    /// would share the GPU with it (a view that refused the instances waits
    /// for nothing, and none waits past [`super::timing::THUMBNAILS_WAIT_MS`]).
    fn first_frame_pending(&self, now: f64) -> bool {
        now - self.timing.started_at < super::timing::THUMBNAILS_WAIT_MS
            && !self.timing.first_frame_finished(now)
            && self.editor.snapshot().is_some_and(|snapshot| !snapshot.evaluation.instances.is_empty())
            && self.viewport.shown().error.is_none()
    }

    fn take_answer(&mut self, answer: crate::evaluation::Answer, now: f64) {
        match answer.purpose {
            Purpose::Document(revision) => self.editor.accept(revision, answer.outcome),
            Purpose::Thumbnail { subgraph, revision } => {
                if let Some(render_state) = &self.render_state {
                    let meshes: Vec<_> = self.editor.document().assets.iter().map(|a| a.mesh().clone()).collect();
                    self.thumbnails.draw(render_state, &subgraph, revision, answer.outcome, &meshes);
                }
            }
            Purpose::Variant { generation, index, attempt } => {
                let made = self.gallery.take(generation, index, attempt, answer.outcome, now);
                if let (Some((key, snapshot)), Some(render_state)) = (made, &self.render_state) {
                    self.thumbnails.draw_variant(render_state, &key, &snapshot);
                }
            }
        }
    }
}
