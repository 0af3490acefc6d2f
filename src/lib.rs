//! hatbox: puts sphere-direction samplers side by side and tells, with statistics and
//! timings, whether each does what it claims.
//!
//! # Layers
//!
//! In the order data flows:
//!
//! - [`maps`]: square-to-sphere maps, each with its inverse, area element and texel solid
//!   angle.
//! - [`samplers`]: direction samplers in f32 and f64, each stating the density it really has,
//!   and the known-defect samplers (`mutant:*`) that the checks must catch.
//! - [`targets`]: the distributions a sampler claims (uniform sphere, hemispheres, caps, lobes,
//!   any density), with their pdfs and probability integral transforms.
//! - [`stats`]: partitions with exact cell probabilities, goodness-of-fit, serial and
//!   two-sample tests and their null distributions, and the Holm correction.
//! - [`checks`]: one function a kind of check (uniformity, Jacobian, precision, timing,
//!   reported pdf, compare ...), each returning typed results.
//! - [`results`]: the rows checks return, as `results.json` stores them.
//! - [`gate`]: Holm across a run's p-values, each row's outcome and `passed`, and the
//!   verdict.
//! - [`api`]: the checking interface for a renderer's own tests.
//!
//! With the default `cli` feature also:
//!
//! - [`envmap`]: environment maps, their files, and importance sampling of them.
//! - [`suite`]: suite files, planning, the runner and the claims.
//! - [`report`]: `results.json`, `junit.xml`, `index.html` and plots.
//! - [`progress`]: progress on stderr, the only place library code prints; it shows the
//!   events of the runner's [`suite::progress_sink::ProgressSink`].
//!
//! The command-line tool (`src/cli`) is the binary's, not the library's: it runs a plan and
//! hands what came out to the report, which only formats the results it is given.
//! Data flows one way: suite -> plan -> checks -> results -> report.
//!
//! Below the layers: [`geometry`] (vectors and frames), [`real`] (the f32/f64 abstraction),
//! [`rng`] (the generator, uniforms and stream seeding), [`fastmath`] (sincos with a proven
//! bound), [`sample_files`] (reading directions other programs wrote), [`figures`] (the data
//! of a plot, drawn by the report), `atomic_file` (files written whole or not at all, with
//! the `cli` feature) and [`error`].
//!
//! `default-features = false` builds the layers up to `api` only: no clap, plotters, image,
//! indicatif or toml (README, *Using it from another program or language*).

#![warn(missing_docs)]

pub mod api;
#[cfg(feature = "cli")]
pub mod atomic_file;
pub mod checks;
#[cfg(feature = "cli")]
pub mod envmap;
pub mod error;
pub mod fastmath;
pub mod figures;
pub mod gate;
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
pub mod scene;
#[cfg(feature = "cli")]
pub mod suite;
