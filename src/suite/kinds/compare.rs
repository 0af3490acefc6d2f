//! The `compare` check kind: two catalog samplers (`a`, `b`, each optionally `@f32` / `@f64`)
//! through the two-sample family ([`crate::checks::compare`]), `samples` directions of each,
//! from two streams of the unit. `expect = "same"` is the uniformity kinds' `accept` (every
//! row must hold), `"differ"` their `reject` (some row of the unit must reject).
//!
//! Tests: `family` (the default: chi-square homogeneity, harmonics, marginals), `serial`
//! (the serial tests of each stream, which a uniformity check of the sampler already runs),
//! `equivalence:E` (the equivalence row gated on `tv_upper < E`) and `cost` (an informational
//! `cost` row: both samplers timed side by side in the timing kind's rounds, ns per sample,
//! uniforms per sample and B's speed-up, with the one line that says it).
//!
//! Rows: every test run (`<partition>-chi2`, `harmonics-*`, `ks-*`, `ad-*`, and with `serial`
//! `a:serial-*`, `b:serial-*`), each a p-value row in the run's Holm family; `vectors`
//! (finite and unit in both samples, a bound); and `equivalence`, informational
//! (`metrics.gate = false`): the total variation bound on `cube:4` at confidence
//! `1 - alpha` (`tv_upper`, `tv_observed`, `tv_resolution`), the density ratio bound
//! (`ratio_upper`, `ratio_observed`) and the cells (`cells`, `empty_cells`).

use crate::checks::compare::{
    cost_side_by_side, ComparisonFamily, ComparisonResult, ComparisonSpec,
};
use crate::error::HatboxError;
use crate::real::Precision;
use crate::results::{CheckResult, Outcome};
use crate::samplers::{build, Sampler};
use crate::stats::vectors::norm_tolerance;
use crate::stats::TestOutcome;
use crate::suite::compare_pair::split_side;
use crate::suite::plan::{PlannedUnit, Subject};
use crate::suite::run::{CheckKind, RunContext, UnitOutput};
use crate::suite::test_spec::TestSpec;
use serde_json::json;
use std::time::Instant;

/// The compare kind.
pub struct CompareKind;

/// One side of a pair: the sampler built with the unit's parameters, and its precision.
type Side = (Box<dyn Sampler>, Precision);

/// The unit's two samplers, built (what `--dry-run` checks too).
pub fn samplers_of(unit: &PlannedUnit) -> Result<[Side; 2], HatboxError> {
    let Subject::Pair { a, b } = &unit.subject else {
        return Err(HatboxError::Invalid(format!(
            "unit {}: a compare unit needs a pair of samplers",
            unit.id
        )));
    };
    let side = |s: &String| -> Result<Side, HatboxError> {
        let (name, precision) = split_side(s).ok_or_else(|| {
            HatboxError::Invalid(format!(
                "unit {}: '{s}': expected NAME, NAME@f32 or NAME@f64",
                unit.id
            ))
        })?;
        Ok((
            build(name, &unit.params)?,
            precision.unwrap_or(unit.precision),
        ))
    };
    Ok([side(a)?, side(b)?])
}

fn test_row(unit: &PlannedUnit, t: &TestOutcome, seconds: f64, samples: u64) -> CheckResult {
    let mut row = unit.result(t.name());
    row.seconds = seconds;
    row.samples = samples;
    match t {
        TestOutcome::Ran(s) => {
            row.statistic = Some(s.statistic);
            row.dof = s.dof;
            row.p_value = Some(s.p_value.value);
            row.p_value_is_bound = s.p_value.is_upper_bound;
            row.metrics.extend(s.metrics.clone());
        }
        TestOutcome::Skipped(s) => row.skip(s.reason.clone()),
    }
    row
}

fn vectors_row(
    unit: &PlannedUnit,
    r: &ComparisonResult,
    precisions: [Precision; 2],
) -> CheckResult {
    let mut row = unit.result("vectors");
    let passed = r.vectors_a.passed() && r.vectors_b.passed();
    row.outcome = if passed {
        Outcome::Accept
    } else {
        Outcome::Reject
    };
    row.threshold = Some(norm_tolerance(precisions[0]).max(norm_tolerance(precisions[1])));
    let m = &mut row.metrics;
    m.insert(
        "vectors_a".into(),
        serde_json::to_value(&r.vectors_a).unwrap_or_default(),
    );
    m.insert(
        "vectors_b".into(),
        serde_json::to_value(&r.vectors_b).unwrap_or_default(),
    );
    let mut failures: Vec<String> = r
        .vectors_a
        .failures()
        .into_iter()
        .map(|f| format!("A: {f}"))
        .collect();
    failures.extend(
        r.vectors_b
            .failures()
            .into_iter()
            .map(|f| format!("B: {f}")),
    );
    if !failures.is_empty() {
        m.insert("failures".into(), json!(failures));
    }
    row
}

