//! Latitude-longitude cells with equal steps in phi and in theta, and exact areas.
//!
//! Cell `(i, j)` covers `phi in [2 pi i / NPHI, 2 pi (i+1) / NPHI)` and
//! `theta in [pi j / NTHETA, pi (j+1) / NTHETA)`, theta from +z; its index is `j NPHI + i`.
//! Steps are equal in theta, never in z: cells equal in z would be the equal-area cylindrical
//! map's own texels, and binning that sampler by them would only test its random numbers.
//! (Equal steps in theta are the naive lat-long map's texels instead; the areas below are the
//! sphere's, so that map's pile-up at the poles shows as it should.)
//!
//! With `d omega = sin theta d theta d phi`, a cell's probability is
//! `(delta phi) int p sin theta d theta` over its theta range clipped to the support, in
//! product-of-sines forms that do not cancel for thin rows or tiny caps:
//! - solid angle: `delta phi (cos a - cos b)`, `cos a - cos b = 2 sin((a + b)/2) sin((b - a)/2)`;
//! - cosine weight `cos theta / pi`: `(delta phi / pi) (sin^2 b - sin^2 a) / 2`, with
//!   `sin^2 b - sin^2 a = sin(b - a) sin(b + a)`;
//! - a lobe: `(delta phi / 2 pi)` times its mass in the row's versine band, by cubature of its
//!   pdf ([`crate::stats::density_cells`]).

use super::sorted_edges::SortedEdges;
use super::{check_size, AxialDensity, AxialKind};
use crate::error::HatboxError;
use crate::fastmath::{select_f64, with_widest_vectors};
use crate::geometry::Vec3;
use crate::stats::{CellProbabilities, Partition, LOOKUP_BLOCK};
use crate::targets::Target;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// `NPHI x NTHETA` cells, equal steps in phi and theta.
///
/// The cell of a direction is found without trigonometry, which costs more than the rest of
/// a test's work per direction: the row by comparing `-z` with the sorted `-cos(theta_j)` of
/// the inner row edges, the column by comparing a pseudo-angle (the "diamond angle", a
/// monotone function of phi computed with one division) with the pseudo-angles of the inner
/// column edges. Both are bucket-table look-ups (`SortedEdges`); the result equals the cell
/// of `(theta, phi)` except within rounding of an edge.
#[derive(Clone, Debug, PartialEq)]
pub struct LatLongCells {
    nphi: usize,
    ntheta: usize,
    /// `-cos(theta_j)` for j = 1 .. ntheta - 1, increasing.
    neg_cos_edges: SortedEdges,
    /// `diamond_angle(cos phi_i, sin phi_i)` for i = 1 .. nphi - 1, increasing.
    diamond_edges: SortedEdges,
}

/// A monotone stand-in for `phi in [0, 2 pi)`: `y / (|x| + |y|)` unfolded over the four
/// quadrants into [0, 4). Ordering directions by it orders them by azimuth.
///
/// Branch-free (the quadrant of a random direction is unpredictable): the quadrant's base and
/// the coordinate that grows with phi across it (`y`, `|x|`, `|y|`, `x`) are picked by
/// masked selects; `0 + y / s` is `y / s` bit for bit for `y >= 0`.
#[inline(always)]
pub(crate) fn diamond_angle(x: f64, y: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let s = ax + ay;
    let (upper, right) = (y >= 0.0, x >= 0.0);
    let grows = select_f64(upper == right, ay, ax);
    let base = select_f64(
        upper,
        select_f64(right, 0.0, 1.0),
        select_f64(right, 3.0, 2.0),
    );
    // Zero and NaN sums (a pole, a non-finite vector) give 0.
    select_f64(s > 0.0, base + grows / s, 0.0)
}

/// The look-up keys of [`LatLongCells::cell`], `(-z / |omega|, diamond_angle(x, y))`, for
/// vectors whose squared length is within `[1e-200, 1e200]`, with the same operations and so
/// the same bits; NaN first for the others, which `cell` rescales first. Branch-free, so that
/// a block of them vectorizes.
#[inline(always)]
fn look_up_keys([x, y, z]: Vec3<f64>) -> (f64, f64) {
    let len2 = x * x + y * y + z * z;
    let len = len2.sqrt();
    let nz = select_f64(len > 0.0, -z / len, 0.0);
    let in_range = (1e-200..=1e200).contains(&len2);
    (select_f64(in_range, nz, f64::NAN), diamond_angle(x, y))
}

