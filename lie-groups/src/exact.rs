//! Exact polynomial group laws of nilpotent Lie groups.

use std::collections::HashMap;
use std::sync::OnceLock;

use nalgebra::DMatrix;

use lie_core::poly_map::{invert_near_identity, substitute_all};
use lie_core::{CompiledPolys, Interrupted, LieAlgebra, Poly, Progress, Rational, Var};

use crate::bch::{BchSeries, ad_series_sparse, exp_ad_sparse, inv_factorial};
use crate::coordinates::{Coordinates, order_names};
use crate::error::GroupError;
use crate::law::{GroupLaw, check_dim};

/// The exact group laws of a nilpotent algebra in coordinates of the first
/// or second kind.
///
/// For a nilpotent algebra `g` of step `s`, the connected and simply
/// connected group `G` has global coordinates of the first kind in which
/// the product is the truncated BCH series, `x * y = BCH(x, y)`, a
/// polynomial (Section 4 of the paper writes it for `G_4`). In an adapted
/// order (see [`lie_core::LieAlgebra::malcev_order`]), and in many others, coordinates of the
/// second kind are global too: the map `tau` from second- to first-kind
/// coordinates, `exp(x_(p_1) a_(p_1)) ... exp(x_(p_n) a_(p_n)) =
/// exp(tau(x))`, is computed by `n - 1` BCH products, and its inverse
/// `sigma` by triangular back-substitution (`tau(x) = x + (terms of degree
/// >= 2)`). Then, in the second kind, `x * y = sigma(BCH(tau x, tau y))`
/// and `x^-1 = sigma(-tau x)`. Where the back-substitution is impossible
/// the chart is not global with polynomial inverse and
/// [`ExactGroup::new`] says so, naming an adapted order that works.
///
/// Also exact, as polynomial matrices in `x`:
/// - `Ad(g)`, column `j` the coefficients of `Ad(g) a_j`: `exp(ad X)` in
///   the first kind, `prod_k exp(x_(p_k) ad a_(p_k))` in the second;
/// - the right-trivialised derivative `g' g^-1 = R(x) x'`:
///   `sum_k ad_X^k / (k+1)!` in the first kind, columns
///   `Ad(exp(x_(p_1) a_(p_1)) ... exp(x_(p_(k-1)) a_(p_(k-1)))) a_(p_k)` in
///   the second (the paper's `R_(g^-1*g)(g')` for `G_4`);
/// - the left-trivialised derivative `g^-1 g' = L(x) x'`:
///   `sum_k (-ad_X)^k / (k+1)!`, resp. columns
///   `Ad(exp(-x_(p_n) a_(p_n)) ... exp(-x_(p_(k+1)) a_(p_(k+1)))) a_(p_k)`.
///
/// Variables: `x1..xn` for the first argument, `y1..yn` for the second.
///
/// The laws evaluate through [`GroupLaw`] exactly at rational points
/// (`GroupLaw<Rational>`) and in `f64` (`GroupLaw<f64>`, through the
/// polynomials compiled once, on first use, by [`CompiledPolys`]).
///
/// # Methods
///
/// - [`new`](Self::new): Derives the laws of `g` in the given coordinates
/// - [`algebra`](Self::algebra): The algebra
/// - [`coordinates`](Self::coordinates): The coordinates
/// - [`dim`](Self::dim): The dimension
/// - [`step`](Self::step): The nilpotency step
/// - [`x_vars`](Self::x_vars): The variables `x1..xn` of the first argument
/// - [`y_vars`](Self::y_vars): The variables `y1..yn` of the second argument
/// - [`compose_law`](Self::compose_law): The composition law: the coordinates of `x y`, polynomials in `x1..xn, y1..yn`
/// - [`inverse_law`](Self::inverse_law): The inverse law: the coordinates of `x^-1`, polynomials in `x1..xn`
/// - [`to_first_kind`](Self::to_first_kind): The first-kind coordinates of the element with these coordinates (`tau`; the identity map for the first kind), in `x1..xn`: the logarithm of the group in these coordinates
/// - [`from_first_kind`](Self::from_first_kind): The coordinates, in this kind, of `exp(sum_i x_i a_i)` (`sigma`), in `x1..xn`: the exponential map of the group in these coordinates
/// - [`adjoint_law`](Self::adjoint_law): The adjoint law `Ad(x)` as a polynomial matrix: entry `[i][j]` is the coefficient of `a_i` in `Ad(x) a_j` (derived once, on first use)
/// - [`right_trivialized_law`](Self::right_trivialized_law): The right-trivialised derivative as a polynomial matrix: `g' g^-1 = sum_i (R(x) x')_i a_i`, entry `[i][j]` of `R`
/// - [`left_trivialized_law`](Self::left_trivialized_law): The left-trivialised derivative as a polynomial matrix: `g^-1 g' = sum_i (L(x) x')_i a_i`, entry `[i][j]` of `L`
/// - [`compiled_compose`](Self::compiled_compose): The composition law compiled for `f64` evaluation, inputs `x1..xn, y1..yn` (compiled once, on first use)
/// - [`compile_in_x`](Self::compile_in_x): Compiles polynomials in `x1..xn` (the inverse, the conversions, or the flattened entries of a matrix) for `f64` evaluation
///
/// # Examples
///
/// The composition law of `G_4` in coordinates of the second kind, as the
/// paper prints it (Section 4.1) with `(a,b,c,d) = (x1,x2,x3,x4)` and
/// `(a',b',c',d') = (y1,y2,y3,y4)`:
///
/// ```
/// use lie_groups::{Coordinates, ExactGroup};
/// use lie_core::{catalogue, Poly};
///
/// let g4 = catalogue::rigid_body();
/// let group = ExactGroup::new(&g4, Coordinates::second(4)).unwrap();
/// let p = |s: &str| Poly::parse(s).unwrap();
/// assert_eq!(group.compose_law()[2], p("x3 + y3 - x2*y1"));
/// assert_eq!(
///     group.compose_law()[3],
///     p("x4 + y4 - x3*(y1 + y2) + x2*y1*(x2 + 2*y2 + y1)/2")
/// );
/// ```
#[derive(Clone, Debug)]
pub struct ExactGroup {
    algebra: LieAlgebra,
    coords: Coordinates,
    step: usize,
    x: Vec<Var>,
    y: Vec<Var>,
    to_first: Vec<Poly>,
    from_first: Vec<Poly>,
    compose: Vec<Poly>,
    inverse: Vec<Poly>,
    /// The sparse columns of `Ad`, `R` and `L` (derived on first use or
    /// by [`ExactGroup::derive_matrices`]), then the dense matrices.
    columns: [OnceLock<Vec<Column>>; 3],
    dense: [OnceLock<Vec<Vec<Poly>>>; 3],
    compiled: Compiled,
}

