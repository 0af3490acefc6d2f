//! Planning: a suite's checks expanded into units of work, one per (check, subject,
//! precision), narrowed by `--only`, scaled by `--scale`, each with a cost estimate; and the
//! list of what the run has to build (samplers, maps, partitions, scenes), so nothing else is.

use super::test_spec::TestSpec;
use super::{cost, select, CheckSpec, Kind, Suite};
use crate::error::HatboxError;
use crate::real::Precision;
use crate::results::{CheckResult, Expect, Outcome};
use crate::samplers::SamplerParams;
use std::collections::BTreeSet;
use std::fmt::Write as _;

/// What one unit is run on.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Subject {
    /// A sampler, by catalog name.
    Sampler(String),
    /// A map, by name (the jacobian and precision kinds).
    Map(String),
    /// An environment-map scene, in one parametrization or (None) in every one the kind has.
    Scene {
        /// The scene's name or file.
        scene: String,
        /// The parametrization, or `None` for every one.
        map: Option<String>,
    },
    /// A compare check's two samplers, each `NAME` or `NAME@f32` / `NAME@f64`.
    Pair {
        /// The first sampler.
        a: String,
        /// The second sampler.
        b: String,
    },
}

impl Subject {
    /// The name in ids and reports: the sampler's or map's name, or `scene@map`.
    pub fn name(&self) -> String {
        match self {
            Subject::Sampler(s) | Subject::Map(s) => s.clone(),
            Subject::Scene { scene, map: None } => scene.clone(),
            Subject::Scene {
                scene,
                map: Some(m),
            } => format!("{scene}@{m}"),
            Subject::Pair { a, b } => format!("{a}-vs-{b}"),
        }
    }
    /// The sampler's name, for a sampler subject.
    pub fn sampler(&self) -> Option<&str> {
        match self {
            Subject::Sampler(s) => Some(s),
            _ => None,
        }
    }
    /// The map's name, for a map subject or a scene in one parametrization.
    pub fn map(&self) -> Option<&str> {
        match self {
            Subject::Map(m) => Some(m),
            Subject::Scene { map, .. } => map.as_deref(),
            _ => None,
        }
    }
    /// The scene, for a scene subject.
    pub fn scene(&self) -> Option<&str> {
        match self {
            Subject::Scene { scene, .. } => Some(scene),
            _ => None,
        }
    }
}

/// One unit of work: one check of one subject in one float type, handed to a
/// [`super::CheckKind`].
#[derive(Clone, Debug)]
pub struct PlannedUnit {
    /// `<check id>/<subject>/<precision>`, e.g. `uniformity/equal-area-cylindrical/f64`.
    pub id: String,
    /// The id of the check it comes from.
    pub check_id: String,
    /// The check's kind.
    pub kind: Kind,
    /// What it runs on.
    pub subject: Subject,
    /// The float type the subject runs in.
    pub precision: Precision,
    /// The budget after `--scale` (at least 1).
    pub samples: u64,
    /// The tests to run, each giving one row or more.
    pub tests: Vec<TestSpec>,
    /// The sampler parameters of the check.
    pub params: SamplerParams,
    /// What the check expects of the subject: accept, or reject for a known defect.
    pub expect: Expect,
    /// Map size and table method of an envmap unit (the check's `size` and `method`).
    pub envmap: super::EnvmapOptions,
    /// The unit's random stream: `rng::stream_id(id)`. Chunk k of the unit draws from
    /// `rng::chunk_rng(seed, stream, k)` (see [`super::RunContext::chunk_rng`]).
    pub stream: u64,
    /// Seconds, from [`cost::unit_seconds`].
    pub estimate_seconds: f64,
}

impl PlannedUnit {
    /// `<unit id>/<test>`: the id of one row of results.
    pub fn result_id(&self, test: &str) -> String {
        format!("{}/{}", self.id, test)
    }

    /// A row for `test` with everything the plan knows filled in: id, kind, subject, test,
    /// samples, expect, and `metrics.precision`. The kind fills the statistic, p-value or
    /// metric and, for a row without a p-value, its `outcome` (and `threshold` when a bound
    /// decided it). The runner sets `threshold`, `outcome` and `passed` of p-value rows.
    pub fn result(&self, test: &str) -> CheckResult {
        let mut metrics = serde_json::Map::new();
        metrics.insert("precision".into(), self.precision.name().into());
        CheckResult {
            id: self.result_id(test),
            kind: self.kind.name().to_string(),
            subject: self.subject.name(),
            test: test.to_string(),
            samples: self.samples,
            statistic: None,
            dof: None,
            p_value: None,
            p_value_is_bound: false,
            threshold: None,
            expect: self.expect,
            outcome: Outcome::Accept,
            passed: false,
            seconds: 0.0,
            metrics,
        }
    }

