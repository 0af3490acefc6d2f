//! Reading directions written by any program, streaming: NumPy `.npy` (N x 3, float32 or
//! float64, either byte order, C or Fortran order), raw little-endian f32 or f64 triples, or
//! text with three numbers a line. Every error names the file and the byte offset or line.

use crate::checks::uniformity::DirectionReader;
use crate::error::HatboxError;
use crate::geometry::Vec3;
use std::fs::File;
use std::io::{BufRead, BufReader, Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};

/// How a sample file is laid out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SampleFormat {
    /// NumPy's format (version 1, 2 or 3 headers), an N x 3 array of `<f4`, `>f4`, `<f8` or
    /// `>f8`.
    Npy,
    /// Raw little-endian f32, x y z per direction, 12 bytes each.
    F32,
    /// Raw little-endian f64, 24 bytes each.
    F64,
    /// Three numbers a line, separated by spaces, tabs or commas; blank lines and lines
    /// starting with `#` are skipped.
    Text,
}

impl SampleFormat {
    pub const NAMES: [&'static str; 4] = ["npy", "f32", "f64", "text"];

    pub fn parse(s: &str) -> Result<SampleFormat, HatboxError> {
        match s {
            "npy" => Ok(SampleFormat::Npy),
            "f32" => Ok(SampleFormat::F32),
            "f64" => Ok(SampleFormat::F64),
            "text" | "txt" => Ok(SampleFormat::Text),
            _ => Err(HatboxError::unknown_name("format", s, &Self::NAMES)),
        }
    }

    /// The format a file name suggests (`.npy`, `.f32`, `.f64`, `.txt`/`.csv`/`.tsv`).
    pub fn from_extension(path: &Path) -> Option<SampleFormat> {
        match path.extension()?.to_str()? {
            "npy" => Some(SampleFormat::Npy),
            "f32" => Some(SampleFormat::F32),
            "f64" => Some(SampleFormat::F64),
            "txt" | "csv" | "tsv" | "text" => Some(SampleFormat::Text),
            _ => None,
        }
    }
}

/// What a sample file holds, once its header is read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StoredPrecision {
    F32,
    F64,
    /// Text: as written; treated as f64.
    Decimal,
}

/// Opens `path` (`-` for standard input) as a stream of directions.
pub fn open_samples(
    path: &Path,
    format: SampleFormat,
) -> Result<(Box<dyn DirectionReader>, StoredPrecision), HatboxError> {
    let name = if path == Path::new("-") {
        PathBuf::from("<stdin>")
    } else {
        path.to_path_buf()
    };
    let io = |e| HatboxError::Io {
        file: name.clone(),
        error: e,
    };
    let source: Box<dyn Read + Send> = if path == Path::new("-") {
        Box::new(std::io::stdin())
    } else {
        Box::new(File::open(path).map_err(io)?)
    };
    let source = BufReader::with_capacity(1 << 20, source);
    match format {
        SampleFormat::F32 => Ok((
            Box::new(RawReader::new(source, name, 4, false, 0)),
            StoredPrecision::F32,
        )),
        SampleFormat::F64 => Ok((
            Box::new(RawReader::new(source, name, 8, false, 0)),
            StoredPrecision::F64,
        )),
        SampleFormat::Text => Ok((
            Box::new(TextReader {
                source,
                file: name,
                line: 0,
                text: String::new(),
            }),
            StoredPrecision::Decimal,
        )),
        SampleFormat::Npy => open_npy(source, path, name),
    }
}

/// Raw triples, `width` bytes a coordinate, in the given byte order.
struct RawReader<R> {
    source: R,
    file: PathBuf,
    width: usize,
    big_endian: bool,
    /// Byte offset of the next direction in the file.
    offset: u64,
    /// Directions still expected (npy knows its count), or None for raw files.
    remaining: Option<u64>,
    buf: Vec<u8>,
}

impl<R: Read> RawReader<R> {
    fn new(source: R, file: PathBuf, width: usize, big_endian: bool, offset: u64) -> Self {
        RawReader {
            source,
            file,
            width,
            big_endian,
            offset,
            remaining: None,
            buf: Vec::new(),
        }
    }
}

fn decode(b: &[u8], width: usize, big_endian: bool) -> f64 {
    match (width, big_endian) {
        (4, false) => f32::from_le_bytes(b.try_into().unwrap()) as f64,
        (4, true) => f32::from_be_bytes(b.try_into().unwrap()) as f64,
        (8, false) => f64::from_le_bytes(b.try_into().unwrap()),
        _ => f64::from_be_bytes(b.try_into().unwrap()),
    }
}

