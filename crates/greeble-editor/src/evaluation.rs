//! The one client of evaluation: it runs jobs off the UI thread (natively
//! in a thread, in the browser in a web worker, with the UI thread as the
//! fall-back when the browser gives no worker), one at a time, and keeps a
//! watchdog on each: a job past its deadline is stopped (natively through
//! its cancel flag; in the browser the worker is terminated and started
//! again) and answered with the problem, so the editor never waits forever.
//! The document's evaluations and the library's thumbnails both go through
//! it. One exception to "off the UI thread": the document's first
//! evaluation (the app's start) runs on the UI thread when it is done within
//! [`FIRST_HERE_MS`], so that the first frame shows the document instead of
//! waiting a frame or more for the worker's answer; a longer one is left
//! unfinished and sent off as any other.

use greeble_graph::{Document, Problem, ProblemKind};
use greeble_worker::{Limits, Outcome};

/// What a job is for, so its answer goes to the right place.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Purpose {
    /// The document at this evaluation revision.
    Document(u64),
    /// A library thumbnail: the subgraph, and the library revision it was drawn for.
    Thumbnail { subgraph: String, revision: u64 },
    /// A candidate for a variant of the gallery: its generation's number,
    /// the variant's index and the candidate's attempt.
    Variant { generation: u64, index: usize, attempt: u64 },
}

/// A document to evaluate, within limits.
pub struct Job {
    pub purpose: Purpose,
    pub document: Document,
    pub limits: Limits,
}

/// A finished job.
pub struct Answer {
    pub purpose: Purpose,
    pub outcome: Outcome,
}

/// How long past its deadline a job may take to stop by itself before it is
/// abandoned (natively) or its worker terminated (in the browser).
const GRACE_MS: f64 = 2_000.0;

/// How long the document's first evaluation may take on the UI thread
/// before it is handed to the worker instead (the first frame waits for it).
pub const FIRST_HERE_MS: f64 = 50.0;

/// The largest document whose first evaluation is tried on the UI thread:
/// compiling it and building its meshes' tables cannot be stopped at
/// [`FIRST_HERE_MS`], so only documents for which both are quick are tried.
const FIRST_HERE_MAX_NODES: usize = 500;
const FIRST_HERE_MAX_TRIANGLES: usize = 50_000;

/// Whether `document`'s first evaluation is tried on the UI thread.
fn quick_to_try_here(document: &Document) -> bool {
    let nodes = document.graph.nodes.len() + document.subgraphs.iter().map(|s| s.graph.nodes.len()).sum::<usize>();
    nodes <= FIRST_HERE_MAX_NODES
        && document.assets.iter().map(|a| a.triangle_count()).sum::<usize>() <= FIRST_HERE_MAX_TRIANGLES
}

/// The job being run.
struct Running {
    purpose: Purpose,
    started_ms: f64,
    deadline_ms: f64,
    #[cfg(not(target_arch = "wasm32"))]
    answer: std::sync::mpsc::Receiver<Outcome>,
    #[cfg(not(target_arch = "wasm32"))]
    cancel: std::sync::Arc<std::sync::atomic::AtomicBool>,
}

/// Runs evaluations off the UI thread, one at a time.
pub struct EvalClient {
    running: Option<Running>,
    /// In the browser: the worker, or `None` once it failed (then jobs run here).
    #[cfg(target_arch = "wasm32")]
    worker: Option<crate::web::EvalWorker>,
    /// Why jobs run on the UI thread, when they do.
    fallback: Option<String>,
    /// The document's first evaluation was tried on the UI thread.
    tried_first_here: bool,
    repaint: eframe::egui::Context,
}

impl EvalClient {
    pub fn new(ctx: &eframe::egui::Context) -> EvalClient {
        #[cfg(target_arch = "wasm32")]
        {
            let worker = crate::web::EvalWorker::start(ctx);
            let fallback = worker.is_none().then(|| "this browser gave no web worker".to_owned());
            EvalClient { running: None, worker, fallback, tried_first_here: false, repaint: ctx.clone() }
        }
        #[cfg(not(target_arch = "wasm32"))]
        EvalClient { running: None, fallback: None, tried_first_here: false, repaint: ctx.clone() }
    }

    /// Whether a job is running (a new one waits until it is answered).
    pub fn is_busy(&self) -> bool {
        self.running.is_some()
    }

    /// Whether jobs run off the UI thread (false after the worker failed).
    pub fn off_the_ui_thread(&self) -> bool {
        self.fallback.is_none()
    }

    /// Why jobs run on the UI thread, when they do.
    pub fn fallback_reason(&self) -> Option<&str> {
        self.fallback.as_deref()
    }

