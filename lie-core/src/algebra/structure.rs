//! Finite-dimensional Lie algebras given by structure constants.
//!
//! A [`LieAlgebra`] has a basis `a_1..a_n` with names and structure
//! constants `c_ij^k`, `[a_i, a_j] = sum_k c_ij^k a_k`. Construction
//! validates the two axioms: antisymmetry `c_ij^k = -c_ji^k` and the Jacobi
//! identity `[a_i,[a_j,a_k]] + [a_j,[a_k,a_i]] + [a_k,[a_i,a_j]] = 0` on
//! every triple; an invalid table is an [`Error`] that names the pair or
//! triple and the non-zero result.
//!
//! Following the design's conventions, `ad(a_i)` is the matrix whose column
//! `j` holds the coefficients of `[a_i, a_j]`, and the bracket extends
//! bilinearly to coefficient vectors over any [`Coefficient`] ring: exact
//! [`Rational`]s, `f64`, or [`Poly`] (for the symbolic elements
//! `sum_i x_i a_i` of group laws and of the Wei–Norman expression
//! `eq_met_WN`).
//!
//! # Method index
//!
//! - construction: [`LieAlgebra::builder`] (brackets as expressions in the
//!   basis names), [`LieAlgebra::from_brackets`],
//!   [`LieAlgebra::from_structure_constants`];
//! - the table: [`LieAlgebra::dim`], [`LieAlgebra::basis`],
//!   [`LieAlgebra::structure_constant`], [`LieAlgebra::bracket_basis`],
//!   [`LieAlgebra::nonzero_brackets`];
//! - brackets of vectors: [`LieAlgebra::bracket`] (generic);
//! - matrices: [`LieAlgebra::ad`], [`LieAlgebra::ad_of`],
//!   [`LieAlgebra::killing_form`];
//! - structure theory: [`LieAlgebra::lower_central_series`],
//!   [`LieAlgebra::center`], [`LieAlgebra::is_nilpotent`],
//!   [`LieAlgebra::step`]; [`LieAlgebra::is_ideal`],
//!   [`LieAlgebra::quotient`]; [`LieAlgebra::central_extension_cocycle`];
//! - names: [`LieAlgebra::index_of`], [`LieAlgebra::indices_of`].
//!
//! # Examples
//!
//! The algebra `g_4` of the planar rigid body with two oscillators,
//! (comm_lie_alg_rb_two_osc):
//!
//! ```
//! use lie_core::{LieAlgebra, Rational};
//!
//! let g4 = LieAlgebra::builder("g4", &["a1", "a2", "a3", "a4"])
//!     .bracket("a1", "a2", "a3")
//!     .bracket("a1", "a3", "a4")
//!     .bracket("a2", "a3", "a4")
//!     .build()
//!     .unwrap();
//! assert_eq!(g4.dim(), 4);
//! assert_eq!(g4.format_element(&g4.bracket_basis(2, 1)), "-a4");
//! assert!(g4.is_nilpotent());
//! assert_eq!(g4.step(), Some(3));
//!
//! // The Jacobi identity is checked:
//! let bad = LieAlgebra::builder("bad", &["x", "y", "z"])
//!     .bracket("x", "y", "z")
//!     .bracket("y", "z", "x")
//!     .bracket("z", "x", "z")
//!     .build()
//!     .unwrap_err();
//! assert!(bad.to_string().contains("Jacobi"));
//! ```

use std::collections::HashMap;

use crate::Error;
use crate::Poly;
use crate::Rational;
use crate::Var;
use crate::poly::is_identifier;

/// A ring of coefficients for elements `sum_i x_i a_i` of a Lie algebra.
///
/// Implemented for [`Rational`] (exact), `f64` (numeric) and [`Poly`]
/// (symbolic).
pub trait Coefficient: Clone {
    /// Zero.
    fn zero() -> Self;
    /// Whether this is zero (exactly, for `f64` too).
    fn is_zero(&self) -> bool;
    /// `self * other`.
    fn mul(&self, other: &Self) -> Self;
    /// `self - other`.
    fn sub(&self, other: &Self) -> Self;
    /// `self += c * t`; `cf` is `c` as `f64`, so numeric rings need not
    /// convert.
    fn add_scaled(&mut self, c: &Rational, cf: f64, t: &Self);
}

impl Coefficient for Rational {
    fn zero() -> Self {
        Rational::ZERO
    }
    fn is_zero(&self) -> bool {
        Rational::is_zero(self)
    }
    fn mul(&self, other: &Self) -> Self {
        self * other
    }
    fn sub(&self, other: &Self) -> Self {
        self - other
    }
    fn add_scaled(&mut self, c: &Rational, _cf: f64, t: &Self) {
        *self = &*self + &(c * t);
    }
}

