//! The nearest points of a fixed set to a query point: a k-d tree.
//!
//! The points are stored in the tree's order: each node is the middle of
//! its range, the median of the range along the axis of its depth (the
//! axes in turn), the smaller coordinates before it, down to ranges of at
//! most [`LEAF`] points, which are scanned. A query descends to
//! its own side of each node first and visits the far side only when the
//! splitting plane is no farther than the worst of the points kept (the
//! squared gap to the plane bounds the squared distance of every point
//! beyond it). The `k` points returned are the `k` smallest by `(squared
//! distance, id)`, so the first of equal distances in the order of the
//! ids, with the distances of a scan of every point bit for bit (the
//! squared differences summed first coordinate to last).

/// A k-d tree over points of `R^dim`, each with its id.
#[derive(Debug)]
pub(crate) struct KdTree {
    dim: usize,
    /// The points' coordinates, `dim` per point, in the tree's order.
    coords: Vec<f64>,
    /// The id of each point, in the tree's order.
    ids: Vec<usize>,
}

/// The points of a leaf: a range this short is scanned, not split.
const LEAF: usize = 8;

/// The squared Euclidean distance, summed first coordinate to last.
fn squared_distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

impl KdTree {
    /// The tree of the points whose coordinates are `points`, `dim` per
    /// point (`dim > 0`, none NaN), point `i` with id `i`.
    pub(crate) fn new(dim: usize, points: &[f64]) -> KdTree {
        let mut ids: Vec<usize> = (0..points.len() / dim).collect();
        let mut keyed = Vec::with_capacity(ids.len());
        Self::build(dim, points, &mut ids, 0, &mut keyed);
        let mut coords = Vec::with_capacity(points.len());
        for &i in &ids {
            coords.extend_from_slice(&points[i * dim..(i + 1) * dim]);
        }
        KdTree { dim, coords, ids }
    }

    /// Orders `ids` (the points of a subtree at `depth`): the median along
    /// the depth's axis in the middle, the smaller coordinates before it
    /// (`keyed` a buffer for the coordinates along the axis).
    fn build(
        dim: usize,
        points: &[f64],
        ids: &mut [usize],
        depth: usize,
        keyed: &mut Vec<(f64, usize)>,
    ) {
        if ids.len() <= LEAF {
            return;
        }
        let axis = depth % dim;
        keyed.clear();
        keyed.extend(ids.iter().map(|&i| (points[i * dim + axis], i)));
        let mid = ids.len() / 2;
        keyed.select_nth_unstable_by(mid, |a, b| a.0.total_cmp(&b.0));
        for (id, &(_, i)) in ids.iter_mut().zip(keyed.iter()) {
            *id = i;
        }
        let (left, right) = ids.split_at_mut(mid);
        Self::build(dim, points, left, depth + 1, keyed);
        Self::build(dim, points, &mut right[1..], depth + 1, keyed);
    }

    /// The `k` points nearest to `q`, `(squared distance, id)`, nearest
    /// first (equal distances by id).
    pub(crate) fn nearest(&self, q: &[f64], k: usize) -> Vec<(f64, usize)> {
        let mut best = Vec::with_capacity(k + 1);
        if k > 0 {
            self.search(q, k, (0, self.ids.len()), 0, &mut best);
        }
        best
    }

    /// The search of the subtree `range` at `depth`, keeping the `k`
    /// smallest `(distance, id)` in `best`, sorted.
    fn search(
        &self,
        q: &[f64],
        k: usize,
        (lo, hi): (usize, usize),
        depth: usize,
        best: &mut Vec<(f64, usize)>,
    ) {
        let mut keep = |i: usize| {
            let p = &self.coords[i * self.dim..(i + 1) * self.dim];
            let entry = (squared_distance(p, q), self.ids[i]);
            let before =
                |a: &(f64, usize), b: &(f64, usize)| a.0 < b.0 || (a.0 == b.0 && a.1 < b.1);
            if best.len() < k || best.last().is_some_and(|w| before(&entry, w)) {
                let at = best.partition_point(|e| before(e, &entry));
                best.insert(at, entry);
                best.truncate(k);
            }
        };
        if hi - lo <= LEAF {
            (lo..hi).for_each(keep);
            return;
        }
        let mid = lo + (hi - lo) / 2;
        keep(mid);
        let p = &self.coords[mid * self.dim..(mid + 1) * self.dim];
        let axis = depth % self.dim;
        let off = q[axis] - p[axis];
        let (near, far) = if off < 0.0 {
            ((lo, mid), (mid + 1, hi))
        } else {
            ((mid + 1, hi), (lo, mid))
        };
        self.search(q, k, near, depth + 1, best);
        if best.len() < k || best.last().is_some_and(|w| off * off <= w.0) {
            self.search(q, k, far, depth + 1, best);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The `k` smallest `(distance, id)` of a scan of every point.
    fn scan(dim: usize, points: &[f64], q: &[f64], k: usize) -> Vec<(f64, usize)> {
        let mut all: Vec<(f64, usize)> = points
            .chunks(dim)
            .enumerate()
            .map(|(i, p)| (squared_distance(p, q), i))
            .collect();
        all.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        all.truncate(k);
        all
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// The tree's nearest points are the scan's, bit for bit, on
        /// random point sets (coordinates on a coarse grid, so that equal
        /// coordinates and equal distances occur) and queries, one of
        /// them a point of the set.
        #[test]
        fn the_tree_finds_the_nearest_points_of_the_scan(
            dim in 1usize..6,
            raw in prop::collection::vec(-4i32..=4, 0..1000),
            q in prop::collection::vec(-5.0..5.0f64, 5),
            k in 0usize..5,
        ) {
            let len = raw.len() / dim * dim;
            let points: Vec<f64> = raw[..len].iter().map(|&c| f64::from(c) / 2.0).collect();
            let q = &q[..dim];
            let tree = KdTree::new(dim, &points);
            prop_assert_eq!(tree.nearest(q, k), scan(dim, &points, q, k));
            if len > 0 {
                let p = &points[..dim];
                prop_assert_eq!(tree.nearest(p, k), scan(dim, &points, p, k));
            }
        }
    }
}
