//! One sample's summary for the two-sample family, gathered in one streaming pass: vector
//! checks, cell counts on every partition, harmonic moments, serial moments, and the first
//! [`super::ComparisonSpec::marginal_cap`] marginal values.

use super::ComparisonFamily;
use crate::checks::uniformity::{DirectionReader, CHUNK};
use crate::error::HatboxError;
use crate::geometry::{dot, to_f64, to_frame, Vec3};
use crate::real::Precision;
use crate::rng::chunk_rng;
use crate::samplers::Sampler;
use crate::stats::serial::SerialMoments;
use crate::stats::two_sample::HarmonicMoments;
use crate::stats::vectors::{norm_tolerance, VectorStats};
use crate::targets::Target;
use std::f64::consts::TAU;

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
}

impl StreamSummary {
    /// Directions that could be tested (finite, nonzero).
    pub fn n(&self) -> u64 {
        self.harmonics.n()
    }
}

impl ComparisonFamily {
    fn empty_summary(&self, precision: Precision) -> StreamSummary {
        StreamSummary {
            precision,
            vectors: VectorStats::default(),
            counts: self.all_partitions().map(|p| vec![0u64; p.len()]).collect(),
            harmonics: HarmonicMoments::new(),
            serial: SerialMoments::new(),
            marginal_w: Vec::new(),
            marginal_phi: Vec::new(),
        }
    }

    /// Adds directions `first..first + dirs.len()` of a sample to its summary.
    fn push_chunk(&self, s: &mut StreamSummary, first: u64, dirs: &[Vec3<f64>]) {
        let tol = norm_tolerance(s.precision);
        for (i, &d) in dirs.iter().enumerate() {
            let Some(unit) = s
                .vectors
                .record(first + i as u64, d, tol, &Target::UniformSphere)
            else {
                continue;
            };
            for (p, counts) in self.all_partitions().zip(s.counts.iter_mut()) {
                counts[p.cell(unit)] += 1;
            }
            s.harmonics.push(unit);
            if self.spec.serial {
                s.serial.push(unit);
            }
            if s.marginal_w.len() < self.spec.marginal_cap {
                let local = to_frame(&self.frame, unit);
                s.marginal_w.push(dot(self.frame[2], unit).clamp(-1.0, 1.0));
                let phi = local[1].atan2(local[0]) / TAU;
                let phi = if phi < 0.0 { phi + 1.0 } else { phi };
                s.marginal_phi.push(if phi >= 1.0 { 0.0 } else { phi });
            }
        }
    }

    /// Summarises every direction `reader` holds, one chunk in memory at a time; `precision`
    /// is the precision they were stored in (it sets the unit-norm tolerance).
    pub fn summarize_reader(
        &self,
        reader: &mut dyn DirectionReader,
        precision: Precision,
    ) -> Result<StreamSummary, HatboxError> {
        let mut s = self.empty_summary(precision);
        let mut buf = Vec::with_capacity(CHUNK);
        // The reported pdfs of an N x 4 file are not compared (yet): drop them as they come,
        // so that memory stays bounded.
        let mut pdfs = Vec::new();
        let mut first = 0u64;
        loop {
            buf.clear();
            let got = reader.read(&mut buf, CHUNK)?;
            reader.take_reported_pdfs(&mut pdfs);
            pdfs.clear();
            if got == 0 {
                break;
            }
            self.push_chunk(&mut s, first, &buf);
            first += got as u64;
        }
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
        let mut s = self.empty_summary(precision);
        let mut buf: Vec<Vec3<f64>> = Vec::with_capacity(CHUNK);
        let mut buf32: Vec<Vec3<f32>> = Vec::new();
        for k in 0..n.div_ceil(CHUNK as u64) {
            let len = (n - k * CHUNK as u64).min(CHUNK as u64) as usize;
            let mut rng = chunk_rng(seed, stream, k);
            buf.clear();
            match precision {
                Precision::F64 => {
                    buf.resize(len, [0.0; 3]);
                    sampler.fill_f64(&mut rng, &mut buf);
                }
                Precision::F32 => {
                    buf32.clear();
                    buf32.resize(len, [0.0; 3]);
                    sampler.fill_f32(&mut rng, &mut buf32);
                    buf.extend(buf32.iter().map(|v| to_f64(*v)));
                }
            }
            self.push_chunk(&mut s, k * CHUNK as u64, &buf);
        }
        s
    }
}
