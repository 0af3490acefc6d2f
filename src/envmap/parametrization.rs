//! Which square-to-sphere map an environment map's texels are laid out in.
//!
//! A `Copy` handle on one of the maps of [`crate::maps`], so that a map, a distribution and a
//! sampler can carry their parametrization as data: its facts and texel formulas come from
//! the map registry ([`Parametrization::map`]), and forward and inverse dispatch statically
//! to the generic formulas so that hot loops inline them.

use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::maps::{EqualAreaCylindrical, EqualAreaOctahedral, LatLong, SphereMap};
use crate::real::Real;

/// The layout of an environment map's texels.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Parametrization {
    /// `theta = pi v`, `phi = 2 pi u`, v = 0 at z = 1; area element `2 pi^2 sin theta`.
    LatLong,
    /// `u = phi / 2 pi`, `v = (z + 1) / 2`; area element `4 pi` (the note's map).
    EqualAreaCylindrical,
    /// Clarberg 2008; area element `4 pi`.
    EqualAreaOctahedral,
}

impl Parametrization {
    /// The three, lat-long first.
    pub const ALL: [Parametrization; 3] = [
        Parametrization::LatLong,
        Parametrization::EqualAreaCylindrical,
        Parametrization::EqualAreaOctahedral,
    ];

    /// The map of [`crate::maps`] this layout is: the one registry of the maps' facts and
    /// formulas.
    pub fn map(self) -> &'static dyn SphereMap {
        match self {
            Parametrization::LatLong => &LatLong,
            Parametrization::EqualAreaCylindrical => &EqualAreaCylindrical,
            Parametrization::EqualAreaOctahedral => &EqualAreaOctahedral,
        }
    }

    /// The registry name of the map (`crate::maps::by_name`).
    pub fn name(self) -> &'static str {
        self.map().name()
    }

    /// Parses a registry name; an unknown one is an error naming the nearest.
    pub fn parse(name: &str) -> Result<Parametrization, HatboxError> {
        Self::ALL
            .into_iter()
            .find(|p| p.name() == name)
            .ok_or_else(|| {
                let names: Vec<&str> = Self::ALL.iter().map(|p| p.name()).collect();
                HatboxError::unknown_name("parametrization", name, &names)
            })
    }

    /// Whether the area element is the constant `4 pi`.
    pub fn is_equal_area(self) -> bool {
        self.map().is_equal_area()
    }

    /// Whether every texel is a zone sector `phi in [phi0, phi1), z in [z0, z1)`, so that
    /// overlaps with other zone sectors have closed forms.
    pub(crate) fn has_zone_sector_texels(self) -> bool {
        !matches!(self, Parametrization::EqualAreaOctahedral)
    }

    /// The natural aspect W / H: 2 for the cylindrical maps, 1 for the octahedral.
    pub fn aspect(self) -> usize {
        self.map().aspect()
    }

    // forward and inverse dispatch statically to the generic formulas, so that the
    // importance samplers' inner loops inline them in f32 and f64 alike; everything else
    // goes through `map()`.
    /// The direction of (u, v): the map's own `forward`.
    #[inline(always)]
    pub fn forward<F: Real>(self, u: F, v: F) -> Vec3<F> {
        match self {
            Parametrization::LatLong => LatLong::forward(u, v),
            Parametrization::EqualAreaCylindrical => EqualAreaCylindrical::forward(u, v),
            Parametrization::EqualAreaOctahedral => EqualAreaOctahedral::forward(u, v),
        }
    }

    /// The height z of (u, v), `forward(u, v)[2]` to the bit: the octahedral map's own
    /// `height` skips the azimuth's sine and cosine.
    #[inline(always)]
    pub fn height(self, u: f64, v: f64) -> f64 {
        match self {
            Parametrization::EqualAreaOctahedral => EqualAreaOctahedral::height(u, v),
            _ => self.forward(u, v)[2],
        }
    }

    /// The point (u, v) of a unit direction: the map's own `inverse`.
    #[inline(always)]
    pub fn inverse<F: Real>(self, omega: Vec3<F>) -> [F; 2] {
        match self {
            Parametrization::LatLong => LatLong::inverse(omega),
            Parametrization::EqualAreaCylindrical => EqualAreaCylindrical::inverse(omega),
            Parametrization::EqualAreaOctahedral => EqualAreaOctahedral::inverse(omega),
        }
    }

    /// `|dF/du x dF/dv|` at (u, v).
    pub fn area_element(self, u: f64, v: f64) -> f64 {
        self.map().area_element(u, v)
    }

    /// Exact solid angle of texel (i, j) of a W x H grid.
    pub fn texel_solid_angle(self, w: usize, h: usize, i: usize, j: usize) -> f64 {
        self.map().texel_solid_angle(w, h, i, j)
    }

    /// The texel holding `(u, v)` in a W x H grid, clamped into the grid.
    #[inline(always)]
    pub(crate) fn texel_of_uv(w: usize, h: usize, u: f64, v: f64) -> (usize, usize) {
        let i = ((u * w as f64) as usize).min(w - 1);
        let j = ((v * h as f64) as usize).min(h - 1);
        (i, j)
    }

    /// The texel holding the direction `omega` in a W x H grid.
    #[inline(always)]
    pub(crate) fn texel_of(self, w: usize, h: usize, omega: Vec3<f64>) -> (usize, usize) {
        let [u, v] = self.inverse(omega);
        Self::texel_of_uv(w, h, u, v)
    }

    /// For zone-sector texels, the texel's `phi` range `[phi0, phi1]` and `z` range
    /// `[z0, z1]` (`z0 < z1`); `None` for the octahedral map.
    ///
    /// Lat-long rows use `z = cos(pi j / H)` written as `1 - 2 sin^2(pi j / 2H)` on the
    /// northern half and `-(1 - 2 sin^2(pi (H - j) / 2H))` on the southern, so the thin polar
    /// rows keep their relative precision.
    pub(crate) fn zone_sector(self, w: usize, h: usize, i: usize, j: usize) -> Option<ZoneSector> {
        let tau = std::f64::consts::TAU;
        let phi = [tau * i as f64 / w as f64, tau * (i + 1) as f64 / w as f64];
        match self {
            Parametrization::LatLong => Some(ZoneSector {
                phi,
                z: [lat_long_row_z(h, j + 1), lat_long_row_z(h, j)],
            }),
            Parametrization::EqualAreaCylindrical => Some(ZoneSector {
                phi,
                z: [
                    2.0 * j as f64 / h as f64 - 1.0,
                    2.0 * (j + 1) as f64 / h as f64 - 1.0,
                ],
            }),
            Parametrization::EqualAreaOctahedral => None,
        }
    }
}

/// `cos(pi k / H)`, the height of the k-th lat-long row boundary, without cancellation.
pub(crate) fn lat_long_row_z(h: usize, k: usize) -> f64 {
    use std::f64::consts::FRAC_PI_2;
    if 2 * k == h {
        0.0
    } else if 2 * k < h {
        let s = (FRAC_PI_2 * k as f64 / h as f64).sin();
        1.0 - 2.0 * s * s
    } else {
        let s = (FRAC_PI_2 * (h - k) as f64 / h as f64).sin();
        -(1.0 - 2.0 * s * s)
    }
}

/// A region `phi in [phi0, phi1]`, `z in [z0, z1]` of the sphere (a "zone sector"): a texel of
/// the lat-long or cylindrical map, or a cell of a lat-long partition. Its solid angle is
/// `(phi1 - phi0)(z1 - z0)` (Archimedes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZoneSector {
    /// `[phi0, phi1]`, radians, within [0, 2 pi].
    pub phi: [f64; 2],
    /// `[z0, z1]`, within [-1, 1].
    pub z: [f64; 2],
}

impl ZoneSector {
    pub(crate) fn solid_angle(&self) -> f64 {
        (self.phi[1] - self.phi[0]) * (self.z[1] - self.z[0])
    }
}
