//! Closed-form Wei–Norman systems beyond nilpotent algebras.
//!
//! When every `ad(a_k)` of the factorisation has eigenvalues in
//! `{0, ±1, ±i}` — true for `se2`, `aff1`, `sl2` and `so3` in their standard
//! bases — each factor `exp(-v_k ad a_k)` of the fundamental expression
//! (eq_met_WN) has a closed form, derived from the minimal relation of
//! `A = ad(a_k)`:
//!
//! - `A^m = 0`: `exp(tA) = sum_j t^j A^j / j!`;
//! - `A^2 = λ A`, `λ = ±1`: `exp(tA) = I + (e^(λt) - 1)/λ A`;
//! - `A^3 = -A`: `exp(tA) = I + sin(t) A + (1 - cos t) A^2`;
//! - `A^3 = A`: `exp(tA) = I + sinh(t) A + (cosh t - 1) A^2`;
//!
//! with `t = -v_k`. `M(v)` is then a matrix of polynomials in `v` and the
//! atoms `exp(±v_k)`, `sin(v_k)`, `cos(v_k)` ([`lie_core::transcendental`]),
//! and `v' = M(v)^-1 b = adj(M) b / det M` exactly. The denominator
//! `det M(v)` is kept visible: it is the chart's singularity (`cos(v2)` for
//! `so3`).
//!
//! # Examples
//!
//! ```
//! use lie_reduction::ClosedFormWeiNorman;
//! use lie_core::catalogue;
//!
//! let wn = ClosedFormWeiNorman::new(&catalogue::so3(), None, None).unwrap();
//! assert_eq!(wn.denominator().to_string(), "cos(v2)");
//! let eq = wn.equation_strings();
//! assert!(eq[0].contains("/(cos(v2))"), "{}", eq[0]);
//! ```

use lie_core::transcendental::{Atom, atom, eval_atoms, simplify};
use lie_core::{LieAlgebra, Poly, Rational, Var};

use crate::error::ReductionError;
use crate::wei_norman::{check_inputs, check_order};

/// A closed-form Wei–Norman system (see the module docs).
#[derive(Clone, Debug)]
pub struct ClosedFormWeiNorman {
    order: Vec<usize>,
    inputs: Vec<usize>,
    v: Vec<Var>,
    b: Vec<Var>,
    matrix: Vec<Vec<Poly>>,
    numerators: Vec<Poly>,
    denominator: Poly,
}

type PMatrix = Vec<Vec<Poly>>;

fn q_to_p(a: &[Vec<Rational>]) -> PMatrix {
    a.iter()
        .map(|r| r.iter().map(|c| Poly::constant(c.clone())).collect())
        .collect()
}

fn mat_mul(a: &PMatrix, b: &PMatrix) -> PMatrix {
    let n = a.len();
    (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    let mut s = Poly::zero();
                    for k in 0..n {
                        if !a[i][k].is_zero() && !b[k][j].is_zero() {
                            s = &s + &(&a[i][k] * &b[k][j]);
                        }
                    }
                    simplify(&s)
                })
                .collect()
        })
        .collect()
}

fn lin(terms: &[(Poly, &PMatrix)], n: usize) -> PMatrix {
    let mut out = vec![vec![Poly::zero(); n]; n];
    for (c, m) in terms {
        for i in 0..n {
            for j in 0..n {
                if !m[i][j].is_zero() {
                    out[i][j] = &out[i][j] + &(c * &m[i][j]);
                }
            }
        }
    }
    out
}

fn identity(n: usize) -> PMatrix {
    (0..n)
        .map(|i| {
            (0..n)
                .map(|j| if i == j { Poly::one() } else { Poly::zero() })
                .collect()
        })
        .collect()
}

fn is_zero(m: &PMatrix) -> bool {
    m.iter().flatten().all(Poly::is_zero)
}

