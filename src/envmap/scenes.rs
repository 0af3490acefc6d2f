//! Procedural scenes: radiance functions on the sphere whose integrals are known.
//!
//! Each scene is a continuous (or piecewise-constant) luminance `L(omega)`, with
//! - [`Scene::integral`]: the exact total power `int L dOmega` and irradiance
//!   `E(n) = int L max(0, n . omega) dOmega` where a closed form exists (`None` otherwise);
//! - [`Scene::to_map`]: the W x H map of its texel averages in any parametrization, exact
//!   where the texel integral has a closed form, else by midpoint quadrature on equal-solid-
//!   angle subtexels (the method is stated by [`Scene::texel_method`]).
//!
//! How each known value is computed (dOmega = dphi dz; `zone` has the sector formulas):
//! - constant c: power `4 pi c`, `E = pi c` for every n;
//! - gradient sky `a + b z`: power `4 pi a`; `E(n) = pi a + (2 pi / 3) b n_z` for every n,
//!   from `int omega max(0, n . omega) dOmega = (2 pi / 3) n`;
//! - sun and sky: the gradient sky with a disk of half-angle alpha about s where the
//!   radiance is `L_sun` instead; power adds `(L_sun - a) 2 pi (1 - cos alpha)
//!   - b s_z pi sin^2 alpha` (`int_cap omega dOmega = pi sin^2(alpha) s`); for n with
//!   `n . s >= sin alpha` (disk above n's horizon) E adds
//!   `(L_sun - a) pi sin^2(alpha) (n . s) - b n^T M e_z` with the cap's second moment
//!   `M = A s s^T + B (I - s s^T)`, `A = 2 pi (1 - cos^3 alpha) / 3`,
//!   `B = pi (2/3 - cos alpha + cos^3(alpha) / 3)`; for `n . s <= -sin alpha` it adds 0;
//! - piecewise-constant scenes on zone sectors (lit texel of a lat-long or cylindrical map,
//!   polar rows, checkerboard in (phi, theta)): power `sum_k L_k Omega_k`; E for `n = +-z`
//!   and horizontal n by the separable sector formula of `zone`;
//! - seam cosine `1 + cos phi`: power `4 pi`; `E(+-z) = pi`; horizontal
//!   `n = (cos a, sin a, 0)`: `E = pi + (pi^2 / 4) cos a`.

use super::map::{EnvMap, Texels};
use super::octahedral_cells::zone_sector_texel_overlaps;
use super::parametrization::{lat_long_row_z, Parametrization, ZoneSector};
use super::quadrature::{add_sun, midpoint_quadrature, midpoint_quadrature_of_height};
use super::zone::{clipped_cosine, is_separable_normal, sector_overlap};
use crate::error::HatboxError;
use crate::geometry::{dot, normalize, versine_to_axis, Vec3};
use crate::targets::one_minus_cos;
use rayon::prelude::*;
use std::f64::consts::{PI, TAU};

/// An integral of a scene or a map against a known weight.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Integral {
    /// `int L dOmega`.
    TotalPower,
    /// `int L max(0, n . omega) dOmega` for a unit normal n.
    Irradiance {
        /// The unit normal n.
        normal: Vec3<f64>,
    },
}

impl Integral {
    /// The weight the radiance is integrated against at `omega`.
    #[inline]
    pub fn weight(&self, omega: Vec3<f64>) -> f64 {
        match self {
            Integral::TotalPower => 1.0,
            Integral::Irradiance { normal } => dot(*normal, omega).max(0.0),
        }
    }

    /// `"power"` or `"irradiance(x,y,z)"`.
    pub fn label(&self) -> String {
        match self {
            Integral::TotalPower => "power".into(),
            Integral::Irradiance { normal: n } => {
                format!("irradiance({:.3},{:.3},{:.3})", n[0], n[1], n[2])
            }
        }
    }

    /// Total power and irradiance at +z, -z, +x, a horizontal normal at azimuth 2 rad and the
    /// tilted normal (1, 1, 1) / sqrt 3: the integrals the error-against-time study uses.
    pub fn standard_set() -> Vec<Integral> {
        let tilted = normalize([1.0, 1.0, 1.0]);
        let (s, c) = 2.0f64.sin_cos();
        [
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
            [1.0, 0.0, 0.0],
            [c, s, 0.0],
            tilted,
        ]
        .into_iter()
        .map(|normal| Integral::Irradiance { normal })
        .chain(std::iter::once(Integral::TotalPower))
        .collect()
    }
}

