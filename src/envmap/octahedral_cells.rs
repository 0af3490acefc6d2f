//! Exact overlaps of zone sectors with the texels of the equal-area octahedral map.
//!
//! In each of the map's eight triangles (a quadrant of `a = 2u - 1`, `b = 2v - 1`, inner
//! diamond north, folded corners south) the map is, with `A = |a|`, `B = |b|`:
//! north `r = A + B`, `z = 1 - r^2`; south `r = 2 - A - B`, `z = r^2 - 1`; and in both
//! `phi' = (pi / 4) ((B - A) / r + 1)`, the azimuth within the quadrant (Clarberg 2008, and
//! `crate::maps::EqualAreaOctahedral::forward`). So `z in [z0, z1]` is a band
//! `r0 <= r <= r1`, and `phi' in [p0, p1]` is the wedge `t0 r <= B - A <= t1 r` with
//! `t = 4 phi' / pi - 1`: both are bounded by straight lines in (a, b). The preimage of a zone
//! sector is therefore a union of at most eight convex polygons, and its overlap with a texel
//! (a square) is found exactly by clipping the square against those half-planes
//! (Sutherland and Hodgman, "Reentrant polygon clipping", CACM 17(1), 1974) and taking the
//! shoelace area. The map is equal-area, so solid angle is `4 pi` times (u, v) area.

use super::parametrization::ZoneSector;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// A half-plane `c[0] + c[1] a + c[2] b >= 0`.
type HalfPlane = [f64; 3];

fn clip(poly: &[[f64; 2]], hp: HalfPlane) -> Vec<[f64; 2]> {
    let f = |p: [f64; 2]| hp[0] + hp[1] * p[0] + hp[2] * p[1];
    let mut out = Vec::with_capacity(poly.len() + 2);
    for k in 0..poly.len() {
        let (p, q) = (poly[k], poly[(k + 1) % poly.len()]);
        let (fp, fq) = (f(p), f(q));
        if fp >= 0.0 {
            out.push(p);
        }
        if (fp >= 0.0) != (fq >= 0.0) {
            let t = fp / (fp - fq);
            out.push([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]);
        }
    }
    out
}

fn area(poly: &[[f64; 2]]) -> f64 {
    let mut s = 0.0;
    for k in 0..poly.len() {
        let (p, q) = (poly[k], poly[(k + 1) % poly.len()]);
        s += p[0] * q[1] - q[0] * p[1];
    }
    0.5 * s.abs()
}

/// The half-planes (in a, b) of the part of sector `s` in quadrant (sa, sb) and hemisphere.
fn pieces(s: &ZoneSector) -> Vec<Vec<HalfPlane>> {
    let mut out = Vec::new();
    // Quadrants: signs of (a, b) and phi as a function of phi' in [0, pi/2].
    let quadrants: [(f64, f64, f64, f64); 4] = [
        (1.0, 1.0, 0.0, 1.0),   // phi = phi'
        (-1.0, 1.0, PI, -1.0),  // phi = pi - phi'
        (-1.0, -1.0, PI, 1.0),  // phi = pi + phi'
        (1.0, -1.0, TAU, -1.0), // phi = 2 pi - phi'
    ];
    for (q, &(sa, sb, base, dir)) in quadrants.iter().enumerate() {
        let lo = (q as f64) * FRAC_PI_2;
        let (l, h) = (s.phi[0].max(lo), s.phi[1].min(lo + FRAC_PI_2));
        if h <= l {
            continue;
        }
        // phi' range
        let (p0, p1) = if dir > 0.0 {
            (l - base, h - base)
        } else {
            (base - h, base - l)
        };
        let t0 = (4.0 * p0 / PI - 1.0).clamp(-1.0, 1.0);
        let t1 = (4.0 * p1 / PI - 1.0).clamp(-1.0, 1.0);
        // In (A, B) = (sa a, sb b): a half-plane k0 + kA A + kB B >= 0 becomes
        // k0 + (kA sa) a + (kB sb) b >= 0.
        let ab = |k0: f64, ka: f64, kb: f64| [k0, ka * sa, kb * sb];
        let quadrant = [ab(0.0, 1.0, 0.0), ab(0.0, 0.0, 1.0)];
        // North: z in [max(z0, 0), z1], r = sqrt(1 - z).
        let (zn0, zn1) = (s.z[0].max(0.0), s.z[1]);
        if zn1 > zn0 {
            let (r0, r1) = ((1.0 - zn1).max(0.0).sqrt(), (1.0 - zn0).max(0.0).sqrt());
            let mut hp = quadrant.to_vec();
            hp.push(ab(-r0, 1.0, 1.0)); // A + B >= r0
            hp.push(ab(r1, -1.0, -1.0)); // A + B <= r1
            hp.push(ab(0.0, -(1.0 + t0), 1.0 - t0)); // B - A >= t0 (A + B)
            hp.push(ab(0.0, 1.0 + t1, t1 - 1.0)); // B - A <= t1 (A + B)
            out.push(hp);
        }
        // South: z in [z0, min(z1, 0)], r = sqrt(1 + z), r = 2 - A - B.
        let (zs0, zs1) = (s.z[0], s.z[1].min(0.0));
        if zs1 > zs0 {
            let (r0, r1) = ((1.0 + zs0).max(0.0).sqrt(), (1.0 + zs1).max(0.0).sqrt());
            let mut hp = quadrant.to_vec();
            hp.push(ab(2.0 - r0, -1.0, -1.0)); // 2 - A - B >= r0
            hp.push(ab(r1 - 2.0, 1.0, 1.0)); // 2 - A - B <= r1
            hp.push(ab(-2.0 * t0, t0 - 1.0, 1.0 + t0)); // B - A >= t0 (2 - A - B)
            hp.push(ab(2.0 * t1, 1.0 - t1, -(1.0 + t1))); // B - A <= t1 (2 - A - B)
            out.push(hp);
        }
    }
    out
}