/// `exp(-v A)` in closed form, or `None` when `A` fits none of the cases.
fn exp_closed(a: &[Vec<Rational>], v: Var) -> Option<PMatrix> {
    let n = a.len();
    let am = q_to_p(a);
    let a2 = mat_mul(&am, &am);
    let a3 = mat_mul(&a2, &am);
    let id = identity(n);
    let t = -&Poly::var(v);
    // Nilpotent.
    let mut powers = vec![id.clone()];
    for _ in 0..n {
        let next = mat_mul(powers.last().expect("non-empty"), &am);
        if is_zero(&next) {
            let mut out = vec![vec![Poly::zero(); n]; n];
            let mut fact = Rational::ONE;
            for (j, p) in powers.iter().enumerate() {
                if j > 0 {
                    fact = &fact * &Rational::from(j as i64);
                }
                let c = t.pow(j as u32).scale(&fact.recip().expect("j! > 0"));
                out = lin(&[(Poly::one(), &out), (c, p)], n);
            }
            return Some(out);
        }
        powers.push(next);
    }
    let ep = Poly::var(atom(Atom::Exp, v));
    let en = Poly::var(atom(Atom::ExpNeg, v));
    let (s, c) = (Poly::var(atom(Atom::Sin, v)), Poly::var(atom(Atom::Cos, v)));
    for lambda in [1i64, -1] {
        let l = Poly::constant(Rational::from(lambda));
        if a2 == lin(&[(l.clone(), &am)], n) {
            // e^(λ t) with t = -v.
            let e = if lambda == 1 { en.clone() } else { ep.clone() };
            let coef = (&e - &Poly::one()).scale(&Rational::from(lambda));
            return Some(lin(&[(Poly::one(), &id), (coef, &am)], n));
        }
    }
    if a3 == lin(&[(-Poly::one(), &am)], n) {
        // sin(-v) = -sin v, cos(-v) = cos v.
        return Some(lin(
            &[(Poly::one(), &id), (-&s, &am), (&Poly::one() - &c, &a2)],
            n,
        ));
    }
    if a3 == am {
        let half = Rational::new(1, 2);
        let sinh = (&en - &ep).scale(&half);
        let cosh = (&en + &ep).scale(&half);
        return Some(lin(
            &[(Poly::one(), &id), (sinh, &am), (&cosh - &Poly::one(), &a2)],
            n,
        ));
    }
    None
}

/// The inverse of `c * exp(±v)...` (a unit of the atom ring), if `p` is one.
fn unit_inverse(p: &Poly) -> Option<Poly> {
    use lie_core::Monomial;
    use lie_core::transcendental::parse_atom;
    if p.n_terms() != 1 {
        return None;
    }
    let (m, c) = p.terms().next()?;
    let mut pairs = Vec::new();
    for &(v, e) in m.pairs() {
        match parse_atom(v) {
            Some((Atom::Exp, x)) => pairs.push((atom(Atom::ExpNeg, x), e)),
            Some((Atom::ExpNeg, x)) => pairs.push((atom(Atom::Exp, x), e)),
            _ => return None,
        }
    }
    Some(Poly::term(c.recip()?, Monomial::from_pairs(pairs)))
}

fn det(m: &PMatrix) -> Poly {
    let n = m.len();
    if n == 1 {
        return m[0][0].clone();
    }
    let mut s = Poly::zero();
    for j in 0..n {
        if m[0][j].is_zero() {
            continue;
        }
        let minor: PMatrix = (1..n)
            .map(|i| {
                (0..n)
                    .filter(|&k| k != j)
                    .map(|k| m[i][k].clone())
                    .collect()
            })
            .collect();
        let term = &m[0][j] * &det(&minor);
        s = if j % 2 == 0 { &s + &term } else { &s - &term };
    }
    simplify(&s)
}

