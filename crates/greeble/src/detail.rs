//! One step of detail: what to place, where on the parent, and how big.

use glam::Vec3;
use serde::{Deserialize, Serialize};

use crate::{Material, Selection, Shape};

/// The paper's `Detail`: `{ shape, selection, scale, size, up }`.
///
/// `scale` is carried (every descendant inherits it); `size` is the detail's
/// own (it stretches its mesh and moves the points its children stand on,
/// but is not inherited); `up` is the direction in the detail's own frame
/// that is turned onto the normal of the point it stands on.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Detail {
    pub shape: Shape,
    pub selection: Selection,
    pub scale: Vec3,
    pub size: Vec3,
    pub up: Vec3,
}

impl Detail {
    /// A detail with scale 1, size 1 and up +X (the paper's "fwd", which its
    /// examples use for every detail below the root).
    pub const fn new(shape: Shape, selection: Selection) -> Detail {
        Detail { shape, selection, scale: Vec3::ONE, size: Vec3::ONE, up: Vec3::X }
    }

    /// A root detail: placed on the implicit root at `centre` with up +Y.
    pub const fn root(shape: Shape) -> Detail {
        Detail { shape, selection: Selection::Centre, scale: Vec3::ONE, size: Vec3::ONE, up: Vec3::Y }
    }

    /// Sets the carried scale; a number means that number on all three axes.
    pub fn scale(mut self, scale: impl Into<Scale3>) -> Detail {
        self.scale = scale.into().0;
        self
    }

    /// Sets the detail's own size; a number means that number on all three axes.
    pub fn size(mut self, size: impl Into<Scale3>) -> Detail {
        self.size = size.into().0;
        self
    }

    /// Sets the up direction.
    pub fn up(mut self, up: Vec3) -> Detail {
        self.up = up;
        self
    }

    /// Adds seeded variation (see [`Variation`]), making a [`Step`].
    pub fn vary(self, variation: Variation) -> Step {
        Step { detail: self, variation, material: Material::default(), key: None }
    }
}

/// A per-axis factor written as one number (uniform) or three.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scale3(pub Vec3);

impl From<f32> for Scale3 {
    fn from(v: f32) -> Self {
        Scale3(Vec3::splat(v))
    }
}
impl From<Vec3> for Scale3 {
    fn from(v: Vec3) -> Self {
        Scale3(v)
    }
}
impl From<(f32, f32, f32)> for Scale3 {
    fn from((x, y, z): (f32, f32, f32)) -> Self {
        Scale3(Vec3::new(x, y, z))
    }
}

/// Seeded randomness on one detail, drawn per placement (see `docs/semantics.md`).
///
/// The default is no variation, which is exactly the paper's detail.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Variation {
    /// Probability in [0, 1] that each selected point is kept (1 keeps all).
    pub keep: f32,
    /// The carried scale is multiplied by a factor drawn uniformly from
    /// [1 - scale_jitter, 1 + scale_jitter]; in [0, 1).
    pub scale_jitter: f32,
    /// The detail is turned about the point's normal by an angle drawn
    /// uniformly from [-spin_jitter, spin_jitter] radians.
    pub spin_jitter: f32,
    /// The hue of the step's material colour is turned by up to this much
    /// either way, in turns of the colour wheel, in [0, 0.5] (one of
    /// [`crate::material::COLOR_VARIANTS`] fixed variants, drawn per placement).
    pub hue_jitter: f32,
    /// Its value (brightness) is multiplied by up to 1 ± this, in [0, 1].
    pub value_jitter: f32,
}

impl Default for Variation {
    fn default() -> Self {
        Variation { keep: 1.0, scale_jitter: 0.0, spin_jitter: 0.0, hue_jitter: 0.0, value_jitter: 0.0 }
    }
}

impl Variation {
    /// Whether this variation changes nothing.
    pub fn is_none(&self) -> bool {
        *self == Variation::default()
    }

    /// Whether the material's colour varies per placement.
    pub fn varies_colour(&self) -> bool {
        self.hue_jitter != 0.0 || self.value_jitter != 0.0
    }
}

/// What one DSL `detail` call places: a [`Detail`], its [`Variation`], its
/// [`Material`], and an optional random key.
///
/// The key names the step's random streams. Without one, the key is derived
/// from the detail's own parameters, so editing another subtree never
/// re-rolls this one; give a key when two sibling steps are identical but
/// must vary independently, or to keep a stream while editing parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Step {
    pub detail: Detail,
    pub variation: Variation,
    /// How the placements look; never changes where they go (nor the key).
    #[serde(default)]
    pub material: Material,
    pub key: Option<u64>,
}

impl Step {
    /// Sets the variation.
    pub fn variation(mut self, variation: Variation) -> Step {
        self.variation = variation;
        self
    }

    /// Sets the material.
    pub fn material(mut self, material: Material) -> Step {
        self.material = material;
        self
    }

    /// Sets the random key.
    pub fn keyed(mut self, key: u64) -> Step {
        self.key = Some(key);
        self
    }
}

impl From<Detail> for Step {
    fn from(detail: Detail) -> Step {
        Step { detail, variation: Variation::default(), material: Material::default(), key: None }
    }
}

/// The paper's `detail Shape Selection Scale`.
impl<S: Into<Scale3>> From<(Shape, Selection, S)> for Step {
    fn from((shape, selection, scale): (Shape, Selection, S)) -> Step {
        Detail::new(shape, selection).scale(scale).into()
    }
}
