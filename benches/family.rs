//! The uniformity family's engine, test by test: the base pipeline and each test's marginal
//! cost, in ns per direction on the whole machine (issue 11).
//!
//! Every case runs `UniformityFamily::run_sampler` then `evaluate` on `N` directions of the
//! f32 fast equal-area sampler against the uniform sphere, as `hatbox run` does, with
//! rayon's default pool (one thread a core):
//!
//! - `generate`: the sampler's `fill_f32` into the engine's chunks, nothing else: the floor;
//! - `base`: the family with no test at all: generation, the vector checks (finite, unit, in
//!   the support), conversion and the hand-off to the tests;
//! - `+TEST`: the family with that one test, so `+TEST` minus `base` is its marginal cost;
//! - `family`: the default family for `N` (`FamilySpec::default_for`).
//!
//! After the criterion group it prints its own table: the median of 5 runs of each, in ns per
//! direction and M directions per second, and each test's marginal cost in ns per direction
//! per core (unless `HATBOX_FAMILY_SUMMARY=0`).
//!
//! `cargo bench --bench family` (add `-- --quick` for a shorter criterion pass).

use criterion::{criterion_group, Criterion, Throughput};
use hatbox::checks::binning::CHUNK;
use hatbox::checks::uniformity::{FamilySpec, UniformityFamily};
use hatbox::real::Precision;
use hatbox::rng::chunk_rng;
use hatbox::samplers::equal_area_cylindrical_fast::EqualAreaCylindricalFast;
use hatbox::samplers::Sampler;
use hatbox::targets::Target;
use rayon::prelude::*;
use std::hint::black_box;
use std::time::{Duration, Instant};

const N: u64 = 1 << 24;
const SEED: u64 = 2007;
const STREAM: u64 = 3;

/// A family with no test: what every test pays before it runs.
fn bare() -> FamilySpec {
    let mut s = FamilySpec::default_for(Target::UniformSphere, N, Precision::F32);
    s.partitions.clear();
    s.sobolev = false;
    s.serial = None;
    s.marginals = false;
    s.g_test = false;
    s.max_cell = false;
    s
}

/// The cases: a name and its spec (`None` for generation alone).
fn cases() -> Vec<(String, Option<FamilySpec>)> {
    let mut cases = vec![
        ("generate".to_string(), None),
        ("base".into(), Some(bare())),
    ];
    let default = FamilySpec::default_for(Target::UniformSphere, N, Precision::F32);
    for p in &default.partitions {
        let mut s = bare();
        s.partitions = vec![p.clone()];
        cases.push((format!("+{p}"), Some(s)));
    }
    let mut s = bare();
    s.sobolev = true;
    cases.push(("+sobolev".into(), Some(s)));
    let mut s = bare();
    s.serial = default.serial;
    cases.push(("+serial".into(), Some(s)));
    let mut s = bare();
    s.marginals = true;
    cases.push(("+ks,ad".into(), Some(s)));
    cases.push(("family".into(), Some(default)));
    cases
}

/// Generation alone, chunked as the engine chunks; returns a value that depends on every
/// chunk so that nothing is optimized away.
fn generate(s: &EqualAreaCylindricalFast) -> f32 {
    let nchunks = N.div_ceil(CHUNK as u64);
    (0..nchunks)
        .into_par_iter()
        .fold(
            || (vec![[0.0f32; 3]; CHUNK], 0.0f32),
            |(mut buf, acc), k| {
                let len = (N - k * CHUNK as u64).min(CHUNK as u64) as usize;
                let mut rng = chunk_rng(SEED, STREAM, k);
                s.fill_f32(&mut rng, &mut buf[..len]);
                let last = black_box(&buf[..len])[len - 1][2];
                (buf, acc + last)
            },
        )
        .map(|(_, acc)| acc)
        .sum()
}

/// One run of a case; returns something that depends on its result.
fn run(s: &EqualAreaCylindricalFast, family: Option<&UniformityFamily>) -> f64 {
    match family {
        None => f64::from(generate(s)),
        Some(f) => {
            let data = f.run_sampler(s, Precision::F32, N, SEED, STREAM, &|_| {});
            let result = f.evaluate(data);
            result.tests.len() as f64 + result.n as f64
        }
    }
}

fn built(cases: &[(String, Option<FamilySpec>)]) -> Vec<(String, Option<UniformityFamily>)> {
    cases
        .iter()
        .map(|(name, spec)| {
            let f = spec
                .clone()
                .map(|s| UniformityFamily::new(s).expect("a valid family"));
            (name.clone(), f)
        })
        .collect()
}

fn bench_family(c: &mut Criterion) {
    let s = EqualAreaCylindricalFast::new();
    let families = built(&cases());
    let mut g = c.benchmark_group("family");
    g.throughput(Throughput::Elements(N));
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(4));
    for (name, f) in &families {
        g.bench_function(name, |b| b.iter(|| black_box(run(&s, f.as_ref()))));
    }
    g.finish();
}

criterion_group!(benches, bench_family);

fn median_seconds(s: &EqualAreaCylindricalFast, f: Option<&UniformityFamily>) -> f64 {
    let mut t: Vec<f64> = (0..5)
        .map(|_| {
            let start = Instant::now();
            black_box(run(s, f));
            start.elapsed().as_secs_f64()
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[2]
}

fn summary() {
    let s = EqualAreaCylindricalFast::new();
    let families = built(&cases());
    let cores = rayon::current_num_threads() as f64;
    println!("\nfamily: {N} f32 fast equal-area directions a run, {cores} threads, median of 5\n");
    println!(
        "{:<22} {:>12} {:>14} {:>22}",
        "case", "ns/dir", "M dir/s", "marginal ns/dir/core"
    );
    let mut base = None;
    for (name, f) in &families {
        let ns = median_seconds(&s, f.as_ref()) * 1e9 / N as f64;
        let marginal = match (base, name.starts_with('+')) {
            (Some(b), true) => format!("{:.2}", (ns - b) * cores),
            _ => String::new(),
        };
        if name == "base" {
            base = Some(ns);
        }
        println!("{name:<22} {ns:>12.2} {:>14.0} {marginal:>22}", 1e3 / ns);
    }
}

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
    // `HATBOX_FAMILY_SUMMARY=0` leaves the table out, so that a profile of one filtered
    // case holds that case alone.
    let table = std::env::var("HATBOX_FAMILY_SUMMARY").map_or(true, |v| v != "0");
    if table && std::env::args().any(|a| a == "--bench") {
        summary();
    }
}
