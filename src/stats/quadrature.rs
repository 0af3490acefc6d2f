//! One-dimensional quadrature for exact cell probabilities: adaptive Gauss-Kronrod (7, 15)
//! with an error estimate, and the three-point Gauss-Legendre rule for integrands known to be
//! polynomials.
//!
//! # The Gauss-Kronrod pair
//!
//! The 15-point Kronrod extension of the 7-point Gauss rule (Kronrod 1965; nodes and weights
//! as tabulated in QUADPACK's `qk15`, Piessens, de Doncker-Kapenga, Ueberhuber and Kahaner,
//! "QUADPACK", Springer 1983, sec. 2.2). K15 is exact for polynomials of degree 22, G7 for
//! degree 13. On each interval the error estimate is `|K15 - G7|` (the error of the *lower*
//! order rule, which for an integrand analytic on the interval exceeds the error of K15 by
//! orders of magnitude), floored at `50 eps` times the integral of `|f|` for round-off, as
//! QUADPACK does. It is an estimate, not a proof: it holds when the integrand is smooth on
//! every piece, so callers pass every point where the integrand has a kink, a jump or a
//! square-root end as a breakpoint. The adaptive driver bisects the piece with the largest
//! estimate until the total is below the tolerance, and reports whether it got there.

// The tables keep QUADPACK's digits so they can be checked against it.
#[allow(clippy::excessive_precision)]
/// Positive Kronrod nodes on [-1, 1], largest first; the odd-indexed ones (1, 3, 5) and the
/// centre are the 7-point Gauss nodes.
const XGK: [f64; 8] = [
    0.991_455_371_120_812_639_206_854_697_526_329,
    0.949_107_912_342_758_524_526_189_684_047_851,
    0.864_864_423_359_769_072_789_712_788_640_926,
    0.741_531_185_599_394_439_863_864_773_280_788,
    0.586_087_235_467_691_130_294_144_845_693_013,
    0.405_845_151_377_397_166_906_606_412_076_961,
    0.207_784_955_007_898_467_600_689_403_773_245,
    0.0,
];
#[allow(clippy::excessive_precision)]
/// Kronrod weights for `XGK` (the last is the centre's).
const WGK: [f64; 8] = [
    0.022_935_322_010_529_224_963_732_008_058_970,
    0.063_092_092_629_978_553_290_700_663_189_204,
    0.104_790_010_322_250_183_839_876_322_541_518,
    0.140_653_259_715_525_918_745_189_590_510_238,
    0.169_004_726_639_267_902_826_583_426_598_550,
    0.190_350_578_064_785_409_913_256_402_421_014,
    0.204_432_940_075_298_892_414_161_999_234_649,
    0.209_482_141_084_727_828_012_999_174_891_714,
];
#[allow(clippy::excessive_precision)]
/// Gauss weights for `XGK[1]`, `XGK[3]`, `XGK[5]` and the centre.
const WG: [f64; 4] = [
    0.129_484_966_168_869_693_270_611_432_679_082,
    0.279_705_391_489_276_667_901_467_771_423_780,
    0.381_830_050_505_118_944_950_369_775_488_975,
    0.417_959_183_673_469_387_755_102_040_816_327,
];

/// An integral with its error estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// The estimate of the integral.
    pub value: f64,
    /// Estimated bound on `|value - true integral|` (see the module doc for what it assumes).
    pub abs_error: f64,
    /// Whether `abs_error` met the requested tolerance within the interval budget.
    pub converged: bool,
    /// Integrand evaluations used.
    pub(crate) evaluations: usize,
}

/// One application of the (7, 15) pair on `[a, b]`: `(K15, error estimate)`.
pub(crate) fn gauss_kronrod_15<F: FnMut(f64) -> f64>(f: &mut F, a: f64, b: f64) -> (f64, f64) {
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let fc = f(c);
    let mut k = WGK[7] * fc;
    let mut g = WG[3] * fc;
    let mut abs = WGK[7] * fc.abs();
    for (i, (&x, &w)) in XGK[..7].iter().zip(&WGK[..7]).enumerate() {
        let (f1, f2) = (f(c - h * x), f(c + h * x));
        k += w * (f1 + f2);
        abs += w * (f1.abs() + f2.abs());
        if i % 2 == 1 {
            g += WG[i / 2] * (f1 + f2);
        }
    }
    let h = h.abs();
    let err = (h * (k - g)).abs().max(50.0 * f64::EPSILON * h * abs);
    (h * k * (b - a).signum(), err)
}

/// `integral of f` over `[points[0], points[last]]`, the integrand smooth between consecutive
/// `points` (sorted ascending; duplicates are skipped). Adaptive bisection of the piece with
/// the largest estimate until the summed estimate is `<= abs_tol` or `max_pieces` pieces exist.
pub fn integrate<F: FnMut(f64) -> f64>(
    mut f: F,
    points: &[f64],
    abs_tol: f64,
    max_pieces: usize,
) -> Estimate {
    // (a, b, value, error)
    let mut pieces: Vec<(f64, f64, f64, f64)> = Vec::new();
    for w in points.windows(2) {
        if w[1] > w[0] {
            let (v, e) = gauss_kronrod_15(&mut f, w[0], w[1]);
            pieces.push((w[0], w[1], v, e));
        }
    }
    let mut evaluations = 15 * pieces.len();
    loop {
        let total_err: f64 = pieces.iter().map(|p| p.3).sum();
        if total_err <= abs_tol || pieces.len() >= max_pieces.max(1) || pieces.is_empty() {
            return Estimate {
                value: pieces.iter().map(|p| p.2).sum(),
                abs_error: total_err,
                converged: total_err <= abs_tol,
                evaluations,
            };
        }
        let (worst, _) = pieces
            .iter()
            .enumerate()
            .fold((0, f64::NEG_INFINITY), |best, (i, p)| {
                if p.3 > best.1 {
                    (i, p.3)
                } else {
                    best
                }
            });
        let (a, b, _, _) = pieces[worst];
        let m = 0.5 * (a + b);
        if !(m > a && m < b) {
            // The piece cannot be split further in f64: its estimate is final.
            return Estimate {
                value: pieces.iter().map(|p| p.2).sum(),
                abs_error: total_err,
                converged: false,
                evaluations,
            };
        }
        let (v1, e1) = gauss_kronrod_15(&mut f, a, m);
        let (v2, e2) = gauss_kronrod_15(&mut f, m, b);
        evaluations += 30;
        pieces[worst] = (a, m, v1, e1);
        pieces.push((m, b, v2, e2));
    }
}

