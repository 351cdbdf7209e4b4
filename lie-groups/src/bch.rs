//! The Baker–Campbell–Hausdorff series, derived in the free Lie algebra.

use std::collections::{BTreeMap, HashMap};
use std::sync::{Arc, Mutex, OnceLock};

use lie_core::free_nilpotent::{LyndonBasis, NcPoly, nc_mul};
use lie_core::{Coefficient, Interrupted, LieAlgebra, Rational};

/// The BCH series truncated at a degree, in the Lyndon basis on the letters
/// `X = 0`, `Y = 1`.
///
/// For `exp(X) exp(Y) = exp(Z)`, `Z = BCH(X, Y) = X + Y + 1/2 [X,Y] +
/// 1/12 [X,[X,Y]] - 1/12 [Y,[X,Y]] + ...`. The coefficients are not typed
/// in: [`BchSeries::new`] computes `log(exp(X) exp(Y))` in the free
/// associative algebra on two letters, truncated at the step `s` of the
/// algebra it will be used in (brackets of more than `s` elements vanish in
/// a nilpotent algebra of step `s`, so the truncation is exact), and writes
/// the result in the Lyndon basis of the free Lie algebra
/// ([`lie_core::free_nilpotent::LyndonBasis`]). Evaluating the series in an
/// algebra `g` then costs one bracket per Lyndon word (each `P(w) =
/// [P(u), P(v)]` reuses its factors), which keeps the cost of high steps
/// gentle: the series at degree 6 has 23 basis words, where the expanded
/// Dynkin form has hundreds of terms.
///
/// # Methods
///
/// - [`new`](Self::new): The series up to degree `step` (at least 1)
/// - [`cached`](Self::cached): The series for `step`, computed once per process
/// - [`step`](Self::step): The truncation degree
/// - [`terms`](Self::terms): The non-zero terms as `(bracket of X and Y, coefficient)`
/// - [`eval`](Self::eval): `BCH(x, y)` for coefficient vectors in `g`, over any coefficient ring
///
/// # Examples
///
/// ```
/// use lie_groups::BchSeries;
/// use lie_core::{catalogue, Rational};
///
/// let s = BchSeries::new(3);
/// let terms = s.terms();
/// assert!(terms.contains(&("[X,Y]".to_string(), Rational::new(1, 2))));
/// assert!(terms.contains(&("[X,[X,Y]]".to_string(), Rational::new(1, 12))));
/// assert!(terms.contains(&("[[X,Y],Y]".to_string(), Rational::new(1, 12))));
///
/// // In h(3): BCH(a1, a2) = a1 + a2 + a3/2.
/// let h = catalogue::heisenberg();
/// let q = |n: i64| Rational::from(n);
/// let z = s.eval(&h, &[q(1), q(0), q(0)], &[q(0), q(1), q(0)]);
/// assert_eq!(z, vec![q(1), q(1), Rational::new(1, 2)]);
/// ```
#[derive(Clone, Debug)]
pub struct BchSeries {
    step: usize,
    basis: LyndonBasis,
    coefficients: Vec<Rational>,
    /// Lyndon indices whose value is needed (non-zero coefficient, or a
    /// factor of one that is), in increasing order.
    needed: Vec<bool>,
}

fn exp_letter(letter: u8, s: usize) -> NcPoly {
    let mut p = NcPoly::new();
    let mut fact = Rational::ONE;
    for k in 0..=s {
        if k > 0 {
            fact = &fact * &Rational::from(k as i64);
        }
        p.insert(vec![letter; k], fact.recip().expect("k! > 0"));
    }
    p
}

impl BchSeries {
    /// The series up to degree `step` (at least 1).
    pub fn new(step: usize) -> BchSeries {
        let s = step.max(1);
        let prod = nc_mul(&exp_letter(0, s), &exp_letter(1, s), s);
        let mut w = prod;
        w.remove(&Vec::new());
        let mut log = NcPoly::new();
        let mut power = w.clone();
        for k in 1..=s {
            let c = Rational::new(if k % 2 == 1 { 1 } else { -1 }, k as i64);
            for (word, d) in &power {
                lie_core::free_nilpotent::nc_add(&mut log, word.clone(), &c * d);
            }
            power = nc_mul(&power, &w, s);
        }
        log.retain(|_, c| !c.is_zero());
        let basis = LyndonBasis::new(2, s);
        let coefficients = basis
            .decompose(&log)
            .expect("log(exp X exp Y) is a Lie series (Campbell-Baker-Hausdorff)");
        let mut needed: Vec<bool> = coefficients.iter().map(|c| !c.is_zero()).collect();
        for i in (0..needed.len()).rev() {
            if needed[i] {
                if let Some((u, v)) = basis.split[i] {
                    needed[u] = true;
                    needed[v] = true;
                }
            }
        }
        BchSeries {
            step: s,
            basis,
            coefficients,
            needed,
        }
    }

