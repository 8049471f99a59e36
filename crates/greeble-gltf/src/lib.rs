//! # greeble-gltf: exporters for Greeble instances
//!
//! - [`gltf`]: glTF 2.0, as binary GLB or as `.gltf` + `.bin`, in two
//!   layouts: `instanced` (one mesh per shape, each of the document's meshes
//!   written once, and EXT_mesh_gpu_instancing, so a million instances stay
//!   small) and `nodes` (one node per placement, grouped by depth, for
//!   readers without the extension).
//! - [`maya`]: the paper's own output, a Python script for `maya.cmds`
//!   (meshes rebuilt with OpenMaya's `MFnMesh` once and instanced).
//!
//! Both stream: they read the evaluator's [`greeble::Instances`] in place
//! and write as they go, so an export never holds a second copy of the
//! placements.

use std::sync::Arc;

use glam::Mat4;
use greeble::{MeshAsset, Shape};

pub mod decompose;
pub mod gltf;
pub mod maya;

/// The most bytes of a node's or mesh's name that a file writes where it
/// may write it once per placement (the nodes layout, the Maya script): a
/// longer name is cut there, ending in `…`, so that a document's long
/// names cannot make an export of a million placements a million times
/// larger. Far above the names artists give (and the ids Greeble makes).
pub const MAX_NAME_BYTES: usize = 256;

/// `name`, cut to [`MAX_NAME_BYTES`] at a character's boundary.
fn bounded(name: std::borrow::Cow<'_, str>) -> std::borrow::Cow<'_, str> {
    if name.len() <= MAX_NAME_BYTES {
        return name;
    }
    let ellipsis = '…';
    let mut end = MAX_NAME_BYTES - ellipsis.len_utf8();
    while !name.is_char_boundary(end) {
        end -= 1;
    }
    format!("{}{ellipsis}", &name[..end]).into()
}

/// What to export: the instances, the graph nodes that made them (indexed
/// by instance `origin`), and the meshes they place.
#[derive(Clone, Copy)]
pub struct Scene<'a> {
    /// The document's name, used for the scene and the root node.
    pub name: &'a str,
    pub instances: &'a greeble::Instances,
    /// What traces each origin's placements back to the document: its graph
    /// node's id (`id`, or `subgraph/id` inside a subgraph), which stays
    /// when the artist renames the node and is unique in the document. The
    /// extras' `greeble_node`. An origin past the end is `node <origin>`.
    pub origin_ids: &'a [String],
    /// What the artist calls each origin's node (its name, after its
    /// subgraph's id inside a subgraph: `subgraph/name`): the glTF nodes'
    /// and the Maya objects' names. An origin past the end is called by its id.
    pub origin_labels: &'a [String],
    /// The program's mesh table: what [`Shape::Mesh`] instances place.
    pub meshes: &'a [Arc<MeshAsset>],
    /// What each mesh is called (the document's asset names); a mesh past
    /// the end is named `mesh <k>`.
    pub mesh_names: &'a [String],
    /// Where Greeble's world lies in the file: the identity, or an asset's
    /// [`greeble::Fit::to_file`], so that the export is in that asset's own
    /// units and position and lines up with the file it was imported from.
    pub frame: Mat4,
    /// The program's material table ([`greeble::InstanceInfo::material`]
    /// indexes it from 1).
    pub materials: &'a [greeble::Material],
    /// Each mesh's own material (an imported part's, from its file), by mesh index.
    pub mesh_materials: &'a [greeble::Material],
}

impl<'a> Scene<'a> {
    /// A scene of primitives only, in Greeble's units, its nodes called by
    /// their ids.
    pub fn new(name: &'a str, instances: &'a greeble::Instances, origin_ids: &'a [String]) -> Scene<'a> {
        Scene {
            name,
            instances,
            origin_ids,
            origin_labels: &[],
            meshes: &[],
            mesh_names: &[],
            frame: Mat4::IDENTITY,
            materials: &[],
            mesh_materials: &[],
        }
    }

    /// What an instance of `shape` made with material slot `material` looks like.
    pub fn look(&self, shape: Shape, material: u32) -> greeble::ResolvedMaterial {
        let set = material.checked_sub(1).and_then(|k| self.materials.get(k as usize));
        let own = shape.mesh().and_then(|id| self.mesh_materials.get(id.0 as usize));
        greeble::material::look(shape, set, own)
    }

    /// What a shape is called in the file: the primitive's name, or the
    /// mesh's (cut to [`MAX_NAME_BYTES`]).
    pub fn shape_name(&self, shape: Shape) -> std::borrow::Cow<'_, str> {
        match shape.mesh() {
            None => shape.name().into(),
            Some(id) => match self.mesh_names.get(id.0 as usize) {
                Some(name) => bounded(name.as_str().into()),
                None => format!("mesh {}", id.0).into(),
            },
        }
    }

    /// The triangles of a shape in its unit frame (a mesh missing from the
    /// table, which a compiled program never places, gives its box).
    pub fn shape_mesh(&self, shape: Shape, tessellation: greeble::Tessellation) -> greeble::Mesh {
        match shape.mesh().and_then(|id| self.meshes.get(id.0 as usize)) {
            Some(mesh) => mesh.mesh().clone(),
            None => greeble::Mesh::primitive(shape, tessellation),
        }
    }

    /// The id of the graph node behind `origin` (see [`Scene::origin_ids`]),
    /// cut to [`MAX_NAME_BYTES`].
    pub fn origin_id(&self, origin: u32) -> std::borrow::Cow<'_, str> {
        match self.origin_ids.get(origin as usize) {
            Some(id) => bounded(id.as_str().into()),
            None => format!("node {origin}").into(),
        }
    }

    /// What the artist calls the graph node behind `origin` (see
    /// [`Scene::origin_labels`]), cut to [`MAX_NAME_BYTES`].
    pub fn origin_label(&self, origin: u32) -> std::borrow::Cow<'_, str> {
        match self.origin_labels.get(origin as usize) {
            Some(label) => bounded(label.as_str().into()),
            None => self.origin_id(origin),
        }
    }
}
