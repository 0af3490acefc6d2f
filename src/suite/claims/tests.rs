use super::*;

/// The claims decided from `rows` alone, no typed figures (shadows the glob's `decide`).
pub(super) fn decide(claims: &[ClaimSpec], rows: &[CheckResult]) -> Vec<ClaimResult> {
    super::decide(claims, rows, &TypedEvidence::default())
}

pub(super) fn claim(id: &str, evidence: &[&str]) -> ClaimSpec {
    ClaimSpec {
        id: id.into(),
        text: String::new(),
        evidence: evidence.iter().map(|s| s.to_string()).collect(),
        line: 1,
    }
}

pub(super) fn row(
    id: &str,
    subject: &str,
    expect: Expect,
    outcome: Outcome,
    passed: bool,
) -> CheckResult {
    let mut metrics = serde_json::Map::new();
    let family = id.rsplit_once('/').map_or(id, |(f, _)| f);
    metrics.insert(super::super::gate::FAMILY.into(), family.into());
    CheckResult {
        id: id.into(),
        kind: "uniformity".into(),
        subject: subject.into(),
        test: id.rsplit('/').next().unwrap_or("").into(),
        samples: 1000,
        statistic: None,
        dof: None,
        p_value: Some(if outcome == Outcome::Reject {
            1e-9
        } else {
            0.5
        }),
        p_value_is_bound: false,
        threshold: Some(1e-3),
        expect,
        outcome,
        passed,
        seconds: 0.0,
        metrics,
    }
}

#[test]
fn missing_or_skipped_evidence_is_pending() {
    let c = decide(&[claim("C3", &["u"])], &[]);
    assert_eq!(c[0].verdict, ClaimVerdict::Pending);
    assert!(c[0].measured.contains("did not run"));
    let mut skipped = row("u/s/f64/all", "s", Expect::Accept, Outcome::Skipped, false);
    skipped.metrics.insert(
        crate::results::SKIP_REASON.into(),
        "not in this build".into(),
    );
    let c = decide(&[claim("C3", &["u"])], &[skipped]);
    assert_eq!(c[0].verdict, ClaimVerdict::Pending);
    assert!(c[0].measured.contains("not in this build"));
    let c = decide(&[claim("C3", &[])], &[]);
    assert_eq!(c[0].verdict, ClaimVerdict::Pending);
}

#[test]
fn c4_needs_every_defect_family_rejected() {
    let caught = [
        row(
            "d/lat-long-naive/f64/ks",
            "lat-long-naive",
            Expect::Reject,
            Outcome::Reject,
            true,
        ),
        row(
            "d/lat-long-naive/f64/cube-64",
            "lat-long-naive",
            Expect::Reject,
            Outcome::Accept,
            true,
        ),
    ];
    let c = decide(&[claim("C4", &["d"])], &caught);
    assert_eq!(c[0].verdict, ClaimVerdict::Reproduced, "{}", c[0].measured);
    assert!(
        c[0].measured.contains("rejected by 1 of 2 tests"),
        "{}",
        c[0].measured
    );
    let mut missed = caught.to_vec();
    missed.push(row(
        "d/other/f64/ks",
        "other",
        Expect::Reject,
        Outcome::Accept,
        false,
    ));
    let c = decide(&[claim("C4", &["d"])], &missed);
    assert_eq!(c[0].verdict, ClaimVerdict::Refuted);
    assert!(c[0].measured.contains("d/other/f64: not rejected"));
}

#[test]
fn c3_is_refuted_by_one_rejected_correct_sampler() {
    let rows = [
        row("u/a/f64/ks", "a", Expect::Accept, Outcome::Accept, true),
        row("u/b/f64/ks", "b", Expect::Accept, Outcome::Reject, false),
    ];
    assert_eq!(
        decide(&[claim("C3", &["u"])], &rows[..1])[0].verdict,
        ClaimVerdict::Reproduced
    );
    let c = decide(&[claim("C3", &["u"])], &rows);
    assert_eq!(c[0].verdict, ClaimVerdict::Refuted);
    assert!(c[0].measured.contains("u/b/f64/ks"));
}

