//! Bad input to `lie-groups`, one test each: orders that are not
//! permutations, exact laws for non-nilpotent algebras, representations
//! that miss a bracket, logarithms outside their domain, and a basis with
//! no polynomial chart of the second kind; at the end, regression tests for
//! two library bugs found while writing the axiom suite (both fixed).

use lie_core::{Rational, So3Algebra, catalogue};
use lie_groups::testing::{heisenberg_non_adapted, heisenberg_non_adapted_representation};
use lie_groups::{
    Coordinates, ExactGroup, FirstKind, GroupError, GroupLaw, LogFailure, MatrixRepresentation,
    NumericGroup, OrderDefect, RepresentationDefect, TypedExactGroup, log_matrix,
};
use nalgebra::DMatrix;

fn q(n: i64) -> Rational {
    Rational::from(n)
}

fn unit(m: usize, i: usize, j: usize) -> Vec<Vec<Rational>> {
    let mut a = vec![vec![q(0); m]; m];
    a[i][j] = q(1);
    a
}

// ---------------------------------------------------------------------------
// Bad input, one test each
// ---------------------------------------------------------------------------

fn bad_order_reason(e: GroupError) -> OrderDefect {
    match e {
        GroupError::BadOrder { reason, .. } => reason,
        other => panic!("expected BadOrder, got {other:?}"),
    }
}

#[test]
fn order_with_a_repeated_name_is_rejected() {
    let g4 = catalogue::rigid_body();
    let e = Coordinates::second_from_names(&g4, &["a1", "a1", "a2", "a4"]).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("[a1,a1,a2,a4]") && msg.contains("a1,a2,a3,a4"),
        "{msg}"
    );
    let reason = bad_order_reason(e);
    assert_eq!(reason.to_string(), "a1 appears twice");
    assert_eq!(reason, OrderDefect::Repeated("a1".into()));
    let e = Coordinates::second_with_order(&g4, &[0, 1, 1, 3]).unwrap_err();
    assert_eq!(bad_order_reason(e), OrderDefect::Repeated("a2".into()));
}

#[test]
fn order_with_a_missing_name_is_rejected() {
    let g4 = catalogue::rigid_body();
    let e = Coordinates::second_from_names(&g4, &["a1", "a2", "a3"]).unwrap_err();
    let reason = bad_order_reason(e);
    assert_eq!(reason.to_string(), "missing a4");
    assert_eq!(reason, OrderDefect::Missing(vec!["a4".into()]));
    let e = Coordinates::second_with_order(&g4, &[3, 0]).unwrap_err();
    let reason = bad_order_reason(e);
    assert_eq!(reason.to_string(), "missing a2, a3");
    assert_eq!(reason, OrderDefect::Missing(vec!["a2".into(), "a3".into()]));
    let e = Coordinates::second_from_names(&g4, &[]).unwrap_err();
    let all = ["a1", "a2", "a3", "a4"].map(String::from).to_vec();
    assert_eq!(bad_order_reason(e), OrderDefect::Missing(all));
}

#[test]
fn order_with_an_unknown_name_is_rejected() {
    let g4 = catalogue::rigid_body();
    let e = Coordinates::second_from_names(&g4, &["a1", "a2", "a3", "a5"]).unwrap_err();
    let reason = bad_order_reason(e);
    assert_eq!(reason.to_string(), "'a5' is not a basis element");
    assert_eq!(reason, OrderDefect::Unknown("a5".into()));
    let e = Coordinates::second_with_order(&g4, &[0, 1, 2, 4]).unwrap_err();
    let reason = bad_order_reason(e);
    assert_eq!(reason.to_string(), "index 4 is out of range");
    assert_eq!(reason, OrderDefect::OutOfRange(4));
}

#[test]
fn exact_group_rejects_an_order_built_by_hand() {
    // `Coordinates::Second` can be written directly; ExactGroup validates it.
    let g4 = catalogue::rigid_body();
    for order in [vec![0, 1, 1, 3], vec![0, 1, 2], vec![0, 1, 2, 9]] {
        let e = ExactGroup::new(
            &g4,
            Coordinates::Second {
                order: order.clone(),
            },
        )
        .unwrap_err();
        assert!(matches!(e, GroupError::BadOrder { .. }), "{order:?}: {e:?}");
    }
}

