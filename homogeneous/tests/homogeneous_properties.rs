//! Property tests of `lie-homogeneous`.
//!
//! What is checked, on bounded random inputs (proptest):
//!
//! - [`VectorField`] algebra on random polynomial fields (2–3 state
//!   variables, components of degree <= 3 with small rational coefficients):
//!   antisymmetry, Jacobi, bilinearity of the bracket, the Leibniz rule
//!   `X(fg) = X(f) g + f X(g)` for [`VectorField::apply`], and the bracket at
//!   a point against `DY X - DX Y` computed by forward-mode automatic
//!   differentiation (so the sign convention
//!   `[X,Y]^i = X^j d_j Y^i - Y^j d_j X^i` is pinned down independently).
//! - [`FieldSpan`]: `coefficients` reconstructs random combinations; a field
//!   with a monomial outside the span is rejected.
//! - Built-in actions — `action_from_fields` on the Lie closure of the rigid
//!   body's fields, of the chained form on `R^N` (`N = 3..6`) and of the
//!   Brockett integrator, in coordinates of the first and second kind, and
//!   the [`Quotient`] actions `rigid-body / <a4>`, `chained:4 / <a4>`,
//!   `rigid-body / <a3, a4>` in both kinds: the axioms `Phi(e, x) = x` and
//!   `Phi(g, Phi(h, x)) = Phi(gh, x)` in `f64` with the compiled group law,
//!   also through [`check_axioms_at`]; fundamental fields against central
//!   finite differences of the action and against [`fundamental_field_at`]
//!   (automatic differentiation); `[X_a, X_b] = X_[a_a, a_b]` exactly
//!   (the library's check and one written here from the structure constants)
//!   and numerically (finite differences of the AD fields).
//! - The Lie closure of random generating combinations of a known algebra's
//!   fields recovers its dimension, step and lower central series.
//! - Numeric actions written here over num-dual numbers: `SE(2)` on the plane
//!   and `Aff(1)` on the line, in coordinates of the second kind, against the
//!   built-in matrix representations and [`NumericGroup::compose`].
//! - Bad input: every error names what is wrong.

use std::collections::HashMap;
use std::sync::LazyLock;

use approx::abs_diff_eq;
use lie_core::{CompiledPolys, LieAlgebra, Monomial, Poly, Rational, Subspace, Var, catalogue};
use lie_groups::{Coordinates, ExactGroup, GroupLaw, MatrixRepresentation, NumericGroup};
use lie_homogeneous::{
    Action, Axiom, FieldSpan, HomogeneousError, PolynomialAction, Quotient, VectorField,
    action_from_fields, check_axioms_at, flow, fundamental_field_at, lie_closure,
};
use num_dual::{Dual64, DualNum};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

// ---------------------------------------------------------------------------
// Configuration and strategies
// ---------------------------------------------------------------------------

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/proptest-regressions/homogeneous_properties.txt"
        )))),
        ..ProptestConfig::default()
    }
}

fn q(n: i64) -> Rational {
    Rational::from(n)
}

/// `p/d` with `|p| <= 5`, `1 <= d <= 4`.
fn small_rational() -> impl Strategy<Value = Rational> {
    (-5i64..=5, 1i64..=4).prop_map(|(p, d)| Rational::new(p, d))
}

/// A non-zero `p/d` with `1 <= |p| <= 5`, `1 <= d <= 4`.
fn nonzero_rational() -> impl Strategy<Value = Rational> {
    (1i64..=5, any::<bool>(), 1i64..=4)
        .prop_map(|(p, neg, d)| Rational::new(if neg { -p } else { p }, d))
}

/// All monomials of total degree <= 3 in `vars`.
fn monomials_up_to_3(vars: &[Var]) -> Vec<Monomial> {
    let mut out = vec![Monomial::one()];
    let mut frontier = vec![Monomial::one()];
    for _ in 0..3 {
        let mut next = Vec::new();
        for m in &frontier {
            for &v in vars {
                let w = m.mul(&Monomial::var(v));
                if !out.contains(&w) && !next.contains(&w) {
                    next.push(w);
                }
            }
        }
        out.extend(next.iter().cloned());
        frontier = next;
    }
    out
}

fn state(n: usize) -> Vec<Var> {
    Var::indexed("x", n)
}

/// A polynomial in `x1..xn` with at most 3 terms of degree <= 3.
fn poly(n: usize) -> impl Strategy<Value = Poly> {
    let monos = monomials_up_to_3(&state(n));
    let len = monos.len();
    prop::collection::vec((small_rational(), 0..len), 0..=3).prop_map(move |terms| {
        let mut p = Poly::zero();
        for (c, i) in terms {
            p.add_term(monos[i].clone(), c);
        }
        p
    })
}

/// A random polynomial vector field on `x1..xn`.
fn field(n: usize) -> impl Strategy<Value = VectorField> {
    prop::collection::vec(poly(n), n)
        .prop_map(move |comps| VectorField::new(&state(n), comps).unwrap())
}

/// `k` fields on a random state of 2 or 3 variables.
fn fields(k: usize) -> impl Strategy<Value = (usize, Vec<VectorField>)> {
    (2usize..=3).prop_flat_map(move |n| (Just(n), prop::collection::vec(field(n), k)))
}

