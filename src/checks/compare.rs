//! Comparing two samplers from their samples alone: the two-sample family, Holm-corrected as
//! `hatbox check` corrects its family, equivalence bounds, and cost side by side.
//!
//! The null of every test is "A and B draw the same law of directions", whatever that law:
//! no target and no pdf is needed, so a SIMD rewrite, an f32 port or a sampler whose pdf is
//! itself an estimate can be compared with its reference. The family
//! ([`crate::stats::two_sample`]):
//!
//! - `<partition>-chi2`: chi-square homogeneity on each partition of
//!   [`ComparisonSpec::partitions`] (cube-map texels, HEALPix, lat-long cells, a rotated cube:
//!   the uniformity family's sizing for the smaller sample), cells pooled by the pooled counts;
//! - `harmonics-1` .. `harmonics-4`, `harmonics-1..4`: Hotelling's `T^2` on the mean real
//!   spherical harmonics, binning-free;
//! - optionally `pooled-rings-RxS-chi2` ([`ComparisonSpec::pooled_rings`]): the same on
//!   cells fitted to the pooled sample without its labels, which resolves narrow lobes;
//! - `ks-w`, `ad-w`, `ks-phi`, `ad-phi`: two-sample KS and Anderson-Darling on `w = cos theta`
//!   and `phi / 2 pi` about [`ComparisonSpec::axis`], on the first
//!   [`ComparisonSpec::marginal_cap`] directions of each sample (as `check` caps its marginals);
//! - `a:serial-sh-1`, `a:serial-sh-1..2` and the same for `b`: the serial tests of each stream
//!   ([`crate::stats::serial`]), whose null "independent and identically distributed" needs no
//!   law.
//!
//! Holm's procedure runs over every test that ran ([`GateRow::holm`]); the verdict is that of
//! `check` ([`FamilyVerdict`]): a skipped test makes it inconclusive, a vector failure (NaN,
//! non-unit) in either sample fails it. Beside the verdict, [`Equivalence`] bounds the total
//! variation and the largest cell density ratio between the two laws on
//! [`ComparisonSpec::equivalence_partition`] at confidence `1 - alpha`.

mod cost;
pub mod integrand;
pub mod pdfs;
mod stream;

pub use cost::{cost_side_by_side, Cost, CostSideBySide};
pub use integrand::{importance_estimate, EfficiencySideBySide, ImportanceEstimate};
pub use pdfs::{compare_reported_pdfs, PdfComparison};
pub use stream::StreamSummary;

use crate::checks::uniformity::{FamilySpec, FamilyVerdict, GateRow};
use crate::error::HatboxError;
use crate::geometry::{frame_from_axis, normalize, Vec3};
use crate::real::Precision;
use crate::stats::partitions::parse_partition;
use crate::stats::total_order_sort::sorted_by_total_order;
use crate::stats::two_sample::{
    ad_two_sample, chi_square_homogeneity, hotelling_harmonics, ks_two_sample, Equivalence,
};
use crate::stats::{Partition, TestOutcome, TestStat};
use crate::targets::{Target, Z_AXIS};

/// What the comparison runs.
#[derive(Clone, Debug, PartialEq)]
pub struct ComparisonSpec {
    /// Partition specs for the chi-square homogeneity tests ([`parse_partition`] forms).
    pub partitions: Vec<String>,
    /// The partition the equivalence bounds are computed on.
    pub equivalence_partition: String,
    /// The axis of the marginals `w = cos theta`, `phi`.
    pub axis: Vec3<f64>,
    /// Marginal values kept a sample (the first directions).
    pub marginal_cap: usize,
    /// Run the serial tests on each stream.
    pub serial: bool,
    /// Seed of the fixed random rotations of `@rot:K` partitions.
    pub rotation_seed: u64,
    /// Also chi-square homogeneity on `rings x sectors` cells fitted to the pooled sample about
    /// the axis ([`crate::stats::two_sample::pooled_rings`]): resolves narrow lobes that fixed
    /// partitions put in one cell. Needs every direction's marginals (at most
    /// [`ComparisonSpec::marginal_cap`] a sample), else the test is skipped.
    pub pooled_rings: Option<(usize, usize)>,
}

/// The default equivalence partition: the cube map at 4 x 4 texels a face, 96 cells of
/// solid angle within a factor 2 of each other (see [`crate::stats::two_sample::equivalence`]
/// for why a coarse partition certifies a smaller epsilon).
pub const EQUIVALENCE_PARTITION: &str = "cube:4";

