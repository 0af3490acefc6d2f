//! `hatbox precision [--json]`: the precision sweep of every map and sampler in f32 and f64.

use super::stdout::{say, say_raw};
use hatbox::checks::precision::{
    precision_sweep, AngleStats, ConeRow, MapRow, PrecisionConfig, PrecisionReport, SamplerRow,
};
use hatbox::checks::uniformity::with_threads;
use std::fmt::Write;

#[derive(clap::Args, Debug)]
pub struct PrecisionArgs {
    /// Print the report as JSON instead of tables.
    #[arg(long)]
    pub json: bool,
    /// Run seed (random inputs are a pure function of it).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Random inputs per map or sampler and float type.
    #[arg(long, default_value_t = 100_000)]
    pub random_inputs: usize,
    /// Outputs per row of the cone table.
    #[arg(long, default_value_t = 100_000)]
    pub cone_samples: usize,
    /// Worker threads (default: all cores). The rows run in parallel; the report does not
    /// depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
}

/// Runs the sweep and prints it; `Fail` when a correct map or sampler breaks a bound.
pub fn run(args: &PrecisionArgs) -> anyhow::Result<super::Outcome> {
    let max = hatbox::checks::precision::MAX_SWEEP_INPUTS;
    if !(2..=max).contains(&args.cone_samples) {
        anyhow::bail!(
            "--cone-samples must be from 2 to {max}, got {}",
            args.cone_samples
        );
    }
    if args.random_inputs > max {
        anyhow::bail!(
            "--random-inputs must be at most {max}, got {}",
            args.random_inputs
        );
    }
    let config = PrecisionConfig {
        seed: args.seed,
        random_inputs: args.random_inputs,
        cone_samples: args.cone_samples,
        ..PrecisionConfig::default()
    };
    let report = with_threads(args.threads, || precision_sweep(&config))??;
    if args.json {
        say!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        say_raw!("{}", render(&report));
    }
    Ok(if report.passed {
        super::Outcome::Pass
    } else {
        super::Outcome::Fail
    })
}

fn e(x: f64) -> String {
    format!("{x:.2e}")
}

fn opt(x: Option<f64>) -> String {
    x.map_or_else(|| "-".to_string(), e)
}

fn verdict(passed: bool, gated: bool, defect: bool) -> &'static str {
    match (gated, defect, passed) {
        (true, _, true) => "pass",
        (true, _, false) => "FAIL",
        (false, true, true) => "defect, within bounds",
        (false, true, false) => "defect, breaks a bound",
        (false, false, true) => "shown, within bounds",
        (false, false, false) => "shown, breaks a bound",
    }
}

fn angle_cells(a: Option<&AngleStats>) -> String {
    match a {
        Some(a) => format!(
            "{:>10} {:>10} {:>6}",
            e(a.max),
            e(a.grid_step_at_worst),
            a.violations
        ),
        None => format!("{:>10} {:>10} {:>6}", "-", "-", "-"),
    }
}

fn map_line(out: &mut String, r: &MapRow) {
    let f = &r.forward;
    let _ = writeln!(
        out,
        "{:<22} {:<4} {:>7} {:>4} {:>9} {} {} {:>4}  {}",
        r.map,
        r.precision.name(),
        f.inputs,
        f.non_finite,
        e(f.max_norm_dev),
        angle_cells(f.angle.as_ref()),
        angle_cells(Some(&r.round_trip)),
        r.inverse_outside,
        verdict(r.passed, true, false)
    );
}

fn sampler_line(out: &mut String, r: &SamplerRow) {
    let all = || r.special.iter().chain([&r.random]);
    let inputs: usize = all().map(|v| v.inputs).sum();
    let rejected: usize = all().map(|v| v.rejected).sum();
    let non_finite: usize = all().map(|v| v.non_finite).sum();
    let norm = all().map(|v| v.max_norm_dev).fold(0.0, f64::max);
    // The worst angle over chosen and random inputs, with the grid step there; violations summed.
    let mut angle: Option<AngleStats> = None;
    for a in all().filter_map(|v| v.angle.as_ref()) {
        let violations = angle.as_ref().map_or(0, |b| b.violations) + a.violations;
        if angle.as_ref().is_none_or(|b| a.max > b.max) {
            angle = Some(a.clone());
        }
        if let Some(b) = angle.as_mut() {
            b.violations = violations;
        }
    }
    let _ = writeln!(
        out,
        "{:<26} {:<4} {:>7} {:>6} {:>4} {:>9} {}  {}",
        r.sampler,
        r.precision.name(),
        inputs,
        rejected,
        non_finite,
        e(norm),
        angle_cells(angle.as_ref()),
        verdict(r.passed, r.gated, r.defect)
    );
}

/// How a cone or lobe row stands against its bound: held to it, or shown.
fn bound_word(gated: bool, meets_bound: bool) -> &'static str {
    match (gated, meets_bound) {
        (true, true) => "holds",
        (true, false) => "FAIL",
        (false, true) => "holds (shown)",
        (false, false) => "collapsed (shown)",
    }
}

fn cone_line(out: &mut String, r: &ConeRow) {
    let bound = bound_word(r.gated, r.meets_bound);
    let _ = writeln!(
        out,
        "{:<13} {:<4} {:>9} {:>8} {:>9} {:>11} {:>10} {:>5}  {}",
        r.sampler,
        r.precision.name(),
        format!("{:e}", r.theta_max),
        r.distinct_polar_angles,
        e(r.ks_statistic),
        r.ks_p.to_string(),
        opt(r.max_rel_angle_error),
        r.non_finite,
        bound
    );
}

