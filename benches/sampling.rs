//! What does a direction cost? One group a question, in directions per second
//! (`Throughput::Elements`), each group with the two baselines of issue 5: `two-uniforms`
//! (two uniforms a sample from `hatbox::rng`, stored as `[u, v, 0]` in the same buffer: the
//! random numbers a two-uniform sampler cannot avoid) and `rand-distr-unit-sphere`
//! (rand_distr's `UnitSphere`, Marsaglia 1972, the catalog's peer).
//!
//! - `sphere-f64`: every correct sampler of the uniform sphere in the catalog, batch form
//!   (`fill_f64`, one call through `&dyn Sampler` a batch);
//! - `sphere-f32`: the same in f32;
//! - `cone`: the cap samplers at theta_max = 0.5, f64 and f32.
//!
//! `cargo bench --bench sampling -- --warm-up-time 1 --measurement-time 3`. The suite's
//! `timing` kind measures the same forms interleaved with the baselines (same-run ratios);
//! this is the criterion view of them.

use criterion::{criterion_group, criterion_main, BenchmarkGroup, Criterion, Throughput};
use hatbox::geometry::Vec3;
use hatbox::rng::{chunk_rng, uniform_f64, uniform_pair_f32, HatRng};
use hatbox::samplers::{catalog, Sampler, SamplerParams};
use hatbox::targets::Target;
use std::hint::black_box;

/// Directions per timed iteration: 2^14 (384 KiB in f64) stay in L2.
const N: usize = 1 << 14;

fn rng() -> HatRng {
    chunk_rng(2007, 5, 0)
}

/// The correct samplers of the uniform sphere, in catalog order.
fn sphere_samplers() -> Vec<(&'static str, Box<dyn Sampler>)> {
    catalog()
        .into_iter()
        .filter(|e| e.needs().is_none())
        .filter_map(|e| {
            let s = (e.build)(&SamplerParams::default()).ok()?;
            let i = s.info();
            (i.claims == Target::UniformSphere && i.defect.is_none()).then_some((e.name, s))
        })
        .collect()
}

fn cone_samplers() -> Vec<(&'static str, Box<dyn Sampler>)> {
    let params = SamplerParams {
        theta_max: Some(0.5),
        ..SamplerParams::default()
    };
    ["cone-naive", "cone-versine"]
        .into_iter()
        .map(|n| {
            (
                n,
                hatbox::samplers::build(n, &params).expect("cone sampler"),
            )
        })
        .collect()
}

fn two_uniforms_f64<M: criterion::measurement::Measurement>(
    g: &mut BenchmarkGroup<'_, M>,
    id: &str,
) {
    let (mut r, mut out) = (rng(), vec![[0.0f64; 3]; N]);
    g.bench_function(id, |b| {
        b.iter(|| {
            for o in out.iter_mut() {
                *o = [uniform_f64(&mut r), uniform_f64(&mut r), 0.0];
            }
            black_box(&mut out);
        })
    });
}

fn two_uniforms_f32<M: criterion::measurement::Measurement>(
    g: &mut BenchmarkGroup<'_, M>,
    id: &str,
) {
    let (mut r, mut out) = (rng(), vec![[0.0f32; 3]; N]);
    g.bench_function(id, |b| {
        b.iter(|| {
            for o in out.iter_mut() {
                let (u, v) = uniform_pair_f32(&mut r);
                *o = [u, v, 0.0];
            }
            black_box(&mut out);
        })
    });
}

fn fill_f64<M: criterion::measurement::Measurement>(
    g: &mut BenchmarkGroup<'_, M>,
    id: &str,
    s: &dyn Sampler,
) {
    let (mut r, mut out): (HatRng, Vec<Vec3<f64>>) = (rng(), vec![[0.0; 3]; N]);
    g.bench_function(id, |b| {
        b.iter(|| {
            s.fill_f64(&mut r, &mut out);
            black_box(&mut out);
        })
    });
}

fn fill_f32<M: criterion::measurement::Measurement>(
    g: &mut BenchmarkGroup<'_, M>,
    id: &str,
    s: &dyn Sampler,
) {
    let (mut r, mut out): (HatRng, Vec<Vec3<f32>>) = (rng(), vec![[0.0; 3]; N]);
    g.bench_function(id, |b| {
        b.iter(|| {
            s.fill_f32(&mut r, &mut out);
            black_box(&mut out);
        })
    });
}

fn sphere_f64(c: &mut Criterion) {
    let mut g = c.benchmark_group("sphere-f64");
    g.throughput(Throughput::Elements(N as u64));
    two_uniforms_f64(&mut g, "two-uniforms");
    for (name, s) in sphere_samplers() {
        fill_f64(&mut g, name, s.as_ref());
    }
    g.finish();
}

fn sphere_f32(c: &mut Criterion) {
    let mut g = c.benchmark_group("sphere-f32");
    g.throughput(Throughput::Elements(N as u64));
    two_uniforms_f32(&mut g, "two-uniforms");
    for (name, s) in sphere_samplers() {
        fill_f32(&mut g, name, s.as_ref());
    }
    g.finish();
}

fn cone(c: &mut Criterion) {
    let peer = hatbox::samplers::build("rand-distr-unit-sphere", &SamplerParams::default())
        .expect("rand-distr-unit-sphere");
    let mut g = c.benchmark_group("cone");
    g.throughput(Throughput::Elements(N as u64));
    two_uniforms_f64(&mut g, "two-uniforms/f64");
    two_uniforms_f32(&mut g, "two-uniforms/f32");
    fill_f64(&mut g, "rand-distr-unit-sphere/f64", peer.as_ref());
    fill_f32(&mut g, "rand-distr-unit-sphere/f32", peer.as_ref());
    for (name, s) in cone_samplers() {
        fill_f64(&mut g, &format!("{name}/f64"), s.as_ref());
        fill_f32(&mut g, &format!("{name}/f32"), s.as_ref());
    }
    g.finish();
}

criterion_group!(benches, sphere_f64, sphere_f32, cone);
criterion_main!(benches);
