//! `cosine-hemisphere`: cosine-weighted directions about an axis, by Malley's method.
//!
//! Malley's method (T. Malley, MSc thesis, University of Utah, 1988; pbrt-v4
//! `SampleCosineHemisphere`): a point uniform on the unit disk, lifted straight up to the
//! hemisphere, has density `cos theta / pi` w.r.t. solid angle, because the projected solid
//! angle `cos theta dw` is the disk's area element. The disk point comes from Shirley and Chiu's
//! concentric map, "A Low Distortion Map Between Disk and Square", Journal of Graphics Tools
//! 2(3), 1997: with `a = 2 u0 - 1`, `b = 2 u1 - 1`, the square's concentric squares go to
//! concentric circles, `r = a, phi = (pi/4)(b/a)` when `|a| > |b|`, else
//! `r = b, phi = pi/2 - (pi/4)(a/b)`; it is equal-area, so the disk point is uniform.
//!
//! The lift is `z = sqrt((1 - |r|)(1 + |r|))` rather than `sqrt(1 - x^2 - y^2)`: near the rim
//! `1 - |r|` is exact and the product does not cancel.

use super::axis::{self, AxisFrame};
use super::warp::TwoUniformWarp;
use super::{SamplerInfo, SamplerParams, Uniforms};
use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::real::Real;
use crate::targets::Target;

/// Malley's method about an axis: pdf `cos theta / pi` on the hemisphere, 0 below it.
pub struct CosineHemisphere {
    frame: AxisFrame,
    target: Target,
    info: SamplerInfo,
}

impl CosineHemisphere {
    /// About `params.axis` (unit; default z); any other parameter is refused.
    pub fn new(params: &SamplerParams) -> Result<CosineHemisphere, HatboxError> {
        axis::no_scalar_params("cosine-hemisphere", params)?;
        let axis = axis::unit_axis("cosine-hemisphere", params)?;
        let target = Target::CosineHemisphere { axis };
        Ok(CosineHemisphere {
            frame: AxisFrame::new(axis),
            target: target.clone(),
            info: SamplerInfo {
                name: "cosine-hemisphere".into(),
                claims: target,
                true_density: None,
                defect: None,
                uniforms: Uniforms::Fixed(2),
                map: None,
            },
        })
    }
}

/// Shirley-Chiu concentric map of [0,1)^2 onto the unit disk: `(r, phi)` with `r` signed.
#[inline(always)]
fn concentric_disk<F: Real>(u0: F, u1: F) -> (F, F) {
    let a = F::lit(2.0) * u0 - F::one();
    let b = F::lit(2.0) * u1 - F::one();
    if a == F::zero() && b == F::zero() {
        (F::zero(), F::zero())
    } else if a.abs() > b.abs() {
        (a, F::FRAC_PI_4() * (b / a))
    } else {
        (b, F::FRAC_PI_2() - F::FRAC_PI_4() * (a / b))
    }
}

impl TwoUniformWarp for CosineHemisphere {
    fn info(&self) -> &SamplerInfo {
        &self.info
    }
    #[inline(always)]
    fn warp<F: Real>(&self, u0: F, u1: F) -> Vec3<F> {
        let (r, phi) = concentric_disk(u0, u1);
        let (s, c) = phi.sin_cos();
        let ar = r.abs();
        let z = ((F::one() - ar) * (F::one() + ar)).max(F::zero()).sqrt();
        self.frame.world_of([r * c, r * s, z])
    }
    fn pdf(&self, omega: Vec3<f64>) -> Option<f64> {
        Some(self.target.pdf(omega))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn disk_centre_is_the_axis_and_corners_the_rim() {
        let s = CosineHemisphere::new(&crate::samplers::SamplerParams::default()).unwrap();
        assert_eq!(s.warp(0.5f64, 0.5), [0.0, 0.0, 1.0]);
        let w = s.warp(0.0f64, 0.0);
        assert_eq!(w[2], 0.0);
        assert!((w[0] * w[0] + w[1] * w[1] - 1.0).abs() < 1e-15);
    }
}
