//! `hatbox check`: the whole uniformity family on directions written by any program.

use super::stdout::say;
use super::Outcome;
use hatbox::checks::reported_pdf::ReportedPdfTap;
use hatbox::checks::uniformity::{
    with_threads, DirectionReader, FamilyResult, FamilySpec, FamilyVerdict, UniformityFamily,
};
use hatbox::real::Precision;
use hatbox::sample_files::{open_samples, SampleFormat, StoredPrecision};
use hatbox::stats::vectors::VectorStats;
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
or the check fails naming the first record that does not.\n\nWith --expect reported, an N x 4 file is \
tested against the pdfs it reports alone, for samplers whose pdf hatbox cannot evaluate: in every cell the \
mean of 1/pdf must be the cell's solid angle inside --support (declare where the pdf is positive). The \
first eighth of the file fits the cells and is not tested; the serial tests run as well.\n\nExit codes: 0 every test held, 1 a test or a vector check failed, 2 the file or the \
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
    /// phong:EXPONENT (0..=1e8: (n + 1) / (2 pi) cos^n theta) | ggx-visible:ALPHA:THETA_I
    /// (visible normals from wi at theta_i in the xz-plane) | ggx-reflected:ALPHA:THETA_O
    /// (the directions reflected about them) | reported (an N x 4 file
    /// against the pdf reported beside each direction, on --support).
    #[arg(long, value_name = "TARGET")]
    pub expect: String,
    /// With --expect reported: where the sampler's pdf is positive (it cannot be found from
    /// the samples): sphere (default) | hemisphere | cap:THETA_MAX, each about --axis or
    /// @X,Y,Z; repeat to intersect (GGX visible normals: --support hemisphere --support
    /// hemisphere@WI).
    #[arg(long, value_name = "SUPPORT")]
    pub support: Vec<String>,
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

/// The records a file holds, from its length: the family's partition sizes depend on n, which
/// a stream does not know in advance. 1e7 when the length is unknown (a pipe).
pub fn records_hint(
    path: &std::path::Path,
    format: SampleFormat,
    precision: Precision,
    columns: usize,
) -> u64 {
    let bytes_per_record = match (format, precision) {
        (SampleFormat::Text, _) => text_line_length(path).unwrap_or(7 * columns as u64),
        (_, Precision::F32) => 4 * columns as u64,
        (_, Precision::F64) => 8 * columns as u64,
    };
    std::fs::metadata(path)
        .ok()
        .filter(|m| m.is_file())
        .map(|m| m.len() / bytes_per_record)
        .unwrap_or(10_000_000)
        .max(1)
}

/// The mean length of the first lines of a text file (up to 64 KiB of them).
fn text_line_length(path: &std::path::Path) -> Option<u64> {
    use std::io::Read;
    let mut head = Vec::with_capacity(1 << 16);
    std::fs::File::open(path)
        .ok()?
        .take(1 << 16)
        .read_to_end(&mut head)
        .ok()?;
    let lines = head.iter().filter(|&&b| b == b'\n').count() as u64;
    (lines > 0).then(|| (head.len() as u64 / lines).max(1))
}

/// Opens `--samples` in its format: the reader, the format and the data's precision.
pub fn open(
    args: &CheckArgs,
) -> Result<(Box<dyn DirectionReader>, SampleFormat, Precision), HatboxError> {
    let format = match &args.format {
        Some(f) => SampleFormat::parse(f)?,
        None => SampleFormat::from_extension(&args.samples).ok_or_else(|| {
            HatboxError::Invalid(format!(
                "{}: cannot tell the format from the name; pass --format npy|f32|f64|f32x4|f64x4|text",
                args.samples.display()
            ))
        })?,
    };
    let (reader, stored) = open_samples(&args.samples, format)?;
    let precision = match stored {
        StoredPrecision::F32 => Precision::F32,
        _ => Precision::F64,
    };
    Ok((reader, format, precision))
}

