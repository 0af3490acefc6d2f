//! index.html: one self-contained page (inline style and script, no network) that opens from
//! disk or a CI artifact. From the top: the verdict, what failed, one card per claim (verdict,
//! deciding figure, one picture), the run-wide charts, then every unit folded with its
//! sortable, filterable table, its plots (PNG files in the same directory) and an interactive
//! sphere of each binned field. `index.html#selftest` runs the page's own check of its tables,
//! spheres and charts (`report.js`) and writes the result into `#selftest-result`.

#[warn(missing_docs)]
mod cards;
#[warn(missing_docs)]
mod charts;
#[warn(missing_docs)]
mod sphere;
#[warn(missing_docs)]
mod svg;
#[warn(missing_docs)]
mod tables;

use super::junit::escape;
use super::PlotFile;
use crate::atomic_file::write_atomic;
use crate::error::HatboxError;
use crate::gate;
use crate::results::UnitArtifact;
use crate::results::{CheckResult, Expect, Results, Verdict};
use std::fmt::Write as _;
use std::path::Path;

/// The file name of the page.
pub const FILE: &str = "index.html";

const STYLE: &str = include_str!("html/style.css");
const SCRIPT: &str = include_str!("html/report.js");

/// What the page is made from.
pub struct Page<'a> {
    /// The run.
    pub results: &'a Results,
    /// The PNG files written beside the page.
    pub plots: &'a [PlotFile],
    /// The plot data of the units (for the charts and spheres drawn in the page).
    pub artifacts: &'a [UnitArtifact],
    /// The PNGs already on the page: each is shown once (a card's picture is not repeated in
    /// its unit's section).
    shown: std::cell::RefCell<std::collections::BTreeSet<String>>,
}

impl Page<'_> {
    /// The suite's units (first segment of the row ids), in the order of the run.
    fn units(&self) -> Vec<&str> {
        let mut seen = std::collections::BTreeSet::new();
        self.results
            .checks
            .iter()
            .map(|r| unit_of(&r.id))
            .filter(|u| seen.insert(*u))
            .collect()
    }

    /// The rows of a unit.
    fn rows_of(&self, unit: &str) -> Vec<&CheckResult> {
        self.results
            .checks
            .iter()
            .filter(|r| unit_of(&r.id) == unit)
            .collect()
    }

    /// An `<img>` of a PNG of the report, if it was drawn.
    fn img(&self, file: &str) -> String {
        if !self.shown.borrow_mut().insert(file.to_string()) {
            return String::new();
        }
        match self.plots.iter().find(|p| p.file == file) {
            Some(p) if p.error.is_none() => format!(
                "<figure><img src=\"{}\" alt=\"{}\" width=\"960\" height=\"540\"><figcaption>{}</figcaption></figure>",
                escape(&p.file),
                escape(&p.caption),
                escape(&p.caption)
            ),
            _ => String::new(),
        }
    }

    fn figure(&self, s: &mut String, p: &PlotFile) {
        match &p.error {
            None if self.shown.borrow().contains(&p.file) => {
                let _ = write!(
                    s,
                    "<p class=\"s-info\">{}: shown in its card above.</p>",
                    escape(&p.caption)
                );
            }
            None => s.push_str(&self.img(&p.file)),
            Some(e) => {
                let _ = write!(
                    s,
                    "<p class=\"warn\">Plot {} could not be drawn: {}</p>",
                    escape(&p.file),
                    escape(e)
                );
            }
        }
        s.push('\n');
    }
}

/// The unit of a row id or unit id: its first segment.
fn unit_of(id: &str) -> &str {
    id.split('/').next().unwrap_or(id)
}

/// An HTML id for a unit's section.
fn anchor(unit: &str) -> String {
    format!(
        "unit-{}",
        unit.chars()
            .map(|c| if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            })
            .collect::<String>()
    )
}

/// A figure of a row, read from its metrics.
fn metric(r: &CheckResult, key: &str) -> Option<f64> {
    r.metrics.get(key).and_then(|v| v.as_f64())
}

fn num(v: Option<f64>) -> String {
    match v {
        None => "-".into(),
        Some(0.0) => "0".into(),
        Some(x) if (1e-3..1e6).contains(&x.abs()) => format!("{x:.4}"),
        Some(x) => format!("{x:.3e}"),
    }
}

fn p_cell(r: &CheckResult) -> String {
    match r.p_value {
        Some(p) if r.p_value_is_bound => format!("&lt; {p:.0e}"),
        p => num(p),
    }
}

fn word(e: Expect) -> &'static str {
    match e {
        Expect::Accept => "accept",
        Expect::Reject => "reject",
    }
}

fn precision(r: &CheckResult) -> &str {
    r.metrics
        .get("precision")
        .and_then(|v| v.as_str())
        .unwrap_or("")
}

