//! Statistics: partitions with exact cell probabilities, goodness-of-fit tests, corrections.
//!
//! Everything here works on directions in f64 and is independent of how they were made: no
//! partition is built from any sampler's map, so binning cannot be circular.

pub(crate) mod density_cells;
pub mod partitions;
pub mod quadrature;
pub mod serial;
pub(crate) mod total_order_sort;

use crate::geometry::Vec3;
use crate::targets::Target;

pub mod anderson_darling;
pub mod chi_square;
pub mod holm;
pub mod inverse_pdf;
pub mod kolmogorov_smirnov;
pub mod max_cell;
pub mod noncentrality;
pub mod sobolev;
pub mod spherical_harmonics;
#[cfg(target_arch = "x86_64")]
mod spherical_harmonics_avx2;
#[cfg(target_arch = "x86_64")]
mod spherical_harmonics_avx512;
#[cfg(target_arch = "x86_64")]
mod spherical_harmonics_lanes;
pub mod two_sample;
pub mod vectors;

/// A p-value, or an upper bound on one when the true value is below what f64 represents.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PValue {
    /// The p-value, or the bound when `is_upper_bound`.
    pub value: f64,
    /// True when the survival function underflowed: the p-value is `< value`.
    pub is_upper_bound: bool,
}

impl PValue {
    /// The smallest p-value reported as measured; below it, `< 1e-300`.
    pub(crate) const FLOOR: f64 = 1e-300;

    /// Wraps a survival-function value, turning underflow (0 or subnormal) into a bound.
    pub fn from_sf(p: f64) -> PValue {
        if p.is_nan() {
            PValue {
                value: f64::NAN,
                is_upper_bound: false,
            }
        } else if p < Self::FLOOR {
            PValue {
                value: Self::FLOOR,
                is_upper_bound: true,
            }
        } else {
            PValue {
                value: p.min(1.0),
                is_upper_bound: false,
            }
        }
    }

    /// `p < threshold`, treating a bound as the value it bounds.
    pub fn below(&self, threshold: f64) -> bool {
        self.value < threshold
    }
}

impl std::fmt::Display for PValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.is_upper_bound {
            write!(f, "< {:.0e}", self.value)
        } else if self.value >= 1e-3 {
            write!(f, "{:.4}", self.value)
        } else {
            write!(f, "{:.3e}", self.value)
        }
    }
}

/// The result of one goodness-of-fit test.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct TestStat {
    /// The test's name, e.g. `"cube-chi2"`, `"sobolev-4"`, `"ks-z"`.
    pub name: String,
    /// The test statistic (chi-square, Sobolev `S_n`, KS `D`, ...).
    pub statistic: f64,
    /// Degrees of freedom, for tests that have them.
    pub dof: Option<f64>,
    /// Its p-value under the test's null distribution.
    pub p_value: PValue,
    /// Extra figures a report shows (cells pooled, max |residual| and where, ...).
    #[serde(skip_serializing_if = "serde_json::Map::is_empty")]
    pub metrics: serde_json::Map<String, serde_json::Value>,
}

/// A test that was not run because its p-value could not be trusted on this input (too few
/// samples for its asymptotics, ...). Reported as skipped, never as a number.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Skipped {
    /// The test's name, as [`TestStat::name`] would have been.
    pub name: String,
    /// Why, in words a user can act on (e.g. "n = 12 < 30 samples needed").
    pub reason: String,
}

impl std::fmt::Display for Skipped {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: skipped: {}", self.name, self.reason)
    }
}

/// What running one test gives: its statistic and p-value, or the reason it was skipped.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub enum TestOutcome {
    /// The test ran.
    Ran(TestStat),
    /// It did not, and why.
    Skipped(Skipped),
}

impl TestOutcome {
    /// A skipped test named `name`, for `reason`.
    pub fn skipped(name: impl Into<String>, reason: impl Into<String>) -> TestOutcome {
        TestOutcome::Skipped(Skipped {
            name: name.into(),
            reason: reason.into(),
        })
    }

    /// The test's name, ran or skipped.
    pub fn name(&self) -> &str {
        match self {
            TestOutcome::Ran(t) => &t.name,
            TestOutcome::Skipped(s) => &s.name,
        }
    }

    /// The same outcome under another name (callers name tests after their partition or
    /// marginal, e.g. `"cube-64-chi2"`, `"ks-z"`).
    pub(crate) fn renamed(self, name: impl Into<String>) -> TestOutcome {
        match self {
            TestOutcome::Ran(mut t) => {
                t.name = name.into();
                TestOutcome::Ran(t)
            }
            TestOutcome::Skipped(mut s) => {
                s.name = name.into();
                TestOutcome::Skipped(s)
            }
        }
    }