impl Coefficient for f64 {
    fn zero() -> Self {
        0.0
    }
    fn is_zero(&self) -> bool {
        *self == 0.0
    }
    fn mul(&self, other: &Self) -> Self {
        self * other
    }
    fn sub(&self, other: &Self) -> Self {
        self - other
    }
    fn add_scaled(&mut self, _c: &Rational, cf: f64, t: &Self) {
        *self += cf * t;
    }
}

impl Coefficient for Poly {
    fn zero() -> Self {
        Poly::zero()
    }
    fn is_zero(&self) -> bool {
        Poly::is_zero(self)
    }
    fn mul(&self, other: &Self) -> Self {
        self * other
    }
    fn sub(&self, other: &Self) -> Self {
        self - other
    }
    fn add_scaled(&mut self, c: &Rational, _cf: f64, t: &Self) {
        Poly::add_scaled(self, c, t);
    }
}

/// A validated finite-dimensional Lie algebra over Q (see the module docs).
#[derive(Clone, Debug)]
pub struct LieAlgebra {
    name: String,
    basis: Vec<String>,
    vars: Vec<Var>,
    /// Row `i`: the `j` (sorted) with `[a_i, a_j] != 0`, each with the
    /// non-zero `(k, c_ij^k, c_ij^k as f64)` sorted by `k`. Sparse in both
    /// the pairs and the entries, so storage and every loop over the table
    /// cost what its non-zero entries cost (an abelian algebra of any
    /// dimension is a list of empty rows).
    rows: Vec<Vec<(usize, Entries)>>,
}

/// The non-zero `(k, c_ij^k, c_ij^k as f64)` of one bracket.
type Entries = Vec<(usize, Rational, f64)>;

/// Upper-triangle brackets: `(i, j, non-zero (k, c_ij^k))`, `i < j`.
type Upper = Vec<(usize, usize, Vec<(usize, Rational)>)>;

impl PartialEq for LieAlgebra {
    /// Equal basis names and structure constants (the display name is not
    /// compared).
    fn eq(&self, other: &Self) -> bool {
        self.basis == other.basis && self.rows == other.rows
    }
}

fn sparse(v: &[Rational]) -> Vec<(usize, Rational)> {
    v.iter()
        .enumerate()
        .filter(|(_, c)| !c.is_zero())
        .map(|(k, c)| (k, c.clone()))
        .collect()
}

fn check_basis(basis: &[String]) -> Result<(), Error> {
    if basis.is_empty() {
        return Err(Error::EmptyBasis);
    }
    let mut seen: HashMap<&str, usize> = HashMap::new();
    for (i, b) in basis.iter().enumerate() {
        if !is_identifier(b) {
            return Err(Error::InvalidBasisName { name: b.clone() });
        }
        if let Some(&first) = seen.get(b.as_str()) {
            return Err(Error::DuplicateBasisName {
                name: b.clone(),
                first: first + 1,
                second: i + 1,
            });
        }
        seen.insert(b, i);
    }
    Ok(())
}

impl LieAlgebra {
    /// Builds from the full table `c[i][j][k] = c_ij^k`, checking shape,
    /// antisymmetry and the Jacobi identity.
    ///
    /// # Errors
    ///
    /// [`Error::EmptyBasis`], [`Error::DuplicateBasisName`],
    /// [`Error::InvalidBasisName`], [`Error::TableShape`],
    /// [`Error::NotAntisymmetric`], [`Error::Jacobi`].
    pub fn from_structure_constants(
        name: &str,
        basis: &[&str],
        c: &[Vec<Vec<Rational>>],
    ) -> Result<LieAlgebra, Error> {
        let basis: Vec<String> = basis.iter().map(|s| s.to_string()).collect();
        check_basis(&basis)?;
        let n = basis.len();
        if c.len() != n
            || c.iter()
                .any(|r| r.len() != n || r.iter().any(|v| v.len() != n))
        {
            return Err(Error::TableShape { dim: n });
        }
        let vars: Vec<Var> = basis.iter().map(|b| Var::new(b)).collect();
        let mut upper: Upper = Vec::new();
        for i in 0..n {
            for j in i..n {
                let (ij, ji) = (&c[i][j], &c[j][i]);
                if ij.iter().zip(ji).any(|(a, b)| !(a + b).is_zero()) {
                    return Err(Error::NotAntisymmetric {
                        left: basis[i].clone(),
                        right: basis[j].clone(),
                        value: Poly::linear_form(ij, &vars).to_string(),
                        opposite: Poly::linear_form(ji, &vars).to_string(),
                    });
                }
                if i < j && ij.iter().any(|c| !c.is_zero()) {
                    upper.push((i, j, sparse(ij)));
                }
            }
        }
        Self::finish(name, basis, upper)
    }

