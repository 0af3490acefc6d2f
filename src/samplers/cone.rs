//! `cone-naive` and `cone-versine`: uniform directions in the cap `theta <= theta_max` about
//! an axis (a spotlight's cone), by two formulas that agree in exact arithmetic.
//!
//! The cap's area is `2 pi (1 - cos theta_max)` (hat-box theorem: a zone's area is 2 pi times
//! its height), so `cos theta` uniform on [cos theta_max, 1] with `phi` uniform is uniform on
//! the cap (CLAIMS.md, C6). pdf `1 / (2 pi (1 - cos theta_max))` inside, 0 outside. pbrt-v4
//! keeps this as `SampleUniformCone` / `UniformConePDF` (`src/pbrt/util/sampling.h`).
//!
//! - `cone-naive`: `cos theta = (1 - u) + u cos theta_max`, `sin theta = sqrt(1 - cos^2)`,
//!   pbrt's form. In f32 `cos theta_max` rounds to exactly 1 for `theta_max < 2^-12 =
//!   2.44e-4` rad, and every sample is the axis; in f64 the same happens below about 1.05e-8.
//! - `cone-versine`: the stable form of CLAIMS.md: `h = u * 2 sin^2(theta_max / 2)` (the
//!   versine `1 - cos theta`, computed without subtracting nearly equal numbers),
//!   `cos theta = 1 - h`, `sin theta = sqrt(h (2 - h))`. `h` keeps its relative precision for
//!   every `theta_max` down to 1e-8, so the polar angle does too.
//!
//! Both take `theta_max` in [1e-8, pi] (an error otherwise) and any nonzero axis. The
//! constants (`cos theta_max`, `2 sin^2(theta_max / 2)`) are computed in f64 and rounded to the
//! sampler's float type: the f32 naive cone collapses even with the best f32 constant there is.

use super::axis::{self, AxisFrame};
use super::warp::TwoUniformWarp;
use super::{SamplerInfo, SamplerParams, Uniforms};
use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::real::Real;
use crate::targets::Target;

/// What both cone samplers keep: the frame, the target cap, the info.
struct Cone {
    frame: AxisFrame,
    target: Target,
    info: SamplerInfo,
}

impl Cone {
    fn new(name: &str, params: &SamplerParams) -> Result<Cone, HatboxError> {
        let theta_max = axis::theta_max(name, params, None)?;
        let axis = axis::unit_axis(name, params)?;
        let target = Target::Cap { axis, theta_max };
        Ok(Cone {
            frame: AxisFrame::new(axis),
            target: target.clone(),
            info: SamplerInfo {
                name: name.to_string(),
                claims: target,
                true_density: None,
                defect: None,
                uniforms: Uniforms::Fixed(2),
                map: None,
            },
        })
    }

    /// The direction at polar angle (cos, sin) and azimuth `2 pi u`, about the axis.
    #[inline(always)]
    fn direction<F: Real>(&self, cos: F, sin: F, u: F) -> Vec3<F> {
        let (sp, cp) = (F::TAU() * u).sin_cos();
        self.frame.world_of([sin * cp, sin * sp, cos])
    }
}

/// `cos theta = (1 - u) + u cos theta_max`, `sin theta = sqrt(1 - cos^2 theta)`.
pub(crate) struct ConeNaive {
    cone: Cone,
    cos_max: f64,
}

impl ConeNaive {
    /// Below this half-angle (2^-12 rad) `cos theta_max` rounds to exactly 1 in f32, and the
    /// f32 form collapses onto the axis (CLAIMS.md, precision).
    pub(crate) const F32_COLLAPSE_BELOW: f64 = 2.4e-4;

    pub fn new(params: &SamplerParams) -> Result<ConeNaive, HatboxError> {
        let cone = Cone::new("cone-naive", params)?;
        let Target::Cap { theta_max, .. } = cone.target else {
            unreachable!("Cone::new makes a cap")
        };
        Ok(ConeNaive {
            cone,
            cos_max: theta_max.cos(),
        })
    }
}