#[test]
fn exact_laws_of_non_nilpotent_algebras_are_refused() {
    for name in ["sl2", "se2", "so3", "aff1"] {
        let g = catalogue::by_name(name).unwrap();
        for c in [Coordinates::First, Coordinates::second(g.dim())] {
            let e = ExactGroup::new(&g, c).unwrap_err();
            assert!(
                matches!(e, GroupError::NotNilpotent { .. }),
                "{name}: {e:?}"
            );
            let msg = e.to_string();
            assert!(msg.contains(name) && msg.contains("not nilpotent"), "{msg}");
            assert!(msg.contains("numeric laws are available"), "{msg}");
            assert!(
                msg.contains("MatrixRepresentation") && msg.contains("NumericGroup"),
                "{msg}"
            );
        }
    }
    let e = TypedExactGroup::<So3Algebra, FirstKind>::new().unwrap_err();
    assert!(matches!(e, GroupError::NotNilpotent { .. }), "{e:?}");
    assert!(e.to_string().contains("numeric laws are available"), "{e}");
}

/// `chained:4`'s matrices offered for `g4`: `[a1,a2] = a3` and
/// `[a1,a3] = a4` hold, `[a2,a3] = a4` does not (they commute).
fn chained_matrices_for_the_rigid_body() -> Vec<Vec<Vec<Rational>>> {
    let mut shift = vec![vec![q(0); 4]; 4];
    shift[1][0] = q(1);
    shift[2][1] = q(1);
    vec![shift, unit(4, 0, 3), unit(4, 1, 3), unit(4, 2, 3)]
}

#[test]
fn exact_representation_missing_a_bracket_is_rejected() {
    let g4 = catalogue::rigid_body();
    let e = MatrixRepresentation::exact(&g4, &chained_matrices_for_the_rigid_body()).unwrap_err();
    assert!(
        matches!(
            &e,
            GroupError::BadRepresentation {
                defect: RepresentationDefect::Bracket { i: 1, j: 2, value, .. }
            } if value == "a4"
        ),
        "{e:?}"
    );
    let msg = e.to_string();
    assert!(
        msg.contains("bracket [a2,a3]") && msg.contains("[A_2, A_3]") && msg.contains("a4"),
        "{msg}"
    );
    // The same matrices do represent the kinematic car.
    assert!(
        MatrixRepresentation::exact(
            &catalogue::kinematic_car(),
            &chained_matrices_for_the_rigid_body()
        )
        .is_ok()
    );
    // A wrong number of matrices.
    let e =
        MatrixRepresentation::exact(&g4, &chained_matrices_for_the_rigid_body()[..3]).unwrap_err();
    assert!(
        matches!(
            e,
            GroupError::BadRepresentation {
                defect: RepresentationDefect::Count { dim: 4, found: 3 }
            }
        ),
        "{e:?}"
    );
    assert!(e.to_string().contains("3 matrices"), "{e}");
}