/// The metrics a reader wants to see, as `key = value`.
fn metrics_text(r: &CheckResult) -> String {
    r.metrics
        .iter()
        .filter(|(k, _)| {
            !matches!(
                k.as_str(),
                gate::FAMILY | "precision" | gate::REJECTED_BY | crate::results::SKIP_REASON
            )
        })
        .map(|(k, v)| match v.as_f64() {
            Some(x) => format!("{k} = {}", num(Some(x))),
            None => format!("{k} = {v}"),
        })
        .collect::<Vec<_>>()
        .join("; ")
}

fn header(s: &mut String, results: &Results) {
    let counted: Vec<&CheckResult> = results.checks.iter().filter(|r| gate::counts(r)).collect();
    let failed = counted.iter().filter(|r| !r.passed).count();
    let skipped = results
        .checks
        .iter()
        .filter(|r| r.outcome == crate::results::Outcome::Skipped)
        .count();
    let holm_m = counted.iter().filter(|r| r.p_value.is_some()).count();
    let (class, verdict) = match results.verdict {
        Verdict::Pass => ("pass", "PASS"),
        Verdict::Fail => ("fail", "FAIL"),
        Verdict::Inconclusive => ("fail", "INCONCLUSIVE"),
        Verdict::Incomplete => ("incomplete", "INCOMPLETE"),
    };
    let _ = write!(
        s,
        "<header class=\"{class}\"><h1>{verdict}: suite {}</h1><p>{} rows passed, {failed} failed, {skipped} skipped. Holm over {holm_m} p-values at family-wise alpha = {}; seed {}.",
        escape(&results.suite),
        counted.len() - failed,
        results.alpha,
        results.seed
    );
    if let Some(run) = &results.run {
        let _ = write!(
            s,
            " Scale {}, {} threads, {:.1} s.",
            run.scale, run.threads, run.seconds
        );
        if let Some(only) = &run.only {
            let _ = write!(s, " Only <code>{}</code>.", escape(only));
        }
        if !run.complete {
            let _ = write!(
                s,
                " <span class=\"warn\">Incomplete: {} of {} units ran; this is not a verdict.</span>",
                run.units_done, run.units_planned
            );
        }
    }
    let _ = writeln!(s, "</p></header>");
    if let Some(d) = results.run.as_ref().and_then(|r| r.description.as_ref()) {
        let _ = writeln!(s, "<p>{}</p>", escape(d));
    }
}

/// The charts of the whole run, then the PNG versions of the run-wide plots, folded.
fn run_charts(s: &mut String, page: &Page<'_>) {
    let charts: Vec<String> = [
        charts::timing(page.results, "chart-timing"),
        charts::other_timing(page.results, "chart-other-timing"),
        charts::samples_to_reject(page.results, "chart-samples-to-reject"),
        charts::p_value_qq(page.results, "chart-p-values"),
    ]
    .into_iter()
    .flatten()
    .collect();
    let pngs: Vec<&PlotFile> = page.plots.iter().filter(|p| p.unit_id.is_empty()).collect();
    if charts.is_empty() && pngs.is_empty() {
        return;
    }
    let _ = writeln!(s, "<h2>The whole run</h2>");
    for c in charts {
        let _ = writeln!(s, "{c}");
    }
    if !pngs.is_empty() {
        let _ = writeln!(
            s,
            "<details><summary>The same as PNG files (for READMEs and CI artifacts)</summary>"
        );
        for p in pngs {
            page.figure(s, p);
        }
        let _ = writeln!(s, "</details>");
    }
}

/// The page of a run without unit plot data (the spheres and unit charts need it).
pub fn to_string(results: &Results, plots: &[PlotFile]) -> String {
    page(&Page {
        results,
        plots,
        artifacts: &[],
        shown: Default::default(),
    })
}

/// The whole page.
pub fn page(page: &Page<'_>) -> String {
    let results = page.results;
    let mut s = String::new();
    let _ = write!(
        s,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>hatbox: {}</title><style>{STYLE}</style></head><body>\n",
        escape(&results.suite)
    );
    header(&mut s, results);
    cards::failures(&mut s, page);
    cards::cards(&mut s, page);
    run_charts(&mut s, page);
    tables::units(&mut s, page);
    let _ = writeln!(
        s,
        "<footer><p>hatbox {}; schema {}; run <code id=\"run-id\">{}</code>; machine-readable: <a href=\"results.json\">results.json</a>, <a href=\"junit.xml\">junit.xml</a>.</p></footer><script>{SCRIPT}</script></body></html>",
        escape(results.run.as_ref().map_or("", |r| r.hatbox_version.as_str())),
        escape(&results.schema),
        escape(results.run.as_ref().map_or("", |r| r.run_id.as_str()))
    );
    s
}

/// Writes index.html into `dir`.
pub fn write(
    dir: &Path,
    results: &Results,
    plots: &[PlotFile],
    artifacts: &[UnitArtifact],
) -> Result<(), HatboxError> {
    let html = page(&Page {
        results,
        plots,
        artifacts,
        shown: Default::default(),
    });
    write_atomic(&dir.join(FILE), html.as_bytes())
}
