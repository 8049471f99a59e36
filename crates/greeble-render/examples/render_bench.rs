//! Frame and update times for 10k, 100k and 1M cube instances offscreen at
//! 1280x720, for `docs/performance.md`:
//!
//! ```text
//! cargo run --release -p greeble-render --example render_bench [frames]
//! ```
//! "update" is uploading a changed set of instances; "frame" is preparing,
//! drawing and reading back one frame (the read-back waits for the GPU, so
//! it measures the whole frame).

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "an example: a failure is a bug to see, with its message")]

use std::time::Instant;

use greeble::prelude::*;
use greeble_render::{Offscreen, OrbitCamera, ViewStyle};

fn cubes(side: u32) -> greeble::Instances {
    let grid = detail(Detail::root(Shape::Cube).size(glam::vec3(10.0, 0.1, 10.0))).then(detail(
        Detail::new(Shape::Cube, Selection::Grid { face: Face::Up, n: side, m: side })
            .scale(3.0 / side as f32)
            .up(glam::Vec3::Y),
    ));
    grid.to_program().expect("valid").evaluate(&EvalOptions::default()).instances
}

fn main() {
    let frames: u32 = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(10);
    let mut offscreen = Offscreen::new().expect("an adapter");
    println!("adapter: {}", offscreen.adapter());
    for side in [100u32, 316, 1000] {
        let instances = cubes(side);
        let other = cubes(side - 1);
        // Warm up (first upload allocates; first frame compiles pipelines).
        offscreen.update(&instances).expect("the benchmark scene fits the GPU");
        let mut camera = OrbitCamera::default();
        camera.frame(&instances.bounds().expect("not empty"), 1280.0 / 720.0);
        offscreen.render(&camera, 1280, 720, &ViewStyle::default()).expect("rendered");
        let mut update_ms = Vec::new();
        for k in 0..frames.min(5) {
            let start = Instant::now();
            offscreen.update(if k % 2 == 0 { &other } else { &instances }).expect("the benchmark scene fits the GPU");
            update_ms.push(start.elapsed().as_secs_f64() * 1e3);
        }
        offscreen.update(&instances).expect("the benchmark scene fits the GPU");
        let mut frame_ms = Vec::new();
        for _ in 0..frames {
            let start = Instant::now();
            offscreen.render(&camera, 1280, 720, &ViewStyle::default()).expect("rendered");
            frame_ms.push(start.elapsed().as_secs_f64() * 1e3);
        }
        let median = |v: &mut Vec<f64>| {
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        };
        println!(
            "{:>8} cubes: update {:.1} ms, frame {:.1} ms (medians of {} and {})",
            instances.len() - 1,
            median(&mut update_ms),
            median(&mut frame_ms),
            update_ms.len(),
            frame_ms.len()
        );
    }
}
