//! The evaluation client natively: jobs run off the UI thread (but a quick
//! first evaluation of the document, answered at once), a job past its
//! deadline is stopped and answered with the problem (the editor keeps its
//! last good result), and the next job runs normally.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a test: a failure is a bug to see, with its message")]

use eframe::egui;
use greeble_editor::editor::Editor;
use greeble_editor::evaluation::{Answer, EvalClient, FIRST_HERE_MS, Job, Purpose};
use greeble_editor::files::now_ms;
use greeble_graph::{Document, ProblemKind};
use greeble_worker::Limits;

fn answer(client: &mut EvalClient) -> Answer {
    let started = now_ms();
    loop {
        if let Some(answer) = client.poll(now_ms()) {
            return answer;
        }
        assert!(now_ms() - started < 30_000.0, "an answer within the deadline and its grace");
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
}

fn fig3() -> Document {
    Document::from_json(greeble_editor::examples::EXAMPLES.iter().find(|(n, _)| *n == "paper-fig3.json").unwrap().1)
        .unwrap()
}

#[test]
fn an_evaluation_past_its_deadline_is_stopped_and_the_next_runs_normally() {
    let ctx = egui::Context::default();
    let mut client = EvalClient::new(&ctx);
    assert!(client.off_the_ui_thread());
    let mut editor = Editor::new(fig3());
    // The last good result: Fig. 3, quick, so evaluated here for the first frame.
    let request = editor.take_request().unwrap();
    let job = Job { purpose: Purpose::Document(request.revision), document: request.document, limits: request.limits };
    let Some(Answer { purpose: Purpose::Document(revision), outcome }) = client.start(job, now_ms()) else {
        panic!("the first, quick evaluation is answered at once")
    };
    editor.accept(revision, outcome);
    assert_eq!(editor.snapshot().unwrap().evaluation.instances.len(), 13);
    assert!(!client.is_busy());

    // Work that places nothing, forever: stopped at its deadline.
    let hostile = Document::from_json(&greeble_fuzz::hostile::culled_work()).unwrap();
    editor.replace(hostile, "open");
    let request = editor.take_request().unwrap();
    let limits = Limits { deadline_ms: 300.0, ..request.limits };
    let job = Job { purpose: Purpose::Document(request.revision), document: request.document, limits };
    assert!(client.start(job, now_ms()).is_none());
    assert!(client.is_busy());
    let Answer { purpose: Purpose::Document(revision), outcome } = answer(&mut client) else {
        panic!("a document answer")
    };
    assert!(outcome.evaluated.is_none());
    assert!(
        outcome.problems.iter().any(|p| p.kind == ProblemKind::Evaluation && p.message.contains("longer than")),
        "{:?}",
        outcome.problems
    );
    editor.accept(revision, outcome);
    assert_eq!(editor.snapshot().unwrap().evaluation.instances.len(), 13, "the last good picture stays");
    assert!(editor.shows_older_result());
    assert!(editor.problems().iter().any(|p| p.kind == ProblemKind::Evaluation), "and the problem is shown");

    // The next edit evaluates normally.
    editor.undo();
    let request = editor.take_request().unwrap();
    let job = Job { purpose: Purpose::Document(request.revision), document: request.document, limits: request.limits };
    assert!(!client.is_busy());
    client.start(job, now_ms());
    let Answer { purpose: Purpose::Document(revision), outcome } = answer(&mut client) else {
        panic!("a document answer")
    };
    editor.accept(revision, outcome);
    assert!(!editor.shows_older_result());
    assert!(editor.problems().iter().all(|p| p.kind != ProblemKind::Evaluation));
}

#[test]
fn a_first_evaluation_too_long_for_the_first_frame_goes_off_the_ui_thread() {
    let ctx = egui::Context::default();
    let mut client = EvalClient::new(&ctx);
    // Work that places nothing, forever: more than the first frame may wait.
    let mut editor = Editor::new(Document::from_json(&greeble_fuzz::hostile::culled_work()).unwrap());
    let request = editor.take_request().unwrap();
    let limits = Limits { deadline_ms: 400.0, ..request.limits };
    let job = Job { purpose: Purpose::Document(request.revision), document: request.document, limits };
    let started = now_ms();
    assert!(client.start(job, started).is_none(), "sent off the UI thread");
    let waited = now_ms() - started;
    assert!(
        waited < limits.deadline_ms,
        "the UI thread gave up on it after {FIRST_HERE_MS} ms, not at the deadline: {waited} ms"
    );
    assert!(client.is_busy());
    // Off the UI thread it runs to its own deadline, as any job.
    let stopped = answer(&mut client).outcome;
    assert!(stopped.stopped(), "{:?}", stopped.problems);

    // Only the first is tried here: the next (Fig. 3, quick) runs off the UI thread too.
    editor.replace(fig3(), "open");
    let request = editor.take_request().unwrap();
    let job = Job { purpose: Purpose::Document(request.revision), document: request.document, limits: request.limits };
    assert!(client.start(job, now_ms()).is_none());
    assert_eq!(answer(&mut client).outcome.evaluated.unwrap().evaluation.instances.len(), 13);
}

#[test]
fn a_large_first_document_is_not_tried_on_the_ui_thread() {
    let ctx = egui::Context::default();
    let mut client = EvalClient::new(&ctx);
    // Compiling 2,000 nodes cannot be stopped at the first frame's allowance: off the UI thread at once.
    let mut editor = Editor::new(Document::from_json(&greeble_fuzz::hostile::detail_chain(2_000)).unwrap());
    let request = editor.take_request().unwrap();
    let job = Job { purpose: Purpose::Document(request.revision), document: request.document, limits: request.limits };
    assert!(client.start(job, now_ms()).is_none(), "sent off the UI thread");
    assert!(answer(&mut client).outcome.evaluated.is_some());
}
