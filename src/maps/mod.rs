//! Parametrizations of the sphere of directions by the unit square [0,1)^2.
//!
//! Each map keeps together, as pbrt-v4 keeps a warp beside its pdf and its inverse:
//! - `forward(u, v)`: the direction for a point of the square;
//! - `inverse(omega)`: the point of [0,1)^2 for any direction, poles and seam included;
//! - `area_element(u, v)`: `|dF/du x dF/dv|`, steradians per unit of (u, v) area, analytic;
//! - `texel_solid_angle(w, h, i, j)`: the exact solid angle of texel (i, j) of a W x H map,
//!   the texel covering `u in [i/W, (i+1)/W)`, `v in [j/H, (j+1)/H)`.
//!
//! The generic functions on each map type are what samplers and checks call (f32 or f64);
//! [`SphereMap`] wraps them behind one object-safe interface for the registry and the CLI,
//! with the [`MapFacts`] the checks need, so that no check keys a rule on a map's name.

mod equal_area_cylindrical;
mod equal_area_octahedral;
mod lat_long;

pub use equal_area_cylindrical::EqualAreaCylindrical;
pub use equal_area_octahedral::EqualAreaOctahedral;
pub use lat_long::LatLong;

use crate::geometry::Vec3;

/// A square-to-sphere map, in both float types.
pub trait SphereMap: Send + Sync {
    /// The registry name, e.g. `"equal-area-cylindrical"`.
    fn name(&self) -> &'static str;
    /// One line for `hatbox list`: the map and its source.
    fn summary(&self) -> &'static str;
    /// Whether the map is equal-area (its area element is the constant 4 pi).
    fn is_equal_area(&self) -> bool;
    /// The natural texel grid aspect (W / H): 2 for the cylindrical maps, 1 for the octahedral.
    fn aspect(&self) -> usize;
    /// What the checks know of the map beyond its functions.
    fn facts(&self) -> MapFacts;
    /// The direction of the point (u, v) of [0,1)^2, evaluated in f64.
    fn forward_f64(&self, u: f64, v: f64) -> Vec3<f64>;
    /// The same formula evaluated in f32.
    fn forward_f32(&self, u: f32, v: f32) -> Vec3<f32>;
    /// The point (u, v) of [0,1)^2 of a unit direction, in f64.
    fn inverse_f64(&self, omega: Vec3<f64>) -> [f64; 2];
    /// The same inverse evaluated in f32.
    fn inverse_f32(&self, omega: Vec3<f32>) -> [f32; 2];
    /// Analytic area element at (u, v), steradians per unit (u, v) area.
    fn area_element(&self, u: f64, v: f64) -> f64;
    /// Exact solid angle of texel (i, j) of a W x H grid, steradians.
    fn texel_solid_angle(&self, w: usize, h: usize, i: usize, j: usize) -> f64;
}

/// Where a map is smooth: what a finite-difference stencil on it must respect. The area-element
/// check turns it into kinks, Taylor radii and grid features (`checks/jacobian/smoothness.rs`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Smoothness {
    /// Smooth on the open square; `r = 2 sqrt(v (1 - v))` has branch points at the poles
    /// v = 0 and v = 1, so along v the Taylor radius is `min(v, 1 - v)`; along u the map is
    /// entire (the seam u = 0 ~ 1 is only the edge of the square). The equal-area
    /// cylindrical map.
    Cylindrical,
    /// Entire in both coordinates; only the square's edges limit a stencil. Lat-long.
    Entire,
    /// Smooth on each of the eight triangles cut by the fold lines a = 0, b = 0 and
    /// |a| + |b| = 1 (a = 2u - 1, b = 2v - 1); the poles sit at the centre (north) and the
    /// four corners (south), where `phi = (pi/4)((|b| - |a|)/r + 1)` is singular. Clarberg's
    /// equal-area octahedral map (2008).
    Octahedral,
    /// Not stated: treated as smooth on the open square with no kinks.
    Unknown,
}

