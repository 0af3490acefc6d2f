//! Cells fitted to a lobe or to any density given by its pdf: rings of equal mass under the
//! target, each cut into equal azimuth sectors.
//!
//! The partition comes from the target density, the null hypothesis, and never from a sampler,
//! so binning by it is not circular (DESIGN.md, "Densities, lobes and scenes"). Ring `j` of `R`
//! is the versine band between `W^{-1}(j / R)` and `W^{-1}((j + 1) / R)` (the last one reaching
//! the antipode, `h = 2`), with `W` the lobe's mass below a versine
//! ([`crate::targets::Lobe::cdf_versine`]); each ring has `S` sectors of `2 pi / S`. So every
//! cell expects about `n / (R S)` directions however narrow the lobe is: a vMF lobe of
//! `kappa = 1e6` (width 1e-3 rad) gets the same resolution as the uniform sphere gets from a
//! cube map, where a fixed grid puts all of it in one cell. The edges are only the cells'
//! shape: their probabilities are integrals of the pdf ([`crate::stats::density_cells`]),
//! not `1 / (R S)`.
//!
//! Cells are numbered ring by ring from the mode, sector by sector within a ring, so that
//! consecutive indices are neighbours (the pooling of sparse cells relies on it).

use super::check_size;
use super::lat_long_cells::diamond_angle;
use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::stats::{CellProbabilities, Partition};
use crate::targets::{Density, Lobe, Target, Z_AXIS};
use std::f64::consts::TAU;

/// What the rings were fitted to: a lobe (edges from its CDF) or a density given by its pdf
/// alone (edges from the cumulative mass of its cubature).
#[derive(Clone, Debug, PartialEq)]
enum FittedTo {
    Lobe(Lobe),
    Density(Density),
}

/// `R` equal-mass rings of `S` sectors about +z, fitted to one target.
#[derive(Clone, Debug, PartialEq)]
pub struct FittedRings {
    fitted_to: FittedTo,
    rings: usize,
    sectors: usize,
    /// Versine edges `h_0 = 0 < h_1 < ... < h_R = 2`.
    edges: Vec<f64>,
    /// `diamond_angle` of the inner sector edges, increasing.
    diamond_edges: Vec<f64>,
}

/// The versine of a direction about +z, without cancellation near the axis:
/// `1 - z / l = (x^2 + y^2) / (l (l + z))` for `z > 0`.
#[inline]
pub fn versine_about_z(omega: Vec3<f64>) -> f64 {
    let [x, y, z] = omega;
    let m = x.abs().max(y.abs()).max(z.abs());
    if !(m > 0.0 && m.is_finite()) {
        return 0.0;
    }
    let (x, y, z) = (x / m, y / m, z / m);
    let l = (x * x + y * y + z * z).sqrt();
    if z > 0.0 {
        (x * x + y * y) / (l * (l + z))
    } else {
        1.0 - z / l
    }
}

impl FittedRings {
    /// The most rings or sectors one side may have.
    pub(crate) const MAX_SIDE: usize = 4096;

    fn check_sides(rings: usize, sectors: usize) -> Result<(), HatboxError> {
        let name = format!("fitted:{rings}x{sectors}");
        if !(1..=Self::MAX_SIDE).contains(&rings) || !(1..=Self::MAX_SIDE).contains(&sectors) {
            return Err(HatboxError::Invalid(format!(
                "partition {name}: rings and sectors must each be between 1 and {}",
                Self::MAX_SIDE
            )));
        }
        check_size(&name, rings.checked_mul(sectors)).map(|_| ())
    }

    fn diamond_edges(sectors: usize) -> Vec<f64> {
        (1..sectors)
            .map(|i| {
                let (s, c) = (TAU * i as f64 / sectors as f64).sin_cos();
                diamond_angle(c, s)
            })
            .collect()
    }

    /// `rings x sectors` cells fitted to a density given by its pdf alone (local coordinates
    /// about +z): ring edges from the cumulative mass of its cubature
    /// ([`crate::stats::density_cells::density_integral_and_rings`]).
    pub(crate) fn for_density(
        density: Density,
        rings: usize,
        sectors: usize,
    ) -> Result<FittedRings, HatboxError> {
        Self::check_sides(rings, sectors)?;
        let (_, edges) = crate::stats::density_cells::density_integral_and_rings(&density, rings)?;
        Ok(FittedRings {
            fitted_to: FittedTo::Density(density),
            rings,
            sectors,
            edges,
            diamond_edges: Self::diamond_edges(sectors),
        })
    }

