//! The Anderson-Darling test of values against a fully specified U(0, 1).
//!
//! For sorted values `u_(1) <= .. <= u_(n)`,
//! `A^2 = -n - (1/n) sum_i (2i - 1) [ln u_(i) + ln(1 - u_(n+1-i))]`
//! (Anderson and Darling, Ann. Math. Statist. 23(2), 1952; JASA 49, 1954).
//!
//! p-values follow Marsaglia and Marsaglia, "Evaluating the Anderson-Darling distribution",
//! JSS 9(2), 2004: `P(A_n^2 < z) = x + errfix(n, x)` with `x` the limiting cdf, here written
//! as survival functions. The null is fully specified, so these are the right p-values (not
//! those for a normal with estimated parameters, which `statrs` gives).
//!
//! # The limiting law's upper tail, `s(z) = P(A_inf^2 > z)`
//!
//! - `z < 12`: `1 - ADinf(z)`, with the paper's series for the cdf ("about 15 digit
//!   accuracy"; in f64 here it matches 40-digit values to 3e-11 absolute, 5e-9 relative at
//!   `z = 10`). The paper's short `adinf` fit is not used: it is off by up to 2e-5 near
//!   `z = 1` and by a factor 2 at `z = 10`.
//! - `z >= 12`: an expansion of the exact law. `A_inf^2 = sum_j X_j / (j (j+1))` with `X_j`
//!   iid chi2(1) (Anderson and Darling 1952), so with `R` the terms `j >= 2`,
//!   `s(z) = E[erfc(sqrt(z - R))]`. Tilting `R` by `e^R` (whose mean is
//!   `prod_{j>=2} (1 - 2/(j(j+1)))^(-1/2) = sqrt 3`) gives exactly
//!   `s(z) = sqrt(3) e^-z E'[h(z - R')]`, with `h(t) = e^t erfc(sqrt t)` and
//!   `R' = sum_{k>=1} X_k / (k (k+3))` (neglecting `P'(R' > z) ~ e^-2z`). `E'[h]` is
//!   expanded about the mean `11/18` of `R'` to sixth order using its cumulants
//!   `kappa_m = 2^(m-1) (m-1)! sum_k (k (k+3))^-m`. Relative error against the 40-digit law:
//!   8e-5 at `z = 4`, 1e-5 at 6, 2e-7 at 10, 4e-8 at 12, decreasing further. So
//!   `s ~ sqrt(3 / (pi z)) e^-z`, and `ln s` stays
//!   finite far beyond the f64 range (reported as `log10_p`).
//!
//! # Finite n
//!
//! `errfix(n, x)` is the paper's, with one change in its branch `x > 0.8`: there the paper's
//! quintic `g3(x)` is `g3(1) = -6e-4` at `x = 1`, a residual of the fit (the true correction
//! vanishes at `x = 1`, where both laws reach 1), which would put a floor of `6e-4 / n` under
//! every p-value. We use `g3(x) - g3(1) (x - 0.8) / 0.2`: it differs from the paper by at most
//! `6e-4 / n` (inside the paper's stated accuracy, "off at the 5th, rarely at the 4th digit"),
//! agrees with it at 0.8, and vanishes at 1, so that in the tail the correction is relative:
//! `p = s (1 + 0.4747 / n + O(s / n))`. The paper advises against `n < 7`; below
//! [`MIN_SAMPLES`] the test is skipped. Far in the tail (`A^2` comparable to `sqrt n` or more)
//! the finite-n law departs from the limit by more than `errfix` models; p-values there are
//! orders of magnitude below any gate threshold, and are reported as computed.
//!
//! # Floors
//!
//! p-values below `1e-300` (`A^2 > ~687`) are reported as the bound, with `log10_p` from
//! `ln s(z)`. Values at exactly 0 or 1 (which discretised data produce) are moved
//! `2^-53` inside the interval, adding at most `37 / n` per such value to `A^2`.

use super::{PValue, TestOutcome, TestStat};
use crate::fastmath::{ln, ln_1p, select_f64, with_widest_vectors};
use serde_json::{json, Map};
use std::f64::consts::{LN_10, PI};

/// Fewest values the test runs on (Marsaglia and Marsaglia: not well suited to n < 7).
pub const MIN_SAMPLES: usize = 7;

