//! The built-in actions.

use super::*;

/// An action under test: its polynomial formulas, its fundamental fields
/// (the closure's fields for actions recovered from fields), the algebra
/// they realise, and the compiled group law.
pub(super) struct Case {
    pub(super) name: String,
    pub(super) action: PolynomialAction,
    pub(super) fields: Vec<VectorField>,
    pub(super) algebra: LieAlgebra,
    pub(super) product: CompiledPolys,
}

impl Case {
    fn compose(&self, g: &[f64], h: &[f64]) -> Vec<f64> {
        let input: Vec<f64> = g.iter().chain(h).copied().collect();
        self.product.eval(&input)
    }
    fn group_dim(&self) -> usize {
        self.algebra.dim()
    }
    fn space_dim(&self) -> usize {
        self.action.state().len()
    }
}

fn parse_fields(state: &[&str], fields: &[Vec<String>]) -> Vec<VectorField> {
    fields
        .iter()
        .map(|c| {
            let refs: Vec<&str> = c.iter().map(String::as_str).collect();
            VectorField::parse(state, &refs).unwrap()
        })
        .collect()
}

/// Input fields of the systems: the rigid body (vf_1st_real_pl_rb_2osc),
/// the chained form on `R^N` (X1 = d_x1 + x2 d_x3 + ... + x_(N-1) d_xN,
/// X2 = d_x2) and the Brockett integrator (X1 = d_x - y d_z, X2 = d_y + x
/// d_z).
fn system_inputs() -> Vec<(String, Vec<VectorField>)> {
    let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    let mut out = vec![(
        "rigid-body".to_string(),
        parse_fields(
            &["x1", "x2", "theta"],
            &[s(&["1", "0", "-x2^2"]), s(&["0", "1", "x1^2"])],
        ),
    )];
    for n in 3..=6 {
        let names: Vec<String> = (1..=n).map(|i| format!("x{i}")).collect();
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        let mut x1 = vec!["1".to_string(), "0".to_string()];
        for k in 3..=n {
            x1.push(format!("x{}", k - 1));
        }
        let mut x2 = vec!["0".to_string(); n];
        x2[1] = "1".into();
        out.push((format!("chained:{n}"), parse_fields(&refs, &[x1, x2])));
    }
    out.push((
        "brockett".to_string(),
        parse_fields(
            &["x", "y", "z"],
            &[s(&["1", "0", "-y"]), s(&["0", "1", "x"])],
        ),
    ));
    out
}

pub(super) static CASES: LazyLock<Vec<Case>> = LazyLock::new(|| {
    let mut cases = Vec::new();
    for (name, inputs) in system_inputs() {
        let closure = lie_closure(&inputs, 16).unwrap_or_else(|e| panic!("{name}: {e}"));
        let n = closure.fields.len();
        for coords in [Coordinates::First, Coordinates::second(n)] {
            let kind = coords.kind_name();
            let action = action_from_fields(&closure.fields, &closure.algebra, coords)
                .unwrap_or_else(|e| panic!("{name} ({kind}): {e}"));
            let product = action.group().compiled_compose().clone();
            cases.push(Case {
                name: format!("{name} ({kind} kind)"),
                fields: closure.fields.clone(),
                algebra: closure.algebra.clone(),
                action,
                product,
            });
        }
    }
    let quotients: [(&str, LieAlgebra, &[usize]); 3] = [
        ("rigid-body", catalogue::rigid_body(), &[3]),
        ("chained:4", catalogue::chained(4).unwrap(), &[3]),
        ("rigid-body", catalogue::rigid_body(), &[2, 3]),
    ];
    for (name, g, sub) in quotients {
        for coords in [Coordinates::First, Coordinates::second(g.dim())] {
            let kind = coords.kind_name();
            let m =
                Quotient::new(&g, sub, coords).unwrap_or_else(|e| panic!("{name}/{sub:?}: {e}"));
            let action = m.action().clone();
            let product = action.group().compiled_compose().clone();
            cases.push(Case {
                name: format!("{name} / {sub:?} ({kind} kind)"),
                fields: action.fundamental_fields(),
                algebra: g.clone(),
                action,
                product,
            });
        }
    }
    cases
});

