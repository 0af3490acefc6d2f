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

use super::dispatch::{dispatched_fills, uniform53};
use super::rejection_blocks::{
    fill_in_blocks, rejection_sampler, uniform_sphere_info, until_kept, words_u64, Block,
    RejectionMethod,
};
use super::{SamplerInfo, SamplerParams};
use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::real::Real;
use crate::rng::{f32_from_bits, uniform_f64, uniform_pair_f32, HatRng};
use rand::RngCore;
use std::f64::consts::PI;

/// Trials per block of the f64 batch form: the fastest of 8, 16, 32, 64 in
/// `cargo bench --bench sampling`.
const BLOCK_F64: usize = 32;
/// Trials per block of the f32 batch form: the fastest of 16, 32, 64, 128.
const BLOCK_F32: usize = 64;

pub(crate) struct Marsaglia {
    info: SamplerInfo,
}

/// One trial of Marsaglia's method from two uniforms; `None` outside the disk.
#[inline(always)]
fn marsaglia_trial<F: Real>(u0: F, u1: F) -> Option<Vec3<F>> {
    let two = F::lit(2.0);
    let x1 = two * u0 - F::one();
    let x2 = two * u1 - F::one();
    let s = x1 * x1 + x2 * x2;
    if s >= F::one() {
        return None;
    }
    let f = two * (F::one() - s).sqrt();
    Some([x1 * f, x2 * f, F::one() - two * s])
}

/// [`marsaglia_trial`] without the branch: the direction (garbage when rejected) and whether
/// the trial is kept, by the same operations.
#[inline(always)]
fn marsaglia_trial_parts<F: Real>(u0: F, u1: F) -> (Vec3<F>, bool) {
    let two = F::lit(2.0);
    let x1 = two * u0 - F::one();
    let x2 = two * u1 - F::one();
    let s = x1 * x1 + x2 * x2;
    let f = two * (F::one() - s).sqrt();
    ([x1 * f, x2 * f, F::one() - two * s], s < F::one())
}

/// The next `BLOCK_F64` f64 trials, from the words [`Marsaglia::trial_f64`] draws.
// Index loops over parallel arrays (one per coordinate), the shape the vectorizer wants.
#[allow(clippy::needless_range_loop)]
#[inline(always)]
fn trials_f64<const NATIVE: bool>(rng: &mut HatRng, b: &mut Block<f64, BLOCK_F64>) {
    let w = words_u64::<2, BLOCK_F64>(rng);
    for k in 0..BLOCK_F64 {
        let [u0, u1] = [0, 1].map(|c| uniform53::<NATIVE>(w[c][k]));
        b.set_parts(k, marsaglia_trial_parts(u0, u1));
    }
}

/// The next `BLOCK_F32` f32 trials, one output each.
// Index loops over parallel arrays (one per coordinate), the shape the vectorizer wants.
#[allow(clippy::needless_range_loop)]
#[inline(always)]
fn trials_f32(rng: &mut HatRng, b: &mut Block<f32, BLOCK_F32>) {
    let mut w = [[0u32; BLOCK_F32]; 2];
    for k in 0..BLOCK_F32 {
        let x = rng.next_u64();
        (w[0][k], w[1][k]) = ((x >> 32) as u32, x as u32);
    }
    for k in 0..BLOCK_F32 {
        let (u0, u1) = (f32_from_bits(w[0][k]), f32_from_bits(w[1][k]));
        b.set_parts(k, marsaglia_trial_parts(u0, u1));
    }
}

#[inline(always)]
fn fill_f64_body<const NATIVE: bool>(rng: &mut HatRng, out: &mut [Vec3<f64>]) {
    fill_in_blocks(rng, out, trials_f64::<NATIVE>, |r| {
        until_kept(r, Marsaglia::trial_f64).0
    })
}

#[inline(always)]
fn fill_f32_body(rng: &mut HatRng, out: &mut [Vec3<f32>]) {
    fill_in_blocks(rng, out, trials_f32, |r| {
        until_kept(r, Marsaglia::trial_f32).0
    })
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

rejection_sampler!(Marsaglia);

impl RejectionMethod for Marsaglia {
    const UNIFORMS_PER_TRIAL: usize = 2;
    const FILL_F64: fn(&mut HatRng, &mut [Vec3<f64>]) = fill_f64_dispatched;
    const FILL_F32: fn(&mut HatRng, &mut [Vec3<f32>]) = fill_f32_dispatched;
    fn info(&self) -> &SamplerInfo {
        &self.info
    }
    /// Two uniforms `uniform_f64` in order.
    #[inline(always)]
    fn trial_f64(rng: &mut HatRng) -> Option<Vec3<f64>> {
        let u0 = uniform_f64(rng);
        marsaglia_trial(u0, uniform_f64(rng))
    }
    /// Both uniforms from one output (high half, low half).
    #[inline(always)]
    fn trial_f32(rng: &mut HatRng) -> Option<Vec3<f32>> {
        let (u0, u1) = uniform_pair_f32(rng);
        marsaglia_trial(u0, u1)
    }
    fn warp_f64(u: &[f64]) -> Option<Vec3<f64>> {
        match *u {
            [a, b] => marsaglia_trial(a, b),
            _ => None,
        }
    }
    fn warp_f32(u: &[f32]) -> Option<Vec3<f32>> {
        match *u {
            [a, b] => marsaglia_trial(a, b),
            _ => None,
        }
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
        assert_eq!(marsaglia_trial(0.5f64, 0.5), Some([0.0, 0.0, 1.0]));
        assert!(marsaglia_trial(0.0f32, 0.0).is_none());
        assert!(marsaglia_trial(0.0f64, 0.5).is_none());
    }
}
