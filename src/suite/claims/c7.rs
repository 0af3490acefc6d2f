//! Claim C7, "importance sampling is easiest in the equal-area map", decided from the envmap
//! kind's rows: correctness first, then the efficiency and ns-per-sample comparison
//! (suites/README.md, *Claims*).

use super::metric;
use crate::results::{CheckResult, ClaimVerdict};
use crate::suite::gate;

/// The lat-long sampler C7 compares against, and the equal-area ones it compares.
const LAT_LONG_SIN: &str = "envmap:lat-long-sin";
const EQUAL_AREA_SAMPLERS: [&str; 2] = [
    "envmap:equal-area-cylindrical",
    "envmap:equal-area-octahedral",
];
/// "Within 10% or better".
const C7_TOLERANCE: f64 = 0.9;

fn text<'a>(r: &'a CheckResult, key: &str) -> Option<&'a str> {
    r.metrics.get(key).and_then(|v| v.as_str())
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

fn versus(rows: &[&CheckResult], sampler: &str) -> Option<Versus> {
    let (mut le, mut lv, mut ns) = (0.0, 0.0, Vec::new());
    let mut pairs = 0usize;
    for r in rows.iter().filter(|r| text(r, "sampler") == Some(sampler)) {
        let integral = text(r, "integral");
        let same = |q: &&&CheckResult| {
            text(q, "sampler") == Some(LAT_LONG_SIN) && text(q, "integral") == integral
        };
        let family = |q: &CheckResult| q.metrics.get(gate::FAMILY).cloned();
        let Some(l) = rows
            .iter()
            .filter(same)
            .find(|q| family(q) == family(r))
            .or_else(|| rows.iter().find(same))
        else {
            continue;
        };
        let (Some(e), Some(el), Some(n), Some(nl)) = (
            metric(r, "efficiency"),
            metric(l, "efficiency"),
            metric(r, "ns_per_sample"),
            metric(l, "ns_per_sample"),
        ) else {
            continue;
        };
        let (v, vl) = (
            metric(r, "inverse_variance_per_sample").unwrap_or(f64::NAN),
            metric(l, "inverse_variance_per_sample").unwrap_or(f64::NAN),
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
        sampler: sampler.trim_start_matches("envmap:").to_string(),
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
/// issue on the sun-and-sky scene (else the first scene with efficiency rows): each
/// equal-area sampler against lat-long with sin(theta), by the `efficiency-sun-positions`
/// rows when present (the mean over sun positions), else by the per-integral rows.
/// Reproduced when every equal-area sampler's efficiency is at least 0.9 times lat-long's
/// and it is faster per sample in every pair of side-by-side timings; refuted when every
/// equal-area sampler is below 0.9 on efficiency and on inverse variance and slower in every
/// timing; qualified otherwise, saying which way it went (a tie within the timing noise is
/// not "faster").
pub(super) fn envmap_efficiency(ev: &[&CheckResult]) -> (ClaimVerdict, String) {
    let failed: Vec<&str> = ev
        .iter()
        .filter(|r| gate::counts(r) && !r.passed)
        .map(|r| r.id.as_str())
        .collect();
    let gated = ev.iter().filter(|r| gate::counts(r)).count();
    if !failed.is_empty() {
        return (
            ClaimVerdict::Refuted,
            format!(
                "{} of {gated} gated envmap rows failed: {}",
                failed.len(),
                failed.join(", ")
            ),
        );
    }
    let eff: Vec<&CheckResult> = ev
        .iter()
        .copied()
        .filter(|r| metric(r, "efficiency").is_some() && text(r, "sampler").is_some())
        .collect();
    let Some(first) = eff.first() else {
        return (
            ClaimVerdict::Pending,
            format!("{gated} gated envmap rows passed, but no efficiency rows (the envmap test `efficiency`) to decide the comparison"),
        );
    };
    let scene = if eff.iter().any(|r| text(r, "scene") == Some("sun-and-sky")) {
        "sun-and-sky"
    } else {
        text(first, "scene").unwrap_or("?")
    };
    let of_scene: Vec<&CheckResult> = eff
        .iter()
        .copied()
        .filter(|r| text(r, "scene") == Some(scene))
        .collect();
    let (study, single): (Vec<&CheckResult>, Vec<&CheckResult>) = of_scene
        .iter()
        .partition(|r| text(r, "integral") == Some("sun-positions"));
    let compare = |rows: &[&CheckResult]| -> Vec<Versus> {
        EQUAL_AREA_SAMPLERS
            .iter()
            .filter_map(|s| versus(rows, s))
            .collect()
    };
    let (by_study, by_single) = (compare(&study), compare(&single));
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
    let size = text(first, "map_size").unwrap_or("?");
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
    let verdict = if decisive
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
    };
    (verdict, measured)
}

#[cfg(test)]
mod tests {
    use super::super::decide;
    use super::super::tests::{claim, row};
    use crate::results::{CheckResult, ClaimVerdict, Expect, Outcome};

    fn eff(sampler: &str, integral: &str, efficiency: f64, inv_var: f64, ns: f64) -> CheckResult {
        let mut r = row(
            &format!("e/sun-and-sky/f64/efficiency-{integral}@{sampler}"),
            "sun-and-sky",
            Expect::Accept,
            Outcome::Accept,
            false,
        );
        r.kind = "envmap".into();
        r.p_value = None;
        let m = &mut r.metrics;
        m.insert("gate".into(), false.into());
        m.insert("sampler".into(), format!("envmap:{sampler}").into());
        m.insert("scene".into(), "sun-and-sky".into());
        m.insert("integral".into(), integral.into());
        m.insert("efficiency".into(), efficiency.into());
        m.insert("inverse_variance_per_sample".into(), inv_var.into());
        m.insert("ns_per_sample".into(), ns.into());
        r
    }

    #[test]
    fn c7_weighs_efficiency_and_time_against_lat_long() {
        let c7 = |rows: &[CheckResult]| decide(&[claim("C7", &["e"])], rows)[0].clone();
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
        let mut study = [
            eff("lat-long-sin", "sun-positions", 100.0, 1.0, 60.0),
            eff("equal-area-cylindrical", "sun-positions", 99.0, 1.0, 59.0),
        ];
        study[1]
            .metrics
            .insert("family".into(), "e/sun-and-sky/f64".into());
        study[0]
            .metrics
            .insert("family".into(), "e/sun-and-sky/f64".into());
        let c = c7(&[
            ll.clone(),
            cyl(50.0, 0.6, 55.0),
            study[0].clone(),
            study[1].clone(),
        ]);
        assert_eq!(c.verdict, ClaimVerdict::Reproduced, "{}", c.measured);
        assert!(
            c.measured.contains("averaged over sun positions"),
            "{}",
            c.measured
        );
        // A failed gated row refutes; no efficiency rows leave it pending.
        let mut broken = row(
            "e/x/f64/pdf@equal-area-cylindrical",
            "x",
            Expect::Accept,
            Outcome::Reject,
            false,
        );
        broken.p_value = None;
        assert_eq!(c7(&[broken, ll.clone()]).verdict, ClaimVerdict::Refuted);
        let mut fine = row(
            "e/x/f64/pdf@equal-area-cylindrical",
            "x",
            Expect::Accept,
            Outcome::Accept,
            true,
        );
        fine.p_value = None;
        assert_eq!(c7(&[fine]).verdict, ClaimVerdict::Pending);
    }
}
