//! Every texel's centre direction and bounding radius, the discs that
//! [`super::quadrature::disk_texels`] tests a small disk (the sun) against.
//!
//! Texel (i, j) of a W x H grid has centre `c = F((i + 1/2) / W, (j + 1/2) / H)` (F the
//! parametrization's forward map) and radius `r = 1.1 max_p angle(c, p)` over its four corners
//! and four edge midpoints p: the 10% covers the texel's boundary between those points.
//!
//! They depend on the grid alone, while a sun-position study asks for them dozens of times of
//! the same grid (each position builds a map and takes two variances), each time for the half
//! of the sphere facing the sun: nine forward maps and eight arcsines a texel. So the discs of
//! the grids used last are kept, 32 bytes a texel (16 MB for 1024 x 512), up to
//! [`KEPT_BYTES`] and [`KEPT_GRIDS`] in all, for the life of the process; a grid too large
//! to keep is not tabled at all, and its caller takes each texel's disc as it needs it
//! ([`texel_centre`], [`texel_radius`]). A table covers the whole sphere, so a single look-up
//! of a grid takes about twice the radius work of one that tests only the texels facing the
//! disk; the second look-up repays it.

use super::parametrization::Parametrization;
use crate::geometry::{angle_between, Vec3};
use rayon::prelude::*;
use std::sync::{Arc, Mutex};

/// The most bytes of discs kept, over all grids: the three parametrizations at 1024 x 512.
const KEPT_BYTES: usize = 48 << 20;
/// The most grids kept, however small (the list is searched in turn).
const KEPT_GRIDS: usize = 16;

/// The discs of one W x H grid, row-major.
pub(crate) struct TexelDiscs {
    /// `c`, each texel's centre direction.
    pub centres: Vec<Vec3<f64>>,
    /// `r`, each texel's bounding radius (radians).
    pub radii: Vec<f64>,
    /// The largest of `radii`.
    pub max_radius: f64,
}

type Key = (Parametrization, usize, usize);

static KEPT_DISCS: Mutex<Vec<(Key, Arc<TexelDiscs>)>> = Mutex::new(Vec::new());

/// Bytes the discs of a W x H grid take.
fn bytes_of(w: usize, h: usize) -> usize {
    w.saturating_mul(h)
        .saturating_mul(std::mem::size_of::<Vec3<f64>>() + std::mem::size_of::<f64>())
}

/// The discs of the W x H grid of `param`, from the kept ones when it was used lately;
/// `None` for a grid larger than a third of [`KEPT_BYTES`].
pub(crate) fn texel_discs(param: Parametrization, w: usize, h: usize) -> Option<Arc<TexelDiscs>> {
    if bytes_of(w, h) > KEPT_BYTES / 3 {
        return None;
    }
    let key = (param, w, h);
    // A grid found moves to the back, so that the grids used least lately leave first.
    let kept = |list: &mut Vec<(Key, Arc<TexelDiscs>)>| {
        let at = list.iter().position(|(k, _)| *k == key)?;
        let entry = list.remove(at);
        let d = Arc::clone(&entry.1);
        list.push(entry);
        Some(d)
    };
    // A poisoned lock only means another thread panicked while holding it; the list of
    // finished tables it guards is still whole.
    let lock = || KEPT_DISCS.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(d) = kept(&mut lock()) {
        return Some(d);
    }
    // Built outside the lock: two threads asking at once both build, and one table is kept.
    let discs = Arc::new(build(param, w, h));
    let mut list = lock();
    if let Some(d) = kept(&mut list) {
        return Some(d);
    }
    // The grids used least lately make room.
    let mut held: usize = list.iter().map(|((_, w, h), _)| bytes_of(*w, *h)).sum();
    while (held + bytes_of(w, h) > KEPT_BYTES || list.len() >= KEPT_GRIDS) && !list.is_empty() {
        let ((_, ow, oh), _) = list.remove(0);
        held -= bytes_of(ow, oh);
    }
    list.push((key, Arc::clone(&discs)));
    Some(discs)
}

/// `c`, the centre direction of texel (i, j).
#[inline]
pub(crate) fn texel_centre(
    param: Parametrization,
    w: usize,
    h: usize,
    i: usize,
    j: usize,
) -> Vec3<f64> {
    param.forward((i as f64 + 0.5) / w as f64, (j as f64 + 0.5) / h as f64)
}

/// `r`, the bounding radius of texel (i, j) of centre `c`: 1.1 times the largest angle from `c`
/// to its four corners and four edge midpoints.
pub(crate) fn texel_radius(
    param: Parametrization,
    w: usize,
    h: usize,
    (i, j): (usize, usize),
    c: Vec3<f64>,
) -> f64 {
    let mut r: f64 = 0.0;
    for (a, b) in [
        (0.0, 0.0),
        (1.0, 0.0),
        (0.0, 1.0),
        (1.0, 1.0),
        (0.5, 0.0),
        (0.0, 0.5),
        (1.0, 0.5),
        (0.5, 1.0),
    ] {
        let u = ((i as f64 + a) / w as f64).min(1.0);
        let v = ((j as f64 + b) / h as f64).min(1.0);
        r = r.max(angle_between(c, param.forward(u, v)));
    }
    1.1 * r
}

/// The discs of every texel, a row a task.
fn build(param: Parametrization, w: usize, h: usize) -> TexelDiscs {
    let rows: Vec<(Vec<Vec3<f64>>, Vec<f64>)> = (0..h)
        .into_par_iter()
        .map(|j| {
            let centres: Vec<Vec3<f64>> = (0..w).map(|i| texel_centre(param, w, h, i, j)).collect();
            let radii = centres
                .iter()
                .enumerate()
                .map(|(i, &c)| texel_radius(param, w, h, (i, j), c))
                .collect();
            (centres, radii)
        })
        .collect();
    let mut discs = TexelDiscs {
        centres: Vec::with_capacity(w * h),
        radii: Vec::with_capacity(w * h),
        max_radius: 0.0,
    };
    for (c, r) in rows {
        discs.centres.extend(c);
        discs.radii.extend(r);
    }
    discs.max_radius = discs.radii.iter().copied().fold(0.0, f64::max);
    discs
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_grid_too_large_to_keep_is_not_tabled() {
        assert!(texel_discs(Parametrization::LatLong, 4096, 2048).is_none());
        assert!(texel_discs(Parametrization::LatLong, 1024, 512).is_some());
    }

    #[test]
    fn discs_cover_their_texels() {
        for param in Parametrization::ALL {
            let (w, h) = (16 * param.aspect(), 16);
            let d = texel_discs(param, w, h).expect("a small grid is tabled");
            assert_eq!(d.centres.len(), w * h);
            // Whether kept or built again (other tests may have pushed it out), the same.
            assert_eq!(d.radii, texel_discs(param, w, h).unwrap().radii);
            // Points well inside each texel lie within its radius of its centre.
            for j in 0..h {
                for i in 0..w {
                    let t = j * w + i;
                    assert!(d.radii[t] <= d.max_radius && d.radii[t] > 0.0);
                    for (a, b) in [(0.1, 0.1), (0.9, 0.2), (0.3, 0.95), (0.5, 0.5)] {
                        let p = param.forward((i as f64 + a) / w as f64, (j as f64 + b) / h as f64);
                        let angle = angle_between(d.centres[t], p);
                        assert!(
                            angle <= d.radii[t],
                            "{param:?} ({i}, {j}): {angle} > {}",
                            d.radii[t]
                        );
                    }
                }
            }
        }
    }
}
