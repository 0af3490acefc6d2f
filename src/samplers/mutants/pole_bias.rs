//! `mutant:pole-bias`: the cylindrical map fed `v' = v^1.01` instead of `v`.
//!
//! The bug: a slight exponent on the height coordinate (a leftover gamma, a warp parameter
//! set to 1.01 instead of 1). With `a = 1.01`, `v'` has density `(1/a) v'^(1/a - 1)` on [0, 1),
//! so on the sphere, with `v' = (1 + z) / 2`, the pdf is `v'^(1/a - 1) / (4 pi a)`: about 1%
//! denser towards the south pole (z = -1) and integrably infinite at it. A subtle bias, the
//! kind a gate needs many samples to see.

use crate::error::HatboxError;
use crate::geometry::{versine_to_axis, Vec3};
use crate::maps::EqualAreaCylindrical;
use crate::real::Real;
use crate::samplers::axis::no_params;
use crate::samplers::warp::TwoUniformWarp;
use crate::samplers::{SamplerInfo, SamplerParams, Uniforms};
use crate::targets::Target;
use std::f64::consts::PI;

/// The exponent on v.
const EXPONENT: f64 = 1.01;

pub(crate) struct PoleBias {
    info: SamplerInfo,
}

impl PoleBias {
    pub fn new(params: &SamplerParams) -> Result<PoleBias, HatboxError> {
        no_params("mutant:pole-bias", params)?;
        Ok(PoleBias {
            info: SamplerInfo {
                name: "mutant:pole-bias".into(),
                claims: Target::UniformSphere,
                true_density: Some("((1 + z) / 2)^(1/1.01 - 1) / (4 pi 1.01): ~1% denser towards the south pole".into()),
                defect: Some("v' = v^1.01 through the cylindrical map: a slight exponent on v biases samples towards the south pole"),
                uniforms: Uniforms::Fixed(2),
                map: None,
            },
        })
    }
}

impl TwoUniformWarp for PoleBias {
    fn info(&self) -> &SamplerInfo {
        &self.info
    }
    #[inline(always)]
    fn warp<F: Real>(&self, u: F, v: F) -> Vec3<F> {
        EqualAreaCylindrical::forward(u, v.powf(F::lit(EXPONENT)))
    }
    fn pdf(&self, omega: Vec3<f64>) -> Option<f64> {
        // v' = (1 + z) / 2 = |omega + z|^2 / 4, without cancellation near the south pole.
        let v = 0.5 * versine_to_axis(omega, [0.0, 0.0, -1.0]);
        Some(v.powf(1.0 / EXPONENT - 1.0) / (4.0 * PI * EXPONENT))
    }
}
