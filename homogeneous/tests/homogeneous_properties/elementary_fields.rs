//! Vector fields with elementary-function components: closures on the
//! unicycle, aff(1) and the paper's car, controllability, and the bracket
//! laws for random fields with random elementary coefficients.
//!
//! - the unicycle's fields close on se(2) (solvable, not nilpotent, derived
//!   series 3, 2, 0), also with `X1 = cos(th) d_x + sin(th) d_y + d_th`;
//!   `d_x`, `exp(x) d_y` close on aff(1);
//! - the paper's car in its original coordinates, (inp_vf_kin_car): `[Y1,
//!   Y2]` and `[Y1, [Y1, Y2]]` against the printed `Y3`, `Y4` (the paper
//!   misprints `Y4`: it has `sec^3(theta)`, not `sec^2`); generic growth
//!   vector (2, 3, 4), controllable, also at rational points; the closure
//!   does not close and names the bracket;
//! - `d_x`, `d_y` on R^3: rank 2, not controllable, growth vector (2);
//! - random fields: antisymmetry, Jacobi, the bracket against central
//!   differences of the fields, printing that parses back.

use lie_core::{Expr, LieAlgebra, Rational, catalogue, paper};
use lie_homogeneous::{FieldSpan, HomogeneousError, VectorField, controllability, lie_closure};
use proptest::prelude::*;

fn field(state: &[&str], comps: &[&str]) -> VectorField {
    VectorField::parse(state, comps).unwrap_or_else(|e| panic!("{comps:?}: {e}"))
}

/// Whether two algebras of the same dimension have the same structure
/// constants (same basis order).
fn same_constants(a: &LieAlgebra, b: &LieAlgebra) -> bool {
    let n = a.dim();
    n == b.dim()
        && (0..n).all(|i| {
            (0..n).all(|j| {
                (0..n).all(|k| a.structure_constant(i, j, k) == b.structure_constant(i, j, k))
            })
        })
}

fn series_dims(g: &LieAlgebra) -> Vec<usize> {
    g.derived_series().iter().map(|s| s.dim()).collect()
}

#[test]
fn the_unicycle_closes_on_se2() {
    let s = ["x", "y", "th"];
    for x1 in [["cos(th)", "sin(th)", "0"], ["cos(th)", "sin(th)", "1"]] {
        let c = lie_closure(&[field(&s, &x1), field(&s, &["0", "0", "1"])], 16).unwrap();
        let g = &c.algebra;
        assert_eq!(g.dim(), 3);
        assert!(g.is_solvable() && !g.is_nilpotent());
        assert_eq!(series_dims(g), [3, 2, 0]);
        // In the basis a1 = X2 (a rotation), a2 = X3 = [X1,X2], a3 = [a1,
        // a2] (translations) it is se(2) of the catalogue.
        let q = |v: i64| Rational::from(v);
        let a3 = g.bracket_basis(1, 2);
        let se2 = g
            .change_basis(
                &[vec![q(0), q(1), q(0)], vec![q(0), q(0), q(1)], a3],
                &["a1", "a2", "a3"],
            )
            .unwrap();
        assert!(same_constants(&se2, &catalogue::se2()), "{se2:?}");
    }
}

#[test]
fn exp_fields_close_on_aff1() {
    let s = ["x", "y"];
    let c = lie_closure(&[field(&s, &["1", "0"]), field(&s, &["0", "exp(x)"])], 8).unwrap();
    assert_eq!(c.algebra.dim(), 2);
    assert!(c.algebra.is_solvable() && !c.algebra.is_nilpotent());
    // [X1, X2] = X2; aff1 of the catalogue has [a1, a2] = a1: swap.
    let q = |v: i64| Rational::from(v);
    let swapped = c
        .algebra
        .change_basis(&[vec![q(0), q(1)], vec![q(1), q(0)]], &["a1", "a2"])
        .unwrap();
    let neg = catalogue::aff1()
        .change_basis(&[vec![q(1), q(0)], vec![q(0), q(-1)]], &["a1", "a2"])
        .unwrap();
    assert!(same_constants(&swapped, &catalogue::aff1()) || same_constants(&swapped, &neg));
}

fn car() -> [VectorField; 2] {
    let s = ["x", "y", "theta", "phi"];
    let printed = paper::CAR_FIELDS.formulas;
    [field(&s, &printed[0..4]), field(&s, &printed[4..8])]
}

