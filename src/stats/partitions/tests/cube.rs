use super::*;
use crate::geometry::normalize;
use crate::stats::quadrature::integrate;

/// The cell by the reference formulas: face by argmax, `s = sc / |ma|`, column
/// `floor((s + 1) M / 2)`.
fn brute_force_cell(p: &CubeFacePartition, w: Vec3<f64>) -> usize {
    let (face, s, t) = CubeFacePartition::face_coordinates(w);
    let m = p.m();
    let col = |x: f64| (((x + 1.0) / 2.0 * m as f64).floor() as usize).min(m - 1);
    face * m * m + col(t) * m + col(s)
}

#[test]
fn cell_agrees_with_brute_force_and_lies_in_its_bounds() {
    let mut rng = chunk_rng(1, 0, 0);
    for m in [1, 2, 3, 16, 64, 1000] {
        let p = CubeFacePartition::new(m).unwrap();
        for k in 0..40_000 {
            let u = random_unit(&mut rng);
            // Vectors of any length are accepted.
            let w = scale(u, [1.0, 1e-300, 1e300, 3.7][k % 4]);
            let c = p.cell(w);
            assert_eq!(c, brute_force_cell(&p, w), "m = {m}, {w:?}");
            let (face, s, t) = CubeFacePartition::face_coordinates(w);
            let (f2, sb, tb) = p.cell_bounds(c);
            assert_eq!(face, f2);
            assert!(sb[0] <= s + 1e-12 && s <= sb[1] + 1e-12, "{s} {sb:?}");
            assert!(tb[0] <= t + 1e-12 && t <= tb[1] + 1e-12, "{t} {tb:?}");
            // The face point rebuilt from (face, s, t) is the direction.
            let back = normalize(CubeFacePartition::direction(face, s, t));
            assert!(norm(crate::geometry::sub(back, u)) < 1e-14);
        }
    }
}

#[test]
fn edge_cases_land_in_fixed_valid_cells() {
    let p = CubeFacePartition::new(4).unwrap();
    let n = p.len();
    let center = |face: usize| face * 16 + 2 * 4 + 2;
    // Poles and axes: the face centre (s = t = 0 is the lower edge of column 2).
    assert_eq!(p.cell([0.0, 0.0, 1.0]), center(4));
    assert_eq!(p.cell([0.0, 0.0, -1.0]), center(5));
    assert_eq!(p.cell([1.0, 0.0, 0.0]), center(0));
    assert_eq!(p.cell([0.0, -1.0, 0.0]), center(3));
    // -0 components do not change the face when another one is larger.
    assert_eq!(p.cell([-0.0, -0.0, 1.0]), p.cell([0.0, 0.0, 1.0]));
    // Ties go to x before y before z.
    assert_eq!(p.cell([1.0, 1.0, 0.0]) / 16, 0);
    assert_eq!(p.cell([-1.0, 1.0, 1.0]) / 16, 1);
    assert_eq!(p.cell([0.0, -2.0, 2.0]) / 16, 3);
    assert_eq!(p.cell([1.0, 1.0, 1.0]) / 16, 0);
    // Every input gives a valid index, even the ones the contract excludes.
    for w in [
        [0.0, 0.0, 0.0],
        [-0.0, -0.0, -0.0],
        [5e-324, 0.0, 0.0],
        [1e308, -1e308, 1e308],
        [f64::NAN, 0.0, 1.0],
        [f64::INFINITY, 1.0, 0.0],
        [1.0, 1.0 - 1e-16, -1.0],
    ] {
        assert!(p.cell(w) < n, "{w:?}");
    }
}

