//! `--expect reported`: directions against the pdf reported with each, from the samples alone.
//!
//! - Calibration: 1000 streams of correct samplers with their exact pdfs give uniform p-values
//!   of `inverse-pdf-cells`, including the heavy-tailed cases (`1 / pdf` of infinite variance:
//!   cosine and GGX normals at the horizon, visible normals at grazing incidence along
//!   `wi . h = 0`), a lobe off the test's axis, and the uniform sphere, whose covariance is
//!   singular.
//! - Power: the pdf bugs a renderer makes (a GGX pdf without its cosine, a reflected direction's
//!   pdf without the `1 / (4 |wo . h|)` Jacobian, a normalization off by one, the sphere's pdf
//!   for a hemisphere, a 2% error in a vMF's kappa) are rejected at stated sample counts.
//! - The CLI: exit codes and the messages of bad input.

use hatbox::checks::reported_density::{
    PdfIterReader, ReportedDensitySpec, ReportedDensityTap, Support,
};
use hatbox::checks::uniformity::DirectionReader;
use hatbox::geometry::{dot, normalize, Vec3};
use hatbox::real::Precision;
use hatbox::rng::{chunk_rng, HatRng};
use hatbox::samplers::{build, Param, Sampler, SamplerParams};
use hatbox::targets::{Target, Z_AXIS};
use rayon::prelude::*;
use std::path::Path;

/// A stream of `(direction, reported pdf)`.
type Draw = dyn Fn(&mut HatRng) -> (Vec3<f64>, f64) + Sync;

/// The p-value of `inverse-pdf-cells` on `n` records of `draw`, cells about +z.
fn p_value(draw: &Draw, n: u64, seed: u64, support: &Support) -> f64 {
    p_value_about(draw, n, seed, support, Z_AXIS)
}

/// As [`p_value`], cells about `axis`.
fn p_value_about(draw: &Draw, n: u64, seed: u64, support: &Support, axis: Vec3<f64>) -> f64 {
    let mut rng = chunk_rng(seed, 0, 0);
    let records = (0..n).map(|_| draw(&mut rng)).collect::<Vec<_>>();
    let mut reader = PdfIterReader::new(records.into_iter());
    let spec = ReportedDensitySpec::for_records(n, axis, support.clone(), Precision::F64);
    let mut tap = ReportedDensityTap::new(&mut reader, spec, Path::new("test"));
    let mut buf = Vec::new();
    while tap.read(&mut buf, 1 << 16).unwrap() > 0 {
        buf.clear();
    }
    let found = tap.finish();
    assert!(found.failures().is_empty(), "{:?}", found.failures());
    match found.test.result {
        Ok(t) => t.p_value.value,
        Err(why) => panic!(
            "{why}; cells: {:?}",
            &found.cells[..found.cells.len().min(12)]
        ),
    }
}

fn sampler(name: &str, params: SamplerParams) -> Box<dyn Sampler> {
    build(name, &params).unwrap()
}

/// A catalog sampler with its target's exact pdf.
fn correct(name: &str, params: SamplerParams, target: &str, axis: Vec3<f64>) -> Box<Draw> {
    let s = sampler(name, params);
    let t = Target::parse(target, axis).unwrap();
    Box::new(move |rng| {
        let w = s.sample_f64(rng);
        (w, t.pdf(normalize(w)))
    })
}

fn support(specs: &[&str]) -> Support {
    let s: Vec<String> = specs.iter().map(|s| s.to_string()).collect();
    Support::parse(&s, Z_AXIS).unwrap()
}

fn params() -> SamplerParams {
    SamplerParams::default()
}

const WI_GRAZING: f64 = 1.4;

fn wi(theta_i: f64) -> Vec3<f64> {
    [theta_i.sin(), 0.0, theta_i.cos()]
}

