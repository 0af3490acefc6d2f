//! `ggx-reflected`: the direction a rough GGX conductor reflects, `wi = 2 (wo . h) h - wo` with
//! `h` a visible normal of `wo = (sin theta_i, 0, cos theta_i)` drawn by the spherical-cap
//! sampler ([`super::GgxVisible`], Dupuy and Benyoub 2023). Its pdf is the target's
//! ([`crate::targets::ggx_reflected`]), `G1(wo) D(h) / (4 cos theta_i)`: the visible-normal pdf
//! times the Jacobian `1 / (4 |wo . h|)` of the reflection (Walter et al. 2007, eq. 14).
//! `alpha` in [1e-6, 100] and `theta_i` in [0, pi/2), both required; no axis.

use super::ggx_visible::{GgxVisible, Visible};
use super::info;
use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::real::Real;
use crate::samplers::warp::TwoUniformWarp;
use crate::samplers::{SamplerInfo, SamplerParams};
use crate::targets::{ggx_reflected, Target};

/// GGX reflection of `wo` about a visible normal.
pub(crate) struct GgxReflected {
    normals: GgxVisible,
    wo: Vec3<f64>,
    target: Target,
    info: SamplerInfo,
}

impl GgxReflected {
    pub const NAME: &'static str = "ggx-reflected";

    pub fn new(params: &SamplerParams) -> Result<GgxReflected, HatboxError> {
        let v = Visible::of(Self::NAME, params, None)?;
        let target = ggx_reflected(v.alpha, v.theta_i)?;
        let (s, c) = v.theta_i.sin_cos();
        Ok(GgxReflected {
            normals: GgxVisible::of(v),
            wo: [s, 0.0, c],
            info: info(Self::NAME, target.clone()),
            target,
        })
    }
}

impl TwoUniformWarp for GgxReflected {
    fn info(&self) -> &SamplerInfo {
        &self.info
    }
    #[inline(always)]
    fn warp<F: Real>(&self, u0: F, u1: F) -> Vec3<F> {
        let h = self.normals.warp(u0, u1);
        let (wx, wz) = (F::lit(self.wo[0]), F::lit(self.wo[2]));
        let c = wx * h[0] + wz * h[2];
        let two_c = c + c;
        let w = [two_c * h[0] - wx, two_c * h[1], two_c * h[2] - wz];
        // The reflection of a unit vector is unit in exact arithmetic; its rounding is not.
        let n = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
        [w[0] / n, w[1] / n, w[2] / n]
    }
    fn pdf(&self, omega: Vec3<f64>) -> Option<f64> {
        Some(self.target.pdf(omega))
    }
}