/// Where a single lit texel sits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LitTexelAt {
    /// Column 0 at mid height: the texel just after the seam (phi = 0), or on the octahedral
    /// square's folded left edge.
    Seam,
    /// Row 0 a quarter of the way round (lat-long: the north pole row; cylindrical: the south
    /// pole row); for the octahedral map the corner texel (0, 0), which holds the south pole.
    PoleRow,
    /// Mid-map: (W/2, H/2) for the cylindrical maps, (W/4, H/2) (mid-latitude north) for the
    /// octahedral one.
    Middle,
    /// Texel (i, j), clamped into the grid.
    At(usize, usize),
}

impl LitTexelAt {
    /// The texel (i, j) in a W x H grid of `param`.
    pub fn resolve(self, param: Parametrization, w: usize, h: usize) -> (usize, usize) {
        let oct = param == Parametrization::EqualAreaOctahedral;
        let (i, j) = match self {
            LitTexelAt::Seam => (0, h / 2),
            LitTexelAt::PoleRow if oct => (0, 0),
            LitTexelAt::PoleRow => (w / 4, 0),
            LitTexelAt::Middle if oct => (w / 4, h / 2),
            LitTexelAt::Middle => (w / 2, h / 2),
            LitTexelAt::At(i, j) => (i, j),
        };
        (i.min(w - 1), j.min(h - 1))
    }
}

/// A procedural scene (luminance).
#[derive(Clone, Debug, PartialEq)]
pub enum Scene {
    /// `L = radiance` everywhere.
    Constant {
        /// The radiance.
        radiance: f64,
    },
    /// `L = a + b z`, `|b| <= a`.
    GradientSky {
        /// The mean radiance.
        a: f64,
        /// The gradient towards +z.
        b: f64,
    },
    /// The gradient sky with a sun disk of half-angle `half_angle` about `sun` whose radiance
    /// replaces the sky's.
    SunAndSky {
        /// The sky's mean radiance.
        a: f64,
        /// The sky's gradient towards +z.
        b: f64,
        /// The direction of the sun's centre (unit).
        sun: Vec3<f64>,
        /// The sun disk's angular radius, radians.
        half_angle: f64,
        /// The radiance inside the disk.
        sun_radiance: f64,
    },
    /// Texel (i, j) of a W x H grid of `param` at `radiance`, the rest 0.
    LitTexel {
        /// The grid's parametrization.
        param: Parametrization,
        /// W.
        width: usize,
        /// H.
        height: usize,
        /// The lit texel's column.
        i: usize,
        /// The lit texel's row.
        j: usize,
        /// Its radiance.
        radiance: f64,
    },
    /// `L = 1 + cos(phi)`: smooth and brightest across the seam phi = 0.
    SeamCosine,
    /// The top and bottom rows of a lat-long grid of `rows` rows (polar caps of half-angle
    /// `pi / rows`) at `top` and `bottom`, the rest at `middle`.
    PolarRows {
        /// Rows of the lat-long grid.
        rows: usize,
        /// The radiance of the top (north) row.
        top: f64,
        /// The radiance between.
        middle: f64,
        /// The radiance of the bottom (south) row.
        bottom: f64,
    },
    /// `cells_phi x cells_theta` cells in (phi, theta), `bright` where the cell indices sum to
    /// an even number, `dark` elsewhere.
    Checkerboard {
        /// Cells in azimuth.
        cells_phi: usize,
        /// Cells in polar angle.
        cells_theta: usize,
        /// The radiance of the even cells.
        bright: f64,
        /// The radiance of the odd cells.
        dark: f64,
    },
}

/// The sun's angular diameter, 0.53 degrees.
pub(crate) const SUN_DIAMETER_DEGREES: f64 = 0.53;

impl Scene {
    /// Sky `1 + 0.5 z`.
    pub fn gradient_sky() -> Scene {
        Scene::GradientSky { a: 1.0, b: 0.5 }
    }

