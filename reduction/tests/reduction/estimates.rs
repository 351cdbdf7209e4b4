//! The work estimates are upper bounds of the work they stand for: the
//! exact propagator's [`Propagator::work_estimate`], computed before any
//! derivation, bounds the terms of the closed form it derives, for the
//! catalogue's nilpotent algebras, random inputs and control degrees, and
//! equals it where only powers merge.

use lie_core::catalogue;
use lie_reduction::{Propagator, WeiNorman};
use proptest::prelude::*;

const ALGEBRAS: [&str; 6] = [
    "heisenberg",
    "rigid-body",
    "kinematic-car",
    "chained:5",
    "chained:6",
    "free-nilpotent:2,3",
];

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn the_propagator_estimate_bounds_its_closed_form(
        which in 0..ALGEBRAS.len(),
        inputs in proptest::collection::vec(any::<bool>(), 6),
        degree in 0usize..4,
    ) {
        let g = catalogue::by_name(ALGEBRAS[which]).unwrap();
        let mut chosen: Vec<usize> = (0..g.dim()).filter(|&i| inputs[i % inputs.len()]).collect();
        if chosen.is_empty() {
            chosen.push(0);
        }
        let wn = WeiNorman::builder(&g).inputs(&chosen[..]).build().unwrap();
        let Ok(estimate) = Propagator::work_estimate(&wn, degree) else {
            // No order of integration: new fails the same way.
            prop_assert!(Propagator::new(&wn, degree).is_err());
            return Ok(());
        };
        let p = Propagator::new(&wn, degree).unwrap();
        let terms: u64 = p.closed_form().iter().map(|v| v.n_terms() as u64).sum();
        prop_assert!(terms <= estimate, "{}: {terms} terms, estimate {estimate}", ALGEBRAS[which]);
        // Each coordinate is at least its start value: the bound is not
        // vacuous.
        prop_assert!(estimate >= g.dim() as u64);
    }
}

/// The bound is exact where nothing merges but powers (Heisenberg and the
/// chained forms from their chained inputs): a vacuous bound fails here.
#[test]
fn the_propagator_estimate_is_exact_on_heisenberg_and_chained_forms() {
    for name in ["heisenberg", "chained:4", "chained:6"] {
        let g = catalogue::by_name(name).unwrap();
        let wn = WeiNorman::builder(&g).inputs(&[0, 1]).build().unwrap();
        for degree in 0..4 {
            let p = Propagator::new(&wn, degree).unwrap();
            let terms: u64 = p.closed_form().iter().map(|v| v.n_terms() as u64).sum();
            assert_eq!(
                Propagator::work_estimate(&wn, degree).unwrap(),
                terms,
                "{name} at degree {degree}"
            );
        }
    }
}