    /// The series for `step`, computed once per process.
    pub fn cached(step: usize) -> Arc<BchSeries> {
        static CACHE: OnceLock<Mutex<HashMap<usize, Arc<BchSeries>>>> = OnceLock::new();
        let mut m = CACHE
            .get_or_init(|| Mutex::new(HashMap::new()))
            .lock()
            .unwrap_or_else(|e| e.into_inner());
        m.entry(step.max(1))
            .or_insert_with(|| Arc::new(BchSeries::new(step)))
            .clone()
    }

    /// The truncation degree.
    pub fn step(&self) -> usize {
        self.step
    }

    /// The non-zero terms as `(bracket of X and Y, coefficient)`.
    pub fn terms(&self) -> Vec<(String, Rational)> {
        let names = ["X".to_string(), "Y".to_string()];
        let strings = self.basis.bracket_strings(&names);
        strings
            .into_iter()
            .zip(&self.coefficients)
            .filter(|(_, c)| !c.is_zero())
            .map(|(s, c)| (s, c.clone()))
            .collect()
    }

    /// `BCH(x, y)` for coefficient vectors in `g`, over any coefficient
    /// ring. Exact in `g` when the step of `g` is at most
    /// [`BchSeries::step`].
    pub fn eval<T: Coefficient>(&self, g: &LieAlgebra, x: &[T], y: &[T]) -> Vec<T> {
        match self.eval_with(g, x, y, &mut |_| Ok(())) {
            Ok(z) => z,
            Err(Interrupted) => unreachable!("a check that always passes"),
        }
    }

    /// The number of Lyndon words [`BchSeries::eval`] goes through (the
    /// unit of its progress).
    pub(crate) fn words(&self) -> usize {
        self.basis.len()
    }

    /// [`BchSeries::eval`] calling `check(i)` before Lyndon word `i`: its
    /// error stops the evaluation.
    pub(crate) fn eval_with<T: Coefficient>(
        &self,
        g: &LieAlgebra,
        x: &[T],
        y: &[T],
        check: &mut dyn FnMut(usize) -> Result<(), Interrupted>,
    ) -> Result<Vec<T>, Interrupted> {
        let n = g.dim();
        let mut values: Vec<Option<Vec<T>>> = vec![None; self.basis.len()];
        let mut out = vec![T::zero(); n];
        for i in 0..self.basis.len() {
            if !self.needed[i] {
                continue;
            }
            check(i)?;
            let v = match self.basis.split[i] {
                None => {
                    if self.basis.words[i][0] == 0 {
                        x.to_vec()
                    } else {
                        y.to_vec()
                    }
                }
                Some((u, w)) => match (&values[u], &values[w]) {
                    (Some(a), Some(b)) => g.bracket(a, b),
                    _ => vec![T::zero(); n],
                },
            };
            let c = &self.coefficients[i];
            if !c.is_zero() {
                let cf = c.to_f64();
                for (o, t) in out.iter_mut().zip(&v) {
                    if !t.is_zero() {
                        o.add_scaled(c, cf, t);
                    }
                }
            }
            values[i] = if v.iter().all(Coefficient::is_zero) {
                None
            } else {
                Some(v)
            };
        }
        Ok(out)
    }
}

/// `sum_k coeff(k) ad_x^k v`, stopping when `ad_x^k v` vanishes or after
/// `max_k` terms (exact for nilpotent `g` with `max_k` at least its step).
///
/// Computed on the non-zero entries ([`LieAlgebra::bracket_sparse`]), so
/// it costs the structure constants it meets, plus `n` to write the
/// result.
///
/// # Errors
///
/// [`lie_core::Error::Dimension`] if `x` or `v` is longer than
/// [`LieAlgebra::dim`].
///
/// # Examples
///
/// ```
/// use lie_core::{catalogue, Rational};
/// use lie_groups::{ad_series, inv_factorial};
///
/// let h = catalogue::heisenberg();
/// let q = |n: i64| Rational::from(n);
/// // exp(ad a1) a2 = a2 + a3.
/// let v = ad_series(&h, &[q(1), q(0), q(0)], &[q(0), q(1), q(0)], inv_factorial, 3).unwrap();
/// assert_eq!(v, vec![q(0), q(1), q(1)]);
/// assert!(ad_series(&h, &vec![q(1); 4], &[q(0)], inv_factorial, 3).is_err());
/// ```
pub fn ad_series<T: Coefficient>(
    g: &LieAlgebra,
    x: &[T],
    v: &[T],
    coeff: impl Fn(usize) -> Rational,
    max_k: usize,
) -> Result<Vec<T>, lie_core::Error> {
    for (what, len) in [("x of ad_series", x.len()), ("v of ad_series", v.len())] {
        if len > g.dim() {
            return Err(lie_core::Error::Dimension {
                what: format!("{what} (at most the dimension)"),
                expected: g.dim(),
                got: len,
            });
        }
    }
    let mut out = vec![T::zero(); g.dim()];
    for (i, c) in ad_series_sparse(g, &sparse(x), sparse(v), coeff, max_k)? {
        out[i] = c;
    }
    Ok(out)
}

