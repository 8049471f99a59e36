//! The fuzz targets over their committed seed corpus (`fuzz/seeds/`), which
//! also holds every input a fuzzer ever found failing (so each stays fixed),
//! and the structure-aware generator over many pseudo-random inputs: what
//! CI runs of the fuzzing, without nightly or libFuzzer.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a test: a failure is a bug to see, with its message")]

use std::path::Path;

fn seeds(target: &str) -> Vec<(String, Vec<u8>)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/seeds").join(target);
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| {
            let path = e.unwrap().path();
            (path.file_name().unwrap().to_string_lossy().into_owned(), std::fs::read(&path).unwrap())
        })
        .collect();
    files.sort();
    assert!(!files.is_empty(), "{target} has seeds");
    files
}

fn run(target: &str, body: fn(&[u8])) {
    for (name, bytes) in seeds(target) {
        let outcome = std::panic::catch_unwind(|| body(&bytes));
        assert!(outcome.is_ok(), "fuzz/seeds/{target}/{name} fails its target");
    }
}

#[test]
fn document_seeds() {
    run("document", greeble_fuzz::targets::document);
}

#[test]
fn link_seeds() {
    run("link", greeble_fuzz::targets::link);
}

#[test]
fn expression_seeds() {
    run("expression", greeble_fuzz::targets::expression);
}

#[test]
fn import_gltf_seeds() {
    run("import_gltf", greeble_fuzz::targets::import_gltf);
}

#[test]
fn import_obj_seeds() {
    run("import_obj", greeble_fuzz::targets::import_obj);
}

#[test]
fn graph_seeds() {
    run("graph", greeble_fuzz::targets::graph);
}

#[test]
fn generated_graphs_round_trip_and_evaluate() {
    // A fixed stream of pseudo-random inputs of growing length.
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    for i in 0..400 {
        let bytes: Vec<u8> = (0..(16 + i * 3))
            .map(|_| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                state as u8
            })
            .collect();
        greeble_fuzz::targets::graph(&bytes);
    }
}
