//! Every example in `assets/examples/` loads, validates cleanly, evaluates,
//! and survives a save/load round trip; the paper's figures give exactly
//! the placements of the DSL programs in `greeble::paper`.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a test: a failure is a bug to see, with its message")]

use std::path::PathBuf;

use greeble::{EvalOptions, Shape, paper};
use greeble_graph::Document;

fn examples_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/examples")
}

fn load(name: &str) -> Document {
    let text = std::fs::read_to_string(examples_dir().join(name)).unwrap();
    Document::from_json(&text).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn evaluate(name: &str) -> greeble::Evaluation {
    load(name).compile().unwrap_or_else(|p| panic!("{name}: {p:?}")).evaluate()
}

fn placements(out: &greeble::Evaluation) -> Vec<(Shape, u32, [f32; 16])> {
    out.instances.iter_canonical().map(|p| (p.shape, p.depth, p.transform.to_cols_array())).collect()
}

#[test]
fn paper_fig2_is_the_dsl_program() {
    let doc = placements(&evaluate("paper-fig2.json"));
    let dsl = placements(&paper::fig2(6).to_program().unwrap().evaluate(&EvalOptions::default()));
    assert_eq!(doc.len(), 631);
    assert_eq!(doc, dsl);
}

#[test]
fn paper_fig3_is_the_dsl_program() {
    let doc = placements(&evaluate("paper-fig3.json"));
    let dsl = placements(&paper::fig3().to_program().unwrap().evaluate(&EvalOptions::default()));
    assert_eq!(doc.len(), 13);
    assert_eq!(doc, dsl);
}

#[test]
fn the_scifi_panel_has_plates_rivets_and_fittings() {
    let out = evaluate("scifi-panel.json");
    let compiled = load("scifi-panel.json").compile().unwrap();
    let count = |node: &str| {
        Shape::PRIMITIVES
            .iter()
            .flat_map(|s| out.instances.batch(*s).info())
            .filter(|i| compiled.origin(i.origin).unwrap().node == node)
            .count()
    };
    assert_eq!(count("plates"), 12);
    assert_eq!(count("rivets"), 48, "four per plate");
    assert_eq!(count("edge-bolts"), 16);
    // Every plate gets one fitting or none: vents have 6 slats, pipes one pipe and 3 clamps.
    let (vents, pipes) = (count("vent"), count("pipe"));
    assert_eq!(vents % 6, 0);
    assert_eq!(count("clamps"), 3 * pipes);
    assert!(vents / 6 + pipes <= 12 && vents > 0 && pipes > 0, "vents {vents}, pipes {pipes}");
    // Rivets sit on the plates' top faces, 0.15 + 0.05 above the hull's centre.
    let rivet = out.instances.batch(Shape::Sphere).transforms()[0];
    assert!((rivet.w_axis.y - 0.2).abs() < 1e-6);
}

#[test]
fn the_tower_recurses_and_is_trimmed_by_size() {
    let out = evaluate("greebled-tower.json");
    assert!(out.report.culled_by_size > 0, "the antenna ends at the minimum size");
    assert!(!out.report.truncated);
    let by_depth = out.instances.count_by_depth();
    assert!(by_depth.len() > 8, "the antenna is many levels deep: {by_depth:?}");
    // The same document always gives the same instances.
    assert_eq!(evaluate("greebled-tower.json"), out);
}

#[test]
fn the_railing_has_posts_rails_and_caps() {
    let out = evaluate("railing.json");
    assert_eq!(out.instances.batch(Shape::Cylinder).len(), 11);
    assert_eq!(out.instances.batch(Shape::Sphere).len(), 11);
    assert_eq!(out.instances.batch(Shape::Cube).len(), 1 + 10 + 22);
    // Rails run along X at two heights on each post (post centre 0.5, half-height 0.6).
    let heights: Vec<f32> = out
        .instances
        .iter_canonical()
        .filter(|p| p.depth == 2 && p.shape == Shape::Cube)
        .map(|p| p.transform.w_axis.y)
        .collect();
    assert!(
        (heights[0] - (0.5 + 0.6 * 0.5)).abs() < 1e-5 && (heights[1] - (0.5 + 0.6 * 0.92)).abs() < 1e-5,
        "{heights:?}"
    );
}

#[test]
fn every_example_validates_round_trips_and_evaluates() {
    let mut names: Vec<String> = std::fs::read_dir(examples_dir())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.ends_with(".json"))
        .collect();
    names.sort();
    assert!(names.len() >= 5, "{names:?}");
    for name in names {
        let doc = load(&name);
        assert_eq!(doc.validate(), vec![], "{name} has problems");
        let again = Document::from_json(&doc.to_json()).unwrap();
        assert_eq!(again, doc, "{name} does not round-trip");
        assert_eq!(again.to_json(), doc.to_json());
        let out = doc.compile().unwrap().evaluate();
        assert!(out.instances.len() > 10, "{name}");
    }
}
