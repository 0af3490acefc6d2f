use super::*;

fn ran(o: TestOutcome) -> TestStat {
    match o {
        TestOutcome::Ran(t) => t,
        TestOutcome::Skipped(s) => panic!("unexpectedly skipped: {s}"),
    }
}

#[test]
fn chi_square_sf_matches_published_quantiles() {
    // Upper quantiles of chi-square from standard tables (e.g. Abramowitz and Stegun,
    // table 26.8; NIST/SEMATECH e-Handbook 1.3.6.7.4).
    let cases = [
        (1.0, 3.841459, 0.05),
        (1.0, 10.827566, 0.001),
        (5.0, 11.070498, 0.05),
        (5.0, 20.515006, 0.001),
        (10.0, 23.209251, 0.01),
        (100.0, 135.806723, 0.01),
        (100.0, 149.449252, 0.001),
    ];
    for (k, x, p) in cases {
        let sf = ChiSquared::new(k).unwrap().sf(x);
        assert!(
            (sf / p - 1.0).abs() < 1e-5,
            "chi2({k}) sf({x}) = {sf}, want {p}"
        );
    }
}

#[test]
fn log_sf_continues_past_underflow() {
    // Where sf is representable, ln_chi_square_sf agrees with ln(sf).
    for (k, x) in [(3.0, 50.0), (24.0, 300.0), (1000.0, 2500.0)] {
        let direct = ChiSquared::new(k).unwrap().sf(x).ln();
        let cf = ln_chi_square_sf(x, k);
        assert!(
            (cf - direct).abs() < 1e-9 * direct.abs(),
            "{k} {x}: {cf} {direct}"
        );
    }
    // chi2(2) has sf exactly exp(-x/2): check far beyond the f64 range.
    let x = 5000.0;
    assert!((ln_chi_square_sf(x, 2.0) + 0.5 * x).abs() < 1e-9 * x);
    assert_eq!(ChiSquared::new(2.0).unwrap().sf(x), 0.0);
}

#[test]
fn pooling_keeps_every_cell_and_meets_the_minimum() {
    // Lat-long-like probabilities: tiny cells at both ends, big in the middle, and two
    // cells of probability 0.
    let raw: Vec<f64> = (0..200)
        .map(|i| {
            if i == 3 || i == 150 {
                0.0
            } else {
                ((i as f64 + 0.5) / 200.0 * std::f64::consts::PI).sin()
            }
        })
        .collect();
    let s: f64 = raw.iter().sum();
    let probs: Vec<f64> = raw.iter().map(|p| p / s).collect();
    for n in [100u64, 1000, 5000, 1_000_000] {
        let pool = pool_by_expected(&probs, n, 5.0);
        assert_eq!(pool.cells(), 200);
        assert_eq!(pool.cells_in_support(), 198);
        assert_eq!(pool.group_of_cell[3], Pooling::OUTSIDE_SUPPORT);
        let total: f64 = pool.group_prob.iter().sum();
        assert!((total - 1.0).abs() < 1e-12, "probability dropped: {total}");
        assert!(pool.smallest_group_expected() >= 5.0 - 1e-9);
        // Groups are contiguous runs of cells in index order.
        let mut last = 0u32;
        for &g in pool.group_of_cell.iter().filter(|&&g| g != u32::MAX) {
            assert!(g == last || g == last + 1);
            last = g;
        }
        // Every group's probability is the sum of its cells'.
        let mut sums = vec![0.0; pool.groups()];
        for (c, &g) in pool.group_of_cell.iter().enumerate() {
            if g != u32::MAX {
                sums[g as usize] += probs[c];
            }
        }
        for (a, b) in sums.iter().zip(&pool.group_prob) {
            assert!((a - b).abs() < 1e-15);
        }
    }
    // With plenty of samples nothing is pooled.
    assert_eq!(pool_by_expected(&probs, 1_000_000, 5.0).groups(), 198);
}

#[test]
fn leftover_pool_is_merged_not_dropped() {
    // 10 equal cells, n = 23: groups close at expected 6.9 (3 cells); the 10th cell
    // (2.3 expected) is left over and must join the third group.
    let probs = vec![0.1; 10];
    let pool = pool_by_expected(&probs, 23, 5.0);
    assert_eq!(pool.groups(), 3);
    assert_eq!(pool.group_of_cell, vec![0, 0, 0, 1, 1, 1, 2, 2, 2, 2]);
    assert!((pool.group_prob[2] - 0.4).abs() < 1e-15);
    // Fewer than 5 expected in total: a single group.
    let pool = pool_by_expected(&probs, 4, 5.0);
    assert_eq!(pool.groups(), 1);
    assert!(pool.group_of_cell.iter().all(|&g| g == 0));
}

