//! Suites: a TOML file says what to check (`schema`, `parse`); planning expands it into
//! units of work and estimates their cost ([`mod@plan`]); the runner hands each unit to the
//! [`CheckKind`] that implements its kind, applies Holm across the run's gates and decides
//! the claims ([`run`], [`crate::gate`], `claims`, with the typed figures of [`evidence`]).
//! The command-line tool hands what came out to [`crate::report`].

pub(crate) mod claims;
pub(crate) mod compare_pair;
pub mod cost;
pub mod evidence;
pub mod kinds;
pub(crate) mod parse;
pub mod plan;
pub mod progress_sink;
pub mod run;
pub(crate) mod schema;
pub(crate) mod select;
pub mod test_spec;

pub use crate::figures::{Artifact, Plot};
pub use parse::{load, parse_str};
pub use plan::{plan, Plan, PlanOptions, PlannedUnit, Subject};
pub use run::{run_plan, CheckKind, RunContext, RunOutput, UnitOutput};
pub use test_spec::{PartitionFamily, PartitionSpec, TestSpec};

use crate::real::Precision;
use crate::results::Expect;
use crate::samplers::SamplerParams;
use std::path::PathBuf;

/// The kinds of check a suite can ask for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Kind {
    /// Goodness of fit of a sampler's directions to the distribution it claims.
    Uniformity,
    /// A map's area element and texel solid angles.
    Jacobian,
    /// f32 against an f64 or exact reference.
    Precision,
    /// Nanoseconds per sample.
    Timing,
    /// Environment-map importance sampling.
    Envmap,
    /// Goodness of fit of a sampler of a density (a lobe, or a pdf): the uniformity family
    /// with cells fitted to the target.
    Density,
    /// Two samplers against each other: the two-sample family ([`crate::checks::compare`]).
    Compare,
}

impl Kind {
    /// Every kind, in the order of [`Kind::NAMES`].
    pub const ALL: [Kind; 7] = [
        Kind::Uniformity,
        Kind::Jacobian,
        Kind::Precision,
        Kind::Timing,
        Kind::Envmap,
        Kind::Density,
        Kind::Compare,
    ];
    /// The kinds' names as suites write them, in the order of [`Kind::ALL`].
    pub const NAMES: [&'static str; 7] = [
        "uniformity",
        "jacobian",
        "precision",
        "timing",
        "envmap",
        "density",
        "compare",
    ];

    /// The name written in suites and returned by [`CheckKind::kind`].
    pub fn name(self) -> &'static str {
        Kind::NAMES[self as usize]
    }

    /// The kind a suite names `s`, if any.
    pub fn from_name(s: &str) -> Option<Kind> {
        Kind::ALL.into_iter().find(|k| k.name() == s)
    }

    /// The largest budget a check of this kind takes, after `--scale`: 2^53 (where a float
    /// budget stops being exact) for the streaming kinds; 2^36 samples for timing, whose
    /// per-batch times are kept (2^20 batches of 2^16, hours of timing already).
    pub fn max_samples(self) -> u64 {
        match self {
            Kind::Timing => 1 << 36,
            _ => schema::MAX_BUDGET,
        }
    }

    /// The budget of a check that gives no `samples`, before `--scale`: directions drawn
    /// (uniformity, density, compare), points of the finite-difference grid (jacobian),
    /// points compared (precision), samples timed (timing), samples per estimate (envmap).
    pub fn default_samples(self) -> u64 {
        match self {
            Kind::Uniformity | Kind::Density | Kind::Compare => 1_000_000,
            Kind::Jacobian => 1 << 20,
            Kind::Precision => 1_000_000,
            Kind::Timing => 1 << 22,
            Kind::Envmap => 1 << 16,
        }
    }
}

/// A validated suite.
#[derive(Clone, Debug)]
pub struct Suite {
    /// The file it was read from (for messages).
    pub file: PathBuf,
    /// Also the default report directory, `reports/<name>`: letters, digits, `.`, `_`, `-`.
    pub name: String,
    /// The suite's `description`, shown in the report.
    pub description: Option<String>,
    /// The master seed every stream derives from (default 1; `--seed` overrides it).
    pub seed: u64,
    /// Family-wise error rate of the run's gates.
    pub alpha: f64,
    /// The `[[check]]` tables, in file order.
    pub checks: Vec<CheckSpec>,
    /// The `[[claim]]` tables, in file order.
    pub claims: Vec<ClaimSpec>,
}

/// One validated `[[check]]`.
#[derive(Clone, Debug)]
pub struct CheckSpec {
    /// Given, or derived: the kind's name when it is the only check of its kind, else
    /// `<kind>-<n>` (n counting that kind's checks from 1, in file order).
    pub id: String,
    /// What kind of check it is.
    pub kind: Kind,
    /// The check's `description`, shown in the report.
    pub description: Option<String>,
    /// The sampler names it checks (catalog names, validated).
    pub samplers: Vec<String>,
    /// The map names it checks (validated).
    pub maps: Vec<String>,
    /// The scene names or files an envmap check runs on.
    pub scenes: Vec<String>,
    /// Default `[f64]`.
    pub precision: Vec<Precision>,
    /// Default [`TestSpec::defaults`] of the kind.
    pub tests: Vec<TestSpec>,
    /// The budget before `--scale`; default [`Kind::default_samples`].
    pub samples: u64,
    /// `theta_max`, the lobe parameters (`kappa`, `g`, `alpha`, `exponent`), the visible
    /// normals' `theta_i` and the unit `axis` (default z), each validated against its range.
    pub params: SamplerParams,
    /// `accept` for subjects believed correct, `reject` for known defects.
    pub expect: Expect,
    /// The `size` and `method` keys of an envmap check.
    pub envmap: EnvmapOptions,
    /// A compare check's `a` and `b`: sampler names, each optionally `@f32` or `@f64`.
    pub pair: Option<(String, String)>,
    /// Line of the check's `kind` key, for messages.
    pub line: usize,
    /// Lines of the keys the planner may refuse (`samples`, `params`, `expect`), so that its
    /// messages name the key's own line; a key not given falls back to [`CheckSpec::line`].
    pub key_lines: KeyLines,
}

/// See [`CheckSpec::key_lines`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct KeyLines {
    /// Line of the `samples` key.
    pub samples: Option<usize>,
    /// Line of the `params` table.
    pub params: Option<usize>,
    /// Line of the `expect` key.
    pub expect: Option<usize>,
}

/// What an envmap check builds its maps and tables with (suites/README.md, keys `size` and
/// `method`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EnvmapOptions {
    /// W x H of every map; `None`: the kind's default for each parametrization.
    pub size: Option<(usize, usize)>,
    /// How the envmap samplers invert their tables (binary search or alias).
    pub method: crate::envmap::SamplingMethod,
}

impl Default for EnvmapOptions {
    fn default() -> EnvmapOptions {
        EnvmapOptions {
            size: None,
            method: crate::envmap::SamplingMethod::BinarySearch,
        }
    }
}

/// One validated `[[claim]]`.
#[derive(Clone, Debug)]
pub struct ClaimSpec {
    /// `C1` .. `C7` (CLAIMS.md).
    pub id: String,
    /// The claim as the suite words it.
    pub text: String,
    /// Ids of checks of this suite whose results decide it.
    pub evidence: Vec<String>,
    /// Line of the claim's `id` key, for messages.
    pub line: usize,
}
