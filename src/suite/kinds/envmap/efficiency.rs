//! The `efficiency` test of the envmap kind: RMSE against wall time of importance-sampled
//! estimates of integrals with known values, every sampler of the unit timed side by side.
//!
//! For each integral `I = int L w dOmega` (w = 1 for the total power, `max(0, n . omega)`
//! for the irradiance at a normal n) and each sampler, R estimates of N samples each,
//! `(1/N) sum L(omega) w(omega) / pdf(omega)` with L the scene's continuous radiance (the same
//! function for every sampler; each sampler's map only guides it). From them: `rmse`, the
//! median wall time of one estimate `seconds`, `efficiency = 1 / (MSE seconds)` (Veach 1997,
//! sec. 2.4.2: inverse variance times cost, independent of N for an unbiased estimator),
//! `ns_per_sample` (sampling, pdf and integrand), and `inverse_variance_per_sample`
//! `= 1 / (MSE N)`. The repeats are interleaved (repeat r of every integral and sampler
//! before repeat r + 1), so a change of the machine's load hits every sampler alike.
//!
//! Beside the repeat-based figures, the variance of one sample by quadrature
//! ([`variance_by_quadrature`]: exact-ish, free of the heavy tails of a sun disk that falls
//! across texels) gives `rel_variance_quadrature` and `efficiency_quadrature`
//! `= 1 / (variance_per_sample seconds_per_sample)`.
//!
//! How a 0.53-degree sun falls on one grid's texels decides much of the variance: at 256 x 128
//! texels the cylindrical map's variance at one sun position ranges from 0.3 to 6 times
//! lat-long's over sun positions. So for a sun-and-sky scene the kind also averages over
//! [`SUN_POSITIONS`] sun positions ([`crate::envmap::figures::sun_positions`]: elevations 5
//! to 85 degrees, azimuths by the golden angle): the rows `efficiency-sun-positions`, with
//! the geometric means over positions and integrals (power, irradiance at +z) of the inverse
//! quadrature variance and of the efficiency at the sampler's measured ns per sample.

use crate::envmap::efficiency::variance_by_quadrature;
use crate::envmap::figures::sun_positions;
use crate::envmap::{EnvSampler, Integral, Scene};
use crate::error::HatboxError;
use crate::figures::{Artifact, LinePlot, Plot, Series};
use crate::geometry::normalize;
use crate::results::CheckResult;
use crate::rng::{chunk_rng, stream_id, HatRng};
use serde_json::json;
use std::time::Instant;

/// Samples of one estimate.
pub const SAMPLES_PER_ESTIMATE: u64 = 1 << 14;
/// Fewest repeats, whatever the budget.
pub const MIN_REPEATS: u64 = 8;
/// Sample counts of the RMSE-against-time curve, and its repeats at each.
pub const CURVE_SAMPLES: [u64; 5] = [1 << 8, 1 << 10, 1 << 12, 1 << 14, 1 << 16];
pub const CURVE_REPEATS: u64 = 48;
/// Sun positions of the `efficiency-sun-positions` rows.
pub const SUN_POSITIONS: usize = 8;

/// The integrals measured, by short name: the total power and the irradiance at +z, -z, +x
/// and the tilted normal (1, 1, 1) / sqrt 3 (each where the scene has a closed form).
pub fn integrals() -> Vec<(&'static str, Integral)> {
    vec![
        ("power", Integral::TotalPower),
        (
            "irradiance+z",
            Integral::Irradiance {
                normal: [0.0, 0.0, 1.0],
            },
        ),
        (
            "irradiance-z",
            Integral::Irradiance {
                normal: [0.0, 0.0, -1.0],
            },
        ),
        (
            "irradiance+x",
            Integral::Irradiance {
                normal: [1.0, 0.0, 0.0],
            },
        ),
        (
            "irradiance-tilted",
            Integral::Irradiance {
                normal: normalize([1.0, 1.0, 1.0]),
            },
        ),
    ]
}

/// One sampler in the comparison: its short name (for row names) and the sampler.
pub struct Contestant<'a> {
    pub short: &'static str,
    pub sampler: &'a dyn EnvSampler,
}

/// `(1/N) sum L w / pdf` over `n` samples (samples of pdf 0 add nothing: they cannot occur
/// where L w > 0 for a correct sampler).
#[inline(never)]
fn estimate(
    s: &dyn EnvSampler,
    scene: &Scene,
    integral: &Integral,
    n: u64,
    rng: &mut HatRng,
) -> f64 {
    let mut acc = 0.0;
    for _ in 0..n {
        let (d, p) = s.sample_with_pdf(rng);
        if p > 0.0 {
            acc += scene.radiance(d) * integral.weight(d) / p;
        }
    }
    acc / n as f64
}

