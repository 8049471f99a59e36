//! Numeric parameters: a constant or an arithmetic expression that reads
//! values flowing from upstream values nodes (e.g. `0.2 * h + 0.1`).
//!
//! Expressions are parsed once, on load, into a postfix program that
//! evaluates with a small value stack (no recursion at evaluation, so a long
//! sum cannot overflow anything). Parsing is linear in the text and bounded:
//! at most [`MAX_EXPRESSION_CHARS`] characters and [`MAX_NESTING`] levels of
//! parentheses, functions and signs. Errors say what is wrong in Greeble's
//! words and where.
//!
//! The grammar keeps the meaning documents had when they were read by the
//! `exmex` crate (format versions 1 and 2): a leading sign or a one-argument
//! function applies before `^` (`-2^2` is 4, as in spreadsheets; `sin x^2`
//! is `(sin x)^2`), and `^` groups from the left (`2^3^2` is 64).
//!
//! ```text
//! sum     = product (("+" | "-") product)*
//! product = power (("*" | "/") power)*
//! power   = unary ("^" unary)*
//! unary   = ("-" | "+" | FUNCTION) unary | primary
//! primary = NUMBER | CONSTANT | NAME | "(" sum ")" | PAIR_FUNCTION "(" sum "," sum ")"
//! ```

use std::fmt;
use std::sync::Arc;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// Longer expressions are refused (a parameter is a formula, not a program).
pub const MAX_EXPRESSION_CHARS: usize = 1024;
/// Parentheses, functions and signs nest at most this deep.
pub const MAX_NESTING: usize = 64;

/// Why an expression cannot be read or evaluated.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ExprError {
    #[error("the expression is empty")]
    Empty,
    #[error("the expression is {len} characters long; at most {max} are allowed")]
    TooLong { len: usize, max: usize },
    #[error("`{text}` nests parentheses, functions and signs more than {max} deep")]
    TooDeep { text: String, max: usize },
    #[error("cannot read the expression `{text}`: {reason} (at character {at})")]
    Syntax { text: String, at: usize, reason: SyntaxReason },
    #[error("`{text}` reads `{name}`, but no such value flows here")]
    Unbound { text: String, name: String },
}

/// What is wrong with an expression's text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SyntaxReason {
    /// The text stops where an operand should follow (`0.2 *`).
    EndsEarly { after: String },
    /// A character or word that has no place there.
    Unexpected { found: String },
    /// Two operands with no operator between them (`2 3`, `2(3)`).
    MissingOperator { found: String },
    /// `foo(…)` where `foo` is no function.
    UnknownFunction { name: String },
    /// `min`, `max` and `atan2` take two numbers.
    NeedsTwoArguments { name: String },
    /// A `(` without its `)`.
    Unclosed,
    /// A number that does not read (`1e`).
    BadNumber { text: String },
}

impl fmt::Display for SyntaxReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SyntaxReason::EndsEarly { after } => {
                write!(f, "it ends after `{after}`, where a number or a name should follow")
            }
            SyntaxReason::Unexpected { found } => write!(f, "`{found}` has no place there"),
            SyntaxReason::MissingOperator { found } => {
                write!(f, "`{found}` follows a value with no operator between them (write `*` to multiply)")
            }
            SyntaxReason::UnknownFunction { name } => {
                write!(f, "`{name}` is not a function (see docs/format.md for the functions)")
            }
            SyntaxReason::NeedsTwoArguments { name } => write!(f, "`{name}` takes two numbers: `{name}(a, b)`"),
            SyntaxReason::Unclosed => f.write_str("a `(` is never closed"),
            SyntaxReason::BadNumber { text } => write!(f, "`{text}` is not a number"),
        }
    }
}

/// A function of one number.
type Function = fn(f64) -> f64;
/// A function of two numbers.
type PairFunction = fn(f64, f64) -> f64;