/// Reads as many bytes as are available up to `buf.len()`; returns the count (short only at
/// the end of the stream).
fn read_full(source: &mut impl Read, buf: &mut [u8]) -> std::io::Result<usize> {
    let mut got = 0;
    while got < buf.len() {
        match source.read(&mut buf[got..]) {
            Ok(0) => break,
            Ok(k) => got += k,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(got)
}

impl<R: Read + Send> DirectionReader for RawReader<R> {
    fn read(&mut self, out: &mut Vec<Vec3<f64>>, max: usize) -> Result<usize, HatboxError> {
        let triple = 3 * self.width;
        let want = match self.remaining {
            Some(r) => (r.min(max as u64)) as usize,
            None => max,
        };
        self.buf.resize(want * triple, 0);
        let got = read_full(&mut self.source, &mut self.buf).map_err(|e| HatboxError::Io {
            file: self.file.clone(),
            error: e,
        })?;
        let whole = got / triple;
        if got % triple != 0 {
            return Err(HatboxError::input(
                &self.file,
                format!("byte {}", self.offset + (whole * triple) as u64),
                format!(
                    "the file ends {} bytes into a direction; expected {triple} bytes (3 x {}-byte floats) per direction",
                    got % triple,
                    self.width
                ),
            ));
        }
        if let Some(r) = self.remaining.as_mut() {
            if whole < want {
                return Err(HatboxError::input(
                    &self.file,
                    format!("byte {}", self.offset + got as u64),
                    format!(
                        "the file ends early: the header promised {} more directions",
                        *r - whole as u64
                    ),
                ));
            }
            *r -= whole as u64;
        }
        for t in self.buf[..whole * triple].chunks_exact(triple) {
            let w = self.width;
            out.push([
                decode(&t[..w], w, self.big_endian),
                decode(&t[w..2 * w], w, self.big_endian),
                decode(&t[2 * w..], w, self.big_endian),
            ]);
        }
        self.offset += (whole * triple) as u64;
        Ok(whole)
    }
}

/// Text, three numbers a line.
struct TextReader<R> {
    source: R,
    file: PathBuf,
    line: u64,
    text: String,
}

impl<R: BufRead + Send> DirectionReader for TextReader<R> {
    fn read(&mut self, out: &mut Vec<Vec3<f64>>, max: usize) -> Result<usize, HatboxError> {
        let mut count = 0;
        while count < max {
            self.text.clear();
            let k = self
                .source
                .read_line(&mut self.text)
                .map_err(|e| HatboxError::Input {
                    file: self.file.clone(),
                    place: format!("line {}", self.line + 1),
                    message: format!("cannot be read as text: {e}"),
                })?;
            if k == 0 {
                break;
            }
            self.line += 1;
            let t = self.text.trim();
            if t.is_empty() || t.starts_with('#') {
                continue;
            }
            let fields: Vec<&str> = t
                .split(|c: char| c.is_whitespace() || c == ',')
                .filter(|s| !s.is_empty())
                .collect();
            let bad = || {
                HatboxError::input(
                    &self.file,
                    format!("line {}", self.line),
                    format!("expected three numbers (x y z), found '{}'", clip(t)),
                )
            };
            if fields.len() != 3 {
                return Err(bad());
            }
            let mut v = [0.0; 3];
            for (slot, f) in v.iter_mut().zip(&fields) {
                *slot = f.parse::<f64>().map_err(|_| bad())?;
            }
            out.push(v);
            count += 1;
        }
        Ok(count)
    }
}

fn clip(s: &str) -> String {
    if s.chars().count() > 60 {
        format!("{}...", s.chars().take(60).collect::<String>())
    } else {
        s.to_string()
    }
}

/// Parses the `.npy` header (NumPy NEP 1, "A simple file format for NumPy arrays") and
/// returns a reader positioned at the data.
fn open_npy(
    mut source: BufReader<Box<dyn Read + Send>>,
    path: &Path,
    name: PathBuf,
) -> Result<(Box<dyn DirectionReader>, StoredPrecision), HatboxError> {
    let err = |place: &str, msg: String| HatboxError::input(&name, place, msg);
    let io = |e| HatboxError::Io {
        file: name.clone(),
        error: e,
    };
    let mut magic = [0u8; 8];
    let got = read_full(&mut source, &mut magic).map_err(io)?;
    if got == 0 {
        return Err(err("byte 0", "no directions: the file is empty".into()));
    }
    if got < 8 || &magic[..6] != b"\x93NUMPY" {
        return Err(err(
            "byte 0",
            "not a .npy file (expected the magic string \\x93NUMPY)".into(),
        ));
    }
    let major = magic[6];
    let (len_bytes, header_start) = match major {
        1 => (2usize, 10u64),
        2 | 3 => (4usize, 12u64),
        v => {
            return Err(err(
                "byte 6",
                format!("unsupported .npy version {v} (expected 1, 2 or 3)"),
            ))
        }
    };
    let mut lb = [0u8; 4];
    if read_full(&mut source, &mut lb[..len_bytes]).map_err(io)? < len_bytes {
        return Err(err("byte 8", "the header length is cut off".into()));
    }
    let header_len = if len_bytes == 2 {
        u16::from_le_bytes([lb[0], lb[1]]) as usize
    } else {
        u32::from_le_bytes(lb) as usize
    };
    let mut header = vec![0u8; header_len];
    if read_full(&mut source, &mut header).map_err(io)? < header_len {
        return Err(err(
            &format!("byte {header_start}"),
            format!("the header is cut off (expected {header_len} bytes)"),
        ));
    }
    let header = String::from_utf8_lossy(&header).to_string();
    let hplace = format!("header at byte {header_start}");
    let field = |key: &str| -> Option<String> {
        let i = header.find(&format!("'{key}'"))?;
        let rest = header[i + key.len() + 2..]
            .trim_start()
            .strip_prefix(':')?
            .trim_start();
        if let Some(r) = rest.strip_prefix('(') {
            Some(format!("({}", &r[..=r.find(')')?]))
        } else {
            let end = rest.find([',', '}']).unwrap_or(rest.len());
            Some(rest[..end].trim().to_string())
        }
    };
    let descr = field("descr")
        .ok_or_else(|| err(&hplace, "no 'descr' in the header".into()))?
        .trim_matches(|c| c == '\'' || c == '"')
        .to_string();
    let (width, big_endian, precision) = match descr.as_str() {
        "<f4" => (4, false, StoredPrecision::F32),
        ">f4" => (4, true, StoredPrecision::F32),
        "<f8" => (8, false, StoredPrecision::F64),
        ">f8" => (8, true, StoredPrecision::F64),
        "=f4" => (4, cfg!(target_endian = "big"), StoredPrecision::F32),
        "=f8" => (8, cfg!(target_endian = "big"), StoredPrecision::F64),
        other => {
            return Err(err(
                &hplace,
                format!(
                    "dtype '{other}' is not float32 or float64 (expected <f4, >f4, <f8 or >f8)"
                ),
            ))
        }
    };
    let fortran = match field("fortran_order").as_deref() {
        Some("False") => false,
        Some("True") => true,
        _ => {
            return Err(err(
                &hplace,
                "no 'fortran_order' True/False in the header".into(),
            ))
        }
    };
    let shape = field("shape").ok_or_else(|| err(&hplace, "no 'shape' in the header".into()))?;
    let dims: Vec<&str> = shape
        .trim_matches(|c| c == '(' || c == ')')
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .collect();
    let n: u64 = match dims.as_slice() {
        [n, "3"] => n
            .parse()
            .map_err(|_| err(&hplace, format!("shape {shape}: '{n}' is not a count")))?,
        _ => {
            return Err(err(
                &hplace,
                format!("shape {shape} is not (N, 3): expected one direction (x, y, z) a row"),
            ))
        }
    };
    if n == 0 {
        return Err(err(&hplace, "no directions: the array has 0 rows".into()));
    }
    let data_start = header_start + header_len as u64;
    if !fortran {
        let mut r = RawReader::new(source, name, width, big_endian, data_start);
        r.remaining = Some(n);
        return Ok((Box::new(r), precision));
    }
    if path == Path::new("-") {
        return Err(err(
            &hplace,
            "a Fortran-order array cannot be read from standard input; save it with np.ascontiguousarray or from a file".into(),
        ));
    }
    let column = |c: u64| -> Result<RawReader<BufReader<File>>, HatboxError> {
        let mut f = File::open(path).map_err(io)?;
        let at = data_start + c * n * width as u64;
        f.seek(SeekFrom::Start(at)).map_err(io)?;
        let mut r = RawReader::new(BufReader::new(f), name.clone(), width, big_endian, at);
        r.remaining = Some(n);
        Ok(r)
    };
    Ok((
        Box::new(FortranReader {
            columns: [column(0)?, column(1)?, column(2)?],
            width,
        }),
        precision,
    ))
}

/// A Fortran-order array: three column streams read side by side.
struct FortranReader {
    columns: [RawReader<BufReader<File>>; 3],
    width: usize,
}

impl DirectionReader for FortranReader {
    fn read(&mut self, out: &mut Vec<Vec3<f64>>, max: usize) -> Result<usize, HatboxError> {
        let mut cols: [Vec<f64>; 3] = Default::default();
        for (c, col) in self.columns.iter_mut().zip(cols.iter_mut()) {
            let want = c.remaining.unwrap_or(0).min(max as u64) as usize;
            c.buf.resize(want * self.width, 0);
            let got = read_full(&mut c.source, &mut c.buf).map_err(|e| HatboxError::Io {
                file: c.file.clone(),
                error: e,
            })?;
            if got < want * self.width {
                return Err(HatboxError::input(
                    &c.file,
                    format!("byte {}", c.offset + got as u64),
                    "the file ends early: the header promised more values in this column"
                        .to_string(),
                ));
            }
            col.extend(
                c.buf
                    .chunks_exact(self.width)
                    .map(|b| decode(b, self.width, c.big_endian)),
            );
            c.offset += got as u64;
            if let Some(r) = c.remaining.as_mut() {
                *r -= want as u64;
            }
        }
        let k = cols[0].len();
        out.extend((0..k).map(|i| [cols[0][i], cols[1][i], cols[2][i]]));
        Ok(k)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    fn read_all(path: &Path, f: SampleFormat) -> Result<Vec<Vec3<f64>>, HatboxError> {
        let (mut r, _) = open_samples(path, f)?;
        let mut out = Vec::new();
        while r.read(&mut out, 7)? > 0 {}
        Ok(out)
    }

    fn npy(descr: &str, fortran: bool, shape: &str, data: &[u8]) -> Vec<u8> {
        let mut h = format!(
            "{{'descr': '{descr}', 'fortran_order': {}, 'shape': {shape}, }}",
            if fortran { "True" } else { "False" }
        );
        while (10 + h.len() + 1) % 64 != 0 {
            h.push(' ');
        }
        h.push('\n');
        let mut v = b"\x93NUMPY\x01\x00".to_vec();
        v.extend((h.len() as u16).to_le_bytes());
        v.extend(h.as_bytes());
        v.extend(data);
        v
    }

    fn temp(name: &str, bytes: &[u8]) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("hatbox-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        std::fs::File::create(&p).unwrap().write_all(bytes).unwrap();
        p
    }

    #[test]
    fn npy_in_every_byte_order_and_layout() {
        let rows = [[1.0f64, 2.0, 3.0], [4.0, 5.0, 6.0]];
        let le8: Vec<u8> = rows
            .iter()
            .flatten()
            .flat_map(|x| x.to_le_bytes())
            .collect();
        let be4: Vec<u8> = rows
            .iter()
            .flatten()
            .flat_map(|x| (*x as f32).to_be_bytes())
            .collect();
        let fortran: Vec<u8> = (0..3)
            .flat_map(|c| rows.iter().map(move |r| r[c]))
            .flat_map(|x| x.to_le_bytes())
            .collect();
        for (name, bytes) in [
            ("a.npy", npy("<f8", false, "(2, 3)", &le8)),
            ("b.npy", npy(">f4", false, "(2, 3)", &be4)),
            ("c.npy", npy("<f8", true, "(2, 3)", &fortran)),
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
        let p = temp("shape.npy", &npy("<f8", false, "(2, 4)", &[0u8; 64]));
        let e = read_all(&p, SampleFormat::Npy).unwrap_err().to_string();
        assert!(e.contains("not (N, 3)"), "{e}");
        let p = temp("dtype.npy", &npy("<i4", false, "(2, 3)", &[0u8; 24]));
        let e = read_all(&p, SampleFormat::Npy).unwrap_err().to_string();
        assert!(e.contains("not float32 or float64"), "{e}");
        let p = temp("short.npy", &npy("<f8", false, "(2, 3)", &[0u8; 40]));
        let e = read_all(&p, SampleFormat::Npy).unwrap_err().to_string();
        assert!(e.contains("byte") && e.contains("ends"), "{e}");
        let p = temp("empty.npy", b"");
        let e = read_all(&p, SampleFormat::Npy).unwrap_err().to_string();
        assert!(e.contains("no directions"), "{e}");
    }

    #[test]
    fn raw_truncation_gives_the_offset() {
        let mut bytes: Vec<u8> = [1.0f32, 0.0, 0.0]
            .iter()
            .flat_map(|x| x.to_le_bytes())
            .collect();
        bytes.extend([0u8; 5]);
        let p = temp("t.f32", &bytes);
        let e = read_all(&p, SampleFormat::F32).unwrap_err().to_string();
        assert!(e.contains("byte 12") && e.contains("5 bytes into"), "{e}");
    }

    #[test]
    fn text_lines_and_errors() {
        let p = temp("ok.txt", b"# header\n0 0 1\n\n1,0,0\n 0\t1 0 \n");
        assert_eq!(
            read_all(&p, SampleFormat::Text).unwrap(),
            vec![[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
        );
        let p = temp("bad.txt", b"0 0 1\n0 0\n");
        let e = read_all(&p, SampleFormat::Text).unwrap_err().to_string();
        assert!(e.contains("line 2") && e.contains("three numbers"), "{e}");
        let p = temp("nan.txt", b"0 0 x1\n");
        assert!(read_all(&p, SampleFormat::Text).is_err());
    }
}
