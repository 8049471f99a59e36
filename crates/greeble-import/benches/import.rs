//! Importing a 500k-triangle GLB (the largest asset a document may hold):
//! parsing, buffers, node transforms, and the document's asset with its
//! fitted core mesh and computed normals. Results are recorded in
//! `docs/performance.md`.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a benchmark: a failure is a bug to see, with its message")]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};

/// A GLB of a `n x n` grid of quads bent into a tube (2 n² triangles, u32 indices).
fn grid_glb(n: u32) -> Vec<u8> {
    let mut positions = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let angle = std::f32::consts::TAU * i as f32 / n as f32;
            positions.extend([angle.cos(), j as f32 / n as f32 * 4.0, angle.sin()]);
        }
    }
    let mut indices = Vec::new();
    let at = |i: u32, j: u32| j * (n + 1) + i;
    for j in 0..n {
        for i in 0..n {
            indices.extend([at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i + 1, j)]);
        }
    }
    let mut bin: Vec<u8> = positions.iter().flat_map(|v: &f32| v.to_le_bytes()).collect();
    let index_offset = bin.len();
    bin.extend(indices.iter().flat_map(|i: &u32| i.to_le_bytes()));
    let vertices = positions.len() / 3;
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],
        "meshes":[{{"name":"tube","primitives":[{{"attributes":{{"POSITION":0}},"indices":1}}]}}],
        "accessors":[{{"bufferView":0,"componentType":5126,"count":{vertices},"type":"VEC3","min":[-1,0,-1],"max":[1,4,1]}},
                     {{"bufferView":1,"componentType":5125,"count":{},"type":"SCALAR"}}],
        "bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":{index_offset}}},{{"buffer":0,"byteOffset":{index_offset},"byteLength":{}}}],
        "buffers":[{{"byteLength":{}}}]}}"#,
        indices.len(),
        indices.len() * 4,
        bin.len()
    );
    let mut json = json.into_bytes();
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let mut out = Vec::new();
    out.extend(b"glTF");
    out.extend(2u32.to_le_bytes());
    out.extend(((12 + 8 + json.len() + 8 + bin.len()) as u32).to_le_bytes());
    out.extend((json.len() as u32).to_le_bytes());
    out.extend(b"JSON");
    out.extend(&json);
    out.extend((bin.len() as u32).to_le_bytes());
    out.extend(b"BIN\0");
    out.extend(&bin);
    out
}

fn import(c: &mut Criterion) {
    let glb = grid_glb(500);
    let assets = greeble_import::read_assets("tube.glb", &glb, greeble_import::Grouping::WholeFile).unwrap();
    assert_eq!(assets[0].triangle_count(), 500_000);
    let mut group = c.benchmark_group("import");
    group.sample_size(10);
    group.bench_function("glb_500k_triangles", |b| {
        b.iter(|| {
            black_box(greeble_import::read_assets("tube.glb", &glb, greeble_import::Grouping::WholeFile).unwrap())
        })
    });
    group.finish();
}

criterion_group!(benches, import);
criterion_main!(benches);
