//! Cost side by side: ns per sample of two samplers, each timed by
//! [`crate::checks::timing::time_sampler`] in the timing kind's rounds (interleaved with the
//! two-uniform baseline), and uniforms per sample from their [`crate::samplers::SamplerInfo`].
//!
//! The speed ratio is the ratio of the two samplers' medians of per-round time over the
//! baseline's (`ratio_to_rng`): each sampler is timed in its own rounds, so dividing by the
//! baseline of the same rounds cancels a load change on a shared machine between the two
//! measurements. Nothing here is a gate.

use crate::checks::timing::{time_sampler, Form, Spread, TimingConfig};
use crate::error::HatboxError;
use crate::real::Precision;
use crate::rng::{chunk_rng, stream_id};
use crate::samplers::Sampler;

/// One sampler's cost.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Cost {
    /// The sampler's name.
    pub sampler: String,
    /// Nanoseconds per sample over the timing rounds.
    pub ns_per_sample: Spread,
    /// Per-round time over the two-uniform baseline's.
    pub ratio_to_rng: Spread,
    /// Uniforms drawn per sample (a mean for rejection samplers).
    pub uniforms_per_sample: f64,
}

/// Two samplers' costs and how they compare.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct CostSideBySide {
    /// `f32` or `f64`.
    pub precision: &'static str,
    /// Sampler A's cost.
    pub a: Cost,
    /// Sampler B's cost.
    pub b: Cost,
    /// How many times faster B is than A: `a.ratio_to_rng / b.ratio_to_rng` (medians).
    pub b_speedup: f64,
}

impl CostSideBySide {
    /// E.g. `B is 2.10x faster than A (12.3 vs 25.8 ns per sample; 2 vs 5.73 uniforms)`.
    pub fn one_line(&self) -> String {
        let (word, factor) = if self.b_speedup >= 1.0 {
            ("faster", self.b_speedup)
        } else {
            ("slower", 1.0 / self.b_speedup)
        };
        format!(
            "B ({}) is {factor:.2}x {word} than A ({}): {:.2} vs {:.2} ns per sample ({}), {} vs {} uniforms per sample",
            self.b.sampler,
            self.a.sampler,
            self.b.ns_per_sample.median,
            self.a.ns_per_sample.median,
            self.precision,
            fmt_uniforms(self.b.uniforms_per_sample),
            fmt_uniforms(self.a.uniforms_per_sample),
        )
    }
}

fn fmt_uniforms(u: f64) -> String {
    if u.is_finite() {
        format!("{u:.3}")
    } else {
        "unknown".into()
    }
}

/// Times `a` and `b` in `precision` (batch form), `samples` timed samples each, generators
/// seeded from `seed` and each sampler's name.
pub fn cost_side_by_side(
    a: &dyn Sampler,
    b: &dyn Sampler,
    precision: Precision,
    samples: u64,
    seed: u64,
) -> Result<CostSideBySide, HatboxError> {
    let config = TimingConfig::for_samples(samples);
    let cost = |s: &dyn Sampler, which: u64| -> Result<Cost, HatboxError> {
        let stream = stream_id(&s.info().name) ^ which;
        let mut rngs = std::array::from_fn(|k| chunk_rng(seed, stream, k as u64));
        let d = time_sampler(s, precision, Form::Batch, &config, &mut rngs, &|_| {})?;
        Ok(Cost {
            sampler: d.sampler,
            ns_per_sample: d.ns_per_sample,
            ratio_to_rng: d.ratio_to_rng,
            uniforms_per_sample: d.uniforms_per_sample,
        })
    };
    let ca = cost(a, 0)?;
    let cb = cost(b, 1)?;
    Ok(CostSideBySide {
        precision: precision.name(),
        b_speedup: ca.ratio_to_rng.median / cb.ratio_to_rng.median,
        a: ca,
        b: cb,
    })
}
