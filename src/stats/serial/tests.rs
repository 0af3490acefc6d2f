use super::*;
use crate::rng::{chunk_rng, uniform_f64};

fn uniform_direction(rng: &mut crate::rng::HatRng) -> Vec3<f64> {
    let z = 2.0 * uniform_f64(rng) - 1.0;
    let phi = std::f64::consts::TAU * uniform_f64(rng);
    let r = (1.0 - z * z).max(0.0).sqrt();
    [r * phi.cos(), r * phi.sin(), z]
}

/// A stream pushed to both sums the moment tests read.
#[derive(Default)]
struct Stream {
    harmonics: SobolevAccumulator,
    serial: SerialMoments,
}

impl Stream {
    fn push(&mut self, omega: Vec3<f64>) {
        self.harmonics.push(omega);
        self.serial.push(omega);
    }

    fn finish(&self) -> Vec<TestOutcome> {
        self.serial.finish(&self.harmonics)
    }

    fn sums(&self) -> FeatureSums {
        self.serial.feature_sums(&self.harmonics)
    }

    fn merge(&mut self, other: &Stream) {
        self.harmonics.merge(&other.harmonics);
        self.serial.merge(&other.serial);
    }
}

fn p_values(m: &Stream) -> Vec<f64> {
    m.finish()
        .into_iter()
        .map(|t| match t {
            TestOutcome::Ran(s) => s.p_value.value,
            TestOutcome::Skipped(s) => panic!("{s}"),
        })
        .collect()
}

#[test]
fn pairs_skip_the_first_direction_and_merges_add() {
    let mut rng = chunk_rng(5, 0, 0);
    let dirs: Vec<_> = (0..10).map(|_| uniform_direction(&mut rng)).collect();
    let mut a = Stream::default();
    dirs[..4].iter().for_each(|&d| a.push(d));
    let mut b = Stream::default();
    dirs[4..].iter().for_each(|&d| b.push(d));
    assert_eq!((a.serial.pairs(), b.serial.pairs()), (3, 5));
    a.merge(&b);
    assert_eq!(a.serial.pairs(), 8);
    let mut whole = Stream::default();
    dirs.iter().for_each(|&d| whole.push(d));
    assert_eq!(
        whole.serial.pairs(),
        9,
        "the join of the two stretches is the lost pair"
    );
    // The derived sums are the direct ones up to rounding: the features, the pairs' first
    // and second members within each stretch, and the products.
    let f: Vec<[f64; DIM]> = dirs
        .iter()
        .map(|&d| *features(&sh::polynomials(d)))
        .collect();
    let pairs: Vec<(usize, usize)> = (0..9).filter(|&i| i != 3).map(|i| (i, i + 1)).collect();
    let got = a.sums();
    for k in 0..DIM {
        let close = |x: f64, y: f64| assert!((x - y).abs() < 1e-12, "{k}: {x} {y}");
        close(got.sum[k], f.iter().map(|v| v[k]).sum());
        close(got.sum_first[k], pairs.iter().map(|&(i, _)| f[i][k]).sum());
        close(got.sum_second[k], pairs.iter().map(|&(_, j)| f[j][k]).sum());
        for l in 0..DIM {
            close(got.square[k][l], f.iter().map(|v| v[k] * v[l]).sum());
        }
    }
}

#[test]
fn the_square_coefficients_reproduce_the_products_on_the_sphere() {
    let c = square_coefficients();
    let mut rng = chunk_rng(13, 0, 0);
    for _ in 0..1000 {
        let p = sh::polynomials(uniform_direction(&mut rng));
        for a in 0..DIM {
            for b in a..DIM {
                let (constant, ks) = &c[a][b];
                let v = constant + ks.iter().zip(&p).map(|(ck, pk)| ck * pk).sum::<f64>();
                assert!(
                    (v - p[a] * p[b]).abs() < 1e-13,
                    "{a} {b}: {v} {}",
                    p[a] * p[b]
                );
            }
        }
    }
    // Degree 1 times degree 1 has no odd part: x^2 = 1/3 + (combination of degree 2).
    let (constant, ks) = &c[2][2];
    assert!((constant - 1.0 / 3.0).abs() < 1e-15, "{constant}");
    for k in (0..3).chain(8..24) {
        assert!(ks[k].abs() < 1e-15, "{k}: {}", ks[k]);
    }
}

