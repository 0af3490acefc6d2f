//! Claim C7, "importance sampling is easiest in the equal-area map", decided from the envmap
//! kind's rows: correctness first, then the efficiency and ns-per-sample comparison
//! (suites/README.md, *Claims*).

use crate::envmap::efficiency::{EfficiencyEvidence, EfficiencyOver};
use crate::envmap::EnvSamplerKind;
use crate::gate;
use crate::results::{CheckResult, ClaimVerdict};
use crate::suite::evidence::TypedEvidence;

/// The lat-long sampler C7 compares against, and the equal-area ones it compares.
const LAT_LONG_SIN: EnvSamplerKind = EnvSamplerKind::LatLongSin;
const EQUAL_AREA_SAMPLERS: [EnvSamplerKind; 2] = [
    EnvSamplerKind::EqualAreaCylindrical,
    EnvSamplerKind::EqualAreaOctahedral,
];
/// "Within 10% or better".
const C7_TOLERANCE: f64 = 0.9;

/// The efficiency figures of one evidence row, with the unit that made them.
#[derive(Clone, Copy)]
struct Eff<'a> {
    unit: &'a str,
    e: &'a EfficiencyEvidence,
}

/// One equal-area sampler against lat-long with sin(theta): geometric means over paired rows
/// (same unit where possible, same integral) of the efficiency ratio and the inverse-variance
/// ratio, and the median, smallest and largest ns-per-sample ratio.
struct Versus {
    sampler: String,
    pairs: usize,
    efficiency: f64,
    variance: f64,
    /// Median ns-per-sample ratio, and its extremes.
    ns: f64,
    ns_lo: f64,
    ns_hi: f64,
}

/// How the ns per sample compare: faster (or slower) in every pair of timings measured side
/// by side, else tied within the timing noise of a shared machine.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Speed {
    Faster,
    Tied,
    Slower,
}

impl Versus {
    fn speed(&self) -> Speed {
        if self.ns_hi < 1.0 {
            Speed::Faster
        } else if self.ns_lo > 1.0 {
            Speed::Slower
        } else {
            Speed::Tied
        }
    }
}

