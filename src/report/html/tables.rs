//! The rows of the run, one folded `<details>` per unit (units with a failure open), each a
//! table sortable by any header and filtered by outcome, kind and subject from one bar
//! (`report.js`); under the table the unit's plots, and an interactive sphere for each binned
//! field that kept its counts.

use super::sphere;
use super::{anchor, metrics_text, num, p_cell, precision, unit_of, word, Page};
use crate::figures::Plot;
use crate::gate;
use crate::report::junit::escape;
use crate::results::{CheckResult, Outcome};
use std::collections::BTreeSet;
use std::fmt::Write as _;

fn outcome(o: Outcome) -> &'static str {
    match o {
        Outcome::Accept => "accept",
        Outcome::Reject => "reject",
        Outcome::Skipped => "skipped",
    }
}

/// `held`, `failed`, `skipped`, or `info` for a row outside the gate.
fn status(r: &CheckResult) -> &'static str {
    if r.outcome == Outcome::Skipped {
        "skipped"
    } else if !gate::counts(r) {
        "info"
    } else if r.passed {
        "held"
    } else {
        "failed"
    }
}

fn num_cell(v: Option<f64>, shown: String) -> String {
    match v.filter(|x| x.is_finite()) {
        Some(x) => format!("<td class=\"num\" data-v=\"{x:e}\">{shown}</td>"),
        None => format!("<td class=\"num\" data-v=\"\">{shown}</td>"),
    }
}

/// The filter bar over every unit's rows.
fn filters(s: &mut String, page: &Page<'_>) {
    let kinds: BTreeSet<&str> = page
        .results
        .checks
        .iter()
        .map(|r| r.kind.as_str())
        .collect();
    let _ = write!(
        s,
        "<div class=\"filters\"><label>Outcome <select id=\"f-outcome\"><option value=\"\">any</option><option value=\"failed\">failed</option><option value=\"held\">held</option><option value=\"skipped\">skipped</option><option value=\"info\">informational</option><option value=\"accept\">accept</option><option value=\"reject\">reject</option></select></label><label>Kind <select id=\"f-kind\"><option value=\"\">any</option>"
    );
    for k in kinds {
        let _ = write!(s, "<option value=\"{0}\">{0}</option>", escape(k));
    }
    let _ = writeln!(
        s,
        "</select></label><label>Subject <input id=\"f-subject\" type=\"search\" placeholder=\"part of a name\"></label><span id=\"f-count\">{} rows</span><span class=\"s-info\">Click a header to sort.</span></div>",
        page.results.checks.len()
    );
}

fn row(s: &mut String, unit: &str, r: &CheckResult) {
    let st = status(r);
    let measured = if r.outcome == Outcome::Skipped {
        r.skip_reason().unwrap_or("").to_string()
    } else {
        metrics_text(r)
    };
    let rest =
        r.id.strip_prefix(unit)
            .map_or(r.id.as_str(), |x| x.trim_start_matches('/'));
    let class = match st {
        "failed" => " class=\"bad\"",
        "skipped" => " class=\"skip\"",
        _ => "",
    };
    let _ = write!(
        s,
        "<tr{class} data-outcome=\"{}\" data-status=\"{st}\" data-kind=\"{}\" data-subject=\"{}\"><td title=\"{}\">{}</td><td>{}</td><td>{}</td><td>{}</td>",
        outcome(r.outcome),
        escape(&r.kind),
        escape(&r.subject),
        escape(&r.id),
        escape(rest),
        escape(precision(r)),
        escape(&r.kind),
        escape(&r.test)
    );
    s.push_str(&num_cell(Some(r.samples as f64), r.samples.to_string()));
    s.push_str(&num_cell(r.statistic, num(r.statistic)));
    s.push_str(&num_cell(r.p_value, p_cell(r)));
    s.push_str(&num_cell(r.threshold, num(r.threshold)));
    let _ = writeln!(
        s,
        "<td class=\"measured\">{}</td><td>{}</td><td>{}</td><td class=\"s-{st}\">{st}</td></tr>",
        escape(&measured),
        word(r.expect),
        outcome(r.outcome)
    );
}