    /// Builds from the brackets `[a_i, a_j] = value` of the listed pairs
    /// (indices into `basis`); unlisted brackets are zero and antisymmetry is
    /// implied. A pair may be listed in both orders only with opposite
    /// values; `[a_i, a_i]` may only be listed as zero.
    ///
    /// # Errors
    ///
    /// As [`LieAlgebra::from_structure_constants`], plus
    /// [`Error::InconsistentBracket`], [`Error::BracketIndex`] and [`Error::Dimension`].
    pub fn from_brackets(
        name: &str,
        basis: &[&str],
        brackets: &[(usize, usize, Vec<Rational>)],
    ) -> Result<LieAlgebra, Error> {
        let basis: Vec<String> = basis.iter().map(|s| s.to_string()).collect();
        check_basis(&basis)?;
        let n = basis.len();
        let vars: Vec<Var> = basis.iter().map(|b| Var::new(b)).collect();
        let fmt = |v: &[Rational]| Poly::linear_form(v, &vars).to_string();
        let mut given: HashMap<(usize, usize), (usize, usize, Vec<Rational>)> = HashMap::new();
        for (i, j, v) in brackets {
            let (i, j) = (*i, *j);
            if i >= n || j >= n {
                return Err(Error::BracketIndex { i, j, dim: n });
            }
            if v.len() != n {
                return Err(Error::Dimension {
                    what: "a vector".into(),
                    expected: n,
                    got: v.len(),
                });
            }
            if i == j && v.iter().any(|c| !c.is_zero()) {
                return Err(Error::NotAntisymmetric {
                    left: basis[i].clone(),
                    right: basis[i].clone(),
                    value: fmt(v),
                    opposite: format!("-({})", fmt(v)),
                });
            }
            let (key, oriented): ((usize, usize), Vec<Rational>) = if i < j {
                ((i, j), v.clone())
            } else {
                ((j, i), v.iter().map(|c| -c).collect())
            };
            if let Some((pi, pj, pv)) = given.get(&key) {
                let prev: Vec<Rational> = if pi < pj {
                    pv.clone()
                } else {
                    pv.iter().map(|c| -c).collect()
                };
                if prev != oriented {
                    return Err(Error::InconsistentBracket {
                        first: format!("[{},{}] = {}", basis[*pi], basis[*pj], fmt(pv)),
                        second: format!("[{},{}] = {}", basis[i], basis[j], fmt(v)),
                        pair: (i, j),
                    });
                }
            }
            given.insert(key, (i, j, v.clone()));
        }
        let mut upper: Upper = Vec::new();
        for (&(i, j), (pi, pj, v)) in &given {
            if i == j || v.iter().all(Rational::is_zero) {
                continue;
            }
            let sign = if pi < pj {
                Rational::ONE
            } else {
                -Rational::ONE
            };
            upper.push((
                i,
                j,
                sparse(&v.iter().map(|c| &sign * c).collect::<Vec<_>>()),
            ));
        }
        Self::finish(name, basis, upper)
    }

    /// Starts a [`Builder`] for an algebra with the given basis names, whose
    /// brackets are given as expressions in those names.
    pub fn builder(name: &str, basis: &[&str]) -> Builder {
        Builder {
            name: name.to_string(),
            basis: basis.iter().map(|s| s.to_string()).collect(),
            brackets: Vec::new(),
            error: None,
        }
    }

    fn finish(name: &str, basis: Vec<String>, upper: Upper) -> Result<LieAlgebra, Error> {
        let n = basis.len();
        let vars: Vec<Var> = basis.iter().map(|b| Var::new(b)).collect();
        let mut rows: Vec<Vec<(usize, Entries)>> = vec![Vec::new(); n];
        for (i, j, entries) in upper {
            let plus: Entries = entries
                .iter()
                .map(|(k, c)| (*k, c.clone(), c.to_f64()))
                .collect();
            let minus: Entries = entries
                .iter()
                .map(|(k, c)| {
                    let m = -c;
                    let mf = m.to_f64();
                    (*k, m, mf)
                })
                .collect();
            rows[i].push((j, plus));
            rows[j].push((i, minus));
        }
        for r in &mut rows {
            r.sort_by_key(|e| e.0);
        }
        let alg = LieAlgebra {
            name: name.to_string(),
            basis,
            vars,
            rows,
        };
        alg.check_jacobi()?;
        Ok(alg)
    }

    /// The non-zero brackets of row `i`: `(j, entries of [a_i, a_j])`.
    pub(crate) fn row(&self, i: usize) -> &[(usize, Entries)] {
        &self.rows[i]
    }

