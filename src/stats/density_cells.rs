//! Cell probabilities of a lobe, from its pdf by adaptive cubature, with an error bound that
//! the tests carry into their verdicts.
//!
//! A lobe ([`crate::targets::Lobe`]) is axis-symmetric, and the cells it is tested on in its own
//! frame (lat-long rows, [`super::partitions::FittedRings`]) are bands `h0 <= h < h1` of the
//! versine `h = 1 - cos theta` cut into equal azimuth sectors. With `d omega = dh dphi`, a
//! cell's probability is exactly `(delta phi / 2 pi) * M(h0, h1)` with the band's mass
//! `M = integral_{h0}^{h1} 2 pi pdf(h) dh`, so the cubature is one-dimensional: adaptive
//! Gauss-Kronrod (7, 15) ([`crate::stats::quadrature::integrate`]) on the pdf itself, never the
//! CDF, so that a CDF wrong in its own right cannot make the test agree with it.
//!
//! The pdf of a narrow lobe varies on the scale of its median versine `m` (1e-4 for
//! `kappa = 1e4`) wherever its mass is, and on no finer one; the band is cut at the points
//! `m 2^k` inside it, so every piece sees a smooth integrand on a scale the rule resolves, and
//! bisection refines the pieces whose estimate is largest (near the peak). Each band is
//! integrated to a relative tolerance of [`REL_TOL`] of its mass, and its error estimate is the
//! sum of the pieces' `|K15 - G7|` estimates. The DESIGN rule: that error must stay far below
//! the smallest deviation a test resolves at the sample count (about `sqrt(p / n)` per cell);
//! the family checks it on every verdict (`cubature_p_range` of a family test).

use crate::error::HatboxError;
use crate::stats::quadrature::{integrate, Estimate};
use crate::targets::Lobe;
use std::f64::consts::TAU;

/// Relative tolerance of each band's mass: at `n = 1e9` a cell of probability `1e-4` has
/// relative standard deviation `3e-3`, nine orders above it.
pub const REL_TOL: f64 = 1e-12;
/// [`CellProbabilities::method`](super::CellProbabilities) of cells computed here: their
/// error bound is carried into the tests' verdicts.
pub const METHOD: &str = "adaptive Gauss-Kronrod (7, 15) on the pdf, per versine band";
/// Pieces per band before the cubature gives up and the target is refused.
const MAX_PIECES: usize = 4096;

/// The points `m 2^k` (with `m` the lobe's median versine) strictly inside `(h0, h1)`, with the
/// support's edge, between `h0` and `h1` themselves.
fn breakpoints(lobe: &Lobe, h0: f64, h1: f64) -> Vec<f64> {
    let m = lobe.median_versine().max(f64::MIN_POSITIVE);
    let mut p = vec![h0];
    let support = lobe.support_versine();
    // The support edge is a jump of the pdf; everything else is smooth.
    let mut inner: Vec<f64> = (-60..=60)
        .map(|k| m * 2f64.powi(k))
        .chain(std::iter::once(support))
        .filter(|&x| x > h0 && x < h1)
        .collect();
    inner.sort_by(f64::total_cmp);
    inner.dedup();
    p.extend(inner);
    p.push(h1);
    p
}

/// The mass of the band `h0 <= h <= h1` (`0 <= h0 <= h1 <= 2`) under the lobe, with its error
/// estimate. An error when the pdf is negative, NaN or infinite at a node, or when the
/// cubature cannot reach its tolerance.
pub fn band_mass(lobe: &Lobe, h0: f64, h1: f64) -> Result<Estimate, HatboxError> {
    let mut bad: Option<(f64, f64)> = None;
    let f = |h: f64| {
        let p = lobe.pdf_versine(h);
        if !(p.is_finite() && p >= 0.0) {
            bad.get_or_insert((h, p));
            return 0.0;
        }
        TAU * p
    };
    let scale = (lobe.cdf_versine(h1) - lobe.cdf_versine(h0)).abs();
    let e = integrate(f, &breakpoints(lobe, h0, h1), REL_TOL * scale, MAX_PIECES);
    if let Some((h, p)) = bad {
        return Err(HatboxError::Invalid(format!(
            "target '{}': its pdf is {p} at 1 - cos(theta) = {h:e}; a density must be finite and >= 0",
            lobe.name()
        )));
    }
    if !e.converged && e.abs_error > 1e-9 * scale.max(e.value) {
        return Err(HatboxError::Invalid(format!(
            "target '{}': the cubature of its pdf over 1 - cos(theta) in [{h0:e}, {h1:e}] did not converge \
             ({} +- {:e} after {} evaluations); its cell probabilities cannot be found",
            lobe.name(),
            e.value,
            e.abs_error,
            e.evaluations
        )));
    }
    Ok(e)
}

