//! Property tests of `lie-core`.
//!
//! What is checked, on bounded random inputs (proptest) and on every
//! catalogue algebra:
//!
//! - [`Rational`]: the field laws, also for values near `i64::MAX` that
//!   force promotion to big integers, against the `BigRational` oracle;
//!   the canonical (small-when-it-fits) representation; agreement with `f64`
//!   arithmetic on small values; `Display` / `FromStr` round trips.
//! - [`Poly`]: ring laws; exact arithmetic against `f64` evaluation and exact
//!   rational evaluation; derivative (Leibniz, linearity, commuting partials),
//!   antiderivative and definite integrals; substitution as a ring
//!   homomorphism that agrees with evaluation; print-then-parse identity and
//!   parsing of random expression trees (with and without parentheses);
//!   [`CompiledPolys`] against [`Poly::eval_with`].
//! - [`LieAlgebra`] (every fixed catalogue name, `chained:3..7`,
//!   `free-nilpotent:2,1..5`, `free-nilpotent:3,3`): antisymmetry, Jacobi and
//!   bilinearity on random rational elements; the bracket over `f64` and over
//!   [`Poly`] agrees with the exact one; `ad(x) y = [x, y]` and `ad` is a
//!   homomorphism; the Killing form is `tr(ad x ad y)`, symmetric and
//!   invariant.
//! - Structure theory: lower central series, step and centre of `chained:N`
//!   (`N = 3..12`), the graded dimensions of `free-nilpotent:2,S` (Witt's
//!   formula) and `free-nilpotent:3,3`; quotients by every term of the lower
//!   central series; centre versus the last non-zero term; upper central
//!   series.
//! - Error paths: every validation error names what is wrong (triple, pair,
//!   name, column, line, file).

use std::collections::HashMap;
use std::sync::LazyLock;

use approx::abs_diff_eq;
use lie_core::free_nilpotent::{free_nilpotent, witt_dimension};
use lie_core::{
    CompiledPolys, Error, LieAlgebra, Monomial, Poly, Rational, Spec, Subspace, Var, catalogue,
};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

// ---------------------------------------------------------------------------
// Configuration and strategies
// ---------------------------------------------------------------------------

/// Moderate case count so the file runs in seconds in debug; regressions go
/// to `lie-core/proptest-regressions/core_properties.txt`.
fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 96,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/proptest-regressions/core_properties.txt"
        )))),
        ..ProptestConfig::default()
    }
}

fn q(n: i64) -> Rational {
    Rational::from(n)
}

/// `p/q` with `|p| <= 20`, `1 <= q <= 6`.
fn small_rational() -> impl Strategy<Value = Rational> {
    (-20i64..=20, 1i64..=6).prop_map(|(p, d)| Rational::new(p, d))
}

/// A non-zero `p/q` with `1 <= |p| <= 20`, `1 <= q <= 6`.
fn nonzero_small_rational() -> impl Strategy<Value = Rational> {
    (1i64..=20, any::<bool>(), 1i64..=6)
        .prop_map(|(p, neg, d)| Rational::new(if neg { -p } else { p }, d))
}

/// Values near `i64::MAX` / `i64::MIN`: inline ones on the edge, fractions
/// with huge numerators or denominators, and products that only fit a big
/// integer.
fn huge_rational() -> impl Strategy<Value = Rational> {
    // Offsets from the edge, with the edge itself (k = 0, 1) often.
    let k = || prop_oneof![Just(0i64), Just(1i64), 0i64..1000];
    prop_oneof![
        k().prop_map(|k| Rational::from(i64::MAX - k)),
        k().prop_map(|k| Rational::from(i64::MIN + k)),
        (k(), 1i64..=6).prop_map(|(k, d)| Rational::new(i64::MAX - k, d)),
        (-20i64..=20, k()).prop_map(|(p, k)| Rational::new(p, i64::MAX - k)),
        (k(), k()).prop_map(|(k, l)| Rational::new(i64::MAX - k, i64::MAX - l)),
        (k(), k(), any::<bool>()).prop_map(|(k, l, neg)| {
            let r = &Rational::from(i64::MAX - k) * &Rational::from(i64::MAX - l);
            if neg { -r } else { r }
        }),
        (k(), 1i64..=6).prop_map(|(k, d)| -&Rational::new(i64::MIN + k, d)),
    ]
}

/// Small or huge.
fn any_rational() -> impl Strategy<Value = Rational> {
    prop_oneof![small_rational(), huge_rational()]
}

fn xyz() -> [Var; 3] {
    [Var::new("x"), Var::new("y"), Var::new("z")]
}

/// One of `x, y, z`.
fn variable() -> impl Strategy<Value = Var> {
    prop::sample::select(xyz().to_vec())
}

/// A monomial in `x, y, z` of total degree at most 3.
fn monomial() -> impl Strategy<Value = Monomial> {
    let mut all = Vec::new();
    for a in 0..=3u32 {
        for b in 0..=3 - a {
            for c in 0..=3 - a - b {
                all.push((a, b, c));
            }
        }
    }
    prop::sample::select(all).prop_map(|(a, b, c)| {
        let [x, y, z] = xyz();
        Monomial::from_pairs([(x, a), (y, b), (z, c)])
    })
}

/// A polynomial in `x, y, z`: at most 5 terms of degree at most 3 with small
/// rational coefficients.
fn poly() -> impl Strategy<Value = Poly> {
    prop::collection::vec((small_rational(), monomial()), 0..=5).prop_map(|terms| {
        let mut p = Poly::zero();
        for (c, m) in terms {
            p.add_term(m, c);
        }
        p
    })
}

/// A point of `[-2, 2]^3`.
fn point() -> impl Strategy<Value = [f64; 3]> {
    prop::array::uniform3(-2.0f64..2.0)
}

/// A rational point.
fn rational_point() -> impl Strategy<Value = [Rational; 3]> {
    prop::array::uniform3(small_rational())
}

fn eval(p: &Poly, pt: &[f64; 3]) -> f64 {
    p.eval_f64(&xyz(), pt).expect("polynomial in x, y, z")
}

/// `sum |c| |m(pt)|`: the size of the terms, the scale for rounding errors.
fn magnitude(p: &Poly, pt: &[f64; 3]) -> f64 {
    let vars = xyz();
    p.terms()
        .map(|(m, c)| {
            m.pairs().iter().fold(c.to_f64().abs(), |acc, &(v, e)| {
                let i = vars.iter().position(|&w| w == v).expect("x, y or z");
                acc * pt[i].abs().powi(e as i32)
            })
        })
        .sum()
}

/// The tolerance of an `f64` computation whose terms have magnitude `scale`.
fn tol(scale: f64) -> f64 {
    1e-11 * (1.0 + scale)
}

fn eval_exact(p: &Poly, pt: &[Rational; 3]) -> Rational {
    let map: HashMap<Var, Rational> = xyz().into_iter().zip(pt.iter().cloned()).collect();
    p.eval_exact(&map)
        .as_constant()
        .expect("all variables have values")
}

