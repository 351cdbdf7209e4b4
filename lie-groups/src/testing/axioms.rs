//! The generic checks, one per axiom, over [`GroupLaw`].

use nalgebra::DMatrix;
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

use lie_core::Rational;

use super::Subject;
use super::scalar::{
    Mat, TestScalar, add, mat_close, mat_exp, mat_identity, mat_mul, mat_vec, rows, scale_vec,
    scaled, vec_close,
};
use crate::error::GroupError;
use crate::law::GroupLaw;
use crate::numeric::NumericGroup;

/// Turns a library error into a test failure naming the group.
pub(crate) fn ok<T>(label: &str, what: &str, r: Result<T, GroupError>) -> Result<T, TestCaseError> {
    r.map_err(|e| TestCaseError::fail(format!("{label}: {what}: {e}")))
}

macro_rules! check_vec {
    ($s:expr, $what:expr, $a:expr, $b:expr) => {{
        let (a, b) = (&$a, &$b);
        prop_assert!(
            vec_close(a, b, $s.tol),
            "{}: {}:\n  {:?}\n  {:?}",
            $s.label,
            $what,
            a,
            b
        );
    }};
}

macro_rules! check_mat {
    ($s:expr, $what:expr, $a:expr, $b:expr) => {{
        let (a, b) = (&$a, &$b);
        prop_assert!(
            mat_close(a, b, $s.tol),
            "{}: {}:\n  {:?}\n  {:?}",
            $s.label,
            $what,
            a,
            b
        );
    }};
}

/// The law's operations with failures turned into test failures.
struct Ops<'a, 'b, G: ?Sized>(&'b Subject<'a, G>);

impl<G: ?Sized> Ops<'_, '_, G> {
    fn compose<S: TestScalar>(&self, x: &[S], y: &[S]) -> Result<Vec<S>, TestCaseError>
    where
        G: GroupLaw<S>,
    {
        ok(self.0.label, "compose", self.0.group.compose(x, y))
    }
    fn inverse<S: TestScalar>(&self, x: &[S]) -> Result<Vec<S>, TestCaseError>
    where
        G: GroupLaw<S>,
    {
        ok(self.0.label, "inverse", self.0.group.inverse(x))
    }
    fn exp<S: TestScalar>(&self, v: &[S]) -> Result<Vec<S>, TestCaseError>
    where
        G: GroupLaw<S>,
    {
        ok(self.0.label, "exp", self.0.group.exp(v))
    }
    fn log<S: TestScalar>(&self, x: &[S]) -> Result<Vec<S>, TestCaseError>
    where
        G: GroupLaw<S>,
    {
        ok(self.0.label, "log", self.0.group.log(x))
    }
    fn adjoint<S: TestScalar>(&self, x: &[S]) -> Result<Mat<S>, TestCaseError>
    where
        G: GroupLaw<S>,
    {
        ok(self.0.label, "adjoint", self.0.group.adjoint(x)).map(|m| rows(&m))
    }
    fn right<S: TestScalar>(&self, x: &[S]) -> Result<Mat<S>, TestCaseError>
    where
        G: GroupLaw<S>,
    {
        ok(self.0.label, "R", self.0.group.right_trivialized(x)).map(|m| rows(&m))
    }
    fn left<S: TestScalar>(&self, x: &[S]) -> Result<Mat<S>, TestCaseError>
    where
        G: GroupLaw<S>,
    {
        ok(self.0.label, "L", self.0.group.left_trivialized(x)).map(|m| rows(&m))
    }
}

