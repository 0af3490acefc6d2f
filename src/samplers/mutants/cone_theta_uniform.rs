//! `mutant:cone-theta-uniform`: a cone sampler with the polar angle uniform instead of its
//! cosine.
//!
//! The bug: `theta = u theta_max` (the "obvious" polar coordinate) instead of `cos theta`
//! uniform on [cos theta_max, 1]. The solid angle of a ring grows with `sin theta`, so the
//! samples crowd the axis: pdf `1 / (2 pi theta_max sin theta)` for `theta <= theta_max`.
//! It claims the uniform cap. Takes `theta_max` (default 0.5 rad) and an axis like the cone
//! samplers.

use crate::error::HatboxError;
use crate::geometry::{cross, dot, norm, Vec3};
use crate::real::Real;
use crate::samplers::axis::{self, AxisFrame};
use crate::samplers::warp::TwoUniformWarp;
use crate::samplers::{SamplerInfo, SamplerParams, Uniforms};
use crate::targets::Target;
use std::f64::consts::TAU;

pub(crate) struct ConeThetaUniform {
    frame: AxisFrame,
    theta_max: f64,
    info: SamplerInfo,
}

impl ConeThetaUniform {
    pub const NAME: &'static str = "mutant:cone-theta-uniform";
    pub(crate) const DEFAULT_THETA_MAX: f64 = 0.5;

    pub fn new(params: &SamplerParams) -> Result<ConeThetaUniform, HatboxError> {
        let theta_max = axis::theta_max(Self::NAME, params, Some(Self::DEFAULT_THETA_MAX))?;
        let axis = axis::unit_axis(Self::NAME, params)?;
        Ok(ConeThetaUniform {
            frame: AxisFrame::new(axis),
            theta_max,
            info: SamplerInfo {
                name: Self::NAME.into(),
                claims: Target::Cap { axis, theta_max },
                true_density: Some("1 / (2 pi theta_max sin theta) for theta <= theta_max: crowds the axis".into()),
                defect: Some("theta = u theta_max instead of cos theta uniform: the cone's samples crowd its axis"),
                uniforms: Uniforms::Fixed(2),
                map: None,
            },
        })
    }
}

impl TwoUniformWarp for ConeThetaUniform {
    fn info(&self) -> &SamplerInfo {
        &self.info
    }
    #[inline(always)]
    fn warp<F: Real>(&self, u0: F, u1: F) -> Vec3<F> {
        let (st, ct) = (u0 * F::lit(self.theta_max)).sin_cos();
        let (sp, cp) = (F::TAU() * u1).sin_cos();
        self.frame.world_of([st * cp, st * sp, ct])
    }
    fn pdf(&self, omega: Vec3<f64>) -> Option<f64> {
        // sin theta = |omega x axis| and theta = atan2(sin, cos): both keep their digits at
        // the axis and at the antipode, where asin- and acos-based forms lose half of them.
        let axis = self.frame.axis();
        let sin = norm(cross(omega, axis));
        let theta = sin.atan2(dot(omega, axis));
        Some(if theta <= self.theta_max {
            1.0 / (TAU * self.theta_max * sin)
        } else {
            0.0
        })
    }
}
