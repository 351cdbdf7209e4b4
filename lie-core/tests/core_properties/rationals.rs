//! Rational.

use super::*;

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
