//! Vector checks made before any statistical test: are the directions finite, unit, and in
//! the target's support? A NaN or a non-unit vector is a measured failure with a count and the
//! first offending index, never a crash.

use crate::fastmath::{scaled_by_inverse_norm, NEAR_UNIT};
use crate::geometry::{dot, to_f64, Vec3};
use crate::real::{Precision, Real};
use crate::targets::Target;

/// Tolerance on `| |omega| - 1 |` for directions stored in each precision.
///
/// f32: 1e-5, about 80 ulp of 1.0: a normalized f32 vector is within a few ulp, and a map
/// that forgets a square root is off by far more. f64: 1e-10, the same margin against f64
/// round-off (a few 1e-16) while staying far below any real defect.
pub fn norm_tolerance(precision: Precision) -> f64 {
    match precision {
        Precision::F32 => 1e-5,
        Precision::F64 => 1e-10,
    }
}

/// Streaming counts of bad vectors. Merging takes sums, maxima and minima, which do not
/// depend on the order chunks are merged in.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct VectorStats {
    /// Directions recorded.
    pub n: u64,
    /// Directions that cannot be tested: a NaN or infinite component, or the zero vector.
    pub non_finite: u64,
    /// The index of the first of them.
    pub first_non_finite: Option<u64>,
    /// Largest `| |omega| - 1 |` among finite vectors.
    pub max_norm_error: f64,
    /// Finite directions whose `| |omega| - 1 |` exceeds the tolerance.
    pub non_unit: u64,
    /// The index of the first of them.
    pub first_non_unit: Option<u64>,
    /// Directions (normalized) where the target's density is 0.
    pub out_of_support: u64,
    /// The index of the first of them.
    pub first_out_of_support: Option<u64>,
}

/// `omega / |omega|` for `| |omega|^2 - 1 | <= NEAR_UNIT`, each component within 0.501 ulp
/// of the exact quotient ([`scaled_by_inverse_norm`]).
#[inline(always)]
fn unit_near_unit_length(omega: Vec3<f64>, n2: f64) -> Vec3<f64> {
    omega.map(|x| scaled_by_inverse_norm(x, n2))
}

fn min_index(a: Option<u64>, b: Option<u64>) -> Option<u64> {
    match (a, b) {
        (Some(x), Some(y)) => Some(x.min(y)),
        (x, None) => x,
        (None, y) => y,
    }
}

impl VectorStats {
    /// Records direction number `index`; returns the unit vector to test, or `None` when the
    /// vector cannot be tested at all (non-finite or zero).
    #[inline(always)]
    pub fn record(
        &mut self,
        index: u64,
        omega: Vec3<f64>,
        norm_tol: f64,
        target: &Target,
    ) -> Option<Vec3<f64>> {
        self.n += 1;
        let n2 = dot(omega, omega);
        let (unit, err) = if n2.is_finite() && n2 > 1e-200 {
            let len = n2.sqrt();
            let unit = if (n2 - 1.0).abs() <= NEAR_UNIT {
                unit_near_unit_length(omega, n2)
            } else {
                [omega[0] / len, omega[1] / len, omega[2] / len]
            };
            (unit, (len - 1.0).abs())
        } else {
            // Finite but so long or so short that |omega|^2 overflows or underflows:
            // scaled by the largest component, so that a norm of 1e300 is a non-unit
            // vector with its real error, not "non-finite".
            let m = omega[0].abs().max(omega[1].abs()).max(omega[2].abs());
            if !(omega.iter().all(|x| x.is_finite()) && m > 0.0) {
                self.non_finite += 1;
                self.first_non_finite.get_or_insert(index);
                return None;
            }
            let s = [omega[0] / m, omega[1] / m, omega[2] / m];
            let r = dot(s, s).sqrt();
            // m r can exceed f64::MAX (|omega| up to sqrt(3) f64::MAX); then f64::MAX
            // stands for the error, which is at least that.
            let err = (m * r - 1.0).abs().min(f64::MAX);
            ([s[0] / r, s[1] / r, s[2] / r], err)
        };
        if err > self.max_norm_error {
            self.max_norm_error = err;
        }
        if err > norm_tol {
            self.non_unit += 1;
            self.first_non_unit.get_or_insert(index);
        }
        let hm = target.support_versine();
        if !target.in_support(unit, hm * norm_tol + norm_tol) {
            self.out_of_support += 1;
            self.first_out_of_support.get_or_insert(index);
        }
        Some(unit)
    }

