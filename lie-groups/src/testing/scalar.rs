//! The scalars the checks run over, and small matrix helpers over any
//! [`Coefficient`] ring (`Rational`, `f64`, `Poly`).

use std::fmt::Debug;

use nalgebra::DMatrix;

use lie_core::{Coefficient, Poly, Rational};

/// A coefficient ring the checks run over: exact (`==`) or `f64` (to a
/// relative tolerance).
pub trait TestScalar: Coefficient + Debug + PartialEq + 'static {
    /// The rational `r` in this ring.
    fn from_rational(r: &Rational) -> Self;
    /// Equal (exact rings) or close to the tolerance `tol` (`f64`).
    fn close(&self, other: &Self, tol: f64) -> bool;
}

impl TestScalar for Rational {
    fn from_rational(r: &Rational) -> Self {
        r.clone()
    }
    fn close(&self, other: &Self, _tol: f64) -> bool {
        self == other
    }
}

impl TestScalar for Poly {
    fn from_rational(r: &Rational) -> Self {
        Poly::constant(r.clone())
    }
    fn close(&self, other: &Self, _tol: f64) -> bool {
        self == other
    }
}

impl TestScalar for f64 {
    fn from_rational(r: &Rational) -> Self {
        r.to_f64()
    }
    fn close(&self, other: &Self, tol: f64) -> bool {
        approx::relative_eq!(*self, *other, epsilon = tol, max_relative = tol)
    }
}

/// A matrix as rows.
pub type Mat<S> = Vec<Vec<S>>;

pub(crate) fn add<S: TestScalar>(a: &S, b: &S) -> S {
    let mut s = a.clone();
    s.add_scaled(&Rational::ONE, 1.0, b);
    s
}

pub(crate) fn scaled<S: TestScalar>(c: &Rational, a: &S) -> S {
    let mut s = S::zero();
    s.add_scaled(c, c.to_f64(), a);
    s
}

pub(crate) fn scale_vec<S: TestScalar>(s: &S, v: &[S]) -> Vec<S> {
    v.iter().map(|vi| s.mul(vi)).collect()
}

/// The rows of a matrix.
pub fn rows<S: nalgebra::Scalar>(m: &DMatrix<S>) -> Mat<S> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)].clone()).collect())
        .collect()
}

/// The `n x n` identity.
pub fn mat_identity<S: TestScalar>(n: usize) -> Mat<S> {
    (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    if i == j {
                        S::from_rational(&Rational::ONE)
                    } else {
                        S::zero()
                    }
                })
                .collect()
        })
        .collect()
}

/// The product `a b`.
pub fn mat_mul<S: TestScalar>(a: &[Vec<S>], b: &[Vec<S>]) -> Mat<S> {
    let n = a.len();
    let m = b[0].len();
    (0..n)
        .map(|i| {
            (0..m)
                .map(|j| {
                    let mut s = S::zero();
                    for k in 0..b.len() {
                        if !a[i][k].is_zero() && !b[k][j].is_zero() {
                            s = add(&s, &a[i][k].mul(&b[k][j]));
                        }
                    }
                    s
                })
                .collect()
        })
        .collect()
}

/// The product `a v`.
pub fn mat_vec<S: TestScalar>(a: &[Vec<S>], v: &[S]) -> Vec<S> {
    a.iter()
        .map(|row| {
            let mut s = S::zero();
            for (r, x) in row.iter().zip(v) {
                s = add(&s, &r.mul(x));
            }
            s
        })
        .collect()
}

/// `exp(m) = sum_k m^k / k!`: finite (and exact) for nilpotent `m`, 40 terms
/// otherwise (enough for `f64` matrices of norm below 2).
pub fn mat_exp<S: TestScalar>(m: &[Vec<S>]) -> Mat<S> {
    let n = m.len();
    let mut sum = mat_identity::<S>(n);
    let mut term = mat_identity::<S>(n);
    for k in 1..=40i64 {
        let r = Rational::new(1, k);
        term = mat_mul(&term, m)
            .iter()
            .map(|row| row.iter().map(|x| scaled(&r, x)).collect())
            .collect();
        if term.iter().flatten().all(Coefficient::is_zero) {
            break;
        }
        sum = sum
            .iter()
            .zip(&term)
            .map(|(a, b)| a.iter().zip(b).map(|(x, y)| add(x, y)).collect())
            .collect();
    }
    sum
}

pub(crate) fn vec_close<S: TestScalar>(a: &[S], b: &[S], tol: f64) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.close(y, tol))
}

pub(crate) fn mat_close<S: TestScalar>(a: &Mat<S>, b: &Mat<S>, tol: f64) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| vec_close(x, y, tol))
}