#[test]
fn the_paper_car_brackets_and_controllability() {
    let [y1, y2] = car();
    let s = ["x", "y", "theta", "phi"];
    let printed = paper::CAR_BRACKET_FIELDS.formulas;
    let y3 = y1.bracket(&y2).unwrap();
    assert_eq!(y3, field(&s, &printed[0..4]));
    let y4 = y1.bracket(&y3).unwrap();
    // MISPRINT in the paper: Y4 is printed with sec^2(theta); the bracket
    // gives sec^3(theta) sec^2(phi) d_y.
    assert_ne!(y4, field(&s, &printed[4..8]));
    let corrected: Vec<String> = printed[4..8]
        .iter()
        .map(|c| c.replace("sec(theta)^2", "sec(theta)^3"))
        .collect();
    let corrected: Vec<&str> = corrected.iter().map(String::as_str).collect();
    assert_eq!(y4, field(&s, &corrected));

    let c = controllability(&[y1.clone(), y2.clone()], 4, None).unwrap();
    assert_eq!(c.generic_growth_vector, [2, 3, 4]);
    assert!(c.controllable);
    assert_eq!(c.degree, Some(3));
    assert_eq!(c.brackets[2].field, y3);
    assert_eq!(c.brackets[3].field, y4);
    let half = Rational::new(1, 2);
    let at = [
        Rational::ZERO,
        Rational::ONE,
        half.clone(),
        Rational::new(-1, 3),
    ];
    let c = controllability(&[y1.clone(), y2.clone()], 4, Some(&at)).unwrap();
    assert_eq!(c.growth_vector, Some(vec![2, 3, 4]));
    assert_eq!((c.rank, c.controllable, c.degree), (4, true, Some(3)));

    // Not a Lie system in these coordinates.
    let e = lie_closure(&[y1.clone(), y2.clone()], 8).unwrap_err();
    assert!(
        matches!(&e, HomogeneousError::NotClosed { bracket, dim: 8, .. } if bracket.starts_with("[X")),
        "{e}"
    );
    // At the CLI's default bound, the incremental span names the bracket
    // that leaves the 64 fields found, with its expression.
    match lie_closure(&[y1, y2], 64).unwrap_err() {
        HomogeneousError::NotClosed {
            bracket,
            dim,
            field,
            ..
        } => {
            assert_eq!((bracket.as_str(), dim), ("[X33,X36]", 64));
            assert!(field.contains("cos(phi)^16*cos(theta)^9"), "{field}");
        }
        other => panic!("unexpected {other}"),
    }
}

#[test]
fn translations_of_r3_are_not_controllable() {
    let s = ["x", "y", "z"];
    let f = [field(&s, &["1", "0", "0"]), field(&s, &["0", "1", "0"])];
    let c = controllability(&f, 3, None).unwrap();
    assert_eq!(c.generic_growth_vector, [2]);
    assert_eq!((c.rank, c.controllable, c.degree), (2, false, None));
    let p = [Rational::ONE, Rational::new(2, 7), Rational::ZERO];
    let c = controllability(&f, 3, Some(&p)).unwrap();
    assert_eq!(c.growth_vector, Some(vec![2]));
    assert!(!c.controllable);
    let names: Vec<&str> = c.brackets.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(names, ["X1", "X2"]);
}