/// `wi = reflect(wo, h)` for GGX visible normals `h` of `wo`: its pdf is
/// `D_wo(h) / (4 |wo . h|)`; `jacobian = false` reports `D_wo(h)`, the bug.
fn reflected(alpha: f64, theta_o: f64, jacobian: bool) -> Box<Draw> {
    let p = params()
        .with(Param::Alpha, alpha)
        .with(Param::ThetaI, theta_o);
    let s = sampler("ggx-visible", p);
    let t = Target::parse(&format!("ggx-visible:{alpha}:{theta_o}"), Z_AXIS).unwrap();
    let wo = wi(theta_o);
    Box::new(move |rng| {
        let h = normalize(s.sample_f64(rng));
        let c = dot(wo, h);
        let w = [
            2.0 * c * h[0] - wo[0],
            2.0 * c * h[1] - wo[1],
            2.0 * c * h[2] - wo[2],
        ];
        let ph = t.pdf(h);
        (w, if jacobian { ph / (4.0 * c.abs()) } else { ph })
    })
}

/// Reflected directions live on the cap `wi . z > -cos(theta_o)` (the half vector is above the
/// surface).
fn reflected_support(theta_o: f64) -> Support {
    support(&[&format!("cap:{}", std::f64::consts::PI - theta_o)])
}

struct Case {
    name: &'static str,
    draw: Box<Draw>,
    support: Support,
    axis: Vec3<f64>,
}

fn calibration_cases() -> Vec<Case> {
    let tilted = normalize([0.3f64.sin(), 0.0, 0.3f64.cos()]);
    vec![
        Case {
            name: "uniform sphere (singular covariance)",
            draw: correct("equal-area-cylindrical", params(), "uniform", Z_AXIS),
            support: support(&[]),
            axis: Z_AXIS,
        },
        Case {
            name: "cosine hemisphere (horizon: 1/pdf of infinite variance)",
            draw: correct("cosine-hemisphere", params(), "cosine", Z_AXIS),
            support: support(&["hemisphere"]),
            axis: Z_AXIS,
        },
        Case {
            name: "GGX normals alpha 0.5 (horizon)",
            draw: correct("ggx", params().with(Param::Alpha, 0.5), "ggx:0.5", Z_AXIS),
            support: support(&["hemisphere"]),
            axis: Z_AXIS,
        },
        Case {
            name: "vMF kappa 100 about a tilted axis",
            draw: correct(
                "vmf",
                SamplerParams {
                    axis: tilted,
                    ..params().with(Param::Kappa, 100.0)
                },
                "vmf:100",
                tilted,
            ),
            support: support(&[]),
            axis: tilted,
        },
        Case {
            name: "GGX visible normals alpha 0.5 at grazing theta_i 1.4",
            draw: correct(
                "ggx-visible",
                params()
                    .with(Param::Alpha, 0.5)
                    .with(Param::ThetaI, WI_GRAZING),
                &format!("ggx-visible:0.5:{WI_GRAZING}"),
                Z_AXIS,
            ),
            support: Support::parse(
                &[
                    "hemisphere".into(),
                    format!(
                        "hemisphere@{},{},{}",
                        wi(WI_GRAZING)[0],
                        0.0,
                        wi(WI_GRAZING)[2]
                    ),
                ],
                Z_AXIS,
            )
            .unwrap(),
            axis: Z_AXIS,
        },
        Case {
            name: "GGX reflected directions alpha 0.3, theta_o 1.2",
            draw: reflected(0.3, 1.2, true),
            support: reflected_support(1.2),
            axis: Z_AXIS,
        },
    ]
}

/// Kolmogorov-Smirnov distance of `p` from U(0, 1).
fn ks_uniform(p: &mut [f64]) -> f64 {
    p.sort_by(f64::total_cmp);
    let n = p.len() as f64;
    p.iter()
        .enumerate()
        .map(|(i, &x)| (x - i as f64 / n).max((i + 1) as f64 / n - x))
        .fold(0.0, f64::max)
}

