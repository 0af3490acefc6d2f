//! The lobe samplers against their lobes, in the versine `h = 1 - cos theta` about the axis of
//! the lobe's mass: 1e7 f64 samples per case (fixed seed) in 64 bins between the lobe's
//! quantiles, each bin's expected probability the integral of `2 pi pdf_versine` over it by
//! adaptive Gauss-Kronrod quadrature (never the CDF), and Pearson's chi-square.
//!
//! A correct sampler must give p > 1e-4 (each case one test at a fixed seed: a false failure
//! has probability 1e-4); each radial defect must give p < 1e-10 at the same budget, and the
//! f32 textbook vMF at `kappa = 1e6` (through `fill_f32`) too. The bins are the target's
//! (the null hypothesis), not the sampler's: a defect in a sampler's inverse cannot move them.

use hatbox::geometry::{to_f64, versine_to_axis, Vec3};
use hatbox::rng::{chunk_rng, stream_id};
use hatbox::samplers::{build, Param, SamplerParams};
use hatbox::stats::chi_square::pearson_chi_square;
use hatbox::stats::quadrature::integrate;
use hatbox::stats::TestOutcome;
use hatbox::targets::Target;
use std::f64::consts::TAU;

const SAMPLES: usize = 10_000_000;
const BINS: usize = 64;
const CHUNK: usize = 1 << 16;
const SEED: u64 = 1941;

/// The bin edges in `h` (the claimed lobe's quantiles k / 64, in its own frame) and each
/// bin's probability by quadrature of the pdf.
fn bins(target: &Target) -> (Vec<f64>, Vec<f64>) {
    let lobe = target.lobe().expect("a lobe target").canonical().1;
    let mut edges: Vec<f64> = (0..BINS)
        .map(|k| lobe.versine_of(k as f64 / BINS as f64))
        .collect();
    edges.push(lobe.support_versine());
    let probs: Vec<f64> = edges
        .windows(2)
        .map(|w| {
            // Breaks at w[0] 2^j: the last bin runs from the lobe's tail to the support's edge,
            // where a narrow lobe's pdf vanishes at every node of one Gauss-Kronrod rule.
            let mut points = vec![w[0]];
            let mut x = w[0] * 2.0;
            while w[0] > 0.0 && x < w[1] {
                points.push(x);
                x *= 2.0;
            }
            points.push(w[1]);
            let e = integrate(|h| TAU * lobe.pdf_versine(h), &points, 1e-13, 1024);
            assert!(e.converged, "quadrature on [{:e}, {:e}]: {e:?}", w[0], w[1]);
            e.value
        })
        .collect();
    let total: f64 = probs.iter().sum();
    assert!(
        (total - 1.0).abs() < 1e-9,
        "{}: total {total}",
        target.name()
    );
    (edges, probs)
}

fn bin_of(edges: &[f64], h: f64) -> usize {
    // The last bin is closed at the support's edge; past it (out of support) also lands last,
    // which the chi-square then sees as excess in the tail.
    edges[1..BINS].partition_point(|&e| e <= h)
}

