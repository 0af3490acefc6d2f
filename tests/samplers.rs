//! The samplers against their own claims: unit norm, support, pdf, moments, normalization of
//! the true pdf by quadrature, and the map-based pdfs against their maps' area elements.
//!
//! Statistical tests use fixed seeds and 6-sigma CLT bounds from the target's exact moments
//! (a false failure has probability about 2e-9 per comparison).

use hatbox::geometry::{angle_between, dot, norm, normalize, scale, to_f64, Vec3};
use hatbox::maps;
use hatbox::rng::{chunk_rng, stream_id, uniform_f64};
use hatbox::samplers::equal_area_cylindrical_fast::EqualAreaCylindricalFast;
use hatbox::samplers::{self, Param, Sampler, SamplerParams};
use hatbox::targets::{Target, Z_AXIS};
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

const TILTED: Vec3<f64> = [1.0 / 3.0, -2.0 / 3.0, 2.0 / 3.0];

fn params(theta_max: Option<f64>, axis: Vec3<f64>) -> SamplerParams {
    SamplerParams {
        theta_max,
        axis,
        ..SamplerParams::default()
    }
}

/// A value in range of each parameter, to show that a sampler refuses one it does not take.
fn valid_value(p: Param) -> f64 {
    match p {
        Param::ThetaMax => 0.5,
        Param::Kappa => 1.0,
        Param::G => 0.5,
        Param::Alpha => 0.5,
        Param::Exponent => 2.0,
        Param::ThetaI => 0.5,
    }
}

/// The correct samplers, each in the configurations to test, and whether its f32 form is
/// expected to meet its claim there (the naive cone's f32 form does not at small caps: that
/// is the precision sweep's business, not a defect of the formula).
fn correct_configs() -> Vec<(&'static str, SamplerParams, bool)> {
    let d = SamplerParams::default();
    let mut v = vec![
        ("equal-area-cylindrical", d, true),
        ("equal-area-octahedral", d, true),
        ("cube-rejection", d, true),
        ("marsaglia", d, true),
        ("gaussian", d, true),
        ("rand-distr-unit-sphere", d, true),
        ("hemisphere", d, true),
        ("hemisphere", params(None, TILTED), true),
        ("cosine-hemisphere", d, true),
        ("cosine-hemisphere", params(None, TILTED), true),
    ];
    // The lobe samplers at moderate lobes (f32 included: the textbook forms keep enough
    // digits there); the extremes are tests/lobe_histograms.rs's and the unit tests'.
    for (name, param, value, axis) in [
        ("vmf", Param::Kappa, 30.0, TILTED),
        ("vmf-naive", Param::Kappa, 30.0, Z_AXIS),
        ("hg", Param::G, 0.5, TILTED),
        ("hg", Param::G, -0.7, Z_AXIS),
        ("hg-naive", Param::G, 0.5, Z_AXIS),
        ("ggx", Param::Alpha, 0.3, TILTED),
        ("ggx-naive", Param::Alpha, 0.3, Z_AXIS),
        ("phong", Param::Exponent, 20.0, TILTED),
        ("phong-naive", Param::Exponent, 20.0, Z_AXIS),
    ] {
        v.push((name, params(None, axis).with(param, value), true));
    }
    for (t, axis) in [(0.5, Z_AXIS), (0.5, TILTED), (PI, Z_AXIS), (1e-3, TILTED)] {
        v.push(("cone-versine", params(Some(t), axis), true));
        v.push(("cone-naive", params(Some(t), axis), t >= 0.5));
    }
    v
}

