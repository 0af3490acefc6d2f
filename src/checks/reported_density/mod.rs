//! Directions against the pdf their sampler reported, with no target: `hatbox check
//! --expect reported` on an N x 4 file from any program.
//!
//! hatbox cannot evaluate such a sampler's pdf, only read it at the samples, so the test is
//! the importance-weighted cell mass of [`crate::stats::inverse_pdf`]: in every tested cell
//! `c`, `mean(1_c / p)` must be `c`'s solid angle inside the declared [`Support`]. Its
//! calibration rests on the cells:
//!
//! - **A pilot.** The first [`ReportedDensitySpec::pilot`] valid records are not tested. They
//!   choose the cells: rings about `axis` at the pilot's versine quantiles (equal pilot mass),
//!   then rings doubling in versine into the tail, each cut into equal azimuth sectors. The
//!   rest of the stream is independent of the pilot (the serial tests check that), so cells
//!   fitted to it are fixed for the test, which keeps its level: sample splitting.
//! - **No heavy tails inside a tested cell.** `1 / p` has an infinite variance where `p`
//!   vanishes, as GGX normals do at the horizon (`P(1 / p > x) ~ x^-2`) and visible normals
//!   along `wi . h = 0`. A cell is tested only when its pilot directions' weights `1 / p` span
//!   at most a factor [`MAX_SPREAD`], it had [`MIN_PILOT`] of them and expects
//!   [`MIN_EXPECTED`] in the test: near a zero of the pdf the weights spread without bound, and
//!   such cells are left out, so that every tested cell's weights have a bounded spread at the
//!   scale the pilot resolves.
//!
//! The rest of the family (the serial tests) and the checks of every record (finite, unit, in
//! the support, a positive pdf) are the same as for any target.

mod cells;
pub mod support;

pub use cells::{CellMap, FittedCell};
pub use support::{Support, SupportCap};

use super::reported_pdf::ReportedPdfStats;
use super::uniformity::{DirectionReader, FamilyResult, FamilySpec, FamilyTest, UniformityFamily};
use crate::error::HatboxError;
use crate::geometry::{frame_from_axis, normalize, Vec3};
use crate::real::Precision;
use crate::stats::inverse_pdf::{inverse_pdf_test, CellMass, InversePdfSums};
use crate::stats::vectors::norm_tolerance;
use crate::targets::Target;
use std::path::{Path, PathBuf};

/// The test's name in the family.
pub const TEST_NAME: &str = "inverse-pdf-cells";
/// Largest ratio of the largest to the smallest pilot weight `1 / p` in a tested cell.
pub const MAX_SPREAD: f64 = 16.0;
/// Pilot directions a tested cell needs.
pub const MIN_PILOT: u64 = 32;
/// Directions a tested cell is expected to get after the pilot (from its pilot share).
pub const MIN_EXPECTED: f64 = 200.0;

/// How the test is set up for a stream.
#[derive(Clone, Debug, PartialEq)]
pub struct ReportedDensitySpec {
    /// The axis the rings are about (unit): the distribution's mode gives the best cells.
    pub axis: Vec3<f64>,
    /// Where the sampler's pdf is positive, as declared.
    pub support: Support,
    /// Valid records that choose the cells and are not tested.
    pub pilot: u64,
    /// Records the stream is expected to hold (sizes the cells).
    pub expected_records: u64,
    /// Rings of equal pilot mass.
    pub rings: usize,
    /// Most sectors a ring is cut into.
    pub sectors: usize,
    /// The precision the directions were made in (sets the support's tolerance).
    pub precision: Precision,
}

impl ReportedDensitySpec {
    /// The spec for a stream of about `n` records: an eighth as pilot (4096 to 2^21), and
    /// about 400 expected directions a cell, at most 32 rings of at most 16 sectors.
    pub fn for_records(
        n: u64,
        axis: Vec3<f64>,
        support: Support,
        precision: Precision,
    ) -> ReportedDensitySpec {
        let pilot = (n / 8).clamp(4096, 1 << 21);
        let tested = n.saturating_sub(pilot).max(1) as f64;
        let rings = ((tested / 400.0).sqrt() as usize).clamp(2, 32);
        let sectors = ((tested / (rings as f64 * 400.0)) as usize).clamp(1, 16);
        ReportedDensitySpec {
            axis: normalize(axis),
            support,
            pilot,
            expected_records: n,
            rings,
            sectors,
            precision,
        }
    }
}