/// The catalogue algebras the Lie-algebra properties run on.
fn algebra_names() -> Vec<String> {
    let mut v: Vec<String> = catalogue::FIXED_NAMES
        .iter()
        .map(|s| s.to_string())
        .collect();
    v.extend((3..=7).map(|n| format!("chained:{n}")));
    v.extend((1..=5).map(|s| format!("free-nilpotent:2,{s}")));
    v.push("free-nilpotent:3,3".to_string());
    v
}

static ALGEBRAS: LazyLock<Vec<LieAlgebra>> = LazyLock::new(|| {
    algebra_names()
        .iter()
        .map(|n| catalogue::by_name(n).unwrap_or_else(|e| panic!("{n}: {e}")))
        .collect()
});

/// A coefficient of a random element: zero a third of the time, so the
/// sparse paths of the bracket are exercised too.
fn coefficient() -> impl Strategy<Value = Rational> {
    prop_oneof![2 => small_rational(), 1 => Just(Rational::ZERO)]
}

/// The index of a catalogue algebra and `k` random elements of it.
fn algebra_with(k: usize) -> impl Strategy<Value = (usize, Vec<Vec<Rational>>)> {
    (0..ALGEBRAS.len()).prop_flat_map(move |i| {
        let n = ALGEBRAS[i].dim();
        (
            Just(i),
            prop::collection::vec(prop::collection::vec(coefficient(), n), k),
        )
    })
}

fn add(x: &[Rational], y: &[Rational]) -> Vec<Rational> {
    x.iter().zip(y).map(|(a, b)| a + b).collect()
}

fn scale(c: &Rational, x: &[Rational]) -> Vec<Rational> {
    x.iter().map(|a| c * a).collect()
}

fn neg(x: &[Rational]) -> Vec<Rational> {
    x.iter().map(|a| -a).collect()
}

fn mat_vec(m: &[Vec<Rational>], v: &[Rational]) -> Vec<Rational> {
    m.iter()
        .map(|row| row.iter().zip(v).map(|(a, b)| a * b).sum())
        .collect()
}

fn mat_mul(a: &[Vec<Rational>], b: &[Vec<Rational>]) -> Vec<Vec<Rational>> {
    let n = b.first().map_or(0, Vec::len);
    a.iter()
        .map(|row| {
            (0..n)
                .map(|j| row.iter().zip(b).map(|(x, r)| x * &r[j]).sum())
                .collect()
        })
        .collect()
}

fn mat_sub(a: &[Vec<Rational>], b: &[Vec<Rational>]) -> Vec<Vec<Rational>> {
    a.iter()
        .zip(b)
        .map(|(r, s)| r.iter().zip(s).map(|(x, y)| x - y).collect())
        .collect()
}

fn trace(a: &[Vec<Rational>]) -> Rational {
    a.iter().enumerate().map(|(i, r)| r[i].clone()).sum()
}

/// `x^T B y`.
fn bilinear(b: &[Vec<Rational>], x: &[Rational], y: &[Rational]) -> Rational {
    x.iter().zip(mat_vec(b, y)).map(|(a, c)| a * &c).sum()
}

fn unit(n: usize, i: usize) -> Vec<Rational> {
    let mut v = vec![Rational::ZERO; n];
    v[i] = Rational::ONE;
    v
}

fn dims(series: &[Subspace]) -> Vec<usize> {
    series.iter().map(Subspace::dim).collect()
}

// ---------------------------------------------------------------------------
// Rational
// ---------------------------------------------------------------------------

/// Whether the value fits the inline representation (both parts in `i64`).
fn fits_inline(r: &Rational) -> bool {
    let (n, d) = r.parts();
    i64::try_from(&n).is_ok() && i64::try_from(&d).is_ok()
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn rational_addition_is_associative_and_commutative(
        a in any_rational(), b in any_rational(), c in any_rational()
    ) {
        prop_assert_eq!(&(&a + &b) + &c, &a + &(&b + &c));
        prop_assert_eq!(&a + &b, &b + &a);
        prop_assert_eq!(&a + &Rational::ZERO, a.clone());
        prop_assert_eq!(&a + &(-&a), Rational::ZERO);
        prop_assert_eq!(&a - &b, &a + &(-&b));
        prop_assert_eq!(&(&a - &b) + &b, a);
    }

    #[test]
    fn rational_multiplication_is_associative_commutative_and_distributive(
        a in any_rational(), b in any_rational(), c in any_rational()
    ) {
        prop_assert_eq!(&(&a * &b) * &c, &a * &(&b * &c));
        prop_assert_eq!(&a * &b, &b * &a);
        prop_assert_eq!(&a * &(&b + &c), &(&a * &b) + &(&a * &c));
        prop_assert_eq!(&a * &Rational::ONE, a.clone());
        prop_assert_eq!(&a * &Rational::ZERO, Rational::ZERO);
    }

    #[test]
    fn rational_inverse_and_division(a in any_rational(), b in any_rational()) {
        match a.recip() {
            None => prop_assert!(a.is_zero()),
            Some(r) => {
                prop_assert_eq!(&a * &r, Rational::ONE);
                prop_assert_eq!(r.recip(), Some(a.clone()));
                prop_assert_eq!(&(&b / &a) * &a, b.clone());
                prop_assert_eq!(a.pow(-2).expect("non-zero"), &r * &r);
            }
        }
        prop_assert_eq!(b.checked_div(&Rational::ZERO), None);
        prop_assert_eq!(a.pow(3).expect("positive power"), &(&a * &a) * &a);
        prop_assert_eq!(a.pow(0), Some(Rational::ONE));
    }

    #[test]
    fn rational_agrees_with_the_big_rational_oracle(a in any_rational(), b in any_rational()) {
        prop_assert_eq!((&a + &b).to_big(), a.to_big() + b.to_big());
        prop_assert_eq!((&a - &b).to_big(), a.to_big() - b.to_big());
        prop_assert_eq!((&a * &b).to_big(), a.to_big() * b.to_big());
        prop_assert_eq!((-&a).to_big(), -a.to_big());
        if !b.is_zero() {
            prop_assert_eq!((&a / &b).to_big(), a.to_big() / b.to_big());
        }
        prop_assert_eq!(a.cmp(&b), a.to_big().cmp(&b.to_big()));
        prop_assert_eq!(Rational::from_big(a.to_big()), a.clone());
    }

    #[test]
    fn rational_representation_is_canonical(a in any_rational(), b in any_rational()) {
        // Small exactly when it fits, whatever operation produced the value:
        // so structural equality is numeric equality.
        for r in [&a + &b, &a - &b, &a * &b, -&a, a.clone()] {
            prop_assert_eq!(r.is_small(), fits_inline(&r), "{}", r);
        }
        prop_assert_eq!(a == b, a.to_big() == b.to_big());
        prop_assert_eq!(a < b, (&b - &a) > Rational::ZERO);
    }

    #[test]
    fn rational_agrees_with_f64_on_small_values(a in small_rational(), b in small_rational()) {
        let (x, y) = (a.to_f64(), b.to_f64());
        let tol = |v: f64| 1e-13 * (1.0 + v.abs());
        prop_assert!(((&a + &b).to_f64() - (x + y)).abs() <= tol(x + y));
        prop_assert!(((&a - &b).to_f64() - (x - y)).abs() <= tol(x - y));
        prop_assert!(((&a * &b).to_f64() - x * y).abs() <= tol(x * y));
        if !b.is_zero() {
            prop_assert!(((&a / &b).to_f64() - x / y).abs() <= tol(x / y));
        }
        prop_assert_eq!(a < b, x < y);
    }

    #[test]
    fn rational_display_parse_round_trip(a in any_rational(), k in 1i64..=50) {
        let text = a.to_string();
        prop_assert_eq!(text.parse::<Rational>().expect("printed rationals parse"), a.clone());
        // An unreduced fraction parses to the reduced value.
        let (n, d) = a.parts();
        let unreduced = format!("{}/{}", n * k, d * k);
        prop_assert_eq!(unreduced.parse::<Rational>().expect("p/q parses"), a);
    }
}

