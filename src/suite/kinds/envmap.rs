//! The `envmap` check kind: environment-map importance sampling of one scene, in one
//! parametrization or in all three ([`crate::envmap`]; CLAIMS.md C7).
//!
//! A unit's subject is `scene@map` (or `scene` alone: every parametrization in one unit). Its
//! samplers: with `expect = "accept"` the correct sampler of each parametrization
//! (`envmap:equal-area-cylindrical`, `envmap:lat-long-sin`, `envmap:equal-area-octahedral`);
//! with `expect = "reject"` the known defect `mutant:envmap-lat-long-no-sin` (lat-long only).
//! Each map is the scene's texel averages at the check's `size` (default 256 x 128), its
//! table drawn by the check's `method`; the octahedral map is the square of about the same
//! texel count when `size` is not square (181 x 181 by default, 1 x 1 for 2 x 1). Rows are `<test>@<sampler>` (sampler without its
//! `envmap:` or `mutant:envmap-` prefix), and every row names its `sampler`, `scene`,
//! `parametrization`, `map_size` and `method` in its metrics:
//!
//! - `pdf`: the pdf returned with each of min(samples, 2^20) samples against the pdf evaluated
//!   at its direction; max relative difference held to [`PDF_BOUND`] = 1e-12, no sample with a
//!   pdf that is not finite and positive;
//! - `pdf-integral`: the pdf integrated on the sampler's own grid (2 x 2 midpoints a texel,
//!   weighted by the analytic area element: exactly `sum p_ij = 1` for a correct pdf), held to
//!   the round-off bound of that sum, `(terms + 8) eps`; the integral on an independent
//!   720 x 360 (phi, z) grid is reported beside it;
//! - `zero-variance`: `L / pdf` for the map looked up by the texels that built the table, over
//!   min(samples, 2^20) samples: for the equal-area samplers every value is the map's power,
//!   spread `(max - min) / power` held to [`ZERO_VARIANCE_BOUND`] = 1e-12; for the lat-long
//!   samplers (uniform in theta inside a texel) the spread is reported, `gate = false`;
//! - `chi2`: `samples` directions against the correct sampler's density on an independent
//!   partition ([`chi2`]): a p-value row, held to the run's Holm gate, with its residuals
//!   and counts per cell as a picture (the report's Hammer map and interactive sphere);
//! - `lit-texel`: for the single-lit-texel scenes, min(samples, 2^20) samples must all land in
//!   the lit texel (bound 0 outside); skipped for other scenes;
//! - `efficiency`: RMSE against time for the total power and irradiance at four normals
//!   ([`efficiency`], with a log-log picture of each), every sampler of the unit interleaved, plus the uniform-sphere baseline
//!   when the unit covers all three parametrizations; `samples` is the budget of each
//!   (sampler, integral) pair; informational (`gate = false`); claim C7 reads the same
//!   figures typed ([`crate::suite::evidence`]), not the rows' metrics;
//! - `ops`: the warp's operations, uniforms, table bytes, build time, and ns per
//!   `sample_with_pdf` alone (median of 9 batches of 2^16); informational.
//!
//! The envmap checks run in f64; an f32 unit gives skipped rows.
//!
//! A scene named `file:PATH` is an image file (`.exr`, `.hdr`, `.png`; PATH as given, from
//! the current directory) read in the unit's map, which it must name (`file:sky.exr@lat-long`),
//! at the file's own size (the check's `size` does not apply). It has no closed-form
//! integrals, so its `efficiency` rows are skipped (not applicable), and no lit texel.

mod chi2;
mod efficiency;
mod unit_rows;

use unit_rows::UnitRun;

use crate::envmap::catalog::scene_by_name;
use crate::envmap::efficiency::SunPositionStudy;
use crate::envmap::resample::default_size;
use crate::envmap::{
    build_sampler, EnvMap, EnvSampler, EnvSamplerKind, Parametrization, SamplingMethod, Scene,
};
use crate::error::HatboxError;
use crate::real::Precision;
use crate::results::{CheckResult, Expect, Outcome};
use crate::rng::splitmix64;
use crate::suite::plan::PlannedUnit;
use crate::suite::run::{CheckKind, RunContext, UnitOutput};
use crate::suite::test_spec::TestSpec;
use serde_json::json;
use std::sync::Arc;
use std::time::Instant;

/// Largest relative difference between a returned and an evaluated pdf.
pub const PDF_BOUND: f64 = 1e-12;
/// Largest relative spread of `L / pdf` for the equal-area samplers.
pub const ZERO_VARIANCE_BOUND: f64 = 1e-12;
/// Samples of the pdf, zero-variance and lit-texel tests, at most.
const CHECK_SAMPLES: u64 = 1 << 20;
/// Texels of the default maps.
const DEFAULT_TEXELS: usize = 1 << 15;