    /// The statistic, when the test ran.
    pub fn ran(&self) -> Option<&TestStat> {
        match self {
            TestOutcome::Ran(t) => Some(t),
            TestOutcome::Skipped(_) => None,
        }
    }

    /// The p-value, when the test ran.
    pub fn p_value(&self) -> Option<PValue> {
        self.ran().map(|t| t.p_value)
    }
}

/// The exact probability of every cell of a partition under a target.
#[derive(Clone, Debug)]
pub struct CellProbabilities {
    /// `p[i]`, the probability of cell `i`; they sum to 1 up to `max_abs_error` per cell.
    pub p: Vec<f64>,
    /// A bound on `|p_i - true p_i|`, the largest over cells (0 for closed forms up to
    /// round-off; the quadrature error bound otherwise).
    pub max_abs_error: f64,
    /// `"closed form"` or the quadrature used.
    pub method: &'static str,
}

impl CellProbabilities {
    /// Sets to exactly 0 the cells whose probability is negative by no more than round-off
    /// (the error bound plus 16 ulps of 1): a cell wholly outside a cap's support, say, whose
    /// corner formulas cancel to -1e-17. A value further below 0 is left for the test to
    /// refuse, since it means a wrong formula rather than rounding.
    pub(crate) fn clamp_round_off(mut self) -> CellProbabilities {
        let floor = -(self.max_abs_error + 16.0 * f64::EPSILON);
        for p in &mut self.p {
            if *p < 0.0 && *p >= floor {
                *p = 0.0;
            }
        }
        self
    }
}

/// Directions whose cells [`Partition::count_into`] looks up before it counts them: 1 KB of
/// cell indices, in L1 beside the directions.
pub(crate) const LOOKUP_BLOCK: usize = 256;

/// A partition of the sphere into cells, computed from the direction alone.
pub trait Partition: Send + Sync {
    /// E.g. `"cube-64"`, `"healpix-32"`, `"lat-long-64x32"`, `"cube-64@rot1"`.
    fn name(&self) -> String;
    /// The number of cells.
    fn len(&self) -> usize;
    /// Whether it has no cells (no partition hatbox builds is empty).
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The cell holding the unit direction `omega` (any finite nonzero vector is accepted;
    /// the result is always `< len()`).
    fn cell(&self, omega: Vec3<f64>) -> usize;
    /// Adds one to `counts[self.cell(omega)]` for every direction of `dirs`. The engine calls
    /// it once a chunk, so that behind a `dyn Partition` the look-up loop still runs with
    /// `cell` inlined: this default body is compiled for each partition type.
    ///
    /// The counts are u32, half the cache of u64 counts, so that large tables (HEALPix 64's
    /// 49152 cells, several partitions at once) stay in a core's L2 cache: the caller counts
    /// at most `u32::MAX` directions into them before it adds them into wider counts
    /// ([`crate::checks::binning::CellCounts`] does).
    ///
    /// The look-ups of a block go into a buffer first and the counts after, so that a
    /// branch-free `cell` vectorizes, compiled for the widest vector unit the CPU has
    /// (`crate::fastmath::with_widest_vectors`).
    #[inline]
    fn count_into(&self, dirs: &[Vec3<f64>], counts: &mut [u32]) {
        crate::fastmath::with_widest_vectors(
            #[inline(always)]
            || {
                let mut cells = [0u32; LOOKUP_BLOCK];
                for block in dirs.chunks(LOOKUP_BLOCK) {
                    for (c, &omega) in cells.iter_mut().zip(block) {
                        *c = self.cell(omega) as u32;
                    }
                    for &c in &cells[..block.len()] {
                        counts[c as usize] += 1;
                    }
                }
            },
        )
    }
    /// [`Partition::count_into`], and the cell of each direction of `dirs` in
    /// `cells[..dirs.len()]`, for a caller that derives other cells from them (the serial
    /// pair table from a finer cube partition's cells).
    #[inline]
    fn count_into_keeping_cells(&self, dirs: &[Vec3<f64>], counts: &mut [u32], cells: &mut [u32]) {
        crate::fastmath::with_widest_vectors(
            #[inline(always)]
            || {
                for (c, &omega) in cells[..dirs.len()].iter_mut().zip(dirs) {
                    *c = self.cell(omega) as u32;
                }
                for &c in &cells[..dirs.len()] {
                    counts[c as usize] += 1;
                }
            },
        )
    }
    /// Exact cell probabilities under `target`.
    /// An error when the partition cannot give exact probabilities for this target (say so,
    /// naming the target; never return approximate numbers silently).
    fn cell_probabilities(
        &self,
        target: &Target,
    ) -> Result<CellProbabilities, crate::error::HatboxError>;
}
