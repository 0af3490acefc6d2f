//! Importance samplers of an environment map, each returning the pdf with its sample.
//!
//! A texel sampler draws a point (u, v) from the [`PiecewiseConstant2D`] of the map's texel
//! weights and pushes it through the map's parametrization F. Its density on the sphere is
//! `pdf_dir = pdf_uv / |dF/du x dF/dv|`:
//! - equal-area cylindrical and octahedral: weights `Y_ij`, `pdf_dir = pdf_uv / (4 pi)`
//!   (CLAIMS.md, C7): no trigonometry in the pdf, and texel probabilities equal
//!   `Y_ij Omega_ij / P`;
//! - lat-long with sin(theta): weights `Y_ij sin(theta_j)` at the row centre and
//!   `pdf_dir = pdf_uv / (2 pi^2 sin theta)` with the exact sin(theta) of the sample (pbrt-v3's
//!   infinite area light; Pharr, Jakob, Humphreys, PBR 3rd ed., sec. 14.2.4). Since
//!   `Omega_ij = (2 pi / W) 2 sin(theta_j) sin(pi / 2H)` is proportional to `sin(theta_j)`,
//!   its texel probabilities are also exactly `Y_ij Omega_ij / P`; within a texel it is
//!   uniform in theta, not in solid angle, so `L / pdf` is not constant there, and a
//!   chi-square against the map's own density on cells that cut texel rows sees it at large
//!   n (noncentrality at n = 1e8: 5346 for a 64 x 32 map on 36 x 18 cells, 29 for 1024 x 512;
//!   it shrinks as 1/H^4). Against its own density (`direction_pdf`) it is exact;
//! - the known defect `mutant:envmap-lat-long-no-sin`: lat-long weights `Y_ij` without the
//!   sin(theta) factor (the bug of forgetting the area element when building the table). Its
//!   returned pdf is its true density, so estimates stay unbiased, but it oversamples the
//!   poles by `1 / sin theta`: a chi-square test against the map's density rejects it and its
//!   variance is larger;
//! - the baseline `envmap:uniform-sphere`: `pdf = 1 / (4 pi)`, ignoring the map.
//!
//! Why a sibling of `crate::samplers::Sampler` rather than an implementation of it: that
//! trait's `info().claims` is a [`crate::targets::Target`], a `Copy` enum of four analytic
//! densities that cannot carry a W x H table, and it has no way to return the pdf with the
//! sample. [`EnvSampler`] adds both; `sample_f64`/`sample_f32`/`pdf` keep the same meaning.

use super::distribution::{PiecewiseConstant2D, SamplingMethod};
use super::map::EnvMap;
use super::octahedral_cells::zone_sector_texel_overlaps;
use super::parametrization::{Parametrization, ZoneSector};
use super::zone::overlap;
use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::maps::{EqualAreaCylindrical, EqualAreaOctahedral};
use crate::rng::{uniform_f64, HatRng};
use crate::samplers::Uniforms;
use std::f64::consts::{FRAC_1_PI, PI, TAU};

const INV_4PI: f64 = 0.25 * FRAC_1_PI;
const TWO_PI2: f64 = 2.0 * PI * PI;

/// The envmap samplers hatbox knows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
pub enum EnvSamplerKind {
    /// Texel weights `Y_ij` on the equal-area cylindrical map, `pdf = pdf_uv / (4 pi)`.
    EqualAreaCylindrical,
    /// Texel weights `Y_ij sin(theta_j)` on the lat-long map,
    /// `pdf = pdf_uv / (2 pi^2 sin theta)` (pbrt-v3's infinite area light).
    LatLongSin,
    /// Texel weights `Y_ij` on the equal-area octahedral map, `pdf = pdf_uv / (4 pi)`.
    EqualAreaOctahedral,
    /// Known defect: lat-long without the sin(theta) weight.
    LatLongNoSin,
    /// The baseline: uniform directions, `pdf = 1 / (4 pi)`, no table.
    UniformSphere,
}

impl EnvSamplerKind {
    /// Every kind, the baseline and the defect last.
    pub const ALL: [EnvSamplerKind; 5] = [
        EnvSamplerKind::EqualAreaCylindrical,
        EnvSamplerKind::LatLongSin,
        EnvSamplerKind::EqualAreaOctahedral,
        EnvSamplerKind::UniformSphere,
        EnvSamplerKind::LatLongNoSin,
    ];