impl ComparisonSpec {
    /// The default family for samples of which the smaller has `n` directions: the uniformity
    /// family's partitions for `n` ([`FamilySpec::default_for`] on the uniform sphere), the
    /// harmonics, the marginals about +z and the serial tests.
    pub fn default_for(n: u64) -> ComparisonSpec {
        let one_sample = FamilySpec::default_for(Target::UniformSphere, n, Precision::F64);
        ComparisonSpec {
            partitions: one_sample.partitions,
            equivalence_partition: EQUIVALENCE_PARTITION.to_string(),
            axis: Z_AXIS,
            marginal_cap: one_sample.marginal_cap,
            serial: true,
            rotation_seed: one_sample.rotation_seed,
            pooled_rings: None,
        }
    }
}

/// The built family: partitions parsed, the marginals' frame made.
pub struct ComparisonFamily {
    spec: ComparisonSpec,
    partitions: Vec<Box<dyn Partition>>,
    equivalence: Box<dyn Partition>,
    frame: [Vec3<f64>; 3],
}

/// Every test of a comparison and the equivalence bounds.
#[derive(Clone, Debug, serde::Serialize)]
pub struct ComparisonResult {
    /// Directions of A.
    pub n_a: u64,
    /// Directions of B.
    pub n_b: u64,
    /// Every test of the family, run or skipped.
    pub tests: Vec<TestOutcome>,
    /// The vector checks of A's directions.
    #[serde(skip)]
    pub vectors_a: crate::stats::vectors::VectorStats,
    /// The vector checks of B's directions.
    #[serde(skip)]
    pub vectors_b: crate::stats::vectors::VectorStats,
    /// Upper bounds on how far apart the two laws are.
    pub equivalence: Equivalence,
    /// The two files' reported pdfs compared ([`pdfs`]), when both hold 4 columns.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reported_pdfs: Option<PdfComparison>,
}

impl ComparisonFamily {
    /// Builds the family; an error names a partition spec that does not parse or an axis that
    /// is not a finite nonzero vector.
    pub fn new(spec: ComparisonSpec) -> Result<ComparisonFamily, HatboxError> {
        let len2 = crate::geometry::dot(spec.axis, spec.axis);
        if !(len2.is_finite() && len2 > 0.0) {
            return Err(HatboxError::Invalid(format!(
                "axis {:?}: expected a finite nonzero vector",
                spec.axis
            )));
        }
        let partitions = spec
            .partitions
            .iter()
            .map(|p| parse_partition(p, spec.rotation_seed))
            .collect::<Result<Vec<_>, _>>()?;
        let equivalence = parse_partition(&spec.equivalence_partition, spec.rotation_seed)?;
        let frame = frame_from_axis(normalize(spec.axis));
        Ok(ComparisonFamily {
            spec,
            partitions,
            equivalence,
            frame,
        })
    }

    /// The family this comparison runs.
    pub fn spec(&self) -> &ComparisonSpec {
        &self.spec
    }

    /// The chi-square partitions, then the equivalence partition.
    fn all_partitions(&self) -> impl Iterator<Item = &dyn Partition> {
        self.partitions
            .iter()
            .chain(std::iter::once(&self.equivalence))
            .map(|p| p.as_ref())
    }

