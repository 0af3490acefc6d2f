//! The data of the page's interactive sphere: a binned field's observed and expected counts
//! and solid angles, regrouped onto a fixed view grid of the cube (12 x 12 quads a face, 864
//! in all) so that a page holding many units stays small. The page draws the quads on a
//! sphere it rotates by dragging, and shows a quad's figures on hover (`report.js`).
//!
//! The view grid: face `f` (0..6) is the cube face where coordinate `k = f / 2` is `+1` (f
//! even) or `-1` (f odd); quad `(i, j)` of it covers `u` in `[-1 + 2 i / 12, -1 + 2 (i + 1) /
//! 12]` on coordinate `(k + 1) % 3` and `v` likewise on `(k + 2) % 3`; index `(f * 12 + j) *
//! 12 + i`. `report.js` inverts the same formulas to find the quad under the mouse.
//!
//! Regrouping: when the binning has no more cells than the view, each quad shows the cell at
//! its centre (a big cell covers several quads, each showing all of it); when it has more, each cell is given whole to the quad holding the mean direction of the
//! points of a spherical Fibonacci lattice (about 64 a cell; Gonzalez 2010, "Measurement of
//! areas on a sphere using Fibonacci and latitude-longitude lattices") that fall in it, and a
//! quad shows the sums over its cells, so every count is shown once. Cells no lattice point
//! falls in are counted as left out, and the page says how many.

use crate::figures::{CellGrid, SphereField};
use crate::geometry::Vec3;
use crate::targets::Target;
use serde_json::json;

/// Quads along a face edge of the view grid.
pub const VIEW_N: usize = 12;
const QUADS: usize = 6 * VIEW_N * VIEW_N;
/// Lattice points per binning cell, and their cap.
const POINTS_PER_CELL: usize = 64;
const MAX_POINTS: usize = 1 << 21;

fn normalized(p: Vec3<f64>) -> Vec3<f64> {
    let n = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
    [p[0] / n, p[1] / n, p[2] / n]
}

/// The quad of the view grid holding direction `d`.
fn quad_of(d: Vec3<f64>) -> usize {
    let k = (0..3)
        .max_by(|&a, &b| d[a].abs().total_cmp(&d[b].abs()))
        .unwrap_or(0);
    let f = 2 * k + usize::from(d[k] < 0.0);
    let m = d[k].abs();
    let cell = |x: f64| (((x / m + 1.0) / 2.0 * VIEW_N as f64) as usize).min(VIEW_N - 1);
    let (i, j) = (cell(d[(k + 1) % 3]), cell(d[(k + 2) % 3]));
    (f * VIEW_N + j) * VIEW_N + i
}

/// The centre direction of quad `q`.
fn quad_centre(q: usize) -> Vec3<f64> {
    let (f, rest) = (q / (VIEW_N * VIEW_N), q % (VIEW_N * VIEW_N));
    let (j, i) = (rest / VIEW_N, rest % VIEW_N);
    let k = f / 2;
    let mut p = [0.0; 3];
    p[k] = if f % 2 == 0 { 1.0 } else { -1.0 };
    p[(k + 1) % 3] = -1.0 + 2.0 * (i as f64 + 0.5) / VIEW_N as f64;
    p[(k + 2) % 3] = -1.0 + 2.0 * (j as f64 + 0.5) / VIEW_N as f64;
    normalized(p)
}

/// Point `i` of the `n`-point spherical Fibonacci lattice: z equally spaced, azimuth stepped
/// by the golden angle.
fn fibonacci(i: usize, n: usize) -> Vec3<f64> {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let z = 1.0 - (2.0 * i as f64 + 1.0) / n as f64;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = golden * i as f64;
    [r * phi.cos(), r * phi.sin(), z]
}

/// Exact solid angle of every cell (4 pi times its probability under the uniform target),
/// or None when the grid cannot give exact probabilities.
fn solid_angles(grid: &CellGrid) -> Option<Vec<f64>> {
    let four_pi = 4.0 * std::f64::consts::PI;
    match grid {
        CellGrid::Partition(p) => p
            .cell_probabilities(&Target::UniformSphere)
            .ok()
            .map(|c| c.p.iter().map(|p| p * four_pi).collect()),
        CellGrid::ThetaPhi { n_theta, n_phi } => {
            let dtheta = std::f64::consts::PI / *n_theta as f64;
            Some(
                (0..n_theta * n_phi)
                    .map(|c| {
                        let row = (c / n_phi) as f64;
                        let band = (row * dtheta).cos() - ((row + 1.0) * dtheta).cos();
                        std::f64::consts::TAU / *n_phi as f64 * band
                    })
                    .collect(),
            )
        }
    }
}

