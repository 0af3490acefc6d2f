//! Sorting f64 samples in the order of [`f64::total_cmp`], as integers.
//!
//! The marginal tests (one-sample and two-sample Kolmogorov-Smirnov and Anderson-Darling) sort
//! up to 2^22 values a marginal, the largest single cost of `hatbox check`. `total_cmp` maps
//! both of its operands to integers on every comparison, about 22 comparisons a value at that
//! size; mapping each value once, sorting the integers and mapping back gives the same
//! sequence for less work (on this project's Zen 3 machine, 4e6 uniform values: 98-122 ms
//! against 130-131 ms).
//!
//! The map is the one `total_cmp` documents (IEEE 754 totalOrder): the bits as a signed
//! integer, with the magnitude bits flipped when the sign bit is set, so that negative values
//! count down. It is its own inverse. A bucket sort by value was tried as well and lost on
//! this machine: its scatter passes are bound by memory writes (156 ms against 131 ms). On a
//! Zen 1 machine, where scattered writes cost more still, neither buckets by value (staged
//! through a cache line a bucket or not) nor LSD radix sorts beat this one by more than 1%
//! (212-368 ms against 214-215 ms, 4e6 values; the README's "On Zen 1").

/// `x`'s place in the total order, as an integer: `a.total_cmp(&b) == key(a).cmp(&key(b))`.
#[inline(always)]
fn total_order_key(x: f64) -> i64 {
    let bits = x.to_bits() as i64;
    bits ^ ((((bits >> 63) as u64) >> 1) as i64)
}

/// The value whose key is `k`: [`total_order_key`] is an involution on the bits.
#[inline(always)]
fn from_total_order_key(k: i64) -> f64 {
    f64::from_bits((k ^ ((((k >> 63) as u64) >> 1) as i64)) as u64)
}

/// `values`, sorted ascending by [`f64::total_cmp`]: the same sequence as collecting them and
/// calling `sort_unstable_by(f64::total_cmp)` (the order is total, so it is unique). When
/// `values` is a `Vec`'s `into_iter`, mapped or not, the sort runs in that vector's allocation:
/// the standard library collects such an iterator in place.
pub(crate) fn sorted_by_total_order(values: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut keys: Vec<i64> = values.map(total_order_key).collect();
    keys.sort_unstable();
    // Same size and alignment: the collect reuses the keys' allocation.
    keys.into_iter().map(from_total_order_key).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_xoshiro::Xoshiro256PlusPlus;

    fn assert_sorts_like_total_cmp(values: Vec<f64>, what: &str) {
        let mut expected = values.clone();
        expected.sort_unstable_by(f64::total_cmp);
        let got = sorted_by_total_order(values.into_iter());
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert!(
            bits(&got) == bits(&expected),
            "{what}: not the same sequence"
        );
    }

    #[test]
    fn sorts_exactly_as_total_cmp_does() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(2007);
        let n = 1 << 16;
        let mut uniform: Vec<f64> = (0..n).map(|_| rng.random::<f64>()).collect();
        uniform.extend([0.0, -0.0, 1.0, 1.0, -0.0, 0.0, 0.5, 0.5]);
        assert_sorts_like_total_cmp(uniform, "uniform with both zeros and ties");
        let wide = (0..n)
            .map(|_| (rng.random::<f64>() - 0.5) * f64::MAX)
            .chain([f64::MIN_POSITIVE, -f64::MIN_POSITIVE, 5e-324, -5e-324])
            .collect();
        assert_sorts_like_total_cmp(wide, "the whole f64 range and subnormals");
        let special = vec![
            f64::NAN,
            -f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MAX,
            f64::MIN,
            -0.0,
            0.0,
            3.0,
            -3.0,
        ];
        assert_sorts_like_total_cmp(special, "NaNs of both signs and infinities");
    }

    #[test]
    fn the_key_map_is_its_own_inverse() {
        for x in [0.0, -0.0, 1.5, -1.5, f64::NAN, -f64::NAN, f64::MIN, 5e-324] {
            assert_eq!(
                from_total_order_key(total_order_key(x)).to_bits(),
                x.to_bits()
            );
        }
    }
}
