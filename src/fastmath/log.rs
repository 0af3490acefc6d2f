//! `ln x` and `ln(1 + x)` to within about 1 ulp, branch-free and with the same bits on every
//! CPU: the two logarithms a value of the Anderson-Darling statistic, 2^23 of them for the two
//! marginals of a `hatbox check`, where libm's calls cost a seventh of the check.
//!
//! # Method
//!
//! fdlibm's `e_log.c` (Sun Microsystems, 1993; the same method and constants are in FreeBSD's
//! msun and in musl): write `x = 2^k (1 + f)` with `1 + f` in `[sqrt(2)/2, sqrt(2))` (by
//! integer arithmetic on the bits, so `f` is exact), `s = f / (2 + f)`, and
//! `ln(1 + f) = f - f^2/2 + s (f^2/2 + R(s^2))` with fdlibm's degree-7 minimax `R` (its `Lg`
//! coefficients); `k ln 2` is added as `ln2_hi`, whose products with `k` are exact, and a
//! correction `ln2_lo`.
//!
//! `ln(1 + x)` is `ln v + c / v` with `v = 1 + x` rounded and `c = x - (v - 1)` its rounding
//! error, exact by Fast2Sum for `|x| <= 1` (the first-order correction of fdlibm's
//! `s_log1p.c`; the next term, `c^2 / 2v^2`, is below 2^-106 relative). So `ln(1 - u)` keeps
//! its relative precision for tiny `u`, which `ln(1 - u)` computed as written would not.
//!
//! Every operation is a plain IEEE-754 `+ - * /` or an integer operation on the bits (no
//! fused multiply-add, which Rust never introduces on its own), so the results are the same
//! bits for the baseline, AVX2 and AVX-512 builds. Domain: normal positive `x` for [`ln`], and
//! `x` in `(-1, 1]` with `1 + x` normal for [`ln_1p`], which is all the callers pass;
//! elsewhere the value is unspecified. `tests` bounds the error against libm at 2 ulp.

/// `ln 2` as fdlibm splits it: `LN2_HI` has 32 significant bits, so `k LN2_HI` is exact for
/// any exponent `k` of a double.
const LN2_HI: f64 = 6.931_471_803_691_238e-1;
const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;

/// fdlibm's `Lg1..Lg7`: `R(z) = Lg1 z + Lg2 z^2 + ... + Lg7 z^7`, `z = s^2 <= 0.0295`.
const LG: [f64; 7] = [
    6.666_666_666_666_735e-1,
    3.999_999_999_940_942e-1,
    2.857_142_874_366_239e-1,
    2.222_219_843_214_978_4e-1,
    1.818_357_216_161_805e-1,
    1.531_383_769_920_937_3e-1,
    1.479_819_860_511_658_6e-1,
];

/// The bits of `sqrt(2)/2`: adding `ONE - SQRT_HALF` to the bits of `x` carries into the
/// exponent exactly when the mantissa is at least `sqrt 2`.
const SQRT_HALF_BITS: u64 = 0x3fe6_a09e_667f_3bcd;
const ONE_BITS: u64 = 0x3ff0_0000_0000_0000;

/// `ln x` for normal positive `x`.
#[inline(always)]
pub(crate) fn ln(x: f64) -> f64 {
    let shifted = x.to_bits().wrapping_add(ONE_BITS - SQRT_HALF_BITS);
    let k = (shifted >> 52) as i64 - 1023;
    let m = f64::from_bits((shifted & 0x000f_ffff_ffff_ffff) + SQRT_HALF_BITS);
    // Exact (Sterbenz): m is in [sqrt(2)/2, sqrt(2)).
    let f = m - 1.0;
    let hfsq = 0.5 * f * f;
    let s = f / (2.0 + f);
    let z = s * s;
    let w = z * z;
    let t1 = w * (LG[1] + w * (LG[3] + w * LG[5]));
    let t2 = z * (LG[0] + w * (LG[2] + w * (LG[4] + w * LG[6])));
    let r = t2 + t1;
    let dk = k as f64;
    s * (hfsq + r) + dk * LN2_LO - hfsq + f + dk * LN2_HI
}

/// `ln(1 + x)` for `x` in `(-1, 1]` with `1 + x` normal.
#[inline(always)]
pub(crate) fn ln_1p(x: f64) -> f64 {
    let v = 1.0 + x;
    let c = x - (v - 1.0);
    ln(v) + c / v
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_xoshiro::Xoshiro256PlusPlus;

    fn ulps(got: f64, want: f64) -> f64 {
        if got == want {
            return 0.0;
        }
        let ulp = want.abs().next_up() - want.abs();
        (got - want).abs() / ulp
    }

    /// The values Anderson-Darling takes logarithms of: `u` and `1 - u` for `u` in
    /// `[2^-53, 1 - 2^-53]`, uniform and log-uniform, and the ends.
    fn arguments() -> Vec<f64> {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(2007);
        let mut u: Vec<f64> = (0..500_000).map(|_| rng.random::<f64>()).collect();
        u.extend((0..500_000).map(|_| 2f64.powf(-53.0 * rng.random::<f64>())));
        let b = f64::EPSILON / 2.0;
        u.extend([
            b,
            2.0 * b,
            0.5,
            0.5 - b,
            0.5 + b,
            1.0 - b,
            1.0 - 2.0 * b,
            1.0,
        ]);
        u.extend((1..200).map(|i| std::f64::consts::FRAC_1_SQRT_2 + (i - 100) as f64 * b));
        u.retain(|&v| (b..=1.0).contains(&v));
        u
    }

    #[test]
    fn ln_is_within_two_ulp_of_libm() {
        let (mut worst, mut equal, args) = (0.0f64, 0usize, arguments());
        for &u in &args {
            let (got, want) = (ln(u), u.ln());
            let e = ulps(got, want);
            assert!(e <= 2.0, "ln({u:e}) = {got:e}, libm {want:e}: {e} ulp");
            worst = worst.max(e);
            equal += (e == 0.0) as usize;
        }
        // Away from the unit interval too: the exponent reduction for large x.
        for x in [2.0, 10.0, 1e10, 1e300, f64::MIN_POSITIVE] {
            assert!(ulps(ln(x), x.ln()) <= 2.0, "ln({x})");
        }
        assert_eq!(ln(1.0), 0.0);
        eprintln!(
            "ln: worst {worst} ulp; libm's value in {equal} of {}",
            args.len()
        );
    }

    #[test]
    fn ln_1p_of_minus_u_is_within_two_ulp_of_libm() {
        let (mut worst, mut equal, args) = (0.0f64, 0usize, arguments());
        for &u in args.iter().filter(|&&u| u < 1.0) {
            let (got, want) = ((ln_1p(-u)), (-u).ln_1p());
            let e = ulps(got, want);
            assert!(e <= 2.0, "ln_1p(-{u:e}) = {got:e}, libm {want:e}: {e} ulp");
            worst = worst.max(e);
            equal += (e == 0.0) as usize;
        }
        for x in [0.0, 1e-300, 1e-17, 0.25, 1.0] {
            assert!(ulps(ln_1p(x), x.ln_1p()) <= 2.0, "ln_1p({x})");
        }
        eprintln!(
            "ln_1p: worst {worst} ulp; libm's value in {equal} of {}",
            args.len()
        );
    }
}
