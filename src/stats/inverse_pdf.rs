//! A test of directions against the pdf their sampler reported with them, from the samples and
//! their reported values alone: the importance-weighted mass of cells.
//!
//! Let `W_1..W_n` be independent with density `q` on the sphere and `p(W_i)` the pdf the sampler
//! reported for each. If the sampler is right, `q = p` on its support `S`, and for any cell `c`
//!
//! `E[1_c(W) / p(W)] = integral_{c and S} q / p d omega = |c and S|`,
//!
//! the cell's solid angle inside the support, and with any known weight `psi(omega)`,
//! `E[1_c psi / p] = integral_{c and S} psi d omega` (Horvitz and Thompson, "A generalization of sampling
//! without replacement from a finite universe", J. Amer. Statist. Assoc. 47(260), 1952; the
//! importance-sampling identity). No pdf is evaluated anywhere but at the samples, so the test
//! serves files written by any program. With `Y_c = 1_c(W) psi(W) / p(W)` over the `M` tested
//! cells, `ybar` their means, `m2_c` the means of `Y_c^2` and `a_c` the cells' integrals of
//! `psi`, the
//! covariance of `Y` is `D - a a^T` with `D = diag(E[Y_c^2])` (each direction lies in one cell),
//! estimated by `Dhat - ybar ybar^T`, and
//!
//! `Q = n d^T (Dhat - ybar ybar^T)^-1 d,  d = ybar - a`
//!
//! is asymptotically chi-square with `M` degrees of freedom (the multivariate central limit
//! theorem with a consistent covariance estimate; Hotelling's statistic for large `n`). By the
//! Sherman-Morrison formula, with `s = sum ybar_c^2 / m2_c` and `t = sum d_c ybar_c / m2_c`,
//!
//! `Q = n (sum d_c^2 / m2_c + t^2 / (1 - s))`.
//!
//! `s <= ` (the fraction of directions in tested cells) `<= 1` by Cauchy-Schwarz. It reaches 1
//! only when every direction lies in a tested cell and `1 / p` is the same for all of them (a
//! uniform law whose whole support is tested): then `sum_c Y_c = 1 / p` has no variance, the
//! covariance is singular, and `D^-1` is a generalized inverse of it on the other directions
//! (`Sigma D^-1 Sigma = Sigma` when `a^T D^-1 a = 1`), so `Q = n sum d_c^2 / m2_c` with `M - 1`
//! degrees of freedom, and the one constrained direction, `t = 0`, is the normalization
//! `1 / p = |S|`, checked exactly.
//!
//! The weights `1 / p` are heavy-tailed wherever `p` is small: GGX normals at the horizon have
//! `P(1 / p > x) ~ x^-2`, an infinite variance. The weight `psi` and the cells decide how heavy
//! the tails a test sees can be ([`crate::checks::reported_density`] tapers `psi` to 0 at the
//! support's edge and fits the cells to part of the sample before the test); the statistic here
//! assumes only that each tested cell's weights have a finite variance.

use super::chi_square::chi_square_limit_stat;
use super::{PValue, TestStat};
use serde_json::json;

/// How close to 1 `s` may come before the covariance counts as singular (see the module doc).
const SINGULAR: f64 = 1e-9;
/// Relative tolerance of the normalization when the covariance is singular: f32 round-off of a
/// reported pdf is 6e-8 relative, so a sum of them stays far inside it.
const NORMALIZATION_TOLERANCE: f64 = 1e-5;

/// Per-cell sums of the weights `1 / p` of one sample, compensated (Neumaier) so that 1e9 terms
/// lose nothing to the summation order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct InversePdfSums {
    /// Directions in the sample, tested cell or not.
    pub n: u64,
    /// Directions in each tested cell.
    pub count: Vec<u64>,
    sum_w: Vec<(f64, f64)>,
    sum_w2: Vec<(f64, f64)>,
}

#[inline]
fn add_compensated(acc: &mut (f64, f64), x: f64) {
    let t = acc.0 + x;
    acc.1 += if acc.0.abs() >= x.abs() {
        (acc.0 - t) + x
    } else {
        (x - t) + acc.0
    };
    acc.0 = t;
}

