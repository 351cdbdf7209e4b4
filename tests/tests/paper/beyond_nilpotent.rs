//! Wei–Norman beyond nilpotent algebras, integrated by quadratures.
//!
//! - For constant controls, the closed-form Wei–Norman solution of `se2`
//!   and `aff1` (every order in which it is integrable by quadratures),
//!   multiplied out in the matrix representation, equals the
//!   matrix-exponential solution `g(t) = exp(-t sum_a b_a A_a)` of the
//!   linear equation on the group (`g' g^-1 = -B`, `g(0) = e`).
//! - The unicycle's action of `SE(2)` satisfies the action axioms with the
//!   group law of `se2` in coordinates of the second kind, its fundamental
//!   fields are the unicycle's fields, and `[X_a, X_b] = X_[a,b]`.
//! - The unicycle solved by Wei–Norman agrees with its arcs (the classical
//!   closed form) and with direct integration.

use proptest::prelude::*;

use lie_core::catalogue;
use lie_groups::{Coordinates, GroupLaw, MatrixRepresentation, NumericGroup};
use lie_homogeneous::{check_axioms_at, fundamental_field_at};
use lie_reduction::ClosedFormWeiNorman;
use lie_systems::{
    ClosedForm, ControlSystem, Controls, Method, SimOptions, Unicycle, UnicycleAction, simulate,
    wrap_angle,
};

fn wn_matches_expm(name: &str, order: &[usize], b: &[f64], t: f64) -> Result<(), TestCaseError> {
    let g = catalogue::by_name(name).unwrap();
    let cf = ClosedFormWeiNorman::builder(&g)
        .order(order)
        .build()
        .unwrap();
    prop_assert!(cf.quadratures(), "{name} {order:?}");
    let v = cf.propagate_constant(&vec![0.0; g.dim()], b, t).unwrap();
    let rep = MatrixRepresentation::builtin(name).unwrap();
    let second = NumericGroup::new(
        rep.clone(),
        Coordinates::Second {
            order: order.to_vec(),
        },
    );
    let first = NumericGroup::new(rep, Coordinates::First);
    let w: Vec<f64> = v.iter().map(|x| -x).collect();
    let product = second.matrix(&w).unwrap();
    let tb: Vec<f64> = b.iter().map(|x| -t * x).collect();
    let expm = first.matrix(&tb).unwrap();
    let d = (&product - &expm).amax();
    prop_assert!(
        d < 1e-12 * (1.0 + expm.amax()),
        "{name} {order:?} b = {b:?} t = {t}: defect {d:e}"
    );
    Ok(())
}

proptest! {
    #![proptest_config(lie_tests::support::config(64))]

    /// Every closed form against the numeric right-hand side
    /// `M(v)^-1 b` (matrix exponentials of `ad`) at random points, in the
    /// basis order and its reverse.
    #[test]
    fn closed_forms_equal_the_numeric_right_hand_side(
        v in proptest::collection::vec(-1.2f64..1.2, 3),
        b in proptest::collection::vec(-2.0f64..2.0, 3),
    ) {
        for name in ["se2", "so3", "sl2", "aff1"] {
            let g = catalogue::by_name(name).unwrap();
            let n = g.dim();
            for order in [(0..n).collect::<Vec<_>>(), (0..n).rev().collect()] {
                let cf = ClosedFormWeiNorman::builder(&g).order(&order).build().unwrap();
                let num = lie_reduction::NumericWeiNorman::builder(&g).order(&order).build().unwrap();
                let (v, b) = (&v[..n], &b[..n]);
                match (cf.eval(v, b), num.rhs(v, b)) {
                    (Some(a), Some(e)) => {
                        for (x, y) in a.iter().zip(&e) {
                            prop_assert!(
                                lie_tests::support::close(*x, *y, 1e-10),
                                "{name} {order:?} at v = {v:?}: {a:?} vs {e:?}"
                            );
                        }
                    }
                    // Both see the chart's singularity.
                    (None, None) => {}
                    (a, e) => prop_assert!(false, "{name} {order:?} at {v:?}: {a:?} vs {e:?}"),
                }
            }
        }
    }

    #[test]
    fn se2_wei_norman_equals_the_matrix_exponential(
        b in proptest::collection::vec(-2.0f64..2.0, 3),
        t in 0.0f64..3.0,
        rest in proptest::bool::ANY,
    ) {
        // A vanishing rotation rate is the limit the Taylor branch serves.
        let mut b = b;
        if rest {
            b[0] *= 1e-9;
        }
        for order in [[0, 1, 2], [0, 2, 1]] {
            wn_matches_expm("se2", &order, &b, t)?;
        }
    }

    #[test]
    fn aff1_wei_norman_equals_the_matrix_exponential(
        b in proptest::collection::vec(-2.0f64..2.0, 2),
        t in 0.0f64..2.0,
    ) {
        for order in [[0, 1], [1, 0]] {
            wn_matches_expm("aff1", &order, &b, t)?;
        }
    }

    #[test]
    fn unicycle_wei_norman_equals_its_arcs_and_direct_integration(
        x0 in proptest::collection::vec(-2.0f64..2.0, 3),
        pieces in proptest::collection::vec((0.05f64..1.5, -2.0f64..2.0, -3.0f64..3.0), 1..5),
    ) {
        let controls = Controls::constant(
            &pieces.iter().map(|&(d, v, w)| (d, vec![v, w])).collect::<Vec<_>>(),
        ).unwrap();
        let exact = simulate(&Unicycle, &x0, &controls, &SimOptions::new(Method::Exact)).unwrap();
        // The arcs: theta(s) = theta0 + omega s, and the chord of length
        // v s sinc(omega s / 2) at the mean heading.
        let mut x = x0.clone();
        for &(s, v, w) in &pieces {
            let half = w * s / 2.0;
            let sinc = if half.abs() < 1e-8 { 1.0 } else { half.sin() / half };
            let mid = x[2] + half;
            x = vec![x[0] + v * s * sinc * mid.cos(), x[1] + v * s * sinc * mid.sin(), x[2] + w * s];
        }
        Unicycle.domain().normalise(&mut x);
        let f = exact.final_state();
        for i in 0..3 {
            let e = if i == 2 { wrap_angle(f[i] - x[i]) } else { f[i] - x[i] };
            prop_assert!(e.abs() < 1e-12, "exact {f:?} vs arcs {x:?}");
        }
        let o = SimOptions::new(Method::Direct).tolerances(1e-12, 1e-13).unwrap();
        let d = simulate(&Unicycle, &x0, &controls, &o).unwrap();
        let g = d.final_state();
        for i in 0..3 {
            let e = if i == 2 { wrap_angle(f[i] - g[i]) } else { f[i] - g[i] };
            prop_assert!(e.abs() < 1e-9, "exact {f:?} vs direct {g:?}");
        }
    }
}

