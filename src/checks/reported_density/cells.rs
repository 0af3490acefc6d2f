//! The cells of the reported-density test, fitted to the pilot: rings about the axis at the
//! pilot's versine quantiles, then doubling into the tail, cut into azimuth sectors; each kept
//! for the test or left out, with the reason.

use super::{ReportedDensitySpec, MAX_SPREAD, MIN_EXPECTED, MIN_PILOT};
use crate::geometry::{to_frame, versine_to_axis, Vec3};
use std::f64::consts::TAU;

/// `(1 - cos theta, phi in [0, 2 pi))` of a unit direction about `frame[2]`.
pub fn versine_azimuth(frame: &[Vec3<f64>; 3], w: Vec3<f64>) -> (f64, f64) {
    let l = to_frame(frame, w);
    let h = versine_to_axis(w, frame[2]).min(2.0);
    let phi = l[1].atan2(l[0]);
    (h, if phi < 0.0 { phi + TAU } else { phi })
}

/// One cell: where it is, what the pilot saw in it, and whether it is tested.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct FittedCell {
    /// `[h0, h1)` of the versine about the axis.
    pub versine: (f64, f64),
    /// `[phi0, phi1)` about the axis, radians.
    pub azimuth: (f64, f64),
    /// Pilot directions in the cell.
    pub pilot: u64,
    /// Largest over smallest positive pilot weight `psi / p` (1 for an empty cell).
    pub spread: f64,
    /// Directions expected after the pilot, from the pilot's share.
    pub expected: f64,
    /// `integral of psi d omega` over the cell inside the declared support: its solid angle,
    /// tapered within `depth0` of the support's edge.
    pub solid_angle: f64,
    /// Index among the tested cells; `None` when left out.
    pub tested_index: Option<usize>,
    /// Why a cell is left out.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub left_out: Option<&'static str>,
}

/// Ring edges, sectors per ring and the cells, ready to place directions.
#[derive(Clone, Debug)]
pub struct CellMap {
    /// The taper's width: `psi = min(1, depth / depth0)`, no taper when 0.
    pub depth0: f64,
    edges: Vec<f64>,
    /// Sectors of ring `r` and the index of its first cell in `cells`.
    rings: Vec<(usize, usize)>,
    /// Every cell, ring by ring and sector by sector, tested or not.
    pub cells: Vec<FittedCell>,
}

/// Equal-mass quantiles of the pilot's versines, then doubling to 2.
fn ring_edges(sorted_h: &[f64], rings: usize) -> Vec<f64> {
    let n = sorted_h.len();
    let mut edges = vec![0.0];
    for j in 1..rings {
        edges.push(sorted_h[(j * n / rings).min(n - 1)]);
    }
    let smallest_positive = sorted_h.iter().copied().find(|&h| h > 0.0).unwrap_or(2.0);
    let mut t = edges.last().copied().unwrap_or(0.0).max(smallest_positive);
    while t < 2.0 {
        edges.push(t);
        t *= 2.0;
    }
    edges.push(2.0);
    edges.dedup_by(|a, b| a <= b);
    edges
}

fn ring_of(edges: &[f64], h: f64) -> usize {
    edges[1..].partition_point(|&e| e <= h).min(edges.len() - 2)
}

impl CellMap {
    /// The cells for `spec`, fitted to `pilot` (`(h, phi, p, depth)` of each pilot direction).
    pub fn fit(
        spec: &ReportedDensitySpec,
        frame: &[Vec3<f64>; 3],
        pilot: &[(f64, f64, f64, f64)],
    ) -> CellMap {
        let depth0 = taper_width(pilot, spec.rings);
        let mut hs: Vec<f64> = pilot.iter().map(|r| r.0).collect();
        hs.sort_by(f64::total_cmp);
        let edges = ring_edges(&hs, spec.rings);
        let nrings = edges.len() - 1;
        let mut ring_count = vec![0u64; nrings];
        for r in pilot {
            ring_count[ring_of(&edges, r.0)] += 1;
        }
        // A sparse tail ring gets fewer sectors, so that each can still reach MIN_PILOT.
        let mut rings = Vec::with_capacity(nrings);
        let mut first = 0;
        for &c in &ring_count {
            let s = ((c / (4 * MIN_PILOT)) as usize).clamp(1, spec.sectors);
            rings.push((s, first));
            first += s;
        }
        let mut count = vec![0u64; first];
        let mut lo = vec![f64::INFINITY; first];
        let mut hi = vec![0.0f64; first];
        for &(h, phi, p, depth) in pilot {
            let w = weight(p, depth, depth0);
            let r = ring_of(&edges, h);
            let (s, f) = rings[r];
            let c = f + sector_of(phi, s);
            count[c] += 1;
            if w > 0.0 {
                lo[c] = lo[c].min(w);
            }
            hi[c] = hi[c].max(w);
        }
        let scale = spec.expected_records.saturating_sub(spec.pilot) as f64 / pilot.len() as f64;
        let mut cells = Vec::with_capacity(first);
        let mut tested = 0;
        for (r, &(s, f)) in rings.iter().enumerate() {
            for k in 0..s {
                let c = f + k;
                let azimuth = (TAU * k as f64 / s as f64, TAU * (k + 1) as f64 / s as f64);
                let versine = (edges[r], edges[r + 1]);
                let solid_angle = spec
                    .support
                    .sector_integral(frame, versine, azimuth, depth0);
                let spread = if hi[c] > 0.0 { hi[c] / lo[c] } else { 1.0 };
                let expected = count[c] as f64 * scale;
                let left_out = if solid_angle <= 0.0 {
                    Some("outside the declared support")
                } else if count[c] < MIN_PILOT {
                    Some("too few pilot directions")
                } else if expected < MIN_EXPECTED {
                    Some("too few directions expected after the pilot")
                } else if spread > MAX_SPREAD {
                    Some("pilot weights 1/pdf spread too wide (the pdf nears 0)")
                } else {
                    None
                };
                let tested_index = left_out.is_none().then(|| {
                    tested += 1;
                    tested - 1
                });
                cells.push(FittedCell {
                    versine,
                    azimuth,
                    pilot: count[c],
                    spread,
                    expected,
                    solid_angle,
                    tested_index,
                    left_out,
                });
            }
        }
        CellMap {
            depth0,
            edges,
            rings,
            cells,
        }
    }

