//! Detail on the artist's meshes: 100k instances of a 1k-triangle part
//! scattered (and spaced) on a 100k-triangle hull, one part per face of the
//! hull, a pick through a 500k-triangle hull, and the once-per-asset
//! tables (faces, area table, edges) built from scratch. Results are recorded in `docs/performance.md`.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a benchmark: a failure is a bug to see, with its message")]

use std::hint::black_box;
use std::sync::Arc;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use greeble::prelude::*;
use greeble::{Instances, MeshAsset, MeshId, MeshSource, Tessellation};

/// A lat-long sphere squashed into a hull-like ellipsoid: `segments x rings x 2` triangles.
fn ellipsoid(segments: u32, rings: u32) -> MeshAsset {
    let mesh = greeble::Mesh::primitive(Shape::Sphere, Tessellation { segments, rings });
    let positions: Vec<[f32; 3]> = mesh.positions.iter().map(|p| [p[0] * 4.0, p[1] * 1.2, p[2]]).collect();
    MeshAsset::new(MeshSource { positions: &positions, indices: &mesh.indices, normals: None, polygons: None }).unwrap()
}

fn meshes(c: &mut Criterion) {
    let hull = Arc::new(ellipsoid(250, 200));
    let part = Arc::new(ellipsoid(25, 20));
    assert!((99_000..=101_000).contains(&hull.triangle_count()), "{}", hull.triangle_count());
    assert!((900..=1_100).contains(&part.triangle_count()), "{}", part.triangle_count());
    let on_hull = |selection: Selection| {
        detail(Detail::root(Shape::Mesh(MeshId(0))))
            .then(detail(Detail::new(Shape::Mesh(MeshId(1)), selection).size(0.01)))
            .to_program_with_meshes(vec![hull.clone(), part.clone()])
            .unwrap()
    };
    let options = EvalOptions::default();
    let mut group = c.benchmark_group("meshes");
    group.sample_size(20);
    let mut reused = Instances::new();
    for (name, selection) in [
        ("scatter_100k_on_100k_hull", Selection::scatter(100_000)),
        ("faces_of_100k_hull", Selection::Faces { facing: None, min_area: 0.0 }),
    ] {
        let program = on_hull(selection);
        let count = program.evaluate(&options).instances.len();
        group.throughput(Throughput::Elements(count as u64));
        // Warm: the hull's tables are built by the first evaluation and cached on the asset.
        group.bench_function(name, |b| b.iter(|| black_box(program.evaluate_into(&options, &mut reused))));
    }
    let spaced = on_hull(Selection::Scatter { n: 20_000, spacing: 0.01, facing: None });
    group.bench_function("spaced_scatter_20k_on_100k_hull", |b| {
        b.iter(|| black_box(spaced.evaluate_into(&options, &mut reused)))
    });
    // Picking a 500k-triangle hull (the largest asset): one ray through its
    // BVH, built by the first pick and kept on the asset.
    let big = Arc::new(ellipsoid(500, 500));
    assert!(big.triangle_count() >= 498_000, "{}", big.triangle_count());
    let one = detail(Detail::root(Shape::Mesh(MeshId(0)))).to_program_with_meshes(vec![big.clone()]).unwrap();
    let placed = one.evaluate(&options).instances;
    let meshes = [big.clone()];
    let eye = glam::Vec3::new(3.0, 2.0, 6.0);
    assert!(placed.pick(eye, -eye, &meshes).is_some());
    group.bench_function("pick_500k_hull", |b| b.iter(|| black_box(placed.pick(black_box(eye), -eye, &meshes))));
    group.sample_size(10);
    group.bench_function("tables_of_100k_hull_from_scratch", |b| {
        b.iter(|| {
            let fresh = ellipsoid(250, 200);
            black_box((fresh.faces().len(), fresh.areas().total(), fresh.edges().len()))
        })
    });
    group.finish();
}

criterion_group!(benches, meshes);
criterion_main!(benches);
