//! Partitions of the sphere that no sampler is built from, each with exact cell
//! probabilities: cube-map texels, HEALPix, latitude-longitude cells with equal steps in
//! theta, and any of them under a fixed random rotation.
//!
//! Every `cell()` works on the 3-D direction in f64 (any finite nonzero vector; it need not be
//! unit), never through any sampler's map, so binning cannot be circular.
//!
//! # Which targets have exact probabilities
//!
//! | partition | uniform | hemisphere, cosine, cap (axis +z) |
//! |---|---|---|
//! | `cube:M` | closed form | hemisphere and cosine closed form; cap: closed form for cells the cap boundary misses, Gauss-Kronrod on smooth pieces for the cells it cuts |
//! | `healpix:NSIDE` | closed form (equal area) | Gauss-Legendre, exact for the polynomial integrand |
//! | `lat-long:NPHIxNTHETA` | closed form | closed form |
//! | `...@rot:K` | as the inner partition | error |
//!
//! The axis-symmetric targets must have the axis +z: callers rotate data into the target's
//! frame before binning. Any other axis is an error naming the target.

mod cube_face;
mod cube_face_cap;
mod fitted_rings;
mod healpix;
mod lat_long_cells;
mod rotated;
mod sorted_edges;

pub use cube_face::CubeFacePartition;
pub use fitted_rings::versine_about_z;
pub use fitted_rings::FittedRings;
pub(crate) use healpix::Healpix;
pub use lat_long_cells::LatLongCells;
pub(crate) use rotated::Rotated;

use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::stats::{CellProbabilities, Partition};
use crate::targets::{Target, Z_AXIS};
use std::f64::consts::{FRAC_1_PI, PI};

/// The most cells a partition may have (2^26, 512 MiB of f64 probabilities).
pub const MAX_CELLS: usize = 1 << 26;

/// The spec forms [`parse_partition`] accepts.
pub(crate) const PARTITION_FORMS: [&str; 3] = ["cube:M", "healpix:NSIDE", "lat-long:NPHIxNTHETA"];

/// The spec form of cells fitted to a lobe target, which [`parse_partition_for`] accepts.
pub(crate) const FITTED_FORM: &str = "fitted:RINGSxSECTORS";

/// [`parse_partition`], and also `fitted:RINGSxSECTORS` for a lobe target (cells fitted to
/// that lobe about +z, [`FittedRings`]).
pub fn parse_partition_for(
    spec: &str,
    rotation_seed: u64,
    target: &Target,
) -> Result<Box<dyn Partition>, HatboxError> {
    let Some(arg) = spec.strip_prefix("fitted:") else {
        return parse_partition(spec, rotation_seed);
    };
    let bad = || {
        HatboxError::Invalid(format!(
            "partition '{spec}': expected {FITTED_FORM} with two positive integers, as in fitted:64x16"
        ))
    };
    let (r, s) = arg.split_once('x').ok_or_else(bad)?;
    let r = r.parse::<usize>().ok().filter(|&n| n > 0).ok_or_else(bad)?;
    let s = s.parse::<usize>().ok().filter(|&n| n > 0).ok_or_else(bad)?;
    match target.about_z() {
        Target::Lobe { lobe, .. } => Ok(Box::new(FittedRings::new(lobe, r, s)?)),
        Target::Density { .. } => match target {
            // The caller's own frame (target about +z already): the cells and the
            // probabilities must share one closure.
            Target::Density { axis, density } if *axis == Z_AXIS => {
                Ok(Box::new(FittedRings::for_density(density.clone(), r, s)?))
            }
            _ => Err(HatboxError::Invalid(format!(
                "partition '{spec}': fitted cells for a density are built about +z; pass the target in its own frame (Target::about_z)"
            ))),
        },
        other => Err(HatboxError::Invalid(format!(
            "partition '{spec}': fitted cells are built from a lobe target (vmf, hg, ggx, phong) or a density given by its pdf; \
             target '{}' has exact cell probabilities on cube, healpix and lat-long cells",
            other.name()
        ))),
    }
}

impl<P: Partition + ?Sized> Partition for Box<P> {
    fn name(&self) -> String {
        (**self).name()
    }
    fn len(&self) -> usize {
        (**self).len()
    }
    #[inline]
    fn cell(&self, omega: Vec3<f64>) -> usize {
        (**self).cell(omega)
    }
    fn count_into(&self, dirs: &[Vec3<f64>], counts: &mut [u32]) {
        (**self).count_into(dirs, counts)
    }
    fn count_into_keeping_cells(&self, dirs: &[Vec3<f64>], counts: &mut [u32], cells: &mut [u32]) {
        (**self).count_into_keeping_cells(dirs, counts, cells)
    }
    fn cell_probabilities(&self, target: &Target) -> Result<CellProbabilities, HatboxError> {
        (**self).cell_probabilities(target)
    }
}

/// A density on the sphere that depends on z alone: `c0 + c1 z` on `z >= 1 - vcut`, zero
/// below. `vcut` is the support's versine `1 - cos theta_max` and `vcut_complement` is
/// `1 + cos theta_max`, each computed without cancellation, so that tiny caps and caps close
/// to the whole sphere both keep their precision.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct AxialDensity {
    pub(crate) c0: f64,
    pub(crate) c1: f64,
    pub(crate) vcut: f64,
    pub(crate) vcut_complement: f64,
    pub kind: AxialKind,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum AxialKind {
    Uniform,
    Hemisphere,
    Cosine,
    Cap { theta_max: f64 },
}

