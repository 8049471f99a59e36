//! Validating and compiling large documents: 20,000 details on the root,
//! a chain of 20,000 details, and the paper's Fig. 2 (the everyday case).
//! Validation is linear in the document, so each takes milliseconds.
//! Results and the machine are recorded in `docs/performance.md`.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a benchmark: a failure is a bug to see, with its message")]

use criterion::{Criterion, criterion_group, criterion_main};
use greeble_graph::Document;
use std::hint::black_box;

fn documents(c: &mut Criterion) {
    let fig2 =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/examples/paper-fig2.json")).unwrap();
    let cases = [
        ("wide-root-20000", greeble_fuzz::hostile::wide_root(20_000)),
        ("detail-chain-20000", greeble_fuzz::hostile::detail_chain(20_000)),
        ("paper-fig2", fig2),
    ];
    let mut group = c.benchmark_group("documents");
    group.sample_size(10);
    for (name, text) in cases {
        let doc = Document::from_json(&text).unwrap();
        group.bench_function(format!("{name}/read"), |b| b.iter(|| black_box(Document::from_json(&text).unwrap())));
        group.bench_function(format!("{name}/validate"), |b| b.iter(|| black_box(doc.validate())));
        group.bench_function(format!("{name}/compile"), |b| b.iter(|| black_box(doc.compile().unwrap())));
    }
    group.finish();
}

criterion_group!(benches, documents);
criterion_main!(benches);
