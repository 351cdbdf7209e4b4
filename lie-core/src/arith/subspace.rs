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

use crate::Rational;
use crate::linalg::{combine, kernel, rref, unit};

/// A linear subspace of `Q^n`, kept as the reduced row echelon basis.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Subspace {
    n: usize,
    rows: Vec<Vec<Rational>>,
    pivots: Vec<usize>,
}

impl Subspace {
    /// The span of `vectors` in `Q^n`.
    pub fn span(n: usize, vectors: &[Vec<Rational>]) -> Subspace {
        let (rows, pivots) = rref(vectors.to_vec(), n);
        Subspace { n, rows, pivots }
    }

    /// The zero subspace of `Q^n`.
    pub fn zero(n: usize) -> Subspace {
        Subspace {
            n,
            rows: Vec::new(),
            pivots: Vec::new(),
        }
    }

    /// The whole of `Q^n`.
    pub fn full(n: usize) -> Subspace {
        let rows = (0..n).map(|i| unit(n, i)).collect();
        Subspace {
            n,
            rows,
            pivots: (0..n).collect(),
        }
    }

    /// The span of the standard basis vectors with the given indices.
    pub fn coordinate(n: usize, indices: &[usize]) -> Subspace {
        let v: Vec<_> = indices.iter().map(|&i| unit(n, i)).collect();
        Subspace::span(n, &v)
    }

    /// The dimension of the ambient space.
    pub fn ambient_dim(&self) -> usize {
        self.n
    }

    /// The dimension.
    pub fn dim(&self) -> usize {
        self.rows.len()
    }

    /// The reduced row echelon basis.
    pub fn basis(&self) -> &[Vec<Rational>] {
        &self.rows
    }

    /// The pivot columns of the echelon basis.
    pub fn pivots(&self) -> &[usize] {
        &self.pivots
    }

    /// The remainder of `v` after removing its component along the echelon
    /// basis: zero exactly when `v` is in the subspace. Linear in `v`.
    pub fn reduce(&self, v: &[Rational]) -> Vec<Rational> {
        let mut r = v.to_vec();
        for (row, &p) in self.rows.iter().zip(&self.pivots) {
            if !r[p].is_zero() {
                let f = r[p].clone();
                for (x, y) in r.iter_mut().zip(row).skip(p) {
                    if !y.is_zero() {
                        *x = &*x - &(&f * y);
                    }
                }
            }
        }
        r
    }

    /// Whether `v` lies in the subspace.
    pub fn contains(&self, v: &[Rational]) -> bool {
        self.reduce(v).iter().all(Rational::is_zero)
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
        self.rows.iter().all(|r| other.contains(r))
    }

    /// The sum `self + other`.
    pub fn sum(&self, other: &Subspace) -> Subspace {
        let mut v = self.rows.clone();
        v.extend(other.rows.iter().cloned());
        Subspace::span(self.n, &v)
    }

    /// The intersection `self ∩ other`.
    pub fn intersection(&self, other: &Subspace) -> Subspace {
        // x = sum_i c_i u_i lies in `other` iff other.reduce(x) = 0; the map
        // c -> other.reduce(sum c_i u_i) is linear, so take its kernel.
        let k = self.rows.len();
        if k == 0 {
            return Subspace::zero(self.n);
        }
        let images: Vec<Vec<Rational>> = self.rows.iter().map(|u| other.reduce(u)).collect();
        let matrix: Vec<Vec<Rational>> = (0..self.n)
            .map(|i| images.iter().map(|img| img[i].clone()).collect())
            .collect();
        let ker = kernel(&matrix, k);
        let vectors: Vec<Vec<Rational>> =
            ker.iter().map(|c| combine(c, &self.rows, self.n)).collect();
        Subspace::span(self.n, &vectors)
    }

    /// The indices of the standard basis vectors that complete the echelon
    /// basis to a basis of `Q^n` (the non-pivot columns): their span is a
    /// complement.
    pub fn complement_indices(&self) -> Vec<usize> {
        (0..self.n).filter(|c| !self.pivots.contains(c)).collect()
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
