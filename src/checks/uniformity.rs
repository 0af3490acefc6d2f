//! The uniformity family: every test hatbox runs on a stream of directions against a target,
//! streamed in fixed-size chunks, in parallel, with results that do not depend on the thread
//! count.
//!
//! # What is tested
//!
//! For a direction `omega` (f64, after the vector checks of [`crate::stats::vectors`]):
//! - `local`: `omega` in the target's own frame (its axis rotated to +z);
//! - `pit`: the probability integral transform of `local` to the uniform sphere
//!   ([`Target::to_uniform`]: `z = 1 - 2w`, same azimuth), uniform under the target.
//!
//! The family is
//! - Pearson chi-square (and optionally G), and the scan test of the most extreme cell
//!   ([`crate::stats::max_cell`], `<partition>-max`), on each partition: for the uniform sphere on
//!   `omega` itself; for the other targets on `local` with the target's exact cell
//!   probabilities (`cube:16`, ...) and on `pit` with the uniform ones (`pit:cube:16`, ...).
//!   Rotated partitions (`@rot:K`) are used on `omega` for the sphere and on `pit` otherwise.
//!   No partition is built from any sampler's map;
//! - Sobolev tests of degrees 1-4 and their sum on `pit` (= `omega` for the sphere);
//! - serial tests on `pit` in stream order ([`crate::stats::serial`]): a lag-1 portmanteau
//!   statistic of the harmonics and a chi-square test of independence of successive pairs,
//!   which see dependence between successive directions that every one-direction-at-a-time
//!   test above is blind to (and reject nothing else);
//! - KS and Anderson-Darling on the target's marginals `w` and `phi / 2 pi`
//!   ([`Target::own_coordinates`]), on the first [`FamilySpec::marginal_cap`] directions
//!   (they need sorting; the binned and Sobolev tests use every direction).
//!
//! # Determinism
//!
//! Directions are cut into chunks of [`CHUNK`] and run through the counting engine of
//! [`crate::checks::binning`]: a sampler's chunk `k` is drawn from `chunk_rng(seed, stream,
//! k)`. Integer counts, maxima and first indices are merged in any order (they are exact); the
//! floating-point Sobolev sums are kept per chunk and added in chunk order. So results are
//! bit-identical for any number of threads.

use crate::checks::binning::{
    self, add_counts, add_narrow_counts, ChunkSource, Generated, SamplerDraw,
};
use crate::error::HatboxError;
use crate::fastmath::with_widest_vectors;
use crate::geometry::{frame_from_axis, Vec3};
use crate::real::Precision;
use crate::samplers::Sampler;
use crate::stats::partitions::CubeFacePartition;
use crate::stats::serial::SerialMoments;
use crate::stats::sobolev::SobolevAccumulator;
use crate::stats::spherical_harmonics::COUNT as HARMONICS;
use crate::stats::vectors::VectorStats;
use crate::stats::{PValue, Partition, TestStat, LOOKUP_BLOCK};
use crate::targets::{Target, Z_AXIS};
use binnings::TargetKind;
use chunk::{Partial, WaveSpares};

mod binnings;
mod chunk;
mod evaluate;
mod readers;
mod spec;
mod verdict;
pub(crate) use readers::{for_each_wave, DirectionsOnly};
pub use readers::{with_threads, DirectionReader, IterReader, MAX_THREADS};
pub use spec::FamilySpec;
pub use verdict::{FamilyVerdict, GateRow};

pub use crate::checks::binning::CHUNK;
/// Chunks processed per parallel wave of a generated stream; bounds the Sobolev partials.
pub(crate) const WAVE: usize = 64;
/// The most directions a wave holds (generated, or [`readers`]' waves of 16 chunks): the
/// workers' cell counts of a wave are u32.
pub(crate) const WAVE_DIRECTIONS: u64 = (WAVE * CHUNK) as u64;
const _: () = assert!(WAVE_DIRECTIONS <= u32::MAX as u64);
/// Below this many directions the Sobolev statistics' chi-square limit is not trusted.
pub const SOBOLEV_MIN_SAMPLES: u64 = 100;
/// Below this many directions the KS and AD p-values are not trusted.
pub const MARGINAL_MIN_SAMPLES: u64 = 20;
/// Default number of directions kept for the marginal (sorting) tests: 2^22.
pub const DEFAULT_MARGINAL_CAP: usize = 1 << 22;