    /// A skipped row for the whole unit (test `all`) with the reason in
    /// `metrics.skip_reason`.
    pub fn skipped(&self, reason: &str) -> CheckResult {
        let mut r = self.result("all");
        r.skip(reason);
        r
    }
}

/// What a run must build: only these.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Needs {
    /// Kind names that have units.
    pub kinds: BTreeSet<&'static str>,
    /// Sampler names the units run.
    pub samplers: BTreeSet<String>,
    /// Map names the units run, or scenes are parametrized by.
    pub maps: BTreeSet<String>,
    /// Scene names or files the units run.
    pub scenes: BTreeSet<String>,
    /// Partition names (`cube-64`, `healpix-16@rot1` ...), each with exact cell probabilities.
    pub partitions: BTreeSet<String>,
}

/// Options that change a plan; all default to the suite's own values.
#[derive(Clone, Debug, Default)]
pub struct PlanOptions {
    /// Replaces the suite's seed (`--seed`).
    pub seed: Option<u64>,
    /// Multiplies every sample budget (`--scale`, default 1).
    pub scale: Option<f64>,
    /// Keeps only the units matching these comma-separated patterns (`--only`).
    pub only: Option<String>,
    /// Threads the run will use (for the estimate); default: the machine's.
    pub threads: Option<usize>,
}

#[derive(Clone, Debug)]
/// A suite expanded into units, ready to run ([`plan`]).
pub struct Plan {
    /// The suite it was planned from.
    pub suite: Suite,
    /// The suite's seed, or `--seed`.
    pub seed: u64,
    /// The factor every budget was multiplied by.
    pub scale: f64,
    /// The `--only` filter, if any.
    pub only: Option<String>,
    /// Worker threads of the run.
    pub threads: usize,
    /// The units, in run order.
    pub units: Vec<PlannedUnit>,
    /// What the units need built.
    pub needs: Needs,
}

/// Expands `suite` into units, in file order: checks, then subjects in the order listed, then
/// precisions in the order listed.
pub fn plan(suite: &Suite, opts: &PlanOptions) -> Result<Plan, HatboxError> {
    let (scale, threads) = scale_and_threads(opts)?;
    let mut units = Vec::new();
    for check in &suite.checks {
        let samples = scaled_budget(suite, check, scale)?;
        for subject in subjects(check) {
            for &precision in &check.precision {
                let mut unit = unit_of(check, &subject, precision, samples);
                // What validation looks at (subject, parameters, expectation) is the same
                // in every precision: once per subject is enough.
                if precision == check.precision[0] {
                    validate_unit(suite, check, &unit)?;
                }
                unit.estimate_seconds = cost::unit_seconds(&unit, threads);
                units.push(unit);
            }
        }
    }
    if let Some(only) = &opts.only {
        let keep = select::select(&units, only)?;
        let mut kept = Vec::with_capacity(keep.len());
        for (i, u) in units.into_iter().enumerate() {
            if keep.binary_search(&i).is_ok() {
                kept.push(u);
            }
        }
        units = kept;
    }
    // A run makes each precision sweep once, in the first unit that reads it: only that unit
    // carries its cost.
    let mut swept = Vec::new();
    for u in units.iter_mut().filter(|u| u.kind == Kind::Precision) {
        let (inputs, theta_max) = super::kinds::precision::sweep_of(u);
        let sweep = (inputs, theta_max.to_bits());
        if swept.contains(&sweep) {
            u.estimate_seconds = 0.0;
        } else {
            swept.push(sweep);
        }
    }
    let needs = needs_of(&units);
    Ok(Plan {
        suite: suite.clone(),
        seed: opts.seed.unwrap_or(suite.seed),
        scale,
        only: opts.only.clone(),
        threads,
        units,
        needs,
    })
}

