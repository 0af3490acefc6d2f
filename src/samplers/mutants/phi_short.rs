//! `mutant:phi-short`: the cylindrical map with the azimuth range short by 1%.
//!
//! The bug: `phi = 2 pi * 0.99 u`, as from a hand-typed constant (6.22 for 2 pi) or a range
//! computed from a grid width off by one. The wedge `phi in [0.99 * 2 pi, 2 pi)`, 3.6 degrees
//! wide, is never produced and the rest is 1/0.99 too dense: pdf `1 / (0.99 * 4 pi)` for
//! `phi < 0.99 * 2 pi`, 0 in the wedge.

use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::maps::EqualAreaCylindrical;
use crate::real::Real;
use crate::samplers::axis::no_params;
use crate::samplers::warp::TwoUniformWarp;
use crate::samplers::{SamplerInfo, SamplerParams, Uniforms};
use crate::targets::Target;
use std::f64::consts::{PI, TAU};

/// The fraction of the turn the azimuth covers.
const PHI_FRACTION: f64 = 0.99;

pub(crate) struct PhiShort {
    info: SamplerInfo,
}

impl PhiShort {
    pub fn new(params: &SamplerParams) -> Result<PhiShort, HatboxError> {
        no_params("mutant:phi-short", params)?;
        Ok(PhiShort {
            info: SamplerInfo {
                name: "mutant:phi-short".into(),
                claims: Target::UniformSphere,
                true_density: Some(
                    "1 / (0.99 * 4 pi) for phi < 0.99 * 2 pi, 0 in the missing 3.6-degree wedge"
                        .into(),
                ),
                defect: Some("phi = 2 pi * 0.99 u: the azimuth range is short by 1% (a wrong constant or an off-by-one range), leaving a wedge empty"),
                uniforms: Uniforms::Fixed(2),
                map: None,
            },
        })
    }
}

impl TwoUniformWarp for PhiShort {
    fn info(&self) -> &SamplerInfo {
        &self.info
    }
    #[inline(always)]
    fn warp<F: Real>(&self, u: F, v: F) -> Vec3<F> {
        EqualAreaCylindrical::forward(F::lit(PHI_FRACTION) * u, v)
    }
    fn pdf(&self, omega: Vec3<f64>) -> Option<f64> {
        let mut phi = omega[1].atan2(omega[0]);
        if phi < 0.0 {
            phi += TAU;
        }
        Some(if phi < PHI_FRACTION * TAU {
            0.25 / (PI * PHI_FRACTION)
        } else {
            0.0
        })
    }
}
