//! The Wei–Norman method.

use nalgebra::{DMatrix, DVector};

use lie_core::{LieAlgebra, Poly, Progress, Var};
use lie_groups::exp_ad_sparse;

use crate::builder::WeiNormanBuilder;
use crate::error::ReductionError;
use crate::sequence::{NoQuadratureSequence, QuadratureObstacle, schedule};

/// The exact Wei–Norman system.
///
/// The solution of `g' g^-1 = -sum_a b_a(t) a_a` (eqingr) from the identity
/// is written `g(t) = prod_(a in order) exp(-v_a(t) a_a)`, `v(0) = 0`, with
/// `v_a` indexed by the basis position of `a_a` whatever its place in the
/// product. Substituting gives the fundamental expression (eq_met_WN),
///
/// ```text
/// sum_a v_a' ( prod_(b before a) exp(-v_b ad(a_b)) ) a_a = sum_a b_a a_a,
/// ```
///
/// a linear system `M(v) v' = b` whose column `a` is
/// `prod_(b before a) exp(-v_b ad(a_b)) a_a`. [`WeiNorman`] derives it
/// exactly: `M(v)` by finite series of `ad` (nilpotent algebras), and
/// `v' = M(v)^-1 b` by forward substitution when `M` is unitriangular in the
/// product order (every adapted order) or by the finite Neumann series of a
/// nilpotent `M - I` otherwise. [`WeiNorman::quadrature_sequence`] finds
/// an order in which each `v_k'` depends only on the `v`s found before it,
/// so that the system is integrable by quadratures (or says which equation
/// blocks it); [`WeiNormanBuilder::adapted_order`] picks an adapted
/// (Malcev-type) product order, in which it always is. For any algebra,
/// [`NumericWeiNorman`] evaluates `M(v)` by matrix exponentials of `ad`,
/// with `det M(v)` exposed (it vanishes where the chart is singular).
///
/// # Methods
///
/// - [`builder`](Self::builder): The builder of the system of the nilpotent algebra `g`: the product order ([`WeiNormanBuilder::order`], basis order by default, or [`WeiNormanBuilder::adapted_order`]) and the inputs with non-zero controls `b_a` ([`WeiNormanBuilder::inputs`], all by default), by basis name or index; [`WeiNormanBuilder::build`] derives it
/// - [`algebra`](Self::algebra): The algebra
/// - [`order`](Self::order): The product order (basis indices)
/// - [`inputs`](Self::inputs): The inputs (basis indices with non-zero controls)
/// - [`v_vars`](Self::v_vars): The unknowns `v1..vn`
/// - [`b_vars`](Self::b_vars): The controls `b1..bn`
/// - [`matrix`](Self::matrix): `M(v)`: entry `[i][j]` is the coefficient of `a_i` in column `j`
/// - [`equations`](Self::equations): `v_1' .. v_n'` as polynomials in `v` and the input `b`s
/// - [`quadrature_sequence`](Self::quadrature_sequence): The sequence of quadratures that solves the system: each `v_k'` depends only on the `v`s found before it, so `v_k` is one quadrature
/// - [`quadratures`](Self::quadratures): Whether the product order itself is a sequence of quadratures (see [`WeiNorman::quadrature_sequence`])
/// - [`order_names`](Self::order_names): The basis names in the product order
///
/// # Examples
///
/// The rigid body with two oscillators, (sist_vs_rb_two_oscil):
///
/// ```
/// use lie_reduction::WeiNorman;
/// use lie_core::{catalogue, Poly};
///
/// let wn = WeiNorman::builder(&catalogue::rigid_body()).inputs(&["a1", "a2"]).build().unwrap();
/// let p = |s: &str| Poly::parse(s).unwrap();
/// assert_eq!(wn.equations()[2], p("b2*v1"));
/// assert_eq!(wn.equations()[3], p("b2*v1*(v1/2 + v2)"));
/// assert!(wn.quadratures());
/// ```
#[derive(Clone, Debug)]
pub struct WeiNorman {
    algebra: LieAlgebra,
    order: Vec<usize>,
    inputs: Vec<usize>,
    v: Vec<Var>,
    b: Vec<Var>,
    matrix: Vec<Vec<Poly>>,
    equations: Vec<Poly>,
}

