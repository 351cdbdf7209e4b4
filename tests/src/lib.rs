//! # lie-tests: integration, property and paper-reproduction tests
//!
//! The tests live in `tests/tests/`: property tests of every law the
//! workspace relies on (proptest, bounded strategies, regression files in
//! `tests/proptest-regressions/`) and the reproduction of the paper's
//! printed formulas by derivation. This library target only carries the
//! README's code examples as doctests, so that they cannot rot.

#[cfg(doctest)]
#[doc = include_str!("../../README.md")]
pub struct ReadmeDoctests;