    /// The Jacobi identity on the triples where it can fail: a term
    /// `[a_x, [a_y, a_z]]` is non-zero only if `[a_y, a_z]` has a component
    /// `a_m` with `[a_x, a_m] != 0`, so the triples are found from the
    /// non-zero entries (cost: their number times the row lengths), not by
    /// running over all `n^3` triples.
    fn check_jacobi(&self) -> Result<(), Error> {
        let n = self.dim();
        let mut triples: Vec<(usize, usize, usize)> = Vec::new();
        for y in 0..n {
            for (z, entries) in &self.rows[y] {
                if *z <= y {
                    continue;
                }
                for (m, _, _) in entries {
                    for (x, _) in &self.rows[*m] {
                        if *x != y && *x != *z {
                            let mut t = [*x, y, *z];
                            t.sort_unstable();
                            triples.push((t[0], t[1], t[2]));
                        }
                    }
                }
            }
        }
        triples.sort_unstable();
        triples.dedup();
        for (i, j, k) in triples {
            let mut s = vec![Rational::ZERO; n];
            for (x, y, z) in [(i, j, k), (j, k, i), (k, i, j)] {
                for (m, c, _) in self.bracket_entries(y, z) {
                    for (l, d, _) in self.bracket_entries(x, *m) {
                        s[*l] = &s[*l] + &(c * d);
                    }
                }
            }
            if s.iter().any(|c| !c.is_zero()) {
                return Err(Error::Jacobi {
                    a: self.basis[i].clone(),
                    b: self.basis[j].clone(),
                    c: self.basis[k].clone(),
                    value: self.format_element(&s),
                });
            }
        }
        Ok(())
    }

    /// The display name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The same algebra under another display name.
    pub fn renamed(mut self, name: &str) -> LieAlgebra {
        self.name = name.to_string();
        self
    }

    /// The dimension `n`.
    pub fn dim(&self) -> usize {
        self.basis.len()
    }

    /// The basis names.
    pub fn basis(&self) -> &[String] {
        &self.basis
    }

    /// The basis names as polynomial variables.
    pub fn basis_vars(&self) -> &[Var] {
        &self.vars
    }

    /// The position of the basis element called `name`.
    ///
    /// # Errors
    ///
    /// [`Error::UnknownBasisName`].
    pub fn index_of(&self, name: &str) -> Result<usize, Error> {
        self.basis
            .iter()
            .position(|b| b == name)
            .ok_or_else(|| Error::UnknownBasisName {
                name: name.to_string(),
                basis: self.basis.clone(),
            })
    }

    /// The positions of the basis elements called `names`, in the order
    /// given; `what` says what the list is (`order`, `inputs`, ...) for the
    /// error.
    ///
    /// # Errors
    ///
    /// [`Error::NameNotInBasis`] naming the first unknown name.
    ///
    /// # Examples
    ///
    /// ```
    /// use lie_core::{Error, catalogue};
    ///
    /// let g4 = catalogue::rigid_body();
    /// assert_eq!(g4.indices_of("inputs", &["a2", "a1"]).unwrap(), vec![1, 0]);
    /// let err = g4.indices_of("order", &["a1", "b"]).unwrap_err();
    /// assert!(matches!(err, Error::NameNotInBasis { ref name, .. } if name == "b"));
    /// ```
    pub fn indices_of(&self, what: &str, names: &[&str]) -> Result<Vec<usize>, Error> {
        names
            .iter()
            .map(|name| {
                self.index_of(name).map_err(|_| Error::NameNotInBasis {
                    what: what.to_string(),
                    name: name.to_string(),
                    given: names.iter().map(|n| n.to_string()).collect(),
                    basis: self.basis.clone(),
                })
            })
            .collect()
    }

    /// `c_ij^k`.
    pub fn structure_constant(&self, i: usize, j: usize, k: usize) -> Rational {
        self.bracket_entries(i, j)
            .iter()
            .find(|e| e.0 == k)
            .map_or(Rational::ZERO, |e| e.1.clone())
    }

    /// The non-zero `(k, c_ij^k, c_ij^k as f64)` of `[a_i, a_j]`, sorted by
    /// `k`.
    pub fn bracket_entries(&self, i: usize, j: usize) -> &[(usize, Rational, f64)] {
        let row = &self.rows[i];
        match row.binary_search_by_key(&j, |e| e.0) {
            Ok(p) => &row[p].1,
            Err(_) => &[],
        }
    }

    /// The coefficients of `[a_i, a_j]`.
    pub fn bracket_basis(&self, i: usize, j: usize) -> Vec<Rational> {
        let mut v = vec![Rational::ZERO; self.dim()];
        for (k, c, _) in self.bracket_entries(i, j) {
            v[*k] = c.clone();
        }
        v
    }

    /// The non-zero brackets `[a_i, a_j]`, `i < j`, with their coefficients
    /// (a dense vector each: see [`LieAlgebra::bracket_table`] for the
    /// non-zero entries alone).
    pub fn nonzero_brackets(&self) -> Vec<(usize, usize, Vec<Rational>)> {
        self.bracket_table()
            .map(|(i, j, _)| (i, j, self.bracket_basis(i, j)))
            .collect()
    }

