//! The measurements behind the report's envmap figures, as functions returning data: the
//! build cost of a large map's table, and the efficiency study on a scene.

use super::distribution::SamplingMethod;
use super::efficiency::{error_vs_time, ErrorVsTime, Integrand};
use super::map::{EnvMap, Texels};
use super::parametrization::Parametrization;
use super::samplers::{build_sampler, EnvSamplerKind};
use super::scenes::{Integral, Scene};
use crate::error::HatboxError;
use std::time::Instant;

/// What building a sampler's table cost.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct BuildFigures {
    /// The sampler's name.
    pub sampler: &'static str,
    /// How its table is searched.
    pub method: SamplingMethod,
    /// The map's width, texels.
    pub width: usize,
    /// The map's height, texels.
    pub height: usize,
    /// Validation plus table build, wall time.
    pub seconds: f64,
    /// Bytes of the map's texels.
    pub map_bytes: usize,
    /// Bytes of the weights and tables.
    pub table_bytes: usize,
    /// The process's peak resident set since `reset_peak_rss` (Linux `VmHWM`), if known.
    pub peak_rss_bytes: Option<u64>,
}

/// Resets the kernel's peak-RSS mark (Linux: writing 5 to `/proc/self/clear_refs`); false
/// where that is not possible.
pub(crate) fn reset_peak_rss() -> bool {
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

/// The process's peak resident set (`VmHWM` of `/proc/self/status`), in bytes.
pub fn peak_rss_bytes() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// An f32 RGB map of W x H texels with content over a 1e6 range (a deterministic pattern:
/// the big-map measurements need realistic size and spread, not a particular scene).
pub fn synthetic_rgb_map(
    param: Parametrization,
    w: usize,
    h: usize,
) -> Result<EnvMap, HatboxError> {
    let mut t = Vec::with_capacity(w * h);
    for j in 0..h {
        for i in 0..w {
            let x = crate::rng::splitmix64(((j as u64) << 32) | i as u64);
            let e = (x >> 60) as i32 - 8; // 10^-8 .. 10^7, in steps
            let m = 1.0 + (x & 0xffff) as f32 / 65536.0;
            let base = 10f32.powi(e / 3) * m;
            t.push([base, 0.8 * base, 0.6 * base]);
        }
    }
    EnvMap::new(param, w, h, Texels::RgbF32(t))
}

/// Builds `kind`'s sampler for `map` and reports the cost. The peak RSS includes the map
/// (which the caller made before): it is the whole footprint of a sampled map.
pub fn measure_build(
    kind: EnvSamplerKind,
    map: &EnvMap,
    method: SamplingMethod,
) -> Result<BuildFigures, HatboxError> {
    reset_peak_rss();
    let start = Instant::now();
    let s = build_sampler(kind, map, method)?;
    let seconds = start.elapsed().as_secs_f64();
    let map_bytes = map.width() * map.height() * 4 * map.texels().channels();
    Ok(BuildFigures {
        sampler: kind.name(),
        method,
        width: map.width(),
        height: map.height(),
        seconds,
        map_bytes,
        table_bytes: s.distribution().map_or(0, |d| d.heap_bytes()),
        peak_rss_bytes: peak_rss_bytes(),
    })
}

/// What each sampler integrates in [`efficiency_study`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum StudyIntegrand {
    /// The scene's continuous radiance (the same function, and exact value, for every
    /// sampler; its map only guides the sampling).
    Scene,
    /// The sampler's own map looked up by texel (each parametrization its own piecewise-
    /// constant function; known values: power, and irradiance at +-z and horizontal normals
    /// for the lat-long and cylindrical maps).
    OwnMap,
}

/// The efficiency study: every sampler on each scene at about `texels` texels (W = 2H for
/// the cylindrical maps, a square for the octahedral one), each integral of `integrals` with
/// a known value, `samples` samples an estimate, `repeats` estimates.
#[allow(clippy::too_many_arguments)]
pub fn efficiency_study(
    scenes: &[Scene],
    texels: usize,
    integrals: &[Integral],
    integrand: StudyIntegrand,
    samples: u64,
    repeats: u64,
    method: SamplingMethod,
    seed: u64,
) -> Result<Vec<ErrorVsTime>, HatboxError> {
    let mut out = Vec::new();
    for scene in scenes {
        for kind in EnvSamplerKind::ALL {
            let p = kind.parametrization().unwrap_or(Parametrization::LatLong);
            let (w, h) = super::resample::default_size(texels, 1, p);
            let map = scene.to_map(p, w, h)?;
            let s = build_sampler(kind, &map, method)?;
            let f = match integrand {
                StudyIntegrand::Scene => Integrand::Scene(scene),
                StudyIntegrand::OwnMap => Integrand::Map(&map),
            };
            for &i in integrals {
                if let Some(r) = error_vs_time(s.as_ref(), f, i, samples, repeats, seed) {
                    out.push(r);
                }
            }
        }
    }
    Ok(out)
}

/// One sampler and integral over the scenes of a study.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct EfficiencySummary {
    /// The sampler's name.
    pub sampler: String,
    /// The integral's label.
    pub integral: String,
    /// Scenes the means are over.
    pub scenes: usize,
    /// Geometric mean over scenes of `1 / (MSE seconds)`.
    pub efficiency: f64,
    /// Geometric mean over scenes of `1 / (MSE samples)`.
    pub inverse_variance_per_sample: f64,
    /// Median over scenes of ns per sample.
    pub ns_per_sample: f64,
}

/// Summarizes a study by sampler and integral (geometric means: efficiencies of different
/// scenes differ by orders of magnitude).
pub fn summarize(rows: &[ErrorVsTime]) -> Vec<EfficiencySummary> {
    let mut keys: Vec<(String, String)> = Vec::new();
    for r in rows {
        let k = (r.sampler.clone(), r.integral.clone());
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    keys.into_iter()
        .map(|(sampler, integral)| {
            let sel: Vec<&ErrorVsTime> = rows
                .iter()
                .filter(|r| r.sampler == sampler && r.integral == integral)
                .collect();
            let gm = |f: &dyn Fn(&ErrorVsTime) -> f64| {
                (sel.iter().map(|r| f(r).ln()).sum::<f64>() / sel.len() as f64).exp()
            };
            let mut ns: Vec<f64> = sel.iter().map(|r| r.ns_per_sample).collect();
            ns.sort_by(f64::total_cmp);
            EfficiencySummary {
                efficiency: gm(&|r| r.efficiency),
                inverse_variance_per_sample: gm(&|r| r.inverse_variance_per_sample),
                ns_per_sample: ns[ns.len() / 2],
                scenes: sel.len(),
                sampler,
                integral,
            }
        })
        .collect()
}

/// Sun-and-sky scenes with the sun at `n` directions spread over the upper hemisphere
/// (elevations 5 to 85 degrees, azimuths by the golden angle), so that a comparison does not
/// hang on how one disk happens to fall on one grid's texels.
pub fn sun_positions(n: usize) -> Vec<Scene> {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|k| {
            let el = (5.0 + 80.0 * (k as f64 + 0.5) / n as f64).to_radians();
            let az = (golden * k as f64 + 1.0).rem_euclid(std::f64::consts::TAU);
            let mut s = Scene::sun_and_sky();
            if let Scene::SunAndSky { sun, .. } = &mut s {
                *sun = [el.cos() * az.cos(), el.cos() * az.sin(), el.sin()];
            }
            s
        })
        .collect()
}