#[test]
fn pearson_and_g_on_a_worked_example() {
    // A die thrown 60 times: X^2 = (25 + 4 + 1 + 4 + 0 + 100) / 10 = 13.4 on 5 dof,
    // p = 0.019905 (chi-square tables); G = 2 sum O ln(O/10) = 11.7573 by hand.
    let counts = [5u64, 8, 9, 8, 10, 20];
    let probs = [1.0 / 6.0; 6];
    let x2 = ran(pearson_chi_square(&counts, &probs, 5.0).unwrap());
    assert!((x2.statistic - 13.4).abs() < 1e-12);
    assert_eq!(x2.dof, Some(5.0));
    assert!((x2.p_value.value - 0.019905).abs() < 2e-6, "{}", x2.p_value);
    assert_eq!(x2.metrics["groups"], json!(6));
    assert_eq!(x2.metrics["max_residual_cell"], json!(5));
    assert!((x2.metrics["max_abs_residual"].as_f64().unwrap() - 10.0f64.sqrt()).abs() < 1e-12);
    // Williams: q = 1 + (sum 1/p - 1) / (6 n dof) = 1 + (36 - 1) / (6 * 60 * 5).
    let g = ran(g_test(&counts, &probs, 5.0).unwrap());
    let q = 1.0 + 35.0 / 1800.0;
    assert!((g.statistic - 11.7573 / q).abs() < 1e-4, "{}", g.statistic);
    assert!((g.metrics["g_uncorrected"].as_f64().unwrap() - 11.7573).abs() < 1e-4);
    assert_eq!(g.dof, Some(5.0));
}

#[test]
fn data_outside_the_support_give_the_bound() {
    let probs = [0.25, 0.25, 0.0, 0.25, 0.25];
    let counts = [100u64, 100, 1, 100, 100];
    for t in [
        ran(pearson_chi_square(&counts, &probs, 5.0).unwrap()),
        ran(g_test(&counts, &probs, 5.0).unwrap()),
    ] {
        assert!(t.p_value.is_upper_bound && t.p_value.value <= PValue::FLOOR);
        assert_eq!(t.metrics["outside_support"], json!(1));
        assert_eq!(t.metrics["first_outside_support_cell"], json!(2));
    }
    // Decisive even with too few samples for the asymptotics.
    let t = ran(pearson_chi_square(&[1, 0, 1, 0, 0], &probs, 5.0).unwrap());
    assert!(t.p_value.is_upper_bound);
}

#[test]
fn too_few_samples_are_skipped_with_a_reason() {
    let probs = vec![1.0 / 600.0; 600];
    let mut counts = vec![0u64; 600];
    for c in counts.iter_mut().take(41) {
        *c = 1;
    }
    // n = 41: a group needs ceil(5 * 600 / 41) = 74 cells, so 8 groups (the 8 cells
    // left over join the last): fewer than 10.
    match pearson_chi_square(&counts, &probs, 5.0).unwrap() {
        TestOutcome::Skipped(s) => {
            assert_eq!(s.name, "chi2");
            assert!(s.reason.contains("8 group"), "{}", s.reason);
            assert!(s.to_string().contains("skipped"));
        }
        TestOutcome::Ran(t) => panic!("ran with {t:?}"),
    }
    counts[100] = 11; // n = 52: 58 cells a group, 10 groups: runs
    assert!(pearson_chi_square(&counts, &probs, 5.0)
        .unwrap()
        .ran()
        .is_some());
    assert!(matches!(
        g_test(&[0, 0], &[0.5, 0.5], 5.0).unwrap(),
        TestOutcome::Skipped(_)
    ));
}

#[test]
fn bad_probabilities_are_errors_not_panics() {
    assert!(pearson_chi_square(&[1, 2], &[0.5], 5.0).is_err());
    assert!(pearson_chi_square(&[1, 2], &[0.5, f64::NAN], 5.0).is_err());
    assert!(pearson_chi_square(&[1, 2], &[1.5, -0.5], 5.0).is_err());
    let e = g_test(&[1, 2], &[0.5, 0.6], 5.0).unwrap_err().to_string();
    assert!(e.contains("sum to 1.1"), "{e}");
}

#[test]
fn huge_statistics_report_log_p() {
    // Everything in one of 20 equal cells: X^2 = 19 n, far beyond the f64 range.
    let mut counts = vec![0u64; 20];
    counts[0] = 100_000;
    let t = ran(pearson_chi_square(&counts, &[0.05; 20], 5.0).unwrap());
    assert!(t.p_value.is_upper_bound);
    let l = t.metrics["log10_p"].as_f64().unwrap();
    assert!(l < -300.0 && l.is_finite(), "{l}");
}
