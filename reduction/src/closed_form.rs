//! Closed-form Wei–Norman systems beyond nilpotent algebras.

use lie_core::transcendental::Atom;
use lie_core::{CompiledExprs, Expr, LieAlgebra, Poly, Rational, Var};

use crate::builder::WeiNormanBuilder;
use crate::error::ReductionError;
use crate::exp_poly::ExpPoly;
use crate::sequence::{NoQuadratureSequence, QuadratureObstacle, schedule};
use crate::wei_norman::{check_inputs, check_order};

/// A closed-form Wei–Norman system.
///
/// When every `ad(a_k)` of the factorisation has eigenvalues in
/// `{0, ±1, ±i}` — true for `se2`, `aff1`, `sl2` and `so3` in their standard
/// bases — each factor `exp(-v_k ad a_k)` of the fundamental expression
/// (eq_met_WN) has a closed form, derived from the minimal relation of
/// `A = ad(a_k)`:
///
/// - `A^m = 0`: `exp(tA) = sum_j t^j A^j / j!`;
/// - `A^2 = λ A`, `λ = ±1`: `exp(tA) = I + (e^(λt) - 1)/λ A`;
/// - `A^3 = -A`: `exp(tA) = I + sin(t) A + (1 - cos t) A^2`;
/// - `A^3 = A`: `exp(tA) = I + sinh(t) A + (cosh t - 1) A^2`;
///
/// with `t = -v_k`. `M(v)` is then a matrix of elementary expressions
/// ([`lie_core::Expr`]: polynomials in `v` and `exp(±v_k)`, `sin(v_k)`,
/// `cos(v_k)`), and `v' = M(v)^-1 b = adj(M) b / det M` exactly, each
/// `v_k'` an [`Expr`] in canonical form (a unit denominator, a constant
/// times exponentials, is absorbed by the numerator). Over their common
/// denominator ([`Expr::common_denominator`]) the equations are
/// `numerators[k] / denominator`; the denominator is kept visible: it is
/// the chart's singularity (`cos(v2)` for `so3`).
///
/// # Methods
///
/// - [`builder`](Self::builder): The builder of the closed-form system of `g`: the product order by [`WeiNormanBuilder::order`] (basis order by default) and the inputs by [`WeiNormanBuilder::inputs`] (all by default), by basis name or index; [`WeiNormanBuilder::build`] derives it
/// - [`order`](Self::order): The product order
/// - [`inputs`](Self::inputs): The inputs
/// - [`matrix`](Self::matrix): `M(v)`, entries expressions in `v` and atoms
/// - [`equations`](Self::equations): The right-hand sides `v_k'` as expressions
/// - [`denominator`](Self::denominator): The common denominator of the equations (1 when constant): the chart is singular where it vanishes
/// - [`numerators`](Self::numerators): The numerators: `v_k' = numerators[k] / denominator`
/// - [`equation_strings`](Self::equation_strings): `v_k'` in the expression syntax: `N` or `(N)/(D)`
/// - [`quadrature_sequence`](Self::quadrature_sequence): The sequence of quadratures that solves the system: each `v_k` in turn satisfies `v_k' = alpha v_k + beta` with `alpha`, `beta` functions of time and of the `v`s found before it (`alpha = 0`: one quadrature; otherwise an integrating factor)
/// - [`quadratures`](Self::quadratures): Whether the system is integrable by quadratures (see [`ClosedFormWeiNorman::quadrature_sequence`])
/// - [`solve_by_quadratures`](Self::solve_by_quadratures): Integrates the system by quadratures on one segment `[0, horizon]` from `v(0) = v0`, with controls `b` (basis-indexed, length `dim`; entries of non-inputs are ignored) given as exponential polynomials of the local time
/// - [`propagate_constant`](Self::propagate_constant): `v(s)` from `v(0) = v0` under constant controls `b` (basis-indexed), by [`ClosedFormWeiNorman::solve_by_quadratures`]
/// - [`eval`](Self::eval): `v'` at `(v, b)`, or `None` where the denominator vanishes (or for lengths other than `dim`)
///
/// # Examples
///
/// ```
/// use lie_reduction::ClosedFormWeiNorman;
/// use lie_core::{catalogue, Expr};
///
/// let wn = ClosedFormWeiNorman::builder(&catalogue::so3()).build().unwrap();
/// assert_eq!(wn.denominator().to_string(), "cos(v2)");
/// let eq = wn.equation_strings();
/// assert!(eq[0].contains("/(cos(v2))"), "{}", eq[0]);
/// // The same right-hand side as one expression.
/// assert_eq!(wn.equations()[0], Expr::parse(&eq[0]).unwrap());
/// ```
#[derive(Clone, Debug)]
pub struct ClosedFormWeiNorman {
    order: Vec<usize>,
    inputs: Vec<usize>,
    v: Vec<Var>,
    b: Vec<Var>,
    matrix: Vec<Vec<Expr>>,
    equations: Vec<Expr>,
    numerators: Vec<Poly>,
    denominator: Poly,
    /// The equations and the denominator, compiled over `v, b`.
    compiled: CompiledExprs,
}