/// What the test found on a stream.
#[derive(Clone, Debug, serde::Serialize)]
pub struct ReportedDensityResult {
    /// The family test (statistic, dof, p-value), or why it did not run.
    pub test: FamilyTest,
    /// The declared support, in words.
    pub support: String,
    /// Valid records used as the pilot (not tested).
    pub pilot: u64,
    /// Valid records after the pilot, the `n` of the test.
    pub tested_records: u64,
    /// The fitted cells, tested or not.
    pub cells: Vec<FittedCell>,
    /// The taper's width `depth0` (0: none, on the sphere): weights `psi / p` with
    /// `psi = min(1, depth / depth0)`, `depth` the least `omega . b - cos(theta_max)` over the
    /// support's caps.
    pub taper_depth: f64,
    /// The tested cell that deviates most.
    pub worst: Option<CellMass>,
    /// Positivity of the reported pdfs (no target to compare them with).
    pub reported: ReportedPdfStats,
    /// Unit directions outside the declared support.
    pub outside_support: u64,
    /// The first record outside the declared support.
    pub first_outside_support: Option<u64>,
}

impl ReportedDensityResult {
    /// Failures of the records themselves (the test's own verdict goes through Holm).
    pub fn failures(&self) -> Vec<String> {
        let mut f = self.reported.failures();
        if self.outside_support > 0 {
            f.push(format!(
                "{} directions lie outside the declared support, {} (first at record {})",
                self.outside_support,
                self.support,
                self.first_outside_support.unwrap_or(0)
            ));
        }
        f
    }

    /// The worst cell in words: where it is and how far its mass is off.
    pub fn worst_in_words(&self) -> Option<String> {
        let w = self.worst?;
        let c = self.cells.iter().find(|c| c.tested_index == Some(w.cell))?;
        Some(format!(
            "cell 1 - cos theta in [{:.4e}, {:.4e}), phi in [{:.4}, {:.4}): sum of {}/pdf over n = {:.6e} sr against its {}solid angle {:.6e} sr (z = {:.2}, {} directions)",
            c.versine.0, c.versine.1, c.azimuth.0, c.azimuth.1,
            if self.taper_depth > 0.0 { "psi" } else { "1" },
            w.estimate,
            if self.taper_depth > 0.0 { "tapered " } else { "" },
            w.solid_angle, w.z, w.directions
        ))
    }
}

/// A reader that passes directions through to the family and runs the test on the pdfs read
/// with them (in the reading thread, in file order, so that the pilot is the file's first
/// records whatever the thread count).
pub struct ReportedDensityTap<'a> {
    inner: &'a mut dyn DirectionReader,
    source: PathBuf,
    spec: ReportedDensitySpec,
    frame: [Vec3<f64>; 3],
    tolerance: f64,
    next_index: u64,
    pdfs: Vec<f64>,
    /// `(h, phi, p, depth)` of the pilot's records.
    pilot: Vec<(f64, f64, f64, f64)>,
    map: Option<CellMap>,
    sums: InversePdfSums,
    reported: ReportedPdfStats,
    outside_support: u64,
    first_outside_support: Option<u64>,
}

impl<'a> ReportedDensityTap<'a> {
    /// `source` names the data in messages.
    pub fn new(
        inner: &'a mut dyn DirectionReader,
        spec: ReportedDensitySpec,
        source: &Path,
    ) -> ReportedDensityTap<'a> {
        let frame = frame_from_axis(spec.axis);
        let tolerance = norm_tolerance(spec.precision);
        let reported = ReportedPdfStats::new(spec.precision);
        ReportedDensityTap {
            inner,
            source: source.to_path_buf(),
            frame,
            tolerance,
            next_index: 0,
            pdfs: Vec::new(),
            pilot: Vec::with_capacity(spec.pilot.min(1 << 21) as usize),
            map: None,
            sums: InversePdfSums::new(0),
            reported,
            outside_support: 0,
            first_outside_support: None,
            spec,
        }
    }

    fn record(&mut self, index: u64, omega: Vec3<f64>, p: f64) {
        if !self.reported.record_positivity(index, p) {
            return;
        }
        let len2 = omega.iter().map(|c| c * c).sum::<f64>();
        if !(len2.is_finite() && len2 > 0.0) {
            return; // the vector checks report it
        }
        let w = normalize(omega);
        if !self.spec.support.contains(w, self.tolerance) {
            self.outside_support += 1;
            self.first_outside_support.get_or_insert(index);
            return;
        }
        let (h, phi) = cells::versine_azimuth(&self.frame, w);
        let depth = self.spec.support.depth(w);
        match &self.map {
            Some(map) => self.sums.add(map.tested_cell(h, phi), map.weight(p, depth)),
            None => {
                self.pilot.push((h, phi, p, depth));
                if self.pilot.len() as u64 >= self.spec.pilot {
                    let map = CellMap::fit(&self.spec, &self.frame, &self.pilot);
                    self.sums = InversePdfSums::new(map.tested());
                    self.map = Some(map);
                    self.pilot = Vec::new();
                }
            }
        }
    }

    /// The test on what was read.
    pub fn finish(&self) -> ReportedDensityResult {
        let taper_depth = self.map.as_ref().map_or(0.0, |m| m.depth0);
        let (result, cells, worst) = match &self.map {
            None => (
                Err(format!(
                    "{} valid records with a pdf; the pilot that chooses the cells needs {} before any is tested (an eighth of the records expected from the file's size, at least 4096; a pipe is sized for 1e7 records, so give a file)",
                    self.pilot.len(),
                    self.spec.pilot
                )),
                Vec::new(),
                None,
            ),
            Some(map) => {
                match inverse_pdf_test(TEST_NAME, &self.sums, &map.areas(), &map.expected()) {
                    Ok((stat, worst)) => (Ok(stat), map.cells.clone(), worst),
                    Err(_) if map.tested() == 0 => (
                        Err(format!(
                            "no cell is covered well enough to be tested: in every one of the {} cells the pilot saw fewer than {MIN_PILOT} directions or weights 1/pdf spread more than {MAX_SPREAD}x; center --axis on the distribution's mode, or give more directions",
                            map.cells.len()
                        )),
                        map.cells.clone(),
                        None,
                    ),
                    Err(why) => (Err(why), map.cells.clone(), None),
                }
            }
        };
        ReportedDensityResult {
            test: FamilyTest {
                name: TEST_NAME.into(),
                binned: false,
                result,
                cubature_p_range: None,
            },
            support: self.spec.support.describe(),
            pilot: self.spec.pilot.min(self.reported.records),
            tested_records: self.sums.n,
            cells,
            taper_depth,
            worst,
            reported: self.reported.clone(),
            outside_support: self.outside_support,
            first_outside_support: self.first_outside_support,
        }
    }
}

