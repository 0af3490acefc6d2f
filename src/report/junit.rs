//! junit.xml for CI systems: one `<testcase>` per row of results, a `<failure>` with the
//! p-value and the Holm threshold (or the figure and its bound) when the row failed,
//! `<skipped>` with the reason when it did not run. Text is escaped for XML 1.0, and the
//! characters XML 1.0 cannot hold at all are dropped. The run's verdict and id are
//! properties; an incomplete run (verdict `incomplete`) gets one more testcase,
//! `hatbox.run/complete`, with an `<error>` saying how many units ran, so that a CI system
//! reading the file never counts it a pass.

use crate::atomic_file::write_atomic;
use crate::error::HatboxError;
use crate::results::{CheckResult, Expect, Outcome, Results, Verdict};
use std::fmt::Write as _;
use std::path::Path;

/// The file's name in the report directory.
pub const FILE: &str = "junit.xml";

/// Escapes text for an XML attribute or element.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\t' | '\n' | '\r' => out.push(c),
            c if (c as u32) < 0x20 || c == '\u{FFFE}' || c == '\u{FFFF}' => {}
            c => out.push(c),
        }
    }
    out
}

fn p_text(r: &CheckResult) -> String {
    match r.p_value {
        Some(p) if r.p_value_is_bound => format!("p < {p:.1e}"),
        Some(p) => format!("p = {p:.4e}"),
        None => "no p-value".into(),
    }
}

/// Why a row failed, in one line.
pub fn failure_message(r: &CheckResult) -> String {
    let threshold = r
        .threshold
        .map(|t| format!("threshold {t:.4e}"))
        .unwrap_or_else(|| "no threshold".into());
    match (r.expect, r.outcome) {
        (Expect::Accept, _) => format!(
            "rejected, expected accept: {} below {threshold} (Holm)",
            p_text(r)
        ),
        (Expect::Reject, _) => format!(
            "known defect not caught: no test of its family rejected ({} against {threshold})",
            p_text(r)
        ),
    }
}

fn metrics_text(r: &CheckResult) -> String {
    serde_json::to_string_pretty(&r.metrics).unwrap_or_default()
}

/// The results as JUnit XML (see the module header): failing rows, and skipped rows that
/// leave the gate undecided, are failures; an incomplete run adds a testcase with an error.
pub fn to_string(results: &Results) -> String {
    let counted = |r: &&CheckResult| crate::gate::counts(r);
    let tests = results.checks.len();
    let failures = results
        .checks
        .iter()
        .filter(counted)
        .filter(|r| !r.passed)
        .count();
    // A skipped row that leaves the gate undecided is a failure to a CI that reads only this
    // file: the evidence asked for is missing (crate::gate::missing_evidence).
    let missing: Vec<&str> = crate::gate::missing_evidence(&results.checks)
        .iter()
        .map(|r| r.id.as_str())
        .collect();
    let failures = failures + missing.len();
    let skipped = results
        .checks
        .iter()
        .filter(|r| r.outcome == Outcome::Skipped)
        .count()
        - missing.len();
    let time: f64 = results.checks.iter().map(|r| r.seconds).sum();
    let incomplete = match (results.verdict, &results.run) {
        (Verdict::Incomplete, Some(run)) => Some(format!(
            "the run is incomplete: {} of {} units ran",
            run.units_done, run.units_planned
        )),
        (Verdict::Incomplete, None) => Some("the run is incomplete".to_string()),
        _ => None,
    };
    let errors = usize::from(incomplete.is_some());
    let tests = tests + errors;
    let mut s = String::new();
    let _ = writeln!(s, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        s,
        r#"<testsuites name="hatbox" tests="{tests}" failures="{failures}" errors="{errors}" skipped="{skipped}" time="{time:.3}">"#
    );
    let _ = writeln!(
        s,
        r#"  <testsuite name="{}" tests="{tests}" failures="{failures}" errors="{errors}" skipped="{skipped}" time="{time:.3}">"#,
        escape(&results.suite)
    );
    let _ = writeln!(s, "    <properties>");
    for (k, v) in [
        ("schema", results.schema.clone()),
        ("seed", results.seed.to_string()),
        ("alpha", results.alpha.to_string()),
        ("correction", results.correction.clone()),
        ("verdict", results.verdict.name().to_string()),
        (
            "run_id",
            results
                .run
                .as_ref()
                .map_or(String::new(), |r| r.run_id.clone()),
        ),
    ] {
        let _ = writeln!(s, r#"      <property name="{k}" value="{}"/>"#, escape(&v));
    }
    let _ = writeln!(s, "    </properties>");
    if let Some(message) = &incomplete {
        let _ = writeln!(
            s,
            r#"    <testcase name="hatbox.run/complete" classname="hatbox.{}.run" time="0.000"><error message="{}" type="incomplete"/></testcase>"#,
            escape(&results.suite),
            escape(message)
        );
    }
    for r in &results.checks {
        let check = r.id.split('/').next().unwrap_or("");
        let _ = write!(
            s,
            r#"    <testcase name="{}" classname="hatbox.{}.{}" time="{:.3}">"#,
            escape(&r.id),
            escape(&results.suite),
            escape(check),
            r.seconds
        );
        if r.outcome == Outcome::Skipped {
            let reason = r.skip_reason().unwrap_or("skipped");
            if missing.contains(&r.id.as_str()) {
                let _ = write!(
                    s,
                    r#"<failure message="{}" type="inconclusive"/>"#,
                    escape(&format!("inconclusive: the test did not run: {reason}"))
                );
            } else {
                let _ = write!(s, r#"<skipped message="{}"/>"#, escape(reason));
            }
        } else if counted(&r) && !r.passed {
            let _ = write!(
                s,
                r#"<failure message="{}" type="gate">{}</failure>"#,
                escape(&failure_message(r)),
                escape(&metrics_text(r))
            );
        }
        let _ = write!(
            s,
            "<system-out>{}</system-out>",
            escape(&format!(
                "{} statistic={} dof={} threshold={} expect={:?} outcome={:?}",
                p_text(r),
                r.statistic.map_or("-".into(), |v| v.to_string()),
                r.dof.map_or("-".into(), |v| v.to_string()),
                r.threshold.map_or("-".into(), |v| format!("{v:e}")),
                r.expect,
                r.outcome
            ))
        );
        let _ = writeln!(s, "</testcase>");
    }
    let _ = writeln!(s, "  </testsuite>");
    let _ = writeln!(s, "</testsuites>");
    s
}

/// Writes `dir/junit.xml` atomically.
pub fn write(dir: &Path, results: &Results) -> Result<(), HatboxError> {
    write_atomic(&dir.join(FILE), to_string(results).as_bytes())
}

#[cfg(test)]
mod tests {
    use super::escape;

    #[test]
    fn escapes_markup_and_drops_what_xml_cannot_hold() {
        assert_eq!(
            escape(r#"a<b>&"c"'d'"#),
            "a&lt;b&gt;&amp;&quot;c&quot;&apos;d&apos;"
        );
        assert_eq!(escape("x\u{1}y\u{FFFF}z\n"), "xyz\n");
    }
}