/// Which version of a direction a binning looks at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Space {
    /// In the target's frame, with the target's exact probabilities.
    Local,
    /// After the probability integral transform, with uniform probabilities.
    Pit,
}

/// The pair partition of the serial chi-square: `cube:M` on each member of a pair.
struct SerialPairs {
    m: u32,
    partition: CubeFacePartition,
}

impl SerialPairs {
    /// The largest `M`: `36 M^4` pair cells (147456 at 8) are counted in every worker.
    const MAX_M: u32 = 8;

    fn new(m: u32) -> Result<SerialPairs, HatboxError> {
        if !(1..=Self::MAX_M).contains(&m) {
            return Err(HatboxError::Invalid(format!(
                "the serial pair partition cube:{m} is outside 1..={} (it has 36 M^4 pair cells)",
                Self::MAX_M
            )));
        }
        Ok(SerialPairs {
            m,
            partition: CubeFacePartition::new(m as usize)?,
        })
    }

    /// Pair cells: `K^2` for the `K = 6 M^2` cells of the cube partition.
    fn cells(&self) -> usize {
        self.partition.len() * self.partition.len()
    }

    /// Counts the non-overlapping pairs of `dirs` into `counts`, the first pair opened by
    /// `pending` (the cell of a direction left over from the block before) when there is one;
    /// returns the cell of the direction left over at the end. The cells of a few hundred
    /// directions are looked up first, in vector lanes, then paired.
    fn count_pairs(
        &self,
        dirs: &[Vec3<f64>],
        pending: Option<usize>,
        counts: &mut [u64],
    ) -> Option<usize> {
        let partition = self.partition;
        self.count_pairs_of(dirs, |omega| partition.cell(omega) as u32, pending, counts)
    }

    /// [`SerialPairs::count_pairs`] for directions whose cells on `cube:m` (`m = M 2^p`, both
    /// powers of two) the caller has: `fine[i]` for direction `i`. The cell of `cube:M` is
    /// the fine cell's face with its in-face indices shifted right by `p`, exactly the cell
    /// `cube:M` computes: the two scale their coordinate by `m / 2` and `M / 2`, powers of two
    /// apart, so `s_m = 2^p s_M` bit for bit, and `floor(floor(2^p s) / 2^p) = floor(s)`,
    /// clamps included.
    fn count_pairs_from_finer(
        &self,
        fine: &[u32],
        finer: FinerCube,
        pending: Option<usize>,
        counts: &mut [u64],
    ) -> Option<usize> {
        let FinerCube { log_m, p, .. } = finer;
        let (m_mask, log_coarse) = ((1u32 << log_m) - 1, log_m - p);
        let coarse = |f: u32| {
            let (face, j, i) = (f >> (2 * log_m), (f >> log_m) & m_mask, f & m_mask);
            (face << (2 * log_coarse)) | ((j >> p) << log_coarse) | (i >> p)
        };
        self.count_pairs_of(fine, coarse, pending, counts)
    }

    /// The pairs of `items` (directions, or finer cells) by their cells `cell(item)`: the
    /// cells of a few hundred first, in vector lanes, then [`SerialPairs::pair_up`].
    #[inline(always)]
    fn count_pairs_of<T: Copy>(
        &self,
        items: &[T],
        cell: impl Fn(T) -> u32,
        pending: Option<usize>,
        counts: &mut [u64],
    ) -> Option<usize> {
        with_widest_vectors(
            #[inline(always)]
            || {
                let mut pending = pending;
                let mut cells = [0u32; LOOKUP_BLOCK];
                for block in items.chunks(LOOKUP_BLOCK) {
                    for (c, &item) in cells.iter_mut().zip(block) {
                        *c = cell(item);
                    }
                    pending = self.pair_up(&cells[..block.len()], pending, counts);
                }
                pending
            },
        )
    }

