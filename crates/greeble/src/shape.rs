//! The primitives a detail can place.
//!
//! Every primitive is unit-sized in its own frame and fits the box [-1, 1] on
//! every axis, with +Y as its own up (see `docs/semantics.md`).

use serde::{Deserialize, Serialize};

/// A primitive mesh. Its mesh space is the box [-1, 1]^3.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Shape {
    /// The box [-1, 1]^3 (edge length 2).
    Cube,
    /// Radius 1 around the Y axis, from y = -1 to y = 1, capped.
    Cylinder,
    /// Radius 1 about the origin.
    Sphere,
}

impl Shape {
    /// Every shape, in the order of [`Shape::index`].
    pub const ALL: [Shape; 3] = [Shape::Cube, Shape::Cylinder, Shape::Sphere];
    /// How many shapes there are (the length of per-shape tables).
    pub const COUNT: usize = Self::ALL.len();

    /// A dense index (0 for cube, 1 for cylinder, 2 for sphere) for per-shape tables.
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The lower-case name used in documents, the CLI and exports.
    pub const fn name(self) -> &'static str {
        match self {
            Shape::Cube => "cube",
            Shape::Cylinder => "cylinder",
            Shape::Sphere => "sphere",
        }
    }

    /// The shape with this [`Shape::name`], if any.
    pub fn from_name(name: &str) -> Option<Shape> {
        Shape::ALL.into_iter().find(|s| s.name() == name)
    }
}

impl std::fmt::Display for Shape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
