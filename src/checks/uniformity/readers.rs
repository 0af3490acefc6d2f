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

/// Chunks per wave of a file for the uniformity family: two waves are in memory (one
/// counted, the next being read), 2 x 16 x 1.5 MB.
const READ_WAVE: usize = 16;
const _: () = assert!((READ_WAVE * CHUNK) as u64 <= super::WAVE_DIRECTIONS);

/// Chunks of directions read from a file, in stream order.
type Wave = Vec<Vec<Vec3<f64>>>;

/// Reads up to `chunks` chunks of `reader` into the buffers of `spare` (new ones when it
/// runs out); true when the reader is exhausted, which a short chunk shows (chunk `k` must
/// start at direction `k CHUNK`).
fn read_wave(
    reader: &mut dyn DirectionReader,
    chunks: usize,
    spare: &mut Wave,
) -> Result<(Wave, bool), HatboxError> {
    let mut wave = Vec::with_capacity(chunks);
    while wave.len() < chunks {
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

/// Hands every wave of `reader` to `count`, in order, until the reader is exhausted: waves of
/// 2, 4, 8, ... chunks, then `chunks` chunks each. Reading is sequential and overlaps the
/// counting: while `count` processes one wave (in parallel, as the engine does), the next is
/// read into the buffers of the one before, so the reader's time hides behind the tests' and
/// a full-size wave faults in no fresh pages.
/// Which chunk holds which directions, and so every result, is as if the file were read
/// whole first. A read error ends the run with that error.
pub(crate) fn for_each_wave(
    reader: &mut dyn DirectionReader,
    chunks: usize,
    mut count: impl FnMut(&ReadAhead) + Send,
) -> Result<(), HatboxError> {
    let mut spare = Vec::new();
    // Nothing is counted until the first wave is in, so the waves start at two chunks and
    // double up to `chunks`: each wave is read while the one before, half its size, is
    // counted, which takes longer than reading.
    let mut size = chunks.min(2);
    let (mut wave, mut last) = read_wave(reader, size, &mut spare)?;
    let mut k0 = 0u64;
    while !wave.is_empty() {
        let k1 = k0 + wave.len() as u64;
        let source = ReadAhead { k0, wave };
        size = (2 * size).min(chunks);
        let (next, ()) = rayon::join(
            || {
                if last {
                    Ok((Vec::new(), true))
                } else {
                    read_wave(reader, size, &mut spare)
                }
            },
            || count(&source),
        );
        spare = source.wave;
        (wave, last) = next?;
        k0 = k1;
    }
    Ok(())
}

impl UniformityFamily {
    /// Runs the family over directions read from `reader`, [`CHUNK`] at a time, until it is
    /// exhausted, up to 16 chunks a wave; the next wave is read while one is counted, and the
    /// results are those of reading the whole file first. `progress` is told how many
    /// directions are done.
    pub fn run_reader(
        &self,
        reader: &mut dyn DirectionReader,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<FamilyData, HatboxError> {
        let mut data = self.empty_data();
        let spares = super::chunk::WaveSpares::default();
        let mut done = 0u64;
        for_each_wave(reader, READ_WAVE, |source| {
            self.run_wave(&mut data, source, source.chunks(), &spares);
            done += source.wave.iter().map(|c| c.len() as u64).sum::<u64>();
            progress(done);
        })?;
        Ok(data)
    }
}

/// A reader whose reported pdfs are dropped as they come, for a pass that tests only the
/// directions.
pub(crate) struct DirectionsOnly<'a> {
    inner: &'a mut dyn DirectionReader,
    pdfs: Vec<f64>,
}

impl<'a> DirectionsOnly<'a> {
    /// `inner`, its pdfs dropped.
    pub(crate) fn new(inner: &'a mut dyn DirectionReader) -> DirectionsOnly<'a> {
        DirectionsOnly {
            inner,
            pdfs: Vec::new(),
        }
    }
}

impl DirectionReader for DirectionsOnly<'_> {
    fn read(&mut self, out: &mut Vec<Vec3<f64>>, max: usize) -> Result<usize, HatboxError> {
        let got = self.inner.read(out, max)?;
        self.inner.take_reported_pdfs(&mut self.pdfs);
        self.pdfs.clear();
        Ok(got)
    }

    fn columns(&self) -> usize {
        self.inner.columns()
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
