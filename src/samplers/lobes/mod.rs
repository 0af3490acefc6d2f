//! Samplers of the lobes of [`crate::targets::lobes`] (von Mises-Fisher, Henyey-Greenstein,
//! GGX normals, Phong), one file a family, each with two forms that agree in exact
//! arithmetic and claim the same target:
//!
//! - the **stable** sampler (`vmf`, `hg`, `ggx`, `phong`): the lobe's own inverse CDF in the
//!   versine, [`Lobe::versine_of`], then `cos theta = 1 - h`, `sin theta = sqrt(h (2 - h))`
//!   and azimuth `2 pi u1`. `h` keeps its relative precision for the narrowest lobe hatbox
//!   accepts, so the f32 form agrees with the f64 one to a few ulps of `h`;
//! - the **naive textbook** sampler (`vmf-naive`, ...): the formula for `cos theta` as it is
//!   usually printed, then `sin theta = sqrt(max(0, 1 - cos^2))`. Correct in exact arithmetic,
//!   it loses its digits in f32 once the lobe is narrow (its median polar angle below
//!   `2^-12 = 2.4e-4` rad, where `cos theta` rounds to 1), and `hg-naive` also where `g -> 0`.
//!
//! The pdf of every one is the target's ([`Target::pdf`]); constants are computed in f64 and
//! rounded to the sampler's float type once. Each takes its lobe's parameter (required) and
//! any nonzero axis; a backward Henyey-Greenstein lobe (`g < 0`) is claimed as given, and the
//! stable sampler draws it as the forward lobe of `-g` about the antipodal axis
//! ([`Lobe::canonical`]).
//!
//! Beside them, `ggx-visible` (Dupuy and Benyoub 2023) and `ggx-visible-heitz` (Heitz 2018)
//! sample the GGX normals visible from an incident direction, a density that is not symmetric
//! about the normal ([`crate::targets::ggx_visible_normals`]); they take `alpha` and
//! `theta_i` and no axis.

mod ggx;
mod ggx_reflected;
mod ggx_visible;
mod hg;
mod phong;
mod vmf;

pub(crate) use ggx::{GgxNaive, GgxStable};
pub(crate) use ggx_reflected::GgxReflected;
pub(crate) use ggx_visible::Visible;
pub(crate) use ggx_visible::{GgxVisible, GgxVisibleHeitz};
pub(crate) use hg::{HgNaive, HgStable};
pub(crate) use phong::{PhongNaive, PhongStable};
pub(crate) use vmf::{VmfNaive, VmfStable};

use super::axis::{self, AxisFrame};
use super::warp::TwoUniformWarp;
use super::{Param, SamplerInfo, SamplerParams, Uniforms};
use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::real::Real;
use crate::targets::{Lobe, Target};

/// Below this median polar angle (2^-12 rad) a naive lobe form's `cos theta` rounds to 1 in
/// f32 for more than half the samples: the f32 form collapses onto the axis.
pub(crate) const NAIVE_F32_COLLAPSE_BELOW: f64 = 2.4e-4;

/// The claimed lobe target of a lobe sampler named `name` that takes `param` (with `default`
/// for a mutant): the lobe as the user gave it, about the unit axis.
pub(crate) fn claimed(
    name: &str,
    params: &SamplerParams,
    param: Param,
    default: Option<f64>,
) -> Result<Target, HatboxError> {
    let lobe = axis::lobe(name, params, param, default)?;
    let axis = axis::unit_axis(name, params)?;
    Ok(Target::Lobe { axis, lobe })
}

/// The info of a lobe sampler claiming `claims` (two uniforms, no map, no defect).
pub(crate) fn info(name: &str, claims: Target) -> SamplerInfo {
    SamplerInfo {
        name: name.to_string(),
        claims,
        true_density: None,
        defect: None,
        uniforms: Uniforms::Fixed(2),
        map: None,
    }
}

/// The direction at polar angle `(cos, sin)` and azimuth `2 pi u` about the frame's axis.
#[inline(always)]
pub(crate) fn direction<F: Real>(frame: &AxisFrame, cos: F, sin: F, u: F) -> Vec3<F> {
    let (sp, cp) = (F::TAU() * u).sin_cos();
    frame.world_of([sin * cp, sin * sp, cos])
}

