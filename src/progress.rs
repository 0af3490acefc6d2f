//! Progress of a run on stderr: a bar per unit at a terminal (indicatif), one plain line per
//! unit when stderr is not a terminal or `CI` is set. The only place library code writes to
//! the terminal.

use crate::results::{CheckResult, Outcome, Results, Verdict};
pub use crate::suite::progress_sink::{ProgressSink, Silent};
use crate::suite::PlannedUnit;
use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::{IsTerminal, Write};
use std::sync::Mutex;

/// The bars at a terminal, lines otherwise (or when `CI` is set).
pub fn for_stderr() -> Box<dyn ProgressSink> {
    if std::io::stderr().is_terminal() && std::env::var_os("CI").is_none() {
        Box::new(Bars::new())
    } else {
        Box::new(Lines)
    }
}

/// One line to stderr per finished unit.
pub struct Lines;

/// A short summary of a unit's rows: how many, skipped or not, the smallest p-value.
pub fn summarize(rows: &[CheckResult]) -> String {
    if rows.iter().all(|r| r.outcome == Outcome::Skipped) {
        let reason = rows
            .first()
            .and_then(|r| r.skip_reason())
            .unwrap_or("skipped");
        return format!("skipped: {reason}");
    }
    let failed = rows
        .iter()
        .filter(|r| crate::gate::counts(r) && !r.passed)
        .count();
    let min_p = rows
        .iter()
        .filter_map(|r| r.p_value)
        .fold(f64::INFINITY, f64::min);
    let mut s = format!("{} rows", rows.len());
    if min_p.is_finite() {
        s.push_str(&format!(", min p {min_p:.3e}"));
    }
    if failed > 0 {
        s.push_str(&format!(", {failed} failing so far"));
    }
    s
}

impl ProgressSink for Lines {
    fn unit_started(&self, _: usize, _: usize, _: &PlannedUnit) {}
    fn unit_advanced(&self, _: usize, _: u64) {}
    fn unit_finished(
        &self,
        index: usize,
        total: usize,
        unit: &PlannedUnit,
        rows: &[CheckResult],
        seconds: f64,
    ) {
        let w = total.to_string().len();
        let _ = writeln!(
            std::io::stderr().lock(),
            "[{:>w$}/{total}] {}: {} ({seconds:.2} s)",
            index + 1,
            unit.id,
            summarize(rows)
        );
    }
    /// The caller prints the verdict (`hatbox run` does, on stdout).
    fn run_finished(&self, _: &Results) {}
}

/// `verdict: pass (12 passed, 0 failed, 1 skipped)`.
pub fn verdict_line(results: &Results) -> String {
    let counted = results.checks.iter().filter(|r| crate::gate::counts(r));
    let (mut passed, mut failed) = (0, 0);
    for r in counted {
        if r.passed {
            passed += 1;
        } else {
            failed += 1;
        }
    }
    let skipped = results
        .checks
        .iter()
        .filter(|r| r.outcome == Outcome::Skipped)
        .count();
    format!(
        "verdict: {} ({passed} passed, {failed} failed, {skipped} skipped)",
        match results.verdict {
            Verdict::Pass => "pass",
            Verdict::Fail => "FAIL",
            Verdict::Inconclusive => "INCONCLUSIVE",
            Verdict::Incomplete => "INCOMPLETE",
        }
    )
}

/// A bar per unit, kept on screen when it finishes.
pub(crate) struct Bars {
    multi: MultiProgress,
    bars: Mutex<Vec<(usize, ProgressBar)>>,
}

impl Bars {
    pub fn new() -> Bars {
        Bars {
            multi: MultiProgress::with_draw_target(ProgressDrawTarget::stderr()),
            bars: Mutex::new(Vec::new()),
        }
    }

    fn bar(&self, index: usize) -> Option<ProgressBar> {
        let bars = self.bars.lock().ok()?;
        bars.iter()
            .find(|(i, _)| *i == index)
            .map(|(_, b)| b.clone())
    }
}

impl Default for Bars {
    fn default() -> Self {
        Bars::new()
    }
}

impl ProgressSink for Bars {
    fn unit_started(&self, index: usize, total: usize, unit: &PlannedUnit) {
        let style = ProgressStyle::with_template(
            "{prefix} [{bar:30}] {percent:>3}% {elapsed_precise} {wide_msg}",
        )
        .map(|s| s.progress_chars("=> "))
        .unwrap_or_else(|_| ProgressStyle::default_bar());
        let bar = self.multi.add(ProgressBar::new(unit.samples.max(1)));
        bar.set_style(style);
        bar.set_prefix(format!("[{}/{total}]", index + 1));
        bar.set_message(format!("{} (est. {:.1} s)", unit.id, unit.estimate_seconds));
        if let Ok(mut bars) = self.bars.lock() {
            bars.push((index, bar));
        }
    }
    fn unit_advanced(&self, index: usize, done: u64) {
        if let Some(b) = self.bar(index) {
            b.set_position(done);
        }
    }
    fn unit_finished(
        &self,
        index: usize,
        _total: usize,
        unit: &PlannedUnit,
        rows: &[CheckResult],
        seconds: f64,
    ) {
        if let Some(b) = self.bar(index) {
            b.set_position(unit.samples.max(1));
            b.finish_with_message(format!("{}: {} ({seconds:.2} s)", unit.id, summarize(rows)));
        }
    }
    fn run_finished(&self, _: &Results) {}
}
