//! Calibration and power of the goodness-of-fit tests in `hatbox::stats`.
//!
//! Calibration: under the null (directions from three normalised Gaussians, which share no
//! code with any map, or U(0, 1) values), the p-values of `REPEATS` independent runs must
//! (a) pass a KS test against U(0, 1) at level 1e-3, and (b) fall below 0.01 a number of
//! times inside the central 99.9% interval of Binomial(REPEATS, 0.01). Both thresholds come
//! from the known null distribution of the check itself, not from a seed. Every run has a
//! fixed seed, so the outcome is deterministic.
//!
//! Power: each test rejects an obviously non-uniform input at p < 1e-6.

use hatbox::geometry::{normalize, Vec3};
use hatbox::rng::{chunk_rng, uniform_f64, HatRng};
use hatbox::stats::anderson_darling::anderson_darling_uniform;
use hatbox::stats::chi_square::{g_test, pearson_chi_square, DEFAULT_MIN_EXPECTED};
use hatbox::stats::kolmogorov_smirnov::ks_uniform;
use hatbox::stats::partitions::CubeFacePartition;
use hatbox::stats::serial::{self, independence_chi_square, SerialMoments};
use hatbox::stats::sobolev::{SobolevAccumulator, MIN_SAMPLES, NAMES};
use hatbox::stats::Partition;
use hatbox::stats::TestOutcome;
use rand::Rng;
use rand_distr::StandardNormal;
use rayon::prelude::*;
use std::f64::consts::PI;

mod calibration_support;
use calibration_support::binomial_interval;

const REPEATS: u64 = 1000;

fn gaussian_direction(rng: &mut HatRng) -> Vec3<f64> {
    normalize([
        rng.sample(StandardNormal),
        rng.sample(StandardNormal),
        rng.sample(StandardNormal),
    ])
}

/// Asserts that `p_values` look like an iid U(0, 1) sample (see the module documentation).
fn assert_calibrated(what: &str, p_values: &[f64]) {
    assert_eq!(p_values.len() as u64, REPEATS, "{what}");
    calibration_support::assert_uniform_p_values(what, p_values, 1e-3);
}

fn p_of(o: TestOutcome) -> f64 {
    match o {
        TestOutcome::Ran(t) => t.p_value.value,
        TestOutcome::Skipped(s) => panic!("{s}"),
    }
}

/// A lat-long partition with `bands` bands of equal polar angle and `sectors` sectors, and
/// its exact cell probabilities `(cos theta_i - cos theta_{i+1}) / (2 sectors)`: small cells
/// at the poles, so the pooling is exercised.
struct LatLongCells {
    bands: usize,
    sectors: usize,
}

impl LatLongCells {
    fn cell(&self, o: Vec3<f64>) -> usize {
        let theta = o[2].clamp(-1.0, 1.0).acos();
        let band = ((theta / PI * self.bands as f64) as usize).min(self.bands - 1);
        let phi = o[1].atan2(o[0]) + PI;
        let sector = ((phi / (2.0 * PI) * self.sectors as f64) as usize).min(self.sectors - 1);
        band * self.sectors + sector
    }

    fn probabilities(&self) -> Vec<f64> {
        let mut p = Vec::new();
        for b in 0..self.bands {
            let t0 = PI * b as f64 / self.bands as f64;
            let t1 = PI * (b + 1) as f64 / self.bands as f64;
            // cos t0 - cos t1 = 2 sin((t0 + t1)/2) sin((t1 - t0)/2), without cancellation
            let band = (0.5 * (t0 + t1)).sin() * (0.5 * (t1 - t0)).sin();
            p.extend(std::iter::repeat_n(
                band / self.sectors as f64,
                self.sectors,
            ));
        }
        p
    }
}

