//! `ggx-visible` and `ggx-visible-heitz`: the GGX (Trowbridge-Reitz) normals a ray from `wi`
//! sees, for roughness `alpha` and the incident direction `wi = (sin theta_i, 0, cos theta_i)`
//! in the xz-plane, normal +z. Their pdf is the target's
//! ([`crate::targets::ggx_visible_normals`]),
//! `D_wi(h) = G1(wi) max(0, wi . h) D(h) / cos theta_i` (Heitz 2018, eq. 1).
//!
//! Both rest on the same fact: stretching the configuration by `1 / alpha` (x and y scaled by
//! `alpha` for directions, by `1 / alpha` for the surface) turns GGX of roughness `alpha` into
//! GGX of roughness 1, the distribution of the normals of a hemisphere, whose visible normals
//! from `wi_s = normalize(alpha wi_x, alpha wi_y, wi_z)` are easy to sample; the sampled
//! normal `n` is mapped back by `normalize(alpha n_x, alpha n_y, n_z)`.
//!
//! - `ggx-visible`: Dupuy and Benyoub, "Sampling Visible GGX Normals with Spherical Caps",
//!   Computer Graphics Forum 42(8) (HPG 2023). The visible normals of the hemisphere are
//!   `n = normalize(c + wi_s)` with `c` uniform on the spherical cap `z > -wi_s.z` of the unit
//!   sphere. Written here in the cap's versine: with `s = 1 + wi_s.z`, `k = u0 s` (uniform in
//!   `[0, s)`), `c = (sqrt(k (2 - k)) cos 2 pi u1, sqrt(k (2 - k)) sin 2 pi u1, 1 - k)`, and
//!   the z component of `c + wi_s` taken as `(1 - u0) s` (`1 - u0` is exact for `u0` in
//!   `[1/2, 1)`, then one rounding), positive for every `u0 < 1`, rather than as
//!   `1 - k + wi_s.z` with its cancellation.
//!   No normalization of `c + wi_s` is needed before the unstretch, which normalizes anyway.
//! - `ggx-visible-heitz`: Heitz, "Sampling the GGX Distribution of Visible Normals", JCGT 7(4),
//!   2018 (listing 1): an orthonormal basis `(T1, T2, wi_s)` with `T1` perpendicular to `wi_s`
//!   in the tangent plane, a point `(t1, t2)` of the unit disk by polar coordinates
//!   `r = sqrt(u0)`, `phi = 2 pi u1`, warped to the projected visible hemisphere by
//!   `t2 <- (1 - s) sqrt(1 - t1^2) + s t2` with `s = (1 + wi_s.z) / 2`, lifted to the
//!   hemisphere about `wi_s`, and unstretched (its z clamped at 0). Its lift
//!   `sqrt(1 - t1^2 - t2^2)` cancels at the disk's rim (`u0 -> 1`): there the f32 form loses
//!   digits the cap form keeps (f32 against f64 up to 1.9e-3 rad at `alpha = 1e-6` in the unit
//!   tests; at the listing parameters `hatbox precision` finds errors over its bound of a few
//!   ulps plus two grid steps of the inputs), so the sweep shows it rather than gating it.
//!
//! The two agree in exact arithmetic. Each takes `alpha` in [1e-6, 100] and `theta_i` in
//! [0, pi/2) (both required) and no axis (the target is about +z, `wi` in the xz-plane).
//! The basis, `wi_s` and `s` are computed in f64 and rounded to the sampler's float type once.

use super::info;
use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::real::Real;
use crate::samplers::axis;
use crate::samplers::warp::TwoUniformWarp;
use crate::samplers::{Param, SamplerInfo, SamplerParams};
use crate::targets::{ggx_visible_normals, Target};

/// What the visible-normal samplers (and `mutant:ggx-visible-no-g1`) share: `alpha`, `theta_i`
/// and the target they claim.
#[derive(Clone, Debug)]
pub(crate) struct Visible {
    pub(crate) alpha: f64,
    pub(crate) theta_i: f64,
    pub(crate) target: Target,
}

