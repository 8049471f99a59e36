//! A detail node's `"material"` as the document writes it (`docs/format.md`):
//! colours as `#rrggbb` in sRGB, as colour pickers show them, or as three
//! numbers (`{"hsv": [h, s, v]}`, `{"rgb": [r, g, b]}`) that may read values
//! and subgraph parameters; metallic and roughness as such numbers too.
//! Compilation turns it into the core's linear [`greeble::Material`].

use std::fmt;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::expr::Num;

/// `"material": { "color": "#rrggbb", "metallic": M, "roughness": R, "emissive": "#rrggbb" }`;
/// any field may be left out (the placed mesh's own, or the default look).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MaterialParam {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub color: Option<ColorParam>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub metallic: Option<Num>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub roughness: Option<Num>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub emissive: Option<ColorParam>,
}

/// Which values a number of a material may take.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bound {
    /// [0, 1]: metallic, roughness, saturation, value and RGB channels.
    Unit,
    /// Any finite number: a hue, in turns, wraps.
    Turns,
}

impl Bound {
    pub fn contains(self, v: f64) -> bool {
        match self {
            Bound::Unit => (0.0..=1.0).contains(&v),
            Bound::Turns => v.is_finite(),
        }
    }

    /// `v` as the value of the channel `name`, or why it is refused
    /// ("roughness 1.5 is not in [0, 1]"): the one message validation and
    /// compilation both give.
    pub fn check(self, name: &str, v: f64) -> Result<f64, String> {
        match self {
            _ if self.contains(v) => Ok(v),
            Bound::Unit => Err(format!("{name} {v} is not in [0, 1]")),
            Bound::Turns => Err(format!("{name} {v} is not a finite number")),
        }
    }
}

impl MaterialParam {
    /// Whether it sets nothing (then the document does not write it).
    pub fn is_empty(&self) -> bool {
        *self == MaterialParam::default()
    }

    /// The numbers, named as problems name them, with the values each may take.
    pub fn nums(&self) -> impl Iterator<Item = (&'static str, &Num, Bound)> {
        let factors = [("metallic", &self.metallic), ("roughness", &self.roughness)]
            .into_iter()
            .filter_map(|(name, n)| n.as_ref().map(|n| (name, n, Bound::Unit)));
        let colours = [(false, &self.color), (true, &self.emissive)]
            .into_iter()
            .filter_map(|(emissive, c)| c.as_ref().and_then(|c| c.channels(emissive)))
            .flatten();
        factors.chain(colours)
    }

    pub fn nums_mut(&mut self) -> impl Iterator<Item = (&'static str, &mut Num)> {
        let factors = [("metallic", &mut self.metallic), ("roughness", &mut self.roughness)]
            .into_iter()
            .filter_map(|(name, n)| n.as_mut().map(|n| (name, n)));
        let colours = [(false, &mut self.color), (true, &mut self.emissive)]
            .into_iter()
            .filter_map(|(emissive, c)| c.as_mut().and_then(|c| c.channels_mut(emissive)))
            .flatten();
        factors.chain(colours)
    }
}

/// The names of a colour's channels: `[base, emissive][hsv, rgb][channel]`.
const CHANNEL_NAMES: [[[&str; 3]; 2]; 2] = [
    [["color hue", "color saturation", "color value"], ["color red", "color green", "color blue"]],
    [["emissive hue", "emissive saturation", "emissive value"], ["emissive red", "emissive green", "emissive blue"]],
];

/// A colour as the document writes it: `"#rrggbb"`, or three numbers that
/// may read values and subgraph parameters, in sRGB as colour pickers show
/// them: `{"hsv": [hue in turns, saturation, value]}` or `{"rgb": [r, g, b]}`
/// (each in [0, 1]; a hue wraps).
#[derive(Clone, Debug, PartialEq)]
pub enum ColorParam {
    Hex(Srgb),
    Hsv([Num; 3]),
    Rgb([Num; 3]),
}

