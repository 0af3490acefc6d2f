//! The `precision` check kind: one map or sampler in one float type from the precision sweep
//! ([`crate::checks::precision`]). Rows: `sweep` (the extremes and random inputs against an
//! f64 reference: non-finite outputs, |norm - 1|, angle error) and, for the cone samplers,
//! `cone-<theta_max>` (distinct polar angles and KS of w at each swept theta_max), and for the
//! lobe samplers `lobe-<target>` (the same at each of the family's extreme parameters).
//!
//! Samplers the sweep only shows (known defects, and `cone-naive`, whose f32 collapse is the
//! point) get `metrics.gate = false`: reported, not gated.

use crate::checks::precision::{
    precision_sweep_reporting, MapRow, PrecisionConfig, PrecisionReport,
};
use crate::error::HatboxError;
use crate::results::{CheckResult, Outcome};
use crate::suite::plan::{PlannedUnit, Subject};
use crate::suite::run::{CheckKind, RunContext, UnitOutput};
use serde_json::json;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

/// The precision kind.
pub struct PrecisionKind;

/// The sweep a unit reads: the random inputs of each of its rows, and the `theta_max` it gives
/// the samplers that need one. A run makes each sweep once, in the first unit that reads it.
pub(crate) fn sweep_of(unit: &PlannedUnit) -> (usize, f64) {
    let inputs = unit
        .samples
        .clamp(16, crate::checks::precision::MAX_SWEEP_INPUTS as u64) as usize;
    (inputs, unit.params.theta_max.unwrap_or(0.5))
}

fn outcome(passed: bool) -> Outcome {
    if passed {
        Outcome::Accept
    } else {
        Outcome::Reject
    }
}

impl CheckKind for PrecisionKind {
    fn kind(&self) -> &'static str {
        "precision"
    }

    fn run(&self, unit: &PlannedUnit, ctx: &RunContext) -> Result<UnitOutput, HatboxError> {
        let start = Instant::now();
        let (inputs, sweep_theta_max) = sweep_of(unit);
        let key = format!("precision-sweep:{}:{inputs}:{sweep_theta_max}", ctx.seed());
        // The sweep is made once a run, by the first of its units, whose bar shows its rows
        // done. They end in any order, on any thread; `fetch_max` makes the samples advanced
        // add up to the unit's budget when the last ends.
        let shown = AtomicU64::new(0);
        let progress = |done: usize, total: usize| {
            let target = unit.samples.saturating_mul(done as u64) / total.max(1) as u64;
            let before = shown.fetch_max(target, Ordering::Relaxed);
            if target > before {
                ctx.advance(target - before);
            }
        };
        let report = ctx.cached(&key, || {
            precision_sweep_reporting(
                &PrecisionConfig {
                    seed: ctx.seed(),
                    random_inputs: inputs,
                    cone_samples: inputs,
                    sweep_theta_max,
                    ..PrecisionConfig::default()
                },
                &progress,
            )
        })?;
        let seconds = start.elapsed().as_secs_f64();
        let mut rows = match &unit.subject {
            Subject::Map(name) => map_rows(unit, &report, name, seconds),
            Subject::Sampler(name) => sampler_rows(unit, &report, name, seconds),
            Subject::Scene { .. } | Subject::Pair { .. } => {
                return Err(HatboxError::Invalid(format!(
                    "unit {}: the precision kind takes maps and samplers, not scenes",
                    unit.id
                )))
            }
        };
        if rows.is_empty() {
            rows.push(
                unit.skipped("the precision sweep has no row for this subject and precision"),
            );
        }
        Ok(rows.into())
    }
}

/// The `sweep` row of map `name` in the unit's float type.
fn map_rows(
    unit: &PlannedUnit,
    report: &PrecisionReport,
    name: &str,
    seconds: f64,
) -> Vec<CheckResult> {
    let of_unit = |m: &&MapRow| m.map == name && m.precision == unit.precision;
    report
        .maps
        .iter()
        .filter(of_unit)
        .map(|m| {
            let mut row = unit.result("sweep");
            row.seconds = seconds;
            row.outcome = outcome(m.passed);
            row.metrics
                .insert("max_norm_error".into(), json!(m.forward.max_norm_dev));
            row.metrics
                .insert("round_trip_max_angle".into(), json!(m.round_trip.max));
            row.metrics
                .insert("non_finite".into(), json!(m.forward.non_finite));
            row.metrics
                .insert("inverse_outside".into(), json!(m.inverse_outside));
            row.metrics.insert("failures".into(), json!(m.failures));
            row
        })
        .collect()
}

/// The `sweep` row of sampler `name`, then its `cone-<theta_max>` and `lobe-<target>` rows,
/// in the unit's float type. Rows of samplers the sweep only shows are informational.
fn sampler_rows(
    unit: &PlannedUnit,
    report: &PrecisionReport,
    name: &str,
    seconds: f64,
) -> Vec<CheckResult> {
    let row = |test: &str, passed: bool, gated: bool| {
        let mut row = unit.result(test);
        row.seconds = seconds;
        row.outcome = outcome(passed);
        if !gated {
            row.set_informational();
        }
        row
    };
    let mut rows = Vec::new();
    for s in report
        .samplers
        .iter()
        .filter(|s| s.sampler == name && s.precision == unit.precision)
    {
        let mut row = row("sweep", s.passed, s.gated);
        row.metrics
            .insert("max_norm_error".into(), json!(s.random.max_norm_dev));
        row.metrics
            .insert("non_finite".into(), json!(s.random.non_finite));
        if let Some(a) = &s.random.angle {
            row.metrics.insert("max_angle_error".into(), json!(a.max));
        }
        row.metrics.insert("failures".into(), json!(s.failures));
        rows.push(row);
    }
    for c in report
        .cones
        .iter()
        .filter(|c| c.sampler == name && c.precision == unit.precision)
    {
        let mut row = row(&format!("cone-{:e}", c.theta_max), c.meets_bound, c.gated);
        row.metrics.insert("theta_max".into(), json!(c.theta_max));
        row.metrics.insert(
            "distinct_polar_angles".into(),
            json!(c.distinct_polar_angles),
        );
        row.metrics.insert("ks_p".into(), json!(c.ks_p.value));
        row.metrics
            .insert("ks_statistic".into(), json!(c.ks_statistic));
        rows.push(row);
    }
    for l in report
        .lobes
        .iter()
        .filter(|l| l.sampler == name && l.precision == unit.precision)
    {
        let mut row = row(&format!("lobe-{}", l.target), l.meets_bound, l.gated);
        row.metrics.insert(
            "distinct_polar_angles".into(),
            json!(l.distinct_polar_angles),
        );
        row.metrics.insert("ks_p".into(), json!(l.ks_p.value));
        row.metrics
            .insert("ks_statistic".into(), json!(l.ks_statistic));
        rows.push(row);
    }
    rows
}
