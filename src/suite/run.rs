//! The runner: each planned unit goes to the [`CheckKind`] of its kind, in plan order; after
//! each unit the rows so far are gated ([`crate::gate`]), the claims decided
//! (`claims`) and handed to a checkpoint (which rewrites results.json), so an
//! interrupted run keeps what finished.
//!
//! Determinism: units run one after the other in plan order, on a pool of the requested
//! number of threads; a kind parallelizes inside a unit by chunks seeded from
//! (seed, unit stream, chunk) ([`RunContext::chunk_rng`]) and merges them in chunk order, so
//! the rows do not depend on the thread count.

use super::claims;
use super::evidence::{Figures, TypedEvidence};
use super::plan::{Plan, PlannedUnit};
use super::progress_sink::ProgressSink;
use crate::error::HatboxError;
use crate::figures::Artifact;
use crate::gate;
use crate::results::{CheckResult, Results, RunInfo, UnitArtifact, Verdict, SCHEMA};
use crate::rng::HatRng;
use std::any::Any;
use std::collections::{BTreeMap, HashSet};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// A kind of check (uniformity, jacobian, precision, timing, envmap): runs one planned unit.
///
/// Contract:
/// - return one row per test (start each from [`PlannedUnit::result`], so ids are
///   `<unit id>/<test>` and unique), with `statistic`, `dof`, `p_value` (and
///   `p_value_is_bound`) for a statistical test, or `outcome` and `threshold` for a figure
///   held to a bound, and the metrics suites/README.md names;
/// - leave `threshold`, `outcome` and `passed` of p-value rows to the runner (Holm);
/// - draw random numbers only from [`RunContext::chunk_rng`] and merge chunks in order;
/// - build only what the unit needs, sharing run-wide tables through [`RunContext::cached`];
/// - report progress in samples with [`RunContext::advance`]; never print;
/// - return `Err` only for input the suite should not have let through (a parameter out of
///   range, a partition without exact probabilities for the target); a sampler's NaN or
///   non-unit vector is a row that rejects, not an error.
pub trait CheckKind: Sync {
    /// The kind's name as written in suites: one of [`super::Kind::NAMES`].
    fn kind(&self) -> &'static str;
    /// Runs one unit of this kind; see the contract above.
    fn run(&self, unit: &PlannedUnit, ctx: &RunContext) -> Result<UnitOutput, HatboxError>;
}

/// What a kind returns for one unit: its rows, the pictures the report draws, and the typed
/// figures of some of its rows that a claim reads ([`super::evidence`]), by row id.
#[derive(Debug, Default)]
pub struct UnitOutput {
    /// The unit's rows, one a test or more.
    pub results: Vec<CheckResult>,
    /// The pictures the report draws for the unit.
    pub artifacts: Vec<Artifact>,
    /// Typed figures of some rows, by row id, for the claims to read.
    pub figures: Vec<(String, Figures)>,
}

impl From<Vec<CheckResult>> for UnitOutput {
    fn from(results: Vec<CheckResult>) -> UnitOutput {
        UnitOutput {
            results,
            ..UnitOutput::default()
        }
    }
}

type Cell = Arc<Mutex<Option<Arc<dyn Any + Send + Sync>>>>;

/// Run-wide memo of built things (partitions, cell probabilities, tables), keyed by name.
#[derive(Default)]
pub struct Cache {
    cells: Mutex<BTreeMap<String, Cell>>,
}

/// What a kind sees of the run while it runs a unit.
pub struct RunContext<'a> {
    seed: u64,
    alpha: f64,
    threads: usize,
    index: usize,
    done: AtomicU64,
    progress: &'a dyn ProgressSink,
    cache: Arc<Cache>,
}