#[test]
fn all_built_in_actions_are_constructed() {
    // 6 systems x 2 kinds + 3 quotients x 2 kinds.
    assert_eq!(CASES.len(), 18);
    for case in CASES.iter() {
        assert_eq!(case.action.group_dim(), case.group_dim(), "{}", case.name);
        assert_eq!(case.fields.len(), case.group_dim(), "{}", case.name);
        // The exact fundamental fields are the fields the action was
        // recovered from.
        assert_eq!(
            case.action.fundamental_fields(),
            case.fields,
            "{}",
            case.name
        );
    }
    // Closure dimensions: rigid body 4, chained:N N, Brockett 3; quotient
    // spaces have dimension dim g - dim h.
    let dims: Vec<(usize, usize)> = CASES
        .iter()
        .map(|c| (c.group_dim(), c.space_dim()))
        .collect();
    assert_eq!(
        dims,
        vec![
            (4, 3),
            (4, 3),
            (3, 3),
            (3, 3),
            (4, 4),
            (4, 4),
            (5, 5),
            (5, 5),
            (6, 6),
            (6, 6),
            (3, 3),
            (3, 3),
            (4, 3),
            (4, 3),
            (4, 3),
            (4, 3),
            (4, 2),
            (4, 2),
        ]
    );
}

