//! An estimate of how long a planned unit runs, for `--dry-run` and the progress bars.
//!
//! This is a cost model, not a measurement: nanoseconds per sample per test for each kind,
//! set from rough single-core figures on a 2-core x86-64 machine (CLAIMS.md gives the
//! sampler costs: a few ns to about 30 ns a direction), plus a serial setup per partition cell
//! (exact cell probabilities). Work that the kinds spread over threads is divided by the
//! thread count; timing loops are not (they run one thread on purpose). On the four suites it
//! came to 0.55-1.0 times the run times measured on 2026-12-15 (suites/README.md).

use super::plan::PlannedUnit;
use super::test_spec::TestSpec;
use super::Kind;
use crate::checks::uniformity::DEFAULT_MARGINAL_CAP;
use crate::results::Expect;

// The uniformity constants were refitted on 2026-12-15 to the runs of suites/ci.toml and
// suites/claims.toml (their per-unit seconds against these estimates): a 1e9 unit of 7 tests
// takes 81-124 s on 2 cores, a 1e6 unit about 0.3 s, of which the marginal tests' sort is a
// serial third.

/// Drawing one direction (uniforms plus the warp), and the vector checks, ns.
pub const NS_GENERATE: f64 = 20.0;
/// Binning one direction into a partition and counting it, ns.
pub const NS_BIN: f64 = 12.0;
/// One real spherical harmonic term, ns (a Sobolev test of degree D has (D + 1)^2 - 1).
pub const NS_HARMONIC: f64 = 2.0;
/// Sorting one marginal value for KS or AD (serial: one sort per marginal), ns.
pub const NS_SORT: f64 = 60.0;
/// Fixed work of a uniformity unit (its residual-map plots), ns.
pub const NS_UNIFORMITY_UNIT: f64 = 5e7;
/// The serial tests per direction (8 harmonics, 64 + 64 products, one cube cell), ns.
pub const NS_SERIAL: f64 = 45.0;
/// One marginal test (KS or AD) per direction, ns.
pub const NS_MARGINAL: f64 = 8.0;
/// Exact probability of one cell, ns (closed forms; quadrature cells cost more).
pub const NS_CELL_SETUP: f64 = 2_000.0;
/// One area-element point by finite differences, ns.
pub const NS_AREA_POINT: f64 = 60.0;
/// One exact texel solid angle, ns.
pub const NS_TEXEL: f64 = 100.0;
/// The whole precision sweep, CPU ns per random input of a row: every map and sampler in
/// both float types against its f64 reference, and the cone and lobe tables (`hatbox run
/// suites/stress.toml --only extremes`, 1e7 inputs a row: 288 s user on 2026-12-24;
/// `suites/ci.toml`'s 1e5: 2.9 s).
pub const NS_PRECISION_SWEEP: f64 = 29_000.0;
/// One timed sample plus its share of the two baselines timed beside it, ns.
pub const NS_TIMING: f64 = 40.0;
/// One direction of each of a compare unit's two streams through the two-sample family, ns.
pub const NS_COMPARE_PAIR: f64 = 700.0;
/// One envmap importance sample and its estimate, ns.
pub const NS_ENVMAP: f64 = 150.0;
/// One envmap sample binned for the chi-square test, ns.
pub const NS_ENVMAP_BIN: f64 = 150.0;
/// One texel of the quadratures of the envmap checks (pdf integral, quadrature variance), ns.
pub const NS_ENVMAP_TEXEL: f64 = 50.0;

