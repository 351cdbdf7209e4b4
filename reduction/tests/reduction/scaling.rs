//! The reduction at the cost of its non-zero entries: a large abelian
//! reduction runs (in a debug build, in well under a second), and an
//! algebra past the group law's limit is refused before any work.

use lie_core::{LieAlgebra, Poly, catalogue};
use lie_groups::{Coordinates, ExactGroup};
use lie_reduction::Reduction;

fn abelian(n: usize) -> LieAlgebra {
    let names: Vec<String> = (1..=n).map(|i| format!("a{i}")).collect();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    LieAlgebra::builder("abelian", &refs).build().unwrap()
}

#[test]
fn a_large_abelian_reduction_runs() {
    // Dimension 2000, by one element and by half of the basis, in both
    // kinds: y_k' = -b_(complement k) and z_m' = -b_(subgroup m).
    let n = 2000;
    let g = abelian(n);
    let half: Vec<usize> = (0..n).step_by(2).collect();
    for (sub, coords) in [
        (vec![0], Coordinates::First),
        (half, Coordinates::second(n)),
    ] {
        let r = Reduction::builder(&g)
            .subgroup(&sub[..])
            .coordinates(coords)
            .build()
            .unwrap();
        let b = r.b_vars();
        let q = r.quotient();
        assert_eq!(r.quotient_system().len(), n - sub.len());
        for (k, &i) in q.complement().iter().enumerate() {
            assert_eq!(r.quotient_system()[k], -&Poly::var(b[i]));
        }
        for (m, &i) in q.subgroup().iter().enumerate() {
            assert_eq!(r.subgroup_system()[m], -&Poly::var(b[i]));
        }
    }
}

#[test]
fn the_sparse_laws_are_the_dense_ones() {
    // The sparse columns the reduction reads are the dense matrices'
    // non-zero entries, in both kinds.
    for coords in [Coordinates::First, Coordinates::second(6)] {
        let group = ExactGroup::new(&catalogue::chained(6).unwrap(), coords).unwrap();
        for (cols, dense) in [
            (group.adjoint_columns(), group.adjoint_law()),
            (
                group.right_trivialized_columns(),
                group.right_trivialized_law(),
            ),
            (
                group.left_trivialized_columns(),
                group.left_trivialized_law(),
            ),
        ] {
            for (j, col) in cols.iter().enumerate() {
                let from_dense: Vec<(usize, Poly)> = (0..6)
                    .filter(|&i| !dense[i][j].is_zero())
                    .map(|i| (i, dense[i][j].clone()))
                    .collect();
                assert_eq!(col, &from_dense);
            }
        }
    }
}

#[test]
fn past_the_group_law_limit_the_reduction_is_refused_before_the_work() {
    // chained:16 is just over ExactGroup::MAX_WORK (chained:15 just under,
    // checked by the group law's own test): the error names the limit and
    // what to do instead, at once.
    let g = catalogue::chained(16).unwrap();
    let e = Reduction::builder(&g)
        .subgroup(&["a16"])
        .build()
        .unwrap_err();
    let m = e.to_string();
    assert!(m.contains("limit") && m.contains("numeric group"), "{m}");
    assert!(m.contains(&ExactGroup::MAX_WORK.to_string()), "{m}");
}
