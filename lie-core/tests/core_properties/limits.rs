//! Limits of the expression syntax and of polynomial arithmetic: nesting
//! deeper than the parser's limit, exponents past `u32::MAX` and powers
//! with too many terms are errors with a column, never a crash or a
//! wrapped exponent; just under each limit the input is accepted. And the
//! sparse structure constants: an abelian algebra of thousands of
//! dimensions and `chained:N` are analysed from their non-zero entries.

use lie_core::{Error, LieAlgebra, Poly, catalogue, parse_poly};

#[test]
fn nesting_up_to_the_limit_parses_and_deeper_is_an_error() {
    let nested = |d: usize| format!("{}x{}", "(".repeat(d), ")".repeat(d));
    assert_eq!(parse_poly(&nested(256), None).unwrap().to_string(), "x");
    let e = parse_poly(&nested(257), None).unwrap_err();
    assert!(e.message.contains("nesting deeper than 256"), "{e}");
    assert_eq!(e.column, 257);
    // Far deeper: the same error at once, not a stack overflow.
    let e = parse_poly(&nested(100_000), None).unwrap_err();
    assert!(e.message.contains("nesting"), "{e}");
    // Signs nest too.
    assert_eq!(
        parse_poly(&format!("{}x", "-".repeat(256)), None)
            .unwrap()
            .to_string(),
        "x"
    );
    assert!(parse_poly(&format!("{}x", "-".repeat(100_000)), None).is_err());
}

#[test]
fn exponents_never_wrap() {
    // (((x^1000)^1000)^1000)^4 = x^4e9 fits u32; ^5 does not.
    let ok = parse_poly("(((x^1000)^1000)^1000)^4", None).unwrap();
    assert_eq!(ok.degree(), Some(4_000_000_000));
    let e = parse_poly("(((x^1000)^1000)^1000)^5", None).unwrap_err();
    assert!(e.message.contains("too large"), "{e}");
    // The column of the power's '^'.
    assert_eq!(e.column, 23);
    let e = parse_poly("((x^1000)^1000)^1000 * ((x^1000)^1000)^1000 * ((x^1000)^1000)^1000 * ((x^1000)^1000)^1000 * ((x^1000)^1000)^1000", None).unwrap_err();
    assert!(e.message.contains("degree"), "{e}");
    let x = Poly::named("x");
    let big = x.checked_pow(u32::MAX).unwrap();
    assert!(matches!(
        big.checked_mul(&x),
        Err(Error::PolynomialSize { what: "degree", .. })
    ));
}

#[test]
fn powers_with_too_many_terms_are_refused_before_the_work() {
    // (x + y)^100 has 101 terms: fine. (x + y + z + w)^1000 has
    // C(1003, 3) ~ 1.7e8: refused at once.
    assert_eq!(parse_poly("(x + y)^100", None).unwrap().n_terms(), 101);
    let e = parse_poly("(x + y + z + w)^1000", None).unwrap_err();
    assert!(e.message.contains("terms"), "{e}");
}

#[test]
fn sparse_tables_analyse_large_abelian_and_chained_algebras() {
    let n = 3000;
    let names: Vec<String> = (1..=n).map(|i| format!("e{i}")).collect();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let g = LieAlgebra::from_brackets("abelian", &refs, &[]).unwrap();
    assert!(g.is_abelian() && g.is_nilpotent() && g.is_solvable());
    assert_eq!(g.step(), Some(1));
    assert_eq!(g.center().dim(), n);
    assert_eq!(g.lower_central_series().len(), 2);
    let c = catalogue::chained(120).unwrap();
    assert_eq!(c.step(), Some(119));
    assert_eq!(c.center().dim(), 1);
    assert_eq!(
        c.derived_series()
            .iter()
            .map(|s| s.dim())
            .collect::<Vec<_>>(),
        vec![120, 118, 0]
    );
    assert_eq!(c.upper_central_series().len(), 120);
}
