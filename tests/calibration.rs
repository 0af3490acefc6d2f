//! Calibration: under a correct sampler that shares no code with the maps (three normalized
//! Gaussians, f64; for the lobe targets, textbook methods of their own), every test's p-values over 1000 repeats are uniform, and the number of
//! rejections at alpha = 0.01 lies in the 99.9% binomial interval; for the scan tests of the
//! most extreme cell, which are conservative by construction, the count lies at or below it.
//!
//! The thresholds come from the null distributions: the KS test of the 1000 p-values is held
//! to 1e-4 per test (16 exact tests, so the chance that any fails by bad luck is about 0.16%),
//! and the rejection count to the central 99.9% interval of Binomial(1000, 0.01).

use hatbox::checks::uniformity::{FamilySpec, UniformityFamily};
use hatbox::geometry::Vec3;
use hatbox::real::Precision;
use hatbox::rng::stream_id;
use hatbox::rng::{uniform_f64, HatRng};
use hatbox::samplers::{build, Sampler, SamplerInfo, SamplerParams, Uniforms};
use hatbox::stats::kolmogorov_smirnov::ks_uniform;
use hatbox::targets::Target;
use rayon::prelude::*;
use statrs::distribution::{Binomial, DiscreteCDF};
use std::collections::BTreeMap;

const REPEATS: u64 = 1000;
const N: u64 = 4096;

#[test]
fn p_values_are_uniform_under_a_correct_sampler() {
    let sampler = build("gaussian", &SamplerParams::default()).unwrap();
    assert_family_calibrated(Target::UniformSphere, sampler.as_ref());
}

/// Lobe samplers that share no code with the lobes' warps: each draws by a textbook method of
/// its own (a truncated exponential from `rand_distr`, rejection, the maximum of uniforms).
/// A direction from a generator, by one textbook method.
type Draw = fn(&mut HatRng) -> Vec3<f64>;

struct IndependentLobe {
    info: SamplerInfo,
    draw: Draw,
}

impl Sampler for IndependentLobe {
    fn info(&self) -> &SamplerInfo {
        &self.info
    }
    fn sample_f64(&self, rng: &mut HatRng) -> Vec3<f64> {
        (self.draw)(rng)
    }
    fn sample_f32(&self, _: &mut HatRng) -> Vec3<f32> {
        unreachable!("calibrated in f64")
    }
    fn pdf(&self, omega: Vec3<f64>) -> Option<f64> {
        Some(self.info.claims.pdf(omega))
    }
}

fn about_z(h: f64, rng: &mut HatRng) -> Vec3<f64> {
    let s = (h * (2.0 - h)).max(0.0).sqrt();
    let (sp, cp) = (std::f64::consts::TAU * uniform_f64(rng)).sin_cos();
    [s * cp, s * sp, 1.0 - h]
}

/// vMF kappa = 1e4: the versine is exponential with rate kappa, truncated at 2.
fn vmf_by_exponential(rng: &mut HatRng) -> Vec3<f64> {
    loop {
        let e: f64 = rand_distr::Distribution::sample(&rand_distr::Exp1, rng);
        let h = e / 1e4;
        if h <= 2.0 {
            return about_z(h, rng);
        }
    }
}

/// Phong n = 20: cos theta is the largest of 21 uniforms (its CDF is c^21).
fn phong_by_maximum(rng: &mut HatRng) -> Vec3<f64> {
    let c = (0..21).map(|_| uniform_f64(rng)).fold(0.0, f64::max);
    about_z(1.0 - c, rng)
}

/// HG g = 0.5 by rejection from the uniform sphere under its peak (1 + g) / (4 pi (1 - g)^2).
fn hg_by_rejection(rng: &mut HatRng) -> Vec3<f64> {
    let g: f64 = 0.5;
    loop {
        let z = 1.0 - 2.0 * uniform_f64(rng);
        let ratio = (1.0 - g) * (1.0 - g) * (1.0 - g) / (1.0 + g * g - 2.0 * g * z).powf(1.5);
        if uniform_f64(rng) < ratio {
            return about_z(1.0 - z, rng);
        }
    }
}

/// GGX normals alpha = 0.5 by rejection from the uniform hemisphere under the peak of
/// D cos theta, 1 / (pi alpha^2).
fn ggx_by_rejection(rng: &mut HatRng) -> Vec3<f64> {
    let a2: f64 = 0.25;
    loop {
        let c = uniform_f64(rng);
        let q = 1.0 + (a2 - 1.0) * c * c;
        // (D cos) / peak = a2^2 c / q^2.
        if uniform_f64(rng) < a2 * a2 * c / (q * q) {
            return about_z(1.0 - c, rng);
        }
    }
}

