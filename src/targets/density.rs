//! A density given by its pdf alone: the target of a sampler whose distribution has no family
//! in hatbox, passed from Rust as a closure.
//!
//! The pdf is with respect to solid angle, at a unit direction in world coordinates. hatbox
//! computes everything else from it: the integral over the sphere (which must be 1), the
//! mass of each cell by cubature, and cells fitted to it (rings of about equal mass about the
//! axis the caller names as its mode). Such a target has no probability integral transform,
//! so the family tests it on binned cells only: fitted cells and lat-long rows in its own
//! frame, with the chi-square and scan tests.

use crate::geometry::{frame_from_axis, from_frame, Vec3};
use std::sync::Arc;

/// The pdf a [`Density`] evaluates: world direction in, density out.
pub(crate) type PdfFn = dyn Fn(Vec3<f64>) -> f64 + Send + Sync;

/// The azimuths (radians, in [0, 2 pi)) at which a pdf has a kink or jump on the circle of a
/// given versine, in the frame about the target's axis.
pub(crate) type AzimuthBreaksFn = dyn Fn(f64) -> Vec<f64> + Send + Sync;

/// A density on the sphere given by its pdf.
#[derive(Clone)]
pub struct Density {
    name: String,
    pdf: Arc<PdfFn>,
    support_versine: f64,
    versine_breaks: Vec<f64>,
    azimuth_breaks: Option<Arc<AzimuthBreaksFn>>,
}

impl Density {
    /// A density named `name` (for reports) with the pdf `pdf` (world coordinates, with
    /// respect to solid angle), supported on the whole sphere.
    pub fn new(
        name: impl Into<String>,
        pdf: impl Fn(Vec3<f64>) -> f64 + Send + Sync + 'static,
    ) -> Density {
        Density {
            name: name.into(),
            pdf: Arc::new(pdf),
            support_versine: 2.0,
            versine_breaks: Vec::new(),
            azimuth_breaks: None,
        }
    }

    /// Declares the versines `1 - cos theta` (about the target's axis) where the pdf, or its
    /// integral around the circle, has a kink or a jump. The cubature's error estimate
    /// assumes a smooth integrand between breakpoints: a kink it is not told of can make it
    /// report 1e-13 where the error is 1e-8.
    pub(crate) fn versine_breaks(mut self, breaks: Vec<f64>) -> Density {
        self.versine_breaks = breaks.into_iter().filter(|h| h.is_finite()).collect();
        self
    }

    /// Declares, for each versine, the azimuths where the pdf has a kink or a jump (a
    /// `max(0, wi . h)` factor, say), as [`Density::versine_breaks`] does for the polar angle.
    pub(crate) fn azimuth_breaks(
        mut self,
        breaks: impl Fn(f64) -> Vec<f64> + Send + Sync + 'static,
    ) -> Density {
        self.azimuth_breaks = Some(Arc::new(breaks));
        self
    }

    /// The declared versine breakpoints.
    pub(crate) fn versine_breakpoints(&self) -> &[f64] {
        &self.versine_breaks
    }

    /// The declared azimuth breakpoints on the circle of versine `h` (none by default).
    pub(crate) fn azimuth_breakpoints(&self, h: f64) -> Vec<f64> {
        self.azimuth_breaks.as_ref().map_or_else(Vec::new, |f| f(h))
    }

    /// Declares the support to be the cap `1 - cos theta <= h` about the target's axis (1 for a
    /// hemisphere): a jump of the pdf the cubature then cuts at, and the region outside which
    /// a direction fails the vector checks. Values are clamped into (0, 2].
    pub fn support_versine(mut self, h: f64) -> Density {
        self.support_versine = if h.is_finite() && h > 0.0 {
            h.min(2.0)
        } else {
            2.0
        };
        self
    }

    /// The name it was given, as reports show it.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// `1 - cos theta_max` of the support about the target's axis.
    pub fn support(&self) -> f64 {
        self.support_versine
    }

    /// The pdf at a unit direction (world coordinates for a target's own density; local
    /// coordinates for the density `Density::in_frame_of` returns).
    pub fn pdf(&self, omega: Vec3<f64>) -> f64 {
        (self.pdf)(omega)
    }

    /// The same density seen in the frame whose z axis is `axis`: its pdf takes local
    /// coordinates.
    pub(crate) fn in_frame_of(&self, axis: Vec3<f64>) -> Density {
        if axis == super::Z_AXIS {
            return self.clone();
        }
        let frame = frame_from_axis(axis);
        let inner = self.pdf.clone();
        Density {
            name: self.name.clone(),
            pdf: Arc::new(move |local| inner(from_frame(&frame, local))),
            support_versine: self.support_versine,
            // Breakpoints are stated in the frame about the axis already.
            versine_breaks: self.versine_breaks.clone(),
            azimuth_breaks: self.azimuth_breaks.clone(),
        }
    }
}

impl std::fmt::Debug for Density {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Density")
            .field("name", &self.name)
            .field("support_versine", &self.support_versine)
            .finish_non_exhaustive()
    }
}

/// Two densities are equal when they are the same closure under the same name and support.
impl PartialEq for Density {
    fn eq(&self, other: &Density) -> bool {
        Arc::ptr_eq(&self.pdf, &other.pdf)
            && self.name == other.name
            && self.support_versine == other.support_versine
    }
}