fn versus(rows: &[Eff<'_>], sampler: EnvSamplerKind) -> Option<Versus> {
    let (mut le, mut lv, mut ns) = (0.0, 0.0, Vec::new());
    let mut pairs = 0usize;
    for r in rows.iter().filter(|r| r.e.sampler == sampler) {
        let same = |q: &&Eff<'_>| q.e.sampler == LAT_LONG_SIN && q.e.over == r.e.over;
        let Some(l) = rows
            .iter()
            .filter(same)
            .find(|q| q.unit == r.unit)
            .or_else(|| rows.iter().find(same))
        else {
            continue;
        };
        let (Some(e), Some(el), Some(n), Some(nl)) = (
            r.e.efficiency,
            l.e.efficiency,
            r.e.ns_per_sample,
            l.e.ns_per_sample,
        ) else {
            continue;
        };
        let (v, vl) = (
            r.e.inverse_variance_per_sample.unwrap_or(f64::NAN),
            l.e.inverse_variance_per_sample.unwrap_or(f64::NAN),
        );
        le += (e / el).ln();
        lv += (v / vl).ln();
        ns.push(n / nl);
        pairs += 1;
    }
    if pairs == 0 {
        return None;
    }
    let med = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    Some(Versus {
        sampler: sampler.name().trim_start_matches("envmap:").to_string(),
        pairs,
        efficiency: (le / pairs as f64).exp(),
        variance: (lv / pairs as f64).exp(),
        ns_lo: ns.iter().copied().fold(f64::INFINITY, f64::min),
        ns_hi: ns.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        ns: med(ns),
    })
}

fn describe(v: &[Versus]) -> String {
    v.iter()
        .map(|x| {
            format!(
                "{} efficiency {:.2}x lat-long-sin's (inverse variance {:.2}x; ns per sample {:.2}x, {:.2}x to {:.2}x over {} side-by-side pairs)",
                x.sampler, x.efficiency, x.variance, x.ns, x.ns_lo, x.ns_hi, x.pairs
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// C7: every gated envmap row passed (else refuted), then the efficiency comparison of the
/// issue on the sun-and-sky scene (else the first scene with efficiency figures): each
/// equal-area sampler against lat-long with sin(theta), by the figures over sun positions
/// when present (the `efficiency-sun-positions` rows), else by the per-integral ones.
/// The figures are the typed ones behind the evidence rows (`typed`), finite efficiency only.
/// Reproduced when every equal-area sampler's efficiency is at least 0.9 times lat-long's
/// and it is faster per sample in every pair of side-by-side timings; refuted when every
/// equal-area sampler is below 0.9 on efficiency and on inverse variance and slower in every
/// timing; qualified otherwise, saying which way it went (a tie within the timing noise is
/// not "faster").
pub(super) fn envmap_efficiency(
    ev: &[&CheckResult],
    typed: &TypedEvidence,
) -> (ClaimVerdict, String) {
    let gated = match gated_rows_passed(ev) {
        Ok(gated) => gated,
        Err(refuted) => return refuted,
    };
    let eff: Vec<Eff<'_>> = ev
        .iter()
        .filter_map(|r| typed.envmap_efficiency(&r.id))
        .map(|(unit, e)| Eff { unit, e })
        .filter(|x| x.e.efficiency.is_some())
        .collect();
    let Some(first) = eff.first() else {
        return (
            ClaimVerdict::Pending,
            format!("{gated} gated envmap rows passed, but no efficiency rows (the envmap test `efficiency`) to decide the comparison"),
        );
    };
    let scene = if eff.iter().any(|r| r.e.scene == "sun-and-sky") {
        "sun-and-sky"
    } else {
        first.e.scene.as_str()
    };
    let (by_study, by_single) = comparisons(&eff, scene);
    let (decisive, how) = if !by_study.is_empty() {
        (
            &by_study,
            "averaged over sun positions (variance by quadrature, measured ns)",
        )
    } else {
        (
            &by_single,
            "at the scene's sun position (RMSE over repeats, per integral)",
        )
    };
    if decisive.is_empty() {
        return (
            ClaimVerdict::Pending,
            format!("{scene}: no equal-area efficiency row paired with an envmap:lat-long-sin row"),
        );
    }
    let size = format!("{}x{}", first.e.map_size.0, first.e.map_size.1);
    let mut measured = format!(
        "{gated} gated envmap rows passed; {scene} at {size}, {how}: {}",
        describe(decisive)
    );
    if !by_study.is_empty() && !by_single.is_empty() {
        measured.push_str(&format!(
            "; at the scene's own sun position (repeats): {}",
            describe(&by_single)
        ));
    }
    let verdict = weigh(decisive, &by_single, &mut measured);
    (verdict, measured)
}

/// How many gated envmap rows there are, when every one passed; else C7 refuted, naming the
/// rows that failed.
fn gated_rows_passed(ev: &[&CheckResult]) -> Result<usize, (ClaimVerdict, String)> {
    let failed: Vec<&str> = ev
        .iter()
        .filter(|r| gate::counts(r) && !r.passed)
        .map(|r| r.id.as_str())
        .collect();
    let gated = ev.iter().filter(|r| gate::counts(r)).count();
    if failed.is_empty() {
        Ok(gated)
    } else {
        Err((
            ClaimVerdict::Refuted,
            format!(
                "{} of {gated} gated envmap rows failed: {}",
                failed.len(),
                failed.join(", ")
            ),
        ))
    }
}

/// Each equal-area sampler against lat-long with sin(theta) on `scene`: by the figures over
/// sun positions, and by the per-integral ones (either may be empty).
fn comparisons(eff: &[Eff<'_>], scene: &str) -> (Vec<Versus>, Vec<Versus>) {
    let of_scene: Vec<Eff<'_>> = eff.iter().copied().filter(|r| r.e.scene == scene).collect();
    let (study, single): (Vec<Eff<'_>>, Vec<Eff<'_>>) = of_scene
        .iter()
        .partition(|r| r.e.over == EfficiencyOver::SunPositions);
    let compare = |rows: &[Eff<'_>]| -> Vec<Versus> {
        EQUAL_AREA_SAMPLERS
            .iter()
            .filter_map(|&s| versus(rows, s))
            .collect()
    };
    (compare(&study), compare(&single))
}

/// The verdict of the `decisive` comparisons (see [`envmap_efficiency`]); a qualified one
/// appends its caveats to `measured`.
fn weigh(decisive: &[Versus], by_single: &[Versus], measured: &mut String) -> ClaimVerdict {
    let eff_ok = |v: &Versus| v.efficiency >= C7_TOLERANCE;
    let var_ok = |v: &Versus| v.variance >= C7_TOLERANCE;
    // Speed is judged on the timings themselves: the per-integral rows when there are any
    // (the sun-position rows reuse their medians), every pair faster or slower.
    let speed = |v: &Versus| {
        by_single
            .iter()
            .find(|x| x.sampler == v.sampler)
            .unwrap_or(v)
            .speed()
    };
    if decisive
        .iter()
        .all(|v| eff_ok(v) && speed(v) == Speed::Faster)
    {
        ClaimVerdict::Reproduced
    } else if decisive
        .iter()
        .all(|v| !eff_ok(v) && !var_ok(v) && speed(v) == Speed::Slower)
    {
        ClaimVerdict::Refuted
    } else {
        let caveats: Vec<String> = decisive
            .iter()
            .map(|v| {
                let on_var = if var_ok(v) { "holds" } else { "fails" };
                let on_time = match speed(v) {
                    Speed::Faster => "faster per sample in every timing",
                    Speed::Tied => "per-sample time tied with lat-long's within the timing noise",
                    Speed::Slower => "slower per sample in every timing",
                };
                format!(
                    "{}: variance within 10% {on_var}, {on_time}, efficiency {}",
                    v.sampler,
                    if eff_ok(v) {
                        "within 10%"
                    } else {
                        "more than 10% lower"
                    }
                )
            })
            .collect();
        measured.push_str(&format!(". Caveat: {}", caveats.join("; ")));
        ClaimVerdict::Qualified
    }
}

#[cfg(test)]
mod tests {
    use super::super::decide;
    use super::super::tests::{claim, row};
    use crate::envmap::efficiency::{EfficiencyEvidence, EfficiencyOver};
    use crate::envmap::EnvSamplerKind;
    use crate::results::{CheckResult, ClaimResult, ClaimVerdict, Expect, Outcome};
    use crate::suite::evidence::{Figures, TypedEvidence};

    /// A row and the typed figures behind it, if any.
    type Row = (CheckResult, Option<EfficiencyEvidence>);

    fn eff(sampler: &str, integral: &str, efficiency: f64, inv_var: f64, ns: f64) -> Row {
        let mut r = row(
            &format!("e/sun-and-sky/f64/efficiency-{integral}@{sampler}"),
            "sun-and-sky",
            Expect::Accept,
            Outcome::Accept,
            false,
        );
        r.kind = "envmap".into();
        r.p_value = None;
        r.set_informational();
        let kind = EnvSamplerKind::ALL
            .into_iter()
            .find(|k| k.name() == format!("envmap:{sampler}"))
            .unwrap();
        let e = EfficiencyEvidence {
            sampler: kind,
            scene: "sun-and-sky".into(),
            map_size: (256, 128),
            over: if integral == "sun-positions" {
                EfficiencyOver::SunPositions
            } else {
                EfficiencyOver::Integral(integral.into())
            },
            efficiency: Some(efficiency),
            inverse_variance_per_sample: Some(inv_var),
            ns_per_sample: Some(ns),
        };
        (r, Some(e))
    }

    fn plain(r: CheckResult) -> Row {
        (r, None)
    }

    /// C7 of the rows, each row's figures made by the unit its id names.
    fn c7(rows: &[Row]) -> ClaimResult {
        let mut typed = TypedEvidence::default();
        for (r, e) in rows {
            if let Some(e) = e {
                let unit = r.id.rsplit_once('/').map_or(r.id.as_str(), |(u, _)| u);
                typed.insert(r.id.clone(), unit, Figures::EnvmapEfficiency(e.clone()));
            }
        }
        let rows: Vec<CheckResult> = rows.iter().map(|(r, _)| r.clone()).collect();
        decide(&[claim("C7", &["e"])], &rows, &typed)[0].clone()
    }

    #[test]
    fn c7_weighs_efficiency_and_time_against_lat_long() {
        let ll = eff("lat-long-sin", "power", 100.0, 1.0, 60.0);
        let cyl = |e, v, ns| eff("equal-area-cylindrical", "power", e, v, ns);
        let oct = |e, v, ns| eff("equal-area-octahedral", "power", e, v, ns);
        // Within 10% and faster, both: reproduced.
        let c = c7(&[ll.clone(), cyl(95.0, 0.9, 55.0), oct(120.0, 1.1, 59.0)]);
        assert_eq!(c.verdict, ClaimVerdict::Reproduced, "{}", c.measured);
        assert!(
            c.measured
                .contains("equal-area-cylindrical efficiency 0.95x"),
            "{}",
            c.measured
        );
        assert!(
            c.measured.contains("sun-and-sky at 256x128"),
            "{}",
            c.measured
        );
        // Same variance, slower: qualified, and the caveat says which way.
        let c = c7(&[ll.clone(), cyl(92.0, 1.0, 65.0), oct(120.0, 1.1, 59.0)]);
        assert_eq!(c.verdict, ClaimVerdict::Qualified, "{}", c.measured);
        assert!(
            c.measured.contains("slower per sample in every timing"),
            "{}",
            c.measured
        );
        // Two timings that disagree on which is faster: a tie, not "faster".
        let c = c7(&[
            ll.clone(),
            eff("lat-long-sin", "irradiance+z", 100.0, 1.0, 60.0),
            cyl(100.0, 1.0, 58.0),
            eff("equal-area-cylindrical", "irradiance+z", 100.0, 1.0, 62.0),
        ]);
        assert_eq!(c.verdict, ClaimVerdict::Qualified, "{}", c.measured);
        assert!(c.measured.contains("tied"), "{}", c.measured);
        // Worse variance, slower, less efficient, both: refuted.
        let c = c7(&[ll.clone(), cyl(50.0, 0.6, 70.0), oct(40.0, 0.5, 80.0)]);
        assert_eq!(c.verdict, ClaimVerdict::Refuted, "{}", c.measured);
        // The mean over sun positions decides when present.
        let c = c7(&[
            ll.clone(),
            cyl(50.0, 0.6, 55.0),
            eff("lat-long-sin", "sun-positions", 100.0, 1.0, 60.0),
            eff("equal-area-cylindrical", "sun-positions", 99.0, 1.0, 59.0),
        ]);
        assert_eq!(c.verdict, ClaimVerdict::Reproduced, "{}", c.measured);
        assert!(
            c.measured.contains("averaged over sun positions"),
            "{}",
            c.measured
        );
        // An efficiency that is not finite (an estimate exact every time) is passed by.
        let mut exact = cyl(95.0, 0.9, 55.0);
        exact.1.as_mut().unwrap().efficiency = None;
        assert_eq!(c7(&[ll.clone(), exact]).verdict, ClaimVerdict::Pending);
        // A failed gated row refutes; no efficiency figures leave it pending.
        let mut broken = row(
            "e/x/f64/pdf@equal-area-cylindrical",
            "x",
            Expect::Accept,
            Outcome::Reject,
            false,
        );
        broken.p_value = None;
        assert_eq!(
            c7(&[plain(broken), ll.clone()]).verdict,
            ClaimVerdict::Refuted
        );
        let mut fine = row(
            "e/x/f64/pdf@equal-area-cylindrical",
            "x",
            Expect::Accept,
            Outcome::Accept,
            true,
        );
        fine.p_value = None;
        assert_eq!(c7(&[plain(fine)]).verdict, ClaimVerdict::Pending);
        // Figures of a row outside the claim's evidence are not read.
        let (mut other, e) = cyl(95.0, 0.9, 55.0);
        other.id = "f/sun-and-sky/f64/efficiency-power@equal-area-cylindrical".into();
        assert_eq!(c7(&[(other, e), ll.clone()]).verdict, ClaimVerdict::Pending);
    }
}
