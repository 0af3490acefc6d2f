//! The chunked counting engine: every binned test in hatbox counts its directions through it
//! (the uniformity family, the envmap kind's `chi2`, the binning benchmark).
//!
//! # The scheme
//!
//! A stream of `n` directions is cut into chunks of a fixed length `L` (the caller's: [`CHUNK`]
//! for [`Sampler`] streams, the envmap kind its own), chunk `k` holding directions
//! `k L .. min((k + 1) L, n)`. A generated chunk `k` is drawn from its own generator,
//! `chunk_rng(seed, stream, first_chunk + k)` ([`crate::rng::chunk_rng`]; `first_chunk` lets
//! several streams share one `(seed, stream)` in disjoint ranges of chunk indices), by a
//! caller-supplied [`Draw`]. Chunks run in parallel (rayon); each worker adds its chunks into
//! its own [`Tally`] and the tallies are merged. A tally of integer counts is exact under any
//! merge order, so counts are bit-identical for any thread count; a tally with floating-point
//! sums keeps them per chunk and adds them in chunk order afterwards (the uniformity family
//! does). This is the seeding rule of DESIGN.md ("chunked work, each chunk seeded from (seed,
//! check, chunk), merged in a fixed order"). Keying a generator by its place in the work
//! rather than by the thread that runs it is the idea of counter-based generators (Salmon et
//! al., "Parallel random numbers: as easy as 1, 2, 3", SC 2011); here SplitMix64 mixes the key
//! into a xoshiro256++ seed.
//!
//! Changing `L` or the chunk index of a generator changes which generator makes which
//! direction, and so every count: both are fixed per caller.
//!
//! # Static dispatch
//!
//! [`Tally::add_chunk`] and [`Draw::draw`] are generic, and [`CellCounts`] takes its
//! partition as a type parameter, so for a concrete partition its `cell` is inlined into the
//! counting loop (no virtual call a direction). f32 chunks are handed over as drawn and
//! widened to f64 a direction at a time, as every partition's `cell` takes f64.

use crate::geometry::{to_f64, Vec3};
use crate::real::{Precision, Real};
use crate::rng::{chunk_rng, HatRng};
use crate::samplers::Sampler;
use crate::stats::{Partition, LOOKUP_BLOCK};
use rayon::prelude::*;
use std::ops::Range;
use std::sync::Mutex;

/// Directions per chunk of a [`Sampler`] stream. Fixed: changing it changes which generator
/// makes which direction.
pub const CHUNK: usize = 1 << 16;

/// One worker's accumulator: chunks go in whole, in any order; tallies merge in any order.
pub trait Tally: Send + Sized {
    /// Adds chunk `k`, its directions in stream order.
    fn add_chunk<F: Real>(&mut self, k: u64, dirs: &[Vec3<F>]);
    /// Adds another worker's tally. Exact for integer counts; a tally with floating-point
    /// sums keeps them per chunk here and orders them by chunk afterwards.
    fn merge(self, other: Self) -> Self;
}

/// Where chunk `k`'s directions come from: a generated stream ([`Generated`]) or directions
/// read ahead from a file.
pub trait ChunkSource: Sync {
    /// Buffers a worker reuses from chunk to chunk.
    type Scratch: Default + Send;
    /// Makes chunk `k` and hands it to `tally` with [`Tally::add_chunk`].
    fn feed<T: Tally>(&self, k: u64, scratch: &mut Self::Scratch, tally: &mut T);
    /// A worker's scratch for its part of a wave: fresh, unless the source keeps spares.
    fn scratch(&self) -> Self::Scratch {
        Self::Scratch::default()
    }
    /// Takes back a worker's scratch when its part of a wave is done.
    fn recycle(&self, _scratch: Self::Scratch) {}
}

/// Buffers kept from one wave of a run for the next. The workers of a wave each take fresh
/// scratch and tables, hundreds of kilobytes to megabytes, and drop them at the wave's end;
/// the allocator gives memory freed in such sizes back to the kernel, so the next wave's
/// first touch of it is a page fault a page (a few microseconds each on this project's
/// machine: `hatbox check` of 4e6 directions took 65 thousand faults and 0.20 s of system
/// time, 52 thousand and 0.16 s with the reuse). Taken from here and given back instead, the
/// same memory serves every wave. A poisoned lock only stops the reuse.
pub struct Spares<T>(Mutex<Vec<T>>);

impl<T> Default for Spares<T> {
    fn default() -> Self {
        Spares(Mutex::new(Vec::new()))
    }
}

