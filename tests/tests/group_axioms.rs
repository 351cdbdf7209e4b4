//! Group-axiom suites for `lie-groups` (issue "Lie groups in coordinates of
//! the first and second kind", section Tests).
//!
//! One generic check per axiom ([`TestGroup`] abstracts over the kind of
//! group and of number), run for every group below, in the style of the
//! sophus `test_suite`:
//!
//! - *exact groups* ([`ExactGroup`]) of `heisenberg`, `rigid-body`,
//!   `kinematic-car`, `chained:3..6`, `free-nilpotent:2,3`,
//!   `free-nilpotent:3,2`, `free-nilpotent:2,4`, `free-nilpotent:2,5` and
//!   of the Heisenberg algebra in a non-adapted basis, in coordinates of
//!   the first kind and of the second kind in basis order and in other
//!   orders (reversed, non-adapted). Each is checked
//!   twice: *exactly* at rational points (`compose_exact`, `inverse_exact`
//!   and the polynomial matrices evaluated over Q), and in `f64` through
//!   the compiled laws. Where the axiom is a polynomial identity it is also
//!   checked symbolically, once per group: identity, inverse,
//!   associativity, `Ad` a homomorphism, `Ad(exp X) = exp(ad X)` (a finite
//!   series: the algebras are nilpotent), both round trips between the
//!   kinds, and the trivialised derivatives against the derivative of the
//!   composition law (`R(x)_ij = d/dy_j log(y x^-1)_i` at `y = x`,
//!   `L(x)_ij = d/dy_j log(x^-1 y)_i`);
//! - *numeric groups* ([`NumericGroup`] over
//!   [`MatrixRepresentation::builtin`]) of `se2`, `so3`, `sl2`, `aff1`,
//!   `heisenberg`, `rigid-body`, `kinematic-car` and `chained:5` in both
//!   kinds near the identity, with the trivialised derivatives against
//!   central differences of the law, and the nilpotent ones against their
//!   exact laws;
//! - the exact laws against the matrices of the representation
//!   (`matrix(x) matrix(y) = matrix(x y)`, inverses, `exp`, `Ad` as
//!   conjugation), and the numeric laws against the exact ones (product,
//!   inverse, `exp`, `log`, `Ad`, `R`, `L`);
//! - the typed groups (`Group<A, K>`, `MatrixGroup<A, K>`) through the
//!   [`LieGroup`] trait, and `Group` against `MatrixGroup` for the same
//!   algebra and kind;
//! - bad input, one test each: orders that are not permutations, exact laws
//!   for non-nilpotent algebras, representations that miss a bracket,
//!   logarithms outside their domain, and a basis with no polynomial chart
//!   of the second kind;
//! - at the end, regression tests for two library bugs found while writing
//!   the suite (both fixed).

use std::collections::HashMap;
use std::fmt::Debug;
use std::sync::LazyLock;

use approx::relative_eq;
use lie_core::{
    Aff1Algebra, ChainedAlgebra, Coefficient, CompiledPolys, HeisenbergAlgebra,
    KinematicCarAlgebra, LieAlgebra, NamedAlgebra, Poly, Rational, RigidBodyAlgebra, Se2Algebra,
    Sl2Algebra, So3Algebra, Var, catalogue,
};
use lie_groups::{
    Coordinates, ExactGroup, FirstKind, Group, GroupError, LieGroup, MatrixGroup,
    MatrixRepresentation, NumericGroup, SecondKind, log_matrix,
};
use nalgebra::{DMatrix, SMatrix, SVector};
use proptest::prelude::*;
use proptest::test_runner::{FileFailurePersistence, TestCaseError};

// ---------------------------------------------------------------------------
// Configuration and strategies
// ---------------------------------------------------------------------------

/// The largest dimension among the groups below (`free-nilpotent:2,5`);
/// points are drawn in this dimension and truncated.
const MAX_DIM: usize = 14;

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 40,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/proptest-regressions/group_axioms.txt"
        )))),
        ..ProptestConfig::default()
    }
}

fn q(n: i64) -> Rational {
    Rational::from(n)
}

/// Rationals in `[-2, 2]` with denominators up to 4.
fn rational() -> impl Strategy<Value = Rational> {
    (1i64..=4).prop_flat_map(|d| (-2 * d..=2 * d).prop_map(move |n| Rational::new(n, d)))
}

fn rational_point() -> impl Strategy<Value = Vec<Rational>> {
    prop::collection::vec(rational(), MAX_DIM)
}

fn real_point(r: f64) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-r..=r, MAX_DIM)
}

// ---------------------------------------------------------------------------
// Numbers, vectors and matrices over Q, f64 and Q[x]
// ---------------------------------------------------------------------------

/// The coefficient rings the checks run over: exact (`==`) or `f64` (to a
/// relative tolerance).
trait Scalar: Coefficient + Debug + PartialEq {
    fn from_q(r: &Rational) -> Self;
    fn close(&self, other: &Self, tol: f64) -> bool;
}

impl Scalar for Rational {
    fn from_q(r: &Rational) -> Self {
        r.clone()
    }
    fn close(&self, other: &Self, _tol: f64) -> bool {
        self == other
    }
}

impl Scalar for Poly {
    fn from_q(r: &Rational) -> Self {
        Poly::constant(r.clone())
    }
    fn close(&self, other: &Self, _tol: f64) -> bool {
        self == other
    }
}

impl Scalar for f64 {
    fn from_q(r: &Rational) -> Self {
        r.to_f64()
    }
    fn close(&self, other: &Self, tol: f64) -> bool {
        (self - other).abs() <= tol * (1.0 + self.abs().max(other.abs()))
    }
}

type Mat<S> = Vec<Vec<S>>;

fn add<S: Scalar>(a: &S, b: &S) -> S {
    let mut s = a.clone();
    s.add_scaled(&Rational::ONE, 1.0, b);
    s
}

fn scaled<S: Scalar>(c: &Rational, a: &S) -> S {
    let mut s = S::zero();
    s.add_scaled(c, c.to_f64(), a);
    s
}

fn scale_vec<S: Scalar>(s: &S, v: &[S]) -> Vec<S> {
    v.iter().map(|vi| s.mul(vi)).collect()
}

fn mat_identity<S: Scalar>(n: usize) -> Mat<S> {
    (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    if i == j {
                        S::from_q(&Rational::ONE)
                    } else {
                        S::zero()
                    }
                })
                .collect()
        })
        .collect()
}

fn mat_mul<S: Scalar>(a: &Mat<S>, b: &Mat<S>) -> Mat<S> {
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

fn mat_vec<S: Scalar>(a: &Mat<S>, v: &[S]) -> Vec<S> {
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
/// otherwise (the `f64` matrices here have norm below 2).
fn mat_exp<S: Scalar>(m: &Mat<S>) -> Mat<S> {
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

fn vec_close<S: Scalar>(a: &[S], b: &[S], tol: f64) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.close(y, tol))
}

fn mat_close<S: Scalar>(a: &Mat<S>, b: &Mat<S>, tol: f64) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| vec_close(x, y, tol))
}

fn from_dmatrix(m: &DMatrix<f64>) -> Mat<f64> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

fn unflatten<S: Clone>(flat: &[S], n: usize) -> Mat<S> {
    flat.chunks(n).map(<[S]>::to_vec).collect()
}

// ---------------------------------------------------------------------------
// The groups under test, behind one interface
// ---------------------------------------------------------------------------

/// A group in coordinates, as the checks see it. `exp` gives the
/// coordinates (in this kind) of `exp(sum v_i a_i)`, `log` the first-kind
/// coordinates of an element.
trait TestGroup {
    type S: Scalar;
    fn label(&self) -> &str;
    fn algebra(&self) -> &LieAlgebra;
    fn tol(&self) -> f64;
    fn compose(&self, x: &[Self::S], y: &[Self::S]) -> Result<Vec<Self::S>, GroupError>;
    fn inverse(&self, x: &[Self::S]) -> Result<Vec<Self::S>, GroupError>;
    fn exp(&self, v: &[Self::S]) -> Result<Vec<Self::S>, GroupError>;
    fn log(&self, x: &[Self::S]) -> Result<Vec<Self::S>, GroupError>;
    fn adjoint(&self, x: &[Self::S]) -> Result<Mat<Self::S>, GroupError>;
    fn right_trivialized(&self, x: &[Self::S]) -> Result<Mat<Self::S>, GroupError>;
    fn left_trivialized(&self, x: &[Self::S]) -> Result<Mat<Self::S>, GroupError>;
    fn dim(&self) -> usize {
        self.algebra().dim()
    }
}

/// An exact group evaluated exactly at rational points.
struct ExactLaw {
    label: String,
    group: ExactGroup,
    adjoint: Mat<Poly>,
    right: Mat<Poly>,
    left: Mat<Poly>,
}

impl ExactLaw {
    fn new(label: String, group: ExactGroup) -> ExactLaw {
        ExactLaw {
            label,
            adjoint: group.adjoint(),
            right: group.right_trivialized(),
            left: group.left_trivialized(),
            group,
        }
    }

    fn eval(&self, polys: &[Poly], x: &[Rational]) -> Vec<Rational> {
        let map: HashMap<Var, Rational> = self
            .group
            .x_vars()
            .iter()
            .copied()
            .zip(x.iter().cloned())
            .collect();
        polys
            .iter()
            .map(|p| {
                p.eval_exact(&map)
                    .as_constant()
                    .expect("a polynomial in x only")
            })
            .collect()
    }

    fn eval_mat(&self, m: &Mat<Poly>, x: &[Rational]) -> Mat<Rational> {
        m.iter().map(|row| self.eval(row, x)).collect()
    }
}

