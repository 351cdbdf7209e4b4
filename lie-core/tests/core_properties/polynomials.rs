//! Poly.

use super::*;

proptest! {
    #![proptest_config(config())]

    #[test]
    fn poly_ring_laws(p in poly(), r in poly(), s in poly()) {
        prop_assert_eq!(&(&p + &r) + &s, &p + &(&r + &s));
        prop_assert_eq!(&p + &r, &r + &p);
        prop_assert_eq!(&(&p * &r) * &s, &p * &(&r * &s));
        prop_assert_eq!(&p * &r, &r * &p);
        prop_assert_eq!(&p * &(&r + &s), &(&p * &r) + &(&p * &s));
        prop_assert_eq!(&p + &Poly::zero(), p.clone());
        prop_assert_eq!(&p * &Poly::one(), p.clone());
        prop_assert!((&p * &Poly::zero()).is_zero());
        prop_assert!((&p + &(-&p)).is_zero());
        prop_assert!((&p - &p).is_zero());
        prop_assert_eq!(&(&p - &r) + &r, p.clone());
        prop_assert_eq!(p.pow(3), &(&p * &p) * &p);
        prop_assert_eq!(p.pow(0), Poly::one());
    }

    #[test]
    fn poly_degrees(p in poly(), r in poly(), v in variable()) {
        // Over a field the degree of a product is the sum of the degrees.
        match (p.degree(), r.degree()) {
            (Some(a), Some(b)) => prop_assert_eq!((&p * &r).degree(), Some(a + b)),
            _ => prop_assert!((&p * &r).is_zero()),
        }
        prop_assert_eq!((&p * &r).degree_in(v), if p.is_zero() || r.is_zero() {
            0
        } else {
            p.degree_in(v) + r.degree_in(v)
        });
        prop_assert!(p.terms().all(|(m, c)| !c.is_zero() && m.degree() <= 3));
    }

    #[test]
    fn poly_arithmetic_agrees_with_f64_evaluation(p in poly(), r in poly(), pt in point()) {
        let (a, b) = (eval(&p, &pt), eval(&r, &pt));
        let (ma, mb) = (magnitude(&p, &pt), magnitude(&r, &pt));
        prop_assert!(abs_diff_eq!(eval(&(&p + &r), &pt), a + b, epsilon = tol(ma + mb)));
        prop_assert!(abs_diff_eq!(eval(&(&p - &r), &pt), a - b, epsilon = tol(ma + mb)));
        prop_assert!(abs_diff_eq!(eval(&(&p * &r), &pt), a * b, epsilon = tol(ma * mb)));
        prop_assert!(abs_diff_eq!(eval(&p.pow(2), &pt), a * a, epsilon = tol(ma * ma)));
        let c = Rational::new(-7, 3);
        prop_assert!(abs_diff_eq!(eval(&p.scale(&c), &pt), c.to_f64() * a, epsilon = tol(3.0 * ma)));
    }

    #[test]
    fn poly_arithmetic_agrees_with_exact_evaluation(
        p in poly(), r in poly(), pt in rational_point()
    ) {
        let (a, b) = (eval_exact(&p, &pt), eval_exact(&r, &pt));
        prop_assert_eq!(eval_exact(&(&p + &r), &pt), &a + &b);
        prop_assert_eq!(eval_exact(&(&p * &r), &pt), &a * &b);
        prop_assert_eq!(eval_exact(&(&p - &r), &pt), &a - &b);
        // and the exact value agrees with the f64 one.
        let ptf = [pt[0].to_f64(), pt[1].to_f64(), pt[2].to_f64()];
        let mag = magnitude(&p, &ptf);
        prop_assert!(abs_diff_eq!(a.to_f64(), eval(&p, &ptf), epsilon = tol(mag)));
    }

    #[test]
    fn derivative_is_a_linear_derivation(
        p in poly(), r in poly(), v in variable(), w in variable(),
        a in small_rational(), b in small_rational()
    ) {
        // Leibniz rule.
        prop_assert_eq!(
            (&p * &r).derivative(v),
            &(&p.derivative(v) * &r) + &(&p * &r.derivative(v))
        );
        // Linearity.
        prop_assert_eq!(
            (&p.scale(&a) + &r.scale(&b)).derivative(v),
            &p.derivative(v).scale(&a) + &r.derivative(v).scale(&b)
        );
        // Partial derivatives commute; constants have derivative 0.
        prop_assert_eq!(p.derivative(v).derivative(w), p.derivative(w).derivative(v));
        prop_assert!(Poly::constant(a).derivative(v).is_zero());
        prop_assert_eq!(Poly::var(v).derivative(v), Poly::one());
        if p.degree_in(v) > 0 {
            prop_assert_eq!(p.derivative(v).degree_in(v), p.degree_in(v) - 1);
        } else {
            prop_assert!(p.derivative(v).is_zero());
        }
    }

    #[test]
    fn integration_inverts_differentiation(p in poly(), v in variable()) {
        // integrate, then differentiate: the identity.
        prop_assert_eq!(p.integrate(v).derivative(v), p.clone());
        // The antiderivative vanishes at v = 0.
        prop_assert!(p.integrate(v).substitute_one(v, &Poly::zero()).is_zero());
        // differentiate, then integrate: p minus its value at v = 0.
        prop_assert_eq!(
            p.derivative(v).integrate(v),
            &p - &p.substitute_one(v, &Poly::zero())
        );
    }

    #[test]
    fn definite_integrals(
        p in poly(), v in variable(),
        lo in small_rational(), mid in small_rational(), hi in small_rational()
    ) {
        let t = Var::new("t");
        // d/dt int_0^t p dv = p(v = t).
        let f = p.integrate_between(v, &Poly::zero(), &Poly::var(t));
        prop_assert_eq!(f.derivative(t), p.substitute_one(v, &Poly::var(t)));
        // Additivity over intervals, and orientation.
        let (lo, mid, hi) = (Poly::constant(lo), Poly::constant(mid), Poly::constant(hi));
        prop_assert_eq!(
            &p.integrate_between(v, &lo, &mid) + &p.integrate_between(v, &mid, &hi),
            p.integrate_between(v, &lo, &hi)
        );
        prop_assert_eq!(p.integrate_between(v, &hi, &lo), -p.integrate_between(v, &lo, &hi));
    }

    #[test]
    fn substitution_is_a_ring_homomorphism(
        p in poly(), r in poly(), qx in poly(), qy in poly(), c in small_rational()
    ) {
        let [x, y, _] = xyz();
        let map: HashMap<Var, Poly> = [(x, qx.clone()), (y, qy.clone())].into_iter().collect();
        let sub = |f: &Poly| f.substitute(&map);
        prop_assert_eq!(sub(&(&p * &r)), &sub(&p) * &sub(&r));
        prop_assert_eq!(sub(&(&p + &r)), &sub(&p) + &sub(&r));
        prop_assert_eq!(sub(&Poly::constant(c.clone())), Poly::constant(c));
        prop_assert_eq!(sub(&Poly::var(x)), qx);
        // Simultaneous, not sequential: swapping twice is the identity.
        let swap: HashMap<Var, Poly> = [(x, Poly::var(y)), (y, Poly::var(x))].into_iter().collect();
        prop_assert_eq!(p.substitute(&swap).substitute(&swap), p.clone());
        let rename: HashMap<Var, Var> = [(x, y), (y, x)].into_iter().collect();
        prop_assert_eq!(p.rename(&rename), p.substitute(&swap));
    }

    #[test]
    fn substitution_agrees_with_evaluation(
        p in poly(), r in poly(), v in variable(), pt in rational_point(), ptf in point()
    ) {
        let vars = xyz();
        let i = vars.iter().position(|&w| w == v).expect("x, y or z");
        let composed = p.substitute_one(v, &r);
        // Exactly: (p o r)(pt) = p(pt with v := r(pt)).
        let mut inner = pt.clone();
        inner[i] = eval_exact(&r, &pt);
        prop_assert_eq!(eval_exact(&composed, &pt), eval_exact(&p, &inner));
        // In f64, within rounding.
        let mut innerf = ptf;
        innerf[i] = eval(&r, &ptf);
        let mut mag_pt = ptf.map(f64::abs);
        mag_pt[i] = magnitude(&r, &ptf);
        prop_assert!(abs_diff_eq!(eval(&composed, &ptf), eval(&p, &innerf), epsilon = tol(magnitude(&p, &mag_pt))));
    }

    #[test]
    fn print_then_parse_is_the_identity(p in poly()) {
        let text = p.to_string();
        prop_assert_eq!(Poly::parse(&text).expect("printed polynomials parse"), p.clone());
        prop_assert_eq!(text.parse::<Poly>().expect("FromStr"), p);
    }

    #[test]
    fn parsing_random_parenthesised_expressions(e in expression()) {
        let parsed = Poly::parse(&e.text)
            .unwrap_or_else(|err| panic!("'{}' does not parse: {err}", e.text));
        prop_assert_eq!(parsed, e.value, "text: {}", e.text);
    }

    #[test]
    fn parsing_respects_precedence(e in flat_expression()) {
        let parsed = Poly::parse(&e.text)
            .unwrap_or_else(|err| panic!("'{}' does not parse: {err}", e.text));
        prop_assert_eq!(parsed, e.value, "text: {}", e.text);
    }

    #[test]
    fn malformed_expressions_report_the_column(p in poly()) {
        let text = p.to_string();
        let len = text.chars().count();
        // A stray character after a valid expression: column of the '$'.
        let e = Poly::parse(&format!("{text} $ 1")).expect_err("'$' is not in the syntax");
        prop_assert_eq!(e.column, len + 2);
        prop_assert!(e.found.contains('$'), "{}", e);
        // An unclosed parenthesis: the column just past the end.
        let e = Poly::parse(&format!("({text}")).expect_err("unclosed");
        prop_assert_eq!(e.column, len + 2);
        prop_assert!(e.to_string().contains("')'"), "{}", e);
        // A dangling operator.
        let e = Poly::parse(&format!("{text} +")).expect_err("dangling +");
        prop_assert_eq!(e.column, len + 3);
        prop_assert!(e.to_string().contains(&format!("column {}", len + 3)), "{}", e);
    }

    #[test]
    fn compiled_polys_agree_with_eval_with(
        ps in prop::collection::vec(poly(), 1..=4), pt in point(), pt2 in point()
    ) {
        let vars = xyz();
        let c = CompiledPolys::new(&ps, &vars).expect("all variables are inputs");
        prop_assert_eq!((c.n_inputs(), c.n_outputs()), (3, ps.len()));
        let mut scratch = vec![0.0; c.scratch_len()];
        let mut out = vec![0.0; ps.len()];
        // Two evaluations with one scratch buffer: no state leaks between calls.
        for x in [pt, pt2] {
            c.eval_into(&x, &mut scratch, &mut out);
            for (p, o) in ps.iter().zip(&out) {
                let want = p.eval_with(|v| x[vars.iter().position(|&w| w == v).expect("xyz")]);
                prop_assert!(abs_diff_eq!(*o, want, epsilon = tol(magnitude(p, &x))), "{} at {:?}: {} vs {}", p, x, o, want);
            }
            prop_assert_eq!(c.eval(&x), out.clone());
        }
    }

    #[test]
    fn compiled_polys_reject_missing_inputs(p in poly()) {
        let [x, y, z] = xyz();
        let r = CompiledPolys::new(std::slice::from_ref(&p), &[x, y]);
        prop_assert_eq!(r.is_err(), p.contains_var(z));
        if let Err(e) = r {
            let is_missing_z = matches!(&e, Error::MissingVariable { name, .. } if name == "z");
            prop_assert!(is_missing_z, "{}", e);
        }
    }
}

