//! HEALPix: `12 Nside^2` cells of equal area, in the RING scheme (any Nside >= 1).
//!
//! Gorski, Hivon, Banday, Wandelt, Hansen, Reinecke, Bartelmann, "HEALPix: a framework for
//! high-resolution discretization and fast analysis of data distributed on the sphere",
//! ApJ 622:759 (2005), sec. 4 (the cell boundaries) and sec. 5 (ring ordering). With
//! `tt = 2 phi / pi` in [0, 4) and `N = Nside`:
//!
//! - equatorial zone `|z| <= 2/3`: the boundaries are the lines
//!   `N (1/2 + tt - 3z/4) = integer` and `N (1/2 + tt + 3z/4) = integer`;
//! - polar caps `|z| > 2/3`: with `T = N sqrt(3 (1 - |z|))` and `tp = tt - floor(tt)`, the
//!   lines `tp T = integer`, `(1 - tp) T = integer`, and the meridians `tt = integer`.
//!
//! Pixels are numbered ring by ring from the north pole, west to east in each ring; the pixel
//! centres are `z = 1 - i^2 / (3 N^2)`, `phi = pi (j - 1/2) / (2 i)` in the north cap (ring i,
//! j = 1..4i) and `z = 4/3 - 2 i / (3 N)`, `phi = pi (j - 1 + s/2) / (2 N)`,
//! `s = (i - N + 1) mod 2` in the equatorial zone (ring N's first pixel starts at phi = 0,
//! ring N + 1's is centred on it) ([`Healpix::pixel_center`]). `1 - |z|` is
//! computed as `(x^2 + y^2) / (r (r + |z|))`, exact near the poles.
//!
//! # Cell probabilities under densities in z
//!
//! With `d omega = dz dphi`, a cell's probability is `int p(z) w(z) dz`, `w(z)` the cell's
//! width in phi at height z. Between consecutive vertex heights (`z = 2k / (3N)` in the
//! equatorial zone, `T = k` in the caps) the boundaries keep their order, and `w` is linear
//! in z (equatorial) or `a + b / T` (caps; with `dz = 2 T dT / (3 N^2)` the integrand in T
//! is a polynomial). For `p` of the form `c0 + c1 z` on `z >= cos theta_max` (every
//! axis-symmetric target here) the integrand is a polynomial of degree <= 3 on every slab
//! once the support's edge is made a breakpoint too (in T for caps, so tiny caps keep their
//! precision), and three-point Gauss-Legendre integrates it exactly. The sweep finds, at each
//! node, the arcs of the latitude circle and their cells by the same index functions `cell`
//! uses, so the probabilities describe exactly the cells `cell` returns.

use super::{check_size, AxialDensity, AxialKind};
use crate::error::HatboxError;
use crate::fastmath::{quarter_turns, select_u32, with_widest_vectors};
use crate::geometry::Vec3;
use crate::stats::quadrature::gauss_legendre_3;
use crate::stats::{CellProbabilities, Partition, LOOKUP_BLOCK};
use crate::targets::Target;
use std::f64::consts::{FRAC_2_PI, FRAC_PI_2};

mod fast_cell;
use fast_cell::FastKeys;

/// The squared lengths at which a look-up takes the coordinates as they are. Outside it
/// (where `x^2 + y^2 + z^2` may have overflowed or underflowed) the exact path first scales
/// the vector by its largest component; the fast path leaves those to it.
const UNSCALED_NORM2: std::ops::RangeInclusive<f64> = 1e-200..=1e200;

/// The integers that fix a polar-cap cell ([`Healpix::polar_lines`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct PolarLines {
    jp: i64,
    jm: i64,
    ring: i64,
    step: i64,
}

/// HEALPix in the RING scheme.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Healpix {
    nside: usize,
    npix: usize,
    /// Pixels in the north polar rings 1..N-1: `2 N (N - 1)`.
    ncap: usize,
}

