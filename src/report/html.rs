//! index.html: one self-contained page (inline style, no script, no network) that opens from
//! disk. The verdict first, then the claims, the p-value table with each Holm threshold, the
//! figures held to bounds, what was skipped, and the plots as `<img>` of PNG files in the
//! same directory.

use super::atomic::write_atomic;
use super::junit::escape;
use super::PlotFile;
use crate::error::HatboxError;
use crate::results::{CheckResult, ClaimVerdict, Expect, Outcome, Results, Verdict};
use crate::suite::gate;
use std::fmt::Write as _;
use std::path::Path;

pub const FILE: &str = "index.html";

const STYLE: &str = "body{font-family:system-ui,sans-serif;margin:2em auto;max-width:1200px;padding:0 1em;color:#222}\
h1{margin:0}header{padding:1em 1.5em;border-radius:6px;margin-bottom:1.5em}\
.pass{background:#e3f4e1;border:2px solid #3a9a3a}.fail{background:#fbe3e1;border:2px solid #c0392b}\
.incomplete{background:#fdf3d8;border:2px solid #b7791f}\
table{border-collapse:collapse;width:100%;font-size:.9em;margin-bottom:2em}\
th,td{border:1px solid #ccc;padding:.3em .5em;text-align:left;vertical-align:top}th{background:#f2f2f2}\
td.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}\
tr.bad td{background:#fde9e7}.v-reproduced{color:#2b7a2b;font-weight:bold}.v-refuted{color:#b03020;font-weight:bold}\
.v-qualified{color:#a06000;font-weight:bold}.v-pending{color:#777;font-weight:bold}\
figure{margin:1em 0 2em}figure img{max-width:100%;border:1px solid #ddd}figcaption{font-size:.9em;color:#444}\
.warn{color:#b03020;font-weight:bold}code{font-size:.95em}";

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

