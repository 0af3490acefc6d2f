//! What changed between two runs: `hatbox diff OLD/results.json NEW/results.json`.
//!
//! Rows are matched by `id`, claims by their `id`. A row *holds* when it ran and passed (a
//! skipped row never holds). The diff lists:
//! - rows whose decision flipped: held before and not now (a regression), or the reverse;
//! - p-values that crossed their thresholds (`p < threshold` on one side only), with both;
//! - timings that moved beyond their measured noise: the two runs' intervals of the time per
//!   sample relative to the generator's own (`ratio_to_rng`, `[lo, hi]` over the timing rounds)
//!   do not overlap. The ratio, not the nanoseconds: a loaded machine slows sampler and
//!   baseline alike within a run (two runs of `suites/ci.toml` on one 2-core machine, with
//!   builds beside them, moved ns per sample by up to 20% with non-overlapping intervals);
//!   rows without a ratio fall back to `ns_per_sample`;
//! - claims whose verdict changed, rows only in one run, and the two run verdicts.
//!
//! A diff *regresses* when a row that held now does not, a row that held is gone, or the new
//! run's verdict is worse than `pass` where the old one passed: that is how CI compares a branch
//! with main, and `hatbox diff` exits 1.

use super::junit::escape;
use crate::atomic_file::write_atomic;
use crate::error::HatboxError;
use crate::results::{CheckResult, Outcome, Results, Verdict, SCHEMA};
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;

/// One row, as the diff shows it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RowSide {
    /// What happened: accept, reject or skipped.
    pub outcome: Outcome,
    /// Whether the outcome was the expected one.
    pub passed: bool,
    /// The row's p-value, if it has one.
    pub p_value: Option<f64>,
    /// The level it was held to, if any.
    pub threshold: Option<f64>,
}

impl RowSide {
    fn of(r: &CheckResult) -> RowSide {
        RowSide {
            outcome: r.outcome,
            passed: r.passed,
            p_value: r.p_value,
            threshold: r.threshold,
        }
    }

    /// Ran and passed.
    pub fn holds(&self) -> bool {
        self.passed && self.outcome != Outcome::Skipped
    }

    fn below_threshold(&self) -> Option<bool> {
        Some(self.p_value? < self.threshold?)
    }
}

/// A row in both runs whose decision or p-value side changed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RowChange {
    /// The row's `id` in both runs.
    pub id: String,
    /// The row in the earlier run.
    pub old: RowSide,
    /// The row in the later run.
    pub new: RowSide,
}

/// A timing row whose interval moved clear of the old one.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TimingChange {
    /// The timing row's `id`.
    pub id: String,
    /// `ratio_to_rng` or `ns_per_sample`.
    pub quantity: &'static str,
    /// `(median, lo, hi)`.
    pub old: (f64, f64, f64),
    /// The same in the later run.
    pub new: (f64, f64, f64),
    /// `new / old` medians.
    pub ratio: f64,
}

/// A claim whose verdict changed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ClaimChange {
    /// The claim's id, e.g. `C3`.
    pub id: String,
    /// Its verdict in the earlier run.
    pub old: String,
    /// Its verdict in the later run.
    pub new: String,
}

/// Everything that changed between two runs.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunDiff {
    /// The earlier run's verdict.
    pub old_verdict: Verdict,
    /// The later run's verdict.
    pub new_verdict: Verdict,
    /// Held before, not now.
    pub regressions: Vec<RowChange>,
    /// Did not hold before, holds now.
    pub fixes: Vec<RowChange>,
    /// Same decision, but the p-value is on the other side of its threshold (rows whose
    /// threshold is not their gate, or that were skipped on one side).
    pub crossed: Vec<RowChange>,
    /// Timing rows whose intervals moved clear of each other.
    pub timing: Vec<TimingChange>,
    /// Claims whose verdict changed.
    pub claims: Vec<ClaimChange>,
    /// Row ids only the earlier run has.
    pub only_old: Vec<String>,
    /// Row ids only the later run has.
    pub only_new: Vec<String>,
    /// Rows compared.
    pub rows_in_both: usize,
}

impl RunDiff {
    /// True when a gate that held no longer does (the exit code 1 of `hatbox diff`).
    pub fn regressed(&self) -> bool {
        !self.regressions.is_empty()
            || (self.old_verdict == Verdict::Pass && self.new_verdict != Verdict::Pass)
    }

