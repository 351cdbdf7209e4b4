//! Univariate polynomials with `f64` coefficients, for quadratures along
//! one segment.
//!
//! On a segment where the controls are polynomials in the local time `s`
//! (given numerically), every quadrature of a triangular Wei–Norman system
//! is a polynomial in `s` again; [`UPoly`] carries out those products and
//! integrals in `f64` — no step size, only rounding. This complements the
//! symbolic [`crate::Propagator`] (which compiles the closed form once per
//! control degree) for controls of high degree, e.g. Taylor expansions of
//! Fourier inputs.
//!
//! # Examples
//!
//! ```
//! use lie_reduction::upoly::UPoly;
//!
//! let p = UPoly::new(vec![1.0, 2.0]); // 1 + 2s
//! let q = p.mul(&p).integrate(); // s + 2 s^2 + 4/3 s^3
//! assert!((q.eval(1.0) - (1.0 + 2.0 + 4.0 / 3.0)).abs() < 1e-15);
//! ```

use lie_core::{Poly, Var};

/// A polynomial `c_0 + c_1 s + ...` in one variable.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct UPoly {
    /// The coefficients, constant first.
    pub c: Vec<f64>,
}

impl UPoly {
    /// From coefficients.
    pub fn new(c: Vec<f64>) -> UPoly {
        UPoly { c }
    }

    /// The constant `a`.
    pub fn constant(a: f64) -> UPoly {
        UPoly { c: vec![a] }
    }

    /// The value at `s` (Horner).
    pub fn eval(&self, s: f64) -> f64 {
        self.c.iter().rev().fold(0.0, |acc, a| acc * s + a)
    }

    /// `self + other`.
    pub fn add(&self, other: &UPoly) -> UPoly {
        let n = self.c.len().max(other.c.len());
        UPoly {
            c: (0..n)
                .map(|i| self.c.get(i).unwrap_or(&0.0) + other.c.get(i).unwrap_or(&0.0))
                .collect(),
        }
    }

    /// `a * self`.
    pub fn scale(&self, a: f64) -> UPoly {
        UPoly {
            c: self.c.iter().map(|x| x * a).collect(),
        }
    }

    /// `self * other`.
    pub fn mul(&self, other: &UPoly) -> UPoly {
        if self.c.is_empty() || other.c.is_empty() {
            return UPoly::default();
        }
        let mut c = vec![0.0; self.c.len() + other.c.len() - 1];
        for (i, a) in self.c.iter().enumerate() {
            if *a == 0.0 {
                continue;
            }
            for (j, b) in other.c.iter().enumerate() {
                c[i + j] += a * b;
            }
        }
        UPoly { c }
    }

    /// The antiderivative vanishing at `s = 0`.
    pub fn integrate(&self) -> UPoly {
        let mut c = vec![0.0; self.c.len() + 1];
        for (i, a) in self.c.iter().enumerate() {
            c[i + 1] = a / (i + 1) as f64;
        }
        UPoly { c }
    }
}

/// Evaluates a polynomial in `vars` at univariate polynomial arguments.
pub fn eval_at(p: &Poly, vars: &[Var], values: &[UPoly]) -> UPoly {
    let mut sum = UPoly::default();
    for (m, coeff) in p.terms() {
        let mut t = UPoly::constant(coeff.to_f64());
        for &(v, e) in m.pairs() {
            let i = vars
                .iter()
                .position(|&w| w == v)
                .expect("the polynomial's variables have values");
            for _ in 0..e {
                t = t.mul(&values[i]);
            }
        }
        sum = sum.add(&t);
    }
    sum
}
