//! Writes the fuzz targets' seed corpus (`fuzz/seeds/<target>/`): the
//! examples, the small hostile documents, share links of both, broken
//! files and links, and expressions. Committed, so that CI runs every seed
//! through its target (`tests/corpus.rs`) and fuzzing starts from them.
//!
//!     cargo run -p greeble-fuzz --example seeds

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a tool: a failure is a bug to see, with its message")]

use std::path::Path;

use greeble_fuzz::hostile;
use greeble_graph::{Document, share};

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/seeds");
    let write = |target: &str, name: &str, bytes: &[u8]| {
        let dir = root.join(target);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join(name), bytes).unwrap();
    };
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/examples");
    let mut documents: Vec<(String, String)> = Vec::new();
    for entry in std::fs::read_dir(&examples).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        documents.push((name, std::fs::read_to_string(&path).unwrap()));
    }
    documents.push(("values-explosion".into(), hostile::values_explosion(6, 4)));
    documents.push(("value-lists".into(), hostile::value_lists(12)));
    documents.push(("nested-instances".into(), hostile::nested_instances(40)));
    documents.push(("huge-budget".into(), hostile::huge_budget()));
    documents.push(("culled-work".into(), hostile::culled_work()));
    documents.push(("random-chain".into(), hostile::random_chain(60)));
    documents.push(("deep-json".into(), hostile::deep_json(300)));
    documents.push(("long-expression".into(), hostile::long_expression(400)));
    for (name, text) in &documents {
        write("document", &format!("{name}.json"), text.as_bytes());
        if let Ok(doc) = Document::from_json(text)
            && let Ok(link) = share::encode(&doc)
        {
            write("link", &format!("{name}.link"), link.as_bytes());
            write("link", &format!("{name}-cut.link"), &link.as_bytes()[..link.len() * 2 / 3]);
        }
    }
    for (name, text) in [
        ("empty", ""),
        ("not-json", "{ not json"),
        ("other-format", r#"{"format": "other"}"#),
        ("newer", r#"{"format": "greeble", "version": 99, "nodes": []}"#),
        (
            "version-1",
            r#"{"format": "greeble", "version": 1, "nodes": [{"id": "root", "kind": "root", "children": ["a"]},
            {"id": "a", "kind": "detail", "shape": "cube", "selection": {"kind": "centre"}}]}"#,
        ),
        (
            "cycle",
            r#"{"format": "greeble", "version": 2, "nodes": [{"id": "root", "kind": "root"},
            {"id": "a", "kind": "detail", "shape": "cube", "selection": {"kind": "centre"}},
            {"id": "b", "kind": "detail", "shape": "cube", "selection": {"kind": "face_up"}}],
            "wires": [{"from": "root", "to": "a"}, {"from": "a", "to": "b"}, {"from": "b", "to": "a"}]}"#,
        ),
    ] {
        write("document", &format!("{name}.json"), text.as_bytes());
    }
    for (name, text) in [("not-a-link", "hello"), ("newer-link", "g7.AAAA"), ("bad-base64", "g1.$$$")] {
        write("link", &format!("{name}.link"), text.as_bytes());
    }
    let expressions = [
        "0.2 * h + 0.1",
        "-2^2",
        "2^3^2",
        "sin(a) * 0.5",
        "min(n, 8)",
        "atan2(y, x)",
        "1e3 * x",
        "1.5E-2",
        "abs -3",
        "sqrt(-1)",
        "0.2 *",
        "(1 + 2",
        "min(1)",
        "foo(1)",
        "π * τ",
        "((((((((1))))))))",
        "1/0",
        "2e",
        "a b",
    ];
    for (i, text) in expressions.iter().enumerate() {
        write("expression", &format!("{i:02}.txt"), text.as_bytes());
    }
    // The generator reads any bytes; a few fixed ones to start from.
    for (i, len) in [16usize, 64, 256, 1024].into_iter().enumerate() {
        let bytes: Vec<u8> = (0..len).map(|k| (k as u32).wrapping_mul(2_654_435_761).rotate_left(7) as u8).collect();
        write("graph", &format!("{i:02}.bin"), &bytes);
    }
    println!("wrote {}", root.display());
}
