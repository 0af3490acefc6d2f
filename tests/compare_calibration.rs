//! Calibration and power of the two-sample family (`hatbox::checks::compare`).
//!
//! Calibration: `REPEATS` independent pairs of correct streams (A: three normalised Gaussians,
//! B: the equal-area cylindrical map, unequal sizes), whose laws are the same; for every test
//! of the family (with the cells fitted to the pooled sample) the `REPEATS` p-values must pass a KS test against U(0, 1) at level
//! `1e-3 / tests` (Bonferroni over the family's tests) and fall below 0.01 a number of times
//! inside the 99.9% interval of Binomial(REPEATS, 0.01). Fixed seeds: deterministic.
//!
//! Power: each catalog defect against its correct sampler is rejected by the family at a
//! stated sample count, and the test that sees it is named.

mod calibration_support;

use hatbox::checks::compare::{ComparisonFamily, ComparisonSpec, StreamSummary};
use hatbox::real::Precision;
use hatbox::rng::stream_id;
use hatbox::samplers::{build, SamplerParams};
use hatbox::stats::TestOutcome;
use rayon::prelude::*;

const REPEATS: u64 = 1000;

fn summary(family: &ComparisonFamily, name: &str, n: u64, seed: u64, which: &str) -> StreamSummary {
    let s = build(name, &SamplerParams::default()).unwrap();
    let stream = stream_id(&format!("calibration/{which}/{name}"));
    family.summarize_sampler(s.as_ref(), Precision::F64, n, seed, stream)
}

fn calibration(n_a: u64, n_b: u64) {
    let mut spec = ComparisonSpec::default_for(n_a.min(n_b));
    // Cells fitted to the pooled sample too: their level rests on the exchangeability
    // argument of `stats::two_sample::pooled_rings`, which this measures.
    spec.pooled_rings = Some((8, 4));
    let family = ComparisonFamily::new(spec).unwrap();
    let runs: Vec<Vec<TestOutcome>> = (0..REPEATS)
        .into_par_iter()
        .map(|r| {
            let a = summary(&family, "gaussian", n_a, 1000 + r, "a");
            let b = summary(&family, "equal-area-cylindrical", n_b, 5000 + r, "b");
            family.compare(&a, &b, 1e-3).unwrap().tests
        })
        .collect();
    let tests = runs[0].len();
    assert_eq!(tests, 18);
    for k in 0..tests {
        let name = runs[0][k].name().to_string();
        let p: Vec<f64> = runs
            .iter()
            .map(|t| match &t[k] {
                TestOutcome::Ran(s) => s.p_value.value,
                TestOutcome::Skipped(s) => panic!("{name}: {}", s.reason),
            })
            .collect();
        calibration_support::assert_uniform_p_values(
            &format!("{name} n_a={n_a} n_b={n_b}"),
            &p,
            1e-3 / tests as f64,
        );
    }
}

#[test]
fn every_two_sample_test_is_calibrated_with_unequal_sizes() {
    calibration(4000, 7000);
}

/// The smallest `n = 2^k` (each sample) at which the family rejects `defect` against
/// `correct` at alpha 1e-3, and the tests that rejected there.
fn samples_to_reject(correct: &str, defect: &str, max_log2: u32) -> Option<(u64, Vec<String>)> {
    (10..=max_log2).map(|k| 1u64 << k).find_map(|n| {
        let family = ComparisonFamily::new(ComparisonSpec::default_for(n)).unwrap();
        let a = summary(&family, correct, n, 7, "a");
        let b = summary(&family, defect, n, 8, "b");
        let v = family.compare(&a, &b, 1e-3).unwrap().verdict(1e-3);
        let rejected: Vec<String> = v
            .rows
            .iter()
            .filter(|r| r.rejected)
            .map(|r| r.name.clone())
            .collect();
        (!rejected.is_empty() || !v.vector_failures.is_empty()).then_some((n, rejected))
    })
}

#[test]
fn catalog_defects_are_told_from_their_correct_sampler() {
    // (correct, defect, largest n tried, a test that must be among the rejecting ones).
    let cases = [
        ("equal-area-cylindrical", "lat-long-naive", 12, "ks-w"),
        (
            "equal-area-cylindrical",
            "mutant:hemisphere-only",
            12,
            "ks-w",
        ),
        ("equal-area-cylindrical", "mutant:phi-short", 16, "ad-phi"),
        (
            "cube-rejection",
            "mutant:cube-no-rejection",
            18,
            "harmonics-4",
        ),
        ("equal-area-cylindrical", "mutant:pole-bias", 20, "ad-w"),
    ];
    for (correct, defect, max_log2, must) in cases {
        let found = samples_to_reject(correct, defect, max_log2);
        eprintln!("{correct} vs {defect}: {found:?}");
        let Some((n, rejected)) = found else {
            panic!("{defect} not told from {correct} by n = 2^{max_log2}");
        };
        assert!(
            rejected.iter().any(|r| r == must),
            "{defect} at n = {n}: {must} not among {rejected:?}"
        );
    }
}
