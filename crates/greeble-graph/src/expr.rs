//! Numeric parameters: a constant or an arithmetic expression that reads
//! values flowing from upstream values nodes (e.g. `0.2 * h + 0.1`).
//!
//! Expressions are parsed once, on load, by `exmex` (floating-point
//! arithmetic with the usual functions: `sin`, `sqrt`, `min`, `abs`, `PI`, ...),
//! so a typo is reported with the node it is in, not at evaluation time.

use std::fmt;
use std::sync::Arc;

use exmex::prelude::*;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// A parsed expression together with the text the artist wrote.
#[derive(Clone)]
pub struct Expr {
    text: String,
    /// Shared and boxed: a parsed expression is several kilobytes inline.
    parsed: Arc<FlatEx<f64>>,
}

impl Expr {
    /// Parses `text`; the error says what is wrong with it.
    pub fn parse(text: &str) -> Result<Expr, String> {
        let trimmed = text.trim();
        if trimmed.is_empty() {
            return Err("the expression is empty".into());
        }
        let parsed = exmex::parse::<f64>(trimmed).map_err(|e| format!("cannot read expression `{trimmed}`: {e}"))?;
        Ok(Expr { text: trimmed.to_owned(), parsed: Arc::new(parsed) })
    }

    /// The text as written (trimmed).
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The names of the values it reads, sorted.
    pub fn variables(&self) -> &[String] {
        self.parsed.var_names()
    }

    /// Evaluates with `lookup` giving each variable's value (`None`: unbound).
    pub fn eval(&self, lookup: impl Fn(&str) -> Option<f64>) -> Result<f64, String> {
        let mut values = Vec::with_capacity(self.variables().len());
        for name in self.variables() {
            values.push(
                lookup(name).ok_or_else(|| format!("`{}` reads `{name}`, but no such value flows here", self.text))?,
            );
        }
        self.parsed.eval(&values).map_err(|e| format!("cannot evaluate `{}`: {e}", self.text))
    }
}

impl PartialEq for Expr {
    fn eq(&self, other: &Self) -> bool {
        self.text == other.text
    }
}

impl fmt::Debug for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Expr({:?})", self.text)
    }
}

/// A number parameter: a constant, or an expression over upstream values.
#[derive(Clone, Debug, PartialEq)]
pub enum Num {
    Const(f64),
    Expr(Expr),
}

impl Num {
    /// The names this parameter reads (none for a constant).
    pub fn variables(&self) -> &[String] {
        match self {
            Num::Const(_) => &[],
            Num::Expr(e) => e.variables(),
        }
    }

    /// The constant, if this is one.
    pub fn as_const(&self) -> Option<f64> {
        match self {
            Num::Const(v) => Some(*v),
            Num::Expr(_) => None,
        }
    }

    /// This parameter with every read of the variable `name` replaced by
    /// `replacement` (an expression's text, put in parentheses). A parameter
    /// that was only `name` becomes the replacement itself (a constant stays a
    /// constant).
    pub fn substitute(&self, name: &str, replacement: &Num) -> Result<Num, String> {
        let Num::Expr(e) = self else { return Ok(self.clone()) };
        if !e.variables().iter().any(|v| v == name) {
            return Ok(self.clone());
        }
        if e.text() == name {
            return Ok(replacement.clone());
        }
        // Parentheses only where precedence could change the meaning.
        let with = match replacement {
            Num::Const(v) if *v >= 0.0 => format!("{v}"),
            Num::Const(v) => format!("({v})"),
            Num::Expr(r) if crate::validate::is_identifier(r.text()) => r.text().to_owned(),
            Num::Expr(r) => format!("({})", r.text()),
        };
        Expr::parse(&replace_identifier(e.text(), name, &with)).map(Num::Expr)
    }

    /// The value, with `lookup` resolving variables.
    pub fn eval(&self, lookup: impl Fn(&str) -> Option<f64>) -> Result<f64, String> {
        match self {
            Num::Const(v) => Ok(*v),
            Num::Expr(e) => e.eval(lookup),
        }
    }
}

impl From<f64> for Num {
    fn from(v: f64) -> Num {
        Num::Const(v)
    }
}

impl Serialize for Num {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Num::Const(v) => s.serialize_f64(*v),
            Num::Expr(e) => s.serialize_str(&e.text),
        }
    }
}

impl<'de> Deserialize<'de> for Num {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Num, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Raw {
            Number(f64),
            Text(String),
        }
        match Raw::deserialize(d).map_err(|_| serde::de::Error::custom("expected a number or an expression string"))? {
            Raw::Number(v) => Ok(Num::Const(v)),
            Raw::Text(text) => Expr::parse(&text).map(Num::Expr).map_err(serde::de::Error::custom),
        }
    }
}

/// A three-component parameter: one number for all axes, or three.
#[derive(Clone, Debug, PartialEq)]
pub enum Vec3Param {
    Uniform(Num),
    PerAxis([Num; 3]),
}

impl Vec3Param {
    pub fn splat(v: f64) -> Vec3Param {
        Vec3Param::Uniform(Num::Const(v))
    }
    pub fn new(x: f64, y: f64, z: f64) -> Vec3Param {
        Vec3Param::PerAxis([Num::Const(x), Num::Const(y), Num::Const(z)])
    }

    /// The components, in x, y, z order (the uniform one three times).
    pub fn components(&self) -> [&Num; 3] {
        match self {
            Vec3Param::Uniform(n) => [n, n, n],
            Vec3Param::PerAxis([x, y, z]) => [x, y, z],
        }
    }
}

impl Serialize for Vec3Param {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Vec3Param::Uniform(n) => n.serialize(s),
            Vec3Param::PerAxis(v) => v.serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for Vec3Param {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Vec3Param, D::Error> {
        let value = serde_json::Value::deserialize(d)?;
        if value.is_array() {
            let parts: [Num; 3] = serde_json::from_value(value)
                .map_err(|e| serde::de::Error::custom(format!("expected three numbers or expressions: {e}")))?;
            Ok(Vec3Param::PerAxis(parts))
        } else {
            Num::deserialize(value).map(Vec3Param::Uniform).map_err(serde::de::Error::custom)
        }
    }
}

/// `text` with each whole identifier `name` replaced by `with` (a name inside
/// a longer identifier, `h` in `height`, is left alone).
pub fn replace_identifier(text: &str, name: &str, with: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(start) = rest.find(|c: char| c.is_ascii_alphabetic() || c == '_') {
        out.push_str(&rest[..start]);
        let word_len =
            rest[start..].find(|c: char| !(c.is_ascii_alphanumeric() || c == '_')).unwrap_or(rest.len() - start);
        let word = &rest[start..start + word_len];
        // A digit run before it makes it part of a number (`1e5`): keep as is.
        let in_number = out.chars().last().is_some_and(|c| c.is_ascii_digit() || c == '.');
        out.push_str(if word == name && !in_number { with } else { word });
        rest = &rest[start + word_len..];
    }
    out.push_str(rest);
    out
}
