//! Importance samplers with an integrand, side by side: the variance of the one-sample
//! estimator `f(W) / p(W)` under each sampler, and its efficiency.
//!
//! For a sampler with density `p` (its [`Sampler::pdf`], the density it really has) and an
//! integrand `f` with `f = 0` wherever `p = 0`, `Y = f(W) / p(W)` has mean `I = integral f`
//! and variance `V = integral f^2 / p - I^2` (Veach, *Robust Monte Carlo Methods for Light
//! Transport Simulation*, 1997, sec. 2.4 and 2.5.2). A sampler that costs `t` seconds a sample
//! reaches a given error in time proportional to `V t`, so its efficiency is `1 / (V t)`
//! (Veach, sec. 2.5.1, after Hammersley and Handscomb 1964); B is `(V_A t_A) / (V_B t_B)`
//! times as efficient as A. `t` here is the ns per sample of the timing kind's rounds
//! (`compare::cost`), drawing directions only: evaluating `f` and `p` is the same work for both.
//!
//! `V` is estimated by the sample variance of `n` draws, `s^2 = sum (Y - mean)^2 / (n - 1)`,
//! whose standard error is `sqrt((mu_4 - V^2) / n)` to first order (`mu_4` the fourth central
//! moment; Cramer, *Mathematical Methods of Statistics*, 1946, sec. 27.4), estimated from the
//! same sums. The draws go through the counting engine ([`crate::checks::binning`]): each
//! chunk's sums about its own mean are merged in chunk order (Chan, Golub and LeVeque's pairwise
//! update, "Algorithms for computing the sample variance", Amer. Statist. 37(3), 1983), so the
//! estimate is bit-identical for any thread count.

use super::cost::CostSideBySide;
use crate::checks::binning::{self, Generated, SamplerDraw, Tally, CHUNK};
use crate::error::HatboxError;
use crate::geometry::{to_f64, Vec3};
use crate::real::{Precision, Real};
use crate::samplers::Sampler;

/// An integrand on the sphere.
pub type Integrand<'a> = &'a (dyn Fn(Vec3<f64>) -> f64 + Sync);

/// Central moments of `Y = f / p` over one stretch of draws.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Moments {
    n: f64,
    mean: f64,
    m2: f64,
    m3: f64,
    m4: f64,
}

impl Moments {
    /// Adds one value (the one-pass update of the central moments, Pebay 2008 for `m3`, `m4`).
    fn push(&mut self, y: f64) {
        let n1 = self.n;
        self.n += 1.0;
        let n = self.n;
        let delta = y - self.mean;
        let dn = delta / n;
        let term = delta * dn * n1;
        self.mean += dn;
        self.m4 +=
            term * dn * dn * (n * n - 3.0 * n + 3.0) + 6.0 * dn * dn * self.m2 - 4.0 * dn * self.m3;
        self.m3 += term * dn * (n - 2.0) - 3.0 * dn * self.m2;
        self.m2 += term;
    }

    /// Adds another stretch's moments (Chan et al. for `m2`; Pebay, "Formulas for robust,
    /// one-pass parallel computation of covariances and arbitrary-order statistical moments",
    /// Sandia SAND2008-6212, eq. 2.1, for `m3`, `m4`).
    fn merge(&mut self, o: &Moments) {
        if o.n == 0.0 {
            return;
        }
        if self.n == 0.0 {
            *self = *o;
            return;
        }
        let (na, nb) = (self.n, o.n);
        let n = na + nb;
        let d = o.mean - self.mean;
        let (d2, d3, d4) = (d * d, d * d * d, d * d * d * d);
        let m4 = self.m4
            + o.m4
            + d4 * na * nb * (na * na - na * nb + nb * nb) / (n * n * n)
            + 6.0 * d2 * (na * na * o.m2 + nb * nb * self.m2) / (n * n)
            + 4.0 * d * (na * o.m3 - nb * self.m3) / n;
        let m3 = self.m3
            + o.m3
            + d3 * na * nb * (na - nb) / (n * n)
            + 3.0 * d * (na * o.m2 - nb * self.m2) / n;
        self.m2 += o.m2 + d2 * na * nb / n;
        self.mean += d * nb / n;
        self.m3 = m3;
        self.m4 = m4;
        self.n = n;
    }
}

/// One worker's chunks: each chunk's moments, merged in chunk order afterwards.
struct Estimates<'a> {
    sampler: &'a dyn Sampler,
    f: Integrand<'a>,
    chunks: Vec<(u64, Moments)>,
    /// Draws where `f != 0` and the sampler's pdf is not finite and positive.
    undefined: u64,
}

impl Tally for Estimates<'_> {
    fn add_chunk<F: Real>(&mut self, k: u64, dirs: &[Vec3<F>]) {
        let mut m = Moments::default();
        for &d in dirs {
            let d = to_f64(d);
            let fx = (self.f)(d);
            let y = if fx == 0.0 {
                0.0
            } else {
                match self.sampler.pdf(d) {
                    Some(p) if p.is_finite() && p > 0.0 => fx / p,
                    _ => {
                        self.undefined += 1;
                        continue;
                    }
                }
            };
            m.push(y);
        }
        self.chunks.push((k, m));
    }

    fn merge(mut self, o: Self) -> Self {
        self.chunks.extend(o.chunks);
        self.undefined += o.undefined;
        self
    }
}

/// The estimator `f / p` of one sampler.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ImportanceEstimate {
    /// Draws used.
    pub n: u64,
    /// `mean f / p`, the estimate of `integral f`.
    pub mean: f64,
    /// The sample variance of `f / p`, the variance of one draw's estimate.
    pub variance: f64,
    /// Its standard error (module docs).
    pub variance_standard_error: f64,
}

