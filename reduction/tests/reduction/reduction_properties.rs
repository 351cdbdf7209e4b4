//! Property tests of `lie-reduction` (the Wei–Norman method and the
//! reduction theorem), and its bad-input tests.
//!
//! - *Wei–Norman solutions against direct integration* of the original
//!   system, for the rigid body, the Brockett integrator and the chained
//!   forms in `R^4..R^6`: for random piecewise-constant and
//!   piecewise-linear controls, `x(t) = Phi(-v(t), x0)` (the exact
//!   propagator and the action recovered from the input fields) against
//!   Dormand–Prince on `x' = sum b_a X_a(x)` at `rtol = 1e-12`;
//! - *the exact Wei–Norman solution against the matrix exponential*: for
//!   piecewise-constant `b`, `g(T) = exp(-B_m s_m) ... exp(-B_1 s_1)` in a
//!   faithful representation equals the matrix of the element with
//!   second-kind coordinates `-v(T)`, in random orders of the product;
//! - *the numeric right-hand side* [`NumericWeiNorman`] against the exact
//!   equations and `M(v)` at random points and in random orders, `det M = 1`
//!   and `M` unitriangular for adapted orders, and, for algebras that are
//!   not nilpotent, against a central difference of the factorisation;
//! - [`integrate_numeric`] (and [`solve_on_space`]) against the exact
//!   propagator for the rigid body;
//! - *re-centring* in `so3`: the second-kind chart in basis order is
//!   singular where `cos v2 = 0`; without re-centring that is an error
//!   naming the time, with it the product of the pieces equals `exp(-T B)`;
//! - *the reduction reconstructs g*: `Reduction::reconstruct(y(T), z(T))`,
//!   with `y`, `z` integrated from the systems on `G/H` and on `H`, equals
//!   the Wei–Norman solution converted to the same coordinates, for the
//!   rigid body and the car, `H = <a4>` and `<a3, a4>`, both kinds;
//! - bad input, one test each.
//!
//! One test documents a library bug (see `bug_` below): it fails.

use std::sync::LazyLock;

use approx::abs_diff_eq;
use lie_core::{CompiledPolys, LieAlgebra, Poly, Var, catalogue};
use lie_groups::{Coordinates, ExactGroup, GroupError, MatrixRepresentation, NumericGroup};
use lie_homogeneous::{PolynomialAction, VectorField, action_from_fields, lie_closure};
use lie_ode::{self as ode, Options};
use lie_reduction::{
    ControlSegment, Controls, ControlsError, NumericOptions, NumericWeiNorman, Propagator,
    Reduction, ReductionError, WeiNorman, integrate_numeric, solve_on_space,
};
use nalgebra::DMatrix;
use proptest::prelude::*;
use proptest::test_runner::{FileFailurePersistence, TestCaseError};

// ---------------------------------------------------------------------------
// Configuration, strategies and helpers
// ---------------------------------------------------------------------------

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/proptest-regressions/reduction_properties.txt"
        )))),
        ..ProptestConfig::default()
    }
}

/// Tight tolerances for the reference integrations.
fn tight() -> Options {
    Options {
        rtol: 1e-12,
        atol: 1e-12,
        ..Options::default()
    }
}

/// Piecewise-polynomial controls with `inputs` inputs: 2 to 4 segments of
/// durations in `[0.1, 1]`, each input constant (`max_degree = 0`) or of
/// degree up to `max_degree` in the local time, coefficients in `[-1, 1]`.
fn controls(inputs: usize, max_degree: usize) -> impl Strategy<Value = Controls> {
    (0..=max_degree)
        .prop_flat_map(move |degree| {
            prop::collection::vec(
                (
                    0.1f64..=1.0,
                    prop::collection::vec(prop::collection::vec(-1.0f64..=1.0, degree + 1), inputs),
                ),
                2..=4,
            )
        })
        .prop_map(move |segs| Controls::polynomial(segs).expect("valid controls"))
}

fn point(n: usize, r: f64) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-r..=r, n)
}

fn order(n: usize) -> impl Strategy<Value = Vec<usize>> {
    Just((0..n).collect::<Vec<usize>>()).prop_shuffle()
}

fn horner(c: &[f64], s: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, a| acc * s + a)
}

fn neg(v: &[f64]) -> Vec<f64> {
    v.iter().map(|x| -x).collect()
}

fn max_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// `g(T) = exp(-B_m s_m) ... exp(-B_1 s_1)` for piecewise-constant controls
/// (coefficients on all basis elements), the solution of
/// `g' g^-1 = -B(t)` from the identity.
fn matrix_solution(rep: &MatrixRepresentation, u: &Controls) -> DMatrix<f64> {
    let m = rep.size();
    let mut g = DMatrix::<f64>::identity(m, m);
    for seg in u.segments() {
        let b: Vec<f64> = seg.inputs().iter().map(|c| c.poly().unwrap()[0]).collect();
        g = (rep.element(&b) * -seg.duration()).exp() * g;
    }
    g
}