/// The envmap kind.
pub struct EnvmapKind;

/// The correct sampler of a parametrization.
fn correct_sampler(p: Parametrization) -> EnvSamplerKind {
    match p {
        Parametrization::LatLong => EnvSamplerKind::LatLongSin,
        Parametrization::EqualAreaCylindrical => EnvSamplerKind::EqualAreaCylindrical,
        Parametrization::EqualAreaOctahedral => EnvSamplerKind::EqualAreaOctahedral,
    }
}

/// The sampler's name without its `envmap:` or `mutant:envmap-` prefix, for row names.
pub fn short_name(k: EnvSamplerKind) -> &'static str {
    let n = k.name();
    n.strip_prefix("mutant:envmap-")
        .or_else(|| n.strip_prefix("envmap:"))
        .unwrap_or(n)
}

/// The samplers a unit runs (see the module doc).
pub(crate) fn samplers_of(unit: &PlannedUnit) -> Result<Vec<EnvSamplerKind>, HatboxError> {
    let scene = unit.subject.scene().unwrap_or_default();
    if scene.starts_with(FILE_SCENE) && unit.subject.map().is_none() {
        return Err(HatboxError::Invalid(format!(
            "unit {}: the file scene {scene} needs the map it is in (maps = [\"lat-long\"] or another)",
            unit.id
        )));
    }
    let param = unit.subject.map().map(Parametrization::parse).transpose()?;
    Ok(match (unit.expect, param) {
        (Expect::Accept, Some(p)) => vec![correct_sampler(p)],
        (Expect::Accept, None) => Parametrization::ALL
            .iter()
            .map(|&p| correct_sampler(p))
            .collect(),
        (Expect::Reject, None | Some(Parametrization::LatLong)) => {
            vec![EnvSamplerKind::LatLongNoSin]
        }
        (Expect::Reject, Some(p)) => {
            return Err(HatboxError::Invalid(format!(
                "unit {}: no known envmap defect in {}; the known defect, mutant:envmap-lat-long-no-sin, samples lat-long maps",
                unit.id,
                p.name()
            )))
        }
    })
}

/// The map size of `p` for this unit: the check's `size` for the cylindrical maps, and for
/// the octahedral map too when it is square, else the square of (nearly) the same texel count.
fn size_of(unit: &PlannedUnit, p: Parametrization) -> (usize, usize) {
    match unit.envmap.size {
        None => default_size(DEFAULT_TEXELS, 1, p),
        Some((w, h)) if p == Parametrization::EqualAreaOctahedral && w != h => {
            default_size(w, h, p)
        }
        Some(s) => s,
    }
}

/// One sampler of a unit with what it was built from.
struct Built {
    kind: EnvSamplerKind,
    /// `None` for a `file:` scene.
    scene: Option<Scene>,
    map: Arc<EnvMap>,
    sampler: Arc<Box<dyn EnvSampler>>,
    build_seconds: f64,
}

/// The map of `scene` in `p` at `size`, and `kind`'s sampler of it, shared through the run's
/// cache (a map or table is built once per run; `build_seconds` is the table's first build).
fn build(
    ctx: &RunContext,
    kind: EnvSamplerKind,
    scene: &Scene,
    p: Parametrization,
    (w, h): (usize, usize),
    method: SamplingMethod,
) -> Result<Built, HatboxError> {
    let map_key = format!("envmap-map:{scene:?}:{}:{w}x{h}", p.name());
    let map: Arc<EnvMap> = ctx.cached(&map_key, || scene.to_map(p, w, h))?;
    let timed: Arc<(Arc<Box<dyn EnvSampler>>, f64)> = ctx.cached(
        &format!("envmap-sampler:{}:{}:{map_key}", kind.name(), method.name()),
        || {
            let t0 = Instant::now();
            let s = build_sampler(kind, &map, method)?;
            Ok((Arc::new(s), t0.elapsed().as_secs_f64()))
        },
    )?;
    Ok(Built {
        kind,
        scene: Some(scene.clone()),
        map,
        sampler: timed.0.clone(),
        build_seconds: timed.1,
    })
}

/// The prefix of a scene that is an image file.
pub const FILE_SCENE: &str = "file:";

/// The scene names a suite may give: the catalog's, and each `file:PATH` of `given` whose
/// PATH is a file; `Err((i, message))` for the i-th name of `given` when it names no file.
pub(crate) fn valid_scene_names(given: &[&str]) -> Result<Vec<String>, (usize, String)> {
    let mut valid: Vec<String> = crate::envmap::catalog::SCENES
        .iter()
        .map(|s| s.0.to_string())
        .collect();
    for (i, name) in given.iter().enumerate() {
        if let Some(path) = name.strip_prefix(FILE_SCENE) {
            if !std::path::Path::new(path).is_file() {
                return Err((i, format!("scene image '{path}' is not a file")));
            }
            valid.push(name.to_string());
        }
    }
    Ok(valid)
}

