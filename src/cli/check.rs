//! `hatbox check`: the whole uniformity family on directions written by any program.

use super::stdout::say;
use super::Outcome;
use hatbox::checks::reported_pdf::ReportedPdfTap;
use hatbox::checks::uniformity::{with_threads, FamilySpec, UniformityFamily};
use hatbox::real::Precision;
use hatbox::sample_files::{open_samples, SampleFormat, StoredPrecision};
use hatbox::targets::Target;
use hatbox::HatboxError;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
#[command(
    about = "Test directions made by any program against a target distribution",
    long_about = "Runs the whole uniformity family (chi-square on cube-map, HEALPix, lat-long and rotated \
partitions, and for a lobe target on cells fitted to it, Sobolev degrees 1-4, serial tests of successive directions, KS and Anderson-Darling on the \
marginals), Holm-corrected at --alpha, on directions read from a file, after checking that every vector \
is finite, unit and in the target's support.\n\nThe serial tests read the file in order: they ask \
whether each direction is independent of the one before it. Pass --unordered for a file whose order \
is not the order the directions were drawn in (sorted, or merged from threads in blocks), or for a \
low-discrepancy (quasi-Monte Carlo) sequence, which is dependent by design.\n\nAn N x 4 file holds, beside \
each direction, the pdf its sampler reported for it: every reported value must be finite and positive and \
agree with the target's pdf at that direction (relative error within 1e-3 for f32 data, 1e-6 for f64), \
or the check fails naming the first record that does not.\n\nExit codes: 0 every test held, 1 a test or a vector check failed, 2 the file or the \
arguments were wrong."
)]
pub struct CheckArgs {
    /// File of directions (`-` for standard input).
    #[arg(long, value_name = "FILE")]
    pub samples: PathBuf,
    /// npy (N x 3 or N x 4 float32/float64), f32 or f64 (raw little-endian triples), f32x4 or
    /// f64x4 (raw quadruples x y z pdf), text (x y z, or x y z pdf, a line). Default: from the
    /// file extension.
    #[arg(long, value_name = "FORMAT")]
    pub format: Option<String>,
    /// uniform | hemisphere | cosine | cap:THETA_MAX (radians) | vmf:KAPPA (0..=1e8) |
    /// hg:G (-1 < G < 1, G > 0 puts the mass around the axis) | ggx:ALPHA (1e-6..=100: GGX
    /// normals, density D(h) cos theta_h in the hemisphere about the axis) |
    /// phong:EXPONENT (0..=1e8: (n + 1) / (2 pi) cos^n theta).
    #[arg(long, value_name = "TARGET")]
    pub expect: String,
    /// Axis of hemisphere, cosine, cap and lobe targets.
    #[arg(long, value_name = "X,Y,Z", default_value = "0,0,1")]
    pub axis: String,
    /// Family-wise error rate (Holm-Bonferroni across the tests), in (0, 1).
    #[arg(long, default_value_t = 1e-3, value_parser = super::alpha_arg, allow_negative_numbers = true)]
    pub alpha: f64,
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// The file's order is not the drawing order, or it is a QMC sequence: skip the serial tests.
    #[arg(long)]
    pub unordered: bool,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

pub fn parse_axis(s: &str) -> Result<[f64; 3], HatboxError> {
    let v: Vec<f64> = s
        .split(',')
        .map(|t| t.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| HatboxError::Invalid(format!("--axis '{s}': expected three numbers x,y,z")))?;
    match v.as_slice() {
        [x, y, z] => Ok([*x, *y, *z]),
        _ => Err(HatboxError::Invalid(format!(
            "--axis '{s}': expected three numbers x,y,z"
        ))),
    }
}

pub fn run(args: &CheckArgs) -> anyhow::Result<Outcome> {
    if !(args.alpha > 0.0 && args.alpha < 1.0) {
        return Err(
            HatboxError::Invalid(format!("--alpha {} is outside (0, 1)", args.alpha)).into(),
        );
    }
    let target = Target::parse(&args.expect, parse_axis(&args.axis)?)?;
    let format = match &args.format {
        Some(f) => SampleFormat::parse(f)?,
        None => SampleFormat::from_extension(&args.samples).ok_or_else(|| {
            HatboxError::Invalid(format!(
                "{}: cannot tell the format from the name; pass --format npy|f32|f64|text",
                args.samples.display()
            ))
        })?,
    };
    let (mut reader, stored) = open_samples(&args.samples, format)?;
    let precision = match stored {
        StoredPrecision::F32 => Precision::F32,
        _ => Precision::F64,
    };
    // The family's partition sizes depend on n, which a stream does not know in advance: size
    // them for the file's length where it is known, else for 1e7 directions.
    let n_hint = std::fs::metadata(&args.samples)
        .ok()
        .filter(|m| m.is_file())
        .map(|m| match format {
            SampleFormat::F32 | SampleFormat::Npy if precision == Precision::F32 => m.len() / 12,
            SampleFormat::F32WithPdf => m.len() / 16,
            SampleFormat::F64WithPdf => m.len() / 32,
            SampleFormat::Text => m.len() / 20,
            _ => m.len() / 24,
        })
        .unwrap_or(10_000_000)
        .max(1);
    let mut spec = FamilySpec::default_for(target.clone(), n_hint, precision);
    if args.unordered {
        spec.serial = None;
    }
    let family = UniformityFamily::new(spec)?;
    let mut tap = ReportedPdfTap::new(reader.as_mut(), target.clone(), precision);
    let data = with_threads(args.threads, || family.run_reader(&mut tap, &|_| {}))??;
    let reported = (tap.stats.records > 0).then(|| tap.stats.clone());
    let reported_failures = reported.as_ref().map_or_else(Vec::new, |r| r.failures());
    if data.vectors.n == 0 {
        return Err(HatboxError::input(&args.samples, "end of file", "no directions").into());
    }
    let result = family.evaluate(&data);
    let verdict = result.verdict(args.alpha);
    if verdict.rows.is_empty() && verdict.vector_failures.is_empty() {
        let reasons: Vec<String> = verdict
            .skipped
            .iter()
            .map(|(n, r)| format!("{n}: {r}"))
            .collect();
        return Err(HatboxError::input(
            &args.samples,
            format!("{} directions", result.n),
            format!(
                "too few directions for any test to be trusted ({})",
                reasons.join("; ")
            ),
        )
        .into());
    }
    // The reported pdfs are evidence of their own: a file whose directions pass but whose pdfs
    // are wrong fails, and says so last.
    let (verdict_name, summary) =
        if reported_failures.is_empty() || !verdict.passed && !verdict.inconclusive {
            (verdict.name(), verdict.one_line())
        } else {
            (
                "fail",
                format!(
                    "FAIL: the reported pdfs: {} (the directions alone: {})",
                    reported_failures.join("; "),
                    verdict.one_line()
                ),
            )
        };
    if args.json {
        let tests: Vec<serde_json::Value> = verdict
            .rows
            .iter()
            .map(|r| {
                let range = result
                    .tests
                    .iter()
                    .find(|t| t.name == r.name)
                    .and_then(|t| t.cubature_p_range)
                    .map(|(lo, hi)| [lo.value, hi.value]);
                serde_json::json!({
                    "name": r.name, "statistic": r.statistic, "dof": r.dof,
                    "p_value": r.p_value.value, "p_value_is_bound": r.p_value.is_upper_bound,
                    "threshold": r.threshold, "passed": !r.rejected,
                    "cubature_p_range": range,
                })
            })
            .collect();
        let skipped: Vec<serde_json::Value> = verdict
            .skipped
            .iter()
            .map(|(n, why)| serde_json::json!({"name": n, "reason": why}))
            .collect();
        let v = &result.vectors;
        let out = serde_json::json!({
            "verdict": verdict_name,
            "summary": summary,
            "n": result.n,
            "target": result.target,
            "alpha": args.alpha,
            "correction": "holm",
            "tests": tests,
            "skipped": skipped,
            "vectors": {
                "non_finite": v.non_finite, "first_non_finite": v.first_non_finite,
                "max_norm_error": v.max_norm_error, "non_unit": v.non_unit,
                "first_non_unit": v.first_non_unit, "out_of_support": v.out_of_support,
                "first_out_of_support": v.first_out_of_support,
                "norm_tolerance": hatbox::stats::vectors::norm_tolerance(precision),
            },
            "max_cell_probability_error": result.max_cell_probability_error,
            "pdf_integral": result.pdf_integral,
            "reported_pdf": reported,
            "reported_pdf_failures": reported_failures,
        });
        say!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        say!(
            "{} directions ({}) against {} at alpha {} (Holm)",
            result.n,
            precision.name(),
            result.target,
            args.alpha
        );
        say!(
            "{:<28} {:>14} {:>8} {:>12} {:>10}  result",
            "test",
            "statistic",
            "dof",
            "p-value",
            "threshold"
        );
        for r in &verdict.rows {
            say!(
                "{:<28} {:>14.4} {:>8} {:>12} {:>10.2e}  {}",
                r.name,
                r.statistic,
                r.dof.map(|d| format!("{d}")).unwrap_or_default(),
                r.p_value.to_string(),
                r.threshold,
                if r.rejected { "REJECT" } else { "ok" }
            );
        }
        for (n, why) in &verdict.skipped {
            say!("{n:<28} skipped: {why}");
        }
        for f in &verdict.vector_failures {
            say!("vector check failed: {f}");
        }
        if let Some(r) = &reported {
            say!(
                "reported pdf: {} records, {} compared with the target's pdf, largest relative error {:.3e} (tolerance {:e})",
                r.records,
                r.compared,
                r.max_rel_error,
                r.tolerance
            );
            for f in &reported_failures {
                say!("reported pdf check failed: {f}");
            }
        }
        say!("max |norm - 1| = {:.3e}", result.vectors.max_norm_error);
        if let Some(i) = result.pdf_integral {
            say!(
                "target pdf: integral {:.12} +- {:.1e} by cubature; cell probabilities within {:.1e} (carried into every binned p-value)",
                i.value,
                i.abs_error,
                result.max_cell_probability_error
            );
        }
        say!("{summary}");
    }
    Ok(if verdict.passed && reported_failures.is_empty() {
        Outcome::Pass
    } else {
        Outcome::Fail
    })
}