/// A sparse column: the non-zero `(i, entry)`, sorted by `i`.
type Column = Vec<(usize, Poly)>;

/// Which matrix law: the index into [`ExactGroup`]'s cells.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Law {
    Adjoint = 0,
    Right = 1,
    Left = 2,
}

/// The laws compiled for `f64`, each on first use.
#[derive(Clone, Debug, Default)]
struct Compiled {
    compose: OnceLock<CompiledPolys>,
    inverse: OnceLock<CompiledPolys>,
    exp: OnceLock<CompiledPolys>,
    log: OnceLock<CompiledPolys>,
    adjoint: OnceLock<CompiledPolys>,
    right: OnceLock<CompiledPolys>,
    left: OnceLock<CompiledPolys>,
}

fn poly_vector(vars: &[Var]) -> Vec<Poly> {
    vars.iter().map(|&v| Poly::var(v)).collect()
}

impl ExactGroup {
    /// The largest [`ExactGroup::work_estimate`] derived: `5 * 10^7` term
    /// operations (a few seconds: `chained:15`, step 14).
    pub const MAX_WORK: u64 = 50_000_000;

    /// An estimate of the work of the exact laws of `g` in `coords`, before
    /// it starts, in term operations (saturating), the sum of
    ///
    /// - the Baker–Campbell–Hausdorff series to degree `s` (the step):
    ///   `log(exp X exp Y)` in the free associative algebra is written in
    ///   the Lyndon basis, one elimination of up to `2^s` words for each
    ///   of the `L(s)` Lyndon words of length at most `s` on two letters
    ///   (`L(s) ~ 2^(s+1) / s`): `L(s) 2^s`;
    /// - its evaluation in `g`: one bracket per Lyndon word, costing the
    ///   non-zero structure constants `nnz` (plus `n` for the sums), once
    ///   in the first kind and `n` times in the second (the chart and the
    ///   product): `evals L(s) (nnz + n)`;
    /// - the matrices derived on first use (`Ad`, the two trivialised
    ///   derivatives), by their non-zero entries: each column is a series
    ///   of at most `s` sparse brackets, `16 (E + s nnz)` for each matrix
    ///   (an entry costs as much as about sixteen term operations), where
    ///   `E <= n^2` bounds the entries: column `j` lies in the span of the
    ///   basis elements reachable from `a_j` by brackets with basis
    ///   elements, so `E` is the sum of those reach sets (an abelian
    ///   algebra has `E = n`; one element bracketing into a wide layer
    ///   makes every column wide).
    ///
    /// It tracks the time: `chained:N` grows as `L(N - 1) 2^(N - 1)`
    /// (about 3x per step), an abelian algebra as `n`. The dense matrices
    /// ([`ExactGroup::adjoint_law`], ...) cost `n^2` entries more, on
    /// first use; their sparse columns ([`ExactGroup::adjoint_columns`],
    /// ...) do not. Past
    /// [`ExactGroup::MAX_WORK`], [`ExactGroup::new`] refuses with
    /// [`GroupError::WorkLimit`].
    ///
    /// # Examples
    ///
    /// ```
    /// use lie_core::catalogue;
    /// use lie_groups::{Coordinates, ExactGroup, GroupError};
    ///
    /// let g = catalogue::by_name("chained:14").unwrap();
    /// assert!(ExactGroup::work_estimate(&g, &Coordinates::First) < ExactGroup::MAX_WORK);
    /// let g = catalogue::by_name("chained:16").unwrap();
    /// assert!(ExactGroup::work_estimate(&g, &Coordinates::First) > ExactGroup::MAX_WORK);
    /// let e = ExactGroup::new(&g, Coordinates::First).unwrap_err();
    /// assert!(matches!(e, GroupError::WorkLimit { .. }));
    /// assert!(e.to_string().contains("numeric group"), "{e}");
    /// ```
    pub fn work_estimate(g: &LieAlgebra, coords: &Coordinates) -> u64 {
        let n = g.dim() as f64;
        let s = g.step().unwrap_or(g.dim()).max(1);
        let nnz: usize = g.bracket_table().map(|(_, _, e)| 2 * e.len()).sum();
        let lyndon = lyndon_words_up_to(s);
        let bch = lyndon * 2f64.powi(s.min(1000) as i32);
        let evals = match coords {
            Coordinates::First => 1.0,
            Coordinates::Second { .. } => n.max(1.0),
        };
        let eval = evals * lyndon * (nnz as f64 + n);
        let entries = matrix_entries_bound(g, ExactGroup::MAX_WORK / 48);
        let matrices = 3.0 * 16.0 * (entries as f64 + s as f64 * nnz as f64);
        // `as` saturates (and infinity becomes u64::MAX).
        (bch + eval + matrices) as u64
    }