/// `x e = e x = x`, `e^-1 = e`, `exp 0 = e`, `log e = 0`, `Ad(e) = 1`,
/// `R(e) = L(e) = 1`.
///
/// # Errors
///
/// A failure naming the group and the axiom.
pub fn check_identity<S: TestScalar, G: GroupLaw<S> + ?Sized>(
    s: &Subject<'_, G>,
    x: &[S],
) -> Result<(), TestCaseError> {
    let g = Ops(s);
    let n = s.group.dim();
    let e = vec![S::zero(); n];
    check_vec!(s, "x e = x", g.compose(x, &e)?, x.to_vec());
    check_vec!(s, "e x = x", g.compose(&e, x)?, x.to_vec());
    check_vec!(s, "e^-1 = e", g.inverse(&e)?, e);
    check_vec!(s, "exp 0 = e", g.exp(&e)?, e);
    check_vec!(s, "log e = 0", g.log(&e)?, e);
    let id = mat_identity::<S>(n);
    check_mat!(s, "Ad(e) = 1", g.adjoint(&e)?, id);
    check_mat!(s, "R(e) = 1", g.right(&e)?, id);
    check_mat!(s, "L(e) = 1", g.left(&e)?, id);
    Ok(())
}

/// `x x^-1 = x^-1 x = e`, `(x^-1)^-1 = x`.
///
/// # Errors
///
/// A failure naming the group and the axiom.
pub fn check_inverse<S: TestScalar, G: GroupLaw<S> + ?Sized>(
    s: &Subject<'_, G>,
    x: &[S],
) -> Result<(), TestCaseError> {
    let g = Ops(s);
    let e = vec![S::zero(); s.group.dim()];
    let xi = g.inverse(x)?;
    check_vec!(s, "x x^-1 = e", g.compose(x, &xi)?, e);
    check_vec!(s, "x^-1 x = e", g.compose(&xi, x)?, e);
    check_vec!(s, "(x^-1)^-1 = x", g.inverse(&xi)?, x.to_vec());
    Ok(())
}

/// `(x y) z = x (y z)`.
///
/// # Errors
///
/// A failure naming the group and the axiom.
pub fn check_associativity<S: TestScalar, G: GroupLaw<S> + ?Sized>(
    s: &Subject<'_, G>,
    x: &[S],
    y: &[S],
    z: &[S],
) -> Result<(), TestCaseError> {
    let g = Ops(s);
    let xy = g.compose(x, y)?;
    let yz = g.compose(y, z)?;
    let left = g.compose(&xy, z)?;
    let right = g.compose(x, &yz)?;
    check_vec!(s, "(x y) z = x (y z)", left, right);
    Ok(())
}

/// `Ad(x y) = Ad(x) Ad(y)`, `Ad(x^-1) Ad(x) = 1`, and `Ad(x)` is an
/// automorphism: `Ad(x) [u, v] = [Ad(x) u, Ad(x) v]`.
///
/// # Errors
///
/// A failure naming the group and the axiom.
pub fn check_adjoint_homomorphism<S: TestScalar, G: GroupLaw<S> + ?Sized>(
    s: &Subject<'_, G>,
    x: &[S],
    y: &[S],
    u: &[S],
    v: &[S],
) -> Result<(), TestCaseError> {
    let g = Ops(s);
    let alg = s.group.algebra();
    let xy = g.compose(x, y)?;
    let ax = g.adjoint(x)?;
    let ay = g.adjoint(y)?;
    let axy = g.adjoint(&xy)?;
    check_mat!(s, "Ad(x y) = Ad(x) Ad(y)", axy, mat_mul(&ax, &ay));
    let axi = g.adjoint(&g.inverse(x)?)?;
    check_mat!(
        s,
        "Ad(x^-1) Ad(x) = 1",
        mat_mul(&axi, &ax),
        mat_identity::<S>(s.group.dim())
    );
    let lhs = mat_vec(&ax, &alg.bracket(u, v));
    let rhs = alg.bracket(&mat_vec(&ax, u), &mat_vec(&ax, v));
    check_vec!(s, "Ad(x) [u, v] = [Ad(x) u, Ad(x) v]", lhs, rhs);
    Ok(())
}

/// `Ad(exp X) = exp(ad X)`, `ad X` from the structure constants.
///
/// # Errors
///
/// A failure naming the group and the axiom.
pub fn check_adjoint_is_exp_ad<S: TestScalar, G: GroupLaw<S> + ?Sized>(
    s: &Subject<'_, G>,
    v: &[S],
) -> Result<(), TestCaseError> {
    let g = Ops(s);
    let ad = g.adjoint(&g.exp(v)?)?;
    check_mat!(
        s,
        "Ad(exp X) = exp(ad X)",
        ad,
        mat_exp(&s.group.algebra().ad_of(v))
    );
    Ok(())
}