impl InversePdfSums {
    /// Empty sums over `cells` tested cells.
    pub fn new(cells: usize) -> InversePdfSums {
        InversePdfSums {
            n: 0,
            count: vec![0; cells],
            sum_w: vec![(0.0, 0.0); cells],
            sum_w2: vec![(0.0, 0.0); cells],
        }
    }

    /// Records one direction: in tested cell `cell` (or none) with weight `w = psi / p`.
    pub fn add(&mut self, cell: Option<usize>, w: f64) {
        self.n += 1;
        if let Some(c) = cell {
            self.count[c] += 1;
            add_compensated(&mut self.sum_w[c], w);
            add_compensated(&mut self.sum_w2[c], w * w);
        }
    }

    /// `sum of 1 / p` over cell `c`.
    pub fn sum_w(&self, c: usize) -> f64 {
        self.sum_w[c].0 + self.sum_w[c].1
    }

    /// `sum of 1 / p^2` over cell `c`.
    pub fn sum_w2(&self, c: usize) -> f64 {
        self.sum_w2[c].0 + self.sum_w2[c].1
    }
}

/// A tested cell's estimated solid angle against its true one.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct CellMass {
    /// The cell's index among the tested cells.
    pub cell: usize,
    /// Directions that fell in it.
    pub directions: u64,
    /// `(1 / n) sum psi / p` over the cell: its integral of `psi`, if the pdfs are right.
    pub estimate: f64,
    /// The cell's integral of `psi` inside the declared support (its solid angle, away from
    /// the support's edge).
    pub solid_angle: f64,
    /// `(estimate - solid_angle)` over its estimated standard deviation.
    pub z: f64,
}