/// The report as tables.
fn render(r: &PrecisionReport) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "hatbox precision: seed {}, {} random inputs a row, {} samples a cone row",
        r.seed, r.random_inputs, r.cone_samples
    );
    let _ = writeln!(out, "uniforms: {}\n", r.uniforms);
    maps_table(&mut out, r);
    samplers_table(&mut out, r);
    cones_table(&mut out, r);
    lobes_table(&mut out, r);
    bounds_and_verdict(&mut out, r);
    out
}

/// Every map in each float type.
fn maps_table(out: &mut String, r: &PrecisionReport) {
    let _ = writeln!(
        out,
        "Maps: forward over chosen and random (u, v), against the f64 forward; round trip forward(inverse(w)) against w.\n\
         'grid' is the input-grid step g at the worst input, 'over' the inputs whose error exceeds 32u + 2g."
    );
    let _ = writeln!(
        out,
        "{:<22} {:<4} {:>7} {:>4} {:>9} {:>10} {:>10} {:>6} {:>10} {:>10} {:>6} {:>4}  verdict",
        "map",
        "type",
        "inputs",
        "nonf",
        "|norm-1|",
        "vs f64",
        "grid",
        "over",
        "round trip",
        "grid",
        "over",
        "out"
    );
    for m in &r.maps {
        map_line(out, m);
    }
}

/// Every catalog sampler in each float type.
fn samplers_table(out: &mut String, r: &PrecisionReport) {
    let _ = writeln!(
        out,
        "\nSamplers (theta_max {} where needed, lobe samplers at their listing parameter): chosen inputs through the warp form, then random ones",
        r.sweep_theta_max
    );
    let _ = writeln!(
        out,
        "{:<26} {:<4} {:>7} {:>6} {:>4} {:>9} {:>10} {:>10} {:>6}  verdict",
        "sampler", "type", "inputs", "rej", "nonf", "|norm-1|", "vs f64", "grid", "over"
    );
    for s in &r.samplers {
        sampler_line(out, s);
    }
}

/// The cone table, and where each collapsing cone sampler collapses.
fn cones_table(out: &mut String, r: &PrecisionReport) {
    let _ = writeln!(
        out,
        "\nCones about z: w = (1 - cos theta) / (1 - cos theta_max) against U(0,1); rel err = angle to the f64 reference / theta_max"
    );
    let _ = writeln!(
        out,
        "{:<13} {:<4} {:>9} {:>8} {:>9} {:>11} {:>10} {:>5}  bound",
        "sampler", "type", "theta_max", "distinct", "KS D", "KS p", "rel err", "nonf"
    );
    for c in &r.cones {
        cone_line(out, c);
    }
    for c in &r.cone_naive_collapse {
        let _ = match c.largest_failing_theta_max {
            Some(f) => writeln!(
                out,
                "{} in {} collapses at theta_max <= {f:e}{}",
                c.sampler,
                c.precision.name(),
                c.smallest_passing_theta_max
                    .map_or(String::new(), |p| format!(" (holds at {p:e})"))
            ),
            None => writeln!(
                out,
                "{} in {} holds at every swept theta_max",
                c.sampler,
                c.precision.name()
            ),
        };
    }
}

/// Every lobe sampler at its family's extreme parameters.
fn lobes_table(out: &mut String, r: &PrecisionReport) {
    let _ = writeln!(
        out,
        "\nLobes at their extreme parameters: w = the lobe's mass below the output's 1 - cos theta, against U(0,1)"
    );
    let _ = writeln!(
        out,
        "{:<13} {:<4} {:>16} {:>8} {:>9} {:>11} {:>5}  bound",
        "sampler", "type", "target", "distinct", "KS D", "KS p", "nonf"
    );
    for l in &r.lobes {
        let bound = bound_word(l.gated, l.meets_bound);
        let _ = writeln!(
            out,
            "{:<13} {:<4} {:>16} {:>8} {:>9} {:>11} {:>5}  {}",
            l.sampler,
            l.precision.name(),
            l.target,
            l.distinct_polar_angles,
            e(l.ks_statistic),
            l.ks_p.to_string(),
            l.non_finite,
            bound
        );
    }
}

/// The bounds, why they are what they are, and the verdict with every failure.
fn bounds_and_verdict(out: &mut String, r: &PrecisionReport) {
    let t = &r.tolerances;
    let _ = writeln!(
        out,
        "\nBounds: |norm-1| <= {} (f32), {} (f64); angle errors <= {}u + {}g rad; cone and lobe rows: > {} distinct polar angles and KS p > {}",
        e(t.norm_f32),
        e(t.norm_f64),
        t.angle_ulps,
        t.grid_steps,
        t.cone_min_distinct,
        t.cone_min_ks_p
    );
    let _ = writeln!(out, "({})", t.rationale);
    if r.passed {
        let _ = writeln!(
            out,
            "\nverdict: pass (every correct map and sampler within its bounds)"
        );
    } else {
        let _ = writeln!(out, "\nverdict: FAIL");
        for f in &r.failures {
            let _ = writeln!(out, "  {f}");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_sweep_renders_and_passes() {
        let args = PrecisionArgs {
            json: false,
            seed: 3,
            random_inputs: 2000,
            cone_samples: 20_000,
            threads: Some(1),
        };
        assert_eq!(run(&args).unwrap(), super::super::Outcome::Pass);
        let report = precision_sweep(&PrecisionConfig {
            random_inputs: 500,
            cone_samples: 5000,
            ..PrecisionConfig::default()
        })
        .unwrap();
        let text = render(&report);
        assert!(
            text.contains("cone-naive in f32 collapses at theta_max <= 1e-4"),
            "{text}"
        );
        assert!(text.contains("mutant:non-unit"));
    }
}