/// `exp(s X) exp(t X) = exp((s + t) X)` and `exp(-X) = exp(X)^-1`.
///
/// # Errors
///
/// A failure naming the group and the axiom.
pub fn check_one_parameter<S: TestScalar, G: GroupLaw<S> + ?Sized>(
    s: &Subject<'_, G>,
    v: &[S],
    a: &S,
    b: &S,
) -> Result<(), TestCaseError> {
    let g = Ops(s);
    let ea = g.exp(&scale_vec(a, v))?;
    let eb = g.exp(&scale_vec(b, v))?;
    let eab = g.exp(&scale_vec(&add(a, b), v))?;
    check_vec!(
        s,
        "exp(sX) exp(tX) = exp((s+t)X)",
        g.compose(&ea, &eb)?,
        eab
    );
    let minus: Vec<S> = v.iter().map(|c| scaled(&Rational::from(-1), c)).collect();
    let e1 = g.exp(v)?;
    check_vec!(s, "exp(-X) = exp(X)^-1", g.exp(&minus)?, g.inverse(&e1)?);
    Ok(())
}

/// `exp(log x) = x` and `log(exp v) = v`: the two conversions between the
/// kinds are inverse to each other.
///
/// # Errors
///
/// A failure naming the group and the axiom.
pub fn check_kinds_round_trip<S: TestScalar, G: GroupLaw<S> + ?Sized>(
    s: &Subject<'_, G>,
    x: &[S],
    v: &[S],
) -> Result<(), TestCaseError> {
    let g = Ops(s);
    let lx = g.log(x)?;
    check_vec!(s, "exp(log x) = x", g.exp(&lx)?, x.to_vec());
    let ev = g.exp(v)?;
    check_vec!(s, "log(exp v) = v", g.log(&ev)?, v.to_vec());
    Ok(())
}

/// `R(x) = Ad(x) L(x)` (`g' g^-1 = Ad(g) (g^-1 g')`).
///
/// # Errors
///
/// A failure naming the group and the axiom.
pub fn check_right_is_ad_left<S: TestScalar, G: GroupLaw<S> + ?Sized>(
    s: &Subject<'_, G>,
    x: &[S],
) -> Result<(), TestCaseError> {
    let g = Ops(s);
    let (r, l, a) = (g.right(x)?, g.left(x)?, g.adjoint(x)?);
    check_mat!(s, "R(x) = Ad(x) L(x)", r, mat_mul(&a, &l));
    Ok(())
}

/// The trivialised derivatives against central differences of the law on
/// the curve `x(t) = x0 + t v`: `log(x(h) x(-h)^-1) / 2h -> R(x0) v` and
/// `log(x(-h)^-1 x(h)) / 2h -> L(x0) v`, both with error `O(h^2)`
/// (`h = 1e-4`, compared to `1e-6`).
///
/// # Errors
///
/// A failure naming the group and the derivative.
pub fn check_trivialized_by_differences<G: GroupLaw<f64> + ?Sized>(
    s: &Subject<'_, G>,
    x0: &[f64],
    v: &[f64],
) -> Result<(), TestCaseError> {
    let g = Ops(s);
    let h = 1e-4;
    let plus: Vec<f64> = x0.iter().zip(v).map(|(a, b)| a + h * b).collect();
    let minus: Vec<f64> = x0.iter().zip(v).map(|(a, b)| a - h * b).collect();
    let right = g.compose(&plus, &g.inverse(&minus)?)?;
    let left = g.compose(&g.inverse(&minus)?, &plus)?;
    let fd = |w: Vec<f64>| -> Vec<f64> { w.iter().map(|c| c / (2.0 * h)).collect() };
    let fd_r = fd(g.log(&right)?);
    let fd_l = fd(g.log(&left)?);
    let r = mat_vec(&g.right(x0)?, v);
    let l = mat_vec(&g.left(x0)?, v);
    let tol = 1e-6;
    prop_assert!(
        vec_close(&fd_r, &r, tol),
        "{}: R(x0) v vs differences:\n  {r:?}\n  {fd_r:?}",
        s.label
    );
    prop_assert!(
        vec_close(&fd_l, &l, tol),
        "{}: L(x0) v vs differences:\n  {l:?}\n  {fd_l:?}",
        s.label
    );
    Ok(())
}

