//! Where each map is smooth, and the grid the area-element check samples.
//!
//! A finite-difference stencil is only valid inside one smooth piece of the map and within the
//! Taylor radius of the expansion point, and it must not leave [0,1]^2 (the maps are not
//! defined outside). This file states, per map, the lines where the map has a kink (its
//! derivatives jump), the points where it is singular (derivatives unbounded), and from them
//! the step and stencil for a derivative along u or v at a point.
//!
//! Which of these a map has is its [`Smoothness`], a fact the map registry states
//! (`maps::MapFacts`); each variant's doc gives the math. A map of [`Smoothness::Unknown`] is
//! treated as smooth on the open square with no kinks. (Bounding its Taylor radius by the
//! distance to the edge instead would force steps of 1e-10 next to the edges, where rounding
//! inside the map, e.g. of `2 pi u`, makes differences meaningless.) If the map is not smooth
//! where this assumes, Richardson's estimates show it as unresolved points away from the
//! edges, which fails the check.

/// A coordinate of the square.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    U,
    V,
}

pub use crate::maps::Smoothness;

/// The stencil geometry of each smoothness structure (the math is on [`Smoothness`]).
impl Smoothness {
    /// The kinks met along `axis` through `(u, v)`, as values of that coordinate in (0, 1).
    pub fn kinks(self, axis: Axis, u: f64, v: f64) -> Vec<f64> {
        match self {
            Smoothness::Octahedral => {
                let other = match axis {
                    Axis::U => v,
                    Axis::V => u,
                };
                // |a| + |b| = 1 at |a| = 1 - |b|, i.e. coordinate (1 +- (1 - |b|)) / 2.
                let rest = 1.0 - (2.0 * other - 1.0).abs();
                vec![0.5, 0.5 * (1.0 - rest), 0.5 * (1.0 + rest)]
                    .into_iter()
                    .filter(|&k| k > 0.0 && k < 1.0)
                    .collect()
            }
            Smoothness::Cylindrical | Smoothness::Entire | Smoothness::Unknown => Vec::new(),
        }
    }

    /// A lower bound on the Taylor radius along `axis` at `(u, v)`, in units of the square.
    pub fn taylor_radius(self, axis: Axis, u: f64, v: f64) -> f64 {
        match (self, axis) {
            (Smoothness::Cylindrical, Axis::V) => v.min(1.0 - v),
            (Smoothness::Cylindrical, Axis::U)
            | (Smoothness::Entire, _)
            | (Smoothness::Unknown, _) => f64::INFINITY,
            (Smoothness::Octahedral, _) => {
                let poles = [(0.5, 0.5), (0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)];
                poles
                    .iter()
                    .map(|&(pu, pv)| (u - pu).hypot(v - pv))
                    .fold(f64::INFINITY, f64::min)
            }
        }
    }

    /// Distance from `(u, v)` to the nearest place where finite differences run out of room:
    /// a pole (the lines v = 0 and v = 1 of the cylindrical maps; the centre and the corners
    /// of the octahedral map) or, for the octahedral map, a junction of folds (the four edge
    /// midpoints, where a = 0 or b = 0 meets |a| + |b| = 1 and the edge, so that the piece
    /// around a nearby point is a thin wedge in both directions). For a map this file does not
    /// know, the square's edge.
    pub fn vertex_distance(self, u: f64, v: f64) -> f64 {
        match self {
            Smoothness::Cylindrical | Smoothness::Entire => v.min(1.0 - v),
            Smoothness::Octahedral => {
                let vertices = [
                    (0.5, 0.5),
                    (0.0, 0.0),
                    (1.0, 0.0),
                    (0.0, 1.0),
                    (1.0, 1.0),
                    (0.5, 0.0),
                    (0.0, 0.5),
                    (1.0, 0.5),
                    (0.5, 1.0),
                ];
                vertices
                    .iter()
                    .map(|&(pu, pv)| (u - pu).hypot(v - pv))
                    .fold(f64::INFINITY, f64::min)
            }
            Smoothness::Unknown => u.min(1.0 - u).min(v).min(1.0 - v),
        }
    }

