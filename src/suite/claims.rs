//! Deciding the claims of CLAIMS.md from a run's rows.
//!
//! A claim's evidence is the rows of the checks it names (rows whose id starts with
//! `<check id>/`). It is `pending` when the suite names no evidence, when an evidence check
//! did not run (left out by `--only`, or its kind is not in this build: all rows skipped), or when
//! the rows lack the metric its rule reads. Otherwise each claim has its own rule, below; the
//! metric names are documented in suites/README.md so the kinds produce them.

mod c7;

use super::ClaimSpec;
use crate::results::{CheckResult, ClaimResult, ClaimVerdict, Expect, Outcome};
use std::collections::BTreeMap;

/// The claims of CLAIMS.md.
pub const CLAIM_IDS: [&str; 7] = ["C1", "C2", "C3", "C4", "C5", "C6", "C7"];

/// Decides every claim of the suite.
pub fn decide(claims: &[ClaimSpec], rows: &[CheckResult]) -> Vec<ClaimResult> {
    claims.iter().map(|c| decide_one(c, rows)).collect()
}

fn decide_one(claim: &ClaimSpec, rows: &[CheckResult]) -> ClaimResult {
    let (verdict, measured) = match evidence(claim, rows) {
        Err(why) => (ClaimVerdict::Pending, why),
        Ok(ev) => match claim.id.as_str() {
            "C1" => area_element(&ev),
            "C2" => texel_ratio(&ev),
            "C3" | "C6" => accepted(&ev),
            "C4" => rejected(&ev),
            "C5" => timing(&ev),
            "C7" => c7::envmap_efficiency(&ev),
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
            let reason = of_check[0]
                .metrics
                .get("skip_reason")
                .and_then(|v| v.as_str())
                .unwrap_or("skipped");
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
    let mut rows: Vec<&&CheckResult> = ev
        .iter()
        .filter(|r| r.subject == "equal-area-cylindrical")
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

/// A correct rejection sampler (its catalog facts state an acceptance), the baseline C5
/// compares the equal-area samplers with; a known defect is never a baseline.
fn is_rejection_baseline(subject: &str) -> bool {
    crate::samplers::facts(subject).acceptance.is_some()
        && crate::samplers::build(subject, &crate::samplers::SamplerParams::default())
            .is_ok_and(|s| s.info().defect.is_none())
}

/// C5: the equal-area samplers against the rejection samplers, compared within each
/// (precision, test) of the timing rows: every equal-area row against the fastest
/// rejection row of the same precision and form (an f32 time says nothing about an f64
/// one). Where both rows carry `ratio_to_rng` (each unit timed against the same two-uniform
/// baseline in its own rounds) the ratios are compared, since a load change on a shared
/// machine between two units moves their ns but not their ratios; otherwise `ns_per_sample`.
/// Reproduced when every equal-area row is faster, qualified when some are (e.g. only with a
/// fast sincos), refuted when none is. The rejection samplers' measured acceptance is quoted.
fn timing(ev: &[&CheckResult]) -> (ClaimVerdict, String) {
    let timed: Vec<&CheckResult> = ev
        .iter()
        .copied()
        .filter(|r| metric(r, "ns_per_sample").is_some())
        .collect();
    if timed.is_empty() {
        return (
            ClaimVerdict::Pending,
            "no row with metric ns_per_sample: the suite times no sampler".into(),
        );
    }
    let group = |r: &CheckResult| {
        let p = r
            .metrics
            .get("precision")
            .and_then(|v| v.as_str())
            .unwrap_or("")
            .to_string();
        (p, r.test.clone())
    };
    let mut groups: BTreeMap<(String, String), Vec<&CheckResult>> = BTreeMap::new();
    for r in &timed {
        groups.entry(group(r)).or_default().push(r);
    }
    let ns = |r: &CheckResult| metric(r, "ns_per_sample").unwrap_or(f64::NAN);
    let mut parts = Vec::new();
    let (mut compared, mut faster) = (0usize, 0usize);
    for ((prec, test), rows) in &groups {
        let Some(rejection) = rows
            .iter()
            .filter(|r| is_rejection_baseline(&r.subject))
            .min_by(|a, b| ns(a).total_cmp(&ns(b)))
        else {
            continue;
        };
        let ea: Vec<&&CheckResult> = rows
            .iter()
            .filter(|r| crate::samplers::facts(&r.subject).equal_area)
            .collect();
        if ea.is_empty() {
            continue;
        }
        let mut figures = Vec::new();
        for r in &ea {
            let by_ratio = metric(r, "ratio_to_rng").zip(metric(rejection, "ratio_to_rng"));
            let (mine, theirs) = by_ratio.unwrap_or((ns(r), ns(rejection)));
            compared += 1;
            let wins = mine < theirs;
            faster += wins as usize;
            figures.push(format!(
                "{} {:.2} ns ({:.2}x, {})",
                r.subject,
                ns(r),
                mine / theirs,
                if wins { "faster" } else { "slower" }
            ));
        }
        let others: Vec<String> = rows
            .iter()
            .filter(|r| !crate::samplers::facts(&r.subject).equal_area && r.id != rejection.id)
            .map(|r| format!("{} {:.2} ns", r.subject, ns(r)))
            .collect();
        let label = [prec.as_str(), test.as_str()]
            .iter()
            .filter(|s| !s.is_empty())
            .copied()
            .collect::<Vec<_>>()
            .join(" ");
        parts.push(format!(
            "{label}: {} {:.2} ns; {}{}",
            rejection.subject,
            ns(rejection),
            figures.join(", "),
            if others.is_empty() {
                String::new()
            } else {
                format!("; also {}", others.join(", "))
            }
        ));
    }
    for r in ev {
        if let Some(acc) = metric(r, "acceptance") {
            let interval = metric(r, "acceptance_lo")
                .zip(metric(r, "acceptance_hi"))
                .map(|(lo, hi)| format!(" [{lo:.4}, {hi:.4}]"))
                .unwrap_or_default();
            let exact = metric(r, "acceptance_exact")
                .map(|e| format!(" (exact {e:.4})"))
                .unwrap_or_default();
            parts.push(format!(
                "{}{} acceptance {acc:.4}{interval}{exact}",
                r.subject,
                precision(r)
            ));
        }
    }
    if compared == 0 {
        let have: Vec<String> = timed
            .iter()
            .map(|r| format!("{}{} {:.2} ns", r.subject, precision(r), ns(r)))
            .collect();
        return (
            ClaimVerdict::Pending,
            format!(
                "needs an equal-area sampler and a rejection sampler timed side by side in one \
                 precision and form; have: {}",
                have.join(", ")
            ),
        );
    }
    let verdict = if faster == compared {
        ClaimVerdict::Reproduced
    } else if faster > 0 {
        ClaimVerdict::Qualified
    } else {
        ClaimVerdict::Refuted
    };
    (
        verdict,
        format!(
            "{faster} of {compared} equal-area timings beat the fastest rejection sampler; {}",
            parts.join("; ")
        ),
    )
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
pub(super) mod tests {
    use super::*;

    pub(super) fn claim(id: &str, evidence: &[&str]) -> ClaimSpec {
        ClaimSpec {
            id: id.into(),
            text: String::new(),
            evidence: evidence.iter().map(|s| s.to_string()).collect(),
            line: 1,
        }
    }

    pub(super) fn row(
        id: &str,
        subject: &str,
        expect: Expect,
        outcome: Outcome,
        passed: bool,
    ) -> CheckResult {
        let mut metrics = serde_json::Map::new();
        let family = id.rsplit_once('/').map_or(id, |(f, _)| f);
        metrics.insert(super::super::gate::FAMILY.into(), family.into());
        CheckResult {
            id: id.into(),
            kind: "uniformity".into(),
            subject: subject.into(),
            test: id.rsplit('/').next().unwrap_or("").into(),
            samples: 1000,
            statistic: None,
            dof: None,
            p_value: Some(if outcome == Outcome::Reject {
                1e-9
            } else {
                0.5
            }),
            p_value_is_bound: false,
            threshold: Some(1e-3),
            expect,
            outcome,
            passed,
            seconds: 0.0,
            metrics,
        }
    }

    #[test]
    fn missing_or_skipped_evidence_is_pending() {
        let c = decide(&[claim("C3", &["u"])], &[]);
        assert_eq!(c[0].verdict, ClaimVerdict::Pending);
        assert!(c[0].measured.contains("did not run"));
        let mut skipped = row("u/s/f64/all", "s", Expect::Accept, Outcome::Skipped, false);
        skipped
            .metrics
            .insert("skip_reason".into(), "not landed".into());
        let c = decide(&[claim("C3", &["u"])], &[skipped]);
        assert_eq!(c[0].verdict, ClaimVerdict::Pending);
        assert!(c[0].measured.contains("not landed"));
        let c = decide(&[claim("C3", &[])], &[]);
        assert_eq!(c[0].verdict, ClaimVerdict::Pending);
    }

    #[test]
    fn c4_needs_every_defect_family_rejected() {
        let caught = [
            row(
                "d/lat-long-naive/f64/ks",
                "lat-long-naive",
                Expect::Reject,
                Outcome::Reject,
                true,
            ),
            row(
                "d/lat-long-naive/f64/cube-64",
                "lat-long-naive",
                Expect::Reject,
                Outcome::Accept,
                true,
            ),
        ];
        let c = decide(&[claim("C4", &["d"])], &caught);
        assert_eq!(c[0].verdict, ClaimVerdict::Reproduced, "{}", c[0].measured);
        assert!(
            c[0].measured.contains("rejected by 1 of 2 tests"),
            "{}",
            c[0].measured
        );
        let mut missed = caught.to_vec();
        missed.push(row(
            "d/other/f64/ks",
            "other",
            Expect::Reject,
            Outcome::Accept,
            false,
        ));
        let c = decide(&[claim("C4", &["d"])], &missed);
        assert_eq!(c[0].verdict, ClaimVerdict::Refuted);
        assert!(c[0].measured.contains("d/other/f64: not rejected"));
    }

    #[test]
    fn c3_is_refuted_by_one_rejected_correct_sampler() {
        let rows = [
            row("u/a/f64/ks", "a", Expect::Accept, Outcome::Accept, true),
            row("u/b/f64/ks", "b", Expect::Accept, Outcome::Reject, false),
        ];
        assert_eq!(
            decide(&[claim("C3", &["u"])], &rows[..1])[0].verdict,
            ClaimVerdict::Reproduced
        );
        let c = decide(&[claim("C3", &["u"])], &rows);
        assert_eq!(c[0].verdict, ClaimVerdict::Refuted);
        assert!(c[0].measured.contains("u/b/f64/ks"));
    }

    fn timed(subject: &str, ns: f64) -> CheckResult {
        let mut r = row(
            &format!("timing/{subject}/f64/batch"),
            subject,
            Expect::Accept,
            Outcome::Accept,
            true,
        );
        r.p_value = None;
        r.metrics.insert("ns_per_sample".into(), ns.into());
        r
    }

    #[test]
    fn c5_compares_equal_area_with_rejection() {
        let c5 = |rows: &[CheckResult]| decide(&[claim("C5", &["timing"])], rows)[0].verdict;
        let fast = timed("equal-area-cylindrical", 5.0);
        let libm = timed("equal-area-cylindrical-libm", 27.0);
        let rejection = timed("cube-rejection", 25.0);
        assert_eq!(
            c5(&[fast.clone(), rejection.clone()]),
            ClaimVerdict::Reproduced
        );
        assert_eq!(
            c5(&[fast, libm.clone(), rejection.clone()]),
            ClaimVerdict::Qualified
        );
        assert_eq!(c5(&[libm.clone(), rejection]), ClaimVerdict::Refuted);
        assert_eq!(c5(&[libm]), ClaimVerdict::Pending);
    }

    #[test]
    fn c5_compares_within_one_precision_and_form_by_same_run_ratios() {
        let c5 = |rows: &[CheckResult]| decide(&[claim("C5", &["timing"])], rows)[0].clone();
        let at = |subject: &str, prec: &str, test: &str, ns: f64, ratio: Option<f64>| {
            let mut r = timed(subject, ns);
            r.id = format!("timing/{subject}/{prec}/{test}");
            r.test = test.into();
            r.metrics.insert("precision".into(), prec.into());
            if let Some(x) = ratio {
                r.metrics.insert("ratio_to_rng".into(), x.into());
            }
            r
        };
        // An f64 map at 8 ns beats f64 cube rejection at 10 ns; the faster f32 cube does not
        // count against it, nor does the single-call form.
        let rows = [
            at("equal-area-cylindrical", "f64", "batch", 8.0, None),
            at("cube-rejection", "f64", "batch", 10.0, None),
            at("cube-rejection", "f32", "batch", 6.0, None),
            at("cube-rejection", "f64", "single", 5.0, None),
        ];
        let c = c5(&rows);
        assert_eq!(c.verdict, ClaimVerdict::Reproduced, "{}", c.measured);
        assert!(c.measured.contains("1 of 1"), "{}", c.measured);
        // Timed in a loaded moment, the map's ns are higher, but its ratio to the baseline of
        // its own rounds is lower: the ratios decide.
        let rows = [
            at(
                "equal-area-cylindrical-fast",
                "f64",
                "batch",
                12.0,
                Some(1.2),
            ),
            at("cube-rejection", "f64", "batch", 10.0, Some(3.6)),
        ];
        assert_eq!(c5(&rows).verdict, ClaimVerdict::Reproduced);
        // No rejection row in the map's precision: nothing to compare.
        let rows = [
            at("equal-area-cylindrical", "f32", "batch", 8.0, None),
            at("cube-rejection", "f64", "batch", 10.0, None),
        ];
        assert_eq!(c5(&rows).verdict, ClaimVerdict::Pending);
        // The acceptance row is quoted.
        let mut acc = row(
            "timing/cube-rejection/f64/acceptance",
            "cube-rejection",
            Expect::Accept,
            Outcome::Accept,
            true,
        );
        acc.p_value = None;
        acc.metrics.insert("acceptance".into(), 0.5237.into());
        let mut rows = vec![
            at("equal-area-cylindrical", "f64", "batch", 8.0, None),
            at("cube-rejection", "f64", "batch", 10.0, None),
        ];
        rows.push(acc);
        assert!(c5(&rows).measured.contains("acceptance 0.5237"));
    }
}
