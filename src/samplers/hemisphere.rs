//! `hemisphere`: uniform directions on the hemisphere `dot(omega, axis) >= 0`.
//!
//! The hemisphere's zones have area `2 pi` times their height (hat-box theorem), so
//! `cos theta` uniform on (0, 1] with `phi = 2 pi u1` is uniform; pdf `1 / (2 pi)` on the
//! hemisphere, 0 below it (pbrt-v4 `SampleUniformHemisphere`). Written as `cos theta = 1 - u0`,
//! `sin theta = sqrt(u0 (2 - u0))`, which keeps its digits at both the axis (`u0 -> 0`) and the
//! horizon (`u0 -> 1`), unlike `sqrt(1 - z^2)`.

use super::axis::{self, AxisFrame};
use super::warp::TwoUniformWarp;
use super::{SamplerInfo, SamplerParams, Uniforms};
use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::real::Real;
use crate::targets::Target;

pub(crate) struct Hemisphere {
    frame: AxisFrame,
    target: Target,
    info: SamplerInfo,
}

impl Hemisphere {
    pub fn new(params: &SamplerParams) -> Result<Hemisphere, HatboxError> {
        axis::no_scalar_params("hemisphere", params)?;
        let axis = axis::unit_axis("hemisphere", params)?;
        let target = Target::UniformHemisphere { axis };
        Ok(Hemisphere {
            frame: AxisFrame::new(axis),
            target: target.clone(),
            info: SamplerInfo {
                name: "hemisphere".into(),
                claims: target,
                true_density: None,
                defect: None,
                uniforms: Uniforms::Fixed(2),
                map: None,
            },
        })
    }
}

impl TwoUniformWarp for Hemisphere {
    fn info(&self) -> &SamplerInfo {
        &self.info
    }
    #[inline(always)]
    fn warp<F: Real>(&self, u0: F, u1: F) -> Vec3<F> {
        let cos = F::one() - u0;
        let sin = (u0 * (F::lit(2.0) - u0)).sqrt();
        let (sp, cp) = (F::TAU() * u1).sin_cos();
        self.frame.world_of([sin * cp, sin * sp, cos])
    }
    fn pdf(&self, omega: Vec3<f64>) -> Option<f64> {
        Some(self.target.pdf(omega))
    }
}
