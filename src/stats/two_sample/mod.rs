//! Two-sample tests: do samples A and B, of possibly different sizes, come from the same law
//! of directions? No target, no pdf: the null is "same law, whatever it is".
//!
//! - [`homogeneity`]: Pearson's chi-square test of homogeneity on a partition of the sphere
//!   that no sampler is built from, or on one fitted to the pooled sample without labels
//!   ([`pooled_rings`]; the modules say why that keeps the level);
//! - [`harmonics`]: binning-free, Hotelling's `T^2` on the mean spherical harmonics of degrees
//!   1 to 4 whitened by the pooled covariance;
//! - [`marginals`]: two-sample Kolmogorov-Smirnov and Anderson-Darling (Scholz-Stephens) on a
//!   real marginal;
//! - [`equivalence`]: upper confidence bounds on the total variation and on the largest cell
//!   density ratio between the two laws on a partition, and the smallest epsilon the sample
//!   sizes can certify.
//!
//! The family and its Holm correction are assembled by [`crate::checks::compare`].

pub mod equivalence;
pub mod harmonics;
pub mod homogeneity;
pub mod marginals;
pub mod pooled_rings;

pub use equivalence::Equivalence;
pub use harmonics::{hotelling_harmonics, HarmonicMoments};
pub use homogeneity::chi_square_homogeneity;
pub use marginals::{ad_two_sample, ks_two_sample};