/// Values at 0 or 1 are moved this far inside.
const BOUNDARY: f64 = f64::EPSILON / 2.0;

/// The Anderson-Darling test of `values` against U(0, 1). Sorts `values` in place.
///
/// Values outside [0, 1] (NaN included) are outside the support: the p-value is the bound
/// `< 1e-300`, the metrics give their count, and the statistic is that of the values clamped
/// into [0, 1]. Skipped below [`MIN_SAMPLES`] values.
///
/// Metrics: `n`, `outside_support`, `log10_p` when the p-value underflows.
pub fn anderson_darling_uniform(values: &mut [f64]) -> TestOutcome {
    values.sort_unstable_by(f64::total_cmp);
    anderson_darling_uniform_sorted(values)
}

/// [`anderson_darling_uniform`] of values already sorted by `f64::total_cmp` (a caller that
/// runs several tests on one sample sorts it once).
pub fn anderson_darling_uniform_sorted(values: &[f64]) -> TestOutcome {
    const NAME: &str = "ad";
    if values.len() < MIN_SAMPLES {
        return TestOutcome::skipped(
            NAME,
            format!(
                "n = {} values; the Anderson-Darling p-values need at least {MIN_SAMPLES}",
                values.len()
            ),
        );
    }
    let outside = values.iter().filter(|v| !(0.0..=1.0).contains(*v)).count();
    let a2 = ad_statistic_sorted(values);
    let n = values.len() as u64;
    let mut metrics = Map::new();
    metrics.insert("n".into(), json!(n));
    let p_value = if outside > 0 {
        metrics.insert("outside_support".into(), json!(outside));
        PValue::from_sf(0.0)
    } else {
        let p = PValue::from_sf(ad_sf(n, a2));
        if p.is_upper_bound {
            let l = ln_ad_limit_sf(a2) / LN_10;
            if l.is_finite() {
                metrics.insert("log10_p".into(), json!(l));
            }
        }
        p
    };
    TestOutcome::Ran(TestStat {
        name: NAME.to_string(),
        statistic: a2,
        dof: None,
        p_value,
        metrics,
    })
}

/// `A^2` of values sorted ascending, each clamped into `[2^-53, 1 - 2^-53]` (NaN as 1).
///
/// Written as `-n - (1/n) sum_j [(2j - 1) ln u_(j) + (2n - 2j + 1) ln(1 - u_(j))]`, summed with
/// Neumaier's compensation: the sum is about `-n^2` and `A^2` is O(1), so plain summation
/// would lose `log10(n)` digits. The logarithms are branch-free ones within 1 ulp of libm's
/// (measured; `crate::fastmath`), far below the rounding of that sum.
pub(crate) fn ad_statistic_sorted(sorted: &[f64]) -> f64 {
    let n = sorted.len();
    if n == 0 {
        return f64::NAN;
    }
    let nf = n as f64;
    // The logarithms are most of the work: a block's terms go through vector lanes first
    // (branch-free logarithms with the same bits on every CPU), then into the compensated
    // sum one by one, in order.
    const TERMS_BLOCK: usize = 512;
    with_widest_vectors(
        #[inline(always)]
        || {
            let mut terms = [0.0f64; TERMS_BLOCK];
            let (mut sum, mut comp) = (0.0f64, 0.0f64);
            for (b, block) in sorted.chunks(TERMS_BLOCK).enumerate() {
                // `j + 1` for the block's first value; adding the small index to it is exact.
                let first = (b * TERMS_BLOCK + 1) as f64;
                for (i, (t, &v)) in terms.iter_mut().zip(block).enumerate() {
                    let u = select_f64(v.is_nan(), 1.0, v).clamp(BOUNDARY, 1.0 - BOUNDARY);
                    let j1 = first + (i as i32) as f64;
                    *t = (2.0 * j1 - 1.0) * ln(u) + (2.0 * (nf - j1) + 1.0) * ln_1p(-u);
                }
                for &term in &terms[..block.len()] {
                    let t = sum + term;
                    comp += if sum.abs() >= term.abs() {
                        (sum - t) + term
                    } else {
                        (term - t) + sum
                    };
                    sum = t;
                }
            }
            -nf - (sum + comp) / nf
        },
    )
}