#[test]
fn singular_points_and_bad_input() {
    // x d_y and d_x: generically rank 2, but at x = 0 only after a bracket.
    let s = ["x", "y"];
    let f = [field(&s, &["1", "0"]), field(&s, &["0", "x"])];
    let p = [Rational::ZERO, Rational::ZERO];
    let c = controllability(&f, 3, Some(&p)).unwrap();
    assert_eq!(c.generic_growth_vector, [2]);
    assert_eq!(c.growth_vector, Some(vec![1, 2]));
    assert_eq!(c.degree, Some(2));
    // A field not defined at the point.
    let g = [field(&s, &["1", "0"]), field(&s, &["0", "1/x"])];
    let e = controllability(&g, 2, Some(&p)).unwrap_err();
    assert!(
        matches!(
            e,
            HomogeneousError::Core(lie_core::Error::PoleAtPoint { .. })
        ),
        "{e}"
    );
    let e = controllability(&f, 2, Some(&[Rational::ONE])).unwrap_err();
    assert!(matches!(e, HomogeneousError::Dimension { .. }), "{e}");
    assert!(matches!(
        controllability(&[], 2, None),
        Err(HomogeneousError::NoFields)
    ));
    // Angles without a small common measure.
    let t = ["t"];
    let u = [field(&t, &["sin(t)"])];
    let fine = [Rational::new(1, 1009)];
    assert!(controllability(&u, 1, Some(&fine)).is_ok());
    let st = ["s", "t"];
    let v = [field(&st, &["sin(s)", "0"]), field(&st, &["0", "cos(t)"])];
    let e = controllability(&v, 2, Some(&[Rational::ONE, fine[0].clone()])).unwrap_err();
    assert!(
        matches!(e, HomogeneousError::PointTooFine { bound: 240, .. }),
        "{e}"
    );
    let e = VectorField::parse(&s, &["log(x)", "0"]).unwrap_err();
    assert!(e.to_string().contains("unknown function"), "{e}");
    let e = VectorField::parse(&s, &["sin(x*y)", "0"]).unwrap_err();
    assert!(e.to_string().contains("not linear"), "{e}");
    let e = VectorField::parse(&s, &["1/(x - x)", "0"]).unwrap_err();
    assert!(e.to_string().contains("identically zero"), "{e}");
    let poly = field(&s, &["tan(x)", "0"]).polynomials().unwrap_err();
    assert!(matches!(
        poly,
        HomogeneousError::NotPolynomial { component: 1, .. }
    ));
}

/// A random elementary coefficient in `x`, `th`: a small polynomial times
/// a product of atoms, over an optional `cos` or `1 + x^2`.
fn coefficient() -> impl Strategy<Value = String> {
    let atom = prop::sample::select(vec![
        "1",
        "x",
        "th",
        "sin(th)",
        "cos(th)",
        "tan(th)",
        "sec(th)",
        "exp(x)",
        "exp(-x/2)",
        "sin(th/2)",
        "cos(2*th)",
    ]);
    let den = prop::sample::select(vec!["1", "1", "cos(th)", "(1 + x^2)", "(2 + sin(th))"]);
    (-2i64..=2, atom.clone(), atom, den).prop_map(|(c, a, b, d)| format!("{c}*{a}*{b}/{d}"))
}

fn random_field() -> impl Strategy<Value = VectorField> {
    (coefficient(), coefficient()).prop_map(|(a, b)| field(&["x", "th"], &[&a, &b]))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn bracket_laws(x in random_field(), y in random_field(), z in random_field()) {
        let b = |a: &VectorField, c: &VectorField| a.bracket(c).unwrap();
        prop_assert!(b(&x, &y).add(&b(&y, &x)).unwrap().is_zero());
        let jacobi = b(&x, &b(&y, &z)).add(&b(&y, &b(&z, &x))).unwrap().add(&b(&z, &b(&x, &y))).unwrap();
        prop_assert!(jacobi.is_zero(), "Jacobi defect {}", jacobi);
        // Printing parses back to the same field.
        let xy = b(&x, &y);
        let comps = xy.component_strings();
        let refs: Vec<&str> = comps.iter().map(String::as_str).collect();
        prop_assert_eq!(field(&["x", "th"], &refs), xy);
    }

    /// The incremental span (frames growing with new denominators and
    /// angles) agrees with the span built at once, and its coefficients
    /// rebuild a random combination exactly.
    #[test]
    fn incremental_span_agrees_with_the_span_at_once(
        f in prop::collection::vec(random_field(), 4),
        c in prop::collection::vec(-3i64..=3, 4),
    ) {
        let mut grown = FieldSpan::new(&[]);
        for x in &f {
            grown.push(x.clone());
        }
        let at_once = FieldSpan::new(&f);
        prop_assert_eq!(grown.independent_count(), at_once.independent_count());
        let c: Vec<Rational> = c.into_iter().map(Rational::from).collect();
        let w = VectorField::combination(f[0].state(), &c, &f).unwrap();
        for span in [&grown, &at_once] {
            let got = span.coefficients(&w).expect("a combination is in the span");
            prop_assert_eq!(VectorField::combination(f[0].state(), &got, &f).unwrap(), w.clone());
            if span.independent_count() == 4 {
                prop_assert_eq!(&got, &c);
            }
        }
        // A bracket is in the span exactly when pushing it adds nothing.
        let b = f[0].bracket(&f[1]).unwrap();
        let mut more = grown.clone();
        let inside = more.reduce_or_push(&b).is_some();
        prop_assert_eq!(inside, grown.coefficients(&b).is_some());
        prop_assert_eq!(more.independent_count(), grown.independent_count() + usize::from(!inside));
    }

    #[test]
    fn bracket_against_central_differences(
        x in random_field(), y in random_field(), p in (-0.9f64..0.9, -1.0f64..1.0)
    ) {
        let p = [p.0, p.1];
        let h = 1e-5;
        let xp = x.eval(&p).unwrap();
        let yp = y.eval(&p).unwrap();
        // DF(p) v by central differences.
        let dir = |f: &VectorField, v: &[f64]| -> Vec<f64> {
            let plus: Vec<f64> = p.iter().zip(v).map(|(a, d)| a + h * d).collect();
            let minus: Vec<f64> = p.iter().zip(v).map(|(a, d)| a - h * d).collect();
            let (fp, fm) = (f.eval(&plus).unwrap(), f.eval(&minus).unwrap());
            fp.iter().zip(&fm).map(|(a, b)| (a - b) / (2.0 * h)).collect()
        };
        let expected: Vec<f64> = dir(&y, &xp).iter().zip(dir(&x, &yp)).map(|(a, b)| a - b).collect();
        let got = x.bracket(&y).unwrap().eval(&p).unwrap();
        let scale = 1.0 + expected.iter().chain(&xp).chain(&yp).fold(0.0f64, |m, v| m.max(v.abs()));
        prop_assume!(scale < 1e4);
        for (g, e) in got.iter().zip(&expected) {
            prop_assert!((g - e).abs() <= 1e-4 * scale * scale, "{got:?} vs {expected:?}");
        }
    }
}

