//! The two-sample API: does sampler B draw the same law of directions as sampler A, how far
//! apart can they be, and what does each cost?
//!
//! ```no_run
//! use hatbox::api::Comparison;
//! use hatbox::samplers::{build, SamplerParams};
//!
//! let a = build("equal-area-cylindrical", &SamplerParams::default()).unwrap();
//! let b = build("equal-area-cylindrical-fast", &SamplerParams::default()).unwrap();
//! let report = Comparison::new().samples(1 << 20).run(a.as_ref(), b.as_ref()).unwrap();
//! assert!(report.passed(), "{}", report.one_line());
//! assert!(report.certifies(0.02), "TV bound {}", report.result.equivalence.tv_upper);
//! ```

use super::ClosureSampler;
use crate::checks::compare::{
    cost_side_by_side, importance_estimate, ComparisonFamily, ComparisonResult, ComparisonSpec,
    CostSideBySide, EfficiencySideBySide,
};
use crate::checks::uniformity::{with_threads, FamilyVerdict};
use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::real::Precision;
use crate::rng::{stream_id, HatRng};
use crate::samplers::Sampler;
use crate::targets::Target;
use std::sync::Arc;

/// A configured comparison of two samplers.
#[derive(Clone, Debug)]
pub struct Comparison {
    /// Directions drawn from A.
    pub samples_a: u64,
    /// Directions drawn from B.
    pub samples_b: u64,
    /// Run seed: A and B are drawn from two streams of it.
    pub seed: u64,
    /// Family-wise error rate (Holm), in (0, 1); the bounds' confidence is `1 - alpha`.
    pub alpha: f64,
    /// The precision both samplers are run in.
    pub precision: Precision,
    /// Axis of the marginal tests.
    pub axis: Vec3<f64>,
    /// Time both samplers ([`crate::checks::compare::cost_side_by_side`]) with this many timed
    /// samples each; `None` (the default) skips timing.
    pub timing_samples: Option<u64>,
    /// Worker threads for the timing-free part (results do not depend on it).
    pub threads: Option<usize>,
    /// Replaces the default family ([`ComparisonSpec::default_for`]).
    pub spec: Option<ComparisonSpec>,
    /// An integrand `f`: each sampler's variance of `f / pdf` and efficiency are reported
    /// ([`crate::checks::compare::integrand`]).
    pub integrand: Option<IntegrandFn>,
}

/// An integrand on the sphere, shared by the clones of a [`Comparison`].
#[derive(Clone)]
pub struct IntegrandFn(pub Arc<dyn Fn(Vec3<f64>) -> f64 + Send + Sync>);

impl std::fmt::Debug for IntegrandFn {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("IntegrandFn(..)")
    }
}

/// What a comparison found.
#[derive(Clone, Debug, serde::Serialize)]
pub struct ComparisonReport {
    /// Every test and the equivalence bounds.
    pub result: ComparisonResult,
    /// The Holm-corrected decision at `alpha`.
    pub verdict: FamilyVerdict,
    /// Both samplers timed side by side, when asked for ([`Comparison::timed`]) or needed
    /// for the efficiencies.
    pub cost: Option<CostSideBySide>,
    /// Variance of `f / pdf` and efficiency of each, with an integrand
    /// ([`Comparison::integrand`]).
    pub efficiency: Option<EfficiencySideBySide>,
}

impl ComparisonReport {
    /// Every test held (A and B are not told apart at the family's level).
    pub fn passed(&self) -> bool {
        self.verdict.passed
    }
    /// The verdict in one line, then the equivalence bound, then the cost when timed.
    pub fn one_line(&self) -> String {
        let e = &self.result.equivalence;
        let mut s = format!(
            "{}; TV on {} < {:.4} at {} confidence (the counts can certify {:.4} at best)",
            self.verdict.one_line(),
            e.partition,
            e.tv_upper,
            e.confidence,
            e.tv_resolution
        );
        if let Some(c) = &self.cost {
            s.push_str("; ");
            s.push_str(&c.one_line());
        }
        s
    }
    /// The verdict and the cost in one sentence, e.g. `B is equal in distribution to A (no
    /// test told them apart), and is 2.10x more efficient than A (...)`: "equal in distribution" when every test held,
    /// "differs in distribution from A" when one rejected, "not decided" otherwise.
    pub fn summary(&self) -> String {
        let law = if self.verdict.passed {
            "is equal in distribution to A (no test told them apart)"
        } else if self.verdict.inconclusive {
            "is not decided equal or different in distribution"
        } else {
            "differs in distribution from A"
        };
        match (&self.efficiency, &self.cost) {
            (Some(e), _) => format!("B {law}, and {}", e.one_line()),
            (None, Some(c)) => format!("B {law}; {}", c.one_line()),
            (None, None) => format!("B {law}"),
        }
    }

    /// The family held and the total variation bound on the equivalence partition is below
    /// `epsilon`: the claim "B differs from A by less than epsilon" a refactor needs.
    pub fn certifies(&self, epsilon: f64) -> bool {
        self.passed() && self.result.equivalence.certifies(epsilon)
    }
}

impl Default for Comparison {
    fn default() -> Self {
        Comparison::new()
    }
}