impl Visible {
    /// The parameters of the sampler `name`: `alpha` and `theta_i` as given, else from
    /// `defaults` (a mutant's); an error naming the parameter and its range when one is
    /// missing or out of range, when another scalar parameter is given, or an axis.
    pub(crate) fn of(
        name: &str,
        params: &SamplerParams,
        defaults: Option<(f64, f64)>,
    ) -> Result<Visible, HatboxError> {
        axis::only_params(name, params, &[Param::Alpha, Param::ThetaI])?;
        if params.axis != crate::targets::Z_AXIS {
            return Err(HatboxError::Invalid(format!(
                "sampler '{name}' takes no axis (got {:?}; its normal is +z and wi lies in the xz-plane)",
                params.axis
            )));
        }
        let get = |p: Param, d: Option<f64>| -> Result<f64, HatboxError> {
            let v = params.get(p).or(d).ok_or_else(|| {
                HatboxError::Invalid(format!(
                    "sampler '{name}' needs {} ({})",
                    p.name(),
                    p.range()
                ))
            })?;
            p.validate(v)
                .map_err(|e| HatboxError::Invalid(format!("sampler '{name}': {e}")))
        };
        let alpha = get(Param::Alpha, defaults.map(|d| d.0))?;
        let theta_i = get(Param::ThetaI, defaults.map(|d| d.1))?;
        let target = ggx_visible_normals(alpha, theta_i)
            .map_err(|e| HatboxError::Invalid(format!("sampler '{name}': {e}")))?;
        Ok(Visible {
            alpha,
            theta_i,
            target,
        })
    }

    /// `wi` stretched to roughness 1, `normalize(alpha sin theta_i, 0, cos theta_i)`.
    pub(crate) fn stretched_wi(&self) -> Vec3<f64> {
        let (s, c) = self.theta_i.sin_cos();
        let x = self.alpha * s;
        let n = x.hypot(c);
        [x / n, 0.0, c / n]
    }
}

/// `normalize(alpha x, alpha y, z)`: a normal of the roughness-1 configuration back to
/// roughness `alpha`.
#[inline(always)]
fn unstretch<F: Real>(alpha: F, x: F, y: F, z: F) -> Vec3<F> {
    let (x, y) = (alpha * x, alpha * y);
    let n = (x * x + y * y + z * z).sqrt();
    [x / n, y / n, z / n]
}

/// The spherical-cap sampler of GGX visible normals (Dupuy and Benyoub 2023).
pub(crate) struct GgxVisible {
    v: Visible,
    /// `wi_s.x`.
    wx: f64,
    /// `1 + wi_s.z`, the versine extent of the cap.
    cap: f64,
    info: SamplerInfo,
}

impl GgxVisible {
    pub const NAME: &'static str = "ggx-visible";

    pub fn new(params: &SamplerParams) -> Result<GgxVisible, HatboxError> {
        Ok(Self::of(Visible::of(Self::NAME, params, None)?))
    }

    /// The sampler of `v`'s visible normals.
    pub(crate) fn of(v: Visible) -> GgxVisible {
        let w = v.stretched_wi();
        GgxVisible {
            wx: w[0],
            cap: 1.0 + w[2],
            info: info(Self::NAME, v.target.clone()),
            v,
        }
    }
}

impl TwoUniformWarp for GgxVisible {
    fn info(&self) -> &SamplerInfo {
        &self.info
    }
    #[inline(always)]
    fn warp<F: Real>(&self, u0: F, u1: F) -> Vec3<F> {
        let cap = F::lit(self.cap);
        let k = u0 * cap;
        let sin = (k * (F::lit(2.0) - k)).max(F::zero()).sqrt();
        let (sp, cp) = (F::TAU() * u1).sin_cos();
        let z = (F::one() - u0) * cap;
        unstretch(
            F::lit(self.v.alpha),
            sin * cp + F::lit(self.wx),
            sin * sp,
            z,
        )
    }
    fn pdf(&self, omega: Vec3<f64>) -> Option<f64> {
        Some(self.v.target.pdf(omega))
    }
}

/// Heitz's 2018 sampler of GGX visible normals: a disk warp in a basis about `wi_s`.
pub(crate) struct GgxVisibleHeitz {
    v: Visible,
    /// `T1`, `T2`, `wi_s`.
    basis: [Vec3<f64>; 3],
    /// `(1 + wi_s.z) / 2`.
    s: f64,
    info: SamplerInfo,
}

impl GgxVisibleHeitz {
    pub const NAME: &'static str = "ggx-visible-heitz";

