//! Two-sample Kolmogorov-Smirnov and Anderson-Darling tests of one real marginal (the
//! callers use `w = cos theta` about an axis and `phi / 2 pi` about it).
//!
//! Both statistics depend on the data only through the ranks in the pooled sample, so they are
//! unchanged by any increasing map of the marginal and need no reference distribution.
//!
//! # Kolmogorov-Smirnov
//!
//! `D = sup_x |F_a(x) - F_b(x)|` over the two empirical distribution functions, evaluated after
//! every run of tied values. Under the null `sqrt(n_e) D` tends to Kolmogorov's law with the
//! effective size `n_e = n_a n_b / (n_a + n_b)` (Smirnov, "On the estimation of the discrepancy
//! between empirical curves of distribution for two independent samples", Bull. Math. Univ.
//! Moscou 2(2), 1939). The p-value is `P(K > (sqrt(n_e) + 0.12 + 0.11 / sqrt(n_e)) D)`, with
//! Stephens' finite-size correction as Press et al., *Numerical Recipes*, 3rd ed., sec. 14.3.3,
//! apply it to two samples. With ties (f32 data) the test is conservative.
//!
//! # Anderson-Darling, k samples (k = 2)
//!
//! Scholz and Stephens, "K-sample Anderson-Darling tests", JASA 82(399), 1987, sec. 2: with
//! the `N` pooled values' distinct values `z_1 < .. < z_L`, `l_j` the multiplicity of `z_j`,
//! `B_j = l_1 + .. + l_j` and `M_ij` the count of sample `i` at or below `z_j`,
//!
//! `A^2_kN = sum_i (1 / n_i) sum_{j < L} (l_j / N) (N M_ij - n_i B_j)^2 / (B_j (N - B_j))`,
//!
//! their form for data with ties (the EDFs taken right-continuous); without ties it is their
//! `A^2_kN = (1/N) sum_i (1/n_i) sum_{j=1}^{N-1} (N M_ij - j n_i)^2 / (j (N - j))`. (Their
//! mid-rank form `A^2_akN` has a different null variance, 0.496 instead of 0.464 at
//! `N = 16`, so it is not used with their variance formula.) Under the null its mean is
//! `k - 1` and its limit law that of `sum_j chi2_{k-1, j} / (j (j + 1))`, for `k = 2` exactly
//! the one-sample `A_inf^2` ([`crate::stats::anderson_darling::ad_limit_sf`]), of mean 1 and
//! variance `2 pi^2 / 3 - 6`. They give the exact finite-`N` null variance `sigma_N^2`
//! (without ties; a polynomial in `N` with coefficients in `H = sum 1/n_i` and two harmonic
//! sums `h`, `g`, [`scholz_stephens_variance`]; checked here by enumerating every split of 16
//! values). The p-value is the limit law's, evaluated at the statistic standardised to that
//! variance,
//! `1 + (A^2 - 1) sqrt((2 pi^2 / 3 - 6) / sigma_N^2)`: a law matched to the exact mean and
//! variance (Scholz and Stephens standardise the same way, then interpolate a table of
//! quantiles). The calibration test (`tests/compare_calibration.rs`) measures the result.

use crate::stats::anderson_darling::{ad_limit_sf, ln_ad_limit_sf};
use crate::stats::kolmogorov_smirnov::kolmogorov_sf;
use crate::stats::{PValue, TestOutcome, TestStat};
use serde_json::{json, Map};
use std::f64::consts::{LN_10, PI};

/// Fewest values in each sample (the one-sample AD bound; KS's limit is poor below it too).
pub const MIN_SAMPLES: usize = 8;

/// Runs of tied values in the merge of two ascending slices: for each distinct value, its
/// count in `a` and in `b`, in ascending order. NaN sorts last (`total_cmp`).
fn tied_runs<'s>(a: &'s [f64], b: &'s [f64]) -> impl Iterator<Item = (u64, u64)> + 's {
    let (mut i, mut j) = (0usize, 0usize);
    std::iter::from_fn(move || {
        let next = match (a.get(i), b.get(j)) {
            (Some(x), Some(y)) => {
                if x.total_cmp(y).is_le() {
                    *x
                } else {
                    *y
                }
            }
            (Some(x), None) => *x,
            (None, Some(y)) => *y,
            (None, None) => return None,
        };
        let (i0, j0) = (i, j);
        while a.get(i).is_some_and(|v| v.total_cmp(&next).is_eq()) {
            i += 1;
        }
        while b.get(j).is_some_and(|v| v.total_cmp(&next).is_eq()) {
            j += 1;
        }
        Some(((i - i0) as u64, (j - j0) as u64))
    })
}