impl TestGroup for ExactLaw {
    type S = Rational;
    fn label(&self) -> &str {
        &self.label
    }
    fn algebra(&self) -> &LieAlgebra {
        self.group.algebra()
    }
    fn tol(&self) -> f64 {
        0.0
    }
    fn compose(&self, x: &[Rational], y: &[Rational]) -> Result<Vec<Rational>, GroupError> {
        self.group.compose_exact(x, y)
    }
    fn inverse(&self, x: &[Rational]) -> Result<Vec<Rational>, GroupError> {
        self.group.inverse_exact(x)
    }
    fn exp(&self, v: &[Rational]) -> Result<Vec<Rational>, GroupError> {
        Ok(self.eval(self.group.from_first_kind(), v))
    }
    fn log(&self, x: &[Rational]) -> Result<Vec<Rational>, GroupError> {
        Ok(self.eval(self.group.to_first_kind(), x))
    }
    fn adjoint(&self, x: &[Rational]) -> Result<Mat<Rational>, GroupError> {
        Ok(self.eval_mat(&self.adjoint, x))
    }
    fn right_trivialized(&self, x: &[Rational]) -> Result<Mat<Rational>, GroupError> {
        Ok(self.eval_mat(&self.right, x))
    }
    fn left_trivialized(&self, x: &[Rational]) -> Result<Mat<Rational>, GroupError> {
        Ok(self.eval_mat(&self.left, x))
    }
}

/// An exact group through its compiled `f64` laws.
struct CompiledLaw {
    label: String,
    algebra: LieAlgebra,
    product: CompiledPolys,
    inverse: CompiledPolys,
    exp: CompiledPolys,
    log: CompiledPolys,
    adjoint: CompiledPolys,
    right: CompiledPolys,
    left: CompiledPolys,
}

impl CompiledLaw {
    fn new(label: String, g: &ExactGroup) -> CompiledLaw {
        let flat = |m: Mat<Poly>| g.compile_in_x(&m.into_iter().flatten().collect::<Vec<_>>());
        CompiledLaw {
            label,
            algebra: g.algebra().clone(),
            product: g.compiled_product(),
            inverse: g.compile_in_x(g.inverse()),
            exp: g.compile_in_x(g.from_first_kind()),
            log: g.compile_in_x(g.to_first_kind()),
            adjoint: flat(g.adjoint()),
            right: flat(g.right_trivialized()),
            left: flat(g.left_trivialized()),
        }
    }
}

impl TestGroup for CompiledLaw {
    type S = f64;
    fn label(&self) -> &str {
        &self.label
    }
    fn algebra(&self) -> &LieAlgebra {
        &self.algebra
    }
    fn tol(&self) -> f64 {
        1e-10
    }
    fn compose(&self, x: &[f64], y: &[f64]) -> Result<Vec<f64>, GroupError> {
        let xy: Vec<f64> = x.iter().chain(y).copied().collect();
        Ok(self.product.eval(&xy))
    }
    fn inverse(&self, x: &[f64]) -> Result<Vec<f64>, GroupError> {
        Ok(self.inverse.eval(x))
    }
    fn exp(&self, v: &[f64]) -> Result<Vec<f64>, GroupError> {
        Ok(self.exp.eval(v))
    }
    fn log(&self, x: &[f64]) -> Result<Vec<f64>, GroupError> {
        Ok(self.log.eval(x))
    }
    fn adjoint(&self, x: &[f64]) -> Result<Mat<f64>, GroupError> {
        Ok(unflatten(&self.adjoint.eval(x), self.dim()))
    }
    fn right_trivialized(&self, x: &[f64]) -> Result<Mat<f64>, GroupError> {
        Ok(unflatten(&self.right.eval(x), self.dim()))
    }
    fn left_trivialized(&self, x: &[f64]) -> Result<Mat<f64>, GroupError> {
        Ok(unflatten(&self.left.eval(x), self.dim()))
    }
}

/// A numeric group through a matrix representation; `first` is the same
/// representation in coordinates of the first kind (for `log`).
struct NumericLaw {
    label: String,
    group: NumericGroup,
    first: NumericGroup,
}

impl NumericLaw {
    fn new(label: String, rep: MatrixRepresentation, coords: Coordinates) -> NumericLaw {
        NumericLaw {
            label,
            first: NumericGroup::new(rep.clone(), Coordinates::First),
            group: NumericGroup::new(rep, coords),
        }
    }
}

impl TestGroup for NumericLaw {
    type S = f64;
    fn label(&self) -> &str {
        &self.label
    }
    fn algebra(&self) -> &LieAlgebra {
        self.group.representation().algebra()
    }
    fn tol(&self) -> f64 {
        1e-9
    }
    fn compose(&self, x: &[f64], y: &[f64]) -> Result<Vec<f64>, GroupError> {
        self.group.compose(x, y)
    }
    fn inverse(&self, x: &[f64]) -> Result<Vec<f64>, GroupError> {
        self.group.inverse(x)
    }
    fn exp(&self, v: &[f64]) -> Result<Vec<f64>, GroupError> {
        let m = self.group.representation().element(v).exp();
        self.group.coordinates_of(&m)
    }
    fn log(&self, x: &[f64]) -> Result<Vec<f64>, GroupError> {
        self.first.coordinates_of(&self.group.matrix(x)?)
    }
    fn adjoint(&self, x: &[f64]) -> Result<Mat<f64>, GroupError> {
        Ok(from_dmatrix(&self.group.adjoint(x)?))
    }
    fn right_trivialized(&self, x: &[f64]) -> Result<Mat<f64>, GroupError> {
        Ok(from_dmatrix(&self.group.right_trivialized(x)?))
    }
    fn left_trivialized(&self, x: &[f64]) -> Result<Mat<f64>, GroupError> {
        Ok(from_dmatrix(&self.group.left_trivialized(x)?))
    }
}

// ---------------------------------------------------------------------------
// The generic checks, one per axiom
// ---------------------------------------------------------------------------

/// Turns a library error into a test failure naming the group.
fn ok<T>(g: &impl TestGroup, what: &str, r: Result<T, GroupError>) -> Result<T, TestCaseError> {
    r.map_err(|e| TestCaseError::fail(format!("{}: {what}: {e}", g.label())))
}

macro_rules! check_vec {
    ($g:expr, $what:expr, $a:expr, $b:expr) => {{
        let (a, b) = (&$a, &$b);
        prop_assert!(
            vec_close(a, b, $g.tol()),
            "{}: {}:\n  {:?}\n  {:?}",
            $g.label(),
            $what,
            a,
            b
        );
    }};
}

macro_rules! check_mat {
    ($g:expr, $what:expr, $a:expr, $b:expr) => {{
        let (a, b) = (&$a, &$b);
        prop_assert!(
            mat_close(a, b, $g.tol()),
            "{}: {}:\n  {:?}\n  {:?}",
            $g.label(),
            $what,
            a,
            b
        );
    }};
}

/// `x e = e x = x`, `e^-1 = e`, `exp 0 = e`, `log e = 0`, `Ad(e) = 1`,
/// `R(e) = L(e) = 1`.
fn check_identity<G: TestGroup>(g: &G, x: &[G::S]) -> Result<(), TestCaseError> {
    let n = g.dim();
    let e = vec![G::S::zero(); n];
    check_vec!(
        g,
        "x e = x",
        ok(g, "compose", g.compose(x, &e))?,
        x.to_vec()
    );
    check_vec!(
        g,
        "e x = x",
        ok(g, "compose", g.compose(&e, x))?,
        x.to_vec()
    );
    check_vec!(g, "e^-1 = e", ok(g, "inverse", g.inverse(&e))?, e);
    check_vec!(g, "exp 0 = e", ok(g, "exp", g.exp(&e))?, e);
    check_vec!(g, "log e = 0", ok(g, "log", g.log(&e))?, e);
    let id = mat_identity::<G::S>(n);
    check_mat!(g, "Ad(e) = 1", ok(g, "adjoint", g.adjoint(&e))?, id);
    check_mat!(g, "R(e) = 1", ok(g, "R", g.right_trivialized(&e))?, id);
    check_mat!(g, "L(e) = 1", ok(g, "L", g.left_trivialized(&e))?, id);
    Ok(())
}

/// `x x^-1 = x^-1 x = e`, `(x^-1)^-1 = x`.
fn check_inverse<G: TestGroup>(g: &G, x: &[G::S]) -> Result<(), TestCaseError> {
    let e = vec![G::S::zero(); g.dim()];
    let xi = ok(g, "inverse", g.inverse(x))?;
    check_vec!(g, "x x^-1 = e", ok(g, "compose", g.compose(x, &xi))?, e);
    check_vec!(g, "x^-1 x = e", ok(g, "compose", g.compose(&xi, x))?, e);
    check_vec!(
        g,
        "(x^-1)^-1 = x",
        ok(g, "inverse", g.inverse(&xi))?,
        x.to_vec()
    );
    Ok(())
}

/// `(x y) z = x (y z)`.
fn check_associativity<G: TestGroup>(
    g: &G,
    x: &[G::S],
    y: &[G::S],
    z: &[G::S],
) -> Result<(), TestCaseError> {
    let xy = ok(g, "compose", g.compose(x, y))?;
    let yz = ok(g, "compose", g.compose(y, z))?;
    let left = ok(g, "compose", g.compose(&xy, z))?;
    let right = ok(g, "compose", g.compose(x, &yz))?;
    check_vec!(g, "(x y) z = x (y z)", left, right);
    Ok(())
}