/// For each texel of a W x H octahedral grid that sector `s` (phi within [0, 2 pi]) overlaps:
/// `(i, j, fraction of the texel's area inside s)`.
pub(crate) fn zone_sector_texel_overlaps(
    w: usize,
    h: usize,
    s: &ZoneSector,
) -> Vec<(usize, usize, f64)> {
    let mut acc = std::collections::BTreeMap::<(usize, usize), f64>::new();
    let square = [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]];
    let texel_area_ab = 4.0 / (w as f64 * h as f64);
    for hp in pieces(s) {
        let mut region = square.to_vec();
        for &p in &hp {
            region = clip(&region, p);
        }
        if region.len() < 3 || area(&region) == 0.0 {
            continue;
        }
        let (mut amin, mut amax, mut bmin, mut bmax) = (1.0f64, -1.0f64, 1.0f64, -1.0f64);
        for p in &region {
            amin = amin.min(p[0]);
            amax = amax.max(p[0]);
            bmin = bmin.min(p[1]);
            bmax = bmax.max(p[1]);
        }
        let idx =
            |x: f64, n: usize| (((x + 1.0) / 2.0 * n as f64).floor().max(0.0) as usize).min(n - 1);
        for j in idx(bmin, h)..=idx(bmax, h) {
            let (b0, b1) = (
                2.0 * j as f64 / h as f64 - 1.0,
                2.0 * (j + 1) as f64 / h as f64 - 1.0,
            );
            for i in idx(amin, w)..=idx(amax, w) {
                let (a0, a1) = (
                    2.0 * i as f64 / w as f64 - 1.0,
                    2.0 * (i + 1) as f64 / w as f64 - 1.0,
                );
                let mut poly = vec![[a0, b0], [a1, b0], [a1, b1], [a0, b1]];
                for &p in &hp {
                    poly = clip(&poly, p);
                    if poly.len() < 3 {
                        break;
                    }
                }
                if poly.len() >= 3 {
                    let f = area(&poly) / texel_area_ab;
                    if f > 0.0 {
                        *acc.entry((i, j)).or_insert(0.0) += f;
                    }
                }
            }
        }
    }
    acc.into_iter()
        .map(|((i, j), f)| (i, j, f.min(1.0)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sector_areas_are_exact() {
        // Solid angle = 4 pi (u, v) area: a band, a wedge, the whole sphere.
        for s in [
            ZoneSector {
                phi: [0.0, TAU],
                z: [-1.0, 1.0],
            },
            ZoneSector {
                phi: [0.3, 2.9],
                z: [-0.4, 0.7],
            },
            ZoneSector {
                phi: [4.0, 6.2],
                z: [-1.0, -0.95],
            },
            ZoneSector {
                phi: [1.0, 1.2],
                z: [0.99, 1.0],
            },
        ] {
            for (w, h) in [(16usize, 16usize), (7, 7), (1, 1), (2, 1)] {
                let uv: f64 = zone_sector_texel_overlaps(w, h, &s)
                    .iter()
                    .map(|&(_, _, f)| f / (w * h) as f64)
                    .sum();
                let got = 4.0 * PI * uv;
                assert!(
                    (got - s.solid_angle()).abs() < 1e-12,
                    "{s:?} {w}x{h}: {got} vs {}",
                    s.solid_angle()
                );
            }
        }
    }

    #[test]
    fn overlaps_agree_with_the_forward_map() {
        // The texel fractions against counting forward-mapped points of the texel.
        let s = ZoneSector {
            phi: [0.5, 2.0],
            z: [-0.3, 0.6],
        };
        let (w, h) = (8usize, 8usize);
        let exact = zone_sector_texel_overlaps(w, h, &s);
        let k = 400;
        for &(i, j, f) in &exact {
            let mut inside = 0;
            for b in 0..k {
                for a in 0..k {
                    let u = (i as f64 + (a as f64 + 0.5) / k as f64) / w as f64;
                    let v = (j as f64 + (b as f64 + 0.5) / k as f64) / h as f64;
                    let d = crate::maps::EqualAreaOctahedral::forward(u, v);
                    let mut phi = d[1].atan2(d[0]);
                    if phi < 0.0 {
                        phi += TAU;
                    }
                    if phi >= s.phi[0] && phi < s.phi[1] && d[2] >= s.z[0] && d[2] < s.z[1] {
                        inside += 1;
                    }
                }
            }
            let q = inside as f64 / (k * k) as f64;
            assert!((q - f).abs() < 1e-2, "texel ({i},{j}): {q} vs {f}");
        }
    }
}
