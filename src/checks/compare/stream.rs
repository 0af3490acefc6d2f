//! One sample's summary for the two-sample family: vector checks, cell counts on every
//! partition, harmonic moments, serial moments, and the first
//! [`super::ComparisonSpec::marginal_cap`] marginal values.
//!
//! Directions go through the counting engine of [`crate::checks::binning`], as the uniformity
//! family's do: chunks of [`CHUNK`] (a sampler's chunk `k` drawn from `chunk_rng(seed, stream,
//! k)`), processed in parallel a wave at a time, and within a chunk [`BLOCK`] directions at a
//! time in passes: the vector checks, each partition's look-ups
//! ([`Partition::count_into`](crate::stats::Partition::count_into)), and the harmonic
//! polynomials with their moments, in AVX-512 or AVX2 lanes where the CPU has them (the same
//! bits as one direction at a time). Counts and vector checks are integers and merge in any
//! order; each chunk's floating-point sums (harmonic and serial moments) and marginal values
//! are kept apart and merged in chunk order. So a summary is bit-identical for
//! any number of threads. As in the uniformity family, the serial tests pair successive
//! directions within a chunk only (a chunk join forms no pair).

use super::ComparisonFamily;
use crate::checks::binning::{
    self, add_counts, add_narrow_counts, ChunkSource, Generated, SamplerDraw, Tally,
};
use crate::checks::uniformity::{for_each_wave, DirectionReader, DirectionsOnly, CHUNK};
use crate::error::HatboxError;
use crate::fastmath::with_widest_vectors;
use crate::geometry::{dot, to_f64, to_frame, Vec3};
use crate::real::{Precision, Real};
use crate::samplers::Sampler;
use crate::stats::serial::SerialMoments;
use crate::stats::sobolev::SobolevAccumulator;
use crate::stats::spherical_harmonics::{polynomials_of_block_into, COUNT, SUM_LANES};
use crate::stats::two_sample::HarmonicMoments;
use crate::stats::vectors::{norm_tolerance, VectorStats};
use crate::targets::{azimuth_about_z, Target};
use std::f64::consts::TAU;

/// Chunks processed per parallel wave: bounds the memory of read-ahead file chunks (16 x 1.5 MB)
/// and of the per-chunk sums waiting to be merged in order.
const WAVE: u64 = 16;
const _: () = assert!(
    WAVE * CHUNK as u64 <= u32::MAX as u64,
    "a wave's counts fit in u32"
);

/// Directions a pass takes at a time within a chunk: their unit vectors (48 KB) stay in the
/// core's L2 cache beside the count tables from pass to pass.
const BLOCK: usize = 2048;

/// Rows of harmonic polynomials the harmonic pass holds at a time: 24 KB, in L1.
const HARMONIC_BLOCK: usize = 128;

/// What the family keeps of one sample.
#[derive(Clone, Debug, PartialEq)]
pub struct StreamSummary {
    /// The precision the directions were made in.
    pub precision: Precision,
    /// The vector checks of every direction.
    pub vectors: VectorStats,
    /// Cell counts, one vector a partition of the family, the equivalence partition last.
    pub counts: Vec<Vec<u64>>,
    /// Sums of the spherical harmonics and their products (the binning-free test).
    pub harmonics: HarmonicMoments,
    /// Lag-1 cross moments (the serial tests).
    pub serial: SerialMoments,
    /// The plain sums of the harmonic polynomials, from which the serial tests take the rest
    /// of their moments (empty when they are off).
    pub serial_harmonics: SobolevAccumulator,
    /// `w = cos theta` about the axis, for the first directions up to the cap.
    pub marginal_w: Vec<f64>,
    /// `phi / 2 pi` about the axis, in [0, 1).
    pub marginal_phi: Vec<f64>,
    /// Numbers a record held: 4 for a file with a reported pdf column, else 3.
    pub columns: usize,
}

impl StreamSummary {
    /// Directions that could be tested (finite, nonzero).
    pub fn n(&self) -> u64 {
        self.harmonics.n()
    }
}

/// The floating-point sums and marginal values of one chunk, merged in chunk order.
struct ChunkSums {
    k: u64,
    harmonics: HarmonicMoments,
    serial: SerialMoments,
    serial_harmonics: SobolevAccumulator,
    marginal_w: Vec<f64>,
    marginal_phi: Vec<f64>,
}