/// `i64::MIN` fits the inline representation, so every way of producing it
/// must give the same (inline) value: equality and hashing are structural.
#[test]
fn rational_i64_min_is_canonical() {
    let direct = Rational::from(i64::MIN);
    let computed = [
        &direct + &Rational::ZERO,
        Rational::new(i64::MIN, 1),
        &q(i64::MIN + 1) - &Rational::ONE,
        -&(&q(i64::MAX) + &Rational::ONE),
        Rational::from_big(direct.to_big()),
    ];
    for c in computed {
        assert_eq!(c.to_big(), direct.to_big());
        assert_eq!(
            c.is_small(),
            direct.is_small(),
            "{c}: inline or not, depending on how it was computed"
        );
        assert_eq!(c, direct);
    }
}

#[test]
fn rational_promotion_at_the_edges() {
    let max = q(i64::MAX);
    let min = q(i64::MIN);
    let sq = &max * &max;
    assert!(!sq.is_small());
    assert_eq!(&sq / &max, max);
    assert!((&sq / &max).is_small());
    let over = &max + &Rational::ONE;
    assert!(!over.is_small());
    assert_eq!(&over - &Rational::ONE, max);
    assert_eq!(-&min, over);
    assert_eq!(&(-&min) + &min, Rational::ZERO);
    // (i64::MAX / 2) + (i64::MAX / 3) has a numerator beyond i64.
    let s = &Rational::new(i64::MAX, 2) + &Rational::new(i64::MAX, 3);
    assert_eq!(
        s.to_big(),
        Rational::new(i64::MAX, 2).to_big() + Rational::new(i64::MAX, 3).to_big()
    );
    assert!(!s.is_small());
    for bad in ["1/0", "x", "", "1/2/3", "1.5"] {
        assert!(bad.parse::<Rational>().is_err(), "{bad}");
    }
}

// ---------------------------------------------------------------------------
// Poly
// ---------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------
// Lie algebras: brackets, ad, Killing form
// ---------------------------------------------------------------------------

proptest! {
    #![proptest_config(config())]

    #[test]
    fn bracket_is_antisymmetric((i, v) in algebra_with(2)) {
        let g = &ALGEBRAS[i];
        let (x, y) = (&v[0], &v[1]);
        prop_assert_eq!(g.bracket(x, y), neg(&g.bracket(y, x)), "{}", g.name());
        prop_assert!(g.bracket(x, x).iter().all(Rational::is_zero), "{}", g.name());
    }

    #[test]
    fn bracket_satisfies_jacobi((i, v) in algebra_with(3)) {
        let g = &ALGEBRAS[i];
        let (x, y, z) = (&v[0], &v[1], &v[2]);
        let j = add(
            &add(&g.bracket(x, &g.bracket(y, z)), &g.bracket(y, &g.bracket(z, x))),
            &g.bracket(z, &g.bracket(x, y)),
        );
        prop_assert!(j.iter().all(Rational::is_zero), "{}: Jacobiator {}", g.name(), g.format_element(&j));
    }

    #[test]
    fn bracket_is_bilinear(
        (i, v) in algebra_with(3), a in small_rational(), b in small_rational()
    ) {
        let g = &ALGEBRAS[i];
        let (x, y, z) = (&v[0], &v[1], &v[2]);
        let comb = add(&scale(&a, x), &scale(&b, y));
        prop_assert_eq!(
            g.bracket(&comb, z),
            add(&scale(&a, &g.bracket(x, z)), &scale(&b, &g.bracket(y, z)))
        );
        prop_assert_eq!(
            g.bracket(z, &comb),
            add(&scale(&a, &g.bracket(z, x)), &scale(&b, &g.bracket(z, y)))
        );
    }

    #[test]
    fn bracket_over_f64_agrees_with_exact((i, v) in algebra_with(2)) {
        let g = &ALGEBRAS[i];
        let (x, y) = (&v[0], &v[1]);
        let exact = g.bracket(x, y);
        let xf: Vec<f64> = x.iter().map(Rational::to_f64).collect();
        let yf: Vec<f64> = y.iter().map(Rational::to_f64).collect();
        let num = g.bracket(&xf, &yf);
        // Scale: sum of |c_ij^k x_i y_j|.
        let n = g.dim();
        let mut mag = 0.0;
        for a in 0..n {
            for b in 0..n {
                for (_, c, _) in g.bracket_entries(a, b) {
                    mag += (c.to_f64() * xf[a] * yf[b]).abs();
                }
            }
        }
        for (e, f) in exact.iter().zip(&num) {
            prop_assert!(abs_diff_eq!(e.to_f64(), *f, epsilon = tol(mag)), "{}: {} vs {}", g.name(), e, f);
        }
    }

    #[test]
    fn bracket_over_poly_agrees_with_exact((i, v) in algebra_with(2)) {
        // The symbolic bracket of generic elements sum u_i a_i, sum w_i a_i,
        // evaluated exactly at u = x, w = y, is the exact bracket [x, y].
        let g = &ALGEBRAS[i];
        let n = g.dim();
        let (u, w) = (Var::indexed("u", n), Var::indexed("w", n));
        let gu: Vec<Poly> = u.iter().map(|&s| Poly::var(s)).collect();
        let gw: Vec<Poly> = w.iter().map(|&s| Poly::var(s)).collect();
        let sym = g.bracket(&gu, &gw);
        let mut at: HashMap<Var, Rational> = HashMap::new();
        for k in 0..n {
            at.insert(u[k], v[0][k].clone());
            at.insert(w[k], v[1][k].clone());
        }
        let evaluated: Vec<Rational> = sym
            .iter()
            .map(|p| p.eval_exact(&at).as_constant().expect("all variables have values"))
            .collect();
        prop_assert_eq!(evaluated, g.bracket(&v[0], &v[1]), "{}", g.name());
        // Each component is bilinear: of degree exactly 1 in u and 1 in w.
        for p in &sym {
            prop_assert!(p.terms().all(|(m, _)| m.degree() == 2
                && u.iter().map(|&s| m.exponent(s)).sum::<u32>() == 1));
        }
        // Constant polynomials bracket like rationals.
        let cx: Vec<Poly> = v[0].iter().cloned().map(Poly::constant).collect();
        let cy: Vec<Poly> = v[1].iter().cloned().map(Poly::constant).collect();
        let consts: Vec<Rational> = g
            .bracket(&cx, &cy)
            .iter()
            .map(|p| p.as_constant().expect("constant"))
            .collect();
        prop_assert_eq!(consts, g.bracket(&v[0], &v[1]));
    }

    #[test]
    fn ad_is_the_bracket_and_a_homomorphism((i, v) in algebra_with(2)) {
        let g = &ALGEBRAS[i];
        let (x, y) = (&v[0], &v[1]);
        let adx = g.ad_of(x);
        prop_assert_eq!(mat_vec(&adx, y), g.bracket(x, y), "{}", g.name());
        // ad([x, y]) = [ad x, ad y] (the Jacobi identity as a statement
        // about matrices).
        let ady = g.ad_of(y);
        prop_assert_eq!(
            g.ad_of(&g.bracket(x, y)),
            mat_sub(&mat_mul(&adx, &ady), &mat_mul(&ady, &adx)),
            "{}", g.name()
        );
        prop_assert_eq!(g.try_bracket(x, y).expect("right lengths"), g.bracket(x, y));
    }

    #[test]
    fn killing_form_is_invariant((i, v) in algebra_with(3)) {
        let g = &ALGEBRAS[i];
        let (x, y, z) = (&v[0], &v[1], &v[2]);
        let b = g.killing_form();
        // B(x, y) = tr(ad x ad y), symmetric.
        prop_assert_eq!(bilinear(&b, x, y), trace(&mat_mul(&g.ad_of(x), &g.ad_of(y))));
        prop_assert_eq!(bilinear(&b, x, y), bilinear(&b, y, x));
        // B([x, y], z) = B(x, [y, z]).
        prop_assert_eq!(
            bilinear(&b, &g.bracket(x, y), z),
            bilinear(&b, x, &g.bracket(y, z)),
            "{}", g.name()
        );
    }
}

