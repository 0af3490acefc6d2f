//! Text directions, three numbers a line, in lines of at most [`MAX_TEXT_LINE`] bytes, and
//! the precision they are judged in, told from their digits.

use super::{Source, StoredPrecision};
use crate::checks::uniformity::DirectionReader;
use crate::error::HatboxError;
use crate::geometry::Vec3;
use std::io::{BufRead, BufReader, Read, Seek};
use std::path::PathBuf;

/// The longest text line accepted (4096 bytes, not counting its line ending): three numbers
/// need under 100. A longer one (a file without newlines, a binary file read as text) is
/// refused with its line number and byte offset rather than buffered whole.
pub(crate) const MAX_TEXT_LINE: usize = 4096;

/// Text whose numbers all have at most this many significant digits (9, enough to
/// round-trip any f32, as `%.9g` or f32's shortest form prints) is judged as f32 data, at
/// the f32 unit-norm tolerance (1e-5); text with any longer number as f64 (1e-10). Rounding
/// a unit vector to 9 digits moves its norm by up to about 1e-9, so 9-digit text could not
/// meet the f64 tolerance however it was made.
pub(crate) const F32_TEXT_DIGITS: usize = 9;

/// Text from a regular file is scanned whole for its precision before it is read; text from
/// a pipe or standard input is judged by its first 16 MiB (about 400000 directions), held in
/// memory, or by all of it when it is shorter.
pub(crate) const TEXT_PRECISION_LOOKAHEAD: usize = 16 << 20;

/// The significant digits of a decimal number as written: the digits of its mantissa
/// without leading zeros (trailing zeros count: `1.000` has 4). 0 for words such as `nan`.
pub(crate) fn significant_digits(token: &str) -> usize {
    let t = token.trim_start_matches(['+', '-']);
    let mantissa = t.split(['e', 'E']).next().unwrap_or("");
    if !mantissa.bytes().all(|b| b.is_ascii_digit() || b == b'.') {
        return 0;
    }
    mantissa
        .bytes()
        .filter(u8::is_ascii_digit)
        .skip_while(|&b| b == b'0')
        .count()
}

fn fields(t: &str) -> impl Iterator<Item = &str> {
    t.split(|c: char| c.is_whitespace() || c == ',')
        .filter(|s| !s.is_empty())
}

/// Lines of at most [`MAX_TEXT_LINE`] bytes, with their numbers and byte offsets.
struct Lines<R> {
    source: R,
    file: PathBuf,
    /// Number of the last line returned (1-based).
    line: u64,
    /// Byte offset of the next line.
    offset: u64,
    buf: Vec<u8>,
}

impl<R: BufRead> Lines<R> {
    fn new(source: R, file: PathBuf) -> Self {
        Lines {
            source,
            file,
            line: 0,
            offset: 0,
            buf: Vec::new(),
        }
    }

    /// The next line, without its line ending, or None at the end.
    fn next_line(&mut self) -> Result<Option<&str>, HatboxError> {
        self.buf.clear();
        let start = self.offset;
        let mut ended = false;
        loop {
            let avail = match self.source.fill_buf() {
                Ok(a) => a,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                Err(e) => {
                    return Err(HatboxError::Io {
                        file: self.file.clone(),
                        error: e,
                    })
                }
            };
            if avail.is_empty() {
                break;
            }
            let (piece, used) = match avail.iter().position(|&b| b == b'\n') {
                Some(i) => {
                    ended = true;
                    (&avail[..i], i + 1)
                }
                None => (avail, avail.len()),
            };
            if self.buf.len() + piece.len() > MAX_TEXT_LINE + 1 {
                return Err(HatboxError::input(
                    &self.file,
                    format!("line {} (byte {start})", self.line + 1),
                    format!(
                        "the line is longer than {MAX_TEXT_LINE} bytes; expected three numbers a line (is this text with line breaks?)"
                    ),
                ));
            }
            self.buf.extend_from_slice(piece);
            self.source.consume(used);
            self.offset += used as u64;
            if ended {
                break;
            }
        }
        if !ended && self.buf.is_empty() {
            return Ok(None);
        }
        self.line += 1;
        if self.buf.last() == Some(&b'\r') {
            self.buf.pop();
        }
        if self.buf.len() > MAX_TEXT_LINE {
            return Err(HatboxError::input(
                &self.file,
                format!("line {} (byte {start})", self.line),
                format!(
                    "the line is longer than {MAX_TEXT_LINE} bytes; expected three numbers a line (is this text with line breaks?)"
                ),
            ));
        }
        let mut bytes = &self.buf[..];
        if self.line == 1 {
            // A UTF-8 byte order mark, as some editors and Python's "utf-8-sig" write.
            bytes = bytes.strip_prefix(b"\xef\xbb\xbf").unwrap_or(bytes);
        }
        match std::str::from_utf8(bytes) {
            Ok(s) => Ok(Some(s)),
            Err(e) => {
                let at = start + (self.buf.len() - bytes.len() + e.valid_up_to()) as u64;
                Err(HatboxError::input(
                    &self.file,
                    format!("line {} (byte {at})", self.line),
                    "not UTF-8 text; expected three decimal numbers a line",
                ))
            }
        }
    }
}

