//! The importance samplers and the checks of the `envmap` check kind.

use super::*;

#[test]
fn samplers_follow_the_map_density_and_the_defect_does_not() {
    // Cells 36 x 18 against a 64 x 32 checkerboard-plus-sun: no cell edge lines up with
    // texel edges except phi = 0. Correct samplers: p-values are U(0,1) under H0, so the
    // fixed-seed threshold 1e-4 fails with probability 1e-4. The defect oversamples the
    // polar rows by 1/sin(theta) (a factor 20 in the first row): its statistic is huge.
    let grid = ZoneGrid {
        n_phi: 36,
        n_theta: 18,
    };
    let n = 300_000;
    let scene = Scene::checkerboard();
    for kind in [
        EnvSamplerKind::EqualAreaCylindrical,
        EnvSamplerKind::LatLongSin,
        EnvSamplerKind::LatLongNoSin,
    ] {
        let map = scene
            .to_map(kind.parametrization().unwrap(), 64, 32)
            .unwrap();
        let p: Vec<f64> = map_probabilities_of_zone_sectors(&map, &grid.sectors()).unwrap();
        assert!((p.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        for method in [SamplingMethod::BinarySearch, SamplingMethod::Alias] {
            let s = build_sampler(kind, &map, method).unwrap();
            // The sampler's own exact probabilities agree with the map's where they should.
            let own: Vec<f64> = (0..grid.len())
                .map(|c| s.probability_of_zone_sector(&grid.sector(c)).unwrap())
                .collect();
            let max_dev = own
                .iter()
                .zip(&p)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            let pv_map = chi_square_p(&counts(s.as_ref(), &grid, n, 5), &p);
            let pv_own = chi_square_p(&counts(s.as_ref(), &grid, n, 5), &own);
            match kind {
                EnvSamplerKind::LatLongNoSin => {
                    assert!(
                        pv_map < 1e-12 && max_dev > 1e-3,
                        "defect not seen: p = {pv_map}"
                    )
                }
                // Exactly the map's density.
                EnvSamplerKind::EqualAreaCylindrical => {
                    assert!(
                        pv_map > 1e-4 && max_dev < 1e-12,
                        "{method:?}: p = {pv_map}, dev {max_dev}"
                    )
                }
                // Texel probabilities are the map's, but within a texel it is uniform in
                // theta, not in z: a cell edge cutting texel row 1 (theta in [pi/32, pi/16])
                // at pi/18 splits it 0.78 : 0.22 instead of 0.72 : 0.28, a deviation of
                // about 2e-5 in a cell. It matches its own density exactly.
                _ => {
                    assert!(pv_own > 1e-4, "{method:?}: p = {pv_own}");
                    assert!(max_dev > 1e-6 && max_dev < 1e-4, "dev {max_dev}");
                }
            }
        }
    }
    // The octahedral sampler, against the map's exact cell probabilities (polygon overlaps),
    // and the subdivision estimate of its own probabilities against those.
    let map = scene.to_map(OCT, 48, 48).unwrap();
    let p: Vec<f64> = map_probabilities_of_zone_sectors(&map, &grid.sectors()).unwrap();
    assert!((p.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    for method in [SamplingMethod::BinarySearch, SamplingMethod::Alias] {
        let s = build_sampler(EnvSamplerKind::EqualAreaOctahedral, &map, method).unwrap();
        let own: Vec<f64> = (0..grid.len())
            .map(|c| s.probability_of_zone_sector(&grid.sector(c)).unwrap())
            .collect();
        let max_dev = own
            .iter()
            .zip(&p)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(max_dev < 1e-12, "{max_dev}");
        let pv = chi_square_p(&counts(s.as_ref(), &grid, n, 6), &p);
        assert!(pv > 1e-4, "octahedral {method:?} p = {pv}");
        let cp = cell_probabilities_by_subdivision(s.as_ref(), &grid, 600).unwrap();
        let dev =
            cp.p.iter()
                .zip(&p)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
        // The estimate is of the right size: within a factor 3 of the true error, or tiny.
        assert!(
            dev < 3.0 * cp.max_abs_error + 1e-7,
            "{dev} vs {}",
            cp.max_abs_error
        );
    }
}

#[test]
fn returned_pdf_equals_evaluated_pdf_and_integrates_to_one() {
    for (s, _) in all_samplers(&Scene::sun_and_sky(), 128, 64) {
        let c = pdf_consistency(s.as_ref(), 100_000, 3);
        assert!(
            c.max_rel_diff < 1e-12 && c.bad_pdf == 0,
            "{}: {c:?}",
            s.info().name
        );
        let i = pdf_integral(s.as_ref(), 1024, 512);
        if let Some(own) = i.own_grid {
            assert!((own - 1.0).abs() < 1e-12, "{}: {own}", s.info().name);
        }
        // The independent grid: error at most (max pdf) x (solid angle of cells cut by texel
        // edges, here about 4 pi (W/1024 + H/512) = 4 pi / 4) plus, for lat-long, the 1/sin
        // pole singularity; checked on the smooth sky below.
        assert!(i.sphere_grid.is_finite());
    }
    for (s, _) in all_samplers(&Scene::gradient_sky(), 32, 16) {
        if s.info().parametrization.is_some_and(|p| p.is_equal_area())
            || s.info().parametrization.is_none()
        {
            // pdf within [0.5, 1.5] / (4 pi); jumps between texels <= 1/16 of that; cut cells
            // 1/16 of the sphere: error <= 1/256.
            let i = pdf_integral(s.as_ref(), 512, 256);
            assert!(
                (i.sphere_grid - 1.0).abs() < 4e-3,
                "{}: {}",
                s.info().name,
                i.sphere_grid
            );
        }
    }
}

#[test]
fn equal_area_samplers_have_zero_variance_on_their_own_map() {
    // Dynamic range 1e12: checkerboard of 1e6 and 1e-6 with the sun.
    let scene = Scene::Checkerboard {
        cells_phi: 8,
        cells_theta: 4,
        bright: 1e6,
        dark: 1e-6,
    };
    for (s, map) in all_samplers(&scene, 64, 32) {
        let z = zero_variance(s.as_ref(), &map, 50_000, 9);
        match s.info().kind {
            EnvSamplerKind::EqualAreaCylindrical | EnvSamplerKind::EqualAreaOctahedral => {
                assert!(z.rel_spread < 1e-12, "{}: {z:?}", s.info().name)
            }
            // Uniform in theta within a texel: L / pdf varies as sin(theta) / sin(theta_j).
            EnvSamplerKind::LatLongSin => assert!(z.rel_spread > 1e-3 && z.rel_std < 0.1, "{z:?}"),
            _ => assert!(z.rel_spread > 1e-3),
        }
        assert!(rel(z.mean, z.power) < 0.05 || s.info().kind == EnvSamplerKind::UniformSphere);
    }
}

#[test]
fn single_lit_texels_are_the_only_ones_sampled() {
    for kind in [
        EnvSamplerKind::EqualAreaCylindrical,
        EnvSamplerKind::LatLongSin,
        EnvSamplerKind::EqualAreaOctahedral,
        EnvSamplerKind::LatLongNoSin,
    ] {
        let p = kind.parametrization().unwrap();
        let sizes: &[(usize, usize)] = if p == OCT {
            &[(32, 32), (1, 1), (2, 1)]
        } else {
            &[(64, 32), (1, 1), (2, 1)]
        };
        for &(w, h) in sizes {
            for at in [LitTexelAt::Seam, LitTexelAt::PoleRow, LitTexelAt::Middle] {
                let scene = Scene::lit_texel(p, w, h, at);
                let map = scene.to_map(p, w, h).unwrap();
                let t = at.resolve(p, w, h);
                for method in [SamplingMethod::BinarySearch, SamplingMethod::Alias] {
                    let s = build_sampler(kind, &map, method).unwrap();
                    let c = lit_texel(s.as_ref(), &map, t, 20_000, 4);
                    assert_eq!(c.outside, 0, "{} {w}x{h} {at:?}: {c:?}", kind.name());
                    let z = zero_variance(s.as_ref(), &map, 2000, 1);
                    assert!(z.mean.is_finite() && z.mean > 0.0);
                }
            }
        }
    }
}

#[test]
fn f32_samples_are_unit_with_positive_pdf() {
    for (s, _) in all_samplers(&Scene::sun_and_sky(), 64, 32) {
        let mut rng = hatbox::rng::chunk_rng(2, 0, 0);
        for _ in 0..20_000 {
            let (d, p) = s.sample_with_pdf_f32(&mut rng);
            assert!(
                (norm(d) - 1.0).abs() < 1e-6 && p.is_finite() && p > 0.0,
                "{}: {d:?} {p}",
                s.info().name
            );
        }
    }
}

#[test]
fn importance_sampling_beats_uniform_on_the_sun() {
    // Variance only (no timing): on sun-and-sky the texel samplers' MSE is orders of magnitude
    // below the uniform baseline's, and every estimate is unbiased within 5 standard errors.
    let scene = Scene::sun_and_sky();
    let Scene::SunAndSky {
        half_angle,
        sun_radiance,
        ..
    } = scene
    else {
        unreachable!()
    };
    let (n, repeats) = (2000u64, 40u64);
    let mut mse = std::collections::HashMap::new();
    for (s, _) in all_samplers(&scene, 256, 128) {
        if s.info().method == Some(SamplingMethod::BinarySearch)
            || s.info().parametrization.is_none()
        {
            continue;
        }
        let r = error_vs_time(
            s.as_ref(),
            Integrand::Scene(&scene),
            Integral::TotalPower,
            n,
            repeats,
            1,
        )
        .unwrap();
        let se = r.rmse / (repeats as f64).sqrt();
        assert!(
            r.bias.abs() < 5.0 * se + 1e-9 * r.exact,
            "{}: {r:?}",
            r.sampler
        );
        mse.insert(s.info().kind, r.rmse * r.rmse);
    }
    // The uniform baseline rarely sees the sun (probability 5e-6 a sample), so its sample
    // variance is no measure; its exact variance is 4 pi int L^2 - P^2 >= 4 pi L_sun^2
    // Omega_sun - P^2.
    let p = scene.integral(Integral::TotalPower).unwrap();
    let omega_sun = TAU * hatbox::targets::one_minus_cos(half_angle);
    let uni = (4.0 * PI * sun_radiance * sun_radiance * omega_sun - p * p) / n as f64;
    for k in [
        EnvSamplerKind::EqualAreaCylindrical,
        EnvSamplerKind::LatLongSin,
        EnvSamplerKind::EqualAreaOctahedral,
    ] {
        assert!(mse[&k] < uni / 1e4, "{k:?}: {} vs {uni}", mse[&k]);
    }
}

#[test]
fn variance_by_quadrature_matches_sample_variance() {
    // On a smooth sky the sample variance of 400k single-sample estimates is a good measure:
    // its relative standard error is about sqrt((kurtosis - 1) / n) < 1% here.
    use hatbox::envmap::efficiency::variance_by_quadrature;
    let scene = Scene::GradientSky { a: 1.0, b: 0.9 };
    for kind in [
        EnvSamplerKind::EqualAreaCylindrical,
        EnvSamplerKind::LatLongSin,
        EnvSamplerKind::LatLongNoSin,
    ] {
        let map = scene
            .to_map(kind.parametrization().unwrap(), 16, 8)
            .unwrap();
        let s = build_sampler(kind, &map, SamplingMethod::Alias).unwrap();
        let integral = Integral::Irradiance {
            normal: [1.0, 0.0, 0.0],
        };
        let q = variance_by_quadrature(s.as_ref(), &scene, integral).unwrap();
        let mut rng = hatbox::rng::chunk_rng(3, 0, 0);
        let n = 400_000;
        let mut sq = 0.0;
        for _ in 0..n {
            let (d, p) = s.sample_with_pdf(&mut rng);
            let x = scene.radiance(d) * integral.weight(d) / p - q.exact;
            sq += x * x;
        }
        let mc = sq / n as f64;
        assert!(
            rel(q.variance_per_sample, mc) < 0.03,
            "{}: {} vs {mc}",
            kind.name(),
            q.variance_per_sample
        );
    }
}

#[test]
fn variances_by_quadrature_together_are_those_one_at_a_time() {
    // One pass over the subtexels for several integrals gives each the bits of its own pass,
    // on the lat-long map (whose Jacobian varies) with the sun's finer subtexels, and an
    // integral without a known value stays without a figure.
    use hatbox::envmap::efficiency::{variance_by_quadrature, variances_by_quadrature};
    let scene = Scene::sun_and_sky();
    let map = scene.to_map(Parametrization::LatLong, 64, 32).unwrap();
    let s = build_sampler(EnvSamplerKind::LatLongSin, &map, SamplingMethod::Alias).unwrap();
    let tilted = 1.0 / 3f64.sqrt();
    let integrals = [
        Integral::TotalPower,
        Integral::Irradiance {
            normal: [0.0, 0.0, 1.0],
        },
        Integral::Irradiance {
            normal: [tilted, tilted, tilted],
        },
        Integral::Irradiance {
            normal: [1.0, 0.0, 0.0],
        },
    ];
    let together = variances_by_quadrature(s.as_ref(), &scene, &integrals);
    assert_eq!(together.len(), integrals.len());
    for (q, &integral) in together.iter().zip(&integrals) {
        let alone = variance_by_quadrature(s.as_ref(), &scene, integral);
        assert_eq!(
            q.is_some(),
            scene.integral(integral).is_some(),
            "{integral:?}"
        );
        let bits = |q: &Option<hatbox::envmap::efficiency::QuadratureVariance>| {
            q.as_ref()
                .map(|q| (q.exact.to_bits(), q.variance_per_sample.to_bits()))
        };
        assert_eq!(bits(q), bits(&alone), "{integral:?}");
    }
}

#[test]
fn variances_by_quadrature_do_not_depend_on_the_table_method() {
    // The suite shares one sun-position study between units that differ only in the table
    // method: the quadrature reads the texels' pdf, which binary search and alias tables
    // must give bit for bit.
    use hatbox::envmap::efficiency::variances_by_quadrature;
    let scene = Scene::sun_and_sky();
    let integrals = [
        Integral::TotalPower,
        Integral::Irradiance {
            normal: [0.0, 0.0, 1.0],
        },
    ];
    let bits = |s: &dyn hatbox::envmap::EnvSampler| -> Vec<Option<u64>> {
        variances_by_quadrature(s, &scene, &integrals)
            .iter()
            .map(|q| q.as_ref().map(|q| q.variance_per_sample.to_bits()))
            .collect()
    };
    for kind in [
        EnvSamplerKind::LatLongSin,
        EnvSamplerKind::EqualAreaCylindrical,
        EnvSamplerKind::EqualAreaOctahedral,
    ] {
        let p = kind.parametrization().unwrap();
        let map = scene.to_map(p, 64, 32).unwrap();
        let by_search = build_sampler(kind, &map, SamplingMethod::BinarySearch).unwrap();
        let by_alias = build_sampler(kind, &map, SamplingMethod::Alias).unwrap();
        let (a, b) = (bits(by_search.as_ref()), bits(by_alias.as_ref()));
        assert!(a.iter().all(Option::is_some), "{kind:?}");
        assert_eq!(a, b, "{kind:?}");
    }
}

#[test]
fn variance_by_quadrature_is_the_same_on_any_thread_count() {
    // The rows' sums are added in row order, so the figure keeps its bits however rayon
    // splits the rows (a parallel sum gave run-to-run differences in the last bits).
    use hatbox::envmap::efficiency::variance_by_quadrature;
    let scene = Scene::sun_and_sky();
    let map = scene
        .to_map(Parametrization::EqualAreaCylindrical, 256, 128)
        .unwrap();
    let s = build_sampler(
        EnvSamplerKind::EqualAreaCylindrical,
        &map,
        SamplingMethod::Alias,
    )
    .unwrap();
    let integral = Integral::TotalPower;
    let on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| variance_by_quadrature(s.as_ref(), &scene, integral).unwrap())
            .variance_per_sample
            .to_bits()
    };
    let one = on(1);
    for threads in [2, 3, 7] {
        assert_eq!(on(threads), one, "{threads} threads");
    }
}