/// One worker's tally of a wave: exact quantities summed, chunk sums kept apart.
struct Partial<'f> {
    family: &'f ComparisonFamily,
    precision: Precision,
    vectors: VectorStats,
    /// Cell counts in u32, as [`Partition::count_into`](crate::stats::Partition::count_into)
    /// makes them: a wave holds fewer than 2^32 directions.
    counts: Vec<Vec<u32>>,
    chunks: Vec<ChunkSums>,
    /// Scratch, reused from block to block: the testable unit vectors of a block.
    units: Vec<Vec3<f64>>,
}

impl Tally for Partial<'_> {
    fn add_chunk<F: Real>(&mut self, k: u64, dirs: &[Vec3<F>]) {
        let sums = self.family.process_chunk(k, dirs, self);
        self.chunks.push(sums);
    }

    fn merge(mut self, o: Self) -> Self {
        self.vectors.merge(&o.vectors);
        for (c, m) in self.counts.iter_mut().zip(&o.counts) {
            add_counts(c, m);
        }
        self.chunks.extend(o.chunks);
        self
    }
}

impl ComparisonFamily {
    fn empty_counts<T: Clone + Default>(&self) -> Vec<Vec<T>> {
        self.all_partitions()
            .map(|p| vec![T::default(); p.len()])
            .collect()
    }

    fn empty_summary(&self, precision: Precision) -> StreamSummary {
        StreamSummary {
            precision,
            vectors: VectorStats::default(),
            counts: self.empty_counts(),
            harmonics: HarmonicMoments::new(),
            serial: SerialMoments::new(),
            serial_harmonics: SobolevAccumulator::new(),
            marginal_w: Vec::new(),
            marginal_phi: Vec::new(),
            columns: 3,
        }
    }

    /// Chunk `k` (directions `k CHUNK ..`): counts and vector checks into `acc`; returns the
    /// chunk's moments and, for the directions below the marginal cap, their marginals. The
    /// chunk goes through [`BLOCK`] directions at a time, each block in passes (module doc).
    fn process_chunk<F: Real>(&self, k: u64, dirs: &[Vec3<F>], acc: &mut Partial) -> ChunkSums {
        let first = k * CHUNK as u64;
        let keep = (self.spec.marginal_cap as u64)
            .saturating_sub(first)
            .min(dirs.len() as u64) as usize;
        let mut sums = ChunkSums {
            k,
            harmonics: HarmonicMoments::new(),
            serial: SerialMoments::new(),
            serial_harmonics: SobolevAccumulator::new(),
            marginal_w: Vec::with_capacity(keep),
            marginal_phi: Vec::with_capacity(keep),
        };
        let mut units = std::mem::take(&mut acc.units);
        for (b, block) in dirs.chunks(BLOCK).enumerate() {
            let start = b * BLOCK;
            let keep = keep.saturating_sub(start).min(block.len());
            self.testable_units(
                first + start as u64,
                block,
                keep,
                acc,
                &mut units,
                &mut sums,
            );
            for (p, counts) in self.all_partitions().zip(acc.counts.iter_mut()) {
                p.count_into(&units, counts);
            }
            self.harmonic_pass(&units, &mut sums);
        }
        acc.units = units;
        sums
    }

    /// The vector-check pass of a block whose first direction has stream index `first`:
    /// records every direction in `acc.vectors` and puts the unit vector of each testable one
    /// in `units`; the marginal values of the testable ones among the block's first `keep` go
    /// into `sums`.
    fn testable_units<F: Real>(
        &self,
        first: u64,
        block: &[Vec3<F>],
        keep: usize,
        acc: &mut Partial,
        units: &mut Vec<Vec3<f64>>,
        sums: &mut ChunkSums,
    ) {
        let tol = norm_tolerance(acc.precision);
        let vectors = &mut acc.vectors;
        // The usual block, every direction finite and unit: in vector lanes, with the same
        // unit vectors as one at a time (the uniform sphere is every direction's support).
        let usual = with_widest_vectors(
            #[inline(always)]
            || vectors.record_unit_block(block, tol, units),
        );
        if usual {
            // The kept marginals are a pass of their own, where they vectorize.
            let (w, phi) = (&mut sums.marginal_w, &mut sums.marginal_phi);
            let start = w.len();
            w.resize(start + keep, 0.0);
            phi.resize(start + keep, 0.0);
            with_widest_vectors(
                #[inline(always)]
                || {
                    for ((w, phi), &unit) in w[start..]
                        .iter_mut()
                        .zip(&mut phi[start..])
                        .zip(&units[..keep])
                    {
                        (*w, *phi) = self.marginals(unit);
                    }
                },
            );
            return;
        }
        units.clear();
        for (i, &d) in block.iter().enumerate() {
            let Some(unit) =
                vectors.record(first + i as u64, to_f64(d), tol, &Target::UniformSphere)
            else {
                continue;
            };
            units.push(unit);
            if i < keep {
                let (w, phi) = self.marginals(unit);
                sums.marginal_w.push(w);
                sums.marginal_phi.push(phi);
            }
        }
    }