impl Healpix {
    /// `12 nside^2` cells; `nside >= 1` and the total at most [`super::MAX_CELLS`].
    pub fn new(nside: usize) -> Result<Healpix, HatboxError> {
        let npix = check_size(
            &format!("healpix:{nside}"),
            nside.checked_mul(nside).and_then(|x| x.checked_mul(12)),
        )?;
        Ok(Healpix {
            nside,
            npix,
            ncap: 2 * nside * (nside - 1),
        })
    }

    /// The cell of a point in the equatorial zone, `tt` in [0, 4).
    #[inline]
    fn equatorial_index(&self, z: f64, tt: f64) -> usize {
        let (jp, jm) = self.equatorial_lines(z, tt);
        self.equatorial_cell(jp, jm)
    }

    /// The indices of the ascending and the descending boundary lines below a point of the
    /// equatorial zone: `floor(N (1/2 + tt -+ 3z/4))`. Each is non-decreasing in `tt`.
    #[inline]
    fn equatorial_lines(&self, z: f64, tt: f64) -> (i64, i64) {
        let nf = self.nside as f64;
        let a = nf * (0.5 + tt);
        let b = nf * 0.75 * z;
        ((a - b).floor() as i64, (a + b).floor() as i64)
    }

    /// The equatorial cell between the lines `jp` and `jm`.
    #[inline]
    fn equatorial_cell(&self, jp: i64, jm: i64) -> usize {
        let n = self.nside as i64;
        let ir = (n + 1 + jp - jm).clamp(1, 2 * n + 1); // ring, counted from ring N
        let shift = 1 - (ir & 1);
        let ip = (jp + jm - n + shift + 1).div_euclid(2).rem_euclid(4 * n);
        self.ncap + ((ir - 1) * 4 * n + ip) as usize
    }

    /// The cell of a point in a polar cap, `v = 1 - |z|`, `tt` in [0, 4).
    #[inline]
    fn polar_index(&self, north: bool, v: f64, tt: f64) -> usize {
        let l = self.polar_lines(v, tt);
        self.polar_cell(north, l.ring, l.step)
    }

    /// The boundary lines below a polar-cap point, `floor(tp T)` (non-decreasing in `tt`
    /// within a quadrant) and `floor((1 - tp) T)` (non-increasing), its ring from the pole, and
    /// the unwrapped step `floor(tt ring)` along it.
    #[inline]
    fn polar_lines(&self, v: f64, tt: f64) -> PolarLines {
        let n = self.nside as i64;
        // tt >= 0, so truncation is its floor.
        let tp = tt - (tt as i64) as f64;
        let t = self.nside as f64 * (3.0 * v).sqrt();
        let jp = (tp * t) as i64;
        let jm = ((1.0 - tp) * t) as i64;
        let ring = (jp + jm + 1).clamp(1, n);
        PolarLines {
            jp,
            jm,
            ring,
            step: (tt * ring as f64) as i64,
        }
    }

    /// The polar cell of ring `ir` (from the pole) at unwrapped step `ip`.
    #[inline]
    fn polar_cell(&self, north: bool, ir: i64, ip: i64) -> usize {
        let ip = ip.rem_euclid(4 * ir);
        if north {
            (2 * ir * (ir - 1) + ip) as usize
        } else {
            self.npix - (2 * ir * (ir + 1) - ip) as usize
        }
    }

    /// The cell of `(x, y, zn)` (`zn` the normalized height, `polar_v = 1 - |zn|`) with the
    /// azimuth from libm's `atan2`.
    fn cell_by_atan2(&self, x: f64, y: f64, zn: f64, polar_v: f64) -> usize {
        let mut tt = y.atan2(x) * FRAC_2_PI;
        if tt < 0.0 {
            tt += 4.0;
        }
        if tt >= 4.0 {
            tt = 0.0;
        }
        if zn.abs() <= 2.0 / 3.0 {
            self.equatorial_index(zn, tt)
        } else {
            self.polar_index(zn > 0.0, polar_v, tt)
        }
    }

