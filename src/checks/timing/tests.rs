use super::*;
use crate::rng::chunk_rng;
use crate::samplers::{build, SamplerParams};
use std::f64::consts::PI;

fn rngs() -> [HatRng; 3] {
    std::array::from_fn(|k| chunk_rng(5, 0, k as u64))
}

#[test]
fn quartiles_interpolate_between_order_statistics() {
    let s = Spread::of(&[5.0, 1.0, 4.0, 2.0, 3.0]);
    assert_eq!((s.lo, s.median, s.hi), (2.0, 3.0, 4.0));
    let s = Spread::of(&[1.0, 2.0]);
    assert_eq!((s.lo, s.median, s.hi), (1.25, 1.5, 1.75));
    assert!(Spread::of(&[]).median.is_nan());
}

#[test]
fn budgets_become_batches() {
    let c = TimingConfig::for_samples(1 << 22);
    assert_eq!((c.batch_len, c.batches), (BATCH_LEN, 64));
    let c = TimingConfig::for_samples(100);
    assert_eq!((c.batch_len, c.batches), (20, 5));
    let c = TimingConfig::for_samples(1);
    assert_eq!((c.batch_len, c.batches), (1, 5));
}

#[test]
fn timing_data_is_sane() {
    let config = TimingConfig {
        batch_len: 2048,
        batches: 7,
        warmup_rounds: 1,
    };
    for name in ["equal-area-cylindrical-fast", "cube-rejection", "gaussian"] {
        let s = build(name, &SamplerParams::default()).unwrap();
        for precision in Precision::BOTH {
            for form in [Form::Batch, Form::Single] {
                let done = std::cell::Cell::new(0u64);
                let d = time_sampler(s.as_ref(), precision, form, &config, &mut rngs(), &|n| {
                    done.set(done.get() + n)
                })
                .unwrap();
                assert_eq!(done.get(), 7 * 2048);
                assert_eq!((d.batch_len, d.batches), (2048, 7));
                assert_eq!((d.precision, d.form), (precision.name(), form.name()));
                for sp in [
                    d.ns_per_sample,
                    d.rng_ns_per_sample,
                    d.rand_distr_ns_per_sample,
                    d.ratio_to_rng,
                    d.ratio_to_rand_distr,
                ] {
                    assert!(sp.lo.is_finite() && sp.hi.is_finite(), "{name}: {d:?}");
                    assert!(sp.lo > 0.0, "{name}: {d:?}");
                    assert!(sp.lo <= sp.median && sp.median <= sp.hi, "{name}: {d:?}");
                }
            }
        }
    }
    let s = build("cube-rejection", &SamplerParams::default()).unwrap();
    assert!((uniforms_per_sample(s.as_ref()) - 18.0 / PI).abs() < 1e-12);
    let s = build("equal-area-cylindrical-fast", &SamplerParams::default()).unwrap();
    assert_eq!(uniforms_per_sample(s.as_ref()), 2.0);
}

#[test]
fn an_empty_configuration_is_an_error() {
    let s = build("marsaglia", &SamplerParams::default()).unwrap();
    let config = TimingConfig {
        batch_len: 0,
        batches: 5,
        warmup_rounds: 0,
    };
    let e = time_sampler(
        s.as_ref(),
        Precision::F64,
        Form::Batch,
        &config,
        &mut rngs(),
        &|_| {},
    );
    assert!(e.unwrap_err().to_string().contains("batch_len"));
}

#[test]
fn wilson_interval_matches_its_closed_form() {
    // 50 of 100 at 95%: centre 0.5, half-width 1.96 / (1 + z^2/n) sqrt(1/400 + z^2/(4 n^2)).
    let (lo, hi) = wilson_interval(50, 100, 0.95);
    assert!(
        (lo - 0.403_83).abs() < 1e-4 && (hi - 0.596_17).abs() < 1e-4,
        "{lo} {hi}"
    );
    let (lo, hi) = wilson_interval(0, 10, 0.999);
    assert!(lo == 0.0 && hi > 0.4 && hi < 0.6, "{hi}");
}

#[test]
fn acceptance_intervals_hold_the_exact_rates() {
    // 2^18 samples: the 99.9% interval has half-width about 3.29 sqrt(p (1 - p) / T), near
    // 0.0019 for the cube (T = 6/pi n), so it must also exclude a rate 0.01 away.
    let n = 1 << 18;
    for (name, exact) in [("cube-rejection", PI / 6.0), ("marsaglia", PI / 4.0)] {
        for (k, precision) in Precision::BOTH.into_iter().enumerate() {
            let mut rng = chunk_rng(2007, 7, k as u64);
            let s = crate::samplers::build(name, &SamplerParams::default()).unwrap();
            let a = acceptance(s.as_ref(), precision, n, &mut rng)
                .unwrap()
                .unwrap();
            assert_eq!(a.exact, exact);
            assert!(a.contains_exact(), "{name} {precision:?}: {a:?}");
            assert!(a.lo <= a.rate && a.rate <= a.hi);
            assert!(a.hi - a.lo < 0.005, "{a:?}");
            assert!(!(a.lo..=a.hi).contains(&(exact + 0.01)));
            assert_eq!(a.samples, n);
        }
    }
    let mut rng = chunk_rng(1, 0, 0);
    let gaussian = crate::samplers::build("gaussian", &SamplerParams::default()).unwrap();
    assert!(acceptance(gaussian.as_ref(), Precision::F64, 10, &mut rng)
        .unwrap()
        .is_none());
}
