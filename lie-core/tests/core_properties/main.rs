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

mod brackets;
mod central_extensions;
mod errors;
mod expressions;
mod fuzz;
mod limits;
mod polynomials;
mod rationals;
mod structure;
