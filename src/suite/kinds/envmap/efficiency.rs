//! The `efficiency` test of the envmap kind: RMSE against wall time of importance-sampled
//! estimates of integrals with known values, every sampler of the unit timed side by side.
//! The figures are measured in [`crate::envmap::efficiency`]; this file picks the budget and
//! writes them as rows, and hands claim C7 the same figures typed ([`EfficiencyEvidence`]).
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
//! ([`crate::envmap::efficiency::variance_by_quadrature`]: exact-ish, free of the heavy tails of a sun disk that falls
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

use crate::envmap::efficiency::{
    error_curves, figures_of_runs, side_by_side_runs, sun_position_study, variances_by_quadrature,
    CurvePoint, CurvePointSource, EfficiencyEvidence, ErrorVsTime, Integrand, Known,
    QuadratureVariance, Repeats, Runs, SunPositionStudy,
};
use crate::envmap::figures::sun_positions;
use crate::envmap::{EnvSamplerKind, Integral, Scene};
use crate::error::HatboxError;
use crate::figures::{Artifact, LinePlot, Plot, Series};
use crate::geometry::normalize;
use crate::results::CheckResult;
use crate::suite::evidence::Figures;
use serde_json::json;

pub use crate::envmap::efficiency::Contestant;

/// Samples of one estimate.
pub const SAMPLES_PER_ESTIMATE: u64 = 1 << 14;
/// Fewest repeats, whatever the budget.
pub const MIN_REPEATS: u64 = 8;
/// Sample counts of the RMSE-against-time curve, and its most repeats at each: it takes as
/// many as the measurement has (the unit's budget, as `--scale` sets it), up to these. The
/// counts from [`SAMPLES_PER_ESTIMATE`] up come from the measurement's own estimates where it
/// has enough of them (`crate::envmap::error_curves`).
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

/// What the kind knows of contestant s that the figures do not: its kind and its map's
/// size (for C7's evidence), and a new row of its (made by `new_row(test name, s)`).
pub struct Rows<'a> {
    pub kinds: &'a [EnvSamplerKind],
    pub map_sizes: &'a [(usize, usize)],
    pub scene_name: &'a str,
    pub new_row: &'a dyn Fn(&str, usize) -> CheckResult,
}

/// Rows with the typed figures claim C7 reads of some of them, by row id.
pub type Measured = (Vec<CheckResult>, Vec<(String, Figures)>);