impl Comparison {
    /// 2^20 samples of each, seed 1, alpha 1e-3, f64, axis +z, no timing.
    pub fn new() -> Comparison {
        Comparison {
            samples_a: 1 << 20,
            samples_b: 1 << 20,
            seed: 1,
            alpha: 1e-3,
            precision: Precision::F64,
            axis: crate::targets::Z_AXIS,
            timing_samples: None,
            threads: None,
            spec: None,
            integrand: None,
        }
    }
    /// Also report each sampler's variance of `f / pdf` and its efficiency `1 / (variance x
    /// time)`; both samplers must have a density ([`Sampler::pdf`]), and they are timed
    /// ([`Comparison::timed`], else with `min(samples, 2^20)` timed samples).
    pub fn integrand(mut self, f: impl Fn(Vec3<f64>) -> f64 + Send + Sync + 'static) -> Self {
        self.integrand = Some(IntegrandFn(Arc::new(f)));
        self
    }
    /// `n` directions from each sampler.
    pub fn samples(mut self, n: u64) -> Self {
        self.samples_a = n;
        self.samples_b = n;
        self
    }
    /// Different sample counts for A and B.
    pub fn samples_each(mut self, n_a: u64, n_b: u64) -> Self {
        self.samples_a = n_a;
        self.samples_b = n_b;
        self
    }
    /// The run seed.
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }
    /// The family-wise error rate.
    pub fn alpha(mut self, alpha: f64) -> Self {
        self.alpha = alpha;
        self
    }
    /// The precision both samplers run in.
    pub fn precision(mut self, precision: Precision) -> Self {
        self.precision = precision;
        self
    }
    /// The axis of the marginal tests.
    pub fn axis(mut self, axis: Vec3<f64>) -> Self {
        self.axis = axis;
        self
    }
    /// Also time both samplers, `n` timed samples each.
    pub fn timed(mut self, n: u64) -> Self {
        self.timing_samples = Some(n);
        self
    }
    /// Worker threads (results do not depend on them).
    pub fn threads(mut self, threads: usize) -> Self {
        self.threads = Some(threads);
        self
    }

    fn family(&self) -> Result<ComparisonFamily, HatboxError> {
        let mut spec = self
            .spec
            .clone()
            .unwrap_or_else(|| ComparisonSpec::default_for(self.samples_a.min(self.samples_b)));
        spec.axis = self.axis;
        ComparisonFamily::new(spec)
    }

    /// Compares two samplers: `samples_a` directions of A and `samples_b` of B in
    /// [`Comparison::precision`], drawn from independent streams (also when A and B are the
    /// same sampler). An error for an `alpha` outside (0, 1) or a bad axis.
    pub fn run(&self, a: &dyn Sampler, b: &dyn Sampler) -> Result<ComparisonReport, HatboxError> {
        if !(self.alpha > 0.0 && self.alpha < 1.0) {
            return Err(HatboxError::Invalid(format!(
                "alpha {} is outside (0, 1)",
                self.alpha
            )));
        }
        let family = self.family()?;
        let stream_a = stream_id(&format!("compare/a/{}", a.info().name));
        let stream_b = stream_id(&format!("compare/b/{}", b.info().name));
        let (sa, sb) = with_threads(self.threads, || {
            rayon::join(
                || family.summarize_sampler(a, self.precision, self.samples_a, self.seed, stream_a),
                || family.summarize_sampler(b, self.precision, self.samples_b, self.seed, stream_b),
            )
        })?;
        let result = family.compare(&sa, &sb, self.alpha)?;
        let verdict = result.verdict(self.alpha);
        let timing = self.timing_samples.or_else(|| {
            self.integrand
                .as_ref()
                .map(|_| self.samples_a.min(self.samples_b).min(1 << 20))
        });
        let cost = match timing {
            Some(n) => Some(cost_side_by_side(a, b, self.precision, n, self.seed)?),
            None => None,
        };
        let efficiency = match (&self.integrand, &cost) {
            (Some(IntegrandFn(f)), Some(c)) => {
                let f = f.as_ref();
                let (ea, eb) = with_threads(self.threads, || {
                    let ea = importance_estimate(
                        a,
                        f,
                        self.precision,
                        self.samples_a,
                        self.seed,
                        stream_a ^ 1,
                    );
                    let eb = importance_estimate(
                        b,
                        f,
                        self.precision,
                        self.samples_b,
                        self.seed,
                        stream_b ^ 1,
                    );
                    (ea, eb)
                })?;
                Some(EfficiencySideBySide::new(ea?, eb?, c))
            }
            _ => None,
        };
        Ok(ComparisonReport {
            result,
            verdict,
            cost,
            efficiency,
        })
    }

    /// Compares two f64 sampler closures; each gets a seeded generator per chunk.
    pub fn run_f64<F, G>(&self, a: F, b: G) -> Result<ComparisonReport, HatboxError>
    where
        F: Fn(&mut HatRng) -> Vec3<f64> + Send + Sync,
        G: Fn(&mut HatRng) -> Vec3<f64> + Send + Sync,
    {
        let zero32 = |_: &mut HatRng| [0.0f32; 3];
        let sa = ClosureSampler::new(Target::UniformSphere, a, zero32);
        let sb = ClosureSampler::new(Target::UniformSphere, b, zero32);
        self.clone().precision(Precision::F64).run(&sa, &sb)
    }
}
