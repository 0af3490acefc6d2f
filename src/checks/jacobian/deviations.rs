//! The area element's deviations: their maxima over the check's grid points, with where they
//! occur (what each measures is in the parent module's doc), and maps of the deviation over
//! (u, v) and against the distance to a pole, for the report.

use super::smoothness::Smoothness;
use super::{fd_area_element, PointResult, ANALYTIC_FLOOR, FOUR_PI, RESOLUTION};
use crate::maps::SphereMap;
use rayon::prelude::*;

/// A running maximum with the point where it occurred (the first point on ties).
pub(super) struct Max {
    pub value: f64,
    pub at: [f64; 2],
    pub estimate: f64,
}

impl Default for Max {
    fn default() -> Self {
        Max {
            value: 0.0,
            at: [f64::NAN; 2],
            estimate: f64::NAN,
        }
    }
}

impl Max {
    fn offer(&mut self, value: f64, at: [f64; 2], estimate: f64) {
        if value > self.value || self.at[0].is_nan() {
            *self = Max {
                value,
                at,
                estimate,
            };
        }
    }
}

/// The deviations of the finite-difference element at the evaluated grid points.
#[derive(Default)]
pub(super) struct Deviations {
    /// Points skipped for lying on a kink, and points whose element was not finite.
    pub skipped: usize,
    pub non_finite: usize,
    /// `|J_fd - J| / max(J, floor)` over all, central-stencil and resolved points.
    pub all: Max,
    pub central: Max,
    pub resolved: Max,
    /// `|J_fd / 4 pi - 1|` over all and resolved points.
    pub all_4pi: Max,
    pub resolved_4pi: Max,
    /// Points not resolved to [`RESOLUTION`], their largest distance from a vertex of the map
    /// and their largest deviation over error estimate.
    pub unresolved: usize,
    pub unresolved_distance: Option<f64>,
    pub unresolved_ratio: Option<f64>,
}

impl Deviations {
    /// Over the grid points `evaluated` (`None`: skipped on a kink), in grid order, so the
    /// first point wins a tie.
    pub(super) fn of(
        map: &dyn SphereMap,
        shape: Smoothness,
        evaluated: &[Option<PointResult>],
    ) -> Deviations {
        let mut d = Deviations::default();
        for r in evaluated {
            let Some(r) = r else {
                d.skipped += 1;
                continue;
            };
            if !r.j_fd.is_finite() {
                d.non_finite += 1;
                continue;
            }
            let j = map.area_element(r.uv[0], r.uv[1]);
            let scale = j.abs().max(ANALYTIC_FLOOR);
            let dev = (r.j_fd - j).abs() / scale;
            let estimate = r.fd_error / scale;
            let dev4 = (r.j_fd / FOUR_PI - 1.0).abs();
            d.all.offer(dev, r.uv, estimate);
            if r.central {
                d.central.offer(dev, r.uv, estimate);
            }
            d.all_4pi.offer(dev4, r.uv, estimate);
            if estimate <= RESOLUTION {
                d.resolved.offer(dev, r.uv, estimate);
                d.resolved_4pi.offer(dev4, r.uv, estimate);
            } else {
                d.unresolved += 1;
                let dist = shape.vertex_distance(r.uv[0], r.uv[1]);
                d.unresolved_distance =
                    Some(d.unresolved_distance.map_or(dist, |m: f64| m.max(dist)));
                let ratio = dev / estimate;
                d.unresolved_ratio = Some(d.unresolved_ratio.map_or(ratio, |m: f64| m.max(ratio)));
            }
        }
        d
    }
}

/// The deviation `|J_fd - J| / max(J, ANALYTIC_FLOOR)` of the finite-difference element from
/// the analytic one (as the check measures it, see the module doc) at the centres of an `nx`
/// x `ny` grid of (u, v) cells: `out[j * nx + i]` at `((i + 0.5) / nx, (j + 0.5) / ny)`, NaN
/// where no stencil fits (on a kink) or the element is not finite. It shows where the finite
/// differences are tight and where they loosen (near the poles and folds).
pub fn deviation_map(map: &dyn SphereMap, nx: usize, ny: usize) -> Vec<f64> {
    let shape = map.facts().smoothness;
    (0..nx * ny)
        .into_par_iter()
        .map(|k| {
            let (u, v) = (
                ((k % nx) as f64 + 0.5) / nx as f64,
                ((k / nx) as f64 + 0.5) / ny as f64,
            );
            deviation_at(map, shape, u, v)
        })
        .collect()
}

/// For a map whose poles are the edges v = 0 and v = 1 (the cylindrical maps), the
/// deviation of [`deviation_map`] against the distance `d` to the nearer pole: `out[j * nx +
/// i]` is the larger of the deviations at `(u, d)` and `(u, 1 - d)`, with `u = (i + 0.5) /
/// nx` and `d` geometric from `closest` to 1/2 over `ny` rows (row j at `closest (0.5 /
/// closest)^((j + 0.5) / ny)`), so the rows reach as near a pole as the check's grid does.
pub fn pole_deviation_map(map: &dyn SphereMap, nx: usize, ny: usize, closest: f64) -> Vec<f64> {
    let shape = map.facts().smoothness;
    let dev = |u: f64, v: f64| deviation_at(map, shape, u, v);
    let ratio = 0.5 / closest;
    (0..nx * ny)
        .into_par_iter()
        .map(|k| {
            let u = ((k % nx) as f64 + 0.5) / nx as f64;
            let d = closest * ratio.powf(((k / nx) as f64 + 0.5) / ny as f64);
            let (a, b) = (dev(u, d), dev(u, 1.0 - d));
            if a.is_nan() {
                b
            } else if b.is_nan() {
                a
            } else {
                a.max(b)
            }
        })
        .collect()
}

/// The deviation of the finite-difference element at (u, v), NaN where no stencil fits or the
/// element is not finite.
fn deviation_at(map: &dyn SphereMap, shape: Smoothness, u: f64, v: f64) -> f64 {
    match fd_area_element(map, shape, u, v) {
        Some((j_fd, _, _)) if j_fd.is_finite() => {
            let j = map.area_element(u, v);
            (j_fd - j).abs() / j.abs().max(ANALYTIC_FLOOR)
        }
        _ => f64::NAN,
    }
}
