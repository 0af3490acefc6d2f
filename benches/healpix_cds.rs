//! hatbox's HEALPix look-up against the CDS implementation, the `cdshealpix` crate (Centre de
//! Données astronomiques de Strasbourg), at NSIDE 64 in the RING scheme of Górski et al. 2005,
//! the numbering both use.
//!
//! hatbox's `Healpix::cell` takes the unit vector as it is and certifies the cell from a
//! polynomial azimuth, falling back to libm's `atan2` only near a cell edge; `cdshealpix`
//! takes longitude and latitude, so a direction first costs an `atan2` for each. The cases,
//! on 2^20 directions of the fast equal-area sampler (f64), each counting into a table:
//!
//! - `hatbox-count-into`: `Partition::count_into`, as the uniformity engine calls it;
//! - `cdshealpix-ring-hash`: `lon = atan2(y, x)`, `lat = atan2(z, hypot(x, y))`, then
//!   `cdshealpix::ring::hash`;
//! - `cdshealpix-ring-hash-only`: the hash alone, on longitudes and latitudes computed
//!   beforehand (the crate's own cost).
//!
//! Before timing, every direction's two cells are compared, and the bench stops if any
//! differs: the same partition and the same numbering, so the figures compare like with like.
//!
//! `cargo bench --features cdshealpix-bench --bench healpix_cds` (add `-- --quick` for a
//! shorter pass).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use hatbox::rng::chunk_rng;
use hatbox::samplers::equal_area_cylindrical_fast::EqualAreaCylindricalFast;
use hatbox::samplers::Sampler;
use hatbox::stats::partitions::parse_partition;
use std::hint::black_box;

const NSIDE: u32 = 64;
const N: usize = 1 << 20;

fn lon_lat(d: [f64; 3]) -> (f64, f64) {
    let lon = d[1].atan2(d[0]);
    let lon = if lon < 0.0 {
        lon + std::f64::consts::TAU
    } else {
        lon
    };
    (lon, d[2].atan2(d[0].hypot(d[1])))
}

fn healpix(c: &mut Criterion) {
    let mut dirs = vec![[0.0f64; 3]; N];
    EqualAreaCylindricalFast::new().fill_f64(&mut chunk_rng(2007, 11, 0), &mut dirs);
    let partition = parse_partition(&format!("healpix:{NSIDE}"), 0).expect("healpix:64");
    let cells = partition.len();
    let differ = dirs
        .iter()
        .filter(|&&d| {
            let (lon, lat) = lon_lat(d);
            partition.cell(d) as u64 != cdshealpix::ring::hash(NSIDE, lon, lat)
        })
        .count();
    assert_eq!(
        differ, 0,
        "directions whose hatbox and cdshealpix cells differ"
    );
    let angles: Vec<(f64, f64)> = dirs.iter().map(|&d| lon_lat(d)).collect();

    let mut g = c.benchmark_group("healpix-64");
    g.throughput(Throughput::Elements(N as u64));
    g.bench_function("hatbox-count-into", |b| {
        let mut counts = vec![0u32; cells];
        b.iter(|| partition.count_into(black_box(&dirs), &mut counts))
    });
    g.bench_function("cdshealpix-ring-hash", |b| {
        let mut counts = vec![0u32; cells];
        b.iter(|| {
            for &d in black_box(&dirs) {
                let (lon, lat) = lon_lat(d);
                counts[cdshealpix::ring::hash(NSIDE, lon, lat) as usize] += 1;
            }
        })
    });
    g.bench_function("cdshealpix-ring-hash-only", |b| {
        let mut counts = vec![0u32; cells];
        b.iter(|| {
            for &(lon, lat) in black_box(&angles) {
                counts[cdshealpix::ring::hash(NSIDE, lon, lat) as usize] += 1;
            }
        })
    });
    g.finish();
}

criterion_group!(benches, healpix);
criterion_main!(benches);
