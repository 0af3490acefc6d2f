//! The library API for a renderer's own `cargo test`: hand hatbox a sampler closure (or an
//! iterator of directions) and a target, get the family's results and a one-line verdict.
//!
//! ```no_run
//! use hatbox::api::UniformityCheck;
//! use hatbox::targets::Target;
//!
//! let report = UniformityCheck::new(Target::UniformSphere)
//!     .samples(1 << 20)
//!     .run_f64(|rng| {
//!         let (u, v) = (hatbox::rng::uniform_f64(rng), hatbox::rng::uniform_f64(rng));
//!         let z = 2.0 * v - 1.0;
//!         let r = (1.0 - z * z).max(0.0).sqrt();
//!         let phi = std::f64::consts::TAU * u;
//!         [r * phi.cos(), r * phi.sin(), z]
//!     });
//! assert!(report.passed(), "{}", report.one_line());
//! ```

mod comparison;
pub use comparison::{Comparison, ComparisonReport};

use crate::checks::uniformity::{
    with_threads, FamilyResult, FamilySpec, FamilyVerdict, IterReader, UniformityFamily,
};
use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::real::Precision;
use crate::rng::{stream_id, HatRng};
use crate::samplers::{Sampler, SamplerInfo, Uniforms};
use crate::targets::Target;

/// A configured uniformity check: target, sample count, seed, level and threads.
#[derive(Clone, Debug)]
pub struct UniformityCheck {
    /// The density the directions should follow (the null of every test of the family).
    pub target: Target,
    /// Directions drawn.
    pub samples: u64,
    /// Seed of the generator streams handed to the sampler closure.
    pub seed: u64,
    /// The family-wise level: the family rejects when a Holm-corrected p-value is below it.
    pub alpha: f64,
    /// Worker threads; `None` uses all cores.
    pub threads: Option<usize>,
    /// Replaces the default family (see [`FamilySpec::default_for`]).
    pub family: Option<FamilySpec>,
    /// Leave out the serial tests (see [`UniformityCheck::unordered`]).
    pub unordered: bool,
}

/// What a check found.
#[derive(Clone, Debug, serde::Serialize)]
pub struct CheckReport {
    /// Every test's statistic and p-value.
    pub result: FamilyResult,
    /// The family's decision at `alpha`, after Holm.
    pub verdict: FamilyVerdict,
}

impl CheckReport {
    /// No test of the family rejected the target.
    pub fn passed(&self) -> bool {
        self.verdict.passed
    }
    /// The verdict in one line (`PASS`, `INCONCLUSIVE` or `FAIL`, and why).
    pub fn one_line(&self) -> String {
        self.verdict.one_line()
    }
}