    /// The sparse table of the structure constants: for each non-zero
    /// bracket `[a_i, a_j]`, `i < j`, in the order of `i` then `j`, its
    /// non-zero `(k, c_ij^k, c_ij^k as f64)` sorted by `k` (as
    /// [`LieAlgebra::bracket_entries`]). It costs the non-zero entries, not
    /// the dimension.
    ///
    /// # Examples
    ///
    /// ```
    /// use lie_core::{catalogue, Rational};
    ///
    /// let h = catalogue::heisenberg();
    /// let t: Vec<_> = h.bracket_table().collect();
    /// assert_eq!(t.len(), 1);
    /// assert_eq!((t[0].0, t[0].1), (0, 1));
    /// assert_eq!(t[0].2, &[(2, Rational::ONE, 1.0)][..]);
    /// ```
    pub fn bracket_table(&self) -> impl Iterator<Item = (usize, usize, &[(usize, Rational, f64)])> {
        self.rows.iter().enumerate().flat_map(|(i, row)| {
            row.iter()
                .filter(move |(j, _)| *j > i)
                .map(move |(j, e)| (i, *j, e.as_slice()))
        })
    }

    /// The bracket `[x, y]` of coefficient vectors over any
    /// [`Coefficient`] ring.
    ///
    /// # Panics
    ///
    /// If `x` or `y` does not have length [`LieAlgebra::dim`].
    pub fn bracket<T: Coefficient>(&self, x: &[T], y: &[T]) -> Vec<T> {
        let n = self.dim();
        assert!(
            x.len() == n && y.len() == n,
            "bracket: vectors of length {n} expected"
        );
        let mut out = vec![T::zero(); n];
        for (i, row) in self.rows.iter().enumerate() {
            for (j, entries) in row {
                let j = *j;
                if j <= i {
                    continue;
                }
                let (xi, xj, yi, yj) = (&x[i], &x[j], &y[i], &y[j]);
                let t = match (xi.is_zero() || yj.is_zero(), xj.is_zero() || yi.is_zero()) {
                    (true, true) => continue,
                    (false, true) => xi.mul(yj),
                    (true, false) => T::zero().sub(&xj.mul(yi)),
                    (false, false) => xi.mul(yj).sub(&xj.mul(yi)),
                };
                if t.is_zero() {
                    continue;
                }
                for (k, c, cf) in entries {
                    out[*k].add_scaled(c, *cf, &t);
                }
            }
        }
        out
    }

    /// Checks that `v` is a sparse vector of the algebra: indices below
    /// [`LieAlgebra::dim`] and, when `sorted`, strictly increasing.
    ///
    /// # Errors
    ///
    /// [`Error::SparseVector`] naming `what` and the first bad position.
    pub fn check_sparse<T>(
        &self,
        what: &'static str,
        v: &[(usize, T)],
        sorted: bool,
    ) -> Result<(), Error> {
        let bad = |detail: String| Error::SparseVector {
            what,
            dim: self.dim(),
            detail,
        };
        for (p, (i, _)) in v.iter().enumerate() {
            if *i >= self.dim() {
                return Err(bad(format!("index {i} at position {p} is out of range")));
            }
            if sorted && p > 0 && v[p - 1].0 >= *i {
                return Err(bad(format!(
                    "index {i} at position {p} follows {}: the indices must be strictly increasing",
                    v[p - 1].0
                )));
            }
        }
        Ok(())
    }

    /// The bracket `[x, y]` of sparse coefficient vectors: each a list of
    /// the non-zero `(i, x_i)`. `x` must be sorted by strictly increasing
    /// `i` (it is searched), `y` may be in any order; every index must be
    /// below [`LieAlgebra::dim`]. Both are checked
    /// ([`LieAlgebra::check_sparse`], linear in their lengths). The result
    /// is sorted by index, without zeros.
    ///
    /// It costs the structure constants `c_ji^k` with `j` in the support of
    /// `y` (each a search in `x`), not the dimension: in an abelian algebra
    /// any bracket is free.
    ///
    /// # Errors
    ///
    /// [`Error::SparseVector`] for an index out of range or an `x` that is
    /// not sorted.
    ///
    /// # Examples
    ///
    /// ```
    /// use lie_core::{catalogue, Error, Rational};
    ///
    /// let h = catalogue::heisenberg();
    /// let q = |n: i64| Rational::from(n);
    /// // [2 a1 + a3, 3 a2] = 6 a3.
    /// let z = h.bracket_sparse(&[(0, q(2)), (2, q(1))], &[(1, q(3))]).unwrap();
    /// assert_eq!(z, vec![(2, q(6))]);
    /// assert_eq!(z, vec![(2, h.bracket(&[q(2), q(0), q(1)], &[q(0), q(3), q(0)])[2].clone())]);
    /// let e = h.bracket_sparse(&[(2, q(1)), (0, q(2))], &[(1, q(3))]).unwrap_err();
    /// assert!(matches!(e, Error::SparseVector { .. }), "{e}");
    /// assert!(h.bracket_sparse(&[(0, q(1))], &[(3, q(1))]).is_err());
    /// ```
    pub fn bracket_sparse<T: Coefficient>(
        &self,
        x: &[(usize, T)],
        y: &[(usize, T)],
    ) -> Result<Vec<(usize, T)>, Error> {
        self.check_sparse("x of bracket_sparse", x, true)?;
        self.check_sparse("y of bracket_sparse", y, false)?;
        let mut out: std::collections::BTreeMap<usize, T> = std::collections::BTreeMap::new();
        for (j, yj) in y {
            if yj.is_zero() {
                continue;
            }
            // [x_i a_i, y_j a_j] = -x_i y_j [a_j, a_i].
            for (i, entries) in &self.rows[*j] {
                let Ok(p) = x.binary_search_by_key(i, |e| e.0) else {
                    continue;
                };
                let t = x[p].1.mul(yj);
                if t.is_zero() {
                    continue;
                }
                for (k, c, cf) in entries {
                    out.entry(*k)
                        .or_insert_with(T::zero)
                        .add_scaled(&-c, -cf, &t);
                }
            }
        }
        Ok(out.into_iter().filter(|(_, c)| !c.is_zero()).collect())
    }