/// `P(A_n^2 > z)` for `n` values (see the module documentation).
pub(crate) fn ad_sf(n: u64, z: f64) -> f64 {
    if n == 0 || z.is_nan() {
        return f64::NAN;
    }
    let s = ad_limit_sf(z);
    let nf = n as f64;
    if s >= 0.2 {
        // x = 1 - s <= 0.8: the paper's two lower branches, exactly.
        let x = 1.0 - s;
        let c = 0.01265 + 0.1757 / nf;
        let correction = if x < c {
            let t = x / c;
            let v = t.sqrt() * (1.0 - t) * (49.0 * t - 102.0);
            v * (0.0037 / (nf * nf) + 0.00078 / nf + 0.00006) / nf
        } else {
            let t = (x - c) / (0.8 - c);
            let v = -0.00022633
                + (6.54034 - (14.6538 - (14.458 - (8.259 - 1.91864 * t) * t) * t) * t) * t;
            v * (0.04213 + 0.01365 / nf) / nf
        };
        return (s - correction).clamp(0.0, 1.0);
    }
    // x > 0.8, in powers of s = 1 - x, with the fit's residual at x = 1 removed.
    let b = g3_about_one();
    let r = (b[1] + 5.0 * b[0]) + s * (b[2] + s * (b[3] + s * (b[4] + s * b[5])));
    (s * (1.0 - r / nf)).clamp(0.0, 1.0)
}

/// Taylor coefficients `b_k` of the paper's `g3(1 - s) = sum_k b_k s^k`, from its
/// coefficients in `x`: `b_k = (-1)^k sum_{i>=k} C(i, k) a_i`.
fn g3_about_one() -> [f64; 6] {
    const A: [f64; 6] = [
        -130.2137, 745.2337, -1705.091, 1950.646, -1116.360, 255.7844,
    ];
    let binom = |i: usize, k: usize| -> f64 {
        (0..k).fold(1.0, |acc, r| acc * (i - r) as f64 / (r + 1) as f64)
    };
    std::array::from_fn(|k| {
        let s: f64 = (k..6).map(|i| binom(i, k) * A[i]).sum();
        if k % 2 == 0 {
            s
        } else {
            -s
        }
    })
}

/// `P(A_inf^2 > z)`, the limiting law's survival function: `1 - ad_limit_cdf` below
/// `z = 12` (where `p > 1.7e-6`), the tail expansion of the module documentation above.
pub fn ad_limit_sf(z: f64) -> f64 {
    if z.is_nan() {
        return f64::NAN;
    }
    if z < TAIL_FROM {
        return (1.0 - ad_limit_cdf(z)).clamp(0.0, 1.0);
    }
    ln_tail(z).exp()
}

/// Where the tail expansion takes over from the series: both are about 1e-8 relative here
/// (measured: the series' complement 5e-9 at `z = 10`, the expansion 4e-8 at 12).
const TAIL_FROM: f64 = 12.0;

/// `ln P(A_inf^2 > z)`, finite for any finite `z` (for reporting p-values below 1e-300).
pub(crate) fn ln_ad_limit_sf(z: f64) -> f64 {
    if z < TAIL_FROM {
        ad_limit_sf(z).ln()
    } else {
        ln_tail(z)
    }
}

/// `P(A_inf^2 < z)` by Marsaglia and Marsaglia's (2004) series for Anderson and Darling's
/// (1954) formula, "about 15 digit accuracy":
/// `ADinf(z) = (1/z) sum_{j>=0} binom(-1/2, j) (4j + 1) f_j(z)`, where, with
/// `t = (4j+1)^2 pi^2 / (8z)`, `f_j(z) = sum_{i>=0} A_i (z/8)^i / i!`,
/// `A_0 = (pi / sqrt 2) e^-t / sqrt t`, `A_1 = (pi^1.5 / sqrt 2) erfc(sqrt t)` and
/// `A_{i+1} = ((i - 1/2 - t) A_i + t A_{i-1}) / i`; terms with `t > 150` vanish.
pub(crate) fn ad_limit_cdf(z: f64) -> f64 {
    // ADinf(0.01) = 5.3e-53 (paper).
    if z.is_nan() {
        return f64::NAN;
    }
    if z < 0.01 {
        return 0.0;
    }
    let mut r = 1.0 / z;
    let mut sum = r * ad_series_term(z, 0);
    for j in 1..100 {
        r *= (0.5 - j as f64) / j as f64;
        let term = (4 * j + 1) as f64 * r * ad_series_term(z, j);
        sum += term;
        if term.abs() <= 1e-17 * sum.abs() {
            break;
        }
    }
    sum.clamp(0.0, 1.0)
}