    /// `rings x sectors` cells fitted to `lobe` (about +z).
    pub fn new(lobe: Lobe, rings: usize, sectors: usize) -> Result<FittedRings, HatboxError> {
        Self::check_sides(rings, sectors)?;
        let mut edges = vec![0.0];
        for j in 1..rings {
            let h = lobe.versine_of(j as f64 / rings as f64);
            // Quantiles closer than f64 resolves collapse into one edge; keep them ordered
            // and let the empty ring have probability 0.
            edges.push(h.max(*edges.last().unwrap()));
        }
        edges.push(2.0);
        let diamond_edges = Self::diamond_edges(sectors);
        Ok(FittedRings {
            fitted_to: FittedTo::Lobe(lobe),
            rings,
            sectors,
            edges,
            diamond_edges,
        })
    }
}

impl Partition for FittedRings {
    fn name(&self) -> String {
        format!("fitted-{}x{}", self.rings, self.sectors)
    }

    fn len(&self) -> usize {
        self.rings * self.sectors
    }

    fn cell(&self, omega: Vec3<f64>) -> usize {
        let h = versine_about_z(omega);
        let j = self.edges[1..self.rings].partition_point(|&e| e <= h);
        let i = self
            .diamond_edges
            .partition_point(|&e| e <= diamond_angle(omega[0], omega[1]));
        j.min(self.rings - 1) * self.sectors + i.min(self.sectors - 1)
    }

    fn cell_probabilities(&self, target: &Target) -> Result<CellProbabilities, HatboxError> {
        use crate::stats::density_cells as cells;
        match (target, &self.fitted_to) {
            (Target::Lobe { axis, lobe }, FittedTo::Lobe(mine))
                if *axis == Z_AXIS && lobe == mine =>
            {
                cells::ring_sector_probabilities(lobe, &self.edges, self.sectors)
            }
            (Target::Density { axis, density }, FittedTo::Density(mine))
                if *axis == Z_AXIS && density == mine =>
            {
                cells::density_ring_sector_probabilities(density, &self.edges, self.sectors)
            }
            (_, fitted) => Err(super::no_exact_probabilities(
                &self.name(),
                target,
                &format!(
                    "the cells were fitted to '{}' about +z; they are tested against that target only",
                    match fitted {
                        FittedTo::Lobe(l) => l.name(),
                        FittedTo::Density(d) => d.name().to_string(),
                    }
                ),
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_mass_rings_even_for_a_narrow_lobe() {
        let lobe = Lobe::new("vmf", 1e6).unwrap();
        let f = FittedRings::new(lobe, 32, 8).unwrap();
        let t = Target::Lobe { axis: Z_AXIS, lobe };
        let cp = f.cell_probabilities(&t).unwrap();
        for &p in &cp.p {
            assert!((p - 1.0 / 256.0).abs() < 1e-9, "{p}");
        }
        assert!(cp.max_abs_error < 1e-14, "{}", cp.max_abs_error);
        // A direction at the lobe's median versine lands in ring 16.
        let h = lobe.median_versine() * (1.0 + 1e-9);
        let s = (h * (2.0 - h)).sqrt();
        assert_eq!(f.cell([s, 0.0, 1.0 - h]) / 8, 16);
        assert_eq!(f.cell([0.0, 0.0, 1.0]), 0);
        assert_eq!(f.cell([0.0, 0.0, -1.0]) / 8, 31);
    }

    #[test]
    fn the_versine_about_z_keeps_precision_near_the_axis() {
        let h = 1e-12f64;
        let s = (h * (2.0 - h)).sqrt();
        let got = versine_about_z([s * 3.0, 0.0, 3.0 * (1.0 - h)]);
        assert!(((got - h) / h).abs() < 1e-12, "{got:e}");
    }

    #[test]
    fn another_target_is_refused() {
        let lobe = Lobe::new("hg", 0.5).unwrap();
        let f = FittedRings::new(lobe, 4, 4).unwrap();
        let other = Target::Lobe {
            axis: Z_AXIS,
            lobe: Lobe::new("hg", 0.6).unwrap(),
        };
        assert!(f.cell_probabilities(&other).is_err());
        assert!(f.cell_probabilities(&Target::UniformSphere).is_err());
    }
}
