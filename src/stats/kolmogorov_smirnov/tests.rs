use super::*;

#[test]
fn two_sided_critical_values_from_published_tables() {
    // Two-sided critical values (Miller, JASA 51, 1956, table 1; reproduced in most
    // texts): P(D_n >= d) = alpha.
    let cases = [
        (1u64, 0.97500, 0.05),
        (2, 0.84189, 0.05),
        (5, 0.56328, 0.05),
        (10, 0.40925, 0.05),
        (20, 0.29408, 0.05),
        (30, 0.24170, 0.05),
        (10, 0.48893, 0.01),
        (20, 0.35241, 0.01),
    ];
    for (n, d, alpha) in cases {
        let p = ks_sf(n, d);
        assert!((p - alpha).abs() < 5e-4 * alpha, "n={n} d={d}: p={p}");
    }
}

#[test]
fn exact_values_against_high_precision_references() {
    // 1 - F_n(d) from the Durbin matrix evaluated in 50-digit arithmetic (mpmath).
    let cases = [
        (10u64, 0.274, 0.371520384543),
        (100, 0.1, 0.252692757006),
        (140, 0.05, 0.857648029766),
    ];
    for (n, d, want) in cases {
        let p = ks_sf(n, d);
        assert!((p / want - 1.0).abs() < 1e-9, "n={n} d={d}: {p} vs {want}");
    }
    // n = 1: P(D_1 >= d) = 2 (1 - d) for d >= 1/2, and 1 below.
    assert!((ks_sf(1, 0.8) - 0.4).abs() < 1e-14);
    assert_eq!(ks_sf(1, 0.4), 1.0);
}

#[test]
fn one_sided_doubling_agrees_with_the_exact_complement_at_the_switch() {
    // At p ~ 1e-3 both methods are valid; they must agree to far better than the switch
    // needs. (For n = 140 the high-precision reference is 8.650515951e-4.)
    for n in [10usize, 40, 100, 140] {
        let d = ((5e-4f64).ln() / (-2.0 * n as f64)).sqrt();
        let complement = 1.0 - ks_cdf_exact(n, d);
        let doubled = 2.0 * ln_smirnov_one_sided_sf(n as u64, d).exp();
        assert!(
            (doubled / complement - 1.0).abs() < 1e-9,
            "n={n}: {doubled} vs {complement}"
        );
    }
    let d = ((5e-4f64).ln() / -280.0).sqrt();
    assert!((ks_sf(140, d) / 8.650515951e-4 - 1.0).abs() < 1e-8);
}

#[test]
fn pelz_good_body_is_within_its_documented_error() {
    // Against the exact law (Durbin matrix) over the body, n d^2 < 2.2 ...
    for n in [141usize, 300] {
        for i in 1..=50 {
            let lambda = 0.2 + 0.026 * i as f64; // up to sqrt(2.2) = 1.48
            let d = lambda / (n as f64).sqrt();
            let exact = 1.0 - ks_cdf_exact(n, d);
            let p = ks_sf(n as u64, d);
            assert!((p - exact).abs() < 4e-6, "n={n} d={d}: {p} vs {exact}");
        }
    }
    // ... and against 30-digit references (mpmath Durbin) at lambda = 0.83.
    for (n, want) in [(141u64, 0.47500366), (300, 0.48149737), (1000, 0.48804923)] {
        let p = ks_sf(n, 0.83 / (n as f64).sqrt());
        assert!((p - want).abs() < 4e-6, "n={n}: {p} vs {want}");
    }
    // Stephens' modified statistic (the classic large-n shortcut) is 2000 times worse
    // here: 7e-3 off at n = 141.
    let (n, d) = (141.0f64, 0.83 / 141f64.sqrt());
    let stephens = kolmogorov_sf(d * (n.sqrt() + 0.12 + 0.11 / n.sqrt()));
    assert!((stephens - 0.47500366).abs() > 5e-3);
}

