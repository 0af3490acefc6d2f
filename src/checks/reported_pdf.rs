//! The pdf a sampler reports with each direction, against the pdf of the target it claims.
//!
//! A renderer weights each sample by `f / pdf` and mixes strategies by their pdfs (multiple
//! importance sampling), so a pdf that disagrees with the density the directions really follow
//! biases the image even when the directions are right: a GGX pdf without its
//! `cos theta_h` factor, a reflected direction's pdf without the `1 / (4 |wo . h|)` Jacobian.
//! A goodness-of-fit test of the directions cannot see that. This check reads the fourth column
//! of an N x 4 file and, direction by direction:
//! - counts reported values that are not finite or not positive (a sampled direction has
//!   positive density, or the sampler should not have returned it);
//! - compares each with the target's pdf at the same direction: the relative error
//!   `|p_reported / p_target - 1|`, its largest value and where, and how many exceed the
//!   tolerance of the data's precision.
//!
//! The tolerances allow for the rounding of the direction itself: an f32 direction moves the
//! pdf of a lobe of width `w` by about `6e-8 / w` relative, 6e-4 for a vMF lobe of
//! `kappa = 1e8`.

use super::uniformity::DirectionReader;
use crate::error::HatboxError;
use crate::geometry::{normalize, Vec3};
use crate::real::Precision;
use crate::targets::Target;

/// Relative tolerance of a reported pdf, f32 data.
pub const REL_TOLERANCE_F32: f64 = 1e-3;
/// Relative tolerance of a reported pdf, f64 data.
pub const REL_TOLERANCE_F64: f64 = 1e-6;

/// What the reported pdfs of a stream showed.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct ReportedPdfStats {
    /// Records with a reported pdf.
    pub records: u64,
    /// Reported values that are NaN, infinite, zero or negative.
    pub not_positive: u64,
    /// The index of the first record with such a value.
    pub first_not_positive: Option<u64>,
    /// Records where the target's pdf is 0 (outside its support) but a value was reported.
    pub outside_support: u64,
    /// Records compared (both values finite and positive).
    pub compared: u64,
    /// The largest relative error `|reported / target - 1|` over the compared records.
    pub max_rel_error: f64,
    /// The record where it is.
    pub max_rel_error_record: Option<u64>,
    /// `(reported, target)` at the largest relative error.
    pub max_rel_error_values: Option<(f64, f64)>,
    /// The relative error allowed: [`REL_TOLERANCE_F32`] or [`REL_TOLERANCE_F64`].
    pub tolerance: f64,
    /// Records whose relative error exceeds `tolerance`.
    pub over_tolerance: u64,
    /// The first of them.
    pub first_over_tolerance: Option<u64>,
}

impl ReportedPdfStats {
    /// No records yet, with the tolerance of `precision`.
    pub fn new(precision: Precision) -> ReportedPdfStats {
        ReportedPdfStats {
            tolerance: match precision {
                Precision::F32 => REL_TOLERANCE_F32,
                Precision::F64 => REL_TOLERANCE_F64,
            },
            ..ReportedPdfStats::default()
        }
    }

    /// Records one direction (any finite nonzero vector) and the pdf reported with it.
    pub fn record(&mut self, index: u64, target: &Target, omega: Vec3<f64>, reported: f64) {
        if !self.record_positivity(index, reported) {
            return;
        }
        if !omega.iter().all(|c| c.is_finite()) || omega.iter().all(|&c| c == 0.0) {
            // The vector checks report it; there is no direction to evaluate the pdf at.
            return;
        }
        let q = target.pdf(normalize(omega));
        if q.is_nan() || q <= 0.0 {
            self.outside_support += 1;
            return;
        }
        self.compared += 1;
        let e = (reported / q - 1.0).abs();
        if e > self.max_rel_error || self.max_rel_error_record.is_none() {
            self.max_rel_error = e;
            self.max_rel_error_record = Some(index);
            self.max_rel_error_values = Some((reported, q));
        }
        if e > self.tolerance {
            self.over_tolerance += 1;
            self.first_over_tolerance.get_or_insert(index);
        }
    }

    /// Counts one record whose reported pdf is `reported`; false when it is not finite and
    /// positive (counted as such).
    pub fn record_positivity(&mut self, index: u64, reported: f64) -> bool {
        self.records += 1;
        if reported.is_finite() && reported > 0.0 {
            return true;
        }
        self.not_positive += 1;
        self.first_not_positive.get_or_insert(index);
        false
    }

