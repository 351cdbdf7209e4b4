//! Linear subspaces of `Q^n`, kept in reduced row echelon form.
//!
//! A subspace `U` of `Q^n` is stored by its reduced row echelon basis and
//! its pivot columns; membership, coordinates, sums `U + W` and
//! intersections `U ∩ W` are exact. The series, the centre, subalgebras,
//! ideals and quotients of a Lie algebra are all subspaces of its
//! coefficient space.
//!
//! # Examples
//!
//! ```
//! use lie_core::{Rational, Subspace};
//!
//! let q = |n: i64| Rational::from(n);
//! let u = Subspace::span(3, &[vec![q(1), q(1), q(0)], vec![q(2), q(2), q(0)]]);
//! assert_eq!(u.dim(), 1);
//! assert!(u.contains(&[q(-3), q(-3), q(0)]));
//! let w = Subspace::span(3, &[vec![q(0), q(1), q(0)], vec![q(1), q(0), q(1)]]);
//! assert_eq!(u.intersection(&w).dim(), 0);
//! assert_eq!(u.sum(&w).dim(), 3);
//! ```

use std::collections::BTreeMap;

use crate::Rational;

/// A sparse vector of `Q^n`: its non-zero entries `(index, value)`, in
/// increasing index.
pub type SparseVector = Vec<(usize, Rational)>;

/// A linear subspace of `Q^n`, kept as the reduced row echelon basis.
///
/// The basis rows are stored sparsely (their non-zero entries only), so a
/// subspace spanned by a few coordinate-like vectors of a large space costs
/// what its entries cost: the series and the centre of a graded algebra of
/// a few hundred dimensions are sub-second jobs.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Subspace {
    n: usize,
    /// The echelon rows, each with its pivot first (value 1) and zeros at
    /// every other pivot column.
    rows: Vec<SparseVector>,
    /// The pivot column of each row, increasing.
    pivots: Vec<usize>,
}

impl Subspace {
    /// The span of `vectors` in `Q^n`.
    pub fn span(n: usize, vectors: &[Vec<Rational>]) -> Subspace {
        Subspace::span_sparse(n, vectors.iter().map(|v| sparse(v)).collect())
    }

    /// The span of sparse vectors (non-zero entries `(index, value)`, any
    /// order, repeated indices summed) in `Q^n`.
    ///
    /// Each vector is reduced against the echelon rows found so far, in
    /// increasing column, and a non-zero remainder becomes a new row; a
    /// final back substitution makes the form reduced. The cost is that of
    /// the entries touched, not `n` per vector.
    ///
    /// # Examples
    ///
    /// ```
    /// use lie_core::{Rational, Subspace};
    ///
    /// let one = Rational::from(1);
    /// let u = Subspace::span_sparse(1000, vec![vec![(7, one.clone()), (999, one.clone())], vec![(999, one)]]);
    /// assert_eq!(u.dim(), 2);
    /// assert_eq!(u.pivots(), &[7, 999]);
    /// ```
    pub fn span_sparse(n: usize, vectors: Vec<SparseVector>) -> Subspace {
        // Echelon rows by pivot; not yet reduced above their pivots.
        let mut echelon: BTreeMap<usize, SparseVector> = BTreeMap::new();
        for v in vectors {
            let mut acc = accumulate(v.into_iter());
            let mut cursor = 0;
            while let Some((&c, _)) = acc.range(cursor..).next() {
                cursor = c + 1;
                if let Some(row) = echelon.get(&c) {
                    let f = acc.remove(&c).expect("present");
                    for (k, y) in &row[1..] {
                        add_to(&mut acc, *k, &-&(&f * y));
                    }
                }
            }
            let Some((&p, lead)) = acc.iter().next() else {
                continue;
            };
            let inv = lead.recip().expect("non-zero leading entry");
            let row: SparseVector = acc.into_iter().map(|(k, x)| (k, &x * &inv)).collect();
            echelon.insert(p, row);
        }
        // Back substitution, from the last pivot up: the rows below are
        // already reduced, so one pass over a row's entries clears every
        // pivot column but its own.
        let pivots: Vec<usize> = echelon.keys().copied().collect();
        let mut done: BTreeMap<usize, SparseVector> = BTreeMap::new();
        for &p in pivots.iter().rev() {
            let row = echelon.remove(&p).expect("present");
            let mut acc: BTreeMap<usize, Rational> = BTreeMap::new();
            for (k, x) in row {
                // `lower` starts with its pivot `k` (value 1): subtracting
                // `x * lower` clears the entry at `k`.
                match done.get(&k) {
                    Some(lower) => {
                        for (j, y) in &lower[1..] {
                            add_to(&mut acc, *j, &-&(&x * y));
                        }
                    }
                    None => add_to(&mut acc, k, &x),
                }
            }
            done.insert(p, acc.into_iter().filter(|(_, x)| !x.is_zero()).collect());
        }
        Subspace {
            n,
            rows: done.into_values().collect(),
            pivots,
        }
    }