/// One-argument functions, by name.
const FUNCTIONS: [(&str, Function); 26] = [
    ("abs", f64::abs),
    ("signum", f64::signum),
    ("sin", f64::sin),
    ("cos", f64::cos),
    ("tan", f64::tan),
    ("asin", f64::asin),
    ("acos", f64::acos),
    ("atan", f64::atan),
    ("sinh", f64::sinh),
    ("cosh", f64::cosh),
    ("tanh", f64::tanh),
    ("asinh", f64::asinh),
    ("acosh", f64::acosh),
    ("atanh", f64::atanh),
    ("floor", f64::floor),
    ("round", f64::round),
    ("ceil", f64::ceil),
    ("trunc", f64::trunc),
    ("fract", f64::fract),
    ("exp", f64::exp),
    ("sqrt", f64::sqrt),
    ("cbrt", f64::cbrt),
    ("ln", f64::ln),
    ("log", f64::ln),
    ("log2", f64::log2),
    ("log10", f64::log10),
];

/// Two-argument functions, written `name(a, b)`.
const PAIR_FUNCTIONS: [(&str, PairFunction); 3] = [("min", f64::min), ("max", f64::max), ("atan2", f64::atan2)];

/// Named constants.
const CONSTANTS: [(&str, f64); 6] = [
    ("PI", std::f64::consts::PI),
    ("π", std::f64::consts::PI),
    ("TAU", std::f64::consts::TAU),
    ("τ", std::f64::consts::TAU),
    ("E", std::f64::consts::E),
    ("e", std::f64::consts::E),
];

/// Whether `name` is a function or a constant, which no value may be named.
pub fn is_reserved(name: &str) -> bool {
    FUNCTIONS.iter().any(|(n, _)| *n == name)
        || PAIR_FUNCTIONS.iter().any(|(n, _)| *n == name)
        || CONSTANTS.iter().any(|(n, _)| *n == name)
}

/// One step of the postfix program.
#[derive(Clone, Copy, Debug)]
enum Op {
    Number(f64),
    /// Index into [`Expr::variables`].
    Variable(u32),
    Negate,
    Function(fn(f64) -> f64),
    Pair(fn(f64, f64) -> f64),
    Add,
    Subtract,
    Multiply,
    Divide,
    Power,
}

#[derive(Debug)]
struct Program {
    ops: Vec<Op>,
    variables: Vec<String>,
    /// The deepest the value stack gets.
    stack: usize,
}

/// A parsed expression together with the text the artist wrote.
#[derive(Clone)]
pub struct Expr {
    text: String,
    /// Shared: documents are cloned for undo and for the evaluation worker.
    program: Arc<Program>,
}

impl Expr {
    /// Parses `text`; the error says what is wrong with it.
    pub fn parse(text: &str) -> Result<Expr, ExprError> {
        let trimmed = text.trim();
        if trimmed.is_empty() {
            return Err(ExprError::Empty);
        }
        let len = trimmed.chars().count();
        if len > MAX_EXPRESSION_CHARS {
            return Err(ExprError::TooLong { len, max: MAX_EXPRESSION_CHARS });
        }
        let tokens = tokenize(trimmed)?;
        let mut parser =
            Parser { text: trimmed, tokens: &tokens, at: 0, ops: Vec::new(), variables: Vec::new(), depth: 0 };
        parser.sum()?;
        if let Some(token) = parser.peek() {
            let reason = match token.kind {
                TokenKind::Close => SyntaxReason::Unexpected { found: ")".into() },
                TokenKind::Comma => SyntaxReason::Unexpected { found: ",".into() },
                _ => SyntaxReason::MissingOperator { found: token.text(trimmed).to_owned() },
            };
            return Err(parser.error_at(token.start, reason));
        }
        let Parser { ops, mut variables, .. } = parser;
        // Variables are numbered in order of appearance while parsing; sort
        // them (as `variables` promises) and renumber the program.
        let mut order: Vec<usize> = (0..variables.len()).collect();
        order.sort_by(|&a, &b| variables[a].cmp(&variables[b]));
        let mut renumber = vec![0u32; variables.len()];
        for (new, &old) in order.iter().enumerate() {
            renumber[old] = new as u32;
        }
        let ops: Vec<Op> = ops
            .into_iter()
            .map(|op| match op {
                Op::Variable(i) => Op::Variable(renumber[i as usize]),
                other => other,
            })
            .collect();
        variables.sort();
        let stack = stack_depth(&ops);
        Ok(Expr { text: trimmed.to_owned(), program: Arc::new(Program { ops, variables, stack }) })
    }