/// The masses of the bands between consecutive `edges` (ascending, from 0 to 2).
pub fn band_masses(lobe: &Lobe, edges: &[f64]) -> Result<Vec<Estimate>, HatboxError> {
    edges
        .windows(2)
        .map(|w| band_mass(lobe, w[0], w[1]))
        .collect()
}

/// The integral of the pdf over the sphere, with its error: 1 for a density.
pub fn pdf_integral(lobe: &Lobe) -> Result<Estimate, HatboxError> {
    let support = lobe.support_versine();
    let mut e = band_mass(lobe, 0.0, support)?;
    if support < 2.0 {
        let rest = band_mass(lobe, support, 2.0)?;
        e.value += rest.value;
        e.abs_error += rest.abs_error;
        e.evaluations += rest.evaluations;
    }
    Ok(e)
}

/// The cell probabilities of `nphi` equal sectors of each band between `edges`: band `j`'s
/// cells are `j * nphi .. (j + 1) * nphi`, each `M_j / nphi`. The bound is the largest band
/// error over `nphi`.
pub fn ring_sector_probabilities(
    lobe: &Lobe,
    edges: &[f64],
    nphi: usize,
) -> Result<super::CellProbabilities, HatboxError> {
    let bands = band_masses(lobe, edges)?;
    let per = 1.0 / nphi as f64;
    let mut p = Vec::with_capacity(bands.len() * nphi);
    let mut err: f64 = 0.0;
    for b in &bands {
        err = err.max(b.abs_error * per);
        p.extend(std::iter::repeat_n(b.value * per, nphi));
    }
    Ok(super::CellProbabilities {
        p,
        max_abs_error: err + 4.0 * f64::EPSILON * per,
        method: METHOD,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bands_of_narrow_lobes_match_their_cdf() {
        for (f, x) in [
            ("vmf", 1e6),
            ("vmf", 1e8),
            ("ggx", 1e-4),
            ("phong", 1e6),
            ("hg", 0.999999),
        ] {
            let l = Lobe::new(f, x).unwrap();
            let edges: Vec<f64> = (0..=16)
                .map(|i| {
                    if i == 16 {
                        2.0
                    } else {
                        l.versine_of(i as f64 / 16.0)
                    }
                })
                .collect();
            let bands = band_masses(&l, &edges).unwrap();
            for (b, w) in bands.iter().zip(edges.windows(2)) {
                let want = l.cdf_versine(w[1]) - l.cdf_versine(w[0]);
                assert!(
                    (b.value - want).abs() <= 1e-11 * want + b.abs_error,
                    "{f}:{x} [{:e}, {:e}]: {} vs {want}",
                    w[0],
                    w[1],
                    b.value
                );
                assert!(b.abs_error <= 1e-11 * want.max(1e-300), "{f}:{x}: {b:?}");
            }
            let i = pdf_integral(&l).unwrap();
            assert!((i.value - 1.0).abs() < 1e-11, "{f}:{x}: {i:?}");
        }
    }

    #[test]
    fn a_band_outside_the_support_is_empty() {
        let l = Lobe::new("ggx", 0.3).unwrap();
        let b = band_mass(&l, 1.0, 2.0).unwrap();
        assert_eq!((b.value, b.abs_error), (0.0, 0.0));
    }
}
