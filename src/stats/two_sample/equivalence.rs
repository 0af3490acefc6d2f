//! Equivalence, not just difference: upper confidence bounds on how far apart two samplers'
//! laws are, on a fixed partition, from the two samples' cell counts.
//!
//! With `p_a`, `p_b` the two laws' cell probabilities on a partition of `k` cells and
//! `^p_a`, `^p_b` the observed frequencies of samples of sizes `n_a`, `n_b`:
//!
//! # Total variation on the partition
//!
//! `TV(p_a, p_b) = (1/2) sum_c |p_a(c) - p_b(c)|`, which is at most the total variation of the
//! laws themselves (a partition can only merge differences). The L1 deviation of an empirical
//! distribution obeys, for any law and any `n` (Weissman, Ordentlich, Seroussi, Verdú and
//! Weinberger, "Inequalities for the L1 deviation of the empirical distribution", HP Labs
//! HPL-2003-97, 2003, Theorem 2.1),
//!
//! `P(|^p - p|_1 >= e) <= (2^k - 2) exp(-n e^2 / 2)`,
//!
//! so with probability at least `1 - delta`, `|^p - p|_1 <= e(n, delta) = sqrt(2 (k ln 2 +
//! ln(1 / delta)) / n)`. Taking `delta = alpha / 2` for each sample and the triangle
//! inequality, with probability at least `1 - alpha`
//!
//! `TV(p_a, p_b) <= ^TV + (e(n_a, alpha/2) + e(n_b, alpha/2)) / 2`,
//!
//! a finite-sample bound with no asymptotics and no bootstrap. The second term is the
//! *resolution*: the bound the counts give when the two samples' frequencies coincide
//! exactly, so the smallest epsilon these sample sizes can ever certify ("the variants differ
//! by less than epsilon in total variation on this partition"). It shrinks as `1 / sqrt(n)`
//! and grows as `sqrt(k)`: a coarse partition certifies a smaller epsilon about a coarser
//! notion of distance.
//!
//! # The largest density ratio
//!
//! Given the pooled count `t_c = a_c + b_c` of cell `c`, `a_c` is binomial with `t_c` trials and
//! success probability `pi_c = n_a p_a(c) / (n_a p_a(c) + n_b p_b(c))` (conditioning on a sum of
//! two independent binomials' counts, as in the exact test of two Poisson rates), and the
//! ratio of the cell's probabilities is `r_c = p_a(c) / p_b(c) = pi_c / (1 - pi_c) * n_b / n_a`,
//! increasing in `pi_c`. A Clopper-Pearson interval on `pi_c` (Clopper and Pearson, "The use of
//! confidence or fiducial limits illustrated in the case of the binomial", Biometrika 26(4),
//! 1934) at level `alpha / k` for each cell, Bonferroni over the `k` cells, bounds every `r_c`
//! at once with probability at least `1 - alpha`. Reported: the largest of `max(r_c, 1 / r_c)`
//! over the cells with data, as an upper bound (infinite when some cell holds directions of one
//! sample only: then no bound follows). Cells empty in both samples give no information and
//! are counted apart.

use serde_json::json;
use statrs::distribution::{Beta, ContinuousCDF};

/// Upper confidence bounds on the distance between two laws on one partition.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Equivalence {
    /// The partition's name, e.g. `"cube-4"`.
    pub partition: String,
    /// Cells of the partition.
    pub cells: usize,
    /// Directions of A.
    pub n_a: u64,
    /// Directions of B.
    pub n_b: u64,
    /// The confidence of every bound, `1 - alpha`.
    pub confidence: f64,
    /// `(1/2) sum_c |^p_a(c) - ^p_b(c)|`.
    pub tv_observed: f64,
    /// The upper confidence bound on the total variation on the partition.
    pub tv_upper: f64,
    /// The smallest `tv_upper` these sample sizes can give (module docs).
    pub tv_resolution: f64,
    /// The upper confidence bound on `max_c max(r_c, 1 / r_c)` over cells with data.
    pub ratio_upper: f64,
    /// The observed `max(r_c, 1 / r_c)` over cells holding both samples.
    pub ratio_observed: f64,
    /// Cells empty in both samples (no information about their ratio).
    pub empty_cells: usize,
}

/// `e(n, delta) = sqrt(2 (k ln 2 + ln(1 / delta)) / n)`, the L1 deviation bound of
/// Weissman et al. (module docs); infinite for `n = 0`.
pub fn l1_deviation_bound(cells: usize, n: u64, delta: f64) -> f64 {
    if n == 0 {
        return f64::INFINITY;
    }
    (2.0 * (cells as f64 * std::f64::consts::LN_2 - delta.ln()) / n as f64).sqrt()
}

/// The smallest total variation two samples of sizes `n_a`, `n_b` can certify on a partition
/// of `cells` cells at confidence `1 - alpha`.
pub fn tv_resolution(cells: usize, n_a: u64, n_b: u64, alpha: f64) -> f64 {
    0.5 * (l1_deviation_bound(cells, n_a, alpha / 2.0)
        + l1_deviation_bound(cells, n_b, alpha / 2.0))
}

/// The Clopper-Pearson interval for a binomial proportion, `successes` of `trials`, with
/// `tail` probability in each tail. `trials > 0`.
fn clopper_pearson(successes: u64, trials: u64, tail: f64) -> (f64, f64) {
    let (x, t) = (successes as f64, trials as f64);
    let lo = if successes == 0 {
        0.0
    } else {
        Beta::new(x, t - x + 1.0).map_or(0.0, |b| b.inverse_cdf(tail))
    };
    let hi = if successes == trials {
        1.0
    } else {
        Beta::new(x + 1.0, t - x).map_or(1.0, |b| b.inverse_cdf(1.0 - tail))
    };
    (lo, hi)
}