fn chi_square_calibration(n: usize, seed: u64) {
    let cells = LatLongCells {
        bands: 16,
        sectors: 16,
    };
    let probs = cells.probabilities();
    assert!((probs.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    let (mut pearson, mut g) = (Vec::new(), Vec::new());
    for r in 0..REPEATS {
        let mut rng = chunk_rng(seed, n as u64, r);
        let mut counts = vec![0u64; probs.len()];
        for _ in 0..n {
            counts[cells.cell(gaussian_direction(&mut rng))] += 1;
        }
        pearson.push(p_of(
            pearson_chi_square(&counts, &probs, DEFAULT_MIN_EXPECTED).unwrap(),
        ));
        g.push(p_of(g_test(&counts, &probs, DEFAULT_MIN_EXPECTED).unwrap()));
    }
    assert_calibrated(&format!("pearson n={n}"), &pearson);
    assert_calibrated(&format!("g-test n={n}"), &g);
}

#[test]
fn chi_square_and_g_are_calibrated_with_light_pooling() {
    // n = 3000: polar cells expect 1.8, mid cells 18; a few groups pooled near the poles.
    chi_square_calibration(3000, 1);
}

#[test]
fn chi_square_and_g_are_calibrated_with_heavy_pooling() {
    // n = 400 in 256 cells: most cells expect under 5, about 75 groups remain.
    chi_square_calibration(400, 2);
}

fn sobolev_calibration(n: u64, seed: u64) {
    let mut p: Vec<Vec<f64>> = vec![Vec::new(); 5];
    for r in 0..REPEATS {
        let mut rng = chunk_rng(seed, n, r);
        let mut acc = SobolevAccumulator::new();
        for _ in 0..n {
            acc.push(gaussian_direction(&mut rng));
        }
        for (k, o) in acc.finish().into_iter().enumerate() {
            p[k].push(p_of(o));
        }
    }
    for (k, name) in NAMES.iter().enumerate() {
        assert_calibrated(&format!("{name} n={n}"), &p[k]);
    }
}

#[test]
fn sobolev_tests_are_calibrated() {
    sobolev_calibration(1000, 3);
}

#[test]
fn sobolev_tests_are_calibrated_at_their_minimum_sample_count() {
    sobolev_calibration(MIN_SAMPLES, 4);
}

fn serial_calibration(pairs: u64, seed: u64) {
    let mut p: Vec<Vec<f64>> = vec![Vec::new(); 2];
    for r in 0..REPEATS {
        let mut rng = chunk_rng(seed, pairs, r);
        let (mut acc, mut harmonics) = (SerialMoments::new(), SobolevAccumulator::new());
        for _ in 0..=pairs {
            let d = gaussian_direction(&mut rng);
            acc.push(d);
            harmonics.push(d);
        }
        assert_eq!(acc.pairs(), pairs);
        for (k, o) in acc.finish(&harmonics).into_iter().enumerate() {
            p[k].push(p_of(o));
        }
    }
    for (k, name) in serial::NAMES.iter().enumerate() {
        assert_calibrated(&format!("{name} pairs={pairs}"), &p[k]);
    }
}

#[test]
fn serial_moment_tests_are_calibrated() {
    serial_calibration(20_000, 5);
}

#[test]
fn serial_moment_tests_are_calibrated_at_their_minimum_pair_count() {
    serial_calibration(serial::MIN_PAIRS, 6);
}

/// The pair chi-square of independence on `cube:m` x `cube:m`, with `n` directions (the
/// smallest count at which the family's sizing picks this `m`).
fn pair_independence_calibration(m: usize, n: u64, seed: u64) {
    let cube = CubeFacePartition::new(m).unwrap();
    let k = cube.len();
    let p: Vec<f64> = (0..REPEATS)
        .into_par_iter()
        .map(|r| {
            let mut rng = chunk_rng(seed, n, r);
            let mut counts = vec![0u64; k * k];
            for _ in 0..n / 2 {
                let a = cube.cell(gaussian_direction(&mut rng));
                let b = cube.cell(gaussian_direction(&mut rng));
                counts[a * k + b] += 1;
            }
            p_of(independence_chi_square("pairs", &counts, k))
        })
        .collect();
    assert_calibrated(&format!("serial-cube-{m}-chi2 n={n}"), &p);
}

#[test]
fn pair_independence_chi_square_is_calibrated_where_the_family_starts_using_it() {
    // The family uses cube:1 from the smallest n, cube:2 from 46080 directions.
    pair_independence_calibration(1, 2 * serial::MIN_PAIRS, 7);
    pair_independence_calibration(2, 46_080, 8);
}

#[test]
fn pair_independence_chi_square_is_calibrated_at_cube_4() {
    // 1000 runs of 737280 directions (7.4e8), about 12 s on 2 cores.
    pair_independence_calibration(4, 737_280, 9);
}

fn marginal_calibration(n: usize, seed: u64) {
    // The z marginal of uniform directions, (z + 1) / 2, is U(0, 1) (Archimedes).
    let (mut ks, mut ad) = (Vec::new(), Vec::new());
    for r in 0..REPEATS {
        let mut rng = chunk_rng(seed, n as u64, r);
        let mut w: Vec<f64> = (0..n)
            .map(|_| 0.5 * (gaussian_direction(&mut rng)[2] + 1.0))
            .collect();
        let mut w2 = w.clone();
        ks.push(p_of(ks_uniform(&mut w)));
        ad.push(p_of(anderson_darling_uniform(&mut w2)));
    }
    assert_calibrated(&format!("ks n={n}"), &ks);
    assert_calibrated(&format!("ad n={n}"), &ad);
}

#[test]
fn ks_and_ad_are_calibrated_small_n() {
    // n = 10: the exact KS law; AD with the largest finite-n correction it accepts.
    marginal_calibration(10, 5);
}

#[test]
fn ks_and_ad_are_calibrated_medium_n() {
    // n = 100: exact KS; n = 500: Pelz-Good and the exact one-sided tail.
    marginal_calibration(100, 6);
    marginal_calibration(500, 7);
}

#[test]
fn ks_and_ad_are_calibrated_on_raw_uniforms() {
    let n = 2000;
    let (mut ks, mut ad) = (Vec::new(), Vec::new());
    for r in 0..REPEATS {
        let mut rng = chunk_rng(8, 0, r);
        let mut u: Vec<f64> = (0..n).map(|_| uniform_f64(&mut rng)).collect();
        let mut u2 = u.clone();
        ks.push(p_of(ks_uniform(&mut u)));
        ad.push(p_of(anderson_darling_uniform(&mut u2)));
    }
    assert_calibrated("ks raw n=2000", &ks);
    assert_calibrated("ad raw n=2000", &ad);
}

#[test]
fn the_calibration_check_itself_rejects_miscalibrated_p_values() {
    // p-values that are uniform on [0, 0.9] (a test that rejects too often) must fail.
    let mut rng = chunk_rng(9, 0, 0);
    let bad: Vec<f64> = (0..REPEATS).map(|_| 0.9 * uniform_f64(&mut rng)).collect();
    let result = std::panic::catch_unwind(|| assert_calibrated("bad", &bad));
    assert!(result.is_err());
    // The 99.9% interval of Binomial(1000, 0.01), from the exact pmf (mpmath): [2, 22]
    // (P(X <= 1) = 4.79e-4, P(X > 22) = 2.72e-4).
    assert_eq!(binomial_interval(1000, 0.01, 0.999), (2, 22));
}

#[test]
fn every_test_rejects_an_obviously_non_uniform_sample() {
    let mut rng = chunk_rng(10, 0, 0);
    // The naive lat-long map, theta = pi v: density 1 / (2 pi^2 sin theta) (CLAIMS.md C4).
    let naive: Vec<Vec3<f64>> = (0..20_000)
        .map(|_| {
            let (u, v) = (uniform_f64(&mut rng), uniform_f64(&mut rng));
            let (theta, phi) = (PI * v, 2.0 * PI * u);
            [
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            ]
        })
        .collect();
    let cells = LatLongCells {
        bands: 16,
        sectors: 16,
    };
    let probs = cells.probabilities();
    let mut counts = vec![0u64; probs.len()];
    naive.iter().for_each(|&o| counts[cells.cell(o)] += 1);
    assert!(p_of(pearson_chi_square(&counts, &probs, 5.0).unwrap()) < 1e-6);
    assert!(p_of(g_test(&counts, &probs, 5.0).unwrap()) < 1e-6);
    // Its density is a degree-2 (and 4) shape: Bingham and the sum see it.
    let mut acc = SobolevAccumulator::new();
    naive.iter().for_each(|&o| acc.push(o));
    let s = acc.finish();
    assert!(p_of(s[1].clone()) < 1e-6, "sobolev-2");
    assert!(p_of(s[4].clone()) < 1e-6, "sobolev-1..4");
    // Hemisphere only (z = |z|): Rayleigh sees the mean direction.
    let mut acc = SobolevAccumulator::new();
    for _ in 0..2000 {
        let o = gaussian_direction(&mut rng);
        acc.push([o[0], o[1], o[2].abs()]);
    }
    assert!(p_of(acc.finish()[0].clone()) < 1e-6, "sobolev-1");
    // Marginals: the naive map's z is not uniform.
    let mut w: Vec<f64> = naive.iter().map(|o| 0.5 * (o[2] + 1.0)).collect();
    let mut w2 = w.clone();
    assert!(p_of(ks_uniform(&mut w)) < 1e-6);
    assert!(p_of(anderson_darling_uniform(&mut w2)) < 1e-6);
}