/// Two implementations of the same group agree at `x` and `y` (product,
/// inverse, `exp`, `log`, `Ad`, `R`, `L`), to the larger tolerance.
///
/// # Errors
///
/// A failure naming both groups and the operation.
pub fn check_same_law<A: GroupLaw<f64> + ?Sized, B: GroupLaw<f64> + ?Sized>(
    a: &Subject<'_, A>,
    b: &Subject<'_, B>,
    x: &[f64],
    y: &[f64],
) -> Result<(), TestCaseError> {
    let tol = a.tol.max(b.tol);
    let label = format!("{} vs {}", a.label, b.label);
    let (ga, gb) = (Ops(a), Ops(b));
    let pairs: [(&str, Vec<f64>, Vec<f64>); 4] = [
        ("x y", ga.compose(x, y)?, gb.compose(x, y)?),
        ("x^-1", ga.inverse(x)?, gb.inverse(x)?),
        ("exp", ga.exp(x)?, gb.exp(x)?),
        ("log", ga.log(x)?, gb.log(x)?),
    ];
    for (what, u, w) in pairs {
        prop_assert!(vec_close(&u, &w, tol), "{label}: {what}:\n  {u:?}\n  {w:?}");
    }
    let mats: [(&str, Mat<f64>, Mat<f64>); 3] = [
        ("Ad", ga.adjoint(x)?, gb.adjoint(x)?),
        ("R", ga.right(x)?, gb.right(x)?),
        ("L", ga.left(x)?, gb.left(x)?),
    ];
    for (what, u, w) in mats {
        prop_assert!(mat_close(&u, &w, tol), "{label}: {what}:\n  {u:?}\n  {w:?}");
    }
    Ok(())
}

/// A law against the matrices of a representation in the same
/// coordinates: `M(x) M(y) = M(x y)`, `M(x^-1) = M(x)^-1`,
/// `M(exp v) = e^(sum v_i A_i)`, and `Ad(x) A_j = M(x) A_j M(x)^-1`.
///
/// # Errors
///
/// A failure naming the group and the identity.
pub fn check_matrix_law<G: GroupLaw<f64> + ?Sized>(
    law: &Subject<'_, G>,
    matrices: &NumericGroup,
    x: &[f64],
    y: &[f64],
) -> Result<(), TestCaseError> {
    let g = Ops(law);
    let m = |p: &[f64]| ok(law.label, "matrix", matrices.matrix(p));
    let close = |a: &DMatrix<f64>, b: &DMatrix<f64>| {
        approx::relative_eq!(*a, *b, epsilon = 1e-9, max_relative = 1e-9)
    };
    let (mx, my) = (m(x)?, m(y)?);
    let mxy = m(&g.compose(x, y)?)?;
    prop_assert!(
        close(&(&mx * &my), &mxy),
        "{}: M(x) M(y) = M(x y):\n{}\n{}",
        law.label,
        &mx * &my,
        mxy
    );
    let mxi = m(&g.inverse(x)?)?;
    prop_assert!(
        close(&(&mx * &mxi), &DMatrix::identity(mx.nrows(), mx.nrows())),
        "{}: M(x^-1) M(x) = 1",
        law.label
    );
    let rep = matrices.representation();
    let mexp = m(&g.exp(y)?)?;
    prop_assert!(
        close(&mexp, &rep.element(y).exp()),
        "{}: M(exp v) = e^(v.A)",
        law.label
    );
    let ad = g.adjoint(x)?;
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
            law.label,
            j + 1
        );
    }
    Ok(())
}
