//! Random polynomial vector fields: bracket laws, Leibniz, spans.

use super::*;

proptest! {
    #![proptest_config(config(48))]

    #[test]
    fn bracket_is_antisymmetric((_, f) in fields(2)) {
        let xy = bracket(&f[0], &f[1]);
        let yx = bracket(&f[1], &f[0]);
        prop_assert_eq!(add(&xy, &yx), VectorField::zero(f[0].state()));
        prop_assert!(bracket(&f[0], &f[0]).is_zero());
    }

    #[test]
    fn jacobi_identity((_, f) in fields(3)) {
        let (x, y, z) = (&f[0], &f[1], &f[2]);
        let j = add(&add(&bracket(x, &bracket(y, z)), &bracket(y, &bracket(z, x))), &bracket(z, &bracket(x, y)));
        prop_assert!(j.is_zero(), "Jacobi defect {j}");
    }

    #[test]
    fn bracket_is_bilinear((_, f) in fields(3), a in small_rational(), b in small_rational()) {
        let (x, y, z) = (&f[0], &f[1], &f[2]);
        let combo = add(&x.scale(&a), &y.scale(&b));
        let left = bracket(&combo, z);
        prop_assert_eq!(left, add(&bracket(x, z).scale(&a), &bracket(y, z).scale(&b)));
        let right = bracket(z, &combo);
        prop_assert_eq!(right, add(&bracket(z, x).scale(&a), &bracket(z, y).scale(&b)));
    }

    /// `X(fg) = X(f) g + f X(g)`, `X` is linear, and `[X, Y](f) = X(Y(f)) -
    /// Y(X(f))`.
    #[test]
    fn leibniz_rule(
        (n, f) in fields(2),
        polys in prop::collection::vec(poly(3), 2),
        a in small_rational(),
    ) {
        // Restrict the functions to the state variables of the fields.
        let keep: Vec<Var> = state(n);
        let restrict = |p: &Poly| -> Poly {
            let mut out = Poly::zero();
            for (m, c) in p.terms() {
                if m.pairs().iter().all(|(v, _)| keep.contains(v)) {
                    out.add_term(m.clone(), c.clone());
                }
            }
            out
        };
        let (u, w) = (Expr::from(restrict(&polys[0])), Expr::from(restrict(&polys[1])));
        let x = &f[0];
        let lhs = x.apply(&(&u * &w));
        let rhs = &(&x.apply(&u) * &w) + &(&u * &x.apply(&w));
        prop_assert_eq!(lhs, rhs);
        prop_assert_eq!(x.apply(&(&u + &w.scale(&a))), &x.apply(&u) + &x.apply(&w).scale(&a));
        let y = &f[1];
        let commutator = &x.apply(&y.apply(&u)) - &y.apply(&x.apply(&u));
        prop_assert_eq!(bracket(x, y).apply(&u), commutator);
        // Applied to the coordinates, X gives its components.
        for (i, &v) in keep.iter().enumerate() {
            prop_assert_eq!(&x.apply(&Expr::var(v)), &x.components()[i]);
        }
    }

    /// `[X, Y](p) = DY(p) X(p) - DX(p) Y(p)`, the directional derivatives
    /// taken by forward-mode automatic differentiation of the components.
    #[test]
    fn bracket_at_a_point_by_automatic_differentiation((n, f) in fields(2), p in point()) {
        let (x, y) = (&f[0], &f[1]);
        let p = &p[..n];
        let xp = x.eval(p).unwrap();
        let yp = y.eval(p).unwrap();
        let directional = |field: &VectorField, dir: &[f64]| -> Vec<f64> {
            let duals: Vec<Dual64> = p.iter().zip(dir).map(|(&v, &d)| Dual64::new(v, d)).collect();
            field.eval_dual(&duals).unwrap().iter().map(|c| c.eps).collect()
        };
        let dy_x = directional(y, &xp);
        let dx_y = directional(x, &yp);
        let expected: Vec<f64> = dy_x.iter().zip(&dx_y).map(|(a, b)| a - b).collect();
        let got = bracket(x, y).eval(p).unwrap();
        prop_assert!(abs_diff_eq!(got[..], expected[..], epsilon = 1e-9 * (1.0 + max_abs(&expected))), "{got:?} vs {expected:?}");
    }

    /// `coefficients` of a random combination reconstructs it (and returns
    /// the coefficients used when the fields are independent); adding a
    /// monomial of degree 4 leaves the span.
    #[test]
    fn field_span_coefficients(
        (n, f) in fields(4),
        c in prop::collection::vec(small_rational(), 4),
        extra in nonzero_rational(),
        slot in 0usize..3,
    ) {
        let vars = state(n);
        let span = FieldSpan::new(&f);
        let w = VectorField::combination(&vars, &c, &f).unwrap();
        let got = span.coefficients(&w);
        prop_assert!(got.is_some(), "{w} is a combination of the fields");
        let got = got.unwrap();
        prop_assert_eq!(VectorField::combination(&vars, &got, &f).unwrap(), w.clone());
        let rank = span.independent_count();
        prop_assert!(rank <= 4);
        if rank == 4 {
            prop_assert_eq!(&got, &c);
        }
        // A new monomial (degree 4) along some component.
        let slot = slot % n;
        let mut comps = vec![Poly::zero(); n];
        comps[slot] = Poly::var(vars[0]).pow(4).scale(&extra);
        let new = VectorField::new(&vars, comps).unwrap();
        prop_assert_eq!(span.coefficients(&new), None);
        let shifted = add(&w, &new);
        prop_assert_eq!(span.coefficients(&shifted), None);
        let mut bigger = span.clone();
        bigger.push(shifted);
        prop_assert_eq!(bigger.independent_count(), rank + 1);
    }
}