fn build(name: &str, p: &SamplerParams) -> Box<dyn Sampler> {
    samplers::build(name, p).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn catalog_is_complete_and_ordered() {
    let cat = samplers::catalog();
    let names: Vec<&str> = cat.iter().map(|e| e.name).collect();
    let mut unique = names.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(unique.len(), names.len(), "duplicate names");
    let mut seen_defect = false;
    let mut no_pdf = Vec::new();
    for e in &cat {
        let p = e.listing_params();
        let s = (e.build)(&p).unwrap();
        let info = s.info();
        assert_eq!(info.name, e.name);
        let defect = info.defect.is_some();
        assert!(!seen_defect || defect, "{}: correct after a defect", e.name);
        seen_defect |= defect;
        assert_eq!(
            defect,
            e.name.starts_with("mutant:") || e.name == "lat-long-naive"
        );
        if defect {
            assert!(
                info.true_density.is_some(),
                "{}: say what it samples",
                e.name
            );
        }
        if s.pdf([0.0, 0.6, 0.8]).is_none() {
            no_pdf.push(e.name);
        }
        if let Some(needed) = e.needs() {
            let err = (e.build)(&SamplerParams::default())
                .err()
                .unwrap()
                .to_string();
            assert!(err.contains(needed.name()), "{}: {err}", e.name);
        }
        for needed in e.needs_all() {
            let mut partial = p;
            partial.set(needed, None);
            let err = (e.build)(&partial).err().unwrap().to_string();
            assert!(err.contains(needed.name()), "{}: {err}", e.name);
        }
        for other in Param::ALL.into_iter().filter(|&o| !e.takes_param(o)) {
            let err = (e.build)(&p.with(other, valid_value(other)))
                .err()
                .unwrap_or_else(|| panic!("{} took {}", e.name, other.name()))
                .to_string();
            assert!(
                err.contains(&format!("takes no {}", other.name())),
                "{}: {err}",
                e.name
            );
        }
    }
    assert!(cat.len() >= 19);
    no_pdf.sort();
    assert_eq!(
        no_pdf,
        [
            "mutant:cone-naive-f32",
            "mutant:non-unit",
            "mutant:shared-uniform",
            "mutant:vmf-naive-f32"
        ]
    );
    let e = samplers::build("marsagla", &SamplerParams::default())
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("did you mean 'marsaglia'"), "{e}");
    assert!(samplers::build("cone-versine", &params(Some(1e-9), Z_AXIS)).is_err());
    assert!(samplers::build("cone-naive", &params(Some(3.5), Z_AXIS)).is_err());
    assert!(samplers::build("cone-naive", &params(Some(0.1), [0.0, 0.0, 0.0])).is_err());
    assert!(samplers::build("hemisphere", &params(None, [f64::NAN, 0.0, 1.0])).is_err());
    assert!(samplers::build("marsaglia", &params(None, TILTED)).is_err());
}

/// Tolerance on `|norm - 1|`: 8 units of round-off of the type.
const NORM_TOL_F64: f64 = 8.0 * f64::EPSILON / 2.0;
const NORM_TOL_F32: f64 = 8.0 * f32::EPSILON as f64 / 2.0;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]
    #[test]
    fn correct_samplers_give_unit_vectors(seed in any::<u64>()) {
        for (name, p, _) in correct_configs() {
            let s = build(name, &p);
            let mut rng = chunk_rng(seed, stream_id(name), 0);
            for _ in 0..64 {
                let a = s.sample_f64(&mut rng);
                prop_assert!((norm(a) - 1.0).abs() <= NORM_TOL_F64, "{} f64 {:?}", name, a);
                let b = to_f64(s.sample_f32(&mut rng));
                prop_assert!((norm(b) - 1.0).abs() <= NORM_TOL_F32, "{} f32 {:?}", name, b);
            }
        }
    }
}