impl TwoUniformWarp for ConeNaive {
    fn info(&self) -> &SamplerInfo {
        &self.cone.info
    }
    #[inline(always)]
    fn warp<F: Real>(&self, u0: F, u1: F) -> Vec3<F> {
        let cos = (F::one() - u0) + u0 * F::lit(self.cos_max);
        let sin = (F::one() - cos * cos).max(F::zero()).sqrt();
        self.cone.direction(cos, sin, u1)
    }
    fn pdf(&self, omega: Vec3<f64>) -> Option<f64> {
        Some(self.cone.target.pdf(omega))
    }
}

/// `h = u * 2 sin^2(theta_max / 2)`, `cos theta = 1 - h`, `sin theta = sqrt(h (2 - h))`.
pub(crate) struct ConeVersine {
    cone: Cone,
    h_max: f64,
}

impl ConeVersine {
    pub fn new(params: &SamplerParams) -> Result<ConeVersine, HatboxError> {
        let cone = Cone::new("cone-versine", params)?;
        let h_max = cone.target.support_versine();
        Ok(ConeVersine { cone, h_max })
    }
}

impl TwoUniformWarp for ConeVersine {
    fn info(&self) -> &SamplerInfo {
        &self.cone.info
    }
    #[inline(always)]
    fn warp<F: Real>(&self, u0: F, u1: F) -> Vec3<F> {
        let h = u0 * F::lit(self.h_max);
        let sin = (h * (F::lit(2.0) - h)).sqrt();
        self.cone.direction(F::one() - h, sin, u1)
    }
    fn pdf(&self, omega: Vec3<f64>) -> Option<f64> {
        Some(self.cone.target.pdf(omega))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{angle_between, norm};

    fn params(theta_max: f64, axis: Vec3<f64>) -> SamplerParams {
        SamplerParams {
            theta_max: Some(theta_max),
            axis,
            ..SamplerParams::default()
        }
    }

    #[test]
    fn theta_max_is_required_and_checked() {
        assert!(ConeNaive::new(&SamplerParams::default()).is_err());
        assert!(ConeVersine::new(&params(1e-9, [0.0, 0.0, 1.0])).is_err());
        assert!(ConeVersine::new(&params(3.2, [0.0, 0.0, 1.0])).is_err());
        assert!(ConeVersine::new(&params(0.1, [0.0, 0.0, 0.0])).is_err());
        assert!(ConeVersine::new(&params(1e-8, [0.0, 0.0, 1.0])).is_ok());
    }

    #[test]
    fn the_rim_is_reached_about_any_axis() {
        let axis = [0.48, -0.6, 0.64];
        let s = ConeVersine::new(&params(0.3, axis)).unwrap();
        let rim = s.warp(1.0f64 - f64::EPSILON / 2.0, 0.2);
        assert!((angle_between(rim, axis) - 0.3).abs() < 1e-12);
        assert!((norm(rim) - 1.0).abs() < 1e-15);
        assert!(angle_between(s.warp(0.0f64, 0.7), axis) < 1e-15);
    }

    #[test]
    fn naive_f32_collapses_where_versine_does_not() {
        let p = params(1e-4, [0.0, 0.0, 1.0]);
        let naive = ConeNaive::new(&p).unwrap();
        let versine = ConeVersine::new(&p).unwrap();
        // Half the cap's versine: theta = 1e-4 / sqrt 2 in exact arithmetic.
        let a = naive.warp(0.5f32, 0.1);
        let b = versine.warp(0.5f32, 0.1);
        assert_eq!(a, [0.0, 0.0, 1.0]);
        let t = angle_between(crate::geometry::to_f64(b), [0.0, 0.0, 1.0]);
        assert!((t / (1e-4 / 2f64.sqrt()) - 1.0).abs() < 1e-6, "theta = {t}");
    }
}