    /// Counts the non-overlapping pairs of consecutive `cells`, the first pair opened by
    /// `pending`; returns the cell left over at the end.
    #[inline(always)]
    fn pair_up(&self, cells: &[u32], pending: Option<usize>, counts: &mut [u64]) -> Option<usize> {
        let k = self.partition.len();
        let mut rest = cells;
        if let Some(a) = pending {
            let Some((&b, after)) = rest.split_first() else {
                return Some(a);
            };
            counts[a * k + b as usize] += 1;
            rest = after;
        }
        let pairs = rest.chunks_exact(2);
        let left = pairs.remainder().first().map(|&c| c as usize);
        for pair in pairs {
            counts[pair[0] as usize * k + pair[1] as usize] += 1;
        }
        left
    }

    /// The binning of `binnings` in `space` whose cells give this pair partition's
    /// ([`SerialPairs::count_pairs_from_finer`]): an unrotated `cube:m` with `m` a power of two
    /// multiple of `M`, which is a power of two too.
    fn finer_cube_in(&self, binnings: &[Binning], space: Space) -> Option<FinerCube> {
        if !self.m.is_power_of_two() {
            return None;
        }
        binnings.iter().enumerate().find_map(|(index, b)| {
            let m: u32 = b.partition.name().strip_prefix("cube-")?.parse().ok()?;
            (b.space == space && m.is_power_of_two() && m >= self.m).then(|| FinerCube {
                index,
                log_m: m.trailing_zeros(),
                p: m.trailing_zeros() - self.m.trailing_zeros(),
            })
        })
    }
}

/// A binning on `cube:m` whose cells the serial pair table derives its own from.
#[derive(Clone, Copy, Debug)]
struct FinerCube {
    /// Its index in the family's binnings.
    index: usize,
    log_m: u32,
    /// `m = M 2^p`.
    p: u32,
}

struct Binning {
    name: String,
    space: Space,
    partition: Box<dyn Partition>,
    /// `Err(reason)` when exact probabilities are not available for this target.
    probs: Result<Vec<f64>, String>,
    max_abs_error: f64,
    /// The probabilities come from cubature ([`crate::stats::density_cells`]): the tests carry
    /// `max_abs_error` into their p-values as a range.
    cubature: bool,
}

/// A built family: partitions with their cell probabilities, ready to run many times.
pub struct UniformityFamily {
    spec: FamilySpec,
    frame: Option<[Vec3<f64>; 3]>,
    target_z: Target,
    /// `target_z.support_versine()`, once (a cap's is a sine).
    support_versine_z: f64,
    binnings: Vec<Binning>,
    serial_pairs: Option<SerialPairs>,
    /// The binning whose cube cells give the serial pair table's, when there is one.
    serial_from: Option<FinerCube>,
    needs_pit: bool,
    pdf_integral: Option<PdfIntegral>,
}

/// Everything accumulated from a stream of directions.
#[derive(Clone, Debug)]
pub struct FamilyData {
    /// Counts of bad directions (not finite, not unit, outside the support).
    pub vectors: VectorStats,
    /// Counts per binning, in the family's binning order.
    pub counts: Vec<Vec<u64>>,
    /// The sums of the harmonic polynomials: the Sobolev tests are computed from them, and
    /// the serial tests take their moments besides the lag-1 products from them (kept when
    /// either runs).
    pub sobolev: SobolevAccumulator,
    /// Lag-1 harmonic cross moments, stretch by stretch (one stretch a chunk).
    pub serial: SerialMoments,
    /// Counts of the non-overlapping pairs on the serial pair partition (empty when off).
    pub serial_counts: Vec<u64>,
    /// `w` of the first directions (see [`Target::own_coordinates`]).
    pub marginal_w: Vec<f64>,
    /// `phi / 2 pi` of the same directions.
    pub marginal_phi: Vec<f64>,
}

/// One test of the family: its statistic, or why it was not run.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct FamilyTest {
    /// The test's name, e.g. `cube:16-chi2`.
    pub name: String,
    /// Binned on a partition with exact cell probabilities (chi-square, G, scan), so its
    /// verdict also rests on their stated error, `max_cell_probability_error`.
    pub binned: bool,
    /// The statistic and p-value, or why the test did not run.
    pub result: Result<TestStat, String>,
    /// For a test on cells whose probabilities come from cubature: the lowest and highest
    /// p-value over every set of cell probabilities within the cubature's error bound. The
    /// verdict holds only when it is the same at both ends.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cubature_p_range: Option<(PValue, PValue)>,
}