/// `f_j(z)` of [`ad_limit_cdf`].
fn ad_series_term(z: f64, j: usize) -> f64 {
    let m = (4 * j + 1) as f64;
    let t = m * m * PI * PI / (8.0 * z);
    if t > 150.0 {
        return 0.0;
    }
    let sqrt2 = std::f64::consts::SQRT_2;
    let mut a = PI / sqrt2 * (-t).exp() / t.sqrt();
    let mut b = PI * PI.sqrt() / sqrt2 * statrs::function::erf::erfc(t.sqrt());
    let mut r = z / 8.0;
    let mut f = a + b * r;
    for i in 1..400 {
        let c = ((i as f64 - 0.5 - t) * b + t * a) / i as f64;
        a = b;
        b = c;
        r *= z / (8.0 * (i + 1) as f64);
        let next = f + c * r;
        if next == f || r < 1e-300 {
            break;
        }
        f = next;
    }
    f
}

/// `sum_k (k (k+3))^-m` for m = 2..6 (to 20 digits, mpmath; the test re-sums them).
const POWER_SUMS: [f64; 5] = [
    0.078_503_866_707_013_28,
    0.016_870_453_210_145_09,
    0.004_017_984_437_415_812,
    0.000_987_162_671_333_899,
    0.000_245_172_397_444_677,
];
/// The mean of `R'`: `sum_k 1 / (k (k+3)) = (1 + 1/2 + 1/3) / 3`.
const TILTED_MEAN: f64 = 11.0 / 18.0;

/// `ln[sqrt(3) e^-z E'[h(z - R')]]`, the expansion of the module documentation.
fn ln_tail(z: f64) -> f64 {
    let kappa = |m: usize| -> f64 {
        let fact: f64 = (1..m).map(|i| i as f64).product();
        2f64.powi(m as i32 - 1) * fact * POWER_SUMS[m - 2]
    };
    let (k2, k3, k4, k5, k6) = (kappa(2), kappa(3), kappa(4), kappa(5), kappa(6));
    // Central moments of R' from its cumulants.
    let mu = [
        1.0,
        0.0,
        k2,
        k3,
        k4 + 3.0 * k2 * k2,
        k5 + 10.0 * k3 * k2,
        k6 + 15.0 * k4 * k2 + 10.0 * k3 * k3 + 15.0 * k2 * k2 * k2,
    ];
    let h = h_derivatives(z - TILTED_MEAN);
    let mut e = 0.0;
    let mut fact = 1.0;
    for j in 0..7 {
        if j > 0 {
            fact *= j as f64;
        }
        let sign = if j % 2 == 0 { 1.0 } else { -1.0 };
        e += sign * mu[j] * h[j] / fact;
    }
    0.5 * 3f64.ln() - z + e.ln()
}

