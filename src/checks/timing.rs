//! Timing: nanoseconds per sample of one sampler, side by side with what it is measured
//! against, and the acceptance rate of the rejection samplers.
//!
//! # What is timed
//!
//! Rounds of three batches of `batch_len` samples into a buffer reused across batches: the
//! sampler (its `fill_*` form, or one `sample_*` call a sample through `&dyn Sampler`, as a
//! renderer holding the trait object calls it), the *two-uniform baseline* (two uniforms a
//! sample from [`crate::rng`], stored as `[u, v, 0]` in the same buffer type, so the baseline
//! pays the same stores; it is the cost of the random numbers a two-uniform sampler cannot
//! avoid) and rand_distr's `UnitSphere` (Marsaglia 1972, the peer a Rust user reaches for).
//! The order of the three rotates from round to round, so none always runs first after the
//! others have warmed the caches. A few warm-up rounds are run and discarded.
//!
//! Each batch gives ns per sample = elapsed / `batch_len`. Reported: the median over the
//! batches and the interquartile range (quartiles by linear interpolation between order
//! statistics, Hyndman and Fan 1996, definition 7). The ratios are the medians of the
//! per-round ratios (sampler batch / baseline batch of the same round): the three batches of
//! a round run within a millisecond of each other, so a load change on the shared machine
//! moves both and the ratio keeps still. Nothing here asserts a time.
//!
//! # Acceptance
//!
//! A rejection sampler (one whose catalog facts state an acceptance) draws `n` samples counting the trials
//! they took. The rate `n / trials` is given with a 99.9% Wilson score interval (Wilson, "Probable
//! inference, the law of succession, and statistical inference", JASA 22, 1927) on `n`
//! successes in `trials` trials. The trial count is negative binomial (n is fixed), not
//! binomial, but the estimate `n / T` has the binomial variance `p (1 - p) / T` to first order
//! (delta method: `Var T = n (1 - p) / p^2`), so the interval is the binomial one; with the
//! `n >= 1e4` samples a suite gives it the difference is far below its width. The exact
//! values: `pi / 6` (the ball's share of the cube) and `pi / 4` (the disk's share of the
//! square).

use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::real::Precision;
use crate::rng::{uniform_f64, uniform_pair_f32, HatRng};
use crate::samplers::{Sampler, Uniforms};
use rand::Rng;
use rand_distr::UnitSphere;
use statrs::distribution::{ContinuousCDF, Normal};
use std::hint::black_box;
use std::time::Instant;

/// Samples per timed batch when the budget allows: 2^16 directions (1.5 MiB in f64) are
/// enough for the timer's resolution (tens of ns) to vanish and stay in L2/L3.
pub const BATCH_LEN: usize = 1 << 16;
/// The fewest timed batches (rounds) a measurement takes, so the quartiles mean something.
pub const MIN_BATCHES: usize = 5;
/// Warm-up rounds, run and discarded.
pub const WARMUP_ROUNDS: usize = 3;
/// Coverage of the acceptance interval.
pub const ACCEPTANCE_LEVEL: f64 = 0.999;

/// Which form of the sampler is timed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Form {
    /// `fill_f64` / `fill_f32` over the batch.
    Batch,
    /// One `sample_f64` / `sample_f32` call a sample through `&dyn Sampler`.
    Single,
}

impl Form {
    /// The word results.json uses: `batch` or `single`.
    pub fn name(self) -> &'static str {
        match self {
            Form::Batch => "batch",
            Form::Single => "single",
        }
    }
}

/// How long to measure: `batches` rounds of `batch_len` samples.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TimingConfig {
    /// Samples a timed round.
    pub batch_len: usize,
    /// Timed rounds.
    pub batches: usize,
    /// Untimed rounds run first (caches, branch predictors, CPU clock).
    pub warmup_rounds: usize,
}

impl TimingConfig {
    /// `samples` timed samples of the sampler (the baselines take as many again each):
    /// batches of [`BATCH_LEN`] (smaller when the budget is under [`MIN_BATCHES`] batches),
    /// at least [`MIN_BATCHES`] of them.
    pub fn for_samples(samples: u64) -> TimingConfig {
        let per_batch = (samples / MIN_BATCHES as u64).clamp(1, BATCH_LEN as u64) as usize;
        let batches = (samples / per_batch as u64).max(MIN_BATCHES as u64) as usize;
        TimingConfig {
            batch_len: per_batch,
            batches,
            warmup_rounds: WARMUP_ROUNDS,
        }
    }
}

/// The median and interquartile range of a set of values.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Spread {
    /// Second quartile.
    pub median: f64,
    /// First quartile.
    pub lo: f64,
    /// Third quartile.
    pub hi: f64,
}

impl Spread {
    /// Quartiles by linear interpolation (Hyndman-Fan type 7); NaN for no values.
    pub fn of(values: &[f64]) -> Spread {
        let mut v: Vec<f64> = values.to_vec();
        v.sort_by(f64::total_cmp);
        Spread {
            median: quantile(&v, 0.5),
            lo: quantile(&v, 0.25),
            hi: quantile(&v, 0.75),
        }
    }
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let h = (sorted.len() - 1) as f64 * q;
    let i = h.floor() as usize;
    let j = (i + 1).min(sorted.len() - 1);
    sorted[i] + (h - i as f64) * (sorted[j] - sorted[i])
}