/// The most significant digits of any number in the text, read to its end.
fn max_digits(lines: &mut Lines<impl BufRead>) -> Result<usize, HatboxError> {
    let mut most = 0;
    while let Some(l) = lines.next_line()? {
        let t = l.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        for f in fields(t) {
            most = most.max(significant_digits(f));
        }
    }
    Ok(most)
}

fn precision_of(digits: usize) -> StoredPrecision {
    if digits <= F32_TEXT_DIGITS {
        StoredPrecision::F32
    } else {
        StoredPrecision::F64
    }
}

/// Opens text directions and tells their precision (see [`F32_TEXT_DIGITS`]).
pub(crate) fn open_text(
    source: Source,
    name: PathBuf,
) -> Result<(Box<dyn DirectionReader>, StoredPrecision), HatboxError> {
    let io = |e| HatboxError::Io {
        file: name.clone(),
        error: e,
    };
    match source {
        Source::File { mut file, .. } => {
            let digits = max_digits(&mut Lines::new(
                BufReader::with_capacity(1 << 20, &file),
                name.clone(),
            ))?;
            file.rewind().map_err(io)?;
            let reader = TextReader {
                lines: Lines::new(BufReader::with_capacity(1 << 20, file), name.clone()),
                file: name,
                columns: None,
                pdfs: Vec::new(),
            };
            Ok((Box::new(reader), precision_of(digits)))
        }
        Source::Stream(mut s) => {
            let mut ahead = Vec::new();
            (&mut s)
                .take(TEXT_PRECISION_LOOKAHEAD as u64)
                .read_to_end(&mut ahead)
                .map_err(io)?;
            // Whole lines only, unless the stream ended within the lookahead.
            let whole = if ahead.len() < TEXT_PRECISION_LOOKAHEAD {
                ahead.len()
            } else {
                ahead.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1)
            };
            // Errors in the lookahead (a long line) are left to the reader, which names the
            // line; a line cut by the lookahead's end is not scanned.
            let digits = max_digits(&mut Lines::new(&ahead[..whole], name.clone())).unwrap_or(0);
            let source: Box<dyn Read + Send> = Box::new(std::io::Cursor::new(ahead).chain(s));
            let reader = TextReader {
                lines: Lines::new(BufReader::with_capacity(1 << 20, source), name.clone()),
                file: name,
                columns: None,
                pdfs: Vec::new(),
            };
            Ok((Box::new(reader), precision_of(digits)))
        }
    }
}

/// Text, three numbers a line, or four (a direction and its reported pdf) on every line when
/// the first holds four.
struct TextReader<R> {
    lines: Lines<R>,
    file: PathBuf,
    /// Told by the first data line: 3 or 4.
    columns: Option<usize>,
    pdfs: Vec<f64>,
}

impl<R: BufRead + Send> DirectionReader for TextReader<R> {
    fn read(&mut self, out: &mut Vec<Vec3<f64>>, max: usize) -> Result<usize, HatboxError> {
        let mut count = 0;
        while count < max {
            let line = self.lines.line + 1;
            let Some(l) = self.lines.next_line()? else {
                break;
            };
            let t = l.trim();
            if t.is_empty() || t.starts_with('#') {
                continue;
            }
            let columns = self.columns;
            let bad = || {
                let want = match columns {
                    Some(4) => "four numbers (x y z pdf), as on the first line",
                    _ => "three numbers (x y z)",
                };
                HatboxError::input(
                    &self.file,
                    format!("line {line}"),
                    format!("expected {want}, found '{}'", clip(t)),
                )
            };
            let mut v = [0.0; 4];
            let mut k = 0;
            for f in fields(t) {
                if k == 4 || (k == 3 && columns == Some(3)) {
                    return Err(bad());
                }
                v[k] = f.parse::<f64>().map_err(|_| bad())?;
                k += 1;
            }
            match (columns, k) {
                (None, 3 | 4) => self.columns = Some(k),
                (Some(c), _) if c == k => {}
                _ => return Err(bad()),
            }
            out.push([v[0], v[1], v[2]]);
            if k == 4 {
                self.pdfs.push(v[3]);
            }
            count += 1;
        }
        Ok(count)
    }

    fn columns(&self) -> usize {
        self.columns.unwrap_or(3)
    }

    fn take_reported_pdfs(&mut self, out: &mut Vec<f64>) {
        out.append(&mut self.pdfs);
    }
}