    /// Coordinates along `axis` near which the grid gets extra points: the seam and the poles
    /// of the cylindrical maps (the square's edges), and the octahedral map's axis-aligned
    /// fold lines and edges. (Its diagonal folds are added by [`Grid::points`].)
    fn features(self) -> &'static [f64] {
        match self {
            Smoothness::Octahedral => &[0.0, 0.5, 1.0],
            Smoothness::Cylindrical | Smoothness::Entire | Smoothness::Unknown => &[0.0, 1.0],
        }
    }
}

/// The largest first step: small enough that sin(2 pi u) over the step is far from its
/// Taylor radius issues, large enough that round-off is negligible at the first levels.
pub const H_MAX: f64 = 0.05;
/// The fraction of the Taylor radius a stencil may reach.
pub const RADIUS_FRACTION: f64 = 0.25;
/// A central stencil is used down to steps this many times smaller than the wanted one: its
/// error series has only even powers, so even from a smaller first step it ends nearer
/// round-off than a one-sided stencil (measured: 4e-13 against 1e-12 at the seam).
pub const CENTRAL_ROOM: f64 = 32.0;
/// Every step is a multiple of this, 2^-50: eight times the spacing of floats in [1/2, 1), so
/// every stencil point in [0, 1] is exact, and so are the first affine steps the maps take
/// (`a = 2u - 1`, `|a| + |b|`, `1 - s` in the octahedral map: exact on a grid of 2^-52), so
/// the map sees exactly the step the quotient divides by. Without it, 1e-9 from the
/// octahedral map's south pole the rounding of `2u - 1` alone would cost 1e-6 relative.
pub const STEP_QUANTUM: f64 = 1.0 / (1u64 << 50) as f64;
/// A point closer than this to a kink is skipped: which piece it belongs to is decided by
/// round-off, and the map has no derivative on the kink itself.
pub const KINK_GUARD: f64 = 1e-12;

/// The stencil and first step for a derivative along `axis` at `(u, v)`, or `None` when the
/// point lies within [`KINK_GUARD`] of a kink.
///
/// Central differences when both sides have room for at least 1/[`CENTRAL_ROOM`] of the
/// wanted step; otherwise one-sided towards the side with room,
/// which is how points within 1e-7 of the seam, the poles and the folds are handled without
/// evaluating outside [0,1]^2 or across a fold.
pub fn stencil(
    shape: Smoothness,
    axis: Axis,
    u: f64,
    v: f64,
) -> Option<(super::richardson::Stencil, f64)> {
    use super::richardson::Stencil;
    let x = match axis {
        Axis::U => u,
        Axis::V => v,
    };
    let mut lo: f64 = 0.0;
    let mut hi: f64 = 1.0;
    for k in shape.kinks(axis, u, v) {
        if (k - x).abs() < KINK_GUARD {
            return None;
        }
        if k < x {
            lo = lo.max(k);
        } else {
            hi = hi.min(k);
        }
    }
    let (room_lo, room_hi) = (x - lo, hi - x);
    let wanted = H_MAX.min(RADIUS_FRACTION * shape.taylor_radius(axis, u, v));
    if room_lo.min(room_hi) >= wanted / CENTRAL_ROOM {
        Some((Stencil::Central, wanted.min(room_lo).min(room_hi)))
    } else if room_hi >= room_lo {
        Some((Stencil::Forward, wanted.min(room_hi)))
    } else {
        Some((Stencil::Backward, wanted.min(room_lo)))
    }
}

/// The sample grid: `divisions - 1` evenly spaced interior coordinates `i / divisions` in each
/// direction, plus, for each feature coordinate c of the map, `c +- d` for every offset d (inside
/// the open square); the tensor product of the two coordinate lists; and for the octahedral map
/// points at horizontal distance d on both sides of each diagonal fold.
///
/// `divisions` should be odd: then no even-spaced point lies on an octahedral fold (u = 1/2,
/// u +- v = 1/2, u + v = 3/2 need an even denominator).
#[derive(Clone, Debug, serde::Serialize)]
pub struct Grid {
    /// The even spacing is `1 / divisions` (odd, see above).
    pub divisions: usize,
    /// The distances d placed on both sides of each feature coordinate and fold.
    pub offsets: Vec<f64>,
    /// Points along each diagonal fold.
    pub fold_samples: usize,
}

