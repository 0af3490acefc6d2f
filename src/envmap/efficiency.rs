//! Error against run time: RMSE of importance-sampled estimates of integrals with known
//! values, against the wall time they took; the one estimator behind the `envmap` kind's
//! `efficiency` rows, the efficiency study of the report's figures, and claim C7.
//!
//! The estimator of `I = int f(omega) w(omega) dOmega` (f the radiance, w = 1 for power or
//! `max(0, n . omega)` for irradiance) from N samples is `(1/N) sum f w / pdf`. Over R
//! independent repeats (chunk r of a stream under the seed) hatbox measures
//! `RMSE = sqrt(mean (estimate - I)^2)`, the median wall time of one estimate `t`, and the
//! efficiency `1 / (MSE t)` (Veach's thesis, 1997, sec. 2.4.2 "efficiency": the inverse of
//! variance times cost), which does not depend on N for an unbiased estimator.
//!
//! `side_by_side_runs` times several samplers together, the repeats interleaved (repeat r of
//! every integral and sampler before repeat r + 1) so that a change of a shared machine's load
//! hits every sampler alike; [`error_vs_time`] is one sampler and one integral.
//! [`variance_by_quadrature`] gives the variance of one sample without repeats, and
//! `sun_position_study` its geometric mean over sun positions. What claim C7 compares of
//! each is an [`EfficiencyEvidence`].

pub(crate) use super::error_curves::{error_curves, CurvePoint, CurvePointSource};
use super::map::EnvMap;
pub use super::quadrature_variance::{
    variance_by_quadrature, variances_by_quadrature, QuadratureVariance,
};
use super::samplers::{EnvSampler, EnvSamplerKind};
use super::scenes::{Integral, Scene};
use super::zone::map_irradiance;
use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::rng::{chunk_rng, stream_id, HatRng};
use std::time::Instant;

/// What is integrated: a procedural scene's continuous radiance, or a map's texel lookup.
#[derive(Clone, Copy, Debug)]
pub enum Integrand<'a> {
    /// A procedural scene's radiance, evaluated at the direction.
    Scene(&'a Scene),
    /// A map's piecewise-constant luminance.
    Map(&'a EnvMap),
}

impl Integrand<'_> {
    /// The radiance `L(omega)` (luminance for a map).
    #[inline]
    pub fn radiance(&self, omega: Vec3<f64>) -> f64 {
        match self {
            Integrand::Scene(s) => s.radiance(omega),
            Integrand::Map(m) => m.lookup_luminance(omega),
        }
    }

    /// The known value: the scene's closed form, or for a map `sum Y Omega` (power) and the
    /// zone-sector irradiance of `zone::map_irradiance`.
    pub fn exact(&self, integral: Integral) -> Option<f64> {
        match (self, integral) {
            (Integrand::Scene(s), i) => s.integral(i),
            (Integrand::Map(m), Integral::TotalPower) => Some(m.total_power()),
            (Integrand::Map(m), Integral::Irradiance { normal }) => map_irradiance(m, normal),
        }
    }

    /// The scene's name, or `map WxH <parametrization>`.
    pub fn name(&self) -> String {
        match self {
            Integrand::Scene(s) => s.name(),
            Integrand::Map(m) => format!(
                "map {}x{} {}",
                m.width(),
                m.height(),
                m.parametrization().name()
            ),
        }
    }
}

/// One sampler of a comparison: its short name (for labels and streams) and the sampler.
#[derive(Clone, Copy)]
pub struct Contestant<'a> {
    /// The label of its figures; also seeds its random stream.
    pub short: &'a str,
    /// The sampler.
    pub sampler: &'a dyn EnvSampler,
}

/// An integral with its known value, under the label its figures carry.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Known<'a> {
    pub label: &'a str,
    pub integral: Integral,
    pub exact: f64,
}

/// The figures of one sampler on one integral: R estimates of N samples each.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ErrorVsTime {
    /// The sampler's name.
    pub sampler: String,
    /// [`Integrand::name`].
    pub integrand: String,
    /// The integral's label (`power`, `irradiance+z`, ...).
    pub integral: String,
    /// N, the samples of one estimate.
    pub samples: u64,
    /// R, the independent estimates.
    pub repeats: u64,
    /// The known value of the integral.
    pub exact: f64,
    /// The mean of the R estimates.
    pub mean: f64,
    /// `mean - exact`.
    pub bias: f64,
    /// `sqrt(MSE)`, the root mean square of `estimate - exact` over the repeats.
    pub rmse: f64,
    /// `rmse / |exact|`.
    pub(crate) rel_rmse: f64,
    /// Median wall time of one estimate, seconds.
    pub seconds: f64,
    /// Wall time of all the repeats, seconds.
    pub(crate) total_seconds: f64,
    /// `1 / (MSE seconds)`; infinite when the estimate was exact every time.
    pub efficiency: f64,
    /// `seconds / samples`, in ns: sampling, pdf and integrand together.
    pub ns_per_sample: f64,
    /// `1 / (MSE samples)`: the inverse variance of one sample's estimate, free of timing
    /// noise (what "the same variance" compares).
    pub inverse_variance_per_sample: f64,
}