proptest! {
    #![proptest_config(config(48))]

    /// `Phi(e, x) = x` and `Phi(g, Phi(h, x)) = Phi(gh, x)` in `f64`, with
    /// `act_f64` and the compiled group law, also via `check_axioms_at`, and
    /// the generic `Action::act` over `f64` agrees with `act_f64`.
    #[test]
    fn action_axioms(g in group_element(), h in group_element(), x in point()) {
        for case in CASES.iter() {
            let (n, m) = (case.group_dim(), case.space_dim());
            let (g, h, x) = (&g[..n], &h[..n], &x[..m]);
            let phi = &case.action;
            let e = vec![0.0; n];
            let ex = phi.act_f64(&e, x).unwrap();
            prop_assert!(abs_diff_eq!(ex[..], x[..], epsilon = 1e-14), "{}: Phi(e, x) = {ex:?}, x = {x:?}", case.name);
            let left = phi.act_f64(g, &phi.act_f64(h, x).unwrap()).unwrap();
            let gh = case.compose(g, h);
            let right = phi.act_f64(&gh, x).unwrap();
            prop_assert!(abs_diff_eq!(left[..], right[..], epsilon = 1e-11 * (1.0 + max_abs(&right))), "{}: {left:?} vs {right:?} at g = {g:?}, h = {h:?}, x = {x:?}", case.name);
            let generic: Vec<f64> = phi.act::<f64>(g, x);
            prop_assert!(abs_diff_eq!(generic[..], phi.act_f64(g, x).unwrap()[..], epsilon = 1e-12 * (1.0 + max_abs(&generic))));
            let samples = vec![(g.to_vec(), h.to_vec(), x.to_vec())];
            let checked = check_axioms_at(phi, |a, b| case.compose(a, b), &samples, 1e-11);
            prop_assert!(checked.is_ok(), "{}: {:?}", case.name, checked);
        }
    }

    /// `X_a(x) = d/dt Phi(exp(-t a_a), x)`: central differences
    /// `(Phi(-h e_a, x) - Phi(h e_a, x)) / 2h` and automatic differentiation
    /// (`fundamental_field_at`, to 1e-12) against the exact fields.
    #[test]
    fn fundamental_fields_match_the_action(x in point()) {
        let step = 1e-4;
        for case in CASES.iter() {
            let (n, m) = (case.group_dim(), case.space_dim());
            let x = &x[..m];
            for a in 0..n {
                let exact = case.fields[a].eval(x).unwrap();
                let mut minus = vec![0.0; n];
                minus[a] = -step;
                let mut plus = vec![0.0; n];
                plus[a] = step;
                let fm = case.action.act_f64(&minus, x).unwrap();
                let fp = case.action.act_f64(&plus, x).unwrap();
                let fd: Vec<f64> = fm.iter().zip(&fp).map(|(u, v)| (u - v) / (2.0 * step)).collect();
                prop_assert!(abs_diff_eq!(fd[..], exact[..], epsilon = 1e-6 * (1.0 + max_abs(&exact))), "{} X{}: fd {fd:?} vs {exact:?}", case.name, a + 1);
                let ad = fundamental_field_at(&case.action, a, x).unwrap();
                prop_assert!(abs_diff_eq!(ad[..], exact[..], epsilon = 1e-12 * (1.0 + max_abs(&exact))), "{} X{}: ad {ad:?} vs {exact:?}", case.name, a + 1);
            }
        }
    }

    /// `[X_a, X_b] = X_[a_a, a_b]` at a point, numerically: the bracket from
    /// central differences of the AD fields, `DX_b X_a - DX_a X_b`, against
    /// `sum_k c_ab^k X_k`.
    #[test]
    fn bracket_relations_numerically(x in point()) {
        for case in CASES.iter().filter(|c| c.group_dim() <= 4) {
            let (n, m) = (case.group_dim(), case.space_dim());
            let x = &x[..m];
            let field_at = |a: usize, y: &[f64]| fundamental_field_at(&case.action, a, y).unwrap();
            let jac = |a: usize| -> Vec<Vec<f64>> { numeric_jacobian(|y| field_at(a, y), x, 1e-5) };
            let values: Vec<Vec<f64>> = (0..n).map(|a| field_at(a, x)).collect();
            let jacs: Vec<Vec<Vec<f64>>> = (0..n).map(jac).collect();
            for a in 0..n {
                for b in a + 1..n {
                    let lhs: Vec<f64> = (0..m)
                        .map(|i| (0..m).map(|j| values[a][j] * jacs[b][i][j] - values[b][j] * jacs[a][i][j]).sum())
                        .collect();
                    let rhs: Vec<f64> = (0..m)
                        .map(|i| (0..n).map(|k| case.algebra.structure_constant(a, b, k).to_f64() * values[k][i]).sum())
                        .collect();
                    prop_assert!(abs_diff_eq!(lhs[..], rhs[..], epsilon = 1e-6 * (1.0 + max_abs(&rhs))), "{} [X{}, X{}]: {lhs:?} vs {rhs:?}", case.name, a + 1, b + 1);
                }
            }
        }
    }
}