/// The family's outcome on one stream, before any multiple-testing correction.
#[derive(Clone, Debug, serde::Serialize)]
pub struct FamilyResult {
    /// The target's name.
    pub target: String,
    /// Directions tested.
    pub n: u64,
    /// Counts of bad directions (not finite, not unit, outside the support).
    pub vectors: VectorStats,
    /// Every test of the family, in the family's order.
    pub tests: Vec<FamilyTest>,
    /// The largest stated error of any exact cell probability used.
    pub max_cell_probability_error: f64,
    /// For a lobe target: the integral of its pdf over the sphere by cubature, with its error
    /// bound. A density integrates to 1; anything else fails the family.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pdf_integral: Option<PdfIntegral>,
}

/// The integral of a target's pdf over the sphere, with the cubature's error bound.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct PdfIntegral {
    /// The cubature's value.
    pub value: f64,
    /// Its error bound.
    pub abs_error: f64,
}

impl PdfIntegral {
    /// How far from 1 an integral may be before the pdf is not a density: round-off of a sum
    /// of many cells, far above the cubature's 1e-12, far below any real normalization bug.
    pub const TOLERANCE: f64 = 1e-9;

    /// True when the pdf integrates to 1 within its error bound and [`Self::TOLERANCE`].
    pub fn is_one(&self) -> bool {
        (self.value - 1.0).abs() <= Self::TOLERANCE + self.abs_error
    }

    /// For a lobe or a density target (about +z), the integral of its pdf by cubature.
    fn of(target_z: &Target) -> Result<Option<PdfIntegral>, HatboxError> {
        let integral = match target_z {
            Target::Lobe { lobe, .. } => Some(crate::stats::density_cells::pdf_integral(lobe)?),
            Target::Density { density, .. } => {
                Some(crate::stats::density_cells::density_integral_and_rings(density, 1)?.0)
            }
            _ => None,
        };
        Ok(integral.map(|e| PdfIntegral {
            value: e.value,
            abs_error: e.abs_error,
        }))
    }
}

impl UniformityFamily {
    /// Builds the family's partitions and cell probabilities for `spec`; an error names a
    /// partition spec that does not parse, a test that does not apply to the target, or a
    /// lobe whose cubature fails.
    pub fn new(spec: FamilySpec) -> Result<UniformityFamily, HatboxError> {
        let target_z = spec.target.about_z();
        let axis = spec.target.axis();
        let frame = (axis != Z_AXIS).then(|| frame_from_axis(axis));
        let kind = TargetKind::of(&spec.target);
        if !kind.has_pit && (spec.sobolev || spec.serial.is_some() || spec.marginals) {
            return Err(HatboxError::Invalid(format!(
                "target '{}' is given by its pdf alone and has no probability integral transform: \
                 the Sobolev, serial and marginal tests do not apply to it (turn them off in the FamilySpec)",
                spec.target.name()
            )));
        }
        let mut binnings = Vec::new();
        for p in &spec.partitions {
            let (spaces, local_cells) = kind.spaces(p, &spec.target)?;
            for space in spaces {
                // A lobe whose cubature fails is refused, not tested without its cells.
                let refuse = kind.lobe && local_cells && space == Space::Local;
                binnings.push(Binning::new(p, space, &spec, &target_z, refuse)?);
            }
        }
        let needs_pit = !kind.sphere && kind.has_pit;
        let serial_pairs = spec.serial.map(SerialPairs::new).transpose()?;
        // The serial pairs are taken in the space the serial tests run in.
        let serial_space = if needs_pit { Space::Pit } else { Space::Local };
        let serial_from = serial_pairs
            .as_ref()
            .and_then(|sp| sp.finer_cube_in(&binnings, serial_space));
        Ok(UniformityFamily {
            pdf_integral: PdfIntegral::of(&target_z)?,
            spec,
            frame,
            support_versine_z: target_z.support_versine(),
            target_z,
            binnings,
            serial_pairs,
            serial_from,
            needs_pit,
        })
    }

