//! Direction samplers: each makes directions from uniforms and states the density it really
//! has, which for the known-defect samplers (`mutant:*`) differs from the one it claims.
//!
//! Every sampler exists in f32 and f64 (`sample_f32`, `sample_f64`, same formula, evaluated in
//! that type) and draws from [`HatRng`] through the uniform makers of [`crate::rng`].
//!
//! Most samplers are one formula of a few uniforms; they also expose that formula as
//! `warp_f64` / `warp_f32`, so that the precision sweep can feed it chosen inputs (0, the
//! smallest float, 1 - ulp, ...) and compare the f32 result with the f64 one for the very same
//! uniforms.

mod axis;
mod catalog;
mod cone;
mod cosine_hemisphere;
mod cube_rejection;
mod dispatch;
mod facts;
mod gaussian;
mod hemisphere;
mod lobes;
mod marsaglia;
pub mod mutants;
mod params;
mod rand_distr_unit_sphere;
mod rejection_blocks;
mod through_map;
mod warp;

pub use axis::THETA_MAX_MIN;
pub use catalog::*;
pub(crate) use cone::{ConeNaive, ConeVersine};
pub use cosine_hemisphere::CosineHemisphere;
pub(crate) use cube_rejection::CubeRejection;
pub use facts::{Rejection, SamplerFacts, SweepRole, TrialDomain};
pub(crate) use gaussian::Gaussian;
pub(crate) use hemisphere::Hemisphere;
pub(crate) use lobes::{
    GgxNaive, GgxReflected, GgxStable, GgxVisible, GgxVisibleHeitz, HgNaive, HgStable, PhongNaive,
    PhongStable, VmfNaive, VmfStable, NAIVE_F32_COLLAPSE_BELOW,
};
pub(crate) use marsaglia::Marsaglia;
pub use params::{EntryParam, Param, SamplerParams};
pub(crate) use rand_distr_unit_sphere::RandDistrUnitSphere;
pub(crate) use through_map::ThroughMap;

pub mod equal_area_cylindrical_fast;
#[cfg(target_arch = "x86_64")]
mod equal_area_cylindrical_fast_avx2;

use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::rng::HatRng;
use crate::targets::Target;

/// How many uniforms one sample consumes.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "kind", content = "value", rename_all = "lowercase")]
pub enum Uniforms {
    /// Always this many.
    Fixed(u32),
    /// On average this many (rejection samplers and other variable-cost methods).
    Expected(f64),
}

/// What a sampler is, for reports and `hatbox list`.
#[derive(Clone, Debug)]
pub struct SamplerInfo {
    /// Registry name, e.g. `"cone-versine"` or `"mutant:pole-bias"`.
    pub name: String,
    /// The distribution it claims to sample: what a check expects of it.
    pub claims: Target,
    /// The density it really has, in words, where that differs from `claims`.
    pub true_density: Option<String>,
    /// For a known defect: the real bug it models.
    pub defect: Option<&'static str>,
    /// How many uniforms one sample consumes.
    pub uniforms: Uniforms,
    /// For a sampler that pushes uniform (u, v) through a square-to-sphere map: the map's
    /// registry name (its pdf must then be `1 / area_element`).
    pub map: Option<&'static str>,
}

/// A direction sampler in both float types, with its true density.
pub trait Sampler: Send + Sync {
    /// Its name, the distribution it claims, and what it really does.
    fn info(&self) -> &SamplerInfo;
    /// One direction, computed in f64.
    fn sample_f64(&self, rng: &mut HatRng) -> Vec3<f64>;
    /// One direction by the same formula computed in f32.
    fn sample_f32(&self, rng: &mut HatRng) -> Vec3<f32>;
    /// The density the sampler really has, with respect to solid angle, at a unit direction;
    /// `None` when it has none (all mass on a curve or a point, as for `mutant:shared-uniform`).
    fn pdf(&self, omega: Vec3<f64>) -> Option<f64>;
    /// Fills `out` with samples; samplers with a faster batch form override it.
    fn fill_f64(&self, rng: &mut HatRng, out: &mut [Vec3<f64>]) {
        for o in out {
            *o = self.sample_f64(rng);
        }
    }
    /// Fills `out` with f32 samples; the same stream as repeated [`Sampler::sample_f32`].
    fn fill_f32(&self, rng: &mut HatRng, out: &mut [Vec3<f32>]) {
        for o in out {
            *o = self.sample_f32(rng);
        }
    }
    /// How many uniforms one attempt of [`Sampler::warp_f64`] takes; 0 for a sampler whose
    /// randomness comes from a library distribution and so has no deterministic form.
    fn warp_arity(&self) -> usize {
        0
    }
    /// The deterministic core: the direction one attempt makes from `warp_arity()` given
    /// uniforms in [0, 1), by the same formula `sample_f64` uses. `None` when the attempt is
    /// rejected (rejection samplers), when `u` has the wrong length, or when the sampler has no
    /// such form.
    fn warp_f64(&self, _u: &[f64]) -> Option<Vec3<f64>> {
        None
    }
    /// For a rejection sampler ([`SamplerFacts::rejection`]): draws one sample in
    /// `precision`, by the same loop as `sample_f64` / `sample_f32`, and returns the trials it
    /// took (>= 1); `None` for a sampler that does not reject.
    fn sample_trials(&self, _precision: crate::real::Precision, _rng: &mut HatRng) -> Option<u32> {
        None
    }
    /// [`Sampler::warp_f64`] evaluated in f32, by the formula `sample_f32` uses.
    fn warp_f32(&self, _u: &[f32]) -> Option<Vec3<f32>> {
        None
    }
}

/// For the batch samplers' tests: `fill_f64` and `fill_f32` give, for every length in
/// `lengths`, exactly the samples of repeated `sample_f64` and `sample_f32` calls and leave the
/// generator in the same state; and `baseline` (the portable body, beside the dispatched one)
/// fills the same f64 directions.
#[cfg(test)]
pub(crate) fn assert_batch_equals_single(
    s: &dyn Sampler,
    seed: u64,
    lengths: &[usize],
    baseline: impl Fn(&mut HatRng, &mut [Vec3<f64>]),
) {
    use rand::RngCore;
    for &n in lengths {
        let mut a = crate::rng::chunk_rng(seed, n as u64, 0);
        let mut b = a.clone();
        let mut c = a.clone();
        let mut out64 = vec![[0.0f64; 3]; n];
        s.fill_f64(&mut a, &mut out64);
        let mut base64 = vec![[0.0f64; 3]; n];
        baseline(&mut c, &mut base64);
        assert_eq!(out64, base64, "n = {n}: baseline body");
        let mut out32 = vec![[0.0f32; 3]; n];
        s.fill_f32(&mut a, &mut out32);
        for o in &out64 {
            assert_eq!(*o, s.sample_f64(&mut b), "n = {n}");
        }
        for o in &out32 {
            assert_eq!(*o, s.sample_f32(&mut b), "n = {n}");
        }
        assert_eq!(a.next_u64(), b.next_u64(), "n = {n}: same generator state");
    }
}
