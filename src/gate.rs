//! The gate: Holm across every p-value of a run, then each row's outcome and `passed`, then
//! the run's verdict.
//!
//! - A *p-value row* is a row that is not skipped, has a finite `p_value`, and is not marked
//!   `metrics.gate = false`. All p-value rows of a run, whatever their check, kind or
//!   expectation, form one Holm family at the suite's alpha (Holm 1979, through
//!   [`crate::stats::holm::holm_thresholds`]); each row records the level it was held to in
//!   `threshold`, and its `outcome` is `reject` when Holm rejects it, else `accept`.
//! - A row with no p-value keeps the outcome its kind gave it (a bound on a deterministic
//!   figure, or a failed vector check); a p-value of NaN is a reject with `metrics.error`.
//! - The rows of one unit (one check, one subject, one precision) are its *family*, named by
//!   `metrics.family` = the unit id. In a family that expects `accept`, each row passes when
//!   its outcome is `accept`. In a family that expects `reject` (a known defect), every row
//!   passes when any row of the family rejects, and `metrics.family_rejected_by` lists the
//!   tests that did: a defect is caught when one test catches it.
//! - Skipped rows and rows with `metrics.gate = false` are reported but count neither way.
//!   The verdict is `pass` when every other row passed.

use crate::results::{CheckResult, Expect, Outcome, Verdict};
use crate::stats::holm::holm_thresholds;
use crate::stats::PValue;
use std::collections::BTreeMap;

/// `metrics` key: the unit id the row belongs to.
pub const FAMILY: &str = "family";
pub use crate::results::GATE;
/// `metrics` key: in a reject family, the tests that rejected.
pub const REJECTED_BY: &str = "family_rejected_by";
/// `metrics` key: `[lowest, highest]` p-value of a test on cells whose probabilities come from
/// cubature, over every set of probabilities within the cubature's error bound.
pub const CUBATURE_P_RANGE: &str = "cubature_p_range";

/// The ends of a row's cubature p-value range, when it has one.
fn cubature_range(r: &CheckResult) -> Option<(f64, f64)> {
    let v = r.metrics.get(CUBATURE_P_RANGE)?.as_array()?;
    Some((v.first()?.as_f64()?, v.get(1)?.as_f64()?))
}

/// Whether a row counts toward the verdict.
pub fn counts(r: &CheckResult) -> bool {
    r.outcome != Outcome::Skipped && !r.is_informational()
}

fn is_p_row(r: &CheckResult) -> bool {
    counts(r) && r.p_value.is_some_and(|p| !p.is_nan())
}

/// Sets threshold, outcome and passed of every row (idempotent: rows without p-values keep
/// their kind's outcome).
pub fn apply(results: &mut [CheckResult], alpha: f64) {
    let gates: Vec<usize> = (0..results.len())
        .filter(|&i| is_p_row(&results[i]))
        .collect();
    let p: Vec<PValue> = gates
        .iter()
        .map(|&i| PValue {
            value: results[i].p_value.unwrap_or(f64::NAN),
            is_upper_bound: results[i].p_value_is_bound,
        })
        .collect();
    let decisions = holm_thresholds(&p, alpha);
    for (&i, d) in gates.iter().zip(&decisions) {
        results[i].threshold = Some(d.threshold);
        results[i].outcome = if d.reject {
            Outcome::Reject
        } else {
            Outcome::Accept
        };
    }
    skip_undecided_by_cubature(results, &gates, &p, alpha);
    for r in results.iter_mut() {
        if counts(r) && r.p_value.is_some_and(f64::is_nan) {
            r.outcome = Outcome::Reject;
            r.metrics
                .insert("error".into(), "the p-value is NaN".into());
        }
    }
    decide_families(results);
}

/// Holm is monotone in every p-value, so running it at the low and at the high ends of the
/// cubature ranges bounds every decision the true cell probabilities could give. A row
/// decided differently at the two ends is undecided, and is held as a test that did not run:
/// the cubature never decides a verdict.
fn skip_undecided_by_cubature(
    results: &mut [CheckResult],
    gates: &[usize],
    p: &[PValue],
    alpha: f64,
) {
    if !gates.iter().any(|&i| cubature_range(&results[i]).is_some()) {
        return;
    }
    let end = |pick: fn((f64, f64)) -> f64| -> Vec<bool> {
        let p: Vec<PValue> = gates
            .iter()
            .zip(p)
            .map(|(&i, &q)| match cubature_range(&results[i]) {
                Some(r) => PValue {
                    value: pick(r),
                    is_upper_bound: false,
                },
                None => q,
            })
            .collect();
        holm_thresholds(&p, alpha)
            .iter()
            .map(|d| d.reject)
            .collect()
    };
    let (low, high) = (end(|r| r.0), end(|r| r.1));
    for (k, &i) in gates.iter().enumerate() {
        if low[k] != high[k] {
            results[i].skip(
                "the cubature error of the cell probabilities could change this test's \
                 decision (see cubature_p_range)",
            );
        }
    }
}

