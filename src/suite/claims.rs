//! Deciding the claims of CLAIMS.md from a run's rows.
//!
//! A claim's evidence is the rows of the checks it names (rows whose id starts with
//! `<check id>/`). It is `pending` when the suite names no evidence, when an evidence check
//! did not run (left out by `--only`, or its kind is not in this build: all rows skipped), or when
//! the rows lack the metric its rule reads. Otherwise each claim has its own rule, below; the
//! metric names are documented in suites/README.md so the kinds produce them. A claim whose
//! kind hands it typed figures ([`super::evidence`]) reads those of its evidence rows instead
//! of their metrics: C7, the envmap efficiency.

mod c5;
mod c7;

use super::evidence::TypedEvidence;
use super::ClaimSpec;
use crate::results::{CheckResult, ClaimResult, ClaimVerdict, Expect, Outcome};
use std::collections::BTreeMap;

/// The claims of CLAIMS.md.
pub const CLAIM_IDS: [&str; 7] = ["C1", "C2", "C3", "C4", "C5", "C6", "C7"];

/// Decides every claim of the suite from the run's rows and the typed figures of some of them.
pub fn decide(
    claims: &[ClaimSpec],
    rows: &[CheckResult],
    typed: &TypedEvidence,
) -> Vec<ClaimResult> {
    claims.iter().map(|c| decide_one(c, rows, typed)).collect()
}

fn decide_one(claim: &ClaimSpec, rows: &[CheckResult], typed: &TypedEvidence) -> ClaimResult {
    let (verdict, measured) = match evidence(claim, rows) {
        Err(why) => (ClaimVerdict::Pending, why),
        Ok(ev) => match claim.id.as_str() {
            "C1" => area_element(&ev),
            "C2" => texel_ratio(&ev),
            "C3" | "C6" => accepted(&ev),
            "C4" => rejected(&ev),
            "C5" => c5::timing(&ev),
            "C7" => c7::envmap_efficiency(&ev, typed),
            _ => all_passed(&ev, "evidence"),
        },
    };
    ClaimResult {
        id: claim.id.clone(),
        verdict,
        measured,
        evidence: claim.evidence.clone(),
        text: claim.text.clone(),
    }
}

/// The rows that ran (not skipped) of every evidence check, or why the claim is pending.
fn evidence<'a>(
    claim: &ClaimSpec,
    rows: &'a [CheckResult],
) -> Result<Vec<&'a CheckResult>, String> {
    if claim.evidence.is_empty() {
        return Err("no evidence named in the suite".into());
    }
    let mut out = Vec::new();
    for check in &claim.evidence {
        let prefix = format!("{check}/");
        let of_check: Vec<&CheckResult> =
            rows.iter().filter(|r| r.id.starts_with(&prefix)).collect();
        if of_check.is_empty() {
            return Err(format!("evidence check '{check}' did not run"));
        }
        let ran: Vec<&CheckResult> = of_check
            .iter()
            .copied()
            .filter(|r| r.outcome != Outcome::Skipped)
            .collect();
        if ran.is_empty() {
            let reason = of_check[0].skip_reason().unwrap_or("skipped");
            return Err(format!("evidence check '{check}' skipped: {reason}"));
        }
        out.extend(ran);
    }
    Ok(out)
}

fn metric(r: &CheckResult, key: &str) -> Option<f64> {
    r.metrics.get(key).and_then(|v| v.as_f64())
}

fn grid(r: &CheckResult) -> String {
    r.metrics
        .get("grid")
        .and_then(|v| v.as_str())
        .map(|g| format!(" at {g}"))
        .unwrap_or_default()
}

fn precision(r: &CheckResult) -> String {
    r.metrics
        .get("precision")
        .and_then(|v| v.as_str())
        .map(|p| format!(" ({p})"))
        .unwrap_or_default()
}

fn is_equal_area(map: &str) -> bool {
    crate::maps::by_name(map).is_ok_and(|m| m.is_equal_area())
}

