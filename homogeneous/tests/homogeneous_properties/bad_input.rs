//! Bad input.

use super::*;

#[test]
fn field_of_the_wrong_length() {
    let e = VectorField::parse(&["x1", "x2", "theta"], &["1", "0"]).unwrap_err();
    match &e {
        HomogeneousError::FieldLength {
            expected,
            got,
            state,
            ..
        } => {
            assert_eq!((*expected, *got), (3, 2));
            assert_eq!(state, "x1, x2, theta");
        }
        other => panic!("unexpected {other}"),
    }
    assert!(
        e.to_string()
            .contains("has 2 components but the state has 3"),
        "{e}"
    );
    let vars = state(2);
    let e = VectorField::new(&vars, vec![Poly::one()]).unwrap_err();
    assert!(
        matches!(
            e,
            HomogeneousError::FieldLength {
                expected: 2,
                got: 1,
                ..
            }
        ),
        "{e}"
    );
    // Evaluation at a point of the wrong length.
    let f = VectorField::parse(&["x", "y"], &["1", "x"]).unwrap();
    assert!(matches!(
        f.eval(&[1.0]),
        Err(HomogeneousError::Dimension {
            expected: 2,
            got: 1,
            ..
        })
    ));
}

#[test]
fn names_not_in_the_state() {
    let e = VectorField::parse(&["x", "y"], &["1", "x*z"]).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains('z'), "{msg}");
    assert!(msg.contains("component 2"), "{msg}");
    let vars = vec![Var::new("x"), Var::new("y")];
    let e = VectorField::new(&vars, vec![Poly::one(), Poly::parse("x*w").unwrap()]).unwrap_err();
    match &e {
        HomogeneousError::UnknownName {
            component,
            name,
            state,
            ..
        } => {
            assert_eq!(*component, 2);
            assert_eq!(name, "w");
            assert_eq!(state, "x, y");
        }
        other => panic!("unexpected {other}"),
    }
    // Fields on different states are not bracketed or combined.
    let a = VectorField::parse(&["x"], &["1"]).unwrap();
    let b = VectorField::parse(&["y"], &["1"]).unwrap();
    assert!(matches!(
        a.bracket(&b),
        Err(HomogeneousError::StateMismatch { .. })
    ));
    assert!(matches!(
        lie_closure(&[a, b], 4),
        Err(HomogeneousError::StateMismatch { .. })
    ));
}

#[test]
fn fields_that_do_not_close() {
    let s = ["x", "y"];
    let a = VectorField::parse(&s, &["y", "0"]).unwrap();
    let b = VectorField::parse(&s, &["0", "x^2"]).unwrap();
    // With room for the inputs only, the first bracket is the culprit.
    match lie_closure(&[a.clone(), b.clone()], 2).unwrap_err() {
        HomogeneousError::NotClosed {
            bound,
            bracket: br,
            field,
            dim,
        } => {
            assert_eq!((bound, dim), (2, 2));
            assert_eq!(br, "[X1,X2]");
            assert_eq!(field, bracket(&a, &b).to_string());
        }
        other => panic!("unexpected {other}"),
    }
    for bound in 3..=8 {
        let e = lie_closure(&[a.clone(), b.clone()], bound).unwrap_err();
        let msg = e.to_string();
        match e {
            HomogeneousError::NotClosed {
                bound: got,
                bracket: br,
                dim,
                ..
            } => {
                assert_eq!(got, bound);
                assert_eq!(dim, bound);
                let inner = br
                    .strip_prefix("[X")
                    .and_then(|r| r.strip_suffix(']'))
                    .expect("[Xi,Xk]");
                let (i, k) = inner.split_once(",X").expect("[Xi,Xk]");
                let (i, k): (usize, usize) = (i.parse().unwrap(), k.parse().unwrap());
                assert!(1 <= i && i < k && k <= bound, "{br}");
                assert!(msg.contains(&br) && msg.contains("do not close"), "{msg}");
            }
            other => panic!("unexpected {other}"),
        }
    }
}

#[test]
fn dependent_inputs() {
    let s = ["x", "y", "z"];
    let x1 = VectorField::parse(&s, &["1", "0", "-y"]).unwrap();
    let x2 = VectorField::parse(&s, &["0", "1", "x"]).unwrap();
    let x3 = add(&x1, &x2.scale(&q(2)));
    match lie_closure(&[x1.clone(), x2.clone(), x3], 8).unwrap_err() {
        HomogeneousError::DependentInputs { index, combination } => {
            assert_eq!(index, 3);
            assert_eq!(combination, "X3 = X1 + 2*X2");
        }
        other => panic!("unexpected {other}"),
    }
    let e = lie_closure(&[x1.clone(), x1.scale(&Rational::new(-1, 2))], 8).unwrap_err();
    assert!(
        e.to_string().contains("X2 = -1/2*X1") || e.to_string().contains("X2 = -X1/2"),
        "{e}"
    );
    assert!(matches!(
        lie_closure(&[], 8),
        Err(HomogeneousError::NoFields)
    ));
}

