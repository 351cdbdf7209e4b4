//! What the paper suites share: the proptest configuration, a strategy,
//! parsing and substitution helpers for polynomials, the two examples of
//! Section 4 as Lie closures of their printed input fields, and closeness
//! in `f64` through [`approx`].
//!
//! The examples are the planar rigid body with two oscillators on
//! `R^2 x S^1 = {(x1, x2, theta)}` with input fields
//! (vf_1st_real_pl_rb_2osc) `X1 = d_x1 - x2^2 d_theta`,
//! `X2 = d_x2 + x1^2 d_theta`, closing on `g_4`; and the kinematic car in
//! chained form on `R^4 = {(x1, .., x4)}` with input fields
//! (inp_vf_kin_car_with_feedb_new_cor) `X1 = d_x1 + x2 d_x3 + x3 d_x4`,
//! `X2 = d_x2`, closing on `\bar g_4`. Their components are read from
//! [`lie_core::paper`], never typed here.

use std::collections::HashMap;
use std::path::Path;

use lie_core::paper::{self, Printed};
use lie_core::{LieAlgebra, Poly, Var};
use lie_homogeneous::{Closure, VectorField, lie_closure};
use proptest::prelude::ProptestConfig;
use proptest::strategy::Strategy;
use proptest::test_runner::FileFailurePersistence;

/// The state of the rigid body with two oscillators, `(x1, x2, theta)`.
pub const RB_STATE: [&str; 3] = ["x1", "x2", "theta"];

/// The chained coordinates of the kinematic car, `(x1, x2, x3, x4)`.
pub const CAR_STATE: [&str; 4] = ["x1", "x2", "x3", "x4"];

/// A proptest configuration with `cases` cases whose failures persist in
/// `tests/proptest-regressions/<suite>.txt`, `<suite>` the name of the
/// calling test file.
#[track_caller]
pub fn config(cases: u32) -> ProptestConfig {
    let suite = Path::new(std::panic::Location::caller().file())
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("support");
    let file = format!(
        "{}/proptest-regressions/{suite}.txt",
        env!("CARGO_MANIFEST_DIR")
    );
    ProptestConfig {
        cases,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(Box::leak(
            file.into_boxed_str(),
        )))),
        ..ProptestConfig::default()
    }
}

/// A point of the car's restricted configuration space `(x, y, theta,
/// phi)`, away from its boundary `|theta|, |phi| = pi/2`.
pub fn car_point() -> impl Strategy<Value = [f64; 4]> {
    (-3.0..=3.0f64, -3.0..=3.0f64, -1.3..=1.3f64, -1.3..=1.3f64)
        .prop_map(|(a, b, c, d)| [a, b, c, d])
}

/// Parses a polynomial; panics with the text on a syntax error.
pub fn p(s: &str) -> Poly {
    Poly::parse(s).unwrap_or_else(|e| panic!("{s}: {e}"))
}

/// Parses a list of polynomials with [`p`].
pub fn ps(list: &[&str]) -> Vec<Poly> {
    list.iter().map(|s| p(s)).collect()
}

/// The variable named `name`.
pub fn var(name: &str) -> Var {
    Var::new(name)
}

/// The variables named `names`, in order.
pub fn vars(names: &[&str]) -> Vec<Var> {
    names.iter().map(|s| Var::new(s)).collect()
}

/// Renames `from[i] -> to[i]` in `poly`.
pub fn rename(poly: &Poly, from: &[Var], to: &[Var]) -> Poly {
    let map: HashMap<Var, Var> = from.iter().copied().zip(to.iter().copied()).collect();
    poly.rename(&map)
}

/// Substitutes `vars[i] -> values[i]` in `poly`, simultaneously.
pub fn subst(poly: &Poly, vars: &[Var], values: &[Poly]) -> Poly {
    let map: HashMap<Var, Poly> = vars.iter().copied().zip(values.iter().cloned()).collect();
    poly.substitute(&map)
}

/// Asserts that two algebras of the same dimension have the same structure
/// constants `[a_i, a_j]` in corresponding bases.
pub fn assert_same_structure(got: &LieAlgebra, want: &LieAlgebra) {
    assert_eq!(got.dim(), want.dim());
    let n = got.dim();
    for i in 0..n {
        for j in 0..n {
            assert_eq!(
                got.bracket_basis(i, j),
                want.bracket_basis(i, j),
                "[{}, {}] differs",
                got.basis()[i],
                got.basis()[j]
            );
        }
    }
}

/// The rows of a printed table of fields (one field per row), as vector
/// fields on `state`.
pub fn printed_fields(printed: &Printed, state: &[&str]) -> Vec<VectorField> {
    printed
        .rows()
        .map(|row| {
            VectorField::parse(state, row)
                .unwrap_or_else(|e| panic!("{}: {row:?}: {e}", printed.label))
        })
        .collect()
}

/// The Lie closure of the rigid body's printed input fields
/// (vf_1st_real_pl_rb_2osc), (comm_camp_vec_rb_two_osc).
pub fn rigid_body_closure() -> Closure {
    lie_closure(&printed_fields(&paper::RB_FIELDS, &RB_STATE), 8)
        .expect("the rigid body's fields close")
}

/// The Lie closure of the chained form's printed input fields
/// (inp_vf_kin_car_with_feedb_new_cor), (comm_rels_Murr_Sas_lin).
pub fn car_closure() -> Closure {
    lie_closure(&printed_fields(&paper::CHAINED_FIELDS, &CAR_STATE), 8)
        .expect("the chained form closes")
}

/// Asserts `|got_i - want_i| <= rel * max(1, max_j |want_j|)` componentwise
/// ([`approx::abs_diff_eq`]), naming `what` on failure.
pub fn assert_close(got: &[f64], want: &[f64], rel: f64, what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: lengths");
    let scale = want.iter().fold(1.0f64, |m, w| m.max(w.abs()));
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            approx::abs_diff_eq!(g, w, epsilon = rel * scale),
            "{what}: component {i}: {g} vs {w} (got {got:?}, want {want:?})"
        );
    }
}

/// `|a - b| <= tol * (1 + |b|)` ([`approx::abs_diff_eq`] with a tolerance
/// relative to the expected value `b`).
pub fn close(a: f64, b: f64, tol: f64) -> bool {
    approx::abs_diff_eq!(a, b, epsilon = tol * (1.0 + b.abs()))
}