/// The ideal generated by `v`: close `<v>` under brackets with `g` (the
/// dimension grows at each step, so at most `dim g` steps).
fn ideal_generated_by(g: &LieAlgebra, v: &[Rational]) -> Subspace {
    let mut ideal = Subspace::span(g.dim(), &[v.to_vec()]);
    for _ in 0..=g.dim() {
        let next = ideal.sum(&g.bracket_span(&g.full(), &ideal));
        if next == ideal {
            return ideal;
        }
        assert!(
            next.dim() > ideal.dim(),
            "{}: the sum lost dimensions",
            g.name()
        );
        ideal = next;
    }
    panic!(
        "{}: the ideal generated by {} does not stabilise",
        g.name(),
        g.format_element(v)
    );
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn quotients_by_generated_ideals((i, v) in algebra_with(3)) {
        // Ideals generated by random elements are rarely spanned by basis
        // elements, so this exercises the reduction modulo the ideal.
        let g = &ALGEBRAS[i];
        // A random central element (combining the centre's basis with the
        // first coordinates of v[0]) spans an ideal on its own; for the
        // free nilpotent algebras it is seldom a coordinate subspace.
        let z = g.center();
        let mut central = vec![Rational::ZERO; g.dim()];
        for (c, b) in v[0].iter().zip(z.basis()) {
            central = add(&central, &scale(c, b));
        }
        let central_ideal = ideal_generated_by(g, &central);
        prop_assert!(central_ideal.dim() <= 1);
        check_quotient(g, &central_ideal, &central, &v[1], &v[2])?;
        let ideal = ideal_generated_by(g, &v[0]);
        check_quotient(g, &ideal, &v[0], &v[1], &v[2])?;
    }
}

/// `g / ideal` is an algebra of the right dimension and the projection
/// `x -> x + ideal` is a homomorphism killing `v` (an element of the ideal).
fn check_quotient(
    g: &LieAlgebra,
    ideal: &Subspace,
    v: &[Rational],
    x: &[Rational],
    y: &[Rational],
) -> Result<(), TestCaseError> {
    prop_assert!(g.is_ideal(ideal));
    if ideal.dim() == g.dim() {
        prop_assert_eq!(g.quotient(ideal), Err(Error::EmptyBasis));
        return Ok(());
    }
    let qt = g.quotient(ideal).expect("an ideal");
    prop_assert_eq!(qt.dim(), g.dim() - ideal.dim());
    let keep = ideal.complement_indices();
    let project = |x: &[Rational]| -> Vec<Rational> {
        let r = ideal.reduce(x);
        keep.iter().map(|&k| r[k].clone()).collect()
    };
    // The projection is a homomorphism with kernel the ideal.
    prop_assert_eq!(
        project(&g.bracket(x, y)),
        qt.bracket(&project(x), &project(y)),
        "{} / <{}>",
        g.name(),
        g.format_element(v)
    );
    prop_assert!(project(v).iter().all(Rational::is_zero));
    // A quotient of a nilpotent algebra is nilpotent of no larger step.
    if let Some(s) = g.step() {
        prop_assert!(qt.step().is_some_and(|t| t <= s));
    }
    Ok(())
}

/// A random change of basis `P = D E_1 ... E_m` of `Q^n`: `D` diagonal with
/// non-zero entries, `E = I + c e_i e_j^T` (`i != j`) elementary.
#[derive(Clone, Debug)]
struct BasisChange {
    diag: Vec<Rational>,
    ops: Vec<(usize, usize, Rational)>,
}

impl BasisChange {
    /// `P x`.
    fn apply(&self, x: &[Rational]) -> Vec<Rational> {
        let mut v = x.to_vec();
        for (i, j, c) in self.ops.iter().rev() {
            v[*i] = &v[*i] + &(c * &v[*j]);
        }
        v.iter().zip(&self.diag).map(|(a, d)| a * d).collect()
    }

    /// `P^-1 y`.
    fn invert(&self, y: &[Rational]) -> Vec<Rational> {
        let mut v: Vec<Rational> = y.iter().zip(&self.diag).map(|(a, d)| a / d).collect();
        for (i, j, c) in &self.ops {
            v[*i] = &v[*i] - &(c * &v[*j]);
        }
        v
    }
}

