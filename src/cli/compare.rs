//! `hatbox compare`: do two samplers draw the same law of directions? From two files any
//! program wrote, two catalog samplers, or one of each.

use super::check::parse_axis;
use super::stdout::say;
use super::Outcome;
use hatbox::checks::compare::{
    compare_reported_pdfs, cost_side_by_side, ComparisonFamily, ComparisonResult, ComparisonSpec,
    CostSideBySide, PdfComparison, StreamSummary,
};
use hatbox::checks::uniformity::{with_threads, FamilyVerdict};
use hatbox::real::Precision;
use hatbox::rng::stream_id;
use hatbox::sample_files::{open_samples, SampleFormat, StoredPrecision};
use hatbox::samplers::{build, SamplerParams};
use hatbox::HatboxError;
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
#[command(
    about = "Test whether two samplers draw the same distribution of directions, and bound how far apart they are",
    long_about = "Runs the two-sample family on sample A and sample B, each a file of directions \
(every format `check` reads) or a catalog sampler: chi-square homogeneity on cube-map, HEALPix, \
lat-long and rotated partitions (cells pooled by the pooled counts), Hotelling's T^2 on the mean \
spherical harmonics of degrees 1-4, two-sample Kolmogorov-Smirnov and Anderson-Darling on w = cos \
theta and phi about --axis, and the serial tests of each stream; Holm-corrected at --alpha. Unequal \
sample counts are fine. No target or pdf is needed: the null is \"A and B draw the same law\".\n\n\
Beside the verdict it bounds, at confidence 1 - alpha, the total variation between the two laws on \
the 96 cells of cube:4 and their largest cell density ratio, and states the smallest epsilon the \
sample counts can certify. With --epsilon E the gate also requires the bound to be below E. Two \
catalog samplers are also timed side by side (ns per sample, uniforms per sample).\n\n\
Exit codes: 0 no test told A from B (and the bound certified --epsilon), 1 a test or a vector \
check failed, a test could not run, or the bound did not certify --epsilon, 2 a file or an \
argument was wrong."
)]
pub struct CompareArgs {
    /// File of directions for sample A (`-` for standard input).
    #[arg(
        long,
        value_name = "FILE",
        required_unless_present = "a_sampler",
        conflicts_with = "a_sampler"
    )]
    pub a: Option<PathBuf>,
    /// File of directions for sample B.
    #[arg(
        long,
        value_name = "FILE",
        required_unless_present = "b_sampler",
        conflicts_with = "b_sampler"
    )]
    pub b: Option<PathBuf>,
    /// Catalog sampler for sample A (`hatbox list`), instead of a file.
    #[arg(long, value_name = "NAME")]
    pub a_sampler: Option<String>,
    /// Catalog sampler for sample B.
    #[arg(long, value_name = "NAME")]
    pub b_sampler: Option<String>,
    /// Directions drawn from each catalog sampler.
    #[arg(long, default_value_t = 1_000_000)]
    pub samples: u64,
    /// Precision of the catalog samplers: f32 or f64.
    #[arg(long, default_value = "f64")]
    pub precision: String,
    /// Seed of the catalog samplers' streams.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The files' format (as `check --format`); default: from each file's extension.
    #[arg(long, value_name = "FORMAT")]
    pub format: Option<String>,
    /// Axis of the marginal tests.
    #[arg(long, value_name = "X,Y,Z", default_value = "0,0,1")]
    pub axis: String,
    /// Family-wise error rate (Holm), and 1 - the confidence of the equivalence bounds.
    #[arg(long, default_value_t = 1e-3, value_parser = super::alpha_arg, allow_negative_numbers = true)]
    pub alpha: f64,
    /// Also require the total variation bound to be below this.
    #[arg(long, value_parser = super::positive_arg)]
    pub epsilon: Option<f64>,
    /// Also chi-square homogeneity on RINGSxSECTORS cells fitted to the pooled sample about
    /// --axis (rings of equal pooled count): resolves a narrow lobe. Needs every direction's
    /// marginals (at most 2^22 a sample).
    #[arg(long, value_name = "RINGSxSECTORS")]
    pub pooled_rings: Option<String>,
    /// Largest relative difference of the reported pdfs of two N x 4 files at coincident
    /// directions.
    #[arg(long, value_parser = super::positive_arg, default_value_t = hatbox::checks::compare::pdfs::DEFAULT_PDF_TOLERANCE)]
    pub pdf_tolerance: f64,
    /// Do not time two catalog samplers.
    #[arg(long)]
    pub no_timing: bool,
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Where one sample comes from.
enum Side {
    File(PathBuf),
    Sampler(String),
}