pub fn run(args: &CheckArgs) -> anyhow::Result<Outcome> {
    if !(args.alpha > 0.0 && args.alpha < 1.0) {
        return Err(
            HatboxError::Invalid(format!("--alpha {} is outside (0, 1)", args.alpha)).into(),
        );
    }
    if args.expect == "reported" {
        return super::check_reported::run(args);
    }
    if !args.support.is_empty() {
        return Err(HatboxError::Invalid(
            "--support is for --expect reported; a target knows its own support".into(),
        )
        .into());
    }
    let target = Target::parse(&args.expect, parse_axis(&args.axis)?)?;
    let (mut reader, format, precision) = open(args)?;
    let n_hint = records_hint(&args.samples, format, precision, reader.columns());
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
    let result = family.evaluate(data);
    let verdict = result.verdict(args.alpha);
    if let Some(e) = nothing_tested(&verdict, result.n, &args.samples) {
        return Err(e.into());
    }
    let (verdict_name, summary) = with_record_failures(&verdict, &reported_failures);
    if args.json {
        let mut out = family_json(&(verdict_name, summary), &verdict, &result, precision);
        out.extend([
            (
                "max_cell_probability_error".into(),
                serde_json::json!(result.max_cell_probability_error),
            ),
            (
                "pdf_integral".into(),
                serde_json::json!(result.pdf_integral),
            ),
            ("reported_pdf".into(), serde_json::json!(reported)),
            (
                "reported_pdf_failures".into(),
                serde_json::json!(reported_failures),
            ),
        ]);
        say!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        print_family(&verdict, &result, precision)?;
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

/// The keys every `check --json` object has: the verdict and its one line, `n`, the target,
/// the level, the tests with their Holm decisions, the skipped ones and the vector checks.
pub fn family_json(
    (verdict_name, summary): &(&str, String),
    verdict: &FamilyVerdict,
    result: &FamilyResult,
    precision: Precision,
) -> serde_json::Map<String, serde_json::Value> {
    let (tests, skipped) = tests_json(verdict, result);
    let v = serde_json::json!({
        "verdict": verdict_name,
        "summary": summary,
        "n": result.n,
        "target": result.target,
        "alpha": verdict.alpha,
        "correction": "holm",
        "tests": tests,
        "skipped": skipped,
        "vectors": vectors_json(&result.vectors, precision),
    });
    match v {
        serde_json::Value::Object(m) => m,
        _ => serde_json::Map::new(),
    }
}

/// The table's header line and the table of tests.
pub fn print_family(
    verdict: &FamilyVerdict,
    result: &FamilyResult,
    precision: Precision,
) -> anyhow::Result<()> {
    say!(
        "{} directions ({}) against {} at alpha {} (Holm)",
        result.n,
        precision.name(),
        result.target,
        verdict.alpha
    );
    print_tests(verdict)
}

/// The JSON rows of the tests that ran, with their Holm decisions, and of those skipped.
pub fn tests_json(
    verdict: &FamilyVerdict,
    result: &FamilyResult,
) -> (Vec<serde_json::Value>, Vec<serde_json::Value>) {
    let tests = verdict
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
    let skipped = verdict
        .skipped
        .iter()
        .map(|(n, why)| serde_json::json!({"name": n, "reason": why}))
        .collect();
    (tests, skipped)
}

/// The vector checks as JSON.
pub fn vectors_json(v: &VectorStats, precision: Precision) -> serde_json::Value {
    serde_json::json!({
        "non_finite": v.non_finite, "first_non_finite": v.first_non_finite,
        "max_norm_error": v.max_norm_error, "non_unit": v.non_unit,
        "first_non_unit": v.first_non_unit, "out_of_support": v.out_of_support,
        "first_out_of_support": v.first_out_of_support,
        "norm_tolerance": hatbox::stats::vectors::norm_tolerance(precision),
    })
}

/// The table of tests, the skipped ones and the failed vector checks.
pub fn print_tests(verdict: &FamilyVerdict) -> anyhow::Result<()> {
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
    Ok(())
}

/// An error when no test ran and no vector check failed: a gate never passes on nothing.
pub fn nothing_tested(
    verdict: &FamilyVerdict,
    n: u64,
    path: &std::path::Path,
) -> Option<HatboxError> {
    if !(verdict.rows.is_empty() && verdict.vector_failures.is_empty()) {
        return None;
    }
    let reasons: Vec<String> = verdict
        .skipped
        .iter()
        .map(|(n, r)| format!("{n}: {r}"))
        .collect();
    Some(HatboxError::input(
        path,
        format!("{n} directions"),
        format!(
            "too few directions for any test to be trusted ({})",
            reasons.join("; ")
        ),
    ))
}

/// The verdict's name and one-line summary, failed when a record failed a check of its
/// reported pdf: that is evidence of its own, so a file whose directions pass but whose pdfs
/// are wrong fails, and says so.
pub fn with_record_failures(
    verdict: &FamilyVerdict,
    failures: &[String],
) -> (&'static str, String) {
    if failures.is_empty() || !verdict.passed && !verdict.inconclusive {
        (verdict.name(), verdict.one_line())
    } else {
        (
            "fail",
            format!(
                "FAIL: the reported pdfs: {} (the directions alone: {})",
                failures.join("; "),
                verdict.one_line()
            ),
        )
    }
}