/// `passed` of every row: an accept row passes when it accepted; a row of a family that
/// expects a rejection passes when any counted row of its family rejected, and lists them.
fn decide_families(results: &mut [CheckResult]) {
    let mut rejected_by: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for r in results.iter() {
        if counts(r) && r.expect == Expect::Reject {
            let list = rejected_by.entry(family(r)).or_default();
            if r.outcome == Outcome::Reject {
                list.push(r.test.clone());
            }
        }
    }
    for r in results.iter_mut() {
        r.passed = if r.outcome == Outcome::Skipped {
            false
        } else {
            match r.expect {
                Expect::Accept => r.outcome == Outcome::Accept,
                Expect::Reject => {
                    let by = rejected_by.get(&family(r)).cloned().unwrap_or_default();
                    let caught = !by.is_empty();
                    if counts(r) {
                        r.metrics.insert(REJECTED_BY.into(), by.into());
                    }
                    caught
                }
            }
        };
    }
}

fn family(r: &CheckResult) -> String {
    r.metrics
        .get(FAMILY)
        .and_then(|v| v.as_str())
        .unwrap_or(&r.id)
        .to_string()
}

/// `fail` when a row that counts failed; else `inconclusive` when evidence the suite asked
/// for is missing ([`missing_evidence`]) or no row counts at all; else `pass`. A gate passes
/// only on the evidence it was asked for.
pub fn verdict(results: &[CheckResult]) -> Verdict {
    if results.iter().any(|r| counts(r) && !r.passed) {
        Verdict::Fail
    } else if !results.iter().any(counts) || !missing_evidence(results).is_empty() {
        Verdict::Inconclusive
    } else {
        Verdict::Pass
    }
}

