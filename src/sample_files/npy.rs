//! NumPy `.npy` files (NumPy NEP 1, "A simple file format for NumPy arrays"): the header is
//! parsed as the Python dict literal it is, and the data must be exactly what its shape
//! declares: a short file is refused at the byte where it ends, and trailing bytes are
//! refused with their count and offset.

use super::raw::{trailing_error, FortranFileReader, FortranMemReader, RawReader};
use super::{read_full, Source, StoredPrecision, MAX_STREAM_FORTRAN_BYTES};
use crate::checks::uniformity::DirectionReader;
use crate::error::HatboxError;
use std::io::{BufReader, Read};
use std::path::{Path, PathBuf};

/// The longest `.npy` header accepted (64 KiB), checked before it is read. NumPy writes
/// headers of a few hundred bytes (at most a few KiB for structured dtypes with many
/// fields); a longer one is a corrupt length field.
pub const NPY_MAX_HEADER_LEN: usize = 1 << 16;

/// The dict of a `.npy` header: exactly the keys `descr`, `fortran_order` and `shape`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NpyHeader {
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

fn shape_text(shape: &[u64]) -> String {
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

/// Reads the magic string, version, header length and header; returns the header and the
/// offset of the data. At most [`NPY_MAX_HEADER_LEN`] bytes are allocated.
fn read_header(
    source: &mut dyn Read,
    name: &Path,
    file_len: Option<u64>,
) -> Result<(NpyHeader, u64), HatboxError> {
    let err = |place: String, msg: String| HatboxError::input(name, place, msg);
    let io = |e| HatboxError::Io {
        file: name.to_path_buf(),
        error: e,
    };
    let mut magic = [0u8; 8];
    let got = read_full(source, &mut magic).map_err(io)?;
    if got == 0 {
        return Err(err(
            "byte 0".into(),
            "no directions: the file is empty".into(),
        ));
    }
    if got < 8 || &magic[..6] != b"\x93NUMPY" {
        return Err(err(
            "byte 0".into(),
            "not a .npy file (expected the magic string \\x93NUMPY and a version)".into(),
        ));
    }
    if magic[7] != 0 {
        return Err(err(
            "byte 6".into(),
            format!(
                "unsupported .npy version {}.{} (expected 1.0, 2.0 or 3.0)",
                magic[6], magic[7]
            ),
        ));
    }
    let (len_bytes, header_start) = match magic[6] {
        1 => (2usize, 10u64),
        2 | 3 => (4usize, 12u64),
        v => {
            return Err(err(
                "byte 6".into(),
                format!("unsupported .npy version {v} (expected 1, 2 or 3)"),
            ))
        }
    };
    let mut lb = [0u8; 4];
    let got = read_full(source, &mut lb[..len_bytes]).map_err(io)?;
    if got < len_bytes {
        return Err(err(
            format!("byte {}", 8 + got),
            format!(
                "the file ends in the header length field (expected {len_bytes} bytes at byte 8)"
            ),
        ));
    }
    let header_len = u32::from_le_bytes(lb) as usize;
    if header_len > NPY_MAX_HEADER_LEN {
        return Err(err(
            "byte 8".into(),
            format!(
                "the header length is {header_len} bytes, more than the {NPY_MAX_HEADER_LEN} this reader accepts (NumPy writes a few hundred); the length field is corrupt"
            ),
        ));
    }
    let header_end = header_start + header_len as u64;
    if let Some(len) = file_len.filter(|&len| len < header_end) {
        return Err(err(
            format!("byte {len}"),
            format!(
                "the file ends in the header: its length field says {header_len} bytes from byte {header_start} (to byte {header_end})"
            ),
        ));
    }
    let mut header = vec![0u8; header_len];
    let got = read_full(source, &mut header).map_err(io)?;
    if got < header_len {
        return Err(err(
            format!("byte {}", header_start + got as u64),
            format!(
                "the file ends in the header: its length field says {header_len} bytes from byte {header_start} (to byte {header_end})"
            ),
        ));
    }
    Ok((NpyHeader::parse(&header, name, header_start)?, header_end))
}

/// Parses the `.npy` header and returns a reader of exactly the directions it declares.
pub(crate) fn open_npy(
    mut source: Source,
    name: PathBuf,
) -> Result<(Box<dyn DirectionReader>, StoredPrecision), HatboxError> {
    let file_len = match &source {
        Source::File { len, .. } => Some(*len),
        Source::Stream(_) => None,
    };
    let (header, data_start) = match &mut source {
        Source::File { file, .. } => read_header(&mut &*file, &name, file_len)?,
        Source::Stream(s) => read_header(s.as_mut(), &name, file_len)?,
    };
    let err = |place: String, msg: String| HatboxError::input(&name, place, msg);
    let hplace = "header at byte 10".to_string();
    let (width, big_endian, precision) = match header.descr.as_str() {
        "<f4" => (4usize, false, StoredPrecision::F32),
        ">f4" => (4, true, StoredPrecision::F32),
        "<f8" => (8, false, StoredPrecision::F64),
        ">f8" => (8, true, StoredPrecision::F64),
        "=f4" => (4, cfg!(target_endian = "big"), StoredPrecision::F32),
        "=f8" => (8, cfg!(target_endian = "big"), StoredPrecision::F64),
        other => {
            return Err(err(
                hplace,
                format!(
                    "dtype '{other}' is not float32 or float64 (expected <f4, >f4, <f8 or >f8)"
                ),
            ))
        }
    };
    let shape = shape_text(&header.shape);
    let n = match header.shape.as_slice() {
        [n, 3] => *n,
        _ => {
            return Err(err(
                hplace,
                format!("shape {shape} is not (N, 3): expected one direction (x, y, z) a row"),
            ))
        }
    };
    if n == 0 {
        return Err(err(hplace, "no directions: the array has 0 rows".into()));
    }
    let data_end = n
        .checked_mul(3 * width as u64)
        .and_then(|len| len.checked_add(data_start));
    let Some(data_end) = data_end else {
        return Err(err(
            hplace,
            format!(
                "shape {shape} of {} is too large: {n} x 3 x {width} bytes is more than 2^64",
                header.descr
            ),
        ));
    };
    let data_len = data_end - data_start;
    match source {
        Source::File { file, len } => {
            if len < data_end {
                return Err(err(
                    format!("byte {len}"),
                    format!(
                        "the file ends early: shape {shape} of {} needs {data_len} bytes of data from byte {data_start} (to byte {data_end}), and the file holds only {} bytes of data",
                        header.descr,
                        len - data_start
                    ),
                ));
            }
            if len > data_end {
                return Err(trailing_error(&name, data_end, len - data_end, false, n));
            }
            if header.fortran_order {
                let r = FortranFileReader::new(file, name, width, big_endian, data_start, n);
                Ok((Box::new(r), precision))
            } else {
                let r = RawReader::new(BufReader::new(file), name, width, big_endian, data_start)
                    .with_count(n);
                Ok((Box::new(r), precision))
            }
        }
        Source::Stream(s) => {
            if !header.fortran_order {
                let r = RawReader::new(
                    BufReader::with_capacity(1 << 20, s),
                    name,
                    width,
                    big_endian,
                    data_start,
                )
                .with_count(n);
                return Ok((Box::new(r), precision));
            }
            if data_len > MAX_STREAM_FORTRAN_BYTES {
                return Err(err(
                    hplace,
                    format!(
                        "a Fortran-order array read from a pipe or standard input is held in memory whole, and shape {shape} of {} is {data_len} bytes, more than the limit of {MAX_STREAM_FORTRAN_BYTES}; write it in C order (np.ascontiguousarray) or to a regular file",
                        header.descr
                    ),
                ));
            }
            // Grows with what the stream really holds, never past the declared size + 1.
            let mut data = Vec::with_capacity(data_len.min(1 << 20) as usize);
            let mut s = s;
            (&mut s)
                .take(data_len + 1)
                .read_to_end(&mut data)
                .map_err(|e| HatboxError::Io {
                    file: name.clone(),
                    error: e,
                })?;
            let got = data.len() as u64;
            if got < data_len {
                return Err(err(
                    format!("byte {}", data_start + got),
                    format!(
                        "the file ends early: shape {shape} of {} needs {data_len} bytes of data from byte {data_start} (to byte {data_end})",
                        header.descr
                    ),
                ));
            }
            if got > data_len {
                let mut rest = 0u64;
                let mut buf = [0u8; 8192];
                while rest < (1 << 20) {
                    let k = read_full(&mut s, &mut buf).unwrap_or(0);
                    rest += k as u64;
                    if k < buf.len() {
                        break;
                    }
                }
                return Err(trailing_error(
                    &name,
                    data_end,
                    1 + rest,
                    rest >= 1 << 20,
                    n,
                ));
            }
            let r = FortranMemReader::new(data, width, big_endian, n as usize);
            Ok((Box::new(r), precision))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::super::*;
    use std::io::Write;
    use std::time::Duration;

    fn le8(rows: &[[f64; 3]]) -> Vec<u8> {
        rows.iter()
            .flatten()
            .flat_map(|x| x.to_le_bytes())
            .collect()
    }

    fn fortran8(rows: &[[f64; 3]]) -> Vec<u8> {
        (0..3)
            .flat_map(|c| rows.iter().map(move |r| r[c]))
            .flat_map(|x| x.to_le_bytes())
            .collect()
    }

    fn err_of(name: &str, bytes: &[u8]) -> String {
        let p = temp(name, bytes);
        read_all(&p, SampleFormat::Npy).unwrap_err().to_string()
    }

    #[test]
    fn npy_in_every_byte_order_and_layout() {
        let rows = [[1.0f64, 2.0, 3.0], [4.0, 5.0, 6.0]];
        let be4: Vec<u8> = rows
            .iter()
            .flatten()
            .flat_map(|x| (*x as f32).to_be_bytes())
            .collect();
        for (name, bytes) in [
            ("a.npy", npy("<f8", false, "(2, 3)", &le8(&rows))),
            ("b.npy", npy(">f4", false, "(2, 3)", &be4)),
            ("c.npy", npy("<f8", true, "(2, 3)", &fortran8(&rows))),
        ] {
            let p = temp(name, &bytes);
            assert_eq!(
                read_all(&p, SampleFormat::Npy).unwrap(),
                rows.to_vec(),
                "{name}"
            );
        }
    }

    #[test]
    fn npy_errors_name_the_problem() {
        let e = err_of("shape.npy", &npy("<f8", false, "(2, 4)", &[0u8; 64]));
        assert!(e.contains("not (N, 3)"), "{e}");
        let e = err_of("dtype.npy", &npy("<i4", false, "(2, 3)", &[0u8; 24]));
        assert!(e.contains("not float32 or float64"), "{e}");
        let e = err_of("short.npy", &npy("<f8", false, "(2, 3)", &[0u8; 40]));
        assert!(e.contains("byte 168") && e.contains("ends early"), "{e}");
        let e = err_of("empty.npy", b"");
        assert!(e.contains("no directions"), "{e}");
    }

    #[test]
    fn npy_header_is_parsed_as_a_dict() {
        let rows = [[0.0, 0.0, 1.0]; 10];
        // A key inside a string value no longer fools the reader; the unknown key is refused.
        let h = "{'note': \"'shape': (1000, 3)\", 'descr': '<f8', 'fortran_order': False, 'shape': (10, 3)}";
        let e = err_of("note.npy", &npy_with_header(h, &le8(&rows)));
        assert!(
            e.contains("unknown key 'note'") && e.contains("byte 11"),
            "{e}"
        );
        // Double-quoted keys and values are valid Python.
        let h = "{\"descr\": \"<f8\", \"fortran_order\": False, \"shape\": (10, 3), }";
        let p = temp("dq.npy", &npy_with_header(h, &le8(&rows)));
        assert_eq!(read_all(&p, SampleFormat::Npy).unwrap(), rows.to_vec());
        // Python 2's long integers.
        let h = "{'descr': '<f8', 'fortran_order': False, 'shape': (10L, 3L), }";
        let p = temp("long.npy", &npy_with_header(h, &le8(&rows)));
        assert_eq!(read_all(&p, SampleFormat::Npy).unwrap().len(), 10);
        for (h, want) in [
            (
                "{'descr': '<f8', 'descr': '<f8', 'fortran_order': False, 'shape': (10, 3)}",
                "appears twice",
            ),
            ("{'descr': '<f8', 'shape': (10, 3)}", "no 'fortran_order'"),
            (
                "{'descr': '<f8', 'fortran_order': 0, 'shape': (10, 3)}",
                "expected True or False",
            ),
            (
                "{'descr': '<f8', 'fortran_order': False, 'shape': 10}",
                "expected a tuple",
            ),
            (
                "{'descr': '<f8', 'fortran_order': False, 'shape': (10, 3)} x",
                "after the dict",
            ),
            (
                "{'descr': '<f8, 'fortran_order': False, 'shape': (10, 3)}",
                "expected ',' or '}'",
            ),
            (
                "{'descr': '<f8', 'fortran_order': False, 'shape': (99999999999999999999, 3)}",
                "does not fit in 64 bits",
            ),
            (
                "{'descr': '<f8', 'fortran_order': False, 'shape': (-1, 3)}",
                "negative",
            ),
            (
                "{'descr': [('x', '<f8')], 'fortran_order': False, 'shape': (10,)}",
                "structured dtype",
            ),
            ("{'descr': '<f8'", "expected ',' or '}'"),
            (
                "{'descr': '<f8', 'fortran_order': Flase, 'shape': (10, 3)}",
                "(the value of 'fortran_order'): 'Flase' is not a value",
            ),
        ] {
            let e = err_of("bad-header.npy", &npy_with_header(h, &le8(&rows)));
            assert!(e.contains(want) && e.contains("byte "), "{h}: {e}");
        }
    }

    #[test]
    fn npy_minor_versions_other_than_0_are_refused() {
        let mut v = npy("<f8", false, "(1, 3)", &[0u8; 24]);
        v[7] = 1;
        let e = err_of("v11.npy", &v);
        assert!(e.contains("byte 6") && e.contains("version 1.1"), "{e}");
    }

    #[test]
    fn npy_trailing_bytes_are_refused() {
        let rows = [[0.0, 0.0, 1.0]; 20];
        let e = err_of("trail.npy", &npy("<f8", false, "(10, 3)", &le8(&rows)));
        assert!(
            e.contains("byte 368") && e.contains("240 extra bytes past the declared shape (10, 3)"),
            "{e}"
        );
        let e = err_of("trail1.npy", &npy("<f8", true, "(10, 3)", &[0u8; 241]));
        assert!(e.contains("1 extra bytes"), "{e}");
    }

    #[test]
    fn npy_huge_headers_and_shapes_are_refused_before_allocating() {
        let mut v = b"\x93NUMPY\x02\x00".to_vec();
        v.extend(0xffff_ffffu32.to_le_bytes());
        v.extend(b"{'descr': '<f8'");
        let e = err_of("hdrlen.npy", &v);
        assert!(
            e.contains("byte 8") && e.contains("4294967295") && e.contains("65536"),
            "{e}"
        );
        // A length within the cap but past the end of the file.
        let mut v = b"\x93NUMPY\x02\x00".to_vec();
        v.extend(60000u32.to_le_bytes());
        v.extend(b"{'descr': '<f8'");
        let e = err_of("hdrcut.npy", &v);
        assert!(
            e.contains("byte 27") && e.contains("ends in the header"),
            "{e}"
        );
        for (descr, fortran, want) in [
            ("<f8", true, "more than 2^64"),
            ("<f4", true, "holds only 24 bytes"),
            ("<f4", false, "holds only 24 bytes"),
        ] {
            let e = err_of(
                "huge.npy",
                &npy(descr, fortran, "(1000000000000000000, 3)", &[0u8; 24]),
            );
            assert!(e.contains(want), "{descr} {fortran}: {e}");
        }
    }

    /// Runs `f` on a thread and fails (rather than hangs) after a timeout.
    fn within<T: Send + 'static>(secs: u64, f: impl FnOnce() -> T + Send + 'static) -> T {
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let _ = tx.send(f());
        });
        rx.recv_timeout(Duration::from_secs(secs))
            .expect("timed out: the reader hangs")
    }

    fn fifo(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("hatbox-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        let _ = std::fs::remove_file(&p);
        let ok = std::process::Command::new("mkfifo")
            .arg(&p)
            .status()
            .expect("mkfifo runs")
            .success();
        assert!(ok, "mkfifo {}", p.display());
        p
    }

    /// Writes `bytes` into the FIFO at `p` on a thread, then reads it as npy.
    fn read_fifo(name: &str, bytes: Vec<u8>) -> Result<Vec<[f64; 3]>, String> {
        let p = fifo(&format!("fifo-{name}"));
        let q = p.clone();
        let writer = std::thread::spawn(move || {
            // A reader that stops early closes its end: the write then fails, harmlessly.
            if let Ok(mut f) = std::fs::OpenOptions::new().write(true).open(&q) {
                let _ = f.write_all(&bytes);
            }
        });
        let out = within(20, move || {
            let r = read_all(&p, SampleFormat::Npy).map_err(|e| e.to_string());
            let _ = std::fs::remove_file(&p);
            r
        });
        let _ = writer.join();
        out
    }

    #[test]
    fn fortran_npy_from_a_fifo_is_read_once() {
        let rows: Vec<[f64; 3]> = (0..5000)
            .map(|i| [i as f64, -(i as f64), 0.5 * i as f64])
            .collect();
        let bytes = npy(
            "<f8",
            true,
            &format!("({}, 3)", rows.len()),
            &fortran8(&rows),
        );
        assert_eq!(read_fifo("f.npy", bytes).unwrap(), rows);
        // C order through a FIFO, and the trailing-byte check on a stream.
        let bytes = npy("<f8", false, "(5000, 3)", &le8(&rows));
        assert_eq!(read_fifo("c.npy", bytes).unwrap(), rows);
        let mut bytes = npy("<f8", false, "(4000, 3)", &le8(&rows));
        bytes.truncate(bytes.len() - 8);
        let e = read_fifo("ct.npy", bytes).unwrap_err();
        assert!(e.contains("23992 extra bytes"), "{e}");
        let mut bytes = npy("<f8", true, "(4000, 3)", &le8(&rows));
        bytes.truncate(bytes.len() - 8);
        let e = read_fifo("ft.npy", bytes).unwrap_err();
        assert!(e.contains("23992 extra bytes"), "{e}");
        // Truncated, and too large to hold.
        let bytes = npy("<f8", true, "(6000, 3)", &fortran8(&rows));
        let e = read_fifo("fs.npy", bytes).unwrap_err();
        assert!(e.contains("byte 120128") && e.contains("ends early"), "{e}");
        let bytes = npy("<f8", true, "(100000000, 3)", &fortran8(&rows));
        let e = read_fifo("fl.npy", bytes).unwrap_err();
        assert!(
            e.contains("C order") && e.contains("regular file") && e.contains("1073741824"),
            "{e}"
        );
    }
}