impl AxialDensity {
    /// The target as a density in z, or an error when its axis is not +z.
    pub fn of(target: &Target, partition: &str) -> Result<AxialDensity, HatboxError> {
        let axis = target.axis();
        if axis != Z_AXIS {
            return Err(HatboxError::Invalid(format!(
                "partition {partition}: exact cell probabilities for target '{}' need its axis \
                 to be +z, got {axis:?} (rotate the directions into the target's frame first)",
                target.name()
            )));
        }
        Ok(match *target {
            Target::UniformSphere => AxialDensity {
                c0: 0.25 * FRAC_1_PI,
                c1: 0.0,
                vcut: 2.0,
                vcut_complement: 0.0,
                kind: AxialKind::Uniform,
            },
            Target::UniformHemisphere { .. } => AxialDensity {
                c0: 0.5 * FRAC_1_PI,
                c1: 0.0,
                vcut: 1.0,
                vcut_complement: 1.0,
                kind: AxialKind::Hemisphere,
            },
            Target::CosineHemisphere { .. } => AxialDensity {
                c0: 0.0,
                c1: FRAC_1_PI,
                vcut: 1.0,
                vcut_complement: 1.0,
                kind: AxialKind::Cosine,
            },
            Target::Cap { theta_max, .. } => {
                if !(theta_max > 0.0 && theta_max <= PI) {
                    return Err(HatboxError::Invalid(format!(
                        "partition {partition}: cap angle {theta_max} is outside (0, pi]"
                    )));
                }
                let vcut = target.support_versine();
                let c = (0.5 * theta_max).cos();
                AxialDensity {
                    c0: 1.0 / (2.0 * PI * vcut),
                    c1: 0.0,
                    vcut,
                    vcut_complement: 2.0 * c * c,
                    kind: AxialKind::Cap { theta_max },
                }
            }
            Target::Density { .. } => {
                return Err(no_exact_probabilities(
                    partition,
                    target,
                    "a density given by its pdf is tested in its own frame on lat-long and \
                     fitted cells, whose probabilities come from cubature",
                ))
            }
            Target::Lobe { .. } => {
                return Err(no_exact_probabilities(
                    partition,
                    target,
                    "a lobe's density is not linear in z; its cells are tested after the \
                     probability integral transform (pit:...), and in its own frame on lat-long \
                     and fitted cells, whose probabilities come from cubature",
                ))
            }
        })
    }
}

/// The error for a target a partition has no exact probabilities for.
pub(crate) fn no_exact_probabilities(partition: &str, target: &Target, why: &str) -> HatboxError {
    HatboxError::Invalid(format!(
        "partition {partition} has no exact cell probabilities for target '{}': {why}",
        target.name()
    ))
}

/// Checks a partition's cell count against [`MAX_CELLS`].
pub(crate) fn check_size(what: &str, cells: Option<usize>) -> Result<usize, HatboxError> {
    match cells {
        Some(n) if n > 0 && n <= MAX_CELLS => Ok(n),
        _ => Err(HatboxError::Invalid(format!(
            "partition {what}: the cell count must be between 1 and {MAX_CELLS}"
        ))),
    }
}

/// Builds a partition from its spec: `cube:M`, `healpix:NSIDE` or `lat-long:NPHIxNTHETA`,
/// optionally followed by `@rot:K` for the K-th fixed random rotation derived from
/// `rotation_seed` (see `Rotated::new`).
pub fn parse_partition(spec: &str, rotation_seed: u64) -> Result<Box<dyn Partition>, HatboxError> {
    let (base, rot) = match spec.split_once('@') {
        Some((b, r)) => (b, Some(r)),
        None => (spec, None),
    };
    let (kind, arg) = base.split_once(':').unwrap_or((base, ""));
    let bad_number = |what: &str, form: &str| {
        HatboxError::Invalid(format!(
            "partition '{spec}': {what} must be a positive integer, as in {form}"
        ))
    };
    let positive = |s: &str| s.parse::<usize>().ok().filter(|&n| n > 0);
    let inner: Box<dyn Partition> = match kind {
        "cube" => {
            let m = positive(arg).ok_or_else(|| bad_number("M", "cube:64"))?;
            Box::new(CubeFacePartition::new(m)?)
        }
        "healpix" => {
            let n = positive(arg).ok_or_else(|| bad_number("NSIDE", "healpix:32"))?;
            Box::new(Healpix::new(n)?)
        }
        "lat-long" => {
            let (a, b) = arg
                .split_once('x')
                .ok_or_else(|| bad_number("NPHIxNTHETA", "lat-long:64x32"))?;
            let nphi = positive(a).ok_or_else(|| bad_number("NPHI", "lat-long:64x32"))?;
            let ntheta = positive(b).ok_or_else(|| bad_number("NTHETA", "lat-long:64x32"))?;
            Box::new(LatLongCells::new(nphi, ntheta)?)
        }
        _ => {
            let kinds = ["cube", "healpix", "lat-long"];
            let nearest = crate::error::nearest_name(kind, &kinds)
                .and_then(|k| PARTITION_FORMS.iter().find(|f| f.starts_with(k)))
                .map(|f| f.to_string());
            return Err(HatboxError::UnknownName {
                kind: "partition",
                name: spec.to_string(),
                nearest,
                valid: PARTITION_FORMS
                    .iter()
                    .map(|f| format!("{f}[@rot:K]"))
                    .collect(),
            });
        }
    };
    match rot {
        None => Ok(inner),
        Some(r) => {
            let k = r
                .strip_prefix("rot:")
                .and_then(|k| k.parse::<u64>().ok())
                .ok_or_else(|| {
                    HatboxError::Invalid(format!(
                        "partition '{spec}': the rotation suffix must be @rot:K with K a \
                         non-negative integer, as in cube:64@rot:1"
                    ))
                })?;
            Ok(Box::new(Rotated::new(inner, rotation_seed, k)))
        }
    }
}

#[cfg(test)]
mod tests;
