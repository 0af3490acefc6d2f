//! NumPy `.npy` files (NumPy NEP 1, "A simple file format for NumPy arrays"): the header is
//! parsed as the Python dict literal it is, and the data must be exactly what its shape
//! declares: a short file is refused at the byte where it ends, and trailing bytes are
//! refused with their count and offset.

use super::raw::{trailing_error, FortranFileReader, FortranMemReader, RawReader};
use super::{read_full, Source, StoredPrecision, MAX_STREAM_FORTRAN_BYTES};
use crate::checks::uniformity::DirectionReader;
use crate::error::HatboxError;
use header::shape_text;
pub(crate) use header::NpyHeader;
use std::io::{BufReader, Read};
use std::path::{Path, PathBuf};

/// The longest `.npy` header accepted (64 KiB), checked before it is read. NumPy writes
/// headers of a few hundred bytes (at most a few KiB for structured dtypes with many
/// fields); a longer one is a corrupt length field.
pub(crate) const NPY_MAX_HEADER_LEN: usize = 1 << 16;

mod header;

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
    let (layout, precision) = Layout::of(&header, data_start, &name)?;
    let reader = match source {
        Source::File { file, len } => layout.file_reader(file, len, name)?,
        Source::Stream(s) => layout.stream_reader(s, name)?,
    };
    Ok((reader, precision))
}

/// Where a header says the data is and how it is laid out, checked against nothing but
/// itself.
struct Layout {
    /// Bytes a value.
    width: usize,
    big_endian: bool,
    fortran_order: bool,
    /// Rows (directions).
    n: u64,
    /// 3 (x, y, z) or 4 (x, y, z, reported pdf).
    columns: u64,
    data_start: u64,
    data_end: u64,
    /// The shape as written in messages, and the dtype.
    shape: String,
    descr: String,
}

/// Where a message about the header points.
const HEADER_PLACE: &str = "header at byte 10";

impl Layout {
    /// The layout the header declares, and the precision of its values; an error names the
    /// dtype or shape it cannot read.
    fn of(
        header: &NpyHeader,
        data_start: u64,
        name: &Path,
    ) -> Result<(Layout, StoredPrecision), HatboxError> {
        let err = |msg: String| HatboxError::input(name, HEADER_PLACE.to_string(), msg);
        let (width, big_endian, precision) = match header.descr.as_str() {
            "<f4" => (4usize, false, StoredPrecision::F32),
            ">f4" => (4, true, StoredPrecision::F32),
            "<f8" => (8, false, StoredPrecision::F64),
            ">f8" => (8, true, StoredPrecision::F64),
            "=f4" => (4, cfg!(target_endian = "big"), StoredPrecision::F32),
            "=f8" => (8, cfg!(target_endian = "big"), StoredPrecision::F64),
            other => {
                return Err(err(format!(
                    "dtype '{other}' is not float32 or float64 (expected <f4, >f4, <f8 or >f8)"
                )))
            }
        };
        let shape = shape_text(&header.shape);
        let (n, columns) = match header.shape.as_slice() {
            [n, 3] => (*n, 3u64),
            [n, 4] if !header.fortran_order => (*n, 4),
            [_, 4] => {
                return Err(err(format!("shape {shape} in Fortran order: an (N, 4) array of directions and reported pdfs is read in C order only (np.ascontiguousarray)")))
            }
            _ => {
                return Err(err(format!("shape {shape} is not (N, 3) or (N, 4): expected one direction (x, y, z) a row, optionally with the pdf its sampler reported")))
            }
        };
        if n == 0 {
            return Err(err("no directions: the array has 0 rows".into()));
        }
        let data_end = n
            .checked_mul(columns * width as u64)
            .and_then(|len| len.checked_add(data_start));
        let Some(data_end) = data_end else {
            return Err(err(format!(
                "shape {shape} of {} is too large: {n} x {columns} x {width} bytes is more than 2^64",
                header.descr
            )));
        };
        let layout = Layout {
            width,
            big_endian,
            fortran_order: header.fortran_order,
            n,
            columns,
            data_start,
            data_end,
            shape,
            descr: header.descr.clone(),
        };
        Ok((layout, precision))
    }

    fn data_len(&self) -> u64 {
        self.data_end - self.data_start
    }

    /// A C-order reader of the rows from `source`, with the reported pdfs when there are
    /// four columns.
    fn c_order<R: Read>(&self, source: R, name: PathBuf) -> RawReader<R> {
        let r = RawReader::new(source, name, self.width, self.big_endian, self.data_start)
            .with_count(self.n);
        if self.columns == 4 {
            r.with_reported_pdf()
        } else {
            r
        }
    }

    /// The reader of a regular file of `len` bytes, which must end where the data does.
    fn file_reader(
        &self,
        file: std::fs::File,
        len: u64,
        name: PathBuf,
    ) -> Result<Box<dyn DirectionReader>, HatboxError> {
        let (shape, data_start, data_end) = (&self.shape, self.data_start, self.data_end);
        if len < data_end {
            return Err(HatboxError::input(
                &name,
                format!("byte {len}"),
                format!(
                    "the file ends early: shape {shape} of {} needs {} bytes of data from byte {data_start} (to byte {data_end}), and the file holds only {} bytes of data",
                    self.descr,
                    self.data_len(),
                    len - data_start
                ),
            ));
        }
        if len > data_end {
            return Err(trailing_error(
                &name,
                data_end,
                len - data_end,
                false,
                self.n,
            ));
        }
        Ok(if self.fortran_order {
            Box::new(FortranFileReader::new(
                file,
                name,
                self.width,
                self.big_endian,
                data_start,
                self.n,
            ))
        } else {
            Box::new(self.c_order(BufReader::new(file), name))
        })
    }

    /// The reader of a pipe or standard input. A Fortran-order array is read into memory
    /// whole (up to [`MAX_STREAM_FORTRAN_BYTES`]), and must end where the data does.
    fn stream_reader(
        &self,
        s: Box<dyn Read + Send>,
        name: PathBuf,
    ) -> Result<Box<dyn DirectionReader>, HatboxError> {
        if !self.fortran_order {
            return Ok(Box::new(
                self.c_order(BufReader::with_capacity(1 << 20, s), name),
            ));
        }
        let (shape, data_start, data_end) = (&self.shape, self.data_start, self.data_end);
        let data_len = self.data_len();
        if data_len > MAX_STREAM_FORTRAN_BYTES {
            return Err(HatboxError::input(
                &name,
                HEADER_PLACE.to_string(),
                format!(
                    "a Fortran-order array read from a pipe or standard input is held in memory whole, and shape {shape} of {} is {data_len} bytes, more than the limit of {MAX_STREAM_FORTRAN_BYTES}; write it in C order (np.ascontiguousarray) or to a regular file",
                    self.descr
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
            return Err(HatboxError::input(
                &name,
                format!("byte {}", data_start + got),
                format!(
                    "the file ends early: shape {shape} of {} needs {data_len} bytes of data from byte {data_start} (to byte {data_end})",
                    self.descr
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
                self.n,
            ));
        }
        let r = FortranMemReader::new(data, self.width, self.big_endian, self.n as usize);
        Ok(Box::new(r))
    }
}

#[cfg(test)]
mod tests;
