//! Cells fitted to the pooled sample, without its labels: `R` rings of equal pooled count in
//! `w = cos theta` about an axis, each cut into `S` equal sectors of `phi`, for the chi-square
//! homogeneity test ([`super::homogeneity`]).
//!
//! Fixed partitions (cube texels, HEALPix) put a narrow lobe in one or two cells and see
//! nothing of its shape; rings at the pooled sample's quantiles of `w` resolve any scale. The
//! ring edges are order statistics of the pooled `w` values, a function of the pooled multiset
//! alone, so the level is kept: under the null the labels are exchangeable given the pooled
//! sample, every relabelling sees the same cells, and the homogeneity statistic's conditional
//! law is that of a fixed table (module docs of [`super::homogeneity`]). Fitting the edges to
//! sample A alone would use the labels and break this.
//!
//! Needs every direction's `(w, phi)`; callers pass the stored marginals and skip the test
//! when a sample had more directions than were kept.

/// Cell counts of samples A and B on `rings x sectors` cells fitted to their pooled `w`
/// (ascending or not) and `phi / 2 pi` in [0, 1). Cells are numbered ring by ring from the
/// largest `w` (the axis) outwards, sector by sector.
pub fn pooled_ring_counts(
    a: (&[f64], &[f64]),
    b: (&[f64], &[f64]),
    rings: usize,
    sectors: usize,
) -> (Vec<u64>, Vec<u64>) {
    let (rings, sectors) = (rings.max(1), sectors.max(1));
    let mut pooled: Vec<f64> = a.0.iter().chain(b.0).copied().collect();
    pooled.sort_unstable_by(|x, y| y.total_cmp(x));
    let n = pooled.len();
    // Descending edges: ring j holds w in (edge_j, edge_{j-1}].
    let edges: Vec<f64> = (1..rings)
        .map(|j| pooled[(j * n / rings).min(n.saturating_sub(1))])
        .collect();
    let cell = |w: f64, phi: f64| {
        // The edges are descending: the ring is the number of edges at or above w.
        let ring = edges.partition_point(|&e| e >= w).min(rings - 1);
        let sector = ((phi * sectors as f64) as usize).min(sectors - 1);
        ring * sectors + sector
    };
    let counts = |(w, phi): (&[f64], &[f64])| {
        let mut c = vec![0u64; rings * sectors];
        for (&w, &p) in w.iter().zip(phi) {
            c[cell(w, p)] += 1;
        }
        c
    };
    (counts(a), counts(b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rings_hold_equal_pooled_counts() {
        // 400 distinct w values split between A and B: 4 rings of 100 pooled values each.
        let w: Vec<f64> = (0..400).map(|i| 1.0 - i as f64 / 400.0).collect();
        let phi: Vec<f64> = (0..400).map(|i| (i % 7) as f64 / 7.0).collect();
        let (a, b) = pooled_ring_counts((&w[..150], &phi[..150]), (&w[150..], &phi[150..]), 4, 1);
        let pooled: Vec<u64> = a.iter().zip(&b).map(|(x, y)| x + y).collect();
        assert_eq!(pooled, vec![100, 100, 100, 100]);
        // A holds the 150 largest w: rings 0 and half of ring 1.
        assert_eq!(a, vec![100, 50, 0, 0]);
        let (a, _) = pooled_ring_counts((&w, &phi), (&[], &[]), 2, 7);
        assert_eq!(a.iter().sum::<u64>(), 400);
        assert_eq!(a.len(), 14);
    }
}