#[test]
fn samples_lie_in_the_support_where_the_pdf_is_positive() {
    for (name, p, f32_ok) in correct_configs() {
        let s = build(name, &p);
        let target = s.info().claims.clone();
        let hm = target.support_versine();
        let mut rng = chunk_rng(11, stream_id(name), 0);
        for _ in 0..2000 {
            let a = s.sample_f64(&mut rng);
            assert!(target.in_support(a, 1e-12 * hm), "{name} {p:?} f64 {a:?}");
            let pa = s.pdf(a).unwrap();
            assert!(pa.is_finite() && pa >= 0.0, "{name}: pdf {pa}");
            let b = normalize(to_f64(s.sample_f32(&mut rng)));
            if f32_ok {
                assert!(target.in_support(b, 4e-6 * hm), "{name} {p:?} f32 {b:?}");
            }
            assert!(s.pdf(b).unwrap() >= 0.0);
        }
        // And the pdf at directions nobody sampled: non-negative and finite off the axis.
        for k in 0..200 {
            let w = normalize([
                (k as f64).sin(),
                (k as f64 * 1.7).cos(),
                (k as f64 * 0.3).sin(),
            ]);
            let q = s.pdf(w).unwrap();
            assert!(q.is_finite() && q >= 0.0, "{name}: pdf({w:?}) = {q}");
        }
    }
}

/// `E t`, `E t^2` of `t = dot(omega, axis)` under a target.
fn axial_moments(t: &Target) -> (f64, f64) {
    match t {
        Target::UniformSphere => (0.0, 1.0 / 3.0),
        Target::UniformHemisphere { .. } => (0.5, 1.0 / 3.0),
        Target::CosineHemisphere { .. } => (2.0 / 3.0, 0.5),
        Target::Cap { .. } => {
            let h = t.support_versine();
            (1.0 - h / 2.0, 1.0 - h + h * h / 3.0)
        }
        Target::Lobe { lobe, .. } => {
            // By quadrature of the pdf in the versine about the axis of the lobe's mass
            // (`axis()`), broken at the lobe's quantiles.
            let lobe = lobe.canonical().1;
            let mut points = vec![0.0];
            points.extend([0.25, 0.5, 0.75, 0.9, 0.99].map(|q: f64| lobe.versine_of(q)));
            points.push(lobe.support_versine());
            let m = |k: i32| {
                hatbox::stats::quadrature::integrate(
                    |h| TAU * lobe.pdf_versine(h) * (1.0 - h).powi(k),
                    &points,
                    1e-14,
                    4096,
                )
                .value
            };
            (m(1), m(2))
        }
        Target::Density { .. } => unreachable!("no catalog sampler claims a pdf-only density"),
    }
}

/// Compares the sample mean of `x` with `mean`, at 6 standard errors of a variable of
/// variance `var`.
fn assert_mean(what: &str, xs: &[f64], mean: f64, var: f64) {
    let n = xs.len() as f64;
    let m = xs.iter().sum::<f64>() / n;
    let tol = 6.0 * (var / n).sqrt();
    assert!(
        (m - mean).abs() <= tol,
        "{what}: mean {m} vs {mean}, tolerance {tol:e}"
    );
}