impl ClosedFormWeiNorman {
    /// Derives the closed-form system of `g` in `order` (basis order if
    /// `None`) with controls on `inputs` (all if `None`).
    ///
    /// # Errors
    ///
    /// [`ReductionError::BadList`] for a bad order or inputs,
    /// [`ReductionError::NotPolynomial`] when some `ad(a_k)` has eigenvalues
    /// outside `{0, ±1, ±i}` or the algebra is too large for the cofactor
    /// formula (dimension above 4).
    pub fn new(
        g: &LieAlgebra,
        order: Option<&[usize]>,
        inputs: Option<&[usize]>,
    ) -> Result<ClosedFormWeiNorman, ReductionError> {
        let n = g.dim();
        let order: Vec<usize> = order.map_or_else(|| (0..n).collect(), <[usize]>::to_vec);
        check_order(g, &order)?;
        let inputs: Vec<usize> = inputs.map_or_else(|| (0..n).collect(), <[usize]>::to_vec);
        check_inputs(g, &inputs)?;
        let names = order
            .iter()
            .map(|&i| g.basis()[i].as_str())
            .collect::<Vec<_>>()
            .join(",");
        if n > 4 {
            return Err(ReductionError::NotPolynomial {
                algebra: g.name().to_string(),
                order: names,
                hint: " (closed forms are derived for dimension <= 4)".into(),
            });
        }
        let v = Var::indexed("v", n);
        let b = Var::indexed("b", n);
        let mut factors = Vec::with_capacity(n);
        for &k in &order {
            let e = exp_closed(&g.ad(k), v[k]).ok_or_else(|| ReductionError::NotPolynomial {
                algebra: g.name().to_string(),
                order: names.clone(),
                hint: format!(
                    " (ad({}) has eigenvalues outside {{0, ±1, ±i}}: no closed form)",
                    g.basis()[k]
                ),
            })?;
            factors.push(e);
        }
        let mut cols: Vec<Vec<Poly>> = vec![Vec::new(); n];
        let mut prefix = identity(n);
        for (pos, &k) in order.iter().enumerate() {
            cols[k] = (0..n).map(|i| prefix[i][k].clone()).collect();
            prefix = mat_mul(&prefix, &factors[pos]);
        }
        let matrix: PMatrix = (0..n)
            .map(|i| (0..n).map(|j| cols[j][i].clone()).collect())
            .collect();
        let denominator = det(&matrix);
        let mut rhs = vec![Poly::zero(); n];
        for &i in &inputs {
            rhs[i] = Poly::var(b[i]);
        }
        // Cramer: w_j = det(M with column j replaced by rhs) / det M.
        let mut numerators = Vec::with_capacity(n);
        for j in 0..n {
            let mj: PMatrix = (0..n)
                .map(|i| {
                    (0..n)
                        .map(|k| {
                            if k == j {
                                rhs[i].clone()
                            } else {
                                matrix[i][k].clone()
                            }
                        })
                        .collect()
                })
                .collect();
            numerators.push(det(&mj));
        }
        // A denominator that is a unit (a constant times exponentials) is
        // divided out: the system is then polynomial in v and the atoms.
        let (numerators, denominator) = match unit_inverse(&denominator) {
            Some(inv) => (
                numerators.iter().map(|p| simplify(&(p * &inv))).collect(),
                Poly::one(),
            ),
            None => (numerators, denominator),
        };
        Ok(ClosedFormWeiNorman {
            order,
            inputs,
            v,
            b,
            matrix,
            numerators,
            denominator,
        })
    }

    /// The product order.
    pub fn order(&self) -> &[usize] {
        &self.order
    }

    /// The inputs.
    pub fn inputs(&self) -> &[usize] {
        &self.inputs
    }

    /// `M(v)`, entries polynomials in `v` and atoms.
    pub fn matrix(&self) -> &[Vec<Poly>] {
        &self.matrix
    }

    /// `det M(v)` (1 when constant): the chart is singular where it
    /// vanishes.
    pub fn denominator(&self) -> &Poly {
        &self.denominator
    }

    /// The numerators: `v_k' = numerators[k] / denominator`.
    pub fn numerators(&self) -> &[Poly] {
        &self.numerators
    }

    /// `v_k'` in the expression syntax: `N` or `(N)/(D)`.
    pub fn equation_strings(&self) -> Vec<String> {
        self.numerators
            .iter()
            .map(|nk| {
                if self.denominator == Poly::one() {
                    nk.to_string()
                } else if nk.is_zero() {
                    "0".into()
                } else {
                    format!("({nk})/({})", self.denominator)
                }
            })
            .collect()
    }

    /// Whether `v_k'` depends only on the `v`s before `k` in the order
    /// (through any atom of them).
    pub fn quadratures(&self) -> bool {
        let depends = |p: &Poly, j: usize| {
            p.variables().iter().any(|&x| {
                x == self.v[j]
                    || lie_core::transcendental::parse_atom(x).is_some_and(|(_, y)| y == self.v[j])
            })
        };
        self.order.iter().enumerate().all(|(pos, &k)| {
            (0..self.v.len()).all(|j| {
                self.order[..pos].contains(&j)
                    || !(depends(&self.numerators[k], j) || depends(&self.denominator, j))
            })
        })
    }

