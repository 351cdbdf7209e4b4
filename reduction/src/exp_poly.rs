//! Exponential polynomials in time: the functions that integration by
//! quadratures of a closed-form Wei–Norman system produces.

use nalgebra::Complex;

type C = Complex<f64>;

/// One term `coef t^power e^(rate t)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExpTerm {
    /// The complex coefficient.
    pub coef: Complex<f64>,
    /// The power of `t`.
    pub power: u32,
    /// The complex exponential rate.
    pub rate: Complex<f64>,
}

/// A real exponential polynomial in `t`: a sum of
/// [`ExpTerm`]s closed under complex conjugation (every non-real term comes
/// with its conjugate), so the sum is real. The constructors keep this
/// invariant, and so do the ring operations; [`ExpPoly::eval`] returns the
/// (real) value.
///
/// An exponential polynomial is a finite sum
/// `f(t) = Re sum_k c_k t^(m_k) e^(lambda_k t)` with complex `c_k`,
/// `lambda_k`. They form a ring closed under integration,
/// `∫_0^t τ^m e^(λτ) dτ = e^(λt) sum_(j=0..m) (-1)^j m!/(m-j)! t^(m-j) / λ^(j+1)
/// - (-1)^m m!/λ^(m+1)` (and `t^(m+1)/(m+1)` for `λ = 0`), and under
/// `exp`, `sin`, `cos` of an *affine* function `c0 + c1 t`. This is exactly
/// what a triangular closed-form system (eq_met_WN) of `se2` or `aff1` needs
/// for constant (or, where they do not enter an atom, polynomial) controls:
/// each `v_k(t)` is an exponential polynomial, found by one quadrature.
///
/// Numerically, the closed-form antiderivative cancels when `|λ| h` is
/// small against `m + 1` (`h` the horizon of the segment): such a term is
/// expanded in its Taylor series in time first (to rounding on `[0, h]`),
/// so the results stay accurate to a few ulps as `λ -> 0` (the unicycle
/// driving straight, `ω = 0`, is the limit of its arcs).
///
/// # Methods
///
/// - [`zero`](Self::zero): The zero function
/// - [`constant`](Self::constant): The constant `c`
/// - [`polynomial`](Self::polynomial): The polynomial `sum_j coeffs[j] t^j`
/// - [`terms`](Self::terms): The terms, sorted by power and rate
/// - [`is_zero`](Self::is_zero): Whether this is the zero function
/// - [`eval`](Self::eval): `f(t)`
/// - [`add`](Self::add): `f + g`
/// - [`scale`](Self::scale): `c f`
/// - [`mul`](Self::mul): `f g`
/// - [`pow`](Self::pow): `f^e`
/// - [`as_affine`](Self::as_affine): `(c0, c1)` if `f(t) = c0 + c1 t` (no exponential and degree at most one; imaginary parts are rounding and dropped)
/// - [`exp_affine`](Self::exp_affine): `exp(c0 + c1 t)` on a segment of length `horizon`
/// - [`cos_affine`](Self::cos_affine): `cos(c0 + c1 t)` on a segment of length `horizon`
/// - [`sin_affine`](Self::sin_affine): `sin(c0 + c1 t)` on a segment of length `horizon`
/// - [`integral`](Self::integral): The antiderivative vanishing at `0`, accurate on `[0, horizon]`
///
/// # Examples
///
/// ```
/// use lie_reduction::ExpPoly;
///
/// // ∫_0^t cos(2τ) dτ = sin(2t)/2.
/// let h = 3.0;
/// let c = ExpPoly::cos_affine(0.0, 2.0, h);
/// let f = c.integral(h);
/// assert!((f.eval(1.3) - (2.6f64).sin() / 2.0).abs() < 1e-15);
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ExpPoly {
    terms: Vec<ExpTerm>,
}

fn key(t: &ExpTerm) -> (u32, u64, u64) {
    (t.power, t.rate.re.to_bits(), t.rate.im.to_bits())
}

impl ExpPoly {
    /// The zero function.
    pub fn zero() -> ExpPoly {
        ExpPoly::default()
    }

    /// The constant `c`.
    pub fn constant(c: f64) -> ExpPoly {
        ExpPoly::from_terms(vec![ExpTerm {
            coef: C::new(c, 0.0),
            power: 0,
            rate: C::new(0.0, 0.0),
        }])
    }

    /// The polynomial `sum_j coeffs[j] t^j`.
    pub fn polynomial(coeffs: &[f64]) -> ExpPoly {
        ExpPoly::from_terms(
            coeffs
                .iter()
                .enumerate()
                .map(|(j, &c)| ExpTerm {
                    coef: C::new(c, 0.0),
                    power: j as u32,
                    rate: C::new(0.0, 0.0),
                })
                .collect(),
        )
    }

