//! Reading directions written by any program, streaming: NumPy `.npy` (N x 3, float32 or
//! float64, either byte order, C or Fortran order), raw little-endian f32 or f64 triples, or
//! text with three numbers a line. Each form also holds N x 4 records, a direction and the
//! pdf its sampler reported for it (`.npy` of shape (N, 4) in C order, `f32x4`/`f64x4` raw
//! quadruples, four numbers a line), read by [`DirectionReader::take_reported_pdfs`]. Every error names the file and the byte offset or line.
//!
//! Memory is bounded by what the file really holds and by stated limits, checked before
//! anything is allocated: an `.npy` header of at most `NPY_MAX_HEADER_LEN` bytes, a text
//! line of at most `MAX_TEXT_LINE` bytes, a Fortran-order `.npy` read from a pipe or
//! standard input of at most `MAX_STREAM_FORTRAN_BYTES` bytes of data (a regular file of any
//! size is read in place), and `TEXT_PRECISION_LOOKAHEAD` bytes of text read ahead from a
//! pipe to tell its precision. Otherwise the readers hold one chunk of directions at a time.

mod npy;
mod raw;
mod text;

use crate::checks::uniformity::DirectionReader;
use crate::error::HatboxError;
use std::fs::File;
use std::io::{BufReader, Read};
use std::path::{Path, PathBuf};

/// The most data bytes of a Fortran-order `.npy` read from a pipe, FIFO or standard input
/// (1 GiB). Such an array is stored column by column, so its first direction needs bytes from
/// all three thirds of the data, and a stream that cannot seek is held in memory whole; a
/// larger one is refused before anything is allocated. A regular file of any size is read in
/// place, with positioned reads.
pub(crate) const MAX_STREAM_FORTRAN_BYTES: u64 = 1 << 30;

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
    /// Raw little-endian f32, x y z and the pdf the sampler reported, 16 bytes each.
    F32WithPdf,
    /// Raw little-endian f64, x y z and the reported pdf, 32 bytes each.
    F64WithPdf,
    /// Three numbers a line, separated by spaces, tabs or commas; blank lines and lines
    /// starting with `#` are skipped. Lines are at most 4096 bytes. The precision
    /// is told from the digits: when every number has at most 9
    /// significant digits (as `%.9g` or f32's shortest form prints), the file is judged as
    /// f32 data (unit-norm tolerance 1e-5), otherwise as f64 (1e-10).
    Text,
}

impl SampleFormat {
    /// The format names `--format` accepts (`txt` is also taken for `text`).
    pub const NAMES: [&'static str; 6] = ["npy", "f32", "f64", "f32x4", "f64x4", "text"];

    /// The format named `s`; an unknown name is an error listing [`SampleFormat::NAMES`].
    pub fn parse(s: &str) -> Result<SampleFormat, HatboxError> {
        match s {
            "npy" => Ok(SampleFormat::Npy),
            "f32" => Ok(SampleFormat::F32),
            "f64" => Ok(SampleFormat::F64),
            "f32x4" => Ok(SampleFormat::F32WithPdf),
            "f64x4" => Ok(SampleFormat::F64WithPdf),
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
            "f32x4" => Some(SampleFormat::F32WithPdf),
            "f64x4" => Some(SampleFormat::F64WithPdf),
            "txt" | "csv" | "tsv" | "text" => Some(SampleFormat::Text),
            _ => None,
        }
    }
}

/// What a sample file holds, once its header is read: the precision its directions are
/// judged in (the unit-norm tolerance of [`crate::stats::vectors::norm_tolerance`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StoredPrecision {
    /// f32 data: unit-norm tolerance 1e-5.
    F32,
    /// f64 data: unit-norm tolerance 1e-10.
    F64,
    /// Decimal text of unknown precision, treated as f64. [`open_samples`] does not return
    /// it: it judges text F32 or F64 by its digits (see [`SampleFormat::Text`]).
    Decimal,
}

/// Where the bytes come from: a regular file (its length known, positioned reads possible)
/// or a stream (standard input, a pipe, a FIFO, a device).
pub(crate) enum Source {
    File { file: File, len: u64 },
    Stream(Box<dyn Read + Send>),
}

impl Source {
    fn open(path: &Path, name: &Path) -> Result<Source, HatboxError> {
        let io = |error| HatboxError::Io {
            file: name.to_path_buf(),
            error,
        };
        if path == Path::new("-") {
            return Ok(Source::Stream(Box::new(std::io::stdin())));
        }
        let file = File::open(path).map_err(io)?;
        let meta = file.metadata().map_err(io)?;
        if meta.is_file() {
            Ok(Source::File {
                file,
                len: meta.len(),
            })
        } else {
            Ok(Source::Stream(Box::new(file)))
        }
    }

    fn into_read(self) -> Box<dyn Read + Send> {
        match self {
            Source::File { file, .. } => Box::new(file),
            Source::Stream(s) => s,
        }
    }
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
    let source = Source::open(path, &name)?;
    match format {
        SampleFormat::F32
        | SampleFormat::F64
        | SampleFormat::F32WithPdf
        | SampleFormat::F64WithPdf => {
            let width = match format {
                SampleFormat::F32 | SampleFormat::F32WithPdf => 4,
                _ => 8,
            };
            let mut reader = raw::RawReader::new(
                BufReader::with_capacity(1 << 20, source.into_read()),
                name,
                width,
                false,
                0,
            );
            if matches!(format, SampleFormat::F32WithPdf | SampleFormat::F64WithPdf) {
                reader = reader.with_reported_pdf();
            }
            let precision = if width == 4 {
                StoredPrecision::F32
            } else {
                StoredPrecision::F64
            };
            Ok((Box::new(reader), precision))
        }
        SampleFormat::Text => text::open_text(source, name),
        SampleFormat::Npy => npy::open_npy(source, name),
    }
}

/// Reads as many bytes as are available up to `buf.len()`; returns the count (short only at
/// the end of the stream).
pub(crate) fn read_full(
    source: &mut (impl Read + ?Sized),
    buf: &mut [u8],
) -> std::io::Result<usize> {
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

#[cfg(test)]
pub(crate) mod test_support {
    use super::*;
    use crate::geometry::Vec3;
    use std::io::Write;

    pub(crate) fn read_all(path: &Path, f: SampleFormat) -> Result<Vec<Vec3<f64>>, HatboxError> {
        let (mut r, _) = open_samples(path, f)?;
        let mut out = Vec::new();
        while r.read(&mut out, 7)? > 0 {}
        Ok(out)
    }

    /// A `.npy` file with the given header dict text, padded as NumPy pads it.
    pub(crate) fn npy_with_header(dict: &str, data: &[u8]) -> Vec<u8> {
        let mut h = dict.to_string();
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

    pub fn npy(descr: &str, fortran: bool, shape: &str, data: &[u8]) -> Vec<u8> {
        npy_with_header(
            &format!(
                "{{'descr': '{descr}', 'fortran_order': {}, 'shape': {shape}, }}",
                if fortran { "True" } else { "False" }
            ),
            data,
        )
    }

    pub fn temp(name: &str, bytes: &[u8]) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("hatbox-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        std::fs::File::create(&p).unwrap().write_all(bytes).unwrap();
        p
    }
}

#[cfg(test)]
mod tests {
    use super::test_support::*;
    use super::*;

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
}
