//! The closure of random generating combinations.

use super::actions::CASES;
use super::*;

fn lcs_dims(g: &LieAlgebra) -> Vec<usize> {
    g.lower_central_series().iter().map(|s| s.dim()).collect()
}

proptest! {
    #![proptest_config(config(32))]

    /// With `X1..Xn` the fields of the rigid body, chained:N (N = 3..6) or
    /// Brockett closure, `Y1 = X1 + sum_(k>=3) c_k X_k` and
    /// `Y2 = e X1 + X2 + sum_(k>=3) d_k X_k` still generate: their closure
    /// has the same dimension, step and lower central series, its fields lie
    /// in the span of the `X`s, and its structure constants are those of its
    /// fields' brackets.
    #[test]
    fn closure_of_random_generators(
        c in prop::collection::vec(small_rational(), 4),
        d in prop::collection::vec(small_rational(), 4),
        e in small_rational(),
        c3 in nonzero_rational(),
        d4 in nonzero_rational(),
    ) {
        let mut tried = 0;
        for case in CASES.iter().filter(|c| c.name.ends_with("(first kind)") && !c.name.contains('/')) {
            tried += 1;
            let x = &case.fields;
            let n = x.len();
            let state = case.action.state().to_vec();
            let mut cy1 = vec![Rational::ZERO; n];
            let mut cy2 = vec![Rational::ZERO; n];
            cy1[0] = q(1);
            cy2[0] = e.clone();
            cy2[1] = q(1);
            cy1[2..].clone_from_slice(&c[..n - 2]);
            cy2[2..].clone_from_slice(&d[..n - 2]);
            if case.name.starts_with("rigid-body") {
                // The brief's example: Y1 = X1 + c X3, Y2 = X2 + d X4 with
                // c, d != 0, on top of the random terms.
                cy1[2] = c3.clone();
                cy2[3] = d4.clone();
            }
            let y1 = VectorField::combination(&state, &cy1, x).unwrap();
            let y2 = VectorField::combination(&state, &cy2, x).unwrap();
            let closure = lie_closure(&[y1.clone(), y2.clone()], 16);
            prop_assert!(closure.is_ok(), "{}: {:?}", case.name, closure.err());
            let closure = closure.unwrap();
            prop_assert_eq!(closure.fields.len(), n, "{}", &case.name);
            prop_assert_eq!(closure.fields[0].clone(), y1);
            prop_assert_eq!(closure.fields[1].clone(), y2);
            prop_assert_eq!(closure.algebra.step(), case.algebra.step(), "{}", &case.name);
            prop_assert_eq!(lcs_dims(&closure.algebra), lcs_dims(&case.algebra), "{}", &case.name);
            let span = FieldSpan::new(x);
            for f in &closure.fields {
                prop_assert!(span.coefficients(f).is_some(), "{}: {f} not in the span", &case.name);
            }
            for a in 0..n {
                for b in a + 1..n {
                    let lhs = bracket(&closure.fields[a], &closure.fields[b]);
                    let rhs = VectorField::combination(&state, &closure.algebra.bracket_basis(a, b), &closure.fields).unwrap();
                    prop_assert_eq!(lhs, rhs);
                }
            }
        }
        // rigid body, chained:3..6, Brockett.
        prop_assert_eq!(tried, 6);
    }
}
