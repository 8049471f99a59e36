//! # greeble-gltf: exporters for Greeble instances
//!
//! - [`gltf`]: glTF 2.0, as binary GLB or as `.gltf` + `.bin`, in two
//!   layouts: `instanced` (one mesh per primitive and EXT_mesh_gpu_instancing,
//!   so a million instances stay small) and `nodes` (one node per placement,
//!   grouped by depth, for readers without the extension).
//! - [`maya`]: the paper's own output, a Python script for `maya.cmds`.
//!
//! Both stream: they read the evaluator's [`greeble::Instances`] in place
//! and write as they go, so an export never holds a second copy of the
//! placements.

pub mod decompose;
pub mod gltf;
pub mod maya;

/// What to export: the instances, and the names of the graph nodes that
/// made them (indexed by instance `origin`).
#[derive(Clone, Copy)]
pub struct Scene<'a> {
    /// The document's name, used for the scene and the root node.
    pub name: &'a str,
    pub instances: &'a greeble::Instances,
    /// The name of the node behind each origin; an origin past the end is
    /// named `node <origin>`.
    pub origin_names: &'a [String],
}

impl Scene<'_> {
    /// The name of the graph node behind `origin`.
    pub fn origin_name(&self, origin: u32) -> std::borrow::Cow<'_, str> {
        match self.origin_names.get(origin as usize) {
            Some(name) => name.as_str().into(),
            None => format!("node {origin}").into(),
        }
    }
}
