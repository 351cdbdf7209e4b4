//! The group-axiom suite (feature `testing`): one generic check per axiom,
//! written once over [`GroupLaw`] (and over [`TypedLieGroup`] for the typed
//! groups), with the proptest strategies that feed it.
//!
//! For a Lie group in coordinates with algebra `g` the checks are:
//!
//! - identity: `x e = e x = x`, `e^-1 = e`, `exp 0 = e`, `log e = 0`,
//!   `Ad(e) = R(e) = L(e) = 1` ([`check_identity`]);
//! - inverse: `x x^-1 = x^-1 x = e`, `(x^-1)^-1 = x` ([`check_inverse`]);
//! - associativity: `(x y) z = x (y z)` ([`check_associativity`]);
//! - `Ad` a homomorphism into the automorphisms of `g`: `Ad(x y) = Ad(x)
//!   Ad(y)`, `Ad(x^-1) Ad(x) = 1`, `Ad(x)[u, v] = [Ad(x) u, Ad(x) v]`
//!   ([`check_adjoint_homomorphism`]), and `Ad(exp X) = exp(ad X)`
//!   ([`check_adjoint_is_exp_ad`]);
//! - one-parameter subgroups: `exp(sX) exp(tX) = exp((s+t)X)`, `exp(-X) =
//!   exp(X)^-1` ([`check_one_parameter`]);
//! - the first and second kinds round trip: `exp(log x) = x`, `log(exp v)
//!   = v` ([`check_kinds_round_trip`]);
//! - the trivialised derivatives: `R(x) = Ad(x) L(x)`
//!   ([`check_right_is_ad_left`]) and both against central differences of
//!   the law ([`check_trivialized_by_differences`]);
//! - two implementations of one group agree ([`check_same_law`]), and an
//!   exact law agrees with the matrices of a representation
//!   ([`check_matrix_law`]);
//! - for exact groups, the same axioms as polynomial identities
//!   ([`check_group_laws_symbolic`], [`check_kinds_round_trip_symbolic`],
//!   [`check_adjoint_symbolic`], [`check_trivialized_symbolic`]);
//! - for typed groups, the axioms through [`TypedLieGroup`]
//!   ([`check_typed_group`]) and two typed groups agreeing
//!   ([`check_typed_agree`]).
//!
//! The fixture [`heisenberg_non_adapted`] (with
//! [`heisenberg_non_adapted_representation`]) is a nilpotent algebra whose
//! basis has no adapted order: some second-kind charts have no polynomial
//! inverse.
//!
//! Exact scalars are compared with `==`, `f64` to a relative tolerance
//! (`approx::relative_eq!`). Each check returns a proptest
//! [`TestCaseError`] naming the group and the axiom; the symbolic checks
//! panic.
//!
//! # Examples
//!
//! ```
//! use lie_core::catalogue;
//! use lie_groups::testing::{Subject, check_associativity, check_inverse};
//! use lie_groups::{Coordinates, ExactGroup};
//!
//! let h = ExactGroup::new(&catalogue::heisenberg(), Coordinates::First).unwrap();
//! let exact = Subject::new("h(3)", &h, 0.0);
//! let q = |n: i64, d: i64| lie_core::Rational::new(n, d);
//! let (x, y, z) = ([q(1, 2), q(-1, 1), q(2, 3)], [q(1, 1), q(0, 1), q(1, 4)], [q(-2, 1), q(3, 1), q(0, 1)]);
//! check_associativity(&exact, &x, &y, &z).unwrap();
//! let numeric = Subject::new("h(3), f64", &h, 1e-12);
//! check_inverse(&numeric, &[0.5, -1.0, 2.0]).unwrap();
//! ```

mod axioms;
mod fixtures;
mod scalar;
mod strategies;
mod symbolic;
mod typed;

pub use axioms::{
    check_adjoint_homomorphism, check_adjoint_is_exp_ad, check_associativity, check_identity,
    check_inverse, check_kinds_round_trip, check_matrix_law, check_one_parameter,
    check_right_is_ad_left, check_same_law, check_trivialized_by_differences,
};
pub use fixtures::{heisenberg_non_adapted, heisenberg_non_adapted_representation};
pub use scalar::{Mat, TestScalar, mat_exp, mat_identity, mat_mul, mat_vec, rows};
pub use strategies::{config, rational, rational_point, real_point};
pub use symbolic::{
    check_adjoint_symbolic, check_group_laws_symbolic, check_kinds_round_trip_symbolic,
    check_trivialized_symbolic,
};
pub use typed::{check_typed_agree, check_typed_group};

#[cfg(doc)]
use crate::{GroupLaw, TypedLieGroup};
#[cfg(doc)]
use proptest::test_runner::TestCaseError;

/// A group under test: a label for the messages, the group, and the
/// tolerance of the comparisons (ignored by exact scalars).
#[derive(Clone, Copy, Debug)]
pub struct Subject<'a, G: ?Sized> {
    /// The name in failure messages.
    pub label: &'a str,
    /// The group.
    pub group: &'a G,
    /// The relative (and absolute) tolerance for `f64` comparisons.
    pub tol: f64,
}

impl<'a, G: ?Sized> Subject<'a, G> {
    /// A group under test.
    pub fn new(label: &'a str, group: &'a G, tol: f64) -> Self {
        Subject { label, group, tol }
    }
}