    /// [`Partition::cell`] with the azimuth from libm's `atan2`: for the directions the fast
    /// look-up does not certify, and for tests (the fast path must agree with it everywhere).
    pub(super) fn cell_by_exact_azimuth(&self, omega: Vec3<f64>) -> usize {
        let [mut x, mut y, mut z] = omega;
        let mut rxy2 = x * x + y * y;
        let mut norm2 = rxy2 + z * z;
        if !UNSCALED_NORM2.contains(&norm2) {
            // Scale by the largest component so that r neither overflows nor underflows.
            let m = omega[0].abs().max(omega[1].abs()).max(omega[2].abs());
            if !(m > 0.0 && m.is_finite()) {
                return 0;
            }
            [x, y, z] = omega.map(|c| c / m);
            rxy2 = x * x + y * y;
            norm2 = rxy2 + z * z;
        }
        let r = norm2.sqrt();
        self.cell_by_atan2(x, y, z / r, rxy2 / (r * (r + z.abs())))
    }

    /// The centre of pixel `p` (ring scheme) as a unit vector (Gorski et al. 2005, sec. 5).
    #[cfg(test)]
    pub fn pixel_center(&self, p: usize) -> Vec3<f64> {
        use std::f64::consts::PI;
        let n = self.nside;
        let nf = n as f64;
        let polar_ring = |q: usize| {
            // The ring i with 2 i (i - 1) <= q < 2 i (i + 1).
            let mut i = ((1.0 + (1.0 + 2.0 * q as f64).sqrt()) / 2.0) as usize;
            while 2 * i * (i + 1) <= q {
                i += 1;
            }
            while i > 1 && 2 * i * (i - 1) > q {
                i -= 1;
            }
            i.max(1)
        };
        let (z, phi);
        if p < self.ncap {
            let i = polar_ring(p);
            let j = p - 2 * i * (i - 1) + 1;
            z = 1.0 - (i * i) as f64 / (3.0 * nf * nf);
            phi = PI * (j as f64 - 0.5) / (2.0 * i as f64);
        } else if p < self.npix - self.ncap {
            let q = p - self.ncap;
            let i = q / (4 * n) + n;
            let j = q % (4 * n) + 1;
            let s = (i - n + 1) % 2;
            z = 4.0 / 3.0 - 2.0 * i as f64 / (3.0 * nf);
            phi = PI * (j as f64 - 1.0 + 0.5 * s as f64) / (2.0 * nf);
        } else {
            let i = polar_ring(self.npix - 1 - p);
            let j = p + 2 * i * (i + 1) + 1 - self.npix;
            z = -1.0 + (i * i) as f64 / (3.0 * nf * nf);
            phi = PI * (j as f64 - 0.5) / (2.0 * i as f64);
        }
        let r = ((1.0 - z) * (1.0 + z)).sqrt();
        let (s, c) = phi.sin_cos();
        [r * c, r * s, z]
    }