/// `Ad(x y) = Ad(x) Ad(y)`, `Ad(x^-1) Ad(x) = 1`, and `Ad(x)` is an
/// automorphism: `Ad(x) [u, v] = [Ad(x) u, Ad(x) v]`.
fn check_adjoint_homomorphism<G: TestGroup>(
    g: &G,
    x: &[G::S],
    y: &[G::S],
    u: &[G::S],
    v: &[G::S],
) -> Result<(), TestCaseError> {
    let alg = g.algebra();
    let xy = ok(g, "compose", g.compose(x, y))?;
    let ax = ok(g, "adjoint", g.adjoint(x))?;
    let ay = ok(g, "adjoint", g.adjoint(y))?;
    let axy = ok(g, "adjoint", g.adjoint(&xy))?;
    check_mat!(g, "Ad(x y) = Ad(x) Ad(y)", axy, mat_mul(&ax, &ay));
    let axi = ok(g, "adjoint", g.adjoint(&ok(g, "inverse", g.inverse(x))?))?;
    check_mat!(
        g,
        "Ad(x^-1) Ad(x) = 1",
        mat_mul(&axi, &ax),
        mat_identity::<G::S>(g.dim())
    );
    let lhs = mat_vec(&ax, &alg.bracket(u, v));
    let rhs = alg.bracket(&mat_vec(&ax, u), &mat_vec(&ax, v));
    check_vec!(g, "Ad(x) [u, v] = [Ad(x) u, Ad(x) v]", lhs, rhs);
    Ok(())
}

/// `Ad(exp X) = exp(ad X)`, `ad X` from the structure constants.
fn check_adjoint_is_exp_ad<G: TestGroup>(g: &G, v: &[G::S]) -> Result<(), TestCaseError> {
    let x = ok(g, "exp", g.exp(v))?;
    let ad = ok(g, "adjoint", g.adjoint(&x))?;
    check_mat!(
        g,
        "Ad(exp X) = exp(ad X)",
        ad,
        mat_exp(&g.algebra().ad_of(v))
    );
    Ok(())
}

/// `exp(s X) exp(t X) = exp((s + t) X)` and `exp(-X) = exp(X)^-1`.
fn check_one_parameter<G: TestGroup>(
    g: &G,
    v: &[G::S],
    s: &G::S,
    t: &G::S,
) -> Result<(), TestCaseError> {
    let es = ok(g, "exp", g.exp(&scale_vec(s, v)))?;
    let et = ok(g, "exp", g.exp(&scale_vec(t, v)))?;
    let est = ok(g, "exp", g.exp(&scale_vec(&add(s, t), v)))?;
    check_vec!(
        g,
        "exp(sX) exp(tX) = exp((s+t)X)",
        ok(g, "compose", g.compose(&es, &et))?,
        est
    );
    let minus: Vec<G::S> = v.iter().map(|c| scaled(&q(-1), c)).collect();
    let e1 = ok(g, "exp", g.exp(v))?;
    check_vec!(
        g,
        "exp(-X) = exp(X)^-1",
        ok(g, "exp", g.exp(&minus))?,
        ok(g, "inverse", g.inverse(&e1))?
    );
    Ok(())
}

/// `exp(log x) = x` and `log(exp v) = v`: the two conversions between the
/// kinds are inverse to each other.
fn check_kinds_round_trip<G: TestGroup>(
    g: &G,
    x: &[G::S],
    v: &[G::S],
) -> Result<(), TestCaseError> {
    let lx = ok(g, "log", g.log(x))?;
    check_vec!(g, "exp(log x) = x", ok(g, "exp", g.exp(&lx))?, x.to_vec());
    let ev = ok(g, "exp", g.exp(v))?;
    check_vec!(g, "log(exp v) = v", ok(g, "log", g.log(&ev))?, v.to_vec());
    Ok(())
}

/// `R(x) = Ad(x) L(x)` (`g' g^-1 = Ad(g) (g^-1 g')`).
fn check_right_is_ad_left<G: TestGroup>(g: &G, x: &[G::S]) -> Result<(), TestCaseError> {
    let r = ok(g, "R", g.right_trivialized(x))?;
    let l = ok(g, "L", g.left_trivialized(x))?;
    let a = ok(g, "adjoint", g.adjoint(x))?;
    check_mat!(g, "R(x) = Ad(x) L(x)", r, mat_mul(&a, &l));
    Ok(())
}

/// The trivialised derivatives against central differences of the law on
/// the curve `x(t) = x0 + t v`: `log(x(h) x(-h)^-1) / 2h -> R(x0) v` and
/// `log(x(-h)^-1 x(h)) / 2h -> L(x0) v`, both with error `O(h^2)`.
fn check_trivialized_by_differences<G: TestGroup<S = f64>>(
    g: &G,
    x0: &[f64],
    v: &[f64],
) -> Result<(), TestCaseError> {
    let h = 1e-4;
    let plus: Vec<f64> = x0.iter().zip(v).map(|(a, b)| a + h * b).collect();
    let minus: Vec<f64> = x0.iter().zip(v).map(|(a, b)| a - h * b).collect();
    let right = ok(
        g,
        "compose",
        g.compose(&plus, &ok(g, "inverse", g.inverse(&minus))?),
    )?;
    let left = ok(
        g,
        "compose",
        g.compose(&ok(g, "inverse", g.inverse(&minus))?, &plus),
    )?;
    let fd = |w: Vec<f64>| -> Vec<f64> { w.iter().map(|c| c / (2.0 * h)).collect() };
    let fd_r = fd(ok(g, "log", g.log(&right))?);
    let fd_l = fd(ok(g, "log", g.log(&left))?);
    let r = mat_vec(&ok(g, "R", g.right_trivialized(x0))?, v);
    let l = mat_vec(&ok(g, "L", g.left_trivialized(x0))?, v);
    let tol = 1e-6;
    prop_assert!(
        vec_close(&fd_r, &r, tol),
        "{}: R(x0) v vs differences:\n  {r:?}\n  {fd_r:?}",
        g.label()
    );
    prop_assert!(
        vec_close(&fd_l, &l, tol),
        "{}: L(x0) v vs differences:\n  {l:?}\n  {fd_l:?}",
        g.label()
    );
    Ok(())
}

/// Two implementations of the same group agree.
fn check_same_law<A: TestGroup<S = f64>, B: TestGroup<S = f64>>(
    a: &A,
    b: &B,
    x: &[f64],
    y: &[f64],
) -> Result<(), TestCaseError> {
    let tol = a.tol().max(b.tol());
    let label = format!("{} vs {}", a.label(), b.label());
    let pairs: [(&str, Vec<f64>, Vec<f64>); 4] = [
        (
            "x y",
            ok(a, "compose", a.compose(x, y))?,
            ok(b, "compose", b.compose(x, y))?,
        ),
        (
            "x^-1",
            ok(a, "inverse", a.inverse(x))?,
            ok(b, "inverse", b.inverse(x))?,
        ),
        ("exp", ok(a, "exp", a.exp(x))?, ok(b, "exp", b.exp(x))?),
        ("log", ok(a, "log", a.log(x))?, ok(b, "log", b.log(x))?),
    ];
    for (what, u, w) in pairs {
        prop_assert!(vec_close(&u, &w, tol), "{label}: {what}:\n  {u:?}\n  {w:?}");
    }
    let mats: [(&str, Mat<f64>, Mat<f64>); 3] = [
        ("Ad", ok(a, "Ad", a.adjoint(x))?, ok(b, "Ad", b.adjoint(x))?),
        (
            "R",
            ok(a, "R", a.right_trivialized(x))?,
            ok(b, "R", b.right_trivialized(x))?,
        ),
        (
            "L",
            ok(a, "L", a.left_trivialized(x))?,
            ok(b, "L", b.left_trivialized(x))?,
        ),
    ];
    for (what, u, w) in mats {
        prop_assert!(mat_close(&u, &w, tol), "{label}: {what}:\n  {u:?}\n  {w:?}");
    }
    Ok(())
}

/// The exact law against the matrices of a representation in the same
/// coordinates: `M(x) M(y) = M(x y)`, `M(x^-1) = M(x)^-1`,
/// `M(exp v) = e^(sum v_i A_i)`, and `Ad(x) A_j = M(x) A_j M(x)^-1`.
fn check_matrix_law(
    law: &CompiledLaw,
    matrices: &NumericGroup,
    x: &[f64],
    y: &[f64],
) -> Result<(), TestCaseError> {
    let m = |p: &[f64]| ok(law, "matrix", matrices.matrix(p));
    let close = |a: &DMatrix<f64>, b: &DMatrix<f64>| {
        (a - b).amax() <= 1e-9 * (1.0 + a.amax().max(b.amax()))
    };
    let (mx, my) = (m(x)?, m(y)?);
    let xy = ok(law, "compose", law.compose(x, y))?;
    let mxy = m(&xy)?;
    prop_assert!(
        close(&(&mx * &my), &mxy),
        "{}: M(x) M(y) = M(x y):\n{}\n{}",
        law.label(),
        &mx * &my,
        mxy
    );
    let mxi = m(&ok(law, "inverse", law.inverse(x))?)?;
    prop_assert!(
        close(&(&mx * &mxi), &DMatrix::identity(mx.nrows(), mx.nrows())),
        "{}: M(x^-1) M(x) = 1",
        law.label()
    );
    let rep = matrices.representation();
    let mexp = m(&ok(law, "exp", law.exp(y))?)?;
    prop_assert!(
        close(&mexp, &rep.element(y).exp()),
        "{}: M(exp v) = e^(v.A)",
        law.label()
    );
    let ad = ok(law, "adjoint", law.adjoint(x))?;
    let mx_inv = mx
        .clone()
        .try_inverse()
        .expect("group matrices are invertible");
    for (j, a) in rep.generators().iter().enumerate() {
        let column: Vec<f64> = ad.iter().map(|row| row[j]).collect();
        let conj = &mx * a * &mx_inv;
        prop_assert!(
            close(&rep.element(&column), &conj),
            "{}: Ad(x) a_{} vs M(x) A M(x)^-1",
            law.label(),
            j + 1
        );
    }
    Ok(())
}