/// A map's ratio of its largest to its smallest texel solid angle on a W x H grid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct TexelRatio {
    /// `[W, H]`.
    pub grid: [usize; 2],
    pub ratio: f64,
}

/// What the checks know of a map beyond its functions, kept with the map (as
/// `samplers::facts::SamplerFacts` keeps a sampler's) so that no check keys a rule on its
/// name.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapFacts {
    pub(crate) smoothness: Smoothness,
    /// For a map that is not equal-area, its texel solid-angle spread where CLAIMS.md quotes
    /// it (C2 for lat-long), which the area-element check reproduces; empty otherwise (an
    /// equal-area map's ratio is 1 on every grid, and is checked as such).
    pub(crate) texel_ratios: &'static [TexelRatio],
}

macro_rules! impl_sphere_map {
    (
        $ty:ty,
        $name:expr,
        $summary:expr,
        equal_area = $ea:expr,
        aspect = $aspect:expr,
        facts = $facts:expr
    ) => {
        impl $crate::maps::SphereMap for $ty {
            fn name(&self) -> &'static str {
                $name
            }
            fn summary(&self) -> &'static str {
                $summary
            }
            fn is_equal_area(&self) -> bool {
                $ea
            }
            fn aspect(&self) -> usize {
                $aspect
            }
            fn facts(&self) -> $crate::maps::MapFacts {
                $facts
            }
            fn forward_f64(&self, u: f64, v: f64) -> $crate::geometry::Vec3<f64> {
                <$ty>::forward(u, v)
            }
            fn forward_f32(&self, u: f32, v: f32) -> $crate::geometry::Vec3<f32> {
                <$ty>::forward(u, v)
            }
            fn inverse_f64(&self, omega: $crate::geometry::Vec3<f64>) -> [f64; 2] {
                <$ty>::inverse(omega)
            }
            fn inverse_f32(&self, omega: $crate::geometry::Vec3<f32>) -> [f32; 2] {
                <$ty>::inverse(omega)
            }
            fn area_element(&self, u: f64, v: f64) -> f64 {
                <$ty>::area_element(u, v)
            }
            fn texel_solid_angle(&self, w: usize, h: usize, i: usize, j: usize) -> f64 {
                <$ty>::texel_solid_angle(w, h, i, j)
            }
        }
    };
}
pub(crate) use impl_sphere_map;

/// Every map hatbox knows, in registry order.
pub fn catalog() -> Vec<Box<dyn SphereMap>> {
    vec![
        Box::new(EqualAreaCylindrical),
        Box::new(LatLong),
        Box::new(EqualAreaOctahedral),
    ]
}

/// The names of [`catalog`], for error messages and `hatbox list`.
pub fn names() -> Vec<&'static str> {
    catalog().iter().map(|m| m.name()).collect()
}

/// Looks a map up by name; an unknown name is an error that names the nearest valid one.
pub fn by_name(name: &str) -> Result<Box<dyn SphereMap>, crate::error::HatboxError> {
    catalog()
        .into_iter()
        .find(|m| m.name() == name)
        .ok_or_else(|| crate::error::HatboxError::unknown_name("map", name, &names()))
}

/// Wraps a coordinate computed as `x / period` into [0, 1): negative values gain one period,
/// and a value that rounds up to exactly 1 (as `phi + 2 pi` can) becomes 0, the same point of
/// the seam.
#[inline(always)]
pub(crate) fn wrap_unit<F: crate::real::Real>(t: F) -> F {
    let t = if t < F::zero() { t + F::one() } else { t };
    if t >= F::one() {
        F::zero()
    } else {
        t
    }
}

/// Clamps a coordinate into [0, 1): the largest value is the float just below 1, so the pole
/// at v = 1 lands on the last texel row rather than outside the square.
#[inline(always)]
pub(crate) fn clamp_unit<F: crate::real::Real>(t: F) -> F {
    let below_one = F::one() - F::epsilon() / F::lit(2.0);
    t.max(F::zero()).min(below_one)
}
