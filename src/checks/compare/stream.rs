//! One sample's summary for the two-sample family: vector checks, cell counts on every
//! partition, harmonic moments, serial moments, and the first
//! [`super::ComparisonSpec::marginal_cap`] marginal values.
//!
//! Directions go through the counting engine of [`crate::checks::binning`], as the uniformity
//! family's do: chunks of [`CHUNK`] (a sampler's chunk `k` drawn from `chunk_rng(seed, stream,
//! k)`), processed in parallel a wave at a time. Counts and vector checks are integers and
//! merge in any order; each chunk's floating-point sums (harmonic and serial moments) and
//! marginal values are kept apart and merged in chunk order. So a summary is bit-identical for
//! any number of threads. As in the uniformity family, the serial tests pair successive
//! directions within a chunk only (a chunk join forms no pair).

use super::ComparisonFamily;
use crate::checks::binning::{self, add_counts, ChunkSource, Generated, SamplerDraw, Tally};
use crate::checks::uniformity::{for_each_wave, DirectionReader, DirectionsOnly, CHUNK};
use crate::error::HatboxError;
use crate::geometry::{dot, to_f64, to_frame, Vec3};
use crate::real::{Precision, Real};
use crate::samplers::Sampler;
use crate::stats::serial::SerialMoments;
use crate::stats::two_sample::HarmonicMoments;
use crate::stats::vectors::{norm_tolerance, VectorStats};
use crate::targets::{azimuth_about_z, Target};
use std::f64::consts::TAU;

/// Chunks processed per parallel wave: bounds the memory of read-ahead file chunks (16 x 1.5 MB)
/// and of the per-chunk sums waiting to be merged in order.
const WAVE: u64 = 16;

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
    marginal_w: Vec<f64>,
    marginal_phi: Vec<f64>,
}

/// One worker's tally of a wave: exact quantities summed, chunk sums kept apart.
struct Partial<'f> {
    family: &'f ComparisonFamily,
    precision: Precision,
    vectors: VectorStats,
    counts: Vec<Vec<u64>>,
    chunks: Vec<ChunkSums>,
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
    fn empty_counts(&self) -> Vec<Vec<u64>> {
        self.all_partitions().map(|p| vec![0u64; p.len()]).collect()
    }

    fn empty_summary(&self, precision: Precision) -> StreamSummary {
        StreamSummary {
            precision,
            vectors: VectorStats::default(),
            counts: self.empty_counts(),
            harmonics: HarmonicMoments::new(),
            serial: SerialMoments::new(),
            marginal_w: Vec::new(),
            marginal_phi: Vec::new(),
            columns: 3,
        }
    }

    /// Chunk `k` (directions `k CHUNK ..`): counts and vector checks into `acc`; returns the
    /// chunk's moments and, for the directions below the marginal cap, their marginals.
    fn process_chunk<F: Real>(&self, k: u64, dirs: &[Vec3<F>], acc: &mut Partial) -> ChunkSums {
        let first = k * CHUNK as u64;
        let tol = norm_tolerance(acc.precision);
        let keep = (self.spec.marginal_cap as u64)
            .saturating_sub(first)
            .min(dirs.len() as u64) as usize;
        let mut sums = ChunkSums {
            k,
            harmonics: HarmonicMoments::new(),
            serial: SerialMoments::new(),
            marginal_w: Vec::with_capacity(keep),
            marginal_phi: Vec::with_capacity(keep),
        };
        for (i, &d) in dirs.iter().enumerate() {
            let Some(unit) =
                acc.vectors
                    .record(first + i as u64, to_f64(d), tol, &Target::UniformSphere)
            else {
                continue;
            };
            for (p, counts) in self.all_partitions().zip(acc.counts.iter_mut()) {
                counts[p.cell(unit)] += 1;
            }
            sums.harmonics.push(unit);
            if self.spec.serial {
                sums.serial.push(unit);
            }
            if i < keep {
                let local = to_frame(&self.frame, unit);
                sums.marginal_w
                    .push(dot(self.frame[2], unit).clamp(-1.0, 1.0));
                sums.marginal_phi.push(azimuth_about_z(local) / TAU);
            }
        }
        sums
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
        });
        s.vectors.merge(&merged.vectors);
        for (c, m) in s.counts.iter_mut().zip(&merged.counts) {
            add_counts(c, m);
        }
        let mut chunks = merged.chunks;
        chunks.sort_by_key(|c| c.k);
        for c in chunks {
            s.harmonics.merge(&c.harmonics);
            s.serial.merge(&c.serial);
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