/// Integrates the polynomial system `state' = F(state, b(t))` (`F`
/// compiled over `state ++ b`) through the segments of `u` from `x0`,
/// returning the state at the end of each segment.
fn integrate_polynomial_system(f: &CompiledPolys, u: &Controls, x0: &[f64]) -> Vec<Vec<f64>> {
    let n = x0.len();
    let mut x = x0.to_vec();
    let mut ends = Vec::new();
    for seg in u.segments() {
        let mut input = vec![0.0; f.n_inputs()];
        let rhs = |s: f64, y: &[f64], dy: &mut [f64]| -> Result<(), String> {
            input[..n].copy_from_slice(y);
            for (k, c) in seg.inputs().iter().enumerate() {
                input[n + k] = horner(c.poly().unwrap(), s);
            }
            f.eval_to(&input, dy);
            Ok(())
        };
        let sol = ode::integrate(rhs, 0.0, &x, seg.duration(), &tight()).expect("integration");
        x = sol.y;
        ends.push(x.clone());
    }
    ends
}

/// The times at which the segments of `u` end.
fn segment_ends(u: &Controls) -> Vec<f64> {
    let mut t = 0.0;
    u.segments()
        .iter()
        .map(|s| {
            t += s.duration();
            t
        })
        .collect()
}

// ---------------------------------------------------------------------------
// Wei–Norman solutions against direct integration of the original system
// ---------------------------------------------------------------------------

/// A Lie system given by its two input fields, with everything the exact
/// solution needs: the Lie closure, the action recovered from the fields in
/// second-kind coordinates (basis order), the Wei–Norman system in that
/// order with inputs `a1, a2`, and its degree-1 propagator; and the right-
/// hand side `b1 X1 + b2 X2` compiled for the direct integration.
struct System {
    name: &'static str,
    action: PolynomialAction,
    propagator: Propagator,
    rhs: CompiledPolys,
}

fn system(name: &'static str, state: &[&str], x1: &[&str], x2: &[&str]) -> System {
    let f1 = VectorField::parse(state, x1).unwrap();
    let f2 = VectorField::parse(state, x2).unwrap();
    let closure = lie_closure(&[f1.clone(), f2.clone()], 16).unwrap();
    let n = closure.algebra.dim();
    let action = action_from_fields(&closure.fields, &closure.algebra, Coordinates::second(n))
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    let wn = WeiNorman::builder(&closure.algebra)
        .inputs(&[0, 1])
        .build()
        .unwrap();
    let propagator = Propagator::new(&wn, 1).unwrap();
    // rhs^i = b1 X1^i + b2 X2^i over (state, b1, b2).
    let svars: Vec<Var> = f1.state().to_vec();
    let (b1, b2) = (Var::new("__direct_b1"), Var::new("__direct_b2"));
    let (p1, p2) = (f1.polynomials().unwrap(), f2.polynomials().unwrap());
    let comps: Vec<_> = (0..svars.len())
        .map(|i| &(&Poly::var(b1) * &p1[i]) + &(&Poly::var(b2) * &p2[i]))
        .collect();
    let vars: Vec<Var> = svars.iter().copied().chain([b1, b2]).collect();
    let rhs = CompiledPolys::new(&comps, &vars).unwrap();
    System {
        name,
        action,
        propagator,
        rhs,
    }
}

fn chained_fields(n: usize) -> (Vec<String>, Vec<String>, Vec<String>) {
    let state: Vec<String> = (1..=n).map(|i| format!("x{i}")).collect();
    let mut x1 = vec!["1".to_string(), "0".to_string()];
    x1.extend((3..=n).map(|k| format!("x{}", k - 1)));
    let mut x2 = vec!["0".to_string(), "1".to_string()];
    x2.extend((3..=n).map(|_| "0".to_string()));
    (state, x1, x2)
}

fn strs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

static SYSTEMS: LazyLock<Vec<System>> = LazyLock::new(|| {
    let mut out = vec![
        system(
            "rigid-body",
            &["x1", "x2", "theta"],
            &["1", "0", "-x2^2"],
            &["0", "1", "x1^2"],
        ),
        system(
            "brockett",
            &["x", "y", "z"],
            &["1", "0", "-y"],
            &["0", "1", "x"],
        ),
    ];
    for (n, name) in [(4, "chained:4"), (5, "chained:5"), (6, "chained:6")] {
        let (s, x1, x2) = chained_fields(n);
        out.push(system(name, &strs(&s), &strs(&x1), &strs(&x2)));
    }
    out
});

proptest! {
    #![proptest_config(config(32))]

    /// For every system, `Phi(-v(t), x0)` from the exact Wei–Norman
    /// solution equals the direct integration of `x' = b1 X1 + b2 X2` at
    /// every segment end.
    #[test]
    fn wei_norman_solution_matches_direct_integration(
        x0_all in point(6, 1.0),
        u in controls(2, 1),
    ) {
        for sys in SYSTEMS.iter() {
            let x0 = &x0_all[..sys.rhs.n_outputs()];
            let sol = sys.propagator.integrate(&u).unwrap();
            let direct = integrate_polynomial_system(&sys.rhs, &u, x0);
            for (j, t) in segment_ends(&u).into_iter().enumerate() {
                let v = sol.eval(t).unwrap();
                let exact = sys.action.act_f64(&neg(&v), x0).unwrap();
                let tol = 1e-9 * (1.0 + max_norm(&direct[j]));
                prop_assert!(abs_diff_eq!(exact[..], direct[j][..], epsilon = tol), "{} at t = {t}: exact {exact:?}, direct {:?}", sys.name, direct[j]);
            }
            let last = sys.action.act_f64(&neg(sol.final_v()), x0).unwrap();
            let want = direct.last().unwrap();
            prop_assert!(abs_diff_eq!(last[..], want[..], epsilon = 1e-9 * (1.0 + max_norm(want))), "{}", sys.name);
        }
    }
}

