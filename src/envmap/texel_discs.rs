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
//! the last [`KEPT`] grids asked for are kept (32 bytes a texel: 16 MB for 1024 x 512), and
//! a look-up culls by the largest radius of the grid before it takes any arcsine.

use super::parametrization::Parametrization;
use crate::geometry::{angle_between, Vec3};
use rayon::prelude::*;
use std::sync::{Arc, Mutex};

/// Grids whose discs are kept.
const KEPT: usize = 4;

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

/// The discs of the W x H grid of `param`, from the kept ones when it was asked for lately.
pub(crate) fn texel_discs(param: Parametrization, w: usize, h: usize) -> Arc<TexelDiscs> {
    let key = (param, w, h);
    let kept = |list: &Vec<(Key, Arc<TexelDiscs>)>| {
        list.iter()
            .find(|(k, _)| *k == key)
            .map(|(_, d)| Arc::clone(d))
    };
    // A poisoned lock only means another thread panicked while holding it; the list of
    // finished tables it guards is still whole.
    let lock = || KEPT_DISCS.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(d) = kept(&lock()) {
        return d;
    }
    // Built outside the lock: two threads asking at once both build, and one table is kept.
    let discs = Arc::new(build(param, w, h));
    let mut list = lock();
    if let Some(d) = kept(&list) {
        return d;
    }
    if list.len() == KEPT {
        list.remove(0);
    }
    list.push((key, Arc::clone(&discs)));
    discs
}

fn build(param: Parametrization, w: usize, h: usize) -> TexelDiscs {
    let (wf, hf) = (w as f64, h as f64);
    let centre = |i: usize, j: usize| param.forward((i as f64 + 0.5) / wf, (j as f64 + 0.5) / hf);
    let rows: Vec<(Vec<Vec3<f64>>, Vec<f64>)> = (0..h)
        .into_par_iter()
        .map(|j| {
            let centres: Vec<Vec3<f64>> = (0..w).map(|i| centre(i, j)).collect();
            let radii = centres
                .iter()
                .enumerate()
                .map(|(i, &c)| {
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
                        let u = ((i as f64 + a) / wf).min(1.0);
                        let v = ((j as f64 + b) / hf).min(1.0);
                        r = r.max(angle_between(c, param.forward(u, v)));
                    }
                    1.1 * r
                })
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
    fn discs_cover_their_texels() {
        for param in Parametrization::ALL {
            let (w, h) = (16 * param.aspect(), 16);
            let d = texel_discs(param, w, h);
            assert_eq!(d.centres.len(), w * h);
            // Whether kept or built again (other tests may have pushed it out), the same.
            assert_eq!(d.radii, texel_discs(param, w, h).radii);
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
