//! The `timing` check kind: one sampler in one float type timed by
//! [`crate::checks::timing`], one row per form (`batch`, `single`), an `acceptance` row for
//! the rejection samplers, and a bar chart of ns per sample with the spread.
//!
//! Rows `batch` and `single` carry `ns_per_sample` (median over the timed batches),
//! `ns_per_sample_lo` / `_hi` (its quartiles), `ratio_to_rng` and `ratio_to_rand_distr`
//! (medians of same-round ratios, with `_lo` / `_hi`), the baselines' own
//! `rng_ns_per_sample` and `rand_distr_ns_per_sample`, `uniforms_per_sample`, `batch_len`,
//! `batches`; they are informational (`metrics.gate = false`): a time measured on a shared
//! machine is not a gate. The `acceptance` row (cube-rejection, marsaglia) is a statistical
//! figure and does gate: `acceptance`, `acceptance_lo`, `acceptance_hi` (the 99.9% Wilson
//! interval), `acceptance_exact`, `trials`; its outcome is `accept` when the exact rate lies
//! in the interval, and `threshold` is the interval's miss probability, 1e-3.
//!
//! Units run one after the other; the kind times on the calling thread only, so nothing else
//! of the run competes with it.

use crate::checks::timing::{acceptance, time_sampler, Acceptance, Form, TimingConfig, TimingData};
use crate::error::HatboxError;
use crate::figures::{Artifact, Bar, BarChart, Plot};
use crate::results::{CheckResult, Outcome};
use crate::samplers::build;
use crate::suite::evidence::Figures;
use crate::suite::plan::PlannedUnit;
use crate::suite::run::{CheckKind, RunContext, UnitOutput};
use crate::suite::test_spec::TestSpec;
use serde_json::json;
use std::time::Instant;

/// The timing kind.
pub struct TimingKind;

fn form_of(t: &TestSpec) -> Option<Form> {
    match t {
        TestSpec::Named("batch") => Some(Form::Batch),
        TestSpec::Named("single") => Some(Form::Single),
        _ => None,
    }
}

fn bar(label: String, s: &crate::checks::timing::Spread) -> Bar {
    Bar {
        label,
        value: s.median,
        low: Some(s.lo),
        high: Some(s.hi),
    }
}

fn timing_row(unit: &PlannedUnit, d: &TimingData, seconds: f64) -> CheckResult {
    let mut row = unit.result(d.form);
    row.seconds = seconds;
    row.samples = (d.batch_len * d.batches) as u64;
    row.outcome = Outcome::Accept;
    row.set_informational();
    let m = &mut row.metrics;
    m.insert("ns_per_sample".into(), json!(d.ns_per_sample.median));
    m.insert("ns_per_sample_lo".into(), json!(d.ns_per_sample.lo));
    m.insert("ns_per_sample_hi".into(), json!(d.ns_per_sample.hi));
    m.insert("ratio_to_rng".into(), json!(d.ratio_to_rng.median));
    m.insert("ratio_to_rng_lo".into(), json!(d.ratio_to_rng.lo));
    m.insert("ratio_to_rng_hi".into(), json!(d.ratio_to_rng.hi));
    m.insert(
        "ratio_to_rand_distr".into(),
        json!(d.ratio_to_rand_distr.median),
    );
    m.insert(
        "ratio_to_rand_distr_lo".into(),
        json!(d.ratio_to_rand_distr.lo),
    );
    m.insert(
        "ratio_to_rand_distr_hi".into(),
        json!(d.ratio_to_rand_distr.hi),
    );
    m.insert(
        "rng_ns_per_sample".into(),
        json!(d.rng_ns_per_sample.median),
    );
    m.insert(
        "rand_distr_ns_per_sample".into(),
        json!(d.rand_distr_ns_per_sample.median),
    );
    m.insert("uniforms_per_sample".into(), json!(d.uniforms_per_sample));
    m.insert("batch_len".into(), json!(d.batch_len));
    m.insert("batches".into(), json!(d.batches));
    row
}

impl CheckKind for TimingKind {
    fn kind(&self) -> &'static str {
        "timing"
    }

    fn run(&self, unit: &PlannedUnit, ctx: &RunContext) -> Result<UnitOutput, HatboxError> {
        let name = unit
            .subject
            .sampler()
            .ok_or_else(|| HatboxError::Invalid(format!("unit {}: no sampler", unit.id)))?;
        let sampler = build(name, &unit.params)?;
        let config = TimingConfig::for_samples(unit.samples);
        let forms: Vec<Form> = unit.tests.iter().filter_map(form_of).collect();
        let share = forms.len().max(1) as u64;
        let progress = |n: u64| ctx.advance(n / share);
        let mut rows = Vec::new();
        let mut bars = Vec::new();
        let mut figures = Vec::new();
        let precision = unit.precision.name();
        for (i, form) in forms.iter().enumerate() {
            let start = Instant::now();
            let mut rngs = std::array::from_fn(|k| ctx.chunk_rng(unit, (3 * i + k) as u64));
            let d = time_sampler(
                sampler.as_ref(),
                unit.precision,
                *form,
                &config,
                &mut rngs,
                &progress,
            )?;
            let row = timing_row(unit, &d, start.elapsed().as_secs_f64());
            figures.push((row.id.clone(), Figures::Timing(d.clone())));
            rows.push(row);
            bars.push(bar(format!("{name} {}", form.name()), &d.ns_per_sample));
            if i == 0 {
                bars.push(bar(
                    format!("two uniforms ({precision})"),
                    &d.rng_ns_per_sample,
                ));
                bars.push(bar(
                    "rand_distr UnitSphere".to_string(),
                    &d.rand_distr_ns_per_sample,
                ));
            }
        }
        let start = Instant::now();
        let mut rng = ctx.chunk_rng(unit, 3 * forms.len() as u64);
        if let Some(a) = acceptance(sampler.as_ref(), unit.precision, unit.samples, &mut rng)? {
            let row = acceptance_row(unit, &a, start.elapsed().as_secs_f64());
            figures.push((row.id.clone(), Figures::Acceptance(a)));
            rows.push(row);
        }
        let artifacts = if bars.is_empty() {
            Vec::new()
        } else {
            vec![timing_chart(name, precision, &config, bars)]
        };
        Ok(UnitOutput {
            results: rows,
            artifacts,
            figures,
        })
    }
}

