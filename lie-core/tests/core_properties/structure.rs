//! Structure theory.

use super::*;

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
                    g.bracket(&v, &unit(g.dim(), j))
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