fn timed(subject: &str, ns: f64) -> CheckResult {
    let mut r = row(
        &format!("timing/{subject}/f64/batch"),
        subject,
        Expect::Accept,
        Outcome::Accept,
        true,
    );
    r.p_value = None;
    r.metrics.insert("ns_per_sample".into(), ns.into());
    r
}

#[test]
fn c5_compares_equal_area_with_rejection() {
    let c5 = |rows: &[CheckResult]| decide(&[claim("C5", &["timing"])], rows)[0].verdict;
    let fast = timed("equal-area-cylindrical-fast", 5.0);
    let libm = timed("equal-area-cylindrical", 27.0);
    let rejection = timed("cube-rejection", 25.0);
    assert_eq!(
        c5(&[fast.clone(), rejection.clone()]),
        ClaimVerdict::Reproduced
    );
    assert_eq!(
        c5(&[fast, libm.clone(), rejection.clone()]),
        ClaimVerdict::Qualified
    );
    assert_eq!(c5(&[libm.clone(), rejection]), ClaimVerdict::Refuted);
    assert_eq!(c5(&[libm]), ClaimVerdict::Pending);
}

#[test]
fn c5_compares_within_one_precision_and_form_by_same_run_ratios() {
    let c5 = |rows: &[CheckResult]| decide(&[claim("C5", &["timing"])], rows)[0].clone();
    let at = |subject: &str, prec: &str, test: &str, ns: f64, ratio: Option<f64>| {
        let mut r = timed(subject, ns);
        r.id = format!("timing/{subject}/{prec}/{test}");
        r.test = test.into();
        r.metrics.insert("precision".into(), prec.into());
        if let Some(x) = ratio {
            r.metrics.insert("ratio_to_rng".into(), x.into());
        }
        r
    };
    // An f64 map at 8 ns beats f64 cube rejection at 10 ns; the faster f32 cube does not
    // count against it, nor does the single-call form.
    let rows = [
        at("equal-area-cylindrical", "f64", "batch", 8.0, None),
        at("cube-rejection", "f64", "batch", 10.0, None),
        at("cube-rejection", "f32", "batch", 6.0, None),
        at("cube-rejection", "f64", "single", 5.0, None),
    ];
    let c = c5(&rows);
    assert_eq!(c.verdict, ClaimVerdict::Reproduced, "{}", c.measured);
    assert!(c.measured.contains("1 of 1"), "{}", c.measured);
    // Timed in a loaded moment, the map's ns are higher, but its ratio to the baseline of
    // its own rounds is lower: the ratios decide.
    let rows = [
        at(
            "equal-area-cylindrical-fast",
            "f64",
            "batch",
            12.0,
            Some(1.2),
        ),
        at("cube-rejection", "f64", "batch", 10.0, Some(3.6)),
    ];
    assert_eq!(c5(&rows).verdict, ClaimVerdict::Reproduced);
    // No rejection row in the map's precision: nothing to compare.
    let rows = [
        at("equal-area-cylindrical", "f32", "batch", 8.0, None),
        at("cube-rejection", "f64", "batch", 10.0, None),
    ];
    assert_eq!(c5(&rows).verdict, ClaimVerdict::Pending);
    // The acceptance row is quoted.
    let mut acc = row(
        "timing/cube-rejection/f64/acceptance",
        "cube-rejection",
        Expect::Accept,
        Outcome::Accept,
        true,
    );
    acc.p_value = None;
    acc.metrics.insert("acceptance".into(), 0.5237.into());
    let mut rows = vec![
        at("equal-area-cylindrical", "f64", "batch", 8.0, None),
        at("cube-rejection", "f64", "batch", 10.0, None),
    ];
    rows.push(acc);
    assert!(c5(&rows).measured.contains("acceptance 0.5237"));
}
