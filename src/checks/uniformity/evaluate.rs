//! From accumulated data to test statistics: every test of the family, or the reason it was
//! skipped, before any multiple-testing correction.

use super::{
    FamilyData, FamilyResult, FamilyTest, UniformityFamily, MARGINAL_MIN_SAMPLES,
    SOBOLEV_MIN_SAMPLES,
};
use crate::error::HatboxError;
use crate::stats::chi_square::{
    chi_square_limit_stat, g_test, pearson_chi_square, pearson_statistic_range,
};
use crate::stats::max_cell::max_cell_deviation;
use crate::stats::serial::independence_chi_square;
use crate::stats::{
    anderson_darling, kolmogorov_smirnov, PValue, Partition, TestOutcome, TestStat,
};

impl UniformityFamily {
    /// Turns accumulated data into test statistics (no correction yet).
    pub fn evaluate(&self, data: &FamilyData) -> FamilyResult {
        let n_tested = data.vectors.n - data.vectors.non_finite;
        let mut tests = Vec::new();
        let mut max_err: f64 = 0.0;
        for (b, counts) in self.binnings.iter().zip(&data.counts) {
            let name = format!("{}-chi2", b.name);
            let p = match &b.probs {
                Ok(p) => p,
                Err(reason) => {
                    tests.push(FamilyTest {
                        binned: true,
                        name,
                        result: Err(format!("no exact cell probabilities: {reason}")),
                        cubature_p_range: None,
                    });
                    continue;
                }
            };
            max_err = max_err.max(b.max_abs_error);
            let min_e = self.spec.min_expected;
            let chi2 = as_result(pearson_chi_square(counts, p, min_e), &name);
            let range = match (&chi2, b.cubature) {
                (Ok(s), true) => pearson_statistic_range(counts, p, b.max_abs_error, min_e)
                    .zip(s.dof)
                    .map(|((lo, hi), dof)| {
                        let at = |x: f64| chi_square_limit_stat(&name, x, dof).p_value;
                        (at(hi), at(lo))
                    }),
                _ => None,
            };
            tests.push(FamilyTest {
                binned: true,
                name: name.clone(),
                result: chi2,
                cubature_p_range: range,
            });
            let shifted = |sign: f64| -> Vec<f64> {
                p.iter()
                    .map(|&q| {
                        if q > 0.0 {
                            (q + sign * b.max_abs_error).max(0.0)
                        } else {
                            q
                        }
                    })
                    .collect()
            };
            // The scan and G tests are not convex in each cell: their range is taken over
            // the two uniform shifts of every cell by the error bound, beside the computed
            // probabilities (first order in the bound, which is 1e-12 of a cell).
            let ends_range = |f: &dyn Fn(&[f64]) -> Option<PValue>, at: PValue| {
                b.cubature.then(|| {
                    let ends = [f(&shifted(-1.0)), f(&shifted(1.0))];
                    let lo = ends
                        .iter()
                        .flatten()
                        .fold(at, |m, q| if q.value < m.value { *q } else { m });
                    let hi = ends
                        .iter()
                        .flatten()
                        .fold(at, |m, q| if q.value > m.value { *q } else { m });
                    (lo, hi)
                })
            };
            if self.spec.max_cell {
                let mname = format!("{}-max", b.name);
                let result = as_result(Ok(max_cell_deviation(&mname, counts, p)), &mname);
                let range = result.as_ref().ok().and_then(|s| {
                    ends_range(
                        &|q| max_cell_deviation(&mname, counts, q).p_value(),
                        s.p_value,
                    )
                });
                tests.push(FamilyTest {
                    binned: true,
                    result,
                    name: mname,
                    cubature_p_range: range,
                });
            }
            if self.spec.g_test {
                let gname = format!("{}-g", b.name);
                let result = as_result(g_test(counts, p, min_e), &gname);
                let range = result.as_ref().ok().and_then(|s| {
                    ends_range(
                        &|q| g_test(counts, q, min_e).ok().and_then(|o| o.p_value()),
                        s.p_value,
                    )
                });
                tests.push(FamilyTest {
                    binned: true,
                    name: gname,
                    result,
                    cubature_p_range: range,
                });
            }
        }
        if self.spec.sobolev {
            if n_tested >= SOBOLEV_MIN_SAMPLES {
                for s in data.sobolev.finish() {
                    let name = s.name().to_string();
                    tests.push(FamilyTest {
                        cubature_p_range: None,
                        binned: false,
                        result: as_result(Ok(s), &name),
                        name,
                    });
                }
            } else {
                tests.push(FamilyTest {
                    cubature_p_range: None,
                    binned: false,
                    name: "sobolev".into(),
                    result: Err(format!(
                        "{n_tested} directions; the chi-square limit of the Sobolev statistics needs at least {SOBOLEV_MIN_SAMPLES}"
                    )),
                });
            }
        }
        if let Some(sp) = &self.serial_pairs {
            for s in data.serial.finish() {
                let name = s.name().to_string();
                tests.push(FamilyTest {
                    cubature_p_range: None,
                    binned: false,
                    result: as_result(Ok(s), &name),
                    name,
                });
            }
            let name = format!("serial-cube-{}-chi2", sp.m);
            tests.push(FamilyTest {
                cubature_p_range: None,
                binned: false,
                result: as_result(
                    Ok(independence_chi_square(
                        &name,
                        &data.serial_counts,
                        sp.partition.len(),
                    )),
                    &name,
                ),
                name,
            });
        }
        if self.spec.marginals {
            let m = data.marginal_w.len() as u64;
            for (label, values) in [("w", &data.marginal_w), ("phi", &data.marginal_phi)] {
                for test in ["ks", "ad"] {
                    let name = format!("{test}-{label}");
                    let result = if m < MARGINAL_MIN_SAMPLES {
                        Err(format!(
                            "{m} directions; the {test} p-value needs at least {MARGINAL_MIN_SAMPLES}"
                        ))
                    } else {
                        let mut v: Vec<f64> = values.iter().map(|x| x.clamp(0.0, 1.0)).collect();
                        let s = if test == "ks" {
                            kolmogorov_smirnov::ks_uniform(&mut v)
                        } else {
                            anderson_darling::anderson_darling_uniform(&mut v)
                        };
                        as_result(Ok(s), &name)
                    };
                    tests.push(FamilyTest {
                        cubature_p_range: None,
                        binned: false,
                        name,
                        result,
                    });
                }
            }
        }
        FamilyResult {
            target: self.spec.target.name(),
            n: data.vectors.n,
            vectors: data.vectors.clone(),
            tests,
            max_cell_probability_error: max_err,
            pdf_integral: self.pdf_integral,
        }
    }
}

/// A test's outcome as the family records it: the statistic under the family's name for the
/// test, or the reason it was skipped (or could not run).
fn as_result(outcome: Result<TestOutcome, HatboxError>, name: &str) -> Result<TestStat, String> {
    match outcome {
        Ok(TestOutcome::Ran(mut s)) => {
            s.name = name.to_string();
            Ok(s)
        }
        Ok(TestOutcome::Skipped(s)) => Err(s.reason),
        Err(e) => Err(e.to_string()),
    }
}