// ---------------------------------------------------------------------------
// Exact symbolic checks (polynomial identities), once per exact group
// ---------------------------------------------------------------------------

fn var_map(from: &[Var], to: &[Poly]) -> HashMap<Var, Poly> {
    from.iter().copied().zip(to.iter().cloned()).collect()
}

fn subst(polys: &[Poly], map: &HashMap<Var, Poly>) -> Vec<Poly> {
    polys.iter().map(|p| p.substitute(map)).collect()
}

fn vars(v: &[Var]) -> Vec<Poly> {
    v.iter().map(|&w| Poly::var(w)).collect()
}

/// The product as a function of two fresh argument vectors `u`, `w`:
/// returns `(u, w, product(u, w))`.
fn law_in_fresh_vars(g: &ExactGroup, tag: &str) -> (Vec<Var>, Vec<Var>, Vec<Poly>) {
    let n = g.dim();
    let u = Var::indexed(&format!("__{tag}u"), n);
    let w = Var::indexed(&format!("__{tag}w"), n);
    let rename: HashMap<Var, Var> = g
        .x_vars()
        .iter()
        .copied()
        .zip(u.iter().copied())
        .chain(g.y_vars().iter().copied().zip(w.iter().copied()))
        .collect();
    let law = g.product().iter().map(|p| p.rename(&rename)).collect();
    (u, w, law)
}

/// Identity, inverse and associativity as polynomial identities.
fn check_group_laws_symbolic(label: &str, g: &ExactGroup) {
    let (x, y) = (vars(g.x_vars()), vars(g.y_vars()));
    let zero = vec![Poly::zero(); g.dim()];
    let (u, w, law) = law_in_fresh_vars(g, "a");
    let at = |a: &[Poly], b: &[Poly]| {
        let mut m = var_map(&u, a);
        m.extend(var_map(&w, b));
        subst(&law, &m)
    };
    assert_eq!(at(&x, &zero), x, "{label}: x * 0 = x");
    assert_eq!(at(&zero, &y), y, "{label}: 0 * y = y");
    assert_eq!(at(&x, g.inverse()), zero, "{label}: x * x^-1 = 0");
    assert_eq!(at(g.inverse(), &x), zero, "{label}: x^-1 * x = 0");
    let z: Vec<Poly> = vars(&Var::indexed("__az", g.dim()));
    let xy = at(&x, &y);
    let yz = at(&y, &z);
    assert_eq!(at(&xy, &z), at(&x, &yz), "{label}: (x y) z = x (y z)");
}

/// `to_first_kind(from_first_kind(x)) = x` and the reverse, exactly.
fn check_kinds_round_trip_symbolic(label: &str, g: &ExactGroup) {
    let x = vars(g.x_vars());
    let back = subst(g.to_first_kind(), &var_map(g.x_vars(), g.from_first_kind()));
    assert_eq!(back, x, "{label}: to_first(from_first(x)) = x");
    let forth = subst(g.from_first_kind(), &var_map(g.x_vars(), g.to_first_kind()));
    assert_eq!(forth, x, "{label}: from_first(to_first(x)) = x");
}

/// `Ad(from_first_kind(X)) = exp(ad X)` and `Ad(x y) = Ad(x) Ad(y)` as
/// polynomial matrices.
fn check_adjoint_symbolic(label: &str, g: &ExactGroup) {
    let x = vars(g.x_vars());
    let ad = g.adjoint();
    let ad_exp: Mat<Poly> = ad
        .iter()
        .map(|row| subst(row, &var_map(g.x_vars(), g.from_first_kind())))
        .collect();
    assert_eq!(
        ad_exp,
        mat_exp(&g.algebra().ad_of(&x)),
        "{label}: Ad(exp X) = exp(ad X)"
    );
    let ad_y: Mat<Poly> = ad
        .iter()
        .map(|row| subst(row, &var_map(g.x_vars(), &vars(g.y_vars()))))
        .collect();
    let ad_xy: Mat<Poly> = ad
        .iter()
        .map(|row| subst(row, &var_map(g.x_vars(), g.product())))
        .collect();
    assert_eq!(ad_xy, mat_mul(&ad, &ad_y), "{label}: Ad(x y) = Ad(x) Ad(y)");
}

/// The trivialised derivatives from the law itself: with `q(y) = y x^-1`
/// (resp. `x^-1 y`) in first-kind coordinates, `R(x)_ij = d q_i / d y_j`
/// (resp. `L(x)_ij`) at `y = x`.
fn check_trivialized_symbolic(label: &str, g: &ExactGroup) {
    let n = g.dim();
    let (xv, yv) = (g.x_vars(), g.y_vars());
    let y = vars(yv);
    let (u, w, law) = law_in_fresh_vars(g, "t");
    let diagonal = var_map(yv, &vars(xv));
    let derive = |a: &[Poly], b: &[Poly]| -> Mat<Poly> {
        let mut m = var_map(&u, a);
        m.extend(var_map(&w, b));
        let quotient = subst(&law, &m);
        let first = subst(g.to_first_kind(), &var_map(xv, &quotient));
        (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| first[i].derivative(yv[j]).substitute(&diagonal))
                    .collect()
            })
            .collect()
    };
    assert_eq!(
        derive(&y, g.inverse()),
        g.right_trivialized(),
        "{label}: R(x) = d/dy log(y x^-1) at y = x"
    );
    assert_eq!(
        derive(g.inverse(), &y),
        g.left_trivialized(),
        "{label}: L(x) = d/dy log(x^-1 y) at y = x"
    );
}

// ---------------------------------------------------------------------------
// The catalogue of groups under test
// ---------------------------------------------------------------------------

/// `h(3)` in the basis `b1 = a1, b2 = a2, b3 = a1 + a3`: nilpotent, but no
/// basis element is central, so the basis has no adapted order.
fn heisenberg_non_adapted() -> LieAlgebra {
    LieAlgebra::builder("heisenberg-non-adapted", &["b1", "b2", "b3"])
        .bracket("b1", "b2", "b3 - b1")
        .bracket("b2", "b3", "b1 - b3")
        .build()
        .expect("a valid algebra")
}

fn unit(m: usize, i: usize, j: usize) -> Vec<Vec<Rational>> {
    let mut a = vec![vec![q(0); m]; m];
    a[i][j] = q(1);
    a
}

fn sum_q(a: &[Vec<Rational>], b: &[Vec<Rational>]) -> Vec<Vec<Rational>> {
    a.iter()
        .zip(b)
        .map(|(r, s)| r.iter().zip(s).map(|(x, y)| x + y).collect())
        .collect()
}

/// A representation of [`heisenberg_non_adapted`]: `b1 = E12`, `b2 = E23`,
/// `b3 = E12 + E13`.
fn heisenberg_non_adapted_rep() -> MatrixRepresentation {
    let gens = vec![
        unit(3, 0, 1),
        unit(3, 1, 2),
        sum_q(&unit(3, 0, 1), &unit(3, 0, 2)),
    ];
    MatrixRepresentation::exact(&heisenberg_non_adapted(), &gens).expect("the brackets hold")
}

fn describe(g: &LieAlgebra, c: &Coordinates) -> String {
    match c {
        Coordinates::First => format!("{} (first kind)", g.name()),
        Coordinates::Second { order } => {
            let names: Vec<&str> = order.iter().map(|&i| g.basis()[i].as_str()).collect();
            format!("{} (second kind, [{}])", g.name(), names.join(","))
        }
    }
}

struct ExactCase {
    exact: ExactLaw,
    compiled: CompiledLaw,
    /// The same group as matrices, where a representation is known.
    matrices: Option<NumericGroup>,
}

fn exact_cases() -> Vec<ExactCase> {
    let reversed = |n: usize| (0..n).rev().collect::<Vec<_>>();
    let specs: Vec<(LieAlgebra, Vec<Vec<usize>>)> = vec![
        (
            catalogue::heisenberg(),
            vec![vec![0, 1, 2], reversed(3), vec![1, 0, 2]],
        ),
        (
            catalogue::rigid_body(),
            vec![vec![0, 1, 2, 3], reversed(4), vec![2, 0, 1, 3]],
        ),
        (
            catalogue::kinematic_car(),
            vec![vec![0, 1, 2, 3], reversed(4), vec![1, 3, 0, 2]],
        ),
        (catalogue::chained(3).unwrap(), vec![vec![0, 1, 2]]),
        (catalogue::chained(4).unwrap(), vec![vec![0, 1, 2, 3]]),
        (
            catalogue::chained(5).unwrap(),
            vec![(0..5).collect(), reversed(5)],
        ),
        (
            catalogue::chained(6).unwrap(),
            vec![(0..6).collect(), vec![5, 0, 4, 1, 3, 2]],
        ),
        (
            catalogue::by_name("free-nilpotent:2,3").unwrap(),
            vec![(0..5).collect(), reversed(5)],
        ),
        (
            catalogue::by_name("free-nilpotent:3,2").unwrap(),
            vec![(0..6).collect(), reversed(6)],
        ),
        (
            catalogue::by_name("free-nilpotent:2,4").unwrap(),
            vec![(0..8).collect(), reversed(8)],
        ),
        (
            catalogue::by_name("free-nilpotent:2,5").unwrap(),
            vec![(0..14).collect()],
        ),
        (heisenberg_non_adapted(), vec![vec![1, 2, 0], vec![2, 0, 1]]),
    ];
    let mut out = Vec::new();
    for (g, orders) in specs {
        let mut coords = vec![Coordinates::First];
        for o in orders {
            coords.push(Coordinates::second_with_order(&g, &o).expect("a permutation"));
        }
        for c in coords {
            let label = describe(&g, &c);
            let group = ExactGroup::new(&g, c.clone()).unwrap_or_else(|e| panic!("{label}: {e}"));
            let rep = if g.name() == "heisenberg-non-adapted" {
                Some(heisenberg_non_adapted_rep())
            } else {
                MatrixRepresentation::builtin(g.name()).ok()
            };
            out.push(ExactCase {
                compiled: CompiledLaw::new(format!("{label}, compiled"), &group),
                matrices: rep.map(|r| NumericGroup::new(r, c.clone())),
                exact: ExactLaw::new(label, group),
            });
        }
    }
    out
}

