//! The header of a `.npy` file: the Python dict literal NEP 1 specifies, parsed by recursive
//! descent so that a key inside a string is never taken for a key of the dict.

use crate::error::HatboxError;
use std::path::Path;

/// The dict of a `.npy` header: exactly the keys `descr`, `fortran_order` and `shape`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct NpyHeader {
    pub descr: String,
    pub fortran_order: bool,
    pub shape: Vec<u64>,
}

/// A Python literal, as far as `.npy` headers use them.
#[derive(Clone, Debug, PartialEq)]
enum Py {
    Str(String),
    Bool(bool),
    None,
    Int(u64),
    Tuple(Vec<Py>),
    List(Vec<Py>),
}

impl Py {
    fn describe(&self) -> String {
        match self {
            Py::Str(s) => format!("'{s}'"),
            Py::Bool(b) => if *b { "True" } else { "False" }.to_string(),
            Py::None => "None".to_string(),
            Py::Int(i) => i.to_string(),
            Py::Tuple(v) if v.len() == 1 => format!("({},)", v[0].describe()),
            Py::Tuple(v) => format!(
                "({})",
                v.iter().map(Py::describe).collect::<Vec<_>>().join(", ")
            ),
            Py::List(v) => format!(
                "[{}]",
                v.iter().map(Py::describe).collect::<Vec<_>>().join(", ")
            ),
        }
    }
}

/// Nesting deeper than this is refused (a header is a flat dict with a shape tuple).
const MAX_DEPTH: usize = 16;

/// A recursive-descent parser of the header's dict literal.
struct Parser<'a> {
    s: &'a [u8],
    pos: usize,
    /// File offset of `s[0]`.
    base: u64,
    file: &'a Path,
    /// The key whose value is being parsed, for messages.
    key: Option<String>,
}