#[test]
fn numeric_representation_missing_a_bracket_is_rejected() {
    let g4 = catalogue::rigid_body();
    let to_d = |a: &Vec<Vec<Rational>>| DMatrix::from_fn(4, 4, |i, j| a[i][j].to_f64());
    let gens: Vec<DMatrix<f64>> = chained_matrices_for_the_rigid_body()
        .iter()
        .map(to_d)
        .collect();
    let e = MatrixRepresentation::numeric(&g4, gens, 1e-12).unwrap_err();
    assert!(
        matches!(
            &e,
            GroupError::BadRepresentation {
                defect: RepresentationDefect::BracketMissed { i: 1, j: 2, .. }
            }
        ),
        "{e:?}"
    );
    let msg = e.to_string();
    assert!(
        msg.contains("bracket [a2,a3]") && msg.contains("misses a4"),
        "{msg}"
    );
    // A defect of 1e-6 in [a1,a2] of h(3): rejected at 1e-9, accepted at 1e-3.
    let h = catalogue::heisenberg();
    let e_ = |i: usize, j: usize, c: f64| {
        DMatrix::from_fn(3, 3, |r, s| if (r, s) == (i, j) { c } else { 0.0 })
    };
    let gens = vec![e_(0, 1, 1.0), e_(1, 2, 1.0), e_(0, 2, 1.0 + 1e-6)];
    let e = MatrixRepresentation::numeric(&h, gens.clone(), 1e-9).unwrap_err();
    assert!(
        matches!(
            &e,
            GroupError::BadRepresentation {
                defect: RepresentationDefect::BracketMissed { i: 0, j: 1, .. }
            }
        ),
        "{e:?}"
    );
    assert!(e.to_string().contains("bracket [a1,a2]"), "{e}");
    assert!(MatrixRepresentation::numeric(&h, gens, 1e-3).is_ok());
    let mut nan = vec![e_(0, 1, 1.0), e_(1, 2, 1.0), e_(0, 2, 1.0)];
    nan[0][(0, 0)] = f64::NAN;
    assert!(matches!(
        MatrixRepresentation::numeric(&h, nan, 1e-9),
        Err(GroupError::NotFinite { .. })
    ));
}

#[test]
fn log_of_a_rotation_by_pi_is_outside_the_domain() {
    let rot2 = DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, -1.0]);
    assert!(matches!(
        log_matrix(&rot2),
        Err(GroupError::LogDomain { .. })
    ));
    let rot3 = DMatrix::from_row_slice(3, 3, &[-1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0]);
    assert!(matches!(
        log_matrix(&rot3),
        Err(GroupError::LogDomain { .. })
    ));
    // ... and so3 has no coordinates for it, in either kind.
    let rep = MatrixRepresentation::builtin("so3").unwrap();
    for c in [Coordinates::First, Coordinates::second(3)] {
        let e = NumericGroup::new(rep.clone(), c)
            .coordinates_of(&rot3)
            .unwrap_err();
        assert!(matches!(e, GroupError::LogDomain { .. }), "{e:?}");
    }
    // Just inside the domain the logarithm works: rotation by 3 about a3.
    let (s, c) = 3.0f64.sin_cos();
    let rot = DMatrix::from_row_slice(3, 3, &[c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0]);
    let x = NumericGroup::new(rep, Coordinates::First)
        .coordinates_of(&rot)
        .unwrap();
    assert!(
        (x[0].abs() + x[1].abs()) < 1e-9 && (x[2] - 3.0).abs() < 1e-9,
        "{x:?}"
    );
}

#[test]
fn log_of_a_singular_matrix_is_outside_the_domain() {
    let singular = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 0.0]);
    assert!(matches!(
        log_matrix(&singular),
        Err(GroupError::LogDomain { .. })
    ));
    let zero = DMatrix::<f64>::zeros(3, 3);
    assert!(matches!(
        log_matrix(&zero),
        Err(GroupError::LogDomain { .. })
    ));
    let nan = DMatrix::from_element(2, 2, f64::NAN);
    assert!(matches!(
        log_matrix(&nan),
        Err(GroupError::NotFinite { .. })
    ));
}

