//! Holm's step-down correction for a family of tests: family-wise error at most `alpha`
//! under any dependence between the tests (Holm, "A simple sequentially rejective multiple
//! test procedure", Scand. J. Statist. 6(2), 65-70, 1979).
//!
//! With the `m` p-values sorted ascending, `p_(1) <= .. <= p_(m)`, the `k`-th smallest is
//! held to `alpha / (m - k + 1)`; hypotheses are rejected in that order until the first one
//! that is not, and every later one is kept.

use super::PValue;

/// The level one test was held to, and whether it was rejected.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct HolmDecision {
    /// `alpha / (m - rank + 1)`.
    pub threshold: f64,
    /// Whether the null is rejected: the step-down procedure reached this test and
    /// `p <= threshold`.
    pub reject: bool,
    /// 1-based position in the ascending order of p-values.
    pub(crate) rank: usize,
}

/// Holm's decisions for `p_values`, returned in input order.
///
/// A test is rejected when `p <= threshold` and every smaller p-value was rejected. A bound
/// (`< 1e-300`) counts as its value. Ties are ordered by input index, so thresholds are
/// deterministic; tied p-values always get the same decision (if the first of a tie fails its
/// smaller threshold, the step-down stops before the rest). A NaN p-value sorts last and is
/// never rejected. `alpha` is not checked: for `alpha` outside (0, 1] the thresholds are what
/// the formula gives (NaN rejects nothing).
pub fn holm_thresholds(p_values: &[PValue], alpha: f64) -> Vec<HolmDecision> {
    let m = p_values.len();
    let key = |p: &PValue| {
        if p.value.is_nan() {
            f64::INFINITY
        } else {
            p.value
        }
    };
    let mut order: Vec<usize> = (0..m).collect();
    // Stable: equal keys keep index order.
    order.sort_by(|&a, &b| key(&p_values[a]).total_cmp(&key(&p_values[b])));
    let mut out = vec![
        HolmDecision {
            threshold: f64::NAN,
            reject: false,
            rank: 0,
        };
        m
    ];
    let mut rejecting = true;
    for (k, &i) in order.iter().enumerate() {
        let threshold = alpha / (m - k) as f64;
        rejecting = rejecting && p_values[i].value <= threshold;
        out[i] = HolmDecision {
            threshold,
            reject: rejecting,
            rank: k + 1,
        };
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(v: f64) -> PValue {
        PValue::from_sf(v)
    }

    #[test]
    fn textbook_example() {
        // Four hypotheses at alpha = 0.05 with p = 0.01, 0.04, 0.03, 0.005 (the worked
        // example on Wikipedia's "Holm-Bonferroni method" page): sorted 0.005, 0.01, 0.03,
        // 0.04 against 0.0125, 0.01667, 0.025, 0.05: the first two are rejected, 0.03 > 0.025
        // stops the procedure, so 0.04 is kept although it is below 0.05.
        let ps = [p(0.01), p(0.04), p(0.03), p(0.005)];
        let d = holm_thresholds(&ps, 0.05);
        let reject: Vec<bool> = d.iter().map(|x| x.reject).collect();
        assert_eq!(reject, vec![true, false, false, true]);
        let thr: Vec<f64> = d.iter().map(|x| x.threshold).collect();
        let want = [0.05 / 3.0, 0.05, 0.025, 0.0125];
        for (a, b) in thr.iter().zip(want) {
            assert!((a - b).abs() < 1e-15);
        }
        assert_eq!(
            d.iter().map(|x| x.rank).collect::<Vec<_>>(),
            vec![2, 4, 3, 1]
        );
    }

    #[test]
    fn ties_bounds_and_nan() {
        // Tied p-values: index order breaks the tie; both get the same decision.
        let d = holm_thresholds(&[p(0.02), p(0.02), p(0.5)], 0.05);
        assert_eq!((d[0].rank, d[1].rank), (1, 2));
        assert!(!d[0].reject && !d[1].reject); // 0.02 > 0.05 / 3
        let d = holm_thresholds(&[p(0.01), p(0.01), p(0.5)], 0.05);
        assert!(d[0].reject && d[1].reject && !d[2].reject);
        // A bound is rejected; NaN is never rejected and ranks last.
        let nan = PValue {
            value: f64::NAN,
            is_upper_bound: false,
        };
        let d = holm_thresholds(&[nan, PValue::from_sf(0.0), p(1e-9)], 1e-3);
        assert!(!d[0].reject && d[0].rank == 3);
        assert!(d[1].reject && d[1].rank == 1);
        assert!(d[2].reject);
        assert!(holm_thresholds(&[], 0.05).is_empty());
    }

    #[test]
    fn family_wise_error_under_the_null_is_at_most_alpha() {
        // m = 20 independent U(0,1) p-values, 20000 families. Holm rejects anything iff
        // p_(1) <= alpha / m, so the family-wise error is exactly 1 - (1 - alpha/m)^m =
        // 0.048830 (<= alpha); the observed rate must lie in its 99.9% normal-approximation
        // binomial interval, +- 3.29 sqrt(0.0488 * 0.9512 / 20000) = +- 0.0050.
        let mut rng = crate::rng::chunk_rng(21, 0, 0);
        let families = 20_000;
        let mut any = 0;
        for _ in 0..families {
            let ps: Vec<PValue> = (0..20)
                .map(|_| p(crate::rng::uniform_f64(&mut rng)))
                .collect();
            if holm_thresholds(&ps, 0.05).iter().any(|d| d.reject) {
                any += 1;
            }
        }
        let rate = any as f64 / families as f64;
        let exact = 1.0 - (1.0 - 0.05f64 / 20.0).powi(20);
        assert!(
            (rate - exact).abs() < 0.0050,
            "family-wise error rate {rate} vs {exact}"
        );
        // And Holm is never less powerful than Bonferroni: with one tiny p-value among
        // nulls, it is rejected.
        let mut ps = vec![p(0.5); 10];
        ps[7] = p(0.004);
        assert!(holm_thresholds(&ps, 0.05)[7].reject);
    }
}