#[test]
fn p_values_are_uniform_under_correct_lobe_samplers() {
    let cases: [(&str, Draw); 4] = [
        ("vmf:10000", vmf_by_exponential),
        ("phong:20", phong_by_maximum),
        ("hg:0.5", hg_by_rejection),
        ("ggx:0.5", ggx_by_rejection),
    ];
    for (name, draw) in cases {
        let target = Target::parse(name, [0.0, 0.0, 1.0]).unwrap();
        let s = IndependentLobe {
            info: SamplerInfo {
                name: format!("independent {name}"),
                claims: target.clone(),
                true_density: None,
                defect: None,
                uniforms: Uniforms::Expected(2.0),
                map: None,
            },
            draw,
        };
        eprintln!("{name}:");
        assert_family_calibrated(target, &s);
    }
}

/// Every test of the default family on `target`, over [`REPEATS`] runs of [`N`] directions
/// of `sampler`: uniform p-values, rejection counts in their binomial interval, and the
/// family-wise error rate of Holm.
fn assert_family_calibrated(target: Target, sampler: &dyn Sampler) {
    let family = UniformityFamily::new(FamilySpec::default_for(target, N, Precision::F64)).unwrap();
    let runs: Vec<Vec<(String, f64)>> = (0..REPEATS)
        .into_par_iter()
        .map(|r| {
            let stream = stream_id("calibration") ^ r.wrapping_mul(0x9E37_79B9_7F4A_7C15);
            let data = family.run_sampler(sampler, Precision::F64, N, 1, stream, &|_| {});
            family
                .evaluate(data)
                .tests
                .into_iter()
                .map(|t| {
                    let s = t
                        .result
                        .unwrap_or_else(|e| panic!("{} skipped: {e}", t.name));
                    (t.name, s.p_value.value)
                })
                .collect()
        })
        .collect();
    let mut by_test: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    for run in &runs {
        for (name, p) in run {
            by_test.entry(name.clone()).or_default().push(*p);
        }
    }
    assert!(by_test.len() >= 12, "tests: {:?}", by_test.keys());
    let binom = Binomial::new(0.01, REPEATS).unwrap();
    let lo = (0..=REPEATS).find(|&k| binom.cdf(k) > 0.0005).unwrap();
    let hi = (0..=REPEATS).find(|&k| binom.cdf(k) >= 0.9995).unwrap();
    let mut report = Vec::new();
    for (name, ps) in &by_test {
        assert_eq!(ps.len() as u64, REPEATS);
        let rejections = ps.iter().filter(|&&p| p < 0.01).count() as u64;
        let ks = ks_uniform(&mut ps.clone())
            .p_value()
            .expect("1000 p-values are enough for KS");
        // The scan tests of the most extreme cell are conservative by construction (Bonferroni
        // over the cells, doubled discrete tails): their p-values are stochastically larger than
        // uniform, so only the upper end applies to them.
        let conservative = name.ends_with("-max");
        report.push(format!(
            "{name}: KS p = {}, {rejections} of {REPEATS} below 0.01 ({})",
            ks,
            if conservative {
                format!("conservative: at most {hi}")
            } else {
                format!("99.9% interval {lo}..={hi}")
            }
        ));
        let holds = if conservative {
            rejections <= hi
        } else {
            ks.value > 1e-4 && (lo..=hi).contains(&rejections)
        };
        assert!(holds, "{}", report.join("\n"));
    }
    eprintln!("{}", report.join("\n"));

    // The family-wise error rate: Holm over the whole family at alpha = 0.05 rejects at most
    // 5% of the runs (fewer, as the tests are positively dependent); the count must not exceed
    // the 99.9% upper bound of Binomial(1000, 0.05).
    let holm_alpha = 0.05;
    let family_rejections = runs
        .iter()
        .filter(|run| {
            let p: Vec<hatbox::stats::PValue> = run
                .iter()
                .map(|(_, p)| hatbox::stats::PValue::from_sf(*p))
                .collect();
            hatbox::stats::holm::holm_thresholds(&p, holm_alpha)
                .iter()
                .any(|d| d.reject)
        })
        .count() as u64;
    let b = Binomial::new(holm_alpha, REPEATS).unwrap();
    let upper = (0..=REPEATS).find(|&k| b.cdf(k) >= 0.999).unwrap();
    eprintln!(
        "family (Holm, alpha 0.05): {family_rejections} of {REPEATS} runs rejected (bound {upper})"
    );
    assert!(family_rejections <= upper, "{family_rejections} > {upper}");
}
