//! Variations (docs/variations.md): every variant of every example is a
//! valid document within its budget, the same settings give the same
//! variants, pins hold, and crossing two documents grafts one's branch
//! into the other.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a test: a failure is a bug to see, with its message")]

use greeble_graph::variations::{MAX_VARIANTS, Pins, VariationError, VariationSettings, variations};
use greeble_graph::{Document, NodeKind};

const EXAMPLES: [&str; 6] = ["paper-fig2", "paper-fig3", "greebled-tower", "scifi-panel", "railing", "hull"];

fn example(name: &str) -> Document {
    let path = format!("{}/../../assets/examples/{name}.json", env!("CARGO_MANIFEST_DIR"));
    Document::from_json(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Strong settings: every kind of mutation, often.
fn strong(count: usize, seed: u64) -> VariationSettings {
    VariationSettings { count, seed, reseed: 0.7, jitter: 0.8, structure: 0.9, ..VariationSettings::default() }
}

#[test]
fn a_thousand_variants_of_every_example_are_valid_documents_within_the_budget() {
    for name in EXAMPLES {
        let doc = example(name);
        let mut changed = 0;
        let mut structural = 0;
        for generation in 0..4 {
            let variants = variations(std::slice::from_ref(&doc), &strong(250, generation)).unwrap();
            assert_eq!(variants.len(), 250);
            for (k, variant) in variants.iter().enumerate() {
                let v = &variant.document;
                let problems = v.validate();
                assert!(!problems.iter().any(|p| p.is_error()), "{name} #{k} {:?}: {problems:#?}", variant.changes);
                let report = v.compile().unwrap().evaluate().report;
                assert!(!report.truncated && report.instances > 0, "{name} #{k}: {report:?}");
                // What it saves it loads again unchanged.
                assert_eq!(&Document::from_json(&v.to_json()).unwrap(), v, "{name} #{k}");
                changed += usize::from(*v != doc);
                structural +=
                    usize::from(v.graph.nodes.len() != doc.graph.nodes.len() || v.graph.wires != doc.graph.wires);
            }
        }
        assert!(changed > 900, "{name}: only {changed} of 1000 variants differ from the document");
        assert!(structural > 100, "{name}: only {structural} of 1000 variants change the structure");
    }
}

#[test]
fn the_same_document_seed_and_settings_give_the_same_variants_and_another_seed_others() {
    let doc = example("greebled-tower");
    let json = |seed| -> Vec<String> {
        variations(std::slice::from_ref(&doc), &strong(12, seed))
            .unwrap()
            .iter()
            .map(|v| v.document.to_json())
            .collect()
    };
    assert_eq!(json(7), json(7));
    assert_ne!(json(7), json(8));
    let distinct: std::collections::BTreeSet<String> = json(7).into_iter().collect();
    assert!(distinct.len() >= 10, "12 variants, {} distinct", distinct.len());
}

#[test]
fn pinned_nodes_and_numbers_never_change() {
    let doc = example("greebled-tower");
    // Every node pinned: only the seed may change.
    let all = Pins { nodes: doc.graph.nodes.iter().map(|n| n.id.clone()).collect(), ..Pins::default() };
    let settings = VariationSettings { pins: all, ..strong(60, 3) };
    for variant in variations(std::slice::from_ref(&doc), &settings).unwrap() {
        for node in &doc.graph.nodes {
            let kept = variant.document.graph.node(&node.id);
            assert_eq!(kept, Some(node), "{} changed: {:?}", node.id, variant.changes);
            let into = |d: &Document| d.graph.wires.iter().filter(|w| w.to == node.id).cloned().collect::<Vec<_>>();
            assert_eq!(into(&variant.document), into(&doc), "the wires into {}", node.id);
        }
    }
    // One number pinned: it keeps its value while the node's others move.
    let detail = doc.graph.nodes.iter().find(|n| matches!(n.kind, NodeKind::Detail(_))).unwrap();
    let numbers = |d: &Document| {
        let mut node = d.graph.node(&detail.id).cloned()?;
        Some(node.kind.numbers_mut().into_iter().map(|(l, n)| (l, n.clone())).collect::<Vec<_>>())
    };
    let before = numbers(&doc).unwrap();
    let (label, value) = before.iter().find(|(l, _)| l.starts_with("scale")).cloned().unwrap();
    let pins = Pins { numbers: [(detail.id.clone(), label.clone())].into(), ..Pins::default() };
    let settings = VariationSettings { pins, reseed: 0.0, jitter: 1.0, structure: 0.0, ..strong(60, 4) };
    let mut others_moved = false;
    for variant in variations(std::slice::from_ref(&doc), &settings).unwrap() {
        let after = numbers(&variant.document).unwrap();
        assert!(after.contains(&(label.clone(), value.clone())), "{label} kept: {after:?}");
        others_moved |= after != before;
    }
    assert!(others_moved, "the node's other numbers were jittered");
}

#[test]
fn counts_stay_whole_and_expressions_stay_as_written() {
    let doc = example("paper-fig3");
    let settings = VariationSettings { reseed: 0.0, jitter: 1.0, structure: 0.0, ..strong(40, 5) };
    for variant in variations(std::slice::from_ref(&doc), &settings).unwrap() {
        for (node, original) in variant.document.graph.nodes.iter().zip(&doc.graph.nodes) {
            let (mut a, mut b) = (node.kind.clone(), original.kind.clone());
            for ((label, now), (_, was)) in a.numbers_mut().into_iter().zip(b.numbers_mut()) {
                if was.as_const().is_none() {
                    assert_eq!(now, was, "{}: the expression {label} stays", node.id);
                }
                if ["selection.n", "selection.m", "count"].contains(&label.as_str()) {
                    let v = now.as_const().unwrap();
                    assert!(v.fract() == 0.0 && v >= 1.0, "{}: {label} = {v}", node.id);
                }
            }
        }
    }
}

#[test]
fn crossing_two_documents_grafts_a_branch_of_one_into_the_other() {
    let (tower, railing) = (example("greebled-tower"), example("railing"));
    let settings = VariationSettings { reseed: 0.0, jitter: 0.0, structure: 0.0, ..strong(24, 9) };
    let variants = variations(&[tower.clone(), railing.clone()], &settings).unwrap();
    let grafted = variants.iter().filter(|v| v.changes.iter().any(|c| c.contains("from the other parent"))).count();
    assert!(grafted >= 12, "{grafted} of 24 variants are crosses");
    for v in &variants {
        assert!(!v.document.validate().iter().any(|p| p.is_error()), "{:?}", v.changes);
    }
}

#[test]
fn bad_settings_are_refused_saying_which() {
    let doc = example("paper-fig2");
    let err = |s: VariationSettings| variations(std::slice::from_ref(&doc), &s).unwrap_err();
    assert_eq!(
        err(VariationSettings { jitter: 1.5, ..Default::default() }).to_string(),
        "jitter strength 1.5 is not in [0, 1]"
    );
    assert_eq!(err(VariationSettings { count: MAX_VARIANTS + 1, ..Default::default() }), VariationError::TooMany(257));
    let scoped = VariationSettings { scope: Some("nothing".into()), ..Default::default() };
    assert_eq!(err(scoped).to_string(), "there is no subgraph `nothing` to vary");
    assert_eq!(variations(&[], &VariationSettings::default()).unwrap_err(), VariationError::NoParents);
}
