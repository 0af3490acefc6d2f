//! The two-sample family counts through the binning engine: summaries, and so every test and
//! bound, are bit-identical for any number of threads, from a sampler and from a reader.

use hatbox::checks::compare::{ComparisonFamily, ComparisonSpec};
use hatbox::checks::uniformity::{with_threads, IterReader};
use hatbox::real::Precision;
use hatbox::rng::{chunk_rng, uniform_f64};
use hatbox::samplers::{build, SamplerParams};

#[test]
fn summaries_and_results_are_bit_identical_for_1_2_and_8_threads() {
    // Several waves of chunks with a short last one, and a marginal cap inside a chunk.
    let n = 17 * 65_536 + 999;
    let mut spec = ComparisonSpec::default_for(n);
    spec.marginal_cap = 100_000;
    let family = ComparisonFamily::new(spec).unwrap();
    let a = build("equal-area-cylindrical", &SamplerParams::default()).unwrap();
    let from_sampler = |t: usize| {
        with_threads(Some(t), || {
            family.summarize_sampler(a.as_ref(), Precision::F32, n, 3, 11)
        })
        .unwrap()
    };
    let from_reader = |t: usize| {
        let mut rng = chunk_rng(5, 0, 0);
        let dirs = (0..n).map(move |_| {
            let z = 2.0 * uniform_f64(&mut rng) - 1.0;
            let r = (1.0 - z * z).sqrt();
            let p = std::f64::consts::TAU * uniform_f64(&mut rng);
            [r * p.cos(), r * p.sin(), z]
        });
        with_threads(Some(t), || {
            family.summarize_reader(&mut IterReader(dirs), Precision::F64)
        })
        .unwrap()
        .unwrap()
    };
    let (a1, b1) = (from_sampler(1), from_reader(1));
    assert_eq!(a1.n(), n);
    assert_eq!(b1.n(), n);
    assert_eq!(a1.marginal_w.len(), 100_000);
    for t in [2, 8] {
        assert_eq!(from_sampler(t), a1, "sampler, {t} threads");
        assert_eq!(from_reader(t), b1, "reader, {t} threads");
    }
    let json = |x, y| {
        let r = family.compare(x, y, 1e-3).unwrap();
        serde_json::to_string(&r).unwrap()
    };
    assert_eq!(json(&from_sampler(2), &b1), json(&a1, &b1));
}