fn too_few(name: &str, n_a: usize, n_b: usize) -> Option<TestOutcome> {
    (n_a < MIN_SAMPLES || n_b < MIN_SAMPLES).then(|| {
        TestOutcome::skipped(
            name,
            format!(
                "n_a = {n_a}, n_b = {n_b} values; the test needs at least {MIN_SAMPLES} in each sample"
            ),
        )
    })
}

fn sizes_metrics(n_a: usize, n_b: usize) -> Map<String, serde_json::Value> {
    let mut m = Map::new();
    m.insert("n_a".into(), json!(n_a));
    m.insert("n_b".into(), json!(n_b));
    m
}

/// The two-sample Kolmogorov-Smirnov test of two ascending slices (module docs).
/// Skipped below [`MIN_SAMPLES`] values in either. Metrics: `n_a`, `n_b`, `effective_n`.
pub fn ks_two_sample(name: &str, a: &[f64], b: &[f64]) -> TestOutcome {
    if let Some(s) = too_few(name, a.len(), b.len()) {
        return s;
    }
    let (na, nb) = (a.len() as f64, b.len() as f64);
    let (mut ca, mut cb, mut d) = (0u64, 0u64, 0.0f64);
    for (ra, rb) in tied_runs(a, b) {
        ca += ra;
        cb += rb;
        d = d.max((ca as f64 / na - cb as f64 / nb).abs());
    }
    let ne = na * nb / (na + nb);
    let lambda = (ne.sqrt() + 0.12 + 0.11 / ne.sqrt()) * d;
    let mut metrics = sizes_metrics(a.len(), b.len());
    metrics.insert("effective_n".into(), json!(ne));
    let p_value = PValue::from_sf(kolmogorov_sf(lambda));
    if p_value.is_upper_bound {
        // P(K > lambda) ~ 2 exp(-2 lambda^2).
        metrics.insert(
            "log10_p".into(),
            json!((2.0f64.ln() - 2.0 * lambda * lambda) / LN_10),
        );
    }
    TestOutcome::Ran(TestStat {
        name: name.to_string(),
        statistic: d,
        dof: None,
        p_value,
        metrics,
    })
}

/// Scholz and Stephens' `sigma_N^2`, the exact null variance of the k-sample statistic
/// without ties (their eq. (4)), for `k` samples of sizes `n`.
pub fn scholz_stephens_variance(n: &[u64]) -> f64 {
    let k = n.len() as f64;
    let total: u64 = n.iter().sum();
    let nf = total as f64;
    let big_h: f64 = n.iter().map(|&m| 1.0 / m as f64).sum();
    // h = sum_{i=1}^{N-1} 1/i; g = sum_{i=1}^{N-2} sum_{j=i+1}^{N-1} 1 / ((N - i) j)
    //   = sum_{i=1}^{N-2} (h_{N-1} - h_i) / (N - i).
    let h: f64 = (1..total).map(|i| 1.0 / i as f64).sum();
    let (mut g, mut h_i) = (0.0f64, 0.0f64);
    for i in 1..total.saturating_sub(1) {
        h_i += 1.0 / i as f64;
        g += (h - h_i) / (nf - i as f64);
    }
    let a = (4.0 * g - 6.0) * (k - 1.0) + (10.0 - 6.0 * g) * big_h;
    let b = (2.0 * g - 4.0) * k * k + 8.0 * h * k + (2.0 * g - 14.0 * h - 4.0) * big_h - 8.0 * h
        + 4.0 * g
        - 6.0;
    let c = (6.0 * h + 2.0 * g - 2.0) * k * k
        + (4.0 * h - 4.0 * g + 6.0) * k
        + (2.0 * h - 6.0) * big_h
        + 4.0 * h;
    let d = (2.0 * h + 6.0) * k * k - 4.0 * h * k;
    (((a * nf + b) * nf + c) * nf + d) / ((nf - 1.0) * (nf - 2.0) * (nf - 3.0))
}