/// `--scale` (default 1) and `--threads` (default: one per core), each checked.
fn scale_and_threads(opts: &PlanOptions) -> Result<(f64, usize), HatboxError> {
    let scale = opts.scale.unwrap_or(1.0);
    if !(scale.is_finite() && scale > 0.0) {
        return Err(HatboxError::Invalid(format!(
            "--scale must be a positive number, got {scale}"
        )));
    }
    match opts.threads {
        Some(0) => return Err(HatboxError::Invalid("--threads must be at least 1".into())),
        Some(t) if t > MAX_THREADS => {
            return Err(HatboxError::Invalid(format!(
                "--threads must be at most {MAX_THREADS}, got {t}"
            )))
        }
        _ => {}
    }
    let threads = opts
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    Ok((scale, threads))
}

/// What a check runs on, in the order it lists them: its samplers, its maps (a precision
/// check: samplers, then maps), its pair, or each scene in each of its maps (or in every
/// parametrization, when it names none).
fn subjects(check: &CheckSpec) -> Vec<Subject> {
    match check.kind {
        Kind::Uniformity | Kind::Timing | Kind::Density => check
            .samplers
            .iter()
            .cloned()
            .map(Subject::Sampler)
            .collect(),
        Kind::Jacobian => check.maps.iter().cloned().map(Subject::Map).collect(),
        Kind::Precision => check
            .samplers
            .iter()
            .cloned()
            .map(Subject::Sampler)
            .chain(check.maps.iter().cloned().map(Subject::Map))
            .collect(),
        Kind::Compare => check
            .pair
            .iter()
            .map(|(a, b)| Subject::Pair {
                a: a.clone(),
                b: b.clone(),
            })
            .collect(),
        Kind::Envmap => {
            let maps: Vec<Option<String>> = if check.maps.is_empty() {
                vec![None]
            } else {
                check.maps.iter().cloned().map(Some).collect()
            };
            check
                .scenes
                .iter()
                .flat_map(|s| {
                    maps.iter().map(move |m| Subject::Scene {
                        scene: s.clone(),
                        map: m.clone(),
                    })
                })
                .collect()
        }
    }
}

/// The unit of `check` on `subject` in `precision`, with its id and stream; its estimate is
/// left at 0.
fn unit_of(
    check: &CheckSpec,
    subject: &Subject,
    precision: Precision,
    samples: u64,
) -> PlannedUnit {
    // A precision check may name a sampler and a map alike (the note's map is both): the
    // map's unit is then `map:NAME`, so every id stays unique.
    let shown = match subject {
        Subject::Map(m) if check.samplers.contains(m) => format!("map:{m}"),
        _ => subject.name(),
    };
    let id = format!("{}/{}/{}", check.id, shown, precision.name());
    PlannedUnit {
        stream: crate::rng::stream_id(&id),
        id,
        check_id: check.id.clone(),
        kind: check.kind,
        subject: subject.clone(),
        precision,
        samples,
        tests: check.tests.clone(),
        params: check.params,
        expect: check.expect,
        envmap: check.envmap,
        estimate_seconds: 0.0,
    }
}

/// The most worker threads a run starts (the engine's limit, for every command).
pub use crate::checks::uniformity::MAX_THREADS;

/// The check's budget times `scale`, rounded, at least 1; an error above the kind's
/// [`Kind::max_samples`], where the plain product would saturate.
fn scaled_budget(suite: &Suite, check: &CheckSpec, scale: f64) -> Result<u64, HatboxError> {
    let scaled = (check.samples as f64 * scale).round();
    let max = check.kind.max_samples();
    if scaled > max as f64 {
        return Err(at_check(
            suite,
            check,
            check.key_lines.samples,
            format!(
                "samples {} x --scale {scale:e} = {scaled:e} is above the largest budget of a {} check, {max}",
                check.samples,
                check.kind.name()
            ),
        ));
    }
    Ok((scaled as u64).max(1))
}

/// An error about `check`, placed at `line` of the suite file (the offending key's, else
/// the check's).
fn at_check(suite: &Suite, check: &CheckSpec, line: Option<usize>, message: String) -> HatboxError {
    HatboxError::input(
        &suite.file,
        format!("line {} (check '{}')", line.unwrap_or(check.line), check.id),
        message,
    )
}

