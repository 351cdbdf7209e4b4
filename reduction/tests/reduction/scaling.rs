//! The reduction at the cost of its non-zero entries: a large abelian
//! reduction runs (in a debug build, in well under a second), and an
//! algebra past the group law's limit is refused before any work.

use std::collections::HashMap;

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
    // The sparse columns the reduction reads against the matrix laws
    // computed independently, densely, from the composition law C(x, y)
    // and the inverse (the charts are the identity to first order at e):
    // R_ij = dC_i/dx_j at y = x^-1 (g(x + s e_j) g(x)^-1), L_ij = dC_i/dy_j
    // at (x^-1, x) (g(x)^-1 g(x + s e_j)), and Ad = R D with D_mj =
    // dC_m/dy_j at y = 0 (g exp(s a_j) g^-1).
    for name in ["heisenberg", "rigid-body", "chained:6"] {
        let g = catalogue::by_name(name).unwrap();
        let n = g.dim();
        for coords in [Coordinates::First, Coordinates::second(n)] {
            let group = ExactGroup::new(&g, coords).unwrap();
            let (x, y) = (group.x_vars(), group.y_vars());
            let c = group.compose_law();
            let map = |pairs: Vec<(lie_core::Var, Poly)>| -> HashMap<lie_core::Var, Poly> {
                pairs.into_iter().collect()
            };
            let y_inv = map(y
                .iter()
                .copied()
                .zip(group.inverse_law().iter().cloned())
                .collect());
            let x_inv_y_x = map(x
                .iter()
                .copied()
                .zip(group.inverse_law().iter().cloned())
                .chain(y.iter().copied().zip(x.iter().map(|&v| Poly::var(v))))
                .collect());
            let y_zero = map(y.iter().map(|&v| (v, Poly::zero())).collect());
            let right: Vec<Vec<Poly>> = (0..n)
                .map(|i| {
                    (0..n)
                        .map(|j| c[i].derivative(x[j]).substitute(&y_inv))
                        .collect()
                })
                .collect();
            let left: Vec<Vec<Poly>> = (0..n)
                .map(|i| {
                    (0..n)
                        .map(|j| c[i].derivative(y[j]).substitute(&x_inv_y_x))
                        .collect()
                })
                .collect();
            let d: Vec<Vec<Poly>> = (0..n)
                .map(|m| {
                    (0..n)
                        .map(|j| c[m].derivative(y[j]).substitute(&y_zero))
                        .collect()
                })
                .collect();
            let adjoint: Vec<Vec<Poly>> = (0..n)
                .map(|i| {
                    (0..n)
                        .map(|j| {
                            (0..n).fold(Poly::zero(), |acc, m| &acc + &(&right[i][m] * &d[m][j]))
                        })
                        .collect()
                })
                .collect();
            for (what, cols, dense) in [
                ("Ad", group.adjoint_columns(), &adjoint),
                ("R", group.right_trivialized_columns(), &right),
                ("L", group.left_trivialized_columns(), &left),
            ] {
                for (j, col) in cols.iter().enumerate() {
                    let want: Vec<(usize, Poly)> = (0..n)
                        .filter(|&i| !dense[i][j].is_zero())
                        .map(|i| (i, dense[i][j].clone()))
                        .collect();
                    assert_eq!(col, &want, "{name} {what}, column {j}");
                }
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
