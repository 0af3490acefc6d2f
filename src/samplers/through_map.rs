//! Uniform (u, v) pushed through a square-to-sphere map: `equal-area-cylindrical`,
//! `lat-long-naive` and `equal-area-octahedral`.
//!
//! With (u, v) uniform on [0,1)^2 the density on the sphere is `1 / J(u, v)` at the image
//! point, `J = |dF/du x dF/dv|` the map's area element (change of variables; pbrt-v4,
//! "Sampling Multidimensional Functions", transforming between distributions). So:
//! - `equal-area-cylindrical` (Lambert 1772; Archimedes' hat-box theorem): `J = 4 pi`, pdf
//!   `1 / (4 pi)`, uniform;
//! - `equal-area-octahedral` (Clarberg 2008): `J = 4 pi`, pdf `1 / (4 pi)`, uniform;
//! - `lat-long-naive` (`theta = pi v`): `J = 2 pi^2 sin theta`, pdf `1 / (2 pi^2 sin theta)`,
//!   which piles up at the poles although it is often used as if it were uniform
//!   (CLAIMS.md, C4).

use super::warp::TwoUniformWarp;
use super::{SamplerInfo, Uniforms};
use crate::geometry::Vec3;
use crate::maps::{EqualAreaCylindrical, EqualAreaOctahedral, LatLong, SphereMap};
use crate::real::Real;
use crate::targets::Target;

/// A map whose forward formula can be evaluated in either float type.
pub(crate) trait GenericForward: SphereMap + Default + Copy + 'static {
    fn forward<F: Real>(u: F, v: F) -> Vec3<F>;
}

impl GenericForward for EqualAreaCylindrical {
    #[inline(always)]
    fn forward<F: Real>(u: F, v: F) -> Vec3<F> {
        EqualAreaCylindrical::forward(u, v)
    }
}

impl GenericForward for LatLong {
    #[inline(always)]
    fn forward<F: Real>(u: F, v: F) -> Vec3<F> {
        LatLong::forward(u, v)
    }
}

impl GenericForward for EqualAreaOctahedral {
    #[inline(always)]
    fn forward<F: Real>(u: F, v: F) -> Vec3<F> {
        EqualAreaOctahedral::forward(u, v)
    }
}

/// Uniform (u, v) through the map `M`; pdf `1 / M::area_element(M::inverse(omega))`.
pub(crate) struct ThroughMap<M> {
    map: M,
    info: SamplerInfo,
}

impl<M: GenericForward> ThroughMap<M> {
    fn with_info(
        name: &str,
        claims: Target,
        true_density: Option<&str>,
        defect: Option<&'static str>,
    ) -> ThroughMap<M> {
        let map = M::default();
        ThroughMap {
            info: SamplerInfo {
                name: name.to_string(),
                claims,
                true_density: true_density.map(str::to_string),
                defect,
                uniforms: Uniforms::Fixed(2),
                map: Some(map.name()),
            },
            map,
        }
    }
}

impl ThroughMap<EqualAreaCylindrical> {
    /// `equal-area-cylindrical`: the note's sampler, uniform on the sphere.
    pub(crate) fn equal_area_cylindrical() -> Self {
        Self::with_info("equal-area-cylindrical", Target::UniformSphere, None, None)
    }
}

impl ThroughMap<EqualAreaOctahedral> {
    /// `equal-area-octahedral`: Clarberg's map, uniform on the sphere.
    pub(crate) fn equal_area_octahedral() -> Self {
        Self::with_info("equal-area-octahedral", Target::UniformSphere, None, None)
    }
}

impl ThroughMap<LatLong> {
    /// `lat-long-naive`: claims the uniform sphere, has density `1 / (2 pi^2 sin theta)`.
    pub(crate) fn lat_long_naive() -> Self {
        Self::with_info(
            "lat-long-naive",
            Target::UniformSphere,
            Some(
                "1 / (2 pi^2 sin theta): uniform (u, v) through theta = pi v piles up at the poles",
            ),
            Some("naive lat-long: uniform (u,v) without the sin(theta) correction"),
        )
    }
}

impl<M: GenericForward> TwoUniformWarp for ThroughMap<M> {
    fn info(&self) -> &SamplerInfo {
        &self.info
    }
    #[inline(always)]
    fn warp<F: Real>(&self, u: F, v: F) -> Vec3<F> {
        M::forward(u, v)
    }
    fn pdf(&self, omega: Vec3<f64>) -> Option<f64> {
        let [u, v] = self.map.inverse_f64(omega);
        Some(1.0 / self.map.area_element(u, v))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::samplers::Sampler;
    use std::f64::consts::PI;

    #[test]
    fn lat_long_pdf_is_the_inverse_sine_law() {
        let s = ThroughMap::lat_long_naive();
        let t: f64 = 0.3;
        let p = Sampler::pdf(&s, [t.sin(), 0.0, t.cos()]).unwrap();
        assert!((p * 2.0 * PI * PI * t.sin() - 1.0).abs() < 1e-12);
        assert!(Sampler::info(&s).defect.is_some());
    }

    #[test]
    fn equal_area_pdfs_are_constant() {
        let c = ThroughMap::equal_area_cylindrical();
        let o = ThroughMap::equal_area_octahedral();
        for w in [[0.0, 0.0, 1.0], [0.6, 0.0, -0.8], [0.0, -1.0, 0.0]] {
            assert_eq!(Sampler::pdf(&c, w), Some(0.25 / PI));
            assert_eq!(Sampler::pdf(&o, w), Some(0.25 / PI));
        }
    }
}
