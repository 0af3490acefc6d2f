//! Tests shared by every partition (sums, samples against exact probabilities, parsing,
//! rotations); one file per partition for the rest.

mod cube;
mod healpix;
mod lat_long;

use super::*;
use crate::geometry::{norm, scale};
use crate::rng::{chunk_rng, uniform_f64, HatRng};
use rand_distr::{Distribution, StandardNormal};
use statrs::distribution::{Binomial, DiscreteCDF};

/// A uniform direction that shares no code with the maps: three normals, normalized.
pub(super) fn random_unit(rng: &mut HatRng) -> Vec3<f64> {
    loop {
        let v: Vec3<f64> = [
            StandardNormal.sample(rng),
            StandardNormal.sample(rng),
            StandardNormal.sample(rng),
        ];
        let r = norm(v);
        if r > 1e-6 {
            return scale(v, 1.0 / r);
        }
    }
}

/// A direction from `target` by independent means: rejection from the uniform sphere for
/// the uniform-density targets, Malley's method (a uniform disk point lifted to the
/// hemisphere) for the cosine target.
pub(super) fn sample_target(target: &Target, rng: &mut HatRng) -> Vec3<f64> {
    match target {
        Target::CosineHemisphere { .. } => loop {
            let x = 2.0 * uniform_f64(rng) - 1.0;
            let y = 2.0 * uniform_f64(rng) - 1.0;
            let r2 = x * x + y * y;
            if r2 < 1.0 {
                return [x, y, (1.0 - r2).sqrt()];
            }
        },
        _ => loop {
            let v = random_unit(rng);
            if target.pdf(v) > 0.0 {
                return v;
            }
        },
    }
}

pub(super) const Z: Vec3<f64> = crate::targets::Z_AXIS;

pub(super) fn cap(theta_max: f64) -> Target {
    Target::Cap { axis: Z, theta_max }
}

/// The targets every partition must handle, caps from tiny to the whole sphere.
pub(super) fn all_targets() -> Vec<Target> {
    let mut t = vec![
        Target::UniformSphere,
        Target::UniformHemisphere { axis: Z },
        Target::CosineHemisphere { axis: Z },
    ];
    for th in [
        1e-7,
        1e-4,
        0.1,
        0.5,
        std::f64::consts::FRAC_PI_4,
        0.9,
        1.0,
        1.2,
        std::f64::consts::FRAC_PI_2,
        1.7,
        2.5,
        PI - 1e-4,
        PI,
    ] {
        t.push(cap(th));
    }
    t
}

/// `sum p = 1` within the stated error (and `tol` at most), every `p` finite and >= 0.
pub(super) fn assert_sums_to_one(cp: &CellProbabilities, tol: f64, what: &str) {
    assert!(
        cp.max_abs_error.is_finite() && cp.max_abs_error >= 0.0,
        "{what}"
    );
    let (mut sum, mut c) = (0.0f64, 0.0f64); // Neumaier summation
    for &p in &cp.p {
        assert!(p.is_finite() && p >= -cp.max_abs_error, "{what}: p = {p}");
        let t = sum + p;
        c += if sum.abs() >= p.abs() {
            (sum - t) + p
        } else {
            (p - t) + sum
        };
        sum = t;
    }
    let err = (sum + c - 1.0).abs();
    let bound = cp.p.len() as f64 * cp.max_abs_error + 4.0 * f64::EPSILON;
    assert!(
        err <= bound && err <= tol,
        "{what}: |sum - 1| = {err:e}, stated bound {bound:e}, tolerance {tol:e}"
    );
}

