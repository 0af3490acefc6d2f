//! The lobe table of the precision sweep: each lobe sampler of the catalog at its family's
//! extreme parameters, in f32 and f64, by the distinct polar angles of its outputs and a KS
//! test of the lobe's own `w` (the mass below the output's versine, [`Target::own_coordinates`])
//! against U(0, 1). The stable forms hold at every swept parameter; the textbook forms show
//! where they collapse (vMF and Phong near the axis, HG as `|g| -> 0`, GGX as `alpha -> 0`).

use super::{rows_holding_outputs, PrecisionConfig, RowProgress, Tolerances};
use crate::error::HatboxError;
use crate::geometry::{angle_between, normalize, to_f64};
use crate::real::Precision;
use crate::rng::{chunk_rng, stream_id};
use crate::samplers::{self, Param, SamplerEntry, SamplerParams};
use crate::stats::PValue;
use crate::targets::Target;
use serde::Serialize;

/// The parameters each lobe family is swept at: the ends of its range that renderers reach
/// (a near-mirror GGX, a tight vMF lobe, HG near isotropic and near a delta, a high Phong
/// exponent) and one ordinary value.
pub fn sweep_values(param: Param) -> &'static [f64] {
    match param {
        Param::Kappa => &[1e2, 1e4, 1e6, 1e8],
        Param::G => &[0.9, 0.999999, 1e-6, -0.999999],
        Param::Alpha => &[0.3, 1e-2, 1e-4, 1e-6],
        Param::Exponent => &[20.0, 1e3, 1e6, 1e8],
        Param::ThetaMax | Param::ThetaI => &[],
    }
}

/// One row of the lobe table.
#[derive(Clone, Debug, Serialize)]
pub struct LobeRow {
    /// The lobe sampler's catalog name.
    pub sampler: String,
    /// The float type of the row.
    pub precision: Precision,
    /// The lobe, as `--expect` spells it (`vmf:1e8`).
    pub target: String,
    /// Outputs drawn.
    pub samples: usize,
    /// Outputs with a coordinate that is not finite, or zero vectors.
    pub non_finite: usize,
    /// Distinct polar angles among the outputs (a collapsed lobe has a handful).
    pub distinct_polar_angles: usize,
    /// The Kolmogorov-Smirnov statistic of the polar coordinate's probability integral
    /// transform under the lobe, uniform on [0, 1] for a correct sampler.
    pub ks_statistic: f64,
    /// Its p-value.
    pub ks_p: PValue,
    /// No output that is not finite, more distinct polar angles than the tolerance asks, and a
    /// KS p-value above its floor.
    pub meets_bound: bool,
    /// Whether the row is held to the bound (the stable forms), or shown (the textbook ones).
    pub gated: bool,
}

/// The catalog's lobe samplers that the sweep runs: those that take a lobe parameter alone
/// (not the samplers of GGX visible normals, whose target has no own coordinate `w`) and
/// model no defect.
pub fn lobe_entries() -> Vec<SamplerEntry> {
    samplers::catalog()
        .into_iter()
        .filter(|e| {
            e.param
                .is_some_and(|p| p.param.lobe_family().is_some() && p.needs && p.second.is_none())
        })
        .collect()
}

pub(super) fn lobe_row(
    entry: &SamplerEntry,
    prec: Precision,
    value: f64,
    config: &PrecisionConfig,
    tol: &Tolerances,
) -> Result<LobeRow, HatboxError> {
    let param = entry.param.expect("lobe entries take a parameter").param;
    let mut params = SamplerParams::default();
    match param {
        Param::Kappa => params.kappa = Some(value),
        Param::G => params.g = Some(value),
        Param::Alpha => params.alpha = Some(value),
        Param::Exponent => params.exponent = Some(value),
        Param::ThetaMax => params.theta_max = Some(value),
        Param::ThetaI => params.theta_i = Some(value),
    }
    let s = (entry.build)(&params)?;
    let target: Target = s.info().claims.clone();
    let axis = target.axis();
    let id = format!("precision/lobe/{}/{}/{value:e}", entry.name, prec.name());
    let mut rng = chunk_rng(config.seed, stream_id(&id), 0);
    let n = config.cone_samples;
    let (mut w, mut theta) = (Vec::with_capacity(n), Vec::with_capacity(n));
    let mut non_finite = 0;
    for _ in 0..n {
        let o = match prec {
            Precision::F32 => to_f64(s.sample_f32(&mut rng)),
            Precision::F64 => s.sample_f64(&mut rng),
        };
        if o.iter().all(|c| c.is_finite()) && o.iter().any(|&c| c != 0.0) {
            let u = normalize(o);
            w.push(target.own_coordinates(u).0.clamp(0.0, 1.0));
            theta.push(angle_between(u, axis));
        } else {
            non_finite += 1;
        }
    }
    theta.sort_by(f64::total_cmp);
    theta.dedup();
    let distinct = theta.len();
    let (d, ks_p) = match crate::stats::kolmogorov_smirnov::ks_uniform(&mut w) {
        crate::stats::TestOutcome::Ran(s) => (s.statistic, s.p_value),
        crate::stats::TestOutcome::Skipped(_) => (f64::NAN, PValue::from_sf(f64::NAN)),
    };
    let meets_bound =
        non_finite == 0 && distinct > tol.cone_min_distinct_of(n) && !ks_p.below(tol.cone_min_ks_p);
    Ok(LobeRow {
        sampler: entry.name.to_string(),
        precision: prec,
        target: target.name(),
        samples: n,
        non_finite,
        distinct_polar_angles: distinct,
        ks_statistic: d,
        ks_p,
        meets_bound,
        gated: entry.facts.sweep == crate::samplers::SweepRole::Gated,
    })
}

/// Every lobe entry at every swept parameter in both float types: the lobe table's rows.
pub(super) fn lobe_jobs(entries: &[SamplerEntry]) -> Vec<(&SamplerEntry, Precision, f64)> {
    let mut jobs = Vec::new();
    for entry in entries {
        let param = entry.param.expect("lobe entries take a parameter").param;
        for prec in Precision::BOTH {
            for &v in sweep_values(param) {
                jobs.push((entry, prec, v));
            }
        }
    }
    jobs
}

/// The rows of `jobs` ([`lobe_jobs`]), and the failures of the gated rows.
pub(super) fn lobe_table(
    jobs: &[(&SamplerEntry, Precision, f64)],
    config: &PrecisionConfig,
    tol: &Tolerances,
    progress: &RowProgress<'_>,
) -> Result<(Vec<LobeRow>, Vec<String>), HatboxError> {
    // Each row draws its own stream, so they run in parallel and come out in order.
    let rows = rows_holding_outputs(jobs, config.cone_samples, |&(entry, prec, v)| {
        lobe_row(entry, prec, v, config, tol).map(|r| progress.row_done(r))
    })?;
    let failures = rows
        .iter()
        .filter(|r| r.gated && !r.meets_bound)
        .map(|r| {
            format!(
                "lobe {} {} at {}: {} distinct polar angles, KS p {}",
                r.sampler,
                r.precision.name(),
                r.target,
                r.distinct_polar_angles,
                r.ks_p
            )
        })
        .collect();
    Ok((rows, failures))
}