impl<'a> RunContext<'a> {
    /// A context outside any run (for a kind's own tests): no progress, a fresh cache.
    pub fn standalone(seed: u64, alpha: f64) -> RunContext<'static> {
        RunContext {
            seed,
            alpha,
            threads: rayon::current_num_threads(),
            index: 0,
            done: AtomicU64::new(0),
            progress: &super::progress_sink::Silent,
            cache: Arc::new(Cache::default()),
        }
    }

    /// The run's seed (the suite's, or `--seed`).
    pub fn seed(&self) -> u64 {
        self.seed
    }
    /// The suite's family-wise alpha.
    pub fn alpha(&self) -> f64 {
        self.alpha
    }
    /// Threads of the pool the unit runs on (rayon's current pool).
    pub fn threads(&self) -> usize {
        self.threads
    }
    /// The generator of chunk `chunk` of `unit`: `rng::chunk_rng(seed, unit.stream, chunk)`.
    pub fn chunk_rng(&self, unit: &PlannedUnit, chunk: u64) -> HatRng {
        crate::rng::chunk_rng(self.seed, unit.stream, chunk)
    }
    /// `samples` more of the unit's budget are done; callable from any thread.
    pub fn advance(&self, samples: u64) {
        let done = self.done.fetch_add(samples, Ordering::Relaxed) + samples;
        self.progress.unit_advanced(self.index, done);
    }
    /// The value built once per run under `key` (by the first caller; later callers get the
    /// same `Arc`). An error is not cached. `key` must always name the same type.
    pub fn cached<T: Any + Send + Sync>(
        &self,
        key: &str,
        build: impl FnOnce() -> Result<T, HatboxError>,
    ) -> Result<Arc<T>, HatboxError> {
        let cell = {
            let mut cells = self
                .cache
                .cells
                .lock()
                .map_err(|_| HatboxError::Invalid("run cache poisoned".into()))?;
            cells.entry(key.to_string()).or_default().clone()
        };
        let mut slot = cell
            .lock()
            .map_err(|_| HatboxError::Invalid(format!("run cache entry '{key}' poisoned")))?;
        if slot.is_none() {
            *slot = Some(Arc::new(build()?));
        }
        let any = slot.as_ref().map(Arc::clone).expect("filled above");
        any.downcast::<T>().map_err(|_| {
            HatboxError::Invalid(format!("run cache entry '{key}' holds another type"))
        })
    }
}

/// Called after every unit with the results so far and the artifacts so far.
pub type Checkpoint<'a> = dyn FnMut(&Results, &[UnitArtifact]) -> Result<(), HatboxError> + 'a;

/// What a run produced.
#[derive(Debug)]
pub struct RunOutput {
    /// The gated rows, the claims and the verdict.
    pub results: Results,
    /// Every unit's pictures, with their PNG file names.
    pub artifacts: Vec<UnitArtifact>,
}

/// Runs `plan`. `kinds` implement the check kinds (a unit whose kind is missing gives one
/// skipped row: its kind is not in this build); `checkpoint` is called after every unit
/// (and once for an empty plan) with the results so far.
pub fn run_plan(
    plan: &Plan,
    kinds: &[&dyn CheckKind],
    progress: &dyn ProgressSink,
    checkpoint: &mut Checkpoint<'_>,
) -> Result<RunOutput, HatboxError> {
    let by_name = kinds_by_name(kinds)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(plan.threads)
        .build()
        .map_err(|e| HatboxError::Invalid(format!("cannot start {} threads: {e}", plan.threads)))?;
    let cache = Arc::new(Cache::default());
    let started = Instant::now();
    let run_id = new_run_id();
    let total = plan.units.len();
    let mut rows: Vec<CheckResult> = Vec::new();
    let mut artifacts: Vec<UnitArtifact> = Vec::new();
    let mut ids: HashSet<String> = HashSet::new();
    let mut files: HashSet<String> = HashSet::new();
    let mut typed = TypedEvidence::default();
    let mut results = assemble(plan, &mut rows, &typed, 0, started, &run_id);
    if total == 0 {
        checkpoint(&results, &artifacts)?;
    }
    for (index, unit) in plan.units.iter().enumerate() {
        progress.unit_started(index, total, unit);
        let t0 = Instant::now();
        let output = match by_name.get(unit.kind.name()) {
            None => UnitOutput::from(vec![unit.skipped(&format!(
                "the {} check kind is not in this build",
                unit.kind.name()
            ))]),
            Some(kind) => {
                let ctx = RunContext {
                    seed: plan.seed,
                    alpha: plan.suite.alpha,
                    threads: plan.threads,
                    index,
                    done: AtomicU64::new(0),
                    progress,
                    cache: Arc::clone(&cache),
                };
                pool.install(|| kind.run(unit, &ctx))
                    .map_err(|e| HatboxError::Invalid(format!("check {}: {e}", unit.id)))?
            }
        };
        let seconds = t0.elapsed().as_secs_f64();
        let mut unit_rows = output.results;
        if unit_rows.is_empty() {
            unit_rows.push(unit.skipped("the check kind returned no rows"));
        }
        stamp_rows(unit, &mut unit_rows, seconds, &mut ids, &mut typed)?;
        for (row, figures) in output.figures {
            if !unit_rows.iter().any(|r| r.id == row) {
                return Err(HatboxError::Invalid(format!(
                    "check kind '{}' returned figures of a row it did not return, '{row}'",
                    unit.kind.name()
                )));
            }
            typed.insert(row, &unit.id, figures);
        }
        for a in output.artifacts {
            artifacts.push(name_artifact(unit, a, &mut files));
        }
        let first = rows.len();
        rows.extend(unit_rows);
        results = assemble(plan, &mut rows, &typed, index + 1, started, &run_id);
        checkpoint(&results, &artifacts)?;
        progress.unit_finished(index, total, unit, &results.checks[first..], seconds);
    }
    progress.run_finished(&results);
    Ok(RunOutput { results, artifacts })
}