static EXACT: LazyLock<Vec<ExactCase>> = LazyLock::new(exact_cases);

struct NumericCase {
    law: NumericLaw,
    /// The exact law of the same group, for the nilpotent algebras.
    exact: Option<CompiledLaw>,
}

fn numeric_cases() -> Vec<NumericCase> {
    let names = [
        "se2",
        "so3",
        "sl2",
        "aff1",
        "heisenberg",
        "rigid-body",
        "kinematic-car",
        "chained:5",
    ];
    let mut out = Vec::new();
    for name in names {
        let rep = MatrixRepresentation::builtin(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        let g = rep.algebra().clone();
        let n = g.dim();
        let reversed: Vec<usize> = (0..n).rev().collect();
        for c in [
            Coordinates::First,
            Coordinates::second(n),
            Coordinates::second_with_order(&g, &reversed).unwrap(),
        ] {
            let label = format!("{} numeric", describe(&g, &c));
            let exact = ExactGroup::new(&g, c.clone())
                .ok()
                .map(|e| CompiledLaw::new(format!("{label}, exact"), &e));
            out.push(NumericCase {
                law: NumericLaw::new(label, rep.clone(), c),
                exact,
            });
        }
    }
    out
}

static NUMERIC: LazyLock<Vec<NumericCase>> = LazyLock::new(numeric_cases);

fn cut<T: Clone>(v: &[T], n: usize) -> Vec<T> {
    v[..n].to_vec()
}

fn to_f64(v: &[Rational]) -> Vec<f64> {
    v.iter().map(Rational::to_f64).collect()
}

/// Scales a point of `[-1, 1]^n` for the numeric groups.
fn small(v: &[f64], n: usize, r: f64) -> Vec<f64> {
    v[..n].iter().map(|c| c * r).collect()
}

/// Numeric groups are tested on `[-0.5, 0.5]^n` (the product of three stays
/// well inside the domain of the logarithm).
const NUMERIC_RADIUS: f64 = 0.5;

#[test]
fn the_catalogue_of_groups_is_complete() {
    // Guard against a silently shrinking suite.
    assert_eq!(EXACT.len(), 36);
    assert_eq!(EXACT.iter().filter(|c| c.matrices.is_some()).count(), 25);
    assert_eq!(NUMERIC.len(), 24);
    assert_eq!(NUMERIC.iter().filter(|c| c.exact.is_some()).count(), 12);
}

// ---------------------------------------------------------------------------
// Exact groups: polynomial identities
// ---------------------------------------------------------------------------

#[test]
fn exact_group_laws_are_polynomial_identities() {
    for c in EXACT.iter() {
        check_group_laws_symbolic(c.exact.label(), &c.exact.group);
    }
}

#[test]
fn exact_kinds_round_trip_symbolically() {
    for c in EXACT.iter() {
        check_kinds_round_trip_symbolic(c.exact.label(), &c.exact.group);
    }
}

#[test]
fn exact_adjoint_is_exp_ad_and_a_homomorphism_symbolically() {
    for c in EXACT.iter() {
        check_adjoint_symbolic(c.exact.label(), &c.exact.group);
    }
}

#[test]
fn exact_trivialized_derivatives_are_derivatives_of_the_law() {
    for c in EXACT.iter() {
        check_trivialized_symbolic(c.exact.label(), &c.exact.group);
    }
}

// ---------------------------------------------------------------------------
// Property tests: every axiom on every group
// ---------------------------------------------------------------------------

proptest! {
    #![proptest_config(config())]

    #[test]
    fn identity(x in rational_point(), r in real_point(1.0)) {
        for c in EXACT.iter() {
            let n = c.exact.dim();
            check_identity(&c.exact, &cut(&x, n))?;
            check_identity(&c.compiled, &to_f64(&cut(&x, n)))?;
        }
        for c in NUMERIC.iter() {
            check_identity(&c.law, &small(&r, c.law.dim(), NUMERIC_RADIUS))?;
        }
    }

    #[test]
    fn inverse(x in rational_point(), r in real_point(1.0)) {
        for c in EXACT.iter() {
            let n = c.exact.dim();
            check_inverse(&c.exact, &cut(&x, n))?;
            check_inverse(&c.compiled, &to_f64(&cut(&x, n)))?;
        }
        for c in NUMERIC.iter() {
            check_inverse(&c.law, &small(&r, c.law.dim(), NUMERIC_RADIUS))?;
        }
    }

    #[test]
    fn associativity(
        x in rational_point(), y in rational_point(), z in rational_point(),
        a in real_point(1.0), b in real_point(1.0), d in real_point(1.0),
    ) {
        for c in EXACT.iter() {
            let n = c.exact.dim();
            let (x, y, z) = (cut(&x, n), cut(&y, n), cut(&z, n));
            check_associativity(&c.exact, &x, &y, &z)?;
            check_associativity(&c.compiled, &to_f64(&x), &to_f64(&y), &to_f64(&z))?;
        }
        for c in NUMERIC.iter() {
            let n = c.law.dim();
            let r = NUMERIC_RADIUS;
            check_associativity(&c.law, &small(&a, n, r), &small(&b, n, r), &small(&d, n, r))?;
        }
    }

    #[test]
    fn adjoint_is_a_homomorphism(
        x in rational_point(), y in rational_point(), u in rational_point(), v in rational_point(),
        a in real_point(1.0), b in real_point(1.0),
    ) {
        for c in EXACT.iter() {
            let n = c.exact.dim();
            let (x, y, u, v) = (cut(&x, n), cut(&y, n), cut(&u, n), cut(&v, n));
            check_adjoint_homomorphism(&c.exact, &x, &y, &u, &v)?;
            check_adjoint_homomorphism(&c.compiled, &to_f64(&x), &to_f64(&y), &to_f64(&u), &to_f64(&v))?;
        }
        for c in NUMERIC.iter() {
            let n = c.law.dim();
            let r = NUMERIC_RADIUS;
            let (x, y) = (small(&a, n, r), small(&b, n, r));
            check_adjoint_homomorphism(&c.law, &x, &y, &small(&b, n, 1.0), &small(&a, n, 1.0))?;
        }
    }

    #[test]
    fn adjoint_of_exp_is_exp_of_ad(v in rational_point(), a in real_point(1.0)) {
        for c in EXACT.iter() {
            let n = c.exact.dim();
            check_adjoint_is_exp_ad(&c.exact, &cut(&v, n))?;
            check_adjoint_is_exp_ad(&c.compiled, &to_f64(&cut(&v, n)))?;
        }
        for c in NUMERIC.iter() {
            check_adjoint_is_exp_ad(&c.law, &small(&a, c.law.dim(), NUMERIC_RADIUS))?;
        }
    }

    #[test]
    fn one_parameter_subgroups(
        v in rational_point(), s in rational(), t in rational(),
        a in real_point(1.0), sf in -1.0..=1.0f64, tf in -1.0..=1.0f64,
    ) {
        for c in EXACT.iter() {
            let n = c.exact.dim();
            let v = cut(&v, n);
            check_one_parameter(&c.exact, &v, &s, &t)?;
            check_one_parameter(&c.compiled, &to_f64(&v), &s.to_f64(), &t.to_f64())?;
        }
        for c in NUMERIC.iter() {
            check_one_parameter(&c.law, &small(&a, c.law.dim(), NUMERIC_RADIUS), &sf, &tf)?;
        }
    }

    #[test]
    fn first_and_second_kind_round_trip(
        x in rational_point(), v in rational_point(), a in real_point(1.0), b in real_point(1.0),
    ) {
        for c in EXACT.iter() {
            let n = c.exact.dim();
            check_kinds_round_trip(&c.exact, &cut(&x, n), &cut(&v, n))?;
            check_kinds_round_trip(&c.compiled, &to_f64(&cut(&x, n)), &to_f64(&cut(&v, n)))?;
        }
        for c in NUMERIC.iter() {
            let n = c.law.dim();
            check_kinds_round_trip(&c.law, &small(&a, n, NUMERIC_RADIUS), &small(&b, n, NUMERIC_RADIUS))?;
        }
    }

    #[test]
    fn trivialized_derivatives(x in rational_point(), a in real_point(1.0), b in real_point(1.0)) {
        for c in EXACT.iter() {
            let n = c.exact.dim();
            check_right_is_ad_left(&c.exact, &cut(&x, n))?;
            check_right_is_ad_left(&c.compiled, &small(&a, n, 1.0))?;
            check_trivialized_by_differences(&c.compiled, &small(&a, n, 1.0), &small(&b, n, 1.0))?;
        }
        for c in NUMERIC.iter() {
            let n = c.law.dim();
            check_right_is_ad_left(&c.law, &small(&a, n, NUMERIC_RADIUS))?;
            check_trivialized_by_differences(&c.law, &small(&a, n, NUMERIC_RADIUS), &small(&b, n, 1.0))?;
        }
    }

    #[test]
    fn exact_laws_match_the_matrix_representation(x in real_point(2.0), y in real_point(2.0)) {
        for c in EXACT.iter() {
            if let Some(m) = &c.matrices {
                let n = c.exact.dim();
                check_matrix_law(&c.compiled, m, &cut(&x, n), &cut(&y, n))?;
            }
        }
    }

    #[test]
    fn numeric_laws_match_the_exact_laws(a in real_point(1.0), b in real_point(1.0)) {
        for c in NUMERIC.iter() {
            if let Some(e) = &c.exact {
                let n = c.law.dim();
                check_same_law(&c.law, e, &small(&a, n, NUMERIC_RADIUS), &small(&b, n, NUMERIC_RADIUS))?;
            }
        }
    }

    #[test]
    fn compiled_laws_agree_with_exact_evaluation(x in rational_point(), y in rational_point()) {
        for c in EXACT.iter() {
            let n = c.exact.dim();
            let (x, y) = (cut(&x, n), cut(&y, n));
            let exact = to_f64(&c.exact.compose(&x, &y).unwrap());
            let compiled = c.compiled.compose(&to_f64(&x), &to_f64(&y)).unwrap();
            prop_assert!(vec_close(&exact, &compiled, 1e-12), "{}: {exact:?} vs {compiled:?}", c.exact.label());
        }
    }
}

// ---------------------------------------------------------------------------
// Typed groups through the LieGroup trait
// ---------------------------------------------------------------------------

fn sv<const N: usize>(v: &[f64], r: f64) -> SVector<f64, N> {
    SVector::<f64, N>::from_iterator(v[..N].iter().map(|c| c * r))
}

fn typed_close<const R: usize, const C: usize>(
    a: &SMatrix<f64, R, C>,
    b: &SMatrix<f64, R, C>,
    tol: f64,
) -> bool {
    relative_eq!(*a, *b, epsilon = tol, max_relative = tol)
}

/// The axioms through [`LieGroup`]: identity, associativity, inverse,
/// `exp(log x) = x`, `log(exp v) = v`, `Ad` a homomorphism and
/// `Ad(exp v) = exp(ad v)`.
fn check_lie_group<const N: usize, G: LieGroup<N>>(
    label: &str,
    g: &G,
    algebra: &LieAlgebra,
    [x, y, z]: [SVector<f64, N>; 3],
    tol: f64,
) -> Result<(), TestCaseError> {
    let r = |what: &str, e: GroupError| TestCaseError::fail(format!("{label}: {what}: {e}"));
    let compose =
        |a: &SVector<f64, N>, b: &SVector<f64, N>| g.compose(a, b).map_err(|e| r("compose", e));
    let e = g.identity();
    prop_assert_eq!(e, SVector::<f64, N>::zeros(), "{}: identity", label);
    prop_assert!(
        typed_close(&compose(&x, &e)?, &x, tol),
        "{}: x e = x",
        label
    );
    prop_assert!(
        typed_close(&compose(&e, &x)?, &x, tol),
        "{}: e x = x",
        label
    );
    let left = compose(&compose(&x, &y)?, &z)?;
    let right = compose(&x, &compose(&y, &z)?)?;
    prop_assert!(
        typed_close(&left, &right, tol),
        "{}: (x y) z = x (y z): {} vs {}",
        label,
        left,
        right
    );
    let xi = g.inverse(&x).map_err(|e| r("inverse", e))?;
    prop_assert!(
        typed_close(&compose(&x, &xi)?, &e, tol),
        "{}: x x^-1 = e",
        label
    );
    prop_assert!(
        typed_close(&compose(&xi, &x)?, &e, tol),
        "{}: x^-1 x = e",
        label
    );
    let lx = g.log(&x).map_err(|e| r("log", e))?;
    prop_assert!(
        typed_close(&g.exp(&lx).map_err(|e| r("exp", e))?, &x, tol),
        "{}: exp(log x) = x",
        label
    );
    let ey = g.exp(&y).map_err(|e| r("exp", e))?;
    prop_assert!(
        typed_close(&g.log(&ey).map_err(|e| r("log", e))?, &y, tol),
        "{}: log(exp y) = y",
        label
    );
    let ad = |a: &SVector<f64, N>| g.adjoint(a).map_err(|e| r("adjoint", e));
    let xy = compose(&x, &y)?;
    prop_assert!(
        typed_close(&ad(&xy)?, &(ad(&x)? * ad(&y)?), tol),
        "{}: Ad(x y) = Ad(x) Ad(y)",
        label
    );
    let exp_ad = mat_exp(&algebra.ad_of(y.as_slice()));
    let exp_ad = SMatrix::<f64, N, N>::from_fn(|i, j| exp_ad[i][j]);
    prop_assert!(
        typed_close(&ad(&ey)?, &exp_ad, tol),
        "{}: Ad(exp y) = exp(ad y)",
        label
    );
    Ok(())
}

/// The exact typed group and the matrix group of the same algebra and kind
/// agree.
fn check_typed_agree<const N: usize, A: LieGroup<N>, B: LieGroup<N>>(
    label: &str,
    a: &A,
    b: &B,
    x: SVector<f64, N>,
    y: SVector<f64, N>,
) -> Result<(), TestCaseError> {
    let tol = 1e-9;
    let fail = |e: GroupError| TestCaseError::fail(format!("{label}: {e}"));
    let pairs = [
        (
            "compose",
            a.compose(&x, &y).map_err(fail)?,
            b.compose(&x, &y).map_err(fail)?,
        ),
        (
            "inverse",
            a.inverse(&x).map_err(fail)?,
            b.inverse(&x).map_err(fail)?,
        ),
        ("exp", a.exp(&x).map_err(fail)?, b.exp(&x).map_err(fail)?),
        ("log", a.log(&x).map_err(fail)?, b.log(&x).map_err(fail)?),
    ];
    for (what, u, w) in pairs {
        prop_assert!(
            typed_close(&u, &w, tol),
            "{}: {}: {} vs {}",
            label,
            what,
            u,
            w
        );
    }
    let (u, w) = (a.adjoint(&x).map_err(fail)?, b.adjoint(&x).map_err(fail)?);
    prop_assert!(
        typed_close(&u, &w, tol),
        "{}: adjoint: {} vs {}",
        label,
        u,
        w
    );
    Ok(())
}

macro_rules! typed_group {
    ($name:ident, $ty:ty) => {
        static $name: LazyLock<$ty> = LazyLock::new(|| <$ty>::new().expect(stringify!($ty)));
    };
}

typed_group!(RB_SECOND, Group<RigidBodyAlgebra, SecondKind>);
typed_group!(RB_FIRST, Group<RigidBodyAlgebra, FirstKind>);
typed_group!(CAR_FIRST, Group<KinematicCarAlgebra, FirstKind>);
typed_group!(CAR_SECOND, Group<KinematicCarAlgebra, SecondKind>);
typed_group!(H_FIRST, Group<HeisenbergAlgebra, FirstKind>);
typed_group!(CHAINED5_SECOND, Group<ChainedAlgebra<5>, SecondKind>);
typed_group!(SO3_FIRST, MatrixGroup<So3Algebra, FirstKind>);
typed_group!(SO3_SECOND, MatrixGroup<So3Algebra, SecondKind>);
typed_group!(SE2_FIRST, MatrixGroup<Se2Algebra, FirstKind>);
typed_group!(SE2_SECOND, MatrixGroup<Se2Algebra, SecondKind>);
typed_group!(SL2_SECOND, MatrixGroup<Sl2Algebra, SecondKind>);
typed_group!(AFF1_FIRST, MatrixGroup<Aff1Algebra, FirstKind>);
typed_group!(M_RB_SECOND, MatrixGroup<RigidBodyAlgebra, SecondKind>);
typed_group!(M_RB_FIRST, MatrixGroup<RigidBodyAlgebra, FirstKind>);
typed_group!(M_CAR_SECOND, MatrixGroup<KinematicCarAlgebra, SecondKind>);

proptest! {
    #![proptest_config(config())]

    #[test]
    fn typed_groups_satisfy_the_axioms(a in real_point(1.0), b in real_point(1.0), c in real_point(1.0)) {
        // Exact groups on [-2, 2]^N.
        let p4 = |r: f64| [sv::<4>(&a, r), sv::<4>(&b, r), sv::<4>(&c, r)];
        let rb = RigidBodyAlgebra::algebra();
        let car = KinematicCarAlgebra::algebra();
        check_lie_group("Group<RigidBody, SecondKind>", &*RB_SECOND, rb, p4(2.0), 1e-10)?;
        check_lie_group("Group<RigidBody, FirstKind>", &*RB_FIRST, rb, p4(2.0), 1e-10)?;
        check_lie_group("Group<KinematicCar, FirstKind>", &*CAR_FIRST, car, p4(2.0), 1e-10)?;
        check_lie_group("Group<KinematicCar, SecondKind>", &*CAR_SECOND, car, p4(2.0), 1e-10)?;
        check_lie_group(
            "Group<Heisenberg, FirstKind>", &*H_FIRST, HeisenbergAlgebra::algebra(),
            [sv::<3>(&a, 2.0), sv::<3>(&b, 2.0), sv::<3>(&c, 2.0)], 1e-10,
        )?;
        check_lie_group(
            "Group<Chained<5>, SecondKind>", &*CHAINED5_SECOND, ChainedAlgebra::<5>::algebra(),
            [sv::<5>(&a, 2.0), sv::<5>(&b, 2.0), sv::<5>(&c, 2.0)], 1e-10,
        )?;
        // Matrix groups near the identity.
        let r = NUMERIC_RADIUS;
        let p3 = [sv::<3>(&a, r), sv::<3>(&b, r), sv::<3>(&c, r)];
        check_lie_group("MatrixGroup<So3, FirstKind>", &*SO3_FIRST, So3Algebra::algebra(), p3, 1e-9)?;
        check_lie_group("MatrixGroup<So3, SecondKind>", &*SO3_SECOND, So3Algebra::algebra(), p3, 1e-9)?;
        check_lie_group("MatrixGroup<Se2, FirstKind>", &*SE2_FIRST, Se2Algebra::algebra(), p3, 1e-9)?;
        check_lie_group("MatrixGroup<Se2, SecondKind>", &*SE2_SECOND, Se2Algebra::algebra(), p3, 1e-9)?;
        check_lie_group("MatrixGroup<Sl2, SecondKind>", &*SL2_SECOND, Sl2Algebra::algebra(), p3, 1e-9)?;
        check_lie_group(
            "MatrixGroup<Aff1, FirstKind>", &*AFF1_FIRST, Aff1Algebra::algebra(),
            [sv::<2>(&a, r), sv::<2>(&b, r), sv::<2>(&c, r)], 1e-9,
        )?;
        check_lie_group("MatrixGroup<RigidBody, SecondKind>", &*M_RB_SECOND, rb, p4(r), 1e-9)?;
        check_lie_group("MatrixGroup<KinematicCar, SecondKind>", &*M_CAR_SECOND, car, p4(r), 1e-9)?;
    }

    #[test]
    fn typed_exact_and_matrix_groups_agree(a in real_point(1.0), b in real_point(1.0)) {
        let r = NUMERIC_RADIUS;
        let (x, y) = (sv::<4>(&a, r), sv::<4>(&b, r));
        check_typed_agree("RigidBody, SecondKind", &*RB_SECOND, &*M_RB_SECOND, x, y)?;
        check_typed_agree("RigidBody, FirstKind", &*RB_FIRST, &*M_RB_FIRST, x, y)?;
        check_typed_agree("KinematicCar, SecondKind", &*CAR_SECOND, &*M_CAR_SECOND, x, y)?;
        // The typed law is the exact one: at points that are binary
        // fractions (exact in both f64 and Q), `product` agrees with
        // `compose_exact` up to the rounding of the evaluation.
        let (xq, yq) = (rationalize(&x), rationalize(&y));
        let to_sv = |v: &[Rational]| SVector::<f64, 4>::from_iterator(to_f64(v));
        let xy = RB_SECOND.product(&to_sv(&xq), &to_sv(&yq));
        let exact = RB_SECOND.exact().compose_exact(&xq, &yq).unwrap();
        prop_assert!(typed_close(&xy, &to_sv(&exact), 1e-13), "{} vs {:?}", xy, exact);
    }
}

/// `f64` values rounded to multiples of `2^-40`, as exact rationals (which
/// convert back to `f64` exactly).
fn rationalize<const N: usize>(v: &SVector<f64, N>) -> Vec<Rational> {
    let scale = (1i64 << 40) as f64;
    v.iter()
        .map(|c| Rational::new((c * scale).round() as i64, 1i64 << 40))
        .collect()
}

// ---------------------------------------------------------------------------
// Bad input, one test each
// ---------------------------------------------------------------------------

fn bad_order_reason(e: GroupError) -> String {
    match e {
        GroupError::BadOrder { reason, .. } => reason,
        other => panic!("expected BadOrder, got {other:?}"),
    }
}

#[test]
fn order_with_a_repeated_name_is_rejected() {
    let g4 = catalogue::rigid_body();
    let e = Coordinates::second_from_names(&g4, &["a1", "a1", "a2", "a4"]).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("[a1,a1,a2,a4]") && msg.contains("a1,a2,a3,a4"),
        "{msg}"
    );
    assert_eq!(bad_order_reason(e), "a1 appears twice");
    let e = Coordinates::second_with_order(&g4, &[0, 1, 1, 3]).unwrap_err();
    assert_eq!(bad_order_reason(e), "a2 appears twice");
}