#[test]
fn not_a_subalgebra() {
    let g4 = catalogue::rigid_body();
    let e = Quotient::new(&g4, &[0, 1], Coordinates::First).unwrap_err();
    match &e {
        HomogeneousError::Core(lie_core::Error::NotSubalgebra { left, right, value }) => {
            assert_eq!(
                (left.as_str(), right.as_str(), value.as_str()),
                ("a1", "a2", "a3")
            );
        }
        other => panic!("unexpected {other}"),
    }
    assert!(e.to_string().contains("not a subalgebra"), "{e}");
    // <a1, a3> is not one either ([a1,a3] = a4); <a3, a4> and <a4> are.
    assert!(Quotient::new(&g4, &[0, 2], Coordinates::second(4)).is_err());
    assert!(Quotient::new(&g4, &[2, 3], Coordinates::second(4)).is_ok());
    // Empty, full, out of range.
    for sub in [&[][..], &[0, 1, 2, 3][..], &[7][..]] {
        assert!(
            matches!(
                Quotient::new(&g4, sub, Coordinates::First),
                Err(HomogeneousError::Dimension { .. })
            ),
            "{sub:?}"
        );
    }
}

const RB_ACTION: [&str; 3] = [
    "x1 - a",
    "x2 - b",
    "theta + a*x2^2 - b*x1^2 - 2*(a*b + c)*x2 - 2*c*x1 + a*b^2 - 2*d",
];

#[test]
fn an_action_that_fails_the_axioms() {
    let group = ExactGroup::new(&catalogue::rigid_body(), Coordinates::second(4)).unwrap();
    let s = ["x1", "x2", "theta"];
    let abcd = ["a", "b", "c", "d"];
    // The right formula is accepted ...
    PolynomialAction::parse(group.clone(), &s, &abcd, &RB_ACTION).unwrap();
    // ... the one without the a b^2 term is not.
    let wrong = [
        RB_ACTION[0],
        RB_ACTION[1],
        "theta + a*x2^2 - b*x1^2 - 2*(a*b + c)*x2 - 2*c*x1 - 2*d",
    ];
    match PolynomialAction::parse(group.clone(), &s, &abcd, &wrong).unwrap_err() {
        HomogeneousError::ActionAxiom { axiom, detail } => {
            assert_eq!(axiom, Axiom::Composition);
            assert!(detail.contains("component 3"), "{detail}");
        }
        other => panic!("unexpected {other}"),
    }
    // A formula that moves points under the identity.
    let shifted = ["x1 - a + 1", RB_ACTION[1], RB_ACTION[2]];
    match PolynomialAction::parse(group.clone(), &s, &abcd, &shifted).unwrap_err() {
        HomogeneousError::ActionAxiom { axiom, detail } => {
            assert_eq!(axiom, Axiom::Identity);
            assert!(detail.contains("component 1"), "{detail}");
        }
        other => panic!("unexpected {other}"),
    }
    // The first-kind group with the second-kind formulas is not an action
    // either: the group law matters.
    let first = ExactGroup::new(&catalogue::rigid_body(), Coordinates::First).unwrap();
    assert!(matches!(
        PolynomialAction::parse(first, &s, &abcd, &RB_ACTION),
        Err(HomogeneousError::ActionAxiom { .. })
    ));
    // Wrong lengths and stray names.
    assert!(matches!(
        PolynomialAction::parse(group.clone(), &s, &abcd, &RB_ACTION[..2]),
        Err(HomogeneousError::Dimension { .. })
    ));
    let e = PolynomialAction::parse(
        group.clone(),
        &s,
        &["a", "b", "c"],
        &["x1 - a", "x2 - b", "theta"],
    );
    assert!(
        matches!(
            e,
            Err(HomogeneousError::Dimension {
                expected: 4,
                got: 3,
                ..
            })
        ),
        "{e:?}"
    );
    // With too few group names, `d` is a stray name.
    let e = PolynomialAction::parse(group.clone(), &s, &["a", "b", "c"], &RB_ACTION).unwrap_err();
    assert!(e.to_string().contains("'d'"), "{e}");
    assert!(
        PolynomialAction::parse(group.clone(), &s, &abcd, &["x1 - a", "x2 - b", "theta + q"])
            .is_err()
    );
    let phi = PolynomialAction::parse(group, &s, &abcd, &RB_ACTION).unwrap();
    assert!(matches!(
        phi.act_f64(&[0.0; 3], &[0.0; 3]),
        Err(HomogeneousError::Dimension { .. })
    ));
    assert!(matches!(
        fundamental_field_at(&phi, 4, &[0.0; 3]),
        Err(HomogeneousError::Dimension { .. })
    ));
    assert!(matches!(
        fundamental_field_at(&phi, 0, &[0.0; 2]),
        Err(HomogeneousError::Dimension { .. })
    ));
}