    pub fn new(params: &SamplerParams) -> Result<GgxVisibleHeitz, HatboxError> {
        let v = Visible::of(Self::NAME, params, None)?;
        let vh = v.stretched_wi();
        let lensq = vh[0] * vh[0] + vh[1] * vh[1];
        let t1 = if lensq > 0.0 {
            let l = lensq.sqrt();
            [-vh[1] / l, vh[0] / l, 0.0]
        } else {
            [1.0, 0.0, 0.0]
        };
        let t2 = crate::geometry::cross(vh, t1);
        Ok(GgxVisibleHeitz {
            basis: [t1, t2, vh],
            s: 0.5 * (1.0 + vh[2]),
            info: info(Self::NAME, v.target.clone()),
            v,
        })
    }
}

impl TwoUniformWarp for GgxVisibleHeitz {
    fn info(&self) -> &SamplerInfo {
        &self.info
    }
    #[inline(always)]
    fn warp<F: Real>(&self, u0: F, u1: F) -> Vec3<F> {
        let r = u0.sqrt();
        let (sp, cp) = (F::TAU() * u1).sin_cos();
        let t1 = r * cp;
        let s = F::lit(self.s);
        let t2 = (F::one() - s) * (F::one() - t1 * t1).max(F::zero()).sqrt() + s * (r * sp);
        let t3 = (F::one() - t1 * t1 - t2 * t2).max(F::zero()).sqrt();
        let [b1, b2, b3] = self.basis.map(|b| b.map(F::lit));
        let n = |i: usize| t1 * b1[i] + t2 * b2[i] + t3 * b3[i];
        unstretch(F::lit(self.v.alpha), n(0), n(1), n(2).max(F::zero()))
    }
    fn pdf(&self, omega: Vec3<f64>) -> Option<f64> {
        Some(self.v.target.pdf(omega))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{angle_between, to_f64};
    use crate::samplers::lobes::testing::{uniforms, unit_and_in_support};
    use crate::samplers::Sampler;

    fn p(alpha: f64, theta_i: f64) -> SamplerParams {
        SamplerParams {
            alpha: Some(alpha),
            theta_i: Some(theta_i),
            ..SamplerParams::default()
        }
    }

    const CASES: [(f64, f64); 8] = [
        (0.3, 0.0),
        (0.3, 1.2),
        (0.05, 0.7),
        (1.0, 1.5),
        (1e-6, 1.0),
        (1e-3, std::f64::consts::FRAC_PI_2 - 1e-4),
        (100.0, 0.3),
        (0.5, 1e-9),
    ];

    fn both(alpha: f64, theta_i: f64) -> [Box<dyn Sampler>; 2] {
        [
            Box::new(GgxVisible::new(&p(alpha, theta_i)).unwrap()),
            Box::new(GgxVisibleHeitz::new(&p(alpha, theta_i)).unwrap()),
        ]
    }

    #[test]
    fn parameters_are_required_and_checked() {
        for new in [
            |q: &SamplerParams| GgxVisible::new(q).map(drop),
            |q: &SamplerParams| GgxVisibleHeitz::new(q).map(drop),
        ] {
            let e = new(&SamplerParams::default()).unwrap_err().to_string();
            assert!(e.contains("needs alpha"), "{e}");
            let e = new(&SamplerParams {
                alpha: Some(0.3),
                ..SamplerParams::default()
            })
            .unwrap_err()
            .to_string();
            assert!(
                e.contains("needs theta_i") && e.contains("[0, pi/2)"),
                "{e}"
            );
            for (a, t) in [
                (0.0, 0.5),
                (101.0, 0.5),
                (0.3, -0.1),
                (0.3, 1.6),
                (0.3, f64::NAN),
            ] {
                assert!(new(&p(a, t)).is_err(), "{a} {t}");
            }
            let e = new(&p(0.3, 0.5).with(Param::Kappa, 1.0))
                .unwrap_err()
                .to_string();
            assert!(
                e.contains("takes no kappa") && e.contains("alpha and theta_i"),
                "{e}"
            );
            let mut tilted = p(0.3, 0.5);
            tilted.axis = [1.0, 0.0, 0.0];
            assert!(new(&tilted).unwrap_err().to_string().contains("no axis"));
        }
    }

    #[test]
    fn outputs_are_unit_and_in_the_upper_hemisphere() {
        for (a, t) in CASES {
            for s in both(a, t) {
                unit_and_in_support(s.as_ref());
                for (u0, u1) in uniforms() {
                    let o = s.warp_f64(&[u0 as f64, u1 as f64]).unwrap();
                    let o32 = s.warp_f32(&[u0, u1]).unwrap();
                    assert!(o[2] >= 0.0 && o32[2] >= 0.0, "{a} {t}: {o:?} {o32:?}");
                    assert!(s.pdf(o).unwrap().is_finite());
                }
            }
        }
    }

    #[test]
    fn f32_agrees_with_f64_for_the_same_uniforms() {
        for (a, t) in CASES {
            for s in both(a, t) {
                let mut worst = 0.0f64;
                for (u0, u1) in uniforms() {
                    let o = s.warp_f64(&[u0 as f64, u1 as f64]).unwrap();
                    let o32 = to_f64(s.warp_f32(&[u0, u1]).unwrap());
                    worst = worst.max(angle_between(o, o32));
                }
                // The cap form: a few f32 ulps, up to ~5e-6 rad where c + wi_s nearly cancels
                // (u0 -> 1 at phi -> pi, an ill-conditioned point of the map itself). Heitz's
                // lift sqrt(1 - t1^2 - t2^2) cancels at the disk's rim (u0 -> 1), where the
                // stretched normal's z of order sqrt(1 - u0) is lost to rounding: measured up
                // to 1.9e-3 rad (alpha = 1e-6, theta_i = 1).
                let bound = if s.info().name == GgxVisible::NAME {
                    1e-5
                } else {
                    5e-3
                };
                assert!(worst < bound, "{} ({a}, {t}): {worst:e} rad", s.info().name);
            }
        }
    }

    #[test]
    fn at_the_rim_the_cap_form_keeps_the_digits_heitz_f32_loses() {
        // u0 = 1 - 2^-24: Heitz's disk point lies 2^-24 inside the rim, its lift is 2^-12,
        // which f32 gets from 1 - (t1^2 + t2^2) with an absolute error of order 2^-24; the
        // cap form takes z = (1 - u0) (1 + wi_s.z) exactly.
        let u = [1.0 - f32::EPSILON / 2.0, 0.1];
        let err = |s: &dyn Sampler| {
            let o = s.warp_f64(&[u[0] as f64, u[1] as f64]).unwrap();
            angle_between(o, to_f64(s.warp_f32(&u).unwrap()))
        };
        let [cap, heitz] = both(0.3, 0.0);
        assert!(err(cap.as_ref()) < 1e-6, "{}", err(cap.as_ref()));
        assert!(err(heitz.as_ref()) > 1e-4, "{}", err(heitz.as_ref()));
    }

    #[test]
    fn normal_incidence_is_the_ggx_lobe_and_the_cap_is_exact_at_its_ends() {
        // At theta_i = 0 the visible normals are D cos: the two samplers' pdf is the ggx
        // lobe's, and the cap sampler's versine at u0 = 1/2 is the lobe's median.
        let s = GgxVisible::new(&p(0.3, 0.0)).unwrap();
        let lobe = crate::targets::Lobe::new("ggx", 0.3).unwrap();
        let t = Target::Lobe {
            axis: crate::targets::Z_AXIS,
            lobe,
        };
        for w in [[0.0, 0.0, 1.0], [0.6, 0.0, 0.8], [0.0, -0.28, 0.96]] {
            let (a, b) = (Sampler::pdf(&s, w).unwrap(), t.pdf(w));
            assert!((a / b - 1.0).abs() < 1e-12, "{w:?}: {a} {b}");
        }
        let h = crate::geometry::versine_to_axis(s.warp(0.5f64, 0.3), crate::targets::Z_AXIS);
        assert!((h / lobe.versine_of(0.5f64) - 1.0).abs() < 1e-12, "{h}");
        // u0 -> 0 is the stretched normal +z itself; u0 -> 1 the horizon side, still z > 0.
        assert_eq!(s.warp(0.0f32, 0.7), [0.0, 0.0, 1.0]);
        assert!(s.warp(1.0f32 - f32::EPSILON / 2.0, 0.5)[2] > 0.0);
    }
}
