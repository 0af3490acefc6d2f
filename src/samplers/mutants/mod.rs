//! The known-defect samplers of CLAIMS.md, named `mutant:<name>`: each models a real bug,
//! claims what the correct sampler would claim, and states the density it really has, so that
//! a gate can be shown to catch it (and the precision sweep to measure it).

mod cone_naive_f32;
mod cone_theta_uniform;
mod cube_no_rejection;
mod f32_computed;
mod ggx_alpha_squared;
mod ggx_visible_no_g1;
mod hemisphere_only;
mod hg_flipped_g;
mod non_unit;
mod overlapping_uniforms;
mod phi_short;
mod phong_off_by_one;
mod pole_bias;
mod shared_uniform;
mod vmf_naive_f32;

pub(crate) use cone_naive_f32::ConeNaiveF32;
pub(crate) use cone_theta_uniform::ConeThetaUniform;
pub(crate) use cube_no_rejection::CubeNoRejection;
pub(crate) use ggx_alpha_squared::GgxAlphaSquared;
pub(crate) use ggx_visible_no_g1::GgxVisibleNoG1;
pub(crate) use hemisphere_only::HemisphereOnly;
pub(crate) use hg_flipped_g::HgFlippedG;
pub(crate) use non_unit::NonUnit;
pub use overlapping_uniforms::OverlappingUniforms;
pub(crate) use phi_short::PhiShort;
pub(crate) use phong_off_by_one::PhongOffByOne;
pub(crate) use pole_bias::PoleBias;
pub(crate) use shared_uniform::SharedUniform;
pub(crate) use vmf_naive_f32::VmfNaiveF32;