/// A catalogue algebra, a change of basis and two elements.
fn algebra_with_basis_change() -> impl Strategy<Value = (usize, BasisChange, Vec<Vec<Rational>>)> {
    (0..ALGEBRAS.len()).prop_flat_map(|i| {
        let n = ALGEBRAS[i].dim();
        let op = (0..n, 0..n, nonzero_small_rational())
            .prop_filter_map("i != j", |(i, j, c)| (i != j).then_some((i, j, c)));
        (
            Just(i),
            (
                prop::collection::vec(nonzero_small_rational(), n),
                prop::collection::vec(op, 0..=2 * n),
            )
                .prop_map(|(diag, ops)| BasisChange { diag, ops }),
            prop::collection::vec(prop::collection::vec(coefficient(), n), 2),
        )
    })
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn structure_theory_is_invariant_under_change_of_basis(
        (i, p, v) in algebra_with_basis_change()
    ) {
        // h: the same algebra in the basis b_i = P e_i, from its structure
        // constants [b_i, b_j] = P^-1 [P e_i, P e_j]. Its subspaces are no
        // longer spanned by basis vectors, which exercises the exact linear
        // algebra (kernels, echelon forms, intersections).
        let g = &ALGEBRAS[i];
        let n = g.dim();
        for k in 0..n {
            prop_assert_eq!(p.invert(&p.apply(&unit(n, k))), unit(n, k));
        }
        let c: Vec<Vec<Vec<Rational>>> = (0..n)
            .map(|a| {
                (0..n)
                    .map(|b| p.invert(&g.bracket(&p.apply(&unit(n, a)), &p.apply(&unit(n, b)))))
                    .collect()
            })
            .collect();
        let names: Vec<String> = (1..=n).map(|k| format!("b{k}")).collect();
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        let h = LieAlgebra::from_structure_constants("h", &refs, &c)
            .map_err(|e| TestCaseError::fail(format!("{}: {e}", g.name())))?;
        // P is an isomorphism h -> g.
        prop_assert_eq!(p.apply(&h.bracket(&v[0], &v[1])), g.bracket(&p.apply(&v[0]), &p.apply(&v[1])));
        // Invariants agree.
        prop_assert_eq!(dims(&h.lower_central_series()), dims(&g.lower_central_series()), "{}", g.name());
        prop_assert_eq!(dims(&h.derived_series()), dims(&g.derived_series()), "{}", g.name());
        prop_assert_eq!(dims(&h.upper_central_series()), dims(&g.upper_central_series()), "{}", g.name());
        prop_assert_eq!((h.step(), h.is_solvable()), (g.step(), g.is_solvable()));
        // Subspaces correspond under P: centre and every series term.
        let image = |s: &Subspace| {
            Subspace::span(n, &s.basis().iter().map(|b| p.apply(b)).collect::<Vec<_>>())
        };
        prop_assert_eq!(image(&h.center()), g.center(), "{}", g.name());
        for (a, b) in h.lower_central_series().iter().zip(&g.lower_central_series()) {
            prop_assert_eq!(&image(a), b);
        }
        for (a, b) in h.upper_central_series().iter().zip(&g.upper_central_series()) {
            prop_assert_eq!(&image(a), b);
        }
        // The centre really is central, in the new basis too.
        for z in h.center().basis() {
            for k in 0..n {
                prop_assert!(h.bracket(z, &unit(n, k)).iter().all(Rational::is_zero));
            }
        }
        // Killing form: B_h(x, y) = B_g(P x, P y).
        let (bh, bg) = (h.killing_form(), g.killing_form());
        prop_assert_eq!(bilinear(&bh, &v[0], &v[1]), bilinear(&bg, &p.apply(&v[0]), &p.apply(&v[1])));
        // Quotient by the centre: same dimension and step.
        if let Ok(qh) = h.quotient(&h.center()) {
            let qg = g.quotient(&g.center()).expect("same dimension of centre");
            prop_assert_eq!((qh.dim(), qh.step()), (qg.dim(), qg.step()));
        }
    }
}

#[test]
fn ad_matrices_follow_the_column_convention() {
    for g in ALGEBRAS.iter() {
        let n = g.dim();
        for i in 0..n {
            let ad = g.ad(i);
            assert_eq!(ad, g.ad_of(&unit(n, i)), "{}", g.name());
            for j in 0..n {
                let col: Vec<Rational> = (0..n).map(|k| ad[k][j].clone()).collect();
                assert_eq!(
                    col,
                    g.bracket_basis(i, j),
                    "{}: column {j} of ad(a{})",
                    g.name(),
                    i + 1
                );
                assert_eq!(col, g.bracket(&unit(n, i), &unit(n, j)));
            }
        }
    }
}

#[test]
fn catalogue_algebras_rebuild_from_their_structure_constants() {
    for g in ALGEBRAS.iter() {
        let n = g.dim();
        let c: Vec<Vec<Vec<Rational>>> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| (0..n).map(|k| g.structure_constant(i, j, k)).collect())
                    .collect()
            })
            .collect();
        let basis: Vec<&str> = g.basis().iter().map(String::as_str).collect();
        let h = LieAlgebra::from_structure_constants("copy", &basis, &c)
            .unwrap_or_else(|e| panic!("{}: {e}", g.name()));
        assert_eq!(&h, g);
        // And from its non-zero brackets.
        let h2 = LieAlgebra::from_brackets("copy", &basis, &g.nonzero_brackets()).expect("valid");
        assert_eq!(&h2, g);
    }
}

#[test]
fn killing_form_of_semisimple_and_nilpotent_algebras() {
    // Cartan's criteria: nilpotent algebras have B = 0 (all ad x nilpotent),
    // so(3) and sl(2) have a non-degenerate B.
    for g in ALGEBRAS.iter() {
        let b = g.killing_form();
        let rank = Subspace::span(g.dim(), &b).dim();
        if g.is_nilpotent() {
            assert_eq!(rank, 0, "{}", g.name());
        }
        if ["so3", "sl2"].contains(&g.name()) {
            assert_eq!(rank, 3, "{}", g.name());
        }
    }
}

/// Two random subspaces of `Q^n` that share a random part: spans of
/// `A + C` and `B + C`.
fn subspace_pair() -> impl Strategy<Value = (usize, Vec<Vec<Rational>>, Vec<Vec<Rational>>)> {
    (2usize..=6).prop_flat_map(|n| {
        let vecs = move |k| prop::collection::vec(prop::collection::vec(coefficient(), n), 0..=k);
        (Just(n), vecs(3), vecs(3), vecs(2)).prop_map(|(n, mut a, mut b, c)| {
            a.extend(c.iter().cloned());
            b.extend(c);
            (n, a, b)
        })
    })
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn subspace_sum_and_intersection((n, a, b) in subspace_pair(), x in prop::collection::vec(small_rational(), 6)) {
        let (u, w) = (Subspace::span(n, &a), Subspace::span(n, &b));
        let (s, i) = (u.sum(&w), u.intersection(&w));
        // Grassmann's formula, and the inclusions.
        prop_assert_eq!(s.dim() + i.dim(), u.dim() + w.dim());
        prop_assert!(i.is_subspace_of(&u) && i.is_subspace_of(&w));
        prop_assert!(u.is_subspace_of(&s) && w.is_subspace_of(&s));
        prop_assert_eq!(&u.intersection(&u), &u);
        prop_assert_eq!(&w.intersection(&u), &i);
        // Every spanning vector is contained, with coordinates that rebuild it.
        for v in &a {
            let c = u.coordinates(v).expect("in the span");
            let mut rebuilt = vec![Rational::ZERO; n];
            for (ci, row) in c.iter().zip(u.basis()) {
                rebuilt = add(&rebuilt, &scale(ci, row));
            }
            prop_assert_eq!(&rebuilt, v);
        }
        // reduce is linear, vanishes exactly on the subspace, and is a projection.
        let x = &x[..n];
        let r = u.reduce(x);
        prop_assert_eq!(u.contains(x), r.iter().all(Rational::is_zero));
        prop_assert_eq!(u.reduce(&r), r.clone());
        prop_assert!(u.contains(&add(x, &neg(&r))));
        prop_assert_eq!(u.dim() + u.complement_indices().len(), n);
        prop_assert_eq!(u.sum(&Subspace::coordinate(n, &u.complement_indices())), Subspace::full(n));
    }
}

