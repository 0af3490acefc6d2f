use super::*;
use statrs::distribution::{ChiSquared, ContinuousCDF};

#[test]
fn pixel_centres_from_the_paper_are_in_their_own_cells() {
    for n in [1, 2, 3, 4, 5, 8, 16, 33] {
        let h = Healpix::new(n).unwrap();
        let mut rng = chunk_rng(n as u64, 0, 0);
        for p in 0..h.len() {
            let c = h.pixel_center(p);
            assert!((norm(c) - 1.0).abs() < 1e-15);
            assert_eq!(h.cell(c), p, "nside {n}, pixel {p}, centre {c:?}");
            // A nudge of 1% of the pixel size stays inside, and so does any length.
            let d = random_unit(&mut rng);
            let nudged = crate::geometry::add(c, scale(d, 0.01 / n as f64));
            assert_eq!(h.cell(scale(nudged, 1e-200)), p, "nside {n}, pixel {p}");
        }
    }
}

#[test]
fn the_sweep_finds_every_cell_equal_area() {
    // The probabilities of the cells `cell` returns, integrated over their true shapes: the
    // uniform density must give exactly 1 / (12 N^2) each (equal area, Gorski et al. 2005).
    for n in [1, 2, 3, 4, 7, 8, 16] {
        let h = Healpix::new(n).unwrap();
        let (p, err) = h.uniform_by_sweep();
        let q = 1.0 / h.len() as f64;
        for (i, (&pi, &e)) in p.iter().zip(&err).enumerate() {
            assert!(e < 1e-13 * q * n as f64, "nside {n}: bound {e}");
            assert!(
                (pi - q).abs() <= e,
                "nside {n}, cell {i}: {pi} vs {q} (bound {e})"
            );
        }
    }
}

#[test]
fn counts_of_a_uniform_sample_fit_equal_areas() {
    // Pearson's statistic over 768 equal cells with 10^6 draws: chi-square with 767 degrees
    // of freedom under the null; the check fails below a p-value of 1e-6.
    let h = Healpix::new(8).unwrap();
    let n = 1_000_000;
    let stat = |squash: f64| {
        let mut rng = chunk_rng(21, 0, 0);
        let mut counts = vec![0u64; h.len()];
        for _ in 0..n {
            let w = random_unit(&mut rng);
            counts[h.cell([w[0], w[1], w[2] * squash])] += 1;
        }
        let e = n as f64 / h.len() as f64;
        let x2: f64 = counts.iter().map(|&c| (c as f64 - e).powi(2) / e).sum();
        ChiSquared::new((h.len() - 1) as f64).unwrap().sf(x2)
    };
    let p = stat(1.0);
    assert!(p > 1e-6, "uniform sample rejected: p = {p}");
    // The same check sees a 2% squash towards the equator.
    let p = stat(0.98);
    assert!(p < 1e-6, "squashed sample accepted: p = {p}");
}

#[test]
fn hemisphere_probabilities_have_their_closed_form() {
    for n in [1, 2, 3, 8] {
        let h = Healpix::new(n).unwrap();
        let cp = h
            .cell_probabilities(&Target::UniformHemisphere { axis: Z })
            .unwrap();
        let q = 1.0 / (12 * n * n) as f64;
        // Rings 1..2N-1 are north of the equator, ring 2N straddles it symmetrically.
        let north = 2 * n * (3 * n - 1);
        for (i, &p) in cp.p.iter().enumerate() {
            let want = if i < north {
                2.0 * q
            } else if i < north + 4 * n {
                q
            } else {
                0.0
            };
            assert!(
                (p - want).abs() <= cp.max_abs_error,
                "nside {n} cell {i}: {p}"
            );
        }
    }
}

#[test]
fn tiny_caps_fall_in_the_four_polar_cells() {
    for theta in [1e-4, 1e-8] {
        let h = Healpix::new(16).unwrap();
        let cp = h.cell_probabilities(&cap(theta)).unwrap();
        for i in 0..4 {
            assert!((cp.p[i] - 0.25).abs() < 1e-14, "{theta}: {}", cp.p[i]);
        }
        assert!(cp.p[4..].iter().all(|&p| p == 0.0));
    }
    // The whole sphere as a cap is the uniform target.
    let h = Healpix::new(4).unwrap();
    let cp = h.cell_probabilities(&cap(PI)).unwrap();
    assert!(cp.p.iter().all(|&p| (p - 1.0 / 192.0).abs() < 1e-15));
}

