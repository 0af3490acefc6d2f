//! Where the family's directions come from when a sampler does not make them: any reader of
//! directions in order, and the thread pool the family runs on.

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