/// `kind`'s sampler of the image `path` read as a map in `p`, shared through the run's cache.
fn build_from_file(
    ctx: &RunContext,
    kind: EnvSamplerKind,
    path: &str,
    p: Parametrization,
    method: SamplingMethod,
) -> Result<Built, HatboxError> {
    let map_key = format!("envmap-file:{path}:{}", p.name());
    let map: Arc<EnvMap> = ctx.cached(&map_key, || {
        crate::envmap::io::load(std::path::Path::new(path), Some(p))
    })?;
    let timed: Arc<(Arc<Box<dyn EnvSampler>>, f64)> = ctx.cached(
        &format!("envmap-sampler:{}:{}:{map_key}", kind.name(), method.name()),
        || {
            let t0 = Instant::now();
            let s = build_sampler(kind, &map, method)
                .map_err(|e| HatboxError::input(path, "texels", e.to_string()))?;
            Ok((Arc::new(s), t0.elapsed().as_secs_f64()))
        },
    )?;
    Ok(Built {
        kind,
        scene: None,
        map,
        sampler: timed.0.clone(),
        build_seconds: timed.1,
    })
}

/// A row for `test` of `b`, with the metrics every envmap row carries.
fn new_row(unit: &PlannedUnit, test: &str, b: &Built, scene_name: &str) -> CheckResult {
    let mut r = unit.result(&format!("{test}@{}", short_name(b.kind)));
    let m = &mut r.metrics;
    m.insert("sampler".into(), json!(b.kind.name()));
    m.insert("scene".into(), json!(scene_name));
    m.insert(
        "parametrization".into(),
        json!(b.map.parametrization().name()),
    );
    m.insert(
        "map_size".into(),
        json!(format!("{}x{}", b.map.width(), b.map.height())),
    );
    m.insert("method".into(), json!(unit.envmap.method.name()));
    r
}

/// Sets a bounded figure's outcome and threshold.
fn bound(row: &mut CheckResult, ok: bool, threshold: f64) {
    row.threshold = Some(threshold);
    row.outcome = if ok { Outcome::Accept } else { Outcome::Reject };
}

fn informational(row: &mut CheckResult) {
    row.set_informational();
}

impl CheckKind for EnvmapKind {
    fn kind(&self) -> &'static str {
        "envmap"
    }

    fn run(&self, unit: &PlannedUnit, ctx: &RunContext) -> Result<UnitOutput, HatboxError> {
        let scene_name = unit
            .subject
            .scene()
            .ok_or_else(|| HatboxError::Invalid(format!("unit {}: no scene", unit.id)))?;
        if unit.precision == Precision::F32 {
            return Ok(vec![
                unit.skipped("the envmap checks run in f64 (list precision = [\"f64\"])")
            ]
            .into());
        }
        let kinds = samplers_of(unit)?;
        let seed = splitmix64(ctx.seed() ^ unit.stream);
        let mut built = Vec::with_capacity(kinds.len());
        let file = scene_name.strip_prefix(FILE_SCENE);
        for &k in &kinds {
            let p = k.parametrization().unwrap_or(Parametrization::LatLong);
            if let Some(path) = file {
                built.push(build_from_file(ctx, k, path, p, unit.envmap.method)?);
                continue;
            }
            let size = size_of(unit, p);
            let scene = scene_by_name(scene_name, p, size.0, size.1)?;
            built.push(build(ctx, k, &scene, p, size, unit.envmap.method)?);
        }
        let u = UnitRun {
            unit,
            ctx,
            scene_name,
            seed,
            samplers: built.len(),
        };
        let mut rows = Vec::new();
        let mut artifacts = Vec::new();
        let mut figures = Vec::new();
        for (si, b) in built.iter().enumerate() {
            for t in &unit.tests {
                let TestSpec::Named(test) = t else { continue };
                let t0 = Instant::now();
                let Some(mut row) = u.test_row(test, si, b, &mut artifacts)? else {
                    continue;
                };
                if row.seconds == 0.0 {
                    row.seconds = t0.elapsed().as_secs_f64();
                }
                rows.push(row);
            }
        }
        if file.is_some() && unit.tests.contains(&TestSpec::Named("efficiency")) {
            let mut row = new_row(unit, "efficiency", &built[0], scene_name);
            row.skip("an image file has no closed-form integrals to measure the error against");
            row.set_informational();
            rows.push(row);
        } else if unit.tests.contains(&TestSpec::Named("efficiency")) {
            let ((eff_rows, typed), pictures) =
                self.efficiency(unit, ctx, scene_name, &kinds, seed)?;
            rows.extend(eff_rows);
            figures.extend(typed);
            artifacts.extend(pictures);
        }
        Ok(UnitOutput {
            results: rows,
            artifacts,
            figures,
        })
    }
}