#[test]
fn coordinates_of_a_matrix_outside_the_group_are_refused() {
    // diag(2, 1, 1) is not a rotation: its logarithm is not in so(3).
    let so3 = MatrixRepresentation::builtin("so3").unwrap();
    let stretch = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![2.0, 1.0, 1.0]));
    for c in [Coordinates::First, Coordinates::second(3)] {
        let e = NumericGroup::new(so3.clone(), c)
            .coordinates_of(&stretch)
            .unwrap_err();
        assert!(
            matches!(
                e,
                GroupError::LogDomain {
                    reason: LogFailure::NotInAlgebra { .. }
                }
            ),
            "{e:?}"
        );
        assert!(e.to_string().contains("not in the group"), "{e}");
    }
    // A unipotent matrix outside the Heisenberg group of the representation.
    let h = MatrixRepresentation::builtin("heisenberg").unwrap();
    let group = NumericGroup::new(h, Coordinates::second(3));
    let mut m = group.matrix(&[0.1, 0.2, 0.3]).unwrap();
    m[(2, 0)] += 0.5;
    let e = group.coordinates_of(&m).unwrap_err();
    assert!(matches!(e, GroupError::LogDomain { .. }), "{e:?}");
    // Wrong sizes and non-finite coordinates.
    assert!(matches!(
        group.compose(&[0.0; 2], &[0.0; 3]),
        Err(GroupError::Dimension { .. })
    ));
    assert!(matches!(
        group.matrix(&[f64::NAN, 0.0, 0.0]),
        Err(GroupError::NotFinite { .. })
    ));
    let exact = ExactGroup::new(&catalogue::heisenberg(), Coordinates::First).unwrap();
    assert!(matches!(
        exact.compose(&[q(0)], &vec![q(0); 3]),
        Err(GroupError::Dimension {
            what: "x",
            expected: 3,
            found: 1
        })
    ));
    assert!(matches!(
        MatrixRepresentation::builtin("free-nilpotent:2,3"),
        Err(GroupError::NoRepresentation { .. })
    ));
}

#[test]
fn second_kind_chart_without_polynomial_inverse_is_refused() {
    // h(3) in the basis b1 = a1, b2 = a2, b3 = a1 + a3: in basis order,
    // exp(x1 b1) exp(x2 b2) exp(x3 b3) = exp((x1 - x1 x2/2 + x2 x3/2 + x3) a1
    // + ...), whose inverse has 1/(1 - x2): no polynomial (or global) chart.
    let g = heisenberg_non_adapted();
    assert!(g.step().is_some(), "the algebra is nilpotent");
    assert_eq!(g.malcev_order(), None);
    for order in [vec![0, 1, 2], vec![2, 1, 0]] {
        let c = Coordinates::second_with_order(&g, &order).unwrap();
        let e = ExactGroup::new(&g, c).unwrap_err();
        let GroupError::NonPolynomialChart {
            order: o,
            suggestion,
        } = &e
        else {
            panic!("{order:?}: expected NonPolynomialChart, got {e:?}");
        };
        let names: Vec<&str> = order.iter().map(|&i| g.basis()[i].as_str()).collect();
        assert_eq!(o, &names.join(","));
        assert!(
            suggestion.contains("none exists for this basis"),
            "{suggestion}"
        );
        let msg = e.to_string();
        assert!(
            msg.contains("no polynomial inverse") && msg.contains("none exists for this basis"),
            "{msg}"
        );
    }
    // The chart really is as described: first-kind coordinates of
    // exp(x1 b1) exp(x2 b2) exp(x3 b3), through the matrices.
    let rep = heisenberg_non_adapted_representation();
    let second = NumericGroup::new(rep.clone(), Coordinates::second(3));
    let first = NumericGroup::new(rep, Coordinates::First);
    let x = [0.3, 0.7, -0.4];
    let tau = first.coordinates_of(&second.matrix(&x).unwrap()).unwrap();
    // In the basis b: a1 = b1, a2 = b2, a3 = b3 - b1. exp(x1 a1) exp(x2 a2)
    // exp(x3 (a1 + a3)) = exp((x1 + x3) a1 + x2 a2 + (x3 + x1 x2/2 - x2 x3/2) a3)
    // so tau = (x1 + x3 - (x3 + x1 x2/2 - x2 x3/2), x2, x3 + x1 x2/2 - x2 x3/2).
    let t3 = x[2] + x[0] * x[1] / 2.0 - x[1] * x[2] / 2.0;
    let expected = [x[0] + x[2] - t3, x[1], t3];
    assert!(
        approx::abs_diff_eq!(tau.as_slice(), expected.as_slice(), epsilon = 1e-12),
        "{tau:?} vs {expected:?}"
    );
}

// ---------------------------------------------------------------------------
// Regression tests for library bugs found while writing this suite (fixed).
// ---------------------------------------------------------------------------