#[test]
fn moments_match_the_claimed_target() {
    let n = 100_000;
    for (name, p, f32_ok) in correct_configs() {
        let s = build(name, &p);
        let target = s.info().claims.clone();
        let axis = target.axis();
        let (et, et2) = axial_moments(&target);
        for prec in ["f64", "f32"] {
            if prec == "f32" && !f32_ok {
                continue;
            }
            let mut rng = chunk_rng(21, stream_id(name), prec.len() as u64);
            let dirs: Vec<Vec3<f64>> = (0..n)
                .map(|_| match prec {
                    "f64" => s.sample_f64(&mut rng),
                    _ => to_f64(s.sample_f32(&mut rng)),
                })
                .collect();
            let what = |m: &str| format!("{name} {p:?} {prec} {m}");
            // Own coordinates: w ~ U(0,1) (mean 1/2, var 1/12; w^2 mean 1/3, var 4/45),
            // phi ~ U(0, 2 pi) (cos, sin: mean 0, var 1/2).
            let own: Vec<(f64, f64)> = dirs.iter().map(|&d| target.own_coordinates(d)).collect();
            let w: Vec<f64> = own.iter().map(|o| o.0).collect();
            assert_mean(&what("w"), &w, 0.5, 1.0 / 12.0);
            let w2: Vec<f64> = w.iter().map(|x| x * x).collect();
            assert_mean(&what("w^2"), &w2, 1.0 / 3.0, 4.0 / 45.0);
            let c: Vec<f64> = own.iter().map(|o| o.1.cos()).collect();
            assert_mean(&what("cos phi"), &c, 0.0, 0.5);
            let sn: Vec<f64> = own.iter().map(|o| o.1.sin()).collect();
            assert_mean(&what("sin phi"), &sn, 0.0, 0.5);
            // World components: E omega = E t a; E omega_i^2 = E t^2 a_i^2 + (1 - E t^2)(1 - a_i^2)/2.
            for i in 0..3 {
                let xi: Vec<f64> = dirs.iter().map(|d| d[i]).collect();
                let second =
                    et2 * axis[i] * axis[i] + (1.0 - et2) * (1.0 - axis[i] * axis[i]) / 2.0;
                let var = second - (et * axis[i]).powi(2);
                assert_mean(
                    &what(&format!("omega_{i}")),
                    &xi,
                    et * axis[i],
                    var.max(1e-300),
                );
            }
            let t: Vec<f64> = dirs.iter().map(|&d| dot(d, axis)).collect();
            let var_t = et2 - et * et;
            if var_t > 1e-6 {
                assert_mean(&what("t"), &t, et, var_t);
            }
        }
    }
}

/// Tanh-sinh (double-exponential) quadrature of `f` over [a, b] (Takahasi and Mori, "Double
/// exponential formulas for numerical integration", Publ. RIMS 9, 1974): exact to round-off
/// for analytic integrands and for endpoint singularities like `x^-0.02`, with step `1/32`.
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
        // Distance from the nearer endpoint, 1 - |tanh s| = 2 / (1 + e^{2|s|}), computed
        // without cancellation.
        let d = half * 2.0 / (1.0 + (2.0 * s.abs()).exp());
        let x = if s < 0.0 { a + d } else { b - d };
        if x <= a || x >= b {
            continue;
        }
        sum += w * f(x);
    }
    sum * h
}

/// `int int pdf(omega(theta, phi)) sin(theta) dtheta dphi` about `axis`, over the rectangles
/// cut by the given breakpoints (where the pdf is smooth inside each).
fn integrate_polar(s: &dyn Sampler, axis: Vec3<f64>, thetas: &[f64], phis: &[f64]) -> f64 {
    let f = hatbox::geometry::frame_from_axis(axis);
    let mut total = 0.0;
    for tw in thetas.windows(2) {
        for pw in phis.windows(2) {
            total += tanh_sinh(tw[0], tw[1], &mut |theta| {
                let (st, ct) = theta.sin_cos();
                tanh_sinh(pw[0], pw[1], &mut |phi| {
                    let local = [st * phi.cos(), st * phi.sin(), ct];
                    let w = hatbox::geometry::from_frame(&f, local);
                    s.pdf(w).unwrap() * st
                })
            });
        }
    }
    total
}

/// Per cube face, `int pdf(p / |p|) |p|^-3 ds dt` over the face `p = (s, t, +-1)` and its
/// permutations: smooth there even where the polar integrand has kinks (the cube's edges).
fn integrate_cube_faces(s: &dyn Sampler) -> f64 {
    let mut total = 0.0;
    for axis in 0..3 {
        for sign in [-1.0, 1.0] {
            total += tanh_sinh(-1.0, 1.0, &mut |a| {
                tanh_sinh(-1.0, 1.0, &mut |b| {
                    let mut p = [0.0; 3];
                    p[axis] = sign;
                    p[(axis + 1) % 3] = a;
                    p[(axis + 2) % 3] = b;
                    let r = norm(p);
                    s.pdf(scale(p, 1.0 / r)).unwrap() / (r * r * r)
                })
            });
        }
    }
    total
}

