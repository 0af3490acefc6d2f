//! The results of a run, as checks return them and `results.json` stores them
//! (schema `hatbox.results/1`, DESIGN.md). Checks fill these; only the report layer formats
//! them.

use serde::{Deserialize, Serialize};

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
    Accept,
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
    pub kind: String,
    pub subject: String,
    pub test: String,
    pub samples: u64,
    pub statistic: Option<f64>,
    pub dof: Option<f64>,
    pub p_value: Option<f64>,
    /// True when `p_value` is only an upper bound (the survival function underflowed).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub p_value_is_bound: bool,
    /// The level the p-value was held to (after Holm), or the bound a deterministic figure
    /// was held to.
    pub threshold: Option<f64>,
    pub expect: Expect,
    pub outcome: Outcome,
    pub passed: bool,
    pub seconds: f64,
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
    Reproduced,
    Refuted,
    /// True with a caveat the report states.
    Qualified,
    /// The evidence that decides it is missing (not run, or not in this build).
    Pending,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClaimResult {
    pub id: String,
    pub verdict: ClaimVerdict,
    pub measured: String,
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
    pub schema: String,
    pub suite: String,
    pub seed: u64,
    pub verdict: Verdict,
    pub alpha: f64,
    pub correction: String,
    pub checks: Vec<CheckResult>,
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
    pub complete: bool,
    pub units_planned: usize,
    pub units_done: usize,
    pub threads: usize,
    pub scale: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub only: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// Wall seconds so far.
    pub seconds: f64,
    pub hatbox_version: String,
}
