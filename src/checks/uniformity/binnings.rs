//! Which partitions a family bins, in which space (the target's own frame, or after the
//! probability integral transform), with which exact cell probabilities: the rules of the
//! module doc of [`super`], one partition at a time.

use super::{Binning, FamilySpec, Space};
use crate::error::HatboxError;
use crate::stats::partitions::parse_partition_for;
use crate::targets::Target;

/// What decides the spaces a target's partitions are binned in.
#[derive(Clone, Copy)]
pub(super) struct TargetKind {
    pub sphere: bool,
    pub has_pit: bool,
    /// Its cells in its own frame come from cubature of its pdf.
    pub lobe: bool,
}

impl TargetKind {
    pub fn of(target: &Target) -> TargetKind {
        let has_pit = target.has_pit();
        TargetKind {
            sphere: matches!(target, Target::UniformSphere),
            has_pit,
            lobe: target.lobe().is_some() || !has_pit,
        }
    }

    /// The spaces partition `p` is binned in, and whether it has cells in the target's own
    /// frame.
    pub fn spaces(self, p: &str, target: &Target) -> Result<(Vec<Space>, bool), HatboxError> {
        let rotated = p.contains("@rot");
        let fitted = p.starts_with("fitted:");
        // A lobe has cell probabilities in its own frame on lat-long and fitted cells
        // (cubature of its pdf on versine bands); cube and HEALPix cells it meets after
        // the probability integral transform. Fitted cells are the lobe's own, not the
        // transformed sample's.
        let local_cells = !self.lobe || fitted || p.starts_with("lat-long:");
        let mut spaces = Vec::new();
        if (self.sphere || !rotated) && local_cells {
            spaces.push(Space::Local);
        }
        if !self.sphere && !fitted && self.has_pit {
            spaces.push(Space::Pit);
        }
        if spaces.is_empty() {
            return Err(HatboxError::Invalid(format!(
                "partition '{p}' has no cell probabilities for target '{}': it is a density \
                 given by its pdf, tested on fitted and lat-long cells in its own frame",
                target.name()
            )));
        }
        Ok((spaces, local_cells))
    }
}

impl Binning {
    /// Partition `p` in `space`, with its cell probabilities under `target_z` (the uniform
    /// sphere after the probability integral transform). When they cannot be had, the binning
    /// is kept without them, or with `refuse` the family is refused.
    pub(super) fn new(
        p: &str,
        space: Space,
        spec: &FamilySpec,
        target_z: &Target,
        refuse: bool,
    ) -> Result<Binning, HatboxError> {
        let partition = parse_partition_for(p, spec.rotation_seed, target_z)?;
        let t = if space == Space::Pit {
            Target::UniformSphere
        } else {
            target_z.clone()
        };
        let (probs, max_abs_error, cubature) = match partition.cell_probabilities(&t) {
            Ok(cp) => {
                let cp = cp.clamp_round_off();
                let cubature = cp.method == crate::stats::density_cells::METHOD;
                (Ok(cp.p), cp.max_abs_error, cubature)
            }
            Err(e) if refuse => return Err(e),
            Err(e) => (Err(e.to_string()), 0.0, false),
        };
        let name = match space {
            Space::Local => partition.name(),
            Space::Pit => format!("pit:{}", partition.name()),
        };
        Ok(Binning {
            name,
            space,
            partition,
            probs,
            max_abs_error,
            cubature,
        })
    }
}
