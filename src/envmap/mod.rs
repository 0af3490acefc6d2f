//! Environment maps: images of the sphere of directions, and importance sampling of them in
//! each parametrization (CLAIMS.md, C7: "importance sampling is easiest in the equal-area map").
//!
//! The layer, in the order data flows:
//! - [`EnvMap`]: W x H texels (luminance or RGB, f32 as loaded or f64 as computed) in a stated
//!   [`Parametrization`]; [`io`] loads Radiance .hdr and OpenEXR and writes tone-mapped PNGs;
//! - [`Scene`]: procedural scenes whose total power and irradiance are known in closed form;
//! - [`mod@resample`]: area-weighted conversion of a lat-long map into the equal-area
//!   parametrizations (exact overlap for the cylindrical map, conservative splatting for the
//!   octahedral one);
//! - [`PiecewiseConstant2D`]: the texel distribution (f64 prefix sums, binary search or alias
//!   table);
//! - [`EnvSampler`]: importance samplers that return the pdf with each sample;
//! - [`checks`] and [`efficiency`]: what the `envmap` check kind measures, returned as data;
//!   [`figures`]: the large-map build and the efficiency study behind the report's figures;
//! - [`zone`] and `octahedral_cells`: exact overlaps of zone sectors (phi x z ranges) with
//!   texels, for known integrals and exact chi-square cell probabilities; [`quadrature`]: the
//!   midpoint rules where no closed form exists (`texel_discs`: each texel's bounding disc,
//!   which the sun disk is tested against), and `quadrature_variance` the variance of one
//!   sample by them; [`catalog`]: names for lists and suites.
//!
//! Texel (i, j) of a W x H map covers `u in [i/W, (i+1)/W)`, `v in [j/H, (j+1)/H)` of its
//! parametrization (`crate::maps`): lat-long has v = 0 at the north pole z = 1, the
//! equal-area cylindrical map has v = 0 at z = -1, the octahedral map has the north pole at
//! the centre of the square.

pub mod alias;
pub mod catalog;
pub mod checks;
pub mod distribution;
pub mod efficiency;
pub(crate) mod error_curves;
pub mod figures;
pub mod io;
pub mod map;
pub(crate) mod octahedral_cells;
pub mod parametrization;
pub mod quadrature;
pub(crate) mod quadrature_variance;
pub mod resample;
pub mod samplers;
pub mod scenes;
pub(crate) mod texel_discs;
pub mod zone;

pub use alias::AliasTable;
pub use distribution::{PiecewiseConstant2D, SamplingMethod};
pub use map::{EnvMap, Texels};
pub use parametrization::Parametrization;
pub use resample::{convert, resample, ResampleReport};
pub use samplers::{build_sampler, EnvSampler, EnvSamplerInfo, EnvSamplerKind};
pub use scenes::{Integral, LitTexelAt, Scene};
