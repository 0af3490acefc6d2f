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

#[test]
fn cosine_sampling_of_cos_theta_has_zero_variance_and_uniform_its_closed_form() {
    // f = cos theta on the upper hemisphere. Uniform hemisphere, p = 1 / (2 pi): f / p =
    // 2 pi U with U = cos theta ~ U(0, 1), mean pi, variance 4 pi^2 / 12 = pi^2 / 3, and the
    // variance estimate's standard error (2 pi)^2 sqrt((1/80 - 1/144) / n) (U's fourth central
    // moment is 1/80). Cosine hemisphere, p = cos theta / pi: f / p = pi exactly.
    use std::f64::consts::PI;
    let n: u64 = 1 << 20;
    let a = build("hemisphere", &SamplerParams::default()).unwrap();
    let b = build("cosine-hemisphere", &SamplerParams::default()).unwrap();
    let report = Comparison::new()
        .samples(n)
        .timed(1 << 16)
        .integrand(|d| d[2].max(0.0))
        .run(a.as_ref(), b.as_ref())
        .unwrap();
    let e = report.efficiency.as_ref().expect("an integrand was given");
    let nf = n as f64;
    let se_var = (2.0 * PI).powi(2) * ((1.0 / 80.0 - 1.0 / 144.0) / nf).sqrt();
    // 5 standard errors: a two-sided normal tail of 5.7e-7.
    assert!((e.a.variance - PI * PI / 3.0).abs() < 5.0 * se_var, "{e:?}");
    assert!(
        (e.a.variance_standard_error / se_var - 1.0).abs() < 0.05,
        "{e:?}"
    );
    assert!(
        (e.a.mean - PI).abs() < 5.0 * (PI * PI / 3.0 / nf).sqrt(),
        "{e:?}"
    );
    assert!(
        e.b.variance < 1e-24 && (e.b.mean - PI).abs() < 1e-12,
        "{e:?}"
    );
    let s = report.summary();
    assert!(s.starts_with("B differs in distribution from A"), "{s}");
    assert!(
        s.contains("infinitely more efficient than A (zero variance)"),
        "{s}"
    );
    // A sampler without a density is an error, not a number.
    let none = build("mutant:shared-uniform", &SamplerParams::default()).unwrap();
    let err = Comparison::new()
        .samples(1 << 12)
        .integrand(|d| d[2].max(0.0))
        .run(a.as_ref(), none.as_ref());
    assert!(err.is_err());
}

#[test]
fn equal_samplers_with_an_integrand_say_so_in_one_line() {
    let a = build("equal-area-cylindrical", &SamplerParams::default()).unwrap();
    let b = build("equal-area-cylindrical-fast", &SamplerParams::default()).unwrap();
    let report = Comparison::new()
        .samples(1 << 18)
        .integrand(|d| 1.0 + d[2])
        .run(a.as_ref(), b.as_ref())
        .unwrap();
    let s = report.summary();
    assert!(s.starts_with("B is equal in distribution to A"), "{s}");
    assert!(
        s.contains("more efficient than A") || s.contains("less efficient than A"),
        "{s}"
    );
    let e = report.efficiency.unwrap();
    // Uniform sphere, f = 1 + z: f / p = 4 pi (1 + z), variance 16 pi^2 / 3.
    let v = 16.0 * std::f64::consts::PI.powi(2) / 3.0;
    assert!(
        (e.a.variance - v).abs() < 5.0 * e.a.variance_standard_error,
        "{e:?}"
    );
    assert!(
        (e.b.variance - v).abs() < 5.0 * e.b.variance_standard_error,
        "{e:?}"
    );
}