#[test]
fn a_non_polynomial_flow() {
    let x = Var::new("x");
    let t = Var::new("t");
    match flow(&[Poly::var(x)], &[x], t).unwrap_err() {
        HomogeneousError::FlowNotPolynomial { field } => assert_eq!(field, "x*d_x"),
        other => panic!("unexpected {other}"),
    }
    // x d_x spans a (nilpotent) one-dimensional algebra, but its flow
    // x e^t is not polynomial, so no polynomial action comes from it.
    let f = VectorField::parse(&["x"], &["x"]).unwrap();
    let c = lie_closure(std::slice::from_ref(&f), 4).unwrap();
    assert_eq!(c.fields.len(), 1);
    for coords in [Coordinates::First, Coordinates::second(1)] {
        let second = matches!(coords, Coordinates::Second { .. });
        let e = action_from_fields(&c.fields, &c.algebra, coords).unwrap_err();
        assert!(
            matches!(e, HomogeneousError::FlowNotPolynomial { .. }),
            "{e}"
        );
        // (The first-kind message is the subject of
        // `flow_error_in_the_first_kind_names_a_field`.)
        if second {
            assert!(e.to_string().contains("x*d_x"), "{e}");
        }
    }
    // d_x and x d_x close on aff(1), which is not nilpotent.
    let g = VectorField::parse(&["x"], &["1"]).unwrap();
    let c = lie_closure(&[g, f], 4).unwrap();
    assert_eq!(c.fields.len(), 2);
    let e = action_from_fields(&c.fields, &c.algebra, Coordinates::First).unwrap_err();
    assert!(
        matches!(
            e,
            HomogeneousError::Group(lie_groups::GroupError::NotNilpotent { .. })
        ),
        "{e}"
    );
    // A polynomial flow along a triangular field: Fl_t(x1, x2) = (x1 + t,
    // x2 + x1 t + t^2/2).
    let s = state(2);
    let fl = flow(&[Poly::one(), Poly::var(s[0])], &s, t).unwrap();
    let mut map = HashMap::new();
    map.insert(t, Poly::parse("s + r").unwrap());
    let composed: Vec<Poly> = {
        let mut m1 = HashMap::new();
        m1.insert(t, Poly::parse("r").unwrap());
        let inner: Vec<Poly> = fl.iter().map(|p| p.substitute(&m1)).collect();
        let mut m2 = HashMap::new();
        m2.insert(t, Poly::parse("s").unwrap());
        m2.insert(s[0], inner[0].clone());
        m2.insert(s[1], inner[1].clone());
        fl.iter().map(|p| p.substitute(&m2)).collect()
    };
    // The group property Fl_s(Fl_r(x)) = Fl_(s + r)(x).
    let direct: Vec<Poly> = fl.iter().map(|p| p.substitute(&map)).collect();
    assert_eq!(composed, direct);
}

#[test]
fn fields_that_do_not_realise_the_algebra() {
    // The Brockett fields with the abelian algebra of dimension 3: the flows
    // are polynomial but [X1, X2] = 2 d_z != 0.
    let s = ["x", "y", "z"];
    let fields = vec![
        VectorField::parse(&s, &["1", "0", "-y"]).unwrap(),
        VectorField::parse(&s, &["0", "1", "x"]).unwrap(),
        VectorField::parse(&s, &["0", "0", "2"]).unwrap(),
    ];
    let abelian = LieAlgebra::builder("abelian", &["a1", "a2", "a3"])
        .build()
        .unwrap();
    for coords in [Coordinates::First, Coordinates::second(3)] {
        let e = action_from_fields(&fields, &abelian, coords).unwrap_err();
        assert!(
            matches!(
                e,
                HomogeneousError::ActionAxiom { .. } | HomogeneousError::BracketRelation { .. }
            ),
            "{e}"
        );
    }
    // With the right algebra (the closure's) it works.
    let c = lie_closure(&fields[..2], 8).unwrap();
    assert_eq!(c.fields, fields);
    action_from_fields(&c.fields, &c.algebra, Coordinates::First).unwrap();
    // One field too few.
    assert!(matches!(
        action_from_fields(&fields[..2], &c.algebra, Coordinates::First),
        Err(HomogeneousError::Dimension { .. })
    ));
}