/// Every unit: its table, its plots, its spheres.
pub fn units(s: &mut String, page: &Page<'_>) {
    let _ = writeln!(
        s,
        "<h2>Results by unit</h2><p>Each unit folds open; a p-value is held to its Holm threshold, a figure without one to its bound (in <i>measured</i>). A known defect (expect reject) passes when any test of its family rejects.</p>"
    );
    filters(s, page);
    let mut sphere_n = 0;
    for unit in page.units() {
        let rows = page.rows_of(unit);
        let failed = rows.iter().filter(|r| status(r) == "failed").count();
        let skipped = rows.iter().filter(|r| status(r) == "skipped").count();
        let _ = writeln!(
            s,
            "<details class=\"unit\" id=\"{}\"{}><summary>{} <span class=\"meta\">{} rows, {failed} failed, {skipped} skipped; <span class=\"shown\">{} shown</span></span></summary>",
            anchor(unit),
            if failed > 0 { " open" } else { "" },
            escape(unit),
            rows.len(),
            rows.len()
        );
        let _ = writeln!(
            s,
            "<table class=\"sortable\"><thead><tr><th>row</th><th>prec.</th><th>kind</th><th>test</th><th class=\"num\">samples</th><th class=\"num\">statistic</th><th class=\"num\">p-value</th><th class=\"num\">threshold</th><th>measured</th><th>expect</th><th>outcome</th><th>status</th></tr></thead><tbody>"
        );
        for r in &rows {
            row(s, unit, r);
        }
        let _ = writeln!(s, "</tbody></table>");
        for p in page
            .plots
            .iter()
            .filter(|p| unit_of(&p.unit_id) == unit && !p.unit_id.is_empty())
        {
            page.figure(s, p);
        }
        for a in page
            .artifacts
            .iter()
            .filter(|a| unit_of(&a.unit_id) == unit)
        {
            let Plot::Sphere(field) = &a.artifact.plot else {
                continue;
            };
            let Some(data) = sphere::view_json(field) else {
                continue;
            };
            sphere_n += 1;
            sphere_view(s, sphere_n, &a.unit_id, &data);
        }
        let _ = writeln!(s, "</details>");
    }
}

/// A canvas the page draws the sphere on, its colour-mode switch, its hover line, and its
/// data as JSON.
fn sphere_view(s: &mut String, n: usize, unit_id: &str, data: &serde_json::Value) {
    let json = data.to_string().replace("</", "<\\/");
    let left_out = data["left_out"].as_u64().unwrap_or(0);
    let _ = writeln!(
        s,
        "<div class=\"sphere-view\"><canvas class=\"sphere\" id=\"sphere-{n}\" width=\"360\" height=\"360\" data-json=\"sphere-data-{n}\" data-tip=\"sphere-tip-{n}\" data-mode=\"sphere-mode-{n}\"></canvas><div><label>Colour <select id=\"sphere-mode-{n}\"><option value=\"residual\">(O - E) / sqrt(E)</option><option value=\"ratio\">O / E (log)</option></select></label></div><div class=\"tip\" id=\"sphere-tip-{n}\"></div><p class=\"s-info\">{}: the {} cells of {} on a sphere ({}x{} quads a cube face{}). Drag to rotate; hover for a quad's counts. Blue below expectation, red above; grey: no expected count.</p><script type=\"application/json\" id=\"sphere-data-{n}\">{json}</script></div>",
        escape(unit_id),
        data["cells"],
        escape(data["binning"].as_str().unwrap_or("")),
        sphere::VIEW_N,
        sphere::VIEW_N,
        if left_out > 0 {
            format!("; {left_out} cells too small for the view left out")
        } else {
            String::new()
        }
    );
}