    /// Derives the laws of `g` in the given coordinates.
    ///
    /// # Errors
    ///
    /// [`GroupError::NotNilpotent`] if `g` is not nilpotent,
    /// [`GroupError::BadOrder`] for an order that is not a permutation,
    /// [`GroupError::NonPolynomialChart`] if the second-kind chart in that
    /// order has no polynomial inverse, [`GroupError::WorkLimit`] when the
    /// [`ExactGroup::work_estimate`] passes [`ExactGroup::MAX_WORK`].
    pub fn new(g: &LieAlgebra, coords: Coordinates) -> Result<ExactGroup, GroupError> {
        ExactGroup::with_progress(g, coords, &Progress::new())
    }

    /// [`ExactGroup::new`] telling `progress` the Lyndon words of the
    /// Baker–Campbell–Hausdorff evaluations done (of all those the
    /// derivation makes) and stopped with [`GroupError::Interrupted`]
    /// once its cancel flag is set; the laws are those of
    /// [`ExactGroup::new`]. (The laws derived on first use, such as
    /// [`ExactGroup::adjoint_law`], are not covered.)
    ///
    /// # Examples
    ///
    /// ```
    /// use std::sync::Arc;
    /// use std::sync::atomic::AtomicBool;
    /// use lie_core::{catalogue, Progress};
    /// use lie_groups::{Coordinates, ExactGroup, GroupError};
    ///
    /// let h = catalogue::heisenberg();
    /// let stop = Progress::new().with_cancel(Arc::new(AtomicBool::new(true)));
    /// let e = ExactGroup::with_progress(&h, Coordinates::First, &stop).unwrap_err();
    /// assert!(matches!(e, GroupError::Interrupted(_)));
    /// let g = ExactGroup::with_progress(&h, Coordinates::First, &Progress::new()).unwrap();
    /// assert_eq!(g.compose_law(), ExactGroup::new(&h, Coordinates::First).unwrap().compose_law());
    /// ```
    ///
    /// # Errors
    ///
    /// Those of [`ExactGroup::new`], and [`GroupError::Interrupted`].
    pub fn with_progress(
        g: &LieAlgebra,
        coords: Coordinates,
        progress: &Progress,
    ) -> Result<ExactGroup, GroupError> {
        ExactGroup::derive_within(g, coords, progress, ExactGroup::MAX_WORK)
    }

    /// [`ExactGroup::with_progress`] with a work limit.
    fn derive_within(
        g: &LieAlgebra,
        coords: Coordinates,
        progress: &Progress,
        limit: u64,
    ) -> Result<ExactGroup, GroupError> {
        progress.check()?;
        let step = g.step().ok_or_else(|| GroupError::NotNilpotent {
            algebra: g.name().to_string(),
        })?;
        // Refused before the work when the estimate passes the limit.
        let work = ExactGroup::work_estimate(g, &coords);
        if work > limit {
            return Err(GroupError::WorkLimit {
                algebra: g.name().to_string(),
                dim: g.dim(),
                step,
                requested: work,
                limit,
            });
        }
        let n = g.dim();
        if let Coordinates::Second { order } = &coords {
            Coordinates::second_with_order(g, order)?;
        }
        let bch = BchSeries::cached(step);
        let x = Var::indexed("x", n);
        let y = Var::indexed("y", n);
        let xs = poly_vector(&x);
        let ys = poly_vector(&y);
        // Progress in Lyndon words: one BCH evaluation in the first kind,
        // n in the second (n - 1 for the chart, one for the product).
        let evals = match &coords {
            Coordinates::First => 1,
            Coordinates::Second { .. } => n.max(1),
        };
        let total = (evals * bch.words()) as u64;
        let mut done = 0u64;
        let mut tick = |_: usize| {
            done += 1;
            progress.tick(done, total)
        };
        let (to_first, from_first, compose, inverse) = match &coords {
            Coordinates::First => {
                let compose = bch.eval_with(g, &xs, &ys, &mut tick)?;
                let inverse = xs.iter().map(|p| -p).collect();
                (xs.clone(), xs.clone(), compose, inverse)
            }
            Coordinates::Second { order } => {
                let tau = second_to_first(g, &bch, order, &xs, &mut tick)?;
                let sigma = invert_near_identity(&tau, &x, step).ok_or_else(|| {
                    GroupError::NonPolynomialChart {
                        order: order_names(g, order),
                        suggestion: match g.malcev_order() {
                            Some(o) => order_names(g, &o),
                            None => "none exists for this basis; change the basis".into(),
                        },
                    }
                })?;
                let tau_y: Vec<Poly> = {
                    let rename: HashMap<Var, Var> =
                        x.iter().copied().zip(y.iter().copied()).collect();
                    tau.iter().map(|p| p.rename(&rename)).collect()
                };
                let z = bch.eval_with(g, &tau, &tau_y, &mut tick)?;
                let compose = substitute_all(&sigma, &x, &z);
                let neg: Vec<Poly> = tau.iter().map(|p| -p).collect();
                let inverse = substitute_all(&sigma, &x, &neg);
                (tau, sigma, compose, inverse)
            }
        };
        Ok(ExactGroup {
            algebra: g.clone(),
            coords,
            step,
            x,
            y,
            to_first,
            from_first,
            compose,
            inverse,
            columns: Default::default(),
            dense: Default::default(),
            compiled: Compiled::default(),
        })
    }

    /// The algebra.
    pub fn algebra(&self) -> &LieAlgebra {
        &self.algebra
    }

    /// The coordinates.
    pub fn coordinates(&self) -> &Coordinates {
        &self.coords
    }

