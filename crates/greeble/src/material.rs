//! Materials: how a detail's placements look, in glTF 2.0's
//! metallic-roughness model (`docs/semantics.md` §3.6), so that the viewport,
//! three.js and Blender agree.
//!
//! The core carries materials without drawing them: a [`crate::Step`] may
//! set one, the program keeps a table of the distinct materials its steps
//! set ([`crate::Program::materials`]), and each instance records which one
//! made it ([`crate::InstanceInfo::material`]). The renderer and the
//! exporters read the table; the placements never depend on it.

use serde::{Deserialize, Serialize};

use crate::Shape;

/// The most distinct materials one program may set (the renderer keeps
/// them in one uniform block, the exporters write one glTF material each).
pub const MAX_MATERIALS: usize = 256;

/// How many colour variants a step with colour jitter has (see
/// [`crate::Variation::hue_jitter`]): few enough that each is one material of
/// the program's table (and of an export), many enough to read as variety.
pub const COLOR_VARIANTS: usize = 8;

/// A detail's material. A field left `None` is the placed mesh's own (an
/// imported part's material from its file) or, failing that, Greeble's
/// default look for the shape.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Material {
    /// Base colour, linear RGB, each in [0, 1].
    pub color: Option<[f32; 3]>,
    /// Metalness in [0, 1].
    pub metallic: Option<f32>,
    /// Perceptual roughness in [0, 1].
    pub roughness: Option<f32>,
    /// Emitted colour, linear RGB, each in [0, 1].
    pub emissive: Option<[f32; 3]>,
}

/// A material with every field decided: what a placement is drawn and
/// exported with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ResolvedMaterial {
    pub color: [f32; 3],
    pub metallic: f32,
    pub roughness: f32,
    pub emissive: [f32; 3],
}

impl Material {
    /// Whether this material sets nothing (the placement keeps its mesh's look).
    pub fn is_empty(&self) -> bool {
        *self == Material::default()
    }

    /// Why this material cannot be used (a component outside [0, 1], or not
    /// finite), or `None` when it can.
    pub fn problem(&self) -> Option<String> {
        let unit = |v: f32| (0.0..=1.0).contains(&v);
        let colour = |name: &str, c: Option<[f32; 3]>| {
            c.filter(|c| !c.iter().all(|&v| unit(v))).map(|c| format!("{name} {c:?} is not a colour in [0, 1]"))
        };
        let factor =
            |name: &str, v: Option<f32>| v.filter(|&v| !unit(v)).map(|v| format!("{name} {v} is not in [0, 1]"));
        colour("color", self.color)
            .or_else(|| factor("metallic", self.metallic))
            .or_else(|| factor("roughness", self.roughness))
            .or_else(|| colour("emissive", self.emissive))
    }

    /// This material's fields over `base` (the mesh's own material, or the default look).
    pub fn over(&self, base: ResolvedMaterial) -> ResolvedMaterial {
        ResolvedMaterial {
            color: self.color.unwrap_or(base.color),
            metallic: self.metallic.unwrap_or(base.metallic),
            roughness: self.roughness.unwrap_or(base.roughness),
            emissive: self.emissive.unwrap_or(base.emissive),
        }
    }
}

/// The colour of variant `k` (of [`COLOR_VARIANTS`]) of linear `color`: its
/// hue turned and its value scaled by fixed fractions of the jitters, spread
/// evenly over [-1, 1] (value in order, hue in a golden-ratio shuffle, so
/// that the two do not move together). Computed on the sRGB-encoded colour,
/// where equal steps look equal.
pub fn colour_variant(color: [f32; 3], k: usize, hue_jitter: f32, value_jitter: f32) -> [f32; 3] {
    let spread = |t: f32| 2.0 * t - 1.0;
    let value_step = spread((k as f32 + 0.5) / COLOR_VARIANTS as f32);
    let hue_step = spread((k as f32 * 0.618_034 + 0.5).fract());
    let [h, s, v] = hsv_from_rgb(color.map(linear_to_srgb));
    let h = (h + hue_jitter * hue_step).rem_euclid(1.0);
    let v = (v * (1.0 + value_jitter * value_step)).clamp(0.0, 1.0);
    rgb_from_hsv([h, s, v]).map(srgb_to_linear)
}

/// Hue (turns), saturation and value of an RGB colour in [0, 1].
pub fn hsv_from_rgb([r, g, b]: [f32; 3]) -> [f32; 3] {
    let max = r.max(g).max(b);
    let range = max - r.min(g).min(b);
    let hue = if range <= 0.0 {
        0.0
    } else if max == r {
        ((g - b) / range).rem_euclid(6.0) / 6.0
    } else if max == g {
        ((b - r) / range + 2.0) / 6.0
    } else {
        ((r - g) / range + 4.0) / 6.0
    };
    [hue, if max > 0.0 { range / max } else { 0.0 }, max]
}

/// An RGB colour in [0, 1] from hue (turns, any value: it wraps), saturation and value in [0, 1].
pub fn rgb_from_hsv([h, s, v]: [f32; 3]) -> [f32; 3] {
    let sector = (h * 6.0).rem_euclid(6.0);
    let f = |n: f32| {
        let k = (n + sector).rem_euclid(6.0);
        v - v * s * k.min(4.0 - k).clamp(0.0, 1.0)
    };
    [f(5.0), f(3.0), f(1.0)]
}

