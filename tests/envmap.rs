//! The envmap layer: known integrals, resampling, the texel distribution, the importance
//! samplers and the checks that the `envmap` check kind reports.

use hatbox::envmap::checks::{
    cell_probabilities_by_subdivision, lit_texel, map_probabilities_of_zone_sectors,
    pdf_consistency, pdf_integral, zero_variance,
};
use hatbox::envmap::efficiency::{error_vs_time, Integrand};
use hatbox::envmap::parametrization::ZoneSector;
use hatbox::envmap::resample::ResampleOptions;
use hatbox::envmap::zone::map_irradiance;
use hatbox::envmap::*;
use hatbox::geometry::{dot, frame_from_axis, from_frame, norm, Vec3};
use hatbox::stats::{CellProbabilities, Partition};
use hatbox::targets::Target;
use hatbox::HatboxError;
use statrs::distribution::{ChiSquared, ContinuousCDF};
use std::f64::consts::{PI, TAU};

#[path = "envmap/figures.rs"]
mod figures;
#[path = "envmap/sampling.rs"]
mod sampling;

const LL: Parametrization = Parametrization::LatLong;
const CYL: Parametrization = Parametrization::EqualAreaCylindrical;
const OCT: Parametrization = Parametrization::EqualAreaOctahedral;

