//! From accumulated data to test statistics: every test of the family, or the reason it was
//! skipped, before any multiple-testing correction.

use super::{
    Binning, FamilyData, FamilyResult, FamilyTest, SerialPairs, UniformityFamily,
    MARGINAL_MIN_SAMPLES, SOBOLEV_MIN_SAMPLES,
};
use crate::error::HatboxError;
use crate::stats::chi_square::{
    chi_square_limit_stat, g_test, pearson_chi_square, pearson_statistic_range,
};
use crate::stats::max_cell::max_cell_deviation;
use crate::stats::serial::independence_chi_square;
use crate::stats::total_order_sort::sorted_by_total_order;
use crate::stats::{
    anderson_darling, kolmogorov_smirnov, PValue, Partition, TestOutcome, TestStat,
};

impl UniformityFamily {
    /// Turns accumulated data into test statistics (no correction yet). The data is consumed:
    /// the marginal tests sort the kept marginal values where they lie.
    pub fn evaluate(&self, mut data: FamilyData) -> FamilyResult {
        let n_tested = data.vectors.n - data.vectors.non_finite;
        let mut tests = Vec::new();
        let mut max_err: f64 = 0.0;
        for (b, counts) in self.binnings.iter().zip(&data.counts) {
            let p = match &b.probs {
                Ok(p) => p,
                Err(reason) => {
                    tests.push(FamilyTest {
                        binned: true,
                        name: format!("{}-chi2", b.name),
                        result: Err(format!("no exact cell probabilities: {reason}")),
                        cubature_p_range: None,
                    });
                    continue;
                }
            };
            max_err = max_err.max(b.max_abs_error);
            tests.push(self.chi2_test(b, counts, p));
            self.shifted_tests(b, counts, p, &mut tests);
        }
        if self.spec.sobolev {
            sobolev_tests(&data, n_tested, &mut tests);
        }
        if let Some(sp) = &self.serial_pairs {
            serial_tests(sp, &data, &mut tests);
        }
        if self.spec.marginals {
            marginal_tests(
                std::mem::take(&mut data.marginal_w),
                std::mem::take(&mut data.marginal_phi),
                &mut tests,
            );
        }
        FamilyResult {
            target: self.spec.target.name(),
            n: data.vectors.n,
            vectors: data.vectors,
            tests,
            max_cell_probability_error: max_err,
            pdf_integral: self.pdf_integral,
        }
    }

    /// Pearson's chi-square of binning `b` with cell probabilities `p`, and for cubature
    /// cells its p-value range over the probabilities within the error bound (the statistic
    /// is convex in each cell, so its extremes are found exactly).
    fn chi2_test(&self, b: &Binning, counts: &[u64], p: &[f64]) -> FamilyTest {
        let name = format!("{}-chi2", b.name);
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
        FamilyTest {
            binned: true,
            name,
            result: chi2,
            cubature_p_range: range,
        }
    }

    /// The scan (`-max`) and G (`-g`) tests of binning `b`, as the spec asks.
    fn shifted_tests(&self, b: &Binning, counts: &[u64], p: &[f64], tests: &mut Vec<FamilyTest>) {
        let min_e = self.spec.min_expected;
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
}

/// The Sobolev statistics, or why they were skipped.
fn sobolev_tests(data: &FamilyData, n_tested: u64, tests: &mut Vec<FamilyTest>) {
    if n_tested >= SOBOLEV_MIN_SAMPLES {
        push_outcomes(data.sobolev.finish(), tests);
    } else {
        tests.push(unbinned(
            "sobolev".into(),
            Err(format!(
                "{n_tested} directions; the chi-square limit of the Sobolev statistics needs at least {SOBOLEV_MIN_SAMPLES}"
            )),
        ));
    }
}

/// A test that bins nothing (no cell probabilities, so no cubature range).
fn unbinned(name: String, result: Result<TestStat, String>) -> FamilyTest {
    FamilyTest {
        cubature_p_range: None,
        binned: false,
        name,
        result,
    }
}

/// Each of `outcomes` as an unbinned test under its own name.
fn push_outcomes(outcomes: Vec<TestOutcome>, tests: &mut Vec<FamilyTest>) {
    for s in outcomes {
        let name = s.name().to_string();
        tests.push(unbinned(name.clone(), as_result(Ok(s), &name)));
    }
}

/// The lag-1 portmanteau statistics and the chi-square of independence of successive pairs.
fn serial_tests(sp: &SerialPairs, data: &FamilyData, tests: &mut Vec<FamilyTest>) {
    push_outcomes(data.serial.finish(&data.sobolev), tests);
    let name = format!("serial-cube-{}-chi2", sp.m);
    let pairs = independence_chi_square(&name, &data.serial_counts, sp.partition.len());
    let result = as_result(Ok(pairs), &name);
    tests.push(unbinned(name, result));
}

/// KS and Anderson-Darling on the marginals `w` and `phi / 2 pi` of the kept directions.
fn marginal_tests(marginal_w: Vec<f64>, marginal_phi: Vec<f64>, tests: &mut Vec<FamilyTest>) {
    let m = marginal_w.len() as u64;
    // Each marginal is sorted once for both of its tests, and the two marginals go side by
    // side, one thread each: at 2^22 values on 2 cores the sorts took 200-210 ms against
    // 220-255 ms for two parallel sorts in turn (measured with the comparison sort; the first
    // partition of the whole slice runs on one thread), and the tests' sums, each in its own
    // order, overlap too. Each is sorted in its own buffer: 2^22 values a marginal are 32 MiB
    // of fresh pages otherwise, whose faults took a fifth of `hatbox check`'s system time.
    let tested = |label: &str, values: Vec<f64>| -> [FamilyTest; 2] {
        let sorted = (m >= MARGINAL_MIN_SAMPLES)
            .then(|| sorted_by_total_order(values.into_iter().map(|x| x.clamp(0.0, 1.0))));
        let test = |test: &str| {
            let name = format!("{test}-{label}");
            let result = match &sorted {
                None => Err(format!(
                    "{m} directions; the {test} p-value needs at least {MARGINAL_MIN_SAMPLES}"
                )),
                Some(sorted) => {
                    let s = if test == "ks" {
                        kolmogorov_smirnov::ks_uniform_sorted(sorted)
                    } else {
                        anderson_darling::anderson_darling_uniform_sorted(sorted)
                    };
                    as_result(Ok(s), &name)
                }
            };
            unbinned(name, result)
        };
        // Two tasks, so that the core whose sort ends first takes one of the other's.
        let (ks, ad) = rayon::join(|| test("ks"), || test("ad"));
        [ks, ad]
    };
    let (w, phi) = rayon::join(|| tested("w", marginal_w), || tested("phi", marginal_phi));
    tests.extend(w);
    tests.extend(phi);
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
