//! Precision sweep: every map and sampler in f32 and f64, fed chosen and random inputs,
//! measured against the f64 evaluation of the same formula on the same inputs (CLAIMS.md,
//! precision notes).
//!
//! - Chosen inputs: each coordinate from {0, the smallest subnormal, the smallest normal,
//!   2^-24 (f32) or 2^-53 (f64) (the smallest positive uniform [`crate::rng`] makes), 1/4,
//!   1/2 - ulp, 1/2, 1/2 + ulp, 3/4, 1 - 2 ulp, 1 - ulp}, every combination: the seam
//!   (u -> 0, u -> 1) and the poles (v -> 0, v -> 1) of the cylindrical maps, the centre and
//!   corners (poles) and diamond edges (equator) of the octahedral map. Fed through each
//!   map's forward and through each sampler's warp form (`Sampler::warp_*`).
//! - Chosen directions for the maps' inverses: the axes with signed zeros, the seam
//!   approached from below (`y = -tiny`), directions within a subnormal, 1e-30 or an ulp of
//!   the poles, and the diagonals.
//! - Random inputs: uniforms from [`crate::rng`] (f32 ones widened exactly for the f64
//!   reference), so the reference sees exactly the inputs the f32 form saw.
//!
//! Measured: non-finite outputs, max `|norm - 1|`, max angle `2 asin(|a - b| / 2)` between the
//! f32 output and its f64 reference, max round-trip angle (forward, inverse, forward) of each
//! map, and inverse outputs outside [0, 1)^2. For the two cone samplers at
//! `theta_max` in {1, 1e-2, 1e-4, 1e-6, 1e-8}: distinct polar angles among the outputs and a KS
//! p-value of `w = (1 - cos theta) / (1 - cos theta_max)` against U(0, 1), `1 - cos theta`
//! being `|omega - axis|^2 / 2` computed in f64 from the output.

use crate::error::HatboxError;
use crate::geometry::{angle_between, normalize, to_f64, Vec3};
use crate::maps::{self, SphereMap};
use crate::real::{Precision, Real};
use crate::rng::{chunk_rng, stream_id, uniform_f32, uniform_f64, HatRng};
use crate::samplers::{self, Param, Sampler, SamplerFacts, SweepRole};
use rayon::prelude::*;
use serde::Serialize;

mod cone;
mod inputs;
mod lobe;
mod measure;
mod parallel_rows;

use cone::cone_row;
pub use cone::ConeRow;
use inputs::{grid_step, special_directions, special_tuples, widen_into};
pub use lobe::{lobe_entries, sweep_values, LobeRow};
pub use measure::{AngleStats, VectorStats};
use parallel_rows::{rows_holding_outputs, RowProgress};

/// What to sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct PrecisionConfig {
    /// The seed of the random inputs.
    pub seed: u64,
    /// Random inputs per map or sampler and float type.
    pub random_inputs: usize,
    /// Outputs per row of the cone table.
    pub cone_samples: usize,
    /// The cone half-angles of the cone table, radians.
    pub cone_theta_maxes: Vec<f64>,
    /// The `theta_max` given, in the map and sampler sweep, to samplers that need one; wide
    /// enough that f32 can represent the cap (the cone table covers the narrow ones).
    pub sweep_theta_max: f64,
}

impl Default for PrecisionConfig {
    fn default() -> Self {
        PrecisionConfig {
            seed: 1,
            random_inputs: 100_000,
            cone_samples: 100_000,
            cone_theta_maxes: vec![1.0, 1e-2, 1e-4, 1e-6, 1e-8],
            sweep_theta_max: 0.5,
        }
    }
}