    /// Nothing to report at all.
    pub fn is_empty(&self) -> bool {
        self.regressions.is_empty()
            && self.fixes.is_empty()
            && self.crossed.is_empty()
            && self.timing.is_empty()
            && self.claims.is_empty()
            && self.only_old.is_empty()
            && self.only_new.is_empty()
            && self.old_verdict == self.new_verdict
    }
}

/// Reads a results.json, refusing anything else with the file and what was expected.
pub fn load_results(path: &Path) -> Result<Results, HatboxError> {
    let text = std::fs::read_to_string(path).map_err(|error| HatboxError::Io {
        file: path.to_path_buf(),
        error,
    })?;
    let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| {
        HatboxError::input(
            path,
            format!("line {}, column {}", e.line(), e.column()),
            format!("not JSON: {e}"),
        )
    })?;
    if v.get("schema").and_then(|s| s.as_str()) != Some(SCHEMA) {
        return Err(HatboxError::input(
            path,
            "key 'schema'",
            format!("expected \"{SCHEMA}\" (a results.json that hatbox run writes)"),
        ));
    }
    serde_json::from_value(v)
        .map_err(|e| HatboxError::input(path, "its rows", format!("not {SCHEMA}: {e}")))
}

/// The timing quantity a row has, `(median, lo, hi)`: the ratio to the generator, else ns.
fn timing_interval(r: &CheckResult, quantity: &str) -> Option<(f64, f64, f64)> {
    let g = |k: &str| r.metrics.get(k).and_then(|v| v.as_f64());
    Some((
        g(quantity)?,
        g(&format!("{quantity}_lo"))?,
        g(&format!("{quantity}_hi"))?,
    ))
}

fn claim_word(v: crate::results::ClaimVerdict) -> String {
    serde_json::to_value(v)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default()
}

/// The diff of `new` against `old`.
pub fn diff(old: &Results, new: &Results) -> RunDiff {
    let old_rows: BTreeMap<&str, &CheckResult> =
        old.checks.iter().map(|r| (r.id.as_str(), r)).collect();
    let new_rows: BTreeMap<&str, &CheckResult> =
        new.checks.iter().map(|r| (r.id.as_str(), r)).collect();
    let mut d = RunDiff {
        old_verdict: old.verdict,
        new_verdict: new.verdict,
        regressions: Vec::new(),
        fixes: Vec::new(),
        crossed: Vec::new(),
        timing: Vec::new(),
        claims: Vec::new(),
        only_old: Vec::new(),
        only_new: Vec::new(),
        rows_in_both: 0,
    };
    for (id, o) in &old_rows {
        let Some(n) = new_rows.get(id) else {
            d.only_old.push(id.to_string());
            // A held row that is gone is evidence lost.
            if RowSide::of(o).holds() {
                d.regressions.push(RowChange {
                    id: id.to_string(),
                    old: RowSide::of(o),
                    new: RowSide {
                        outcome: Outcome::Skipped,
                        passed: false,
                        p_value: None,
                        threshold: None,
                    },
                });
            }
            continue;
        };
        d.rows_in_both += 1;
        let change = RowChange {
            id: id.to_string(),
            old: RowSide::of(o),
            new: RowSide::of(n),
        };
        match (change.old.holds(), change.new.holds()) {
            (true, false) => d.regressions.push(change),
            (false, true) => d.fixes.push(change),
            _ if change.old.below_threshold() != change.new.below_threshold() => {
                d.crossed.push(change)
            }
            _ => {}
        }
        let quantity = ["ratio_to_rng", "ns_per_sample"]
            .into_iter()
            .find(|q| timing_interval(o, q).is_some() && timing_interval(n, q).is_some());
        if let Some(q) = quantity {
            let (a, b) = (
                timing_interval(o, q).unwrap(),
                timing_interval(n, q).unwrap(),
            );
            if b.1 > a.2 || b.2 < a.1 {
                d.timing.push(TimingChange {
                    id: id.to_string(),
                    quantity: q,
                    old: a,
                    new: b,
                    ratio: b.0 / a.0,
                });
            }
        }
    }
    d.only_new = new_rows
        .keys()
        .filter(|id| !old_rows.contains_key(*id))
        .map(|id| id.to_string())
        .collect();
    for c in &old.claims {
        if let Some(n) = new.claims.iter().find(|n| n.id == c.id) {
            if n.verdict != c.verdict {
                d.claims.push(ClaimChange {
                    id: c.id.clone(),
                    old: claim_word(c.verdict),
                    new: claim_word(n.verdict),
                });
            }
        }
    }
    d
}

