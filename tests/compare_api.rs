//! The two-sample Rust API, `hatbox::api::Comparison`, as a renderer's own test would call it.

use hatbox::api::Comparison;
use hatbox::rng::uniform_f64;
use hatbox::samplers::{build, SamplerParams};

#[test]
fn catalog_samplers_equal_in_law_pass_certify_and_are_timed() {
    let a = build("equal-area-cylindrical", &SamplerParams::default()).unwrap();
    let b = build("equal-area-cylindrical-fast", &SamplerParams::default()).unwrap();
    let report = Comparison::new()
        .samples(1 << 18)
        .timed(1 << 16)
        .run(a.as_ref(), b.as_ref())
        .unwrap();
    assert!(report.passed(), "{}", report.one_line());
    let e = &report.result.equivalence;
    assert!(report.certifies(e.tv_upper * 1.0001) && !report.certifies(e.tv_resolution));
    let cost = report.cost.as_ref().unwrap();
    assert_eq!(cost.b.sampler, "equal-area-cylindrical-fast");
    assert!(report.one_line().contains("uniforms per sample"));
}

#[test]
fn closures_of_different_laws_are_told_apart_and_bad_alpha_is_an_error() {
    let archimedes = |v: f64, u: f64| {
        let z = 2.0 * v - 1.0;
        let r = (1.0 - z * z).max(0.0).sqrt();
        let phi = std::f64::consts::TAU * u;
        [r * phi.cos(), r * phi.sin(), z]
    };
    let report = Comparison::new()
        .samples_each(100_000, 80_000)
        .run_f64(
            |rng| archimedes(uniform_f64(rng), uniform_f64(rng)),
            // theta = pi v: the naive lat-long map.
            |rng| {
                let t = std::f64::consts::PI * uniform_f64(rng);
                archimedes(0.5 * (1.0 + t.cos()), uniform_f64(rng))
            },
        )
        .unwrap();
    assert!(!report.passed());
    assert_eq!((report.result.n_a, report.result.n_b), (100_000, 80_000));
    let a = build("marsaglia", &SamplerParams::default()).unwrap();
    assert!(Comparison::new()
        .alpha(1.5)
        .run(a.as_ref(), a.as_ref())
        .is_err());
}
