//! The recipe for a new sampler (CONTRIBUTING.md): its file plus one catalog entry with its
//! facts. These tests walk the whole catalog, so a new entry is covered by them with no other
//! edit, and they fail when a layer would need one: `list` shows it, the uniformity family
//! runs it against the target it claims, the precision sweep gives it rows in f32 and f64,
//! timing times it and counts its trials exactly when its facts state an acceptance, and its
//! facts agree with what the sampler itself reports.

use hatbox::api::UniformityCheck;
use hatbox::checks::precision::{precision_sweep, PrecisionConfig};
use hatbox::checks::timing::{acceptance, time_sampler, Form, TimingConfig};
use hatbox::real::Precision;
use hatbox::samplers::{catalog, SamplerEntry, SamplerParams, SweepRole};

fn params(e: &SamplerEntry) -> SamplerParams {
    e.listing_params()
}

#[test]
fn list_shows_every_entry_with_its_facts() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hatbox"))
        .args(["list", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let listed: Vec<&str> = v["samplers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    let names: Vec<&str> = catalog().iter().map(|e| e.name).collect();
    assert_eq!(listed, names);
    for s in v["samplers"].as_array().unwrap() {
        assert!(s["error"].is_null(), "{s}");
        assert!(s["facts"].is_object(), "{s}");
    }
}

#[test]
fn facts_agree_with_the_samplers() {
    for e in catalog() {
        let s = (e.build)(&params(&e)).unwrap();
        let info = s.info();
        let through_equal_area_map = info
            .map
            .is_some_and(|m| hatbox::maps::by_name(m).unwrap().is_equal_area());
        assert_eq!(
            e.facts.equal_area,
            through_equal_area_map && info.defect.is_none(),
            "{}: facts.equal_area",
            e.name
        );
        let mut rng = hatbox::rng::chunk_rng(1, 2, 3);
        assert_eq!(
            e.facts.rejection.is_some(),
            s.sample_trials(Precision::F64, &mut rng).is_some(),
            "{}: an acceptance is stated exactly when trials are counted",
            e.name
        );
        if e.facts.paired_streams {
            assert_eq!(
                s.warp_arity(),
                0,
                "{}: paired streams are for samplers without a warp form",
                e.name
            );
        }
    }
}

#[test]
fn every_entry_runs_through_the_uniformity_family() {
    for e in catalog() {
        let s = (e.build)(&params(&e)).unwrap();
        for precision in Precision::BOTH {
            let report = UniformityCheck::new(s.info().claims.clone())
                .samples(1 << 12)
                .run_sampler(s.as_ref(), precision)
                .unwrap();
            assert!(!report.verdict.rows.is_empty(), "{}: no test ran", e.name);
            if s.info().defect.is_none() {
                assert!(
                    report.passed(),
                    "{} {precision:?}: {}",
                    e.name,
                    report.one_line()
                );
            }
        }
    }
}

#[test]
fn every_entry_is_swept_and_timed() {
    let report = precision_sweep(&PrecisionConfig {
        random_inputs: 256,
        cone_samples: 256,
        ..PrecisionConfig::default()
    })
    .unwrap();
    for e in catalog() {
        for p in Precision::BOTH {
            let row = report
                .samplers
                .iter()
                .find(|r| r.sampler == e.name && r.precision == p)
                .unwrap_or_else(|| panic!("{} {p:?}: no precision row", e.name));
            let defect = row.defect;
            assert_eq!(
                row.gated,
                !defect && e.facts.sweep == SweepRole::Gated,
                "{}",
                e.name
            );
        }
        let in_cone_table = report.cones.iter().any(|c| c.sampler == e.name);
        assert_eq!(in_cone_table, e.facts.cone_table, "{}: cone table", e.name);

        let s = (e.build)(&params(&e)).unwrap();
        let config = TimingConfig {
            batch_len: 64,
            batches: 2,
            warmup_rounds: 0,
        };
        let mut rngs = std::array::from_fn(|k| hatbox::rng::chunk_rng(1, 9, k as u64));
        let d = time_sampler(
            s.as_ref(),
            Precision::F32,
            Form::Batch,
            &config,
            &mut rngs,
            &|_| {},
        )
        .unwrap();
        assert_eq!(d.batches, 2, "{}", e.name);
        let mut rng = hatbox::rng::chunk_rng(1, 10, 0);
        let a = acceptance(s.as_ref(), Precision::F64, 4096, &mut rng).unwrap();
        assert_eq!(a.is_some(), e.facts.rejection.is_some(), "{}", e.name);
        if let Some(a) = a {
            assert_eq!(Some(a.exact), e.facts.rejection.map(|r| r.acceptance));
            assert!(a.contains_exact(), "{}: {a:?}", e.name);
        }
    }
}