/// The direction at versine `h` and azimuth `2 pi u`: `cos = 1 - h`, `sin = sqrt(h (2 - h))`.
#[inline(always)]
pub(crate) fn direction_of_versine<F: Real>(frame: &AxisFrame, h: F, u: F) -> Vec3<F> {
    let sin = (h * (F::lit(2.0) - h)).max(F::zero()).sqrt();
    direction(frame, F::one() - h, sin, u)
}

/// `sqrt(max(0, 1 - cos^2))`, the naive forms' sine.
#[inline(always)]
pub(crate) fn naive_sin<F: Real>(cos: F) -> F {
    (F::one() - cos * cos).max(F::zero()).sqrt()
}

/// The stable warp of a lobe: `h = versine_of(u0)` about the axis of the lobe's mass, for the
/// lobe it really samples (`sampled`, a [`Target::Lobe`]), while claiming `info.claims`. The
/// four stable samplers claim what they sample; the radial mutants do not.
pub(crate) struct LobeWarp {
    frame: AxisFrame,
    /// The sampled lobe in its own frame ([`Lobe::canonical`]).
    lobe: Lobe,
    sampled: Target,
    pub(crate) info: SamplerInfo,
}

impl LobeWarp {
    /// `sampled` must be a lobe target (its canonical lobe is drawn about its `axis()`).
    pub(crate) fn new(info: SamplerInfo, sampled: Target) -> Result<LobeWarp, HatboxError> {
        let lobe = sampled.lobe().ok_or_else(|| {
            HatboxError::Invalid(format!(
                "sampler '{}': {} is not a lobe",
                info.name,
                sampled.name()
            ))
        })?;
        Ok(LobeWarp {
            frame: AxisFrame::new(sampled.axis()),
            lobe: lobe.canonical().1,
            sampled,
            info,
        })
    }

    /// The stable sampler of the lobe it claims.
    pub(crate) fn correct(name: &str, claims: Target) -> Result<LobeWarp, HatboxError> {
        LobeWarp::new(info(name, claims.clone()), claims)
    }
}

impl TwoUniformWarp for LobeWarp {
    fn info(&self) -> &SamplerInfo {
        &self.info
    }
    #[inline(always)]
    fn warp<F: Real>(&self, u0: F, u1: F) -> Vec3<F> {
        direction_of_versine(&self.frame, self.lobe.versine_of(u0), u1)
    }
    fn pdf(&self, omega: Vec3<f64>) -> Option<f64> {
        Some(self.sampled.pdf(omega))
    }
}

/// What a naive lobe sampler keeps: the frame of the given axis, the claimed target, the info.
pub(crate) struct NaiveCore {
    pub(crate) frame: AxisFrame,
    pub(crate) target: Target,
    pub(crate) info: SamplerInfo,
}

impl NaiveCore {
    /// The core of a naive sampler named `name` claiming the lobe target `target` (from
    /// [`claimed`]), drawn about the axis as given.
    pub(crate) fn of(name: &str, target: Target) -> NaiveCore {
        let axis = match target {
            Target::Lobe { axis, .. } => axis,
            _ => target.axis(),
        };
        NaiveCore {
            frame: AxisFrame::new(axis),
            target: target.clone(),
            info: info(name, target.clone()),
        }
    }

    /// The core of the naive sampler `name`, which needs `param`.
    pub(crate) fn new(
        name: &str,
        params: &SamplerParams,
        param: Param,
    ) -> Result<NaiveCore, HatboxError> {
        Ok(NaiveCore::of(name, claimed(name, params, param, None)?))
    }

    /// The claimed lobe's parameter.
    pub(crate) fn parameter(&self) -> f64 {
        self.target.lobe().map_or(0.0, |l| l.parameter())
    }
}