    /// The text as written (trimmed).
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The names of the values it reads, sorted, each once.
    pub fn variables(&self) -> &[String] {
        &self.program.variables
    }

    /// Evaluates with `lookup` giving each variable's value (`None`: unbound).
    /// The result may be infinite or NaN (`1 / 0`); callers say which
    /// parameter it was when they refuse it.
    pub fn eval(&self, lookup: impl Fn(&str) -> Option<f64>) -> Result<f64, ExprError> {
        let program = &self.program;
        let mut values = Vec::with_capacity(program.variables.len());
        for name in &program.variables {
            let value =
                lookup(name).ok_or_else(|| ExprError::Unbound { text: self.text.clone(), name: name.clone() })?;
            values.push(value);
        }
        let mut stack: Vec<f64> = Vec::with_capacity(program.stack);
        for op in &program.ops {
            // The parser emits a well-formed postfix program: every operator
            // finds its operands (checked by `stack_depth`).
            let value = match *op {
                Op::Number(v) => v,
                Op::Variable(i) => values[i as usize],
                Op::Negate => -pop(&mut stack),
                Op::Function(f) => f(pop(&mut stack)),
                Op::Pair(f) => {
                    let b = pop(&mut stack);
                    f(pop(&mut stack), b)
                }
                Op::Add | Op::Subtract | Op::Multiply | Op::Divide | Op::Power => {
                    let b = pop(&mut stack);
                    let a = pop(&mut stack);
                    match op {
                        Op::Add => a + b,
                        Op::Subtract => a - b,
                        Op::Multiply => a * b,
                        Op::Divide => a / b,
                        _ => a.powf(b),
                    }
                }
            };
            stack.push(value);
        }
        Ok(pop(&mut stack))
    }
}

/// The top of a well-formed program's stack (`NaN` guards the impossible).
fn pop(stack: &mut Vec<f64>) -> f64 {
    stack.pop().unwrap_or(f64::NAN)
}

