//! A piecewise-constant distribution over the W x H texels of the unit square.
//!
//! Texel (i, j) has weight `w_ij >= 0`; its probability is `w_ij / S` with `S = sum w`, and the
//! density on [0,1)^2 is `pdf_uv = W H w_ij / S` on the texel. Sampling is by rows then
//! columns (the marginal of rows `S_j / S`, then the conditional `w_ij / S_j`), as in pbrt's
//! `PiecewiseConstant2D` (Pharr, Jakob, Humphreys, PBR 4th ed., sec. A.5.2), each step either
//! by binary search over f64 prefix sums or by an alias table (see [`super::alias`]). The
//! uniform used for a step is remapped into [0, 1) and reused as the offset within the texel,
//! so a sample costs two uniforms.
//!
//! Precision: weights, prefix sums, row sums and the total are f64. The pdf is computed from
//! the stored weight (`w_ij * (W H / S)`), not from differences of prefix sums, so it keeps
//! full relative precision for dim texels beside bright ones. What binary search really draws
//! is the difference of two rounded prefix sums, which differs from `w_ij` by at most about
//! `2 eps S_j` (`eps = 2^-53`): negligible unless a row spans more than ~1e10 in dynamic range.
//!
//! Rows or columns of zero weight are never drawn: binary search skips entries whose prefix
//! sum does not grow, and the alias table gives them threshold 0.

use super::alias::{self, AliasEntry};
use crate::error::HatboxError;
use rayon::prelude::*;

/// How each discrete step (row, then column) is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SamplingMethod {
    /// Binary search over prefix sums: O(log W + log H), the textbook method.
    BinarySearch,
    /// Walker/Vose alias tables: O(1), two table reads a step.
    Alias,
}

impl SamplingMethod {
    /// `"binary-search"` or `"alias"`, as reports and sampler names use them.
    pub fn name(self) -> &'static str {
        match self {
            SamplingMethod::BinarySearch => "binary-search",
            SamplingMethod::Alias => "alias",
        }
    }
}

/// A sample of the square: its texel, its point, and the density there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample2D {
    /// The texel's column.
    pub i: usize,
    /// The texel's row.
    pub j: usize,
    /// The point, inside texel (i, j): `floor(u W) = i`, `floor(v H) = j`.
    pub u: f64,
    /// See `u`.
    pub v: f64,
    /// `W H w_ij / S`.
    pub pdf_uv: f64,
}

#[derive(Clone, Debug)]
enum Tables {
    BinarySearch {
        /// Row-major texel weights.
        weights: Vec<f64>,
        /// `H + 1` prefix sums of row sums.
        marginal_cdf: Vec<f64>,
        /// `H` rows of `W + 1` prefix sums.
        conditional_cdf: Vec<f64>,
    },
    Alias {
        marginal: Vec<AliasEntry>,
        /// `H` rows of `W` entries, each with its texel's weight.
        conditional: Vec<AliasEntry>,
    },
}

/// `(i, j, weight)` of a weight that is NaN, infinite or negative.
type BadWeight = (usize, usize, f64);

/// The texel distribution.
#[derive(Clone, Debug)]
pub struct PiecewiseConstant2D {
    width: usize,
    height: usize,
    row_sums: Vec<f64>,
    total: f64,
    pdf_scale: f64,
    method: SamplingMethod,
    tables: Tables,
}

