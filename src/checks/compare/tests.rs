use super::*;
use crate::rng::stream_id;
use crate::samplers::{build, SamplerParams};

fn summary(family: &ComparisonFamily, name: &str, n: u64, seed: u64) -> StreamSummary {
    let s = build(name, &SamplerParams::default()).unwrap();
    family.summarize_sampler(s.as_ref(), Precision::F64, n, seed, stream_id(name))
}

#[test]
fn two_correct_samplers_hold_and_the_bounds_certify_a_small_epsilon() {
    let n = 200_000;
    let family = ComparisonFamily::new(ComparisonSpec::default_for(n)).unwrap();
    let a = summary(&family, "equal-area-cylindrical", n, 1);
    let b = summary(&family, "marsaglia", n + 12_345, 2);
    let result = family.compare(&a, &b, 1e-3).unwrap();
    let v = result.verdict(1e-3);
    assert!(v.passed, "{}", v.one_line());
    // Every test ran: 4 partitions, 5 harmonic, 4 marginal, 2 x 2 serial.
    assert_eq!(v.rows.len(), 17, "{:?}", v.skipped);
    assert_eq!((result.n_a, result.n_b), (n, n + 12_345));
    let e = &result.equivalence;
    assert_eq!(e.cells, 96);
    assert!(e.tv_upper < 0.05 && e.tv_upper >= e.tv_resolution, "{e:?}");
    assert!(e.ratio_upper > 1.0 && e.ratio_upper < 1.4, "{e:?}");
}

#[test]
fn a_defect_against_its_correct_sampler_fails() {
    let n = 200_000;
    let family = ComparisonFamily::new(ComparisonSpec::default_for(n)).unwrap();
    let a = summary(&family, "equal-area-cylindrical", n, 3);
    let b = summary(&family, "mutant:phi-short", n, 4);
    let v = family.compare(&a, &b, 1e-3).unwrap().verdict(1e-3);
    assert!(!v.passed && !v.inconclusive, "{}", v.one_line());
    let rejected: Vec<&str> = v
        .rows
        .iter()
        .filter(|r| r.rejected)
        .map(|r| r.name.as_str())
        .collect();
    assert!(rejected.contains(&"ks-phi"), "{rejected:?}");
    // Same seed and stream: the same directions, so the same statistics.
    let again = summary(&family, "equal-area-cylindrical", n, 3);
    assert_eq!(again, a);
}

#[test]
fn a_non_unit_vector_fails_and_too_few_directions_are_inconclusive() {
    let family = ComparisonFamily::new(ComparisonSpec::default_for(1000)).unwrap();
    let a = summary(&family, "equal-area-cylindrical", 1000, 5);
    let b = summary(&family, "mutant:non-unit", 1000, 6);
    let v = family.compare(&a, &b, 1e-3).unwrap().verdict(1e-3);
    assert!(!v.passed && !v.inconclusive);
    assert!(
        v.vector_failures.iter().any(|f| f.starts_with("B: ")),
        "{v:?}"
    );
    let c = summary(&family, "equal-area-cylindrical", 50, 7);
    let v = family.compare(&a, &c, 1e-3).unwrap().verdict(1e-3);
    assert!(v.inconclusive, "{}", v.one_line());
}

#[test]
fn a_bad_axis_or_partition_is_an_error() {
    let mut spec = ComparisonSpec::default_for(1000);
    spec.axis = [0.0, 0.0, 0.0];
    assert!(ComparisonFamily::new(spec).is_err());
    let mut spec = ComparisonSpec::default_for(1000);
    spec.partitions = vec!["cube:x".into()];
    assert!(ComparisonFamily::new(spec).is_err());
}

#[test]
fn cost_names_both_samplers_and_their_uniforms() {
    let a = build("cube-rejection", &SamplerParams::default()).unwrap();
    let b = build("equal-area-cylindrical", &SamplerParams::default()).unwrap();
    let c = cost_side_by_side(a.as_ref(), b.as_ref(), Precision::F64, 1 << 12, 1).unwrap();
    assert_eq!(c.a.sampler, "cube-rejection");
    assert!((c.a.uniforms_per_sample - 18.0 / std::f64::consts::PI).abs() < 1e-9);
    assert_eq!(c.b.uniforms_per_sample, 2.0);
    assert!(c.b_speedup.is_finite() && c.b_speedup > 0.0);
    assert!(c.one_line().contains("uniforms per sample"));
}

#[test]
fn cells_fitted_to_the_pooled_sample_resolve_a_narrow_lobe() {
    // vMF of width 0.01 rad: the fixed partitions put it in one or two cells and skip; rings
    // of equal pooled count see a 10% change of kappa, and hold for the same law.
    let n = 20_000;
    let mut spec = ComparisonSpec::default_for(n);
    spec.pooled_rings = Some((16, 4));
    let family = ComparisonFamily::new(spec).unwrap();
    let vmf = |kappa: f64, seed: u64| {
        let p = SamplerParams {
            kappa: Some(kappa),
            ..SamplerParams::default()
        };
        let s = build("vmf", &p).unwrap();
        family.summarize_sampler(s.as_ref(), Precision::F64, n, seed, stream_id("vmf"))
    };
    let (a, b, c) = (vmf(1e4, 1), vmf(1e4, 2), vmf(1.1e4, 3));
    let p = |x: &StreamSummary, y: &StreamSummary| {
        let r = family.compare(x, y, 1e-3).unwrap();
        let t = r
            .tests
            .iter()
            .find(|t| t.name() == "pooled-rings-16x4-chi2")
            .unwrap();
        t.p_value().unwrap().value
    };
    assert!(p(&a, &b) > 1e-3, "{}", p(&a, &b));
    assert!(p(&a, &c) < 1e-6, "{}", p(&a, &c));
    // Marginals not all kept: skipped, never run on part of the data.
    let mut spec = ComparisonSpec::default_for(n);
    spec.pooled_rings = Some((16, 4));
    spec.marginal_cap = 1000;
    let capped = ComparisonFamily::new(spec).unwrap();
    let s = build("marsaglia", &SamplerParams::default()).unwrap();
    let x = capped.summarize_sampler(s.as_ref(), Precision::F64, 5000, 1, 1);
    let r = capped.compare(&x, &x, 1e-3).unwrap();
    assert!(matches!(&r.tests[4], TestOutcome::Skipped(s) if s.name == "pooled-rings-16x4-chi2"));
}