#[test]
fn order_with_a_missing_name_is_rejected() {
    let g4 = catalogue::rigid_body();
    let e = Coordinates::second_from_names(&g4, &["a1", "a2", "a3"]).unwrap_err();
    assert_eq!(bad_order_reason(e), "missing a4");
    let e = Coordinates::second_with_order(&g4, &[3, 0]).unwrap_err();
    assert_eq!(bad_order_reason(e), "missing a2, a3");
    let e = Coordinates::second_from_names(&g4, &[]).unwrap_err();
    assert!(bad_order_reason(e).contains("missing a1, a2, a3, a4"));
}

#[test]
fn order_with_an_unknown_name_is_rejected() {
    let g4 = catalogue::rigid_body();
    let e = Coordinates::second_from_names(&g4, &["a1", "a2", "a3", "a5"]).unwrap_err();
    assert_eq!(bad_order_reason(e), "'a5' is not a basis element");
    let e = Coordinates::second_with_order(&g4, &[0, 1, 2, 4]).unwrap_err();
    assert_eq!(bad_order_reason(e), "index 4 is out of range");
}

#[test]
fn exact_group_rejects_an_order_built_by_hand() {
    // `Coordinates::Second` can be written directly; ExactGroup validates it.
    let g4 = catalogue::rigid_body();
    for order in [vec![0, 1, 1, 3], vec![0, 1, 2], vec![0, 1, 2, 9]] {
        let e = ExactGroup::new(
            &g4,
            Coordinates::Second {
                order: order.clone(),
            },
        )
        .unwrap_err();
        assert!(matches!(e, GroupError::BadOrder { .. }), "{order:?}: {e:?}");
    }
}