impl Equivalence {
    /// The bounds at confidence `1 - alpha` from two samples' counts on one partition named
    /// `partition`. The count vectors must have one entry a cell (the shorter one is used).
    pub fn from_counts(partition: &str, a: &[u64], b: &[u64], alpha: f64) -> Equivalence {
        let cells = a.len().min(b.len());
        let (a, b) = (&a[..cells], &b[..cells]);
        let n_a: u64 = a.iter().sum();
        let n_b: u64 = b.iter().sum();
        let (na, nb) = (n_a.max(1) as f64, n_b.max(1) as f64);
        let tv_observed = 0.5
            * a.iter()
                .zip(b)
                .map(|(&x, &y)| (x as f64 / na - y as f64 / nb).abs())
                .sum::<f64>();
        let tv_resolution = tv_resolution(cells, n_a, n_b, alpha);
        let tail = alpha / (2.0 * cells.max(1) as f64);
        let odds_to_ratio = nb / na;
        let (mut ratio_upper, mut ratio_observed, mut empty_cells) = (1.0f64, 1.0f64, 0usize);
        for (&x, &y) in a.iter().zip(b) {
            if x + y == 0 {
                empty_cells += 1;
                continue;
            }
            if x > 0 && y > 0 {
                let r = x as f64 / y as f64 * odds_to_ratio;
                ratio_observed = ratio_observed.max(r.max(1.0 / r));
            }
            let (lo, hi) = clopper_pearson(x, x + y, tail);
            let r_hi = hi / (1.0 - hi) * odds_to_ratio;
            let r_lo = lo / (1.0 - lo) * odds_to_ratio;
            ratio_upper = ratio_upper.max(r_hi).max(1.0 / r_lo);
        }
        Equivalence {
            partition: partition.to_string(),
            cells,
            n_a,
            n_b,
            confidence: 1.0 - alpha,
            tv_observed,
            tv_upper: (tv_observed + tv_resolution).min(1.0),
            tv_resolution,
            ratio_upper,
            ratio_observed,
            empty_cells,
        }
    }

    /// Whether the bound certifies `TV < epsilon` on the partition.
    pub fn certifies(&self, epsilon: f64) -> bool {
        self.tv_upper < epsilon
    }

    /// The figures as JSON metrics (`tv_upper`, `tv_resolution`, ...).
    pub fn metrics(&self) -> serde_json::Map<String, serde_json::Value> {
        match json!(self) {
            serde_json::Value::Object(m) => m,
            _ => serde_json::Map::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resolution_follows_the_weissman_bound() {
        // k = 96, n = 1e6 each, alpha = 1e-3: e = sqrt(2 (96 ln 2 + ln 2000) / 1e6).
        let e = (2.0 * (96.0 * std::f64::consts::LN_2 + 2000f64.ln()) / 1e6).sqrt();
        let r = tv_resolution(96, 1_000_000, 1_000_000, 1e-3);
        assert!((r - e).abs() < 1e-15, "{r} vs {e}");
        // Four times the samples halve it.
        let r4 = tv_resolution(96, 4_000_000, 4_000_000, 1e-3);
        assert!((r4 - r / 2.0).abs() < 1e-15);
    }

    #[test]
    fn clopper_pearson_matches_published_values() {
        // 0 of 10 at 95%: upper 1 - 0.025^(1/10) = 0.3085; 5 of 10: (0.1871, 0.8129).
        let (lo, hi) = clopper_pearson(0, 10, 0.025);
        assert_eq!(lo, 0.0);
        assert!((hi - (1.0 - 0.025f64.powf(0.1))).abs() < 1e-9, "{hi}");
        let (lo, hi) = clopper_pearson(5, 10, 0.025);
        assert!(
            (lo - 0.187_086).abs() < 1e-5 && (hi - 0.812_914).abs() < 1e-5,
            "{lo} {hi}"
        );
    }

    #[test]
    fn bounds_cover_the_truth_and_see_a_difference() {
        // Equal frequencies: observed TV 0, the bound is the resolution, the ratio bound
        // is above 1 and finite.
        let a = vec![1000u64; 16];
        let e = Equivalence::from_counts("t", &a, &a, 1e-3);
        assert_eq!(e.tv_observed, 0.0);
        assert_eq!(e.tv_upper, e.tv_resolution);
        assert!(
            e.ratio_upper > 1.0 && e.ratio_upper < 1.5,
            "{}",
            e.ratio_upper
        );
        assert_eq!(e.ratio_observed, 1.0);
        // B puts twice A's mass in cell 0: the ratio bound's interval holds 2.
        let mut b = a.clone();
        b[0] = 2000;
        let e = Equivalence::from_counts("t", &a, &b, 1e-3);
        assert!(e.ratio_observed > 1.8 && e.ratio_upper > e.ratio_observed);
        assert!(e.tv_observed > 0.05 && e.tv_upper > e.tv_observed);
        // A cell holding one sample only: no finite ratio bound.
        b[1] = 0;
        let e = Equivalence::from_counts("t", &a, &b, 1e-3);
        assert!(e.ratio_upper.is_infinite());
        let mut z = a.clone();
        z[2] = 0;
        let mut w = a.clone();
        w[2] = 0;
        assert_eq!(Equivalence::from_counts("t", &z, &w, 1e-3).empty_cells, 1);
    }
}