    /// Sky `1 + 0.5 z` and a 0.53-degree sun at 30 degrees elevation, azimuth 1 rad, whose
    /// radiance is 1e6 times the sky's mean (the stiff case).
    pub fn sun_and_sky() -> Scene {
        let el = 30f64.to_radians();
        let az = 1.0f64;
        Scene::SunAndSky {
            a: 1.0,
            b: 0.5,
            sun: [el.cos() * az.cos(), el.cos() * az.sin(), el.sin()],
            half_angle: (0.5 * SUN_DIAMETER_DEGREES).to_radians(),
            sun_radiance: 1e6,
        }
    }

    /// A single lit texel of radiance 1 at `at` in a W x H grid of `param`.
    pub fn lit_texel(param: Parametrization, w: usize, h: usize, at: LitTexelAt) -> Scene {
        let (i, j) = at.resolve(param, w, h);
        Scene::LitTexel {
            param,
            width: w,
            height: h,
            i,
            j,
            radiance: 1.0,
        }
    }

    /// Top row 4, bottom row 0.25, the rest 1, on a 64-row lat-long grid.
    pub fn polar_rows() -> Scene {
        Scene::PolarRows {
            rows: 64,
            top: 4.0,
            middle: 1.0,
            bottom: 0.25,
        }
    }

    /// 8 x 4 cells of 1 and 0.1.
    pub fn checkerboard() -> Scene {
        Scene::Checkerboard {
            cells_phi: 8,
            cells_theta: 4,
            bright: 1.0,
            dark: 0.1,
        }
    }

    /// A short name for reports and `hatbox list`.
    pub fn name(&self) -> String {
        match self {
            Scene::Constant { .. } => "constant".into(),
            Scene::GradientSky { .. } => "gradient-sky".into(),
            Scene::SunAndSky { .. } => "sun-and-sky".into(),
            Scene::LitTexel { param, i, j, .. } => format!("lit-texel({},{i},{j})", param.name()),
            Scene::SeamCosine => "seam-cosine".into(),
            Scene::PolarRows { .. } => "polar-rows".into(),
            Scene::Checkerboard { .. } => "checkerboard".into(),
        }
    }

    /// The radiance at a unit direction.
    pub fn radiance(&self, omega: Vec3<f64>) -> f64 {
        match *self {
            Scene::Constant { radiance } => radiance,
            Scene::GradientSky { a, b } => a + b * omega[2],
            Scene::SunAndSky {
                a,
                b,
                sun,
                half_angle,
                sun_radiance,
            } => {
                if versine_to_axis(omega, sun) <= one_minus_cos(half_angle) {
                    sun_radiance
                } else {
                    a + b * omega[2]
                }
            }
            Scene::LitTexel {
                param,
                width,
                height,
                i,
                j,
                radiance,
            } => {
                if param.texel_of(width, height, omega) == (i, j) {
                    radiance
                } else {
                    0.0
                }
            }
            Scene::SeamCosine => {
                let r = omega[0].hypot(omega[1]);
                if r > 0.0 {
                    1.0 + omega[0] / r
                } else {
                    1.0 // the poles: phi is taken as 0 by the maps' inverses... any value in [0, 2] has measure zero
                }
            }
            _ => {
                let z = omega[2];
                let mut phi = omega[1].atan2(omega[0]);
                if phi < 0.0 {
                    phi += TAU;
                }
                self.pieces()
                    .and_then(|p| {
                        p.into_iter()
                            .find(|(s, _)| {
                                s.phi[0] <= phi && phi <= s.phi[1] && s.z[0] <= z && z <= s.z[1]
                            })
                            .map(|(_, l)| l)
                    })
                    .unwrap_or(0.0)
            }
        }
    }