/// Bins `n` independent draws from `target` and holds every cell's count to its binomial
/// distribution under `cp`, two-sided, at a family-wise level of 1e-6 (Bonferroni over the
/// cells). A cell of probability 0 must stay empty.
pub(super) fn counts_fit(
    part: &dyn Partition,
    cp: &CellProbabilities,
    target: &Target,
    n: u64,
    seed: u64,
) -> Result<(), String> {
    let mut rng = chunk_rng(seed, 0, 0);
    let mut counts = vec![0u64; part.len()];
    for _ in 0..n {
        counts[part.cell(sample_target(target, &mut rng))] += 1;
    }
    let level = 1e-6 / part.len() as f64;
    let name = part.name();
    for (i, (&c, &p)) in counts.iter().zip(&cp.p).enumerate() {
        if p <= 0.0 {
            if c > 0 {
                return Err(format!(
                    "{name} {target:?}: cell {i} has p = {p} but {c} hits"
                ));
            }
            continue;
        }
        let b = Binomial::new(p.min(1.0), n).unwrap();
        let lower = b.cdf(c);
        let upper = if c == 0 { 1.0 } else { b.sf(c - 1) };
        let two_sided = (2.0 * lower.min(upper)).min(1.0);
        if two_sided <= level {
            return Err(format!(
                "{name} {target:?}: cell {i}: {c} hits, expected {:.1} (p = {p:e}), \
                 two-sided p-value {two_sided:e}",
                p * n as f64
            ));
        }
    }
    Ok(())
}

/// [`counts_fit`] against the partition's own exact probabilities for `target`.
pub(super) fn assert_counts_match(part: &dyn Partition, target: &Target, n: u64, seed: u64) {
    let cp = part.cell_probabilities(target).unwrap();
    counts_fit(part, &cp, target, n, seed).unwrap();
}

fn small_partitions() -> Vec<Box<dyn Partition>> {
    let mut v: Vec<Box<dyn Partition>> = Vec::new();
    for m in [1, 2, 3, 4, 7, 16] {
        v.push(Box::new(CubeFacePartition::new(m).unwrap()));
    }
    for n in [1, 2, 3, 5, 8] {
        v.push(Box::new(Healpix::new(n).unwrap()));
    }
    for (a, b) in [(1, 1), (8, 4), (7, 5), (64, 33)] {
        v.push(Box::new(LatLongCells::new(a, b).unwrap()));
    }
    v
}

#[test]
fn every_partition_sums_to_one_under_every_target() {
    for part in small_partitions() {
        for target in all_targets() {
            let cp = part.cell_probabilities(&target).unwrap();
            assert_eq!(cp.p.len(), part.len());
            let what = format!("{} {target:?} ({})", part.name(), cp.method);
            // Closed forms to 1e-12; the quadratures must meet their own (smaller) bounds.
            assert_sums_to_one(&cp, 1e-12, &what);
        }
    }
}

#[test]
fn other_axes_are_an_error_naming_the_target() {
    let axis = [1.0, 0.0, 0.0];
    for part in small_partitions() {
        for target in [
            Target::UniformHemisphere { axis },
            Target::CosineHemisphere { axis },
            Target::Cap {
                axis,
                theta_max: 0.3,
            },
        ] {
            let e = part.cell_probabilities(&target).unwrap_err().to_string();
            assert!(e.contains(&target.name()) && e.contains("+z"), "{e}");
        }
    }
}

#[test]
fn samples_of_each_target_fit_the_exact_probabilities() {
    // Cells cut by the cap and hemisphere boundaries, on each partition kind.
    let parts: Vec<Box<dyn Partition>> = vec![
        Box::new(CubeFacePartition::new(5).unwrap()),
        Box::new(Healpix::new(4).unwrap()),
        Box::new(LatLongCells::new(12, 7).unwrap()),
    ];
    for part in &parts {
        for (i, target) in [
            Target::UniformHemisphere { axis: Z },
            Target::CosineHemisphere { axis: Z },
            cap(0.7),
            cap(2.2),
        ]
        .iter()
        .enumerate()
        {
            assert_counts_match(part.as_ref(), target, 200_000, 11 + i as u64);
        }
    }
}