/// `cos a - cos b` without cancellation.
fn cos_difference(a: f64, b: f64) -> f64 {
    2.0 * (0.5 * (a + b)).sin() * (0.5 * (b - a)).sin()
}

impl LatLongCells {
    /// `nphi x ntheta` cells, both >= 1, at most [`super::MAX_CELLS`] in all.
    pub fn new(nphi: usize, ntheta: usize) -> Result<LatLongCells, HatboxError> {
        check_size(
            &format!("lat-long:{nphi}x{ntheta}"),
            nphi.checked_mul(ntheta),
        )?;
        let neg_cos_edges = (1..ntheta)
            .map(|j| -(PI * j as f64 / ntheta as f64).cos())
            .collect();
        let diamond_edges = (1..nphi)
            .map(|i| {
                let (s, c) = (TAU * i as f64 / nphi as f64).sin_cos();
                diamond_angle(c, s)
            })
            .collect();
        // At most buckets narrower than the closest edges (at the poles, 1 - cos(pi /
        // ntheta)): enough that no bucket holds more than two edges.
        Ok(LatLongCells {
            nphi,
            ntheta,
            neg_cos_edges: SortedEdges::new(neg_cos_edges, -1.0, 1.0, (64 * ntheta).min(1 << 16)),
            diamond_edges: SortedEdges::new(diamond_edges, 0.0, 4.0, (8 * nphi).min(1 << 16)),
        })
    }

    /// The cell whose row holds `-z` (of the unit vector) and whose column holds the
    /// diamond angle.
    #[inline(always)]
    fn cell_of_keys(&self, nz: f64, diamond: f64) -> usize {
        let j = self.neg_cos_edges.count_at_most(nz);
        let i = self.diamond_edges.count_at_most(diamond);
        self.cell_of_counts(j, i)
    }

    /// The cell above `j` row edges and right of `i` column edges.
    #[inline(always)]
    fn cell_of_counts(&self, j: usize, i: usize) -> usize {
        j.min(self.ntheta - 1) * self.nphi + i.min(self.nphi - 1)
    }

    /// `(theta_j, theta_{j+1})` of row j.
    pub(crate) fn theta_edges(&self, j: usize) -> (f64, f64) {
        let n = self.ntheta as f64;
        (PI * j as f64 / n, PI * (j + 1) as f64 / n)
    }
}

impl Partition for LatLongCells {
    fn name(&self) -> String {
        format!("lat-long-{}x{}", self.nphi, self.ntheta)
    }

    fn len(&self) -> usize {
        self.nphi * self.ntheta
    }

    #[inline]
    fn count_into(&self, dirs: &[Vec3<f64>], counts: &mut [u32]) {
        with_widest_vectors(
            #[inline(always)]
            || {
                // Two passes a block: the arithmetic (a square root and two divisions a
                // direction, and the keys' buckets) vectorizes, and the table reads after it
                // overlap across directions instead of queueing behind it.
                let mut keys = [(0.0, 0.0); LOOKUP_BLOCK];
                let mut buckets = [(0u32, 0u32); LOOKUP_BLOCK];
                let mut cells = [0u32; LOOKUP_BLOCK];
                let (rows, columns) = (&self.neg_cos_edges, &self.diamond_edges);
                let (nphi, last_row, last_column) = (
                    self.nphi as u32,
                    self.ntheta as u32 - 1,
                    self.nphi as u32 - 1,
                );
                for block in dirs.chunks(LOOKUP_BLOCK) {
                    for (k, &omega) in keys.iter_mut().zip(block) {
                        *k = look_up_keys(omega);
                    }
                    let mut any_nan = false;
                    for (b, &(nz, diamond)) in buckets.iter_mut().zip(&keys) {
                        *b = (rows.bucket(nz) as u32, columns.bucket(diamond) as u32);
                        any_nan |= nz.is_nan();
                    }
                    if let (Some(row_table), Some(column_table)) =
                        (rows.sparse_view(), columns.sparse_view())
                    {
                        // No branch and no bounds check, one edge read a table, one direction
                        // at a time (the compiler does not gather these reads, in the AVX2 or
                        // the AVX-512 build); a NaN key gives some cell in range here, whose
                        // count is moved below to the exact one.
                        let cells = &mut cells[..block.len()];
                        for ((c, &(nz, diamond)), &(row, column)) in
                            cells.iter_mut().zip(&keys).zip(&buckets)
                        {
                            let j = row_table.count_in_bucket(row, nz).min(last_row);
                            let i = column_table.count_in_bucket(column, diamond);
                            *c = j * nphi + i.min(last_column);
                        }
                        // The counts without reading the directions again, then the rare
                        // vectors whose squared length is outside [1e-200, 1e200] (or NaN).
                        for &c in cells.iter() {
                            counts[c as usize] += 1;
                        }
                        if any_nan {
                            for ((&c, &(nz, _)), &omega) in cells.iter().zip(&keys).zip(block) {
                                if nz.is_nan() {
                                    counts[c as usize] -= 1;
                                    counts[self.cell(omega)] += 1;
                                }
                            }
                        }
                        continue;
                    }
                    for ((&(nz, diamond), &(row, column)), &omega) in
                        keys.iter().zip(&buckets).zip(block)
                    {
                        let c = if nz.is_nan() {
                            self.cell(omega)
                        } else {
                            let j = self.neg_cos_edges.count_in_bucket(row as usize, nz);
                            let i = self.diamond_edges.count_in_bucket(column as usize, diamond);
                            self.cell_of_counts(j, i)
                        };
                        counts[c] += 1;
                    }
                }
            },
        )
    }