/// The three-point Gauss-Legendre rule on `[a, b]` as `(node, weight)` pairs: exact for
/// polynomials of degree <= 5 (nodes 0, +-sqrt(3/5); weights 8/9, 5/9 on [-1, 1]).
pub(crate) fn gauss_legendre_3(a: f64, b: f64) -> [(f64, f64); 3] {
    #[allow(clippy::excessive_precision)]
    const X: f64 = 0.774_596_669_241_483_377_035_853_079_956_480; // sqrt(3/5)
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    [
        (c - h * X, h * (5.0 / 9.0)),
        (c, h * (8.0 / 9.0)),
        (c + h * X, h * (5.0 / 9.0)),
    ]
}

/// The seven-point Gauss-Legendre rule on `[a, b]` as `(node, weight)` pairs: exact for
/// polynomials of degree <= 13 (the Gauss nodes and weights of QUADPACK's `qk15`, above).
pub(crate) fn gauss_legendre_7(a: f64, b: f64) -> [(f64, f64); 7] {
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let mut rule = [(c, h * WG[3]); 7];
    for (i, k) in [1, 3, 5].into_iter().enumerate() {
        rule[2 * i] = (c - h * XGK[k], h * WG[i]);
        rule[2 * i + 1] = (c + h * XGK[k], h * WG[i]);
    }
    rule
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_sum_to_two_and_polynomials_are_exact() {
        let sk: f64 = 2.0 * WGK[..7].iter().sum::<f64>() + WGK[7];
        let sg: f64 = 2.0 * WG[..3].iter().sum::<f64>() + WG[3];
        assert!((sk - 2.0).abs() < 1e-15 && (sg - 2.0).abs() < 1e-15);
        // K15 exact to degree 22, so x^22 on [0, 1] is 1/23 to round-off, and the G7 part
        // is exact to degree 13, so x^13 gives an error estimate at round-off level.
        let (v, _) = gauss_kronrod_15(&mut |x: f64| x.powi(22), 0.0, 1.0);
        assert!((v - 1.0 / 23.0).abs() < 1e-15, "{v}");
        let (v, e) = gauss_kronrod_15(&mut |x: f64| x.powi(13), 0.0, 1.0);
        assert!((v - 1.0 / 14.0).abs() < 1e-15 && e < 1e-13, "{v} {e}");
        // G7 is not exact at degree 14: the estimate sees it.
        let (_, e) = gauss_kronrod_15(&mut |x: f64| x.powi(14), -1.0, 1.0);
        assert!(e > 1e-6, "{e}");
        for (a, b) in [(0.0f64, 1.0f64), (-2.0, 3.0)] {
            let exact = (b.powi(6) - a.powi(6)) / 6.0;
            let v: f64 = gauss_legendre_3(a, b)
                .iter()
                .map(|&(x, w)| w * x.powi(5))
                .sum();
            assert!((v - exact).abs() < 1e-13 * exact.abs().max(1.0));
        }
    }

    #[test]
    fn adaptive_meets_its_estimate_on_hard_integrands() {
        // A kink not passed as a breakpoint: the driver must subdivide.
        let r = integrate(|x: f64| (x - 0.3).abs(), &[0.0, 1.0], 1e-12, 500);
        let exact = 0.5 * (0.3f64 * 0.3 + 0.7 * 0.7);
        assert!(r.converged && (r.value - exact).abs() <= r.abs_error.max(1e-15));
        // Square-root end point.
        let r = integrate(|x: f64| x.sqrt(), &[0.0, 1.0], 1e-12, 500);
        assert!(r.converged && (r.value - 2.0 / 3.0).abs() <= r.abs_error.max(1e-15));
        // Runge's function: analytic, converges without subdivision beyond a few pieces.
        let r = integrate(
            |x: f64| 1.0 / (1.0 + 25.0 * x * x),
            &[-1.0, 1.0],
            1e-14,
            500,
        );
        let exact = 2.0 * (5.0f64).atan() / 5.0;
        assert!(r.converged && (r.value - exact).abs() <= r.abs_error.max(1e-15));
        // A budget too small is reported, not hidden.
        let r = integrate(|x: f64| x.sqrt(), &[0.0, 1.0], 1e-15, 2);
        assert!(!r.converged && r.abs_error > 1e-15);
    }

    #[test]
    fn breakpoints_remove_the_need_to_subdivide() {
        let r = integrate(|x: f64| (x - 0.3).abs(), &[0.0, 0.3, 0.3, 1.0], 1e-14, 2);
        assert!(r.converged && r.evaluations == 30, "{r:?}");
        assert!((r.value - 0.29).abs() < 1e-15);
    }
}