// ---------------------------------------------------------------------------
// The exact Wei–Norman solution against the matrix exponential
// ---------------------------------------------------------------------------

const MATRIX_ALGEBRAS: [&str; 4] = ["rigid-body", "kinematic-car", "heisenberg", "chained:5"];

static REPRESENTATIONS: LazyLock<Vec<MatrixRepresentation>> = LazyLock::new(|| {
    MATRIX_ALGEBRAS
        .iter()
        .map(|n| MatrixRepresentation::builtin(n).unwrap())
        .collect()
});

proptest! {
    #![proptest_config(config(24))]

    /// For piecewise-constant controls on every basis element and a random
    /// order of the product, the matrix of the element with second-kind
    /// coordinates `-v(T)` equals `exp(-B_m s_m) ... exp(-B_1 s_1)`.
    #[test]
    fn wei_norman_solution_matches_matrix_exponential(
        cases in REPRESENTATIONS
            .iter()
            .map(|rep| {
                let n = rep.algebra().dim();
                (order(n), controls(n, 0))
            })
            .collect::<Vec<_>>()
    ) {
        for (k, (ord, u)) in cases.into_iter().enumerate() {
            let rep = &REPRESENTATIONS[k];
            let g = rep.algebra();
            let wn = WeiNorman::builder(g).order(&ord).build().unwrap();
            let prop = Propagator::new(&wn, 0).unwrap();
            let v = prop.integrate(&u).unwrap().final_v().to_vec();
            let group = NumericGroup::new(rep.clone(), Coordinates::Second { order: ord.clone() });
            let from_wn = group.matrix(&neg(&v)).unwrap();
            let expected = matrix_solution(rep, &u);
            let tol = 1e-9 * (1.0 + expected.amax());
            prop_assert!(abs_diff_eq!(from_wn, expected, epsilon = tol), "{} order {ord:?}:\n{from_wn}\n{expected}", MATRIX_ALGEBRAS[k]);
        }
    }
}

// ---------------------------------------------------------------------------
// NumericWeiNorman against the exact system
// ---------------------------------------------------------------------------

const NILPOTENT: [&str; 5] = [
    "rigid-body",
    "kinematic-car",
    "heisenberg",
    "chained:5",
    "free-nilpotent:2,3",
];

static NILPOTENT_ALGEBRAS: LazyLock<Vec<LieAlgebra>> = LazyLock::new(|| {
    NILPOTENT
        .iter()
        .map(|n| catalogue::by_name(n).unwrap())
        .collect()
});

