//! The top of the page: what failed, then one card per claim (or, for a suite without
//! claims, per unit) with its verdict, the sentence that decides it, and one picture; the
//! long measured text folds into a `<details>` under the card.

use super::charts;
use super::{anchor, unit_of, Page};
use crate::gate;
use crate::report::junit::escape;
use crate::results::{CheckResult, ClaimResult, ClaimVerdict, Outcome};
use std::fmt::Write as _;

fn verdict_word(v: ClaimVerdict) -> &'static str {
    match v {
        ClaimVerdict::Reproduced => "reproduced",
        ClaimVerdict::Refuted => "refuted",
        ClaimVerdict::Qualified => "qualified",
        ClaimVerdict::Pending => "pending",
    }
}

/// The first clause of a measured text (to its first `; `), at most 220 characters.
pub fn deciding_sentence(measured: &str) -> String {
    let first = measured.split("; ").next().unwrap_or(measured);
    if first.chars().count() <= 220 {
        first.to_string()
    } else {
        let mut s: String = first.chars().take(219).collect();
        s.push('\u{2026}');
        s
    }
}

/// The rows that failed their gate, first on the page.
pub fn failures(s: &mut String, page: &Page<'_>) {
    let failed: Vec<&CheckResult> = page
        .results
        .checks
        .iter()
        .filter(|r| gate::counts(r) && !r.passed)
        .collect();
    let skipped = page
        .results
        .checks
        .iter()
        .filter(|r| r.outcome == Outcome::Skipped)
        .count();
    if failed.is_empty() {
        let _ = writeln!(
            s,
            "<p class=\"ok-line\">No gate failed.{}</p>",
            if skipped > 0 {
                format!(" {skipped} rows were skipped (shown in their units' tables, never counted as held).")
            } else {
                String::new()
            }
        );
        return;
    }
    let _ = writeln!(
        s,
        "<section class=\"failures\"><h2>Failures ({})</h2><ul>",
        failed.len()
    );
    for r in failed {
        let unit = unit_of(&r.id);
        let figure = match (r.p_value, r.threshold) {
            (Some(p), Some(t)) => format!(
                "p = {} against threshold {}",
                super::num(Some(p)),
                super::num(Some(t))
            ),
            _ => super::metrics_text(r),
        };
        let _ = writeln!(
            s,
            "<li><a href=\"#{}\"><code>{}</code></a>: {} (expected {}): {}</li>",
            anchor(unit),
            escape(&r.id),
            escape(&r.test),
            super::word(r.expect),
            escape(&figure)
        );
    }
    let _ = writeln!(s, "</ul></section>");
}

/// The picture of a claim's card: the figure the claim is decided by, where the run has it.
fn claim_picture(page: &Page<'_>, c: &ClaimResult) -> String {
    let arts: Vec<&crate::results::UnitArtifact> =
        charts::of_units(page.artifacts, &c.evidence).collect();
    let png = |name: &str, prefer: &str| -> Option<String> {
        let mut of_name: Vec<&&crate::results::UnitArtifact> =
            arts.iter().filter(|a| a.artifact.name == name).collect();
        of_name.sort_by_key(|a| !a.unit_id.contains(prefer));
        of_name.first().map(|a| page.img(&a.file))
    };
    let id = format!("card-{}", c.id.to_lowercase());
    let picture = match c.id.as_str() {
        "C1" => png("area-element-deviation", "equal-area-cylindrical"),
        "C2" => charts::merged_lines_full(&arts, "texel-rows", &id, true),
        "C3" => png("residuals", "f64").map(|m| {
            m + &charts::p_value_qq(page.results, &format!("{id}-qq")).unwrap_or_default()
        }),
        "C4" => png("ratio", "f64"),
        "C5" => charts::timing(page.results, &id),
        "C6" => charts::histogram_of(&arts, "cos-theta", "cone-wide/cone-versine/f64", &id),
        "C7" => charts::rmse_panels(&arts, &id),
        _ => None,
    };
    picture
        .or_else(|| png("residuals", "f64"))
        .or_else(|| arts.first().map(|a| page.img(&a.file)))
        .unwrap_or_else(|| {
            "<p class=\"s-info\">No picture: the run drew none for this claim's units.</p>".into()
        })
}

/// One card per claim, or per unit when the suite states no claims.
pub fn cards(s: &mut String, page: &Page<'_>) {
    if page.results.claims.is_empty() {
        unit_cards(s, page);
        return;
    }
    let _ = writeln!(s, "<h2>Claims</h2><div class=\"cards\">");
    for c in &page.results.claims {
        let v = verdict_word(c.verdict);
        let pic = claim_picture(page, c);
        // Small multiples take the card's whole row.
        let wide = if pic.contains("class=\"panels\"") {
            " wide"
        } else {
            ""
        };
        let _ = writeln!(
            s,
            "<div class=\"card{wide}\" id=\"claim-{id}\"><h3>{id}<span class=\"badge v-{v}\">{v}</span></h3><p>{text}</p><p class=\"figure\"><b>{fig}</b></p><div class=\"picture\">{pic}</div><details><summary>What was measured, and the evidence</summary><p>{measured}</p><p>Units: {units}</p></details></div>",
            id = escape(&c.id),
            text = escape(&c.text),
            fig = escape(&deciding_sentence(&c.measured)),
            pic = pic,
            measured = escape(&c.measured),
            units = c
                .evidence
                .iter()
                .map(|e| format!("<a href=\"#{}\">{}</a>", anchor(e), escape(e)))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let _ = writeln!(s, "</div>");
}

/// Cards for a suite without claims: per unit, held/failed/skipped and its first picture.
fn unit_cards(s: &mut String, page: &Page<'_>) {
    let _ = writeln!(s, "<h2>Units</h2><div class=\"cards\">");
    for unit in page.units() {
        let rows = page.rows_of(unit);
        let failed = rows.iter().filter(|r| gate::counts(r) && !r.passed).count();
        let skipped = rows
            .iter()
            .filter(|r| r.outcome == Outcome::Skipped)
            .count();
        let gated = rows.iter().filter(|r| gate::counts(r)).count();
        let (class, word) = if failed > 0 {
            ("s-failed", "failed")
        } else if gated == 0 {
            ("s-skipped", "not gated")
        } else {
            ("s-held", "held")
        };
        let smallest = rows
            .iter()
            .filter(|r| gate::counts(r) && r.p_value.is_some())
            .min_by(|a, b| {
                a.p_value
                    .unwrap_or(1.0)
                    .total_cmp(&b.p_value.unwrap_or(1.0))
            });
        let sentence = format!(
            "{} rows: {} held, {failed} failed, {skipped} skipped{}",
            rows.len(),
            gated - failed,
            smallest.map_or(String::new(), |r| format!(
                "; smallest p {}",
                match r.p_value {
                    Some(p) if r.p_value_is_bound => format!("< {p:.0e}"),
                    p => format!("= {}", super::num(p)),
                }
            ))
        );
        let evidence = [unit.to_string()];
        let picture = charts::of_units(page.artifacts, &evidence)
            .find(|a| a.artifact.name == "residuals")
            .or_else(|| charts::of_units(page.artifacts, &evidence).next())
            .map(|a| page.img(&a.file))
            .unwrap_or_default();
        let _ = writeln!(
            s,
            "<div class=\"card\"><h3><a href=\"#{}\">{}</a><span class=\"badge {class}\">{word}</span></h3><p class=\"figure\"><b>{}</b></p><div class=\"picture\">{picture}</div></div>",
            anchor(unit),
            escape(unit),
            escape(&sentence)
        );
    }
    let _ = writeln!(s, "</div>");
}
