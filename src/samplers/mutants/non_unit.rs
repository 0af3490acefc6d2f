//! `mutant:non-unit`: the cylindrical map with the square root forgotten, `r = 1 - z^2`.
//!
//! The bug: `r = 1 - z*z` where `r = sqrt(1 - z*z)` was meant. The outputs are not unit
//! vectors: `|omega|^2 = z^2 + (1 - z^2)^2`, which is 1 only at the poles and the equator and
//! drops to 3/4 at `|z| = 1 / sqrt 2`. A sampler that returns such vectors has no density on
//! the sphere (`pdf` is `None`); a check must count them as a measured failure, not crash.

use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::real::Real;
use crate::samplers::axis::no_params;
use crate::samplers::warp::TwoUniformWarp;
use crate::samplers::{SamplerInfo, SamplerParams, Uniforms};
use crate::targets::Target;

pub(crate) struct NonUnit {
    info: SamplerInfo,
}

impl NonUnit {
    pub fn new(params: &SamplerParams) -> Result<NonUnit, HatboxError> {
        no_params("mutant:non-unit", params)?;
        Ok(NonUnit {
            info: SamplerInfo {
                name: "mutant:non-unit".into(),
                claims: Target::UniformSphere,
                true_density: Some(
                    "none on the sphere: |omega|^2 = z^2 + (1 - z^2)^2, down to 3/4".into(),
                ),
                defect: Some(
                    "r = 1 - z^2 with the sqrt forgotten: the outputs are not unit vectors",
                ),
                uniforms: Uniforms::Fixed(2),
                map: None,
            },
        })
    }
}

impl TwoUniformWarp for NonUnit {
    fn info(&self) -> &SamplerInfo {
        &self.info
    }
    #[inline(always)]
    fn warp<F: Real>(&self, u: F, v: F) -> Vec3<F> {
        let z = F::lit(2.0) * v - F::one();
        let r = F::one() - z * z;
        let (s, c) = (F::TAU() * u).sin_cos();
        [r * c, r * s, z]
    }
    fn pdf(&self, _omega: Vec3<f64>) -> Option<f64> {
        None
    }
}