#[test]
fn the_count_check_rejects_a_wrong_distribution() {
    // Draws from a cap of 0.75 against the probabilities of a cap of 0.7, and from the
    // uniform sphere against the hemisphere's.
    let part = CubeFacePartition::new(5).unwrap();
    let cp = part.cell_probabilities(&cap(0.7)).unwrap();
    assert!(counts_fit(&part, &cp, &cap(0.75), 200_000, 3).is_err());
    let h = Healpix::new(4).unwrap();
    let cp = h
        .cell_probabilities(&Target::UniformHemisphere { axis: Z })
        .unwrap();
    assert!(counts_fit(&h, &cp, &Target::UniformSphere, 10_000, 3).is_err());
}

#[test]
fn rotated_partitions_are_fixed_and_keep_uniform_probabilities() {
    let inner = CubeFacePartition::new(16).unwrap();
    let a = Rotated::new(inner, 42, 1);
    let b = Rotated::new(inner, 42, 1);
    let c = Rotated::new(inner, 42, 2);
    let d = Rotated::new(inner, 43, 1);
    assert_eq!(a.rotation(), b.rotation());
    assert!(a.rotation() != c.rotation() && a.rotation() != d.rotation());
    assert_eq!(a.name(), "cube-16@rot1");
    let mut rng = chunk_rng(5, 0, 0);
    for _ in 0..1000 {
        let w = random_unit(&mut rng);
        // Binning R^T w in the rotated partition is binning w in the inner one.
        // (R^T then R is the identity to ~1e-16; a sample that close to an edge has
        // probability ~1e-13 here.)
        let back = a.rotation().transpose().apply(w);
        assert_eq!(a.cell(back), inner.cell(w), "{w:?}");
    }
    let u = a.cell_probabilities(&Target::UniformSphere).unwrap();
    assert_eq!(
        u.p,
        inner.cell_probabilities(&Target::UniformSphere).unwrap().p
    );
    let e = a.cell_probabilities(&cap(0.5)).unwrap_err().to_string();
    assert!(e.contains("cap:0.5") && e.contains("cube-16@rot1"), "{e}");
    // A rotated partition bins a uniform sample by its exact probabilities too.
    let r = Rotated::new(Healpix::new(2).unwrap(), 9, 0);
    assert_counts_match(&r, &Target::UniformSphere, 100_000, 8);
}

#[test]
fn parse_builds_every_form() {
    for (spec, name, len) in [
        ("cube:64", "cube-64", 6 * 64 * 64),
        ("healpix:32", "healpix-32", 12 * 32 * 32),
        ("healpix:3", "healpix-3", 108),
        ("lat-long:64x32", "lat-long-64x32", 2048),
        ("cube:16@rot:1", "cube-16@rot1", 1536),
        ("lat-long:8x4@rot:0", "lat-long-8x4@rot0", 32),
    ] {
        let p = parse_partition(spec, 1).unwrap();
        assert_eq!((p.name().as_str(), p.len()), (name, len), "{spec}");
    }
    // The same spec and seed give the same rotation; another seed another one.
    let w = [0.3, -0.5, 0.81];
    let cells: Vec<usize> = (0..3)
        .map(|s| parse_partition("healpix:64@rot:2", s / 2).unwrap().cell(w))
        .collect();
    assert_eq!(cells[0], cells[1]);
    assert_ne!(cells[0], cells[2]);
}

