use super::*;

#[test]
fn small_sweep_reaches_the_figures() {
    let r = precision_sweep(&PrecisionConfig {
        random_inputs: 3000,
        cone_samples: 20_000,
        ..PrecisionConfig::default()
    })
    .unwrap();
    assert!(r.passed, "{:#?}", r.failures);
    assert_eq!(r.maps.len(), 6);
    for s in r.samplers.iter().filter(|s| !s.defect) {
        let nf = s.random.non_finite + s.special.as_ref().map_or(0, |v| v.non_finite);
        assert_eq!(nf, 0, "{}", s.sampler);
    }
    let versine: Vec<&ConeRow> = r
        .cones
        .iter()
        .filter(|c| c.sampler == "cone-versine")
        .collect();
    assert_eq!(versine.len(), 10);
    assert!(versine
        .iter()
        .all(|c| c.meets_bound && c.distinct_polar_angles > 1000));
    let f32_collapse = &r.cone_naive_collapse[0];
    assert_eq!(f32_collapse.precision, Precision::F32);
    // Collapsed onto the axis at and below 1e-4; at 1e-2 it is quantized to ~839 levels of
    // cos theta, which a KS test of this size may or may not see, so only >= is asserted.
    assert!(f32_collapse.largest_failing_theta_max >= Some(1e-4));
    for c in r.cones.iter().filter(|c| {
        c.sampler == "cone-naive" && c.precision == Precision::F32 && c.theta_max <= 1e-4
    }) {
        assert!(!c.meets_bound && c.distinct_polar_angles == 1, "{c:?}");
    }
    // The non-unit mutant is caught by the norm bound; the naive cone, shown, loses
    // digits near its axis in f32 even at theta_max = 0.5.
    let row = |name: &str, p: Precision| {
        r.samplers
            .iter()
            .find(|s| s.sampler == name && s.precision == p)
            .unwrap()
    };
    let nu = row("mutant:non-unit", Precision::F64);
    assert!(!nu.passed && !nu.gated && nu.random.max_norm_dev > 0.1);
    // At u0 = 2^-24 the naive cone's cos theta = 1 - 2^-24 (1 - cos 0.5) rounds to 1: theta
    // = 0 instead of 1.2e-4 rad. The versine form stays within ulps.
    let chosen_max = |name: &str| {
        let row = row(name, Precision::F32);
        row.special.as_ref().unwrap().angle.as_ref().unwrap().max
    };
    assert!(!row("cone-naive", Precision::F32).gated);
    assert!(chosen_max("cone-naive") > 5e-5);
    assert!(chosen_max("cone-versine") < 1e-6);
    assert!(row("cone-versine", Precision::F32).passed);
}

#[test]
fn a_sweep_without_samples_is_an_error() {
    let c = PrecisionConfig {
        cone_samples: 0,
        ..PrecisionConfig::default()
    };
    assert!(precision_sweep(&c).is_err());
}

#[test]
fn the_sweep_is_the_same_on_one_thread_and_on_three() {
    // Its rows run in parallel; each draws its own stream, so the report may not depend on
    // how they are spread over threads.
    let config = PrecisionConfig {
        random_inputs: 2000,
        cone_samples: 4000,
        ..PrecisionConfig::default()
    };
    let on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let report = pool.install(|| precision_sweep(&config)).unwrap();
        serde_json::to_string(&report).unwrap()
    };
    assert_eq!(on(1), on(3));
}

#[test]
fn the_sweep_reports_every_row_once() {
    let calls = std::sync::Mutex::new(Vec::new());
    let report = precision_sweep_reporting(
        &PrecisionConfig {
            random_inputs: 500,
            cone_samples: 1000,
            ..PrecisionConfig::default()
        },
        &|done, total| calls.lock().unwrap().push((done, total)),
    )
    .unwrap();
    let rows = report.maps.len() + report.samplers.len() + report.cones.len() + report.lobes.len();
    let mut calls = calls.into_inner().unwrap();
    assert_eq!(calls.len(), rows);
    assert!(calls.iter().all(|&(_, total)| total == rows));
    calls.sort();
    assert!(calls
        .iter()
        .enumerate()
        .all(|(i, &(done, _))| done == i + 1));
}

#[test]
fn the_sweep_gives_the_rows_of_a_serial_loop_in_catalog_order() {
    let config = PrecisionConfig {
        random_inputs: 300,
        cone_samples: 600,
        ..PrecisionConfig::default()
    };
    let tol = Tolerances::default();
    let report = precision_sweep(&config).unwrap();
    let mut map_rows = Vec::new();
    for map in maps::catalog() {
        map_rows.push(map_row::<f32>(map.as_ref(), &config, &tol));
        map_rows.push(map_row::<f64>(map.as_ref(), &config, &tol));
    }
    assert_eq!(json(&report.maps), json(&map_rows));
    let mut sampler_rows = Vec::new();
    for entry in samplers::catalog() {
        let mut params = entry.listing_params();
        if entry.needs() == Some(Param::ThetaMax) {
            params.theta_max = Some(config.sweep_theta_max);
        }
        let s = (entry.build)(&params).unwrap();
        let t = params.theta_max;
        sampler_rows.push(sampler_row::<f32>(
            s.as_ref(),
            &entry.facts,
            t,
            &config,
            &tol,
        ));
        sampler_rows.push(sampler_row::<f64>(
            s.as_ref(),
            &entry.facts,
            t,
            &config,
            &tol,
        ));
    }
    assert_eq!(json(&report.samplers), json(&sampler_rows));
    let mut cones = Vec::new();
    for entry in samplers::catalog().iter().filter(|e| e.facts.cone_table) {
        for prec in Precision::BOTH {
            for &t in &config.cone_theta_maxes {
                cones.push(cone_row(entry.name, &entry.facts, prec, t, &config, &tol).unwrap());
            }
        }
    }
    assert_eq!(json(&report.cones), json(&cones));
    let mut lobes = Vec::new();
    for entry in lobe_entries() {
        let param = entry.param.unwrap().param;
        for prec in Precision::BOTH {
            for &v in sweep_values(param) {
                lobes.push(lobe::lobe_row(&entry, prec, v, &config, &tol).unwrap());
            }
        }
    }
    assert_eq!(json(&report.lobes), json(&lobes));
}

/// Rows as JSON, to compare a report's with a serial loop's.
fn json<T: Serialize>(rows: &[T]) -> String {
    serde_json::to_string(rows).unwrap()
}
