//! `mutant:cone-naive-f32`: the naive cone formula in f32 at a tiny cone (default
//! `theta_max = 1e-4`), the spotlight bug of CLAIMS.md's precision notes.
//!
//! The bug: `cos theta = (1 - u) + u cos theta_max` evaluated in f32. Below
//! `theta_max = 2^-12 = 2.44e-4` rad, `cos theta_max` rounds to exactly 1 in f32, so every
//! sample is the axis itself: all the mass on one point, no density. Because the bug *is* the
//! f32 rounding, `sample_f64` (and `warp_f64`) run the f32 computation and widen the result;
//! both draw f32 uniforms.
//!
//! True density: none (a point mass on the axis) when `cos theta_max` rounds to 1 in f32;
//! otherwise the samples approximate, at f32 resolution, the uniform cap of versine
//! `1 - fl32(cos theta_max)` (not the claimed `1 - cos theta_max`), whose pdf `pdf` returns.
//! It claims the cap of `theta_max`. Takes `theta_max` and an axis like the cone samplers.

use super::f32_computed::f32_computed_sampler;
use crate::error::HatboxError;
use crate::geometry::{versine_to_axis, Vec3};
use crate::samplers::axis;
use crate::samplers::cone::ConeNaive;
use crate::samplers::warp::TwoUniformWarp;
use crate::samplers::{Sampler, SamplerInfo, SamplerParams};
use std::f64::consts::TAU;

pub(crate) struct ConeNaiveF32 {
    naive: ConeNaive,
    axis: Vec3<f64>,
    /// `1 - fl32(cos theta_max)`, exact in f64; 0 when the cone has collapsed.
    h_max_f32: f64,
    info: SamplerInfo,
}

impl ConeNaiveF32 {
    pub const NAME: &'static str = "mutant:cone-naive-f32";
    pub(crate) const DEFAULT_THETA_MAX: f64 = 1e-4;

    pub fn new(params: &SamplerParams) -> Result<ConeNaiveF32, HatboxError> {
        let theta_max = axis::theta_max(Self::NAME, params, Some(Self::DEFAULT_THETA_MAX))?;
        let axis = axis::unit_axis(Self::NAME, params)?;
        let naive = ConeNaive::new(&SamplerParams {
            theta_max: Some(theta_max),
            axis,
            ..SamplerParams::default()
        })?;
        // fl32(cos) >= -1 and 1 - c is exact in f64 for any f32 c in [-1, 1].
        let h_max_f32 = 1.0 - (theta_max.cos() as f32) as f64;
        let true_density = if h_max_f32 == 0.0 {
            "none: cos theta_max rounds to 1 in f32, every sample is the axis".to_string()
        } else {
            format!("the cap of versine 1 - fl32(cos theta_max) = {h_max_f32:e} at f32 resolution")
        };
        let mut info = Sampler::info(&naive).clone();
        info.name = Self::NAME.into();
        info.true_density = Some(true_density);
        info.defect = Some("naive cone cos = (1-u) + u cos(theta_max) in f32: cos(theta_max) rounds to 1 below 2.4e-4 rad and the cone collapses onto its axis");
        Ok(ConeNaiveF32 {
            naive,
            axis,
            h_max_f32,
            info,
        })
    }

    #[inline(always)]
    fn warp32(&self, u0: f32, u1: f32) -> Vec3<f32> {
        self.naive.warp(u0, u1)
    }

    /// The cap of versine `1 - fl32(cos theta_max)`; `None` once the cone has collapsed.
    fn true_pdf(&self, omega: Vec3<f64>) -> Option<f64> {
        if self.h_max_f32 == 0.0 {
            return None;
        }
        Some(if versine_to_axis(omega, self.axis) <= self.h_max_f32 {
            1.0 / (TAU * self.h_max_f32)
        } else {
            0.0
        })
    }
}

f32_computed_sampler!(ConeNaiveF32);
