//! The Kolmogorov-Smirnov test of values against U(0, 1), with p-values from the exact
//! distribution where it is cheap and accurate asymptotics elsewhere.
//!
//! For sorted values `u_(1) <= .. <= u_(n)`: `D+ = max_i (i/n - u_(i))`,
//! `D- = max_i (u_(i) - (i-1)/n)`, `D = max(D+, D-)`. The p-value is `P(D_n >= d)`:
//!
//! | region | method | accuracy |
//! |---|---|---|
//! | `n <= 140`, `p >= 1e-3` | `1 - F_n(d)`, `F_n` exact by the Durbin matrix (Marsaglia, Tsang and Wang, "Evaluating Kolmogorov's distribution", JSS 8(18), 2003) | about 1e-13 absolute, so 1e-10 relative at the switch |
//! | `n <= 140`, `p < 1e-3`; `n > 140`, `n d^2 >= 2.2` (`p < 0.024`), `n <= 1e6`; any `d >= 1/2` | `2 P(D+ >= d)`, the one-sided tail exact by the Birnbaum-Tingey sum (Birnbaum and Tingey, Ann. Math. Statist. 22(4), 1951), O(n) terms | exact for `d >= 1/2` (the two one-sided events are disjoint); otherwise the neglected `P(D+ >= d, D- >= d)` is about `p^3 / 8` relative (Brownian-bridge limit): under 1e-10 at `p = 1e-3` (tested), 2e-6 at `p = 0.024` |
//! | `n > 140`, `n d^2 < 2.2` | `1 - F_n(d)`, `F_n` by the Pelz-Good expansion to order `n^-3/2` (`pelz_good_cdf`) | under 3.1e-6 absolute at `n = 141`, 6.4e-8 at `n = 1000` (measured against the exact law; tested) |
//! | `n > 1e6`, `n d^2 >= 2.2` | `2 exp(-(6 n d + 1)^2 / (18 n))`, i.e. `2 exp(-2 n d^2 - 2d/3 - 1/(18 n))`, the one-sided tail with its first finite-n corrections | relative error under 4e-4 at `n = 1e5` down to `p = 1e-8` (measured against the exact sum; tested), shrinking with `n` |
//!
//! This is the split of Simard and L'Ecuyer, "Computing the two-sided Kolmogorov-Smirnov
//! distribution", JSS 39(11), 2011, simplified (no Pomeranz recursion). Kolmogorov's limit
//! law with Stephens' correction `lambda = d (sqrt n + 0.12 + 0.11 / sqrt n)` (Stephens,
//! JRSS B 32(1), 1970), the usual large-n shortcut, is kept as `kolmogorov_sf` but not used
//! for p-values: measured against the exact law it is off by up to 1.0e-2 absolute at
//! `n = 141` and 4.2e-3 at `n = 1000`, and by 2 to 5% relative in the tail.
//!
//! Upper tails are computed as survival functions (sums of positive terms in log space); the
//! complement `1 - F` is taken only where `p >= 1e-3` (exact law) or `p > 0.024` (Pelz-Good),
//! where it loses nothing. p-values below 1e-300 are reported as the bound, with `log10_p` in
//! the metrics.

use super::{PValue, TestOutcome, TestStat};
use crate::fastmath::{select_f64, with_widest_vectors};
use serde_json::{json, Map};
use statrs::function::gamma::ln_gamma;
use std::f64::consts::{LN_10, PI};

/// Largest `n` for which the exact Durbin-matrix cdf is used.
pub(crate) const EXACT_MAX_N: u64 = 140;
/// Largest `n` for which the one-sided tail is summed exactly (O(n) terms).
pub(crate) const ONE_SIDED_EXACT_MAX_N: u64 = 1_000_000;
/// Below this p-value the two-sided tail is taken as twice the one-sided one.
const TAIL_SWITCH: f64 = 1e-3;

/// The Kolmogorov-Smirnov test of `values` against U(0, 1). Sorts `values` in place.
///
/// Values outside [0, 1] (NaN included) are outside the support: the p-value is then the bound
/// `< 1e-300` and the metrics give their count; the statistic is that of the values clamped to
/// [0, 1]. Skipped only when there are no values (the distribution is exact for every n >= 1).
///
/// Metrics: `n`, `d_plus`, `d_minus`, `method` (which row of the module table gave the
/// p-value), `outside_support`, `log10_p` when the p-value underflows.
pub fn ks_uniform(values: &mut [f64]) -> TestOutcome {
    values.sort_unstable_by(f64::total_cmp);
    ks_uniform_sorted(values)
}

