//! The results of a run, as checks return them and `results.json` stores them
//! (schema `hatbox.results/1`, DESIGN.md). Checks fill these; only the report layer formats
//! them.

use serde::{Deserialize, Serialize};

/// The `schema` string of results.json this crate writes and reads.
pub const SCHEMA: &str = "hatbox.results/1";

/// What the suite says should happen to a check.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Expect {
    /// The subject is believed correct: the test should not reject it.
    Accept,
    /// The subject is a known defect: the test should reject it.
    Reject,
}

/// What happened.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Outcome {
    /// The test ran and did not reject the subject (p-value at or above `threshold`, or the
    /// figure within its bound).
    Accept,
    /// The test ran and rejected the subject.
    Reject,
    /// Not run, with the reason in `metrics.skip_reason` (too few samples for the test's
    /// asymptotics, a capability not built yet ...). A skipped check neither passes nor fails
    /// the gate.
    Skipped,
}

/// One row of `checks` in results.json.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CheckResult {
    /// `kind/subject/test`, e.g. `uniformity/equal-area-cylindrical/cube-64-chi2`.
    pub id: String,
    /// The check kind of the suite entry (`uniformity`, `jacobian`, `precision`, ...).
    pub kind: String,
    /// What was checked: a sampler or map name, or a pair for a comparison.
    pub subject: String,
    /// The test within the kind, e.g. `cube-64-chi2`.
    pub test: String,
    /// Samples drawn for the row (0 for a deterministic check).
    pub samples: u64,
    /// The test statistic, where the test has one.
    pub statistic: Option<f64>,
    /// Degrees of freedom of the statistic's null distribution, where it has them.
    pub dof: Option<f64>,
    /// Probability under the test's null of a statistic at least as extreme.
    pub p_value: Option<f64>,
    /// True when `p_value` is only an upper bound (the survival function underflowed).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub p_value_is_bound: bool,
    /// The level the p-value was held to (after Holm), or the bound a deterministic figure
    /// was held to.
    pub threshold: Option<f64>,
    /// What the suite expected.
    pub expect: Expect,
    /// What the test did.
    pub outcome: Outcome,
    /// `outcome` agrees with `expect` (a skipped row is never passed).
    pub passed: bool,
    /// Wall seconds the row took.
    pub seconds: f64,
    /// Further figures of the row, by key (see [`SKIP_REASON`], [`GATE`]).
    #[serde(default)]
    pub metrics: serde_json::Map<String, serde_json::Value>,
}

/// `metrics` key of a skipped row: why its test did not run.
pub const SKIP_REASON: &str = "skip_reason";
/// `metrics` key: `false` takes a row out of Holm and out of the verdict (an informational
/// row: a timing on a shared machine, a figure shown beside the gate).
pub const GATE: &str = "gate";

impl CheckResult {
    /// Marks the row skipped, saying why.
    pub fn skip(&mut self, reason: impl Into<String>) {
        self.outcome = Outcome::Skipped;
        self.metrics
            .insert(SKIP_REASON.into(), serde_json::Value::String(reason.into()));
    }

    /// Why the row was skipped; `None` for a row that ran.
    pub fn skip_reason(&self) -> Option<&str> {
        self.metrics.get(SKIP_REASON).and_then(|v| v.as_str())
    }

    /// Takes the row out of Holm and out of the verdict: it is shown, not gated.
    pub fn set_informational(&mut self) {
        self.metrics
            .insert(GATE.into(), serde_json::Value::Bool(false));
    }

    /// True for a row shown beside the gate but not counted by it.
    pub fn is_informational(&self) -> bool {
        self.metrics.get(GATE) == Some(&serde_json::Value::Bool(false))
    }
}

/// Verdict on one claim of CLAIMS.md.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ClaimVerdict {
    /// The evidence supports the claim.
    Reproduced,
    /// The evidence contradicts the claim.
    Refuted,
    /// True with a caveat the report states.
    Qualified,
    /// The evidence that decides it is missing (not run, or not in this build).
    Pending,
}

