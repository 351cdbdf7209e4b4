//! # lie-groups: Lie groups in coordinates of the first and second kind
//!
//! ## Start here
//!
//! | I want to … | start at … |
//! | --- | --- |
//! | choose coordinates of the first or second kind (and an order) | [`Coordinates`] |
//! | evaluate any group law: compose, inverse, exp, log, `Ad`, `R`, `L` | the trait [`GroupLaw`] |
//! | get the exact polynomial laws of a nilpotent group (dynamic) | [`ExactGroup`] (limit: [`ExactGroup::work_estimate`] against [`ExactGroup::MAX_WORK`], [`GroupError::WorkLimit`]) |
//! | derive them with progress reports and a cancel flag | [`ExactGroup::with_progress`] ([`lie_core::Progress`], [`GroupError::Interrupted`]) |
//! | read those laws as polynomials | [`ExactGroup::compose_law`], [`ExactGroup::inverse_law`], [`ExactGroup::adjoint_law`], [`ExactGroup::right_trivialized_law`], [`ExactGroup::left_trivialized_law`], [`ExactGroup::to_first_kind`], [`ExactGroup::from_first_kind`] |
//! | read the matrix laws by their non-zero entries (large groups), or check the dense ones' size first | [`ExactGroup::adjoint_columns`], [`ExactGroup::right_trivialized_columns`], [`ExactGroup::left_trivialized_columns`]; [`ExactGroup::check_dense_matrices`] against [`ExactGroup::MAX_DENSE_ENTRIES`] ([`GroupError::DenseLimit`]) |
//! | derive the matrix laws with progress reports and a cancel flag | [`ExactGroup::derive_matrices`], [`ExactGroup::derive_adjoint_and_right`] |
//! | evaluate the exact laws fast in `f64` | [`ExactGroup::compiled_compose`], [`ExactGroup::compile_in_x`] |
//! | a numeric group of any algebra through matrices (dynamic) | [`MatrixRepresentation`] ([`builtin`](MatrixRepresentation::builtin), [`exact`](MatrixRepresentation::exact), [`numeric`](MatrixRepresentation::numeric)), then [`NumericGroup::new`] |
//! | the matrix of a group element, or the coordinates of a matrix | [`NumericGroup::matrix`], [`NumericGroup::coordinates_of`] |
//! | the matrix logarithm near the identity | [`log_matrix`] |
//! | a typed group on `SVector<f64, N>` | the trait [`TypedLieGroup`], with [`TypedExactGroup<A, K>`](TypedExactGroup) (exact) and [`TypedNumericGroup<A, K>`](TypedNumericGroup) (numeric), `K` a [`Kind`]: [`FirstKind`] or [`SecondKind`] |
//! | the Baker–Campbell–Hausdorff series, or `sum_k c_k ad_x^k v` | [`BchSeries`], [`ad_series`], [`inv_factorial`]; `exp(t ad a_i) v` on sparse vectors: [`exp_ad_sparse`] |
//! | handle an error | [`GroupError`], with the reasons [`OrderDefect`], [`RepresentationDefect`], [`LogFailure`], [`NewtonFailure`] |
//! | check the group axioms for a group of my own (feature `testing`) | `testing` (the axiom suite and its proptest strategies) |
//!
//! The groups come on two axes: *exact* (polynomial laws of nilpotent
//! groups) or *numeric* (matrix groups, `f64`), and *dynamic* (coordinate
//! slices, any algebra at run time) or *typed* (`SVector<f64, N>`, the
//! algebra a type):
//!
//! | | dynamic ([`GroupLaw`]) | typed ([`TypedLieGroup`]) |
//! | --- | --- | --- |
//! | exact | [`ExactGroup`] (over `Rational` and `f64`) | [`TypedExactGroup<A, K>`](TypedExactGroup) |
//! | numeric | [`NumericGroup`] (over `f64`) | [`TypedNumericGroup<A, K>`](TypedNumericGroup) |
//!
//! Each typed group wraps its dynamic group ([`TypedLieGroup::dynamic`]);
//! every law is written once, in the dynamic group.
//!
//! ## The mathematics
//!
//! Section 2 of the paper works on a Lie group `G` with Lie algebra `g`;
//! Section 4 writes the groups `G_4` and `\bar G_4` of its examples in
//! canonical coordinates of the first kind,
//! `g = exp(a a_1 + b a_2 + c a_3 + d a_4)`, and of the second kind,
//! `g = exp(a a_1) exp(b a_2) exp(c a_3) exp(d a_4)`. This crate derives
//! those coordinates for any algebra:
//!
//! - [`ExactGroup`]: for every nilpotent algebra, the exact polynomial
//!   composition law, inverse, `Ad(g)`, the right- and left-trivialised
//!   derivatives `g' g^-1` and `g^-1 g'`, and the conversions between the
//!   kinds, in any order of the second kind that admits a polynomial chart
//!   (with a clear error naming an adapted order otherwise);
//! - [`BchSeries`]: the Baker–Campbell–Hausdorff series, computed in the
//!   free Lie algebra, never typed in;
//! - [`MatrixRepresentation`] and [`NumericGroup`]: numeric laws for any
//!   algebra through a faithful matrix representation (built in for `se2`,
//!   `so3`, `sl2`, `aff1`, `heisenberg`, the chained forms and the paper's
//!   algebras, checked against the brackets), with the matrix exponential of
//!   nalgebra and a logarithm near the identity.
//!
//! # Examples
//!
//! The adjoint representation of `G_4` in coordinates of the first kind,
//! (Adjoint_G_rb_two_oscil), with `(a, b, c, d) = (x1, x2, x3, x4)`, and
//! the same law evaluated exactly at a point:
//!
//! ```
//! use lie_groups::{Coordinates, ExactGroup, GroupLaw};
//! use lie_core::{catalogue, Poly, Rational};
//!
//! let group = ExactGroup::new(&catalogue::rigid_body(), Coordinates::First).unwrap();
//! let ad = group.adjoint_law();
//! let p = |s: &str| Poly::parse(s).unwrap();
//! assert_eq!(ad[2][0], p("-x2"));
//! assert_eq!(ad[3][0], p("-x2*(x1 + x2)/2 - x3"));
//! assert_eq!(ad[3][1], p("x1*(x1 + x2)/2 - x3"));
//! assert_eq!(ad[3][2], p("x1 + x2"));
//!
//! let q = |n: i64| Rational::from(n);
//! let at = group.adjoint(&[q(1), q(2), q(0), q(0)]).unwrap();
//! assert_eq!(at[(2, 0)], q(-2));
//! ```

mod bch;
mod coordinates;
mod error;
mod exact;
mod law;
mod numeric;
mod representation;
#[cfg(feature = "testing")]
pub mod testing;
mod typed;

pub use bch::{BchSeries, ad_series, exp_ad_sparse, inv_factorial};
pub use coordinates::Coordinates;
pub use error::{GroupError, LogFailure, NewtonFailure, OrderDefect, RepresentationDefect};
pub use exact::ExactGroup;
pub use law::GroupLaw;
pub use numeric::NumericGroup;
pub use representation::{MatrixRepresentation, log_matrix};
pub use typed::{FirstKind, Kind, SecondKind, TypedExactGroup, TypedLieGroup, TypedNumericGroup};