/// [`ks_uniform`] of values already sorted by `f64::total_cmp` (a caller that runs several
/// tests on one sample sorts it once).
pub fn ks_uniform_sorted(values: &[f64]) -> TestOutcome {
    const NAME: &str = "ks";
    if values.is_empty() {
        return TestOutcome::skipped(NAME, "no values");
    }
    let outside = values.iter().filter(|v| !(0.0..=1.0).contains(*v)).count();
    let (d, d_plus, d_minus) = ks_statistic_sorted(values);
    let n = values.len() as u64;
    let mut metrics = Map::new();
    metrics.insert("n".into(), json!(n));
    metrics.insert("d_plus".into(), json!(d_plus));
    metrics.insert("d_minus".into(), json!(d_minus));
    let p_value = if outside > 0 {
        metrics.insert("outside_support".into(), json!(outside));
        PValue::from_sf(0.0)
    } else {
        let tail = ks_tail(n, d);
        metrics.insert("method".into(), json!(tail.method));
        let p = PValue::from_sf(tail.p);
        if p.is_upper_bound && tail.ln_p.is_finite() {
            metrics.insert("log10_p".into(), json!(tail.ln_p / LN_10));
        }
        p
    };
    TestOutcome::Ran(TestStat {
        name: NAME.to_string(),
        statistic: d,
        dof: None,
        p_value,
        metrics,
    })
}

/// `(D, D+, D-)` of values sorted ascending, each clamped to [0, 1] (NaN counts as 1).
///
/// The terms go four at a time into four running maxima, which are merged at the end: a
/// maximum is exact whatever the order, so this is the value of one pass in order, and the
/// two divisions a value run in vector lanes (where the CPU has them) instead of one by one.
pub(crate) fn ks_statistic_sorted(sorted: &[f64]) -> (f64, f64, f64) {
    const LANES: usize = 4;
    let n = sorted.len() as f64;
    // The terms `i/n - u_(i)` and `u_(i) - (i-1)/n` of the 0-based index `i0` (exact as a
    // float below 2^53), with `u` clamped; neither is NaN.
    let terms = |i0: f64, v: f64| {
        let u = if v.is_nan() { 1.0 } else { v.clamp(0.0, 1.0) };
        ((i0 + 1.0) / n - u, u - i0 / n)
    };
    let (mut dp, mut dm) = with_widest_vectors(
        #[inline(always)]
        || {
            let (mut dp, mut dm) = ([0.0f64; LANES], [0.0f64; LANES]);
            let mut index: [f64; LANES] = std::array::from_fn(|k| k as f64);
            let chunks = sorted.chunks_exact(LANES);
            for chunk in chunks {
                for k in 0..LANES {
                    let (p, m) = terms(index[k], chunk[k]);
                    dp[k] = select_f64(p > dp[k], p, dp[k]);
                    dm[k] = select_f64(m > dm[k], m, dm[k]);
                    index[k] += LANES as f64;
                }
            }
            let fold = |x: [f64; LANES]| x.into_iter().fold(0.0f64, |a, b| select_f64(b > a, b, a));
            (fold(dp), fold(dm))
        },
    );
    let tail = sorted.len() - sorted.len() % LANES;
    for (i, &v) in sorted.iter().enumerate().skip(tail) {
        let (p, m) = terms(i as f64, v);
        dp = dp.max(p);
        dm = dm.max(m);
    }
    (dp.max(dm), dp, dm)
}

/// `P(D_n >= d)` under the null, by the method of the module table.
pub fn ks_sf(n: u64, d: f64) -> f64 {
    ks_tail(n, d).p
}

struct Tail {
    p: f64,
    ln_p: f64,
    method: &'static str,
}

