//! The reported pdfs of two N x 4 files, compared record by record where the directions
//! coincide, and through their importance-weighted mass where they do not.
//!
//! # Coincident directions
//!
//! Two files hold the same directions when they have as many records and record `i` of A
//! and of B differ by at most [`COINCIDE`] in every coordinate (f32 storage rounds a unit
//! vector's coordinates by at most 6e-8, so an f32 file and an f64 file of the same directions
//! coincide). Then the pdfs are two implementations' values at the same points and are
//! compared directly: the largest relative difference `|p_A - p_B| / max(p_A, p_B)` over the
//! records must not exceed the tolerance. A pdf that is not finite and positive at a sampled
//! direction is a defect of its own and fails too.
//!
//! # Other directions: the importance-weighted mass
//!
//! Otherwise each file's pdfs are tested against its own directions, and the two against each
//! other, by the importance-sampling identity (as [`crate::stats::inverse_pdf`] does for one
//! sample): if the directions `W` of a sample have density `q` and the reported pdf `p` is
//! `q`, then for any level `tau > 0`
//!
//! `E[Y] = |{omega : q(omega) > tau}|,  Y = 1{p(W) > tau} / p(W)`,
//!
//! the solid angle where the density exceeds `tau`. Under "A and B draw the same law and both
//! report its pdf" the two samples' `Y` have the same mean, whatever the law; `Y <= 1 / tau`
//! is bounded, so it has a finite variance even where `1 / p` alone has none (a cosine lobe's
//! `E[1 / p^2] = integral 1 / p` diverges at its horizon), and Welch's statistic
//!
//! `z = (mean_A Y - mean_B Y) / sqrt(s_A^2 / n_A + s_B^2 / n_B + (r m)^2)`
//!
//! tends to N(0, 1) (the central limit theorem for each sample, independent samples; Welch,
//! "The generalization of Student's problem when several different population variances are
//! involved", Biometrika 34, 1947); `z^2` is referred to chi-square(1). `r m` with `r =`
//! [`ROUND_OFF`] and `m` the larger mean keeps the statistic finite for a law whose `Y` is
//! constant (the uniform sphere, whose `1 / p = 4 pi` exactly): relative differences below
//! `r` are the round-off of stored pdfs, not evidence; adding it to the variance only lowers
//! `z`, so the level is kept. `tau` is the fixed [`MASS_LEVEL`], not fitted to either sample.
//! A pdf column off by a constant factor `c` moves `mean Y` by about the factor `1 / c`; a
//! wrong shape moves the mass where `p > tau`.

use crate::checks::uniformity::{DirectionReader, CHUNK};
use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::stats::chi_square::chi_square_limit_stat;
use crate::stats::inverse_pdf::InversePdfSums;
use crate::stats::TestOutcome;
use serde_json::json;

/// Largest coordinate difference of two directions that count as the same.
pub const COINCIDE: f64 = 1e-6;
/// The default tolerance of the largest relative pdf difference at coincident directions.
pub const DEFAULT_PDF_TOLERANCE: f64 = 1e-4;
/// `tau` of the mass test: a thousandth of the uniform sphere's density `1 / (4 pi)`.
pub const MASS_LEVEL: f64 = 1e-3 / (4.0 * std::f64::consts::PI);
/// Relative round-off of stored pdfs allowed in the mass test's variance (module docs).
pub const ROUND_OFF: f64 = 1e-5;
/// Fewest records in each file for the mass test's normal limit to be trusted.
pub const MIN_RECORDS: u64 = 100;
/// The mass test's name.
pub const MASS_TEST: &str = "pdf-mass";

/// What the two pdf columns say.
#[derive(Clone, Debug, serde::Serialize)]
pub struct PdfComparison {
    /// Records of A.
    pub records_a: u64,
    /// Records of B.
    pub records_b: u64,
    /// Whether record `i` of A and of B are the same direction for every `i`.
    pub coincide: bool,
    /// The first record whose directions differ (or where one file ended), when they do not
    /// coincide.
    pub first_difference: Option<u64>,
    /// The largest `|p_A - p_B| / max(p_A, p_B)` over the records compared while the
    /// directions coincided.
    pub max_relative_difference: f64,
    /// The record where it was reached.
    pub worst_record: Option<u64>,
    /// The tolerance of [`PdfComparison::max_relative_difference`].
    pub tolerance: f64,
    /// Reported pdfs of A that are not finite and positive.
    pub bad_pdfs_a: u64,
    /// Reported pdfs of B that are not finite and positive.
    pub bad_pdfs_b: u64,
    /// The importance-weighted mass test (module docs): part of the Holm family when the
    /// directions do not coincide.
    pub mass: TestOutcome,
}