/// `NumericGroup` used not to validate the order of the second kind (as
/// `ExactGroup::new` does): a repeated element silently gave a wrong
/// matrix, an index out of range panicked in `NumericGroup::matrix`. Now
/// every evaluation returns `GroupError::BadOrder`.
#[test]
fn numeric_group_rejects_an_order_that_is_not_a_permutation() {
    let rep = MatrixRepresentation::builtin("heisenberg").unwrap();
    for order in [vec![0, 0, 1], vec![0, 1, 7]] {
        let g = NumericGroup::new(
            rep.clone(),
            Coordinates::Second {
                order: order.clone(),
            },
        );
        let r = std::panic::catch_unwind(|| g.matrix(&[0.1, 0.2, 0.3]));
        match r {
            Err(_) => panic!("order {order:?}: NumericGroup::matrix panicked"),
            Ok(m) => assert!(
                matches!(m, Err(GroupError::BadOrder { .. })),
                "order {order:?}: expected GroupError::BadOrder, got {m:?}"
            ),
        }
    }
}

/// In SL(2), `exp(x1 a1) exp(x2 a2) exp(x3 a3) = U D L` has lower-right
/// entry `e^(x2/2) > 0`, so rotations by `pi/2` and by 2 (entries 0 and
/// `cos 2 < 0`) have a logarithm (eigenvalues `e^(+-i theta)`) but no
/// coordinates of the second kind. `coordinates_of` documents
/// `SecondKindNotFound` "when Newton's method fails"; it used to return
/// `LogDomain`, because a diverging Newton iterate's residual was fed to
/// the logarithm (fixed: that now reports `SecondKindNotFound`).
#[test]
fn outside_the_second_kind_chart_is_second_kind_not_found() {
    let rep = MatrixRepresentation::builtin("sl2").unwrap();
    let rotations = [
        DMatrix::from_row_slice(2, 2, &[0.0, -1.0, 1.0, 0.0]),
        DMatrix::from_row_slice(2, 2, &[2f64.cos(), -2f64.sin(), 2f64.sin(), 2f64.cos()]),
    ];
    for rot in &rotations {
        assert!(log_matrix(rot).is_ok(), "the rotation has a logarithm");
        let first = NumericGroup::new(rep.clone(), Coordinates::First);
        assert!(first.coordinates_of(rot).is_ok());
        let e = NumericGroup::new(rep.clone(), Coordinates::second(3))
            .coordinates_of(rot)
            .unwrap_err();
        assert!(
            matches!(e, GroupError::SecondKindNotFound { .. }),
            "{rot}: expected SecondKindNotFound, got {e:?}"
        );
    }
}

#[test]
fn ad_series_of_vectors_longer_than_the_dimension_is_an_error() {
    let h = catalogue::heisenberg();
    for (x, v, what) in [
        (vec![q(1); 4], vec![q(0); 3], "x of ad_series"),
        (vec![q(1); 3], vec![q(0); 5], "v of ad_series"),
    ] {
        let e = lie_groups::ad_series(&h, &x, &v, lie_groups::inv_factorial, 3).unwrap_err();
        assert!(
            matches!(&e, lie_core::Error::Dimension { expected: 3, got, .. } if *got == x.len().max(v.len())),
            "{e}"
        );
        assert!(e.to_string().contains(what), "{e}");
    }
    // Shorter vectors are padded with zeros: exp(ad a1) a2 = a2 + a3.
    let v =
        lie_groups::ad_series(&h, &[q(1)], &[q(0), q(1)], lie_groups::inv_factorial, 3).unwrap();
    assert_eq!(v, vec![q(0), q(1), q(1)]);
}

#[test]
fn exp_ad_sparse_of_an_index_out_of_range_is_an_index_error() {
    let h = catalogue::heisenberg();
    let e = lie_groups::exp_ad_sparse(&h, 7, &q(1), vec![(1, q(1))], 3).unwrap_err();
    assert!(
        matches!(e, lie_core::Error::BasisIndex { index: 7, dim: 3, what } if what.contains("index i")),
        "{e}"
    );
    assert!(!e.to_string().contains("sparse vector"), "{e}");
}