fn ks_tail(n: u64, d: f64) -> Tail {
    let exact = |p: f64, method| Tail {
        p,
        ln_p: p.ln(),
        method,
    };
    if n == 0 || d.is_nan() {
        return exact(f64::NAN, "undefined");
    }
    if d <= 0.5 / n as f64 {
        // D_n >= 1/(2n) always.
        return exact(1.0, "exact");
    }
    if d >= 1.0 {
        return Tail {
            p: 0.0,
            ln_p: f64::NEG_INFINITY,
            method: "exact",
        };
    }
    let two_one_sided = |method| {
        let ln_p = std::f64::consts::LN_2 + ln_smirnov_one_sided_sf(n, d);
        Tail {
            p: ln_p.exp().min(1.0),
            ln_p: ln_p.min(0.0),
            method,
        }
    };
    let nf = n as f64;
    if n <= EXACT_MAX_N {
        if d >= 0.5 {
            return two_one_sided("2 x one-sided exact (disjoint)");
        }
        let tail = two_one_sided("2 x one-sided exact");
        if tail.p < TAIL_SWITCH {
            return tail;
        }
        return exact(
            (1.0 - ks_cdf_exact(n as usize, d)).clamp(0.0, 1.0),
            "exact (Durbin matrix)",
        );
    }
    if nf * d * d < PELZ_GOOD_MAX_NX2 && d < 0.5 {
        return exact(
            (1.0 - pelz_good_cdf(n, d)).clamp(0.0, 1.0),
            "asymptotic (Pelz-Good)",
        );
    }
    if n <= ONE_SIDED_EXACT_MAX_N {
        return two_one_sided(if d >= 0.5 {
            "2 x one-sided exact (disjoint)"
        } else {
            "2 x one-sided exact"
        });
    }
    let ln_p = std::f64::consts::LN_2 - (6.0 * nf * d + 1.0).powi(2) / (18.0 * nf);
    Tail {
        p: ln_p.exp().min(1.0),
        ln_p: ln_p.min(0.0),
        method: "2 x one-sided asymptotic",
    }
}

/// Below this `n d^2` (where `p > 0.024`), `n > 140` uses the Pelz-Good cdf; above it, twice
/// the one-sided tail (the split of Simard and L'Ecuyer 2011, sec. 3).
const PELZ_GOOD_MAX_NX2: f64 = 2.2;

/// `P(D_n <= d)` by the Pelz-Good expansion `K0(z) + K1(z)/sqrt(n) + K2(z)/n + K3(z)/n^1.5`,
/// `z = d sqrt(n)` (Li-Chien 1956 and Korolyuk 1960, put in theta-function form for small `z`
/// by Pelz and Good, "Approximating the lower tail-areas of the Kolmogorov-Smirnov one-sample
/// statistic", JRSS B 38(2), 1976; as given by Simard and L'Ecuyer 2011, sec. 2.3). With
/// `m = 2k - 1`, `q = exp(-pi^2 / (8 z^2))`, `r = exp(-pi^2 / (2 z^2))`, all sums over
/// `k >= 1`:
///
/// - `K0 = sqrt(2pi)/z sum q^(m^2)` (Kolmogorov's limit);
/// - `K1 = sqrt(2pi)/(6 z^4) sum (pi^2 m^2 / 4 - z^2) q^(m^2)`;
/// - `K2 = sqrt(2pi)/(72 z^7) sum (6z^6 + 2z^4 + pi^2 (2z^4 - 5z^2) m^2/4 + pi^4 (1 - 2z^2)
///   m^4/16) q^(m^2) - sqrt(2pi) pi^2/(36 z^3) sum k^2 r^(k^2)`;
/// - `K3 = sqrt(2pi)/(6480 z^10) sum (-30z^6 - 90z^8 + pi^2 (135z^4 - 96z^6) m^2/4
///   + pi^4 (212z^4 - 60z^2) m^4/16 + pi^6 (5 - 30z^2) m^6/64) q^(m^2)
///   + sqrt(2pi) pi^2/(216 z^6) sum (3z^2 - pi^2 k^2) k^2 r^(k^2)`.
pub(crate) fn pelz_good_cdf(n: u64, d: f64) -> f64 {
    if d.is_nan() || d <= 0.0 {
        return 0.0;
    }
    if d >= 1.0 {
        return 1.0;
    }
    let nf = n as f64;
    let z = d * nf.sqrt();
    let (z2, z4, z6) = (z * z, z.powi(4), z.powi(6));
    let ln_q = -PI * PI / (8.0 * z2);
    if ln_q < -708.0 {
        return 0.0;
    }
    let (pi2, pi4, pi6) = (PI * PI, PI.powi(4), PI.powi(6));
    let mut s = [0.0f64; 4];
    for k in 1..=40 {
        let m = (2 * k - 1) as f64;
        let (m2, m4, m6) = (m * m, m.powi(4), m.powi(6));
        let w = (ln_q * m2).exp();
        if w == 0.0 {
            break;
        }
        s[0] += w;
        s[1] += (pi2 * m2 / 4.0 - z2) * w;
        s[2] += (6.0 * z6
            + 2.0 * z4
            + pi2 * (2.0 * z4 - 5.0 * z2) * m2 / 4.0
            + pi4 * (1.0 - 2.0 * z2) * m4 / 16.0)
            * w;
        s[3] += (-30.0 * z6 - 90.0 * z4 * z4
            + pi2 * (135.0 * z4 - 96.0 * z6) * m2 / 4.0
            + pi4 * (212.0 * z4 - 60.0 * z2) * m4 / 16.0
            + pi6 * (5.0 - 30.0 * z2) * m6 / 64.0)
            * w;
    }
    let ln_r = -pi2 / (2.0 * z2);
    let (mut e2, mut e3) = (0.0f64, 0.0f64);
    for k in 1..=40 {
        let kf = k as f64;
        let w = (ln_r * kf * kf).exp();
        if w == 0.0 {
            break;
        }
        e2 += kf * kf * w;
        e3 += (3.0 * z2 - pi2 * kf * kf) * kf * kf * w;
    }
    let c = (2.0 * PI).sqrt();
    let k0 = c / z * s[0];
    let k1 = c / (6.0 * z4) * s[1];
    let k2 = c / (72.0 * z6 * z) * s[2] - c * pi2 / (36.0 * z2 * z) * e2;
    let k3 = c / (6480.0 * z6 * z4) * s[3] + c * pi2 / (216.0 * z6) * e3;
    let sn = nf.sqrt();
    (k0 + k1 / sn + k2 / nf + k3 / (nf * sn)).clamp(0.0, 1.0)
}