    /// Cells tested.
    pub fn tested(&self) -> usize {
        self.cells
            .iter()
            .filter(|c| c.tested_index.is_some())
            .count()
    }

    /// The weight `psi / p` of a direction.
    pub fn weight(&self, p: f64, depth: f64) -> f64 {
        weight(p, depth, self.depth0)
    }

    /// The tested cell of a direction, if it is in one.
    pub fn tested_cell(&self, h: f64, phi: f64) -> Option<usize> {
        let (s, f) = self.rings[ring_of(&self.edges, h)];
        self.cells[f + sector_of(phi, s)].tested_index
    }

    /// Solid angles of the tested cells, in their order.
    pub fn areas(&self) -> Vec<f64> {
        self.tested_cells().map(|c| c.solid_angle).collect()
    }

    /// Expected directions of the tested cells, in their order.
    pub fn expected(&self) -> Vec<f64> {
        self.tested_cells().map(|c| c.expected).collect()
    }

    fn tested_cells(&self) -> impl Iterator<Item = &FittedCell> {
        self.cells.iter().filter(|c| c.tested_index.is_some())
    }
}

/// The weight `psi / p` of a direction `depth` inside the support with pdf `p`.
pub fn weight(p: f64, depth: f64, depth0: f64) -> f64 {
    if depth0 > 0.0 {
        (depth / depth0).clamp(0.0, 1.0) / p
    } else {
        1.0 / p
    }
}

/// The taper's width: the pilot's depth quantile at `1 / (2 rings)`, so that about half a
/// ring's mass lies in the tapered band (0, no taper, on the sphere).
///
/// Near the edge of the support a pdf that vanishes there (cosine and GGX normals at the
/// horizon, visible normals along `wi . h = 0`) makes `1 / p` heavy-tailed, `P(1 / p > x) ~
/// x^-2`; `psi / p` with `psi` linear in the depth stays bounded for any zero of order 1.
fn taper_width(pilot: &[(f64, f64, f64, f64)], rings: usize) -> f64 {
    let mut depths: Vec<f64> = pilot
        .iter()
        .map(|r| r.3)
        .filter(|d| d.is_finite())
        .collect();
    if depths.is_empty() {
        return 0.0;
    }
    depths.sort_by(f64::total_cmp);
    let k = depths.len() / (2 * rings.max(1));
    depths[k.min(depths.len() - 1)].max(f64::MIN_POSITIVE)
}

fn sector_of(phi: f64, sectors: usize) -> usize {
    ((phi / TAU * sectors as f64) as usize).min(sectors - 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edges_are_increasing_and_cover_the_sphere() {
        let hs: Vec<f64> = (0..1000)
            .map(|i| 1e-4 * (i as f64 + 0.5) / 1000.0)
            .collect();
        let e = ring_edges(&hs, 8);
        assert_eq!((e[0], *e.last().unwrap()), (0.0, 2.0));
        assert!(e.windows(2).all(|w| w[1] > w[0]), "{e:?}");
        // Equal mass to the pilot's largest quantile, then doubling: 1e-4 to 2 in ~15 steps.
        assert!(e.len() > 8 + 10 && e.len() < 8 + 20, "{}", e.len());
        assert_eq!(ring_of(&e, 0.0), 0);
        assert_eq!(ring_of(&e, 2.0), e.len() - 2);
        // Ties (f32 directions on the axis) collapse instead of making empty rings.
        let ties = vec![0.0; 100];
        let e = ring_edges(&ties, 8);
        assert!(e.windows(2).all(|w| w[1] > w[0]), "{e:?}");
    }
}