    /// [`VectorStats::record`] for a block of directions that are all finite, of a usual
    /// length and unit to within `norm_tol`, in vector lanes: their unit vectors (the same
    /// bits as `record` gives) replace `units`, and the stats take them in bulk. Returns
    /// `false`, with the stats untouched and `units` unspecified, when any direction is not
    /// such a vector; the caller then records the block one direction at a time. The support
    /// is the caller's to check ([`VectorStats::record_out_of_support`]).
    #[inline(always)]
    pub(crate) fn record_unit_block<F: Real>(
        &mut self,
        dirs: &[Vec3<F>],
        norm_tol: f64,
        units: &mut Vec<Vec3<f64>>,
    ) -> bool {
        // Every entry is overwritten below, so only new entries are zeroed: clearing first
        // would write the whole block twice, a tenth of the base pipeline's time.
        units.truncate(dirs.len());
        units.resize(dirs.len(), [0.0; 3]);
        // The extremes of |omega|^2 by their bit patterns: for floats >= 0 (as |omega|^2 is,
        // unless NaN) the patterns order as the values do, and an integer maximum vectorizes
        // where a float one (NaN rules) does not. A NaN's pattern is above infinity's, so it
        // shows as a maximum that is not finite.
        let (mut min_bits, mut max_bits) = (u64::MAX, 0u64);
        for (u, &d) in units.iter_mut().zip(dirs) {
            let omega = to_f64(d);
            let n2 = dot(omega, omega);
            *u = unit_near_unit_length(omega, n2);
            min_bits = min_bits.min(n2.to_bits());
            max_bits = max_bits.max(n2.to_bits());
        }
        let (min_n2, max_n2) = (f64::from_bits(min_bits), f64::from_bits(max_bits));
        // Correctly rounded square roots and `x - 1` are monotone, so the largest
        // `| sqrt(n2) - 1 |` of the block is that of its smallest or its largest n2: the
        // error `record` would give each direction, without a square root a direction.
        let max_err = (max_n2.sqrt() - 1.0).abs().max((min_n2.sqrt() - 1.0).abs());
        // A NaN fails the comparisons, and n2 near 1 is finite and of a usual length.
        let usual = (max_n2 - 1.0).abs() <= NEAR_UNIT
            && (min_n2 - 1.0).abs() <= NEAR_UNIT
            && max_err <= norm_tol;
        if !usual {
            return false;
        }
        self.n += dirs.len() as u64;
        if max_err > self.max_norm_error {
            self.max_norm_error = max_err;
        }
        true
    }

    /// Counts direction number `index`, already recorded, as outside the target's support.
    pub(crate) fn record_out_of_support(&mut self, index: u64) {
        self.out_of_support += 1;
        self.first_out_of_support.get_or_insert(index);
    }

    pub(crate) fn merge(&mut self, o: &VectorStats) {
        self.n += o.n;
        self.non_finite += o.non_finite;
        self.first_non_finite = min_index(self.first_non_finite, o.first_non_finite);
        self.max_norm_error = self.max_norm_error.max(o.max_norm_error);
        self.non_unit += o.non_unit;
        self.first_non_unit = min_index(self.first_non_unit, o.first_non_unit);
        self.out_of_support += o.out_of_support;
        self.first_out_of_support = min_index(self.first_out_of_support, o.first_out_of_support);
    }

    /// Whether every vector was finite, unit and in the support.
    pub fn passed(&self) -> bool {
        self.non_finite == 0 && self.non_unit == 0 && self.out_of_support == 0
    }