    /// Whether the serial pair table takes its cells from one of the binnings.
    #[cfg(test)]
    pub(crate) fn serial_pairs_derived(&self) -> bool {
        self.serial_from.is_some()
    }

    /// The spec the family was built from.
    pub fn spec(&self) -> &FamilySpec {
        &self.spec
    }

    /// Binning names, in the order of [`FamilyData::counts`].
    pub fn binning_names(&self) -> Vec<&str> {
        self.binnings.iter().map(|b| b.name.as_str()).collect()
    }

    /// The cell probabilities of binning `i`, when exact ones exist.
    pub fn binning_probabilities(&self, i: usize) -> Option<&[f64]> {
        self.binnings[i].probs.as_ref().ok().map(|p| p.as_slice())
    }

    fn empty_data(&self) -> FamilyData {
        // The kept marginal values arrive a wave at a time: room for them up front spares
        // the copies of a doubling vector, each on one core between two waves. Untouched
        // capacity costs no memory.
        let marginal_room = match self.spec.marginals {
            true => self.spec.marginal_cap.min(DEFAULT_MARGINAL_CAP),
            false => 0,
        };
        FamilyData {
            vectors: VectorStats::default(),
            counts: self
                .binnings
                .iter()
                .map(|b| vec![0u64; b.partition.len()])
                .collect(),
            sobolev: SobolevAccumulator::default(),
            serial: SerialMoments::default(),
            serial_counts: self.serial_cell_counts(),
            marginal_w: Vec::with_capacity(marginal_room),
            marginal_phi: Vec::with_capacity(marginal_room),
        }
    }

    fn serial_cell_counts(&self) -> Vec<u64> {
        vec![0u64; self.serial_pairs.as_ref().map_or(0, SerialPairs::cells)]
    }

    /// Runs the family over `n` directions drawn from `sampler` in `precision`, chunk `k`
    /// from `chunk_rng(seed, stream, k)`. `progress` is told how many directions are done.
    pub fn run_sampler(
        &self,
        sampler: &dyn Sampler,
        precision: Precision,
        n: u64,
        seed: u64,
        stream: u64,
        progress: &(dyn Fn(u64) + Sync),
    ) -> FamilyData {
        let source = Generated::new(n, CHUNK, seed, stream, SamplerDraw::new(sampler, precision));
        let nchunks = source.chunks();
        let mut data = self.empty_data();
        let spares = WaveSpares::default();
        let mut k0 = 0u64;
        while k0 < nchunks {
            let k1 = (k0 + WAVE as u64).min(nchunks);
            self.run_wave(&mut data, &source, k0..k1, &spares);
            k0 = k1;
            progress((k1 * CHUNK as u64).min(n));
        }
        data
    }

    /// One wave: chunks `range` of `source` are processed in parallel by the counting engine;
    /// exact quantities merge in any order, Sobolev sums in chunk order.
    fn run_wave<S: ChunkSource>(
        &self,
        data: &mut FamilyData,
        source: &S,
        range: std::ops::Range<u64>,
        spares: &WaveSpares,
    ) {
        // Whether chunks after this wave still keep marginal values (process_chunk's `keep`).
        let more_marginals = range.end * (CHUNK as u64) < self.spec.marginal_cap as u64;
        let mut merged = binning::run(source, range, || Partial::new(self, spares));
        data.vectors.merge(&merged.vectors);
        for (c, m) in data.counts.iter_mut().zip(&merged.counts) {
            add_narrow_counts(c, m);
        }
        add_counts(&mut data.serial_counts, &merged.serial_counts);
        let mut chunks = std::mem::take(&mut merged.chunks);
        chunks.sort_by_key(|c| c.k);
        for c in chunks {
            data.sobolev.merge(&c.sobolev);
            data.serial.merge(&c.serial);
            data.marginal_w.extend_from_slice(&c.marginal_w);
            data.marginal_phi.extend_from_slice(&c.marginal_phi);
            spares.give_marginals(c.marginal_w, more_marginals);
            spares.give_marginals(c.marginal_phi, more_marginals);
        }
    }
}
