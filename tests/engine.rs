//! The uniformity engine: determinism across thread counts, vector failures as measured
//! failures, and the library API.

use hatbox::api::UniformityCheck;
use hatbox::checks::uniformity::{with_threads, FamilySpec, UniformityFamily};
use hatbox::real::Precision;
use hatbox::samplers::{build, SamplerParams};
use hatbox::targets::Target;

#[test]
fn results_are_bit_identical_for_1_2_and_8_threads() {
    let sampler = build("equal-area-cylindrical", &SamplerParams::default()).unwrap();
    let n = 300_000; // several chunks, with a short last one
    let family = UniformityFamily::new(FamilySpec::default_for(
        Target::UniformSphere,
        n,
        Precision::F32,
    ))
    .unwrap();
    let run = |t: usize| {
        let data = with_threads(Some(t), || {
            family.run_sampler(sampler.as_ref(), Precision::F32, n, 3, 11, &|_| {})
        })
        .unwrap();
        serde_json::to_string(&family.evaluate(data)).unwrap()
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one, run(8));
    assert!(one.contains("sobolev-4"));
}

#[test]
fn nan_and_non_unit_vectors_fail_with_counts_and_first_index() {
    let report = UniformityCheck::new(Target::UniformSphere)
        .samples(10_000)
        .run_f64(|rng| {
            let u = hatbox::rng::uniform_f64(rng);
            if u < 0.001 {
                [f64::NAN, 0.0, 1.0]
            } else if u < 0.002 {
                [0.0, 0.0, 1.5]
            } else {
                let z = 2.0 * hatbox::rng::uniform_f64(rng) - 1.0;
                let r = (1.0 - z * z).sqrt();
                let p = std::f64::consts::TAU * hatbox::rng::uniform_f64(rng);
                [r * p.cos(), r * p.sin(), z]
            }
        });
    assert!(!report.passed());
    let v = &report.result.vectors;
    assert!(v.non_finite > 0 && v.first_non_finite.is_some());
    assert!(v.non_unit > 0 && v.first_non_unit.is_some());
    assert!(
        report.one_line().contains("non-finite"),
        "{}",
        report.one_line()
    );
}

#[test]
fn api_accepts_a_correct_closure_and_rejects_a_biased_one() {
    let good = UniformityCheck::new(Target::UniformSphere)
        .samples(1 << 18)
        .run_f32(|rng| {
            let (u, v) = hatbox::rng::uniform_pair_f32(rng);
            hatbox::maps::EqualAreaCylindrical::forward(u, v)
        });
    assert!(good.passed(), "{}", good.one_line());
    let biased = UniformityCheck::new(Target::UniformSphere)
        .samples(1 << 18)
        .run_f64(|rng| {
            let (u, v) = (hatbox::rng::uniform_f64(rng), hatbox::rng::uniform_f64(rng));
            hatbox::maps::LatLong::forward(u, v)
        });
    assert!(!biased.passed());
}

#[test]
fn too_few_samples_skip_with_a_reason() {
    let it = (0..10).map(|i| {
        let z = -0.9 + 0.18 * i as f64;
        [(1.0 - z * z).sqrt(), 0.0, z]
    });
    let r = UniformityCheck::new(Target::UniformSphere)
        .samples(10)
        .run_iter(it, Precision::F64)
        .unwrap();
    assert!(r
        .verdict
        .skipped
        .iter()
        .any(|(n, why)| n == "sobolev" && why.contains("at least")));
    assert!(r.verdict.skipped.iter().any(|(n, _)| n.starts_with("ks-")));
}