impl Side {
    fn of(file: &Option<PathBuf>, sampler: &Option<String>) -> Side {
        match (file, sampler) {
            (Some(f), _) => Side::File(f.clone()),
            (None, Some(s)) => Side::Sampler(s.clone()),
            // clap requires one of the two.
            (None, None) => Side::Sampler(String::new()),
        }
    }

    fn describe(&self) -> String {
        match self {
            Side::File(p) => p.display().to_string(),
            Side::Sampler(s) => format!("sampler {s}"),
        }
    }
}

fn format_of(path: &Path, given: &Option<String>) -> Result<SampleFormat, HatboxError> {
    match given {
        Some(f) => SampleFormat::parse(f),
        None => SampleFormat::from_extension(path).ok_or_else(|| {
            HatboxError::Invalid(format!(
                "{}: cannot tell the format from the name; pass --format npy|f32|f64|text",
                path.display()
            ))
        }),
    }
}

/// About how many directions a side holds, to size the partitions before streaming: a
/// file's length over the bytes of a record (12 assumed for npy and 20 for text), 1e7 for a
/// stream of unknown length.
fn expected_directions(side: &Side, args: &CompareArgs) -> Result<u64, HatboxError> {
    let Side::File(path) = side else {
        return Ok(args.samples);
    };
    let bytes_per_record = match format_of(path, &args.format)? {
        SampleFormat::F32 | SampleFormat::Npy => 12,
        SampleFormat::F32WithPdf => 16,
        SampleFormat::F64 => 24,
        SampleFormat::F64WithPdf => 32,
        SampleFormat::Text => 20,
    };
    Ok(std::fs::metadata(path)
        .ok()
        .filter(|m| m.is_file())
        .map_or(10_000_000, |m| m.len() / bytes_per_record)
        .max(1))
}

/// `RINGSxSECTORS`, each from 1 to 4096.
fn parse_rings(s: &str) -> Result<(usize, usize), HatboxError> {
    let side = |t: &str| t.parse::<usize>().ok().filter(|n| (1..=4096).contains(n));
    s.split_once('x')
        .and_then(|(r, k)| Some((side(r)?, side(k)?)))
        .ok_or_else(|| {
            HatboxError::Invalid(format!(
                "--pooled-rings '{s}': expected RINGSxSECTORS, two integers from 1 to 4096, as in 16x4"
            ))
        })
}

fn summarize(
    family: &ComparisonFamily,
    side: &Side,
    label: &str,
    args: &CompareArgs,
    precision: Precision,
) -> Result<StreamSummary, HatboxError> {
    match side {
        Side::File(path) => {
            let (mut reader, stored) = open_samples(path, format_of(path, &args.format)?)?;
            let precision = match stored {
                StoredPrecision::F32 => Precision::F32,
                _ => Precision::F64,
            };
            let s = family.summarize_reader(reader.as_mut(), precision)?;
            if s.vectors.n == 0 {
                return Err(HatboxError::input(path, "end of file", "no directions"));
            }
            Ok(s)
        }
        Side::Sampler(name) => {
            let sampler = build(name, &SamplerParams::default())?;
            let stream = stream_id(&format!("compare/{label}/{name}"));
            Ok(family.summarize_sampler(
                sampler.as_ref(),
                precision,
                args.samples,
                args.seed,
                stream,
            ))
        }
    }
}