#[test]
fn the_unicycle_action_is_an_action_with_the_unicycle_fields() {
    let rep = MatrixRepresentation::builtin("se2").unwrap();
    let group = NumericGroup::new(
        rep,
        Coordinates::Second {
            order: vec![0, 1, 2],
        },
    );
    let samples: Vec<(Vec<f64>, Vec<f64>, Vec<f64>)> = (0..12)
        .map(|k| {
            let s = k as f64;
            (
                vec![0.15 * s - 0.8, 0.7 - 0.2 * s, 0.1 * s],
                vec![-0.4 + 0.15 * s, 0.9 - 0.1 * s, 0.5 - 0.05 * s],
                vec![0.2 * s, -0.3 * s, 1.0 - 0.3 * s],
            )
        })
        .collect();
    // Rotation angles stay below pi in sum: the group's logarithm (behind
    // `compose`) returns the angle modulo 2 pi.
    check_axioms_at(
        &UnicycleAction,
        |g, h| group.compose(g, h).unwrap(),
        &samples,
        1e-10,
    )
    .unwrap();
    // X_1 = d_theta (input omega), X_2 = (cos, sin, 0) (input v).
    for (_, _, x) in &samples {
        for (a, u) in [(0, [0.0, 1.0]), (1, [1.0, 0.0])] {
            let field = fundamental_field_at(&UnicycleAction, a, x).unwrap();
            let mut dx = [0.0; 3];
            Unicycle.rhs(x, &u, &mut dx).unwrap();
            for i in 0..3 {
                assert!((field[i] - dx[i]).abs() < 1e-15, "X_{} at {x:?}", a + 1);
            }
        }
    }
    // [X_a, X_b] = X_[a,b], with [X,Y]^i = X^j d_j Y^i - Y^j d_j X^i by
    // central differences.
    let g = catalogue::se2();
    let field = |a: usize, x: &[f64]| fundamental_field_at(&UnicycleAction, a, x).unwrap();
    let derivative = |a: usize, x: &[f64], along: &[f64]| -> Vec<f64> {
        let h = 1e-6;
        let p: Vec<f64> = x.iter().zip(along).map(|(xi, d)| xi + h * d).collect();
        let m: Vec<f64> = x.iter().zip(along).map(|(xi, d)| xi - h * d).collect();
        let (fp, fm) = (field(a, &p), field(a, &m));
        fp.iter()
            .zip(&fm)
            .map(|(u, w)| (u - w) / (2.0 * h))
            .collect()
    };
    for (_, _, x) in &samples {
        for a in 0..3 {
            for b in 0..3 {
                let (xa, xb) = (field(a, x), field(b, x));
                let lhs: Vec<f64> = derivative(b, x, &xa)
                    .iter()
                    .zip(derivative(a, x, &xb))
                    .map(|(u, w)| u - w)
                    .collect();
                let c = g.bracket_basis(a, b);
                let mut rhs = [0.0; 3];
                for (k, ck) in c.iter().enumerate() {
                    let xk = field(k, x);
                    for i in 0..3 {
                        rhs[i] += ck.to_f64() * xk[i];
                    }
                }
                for i in 0..3 {
                    assert!(
                        (lhs[i] - rhs[i]).abs() < 1e-8,
                        "[X_{}, X_{}] at {x:?}: {lhs:?} vs {rhs:?}",
                        a + 1,
                        b + 1
                    );
                }
            }
        }
    }
}

/// Found in review: controls with no segments are an error, not a panic
/// (they cannot be built, so the unicycle never sees them).
#[test]
fn the_unicycle_rejects_empty_controls() {
    assert!(Controls::new(Vec::new(), None).is_err());
    let c = Controls::constant(&[(1.0, vec![0.0, 0.0])]).unwrap();
    assert!(Unicycle.states(&[0.0; 3], &c, &[0.0]).is_ok());
}
