//! The samplers of GGX visible normals against their target, `ggx-visible:ALPHA:THETA_I`
//! (a density given by its pdf, tested on fitted rings and lat-long cells by cubature):
//! `ggx-visible` (Dupuy and Benyoub 2023) and `ggx-visible-heitz` (Heitz 2018) pass in f32
//! and f64 at 2^20 samples from normal to grazing incidence, `mutant:ggx-visible-no-g1` (D cos
//! sampled instead) is rejected; and, independently of the cubature engine, the sample means
//! of `h.x` and `h.z` match the pdf's moments by nested tanh-sinh quadrature.

use hatbox::api::UniformityCheck;
use hatbox::checks::uniformity::{FamilySpec, UniformityFamily};
use hatbox::geometry::Vec3;
use hatbox::real::Precision;
use hatbox::rng::{chunk_rng, stream_id};
use hatbox::samplers::{self, Param, Sampler, SamplerParams};
use hatbox::targets::{ggx_visible_normals, Target};
use std::f64::consts::{FRAC_PI_2, TAU};

const CASES: [(f64, f64); 4] = [(0.3, 0.0), (0.3, 1.2), (0.05, 0.7), (1.0, 1.5)];
const CORRECT: [&str; 2] = ["ggx-visible", "ggx-visible-heitz"];