impl PdfComparison {
    /// Why the pdfs fail outside the Holm family: pdfs that are not finite and positive, and,
    /// for coincident directions, a relative difference above the tolerance.
    pub fn failures(&self) -> Vec<String> {
        let mut out = Vec::new();
        for (label, bad) in [("A", self.bad_pdfs_a), ("B", self.bad_pdfs_b)] {
            if bad > 0 {
                out.push(format!(
                    "{label}: {bad} reported pdfs are not finite and positive"
                ));
            }
        }
        if self.coincide
            && (self.max_relative_difference.is_nan()
                || self.max_relative_difference > self.tolerance)
        {
            out.push(format!(
                "reported pdfs at the same directions differ by {:.3e} (relative) at record {}, above the tolerance {:.1e}",
                self.max_relative_difference,
                self.worst_record.unwrap_or(0),
                self.tolerance
            ));
        }
        out
    }

    /// One line for the report.
    pub fn one_line(&self) -> String {
        if self.coincide {
            format!(
                "reported pdfs at {} coincident directions: largest relative difference {:.3e} (record {}), tolerance {:.1e}",
                self.records_a,
                self.max_relative_difference,
                self.worst_record.unwrap_or(0),
                self.tolerance
            )
        } else {
            format!(
                "reported pdfs: the directions do not coincide (from record {}), so each pdf column is weighed against its own directions ({MASS_TEST}, in the family)",
                self.first_difference.unwrap_or(0)
            )
        }
    }
}

/// Reads both files to their ends in step, [`CHUNK`] records at a time: whether the directions
/// coincide, the largest relative pdf difference while they do, and the mass sums of each.
/// `tolerance` bounds the relative difference. Both readers must hold 4 columns.
pub fn compare_reported_pdfs(
    a: &mut dyn DirectionReader,
    b: &mut dyn DirectionReader,
    tolerance: f64,
) -> Result<PdfComparison, HatboxError> {
    let mut side = [Side::default(), Side::default()];
    let mut out = PdfComparison {
        records_a: 0,
        records_b: 0,
        coincide: true,
        first_difference: None,
        max_relative_difference: 0.0,
        worst_record: None,
        tolerance,
        bad_pdfs_a: 0,
        bad_pdfs_b: 0,
        mass: TestOutcome::skipped(MASS_TEST, "not run"),
    };
    loop {
        let got_a = side[0].read(a)?;
        let got_b = side[1].read(b)?;
        if got_a == 0 && got_b == 0 {
            break;
        }
        let first = out.records_a.min(out.records_b);
        if out.coincide {
            compare_chunk(&side[0], &side[1], first, &mut out);
        }
        out.records_a += got_a as u64;
        out.records_b += got_b as u64;
    }
    out.bad_pdfs_a = side[0].bad;
    out.bad_pdfs_b = side[1].bad;
    out.mass = mass_test(&side[0].sums, &side[1].sums);
    Ok(out)
}

/// One file's current chunk and its mass sums.
#[derive(Default)]
struct Side {
    dirs: Vec<Vec3<f64>>,
    pdfs: Vec<f64>,
    sums: InversePdfSums,
    bad: u64,
}

impl Side {
    fn read(&mut self, r: &mut dyn DirectionReader) -> Result<usize, HatboxError> {
        self.dirs.clear();
        self.pdfs.clear();
        let got = r.read(&mut self.dirs, CHUNK)?;
        r.take_reported_pdfs(&mut self.pdfs);
        if self.sums.count.is_empty() {
            self.sums = InversePdfSums::new(1);
        }
        for &p in &self.pdfs {
            let good = p.is_finite() && p > 0.0;
            self.bad += u64::from(!good);
            let tested = good && p > MASS_LEVEL;
            self.sums
                .add(tested.then_some(0), if tested { 1.0 / p } else { 0.0 });
        }
        Ok(got)
    }
}

/// Compares records `first..` of the two current chunks while they coincide.
fn compare_chunk(a: &Side, b: &Side, first: u64, out: &mut PdfComparison) {
    let both = a.dirs.len().min(b.dirs.len());
    for i in 0..both {
        let same = (0..3).all(|c| (a.dirs[i][c] - b.dirs[i][c]).abs() <= COINCIDE);
        if !same {
            out.coincide = false;
            out.first_difference = Some(first + i as u64);
            return;
        }
        let (pa, pb) = (a.pdfs[i], b.pdfs[i]);
        let rel = if pa == pb {
            0.0
        } else {
            (pa - pb).abs() / pa.abs().max(pb.abs())
        };
        // NaN compares false: a NaN pdf makes the difference NaN, reported as the worst.
        if (rel.is_nan() || rel > out.max_relative_difference)
            && !out.max_relative_difference.is_nan()
        {
            out.max_relative_difference = rel;
            out.worst_record = Some(first + i as u64);
        }
    }
    if a.dirs.len() != b.dirs.len() {
        out.coincide = false;
        out.first_difference = Some(first + both as u64);
    }
}