#[test]
fn every_pdf_integrates_to_one() {
    let theta_of_versine = |h: f64| 2.0 * (0.5 * h).sqrt().asin();
    let mut cases: Vec<(String, SamplerParams)> = Vec::new();
    for e in samplers::catalog() {
        if e.takes() == Some(Param::ThetaMax) {
            // About a tilted axis, directions within 1e-16 of the axis round onto it, where
            // the theta-uniform mutant's pdf is (truly) infinite: integrate that one about z.
            let axes: &[Vec3<f64>] = if e.name == "mutant:cone-theta-uniform" {
                &[Z_AXIS]
            } else {
                &[Z_AXIS, TILTED]
            };
            for t in [0.5, 1e-6, PI] {
                for &axis in axes {
                    cases.push((e.name.to_string(), params(Some(t), axis)));
                }
            }
        } else if e.takes_param(Param::ThetaI) {
            // GGX visible normals (no axis): their pdf is the target's, or for the mutant the
            // ggx lobe's, at a few incidences.
            for (alpha, theta_i) in [(0.3, 0.0), (0.3, 1.2), (0.05, 0.7), (1.0, 1.5)] {
                let p = SamplerParams::default()
                    .with(Param::Alpha, alpha)
                    .with(Param::ThetaI, theta_i);
                cases.push((e.name.to_string(), p));
            }
        } else if let Some((param, value)) = e.listing_value() {
            // A lobe sampler: its listing lobe about z and a tilted axis, and for g the
            // backward lobe too.
            for axis in [Z_AXIS, TILTED] {
                let mut p = e.listing_params().with(param, value);
                p.axis = axis;
                cases.push((e.name.to_string(), p));
            }
            if param == Param::G {
                cases.push((e.name.to_string(), e.listing_params().with(param, -value)));
            }
        } else {
            cases.push((e.name.to_string(), SamplerParams::default()));
            if matches!(e.name, "hemisphere" | "cosine-hemisphere") {
                cases.push((e.name.to_string(), params(None, TILTED)));
            }
        }
    }
    let mut integrated = 0;
    for (name, p) in &cases {
        let s = build(name, p);
        if s.pdf(Z_AXIS).is_none() {
            continue;
        }
        let t = p.theta_max.unwrap_or(PI);
        let full = [0.0, PI];
        let turn = [0.0, TAU];
        let total = if name.as_str() == "ggx-reflected" {
            // Reflected directions fill the cap wi_z > -cos theta_o (a jump at its edge), their
            // lobe about the mirror direction (theta_o, phi = pi): integrate about +z, split at
            // the edge and on grids closing in on the mirror direction.
            let theta_o = p.theta_i.unwrap();
            let mut th = vec![0.0, PI - theta_o, PI];
            let mut ph = vec![0.0, PI, TAU];
            for k in -8..=6 {
                let d = 0.3 * 10f64.powf(k as f64 / 4.0);
                th.extend([theta_o - d, theta_o + d]);
                ph.extend([PI - d, PI + d]);
            }
            for v in [&mut th, &mut ph] {
                let top = if v.contains(&TAU) { TAU } else { PI - theta_o };
                v.retain(|&t| (0.0..=top).contains(&t));
                v.sort_by(f64::total_cmp);
                v.dedup();
            }
            integrate_polar(s.as_ref(), Z_AXIS, &th, &ph)
        } else if let Some(theta_i) = p.theta_i {
            // The kink of the visible normals, wi . h = 0, runs from theta = pi/2 - theta_i to
            // the horizon at the azimuths cos phi = -cot theta_i cot theta: integrate over phi
            // split there, and over theta split at the kink's start and on a geometric grid
            // toward the pole (where the narrow lobes put their mass).
            let alpha = p.alpha.unwrap();
            let mut th = vec![0.0, FRAC_PI_2, FRAC_PI_2 - theta_i];
            for k in -8..=0 {
                th.push(alpha * 10f64.powf(k as f64 / 2.0));
            }
            th.retain(|&t| (0.0..=FRAC_PI_2).contains(&t));
            th.sort_by(f64::total_cmp);
            th.dedup();
            let f = hatbox::geometry::frame_from_axis(Z_AXIS);
            let mut total = 0.0;
            for tw in th.windows(2) {
                total += tanh_sinh(tw[0], tw[1], &mut |theta| {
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
                                let w = hatbox::geometry::from_frame(
                                    &f,
                                    [st * phi.cos(), st * phi.sin(), ct],
                                );
                                s.pdf(w).unwrap() * st
                            })
                        })
                        .sum::<f64>()
                });
            }
            total
        } else if let Some(lobe) = s.info().claims.lobe() {
            // Breaks at the claimed lobe's quantiles and on a geometric grid of angles from
            // both poles, so that the narrow (and, for a mutant, other) lobe is resolved.
            let mut th = vec![0.0, FRAC_PI_2, PI];
            for q in [0.1f64, 0.25, 0.5, 0.75, 0.9, 0.99, 0.999] {
                th.push(theta_of_versine(lobe.canonical().1.versine_of(q)));
            }
            for k in -8..=0 {
                let a = 10f64.powf(k as f64 / 2.0);
                th.extend([a, PI - a]);
            }
            th.sort_by(f64::total_cmp);
            th.dedup();
            integrate_polar(s.as_ref(), s.info().claims.axis(), &th, &turn)
        } else {
            match name.as_str() {
                "mutant:cube-no-rejection" => integrate_cube_faces(s.as_ref()),
                "hemisphere" | "cosine-hemisphere" | "mutant:hemisphere-only" => {
                    integrate_polar(s.as_ref(), p.axis, &[0.0, FRAC_PI_2, PI], &turn)
                }
                "mutant:phi-short" => {
                    integrate_polar(s.as_ref(), Z_AXIS, &full, &[0.0, 0.99 * TAU, TAU])
                }
                "cone-naive" | "cone-versine" | "mutant:cone-theta-uniform" => {
                    let mut th = vec![0.0, t, PI];
                    th.dedup();
                    integrate_polar(s.as_ref(), p.axis, &th, &turn)
                }
                "mutant:cone-naive-f32" => {
                    let h = 1.0 - (t.cos() as f32) as f64;
                    let mut th = vec![0.0, theta_of_versine(h), PI];
                    th.dedup();
                    integrate_polar(s.as_ref(), p.axis, &th, &turn)
                }
                _ => integrate_polar(s.as_ref(), Z_AXIS, &full, &turn),
            }
        };
        assert!((total - 1.0).abs() < 1e-9, "{name} {p:?}: integral {total}");
        integrated += 1;
    }
    assert!(integrated >= 30, "only {integrated} pdfs integrated");
}

