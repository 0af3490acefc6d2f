//! What the calibration tests share: the binomial interval of a rejection count and the
//! check that a set of p-values looks like an iid U(0, 1) sample.

#![allow(dead_code)]

use hatbox::stats::kolmogorov_smirnov::ks_uniform;
use hatbox::stats::TestOutcome;
use statrs::distribution::{Binomial, DiscreteCDF};

/// The central interval `[lo, hi]` holding Binomial(n, p) with probability >= `level`:
/// `P(X < lo) <= (1 - level) / 2` and `P(X > hi) <= (1 - level) / 2`.
pub fn binomial_interval(n: u64, p: f64, level: f64) -> (u64, u64) {
    let b = Binomial::new(p, n).unwrap();
    let tail = 0.5 * (1.0 - level);
    let lo = (0..=n)
        .find(|&k| k > 0 && b.cdf(k - 1) > tail)
        .map_or(0, |k| k - 1);
    let hi = (0..=n).find(|&k| b.sf(k) <= tail).unwrap_or(n);
    (lo, hi)
}

/// Asserts that `p_values` (a) pass a KS test against U(0, 1) at level `ks_level` and (b)
/// fall below 0.01 a number of times inside the central 99.9% interval of
/// Binomial(len, 0.01). Both thresholds come from the null distribution of the check itself.
pub fn assert_uniform_p_values(what: &str, p_values: &[f64], ks_level: f64) {
    let mut v = p_values.to_vec();
    let ks = match ks_uniform(&mut v) {
        TestOutcome::Ran(t) => t,
        TestOutcome::Skipped(s) => panic!("{s}"),
    };
    assert!(
        ks.p_value.value >= ks_level,
        "{what}: p-values are not uniform: KS D = {}, p = {}",
        ks.statistic,
        ks.p_value
    );
    let n = p_values.len() as u64;
    let below = p_values.iter().filter(|&&p| p < 0.01).count() as u64;
    let (lo, hi) = binomial_interval(n, 0.01, 0.999);
    assert!(
        (lo..=hi).contains(&below),
        "{what}: {below} of {n} p-values below 0.01, outside [{lo}, {hi}]"
    );
}