    /// The dimension.
    pub fn dim(&self) -> usize {
        self.algebra.dim()
    }

    /// The nilpotency step.
    pub fn step(&self) -> usize {
        self.step
    }

    /// The variables `x1..xn` of the first argument.
    pub fn x_vars(&self) -> &[Var] {
        &self.x
    }

    /// The variables `y1..yn` of the second argument.
    pub fn y_vars(&self) -> &[Var] {
        &self.y
    }

    /// The composition law: the coordinates of `x y`, polynomials in
    /// `x1..xn, y1..yn`.
    pub fn compose_law(&self) -> &[Poly] {
        &self.compose
    }

    /// The inverse law: the coordinates of `x^-1`, polynomials in `x1..xn`.
    pub fn inverse_law(&self) -> &[Poly] {
        &self.inverse
    }

    /// The first-kind coordinates of the element with these coordinates
    /// (`tau`; the identity map for the first kind), in `x1..xn`: the
    /// logarithm of the group in these coordinates.
    pub fn to_first_kind(&self) -> &[Poly] {
        &self.to_first
    }

    /// The coordinates, in this kind, of `exp(sum_i x_i a_i)` (`sigma`), in
    /// `x1..xn`: the exponential map of the group in these coordinates.
    pub fn from_first_kind(&self) -> &[Poly] {
        &self.from_first
    }

    /// `exp(t ad a_i) v` on sparse vectors.
    fn exp_ad_basis(&self, i: usize, t: &Poly, v: Column) -> Column {
        exp_ad_sparse(&self.algebra, i, t, v, self.step)
            .expect("the columns are sorted and in range by construction")
    }

    /// Column `j` of a matrix law.
    fn column(&self, law: Law, j: usize, xs: &[(usize, Poly)]) -> Column {
        let g = &self.algebra;
        let unit = vec![(j, Poly::one())];
        match (&self.coords, law) {
            (Coordinates::First, Law::Adjoint) => {
                ad_series_sparse(g, xs, unit, inv_factorial, self.step)
                    .expect("x and the unit vector are sorted and in range")
            }
            (Coordinates::First, _) => {
                let right = law == Law::Right;
                let coeff = |k: usize| {
                    let c = inv_factorial(k + 1);
                    if !right && k % 2 == 1 { -c } else { c }
                };
                ad_series_sparse(g, xs, unit, coeff, self.step)
                    .expect("x and the unit vector are sorted and in range")
            }
            (Coordinates::Second { order }, Law::Adjoint) => {
                let mut v = unit;
                for &p in order.iter().rev() {
                    v = self.exp_ad_basis(p, &Poly::var(self.x[p]), v);
                }
                v
            }
            (Coordinates::Second { order }, _) => {
                let k = order.iter().position(|&p| p == j).expect("a permutation");
                let mut v = unit;
                if law == Law::Right {
                    for &m in order[..k].iter().rev() {
                        v = self.exp_ad_basis(m, &Poly::var(self.x[m]), v);
                    }
                } else {
                    for &m in &order[k + 1..] {
                        v = self.exp_ad_basis(m, &-&Poly::var(self.x[m]), v);
                    }
                }
                v
            }
        }
    }

    /// Derives the columns of the matrix laws not derived yet, telling
    /// `progress` the columns done of `3 n`.
    fn derive_columns(&self, laws: &[Law], progress: &Progress) -> Result<(), Interrupted> {
        let n = self.dim();
        let xs: Vec<(usize, Poly)> = self.x.iter().map(|&v| Poly::var(v)).enumerate().collect();
        let total = (laws.len() * n) as u64;
        let mut done = 0u64;
        for &law in laws {
            let cell = &self.columns[law as usize];
            if cell.get().is_some() {
                done += n as u64;
                continue;
            }
            let mut cols = Vec::with_capacity(n);
            for j in 0..n {
                progress.tick(done, total)?;
                cols.push(self.column(law, j, &xs));
                done += 1;
            }
            let _ = cell.set(cols);
        }
        progress.tick(done, total)
    }

    fn columns_of(&self, law: Law) -> &[Column] {
        let cell = &self.columns[law as usize];
        if cell.get().is_none() {
            self.derive_columns(&[law], &Progress::new())
                .expect("a handle that never cancels");
        }
        cell.get().expect("derived above")
    }

    fn dense_of(&self, law: Law) -> &[Vec<Poly>] {
        self.dense[law as usize].get_or_init(|| {
            let n = self.dim();
            let mut m = vec![vec![Poly::zero(); n]; n];
            for (j, col) in self.columns_of(law).iter().enumerate() {
                for (i, p) in col {
                    m[*i][j] = p.clone();
                }
            }
            m
        })
    }

    /// The most entries of the dense matrices [`ExactGroup::adjoint_law`],
    /// [`ExactGroup::right_trivialized_law`] and
    /// [`ExactGroup::left_trivialized_law`] together (`3 n^2`) that
    /// [`ExactGroup::check_dense_matrices`] lets through: `10^7`, an
    /// algebra of dimension 1825 (about a gigabyte once printed).
    pub const MAX_DENSE_ENTRIES: u64 = 10_000_000;