/// The bounds a correct map or sampler must hold, with how they were chosen.
#[derive(Clone, Debug, Serialize)]
pub struct Tolerances {
    /// Max `|norm - 1|` in f32.
    pub norm_f32: f64,
    /// Max `|norm - 1|` in f64.
    pub norm_f64: f64,
    /// An angle error (f32 output against its f64 reference, or a map's round trip) may reach
    /// `angle_ulps * u + grid_steps * g`, with `u` the unit round-off of the type and `g` the
    /// input-grid step at that input (see `rationale`).
    pub angle_ulps: f64,
    /// The `grid_steps` of that bound: how many input-grid steps of angle it allows.
    pub grid_steps: f64,
    /// A cone row needs more distinct polar angles than this, or than half its samples when
    /// it has fewer than twice as many (a short sweep cannot show 1000 distinct values) ...
    pub cone_min_distinct: usize,
    /// ... and a KS p-value above this.
    pub cone_min_ks_p: f64,
    /// Why the bounds are what they are, in words (the report shows it).
    pub rationale: &'static str,
}

impl Tolerances {
    /// The distinct polar angles a cone row of `samples` outputs must exceed.
    pub fn cone_min_distinct_of(&self, samples: usize) -> usize {
        self.cone_min_distinct.min(samples / 2)
    }
}

/// Unit round-off of f32 and f64.
const U32: f64 = f32::EPSILON as f64 / 2.0;
const U64: f64 = f64::EPSILON / 2.0;

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances {
            norm_f32: 8.0 * U32,
            norm_f64: 8.0 * U64,
            angle_ulps: 32.0,
            grid_steps: 2.0,
            cone_min_distinct: 1000,
            cone_min_ks_p: 1e-3,
            rationale: "u = unit round-off (2^-24 in f32, 2^-53 in f64). |norm - 1| <= 8u: each \
                component of a direction made by a few correctly rounded operations and a libm \
                sin/cos (<= 1 ulp) carries a relative error of a few u. Angle errors <= 32u + 2g: \
                a few ulps of an angle argument up to 2 pi (2 pi u = 6.3u per ulp) plus the \
                component errors, and g = the largest angle the f64 formula moves when one input \
                moves by one step of the uniform grid (2^-24 in f32, 2^-53 in f64: crate::rng makes \
                multiples of it). Inputs that close are indistinguishable to the sampler, so an \
                error within a grid step or two loses nothing the inputs carried; where a formula \
                is steep (the cylindrical map at its north pole, where g = 2 sqrt(u)) g dominates. \
                Cone rows: more than min(1000, n / 2) distinct polar angles among the n outputs \
                (a collapsed cone has a handful) and KS p > 1e-3.",
        }
    }
}

/// One map in one float type.
#[derive(Clone, Debug, Serialize)]
pub struct MapRow {
    /// The map's registry name.
    pub map: String,
    /// The float type of the row.
    pub precision: Precision,
    /// Forward over chosen and random (u, v); angle against the f64 forward (f32 rows).
    pub forward: VectorStats,
    /// Inverse outputs not in [0, 1)^2 or not finite, over all round trips.
    pub inverse_outside: usize,
    /// Angle of forward(inverse(omega)) from omega, over the forward outputs and the chosen
    /// directions, all in the row's type; the grid step is taken at inverse(omega).
    pub round_trip: AngleStats,
    /// Within every bound.
    pub passed: bool,
    /// Each bound broken, in words.
    pub failures: Vec<String>,
}

/// One sampler in one float type.
#[derive(Clone, Debug, Serialize)]
pub struct SamplerRow {
    /// The sampler's catalog name.
    pub sampler: String,
    /// The float type of the row.
    pub precision: Precision,
    /// A known defect.
    pub defect: bool,
    /// Held to the bounds: not a defect, and its catalog facts say
    /// [`SweepRole::Gated`] (a sampler known to lose its
    /// digits in f32, the naive cone, is measured and shown instead).
    pub gated: bool,
    /// The `theta_max` it was built with, when it takes one.
    pub theta_max: Option<f64>,
    /// Chosen inputs through the warp form; `None` when the sampler has none (its randomness
    /// comes from rand_distr).
    pub special: Option<VectorStats>,
    /// Random inputs through the sampler.
    pub random: VectorStats,
    /// Why there is no f32-vs-f64 angle, when there is none.
    pub reference_note: Option<&'static str>,
    /// Within every bound (whether or not gated).
    pub passed: bool,
    /// Each bound broken, in words.
    pub failures: Vec<String>,
}

