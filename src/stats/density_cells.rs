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
use crate::targets::{Density, Lobe};
use std::f64::consts::TAU;

/// Relative tolerance of each band's mass: at `n = 1e9` a cell of probability `1e-4` has
/// relative standard deviation `3e-3`, nine orders above it.
pub(crate) const REL_TOL: f64 = 1e-12;
/// [`CellProbabilities::method`](super::CellProbabilities) of cells computed here: their
/// error bound is carried into the tests' verdicts.
pub const METHOD: &str = "adaptive Gauss-Kronrod (7, 15) on the pdf, per versine band";
/// An absolute floor under every tolerance: a cell probability known to 1e-20 is exact for any
/// sample count hatbox accepts (2^53 directions expect at most 1e-4 of a count from it), and
/// cells far out in a lobe's tail, whose mass is 1e-217, need not be integrated to 1e-229.
pub(crate) const ABS_FLOOR: f64 = 1e-20;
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
pub(crate) fn band_mass(lobe: &Lobe, h0: f64, h1: f64) -> Result<Estimate, HatboxError> {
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
    let e = integrate(
        f,
        &breakpoints(lobe, h0, h1),
        REL_TOL * scale + ABS_FLOOR,
        MAX_PIECES,
    );
    if let Some((h, p)) = bad {
        return Err(HatboxError::Invalid(format!(
            "target '{}': its pdf is {p} at 1 - cos(theta) = {h:e}; a density must be finite and >= 0",
            lobe.name()
        )));
    }
    if !e.converged && e.abs_error > 1e-9 * scale.max(e.value) + ABS_FLOOR {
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
pub(crate) fn band_masses(lobe: &Lobe, edges: &[f64]) -> Result<Vec<Estimate>, HatboxError> {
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
pub(crate) fn ring_sector_probabilities(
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

/// The direction at versine `h` and azimuth `phi` about +z.
#[inline]
fn direction(h: f64, phi: f64) -> crate::geometry::Vec3<f64> {
    let s = (h * (2.0 - h)).max(0.0).sqrt();
    let (sp, cp) = phi.sin_cos();
    [s * cp, s * sp, 1.0 - h]
}

/// `h0`, the points `h1 2^-k` above `max(h0, 1e-18 h1)` when the band spans more than a
/// factor 4 (so a mode at either end is resolved on every scale), the support edge, `h1`.
fn band_points(h0: f64, h1: f64, support: f64) -> Vec<f64> {
    let mut p = vec![h0];
    if h0 == 0.0 || h1 / h0 > 4.0 {
        let floor = h0.max(1e-18 * h1);
        let mut x = h1 * 0.5;
        let mut inner = Vec::new();
        while x > floor {
            inner.push(x);
            x *= 0.5;
        }
        inner.reverse();
        p.extend(inner);
    }
    if support > h0 && support < h1 {
        p.push(support);
        p.sort_by(f64::total_cmp);
    }
    p.push(h1);
    p
}

/// A pdf value a density may take: finite and `>= 0`; otherwise the place it failed.
struct PdfGuard {
    bad: std::sync::Mutex<Option<(f64, f64, f64)>>,
}

impl PdfGuard {
    fn eval(&self, d: &Density, h: f64, phi: f64) -> f64 {
        let p = d.pdf(direction(h, phi));
        if p.is_finite() && p >= 0.0 {
            p
        } else {
            self.bad.lock().unwrap().get_or_insert((h, phi, p));
            0.0
        }
    }
}

/// The mass of the cell `h0 <= h <= h1`, `phi0 <= phi <= phi1` of a density about +z (its
/// pdf in local coordinates) by nested adaptive Gauss-Kronrod: in `phi` inside, in `h`
/// outside. The error adds the outer estimate and the inner ones at their largest relative
/// size times the cell's mass.
fn cell_mass(
    d: &Density,
    guard: &PdfGuard,
    (h0, h1): (f64, f64),
    (phi0, phi1): (f64, f64),
) -> Result<Estimate, HatboxError> {
    let base_phi: Vec<f64> = (0..=4)
        .map(|i| phi0 + (phi1 - phi0) * i as f64 / 4.0)
        .collect();
    let phi_points = |h: f64| -> Vec<f64> {
        let mut p = base_phi.clone();
        p.extend(
            d.azimuth_breakpoints(h)
                .into_iter()
                .map(|x| x.rem_euclid(TAU))
                .filter(|&x| x > phi0 && x < phi1),
        );
        p.sort_by(f64::total_cmp);
        p
    };
    let worst_inner = std::cell::Cell::new(0.0f64);
    let inner_failed = std::cell::Cell::new(false);
    let inner = |h: f64| {
        let f = |phi: f64| guard.eval(d, h, phi);
        let pts = phi_points(h);
        let coarse = integrate(f, &pts, f64::INFINITY, 1).value.abs();
        let e = integrate(f, &pts, REL_TOL * 0.1 * coarse + ABS_FLOOR, MAX_PIECES);
        if !e.converged && e.abs_error > 1e-9 * e.value.abs() + ABS_FLOOR {
            inner_failed.set(true);
        }
        if e.value != 0.0 {
            worst_inner.set(worst_inner.get().max(e.abs_error / e.value.abs()));
        }
        e.value
    };
    let mut points = band_points(h0, h1, d.support());
    points.extend(
        d.versine_breakpoints()
            .iter()
            .copied()
            .filter(|&x| x > h0 && x < h1),
    );
    points.sort_by(f64::total_cmp);
    let coarse = integrate(&inner, &points, f64::INFINITY, 1).value.abs();
    let e = integrate(&inner, &points, REL_TOL * coarse + ABS_FLOOR, MAX_PIECES);
    if !e.converged && e.abs_error > 1e-9 * coarse.max(e.value.abs()) + ABS_FLOOR
        || inner_failed.get()
    {
        return Err(HatboxError::Invalid(format!(
            "target '{}': the cubature of its pdf over 1 - cos(theta) in [{h0:e}, {h1:e}], phi in [{phi0:.4}, {phi1:.4}] \
             did not converge ({} +- {:e}); its cell probabilities cannot be found",
            d.name(),
            e.value,
            e.abs_error
        )));
    }
    Ok(Estimate {
        abs_error: e.abs_error + worst_inner.get() * e.value.abs(),
        ..e
    })
}

fn refuse_bad_values(d: &Density, guard: &PdfGuard) -> Result<(), HatboxError> {
    match *guard.bad.lock().unwrap() {
        Some((h, phi, p)) => Err(HatboxError::Invalid(format!(
            "target '{}': its pdf is {p} at 1 - cos(theta) = {h:e}, phi = {phi:.6} about its axis; \
             a density must be finite and >= 0 everywhere",
            d.name()
        ))),
        None => Ok(()),
    }
}

/// Cell probabilities of `nphi` equal sectors of each band between `edges`, for a density
/// given by its pdf alone (in local coordinates about +z), cell by cell in parallel.
pub(crate) fn density_ring_sector_probabilities(
    d: &Density,
    edges: &[f64],
    nphi: usize,
) -> Result<super::CellProbabilities, HatboxError> {
    use rayon::prelude::*;
    let guard = PdfGuard {
        bad: std::sync::Mutex::new(None),
    };
    let step = TAU / nphi as f64;
    let cells: Vec<(usize, usize)> = (0..edges.len() - 1)
        .flat_map(|j| (0..nphi).map(move |i| (j, i)))
        .collect();
    let masses: Result<Vec<Estimate>, HatboxError> = cells
        .par_iter()
        .map(|&(j, i)| {
            cell_mass(
                d,
                &guard,
                (edges[j], edges[j + 1]),
                (step * i as f64, step * (i + 1) as f64),
            )
        })
        .collect();
    refuse_bad_values(d, &guard)?;
    let masses = masses?;
    let err = masses.iter().map(|m| m.abs_error).fold(0.0, f64::max);
    Ok(super::CellProbabilities {
        p: masses.iter().map(|m| m.value).collect(),
        max_abs_error: err + 4.0 * f64::EPSILON / (edges.len() * nphi) as f64,
        method: METHOD,
    })
}

/// The integral of a density's pdf (local coordinates about +z) over the sphere, and ring
/// edges of about equal mass: `rings + 1` versines from 0 to 2, from the cumulative mass of
/// 242 bands (geometric in `h` down to `2^-59`), interpolated linearly inside a band. The
/// edges only shape the cells; their probabilities come from [`density_ring_sector_probabilities`].
pub(crate) fn density_integral_and_rings(
    d: &Density,
    rings: usize,
) -> Result<(Estimate, Vec<f64>), HatboxError> {
    use rayon::prelude::*;
    let guard = PdfGuard {
        bad: std::sync::Mutex::new(None),
    };
    let mut grid: Vec<f64> = (0..=240)
        .map(|k| 2.0 * 2f64.powf(-(k as f64) / 4.0))
        .collect();
    grid.push(0.0);
    let s = d.support();
    if s < 2.0 {
        grid.push(s);
    }
    grid.sort_by(f64::total_cmp);
    grid.dedup();
    let bands: Result<Vec<Estimate>, HatboxError> = grid
        .par_windows(2)
        .map(|w| cell_mass(d, &guard, (w[0], w[1]), (0.0, TAU)))
        .collect();
    refuse_bad_values(d, &guard)?;
    let bands = bands?;
    let total = Estimate {
        value: bands.iter().map(|b| b.value).sum(),
        abs_error: bands.iter().map(|b| b.abs_error).sum(),
        converged: true,
        evaluations: bands.iter().map(|b| b.evaluations).sum(),
    };
    if !(total.value > 0.0 && total.value.is_finite()) {
        return Err(HatboxError::Invalid(format!(
            "target '{}': its pdf integrates to {} over the sphere; a density has integral 1",
            d.name(),
            total.value
        )));
    }
    let mut edges = vec![0.0];
    let mut cum = 0.0;
    let mut j = 1;
    for (w, b) in grid.windows(2).zip(&bands) {
        while j < rings && cum + b.value >= total.value * j as f64 / rings as f64 {
            let want = total.value * j as f64 / rings as f64 - cum;
            let t = if b.value > 0.0 {
                (want / b.value).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let h = (w[0] + t * (w[1] - w[0])).max(*edges.last().unwrap());
            edges.push(h);
            j += 1;
        }
        cum += b.value;
    }
    while edges.len() < rings {
        edges.push(*edges.last().unwrap());
    }
    edges.push(2.0);
    Ok((total, edges))
}

#[cfg(test)]
mod density_tests {
    use super::*;

    #[test]
    fn a_closure_density_matches_the_lobe_it_computes() {
        for (f, x) in [("vmf", 1e4), ("ggx", 0.05), ("hg", 0.9)] {
            let lobe = Lobe::new(f, x).unwrap();
            let d = Density::new(lobe.name(), move |w| {
                lobe.pdf_versine(crate::stats::partitions::versine_about_z(w))
            })
            .support_versine(lobe.support_versine());
            let (total, edges) = density_integral_and_rings(&d, 8).unwrap();
            assert!((total.value - 1.0).abs() < 1e-10, "{f}: {total:?}");
            let cp = density_ring_sector_probabilities(&d, &edges, 4).unwrap();
            let exact = ring_sector_probabilities(&lobe, &edges, 4).unwrap();
            for (a, b) in cp.p.iter().zip(&exact.p) {
                assert!(
                    (a - b).abs() <= 1e-11 * b.max(1e-6) + cp.max_abs_error,
                    "{f}: {a} vs {b}"
                );
            }
            // The rings hold about equal mass.
            for k in 0..8 {
                let ring: f64 = exact.p[4 * k..4 * k + 4].iter().sum();
                assert!((ring - 0.125).abs() < 0.02, "{f}: ring {k} holds {ring}");
            }
        }
    }

    #[test]
    fn a_pdf_with_a_nan_or_a_negative_value_is_refused() {
        let d = Density::new("bad", |w: crate::geometry::Vec3<f64>| {
            if w[2] < -0.5 {
                f64::NAN
            } else {
                0.25 / std::f64::consts::PI
            }
        });
        let e = density_integral_and_rings(&d, 4).unwrap_err().to_string();
        assert!(e.contains("NaN") && e.contains("finite and >= 0"), "{e}");
        let d = Density::new("neg", |w: crate::geometry::Vec3<f64>| w[0]);
        let e = density_integral_and_rings(&d, 4).unwrap_err().to_string();
        assert!(e.contains("finite and >= 0"), "{e}");
    }

    #[test]
    fn an_unnormalized_pdf_reports_its_integral() {
        let d = Density::new("twice", |_| 0.5 / std::f64::consts::PI);
        let (total, _) = density_integral_and_rings(&d, 4).unwrap();
        assert!((total.value - 2.0).abs() < 1e-10, "{total:?}");
    }
}
