//! Evaluation throughput on the paper's Fig. 2 scaled to 10k, 100k and 1M
//! placements, against the memory floor of writing that many matrices.
//! Results and the machine are recorded in `docs/performance.md`.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a benchmark: a failure is a bug to see, with its message")]

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use glam::Mat4;
use greeble::{EvalOptions, Instances, paper};
use std::hint::black_box;

fn evaluate(c: &mut Criterion) {
    let mut group = c.benchmark_group("fig2");
    group.sample_size(20);
    for placements in [10_000u64, 100_000, 1_000_000] {
        let program = paper::fig2(paper::fig2_cubes_for(placements)).to_program().unwrap();
        let options = EvalOptions::default();
        let count = program.evaluate(&options).instances.len();
        group.throughput(Throughput::Elements(count as u64));
        // An editor keeps one output and re-evaluates into it on every edit.
        let mut reused = Instances::new();
        group.bench_with_input(BenchmarkId::new("evaluate_into", placements), &program, |b, program| {
            b.iter(|| black_box(program.evaluate_into(&options, &mut reused)))
        });
        // A one-shot evaluation (the CLI) also pays for fresh memory.
        group.bench_with_input(BenchmarkId::new("evaluate_fresh", placements), &program, |b, program| {
            b.iter(|| black_box(program.evaluate(&options)))
        });
        // The floor: writing `count` matrices into reused memory.
        let mut floor: Vec<Mat4> = Vec::with_capacity(count);
        group.bench_with_input(BenchmarkId::new("memory_floor", placements), &count, |b, &count| {
            b.iter(|| {
                floor.clear();
                floor.extend((0..count).map(|i| Mat4::from_translation(glam::Vec3::splat(i as f32))));
                black_box(floor.as_ptr());
            })
        });
        // The same into fresh memory, as a one-shot evaluation must.
        group.bench_with_input(BenchmarkId::new("memory_floor_fresh", placements), &count, |b, &count| {
            b.iter(|| {
                let fresh: Vec<Mat4> =
                    (0..count).map(|i| Mat4::from_translation(glam::Vec3::splat(i as f32))).collect();
                black_box(fresh)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, evaluate);
criterion_main!(benches);