    /// The zero subspace of `Q^n`.
    pub fn zero(n: usize) -> Subspace {
        Subspace {
            n,
            rows: Vec::new(),
            pivots: Vec::new(),
        }
    }

    /// All of `Q^n`.
    pub fn full(n: usize) -> Subspace {
        Subspace::coordinate(n, &(0..n).collect::<Vec<_>>())
    }

    /// The span of the standard basis vectors with the given indices.
    pub fn coordinate(n: usize, indices: &[usize]) -> Subspace {
        let mut pivots: Vec<usize> = indices.iter().copied().filter(|&i| i < n).collect();
        pivots.sort_unstable();
        pivots.dedup();
        Subspace {
            n,
            rows: pivots.iter().map(|&i| vec![(i, Rational::ONE)]).collect(),
            pivots,
        }
    }

    /// The dimension `n` of the ambient space.
    pub fn ambient_dim(&self) -> usize {
        self.n
    }

    /// The dimension of the subspace.
    pub fn dim(&self) -> usize {
        self.rows.len()
    }

    /// The reduced row echelon basis, as dense vectors of length `n`.
    pub fn basis(&self) -> Vec<Vec<Rational>> {
        self.rows.iter().map(|r| dense(self.n, r)).collect()
    }

    /// The reduced row echelon basis, each vector by its non-zero entries.
    pub fn sparse_basis(&self) -> &[SparseVector] {
        &self.rows
    }

    /// The pivot columns of the echelon basis.
    pub fn pivots(&self) -> &[usize] {
        &self.pivots
    }

    /// The remainder of `v` after removing its component along the echelon
    /// basis: zero exactly when `v` is in the subspace. Linear in `v`.
    pub fn reduce(&self, v: &[Rational]) -> Vec<Rational> {
        dense(self.n, &self.reduce_sparse(&sparse(v)))
    }

    /// [`Subspace::reduce`] of a sparse vector, in time proportional to the
    /// entries of the rows it meets. In a reduced echelon form each row is
    /// zero at the other pivots, so the entries of `v` at pivot columns are
    /// removed independently and the remainder lives on the non-pivot
    /// columns.
    pub fn reduce_sparse(&self, v: &[(usize, Rational)]) -> SparseVector {
        let mut acc: BTreeMap<usize, Rational> = BTreeMap::new();
        for (k, c) in v {
            match self.pivots.binary_search(k) {
                Ok(r) => {
                    for (j, y) in &self.rows[r][1..] {
                        add_to(&mut acc, *j, &-&(c * y));
                    }
                }
                Err(_) => add_to(&mut acc, *k, c),
            }
        }
        acc.into_iter().filter(|(_, x)| !x.is_zero()).collect()
    }

    /// Whether `v` lies in the subspace.
    pub fn contains(&self, v: &[Rational]) -> bool {
        self.reduce_sparse(&sparse(v)).is_empty()
    }

    /// The coordinates of `v` in the echelon basis, or `None` if `v` is not
    /// in the subspace.
    pub fn coordinates(&self, v: &[Rational]) -> Option<Vec<Rational>> {
        if !self.contains(v) {
            return None;
        }
        Some(self.pivots.iter().map(|&p| v[p].clone()).collect())
    }

    /// Whether `self` is contained in `other`.
    pub fn is_subspace_of(&self, other: &Subspace) -> bool {
        self.rows.iter().all(|r| other.reduce_sparse(r).is_empty())
    }

    /// The sum `self + other`.
    pub fn sum(&self, other: &Subspace) -> Subspace {
        let v = self.rows.iter().chain(&other.rows).cloned().collect();
        Subspace::span_sparse(self.n, v)
    }