/// The efficiency rows of a unit (one per sampler and integral with a known value), each
/// row's figures for C7, the figures per sampler (integrals outer), and the
/// RMSE-against-time pictures, one per integral.
pub fn measure(
    contestants: &[Contestant<'_>],
    scene: &Scene,
    budget: u64,
    seed: u64,
    stream: u64,
    out: &Rows<'_>,
) -> (Measured, Vec<Vec<ErrorVsTime>>, Vec<Artifact>) {
    let labelled = integrals();
    let known: Vec<Known<'_>> = labelled
        .iter()
        .filter_map(|&(label, integral)| {
            scene.integral(integral).map(|exact| Known {
                label,
                integral,
                exact,
            })
        })
        .collect();
    let n = SAMPLES_PER_ESTIMATE;
    let plan = Repeats {
        samples: n,
        repeats: (budget / n).max(MIN_REPEATS),
        seed,
    };
    let integrand = Integrand::Scene(scene);
    let runs = side_by_side_runs(contestants, integrand, &known, plan, stream);
    let figures = figures_of_runs(contestants, integrand, &known, n, &runs);
    // Every integral of a contestant from one pass over its subtexels: `quadrature[si][k]`.
    let integrals_known: Vec<Integral> = known.iter().map(|kn| kn.integral).collect();
    let quadrature: Vec<Vec<Option<QuadratureVariance>>> = contestants
        .iter()
        .map(|c| variances_by_quadrature(c.sampler, scene, &integrals_known))
        .collect();
    let (mut rows, mut typed) = (Vec::new(), Vec::new());
    for (k, (kn, of_k)) in known.iter().zip(&figures).enumerate() {
        for (si, r) in of_k.iter().enumerate() {
            let q = &quadrature[si][k];
            let row = row_of(kn, r, q.as_ref(), out, si);
            let ev = EfficiencyEvidence::of_integral(
                out.kinds[si],
                out.scene_name,
                out.map_sizes[si],
                r,
            );
            typed.push((row.id.clone(), Figures::EnvmapEfficiency(ev)));
            rows.push(row);
        }
    }
    let curve_repeats = plan.repeats.min(CURVE_REPEATS);
    let artifacts = curves(
        contestants,
        scene,
        &known,
        out.scene_name,
        (curve_repeats, seed, stream),
        (n, &runs),
    );
    ((rows, typed), figures, artifacts)
}

/// The row of contestant `si`'s figures `r` on `kn`, with `q` its variance by quadrature.
fn row_of(
    kn: &Known<'_>,
    r: &ErrorVsTime,
    q: Option<&QuadratureVariance>,
    out: &Rows<'_>,
    si: usize,
) -> CheckResult {
    let mut row = (out.new_row)(&format!("efficiency-{}", kn.label), si);
    row.samples = r.samples * r.repeats;
    row.seconds = r.total_seconds;
    row.set_informational();
    let m = &mut row.metrics;
    m.insert("scene".into(), json!(out.scene_name));
    m.insert("integral".into(), json!(kn.label));
    if let Integral::Irradiance { normal } = kn.integral {
        m.insert("normal".into(), json!(normal));
    }
    let figures = [
        ("exact", r.exact),
        ("mean", r.mean),
        ("bias", r.bias),
        ("rmse", r.rmse),
        ("rel_rmse", r.rel_rmse),
        ("seconds", r.seconds),
        ("efficiency", r.efficiency),
        ("ns_per_sample", r.ns_per_sample),
        ("inverse_variance_per_sample", r.inverse_variance_per_sample),
        ("efficiency_rel_se", r.efficiency_rel_se()),
    ];
    for (key, x) in figures {
        m.insert(key.into(), json!(x));
    }
    m.insert("samples_per_estimate".into(), json!(r.samples));
    m.insert("repeats".into(), json!(r.repeats));
    if let Some(q) = q {
        let quadrature = [
            ("rel_variance_quadrature", q.rel_variance),
            ("efficiency_quadrature", r.efficiency_with(q)),
            (
                "inverse_variance_per_sample_quadrature",
                1.0 / q.variance_per_sample,
            ),
        ];
        for (key, x) in quadrature {
            m.insert(key.into(), json!(x));
        }
    }
    row
}

/// The name of the RMSE-against-time picture of the integral labelled `label`, in letters
/// a file name keeps apart: `irradiance+z` is `irradiance-plus-z`, `irradiance-z`
/// `irradiance-minus-z`.
pub fn curve_name(label: &str) -> String {
    let label = match label.strip_prefix("irradiance") {
        Some(axis) if axis.starts_with('+') => format!("irradiance-plus-{}", &axis[1..]),
        Some(axis) if axis.len() == 2 && axis.starts_with('-') => {
            format!("irradiance-minus-{}", &axis[1..])
        }
        _ => label.to_string(),
    };
    format!("rmse-vs-time-{label}")
}

/// Relative RMSE against the seconds per estimate on log-log axes, one picture per integral
/// of `known`, one line per sampler, over [`CURVE_SAMPLES`]: `repeats` estimates at each
/// count that `measured` (the unit's estimates of N0 samples) does not give.
fn curves(
    contestants: &[Contestant<'_>],
    scene: &Scene,
    known: &[Known<'_>],
    scene_name: &str,
    (repeats, seed, stream): (u64, u64, u64),
    measured: (u64, &Runs),
) -> Vec<Artifact> {
    let (curves, points) = error_curves(
        contestants,
        scene,
        known,
        &CURVE_SAMPLES,
        (repeats, seed),
        stream ^ 0xc0,
        measured,
    );
    let sources = curve_point_words(&points);
    known
        .iter()
        .zip(curves)
        .map(|(kn, of_k)| {
            let series = contestants
                .iter()
                .zip(of_k)
                .map(|(c, points)| Series {
                    label: c.short.into(),
                    points,
                })
                .collect();
            rmse_picture(
                &curve_name(kn.label),
                format!(
                    "{scene_name}: relative RMSE of {} against the wall time of one estimate, at N = 2^8 .. 2^16 samples ({sources}). Log-log axes: an unbiased estimator falls with slope -1/2; lower is better at equal time.",
                    integral_words(kn.label)
                ),
                format!("{scene_name}: {}", kn.label),
                series,
            )
        })
        .collect()
}

/// Where the curve's points came from, in words: "N = 2^8, 2^10, 2^12: 48 estimates each,
/// timed side by side; N = 2^14: the unit's 256 estimates; N = 2^16: the unit's estimates
/// pooled in groups of 4 (64 estimates, ...)".
fn curve_point_words(points: &[CurvePoint]) -> String {
    let power = |n: u64| format!("2^{}", n.trailing_zeros());
    let mut parts: Vec<(Vec<u64>, CurvePointSource)> = Vec::new();
    for p in points {
        match parts.last_mut() {
            Some((counts, source)) if *source == p.source => counts.push(p.samples),
            _ => parts.push((vec![p.samples], p.source)),
        }
    }
    parts
        .iter()
        .map(|(counts, source)| {
            let ns = counts.iter().map(|&n| power(n)).collect::<Vec<_>>().join(", ");
            let each = if counts.len() > 1 { " each" } else { "" };
            match *source {
                CurvePointSource::Timed { repeats } => {
                    format!("N = {ns}: {repeats} estimates{each}, timed side by side")
                }
                CurvePointSource::Measured { repeats } => {
                    format!("N = {ns}: the unit's {repeats} estimates")
                }
                CurvePointSource::Pooled { group, repeats } => format!(
                    "N = {ns}: the unit's estimates pooled in groups of {group} ({repeats} estimates, each the mean of its group and timed as the sum of its group's times)"
                ),
            }
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// What the integral labelled `label` is, in words.
fn integral_words(label: &str) -> String {
    match label.strip_prefix("irradiance") {
        Some(normal) => format!("the irradiance at normal {normal}"),
        None if label == "power" => "the total power".into(),
        None => label.into(),
    }
}

fn rmse_picture(name: &str, caption: String, title: String, series: Vec<Series>) -> Artifact {
    Artifact {
        name: name.into(),
        caption,
        plot: Plot::Lines(LinePlot {
            title,
            x_label: "seconds per estimate".into(),
            y_label: "relative RMSE".into(),
            series,
            log_x: true,
            log_y: true,
        }),
    }
}

/// The RMSE-against-time picture of the sun-position study: for each sampler, the relative
/// RMSE `sqrt(v / N)` an estimate of N samples has when v is the geometric mean over the
/// (position, integral) pairs of the relative variance per sample by quadrature, against its
/// time `N t` at the sampler's measured `t` ns per sample.
fn sun_position_curve(studies: &[(&str, &SunPositionStudy)], scene_name: &str) -> Artifact {
    let series = studies
        .iter()
        .map(|(short, st)| {
            let logs: Vec<f64> = st
                .rel_variance_each
                .iter()
                .filter(|v| **v > 0.0 && v.is_finite())
                .map(|v| v.ln())
                .collect();
            let v = (logs.iter().sum::<f64>() / logs.len().max(1) as f64).exp();
            let points = CURVE_SAMPLES
                .iter()
                .map(|&n| (n as f64 * st.ns_per_sample * 1e-9, (v / n as f64).sqrt()))
                .filter(|(t, e)| *t > 0.0 && t.is_finite() && *e > 0.0 && e.is_finite())
                .collect();
            Series {
                label: (*short).into(),
                points,
            }
        })
        .collect();
    rmse_picture(
        &curve_name("sun-positions"),
        format!(
            "{scene_name}, mean over {SUN_POSITIONS} sun positions: the relative RMSE sqrt(v / N) of an estimate of N = 2^8 .. 2^16 samples, with v the geometric mean over positions and integrals (power, irradiance at +z) of the relative variance per sample by quadrature, against N times the sampler's measured time per sample. Predicted, not timed per position; log-log axes, slope -1/2, lower is better."
        ),
        format!("{scene_name}: mean over {SUN_POSITIONS} sun positions"),
        series,
    )
}

/// Contestant `index`'s [`SunPositionStudy`] at its measured ns per sample (`None` for a
/// contestant without a table): the kind makes it with [`study_sun_positions`].
pub type StudyOf<'a> = dyn Fn(usize, f64) -> Result<Option<SunPositionStudy>, HatboxError> + 'a;

/// The integrals of the sun-position study.
const STUDIED: [Integral; 2] = [
    Integral::TotalPower,
    Integral::Irradiance {
        normal: [0.0, 0.0, 1.0],
    },
];

/// The sun-position study (see the module doc) of the sampler `rebuild` makes for a scene,
/// with its efficiency at `ns_per_sample`.
pub fn study_sun_positions(
    rebuild: &crate::envmap::efficiency::Rebuild<'_>,
    ns_per_sample: f64,
) -> Result<Option<SunPositionStudy>, HatboxError> {
    sun_position_study(
        &sun_positions(SUN_POSITIONS),
        &STUDIED,
        ns_per_sample,
        rebuild,
    )
}

/// Contestant s's ns per sample at the scene's own sun position: the median over its
/// integrals' figures (`figures[k][s]`) of the finite ones.
pub fn median_ns_per_sample(figures: &[Vec<ErrorVsTime>], s: usize) -> f64 {
    let mut v: Vec<f64> = figures
        .iter()
        .map(|of_k| of_k[s].ns_per_sample)
        .filter(|x| x.is_finite())
        .collect();
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
}

/// The `efficiency-sun-positions` rows (see the module doc), one per contestant with a
/// table, their figures for C7, and their RMSE-against-time picture: `ns_per_sample[s]` is
/// contestant s's measured ns per sample at the scene's own sun position, `shorts[s]` its
/// short name.
pub fn sun_position_rows(
    ns_per_sample: &[f64],
    shorts: &[&str],
    study_of: &StudyOf<'_>,
    out: &Rows<'_>,
) -> Result<(Measured, Option<Artifact>), HatboxError> {
    let (mut rows, mut typed, mut studies) = (Vec::new(), Vec::new(), Vec::new());
    for (si, &ns) in ns_per_sample.iter().enumerate() {
        let Some(study) = study_of(si, ns)? else {
            continue;
        };
        let row = study_row(&study, out, si);
        let ev = EfficiencyEvidence::of_sun_positions(
            out.kinds[si],
            out.scene_name,
            out.map_sizes[si],
            &study,
        );
        typed.push((row.id.clone(), Figures::EnvmapEfficiency(ev)));
        rows.push(row);
        studies.push((shorts.get(si).copied().unwrap_or("?"), study));
    }
    let of: Vec<(&str, &SunPositionStudy)> = studies.iter().map(|(s, st)| (*s, st)).collect();
    let picture = (!of.is_empty()).then(|| sun_position_curve(&of, out.scene_name));
    Ok(((rows, typed), picture))
}

fn study_row(study: &SunPositionStudy, out: &Rows<'_>, si: usize) -> CheckResult {
    let mut row = (out.new_row)("efficiency-sun-positions", si);
    row.seconds = study.seconds;
    row.samples = 0;
    row.set_informational();
    let m = &mut row.metrics;
    m.insert("scene".into(), json!(out.scene_name));
    m.insert("integral".into(), json!("sun-positions"));
    m.insert(
        "study".into(),
        json!(format!(
            "{SUN_POSITIONS} sun positions (elevations 5-85 degrees, golden-angle azimuths) x power and irradiance at +z; variance by quadrature"
        )),
    );
    m.insert(
        "rel_variance_quadrature_each".into(),
        json!(study.rel_variance_each),
    );
    let figures = [
        (
            "inverse_variance_per_sample",
            study.inverse_variance_per_sample,
        ),
        ("ns_per_sample", study.ns_per_sample),
        ("efficiency", study.efficiency),
    ];
    for (key, x) in figures {
        m.insert(key.into(), json!(x));
    }
    m.insert("positions".into(), json!(study.positions));
    row
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_caption_names_where_each_point_came_from() {
        let point = |samples, source| CurvePoint { samples, source };
        let timed = CurvePointSource::Timed { repeats: 48 };
        let points = [
            point(1 << 8, timed),
            point(1 << 10, timed),
            point(1 << 14, CurvePointSource::Measured { repeats: 256 }),
            point(
                1 << 16,
                CurvePointSource::Pooled {
                    group: 4,
                    repeats: 64,
                },
            ),
        ];
        let words = curve_point_words(&points);
        assert!(
            words.starts_with(
                "N = 2^8, 2^10: 48 estimates each, timed side by side; N = 2^14: the unit's 256 estimates; N = 2^16: the unit's estimates pooled in groups of 4 (64 estimates,"
            ),
            "{words}"
        );
    }

    #[test]
    fn every_integral_has_its_own_picture_name() {
        let names: Vec<String> = integrals().iter().map(|(l, _)| curve_name(l)).collect();
        let mut unique = names.clone();
        unique.sort();
        unique.dedup();
        assert_eq!(unique.len(), names.len(), "{names:?}");
        assert!(names.contains(&"rmse-vs-time-irradiance-minus-z".to_string()));
        assert!(names.iter().all(|n| !n.contains('+')), "{names:?}");
    }
}