    /// What failed, in words that name the record: empty when every reported pdf was
    /// positive and within the tolerance of the target's.
    pub fn failures(&self) -> Vec<String> {
        let mut f = Vec::new();
        if self.not_positive > 0 {
            f.push(format!(
                "{} reported pdfs are not finite and positive (first at record {})",
                self.not_positive,
                self.first_not_positive.unwrap_or(0)
            ));
        }
        if self.over_tolerance > 0 {
            let (p, q) = self.max_rel_error_values.unwrap_or((f64::NAN, f64::NAN));
            f.push(format!(
                "{} reported pdfs differ from the target's by more than {:e} relative (first at record {}); the largest, {:.3e}, at record {}: reported {p:e}, target {q:e}",
                self.over_tolerance,
                self.tolerance,
                self.first_over_tolerance.unwrap_or(0),
                self.max_rel_error,
                self.max_rel_error_record.unwrap_or(0)
            ));
        }
        f
    }
}

/// A reader that passes directions through to the family and checks the pdfs reported with
/// them on the way (in the reading thread, in file order).
pub struct ReportedPdfTap<'a> {
    inner: &'a mut dyn DirectionReader,
    target: Target,
    next_index: u64,
    pdfs: Vec<f64>,
    /// What the pdfs read so far showed.
    pub stats: ReportedPdfStats,
}

impl<'a> ReportedPdfTap<'a> {
    /// A tap on `inner` that checks its pdfs against `target`'s, at the tolerance of
    /// `precision`.
    pub fn new(
        inner: &'a mut dyn DirectionReader,
        target: Target,
        precision: Precision,
    ) -> ReportedPdfTap<'a> {
        ReportedPdfTap {
            inner,
            target,
            next_index: 0,
            pdfs: Vec::new(),
            stats: ReportedPdfStats::new(precision),
        }
    }
}

impl DirectionReader for ReportedPdfTap<'_> {
    fn read(&mut self, out: &mut Vec<Vec3<f64>>, max: usize) -> Result<usize, HatboxError> {
        let before = out.len();
        let got = self.inner.read(out, max)?;
        self.pdfs.clear();
        self.inner.take_reported_pdfs(&mut self.pdfs);
        for (k, (&d, &p)) in out[before..].iter().zip(&self.pdfs).enumerate() {
            self.stats
                .record(self.next_index + k as u64, &self.target, d, p);
        }
        self.next_index += got as u64;
        Ok(got)
    }

    fn columns(&self) -> usize {
        self.inner.columns()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::targets::{Lobe, Z_AXIS};

    #[test]
    fn a_ggx_pdf_without_its_cosine_is_caught_and_a_right_one_is_not() {
        let lobe = Lobe::new("ggx", 0.3).unwrap();
        let t = Target::Lobe { axis: Z_AXIS, lobe };
        let mut right = ReportedPdfStats::new(Precision::F64);
        let mut wrong = ReportedPdfStats::new(Precision::F64);
        for i in 0..1000u64 {
            let h = lobe.versine_of((i as f64 + 0.5) / 1000.0);
            let s = (h * (2.0 - h)).sqrt();
            let d = [s, 0.0, 1.0 - h];
            right.record(i, &t, d, lobe.pdf_versine(h));
            wrong.record(i, &t, d, lobe.pdf_versine(h) / (1.0 - h));
        }
        assert!(right.failures().is_empty(), "{:?}", right.failures());
        assert!(right.max_rel_error < 1e-12);
        let f = wrong.failures().join("; ");
        assert!(
            wrong.over_tolerance > 900 && f.contains("differ from the target's"),
            "{f}"
        );
    }

    #[test]
    fn non_positive_values_are_named() {
        let mut s = ReportedPdfStats::new(Precision::F32);
        let t = Target::UniformSphere;
        s.record(0, &t, [0.0, 0.0, 1.0], 0.25 / std::f64::consts::PI);
        s.record(1, &t, [0.0, 0.0, 1.0], 0.0);
        s.record(2, &t, [0.0, 0.0, 1.0], f64::NAN);
        assert_eq!((s.not_positive, s.first_not_positive), (2, Some(1)));
        assert!(s.failures()[0].contains("first at record 1"));
    }
}