impl ResolvedMaterial {
    /// A rough, almost dielectric surface of colour `color` (linear RGB):
    /// Greeble's default look.
    pub const fn plain(color: [f32; 3]) -> Self {
        ResolvedMaterial { color, metallic: 0.1, roughness: 0.6, emissive: [0.0; 3] }
    }
}

/// What an instance of `shape` is drawn and exported with: the material its
/// step set (`set`), over the placed mesh's own (`own`, an imported part's
/// material from its file), over the shape's default colour.
pub fn look(shape: Shape, set: Option<&Material>, own: Option<&Material>) -> ResolvedMaterial {
    let [r, g, b, _] = crate::palette::shape_colour(shape);
    let base = ResolvedMaterial::plain([r, g, b]);
    let base = own.map_or(base, |own| own.over(base));
    set.map_or(base, |set| set.over(base))
}

/// One sRGB-encoded component (as colour pickers and `#rrggbb` show it) in linear light.
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.040_45 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
}

/// One linear component, sRGB-encoded.
pub fn linear_to_srgb(c: f32) -> f32 {
    if c <= 0.003_130_8 { c * 12.92 } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 }
}

/// `#rrggbb` in linear RGB.
pub fn linear_from_srgb8(rgb: [u8; 3]) -> [f32; 3] {
    rgb.map(|c| srgb_to_linear(f32::from(c) / 255.0))
}

/// Linear RGB as the nearest `#rrggbb` bytes.
pub fn srgb8_from_linear(rgb: [f32; 3]) -> [u8; 3] {
    rgb.map(|c| (linear_to_srgb(c.clamp(0.0, 1.0)) * 255.0).round() as u8)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_srgb_byte_survives_the_trip_through_linear() {
        for b in 0..=255u8 {
            assert_eq!(srgb8_from_linear(linear_from_srgb8([b; 3])), [b; 3]);
        }
        // Mid grey in sRGB is about a fifth of the light.
        assert!((srgb_to_linear(0.5) - 0.214).abs() < 1e-3);
    }

    #[test]
    fn fields_left_out_come_from_the_base_and_out_of_range_values_are_named() {
        let base = ResolvedMaterial { roughness: 0.6, metallic: 0.0, ..ResolvedMaterial::plain([0.5; 3]) };
        let steel = Material { metallic: Some(1.0), roughness: Some(0.3), ..Material::default() };
        let got = steel.over(base);
        assert_eq!((got.color, got.metallic, got.roughness, got.emissive), ([0.5; 3], 1.0, 0.3, [0.0; 3]));
        assert_eq!(steel.problem(), None);
        let bad = Material { roughness: Some(1.5), ..Material::default() };
        assert_eq!(bad.problem().as_deref(), Some("roughness 1.5 is not in [0, 1]"));
        let nan = Material { color: Some([0.1, f32::NAN, 0.0]), ..Material::default() };
        assert!(nan.problem().is_some_and(|p| p.starts_with("color")));
    }

    #[test]
    fn colour_variants_spread_around_the_colour_and_keep_it_without_jitter() {
        let orange = linear_from_srgb8([0xe0, 0x80, 0x20]);
        for k in 0..COLOR_VARIANTS {
            let same = colour_variant(orange, k, 0.0, 0.0);
            assert!(same.iter().zip(orange).all(|(a, b)| (a - b).abs() < 1e-5), "{same:?}");
        }
        let values: Vec<f32> = (0..COLOR_VARIANTS)
            .map(|k| hsv_from_rgb(colour_variant(orange, k, 0.0, 0.5).map(linear_to_srgb))[2])
            .collect();
        assert!(values.windows(2).all(|w| w[0] <= w[1]), "{values:?}");
        assert!(values[0] < 0.6 && values[7] > 0.95, "{values:?}");
        // Hue turns both ways around the wheel.
        let hues: Vec<f32> = (0..COLOR_VARIANTS)
            .map(|k| hsv_from_rgb(colour_variant(orange, k, 0.1, 0.0).map(linear_to_srgb))[0])
            .collect();
        let base = hsv_from_rgb(orange.map(linear_to_srgb))[0];
        assert!(hues.iter().any(|&h| h < base - 0.05) && hues.iter().any(|&h| h > base + 0.05), "{hues:?} {base}");
        assert_eq!(rgb_from_hsv(hsv_from_rgb([0.2, 0.4, 0.6])).map(|c| (c * 1e4).round()), [2000.0, 4000.0, 6000.0]);
    }

    #[test]
    fn a_look_takes_each_field_from_the_step_then_the_mesh_then_the_shape() {
        let own = Material { color: Some([0.1, 0.2, 0.3]), roughness: Some(0.2), ..Material::default() };
        let set = Material { roughness: Some(0.9), emissive: Some([1.0, 0.0, 0.0]), ..Material::default() };
        let got = look(Shape::Cube, Some(&set), Some(&own));
        assert_eq!(
            (got.color, got.metallic, got.roughness, got.emissive),
            ([0.1, 0.2, 0.3], 0.1, 0.9, [1.0, 0.0, 0.0])
        );
        let [r, g, b, _] = crate::palette::shape_colour(Shape::Sphere);
        assert_eq!(look(Shape::Sphere, None, None), ResolvedMaterial::plain([r, g, b]));
    }
}