/// `int f(omega) dOmega` by the midpoint rule on an n x n/2 grid of equal cells in (phi, z).
fn sphere_quadrature(n: usize, f: impl Fn(Vec3<f64>) -> f64) -> f64 {
    let (np, nz) = (n, n / 2);
    let mut acc = 0.0;
    for b in 0..nz {
        let z = -1.0 + 2.0 * (b as f64 + 0.5) / nz as f64;
        let r = ((1.0 - z) * (1.0 + z)).sqrt();
        for a in 0..np {
            let (s, c) = (TAU * (a as f64 + 0.5) / np as f64).sin_cos();
            acc += f([r * c, r * s, z]);
        }
    }
    acc * 4.0 * PI / (np * nz) as f64
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn closed_forms_match_quadrature() {
    // Smooth scenes: the midpoint rule on 2048 x 1024 cells errs by O(h^2) ~ 1e-6; the clipped
    // cosine's kink along the horizon adds O(h^2) too. Piecewise-constant scenes err by the
    // cells their edges cut, O(h) ~ 1e-3 relative.
    let smooth = [
        Scene::Constant { radiance: 2.5 },
        Scene::gradient_sky(),
        Scene::SeamCosine,
    ];
    let pieces = [
        Scene::polar_rows(),
        Scene::checkerboard(),
        Scene::lit_texel(LL, 16, 8, LitTexelAt::Middle),
    ];
    for (scenes, tol) in [(&smooth[..], 1e-5), (&pieces[..], 5e-3)] {
        for s in scenes {
            for integral in Integral::standard_set() {
                if let Some(exact) = s.integral(integral) {
                    let q = sphere_quadrature(2048, |o| s.radiance(o) * integral.weight(o));
                    // Relative to the value, or to a thousandth of the power for values near 0.
                    let scale = exact
                        .abs()
                        .max(1e-3 * s.integral(Integral::TotalPower).unwrap());
                    assert!(
                        (q - exact).abs() < tol * scale,
                        "{} {}: {q} vs {exact}",
                        s.name(),
                        integral.label()
                    );
                }
            }
        }
    }
    // Which closed forms exist: the gradient at every normal, the seam cosine not tilted.
    let tilted = Integral::Irradiance {
        normal: hatbox::geometry::normalize([1.0, 1.0, 1.0]),
    };
    assert!(Scene::gradient_sky().integral(tilted).is_some());
    assert!(Scene::SeamCosine.integral(tilted).is_none());
}

#[test]
fn sun_closed_form_matches_quadrature_in_the_sun_frame() {
    let sun = Scene::sun_and_sky();
    let Scene::SunAndSky {
        a,
        b,
        sun: s,
        half_angle,
        sun_radiance,
    } = sun.clone()
    else {
        unreachable!()
    };
    let sky = Scene::GradientSky { a, b };
    let frame = frame_from_axis(s);
    // The disk's excess over the sky, by the midpoint rule in (cos theta', phi') about s,
    // where the integrand is smooth (the disk lies above every tested normal's horizon).
    let excess = |weight: &dyn Fn(Vec3<f64>) -> f64| {
        let (nt, np) = (400, 400);
        let h = 1.0 - half_angle.cos();
        let mut acc = 0.0;
        for t in 0..nt {
            let c = 1.0 - h * (t as f64 + 0.5) / nt as f64;
            let r = ((1.0 - c) * (1.0 + c)).sqrt();
            for p in 0..np {
                let (sp, cp) = (TAU * (p as f64 + 0.5) / np as f64).sin_cos();
                let o = from_frame(&frame, [r * cp, r * sp, c]);
                acc += (sun_radiance - (a + b * o[2])) * weight(o);
            }
        }
        acc * TAU * h / (nt * np) as f64
    };
    for integral in Integral::standard_set() {
        let Some(exact) = sun.integral(integral) else {
            if let Integral::Irradiance { normal } = integral {
                assert!(dot(normal, s).abs() < half_angle.sin());
            }
            continue;
        };
        let q = sky.integral(integral).unwrap() + excess(&|o| integral.weight(o));
        assert!(rel(q, exact) < 1e-9, "{}: {q} vs {exact}", integral.label());
    }
    // Stiff: the disk carries most of the power.
    let p = sun.integral(Integral::TotalPower).unwrap();
    assert!(p > 5.0 * 4.0 * PI);
}

#[test]
fn maps_of_scenes_keep_their_power() {
    for scene in [
        Scene::gradient_sky(),
        Scene::checkerboard(),
        Scene::polar_rows(),
        Scene::SeamCosine,
    ] {
        let exact = scene.integral(Integral::TotalPower).unwrap();
        // Octahedral texels: exact polygon overlaps for the piecewise-constant scenes; the
        // 8 x 8 midpoint rule for the smooth ones, whose power is still exact to round-off
        // because the z-odd and cos(phi)-odd parts cancel by the map's symmetry.
        for (p, w, h, tol) in [
            (LL, 64, 32, 1e-12),
            (CYL, 64, 32, 1e-12),
            (OCT, 48, 48, 1e-12),
        ] {
            let m = scene.to_map(p, w, h).unwrap();
            assert!(
                rel(m.total_power(), exact) < tol,
                "{} in {}: {} vs {exact}",
                scene.name(),
                p.name(),
                m.total_power()
            );
        }
        // The piecewise-constant map's own irradiance has a closed form too.
        let m = scene.to_map(CYL, 64, 32).unwrap();
        let e = map_irradiance(&m, [0.0, 0.0, 1.0]).unwrap();
        let q = sphere_quadrature(4096, |o| m.lookup_luminance(o) * o[2].max(0.0));
        assert!(rel(q, e) < 2e-3, "{}: {q} vs {e}", scene.name());
    }
    // The sun disk is integrated on subtexels: its power is right to the quadrature error.
    let sun = Scene::sun_and_sky();
    let exact = sun.integral(Integral::TotalPower).unwrap();
    for (p, w, h) in [(LL, 512, 256), (CYL, 512, 256), (OCT, 362, 362)] {
        let m = sun.to_map(p, w, h).unwrap();
        assert!(
            rel(m.total_power(), exact) < 2e-3,
            "{}: {} vs {exact}",
            p.name(),
            m.total_power()
        );
    }
}

#[test]
fn resampling_preserves_power_and_constants() {
    let src = Scene::sun_and_sky().to_map(LL, 256, 128).unwrap();
    for (to, w, h) in [
        (CYL, 256, 128),
        (CYL, 200, 100),
        (CYL, 37, 19),
        (OCT, 181, 181),
        (OCT, 64, 64),
        (LL, 100, 50),
    ] {
        let (m, r) = resample(&src, to, w, h, ResampleOptions::default()).unwrap();
        assert!(
            rel(m.total_power(), src.total_power()) < 1e-9,
            "{} {w}x{h}: {r:?}",
            to.name()
        );
        assert_eq!(r.power_out, m.total_power());
    }
    let c = Scene::Constant { radiance: 3.0 }
        .to_map(LL, 64, 32)
        .unwrap();
    for (to, w, h) in [(CYL, 50, 25), (OCT, 40, 40)] {
        let (m, _) = resample(
            &c,
            to,
            w,
            h,
            ResampleOptions {
                subtexels: None,
                estimate_error: true,
            },
        )
        .unwrap();
        for j in 0..h {
            for i in 0..w {
                assert!(
                    (m.luminance(i, j) - 3.0).abs() < 1e-12,
                    "{} ({i},{j})",
                    to.name()
                );
            }
        }
    }
    // Same grid: the identity.
    let (m, _) = resample(&src, LL, 256, 128, ResampleOptions::default()).unwrap();
    for (i, j) in [(0, 0), (17, 40), (255, 127)] {
        assert!(rel(m.luminance(i, j), src.luminance(i, j)) < 1e-12);
    }
}

#[test]
fn distribution_refuses_bad_maps_naming_the_texel() {
    let mut bad = Scene::gradient_sky().to_map(LL, 8, 4).unwrap();
    let err = |m: &EnvMap| {
        build_sampler(EnvSamplerKind::LatLongSin, m, SamplingMethod::Alias)
            .err()
            .unwrap()
            .to_string()
    };
    let set = |m: &EnvMap, i: usize, j: usize, x: f64| {
        EnvMap::from_fn(m.parametrization(), 8, 4, |a, b| {
            if (a, b) == (i, j) {
                x
            } else {
                m.luminance(a, b)
            }
        })
        .unwrap()
    };
    for (x, word) in [
        (f64::NAN, "NaN"),
        (f64::INFINITY, "infinite"),
        (-1.0, "negative"),
    ] {
        let m = set(&bad, 3, 2, x);
        let e = err(&m);
        assert!(e.contains("(i=3, j=2)") && e.contains(word), "{e}");
    }
    // The first bad texel in row-major order is named.
    let m = set(&set(&bad, 5, 1, -2.0), 1, 3, f64::NAN);
    assert!(err(&m).contains("(i=5, j=1)"));
    let zero = EnvMap::from_fn(LL, 8, 4, |_, _| 0.0).unwrap();
    assert!(err(&zero).contains("every texel is zero"));
    // The documented alternative: replace bad texels by zero.
    bad = set(&bad, 2, 2, f64::NAN);
    assert_eq!(bad.replace_bad_texels_with_zero(), 1);
    assert!(bad.validate().is_ok());
    // Weights that overflow f64 when summed.
    let huge = PiecewiseConstant2D::new(4, 1, |_, _| f64::MAX, SamplingMethod::BinarySearch);
    assert!(matches!(huge, Err(HatboxError::Invalid(m)) if m.contains("finite total")));
    assert!(PiecewiseConstant2D::new(0, 3, |_, _| 1.0, SamplingMethod::Alias).is_err());
}

/// Chi-square of counts against probabilities (cells with expected count < 5 pooled).
fn chi_square_p(counts: &[u64], p: &[f64]) -> f64 {
    let n: u64 = counts.iter().sum();
    let (mut stat, mut cells, mut pool_e, mut pool_c) = (0.0, 0usize, 0.0, 0.0);
    for (&c, &q) in counts.iter().zip(p) {
        let e = q * n as f64;
        if e < 5.0 {
            pool_e += e;
            pool_c += c as f64;
        } else {
            stat += (c as f64 - e).powi(2) / e;
            cells += 1;
        }
    }
    if pool_e > 0.0 {
        stat += (pool_c - pool_e).powi(2) / pool_e.max(1e-300);
        cells += 1;
    }
    ChiSquared::new((cells - 1) as f64).unwrap().sf(stat)
}

#[test]
fn distribution_draws_its_weights_and_never_a_zero_row_or_column() {
    // 6 x 5 with row 1 and column 4 zero, and a 1e12 dynamic range.
    let weight = |i: usize, j: usize| {
        if j == 1 || i == 4 {
            0.0
        } else {
            ((i + 2 * j) % 5) as f64 * 10f64.powi((i * j % 13) as i32 - 1) + 1e-1
        }
    };
    for method in [SamplingMethod::BinarySearch, SamplingMethod::Alias] {
        let d = PiecewiseConstant2D::new(6, 5, weight, method).unwrap();
        let total: f64 = (0..5)
            .flat_map(|j| (0..6).map(move |i| (i, j)))
            .map(|(i, j)| d.texel_probability(i, j))
            .sum();
        assert!((total - 1.0).abs() < 1e-15);
        let mut rng = hatbox::rng::chunk_rng(11, 0, method as u64);
        let mut counts = vec![0u64; 30];
        for _ in 0..200_000 {
            let s = d.sample([
                hatbox::rng::uniform_f64(&mut rng),
                hatbox::rng::uniform_f64(&mut rng),
            ]);
            assert!(
                weight(s.i, s.j) > 0.0,
                "zero texel ({}, {}) drawn",
                s.i,
                s.j
            );
            assert_eq!(((s.u * 6.0) as usize, (s.v * 5.0) as usize), (s.i, s.j));
            assert_eq!(s.pdf_uv, d.pdf_uv(s.u, s.v));
            counts[s.j * 6 + s.i] += 1;
        }
        let p: Vec<f64> = (0..30).map(|k| d.texel_probability(k % 6, k / 6)).collect();
        let pv = chi_square_p(&counts, &p);
        assert!(pv > 1e-4, "{method:?}: p = {pv}");
        // Extreme uniforms: the ends of [0, 1) stay on positive texels.
        for xi in [
            [0.0, 0.0],
            [1.0 - f64::EPSILON / 2.0; 2],
            [0.0, 1.0 - f64::EPSILON / 2.0],
        ] {
            let s = d.sample(xi);
            assert!(weight(s.i, s.j) > 0.0 && s.u < 1.0 && s.v < 1.0);
        }
    }
    // A dim texel beside a 1e12 one keeps its exact pdf.
    let d = PiecewiseConstant2D::new(
        3,
        1,
        |i, _| [1e12, 1.0, 1e12][i],
        SamplingMethod::BinarySearch,
    )
    .unwrap();
    assert!(rel(d.pdf_texel(1, 0), 3.0 / (2e12 + 1.0)) < 1e-15);
}

/// Lat-long-style cells in (phi, theta), n_phi x n_theta, possibly rotated: independent of
/// every texel grid used here.
struct ZoneGrid {
    n_phi: usize,
    n_theta: usize,
}

impl ZoneGrid {
    fn sector(&self, c: usize) -> ZoneSector {
        let (a, b) = (c % self.n_phi, c / self.n_phi);
        let z = |k: usize| (PI * k as f64 / self.n_theta as f64).cos();
        ZoneSector {
            phi: [
                TAU * a as f64 / self.n_phi as f64,
                TAU * (a + 1) as f64 / self.n_phi as f64,
            ],
            z: [z(b + 1), z(b)],
        }
    }

    /// Every cell's sector, in cell order.
    fn sectors(&self) -> Vec<ZoneSector> {
        (0..self.n_phi * self.n_theta)
            .map(|c| self.sector(c))
            .collect()
    }
}

impl Partition for ZoneGrid {
    fn name(&self) -> String {
        format!("zone-{}x{}", self.n_phi, self.n_theta)
    }
    fn len(&self) -> usize {
        self.n_phi * self.n_theta
    }
    fn cell(&self, o: Vec3<f64>) -> usize {
        let mut phi = o[1].atan2(o[0]);
        if phi < 0.0 {
            phi += TAU;
        }
        let theta = o[0].hypot(o[1]).atan2(o[2]);
        let a = ((phi / TAU * self.n_phi as f64) as usize).min(self.n_phi - 1);
        let b = ((theta / PI * self.n_theta as f64) as usize).min(self.n_theta - 1);
        b * self.n_phi + a
    }
    fn cell_probabilities(&self, _t: &Target) -> Result<CellProbabilities, HatboxError> {
        Err(HatboxError::Invalid("test partition".into()))
    }
}

fn counts(s: &dyn EnvSampler, part: &dyn Partition, n: u64, seed: u64) -> Vec<u64> {
    let mut rng = hatbox::rng::chunk_rng(seed, hatbox::rng::stream_id(s.info().name), 1);
    let mut c = vec![0u64; part.len()];
    for _ in 0..n {
        c[part.cell(s.sample_f64(&mut rng))] += 1;
    }
    c
}

fn all_samplers(scene: &Scene, w: usize, h: usize) -> Vec<(Box<dyn EnvSampler>, EnvMap)> {
    let mut v = Vec::new();
    for kind in EnvSamplerKind::ALL {
        let p = kind.parametrization().unwrap_or(LL);
        let (w, h) = if p == OCT {
            (
                ((w * h) as f64).sqrt() as usize,
                ((w * h) as f64).sqrt() as usize,
            )
        } else {
            (w, h)
        };
        let map = scene.to_map(p, w, h).unwrap();
        for method in [SamplingMethod::BinarySearch, SamplingMethod::Alias] {
            v.push((build_sampler(kind, &map, method).unwrap(), map.clone()));
            if kind == EnvSamplerKind::UniformSphere {
                break;
            }
        }
    }
    v
}

#[test]
fn files_round_trip_and_convert() {
    let dir = std::env::temp_dir().join(format!("hatbox-envmap-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let src = Scene::gradient_sky().to_map(LL, 64, 32).unwrap();
    let exr = dir.join("sky.exr");
    io::save(&src, &exr).unwrap();
    let back = io::load(&exr, None).unwrap();
    assert_eq!(
        (back.parametrization(), back.width(), back.height()),
        (LL, 64, 32)
    );
    assert!(rel(back.total_power(), src.total_power()) < 1e-6);
    let hdr = dir.join("sky.hdr");
    io::save(&src, &hdr).unwrap();
    // RGBE keeps 8 mantissa bits: 1% a texel at worst.
    assert!(
        rel(
            io::load(&hdr, None).unwrap().total_power(),
            src.total_power()
        ) < 1e-2
    );
    // The cylindrical map is stored north up: its top file row is the z = 1 row.
    let cyl_path = dir.join("cyl.exr");
    let r = convert(
        &exr,
        &cyl_path,
        CYL,
        Some((64, 32)),
        None,
        ResampleOptions::default(),
    )
    .unwrap();
    assert!(rel(r.power_out, r.power_in) < 1e-9);
    let cyl = io::load(&cyl_path, Some(CYL)).unwrap();
    assert!(cyl.luminance(0, 31) > cyl.luminance(0, 0));
    assert!(rel(cyl.total_power(), src.total_power()) < 1e-6);
    let png = dir.join("sky.png");
    io::write_png_preview(&src, &png, None).unwrap();
    let img = image::open(&png).unwrap();
    assert_eq!((img.width(), img.height()), (64, 32));
    // Bad input: a clear error naming the file.
    let junk = dir.join("junk.hdr");
    std::fs::write(&junk, b"not an image").unwrap();
    let e = io::load(&junk, None).err().unwrap().to_string();
    assert!(e.contains("junk.hdr"), "{e}");
    assert!(io::load(&dir.join("missing.exr"), None).is_err());
    std::fs::remove_dir_all(&dir).ok();
}