#[test]
fn map_based_pdfs_are_the_inverse_area_element() {
    let mut checked = Vec::new();
    for e in samplers::catalog() {
        if e.needs().is_some() {
            continue;
        }
        let s = (e.build)(&SamplerParams::default()).unwrap();
        let Some(map_name) = s.info().map else {
            continue;
        };
        let map = maps::by_name(map_name).unwrap();
        let mut rng = chunk_rng(31, stream_id(e.name), 0);
        let mut uv: Vec<(f64, f64)> = (0..5000)
            .map(|_| (uniform_f64(&mut rng), uniform_f64(&mut rng)))
            .collect();
        uv.extend([(0.5, 0.5), (0.0, 0.25), (0.999, 0.001), (0.3, 0.999)]);
        for (u, v) in uv {
            let w = s.warp_f64(&[u, v]).unwrap();
            if e.name == EqualAreaCylindricalFast::NAME {
                // Its own sincos: within 1.91e-16 of sin/cos 2 pi u, libm's within 1 ulp of
                // sin/cos of the rounded TAU u; 4e-15 covers both (see its module tests).
                let f = map.forward_f64(u, v);
                assert!(
                    (0..3).all(|k| (w[k] - f[k]).abs() < 4e-15),
                    "{}: {w:?} is not its map's forward {f:?}",
                    e.name
                );
            } else {
                assert_eq!(
                    w,
                    map.forward_f64(u, v),
                    "{}: not its map's forward",
                    e.name
                );
            }
            let ratio = s.pdf(w).unwrap() * map.area_element(u, v);
            assert!(
                (ratio - 1.0).abs() < 1e-9,
                "{} at ({u}, {v}): {ratio}",
                e.name
            );
        }
        checked.push(e.name);
    }
    checked.sort();
    assert_eq!(
        checked,
        [
            "equal-area-cylindrical",
            "equal-area-cylindrical-fast",
            "equal-area-octahedral",
            "lat-long-naive"
        ]
    );
}