/// The p-value of the histogram of `name` at `param = value` (f64 samples, or f32 ones
/// widened) against the lobe it claims.
fn p_value(name: &str, param: Param, value: f64, f32_samples: bool) -> f64 {
    let params = SamplerParams::default().with(param, value);
    let s = build(name, &params).unwrap_or_else(|e| panic!("{name}: {e}"));
    let target = s.info().claims.clone();
    let axis = target.axis();
    let (edges, probs) = bins(&target);
    let mut counts = vec![0u64; BINS];
    let mut rng = chunk_rng(SEED, stream_id(&format!("{name}/{value}")), 0);
    let mut out64 = vec![[0.0f64; 3]; CHUNK];
    let mut out32 = vec![[0.0f32; 3]; CHUNK];
    let mut left = SAMPLES;
    while left > 0 {
        let n = left.min(CHUNK);
        let dirs: Box<dyn Iterator<Item = Vec3<f64>>> = if f32_samples {
            s.fill_f32(&mut rng, &mut out32[..n]);
            Box::new(out32[..n].iter().map(|&o| to_f64(o)))
        } else {
            s.fill_f64(&mut rng, &mut out64[..n]);
            Box::new(out64[..n].iter().copied())
        };
        for o in dirs {
            counts[bin_of(&edges, versine_to_axis(o, axis))] += 1;
        }
        left -= n;
    }
    match pearson_chi_square(&counts, &probs, 5.0).unwrap() {
        TestOutcome::Ran(t) => {
            eprintln!(
                "{name} {}={value:e}{}: X^2 = {:.1}, p = {:e}",
                param.name(),
                if f32_samples { " f32" } else { "" },
                t.statistic,
                t.p_value.value
            );
            t.p_value.value
        }
        TestOutcome::Skipped(s) => panic!("{name}: skipped: {}", s.reason),
    }
}

/// Runs the cases on two threads (the machine's cores); returns (case, p) in case order.
fn run(cases: &[(&'static str, Param, f64, bool)]) -> Vec<(String, f64)> {
    let mut results = vec![(String::new(), f64::NAN); cases.len()];
    std::thread::scope(|scope| {
        let (a, b) = results.split_at_mut(cases.len() / 2);
        let (ca, cb) = cases.split_at(cases.len() / 2);
        for (res, cs) in [(a, ca), (b, cb)] {
            scope.spawn(move || {
                for (r, &(name, param, value, f32s)) in res.iter_mut().zip(cs) {
                    *r = (
                        format!("{name} {}={value:e}", param.name()),
                        p_value(name, param, value, f32s),
                    );
                }
            });
        }
    });
    results
}

#[test]
fn correct_lobe_samplers_pass_and_radial_defects_fail() {
    use Param::*;
    let correct: Vec<(&'static str, Param, f64, bool)> = vec![
        ("vmf", Kappa, 0.0, false),
        ("vmf", Kappa, 30.0, false),
        ("vmf", Kappa, 1e8, false),
        ("hg", G, 0.5, false),
        ("hg", G, -0.9, false),
        ("hg", G, 0.999999, false),
        ("ggx", Alpha, 0.3, false),
        ("ggx", Alpha, 1e-4, false),
        ("ggx", Alpha, 20.0, false),
        ("phong", Exponent, 0.0, false),
        ("phong", Exponent, 50.0, false),
        ("phong", Exponent, 1e6, false),
        // The textbook forms are right in f64 at moderate lobes.
        ("vmf-naive", Kappa, 30.0, false),
        ("vmf-naive", Kappa, 1e4, false),
        ("hg-naive", G, 0.5, false),
        ("hg-naive", G, -0.9, false),
        ("ggx-naive", Alpha, 0.3, false),
        ("ggx-naive", Alpha, 1e-2, false),
        ("phong-naive", Exponent, 50.0, false),
        ("phong-naive", Exponent, 1e4, false),
    ];
    let defects: Vec<(&'static str, Param, f64, bool)> = vec![
        ("mutant:hg-flipped-g", G, 0.7, false),
        ("mutant:phong-off-by-one", Exponent, 20.0, false),
        ("mutant:ggx-alpha-squared", Alpha, 0.3, false),
        ("mutant:vmf-naive-f32", Kappa, 1e6, true),
    ];
    let mut all = correct.clone();
    all.extend(defects.iter().copied());
    let results = run(&all);
    let (ok, bad) = results.split_at(correct.len());
    for (case, p) in ok {
        assert!(*p > 1e-4, "{case}: p = {p:e}, a correct sampler rejected");
    }
    for (case, p) in bad {
        assert!(*p < 1e-10, "{case}: p = {p:e}, a defect not rejected");
    }
}
