//! Which tests the family runs, on what target, and the default family for a sample size.

use super::DEFAULT_MARGINAL_CAP;
use crate::real::Precision;
use crate::stats::serial::default_pair_cube;
use crate::targets::Target;

/// Which tests to run and on what target.
#[derive(Clone, Debug, PartialEq)]
pub struct FamilySpec {
    /// The density the directions are tested against (every test's null).
    pub target: Target,
    /// Partition specs for [`parse_partition`](crate::stats::partitions::parse_partition), e.g. `"cube:16"`, `"healpix:8@rot:1"`.
    pub partitions: Vec<String>,
    /// Run the Sobolev tests of degrees 1-4 and their sum ([`crate::stats::sobolev`]).
    pub sobolev: bool,
    /// The serial tests, with the pair chi-square on `cube:M` x `cube:M` for `Some(M)`.
    pub serial: Option<u32>,
    /// Run KS and Anderson-Darling on the target's marginals.
    pub marginals: bool,
    /// Also run the G-test on every partition.
    pub g_test: bool,
    /// The scan test of the most extreme cell on every partition
    /// ([`crate::stats::max_cell`]), beside its chi-square.
    pub max_cell: bool,
    /// Cells are pooled until each group expects at least this many directions.
    pub min_expected: f64,
    /// The marginal tests use the first this many directions (they sort them).
    pub marginal_cap: usize,
    /// Seed of the fixed random rotations of `@rot:K` partitions.
    pub rotation_seed: u64,
    /// The precision the directions were made in (sets the unit-norm tolerance).
    pub precision: Precision,
}

impl FamilySpec {
    /// The default family for `n` directions: a cube-map, a HEALPix and a lat-long partition
    /// sized so that cells expect about 40 directions or more (at most 6 x 64^2, 12 x 64^2 and
    /// 128 x 64 cells), one rotated cube partition, Sobolev 1-4, the serial tests (pairs on
    /// [`default_pair_cube`]), KS and AD.
    pub fn default_for(target: Target, n: u64, precision: Precision) -> FamilySpec {
        let per_cell = 40.0;
        let nf = n as f64;
        let cube = ((nf / (6.0 * per_cell)).sqrt().floor() as usize).clamp(2, 64);
        // Even m keeps the cube's cell boundaries on the equator (hemisphere targets).
        let cube = cube - cube % 2;
        let mut nside = 1usize;
        while nside < 64 && 12.0 * ((2 * nside) as f64).powi(2) * per_cell <= nf {
            nside *= 2;
        }
        let ntheta = (((nf / (2.0 * per_cell)).sqrt()).floor() as usize).clamp(2, 64);
        let ntheta = ntheta - ntheta % 2;
        let mut partitions = vec![
            format!("cube:{cube}"),
            format!("healpix:{nside}"),
            format!("lat-long:{}x{ntheta}", 2 * ntheta),
            format!("cube:{cube}@rot:1"),
        ];
        if target.lobe().is_some() || !target.has_pit() {
            // Rings from the mode outwards resolve a lobe's scale, sectors its azimuth: twice
            // as many rings as sectors, about 40 directions a cell, at most 64 x 32.
            let sectors = (((nf / (2.0 * per_cell)).sqrt() / 2.0).floor() as usize).clamp(1, 32);
            partitions.insert(0, format!("fitted:{}x{sectors}", 2 * sectors));
        }
        let pit = target.has_pit();
        if !pit {
            // Without a transform only the cells in the target's own frame apply.
            partitions.retain(|p| p.starts_with("fitted:") || p.starts_with("lat-long:"));
        }
        FamilySpec {
            target,
            partitions,
            sobolev: pit,
            serial: pit.then(|| default_pair_cube(n)),
            marginals: pit,
            g_test: false,
            max_cell: true,
            min_expected: 5.0,
            marginal_cap: DEFAULT_MARGINAL_CAP,
            rotation_seed: 0x4861_7462_6f78,
            precision,
        }
    }
}