/// The skipped rows that leave a gate undecided: a skipped test of a sampler believed correct
/// (it was asked for and did not run), and a skipped test of a known defect that no other test
/// of its family caught. Rows marked `metrics.gate = false` are informational, or a test that
/// does not apply to the subject (a lit-texel test on a scene without one), and never count.
pub fn missing_evidence(results: &[CheckResult]) -> Vec<&CheckResult> {
    let caught: std::collections::BTreeSet<String> = results
        .iter()
        .filter(|r| counts(r) && r.expect == Expect::Reject && r.passed)
        .map(family)
        .collect();
    results
        .iter()
        .filter(|r| {
            r.outcome == Outcome::Skipped
                && !r.is_informational()
                && !(r.expect == Expect::Reject && caught.contains(&family(r)))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(id: &str, family: &str, p: Option<f64>, expect: Expect) -> CheckResult {
        let mut metrics = serde_json::Map::new();
        metrics.insert(FAMILY.into(), family.into());
        CheckResult {
            id: id.into(),
            kind: "uniformity".into(),
            subject: "s".into(),
            test: id.rsplit('/').next().unwrap().into(),
            samples: 10,
            statistic: None,
            dof: None,
            p_value: p,
            p_value_is_bound: false,
            threshold: None,
            expect,
            outcome: Outcome::Accept,
            passed: false,
            seconds: 0.0,
            metrics,
        }
    }

    #[test]
    fn a_test_the_cubature_error_could_decide_is_inconclusive() {
        let mut rows = vec![
            row("a/t1", "a", Some(0.5), Expect::Accept),
            row("a/t2", "a", Some(0.01), Expect::Accept),
        ];
        // Holm at 0.01 over two rows: the second is held to 0.005. Its range straddles it.
        rows[1]
            .metrics
            .insert(CUBATURE_P_RANGE.into(), serde_json::json!([0.001, 0.02]));
        apply(&mut rows, 0.01);
        assert_eq!(rows[1].outcome, Outcome::Skipped);
        assert!(rows[1].skip_reason().unwrap().contains("cubature"));
        assert_eq!(verdict(&rows), Verdict::Inconclusive);
        // A range on one side of the threshold decides as the nominal p-value does.
        rows[1]
            .metrics
            .insert(CUBATURE_P_RANGE.into(), serde_json::json!([0.009, 0.011]));
        rows[1].outcome = Outcome::Accept;
        rows[1].metrics.remove(crate::results::SKIP_REASON);
        apply(&mut rows, 0.01);
        assert_eq!(rows[1].outcome, Outcome::Accept);
        assert_eq!(verdict(&rows), Verdict::Pass);
    }

    #[test]
    fn holm_thresholds_are_recorded_and_reject_families_pass_on_one_rejection() {
        let mut rows = vec![
            row("a/t1", "a", Some(0.5), Expect::Accept),
            row("a/t2", "a", Some(0.2), Expect::Accept),
            row("d/t1", "d", Some(1e-12), Expect::Reject),
            row("d/t2", "d", Some(0.9), Expect::Reject),
        ];
        apply(&mut rows, 1e-3);
        // Smallest p is held to alpha / 4, the next to alpha / 3.
        assert_eq!(rows[2].threshold, Some(1e-3 / 4.0));
        assert_eq!(rows[1].threshold, Some(1e-3 / 3.0));
        assert_eq!(rows[2].outcome, Outcome::Reject);
        assert_eq!(rows[3].outcome, Outcome::Accept);
        // The defect's family is caught by t1, so both its rows pass.
        assert!(rows[2].passed && rows[3].passed);
        assert_eq!(rows[3].metrics[REJECTED_BY], serde_json::json!(["t1"]));
        assert!(rows[0].passed && rows[1].passed);
        assert_eq!(verdict(&rows), Verdict::Pass);
    }

    #[test]
    fn an_uncaught_defect_and_a_rejected_correct_sampler_fail() {
        let mut rows = vec![
            row("a/t1", "a", Some(1e-9), Expect::Accept),
            row("d/t1", "d", Some(0.3), Expect::Reject),
        ];
        apply(&mut rows, 1e-3);
        assert!(!rows[0].passed);
        assert!(!rows[1].passed);
        assert_eq!(verdict(&rows), Verdict::Fail);
    }

    #[test]
    fn deterministic_rows_keep_their_outcome_and_skips_do_not_count() {
        let mut fixed = row("j/area", "j", None, Expect::Accept);
        fixed.outcome = Outcome::Reject;
        let mut vectors = row("d/vectors", "d", None, Expect::Reject);
        vectors.outcome = Outcome::Reject;
        let mut skipped = row("s/all", "s", None, Expect::Accept);
        skipped.outcome = Outcome::Skipped;
        let mut rows = vec![fixed, vectors, skipped];
        apply(&mut rows, 1e-3);
        assert_eq!(rows[0].outcome, Outcome::Reject);
        assert!(!rows[0].passed);
        assert!(rows[1].passed, "a failed vector check catches a defect");
        assert!(!counts(&rows[2]));
        assert_eq!(verdict(&rows[1..2]), Verdict::Pass);
        // A correct sampler's test that did not run leaves the gate undecided, never held.
        assert_eq!(verdict(&rows[1..]), Verdict::Inconclusive);
        assert_eq!(verdict(&rows), Verdict::Fail);
    }

    #[test]
    fn nothing_tested_is_inconclusive_and_a_caught_defect_may_skip_a_test() {
        assert_eq!(verdict(&[]), Verdict::Inconclusive);
        let mut only_skipped = row("s/all", "s", None, Expect::Accept);
        only_skipped.outcome = Outcome::Skipped;
        let mut rows = vec![only_skipped.clone()];
        apply(&mut rows, 1e-3);
        assert_eq!(verdict(&rows), Verdict::Inconclusive);

        let mut skipped_defect_test = row("d/t2", "d", None, Expect::Reject);
        skipped_defect_test.outcome = Outcome::Skipped;
        let mut rows = vec![
            row("d/t1", "d", Some(1e-12), Expect::Reject),
            skipped_defect_test.clone(),
        ];
        apply(&mut rows, 1e-3);
        assert_eq!(verdict(&rows), Verdict::Pass, "t1 caught the defect");
        let mut rows = vec![skipped_defect_test];
        apply(&mut rows, 1e-3);
        assert_eq!(verdict(&rows), Verdict::Inconclusive, "nothing caught it");
    }

    #[test]
    fn nan_p_values_reject_and_informational_rows_are_left_out_of_holm() {
        let mut info = row("a/power", "a", Some(1e-20), Expect::Accept);
        info.set_informational();
        let mut rows = vec![info, row("a/t", "a", Some(f64::NAN), Expect::Accept)];
        rows.push(row("b/t", "b", Some(0.9e-3), Expect::Accept));
        apply(&mut rows, 1e-3);
        assert_eq!(rows[0].threshold, None);
        assert_eq!(rows[1].outcome, Outcome::Reject);
        // Only one finite p-value is in the family: it is held to alpha itself.
        assert_eq!(rows[2].threshold, Some(1e-3));
        assert_eq!(rows[2].outcome, Outcome::Reject);
    }
}
