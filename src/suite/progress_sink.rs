//! The events a run reports as it goes, for a progress display to show. The runner calls a
//! [`ProgressSink`]; the terminal display that implements it lives above this layer, in
//! [`crate::progress`], so that data flows one way: suite -> plan -> checks -> results ->
//! report and progress.

use super::PlannedUnit;
use crate::results::{CheckResult, Results};

/// Receives the runner's events. `unit_advanced` may be called from any thread.
pub trait ProgressSink: Sync {
    /// Unit `index` of `total` begins.
    fn unit_started(&self, index: usize, total: usize, unit: &PlannedUnit);
    /// `done` samples of the unit's budget are finished.
    fn unit_advanced(&self, index: usize, done: u64);
    /// The unit's rows as gated so far (Holm over the units finished until now).
    fn unit_finished(
        &self,
        index: usize,
        total: usize,
        unit: &PlannedUnit,
        rows: &[CheckResult],
        seconds: f64,
    );
    /// After the last unit; the verdict itself is the caller's to print.
    fn run_finished(&self, results: &Results);
}

/// Says nothing (library use, tests).
pub struct Silent;

impl ProgressSink for Silent {
    fn unit_started(&self, _: usize, _: usize, _: &PlannedUnit) {}
    fn unit_advanced(&self, _: usize, _: u64) {}
    fn unit_finished(&self, _: usize, _: usize, _: &PlannedUnit, _: &[CheckResult], _: f64) {}
    fn run_finished(&self, _: &Results) {}
}