    /// One line per failure, e.g. "3 non-finite vectors (first at index 17)".
    pub fn failures(&self) -> Vec<String> {
        let mut v = Vec::new();
        let mut say = |count: u64, first: Option<u64>, what: &str| {
            if count > 0 {
                v.push(format!(
                    "{count} {what} (first at index {})",
                    first.unwrap_or_default()
                ));
            }
        };
        say(
            self.non_finite,
            self.first_non_finite,
            "non-finite or zero vectors",
        );
        say(self.non_unit, self.first_non_unit, "non-unit vectors");
        say(
            self.out_of_support,
            self.first_out_of_support,
            "vectors outside the target's support",
        );
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The block form gives `record`'s unit vectors and stats bit for bit on usual vectors,
    /// and declines, touching nothing, a block with one vector that is not.
    #[test]
    fn record_unit_block_is_record_on_usual_blocks_and_declines_the_rest() {
        let t = Target::UniformSphere;
        let tol = 1e-5;
        let dirs: Vec<Vec3<f64>> = (0..300)
            .map(|i| {
                let (a, b) = (0.37 * i as f64, 0.11 * i as f64);
                let len = 1.0 + 9e-6 * ((i % 7) as f64 / 7.0 - 0.5);
                [
                    a.cos() * b.sin() * len,
                    a.sin() * b.sin() * len,
                    b.cos() * len,
                ]
            })
            .collect();
        let (mut one, mut block) = (VectorStats::default(), VectorStats::default());
        let units: Vec<Vec3<f64>> = dirs
            .iter()
            .enumerate()
            .map(|(i, &d)| one.record(i as u64, d, tol, &t).unwrap())
            .collect();
        let mut out = Vec::new();
        assert!(block.record_unit_block(&dirs, tol, &mut out));
        assert_eq!(out, units);
        assert_eq!(block, one);
        for bad in [
            [f64::NAN, 0.0, 1.0],
            [0.0, 0.0, 1.1],
            [0.0; 3],
            [1e300, 0.0, 0.0],
        ] {
            let mut with_bad = dirs.clone();
            with_bad[123] = bad;
            let mut untouched = VectorStats::default();
            assert!(
                !untouched.record_unit_block(&with_bad, tol, &mut out),
                "{bad:?}"
            );
            assert_eq!(untouched, VectorStats::default());
        }
        // The buffer is reused from block to block: stale entries, from a longer block or a
        // shorter one, never show through.
        for stale_len in [0, 17, 299, 300, 301, 1000] {
            let mut reused = vec![[f64::NAN, -7.0, 3.0]; stale_len];
            let mut stats = VectorStats::default();
            assert!(stats.record_unit_block(&dirs, tol, &mut reused));
            assert_eq!(reused, units, "stale length {stale_len}");
            assert_eq!(stats, one);
        }
    }

    /// The unit vectors made without a square root or a division are within 0.501 ulp of
    /// the exact `omega / |omega|` (a double-double reference) over the lengths the series
    /// covers, and the block and `record` give the same bits.
    #[test]
    fn unit_vectors_near_unit_length_are_within_half_an_ulp() {
        use crate::rng::{uniform_f64, HatRng};
        use rand::SeedableRng;
        use std::f64::consts::TAU;
        let ulp = |x: f64| x.abs().next_up() - x.abs();
        // x / sqrt(n2) as an unevaluated sum `hi + lo`, to about 1e-30 relative: the norm
        // and the quotient each with the remainder an exact fused multiply-add gives.
        let exact = |x: f64, n2: f64| {
            let len = n2.sqrt();
            let len_lo = (-len).mul_add(len, n2) / (2.0 * len);
            let q = x / len;
            let rem = (-q).mul_add(len, x);
            (q, (rem - q * len_lo) / len)
        };
        let mut rng = HatRng::seed_from_u64(11);
        let mut worst: f64 = 0.0;
        for spread in [1e-15, 1e-10, 1e-5, 1e-4] {
            let dirs: Vec<Vec3<f64>> = (0..20_000)
                .map(|_| {
                    let z = 2.0 * uniform_f64(&mut rng) - 1.0;
                    let phi = TAU * uniform_f64(&mut rng);
                    let r = (1.0 - z * z).sqrt();
                    let len = 1.0 + spread * (2.0 * uniform_f64(&mut rng) - 1.0);
                    [r * phi.cos() * len, r * phi.sin() * len, z * len]
                })
                .collect();
            let mut units = Vec::new();
            let mut stats = VectorStats::default();
            assert!(stats.record_unit_block(&dirs, 1e-3, &mut units), "{spread}");
            let mut one = VectorStats::default();
            for (i, (u, &omega)) in units.iter().zip(&dirs).enumerate() {
                let t = Target::UniformSphere;
                assert_eq!(one.record(i as u64, omega, 1e-3, &t), Some(*u));
                let n2 = dot(omega, omega);
                for (a, x) in u.iter().zip(omega) {
                    let (hi, lo) = exact(x, n2);
                    let w = ((a - hi) - lo).abs() / ulp(hi);
                    worst = worst.max(w);
                }
            }
            assert_eq!(stats, one);
        }
        assert!(worst <= 0.501, "{worst} ulp");
    }

    #[test]
    fn counts_and_first_indices_merge_in_any_order() {
        let t = Target::UniformHemisphere {
            axis: [0.0, 0.0, 1.0],
        };
        let mut a = VectorStats::default();
        let mut b = VectorStats::default();
        assert!(a.record(0, [0.0, 0.0, 1.0], 1e-10, &t).is_some());
        assert!(a.record(5, [f64::NAN, 0.0, 1.0], 1e-10, &t).is_none());
        assert!(b.record(2, [0.0, 0.0, -1.0], 1e-10, &t).is_some());
        assert!(b.record(3, [0.0, 0.0, 1.1], 1e-10, &t).is_some());
        assert!(b.record(4, [0.0, 0.0, 0.0], 1e-10, &t).is_none());
        let mut ab = a.clone();
        ab.merge(&b);
        let mut ba = b.clone();
        ba.merge(&a);
        assert_eq!(ab, ba);
        assert_eq!((ab.non_finite, ab.first_non_finite), (2, Some(4)));
        assert_eq!((ab.non_unit, ab.first_non_unit), (1, Some(3)));
        assert_eq!((ab.out_of_support, ab.first_out_of_support), (1, Some(2)));
        assert!((ab.max_norm_error - 0.1).abs() < 1e-12);
        assert!(!ab.passed());
        assert_eq!(ab.failures().len(), 3);
    }

    #[test]
    fn huge_and_tiny_finite_vectors_are_non_unit_with_their_real_error() {
        let t = Target::UniformSphere;
        let mut a = VectorStats::default();
        let u = a.record(0, [1e300, 0.0, 0.0], 1e-10, &t).unwrap();
        assert_eq!(u, [1.0, 0.0, 0.0]);
        assert_eq!((a.non_finite, a.non_unit), (0, 1));
        assert!((a.max_norm_error / 1e300 - 1.0).abs() < 1e-12, "{a:?}");
        let u = a.record(1, [1e-300, 1e-300, 0.0], 1e-10, &t).unwrap();
        assert!((u[0] - 0.5f64.sqrt()).abs() < 1e-15);
        assert_eq!((a.non_finite, a.non_unit), (0, 2));
        a.record(2, [f64::MAX, f64::MAX, f64::MAX], 1e-10, &t)
            .unwrap();
        assert_eq!(a.max_norm_error, f64::MAX);
        assert!(a.record(3, [f64::INFINITY, 0.0, 0.0], 1e-10, &t).is_none());
        assert!(a.record(4, [0.0, 0.0, 0.0], 1e-10, &t).is_none());
        assert!(a.record(5, [1e300, f64::NAN, 0.0], 1e-10, &t).is_none());
        assert_eq!((a.non_finite, a.first_non_finite), (3, Some(3)));
        assert_eq!(a.non_unit, 3);
    }
}