#[test]
fn exact_laws_of_non_nilpotent_algebras_are_refused() {
    for name in ["sl2", "se2", "so3", "aff1"] {
        let g = catalogue::by_name(name).unwrap();
        for c in [Coordinates::First, Coordinates::second(g.dim())] {
            let e = ExactGroup::new(&g, c).unwrap_err();
            assert!(
                matches!(e, GroupError::NotNilpotent { .. }),
                "{name}: {e:?}"
            );
            let msg = e.to_string();
            assert!(msg.contains(name) && msg.contains("not nilpotent"), "{msg}");
            assert!(msg.contains("numeric laws are available"), "{msg}");
            assert!(
                msg.contains("MatrixRepresentation") && msg.contains("NumericGroup"),
                "{msg}"
            );
        }
    }
    let e = Group::<So3Algebra, FirstKind>::new().unwrap_err();
    assert!(e.to_string().contains("numeric laws are available"), "{e}");
}

/// `chained:4`'s matrices offered for `g4`: `[a1,a2] = a3` and
/// `[a1,a3] = a4` hold, `[a2,a3] = a4` does not (they commute).
fn chained_matrices_for_the_rigid_body() -> Vec<Vec<Vec<Rational>>> {
    let mut shift = vec![vec![q(0); 4]; 4];
    shift[1][0] = q(1);
    shift[2][1] = q(1);
    vec![shift, unit(4, 0, 3), unit(4, 1, 3), unit(4, 2, 3)]
}

#[test]
fn exact_representation_missing_a_bracket_is_rejected() {
    let g4 = catalogue::rigid_body();
    let e = MatrixRepresentation::exact(&g4, &chained_matrices_for_the_rigid_body()).unwrap_err();
    assert!(matches!(e, GroupError::BadRepresentation { .. }), "{e:?}");
    let msg = e.to_string();
    assert!(
        msg.contains("bracket [a2,a3]") && msg.contains("[A_2, A_3]") && msg.contains("a4"),
        "{msg}"
    );
    // The same matrices do represent the kinematic car.
    assert!(
        MatrixRepresentation::exact(
            &catalogue::kinematic_car(),
            &chained_matrices_for_the_rigid_body()
        )
        .is_ok()
    );
    // A wrong number of matrices.
    let e =
        MatrixRepresentation::exact(&g4, &chained_matrices_for_the_rigid_body()[..3]).unwrap_err();
    assert!(e.to_string().contains("3 matrices"), "{e}");
}

#[test]
fn numeric_representation_missing_a_bracket_is_rejected() {
    let g4 = catalogue::rigid_body();
    let to_d = |a: &Vec<Vec<Rational>>| DMatrix::from_fn(4, 4, |i, j| a[i][j].to_f64());
    let gens: Vec<DMatrix<f64>> = chained_matrices_for_the_rigid_body()
        .iter()
        .map(to_d)
        .collect();
    let e = MatrixRepresentation::numeric(&g4, gens, 1e-12).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("bracket [a2,a3]") && msg.contains("misses a4"),
        "{msg}"
    );
    // A defect of 1e-6 in [a1,a2] of h(3): rejected at 1e-9, accepted at 1e-3.
    let h = catalogue::heisenberg();
    let e_ = |i: usize, j: usize, c: f64| {
        DMatrix::from_fn(3, 3, |r, s| if (r, s) == (i, j) { c } else { 0.0 })
    };
    let gens = vec![e_(0, 1, 1.0), e_(1, 2, 1.0), e_(0, 2, 1.0 + 1e-6)];
    let e = MatrixRepresentation::numeric(&h, gens.clone(), 1e-9).unwrap_err();
    assert!(e.to_string().contains("bracket [a1,a2]"), "{e}");
    assert!(MatrixRepresentation::numeric(&h, gens, 1e-3).is_ok());
    let mut nan = vec![e_(0, 1, 1.0), e_(1, 2, 1.0), e_(0, 2, 1.0)];
    nan[0][(0, 0)] = f64::NAN;
    assert!(matches!(
        MatrixRepresentation::numeric(&h, nan, 1e-9),
        Err(GroupError::NotFinite { .. })
    ));
}