    /// Probabilities of every cell under a density `c0 + c1 z` on `z >= 1 - vcut` (module doc),
    /// with per-cell round-off bounds.
    fn sweep(&self, d: &AxialDensity) -> (Vec<f64>, Vec<f64>) {
        let n = self.nside;
        let nf = n as f64;
        let k3 = 3.0 * nf * nf;
        let mut p = vec![0.0; self.npix];
        let mut err = vec![0.0; self.npix];
        let eps = f64::EPSILON;
        let mut add = |cell: usize, weight: f64, width: f64| {
            p[cell] += weight * width;
            // Product round-off, plus a few ulps of [0, 4) in each breakpoint.
            err[cell] += 8.0 * eps * weight * width + 16.0 * eps * weight;
        };
        let density = |z: f64| d.c0 + d.c1 * z;
        let mut tps = Vec::with_capacity(2 * n + 2);

        // Polar caps, in T; the support edge is at T = N sqrt(3 v) with v = vcut (north) or
        // vcut_complement (south, where the support is the far side of it).
        let north_cut = nf * (3.0 * d.vcut).sqrt();
        let south_cut = nf * (3.0 * d.vcut_complement).sqrt();
        for north in [true, false] {
            for j in 0..n {
                let (a, b) = (j as f64, (j + 1) as f64);
                let cut = if north { north_cut } else { south_cut };
                let pieces = if cut > a && cut < b {
                    [(a, cut), (cut, b)]
                } else {
                    [(a, b), (b, b)]
                };
                for (lo, hi) in pieces {
                    let mid = 0.5 * (lo + hi);
                    let inside = if north { mid < cut } else { mid > cut };
                    if hi <= lo || !inside {
                        continue;
                    }
                    for (t, w) in gauss_legendre_3(lo, hi) {
                        let v = t * t / k3;
                        let z = if north { 1.0 - v } else { v - 1.0 };
                        let weight = w * 2.0 * t / k3 * density(z) * FRAC_PI_2;
                        for quadrant in 0..4 {
                            tps.clear();
                            tps.extend([0.0, 1.0]);
                            for k in 1..=(t as usize) {
                                let x = k as f64 / t;
                                if x < 1.0 {
                                    tps.extend([x, 1.0 - x]);
                                }
                            }
                            tps.sort_by(f64::total_cmp);
                            for w2 in tps.windows(2) {
                                if w2[1] > w2[0] {
                                    let tt = quadrant as f64 + 0.5 * (w2[0] + w2[1]);
                                    add(self.polar_index(north, v, tt), weight, w2[1] - w2[0]);
                                }
                            }
                        }
                    }
                }
            }
        }

        // Equatorial zone, in z; the support edge is z = 1 - vcut.
        let z_cut = if d.vcut <= 1.0 {
            1.0 - d.vcut
        } else {
            d.vcut_complement - 1.0
        };
        let mut tts = Vec::with_capacity(8 * n + 4);
        for j in -(n as i64)..(n as i64) {
            let (a, b) = (
                2.0 * j as f64 / (3.0 * nf),
                2.0 * (j + 1) as f64 / (3.0 * nf),
            );
            let pieces = if z_cut > a && z_cut < b {
                [(a, z_cut), (z_cut, b)]
            } else {
                [(a, b), (b, b)]
            };
            for (lo, hi) in pieces {
                if hi <= lo || 0.5 * (lo + hi) < z_cut {
                    continue;
                }
                for (z, w) in gauss_legendre_3(lo, hi) {
                    let weight = w * density(z) * FRAC_PI_2;
                    tts.clear();
                    tts.extend([0.0, 4.0]);
                    for offset in [-0.5 + 0.75 * z, -0.5 - 0.75 * z] {
                        // Lines tt = k / N + offset inside (0, 4).
                        let k0 = (-offset * nf).ceil() as i64;
                        for k in k0..=k0 + 4 * n as i64 + 1 {
                            let tt = k as f64 / nf + offset;
                            if tt > 0.0 && tt < 4.0 {
                                tts.push(tt);
                            }
                        }
                    }
                    tts.sort_by(f64::total_cmp);
                    for w2 in tts.windows(2) {
                        if w2[1] > w2[0] {
                            let tt = 0.5 * (w2[0] + w2[1]);
                            add(self.equatorial_index(z, tt), weight, w2[1] - w2[0]);
                        }
                    }
                }
            }
        }
        (p, err)
    }
}

impl Partition for Healpix {
    fn name(&self) -> String {
        format!("healpix-{}", self.nside)
    }

    fn len(&self) -> usize {
        self.npix
    }

    /// The azimuth comes from [`quarter_turns`], a bounded polynomial `atan2`; only where a
    /// cell boundary lies within its error bound of the direction (about one direction in
    /// `1e10 / N`) does the cell come from libm's `atan2`. Either way the cell is the one the
    /// exact azimuth gives (the `fast_cell` module).
    #[inline]
    fn cell(&self, omega: Vec3<f64>) -> usize {
        match self.fast_cell(omega) {
            (c, true) => c as usize,
            _ => self.cell_by_exact_azimuth(omega),
        }
    }