#[test]
fn p_values_of_correct_samplers_are_uniform_with_heavy_tails_too() {
    let repeats = 1000u64;
    let n = 20_000;
    let mut report = Vec::new();
    for (k, case) in calibration_cases().iter().enumerate() {
        let mut p: Vec<f64> = (0..repeats)
            .into_par_iter()
            .map(|r| {
                let seed = 1000 * k as u64 + r;
                p_value_about(&case.draw, n, seed, &case.support, case.axis)
            })
            .collect();
        let below = |t: f64| p.iter().filter(|&&x| x < t).count();
        let (b01, b10) = (below(0.01), below(0.1));
        let d = ks_uniform(&mut p);
        report.push(format!(
            "{}: {b01} below 0.01, {b10} below 0.1, KS D {d:.4}",
            case.name
        ));
        // Binomial(1000, 0.01): P(X > 24) ~ 1e-4; Binomial(1000, 0.1): 100 +- 9.5, 4 sd = 38.
        // KS at 1000 p-values: P(D > 1.95 / sqrt(1000) = 0.0617) = 1e-3.
        assert!(
            b01 <= 24 && (62..=138).contains(&b10) && d < 0.0617,
            "{}",
            report.join("\n")
        );
    }
    eprintln!("{}", report.join("\n"));
}

/// The p-value of a sampler whose reported pdf is `wrong` of the right one.
fn bug_p_value(draw: Box<Draw>, n: u64, support: &Support) -> f64 {
    p_value(&draw, n, 7, support)
}

/// The pdf bugs, each with the sample count at which `pdf_bugs_are_rejected` holds it.
fn bugs() -> Vec<(&'static str, Box<Draw>, u64, Support)> {
    let hemi = support(&["hemisphere"]);
    let ggx = sampler("ggx", params().with(Param::Alpha, 0.3));
    let t = Target::parse("ggx:0.3", Z_AXIS).unwrap();
    let without_cos: Box<Draw> = Box::new(move |rng| {
        let w = ggx.sample_f64(rng);
        (w, t.pdf(w) / w[2])
    });
    let hemisphere = sampler("hemisphere", params());
    let sphere_pdf: Box<Draw> =
        Box::new(move |rng| (hemisphere.sample_f64(rng), 0.25 / std::f64::consts::PI));
    let phong = sampler("phong", params().with(Param::Exponent, 20.0));
    let off_by_one: Box<Draw> = Box::new(move |rng| {
        let w = phong.sample_f64(rng);
        (w, 20.0 / std::f64::consts::TAU * w[2].powi(20))
    });
    let vmf = sampler("vmf", params().with(Param::Kappa, 1.02e4));
    let t = Target::parse("vmf:1e4", Z_AXIS).unwrap();
    let kappa_2pc: Box<Draw> = Box::new(move |rng| {
        let w = vmf.sample_f64(rng);
        (w, t.pdf(w))
    });
    vec![
        (
            "GGX pdf without cos theta_h",
            without_cos,
            100_000,
            hemi.clone(),
        ),
        (
            "reflected pdf without 1/(4 |wo.h|)",
            reflected(0.3, 1.2, false),
            20_000,
            reflected_support(1.2),
        ),
        (
            "the sphere's pdf for a hemisphere",
            sphere_pdf,
            20_000,
            hemi.clone(),
        ),
        ("Phong n/(2 pi) for (n+1)/(2 pi)", off_by_one, 100_000, hemi),
        (
            "vMF sampled at 1.02e4, pdf of 1e4",
            kappa_2pc,
            1_000_000,
            support(&[]),
        ),
    ]
}

#[test]
fn pdf_bugs_are_rejected() {
    for (name, draw, n, s) in bugs() {
        let p = bug_p_value(draw, n, &s);
        assert!(p < 1e-6, "{name}: p = {p:e} at n = {n}");
    }
}