impl UniformityCheck {
    /// 2^20 samples, seed 1, alpha 1e-3, all cores.
    pub fn new(target: Target) -> UniformityCheck {
        UniformityCheck {
            target,
            samples: 1 << 20,
            seed: 1,
            alpha: 1e-3,
            threads: None,
            family: None,
            unordered: false,
        }
    }
    /// Draws `n` directions.
    pub fn samples(mut self, n: u64) -> Self {
        self.samples = n;
        self
    }
    /// Seeds the generator streams.
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }
    /// Sets the family-wise level.
    pub fn alpha(mut self, alpha: f64) -> Self {
        self.alpha = alpha;
        self
    }
    /// Runs on `threads` worker threads.
    pub fn threads(mut self, threads: usize) -> Self {
        self.threads = Some(threads);
        self
    }
    /// The directions are not meant to be independent in the order given, so leave out the
    /// serial tests ([`crate::stats::serial`]): a low-discrepancy (quasi-Monte Carlo) sequence
    /// is dependent by design, and fails them; so does a sorted set of directions.
    pub fn unordered(mut self) -> Self {
        self.unordered = true;
        self
    }

    fn family(&self, precision: Precision, n: u64) -> Result<UniformityFamily, HatboxError> {
        let mut spec = self
            .family
            .clone()
            .unwrap_or_else(|| FamilySpec::default_for(self.target.clone(), n, precision));
        if self.unordered {
            spec.serial = None;
        }
        UniformityFamily::new(spec)
    }

    fn finish(
        &self,
        family: &UniformityFamily,
        data: crate::checks::uniformity::FamilyData,
    ) -> CheckReport {
        let result = family.evaluate(data);
        let verdict = result.verdict(self.alpha);
        CheckReport { result, verdict }
    }

    /// Checks any [`Sampler`] in the given precision.
    pub fn run_sampler(
        &self,
        sampler: &dyn Sampler,
        precision: Precision,
    ) -> Result<CheckReport, HatboxError> {
        let family = self.family(precision, self.samples)?;
        let stream = stream_id(&sampler.info().name);
        let data = with_threads(self.threads, || {
            family.run_sampler(sampler, precision, self.samples, self.seed, stream, &|_| {})
        })?;
        Ok(self.finish(&family, data))
    }

    /// Checks an f64 sampler closure; it gets a seeded generator per chunk (the
    /// [`crate::rng`] uniform makers, or any `rand` API, draw from it).
    ///
    /// # Panics
    /// When the family cannot be built, which only a custom [`FamilySpec`] can cause.
    pub fn run_f64<F>(&self, f: F) -> CheckReport
    where
        F: Fn(&mut HatRng) -> Vec3<f64> + Send + Sync,
    {
        let s = ClosureSampler::new(
            self.target.clone(),
            move |rng: &mut HatRng| f(rng),
            |_: &mut HatRng| [0.0f32; 3],
        );
        self.run_sampler(&s, Precision::F64)
            .expect("the default family is always valid")
    }

    /// Checks an f32 sampler closure (unit-norm tolerance of f32 data).
    ///
    /// # Panics
    /// As [`UniformityCheck::run_f64`].
    pub fn run_f32<F>(&self, f: F) -> CheckReport
    where
        F: Fn(&mut HatRng) -> Vec3<f32> + Send + Sync,
    {
        let s = ClosureSampler::new(
            self.target.clone(),
            |_: &mut HatRng| [0.0f64; 3],
            move |rng: &mut HatRng| f(rng),
        );
        self.run_sampler(&s, Precision::F32)
            .expect("the default family is always valid")
    }

    /// Checks directions from an iterator (all of it; `samples` only sizes the default
    /// family). `precision` is the precision they were computed in.
    pub fn run_iter<I>(
        &self,
        directions: I,
        precision: Precision,
    ) -> Result<CheckReport, HatboxError>
    where
        I: Iterator<Item = Vec3<f64>> + Send,
    {
        let family = self.family(precision, self.samples)?;
        let mut reader = IterReader(directions);
        let data = with_threads(self.threads, || family.run_reader(&mut reader, &|_| {}))??;
        if data.vectors.n == 0 {
            return Err(HatboxError::Invalid("no directions".into()));
        }
        Ok(self.finish(&family, data))
    }
}

/// A sampler made of closures, for the API.
struct ClosureSampler<A, B> {
    info: SamplerInfo,
    f64: A,
    f32: B,
}

impl<A, B> ClosureSampler<A, B> {
    fn new(target: Target, f64: A, f32: B) -> Self {
        ClosureSampler {
            info: SamplerInfo {
                name: "user".into(),
                claims: target,
                true_density: None,
                defect: None,
                uniforms: Uniforms::Expected(f64::NAN),
                map: None,
            },
            f64,
            f32,
        }
    }
}

impl<A, B> Sampler for ClosureSampler<A, B>
where
    A: Fn(&mut HatRng) -> Vec3<f64> + Send + Sync,
    B: Fn(&mut HatRng) -> Vec3<f32> + Send + Sync,
{
    fn info(&self) -> &SamplerInfo {
        &self.info
    }
    fn sample_f64(&self, rng: &mut HatRng) -> Vec3<f64> {
        (self.f64)(rng)
    }
    fn sample_f32(&self, rng: &mut HatRng) -> Vec3<f32> {
        (self.f32)(rng)
    }
    fn pdf(&self, _omega: Vec3<f64>) -> Option<f64> {
        None
    }
}