    /// The bracket `[x, y]` with checked lengths.
    ///
    /// # Errors
    ///
    /// [`Error::Dimension`] if a vector has the wrong length.
    pub fn try_bracket<T: Coefficient>(&self, x: &[T], y: &[T]) -> Result<Vec<T>, Error> {
        for v in [x.len(), y.len()] {
            if v != self.dim() {
                return Err(Error::Dimension {
                    what: "a vector".into(),
                    expected: self.dim(),
                    got: v,
                });
            }
        }
        Ok(self.bracket(x, y))
    }

    /// The matrix of `ad(a_i)`: entry `[k][j]` is `c_ij^k` (column `j` holds
    /// `[a_i, a_j]`).
    pub fn ad(&self, i: usize) -> Vec<Vec<Rational>> {
        let n = self.dim();
        let mut m = vec![vec![Rational::ZERO; n]; n];
        for (j, entries) in &self.rows[i] {
            for (k, c, _) in entries {
                m[*k][*j] = c.clone();
            }
        }
        m
    }

    /// The matrix of `ad(x)` for `x = sum_i x_i a_i`.
    pub fn ad_of<T: Coefficient>(&self, x: &[T]) -> Vec<Vec<T>> {
        let n = self.dim();
        let mut m = vec![vec![T::zero(); n]; n];
        for (i, xi) in x.iter().enumerate() {
            if xi.is_zero() {
                continue;
            }
            for (j, entries) in &self.rows[i] {
                for (k, c, cf) in entries {
                    m[*k][*j].add_scaled(c, *cf, xi);
                }
            }
        }
        m
    }

    /// The Killing form `B_ij = tr(ad(a_i) ad(a_j))`.
    pub fn killing_form(&self) -> Vec<Vec<Rational>> {
        let n = self.dim();
        let mut b = vec![vec![Rational::ZERO; n]; n];
        for (i, j, x) in self.killing_form_entries() {
            b[i][j] = x;
        }
        b
    }

    /// The non-zero entries `(i, j, B_ij)` of the Killing form, `i` then `j`
    /// increasing: `B_ij = sum_(l, k) c_il^k c_jk^l`, and `c_jk^l =
    /// -c_kj^l` is read from row `k`, so the cost is the number of products
    /// of non-zero structure constants, not `n^2` (an abelian algebra of a
    /// few thousand dimensions has no entry at all).
    pub fn killing_form_entries(&self) -> Vec<(usize, usize, Rational)> {
        let mut b: std::collections::BTreeMap<(usize, usize), Rational> =
            std::collections::BTreeMap::new();
        for (i, row) in self.rows.iter().enumerate() {
            for (l, entries) in row {
                for (k, c, _) in entries {
                    for (j, back) in &self.rows[*k] {
                        for (m, d, _) in back {
                            if m == l {
                                let e = b.entry((i, *j)).or_insert(Rational::ZERO);
                                *e = &*e - &(c * d);
                            }
                        }
                    }
                }
            }
        }
        b.into_iter()
            .filter(|(_, x)| !x.is_zero())
            .map(|((i, j), x)| (i, j, x))
            .collect()
    }