// ---------------------------------------------------------------------------
// Structure theory
// ---------------------------------------------------------------------------

#[test]
fn chained_algebras_series() {
    for n in 3..=12 {
        let g = catalogue::by_name(&format!("chained:{n}")).expect("N >= 3");
        assert!(g.is_nilpotent() && g.is_solvable(), "chained:{n}");
        assert_eq!(g.step(), Some(n - 1), "chained:{n}");
        // [N, N-2, N-3, ..., 1, 0]: [g,g] = <a3..aN>, then one less each time.
        let mut expected = vec![n];
        expected.extend((0..=n - 2).rev());
        assert_eq!(dims(&g.lower_central_series()), expected, "chained:{n}");
        let z = g.center();
        assert_eq!(z.dim(), 1, "chained:{n}");
        assert_eq!(
            z,
            Subspace::coordinate(n, &[n - 1]),
            "chained:{n}: the centre is <aN>"
        );
        // Derived series: [g,g] = <a3..aN> is abelian.
        assert_eq!(dims(&g.derived_series()), vec![n, n - 2, 0], "chained:{n}");
    }
}

#[test]
fn free_nilpotent_graded_dimensions() {
    // Witt's numbers for two generators: 2, 1, 2, 3, 6, 9.
    let witt_two = [2, 1, 2, 3, 6, 9];
    for (k, &w) in witt_two.iter().enumerate() {
        assert_eq!(witt_dimension(2, k + 1), w);
    }
    for s in 1..=6 {
        let f = free_nilpotent(2, s).expect("valid parameters");
        let g = &f.algebra;
        assert_eq!(
            g.dim(),
            witt_two[..s].iter().sum::<usize>(),
            "free-nilpotent:2,{s}"
        );
        assert_eq!(g.step(), Some(s), "free-nilpotent:2,{s}");
        let lcs = g.lower_central_series();
        assert_eq!(lcs.len(), s + 1);
        assert_eq!(lcs[s].dim(), 0);
        for k in 1..=s {
            let graded = lcs[k - 1].dim() - lcs[k].dim();
            assert_eq!(
                graded,
                witt_dimension(2, k),
                "free-nilpotent:2,{s}: g_{k}/g_{}",
                k + 1
            );
            assert_eq!(graded, witt_two[k - 1]);
            // g_k is spanned by the basis elements of degree >= k.
            let high: Vec<usize> = (0..g.dim()).filter(|&i| f.degrees[i] >= k).collect();
            assert_eq!(
                lcs[k - 1],
                Subspace::coordinate(g.dim(), &high),
                "free-nilpotent:2,{s}, k = {k}"
            );
        }
        assert_eq!(
            catalogue::by_name(&format!("free-nilpotent:2,{s}")).expect("valid"),
            *g
        );
    }
}

#[test]
fn free_nilpotent_three_generators_step_three() {
    let f = free_nilpotent(3, 3).expect("valid parameters");
    let g = &f.algebra;
    // Witt's numbers for three generators: 3, 3, 8.
    assert_eq!([1, 2, 3].map(|k| witt_dimension(3, k)), [3, 3, 8]);
    assert_eq!(g.dim(), 14);
    assert_eq!(g.step(), Some(3));
    assert_eq!(dims(&g.lower_central_series()), vec![14, 11, 8, 0]);
    assert_eq!(g.center().dim(), 8);
    check_lyndon_brackets(&f);
    check_lyndon_brackets(&free_nilpotent(2, 6).expect("valid parameters"));
}

/// Each basis element `a_i` is the iterated bracket of generators that
/// `brackets[i]` prints (e.g. `[a1,[a1,a2]]`): evaluate that bracket with the
/// algebra's own structure constants and compare with `a_i`; its degree is
/// the length of its Lyndon word and the number of generators in it.
fn check_lyndon_brackets(f: &lie_core::free_nilpotent::FreeNilpotent) {
    fn eval(g: &LieAlgebra, s: &str) -> (Vec<Rational>, usize) {
        if let Some(inner) = s.strip_prefix('[').and_then(|t| t.strip_suffix(']')) {
            // Split at the top-level comma.
            let mut depth = 0;
            let at = inner
                .char_indices()
                .find(|&(_, c)| {
                    match c {
                        '[' => depth += 1,
                        ']' => depth -= 1,
                        _ => {}
                    }
                    c == ',' && depth == 0
                })
                .map(|(i, _)| i)
                .expect("a top-level comma");
            let (l, dl) = eval(g, &inner[..at]);
            let (r, dr) = eval(g, &inner[at + 1..]);
            (g.bracket(&l, &r), dl + dr)
        } else {
            (unit(g.dim(), g.index_of(s).expect("a generator")), 1)
        }
    }
    let g = &f.algebra;
    for (i, b) in f.brackets.iter().enumerate() {
        let (v, degree) = eval(g, b);
        assert_eq!(v, unit(g.dim(), i), "{}: a{} = {b}", g.name(), i + 1);
        assert_eq!(
            (degree, f.words[i].len()),
            (f.degrees[i], f.degrees[i]),
            "{b}"
        );
    }
}

/// `h(3) + R`: nilpotent, but its centre `<a3, a4>` is larger than the last
/// non-zero term `<a3>` of the lower central series.
fn heisenberg_plus_line() -> LieAlgebra {
    LieAlgebra::builder("h3+R", &["a1", "a2", "a3", "a4"])
        .bracket("a1", "a2", "a3")
        .build()
        .expect("valid")
}

#[test]
fn quotients_by_the_lower_central_series() {
    let mut algebras: Vec<LieAlgebra> = ALGEBRAS.clone();
    algebras.push(catalogue::by_name("chained:12").expect("valid"));
    algebras.push(catalogue::by_name("free-nilpotent:2,6").expect("valid"));
    algebras.push(heisenberg_plus_line());
    for g in &algebras {
        let lcs = g.lower_central_series();
        // g / g_1 = g / g has no basis.
        assert_eq!(g.quotient(&lcs[0]), Err(Error::EmptyBasis), "{}", g.name());
        for (k, gk) in lcs.iter().enumerate().skip(1) {
            let qt = g
                .quotient(gk)
                .unwrap_or_else(|e| panic!("{}: g / g_{}: {e}", g.name(), k + 1));
            assert_eq!(qt.dim(), g.dim() - gk.dim(), "{}", g.name());
            let keep = gk.complement_indices();
            let names: Vec<&str> = keep.iter().map(|&i| g.basis()[i].as_str()).collect();
            assert_eq!(qt.basis(), names.as_slice());
            // The projection is a homomorphism on every pair of basis elements.
            let project = |v: &[Rational]| -> Vec<Rational> {
                let r = gk.reduce(v);
                keep.iter().map(|&i| r[i].clone()).collect()
            };
            let n = g.dim();
            for i in 0..n {
                for j in 0..n {
                    assert_eq!(
                        project(&g.bracket_basis(i, j)),
                        qt.bracket(&project(&unit(n, i)), &project(&unit(n, j))),
                        "{}: g / g_{}",
                        g.name(),
                        k + 1
                    );
                }
            }
            if g.is_nilpotent() {
                // g / g_(k+1) is nilpotent of step k.
                assert_eq!(qt.step(), Some(k), "{}: g / g_{}", g.name(), k + 1);
                if gk.dim() == 0 {
                    assert_eq!(&qt, g);
                }
            }
        }
    }
}