impl CheckKind for CompareKind {
    fn kind(&self) -> &'static str {
        "compare"
    }

    fn run(&self, unit: &PlannedUnit, ctx: &RunContext) -> Result<UnitOutput, HatboxError> {
        let start = Instant::now();
        let [(a, pa), (b, pb)] = samplers_of(unit)?;
        let mut spec = ComparisonSpec::default_for(unit.samples);
        // The serial tests are each stream's own property, which a uniformity check of the
        // sampler already tests: only on request.
        spec.serial = unit.tests.contains(&TestSpec::Named("serial"));
        let key = format!("compare-family:{spec:?}");
        let family: std::sync::Arc<ComparisonFamily> =
            ctx.cached(&key, || ComparisonFamily::new(spec.clone()))?;
        let n = unit.samples;
        let (sa, sb) = rayon::join(
            || family.summarize_sampler(a.as_ref(), pa, n, ctx.seed(), unit.stream),
            || family.summarize_sampler(b.as_ref(), pb, n, ctx.seed(), unit.stream ^ 0x0005_eedb),
        );
        ctx.advance(n);
        let result = family.compare(&sa, &sb, ctx.alpha())?;
        let seconds = start.elapsed().as_secs_f64();
        let mut rows: Vec<CheckResult> = result
            .tests
            .iter()
            .map(|t| test_row(unit, t, seconds, 2 * n))
            .collect();
        rows.push(vectors_row(unit, &result, [pa, pb]));
        rows.push(equivalence_row(unit, &result, 2 * n));
        if unit.tests.contains(&TestSpec::Named("cost")) {
            rows.push(cost_row(
                unit,
                [(a.as_ref(), pa), (b.as_ref(), pb)],
                ctx.seed(),
            )?);
        }
        Ok(UnitOutput {
            results: rows,
            ..UnitOutput::default()
        })
    }
}

/// The `equivalence` row: the total variation bound between A and B on the equivalence
/// partition. Informational, unless the unit lists `equivalence:E`: then it is a figure held
/// to E, accepted when the upper confidence bound is below E (so "same" can be gated on "the
/// variants differ by less than E", the claim a refactor needs).
fn equivalence_row(unit: &PlannedUnit, result: &ComparisonResult, samples: u64) -> CheckResult {
    let mut eq = unit.result("equivalence");
    eq.samples = samples;
    eq.metrics.extend(result.equivalence.metrics());
    match unit.tests.iter().find_map(TestSpec::epsilon) {
        Some(epsilon) => {
            eq.threshold = Some(epsilon);
            eq.outcome = if result.equivalence.tv_upper < epsilon {
                Outcome::Accept
            } else {
                Outcome::Reject
            };
        }
        None => {
            eq.outcome = Outcome::Accept;
            eq.set_informational();
        }
    }
    eq
}