    /// Checks, before the dense matrices are asked for, that their `3 n^2`
    /// entries are within [`ExactGroup::MAX_DENSE_ENTRIES`] (the sparse
    /// columns, [`ExactGroup::adjoint_columns`], have no such limit).
    ///
    /// # Errors
    ///
    /// [`GroupError::DenseLimit`], naming the entries and the limit.
    ///
    /// # Examples
    ///
    /// ```
    /// use lie_core::{catalogue, LieAlgebra};
    /// use lie_groups::{Coordinates, ExactGroup, GroupError};
    ///
    /// let g = ExactGroup::new(&catalogue::heisenberg(), Coordinates::First).unwrap();
    /// assert!(g.check_dense_matrices().is_ok());
    /// let names: Vec<String> = (1..=1826).map(|i| format!("a{i}")).collect();
    /// let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    /// let big = LieAlgebra::builder("big", &refs).build().unwrap();
    /// let g = ExactGroup::new(&big, Coordinates::First).unwrap();
    /// assert_eq!(g.adjoint_columns()[7].len(), 1);
    /// let e = g.check_dense_matrices().unwrap_err();
    /// assert!(matches!(e, GroupError::DenseLimit { entries: 10_002_828, .. }), "{e}");
    /// ```
    pub fn check_dense_matrices(&self) -> Result<(), GroupError> {
        let n = self.dim() as u64;
        let entries = n.saturating_mul(n).saturating_mul(3);
        if entries > ExactGroup::MAX_DENSE_ENTRIES {
            return Err(GroupError::DenseLimit {
                algebra: self.algebra.name().to_string(),
                dim: self.dim(),
                entries,
                limit: ExactGroup::MAX_DENSE_ENTRIES,
            });
        }
        Ok(())
    }

    /// Derives now the matrix laws that are otherwise derived on first use
    /// ([`ExactGroup::adjoint_law`] and the trivialised derivatives, in
    /// their sparse columns), telling `progress` the columns done (of `3
    /// n`) and stopping with [`GroupError::Interrupted`] once its cancel
    /// flag is set; the laws read afterwards are the same. A law derived
    /// before is not derived again.
    ///
    /// # Errors
    ///
    /// [`GroupError::Interrupted`].
    ///
    /// # Examples
    ///
    /// ```
    /// use std::sync::Arc;
    /// use std::sync::atomic::AtomicBool;
    /// use lie_core::{catalogue, Progress};
    /// use lie_groups::{Coordinates, ExactGroup, GroupError};
    ///
    /// let g = ExactGroup::new(&catalogue::heisenberg(), Coordinates::First).unwrap();
    /// let stop = Progress::new().with_cancel(Arc::new(AtomicBool::new(true)));
    /// assert!(matches!(g.derive_matrices(&stop), Err(GroupError::Interrupted(_))));
    /// g.derive_matrices(&Progress::new()).unwrap();
    /// assert_eq!(g.adjoint_columns()[1].len(), 2); // Ad(x) a2 = a2 + x1 a3
    /// ```
    pub fn derive_matrices(&self, progress: &Progress) -> Result<(), GroupError> {
        Ok(self.derive_columns(&[Law::Adjoint, Law::Right, Law::Left], progress)?)
    }

    /// [`ExactGroup::derive_matrices`] for the adjoint law and the
    /// right-trivialised derivative alone (columns done of `2 n`), for work
    /// that never reads the left one.
    ///
    /// # Errors
    ///
    /// [`GroupError::Interrupted`].
    ///
    /// # Examples
    ///
    /// ```
    /// use lie_core::{catalogue, Progress};
    /// use lie_groups::{Coordinates, ExactGroup};
    ///
    /// let g = ExactGroup::new(&catalogue::heisenberg(), Coordinates::First).unwrap();
    /// g.derive_adjoint_and_right(&Progress::new()).unwrap();
    /// assert_eq!(g.adjoint_columns()[1].len(), 2); // Ad(x) a2 = a2 + x1 a3
    /// ```
    pub fn derive_adjoint_and_right(&self, progress: &Progress) -> Result<(), GroupError> {
        Ok(self.derive_columns(&[Law::Adjoint, Law::Right], progress)?)
    }

    /// The adjoint law `Ad(x)` as a polynomial matrix: entry `[i][j]` is
    /// the coefficient of `a_i` in `Ad(x) a_j` (derived once, on first
    /// use; `n^2` entries, most of them zero in a large group: see
    /// [`ExactGroup::adjoint_columns`]).
    pub fn adjoint_law(&self) -> &[Vec<Poly>] {
        self.dense_of(Law::Adjoint)
    }

    /// The right-trivialised derivative as a polynomial matrix: `g' g^-1 =
    /// sum_i (R(x) x')_i a_i`, entry `[i][j]` of `R`.
    pub fn right_trivialized_law(&self) -> &[Vec<Poly>] {
        self.dense_of(Law::Right)
    }

    /// The left-trivialised derivative as a polynomial matrix: `g^-1 g' =
    /// sum_i (L(x) x')_i a_i`, entry `[i][j]` of `L`.
    pub fn left_trivialized_law(&self) -> &[Vec<Poly>] {
        self.dense_of(Law::Left)
    }

    /// [`ExactGroup::adjoint_law`] by its non-zero entries: column `j` is
    /// the list of `(i, Ad(x)_ij)`, sorted by `i`. It costs what the
    /// non-zero entries cost (an abelian group of any dimension: `n`
    /// entries), where the dense matrix costs `n^2`.
    pub fn adjoint_columns(&self) -> &[Vec<(usize, Poly)>] {
        self.columns_of(Law::Adjoint)
    }

    /// [`ExactGroup::right_trivialized_law`] by its non-zero entries, as
    /// [`ExactGroup::adjoint_columns`].
    pub fn right_trivialized_columns(&self) -> &[Vec<(usize, Poly)>] {
        self.columns_of(Law::Right)
    }

    /// [`ExactGroup::left_trivialized_law`] by its non-zero entries, as
    /// [`ExactGroup::adjoint_columns`].
    pub fn left_trivialized_columns(&self) -> &[Vec<(usize, Poly)>] {
        self.columns_of(Law::Left)
    }