    /// Runs every test on two summaries and bounds their distance at confidence `1 - alpha`.
    pub fn compare(
        &self,
        a: &StreamSummary,
        b: &StreamSummary,
        alpha: f64,
    ) -> Result<ComparisonResult, HatboxError> {
        let mut tests = Vec::new();
        for (i, p) in self.partitions.iter().enumerate() {
            let t = chi_square_homogeneity(&a.counts[i], &b.counts[i])?;
            tests.push(t.renamed(format!("{}-chi2", p.name())));
        }
        if let Some((rings, sectors)) = self.spec.pooled_rings {
            tests.push(pooled_rings_test(a, b, rings, sectors)?);
        }
        tests.extend(hotelling_harmonics(&a.harmonics, &b.harmonics));
        // Four sorts of up to 2^22 values, the comparison's largest cost after reading: two
        // at a time, one a core.
        let sorted = |v: &[f64]| sorted_by_total_order(v.iter().copied());
        let ((aw, bw), (ap, bp)) = rayon::join(
            || rayon::join(|| sorted(&a.marginal_w), || sorted(&b.marginal_w)),
            || rayon::join(|| sorted(&a.marginal_phi), || sorted(&b.marginal_phi)),
        );
        // The four tests, each a pass over two sorted samples, two at a time, one a core.
        let ((ks_w, ad_w), (ks_phi, ad_phi)) = rayon::join(
            || {
                rayon::join(
                    || ks_two_sample("ks-w", &aw, &bw),
                    || ad_two_sample("ad-w", &aw, &bw),
                )
            },
            || {
                rayon::join(
                    || ks_two_sample("ks-phi", &ap, &bp),
                    || ad_two_sample("ad-phi", &ap, &bp),
                )
            },
        );
        tests.extend([ks_w, ad_w, ks_phi, ad_phi]);
        if self.spec.serial {
            tests.extend(serial_tests("a", a));
            tests.extend(serial_tests("b", b));
        }
        let last = self.partitions.len();
        let equivalence = Equivalence::from_counts(
            &self.equivalence.name(),
            &a.counts[last],
            &b.counts[last],
            alpha,
        );
        Ok(ComparisonResult {
            n_a: a.n(),
            n_b: b.n(),
            tests,
            vectors_a: a.vectors.clone(),
            vectors_b: b.vectors.clone(),
            equivalence,
            reported_pdfs: None,
        })
    }
}

/// Chi-square homogeneity on cells fitted to the pooled sample, named
/// `pooled-rings-RxS-chi2`; skipped when a sample's marginals were not all kept.
fn pooled_rings_test(
    a: &StreamSummary,
    b: &StreamSummary,
    rings: usize,
    sectors: usize,
) -> Result<TestOutcome, HatboxError> {
    let name = format!("pooled-rings-{rings}x{sectors}-chi2");
    let kept = |s: &StreamSummary| s.marginal_w.len() as u64 == s.n();
    if !(kept(a) && kept(b)) {
        return Ok(TestOutcome::skipped(
            name,
            format!(
                "n_a = {}, n_b = {}: cells fitted to the pooled sample need every direction's \
                 marginals, and at most {} a sample are kept",
                a.n(),
                b.n(),
                a.marginal_w.len().max(b.marginal_w.len())
            ),
        ));
    }
    let (ca, cb) = crate::stats::two_sample::pooled_rings::pooled_ring_counts(
        (&a.marginal_w, &a.marginal_phi),
        (&b.marginal_w, &b.marginal_phi),
        rings,
        sectors,
    );
    Ok(chi_square_homogeneity(&ca, &cb)?.renamed(name))
}

fn serial_tests(label: &str, s: &StreamSummary) -> Vec<TestOutcome> {
    s.serial
        .finish(&s.serial_harmonics)
        .into_iter()
        .map(|t| {
            let name = format!("{label}:{}", t.name());
            t.renamed(name)
        })
        .collect()
}

impl ComparisonResult {
    /// Adds the comparison of the two files' reported pdfs: where the directions do not
    /// coincide its mass test joins the Holm family; its other failures (pdfs that are not
    /// finite and positive, a difference above the tolerance at coincident directions) fail
    /// the verdict as a vector failure does.
    pub fn with_reported_pdfs(mut self, p: PdfComparison) -> ComparisonResult {
        if !p.coincide {
            self.tests.push(p.mass.clone());
        }
        self.reported_pdfs = Some(p);
        self
    }

    /// Holm's procedure at `alpha` over the tests that ran, decided as `check` decides.
    pub fn verdict(&self, alpha: f64) -> FamilyVerdict {
        let ran: Vec<&TestStat> = self.tests.iter().filter_map(|t| t.ran()).collect();
        let rows = GateRow::holm(&ran, alpha);
        let skipped: Vec<(String, String)> = self
            .tests
            .iter()
            .filter_map(|t| match t {
                TestOutcome::Skipped(s) => Some((s.name.clone(), s.reason.clone())),
                TestOutcome::Ran(_) => None,
            })
            .collect();
        let mut vector_failures: Vec<String> = Vec::new();
        for (label, v) in [("A", &self.vectors_a), ("B", &self.vectors_b)] {
            vector_failures.extend(v.failures().into_iter().map(|f| format!("{label}: {f}")));
        }
        if let Some(p) = &self.reported_pdfs {
            vector_failures.extend(p.failures());
        }
        FamilyVerdict::decide(alpha, rows, skipped, vector_failures, Vec::new())
    }
}

#[cfg(test)]
mod tests;