/// The four stable samplers share one warp; each family's type wraps it.
macro_rules! stable_sampler {
    ($ty:ident, $name:expr, $param:expr) => {
        impl $ty {
            pub const NAME: &'static str = $name;

            pub fn new(params: &SamplerParams) -> Result<$ty, HatboxError> {
                let claims = super::claimed(Self::NAME, params, $param, None)?;
                Ok($ty(super::LobeWarp::correct(Self::NAME, claims)?))
            }
        }

        $crate::samplers::lobes::lobe_warp_wrapper!($ty);
    };
}
pub(crate) use stable_sampler;

/// `impl TwoUniformWarp for $ty`, a tuple struct around one [`LobeWarp`], by delegation: the
/// stable samplers and the mutants that run a stable warp for a parameter other than the one
/// they claim share it.
macro_rules! lobe_warp_wrapper {
    ($ty:ident) => {
        impl $crate::samplers::warp::TwoUniformWarp for $ty {
            fn info(&self) -> &$crate::samplers::SamplerInfo {
                &self.0.info
            }
            #[inline(always)]
            fn warp<F: $crate::real::Real>(&self, u0: F, u1: F) -> $crate::geometry::Vec3<F> {
                self.0.warp(u0, u1)
            }
            fn pdf(&self, omega: $crate::geometry::Vec3<f64>) -> Option<f64> {
                $crate::samplers::warp::TwoUniformWarp::pdf(&self.0, omega)
            }
        }
    };
}
pub(crate) use lobe_warp_wrapper;

#[cfg(test)]
pub(crate) mod testing {
    //! What the families' tests share: directions are unit and in the support, and the
    //! versine of an output measured against its f64 reference.
    use crate::geometry::{norm, to_f64, versine_to_axis, Vec3};
    use crate::samplers::Sampler;

    /// 200 uniforms spread over (0, 1), with the ends (0, the smallest f32 uniform, 1 - ulp).
    pub fn uniforms() -> Vec<(f32, f32)> {
        let mut v: Vec<(f32, f32)> = (1..200)
            .map(|k| ((k as f32) / 200.0, ((k * 37) % 200) as f32 / 200.0))
            .collect();
        v.extend([
            (0.0, 0.3),
            (2f32.powi(-24), 0.6),
            (1e-6, 0.1),
            (1.0 - 2f32.powi(-24), 0.9),
            (0.999_99, 0.25),
        ]);
        v
    }

    /// Every f32 and f64 output over [`uniforms`] (and f64 samples from a generator) is unit
    /// within a few ulps and in the claimed support.
    pub(crate) fn unit_and_in_support(s: &dyn Sampler) {
        let t = s.info().claims.clone();
        let mut rng = crate::rng::chunk_rng(5, 6, 7);
        let mut outs: Vec<(Vec3<f64>, f64)> = Vec::new();
        for (a, b) in uniforms() {
            outs.push((to_f64(s.warp_f32(&[a, b]).unwrap()), 1e-6));
            outs.push((s.warp_f64(&[a as f64, b as f64]).unwrap(), 1e-14));
            outs.push((s.sample_f64(&mut rng), 1e-14));
            outs.push((to_f64(s.sample_f32(&mut rng)), 1e-6));
        }
        for (o, tol) in outs {
            assert!(
                (norm(o) - 1.0).abs() < tol,
                "{}: |{o:?}| = {}",
                s.info().name,
                norm(o)
            );
            assert!(t.in_support(o, tol), "{}: {o:?} outside", s.info().name);
        }
    }

    /// The largest relative error of the versine (about the claimed target's axis) of the f32
    /// output against `reference`'s f64 output for the same uniforms (the sampler itself, to
    /// measure what its f32 form loses), over [`uniforms`] with `u0` in (0, 1).
    pub(crate) fn max_rel_versine_error(s: &dyn Sampler, reference: &dyn Sampler) -> f64 {
        let axis = reference.info().claims.axis();
        let mut worst = 0.0f64;
        for (a, b) in uniforms() {
            if a == 0.0 {
                continue;
            }
            let h32 = versine_to_axis(to_f64(s.warp_f32(&[a, b]).unwrap()), axis);
            let h64 = versine_to_axis(reference.warp_f64(&[a as f64, b as f64]).unwrap(), axis);
            if h64 > 0.0 {
                worst = worst.max((h32 / h64 - 1.0).abs());
            }
        }
        worst
    }
}
