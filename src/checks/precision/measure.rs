//! What the precision sweep measures over a set of inputs: non-finite outputs, `|norm - 1|`,
//! and angle errors held to a bound that allows for the input grid.

use super::{SweepFloat, Tolerances, U32};
use crate::geometry::{angle_between, norm, normalize, Vec3};
use serde::Serialize;

/// Angle errors over a set of inputs, held to `angle_ulps * u + grid_steps * g(input)`.
#[derive(Clone, Debug, Default, Serialize)]
pub struct AngleStats {
    /// Inputs compared.
    pub compared: usize,
    /// The largest angle error, radians.
    pub max: f64,
    /// The input with the largest angle error.
    pub worst_input: Option<Vec<f64>>,
    /// The input-grid step `g` at the worst input.
    pub grid_step_at_worst: f64,
    /// Inputs whose error exceeded their bound.
    pub violations: usize,
    /// The input with the largest error among the violations.
    pub worst_violation_input: Option<Vec<f64>>,
    #[serde(skip)]
    worst_violation: f64,
}

impl AngleStats {
    pub(super) fn record(
        &mut self,
        input: &[f64],
        a: f64,
        u: f64,
        tol: &Tolerances,
        step: impl Fn() -> f64,
    ) {
        if a.is_nan() {
            return;
        }
        self.compared += 1;
        let mut g = None;
        if a > tol.angle_ulps * u {
            let s = step();
            g = Some(s);
            if a > tol.angle_ulps * u + tol.grid_steps * s {
                self.violations += 1;
                if a > self.worst_violation {
                    self.worst_violation = a;
                    self.worst_violation_input = Some(input.to_vec());
                }
            }
        }
        if a > self.max || self.worst_input.is_none() {
            self.max = a;
            self.worst_input = Some(input.to_vec());
            self.grid_step_at_worst = g.unwrap_or_else(&step);
        }
    }

    pub(super) fn failures(&self, what: &str, failures: &mut Vec<String>) {
        if self.violations > 0 {
            failures.push(format!(
                "{what}: {} of {} angle errors over their bound; worst {:.3e} at {:?}",
                self.violations, self.compared, self.worst_violation, self.worst_violation_input
            ));
        }
    }
}

/// Counts and worst cases over a set of inputs.
#[derive(Clone, Debug, Default, Serialize)]
pub struct VectorStats {
    /// Inputs tried.
    pub inputs: usize,
    /// Attempts that gave no direction (a rejection sampler's rejected trials).
    pub rejected: usize,
    /// Outputs with a coordinate that is not finite.
    pub non_finite: usize,
    /// The largest `|norm - 1|` of an output.
    pub max_norm_dev: f64,
    /// The input (uniforms, or the direction for an inverse) where `max_norm_dev` occurred.
    pub worst_norm_input: Option<Vec<f64>>,
    /// Angle to the f64 reference (f32 rows that have one).
    pub angle: Option<AngleStats>,
    /// f32 inputs whose f64 reference made the other accept/reject decision (not compared).
    pub unpaired: usize,
}

impl VectorStats {
    /// Records one output; `true` when it is finite.
    pub(super) fn output(&mut self, input: &[f64], w: Vec3<f64>) -> bool {
        self.inputs += 1;
        if !w.iter().all(|c| c.is_finite()) {
            self.non_finite += 1;
            return false;
        }
        let dev = (norm(w) - 1.0).abs();
        if dev > self.max_norm_dev || self.worst_norm_input.is_none() {
            self.max_norm_dev = self.max_norm_dev.max(dev);
            self.worst_norm_input = Some(input.to_vec());
        }
        true
    }

    /// Compares an f32 output with its f64 reference.
    pub(super) fn compare(
        &mut self,
        input: &[f64],
        w: Vec3<f64>,
        reference: Vec3<f64>,
        tol: &Tolerances,
        step: impl Fn() -> f64,
    ) {
        let a = angle_between(normalize(w), normalize(reference));
        self.angle
            .get_or_insert_with(AngleStats::default)
            .record(input, a, U32, tol, step);
    }

    pub(super) fn failures<F: SweepFloat>(
        &self,
        tol: &Tolerances,
        what: &str,
        failures: &mut Vec<String>,
    ) {
        if self.non_finite > 0 {
            failures.push(format!(
                "{what}: {} non-finite outputs of {}",
                self.non_finite, self.inputs
            ));
        }
        if self.max_norm_dev > F::tol_norm(tol) {
            failures.push(format!(
                "{what}: |norm - 1| = {:.3e} > {:.3e} at {:?}",
                self.max_norm_dev,
                F::tol_norm(tol),
                self.worst_norm_input
            ));
        }
        if let Some(a) = &self.angle {
            a.failures(&format!("{what}, against the f64 reference"), failures);
        }
    }
}