/// Where the naive cone collapses, per float type.
#[derive(Clone, Debug, Serialize)]
pub struct Collapse {
    /// A sampler whose facts say it collapses in f32 ([`SweepRole::Shown`]).
    pub sampler: String,
    /// The float type.
    pub precision: Precision,
    /// The largest swept theta_max at which it breaks the cone bound.
    pub largest_failing_theta_max: Option<f64>,
    /// The smallest swept theta_max at which it still holds.
    pub smallest_passing_theta_max: Option<f64>,
}

/// The whole sweep: the settings it ran with, the tolerances, and one row a map, sampler,
/// cone and lobe in each float type.
#[derive(Clone, Debug, Serialize)]
pub struct PrecisionReport {
    /// The seed of the random inputs.
    pub seed: u64,
    /// Random inputs per map or sampler and float type.
    pub random_inputs: usize,
    /// Outputs per row of the cone table.
    pub cone_samples: usize,
    /// The `theta_max` of the samplers that need one in the sweep.
    pub sweep_theta_max: f64,
    /// How floats in [0, 1) are made.
    pub uniforms: &'static str,
    /// The bounds the rows are held to.
    pub tolerances: Tolerances,
    /// Every map in each float type.
    pub maps: Vec<MapRow>,
    /// Every catalog sampler in each float type.
    pub samplers: Vec<SamplerRow>,
    /// The cone table: each cone sampler at each swept half-angle.
    pub cones: Vec<ConeRow>,
    /// Where each collapsing cone sampler collapses.
    pub cone_naive_collapse: Vec<Collapse>,
    /// Every lobe sampler at its family's extreme parameters ([`lobe::sweep_values`]).
    pub lobes: Vec<LobeRow>,
    /// Every gated row held its bounds.
    pub passed: bool,
    /// Each bound a gated row broke, in words.
    pub failures: Vec<String>,
}

/// The most random inputs, and cone samples, a sweep takes per row. Random inputs are
/// streamed; a cone or lobe row holds its outputs in memory (sorted for the KS test), 16
/// bytes apiece, and such rows run in parallel only as far as 512 MiB of outputs allows.
pub const MAX_SWEEP_INPUTS: usize = 10_000_000;

/// Runs the sweep. An error only for a configuration that cannot be swept.
pub fn precision_sweep(config: &PrecisionConfig) -> Result<PrecisionReport, HatboxError> {
    precision_sweep_reporting(config, &|_, _| {})
}

