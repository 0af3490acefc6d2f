//! The figures of the report, measured on request (`cargo test --release --test envmap --
//! --ignored --nocapture`): the 8192 x 4096 build, and the efficiency study on the sun. They
//! print what they measure and assert only what does not depend on the machine's speed.

use super::*;
use hatbox::envmap::figures::{
    efficiency_study, measure_build, summarize, sun_positions, synthetic_rgb_map, StudyIntegrand,
};

#[test]
#[ignore]
fn large_map_8192x4096_build() {
    for (kind, p) in [
        (EnvSamplerKind::EqualAreaCylindrical, CYL),
        (EnvSamplerKind::LatLongSin, LL),
    ] {
        let t = std::time::Instant::now();
        let map = synthetic_rgb_map(p, 8192, 4096).unwrap();
        eprintln!(
            "{}: map made in {:.2} s",
            p.name(),
            t.elapsed().as_secs_f64()
        );
        for method in [SamplingMethod::BinarySearch, SamplingMethod::Alias] {
            let f = measure_build(kind, &map, method).unwrap();
            eprintln!(
                "{} {}: build {:.3} s, map {} MB, tables {} MB, peak RSS {} MB",
                f.sampler,
                method.name(),
                f.seconds,
                f.map_bytes >> 20,
                f.table_bytes >> 20,
                f.peak_rss_bytes.map_or(-1, |b| (b >> 20) as i64)
            );
            // ns per sample on the big table (cache misses included).
            let s = build_sampler(kind, &map, method).unwrap();
            let mut rng = hatbox::rng::chunk_rng(1, 0, 0);
            let n = 2_000_000;
            let t = std::time::Instant::now();
            let mut acc = 0.0;
            for _ in 0..n {
                acc += s.sample_with_pdf(&mut rng).1;
            }
            eprintln!(
                "   {:.1} ns/sample ({acc:.3e})",
                t.elapsed().as_secs_f64() * 1e9 / n as f64
            );
            let c = pdf_consistency(s.as_ref(), 100_000, 1);
            assert!(c.max_rel_diff < 1e-12, "{c:?}");
        }
    }
}

#[test]
#[ignore]
fn sun_and_sky_efficiency() {
    let scenes = sun_positions(8);
    for (integrand, integrals) in [
        (StudyIntegrand::Scene, Integral::standard_set()),
        (StudyIntegrand::OwnMap, vec![Integral::TotalPower]),
    ] {
        for method in [SamplingMethod::Alias, SamplingMethod::BinarySearch] {
            let rows = efficiency_study(
                &scenes,
                1 << 19,
                &integrals,
                integrand,
                10_000,
                64,
                method,
                7,
            )
            .unwrap();
            eprintln!(
                "integrand {integrand:?}, method {}, {} sun positions",
                method.name(),
                scenes.len()
            );
            eprintln!(
                "{:<32} {:<30} {:>12} {:>12} {:>10}",
                "sampler", "integral", "efficiency", "1/(MSE N)", "ns/sample"
            );
            for r in summarize(&rows) {
                eprintln!(
                    "{:<32} {:<30} {:>12.4e} {:>12.4e} {:>10.1}",
                    r.sampler,
                    r.integral,
                    r.efficiency,
                    r.inverse_variance_per_sample,
                    r.ns_per_sample
                );
            }
        }
    }
}

#[test]
#[ignore]
fn lat_long_sin_against_the_map_density_at_1e8() {
    // Cells cutting texel rows see lat-long-sin's within-texel density (uniform in theta)
    // differ from the map's (uniform in solid angle).
    use hatbox::stats::noncentrality::chi_square_noncentrality;
    for (scene, w, h) in [
        (Scene::checkerboard(), 64, 32),
        (Scene::sun_and_sky(), 1024, 512),
    ] {
        for (np, nt) in [(36, 18), (64, 32), (100, 50)] {
            let grid = ZoneGrid {
                n_phi: np,
                n_theta: nt,
            };
            let map = scene.to_map(LL, w, h).unwrap();
            let s = build_sampler(EnvSamplerKind::LatLongSin, &map, SamplingMethod::Alias).unwrap();
            let p: Vec<f64> = map_probabilities_of_zone_sectors(&map, &grid.sectors()).unwrap();
            let q: Vec<f64> = (0..grid.len())
                .map(|c| s.probability_of_zone_sector(&grid.sector(c)).unwrap())
                .collect();
            let lambda = chi_square_noncentrality(&q, &p, 1e8);
            eprintln!(
                "{} {w}x{h}, cells {np}x{nt}: lambda(1e8) = {lambda:.1}, sqrt(2 dof) = {:.1}",
                scene.name(),
                (2.0 * (np * nt) as f64).sqrt()
            );
        }
    }
}

#[test]
#[ignore]
fn sun_and_sky_variance_by_quadrature() {
    use hatbox::envmap::efficiency::variance_by_quadrature;
    // Relative variance per sample at 2^19 texels, each sun position, and the geometric mean.
    let scenes = sun_positions(8);
    let kinds = [
        EnvSamplerKind::EqualAreaCylindrical,
        EnvSamplerKind::LatLongSin,
        EnvSamplerKind::EqualAreaOctahedral,
        EnvSamplerKind::LatLongNoSin,
    ];
    for integral in Integral::standard_set() {
        let mut logs = vec![0.0f64; kinds.len()];
        let mut n = 0;
        for scene in &scenes {
            let mut line = String::new();
            let mut vals = Vec::new();
            for kind in kinds {
                let p = kind.parametrization().unwrap();
                let (w, h) = hatbox::envmap::resample::default_size(1 << 19, 1, p);
                let map = scene.to_map(p, w, h).unwrap();
                let s = build_sampler(kind, &map, SamplingMethod::Alias).unwrap();
                if let Some(v) = variance_by_quadrature(s.as_ref(), scene, integral) {
                    vals.push(v.rel_variance);
                    line += &format!(" {:.4e}", v.rel_variance);
                }
            }
            if vals.len() == kinds.len() {
                n += 1;
                for (l, v) in logs.iter_mut().zip(&vals) {
                    *l += v.ln();
                }
                let Scene::SunAndSky { sun, .. } = scene else {
                    unreachable!()
                };
                eprintln!("{} sun z {:.3}:{line}", integral.label(), sun[2]);
            }
        }
        let gm: Vec<String> = logs
            .iter()
            .map(|l| format!("{:.4e}", (l / n as f64).exp()))
            .collect();
        eprintln!(
            "{} geometric mean over {n} positions [cyl, lat-long-sin, oct, no-sin]: {}",
            integral.label(),
            gm.join(" ")
        );
    }
}