/// Which binning cells each quad shows, and how many cells were left out.
fn groups(grid: &CellGrid) -> (Vec<Vec<usize>>, usize) {
    let n = grid.len();
    let mut out = vec![Vec::new(); QUADS];
    if n <= QUADS {
        for (q, g) in out.iter_mut().enumerate() {
            g.push(grid.cell(quad_centre(q)));
        }
        return (out, 0);
    }
    let points = (n * POINTS_PER_CELL).min(MAX_POINTS);
    let mut sums = vec![[0.0f64; 3]; n];
    for i in 0..points {
        let d = fibonacci(i, points);
        let s = &mut sums[grid.cell(d).min(n - 1)];
        for a in 0..3 {
            s[a] += d[a];
        }
    }
    let mut missing = 0;
    for (c, s) in sums.iter().enumerate() {
        if s.iter().all(|v| *v == 0.0) {
            missing += 1;
        } else {
            out[quad_of(normalized(*s))].push(c);
        }
    }
    for (q, g) in out.iter_mut().enumerate() {
        if g.is_empty() {
            g.push(grid.cell(quad_centre(q)));
        }
    }
    (out, missing)
}

/// Rounds to 4 significant digits for the page.
fn sig4(v: f64) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return if v.is_finite() { v } else { -1.0 };
    }
    let mag = 10f64.powi(3 - v.abs().log10().floor() as i32);
    (v * mag).round() / mag
}

/// The JSON the page's sphere is drawn from, or None when the field has no counts:
/// `{title, binning, cells, left_out, n: VIEW_N, o: [...], e: [...], sr: [...], k: [...]}`,
/// per quad the observed and expected counts, solid angle (sr, -1 when unknown) and number
/// of binning cells summed.
pub fn view_json(field: &SphereField) -> Option<serde_json::Value> {
    let counts = field.counts.as_ref()?;
    let n = field.cells.len();
    if counts.observed.len() != n || counts.expected.len() != n || n == 0 {
        return None;
    }
    let sr = solid_angles(&field.cells);
    let (groups, left_out) = groups(&field.cells);
    let (mut o, mut e, mut s, mut k) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for g in &groups {
        o.push(g.iter().map(|&c| counts.observed[c]).sum::<u64>());
        e.push(sig4(g.iter().map(|&c| counts.expected[c]).sum::<f64>()));
        s.push(
            sr.as_ref()
                .map_or(-1.0, |sr| sig4(g.iter().map(|&c| sr[c]).sum::<f64>())),
        );
        k.push(g.len());
    }
    let binning = match &field.cells {
        CellGrid::Partition(p) => p.name(),
        CellGrid::ThetaPhi { n_theta, n_phi } => format!("theta-phi-{n_theta}x{n_phi}"),
    };
    Some(json!({
        "title": field.title,
        "binning": binning,
        "cells": n,
        "left_out": left_out,
        "n": VIEW_N,
        "o": o,
        "e": e,
        "sr": s,
        "k": k,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::CellCounts;

    fn field(n_theta: usize, n_phi: usize) -> SphereField {
        let n = n_theta * n_phi;
        SphereField::residual("t", CellGrid::ThetaPhi { n_theta, n_phi }, vec![0.0; n]).with_counts(
            CellCounts {
                observed: (0..n as u64).collect(),
                expected: vec![2.0; n],
            },
        )
    }

    #[test]
    fn every_quad_centre_maps_back_to_its_quad() {
        for q in 0..QUADS {
            assert_eq!(quad_of(quad_centre(q)), q);
        }
    }

    #[test]
    fn a_fine_binning_keeps_every_count_and_the_whole_solid_angle() {
        let f = field(64, 128);
        let v = view_json(&f).unwrap();
        let o: u64 = v["o"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_u64().unwrap())
            .sum();
        let total: u64 = (0..64 * 128).sum();
        assert_eq!(v["left_out"], 0);
        assert_eq!(o, total);
        let sr: f64 = v["sr"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .sum();
        assert!((sr - 4.0 * std::f64::consts::PI).abs() < 1e-3, "{sr}");
    }

    #[test]
    fn a_coarse_binning_shows_one_cell_per_quad() {
        let v = view_json(&field(4, 8)).unwrap();
        assert!(v["k"].as_array().unwrap().iter().all(|k| k == 1));
        assert_eq!(v["o"].as_array().unwrap().len(), QUADS);
    }
}