fn assert_numeric_matches_exact(
    wn: &WeiNorman,
    num: &NumericWeiNorman,
    v: &[f64],
    b: &[f64],
) -> Result<(), TestCaseError> {
    let n = v.len();
    let vars: Vec<Var> = wn.v_vars().iter().chain(wn.b_vars()).copied().collect();
    let vals: Vec<f64> = v.iter().chain(b).copied().collect();
    let exact: Vec<f64> = wn
        .equations()
        .iter()
        .map(|e| e.eval_f64(&vars, &vals).unwrap())
        .collect();
    let numeric = num
        .rhs(v, b)
        .expect("M(v) is invertible for a nilpotent algebra");
    let tol = 1e-10 * (1.0 + max_norm(&exact));
    prop_assert!(
        abs_diff_eq!(numeric[..], exact[..], epsilon = tol),
        "rhs: numeric {numeric:?} exact {exact:?}"
    );
    let m = num.matrix(v);
    for i in 0..n {
        for j in 0..n {
            let e = wn.matrix()[i][j].eval_f64(wn.v_vars(), v).unwrap();
            prop_assert!(
                (m[(i, j)] - e).abs() < 1e-10 * (1.0 + e.abs()),
                "M[{i}][{j}]"
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(32))]

    /// In a random order of a nilpotent algebra, the numeric `M(v)` and
    /// `M(v)^-1 b` equal the exact ones; in the adapted order, `M(v)` is
    /// exactly unitriangular and `det M(v) = 1`.
    #[test]
    fn numeric_rhs_matches_exact_equations(
        (k, ord, v, b) in (0..NILPOTENT.len()).prop_flat_map(|k| {
            let n = NILPOTENT_ALGEBRAS[k].dim();
            (Just(k), order(n), point(n, 2.0), point(n, 1.0))
        })
    ) {
        // One algebra per case, chosen at random (32 cases over 5 algebras).
        let g = &NILPOTENT_ALGEBRAS[k];
        let wn = WeiNorman::builder(g).order(&ord).build().unwrap();
        let num = NumericWeiNorman::builder(g).order(&ord).build().unwrap();
        assert_numeric_matches_exact(&wn, &num, &v, &b)?;

        let adapted = WeiNorman::builder(g).adapted_order().build().unwrap();
        let num = NumericWeiNorman::builder(g).order(adapted.order()).build().unwrap();
        assert_numeric_matches_exact(&adapted, &num, &v, &b)?;
        prop_assert!((num.det(&v) - 1.0).abs() < 1e-12, "det = {}", num.det(&v));
        let o = adapted.order();
        for (pos, &p) in o.iter().enumerate() {
            prop_assert!(adapted.matrix()[p][p] == Poly::one());
            for &q in &o[pos + 1..] {
                prop_assert!(adapted.matrix()[p][q].is_zero(), "M[{p}][{q}] = {}", adapted.matrix()[p][q]);
            }
        }
    }

    /// For algebras that are not nilpotent (no exact system), `v' =
    /// M(v)^-1 b` is checked against its definition: `d/dt g(v(t))
    /// g(v(t))^-1 = -B` for `g(v)` the matrix with second-kind coordinates
    /// `-v`, by a central difference along `v'`.
    #[test]
    fn numeric_rhs_solves_the_group_equation(
        (name, ord, v, b) in prop::sample::select(vec!["so3", "se2", "sl2", "aff1"]).prop_flat_map(|name| {
            let n = catalogue::by_name(name).unwrap().dim();
            (Just(name), order(n), point(n, 1.0), point(n, 1.0))
        })
    ) {
        let rep = MatrixRepresentation::builtin(name).unwrap();
        let g = rep.algebra().clone();
        let num = NumericWeiNorman::builder(&g).order(&ord).build().unwrap();
        prop_assume!(num.det(&v).abs() > 0.2);
        let w = num.rhs(&v, &b).unwrap();
        let group = NumericGroup::new(rep.clone(), Coordinates::Second { order: ord.clone() });
        let h = 1e-5;
        let at = |s: f64| {
            let x: Vec<f64> = v.iter().zip(&w).map(|(a, d)| -(a + s * d)).collect();
            group.matrix(&x).unwrap()
        };
        let deriv = (at(h) - at(-h)) / (2.0 * h);
        let generator = deriv * at(0.0).try_inverse().unwrap();
        let expected = -rep.element(&b);
        let scale = 1.0 + max_norm(&w).powi(3);
        let tol = 1e-7 * scale * (1.0 + expected.amax());
        prop_assert!(abs_diff_eq!(generator, expected, epsilon = tol), "{name} {ord:?}\n{generator}\n{expected}");
    }
}

// ---------------------------------------------------------------------------
// integrate_numeric against the exact propagator (rigid body)
// ---------------------------------------------------------------------------

static RIGID_BODY: LazyLock<(LieAlgebra, Propagator, ExactGroup)> = LazyLock::new(|| {
    let g = catalogue::rigid_body();
    let wn = WeiNorman::builder(&g).inputs(&[0, 1]).build().unwrap();
    let prop = Propagator::new(&wn, 1).unwrap();
    let group = ExactGroup::new(&g, Coordinates::second(4)).unwrap();
    (g, prop, group)
});

proptest! {
    #![proptest_config(config(24))]

    /// The numeric Wei–Norman integration (with the chart watched) agrees
    /// with the exact solution: the product of its pieces is `-v(T)`, and
    /// `solve_on_space` moves a point as `Phi(-v(T), x0)` does.
    #[test]
    fn numeric_integration_matches_exact_for_rigid_body(
        u in controls(2, 1),
        x0 in point(3, 1.0),
    ) {
        let (g, prop, group) = &*RIGID_BODY;
        let exact = prop.integrate(&u).unwrap().final_v().to_vec();
        let num = NumericWeiNorman::builder(g).build().unwrap();
        let total = u.total_time();
        let opts = NumericOptions { ode: tight(), ..NumericOptions::default() };
        let sol = integrate_numeric(
            &num,
            |t| {
                let b = u.eval(t.clamp(0.0, total));
                vec![b[0], b[1], 0.0, 0.0]
            },
            total,
            &opts,
        )
        .unwrap();
        let pieces = sol.pieces();
        prop_assert!((pieces.last().unwrap().t1 - total).abs() < 1e-12);
        // g(T) = g(v_m) ... g(v_1) with g(v) of coordinates -v.
        let product = group.compiled_compose();
        let mut x = neg(&pieces[0].v);
        for piece in &pieces[1..] {
            let input: Vec<f64> = neg(&piece.v).into_iter().chain(x).collect();
            x = product.eval(&input);
        }
        let want = neg(&exact);
        let tol = 1e-9 * (1.0 + max_norm(&want));
        prop_assert!(abs_diff_eq!(x[..], want[..], epsilon = tol), "numeric {x:?} exact {want:?} ({} pieces)", pieces.len());

        // On R^2 x S^1 with the action of (accion_rb_two_oscil_coord_can_2nd_class).
        let phi = PolynomialAction::parse(
            group.clone(),
            &["x1", "x2", "theta"],
            &["a", "b", "c", "d"],
            &["x1 - a", "x2 - b", "theta + a*x2^2 - b*x1^2 - 2*(a*b + c)*x2 - 2*c*x1 + a*b^2 - 2*d"],
        )
        .unwrap();
        let vs: Vec<&[f64]> = pieces.iter().map(|p| p.v.as_slice()).collect();
        let moved = solve_on_space(&phi, &vs, &x0);
        let want = phi.act_f64(&neg(&exact), &x0).unwrap();
        prop_assert!(abs_diff_eq!(moved[..], want[..], epsilon = 1e-9 * (1.0 + max_norm(&want))), "{moved:?} vs {want:?}");
    }
}

// ---------------------------------------------------------------------------
// Re-centring at the singularity of the so3 chart
// ---------------------------------------------------------------------------

fn so3() -> (NumericWeiNorman, NumericGroup) {
    let num = NumericWeiNorman::builder(&catalogue::so3())
        .build()
        .unwrap();
    let rep = MatrixRepresentation::builtin("so3").unwrap();
    (num, NumericGroup::new(rep, Coordinates::second(3)))
}

/// `g(v_m) ... g(v_1)` as a matrix, `g(v)` with second-kind coordinates
/// `-v`.
fn pieces_matrix(group: &NumericGroup, pieces: &[lie_reduction::Piece]) -> DMatrix<f64> {
    let m = group.representation().size();
    let mut g = DMatrix::<f64>::identity(m, m);
    for piece in pieces {
        g = group.matrix(&neg(&piece.v)).unwrap() * g;
    }
    g
}

fn constant_exp(group: &NumericGroup, b: &[f64], t: f64) -> DMatrix<f64> {
    (group.representation().element(b) * -t).exp()
}

/// In basis order `det M(v) = cos v2`: the constant control `b = a2`
/// gives `v(t) = (0, t, 0)`, which reaches the singularity at `t = pi/2`.
#[test]
fn so3_chart_determinant_is_cos_v2() {
    let (num, _) = so3();
    for t in [0.0, 0.5, 1.0, 1.5, std::f64::consts::FRAC_PI_2, 2.0, 3.0] {
        assert!((num.det(&[0.0, t, 0.0]) - t.cos()).abs() < 1e-12, "t = {t}");
        assert!(
            (num.det(&[0.7, t, -0.4]) - t.cos()).abs() < 1e-12,
            "t = {t}"
        );
    }
    assert!(
        num.rhs(&[0.0, std::f64::consts::FRAC_PI_2, 0.0], &[1.0, 0.0, 0.0])
            .is_none_or(|w| w.iter().any(|x| x.abs() > 1e12))
    );
}

/// Checks one run through the so3 singularity: without re-centring the
/// result is `ChartSingularity` at a time where `|det M|` is below the
/// threshold (compared with `det` at the solution), with re-centring the
/// run succeeds, re-centres where the chart degrades, and the product of
/// the pieces equals `exp(-T B)`.
fn check_so3_singularity(b: [f64; 3], t_end: f64, ode: Options) {
    let (num, group) = so3();
    let off = NumericOptions {
        ode: ode.clone(),
        recentre: false,
        ..NumericOptions::default()
    };
    let err = integrate_numeric(&num, |_| b.to_vec(), t_end, &off).unwrap_err();
    let ReductionError::ChartSingularity { t, det } = err else {
        panic!("expected ChartSingularity, got {err}");
    };
    assert!(t > 0.0 && t < t_end, "t = {t}");
    assert!(det.abs() < off.det_threshold, "det = {det}");
    assert!(err_message_names_time(&num, b, t_end, &off));
    let on = NumericOptions {
        ode,
        recentre: true,
        ..NumericOptions::default()
    };
    let sol = integrate_numeric(&num, |_| b.to_vec(), t_end, &on).unwrap();
    assert!(sol.recentrings() >= 1, "no re-centring");
    let pieces = sol.pieces();
    // The first piece stops where the run without re-centring failed.
    assert!((pieces[0].t1 - t).abs() < 1e-12, "{} vs {t}", pieces[0].t1);
    assert!((num.det(&pieces[0].v) - det).abs() < 1e-12);
    for (k, piece) in pieces.iter().enumerate() {
        if k + 1 < pieces.len() {
            assert!(num.det(&piece.v).abs() < on.det_threshold, "piece {k}");
            assert_eq!(piece.t1, pieces[k + 1].t0);
        }
    }
    assert_eq!(pieces.last().unwrap().t1, t_end);
    let (got, want) = (
        pieces_matrix(&group, pieces),
        constant_exp(&group, &b, t_end),
    );
    let tol = 1e-9 * (1.0 + want.amax());
    assert!(abs_diff_eq!(got, want, epsilon = tol), "{got}\n{want}");
}

fn err_message_names_time(
    num: &NumericWeiNorman,
    b: [f64; 3],
    t_end: f64,
    o: &NumericOptions,
) -> bool {
    let e = integrate_numeric(num, |_| b.to_vec(), t_end, o).unwrap_err();
    let msg = e.to_string();
    msg.contains("t = ") && msg.contains("singular")
}

/// `b = a2` with the step limited so that the watch sees the approach.
#[test]
fn so3_recentres_through_the_singularity_of_b_a2() {
    let ode = Options {
        rtol: 1e-12,
        atol: 1e-12,
        h_max: 0.05,
        ..Options::default()
    };
    check_so3_singularity([0.0, 1.0, 0.0], 5.0, ode);
}

/// A control near `a2` and a generic one, with the default step control.
#[test]
fn so3_recentres_through_near_singular_controls() {
    check_so3_singularity([0.02, 1.0, 0.0], 5.0, tight());
    check_so3_singularity([1.0, 1.0, 1.0], 5.0, tight());
}

/// Regression (lie-reduction, `integrate_numeric`, fixed): the chart used
/// to be watched only at the accepted step points, so a step that jumped
/// over the singular set went unnoticed. For `b = a2` the solution `v(t) = (0, t, 0)` is linear,
/// the error estimate vanishes and the steps grow until one jumps from
/// `det M = cos(v2) > 0.05` to `det M < -0.05`: `det M` changes sign
/// (`cos 1 > 0`, `cos 3 < 0`) and no `ChartSingularity` is reported with
/// re-centring off (nor any re-centring with it on). A sign change of
/// `det M` between two step points should count as reaching the
/// singularity (it now does, and the piece ends at the step before).
#[test]
fn singularity_jumped_over_by_a_long_step_is_detected() {
    let (num, _) = so3();
    assert!(num.det(&[0.0, 1.0, 0.0]) > 0.5 && num.det(&[0.0, 3.0, 0.0]) < -0.9);
    let off = NumericOptions {
        recentre: false,
        ..NumericOptions::default()
    };
    let result = integrate_numeric(&num, |_| vec![0.0, 1.0, 0.0], 3.0, &off);
    assert!(
        matches!(result, Err(ReductionError::ChartSingularity { .. })),
        "det M(v) = cos(v2) passes through 0 at t = pi/2, but integrate_numeric returned {result:?}"
    );
}

proptest! {
    #![proptest_config(config(16))]

    /// With re-centring, the numeric solution for any constant control in
    /// so3 is `exp(-T B)`, however many singularities it passes.
    #[test]
    fn so3_recentred_solution_is_the_exponential(b in point(3, 1.0), t_end in 0.5f64..6.0) {
        let (num, group) = so3();
        let opts = NumericOptions { ode: tight(), ..NumericOptions::default() };
        let sol = integrate_numeric(&num, |_| b.clone(), t_end, &opts).unwrap();
        let pieces = sol.pieces();
        prop_assert_eq!(pieces[0].t0, 0.0);
        prop_assert_eq!(pieces.last().unwrap().t1, t_end);
        for k in 1..pieces.len() {
            prop_assert_eq!(pieces[k].t0, pieces[k - 1].t1);
            // Re-centred only where the chart degraded.
            prop_assert!(num.det(&pieces[k - 1].v).abs() < opts.det_threshold);
        }
        let (got, want) = (pieces_matrix(&group, sol.pieces()), constant_exp(&group, &b, t_end));
        let tol = 1e-9 * (1.0 + want.amax());
        prop_assert!(abs_diff_eq!(got, want, epsilon = tol), "{got}\n{want}\nwith {} re-centrings", sol.recentrings());
    }
}

// ---------------------------------------------------------------------------
// The reduction reconstructs g = g1 h
// ---------------------------------------------------------------------------

/// A reduction with its systems on `G/H` and `H` compiled together over
/// `(y, z, b)`.
struct ReductionCase {
    label: String,
    algebra: LieAlgebra,
    coords: Coordinates,
    reduction: Reduction,
    system: CompiledPolys,
    k: usize,
    m: usize,
}

static REDUCTIONS: LazyLock<Vec<ReductionCase>> = LazyLock::new(|| {
    let mut out = Vec::new();
    for g in [catalogue::rigid_body(), catalogue::kinematic_car()] {
        for sub in [vec![3usize], vec![2, 3]] {
            for coords in [Coordinates::First, Coordinates::second(4)] {
                let r = Reduction::builder(&g)
                    .subgroup(&sub)
                    .coordinates(coords.clone())
                    .inputs(&[0, 1])
                    .build()
                    .unwrap();
                let y = r.quotient().quotient_vars().to_vec();
                let z = r.quotient().subgroup_vars().to_vec();
                let vars: Vec<Var> = y
                    .iter()
                    .chain(&z)
                    .copied()
                    .chain(r.b_vars()[..2].iter().copied())
                    .collect();
                let polys: Vec<_> = r
                    .quotient_system()
                    .iter()
                    .chain(r.subgroup_system())
                    .cloned()
                    .collect();
                let system = CompiledPolys::new(&polys, &vars).unwrap();
                out.push(ReductionCase {
                    label: format!("{} / {:?}, {}", g.name(), sub, coords.kind_name()),
                    algebra: g.clone(),
                    coords,
                    k: y.len(),
                    m: z.len(),
                    reduction: r,
                    system,
                });
            }
        }
    }
    out
});

proptest! {
    #![proptest_config(config(24))]

    /// `g1(y(T)) h(z(T))` from the reduced systems equals the Wei–Norman
    /// solution (second-kind coordinates `-v(T)` in a random order),
    /// converted to the reduction's coordinates through the first kind.
    #[test]
    fn reduction_reconstructs_the_wei_norman_solution(
        ord in order(4),
        u in controls(2, 1),
    ) {
        // The Wei–Norman solution of each algebra, in first-kind coordinates.
        let mut first_kind: Vec<(String, Vec<f64>)> = Vec::new();
        for g in [catalogue::rigid_body(), catalogue::kinematic_car()] {
            let wn = WeiNorman::builder(&g).order(&ord).inputs(&[0, 1]).build().unwrap();
            let v = Propagator::new(&wn, 1).unwrap().integrate(&u).unwrap().final_v().to_vec();
            let wn_group = ExactGroup::new(&g, Coordinates::Second { order: ord.clone() }).unwrap();
            let first = wn_group.compile_in_x(wn_group.to_first_kind()).eval(&neg(&v));
            first_kind.push((g.name().to_string(), first));
        }
        for case in REDUCTIONS.iter() {
            let zero = vec![0.0; case.k + case.m];
            let yz = integrate_polynomial_system(&case.system, &u, &zero).pop().unwrap();
            let rebuilt = case.reduction.reconstruct(&yz[..case.k], &yz[case.k..]).unwrap();
            let first = &first_kind.iter().find(|(n, _)| n == case.algebra.name()).unwrap().1;
            let target = ExactGroup::new(&case.algebra, case.coords.clone()).unwrap();
            let expected = target.compile_in_x(target.from_first_kind()).eval(first);
            let tol = 1e-9 * (1.0 + max_norm(&expected));
            prop_assert!(abs_diff_eq!(rebuilt[..], expected[..], epsilon = tol), "{}, WN order {ord:?}: rebuilt {rebuilt:?}, expected {expected:?}", case.label);
        }
    }
}

// ---------------------------------------------------------------------------
// Bad input
// ---------------------------------------------------------------------------

#[test]
fn order_that_is_not_a_permutation() {
    let g = catalogue::rigid_body();
    for (bad, what) in [
        (vec![0, 0, 1, 2], "appears twice"),
        (vec![0, 1, 2], "missing a4"),
        (vec![0, 1, 2, 9], "out of range"),
    ] {
        let e = WeiNorman::builder(&g).order(&bad).build().unwrap_err();
        assert!(
            matches!(e, ReductionError::Group(GroupError::BadOrder { .. })),
            "{e:?}"
        );
        assert!(e.to_string().contains(what), "{bad:?}: {e}");
        let e = NumericWeiNorman::builder(&g)
            .order(&bad)
            .build()
            .unwrap_err();
        assert!(e.to_string().contains(what), "{bad:?}: {e}");
    }
}

#[test]
fn inputs_repeated_unknown_or_empty() {
    let g = catalogue::rigid_body();
    let e = WeiNorman::builder(&g).inputs(&[0, 0]).build().unwrap_err();
    assert!(
        matches!(&e, ReductionError::BadList { what, .. } if what == "inputs"),
        "{e:?}"
    );
    assert!(e.to_string().contains("a1 appears twice"), "{e}");
    let e = WeiNorman::builder(&g).inputs(&[1, 7]).build().unwrap_err();
    assert!(e.to_string().contains("index 7 is out of range"), "{e}");
    let e = WeiNorman::builder(&g)
        .inputs(&[] as &[usize])
        .build()
        .unwrap_err();
    assert!(e.to_string().contains("at least one input"), "{e}");
    let e = WeiNorman::builder(&g)
        .inputs(&["a1", "a5"])
        .build()
        .unwrap_err();
    assert!(
        matches!(&e, ReductionError::BadList { what, .. } if what == "inputs"),
        "{e:?}"
    );
    assert!(e.to_string().contains("'a5' is not a basis element"), "{e}");
    let by_name = WeiNorman::builder(&g)
        .inputs(&["a2", "a1"])
        .build()
        .unwrap();
    assert_eq!(by_name.inputs(), [1, 0]);
    let e = Reduction::builder(&g)
        .subgroup(&[3])
        .coordinates(Coordinates::First)
        .inputs(&[2, 2])
        .build()
        .unwrap_err();
    assert!(e.to_string().contains("a3 appears twice"), "{e}");
}

#[test]
fn subgroup_that_is_not_a_subalgebra() {
    let g = catalogue::rigid_body();
    let e = Reduction::builder(&g)
        .subgroup(&[0, 1])
        .coordinates(Coordinates::First)
        .inputs(&[0, 1])
        .build()
        .unwrap_err();
    assert!(e.to_string().contains("not a subalgebra"), "{e}");
    assert!(
        e.to_string().contains("a3"),
        "the bracket [a1, a2] = a3 is named: {e}"
    );
    assert!(
        Reduction::builder(&g)
            .subgroup(&[] as &[usize])
            .coordinates(Coordinates::First)
            .build()
            .is_err()
    );
    assert!(
        Reduction::builder(&g)
            .subgroup(&[0, 1, 2, 3])
            .coordinates(Coordinates::First)
            .build()
            .is_err()
    );
}

#[test]
fn controls_of_the_wrong_arity() {
    let e = Controls::constant(&[(1.0, vec![1.0, 0.0]), (0.5, vec![1.0])]).unwrap_err();
    assert!(matches!(e, ControlsError { segment: 2, .. }), "{e:?}");
    assert!(
        e.to_string().contains("1 inputs, but segment 1 has 2"),
        "{e}"
    );

    let wn = WeiNorman::builder(&catalogue::rigid_body())
        .inputs(&[0, 1])
        .build()
        .unwrap();
    let prop = Propagator::new(&wn, 0).unwrap();
    let three = Controls::constant(&[(1.0, vec![1.0, 0.0, 2.0])]).unwrap();
    let e = prop.integrate(&three).unwrap_err();
    assert!(matches!(e, ReductionError::Controls { .. }), "{e:?}");
    let e = prop.propagate(&[0.0; 4], &[vec![1.0]], 1.0).unwrap_err();
    assert!(matches!(e, ReductionError::Controls { .. }), "{e:?}");
    let e = prop
        .propagate(&[0.0; 3], &[vec![1.0], vec![1.0]], 1.0)
        .unwrap_err();
    assert!(
        matches!(
            e,
            ReductionError::Dimension {
                expected: 4,
                got: 3,
                ..
            }
        ),
        "{e:?}"
    );

    let num = NumericWeiNorman::builder(&catalogue::rigid_body())
        .build()
        .unwrap();
    let e =
        integrate_numeric(&num, |_| vec![1.0, 0.0], 1.0, &NumericOptions::default()).unwrap_err();
    assert!(matches!(e, ReductionError::Controls { .. }), "{e:?}");
    assert!(e.to_string().contains("dimension 4"), "{e}");

    let r = Reduction::builder(&catalogue::rigid_body())
        .subgroup(&[3])
        .coordinates(Coordinates::First)
        .inputs(&[0, 1])
        .build()
        .unwrap();
    let e = r.reconstruct(&[0.0, 0.0], &[0.0]).unwrap_err();
    assert!(matches!(e, ReductionError::Dimension { .. }), "{e:?}");
}

#[test]
fn non_finite_controls() {
    let e = Controls::constant(&[(1.0, vec![1.0, f64::NAN])]).unwrap_err();
    assert!(matches!(e, ControlsError { segment: 1, .. }), "{e:?}");
    assert!(e.to_string().contains("input 2"), "{e}");
    let e = Controls::polynomial(vec![
        (1.0, vec![vec![0.0], vec![1.0]]),
        (1.0, vec![vec![0.0, f64::INFINITY], vec![1.0]]),
    ])
    .unwrap_err();
    assert!(matches!(e, ControlsError { segment: 2, .. }), "{e:?}");
    let e = Controls::constant(&[(f64::INFINITY, vec![1.0, 0.0])]).unwrap_err();
    assert!(matches!(e, ControlsError { segment: 1, .. }), "{e:?}");

    let wn = WeiNorman::builder(&catalogue::rigid_body())
        .inputs(&[0, 1])
        .build()
        .unwrap();
    let prop = Propagator::new(&wn, 0).unwrap();
    let e = prop
        .propagate(&[0.0; 4], &[vec![f64::NAN], vec![1.0]], 1.0)
        .unwrap_err();
    assert!(matches!(e, ReductionError::Controls { .. }), "{e:?}");
    let e = prop
        .propagate(&[0.0; 4], &[vec![1.0], vec![1.0]], f64::NAN)
        .unwrap_err();
    assert!(matches!(e, ReductionError::Controls { .. }), "{e:?}");

    let num = NumericWeiNorman::builder(&catalogue::rigid_body())
        .build()
        .unwrap();
    let e = integrate_numeric(
        &num,
        |t| vec![if t > 0.5 { f64::NAN } else { 1.0 }, 0.0, 0.0, 0.0],
        1.0,
        &NumericOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(e, ReductionError::Controls { .. }), "{e:?}");
    assert!(e.to_string().contains("non-finite"), "{e}");
    for t_end in [f64::NAN, -1.0, f64::INFINITY] {
        let e = integrate_numeric(&num, |_| vec![0.0; 4], t_end, &NumericOptions::default());
        assert!(
            matches!(e, Err(ReductionError::Controls { .. })),
            "t_end = {t_end}: {e:?}"
        );
    }
}

#[test]
fn zero_or_negative_durations() {
    for d in [0.0, -0.5, -0.0] {
        let e = Controls::polynomial(vec![
            (1.0, vec![vec![1.0], vec![0.0]]),
            (d, vec![vec![1.0], vec![0.0]]),
        ])
        .unwrap_err();
        assert!(matches!(e, ControlsError { segment: 2, .. }), "{d}: {e:?}");
        assert!(e.to_string().contains("must be positive"), "{e}");
    }
    let e = Controls::new(Vec::<ControlSegment>::new(), None).unwrap_err();
    assert!(e.to_string().contains("no segments"), "{e}");
}

#[test]
fn propagator_degree_too_high() {
    let wn = WeiNorman::builder(&catalogue::rigid_body())
        .inputs(&[0, 1])
        .build()
        .unwrap();
    let prop = Propagator::new(&wn, 0).unwrap();
    let linear = Controls::polynomial(vec![(1.0, vec![vec![1.0, 2.0], vec![0.0]])]).unwrap();
    let e = prop.integrate(&linear).unwrap_err();
    assert!(matches!(e, ReductionError::Controls { .. }), "{e:?}");
    assert!(e.to_string().contains("degree 1"), "{e}");
    let e = prop
        .propagate(&[0.0; 4], &[vec![1.0, 2.0], vec![0.0]], 1.0)
        .unwrap_err();
    assert!(matches!(e, ReductionError::Controls { .. }), "{e:?}");
    // The degree-1 propagator takes them.
    assert!(Propagator::new(&wn, 1).unwrap().integrate(&linear).is_ok());
}

#[test]
fn wei_norman_of_a_non_nilpotent_algebra() {
    for g in [catalogue::sl2(), catalogue::so3(), catalogue::se2()] {
        let e = WeiNorman::builder(&g).build().unwrap_err();
        assert!(matches!(e, ReductionError::NotPolynomial { .. }), "{e:?}");
        assert!(
            e.to_string().contains("numeric right-hand side"),
            "{}: {e}",
            g.name()
        );
        assert!(WeiNorman::builder(&g).adapted_order().build().is_err());
        // The numeric one exists.
        assert!(NumericWeiNorman::builder(&g).build().is_ok());
    }
}

#[test]
fn chart_singularity_is_an_error_naming_the_time() {
    let (num, _) = so3();
    let off = NumericOptions {
        recentre: false,
        ode: tight(),
        ..NumericOptions::default()
    };
    let e = integrate_numeric(&num, |_| vec![0.02, 1.0, 0.0], 3.0, &off).unwrap_err();
    let ReductionError::ChartSingularity { t, .. } = e else {
        panic!("{e:?}");
    };
    // cos(v2) = 0.05 is reached a little before pi/2.
    assert!(t > 1.4 && t < std::f64::consts::FRAC_PI_2, "t = {t}");
    assert!(e.to_string().contains(&format!("t = {t}")), "{e}");
    assert!(e.to_string().contains("re-centring"), "{e}");
}