/// The derived products against Neumaier-compensated direct sums of 2^22 directions in one
/// stretch, as errors of `C0`'s entries (the sums over `n`): the derived error is the
/// coefficients' rounding (a few ulps) and the harmonic sums' (mean-zero terms), so a few ulps
/// of 1; the bound 1e-14 is fifty ulps, far below the statistical noise of `C0` at this `n`
/// (`1 / sqrt(n)`, about 5e-4). It must also beat one running sum of the products, which
/// rounds into a partial sum that grows with `n`.
#[test]
fn derived_products_are_as_accurate_as_compensated_direct_sums() {
    let n = 1 << 22;
    let mut rng = chunk_rng(14, 0, 0);
    let mut m = Stream::default();
    let mut reference = [[(0.0f64, 0.0f64); DIM]; DIM];
    let mut direct = [[0.0f64; DIM]; DIM];
    for _ in 0..n {
        let d = uniform_direction(&mut rng);
        m.push(d);
        let f = *features(&sh::polynomials(d));
        for a in 0..DIM {
            for b in a..DIM {
                // Neumaier's compensated sum.
                let (sum, comp) = &mut reference[a][b];
                let x = f[a] * f[b];
                direct[a][b] += x;
                let t = *sum + x;
                *comp += if sum.abs() >= x.abs() {
                    (*sum - t) + x
                } else {
                    (x - t) + *sum
                };
                *sum = t;
            }
        }
    }
    let got = m.sums();
    let worst = |square: &dyn Fn(usize, usize) -> f64| {
        (0..DIM)
            .flat_map(|a| (a..DIM).map(move |b| (a, b)))
            .map(|(a, b)| {
                let (sum, comp) = reference[a][b];
                (square(a, b) - (sum + comp)).abs() / n as f64
            })
            .fold(0.0, f64::max)
    };
    let (derived, summed) = (worst(&|a, b| got.square[a][b]), worst(&|a, b| direct[a][b]));
    // Measured: 1.7e-16 derived, 7.4e-14 summed directly in one running sum.
    assert!(
        derived < 1e-14 && derived < summed,
        "{derived:e} {summed:e}"
    );
}

#[test]
fn antithetic_pairs_are_rejected() {
    let mut rng = chunk_rng(6, 0, 0);
    let mut m = Stream::default();
    for _ in 0..2000 {
        let d = uniform_direction(&mut rng);
        m.push(d);
        m.push([-d[0], -d[1], -d[2]]);
    }
    // Successive dots alternate: -1 within a pair, a uniform dot (mean 0) across pairs.
    assert!((m.serial.successive_correlation(&m.sums()) + 0.5).abs() < 0.05);
    for p in p_values(&m) {
        assert!(p < 1e-12, "p = {p}");
    }
}

#[test]
fn independent_but_non_uniform_directions_are_not_rejected() {
    // The upper hemisphere only, independent draws: every one-at-a-time test rejects this
    // against the sphere; the serial tests must not, since nothing depends on the order.
    let mut p_min: f64 = 1.0;
    for r in 0..20 {
        let mut rng = chunk_rng(8, r, 0);
        let mut m = Stream::default();
        for _ in 0..5000 {
            let d = uniform_direction(&mut rng);
            m.push([d[0], d[1], d[2].abs()]);
        }
        p_min = p_values(&m).into_iter().fold(p_min, f64::min);
    }
    // 40 p-values, uniform under the null: the smallest is below 1e-4 with probability 0.4%.
    assert!(p_min > 1e-4, "{p_min}");
}

#[test]
fn the_pair_table_does_not_reject_independent_concentrated_directions() {
    // z = 1 - 2 u^4: independent, crowded at the north pole, so many pair cells expect
    // almost nothing; pooling must keep the test of independence at its level.
    use crate::stats::partitions::CubeFacePartition;
    use crate::stats::Partition;
    let cube = CubeFacePartition::new(4).unwrap();
    let k = cube.len();
    let mut p_min: f64 = 1.0;
    for r in 0..20 {
        let mut rng = chunk_rng(10, r, 0);
        let mut counts = vec![0u64; k * k];
        let mut draw = || {
            let z = 1.0 - 2.0 * uniform_f64(&mut rng).powi(4);
            let phi = std::f64::consts::TAU * uniform_f64(&mut rng);
            let s = (1.0 - z * z).max(0.0).sqrt();
            cube.cell([s * phi.cos(), s * phi.sin(), z])
        };
        for _ in 0..20_000 {
            let (a, b) = (draw(), draw());
            counts[a * k + b] += 1;
        }
        let TestOutcome::Ran(t) = independence_chi_square("t", &counts, k) else {
            panic!("ran")
        };
        p_min = p_min.min(t.p_value.value);
    }
    // 20 p-values, uniform under the null: the smallest is below 1e-4 with probability 0.2%.
    assert!(p_min > 1e-4, "{p_min}");
}