#[test]
fn azimuthal_symmetry_of_axis_symmetric_targets() {
    // A quarter turn about z permutes the cells of every ring: ring cells 4i apart (caps) or
    // N apart (equatorial) have equal probability.
    let n = 6;
    let h = Healpix::new(n).unwrap();
    for target in [Target::CosineHemisphere { axis: Z }, cap(0.8), cap(2.6)] {
        let cp = h.cell_probabilities(&target).unwrap();
        for p in 0..h.len() {
            let c = h.pixel_center(p);
            let turned = h.cell([-c[1], c[0], c[2]]);
            assert!(
                (cp.p[p] - cp.p[turned]).abs() < 1e-15,
                "{target:?}: {p} vs {turned}"
            );
        }
    }
}

#[test]
fn poles_zero_and_wrap_land_in_valid_cells() {
    let h = Healpix::new(4).unwrap();
    let n = h.len();
    assert_eq!(h.cell([0.0, 0.0, 1.0]), 0);
    assert_eq!(h.cell([0.0, 0.0, 7.0]), 0);
    assert_eq!(h.cell([0.0, 0.0, -1.0]), n - 4);
    assert_eq!(h.cell([-0.0, -0.0, -1.0]), n - 2); // atan2(-0, -0) = -pi, tt = 2
    assert_eq!(h.cell([1e-300, 0.0, 1.0]), 0);
    // Just below phi = 0 wraps to the last cell of its ring, or to phi = 0 exactly.
    let w = [1.0, -1e-300, 0.1];
    assert!(h.cell(w) < n);
    for w in [
        [0.0, 0.0, 0.0],
        [f64::NAN, 1.0, 0.0],
        [f64::INFINITY, 0.0, 0.0],
        [1e308, 1e308, -1e308],
        [5e-324, 5e-324, 0.0],
        [1.0, 0.0, 2.0 / 5.0f64.sqrt()], // |z| = 2/3, up to round-off
    ] {
        assert!(h.cell(w) < n, "{w:?}");
    }
}

/// A unit direction at height `z` and azimuth `tt` quarter turns.
fn at(z: f64, tt: f64) -> Vec3<f64> {
    let phi = tt * std::f64::consts::FRAC_PI_2;
    let s = (1.0 - z * z).max(0.0).sqrt();
    [s * phi.cos(), s * phi.sin(), z]
}

#[test]
fn the_fast_azimuth_gives_the_exact_cell_everywhere_and_on_the_boundaries() {
    // Random directions, and directions placed on every kind of boundary line and within
    // 1e-13 .. 1e-9 quarter turns of it, where the polynomial azimuth is within its error
    // bound of the boundary and the look-up must fall back to atan2.
    let offsets = [0.0, 1e-13, -1e-13, 3e-11, -3e-11, 1e-9, -1e-9];
    for n in [1usize, 2, 5, 64, 1000, 2048] {
        let h = Healpix::new(n).unwrap();
        let nf = n as f64;
        let mut rng = chunk_rng(0x4ea1 + n as u64, 0, 0);
        for i in 0..200_000 {
            let d = random_unit(&mut rng);
            assert_eq!(h.cell(d), h.cell_by_exact_azimuth(d), "nside {n}, {d:?}");
            // Lengths far from 1: unscaled up to a squared length of 1e200, scaled beyond.
            let s = [0.3, 7.0, 1e-90, 1e90, 1e-120, 1e120][i % 6];
            let d = d.map(|c| c * s);
            assert_eq!(h.cell(d), h.cell_by_exact_azimuth(d), "nside {n}, {d:?}");
        }
        for _ in 0..20_000 {
            let u = uniform_f64(&mut rng);
            let k = (uniform_f64(&mut rng) * 4.0 * nf).floor();
            for e in offsets {
                // Equatorial lines N (1/2 + tt -+ 3z/4) = k.
                let z = (u * 2.0 - 1.0) * (2.0 / 3.0);
                let mut dirs = vec![
                    at(z, k / nf - 0.5 + 0.75 * z + e),
                    at(z, k / nf - 0.5 - 0.75 * z + e),
                    // Meridians tt = integer, and the cap lines tp T = k.
                    at(0.9 * u + 0.1 * (u - 0.5), (k / nf).floor() + e),
                ];
                let zc = 2.0 / 3.0 + u / 3.0;
                let t = nf * (3.0 * (1.0 - zc)).sqrt();
                let q = (k / nf).floor();
                let j = (u * t).floor().max(1.0);
                dirs.push(at(zc, q + j / t + e));
                dirs.push(at(-zc, q + 1.0 - j / t + e));
                for d in dirs {
                    let (fast, exact) = (h.cell(d), h.cell_by_exact_azimuth(d));
                    assert_eq!(fast, exact, "nside {n}, {d:?}");
                }
            }
        }
    }
}
