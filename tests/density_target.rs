//! A target given by a Rust closure for its pdf: cubature cells, fitted rings about the axis
//! the caller names, the integral check, and bad pdfs refused.

use hatbox::api::UniformityCheck;
use hatbox::geometry::{angle_between, frame_from_axis, from_frame, Vec3};
use hatbox::rng::{uniform_f64, HatRng};
use hatbox::targets::{Density, Lobe, Target, Z_AXIS};

/// A vMF lobe about `mode`, drawn by the lobe's stable warp.
fn draw(l: &Lobe, frame: &[Vec3<f64>; 3], rng: &mut HatRng) -> Vec3<f64> {
    let h: f64 = l.versine_of(uniform_f64(rng));
    let s = (h * (2.0 - h)).sqrt();
    let (sp, cp) = (std::f64::consts::TAU * uniform_f64(rng)).sin_cos();
    from_frame(frame, [s * cp, s * sp, 1.0 - h])
}

/// The vMF pdf about `mode`, written as a user would: kappa / (4 pi sinh kappa) e^{kappa cos}.
fn vmf_pdf(kappa: f64, mode: Vec3<f64>) -> impl Fn(Vec3<f64>) -> f64 + Send + Sync {
    move |w| {
        let t = angle_between(w, mode);
        // e^{kappa (cos t - 1)} kappa / (2 pi (1 - e^{-2 kappa})), stable for large kappa.
        kappa * (kappa * (t.cos() - 1.0)).exp()
            / (2.0 * std::f64::consts::PI * -(-2.0 * kappa).exp_m1())
    }
}

fn tilted() -> Vec3<f64> {
    let t: f64 = 0.05;
    [t.sin(), 0.0, t.cos()]
}

#[test]
fn a_closure_pdf_off_its_axis_passes_and_a_wrong_kappa_fails() {
    let mode = tilted();
    let frame = frame_from_axis(mode);
    // The rings are about +z, the lobe's mode 0.05 rad away: the cells are not symmetric
    // about the mode, and the cubature must integrate it in two dimensions.
    let target = Target::density(Z_AXIS, Density::new("vmf-tilted", vmf_pdf(400.0, mode)));
    let right = Lobe::new("vmf", 400.0).unwrap();
    let r = UniformityCheck::new(target.clone())
        .samples(1 << 20)
        .run_f64(move |rng| draw(&right, &frame, rng));
    assert!(r.passed(), "{}", r.one_line());
    let names: Vec<&str> = r.verdict.rows.iter().map(|r| r.name.as_str()).collect();
    assert!(names.iter().any(|n| n.starts_with("fitted-")), "{names:?}");
    assert!(
        names.iter().any(|n| n.starts_with("lat-long-")),
        "{names:?}"
    );
    assert!(
        !names
            .iter()
            .any(|n| n.starts_with("pit:") || n.starts_with("sobolev")),
        "{names:?}"
    );
    let i = r.result.pdf_integral.unwrap();
    assert!((i.value - 1.0).abs() < 1e-9, "{i:?}");
    assert!(r.result.tests.iter().all(|t| t.cubature_p_range.is_some()));

    let wrong = Lobe::new("vmf", 420.0).unwrap();
    let r = UniformityCheck::new(target)
        .samples(1 << 20)
        .run_f64(move |rng| draw(&wrong, &frame, rng));
    assert!(!r.passed() && !r.verdict.inconclusive, "{}", r.one_line());
}

#[test]
fn a_pdf_that_does_not_integrate_to_one_fails_with_its_integral() {
    let target = Target::density(
        Z_AXIS,
        Density::new("half", |_| 0.125 / std::f64::consts::PI),
    );
    let r = UniformityCheck::new(target)
        .samples(1 << 16)
        .run_f64(|rng| {
            let z = 1.0 - 2.0 * uniform_f64(rng);
            let r = (1.0 - z * z).sqrt();
            let (s, c) = (std::f64::consts::TAU * uniform_f64(rng)).sin_cos();
            [r * c, r * s, z]
        });
    assert!(!r.passed(), "{}", r.one_line());
    let line = r.one_line();
    assert!(line.contains("integrates to 0.5"), "{line}");
}

#[test]
fn a_pdf_with_nan_values_is_refused_before_any_sample() {
    let target = Target::density(
        Z_AXIS,
        Density::new("nan-below", |w: Vec3<f64>| {
            if w[2] < 0.0 {
                f64::NAN
            } else {
                0.5 / std::f64::consts::PI
            }
        }),
    );
    let s = hatbox::samplers::build("hemisphere", &Default::default()).unwrap();
    let e = UniformityCheck::new(target)
        .samples(1 << 12)
        .run_sampler(s.as_ref(), hatbox::real::Precision::F64)
        .expect_err("refused")
        .to_string();
    assert!(e.contains("NaN") && e.contains("nan-below"), "{e}");
}
