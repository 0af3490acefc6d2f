//! Power: every known defect is rejected by the Holm-corrected family at alpha = 1e-3 with at
//! most 1e7 samples (here 2^22 = 4.2e6; `hatbox power` shows the subtlest, mutant:pole-bias,
//! rejected from 2^19), and every correct sampler, f32 and f64, is accepted at 2^20 by the
//! same family. Deterministic: fixed seed, fixed streams.

use hatbox::checks::uniformity::{FamilySpec, UniformityFamily};
use hatbox::real::Precision;
use hatbox::rng::stream_id;
use hatbox::samplers::{catalog, Param};

const DEFECT_N: u64 = 1 << 22;
const CORRECT_N: u64 = 1 << 20;
const ALPHA: f64 = 1e-3;

fn verdicts(defects: bool) -> Vec<(String, Precision, bool, String)> {
    let mut out = Vec::new();
    for entry in catalog() {
        let mut params = entry.listing_params();
        if entry.needs() == Some(Param::ThetaMax) {
            params.theta_max = Some(0.3);
        }
        let sampler = (entry.build)(&params).unwrap();
        if sampler.info().defect.is_some() != defects {
            continue;
        }
        let precisions: &[Precision] = if defects {
            &[Precision::F64]
        } else {
            &[Precision::F32, Precision::F64]
        };
        let n = if defects { DEFECT_N } else { CORRECT_N };
        for &precision in precisions {
            let target = sampler.info().claims.clone();
            let family =
                UniformityFamily::new(FamilySpec::default_for(target, n, precision)).unwrap();
            let stream = stream_id(&format!("power-test/{}", entry.name));
            let data = family.run_sampler(sampler.as_ref(), precision, n, 7, stream, &|_| {});
            let v = family.evaluate(data).verdict(ALPHA);
            out.push((entry.name.to_string(), precision, v.passed, v.one_line()));
        }
    }
    out
}

#[test]
fn every_known_defect_is_rejected() {
    let v = verdicts(true);
    assert!(
        v.len() >= 9,
        "expected every defect of CLAIMS.md, got {}",
        v.len()
    );
    let missed: Vec<_> = v.iter().filter(|r| r.2).collect();
    assert!(missed.is_empty(), "defects accepted: {missed:#?}");
}

#[test]
fn every_correct_sampler_is_accepted() {
    let v = verdicts(false);
    assert!(v.len() >= 20, "got {}", v.len());
    let rejected: Vec<_> = v.iter().filter(|r| !r.2).collect();
    assert!(
        rejected.is_empty(),
        "correct samplers rejected: {rejected:#?}"
    );
}