/// A random expression with its text and the value it must parse to.
#[derive(Clone, Debug)]
struct Expr {
    text: String,
    value: Poly,
}

/// Fully parenthesised expression trees over `+ - * / ^`, unary minus,
/// rational constants and `x, y, z`.
fn expression() -> impl Strategy<Value = Expr> {
    let leaf = prop_oneof![
        small_rational().prop_map(|c| Expr {
            text: format!("({c})"),
            value: Poly::constant(c),
        }),
        variable().prop_map(|v| Expr {
            text: v.to_string(),
            value: Poly::var(v),
        }),
    ];
    leaf.prop_recursive(3, 24, 2, |inner| {
        prop_oneof![
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Expr {
                text: format!("({} + {})", a.text, b.text),
                value: &a.value + &b.value,
            }),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Expr {
                text: format!("({} - {})", a.text, b.text),
                value: &a.value - &b.value,
            }),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Expr {
                text: format!("({})*({})", a.text, b.text),
                value: &a.value * &b.value,
            }),
            (inner.clone(), 0u32..=3).prop_map(|(a, e)| Expr {
                text: format!("({})^{e}", a.text),
                value: a.value.pow(e),
            }),
            (inner.clone(), nonzero_small_rational()).prop_map(|(a, c)| Expr {
                text: format!("({})/({c})", a.text),
                value: a.value.scale(&c.recip().expect("non-zero")),
            }),
            inner.prop_map(|a| Expr {
                text: format!("-({})", a.text),
                value: -&a.value,
            }),
        ]
    })
}

