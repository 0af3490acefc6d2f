//! The uniformity family on lobe targets: cells fitted to the lobe with cubature
//! probabilities, the fixed lat-long cells, and the PIT tests; narrow lobes at CI budgets.
//!
//! The samplers here are closures over the lobes' own stable warps (the catalog's samplers
//! are tested in `tests/lobe_histograms.rs` and through the suites), so that these tests
//! exercise the engine: power against a 2% error in kappa, acceptance of kappa = 1e6 in both
//! float types, the cubature error carried into every binned test, and the pdf integral.

use hatbox::api::UniformityCheck;
use hatbox::geometry::Vec3;
use hatbox::rng::{uniform_f32, uniform_f64, HatRng};
use hatbox::targets::{Lobe, Target, Z_AXIS};

fn lobe(family: &str, x: f64) -> Lobe {
    Lobe::new(family, x).unwrap()
}

fn target(l: Lobe) -> Target {
    Target::Lobe {
        axis: Z_AXIS,
        lobe: l,
    }
}

/// A direction of the lobe about +z (forward lobes only), in f64.
fn draw64(l: &Lobe, rng: &mut HatRng) -> Vec3<f64> {
    let h: f64 = l.versine_of(uniform_f64(rng));
    let s = (h * (2.0 - h)).sqrt();
    let (sp, cp) = (std::f64::consts::TAU * uniform_f64(rng)).sin_cos();
    [s * cp, s * sp, 1.0 - h]
}

fn draw32(l: &Lobe, rng: &mut HatRng) -> Vec3<f32> {
    let h: f32 = l.versine_of(uniform_f32(rng));
    let s = (h * (2.0 - h)).sqrt();
    let (sp, cp) = (std::f32::consts::TAU * uniform_f32(rng)).sin_cos();
    [s * cp, s * sp, 1.0 - h]
}

#[test]
fn vmf_kappa_1e4_sampled_at_1_02e4_is_rejected_at_1e7() {
    let wrong = lobe("vmf", 1.02e4);
    let r = UniformityCheck::new(target(lobe("vmf", 1e4)))
        .samples(10_000_000)
        .run_f64(move |rng| draw64(&wrong, rng));
    assert!(!r.passed(), "{}", r.one_line());
    assert!(!r.verdict.inconclusive);
    let fitted = r
        .verdict
        .rows
        .iter()
        .find(|row| row.name.starts_with("fitted-"))
        .expect("a fitted partition");
    assert!(fitted.rejected, "{fitted:?}");
}

#[test]
fn a_correct_vmf_of_kappa_1e6_is_accepted_in_f64_and_f32() {
    let l = lobe("vmf", 1e6);
    let check = UniformityCheck::new(target(l)).samples(4_000_000);
    let r64 = check.run_f64(move |rng| draw64(&l, rng));
    assert!(r64.passed(), "f64: {}", r64.one_line());
    let r32 = check.run_f32(move |rng| draw32(&l, rng));
    assert!(r32.passed(), "f32: {}", r32.one_line());
    let names: Vec<&str> = r64.verdict.rows.iter().map(|r| r.name.as_str()).collect();
    for want in [
        "fitted-",
        "lat-long-",
        "pit:cube-",
        "pit:healpix-",
        "sobolev",
        "ks-w",
    ] {
        assert!(
            names.iter().any(|n| n.starts_with(want)),
            "{want} missing: {names:?}"
        );
    }
    // The cube and HEALPix cells are used only after the PIT for a lobe.
    assert!(!names
        .iter()
        .any(|n| n.starts_with("cube-") || n.starts_with("healpix-")));
}

#[test]
fn binned_tests_carry_the_cubature_error_and_the_integral_is_reported() {
    let l = lobe("ggx", 0.01);
    let r = UniformityCheck::new(target(l))
        .samples(1 << 20)
        .run_f64(move |rng| draw64(&l, rng));
    assert!(r.passed(), "{}", r.one_line());
    let i = r.result.pdf_integral.expect("a lobe's pdf integral");
    assert!(
        (i.value - 1.0).abs() < 1e-10 && i.abs_error < 1e-10,
        "{i:?}"
    );
    for t in &r.result.tests {
        let local = t.name.starts_with("fitted-") || t.name.starts_with("lat-long-");
        assert_eq!(t.cubature_p_range.is_some(), local, "{}", t.name);
        if let (Some((lo, hi)), Ok(s)) = (t.cubature_p_range, &t.result) {
            assert!(
                lo.value <= s.p_value.value && s.p_value.value <= hi.value,
                "{}",
                t.name
            );
            // An error of 1e-12 a cell moves no p-value visibly.
            assert!(hi.value - lo.value < 1e-6, "{}: {lo:?} {hi:?}", t.name);
        }
    }
    assert!(r.result.max_cell_probability_error < 1e-13);
}

#[test]
fn hg_both_signs_and_a_flipped_g_is_rejected() {
    for g in [0.9, -0.9, 1e-7] {
        let l = lobe("hg", g);
        // A backward lobe is drawn about -z with -g.
        let (flip, c) = l.canonical();
        let r = UniformityCheck::new(target(l))
            .samples(1 << 20)
            .run_f64(move |rng| {
                let d = draw64(&c, rng);
                if flip {
                    [d[0], d[1], -d[2]]
                } else {
                    d
                }
            });
        assert!(r.passed(), "g = {g}: {}", r.one_line());
    }
    let wrong = lobe("hg", 0.7);
    let r = UniformityCheck::new(target(lobe("hg", -0.7)))
        .samples(1 << 20)
        .run_f64(move |rng| draw64(&wrong, rng));
    assert!(!r.passed(), "{}", r.one_line());
}

#[test]
fn a_phong_exponent_off_by_one_is_rejected() {
    let wrong = lobe("phong", 19.0);
    let r = UniformityCheck::new(target(lobe("phong", 20.0)))
        .samples(4_000_000)
        .run_f64(move |rng| draw64(&wrong, rng));
    assert!(!r.passed(), "{}", r.one_line());
}