#[test]
fn parse_errors_name_the_nearest_form() {
    for (spec, want) in [
        ("cbe:16", "did you mean 'cube:M'"),
        ("healpx:8", "did you mean 'healpix:NSIDE'"),
        ("latlong:8x4", "did you mean 'lat-long:NPHIxNTHETA'"),
        ("cube:0", "as in cube:64"),
        ("cube:x", "as in cube:64"),
        ("cube:", "as in cube:64"),
        ("healpix:-1", "as in healpix:32"),
        ("lat-long:64", "as in lat-long:64x32"),
        ("lat-long:64x", "as in lat-long:64x32"),
        ("cube:16@rot:x", "@rot:K"),
        ("cube:16@spin:1", "@rot:K"),
        ("cube:100000", "cell count"),
        ("healpix:100000", "cell count"),
        ("lat-long:100000x100000", "cell count"),
    ] {
        let e = parse_partition(spec, 0).err().unwrap().to_string();
        assert!(e.contains(want), "{spec}: {e}");
    }
}

/// Seconds to compute the probabilities of a few partitions:
/// `cargo test --release -- --ignored probability_timing --nocapture`.
#[test]
#[ignore]
fn probability_timing() {
    for spec in [
        "cube:64",
        "cube:512",
        "healpix:64",
        "healpix:256",
        "lat-long:1024x512",
    ] {
        let p = parse_partition(spec, 0).unwrap();
        for t in [
            Target::UniformSphere,
            Target::CosineHemisphere { axis: Z },
            cap(1e-4),
            cap(0.5),
            cap(2.0),
        ] {
            let s = std::time::Instant::now();
            let cp = p.cell_probabilities(&t).unwrap();
            println!(
                "{spec} {t:?}: {:.3} s, max_abs_error {:e}",
                s.elapsed().as_secs_f64(),
                cp.max_abs_error
            );
        }
    }
}

/// `count_into` goes through blocks, vector lanes and (for HEALPix) a certified fast path:
/// it must count exactly the cells `cell` gives one direction at a time, for every partition,
/// on axes, ties between components, cell edges and vectors of any length, with a length that
/// is not a multiple of the block; on the widest vector path the CPU has and, on an AVX-512
/// CPU, on the AVX2 path too.
#[test]
fn count_into_counts_exactly_the_cells_of_cell() {
    let mut rng = chunk_rng(11, 0, 0);
    let mut dirs: Vec<Vec3<f64>> = Vec::new();
    for k in 0..5000 {
        dirs.push(scale(
            random_unit(&mut rng),
            [1.0, 1e-300, 1e300, 3.7][k % 4],
        ));
    }
    let s = std::f64::consts::FRAC_1_SQRT_2;
    for special in [
        [1.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0],
        [s, s, 0.0],
        [-s, s, 0.0],
        [s, -s, 0.0],
        [0.0, s, s],
        [s, 0.0, -s],
        [1.0, 1.0, 1.0],
        [-1.0, -1.0, -1.0],
        [0.6, 0.0, 0.8],
        [0.0, -0.6, 0.8],
        [1e-17, 0.0, 1.0],
        [-1e-17, -1e-17, -1.0],
    ] {
        dirs.push(special);
    }
    for spec in [
        "cube:1",
        "cube:7",
        "cube:64",
        "healpix:1",
        "healpix:5",
        "healpix:64",
        "lat-long:128x64",
        "lat-long:3x2",
        // Tables capped at 2^16 buckets: several edges a bucket, so look-ups take the loop.
        "lat-long:4096x2048",
        "cube:16@rot:3",
        "healpix:8@rot:1",
    ] {
        let p = parse_partition(spec, 2007).unwrap();
        let mut one_at_a_time = vec![0u64; p.len()];
        for &d in &dirs {
            one_at_a_time[p.cell(d)] += 1;
        }
        // The widest vector path this CPU has, then (where that is AVX-512) the AVX2 path.
        for avx512 in [true, false] {
            let mut counted = vec![0u32; p.len()];
            if avx512 {
                p.count_into(&dirs, &mut counted);
            } else {
                crate::fastmath::without_avx512(|| p.count_into(&dirs, &mut counted));
            }
            let counted: Vec<u64> = counted.into_iter().map(u64::from).collect();
            assert_eq!(counted, one_at_a_time, "{spec}, AVX-512 allowed: {avx512}");
        }
    }
}