/// Everything a unit's run would refuse about its subject and parameters, found before
/// anything runs, so that `--dry-run` accepts exactly what the run accepts: the sampler is
/// built with the check's parameters (a `theta_max` out of range, or given to a sampler that
/// takes none, an axis given to a whole-sphere sampler), and an envmap unit's samplers are
/// chosen.
fn validate_unit(suite: &Suite, check: &CheckSpec, unit: &PlannedUnit) -> Result<(), HatboxError> {
    let (result, line) = match (&unit.subject, unit.kind) {
        // A precision check's theta_max is the sweep's cone, not a parameter of its samplers.
        (Subject::Sampler(name), Kind::Uniformity | Kind::Timing) => (
            crate::samplers::build(name, &unit.params).map(drop),
            check.key_lines.params,
        ),
        (Subject::Sampler(name), Kind::Density) => (
            crate::samplers::build(name, &unit.params)
                .and_then(|s| super::kinds::density_target_of(name, s.as_ref()).map(drop)),
            check.key_lines.params,
        ),
        (Subject::Scene { .. }, Kind::Envmap) => (
            super::kinds::envmap::samplers_of(unit).map(drop),
            check.key_lines.expect,
        ),
        (Subject::Pair { .. }, Kind::Compare) => (
            super::kinds::compare::samplers_of(unit).map(drop),
            check.key_lines.params,
        ),
        _ => (Ok(()), None),
    };
    result.map_err(|e| at_check(suite, check, line, e.to_string()))
}

fn needs_of(units: &[PlannedUnit]) -> Needs {
    let mut n = Needs::default();
    for u in units {
        n.kinds.insert(u.kind.name());
        if let Some(s) = u.subject.sampler() {
            n.samplers.insert(s.to_string());
        }
        if let Subject::Pair { a, b } = &u.subject {
            for side in [a, b] {
                let (name, _) = super::compare_pair::split_side(side).unwrap_or((side, None));
                n.samplers.insert(name.to_string());
            }
        }
        if let Some(m) = u.subject.map() {
            n.maps.insert(m.to_string());
        }
        if let Some(s) = u.subject.scene() {
            n.scenes.insert(s.to_string());
        }
        for t in &u.tests {
            if let TestSpec::Partition(p) = t {
                n.partitions.insert(p.name());
            }
        }
    }
    n
}

impl Plan {
    /// Estimated wall seconds of the whole plan (sum of the units, which run one after the
    /// other).
    pub fn estimate_seconds(&self) -> f64 {
        self.units.iter().map(|u| u.estimate_seconds).sum()
    }

    /// The plan as `--dry-run` prints it.
    pub fn render(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "suite {} ({}): seed {}, alpha {}, scale {}, {} threads{}",
            self.suite.name,
            self.suite.file.display(),
            self.seed,
            self.suite.alpha,
            self.scale,
            self.threads,
            self.only
                .as_ref()
                .map(|o| format!(", only {o}"))
                .unwrap_or_default()
        );
        let width = self
            .units
            .iter()
            .map(|u| u.id.len())
            .max()
            .unwrap_or(4)
            .max(4);
        let _ = writeln!(
            s,
            "{:<width$}  {:>14}  {:>9}  {:<6}  tests",
            "unit", "samples", "est. s", "expect"
        );
        for u in &self.units {
            let tests: Vec<String> = u.tests.iter().map(TestSpec::name).collect();
            let _ = writeln!(
                s,
                "{:<width$}  {:>14}  {:>9.2}  {:<6}  {}",
                u.id,
                u.samples,
                u.estimate_seconds,
                match u.expect {
                    Expect::Accept => "accept",
                    Expect::Reject => "reject",
                },
                tests.join(" ")
            );
        }
        let list = |set: &BTreeSet<String>| {
            if set.is_empty() {
                "-".to_string()
            } else {
                set.iter().cloned().collect::<Vec<_>>().join(", ")
            }
        };
        let _ = writeln!(
            s,
            "{} units, estimated {:.1} s (a cost model, not a measurement)",
            self.units.len(),
            self.estimate_seconds()
        );
        let kinds: Vec<&str> = self.needs.kinds.iter().copied().collect();
        let _ = writeln!(s, "builds: kinds {}", kinds.join(", "));
        let _ = writeln!(s, "        samplers {}", list(&self.needs.samplers));
        let _ = writeln!(s, "        maps {}", list(&self.needs.maps));
        let _ = writeln!(s, "        partitions {}", list(&self.needs.partitions));
        let _ = writeln!(s, "        scenes {}", list(&self.needs.scenes));
        s
    }
}