/// Estimates the variance of `f / p` from `n` directions of `sampler` in `precision`, chunk `k`
/// drawn from `chunk_rng(seed, stream, k)`. An error when the sampler has no density, or when
/// `f` is nonzero at a drawn direction where its pdf is not finite and positive.
pub fn importance_estimate(
    sampler: &dyn Sampler,
    f: Integrand,
    precision: Precision,
    n: u64,
    seed: u64,
    stream: u64,
) -> Result<ImportanceEstimate, HatboxError> {
    let name = &sampler.info().name;
    if sampler.pdf([0.0, 0.0, 1.0]).is_none() {
        return Err(HatboxError::Invalid(format!(
            "{name} has no density, so f / pdf is not defined"
        )));
    }
    let source = Generated::new(n, CHUNK, seed, stream, SamplerDraw::new(sampler, precision));
    let tally = binning::run(&source, 0..source.chunks(), || Estimates {
        sampler,
        f,
        chunks: Vec::new(),
        undefined: 0,
    });
    if tally.undefined > 0 {
        return Err(HatboxError::Invalid(format!(
            "{name}: the integrand is nonzero at {} drawn directions where the pdf is not finite and positive",
            tally.undefined
        )));
    }
    let mut chunks = tally.chunks;
    chunks.sort_by_key(|c| c.0);
    let mut m = Moments::default();
    chunks.iter().for_each(|(_, c)| m.merge(c));
    let variance = m.m2 / (m.n - 1.0);
    let mu4 = m.m4 / m.n;
    let variance_standard_error = ((mu4 - variance * variance).max(0.0) / m.n).sqrt();
    Ok(ImportanceEstimate {
        n: m.n as u64,
        mean: m.mean,
        variance,
        variance_standard_error,
    })
}

/// Both samplers' estimators, their times and efficiencies.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct EfficiencySideBySide {
    /// A's estimator.
    pub a: ImportanceEstimate,
    /// B's estimator.
    pub b: ImportanceEstimate,
    /// A's ns per sample (median of the timing rounds).
    pub a_ns_per_sample: f64,
    /// B's ns per sample.
    pub b_ns_per_sample: f64,
    /// `1 / (variance x seconds per sample)` of A (infinite for a zero variance).
    pub a_efficiency: f64,
    /// The same for B.
    pub b_efficiency: f64,
    /// How many times as efficient B is as A: `(V_A t_A) / (V_B t_B)`.
    pub b_relative_efficiency: f64,
}

impl EfficiencySideBySide {
    /// Pairs two estimates with the times of `cost`.
    pub fn new(a: ImportanceEstimate, b: ImportanceEstimate, cost: &CostSideBySide) -> Self {
        let (ta, tb) = (cost.a.ns_per_sample.median, cost.b.ns_per_sample.median);
        let eff = |v: f64, t: f64| 1.0 / (v * t * 1e-9);
        EfficiencySideBySide {
            a_efficiency: eff(a.variance, ta),
            b_efficiency: eff(b.variance, tb),
            b_relative_efficiency: (a.variance * ta) / (b.variance * tb),
            a_ns_per_sample: ta,
            b_ns_per_sample: tb,
            a,
            b,
        }
    }

    /// `is 2.10x more efficient than A (variance 3.29 vs 0, 12.3 vs 25.8 ns per sample)`.
    pub fn one_line(&self) -> String {
        let r = self.b_relative_efficiency;
        // A variance at the round-off of the mean is a zero variance (cosine sampling of cos).
        let zero = |e: &ImportanceEstimate| e.variance <= (1e-12 * e.mean).powi(2);
        let how = if zero(&self.b) && !zero(&self.a) {
            "is infinitely more efficient than A (zero variance)".to_string()
        } else if zero(&self.a) && !zero(&self.b) {
            "is infinitely less efficient than A (A has zero variance)".to_string()
        } else if r >= 1.0 {
            format!("is {r:.2}x more efficient than A")
        } else {
            format!("is {:.2}x less efficient than A", 1.0 / r)
        };
        format!(
            "{how} (variance of f / pdf {:.4} vs {:.4}, {:.2} vs {:.2} ns per sample)",
            self.b.variance, self.a.variance, self.b_ns_per_sample, self.a_ns_per_sample
        )
    }
}

#[cfg(test)]
mod tests {
    use super::Moments;

    #[test]
    fn merged_moments_equal_the_one_pass_moments() {
        let ys: Vec<f64> = (0..1000)
            .map(|i| ((i * 37 % 101) as f64).powf(1.5))
            .collect();
        let mut whole = Moments::default();
        ys.iter().for_each(|&y| whole.push(y));
        let mut merged = Moments::default();
        for part in ys.chunks(77) {
            let mut m = Moments::default();
            part.iter().for_each(|&y| m.push(y));
            merged.merge(&m);
        }
        // The two-pass central moments, directly.
        let n = ys.len() as f64;
        let mean = ys.iter().sum::<f64>() / n;
        let central = |k: i32| ys.iter().map(|y| (y - mean).powi(k)).sum::<f64>();
        for (got, want) in [
            (merged.mean, mean),
            (merged.m2, central(2)),
            (merged.m3, central(3)),
            (merged.m4, central(4)),
            (whole.m2, central(2)),
            (whole.m4, central(4)),
        ] {
            assert!((got - want).abs() <= 1e-9 * want.abs(), "{got} vs {want}");
        }
    }
}