/// Kolmogorov's limit law, `P(K > lambda) = 2 sum_{k>=1} (-1)^(k-1) exp(-2 k^2 lambda^2)`.
///
/// For `lambda >= 1` the alternating series is summed directly (its terms fall by
/// `exp(-6 lambda^2)` at least; the error is below the first omitted term). Below 1, where
/// `P > 0.27`, the complement of `sqrt(2 pi) / lambda sum_k exp(-(2k-1)^2 pi^2 / (8 lambda^2))`.
pub(crate) fn kolmogorov_sf(lambda: f64) -> f64 {
    if lambda.is_nan() {
        return f64::NAN;
    }
    if lambda <= 0.0 {
        return 1.0;
    }
    if lambda < 1.0 {
        let c = -PI * PI / (8.0 * lambda * lambda);
        let mut cdf = 0.0;
        for k in 1..=20 {
            let j = (2 * k - 1) as f64;
            let t = (c * j * j).exp();
            cdf += t;
            if t < 1e-17 * cdf {
                break;
            }
        }
        return (1.0 - (2.0 * PI).sqrt() / lambda * cdf).clamp(0.0, 1.0);
    }
    let c = -2.0 * lambda * lambda;
    let mut sum = 0.0;
    let mut sign = 1.0;
    for k in 1..=100 {
        let kf = k as f64;
        let t = (c * kf * kf).exp();
        sum += sign * t;
        if t <= 1e-17 * sum.abs() || t == 0.0 {
            break;
        }
        sign = -sign;
    }
    (2.0 * sum).clamp(0.0, 1.0)
}

/// `ln P(D_n^+ >= d)`, exactly, by the Birnbaum-Tingey (1951) sum
/// `P(D+ >= d) = d sum_{j=0}^{floor(n (1-d))} C(n, j) (1 - d - j/n)^(n-j) (d + j/n)^(j-1)`,
/// for `0 < d < 1`. All terms are positive; they are combined in log space
/// (log-sum-exp), so the result stays finite far below the f64 range. O(n) work.
pub(crate) fn ln_smirnov_one_sided_sf(n: u64, d: f64) -> f64 {
    if d.is_nan() || d <= 0.0 {
        return 0.0;
    }
    if d >= 1.0 {
        return f64::NEG_INFINITY;
    }
    let nf = n as f64;
    let nd = nf * d;
    let last = (nf - nd).floor().max(0.0) as u64;
    let ln_n_fact = ln_gamma(nf + 1.0);
    let log_term = |j: u64| -> f64 {
        let jf = j as f64;
        let a = (nf - jf - nd) / nf; // 1 - d - j/n, without cancelling j/n against 1
        if a <= 0.0 {
            return f64::NEG_INFINITY;
        }
        let ln_c = ln_n_fact - ln_gamma(jf + 1.0) - ln_gamma(nf - jf + 1.0);
        ln_c + (nf - jf) * a.ln() + (jf - 1.0) * (d + jf / nf).ln()
    };
    let mut max = f64::NEG_INFINITY;
    for j in 0..=last {
        max = max.max(log_term(j));
    }
    if max == f64::NEG_INFINITY {
        return f64::NEG_INFINITY;
    }
    let sum: f64 = (0..=last).map(|j| (log_term(j) - max).exp()).sum();
    d.ln() + max + sum.ln()
}