    /// Starts a job; the answer comes from [`EvalClient::poll`], or at once
    /// for the document's first evaluation when it is quick (see the module
    /// doc) and where jobs run on the UI thread. A job started while another
    /// runs is answered with an error at once.
    pub fn start(&mut self, job: Job, now_ms: f64) -> Option<Answer> {
        if self.running.is_some() {
            let problem = Problem::error(ProblemKind::Evaluation, None, "another evaluation is running".into());
            return Some(Answer {
                purpose: job.purpose,
                outcome: Outcome { problems: vec![problem], evaluated: None },
            });
        }
        let first_document = matches!(job.purpose, Purpose::Document(_)) && !self.tried_first_here;
        if first_document {
            self.tried_first_here = true;
        }
        if first_document && quick_to_try_here(&job.document) {
            let quick = Limits { deadline_ms: job.limits.deadline_ms.min(FIRST_HERE_MS), ..job.limits };
            let outcome = greeble_worker::evaluate(&job.document, &quick, crate::files::now_ms, None);
            if !outcome.stopped() {
                return Some(Answer { purpose: job.purpose, outcome });
            }
        }
        let deadline_ms = job.limits.deadline_ms;
        #[cfg(not(target_arch = "wasm32"))]
        {
            let (send, answer) = std::sync::mpsc::channel();
            let cancel = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
            let (flag, repaint) = (cancel.clone(), self.repaint.clone());
            let Job { purpose, document, limits } = job;
            std::thread::spawn(move || {
                let outcome = greeble_worker::evaluate(&document, &limits, crate::files::now_ms, Some(&flag));
                let _ = send.send(outcome);
                repaint.request_repaint();
            });
            self.running = Some(Running { purpose, started_ms: now_ms, deadline_ms, answer, cancel });
            None
        }
        #[cfg(target_arch = "wasm32")]
        {
            if let Some(worker) = &mut self.worker {
                let limits = serde_json::to_string(&job.limits).unwrap_or_default();
                match worker.post(&job.document.to_compact_json(), &limits) {
                    Ok(()) => {
                        self.running = Some(Running { purpose: job.purpose, started_ms: now_ms, deadline_ms });
                        return None;
                    }
                    Err(e) => self.fail_worker(format!("cannot post to the worker ({e})")),
                }
            }
            // No worker: here, on the UI thread, still within the deadline.
            let outcome = greeble_worker::evaluate(&job.document, &job.limits, crate::files::now_ms, None);
            Some(Answer { purpose: job.purpose, outcome })
        }
    }

    /// The answer of the running job, once it arrived; or, past its deadline
    /// and grace, the problem that it was stopped.
    pub fn poll(&mut self, now_ms: f64) -> Option<Answer> {
        let running = self.running.as_ref()?;
        let overdue = now_ms - running.started_ms > running.deadline_ms + GRACE_MS;
        #[cfg(not(target_arch = "wasm32"))]
        {
            use std::sync::mpsc::TryRecvError;
            match running.answer.try_recv() {
                Ok(outcome) => return self.finish(outcome),
                Err(TryRecvError::Disconnected) => {
                    return self.finish(stopped("the evaluation failed (its thread ended)"));
                }
                Err(TryRecvError::Empty) => {}
            }
            // The evaluation stops itself at its deadline; the flag is the backstop.
            if now_ms - running.started_ms > running.deadline_ms + GRACE_MS / 4.0 {
                running.cancel.store(true, std::sync::atomic::Ordering::Relaxed);
            }
            if overdue {
                // It did not stop when asked: leave the thread, answer without it.
                return self.finish(stopped(&deadline_message(running.deadline_ms)));
            }
            self.repaint.request_repaint_after(std::time::Duration::from_millis(100));
            None
        }
        #[cfg(target_arch = "wasm32")]
        {
            let Some(worker) = &mut self.worker else {
                return self.finish(stopped("the worker stopped"));
            };
            if let Some(answer) = worker.take() {
                return match answer {
                    Ok(outcome) => self.finish(outcome),
                    Err(e) => self.finish(stopped(&format!("the worker's answer cannot be read: {e}"))),
                };
            }
            if let Some(reason) = worker.failure() {
                self.fail_worker(reason);
                return self.finish(stopped("the worker failed; evaluating on the UI thread from now on"));
            }
            if overdue {
                // Stuck (or busy past its own deadline): a fresh worker for the next job.
                worker.restart(&self.repaint);
                let deadline = running.deadline_ms;
                return self.finish(stopped(&deadline_message(deadline)));
            }
            self.repaint.request_repaint_after(std::time::Duration::from_millis(100));
            None
        }
    }

    fn finish(&mut self, outcome: Outcome) -> Option<Answer> {
        let running = self.running.take()?;
        Some(Answer { purpose: running.purpose, outcome })
    }

    #[cfg(target_arch = "wasm32")]
    fn fail_worker(&mut self, reason: String) {
        log::warn!("evaluating on the UI thread: {reason}");
        self.worker = None;
        self.fallback = Some(reason);
    }
}

fn deadline_message(deadline_ms: f64) -> String {
    format!(
        "the evaluation took longer than {:.0} s and was stopped; the viewport shows the last complete result",
        deadline_ms / 1000.0
    )
}

/// An outcome saying the job was stopped (the last good result stays).
fn stopped(message: &str) -> Outcome {
    Outcome { problems: vec![Problem::error(ProblemKind::Evaluation, None, message.to_owned())], evaluated: None }
}