    /// For scenes constant on zone sectors: the sectors and their radiance (zero elsewhere).
    fn pieces(&self) -> Option<Vec<(ZoneSector, f64)>> {
        match *self {
            Scene::Constant { radiance } => Some(vec![(super::zone::SPHERE, radiance)]),
            Scene::LitTexel {
                param,
                width,
                height,
                i,
                j,
                radiance,
            } => param
                .zone_sector(width, height, i, j)
                .map(|s| vec![(s, radiance)]),
            Scene::PolarRows {
                rows,
                top,
                middle,
                bottom,
            } => {
                let zc = lat_long_row_z(rows.max(2), 1);
                let band = |z0, z1| ZoneSector {
                    phi: [0.0, TAU],
                    z: [z0, z1],
                };
                Some(vec![
                    (band(zc, 1.0), top),
                    (band(-zc, zc), middle),
                    (band(-1.0, -zc), bottom),
                ])
            }
            Scene::Checkerboard {
                cells_phi,
                cells_theta,
                bright,
                dark,
            } => {
                let mut v = Vec::with_capacity(cells_phi * cells_theta);
                for b in 0..cells_theta {
                    for a in 0..cells_phi {
                        let s = ZoneSector {
                            phi: [
                                TAU * a as f64 / cells_phi as f64,
                                TAU * (a + 1) as f64 / cells_phi as f64,
                            ],
                            z: [
                                lat_long_row_z(cells_theta, b + 1),
                                lat_long_row_z(cells_theta, b),
                            ],
                        };
                        v.push((s, if (a + b) % 2 == 0 { bright } else { dark }));
                    }
                }
                Some(v)
            }
            _ => None,
        }
    }

    /// The exact integral, where a closed form exists (see the module doc for each).
    pub fn integral(&self, integral: Integral) -> Option<f64> {
        let normal = match integral {
            Integral::TotalPower => None,
            Integral::Irradiance { normal } => Some(normal),
        };
        match *self {
            Scene::GradientSky { a, b } => Some(match normal {
                None => 4.0 * PI * a,
                Some(n) => PI * a + TAU / 3.0 * b * n[2],
            }),
            Scene::SunAndSky {
                a,
                b,
                sun: s,
                half_angle,
                sun_radiance,
            } => {
                let sky = Scene::GradientSky { a, b }.integral(integral)?;
                let sin2 = half_angle.sin().powi(2);
                let c = half_angle.cos();
                match normal {
                    None => Some(
                        sky + (sun_radiance - a) * TAU * one_minus_cos(half_angle)
                            - b * s[2] * PI * sin2,
                    ),
                    Some(n) => {
                        let ns = dot(n, s);
                        if ns <= -half_angle.sin() {
                            Some(sky)
                        } else if ns >= half_angle.sin() {
                            let big_a = TAU * (1.0 - c * c * c) / 3.0;
                            let big_b = PI * (2.0 / 3.0 - c + c * c * c / 3.0);
                            // n^T M e_z = A (n.s) s_z + B (n_z - (n.s) s_z)
                            let nmz = big_a * ns * s[2] + big_b * (n[2] - ns * s[2]);
                            Some(sky + (sun_radiance - a) * PI * sin2 * ns - b * nmz)
                        } else {
                            None
                        }
                    }
                }
            }
            Scene::SeamCosine => match normal {
                None => Some(4.0 * PI),
                Some(n) if n[0] == 0.0 && n[1] == 0.0 => Some(PI),
                Some(n) if n[2] == 0.0 => Some(PI + PI * PI / 4.0 * n[1].atan2(n[0]).cos()),
                Some(_) => None,
            },
            Scene::LitTexel {
                param,
                width,
                height,
                i,
                j,
                radiance,
            } if normal.is_none() => Some(radiance * param.texel_solid_angle(width, height, i, j)),
            _ => {
                let pieces = self.pieces()?;
                match normal {
                    None => Some(pieces.iter().map(|(s, l)| l * s.solid_angle()).sum()),
                    Some(n) if is_separable_normal(n) => pieces
                        .iter()
                        .map(|(s, l)| clipped_cosine(s, n).map(|c| l * c))
                        .sum(),
                    Some(_) => None,
                }
            }
        }
    }

    /// `int_sector L dOmega` exactly, where a closed form exists.
    pub(crate) fn sector_integral(&self, s: &ZoneSector) -> Option<f64> {
        let dphi = s.phi[1] - s.phi[0];
        let dz = s.z[1] - s.z[0];
        match *self {
            Scene::GradientSky { a, b } => Some(dphi * (a * dz + b * 0.5 * (s.z[1] + s.z[0]) * dz)),
            Scene::SeamCosine => Some(dz * (dphi + s.phi[1].sin() - s.phi[0].sin())),
            Scene::SunAndSky { .. } => None,
            _ => Some(
                self.pieces()?
                    .iter()
                    .map(|(p, l)| l * sector_overlap(p, s))
                    .sum(),
            ),
        }
    }

