//! How long the editor's UI thread spends on a large document: opening it,
//! one edit (applied, validated, recorded for undo), handing it to the
//! evaluation, and a frame of the node editor, of the properties of its
//! second node (a random node's, in wide-random) and of the library. The
//! documents are the hostile classes that are large but valid (20,000
//! nodes, 2.5 MB of JSON; a random node picking among 100,000; 20,000
//! subgraphs, 4.4 MB). Recorded in docs/performance.md.
//!
//!     cargo run --release -p greeble-editor --example ui_thread

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a benchmark: a failure is a bug to see, with its message")]

use std::time::Instant;

use eframe::egui;
use egui_kittest::Harness;
use greeble_editor::editor::Editor;
use greeble_editor::graph_view::GraphView;
use greeble_graph::{Document, Edit, NodeKind, Num, Vec3Param};

fn ms(start: Instant) -> f64 {
    start.elapsed().as_secs_f64() * 1e3
}

fn main() {
    for (name, text) in [
        ("wide-root (20,000 details)", greeble_fuzz::hostile::wide_root(20_000)),
        ("detail-chain (20,000 details)", greeble_fuzz::hostile::detail_chain(20_000)),
        ("random-chain (20,000 random nodes)", greeble_fuzz::hostile::random_chain(20_000)),
        ("wide-random (100,000 alternatives)", greeble_fuzz::hostile::wide_random(100_000)),
        ("many-subgraphs (20,000 subgraphs)", greeble_fuzz::hostile::many_subgraphs(20_000)),
    ] {
        let doc = Document::from_json(&text).unwrap();
        let start = Instant::now();
        let mut editor = Editor::new(doc);
        let open_ms = ms(start);
        let id = editor.document().graph.nodes[1].id.clone();
        let edit = match editor.graph().node(&id).map(|n| n.kind.clone()) {
            Some(NodeKind::Detail(mut d)) => {
                d.scale = Vec3Param::Uniform(Num::Const(0.7));
                Edit::SetKind { id, kind: NodeKind::Detail(d) }
            }
            _ => Edit::SetName { id, name: Some("renamed".into()) },
        };
        let start = Instant::now();
        editor.apply(edit).unwrap();
        let edit_ms = ms(start);
        let start = Instant::now();
        let request = editor.take_request().unwrap();
        let json = request.document.to_compact_json();
        let request_ms = ms(start);
        let mut harness = Harness::builder().with_size(egui::vec2(900.0, 700.0)).build_ui_state(
            |ui, (graph, editor): &mut (GraphView, Editor)| graph.show(ui, editor),
            (GraphView::default(), editor),
        );
        harness.run_steps(2);
        let start = Instant::now();
        harness.run_steps(5);
        let frame_ms = ms(start) / 5.0;
        // The properties of the second node, then the library, in a side
        // panel's scroll area (no GPU here, so no thumbnails).
        let mut editor = harness.into_state().1;
        let second = editor.document().graph.nodes[1].id.clone();
        editor.selection_mut().select_only(&second);
        let mut harness = Harness::builder().with_size(egui::vec2(300.0, 700.0)).build_ui_state(
            |ui, editor: &mut Editor| {
                egui::ScrollArea::vertical().show(ui, |ui| greeble_editor::properties::show(ui, editor));
            },
            editor,
        );
        harness.run_steps(2);
        let start = Instant::now();
        harness.run_steps(5);
        let properties_ms = ms(start) / 5.0;
        let editor = harness.into_state();
        let mut harness = Harness::builder().with_size(egui::vec2(300.0, 700.0)).build_ui_state(
            |ui, editor: &mut Editor| {
                egui::ScrollArea::vertical()
                    .show(ui, |ui| greeble_editor::library::show(ui, editor, &Default::default()));
            },
            editor,
        );
        harness.run_steps(2);
        let start = Instant::now();
        harness.run_steps(5);
        let library_ms = ms(start) / 5.0;
        println!(
            "{name}: open {open_ms:.1} ms, one edit {edit_ms:.1} ms, request (copy + {:.1} MB of JSON for the worker) {request_ms:.1} ms, node editor frame {frame_ms:.1} ms, properties frame {properties_ms:.1} ms, library frame {library_ms:.1} ms",
            json.len() as f64 / 1e6
        );
    }
}
