//! # greeble-graph: the Greeble document
//!
//! The graph that artists edit in the node editor and share as JSON: detail
//! nodes wired below a root, values nodes (the paper's `pure_branch`) whose
//! values downstream parameters read through expressions, random picks,
//! `done`, and reusable subgraphs with exposed parameters. This crate owns
//! the JSON format and its versions ([`Document::from_json`],
//! [`Document::to_json`]), validation with problems that name their node
//! ([`Document::validate`]), and compilation to a core program
//! ([`Document::compile`]).
//!
//! ```
//! let doc = greeble_graph::Document::from_json(r#"{
//!   "format": "greeble", "version": 2, "name": "ring",
//!   "nodes": [
//!     {"id": "root", "kind": "root"},
//!     {"id": "post", "kind": "detail", "shape": "cylinder", "selection": {"kind": "centre"}},
//!     {"id": "h", "kind": "values", "variable": "h", "values": [-0.5, 0.5]},
//!     {"id": "bolts", "kind": "detail", "shape": "cube",
//!      "selection": {"kind": "cylinder_loop", "n": 6, "h": "h"}, "scale": "0.1 + 0.1 * h", "up": [1, 0, 0]}
//!   ],
//!   "wires": [{"from": "root", "to": "post"}, {"from": "post", "to": "h"}, {"from": "h", "to": "bolts"}]
//! }"#).unwrap();
//! let compiled = doc.compile().unwrap();
//! assert_eq!(compiled.evaluate().instances.len(), 1 + 2 * 6);
//! ```

pub mod asset;
pub mod compile;
pub mod document;
pub mod edit;
pub mod expr;
pub mod index;
pub mod json;
pub mod material;
pub mod migrate;
pub mod problem;
pub mod refactor;
pub mod selection;
pub mod share;
pub mod validate;
pub mod variations;

pub use asset::{Asset, AssetError, MAX_ASSET_BYTES, MeshData};
pub use compile::Compiled;
pub use document::{
    Comment, DetailNode, Document, FORMAT_NAME, FORMAT_VERSION, FacingParam, Frame, Graph, InstanceNode, MAX_BUDGET,
    Node, NodeKind, ParamDef, RandomNode, SelectionParam, Settings, ShapeRef, Subgraph, ValueList, ValueRange,
    ValuesNode, VariationParam, Wire,
};
pub use edit::{Applied, Changes, Edit, EditError};
pub use expr::{Expr, ExprError, Num, Vec3Param};
pub use json::{LoadError, MAX_NOTE_CHARS, MAX_TEXT_CHARS};
pub use material::{Bound, ColorParam, MaterialParam, Srgb};
pub use problem::{NodeRef, Problem, ProblemKind, Severity};
pub use refactor::RefactorError;
pub use share::ShareError;