    /// `v'` at `(v, b)`, or `None` where `det M(v)` vanishes.
    pub fn eval(&self, v: &[f64], b: &[f64]) -> Option<Vec<f64>> {
        let vars: Vec<Var> = self.v.iter().chain(&self.b).copied().collect();
        let vals: Vec<f64> = v.iter().chain(b).copied().collect();
        let d = eval_atoms(&self.denominator, &vars, &vals).ok()?;
        if d == 0.0 {
            return None;
        }
        self.numerators
            .iter()
            .map(|p| eval_atoms(p, &vars, &vals).ok().map(|x| x / d))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wei_norman::NumericWeiNorman;
    use lie_core::catalogue;

    #[test]
    fn closed_forms_agree_with_the_numeric_right_hand_side() {
        for name in ["se2", "so3", "sl2", "aff1", "heisenberg", "rigid-body"] {
            let g = catalogue::by_name(name).unwrap();
            let n = g.dim();
            let orders: Vec<Vec<usize>> = vec![(0..n).collect(), (0..n).rev().collect()];
            for order in orders {
                let cf = ClosedFormWeiNorman::new(&g, Some(&order), None).unwrap();
                let num = NumericWeiNorman::new(&g, Some(&order)).unwrap();
                for k in 0..5 {
                    let v: Vec<f64> = (0..n)
                        .map(|i| 0.3 * (i as f64 + 1.0) - 0.2 * k as f64)
                        .collect();
                    let b: Vec<f64> = (0..n)
                        .map(|i| 1.0 - 0.4 * i as f64 + 0.1 * k as f64)
                        .collect();
                    let a = cf.eval(&v, &b).unwrap();
                    let e = num.rhs(&v, &b).unwrap();
                    for (x, y) in a.iter().zip(&e) {
                        assert!(
                            (x - y).abs() < 1e-12 * (1.0 + y.abs()),
                            "{name} {order:?}: {a:?} vs {e:?}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn printed_closed_forms_parse_back() {
        for name in ["se2", "so3", "sl2", "aff1"] {
            let cf =
                ClosedFormWeiNorman::new(&catalogue::by_name(name).unwrap(), None, None).unwrap();
            for p in cf
                .numerators()
                .iter()
                .chain(std::iter::once(cf.denominator()))
            {
                assert_eq!(&Poly::parse(&p.to_string()).unwrap(), p, "{name}: {p}");
            }
        }
    }

    #[test]
    fn so3_shows_its_singularity() {
        let cf = ClosedFormWeiNorman::new(&catalogue::so3(), None, None).unwrap();
        assert_eq!(cf.denominator().to_string(), "cos(v2)");
        // Near v2 = pi/2 the right-hand side blows up.
        let near = cf
            .eval(
                &[0.0, std::f64::consts::FRAC_PI_2 - 1e-9, 0.0],
                &[0.0, 0.0, 1.0],
            )
            .unwrap();
        assert!(near[2].abs() > 1e8, "{near:?}");
    }

    #[test]
    fn solvable_algebras_in_basis_order() {
        let se2 = ClosedFormWeiNorman::new(&catalogue::se2(), None, None).unwrap();
        assert_eq!(se2.denominator(), &Poly::one());
        assert!(se2.quadratures());
        let aff = ClosedFormWeiNorman::new(&catalogue::aff1(), None, None).unwrap();
        assert_eq!(aff.denominator(), &Poly::one());
        // In the order (a2, a1) the affine system is triangular.
        let aff = ClosedFormWeiNorman::new(&catalogue::aff1(), Some(&[1, 0]), None).unwrap();
        assert!(aff.quadratures());
        // sl2: the first equation is the Riccati equation, v3' = b3 exp(v2).
        let sl2 = ClosedFormWeiNorman::new(&catalogue::sl2(), None, None).unwrap();
        assert_eq!(
            sl2.numerators()[0],
            Poly::parse("b3*v1^2 + b2*v1 + b1").unwrap()
        );
        assert_eq!(sl2.numerators()[2], Poly::parse("b3*exp(v2)").unwrap());
        assert!(!sl2.quadratures());
    }
}