/// The two files' reported pdfs compared, when both are files of 4 columns (read again, in
/// step); a note instead when only one holds pdfs or one is standard input.
fn reported_pdfs(
    sides: &Sides,
    args: &CompareArgs,
) -> Result<(Option<PdfComparison>, Option<String>), HatboxError> {
    let [(Side::File(pa), sa), (Side::File(pb), sb)] = sides else {
        return Ok((None, None));
    };
    match (sa.columns, sb.columns) {
        (4, 4) if pa.as_os_str() == "-" || pb.as_os_str() == "-" => Ok((
            None,
            Some("reported pdfs not compared: standard input is read once, for the tests".into()),
        )),
        (4, 4) => {
            let (mut ra, _) = open_samples(pa, format_of(pa, &args.format)?)?;
            let (mut rb, _) = open_samples(pb, format_of(pb, &args.format)?)?;
            let p = compare_reported_pdfs(ra.as_mut(), rb.as_mut(), args.pdf_tolerance)?;
            Ok((Some(p), None))
        }
        (4, _) | (_, 4) => Ok((
            None,
            Some("reported pdfs not compared: only one file holds a pdf column".into()),
        )),
        _ => Ok((None, None)),
    }
}

fn cost_of(
    args: &CompareArgs,
    precision: Precision,
) -> Result<Option<CostSideBySide>, HatboxError> {
    match (&args.a_sampler, &args.b_sampler, args.no_timing) {
        (Some(a), Some(b), false) => {
            let sa = build(a, &SamplerParams::default())?;
            let sb = build(b, &SamplerParams::default())?;
            let n = args.samples.clamp(1 << 16, 1 << 21);
            Ok(Some(cost_side_by_side(
                sa.as_ref(),
                sb.as_ref(),
                precision,
                n,
                args.seed,
            )?))
        }
        _ => Ok(None),
    }
}

pub fn run(args: &CompareArgs) -> anyhow::Result<Outcome> {
    let precision = Precision::BOTH
        .into_iter()
        .find(|p| p.name() == args.precision)
        .ok_or_else(|| {
            HatboxError::Invalid(format!(
                "--precision '{}': expected f32 or f64",
                args.precision
            ))
        })?;
    let (side_a, side_b) = (
        Side::of(&args.a, &args.a_sampler),
        Side::of(&args.b, &args.b_sampler),
    );
    let n_hint = expected_directions(&side_a, args)?.min(expected_directions(&side_b, args)?);
    let mut spec = ComparisonSpec::default_for(n_hint);
    spec.axis = parse_axis(&args.axis)?;
    spec.pooled_rings = args.pooled_rings.as_deref().map(parse_rings).transpose()?;
    let family = ComparisonFamily::new(spec)?;
    let (sa, sb) = with_threads(args.threads, || {
        rayon::join(
            || summarize(&family, &side_a, "a", args, precision),
            || summarize(&family, &side_b, "b", args, precision),
        )
    })?;
    let (sa, sb) = (sa?, sb?);
    let mut result = family.compare(&sa, &sb, args.alpha)?;
    let sides = [(&side_a, &sa), (&side_b, &sb)];
    let (pdfs, pdf_note) = reported_pdfs(&sides, args)?;
    if let Some(p) = pdfs {
        result = result.with_reported_pdfs(p);
    }
    let verdict = result.verdict(args.alpha);
    if verdict.rows.is_empty() && verdict.vector_failures.is_empty() {
        return Err(HatboxError::Invalid(format!(
            "{} and {}: {} and {} directions are too few for any two-sample test to be trusted",
            side_a.describe(),
            side_b.describe(),
            result.n_a,
            result.n_b
        ))
        .into());
    }
    let cost = cost_of(args, precision)?;
    let certified = args.epsilon.is_none_or(|e| result.equivalence.certifies(e));
    let summary = summary_line(&verdict, &result, args.epsilon, certified);
    if args.json {
        print_json(
            args,
            &sides,
            &result,
            &verdict,
            cost.as_ref(),
            &summary,
            &pdf_note,
        )?;
    } else {
        print_text(
            args,
            &sides,
            &result,
            &verdict,
            cost.as_ref(),
            &summary,
            &pdf_note,
        )?;
    }
    Ok(if verdict.passed && certified {
        Outcome::Pass
    } else {
        Outcome::Fail
    })
}

