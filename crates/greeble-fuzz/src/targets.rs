//! The bodies of the fuzz targets. Each takes fuzzer bytes and runs them
//! through a stage the way untrusted input reaches it, checking the
//! properties that must hold for every input: nothing panics, work stays
//! within the limits, and what Greeble accepts it can save, and what it
//! saves it loads again unchanged. A failed property panics (a fuzzer
//! finding); cargo-fuzz (`fuzz/`) and the seed-corpus test both call these.

use std::time::Instant;

use greeble_graph::{Document, Expr, share};
use greeble_worker::{Limits, Outcome};

/// The limits every target evaluates within: small, so each input is quick
/// (libFuzzer counts an input over 1 s as a finding).
pub const LIMITS: Limits = Limits { max_instances: Some(2_000), deadline_ms: 250.0 };

fn now_ms() -> f64 {
    use std::sync::OnceLock;
    static START: OnceLock<Instant> = OnceLock::new();
    START.get_or_init(Instant::now).elapsed().as_secs_f64() * 1e3
}

/// Bytes as a document file: load; if it loads, it round-trips and evaluates.
pub fn document(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(doc) = Document::from_json(text) {
        round_trip(&doc);
        evaluate(&doc);
    }
}

/// Bytes as a share link's fragment: decode; if it opens, it round-trips,
/// shares again and evaluates.
pub fn link(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(doc) = share::decode(text) {
        round_trip(&doc);
        if let Ok(again) = share::encode(&doc) {
            match share::decode(&again) {
                Ok(back) => assert_eq!(back, doc, "a shared document opens unchanged"),
                Err(e) => panic!("a link Greeble made does not open: {e}"),
            }
        }
        evaluate(&doc);
    }
}

/// Bytes as an expression: parse; if it parses, its text parses to the
/// same expression, and it evaluates (with every name 1).
pub fn expression(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(expr) = Expr::parse(text) {
        match Expr::parse(expr.text()) {
            Ok(again) => {
                assert_eq!(again, expr, "an expression's text reads back as itself");
                assert_eq!(again.variables(), expr.variables());
            }
            Err(e) => panic!("the text of a parsed expression does not parse: {e}"),
        }
        let value = expr.eval(|_| Some(1.0));
        assert!(value.is_ok(), "every name is bound, so it evaluates");
    }
}

/// Bytes as a dropped `.glb` (a `.gltf` when they start with `{`): import;
/// if it imports, the document holding it round-trips and evaluates.
pub fn import_gltf(data: &[u8]) {
    let name = if data.first() == Some(&b'{') { "fuzz.gltf" } else { "fuzz.glb" };
    import(name, data);
}

/// Bytes as a dropped `.obj`: import; if it imports, the document holding
/// it round-trips and evaluates.
pub fn import_obj(data: &[u8]) {
    import("fuzz.obj", data);
}

fn import(name: &str, data: &[u8]) {
    for grouping in [greeble_import::Grouping::WholeFile, greeble_import::Grouping::PerMesh] {
        let Ok(assets) = greeble_import::read_assets(name, data, grouping) else { return };
        let mut doc = Document::new("imported");
        let Ok(applied) = doc.apply(greeble_graph::Edit::AddAssets(assets), None, &[]) else { continue };
        doc = applied.document;
        // Every mesh selection on the first asset, on a placement of it.
        let text = format!(
            r#"{{"format": "greeble", "version": 3, "nodes": [{{"id": "root", "kind": "root"}},
               {{"id": "m", "kind": "detail", "shape": {{"mesh": "{}"}}, "selection": {{"kind": "centre"}}}},
               {{"id": "f", "kind": "detail", "shape": "cube", "selection": {{"kind": "faces"}}, "size": 0.1}},
               {{"id": "v", "kind": "detail", "shape": "cube", "selection": {{"kind": "vertices"}}, "size": 0.1}},
               {{"id": "e", "kind": "detail", "shape": "cube", "selection": {{"kind": "edges"}}, "size": 0.1}},
               {{"id": "s", "kind": "detail", "shape": "cube", "selection": {{"kind": "scatter", "n": 50, "spacing": 0.1}}, "size": 0.1}}],
               "wires": [{{"from": "root", "to": "m"}}, {{"from": "m", "to": "f"}}, {{"from": "m", "to": "v"}},
                         {{"from": "m", "to": "e"}}, {{"from": "m", "to": "s"}}]}}"#,
            doc.assets[0].id
        );
        if let Ok(mut graph) = Document::from_json(&text) {
            graph.assets = doc.assets.clone();
            round_trip(&graph);
            evaluate(&graph);
        }
    }
}

/// A plausible graph from the generator: it round-trips and evaluates.
pub fn graph(data: &[u8]) {
    let mut input = arbitrary::Unstructured::new(data);
    let Ok(spec) = input.arbitrary::<crate::generate::GraphSpec>() else { return };
    let doc = spec.document();
    round_trip(&doc);
    evaluate(&doc);
}

/// What Greeble accepts it saves, and what it saves it loads again unchanged.
pub fn round_trip(doc: &Document) {
    let saved = doc.to_json();
    match Document::from_json(&saved) {
        Ok(again) => {
            assert_eq!(&again, doc, "a saved document loads again unchanged");
            assert_eq!(again.to_json(), saved, "and saves to the same text");
        }
        Err(e) => panic!("a document Greeble accepted does not load once saved: {e}\n{saved}"),
    }
}

/// Validates, compiles and evaluates within [`LIMITS`]; checks that the
/// result stays within them.
pub fn evaluate(doc: &Document) -> Outcome {
    let outcome = greeble_worker::evaluate(doc, &LIMITS, now_ms, None);
    if let Some(evaluated) = &outcome.evaluated {
        let made = evaluated.evaluation.instances.len() as u64;
        assert!(made <= LIMITS.max_instances.unwrap_or(u64::MAX), "{made} instances, past the limit");
        assert_eq!(made, evaluated.evaluation.report.instances as u64);
    }
    outcome
}