/// One sampler timed in one precision and form, with its baselines from the same rounds.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct TimingData {
    /// The sampler's catalog name.
    pub sampler: String,
    /// `f64` or `f32`.
    pub precision: &'static str,
    /// [`Form::name`].
    pub form: &'static str,
    /// Samples a timed round.
    pub batch_len: usize,
    /// Timed rounds.
    pub batches: usize,
    /// ns per sample of the sampler.
    pub ns_per_sample: Spread,
    /// ns per sample of the two-uniform baseline.
    pub rng_ns_per_sample: Spread,
    /// ns per sample of rand_distr's `UnitSphere`.
    pub rand_distr_ns_per_sample: Spread,
    /// Per-round sampler / baseline time.
    pub ratio_to_rng: Spread,
    /// Per-round sampler / `UnitSphere` time.
    pub ratio_to_rand_distr: Spread,
    /// From the sampler's [`crate::samplers::SamplerInfo`]: fixed, or the expected number.
    pub uniforms_per_sample: f64,
}

/// The measured acceptance rate of a rejection sampler.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Acceptance {
    /// Samples kept.
    pub samples: u64,
    /// Trials run (kept and rejected).
    pub trials: u64,
    /// `samples / trials`.
    pub rate: f64,
    /// Lower end of the Wilson score interval at [`Acceptance::level`] (Wilson, "Probable
    /// inference, the law of succession, and statistical inference", JASA 22, 1927).
    pub lo: f64,
    /// Upper end of that interval.
    pub hi: f64,
    /// Its confidence level.
    pub level: f64,
    /// The exact acceptance probability.
    pub exact: f64,
}

impl Acceptance {
    /// The interval covers the exact acceptance probability: the measured rate agrees with it
    /// at [`Acceptance::level`].
    pub fn contains_exact(&self) -> bool {
        self.lo <= self.exact && self.exact <= self.hi
    }
}

/// The float type of a timed buffer, with the per-precision forms of everything timed.
trait Lane: Copy + Default + Send + 'static {
    fn fill(s: &dyn Sampler, rng: &mut HatRng, out: &mut [Vec3<Self>]);
    fn one(s: &dyn Sampler, rng: &mut HatRng) -> Vec3<Self>;
    fn two_uniforms(rng: &mut HatRng) -> Vec3<Self>;
    fn unit_sphere(rng: &mut HatRng) -> Vec3<Self>;
}

impl Lane for f64 {
    fn fill(s: &dyn Sampler, rng: &mut HatRng, out: &mut [Vec3<f64>]) {
        s.fill_f64(rng, out)
    }
    #[inline(always)]
    fn one(s: &dyn Sampler, rng: &mut HatRng) -> Vec3<f64> {
        s.sample_f64(rng)
    }
    #[inline(always)]
    fn two_uniforms(rng: &mut HatRng) -> Vec3<f64> {
        [uniform_f64(rng), uniform_f64(rng), 0.0]
    }
    #[inline(always)]
    fn unit_sphere(rng: &mut HatRng) -> Vec3<f64> {
        rng.sample(UnitSphere)
    }
}

impl Lane for f32 {
    fn fill(s: &dyn Sampler, rng: &mut HatRng, out: &mut [Vec3<f32>]) {
        s.fill_f32(rng, out)
    }
    #[inline(always)]
    fn one(s: &dyn Sampler, rng: &mut HatRng) -> Vec3<f32> {
        s.sample_f32(rng)
    }
    #[inline(always)]
    fn two_uniforms(rng: &mut HatRng) -> Vec3<f32> {
        let (u, v) = uniform_pair_f32(rng);
        [u, v, 0.0]
    }
    #[inline(always)]
    fn unit_sphere(rng: &mut HatRng) -> Vec3<f32> {
        rng.sample(UnitSphere)
    }
}

/// Seconds of one batch of `what` into `out`.
#[inline(never)]
fn timed<L: Lane>(
    what: usize,
    s: &dyn Sampler,
    form: Form,
    rng: &mut HatRng,
    out: &mut [Vec3<L>],
) -> f64 {
    let t0 = Instant::now();
    match (what, form) {
        (0, Form::Batch) => L::fill(s, rng, out),
        (0, Form::Single) => {
            for o in out.iter_mut() {
                *o = L::one(s, rng);
            }
        }
        (1, _) => {
            for o in out.iter_mut() {
                *o = L::two_uniforms(rng);
            }
        }
        _ => {
            for o in out.iter_mut() {
                *o = L::unit_sphere(rng);
            }
        }
    }
    black_box(&mut *out);
    t0.elapsed().as_secs_f64()
}