impl PiecewiseConstant2D {
    /// Builds the distribution of `weight(i, j)` over a W x H grid (rows in parallel).
    ///
    /// Errors, never panics: a zero size; a weight that is NaN, infinite or negative (naming
    /// the first such texel, row-major: smallest j, then smallest i); all weights zero; or a
    /// total that overflows f64.
    pub fn new(
        width: usize,
        height: usize,
        weight: impl Fn(usize, usize) -> f64 + Sync,
        method: SamplingMethod,
    ) -> Result<PiecewiseConstant2D, HatboxError> {
        if width == 0 || height == 0 || width > u32::MAX as usize || height > u32::MAX as usize {
            return Err(HatboxError::Invalid(format!(
                "distribution size {width}x{height}: expected 1 to 2^32-1 texels a side"
            )));
        }
        let n = width.checked_mul(height).ok_or_else(|| {
            HatboxError::Invalid(format!("distribution size {width}x{height} overflows"))
        })?;
        let check = |j: usize, i: usize, x: f64, bad: &mut Option<BadWeight>| {
            if bad.is_none() && !(x.is_finite() && x >= 0.0) {
                *bad = Some((i, j, x));
            }
        };
        let (row_sums, tables, first_bad) = match method {
            SamplingMethod::BinarySearch => {
                let mut weights = vec![0.0f64; n];
                let mut conditional_cdf = vec![0.0f64; (width + 1) * height];
                let rows: Vec<(f64, Option<BadWeight>)> = conditional_cdf
                    .par_chunks_mut(width + 1)
                    .zip(weights.par_chunks_mut(width))
                    .enumerate()
                    .map(|(j, (cdf, row))| {
                        let (mut acc, mut bad) = (0.0, None);
                        cdf[0] = 0.0;
                        for (i, (c, w)) in cdf[1..].iter_mut().zip(row.iter_mut()).enumerate() {
                            let x = weight(i, j);
                            check(j, i, x, &mut bad);
                            *w = x;
                            acc += x;
                            *c = acc;
                        }
                        (acc, bad)
                    })
                    .collect();
                let first_bad = rows.iter().find_map(|r| r.1);
                let row_sums: Vec<f64> = rows.into_iter().map(|r| r.0).collect();
                let mut marginal_cdf = Vec::with_capacity(height + 1);
                let mut acc = 0.0;
                marginal_cdf.push(0.0);
                for &s in &row_sums {
                    acc += s;
                    marginal_cdf.push(acc);
                }
                let tables = Tables::BinarySearch {
                    weights,
                    marginal_cdf,
                    conditional_cdf,
                };
                (row_sums, tables, first_bad)
            }
            SamplingMethod::Alias => {
                let mut conditional = vec![AliasEntry::default(); n];
                let rows: Vec<(f64, Option<BadWeight>)> = conditional
                    .par_chunks_mut(width)
                    .enumerate()
                    .map_init(
                        || (Vec::with_capacity(width), Vec::with_capacity(width)),
                        |(small, large), (j, row)| {
                            let mut bad = None;
                            for (i, e) in row.iter_mut().enumerate() {
                                e.weight = weight(i, j);
                                check(j, i, e.weight, &mut bad);
                            }
                            let s: f64 = row.iter().map(|e| e.weight).sum();
                            if bad.is_none() && s > 0.0 && s.is_finite() {
                                alias::build_entries(row, small, large);
                            }
                            (s, bad)
                        },
                    )
                    .collect();
                let first_bad = rows.iter().find_map(|r| r.1);
                let row_sums: Vec<f64> = rows.into_iter().map(|r| r.0).collect();
                let mut marginal: Vec<AliasEntry> = row_sums
                    .iter()
                    .map(|&weight| AliasEntry {
                        weight,
                        ..Default::default()
                    })
                    .collect();
                let total: f64 = row_sums.iter().sum();
                if first_bad.is_none() && total > 0.0 && total.is_finite() {
                    alias::build_entries(&mut marginal, &mut Vec::new(), &mut Vec::new());
                }
                (
                    row_sums,
                    Tables::Alias {
                        marginal,
                        conditional,
                    },
                    first_bad,
                )
            }
        };
        if let Some((i, j, x)) = first_bad {
            return Err(HatboxError::Invalid(format!(
                "texel (i={i}, j={j}) has weight {x}; expected a finite weight >= 0"
            )));
        }
        let total: f64 = match &tables {
            Tables::BinarySearch { marginal_cdf, .. } => marginal_cdf[height],
            Tables::Alias { .. } => row_sums.iter().sum(),
        };
        if total == 0.0 {
            return Err(HatboxError::Invalid(format!(
                "every one of the {width}x{height} weights is zero; expected some weight > 0"
            )));
        }
        if !total.is_finite() {
            return Err(HatboxError::Invalid(format!(
                "the {width}x{height} weights sum to {total}; expected a finite total (rescale the map)"
            )));
        }
        Ok(PiecewiseConstant2D {
            width,
            height,
            row_sums,
            total,
            pdf_scale: (width as f64 * height as f64) / total,
            method,
            tables,
        })
    }

    /// W, texels a row.
    pub fn width(&self) -> usize {
        self.width
    }
    /// H, rows.
    pub fn height(&self) -> usize {
        self.height
    }
    /// How a draw finds its texel.
    pub fn method(&self) -> SamplingMethod {
        self.method
    }
    /// `S = sum w`.
    pub fn total(&self) -> f64 {
        self.total
    }
    /// `w_ij`, the weight of texel (i, j) as given.
    #[inline(always)]
    pub fn weight(&self, i: usize, j: usize) -> f64 {
        let k = j * self.width + i;
        match &self.tables {
            Tables::BinarySearch { weights, .. } => weights[k],
            Tables::Alias { conditional, .. } => conditional[k].weight,
        }
    }
    /// `sum_i w_ij`, the weight of row j (the marginal over rows, unnormalized).
    pub fn row_sum(&self, j: usize) -> f64 {
        self.row_sums[j]
    }