    /// The sum of `terms`, like terms merged and zero ones dropped (the
    /// caller keeps the terms closed under conjugation).
    pub(crate) fn from_terms(mut terms: Vec<ExpTerm>) -> ExpPoly {
        terms.sort_by_key(key);
        let mut out: Vec<ExpTerm> = Vec::with_capacity(terms.len());
        for t in terms {
            match out.last_mut() {
                Some(last) if key(last) == key(&t) => last.coef += t.coef,
                _ => out.push(t),
            }
        }
        out.retain(|t| t.coef.norm() != 0.0);
        ExpPoly { terms: out }
    }

    /// The terms, sorted by power and rate.
    pub fn terms(&self) -> &[ExpTerm] {
        &self.terms
    }

    /// Whether this is the zero function.
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// `f(t)`.
    pub fn eval(&self, t: f64) -> f64 {
        self.terms
            .iter()
            .map(|k| {
                let e = if k.rate.re == 0.0 && k.rate.im == 0.0 {
                    k.coef
                } else {
                    k.coef * (k.rate * t).exp()
                };
                (e * t.powi(k.power as i32)).re
            })
            .sum()
    }

    /// `f + g`.
    pub fn add(&self, g: &ExpPoly) -> ExpPoly {
        ExpPoly::from_terms(self.terms.iter().chain(&g.terms).copied().collect())
    }

    /// `c f`.
    pub fn scale(&self, c: f64) -> ExpPoly {
        self.times(C::new(c, 0.0))
    }

    /// Every coefficient times the complex `c`.
    fn times(&self, c: C) -> ExpPoly {
        ExpPoly::from_terms(
            self.terms
                .iter()
                .map(|t| ExpTerm {
                    coef: t.coef * c,
                    ..*t
                })
                .collect(),
        )
    }

    /// `f g`.
    pub fn mul(&self, g: &ExpPoly) -> ExpPoly {
        let mut terms = Vec::with_capacity(self.terms.len() * g.terms.len());
        for a in &self.terms {
            for b in &g.terms {
                terms.push(ExpTerm {
                    coef: a.coef * b.coef,
                    power: a.power + b.power,
                    rate: a.rate + b.rate,
                });
            }
        }
        ExpPoly::from_terms(terms)
    }

    /// `f^e`.
    pub fn pow(&self, e: u32) -> ExpPoly {
        let mut out = ExpPoly::constant(1.0);
        for _ in 0..e {
            out = out.mul(self);
        }
        out
    }

    /// `(c0, c1)` if `f(t) = c0 + c1 t` (no exponential and degree at most
    /// one; imaginary parts are rounding and dropped).
    pub fn as_affine(&self) -> Option<(f64, f64)> {
        let mut c = [0.0; 2];
        for t in &self.terms {
            if t.rate != C::new(0.0, 0.0) || t.power > 1 {
                return None;
            }
            c[t.power as usize] += t.coef.re;
        }
        Some((c[0], c[1]))
    }

    /// `e^(z0 + z1 t)` for complex `z0, z1`, expanded in time when
    /// `|z1| h <= 1` (see [`ExpPoly`]).
    fn exp_complex(z0: C, z1: C, horizon: f64) -> ExpPoly {
        let one = ExpTerm {
            coef: z0.exp(),
            power: 0,
            rate: z1,
        };
        if z1.norm() * horizon.abs() <= 1.0 {
            ExpPoly {
                terms: taylor(one, horizon),
            }
            .normalised()
        } else {
            ExpPoly::from_terms(vec![one])
        }
    }

    fn normalised(self) -> ExpPoly {
        ExpPoly::from_terms(self.terms)
    }

    /// `exp(c0 + c1 t)` on a segment of length `horizon`.
    pub fn exp_affine(c0: f64, c1: f64, horizon: f64) -> ExpPoly {
        ExpPoly::exp_complex(C::new(c0, 0.0), C::new(c1, 0.0), horizon)
    }

    /// `cos(c0 + c1 t)` on a segment of length `horizon`.
    pub fn cos_affine(c0: f64, c1: f64, horizon: f64) -> ExpPoly {
        let p = ExpPoly::exp_complex(C::new(0.0, c0), C::new(0.0, c1), horizon);
        let m = ExpPoly::exp_complex(C::new(0.0, -c0), C::new(0.0, -c1), horizon);
        p.add(&m).scale(0.5)
    }

    /// `sin(c0 + c1 t)` on a segment of length `horizon`.
    pub fn sin_affine(c0: f64, c1: f64, horizon: f64) -> ExpPoly {
        // sin x = Re(-i e^(ix)), and the conjugate term makes it real.
        let p = ExpPoly::exp_complex(C::new(0.0, c0), C::new(0.0, c1), horizon);
        let m = ExpPoly::exp_complex(C::new(0.0, -c0), C::new(0.0, -c1), horizon);
        p.times(C::new(0.0, -0.5)).add(&m.times(C::new(0.0, 0.5)))
    }

    /// The antiderivative vanishing at `0`, accurate on `[0, horizon]`.
    pub fn integral(&self, horizon: f64) -> ExpPoly {
        let mut out = Vec::new();
        for &t in &self.terms {
            let expand = t.rate != C::new(0.0, 0.0)
                && t.rate.norm() * horizon.abs() < f64::from(t.power) + 1.0;
            let pieces = if expand { taylor(t, horizon) } else { vec![t] };
            for k in pieces {
                integrate_term(k, &mut out);
            }
        }
        ExpPoly::from_terms(out)
    }
}

