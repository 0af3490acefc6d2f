//! `mutant:hemisphere-only`: the cylindrical map with `z = v` instead of `z = 2v - 1`.
//!
//! The bug: a hemisphere sampler's height range pasted into a sphere sampler (or the `2v - 1`
//! remap forgotten). `z` is uniform on [0, 1), so the samples are uniform on the upper
//! hemisphere, pdf `1 / (2 pi)` for `z >= 0` and 0 below, while it claims the whole sphere.

use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::real::Real;
use crate::samplers::axis::no_params;
use crate::samplers::warp::TwoUniformWarp;
use crate::samplers::{SamplerInfo, SamplerParams, Uniforms};
use crate::targets::Target;
use std::f64::consts::PI;

pub(crate) struct HemisphereOnly {
    info: SamplerInfo,
}

impl HemisphereOnly {
    pub fn new(params: &SamplerParams) -> Result<HemisphereOnly, HatboxError> {
        no_params("mutant:hemisphere-only", params)?;
        Ok(HemisphereOnly {
            info: SamplerInfo {
                name: "mutant:hemisphere-only".into(),
                claims: Target::UniformSphere,
                true_density: Some("uniform on the upper hemisphere z >= 0 (1 / (2 pi)), nothing below".into()),
                defect: Some("z = v instead of z = 2v - 1 in the cylindrical map: only the upper hemisphere is ever produced"),
                uniforms: Uniforms::Fixed(2),
                map: None,
            },
        })
    }
}

impl TwoUniformWarp for HemisphereOnly {
    fn info(&self) -> &SamplerInfo {
        &self.info
    }
    #[inline(always)]
    fn warp<F: Real>(&self, u: F, v: F) -> Vec3<F> {
        let r = ((F::one() - v) * (F::one() + v)).sqrt();
        let (s, c) = (F::TAU() * u).sin_cos();
        [r * c, r * s, v]
    }
    fn pdf(&self, omega: Vec3<f64>) -> Option<f64> {
        Some(if omega[2] >= 0.0 { 0.5 / PI } else { 0.0 })
    }
}
