//! hatbox: puts sphere-direction samplers side by side and tells, with statistics and
//! timings, whether each does what it claims.
//!
//! Layers, in the order data flows: [`maps`] and [`samplers`] make directions; [`targets`] say
//! what they should be; [`stats`] turns directions into test statistics; [`checks`] run a kind
//! of check and return typed results; [`api`] is the checking interface for a renderer's own
//! tests. With the default `cli` feature: [`envmap`] (environment maps, their files and
//! importance sampling), [`suite`] (suite files, planning, the runner, the claims), [`report`]
//! (results.json, junit.xml, index.html and plots) and [`progress`] (the only layer that
//! prints, to stderr). Data flows one way: suite -> plan -> checks -> results -> report.
//!
//! `default-features = false` builds the layers up to `api` only: no clap, plotters, image,
//! indicatif or toml (README, *Using it from another program or language*).

pub mod api;
pub mod checks;
#[cfg(feature = "cli")]
pub mod envmap;
pub mod error;
pub mod fastmath;
pub mod figures;
pub mod geometry;
pub mod maps;
pub mod real;
pub mod results;
pub mod rng;
pub mod sample_files;
pub mod samplers;
pub mod stats;
pub mod targets;

pub use error::HatboxError;
#[cfg(feature = "cli")]
pub mod progress;
#[cfg(feature = "cli")]
pub mod report;
#[cfg(feature = "cli")]
#[warn(missing_docs)]
pub mod scene;
#[cfg(feature = "cli")]
pub mod suite;