#[test]
fn the_statistic_has_its_chi_square_mean_for_independent_directions() {
    // Q has mean k^2 + O(1/n) for independent directions: over 400 streams of 4000, the
    // mean of Q_12 is 64 with standard error sqrt(2 * 64 / 400) = 0.57 (the statistic's
    // variance is near the chi-square one); 5 standard errors, plus 1% for the O(1/n) bias.
    let reps = 400;
    let (mut s1, mut s12) = (0.0, 0.0);
    for r in 0..reps {
        let mut rng = chunk_rng(7, r, 0);
        let mut m = Stream::default();
        for _ in 0..4000 {
            m.push(uniform_direction(&mut rng));
        }
        let sums = m.sums();
        s1 += m.serial.portmanteau(DIM_1, &sums).unwrap();
        s12 += m.serial.portmanteau(DIM, &sums).unwrap();
    }
    let (m1, m12) = (s1 / reps as f64, s12 / reps as f64);
    let tol = |k2: f64| 5.0 * (2.0 * k2 / reps as f64).sqrt() + 0.01 * k2;
    assert!((m1 - 9.0).abs() < tol(9.0), "{m1}");
    assert!((m12 - 64.0).abs() < tol(64.0), "{m12}");
}

#[test]
fn degenerate_and_short_streams_are_skipped_with_a_reason() {
    let mut m = Stream::default();
    m.push([0.0, 0.0, 1.0]);
    m.push([1.0, 0.0, 0.0]);
    for t in m.finish() {
        let TestOutcome::Skipped(s) = t else {
            panic!("skipped")
        };
        assert!(s.reason.contains("1 successive pairs"), "{}", s.reason);
    }
    let mut m = Stream::default();
    for _ in 0..2000 {
        m.push([0.0, 0.0, 1.0]);
    }
    for t in m.finish() {
        let TestOutcome::Skipped(s) = t else {
            panic!("skipped")
        };
        assert!(s.reason.contains("degenerate"), "{}", s.reason);
    }
}

#[test]
fn a_stuck_polar_angle_is_degenerate_not_dependent() {
    // iid directions on the circle z = 0.3: the feature z is constant, its variance is
    // cancellation noise; the moment tests must say "degenerate", not reject.
    let mut rng = chunk_rng(12, 0, 0);
    let mut m = Stream::default();
    let r = (1.0f64 - 0.09).sqrt();
    for _ in 0..5000 {
        let phi = std::f64::consts::TAU * uniform_f64(&mut rng);
        m.push([r * phi.cos(), r * phi.sin(), 0.3]);
    }
    for t in m.finish() {
        assert!(matches!(t, TestOutcome::Skipped(_)), "{t:?}");
    }
    let mut bad = Stream::default();
    for _ in 0..300 {
        bad.push([f64::NAN, 0.0, 1.0]);
    }
    for t in bad.finish() {
        let TestOutcome::Skipped(s) = t else {
            panic!("skipped")
        };
        assert!(s.reason.contains("non-finite"), "{}", s.reason);
    }
}

#[test]
fn cholesky_solves_match_a_direct_computation() {
    // C0 = diag(4, 9): Q / n_p = sum_ab C1_ab^2 / (C0_aa C0_bb).
    let l = cholesky(&[vec![4.0, 0.0], vec![0.0, 9.0]], &[4.0, 9.0]).unwrap();
    assert_eq!(forward_substitute(&l, &[2.0, 3.0]), vec![1.0, 1.0]);
    assert!(cholesky(&[vec![1.0, 1.0], vec![1.0, 1.0]], &[1.0, 1.0]).is_none());
    // A variance that is rounding noise against a raw second moment of 0.09 is singular.
    assert!(cholesky(&[vec![1.0, 0.0], vec![0.0, 1e-17]], &[1.0, 0.09]).is_none());
}