/// The variance of the limit law `A_inf^2`: `sum_j 2 / (j (j + 1))^2 = 2 pi^2 / 3 - 6`.
pub const AD_LIMIT_VARIANCE: f64 = 2.0 * PI * PI / 3.0 - 6.0;

/// Scholz and Stephens' `A^2_kN` for ties (module docs) of two ascending slices, both
/// non-empty.
pub fn ad_two_sample_statistic(a: &[f64], b: &[f64]) -> f64 {
    let sizes = [a.len() as f64, b.len() as f64];
    let nf = sizes[0] + sizes[1];
    let (mut at_or_below_a, mut at_or_below_b) = (0u64, 0u64);
    let (mut sum_a, mut sum_b) = (0.0f64, 0.0f64);
    for (ra, rb) in tied_runs(a, b) {
        at_or_below_a += ra;
        at_or_below_b += rb;
        let l = (ra + rb) as f64;
        let bj = (at_or_below_a + at_or_below_b) as f64;
        // The last distinct value (B_j = N) ends the sum.
        if bj < nf {
            let ta = nf * at_or_below_a as f64 - sizes[0] * bj;
            let tb = nf * at_or_below_b as f64 - sizes[1] * bj;
            let w = l / (nf * bj * (nf - bj));
            sum_a += w * ta * ta;
            sum_b += w * tb * tb;
        }
    }
    sum_a / sizes[0] + sum_b / sizes[1]
}