impl EnvmapKind {
    /// The efficiency rows: every sampler of the unit (and the uniform baseline when the unit
    /// covers all three parametrizations) on one scene function. A lit-texel scene is the
    /// lit texel of the lat-long grid then, resampled into the other parametrizations.
    fn efficiency(
        &self,
        unit: &PlannedUnit,
        ctx: &RunContext,
        scene_name: &str,
        kinds: &[EnvSamplerKind],
        seed: u64,
    ) -> Result<(efficiency::Measured, Vec<crate::suite::Artifact>), HatboxError> {
        let mut kinds = kinds.to_vec();
        if unit.subject.map().is_none() && unit.expect == Expect::Accept {
            kinds.push(EnvSamplerKind::UniformSphere);
        }
        let common = if kinds.len() > 1 {
            let (w, h) = size_of(unit, Parametrization::LatLong);
            Some(scene_by_name(scene_name, Parametrization::LatLong, w, h)?)
        } else {
            None
        };
        let mut built = Vec::new();
        for &k in &kinds {
            let p = k.parametrization().unwrap_or(Parametrization::LatLong);
            let size = size_of(unit, p);
            let scene = match &common {
                Some(s) => s.clone(),
                None => scene_by_name(scene_name, p, size.0, size.1)?,
            };
            built.push(build(ctx, k, &scene, p, size, unit.envmap.method)?);
        }
        let contestants: Vec<efficiency::Contestant<'_>> = built
            .iter()
            .map(|b| efficiency::Contestant {
                short: short_name(b.kind),
                sampler: b.sampler.as_ref().as_ref(),
            })
            .collect();
        let scene = built[0]
            .scene
            .clone()
            .ok_or_else(|| HatboxError::Invalid(format!("unit {}: no scene function", unit.id)))?;
        let new = |test: &str, si: usize| new_row(unit, test, &built[si], scene_name);
        let kinds: Vec<EnvSamplerKind> = built.iter().map(|b| b.kind).collect();
        let map_sizes: Vec<(usize, usize)> = built
            .iter()
            .map(|b| (b.map.width(), b.map.height()))
            .collect();
        let out = efficiency::Rows {
            kinds: &kinds,
            map_sizes: &map_sizes,
            scene_name,
            new_row: &new,
        };
        let ((mut rows, mut typed), figures, mut artifacts) =
            efficiency::measure(&contestants, &scene, unit.samples, seed, unit.stream, &out);
        if matches!(scene, Scene::SunAndSky { .. }) {
            let ns: Vec<f64> = (0..built.len())
                .map(|si| efficiency::median_ns_per_sample(&figures, si))
                .collect();
            // The study's variances by quadrature depend on the texels' pdf alone
            // (`PiecewiseConstant2D::pdf_texel`), which either table method shares, so units
            // that differ only in the method share one study through the run's cache; each
            // takes its efficiency at its own measured time.
            let study_of = |si: usize, ns: f64| -> Result<Option<SunPositionStudy>, HatboxError> {
                let k = built[si].kind;
                let Some(p) = k.parametrization() else {
                    return Ok(None);
                };
                let (w, h) = size_of(unit, p);
                let method = unit.envmap.method;
                let rebuild = |s: &Scene| -> Result<Option<Box<dyn EnvSampler>>, HatboxError> {
                    Ok(Some(build_sampler(k, &s.to_map(p, w, h)?, method)?))
                };
                let t0 = Instant::now();
                let key = format!("envmap-sun-positions:{}:{w}x{h}", k.name());
                let study: Arc<Option<SunPositionStudy>> =
                    ctx.cached(&key, || efficiency::study_sun_positions(&rebuild, ns))?;
                let seconds = t0.elapsed().as_secs_f64();
                Ok(study
                    .as_ref()
                    .as_ref()
                    .map(|st| st.at_ns_per_sample(ns, seconds)))
            };
            let shorts: Vec<&str> = contestants.iter().map(|c| c.short).collect();
            let ((study_rows, study_typed), picture) =
                efficiency::sun_position_rows(&ns, &shorts, &study_of, &out)?;
            rows.extend(study_rows);
            typed.extend(study_typed);
            artifacts.extend(picture);
        }
        ctx.advance(unit.samples / 2);
        Ok(((rows, typed), artifacts))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_names_drop_the_prefixes() {
        assert_eq!(short_name(EnvSamplerKind::LatLongSin), "lat-long-sin");
        assert_eq!(short_name(EnvSamplerKind::LatLongNoSin), "lat-long-no-sin");
        assert_eq!(
            short_name(EnvSamplerKind::EqualAreaOctahedral),
            "equal-area-octahedral"
        );
    }
}