fn outcome(o: Outcome) -> &'static str {
    match o {
        Outcome::Accept => "accept",
        Outcome::Reject => "reject",
        Outcome::Skipped => "skipped",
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

pub fn to_string(results: &Results, plots: &[PlotFile]) -> String {
    let mut s = String::new();
    let counted: Vec<&CheckResult> = results.checks.iter().filter(|r| gate::counts(r)).collect();
    let failed = counted.iter().filter(|r| !r.passed).count();
    let skipped = results
        .checks
        .iter()
        .filter(|r| r.outcome == Outcome::Skipped)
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
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>hatbox: {}</title><style>{STYLE}</style></head><body>\n",
        escape(&results.suite)
    );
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

    if !results.claims.is_empty() {
        let _ = writeln!(s, "<h2>Claims</h2><table><tr><th>id</th><th>claim</th><th>verdict</th><th>measured</th><th>evidence</th></tr>");
        for c in &results.claims {
            let v = match c.verdict {
                ClaimVerdict::Reproduced => "reproduced",
                ClaimVerdict::Refuted => "refuted",
                ClaimVerdict::Qualified => "qualified",
                ClaimVerdict::Pending => "pending",
            };
            let _ = writeln!(
                s,
                "<tr><td>{}</td><td>{}</td><td class=\"v-{v}\">{v}</td><td>{}</td><td>{}</td></tr>",
                escape(&c.id),
                escape(&c.text),
                escape(&c.measured),
                escape(&c.evidence.join(", "))
            );
        }
        let _ = writeln!(s, "</table>");
    }

    let p_rows: Vec<&&CheckResult> = counted.iter().filter(|r| r.p_value.is_some()).collect();
    if !p_rows.is_empty() {
        let _ = writeln!(s, "<h2>Statistical tests</h2><p>Each p-value is held to its Holm threshold; a known defect (expect reject) passes when any test of its family rejects.</p>");
        let _ = writeln!(s, "<table><tr><th>id</th><th>subject</th><th>prec.</th><th>test</th><th>samples</th><th>statistic</th><th>dof</th><th>p-value</th><th>threshold</th><th>expect</th><th>outcome</th><th>passed</th></tr>");
        for r in p_rows {
            let _ = writeln!(
                s,
                "<tr{}><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                if r.passed { "" } else { " class=\"bad\"" },
                escape(&r.id),
                escape(&r.subject),
                escape(precision(r)),
                escape(&r.test),
                r.samples,
                num(r.statistic),
                num(r.dof),
                p_cell(r),
                num(r.threshold),
                word(r.expect),
                outcome(r.outcome),
                if r.passed { "yes" } else { "NO" }
            );
        }
        let _ = writeln!(s, "</table>");
    }

    let fixed: Vec<&&CheckResult> = counted.iter().filter(|r| r.p_value.is_none()).collect();
    if !fixed.is_empty() {
        let _ = writeln!(s, "<h2>Figures held to bounds</h2><table><tr><th>id</th><th>subject</th><th>prec.</th><th>test</th><th>measured</th><th>bound</th><th>expect</th><th>outcome</th><th>passed</th></tr>");
        for r in fixed {
            let _ = writeln!(
                s,
                "<tr{}><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td class=\"num\">{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                if r.passed { "" } else { " class=\"bad\"" },
                escape(&r.id),
                escape(&r.subject),
                escape(precision(r)),
                escape(&r.test),
                escape(&metrics_text(r)),
                num(r.threshold),
                word(r.expect),
                outcome(r.outcome),
                if r.passed { "yes" } else { "NO" }
            );
        }
        let _ = writeln!(s, "</table>");
    }

    let info: Vec<&CheckResult> = results
        .checks
        .iter()
        .filter(|r| !gate::counts(r) && r.outcome != Outcome::Skipped)
        .collect();
    if !info.is_empty() {
        let _ = writeln!(s, "<h2>Informational rows (not gated)</h2><table><tr><th>id</th><th>p-value</th><th>measured</th></tr>");
        for r in info {
            let _ = writeln!(
                s,
                "<tr><td>{}</td><td class=\"num\">{}</td><td>{}</td></tr>",
                escape(&r.id),
                p_cell(r),
                escape(&metrics_text(r))
            );
        }
        let _ = writeln!(s, "</table>");
    }

    let skips: Vec<&CheckResult> = results
        .checks
        .iter()
        .filter(|r| r.outcome == Outcome::Skipped)
        .collect();
    if !skips.is_empty() {
        let _ = writeln!(
            s,
            "<h2>Skipped</h2><table><tr><th>id</th><th>reason</th></tr>"
        );
        for r in skips {
            let reason = r.skip_reason().unwrap_or("");
            let _ = writeln!(
                s,
                "<tr><td>{}</td><td>{}</td></tr>",
                escape(&r.id),
                escape(reason)
            );
        }
        let _ = writeln!(s, "</table>");
    }

    if !plots.is_empty() {
        let _ = writeln!(s, "<h2>Plots</h2>");
        let mut last_unit: Option<&str> = None;
        for p in plots {
            if last_unit != Some(p.unit_id.as_str()) {
                let heading = if p.unit_id.is_empty() {
                    "The whole run"
                } else {
                    &p.unit_id
                };
                let _ = writeln!(s, "<h3>{}</h3>", escape(heading));
                last_unit = Some(&p.unit_id);
            }
            match &p.error {
                None => {
                    let _ = writeln!(
                        s,
                        "<figure><img src=\"{}\" alt=\"{}\" width=\"960\" height=\"540\"><figcaption>{}</figcaption></figure>",
                        escape(&p.file),
                        escape(&p.caption),
                        escape(&p.caption)
                    );
                }
                Some(e) => {
                    let _ = writeln!(
                        s,
                        "<p class=\"warn\">Plot {} could not be drawn: {}</p>",
                        escape(&p.file),
                        escape(e)
                    );
                }
            }
        }
    }
    let _ = writeln!(
        s,
        "<footer><p>hatbox {}; schema {}; run <code id=\"run-id\">{}</code>; machine-readable: <a href=\"results.json\">results.json</a>, <a href=\"junit.xml\">junit.xml</a>.</p></footer></body></html>",
        escape(results.run.as_ref().map_or("", |r| r.hatbox_version.as_str())),
        escape(&results.schema),
        escape(results.run.as_ref().map_or("", |r| r.run_id.as_str()))
    );
    s
}

pub fn write(dir: &Path, results: &Results, plots: &[PlotFile]) -> Result<(), HatboxError> {
    write_atomic(&dir.join(FILE), to_string(results, plots).as_bytes())
}