fn summary_line(
    verdict: &FamilyVerdict,
    result: &ComparisonResult,
    epsilon: Option<f64>,
    certified: bool,
) -> String {
    match epsilon {
        Some(e) if verdict.passed && !certified => format!(
            "FAIL: no test told A from B, but the total variation bound {:.4} is not below --epsilon {e} (these counts certify {:.4} at best)",
            result.equivalence.tv_upper, result.equivalence.tv_resolution
        ),
        _ => verdict.one_line(),
    }
}

type Sides<'a> = [(&'a Side, &'a StreamSummary); 2];

fn print_text(
    args: &CompareArgs,
    sides: &Sides,
    result: &ComparisonResult,
    verdict: &FamilyVerdict,
    cost: Option<&CostSideBySide>,
    summary: &str,
    pdf_note: &Option<String>,
) -> anyhow::Result<()> {
    for (label, (side, s)) in ["A", "B"].iter().zip(sides) {
        say!(
            "{label}: {}, {} directions ({}), max |norm - 1| = {:.3e}",
            side.describe(),
            s.vectors.n,
            s.precision.name(),
            s.vectors.max_norm_error
        );
    }
    say!("two-sample tests at alpha {} (Holm)", args.alpha);
    super::check::print_tests(verdict)?;
    let e = &result.equivalence;
    say!(
        "equivalence on {} ({} cells) at {} confidence: total variation < {:.4} (observed {:.4}; these counts certify {:.4} at best); largest cell density ratio < {:.4} (observed {:.4})",
        e.partition, e.cells, e.confidence, e.tv_upper, e.tv_observed, e.tv_resolution, e.ratio_upper, e.ratio_observed
    );
    if let Some(p) = &result.reported_pdfs {
        say!("{}", p.one_line());
    }
    if let Some(note) = pdf_note {
        say!("{note}");
    }
    if let Some(c) = cost {
        say!("cost: {}", c.one_line());
    }
    say!("{summary}");
    Ok(())
}

fn print_json(
    args: &CompareArgs,
    sides: &Sides,
    result: &ComparisonResult,
    verdict: &FamilyVerdict,
    cost: Option<&CostSideBySide>,
    summary: &str,
    pdf_note: &Option<String>,
) -> anyhow::Result<()> {
    let tests: Vec<serde_json::Value> = verdict
        .rows
        .iter()
        .map(|r| {
            serde_json::json!({
                "name": r.name, "statistic": r.statistic, "dof": r.dof,
                "p_value": r.p_value.value, "p_value_is_bound": r.p_value.is_upper_bound,
                "threshold": r.threshold, "passed": !r.rejected,
            })
        })
        .collect();
    let skipped: Vec<serde_json::Value> = verdict
        .skipped
        .iter()
        .map(|(n, why)| serde_json::json!({"name": n, "reason": why}))
        .collect();
    let side_json = |(side, s): &(&Side, &StreamSummary)| {
        serde_json::json!({
            "source": side.describe(), "n": s.vectors.n, "precision": s.precision.name(),
            "vectors": s.vectors,
        })
    };
    let passed = verdict.passed && args.epsilon.is_none_or(|e| result.equivalence.certifies(e));
    let out = serde_json::json!({
        "verdict": if passed { "pass" } else if verdict.inconclusive { "inconclusive" } else { "fail" },
        "summary": summary,
        "alpha": args.alpha,
        "correction": "holm",
        "a": side_json(&sides[0]),
        "b": side_json(&sides[1]),
        "tests": tests,
        "skipped": skipped,
        "vector_failures": verdict.vector_failures,
        "equivalence": result.equivalence,
        "epsilon": args.epsilon,
        "cost": cost,
        "reported_pdfs": result.reported_pdfs,
        "reported_pdfs_note": pdf_note,
    });
    say!("{}", serde_json::to_string_pretty(&out)?);
    Ok(())
}
