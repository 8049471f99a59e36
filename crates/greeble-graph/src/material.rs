//! A detail node's `"material"` as the document writes it (`docs/format.md`):
//! colours as `#rrggbb` in sRGB, as colour pickers show them; metallic and
//! roughness as numbers that may read values. Compilation turns it into the
//! core's linear [`greeble::Material`].

use std::fmt;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::expr::Num;

/// `"material": { "color": "#rrggbb", "metallic": M, "roughness": R, "emissive": "#rrggbb" }`;
/// any field may be left out (the placed mesh's own, or the default look).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MaterialParam {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub color: Option<Srgb>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub metallic: Option<Num>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub roughness: Option<Num>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub emissive: Option<Srgb>,
}

impl MaterialParam {
    /// Whether it sets nothing (then the document does not write it).
    pub fn is_empty(&self) -> bool {
        *self == MaterialParam::default()
    }

    /// The numbers, named as problems name them.
    pub fn nums(&self) -> impl Iterator<Item = (&'static str, &Num)> {
        [("metallic", &self.metallic), ("roughness", &self.roughness)]
            .into_iter()
            .filter_map(|(name, n)| n.as_ref().map(|n| (name, n)))
    }

    pub fn nums_mut(&mut self) -> impl Iterator<Item = (&'static str, &mut Num)> {
        [("metallic", &mut self.metallic), ("roughness", &mut self.roughness)]
            .into_iter()
            .filter_map(|(name, n)| n.as_mut().map(|n| (name, n)))
    }
}

/// An sRGB colour of 8 bits a channel, written `#rrggbb` (read in either case).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Srgb(pub [u8; 3]);

impl Srgb {
    /// The colour in linear light, as the core, the renderer and glTF use it.
    pub fn linear(self) -> [f32; 3] {
        greeble::material::linear_from_srgb8(self.0)
    }

    /// Parses `#rrggbb`.
    pub fn parse(text: &str) -> Result<Srgb, ColorError> {
        let bad = || ColorError(text.chars().take(40).collect());
        let hex = text
            .strip_prefix('#')
            .filter(|h| h.len() == 6 && h.bytes().all(|b| b.is_ascii_hexdigit()))
            .ok_or_else(bad)?;
        let channel = |i: usize| u8::from_str_radix(&hex[i..i + 2], 16).map_err(|_| bad());
        Ok(Srgb([channel(0)?, channel(2)?, channel(4)?]))
    }
}

impl fmt::Display for Srgb {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let [r, g, b] = self.0;
        write!(f, "#{r:02x}{g:02x}{b:02x}")
    }
}

/// A colour that is not `#rrggbb`.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("the colour \"{0}\" is not written #rrggbb (six hexadecimal digits)")]
pub struct ColorError(String);

impl Serialize for Srgb {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for Srgb {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let text = <std::borrow::Cow<'de, str>>::deserialize(deserializer)?;
        Srgb::parse(&text).map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colours_read_in_either_case_and_write_in_lower_case() {
        assert_eq!(Srgb::parse("#FFd700"), Ok(Srgb([255, 215, 0])));
        assert_eq!(Srgb([255, 215, 0]).to_string(), "#ffd700");
        for bad in ["ffd700", "#ffd70", "#ffd7000", "#gg0000", "#+f0000", "#ééé", ""] {
            assert!(Srgb::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn a_material_reads_and_writes_the_fields_it_sets() {
        let json = r##"{"color":"#ffd700","roughness":0.4}"##;
        let m: MaterialParam = serde_json::from_str(json).unwrap();
        assert_eq!(m.color, Some(Srgb([255, 215, 0])));
        assert_eq!(m.metallic, None);
        assert_eq!(serde_json::to_string(&m).unwrap(), json);
        assert!(serde_json::from_str::<MaterialParam>(r##"{"colour":"#ffffff"}"##).is_err());
    }
}