/// A point of `R^6` (truncated to the dimension needed) in `[-2, 2]^6`.
fn point() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-2.0f64..2.0, 6)
}

/// Group coordinates in `[-1.2, 1.2]^6` (truncated to the dimension).
fn group_element() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-1.2f64..1.2, 6)
}

fn max_abs(a: &[f64]) -> f64 {
    a.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

fn bracket(x: &VectorField, y: &VectorField) -> VectorField {
    x.bracket(y).expect("same state")
}

fn add(x: &VectorField, y: &VectorField) -> VectorField {
    x.add(y).expect("same state")
}

// ---------------------------------------------------------------------------
// The built-in actions
// ---------------------------------------------------------------------------

/// An action under test: its polynomial formulas, its fundamental fields
/// (the closure's fields for actions recovered from fields), the algebra
/// they realise, and the compiled group law.
struct Case {
    name: String,
    action: PolynomialAction,
    fields: Vec<VectorField>,
    algebra: LieAlgebra,
    product: CompiledPolys,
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

static CASES: LazyLock<Vec<Case>> = LazyLock::new(|| {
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
fn numeric_jacobian(f: impl Fn(&[f64]) -> Vec<f64>, x: &[f64], h: f64) -> Vec<Vec<f64>> {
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

// ---------------------------------------------------------------------------
// The closure of random generating combinations
// ---------------------------------------------------------------------------

fn lcs_dims(g: &LieAlgebra) -> Vec<usize> {
    g.lower_central_series().iter().map(|s| s.dim()).collect()
}

proptest! {
    #![proptest_config(config(32))]

    /// With `X1..Xn` the fields of the rigid body, chained:N (N = 3..6) or
    /// Brockett closure, `Y1 = X1 + sum_(k>=3) c_k X_k` and
    /// `Y2 = e X1 + X2 + sum_(k>=3) d_k X_k` still generate: their closure
    /// has the same dimension, step and lower central series, its fields lie
    /// in the span of the `X`s, and its structure constants are those of its
    /// fields' brackets.
    #[test]
    fn closure_of_random_generators(
        c in prop::collection::vec(small_rational(), 4),
        d in prop::collection::vec(small_rational(), 4),
        e in small_rational(),
        c3 in nonzero_rational(),
        d4 in nonzero_rational(),
    ) {
        let mut tried = 0;
        for case in CASES.iter().filter(|c| c.name.ends_with("(first kind)") && !c.name.contains('/')) {
            tried += 1;
            let x = &case.fields;
            let n = x.len();
            let state = case.action.state().to_vec();
            let mut cy1 = vec![Rational::ZERO; n];
            let mut cy2 = vec![Rational::ZERO; n];
            cy1[0] = q(1);
            cy2[0] = e.clone();
            cy2[1] = q(1);
            cy1[2..].clone_from_slice(&c[..n - 2]);
            cy2[2..].clone_from_slice(&d[..n - 2]);
            if case.name.starts_with("rigid-body") {
                // The brief's example: Y1 = X1 + c X3, Y2 = X2 + d X4 with
                // c, d != 0, on top of the random terms.
                cy1[2] = c3.clone();
                cy2[3] = d4.clone();
            }
            let y1 = VectorField::combination(&state, &cy1, x).unwrap();
            let y2 = VectorField::combination(&state, &cy2, x).unwrap();
            let closure = lie_closure(&[y1.clone(), y2.clone()], 16);
            prop_assert!(closure.is_ok(), "{}: {:?}", case.name, closure.err());
            let closure = closure.unwrap();
            prop_assert_eq!(closure.fields.len(), n, "{}", &case.name);
            prop_assert_eq!(closure.fields[0].clone(), y1);
            prop_assert_eq!(closure.fields[1].clone(), y2);
            prop_assert_eq!(closure.algebra.step(), case.algebra.step(), "{}", &case.name);
            prop_assert_eq!(lcs_dims(&closure.algebra), lcs_dims(&case.algebra), "{}", &case.name);
            let span = FieldSpan::new(x);
            for f in &closure.fields {
                prop_assert!(span.coefficients(f).is_some(), "{}: {f} not in the span", &case.name);
            }
            for a in 0..n {
                for b in a + 1..n {
                    let lhs = bracket(&closure.fields[a], &closure.fields[b]);
                    let rhs = VectorField::combination(&state, &closure.algebra.bracket_basis(a, b), &closure.fields).unwrap();
                    prop_assert_eq!(lhs, rhs);
                }
            }
        }
        // rigid body, chained:3..6, Brockett.
        prop_assert_eq!(tried, 6);
    }
}

// ---------------------------------------------------------------------------
// Random polynomial vector fields: bracket laws, Leibniz, spans
// ---------------------------------------------------------------------------

proptest! {
    #![proptest_config(config(48))]

    #[test]
    fn bracket_is_antisymmetric((_, f) in fields(2)) {
        let xy = bracket(&f[0], &f[1]);
        let yx = bracket(&f[1], &f[0]);
        prop_assert_eq!(add(&xy, &yx), VectorField::zero(f[0].state()));
        prop_assert!(bracket(&f[0], &f[0]).is_zero());
    }

    #[test]
    fn jacobi_identity((_, f) in fields(3)) {
        let (x, y, z) = (&f[0], &f[1], &f[2]);
        let j = add(&add(&bracket(x, &bracket(y, z)), &bracket(y, &bracket(z, x))), &bracket(z, &bracket(x, y)));
        prop_assert!(j.is_zero(), "Jacobi defect {j}");
    }

    #[test]
    fn bracket_is_bilinear((_, f) in fields(3), a in small_rational(), b in small_rational()) {
        let (x, y, z) = (&f[0], &f[1], &f[2]);
        let combo = add(&x.scale(&a), &y.scale(&b));
        let left = bracket(&combo, z);
        prop_assert_eq!(left, add(&bracket(x, z).scale(&a), &bracket(y, z).scale(&b)));
        let right = bracket(z, &combo);
        prop_assert_eq!(right, add(&bracket(z, x).scale(&a), &bracket(z, y).scale(&b)));
    }

    /// `X(fg) = X(f) g + f X(g)`, `X` is linear, and `[X, Y](f) = X(Y(f)) -
    /// Y(X(f))`.
    #[test]
    fn leibniz_rule(
        (n, f) in fields(2),
        polys in prop::collection::vec(poly(3), 2),
        a in small_rational(),
    ) {
        // Restrict the functions to the state variables of the fields.
        let keep: Vec<Var> = state(n);
        let restrict = |p: &Poly| -> Poly {
            let mut out = Poly::zero();
            for (m, c) in p.terms() {
                if m.pairs().iter().all(|(v, _)| keep.contains(v)) {
                    out.add_term(m.clone(), c.clone());
                }
            }
            out
        };
        let (u, w) = (restrict(&polys[0]), restrict(&polys[1]));
        let x = &f[0];
        let lhs = x.apply(&(&u * &w));
        let rhs = &(&x.apply(&u) * &w) + &(&u * &x.apply(&w));
        prop_assert_eq!(lhs, rhs);
        prop_assert_eq!(x.apply(&(&u + &w.scale(&a))), &x.apply(&u) + &x.apply(&w).scale(&a));
        let y = &f[1];
        let commutator = &x.apply(&y.apply(&u)) - &y.apply(&x.apply(&u));
        prop_assert_eq!(bracket(x, y).apply(&u), commutator);
        // Applied to the coordinates, X gives its components.
        for (i, &v) in keep.iter().enumerate() {
            prop_assert_eq!(&x.apply(&Poly::var(v)), &x.components()[i]);
        }
    }

    /// `[X, Y](p) = DY(p) X(p) - DX(p) Y(p)`, the directional derivatives
    /// taken by forward-mode automatic differentiation of the components.
    #[test]
    fn bracket_at_a_point_by_automatic_differentiation((n, f) in fields(2), p in point()) {
        let (x, y) = (&f[0], &f[1]);
        let p = &p[..n];
        let xp = x.eval(p).unwrap();
        let yp = y.eval(p).unwrap();
        let directional = |field: &VectorField, dir: &[f64]| -> Vec<f64> {
            let duals: Vec<Dual64> = p.iter().zip(dir).map(|(&v, &d)| Dual64::new(v, d)).collect();
            field.eval_dual(&duals).unwrap().iter().map(|c| c.eps).collect()
        };
        let dy_x = directional(y, &xp);
        let dx_y = directional(x, &yp);
        let expected: Vec<f64> = dy_x.iter().zip(&dx_y).map(|(a, b)| a - b).collect();
        let got = bracket(x, y).eval(p).unwrap();
        prop_assert!(abs_diff_eq!(got[..], expected[..], epsilon = 1e-9 * (1.0 + max_abs(&expected))), "{got:?} vs {expected:?}");
    }

    /// `coefficients` of a random combination reconstructs it (and returns
    /// the coefficients used when the fields are independent); adding a
    /// monomial of degree 4 leaves the span.
    #[test]
    fn field_span_coefficients(
        (n, f) in fields(4),
        c in prop::collection::vec(small_rational(), 4),
        extra in nonzero_rational(),
        slot in 0usize..3,
    ) {
        let vars = state(n);
        let span = FieldSpan::new(&f);
        let w = VectorField::combination(&vars, &c, &f).unwrap();
        let got = span.coefficients(&w);
        prop_assert!(got.is_some(), "{w} is a combination of the fields");
        let got = got.unwrap();
        prop_assert_eq!(VectorField::combination(&vars, &got, &f).unwrap(), w.clone());
        let rank = span.independent_count();
        prop_assert!(rank <= 4);
        if rank == 4 {
            prop_assert_eq!(&got, &c);
        }
        // A new monomial (degree 4) along some component.
        let slot = slot % n;
        let mut comps = vec![Poly::zero(); n];
        comps[slot] = Poly::var(vars[0]).pow(4).scale(&extra);
        let new = VectorField::new(&vars, comps).unwrap();
        prop_assert_eq!(span.coefficients(&new), None);
        let shifted = add(&w, &new);
        prop_assert_eq!(span.coefficients(&shifted), None);
        let mut bigger = span.clone();
        bigger.push(shifted);
        prop_assert_eq!(bigger.independent_count(), rank + 1);
    }
}

// ---------------------------------------------------------------------------
// Numeric actions written here: SE(2) on the plane, Aff(1) on the line
// ---------------------------------------------------------------------------

/// `SE(2)` on the plane, second-kind coordinates `g = exp(t a1) exp(u a2)
/// exp(v a3)` of the se2 representation (a1 = E21 - E12, a2 = E13,
/// a3 = E23): `M(g) = [R(t), R(t)(u, v); 0, 1]` acting on `(x, 1)`, so
/// `Phi(g, x) = R(t)(x + (u, v))`. Its fundamental fields are
/// `X_a(x) = -A_a (x, 1)`, which satisfy `[X_a, X_b] = X_[a_a, a_b]`.
struct Se2OnPlane;

impl Action for Se2OnPlane {
    fn group_dim(&self) -> usize {
        3
    }
    fn space_dim(&self) -> usize {
        2
    }
    fn act<D: DualNum<Primitive = f64>>(&self, g: &[D], x: &[D]) -> Vec<D> {
        let (s, c) = (g[0].sin(), g[0].cos());
        let px = x[0].clone() + g[1].clone();
        let py = x[1].clone() + g[2].clone();
        vec![
            c.clone() * px.clone() - s.clone() * py.clone(),
            s * px + c * py,
        ]
    }
}

/// `Aff(1)` on the line, second-kind coordinates `g = exp(b1 a1) exp(b2 a2)`
/// of the aff1 representation (a1 = -E12, a2 = -E11, `[a1, a2] = a1`):
/// `M(g) = [e^-b2, -b1; 0, 1]`, `Phi(g, x) = e^-b2 x - b1`, with fields
/// `X1 = d_x`, `X2 = x d_x`.
struct Aff1OnLine;

impl Action for Aff1OnLine {
    fn group_dim(&self) -> usize {
        2
    }
    fn space_dim(&self) -> usize {
        1
    }
    fn act<D: DualNum<Primitive = f64>>(&self, g: &[D], x: &[D]) -> Vec<D> {
        vec![(-g[1].clone()).exp() * x[0].clone() - g[0].clone()]
    }
}

/// A wrong "action" of `SE(2)`: translate after rotating, `R(t) x + (u, v)`.
/// It is the identity at `e` but is not an action in these coordinates.
struct WrongSe2;

impl Action for WrongSe2 {
    fn group_dim(&self) -> usize {
        3
    }
    fn space_dim(&self) -> usize {
        2
    }
    fn act<D: DualNum<Primitive = f64>>(&self, g: &[D], x: &[D]) -> Vec<D> {
        let (s, c) = (g[0].sin(), g[0].cos());
        vec![
            c.clone() * x[0].clone() - s.clone() * x[1].clone() + g[1].clone(),
            s * x[0].clone() + c * x[1].clone() + g[2].clone(),
        ]
    }
}

fn numeric_group(name: &str) -> NumericGroup {
    let rep = MatrixRepresentation::builtin(name).unwrap();
    let n = rep.algebra().dim();
    NumericGroup::new(rep, Coordinates::second(n))
}

/// `Phi(g, x)` through the group's matrix: the first `m` entries of
/// `M(g) (x, 1)`.
fn matrix_action(group: &NumericGroup, g: &[f64], x: &[f64]) -> Vec<f64> {
    let mat = group.matrix(g).unwrap();
    let size = mat.nrows();
    let mut v = nalgebra::DVector::zeros(size);
    for (i, &xi) in x.iter().enumerate() {
        v[i] = xi;
    }
    v[size - 1] = 1.0;
    let w = mat * v;
    (0..x.len()).map(|i| w[i]).collect()
}

/// `-A_a (x, 1)`, restricted to the first `m` entries.
fn generator_field(group: &NumericGroup, a: usize, x: &[f64]) -> Vec<f64> {
    let generator = &group.representation().generators()[a];
    let size = generator.nrows();
    (0..x.len())
        .map(|i| {
            -(0..size)
                .map(|j| generator[(i, j)] * if j < x.len() { x[j] } else { 1.0 })
                .sum::<f64>()
        })
        .collect()
}

fn check_numeric_action<A: Action>(
    action: &A,
    group: &NumericGroup,
    g: &[f64],
    h: &[f64],
    x: &[f64],
) -> Result<(), TestCaseError> {
    let (n, m) = (action.group_dim(), action.space_dim());
    let (g, h, x) = (&g[..n], &h[..n], &x[..m]);
    // The formula is the matrix group acting on (x, 1).
    let ours: Vec<f64> = action.act::<f64>(g, x);
    let theirs = matrix_action(group, g, x);
    prop_assert!(
        abs_diff_eq!(
            ours[..],
            theirs[..],
            epsilon = 1e-12 * (1.0 + max_abs(&theirs))
        ),
        "{ours:?} vs {theirs:?}"
    );
    // Axioms, with the numeric group law.
    let samples = vec![(g.to_vec(), h.to_vec(), x.to_vec())];
    let r = check_axioms_at(action, |a, b| group.compose(a, b).unwrap(), &samples, 1e-9);
    prop_assert!(r.is_ok(), "{:?}", r);
    // Fundamental fields: AD against finite differences and against the
    // generators, and their brackets.
    let step = 1e-5;
    let values: Vec<Vec<f64>> = (0..n)
        .map(|a| fundamental_field_at(action, a, x).unwrap())
        .collect();
    for a in 0..n {
        let mut minus = vec![0.0; n];
        minus[a] = -step;
        let mut plus = vec![0.0; n];
        plus[a] = step;
        let fd: Vec<f64> = action
            .act::<f64>(&minus, x)
            .iter()
            .zip(action.act::<f64>(&plus, x))
            .map(|(u, v)| (u - v) / (2.0 * step))
            .collect();
        prop_assert!(
            abs_diff_eq!(fd[..], values[a][..], epsilon = 1e-7 * (1.0 + max_abs(&fd))),
            "X{}: {fd:?} vs {:?}",
            a + 1,
            values[a]
        );
        let from_generator = generator_field(group, a, x);
        prop_assert!(abs_diff_eq!(
            from_generator[..],
            values[a][..],
            epsilon = 1e-12 * (1.0 + max_abs(&from_generator))
        ));
    }
    let g_alg = group.representation().algebra();
    let jacs: Vec<Vec<Vec<f64>>> = (0..n)
        .map(|a| numeric_jacobian(|y| fundamental_field_at(action, a, y).unwrap(), x, 1e-5))
        .collect();
    for a in 0..n {
        for b in a + 1..n {
            let lhs: Vec<f64> = (0..m)
                .map(|i| {
                    (0..m)
                        .map(|j| values[a][j] * jacs[b][i][j] - values[b][j] * jacs[a][i][j])
                        .sum()
                })
                .collect();
            let rhs: Vec<f64> = (0..m)
                .map(|i| {
                    (0..n)
                        .map(|k| g_alg.structure_constant(a, b, k).to_f64() * values[k][i])
                        .sum()
                })
                .collect();
            prop_assert!(
                abs_diff_eq!(lhs[..], rhs[..], epsilon = 1e-7 * (1.0 + max_abs(&rhs))),
                "[X{}, X{}]: {lhs:?} vs {rhs:?}",
                a + 1,
                b + 1
            );
        }
    }
    Ok(())
}

/// Rotation angles in `[-1, 1]` (so products stay inside the domain of the
/// logarithm), translations in `[-2, 2]`.
fn se2_element() -> impl Strategy<Value = Vec<f64>> {
    (-1.0f64..1.0, -2.0f64..2.0, -2.0f64..2.0).prop_map(|(t, u, v)| vec![t, u, v])
}

static SE2: LazyLock<NumericGroup> = LazyLock::new(|| numeric_group("se2"));
static AFF1: LazyLock<NumericGroup> = LazyLock::new(|| numeric_group("aff1"));

proptest! {
    #![proptest_config(config(32))]

    #[test]
    fn se2_acts_on_the_plane(g in se2_element(), h in se2_element(), x in point()) {
        check_numeric_action(&Se2OnPlane, &SE2, &g, &h, &x)?;
    }

    #[test]
    fn aff1_acts_on_the_line(g in group_element(), h in group_element(), x in point()) {
        check_numeric_action(&Aff1OnLine, &AFF1, &g, &h, &x)?;
    }
}

#[test]
fn the_numeric_fields_are_the_expected_ones() {
    // SE(2): X1 = y d_x - x d_y, X2 = -d_x, X3 = -d_y from -A_a (x, 1);
    // Aff(1): X1 = d_x, X2 = x d_x.
    let x = [0.7, -1.3];
    let se2: Vec<Vec<f64>> = (0..3)
        .map(|a| fundamental_field_at(&Se2OnPlane, a, &x).unwrap())
        .collect();
    assert_eq!(
        se2,
        vec![vec![-1.3, -0.7], vec![-1.0, 0.0], vec![0.0, -1.0]]
    );
    let aff: Vec<Vec<f64>> = (0..2)
        .map(|a| fundamental_field_at(&Aff1OnLine, a, &[2.5]).unwrap())
        .collect();
    assert_eq!(aff, vec![vec![1.0], vec![2.5]]);
}

#[test]
fn check_axioms_at_rejects_a_wrong_numeric_action() {
    let g = [0.5, 1.0, -0.3];
    let h = [-0.2, 0.4, 0.9];
    let x = [0.3, 0.8];
    let e = check_axioms_at(
        &WrongSe2,
        |a, b| SE2.compose(a, b).unwrap(),
        &[(g.to_vec(), h.to_vec(), x.to_vec())],
        1e-9,
    )
    .unwrap_err();
    match &e {
        HomogeneousError::ActionAxiom { axiom, detail } => {
            assert_eq!(*axiom, Axiom::Composition);
            assert!(detail.contains("defect"), "{detail}");
        }
        other => panic!("unexpected {other}"),
    }
    // The right one passes on the same sample.
    check_axioms_at(
        &Se2OnPlane,
        |a, b| SE2.compose(a, b).unwrap(),
        &[(g.to_vec(), h.to_vec(), x.to_vec())],
        1e-9,
    )
    .unwrap();
    // And a map that moves the identity fails the first axiom.
    struct Shift;
    impl Action for Shift {
        fn group_dim(&self) -> usize {
            1
        }
        fn space_dim(&self) -> usize {
            1
        }
        fn act<D: DualNum<Primitive = f64>>(&self, g: &[D], x: &[D]) -> Vec<D> {
            vec![x[0].clone() + g[0].clone() + 1.0]
        }
    }
    let e = check_axioms_at(
        &Shift,
        |a, b| vec![a[0] + b[0]],
        &[(vec![0.1], vec![0.2], vec![0.3])],
        1e-9,
    )
    .unwrap_err();
    assert!(e.to_string().contains("Phi(e, x) = x"), "{e}");
}

// ---------------------------------------------------------------------------
// Bad input
// ---------------------------------------------------------------------------

#[test]
fn field_of_the_wrong_length() {
    let e = VectorField::parse(&["x1", "x2", "theta"], &["1", "0"]).unwrap_err();
    match &e {
        HomogeneousError::FieldLength {
            expected,
            got,
            state,
            ..
        } => {
            assert_eq!((*expected, *got), (3, 2));
            assert_eq!(state, "x1, x2, theta");
        }
        other => panic!("unexpected {other}"),
    }
    assert!(
        e.to_string()
            .contains("has 2 components but the state has 3"),
        "{e}"
    );
    let vars = state(2);
    let e = VectorField::new(&vars, vec![Poly::one()]).unwrap_err();
    assert!(
        matches!(
            e,
            HomogeneousError::FieldLength {
                expected: 2,
                got: 1,
                ..
            }
        ),
        "{e}"
    );
    // Evaluation at a point of the wrong length.
    let f = VectorField::parse(&["x", "y"], &["1", "x"]).unwrap();
    assert!(matches!(
        f.eval(&[1.0]),
        Err(HomogeneousError::Dimension {
            expected: 2,
            got: 1,
            ..
        })
    ));
}

#[test]
fn names_not_in_the_state() {
    let e = VectorField::parse(&["x", "y"], &["1", "x*z"]).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains('z'), "{msg}");
    assert!(msg.contains("component 2"), "{msg}");
    let vars = vec![Var::new("x"), Var::new("y")];
    let e = VectorField::new(&vars, vec![Poly::one(), Poly::parse("x*w").unwrap()]).unwrap_err();
    match &e {
        HomogeneousError::UnknownName {
            component,
            name,
            state,
            ..
        } => {
            assert_eq!(*component, 2);
            assert_eq!(name, "w");
            assert_eq!(state, "x, y");
        }
        other => panic!("unexpected {other}"),
    }
    // Fields on different states are not bracketed or combined.
    let a = VectorField::parse(&["x"], &["1"]).unwrap();
    let b = VectorField::parse(&["y"], &["1"]).unwrap();
    assert!(matches!(
        a.bracket(&b),
        Err(HomogeneousError::StateMismatch { .. })
    ));
    assert!(matches!(
        lie_closure(&[a, b], 4),
        Err(HomogeneousError::StateMismatch { .. })
    ));
}

#[test]
fn fields_that_do_not_close() {
    let s = ["x", "y"];
    let a = VectorField::parse(&s, &["y", "0"]).unwrap();
    let b = VectorField::parse(&s, &["0", "x^2"]).unwrap();
    // With room for the inputs only, the first bracket is the culprit.
    match lie_closure(&[a.clone(), b.clone()], 2).unwrap_err() {
        HomogeneousError::NotClosed {
            bound,
            bracket: br,
            field,
            dim,
        } => {
            assert_eq!((bound, dim), (2, 2));
            assert_eq!(br, "[X1,X2]");
            assert_eq!(field, bracket(&a, &b).to_string());
        }
        other => panic!("unexpected {other}"),
    }
    for bound in 3..=8 {
        let e = lie_closure(&[a.clone(), b.clone()], bound).unwrap_err();
        let msg = e.to_string();
        match e {
            HomogeneousError::NotClosed {
                bound: got,
                bracket: br,
                dim,
                ..
            } => {
                assert_eq!(got, bound);
                assert_eq!(dim, bound);
                let inner = br
                    .strip_prefix("[X")
                    .and_then(|r| r.strip_suffix(']'))
                    .expect("[Xi,Xk]");
                let (i, k) = inner.split_once(",X").expect("[Xi,Xk]");
                let (i, k): (usize, usize) = (i.parse().unwrap(), k.parse().unwrap());
                assert!(1 <= i && i < k && k <= bound, "{br}");
                assert!(msg.contains(&br) && msg.contains("do not close"), "{msg}");
            }
            other => panic!("unexpected {other}"),
        }
    }
}

#[test]
fn dependent_inputs() {
    let s = ["x", "y", "z"];
    let x1 = VectorField::parse(&s, &["1", "0", "-y"]).unwrap();
    let x2 = VectorField::parse(&s, &["0", "1", "x"]).unwrap();
    let x3 = add(&x1, &x2.scale(&q(2)));
    match lie_closure(&[x1.clone(), x2.clone(), x3], 8).unwrap_err() {
        HomogeneousError::DependentInputs { index, combination } => {
            assert_eq!(index, 3);
            assert_eq!(combination, "X3 = X1 + 2*X2");
        }
        other => panic!("unexpected {other}"),
    }
    let e = lie_closure(&[x1.clone(), x1.scale(&Rational::new(-1, 2))], 8).unwrap_err();
    assert!(
        e.to_string().contains("X2 = -1/2*X1") || e.to_string().contains("X2 = -X1/2"),
        "{e}"
    );
    assert!(matches!(
        lie_closure(&[], 8),
        Err(HomogeneousError::NoFields)
    ));
}

#[test]
fn not_a_subalgebra() {
    let g4 = catalogue::rigid_body();
    let e = Quotient::new(&g4, &[0, 1], Coordinates::First).unwrap_err();
    match &e {
        HomogeneousError::Core(lie_core::Error::NotSubalgebra { left, right, value }) => {
            assert_eq!(
                (left.as_str(), right.as_str(), value.as_str()),
                ("a1", "a2", "a3")
            );
        }
        other => panic!("unexpected {other}"),
    }
    assert!(e.to_string().contains("not a subalgebra"), "{e}");
    // <a1, a3> is not one either ([a1,a3] = a4); <a3, a4> and <a4> are.
    assert!(Quotient::new(&g4, &[0, 2], Coordinates::second(4)).is_err());
    assert!(Quotient::new(&g4, &[2, 3], Coordinates::second(4)).is_ok());
    // Empty, full, out of range.
    for sub in [&[][..], &[0, 1, 2, 3][..], &[7][..]] {
        assert!(
            matches!(
                Quotient::new(&g4, sub, Coordinates::First),
                Err(HomogeneousError::Dimension { .. })
            ),
            "{sub:?}"
        );
    }
}

const RB_ACTION: [&str; 3] = [
    "x1 - a",
    "x2 - b",
    "theta + a*x2^2 - b*x1^2 - 2*(a*b + c)*x2 - 2*c*x1 + a*b^2 - 2*d",
];

#[test]
fn an_action_that_fails_the_axioms() {
    let group = ExactGroup::new(&catalogue::rigid_body(), Coordinates::second(4)).unwrap();
    let s = ["x1", "x2", "theta"];
    let abcd = ["a", "b", "c", "d"];
    // The right formula is accepted ...
    PolynomialAction::parse(group.clone(), &s, &abcd, &RB_ACTION).unwrap();
    // ... the one without the a b^2 term is not.
    let wrong = [
        RB_ACTION[0],
        RB_ACTION[1],
        "theta + a*x2^2 - b*x1^2 - 2*(a*b + c)*x2 - 2*c*x1 - 2*d",
    ];
    match PolynomialAction::parse(group.clone(), &s, &abcd, &wrong).unwrap_err() {
        HomogeneousError::ActionAxiom { axiom, detail } => {
            assert_eq!(axiom, Axiom::Composition);
            assert!(detail.contains("component 3"), "{detail}");
        }
        other => panic!("unexpected {other}"),
    }
    // A formula that moves points under the identity.
    let shifted = ["x1 - a + 1", RB_ACTION[1], RB_ACTION[2]];
    match PolynomialAction::parse(group.clone(), &s, &abcd, &shifted).unwrap_err() {
        HomogeneousError::ActionAxiom { axiom, detail } => {
            assert_eq!(axiom, Axiom::Identity);
            assert!(detail.contains("component 1"), "{detail}");
        }
        other => panic!("unexpected {other}"),
    }
    // The first-kind group with the second-kind formulas is not an action
    // either: the group law matters.
    let first = ExactGroup::new(&catalogue::rigid_body(), Coordinates::First).unwrap();
    assert!(matches!(
        PolynomialAction::parse(first, &s, &abcd, &RB_ACTION),
        Err(HomogeneousError::ActionAxiom { .. })
    ));
    // Wrong lengths and stray names.
    assert!(matches!(
        PolynomialAction::parse(group.clone(), &s, &abcd, &RB_ACTION[..2]),
        Err(HomogeneousError::Dimension { .. })
    ));
    let e = PolynomialAction::parse(
        group.clone(),
        &s,
        &["a", "b", "c"],
        &["x1 - a", "x2 - b", "theta"],
    );
    assert!(
        matches!(
            e,
            Err(HomogeneousError::Dimension {
                expected: 4,
                got: 3,
                ..
            })
        ),
        "{e:?}"
    );
    // With too few group names, `d` is a stray name.
    let e = PolynomialAction::parse(group.clone(), &s, &["a", "b", "c"], &RB_ACTION).unwrap_err();
    assert!(e.to_string().contains("'d'"), "{e}");
    assert!(
        PolynomialAction::parse(group.clone(), &s, &abcd, &["x1 - a", "x2 - b", "theta + q"])
            .is_err()
    );
    let phi = PolynomialAction::parse(group, &s, &abcd, &RB_ACTION).unwrap();
    assert!(matches!(
        phi.act_f64(&[0.0; 3], &[0.0; 3]),
        Err(HomogeneousError::Dimension { .. })
    ));
    assert!(matches!(
        fundamental_field_at(&phi, 4, &[0.0; 3]),
        Err(HomogeneousError::Dimension { .. })
    ));
    assert!(matches!(
        fundamental_field_at(&phi, 0, &[0.0; 2]),
        Err(HomogeneousError::Dimension { .. })
    ));
}

#[test]
fn a_non_polynomial_flow() {
    let x = Var::new("x");
    let t = Var::new("t");
    match flow(&[Poly::var(x)], &[x], t).unwrap_err() {
        HomogeneousError::FlowNotPolynomial { field } => assert_eq!(field, "x*d_x"),
        other => panic!("unexpected {other}"),
    }
    // x d_x spans a (nilpotent) one-dimensional algebra, but its flow
    // x e^t is not polynomial, so no polynomial action comes from it.
    let f = VectorField::parse(&["x"], &["x"]).unwrap();
    let c = lie_closure(std::slice::from_ref(&f), 4).unwrap();
    assert_eq!(c.fields.len(), 1);
    for coords in [Coordinates::First, Coordinates::second(1)] {
        let second = matches!(coords, Coordinates::Second { .. });
        let e = action_from_fields(&c.fields, &c.algebra, coords).unwrap_err();
        assert!(
            matches!(e, HomogeneousError::FlowNotPolynomial { .. }),
            "{e}"
        );
        // (The first-kind message is the subject of
        // `flow_error_in_the_first_kind_names_a_field`.)
        if second {
            assert!(e.to_string().contains("x*d_x"), "{e}");
        }
    }
    // d_x and x d_x close on aff(1), which is not nilpotent.
    let g = VectorField::parse(&["x"], &["1"]).unwrap();
    let c = lie_closure(&[g, f], 4).unwrap();
    assert_eq!(c.fields.len(), 2);
    let e = action_from_fields(&c.fields, &c.algebra, Coordinates::First).unwrap_err();
    assert!(
        matches!(
            e,
            HomogeneousError::Group(lie_groups::GroupError::NotNilpotent { .. })
        ),
        "{e}"
    );
    // A polynomial flow along a triangular field: Fl_t(x1, x2) = (x1 + t,
    // x2 + x1 t + t^2/2).
    let s = state(2);
    let fl = flow(&[Poly::one(), Poly::var(s[0])], &s, t).unwrap();
    let mut map = HashMap::new();
    map.insert(t, Poly::parse("s + r").unwrap());
    let composed: Vec<Poly> = {
        let mut m1 = HashMap::new();
        m1.insert(t, Poly::parse("r").unwrap());
        let inner: Vec<Poly> = fl.iter().map(|p| p.substitute(&m1)).collect();
        let mut m2 = HashMap::new();
        m2.insert(t, Poly::parse("s").unwrap());
        m2.insert(s[0], inner[0].clone());
        m2.insert(s[1], inner[1].clone());
        fl.iter().map(|p| p.substitute(&m2)).collect()
    };
    // The group property Fl_s(Fl_r(x)) = Fl_(s + r)(x).
    let direct: Vec<Poly> = fl.iter().map(|p| p.substitute(&map)).collect();
    assert_eq!(composed, direct);
}

#[test]
fn fields_that_do_not_realise_the_algebra() {
    // The Brockett fields with the abelian algebra of dimension 3: the flows
    // are polynomial but [X1, X2] = 2 d_z != 0.
    let s = ["x", "y", "z"];
    let fields = vec![
        VectorField::parse(&s, &["1", "0", "-y"]).unwrap(),
        VectorField::parse(&s, &["0", "1", "x"]).unwrap(),
        VectorField::parse(&s, &["0", "0", "2"]).unwrap(),
    ];
    let abelian = LieAlgebra::builder("abelian", &["a1", "a2", "a3"])
        .build()
        .unwrap();
    for coords in [Coordinates::First, Coordinates::second(3)] {
        let e = action_from_fields(&fields, &abelian, coords).unwrap_err();
        assert!(
            matches!(
                e,
                HomogeneousError::ActionAxiom { .. } | HomogeneousError::BracketRelation { .. }
            ),
            "{e}"
        );
    }
    // With the right algebra (the closure's) it works.
    let c = lie_closure(&fields[..2], 8).unwrap();
    assert_eq!(c.fields, fields);
    action_from_fields(&c.fields, &c.algebra, Coordinates::First).unwrap();
    // One field too few.
    assert!(matches!(
        action_from_fields(&fields[..2], &c.algebra, Coordinates::First),
        Err(HomogeneousError::Dimension { .. })
    ));
}

// ---------------------------------------------------------------------------
// Regression tests for bugs found while writing these tests (fixed)
// ---------------------------------------------------------------------------

/// Regression: a state with a repeated coordinate name used to be accepted
/// (`VectorField::parse(&["x", "x"], &["1", "x"])` printed as
/// `d_x + x*d_x`, and `apply` differentiated along `x` twice). It is now
/// rejected with an error naming the repeated coordinate.
#[test]
fn repeated_state_names_are_rejected() {
    let r = VectorField::parse(&["x", "x"], &["1", "x"]);
    assert!(
        r.is_err(),
        "accepted a state with a repeated name: {:?}",
        r.map(|f| f.to_string())
    );
}

/// Regression: the `FlowNotPolynomial` error of `action_from_fields` in
/// coordinates of the first kind used to print Rust debug output
/// ("the flow of [Poly(g1*x)] ...") because the flowed field
/// `sum_i g_i X_i` contains the group coordinates; it now names the field.
#[test]
fn flow_error_in_the_first_kind_names_a_field() {
    let f = VectorField::parse(&["x"], &["x"]).unwrap();
    let c = lie_closure(std::slice::from_ref(&f), 4).unwrap();
    let e = action_from_fields(&c.fields, &c.algebra, Coordinates::First).unwrap_err();
    let msg = e.to_string();
    assert!(!msg.contains("Poly("), "{msg}");
    assert!(msg.contains("d_x"), "{msg}");
}
