//! Property tests of central extensions and 2-cocycles.
//!
//! On catalogue algebras (every fixed name, `chained:3..7`,
//! `free-nilpotent:2,1..4`, `free-nilpotent:3,2`) and random central
//! elements and linear forms:
//!
//! - the cocycle of `g` as a central extension of `g / <z>` satisfies the
//!   cocycle condition, and `[x, y]_g = [x, y]_h + ω(x, y) z` on the basis
//!   of the quotient;
//! - a coboundary `(x, y) -> f([x, y])` is a cocycle and is recognised as
//!   trivial; adding one to a cocycle keeps its class;
//! - on an abelian algebra no non-zero form is a coboundary;
//! - the paper's two extensions of `h(3)` are not equivalent.

use std::sync::LazyLock;

use lie_core::{Error, LieAlgebra, Rational, catalogue, linalg};
use proptest::prelude::*;

/// The algebras the properties run on, built once.
static ALGEBRAS: LazyLock<Vec<LieAlgebra>> = LazyLock::new(|| {
    let mut names: Vec<String> = catalogue::FIXED_NAMES
        .iter()
        .map(|s| s.to_string())
        .collect();
    names.extend((3..=7).map(|n| format!("chained:{n}")));
    names.extend((1..=4).map(|s| format!("free-nilpotent:2,{s}")));
    names.push("free-nilpotent:3,2".into());
    names
        .iter()
        .map(|n| catalogue::by_name(n).expect("catalogue name"))
        .collect()
});

fn small_rational() -> impl Strategy<Value = Rational> {
    (-6i64..=6, 1i64..=4).prop_map(|(p, d)| Rational::new(p, d))
}

/// An algebra of [`ALGEBRAS`] and `len` random rationals.
fn algebra_and_coefficients(len: usize) -> impl Strategy<Value = (LieAlgebra, Vec<Rational>)> {
    (
        0..ALGEBRAS.len(),
        prop::collection::vec(small_rational(), len),
    )
        .prop_map(|(i, c)| (ALGEBRAS[i].clone(), c))
}

/// A non-zero central element of `g` from the coefficients `c` on a basis
/// of the centre, if the centre is not zero.
fn central_element(g: &LieAlgebra, c: &[Rational]) -> Option<Vec<Rational>> {
    let z = g.center();
    if z.dim() == 0 {
        return None;
    }
    let mut v = linalg::combine(c, &z.basis(), g.dim());
    if v.iter().all(Rational::is_zero) {
        v = z.basis()[0].clone();
    }
    Some(v)
}

fn add(a: &[Vec<Rational>], b: &[Vec<Rational>]) -> Vec<Vec<Rational>> {
    a.iter()
        .zip(b)
        .map(|(ra, rb)| ra.iter().zip(rb).map(|(x, y)| x + y).collect())
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn central_extension_cocycles_are_cocycles((g, c) in algebra_and_coefficients(8)) {
        let Some(z) = central_element(&g, &c) else { return Ok(()); };
        if g.dim() == 1 {
            prop_assert!(matches!(g.central_extension_cocycle(&z), Err(Error::EmptyBasis)));
            return Ok(());
        }
        let ext = g.central_extension_cocycle(&z).unwrap();
        let h = &ext.quotient;
        prop_assert_eq!(h.dim(), g.dim() - 1);
        prop_assert!(h.is_cocycle(&ext.cocycle).unwrap(), "{}", g.name());
        // [x, y]_g = [x, y]_h + ω(x, y) z, with h's basis inside g by name.
        let n = g.dim();
        let embed: Vec<usize> = h.basis().iter().map(|b| g.index_of(b).unwrap()).collect();
        for p in 0..h.dim() {
            for q in 0..h.dim() {
                let in_h = h.bracket_basis(p, q);
                let mut rebuilt = vec![Rational::ZERO; n];
                for (k, c) in in_h.iter().enumerate() {
                    rebuilt[embed[k]] = c.clone();
                }
                for (r, zk) in rebuilt.iter_mut().zip(&z) {
                    *r = &*r + &(&ext.cocycle[p][q] * zk);
                }
                prop_assert_eq!(rebuilt, g.bracket_basis(embed[p], embed[q]), "{}", g.name());
            }
        }
    }

    #[test]
    fn coboundaries_are_trivial((g, c) in algebra_and_coefficients(40)) {
        let n = g.dim();
        let f = &c[..n.min(c.len())];
        if f.len() < n {
            return Ok(());
        }
        let delta = g.coboundary(f).unwrap();
        prop_assert!(g.is_cocycle(&delta).unwrap(), "{}", g.name());
        prop_assert!(g.is_coboundary(&delta).unwrap(), "{}", g.name());
        let zero = vec![vec![Rational::ZERO; n]; n];
        prop_assert!(g.cohomologous(&delta, &zero).unwrap());
        // Adding a coboundary keeps the class of an extension's cocycle.
        if let Some(z) = central_element(&g, &c[n..]) {
            if let Ok(ext) = g.central_extension_cocycle(&z) {
                let h = &ext.quotient;
                let fh = &c[..h.dim()];
                let shifted = add(&ext.cocycle, &h.coboundary(fh).unwrap());
                prop_assert!(h.is_cocycle(&shifted).unwrap());
                prop_assert!(h.cohomologous(&ext.cocycle, &shifted).unwrap());
            }
        }
    }

    #[test]
    fn abelian_algebras_have_no_coboundaries(
        n in 2usize..6,
        c in prop::collection::vec(small_rational(), 15),
    ) {
        let names: Vec<String> = (1..=n).map(|i| format!("e{i}")).collect();
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        let g = LieAlgebra::from_brackets("abelian", &refs, &[]).unwrap();
        let mut form = vec![vec![Rational::ZERO; n]; n];
        let mut it = c.iter();
        for i in 0..n {
            for j in i + 1..n {
                let v = it.next().cloned().unwrap_or(Rational::ZERO);
                form[j][i] = -&v;
                form[i][j] = v;
            }
        }
        prop_assert!(g.is_cocycle(&form).unwrap());
        let zero = form.iter().flatten().all(Rational::is_zero);
        prop_assert_eq!(g.is_coboundary(&form).unwrap(), zero);
    }
}

#[test]
fn the_papers_extensions_of_h3_are_not_equivalent() {
    let a4 = linalg::unit(4, 3);
    let g4 = catalogue::rigid_body()
        .central_extension_cocycle(&a4)
        .unwrap();
    let car = catalogue::kinematic_car()
        .central_extension_cocycle(&a4)
        .unwrap();
    assert_eq!(g4.quotient, catalogue::heisenberg());
    assert_eq!(car.quotient, catalogue::heisenberg());
    let h = &g4.quotient;
    assert!(!h.cohomologous(&g4.cocycle, &car.cocycle).unwrap());
    // The difference is (a2, a3) -> 1.
    let q = |n: i64| Rational::from(n);
    assert_eq!(&g4.cocycle[1][2] - &car.cocycle[1][2], q(1));
    assert_eq!(&g4.cocycle[0][2] - &car.cocycle[0][2], q(0));
    // A form that is not antisymmetric is neither a cocycle nor a coboundary.
    let mut skew = vec![vec![q(0); 3]; 3];
    skew[0][1] = q(1);
    assert!(!h.is_cocycle(&skew).unwrap());
    assert!(!h.is_coboundary(&skew).unwrap());
}