impl Default for Grid {
    fn default() -> Self {
        Grid {
            divisions: 255,
            offsets: vec![1e-7, 3e-8, 1e-9],
            fold_samples: 64,
        }
    }
}

impl Grid {
    fn coordinates(&self, shape: Smoothness) -> Vec<f64> {
        let n = self.divisions.max(2);
        let mut c: Vec<f64> = (1..n).map(|i| i as f64 / n as f64).collect();
        for &f in shape.features() {
            for &d in &self.offsets {
                c.extend([f - d, f + d].into_iter().filter(|&t| t > 0.0 && t < 1.0));
            }
        }
        c.sort_by(f64::total_cmp);
        c.dedup();
        c
    }

    /// Every (u, v) the check evaluates for a map of this shape.
    pub fn points(&self, shape: Smoothness) -> Vec<[f64; 2]> {
        let c = self.coordinates(shape);
        let mut p: Vec<[f64; 2]> = c
            .iter()
            .flat_map(|&u| c.iter().map(move |&v| [u, v]))
            .collect();
        if shape == Smoothness::Octahedral {
            // The fold |a| + |b| = 1 is the square inscribed in the unit square: its four sides
            // run between the edge midpoints. At height v, it sits at u = 1/2 +- (1/2 - |v - 1/2|).
            let m = self.fold_samples.max(1);
            for k in 0..m {
                let v = (k as f64 + 0.5) / m as f64;
                let half = 0.5 - (v - 0.5).abs();
                for fold_u in [0.5 - half, 0.5 + half] {
                    for &d in &self.offsets {
                        for u in [fold_u - d, fold_u + d] {
                            if u > 0.0 && u < 1.0 {
                                p.push([u, v]);
                            }
                        }
                    }
                }
            }
        }
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::checks::jacobian::richardson::Stencil;

    #[test]
    fn grid_reaches_poles_seam_and_folds() {
        let g = Grid::default();
        let cyl = g.points(Smoothness::Cylindrical);
        assert!(cyl.iter().any(|p| p[1] <= 1e-7) && cyl.iter().any(|p| 1.0 - p[1] <= 1e-7));
        assert!(cyl.iter().any(|p| p[0] <= 1e-7) && cyl.iter().any(|p| 1.0 - p[0] <= 1e-7));
        let oct = g.points(Smoothness::Octahedral);
        let near = |q: (f64, f64)| oct.iter().any(|p| (p[0] - q.0).hypot(p[1] - q.1) <= 1e-7);
        assert!(near((0.5, 0.5)) && near((0.0, 0.0)) && near((1.0, 1.0)));
        // A point on the diagonal fold u + v = 3/2, near (0.9, 0.6).
        let fold = oct.iter().any(|p| {
            let s = (2.0 * p[0] - 1.0).abs() + (2.0 * p[1] - 1.0).abs();
            (s - 1.0).abs() < 3e-7 && p[0] > 0.8 && p[1] > 0.55
        });
        assert!(fold);
        assert!(cyl
            .iter()
            .chain(&oct)
            .all(|p| p.iter().all(|&t| t > 0.0 && t < 1.0)));
    }

    #[test]
    fn stencils_stay_in_the_square_and_the_piece() {
        let (s, h) = stencil(Smoothness::Cylindrical, Axis::U, 1e-7, 0.3).unwrap();
        assert_eq!(s, Stencil::Forward);
        assert!(h <= H_MAX);
        let (s, h) = stencil(Smoothness::Cylindrical, Axis::V, 0.3, 1e-7).unwrap();
        assert_eq!(s, Stencil::Central);
        assert!(h <= 0.25e-7);
        let (s, h) = stencil(Smoothness::Octahedral, Axis::U, 0.5 + 1e-7, 0.3).unwrap();
        assert_eq!(s, Stencil::Forward);
        // The next kink to the right is the fold at u = 1/2 + (1 - |2v - 1|)/2 = 0.8.
        assert!(0.5 + 1e-7 + h <= 0.8);
        assert!(stencil(Smoothness::Octahedral, Axis::U, 0.5, 0.3).is_none());
    }
}