    /// The same algebra in the basis `b_p = sum_i new_basis[p][i] a_i`,
    /// with names `names`: `[b_p, b_q] = sum_r d_pq^r b_r`.
    ///
    /// # Errors
    ///
    /// [`Error::Dimension`] for vectors of the wrong length or a wrong number
    /// of names, [`Error::DependentBasis`] if the vectors are not a basis, and the
    /// basis-name errors of [`LieAlgebra::from_brackets`].
    pub fn change_basis(
        &self,
        new_basis: &[Vec<Rational>],
        names: &[&str],
    ) -> Result<LieAlgebra, Error> {
        let n = self.dim();
        if new_basis.len() != n || names.len() != n {
            return Err(Error::Dimension {
                what: "a vector".into(),
                expected: n,
                got: new_basis.len().min(names.len()),
            });
        }
        if let Some(v) = new_basis.iter().find(|v| v.len() != n) {
            return Err(Error::Dimension {
                what: "a vector".into(),
                expected: n,
                got: v.len(),
            });
        }
        if crate::linalg::rank(new_basis, n) != n {
            return Err(Error::DependentBasis);
        }
        // Coordinates in the new basis: solve B^T c = v, B^T having the new
        // basis vectors as columns.
        let columns: Vec<Vec<Rational>> = (0..n)
            .map(|i| new_basis.iter().map(|b| b[i].clone()).collect())
            .collect();
        let inverse = crate::linalg::inverse(&columns).expect("rank checked");
        let mut brackets = Vec::new();
        for p in 0..n {
            for q in p + 1..n {
                let v = self.bracket(&new_basis[p], &new_basis[q]);
                let c: Vec<Rational> = inverse
                    .iter()
                    .map(|row| row.iter().zip(&v).map(|(a, b)| a * b).sum())
                    .collect();
                if c.iter().any(|x| !x.is_zero()) {
                    brackets.push((p, q, c));
                }
            }
        }
        LieAlgebra::from_brackets(&self.name, names, &brackets)
    }

    /// An element `sum_i v_i a_i` in the expression syntax, e.g.
    /// `2*a1 - a3/2` (`0` for zero).
    pub fn format_element(&self, v: &[Rational]) -> String {
        Poly::linear_form(v, &self.vars).to_string()
    }

    /// Parses a linear combination of basis names, e.g. `2*a1 - a3/2`.
    ///
    /// # Errors
    ///
    /// [`Error::Parse`] (with the column) or [`Error::NotLinear`].
    pub fn parse_element(&self, text: &str) -> Result<Vec<Rational>, Error> {
        let p = crate::parse_poly(text, Some(&self.vars)).map_err(|source| Error::Parse {
            context: format!("element of {}", self.name),
            source,
        })?;
        p.linear_coefficients(&self.vars)
    }
}

/// Builds a [`LieAlgebra`] from brackets written as expressions in the basis
/// names; see [`LieAlgebra::builder`].
#[derive(Clone, Debug)]
pub struct Builder {
    name: String,
    basis: Vec<String>,
    brackets: Vec<(String, String, String)>,
    error: Option<Error>,
}

impl Builder {
    /// Declares `[left, right] = value`, `value` a linear combination of
    /// basis names (e.g. `"2*a3 - a1"`).
    pub fn bracket(mut self, left: &str, right: &str, value: &str) -> Builder {
        self.brackets
            .push((left.to_string(), right.to_string(), value.to_string()));
        self
    }