/// The `acceptance` row of a rejection sampler: a statistical figure that gates, accepted
/// when the exact rate lies in the measured Wilson interval.
fn acceptance_row(unit: &PlannedUnit, a: &Acceptance, seconds: f64) -> CheckResult {
    let mut row = unit.result("acceptance");
    row.seconds = seconds;
    row.threshold = Some(1.0 - a.level);
    row.outcome = if a.contains_exact() {
        Outcome::Accept
    } else {
        Outcome::Reject
    };
    let m = &mut row.metrics;
    m.insert("acceptance".into(), json!(a.rate));
    m.insert("acceptance_lo".into(), json!(a.lo));
    m.insert("acceptance_hi".into(), json!(a.hi));
    m.insert("acceptance_exact".into(), json!(a.exact));
    m.insert("acceptance_level".into(), json!(a.level));
    m.insert("trials".into(), json!(a.trials));
    m.insert(
        "trials_per_sample".into(),
        json!(a.trials as f64 / a.samples.max(1) as f64),
    );
    row
}

/// The bar chart of ns per sample beside the two baselines of the same rounds.
fn timing_chart(name: &str, precision: &str, config: &TimingConfig, bars: Vec<Bar>) -> Artifact {
    Artifact {
        name: "timing".into(),
        caption: format!(
            "{name} ({precision}): ns per sample, median of {} batches of {} with the \
             interquartile range, beside the two-uniform baseline and rand_distr's \
             UnitSphere timed in the same rounds",
            config.batches, config.batch_len
        ),
        plot: Plot::Bars(BarChart {
            title: format!("{name} ({precision}): time per sample"),
            y_label: "ns per sample".into(),
            bars,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::real::Precision;
    use crate::results::Expect;
    use crate::samplers::SamplerParams;
    use crate::suite::plan::Subject;
    use crate::suite::Kind;

    fn unit(sampler: &str, tests: &[&'static str], samples: u64) -> PlannedUnit {
        let id = format!("timing/{sampler}/f64");
        PlannedUnit {
            stream: crate::rng::stream_id(&id),
            id,
            check_id: "timing".into(),
            kind: Kind::Timing,
            subject: Subject::Sampler(sampler.into()),
            precision: Precision::F64,
            samples,
            tests: tests.iter().map(|t| TestSpec::Named(t)).collect(),
            params: SamplerParams::default(),
            expect: Expect::Accept,
            envmap: Default::default(),
            estimate_seconds: 0.0,
        }
    }

    #[test]
    fn rows_carry_the_metrics_and_only_acceptance_gates() {
        let ctx = RunContext::standalone(1, 1e-3);
        let out = TimingKind
            .run(&unit("cube-rejection", &["batch", "single"], 1 << 15), &ctx)
            .unwrap();
        let tests: Vec<&str> = out.results.iter().map(|r| r.test.as_str()).collect();
        assert_eq!(tests, ["batch", "single", "acceptance"]);
        for r in &out.results[..2] {
            assert!(r.is_informational());
            for k in [
                "ns_per_sample",
                "ns_per_sample_lo",
                "ns_per_sample_hi",
                "ratio_to_rng",
                "ratio_to_rand_distr",
                "uniforms_per_sample",
            ] {
                let v = r.metrics.get(k).and_then(|v| v.as_f64());
                assert!(v.is_some_and(|v| v.is_finite() && v > 0.0), "{k}: {v:?}");
            }
        }
        let a = &out.results[2];
        assert!(!a.metrics.contains_key(crate::results::GATE));
        assert_eq!(a.outcome, Outcome::Accept, "{:?}", a.metrics);
        let lo = a.metrics["acceptance_lo"].as_f64().unwrap();
        let hi = a.metrics["acceptance_hi"].as_f64().unwrap();
        assert!(lo <= std::f64::consts::PI / 6.0 && std::f64::consts::PI / 6.0 <= hi);
        match &out.artifacts[0].plot {
            Plot::Bars(b) => assert_eq!(b.bars.len(), 4),
            p => panic!("{p:?}"),
        }
        // No acceptance row for a sampler without rejection.
        let out = TimingKind
            .run(
                &unit("equal-area-cylindrical-fast", &["batch"], 1 << 14),
                &ctx,
            )
            .unwrap();
        assert_eq!(out.results.len(), 1);
    }
}