fn build(name: &str, alpha: f64, theta_i: f64) -> Box<dyn Sampler> {
    let p = SamplerParams::default()
        .with(Param::Alpha, alpha)
        .with(Param::ThetaI, theta_i);
    samplers::build(name, &p).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn both_samplers_pass_in_f32_and_f64_and_the_mutant_is_rejected() {
    // One family (its 2-D cubature, ~1 s) per target and float type, shared by both samplers:
    // the family `UniformityCheck::run_sampler` builds, run as it runs it (seed 1, the
    // sampler's name as stream, alpha 1e-3). `UniformityCheck` itself rebuilds its family on
    // every run, so only the mutant goes through it.
    let n = 1 << 20;
    let mut failures = Vec::new();
    for (alpha, theta_i) in CASES {
        let target = ggx_visible_normals(alpha, theta_i).unwrap();
        for precision in Precision::BOTH {
            let family =
                UniformityFamily::new(FamilySpec::default_for(target.clone(), n, precision))
                    .unwrap();
            for name in CORRECT {
                let s = build(name, alpha, theta_i);
                assert_eq!(s.info().claims.name(), target.name());
                let data =
                    family.run_sampler(s.as_ref(), precision, n, 1, stream_id(name), &|_| {});
                let result = family.evaluate(data);
                let v = result.verdict(1e-3);
                let names: Vec<&str> = v.rows.iter().map(|r| r.name.as_str()).collect();
                assert!(
                    names.iter().any(|n| n.starts_with("fitted-"))
                        && names.iter().any(|n| n.starts_with("lat-long-")),
                    "{names:?}"
                );
                let i = result.pdf_integral.unwrap();
                assert!((i.value - 1.0).abs() < 1e-9, "{i:?}");
                if !v.passed {
                    failures.push(format!(
                        "{name} {precision:?} ({alpha}, {theta_i}): {}",
                        v.one_line()
                    ));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");

    let m = build("mutant:ggx-visible-no-g1", 0.3, 1.2);
    let check = UniformityCheck::new(ggx_visible_normals(0.3, 1.2).unwrap());
    assert_eq!(m.info().claims.name(), check.target.name());
    let r = check.run_sampler(m.as_ref(), Precision::F64).unwrap();
    assert!(!r.passed(), "the mutant passed: {}", r.one_line());
    let r = check
        .run_sampler(build("ggx-visible", 0.3, 1.2).as_ref(), Precision::F32)
        .unwrap();
    assert!(r.passed(), "{}", r.one_line());
}

/// Tanh-sinh quadrature of `f` over [a, b] (Takahasi and Mori 1974), step 1/32.
fn tanh_sinh(a: f64, b: f64, f: &mut dyn FnMut(f64) -> f64) -> f64 {
    let h = 1.0 / 32.0;
    let half = 0.5 * (b - a);
    let mut sum = 0.0;
    for k in -110i32..=110 {
        let t = k as f64 * h;
        let s = FRAC_PI_2 * t.sinh();
        let cs = s.cosh();
        let w = FRAC_PI_2 * t.cosh() / (cs * cs) * half;
        if w < 1e-20 {
            continue;
        }
        let d = half * 2.0 / (1.0 + (2.0 * s.abs()).exp());
        let x = if s < 0.0 { a + d } else { b - d };
        if x <= a || x >= b {
            continue;
        }
        sum += w * f(x);
    }
    sum * h
}

/// `(int pdf, int pdf h.x, int pdf h.z)` over the hemisphere, split where the pdf has kinks
/// (`wi . h = 0`) and on a geometric grid toward the pole.
fn moments(t: &Target, alpha: f64, theta_i: f64) -> [f64; 3] {
    let mut th = vec![0.0, FRAC_PI_2, FRAC_PI_2 - theta_i];
    for k in -6..=2 {
        th.push(alpha * 10f64.powf(k as f64 / 2.0));
    }
    th.retain(|&x| (0.0..=FRAC_PI_2).contains(&x));
    th.sort_by(f64::total_cmp);
    th.dedup();
    let mut m = [0.0; 3];
    for (j, mj) in m.iter_mut().enumerate() {
        for tw in th.windows(2) {
            *mj += tanh_sinh(tw[0], tw[1], &mut |theta| {
                let (st, ct) = theta.sin_cos();
                let x = if theta_i > 0.0 && st > 0.0 {
                    -ct / (theta_i.tan() * st)
                } else {
                    2.0
                };
                let mut phis = vec![0.0, TAU];
                if x.abs() < 1.0 {
                    phis.extend([x.acos(), TAU - x.acos()]);
                    phis.sort_by(f64::total_cmp);
                }
                phis.windows(2)
                    .map(|pw| {
                        tanh_sinh(pw[0], pw[1], &mut |phi| {
                            let w: Vec3<f64> = [st * phi.cos(), st * phi.sin(), ct];
                            let g = [1.0, w[0], w[2]][j];
                            t.pdf(w) * g * st
                        })
                    })
                    .sum::<f64>()
            });
        }
    }
    m
}

#[test]
fn sample_means_match_the_moments_of_the_pdf() {
    let n = 1 << 18;
    for (alpha, theta_i) in CASES {
        let t = ggx_visible_normals(alpha, theta_i).unwrap();
        let [mass, ex, ez] = moments(&t, alpha, theta_i);
        assert!(
            (mass - 1.0).abs() < 1e-8,
            "({alpha}, {theta_i}): mass {mass}"
        );
        for name in CORRECT {
            let s = build(name, alpha, theta_i);
            for precision in Precision::BOTH {
                let mut rng = chunk_rng(11, 12, 13);
                let (mut sx, mut sxx, mut sz, mut szz) = (0.0, 0.0, 0.0, 0.0);
                for _ in 0..n {
                    let w = match precision {
                        Precision::F64 => s.sample_f64(&mut rng),
                        Precision::F32 => hatbox::geometry::to_f64(s.sample_f32(&mut rng)),
                    };
                    sx += w[0];
                    sxx += w[0] * w[0];
                    sz += w[2];
                    szz += w[2] * w[2];
                }
                let nf = n as f64;
                for (label, sum, sum2, exact) in [("x", sx, sxx, ex), ("z", sz, szz, ez)] {
                    let mean = sum / nf;
                    let sd = ((sum2 / nf - mean * mean).max(0.0) / nf).sqrt();
                    // 6 standard errors (a false failure about 2e-9 per comparison), and a
                    // floor for the degenerate h.x at normal incidence of a narrow lobe.
                    assert!(
                        (mean - exact).abs() <= 6.0 * sd + 1e-12,
                        "{name} {precision:?} ({alpha}, {theta_i}): mean h.{label} {mean} vs {exact} (sd {sd:e})"
                    );
                }
            }
        }
        if theta_i > 0.5 && alpha >= 0.3 {
            // The mutant's mean h.x is far from the visible normals' (it does not lean
            // toward wi: its mean h.x is 0).
            let m = build("mutant:ggx-visible-no-g1", alpha, theta_i);
            let mut rng = chunk_rng(11, 12, 13);
            let mean = (0..n).map(|_| m.sample_f64(&mut rng)[0]).sum::<f64>() / n as f64;
            assert!(
                (mean - ex).abs() > 0.01,
                "({alpha}, {theta_i}): {mean} vs {ex}"
            );
        }
    }
}
