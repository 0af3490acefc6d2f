//! Typed figures a kind hands the claims beside its rows, so that a claim's rule reads the
//! numbers from the struct that measured them rather than parsing metric keys back out of a
//! row. A kind returns them in [`super::UnitOutput::figures`], keyed by the id of the row
//! they stand behind; the runner collects them over the run with the unit that made each
//! (the row's Holm family), and [`super::claims::decide`] looks them up for the rows of a
//! claim's evidence, so a row left out (by `--only`, or skipped) brings no figures either.

use crate::envmap::efficiency::EfficiencyEvidence;
use std::collections::HashMap;

/// The figures of one row.
#[derive(Clone, Debug, PartialEq)]
pub enum Figures {
    /// An envmap `efficiency` row (claim C7).
    EnvmapEfficiency(EfficiencyEvidence),
}

/// A run's typed figures, by row id.
#[derive(Clone, Debug, Default)]
pub struct TypedEvidence {
    by_row: HashMap<String, (String, Figures)>,
}

impl TypedEvidence {
    /// The figures of row `row`, made by unit `unit`.
    pub fn insert(&mut self, row: String, unit: &str, figures: Figures) {
        self.by_row.insert(row, (unit.to_string(), figures));
    }

    /// The envmap efficiency figures of row `row`, with the unit that made them.
    pub fn envmap_efficiency(&self, row: &str) -> Option<(&str, &EfficiencyEvidence)> {
        match self.by_row.get(row) {
            Some((unit, Figures::EnvmapEfficiency(e))) => Some((unit.as_str(), e)),
            None => None,
        }
    }
}