impl<T> Spares<T> {
    /// A spare, if one was given back.
    pub fn take(&self) -> Option<T> {
        self.0.lock().ok()?.pop()
    }

    /// Keeps `t` for a later [`Spares::take`].
    pub fn give(&self, t: T) {
        if let Ok(mut spares) = self.0.lock() {
            spares.push(t);
        }
    }
}

/// A wave of chunks read ahead from a file: chunk `k0 + i` is `wave[i]`.
pub struct ReadAhead {
    /// The index of the wave's first chunk.
    pub k0: u64,
    /// The wave's chunks, in stream order.
    pub wave: Vec<Vec<Vec3<f64>>>,
}

impl ReadAhead {
    /// The indices of the wave's chunks.
    pub fn chunks(&self) -> Range<u64> {
        self.k0..self.k0 + self.wave.len() as u64
    }
}

impl ChunkSource for ReadAhead {
    type Scratch = ();
    fn feed<T: Tally>(&self, k: u64, _: &mut (), tally: &mut T) {
        tally.add_chunk(k, &self.wave[(k - self.k0) as usize]);
    }
}

/// How a generated chunk is drawn from its generator.
pub trait Draw: Sync {
    /// Buffers a worker reuses from chunk to chunk.
    type Scratch: Default + Send;
    /// As [`ChunkSource::scratch`].
    fn scratch(&self) -> Self::Scratch {
        Self::Scratch::default()
    }
    /// As [`ChunkSource::recycle`].
    fn recycle(&self, _scratch: Self::Scratch) {}
    /// Draws the `len` directions of chunk `k` from `rng` and hands them to `tally`.
    fn draw<T: Tally>(
        &self,
        k: u64,
        rng: &mut HatRng,
        len: usize,
        scratch: &mut Self::Scratch,
        tally: &mut T,
    );
}

/// `n` directions cut into chunks of `chunk`, chunk `k` drawn by `draw` from
/// `chunk_rng(seed, stream, first_chunk + k)`.
pub struct Generated<D> {
    /// Directions in all.
    pub n: u64,
    /// Directions a chunk (the last may be shorter).
    pub chunk: u64,
    /// The run's master seed.
    pub seed: u64,
    /// The stream of the unit.
    pub stream: u64,
    /// The chunk index the first chunk draws from.
    pub first_chunk: u64,
    /// Draws one chunk's directions from its generator.
    pub draw: D,
}

impl<D> Generated<D> {
    /// `n` directions of stream `stream` in chunks of `chunk`, from chunk index 0.
    pub fn new(n: u64, chunk: usize, seed: u64, stream: u64, draw: D) -> Generated<D> {
        Generated {
            n,
            chunk: chunk as u64,
            seed,
            stream,
            first_chunk: 0,
            draw,
        }
    }

    /// The number of chunks, the last one possibly short.
    pub fn chunks(&self) -> u64 {
        self.n.div_ceil(self.chunk)
    }

    /// The length of chunk `k`.
    pub fn len_of(&self, k: u64) -> usize {
        (self.n - k * self.chunk).min(self.chunk) as usize
    }
}

impl<D: Draw> ChunkSource for Generated<D> {
    type Scratch = D::Scratch;
    fn feed<T: Tally>(&self, k: u64, scratch: &mut D::Scratch, tally: &mut T) {
        let mut rng = chunk_rng(self.seed, self.stream, self.first_chunk + k);
        self.draw.draw(k, &mut rng, self.len_of(k), scratch, tally);
    }
    fn scratch(&self) -> D::Scratch {
        self.draw.scratch()
    }
    fn recycle(&self, scratch: D::Scratch) {
        self.draw.recycle(scratch)
    }
}

/// Runs chunks `range` of `source` in parallel, each worker into a tally made by `fresh`, and
/// merges the tallies.
pub fn run<S, T>(source: &S, range: Range<u64>, fresh: impl Fn() -> T + Sync + Send) -> T
where
    S: ChunkSource,
    T: Tally,
{
    range
        .into_par_iter()
        .fold(
            || (fresh(), source.scratch()),
            |(mut tally, mut scratch), k| {
                source.feed(k, &mut scratch, &mut tally);
                (tally, scratch)
            },
        )
        .map(|(tally, scratch)| {
            source.recycle(scratch);
            tally
        })
        .reduce(&fresh, T::merge)
}

