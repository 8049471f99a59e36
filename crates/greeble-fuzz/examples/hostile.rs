//! The hostile classes' benchmark: for each class, the document's size, and
//! the time and memory of reading, validating and compiling it (the stages
//! whose work the document's size bounds: at most 1 s and 256 MB for any
//! document up to 4 MiB, docs/performance.md), then of evaluating it within
//! the browser's limits (4M instances, a 10 s deadline). Each class runs in
//! a process of its own so that its peak memory is its own.
//!
//!     cargo run --release -p greeble-fuzz --example hostile

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a benchmark: a failure is a bug to see, with its message")]

use std::process::Command;
use std::time::Instant;

use greeble_fuzz::hostile::CLASSES;
use greeble_graph::Document;
use greeble_worker::Limits;

/// Peak resident memory of this process so far, in MB (Linux).
fn peak_mb() -> f64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    let kb: f64 = status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .unwrap_or(0.0);
    kb / 1024.0
}

fn one(name: &str) {
    let class = CLASSES.iter().find(|c| c.name == name).expect("a class");
    let text = (class.document)();
    let before = peak_mb();
    let start = Instant::now();
    let loaded = Document::from_json(&text);
    let compiled = loaded.as_ref().ok().map(Document::compile);
    let compile_ms = start.elapsed().as_secs_f64() * 1e3;
    let compile_mb = peak_mb() - before;
    let outcome = match &compiled {
        None => "refused on load".to_owned(),
        Some(Err(problems)) => format!("refused: {:?}", problems.iter().find(|p| p.is_error()).map(|p| p.kind)),
        Some(Ok(_)) => "compiled".to_owned(),
    };
    let (eval_ms, eval_mb, instances) = match &loaded {
        Ok(doc) if matches!(compiled, Some(Ok(_))) => {
            let start = Instant::now();
            let limits = Limits { max_instances: Some(4_000_000), deadline_ms: 10_000.0 };
            let clock = Instant::now();
            let result = greeble_worker::evaluate(doc, &limits, || clock.elapsed().as_secs_f64() * 1e3, None);
            let count = result.evaluated.as_ref().map_or(0, |e| e.evaluation.instances.len());
            (start.elapsed().as_secs_f64() * 1e3, peak_mb() - before, count)
        }
        _ => (0.0, compile_mb, 0),
    };
    println!(
        "| {} | {:.0} KB | {compile_ms:.1} ms | {compile_mb:.0} MB | {outcome} | {eval_ms:.0} ms | {eval_mb:.0} MB | {instances} |",
        class.name,
        text.len() as f64 / 1024.0
    );
}

fn main() {
    if let Some(name) = std::env::args().nth(1) {
        one(&name);
        return;
    }
    println!(
        "| class | size | read + validate + compile | its memory | outcome | evaluation | peak memory | instances |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    let me = std::env::current_exe().expect("this program");
    for class in CLASSES {
        let status = Command::new(&me).arg(class.name).status().expect("runs");
        if !status.success() {
            println!("| {} | failed: {status} |", class.name);
        }
    }
}