/// The two-sample Anderson-Darling test of two ascending slices, the k-sample statistic of
/// Scholz and Stephens for ties (module docs). Skipped below [`MIN_SAMPLES`] values in either.
/// Metrics: `n_a`, `n_b`, `standardized` (`(A^2 - 1) / sigma_N`), `log10_p` where the p-value
/// underflows.
pub fn ad_two_sample(name: &str, a: &[f64], b: &[f64]) -> TestOutcome {
    if let Some(s) = too_few(name, a.len(), b.len()) {
        return s;
    }
    let sizes = [a.len() as u64, b.len() as u64];
    let a2 = ad_two_sample_statistic(a, b);
    let sigma2 = scholz_stephens_variance(&sizes);
    let adjusted = 1.0 + (a2 - 1.0) * (AD_LIMIT_VARIANCE / sigma2).sqrt();
    let mut metrics = sizes_metrics(a.len(), b.len());
    metrics.insert("standardized".into(), json!((a2 - 1.0) / sigma2.sqrt()));
    let p_value = PValue::from_sf(ad_limit_sf(adjusted));
    if p_value.is_upper_bound {
        let l = ln_ad_limit_sf(adjusted) / LN_10;
        if l.is_finite() {
            metrics.insert("log10_p".into(), json!(l));
        }
    }
    TestOutcome::Ran(TestStat {
        name: name.to_string(),
        statistic: a2,
        dof: None,
        p_value,
        metrics,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ks_statistic_on_a_hand_example() {
        let a: Vec<f64> = (1..=8).map(f64::from).collect();
        let b: Vec<f64> = (1..=8).map(|i| f64::from(i) + 7.5).collect();
        let t = ks_two_sample("ks", &a, &b);
        let s = t.ran().unwrap();
        // a = 1..8, b = 8.5..15.5: at x = 8 F_a = 1 and F_b = 0, so D = 1.
        assert_eq!(s.statistic, 1.0);
        // a = 1..8 against b = 1.5..8.5: F_a - F_b is 1/8 after every a, 0 after every b.
        let c: Vec<f64> = a.iter().map(|v| v + 0.5).collect();
        let d = ks_two_sample("ks", &a, &c).ran().unwrap().statistic;
        assert!((d - 0.125).abs() < 1e-15, "{d}");
        // Ties count together: identical samples give D = 0, p = 1.
        let t = ks_two_sample("ks", &a, &a);
        assert_eq!(t.ran().unwrap().statistic, 0.0);
        assert_eq!(t.p_value().unwrap().value, 1.0);
    }

    #[test]
    fn ad_orders_interleaved_and_separated_samples() {
        // Perfectly interleaved samples (odd and even numbers) give A^2 well below its null
        // mean 1 and a p-value near 1; separated ones a tiny p-value.
        let a: Vec<f64> = (0..8).map(|i| (2 * i + 1) as f64).collect();
        let b: Vec<f64> = (0..8).map(|i| (2 * i + 2) as f64).collect();
        let t = ad_two_sample("ad", &a, &b);
        let s = t.ran().unwrap();
        assert!(s.statistic < 0.5, "{}", s.statistic);
        assert!(s.p_value.value > 0.8, "{}", s.p_value);
        // Separated samples: A^2 large, p tiny.
        let c: Vec<f64> = (0..8).map(|i| (100 + i) as f64).collect();
        let t = ad_two_sample("ad", &a, &c);
        assert!(t.p_value().unwrap().value < 1e-3);
    }

    #[test]
    fn ad_with_ties_equals_the_formula_counted_by_brute_force() {
        // A^2_kN evaluated literally: for every distinct pooled value, count by scanning.
        let a = [0.1, 0.25, 0.25, 0.3, 0.55, 0.6, 0.6, 0.8, 0.9, 0.95];
        let b = [
            0.05, 0.2, 0.25, 0.45, 0.5, 0.6, 0.72, 0.75, 0.85, 0.99, 0.999,
        ];
        let pooled: Vec<f64> = a.iter().chain(&b).copied().collect();
        let mut z = pooled.clone();
        z.sort_by(f64::total_cmp);
        z.dedup();
        let n = 21.0;
        let count = |v: &[f64], f: &dyn Fn(f64) -> bool| v.iter().filter(|&&x| f(x)).count() as f64;
        let mut want = 0.0;
        for (sample, ni) in [(&a[..], 10.0), (&b[..], 11.0)] {
            let mut inner = 0.0;
            for &zj in &z[..z.len() - 1] {
                let l = count(&pooled, &|x| x == zj);
                let bj = count(&pooled, &|x| x <= zj);
                let mij = count(sample, &|x| x <= zj);
                inner += l / n * (n * mij - ni * bj).powi(2) / (bj * (n - bj));
            }
            want += inner / ni;
        }
        let got = ad_two_sample_statistic(&a, &b);
        assert!((got - want).abs() < 1e-12 * want, "{got} vs {want}");
    }

    #[test]
    fn the_finite_variance_is_exact_by_enumeration() {
        // Every split of 1..=16 into two samples of 8 is equally likely under the null: the
        // mean and variance of A^2 over all C(16, 8) = 12870 splits are its exact moments,
        // which must equal k - 1 = 1 and Scholz and Stephens' sigma_N^2.
        let (mut sum, mut sum2, mut count) = (0.0f64, 0.0f64, 0.0f64);
        for mask in 0u32..(1 << 16) {
            if mask.count_ones() != 8 {
                continue;
            }
            let (a, b): (Vec<f64>, Vec<f64>) = (0..16).map(|i| (i, f64::from(i))).fold(
                (Vec::new(), Vec::new()),
                |(mut a, mut b), (i, v)| {
                    if mask & (1 << i) != 0 {
                        a.push(v)
                    } else {
                        b.push(v)
                    }
                    (a, b)
                },
            );
            let s = ad_two_sample_statistic(&a, &b);
            sum += s;
            sum2 += s * s;
            count += 1.0;
        }
        let mean = sum / count;
        let var = sum2 / count - mean * mean;
        assert!((mean - 1.0).abs() < 1e-12, "{mean}");
        let want = scholz_stephens_variance(&[8, 8]);
        assert!((var - want).abs() < 1e-10, "{var} vs {want}");
    }

    #[test]
    fn the_finite_variance_tends_to_the_limit() {
        let s = scholz_stephens_variance(&[50_000, 70_000]);
        assert!((s - AD_LIMIT_VARIANCE).abs() < 1e-3, "{s}");
    }
}