/// `h(t) = e^t erfc(sqrt t)` and its first six derivatives, for `t >= 3`.
///
/// `h' = h - (pi t)^(-1/2)`, so `h^(k) = h - pi^(-1/2) sum_{j<k} c_j t^(-1/2-j)` with
/// `c_j = (-1)^j (2j-1)!! / 2^j`, the coefficients of the asymptotic series
/// `h ~ pi^(-1/2) sum_j c_j t^(-1/2-j)`. For `t < 50`, `h` comes from `erfc`; beyond, from
/// that series (30 terms, whose ratio `(2j+1) / (2t)` stays below 0.61), and each derivative is
/// its remainder, which avoids the cancellation of the difference form.
fn h_derivatives(t: f64) -> [f64; 7] {
    let inv_sqrt_pi = 1.0 / PI.sqrt();
    let mut c = [0.0f64; 31];
    c[0] = 1.0;
    for j in 1..31 {
        c[j] = -c[j - 1] * (2 * j - 1) as f64 / 2.0;
    }
    let term = |j: usize| inv_sqrt_pi * c[j] * t.powf(-0.5 - j as f64);
    let mut out = [0.0f64; 7];
    if t < 50.0 {
        let h = t.exp() * statrs::function::erf::erfc(t.sqrt());
        let mut partial = 0.0;
        for (k, o) in out.iter_mut().enumerate() {
            *o = h - partial;
            partial += term(k);
        }
    } else {
        for (k, o) in out.iter_mut().enumerate() {
            *o = (k..31).map(term).sum();
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `P(A_inf^2 > z)` to 15 digits: Anderson and Darling's (1954) series for the cdf,
    /// evaluated with mpmath at 80 to 90 digits (its integrals by tanh-sinh quadrature);
    /// Marsaglia's recursion for the same series, also in mpmath, agrees to 15 digits.
    const LIMIT_SF: [(f64, f64); 14] = [
        (0.5, 0.746814373530344),
        (1.0, 0.357266673214019),
        (1.5, 0.17647537284205),
        (2.0, 0.0918367749412521),
        (2.492, 0.0500221863596079),
        (3.0, 0.0273647883340264),
        (3.857, 0.0102411532298612),
        (4.0, 0.00871818691391329),
        (6.0, 0.000967451941520923),
        (8.0, 0.000113814155726583),
        (10.0, 1.38150354106859e-5),
        (20.0, 4.46507153831192e-10),
        (50.0, 2.65562414446257e-23),
        (100.0, 3.62838309821115e-45),
    ];

    #[test]
    fn limit_law_against_high_precision_values() {
        for (z, want) in LIMIT_SF {
            let got = ad_limit_sf(z);
            if z < TAIL_FROM {
                assert!((got - want).abs() < 5e-11, "z={z}: {got} vs {want}");
            } else {
                assert!((got / want - 1.0).abs() < 1e-7, "z={z}: {got} vs {want}");
            }
        }
        // The tail expansion where the series is still exact: the documented errors.
        for (z, tol) in [(4.0, 1e-4), (6.0, 2e-5), (8.0, 2e-6), (10.0, 3e-7)] {
            let want = LIMIT_SF.iter().find(|r| r.0 == z).unwrap().1;
            let got = ln_tail(z).exp();
            assert!((got / want - 1.0).abs() < tol, "z={z}: {got} vs {want}");
        }
        // Continuity at the switch.
        let (a, b) = (ad_limit_sf(TAIL_FROM - 1e-12), ad_limit_sf(TAIL_FROM));
        assert!((a / b - 1.0).abs() < 1e-7, "{a} {b}");
        // Far beyond the f64 range the log stays right: s ~ sqrt(3/(pi z)) e^-z (1 - 0.194/z).
        let z = 2000.0;
        let lead = 0.5 * (3.0 / (PI * z)).ln() - z + (1.0 - 0.1944 / z).ln();
        assert!((ln_ad_limit_sf(z) - lead).abs() < 1e-6);
    }

    #[test]
    fn published_percentage_points() {
        // Upper percentage points of A^2 for a fully specified null, n = infinity
        // (Stephens, JASA 69, 1974, table 1A: 1.933 at 10%, 2.492 at 5%), and the 1% and
        // 0.1% points solved to 8 digits from the high-precision law: 3.878125, 5.9694013.
        assert!((ad_limit_sf(1.933) - 0.10).abs() < 2e-4);
        assert!((ad_limit_sf(2.492) - 0.05).abs() < 1e-4);
        assert!((ad_limit_sf(3.878125) / 0.01 - 1.0).abs() < 1e-3);
        assert!((ad_limit_sf(5.9694013) / 0.001 - 1.0).abs() < 1e-4);
    }

    #[test]
    fn power_sums_and_tail_constants() {
        for (m, &want) in (2..=6i32).zip(&POWER_SUMS) {
            let mut s = 0.0;
            for k in (1..200_000u64).rev() {
                let kf = k as f64;
                s += (kf * (kf + 3.0)).powi(-m);
            }
            assert!((s / want - 1.0).abs() < 1e-12, "m={m}: {s} vs {want}");
        }
        // sqrt 3 = prod_{j>=2} (1 - 2 / (j (j+1)))^(-1/2): the partial product to J is
        // (J + 2) / (3 J), which tends to 1/3.
        let mut prod = 1.0;
        for j in 2..1_000_000u64 {
            let jf = j as f64;
            prod *= 1.0 - 2.0 / (jf * (jf + 1.0));
        }
        assert!((prod - 1.0 / 3.0).abs() < 1e-5);
    }

    #[test]
    fn finite_n_correction_follows_the_paper_and_vanishes_in_the_tail() {
        // Where s >= 0.2 the correction is the paper's; a direct transcription of its AD()
        // (the cdf) must give 1 - ad_sf.
        let paper_cdf = |n: f64, z: f64| {
            let x = 1.0 - ad_limit_sf(z);
            let c = 0.01265 + 0.1757 / n;
            if x < c {
                let t = x / c;
                let v = t.sqrt() * (1.0 - t) * (49.0 * t - 102.0);
                x + v * (0.0037 / (n * n) + 0.00078 / n + 0.00006) / n
            } else {
                let t = (x - c) / (0.8 - c);
                let v = -0.00022633
                    + (6.54034 - (14.6538 - (14.458 - (8.259 - 1.91864 * t) * t) * t) * t) * t;
                x + v * (0.04213 + 0.01365 / n) / n
            }
        };
        for n in [7u64, 10, 100] {
            for z in [0.1, 0.3, 0.6, 1.0, 1.2] {
                let p = ad_sf(n, z);
                let want = paper_cdf(n as f64, z).clamp(0.0, 1.0);
                assert!((1.0 - p - want).abs() < 1e-14, "n={n} z={z}");
            }
        }
        // Above x = 0.8: within 6e-4/n of the paper's g3 form, equal at x = 0.8.
        let g3 = |x: f64| {
            -130.2137
                + (745.2337 - (1705.091 - (1950.646 - (1116.360 - 255.7844 * x) * x) * x) * x) * x
        };
        for n in [10u64, 1000] {
            for z in [1.5, 2.0, 3.0, 5.0] {
                let s = ad_limit_sf(z);
                let paper_p = s - g3(1.0 - s) / n as f64;
                assert!((ad_sf(n, z) - paper_p).abs() <= 6e-4 / n as f64 + 1e-15);
            }
        }
        // In the far tail the correction is relative, 1 + 0.4747 / n.
        let z = 40.0;
        let ratio = ad_sf(10, z) / ad_limit_sf(z);
        assert!((ratio - (1.0 + 0.4747 / 10.0)).abs() < 1e-3, "{ratio}");
    }

    #[test]
    fn statistic_on_a_hand_example_and_support() {
        // n = 1: A^2 = -1 - ln u - ln(1 - u); at u = 1/2, 2 ln 2 - 1.
        assert!((ad_statistic_sorted(&[0.5]) - (2.0 * 2f64.ln() - 1.0)).abs() < 1e-15);
        // n = 2, u = (0.25, 0.75): -2 - (1/2)[ln .25 + ln .25 + 3 (ln .75 + ln .75)].
        let want = -2.0 - 0.5 * (2.0 * 0.25f64.ln() + 6.0 * 0.75f64.ln());
        assert!((ad_statistic_sorted(&[0.25, 0.75]) - want).abs() < 1e-14);
        let mut v = vec![0.1, 0.2, 0.3, 0.4, 0.5, 0.6, -0.1];
        let t = anderson_darling_uniform(&mut v).ran().unwrap().clone();
        assert!(t.p_value.is_upper_bound);
        assert_eq!(t.metrics["outside_support"], json!(1));
        assert!(matches!(
            anderson_darling_uniform(&mut [0.5; 6]),
            TestOutcome::Skipped(_)
        ));
        // A value at exactly 0 is tolerated (it happens with discretised data).
        let mut v: Vec<f64> = (0..1000).map(|i| i as f64 / 1000.0).collect();
        let t = anderson_darling_uniform(&mut v).ran().unwrap().clone();
        assert!(t.p_value.value > 0.5, "{}", t.p_value);
    }

    #[test]
    fn gross_departure_reports_log_p() {
        let mut v: Vec<f64> = (0..100_000).map(|i| 0.5 * (i as f64 + 0.5) / 1e5).collect();
        let t = anderson_darling_uniform(&mut v).ran().unwrap().clone();
        assert!(t.p_value.is_upper_bound);
        let l = t.metrics["log10_p"].as_f64().unwrap();
        assert!(l < -300.0 && l.is_finite(), "{l}");
    }
}
