//! Binary directions: raw triples (also the data of a C-order `.npy`) and the columns of a
//! Fortran-order `.npy`, read in place from a regular file or from memory for a stream.

use super::read_full;
use crate::checks::uniformity::DirectionReader;
use crate::error::HatboxError;
use crate::geometry::Vec3;
use std::fs::File;
use std::io::Read;
use std::path::PathBuf;

/// How many bytes past a stream's declared data are counted before saying "at least".
const TRAILING_COUNT_CAP: u64 = 1 << 20;

/// One coordinate from its `b.len()` (4 or 8) bytes.
pub(crate) fn decode(b: &[u8], big_endian: bool) -> f64 {
    if b.len() == 4 {
        let a = [b[0], b[1], b[2], b[3]];
        let x = if big_endian {
            f32::from_be_bytes(a)
        } else {
            f32::from_le_bytes(a)
        };
        x as f64
    } else {
        let mut a = [0u8; 8];
        for (d, s) in a.iter_mut().zip(b) {
            *d = *s;
        }
        if big_endian {
            f64::from_be_bytes(a)
        } else {
            f64::from_le_bytes(a)
        }
    }
}

/// The error for data past the end of a declared array.
pub(crate) fn trailing_error(
    file: &std::path::Path,
    end: u64,
    extra: u64,
    at_least: bool,
    n: u64,
) -> HatboxError {
    HatboxError::input(
        file,
        format!("byte {end}"),
        format!(
            "{}{extra} extra bytes past the declared shape ({n}, 3), which ends at byte {end}; \
             expected the file to end there (a header that understates the rows would leave \
             the rest untested)",
            if at_least { "at least " } else { "" }
        ),
    )
}

/// Raw triples, `width` bytes a coordinate, in the given byte order.
pub(crate) struct RawReader<R> {
    source: R,
    file: PathBuf,
    width: usize,
    /// Numbers a record: 3 (x y z) or 4 (x y z and the reported pdf).
    columns: usize,
    /// Reported pdfs read and not yet taken (4 columns).
    pdfs: Vec<f64>,
    big_endian: bool,
    /// Byte offset of the next direction in the file.
    offset: u64,
    /// Directions still expected (npy knows its count), or None for raw files.
    pub(crate) remaining: Option<u64>,
    /// The declared count, for messages.
    declared: u64,
    buf: Vec<u8>,
}

impl<R: Read> RawReader<R> {
    pub(crate) fn new(
        source: R,
        file: PathBuf,
        width: usize,
        big_endian: bool,
        offset: u64,
    ) -> Self {
        RawReader {
            source,
            file,
            width,
            columns: 3,
            pdfs: Vec::new(),
            big_endian,
            offset,
            remaining: None,
            declared: 0,
            buf: Vec::new(),
        }
    }

    /// Records of 4 numbers: x y z and the pdf the sampler reported.
    pub(crate) fn with_reported_pdf(mut self) -> Self {
        self.columns = 4;
        self
    }

    /// Expects exactly `n` directions, and nothing after them.
    pub(crate) fn with_count(mut self, n: u64) -> Self {
        self.remaining = Some(n);
        self.declared = n;
        self
    }

    /// After the declared directions: refuses any byte that follows.
    fn check_end(&mut self) -> Result<(), HatboxError> {
        let mut extra = 0u64;
        let mut buf = [0u8; 8192];
        while extra < TRAILING_COUNT_CAP {
            let got = read_full(&mut self.source, &mut buf).map_err(|e| HatboxError::Io {
                file: self.file.clone(),
                error: e,
            })?;
            extra += got as u64;
            if got < buf.len() {
                break;
            }
        }
        if extra > 0 {
            return Err(trailing_error(
                &self.file,
                self.offset,
                extra,
                extra >= TRAILING_COUNT_CAP,
                self.declared,
            ));
        }
        Ok(())
    }
}

impl<R: Read + Send> DirectionReader for RawReader<R> {
    fn read(&mut self, out: &mut Vec<Vec3<f64>>, max: usize) -> Result<usize, HatboxError> {
        let triple = self.columns * self.width;
        let want = match self.remaining {
            Some(0) => return Ok(0),
            Some(r) => (r.min(max as u64)) as usize,
            None => max,
        };
        self.buf.resize(want.saturating_mul(triple), 0);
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
                    "the file ends {} bytes into a direction; expected {triple} bytes ({} x {}-byte floats) per direction",
                    got % triple,
                    self.columns,
                    self.width
                ),
            ));
        }
        if let Some(r) = self.remaining {
            if whole < want {
                return Err(HatboxError::input(
                    &self.file,
                    format!("byte {}", self.offset + got as u64),
                    format!(
                        "the file ends early: the header promised {} more directions",
                        r - whole as u64
                    ),
                ));
            }
            self.remaining = Some(r - whole as u64);
        }
        let w = self.width;
        for t in self.buf[..whole * triple].chunks_exact(triple) {
            out.push([
                decode(&t[..w], self.big_endian),
                decode(&t[w..2 * w], self.big_endian),
                decode(&t[2 * w..3 * w], self.big_endian),
            ]);
            if self.columns == 4 {
                self.pdfs.push(decode(&t[3 * w..], self.big_endian));
            }
        }
        self.offset += (whole * triple) as u64;
        if self.remaining == Some(0) {
            self.check_end()?;
        }
        Ok(whole)
    }
    fn columns(&self) -> usize {
        self.columns
    }

    fn take_reported_pdfs(&mut self, out: &mut Vec<f64>) {
        out.append(&mut self.pdfs);
    }
}