impl ErrorVsTime {
    /// The figures of `(estimate, seconds)` of each repeat.
    fn of_repeats(
        sampler: &str,
        integrand: String,
        known: &Known<'_>,
        samples: u64,
        est: &[(f64, f64)],
    ) -> ErrorVsTime {
        let exact = known.exact;
        let rf = est.len().max(1) as f64;
        let mean = est.iter().map(|e| e.0).sum::<f64>() / rf;
        let mse = est.iter().map(|e| (e.0 - exact).powi(2)).sum::<f64>() / rf;
        // The median repeat: robust to the other work of a shared machine.
        let mut times: Vec<f64> = est.iter().map(|e| e.1).collect();
        times.sort_by(f64::total_cmp);
        let seconds = times.get(times.len() / 2).copied().unwrap_or(0.0);
        ErrorVsTime {
            sampler: sampler.to_string(),
            integrand,
            integral: known.label.to_string(),
            samples,
            repeats: est.len() as u64,
            exact,
            mean,
            bias: mean - exact,
            rmse: mse.sqrt(),
            rel_rmse: mse.sqrt() / exact.abs(),
            seconds,
            total_seconds: est.iter().map(|e| e.1).sum(),
            efficiency: 1.0 / (mse * seconds),
            ns_per_sample: seconds * 1e9 / samples.max(1) as f64,
            inverse_variance_per_sample: 1.0 / (mse * samples as f64),
        }
    }

    /// The relative standard error of the MSE (and so of the efficiency) from R repeats,
    /// about `sqrt(2 / R)` for normal estimates.
    pub(crate) fn efficiency_rel_se(&self) -> f64 {
        (2.0 / self.repeats as f64).sqrt()
    }

    /// `1 / (MSE seconds)` with the MSE of quadrature `q` in place of the repeats'.
    pub(crate) fn efficiency_with(&self, q: &QuadratureVariance) -> f64 {
        1.0 / (q.variance_per_sample * (self.seconds / self.samples as f64))
    }
}

/// `(1/N) sum f w / pdf` over `n` samples (samples of pdf 0 add nothing: they cannot occur
/// where f w > 0 for a correct sampler).
#[inline(always)]
fn estimate_of(
    s: &dyn EnvSampler,
    f: impl Fn(Vec3<f64>) -> f64,
    integral: &Integral,
    n: u64,
    rng: &mut HatRng,
) -> f64 {
    let mut acc = 0.0;
    for _ in 0..n {
        let (d, p) = s.sample_with_pdf(rng);
        if p > 0.0 {
            acc += f(d) * integral.weight(d) / p;
        }
    }
    acc / n as f64
}

#[inline(never)]
fn estimate(
    s: &dyn EnvSampler,
    integrand: Integrand<'_>,
    integral: &Integral,
    n: u64,
    rng: &mut HatRng,
) -> f64 {
    match integrand {
        Integrand::Scene(scene) => estimate_of(s, |d| scene.radiance(d), integral, n, rng),
        Integrand::Map(m) => estimate_of(s, |d| m.lookup_luminance(d), integral, n, rng),
    }
}

/// How many estimates of how many samples, under which seed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Repeats {
    /// N, the samples of one estimate.
    pub samples: u64,
    /// R, the estimates.
    pub repeats: u64,
    pub seed: u64,
}