/// The deepest stack a postfix program needs.
fn stack_depth(ops: &[Op]) -> usize {
    let (mut depth, mut deepest) = (0usize, 0usize);
    for op in ops {
        match op {
            Op::Number(_) | Op::Variable(_) => depth += 1,
            Op::Negate | Op::Function(_) => {}
            _ => depth = depth.saturating_sub(1),
        }
        deepest = deepest.max(depth);
    }
    deepest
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

#[derive(Clone, Copy, Debug, PartialEq)]
enum TokenKind {
    Number(f64),
    Name,
    Plus,
    Minus,
    Star,
    Slash,
    Caret,
    Open,
    Close,
    Comma,
}

#[derive(Clone, Copy, Debug)]
struct Token {
    kind: TokenKind,
    /// Byte range in the text.
    start: usize,
    end: usize,
}

impl Token {
    fn text(self, source: &str) -> &str {
        &source[self.start..self.end]
    }
}

fn is_name_start(c: char) -> bool {
    c.is_ascii_alphabetic() || c == '_' || c == 'π' || c == 'τ'
}

fn is_name_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

/// Splits an expression into tokens (numbers with optional exponents, names, operators).
fn tokenize(text: &str) -> Result<Vec<Token>, ExprError> {
    let bytes = text.as_bytes();
    let mut tokens = Vec::new();
    let mut chars = text.char_indices().peekable();
    while let Some((start, c)) = chars.next() {
        let single = |kind| Token { kind, start, end: start + c.len_utf8() };
        let token = match c {
            c if c.is_whitespace() => continue,
            '+' => single(TokenKind::Plus),
            '-' => single(TokenKind::Minus),
            '*' => single(TokenKind::Star),
            '/' => single(TokenKind::Slash),
            '^' => single(TokenKind::Caret),
            '(' => single(TokenKind::Open),
            ')' => single(TokenKind::Close),
            ',' => single(TokenKind::Comma),
            '0'..='9' | '.' => {
                let mut end = start + 1;
                while end < bytes.len() && (bytes[end].is_ascii_digit() || bytes[end] == b'.') {
                    end += 1;
                }
                // An exponent only where digits follow: `2e3`, `1.5E-2`; `2e` stays a number and a name.
                if end < bytes.len() && matches!(bytes[end], b'e' | b'E') {
                    let mut k = end + 1;
                    if k < bytes.len() && matches!(bytes[k], b'+' | b'-') {
                        k += 1;
                    }
                    if k < bytes.len() && bytes[k].is_ascii_digit() {
                        while k < bytes.len() && bytes[k].is_ascii_digit() {
                            k += 1;
                        }
                        end = k;
                    }
                }
                while chars.peek().is_some_and(|(i, _)| *i < end) {
                    chars.next();
                }
                let literal = &text[start..end];
                let value =
                    literal.parse::<f64>().ok().filter(|_| literal != ".").ok_or_else(|| ExprError::Syntax {
                        text: text.to_owned(),
                        at: char_index(text, start),
                        reason: SyntaxReason::BadNumber { text: literal.to_owned() },
                    })?;
                Token { kind: TokenKind::Number(value), start, end }
            }
            c if is_name_start(c) => {
                let mut end = start + c.len_utf8();
                // π and τ are names of their own; ASCII names run on.
                if c.is_ascii() {
                    while let Some(&(i, next)) = chars.peek() {
                        if !is_name_char(next) {
                            break;
                        }
                        chars.next();
                        end = i + next.len_utf8();
                    }
                }
                Token { kind: TokenKind::Name, start, end }
            }
            other => {
                return Err(ExprError::Syntax {
                    text: text.to_owned(),
                    at: char_index(text, start),
                    reason: SyntaxReason::Unexpected { found: other.to_string() },
                });
            }
        };
        tokens.push(token);
    }
    Ok(tokens)
}

/// The character (not byte) position of a byte offset, for messages.
fn char_index(text: &str, byte: usize) -> usize {
    text[..byte.min(text.len())].chars().count() + 1
}

struct Parser<'t> {
    text: &'t str,
    tokens: &'t [Token],
    at: usize,
    ops: Vec<Op>,
    variables: Vec<String>,
    /// Parentheses, functions and signs entered and not yet left.
    depth: usize,
}

