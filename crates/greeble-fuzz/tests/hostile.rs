//! Every hostile class ends the way it must: refused with a problem naming
//! the node where a limit was reached, or evaluated within the budget and
//! the deadline, with what was cut said. (How long each takes and how much
//! memory it uses is measured by `examples/hostile.rs`, never asserted.)

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a test: a failure is a bug to see, with its message")]

use std::time::Instant;

use greeble_fuzz::hostile;
use greeble_graph::{Document, LoadError, ProblemKind, share};
use greeble_worker::{Limits, Outcome};

fn now_ms() -> f64 {
    use std::sync::OnceLock;
    static START: OnceLock<Instant> = OnceLock::new();
    START.get_or_init(Instant::now).elapsed().as_secs_f64() * 1e3
}

const LIMITS: Limits = Limits { max_instances: Some(100_000), deadline_ms: 2_000.0 };

fn load(text: &str) -> Document {
    Document::from_json(text).unwrap_or_else(|e| panic!("{e}"))
}

fn run(text: &str) -> Outcome {
    greeble_worker::evaluate(&load(text), &LIMITS, now_ms, None)
}

fn has(outcome: &Outcome, kind: ProblemKind, node: Option<&str>) -> bool {
    outcome.problems.iter().any(|p| {
        p.kind == kind && p.node.as_ref().map(|n| n.node.as_str()) == node.or(p.node.as_ref().map(|n| n.node.as_str()))
    }) && (node.is_none()
        || outcome.problems.iter().any(|p| p.kind == kind && p.node.as_ref().map(|n| n.node.as_str()) == node))
}

fn instances(outcome: &Outcome) -> usize {
    outcome.evaluated.as_ref().map_or(0, |e| e.evaluation.instances.len())
}

#[test]
fn values_multiplied_into_values_are_refused_at_the_node_where_they_stop() {
    let text = hostile::values_explosion(24, 10);
    assert!(text.len() < 4000, "a few kilobytes");
    let outcome = run(&text);
    assert!(outcome.evaluated.is_none());
    let problem = outcome.problems.iter().find(|p| p.kind == ProblemKind::TooLarge).expect("refused as too large");
    assert!(problem.node.as_ref().is_some_and(|n| n.node.starts_with('v') || n.node == "end"), "{problem}");
    // The same through a share link.
    let link = share::encode(&load(&text)).unwrap();
    let linked = greeble_worker::evaluate(&share::decode(&link).unwrap(), &LIMITS, now_ms, None);
    assert!(linked.problems.iter().any(|p| p.kind == ProblemKind::TooLarge));
}

#[test]
fn a_chain_of_random_nodes_compiles_and_evaluates() {
    let outcome = run(&hostile::random_chain(20_000));
    assert_eq!(instances(&outcome), 2, "the base and the detail at the end of the chain: {:?}", outcome.problems);
}

#[test]
fn many_details_on_the_root_validate_and_evaluate() {
    let outcome = run(&hostile::wide_root(20_000));
    assert_eq!(instances(&outcome), 20_000);
    let outcome = run(&hostile::wide_random(100_000));
    assert_eq!(instances(&outcome), 1, "one pick of a hundred thousand");
}

#[test]
fn a_huge_expression_is_refused_on_load_naming_its_node() {
    let err = Document::from_json(&hostile::long_expression(200_000)).unwrap_err();
    let LoadError::Invalid(problems) = err else { panic!("{err}") };
    assert_eq!(problems[0].node.as_ref().unwrap().node, "long");
    assert!(problems[0].message.contains("characters, more than the 1024"), "{}", problems[0].message);
}

