//! Exact linear algebra over Q: row reduction, kernels, ranks, inverses
//! and linear combinations.
//!
//! Everything the structure theory of a Lie algebra needs — spans of
//! brackets, centres, intersections, complements, coordinates in a basis —
//! is decided exactly by Gauss–Jordan elimination over
//! [`Rational`](crate::Rational); the subspaces themselves are
//! [`Subspace`](crate::Subspace). Vectors are `Vec<Rational>`; matrices are
//! row-major `Vec<Vec<Rational>>`.
//!
//! # Examples
//!
//! ```
//! use lie_core::{Rational, linalg};
//!
//! let q = |n: i64| Rational::from(n);
//! let a = vec![vec![q(1), q(2)], vec![q(2), q(4)]];
//! assert_eq!(linalg::rank(&a, 2), 1);
//! assert_eq!(linalg::kernel(&a, 2), vec![vec![q(-2), q(1)]]);
//! assert_eq!(linalg::unit(2, 1), vec![q(0), q(1)]);
//! ```

use crate::Rational;

/// Reduced row echelon form of `rows` (each of length `n`); returns the
/// non-zero rows and their pivot columns.
pub fn rref(mut rows: Vec<Vec<Rational>>, n: usize) -> (Vec<Vec<Rational>>, Vec<usize>) {
    let mut pivots = Vec::new();
    let mut r = 0;
    for col in 0..n {
        if r == rows.len() {
            break;
        }
        let Some(p) = (r..rows.len()).find(|&i| !rows[i][col].is_zero()) else {
            continue;
        };
        rows.swap(r, p);
        let inv = rows[r][col].recip().expect("non-zero pivot");
        if !inv.is_one() {
            for x in rows[r].iter_mut() {
                *x = &*x * &inv;
            }
        }
        let pivot_row = rows[r].clone();
        for (i, row) in rows.iter_mut().enumerate() {
            if i != r && !row[col].is_zero() {
                let f = row[col].clone();
                for (x, y) in row.iter_mut().zip(&pivot_row).skip(col) {
                    if !y.is_zero() {
                        *x = &*x - &(&f * y);
                    }
                }
            }
        }
        pivots.push(col);
        r += 1;
    }
    rows.truncate(r);
    (rows, pivots)
}

/// A basis of the kernel `{x : A x = 0}` of the `m x n` matrix `a`.
pub fn kernel(a: &[Vec<Rational>], n: usize) -> Vec<Vec<Rational>> {
    let (rows, pivots) = rref(a.to_vec(), n);
    let free: Vec<usize> = (0..n).filter(|c| !pivots.contains(c)).collect();
    free.iter()
        .map(|&f| {
            let mut x = vec![Rational::ZERO; n];
            x[f] = Rational::ONE;
            for (row, &p) in rows.iter().zip(&pivots) {
                x[p] = -&row[f];
            }
            x
        })
        .collect()
}

/// The rank of a matrix with `n` columns.
pub fn rank(a: &[Vec<Rational>], n: usize) -> usize {
    rref(a.to_vec(), n).0.len()
}

/// The product of two square or rectangular matrices.
pub fn mat_mul(a: &[Vec<Rational>], b: &[Vec<Rational>]) -> Vec<Vec<Rational>> {
    let inner = b.len();
    let cols = b.first().map_or(0, Vec::len);
    a.iter()
        .map(|row| {
            (0..cols)
                .map(|j| {
                    let mut s = Rational::ZERO;
                    for k in 0..inner {
                        if !row[k].is_zero() && !b[k][j].is_zero() {
                            s = &s + &(&row[k] * &b[k][j]);
                        }
                    }
                    s
                })
                .collect()
        })
        .collect()
}

/// Coefficients `c` with `sum_k c_k vectors[k] = target`, or `None` if
/// `target` is not in the span (free coefficients are set to zero, so the
/// answer is unique when the vectors are independent).
pub fn solve_combination(vectors: &[Vec<Rational>], target: &[Rational]) -> Option<Vec<Rational>> {
    let k = vectors.len();
    let m = target.len();
    let rows: Vec<Vec<Rational>> = (0..m)
        .map(|i| {
            let mut row: Vec<Rational> = vectors.iter().map(|v| v[i].clone()).collect();
            row.push(target[i].clone());
            row
        })
        .collect();
    let (red, pivots) = rref(rows, k + 1);
    if pivots.contains(&k) {
        return None;
    }
    let mut c = vec![Rational::ZERO; k];
    for (row, &p) in red.iter().zip(&pivots) {
        c[p] = row[k].clone();
    }
    Some(c)
}

/// The inverse of a square matrix, or `None` if it is singular.
pub fn inverse(a: &[Vec<Rational>]) -> Option<Vec<Vec<Rational>>> {
    let n = a.len();
    let rows: Vec<Vec<Rational>> = a
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let mut row = r.clone();
            row.extend(unit(n, i));
            row
        })
        .collect();
    let (red, pivots) = rref(rows, 2 * n);
    if pivots.len() < n || pivots[n - 1] != n - 1 {
        return None;
    }
    Some(red.into_iter().map(|r| r[n..].to_vec()).collect())
}

/// The standard basis vector `e_i` of `Q^n`.
pub fn unit(n: usize, i: usize) -> Vec<Rational> {
    let mut v = vec![Rational::ZERO; n];
    v[i] = Rational::ONE;
    v
}

/// `sum_i c_i v_i` for vectors of length `n`.
pub fn combine(c: &[Rational], vectors: &[Vec<Rational>], n: usize) -> Vec<Rational> {
    let mut out = vec![Rational::ZERO; n];
    for (ci, v) in c.iter().zip(vectors) {
        if ci.is_zero() {
            continue;
        }
        for (o, x) in out.iter_mut().zip(v) {
            if !x.is_zero() {
                *o = &*o + &(ci * x);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64) -> Rational {
        Rational::from(n)
    }

    #[test]
    fn kernel_of_rank_one_matrix() {
        let a = vec![vec![q(1), q(2), q(3)]];
        let k = kernel(&a, 3);
        assert_eq!(k.len(), 2);
        for x in &k {
            let s = &(&(&a[0][0] * &x[0]) + &(&a[0][1] * &x[1])) + &(&a[0][2] * &x[2]);
            assert!(s.is_zero());
        }
    }

    #[test]
    fn combinations() {
        let v = vec![vec![q(1), q(0), q(1)], vec![q(0), q(1), q(1)]];
        assert_eq!(
            solve_combination(&v, &[q(2), q(3), q(5)]),
            Some(vec![q(2), q(3)])
        );
        assert_eq!(solve_combination(&v, &[q(2), q(3), q(4)]), None);
        assert_eq!(solve_combination(&[], &[q(0)]), Some(vec![]));
    }

    #[test]
    fn inverse_of_invertible_and_singular() {
        let a = vec![vec![q(2), q(1)], vec![q(1), q(1)]];
        let inv = inverse(&a).unwrap();
        assert_eq!(mat_mul(&a, &inv), vec![vec![q(1), q(0)], vec![q(0), q(1)]]);
        assert!(inverse(&[vec![q(1), q(2)], vec![q(2), q(4)]]).is_none());
    }
}
