//! Cell edges along one coordinate, with a bucket index so that finding a value's interval
//! takes a table read and a step or two, not a binary search.
//!
//! A binary search over 64 or 128 edges makes six or seven data-dependent jumps, about half of
//! them mispredicted for random directions, which costs more than the rest of a cell look-up.
//! [`SortedEdges::count_at_most`] instead reads, for the value's bucket of a uniform grid, a
//! lower bound on the answer, and steps forward over the few edges left. The answer is exactly
//! `edges.partition_point(|&e| e <= v)`: the table only says where to start, and every step
//! compares with the edges themselves.

/// Increasing edges and a bucket table over `[lo, lo + buckets / scale)`.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct SortedEdges {
    /// The edges, then one NaN: no value is `>=` it, so a step never passes the end and
    /// needs no bounds branch.
    edges: Vec<f64>,
    lo: f64,
    scale: f64,
    /// `start[b]`: the number of edges below bucket `b - 1`'s lower end, a lower bound on the
    /// answer for any value whose computed bucket is `b` (one bucket of slack for the
    /// rounding of `(v - lo) scale`).
    start: Vec<u32>,
}

impl SortedEdges {
    /// `edges` increasing (not checked here; every caller builds them so), spanning
    /// `[lo, hi]`, with `buckets` buckets (at least 1).
    pub(crate) fn new(edges: Vec<f64>, lo: f64, hi: f64, buckets: usize) -> SortedEdges {
        let buckets = buckets.max(1);
        let scale = buckets as f64 / (hi - lo);
        let start = (0..buckets)
            .map(|b| {
                let below = lo + (b as f64 - 1.0) / scale;
                edges.partition_point(|&e| e < below) as u32
            })
            .collect();
        let mut edges = edges;
        edges.push(f64::NAN);
        SortedEdges {
            edges,
            lo,
            scale,
            start,
        }
    }

    /// The number of edges `<= v`: `edges.partition_point(|&e| e <= v)` (0 for NaN).
    #[inline(always)]
    pub(crate) fn count_at_most(&self, v: f64) -> usize {
        // Saturating: NaN and values below `lo` give bucket 0, values above the last one.
        let b = (((v - self.lo) * self.scale) as usize).min(self.start.len() - 1);
        let mut k = self.start[b] as usize;
        // For random values a loop's exit is unpredictable, so the first two steps, all that
        // a fine table needs, are taken without branches; the loop is for coarse tables.
        k += (self.edges[k] <= v) as usize;
        k += (self.edges[k] <= v) as usize;
        while self.edges[k] <= v {
            k += 1;
        }
        k
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn count_at_most_is_the_partition_point_everywhere() {
        let n = 63;
        let neg_cos: Vec<f64> = (1..=n)
            .map(|j| -(std::f64::consts::PI * j as f64 / (n + 1) as f64).cos())
            .collect();
        let table = SortedEdges::new(neg_cos.clone(), -1.0, 1.0, 64 * (n + 1));
        let mut values: Vec<f64> = (0..=200_000).map(|i| -1.0 + 2.0 * i as f64 / 2e5).collect();
        for &e in &neg_cos {
            values.extend([e, e.next_up(), e.next_down()]);
        }
        values.extend([
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            -1.5,
            1.5,
            -0.0,
            1.0,
            -1.0,
        ]);
        for &v in &values {
            assert_eq!(
                table.count_at_most(v),
                neg_cos.partition_point(|&e| e <= v),
                "v = {v}"
            );
        }
        // A coarse table (many edges a bucket) is slower but as exact.
        let coarse = SortedEdges::new(neg_cos.clone(), -1.0, 1.0, 3);
        for &v in &values {
            assert_eq!(
                coarse.count_at_most(v),
                neg_cos.partition_point(|&e| e <= v)
            );
        }
    }
}
