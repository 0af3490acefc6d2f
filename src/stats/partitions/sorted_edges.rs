//! Cell edges along one coordinate, with a bucket index so that finding a value's interval
//! takes two table reads and one or two comparisons, not a binary search.
//!
//! A binary search over 64 or 128 edges makes six or seven data-dependent jumps, about half of
//! them mispredicted for random directions, which costs more than the rest of a cell look-up.
//! [`SortedEdges::count_at_most`] instead computes the value's bucket of a uniform grid, reads
//! the number of edges in the buckets before it and the first two edges from there on, and
//! compares the value with those two. The answer is exactly
//! `edges.partition_point(|&e| e <= v)`:
//!
//! - the bucket `bucket(v)` is a monotone function of `v` (a rounded subtraction and
//!   multiplication, then a clamp and a truncation), so an edge in an earlier bucket than
//!   `v`'s is below `v`, and one in a later bucket is above it;
//! - the table is built by the same `bucket` as the look-up, so `below[b]`, the number of
//!   edges whose bucket is before `b`, counts the edges `<= v` up to `v`'s bucket, and only
//!   the edges in `v`'s own bucket remain to be compared with `v`;
//! - where no bucket holds more than one edge (the grids the partitions build when they can,
//!   [`SortedEdges::sparse`]), the one edge stored with the bucket is all there is to compare
//!   ([`SparseEdges`]: two reads, one comparison); with two, the two stored edges; a coarser
//!   grid steps on through the edges after them.
//!
//! The reads depend on the bucket only, not on one another, so a look-up is one load's latency
//! after the bucket, where stepping through the edges from a table's start was a chain of
//! loads; and the bucket can be computed ahead, in vector lanes ([`SortedEdges::bucket`]).

use crate::fastmath::truncate_clamped;

/// Increasing edges and a bucket table over `[lo, lo + buckets / scale)`.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct SortedEdges {
    /// The edges, then one NaN: no value is `>=` it, so a step never passes the end and
    /// needs no bounds branch.
    edges: Vec<f64>,
    lo: f64,
    scale: f64,
    /// `below[b]`: the number of edges whose bucket is before `b`.
    below: Vec<u32>,
    /// `next[b]`: the two edges from index `below[b]` on (NaN past the last).
    next: Vec<[f64; 2]>,
    /// Whether some bucket holds more than two edges, so that a look-up may need to step on.
    crowded: bool,
    /// `first[b] = next[b][0]`, when no bucket holds more than one edge (else empty): the one
    /// edge a look-up then compares with.
    first: Vec<f64>,
}

impl SortedEdges {
    /// `edges` increasing (not checked here; every caller builds them so), spanning
    /// `[lo, hi]`, with the fewest buckets (a power of two, at most `max_buckets`) that hold
    /// no more than one edge each, so that a look-up reads one edge: a small table stays in
    /// the L1 cache beside the rest of a look-up's data. If even `max_buckets` is too coarse
    /// for that, the table has `max_buckets`, and a look-up compares two edges and may step
    /// on.
    pub(crate) fn new(edges: Vec<f64>, lo: f64, hi: f64, max_buckets: usize) -> SortedEdges {
        let max_buckets = max_buckets.max(1);
        let mut buckets = (edges.len() + 1).next_power_of_two().min(max_buckets);
        loop {
            let table = SortedEdges::with_buckets(&edges, lo, hi, buckets);
            if table.sparse() || buckets == max_buckets {
                return table;
            }
            buckets = (2 * buckets).min(max_buckets);
        }
    }

    /// The table of `edges` with `buckets` buckets (at least 1).
    fn with_buckets(edges: &[f64], lo: f64, hi: f64, buckets: usize) -> SortedEdges {
        let mut table = SortedEdges {
            edges: edges.to_vec(),
            lo,
            scale: buckets as f64 / (hi - lo),
            below: vec![0; buckets],
            next: Vec::new(),
            crowded: false,
            first: Vec::new(),
        };
        let mut in_bucket = vec![0u32; buckets];
        for &e in edges {
            in_bucket[table.bucket(e)] += 1;
        }
        table.crowded = in_bucket.iter().any(|&m| m > 2);
        let sparse = in_bucket.iter().all(|&m| m <= 1);
        let mut below = 0;
        for (b, m) in table.below.iter_mut().zip(&in_bucket) {
            *b = below;
            below += m;
        }
        table.edges.extend([f64::NAN; 2]);
        table.next = table
            .below
            .iter()
            .map(|&k| [table.edges[k as usize], table.edges[k as usize + 1]])
            .collect();
        // One sentinel stays: a step stops at it.
        table.edges.pop();
        if sparse {
            table.first = table.next.iter().map(|&[e0, _]| e0).collect();
        }
        table
    }

