//! Typed figures a kind hands the claims beside its rows, so that a claim's rule reads the
//! numbers from the struct that measured them rather than parsing metric keys back out of a
//! row. A kind returns them in [`super::UnitOutput::figures`], keyed by the id of the row
//! they stand behind; the runner collects them over the run with the unit that made each
//! row (the row's Holm family), and `claims::decide` looks them up for the rows of a
//! claim's evidence, so a row left out (by `--only`, or skipped) brings no figures either.
//!
//! The figures are the checks' own result types ([`crate::checks`], [`crate::envmap`]);
//! the kinds serialize the same structs into the rows' metrics for results.json and the
//! report, and nothing reads them back.

use crate::checks::distortion::Distortion;
use crate::checks::timing::{Acceptance, TimingData};
use crate::envmap::efficiency::EfficiencyEvidence;
use crate::real::Precision;
use std::collections::HashMap;

/// The figures of one row.
#[derive(Clone, Debug)]
pub enum Figures {
    /// A jacobian area-element row (claim C1): the largest `|J / 4 pi - 1|` of an equal-area
    /// map over the grid, and the bound it was held to.
    AreaElement {
        /// `max |J(u, v) / 4 pi - 1|` over the resolved grid.
        max_rel_dev_4pi: f64,
        /// The bound the row was held to.
        bound: f64,
        /// The grid, `NxN`.
        grid: String,
    },
    /// A jacobian texel row (claim C2): max over min texel solid angle on a W x H grid.
    TexelRatio {
        /// The grid, `WxH`.
        grid: String,
        /// Max over min texel solid angle.
        ratio: f64,
    },
    /// A jacobian distortion row (claim C2's caveat): texel shapes on the map's default grid.
    Distortion(Distortion),
    /// A timing row (claim C5): one sampler timed in one precision and form.
    Timing(TimingData),
    /// A timing `acceptance` row (claim C5): a rejection sampler's measured acceptance.
    Acceptance(Acceptance),
    /// A uniformity `vectors` row of a known defect (claim C4): its exact total variation
    /// distance from the uniform law.
    TotalVariation(f64),
    /// An envmap `efficiency` row (claim C7).
    EnvmapEfficiency(EfficiencyEvidence),
}

/// A run's typed figures, by row id, and the unit (and its float type) that made every row.
#[derive(Clone, Debug, Default)]
pub struct TypedEvidence {
    unit_of_row: HashMap<String, String>,
    precision_of_row: HashMap<String, Precision>,
    figures: HashMap<String, Figures>,
}

impl TypedEvidence {
    /// Records that unit `unit`, run in `precision`, made row `row` (its Holm family).
    pub fn record_row(&mut self, row: &str, unit: &str, precision: Precision) {
        self.unit_of_row.insert(row.to_string(), unit.to_string());
        self.precision_of_row.insert(row.to_string(), precision);
    }

    /// The figures of row `row`, made by unit `unit`.
    pub fn insert(&mut self, row: String, unit: &str, figures: Figures) {
        self.unit_of_row.insert(row.clone(), unit.to_string());
        self.figures.insert(row, figures);
    }

    /// The unit that made row `row`, when the run recorded it.
    pub fn unit(&self, row: &str) -> Option<&str> {
        self.unit_of_row.get(row).map(String::as_str)
    }

    /// The float type of the unit that made row `row`, when the run recorded it.
    pub fn precision(&self, row: &str) -> Option<Precision> {
        self.precision_of_row.get(row).copied()
    }

    /// The typed figures of row `row`, if its kind handed any.
    pub fn figures(&self, row: &str) -> Option<&Figures> {
        self.figures.get(row)
    }

    /// The envmap efficiency figures of row `row`, with the unit that made them.
    pub fn envmap_efficiency(&self, row: &str) -> Option<(&str, &EfficiencyEvidence)> {
        match self.figures(row) {
            Some(Figures::EnvmapEfficiency(e)) => Some((self.unit(row)?, e)),
            _ => None,
        }
    }

    /// The timing figures of row `row`.
    pub fn timing(&self, row: &str) -> Option<&TimingData> {
        match self.figures(row) {
            Some(Figures::Timing(t)) => Some(t),
            _ => None,
        }
    }

    /// The acceptance figures of row `row`.
    pub fn acceptance(&self, row: &str) -> Option<&Acceptance> {
        match self.figures(row) {
            Some(Figures::Acceptance(a)) => Some(a),
            _ => None,
        }
    }
}