impl Parser<'_> {
    fn peek(&self) -> Option<Token> {
        self.tokens.get(self.at).copied()
    }

    fn error_at(&self, byte: usize, reason: SyntaxReason) -> ExprError {
        ExprError::Syntax { text: self.text.to_owned(), at: char_index(self.text, byte), reason }
    }

    /// The error for a missing operand after the last token read.
    fn ends_early(&self) -> ExprError {
        let last = self.at.checked_sub(1).and_then(|i| self.tokens.get(i));
        let (after, at) = last.map_or((String::new(), self.text.len()), |t| (t.text(self.text).to_owned(), t.end));
        self.error_at(at, SyntaxReason::EndsEarly { after })
    }

    fn enter(&mut self) -> Result<(), ExprError> {
        self.depth += 1;
        if self.depth > MAX_NESTING {
            return Err(ExprError::TooDeep { text: self.text.to_owned(), max: MAX_NESTING });
        }
        Ok(())
    }

    fn sum(&mut self) -> Result<(), ExprError> {
        self.product()?;
        while let Some(op) = self.peek().and_then(|t| match t.kind {
            TokenKind::Plus => Some(Op::Add),
            TokenKind::Minus => Some(Op::Subtract),
            _ => None,
        }) {
            self.at += 1;
            self.product()?;
            self.ops.push(op);
        }
        Ok(())
    }

    fn product(&mut self) -> Result<(), ExprError> {
        self.power()?;
        while let Some(op) = self.peek().and_then(|t| match t.kind {
            TokenKind::Star => Some(Op::Multiply),
            TokenKind::Slash => Some(Op::Divide),
            _ => None,
        }) {
            self.at += 1;
            self.power()?;
            self.ops.push(op);
        }
        Ok(())
    }

    fn power(&mut self) -> Result<(), ExprError> {
        self.unary()?;
        while self.peek().is_some_and(|t| t.kind == TokenKind::Caret) {
            self.at += 1;
            self.unary()?;
            self.ops.push(Op::Power);
        }
        Ok(())
    }

    fn unary(&mut self) -> Result<(), ExprError> {
        let Some(token) = self.peek() else { return Err(self.ends_early()) };
        let function = match token.kind {
            TokenKind::Minus => Some(None),
            TokenKind::Plus => Some(Some(None)),
            TokenKind::Name => FUNCTIONS.iter().find(|(n, _)| *n == token.text(self.text)).map(|(_, f)| Some(Some(*f))),
            _ => None,
        };
        let Some(function) = function else { return self.primary() };
        self.at += 1;
        self.enter()?;
        self.unary()?;
        self.depth -= 1;
        match function {
            None => self.ops.push(Op::Negate),
            Some(Some(f)) => self.ops.push(Op::Function(f)),
            Some(None) => {} // a leading `+` changes nothing
        }
        Ok(())
    }

    fn primary(&mut self) -> Result<(), ExprError> {
        let Some(token) = self.peek() else { return Err(self.ends_early()) };
        self.at += 1;
        match token.kind {
            TokenKind::Number(v) => self.ops.push(Op::Number(v)),
            TokenKind::Open => {
                self.enter()?;
                self.sum()?;
                self.depth -= 1;
                self.close(token)?;
            }
            TokenKind::Name => {
                let name = token.text(self.text);
                if let Some((_, value)) = CONSTANTS.iter().find(|(n, _)| *n == name) {
                    self.ops.push(Op::Number(*value));
                } else if let Some((_, f)) = PAIR_FUNCTIONS.iter().find(|(n, _)| *n == name) {
                    self.pair(name, *f)?;
                } else if self.peek().is_some_and(|t| t.kind == TokenKind::Open) {
                    return Err(self.error_at(token.start, SyntaxReason::UnknownFunction { name: name.to_owned() }));
                } else {
                    let index = match self.variables.iter().position(|v| v == name) {
                        Some(i) => i,
                        None => {
                            self.variables.push(name.to_owned());
                            self.variables.len() - 1
                        }
                    };
                    self.ops.push(Op::Variable(index as u32));
                }
            }
            _ => {
                self.at -= 1;
                let reason = SyntaxReason::Unexpected { found: token.text(self.text).to_owned() };
                return Err(self.error_at(token.start, reason));
            }
        }
        Ok(())
    }

    /// `min(a, b)`, `max(a, b)`, `atan2(y, x)`.
    fn pair(&mut self, name: &str, f: fn(f64, f64) -> f64) -> Result<(), ExprError> {
        let needs_two = |p: &Self| {
            let at = p.peek().map_or(p.text.len(), |t| t.start);
            p.error_at(at, SyntaxReason::NeedsTwoArguments { name: name.to_owned() })
        };
        let Some(open) = self.peek().filter(|t| t.kind == TokenKind::Open) else { return Err(needs_two(self)) };
        self.at += 1;
        self.enter()?;
        self.sum()?;
        if !self.peek().is_some_and(|t| t.kind == TokenKind::Comma) {
            return Err(needs_two(self));
        }
        self.at += 1;
        self.sum()?;
        self.depth -= 1;
        self.close(open)?;
        self.ops.push(Op::Pair(f));
        Ok(())
    }

    fn close(&mut self, open: Token) -> Result<(), ExprError> {
        match self.peek() {
            Some(t) if t.kind == TokenKind::Close => {
                self.at += 1;
                Ok(())
            }
            Some(t) if t.kind == TokenKind::Comma => {
                Err(self.error_at(t.start, SyntaxReason::Unexpected { found: ",".into() }))
            }
            Some(t) => {
                Err(self.error_at(t.start, SyntaxReason::MissingOperator { found: t.text(self.text).to_owned() }))
            }
            None => Err(self.error_at(open.start, SyntaxReason::Unclosed)),
        }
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

    /// Whether this is the constant 0 (fields that default to 0 are then not written).
    pub fn is_zero(&self) -> bool {
        self.as_const() == Some(0.0)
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
    pub fn substitute(&self, name: &str, replacement: &Num) -> Result<Num, ExprError> {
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
    pub fn eval(&self, lookup: impl Fn(&str) -> Option<f64>) -> Result<f64, ExprError> {
        match self {
            Num::Const(v) => Ok(*v),
            Num::Expr(e) => e.eval(lookup),
        }
    }
}

/// For people (the node editor's labels): a constant to four significant
/// digits ("0.08333", "6"), an expression as written.
impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Num::Const(v) if v.fract() == 0.0 && v.abs() < 1e15 => write!(f, "{v:.0}"),
            Num::Const(v) => {
                // Four significant digits, without trailing zeros.
                let decimals = (3 - v.abs().log10().floor() as i32).clamp(0, 12) as usize;
                let text = format!("{v:.decimals$}");
                let text = if text.contains('.') { text.trim_end_matches('0').trim_end_matches('.') } else { &text };
                f.write_str(text)
            }
            Num::Expr(e) => f.write_str(e.text()),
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

/// For people: one number, or the three as `x × y × z`.
impl fmt::Display for Vec3Param {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Vec3Param::Uniform(n) => write!(f, "{n}"),
            Vec3Param::PerAxis([x, y, z]) if x == y && y == z => write!(f, "{x}"),
            Vec3Param::PerAxis([x, y, z]) => write!(f, "{x} × {y} × {z}"),
        }
    }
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

/// `text` with each whole name `name` replaced by `with`: a name inside a
/// longer one (`h` in `height`), or the exponent of a number (`2e1`), is
/// left alone. Text that does not tokenize is returned unchanged.
pub fn replace_identifier(text: &str, name: &str, with: &str) -> String {
    let Ok(tokens) = tokenize(text) else { return text.to_owned() };
    let mut out = String::with_capacity(text.len());
    let mut copied = 0;
    for token in tokens.iter().filter(|t| t.kind == TokenKind::Name && t.text(text) == name) {
        out.push_str(&text[copied..token.start]);
        out.push_str(with);
        copied = token.end;
    }
    out.push_str(&text[copied..]);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn value(text: &str) -> f64 {
        Expr::parse(text).unwrap_or_else(|e| panic!("{text}: {e}")).eval(|_| Some(2.0)).unwrap()
    }

    #[test]
    fn numbers_read_shortly_for_people() {
        let shown = |v: f64| Num::Const(v).to_string();
        assert_eq!(
            [shown(6.0), shown(-2.0), shown(0.5), shown(1.0 / 12.0), shown(0.08333333432674408), shown(123.456)],
            ["6", "-2", "0.5", "0.08333", "0.08333", "123.5"]
        );
        assert_eq!(Num::Expr(Expr::parse("h * 2").unwrap()).to_string(), "h * 2");
        assert_eq!(Vec3Param::new(0.5, 0.5, 0.5).to_string(), "0.5");
        assert_eq!(Vec3Param::new(1.0, 0.25, 2.0).to_string(), "1 × 0.25 × 2");
    }

    /// The values documents had under `exmex` (format versions 1 and 2), so
    /// that no saved expression changes its meaning.
    #[test]
    fn the_meaning_of_saved_expressions_is_kept() {
        let cases: [(&str, f64); 25] = [
            ("-2^2", 4.0),
            ("2^3^2", 64.0),
            ("2*-3", -6.0),
            ("-x", -2.0),
            ("2^-1", 0.5),
            ("sin 1", 1f64.sin()),
            ("sin(1)", 1f64.sin()),
            ("min(1,2)", 1.0),
            ("atan2(1, 2)", 1f64.atan2(2.0)),
            ("2 + + 3", 5.0),
            ("--2", 2.0),
            ("3 - -2", 5.0),
            ("-(2)^2", 4.0),
            ("abs -3", 3.0),
            ("signum(-2)", -1.0),
            ("x^2^y", 16.0),
            ("-x^2", 4.0),
            ("sin(x)^2", 2f64.sin().powi(2)),
            ("PI", std::f64::consts::PI),
            ("π * 2", std::f64::consts::TAU),
            ("τ", std::f64::consts::TAU),
            ("E*2", std::f64::consts::E * 2.0),
            ("log(8)", 8f64.ln()),
            (".5 + 5.", 5.5),
            ("0.2 * h + 0.1", 0.5),
        ];
        for (text, expected) in cases {
            assert_eq!(value(text), expected, "{text}");
        }
        assert_eq!(value("10 - 4 - 3"), 3.0, "left to right");
        assert_eq!(value("8 / 4 / 2"), 1.0);
        assert_eq!(value("1 + 2 * 3 ^ 2"), 19.0);
        assert!(value("1/0").is_infinite());
        assert!(value("sqrt(-1)").is_nan());
    }

    #[test]
    fn scientific_notation_is_a_number() {
        assert_eq!(value("1e3"), 1000.0);
        assert_eq!(value("1.5E-2"), 0.015);
        assert_eq!(value("2e+1 * x"), 40.0);
        assert_eq!(value("1e38 * 1e38"), 1e38 * 1e38);
        // `2e` is two and a name: an error in Greeble's words.
        let error = Expr::parse("2e").unwrap_err().to_string();
        assert!(error.contains("follows a value with no operator"), "{error}");
    }

    #[test]
    fn errors_say_what_and_where() {
        let message = |text: &str| Expr::parse(text).unwrap_err().to_string();
        assert_eq!(
            message("0.2 *"),
            "cannot read the expression `0.2 *`: it ends after `*`, where a number or a name should follow (at character 6)"
        );
        assert_eq!(message(""), "the expression is empty");
        assert!(message("5 % 2").contains("`%` has no place there"));
        assert!(message("2(3)").contains("no operator"));
        assert!(message("(1 + 2").contains("never closed"));
        assert!(message("min(1)").contains("takes two numbers"));
        assert!(message("foo(1)").contains("`foo` is not a function"));
        assert!(message("1 + )").contains("`)` has no place there"));
        assert!(message("1, 2").contains("`,` has no place there"));
        assert!(matches!(Expr::parse(&"1+".repeat(600)), Err(ExprError::TooLong { .. })));
        assert!(matches!(
            Expr::parse(&format!("{}1{}", "(".repeat(70), ")".repeat(70))),
            Err(ExprError::TooDeep { .. })
        ));
        assert!(matches!(Expr::parse(&"-".repeat(100)), Err(ExprError::TooDeep { .. })));
    }

    #[test]
    fn variables_are_sorted_and_unique() {
        let e = Expr::parse("b * a + b - c").unwrap();
        assert_eq!(e.variables(), ["a", "b", "c"]);
        let lookup = |n: &str| match n {
            "a" => Some(1.0),
            "b" => Some(10.0),
            "c" => Some(100.0),
            _ => None,
        };
        assert_eq!(e.eval(lookup).unwrap(), 10.0 * 1.0 + 10.0 - 100.0);
        assert_eq!(
            Expr::parse("h").unwrap().eval(|_| None),
            Err(ExprError::Unbound { text: "h".into(), name: "h".into() })
        );
    }

    #[test]
    fn a_long_sum_evaluates_without_recursion() {
        let text = vec!["1"; 500].join("+");
        assert_eq!(value(&text), 500.0);
    }
}
