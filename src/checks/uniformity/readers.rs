//! Where the family's directions come from when a sampler does not make them: any reader of
//! directions in order, how the family reads it, and the thread pool the family runs on.

use super::{FamilyData, UniformityFamily, CHUNK};
use crate::checks::binning::ReadAhead;
use crate::error::HatboxError;
use crate::geometry::Vec3;

/// A source of directions read in order (a file, a pipe, another program's buffer).
pub trait DirectionReader: Send {
    /// Appends up to `max` directions to `out`; returns how many (0 at the end).
    fn read(&mut self, out: &mut Vec<Vec3<f64>>, max: usize) -> Result<usize, HatboxError>;

    /// Numbers a record holds: 3 for a direction, 4 for a direction and the pdf its sampler
    /// reported for it.
    fn columns(&self) -> usize {
        3
    }

    /// Moves into `out` the reported pdfs of the records read so far and not yet taken, in
    /// order (nothing for a reader of 3 columns).
    fn take_reported_pdfs(&mut self, _out: &mut Vec<f64>) {}
}

/// Chunks per wave of a file: two waves are in memory (one counted, the next being read),
/// 2 x 16 x 1.5 MB.
const READ_WAVE: usize = 16;

/// Chunks of directions read from a file, in stream order.
type Wave = Vec<Vec<Vec3<f64>>>;

/// Reads up to [`READ_WAVE`] chunks of `reader` into the buffers of `spare` (new ones when
/// it runs out); true when the reader is exhausted, which a short chunk shows.
fn read_wave(
    reader: &mut dyn DirectionReader,
    spare: &mut Wave,
) -> Result<(Wave, bool), HatboxError> {
    let mut wave = Vec::with_capacity(READ_WAVE);
    while wave.len() < READ_WAVE {
        let mut buf = spare.pop().unwrap_or_else(|| Vec::with_capacity(CHUNK));
        buf.clear();
        let got = reader.read(&mut buf, CHUNK)?;
        if got == 0 {
            return Ok((wave, true));
        }
        wave.push(buf);
        if got < CHUNK {
            return Ok((wave, true));
        }
    }
    Ok((wave, false))
}

impl UniformityFamily {
    /// Runs the family over directions read from `reader`, [`CHUNK`] at a time, until it is
    /// exhausted. Reading is sequential and overlaps the counting: while one wave of
    /// [`READ_WAVE`] chunks is processed in parallel, the next is read into the buffers of
    /// the one before, so the reader's time hides behind the tests' and no wave faults in
    /// fresh pages. Which chunk holds which directions, and so every result, is as if the
    /// file were read whole first.
    pub fn run_reader(
        &self,
        reader: &mut dyn DirectionReader,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<FamilyData, HatboxError> {
        let mut data = self.empty_data();
        let mut spare = Vec::new();
        let (mut wave, mut last) = read_wave(reader, &mut spare)?;
        let (mut k0, mut done) = (0u64, 0u64);
        while !wave.is_empty() {
            let k1 = k0 + wave.len() as u64;
            done += wave.iter().map(|c| c.len() as u64).sum::<u64>();
            let source = ReadAhead { k0, wave };
            let (next, ()) = rayon::join(
                || {
                    if last {
                        Ok((Vec::new(), true))
                    } else {
                        read_wave(reader, &mut spare)
                    }
                },
                || self.run_wave(&mut data, &source, k0..k1),
            );
            progress(done);
            spare = source.wave;
            (wave, last) = next?;
            k0 = k1;
        }
        Ok(data)
    }
}

/// Directions from any iterator, for the library API.
pub struct IterReader<I>(pub I);

impl<I: Iterator<Item = Vec3<f64>> + Send> DirectionReader for IterReader<I> {
    fn read(&mut self, out: &mut Vec<Vec3<f64>>, max: usize) -> Result<usize, HatboxError> {
        let before = out.len();
        out.extend(self.0.by_ref().take(max));
        Ok(out.len() - before)
    }
}

/// The most worker threads a run may ask for: far more than any machine's cores, and few
/// enough that starting them cannot exhaust memory or the process limit.
pub const MAX_THREADS: usize = 1024;

/// Runs `f` on a rayon pool of `threads` threads (all cores when `None`); more than
/// [`MAX_THREADS`] is an error.
pub fn with_threads<T: Send>(
    threads: Option<usize>,
    f: impl FnOnce() -> T + Send,
) -> Result<T, HatboxError> {
    match threads {
        None => Ok(f()),
        Some(0) => Err(HatboxError::Invalid("--threads must be at least 1".into())),
        Some(t) if t > MAX_THREADS => Err(HatboxError::Invalid(format!(
            "--threads must be at most {MAX_THREADS}, got {t}"
        ))),
        Some(t) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .map_err(|e| HatboxError::Invalid(format!("cannot start {t} threads: {e}")))?;
            Ok(pool.install(f))
        }
    }
}