#[test]
fn a_huge_name_is_refused_on_load_naming_its_node_even_from_a_small_link() {
    let text = hostile::long_name(3_000_000);
    // The same document as a link (made from the document in memory, which
    // no edit or file could have given that name).
    let mut doc = Document::from_json(&hostile::long_name(1)).unwrap();
    doc.graph.nodes[1].name = Some("W".repeat(3_000_000));
    let link = greeble_graph::share::encode(&doc).unwrap();
    assert!(link.len() < 8 * 1024, "a link of {} characters", link.len());
    let Err(greeble_graph::ShareError::Document(from_link)) = greeble_graph::share::decode(&link) else { panic!() };
    for err in [Document::from_json(&text).unwrap_err(), from_link] {
        let LoadError::Invalid(problems) = err else { panic!("{err}") };
        assert_eq!(problems[0].node.as_ref().unwrap().node, "named");
        assert!(problems[0].message.contains("a text of 3000000 characters"), "{}", problems[0].message);
    }
}

#[test]
fn a_library_of_twenty_thousand_subgraphs_validates_and_evaluates() {
    let outcome = run(&hostile::many_subgraphs(20_000));
    assert!(outcome.problems.iter().all(|p| !p.is_error()), "{:?}", outcome.problems);
    assert_eq!(instances(&outcome), 1, "the one instance's cube");
}

#[test]
fn forty_two_value_lists_are_refused_quickly() {
    let outcome = run(&hostile::value_lists(40));
    assert!(outcome.evaluated.is_none());
    assert!(
        outcome.problems.iter().any(|p| p.kind == ProblemKind::TooLarge && p.node.is_some()),
        "{:?}",
        outcome.problems
    );
}

#[test]
fn instances_nested_past_the_depth_limit_say_so() {
    let outcome = run(&hostile::nested_instances(3_000));
    assert_eq!(instances(&outcome), 0);
    let cut = outcome.problems.iter().find(|p| p.kind == ProblemKind::NestingCut).expect("the cut is a warning");
    assert!(cut.node.as_ref().is_some_and(|n| n.subgraph.is_some()), "names the instance where it was cut: {cut}");
}

#[test]
fn a_huge_budget_is_capped_by_the_limits_and_says_so() {
    let outcome = run(&hostile::huge_budget());
    assert_eq!(instances(&outcome), 100_000);
    assert!(outcome.evaluated.as_ref().unwrap().evaluation.report.truncated);
    assert!(has(&outcome, ProblemKind::BudgetCapped, None), "{:?}", outcome.problems);
}

#[test]
fn a_chain_deeper_than_the_depth_limit_is_cut_with_a_warning_naming_the_node() {
    let outcome = run(&hostile::detail_chain(20_000));
    assert_eq!(instances(&outcome), 32, "the default depth limit");
    let cut = outcome.problems.iter().find(|p| p.kind == ProblemKind::DepthCut).expect("the depth cut is a warning");
    assert_eq!(cut.node.as_ref().unwrap().node, "c32", "{cut}");
}

#[test]
fn work_that_places_nothing_is_stopped_by_the_deadline() {
    let outcome = run(&hostile::culled_work());
    assert!(outcome.evaluated.is_none(), "stopped, so the last good result stays");
    assert!(outcome.problems.iter().any(|p| p.kind == ProblemKind::Evaluation), "{:?}", outcome.problems);
}

#[test]
fn deeply_nested_json_is_refused_as_json() {
    assert!(matches!(Document::from_json(&hostile::deep_json(100_000)), Err(LoadError::Syntax(_))));
}

#[test]
fn a_very_long_scope_is_refused_naming_a_node() {
    let outcome = run(&hostile::nested_values(5_000));
    assert!(outcome.evaluated.is_none());
    assert!(
        outcome.problems.iter().any(|p| matches!(p.kind, ProblemKind::TooLarge | ProblemKind::TooDeep)),
        "{:?}",
        outcome.problems
    );
}

#[test]
fn every_class_ends_without_a_panic() {
    for class in hostile::CLASSES {
        let text = (class.document)();
        if let Ok(doc) = Document::from_json(&text) {
            greeble_fuzz::targets::round_trip(&doc);
            let _ = greeble_worker::evaluate(&doc, &LIMITS, now_ms, None);
        }
    }
}