/// C1: every equal-area row with `max_rel_dev_4pi` passed its bound.
fn area_element(ev: &[&CheckResult]) -> (ClaimVerdict, String) {
    let with_metric = |r: &&&CheckResult| metric(r, "max_rel_dev_4pi").is_some();
    // The claim is about the cylindrical map; other equal-area maps decide it only when the
    // evidence has no row of it.
    let claimed = crate::maps::SphereMap::name(&crate::maps::EqualAreaCylindrical);
    let mut rows: Vec<&&CheckResult> = ev
        .iter()
        .filter(|r| r.subject == claimed)
        .filter(with_metric)
        .collect();
    if rows.is_empty() {
        rows = ev
            .iter()
            .filter(|r| is_equal_area(&r.subject))
            .filter(with_metric)
            .collect();
    }
    let Some(worst) = rows.iter().max_by(|a, b| {
        metric(a, "max_rel_dev_4pi")
            .unwrap_or(0.0)
            .total_cmp(&metric(b, "max_rel_dev_4pi").unwrap_or(0.0))
    }) else {
        return (
            ClaimVerdict::Pending,
            "no equal-area row with metric max_rel_dev_4pi".into(),
        );
    };
    let value = metric(worst, "max_rel_dev_4pi").unwrap_or(f64::NAN);
    let bound = metric(worst, "bound").or(worst.threshold);
    let measured = format!(
        "max |J/4pi - 1| = {value:.2e}{} on {}{}{}",
        bound
            .map(|b| format!(" (bound {b:.0e})"))
            .unwrap_or_default(),
        worst.subject,
        grid(worst),
        precision(worst)
    );
    let verdict = if rows.iter().all(|r| r.passed) {
        ClaimVerdict::Reproduced
    } else {
        ClaimVerdict::Refuted
    };
    (verdict, measured)
}

/// The `texel_ratio` metrics of a row (max/min texel solid angle): the key `texel_ratio`
/// (grid in `metrics.grid`) or `texel_ratio_WxH`, as (grid, ratio).
fn texel_ratios(r: &CheckResult) -> Vec<(String, f64)> {
    r.metrics
        .iter()
        .filter_map(|(k, v)| {
            let x = v.as_f64()?;
            if k == "texel_ratio" {
                Some((grid(r).trim_start_matches(" at ").to_string(), x))
            } else {
                k.strip_prefix("texel_ratio_").map(|g| (g.to_string(), x))
            }
        })
        .collect()
}

/// C2: every equal-area row with a texel ratio passed; the other maps' ratios are quoted
/// beside it.
fn texel_ratio(ev: &[&CheckResult]) -> (ClaimVerdict, String) {
    let rows: Vec<&&CheckResult> = ev.iter().filter(|r| !texel_ratios(r).is_empty()).collect();
    let equal: Vec<&&&CheckResult> = rows.iter().filter(|r| is_equal_area(&r.subject)).collect();
    if equal.is_empty() {
        return (
            ClaimVerdict::Pending,
            "no equal-area row with a texel_ratio metric".into(),
        );
    }
    let figures: Vec<String> = rows
        .iter()
        .flat_map(|r| {
            texel_ratios(r).into_iter().map(|(g, x)| {
                let at = if g.is_empty() {
                    String::new()
                } else {
                    format!(" at {g}")
                };
                format!("{} max/min = {}{at}", r.subject, fmt_ratio(x))
            })
        })
        .collect();
    let mut verdict = if equal.iter().all(|r| r.passed) {
        ClaimVerdict::Reproduced
    } else {
        ClaimVerdict::Refuted
    };
    let mut text = figures.join("; ");
    // Equal solid angle is not equal shape: when the evidence measured texel anisotropy, the
    // claim holds with that caveat, stated with its numbers.
    let shapes: Vec<String> = ev
        .iter()
        .filter_map(|r| {
            let a = metric(r, "max_anisotropy")?;
            let t = metric(r, "max_anisotropy_theta").unwrap_or(f64::NAN);
            Some(format!(
                "{} texels up to {a:.1}:1 anisotropic (at theta = {:.1} deg){}",
                r.subject,
                t.to_degrees(),
                grid(r)
            ))
        })
        .collect();
    if !shapes.is_empty() {
        if verdict == ClaimVerdict::Reproduced {
            verdict = ClaimVerdict::Qualified;
        }
        text = format!(
            "{text}; but equal area is not equal shape: {}",
            shapes.join("; ")
        );
    }
    (verdict, text)
}

fn fmt_ratio(x: f64) -> String {
    if (x - 1.0).abs() < 1e-6 {
        format!("1 {:+.1e}", x - 1.0)
    } else {
        format!("{x:.4}")
    }
}