#[test]
fn components_are_exact_expressions() {
    let f = field(&["x", "th"], &["tan(th)*cos(th)", "sec(th)^2 - tan(th)^2"]);
    assert_eq!(f.components()[0], Expr::parse("sin(th)").unwrap());
    assert_eq!(f.polynomials().unwrap()[1], lie_core::Poly::one());
}

#[test]
fn the_flag_has_a_limit_counted_before_the_work() {
    use lie_homogeneous::MAX_FLAG_BRACKETS;
    // Two commuting fields at a point where the rank never reaches n: the
    // flag runs to the depth asked for. Depth 16 has 8800 Lyndon brackets
    // on two letters (under the limit), depth 17 has 16510 (over it).
    let s = ["x", "y", "z"];
    let f = [field(&s, &["1", "0", "0"]), field(&s, &["0", "1", "0"])];
    let p = [Rational::ONE, Rational::ZERO, Rational::ZERO];
    const { assert!(MAX_FLAG_BRACKETS >= 8800 && MAX_FLAG_BRACKETS < 16510) };
    let c = controllability(&f, 16, Some(&p)).unwrap();
    assert_eq!(c.growth_vector, Some(vec![2]));
    for depth in [17, 1 << 32, usize::MAX] {
        let e = controllability(&f, depth, Some(&p)).unwrap_err();
        assert!(
            matches!(
                e,
                HomogeneousError::FlagTooLarge { length: 17, inputs: 2, limit, .. }
                    if limit == MAX_FLAG_BRACKETS
            ),
            "{e}"
        );
        assert!(e.to_string().contains("--depth"), "{e}");
    }
    // Four inputs to depth 8 have 11464 brackets, but a flag complete at
    // length 1 needs none of the long ones: it runs.
    let r4 = ["a", "b", "c", "d"];
    let coords: Vec<VectorField> = (0..4)
        .map(|i| {
            let mut c = ["0"; 4];
            c[i] = "1";
            field(&r4, &c)
        })
        .collect();
    let c = controllability(&coords, 8, None).unwrap();
    assert_eq!(
        (c.generic_growth_vector.clone(), c.controllable),
        (vec![4], true)
    );
    // One field brackets to nothing: any depth is its first step.
    let one = [field(&s, &["1", "0", "0"])];
    let c = controllability(&one, usize::MAX, Some(&p)).unwrap();
    assert_eq!(c.growth_vector, Some(vec![1]));
}