/// A [`Sampler`]'s batch form in `precision`: `fill_f64` or `fill_f32` on the whole chunk,
/// handed over in the precision it was drawn in. Its chunk buffers serve every wave.
pub struct SamplerDraw<'a> {
    /// The sampler whose batch form draws.
    pub sampler: &'a dyn Sampler,
    /// The float type it draws in.
    pub precision: Precision,
    spares: Spares<SamplerBuffers>,
}

impl<'a> SamplerDraw<'a> {
    /// The batch form of `sampler` in `precision`.
    pub fn new(sampler: &'a dyn Sampler, precision: Precision) -> SamplerDraw<'a> {
        SamplerDraw {
            sampler,
            precision,
            spares: Spares::default(),
        }
    }
}

/// The chunk buffers of [`SamplerDraw`].
#[derive(Default)]
pub struct SamplerBuffers {
    f64: Vec<Vec3<f64>>,
    f32: Vec<Vec3<f32>>,
}

impl Draw for SamplerDraw<'_> {
    type Scratch = SamplerBuffers;
    fn scratch(&self) -> SamplerBuffers {
        self.spares.take().unwrap_or_default()
    }
    fn recycle(&self, scratch: SamplerBuffers) {
        self.spares.give(scratch)
    }
    fn draw<T: Tally>(
        &self,
        k: u64,
        rng: &mut HatRng,
        len: usize,
        b: &mut SamplerBuffers,
        tally: &mut T,
    ) {
        match self.precision {
            Precision::F64 => {
                b.f64.resize(len, [0.0; 3]);
                self.sampler.fill_f64(rng, &mut b.f64[..len]);
                tally.add_chunk(k, &b.f64[..len]);
            }
            Precision::F32 => {
                b.f32.resize(len, [0.0; 3]);
                self.sampler.fill_f32(rng, &mut b.f32[..len]);
                tally.add_chunk(k, &b.f32[..len]);
            }
        }
    }
}

/// Adds `from` into `into`, cell by cell (u64 counts, or u32 ones whose sums stay below 2^32).
pub fn add_counts<T: Copy + std::ops::AddAssign>(into: &mut [T], from: &[T]) {
    for (a, &b) in into.iter_mut().zip(from) {
        *a += b;
    }
}

/// Adds the u32 counts `from` of [`Partition::count_into`] into `into`, cell by cell.
pub fn add_narrow_counts(into: &mut [u64], from: &[u32]) {
    for (a, &b) in into.iter_mut().zip(from) {
        *a += u64::from(b);
    }
}

/// Counts on one partition (index = `partition.cell(direction)`), exact for any number of
/// directions: they are counted in u32 ([`Partition::count_into`]) and added into u64 counts
/// before more than `u32::MAX` directions have gone into the u32 ones. The u64 table is made
/// only then, so a worker's tally below 2^32 directions holds 4 bytes a cell.
pub struct CellCounts<'p, P: ?Sized> {
    partition: &'p P,
    narrow: Vec<u32>,
    /// Directions counted in `narrow`, at most `limit`.
    in_narrow: u64,
    /// `u32::MAX` (smaller in tests, to exercise the widening).
    limit: u64,
    /// Empty until `narrow` first fills.
    wide: Vec<u64>,
}

