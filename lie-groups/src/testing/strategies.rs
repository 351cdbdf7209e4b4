//! The proptest configuration and strategies of the suite (bounded ranges).

use lie_core::Rational;
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

/// The proptest configuration of the suite: `cases` cases, failures
/// persisted to `regressions` (a path, e.g. under the calling crate's
/// `proptest-regressions/`).
pub fn config(cases: u32, regressions: &'static str) -> ProptestConfig {
    ProptestConfig {
        cases,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(regressions))),
        ..ProptestConfig::default()
    }
}

/// Rationals in `[-2, 2]` with denominators up to 4.
pub fn rational() -> impl Strategy<Value = Rational> {
    (1i64..=4).prop_flat_map(|d| (-2 * d..=2 * d).prop_map(move |n| Rational::new(n, d)))
}

/// Points of `dim` rational coordinates drawn by [`rational`].
pub fn rational_point(dim: usize) -> impl Strategy<Value = Vec<Rational>> {
    prop::collection::vec(rational(), dim)
}

/// Points of `[-r, r]^dim`.
pub fn real_point(dim: usize, r: f64) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-r..=r, dim)
}
