//! `mutant:phong-off-by-one`: the Phong inverse with the exponent `n` where `n + 1` belongs
//! (default `n = 20`).
//!
//! The bug: `cos theta = xi^{1 / n}` (here in its stable form, `h = -expm1(log1p(-xi) / n)`)
//! instead of `xi^{1 / (n + 1)}`: the `+ 1` of the normalization `(n + 1) / (2 pi)` forgotten in
//! the inverse. The mass within versine `h` is then `1 - (1 - h)^n`, the Phong lobe of
//! exponent `n - 1`, slightly wider than claimed; its pdf `n / (2 pi) cos^{n - 1} theta` is what
//! `pdf` returns. It claims Phong of `n`. Takes the exponent in [1, 1e8] (below 1 the wrong
//! inverse is no lobe at all) and an axis.

use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::real::Real;
use crate::samplers::axis::AxisFrame;
use crate::samplers::lobes::{self, direction_of_versine};
use crate::samplers::warp::TwoUniformWarp;
use crate::samplers::{Param, SamplerInfo, SamplerParams};
use crate::targets::{Lobe, Target};

pub(crate) struct PhongOffByOne {
    frame: AxisFrame,
    exponent: f64,
    sampled: Target,
    info: SamplerInfo,
}

impl PhongOffByOne {
    pub const NAME: &'static str = "mutant:phong-off-by-one";
    pub(crate) const DEFAULT_EXPONENT: f64 = 20.0;

    pub fn new(params: &SamplerParams) -> Result<PhongOffByOne, HatboxError> {
        let claims = lobes::claimed(
            Self::NAME,
            params,
            Param::Exponent,
            Some(Self::DEFAULT_EXPONENT),
        )?;
        let Target::Lobe { axis, lobe } = claims else {
            unreachable!("claimed makes a lobe")
        };
        let n = lobe.parameter();
        if n < 1.0 {
            return Err(HatboxError::Invalid(format!(
                "sampler '{}': exponent {n:e} is below 1 (it samples Phong of exponent - 1, which needs exponent in [1, 1e8])",
                Self::NAME
            )));
        }
        let sampled = Target::Lobe {
            axis,
            lobe: Lobe::new("phong", n - 1.0)?,
        };
        let mut info = lobes::info(Self::NAME, claims);
        info.true_density = Some(format!(
            "Phong of exponent {:e} (n - 1): n / (2 pi) cos^(n-1) theta, wider than claimed",
            n - 1.0
        ));
        info.defect = Some("Phong inverse cos = xi^(1/n) instead of xi^(1/(n+1)): the +1 of the normalization forgotten, so it samples exponent n - 1");
        Ok(PhongOffByOne {
            frame: AxisFrame::new(axis),
            exponent: n,
            sampled,
            info,
        })
    }
}

impl TwoUniformWarp for PhongOffByOne {
    fn info(&self) -> &SamplerInfo {
        &self.info
    }
    #[inline(always)]
    fn warp<F: Real>(&self, u0: F, u1: F) -> Vec3<F> {
        // The bug: n where n + 1 belongs.
        let h = -((-u0).ln_1p() / F::lit(self.exponent)).exp_m1();
        direction_of_versine(&self.frame, h.max(F::zero()).min(F::one()), u1)
    }
    fn pdf(&self, omega: Vec3<f64>) -> Option<f64> {
        Some(self.sampled.pdf(omega))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_exponent_minus_one() {
        let s = PhongOffByOne::new(&SamplerParams::default()).unwrap();
        assert_eq!(s.info.claims.name(), "phong:20");
        let wider = Lobe::new("phong", 19.0).unwrap();
        for xi in [0.1f64, 0.5, 0.9] {
            let h = crate::geometry::versine_to_axis(s.warp(xi, 0.2), crate::targets::Z_AXIS);
            assert!((h / wider.versine_of(xi) - 1.0).abs() < 1e-12);
        }
        assert!(PhongOffByOne::new(&SamplerParams {
            exponent: Some(0.5),
            ..SamplerParams::default()
        })
        .is_err());
    }
}