/// `c t^m e^(λt)` as a polynomial in `t`, to rounding on `[0, h]`.
fn taylor(t: ExpTerm, horizon: f64) -> Vec<ExpTerm> {
    let z = t.rate * horizon.abs();
    let mut out = Vec::new();
    let mut c = t.coef;
    let mut size = 1.0f64; // |z|^j / j!
    let mut j = 0u32;
    loop {
        out.push(ExpTerm {
            coef: c,
            power: t.power + j,
            rate: C::new(0.0, 0.0),
        });
        j += 1;
        c = c * t.rate / f64::from(j);
        size *= z.norm() / f64::from(j);
        if size < 1e-18 || j > 200 {
            break;
        }
    }
    out
}

/// Appends `∫_0^t` of one term.
fn integrate_term(t: ExpTerm, out: &mut Vec<ExpTerm>) {
    let zero = C::new(0.0, 0.0);
    if t.rate == zero {
        out.push(ExpTerm {
            coef: t.coef / f64::from(t.power + 1),
            power: t.power + 1,
            rate: zero,
        });
        return;
    }
    let m = t.power;
    // e^(λt) sum_j (-1)^j m!/(m-j)! t^(m-j) / λ^(j+1), minus its value at 0.
    let mut falling = 1.0f64; // m!/(m-j)!
    let mut inv = t.rate.inv(); // 1/λ^(j+1)
    let mut constant = zero;
    for j in 0..=m {
        let sign = if j % 2 == 0 { 1.0 } else { -1.0 };
        let c = t.coef * inv * (sign * falling);
        out.push(ExpTerm {
            coef: c,
            power: m - j,
            rate: t.rate,
        });
        if j == m {
            constant = -c;
        }
        falling *= f64::from(m - j);
        inv /= t.rate;
    }
    out.push(ExpTerm {
        coef: constant,
        power: 0,
        rate: zero,
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `|a - b| <= tol (1 + |b|)`.
    fn close(a: f64, b: f64, tol: f64) {
        approx::assert_abs_diff_eq!(a, b, epsilon = tol * (1.0 + b.abs()));
    }

    #[test]
    fn ring_operations_and_evaluation() {
        let f = ExpPoly::polynomial(&[1.0, 2.0]); // 1 + 2t
        let g = ExpPoly::exp_affine(0.5, 3.0, 2.0);
        let h = f.mul(&g).add(&ExpPoly::constant(-1.0));
        for t in [0.0, 0.3, 1.7] {
            close(
                h.eval(t),
                (1.0 + 2.0 * t) * (0.5 + 3.0 * t).exp() - 1.0,
                1e-14,
            );
        }
        close(f.pow(3).eval(0.7), 2.4f64.powi(3), 1e-15);
        assert_eq!(f.as_affine(), Some((1.0, 2.0)));
        assert_eq!(g.as_affine(), None);
        assert!(f.add(&f.scale(-1.0)).is_zero());
    }

    #[test]
    fn integrals_match_their_closed_forms_in_every_regime() {
        // ∫_0^t τ^m e^(λτ) dτ against its power series.
        for &lambda in &[0.0, 1e-9, 0.3, -2.0, 7.0] {
            for m in 0..4u32 {
                let f = ExpPoly::from_terms(vec![ExpTerm {
                    coef: C::new(1.0, 0.0),
                    power: m,
                    rate: C::new(lambda, 0.0),
                }]);
                let big_f = f.integral(2.0);
                let t = 1.9f64;
                // The series sum_j λ^j t^(m+j+1) / (j! (m+j+1)).
                let mut reference = 0.0;
                let mut c = t.powi(m as i32 + 1);
                for j in 0..120 {
                    reference += c / f64::from(m + j + 1);
                    c *= lambda * t / f64::from(j + 1);
                }
                close(big_f.eval(t), reference, 1e-13);
                close(big_f.eval(0.0), 0.0, 1e-15);
            }
        }
    }

    #[test]
    fn trigonometric_atoms_and_their_limits() {
        for &w in &[0.0, 1e-12, 0.2, 5.0] {
            let c = ExpPoly::cos_affine(0.4, w, 3.0);
            let s = ExpPoly::sin_affine(0.4, w, 3.0);
            for t in [0.0, 1.0, 2.5] {
                close(c.eval(t), (0.4 + w * t).cos(), 1e-14);
                close(s.eval(t), (0.4 + w * t).sin(), 1e-14);
            }
            // ∫_0^t cos(0.4 + wτ) dτ, with its limit t cos(0.4) at w = 0.
            let i = c.integral(3.0);
            let expected = if w < 1e-6 {
                2.5 * 0.4f64.cos() - w * 3.125 * 0.4f64.sin()
            } else {
                ((0.4 + w * 2.5).sin() - 0.4f64.sin()) / w
            };
            close(i.eval(2.5), expected, 1e-13);
        }
    }
}
