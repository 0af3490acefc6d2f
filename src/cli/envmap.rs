//! `hatbox envmap convert IN OUT --to P [--size WxH] [--from P] [--replace-bad-texels] [--json]`
//! and `hatbox envmap preview IN OUT.png [--from P] [--exposure X]`: environment-map files.
//!
//! `convert` loads IN (.hdr or .exr), resamples it area-weighted into the parametrization P
//! (`hatbox::envmap::resample`: exact zone-sector overlap between the cylindrical maps, power
//! preserved to round-off; supersampled quadrature rescaled to the source power into or out
//! of the octahedral map) and writes OUT (.hdr or .exr as f32 RGB, .png as a tone-mapped
//! preview). A file that cannot be read, a texel that is NaN, infinite or negative (named:
//! the first one, row-major), or an unknown parametrization (with the nearest name) is an
//! error, exit 2. `--replace-bad-texels` is the explicit alternative: such channels become 0
//! first, and the count is reported. An all-zero map converts (its power, 0, is preserved);
//! only sampling refuses it.
//!
//! Output files are written atomically (`hatbox::atomic_file::write_atomic_with`): a
//! failed write (a full disk, a missing directory) is an error naming the file and the OS
//! error, exit 2, and leaves OUT absent or as it was, never truncated; "wrote" (and the
//! conversion report) is printed only once the file is in place.

use super::stdout::say;
use super::Outcome;
use hatbox::envmap::io;
use hatbox::envmap::resample::{default_size, resample, ResampleOptions, ResampleReport};
use hatbox::envmap::Parametrization;
use hatbox::error::HatboxError;
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
pub struct EnvmapArgs {
    #[command(subcommand)]
    pub command: EnvmapCommand,
}

#[derive(clap::Subcommand, Debug)]
pub enum EnvmapCommand {
    /// Resample a lat-long, cylindrical or octahedral map into another parametrization,
    /// preserving total power.
    Convert(ConvertArgs),
    /// Write a tone-mapped PNG preview of a map.
    Preview(PreviewArgs),
}

#[derive(clap::Args, Debug)]
pub struct ConvertArgs {
    /// The map to read (.hdr or .exr).
    pub input: PathBuf,
    /// The map to write (.hdr, .exr, or .png for a tone-mapped preview).
    pub output: PathBuf,
    /// The parametrization to write: equal-area-cylindrical, lat-long or equal-area-octahedral.
    #[arg(long, value_name = "PARAMETRIZATION", value_parser = parse_parametrization)]
    pub to: Parametrization,
    /// The input's parametrization; default: from its aspect (2:1 lat-long, 1:1 octahedral).
    #[arg(long, value_name = "PARAMETRIZATION", value_parser = parse_parametrization)]
    pub from: Option<Parametrization>,
    /// Output size WxH; default: the input's texel count in the output's aspect.
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    pub size: Option<(usize, usize)>,
    /// Replace NaN, infinite and negative channels by 0 instead of refusing the map.
    #[arg(long)]
    pub replace_bad_texels: bool,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(clap::Args, Debug)]
pub struct PreviewArgs {
    /// The map to read (.hdr or .exr).
    pub input: PathBuf,
    /// The PNG to write.
    pub output: PathBuf,
    /// The input's parametrization; default: from its aspect.
    #[arg(long, value_name = "PARAMETRIZATION", value_parser = parse_parametrization)]
    pub from: Option<Parametrization>,
    /// Multiply radiance by this before tone mapping; default: key 0.18 over the log-average
    /// luminance (Reinhard 2002). A positive finite number.
    #[arg(long, value_parser = super::positive_arg, allow_negative_numbers = true)]
    pub exposure: Option<f64>,
}

fn parse_parametrization(s: &str) -> Result<Parametrization, String> {
    Parametrization::parse(s).map_err(|e| e.to_string())
}

/// `WxH`, each side at least 1, at most 2^28 texels.
fn parse_size(s: &str) -> Result<(usize, usize), String> {
    let bad = || format!("expected WxH with whole numbers W, H >= 1 (e.g. 1024x512), got '{s}'");
    let (w, h) = s.split_once('x').ok_or_else(bad)?;
    let (w, h) = (
        w.parse::<usize>().map_err(|_| bad())?,
        h.parse::<usize>().map_err(|_| bad())?,
    );
    if w == 0 || h == 0 || w.saturating_mul(h) > 1 << 28 {
        return Err(bad());
    }
    Ok((w, h))
}

#[derive(serde::Serialize)]
struct ConvertOutput<'a> {
    input: &'a Path,
    output: &'a Path,
    input_size: [usize; 2],
    /// Channels replaced by 0 (`--replace-bad-texels`).
    replaced_channels: usize,
    #[serde(flatten)]
    report: ResampleReport,
    /// `|power_out / power_in - 1|` of the f64 result.
    relative_power_change: f64,
    /// Luminance power of the texels as written (f32 in .hdr and .exr files).
    power_written: f64,
}

pub fn run(args: &EnvmapArgs) -> anyhow::Result<Outcome> {
    match &args.command {
        EnvmapCommand::Convert(a) => convert(a),
        EnvmapCommand::Preview(a) => {
            let map = io::load(&a.input, a.from)?;
            if let Some(b) = map.first_bad_texel() {
                return Err(HatboxError::input(&a.input, "texels", b.to_string()).into());
            }
            io::write_png_preview(&map, &a.output, a.exposure)?;
            say!(
                "wrote {} ({} {}x{})",
                a.output.display(),
                map.parametrization().name(),
                map.width(),
                map.height()
            );
            Ok(Outcome::Pass)
        }
    }
}

fn convert(a: &ConvertArgs) -> anyhow::Result<Outcome> {
    let mut src = io::load(&a.input, a.from)?;
    let replaced = if a.replace_bad_texels {
        src.replace_bad_texels_with_zero()
    } else {
        if let Some(b) = src.first_bad_texel() {
            return Err(HatboxError::input(
                &a.input,
                "texels",
                format!("{b} (or pass --replace-bad-texels to make such channels 0)"),
            )
            .into());
        }
        0
    };
    let (w, h) = a
        .size
        .unwrap_or_else(|| default_size(src.width(), src.height(), a.to));
    let (map, report) = resample(&src, a.to, w, h, ResampleOptions::default())?;
    io::save(&map, &a.output)?;
    let relative = if report.power_in > 0.0 {
        (report.power_out / report.power_in - 1.0).abs()
    } else {
        (report.power_out - report.power_in).abs()
    };
    let out = ConvertOutput {
        input: &a.input,
        output: &a.output,
        input_size: [src.width(), src.height()],
        replaced_channels: replaced,
        power_written: map.to_f32().total_power(),
        relative_power_change: relative,
        report,
    };
    if a.json {
        say!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        let r = &out.report;
        say!(
            "{} ({} {}x{}) -> {} ({} {}x{}) by {}",
            a.input.display(),
            r.from.name(),
            src.width(),
            src.height(),
            a.output.display(),
            r.to.name(),
            r.width,
            r.height,
            r.method
        );
        say!(
            "luminance power {:.12e} -> {:.12e} (relative change {:.1e}; as written {:.9e})",
            r.power_in,
            r.power_out,
            out.relative_power_change,
            out.power_written
        );
        if replaced > 0 {
            say!("{replaced} NaN, infinite or negative channels were replaced by 0");
        }
    }
    Ok(Outcome::Pass)
}