pub(crate) fn names(g: &LieAlgebra, idx: &[usize]) -> String {
    idx.iter()
        .map(|&i| g.basis().get(i).map_or("?", String::as_str))
        .collect::<Vec<_>>()
        .join(",")
}

/// Checks that `order` is a permutation of the basis.
pub(crate) fn check_order(g: &LieAlgebra, order: &[usize]) -> Result<(), ReductionError> {
    lie_groups::Coordinates::second_with_order(g, order)?;
    Ok(())
}

/// Checks that `inputs` are distinct basis indices.
pub(crate) fn check_inputs(g: &LieAlgebra, inputs: &[usize]) -> Result<(), ReductionError> {
    let bad = |reason: String| ReductionError::BadList {
        what: "inputs".into(),
        given: names(g, inputs),
        basis: g.basis().join(","),
        reason,
    };
    let mut seen = vec![false; g.dim()];
    for &i in inputs {
        if i >= g.dim() {
            return Err(bad(format!("index {i} is out of range")));
        }
        if std::mem::replace(&mut seen[i], true) {
            return Err(bad(format!("{} appears twice", g.basis()[i])));
        }
    }
    if inputs.is_empty() {
        return Err(bad("at least one input is needed".into()));
    }
    Ok(())
}

impl WeiNorman {
    /// The builder of the system of the nilpotent algebra `g`: the product
    /// order ([`WeiNormanBuilder::order`], basis order by default, or
    /// [`WeiNormanBuilder::adapted_order`]) and the inputs with non-zero
    /// controls `b_a` ([`WeiNormanBuilder::inputs`], all by default), by
    /// basis name or index; [`WeiNormanBuilder::build`] derives it.
    pub fn builder(g: &LieAlgebra) -> WeiNormanBuilder<'_, WeiNorman> {
        WeiNormanBuilder::new(g)
    }

    /// Derives the system of the nilpotent algebra `g` in `order` with
    /// controls `b_a` for `a` in `inputs` (the others are zero).
    ///
    /// # Errors
    ///
    /// [`ReductionError::BadList`] for a bad order or inputs,
    /// [`ReductionError::NotPolynomial`] if `g` is not nilpotent or the
    /// system in this order is not polynomial (the message names an order
    /// that works).
    pub(crate) fn derive(
        g: &LieAlgebra,
        order: Vec<usize>,
        inputs: Vec<usize>,
        progress: &Progress,
    ) -> Result<WeiNorman, ReductionError> {
        WeiNorman::derive_within(g, order, inputs, WeiNorman::MAX_WORK, progress)
    }

    /// The largest [`WeiNorman::work_estimate`] derived: `2 * 10^8` term
    /// operations (`chained:119`; a few seconds).
    pub const MAX_WORK: u64 = 200_000_000;

    /// An estimate of the work of the exact derivation of `g`, before it
    /// starts: the columns of `M(v)` apply up to `n (n - 1) / 2`
    /// exponentials `exp(-v ad a)`, each a series of at most `step`
    /// brackets costing one operation per non-zero structure constant, so
    /// `n (n - 1) / 2 * step * nnz` term operations (`nnz` counts both
    /// `[a_i, a_j]` and `[a_j, a_i]`), plus `3 n^2` for the matrix `M(v)`
    /// itself, stored with all its entries (an empty entry costs about as
    /// much as three term operations; an abelian algebra of dimension
    /// 7500, about 1.4 GB, is near the limit); saturating. It tracks the
    /// time and the memory of the derivation (`chained:N` grows as `N^4`).
    /// Past
    /// [`WeiNorman::MAX_WORK`] the builder refuses with
    /// [`ReductionError::WorkLimit`].
    ///
    /// # Examples
    ///
    /// ```
    /// use lie_core::catalogue;
    /// use lie_reduction::WeiNorman;
    ///
    /// let g = catalogue::by_name("chained:60").unwrap();
    /// assert!(WeiNorman::work_estimate(&g) < WeiNorman::MAX_WORK);
    /// let g = catalogue::by_name("chained:200").unwrap();
    /// assert!(WeiNorman::work_estimate(&g) > WeiNorman::MAX_WORK);
    /// assert!(WeiNorman::builder(&g).build().unwrap_err().to_string().contains("limit"));
    /// // All brackets zero: the matrix's entries decide.
    /// let abelian = |n: usize| {
    ///     let names: Vec<String> = (0..n).map(|i| format!("e{i}")).collect();
    ///     let basis: Vec<&str> = names.iter().map(String::as_str).collect();
    ///     lie_core::LieAlgebra::from_brackets("abelian", &basis, &[]).unwrap()
    /// };
    /// assert!(WeiNorman::work_estimate(&abelian(7500)) < WeiNorman::MAX_WORK);
    /// let big = abelian(7600);
    /// assert!(WeiNorman::work_estimate(&big) > WeiNorman::MAX_WORK);
    /// assert!(WeiNorman::builder(&big).build().is_err());
    /// ```
    pub fn work_estimate(g: &LieAlgebra) -> u64 {
        let n = g.dim() as u64;
        let step = g.step().unwrap_or(g.dim()) as u64;
        let nnz: u64 = g.bracket_table().map(|(_, _, e)| 2 * e.len() as u64).sum();
        (n * n.saturating_sub(1) / 2)
            .saturating_mul(step)
            .saturating_mul(nnz.max(1))
            .saturating_add(n.saturating_mul(n).saturating_mul(3))
    }

    /// [`WeiNorman::derive`] with a work limit; `progress` is told the
    /// columns of `M(v)` done (of `n`) and checked after each.
    fn derive_within(
        g: &LieAlgebra,
        order: Vec<usize>,
        inputs: Vec<usize>,
        limit: u64,
        progress: &Progress,
    ) -> Result<WeiNorman, ReductionError> {
        let n = g.dim();
        check_order(g, &order)?;
        check_inputs(g, &inputs)?;
        let not_poly = |hint: String| ReductionError::NotPolynomial {
            algebra: g.name().to_string(),
            order: names(g, &order),
            hint,
        };
        let Some(step) = g.step() else {
            return Err(not_poly(" (the algebra is not nilpotent)".into()));
        };
        let work = WeiNorman::work_estimate(g);
        if work > limit {
            return Err(ReductionError::WorkLimit {
                what: format!("the exact Wei–Norman system of {}", g.name()),
                requested: work,
                limit,
                instead: "use the numeric right-hand side (NumericWeiNorman, `lie simulate --method direct`) or a smaller algebra",
            });
        }
        let v = Var::indexed("v", n);
        let b = Var::indexed("b", n);
        // Column order[k] of M: exp(-v_(o1) ad a_(o1)) ... exp(-v_(o(k-1)) ad a_(o(k-1))) a_(ok).
        // On sparse columns: a factor whose element brackets with nothing
        // in the column costs one search per entry.
        let mut rows: Vec<Vec<(usize, Poly)>> = vec![Vec::new(); n];
        for (k, &p) in order.iter().enumerate() {
            let mut col = vec![(p, Poly::one())];
            for &q in order[..k].iter().rev() {
                col = exp_ad_sparse(g, q, &-&Poly::var(v[q]), col, step)?;
            }
            for (i, c) in col {
                rows[i].push((p, c));
            }
            progress.tick(k as u64 + 1, n as u64)?;
        }
        let mut matrix: Vec<Vec<Poly>> = vec![vec![Poly::zero(); n]; n];
        for (i, row) in rows.iter().enumerate() {
            for (j, c) in row {
                matrix[i][*j] = c.clone();
            }
        }
        let mut rhs = vec![Poly::zero(); n];
        for &i in &inputs {
            rhs[i] = Poly::var(b[i]);
        }
        let hint = g
            .malcev_order()
            .map(|o| format!(" (an adapted order that works: [{}])", names(g, &o)))
            .unwrap_or_default();
        let equations = solve_unipotent(&rows, &order, &rhs).ok_or_else(|| not_poly(hint))?;
        Ok(WeiNorman {
            algebra: g.clone(),
            order,
            inputs,
            v,
            b,
            matrix,
            equations,
        })
    }

    /// The algebra.
    pub fn algebra(&self) -> &LieAlgebra {
        &self.algebra
    }

    /// The product order (basis indices).
    pub fn order(&self) -> &[usize] {
        &self.order
    }

    /// The inputs (basis indices with non-zero controls).
    pub fn inputs(&self) -> &[usize] {
        &self.inputs
    }

    /// The unknowns `v1..vn`.
    pub fn v_vars(&self) -> &[Var] {
        &self.v
    }

    /// The controls `b1..bn`.
    pub fn b_vars(&self) -> &[Var] {
        &self.b
    }

    /// `M(v)`: entry `[i][j]` is the coefficient of `a_i` in column `j`.
    pub fn matrix(&self) -> &[Vec<Poly>] {
        &self.matrix
    }

    /// `v_1' .. v_n'` as polynomials in `v` and the input `b`s.
    pub fn equations(&self) -> &[Poly] {
        &self.equations
    }

    /// The sequence of quadratures that solves the system: each `v_k'`
    /// depends only on the `v`s found before it, so `v_k` is one quadrature.
    /// The product order when it is such a sequence, else the first one in
    /// basis order. Without one, the error names the first equation of the
    /// product order that depends on a `v` not found before it.
    pub fn quadrature_sequence(&self) -> Result<Vec<usize>, NoQuadratureSequence> {
        let n = self.v.len();
        let blocker = |k: usize, done: &[usize]| {
            self.v
                .iter()
                .enumerate()
                .find(|&(j, &vj)| self.equations[k].contains_var(vj) && !done.contains(&j))
                .map(|(j, _)| (j, QuadratureObstacle::depending_on(k, j)))
        };
        let first_violation = self.order.iter().enumerate().find_map(|(pos, &k)| {
            blocker(k, &self.order[..pos]).map(|(j, reason)| NoQuadratureSequence {
                equation: k,
                blocked_by: j,
                reason,
            })
        });
        match first_violation {
            None => Ok(self.order.clone()),
            Some(e) => schedule(&(0..n).collect::<Vec<_>>(), blocker).map_err(|_| e),
        }
    }

    /// Whether the product order itself is a sequence of quadratures (see
    /// [`WeiNorman::quadrature_sequence`]).
    pub fn quadratures(&self) -> bool {
        self.quadrature_sequence()
            .is_ok_and(|seq| seq == self.order)
    }

    /// The basis names in the product order.
    pub fn order_names(&self) -> Vec<String> {
        self.order
            .iter()
            .map(|&i| self.algebra.basis()[i].clone())
            .collect()
    }
}