/// At most 60 characters, with control characters shown escaped.
fn clip(s: &str) -> String {
    let shown: String = s.chars().take(60).flat_map(char::escape_debug).collect();
    if s.chars().count() > 60 {
        format!("{shown}...")
    } else {
        shown
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::super::*;
    use super::*;

    #[test]
    fn text_lines_and_errors() {
        let p = temp("ok.txt", b"# header\n0 0 1\n\n1,0,0\r\n 0\t1 0 ");
        assert_eq!(
            read_all(&p, SampleFormat::Text).unwrap(),
            vec![[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
        );
        let p = temp("bad.txt", b"0 0 1\n0 0\n");
        let e = read_all(&p, SampleFormat::Text).unwrap_err().to_string();
        assert!(e.contains("line 2") && e.contains("three numbers"), "{e}");
        // Four numbers on the first line: every line is a direction and its reported pdf.
        let p = temp("four.txt", b"0 0 1 5\n1 0 0 6\n");
        assert_eq!(read_all(&p, SampleFormat::Text).unwrap().len(), 2);
        let p = temp("four_then_three.txt", b"0 0 1 5\n0 0 1\n");
        let e = read_all(&p, SampleFormat::Text).unwrap_err().to_string();
        assert!(e.contains("line 2") && e.contains("four numbers"), "{e}");
        let p = temp("five.txt", b"0 0 1 5 6\n");
        let e = read_all(&p, SampleFormat::Text).unwrap_err().to_string();
        assert!(e.contains("line 1") && e.contains("three numbers"), "{e}");
        let p = temp("nan.txt", b"0 0 x1\n");
        assert!(read_all(&p, SampleFormat::Text).is_err());
        let p = temp("bom.txt", b"\xef\xbb\xbf0 0 1\n");
        assert_eq!(
            read_all(&p, SampleFormat::Text).unwrap(),
            vec![[0.0, 0.0, 1.0]]
        );
        let p = temp("latin1.txt", b"0 0 1\n0 0 \xe91\n");
        let e = read_all(&p, SampleFormat::Text).unwrap_err().to_string();
        assert!(e.contains("line 2 (byte 10)") && e.contains("UTF-8"), "{e}");
    }

    #[test]
    fn text_lines_are_capped() {
        // No newline at all: refused at line 1, not buffered whole.
        let p = temp("long.txt", &vec![b'1'; 100_000]);
        let e = read_all(&p, SampleFormat::Text).unwrap_err().to_string();
        assert!(
            e.contains("line 1 (byte 0)") && e.contains("4096 bytes"),
            "{e}"
        );
        let mut bytes = b"0 0 1\n# ok\n".to_vec();
        bytes.extend(vec![b' '; MAX_TEXT_LINE + 1]);
        bytes.push(b'\n');
        let p = temp("long3.txt", &bytes);
        let e = read_all(&p, SampleFormat::Text).unwrap_err().to_string();
        assert!(e.contains("line 3 (byte 11)"), "{e}");
        // Exactly the cap, with a CRLF ending, is accepted.
        let mut line = b"0 0 1".to_vec();
        line.resize(MAX_TEXT_LINE, b' ');
        line.extend(b"\r\n");
        let p = temp("cap.txt", &line);
        assert_eq!(read_all(&p, SampleFormat::Text).unwrap().len(), 1);
    }

    #[test]
    fn significant_digits_as_written() {
        for (t, d) in [
            ("0.577350259", 9),
            ("-5.77350259e-01", 9),
            ("0.57735026918962573", 17),
            ("1", 1),
            ("1.000", 4),
            ("0", 0),
            ("-0.0", 0),
            ("1e-300", 1),
            ("nan", 0),
            ("inf", 0),
            ("+0.000123", 3),
        ] {
            assert_eq!(significant_digits(t), d, "{t}");
        }
    }

    fn unit_f32(i: u32) -> [f32; 3] {
        let z = 1.0 - 2.0 * ((i as f64 + 0.5) / 1000.0);
        let phi = i as f64 * 2.399_963_229_728_653;
        let r = (1.0 - z * z).sqrt();
        let v = [r * phi.cos(), r * phi.sin(), z];
        let v32 = v.map(|x| x as f32);
        let n = v32.iter().map(|&x| (x as f64).powi(2)).sum::<f64>().sqrt();
        v32.map(|x| (x as f64 / n) as f32)
    }

    #[test]
    fn text_precision_is_told_from_the_digits() {
        let mut s9 = String::new();
        let mut s17 = String::new();
        for i in 0..1000 {
            let v = unit_f32(i);
            s9 += &format!("{:.8e} {:.8e} {:.8e}\n", v[0], v[1], v[2]);
            let w = v.map(|x| x as f64 * (1.0 + 1e-9));
            s17 += &format!("{:.16e} {:.16e} {:.16e}\n", w[0], w[1], w[2]);
        }
        let p = temp("f32.txt", s9.as_bytes());
        assert_eq!(
            open_samples(&p, SampleFormat::Text).unwrap().1,
            StoredPrecision::F32
        );
        let p = temp("f64.txt", s17.as_bytes());
        assert_eq!(
            open_samples(&p, SampleFormat::Text).unwrap().1,
            StoredPrecision::F64
        );
        // A stream: told from its lookahead.
        let s: Box<dyn Read + Send> = Box::new(std::io::Cursor::new(s9.into_bytes()));
        let (_, prec) = open_text(Source::Stream(s), "<stdin>".into()).unwrap();
        assert_eq!(prec, StoredPrecision::F32);
        let s: Box<dyn Read + Send> = Box::new(std::io::Cursor::new(s17.into_bytes()));
        let (_, prec) = open_text(Source::Stream(s), "<stdin>".into()).unwrap();
        assert_eq!(prec, StoredPrecision::F64);
    }
}