/// `(estimate, seconds)` of each repeat of every (integral, contestant) pair, interleaved by
/// repeat: `out[k][c]`; `stream(c, k)` is the stream of contestant c on integral k, whose
/// chunk r (under the seed) is repeat r.
fn interleaved(
    contestants: &[Contestant<'_>],
    integrand: Integrand<'_>,
    known: &[Known<'_>],
    plan: Repeats,
    stream: &dyn Fn(usize, usize) -> u64,
) -> Vec<Vec<Vec<(f64, f64)>>> {
    let Repeats {
        samples: n,
        repeats,
        seed,
    } = plan;
    let mut out = vec![vec![Vec::with_capacity(repeats as usize); contestants.len()]; known.len()];
    for r in 0..repeats {
        for (k, kn) in known.iter().enumerate() {
            for (c, con) in contestants.iter().enumerate() {
                let mut rng = chunk_rng(seed, stream(c, k), r);
                let t0 = Instant::now();
                let e = estimate(con.sampler, integrand, &kn.integral, n, &mut rng);
                out[k][c].push((e, t0.elapsed().as_secs_f64()));
            }
        }
    }
    out
}

/// The `(estimate, seconds)` of each repeat of every contestant on every known integral:
/// `runs[k][c]` for integral k and contestant c, repeats in order.
pub(crate) type Runs = Vec<Vec<Vec<(f64, f64)>>>;

/// Every contestant on every known integral, timed side by side (see the module doc):
/// `runs[k][c]` for integral k and contestant c. Repeat r of contestant c on integral k is
/// chunk r of the stream `stream ^ stream_id("<short>/<label>/<samples>")`;
/// [`figures_of_runs`] sums them up.
pub(crate) fn side_by_side_runs(
    contestants: &[Contestant<'_>],
    integrand: Integrand<'_>,
    known: &[Known<'_>],
    plan: Repeats,
    stream: u64,
) -> Runs {
    let samples = plan.samples;
    let streams = |c: usize, k: usize| {
        let (short, label) = (contestants[c].short, known[k].label);
        stream ^ stream_id(&format!("{short}/{label}/{samples}"))
    };
    interleaved(contestants, integrand, known, plan, &streams)
}

/// The figures of `runs` (as [`side_by_side_runs`] returns them), estimates of `samples`
/// samples each: `out[k][c]`.
pub(crate) fn figures_of_runs(
    contestants: &[Contestant<'_>],
    integrand: Integrand<'_>,
    known: &[Known<'_>],
    samples: u64,
    runs: &Runs,
) -> Vec<Vec<ErrorVsTime>> {
    runs.iter()
        .zip(known)
        .map(|(of_k, kn)| {
            of_k.iter()
                .zip(contestants)
                .map(|(est, c)| {
                    let name = c.sampler.info().name;
                    ErrorVsTime::of_repeats(name, integrand.name(), kn, samples, est)
                })
                .collect()
        })
        .collect()
}

/// RMSE and time (the median over repeats) of `repeats` estimates of `integral` of `integrand` with `samples` samples
/// each; `None` when the integral has no known value. Repeat r is chunk r of the stream
/// `stream_id(sampler name) ^ stream_id(integral label)`.
pub fn error_vs_time(
    sampler: &dyn EnvSampler,
    integrand: Integrand<'_>,
    integral: Integral,
    samples: u64,
    repeats: u64,
    seed: u64,
) -> Option<ErrorVsTime> {
    let label = integral.label();
    let known = Known {
        label: &label,
        integral,
        exact: integrand.exact(integral)?,
    };
    let name = sampler.info().name;
    let contestant = Contestant {
        short: name,
        sampler,
    };
    let stream = stream_id(name) ^ stream_id(&label);
    let plan = Repeats {
        samples,
        repeats,
        seed,
    };
    let runs = interleaved(&[contestant], integrand, &[known], plan, &|_, _| stream);
    let est = &runs[0][0];
    Some(ErrorVsTime::of_repeats(
        name,
        integrand.name(),
        &known,
        samples,
        est,
    ))
}

/// The curve over several sample counts (for the log-log plot of RMSE against time).
pub fn error_vs_time_curve(
    sampler: &dyn EnvSampler,
    integrand: Integrand<'_>,
    integral: Integral,
    sample_counts: &[u64],
    repeats: u64,
    seed: u64,
) -> Vec<ErrorVsTime> {
    sample_counts
        .iter()
        .filter_map(|&n| error_vs_time(sampler, integrand, integral, n, repeats, seed))
        .collect()
}

/// One sampler's variance by quadrature over sun positions: geometric means over the
/// (position, integral) pairs.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub(crate) struct SunPositionStudy {
    /// `rel_variance` of each (position, integral) pair, positions outer.
    pub(crate) rel_variance_each: Vec<f64>,
    /// Geometric mean of `1 / variance_per_sample`.
    pub inverse_variance_per_sample: f64,
    /// The ns per sample the efficiency is taken at (measured elsewhere).
    pub ns_per_sample: f64,
    /// `inverse_variance_per_sample / (ns_per_sample 1e-9)`.
    pub efficiency: f64,
    pub positions: usize,
    /// Wall time of the study, seconds.
    pub seconds: f64,
}

impl SunPositionStudy {
    /// The same variances with the efficiency at another sampler's `ns_per_sample` (the
    /// quadrature depends on the texels' pdf alone, which either table method shares), and
    /// `seconds` the time it took to get them.
    pub(crate) fn at_ns_per_sample(&self, ns_per_sample: f64, seconds: f64) -> SunPositionStudy {
        SunPositionStudy {
            ns_per_sample,
            efficiency: self.inverse_variance_per_sample / (ns_per_sample * 1e-9),
            seconds,
            ..self.clone()
        }
    }
}

/// Builds the sampler of a scene: `None` for a sampler without a table.
pub(crate) type Rebuild<'a> =
    dyn Fn(&Scene) -> Result<Option<Box<dyn EnvSampler>>, HatboxError> + 'a;

/// [`variances_by_quadrature`] of the sampler `rebuild` makes for each of `scenes` (`None`:
/// a sampler without a table, and the study stops there), on each of `integrals`; the
/// efficiency at `ns_per_sample`. `None` when no pair had a variance.
pub(crate) fn sun_position_study(
    scenes: &[Scene],
    integrals: &[Integral],
    ns_per_sample: f64,
    rebuild: &Rebuild<'_>,
) -> Result<Option<SunPositionStudy>, HatboxError> {
    let t0 = Instant::now();
    let mut log_inv_var = Vec::new();
    let mut rel_variance_each = Vec::new();
    for scene in scenes {
        let Some(s) = rebuild(scene)? else { break };
        for q in variances_by_quadrature(s.as_ref(), scene, integrals)
            .into_iter()
            .flatten()
        {
            log_inv_var.push(-q.variance_per_sample.ln());
            rel_variance_each.push(q.rel_variance);
        }
    }
    if log_inv_var.is_empty() {
        return Ok(None);
    }
    let gm = (log_inv_var.iter().sum::<f64>() / log_inv_var.len() as f64).exp();
    Ok(Some(SunPositionStudy {
        rel_variance_each,
        inverse_variance_per_sample: gm,
        ns_per_sample,
        efficiency: gm / (ns_per_sample * 1e-9),
        positions: scenes.len(),
        seconds: t0.elapsed().as_secs_f64(),
    }))
}

/// What an efficiency figure was taken over.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum EfficiencyOver {
    /// One integral, by its label (`power`, `irradiance+z`, ...), at the scene's own sun.
    Integral(String),
    /// The geometric mean over sun positions (`SunPositionStudy`).
    SunPositions,
}

/// What claim C7 compares of one sampler on one scene: its efficiency, inverse variance and
/// ns per sample, over an integral or over sun positions. A figure that is not finite is
/// `None` (as results.json shows it: null), and a comparison passes it by.
#[derive(Clone, Debug, PartialEq)]
pub struct EfficiencyEvidence {
    /// The sampler.
    pub sampler: EnvSamplerKind,
    /// The scene's catalog name.
    pub scene: String,
    /// The sampler's map, width x height.
    pub(crate) map_size: (usize, usize),
    /// What the figures were taken over.
    pub over: EfficiencyOver,
    /// `1 / (MSE seconds)` ([`ErrorVsTime::efficiency`]).
    pub efficiency: Option<f64>,
    /// `1 / (MSE samples)` ([`ErrorVsTime::inverse_variance_per_sample`]).
    pub inverse_variance_per_sample: Option<f64>,
    /// Nanoseconds per sample ([`ErrorVsTime::ns_per_sample`]).
    pub ns_per_sample: Option<f64>,
}

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

impl EfficiencyEvidence {
    /// The evidence of one integral's figures.
    pub(crate) fn of_integral(
        sampler: EnvSamplerKind,
        scene: &str,
        map_size: (usize, usize),
        r: &ErrorVsTime,
    ) -> EfficiencyEvidence {
        EfficiencyEvidence {
            sampler,
            scene: scene.to_string(),
            map_size,
            over: EfficiencyOver::Integral(r.integral.clone()),
            efficiency: finite(r.efficiency),
            inverse_variance_per_sample: finite(r.inverse_variance_per_sample),
            ns_per_sample: finite(r.ns_per_sample),
        }
    }

    /// The evidence of a sun-position study.
    pub(crate) fn of_sun_positions(
        sampler: EnvSamplerKind,
        scene: &str,
        map_size: (usize, usize),
        s: &SunPositionStudy,
    ) -> EfficiencyEvidence {
        EfficiencyEvidence {
            sampler,
            scene: scene.to_string(),
            map_size,
            over: EfficiencyOver::SunPositions,
            efficiency: finite(s.efficiency),
            inverse_variance_per_sample: finite(s.inverse_variance_per_sample),
            ns_per_sample: finite(s.ns_per_sample),
        }
    }
}