    /// How [`Scene::to_map`] computes texel averages in `param`.
    pub fn texel_method(&self, param: Parametrization) -> &'static str {
        match self {
            Scene::LitTexel { param: own, .. } if *own == param => "exact (the scene's own grid)",
            Scene::SunAndSky { .. } if param.has_zone_sector_texels() => {
                "sky exact; sun disk by midpoint quadrature on K x K equal-solid-angle subtexels of the texels it may touch (K >= 16, subtexel <= 1/32 of the disk radius)"
            }
            Scene::SunAndSky { .. } => {
                "sky by 8 x 8 midpoint quadrature; sun disk by K x K subtexel quadrature (K >= 16, subtexel <= 1/32 of the disk radius)"
            }
            _ if param.has_zone_sector_texels() && self.has_sector_integral() => {
                "exact (zone-sector overlap)"
            }
            _ if self.pieces().is_some() => "exact (polygon overlap in the octahedral map)",
            _ => "midpoint quadrature on 8 x 8 equal-solid-angle subtexels",
        }
    }

    fn has_sector_integral(&self) -> bool {
        !matches!(self, Scene::SunAndSky { .. })
            && !matches!(self, Scene::LitTexel { param, .. } if !param.has_zone_sector_texels())
    }

    /// The W x H map of texel averages of the scene in `param` (luminance, f64).
    pub fn to_map(
        &self,
        param: Parametrization,
        w: usize,
        h: usize,
    ) -> Result<EnvMap, HatboxError> {
        if w == 0 || h == 0 {
            return Err(HatboxError::Invalid(format!(
                "scene map size {w}x{h}: expected at least 1x1"
            )));
        }
        if let Scene::LitTexel {
            param: own,
            width,
            height,
            i,
            j,
            radiance,
        } = *self
        {
            if own == param && width == w && height == h {
                return EnvMap::from_fn(
                    param,
                    w,
                    h,
                    |a, b| {
                        if (a, b) == (i, j) {
                            radiance
                        } else {
                            0.0
                        }
                    },
                );
            }
        }
        if !param.has_zone_sector_texels() {
            if let Some(pieces) = self.pieces() {
                // Octahedral texels of a piecewise-constant scene: exact polygon overlaps.
                let mut values = vec![0.0f64; w * h];
                for (s, l) in pieces {
                    for (i, j, f) in zone_sector_texel_overlaps(w, h, &s) {
                        values[j * w + i] += l * f;
                    }
                }
                return EnvMap::new(param, w, h, Texels::LuminanceF64(values));
            }
        }
        let exact = param.has_zone_sector_texels() && self.has_sector_integral();
        let sky_only = match *self {
            Scene::SunAndSky { a, b, .. } => Scene::GradientSky { a, b },
            _ => self.clone(),
        };
        let mut values = vec![0.0f64; w * h];
        values.par_chunks_mut(w).enumerate().for_each(|(j, row)| {
            for (i, out) in row.iter_mut().enumerate() {
                let omega_t = param.texel_solid_angle(w, h, i, j);
                let integral = match param.zone_sector(w, h, i, j) {
                    Some(s) if exact || matches!(self, Scene::SunAndSky { .. }) => {
                        sky_only.sector_integral(&s).unwrap_or(0.0)
                    }
                    // The gradient sky is a function of the height alone.
                    _ => match sky_only {
                        Scene::GradientSky { a, b } => {
                            midpoint_quadrature_of_height(param, (w, h), (i, j), 8, &|z| a + b * z)
                        }
                        _ => midpoint_quadrature(param, w, h, i, j, 8, &|o| sky_only.radiance(o)),
                    },
                };
                *out = integral / omega_t;
            }
        });
        if let Scene::SunAndSky {
            a,
            b,
            sun,
            half_angle,
            sun_radiance,
        } = *self
        {
            add_sun(&mut values, param, w, h, sun, half_angle, &|o| {
                sun_radiance - (a + b * o[2])
            });
        }
        EnvMap::new(param, w, h, Texels::LuminanceF64(values))
    }
}