#[test]
fn large_n_tail_against_the_exact_one_sided_sum() {
    // References: 2 x the Birnbaum-Tingey sum in 30-digit arithmetic (mpmath).
    let cases = [
        (1000u64, 1e-3, 0.00095515362),
        (10_000, 1e-5, 9.8230128e-6),
        (100_000, 1e-8, 9.9314265e-9),
    ];
    for (n, target, want) in cases {
        let d = ((0.5f64 * target).ln() / (-2.0 * n as f64)).sqrt();
        let p = ks_sf(n, d);
        assert!((p / want - 1.0).abs() < 1e-6, "n={n}: {p} vs {want}");
        // The closed form used above 1e6 samples, checked here where the sum is known.
        let nf = n as f64;
        let approx = 2.0 * (-(6.0 * nf * d + 1.0).powi(2) / (18.0 * nf)).exp();
        let tol = if n >= 100_000 { 4e-4 } else { 4e-2 };
        assert!(
            (approx / want - 1.0).abs() < tol,
            "n={n}: {approx} vs {want}"
        );
    }
}

#[test]
fn limit_law_series_meet_at_the_switch() {
    // The theta-function and alternating forms are the same function.
    let below = kolmogorov_sf(1.0 - 1e-15);
    let above = kolmogorov_sf(1.0);
    assert!((below - above).abs() < 1e-14, "{below} {above}");
    // P(K > 1.3581) = 0.05 (the classic 5% point, 1.3581).
    assert!((kolmogorov_sf(1.358099) - 0.05).abs() < 1e-6);
}

/// The four-lane maxima give the one-pass values bit for bit, for every length's tail and
/// with values outside [0, 1] and NaN.
#[test]
fn the_lane_maxima_are_the_one_pass_maxima() {
    let one_pass = |sorted: &[f64]| {
        let n = sorted.len() as f64;
        let (mut dp, mut dm) = (0.0f64, 0.0f64);
        for (i, &v) in sorted.iter().enumerate() {
            let u = if v.is_nan() { 1.0 } else { v.clamp(0.0, 1.0) };
            dp = dp.max((i + 1) as f64 / n - u);
            dm = dm.max(u - i as f64 / n);
        }
        (dp.max(dm), dp, dm)
    };
    let mut rng = crate::rng::chunk_rng(11, 0, 0);
    let mut values: Vec<f64> = (0..10_007)
        .map(|_| rand::Rng::random::<f64>(&mut rng))
        .collect();
    values.extend([-0.5, 1.5, f64::NAN]);
    values.sort_by(f64::total_cmp);
    for len in (0..40).chain([1000, 10_007, values.len()]) {
        let (a, b) = (
            ks_statistic_sorted(&values[..len]),
            one_pass(&values[..len]),
        );
        assert_eq!(
            (a.0.to_bits(), a.1.to_bits(), a.2.to_bits()),
            (b.0.to_bits(), b.1.to_bits(), b.2.to_bits()),
            "n = {len}"
        );
    }
}

#[test]
fn statistic_and_support() {
    let mut v = vec![0.9, 0.1, 0.5, 0.3];
    let t = ks_uniform(&mut v);
    assert_eq!(v, vec![0.1, 0.3, 0.5, 0.9]);
    let t = t.ran().unwrap().clone();
    // D+ = max(0.25-0.1, 0.5-0.3, 0.75-0.5, 1-0.9) = 0.25; D- = max(0.1, 0.05, 0, 0.15)
    assert!((t.statistic - 0.25).abs() < 1e-15);
    assert!((t.metrics["d_minus"].as_f64().unwrap() - 0.15).abs() < 1e-15);
    let mut bad = vec![0.2, 1.5, f64::NAN, 0.4];
    let t = ks_uniform(&mut bad).ran().unwrap().clone();
    assert!(t.p_value.is_upper_bound);
    assert_eq!(t.metrics["outside_support"], json!(2));
    assert!(matches!(ks_uniform(&mut []), TestOutcome::Skipped(_)));
}

#[test]
fn far_tails_give_the_bound_and_a_log_p() {
    let mut v: Vec<f64> = (0..10_000).map(|i| 0.5 * i as f64 / 10_000.0).collect();
    let t = ks_uniform(&mut v).ran().unwrap().clone();
    assert!((t.statistic - 0.5).abs() < 1e-3);
    assert!(t.p_value.is_upper_bound);
    // d = 1 - 0.5 (n - 1) / n = 0.50005 > 1/2, so p = 2 P(D+ >= d) exactly;
    // log10 p = -2312.0345 from the Birnbaum-Tingey sum in 30-digit arithmetic (mpmath).
    let l = t.metrics["log10_p"].as_f64().unwrap();
    assert!((l + 2312.0345).abs() < 1e-3, "{l}");
}
