//! Univariate polynomials with `f64` coefficients, for quadratures along
//! one segment and bounds over a step.
//!
//! On a segment where the controls are polynomials in the local time `s`
//! (given numerically), every quadrature of a triangular Wei–Norman system
//! is a polynomial in `s` again; [`UPoly`] carries out those products and
//! integrals in `f64` — no step size, only rounding. This complements the
//! symbolic [`crate::Propagator`] (which compiles the closed form once per
//! control degree) for controls of high degree, e.g. Taylor expansions of
//! Fourier inputs.
//!
//! Bounds over a step `[0, h]` come from the Taylor coefficients `a_k` of
//! `p(s0 + s)` ([`UPoly::shift`]): `sup_[0,h] |p(s) - p(0)| <= sum_(k>=1)
//! |a_k| h^k` ([`UPoly::variation_bound`]), and [`UPoly::sup_abs_bound`],
//! [`UPoly::inf_abs_bound`] bound `|p|` from above and below by the linear
//! part plus that remainder. These are rigorous up to rounding; the motion
//! planner of `lie-systems` certifies its local paths with them.
//!
//! # Examples
//!
//! ```
//! use lie_reduction::UPoly;
//!
//! let p = UPoly::new(vec![1.0, 2.0]); // 1 + 2s
//! let q = p.mul(&p).integrate(); // s + 2 s^2 + 4/3 s^3
//! assert!((q.eval(1.0) - (1.0 + 2.0 + 4.0 / 3.0)).abs() < 1e-15);
//! // q(0.5 + s) and a bound of its variation over [0, 0.1].
//! let shifted = q.shift(0.5);
//! assert!((shifted.eval(0.0) - q.eval(0.5)).abs() < 1e-15);
//! assert!((q.eval(0.6) - q.eval(0.5)).abs() <= shifted.variation_bound(0.1));
//! ```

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
            for (cij, b) in c[i..].iter_mut().zip(&other.c) {
                *cij += a * b;
            }
        }
        UPoly { c }
    }

    /// The antiderivative vanishing at `s = 0`.
    pub fn integrate(&self) -> UPoly {
        self.integrate_from(0.0)
    }

    /// The antiderivative with value `c0` at `s = 0`: `c0 + int_0^s p`.
    pub fn integrate_from(&self, c0: f64) -> UPoly {
        let mut c = vec![0.0; self.c.len() + 1];
        c[0] = c0;
        for (i, a) in self.c.iter().enumerate() {
            c[i + 1] = a / (i + 1) as f64;
        }
        UPoly { c }
    }

    /// `int_0^h p(s)^2 ds = sum_k (sum_(i+j=k) c_i c_j) h^(k+1) / (k+1)`,
    /// without forming the square (the energy of a polynomial control on a
    /// segment of length `h`).
    ///
    /// # Examples
    ///
    /// ```
    /// use lie_reduction::UPoly;
    ///
    /// let p = UPoly::new(vec![1.0, 2.0]); // (1 + 2s)^2 = 1 + 4s + 4s^2
    /// assert!((p.square_integral(1.0) - (1.0 + 2.0 + 4.0 / 3.0)).abs() < 1e-15);
    /// ```
    pub fn square_integral(&self, h: f64) -> f64 {
        let c = &self.c;
        let Some(d) = c.len().checked_sub(1) else {
            return 0.0;
        };
        // Horner in h over the coefficients of the square, highest first.
        let mut acc = 0.0;
        for k in (0..=2 * d).rev() {
            // `sum_(lo <= i <= hi) c_i c_(k - i)`, `i` ascending.
            let (lo, hi) = (k.saturating_sub(d), k.min(d));
            let sq: f64 = c[lo..=hi]
                .iter()
                .zip(c[k - hi..=k - lo].iter().rev())
                .map(|(a, b)| a * b)
                .sum();
            acc = acc * h + sq / (k + 1) as f64;
        }
        acc * h
    }

    /// The coefficients, constant first (as given: trailing zeros are kept).
    pub fn coeffs(&self) -> &[f64] {
        &self.c
    }

    /// The degree as stored: the number of coefficients less one (`0` for
    /// none), trailing zeros included.
    pub fn degree(&self) -> usize {
        self.c.len().saturating_sub(1)
    }

    /// The coefficient of `s^k` (`0` beyond the degree).
    pub fn coeff(&self, k: usize) -> f64 {
        self.c.get(k).copied().unwrap_or(0.0)
    }

    /// `sum_k |c_k|`: a bound of `|p|` on `[-1, 1]`.
    pub fn coefficient_norm(&self) -> f64 {
        self.c.iter().fold(0.0, |m, a| m + a.abs())
    }

    /// The coefficients of `p(s0 + s)` in `s` (the Taylor coefficients at
    /// `s0`, by repeated synthetic division).
    pub fn shift(&self, s0: f64) -> UPoly {
        let mut a = self.c.clone();
        let n = a.len();
        for i in 0..n {
            for j in (i..n.saturating_sub(1)).rev() {
                a[j] += s0 * a[j + 1];
            }
        }
        UPoly { c: a }
    }

    /// `p(-s)`.
    pub fn reflect(&self) -> UPoly {
        UPoly {
            c: self
                .c
                .iter()
                .enumerate()
                .map(|(k, a)| if k % 2 == 1 { -a } else { *a })
                .collect(),
        }
    }

    /// `sum_(k >= from) |c_k| h^(k - from + 1)` (Horner in `h`).
    fn tail_bound(&self, from: usize, h: f64) -> f64 {
        self.c
            .get(from..)
            .unwrap_or(&[])
            .iter()
            .rev()
            .fold(0.0, |acc, a| (acc + a.abs()) * h)
    }

    /// A bound of `sup_[0,h] |p(s) - p(0)|`: `sum_(k>=1) |c_k| h^k`.
    pub fn variation_bound(&self, h: f64) -> f64 {
        self.tail_bound(1, h)
    }

    /// `sum_(k>=2) |c_k| h^k`: a bound of how far `p` leaves its linear part
    /// on `[0, h]`.
    fn remainder_bound(&self, h: f64) -> f64 {
        self.tail_bound(2, h) * h
    }

    /// A bound of `sup_[0,h] |p|`: `max(|c_0|, |c_0 + c_1 h|) + sum_(k>=2)
    /// |c_k| h^k` (tight when `p` moves away from zero).
    pub fn sup_abs_bound(&self, h: f64) -> f64 {
        let (a0, a1) = (self.coeff(0), self.coeff(1));
        a0.abs().max((a0 + a1 * h).abs()) + self.remainder_bound(h)
    }

    /// A lower bound of `inf_[0,h] |p|`: the smaller end of the linear part
    /// (`0` if it changes sign) less `sum_(k>=2) |c_k| h^k`, at least `0`.
    pub fn inf_abs_bound(&self, h: f64) -> f64 {
        let (a0, a1) = (self.coeff(0), self.coeff(1));
        let lin = if a0 * (a0 + a1 * h) <= 0.0 {
            0.0
        } else {
            a0.abs().min((a0 + a1 * h).abs())
        };
        (lin - self.remainder_bound(h)).max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// The square's integral without the square is the integral of
        /// the product (`mul`, `integrate`, `eval`).
        #[test]
        fn the_square_integral_is_the_integral_of_the_square(
            c in prop::collection::vec(-2.0..2.0f64, 0..18),
            h in 0.0..1.5f64,
        ) {
            let p = UPoly::new(c);
            let want = p.mul(&p).integrate().eval(h);
            let got = p.square_integral(h);
            prop_assert!((got - want).abs() <= 1e-12 * (1.0 + want.abs()), "{got} vs {want}");
        }
    }

    #[test]
    fn the_shift_is_the_taylor_expansion_and_the_bounds_hold() {
        let p = UPoly::new(vec![0.3, -1.0, 2.0, -0.5, 0.1]);
        let s0 = 0.4;
        let sh = p.shift(s0);
        assert!((sh.coeff(0) - p.eval(s0)).abs() < 1e-14);
        let h = 0.3;
        let (var, sup, inf) = (
            sh.variation_bound(h),
            sh.sup_abs_bound(h),
            sh.inf_abs_bound(h),
        );
        for i in 0..=100 {
            let s = h * i as f64 / 100.0;
            assert!((sh.eval(s) - p.eval(s0 + s)).abs() < 1e-14);
            assert!((p.eval(s0 + s) - p.eval(s0)).abs() <= var + 1e-14);
            assert!(sh.eval(s).abs() <= sup + 1e-14);
            assert!(sh.eval(s).abs() >= inf - 1e-14);
        }
        let r = p.reflect();
        assert!((r.eval(0.7) - p.eval(-0.7)).abs() < 1e-15);
        assert_eq!(p.integrate_from(2.0).eval(0.0), 2.0);
        assert_eq!(p.coeff(9), 0.0);
        assert_eq!(p.degree(), 4);
        assert_eq!(p.coeffs()[1], -1.0);
        assert_eq!(UPoly::default().degree(), 0);
        assert!((p.coefficient_norm() - 3.9).abs() < 1e-15);
    }
}