    /// The composition law compiled for `f64` evaluation, inputs `x1..xn,
    /// y1..yn` (compiled once, on first use).
    pub fn compiled_compose(&self) -> &CompiledPolys {
        self.compiled.compose.get_or_init(|| {
            let vars: Vec<Var> = self.x.iter().chain(&self.y).copied().collect();
            CompiledPolys::new(&self.compose, &vars)
                .expect("the composition law is a polynomial in x and y")
        })
    }

    /// Compiles polynomials in `x1..xn` (the inverse, the conversions, or
    /// the flattened entries of a matrix) for `f64` evaluation.
    pub fn compile_in_x(&self, polys: &[Poly]) -> CompiledPolys {
        CompiledPolys::new(polys, &self.x).expect("the laws are polynomials in x")
    }

    fn compiled_matrix<'a>(
        &'a self,
        cell: &'a OnceLock<CompiledPolys>,
        m: &[Vec<Poly>],
    ) -> &'a CompiledPolys {
        cell.get_or_init(|| {
            let flat: Vec<Poly> = m.iter().flatten().cloned().collect();
            self.compile_in_x(&flat)
        })
    }

    /// The compiled inverse, exponential, logarithm (`x1..xn` to `n`
    /// values) and adjoint (`n * n` values, row-major).
    pub(crate) fn compiled_inverse(&self) -> &CompiledPolys {
        self.compiled
            .inverse
            .get_or_init(|| self.compile_in_x(&self.inverse))
    }

    pub(crate) fn compiled_exp(&self) -> &CompiledPolys {
        self.compiled
            .exp
            .get_or_init(|| self.compile_in_x(&self.from_first))
    }

    pub(crate) fn compiled_log(&self) -> &CompiledPolys {
        self.compiled
            .log
            .get_or_init(|| self.compile_in_x(&self.to_first))
    }

    pub(crate) fn compiled_adjoint(&self) -> &CompiledPolys {
        self.compiled_matrix(&self.compiled.adjoint, self.adjoint_law())
    }

    fn exact_map(&self, x: &[Rational]) -> HashMap<Var, Rational> {
        self.x.iter().copied().zip(x.iter().cloned()).collect()
    }

    fn eval_exact_matrix(
        &self,
        m: &[Vec<Poly>],
        x: &[Rational],
    ) -> Result<DMatrix<Rational>, GroupError> {
        check_dim("x", self.dim(), x.len())?;
        let map = self.exact_map(x);
        let n = self.dim();
        let values: Vec<Vec<Rational>> = m.iter().map(|row| eval_all(row, &map)).collect();
        Ok(DMatrix::from_fn(n, n, |i, j| values[i][j].clone()))
    }

    fn eval_exact_vector(
        &self,
        polys: &[Poly],
        x: &[Rational],
    ) -> Result<Vec<Rational>, GroupError> {
        check_dim("x", self.dim(), x.len())?;
        Ok(eval_all(polys, &self.exact_map(x)))
    }

    fn eval_f64_vector(&self, c: &CompiledPolys, x: &[f64]) -> Result<Vec<f64>, GroupError> {
        check_dim("x", self.dim(), x.len())?;
        Ok(c.eval(x))
    }

    fn eval_f64_matrix(&self, c: &CompiledPolys, x: &[f64]) -> Result<DMatrix<f64>, GroupError> {
        check_dim("x", self.dim(), x.len())?;
        let flat = c.eval(x);
        let n = self.dim();
        // Row-major flattening of entries [i][j].
        Ok(DMatrix::from_fn(n, n, |i, j| flat[i * n + j]))
    }
}

/// The exact law at rational points.
impl GroupLaw<Rational> for ExactGroup {
    fn algebra(&self) -> &LieAlgebra {
        &self.algebra
    }
    fn compose(&self, x: &[Rational], y: &[Rational]) -> Result<Vec<Rational>, GroupError> {
        check_dim("x", self.dim(), x.len())?;
        check_dim("y", self.dim(), y.len())?;
        let mut map = self.exact_map(x);
        for (v, c) in self.y.iter().zip(y) {
            map.insert(*v, c.clone());
        }
        Ok(eval_all(&self.compose, &map))
    }
    fn inverse(&self, x: &[Rational]) -> Result<Vec<Rational>, GroupError> {
        self.eval_exact_vector(&self.inverse, x)
    }
    fn exp(&self, v: &[Rational]) -> Result<Vec<Rational>, GroupError> {
        self.eval_exact_vector(&self.from_first, v)
    }
    fn log(&self, x: &[Rational]) -> Result<Vec<Rational>, GroupError> {
        self.eval_exact_vector(&self.to_first, x)
    }
    fn adjoint(&self, x: &[Rational]) -> Result<DMatrix<Rational>, GroupError> {
        self.check_dense_matrices()?;
        self.eval_exact_matrix(self.adjoint_law(), x)
    }
    fn right_trivialized(&self, x: &[Rational]) -> Result<DMatrix<Rational>, GroupError> {
        self.check_dense_matrices()?;
        self.eval_exact_matrix(self.right_trivialized_law(), x)
    }
    fn left_trivialized(&self, x: &[Rational]) -> Result<DMatrix<Rational>, GroupError> {
        self.check_dense_matrices()?;
        self.eval_exact_matrix(self.left_trivialized_law(), x)
    }
}