fn measure<L: Lane>(
    s: &dyn Sampler,
    form: Form,
    config: &TimingConfig,
    rngs: &mut [HatRng; 3],
    progress: &dyn Fn(u64),
) -> [Vec<f64>; 3] {
    let mut out = vec![[L::default(); 3]; config.batch_len];
    let mut secs: [Vec<f64>; 3] = std::array::from_fn(|_| Vec::with_capacity(config.batches));
    for round in 0..config.warmup_rounds + config.batches {
        for k in 0..3 {
            let what = (round + k) % 3;
            let t = timed::<L>(what, s, form, &mut rngs[what], &mut out);
            if round >= config.warmup_rounds {
                secs[what].push(t);
            }
        }
        if round >= config.warmup_rounds {
            progress(config.batch_len as u64);
        }
    }
    secs
}

/// Expected uniforms a sample, from the sampler's info.
pub fn uniforms_per_sample(s: &dyn Sampler) -> f64 {
    match s.info().uniforms {
        Uniforms::Fixed(n) => f64::from(n),
        Uniforms::Expected(x) => x,
    }
}

/// Times `sampler` in `precision` and `form` against the two-uniform baseline and
/// `UnitSphere`, interleaved (module docs). `rngs` are the generators of the sampler and the
/// two baselines; `progress` is told of every timed batch of the sampler (in samples).
/// An error for an empty configuration.
pub fn time_sampler(
    sampler: &dyn Sampler,
    precision: Precision,
    form: Form,
    config: &TimingConfig,
    rngs: &mut [HatRng; 3],
    progress: &dyn Fn(u64),
) -> Result<TimingData, HatboxError> {
    if config.batch_len == 0 || config.batches == 0 {
        return Err(HatboxError::Invalid(format!(
            "timing {}: batch_len and batches must be at least 1, got {} and {}",
            sampler.info().name,
            config.batch_len,
            config.batches
        )));
    }
    let secs = match precision {
        Precision::F64 => measure::<f64>(sampler, form, config, rngs, progress),
        Precision::F32 => measure::<f32>(sampler, form, config, rngs, progress),
    };
    let ns = |v: &[f64]| -> Vec<f64> {
        v.iter()
            .map(|t| t * 1e9 / config.batch_len as f64)
            .collect()
    };
    let ratio = |a: &[f64], b: &[f64]| -> Vec<f64> {
        a.iter()
            .zip(b)
            .map(|(x, y)| x / y.max(f64::MIN_POSITIVE))
            .collect()
    };
    Ok(TimingData {
        sampler: sampler.info().name.clone(),
        precision: precision.name(),
        form: form.name(),
        batch_len: config.batch_len,
        batches: config.batches,
        ns_per_sample: Spread::of(&ns(&secs[0])),
        rng_ns_per_sample: Spread::of(&ns(&secs[1])),
        rand_distr_ns_per_sample: Spread::of(&ns(&secs[2])),
        ratio_to_rng: Spread::of(&ratio(&secs[0], &secs[1])),
        ratio_to_rand_distr: Spread::of(&ratio(&secs[0], &secs[2])),
        uniforms_per_sample: uniforms_per_sample(sampler),
    })
}

/// The `level` Wilson score interval for `successes` of `trials`.
pub fn wilson_interval(successes: u64, trials: u64, level: f64) -> (f64, f64) {
    if trials == 0 {
        return (0.0, 1.0);
    }
    let z = Normal::standard().inverse_cdf(0.5 + 0.5 * level);
    let n = trials as f64;
    let p = successes as f64 / n;
    let z2n = z * z / n;
    let centre = (p + 0.5 * z2n) / (1.0 + z2n);
    let half = z / (1.0 + z2n) * (p * (1.0 - p) / n + 0.25 * z2n / n).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// Draws `n` samples of `sampler` in `precision` counting trials, and the acceptance rate
/// with its [`ACCEPTANCE_LEVEL`] interval against the exact rate its catalog facts state;
/// `None` for a sampler that does not reject ([`SamplerFacts::rejection`]).
///
/// [`SamplerFacts::rejection`]: crate::samplers::SamplerFacts::rejection
pub fn acceptance(
    sampler: &dyn Sampler,
    precision: Precision,
    n: u64,
    rng: &mut HatRng,
) -> Result<Option<Acceptance>, HatboxError> {
    let name = &sampler.info().name;
    let Some(exact) = crate::samplers::facts(name).rejection.map(|r| r.acceptance) else {
        return Ok(None);
    };
    let mut trials: u64 = 0;
    for _ in 0..n {
        let t = sampler.sample_trials(precision, rng).ok_or_else(|| {
            HatboxError::Invalid(format!(
                "sampler '{name}' states an acceptance rate but counts no trials"
            ))
        })?;
        trials += u64::from(t);
    }
    let (lo, hi) = wilson_interval(n, trials, ACCEPTANCE_LEVEL);
    Ok(Some(Acceptance {
        samples: n,
        trials,
        rate: if trials == 0 {
            f64::NAN
        } else {
            n as f64 / trials as f64
        },
        lo,
        hi,
        level: ACCEPTANCE_LEVEL,
        exact,
    }))
}

pub mod versus;

#[cfg(test)]
mod tests;
