//! Deciding the claims of CLAIMS.md from a run's rows.
//!
//! A claim's evidence is the rows of the checks it names (rows whose id starts with
//! `<check id>/`). It is `pending` when the suite names no evidence, when an evidence check
//! did not run (left out by `--only`, or its kind is not in this build: all rows skipped), or when
//! the rows lack the figure its rule reads. Otherwise each claim has its own rule, below. A
//! rule reads the rows' typed fields (outcome, p-value, expect) and the typed figures the
//! kinds hand beside them ([`super::evidence`]): never the serialized metrics.

mod c5;
mod c7;

use super::evidence::{Figures, TypedEvidence};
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
            "C1" => area_element(&ev, typed),
            "C2" => texel_ratio(&ev, typed),
            "C3" | "C6" => accepted(&ev),
            "C4" => rejected(&ev, typed),
            "C5" => c5::timing(&ev, typed),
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

/// `" (f64)"`: the float type of the unit that made row `r`, as the claims quote it.
fn precision(r: &CheckResult, typed: &TypedEvidence) -> String {
    typed
        .precision(&r.id)
        .map(|p| format!(" ({})", p.name()))
        .unwrap_or_default()
}

fn is_equal_area(map: &str) -> bool {
    crate::maps::by_name(map).is_ok_and(|m| m.is_equal_area())
}

/// The area-element figures of row `r`: (max |J/4pi - 1|, bound, grid).
fn area_element_of<'a>(r: &CheckResult, typed: &'a TypedEvidence) -> Option<(f64, f64, &'a str)> {
    match typed.figures(&r.id)? {
        Figures::AreaElement {
            max_rel_dev_4pi,
            bound,
            grid,
        } => Some((*max_rel_dev_4pi, *bound, grid.as_str())),
        _ => None,
    }
}

/// C1: every equal-area row with an area-element figure passed its bound.
fn area_element<'a>(ev: &[&'a CheckResult], typed: &'a TypedEvidence) -> (ClaimVerdict, String) {
    let with_figure = |r: &&'a CheckResult| area_element_of(r, typed).map(|a| (*r, a));
    // The claim is about the cylindrical map; other equal-area maps decide it only when the
    // evidence has no row of it.
    let claimed = crate::maps::SphereMap::name(&crate::maps::EqualAreaCylindrical);
    let mut rows: Vec<_> = ev
        .iter()
        .filter(|r| r.subject == claimed)
        .filter_map(with_figure)
        .collect();
    if rows.is_empty() {
        rows = ev
            .iter()
            .filter(|r| is_equal_area(&r.subject))
            .filter_map(with_figure)
            .collect();
    }
    let Some((worst, (value, bound, grid))) = rows.iter().max_by(|a, b| a.1 .0.total_cmp(&b.1 .0))
    else {
        return (
            ClaimVerdict::Pending,
            "no equal-area row with an area-element figure (max |J/4pi - 1|)".into(),
        );
    };
    let measured = format!(
        "max |J/4pi - 1| = {value:.2e} (bound {bound:.0e}) on {} at {grid}{}",
        worst.subject,
        precision(worst, typed)
    );
    let verdict = if rows.iter().all(|(r, _)| r.passed) {
        ClaimVerdict::Reproduced
    } else {
        ClaimVerdict::Refuted
    };
    (verdict, measured)
}

/// C2: every equal-area row with a texel ratio passed; the other maps' ratios are quoted
/// beside it.
fn texel_ratio(ev: &[&CheckResult], typed: &TypedEvidence) -> (ClaimVerdict, String) {
    let ratio_of = |r: &CheckResult| match typed.figures(&r.id) {
        Some(Figures::TexelRatio { grid, ratio }) => Some((grid.clone(), *ratio)),
        _ => None,
    };
    let rows: Vec<(&&CheckResult, (String, f64))> = ev
        .iter()
        .filter_map(|r| ratio_of(r).map(|x| (r, x)))
        .collect();
    let equal: Vec<&&CheckResult> = rows
        .iter()
        .map(|(r, _)| *r)
        .filter(|r| is_equal_area(&r.subject))
        .collect();
    if equal.is_empty() {
        return (
            ClaimVerdict::Pending,
            "no equal-area row with a texel ratio figure".into(),
        );
    }
    let figures: Vec<String> = rows
        .iter()
        .map(|(r, (g, x))| format!("{} max/min = {} at {g}", r.subject, fmt_ratio(*x)))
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
        .filter_map(|r| match typed.figures(&r.id) {
            Some(Figures::Distortion(d)) => Some(format!(
                "{} texels up to {:.1}:1 anisotropic (at theta = {:.1} deg) at {}x{}",
                r.subject,
                d.max_anisotropy,
                d.max_at_theta.to_degrees(),
                d.width,
                d.height
            )),
            _ => None,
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
fn rejected(ev: &[&CheckResult], typed: &TypedEvidence) -> (ClaimVerdict, String) {
    let mut families: BTreeMap<String, Vec<&CheckResult>> = BTreeMap::new();
    for r in ev.iter().filter(|r| r.expect == Expect::Reject) {
        let family = typed.unit(&r.id).unwrap_or(&r.id).to_string();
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
                .find_map(|r| match typed.figures(&r.id) {
                    Some(Figures::TotalVariation(d)) => Some(*d),
                    _ => None,
                })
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
