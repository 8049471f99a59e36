//! Times exporting the paper's Fig. 2 scaled to N placements, for
//! `docs/performance.md`; run it under `/usr/bin/time -v` for peak memory:
//!
//! ```text
//! cargo run --release -p greeble-gltf --example export_bench -- 1000000 glb /tmp/out.glb
//! ```
//! Formats: `glb` (instanced), `glb-nodes`, `maya`, or `none` (evaluate only,
//! the memory baseline). The path `-` writes into memory, as the web editor
//! does (build it for wasm32-wasip1 and run it with `xtask/wasi-run.mjs` to
//! time the browser's export in Node's V8):
//!
//! ```text
//! cargo build --release --target wasm32-wasip1 -p greeble-gltf --example export_bench
//! node xtask/wasi-run.mjs target/wasm32-wasip1/release/examples/export_bench.wasm 1000000 glb-nodes -
//! ```

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "an example: a failure is a bug to see, with its message")]

use std::io::{Seek, Write};
use std::time::Instant;

use greeble::{EvalOptions, paper};
use greeble_gltf::Scene;
use greeble_gltf::gltf::{Layout, Options, Summary, write_glb};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let placements: u64 = args.first().and_then(|a| a.parse().ok()).unwrap_or(100_000);
    let format = args.get(1).map_or("glb", String::as_str);
    let path = args.get(2).map_or("/tmp/greeble-bench.glb", String::as_str);
    let program = paper::fig2(paper::fig2_cubes_for(placements)).to_program().expect("valid");
    let out = program.evaluate(&EvalOptions::default());
    let names: Vec<String> = (0..program.nodes().len()).map(|i| format!("node{i}")).collect();
    let scene = Scene::new("fig2", &out.instances, &names);
    let start = Instant::now();
    let (summary, size) = if path == "-" {
        let mut bytes = Vec::new();
        let summary = export(&scene, format, std::io::Cursor::new(&mut bytes));
        (summary, bytes.len() as u64)
    } else {
        let summary = export(&scene, format, std::io::BufWriter::new(std::fs::File::create(path).expect("writable")));
        (summary, std::fs::metadata(path).map(|m| m.len()).unwrap_or(0))
    };
    let ms = start.elapsed().as_secs_f64() * 1e3;
    println!("{format}: {} placements, {ms:.0} ms, {:.1} MB file; {summary:?}", out.instances.len(), size as f64 / 1e6);
}

fn export(scene: &Scene<'_>, format: &str, out: impl Write + Seek) -> Option<Summary> {
    match format {
        "glb" => Some(write_glb(scene, &Options::default(), out).expect("written")),
        "glb-nodes" => {
            Some(write_glb(scene, &Options { layout: Layout::Nodes, ..Options::default() }, out).expect("written"))
        }
        "maya" => {
            greeble_gltf::maya::write_script(scene, out).expect("written");
            None
        }
        _ => None,
    }
}
