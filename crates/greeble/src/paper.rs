//! The paper's example programs, written in the DSL.
//!
//! Used by the documentation, the tests and the benchmarks (which scale
//! Fig. 2 up by the number of cubes around the root).

use glam::vec3;

use crate::prelude::*;

/// The paper's Fig. 2 on a root cylinder, with `cubes_around` cubes in the
/// first loop (the paper has 6, giving 631 placements; each cube carries a
/// subtree of 105, so the total is `1 + 105 * cubes_around`).
pub fn fig2(cubes_around: u32) -> DetailGen<()> {
    let first_branch = detail((Shape::Sphere, Selection::cube_faces(Axes::Y), 0.6)).then(detail((
        Shape::Cylinder,
        Selection::sphere_loop(8, 0.0),
        0.3,
    )));
    let second_branch = detail((Shape::Cube, Selection::cube_faces(Axes::X), 0.4)).then(detail((
        Shape::Cylinder,
        Selection::cube_faces(Axes::Z),
        0.7,
    )));
    let apply_detail = detail((Shape::Cube, Selection::cylinder_loop(cubes_around, 0.0), vec3(0.2, 0.4, 0.2)))
        .then(branch([first_branch, second_branch]))
        .then(detail((Shape::Sphere, Selection::cylinder_loop(4, 0.0), 0.4)));
    detail(Detail::root(Shape::Cylinder)).then(apply_detail)
}

/// The number of cubes around the root that makes [`fig2`] place at least
/// `placements` instances.
pub fn fig2_cubes_for(placements: u64) -> u32 {
    placements.saturating_sub(1).div_ceil(105).clamp(1, u32::MAX as u64) as u32
}

/// The heights of the paper's Fig. 3 segments.
pub const FIG3_HEIGHTS: [f32; 3] = [-0.5, 0.0, 0.5];

/// The paper's Fig. 3: a cylinder with a loop of four cubes at each of
/// [`FIG3_HEIGHTS`], the heights carried as values in open ends.
pub fn fig3() -> DetailGen<()> {
    let segment = pure_branch(FIG3_HEIGHTS);
    let cube_segment = segment.bind(|height| detail((Shape::Cube, Selection::cylinder_loop(4, height), 0.2)));
    detail(Detail::root(Shape::Cylinder)).then(cube_segment)
}