impl DirectionReader for ReportedDensityTap<'_> {
    fn read(&mut self, out: &mut Vec<Vec3<f64>>, max: usize) -> Result<usize, HatboxError> {
        let before = out.len();
        let got = self.inner.read(out, max)?;
        if got > 0 && self.inner.columns() != 4 {
            return Err(HatboxError::input(
                &self.source,
                format!("record {}", self.next_index),
                format!(
                    "{} numbers; --expect reported needs the pdf the sampler reported beside each direction (x y z pdf, N x 4)",
                    self.inner.columns()
                ),
            ));
        }
        let mut pdfs = std::mem::take(&mut self.pdfs);
        pdfs.clear();
        self.inner.take_reported_pdfs(&mut pdfs);
        for (k, (&d, &p)) in out[before..].iter().zip(&pdfs).enumerate() {
            self.record(self.next_index + k as u64, d, p);
        }
        self.pdfs = pdfs;
        self.next_index += got as u64;
        Ok(got)
    }

    fn columns(&self) -> usize {
        self.inner.columns()
    }
}

/// Directions and the pdfs a sampler reported with them, from any iterator, for the library
/// API: a renderer's sampler in Rust tested the way an N x 4 file is.
pub struct PdfIterReader<I> {
    records: I,
    pdfs: Vec<f64>,
}

impl<I> PdfIterReader<I> {
    /// Reads `(direction, reported pdf)` records from `records`.
    pub fn new(records: I) -> PdfIterReader<I> {
        PdfIterReader {
            records,
            pdfs: Vec::new(),
        }
    }
}

impl<I: Iterator<Item = (Vec3<f64>, f64)> + Send> DirectionReader for PdfIterReader<I> {
    fn read(&mut self, out: &mut Vec<Vec3<f64>>, max: usize) -> Result<usize, HatboxError> {
        let before = out.len();
        for (d, p) in self.records.by_ref().take(max) {
            out.push(d);
            self.pdfs.push(p);
        }
        Ok(out.len() - before)
    }

    fn columns(&self) -> usize {
        4
    }

    fn take_reported_pdfs(&mut self, out: &mut Vec<f64>) {
        out.append(&mut self.pdfs);
    }
}

/// The family for `--expect reported`: the serial tests (when `serial`) on the directions as
/// they are, whose null is "independent and identically distributed, whatever the law", and the
/// checks of every vector. The inverse-pdf test joins it through [`run_reported_density`].
pub fn serial_family_spec(n: u64, precision: Precision, serial: bool) -> FamilySpec {
    let mut spec = FamilySpec::default_for(Target::UniformSphere, n, precision);
    spec.partitions.clear();
    spec.sobolev = false;
    spec.marginals = false;
    if !serial {
        spec.serial = None;
    }
    spec
}

/// Reads `reader` to its end through the serial family and the inverse-pdf test, and returns
/// the family's result with the test among its tests (so that Holm covers it), and the test's
/// own findings.
pub fn run_reported_density(
    reader: &mut dyn DirectionReader,
    source: &Path,
    spec: ReportedDensitySpec,
    serial: bool,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<(FamilyResult, ReportedDensityResult), HatboxError> {
    let family = UniformityFamily::new(serial_family_spec(
        spec.expected_records,
        spec.precision,
        serial,
    ))?;
    let mut tap = ReportedDensityTap::new(reader, spec, source);
    let data = family.run_reader(&mut tap, progress)?;
    let found = tap.finish();
    let mut result = family.evaluate(data);
    result.target = format!("the pdf each record reports, on {}", found.support);
    result.tests.push(found.test.clone());
    Ok((result, found))
}
