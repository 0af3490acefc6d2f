//! From accumulated data to test statistics: every test of the family, or the reason it was
//! skipped, before any multiple-testing correction.

use super::{
    FamilyData, FamilyResult, FamilyTest, UniformityFamily, MARGINAL_MIN_SAMPLES,
    SOBOLEV_MIN_SAMPLES,
};
use crate::error::HatboxError;
use crate::stats::chi_square::{g_test, pearson_chi_square};
use crate::stats::max_cell::max_cell_deviation;
use crate::stats::serial::independence_chi_square;
use crate::stats::{anderson_darling, kolmogorov_smirnov, Partition, TestOutcome, TestStat};

impl UniformityFamily {
    /// Turns accumulated data into test statistics (no correction yet).
    pub fn evaluate(&self, data: &FamilyData) -> FamilyResult {
        let n_tested = data.vectors.n - data.vectors.non_finite;
        let mut tests = Vec::new();
        let mut max_err: f64 = 0.0;
        for (b, counts) in self.binnings.iter().zip(&data.counts) {
            let name = format!("{}-chi2", b.name);
            match &b.probs {
                Ok(p) => {
                    max_err = max_err.max(b.max_abs_error);
                    tests.push(FamilyTest {
                        binned: true,
                        name: name.clone(),
                        result: as_result(
                            pearson_chi_square(counts, p, self.spec.min_expected),
                            &name,
                        ),
                    });
                    if self.spec.max_cell {
                        let mname = format!("{}-max", b.name);
                        tests.push(FamilyTest {
                            binned: true,
                            result: as_result(Ok(max_cell_deviation(&mname, counts, p)), &mname),
                            name: mname,
                        });
                    }
                    if self.spec.g_test {
                        let gname = format!("{}-g", b.name);
                        tests.push(FamilyTest {
                            binned: true,
                            name: gname.clone(),
                            result: as_result(g_test(counts, p, self.spec.min_expected), &gname),
                        });
                    }
                }
                Err(reason) => tests.push(FamilyTest {
                    binned: true,
                    name,
                    result: Err(format!("no exact cell probabilities: {reason}")),
                }),
            }
        }
        if self.spec.sobolev {
            if n_tested >= SOBOLEV_MIN_SAMPLES {
                for s in data.sobolev.finish() {
                    let name = s.name().to_string();
                    tests.push(FamilyTest {
                        binned: false,
                        result: as_result(Ok(s), &name),
                        name,
                    });
                }
            } else {
                tests.push(FamilyTest {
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
                    binned: false,
                    result: as_result(Ok(s), &name),
                    name,
                });
            }
            let name = format!("serial-cube-{}-chi2", sp.m);
            tests.push(FamilyTest {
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