/// Reads exactly `buf.len()` bytes at `offset`, without moving the file's cursor.
fn read_exact_at(file: &File, buf: &mut [u8], offset: u64) -> std::io::Result<()> {
    #[cfg(unix)]
    {
        std::os::unix::fs::FileExt::read_exact_at(file, buf, offset)
    }
    #[cfg(windows)]
    {
        let mut got = 0;
        while got < buf.len() {
            match std::os::windows::fs::FileExt::seek_read(
                file,
                &mut buf[got..],
                offset + got as u64,
            ) {
                Ok(0) => return Err(std::io::ErrorKind::UnexpectedEof.into()),
                Ok(k) => got += k,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(e) => return Err(e),
            }
        }
        Ok(())
    }
}

/// A Fortran-order array in a regular file: its three columns read side by side with
/// positioned reads on one open file (the caller has checked that the file holds them).
pub(crate) struct FortranFileReader {
    file: File,
    name: PathBuf,
    width: usize,
    big_endian: bool,
    n: u64,
    /// Byte offset of each column's first value.
    column_start: [u64; 3],
    next: u64,
    bufs: [Vec<u8>; 3],
}

impl FortranFileReader {
    /// `data_start + 3 n width` must fit in a u64 (checked by the caller).
    pub(crate) fn new(
        file: File,
        name: PathBuf,
        width: usize,
        big_endian: bool,
        data_start: u64,
        n: u64,
    ) -> Self {
        let col = n * width as u64;
        FortranFileReader {
            file,
            name,
            width,
            big_endian,
            n,
            column_start: [data_start, data_start + col, data_start + 2 * col],
            next: 0,
            bufs: Default::default(),
        }
    }
}

impl DirectionReader for FortranFileReader {
    fn read(&mut self, out: &mut Vec<Vec3<f64>>, max: usize) -> Result<usize, HatboxError> {
        let want = (self.n - self.next).min(max as u64) as usize;
        if want == 0 {
            return Ok(0);
        }
        let w = self.width;
        for (c, buf) in self.bufs.iter_mut().enumerate() {
            buf.resize(want * w, 0);
            let at = self.column_start[c] + self.next * w as u64;
            read_exact_at(&self.file, buf, at).map_err(|e| {
                if e.kind() == std::io::ErrorKind::UnexpectedEof {
                    HatboxError::input(
                        &self.name,
                        format!("byte {at}"),
                        format!(
                            "the file ends within the {want} values of column {c} read here \
                             (did it shrink while being read?)"
                        ),
                    )
                } else {
                    HatboxError::Io {
                        file: self.name.clone(),
                        error: e,
                    }
                }
            })?;
        }
        let [x, y, z] = &self.bufs;
        extend_from_columns(out, x, y, z, w, self.big_endian);
        self.next += want as u64;
        Ok(want)
    }
}

/// Appends the directions whose components are the successive `w`-byte values of the
/// columns `x`, `y` and `z` (a Fortran-order block).
fn extend_from_columns(
    out: &mut Vec<Vec3<f64>>,
    x: &[u8],
    y: &[u8],
    z: &[u8],
    w: usize,
    big_endian: bool,
) {
    out.extend(
        x.chunks_exact(w)
            .zip(y.chunks_exact(w))
            .zip(z.chunks_exact(w))
            .map(|((a, b), c)| {
                [
                    decode(a, big_endian),
                    decode(b, big_endian),
                    decode(c, big_endian),
                ]
            }),
    );
}

/// A Fortran-order array read whole from a stream (at most
/// [`super::MAX_STREAM_FORTRAN_BYTES`]).
pub(crate) struct FortranMemReader {
    data: Vec<u8>,
    width: usize,
    big_endian: bool,
    n: usize,
    next: usize,
}

impl FortranMemReader {
    /// `data` holds exactly `3 n width` bytes (checked by the caller).
    pub(crate) fn new(data: Vec<u8>, width: usize, big_endian: bool, n: usize) -> Self {
        FortranMemReader {
            data,
            width,
            big_endian,
            n,
            next: 0,
        }
    }
}

impl DirectionReader for FortranMemReader {
    fn read(&mut self, out: &mut Vec<Vec3<f64>>, max: usize) -> Result<usize, HatboxError> {
        let want = (self.n - self.next).min(max);
        let w = self.width;
        let col = |c: usize| {
            let s = (c * self.n + self.next) * w;
            self.data.get(s..s + want * w).unwrap_or(&[])
        };
        let (x, y, z) = (col(0), col(1), col(2));
        let before = out.len();
        extend_from_columns(out, x, y, z, w, self.big_endian);
        let got = out.len() - before;
        self.next += got;
        Ok(got)
    }
}