type EMatrix = Vec<Vec<Expr>>;

fn q_to_e(a: &[Vec<Rational>]) -> EMatrix {
    a.iter()
        .map(|r| r.iter().map(|c| Expr::constant(c.clone())).collect())
        .collect()
}

fn mat_mul(a: &EMatrix, b: &EMatrix) -> EMatrix {
    let n = a.len();
    (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    (0..n)
                        .filter(|&k| !a[i][k].is_zero() && !b[k][j].is_zero())
                        .fold(Expr::zero(), |s, k| s + &a[i][k] * &b[k][j])
                })
                .collect()
        })
        .collect()
}

fn lin(terms: &[(Expr, &EMatrix)], n: usize) -> EMatrix {
    let mut out = vec![vec![Expr::zero(); n]; n];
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

fn identity(n: usize) -> EMatrix {
    (0..n)
        .map(|i| {
            (0..n)
                .map(|j| if i == j { Expr::one() } else { Expr::zero() })
                .collect()
        })
        .collect()
}

fn is_zero(m: &EMatrix) -> bool {
    m.iter().flatten().all(Expr::is_zero)
}

/// `exp(-v A)` in closed form, or `None` when `A` fits none of the cases.
fn exp_closed(a: &[Vec<Rational>], v: Var) -> Option<EMatrix> {
    let n = a.len();
    let am = q_to_e(a);
    let a2 = mat_mul(&am, &am);
    let a3 = mat_mul(&a2, &am);
    let id = identity(n);
    let one = Expr::one();
    let t = -Expr::var(v);
    // Nilpotent.
    let mut powers = vec![id.clone()];
    for _ in 0..n {
        let next = mat_mul(powers.last().expect("non-empty"), &am);
        if is_zero(&next) {
            let mut out = vec![vec![Expr::zero(); n]; n];
            let mut fact = Rational::ONE;
            let mut tj = Expr::one();
            for (j, p) in powers.iter().enumerate() {
                if j > 0 {
                    fact = &fact * &Rational::from(j as i64);
                    tj = &tj * &t;
                }
                let c = tj.scale(&fact.recip().expect("j! > 0"));
                out = lin(&[(one.clone(), &out), (c, p)], n);
            }
            return Some(out);
        }
        powers.push(next);
    }
    let atom = |kind| Expr::var(lie_core::transcendental::atom(kind, v));
    let (ep, en) = (atom(Atom::Exp), atom(Atom::ExpNeg));
    let (s, c) = (atom(Atom::Sin), atom(Atom::Cos));
    for lambda in [1i64, -1] {
        let l = Expr::constant(Rational::from(lambda));
        if mat_eq(&a2, &lin(&[(l, &am)], n)) {
            // e^(λ t) with t = -v.
            let e = if lambda == 1 { en.clone() } else { ep.clone() };
            let coef = (&e - &one).scale(&Rational::from(lambda));
            return Some(lin(&[(one.clone(), &id), (coef, &am)], n));
        }
    }
    if mat_eq(&a3, &lin(&[(-one.clone(), &am)], n)) {
        // sin(-v) = -sin v, cos(-v) = cos v.
        return Some(lin(&[(one.clone(), &id), (-s, &am), (&one - &c, &a2)], n));
    }
    if mat_eq(&a3, &am) {
        let half = Rational::new(1, 2);
        let sinh = (&en - &ep).scale(&half);
        let cosh = (&en + &ep).scale(&half);
        return Some(lin(
            &[(one.clone(), &id), (sinh, &am), (&cosh - &one, &a2)],
            n,
        ));
    }
    None
}

fn mat_eq(a: &EMatrix, b: &EMatrix) -> bool {
    a.iter()
        .flatten()
        .zip(b.iter().flatten())
        .all(|(x, y)| x == y)
}

/// The determinant by cofactors along the first row.
fn det(m: &EMatrix) -> Expr {
    let n = m.len();
    if n == 1 {
        return m[0][0].clone();
    }
    let mut s = Expr::zero();
    for j in 0..n {
        if m[0][j].is_zero() {
            continue;
        }
        let minor: EMatrix = (1..n)
            .map(|i| {
                (0..n)
                    .filter(|&k| k != j)
                    .map(|k| m[i][k].clone())
                    .collect()
            })
            .collect();
        let term = &m[0][j] * &det(&minor);
        s = if j % 2 == 0 { s + term } else { s - term };
    }
    s
}

impl ClosedFormWeiNorman {
    /// The builder of the closed-form system of `g`: the product order by
    /// [`WeiNormanBuilder::order`] (basis order by default) and the inputs
    /// by [`WeiNormanBuilder::inputs`] (all by default), by basis name or
    /// index; [`WeiNormanBuilder::build`] derives it.
    pub fn builder(g: &LieAlgebra) -> WeiNormanBuilder<'_, ClosedFormWeiNorman> {
        WeiNormanBuilder::new(g)
    }

    /// Derives the closed-form system of `g` in `order` with controls on
    /// `inputs`.
    ///
    /// # Errors
    ///
    /// [`ReductionError::BadList`] for a bad order or inputs,
    /// [`ReductionError::NotPolynomial`] when some `ad(a_k)` has eigenvalues
    /// outside `{0, ±1, ±i}` or the algebra is too large for the cofactor
    /// formula (dimension above 4).
    pub(crate) fn derive(
        g: &LieAlgebra,
        order: Vec<usize>,
        inputs: Vec<usize>,
    ) -> Result<ClosedFormWeiNorman, ReductionError> {
        let n = g.dim();
        check_order(g, &order)?;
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
        let mut cols: Vec<Vec<Expr>> = vec![Vec::new(); n];
        let mut prefix = identity(n);
        for (pos, &k) in order.iter().enumerate() {
            cols[k] = (0..n).map(|i| prefix[i][k].clone()).collect();
            prefix = mat_mul(&prefix, &factors[pos]);
        }
        let matrix: EMatrix = (0..n)
            .map(|i| (0..n).map(|j| cols[j][i].clone()).collect())
            .collect();
        let det_m = det(&matrix);
        let mut rhs = vec![Expr::zero(); n];
        for &i in &inputs {
            rhs[i] = Expr::var(b[i]);
        }
        // Cramer: v_j' = det(M with column j replaced by b) / det M.
        let mut equations = Vec::with_capacity(n);
        for j in 0..n {
            let mj: EMatrix = (0..n)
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
            // M(v) is invertible near v = 0 (M(0) = I): det M is not zero.
            equations.push(det(&mj).div(&det_m).expect("det M(0) = 1"));
        }
        let (numerators, factors) = Expr::common_denominator(&equations);
        let denominator = factors
            .iter()
            .fold(Poly::one(), |acc, (f, k)| &acc * &f.pow(*k));
        let vars: Vec<Var> = v.iter().chain(&b).copied().collect();
        let mut compiled_exprs = equations.clone();
        compiled_exprs.push(Expr::from_poly(denominator.clone()));
        let compiled = CompiledExprs::new(&compiled_exprs, &vars)
            .expect("the equations are in v, b and atoms of v");
        Ok(ClosedFormWeiNorman {
            order,
            inputs,
            v,
            b,
            matrix,
            equations,
            numerators,
            denominator,
            compiled,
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

    /// `M(v)`, entries expressions (polynomials) in `v` and atoms.
    pub fn matrix(&self) -> &[Vec<Expr>] {
        &self.matrix
    }

    /// The right-hand sides: `v_k' = equations[k]`, in canonical form.
    pub fn equations(&self) -> &[Expr] {
        &self.equations
    }

    /// The common denominator of the equations (1 when constant): the
    /// chart is singular where it vanishes.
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

    /// The basis indices of the `v`s that `p` depends on, directly or
    /// through an atom; `atoms` only through an atom.
    fn dependencies(&self, p: &Poly) -> (Vec<usize>, Vec<usize>) {
        let (mut all, mut atoms) = (Vec::new(), Vec::new());
        for x in p.variables() {
            if let Some(j) = self.v.iter().position(|&y| y == x) {
                all.push(j);
            } else if let Some((_, y)) = lie_core::transcendental::parse_atom(x) {
                if let Some(j) = self.v.iter().position(|&z| z == y) {
                    all.push(j);
                    atoms.push(j);
                }
            }
        }
        all.sort_unstable();
        all.dedup();
        (all, atoms)
    }

    /// The sequence of quadratures that solves the system: each `v_k` in
    /// turn satisfies `v_k' = alpha v_k + beta` with `alpha`, `beta`
    /// functions of time and of the `v`s found before it (`alpha = 0`: one
    /// quadrature; otherwise an integrating factor). Preference goes to the
    /// factorisation order. Without one, the error names the first `v_k`
    /// that cannot be reached, a `v_j` it depends on and why.
    pub fn quadrature_sequence(&self) -> Result<Vec<usize>, NoQuadratureSequence> {
        let (den_deps, _) = self.dependencies(&self.denominator);
        schedule(&self.order, |k, done| {
            let num = &self.numerators[k];
            let (mut deps, atoms) = self.dependencies(num);
            deps.extend(&den_deps);
            if let Some(j) = deps.iter().copied().find(|&j| !done.contains(&j) && j != k) {
                return Some((j, QuadratureObstacle::DependsOnLater));
            }
            let reason = if atoms.contains(&k) {
                QuadratureObstacle::InAtom
            } else if den_deps.contains(&k) {
                QuadratureObstacle::InDenominator
            } else if num.degree_in(self.v[k]) > 1
                || !self
                    .dependencies(&num.derivative(self.v[k]))
                    .0
                    .iter()
                    .all(|j| done.contains(j))
            {
                QuadratureObstacle::NonLinear
            } else {
                return None;
            };
            Some((k, reason))
        })
    }

    /// Whether the system is integrable by quadratures (see
    /// [`ClosedFormWeiNorman::quadrature_sequence`]).
    pub fn quadratures(&self) -> bool {
        self.quadrature_sequence().is_ok()
    }

    /// Integrates the system by quadratures on one segment `[0, horizon]`
    /// from `v(0) = v0`, with controls `b` (basis-indexed, length `dim`;
    /// entries of non-inputs are ignored) given as exponential polynomials
    /// of the local time. Returns each `v_k(t)` as an exponential
    /// polynomial, exact up to rounding on the segment.
    ///
    /// # Errors
    ///
    /// [`ReductionError::Dimension`] for bad lengths;
    /// [`ReductionError::Controls`] for a non-finite `v0` or horizon;
    /// [`ReductionError::NotByQuadratures`] when no sequence of quadratures
    /// exists; [`ReductionError::NotElementary`] when an atom's argument is
    /// not affine in time (e.g. `cos(v1)` under a non-constant `b1`) or an
    /// integrating factor is not `e^(at)`.
    ///
    /// # Examples
    ///
    /// ```
    /// use lie_core::catalogue;
    /// use lie_reduction::{ClosedFormWeiNorman, ExpPoly};
    ///
    /// // se(2): rotation rate 1, forward speed 1 for time pi: half a turn.
    /// let wn = ClosedFormWeiNorman::builder(&catalogue::se2()).inputs(&[0, 1]).build().unwrap();
    /// let b = [ExpPoly::constant(1.0), ExpPoly::constant(1.0), ExpPoly::zero()];
    /// let v = wn.solve_by_quadratures(&[0.0; 3], &b, 4.0).unwrap();
    /// let pi = std::f64::consts::PI;
    /// assert!((v[1].eval(pi) - 0.0).abs() < 1e-15); // ∫ cos
    /// assert!((v[2].eval(pi) - 2.0).abs() < 1e-15); // ∫ sin
    /// ```
    pub fn solve_by_quadratures(
        &self,
        v0: &[f64],
        b: &[ExpPoly],
        horizon: f64,
    ) -> Result<Vec<ExpPoly>, ReductionError> {
        let n = self.v.len();
        for (what, got) in [("v0", v0.len()), ("b", b.len())] {
            if got != n {
                return Err(ReductionError::Dimension {
                    what: what.into(),
                    expected: n,
                    got,
                });
            }
        }
        if !horizon.is_finite() || horizon < 0.0 || v0.iter().any(|x| !x.is_finite()) {
            return Err(ReductionError::Controls {
                segment: 0,
                detail: format!(
                    "the start v0 = {v0:?} and the duration {horizon} must be finite (duration >= 0)"
                ),
            });
        }
        let seq = self.quadrature_sequence().map_err(|e| {
            let hint = if e.blocked_by == e.equation {
                " (it enters its own equation non-linearly or through an atom)".into()
            } else {
                String::new()
            };
            e.into_error(self.order_string(), hint)
        })?;
        let den = self
            .denominator
            .as_constant()
            .map(|c| c.to_f64())
            .ok_or_else(|| ReductionError::NotElementary {
                var: seq[0] + 1,
                detail: format!("the denominator {} is not constant", self.denominator),
            })?;
        let mut sol: Vec<Option<ExpPoly>> = vec![None; n];
        for &k in &seq {
            let num = &self.numerators[k];
            let alpha = num.derivative(self.v[k]);
            let beta = num.substitute_one(self.v[k], &Poly::zero());
            let a = self
                .substitute(&alpha, &sol, b, horizon, k)?
                .scale(1.0 / den);
            let beta = self
                .substitute(&beta, &sol, b, horizon, k)?
                .scale(1.0 / den);
            let vk = if a.is_zero() {
                ExpPoly::constant(v0[k]).add(&beta.integral(horizon))
            } else {
                let (a0, _) = a.as_affine().filter(|c| c.1 == 0.0).ok_or_else(|| {
                    ReductionError::NotElementary {
                        var: k + 1,
                        detail: format!(
                            "the coefficient of v{} in its own equation, {alpha}, is not constant in time",
                            k + 1
                        ),
                    }
                })?;
                let up = ExpPoly::exp_affine(0.0, a0, horizon);
                let down = ExpPoly::exp_affine(0.0, -a0, horizon);
                up.mul(&ExpPoly::constant(v0[k]).add(&down.mul(&beta).integral(horizon)))
            };
            sol[k] = Some(vk);
        }
        Ok(sol
            .into_iter()
            .map(|s| s.expect("every v solved"))
            .collect())
    }

    /// `v(s)` from `v(0) = v0` under constant controls `b` (basis-indexed),
    /// by [`ClosedFormWeiNorman::solve_by_quadratures`].
    ///
    /// # Errors
    ///
    /// As [`ClosedFormWeiNorman::solve_by_quadratures`], and
    /// [`ReductionError::Controls`] for non-finite controls.
    pub fn propagate_constant(
        &self,
        v0: &[f64],
        b: &[f64],
        s: f64,
    ) -> Result<Vec<f64>, ReductionError> {
        if let Some(i) = b.iter().position(|x| !x.is_finite()) {
            return Err(ReductionError::Controls {
                segment: 0,
                detail: format!("b{} = {} is not finite", i + 1, b[i]),
            });
        }
        let bp: Vec<ExpPoly> = b.iter().map(|&x| ExpPoly::constant(x)).collect();
        Ok(self
            .solve_by_quadratures(v0, &bp, s)?
            .iter()
            .map(|f| f.eval(s))
            .collect())
    }

    fn order_string(&self) -> String {
        self.order
            .iter()
            .map(|&i| format!("a{}", i + 1))
            .collect::<Vec<_>>()
            .join(",")
    }

    /// `p` with the solved `v`s, their atoms and the controls substituted.
    fn substitute(
        &self,
        p: &Poly,
        sol: &[Option<ExpPoly>],
        b: &[ExpPoly],
        horizon: f64,
        k: usize,
    ) -> Result<ExpPoly, ReductionError> {
        use lie_core::transcendental::parse_atom;
        let mut out = ExpPoly::zero();
        for (m, c) in p.terms() {
            let mut f = ExpPoly::constant(c.to_f64());
            for &(x, e) in m.pairs() {
                let base = if let Some(j) = self.v.iter().position(|&y| y == x) {
                    sol[j].clone().expect("scheduled after its dependencies")
                } else if let Some(j) = self.b.iter().position(|&y| y == x) {
                    if self.inputs.contains(&j) {
                        b[j].clone()
                    } else {
                        ExpPoly::zero()
                    }
                } else if let Some((kind, y)) = parse_atom(x) {
                    let j = self
                        .v
                        .iter()
                        .position(|&z| z == y)
                        .expect("atoms are of the v's");
                    let vj = sol[j].as_ref().expect("scheduled after its dependencies");
                    let (c0, c1) = vj.as_affine().ok_or_else(|| ReductionError::NotElementary {
                        var: k + 1,
                        detail: format!(
                            "its equation has {x}, and v{}(t) is not affine in time (non-constant controls)",
                            j + 1
                        ),
                    })?;
                    match kind {
                        Atom::Exp => ExpPoly::exp_affine(c0, c1, horizon),
                        Atom::ExpNeg => ExpPoly::exp_affine(-c0, -c1, horizon),
                        Atom::Sin => ExpPoly::sin_affine(c0, c1, horizon),
                        Atom::Cos => ExpPoly::cos_affine(c0, c1, horizon),
                    }
                } else {
                    return Err(ReductionError::NotElementary {
                        var: k + 1,
                        detail: format!("its equation has the unknown variable {x}"),
                    });
                };
                f = f.mul(&base.pow(e));
            }
            out = out.add(&f);
        }
        Ok(out)
    }

    /// `v'` at `(v, b)`, or `None` where the denominator vanishes (or for
    /// lengths other than `dim`).
    pub fn eval(&self, v: &[f64], b: &[f64]) -> Option<Vec<f64>> {
        if v.len() != self.v.len() || b.len() != self.b.len() {
            return None;
        }
        let vals: Vec<f64> = v.iter().chain(b).copied().collect();
        let mut out = self.compiled.eval(&vals);
        match out.pop() {
            Some(d) if d != 0.0 => Some(out),
            _ => None,
        }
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
                let cf = ClosedFormWeiNorman::builder(&g)
                    .order(&order)
                    .build()
                    .unwrap();
                let num = NumericWeiNorman::builder(&g).order(&order).build().unwrap();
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
            let cf = ClosedFormWeiNorman::builder(&catalogue::by_name(name).unwrap())
                .build()
                .unwrap();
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
        let cf = ClosedFormWeiNorman::builder(&catalogue::so3())
            .build()
            .unwrap();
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
        let se2 = ClosedFormWeiNorman::builder(&catalogue::se2())
            .build()
            .unwrap();
        assert_eq!(se2.denominator(), &Poly::one());
        assert!(se2.quadratures());
        let aff = ClosedFormWeiNorman::builder(&catalogue::aff1())
            .build()
            .unwrap();
        assert_eq!(aff.denominator(), &Poly::one());
        // In the order (a2, a1) the affine system is triangular.
        let aff = ClosedFormWeiNorman::builder(&catalogue::aff1())
            .order(&[1, 0])
            .build()
            .unwrap();
        assert!(aff.quadratures());
        // sl2: the first equation is the Riccati equation, v3' = b3 exp(v2).
        let sl2 = ClosedFormWeiNorman::builder(&catalogue::sl2())
            .build()
            .unwrap();
        assert_eq!(
            sl2.numerators()[0],
            Poly::parse("b3*v1^2 + b2*v1 + b1").unwrap()
        );
        assert_eq!(sl2.numerators()[2], Poly::parse("b3*exp(v2)").unwrap());
        assert!(!sl2.quadratures());
    }

    /// `v(h)` by DOP853 on the closed-form right-hand side (rtol 1e-13).
    fn numeric(cf: &ClosedFormWeiNorman, v0: &[f64], b: &[ExpPoly], h: f64) -> Vec<f64> {
        let opts = lie_ode::Options {
            rtol: 1e-13,
            atol: 1e-15,
            ..Default::default()
        };
        lie_ode::integrate(
            |t, v, dv| {
                let bt: Vec<f64> = b.iter().map(|f| f.eval(t)).collect();
                dv.copy_from_slice(&cf.eval(v, &bt).ok_or("singular")?);
                Ok(())
            },
            0.0,
            v0,
            h,
            &opts,
        )
        .unwrap()
        .y
    }

    #[test]
    fn quadratures_agree_with_numeric_integration() {
        let cases: Vec<(&str, Vec<usize>)> = vec![
            ("se2", vec![0, 1, 2]),
            ("se2", vec![0, 2, 1]),
            ("aff1", vec![0, 1]),
            ("aff1", vec![1, 0]),
            ("heisenberg", vec![0, 1, 2]),
            ("rigid-body", vec![0, 1, 2, 3]),
        ];
        for (name, order) in cases {
            let g = catalogue::by_name(name).unwrap();
            let n = g.dim();
            let cf = ClosedFormWeiNorman::builder(&g)
                .order(&order)
                .build()
                .unwrap();
            assert!(cf.quadratures(), "{name} {order:?}");
            for k in 0..6 {
                let kf = k as f64;
                // Constant controls, including a vanishing rate (k = 0).
                let mut b: Vec<ExpPoly> = (0..n)
                    .map(|i| ExpPoly::constant(0.7 - 0.3 * i as f64 + 0.25 * kf))
                    .collect();
                if k == 0 {
                    b[0] = ExpPoly::zero();
                }
                let v0: Vec<f64> = (0..n).map(|i| 0.1 * i as f64 - 0.05 * kf).collect();
                let h = 0.5 + 0.4 * kf;
                let v = cf.solve_by_quadratures(&v0, &b, h).unwrap();
                let e = numeric(&cf, &v0, &b, h);
                for i in 0..n {
                    assert!(
                        (v[i].eval(h) - e[i]).abs() < 1e-11 * (1.0 + e[i].abs()),
                        "{name} {order:?} k={k}: v{} {} vs {}",
                        i + 1,
                        v[i].eval(h),
                        e[i]
                    );
                    assert!((v[i].eval(0.0) - v0[i]).abs() < 1e-14);
                }
            }
        }
    }

    #[test]
    fn polynomial_controls_where_they_stay_out_of_the_atoms() {
        // se2 with a constant rotation rate and polynomial translations.
        let cf = ClosedFormWeiNorman::builder(&catalogue::se2())
            .build()
            .unwrap();
        let b = [
            ExpPoly::constant(1.3),
            ExpPoly::polynomial(&[0.5, -1.0, 0.25]),
            ExpPoly::polynomial(&[0.0, 2.0]),
        ];
        let v0 = [0.2, -0.1, 0.4];
        let v = cf.solve_by_quadratures(&v0, &b, 2.0).unwrap();
        let e = numeric(&cf, &v0, &b, 2.0);
        for i in 0..3 {
            assert!((v[i].eval(2.0) - e[i]).abs() < 1e-11, "{i}");
        }
        // A non-constant rotation rate puts a non-affine v1 in cos(v1).
        let b = [
            ExpPoly::polynomial(&[1.0, 1.0]),
            ExpPoly::constant(1.0),
            ExpPoly::zero(),
        ];
        let err = cf.solve_by_quadratures(&v0, &b, 1.0).unwrap_err();
        assert!(
            matches!(err, ReductionError::NotElementary { var: 2, .. }),
            "{err}"
        );
        assert!(err.to_string().contains("cos(v1)"), "{err}");
    }

    #[test]
    fn quadrature_sequences_and_their_failures() {
        let se2 = ClosedFormWeiNorman::builder(&catalogue::se2())
            .build()
            .unwrap();
        assert_eq!(se2.quadrature_sequence(), Ok(vec![0, 1, 2]));
        // aff1 in basis order: v1' = b2 v1 + b1 needs v2's equation only
        // through the constant b2: an integrating factor.
        let aff = ClosedFormWeiNorman::builder(&catalogue::aff1())
            .build()
            .unwrap();
        assert_eq!(aff.quadrature_sequence(), Ok(vec![0, 1]));
        // se2 with the rotation last: v2 and v3 are coupled.
        let rot_last = ClosedFormWeiNorman::builder(&catalogue::se2())
            .order(&[1, 2, 0])
            .build()
            .unwrap();
        assert_eq!(
            rot_last.quadrature_sequence(),
            Err(NoQuadratureSequence {
                equation: 1,
                blocked_by: 2,
                reason: QuadratureObstacle::DependsOnLater
            })
        );
        let b = [ExpPoly::constant(1.0), ExpPoly::zero(), ExpPoly::zero()];
        let err = rot_last
            .solve_by_quadratures(&[0.0; 3], &b, 1.0)
            .unwrap_err();
        assert!(
            matches!(
                err,
                ReductionError::NotByQuadratures {
                    var: 2,
                    depends: 3,
                    ..
                }
            ),
            "{err}"
        );
        // sl2: the Riccati equation v1' = b3 v1^2 + ... is not linear in v1.
        let sl2 = ClosedFormWeiNorman::builder(&catalogue::sl2())
            .build()
            .unwrap();
        assert_eq!(
            sl2.quadrature_sequence(),
            Err(NoQuadratureSequence {
                equation: 0,
                blocked_by: 0,
                reason: QuadratureObstacle::NonLinear
            })
        );
        // so3: the denominator cos(v2) couples everything.
        let so3 = ClosedFormWeiNorman::builder(&catalogue::so3())
            .build()
            .unwrap();
        assert!(so3.quadrature_sequence().is_err());
        // Bad input.
        let err = se2
            .propagate_constant(&[0.0; 3], &[f64::NAN, 0.0, 0.0], 1.0)
            .unwrap_err();
        assert!(matches!(err, ReductionError::Controls { .. }), "{err}");
        assert!(err.to_string().contains("b1 = NaN is not finite"), "{err}");
        let err = se2
            .propagate_constant(&[0.0; 3], &[0.0; 3], f64::INFINITY)
            .unwrap_err();
        assert!(matches!(err, ReductionError::Controls { .. }), "{err}");
        let err = se2
            .propagate_constant(&[0.0; 2], &[0.0; 3], 1.0)
            .unwrap_err();
        assert!(matches!(err, ReductionError::Dimension { .. }), "{err}");
    }
}