/// The README's power table: the smallest power of two from 2^14 (the pilot takes 4096) at
/// which five of five seeds reject at
/// 1e-3. `cargo test --release --test reported_density -- --ignored --nocapture`.
#[test]
#[ignore = "a measurement for the README, about a minute"]
fn power_table() {
    for (name, draw, _, s) in bugs() {
        let n = (14..=22)
            .map(|k| 1u64 << k)
            .find(|&n| (0..5).all(|seed| p_value(&draw, n, 100 + seed, &s) < 1e-3));
        println!(
            "| {name} | {} |",
            n.map_or("> 2^22".into(), |n| format!("2^{}", n.trailing_zeros()))
        );
    }
}

fn hatbox(args: &[&str]) -> (i32, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hatbox"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap(),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

/// Writes `n` records of `draw` as text (`x y z pdf` a line, or without the pdf).
fn write_text(path: &Path, draw: &Draw, n: u64, with_pdf: bool) {
    use std::fmt::Write;
    let mut rng = chunk_rng(11, 0, 0);
    let mut s = String::new();
    for _ in 0..n {
        let (w, p) = draw(&mut rng);
        if with_pdf {
            writeln!(s, "{:e} {:e} {:e} {:e}", w[0], w[1], w[2], p).unwrap();
        } else {
            writeln!(s, "{:e} {:e} {:e}", w[0], w[1], w[2]).unwrap();
        }
    }
    std::fs::write(path, s).unwrap();
}

#[test]
fn the_cli_gates_on_the_reported_pdf_and_refuses_what_it_cannot_test() {
    let dir = std::env::temp_dir().join(format!("hatbox-reported-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let right = dir.join("reflected.txt");
    let wrong = dir.join("reflected-no-jacobian.txt");
    let three = dir.join("three.txt");
    write_text(&right, &reflected(0.3, 1.2, true), 60_000, true);
    write_text(&wrong, &reflected(0.3, 1.2, false), 60_000, true);
    write_text(&three, &reflected(0.3, 1.2, true), 1000, false);
    let cap = format!("cap:{}", std::f64::consts::PI - 1.2);
    let args = |f: &Path| {
        vec![
            "check".to_string(),
            "--samples".into(),
            f.to_str().unwrap().into(),
            "--expect".into(),
            "reported".into(),
            "--support".into(),
            cap.clone(),
        ]
    };
    let run = |f: &Path| {
        let a = args(f);
        hatbox(&a.iter().map(String::as_str).collect::<Vec<_>>())
    };
    let (code, out, err) = run(&right);
    assert_eq!(code, 0, "{out}{err}");
    assert!(
        out.contains("inverse-pdf-cells") && out.contains("PASS"),
        "{out}"
    );
    let (code, out, _) = run(&wrong);
    assert_eq!(code, 1, "{out}");
    assert!(
        out.contains("REJECT") && out.contains("most deviant cell"),
        "{out}"
    );
    // Declared too small a support: the directions outside it are named.
    let (code, out, _) = hatbox(&[
        "check",
        "--samples",
        right.to_str().unwrap(),
        "--expect",
        "reported",
        "--support",
        "hemisphere",
    ]);
    assert_eq!(code, 1, "{out}");
    assert!(out.contains("outside the declared support"), "{out}");
    // Against the target, the missing Jacobian is a relative error of every record's pdf.
    let (code, out, _) = hatbox(&[
        "check",
        "--samples",
        wrong.to_str().unwrap(),
        "--expect",
        "ggx-reflected:0.3:1.2",
    ]);
    assert_eq!(code, 1, "{out}");
    assert!(out.contains("differ from the target's"), "{out}");
    let (code, _, _) = hatbox(&[
        "check",
        "--samples",
        right.to_str().unwrap(),
        "--expect",
        "ggx-reflected:0.3:1.2",
    ]);
    assert_eq!(code, 0);
    let (code, _, err) = run(&three);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("three.txt") && err.contains("N x 4"), "{err}");
    let (code, _, err) = hatbox(&[
        "check",
        "--samples",
        right.to_str().unwrap(),
        "--expect",
        "uniform",
        "--support",
        "hemisphere",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--support is for --expect reported"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