/// `d f_i / d x_j` by central differences.
pub(super) fn numeric_jacobian(f: impl Fn(&[f64]) -> Vec<f64>, x: &[f64], h: f64) -> Vec<Vec<f64>> {
    let m = f(x).len();
    let mut jac = vec![vec![0.0; x.len()]; m];
    for j in 0..x.len() {
        let mut xp = x.to_vec();
        xp[j] += h;
        let mut xm = x.to_vec();
        xm[j] -= h;
        let (fp, fm) = (f(&xp), f(&xm));
        for i in 0..m {
            jac[i][j] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    jac
}

/// `[X_a, X_b] = X_[a_a, a_b]` exactly, for every built-in action: the
/// library's `check_bracket_relations`, and the combination written here
/// from the structure constants `c_ab^k`.
#[test]
fn bracket_relations_exactly() {
    for case in CASES.iter() {
        case.action
            .check_bracket_relations()
            .unwrap_or_else(|e| panic!("{}: {e}", case.name));
        let n = case.group_dim();
        let state = case.action.state().to_vec();
        for a in 0..n {
            for b in 0..n {
                let lhs = bracket(&case.fields[a], &case.fields[b]);
                let c: Vec<Rational> = (0..n)
                    .map(|k| case.algebra.structure_constant(a, b, k))
                    .collect();
                let rhs = VectorField::combination(&state, &c, &case.fields).unwrap();
                assert_eq!(lhs, rhs, "{}: [X{}, X{}]", case.name, a + 1, b + 1);
            }
        }
    }
}

/// Every `G/H` with `h` spanned by basis elements, for rigid-body,
/// chained:4 and chained:5, in both kinds of coordinates.
static QUOTIENTS: LazyLock<Vec<(String, Quotient)>> = LazyLock::new(|| {
    let mut out = Vec::new();
    for (name, g) in [
        ("rigid-body", catalogue::rigid_body()),
        ("chained:4", catalogue::chained(4).unwrap()),
        ("chained:5", catalogue::chained(5).unwrap()),
    ] {
        let n = g.dim();
        for mask in 1u32..(1 << n) - 1 {
            let sub: Vec<usize> = (0..n).filter(|i| mask & (1 << i) != 0).collect();
            if !g.is_subalgebra(&Subspace::coordinate(n, &sub)) {
                continue;
            }
            for coords in [Coordinates::First, Coordinates::second(n)] {
                let kind = coords.kind_name();
                let m = Quotient::new(&g, &sub, coords)
                    .unwrap_or_else(|e| panic!("{name} / {sub:?} ({kind}): {e}"));
                out.push((format!("{name} / {sub:?} ({kind} kind)"), m));
            }
        }
    }
    out
});

#[test]
fn every_coordinate_subalgebra_gives_a_quotient() {
    // Proper non-zero coordinate subalgebras: rigid-body 9 (6 without a1,
    // and {a1}, {a1,a4}, {a1,a3,a4}), chained:4 10 (7 + 3), chained:5 19
    // (15 + 4); two kinds each.
    assert_eq!(QUOTIENTS.len(), 2 * (9 + 10 + 19));
    for (name, m) in QUOTIENTS.iter() {
        let phi = m.action();
        phi.check_axioms().unwrap_or_else(|e| panic!("{name}: {e}"));
        phi.check_bracket_relations()
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let n = phi.group().dim();
        let k = m.complement().len();
        assert_eq!(k + m.subgroup().len(), n);
        assert_eq!(phi.state().len(), k, "{name}");
        // The base point y = 0 is the coset H: the fields of h vanish there,
        // and the complement's fields are -d_(y_k) (the section is the
        // identity to first order).
        let f = phi.fundamental_fields();
        let zero = vec![0.0; k];
        for &a in m.subgroup() {
            assert!(
                f[a].eval(&zero).unwrap().iter().all(|&v| v == 0.0),
                "{name}: X{} at 0",
                a + 1
            );
        }
        for (slot, &a) in m.complement().iter().enumerate() {
            let mut e = vec![0.0; k];
            e[slot] = -1.0;
            assert_eq!(f[a].eval(&zero).unwrap(), e, "{name}: X{} at 0", a + 1);
        }
    }
}

proptest! {
    #![proptest_config(config(32))]

    /// `Phi(g, y)` has the coordinates of `g g_1(y)` on the complement:
    /// `g g_1(y) = g_1(Phi(g, y)) h(z)` with `z` from the factorisation;
    /// and the f64 axioms hold.
    #[test]
    fn quotient_actions_factor_through_the_section(g in group_element(), h in group_element(), y in point()) {
        for (name, m) in QUOTIENTS.iter() {
            let phi = m.action();
            let group = phi.group();
            let n = group.dim();
            let k = m.complement().len();
            let (g, h, y) = (&g[..n], &h[..n], &y[..k]);
            let product = group.compiled_compose();
            let (fy, fz) = m.factorisation();
            let factor_y = group.compile_in_x(fy);
            let factor_z = group.compile_in_x(fz);
            let place = |slots: &[usize], values: &[f64]| -> Vec<f64> {
                let mut v = vec![0.0; n];
                for (i, &slot) in slots.iter().enumerate() {
                    v[slot] = values[i];
                }
                v
            };
            let compose = |a: &[f64], b: &[f64]| -> Vec<f64> {
                let input: Vec<f64> = a.iter().chain(b).copied().collect();
                product.eval(&input)
            };
            let gg1 = compose(g, &place(m.complement(), y));
            let image = phi.act_f64(g, y).unwrap();
            prop_assert!(abs_diff_eq!(factor_y.eval(&gg1)[..], image[..], epsilon = 1e-11 * (1.0 + max_abs(&image))), "{name}: {image:?}");
            let z = factor_z.eval(&gg1);
            let rebuilt = compose(&place(m.complement(), &image), &place(m.subgroup(), &z));
            prop_assert!(abs_diff_eq!(rebuilt[..], gg1[..], epsilon = 1e-11 * (1.0 + max_abs(&gg1))), "{name}: {rebuilt:?} vs {gg1:?}");
            let samples = vec![(g.to_vec(), h.to_vec(), y.to_vec())];
            let r = check_axioms_at(phi, compose, &samples, 1e-11);
            prop_assert!(r.is_ok(), "{name}: {:?}", r);
        }
    }
}

/// All permutations of `0..n`.
fn permutations(n: usize) -> Vec<Vec<usize>> {
    if n == 0 {
        return vec![vec![]];
    }
    let mut out = Vec::new();
    for p in permutations(n - 1) {
        for k in 0..=p.len() {
            let mut q = p.clone();
            q.insert(k, n - 1);
            out.push(q);
        }
    }
    out
}

/// `action_from_fields` in coordinates of the second kind in *every* order
/// of the product, for the rigid body, chained:3, chained:4 and Brockett.
static ORDER_CASES: LazyLock<Vec<Case>> = LazyLock::new(|| {
    let mut cases = Vec::new();
    for (name, inputs) in system_inputs() {
        let closure = lie_closure(&inputs, 16).unwrap();
        let n = closure.fields.len();
        if n > 4 {
            continue;
        }
        for order in permutations(n) {
            let coords = Coordinates::Second {
                order: order.clone(),
            };
            let action = action_from_fields(&closure.fields, &closure.algebra, coords)
                .unwrap_or_else(|e| panic!("{name} {order:?}: {e}"));
            let product = action.group().compiled_compose().clone();
            cases.push(Case {
                name: format!("{name} (second kind, order {order:?})"),
                fields: closure.fields.clone(),
                algebra: closure.algebra.clone(),
                action,
                product,
            });
        }
    }
    cases
});

proptest! {
    #![proptest_config(config(32))]

    #[test]
    fn actions_in_every_second_kind_order(g in group_element(), h in group_element(), x in point()) {
        prop_assert_eq!(ORDER_CASES.len(), 24 + 6 + 24 + 6);
        for case in ORDER_CASES.iter() {
            let (n, m) = (case.group_dim(), case.space_dim());
            let (g, h, x) = (&g[..n], &h[..n], &x[..m]);
            prop_assert_eq!(case.action.fundamental_fields(), case.fields.clone(), "{}", &case.name);
            let left = case.action.act_f64(g, &case.action.act_f64(h, x).unwrap()).unwrap();
            let right = case.action.act_f64(&case.compose(g, h), x).unwrap();
            prop_assert!(abs_diff_eq!(left[..], right[..], epsilon = 1e-11 * (1.0 + max_abs(&right))), "{}: {left:?} vs {right:?}", &case.name);
            // exp(s a_a) has coordinates s e_a in every order, so
            // Phi(s e_a, x) is the flow of X_a for time -s.
            for a in 0..n {
                let mut ga = vec![0.0; n];
                ga[a] = g[a];
                let moved = case.action.act_f64(&ga, x).unwrap();
                let back = {
                    let mut gb = vec![0.0; n];
                    gb[a] = -g[a];
                    case.action.act_f64(&gb, &moved).unwrap()
                };
                prop_assert!(abs_diff_eq!(back[..], x[..], epsilon = 1e-11 * (1.0 + max_abs(x))), "{}", &case.name);
            }
        }
    }
}
