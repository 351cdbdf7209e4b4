//! Property tests of `lie-homogeneous`.
//!
//! What is checked, on bounded random inputs (proptest):
//!
//! - [`VectorField`] algebra on random polynomial fields (2–3 state
//!   variables, components of degree <= 3 with small rational coefficients):
//!   antisymmetry, Jacobi, bilinearity of the bracket, the Leibniz rule
//!   `X(fg) = X(f) g + f X(g)` for [`VectorField::apply`], and the bracket at
//!   a point against `DY X - DX Y` computed by forward-mode automatic
//!   differentiation (so the sign convention
//!   `[X,Y]^i = X^j d_j Y^i - Y^j d_j X^i` is pinned down independently).
//! - [`FieldSpan`]: `coefficients` reconstructs random combinations; a field
//!   with a monomial outside the span is rejected.
//! - Built-in actions — `action_from_fields` on the Lie closure of the rigid
//!   body's fields, of the chained form on `R^N` (`N = 3..6`) and of the
//!   Brockett integrator, in coordinates of the first and second kind, and
//!   the [`Quotient`] actions `rigid-body / <a4>`, `chained:4 / <a4>`,
//!   `rigid-body / <a3, a4>` in both kinds: the axioms `Phi(e, x) = x` and
//!   `Phi(g, Phi(h, x)) = Phi(gh, x)` in `f64` with the compiled group law,
//!   also through [`check_axioms_at`]; fundamental fields against central
//!   finite differences of the action and against [`fundamental_field_at`]
//!   (automatic differentiation); `[X_a, X_b] = X_[a_a, a_b]` exactly
//!   (the library's check and one written here from the structure constants)
//!   and numerically (finite differences of the AD fields).
//! - The Lie closure of random generating combinations of a known algebra's
//!   fields recovers its dimension, step and lower central series.
//! - Numeric actions written here over num-dual numbers: `SE(2)` on the plane
//!   and `Aff(1)` on the line, in coordinates of the second kind, against the
//!   built-in matrix representations and [`NumericGroup::compose`].
//! - Bad input: every error names what is wrong.

use std::collections::HashMap;
use std::sync::LazyLock;

use approx::abs_diff_eq;
use lie_core::{
    CompiledPolys, Expr, LieAlgebra, Monomial, Poly, Rational, Subspace, Var, catalogue,
};
use lie_groups::{Coordinates, ExactGroup, GroupLaw, MatrixRepresentation, NumericGroup};
use lie_homogeneous::{
    Action, Axiom, FieldSpan, HomogeneousError, PolynomialAction, Quotient, VectorField,
    action_from_fields, check_axioms_at, flow, fundamental_field_at, lie_closure,
};
use num_dual::{Dual64, DualNum};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

// ---------------------------------------------------------------------------
// Configuration and strategies
// ---------------------------------------------------------------------------

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/proptest-regressions/homogeneous_properties.txt"
        )))),
        ..ProptestConfig::default()
    }
}

fn q(n: i64) -> Rational {
    Rational::from(n)
}

/// `p/d` with `|p| <= 5`, `1 <= d <= 4`.
fn small_rational() -> impl Strategy<Value = Rational> {
    (-5i64..=5, 1i64..=4).prop_map(|(p, d)| Rational::new(p, d))
}

/// A non-zero `p/d` with `1 <= |p| <= 5`, `1 <= d <= 4`.
fn nonzero_rational() -> impl Strategy<Value = Rational> {
    (1i64..=5, any::<bool>(), 1i64..=4)
        .prop_map(|(p, neg, d)| Rational::new(if neg { -p } else { p }, d))
}

/// All monomials of total degree <= 3 in `vars`.
fn monomials_up_to_3(vars: &[Var]) -> Vec<Monomial> {
    let mut out = vec![Monomial::one()];
    let mut frontier = vec![Monomial::one()];
    for _ in 0..3 {
        let mut next = Vec::new();
        for m in &frontier {
            for &v in vars {
                let w = m.mul(&Monomial::var(v));
                if !out.contains(&w) && !next.contains(&w) {
                    next.push(w);
                }
            }
        }
        out.extend(next.iter().cloned());
        frontier = next;
    }
    out
}

fn state(n: usize) -> Vec<Var> {
    Var::indexed("x", n)
}

/// A polynomial in `x1..xn` with at most 3 terms of degree <= 3.
fn poly(n: usize) -> impl Strategy<Value = Poly> {
    let monos = monomials_up_to_3(&state(n));
    let len = monos.len();
    prop::collection::vec((small_rational(), 0..len), 0..=3).prop_map(move |terms| {
        let mut p = Poly::zero();
        for (c, i) in terms {
            p.add_term(monos[i].clone(), c);
        }
        p
    })
}

/// A random polynomial vector field on `x1..xn`.
fn field(n: usize) -> impl Strategy<Value = VectorField> {
    prop::collection::vec(poly(n), n)
        .prop_map(move |comps| VectorField::new(&state(n), comps).unwrap())
}

/// `k` fields on a random state of 2 or 3 variables.
fn fields(k: usize) -> impl Strategy<Value = (usize, Vec<VectorField>)> {
    (2usize..=3).prop_flat_map(move |n| (Just(n), prop::collection::vec(field(n), k)))
}

/// A point of `R^6` (truncated to the dimension needed) in `[-2, 2]^6`.
fn point() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-2.0f64..2.0, 6)
}

/// Group coordinates in `[-1.2, 1.2]^6` (truncated to the dimension).
fn group_element() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-1.2f64..1.2, 6)
}

fn max_abs(a: &[f64]) -> f64 {
    a.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

fn bracket(x: &VectorField, y: &VectorField) -> VectorField {
    x.bracket(y).expect("same state")
}

fn add(x: &VectorField, y: &VectorField) -> VectorField {
    x.add(y).expect("same state")
}

mod actions;
mod bad_input;
mod closures;
mod elementary_fields;
mod fields;
mod numeric_actions;
mod regressions;
mod sparse_fields;