#[test]
fn naive_f32_cone_mutant_collapses_at_1e_4() {
    let s = build("mutant:cone-naive-f32", &SamplerParams::default());
    assert_eq!(
        s.info().claims,
        Target::Cap {
            axis: Z_AXIS,
            theta_max: 1e-4
        }
    );
    assert!(s.pdf(Z_AXIS).is_none());
    let mut rng = chunk_rng(41, 0, 0);
    for _ in 0..10_000 {
        assert_eq!(s.sample_f32(&mut rng), [0.0, 0.0, 1.0]);
        assert_eq!(s.sample_f64(&mut rng), [0.0, 0.0, 1.0]);
    }
    // The correct f32 cone at the same angle spreads over the cap.
    let v = build("cone-versine", &params(Some(1e-4), Z_AXIS));
    let max = (0..10_000)
        .map(|_| angle_between(to_f64(v.sample_f32(&mut rng)), Z_AXIS))
        .fold(0.0, f64::max);
    assert!(max > 0.99e-4 && max <= 1.0001e-4, "max polar angle {max}");
    // At a wide cone the mutant is an f32 cap again, and has a pdf.
    let wide = build("mutant:cone-naive-f32", &params(Some(0.5), Z_AXIS));
    assert!(wide.pdf(Z_AXIS).is_some());
    assert!(angle_between(wide.sample_f64(&mut rng), Z_AXIS) > 0.0);
}

#[test]
fn mutants_show_their_bugs() {
    let d = SamplerParams::default();
    let mut rng = chunk_rng(51, 0, 0);
    let hemi = build("mutant:hemisphere-only", &d);
    let short = build("mutant:phi-short", &d);
    let non_unit = build("mutant:non-unit", &d);
    let spiral = build("mutant:shared-uniform", &d);
    let mut min_norm: f64 = 1.0;
    for _ in 0..10_000 {
        assert!(hemi.sample_f64(&mut rng)[2] >= 0.0);
        let w = short.sample_f64(&mut rng);
        let mut phi = w[1].atan2(w[0]);
        if phi < 0.0 {
            phi += TAU;
        }
        assert!(phi < 0.99 * TAU + 1e-12, "phi {phi}");
        min_norm = min_norm.min(norm(non_unit.sample_f64(&mut rng)));
        // The spiral: every sample is forward(t, t) for t = (z + 1) / 2.
        let p = spiral.sample_f64(&mut rng);
        let t = 0.5 * (p[2] + 1.0);
        let q = maps::EqualAreaCylindrical::forward(t, t);
        assert!(angle_between(p, q) < 1e-6);
    }
    assert!(
        (min_norm - 0.75f64.sqrt()).abs() < 1e-3,
        "min norm {min_norm}"
    );
}
