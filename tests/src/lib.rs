//! # lie-tests: paper reproduction and cross-crate tests
//!
//! The tests live in `tests/tests/paper/` (one binary): the reproduction of the paper's
//! printed formulas by derivation (`paper_*`) and the tests that cross
//! crates (Wei–Norman beyond nilpotent algebras, the fast propagation
//! paths), with regression files in `tests/proptest-regressions/`. The
//! printed formulas themselves are the table [`lie_core::paper`]. This
//! library target carries what those suites share, and the README's code
//! examples as doctests, so that they cannot rot.
//!
//! ## Start here
//!
//! | I want to … | start at … |
//! |---|---|
//! | configure a property test (cases, regression file) | [`support::config`] |
//! | draw a point of the car's configuration space | [`support::car_point`] |
//! | parse polynomials and variables | [`support::p`], [`support::ps`], [`support::var`], [`support::vars`] |
//! | substitute or rename variables | [`support::subst`], [`support::rename`] |
//! | compare two algebras' structure constants | [`support::assert_same_structure`] |
//! | read a printed table of fields as vector fields | [`support::printed_fields`] |
//! | the rigid body and the chained car as Lie closures | [`support::rigid_body_closure`], [`support::car_closure`], [`support::RB_STATE`], [`support::CAR_STATE`] |
//! | compare floating-point results | [`support::assert_close`], [`support::close`] |
//!
//! # Examples
//!
//! ```
//! use lie_tests::support::{assert_same_structure, p, rigid_body_closure, subst, vars};
//!
//! let closure = rigid_body_closure();
//! assert_eq!(closure.fields.len(), 4); // g_4
//! assert_same_structure(&closure.algebra, &lie_core::catalogue::rigid_body());
//! let x = vars(&["x1", "x2"]);
//! assert_eq!(subst(&p("x1*x2"), &x, &[p("2"), p("x1")]), p("2*x1"));
//! ```

pub mod support;

#[cfg(doctest)]
#[doc = include_str!("../../README.md")]
pub struct ReadmeDoctests;
