//! `rand-distr-unit-sphere`: rand_distr's `UnitSphere`, a peer to compare with.
//!
//! rand_distr 0.5, `src/unit_sphere.rs`: Marsaglia's method (Ann. Math. Statist. 43(2),
//! 1972), with the two coordinates drawn by rand's `Uniform::new(-1, 1)` rather than by
//! hatbox's uniform makers: the same algorithm as [`super::Marsaglia`], its cost and float
//! conversion as a user of the library gets them. pdf `1 / (4 pi)`; `8 / pi` uniforms a
//! sample on average.

use super::{axis, Sampler, SamplerInfo, SamplerParams, Uniforms};
use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::rng::HatRng;
use crate::targets::Target;
use rand::Rng;
use rand_distr::UnitSphere;
use std::f64::consts::PI;

pub(crate) struct RandDistrUnitSphere {
    info: SamplerInfo,
}

impl RandDistrUnitSphere {
    pub fn new(params: &SamplerParams) -> Result<RandDistrUnitSphere, HatboxError> {
        axis::no_params("rand-distr-unit-sphere", params)?;
        Ok(RandDistrUnitSphere {
            info: SamplerInfo {
                name: "rand-distr-unit-sphere".into(),
                claims: Target::UniformSphere,
                true_density: None,
                defect: None,
                uniforms: Uniforms::Expected(8.0 / PI),
                map: None,
            },
        })
    }
}

impl Sampler for RandDistrUnitSphere {
    fn info(&self) -> &SamplerInfo {
        &self.info
    }
    fn sample_f64(&self, rng: &mut HatRng) -> Vec3<f64> {
        rng.sample(UnitSphere)
    }
    fn sample_f32(&self, rng: &mut HatRng) -> Vec3<f32> {
        rng.sample(UnitSphere)
    }
    fn pdf(&self, _omega: Vec3<f64>) -> Option<f64> {
        Some(0.25 / PI)
    }
}
