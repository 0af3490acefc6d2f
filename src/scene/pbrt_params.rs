//! pbrt-v4 parameter lists: `"TYPE NAME" VALUE` or `"TYPE NAME" [ VALUE ... ]`, after a
//! directive's positional arguments (<https://pbrt.org/fileformat-v4>, *Parameter lists*).
//! A value is a number, a quoted string, or `true` / `false` (bare or quoted, for `bool`).

use super::pbrt_lexer::{Token, TokenKind};
use super::Source;
use crate::error::HatboxError;
use std::path::Path;

/// The types a pbrt-v4 parameter may declare.
pub const TYPES: [&str; 14] = [
    "integer",
    "float",
    "point2",
    "vector2",
    "point3",
    "vector3",
    "normal3",
    "normal",
    "point",
    "vector",
    "spectrum",
    "rgb",
    "blackbody",
    "string",
];

/// One value of a parameter.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A number.
    Number(f64),
    /// A string (for `string`, `texture`, and named `spectrum` values).
    Str(String),
    /// `true` or `false`.
    Bool(bool),
}

/// One parameter: its declared type, name and values.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// The declared type (`float`, `texture`, `bool` ...).
    pub ty: String,
    /// The name.
    pub name: String,
    /// The values, in order.
    pub values: Vec<Value>,
    /// Where the declaration is.
    pub source: Source,
}

/// A directive's parameter list.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Params {
    /// The parameters, in order.
    pub list: Vec<Param>,
}

impl Params {
    /// The parameter named `name`, if given.
    pub fn get(&self, name: &str) -> Option<&Param> {
        self.list.iter().find(|p| p.name == name)
    }

    /// A `float` parameter's single value; an error when it is given with another type or
    /// not exactly one number. `Ok(None)` when absent.
    pub fn float(&self, name: &str) -> Result<Option<(f64, Source)>, HatboxError> {
        let Some(p) = self.get(name) else {
            return Ok(None);
        };
        match (p.ty.as_str(), p.values.as_slice()) {
            ("float" | "integer", [Value::Number(x)]) => Ok(Some((*x, p.source.clone()))),
            _ => Err(p.source.error(format!(
                "expected \"float {name}\" with one number, got \"{} {name}\" with {} value(s)",
                p.ty,
                p.values.len()
            ))),
        }
    }

    /// Numbers of a parameter of any numeric type, when given.
    pub fn numbers(&self, name: &str) -> Option<(Vec<f64>, Source)> {
        let p = self.get(name)?;
        let v = p
            .values
            .iter()
            .filter_map(|v| match v {
                Value::Number(x) => Some(*x),
                _ => None,
            })
            .collect();
        Some((v, p.source.clone()))
    }

    /// A `string` parameter's single value. `Ok(None)` when absent.
    pub fn string(&self, name: &str) -> Result<Option<(String, Source)>, HatboxError> {
        let Some(p) = self.get(name) else {
            return Ok(None);
        };
        match p.values.as_slice() {
            [Value::Str(s)] => Ok(Some((s.clone(), p.source.clone()))),
            _ => Err(p
                .source
                .error(format!("expected \"string {name}\" with one quoted string"))),
        }
    }

    /// A `bool` parameter's single value. `Ok(None)` when absent.
    pub fn bool(&self, name: &str) -> Result<Option<bool>, HatboxError> {
        let Some(p) = self.get(name) else {
            return Ok(None);
        };
        match p.values.as_slice() {
            [Value::Bool(b)] => Ok(Some(*b)),
            _ => Err(p
                .source
                .error(format!("expected \"bool {name}\" with true or false"))),
        }
    }
}

/// Reads the parameter list starting at `tokens[*i]`, stopping at the next directive (a word
/// that is not `true` / `false`) or the end; `*i` moves past it.
pub fn parse(tokens: &[Token], i: &mut usize, file: &Path) -> Result<Params, HatboxError> {
    let mut params = Params::default();
    while let Some(t) = tokens.get(*i) {
        let decl = match &t.kind {
            TokenKind::Str(s) => s,
            TokenKind::Word(w) if !is_bool_word(w) => break,
            _ => {
                return Err(t.source(file).error(format!(
                    "expected a parameter \"TYPE NAME\" or the next directive, got {}",
                    t.describe()
                )))
            }
        };
        let source = t.source(file);
        let mut words = decl.split_whitespace();
        let (Some(ty), Some(name), None) = (words.next(), words.next(), words.next()) else {
            return Err(source.error(format!(
                "\"{decl}\": expected a parameter declaration \"TYPE NAME\" (e.g. \"float radius\")"
            )));
        };
        if !TYPES.contains(&ty) && ty != "bool" && ty != "texture" {
            return Err(source.error(format!(
                "unknown parameter type '{ty}'{}; valid: {}, bool, texture",
                crate::error::nearest_name(ty, &TYPES)
                    .map(|n| format!(" (did you mean '{n}'?)"))
                    .unwrap_or_default(),
                TYPES.join(", ")
            )));
        }
        *i += 1;
        let values = values(tokens, i, file, &source)?;
        let values = if ty == "bool" {
            values
                .into_iter()
                .map(|v| match v {
                    Value::Str(s) if is_bool_word(&s) => Value::Bool(s == "true"),
                    v => v,
                })
                .collect()
        } else {
            values
        };
        params.list.push(Param {
            ty: ty.to_string(),
            name: name.to_string(),
            values,
            source,
        });
    }
    Ok(params)
}

fn is_bool_word(w: &str) -> bool {
    w == "true" || w == "false"
}

/// One value, or a bracketed list of them.
fn values(
    tokens: &[Token],
    i: &mut usize,
    file: &Path,
    decl: &Source,
) -> Result<Vec<Value>, HatboxError> {
    let one = |t: &Token| match &t.kind {
        TokenKind::Number(x) => Some(Value::Number(*x)),
        TokenKind::Str(s) => Some(Value::Str(s.clone())),
        TokenKind::Word(w) if is_bool_word(w) => Some(Value::Bool(w == "true")),
        _ => None,
    };
    let Some(t) = tokens.get(*i) else {
        return Err(decl.error("this parameter has no value (expected a value or '[')"));
    };
    if t.kind != TokenKind::Open {
        *i += 1;
        return one(t).map(|v| vec![v]).ok_or_else(|| {
            t.source(file)
                .error(format!("expected a value or '[', got {}", t.describe()))
        });
    }
    *i += 1;
    let mut out = Vec::new();
    loop {
        let Some(t) = tokens.get(*i) else {
            return Err(decl.error("the '[' of this parameter is not closed (expected ']')"));
        };
        *i += 1;
        if t.kind == TokenKind::Close {
            return Ok(out);
        }
        match one(t) {
            Some(v) => out.push(v),
            None => {
                return Err(t
                    .source(file)
                    .error(format!("expected a value or ']', got {}", t.describe())))
            }
        }
    }
}