impl ColorParam {
    /// The channels that are numbers, in the order written, each named as
    /// problems name it ("color hue"; "emissive red" when `emissive`) with
    /// the values it may take; none for `#rrggbb`.
    pub fn channels(&self, emissive: bool) -> Option<[(&'static str, &Num, Bound); 3]> {
        let (names, [a, b, c], first) = match self {
            ColorParam::Hex(_) => return None,
            ColorParam::Hsv(n) => (CHANNEL_NAMES[usize::from(emissive)][0], n, Bound::Turns),
            ColorParam::Rgb(n) => (CHANNEL_NAMES[usize::from(emissive)][1], n, Bound::Unit),
        };
        Some([(names[0], a, first), (names[1], b, Bound::Unit), (names[2], c, Bound::Unit)])
    }

    fn channels_mut(&mut self, emissive: bool) -> Option<[(&'static str, &mut Num); 3]> {
        let (names, [a, b, c]) = match self {
            ColorParam::Hex(_) => return None,
            ColorParam::Hsv(n) => (CHANNEL_NAMES[usize::from(emissive)][0], n),
            ColorParam::Rgb(n) => (CHANNEL_NAMES[usize::from(emissive)][1], n),
        };
        Some([(names[0], a), (names[1], b), (names[2], c)])
    }

    /// The colour in linear light, given its channels' values (in the order
    /// of [`ColorParam::channels`], checked against their bounds; unused for
    /// `#rrggbb`).
    pub fn linear(&self, values: [f64; 3]) -> [f32; 3] {
        let srgb = match self {
            ColorParam::Hex(c) => return c.linear(),
            ColorParam::Hsv(_) => greeble::material::rgb_from_hsv(values.map(|v| v as f32)),
            ColorParam::Rgb(_) => values.map(|v| v as f32),
        };
        srgb.map(greeble::material::srgb_to_linear)
    }
}

impl From<Srgb> for ColorParam {
    fn from(c: Srgb) -> ColorParam {
        ColorParam::Hex(c)
    }
}

impl Serialize for ColorParam {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let (key, numbers) = match self {
            ColorParam::Hex(c) => return c.serialize(serializer),
            ColorParam::Hsv(n) => ("hsv", n),
            ColorParam::Rgb(n) => ("rgb", n),
        };
        let mut map = serializer.serialize_map(Some(1))?;
        map.serialize_entry(key, numbers)?;
        map.end()
    }
}

impl<'de> Deserialize<'de> for ColorParam {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_any(ColorVisitor)
    }
}

struct ColorVisitor;

const COLOR_FORMS: &str = r##""#rrggbb", {"hsv": [hue, saturation, value]} or {"rgb": [red, green, blue]}"##;

impl<'de> serde::de::Visitor<'de> for ColorVisitor {
    type Value = ColorParam;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "a colour: {COLOR_FORMS}")
    }

    fn visit_str<E: serde::de::Error>(self, text: &str) -> Result<ColorParam, E> {
        Srgb::parse(text).map(ColorParam::Hex).map_err(E::custom)
    }

    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<ColorParam, A::Error> {
        use serde::de::Error;
        let Some(key) = map.next_key::<std::borrow::Cow<'de, str>>()? else {
            return Err(A::Error::custom(format!("an empty colour; write {COLOR_FORMS}")));
        };
        let numbers: [Num; 3] = map.next_value()?;
        let colour = match key.as_ref() {
            "hsv" => ColorParam::Hsv(numbers),
            "rgb" => ColorParam::Rgb(numbers),
            other => {
                let other: String = other.chars().take(40).collect();
                return Err(A::Error::custom(format!("a colour has no `{other}`; write {COLOR_FORMS}")));
            }
        };
        if map.next_key::<serde::de::IgnoredAny>()?.is_some() {
            return Err(A::Error::custom(format!("a colour is one of {COLOR_FORMS}, not several")));
        }
        Ok(colour)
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
        assert_eq!(m.color, Some(ColorParam::Hex(Srgb([255, 215, 0]))));
        assert_eq!(m.metallic, None);
        assert_eq!(serde_json::to_string(&m).unwrap(), json);
        assert!(serde_json::from_str::<MaterialParam>(r##"{"colour":"#ffffff"}"##).is_err());
    }

    #[test]
    fn a_colour_may_be_numbers_that_read_parameters() {
        let json = r##"{"color":{"hsv":["paint",0.8,1.0]},"emissive":{"rgb":[0.0,"glow*0.5",1.0]}}"##;
        let m: MaterialParam = serde_json::from_str(json).unwrap();
        assert!(matches!(m.color, Some(ColorParam::Hsv(_))));
        assert_eq!(serde_json::to_string(&m).unwrap(), json);
        let names: Vec<_> = m.nums().map(|(name, _, bound)| (name, bound)).collect();
        assert_eq!(names[0], ("color hue", Bound::Turns));
        assert_eq!(names[1], ("color saturation", Bound::Unit));
        assert_eq!(names[4], ("emissive green", Bound::Unit));
        assert_eq!(names.len(), 6);
        // Pure red from its hue (0 and 1 are the same hue), in linear light.
        let red = ColorParam::Hsv([Num::Const(1.0), Num::Const(1.0), Num::Const(1.0)]);
        assert_eq!(red.linear([1.0, 1.0, 1.0]), [1.0, 0.0, 0.0]);
        // sRGB 0.5 is about 0.214 in linear light.
        let grey = ColorParam::Rgb([Num::Const(0.5), Num::Const(0.5), Num::Const(0.5)]);
        assert!((grey.linear([0.5; 3])[0] - 0.214).abs() < 1e-3);
        for bad in [
            r#"{"color":{}}"#,
            r#"{"color":{"hsl":[0,0,0]}}"#,
            r#"{"color":{"hsv":[0,0]}}"#,
            r#"{"color":{"hsv":[0,0,0],"rgb":[0,0,0]}}"#,
            r#"{"color":3}"#,
        ] {
            assert!(serde_json::from_str::<MaterialParam>(bad).is_err(), "{bad}");
        }
    }
}