#[test]
fn quotient_by_a_non_coordinate_ideal() {
    // In h(3) + R, <a3 - a4> is a central ideal; modulo it a3 = a4, so the
    // quotient on the classes of a1, a2, a4 is h(3) with [a1,a2] = a4.
    let g = heisenberg_plus_line();
    let ideal = Subspace::span(4, &[g.parse_element("a3 - a4").expect("valid")]);
    let qt = g.quotient(&ideal).expect("central, hence an ideal");
    assert_eq!(qt.basis(), ["a1", "a2", "a4"]);
    let expected = LieAlgebra::builder("h", &["a1", "a2", "a4"])
        .bracket("a1", "a2", "a4")
        .build()
        .expect("valid");
    assert_eq!(qt, expected);
    // And a centre that is not spanned by basis vectors: [a1,a3] = a2,
    // [a1,a4] = a2 has centre <a2, a3 - a4>.
    let g = LieAlgebra::builder("n", &["a1", "a2", "a3", "a4"])
        .bracket("a1", "a3", "a2")
        .bracket("a1", "a4", "a2")
        .build()
        .expect("valid");
    let z = Subspace::span(
        4,
        &[
            g.parse_element("a2").expect("valid"),
            g.parse_element("a3 - a4").expect("valid"),
        ],
    );
    assert_eq!(g.center(), z);
}

#[test]
fn centre_and_the_last_term_of_the_lower_central_series() {
    let mut algebras: Vec<LieAlgebra> = ALGEBRAS.clone();
    algebras.extend((8..=12).map(|n| catalogue::chained(n).expect("valid")));
    algebras.push(catalogue::by_name("free-nilpotent:2,6").expect("valid"));
    for g in &algebras {
        let z = g.center();
        // The centre: every element of it brackets to zero with the basis.
        for v in z.basis() {
            for j in 0..g.dim() {
                assert!(
                    g.bracket(v, &unit(g.dim(), j))
                        .iter()
                        .all(Rational::is_zero)
                );
            }
        }
        let Some(s) = g.step() else { continue };
        let lcs = g.lower_central_series();
        let last = &lcs[s - 1];
        // The last non-zero term is central (a theorem) ...
        assert!(last.is_subspace_of(&z), "{}", g.name());
        // ... and for the catalogue algebras the centre lies in it too:
        // free nilpotent and chained algebras have centre = top term.
        assert!(
            z.is_subspace_of(last),
            "{}: centre {:?}",
            g.name(),
            z.basis()
        );
        // Upper central series: same length, reaches g, and g_(i+1) ⊂ z_(s-i).
        let ucs = g.upper_central_series();
        assert_eq!(ucs.len(), s + 1, "{}", g.name());
        assert_eq!(ucs[s], g.full());
        assert_eq!(ucs[1], z);
        for (i, gi) in lcs.iter().enumerate() {
            assert!(
                gi.is_subspace_of(&ucs[s - i]),
                "{}: g_{} in z_{}",
                g.name(),
                i + 1,
                s - i
            );
        }
    }
    // Not a general fact: in h(3) + R the centre is bigger than g_2.
    let h = heisenberg_plus_line();
    let lcs = h.lower_central_series();
    assert!(lcs[1].is_subspace_of(&h.center()));
    assert_eq!((h.center().dim(), lcs[1].dim()), (2, 1));
    assert!(!h.center().is_subspace_of(&lcs[1]));
}

#[test]
fn non_nilpotent_catalogue_algebras() {
    for (name, solvable) in [
        ("se2", true),
        ("aff1", true),
        ("so3", false),
        ("sl2", false),
    ] {
        let g = catalogue::by_name(name).expect("valid");
        assert!(!g.is_nilpotent() && g.step().is_none(), "{name}");
        assert_eq!(g.is_solvable(), solvable, "{name}");
        // The lower central series stabilises at a non-zero term that is its
        // own bracket with g.
        let lcs = g.lower_central_series();
        let last = lcs.last().expect("non-empty");
        assert!(last.dim() > 0);
        assert_eq!(&g.bracket_span(&g.full(), last), last, "{name}");
    }
}

// ---------------------------------------------------------------------------
// Error paths
// ---------------------------------------------------------------------------

#[test]
fn jacobi_violation_names_the_triple() {
    // Only the triple (b, c, d) fails: [b,[c,d]] + [c,[d,b]] + [d,[b,c]]
    // = [b,b] + [c,d] + [d,d] = b.
    let e = LieAlgebra::builder("bad", &["a", "b", "c", "d"])
        .bracket("b", "c", "d")
        .bracket("c", "d", "b")
        .bracket("d", "b", "d")
        .build()
        .expect_err("Jacobi fails");
    match &e {
        Error::Jacobi { a, b, c, value } => {
            assert_eq!((a.as_str(), b.as_str(), c.as_str()), ("b", "c", "d"), "{e}");
            assert_eq!(value, "b", "{e}");
        }
        other => panic!("expected a Jacobi error, got {other}"),
    }
    assert!(e.to_string().contains("(b, c, d)"), "{e}");
}

#[test]
fn inconsistent_duplicate_brackets() {
    let e = LieAlgebra::builder("bad", &["a", "b", "c"])
        .bracket("a", "b", "c")
        .bracket("b", "a", "c")
        .build()
        .expect_err("[b,a] must be -c");
    assert!(matches!(e, Error::InconsistentBracket { .. }), "{e}");
    let text = e.to_string();
    assert!(
        text.contains("[a,b] = c") && text.contains("[b,a] = c"),
        "{text}"
    );
    // A consistent duplicate is fine.
    assert!(
        LieAlgebra::builder("ok", &["a", "b", "c"])
            .bracket("a", "b", "c")
            .bracket("b", "a", "-c")
            .build()
            .is_ok()
    );
}

#[test]
fn unknown_basis_names() {
    let e = LieAlgebra::builder("bad", &["a", "b"])
        .bracket("a", "q", "b")
        .build()
        .expect_err("q is not in the basis");
    assert!(
        matches!(&e, Error::UnknownBasisName { name, .. } if name == "q"),
        "{e}"
    );
    // In a value, the parser names the column of the unknown name.
    let e = LieAlgebra::builder("bad", &["a", "b"])
        .bracket("a", "b", "a + q")
        .build()
        .expect_err("q is not in the basis");
    match &e {
        Error::Parse { context, source } => {
            assert_eq!(source.column, 5, "{e}");
            assert!(context.contains("[a,b]"), "{e}");
        }
        other => panic!("expected a parse error, got {other}"),
    }
    let g = catalogue::heisenberg();
    assert!(matches!(
        g.index_of("a9"),
        Err(Error::UnknownBasisName { .. })
    ));
    assert!(g.span_of_names(&["a1", "b"]).is_err());
    assert!(g.parse_element("a1 + b").is_err());
    assert_eq!(
        g.parse_element("2*a1 - a3/2").expect("valid"),
        vec![q(2), q(0), Rational::new(-1, 2)]
    );
}