    /// `(w, phi / 2 pi)` of `unit` about the family's axis, `w = cos theta`.
    #[inline(always)]
    fn marginals(&self, unit: Vec3<f64>) -> (f64, f64) {
        let local = to_frame(&self.frame, unit);
        (
            dot(self.frame[2], unit).clamp(-1.0, 1.0),
            azimuth_about_z(local) / TAU,
        )
    }

    /// The harmonic pass over a block's unit vectors, [`HARMONIC_BLOCK`] at a time: their
    /// polynomials, then the harmonic and serial moments from them, each sum in stream order.
    fn harmonic_pass(&self, units: &[Vec3<f64>], sums: &mut ChunkSums) {
        let serial = self.spec.serial;
        with_widest_vectors(
            #[inline(always)]
            || {
                let mut polys = [[0.0; COUNT]; HARMONIC_BLOCK];
                for block in units.chunks(HARMONIC_BLOCK) {
                    let polys = &mut polys[..block.len()];
                    if serial {
                        sums.serial_harmonics.push_block::<COUNT>(block, polys);
                    } else {
                        polynomials_of_block_into::<COUNT, false>(
                            block,
                            polys,
                            &mut [[0.0; SUM_LANES]; COUNT],
                            0,
                        );
                    }
                    sums.harmonics.push_block(polys);
                    if serial {
                        sums.serial.push_block(polys);
                    }
                }
            },
        )
    }

    /// Chunks `range` of `source` in parallel, merged into `s` (chunk sums in chunk order).
    fn run_wave<S: ChunkSource>(
        &self,
        s: &mut StreamSummary,
        source: &S,
        range: std::ops::Range<u64>,
    ) {
        let precision = s.precision;
        let merged = binning::run(source, range, || Partial {
            family: self,
            precision,
            vectors: VectorStats::default(),
            counts: self.empty_counts(),
            chunks: Vec::new(),
            units: Vec::with_capacity(BLOCK),
        });
        s.vectors.merge(&merged.vectors);
        for (c, m) in s.counts.iter_mut().zip(&merged.counts) {
            add_narrow_counts(c, m);
        }
        let mut chunks = merged.chunks;
        chunks.sort_by_key(|c| c.k);
        for c in chunks {
            s.harmonics.merge(&c.harmonics);
            s.serial.merge(&c.serial);
            s.serial_harmonics.merge(&c.serial_harmonics);
            s.marginal_w.extend(c.marginal_w);
            s.marginal_phi.extend(c.marginal_phi);
        }
    }

    /// Summarises every direction `reader` holds, `WAVE` chunks a wave (two waves in memory:
    /// one counted while the next is read); `precision` is the precision
    /// they were stored in (it sets the unit-norm tolerance). A reader's reported pdfs are
    /// dropped as they come (the reported pdfs are compared in a pass of their own).
    pub fn summarize_reader(
        &self,
        reader: &mut dyn DirectionReader,
        precision: Precision,
    ) -> Result<StreamSummary, HatboxError> {
        let mut s = self.empty_summary(precision);
        for_each_wave(&mut DirectionsOnly::new(reader), WAVE as usize, |source| {
            self.run_wave(&mut s, source, source.chunks());
        })?;
        s.columns = reader.columns();
        Ok(s)
    }

    /// Summarises `n` directions of `sampler` in `precision`, chunk `k` drawn from
    /// `chunk_rng(seed, stream, k)` (the uniformity family's seeding, so that the same seed
    /// and stream give the same directions).
    pub fn summarize_sampler(
        &self,
        sampler: &dyn Sampler,
        precision: Precision,
        n: u64,
        seed: u64,
        stream: u64,
    ) -> StreamSummary {
        let source = Generated::new(n, CHUNK, seed, stream, SamplerDraw::new(sampler, precision));
        let mut s = self.empty_summary(precision);
        let chunks = source.chunks();
        let mut k0 = 0;
        while k0 < chunks {
            let k1 = (k0 + WAVE).min(chunks);
            self.run_wave(&mut s, &source, k0..k1);
            k0 = k1;
        }
        s
    }
}
