//! The axioms through [`TypedLieGroup`], on `SVector<f64, N>`.

use nalgebra::{SMatrix, SVector};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

use super::Subject;
use super::scalar::mat_exp;
use crate::error::GroupError;
use crate::law::GroupLaw;
use crate::typed::TypedLieGroup;

fn close<const R: usize, const C: usize>(
    a: &SMatrix<f64, R, C>,
    b: &SMatrix<f64, R, C>,
    tol: f64,
) -> bool {
    approx::relative_eq!(*a, *b, epsilon = tol, max_relative = tol)
}

/// The axioms through [`TypedLieGroup`]: identity, associativity, inverse,
/// `exp(log x) = x`, `log(exp v) = v`, `Ad` a homomorphism,
/// `Ad(exp v) = exp(ad v)` and `R(x) = Ad(x) L(x)`, at the points
/// `x, y, z`.
///
/// # Errors
///
/// A failure naming the group and the axiom.
pub fn check_typed_group<const N: usize, G: TypedLieGroup<N>>(
    s: &Subject<'_, G>,
    [x, y, z]: [SVector<f64, N>; 3],
) -> Result<(), TestCaseError> {
    let (label, g, tol) = (s.label, s.group, s.tol);
    let r = |what: &str, e: GroupError| TestCaseError::fail(format!("{label}: {what}: {e}"));
    let compose =
        |a: &SVector<f64, N>, b: &SVector<f64, N>| g.compose(a, b).map_err(|e| r("compose", e));
    let e = g.identity();
    prop_assert_eq!(e, SVector::<f64, N>::zeros(), "{}: identity", label);
    prop_assert!(close(&compose(&x, &e)?, &x, tol), "{}: x e = x", label);
    prop_assert!(close(&compose(&e, &x)?, &x, tol), "{}: e x = x", label);
    let left = compose(&compose(&x, &y)?, &z)?;
    let right = compose(&x, &compose(&y, &z)?)?;
    prop_assert!(
        close(&left, &right, tol),
        "{}: (x y) z = x (y z): {} vs {}",
        label,
        left,
        right
    );
    let xi = g.inverse(&x).map_err(|e| r("inverse", e))?;
    prop_assert!(close(&compose(&x, &xi)?, &e, tol), "{}: x x^-1 = e", label);
    prop_assert!(close(&compose(&xi, &x)?, &e, tol), "{}: x^-1 x = e", label);
    let lx = g.log(&x).map_err(|e| r("log", e))?;
    prop_assert!(
        close(&g.exp(&lx).map_err(|e| r("exp", e))?, &x, tol),
        "{}: exp(log x) = x",
        label
    );
    let ey = g.exp(&y).map_err(|e| r("exp", e))?;
    prop_assert!(
        close(&g.log(&ey).map_err(|e| r("log", e))?, &y, tol),
        "{}: log(exp y) = y",
        label
    );
    let ad = |a: &SVector<f64, N>| g.adjoint(a).map_err(|e| r("adjoint", e));
    let xy = compose(&x, &y)?;
    prop_assert!(
        close(&ad(&xy)?, &(ad(&x)? * ad(&y)?), tol),
        "{}: Ad(x y) = Ad(x) Ad(y)",
        label
    );
    let exp_ad = mat_exp(&g.dynamic().algebra().ad_of(y.as_slice()));
    let exp_ad = SMatrix::<f64, N, N>::from_fn(|i, j| exp_ad[i][j]);
    prop_assert!(
        close(&ad(&ey)?, &exp_ad, tol),
        "{}: Ad(exp y) = exp(ad y)",
        label
    );
    let rx = g.right_trivialized(&x).map_err(|e| r("R", e))?;
    let lx = g.left_trivialized(&x).map_err(|e| r("L", e))?;
    prop_assert!(
        close(&rx, &(ad(&x)? * lx), tol),
        "{}: R(x) = Ad(x) L(x)",
        label
    );
    Ok(())
}

/// Two typed groups of the same algebra and kind (e.g. the exact and the
/// matrix group) agree at `x` and `y`, to `1e-9`.
///
/// # Errors
///
/// A failure naming the pair and the operation.
pub fn check_typed_agree<const N: usize, A: TypedLieGroup<N>, B: TypedLieGroup<N>>(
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
        prop_assert!(close(&u, &w, tol), "{}: {}: {} vs {}", label, what, u, w);
    }
    let mats = [
        (
            "adjoint",
            a.adjoint(&x).map_err(fail)?,
            b.adjoint(&x).map_err(fail)?,
        ),
        (
            "R",
            a.right_trivialized(&x).map_err(fail)?,
            b.right_trivialized(&x).map_err(fail)?,
        ),
        (
            "L",
            a.left_trivialized(&x).map_err(fail)?,
            b.left_trivialized(&x).map_err(fail)?,
        ),
    ];
    for (what, u, w) in mats {
        prop_assert!(close(&u, &w, tol), "{}: {}: {} vs {}", label, what, u, w);
    }
    Ok(())
}