/// Sums of products written without parentheses, e.g.
/// `-3/4*x^2*y - z*2 + x*y^3/5`: checks that `^` binds tighter than `*` and
/// `/`, which bind tighter than `+` and `-`, all left-associative.
fn flat_expression() -> impl Strategy<Value = Expr> {
    #[derive(Clone, Debug)]
    enum Factor {
        Num(i64),
        Den(i64),
        Pow(Var, u32),
    }
    let factor = prop_oneof![
        (1i64..=9).prop_map(Factor::Num),
        (1i64..=9).prop_map(Factor::Den),
        (variable(), 1u32..=3).prop_map(|(v, e)| Factor::Pow(v, e)),
    ];
    let term = (any::<bool>(), prop::collection::vec(factor, 1..=4));
    prop::collection::vec(term, 1..=4).prop_map(|terms| {
        let mut text = String::new();
        let mut value = Poly::zero();
        for (k, (negative, factors)) in terms.iter().enumerate() {
            let mut t = String::new();
            let mut v = Poly::one();
            for (i, f) in factors.iter().enumerate() {
                // A leading division is written as 1/d.
                let (op, piece, next) = match f {
                    Factor::Num(n) => ("*", n.to_string(), v.scale(&q(*n))),
                    Factor::Den(d) => ("/", d.to_string(), v.scale(&Rational::new(1, *d))),
                    Factor::Pow(var, 1) => ("*", var.to_string(), &v * &Poly::var(*var)),
                    Factor::Pow(var, e) => {
                        ("*", format!("{var}^{e}"), &v * &Poly::var(*var).pow(*e))
                    }
                };
                if i == 0 {
                    if op == "/" {
                        t.push_str("1/");
                    }
                } else {
                    t.push_str(op);
                }
                t.push_str(&piece);
                v = next;
            }
            match (k, negative) {
                (0, true) => text.push('-'),
                (0, false) => {}
                (_, true) => text.push_str(" - "),
                (_, false) => text.push_str(" + "),
            }
            text.push_str(&t);
            value = if *negative { &value - &v } else { &value + &v };
        }
        Expr { text, value }
    })
}
