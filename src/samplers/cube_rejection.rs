//! `cube-rejection`: a point uniform in the cube [-1, 1]^3, kept only inside the unit ball,
//! then normalized: the "common alternative" of the note (CLAIMS.md, C5).
//!
//! Rejection (von Neumann, "Various techniques used in connection with random digits", NBS
//! Applied Math. Series 12, 1951): the kept points are uniform in the ball, whose radial
//! projection is uniform on the sphere. A trial is kept with probability `(4 pi / 3) / 8 =
//! pi / 6`, so a sample takes `6 / pi = 1.910` trials and `18 / pi = 5.730` uniforms on
//! average. pdf `1 / (4 pi)`.
//!
//! The batch forms (`fill_f64`, `fill_f32`) run the same trials a block at a time without
//! branches ([`super::rejection_blocks`]), compiled for AVX-512, AVX2 and the baseline and
//! chosen at run time, as the fast equal-area sampler's are; they equal repeated single
//! samples bit for bit.
//!
//! Points with `r < 2^-10` are rejected as well. Near the origin the cube's float grid
//! (spacing 2^-23 in f32) resolves the direction of a point only to about `2^-23 / r`
//! radians; the cut keeps that below 2^-13 rad, costs probability `2^-30`, and keeps the
//! accepted region (a shell) rotation invariant, so the direction stays exactly uniform.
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
use crate::geometry::{scale, Vec3};
use crate::real::Real;
use crate::rng::HatRng;
use std::f64::consts::PI;

/// Trials per block of the f64 batch form: the fastest of 8, 16, 32, 64 in
/// `cargo bench --bench sampling`.
const BLOCK_F64: usize = 32;
/// Trials per block of the f32 batch form: the fastest of 8, 16, 32, 64, 128.
const BLOCK_F32: usize = 16;

/// `r^2` below which a cube point is rejected: `r < 2^-10`.
pub(crate) const R2_MIN: f64 = 1.0 / (1u64 << 20) as f64;

/// Cube rejection, counting trials.
pub(crate) struct CubeRejection {
    info: SamplerInfo,
}

/// One trial without a branch: the normalized point `2u - 1` (garbage when rejected), and
/// whether it is kept: inside the unit ball and not too near 0.
#[inline(always)]
fn cube_trial_parts<F: Real>(u: [F; 3]) -> (Vec3<F>, bool) {
    let p = u.map(|t| F::lit(2.0) * t - F::one());
    let r2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
    let keep = r2 <= F::one() && r2 >= F::lit(R2_MIN);
    (scale(p, F::one() / r2.sqrt()), keep)
}

/// One cube point, `2u - 1`, normalized; `None` only for `r < 2^-10` (the mutant without the
/// ball test shares the near-origin cut).
#[inline(always)]
pub(crate) fn cube_point<F: Real>(u: [F; 3]) -> Option<Vec3<F>> {
    let p = u.map(|t| F::lit(2.0) * t - F::one());
    let r2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
    if r2 < F::lit(R2_MIN) {
        return None;
    }
    Some(scale(p, F::one() / r2.sqrt()))
}

#[inline(always)]
fn fill_f64_body<const NATIVE: bool>(rng: &mut HatRng, out: &mut [Vec3<f64>]) {
    fill_f64_in_blocks::<CubeRejection, 3, BLOCK_F64, NATIVE>(rng, out)
}

#[inline(always)]
fn fill_f32_body(rng: &mut HatRng, out: &mut [Vec3<f32>]) {
    fill_f32_in_blocks::<CubeRejection, 3, BLOCK_F32>(rng, out)
}

dispatched_fills!(fill_f64_body, fill_f32_body);

impl CubeRejection {
    /// The exact probability that one trial is accepted: the ball's share of the cube, (4/3 pi) / 8.
    pub(crate) const ACCEPTANCE: f64 = PI / 6.0;

    pub fn new(params: &SamplerParams) -> Result<CubeRejection, HatboxError> {
        // 3 uniforms a trial, trials geometric with success pi/6 (the near-origin cut changes
        // that by a factor 1 - 2^-30, below any figure reported).
        Ok(CubeRejection {
            info: uniform_sphere_info("cube-rejection", params, 18.0 / PI)?,
        })
    }
}

rejection_sampler!(CubeRejection, 3);

/// Three uniforms a trial; in f32, u0 and u1 from one output's halves, u2 from the next
/// 32-bit output.
impl RejectionMethod<3> for CubeRejection {
    const FILL_F64: fn(&mut HatRng, &mut [Vec3<f64>]) = fill_f64_dispatched;
    const FILL_F32: fn(&mut HatRng, &mut [Vec3<f32>]) = fill_f32_dispatched;
    fn info(&self) -> &SamplerInfo {
        &self.info
    }
    #[inline(always)]
    fn trial_parts<F: Real>(u: [F; 3]) -> (Vec3<F>, bool) {
        cube_trial_parts(u)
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
    fn trials_average_six_over_pi() {
        let s = CubeRejection::new(&SamplerParams::default()).unwrap();
        let mut rng = chunk_rng(3, 0, 0);
        let n = 200_000;
        let total: u64 = (0..n)
            .map(|_| s.sample_f64_counting(&mut rng).1 as u64)
            .sum();
        // Trials are geometric with p = pi/6: variance (1-p)/p^2 = 1.74; 6 sigma of the mean.
        let p = PI / 6.0;
        let sd = ((1.0 - p) / (p * p) / n as f64).sqrt();
        assert!((total as f64 / n as f64 - 1.0 / p).abs() < 6.0 * sd);
    }

    #[test]
    fn batch_equals_single_samples() {
        // Around both block sizes (a block runs only while more than a block is left), and
        // long enough for many blocks. The baseline body is checked beside the dispatched one.
        let s = CubeRejection::new(&SamplerParams::default()).unwrap();
        crate::samplers::assert_batch_equals_single(
            &s,
            17,
            &[0, 1, 31, 32, 33, 63, 64, 65, 129, 1000, 4099],
            fill_f64_body::<false>,
        );
    }

    #[test]
    fn origin_and_corners_are_rejected() {
        type M = CubeRejection;
        assert!(<M as RejectionMethod<3>>::trial([0.5f32, 0.5, 0.5]).is_none());
        assert!(<M as RejectionMethod<3>>::trial([0.0f64, 0.0, 0.0]).is_none());
        assert!(<M as RejectionMethod<3>>::trial([0.5f64, 0.5, 0.0]).is_some());
    }
}