impl Parser<'_> {
    fn err(&self, at: usize, msg: impl Into<String>) -> HatboxError {
        let within = match &self.key {
            Some(k) => format!(" (the value of '{k}')"),
            None => String::new(),
        };
        HatboxError::input(
            self.file,
            format!("byte {}", self.base + at as u64),
            format!("in the .npy header{within}: {}", msg.into()),
        )
    }

    fn peek(&self) -> Option<u8> {
        self.s.get(self.pos).copied()
    }

    fn ws(&mut self) {
        while matches!(self.peek(), Some(b' ' | b'\t' | b'\n' | b'\r')) {
            self.pos += 1;
        }
    }

    fn what_is_here(&self) -> String {
        match self.peek() {
            None => "the end of the header".to_string(),
            Some(c) if c.is_ascii_graphic() => format!("'{}'", c as char),
            Some(c) => format!("byte 0x{c:02x}"),
        }
    }

    fn expect(&mut self, c: u8, what: &str) -> Result<(), HatboxError> {
        if self.peek() == Some(c) {
            self.pos += 1;
            Ok(())
        } else {
            Err(self.err(
                self.pos,
                format!("expected {what}, found {}", self.what_is_here()),
            ))
        }
    }

    fn string(&mut self) -> Result<String, HatboxError> {
        let start = self.pos;
        let q = match self.peek() {
            Some(q @ (b'\'' | b'"')) => q,
            _ => {
                return Err(self.err(
                    self.pos,
                    format!("expected a quoted string, found {}", self.what_is_here()),
                ))
            }
        };
        self.pos += 1;
        let mut out = Vec::new();
        loop {
            match self.peek() {
                None | Some(b'\n') => {
                    return Err(self.err(start, "a string that is never closed"));
                }
                Some(c) if c == q => {
                    self.pos += 1;
                    break;
                }
                Some(b'\\') => {
                    let e = self.s.get(self.pos + 1).copied();
                    match e {
                        Some(b'\\') | Some(b'\'') | Some(b'"') => out.push(e.unwrap_or(b'\\')),
                        Some(b'n') => out.push(b'\n'),
                        Some(b't') => out.push(b'\t'),
                        Some(b'r') => out.push(b'\r'),
                        Some(b'0') => out.push(0),
                        Some(c) => out.extend([b'\\', c]),
                        None => return Err(self.err(start, "a string that is never closed")),
                    }
                    self.pos += 2;
                }
                Some(c) => {
                    out.push(c);
                    self.pos += 1;
                }
            }
        }
        Ok(String::from_utf8_lossy(&out).into_owned())
    }

    fn int(&mut self) -> Result<u64, HatboxError> {
        let start = self.pos;
        while matches!(self.peek(), Some(b'0'..=b'9')) {
            self.pos += 1;
        }
        let digits = &self.s[start..self.pos];
        if digits.len() > 1 && digits[0] == b'0' {
            return Err(self.err(start, "an integer with a leading zero"));
        }
        // Python 2 wrote long integers with an L suffix; NumPy still reads them.
        if self.peek() == Some(b'L') {
            self.pos += 1;
        }
        let mut v: u64 = 0;
        for &d in digits {
            v = v
                .checked_mul(10)
                .and_then(|v| v.checked_add((d - b'0') as u64))
                .ok_or_else(|| {
                    self.err(
                        start,
                        format!(
                            "the integer {} does not fit in 64 bits",
                            String::from_utf8_lossy(digits)
                        ),
                    )
                })?;
        }
        Ok(v)
    }

    fn word(&mut self) -> Result<Py, HatboxError> {
        let start = self.pos;
        while matches!(self.peek(), Some(c) if c.is_ascii_alphanumeric() || c == b'_') {
            self.pos += 1;
        }
        match &self.s[start..self.pos] {
            b"True" => Ok(Py::Bool(true)),
            b"False" => Ok(Py::Bool(false)),
            b"None" => Ok(Py::None),
            w => Err(self.err(
                start,
                format!(
                    "'{}' is not a value (expected a string, True, False, an integer or a tuple)",
                    String::from_utf8_lossy(w)
                ),
            )),
        }
    }

    /// A tuple or list body after its opening bracket; `(x)` without a comma is `x`.
    fn sequence(&mut self, close: u8, depth: usize) -> Result<(Vec<Py>, bool), HatboxError> {
        let mut items = Vec::new();
        let mut comma = false;
        loop {
            self.ws();
            if self.peek() == Some(close) {
                self.pos += 1;
                return Ok((items, comma));
            }
            items.push(self.value(depth + 1)?);
            self.ws();
            match self.peek() {
                Some(b',') => {
                    self.pos += 1;
                    comma = true;
                }
                Some(c) if c == close => {}
                _ => {
                    return Err(self.err(
                        self.pos,
                        format!(
                            "expected ',' or '{}', found {}",
                            close as char,
                            self.what_is_here()
                        ),
                    ))
                }
            }
        }
    }

    fn value(&mut self, depth: usize) -> Result<Py, HatboxError> {
        if depth > MAX_DEPTH {
            return Err(self.err(self.pos, "values nested too deeply"));
        }
        self.ws();
        match self.peek() {
            Some(b'\'' | b'"') => Ok(Py::Str(self.string()?)),
            Some(b'0'..=b'9') => Ok(Py::Int(self.int()?)),
            Some(b'-') => Err(self.err(self.pos, "a negative number")),
            Some(b'(') => {
                self.pos += 1;
                let (mut items, comma) = self.sequence(b')', depth)?;
                if items.len() == 1 && !comma {
                    Ok(items.remove(0))
                } else {
                    Ok(Py::Tuple(items))
                }
            }
            Some(b'[') => {
                self.pos += 1;
                Ok(Py::List(self.sequence(b']', depth)?.0))
            }
            Some(c) if c.is_ascii_alphabetic() => self.word(),
            _ => Err(self.err(
                self.pos,
                format!(
                    "expected a value (a string, True, False, an integer or a tuple), found {}",
                    self.what_is_here()
                ),
            )),
        }
    }

    /// The whole header: one dict, then only the padding (spaces and the final newline).
    fn dict(&mut self) -> Result<Vec<(usize, String, Py)>, HatboxError> {
        self.ws();
        self.expect(b'{', "'{' (the header is a Python dict)")?;
        let mut entries = Vec::new();
        loop {
            self.ws();
            if self.peek() == Some(b'}') {
                self.pos += 1;
                break;
            }
            let at = self.pos;
            let key = self.string()?;
            self.ws();
            self.expect(b':', "':' after a key")?;
            self.key = Some(key.clone());
            let v = self.value(1)?;
            self.key = None;
            entries.push((at, key, v));
            self.ws();
            match self.peek() {
                Some(b',') => self.pos += 1,
                Some(b'}') => {}
                _ => {
                    return Err(self.err(
                        self.pos,
                        format!("expected ',' or '}}', found {}", self.what_is_here()),
                    ))
                }
            }
        }
        self.ws();
        if self.pos < self.s.len() {
            return Err(self.err(
                self.pos,
                format!(
                    "{} after the dict; expected only spaces and a newline up to the end of the header",
                    self.what_is_here()
                ),
            ));
        }
        Ok(entries)
    }
}