    /// The registry name (`envmap:...`, or `mutant:envmap-...` for the defect).
    pub fn name(self) -> &'static str {
        match self {
            EnvSamplerKind::EqualAreaCylindrical => "envmap:equal-area-cylindrical",
            EnvSamplerKind::LatLongSin => "envmap:lat-long-sin",
            EnvSamplerKind::EqualAreaOctahedral => "envmap:equal-area-octahedral",
            EnvSamplerKind::LatLongNoSin => "mutant:envmap-lat-long-no-sin",
            EnvSamplerKind::UniformSphere => "envmap:uniform-sphere",
        }
    }

    /// The kind named `name`; an unknown name is an error listing the valid ones.
    pub fn parse(name: &str) -> Result<EnvSamplerKind, HatboxError> {
        Self::ALL
            .into_iter()
            .find(|k| k.name() == name)
            .ok_or_else(|| {
                let names: Vec<&str> = Self::ALL.iter().map(|k| k.name()).collect();
                HatboxError::unknown_name("envmap sampler", name, &names)
            })
    }

    /// The parametrization the map must be in (`None`: any).
    pub fn parametrization(self) -> Option<Parametrization> {
        match self {
            EnvSamplerKind::EqualAreaCylindrical => Some(Parametrization::EqualAreaCylindrical),
            EnvSamplerKind::EqualAreaOctahedral => Some(Parametrization::EqualAreaOctahedral),
            EnvSamplerKind::LatLongSin | EnvSamplerKind::LatLongNoSin => {
                Some(Parametrization::LatLong)
            }
            EnvSamplerKind::UniformSphere => None,
        }
    }

    /// For the known defect, the bug it models.
    pub fn defect(self) -> Option<&'static str> {
        match self {
            EnvSamplerKind::LatLongNoSin => Some(
                "lat-long table built from luminance alone, without the sin(theta) area-element weight: oversamples the poles by 1/sin(theta)",
            ),
            _ => None,
        }
    }

    /// The work of the warp and pdf per sample, beyond the two uniforms and the table.
    pub fn warp_ops(self) -> &'static str {
        match self {
            EnvSamplerKind::EqualAreaCylindrical => "1 sincos, 1 sqrt; pdf a multiply",
            EnvSamplerKind::EqualAreaOctahedral => {
                "1 sincos, 1 sqrt, 1 divide, abs/sign folds; pdf a multiply"
            }
            EnvSamplerKind::LatLongSin | EnvSamplerKind::LatLongNoSin => {
                "2 sincos; pdf a divide by 2 pi^2 sin(theta)"
            }
            EnvSamplerKind::UniformSphere => "1 sincos, 1 sqrt; no table",
        }
    }
}

/// What an envmap sampler is, for reports.
#[derive(Clone, Debug, serde::Serialize)]
pub struct EnvSamplerInfo {
    /// [`EnvSamplerKind::name`].
    pub name: &'static str,
    /// Which sampler.
    pub kind: EnvSamplerKind,
    /// The map's parametrization (`None` for the baseline).
    pub parametrization: Option<Parametrization>,
    /// How its texel table is searched (`None` for the baseline).
    pub method: Option<SamplingMethod>,
    /// The density it claims: the map's own, `Y(omega) / P` (the baseline claims uniform).
    pub claims: &'static str,
    /// Its true density where that differs from the claim, in words.
    pub true_density: Option<&'static str>,
    /// For the known defect, the bug it models.
    pub defect: Option<&'static str>,
    /// Uniforms per sample.
    pub uniforms: Uniforms,
    /// [`EnvSamplerKind::warp_ops`].
    pub warp_ops: &'static str,
}

/// An importance sampler of directions that returns its pdf with each sample.
pub trait EnvSampler: Send + Sync {
    /// What it is, for reports.
    fn info(&self) -> &EnvSamplerInfo;
    /// A direction and its density with respect to solid angle (f64 throughout).
    fn sample_with_pdf(&self, rng: &mut HatRng) -> (Vec3<f64>, f64);
    /// The same in f32: the table step in f64, the warp and pdf in f32, as a renderer with
    /// f32 directions would evaluate them.
    fn sample_with_pdf_f32(&self, rng: &mut HatRng) -> (Vec3<f32>, f32);
    /// The sampler's density at a unit direction (its true density).
    fn direction_pdf(&self, omega: Vec3<f64>) -> f64;
    /// The exact probability of a zone sector (phi within [0, 2 pi]) under the sampler (every
    /// sampler here has one; `None` is for samplers added later that do not).
    fn probability_of_zone_sector(&self, s: &ZoneSector) -> Option<f64>;
    /// The texel distribution, for texel samplers.
    fn distribution(&self) -> Option<&PiecewiseConstant2D>;
    /// A direction without its pdf.
    fn sample_f64(&self, rng: &mut HatRng) -> Vec3<f64> {
        self.sample_with_pdf(rng).0
    }
}

