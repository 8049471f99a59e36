//! # greeble: procedural incidental detail
//!
//! The core of Greeble: the detail model of the paper *Synthesis of
//! Incidental Detail as Composable Components in a Functional Language*, its
//! free-monad DSL, and the evaluator that turns a program into placed,
//! GPU-ready instances. No UI, no GPU; `docs/semantics.md` in the repository
//! is the specification every function here follows.
//!
//! The paper's Fig. 2, written in the DSL (631 placements on a root cylinder):
//!
//! ```
//! use greeble::prelude::*;
//! use glam::vec3;
//!
//! let first_branch = detail((Shape::Sphere, Selection::cube_faces(Axes::Y), 0.6))
//!     .then(detail((Shape::Cylinder, Selection::sphere_loop(8, 0.0), 0.3)));
//! let second_branch = detail((Shape::Cube, Selection::cube_faces(Axes::X), 0.4))
//!     .then(detail((Shape::Cylinder, Selection::cube_faces(Axes::Z), 0.7)));
//! let apply_detail = detail((Shape::Cube, Selection::cylinder_loop(6, 0.0), vec3(0.2, 0.4, 0.2)))
//!     .then(branch([first_branch, second_branch]))
//!     .then(detail((Shape::Sphere, Selection::cylinder_loop(4, 0.0), 0.4)));
//! let program = detail(Detail::root(Shape::Cylinder)).then(apply_detail);
//!
//! let out = program.to_program().unwrap().evaluate(&EvalOptions::default());
//! assert_eq!(out.instances.len(), 631);
//! assert_eq!(out.instances.batch(Shape::Cube).len(), 6 + 12);
//! assert_eq!(out.instances.batch(Shape::Cylinder).len(), 1 + 96 + 24);
//! assert_eq!(out.instances.batch(Shape::Sphere).len(), 12 + 384 + 96);
//! assert_eq!(out.instances.count_by_depth(), vec![1, 6, 24, 120, 480]);
//! ```
//!
//! The paper's Fig. 3: values in open ends place cubes at three heights.
//!
//! ```
//! use greeble::prelude::*;
//!
//! let segment = pure_branch([-0.5_f32, 0.0, 0.5]);
//! let cube_segment = segment.bind(|height| detail((Shape::Cube, Selection::cylinder_loop(4, height), 0.2)));
//! let program = detail(Detail::root(Shape::Cylinder)).then(cube_segment);
//!
//! let out = program.to_program().unwrap().evaluate(&EvalOptions::default());
//! let heights: Vec<f32> = out.instances.iter_canonical().skip(1).map(|p| p.transform.w_axis.y).collect();
//! assert_eq!(heights, [[-0.5; 4], [0.0; 4], [0.5; 4]].concat());
//! ```

pub mod asset;
pub mod detail;
pub mod dsl;
pub mod eval;
pub mod instances;
pub mod material;
pub mod mesh;
pub mod palette;
pub mod paper;
pub mod pick;
pub mod placement;
pub mod program;
pub mod random;
pub mod selection;
pub mod shape;

pub use asset::{Fit, MAX_MESH_TRIANGLES, MeshAsset, MeshEdge, MeshError, MeshFace, MeshSource};
pub use detail::{Detail, Scale3, Step, Variation};
pub use dsl::{DetailGen, branch, choose, choose_keyed, detail, done, pure, pure_branch, recursive};
pub use eval::{EvalOptions, EvalReport, Evaluation};
pub use instances::{Aabb, InstanceInfo, Instances, Placement, ShapeBatch};
pub use material::{MAX_MATERIALS, Material, ResolvedMaterial};
pub use mesh::{Mesh, Tessellation};
pub use program::{Alternative, Node, NodeId, Program, ProgramBuilder, ProgramError};
pub use selection::{
    Axes, Axis, DEFAULT_EDGE_ANGLE, Face, Facing, MAX_SELECTION_POINTS, Selection, Surface, SurfacePoint,
};
pub use shape::{MeshId, Shape};

/// Everything a DSL program needs, for `use greeble::prelude::*`.
pub mod prelude {
    pub use crate::{
        Axes, Axis, Detail, DetailGen, EvalOptions, Face, Selection, Shape, Step, Variation, branch, choose, detail,
        done, pure, pure_branch, recursive,
    };
}
