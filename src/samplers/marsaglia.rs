//! `marsaglia`: Marsaglia's method, two uniforms in the unit disk lifted to the sphere.
//!
//! Marsaglia, "Choosing a Point from the Surface of a Sphere", Ann. Math. Statist. 43(2),
//! 645-646, 1972: draw `(x1, x2)` uniform in [-1, 1]^2, reject `s = x1^2 + x2^2 >= 1`, return
//! `(2 x1 sqrt(1 - s), 2 x2 sqrt(1 - s), 1 - 2 s)`. Since `s` is uniform on [0, 1), `z = 1 - 2s`
//! is uniform on (-1, 1] (the hat-box theorem again) and the azimuth of `(x1, x2)` is uniform.
//! pdf `1 / (4 pi)`. A trial is kept with probability `pi / 4`: `8 / pi = 2.546` uniforms per
//! sample on average.
//!
//! The batch forms (`fill_f64`, `fill_f32`) run the same trials a block at a time without
//! branches ([`super::rejection_blocks`]), dispatched to AVX-512, AVX2 or the baseline at run
//! time like the fast equal-area sampler's; they equal repeated single samples bit for bit.
//!
//! The trial and its acceptance are this file's; the rejection loop, the counting of trials
//! and the `Sampler` around them are the shape every rejection sampler shares
//! ([`super::rejection_blocks::RejectionMethod`]).

use super::dispatch::dispatched_fills;
use super::rejection_blocks::{
    fill_f32_in_blocks, fill_f64_in_blocks, rejection_sampler, uniform_sphere_info, RejectionMethod,
};
use super::{SamplerInfo, SamplerParams};
use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::real::Real;
use crate::rng::HatRng;
use std::f64::consts::PI;

/// Trials per block of the f64 batch form: the fastest of 8, 16, 32, 64 in
/// `cargo bench --bench sampling`.
const BLOCK_F64: usize = 32;
/// Trials per block of the f32 batch form: the fastest of 16, 32, 64, 128.
const BLOCK_F32: usize = 64;

pub(crate) struct Marsaglia {
    info: SamplerInfo,
}

/// One trial of Marsaglia's method from two uniforms, without a branch: the direction
/// (garbage when rejected) and whether the trial is kept (inside the disk).
#[inline(always)]
fn marsaglia_trial_parts<F: Real>([u0, u1]: [F; 2]) -> (Vec3<F>, bool) {
    let two = F::lit(2.0);
    let x1 = two * u0 - F::one();
    let x2 = two * u1 - F::one();
    let s = x1 * x1 + x2 * x2;
    let f = two * (F::one() - s).sqrt();
    ([x1 * f, x2 * f, F::one() - two * s], s < F::one())
}

#[inline(always)]
fn fill_f64_body<const NATIVE: bool>(rng: &mut HatRng, out: &mut [Vec3<f64>]) {
    fill_f64_in_blocks::<Marsaglia, 2, BLOCK_F64, NATIVE>(rng, out)
}

#[inline(always)]
fn fill_f32_body(rng: &mut HatRng, out: &mut [Vec3<f32>]) {
    fill_f32_in_blocks::<Marsaglia, 2, BLOCK_F32>(rng, out)
}

dispatched_fills!(fill_f64_body, fill_f32_body);

impl Marsaglia {
    /// The exact probability that one trial is accepted: the disk's share of the square, pi / 4.
    pub(crate) const ACCEPTANCE: f64 = std::f64::consts::FRAC_PI_4;

    pub fn new(params: &SamplerParams) -> Result<Marsaglia, HatboxError> {
        Ok(Marsaglia {
            info: uniform_sphere_info("marsaglia", params, 8.0 / PI)?,
        })
    }
}

rejection_sampler!(Marsaglia, 2);

/// Two uniforms a trial; in f32, both from one output (high half, low half).
impl RejectionMethod<2> for Marsaglia {
    const FILL_F64: fn(&mut HatRng, &mut [Vec3<f64>]) = fill_f64_dispatched;
    const FILL_F32: fn(&mut HatRng, &mut [Vec3<f32>]) = fill_f32_dispatched;
    fn info(&self) -> &SamplerInfo {
        &self.info
    }
    #[inline(always)]
    fn trial_parts<F: Real>(u: [F; 2]) -> (Vec3<F>, bool) {
        marsaglia_trial_parts(u)
    }
    fn pdf(_omega: Vec3<f64>) -> Option<f64> {
        Some(0.25 / PI)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::chunk_rng;

    #[test]
    fn batch_equals_single_samples() {
        let s = Marsaglia::new(&SamplerParams::default()).unwrap();
        crate::samplers::assert_batch_equals_single(
            &s,
            19,
            &[0, 1, 31, 32, 33, 63, 64, 65, 129, 1000, 4099],
            fill_f64_body::<false>,
        );
    }

    #[test]
    fn trials_average_four_over_pi() {
        let s = Marsaglia::new(&SamplerParams::default()).unwrap();
        let mut rng = chunk_rng(23, 0, 0);
        let n = 200_000u64;
        let total: u64 = (0..n)
            .map(|_| s.sample_f32_counting(&mut rng).1 as u64)
            .sum();
        // Geometric with p = pi/4: variance (1-p)/p^2 = 0.348; 6 sigma of the mean.
        let p = PI / 4.0;
        let sd = ((1.0 - p) / (p * p) / n as f64).sqrt();
        assert!((total as f64 / n as f64 - 1.0 / p).abs() < 6.0 * sd);
    }

    #[test]
    fn centre_is_north_pole_and_rim_rejected() {
        type M = Marsaglia;
        assert_eq!(
            <M as RejectionMethod<2>>::trial([0.5f64, 0.5]),
            Some([0.0, 0.0, 1.0])
        );
        assert!(<M as RejectionMethod<2>>::trial([0.0f32, 0.0]).is_none());
        assert!(<M as RejectionMethod<2>>::trial([0.0f64, 0.5]).is_none());
    }
}
