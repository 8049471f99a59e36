//! Times evaluation of the paper's Fig. 2 scaled to 10k, 100k and 1M
//! placements, with nothing but `std`, so that the same code runs natively
//! and as WebAssembly under Node (`cargo xtask bench-wasm`). The criterion
//! benchmarks (`cargo bench`) are the native reference.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "an example: a failure is a bug to see, with its message")]

use std::time::Instant;

use greeble::{EvalOptions, Instances, paper};

fn main() {
    let target = if cfg!(target_family = "wasm") { "wasm32" } else { "native" };
    for placements in [10_000u64, 100_000, 1_000_000] {
        let program =
            paper::fig2(paper::fig2_cubes_for(placements)).to_program().expect("the paper's program is valid");
        let options = EvalOptions::default();
        let mut out = Instances::new();
        let count = program.evaluate_into(&options, &mut out).instances;
        let runs = (20_000_000 / placements).clamp(5, 200);
        let mut best = f64::MAX;
        let mut total = 0.0;
        for _ in 0..runs {
            let start = Instant::now();
            std::hint::black_box(program.evaluate_into(&options, &mut out));
            let ms = start.elapsed().as_secs_f64() * 1e3;
            best = best.min(ms);
            total += ms;
        }
        println!(
            "{target}: {count:>8} instances: best {best:.2} ms, mean {:.2} ms over {runs} runs (reused output)",
            total / runs as f64
        );
    }
}
