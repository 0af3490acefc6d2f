//! The `density` check kind: a sampler of a density (a lobe such as `vmf` or `ggx`, or any
//! target given by its pdf) through the uniformity family, with cells fitted to the target by
//! default ([`crate::suite::TestSpec::defaults`]). Rows are those of the `uniformity` kind; the
//! `vectors` row also carries the pdf's integral over the sphere, by cubature.
//!
//! A sampler that claims one of the four fixed targets is refused at planning: a `uniformity`
//! check tests it, with exact closed-form cell probabilities.

use super::UniformityKind;
use crate::error::HatboxError;
use crate::samplers::Sampler;
use crate::suite::plan::PlannedUnit;
use crate::suite::run::{CheckKind, RunContext, UnitOutput};
use crate::targets::Target;

/// The density kind.
pub struct DensityKind;

/// The target `sampler` claims, when it is a density (a lobe, or a pdf); an error naming the
/// sampler and its target otherwise.
pub fn density_target_of(name: &str, sampler: &dyn Sampler) -> Result<Target, HatboxError> {
    let t = sampler.info().claims.clone();
    match t {
        Target::Lobe { .. } | Target::Density { .. } => Ok(t),
        _ => Err(HatboxError::Invalid(format!(
            "sampler '{name}' claims '{}', which is not a density target (vmf, hg, ggx, phong or a pdf): test it in a uniformity check",
            t.name()
        ))),
    }
}

impl CheckKind for DensityKind {
    fn kind(&self) -> &'static str {
        "density"
    }

    fn run(&self, unit: &PlannedUnit, ctx: &RunContext) -> Result<UnitOutput, HatboxError> {
        let name = unit
            .subject
            .sampler()
            .ok_or_else(|| HatboxError::Invalid(format!("unit {}: no sampler", unit.id)))?;
        let sampler = crate::samplers::build(name, &unit.params)?;
        density_target_of(name, sampler.as_ref())?;
        UniformityKind.run(unit, ctx)
    }
}
