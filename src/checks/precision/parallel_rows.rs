//! How the precision sweep runs its rows in parallel: each row draws its own stream, so the
//! rows may run in any order on any thread; these keep their results in order, bound the
//! memory of the rows that hold their outputs, and count the rows done for a progress bar.

use crate::error::HatboxError;
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The rows of a sweep done so far, out of its total, told to the caller as each ends.
pub(super) struct RowProgress<'a> {
    done: AtomicUsize,
    total: usize,
    report: &'a (dyn Fn(usize, usize) + Sync),
}

impl<'a> RowProgress<'a> {
    /// None of `total` rows done yet; `report(done, total)` is called as each ends.
    pub(super) fn new(total: usize, report: &'a (dyn Fn(usize, usize) + Sync)) -> Self {
        RowProgress {
            done: AtomicUsize::new(0),
            total,
            report,
        }
    }

    /// Counts `row` as done, and passes it on.
    pub(super) fn row_done<T>(&self, row: T) -> T {
        let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        (self.report)(done, self.total);
        row
    }
}

/// The memory that the cone and lobe rows running at once may hold between them: each holds
/// 16 bytes an output (its `w` and its polar angle) until its KS test.
const HELD_OUTPUTS_BUDGET: usize = 512 << 20;

/// `row` of each of `jobs`, in order, each row holding `samples` outputs: in parallel, but at
/// most as many rows at once as [`HELD_OUTPUTS_BUDGET`] allows (at least one; a multiple of
/// the threads where it allows that many), so that the sweep's memory does not grow with the
/// thread count. The first error in order, as a serial loop would give.
pub(super) fn rows_holding_outputs<J: Sync, R: Send>(
    jobs: &[J],
    samples: usize,
    row: impl Fn(&J) -> Result<R, HatboxError> + Sync,
) -> Result<Vec<R>, HatboxError> {
    let threads = rayon::current_num_threads().max(1);
    let mut at_once = (HELD_OUTPUTS_BUDGET / (16 * samples.max(1))).max(1);
    if at_once >= threads {
        at_once -= at_once % threads;
    }
    let mut rows = Vec::with_capacity(jobs.len());
    for batch in jobs.chunks(at_once) {
        let made: Vec<Result<R, HatboxError>> = batch.par_iter().map(&row).collect();
        for r in made {
            rows.push(r?);
        }
    }
    Ok(rows)
}