/// Builds an envmap sampler for `map` (validated first: NaN, infinite, negative or all-zero
/// maps are refused naming the first bad texel). The map must be in the parametrization the
/// sampler needs (resample it with [`super::resample()`] otherwise).
pub fn build_sampler(
    kind: EnvSamplerKind,
    map: &EnvMap,
    method: SamplingMethod,
) -> Result<Box<dyn EnvSampler>, HatboxError> {
    map.validate()?;
    let info = EnvSamplerInfo {
        name: kind.name(),
        kind,
        parametrization: kind.parametrization(),
        method: kind.parametrization().map(|_| method),
        claims: match kind {
            EnvSamplerKind::UniformSphere => "uniform: 1 / (4 pi)",
            _ => "the map's density Y(omega) / P",
        },
        true_density: match kind {
            EnvSamplerKind::LatLongNoSin => Some("proportional to Y(omega) / sin(theta)"),
            EnvSamplerKind::LatLongSin => Some(
                "texel probabilities Y_ij Omega_ij / P exactly; within a texel uniform in theta, density proportional to sin(theta_j) / sin(theta)",
            ),
            _ => None,
        },
        defect: kind.defect(),
        uniforms: Uniforms::Fixed(2),
        warp_ops: kind.warp_ops(),
    };
    let Some(param) = kind.parametrization() else {
        return Ok(Box::new(UniformSphereSampler { info }));
    };
    if map.parametrization() != param {
        return Err(HatboxError::Invalid(format!(
            "sampler {} needs a map in {}; this map is {} (resample it first)",
            kind.name(),
            param.name(),
            map.parametrization().name()
        )));
    }
    let (w, h) = (map.width(), map.height());
    let dist = match kind {
        EnvSamplerKind::LatLongSin => {
            let row_sin: Vec<f64> = (0..h)
                .map(|j| (PI * (j as f64 + 0.5) / h as f64).sin())
                .collect();
            PiecewiseConstant2D::new(w, h, |i, j| map.luminance(i, j) * row_sin[j], method)?
        }
        _ => PiecewiseConstant2D::new(w, h, |i, j| map.luminance(i, j), method)?,
    };
    Ok(Box::new(TexelSampler { info, param, dist }))
}

/// Builds a sampler from an existing distribution over a W x H grid of `param`.
pub fn texel_sampler_from_distribution(
    kind: EnvSamplerKind,
    dist: PiecewiseConstant2D,
) -> Result<Box<dyn EnvSampler>, HatboxError> {
    let param = kind.parametrization().ok_or_else(|| {
        HatboxError::Invalid(format!("{} has no texel distribution", kind.name()))
    })?;
    let info = EnvSamplerInfo {
        name: kind.name(),
        kind,
        parametrization: Some(param),
        method: Some(dist.method()),
        claims: "the map's density Y(omega) / P",
        true_density: None,
        defect: kind.defect(),
        uniforms: Uniforms::Fixed(2),
        warp_ops: kind.warp_ops(),
    };
    Ok(Box::new(TexelSampler { info, param, dist }))
}

struct TexelSampler {
    info: EnvSamplerInfo,
    param: Parametrization,
    dist: PiecewiseConstant2D,
}

impl EnvSampler for TexelSampler {
    fn info(&self) -> &EnvSamplerInfo {
        &self.info
    }

    #[inline]
    fn sample_with_pdf(&self, rng: &mut HatRng) -> (Vec3<f64>, f64) {
        let xi = [uniform_f64(rng), uniform_f64(rng)];
        let s = self.dist.sample(xi);
        match self.param {
            Parametrization::LatLong => {
                let (st, ct) = (PI * s.v).sin_cos();
                let (sp, cp) = (TAU * s.u).sin_cos();
                let pdf = if s.pdf_uv == 0.0 {
                    0.0
                } else {
                    s.pdf_uv / (TWO_PI2 * st)
                };
                ([st * cp, st * sp, ct], pdf)
            }
            // One arm a map, each calling its map's forward directly: through the shared
            // `Parametrization::forward` dispatch the cylindrical warp is slower.
            Parametrization::EqualAreaCylindrical => {
                (EqualAreaCylindrical::forward(s.u, s.v), s.pdf_uv * INV_4PI)
            }
            Parametrization::EqualAreaOctahedral => {
                (EqualAreaOctahedral::forward(s.u, s.v), s.pdf_uv * INV_4PI)
            }
        }
    }

    fn sample_with_pdf_f32(&self, rng: &mut HatRng) -> (Vec3<f32>, f32) {
        let xi = [uniform_f64(rng), uniform_f64(rng)];
        let s = self.dist.sample(xi);
        let below = 1.0f32 - f32::EPSILON / 2.0;
        let (u, v) = ((s.u as f32).min(below), (s.v as f32).min(below));
        let pdf_uv = s.pdf_uv as f32;
        match self.param {
            Parametrization::LatLong => {
                let (st, ct) = (std::f32::consts::PI * v).sin_cos();
                let (sp, cp) = (std::f32::consts::TAU * u).sin_cos();
                let pdf = if pdf_uv == 0.0 {
                    0.0
                } else {
                    pdf_uv / (TWO_PI2 as f32 * st)
                };
                ([st * cp, st * sp, ct], pdf)
            }
            p => (p.forward(u, v), pdf_uv * INV_4PI as f32),
        }
    }