    #[inline]
    fn cell(&self, omega: Vec3<f64>) -> usize {
        let [mut x, mut y, mut z] = omega;
        // A non-unit vector has the cell of its direction: z is divided by the length (x and y
        // only enter the pseudo-angle as a ratio). Vectors whose squared length would under-
        // or overflow are first scaled by their largest component.
        let mut len2 = x * x + y * y + z * z;
        if !(1e-200..=1e200).contains(&len2) {
            let m = x.abs().max(y.abs()).max(z.abs());
            if m > 0.0 && m.is_finite() {
                (x, y, z) = (x / m, y / m, z / m);
                len2 = x * x + y * y + z * z;
            }
        }
        let len = len2.sqrt();
        let nz = select_f64(len > 0.0, -z / len, 0.0);
        self.cell_of_keys(nz, diamond_angle(x, y))
    }

    fn cell_probabilities(&self, target: &Target) -> Result<CellProbabilities, HatboxError> {
        // Rows are versine bands: h_j = 1 - cos(theta_j) = 2 sin^2(theta_j / 2).
        let edges = || -> Vec<f64> {
            (0..=self.ntheta)
                .map(|j| {
                    if j == self.ntheta {
                        2.0
                    } else {
                        crate::targets::one_minus_cos(self.theta_edges(j).0)
                    }
                })
                .collect()
        };
        match target {
            Target::Lobe { axis, lobe } if *axis == crate::targets::Z_AXIS => {
                return crate::stats::density_cells::ring_sector_probabilities(
                    lobe,
                    &edges(),
                    self.nphi,
                );
            }
            Target::Density { axis, density } if *axis == crate::targets::Z_AXIS => {
                return crate::stats::density_cells::density_ring_sector_probabilities(
                    density,
                    &edges(),
                    self.nphi,
                );
            }
            _ => {}
        }
        let d = AxialDensity::of(target, &self.name())?;
        let per_cell = 1.0 / self.nphi as f64;
        let mut p = Vec::with_capacity(self.len());
        let mut max_p: f64 = 0.0;
        for j in 0..self.ntheta {
            let (a, b) = self.theta_edges(j);
            // The row's probability (over the full phi range).
            let row = match d.kind {
                AxialKind::Uniform => 0.5 * cos_difference(a, b),
                AxialKind::Hemisphere => {
                    let b = b.min(FRAC_PI_2);
                    if b > a {
                        cos_difference(a, b)
                    } else {
                        0.0
                    }
                }
                AxialKind::Cosine => {
                    let b = b.min(FRAC_PI_2);
                    if b > a {
                        (b - a).sin() * (b + a).sin()
                    } else {
                        0.0
                    }
                }
                AxialKind::Cap { theta_max } => {
                    let b = b.min(theta_max);
                    if b > a {
                        cos_difference(a, b) / d.vcut
                    } else {
                        0.0
                    }
                }
            };
            let q = row * per_cell;
            max_p = max_p.max(q);
            p.extend(std::iter::repeat_n(q, self.nphi));
        }
        Ok(CellProbabilities {
            p,
            // Round-off of the few correctly rounded operations, plus the rounding of the
            // theta edges themselves (a few ulps of theta, weighted by at most 2 per radian).
            max_abs_error: 16.0 * f64::EPSILON * max_p + 8.0 * f64::EPSILON * per_cell,
            method: "closed form (product of sines)",
        })
    }
}