    /// Bytes held (weights and tables), for the memory figures.
    pub(crate) fn heap_bytes(&self) -> usize {
        let t = match &self.tables {
            Tables::BinarySearch {
                weights,
                marginal_cdf,
                conditional_cdf,
            } => 8 * (weights.len() + marginal_cdf.len() + conditional_cdf.len()),
            Tables::Alias {
                marginal,
                conditional,
            } => std::mem::size_of::<AliasEntry>() * (marginal.len() + conditional.len()),
        };
        8 * self.row_sums.len() + t
    }

    /// The probability of texel (i, j), `w_ij / S`.
    #[inline]
    pub fn texel_probability(&self, i: usize, j: usize) -> f64 {
        self.weight(i, j) / self.total
    }

    /// The density on the square in texel (i, j), `W H w_ij / S`.
    #[inline(always)]
    pub fn pdf_texel(&self, i: usize, j: usize) -> f64 {
        self.weight(i, j) * self.pdf_scale
    }

    /// The density at any point of the square (0 outside [0, 1)^2 is not needed: points are
    /// clamped onto the grid, as the maps' inverses clamp).
    #[inline]
    pub fn pdf_uv(&self, u: f64, v: f64) -> f64 {
        let (i, j) = super::Parametrization::texel_of_uv(self.width, self.height, u, v);
        self.pdf_texel(i, j)
    }

    /// A point of the square drawn from the distribution with two uniforms in [0, 1).
    #[inline]
    pub fn sample(&self, xi: [f64; 2]) -> Sample2D {
        let (w, h) = (self.width, self.height);
        let (i, j, fu, fv, wij) = match &self.tables {
            Tables::BinarySearch {
                weights,
                marginal_cdf,
                conditional_cdf,
            } => {
                let (j, fv) = search(marginal_cdf, xi[0] * self.total, &self.row_sums);
                let row = &conditional_cdf[j * (w + 1)..(j + 1) * (w + 1)];
                let wrow = &weights[j * w..(j + 1) * w];
                let (i, fu) = search(row, xi[1] * row[w], wrow);
                (i, j, fu, fv, wrow[i])
            }
            Tables::Alias {
                marginal,
                conditional,
            } => {
                let (j, _, fv) = alias::sample_from(marginal, xi[0]);
                let (i, wij, fu) = alias::sample_from(&conditional[j * w..(j + 1) * w], xi[1]);
                (i, j, fu, fv, wij)
            }
        };
        Sample2D {
            i,
            j,
            u: point_in_cell(i, w, fu),
            v: point_in_cell(j, h, fv),
            pdf_uv: wij * self.pdf_scale,
        }
    }
}

/// The entry k of prefix sums `cdf` (length n + 1) with `cdf[k] <= x < cdf[k + 1]`, and the
/// remapped uniform `(x - cdf[k]) / w_k`. Entries of zero weight (where the sum does not grow)
/// are never chosen; an `x` that rounded up to the total falls back to the last positive entry.
#[inline(always)]
fn search(cdf: &[f64], x: f64, weights: &[f64]) -> (usize, f64) {
    let n = cdf.len() - 1;
    let mut k = cdf[1..].partition_point(|&c| c <= x);
    if k >= n {
        k = weights.iter().rposition(|&w| w > 0.0).unwrap_or(0);
    }
    let wk = cdf[k + 1] - cdf[k];
    let f = if wk > 0.0 { (x - cdf[k]) / wk } else { 0.5 };
    (k, alias::below_one(f))
}

/// The coordinate `(k + f) / n` for `f` in [0, 1), nudged by an ulp where rounding would put
/// it outside cell k, so that `floor(t n) = k` holds for the returned `t`.
#[inline(always)]
pub(crate) fn point_in_cell(k: usize, n: usize, f: f64) -> f64 {
    let nf = n as f64;
    let mut t = (k as f64 + f) / nf;
    // At most a step or two: the quotient is within an ulp or so of the cell.
    for _ in 0..4 {
        let c = (t * nf) as usize;
        if c > k {
            t = f64::from_bits(t.to_bits() - 1);
        } else if c < k {
            t = f64::from_bits(t.to_bits() + 1);
        } else {
            break;
        }
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn point_in_cell_stays_in_its_cell() {
        for n in [1usize, 3, 7, 1000, 8192] {
            for k in [0, n / 2, n - 1] {
                for f in [0.0, 0.5, 1.0 - f64::EPSILON / 2.0] {
                    let t = point_in_cell(k, n, f);
                    assert_eq!((t * n as f64) as usize, k, "n={n} k={k} f={f}");
                    assert!((0.0..1.0).contains(&t));
                }
            }
        }
    }
}
