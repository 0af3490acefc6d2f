//! Division by the length of a vector that is nearly unit, without a square root or a
//! division: the directions the vector checks normalize are unit to within their tolerance,
//! and a square root and three divisions a direction queue on the divider (on Zen 1, which
//! splits each 4-lane one in two, they bounded the vector checks).

/// The largest `| |omega|^2 - 1 |` for which [`scaled_by_inverse_norm`] is used.
pub(crate) const NEAR_UNIT: f64 = 1.0 / 4096.0;

/// `1 / sqrt(1 + d) - 1` for `|d| <= 2^-12`, by the Taylor series of `(1 + d)^(-1/2)` to
/// degree 4, `sum_k binom(-1/2, k) d^k = 1 - d/2 + 3d^2/8 - 5d^3/16 + 35d^4/128`, whose
/// remainder is at most `63/256 |d|^5 < 2^-62`.
///
/// Multiplications and additions, not fused (Rust never contracts them): the same bits on
/// every CPU and in every vector width.
#[inline(always)]
fn inverse_sqrt_minus_one(d: f64) -> f64 {
    let p = 35.0 / 128.0;
    let p = p * d - 5.0 / 16.0;
    let p = p * d + 3.0 / 8.0;
    let p = p * d - 0.5;
    p * d
}

/// `x / sqrt(n2)` for `|n2 - 1| <= 2^-12`, as `x + x e` with `e = 1 / sqrt(n2) - 1` (and
/// `n2 - 1` exact there): the small product's rounding is a part in 10^4 of an ulp, so the
/// result is within 0.501 ulp of the exact quotient, closer than a rounded square root and a
/// division give. The sign is `x`'s, zeros included (`-0 + 0` would be `+0`, and the sign
/// of a zero decides an azimuth of pi or -pi). Outside that range the result is
/// meaningless; callers check the range.
#[inline(always)]
pub(crate) fn scaled_by_inverse_norm(x: f64, n2: f64) -> f64 {
    (x + x * inverse_sqrt_minus_one(n2 - 1.0)).copysign(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A zero keeps its sign whichever side of 1 the squared length is on (the sum `x + x e`
    /// alone turns `-0` into `+0` when `e < 0`), and the ends of the range are in it.
    #[test]
    fn zeros_keep_their_sign_and_the_range_ends_are_covered() {
        for n2 in [
            1.0 - NEAR_UNIT,
            1.0 - 1e-16,
            1.0,
            1.0 + 2e-16,
            1.0 + NEAR_UNIT,
        ] {
            for zero in [0.0, -0.0f64] {
                let s = scaled_by_inverse_norm(zero, n2);
                assert_eq!(s.to_bits(), zero.to_bits(), "{zero:?} at {n2}");
            }
            for x in [1e-300, -0.75, 1.0] {
                let exact = x / n2.sqrt();
                assert!(
                    (scaled_by_inverse_norm(x, n2) - exact).abs()
                        <= 1.5 * exact.abs() * f64::EPSILON
                );
            }
        }
    }
}