/// Estimates of every (integral, sampler) pair, interleaved by repeat: `out[i][s]` holds
/// `(estimate, seconds)` of each repeat.
fn interleaved(
    contestants: &[Contestant<'_>],
    scene: &Scene,
    integrals: &[(&str, Integral, f64)],
    n: u64,
    repeats: u64,
    seed: u64,
    stream: u64,
) -> Vec<Vec<Vec<(f64, f64)>>> {
    let mut out =
        vec![vec![Vec::with_capacity(repeats as usize); contestants.len()]; integrals.len()];
    for r in 0..repeats {
        for (ii, (label, integral, _)) in integrals.iter().enumerate() {
            for (si, c) in contestants.iter().enumerate() {
                let s = stream ^ stream_id(&format!("{}/{label}/{n}", c.short));
                let mut rng = chunk_rng(seed, s, r);
                let t0 = Instant::now();
                let e = estimate(c.sampler, scene, integral, n, &mut rng);
                out[ii][si].push((e, t0.elapsed().as_secs_f64()));
            }
        }
    }
    out
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
}

/// The efficiency rows of a unit (one per sampler and integral with a known value, made by
/// `new_row(test name)`), and the RMSE-against-time picture of the total power.
#[allow(clippy::too_many_arguments)]
pub fn measure(
    contestants: &[Contestant<'_>],
    scene: &Scene,
    scene_name: &str,
    budget: u64,
    seed: u64,
    stream: u64,
    new_row: &dyn Fn(&str, usize) -> CheckResult,
) -> (Vec<CheckResult>, Option<Artifact>) {
    let known: Vec<(&str, Integral, f64)> = integrals()
        .into_iter()
        .filter_map(|(l, i)| scene.integral(i).map(|x| (l, i, x)))
        .collect();
    let n = SAMPLES_PER_ESTIMATE;
    let repeats = (budget / n).max(MIN_REPEATS);
    let runs = interleaved(contestants, scene, &known, n, repeats, seed, stream);
    let mut rows = Vec::new();
    for (ii, (label, integral, exact)) in known.iter().enumerate() {
        for (si, c) in contestants.iter().enumerate() {
            let est = &runs[ii][si];
            let rf = est.len() as f64;
            let mean = est.iter().map(|e| e.0).sum::<f64>() / rf;
            let mse = est.iter().map(|e| (e.0 - exact).powi(2)).sum::<f64>() / rf;
            let seconds = median(est.iter().map(|e| e.1).collect());
            let mut row = new_row(&format!("efficiency-{label}"), si);
            row.samples = n * repeats;
            row.seconds = est.iter().map(|e| e.1).sum();
            let m = &mut row.metrics;
            m.insert("gate".into(), json!(false));
            m.insert("scene".into(), json!(scene_name));
            m.insert("integral".into(), json!(label));
            if let Integral::Irradiance { normal } = integral {
                m.insert("normal".into(), json!(normal));
            }
            m.insert("exact".into(), json!(exact));
            m.insert("mean".into(), json!(mean));
            m.insert("bias".into(), json!(mean - exact));
            m.insert("rmse".into(), json!(mse.sqrt()));
            m.insert("rel_rmse".into(), json!(mse.sqrt() / exact.abs()));
            m.insert("samples_per_estimate".into(), json!(n));
            m.insert("repeats".into(), json!(repeats));
            m.insert("seconds".into(), json!(seconds));
            m.insert("efficiency".into(), json!(1.0 / (mse * seconds)));
            m.insert("ns_per_sample".into(), json!(seconds * 1e9 / n as f64));
            m.insert(
                "inverse_variance_per_sample".into(),
                json!(1.0 / (mse * n as f64)),
            );
            // MSE from R repeats has relative standard error about sqrt(2 / R) (normal
            // estimates); the efficiency inherits it.
            m.insert(
                "efficiency_rel_se".into(),
                json!((2.0 / repeats as f64).sqrt()),
            );
            if let Some(q) = variance_by_quadrature(c.sampler, scene, *integral) {
                let per_sample = seconds / n as f64;
                m.insert("rel_variance_quadrature".into(), json!(q.rel_variance));
                m.insert(
                    "efficiency_quadrature".into(),
                    json!(1.0 / (q.variance_per_sample * per_sample)),
                );
                m.insert(
                    "inverse_variance_per_sample_quadrature".into(),
                    json!(1.0 / q.variance_per_sample),
                );
            }
            rows.push(row);
        }
    }
    (rows, curve(contestants, scene, scene_name, seed, stream))
}

/// Relative RMSE of the total power against log10 of the seconds per estimate, one line per
/// sampler, over [`CURVE_SAMPLES`].
fn curve(
    contestants: &[Contestant<'_>],
    scene: &Scene,
    scene_name: &str,
    seed: u64,
    stream: u64,
) -> Option<Artifact> {
    let exact = scene.integral(Integral::TotalPower)?;
    let power = [("power", Integral::TotalPower, exact)];
    let mut series: Vec<Series> = contestants
        .iter()
        .map(|c| Series {
            label: c.short.into(),
            points: Vec::new(),
        })
        .collect();
    for n in CURVE_SAMPLES {
        let runs = interleaved(
            contestants,
            scene,
            &power,
            n,
            CURVE_REPEATS,
            seed,
            stream ^ 0xc0,
        );
        for (si, est) in runs[0].iter().enumerate() {
            let rf = est.len() as f64;
            let mse = est.iter().map(|e| (e.0 - exact).powi(2)).sum::<f64>() / rf;
            let seconds = median(est.iter().map(|e| e.1).collect());
            if seconds > 0.0 && mse > 0.0 {
                series[si]
                    .points
                    .push((seconds.log10(), mse.sqrt() / exact.abs()));
            }
        }
    }
    Some(Artifact {
        name: "rmse-vs-time".into(),
        caption: format!(
            "{scene_name}: relative RMSE of the total power against the wall time of one estimate ({} repeats at each of N = 2^8 .. 2^16 samples; log-log: a slope of -1/2, and lower is better at equal time)",
            CURVE_REPEATS
        ),
        plot: Plot::Lines(LinePlot {
            title: format!("{scene_name}: power, RMSE against time"),
            x_label: "log10(seconds per estimate)".into(),
            y_label: "relative RMSE".into(),
            series,
            log_y: true,
        }),
    })
}

/// Builds a sampler of the kind of contestant `index` for a scene (its map in the
/// contestant's parametrization at the unit's size); `None` for a contestant without a table.
pub type Rebuild<'a> =
    dyn Fn(usize, &Scene) -> Result<Option<Box<dyn EnvSampler>>, HatboxError> + 'a;

/// The `efficiency-sun-positions` rows (see the module doc), one per contestant with a
/// table: `ns_per_sample[s]` is contestant s's measured ns per sample at the scene's own sun
/// position.
pub fn sun_position_rows(
    scene_name: &str,
    ns_per_sample: &[f64],
    rebuild: &Rebuild<'_>,
    new_row: &dyn Fn(&str, usize) -> CheckResult,
) -> Result<Vec<CheckResult>, HatboxError> {
    let scenes = sun_positions(SUN_POSITIONS);
    let studied = [
        ("power", Integral::TotalPower),
        (
            "irradiance+z",
            Integral::Irradiance {
                normal: [0.0, 0.0, 1.0],
            },
        ),
    ];
    let mut rows = Vec::new();
    for (si, &ns) in ns_per_sample.iter().enumerate() {
        let t0 = Instant::now();
        let mut log_inv_var = Vec::new();
        let mut rel_var = Vec::new();
        for scene in &scenes {
            let Some(s) = rebuild(si, scene)? else { break };
            for (_, integral) in studied {
                if let Some(q) = variance_by_quadrature(s.as_ref(), scene, integral) {
                    log_inv_var.push(-q.variance_per_sample.ln());
                    rel_var.push(q.rel_variance);
                }
            }
        }
        if log_inv_var.is_empty() {
            continue;
        }
        let gm_inv_var = (log_inv_var.iter().sum::<f64>() / log_inv_var.len() as f64).exp();
        let mut row = new_row("efficiency-sun-positions", si);
        row.seconds = t0.elapsed().as_secs_f64();
        row.samples = 0;
        let m = &mut row.metrics;
        m.insert("gate".into(), json!(false));
        m.insert("scene".into(), json!(scene_name));
        m.insert("integral".into(), json!("sun-positions"));
        m.insert(
            "study".into(),
            json!(format!(
                "{SUN_POSITIONS} sun positions (elevations 5-85 degrees, golden-angle azimuths) x power and irradiance at +z; variance by quadrature"
            )),
        );
        m.insert("rel_variance_quadrature_each".into(), json!(rel_var));
        m.insert("inverse_variance_per_sample".into(), json!(gm_inv_var));
        m.insert("ns_per_sample".into(), json!(ns));
        m.insert("efficiency".into(), json!(gm_inv_var / (ns * 1e-9)));
        m.insert("positions".into(), json!(SUN_POSITIONS));
        rows.push(row);
    }
    Ok(rows)
}