#[test]
fn independence_chi_square_ignores_the_margins_and_sees_dependence() {
    let k = 3;
    // Independent, very unequal margins: rows (1, 2, 7) x columns (5, 3, 2), times 1000.
    let (r, c) = ([1u64, 2, 7], [5u64, 3, 2]);
    let counts: Vec<u64> = (0..9).map(|i| r[i / 3] * c[i % 3] * 100).collect();
    let TestOutcome::Ran(s) = independence_chi_square("t", &counts, k) else {
        panic!()
    };
    assert!(s.statistic.abs() < 1e-9 && s.dof == Some(4.0), "{s:?}");
    // All mass on the diagonal: as dependent as it gets.
    let diag: Vec<u64> = (0..9).map(|i| if i % 4 == 0 { 500 } else { 0 }).collect();
    let TestOutcome::Ran(s) = independence_chi_square("t", &diag, k) else {
        panic!()
    };
    assert!(s.p_value.below(1e-100), "{s:?}");
    // Not a k x k table: skipped, not a panic.
    assert!(matches!(
        independence_chi_square("t", &counts[..8], k),
        TestOutcome::Skipped(_)
    ));
    // One row only: nothing to test.
    let one: Vec<u64> = (0..9).map(|i| if i < 3 { 10 } else { 0 }).collect();
    assert!(matches!(
        independence_chi_square("t", &one, k),
        TestOutcome::Skipped(_)
    ));
}

#[test]
fn the_pair_partition_grows_with_n() {
    assert_eq!(default_pair_cube(1000), 1);
    assert_eq!(default_pair_cube(100_000), 2);
    assert_eq!(default_pair_cube(10_000_000), 4);
}

/// The block form keeps every sum in stream order: the same bits as one direction at a time,
/// across block boundaries (the pair that straddles two blocks included), in each of its
/// forms: the two passes (compiled for the baseline and for the widest vectors) and, where
/// the CPU has AVX-512, the one pass.
#[test]
fn push_block_is_push_one_at_a_time_bit_for_bit() {
    let mut rng = chunk_rng(5, 0, 0);
    let dirs: Vec<Vec3<f64>> = (0..1000).map(|_| uniform_direction(&mut rng)).collect();
    let polys: Vec<[f64; sh::COUNT]> = dirs.iter().map(|&d| sh::polynomials(d)).collect();
    let mut one = SerialMoments::new();
    for p in &polys {
        one.push_polynomials(p);
    }
    let bits = |m: &SerialMoments| {
        format!(
            "{:?}",
            (
                m.n,
                m.pairs,
                [m.first, m.previous].map(|f| f.map(|p| p.map(f64::to_bits))),
                [m.merged_firsts, m.merged_lasts].map(|v| v.map(f64::to_bits)),
                m.cross.map(|r| r.map(f64::to_bits))
            )
        )
    };
    let want = bits(&one);
    for block_len in [1, 2, 7, 333, 1000] {
        let mut forms = [
            ("dispatched", SerialMoments::new()),
            ("two passes", SerialMoments::new()),
            ("two passes, widest vectors", SerialMoments::new()),
            ("two passes, AVX-512 set aside", SerialMoments::new()),
            ("one pass", SerialMoments::new()),
        ];
        let mut one_pass_ran = true;
        for block in polys.chunks(block_len).chain([&[][..]]) {
            forms[0].1.push_block(block);
            forms[1].1.push_block_in_passes(block);
            let widest = &mut forms[2].1;
            crate::fastmath::with_widest_vectors(|| widest.push_block_in_passes(block));
            let avx2 = &mut forms[3].1;
            crate::fastmath::without_avx512(|| {
                crate::fastmath::with_widest_vectors(|| avx2.push_block(block))
            });
            one_pass_ran &= forms[4].1.push_block_in_one_pass(block);
        }
        let checked = if one_pass_ran { 5 } else { 4 };
        for (form, m) in &forms[..checked] {
            assert_eq!(bits(m), want, "{form}, blocks of {block_len}");
        }
    }
}

#[test]
fn harmonic_sums_of_other_directions_are_refused() {
    let mut rng = chunk_rng(15, 0, 0);
    let mut m = Stream::default();
    for _ in 0..1000 {
        m.push(uniform_direction(&mut rng));
    }
    m.harmonics.push([0.0, 0.0, 1.0]);
    for t in m.finish() {
        let TestOutcome::Skipped(s) = t else {
            panic!("skipped")
        };
        assert!(s.reason.contains("1001 directions"), "{}", s.reason);
    }
}