    /// The bucket of `v`: `floor((v - lo) scale)` clamped to the table (NaN and values below
    /// `lo` give 0). Branch-free, so that a block of them vectorizes; monotone in `v`.
    #[inline(always)]
    pub(crate) fn bucket(&self, v: f64) -> usize {
        truncate_clamped((v - self.lo) * self.scale, self.below.len() - 1)
    }

    /// The number of edges `<= v`: `edges.partition_point(|&e| e <= v)` (0 for NaN).
    #[inline(always)]
    pub(crate) fn count_at_most(&self, v: f64) -> usize {
        self.count_in_bucket(self.bucket(v), v)
    }

    /// [`SortedEdges::count_at_most`] for a `v` whose [`SortedEdges::bucket`] is `b`.
    #[inline(always)]
    pub(crate) fn count_in_bucket(&self, b: usize, v: f64) -> usize {
        let [e0, e1] = self.next[b];
        let mut k = self.below[b] as usize + (e0 <= v) as usize + (e1 <= v) as usize;
        // Only a coarse table (loop-invariant, so predicted) can hold a third edge `<= v`.
        if self.crowded && e1 <= v {
            while self.edges[k] <= v {
                k += 1;
            }
        }
        k
    }

    /// Whether no bucket holds more than one edge, so that [`SortedEdges::sparse_view`] can
    /// look values up.
    #[inline(always)]
    pub(crate) fn sparse(&self) -> bool {
        !self.first.is_empty()
    }

    /// The arrays a look-up in a [`SortedEdges::sparse`] table reads, as slices (`None` for
    /// another table): a loop over a block keeps the slices in registers instead of reading
    /// them from `self` for every direction.
    #[inline(always)]
    pub(crate) fn sparse_view(&self) -> Option<SparseEdges<'_>> {
        debug_assert!(self.first.is_empty() || self.first.len() == self.below.len());
        self.sparse().then_some(SparseEdges {
            below: &self.below,
            first: &self.first,
        })
    }
}

/// The bucket arrays of a [`SortedEdges`] that holds at most one edge a bucket.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SparseEdges<'a> {
    below: &'a [u32],
    /// As long as `below` ([`SortedEdges::with_buckets`] makes one entry of each a bucket).
    first: &'a [f64],
}

impl SparseEdges<'_> {
    /// [`SortedEdges::count_in_bucket`] without a branch: the bucket is clamped into the
    /// table, both arrays are read unchecked at it, and one edge is compared (the bucket's
    /// own, if it has one; else the next one, which is above every value of the bucket).
    #[inline(always)]
    pub(crate) fn count_in_bucket(&self, b: u32, v: f64) -> u32 {
        let b = (b as usize).min(self.below.len() - 1);
        // SAFETY: `b < below.len() == first.len()` (the clamp above; `with_buckets` builds
        // both arrays with one entry a bucket and at least one bucket).
        let (below, e0) = unsafe { (*self.below.get_unchecked(b), *self.first.get_unchecked(b)) };
        below + (e0 <= v) as u32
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
        assert!(
            table.below.len() < 64 * (n + 1),
            "the fewest buckets that do"
        );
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
            let want = neg_cos.partition_point(|&e| e <= v);
            assert_eq!(table.count_at_most(v), want, "v = {v}");
            let b = table.bucket(v) as u32;
            assert_eq!(
                table.sparse_view().expect("sparse").count_in_bucket(b, v) as usize,
                want,
                "v = {v}"
            );
        }
        // The fine table needs no steps past its one stored edge; a coarse table (many
        // edges a bucket) does, and is as exact.
        assert!(table.sparse() && !table.crowded);
        let coarse = SortedEdges::new(neg_cos.clone(), -1.0, 1.0, 3);
        assert!(coarse.crowded && !coarse.sparse() && coarse.sparse_view().is_none());
        for &v in &values {
            assert_eq!(
                coarse.count_at_most(v),
                neg_cos.partition_point(|&e| e <= v)
            );
        }
    }
}
