//! `mutant:cube-no-rejection`: a point uniform in the cube [-1, 1]^3, normalized, without the
//! test that keeps it inside the ball.
//!
//! The bug: the rejection step of `cube-rejection` left out ("normalizing makes it a
//! direction anyway"). The radial projection of the cube is not uniform: directions towards
//! the corners collect the long diagonals. The density at `omega` is the cube's volume along
//! that ray, `(1/8) int_0^R r^2 dr = R^3 / 24` with `R = 1 / max_i |omega_i|`; so 1/24 at the
//! face centres and `3^(3/2) / 24` at the corners, a 5.2:1 ratio. It has the full octahedral
//! symmetry, so its spherical-harmonic moments of degree 1 to 3 are those of the uniform
//! sphere: Sobolev tests see it only from degree 4, or a cube-face binning does (CLAIMS.md).
//!
//! Exactly, with the near-origin cut it shares with `cube-rejection` (`r < r0 = 2^-10`
//! rejected), the pdf is `(R^3 - r0^3) / (24 - 4 pi r0^3)`.

use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::rng::HatRng;
use crate::samplers::axis::no_params;
use crate::samplers::cube_rejection::{cube_point, R2_MIN};
use crate::samplers::rejection_blocks::{uniforms_f32, uniforms_f64, until_kept};
use crate::samplers::{Sampler, SamplerInfo, SamplerParams, Uniforms};
use crate::targets::Target;
use std::f64::consts::PI;

pub(crate) struct CubeNoRejection {
    info: SamplerInfo,
}

impl CubeNoRejection {
    pub fn new(params: &SamplerParams) -> Result<CubeNoRejection, HatboxError> {
        no_params("mutant:cube-no-rejection", params)?;
        // Only the near-origin cut rejects: probability (4 pi / 3) 2^-30 / 8.
        let p_cut = PI / 6.0 * R2_MIN.powf(1.5);
        Ok(CubeNoRejection {
            info: SamplerInfo {
                name: "mutant:cube-no-rejection".into(),
                claims: Target::UniformSphere,
                true_density: Some(
                    "1 / (24 max_i |omega_i|^3): the cube's radial projection, 5.2x denser at the corners than at the face centres".into(),
                ),
                defect: Some(
                    "cube point normalized without the rejection step: the radial projection of a cube is not uniform (invisible to degree-1..3 harmonics)",
                ),
                uniforms: Uniforms::Expected(3.0 / (1.0 - p_cut)),
                map: None,
            },
        })
    }
}

impl Sampler for CubeNoRejection {
    fn info(&self) -> &SamplerInfo {
        &self.info
    }
    fn sample_f64(&self, rng: &mut HatRng) -> Vec3<f64> {
        until_kept(rng, |r| cube_point(uniforms_f64::<3>(r))).0
    }
    fn sample_f32(&self, rng: &mut HatRng) -> Vec3<f32> {
        until_kept(rng, |r| cube_point(uniforms_f32::<3>(r))).0
    }
    fn pdf(&self, omega: Vec3<f64>) -> Option<f64> {
        let m = omega[0].abs().max(omega[1].abs()).max(omega[2].abs());
        let r0_cubed = R2_MIN.powf(1.5);
        Some((m.powi(-3) - r0_cubed) / (24.0 - 4.0 * PI * r0_cubed))
    }
    fn warp_arity(&self) -> usize {
        3
    }
    fn warp_f64(&self, u: &[f64]) -> Option<Vec3<f64>> {
        cube_point(<[f64; 3]>::try_from(u).ok()?)
    }
    fn warp_f32(&self, u: &[f32]) -> Option<Vec3<f32>> {
        cube_point(<[f32; 3]>::try_from(u).ok()?)
    }
}