/// Solves `M w = rhs` for a polynomial `M` (sparse rows) that is
/// unitriangular in the given order (forward substitution), or whose `M -
/// I` is nilpotent (finite Neumann series); `None` otherwise. It costs the
/// non-zero entries of `M`.
pub(crate) fn solve_unipotent(
    m: &[Vec<(usize, Poly)>],
    order: &[usize],
    rhs: &[Poly],
) -> Option<Vec<Poly>> {
    let n = rhs.len();
    let mut position = vec![usize::MAX; n];
    for (k, &p) in order.iter().enumerate() {
        position[p] = k;
    }
    let unitriangular = order.iter().all(|&p| {
        let mut diagonal = false;
        let ok = m[p].iter().all(|(q, c)| {
            if *q == p {
                diagonal = *c == Poly::one();
                diagonal
            } else {
                position[*q] < position[p]
            }
        });
        ok && diagonal
    });
    if unitriangular {
        // Row p (position k): w_p = rhs_p - sum_(q before p) M[p][q] w_q.
        let mut w = vec![Poly::zero(); n];
        for &p in order {
            let mut s = rhs[p].clone();
            for (q, c) in &m[p] {
                if *q != p && !w[*q].is_zero() {
                    s = &s - &(c * &w[*q]);
                }
            }
            w[p] = s;
        }
        return Some(w);
    }
    // Neumann series: w = sum_k (-N)^k rhs with N = M - I nilpotent.
    let mut w = rhs.to_vec();
    let mut term = rhs.to_vec();
    for _ in 0..=n {
        let next: Vec<Poly> = (0..n)
            .map(|i| {
                let mut s = Poly::zero();
                let mut diagonal = false;
                for (j, c) in &m[i] {
                    let nij = if i == *j {
                        diagonal = true;
                        c - &Poly::one()
                    } else {
                        c.clone()
                    };
                    if !nij.is_zero() && !term[*j].is_zero() {
                        s = &s - &(&nij * &term[*j]);
                    }
                }
                if !diagonal && !term[i].is_zero() {
                    s = &s + &term[i];
                }
                s
            })
            .collect();
        if next.iter().all(Poly::is_zero) {
            return Some(w);
        }
        for (a, b) in w.iter_mut().zip(&next) {
            *a = &*a + b;
        }
        term = next;
    }
    None
}

