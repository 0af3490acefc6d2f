//! The cone table of the precision sweep: distinct polar angles and a KS test of
//! `w = (1 - cos theta) / (1 - cos theta_max)` against U(0, 1), per cone sampler, float type and
//! `theta_max`.

use super::{PrecisionConfig, Tolerances};
use crate::error::HatboxError;
use crate::geometry::{angle_between, normalize, to_f64, versine_to_axis};
use crate::real::Precision;
use crate::rng::{chunk_rng, stream_id, uniform_pair_f32};
use crate::samplers::{self, SamplerParams};
use crate::stats::PValue;
use crate::targets::{one_minus_cos, Z_AXIS};
use serde::Serialize;

/// One row of the cone table.
#[derive(Clone, Debug, Serialize)]
pub struct ConeRow {
    /// The cone sampler's catalog name.
    pub sampler: String,
    /// The float type of the row.
    pub precision: Precision,
    /// The cap's half-angle, radians.
    pub theta_max: f64,
    /// Outputs drawn.
    pub samples: usize,
    /// Outputs with a coordinate that is not finite.
    pub non_finite: usize,
    /// Distinct polar angles among the outputs (a collapsed cone has a handful).
    pub distinct_polar_angles: usize,
    /// The Kolmogorov-Smirnov statistic of `h / h_max` (h the versine to the axis), uniform on
    /// [0, 1] for the uniform cap.
    pub ks_statistic: f64,
    /// Its p-value.
    pub ks_p: PValue,
    /// Max angle to the f64 reference over `theta_max` (f32 rows).
    pub max_rel_angle_error: Option<f64>,
    /// No output that is not finite, more distinct polar angles than the tolerance asks, and a
    /// KS p-value above its floor.
    pub meets_bound: bool,
    /// Whether the row is held to the bound (cone-versine), or shown (cone-naive).
    pub gated: bool,
}
pub(super) fn cone_row(
    name: &str,
    facts: &crate::samplers::SamplerFacts,
    prec: Precision,
    theta_max: f64,
    config: &PrecisionConfig,
    tol: &Tolerances,
) -> Result<ConeRow, HatboxError> {
    let s = samplers::build(
        name,
        &SamplerParams {
            theta_max: Some(theta_max),
            axis: Z_AXIS,
            ..SamplerParams::default()
        },
    )?;
    let id = format!("precision/cone/{name}/{}/{theta_max:e}", prec.name());
    let mut rng = chunk_rng(config.seed, stream_id(&id), 0);
    let h_max = one_minus_cos(theta_max);
    let n = config.cone_samples;
    let (mut w, mut theta) = (Vec::with_capacity(n), Vec::with_capacity(n));
    let mut non_finite = 0;
    let mut max_rel: Option<f64> = None;
    for _ in 0..n {
        let omega = match prec {
            Precision::F32 => {
                let (a, b) = uniform_pair_f32(&mut rng);
                let o = s.warp_f32(&[a, b]).map(to_f64);
                if let (Some(o), Some(r)) = (o, s.warp_f64(&[a as f64, b as f64])) {
                    let e = angle_between(normalize(o), normalize(r)) / theta_max;
                    max_rel = Some(max_rel.map_or(e, |m| m.max(e)));
                }
                o
            }
            Precision::F64 => Some(s.sample_f64(&mut rng)),
        };
        match omega {
            Some(o) if o.iter().all(|c| c.is_finite()) => {
                w.push(versine_to_axis(o, Z_AXIS) / h_max);
                theta.push(angle_between(o, Z_AXIS));
            }
            _ => non_finite += 1,
        }
    }
    theta.sort_by(f64::total_cmp);
    theta.dedup();
    let distinct = theta.len();
    // Values outside [0, 1] (rounding at the cap's edge) count at the nearer end.
    for x in w.iter_mut() {
        *x = x.clamp(0.0, 1.0);
    }
    let (d, ks_p) = match crate::stats::kolmogorov_smirnov::ks_uniform(&mut w) {
        crate::stats::TestOutcome::Ran(s) => (s.statistic, s.p_value),
        crate::stats::TestOutcome::Skipped(_) => (f64::NAN, PValue::from_sf(f64::NAN)),
    };
    let meets_bound =
        non_finite == 0 && distinct > tol.cone_min_distinct_of(n) && !ks_p.below(tol.cone_min_ks_p);
    Ok(ConeRow {
        sampler: name.to_string(),
        precision: prec,
        theta_max,
        samples: n,
        non_finite,
        distinct_polar_angles: distinct,
        ks_statistic: d,
        ks_p,
        max_rel_angle_error: max_rel,
        meets_bound,
        gated: facts.sweep == crate::samplers::SweepRole::Gated,
    })
}

/// The samplers known to collapse in f32 ([`crate::samplers::SweepRole::Shown`]): where each
/// does, per float type, and a failure when the sweep does not see the collapse their facts
/// predict (a sweep that did not would not be measuring f32 at all).
pub(super) fn collapses(
    cones: &[ConeRow],
    config: &PrecisionConfig,
    failures: &mut Vec<String>,
) -> Vec<super::Collapse> {
    use crate::samplers::SweepRole;
    // The samplers known to collapse in f32: where each does, and whether the sweep sees the
    // collapse its facts predict (a sweep that did not would not be measuring f32 at all).
    let mut cone_naive_collapse = Vec::new();
    for entry in samplers::catalog().iter().filter(|e| e.facts.cone_table) {
        let SweepRole::Shown { f32_collapse_below } = entry.facts.sweep else {
            continue;
        };
        for p in Precision::BOTH {
            let rows = cones
                .iter()
                .filter(|r| r.sampler == entry.name && r.precision == p);
            let fail = rows.clone().filter(|r| !r.meets_bound).map(|r| r.theta_max);
            let pass = rows.filter(|r| r.meets_bound).map(|r| r.theta_max);
            cone_naive_collapse.push(super::Collapse {
                sampler: entry.name.to_string(),
                precision: p,
                largest_failing_theta_max: fail.reduce(f64::max),
                smallest_passing_theta_max: pass.reduce(f64::min),
            });
        }
        let swept_tiny = config
            .cone_theta_maxes
            .iter()
            .any(|&t| t < f32_collapse_below);
        let f32_collapsed = cone_naive_collapse.iter().any(|c| {
            c.sampler == entry.name
                && c.precision == Precision::F32
                && c.largest_failing_theta_max.is_some()
        });
        if swept_tiny && !f32_collapsed {
            failures.push(format!(
            "{} f32 did not collapse at any swept theta_max below {f32_collapse_below:e}: the sweep did not reproduce the f32 rounding of cos(theta_max)",
            entry.name
        ));
        }
    }
    cone_naive_collapse
}