#[test]
fn log_of_a_rotation_by_pi_is_outside_the_domain() {
    let rot2 = DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, -1.0]);
    assert!(matches!(
        log_matrix(&rot2),
        Err(GroupError::LogDomain { .. })
    ));
    let rot3 = DMatrix::from_row_slice(3, 3, &[-1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0]);
    assert!(matches!(
        log_matrix(&rot3),
        Err(GroupError::LogDomain { .. })
    ));
    // ... and so3 has no coordinates for it, in either kind.
    let rep = MatrixRepresentation::builtin("so3").unwrap();
    for c in [Coordinates::First, Coordinates::second(3)] {
        let e = NumericGroup::new(rep.clone(), c)
            .coordinates_of(&rot3)
            .unwrap_err();
        assert!(matches!(e, GroupError::LogDomain { .. }), "{e:?}");
    }
    // Just inside the domain the logarithm works: rotation by 3 about a3.
    let (s, c) = 3.0f64.sin_cos();
    let rot = DMatrix::from_row_slice(3, 3, &[c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0]);
    let x = NumericGroup::new(rep, Coordinates::First)
        .coordinates_of(&rot)
        .unwrap();
    assert!(
        (x[0].abs() + x[1].abs()) < 1e-9 && (x[2] - 3.0).abs() < 1e-9,
        "{x:?}"
    );
}

#[test]
fn log_of_a_singular_matrix_is_outside_the_domain() {
    let singular = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 0.0]);
    assert!(matches!(
        log_matrix(&singular),
        Err(GroupError::LogDomain { .. })
    ));
    let zero = DMatrix::<f64>::zeros(3, 3);
    assert!(matches!(
        log_matrix(&zero),
        Err(GroupError::LogDomain { .. })
    ));
    let nan = DMatrix::from_element(2, 2, f64::NAN);
    assert!(log_matrix(&nan).is_err());
}

#[test]
fn coordinates_of_a_matrix_outside_the_group_are_refused() {
    // diag(2, 1, 1) is not a rotation: its logarithm is not in so(3).
    let so3 = MatrixRepresentation::builtin("so3").unwrap();
    let stretch = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![2.0, 1.0, 1.0]));
    for c in [Coordinates::First, Coordinates::second(3)] {
        let e = NumericGroup::new(so3.clone(), c)
            .coordinates_of(&stretch)
            .unwrap_err();
        assert!(matches!(e, GroupError::LogDomain { .. }), "{e:?}");
        assert!(e.to_string().contains("not in the group"), "{e}");
    }
    // A unipotent matrix outside the Heisenberg group of the representation.
    let h = MatrixRepresentation::builtin("heisenberg").unwrap();
    let group = NumericGroup::new(h, Coordinates::second(3));
    let mut m = group.matrix(&[0.1, 0.2, 0.3]).unwrap();
    m[(2, 0)] += 0.5;
    let e = group.coordinates_of(&m).unwrap_err();
    assert!(matches!(e, GroupError::LogDomain { .. }), "{e:?}");
    // Wrong sizes and non-finite coordinates.
    assert!(matches!(
        group.compose(&[0.0; 2], &[0.0; 3]),
        Err(GroupError::Dimension { .. })
    ));
    assert!(matches!(
        group.matrix(&[f64::NAN, 0.0, 0.0]),
        Err(GroupError::NotFinite { .. })
    ));
    let exact = ExactGroup::new(&catalogue::heisenberg(), Coordinates::First).unwrap();
    assert!(matches!(
        exact.compose_exact(&[q(0)], &vec![q(0); 3]),
        Err(GroupError::Dimension { .. })
    ));
    assert!(matches!(
        MatrixRepresentation::builtin("free-nilpotent:2,3"),
        Err(GroupError::NoRepresentation { .. })
    ));
}

#[test]
fn second_kind_chart_without_polynomial_inverse_is_refused() {
    // h(3) in the basis b1 = a1, b2 = a2, b3 = a1 + a3: in basis order,
    // exp(x1 b1) exp(x2 b2) exp(x3 b3) = exp((x1 - x1 x2/2 + x2 x3/2 + x3) a1
    // + ...), whose inverse has 1/(1 - x2): no polynomial (or global) chart.
    let g = heisenberg_non_adapted();
    assert!(g.step().is_some(), "the algebra is nilpotent");
    assert_eq!(g.malcev_order(), None);
    for order in [vec![0, 1, 2], vec![2, 1, 0]] {
        let c = Coordinates::second_with_order(&g, &order).unwrap();
        let e = ExactGroup::new(&g, c).unwrap_err();
        let GroupError::NonPolynomialChart {
            order: o,
            suggestion,
        } = &e
        else {
            panic!("{order:?}: expected NonPolynomialChart, got {e:?}");
        };
        let names: Vec<&str> = order.iter().map(|&i| g.basis()[i].as_str()).collect();
        assert_eq!(o, &names.join(","));
        assert!(
            suggestion.contains("none exists for this basis"),
            "{suggestion}"
        );
        let msg = e.to_string();
        assert!(
            msg.contains("no polynomial inverse") && msg.contains("none exists for this basis"),
            "{msg}"
        );
    }
    // The chart really is as described: first-kind coordinates of
    // exp(x1 b1) exp(x2 b2) exp(x3 b3), through the matrices.
    let rep = heisenberg_non_adapted_rep();
    let second = NumericGroup::new(rep.clone(), Coordinates::second(3));
    let first = NumericGroup::new(rep, Coordinates::First);
    let x = [0.3, 0.7, -0.4];
    let tau = first.coordinates_of(&second.matrix(&x).unwrap()).unwrap();
    // In the basis b: a1 = b1, a2 = b2, a3 = b3 - b1. exp(x1 a1) exp(x2 a2)
    // exp(x3 (a1 + a3)) = exp((x1 + x3) a1 + x2 a2 + (x3 + x1 x2/2 - x2 x3/2) a3)
    // so tau = (x1 + x3 - (x3 + x1 x2/2 - x2 x3/2), x2, x3 + x1 x2/2 - x2 x3/2).
    let t3 = x[2] + x[0] * x[1] / 2.0 - x[1] * x[2] / 2.0;
    let expected = [x[0] + x[2] - t3, x[1], t3];
    for (a, b) in tau.iter().zip(expected) {
        assert!((a - b).abs() < 1e-12, "{tau:?} vs {expected:?}");
    }
}

// ---------------------------------------------------------------------------
// Regression tests for library bugs found while writing this suite (fixed).
// ---------------------------------------------------------------------------

/// `NumericGroup` used not to validate the order of the second kind (as
/// `ExactGroup::new` does): a repeated element silently gave a wrong
/// matrix, an index out of range panicked in `NumericGroup::matrix`. Now
/// every evaluation returns `GroupError::BadOrder`.
#[test]
fn numeric_group_rejects_an_order_that_is_not_a_permutation() {
    let rep = MatrixRepresentation::builtin("heisenberg").unwrap();
    for order in [vec![0, 0, 1], vec![0, 1, 7]] {
        let g = NumericGroup::new(
            rep.clone(),
            Coordinates::Second {
                order: order.clone(),
            },
        );
        let r = std::panic::catch_unwind(|| g.matrix(&[0.1, 0.2, 0.3]));
        match r {
            Err(_) => panic!("order {order:?}: NumericGroup::matrix panicked"),
            Ok(m) => assert!(
                matches!(m, Err(GroupError::BadOrder { .. })),
                "order {order:?}: expected GroupError::BadOrder, got {m:?}"
            ),
        }
    }
}

/// In SL(2), `exp(x1 a1) exp(x2 a2) exp(x3 a3) = U D L` has lower-right
/// entry `e^(x2/2) > 0`, so rotations by `pi/2` and by 2 (entries 0 and
/// `cos 2 < 0`) have a logarithm (eigenvalues `e^(+-i theta)`) but no
/// coordinates of the second kind. `coordinates_of` documents
/// `SecondKindNotFound` "when Newton's method fails"; it used to return
/// `LogDomain`, because a diverging Newton iterate's residual was fed to
/// the logarithm (fixed: that now reports `SecondKindNotFound`).
#[test]
fn outside_the_second_kind_chart_is_second_kind_not_found() {
    let rep = MatrixRepresentation::builtin("sl2").unwrap();
    let rotations = [
        DMatrix::from_row_slice(2, 2, &[0.0, -1.0, 1.0, 0.0]),
        DMatrix::from_row_slice(2, 2, &[2f64.cos(), -2f64.sin(), 2f64.sin(), 2f64.cos()]),
    ];
    for rot in &rotations {
        assert!(log_matrix(rot).is_ok(), "the rotation has a logarithm");
        let first = NumericGroup::new(rep.clone(), Coordinates::First);
        assert!(first.coordinates_of(rot).is_ok());
        let e = NumericGroup::new(rep.clone(), Coordinates::second(3))
            .coordinates_of(rot)
            .unwrap_err();
        assert!(
            matches!(e, GroupError::SecondKindNotFound { .. }),
            "{rot}: expected SecondKindNotFound, got {e:?}"
        );
    }
}