impl<'p, P: Partition + ?Sized> CellCounts<'p, P> {
    /// Zero counts on every cell of `partition`.
    pub fn new(partition: &'p P) -> CellCounts<'p, P> {
        CellCounts {
            partition,
            narrow: vec![0u32; partition.len()],
            in_narrow: 0,
            limit: u64::from(u32::MAX),
            wide: Vec::new(),
        }
    }

    /// [`CellCounts::new`], widened every `limit` directions.
    #[cfg(test)]
    fn with_limit(partition: &'p P, limit: u64) -> CellCounts<'p, P> {
        CellCounts {
            limit,
            ..CellCounts::new(partition)
        }
    }

    /// Moves the u32 counts into the u64 ones.
    fn widen(&mut self) {
        if self.wide.is_empty() {
            self.wide = vec![0u64; self.narrow.len()];
        }
        add_narrow_counts(&mut self.wide, &self.narrow);
        self.narrow.fill(0);
        self.in_narrow = 0;
    }

    /// The count of directions in each cell.
    pub fn into_counts(mut self) -> Vec<u64> {
        if self.wide.is_empty() {
            return self.narrow.into_iter().map(u64::from).collect();
        }
        self.widen();
        self.wide
    }
}

/// Adds the cells of `dirs` to `counts`, a block at a time through the partition's own
/// [`Partition::count_into`] (its look-ups in vector lanes, with the same cells as `cell`).
#[inline(always)]
fn bin<F: Real, P: Partition + ?Sized>(p: &P, dirs: &[Vec3<F>], counts: &mut [u32]) {
    let mut block = [[0.0; 3]; LOOKUP_BLOCK];
    for chunk in dirs.chunks(LOOKUP_BLOCK) {
        for (b, &d) in block.iter_mut().zip(chunk) {
            *b = to_f64(d);
        }
        p.count_into(&block[..chunk.len()], counts);
    }
}

impl<P: Partition + ?Sized> Tally for CellCounts<'_, P> {
    #[inline(always)]
    fn add_chunk<F: Real>(&mut self, _k: u64, dirs: &[Vec3<F>]) {
        // A chunk longer than the limit is counted in parts.
        for part in dirs.chunks(self.limit as usize) {
            if self.in_narrow + part.len() as u64 > self.limit {
                self.widen();
            }
            bin(self.partition, part, &mut self.narrow);
            self.in_narrow += part.len() as u64;
        }
    }

    fn merge(mut self, other: Self) -> Self {
        if self.in_narrow + other.in_narrow > self.limit {
            self.widen();
        }
        if !other.wide.is_empty() {
            self.widen();
            add_counts(&mut self.wide, &other.wide);
        }
        // No cell of the sum exceeds the directions in both, at most the limit here.
        add_counts(&mut self.narrow, &other.narrow);
        self.in_narrow += other.in_narrow;
        self
    }
}

/// Counts of every chunk of `source` over the cells of `partition`. Bit-identical for any
/// number of threads; memory is one count vector and one chunk's scratch a thread.
pub fn count_source<P, S>(partition: &P, source: &Generated<S>) -> Vec<u64>
where
    P: Partition + ?Sized,
    S: Draw,
{
    run(source, 0..source.chunks(), || CellCounts::new(partition)).into_counts()
}

/// Counts of `n` directions of `sampler` in `precision` over the cells of `partition`, chunk
/// `k` of [`CHUNK`] directions drawn from `chunk_rng(seed, stream, k)` by the sampler's batch
/// form, exactly as the uniformity family draws them: the inner loop of a chi-square test
/// with nothing else in it (no vector checks, no frames, no marginals).
pub fn count_cells<P: Partition>(
    sampler: &dyn Sampler,
    precision: Precision,
    partition: &P,
    n: u64,
    seed: u64,
    stream: u64,
) -> Vec<u64> {
    let draw = SamplerDraw::new(sampler, precision);
    count_source(partition, &Generated::new(n, CHUNK, seed, stream, draw))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::checks::uniformity::{FamilySpec, UniformityFamily};
    use crate::samplers::{build, SamplerParams};
    use crate::stats::partitions::CubeFacePartition;
    use crate::targets::Target;

    #[test]
    fn counts_match_the_engine_and_the_thread_count() {
        let s = build("equal-area-cylindrical-fast", &SamplerParams::default()).unwrap();
        let p = CubeFacePartition::new(8).unwrap();
        let n = 3 * CHUNK as u64 + 123;
        let pool = |t| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .unwrap()
        };
        let one = pool(1).install(|| count_cells(s.as_ref(), Precision::F32, &p, n, 7, 11));
        let two = pool(2).install(|| count_cells(s.as_ref(), Precision::F32, &p, n, 7, 11));
        assert_eq!(one, two);
        assert_eq!(one.iter().sum::<u64>(), n);
        // The same chunks and partition through the uniformity family give the same counts.
        let mut spec = FamilySpec::default_for(Target::UniformSphere, n, Precision::F32);
        spec.partitions = vec!["cube:8".into()];
        spec.sobolev = false;
        spec.serial = None;
        spec.marginals = false;
        let family = UniformityFamily::new(spec).unwrap();
        let data = family.run_sampler(s.as_ref(), Precision::F32, n, 7, 11, &|_| {});
        assert_eq!(data.counts[0], one);
    }

