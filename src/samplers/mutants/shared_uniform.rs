//! `mutant:shared-uniform`: one uniform used for both coordinates of the cylindrical map.
//!
//! The bug: `(u, v) = (t, t)`, as when the same random number is reused for a second
//! dimension (a copy-pasted draw, or one sample index fed to both coordinates of a sequence).
//! Every output lies on one spiral from pole to pole, `z = 2t - 1`, `phi = 2 pi t`: each
//! marginal (`z` uniform, `phi` uniform) is right, the joint distribution is a curve. No
//! density (`pdf` is `None`); one uniform a sample.

use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::maps::EqualAreaCylindrical;
use crate::rng::{uniform_f32, uniform_f64, HatRng};
use crate::samplers::axis::no_params;
use crate::samplers::{Sampler, SamplerInfo, SamplerParams, Uniforms};
use crate::targets::Target;

pub(crate) struct SharedUniform {
    info: SamplerInfo,
}

impl SharedUniform {
    pub fn new(params: &SamplerParams) -> Result<SharedUniform, HatboxError> {
        no_params("mutant:shared-uniform", params)?;
        Ok(SharedUniform {
            info: SamplerInfo {
                name: "mutant:shared-uniform".into(),
                claims: Target::UniformSphere,
                true_density: Some("none: all mass on the spiral z = 2t - 1, phi = 2 pi t (right marginals, wrong joint)".into()),
                defect: Some("one uniform used for both coordinates: the samples lie on a spiral (marginals pass, the joint fails)"),
                uniforms: Uniforms::Fixed(1),
                map: None,
            },
        })
    }
}

impl Sampler for SharedUniform {
    fn info(&self) -> &SamplerInfo {
        &self.info
    }
    fn sample_f64(&self, rng: &mut HatRng) -> Vec3<f64> {
        let t = uniform_f64(rng);
        EqualAreaCylindrical::forward(t, t)
    }
    fn sample_f32(&self, rng: &mut HatRng) -> Vec3<f32> {
        let t = uniform_f32(rng);
        EqualAreaCylindrical::forward(t, t)
    }
    fn pdf(&self, _omega: Vec3<f64>) -> Option<f64> {
        None
    }
    fn warp_arity(&self) -> usize {
        1
    }
    fn warp_f64(&self, u: &[f64]) -> Option<Vec3<f64>> {
        match *u {
            [t] => Some(EqualAreaCylindrical::forward(t, t)),
            _ => None,
        }
    }
    fn warp_f32(&self, u: &[f32]) -> Option<Vec3<f32>> {
        match *u {
            [t] => Some(EqualAreaCylindrical::forward(t, t)),
            _ => None,
        }
    }
}