#[test]
fn duplicate_and_invalid_basis_names() {
    let e = LieAlgebra::builder("bad", &["a", "b", "a"])
        .build()
        .expect_err("duplicate");
    assert_eq!(
        e,
        Error::DuplicateBasisName {
            name: "a".into(),
            first: 1,
            second: 3
        }
    );
    let e = LieAlgebra::builder("bad", &["a", "b-c"])
        .build()
        .expect_err("not a name");
    assert!(
        matches!(&e, Error::InvalidBasisName { name } if name == "b-c"),
        "{e}"
    );
}

#[test]
fn malformed_bracket_values_report_the_column() {
    for (value, column) in [("a +", 4), ("a + * b", 5), ("(a", 3), ("a $", 3), ("2a", 2)] {
        let e = LieAlgebra::builder("bad", &["a", "b"])
            .bracket("a", "b", value)
            .build()
            .expect_err("malformed");
        match &e {
            Error::Parse { source, .. } => assert_eq!(source.column, column, "'{value}': {e}"),
            other => panic!("'{value}': expected a parse error, got {other}"),
        }
        assert!(e.to_string().contains(&format!("column {column}")), "{e}");
    }
    let e = LieAlgebra::builder("bad", &["a", "b"])
        .bracket("a", "b", "a*b")
        .build()
        .expect_err("not linear");
    assert!(
        matches!(&e, Error::NotLinear { term, .. } if term == "a*b"),
        "{e}"
    );
}

#[test]
fn empty_basis() {
    assert_eq!(
        LieAlgebra::builder("e", &[]).build(),
        Err(Error::EmptyBasis)
    );
    assert_eq!(
        LieAlgebra::from_brackets("e", &[], &[]),
        Err(Error::EmptyBasis)
    );
    assert_eq!(
        LieAlgebra::from_structure_constants("e", &[], &[]),
        Err(Error::EmptyBasis)
    );
}

#[test]
fn bad_catalogue_parameters() {
    let e = catalogue::by_name("chained:2").expect_err("N >= 3");
    assert!(
        matches!(&e, Error::CatalogueParameter { name, .. } if name == "chained:2"),
        "{e}"
    );
    assert!(e.to_string().contains("N >= 3"), "{e}");
    let e = catalogue::by_name("free-nilpotent:0,3").expect_err("G >= 1");
    assert!(
        matches!(&e, Error::CatalogueParameter { name, .. } if name == "free-nilpotent:0,3"),
        "{e}"
    );
    assert!(e.to_string().contains("generator"), "{e}");
    assert!(matches!(
        catalogue::by_name("free-nilpotent:2,0"),
        Err(Error::CatalogueParameter { .. })
    ));
    let e = catalogue::by_name("so4").expect_err("unknown");
    assert!(
        matches!(&e, Error::UnknownAlgebra { name, .. } if name == "so4"),
        "{e}"
    );
}

#[test]
fn not_ideal_and_not_subalgebra_name_the_bracket() {
    let g4 = catalogue::rigid_body();
    let a1 = g4.span_of_names(&["a1"]).expect("valid");
    let e = g4.quotient(&a1).expect_err("<a1> is not an ideal");
    assert!(matches!(e, Error::NotIdeal { .. }), "{e}");
    let a12 = g4.span_of_names(&["a1", "a2"]).expect("valid");
    let e = g4.check_subalgebra(&a12).expect_err("[a1,a2] = a3");
    assert!(
        matches!(&e, Error::NotSubalgebra { value, .. } if value == "a3"),
        "{e}"
    );
    let e = g4
        .try_bracket(&[q(1)], &[q(1), q(2), q(3), q(4)])
        .expect_err("wrong length");
    assert_eq!(
        e,
        Error::Dimension {
            what: "a vector".into(),
            expected: 4,
            got: 1
        }
    );
}

#[test]
fn missing_spec_file() {
    let path = std::path::Path::new("/nonexistent-lie-tests-dir/spec.toml");
    let e = Spec::from_file(path).expect_err("no such file");
    assert!(
        matches!(&e, Error::Io { file, .. } if file == "/nonexistent-lie-tests-dir/spec.toml"),
        "{e}"
    );
    assert!(
        e.to_string()
            .contains("/nonexistent-lie-tests-dir/spec.toml"),
        "{e}"
    );
}

#[test]
fn spec_errors_report_their_line() {
    // The same bad entry after 0..6 comment lines: the reported line moves
    // with it.
    for pad in 0..6 {
        let comments = "# a comment\n".repeat(pad);
        let text = format!(
            "basis = [\"a\", \"b\"]\n{comments}[brackets]\n\"[a,b]\" = \"a\"\n\"[a,c]\" = \"b\"\n"
        );
        let want_line = pad + 4;
        let e = Spec::parse(&text, "f.toml").expect_err("c is not in the basis");
        match &e {
            Error::Spec {
                file, line, column, ..
            } => {
                assert_eq!(
                    (file.as_str(), *line, *column),
                    ("f.toml", want_line, 1),
                    "{e}"
                );
            }
            other => panic!("expected a spec error, got {other}"),
        }
        assert!(
            e.to_string().starts_with(&format!("f.toml:{want_line}:1:")),
            "{e}"
        );
        // An expression error inside a value: the line and the column of the
        // offending character in the file.
        let text = format!("basis = [\"a\", \"b\"]\n{comments}[brackets]\n\"[a,b]\" = \"a + $\"\n");
        let bad_line = text.lines().nth(pad + 2).expect("the bracket line");
        let want_col = bad_line.find('$').expect("has $") + 1;
        let e = Spec::parse(&text, "f.toml").expect_err("'$'");
        match &e {
            Error::Spec { line, column, .. } => {
                assert_eq!((*line, *column), (pad + 3, want_col), "{e}")
            }
            other => panic!("expected a spec error, got {other}"),
        }
    }
    // And from a real file, whose name is in the message.
    let path = std::env::temp_dir().join(format!("lie-tests-bad-spec-{}.toml", std::process::id()));
    std::fs::write(&path, "name = \"bad\"\nbasis = [\"x\", \"y\", \"z\"]\n[brackets]\n\"[x,y]\" = \"z\"\n\"[y,z]\" = \"x\"\n\"[z,x]\" = \"z\"\n")
        .expect("temp dir is writable");
    let e = Spec::from_file(&path).expect_err("Jacobi fails");
    std::fs::remove_file(&path).ok();
    let text = e.to_string();
    assert!(text.starts_with(&path.display().to_string()), "{text}");
    assert!(
        text.contains("Jacobi") && text.contains("(x, y, z)"),
        "{text}"
    );
    assert!(matches!(e, Error::Spec { line: 3, .. }), "{text}");
}