/// The kinds by name; two of one name are an error.
fn kinds_by_name<'k>(
    kinds: &[&'k dyn CheckKind],
) -> Result<BTreeMap<&'static str, &'k dyn CheckKind>, HatboxError> {
    let mut by_name: BTreeMap<&str, &dyn CheckKind> = BTreeMap::new();
    for k in kinds {
        if by_name.insert(k.kind(), *k).is_some() {
            return Err(HatboxError::Invalid(format!(
                "two implementations of check kind '{}' were given",
                k.kind()
            )));
        }
    }
    Ok(by_name)
}

/// Marks each row of `unit` with its family (the unit id), its precision (unless the kind
/// gave one) and, when the kind timed none, the unit's `seconds`; records its unit and float
/// type for the claims. A row id seen before in the run is an error.
fn stamp_rows(
    unit: &PlannedUnit,
    rows: &mut [CheckResult],
    seconds: f64,
    ids: &mut HashSet<String>,
    typed: &mut TypedEvidence,
) -> Result<(), HatboxError> {
    for r in rows {
        if !ids.insert(r.id.clone()) {
            return Err(HatboxError::Invalid(format!(
                "check kind '{}' returned the row id '{}' twice",
                unit.kind.name(),
                r.id
            )));
        }
        r.metrics
            .insert(gate::FAMILY.into(), unit.id.clone().into());
        typed.record_row(&r.id, &unit.id, unit.precision);
        r.metrics
            .entry("precision")
            .or_insert_with(|| unit.precision.name().into());
        if r.seconds == 0.0 {
            r.seconds = seconds;
        }
    }
    Ok(())
}

/// `artifact` of `unit` with its PNG file name, `<unit id>-<name>.png` made file-safe, and
/// `-2`, `-3` ... before `.png` when the name is taken in `files`.
fn name_artifact(
    unit: &PlannedUnit,
    artifact: Artifact,
    files: &mut HashSet<String>,
) -> UnitArtifact {
    let mut file = file_safe(&format!("{}-{}", unit.id, artifact.name));
    let stem = file.clone();
    let mut n = 2;
    while !files.insert(file.clone()) {
        file = format!("{stem}-{n}");
        n += 1;
    }
    UnitArtifact {
        unit_id: unit.id.clone(),
        file: format!("{file}.png"),
        artifact,
    }
}

/// `<unix seconds>.<nanoseconds>-<process id>`: names one run (see [`RunInfo::run_id`]).
fn new_run_id() -> String {
    let t = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap_or_default();
    format!(
        "{}.{:09}-{}",
        t.as_secs(),
        t.subsec_nanos(),
        std::process::id()
    )
}

/// Gates the rows so far and wraps them as results.json, the claims decided from them and
/// their typed figures. Until the last unit is done the verdict is [`Verdict::Incomplete`],
/// never the gate's pass or fail of the rows so far.
fn assemble(
    plan: &Plan,
    rows: &mut [CheckResult],
    typed: &TypedEvidence,
    done: usize,
    started: Instant,
    run_id: &str,
) -> Results {
    gate::apply(rows, plan.suite.alpha);
    let complete = done == plan.units.len();
    Results {
        schema: SCHEMA.to_string(),
        suite: plan.suite.name.clone(),
        seed: plan.seed,
        verdict: if complete {
            gate::verdict(rows)
        } else {
            Verdict::Incomplete
        },
        alpha: plan.suite.alpha,
        correction: "holm".into(),
        checks: rows.to_vec(),
        claims: claims::decide(&plan.suite.claims, rows, typed),
        run: Some(RunInfo {
            run_id: run_id.to_string(),
            complete,
            units_planned: plan.units.len(),
            units_done: done,
            threads: plan.threads,
            scale: plan.scale,
            only: plan.only.clone(),
            description: plan.suite.description.clone(),
            seconds: started.elapsed().as_secs_f64(),
            hatbox_version: env!("CARGO_PKG_VERSION").into(),
        }),
    }
}

/// Every character outside `[A-Za-z0-9._-]` becomes `-`.
pub fn file_safe(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-') {
                c
            } else {
                '-'
            }
        })
        .collect()
}