/// One row of `claims` in results.json: a claim of CLAIMS.md and what the run found.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClaimResult {
    /// The claim's id in CLAIMS.md, e.g. `C5`.
    pub id: String,
    /// What the evidence says of it.
    pub verdict: ClaimVerdict,
    /// The measured figures, in words.
    pub measured: String,
    /// Ids of the check rows the verdict rests on.
    pub evidence: Vec<String>,
    /// The claim in words, as the suite states it.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub text: String,
}

/// The verdict of a run: `pass` when every row that counts passed, `fail` when one failed,
/// `incomplete` whenever the run did not finish (`run.complete` is false: the results.json a
/// run rewrites after each unit, or one an interrupted run left). An incomplete run never
/// passes, whatever its finished rows say.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Verdict {
    /// Every gate held, on all the evidence the suite asked for.
    Pass,
    /// A gate failed.
    Fail,
    /// No gate failed, but evidence the suite asked for is missing: a test of a correct
    /// sampler was skipped (too few samples, say), a known defect's family had no test that
    /// ran, or nothing was tested at all. Never a pass (exit code 1).
    Inconclusive,
    /// The run did not finish (killed, or stopped by an error): the rows of the units that
    /// finished, never a pass (exit code 1 where a verdict is printed at all).
    Incomplete,
}

impl Verdict {
    /// The word results.json uses: `pass`, `fail`, `inconclusive` or `incomplete`.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Pass => "pass",
            Verdict::Fail => "fail",
            Verdict::Inconclusive => "inconclusive",
            Verdict::Incomplete => "incomplete",
        }
    }
}

/// The whole of results.json.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Results {
    /// [`SCHEMA`].
    pub schema: String,
    /// The suite's name.
    pub suite: String,
    /// The master seed every stream of the run derives from.
    pub seed: u64,
    /// The run's verdict.
    pub verdict: Verdict,
    /// The family-wise error rate the p-values are held to.
    pub alpha: f64,
    /// The multiple-testing correction applied to `alpha` (`holm`: Holm, "A simple
    /// sequentially rejective multiple test procedure", Scand. J. Statist. 6, 1979).
    pub correction: String,
    /// The check rows.
    pub checks: Vec<CheckResult>,
    /// The claim rows.
    pub claims: Vec<ClaimResult>,
    /// How the run was made, and whether it finished.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub run: Option<RunInfo>,
}

/// How a run was made. `complete` is false in the results.json a run rewrites after each
/// unit, until the last: an interrupted run leaves the finished units' rows and says so
/// (and its verdict is `incomplete`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunInfo {
    /// Names this run (start time in unix seconds and nanoseconds, and the process id); the
    /// same in results.json, junit.xml and index.html, so that a reader can tell that the
    /// three files of a report come from one run.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub run_id: String,
    /// Every planned unit finished.
    pub complete: bool,
    /// Units in the plan.
    pub units_planned: usize,
    /// Units finished so far.
    pub units_done: usize,
    /// Worker threads the run used.
    pub threads: usize,
    /// The factor the suite's sample counts were scaled by.
    pub scale: f64,
    /// The `--only` filter the plan was restricted by, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub only: Option<String>,
    /// The suite's description.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// Wall seconds so far.
    pub seconds: f64,
    /// The version of hatbox that made the run.
    pub hatbox_version: String,
}

/// A picture a unit made ([`crate::figures::Artifact`]), with the unit's id and the PNG file
/// the report writes it to: what a run hands the report beside its rows.
#[derive(Clone, Debug)]
pub struct UnitArtifact {
    /// The id of the unit that made it; empty for run-wide pictures.
    pub unit_id: String,
    /// `<unit id>-<name>.png` with every character outside `[A-Za-z0-9._-]` made `-`.
    pub file: String,
    /// The picture's data and caption.
    pub artifact: crate::figures::Artifact,
}