fn fmt_p(r: &CheckResult) -> String {
    match r.p_value {
        Some(p) if r.p_value_is_bound => format!("p < {p:.0e}"),
        Some(p) => format!("p = {p:.3e}"),
        None => "no p-value".into(),
    }
}

/// C3, C6: every expect-accept row passed.
fn accepted(ev: &[&CheckResult]) -> (ClaimVerdict, String) {
    let rows: Vec<&&CheckResult> = ev.iter().filter(|r| r.expect == Expect::Accept).collect();
    if rows.is_empty() {
        return (
            ClaimVerdict::Pending,
            "no expect = accept rows in the evidence".into(),
        );
    }
    let subjects: std::collections::BTreeSet<&str> =
        rows.iter().map(|r| r.subject.as_str()).collect();
    let max_n = rows.iter().map(|r| r.samples).max().unwrap_or(0);
    let failed: Vec<String> = rows
        .iter()
        .filter(|r| !r.passed)
        .map(|r| {
            format!(
                "{} {}{}",
                r.id,
                fmt_p(r),
                r.threshold
                    .map(|t| format!(" < {t:.2e}"))
                    .unwrap_or_default()
            )
        })
        .collect();
    let min_p = rows
        .iter()
        .filter_map(|r| r.p_value)
        .fold(f64::INFINITY, f64::min);
    if failed.is_empty() {
        (
            ClaimVerdict::Reproduced,
            format!(
                "{} tests of {} subjects at up to {max_n} samples all accepted (smallest p = {})",
                rows.len(),
                subjects.len(),
                if min_p.is_finite() {
                    format!("{min_p:.3e}")
                } else {
                    "-".into()
                }
            ),
        )
    } else {
        (
            ClaimVerdict::Refuted,
            format!(
                "{} of {} rejected: {}",
                failed.len(),
                rows.len(),
                failed.join("; ")
            ),
        )
    }
}

/// C4: every expect-reject family was rejected.
fn rejected(ev: &[&CheckResult]) -> (ClaimVerdict, String) {
    let mut families: BTreeMap<String, Vec<&CheckResult>> = BTreeMap::new();
    for r in ev.iter().filter(|r| r.expect == Expect::Reject) {
        let family = r
            .metrics
            .get(super::gate::FAMILY)
            .and_then(|v| v.as_str())
            .unwrap_or(&r.id)
            .to_string();
        families.entry(family).or_default().push(r);
    }
    if families.is_empty() {
        return (
            ClaimVerdict::Pending,
            "no expect = reject rows in the evidence".into(),
        );
    }
    let mut parts = Vec::new();
    let mut all = true;
    for (family, rows) in &families {
        let rejecting: Vec<&&CheckResult> = rows
            .iter()
            .filter(|r| r.outcome == Outcome::Reject)
            .collect();
        let n = rows.iter().map(|r| r.samples).max().unwrap_or(0);
        if let Some(best) = rejecting.iter().min_by(|a, b| {
            a.p_value
                .unwrap_or(0.0)
                .total_cmp(&b.p_value.unwrap_or(0.0))
        }) {
            let tv = rows
                .iter()
                .find_map(|r| metric(r, "tv_distance"))
                .map(|d| format!(", total variation {d:.4}"))
                .unwrap_or_default();
            parts.push(format!(
                "{family}: rejected by {} of {} tests at {n} samples ({} {}){tv}",
                rejecting.len(),
                rows.len(),
                best.test,
                fmt_p(best)
            ));
        } else {
            all = false;
            parts.push(format!("{family}: not rejected at {n} samples"));
        }
    }
    let verdict = if all {
        ClaimVerdict::Reproduced
    } else {
        ClaimVerdict::Refuted
    };
    (verdict, parts.join("; "))
}

/// Any claim without a finer rule: every row of the evidence passed.
fn all_passed(ev: &[&CheckResult], what: &str) -> (ClaimVerdict, String) {
    let failed: Vec<&str> = ev
        .iter()
        .filter(|r| !r.passed)
        .map(|r| r.id.as_str())
        .collect();
    if failed.is_empty() {
        (
            ClaimVerdict::Reproduced,
            format!("{} {what} rows passed", ev.len()),
        )
    } else {
        (
            ClaimVerdict::Refuted,
            format!(
                "{} of {} {what} rows failed: {}",
                failed.len(),
                ev.len(),
                failed.join(", ")
            ),
        )
    }
}

#[cfg(test)]
pub(super) mod tests;