/// The numeric Wei–Norman right-hand side for any algebra.
#[derive(Clone, Debug)]
pub struct NumericWeiNorman {
    ad: Vec<DMatrix<f64>>,
    order: Vec<usize>,
}

impl NumericWeiNorman {
    /// The builder of the numeric right-hand side of `g`: the product order
    /// by [`WeiNormanBuilder::order`] (basis order by default);
    /// [`WeiNormanBuilder::build`] assembles it.
    pub fn builder(g: &LieAlgebra) -> WeiNormanBuilder<'_, NumericWeiNorman> {
        WeiNormanBuilder::new(g)
    }

    /// For `g` in `order`.
    ///
    /// # Errors
    ///
    /// [`ReductionError::BadList`] for a bad order.
    pub(crate) fn derive(
        g: &LieAlgebra,
        order: Vec<usize>,
    ) -> Result<NumericWeiNorman, ReductionError> {
        let n = g.dim();
        check_order(g, &order)?;
        let ad = (0..n)
            .map(|i| {
                let a = g.ad(i);
                DMatrix::from_fn(n, n, |r, c| a[r][c].to_f64())
            })
            .collect();
        Ok(NumericWeiNorman { ad, order })
    }

    /// The dimension.
    pub fn dim(&self) -> usize {
        self.ad.len()
    }

    /// The product order.
    pub fn order(&self) -> &[usize] {
        &self.order
    }

    /// `M(v)` (column `a`: `prod_(b before a) exp(-v_b ad a_b) a_a`).
    pub fn matrix(&self, v: &[f64]) -> DMatrix<f64> {
        let n = self.dim();
        let mut m = DMatrix::zeros(n, n);
        let mut p = DMatrix::<f64>::identity(n, n);
        for &k in &self.order {
            m.set_column(k, &p.column(k));
            if v[k] != 0.0 {
                p *= (&self.ad[k] * -v[k]).exp();
            }
        }
        m
    }

    /// `det M(v)`.
    pub fn det(&self, v: &[f64]) -> f64 {
        self.matrix(v).determinant()
    }

    /// `v' = M(v)^-1 b` into `out`; `None` when `M(v)` is singular.
    pub fn rhs(&self, v: &[f64], b: &[f64]) -> Option<Vec<f64>> {
        let m = self.matrix(v);
        let x = m.lu().solve(&DVector::from_column_slice(b))?;
        Some(x.iter().copied().collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use lie_core::catalogue;

    fn p(s: &str) -> Poly {
        Poly::parse(s).unwrap()
    }

    #[test]
    fn the_work_limit_is_checked_before_the_work() {
        let g = catalogue::by_name("chained:12").unwrap();
        let h = catalogue::by_name("chained:13").unwrap();
        let (wg, wh) = (WeiNorman::work_estimate(&g), WeiNorman::work_estimate(&h));
        assert!(wg < wh);
        let order = |n: usize| (0..n).collect::<Vec<_>>();
        // Just under the limit it runs, just over it is an error naming it.
        let ok = WeiNorman::derive_within(&g, order(12), order(12), wg, &Progress::new()).unwrap();
        assert_eq!(ok.equations()[2], p("b2*v1 + b3"));
        let err =
            WeiNorman::derive_within(&h, order(13), order(13), wg, &Progress::new()).unwrap_err();
        assert!(
            matches!(err, ReductionError::WorkLimit { requested, limit, .. } if requested == wh && limit == wg),
            "{err}"
        );
        let text = err.to_string();
        assert!(
            text.contains("chained:13") && text.contains("numeric"),
            "{text}"
        );
    }

    #[test]
    fn car_in_basis_order() {
        let wn = WeiNorman::builder(&catalogue::kinematic_car())
            .inputs(&[0, 1])
            .build()
            .unwrap();
        assert_eq!(wn.equations()[2], p("b2*v1"));
        assert_eq!(wn.equations()[3], p("b2*v1^2/2"));
    }

    #[test]
    fn numeric_agrees_with_exact() {
        let g = catalogue::rigid_body();
        let wn = WeiNorman::builder(&g).order(&[2, 0, 3, 1]).build().unwrap();
        let num = NumericWeiNorman::builder(&g)
            .order(&["a3", "a1", "a4", "a2"])
            .build()
            .unwrap();
        let v = [0.3, -1.2, 0.7, 2.0];
        let b = [0.5, -0.25, 1.5, 0.75];
        let vars: Vec<Var> = wn.v_vars().iter().chain(wn.b_vars()).copied().collect();
        let vals: Vec<f64> = v.iter().chain(&b).copied().collect();
        let rhs = num.rhs(&v, &b).unwrap();
        for (k, e) in wn.equations().iter().enumerate() {
            assert!((e.eval_f64(&vars, &vals).unwrap() - rhs[k]).abs() < 1e-12);
        }
        assert!((num.det(&v) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn bad_orders_and_inputs() {
        let g = catalogue::rigid_body();
        let bad = |e: ReductionError| matches!(e, ReductionError::BadList { .. });
        let e = WeiNorman::builder(&g)
            .order(&[0, 0, 1, 2])
            .build()
            .unwrap_err();
        assert!(matches!(e, ReductionError::Group(_)), "{e}");
        assert!(bad(WeiNorman::builder(&g)
            .inputs(&[0, 0])
            .build()
            .unwrap_err()));
        assert!(bad(WeiNorman::builder(&g)
            .inputs(&[7])
            .build()
            .unwrap_err()));
        assert!(bad(WeiNorman::builder(&g)
            .inputs(&["a1", "b"])
            .build()
            .unwrap_err()));
        let e = WeiNorman::builder(&catalogue::sl2()).build().unwrap_err();
        assert!(matches!(e, ReductionError::NotPolynomial { .. }), "{e}");
        assert!(e.to_string().contains("numeric right-hand side"), "{e}");
        assert!(crate::builder::BasisList::resolve(&["a1", "b"], &g, "inputs").is_err());
    }
}