/// The informational `cost` row: A and B timed side by side ([`cost_side_by_side`], each in
/// its own rounds against the two-uniform baseline, so a load change between them cancels),
/// when both run in one precision; a skipped row otherwise (an f32 time says nothing about an
/// f64 one).
fn cost_row(
    unit: &PlannedUnit,
    [(a, pa), (b, pb)]: [(&dyn Sampler, Precision); 2],
    seed: u64,
) -> Result<CheckResult, HatboxError> {
    let mut row = unit.result("cost");
    row.outcome = Outcome::Accept;
    row.set_informational();
    if pa != pb {
        row.skip(format!(
            "A runs in {} and B in {}: their times are not comparable",
            pa.name(),
            pb.name()
        ));
        return Ok(row);
    }
    let start = Instant::now();
    let c = cost_side_by_side(a, b, pa, unit.samples.clamp(1 << 16, 1 << 21), seed)?;
    row.seconds = start.elapsed().as_secs_f64();
    let m = &mut row.metrics;
    m.insert("summary".into(), json!(c.one_line()));
    m.insert("a_ns_per_sample".into(), json!(c.a.ns_per_sample.median));
    m.insert("b_ns_per_sample".into(), json!(c.b.ns_per_sample.median));
    m.insert("b_speedup".into(), json!(c.b_speedup));
    m.insert(
        "a_uniforms_per_sample".into(),
        json!(c.a.uniforms_per_sample),
    );
    m.insert(
        "b_uniforms_per_sample".into(),
        json!(c.b.uniforms_per_sample),
    );
    Ok(row)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::results::Expect;
    use crate::samplers::SamplerParams;
    use crate::suite::Kind;

    fn unit(a: &str, b: &str, tests: &[&'static str], expect: Expect) -> PlannedUnit {
        let id = format!("compare/{a}-vs-{b}/f64");
        PlannedUnit {
            stream: crate::rng::stream_id(&id),
            id,
            check_id: "compare".into(),
            kind: Kind::Compare,
            subject: Subject::Pair {
                a: a.into(),
                b: b.into(),
            },
            precision: Precision::F64,
            samples: 50_000,
            tests: tests.iter().map(|t| TestSpec::Named(t)).collect(),
            params: SamplerParams::default(),
            expect,
            envmap: Default::default(),
            estimate_seconds: 0.0,
        }
    }

    #[test]
    fn rows_are_the_family_a_vectors_row_and_an_informational_equivalence_row() {
        let ctx = RunContext::standalone(1, 1e-3);
        let u = unit("marsaglia@f32", "gaussian", &["family"], Expect::Accept);
        let out = CompareKind.run(&u, &ctx).unwrap();
        let tests: Vec<&str> = out.results.iter().map(|r| r.test.as_str()).collect();
        assert_eq!(tests.len(), 15, "{tests:?}");
        assert!(!tests.iter().any(|t| t.contains("serial")));
        assert_eq!(tests[13..], ["vectors", "equivalence"]);
        let eq = &out.results[14];
        assert!(eq.is_informational());
        assert!(eq.metrics["tv_upper"].as_f64().unwrap() > 0.0);
        assert!(out.results[..13].iter().all(|r| r.p_value.is_some()));
        let u = unit(
            "marsaglia",
            "gaussian",
            &["family", "serial"],
            Expect::Accept,
        );
        let out = CompareKind.run(&u, &ctx).unwrap();
        assert_eq!(out.results.len(), 19);
        let u = unit("marsaglia@f16", "gaussian", &["family"], Expect::Accept);
        assert!(CompareKind.run(&u, &ctx).is_err());
    }

    #[test]
    fn cost_is_an_informational_row_in_one_precision_and_skipped_across_two() {
        let ctx = RunContext::standalone(1, 1e-3);
        let cost = |a: &str, b: &str| {
            let u = unit(a, b, &["family", "cost"], Expect::Accept);
            let out = CompareKind.run(&u, &ctx).unwrap();
            out.results
                .into_iter()
                .find(|r| r.test == "cost")
                .expect("a cost row")
        };
        let same = cost("marsaglia", "cube-rejection");
        assert!(same.is_informational());
        let speedup = same.metrics["b_speedup"].as_f64().unwrap();
        assert!(speedup.is_finite() && speedup > 0.0, "{speedup}");
        // Cube rejection draws 3 / (pi / 6) = 5.73 uniforms a sample, Marsaglia 2 / (pi / 4).
        let ub = same.metrics["b_uniforms_per_sample"].as_f64().unwrap();
        assert!((ub - 18.0 / std::f64::consts::PI).abs() < 1e-9, "{ub}");
        assert!(same.metrics["summary"]
            .as_str()
            .unwrap()
            .contains("uniforms per sample"));
        let across = cost("marsaglia@f32", "marsaglia@f64");
        assert!(across
            .skip_reason()
            .is_some_and(|r| r.contains("not comparable")));
    }

    #[test]
    fn equivalence_gates_on_the_certified_total_variation_when_asked() {
        let ctx = RunContext::standalone(1, 1e-3);
        let with = |spec: &str| {
            let mut u = unit("marsaglia", "gaussian", &["family"], Expect::Accept);
            u.tests
                .push(TestSpec::parse(Kind::Compare, spec).expect("parses"));
            let out = CompareKind.run(&u, &ctx).unwrap();
            out.results
                .into_iter()
                .find(|r| r.test == "equivalence")
                .expect("an equivalence row")
        };
        // Any total variation is at most 1: E = 0.9 is certified whatever the samples.
        let loose = with("equivalence:0.9");
        assert!(!loose.is_informational());
        assert_eq!(loose.threshold, Some(0.9));
        assert_eq!(loose.outcome, Outcome::Accept);
        // The bound can never fall below the resolution of 5e4 samples a side (about 0.05 on
        // cube:4's 96 cells), so E = 1e-4 cannot be certified: the row rejects.
        let tight = with("equivalence:0.0001");
        let resolution = tight.metrics["tv_resolution"].as_f64().unwrap();
        assert!(resolution > 1e-4, "{resolution}");
        assert_eq!(tight.outcome, Outcome::Reject);
        for bad in [
            "equivalence:0",
            "equivalence:1.5",
            "equivalence:x",
            "equivalance:0.1",
        ] {
            assert!(TestSpec::parse(Kind::Compare, bad).is_err(), "{bad}");
        }
    }
}