    /// Tables reused from wave to wave start each wave at zero: over three waves the family's
    /// counts are the engine's, and its serial pair counts hold each chunk's pairs once.
    #[test]
    fn reused_tables_count_every_wave_once() {
        let s = build("equal-area-cylindrical-fast", &SamplerParams::default()).unwrap();
        let p = CubeFacePartition::new(4).unwrap();
        let n = 2 * crate::checks::uniformity::WAVE as u64 * CHUNK as u64 + 1001;
        let want = count_cells(s.as_ref(), Precision::F32, &p, n, 3, 5);
        let mut spec = FamilySpec::default_for(Target::UniformSphere, n, Precision::F32);
        spec.partitions = vec!["cube:4".into()];
        spec.sobolev = false;
        spec.serial = Some(1);
        spec.marginals = false;
        let family = UniformityFamily::new(spec).unwrap();
        let data = family.run_sampler(s.as_ref(), Precision::F32, n, 3, 5, &|_| {});
        assert_eq!(data.counts[0], want);
        // Non-overlapping pairs within each chunk: 2^15 a full chunk, 500 in the last.
        let pairs = (n / CHUNK as u64) * (CHUNK as u64 / 2) + (n % CHUNK as u64) / 2;
        assert_eq!(data.serial_counts.iter().sum::<u64>(), pairs);
    }

    /// The u32 counts are added into u64 ones before they could overflow: with the limit
    /// lowered to a few hundred directions (so that chunks are counted in parts and merges
    /// widen), the counts are those of the usual limit, which this run never reaches.
    #[test]
    fn narrow_counts_widen_before_the_limit() {
        let s = build("equal-area-cylindrical-fast", &SamplerParams::default()).unwrap();
        let p = CubeFacePartition::new(3).unwrap();
        let n = 3 * CHUNK as u64 + 123;
        let source = Generated::new(
            n,
            CHUNK,
            7,
            11,
            SamplerDraw::new(s.as_ref(), Precision::F64),
        );
        let want = count_source(&p, &source);
        for limit in [300, CHUNK as u64 - 1, CHUNK as u64 + 1] {
            let got = run(&source, 0..source.chunks(), || {
                CellCounts::with_limit(&p, limit)
            });
            assert!(got.in_narrow <= limit, "limit {limit}");
            assert_eq!(got.into_counts(), want, "limit {limit}");
        }
        assert_eq!(want.iter().sum::<u64>(), n);
    }

    /// The serial pair table takes its cells from a finer cube binning of the family when it
    /// has one (`cube:8` or `cube:16` for pairs on `cube:2`): the same pair counts as when it
    /// looks them up itself (beside `cube:6` or a rotated cube, which it cannot take them
    /// from), over blocks and chunks of every length.
    #[test]
    fn serial_pairs_from_a_finer_cube_are_its_own() {
        let s = build("gaussian", &SamplerParams::default()).unwrap();
        let n = CHUNK as u64 + 2 * 2048 + 77;
        let run = |partitions: &[&str], derived: bool| {
            let mut spec = FamilySpec::default_for(Target::UniformSphere, n, Precision::F64);
            spec.partitions = partitions.iter().map(|p| p.to_string()).collect();
            spec.sobolev = false;
            spec.serial = Some(2);
            spec.marginals = false;
            let family = UniformityFamily::new(spec).unwrap();
            assert_eq!(family.serial_pairs_derived(), derived, "{partitions:?}");
            family
                .run_sampler(s.as_ref(), Precision::F64, n, 5, 8, &|_| {})
                .serial_counts
        };
        let own = run(&["cube:6"], false);
        assert_eq!(run(&["cube:8@rot:1"], false), own);
        assert_eq!(run(&["cube:8"], true), own);
        assert_eq!(run(&["cube:6", "healpix:4", "cube:16"], true), own);
        assert_eq!(run(&["cube:2"], true), own);
        let pairs = (n / CHUNK as u64) * (CHUNK as u64 / 2) + (n % CHUNK as u64) / 2;
        assert_eq!(own.iter().sum::<u64>(), pairs);
    }

    #[test]
    fn chunks_are_cut_and_seeded_as_stated() {
        // Chunk k of a generated stream is drawn from chunk_rng(seed, stream, first_chunk + k)
        // and holds min(L, n - k L) directions: count chunk by chunk by hand and compare.
        let s = build("gaussian", &SamplerParams::default()).unwrap();
        let p = CubeFacePartition::new(2).unwrap();
        let (n, len) = (2 * 1000 + 7, 1000usize);
        let mut src = Generated::new(n, len, 5, 9, SamplerDraw::new(s.as_ref(), Precision::F64));
        src.first_chunk = 40;
        assert_eq!((src.chunks(), src.len_of(2)), (3, 7));
        let mut want = vec![0u64; p.len()];
        for k in 0..3u64 {
            let mut dirs = vec![[0.0; 3]; src.len_of(k)];
            s.fill_f64(&mut chunk_rng(5, 9, 40 + k), &mut dirs);
            dirs.iter().for_each(|&d| want[p.cell(d)] += 1);
        }
        assert_eq!(count_source(&p, &src), want);
    }
}
