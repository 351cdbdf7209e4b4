//! Lie algebras: brackets, ad, Killing form.

use super::*;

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
            central = add(&central, &scale(c, &b));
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
                prop_assert!(h.bracket(&z, &unit(n, k)).iter().all(Rational::is_zero));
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
                rebuilt = add(&rebuilt, &scale(ci, &row));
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

    #[test]
    fn sparse_echelon_is_the_dense_rref((n, a, b) in subspace_pair()) {
        // The sparse span is the reduced row echelon form of Gaussian
        // elimination on the dense matrix (unique, so equal entry by entry).
        let mut rows = a.clone();
        rows.extend(b.iter().cloned());
        let u = Subspace::span(n, &rows);
        let (rref, pivots) = lie_core::linalg::rref(rows.clone(), n);
        prop_assert_eq!(u.basis(), rref);
        prop_assert_eq!(u.pivots(), pivots.as_slice());
        // The same vectors given sparsely, in reverse entry order, span the
        // same subspace.
        let sparse: Vec<Vec<(usize, Rational)>> = rows
            .iter()
            .map(|v| v.iter().cloned().enumerate().filter(|(_, x)| !x.is_zero()).rev().collect())
            .collect();
        prop_assert_eq!(&Subspace::span_sparse(n, sparse), &u);
        // The annihilator is the kernel of the rows: complementary dimension,
        // orthogonal to every row, and its own annihilator is the row space.
        let ker = u.annihilator();
        prop_assert_eq!(ker.dim() + u.dim(), n);
        for k in ker.basis() {
            for r in &rows {
                let dot = k.iter().zip(r).fold(Rational::ZERO, |s, (x, y)| &s + &(x * y));
                prop_assert!(dot.is_zero());
            }
        }
        prop_assert_eq!(&ker.annihilator(), &u);
    }
}

/// A bracket `[a_i, a_j]` by its non-zero `(k, c_ij^k)`.
type Bracket = (usize, usize, Vec<(usize, Rational)>);

/// The non-zero `(i, x_i)` of a dense vector, in increasing `i`.
fn to_sparse(x: &[Rational]) -> Vec<(usize, Rational)> {
    x.iter()
        .enumerate()
        .filter(|(_, c)| !c.is_zero())
        .map(|(i, c)| (i, c.clone()))
        .collect()
}

/// A random nilpotent algebra of step 2: `p` generators `x_i` and `q`
/// central `z_k`, `[x_i, x_j] = sum_k c_ij^k z_k` with random constants
/// (the Jacobi identity holds, every triple bracket being zero).
fn step_two_algebra() -> impl Strategy<Value = LieAlgebra> {
    (2usize..=4, 1usize..=3).prop_flat_map(|(p, q)| {
        let pairs = p * (p - 1) / 2;
        prop::collection::vec(prop::collection::vec(small_rational(), q), pairs).prop_map(
            move |consts| {
                let n = p + q;
                let names: Vec<String> = (1..=p)
                    .map(|i| format!("x{i}"))
                    .chain((1..=q).map(|k| format!("z{k}")))
                    .collect();
                let basis: Vec<&str> = names.iter().map(String::as_str).collect();
                let mut brackets = Vec::new();
                let mut c = consts.into_iter();
                for i in 0..p {
                    for j in i + 1..p {
                        let mut v = vec![Rational::ZERO; n];
                        for (k, ck) in c.next().expect("one per pair").into_iter().enumerate() {
                            v[p + k] = ck;
                        }
                        brackets.push((i, j, v));
                    }
                }
                LieAlgebra::from_brackets("step2", &basis, &brackets).expect("step 2 is Lie")
            },
        )
    })
}

proptest! {
    #![proptest_config(config())]

    /// The sparse bracket is the dense one, on the catalogue's algebras.
    #[test]
    fn sparse_bracket_is_the_dense_bracket((i, v) in algebra_with(2)) {
        let g = &ALGEBRAS[i];
        let (x, y) = (&v[0], &v[1]);
        let dense = g.bracket(x, y);
        prop_assert_eq!(g.bracket_sparse(&to_sparse(x), &to_sparse(y)).unwrap(), to_sparse(&dense), "{}", g.name());
        // y in any order gives the same.
        let mut rev = to_sparse(y);
        rev.reverse();
        prop_assert_eq!(g.bracket_sparse(&to_sparse(x), &rev).unwrap(), to_sparse(&dense));
        // The sparse table is the dense brackets of the basis, [e_i, e_j]
        // for i < j, with the zero ones absent.
        let table: Vec<Bracket> = g
            .bracket_table()
            .map(|(i, j, e)| (i, j, e.iter().map(|(k, c, _)| (*k, c.clone())).collect()))
            .collect();
        let n = g.dim();
        let basis = |i: usize| -> Vec<Rational> {
            (0..n).map(|k| if k == i { Rational::ONE } else { Rational::ZERO }).collect()
        };
        let from_dense: Vec<Bracket> = (0..n)
            .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
            .map(|(i, j)| (i, j, to_sparse(&g.bracket(&basis(i), &basis(j)))))
            .filter(|(_, _, b)| !b.is_empty())
            .collect();
        prop_assert!(table.iter().all(|(_, _, b)| !b.is_empty()), "{}", g.name());
        prop_assert_eq!(table, from_dense, "{}", g.name());
    }

    /// The same on random nilpotent structure constants.
    #[test]
    fn sparse_bracket_is_the_dense_bracket_on_random_algebras(
        g in step_two_algebra(),
        x in prop::collection::vec(small_rational(), 7),
        y in prop::collection::vec(small_rational(), 7),
    ) {
        let n = g.dim();
        let (x, y) = (&x[..n], &y[..n]);
        let dense = g.bracket(x, y);
        prop_assert_eq!(g.bracket_sparse(&to_sparse(x), &to_sparse(y)).unwrap(), to_sparse(&dense));
    }

    /// An unsorted `x`, a repeated index or an index out of range is the
    /// typed error naming the position, never a panic or a wrong bracket.
    #[test]
    fn sparse_bracket_checks_its_input((i, v) in algebra_with(1), swap in any::<bool>()) {
        let g = &ALGEBRAS[i];
        let x = to_sparse(&v[0]);
        let unit = [(0, Rational::ONE)];
        if x.len() >= 2 {
            let mut bad = x.clone();
            if swap { bad.swap(0, 1) } else { bad[1].0 = bad[0].0 }
            let e = g.bracket_sparse(&bad, &unit).unwrap_err();
            prop_assert!(matches!(e, Error::SparseVector { .. }), "{e}");
            prop_assert!(e.to_string().contains("position 1"), "{e}");
        }
        let out = [(g.dim(), Rational::ONE)];
        let e = g.bracket_sparse(&out, &unit);
        prop_assert!(matches!(e, Err(Error::SparseVector { .. })), "{:?}", e);
        let e = g.bracket_sparse(&unit, &out);
        prop_assert!(matches!(e, Err(Error::SparseVector { .. })), "{:?}", e);
    }
}