    fn direction_pdf(&self, omega: Vec3<f64>) -> f64 {
        let (i, j) = self
            .param
            .texel_of(self.dist.width(), self.dist.height(), omega);
        let pdf_uv = self.dist.pdf_texel(i, j);
        match self.param {
            Parametrization::LatLong => {
                if pdf_uv == 0.0 {
                    0.0
                } else {
                    let n = crate::geometry::norm(omega);
                    pdf_uv / (TWO_PI2 * omega[0].hypot(omega[1]) / n)
                }
            }
            _ => pdf_uv * INV_4PI,
        }
    }

    fn probability_of_zone_sector(&self, s: &ZoneSector) -> Option<f64> {
        let (w, h) = (self.dist.width(), self.dist.height());
        if !self.param.has_zone_sector_texels() {
            // Octahedral: uniform in (u, v) within a texel, so the texel's probability times
            // the exact area fraction of the sector's preimage.
            return Some(
                zone_sector_texel_overlaps(w, h, s)
                    .iter()
                    .map(|&(i, j, f)| self.dist.texel_probability(i, j) * f)
                    .sum(),
            );
        }
        let cols = index_range(s.phi[0] / TAU, s.phi[1] / TAU, w);
        let theta = |z: f64| ((1.0 - z) * (1.0 + z)).max(0.0).sqrt().atan2(z);
        let (rows, query) = match self.param {
            Parametrization::LatLong => {
                // Within a texel the sample is uniform in (phi, theta).
                let t = [theta(s.z[1]), theta(s.z[0])];
                (index_range(t[0] / PI, t[1] / PI, h), t)
            }
            _ => (
                index_range((s.z[0] + 1.0) / 2.0, (s.z[1] + 1.0) / 2.0, h),
                s.z,
            ),
        };
        let mut p = 0.0;
        for j in rows {
            let (lo, hi) = match self.param {
                Parametrization::LatLong => {
                    (PI * j as f64 / h as f64, PI * (j + 1) as f64 / h as f64)
                }
                _ => (
                    2.0 * j as f64 / h as f64 - 1.0,
                    2.0 * (j + 1) as f64 / h as f64 - 1.0,
                ),
            };
            let fv = overlap([lo, hi], query) / (hi - lo);
            if fv == 0.0 {
                continue;
            }
            for i in cols.clone() {
                let (a, b) = (TAU * i as f64 / w as f64, TAU * (i + 1) as f64 / w as f64);
                let fu = overlap([a, b], s.phi) / (b - a);
                p += self.dist.texel_probability(i, j) * fu * fv;
            }
        }
        Some(p)
    }

    fn distribution(&self) -> Option<&PiecewiseConstant2D> {
        Some(&self.dist)
    }
}

/// Indices of the cells of [0, 1) cut in n that `[a, b]` may touch (one cell of margin).
fn index_range(a: f64, b: f64, n: usize) -> std::ops::Range<usize> {
    let lo = ((a * n as f64).floor() as isize - 1).max(0) as usize;
    let hi = ((b * n as f64).ceil() as isize + 1).clamp(0, n as isize) as usize;
    lo.min(hi)..hi
}

/// Uniform directions through the equal-area cylindrical map: the baseline that ignores the
/// map (pdf `1 / (4 pi)`).
struct UniformSphereSampler {
    info: EnvSamplerInfo,
}

impl EnvSampler for UniformSphereSampler {
    fn info(&self) -> &EnvSamplerInfo {
        &self.info
    }
    #[inline]
    fn sample_with_pdf(&self, rng: &mut HatRng) -> (Vec3<f64>, f64) {
        let (u, v) = (uniform_f64(rng), uniform_f64(rng));
        (EqualAreaCylindrical::forward(u, v), INV_4PI)
    }
    fn sample_with_pdf_f32(&self, rng: &mut HatRng) -> (Vec3<f32>, f32) {
        let (u, v) = (crate::rng::uniform_f32(rng), crate::rng::uniform_f32(rng));
        (EqualAreaCylindrical::forward(u, v), INV_4PI as f32)
    }
    fn direction_pdf(&self, _omega: Vec3<f64>) -> f64 {
        INV_4PI
    }
    fn probability_of_zone_sector(&self, s: &ZoneSector) -> Option<f64> {
        Some(s.solid_angle() * INV_4PI)
    }
    fn distribution(&self) -> Option<&PiecewiseConstant2D> {
        None
    }
}