/// The exact law in `f64`, through the compiled polynomials.
impl GroupLaw<f64> for ExactGroup {
    fn algebra(&self) -> &LieAlgebra {
        &self.algebra
    }
    fn compose(&self, x: &[f64], y: &[f64]) -> Result<Vec<f64>, GroupError> {
        check_dim("x", self.dim(), x.len())?;
        check_dim("y", self.dim(), y.len())?;
        let mut out = vec![0.0; self.dim()];
        self.compiled_compose().eval_parts_to(&[x, y], &mut out);
        Ok(out)
    }
    fn inverse(&self, x: &[f64]) -> Result<Vec<f64>, GroupError> {
        self.eval_f64_vector(self.compiled_inverse(), x)
    }
    fn exp(&self, v: &[f64]) -> Result<Vec<f64>, GroupError> {
        self.eval_f64_vector(self.compiled_exp(), v)
    }
    fn log(&self, x: &[f64]) -> Result<Vec<f64>, GroupError> {
        self.eval_f64_vector(self.compiled_log(), x)
    }
    fn adjoint(&self, x: &[f64]) -> Result<DMatrix<f64>, GroupError> {
        self.check_dense_matrices()?;
        self.eval_f64_matrix(self.compiled_adjoint(), x)
    }
    fn right_trivialized(&self, x: &[f64]) -> Result<DMatrix<f64>, GroupError> {
        self.check_dense_matrices()?;
        let c = self.compiled_matrix(&self.compiled.right, self.right_trivialized_law());
        self.eval_f64_matrix(c, x)
    }
    fn left_trivialized(&self, x: &[f64]) -> Result<DMatrix<f64>, GroupError> {
        self.check_dense_matrices()?;
        let c = self.compiled_matrix(&self.compiled.left, self.left_trivialized_law());
        self.eval_f64_matrix(c, x)
    }
}

/// An upper bound of the non-zero entries of the matrix laws' columns:
/// column `j` of `Ad(x) = exp(ad x)` (and of the trivialised derivatives,
/// series in `ad x`) lies in the span of the basis elements reachable from
/// `a_j` through `a_k -> supp [a_i, a_k]`, so the sum over `j` of those
/// reach sets bounds the entries. The search stops once `cap` nodes and
/// edges are visited; the bound is then `n^2`.
fn matrix_entries_bound(g: &LieAlgebra, cap: u64) -> u64 {
    let n = g.dim();
    let mut next: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (i, j, entries) in g.bracket_table() {
        for (k, _, _) in entries {
            // ad a_i maps a_j to [a_i, a_j], ad a_j maps a_i to -[a_i, a_j].
            next[j].push(*k);
            next[i].push(*k);
        }
    }
    for v in &mut next {
        v.sort_unstable();
        v.dedup();
    }
    let full = (n as u64).saturating_mul(n as u64);
    let mut seen = vec![usize::MAX; n];
    let (mut total, mut visited) = (0u64, 0u64);
    let mut stack = Vec::new();
    for j in 0..n {
        seen[j] = j;
        stack.push(j);
        while let Some(k) = stack.pop() {
            total += 1;
            visited += 1 + next[k].len() as u64;
            if visited > cap {
                return full;
            }
            for &m in &next[k] {
                if seen[m] != j {
                    seen[m] = j;
                    stack.push(m);
                }
            }
        }
    }
    total.min(full)
}

fn eval_all(polys: &[Poly], map: &HashMap<Var, Rational>) -> Vec<Rational> {
    polys
        .iter()
        .map(|p| {
            p.eval_exact(map)
                .as_constant()
                .expect("all variables have values")
        })
        .collect()
}

/// The number of Lyndon words of length at most `s` on two letters, by
/// Witt's formula (as `f64`: it only sizes an estimate). Lengths past 60
/// are left out: the words up to 60 (about 4e16) already exceed any limit
/// the estimate is checked against.
fn lyndon_words_up_to(s: usize) -> f64 {
    (1..=s.min(60))
        .map(|d| lie_core::free_nilpotent::witt_dimension(2, d) as f64)
        .sum()
}

/// First-kind coordinates of `prod_k exp(x_(p_k) a_(p_k))`.
fn second_to_first(
    g: &LieAlgebra,
    bch: &BchSeries,
    order: &[usize],
    xs: &[Poly],
    tick: &mut dyn FnMut(usize) -> Result<(), Interrupted>,
) -> Result<Vec<Poly>, Interrupted> {
    let n = g.dim();
    let single = |i: usize| {
        let mut v = vec![Poly::zero(); n];
        v[i] = xs[i].clone();
        v
    };
    let mut w = single(*order.last().expect("non-empty basis"));
    for &p in order[..n - 1].iter().rev() {
        w = bch.eval_with(g, &single(p), &w, tick)?;
    }
    Ok(w)
}

#[cfg(test)]
mod tests {
    use super::*;
    use lie_core::catalogue;

    /// The entry bound of the matrix laws is an upper bound of their
    /// non-zero entries (checked on the derived columns) and is the exact
    /// reach count on small algebras: Heisenberg's columns reach {x, z},
    /// {y, z}, {z}.
    #[test]
    fn the_matrix_entry_bound_bounds_the_columns() {
        let h = catalogue::heisenberg();
        assert_eq!(matrix_entries_bound(&h, u64::MAX), 5);
        for name in ["heisenberg", "chained:4", "chained:6", "rigid-body"] {
            let g = catalogue::by_name(name).unwrap();
            let bound = matrix_entries_bound(&g, u64::MAX);
            let e = ExactGroup::new(&g, Coordinates::First).unwrap();
            for cols in [
                e.adjoint_columns(),
                e.right_trivialized_columns(),
                e.left_trivialized_columns(),
            ] {
                let entries: usize = cols.iter().map(Vec::len).sum();
                assert!(entries as u64 <= bound, "{name}: {entries} > {bound}");
            }
        }
        // A cap reached gives n^2.
        let g = catalogue::by_name("chained:6").unwrap();
        assert_eq!(matrix_entries_bound(&g, 3), 36);
    }