/// The statistic `Q` on the cells with solid angles `areas` (one per cell of `sums`), and the
/// cell that deviates most. `expected[c]` is how many directions cell `c` was expected to get
/// (from the pilot that chose it): a tested cell that got none contributes that many to `Q`, the
/// weight of an empty cell in Pearson's statistic.
pub fn inverse_pdf_test(
    name: &str,
    sums: &InversePdfSums,
    areas: &[f64],
    expected: &[f64],
) -> Result<(TestStat, Option<CellMass>), String> {
    let m = areas.len();
    if m == 0 {
        return Err("no cell is covered well enough to be tested".into());
    }
    if sums.n == 0 {
        return Err("no direction after the pilot".into());
    }
    let n = sums.n as f64;
    let (mut q0, mut s, mut t) = (0.0, 0.0, 0.0);
    let mut worst: Option<CellMass> = None;
    for c in 0..m {
        let ybar = sums.sum_w(c) / n;
        let d = ybar - areas[c];
        // An empty cell has no weights to estimate its variance from: with constant weights
        // `a / P` its `E[Y^2]` is `a^2 / P`, `P = expected / n`.
        let m2 = if sums.count[c] == 0 {
            areas[c] * areas[c] * n / expected[c].max(1.0)
        } else {
            sums.sum_w2(c) / n
        };
        q0 += d * d / m2;
        s += ybar * ybar / m2;
        t += d * ybar / m2;
        let var = ((m2 - ybar * ybar) / n).max(m2 / (n * n));
        let z = d / var.sqrt();
        if worst.is_none_or(|w| z.abs() > w.z.abs()) {
            worst = Some(CellMass {
                cell: c,
                directions: sums.count[c],
                estimate: ybar,
                solid_angle: areas[c],
                z,
            });
        }
    }
    let total_area: f64 = areas.iter().sum();
    let mut stat = if 1.0 - s > SINGULAR {
        let q = n * (q0 + t * t / (1.0 - s));
        chi_square_limit_stat(name, q, m as f64)
    } else {
        // Every direction in a tested cell with one weight: the normalization is exact or wrong.
        let total: f64 = (0..m).map(|c| sums.sum_w(c)).sum::<f64>() / n;
        let rel = (total - total_area) / total_area;
        let mut st = chi_square_limit_stat(name, n * q0, (m as f64 - 1.0).max(1.0));
        if rel.abs() > NORMALIZATION_TOLERANCE {
            st.p_value = PValue::from_sf(0.0);
            st.statistic = f64::INFINITY;
        }
        st.metrics
            .insert("singular_normalization_error".into(), json!(rel));
        st
    };
    stat.metrics.insert("cells".into(), json!(m));
    stat.metrics
        .insert("tested_solid_angle".into(), json!(total_area));
    Ok((stat, worst))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Directions of the uniform sphere binned into `k` equal zones by `z`, each with the exact
    /// pdf or a scaled one.
    fn uniform_zones(n: u64, k: usize, seed: u64, scale: f64) -> InversePdfSums {
        use rand::{Rng, SeedableRng};
        let mut rng = crate::rng::HatRng::seed_from_u64(seed);
        let mut s = InversePdfSums::new(k);
        for _ in 0..n {
            let z: f64 = rng.random::<f64>() * 2.0 - 1.0;
            let c = (((1.0 - z) / 2.0 * k as f64) as usize).min(k - 1);
            // The last zone is not tested, so the covariance is regular.
            let cell = (c + 1 < k).then_some(c);
            s.add(cell, 4.0 * PI / scale);
        }
        s
    }

    #[test]
    fn right_pdfs_give_a_moderate_statistic_and_a_scaled_pdf_a_huge_one() {
        let k = 8;
        let areas = vec![4.0 * PI / k as f64; k - 1];
        let expected = vec![1e4; k - 1];
        let right = uniform_zones(80_000, k, 7, 1.0);
        let (st, _) = inverse_pdf_test("t", &right, &areas, &expected).unwrap();
        // chi2(7): P(Q > 29.9) = 1e-4.
        assert!(st.statistic < 29.9, "{}", st.statistic);
        let wrong = uniform_zones(80_000, k, 7, 1.01);
        let (st, worst) = inverse_pdf_test("t", &wrong, &areas, &expected).unwrap();
        // A 1% scale moves the tested 7/8 of the sphere by 7.5 of its standard deviations.
        assert!(st.p_value.value < 1e-6, "{:?}", st.p_value);
        // Every cell reads 1% light, so the most deviant one is light too.
        assert!(worst.unwrap().z < 0.0);
    }

    #[test]
    fn a_uniform_law_with_every_cell_tested_is_singular_and_checks_its_normalization() {
        use rand::{Rng, SeedableRng};
        let mut rng = crate::rng::HatRng::seed_from_u64(3);
        let k = 4;
        let areas = vec![PI; k];
        let expected = vec![1e3; k];
        for (scale, ok) in [(1.0, true), (1.001, false)] {
            let mut s = InversePdfSums::new(k);
            for _ in 0..4000 {
                let c = ((rng.random::<f64>() * k as f64) as usize).min(k - 1);
                s.add(Some(c), 4.0 * PI / scale);
            }
            let (st, _) = inverse_pdf_test("t", &s, &areas, &expected).unwrap();
            assert_eq!(st.dof, Some(3.0));
            assert_eq!(st.p_value.value > 1e-4, ok, "{scale}: {:?}", st.p_value);
        }
    }

    #[test]
    fn an_empty_tested_cell_counts_as_its_expected_directions() {
        let mut s = InversePdfSums::new(2);
        for _ in 0..1000 {
            s.add(Some(0), 4.0 * PI);
            s.add(None, 4.0 * PI);
        }
        // Cell 0 holds its right mass (half the directions, a half sphere); cell 1 none.
        let (st, worst) = inverse_pdf_test("t", &s, &[2.0 * PI, PI], &[1000.0, 500.0]).unwrap();
        assert!(st.statistic >= 500.0 && st.p_value.value < 1e-50);
        assert_eq!(worst.unwrap().cell, 1);
    }

    #[test]
    fn nothing_to_test_is_an_error_not_a_pass() {
        let s = InversePdfSums::new(0);
        assert!(inverse_pdf_test("t", &s, &[], &[]).is_err());
    }
}