    /// The fast look-ups of a block first, in vector lanes (compiled for the widest vector
    /// unit the CPU has), then the counts, with the exact look-up for the few directions the
    /// fast one does not certify.
    fn count_into(&self, dirs: &[Vec3<f64>], counts: &mut [u32]) {
        with_widest_vectors(
            #[inline(always)]
            || {
                // A copy, so that the compiler sees that the stores below cannot change it.
                let h = *self;
                let mut zn = [0.0; LOOKUP_BLOCK];
                let mut t = [0.0; LOOKUP_BLOCK];
                let mut usable = [false; LOOKUP_BLOCK];
                let mut tt = [0.0; LOOKUP_BLOCK];
                let mut xs = [0.0; LOOKUP_BLOCK];
                let mut ys = [0.0; LOOKUP_BLOCK];
                let mut cells = [0u32; LOOKUP_BLOCK];
                let mut certified = [false; LOOKUP_BLOCK];
                for block in dirs.chunks(LOOKUP_BLOCK) {
                    // Three passes, each a short chain of dependent operations (a square root
                    // and two divisions; the azimuth's division and series; the integers), so
                    // that the core overlaps many directions of each; as one loop, a
                    // direction's chain is longer than the core's reorder window holds. The
                    // keys go in one array each, so that each pass runs in vector lanes. The
                    // first pass also copies x and y out for the second: a loop that reads
                    // two of each three coordinates ends in a scalar tail (the vectorizer
                    // must not read past the block's last direction), one that reads whole
                    // arrays does not.
                    for (((((zn, t), usable), x), y), &omega) in zn
                        .iter_mut()
                        .zip(&mut t)
                        .zip(&mut usable)
                        .zip(&mut xs)
                        .zip(&mut ys)
                        .zip(block)
                    {
                        let k = h.heights(omega);
                        (*zn, *t, *usable, *x, *y) = (k.zn, k.t, k.usable, omega[0], omega[1]);
                    }
                    let n = block.len();
                    for ((tt, &x), &y) in tt[..n].iter_mut().zip(&xs[..n]).zip(&ys[..n]) {
                        *tt = quarter_turns(x, y);
                    }
                    let mut all_certified = true;
                    for (i, (c, ok)) in cells[..n].iter_mut().zip(&mut certified).enumerate() {
                        let k = FastKeys {
                            zn: zn[i],
                            t: t[i],
                            tt: tt[i],
                            usable: usable[i],
                        };
                        let (cell, certain) = h.fast_cell_of_keys(k);
                        // An uncertified lane's cell may be out of range: cell 0, counted 0.
                        (*c, *ok) = (select_u32(certain, cell, 0), certain);
                        all_certified &= certain;
                    }
                    // The certified cells without a branch, then the rest (about one direction
                    // in 1e7 / (4 N)) by the exact azimuth.
                    for (&c, &ok) in cells[..n].iter().zip(&certified) {
                        counts[c as usize] += ok as u32;
                    }
                    if !all_certified {
                        for (&ok, &omega) in certified.iter().zip(block) {
                            if !ok {
                                counts[h.cell_by_exact_azimuth(omega)] += 1;
                            }
                        }
                    }
                }
            },
        )
    }

    fn cell_probabilities(&self, target: &Target) -> Result<CellProbabilities, HatboxError> {
        let d = AxialDensity::of(target, &self.name())?;
        if d.kind == AxialKind::Uniform {
            let q = 1.0 / self.npix as f64;
            return Ok(CellProbabilities {
                p: vec![q; self.npix],
                max_abs_error: f64::EPSILON * q,
                method: "closed form (equal area)",
            });
        }
        let (p, err) = self.sweep(&d);
        Ok(CellProbabilities {
            p,
            max_abs_error: err.iter().copied().fold(0.0, f64::max),
            method: "Gauss-Legendre (3 points) on slabs between vertex latitudes, exact for \
                     the polynomial integrand",
        })
    }
}

impl Healpix {
    /// The sweep under the uniform density (for tests: it must give `1 / (12 N^2)` per cell).
    #[cfg(test)]
    pub(super) fn uniform_by_sweep(&self) -> (Vec<f64>, Vec<f64>) {
        let d = AxialDensity::of(&Target::UniformSphere, "test").unwrap();
        self.sweep(&d)
    }
}