impl NpyHeader {
    /// Parses the header text `s`, which starts at byte `base` of `file` (for messages):
    /// a dict with exactly the keys `descr` (a string), `fortran_order` (True or False) and
    /// `shape` (a tuple of integers), in any order, single- or double-quoted.
    pub fn parse(s: &[u8], file: &Path, base: u64) -> Result<NpyHeader, HatboxError> {
        let mut p = Parser {
            s,
            pos: 0,
            base,
            file,
            key: None,
        };
        let entries = p.dict()?;
        let mut descr = None;
        let mut fortran = None;
        let mut shape = None;
        for (at, key, v) in entries {
            let slot = match key.as_str() {
                "descr" => &mut descr,
                "fortran_order" => &mut fortran,
                "shape" => &mut shape,
                _ => {
                    return Err(p.err(
                        at,
                        format!(
                            "unknown key '{key}'; expected exactly 'descr', 'fortran_order' and 'shape'"
                        ),
                    ))
                }
            };
            if let Some((first, _)) = slot {
                return Err(p.err(
                    at,
                    format!(
                        "the key '{key}' appears twice (first at byte {})",
                        base + *first as u64
                    ),
                ));
            }
            *slot = Some((at, v));
        }
        let missing = |k: &str| p.err(s.len(), format!("no '{k}' in the header"));
        let (at, d) = descr.ok_or_else(|| missing("descr"))?;
        let descr = match d {
            Py::Str(s) => s,
            Py::List(_) => {
                return Err(p.err(
                    at,
                    format!(
                        "'descr' is a structured dtype {}; expected '<f4', '>f4', '<f8' or '>f8'",
                        d.describe()
                    ),
                ))
            }
            other => {
                return Err(p.err(
                    at,
                    format!("'descr' is {}, expected a string", other.describe()),
                ))
            }
        };
        let (at, f) = fortran.ok_or_else(|| missing("fortran_order"))?;
        let fortran_order = match f {
            Py::Bool(b) => b,
            other => {
                return Err(p.err(
                    at,
                    format!(
                        "'fortran_order' is {}, expected True or False",
                        other.describe()
                    ),
                ))
            }
        };
        let (at, sh) = shape.ok_or_else(|| missing("shape"))?;
        let dims = match &sh {
            Py::Tuple(items) => items
                .iter()
                .map(|i| match i {
                    Py::Int(n) => Some(*n),
                    _ => None,
                })
                .collect::<Option<Vec<u64>>>(),
            _ => None,
        };
        let shape = dims.ok_or_else(|| {
            p.err(
                at,
                format!("'shape' is {}, expected a tuple of integers", sh.describe()),
            )
        })?;
        Ok(NpyHeader {
            descr,
            fortran_order,
            shape,
        })
    }
}

pub(super) fn shape_text(shape: &[u64]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(u64::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}
