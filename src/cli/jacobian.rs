//! `hatbox jacobian [--json] [--map NAME]...`: the area-element check, as a table or JSON.

use super::stdout::{say, say_raw};
use super::Outcome;
use hatbox::checks::distortion::{default_grid, texel_distortion};
use hatbox::checks::jacobian::{
    build_with_defaults, jacobian_check_with, JacobianConfig, JacobianReport,
};

#[derive(clap::Args, Debug)]
pub struct JacobianArgs {
    /// Print the full report as JSON instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Check only this map (repeatable); default: every map.
    #[arg(long = "map", value_name = "NAME")]
    pub maps: Vec<String>,
}

pub fn run(args: &JacobianArgs) -> anyhow::Result<Outcome> {
    let maps = if args.maps.is_empty() {
        hatbox::maps::catalog()
    } else {
        args.maps
            .iter()
            .map(|n| hatbox::maps::by_name(n))
            .collect::<Result<Vec<_>, _>>()?
    };
    let samplers = build_with_defaults(&hatbox::samplers::catalog());
    let report = jacobian_check_with(&maps, &samplers, &JacobianConfig::default());
    let shapes: Vec<_> = maps
        .iter()
        .map(|m| {
            let (w, h) = default_grid(m.as_ref());
            texel_distortion(m.as_ref(), w, h)
        })
        .collect();
    if args.json {
        let mut v = serde_json::to_value(&report)?;
        v["distortion"] = serde_json::to_value(&shapes)?;
        say!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        say!("Texel shape (informational): anisotropy sigma_max / sigma_min of [dF/du / W, dF/dv / H] at texel centres");
        say!(
            "{:<24} {:>9} {:>10} {:>14} {:>8} {:>8}",
            "map",
            "grid",
            "max",
            "at theta",
            "median",
            "> 4"
        );
        for d in &shapes {
            say!(
                "{:<24} {:>9} {:>10.2} {:>10.2} deg {:>8.3} {:>7.1}%",
                d.map,
                format!("{}x{}", d.width, d.height),
                d.max_anisotropy,
                d.max_at_theta.to_degrees(),
                d.median_anisotropy,
                100.0 * d.fraction_above_4
            );
        }
        say!();
        say_raw!("{}", table(&report));
    }
    Ok(if report.passed {
        Outcome::Pass
    } else {
        Outcome::Fail
    })
}

fn opt(x: Option<f64>) -> String {
    x.map_or_else(|| "-".to_string(), |v| format!("{v:.2e}"))
}

fn at(p: [f64; 2]) -> String {
    format!("({:.10}, {:.10})", p[0], p[1])
}

/// The readable form: the area elements, the texels, the samplers, then every bound.
fn table(r: &JacobianReport) -> String {
    let mut s = String::new();
    area_elements(&mut s, r);
    texels(&mut s, r);
    samplers(&mut s, r);
    bounds(&mut s, r);
    s
}

/// How the area element is measured, and one line a map.
fn area_elements(s: &mut String, r: &JacobianReport) {
    use std::fmt::Write;
    let g = &r.config.grid;
    let _ = writeln!(
        s,
        "Area element |dF/du x dF/dv| by Richardson-extrapolated finite differences of forward (f64),\n\
         on the {n}-division grid plus points {off:?} from the poles, the seam and the folds.\n\
         dev = |J_fd - J| / max(J, {floor:.2e}); central: the points where both stencils were\n\
         central; resolved: where Richardson's error estimate is <= {res:.0e} of J.\n",
        n = g.divisions,
        off = g.offsets,
        floor = r.analytic_floor,
        res = hatbox::checks::jacobian::RESOLUTION,
    );
    let _ = writeln!(
        s,
        "{:<23} {:>6} {:>9} {:>9}  {:<28} {:>9} {:>9} {:>10} {:>9}",
        "map",
        "points",
        "max dev",
        "estimate",
        "at (u, v)",
        "central",
        "resolved",
        "unresolved",
        "dev 4pi"
    );
    for m in &r.maps {
        let _ = writeln!(
            s,
            "{:<23} {:>6} {:>9.2e} {:>9.2e}  {:<28} {:>9.2e} {:>9.2e} {:>10} {:>9}",
            m.map,
            m.points - m.skipped_points,
            m.max_rel_dev_analytic,
            m.fd_error_estimate_at_max,
            at(m.max_rel_dev_analytic_at),
            m.max_rel_dev_analytic_central,
            m.max_rel_dev_analytic_resolved,
            m.unresolved_points,
            opt(m.max_rel_dev_4pi),
        );
    }
}

/// The texel solid angles of each map: ratios and sums.
fn texels(s: &mut String, r: &JacobianReport) {
    use std::fmt::Write;
    let _ = writeln!(
        s,
        "\nExact texel solid angles: max / min, and max |sum / 4 pi - 1| over the sizes"
    );
    for m in &r.maps {
        let [a, b] = m.texel_grids;
        let sum_dev = m
            .texel_sums
            .iter()
            .map(|t| t.rel_dev_4pi)
            .fold(0.0, f64::max);
        let sizes: Vec<String> = m
            .texel_sums
            .iter()
            .map(|t| format!("{}x{}", t.width, t.height))
            .collect();
        let _ = writeln!(
            s,
            "{:<23} {:>9}: {:<16.10} {:>9}: {:<16.10} sum dev {:.2e} ({})",
            m.map,
            format!("{}x{}", a[0], a[1]),
            m.texel_ratio_512x256,
            format!("{}x{}", b[0], b[1]),
            m.texel_ratio_4096x2048,
            sum_dev,
            sizes.join(", "),
        );
    }
}

/// Each sampler through a map: its pdf against the area element.
fn samplers(s: &mut String, r: &JacobianReport) {
    use std::fmt::Write;
    let samplers: Vec<_> = r
        .maps
        .iter()
        .flat_map(|m| m.samplers.iter().map(move |x| (m.map.as_str(), x)))
        .collect();
    let _ = writeln!(
        s,
        "\nMap-based samplers: max |pdf(forward(u, v)) * J(u, v) - 1| over the grid"
    );
    if samplers.is_empty() && r.sampler_errors.is_empty() {
        let _ = writeln!(s, "  (no sampler in the catalog names a map)");
    }
    for (map, x) in samplers {
        let _ = writeln!(
            s,
            "  {:<32} {:<23} {:>9}  {}{}",
            x.sampler,
            map,
            opt(x.max_rel_dev_pdf),
            x.max_rel_dev_pdf_at.map(at).unwrap_or_default(),
            if x.known_defect {
                "  (known defect, not gated)"
            } else {
                ""
            }
        );
    }
    for e in &r.sampler_errors {
        let _ = writeln!(s, "  {:<32} error: {}", e.sampler, e.error);
    }
}

/// Every bound with its verdict, and the check's verdict.
fn bounds(s: &mut String, r: &JacobianReport) {
    use std::fmt::Write;
    let _ = writeln!(s, "\nBounds:");
    for b in &r.bounds {
        let verdict = if b.passed { "pass" } else { "FAIL" };
        let _ = writeln!(
            s,
            "  {verdict}  {:<58} {:>10}  {}",
            b.id,
            opt(b.value),
            b.limit
        );
    }
    let _ = writeln!(s, "\nverdict: {}", if r.passed { "pass" } else { "FAIL" });
}
