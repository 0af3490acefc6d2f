//! The maxima of the area element's deviations over the grid points, with where they occur
//! (what each measures is in the parent module's doc).

use super::smoothness::Smoothness;
use super::{PointResult, ANALYTIC_FLOOR, FOUR_PI, RESOLUTION};
use crate::maps::SphereMap;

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
