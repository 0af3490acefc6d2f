//! Issue 3, item 6: the f32 fast equal-area sampler generated and binned into a 6 x 64^2
//! cube-map partition, 10^8 samples an iteration split over 2 threads (rayon), against
//! generation alone and binning alone. Target: >= 10^8 samples per second generated and
//! binned on the project's 2-core machine.
//!
//! - `generate`: chunks of `CHUNK` directions drawn by `fill_f32` from their chunk
//!   generators, as the engine draws them, and dropped;
//! - `generate+bin`: `hatbox::checks::binning::count_cells`, the counting engine every binned
//!   test uses (the same chunks, counted a block at a time by `Partition::count_into`, the
//!   look-ups in vector lanes, counts merged exactly);
//! - `bin`: 2^20 directions made once, binned 96 times over (100,663,296 cell look-ups), the
//!   same way.
//!
//! After the criterion groups (under `cargo bench` only) it prints its own summary: the
//! median of 5 runs of each, samples per second, and the ratio of generate+bin to generate.
//!
//! `cargo bench --bench binning`.

use criterion::{criterion_group, Criterion, Throughput};
use hatbox::checks::binning::count_cells;
use hatbox::checks::uniformity::CHUNK;
use hatbox::geometry::{to_f64, Vec3};
use hatbox::real::Precision;
use hatbox::rng::chunk_rng;
use hatbox::samplers::equal_area_cylindrical_fast::EqualAreaCylindricalFast;
use hatbox::samplers::Sampler;
use hatbox::stats::partitions::CubeFacePartition;
use hatbox::stats::Partition;
use rayon::prelude::*;
use std::hint::black_box;
use std::time::{Duration, Instant};

const N: u64 = 100_000_000;
const THREADS: usize = 2;
const SEED: u64 = 2007;
const STREAM: u64 = 3;
const BIN_BUFFER: usize = 1 << 20;
const BIN_REPEATS: usize = 96;

fn pool() -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(THREADS)
        .build()
        .expect("a 2-thread pool")
}

/// Generation alone, chunked as `count_cells` chunks it; returns a value that depends on
/// every chunk so nothing is optimized away.
fn generate(s: &EqualAreaCylindricalFast, n: u64) -> f32 {
    let nchunks = n.div_ceil(CHUNK as u64);
    (0..nchunks)
        .into_par_iter()
        .fold(
            || (vec![[0.0f32; 3]; CHUNK], 0.0f32),
            |(mut buf, acc), k| {
                let len = (n - k * CHUNK as u64).min(CHUNK as u64) as usize;
                let mut rng = chunk_rng(SEED, STREAM, k);
                s.fill_f32(&mut rng, &mut buf[..len]);
                let last = black_box(&buf[..len])[len - 1][2];
                (buf, acc + last)
            },
        )
        .map(|(_, acc)| acc)
        .sum()
}

fn generate_and_bin(s: &EqualAreaCylindricalFast, p: &CubeFacePartition, n: u64) -> u64 {
    let counts = count_cells(s, Precision::F32, p, n, SEED, STREAM);
    counts[0] + counts[counts.len() - 1]
}

/// Binning alone: `dirs` binned `BIN_REPEATS` times, half of each pass a thread.
fn bin(p: &CubeFacePartition, dirs: &[Vec3<f32>]) -> u64 {
    let halves: Vec<&[Vec3<f32>]> = dirs.chunks(dirs.len().div_ceil(THREADS)).collect();
    let totals: Vec<Vec<u32>> = halves
        .par_iter()
        .map(|part| {
            let mut counts = vec![0u32; p.len()];
            // As the engine bins: a block converted to f64, then the partition's own
            // `count_into` (its look-ups in vector lanes).
            let mut block = [[0.0f64; 3]; 256];
            for _ in 0..BIN_REPEATS {
                for chunk in black_box(*part).chunks(block.len()) {
                    for (b, &d) in block.iter_mut().zip(chunk) {
                        *b = to_f64(d);
                    }
                    p.count_into(&block[..chunk.len()], &mut counts);
                }
            }
            counts
        })
        .collect();
    totals.iter().map(|c| u64::from(c[0])).sum()
}

fn directions(s: &EqualAreaCylindricalFast) -> Vec<Vec3<f32>> {
    let mut dirs = vec![[0.0f32; 3]; BIN_BUFFER];
    s.fill_f32(&mut chunk_rng(SEED, STREAM, 0), &mut dirs);
    dirs
}

fn binning(c: &mut Criterion) {
    let s = EqualAreaCylindricalFast::new();
    let p = CubeFacePartition::new(64).expect("cube:64");
    let pool = pool();
    let mut g = c.benchmark_group("binning-f32-cube64");
    g.sample_size(10);
    g.warm_up_time(Duration::from_secs(2));
    g.measurement_time(Duration::from_secs(12));
    g.throughput(Throughput::Elements(N));
    g.bench_function("generate", |b| {
        b.iter(|| pool.install(|| black_box(generate(&s, N))))
    });
    g.bench_function("generate+bin", |b| {
        b.iter(|| pool.install(|| black_box(generate_and_bin(&s, &p, N))))
    });
    let dirs = directions(&s);
    g.throughput(Throughput::Elements((BIN_BUFFER * BIN_REPEATS) as u64));
    g.bench_function("bin", |b| {
        b.iter(|| pool.install(|| black_box(bin(&p, &dirs))))
    });
    g.finish();
}

/// Median seconds of 5 runs of `f`.
fn median_seconds(mut f: impl FnMut()) -> f64 {
    let mut t: Vec<f64> = (0..5)
        .map(|_| {
            let t0 = Instant::now();
            f();
            t0.elapsed().as_secs_f64()
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[2]
}

fn summary() {
    let s = EqualAreaCylindricalFast::new();
    let p = CubeFacePartition::new(64).expect("cube:64");
    let pool = pool();
    let dirs = directions(&s);
    let gen = median_seconds(|| {
        pool.install(|| black_box(generate(&s, N)));
    });
    let both = median_seconds(|| {
        pool.install(|| black_box(generate_and_bin(&s, &p, N)));
    });
    let bin_only = median_seconds(|| {
        pool.install(|| black_box(bin(&p, &dirs)));
    });
    let m = |n: f64, t: f64| n / t / 1e6;
    println!(
        "binning summary ({THREADS} threads, f32 equal-area-cylindrical-fast, cube:64, median of 5):\n  \
         generate      {:8.1} million samples/s\n  \
         generate+bin  {:8.1} million samples/s (target >= 100)\n  \
         bin           {:8.1} million samples/s\n  \
         generate+bin time / generate time = {:.2}",
        m(N as f64, gen),
        m(N as f64, both),
        m((BIN_BUFFER * BIN_REPEATS) as f64, bin_only),
        both / gen
    );
}

criterion_group!(benches, binning);

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
    if std::env::args().any(|a| a == "--bench") {
        summary();
    }
}