/// `F_n(d) = P(D_n < d)`, exact, by the Durbin matrix as evaluated by Marsaglia, Tsang and
/// Wang (2003): with `d = (k - h) / n`, `k` a positive integer and `0 <= h < 1`,
/// `F_n(d) = n! / n^n (H^n)_{kk}` for an `m x m` matrix `H`, `m = 2k - 1`, with entries
/// `1 / (i - j + 1)!` on and below the superdiagonal, the first column and last row reduced by
/// powers of `h`. Scaled by powers of 2 while powering to stay in range. O(m^3 log n) work:
/// meant for `n <= 140` and moderate `n d`.
pub(crate) fn ks_cdf_exact(n: usize, d: f64) -> f64 {
    if n == 0 || d.is_nan() || d <= 0.0 {
        return 0.0;
    }
    if d >= 1.0 {
        return 1.0;
    }
    let nd = n as f64 * d;
    let k = nd.floor() as usize + 1;
    let m = 2 * k - 1;
    let h = k as f64 - nd;
    let mut fact = vec![1.0f64; m + 2];
    for i in 1..m + 2 {
        fact[i] = fact[i - 1] * i as f64;
    }
    let mut hm = vec![0.0f64; m * m];
    for i in 0..m {
        for j in 0..m {
            if i + 1 >= j {
                hm[i * m + j] = 1.0;
            }
        }
    }
    for i in 0..m {
        hm[i * m] -= h.powi(i as i32 + 1);
        hm[(m - 1) * m + i] -= h.powi((m - i) as i32);
    }
    if 2.0 * h - 1.0 > 0.0 {
        hm[(m - 1) * m] += (2.0 * h - 1.0).powi(m as i32);
    }
    for i in 0..m {
        for j in 0..m {
            if i + 1 > j {
                hm[i * m + j] /= fact[i + 1 - j];
            }
        }
    }
    let (q, mut e2) = matrix_power(&hm, m, n);
    let mut s = q[(k - 1) * m + k - 1];
    // times n! / n^n, keeping s in range
    for i in 1..=n {
        s *= i as f64 / n as f64;
        if s < 1e-140 {
            s *= TWO_POW_500;
            e2 -= 500;
        }
    }
    (s * pow2(e2)).clamp(0.0, 1.0)
}

const TWO_POW_500: f64 = 3.273390607896142e150;

/// `2^e` as an f64 (0 or infinity beyond the range).
fn pow2(e: i64) -> f64 {
    let mut r = 1.0;
    let mut e = e;
    while e > 500 {
        r *= TWO_POW_500;
        e -= 500;
    }
    while e < -500 {
        r /= TWO_POW_500;
        e += 500;
    }
    r * 2f64.powi(e as i32)
}

fn mat_mul(a: &[f64], b: &[f64], m: usize) -> Vec<f64> {
    let mut c = vec![0.0; m * m];
    for i in 0..m {
        for k in 0..m {
            let aik = a[i * m + k];
            if aik != 0.0 {
                for j in 0..m {
                    c[i * m + j] += aik * b[k * m + j];
                }
            }
        }
    }
    c
}

/// `a^p` as `(matrix, e)` meaning `matrix * 2^e`, by repeated squaring with rescaling.
fn matrix_power(a: &[f64], m: usize, p: usize) -> (Vec<f64>, i64) {
    let mut result: Option<(Vec<f64>, i64)> = None;
    let mut base = (a.to_vec(), 0i64);
    let mut p = p;
    let rescale = |x: &mut (Vec<f64>, i64)| {
        let mid = x.0[(m / 2) * m + m / 2].abs();
        if mid > 1e140 {
            x.0.iter_mut().for_each(|v| *v /= TWO_POW_500);
            x.1 += 500;
        }
    };
    while p > 0 {
        if p & 1 == 1 {
            result = Some(match result {
                None => base.clone(),
                Some(r) => {
                    let mut prod = (mat_mul(&r.0, &base.0, m), r.1 + base.1);
                    rescale(&mut prod);
                    prod
                }
            });
        }
        p >>= 1;
        if p > 0 {
            base = (mat_mul(&base.0, &base.0, m), 2 * base.1);
            rescale(&mut base);
        }
    }
    result.unwrap_or_else(|| {
        let mut id = vec![0.0; m * m];
        (0..m).for_each(|i| id[i * m + i] = 1.0);
        (id, 0)
    })
}

#[cfg(test)]
mod tests;