/// `int int pdf(omega) d omega` over a cell by nested adaptive Gauss-Kronrod in the face
/// coordinates, with the target's own pdf and only the support boundary's crossings of the
/// inner line as breakpoints: a reference that shares nothing with the closed forms.
fn reference(face: usize, s: [f64; 2], t: [f64; 2], target: &Target) -> f64 {
    let cos_max = match *target {
        Target::UniformSphere => None,
        Target::UniformHemisphere { .. } | Target::CosineHemisphere { .. } => Some(0.0),
        Target::Cap { theta_max, .. } => Some(theta_max.cos()),
        Target::Lobe { .. } | Target::Density { .. } => Some(1.0 - target.support_versine()),
    };
    // Tolerances relative to the largest density (at +z) and the cell's size, as the
    // round-off floor of the error estimates is.
    let scale_pdf = target.pdf(Z);
    // On faces 0 and 1, z is -s or s: integrate over s inside, so the inner line crosses the
    // support boundary at points known in closed form.
    let s_inside = face < 2;
    let (outer, inner) = if s_inside { (t, s) } else { (s, t) };
    let f = |o: f64| {
        let mut pts = vec![inner[0], inner[1]];
        if let Some(c) = cos_max {
            let roots = if face >= 4 {
                // z = +-1: 1 = c^2 (1 + o^2 + x^2)
                vec![(1.0 / (c * c) - 1.0 - o * o).sqrt()]
            } else {
                // z = +-x: x^2 (1 - c^2) = c^2 (1 + o^2)
                vec![c.abs() * ((1.0 + o * o) / (1.0 - c * c)).sqrt()]
            };
            for r in roots {
                if r.is_finite() {
                    pts.extend([r, -r]);
                }
            }
        }
        pts.retain(|x| *x >= inner[0] && *x <= inner[1]);
        pts.sort_by(f64::total_cmp);
        let g = |x: f64| {
            let (ss, tt) = if s_inside { (x, o) } else { (o, x) };
            let v = CubeFacePartition::direction(face, ss, tt);
            let r2 = 1.0 + ss * ss + tt * tt;
            target.pdf(normalize(v)) / (r2 * r2.sqrt())
        };
        integrate(g, &pts, 1e-13 * scale_pdf * (inner[1] - inner[0]), 2000).value
    };
    // Outer breakpoints: where the inner crossing meets the inner edges or vanishes.
    let mut pts = vec![outer[0], 0.0, outer[1]];
    if let Some(c) = cos_max {
        for x in [inner[0], inner[1], 0.0] {
            let o2 = if face >= 4 {
                1.0 / (c * c) - 1.0 - x * x
            } else {
                x * x * (1.0 - c * c) / (c * c) - 1.0
            };
            if o2.is_finite() && o2 >= 0.0 {
                pts.extend([o2.sqrt(), -o2.sqrt()]);
            }
        }
    }
    pts.retain(|x| *x >= outer[0] && *x <= outer[1]);
    pts.sort_by(f64::total_cmp);
    let area = (inner[1] - inner[0]) * (outer[1] - outer[0]);
    let r = integrate(f, &pts, 1e-13 * scale_pdf * area, 4000);
    assert!(r.converged, "reference did not converge: {r:?}");
    r.value
}

#[test]
fn closed_forms_match_a_nested_quadrature() {
    let hemi = Target::UniformHemisphere { axis: Z };
    let cosine = Target::CosineHemisphere { axis: Z };
    for m in [3, 4] {
        let p = CubeFacePartition::new(m).unwrap();
        for target in [Target::UniformSphere, hemi.clone(), cosine.clone()] {
            let cp = p.cell_probabilities(&target).unwrap();
            for cell in 0..p.len() {
                let (face, s, t) = p.cell_bounds(cell);
                let r = reference(face, s, t, &target);
                assert!(
                    (r - cp.p[cell]).abs() < 1e-13,
                    "m = {m} {target:?} cell {cell}: {} vs reference {r}",
                    cp.p[cell]
                );
            }
        }
    }
}

#[test]
fn texel_solid_angles_match_quadrature_and_symmetry() {
    let p = CubeFacePartition::new(8).unwrap();
    for j in 0..8 {
        for i in 0..8 {
            let (_, s, t) = p.cell_bounds(j * 8 + i);
            let r = reference(4, s, t, &Target::UniformSphere) * 4.0 * PI;
            let w = p.texel_solid_angle(i, j);
            assert!((w - r).abs() < 1e-14, "({i}, {j}): {w} vs {r}");
            assert!((w - p.texel_solid_angle(7 - i, j)).abs() < 1e-16);
            assert!((w - p.texel_solid_angle(j, i)).abs() < 1e-16);
        }
    }
    // A whole face is 4 pi / 6, and the corner texel is the smallest.
    let one = CubeFacePartition::new(1).unwrap();
    assert!((one.texel_solid_angle(0, 0) - 4.0 * PI / 6.0).abs() < 1e-15);
}

