//! The family's decision: Holm's procedure across every test that ran, at one level.

use super::FamilyResult;
use crate::stats::holm::holm_thresholds;
use crate::stats::{PValue, TestStat};

/// A test's decision under Holm's procedure.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct GateRow {
    /// The test's name, e.g. `cube:16-chi2`.
    pub name: String,
    /// Its statistic.
    pub statistic: f64,
    /// Degrees of freedom of the statistic's null distribution, where it has them.
    pub dof: Option<f64>,
    /// Its p-value under the null that the directions follow the target.
    pub p_value: PValue,
    /// Holm's level for this test: `alpha / (m - k)` for the test of rank `k` (from 0) among
    /// `m` (Holm, Scand. J. Statist. 6, 1979).
    pub threshold: f64,
    /// Holm's procedure rejects this test's null.
    pub rejected: bool,
}

impl GateRow {
    /// Holm's decisions at level `alpha` across the tests that ran, in their order: the rows
    /// of every gate built from a family of tests (`check`, `compare`).
    pub fn holm(ran: &[&TestStat], alpha: f64) -> Vec<GateRow> {
        let p: Vec<PValue> = ran.iter().map(|s| s.p_value).collect();
        let decisions = holm_thresholds(&p, alpha);
        ran.iter()
            .zip(&decisions)
            .map(|(s, d)| GateRow {
                name: s.name.clone(),
                statistic: s.statistic,
                dof: s.dof,
                p_value: s.p_value,
                threshold: d.threshold,
                rejected: d.reject,
            })
            .collect()
    }
}

/// The family's verdict at a level, Holm-corrected across its tests.
#[derive(Clone, Debug, serde::Serialize)]
pub struct FamilyVerdict {
    /// The family-wise level.
    pub alpha: f64,
    /// True when the vector checks held, every test of the family ran, and none rejected.
    pub passed: bool,
    /// True when nothing failed but a test of the family did not run (too few directions,
    /// say) or none ran: the evidence asked for is missing, so the gate does not pass.
    pub inconclusive: bool,
    /// The decisions of the tests that ran.
    pub rows: Vec<GateRow>,
    /// The tests that did not run: name and reason.
    pub skipped: Vec<(String, String)>,
    /// The checks on the directions themselves that failed (unit norm, support, the target's
    /// pdf integrating to 1), in words.
    pub vector_failures: Vec<String>,
    /// Tests whose decision the cubature error of their cell probabilities could change (the
    /// family rejects at one end of their p-value range and not at the other): the verdict is
    /// then inconclusive, never decided by the cubature.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub cubature_undecided: Vec<String>,
}

impl FamilyVerdict {
    /// The decision on Holm's rows: failed when a vector check failed or a test rejected (and
    /// the cubature could not have decided it); inconclusive when nothing failed but a test
    /// did not run, none ran, or the cubature could decide a rejection; passed otherwise. A
    /// gate never passes on nothing.
    pub fn decide(
        alpha: f64,
        rows: Vec<GateRow>,
        skipped: Vec<(String, String)>,
        vector_failures: Vec<String>,
        cubature_undecided: Vec<String>,
    ) -> FamilyVerdict {
        let failed = !vector_failures.is_empty()
            || (rows.iter().any(|r| r.rejected) && cubature_undecided.is_empty());
        let inconclusive =
            !failed && (rows.is_empty() || !skipped.is_empty() || !cubature_undecided.is_empty());
        FamilyVerdict {
            alpha,
            passed: !failed && !inconclusive,
            inconclusive,
            rows,
            skipped,
            vector_failures,
            cubature_undecided,
        }
    }
}

impl FamilyResult {
    /// Holm-corrects the tests that ran at level `alpha` and decides.
    pub fn verdict(&self, alpha: f64) -> FamilyVerdict {
        let ran: Vec<&TestStat> = self
            .tests
            .iter()
            .filter_map(|t| t.result.as_ref().ok())
            .collect();
        let rows = GateRow::holm(&ran, alpha);
        let skipped: Vec<(String, String)> = self
            .tests
            .iter()
            .filter_map(|t| t.result.as_ref().err().map(|r| (t.name.clone(), r.clone())))
            .collect();
        let mut vector_failures = self.vectors.failures();
        if let Some(i) = self.pdf_integral.filter(|i| !i.is_one()) {
            vector_failures.push(format!(
                "the target's pdf integrates to {} +- {:.1e} over the sphere, not 1",
                i.value, i.abs_error
            ));
        }
        let cubature_undecided = self.cubature_undecided(alpha);
        FamilyVerdict::decide(alpha, rows, skipped, vector_failures, cubature_undecided)
    }

    /// The tests with a cubature p-value range, when Holm's procedure rejects something at
    /// the low ends of every range and nothing at the high ends; empty when the verdict is the
    /// same at both (Holm is monotone in each p-value, so the two ends bound every case).
    fn cubature_undecided(&self, alpha: f64) -> Vec<String> {
        let ran: Vec<&super::FamilyTest> = self.tests.iter().filter(|t| t.result.is_ok()).collect();
        if ran.iter().all(|t| t.cubature_p_range.is_none()) {
            return Vec::new();
        }
        let end = |pick: fn((PValue, PValue)) -> PValue| -> bool {
            let p: Vec<PValue> = ran
                .iter()
                .map(|t| match (t.cubature_p_range, &t.result) {
                    (Some(r), _) => pick(r),
                    (None, Ok(s)) => s.p_value,
                    (None, Err(_)) => unreachable!("only tests that ran"),
                })
                .collect();
            holm_thresholds(&p, alpha).iter().any(|d| d.reject)
        };
        if end(|r| r.0) == end(|r| r.1) {
            return Vec::new();
        }
        ran.iter()
            .filter(|t| t.cubature_p_range.is_some())
            .map(|t| t.name.clone())
            .collect()
    }
}

impl FamilyVerdict {
    /// `pass`, `fail` or `inconclusive`, as `hatbox check --json` and results.json say it.
    pub fn name(&self) -> &'static str {
        if self.passed {
            "pass"
        } else if self.inconclusive {
            "inconclusive"
        } else {
            "fail"
        }
    }

    /// One line: `PASS: 12 tests held at alpha 0.001 (Holm)`, what failed, or which tests
    /// did not run and why.
    pub fn one_line(&self) -> String {
        if self.passed {
            format!(
                "PASS: {} tests held at alpha {} (Holm)",
                self.rows.len(),
                self.alpha
            )
        } else if self.inconclusive && !self.cubature_undecided.is_empty() {
            format!(
                "INCONCLUSIVE: the cubature error of the cell probabilities could decide the verdict ({}); tighten the cubature or test fewer samples",
                self.cubature_undecided.join(", ")
            )
        } else if self.inconclusive {
            let names: Vec<&str> = self.skipped.iter().map(|(n, _)| n.as_str()).collect();
            format!(
                "INCONCLUSIVE: {} of {} tests did not run ({}), mostly for want of directions; {} held, and a gate passes only on all the evidence it was asked for",
                self.skipped.len(),
                self.skipped.len() + self.rows.len(),
                if names.is_empty() { "no test ran".to_string() } else { names.join(", ") },
                self.rows.len()
            )
        } else {
            let mut why: Vec<String> = self.vector_failures.clone();
            why.extend(
                self.rows
                    .iter()
                    .filter(|r| r.rejected)
                    .map(|r| format!("{} p = {} < {:.2e}", r.name, r.p_value, r.threshold)),
            );
            format!("FAIL: {}", why.join("; "))
        }
    }
}