/// [`precision_sweep`], calling `progress(rows done, rows in all)` as each row ends (from
/// any thread).
pub fn precision_sweep_reporting(
    config: &PrecisionConfig,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<PrecisionReport, HatboxError> {
    if !(2..=MAX_SWEEP_INPUTS).contains(&config.cone_samples) {
        return Err(HatboxError::Invalid(format!(
            "precision sweep: cone samples must be from 2 to {MAX_SWEEP_INPUTS} (got {})",
            config.cone_samples
        )));
    }
    if config.random_inputs > MAX_SWEEP_INPUTS {
        return Err(HatboxError::Invalid(format!(
            "precision sweep: random inputs must be at most {MAX_SWEEP_INPUTS} (got {})",
            config.random_inputs
        )));
    }
    let tol = Tolerances::default();
    let mut failures = Vec::new();
    let maps = maps::catalog();
    let mut built = Vec::new();
    for entry in samplers::catalog() {
        // At its listing parameters, a needed theta_max at the sweep's.
        let mut params = entry.listing_params();
        if entry.needs() == Some(Param::ThetaMax) {
            params.theta_max = Some(config.sweep_theta_max);
        }
        let s = (entry.build)(&params)?;
        built.push((entry, params.theta_max, s));
    }
    let catalog = samplers::catalog();
    let cone_jobs: Vec<_> = catalog
        .iter()
        .filter(|e| e.facts.cone_table)
        .flat_map(|entry| {
            Precision::BOTH.into_iter().flat_map(move |prec| {
                config
                    .cone_theta_maxes
                    .iter()
                    .map(move |&t| (entry, prec, t))
            })
        })
        .collect();
    let lobe_entries = lobe_entries();
    let lobe_jobs = lobe::lobe_jobs(&lobe_entries);
    let rows = RowProgress::new(
        2 * maps.len() + 2 * built.len() + cone_jobs.len() + lobe_jobs.len(),
        progress,
    );
    // Each row draws its own stream (named by its id), so the rows run in parallel (a map's
    // or a sampler's two float types one after the other, in one task) and come out in
    // catalog order, with the same values for any thread count.
    let map_rows: Vec<MapRow> = maps
        .par_iter()
        .flat_map_iter(|map| {
            [
                rows.row_done(map_row::<f32>(map.as_ref(), config, &tol)),
                rows.row_done(map_row::<f64>(map.as_ref(), config, &tol)),
            ]
        })
        .collect();
    let sampler_rows: Vec<SamplerRow> = built
        .par_iter()
        .flat_map_iter(|(entry, theta_max, s)| {
            [
                rows.row_done(sampler_row::<f32>(
                    s.as_ref(),
                    &entry.facts,
                    *theta_max,
                    config,
                    &tol,
                )),
                rows.row_done(sampler_row::<f64>(
                    s.as_ref(),
                    &entry.facts,
                    *theta_max,
                    config,
                    &tol,
                )),
            ]
        })
        .collect();
    let cones = rows_holding_outputs(&cone_jobs, config.cone_samples, |&(entry, prec, t)| {
        cone_row(entry.name, &entry.facts, prec, t, config, &tol).map(|r| rows.row_done(r))
    })?;
    for r in &map_rows {
        failures.extend(
            r.failures
                .iter()
                .map(|f| format!("map {} {}: {f}", r.map, r.precision.name())),
        );
    }
    for r in sampler_rows.iter().filter(|r| r.gated) {
        failures.extend(
            r.failures
                .iter()
                .map(|f| format!("sampler {} {}: {f}", r.sampler, r.precision.name())),
        );
    }
    for r in cones.iter().filter(|r| r.gated && !r.meets_bound) {
        failures.push(format!(
            "cone {} {} theta_max {:e}: {} distinct polar angles, KS p {}",
            r.sampler,
            r.precision.name(),
            r.theta_max,
            r.distinct_polar_angles,
            r.ks_p
        ));
    }
    let cone_naive_collapse = cone::collapses(&cones, config, &mut failures);
    let (lobes, lobe_failures) = lobe::lobe_table(&lobe_jobs, config, &tol, &rows)?;
    failures.extend(lobe_failures);
    Ok(PrecisionReport {
        seed: config.seed,
        random_inputs: config.random_inputs,
        cone_samples: config.cone_samples,
        sweep_theta_max: config.sweep_theta_max,
        uniforms: "f64: top 53 bits of a 64-bit xoshiro256++ output times 2^-53; f32: top 24 bits of a 32-bit word times 2^-24. The largest is 1 - 2^-53 (1 - 2^-24): 1.0 never comes out (crate::rng, tested).",
        tolerances: tol,
        maps: map_rows,
        samplers: sampler_rows,
        cones,
        cone_naive_collapse,
        lobes,
        passed: failures.is_empty(),
        failures,
    })
}

/// The float type a row runs in: its uniforms, chosen values, and the dispatch to the
/// f32 or f64 form of a map or sampler.
trait SweepFloat: Real {
    const PRECISION: Precision;
    fn uniform(rng: &mut HatRng) -> Self;
    fn forward(m: &dyn SphereMap, u: Self, v: Self) -> Vec3<Self>;
    fn inverse(m: &dyn SphereMap, w: Vec3<Self>) -> [Self; 2];
    fn warp(s: &dyn Sampler, u: &[Self]) -> Option<Vec3<Self>>;
    fn sample(s: &dyn Sampler, rng: &mut HatRng) -> Vec3<Self>;
    fn tol_norm(t: &Tolerances) -> f64;
    /// Unit round-off of the type.
    const UNIT: f64;
    /// Step of the grid [`crate::rng`] makes uniforms on.
    const GRID: f64;
    /// Whether rows in this type are compared with an f64 reference.
    const HAS_REFERENCE: bool;
}

impl SweepFloat for f32 {
    const PRECISION: Precision = Precision::F32;
    const HAS_REFERENCE: bool = true;
    fn uniform(rng: &mut HatRng) -> f32 {
        uniform_f32(rng)
    }
    fn forward(m: &dyn SphereMap, u: f32, v: f32) -> Vec3<f32> {
        m.forward_f32(u, v)
    }
    fn inverse(m: &dyn SphereMap, w: Vec3<f32>) -> [f32; 2] {
        m.inverse_f32(w)
    }
    fn warp(s: &dyn Sampler, u: &[f32]) -> Option<Vec3<f32>> {
        s.warp_f32(u)
    }
    fn sample(s: &dyn Sampler, rng: &mut HatRng) -> Vec3<f32> {
        s.sample_f32(rng)
    }
    fn tol_norm(t: &Tolerances) -> f64 {
        t.norm_f32
    }
    const UNIT: f64 = U32;
    const GRID: f64 = U32;
}

impl SweepFloat for f64 {
    const PRECISION: Precision = Precision::F64;
    const HAS_REFERENCE: bool = false;
    fn uniform(rng: &mut HatRng) -> f64 {
        uniform_f64(rng)
    }
    fn forward(m: &dyn SphereMap, u: f64, v: f64) -> Vec3<f64> {
        m.forward_f64(u, v)
    }
    fn inverse(m: &dyn SphereMap, w: Vec3<f64>) -> [f64; 2] {
        m.inverse_f64(w)
    }
    fn warp(s: &dyn Sampler, u: &[f64]) -> Option<Vec3<f64>> {
        s.warp_f64(u)
    }
    fn sample(s: &dyn Sampler, rng: &mut HatRng) -> Vec3<f64> {
        s.sample_f64(rng)
    }
    fn tol_norm(t: &Tolerances) -> f64 {
        t.norm_f64
    }
    const UNIT: f64 = U64;
    const GRID: f64 = U64;
}

fn map_row<F: SweepFloat>(
    map: &dyn SphereMap,
    config: &PrecisionConfig,
    tol: &Tolerances,
) -> MapRow {
    let mut fwd = VectorStats::default();
    let mut outside = 0;
    let mut rt = AngleStats::default();
    let fwd64 = |p: &[f64]| Some(map.forward_f64(p[0], p[1]));
    let mut round_trip = |w: Vec3<F>, input: &[f64], outside: &mut usize| {
        let [u, v] = F::inverse(map, w);
        let inside = |t: F| t >= F::zero() && t < F::one();
        if !(inside(u) && inside(v)) {
            *outside += 1;
            return;
        }
        let back = to_f64(F::forward(map, u, v));
        let a = angle_between(normalize(back), normalize(to_f64(w)));
        let at = [u.as_f64(), v.as_f64()];
        rt.record(input, a, F::UNIT, tol, || grid_step(&fwd64, &at, F::GRID));
    };
    let mut one_input = |u: F, v: F, fwd: &mut VectorStats, outside: &mut usize| {
        let input = [u.as_f64(), v.as_f64()];
        let w = F::forward(map, u, v);
        if fwd.output(&input, to_f64(w)) {
            if F::HAS_REFERENCE {
                let r = map.forward_f64(input[0], input[1]);
                fwd.compare(&input, to_f64(w), r, tol, || {
                    grid_step(&fwd64, &input, F::GRID)
                });
            }
            round_trip(w, &input, outside);
        }
    };
    for t in special_tuples::<F>(2) {
        one_input(t[0], t[1], &mut fwd, &mut outside);
    }
    let id = format!("precision/map/{}/{}", map.name(), F::NAME);
    let mut rng = chunk_rng(config.seed, stream_id(&id), 0);
    for _ in 0..config.random_inputs {
        let u = F::uniform(&mut rng);
        one_input(u, F::uniform(&mut rng), &mut fwd, &mut outside);
    }
    for w in special_directions::<F>() {
        round_trip(w, &to_f64(w), &mut outside);
    }
    let mut failures = Vec::new();
    fwd.failures::<F>(tol, "forward", &mut failures);
    if outside > 0 {
        failures.push(format!("{outside} inverse outputs outside [0,1)^2"));
    }
    rt.failures("round trip", &mut failures);
    MapRow {
        map: map.name().to_string(),
        precision: F::PRECISION,
        forward: fwd,
        inverse_outside: outside,
        round_trip: rt,
        passed: failures.is_empty(),
        failures,
    }
}

fn sampler_row<F: SweepFloat>(
    s: &dyn Sampler,
    facts: &SamplerFacts,
    theta_max: Option<f64>,
    config: &PrecisionConfig,
    tol: &Tolerances,
) -> SamplerRow {
    let info = s.info();
    let k = s.warp_arity();
    let warp64 = |p: &[f64]| s.warp_f64(p);
    // The widened inputs, in one buffer for the row: a small allocation for each of 1e7
    // inputs put about 5% of the sweep's time in malloc and free.
    let mut wide = Vec::with_capacity(k);
    let mut one = |u: &[F], stats: &mut VectorStats| {
        widen_into(u, &mut wide);
        let input = &wide[..];
        match F::warp(s, u) {
            None => {
                stats.inputs += 1;
                stats.rejected += 1;
                if F::HAS_REFERENCE && s.warp_f64(input).is_some() {
                    stats.unpaired += 1;
                }
            }
            Some(w) => {
                let w = to_f64(w);
                if stats.output(input, w) && F::HAS_REFERENCE {
                    match s.warp_f64(input) {
                        Some(r) => {
                            stats.compare(input, w, r, tol, || grid_step(&warp64, input, F::GRID))
                        }
                        None => stats.unpaired += 1,
                    }
                }
            }
        }
    };
    let id = format!("precision/sampler/{}/{}", info.name, F::NAME);
    let mut rng = chunk_rng(config.seed, stream_id(&id), 0);
    let mut random = VectorStats::default();
    let mut reference_note = None;
    let special = if k > 0 {
        let mut special = VectorStats::default();
        for t in special_tuples::<F>(k) {
            one(&t, &mut special);
        }
        let mut u = vec![F::zero(); k];
        for _ in 0..config.random_inputs {
            u.iter_mut().for_each(|x| *x = F::uniform(&mut rng));
            one(&u, &mut random);
        }
        Some(special)
    } else {
        // A sampler without a warp form can still be compared with its f64 form when its
        // f32 form sees the f64 form's random numbers, rounded (SamplerFacts::paired_streams).
        let paired = facts.paired_streams;
        if F::HAS_REFERENCE && !paired {
            reference_note = Some(
                "no warp form, and its f32 form draws other random numbers than its f64 form: no f64 reference",
            );
        }
        for _ in 0..config.random_inputs {
            let mut r64 = rng.clone();
            let w = to_f64(F::sample(s, &mut rng));
            let reference = s.sample_f64(&mut r64);
            if random.output(&[], w) && F::HAS_REFERENCE && paired {
                if r64 == rng {
                    random.compare(&[], w, reference, tol, || 0.0);
                } else {
                    random.unpaired += 1;
                }
            }
        }
        None
    };
    let mut failures = Vec::new();
    if let Some(sp) = &special {
        sp.failures::<F>(tol, "chosen inputs", &mut failures);
    }
    random.failures::<F>(tol, "random inputs", &mut failures);
    let defect = info.defect.is_some();
    SamplerRow {
        sampler: info.name.clone(),
        precision: F::PRECISION,
        defect,
        gated: !defect && facts.sweep == SweepRole::Gated,
        theta_max,
        special,
        random,
        reference_note,
        passed: failures.is_empty(),
        failures,
    }
}

#[cfg(test)]
mod tests;