/// Welch's test of equal mean mass (module docs); skipped below [`MIN_RECORDS`] a file.
fn mass_test(a: &InversePdfSums, b: &InversePdfSums) -> TestOutcome {
    if a.n < MIN_RECORDS || b.n < MIN_RECORDS {
        return TestOutcome::skipped(
            MASS_TEST,
            format!(
                "{} and {} records: the normal limit of the mass test needs at least {MIN_RECORDS} in each file",
                a.n, b.n
            ),
        );
    }
    let moments = |s: &InversePdfSums| {
        let n = s.n as f64;
        let mean = s.sum_w(0) / n;
        let var = ((s.sum_w2(0) - n * mean * mean) / (n - 1.0)).max(0.0);
        (n, mean, var)
    };
    let ((na, ma, va), (nb, mb, vb)) = (moments(a), moments(b));
    let floor = ROUND_OFF * ma.max(mb);
    let z = (ma - mb) / (va / na + vb / nb + floor * floor).sqrt();
    let mut t = chi_square_limit_stat(MASS_TEST, z * z, 1.0);
    t.metrics.insert("mass_a".into(), json!(ma));
    t.metrics.insert("mass_b".into(), json!(mb));
    t.metrics.insert("z".into(), json!(z));
    TestOutcome::Ran(t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::checks::reported_density::PdfIterReader;
    use crate::rng::{chunk_rng, uniform_f64};

    /// Cosine-weighted hemisphere directions with their pdf `cos theta / pi`, scaled by `c`.
    fn cosine(n: usize, seed: u64, c: f64) -> Vec<(Vec3<f64>, f64)> {
        let mut rng = chunk_rng(seed, 0, 0);
        (0..n)
            .map(|_| {
                let (u, v) = (uniform_f64(&mut rng), uniform_f64(&mut rng));
                let r = u.sqrt();
                let phi = std::f64::consts::TAU * v;
                let z = (1.0 - u).sqrt();
                (
                    [r * phi.cos(), r * phi.sin(), z],
                    c * z / std::f64::consts::PI,
                )
            })
            .collect()
    }

    fn run(a: Vec<(Vec3<f64>, f64)>, b: Vec<(Vec3<f64>, f64)>) -> PdfComparison {
        let mut ra = PdfIterReader::new(a.into_iter());
        let mut rb = PdfIterReader::new(b.into_iter());
        compare_reported_pdfs(&mut ra, &mut rb, DEFAULT_PDF_TOLERANCE).unwrap()
    }

    #[test]
    fn coincident_directions_compare_their_pdfs_record_by_record() {
        let a = cosine(70_000, 1, 1.0);
        let same = run(a.clone(), a.clone());
        assert!(same.coincide && same.failures().is_empty(), "{same:?}");
        let mut b = a.clone();
        b[66_000].1 *= 1.001;
        let off = run(a, b);
        assert!(off.coincide);
        assert_eq!(off.worst_record, Some(66_000));
        assert!((off.max_relative_difference - 0.001 / 1.001).abs() < 1e-9);
        assert_eq!(off.failures().len(), 1, "{off:?}");
    }

    #[test]
    fn other_directions_weigh_each_pdf_column_against_its_own_sample() {
        // Two samples of one law with right pdfs: the mass test holds (p well above 1e-3 at
        // this seed's level); one column 5% too large: it rejects.
        let n = 200_000;
        let good = run(cosine(n, 2, 1.0), cosine(n + 5, 3, 1.0));
        assert!(!good.coincide && good.first_difference == Some(0));
        let p = |c: &PdfComparison| c.mass.p_value().unwrap().value;
        assert!(p(&good) > 1e-3, "{good:?}");
        let scaled = run(cosine(n, 2, 1.0), cosine(n, 3, 1.05));
        assert!(p(&scaled) < 1e-6, "{scaled:?}");
        // Uniform sphere, 1 / p = 4 pi exactly: finite statistic, no rejection.
        let uniform = |seed| {
            let mut rng = chunk_rng(seed, 0, 0);
            (0..1000)
                .map(|_| {
                    let z = 2.0 * uniform_f64(&mut rng) - 1.0;
                    let r = (1.0 - z * z).sqrt();
                    ([r, 0.0, z], 1.0 / (4.0 * std::f64::consts::PI))
                })
                .collect::<Vec<_>>()
        };
        let u = run(uniform(4), uniform(5));
        assert!(p(&u) > 0.5, "{u:?}");
    }
}
