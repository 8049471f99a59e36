//! What a detail can place: one of the three primitives, or a mesh the
//! artist brought (a [`crate::MeshAsset`] of the program's mesh table).
//!
//! Every shape is unit-sized in its own frame and fits the box [-1, 1] on
//! every axis, with +Y as its own up (see `docs/semantics.md`): primitives
//! by construction, meshes by their fit (centred, largest half-extent 1).

use serde::{Deserialize, Serialize};

/// A mesh of a program's mesh table (for documents: the document's
/// `assets`, in order).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct MeshId(pub u32);

/// A shape a detail places.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Shape {
    /// The box [-1, 1]^3 (edge length 2).
    Cube,
    /// Radius 1 around the Y axis, from y = -1 to y = 1, capped.
    Cylinder,
    /// Radius 1 about the origin.
    Sphere,
    /// A mesh of the program's mesh table, fitted to the unit frame.
    Mesh(MeshId),
}

impl Shape {
    /// The three primitives, in the order of [`Shape::slot`].
    pub const PRIMITIVES: [Shape; 3] = [Shape::Cube, Shape::Cylinder, Shape::Sphere];
    /// How many primitives there are: mesh `k` takes slot `PRIMITIVE_COUNT + k`.
    pub const PRIMITIVE_COUNT: usize = Self::PRIMITIVES.len();

    /// A dense index for per-shape tables: 0 cube, 1 cylinder, 2 sphere,
    /// then 3 + k for mesh k.
    pub const fn slot(self) -> usize {
        match self {
            Shape::Cube => 0,
            Shape::Cylinder => 1,
            Shape::Sphere => 2,
            Shape::Mesh(MeshId(k)) => Self::PRIMITIVE_COUNT + k as usize,
        }
    }

    /// The shape of a [`Shape::slot`].
    pub fn from_slot(slot: usize) -> Shape {
        match slot {
            0 => Shape::Cube,
            1 => Shape::Cylinder,
            2 => Shape::Sphere,
            k => Shape::Mesh(MeshId((k - Self::PRIMITIVE_COUNT).min(u32::MAX as usize) as u32)),
        }
    }

    /// The mesh, when the shape is one.
    pub const fn mesh(self) -> Option<MeshId> {
        match self {
            Shape::Mesh(id) => Some(id),
            _ => None,
        }
    }

    pub const fn is_primitive(self) -> bool {
        self.mesh().is_none()
    }

    /// The lower-case name used in documents, the CLI and exports (`mesh`
    /// for every mesh: documents name meshes by their asset's id).
    pub const fn name(self) -> &'static str {
        match self {
            Shape::Cube => "cube",
            Shape::Cylinder => "cylinder",
            Shape::Sphere => "sphere",
            Shape::Mesh(_) => "mesh",
        }
    }

    /// The primitive with this [`Shape::name`], if any.
    pub fn from_name(name: &str) -> Option<Shape> {
        Shape::PRIMITIVES.into_iter().find(|s| s.name() == name)
    }
}

impl std::fmt::Display for Shape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Shape::Mesh(MeshId(k)) => write!(f, "mesh {k}"),
            primitive => f.write_str(primitive.name()),
        }
    }
}