    /// The annihilator `{x : <r, x> = 0 for every r in self}` under the
    /// standard pairing: the kernel of the matrix whose rows span `self`.
    /// From the reduced echelon form, each non-pivot column `f` gives the
    /// kernel vector `e_f - sum_p r_p[f] e_p`.
    ///
    /// # Examples
    ///
    /// ```
    /// use lie_core::{Rational, Subspace};
    ///
    /// let q = |n: i64| Rational::from(n);
    /// let rows = Subspace::span(3, &[vec![q(1), q(2), q(0)]]);
    /// let ker = rows.annihilator();
    /// assert_eq!(ker.dim(), 2);
    /// assert!(ker.contains(&[q(-2), q(1), q(0)]));
    /// ```
    pub fn annihilator(&self) -> Subspace {
        let mut columns: BTreeMap<usize, SparseVector> = BTreeMap::new();
        for (row, &p) in self.rows.iter().zip(&self.pivots) {
            for (f, y) in &row[1..] {
                columns.entry(*f).or_default().push((p, -y));
            }
        }
        let vectors = self
            .complement_indices()
            .into_iter()
            .map(|f| {
                let mut v = columns.remove(&f).unwrap_or_default();
                v.push((f, Rational::ONE));
                v
            })
            .collect();
        Subspace::span_sparse(self.n, vectors)
    }

    /// The intersection `self ∩ other`.
    pub fn intersection(&self, other: &Subspace) -> Subspace {
        // x = sum_i c_i u_i lies in `other` iff other.reduce(x) = 0; the map
        // c -> other.reduce(sum c_i u_i) is linear, so take its kernel: the
        // annihilator of the rows (one per coordinate of the image) of that
        // map.
        let k = self.rows.len();
        if k == 0 {
            return Subspace::zero(self.n);
        }
        let mut by_coordinate: BTreeMap<usize, SparseVector> = BTreeMap::new();
        for (i, u) in self.rows.iter().enumerate() {
            for (j, x) in other.reduce_sparse(u) {
                by_coordinate.entry(j).or_default().push((i, x));
            }
        }
        let ker = Subspace::span_sparse(k, by_coordinate.into_values().collect()).annihilator();
        // x = sum_i c_i u_i, summed sparsely (span_sparse adds repeated
        // indices).
        let vectors = ker
            .rows
            .iter()
            .map(|c| {
                c.iter()
                    .flat_map(|(i, ci)| self.rows[*i].iter().map(move |(j, x)| (*j, ci * x)))
                    .collect()
            })
            .collect();
        Subspace::span_sparse(self.n, vectors)
    }

    /// The indices of the standard basis vectors that complete the echelon
    /// basis to a basis of `Q^n` (the non-pivot columns): their span is a
    /// complement.
    pub fn complement_indices(&self) -> Vec<usize> {
        (0..self.n)
            .filter(|c| self.pivots.binary_search(c).is_err())
            .collect()
    }
}

/// The non-zero entries of a dense vector.
fn sparse(v: &[Rational]) -> SparseVector {
    v.iter()
        .enumerate()
        .filter(|(_, x)| !x.is_zero())
        .map(|(k, x)| (k, x.clone()))
        .collect()
}

/// The dense vector of length `n` with the given entries.
fn dense(n: usize, v: &[(usize, Rational)]) -> Vec<Rational> {
    let mut out = vec![Rational::ZERO; n];
    for (k, x) in v {
        out[*k] = x.clone();
    }
    out
}

/// Entries summed by index, zeros dropped.
fn accumulate(v: impl Iterator<Item = (usize, Rational)>) -> BTreeMap<usize, Rational> {
    let mut acc = BTreeMap::new();
    for (k, x) in v {
        add_to(&mut acc, k, &x);
    }
    acc
}

/// `acc[k] += x`, removing the entry when it becomes zero.
fn add_to(acc: &mut BTreeMap<usize, Rational>, k: usize, x: &Rational) {
    if x.is_zero() {
        return;
    }
    let e = acc.entry(k).or_insert(Rational::ZERO);
    *e = &*e + x;
    if e.is_zero() {
        acc.remove(&k);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64) -> Rational {
        Rational::from(n)
    }

    #[test]
    fn coordinates_and_complement() {
        let u = Subspace::span(3, &[vec![q(0), q(1), q(1)]]);
        assert_eq!(u.coordinates(&[q(0), q(3), q(3)]), Some(vec![q(3)]));
        assert_eq!(u.coordinates(&[q(1), q(0), q(0)]), None);
        assert_eq!(u.complement_indices(), vec![0, 2]);
        let full = u.sum(&Subspace::coordinate(3, &u.complement_indices()));
        assert_eq!(full, Subspace::full(3));
    }
}
