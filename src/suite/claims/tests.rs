use super::*;

/// The unit a test row's id names (`unit/test`), as the runner records it.
fn unit_of(id: &str) -> &str {
    id.rsplit_once('/').map_or(id, |(u, _)| u)
}

/// The claims decided from `rows` alone, no typed figures (shadows the glob's `decide`).
pub(super) fn decide(claims: &[ClaimSpec], rows: &[CheckResult]) -> Vec<ClaimResult> {
    decide_typed(
        claims,
        &rows.iter().map(|r| (r.clone(), None)).collect::<Vec<_>>(),
    )
}

/// The claims decided from rows and the typed figures behind some of them, each row made by
/// the f64 unit its id names.
pub(super) fn decide_typed(
    claims: &[ClaimSpec],
    rows: &[(CheckResult, Option<Figures>)],
) -> Vec<ClaimResult> {
    let mut typed = TypedEvidence::default();
    for (r, f) in rows {
        typed.record_row(&r.id, unit_of(&r.id), crate::real::Precision::F64);
        if let Some(f) = f {
            typed.insert(r.id.clone(), unit_of(&r.id), f.clone());
        }
    }
    let rows: Vec<CheckResult> = rows.iter().map(|(r, _)| r.clone()).collect();
    super::decide(claims, &rows, &typed)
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
    let metrics = serde_json::Map::new();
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
    // The defect's distance from uniform is quoted from its typed figure.
    let with_tv = [
        (caught[0].clone(), None),
        (caught[1].clone(), Some(Figures::TotalVariation(0.2105))),
    ];
    let c = decide_typed(&[claim("C4", &["d"])], &with_tv);
    assert!(
        c[0].measured
            .ends_with("(ks p = 1.000e-9), total variation 0.2105"),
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

type Typed = (CheckResult, Option<Figures>);

fn spread(x: f64) -> crate::checks::timing::Spread {
    crate::checks::timing::Spread {
        median: x,
        lo: x,
        hi: x,
    }
}

/// A timing row of `subject` at `prec` and form `test`: `ns` per sample, `ratio` times the
/// two-uniform baseline of its rounds.
fn timed_at(subject: &str, prec: &'static str, test: &'static str, ns: f64, ratio: f64) -> Typed {
    let mut r = row(
        &format!("timing/{subject}/{prec}/{test}"),
        subject,
        Expect::Accept,
        Outcome::Accept,
        true,
    );
    r.p_value = None;
    let data = crate::checks::timing::TimingData {
        sampler: subject.into(),
        precision: prec,
        form: test,
        batch_len: 1,
        batches: 1,
        ns_per_sample: spread(ns),
        rng_ns_per_sample: spread(ns / ratio),
        rand_distr_ns_per_sample: spread(ns),
        ratio_to_rng: spread(ratio),
        ratio_to_rand_distr: spread(1.0),
        uniforms_per_sample: 2.0,
    };
    (r, Some(Figures::Timing(data)))
}

/// An f64 batch timing row whose baseline ran at 1 ns per sample.
fn timed(subject: &str, ns: f64) -> Typed {
    timed_at(subject, "f64", "batch", ns, ns)
}

#[test]
fn c5_compares_equal_area_with_rejection() {
    let c5 = |rows: &[Typed]| decide_typed(&[claim("C5", &["timing"])], rows)[0].verdict;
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
    // A row without timing figures is no timing, whatever its metrics say.
    let mut untyped = timed("cube-rejection", 25.0).0;
    untyped.metrics.insert("ns_per_sample".into(), 25.0.into());
    let rows = [timed("equal-area-cylindrical-fast", 5.0), (untyped, None)];
    assert_eq!(c5(&rows), ClaimVerdict::Pending);
}

#[test]
fn c5_compares_within_one_precision_and_form_by_same_run_ratios() {
    let c5 = |rows: &[Typed]| decide_typed(&[claim("C5", &["timing"])], rows)[0].clone();
    // An f64 map at 8 ns beats f64 cube rejection at 10 ns; the faster f32 cube does not
    // count against it, nor does the single-call form.
    let rows = [
        timed_at("equal-area-cylindrical", "f64", "batch", 8.0, 8.0),
        timed_at("cube-rejection", "f64", "batch", 10.0, 10.0),
        timed_at("cube-rejection", "f32", "batch", 6.0, 6.0),
        timed_at("cube-rejection", "f64", "single", 5.0, 5.0),
    ];
    let c = c5(&rows);
    assert_eq!(c.verdict, ClaimVerdict::Reproduced, "{}", c.measured);
    assert!(c.measured.contains("1 of 1"), "{}", c.measured);
    // Timed in a loaded moment, the map's ns are higher, but its ratio to the baseline of
    // its own rounds is lower: the ratios decide.
    let rows = [
        timed_at("equal-area-cylindrical-fast", "f64", "batch", 12.0, 1.2),
        timed_at("cube-rejection", "f64", "batch", 10.0, 3.6),
    ];
    assert_eq!(c5(&rows).verdict, ClaimVerdict::Reproduced);
    // No rejection row in the map's precision: nothing to compare.
    let rows = [
        timed_at("equal-area-cylindrical", "f32", "batch", 8.0, 8.0),
        timed_at("cube-rejection", "f64", "batch", 10.0, 10.0),
    ];
    assert_eq!(c5(&rows).verdict, ClaimVerdict::Pending);
    // The acceptance row is quoted, from its typed figures.
    let mut acc = row(
        "timing/cube-rejection/f64/acceptance",
        "cube-rejection",
        Expect::Accept,
        Outcome::Accept,
        true,
    );
    acc.p_value = None;
    let a = crate::checks::timing::Acceptance {
        samples: 5237,
        trials: 10000,
        rate: 0.5237,
        lo: 0.51,
        hi: 0.54,
        level: 0.999,
        exact: std::f64::consts::PI / 6.0,
    };
    let rows = vec![
        timed_at("equal-area-cylindrical", "f64", "batch", 8.0, 8.0),
        timed_at("cube-rejection", "f64", "batch", 10.0, 10.0),
        (acc, Some(Figures::Acceptance(a))),
    ];
    let c = c5(&rows);
    assert!(
        c.measured
            .contains("cube-rejection (f64) acceptance 0.5237 [0.5100, 0.5400] (exact 0.5236)"),
        "{}",
        c.measured
    );
}

/// A jacobian row of `map` (`passed` against its bound) with the figures behind it.
fn jacobian_row(map: &str, test: &str, passed: bool, figures: Figures) -> Typed {
    let mut r = row(
        &format!("jacobian/{map}/{test}"),
        map,
        Expect::Accept,
        if passed {
            Outcome::Accept
        } else {
            Outcome::Reject
        },
        passed,
    );
    r.kind = "jacobian".into();
    r.p_value = None;
    (r, Some(figures))
}

#[test]
fn c1_reads_the_worst_area_element_of_the_cylindrical_map() {
    let area = |dev: f64| Figures::AreaElement {
        max_rel_dev_4pi: dev,
        bound: 1e-9,
        grid: "512x512".into(),
    };
    let c1 = |rows: &[Typed]| decide_typed(&[claim("C1", &["jacobian"])], rows)[0].clone();
    let cyl = jacobian_row("equal-area-cylindrical", "area", true, area(2e-15));
    let oct = jacobian_row("equal-area-octahedral", "area", true, area(5e-13));
    let c = c1(&[cyl.clone(), oct.clone()]);
    assert_eq!(c.verdict, ClaimVerdict::Reproduced);
    assert_eq!(
        c.measured,
        "max |J/4pi - 1| = 2.00e-15 (bound 1e-9) on equal-area-cylindrical at 512x512 (f64)"
    );
    // Without a cylindrical row the other equal-area map decides; a failed one refutes.
    let bad = jacobian_row("equal-area-octahedral", "area", false, area(3e-6));
    let c = c1(&[oct, bad]);
    assert_eq!(c.verdict, ClaimVerdict::Refuted);
    assert!(c.measured.contains("3.00e-6"), "{}", c.measured);
    // A row without the figure is no evidence for the rule.
    assert_eq!(c1(&[(cyl.0, None)]).verdict, ClaimVerdict::Pending);
    // Nor is a map that is not equal-area.
    let ll = jacobian_row("lat-long", "area", true, area(0.5));
    assert_eq!(c1(&[ll]).verdict, ClaimVerdict::Pending);
}

#[test]
fn c2_quotes_ratios_and_qualifies_on_texel_shape() {
    let ratio = |g: &str, x: f64| Figures::TexelRatio {
        grid: g.into(),
        ratio: x,
    };
    let c2 = |rows: &[Typed]| decide_typed(&[claim("C2", &["jacobian"])], rows)[0].clone();
    let cyl = jacobian_row(
        "equal-area-cylindrical",
        "texels-512x256",
        true,
        ratio("512x256", 1.0),
    );
    let ll = jacobian_row("lat-long", "texels-512x256", true, ratio("512x256", 162.97));
    let c = c2(&[cyl.clone(), ll.clone()]);
    assert_eq!(c.verdict, ClaimVerdict::Reproduced, "{}", c.measured);
    assert!(
        c.measured
            .contains("lat-long max/min = 162.9700 at 512x256"),
        "{}",
        c.measured
    );
    let d =
        crate::checks::distortion::texel_distortion(&crate::maps::EqualAreaCylindrical, 512, 256);
    let shape = jacobian_row(
        "equal-area-cylindrical",
        "distortion-512x256",
        true,
        Figures::Distortion(d),
    );
    let c = c2(&[cyl, ll.clone(), shape]);
    assert_eq!(c.verdict, ClaimVerdict::Qualified);
    assert!(
        c.measured.contains("but equal area is not equal shape"),
        "{}",
        c.measured
    );
    assert_eq!(c2(&[ll]).verdict, ClaimVerdict::Pending);
}
