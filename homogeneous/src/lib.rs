//! # lie-homogeneous: actions, vector fields, Lie closure, quotients
//!
//! Section 2 of the paper: a Lie system on a homogeneous space `M` of `G`
//! is `x' = sum_a b_a(t) X_a(x)` with `X_a(x) = d/dt Phi(exp(-t a_a), x)`
//! at `t = 0` the fundamental vector fields of a left action `Phi`; with
//! the bracket `[X,Y]^i = X^j d_j Y^i - Y^j d_j X^i` they satisfy
//! `[X_a, X_b] = X_[a_a, a_b]`. Conversely, complete fields closing on a
//! finite-dimensional Lie algebra are the fundamental fields of the action
//! obtained by integrating and composing their flows (as the paper does for
//! (accion_rb_two_oscil_coord_can_2nd_class) and for the car). A subgroup
//! `H` gives the homogeneous space `G/H` with a section `g_1(y)` and the
//! factorisation `g = g_1(y) h(z)`.
//!
//! ## Start here
//!
//! | I want to … | start at … |
//! |---|---|
//! | write vector fields (polynomial, or with `sin`, `cos`, `tan`, `sec`, `exp` and quotients), bracket, apply and evaluate them | [`VectorField`], [`VectorField::bracket`], [`VectorField::eval_dual`], [`VectorField::polynomials`] |
//! | test constant-coefficient linear dependence of fields, exactly | [`FieldSpan`] |
//! | find the Lie algebra that input fields close on | [`lie_closure`] → [`Closure`] |
//! | the same with progress reports and a cancel flag | [`lie_closure_with`] ([`lie_core::Progress`], [`HomogeneousError::Interrupted`]) |
//! | is a drift-free system controllable: the flag, its growth vector, the rank at a point | [`controllability`] → [`Controllability`], [`FlagBracket`] (limit [`MAX_FLAG_BRACKETS`]) |
//! | write an action by formulas, check its axioms, get its fundamental fields | [`PolynomialAction`] ([`PolynomialAction::fundamental_fields_sparse`] by their non-zero components, [`PolynomialAction::fundamental_field_strings`] written from them) |
//! | any smooth action, its fields by automatic differentiation | [`Action`], [`fundamental_field_at`], [`check_axioms_at`] |
//! | recover the action from the fields (flows composed) | [`action_from_fields`], [`flow`], [`group_coordinate_names`] |
//! | the quotient `G/H`, its section and induced action | [`Quotient`] |
//! | the same with progress reports and a cancel flag | [`Quotient::with_progress`] |
//! | handle errors | [`HomogeneousError`], [`Axiom`] |
//!
//! # Examples
//!
//! From the rigid body's input fields to the paper's action on
//! `R^2 x S^1`:
//!
//! ```
//! use lie_homogeneous::{action_from_fields, lie_closure, VectorField};
//! use lie_groups::Coordinates;
//! use lie_core::Poly;
//!
//! let s = ["x1", "x2", "theta"];
//! let x1 = VectorField::parse(&s, &["1", "0", "-x2^2"]).unwrap();
//! let x2 = VectorField::parse(&s, &["0", "1", "x1^2"]).unwrap();
//! let closure = lie_closure(&[x1, x2], 8).unwrap();
//! assert_eq!(closure.fields[3].to_string(), "2*d_theta");
//! let phi = action_from_fields(&closure.fields, &closure.algebra, Coordinates::second(4)).unwrap();
//! // (a, b, c, d) = (g1, g2, g3, g4):
//! let expected = Poly::parse("theta + g1*x2^2 - g2*x1^2 - 2*(g1*g2 + g3)*x2 - 2*g3*x1 + g1*g2^2 - 2*g4").unwrap();
//! assert_eq!(phi.formulas()[2], expected);
//! ```

mod action;
mod closure;
mod controllability;
mod error;
mod flows;
mod quotient;
mod span;
mod vector_field;

pub use action::{Action, PolynomialAction, check_axioms_at, fundamental_field_at};
pub use closure::{Closure, lie_closure, lie_closure_with};
pub use controllability::{Controllability, FlagBracket, MAX_FLAG_BRACKETS, controllability};
pub use error::{Axiom, HomogeneousError};
pub use flows::{action_from_fields, flow, group_coordinate_names};
pub use quotient::Quotient;
pub use span::FieldSpan;
pub use vector_field::VectorField;