/// Estimated wall seconds of `unit` on `threads` threads.
pub fn unit_seconds(unit: &PlannedUnit, threads: usize) -> f64 {
    let threads = threads.max(1) as f64;
    let n = unit.samples as f64;
    let (parallel_ns, serial_ns) = match unit.kind {
        Kind::Uniformity | Kind::Density => {
            let mut per_sample = NS_GENERATE;
            let mut setup = NS_UNIFORMITY_UNIT;
            let g = unit.tests.contains(&TestSpec::G);
            let marginal_n = n.min(DEFAULT_MARGINAL_CAP as f64);
            for t in &unit.tests {
                match t {
                    TestSpec::Partition(p) => {
                        per_sample += NS_BIN;
                        setup += p.cells() as f64 * NS_CELL_SETUP * if g { 1.1 } else { 1.0 };
                    }
                    TestSpec::Sobolev { max_degree } => {
                        let d = f64::from(*max_degree);
                        per_sample += ((d + 1.0) * (d + 1.0) - 1.0) * NS_HARMONIC;
                    }
                    TestSpec::Serial { .. } => per_sample += NS_SERIAL,
                    TestSpec::Ks | TestSpec::Ad => {
                        per_sample += NS_MARGINAL;
                        setup += 2.0 * marginal_n * NS_SORT;
                    }
                    _ => {}
                }
            }
            // A unit expecting a rejection also searches for the samples needed to reject:
            // the family again at N = 2^8, 2^9, ... up to the budget, about twice the budget.
            let search = if unit.expect == Expect::Reject {
                3.0
            } else {
                1.0
            };
            (search * n * per_sample, search * setup)
        }
        Kind::Jacobian => {
            let mut ns = 0.0;
            for t in &unit.tests {
                match t {
                    TestSpec::AreaElement { w, h } => {
                        ns += f64::from(*w) * f64::from(*h) * NS_AREA_POINT
                    }
                    TestSpec::Texels { w, h } => ns += f64::from(*w) * f64::from(*h) * NS_TEXEL,
                    _ => {}
                }
            }
            (ns, 0.0)
        }
        // The unit that makes the sweep; the plan charges the units that only read it nothing.
        Kind::Precision => {
            let (inputs, _) = super::kinds::precision::sweep_of(unit);
            (inputs as f64 * NS_PRECISION_SWEEP, 0.0)
        }
        Kind::Timing => (0.0, n * NS_TIMING * unit.tests.len() as f64),
        Kind::Envmap => envmap_ns(unit),
        // Two streams summarised side by side (two threads at most), then the marginals sorted.
        Kind::Compare => (0.0, n * NS_COMPARE_PAIR),
    };
    (parallel_ns / threads + serial_ns) * 1e-9
}

/// `(parallel, serial)` ns of an envmap unit: chi2 bins the budget per sampler in parallel;
/// pdf, zero-variance and lit-texel draw up to 2^20 samples each; efficiency draws the budget
/// per sampler and integral (5, plus the uniform baseline when the unit covers every map)
/// and the quadrature variance of every texel (8 sun positions x 2 integrals more for a
/// sun-and-sky scene).
fn envmap_ns(unit: &PlannedUnit) -> (f64, f64) {
    let n = unit.samples as f64;
    let samplers = if unit.subject.map().is_some() {
        1.0
    } else {
        3.0
    };
    let texels = unit.envmap.size.map_or(32768.0, |(w, h)| (w * h) as f64);
    let (mut parallel, mut serial) = (0.0, 5e6);
    for t in &unit.tests {
        let TestSpec::Named(name) = t else { continue };
        match *name {
            "chi2" => parallel += n * samplers * NS_ENVMAP_BIN,
            "pdf" | "zero-variance" | "lit-texel" => {
                serial += n.min(1048576.0) * samplers * NS_ENVMAP
            }
            "pdf-integral" => serial += 4.0 * texels * samplers * NS_ENVMAP_TEXEL,
            "efficiency" => {
                let with_baseline = samplers + if samplers > 1.0 { 1.0 } else { 0.0 };
                let sun = unit.subject.scene() == Some("sun-and-sky");
                let quadratures = samplers * if sun { 5.0 + 16.0 } else { 5.0 };
                serial += n * with_baseline * 5.0 * NS_ENVMAP
                    + 4.0 * texels * quadratures * NS_ENVMAP_TEXEL;
            }
            _ => serial += 1e8,
        }
    }
    (parallel, serial)
}