#[test]
fn cap_cells_match_a_nested_quadrature() {
    // Caps inside the +z face, cutting the side faces too, past a hemisphere, near the whole
    // sphere: each cell against the reference.
    for (m, theta) in [(4, 0.3), (4, 0.7), (3, 1.2), (4, 2.0), (3, 2.9)] {
        let p = CubeFacePartition::new(m).unwrap();
        let target = cap(theta);
        let cp = p.cell_probabilities(&target).unwrap();
        assert!(cp.max_abs_error < 1e-13, "{}", cp.max_abs_error);
        for cell in 0..p.len() {
            let (face, s, t) = p.cell_bounds(cell);
            let r = reference(face, s, t, &target);
            assert!(
                (r - cp.p[cell]).abs() < 1e-12,
                "m = {m} cap {theta} cell {cell}: {} vs reference {r}",
                cp.p[cell]
            );
        }
    }
}

#[test]
fn tiny_caps_keep_their_precision() {
    for theta in [1e-4, 1e-7, 1e-10] {
        // Even M: the cap is split evenly among the four cells at the face centre.
        let p = CubeFacePartition::new(4).unwrap();
        let cp = p.cell_probabilities(&cap(theta)).unwrap();
        for (i, j) in [(1, 1), (1, 2), (2, 1), (2, 2)] {
            let q = cp.p[4 * 16 + j * 4 + i];
            assert!((q - 0.25).abs() < 1e-14, "theta {theta}: {q}");
        }
        // Odd M: one cell holds it all.
        let p = CubeFacePartition::new(3).unwrap();
        let cp = p.cell_probabilities(&cap(theta)).unwrap();
        assert!((cp.p[4 * 9 + 4] - 1.0).abs() < 1e-14, "{}", cp.p[4 * 9 + 4]);
    }
    // A tiny cap around a cell corner off the centre: M = 2 puts the four cells' common
    // corner at the pole too, and the sum stays exact.
    let p = CubeFacePartition::new(2).unwrap();
    assert_sums_to_one(&p.cell_probabilities(&cap(3e-6)).unwrap(), 1e-14, "m=2");
}

#[test]
fn caps_at_the_limits_agree_with_the_other_targets() {
    let p = CubeFacePartition::new(6).unwrap();
    let h = p
        .cell_probabilities(&Target::UniformHemisphere { axis: Z })
        .unwrap();
    let c = p
        .cell_probabilities(&cap(std::f64::consts::FRAC_PI_2))
        .unwrap();
    let u = p.cell_probabilities(&Target::UniformSphere).unwrap();
    let whole = p.cell_probabilities(&cap(PI)).unwrap();
    for i in 0..p.len() {
        assert!((h.p[i] - c.p[i]).abs() < 1e-15, "{i}");
        assert!((u.p[i] - whole.p[i]).abs() < 1e-15, "{i}");
    }
}

/// Timing of `cell()` on CubeFacePartition(64): `cargo test --release -- --ignored
/// cube_cell_timing --nocapture`.
#[test]
#[ignore]
fn cube_cell_timing() {
    let p = CubeFacePartition::new(64).unwrap();
    let mut rng = chunk_rng(2, 0, 0);
    let dirs: Vec<Vec3<f64>> = (0..1 << 20).map(|_| random_unit(&mut rng)).collect();
    let mut counts = vec![0u32; p.len()];
    let rounds = 50;
    let start = std::time::Instant::now();
    for _ in 0..rounds {
        for &w in &dirs {
            counts[p.cell(std::hint::black_box(w))] += 1;
        }
    }
    let dt = start.elapsed().as_secs_f64();
    let n = (rounds * dirs.len()) as f64;
    println!(
        "CubeFacePartition(64).cell + count: {:.2} ns per call ({} calls)",
        dt / n * 1e9,
        n
    );
    // Through the trait object, as a generic binning loop would call it.
    let boxed: Box<dyn Partition> = Box::new(p);
    let start = std::time::Instant::now();
    for _ in 0..rounds {
        for &w in &dirs {
            counts[boxed.cell(std::hint::black_box(w))] += 1;
        }
    }
    let dt = start.elapsed().as_secs_f64();
    println!("  via Box<dyn Partition>: {:.2} ns per call", dt / n * 1e9);
    assert_eq!(counts.iter().map(|&c| c as u64).sum::<u64>(), 2 * n as u64);
}