/// `exp(t ad a_i) v` for a sparse `v` (the non-zero `(j, v_j)`, sorted by
/// strictly increasing `j`, each below the dimension: checked, linear in
/// its length), the series cut after `max_k` terms (exact for nilpotent
/// `g` with `max_k` at least its step): the result is sorted, without
/// zeros. When no element of the support of `v` brackets with `a_i`, `v`
/// is returned as it is, at the cost of one search per element.
///
/// # Errors
///
/// [`lie_core::Error::BasisIndex`] for an `i` out of range;
/// [`lie_core::Error::SparseVector`] for a `v` that is not sorted or has an
/// index out of range.
///
/// # Examples
///
/// ```
/// use lie_core::{catalogue, Rational};
/// use lie_groups::exp_ad_sparse;
///
/// let h = catalogue::heisenberg();
/// let q = |n: i64| Rational::from(n);
/// // exp(2 ad a1) a2 = a2 + 2 a3; a3 is central.
/// assert_eq!(exp_ad_sparse(&h, 0, &q(2), vec![(1, q(1))], 2).unwrap(), vec![(1, q(1)), (2, q(2))]);
/// assert_eq!(exp_ad_sparse(&h, 0, &q(2), vec![(2, q(5))], 2).unwrap(), vec![(2, q(5))]);
/// assert!(exp_ad_sparse(&h, 0, &q(2), vec![(2, q(5)), (1, q(1))], 2).is_err());
/// let e = exp_ad_sparse(&h, 3, &q(2), vec![(2, q(5))], 2).unwrap_err();
/// assert!(matches!(e, lie_core::Error::BasisIndex { index: 3, dim: 3, .. }), "{e}");
/// ```
pub fn exp_ad_sparse<T: Coefficient>(
    g: &LieAlgebra,
    i: usize,
    t: &T,
    v: Vec<(usize, T)>,
    max_k: usize,
) -> Result<Vec<(usize, T)>, lie_core::Error> {
    if i >= g.dim() {
        return Err(lie_core::Error::BasisIndex {
            what: "the index i of exp_ad_sparse",
            index: i,
            dim: g.dim(),
        });
    }
    g.check_sparse("v of exp_ad_sparse", &v, true)?;
    if v.iter().all(|(j, _)| g.bracket_entries(i, *j).is_empty()) {
        return Ok(v);
    }
    ad_series_sparse(g, &[(i, t.clone())], v, inv_factorial, max_k)
}

/// The non-zero `(i, x_i)` of a dense vector.
pub(crate) fn sparse<T: Coefficient>(x: &[T]) -> Vec<(usize, T)> {
    x.iter()
        .enumerate()
        .filter(|(_, c)| !c.is_zero())
        .map(|(i, c)| (i, c.clone()))
        .collect()
}

/// [`ad_series`] on sparse vectors (the non-zero `(i, x_i)`, `x` sorted by
/// `i`, as [`LieAlgebra::bracket_sparse`] checks): the result is sorted,
/// without zeros.
pub(crate) fn ad_series_sparse<T: Coefficient>(
    g: &LieAlgebra,
    x: &[(usize, T)],
    v: Vec<(usize, T)>,
    coeff: impl Fn(usize) -> Rational,
    max_k: usize,
) -> Result<Vec<(usize, T)>, lie_core::Error> {
    let mut out: BTreeMap<usize, T> = BTreeMap::new();
    let mut term = v;
    for k in 0..=max_k {
        if term.is_empty() {
            break;
        }
        let c = coeff(k);
        if !c.is_zero() {
            let cf = c.to_f64();
            for (i, t) in &term {
                out.entry(*i).or_insert_with(T::zero).add_scaled(&c, cf, t);
            }
        }
        if k < max_k {
            term = g.bracket_sparse(x, &term)?;
        }
    }
    Ok(out.into_iter().filter(|(_, c)| !c.is_zero()).collect())
}

/// `1 / k!` (the coefficients of `exp(ad x)`).
pub fn inv_factorial(k: usize) -> Rational {
    let mut f = Rational::ONE;
    for i in 2..=k as i64 {
        f = &f * &Rational::from(i);
    }
    f.recip().expect("k! > 0")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn low_order_coefficients() {
        let s = BchSeries::new(4);
        let t: HashMap<String, Rational> = s.terms().into_iter().collect();
        assert_eq!(t["X"], Rational::ONE);
        assert_eq!(t["Y"], Rational::ONE);
        assert_eq!(t["[X,Y]"], Rational::new(1, 2));
        // Degree 4: -1/24 [Y,[X,[X,Y]]] is the only term; in the Lyndon
        // basis it is [X,[[X,Y],Y]] with coefficient 1/24.
        assert_eq!(t["[X,[[X,Y],Y]]"], Rational::new(1, 24));
        assert!(!t.contains_key("[X,[X,[X,Y]]]"));
        assert_eq!(s.terms().len(), 6);
    }

    #[test]
    fn commuting_arguments_add() {
        let g = lie_core::catalogue::by_name("free-nilpotent:2,5").unwrap();
        let s = BchSeries::new(5);
        let x: Vec<f64> = (0..g.dim()).map(|i| i as f64 * 0.1).collect();
        let z = s.eval(&g, &x, &x);
        for (a, b) in z.iter().zip(&x) {
            assert!((a - 2.0 * b).abs() < 1e-15);
        }
    }
}