    /// An algebra with few brackets whose columns are wide: `[u_i, w] =
    /// z`, `[w, z] = sum b_l`, `[w, b_l] = c_l` (nilpotent of step 4).
    /// Every column `Ad(x) u_i` holds `u_i, z` and all the `b` and `c`, so
    /// its matrices have about `2 m p` entries although the structure
    /// constants number about `4 p`: the estimate counts the entries and
    /// refuses it before any work.
    #[test]
    fn wide_columns_are_counted_before_the_work() {
        let (m, p) = (1500, 1500);
        let mut names: Vec<String> = (0..m).map(|i| format!("u{i}")).collect();
        names.extend(["w".to_string(), "z".to_string()]);
        names.extend((0..p).map(|l| format!("b{l}")));
        names.extend((0..p).map(|l| format!("c{l}")));
        let n = names.len();
        let (w, z, b, c) = (m, m + 1, m + 2, m + 2 + p);
        let unit = |k: usize| {
            let mut v = vec![Rational::ZERO; n];
            v[k] = Rational::ONE;
            v
        };
        let mut brackets: Vec<(usize, usize, Vec<Rational>)> =
            (0..m).map(|i| (i, w, unit(z))).collect();
        let mut sum_b = vec![Rational::ZERO; n];
        for l in 0..p {
            sum_b[b + l] = Rational::ONE;
            brackets.push((w, b + l, unit(c + l)));
        }
        brackets.push((w, z, sum_b));
        let basis: Vec<&str> = names.iter().map(String::as_str).collect();
        let g = LieAlgebra::from_brackets("wide", &basis, &brackets).unwrap();
        let entries = matrix_entries_bound(&g, u64::MAX);
        assert!(entries as usize >= m * 2 * p, "{entries}");
        let e = ExactGroup::new(&g, Coordinates::First).unwrap_err();
        assert!(matches!(e, GroupError::WorkLimit { .. }), "{e}");
    }

    /// The dense matrices through the group law's interface are refused
    /// past [`ExactGroup::MAX_DENSE_ENTRIES`] before they are built.
    #[test]
    fn the_group_laws_dense_matrices_are_limited() {
        let names: Vec<String> = (0..1900).map(|i| format!("e{i}")).collect();
        let basis: Vec<&str> = names.iter().map(String::as_str).collect();
        let g = LieAlgebra::from_brackets("abelian", &basis, &[]).unwrap();
        let e = ExactGroup::new(&g, Coordinates::First).unwrap();
        let x = vec![0.0; 1900];
        for r in [
            GroupLaw::<f64>::adjoint(&e, &x),
            GroupLaw::<f64>::right_trivialized(&e, &x),
            GroupLaw::<f64>::left_trivialized(&e, &x),
        ] {
            assert!(matches!(r, Err(GroupError::DenseLimit { .. })), "{r:?}");
        }
        let q = vec![Rational::ZERO; 1900];
        assert!(matches!(
            GroupLaw::<Rational>::adjoint(&e, &q),
            Err(GroupError::DenseLimit { .. })
        ));
    }

    fn p(s: &str) -> Poly {
        Poly::parse(s).unwrap()
    }

    #[test]
    fn lyndon_word_counts() {
        // 2, 1, 2, 3, 6, 9, 18, 30 Lyndon words of lengths 1..=8.
        assert_eq!(lyndon_words_up_to(8), 71.0);
        assert_eq!(lyndon_words_up_to(1), 2.0);
    }

    #[test]
    fn the_work_limit_is_checked_before_the_work() {
        let g = catalogue::by_name("chained:8").unwrap();
        let h = catalogue::by_name("chained:9").unwrap();
        let (wg, wh) = (
            ExactGroup::work_estimate(&g, &Coordinates::First),
            ExactGroup::work_estimate(&h, &Coordinates::First),
        );
        assert!(wg < wh);
        // Just under the limit it runs, just over it is an error naming it.
        let p = Progress::new();
        let ok = ExactGroup::derive_within(&g, Coordinates::First, &p, wg).unwrap();
        assert_eq!(ok.dim(), 8);
        let err = ExactGroup::derive_within(&h, Coordinates::First, &p, wg).unwrap_err();
        assert!(
            matches!(err, GroupError::WorkLimit { requested, limit, step: 8, dim: 9, .. } if requested == wh && limit == wg),
            "{err}"
        );
        let m = err.to_string();
        assert!(
            m.contains(&wh.to_string()) && m.contains(&wg.to_string()),
            "{m}"
        );
        assert!(m.contains("numeric group"), "{m}");
        // The second kind evaluates the series n times.
        let second = ExactGroup::work_estimate(&g, &Coordinates::second(8));
        assert!(second > wg);
    }

    #[test]
    fn heisenberg_first_kind() {
        let g = ExactGroup::new(&catalogue::heisenberg(), Coordinates::First).unwrap();
        assert_eq!(g.compose_law()[2], p("x3 + y3 + x1*y2/2 - x2*y1/2"));
        assert_eq!(g.inverse_law()[2], p("-x3"));
    }

    #[test]
    fn not_nilpotent_is_an_error() {
        let e = ExactGroup::new(&catalogue::sl2(), Coordinates::First).unwrap_err();
        assert!(matches!(e, GroupError::NotNilpotent { .. }), "{e:?}");
        assert!(e.to_string().contains("numeric laws are available"), "{e}");
    }

    #[test]
    fn any_order_of_heisenberg_works() {
        let h = catalogue::heisenberg();
        let c = Coordinates::second_with_order(&h, &[2, 1, 0]).unwrap();
        let g = ExactGroup::new(&h, c).unwrap();
        // exp(x3 a3) exp(x2 a2) exp(x1 a1) = exp(x1 a1 + x2 a2 + (x3 - x1 x2/2) a3)
        assert_eq!(g.to_first_kind()[2], p("x3 - x1*x2/2"));
        assert_eq!(g.from_first_kind()[2], p("x3 + x1*x2/2"));
    }
}