fn side_text(s: &RowSide) -> String {
    let p = match (s.p_value, s.threshold) {
        (Some(p), Some(t)) => format!(" p = {p:.3e} (threshold {t:.2e})"),
        (Some(p), None) => format!(" p = {p:.3e}"),
        _ => String::new(),
    };
    let word = match (s.outcome, s.holds()) {
        (Outcome::Skipped, _) => "skipped",
        (_, true) => "held",
        (_, false) => "failed",
    };
    format!("{word}{p}")
}

/// The diff as lines of text, most important first.
pub fn text(d: &RunDiff) -> Vec<String> {
    let mut out = vec![format!(
        "verdict: {} -> {}; {} rows in both runs, {} only in the old, {} only in the new",
        d.old_verdict.name(),
        d.new_verdict.name(),
        d.rows_in_both,
        d.only_old.len(),
        d.only_new.len()
    )];
    let rows = |title: &str, v: &[RowChange], out: &mut Vec<String>| {
        if !v.is_empty() {
            out.push(format!("{title} ({}):", v.len()));
            for c in v {
                out.push(format!(
                    "  {}: {} -> {}",
                    c.id,
                    side_text(&c.old),
                    side_text(&c.new)
                ));
            }
        }
    };
    rows(
        "regressions: held before, not now",
        &d.regressions,
        &mut out,
    );
    rows("fixed: hold now, did not before", &d.fixes, &mut out);
    rows(
        "p-values that crossed their threshold",
        &d.crossed,
        &mut out,
    );
    if !d.timing.is_empty() {
        out.push(format!(
            "timings that moved beyond their noise ({}):",
            d.timing.len()
        ));
        for t in &d.timing {
            let unit = if t.quantity == "ns_per_sample" {
                " ns/sample"
            } else {
                " x the generator's time"
            };
            out.push(format!(
                "  {}: {:.3} [{:.3}, {:.3}] -> {:.3} [{:.3}, {:.3}]{unit} ({:.2}x)",
                t.id, t.old.0, t.old.1, t.old.2, t.new.0, t.new.1, t.new.2, t.ratio
            ));
        }
    }
    for c in &d.claims {
        out.push(format!("claim {}: {} -> {}", c.id, c.old, c.new));
    }
    for id in &d.only_new {
        out.push(format!("new row: {id}"));
    }
    out.push(if d.regressed() {
        "REGRESSED: a gate that held no longer does".into()
    } else if d.is_empty() {
        "SAME: no decision, threshold crossing, timing or claim changed".into()
    } else {
        "NO REGRESSION: every gate that held still holds".into()
    });
    out
}

/// The diff as a page that works offline (no script, no network).
pub fn html(d: &RunDiff, old: &Path, new: &Path) -> String {
    let mut body = String::new();
    for line in text(d) {
        let class = if line.starts_with("REGRESSED") || line.starts_with("regressions") {
            " class=\"bad\""
        } else {
            ""
        };
        body.push_str(&format!("<li{class}>{}</li>\n", escape(&line)));
    }
    format!(
        "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>hatbox diff</title>\n\
         <style>body{{font-family:sans-serif;max-width:70em;margin:2em auto}}li{{font-family:monospace;white-space:pre-wrap}}.bad{{color:#b00020;font-weight:bold}}</style></head>\n\
         <body><h1>hatbox diff</h1><p>old: <code>{}</code><br>new: <code>{}</code></p><ul>\n{body}</ul></body></html>\n",
        escape(&old.display().to_string()),
        escape(&new.display().to_string())
    )
}

/// Writes `diff.json` and `diff.html` into `dir`.
pub fn write(dir: &Path, d: &RunDiff, old: &Path, new: &Path) -> Result<(), HatboxError> {
    super::prepare_dir(dir)?;
    let json = serde_json::to_string_pretty(d).map_err(|e| HatboxError::Invalid(e.to_string()))?;
    write_atomic(&dir.join("diff.json"), json.as_bytes())?;
    write_atomic(&dir.join("diff.html"), html(d, old, new).as_bytes())
}
