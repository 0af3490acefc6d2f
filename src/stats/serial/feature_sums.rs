//! The serial moments besides the lag-1 products, derived from the harmonic sums of the same
//! directions ([`SerialMoments`]' type doc gives the identities): the features' sums, the sums
//! of the pairs' first and second members, and the sums of the features' products through
//! the harmonic expansion of a product on the sphere.

use super::{SerialMoments, DIM};
use crate::stats::quadrature::gauss_legendre_7;
use crate::stats::sobolev::SobolevAccumulator;
use crate::stats::spherical_harmonics as sh;

/// `(c_ab, c_abk)` with `P_a P_b = c_ab + sum_k c_abk P_k` on the unit sphere, for the
/// features `a <= b < DIM` and all the harmonic polynomials `k` of degrees 1 to 4
/// ([`sh::polynomials`]), from the projections `c_ab = (1 / 4 pi) int P_a P_b dω` and
/// `c_abk = int P_a P_b P_k dω / int P_k^2 dω` (the harmonics are orthogonal, and the
/// product has no component of degree above 4). The integrands are polynomials of degree at
/// most 8 on the sphere: the seven-point Gauss-Legendre rule in `z` (exact to degree 13)
/// times sixteen equal steps in `phi` (exact for trigonometric degree below 16) integrates
/// them exactly, up to rounding.
pub(crate) fn square_coefficients() -> [[(f64, [f64; sh::COUNT]); DIM]; DIM] {
    let mut c = [[(0.0, [0.0; sh::COUNT]); DIM]; DIM];
    let mut norm2 = [0.0; sh::COUNT];
    const STEPS: usize = 16;
    for (z, wz) in gauss_legendre_7(-1.0, 1.0) {
        let r = ((1.0 - z) * (1.0 + z)).sqrt();
        for j in 0..STEPS {
            let phi = std::f64::consts::TAU * (j as f64 + 0.5) / STEPS as f64;
            let w = wz * std::f64::consts::TAU / STEPS as f64;
            let p = sh::polynomials([r * phi.cos(), r * phi.sin(), z]);
            for (n2, pk) in norm2.iter_mut().zip(&p) {
                *n2 += w * pk * pk;
            }
            for a in 0..DIM {
                for b in a..DIM {
                    let ab = w * p[a] * p[b];
                    c[a][b].0 += ab;
                    for (ck, pk) in c[a][b].1.iter_mut().zip(&p) {
                        *ck += ab * pk;
                    }
                }
            }
        }
    }
    for row in c.iter_mut() {
        for (constant, ks) in row.iter_mut() {
            *constant /= 4.0 * std::f64::consts::PI;
            for (ck, n2) in ks.iter_mut().zip(&norm2) {
                *ck /= n2;
            }
        }
    }
    c
}

impl SerialMoments {
    /// The sums of the features, of the pairs' first and second members, and of the
    /// features' products, from the harmonic sums of the same directions (the type doc).
    pub(super) fn feature_sums(&self, harmonics: &SobolevAccumulator) -> FeatureSums {
        let s = harmonics.polynomial_sums();
        let n = self.n as f64;
        let sum: [f64; DIM] = std::array::from_fn(|a| s[a]);
        let ends = |merged: &[f64; DIM], open: &Option<[f64; DIM]>| -> [f64; DIM] {
            std::array::from_fn(|a| merged[a] + open.map_or(0.0, |f| f[a]))
        };
        let (firsts, lasts) = (
            ends(&self.merged_firsts, &self.first),
            ends(&self.merged_lasts, &self.previous),
        );
        let mut square = [[0.0; DIM]; DIM];
        for (a, row) in square_coefficients().iter().enumerate() {
            for (b, (constant, ks)) in row.iter().enumerate().skip(a) {
                let v = n * constant + ks.iter().zip(&s).map(|(c, sk)| c * sk).sum::<f64>();
                (square[a][b], square[b][a]) = (v, v);
            }
        }
        FeatureSums {
            n,
            sum,
            sum_first: std::array::from_fn(|a| sum[a] - lasts[a]),
            sum_second: std::array::from_fn(|a| sum[a] - firsts[a]),
            square,
        }
    }
}

/// What the moments need besides the lag-1 products ([`SerialMoments::feature_sums`]).
pub(super) struct FeatureSums {
    pub(super) n: f64,
    pub(super) sum: [f64; DIM],
    pub(super) sum_first: [f64; DIM],
    pub(super) sum_second: [f64; DIM],
    /// Symmetric.
    pub(super) square: [[f64; DIM]; DIM],
}