    /// Validates and builds.
    ///
    /// # Errors
    ///
    /// As [`LieAlgebra::from_brackets`], plus [`Error::UnknownBasisName`],
    /// [`Error::Parse`] and [`Error::NotLinear`] for bad entries.
    pub fn build(self) -> Result<LieAlgebra, Error> {
        if let Some(e) = self.error {
            return Err(e);
        }
        check_basis(&self.basis)?;
        let vars: Vec<Var> = self.basis.iter().map(|b| Var::new(b)).collect();
        let idx = |s: &str| {
            self.basis
                .iter()
                .position(|b| b == s)
                .ok_or_else(|| Error::UnknownBasisName {
                    name: s.to_string(),
                    basis: self.basis.clone(),
                })
        };
        let mut list = Vec::new();
        for (l, r, v) in &self.brackets {
            let (i, j) = (idx(l)?, idx(r)?);
            let p = crate::parse_poly(v, Some(&vars)).map_err(|source| Error::Parse {
                context: format!("bracket [{l},{r}]"),
                source,
            })?;
            list.push((i, j, p.linear_coefficients(&vars)?));
        }
        let basis: Vec<&str> = self.basis.iter().map(String::as_str).collect();
        LieAlgebra::from_brackets(&self.name, &basis, &list)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn heis() -> LieAlgebra {
        LieAlgebra::builder("h3", &["p", "q", "z"])
            .bracket("p", "q", "z")
            .build()
            .unwrap()
    }

    #[test]
    fn brackets_over_three_rings_agree() {
        let h = heis();
        let q = |n: i64| Rational::from(n);
        let exact = h.bracket(&[q(1), q(2), q(3)], &[q(4), q(5), q(6)]);
        assert_eq!(exact, vec![q(0), q(0), q(-3)]);
        let num = h.bracket(&[1.0, 2.0, 3.0], &[4.0, 5.0, 6.0]);
        assert_eq!(num, vec![0.0, 0.0, -3.0]);
        let x: Vec<Poly> = ["x1", "x2", "x3"].iter().map(|s| Poly::named(s)).collect();
        let y: Vec<Poly> = ["y1", "y2", "y3"].iter().map(|s| Poly::named(s)).collect();
        let sym = h.bracket(&x, &y);
        assert_eq!(sym[2].to_string(), "x1*y2 - x2*y1");
    }

    #[test]
    fn ad_columns_are_brackets() {
        let h = heis();
        let ad = h.ad(0);
        assert_eq!(ad[2][1], Rational::ONE);
        assert!(h.killing_form().iter().flatten().all(Rational::is_zero));
    }

    #[test]
    fn bad_tables_are_rejected_with_names() {
        let e = LieAlgebra::builder("x", &[]).build().unwrap_err();
        assert_eq!(e, Error::EmptyBasis);
        let e = LieAlgebra::builder("x", &["a", "b", "a"])
            .build()
            .unwrap_err();
        assert!(
            matches!(
                e,
                Error::DuplicateBasisName {
                    first: 1,
                    second: 3,
                    ..
                }
            ),
            "{e}"
        );
        let e = LieAlgebra::builder("x", &["a", "b"])
            .bracket("a", "c", "b")
            .build()
            .unwrap_err();
        assert!(
            matches!(&e, Error::UnknownBasisName { name, .. } if name == "c"),
            "{e}"
        );
        let e = LieAlgebra::builder("x", &["a", "b"])
            .bracket("a", "b", "b")
            .bracket("b", "a", "b")
            .build()
            .unwrap_err();
        assert!(matches!(e, Error::InconsistentBracket { .. }), "{e}");
        let e = LieAlgebra::builder("x", &["a", "b"])
            .bracket("a", "a", "b")
            .build()
            .unwrap_err();
        assert!(matches!(e, Error::NotAntisymmetric { .. }), "{e}");
        let e = LieAlgebra::builder("x", &["a", "b"])
            .bracket("a", "b", "a*b")
            .build()
            .unwrap_err();
        assert!(matches!(e, Error::NotLinear { .. }), "{e}");
        let e = LieAlgebra::builder("x", &["a", "b"])
            .bracket("a", "b", "a +")
            .build()
            .unwrap_err();
        assert!(
            matches!(&e, Error::Parse { context, source } if context == "bracket [a,b]" && source.column == 4),
            "{e}"
        );
        let e = LieAlgebra::builder("x", &["1a"]).build().unwrap_err();
        assert!(matches!(e, Error::InvalidBasisName { .. }));
    }

    #[test]
    fn change_of_basis() {
        // g4 of the rigid body in the basis a1, a2 - a1, a3, a4 is the
        // chained-form algebra of the car: [b2, b3] = a4 - a4 = 0.
        let g4 = crate::catalogue::rigid_body();
        let q = |n: i64| Rational::from(n);
        let (o, z) = (q(1), q(0));
        let b = vec![
            vec![o.clone(), z.clone(), z.clone(), z.clone()],
            vec![q(-1), o.clone(), z.clone(), z.clone()],
            vec![z.clone(), z.clone(), o.clone(), z.clone()],
            vec![z.clone(), z.clone(), z.clone(), o.clone()],
        ];
        let h = g4.change_basis(&b, &["a1", "a2", "a3", "a4"]).unwrap();
        assert_eq!(h, crate::catalogue::kinematic_car());
        let mut singular = b.clone();
        singular[1] = singular[0].clone();
        assert!(matches!(
            g4.change_basis(&singular, &["a1", "a2", "a3", "a4"]),
            Err(Error::DependentBasis)
        ));
        assert!(g4.change_basis(&b[..3], &["a1", "a2", "a3"]).is_err());
    }

    #[test]
    fn consistent_duplicates_are_accepted() {
        let h = LieAlgebra::builder("h3", &["p", "q", "z"])
            .bracket("p", "q", "z")
            .bracket("q", "p", "-z")
            .build()
            .unwrap();
        assert_eq!(h, heis());
    }

    #[test]
    fn raw_table_antisymmetry() {
        let z = Rational::ZERO;
        let o = Rational::ONE;
        let c = vec![
            vec![vec![z.clone(), z.clone()], vec![z.clone(), o.clone()]],
            vec![vec![z.clone(), o.clone()], vec![z.clone(), z.clone()]],
        ];
        let e = LieAlgebra::from_structure_constants("x", &["a", "b"], &c).unwrap_err();
        assert!(matches!(e, Error::NotAntisymmetric { .. }), "{e}");
        let e = LieAlgebra::from_structure_constants("x", &["a"], &c).unwrap_err();
        assert!(matches!(e, Error::TableShape { dim: 1 }), "{e}");
    }
}
