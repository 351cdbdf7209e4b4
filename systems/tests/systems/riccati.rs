//! The Riccati equation as a Lie system of `sl2` on the projective line, and
//! its integration by reduction.
//!
//! What is checked:
//!
//! - The fields `d_x, x d_x, x^2 d_x` close on the catalogue's `sl2` with
//!   `X_a <-> a_a` ([`lie_closure`] and [`VectorField::bracket`]); the
//!   Möbius action in second-kind coordinates satisfies the action axioms
//!   and its fundamental fields (automatic differentiation) are these
//!   fields; the generator `A(b)` is `-rho(b)` in the library's `sl2`
//!   representation.
//! - `exp(sA)` in closed form against nalgebra's matrix exponential,
//!   including next to `det A = 0`.
//! - Exact piecewise-constant solutions against DOP853 (affine chart when it
//!   succeeds, homogeneous coordinates always), and the exact group element
//!   against the reconstructed `g(t)`.
//! - Superposition from 1, 2 and 3 particular solutions against DOP853
//!   (proptest), with smooth time-dependent coefficients.
//! - Through a pole: `x' = 1 + x^2` from 0, exact `tan t`, projective DOP853
//!   and the three superpositions agree after the pole; the affine direct
//!   method stops at `pi/2` with the time.
//! - The classical formulas (the values the group derivation must
//!   reproduce): `y' = -(b1 + 2 b2 x1) y - b2` for `x = x1 + 1/y`,
//!   `(x - x1)/(x - x2) = C exp(∫ b2 (x1 - x2))`, constant cross ratio.
//! - Error paths: non-finite controls, wrong arity, coinciding particular
//!   solutions, curves that are not solutions, non-constant inputs for the
//!   exact method, bad points and times.
//!
//! Tolerances of the superposition proptest. The baseline is DOP853 at
//! `rtol = 1e-10` on `(p, q)`; the particular solutions are integrated at
//! `rtol = 1e-13`, so that the comparison measures the baseline and the
//! formulas, not the inputs of the formulas. With `|b_k| <= 1` and
//! `T <= 2`, `|A|_2 <= |A|_F <= sqrt(5/2)`, so the linear flow has
//! `|g| <= e^(∫|A|) <= e^3.2`; the chordal error of a point is at most the
//! relative error of `(p, q)` times the sensitivity of the projective flow,
//! `|g|^2 <= e^6.4 ≈ 600`: `1e-10 * 600 = 6e-8`, hence `1e-7`. Measured over
//! 300 cases: at most `1.0e-9` for all three formulas (with particular
//! solutions at `rtol = 1e-10` as well: `8.7e-10`, `5.0e-9`, `1.8e-8` for
//! one, two, three, the three-point map amplifying the errors of its inputs
//! by up to `1/separation^2`). Against a `1e-13` reference the formulas
//! agree to `1.3e-13` ([`superposition_agreement_figures`]).

use std::f64::consts::{FRAC_PI_2, PI};

use lie_core::catalogue;
use lie_groups::{Coordinates, GroupLaw, MatrixRepresentation, NumericGroup};
use lie_homogeneous::{VectorField, check_axioms_at, fundamental_field_at, lie_closure};
use lie_ode::Options;
use lie_reduction::{UPoly, reduced_generator};
use lie_systems::riccati::{
    Coefficients, GeneralSolution, Mobius, MobiusAction, ParticularSolution, ProjectivePath,
    ProjectivePoint, ReductionOptions, cross_ratio, exp_trace_free, generator, input_fields,
    integrate_projective, pole_example, solution_defect, superposition_check,
};
use lie_systems::{
    ControlSegment, ControlSystem, Controls, ControlsError, Input, Method, NoExact, ParameterError,
    RhsError, Riccati, SimOptions, SystemError, simulate,
};
use nalgebra::{DMatrix, Matrix2};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/proptest-regressions/riccati.txt"
        )))),
        ..ProptestConfig::default()
    }
}

fn pt(x: f64) -> ProjectivePoint {
    ProjectivePoint::affine(x).unwrap()
}

fn opts(rtol: f64) -> Options {
    Options {
        rtol,
        atol: rtol * 1e-2,
        max_steps: 1_000_000,
        ..Options::default()
    }
}

fn max_chordal(a: &[ProjectivePoint], b: &[ProjectivePoint]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max(x.chordal_distance(y)))
}

/// Smooth coefficients `b_k(t) = c_k + d_k sin(w_k t + f_k)`.
#[derive(Clone, Debug)]
struct Smooth {
    c: [f64; 3],
    d: [f64; 3],
    w: [f64; 3],
    f: [f64; 3],
}

impl Smooth {
    fn eval(&self, t: f64) -> [f64; 3] {
        std::array::from_fn(|k| self.c[k] + self.d[k] * (self.w[k] * t + self.f[k]).sin())
    }
}

fn smooth() -> impl Strategy<Value = Smooth> {
    (
        prop::array::uniform3(-0.6..0.6f64),
        prop::array::uniform3(-0.4..0.4f64),
        prop::array::uniform3(0.0..3.0f64),
        prop::array::uniform3(0.0..6.3f64),
    )
        .prop_map(|(c, d, w, f)| Smooth { c, d, w, f })
}

/// Points of `RP^1` by their angle `(cos th, sin th)`, `th` in `[0, pi)`.
fn angle_point(th: f64) -> ProjectivePoint {
    ProjectivePoint::new(th.cos(), th.sin()).unwrap()
}

/// Three angles at least 0.3 apart on the circle `R / pi Z` (so chordal
/// separations `>= sin 0.3`), and a fourth for `x0`.
fn angles() -> impl Strategy<Value = [f64; 4]> {
    (0.0..PI, 0.3..1.0f64, 0.3..1.0f64, 0.0..PI)
        .prop_map(|(a, d1, d2, x)| [a, a + d1, a + d1 + d2, x])
}

// ---------------------------------------------------------------------------
// The algebra, the action, the generator
// ---------------------------------------------------------------------------

#[test]
fn the_fields_close_on_sl2() {
    let fields = input_fields().unwrap();
    let closure = lie_closure(&fields, 8).unwrap();
    assert_eq!(closure.fields.len(), 3, "no new fields beyond the inputs");
    let sl2 = catalogue::sl2();
    assert_eq!(closure.algebra.nonzero_brackets(), sl2.nonzero_brackets());
    // And by hand: [X1,X2] = X1, [X1,X3] = 2 X2, [X2,X3] = X3.
    let (x1, x2, x3) = (&fields[0], &fields[1], &fields[2]);
    assert_eq!(x1.bracket(x2).unwrap(), *x1);
    assert_eq!(
        x1.bracket(x3).unwrap(),
        VectorField::parse(&["x"], &["2*x"]).unwrap()
    );
    assert_eq!(x2.bracket(x3).unwrap(), *x3);
}

#[test]
fn the_mobius_action_has_the_riccati_fields() {
    for x in [-2.5, -0.3, 0.0, 0.7, 3.0] {
        for (a, want) in [1.0, x, x * x].into_iter().enumerate() {
            let got = fundamental_field_at(&MobiusAction, a, &[x]).unwrap();
            assert!((got[0] - want).abs() < 1e-14, "X_{} at {x}: {got:?}", a + 1);
        }
    }
    let group = NumericGroup::new(
        MatrixRepresentation::builtin("sl2").unwrap(),
        Coordinates::second(3),
    );
    let samples = vec![
        (vec![0.3, -0.2, 0.1], vec![-0.4, 0.5, 0.2], vec![0.7]),
        (vec![-0.1, 0.4, -0.3], vec![0.2, 0.1, 0.25], vec![-1.5]),
    ];
    check_axioms_at(
        &MobiusAction,
        |g, h| group.compose(g, h).unwrap(),
        &samples,
        1e-10,
    )
    .unwrap();
}

#[test]
fn the_generator_is_minus_the_library_representation() {
    let rep = MatrixRepresentation::builtin("sl2").unwrap();
    let b = [0.3, -1.2, 0.7];
    let lib = -rep.element(&b);
    let a = generator(b);
    for i in 0..2 {
        for j in 0..2 {
            assert_eq!(a[(i, j)], lib[(i, j)]);
        }
    }
    // (p, q)' = A (p, q) gives x' = b0 + b1 x + b2 x^2.
    let x: f64 = 0.4;
    let v = a * nalgebra::Vector2::new(x, 1.0);
    let xdot = v[0] - x * v[1];
    assert!((xdot - (b[0] + b[1] * x + b[2] * x * x)).abs() < 1e-15);
}

proptest! {
    #![proptest_config(config(64))]

    #[test]
    fn exp_closed_form_matches_nalgebra(
        e in prop::array::uniform3(-2.0..2.0f64),
        s in -2.0..2.0f64,
        near in any::<bool>(),
        eps in -1e-7..1e-7f64,
    ) {
        let (a, b) = (e[0], if e[1].abs() < 0.1 { 0.1 } else { e[1] });
        // Near det = 0: c = -a^2/b + eps makes delta = a^2 + b c = b eps.
        let c = if near { -a * a / b + eps } else { e[2] };
        let m = Matrix2::new(a, b, c, -a);
        let got = exp_trace_free(&m, s);
        let want = (m * s).exp();
        let scale = 1.0 + want.amax();
        prop_assert!((got - want).amax() < 1e-13 * scale, "{got} vs {want}");
        prop_assert!((got.determinant() - 1.0).abs() < 1e-12 * scale * scale);
    }
}

#[test]
fn exp_closed_form_across_the_series_threshold() {
    // delta s^2 = ±1 is where the series hands over to cosh / cos.
    for delta in [1.0 - 1e-12, 1.0 + 1e-12, -1.0 + 1e-12, -1.0 - 1e-12, 0.0] {
        let m = Matrix2::new(0.0, 1.0, delta, 0.0);
        let got = exp_trace_free(&m, 1.0);
        let want = m.exp();
        assert!(
            (got - want).amax() < 1e-14,
            "delta {delta}: {got} vs {want}"
        );
    }
}

// ---------------------------------------------------------------------------
// Exact solution against direct integration
// ---------------------------------------------------------------------------

fn pieces() -> impl Strategy<Value = Vec<(f64, Vec<f64>)>> {
    prop::collection::vec((0.1..1.0f64, prop::collection::vec(-1.0..1.0f64, 3)), 1..=3)
}

proptest! {
    #![proptest_config(config(24))]

    #[test]
    fn exact_piecewise_constant_matches_direct(p in pieces(), x0 in -2.0..2.0f64) {
        let u = Controls::constant(&p).unwrap();
        let exact = simulate(&Riccati, &[x0], &u, &SimOptions::new(Method::Exact).samples(20).unwrap()).unwrap();
        let path = Riccati.direct_projective(pt(x0), &u, &opts(1e-12)).unwrap();
        let direct = path.sample(&exact.t).unwrap();
        let exact_pts: Vec<ProjectivePoint> =
            exact.states.iter().map(|s| pt(s[0])).collect();
        let e = max_chordal(&exact_pts, &direct);
        prop_assert!(e < 1e-10, "projective direct vs exact: {e:.2e}");
        // The affine chart agrees wherever it does not meet a pole.
        let o = SimOptions::new(Method::Direct).samples(20).unwrap();
        match simulate(&Riccati, &[x0], &u, &o) {
            Ok(d) => {
                for (a, b) in d.states.iter().zip(&exact.states) {
                    prop_assert!((a[0] - b[0]).abs() < 1e-9 * (1.0 + b[0].abs()), "{a:?} vs {b:?}");
                }
            }
            Err(SystemError::LeftDomain { t, constraint }) => {
                // Then the exact solution does go through infinity.
                prop_assert!(constraint.contains("pole"), "{constraint}");
                let near = Riccati.exact_projective(pt(x0), &u, &[t]).unwrap()[0];
                prop_assert!(near.q().abs() < 1e-5, "at t = {t}: {near:?}");
            }
            Err(e) => prop_assert!(false, "{e}"),
        }
        // The exact group element against the reconstruction from three
        // particular solutions of the exact flow.
        let g = Riccati.exact_group(&u, &exact.t).unwrap();
        let known = |x: f64| {
            let uu = u.clone();
            move |t: f64| Ok(Riccati.exact_projective(pt(x), &uu, &[t])?[0])
        };
        let three = GeneralSolution::from_three(&known(-1.0), &known(0.5), &known(3.0), 0.0, &exact.t).unwrap();
        for (a, b) in g.iter().zip(three.maps()) {
            let scale = 1.0 + a.matrix().amax();
            prop_assert!(a.distance(b) < 1e-10 * scale * scale, "{a:?} vs {b:?}");
        }
    }
}

// ---------------------------------------------------------------------------
// Superposition against direct integration
// ---------------------------------------------------------------------------

const SUPERPOSITION_TOL: f64 = 1e-7;

proptest! {
    #![proptest_config(config(12))]

    #[test]
    fn superposition_matches_direct(
        b in smooth(),
        th in angles(),
        t_end in 0.5..2.0f64,
    ) {
        let f = |t: f64| b.eval(t);
        let coef = Coefficients::smooth(&f);
        let o = opts(1e-10);
        let known: Vec<ProjectivePath> = th[..3]
            .iter()
            .map(|&a| integrate_projective(&coef, 0.0, angle_point(a), t_end, &opts(1e-13)).unwrap())
            .collect();
        let times: Vec<f64> = (0..=16).map(|i| t_end * i as f64 / 16.0).collect();
        let x0 = angle_point(th[3]);
        let direct = integrate_projective(&coef, 0.0, x0, t_end, &o).unwrap().sample(&times).unwrap();
        let ro = ReductionOptions::default();
        let one = GeneralSolution::from_one(&coef, &known[0], 0.0, &times, &ro).unwrap();
        let two = GeneralSolution::from_two(&coef, &known[0], &known[1], 0.0, &times, &ro).unwrap();
        let three = GeneralSolution::from_three(&known[0], &known[1], &known[2], 0.0, &times).unwrap();
        prop_assert_eq!((one.quadratures(), two.quadratures(), three.quadratures()), (2, 1, 0));
        for (name, g) in [("one", &one), ("two", &two), ("three", &three)] {
            let e = max_chordal(&g.solve(x0), &direct);
            prop_assert!(e < SUPERPOSITION_TOL, "{name}: {e:.2e}");
        }
        // The known solutions themselves are reproduced.
        let back = three.solve(angle_point(th[1]));
        let e = max_chordal(&back, &known[1].sample(&times).unwrap());
        prop_assert!(e < 1e-12, "x2 through the three-point map: {e:.2e}");
    }
}

#[test]
fn superposition_agreement_figures() {
    // One fixed case with coefficients of every kind, reported: the
    // quadratures are far more accurate than the DOP853 baseline.
    let b = Smooth {
        c: [0.4, -0.3, 0.5],
        d: [0.3, 0.2, -0.35],
        w: [2.0, 1.3, 2.9],
        f: [0.1, 2.0, 4.0],
    };
    let f = |t: f64| b.eval(t);
    let coef = Coefficients::smooth(&f);
    let t_end = 2.0;
    let times: Vec<f64> = (0..=40).map(|i| t_end * i as f64 / 40.0).collect();
    let tight = opts(1e-13);
    let known: Vec<ProjectivePath> = [0.2, 1.3, 2.4]
        .iter()
        .map(|&a| integrate_projective(&coef, 0.0, angle_point(a), t_end, &tight).unwrap())
        .collect();
    let x0 = angle_point(2.9);
    let reference = integrate_projective(&coef, 0.0, x0, t_end, &tight)
        .unwrap()
        .sample(&times)
        .unwrap();
    let baseline = integrate_projective(&coef, 0.0, x0, t_end, &opts(1e-10))
        .unwrap()
        .sample(&times)
        .unwrap();
    let ro = ReductionOptions::default();
    let one = GeneralSolution::from_one(&coef, &known[0], 0.0, &times, &ro).unwrap();
    let two = GeneralSolution::from_two(&coef, &known[0], &known[1], 0.0, &times, &ro).unwrap();
    let three = GeneralSolution::from_three(&known[0], &known[1], &known[2], 0.0, &times).unwrap();
    let e1 = max_chordal(&one.solve(x0), &reference);
    let e2 = max_chordal(&two.solve(x0), &reference);
    let e3 = max_chordal(&three.solve(x0), &reference);
    let eb = max_chordal(&baseline, &reference);
    eprintln!(
        "vs DOP853 rtol 1e-13: one {e1:.2e} ({} panels), two {e2:.2e} ({} panels), three {e3:.2e}; DOP853 rtol 1e-10 {eb:.2e}",
        one.panels(),
        two.panels()
    );
    for e in [e1, e2, e3] {
        assert!(e < 1e-11, "{e:.2e}");
    }
    assert!(eb < SUPERPOSITION_TOL);
}

#[test]
fn reduction_backwards_in_time_and_across_breakpoints() {
    // Piecewise-constant coefficients (jumps at t = 0.7 and 1.5), initial
    // time inside, targets on both sides: against the exact group.
    let u = Controls::constant(&[
        (0.7, vec![0.5, -0.4, 0.8]),
        (0.8, vec![-0.6, 0.3, 0.2]),
        (0.9, vec![1.0, 0.0, 1.0]),
    ])
    .unwrap();
    let coef = Coefficients::controls(&u).unwrap();
    let t0 = 1.0;
    let times = [0.0, 0.35, 0.7, 1.0, 1.2, 1.5, 2.0, 2.4];
    let known = |x: f64| {
        let uu = u.clone();
        // The exact solution through x at t0: g(t) g(t0)^-1 x.
        let g0 = Riccati.exact_group(&u, &[t0]).unwrap()[0].inverse();
        move |t: f64| {
            let g = Riccati.exact_group(&uu, &[t])?[0];
            Ok(g.compose(&g0).apply(pt(x)))
        }
    };
    let (k1, k2) = (known(0.3), known(-2.0));
    let ro = ReductionOptions::default();
    let one = GeneralSolution::from_one(&coef, &k1, t0, &times, &ro).unwrap();
    let two = GeneralSolution::from_two(&coef, &k1, &k2, t0, &times, &ro).unwrap();
    let g_all = Riccati.exact_group(&u, &times).unwrap();
    let g0 = Riccati.exact_group(&u, &[t0]).unwrap()[0].inverse();
    for (i, g) in g_all.iter().enumerate() {
        let want = g.compose(&g0);
        for (name, s) in [("one", &one), ("two", &two)] {
            let d = want.distance(&s.maps()[i]);
            assert!(d < 1e-12, "{name} at t = {}: {d:.2e}", times[i]);
        }
    }
}

// ---------------------------------------------------------------------------
// Through a pole
// ---------------------------------------------------------------------------

fn tan_from(c: f64) -> impl Fn(f64) -> Result<ProjectivePoint, SystemError> {
    // tan(t + c) as the homogeneous point (sin, cos): regular at the pole.
    move |t: f64| ProjectivePoint::new((t + c).sin(), (t + c).cos())
}

#[test]
fn through_the_pole_of_tan() {
    let u = Controls::constant(&[(3.0, vec![1.0, 0.0, 1.0])]).unwrap();
    let exact = simulate(
        &Riccati,
        &[0.0],
        &u,
        &SimOptions::new(Method::Exact).samples(60).unwrap(),
    )
    .unwrap();
    for (t, x) in exact.t.iter().zip(&exact.states) {
        assert!(pt(x[0]).chordal_distance(&pt(t.tan())) < 1e-14, "t = {t}");
    }
    let after: Vec<usize> = (0..exact.t.len()).filter(|&i| exact.t[i] > 1.7).collect();
    assert!(!after.is_empty());
    for &i in &after {
        let x = exact.states[i][0];
        assert!(x.is_finite() && (x - exact.t[i].tan()).abs() < 1e-12 * (1.0 + x * x));
    }
    // The affine chart stops at the pole, naming the time.
    let o = SimOptions::new(Method::Direct).samples(60).unwrap();
    match simulate(&Riccati, &[0.0], &u, &o) {
        Err(SystemError::LeftDomain { t, constraint }) => {
            assert!((t - FRAC_PI_2).abs() < 1e-6, "t = {t}");
            assert!(constraint.contains("pole"), "{constraint}");
        }
        other => panic!("expected a pole, got {other:?}"),
    }
    // Homogeneous DOP853 goes through.
    let path = Riccati
        .direct_projective(pt(0.0), &u, &opts(1e-12))
        .unwrap();
    let direct = path.sample(&exact.t).unwrap();
    let tan: Vec<ProjectivePoint> = exact.t.iter().map(|&t| tan_from(0.0)(t).unwrap()).collect();
    assert!(max_chordal(&direct, &tan) < 1e-11);
    assert!(path.point(FRAC_PI_2).unwrap().q().abs() < 1e-11);
    // Superposition from closed-form particular solutions, themselves
    // through poles at pi/2 - c.
    let coef = Coefficients::controls(&u).unwrap();
    let (k1, k2, k3) = (tan_from(0.4), tan_from(-0.8), tan_from(1.3));
    let ro = ReductionOptions::default();
    let one = GeneralSolution::from_one(&coef, &k1, 0.0, &exact.t, &ro).unwrap();
    let two = GeneralSolution::from_two(&coef, &k1, &k2, 0.0, &exact.t, &ro).unwrap();
    let three = GeneralSolution::from_three(&k1, &k2, &k3, 0.0, &exact.t).unwrap();
    for (name, g) in [("one", &one), ("two", &two), ("three", &three)] {
        let sol = g.solve(pt(0.0));
        let e = max_chordal(&sol, &tan);
        assert!(e < 1e-13, "{name}: {e:.2e}");
        for &i in &after {
            let x = sol[i].x();
            let want = exact.t[i].tan();
            assert!(
                x.is_finite() && (x - want).abs() < 1e-12 * (1.0 + want * want),
                "{name}"
            );
        }
    }
    // Affine closures flip the sign of their representative at each pole;
    // the reductions continue it.
    let affine = |c: f64| move |t: f64| ProjectivePoint::affine((t + c).tan());
    let (a1, a2) = (affine(0.4), affine(-0.8));
    let one = GeneralSolution::from_one(&coef, &a1, 0.0, &exact.t, &ro).unwrap();
    let two = GeneralSolution::from_two(&coef, &a1, &a2, 0.0, &exact.t, &ro).unwrap();
    let three = GeneralSolution::from_three(&a1, &a2, &affine(1.3), 0.0, &exact.t).unwrap();
    for (name, g) in [("one", &one), ("two", &two), ("three", &three)] {
        let e = max_chordal(&g.solve(pt(0.0)), &tan);
        assert!(e < 1e-12, "affine closures, {name}: {e:.2e}");
    }
    // The same with particular solutions from DOP853 (the demo check).
    for k in 1..=3 {
        let r = pole_example(k).unwrap();
        eprintln!("{r}");
        assert!(r.passed(1e-10), "{r}");
        assert_eq!(r.pole_crossings, 1);
        assert!((r.superposition.last().unwrap().x() - 3f64.tan()).abs() < 1e-10);
    }
}

// ---------------------------------------------------------------------------
// The classical formulas
// ---------------------------------------------------------------------------

#[test]
fn the_reduced_generator_is_the_classical_y_equation() {
    // x = x1 + 1/y is the frame K = [[x1, 1], [1, 0]] (maps y = inf to x1);
    // (eq:--5) on span{a1, a2} must give y' = -(b1 + 2 b2 x1) y - b2, i.e.
    // coordinates (c1, c2) = (b2, b1 + 2 b2 x1), since y' = -c1 - c2 y.
    let rep = MatrixRepresentation::builtin("sl2").unwrap();
    for (b, x1) in [
        ([0.3, -0.7, 1.1], 0.4),
        ([-1.0, 0.2, 0.5], -2.0),
        ([0.0, 1.0, -0.3], 3.0),
    ] {
        let x1dot = b[0] + b[1] * x1 + b[2] * x1 * x1;
        let k = DMatrix::from_row_slice(2, 2, &[x1, 1.0, 1.0, 0.0]);
        let kdot = DMatrix::from_row_slice(2, 2, &[x1dot, 0.0, 0.0, 0.0]);
        let (c, outside) = reduced_generator(&rep, &[0, 1], &k, &kdot, &b).unwrap();
        assert!(outside < 1e-14, "{c:?}");
        assert!((c[0] - b[2]).abs() < 1e-14, "{c:?}");
        assert!((c[1] - (b[1] + 2.0 * b[2] * x1)).abs() < 1e-14, "{c:?}");
        // A curve that is not a solution leaves the subalgebra.
        let wrong = DMatrix::from_row_slice(2, 2, &[x1dot + 0.5, 0.0, 0.0, 0.0]);
        let (_, outside) = reduced_generator(&rep, &[0, 1], &k, &wrong, &b).unwrap();
        assert!((outside - 0.5).abs() < 1e-14);
    }
    // span{a1, a2} is the catalogue's aff1 inside sl2.
    let sl2 = catalogue::sl2();
    let aff = catalogue::aff1();
    assert_eq!(sl2.bracket_basis(0, 1)[..2], aff.bracket_basis(0, 1)[..]);
    assert!(sl2.is_subalgebra(&sl2.span_of_names(&["a1", "a2"]).unwrap()));
}

#[test]
fn classical_formulas_on_a_pole_free_interval() {
    // b = (0.2 + 0.1 t, -0.5, 0.3 cos t) on [0, 1.5]; known solutions from
    // x1(0) = 0.5, x2(0) = -1, x3(0) = 2 stay finite there.
    let f = |t: f64| [0.2 + 0.1 * t, -0.5, 0.3 * t.cos()];
    let coef = Coefficients::smooth(&f);
    let o = opts(1e-13);
    let path = |x: f64| integrate_projective(&coef, 0.0, pt(x), 1.5, &o).unwrap();
    let (p1, p2, p3) = (path(0.5), path(-1.0), path(2.0));
    let times: Vec<f64> = (0..=15).map(|i| 0.1 * i as f64).collect();
    let x0 = 0.1;
    let px = path(x0);
    let x = |p: &ProjectivePath, t: f64| p.point(t).unwrap().x();
    // y = 1/(x - x1) solves y' = -(b1 + 2 b2 x1) y - b2 (DOP853 on y).
    let y_rhs = |t: f64, y: &[f64], dy: &mut [f64]| -> Result<(), String> {
        let b = f(t);
        let x1 = x(&p1, t);
        dy[0] = -(b[1] + 2.0 * b[2] * x1) * y[0] - b[2];
        Ok(())
    };
    let y = lie_ode::integrate(
        y_rhs,
        0.0,
        &[1.0 / (x0 - 0.5)],
        1.5,
        &Options {
            dense: true,
            ..opts(1e-13)
        },
    )
    .unwrap();
    // (x - x1)/(x - x2) = C exp(∫ b2 (x1 - x2)), by composite Simpson.
    let ratio = |t: f64| (x(&px, t) - x(&p1, t)) / (x(&px, t) - x(&p2, t));
    let c = ratio(0.0);
    let cr0 = cross_ratio(&pt(x0), &pt(0.5), &pt(-1.0), &pt(2.0));
    for &t in &times {
        let from_y = x(&p1, t) + 1.0 / y.eval(t).unwrap()[0];
        assert!((from_y - x(&px, t)).abs() < 1e-11, "y-equation at {t}");
        let n = 400;
        let h = t / n as f64;
        let g = |s: f64| f(s)[2] * (x(&p1, s) - x(&p2, s));
        let integral = if t == 0.0 {
            0.0
        } else {
            (0..=n)
                .map(|i| {
                    let w = if i == 0 || i == n {
                        1.0
                    } else if i % 2 == 1 {
                        4.0
                    } else {
                        2.0
                    };
                    w * g(i as f64 * h)
                })
                .sum::<f64>()
                * h
                / 3.0
        };
        assert!(
            (ratio(t) - c * integral.exp()).abs() < 1e-9,
            "two-solution formula at {t}"
        );
        let cr = cross_ratio(
            &px.point(t).unwrap(),
            &p1.point(t).unwrap(),
            &p2.point(t).unwrap(),
            &p3.point(t).unwrap(),
        );
        assert!(
            (cr - cr0).abs() < 1e-10,
            "cross ratio at {t}: {cr} vs {cr0}"
        );
    }
}

#[test]
fn three_point_maps() {
    let from = [pt(0.0), pt(1.0), ProjectivePoint::INFINITY];
    let to = [pt(2.0), pt(-1.0), pt(0.5)];
    let m = Mobius::from_three_points(from, to).unwrap();
    for (a, b) in from.iter().zip(&to) {
        assert!(m.apply(*a).chordal_distance(b) < 1e-15);
    }
    assert!((m.matrix().determinant().abs() - 1.0).abs() < 1e-14);
    let id = m.compose(&m.inverse());
    assert!(id.distance(&Mobius::identity()) < 1e-14);
    // Representatives do not matter.
    let flipped = [from[0].flipped(), from[1], from[2].flipped()];
    let m2 = Mobius::from_three_points(flipped, to).unwrap();
    assert!(m.distance(&m2) < 1e-14);
}

// ---------------------------------------------------------------------------
// Error paths
// ---------------------------------------------------------------------------

#[test]
fn non_finite_controls_are_clear_errors() {
    let e = Controls::constant(&[(1.0, vec![0.0, f64::NAN, 1.0])]).unwrap_err();
    assert!(e.to_string().contains("input 2"), "{e}");
    // Controls built by hand are checked when they are built, with the
    // same error as the parser's: no method ever sees non-finite controls.
    let e = Controls::new(
        vec![ControlSegment::new(
            1.0,
            vec![
                Input::Poly(UPoly::constant(1.0)),
                Input::Poly(UPoly::constant(f64::INFINITY)),
                Input::Poly(UPoly::constant(0.0)),
            ],
        )],
        None,
    )
    .unwrap_err();
    let e = SystemError::from(e);
    assert!(
        matches!(
            e,
            SystemError::Controls(ControlsError {
                segment: 1,
                input: 2,
                ..
            })
        ),
        "{e}"
    );
    assert!(e.to_string().contains("not finite"), "{e}");
    // A smooth coefficient that blows up: the error names b2 and the time.
    let f = |t: f64| [1.0, 0.0, if t > 0.5 { f64::NAN } else { 1.0 }];
    let coef = Coefficients::smooth(&f);
    let e = integrate_projective(&coef, 0.0, pt(0.0), 1.0, &opts(1e-10)).unwrap_err();
    assert!(e.to_string().contains("b2 = NaN"), "{e}");
    let k = tan_from(0.3);
    let e = GeneralSolution::from_one(&coef, &k, 0.0, &[1.0], &ReductionOptions::default())
        .unwrap_err();
    assert!(e.to_string().contains("b2 = NaN"), "{e}");
    // The affine right-hand side refuses non-finite inputs, too.
    let mut dx = [0.0];
    let e = Riccati
        .rhs(&[0.0], &[0.0, f64::NAN, 0.0], &mut dx)
        .unwrap_err();
    assert!(
        matches!(&e, RhsError::Input { name, .. } if name == "b1"),
        "{e}"
    );
}

#[test]
fn wrong_arity_is_a_clear_error() {
    let u = Controls::constant(&[(1.0, vec![1.0, 0.0])]).unwrap();
    for m in [Method::Exact, Method::Direct] {
        let e = simulate(&Riccati, &[0.0], &u, &SimOptions::new(m)).unwrap_err();
        assert!(e.to_string().contains("the system has 3"), "{e}");
    }
    let e = Coefficients::controls(&u).unwrap_err();
    assert!(e.to_string().contains("the system has 3"), "{e}");
    let e = simulate(&Riccati, &[0.0, 1.0], &u, &SimOptions::new(Method::Exact)).unwrap_err();
    assert!(matches!(e, SystemError::Dimension { .. }), "{e}");
}

#[test]
fn coinciding_particular_solutions_are_clear_errors() {
    let f = |_t: f64| [1.0, 0.0, 1.0];
    let coef = Coefficients::smooth(&f);
    let ro = ReductionOptions::default();
    let (a, b) = (tan_from(0.2), tan_from(0.2));
    let e = GeneralSolution::from_two(&coef, &a, &b, 0.0, &[1.0], &ro).unwrap_err();
    let s = e.to_string();
    assert!(
        s.contains("(x1, x2)") && s.contains("coincide") && s.contains("singular"),
        "{s}"
    );
    // The same point with the other sign, or at infinity, is the same point.
    let c = move |t: f64| Ok(tan_from(0.2)(t)?.flipped());
    let e = GeneralSolution::from_two(&coef, &a, &c, 0.0, &[1.0], &ro).unwrap_err();
    assert!(e.to_string().contains("coincide"), "{e}");
    let (p, q) = (tan_from(FRAC_PI_2), tan_from(FRAC_PI_2 + 1.0));
    let e = GeneralSolution::from_three(&p, &q, &tan_from(FRAC_PI_2), 0.0, &[1.0]).unwrap_err();
    let s = e.to_string();
    assert!(s.contains("(x1, x3)") && s.contains("coincide"), "{s}");
    let e = Mobius::from_three_points([pt(0.0), pt(1.0), pt(1.0)], [pt(0.0), pt(1.0), pt(2.0)])
        .unwrap_err();
    assert!(e.to_string().contains("coincide"), "{e}");
}

#[test]
fn a_curve_that_is_not_a_solution_is_rejected() {
    let f = |_t: f64| [1.0, 0.0, 1.0];
    let coef = Coefficients::smooth(&f);
    // tan(2t) solves x' = 2 + 2 x^2, not x' = 1 + x^2.
    let wrong = |t: f64| ProjectivePoint::new((2.0 * t).sin(), (2.0 * t).cos());
    let e = GeneralSolution::from_one(&coef, &wrong, 0.0, &[1.0], &ReductionOptions::default())
        .unwrap_err();
    let s = e.to_string();
    assert!(s.contains("x1") && s.contains("must solve"), "{s}");
    assert!(solution_defect(&coef, &wrong, 0.3, 1e-5).unwrap() > 0.1);
    assert!(solution_defect(&coef, &tan_from(0.3), 0.3, 1e-5).unwrap() < 1e-8);
    // Unchecked, it is simply not the solution.
    let ro = ReductionOptions {
        check_tol: None,
        ..ReductionOptions::default()
    };
    assert!(GeneralSolution::from_one(&coef, &wrong, 0.0, &[1.0], &ro).is_ok());
    let bad = ReductionOptions {
        max_step: 0.0,
        ..ReductionOptions::default()
    };
    let e = GeneralSolution::from_one(&coef, &tan_from(0.0), 0.0, &[1.0], &bad).unwrap_err();
    assert!(
        matches!(
            e,
            SystemError::Parameter(ParameterError::ReductionOptions(_))
        ),
        "{e}"
    );
    assert!(e.to_string().contains("max_step"), "{e}");
}

#[test]
fn other_bad_input() {
    // Non-constant inputs have no exact solution here.
    let u =
        Controls::from_json(r#"{"segments": [{"duration": 1, "u": [1, {"poly": [0, 1]}, 0]}]}"#)
            .unwrap();
    let e = simulate(&Riccati, &[0.0], &u, &SimOptions::new(Method::Exact)).unwrap_err();
    assert!(
        matches!(
            e,
            SystemError::NoExact(NoExact::NotConstant {
                segment: 1,
                input: 1
            })
        ),
        "{e}"
    );
    assert!(e.to_string().contains("piecewise-constant"), "{e}");
    // ... but the direct methods handle them.
    let d = simulate(&Riccati, &[0.0], &u, &SimOptions::new(Method::Direct)).unwrap();
    let p = Riccati
        .direct_projective(pt(0.0), &u, &opts(1e-12))
        .unwrap();
    assert!((p.point(1.0).unwrap().x() - d.final_state()[0]).abs() < 1e-10);
    // Points.
    assert!(ProjectivePoint::new(0.0, 0.0).is_err());
    assert!(ProjectivePoint::new(f64::NAN, 1.0).is_err());
    assert!(ProjectivePoint::affine(f64::NAN).is_err());
    assert!(
        ProjectivePoint::affine(f64::NEG_INFINITY)
            .unwrap()
            .is_infinity()
    );
    assert_eq!(ProjectivePoint::INFINITY.x(), f64::INFINITY);
    // Times outside the coefficients' span, or outside a path.
    let coef = Coefficients::controls(&u).unwrap();
    let e = GeneralSolution::from_one(&coef, &p, 0.0, &[2.0], &ReductionOptions::default())
        .unwrap_err();
    assert!(e.to_string().contains("outside"), "{e}");
    let e = p.point(1.5).unwrap_err();
    assert!(e.to_string().contains("interval"), "{e}");
    let e = GeneralSolution::from_three(&p, &p, &p, f64::NAN, &[0.5]).unwrap_err();
    assert!(e.to_string().contains("finite"), "{e}");
    // Initial states: non-finite is refused by simulate.
    let e = simulate(
        &Riccati,
        &[f64::INFINITY],
        &u,
        &SimOptions::new(Method::Exact),
    )
    .unwrap_err();
    assert!(matches!(e, SystemError::Domain { .. }), "{e}");
    let e = superposition_check(&u, pt(0.0), &[], 10, 1e-10).unwrap_err();
    assert!(
        matches!(
            e,
            SystemError::Parameter(ParameterError::ParticularSolutions(0))
        ),
        "{e}"
    );
    // The particular solution trait is implemented by paths and closures.
    fn takes(_: &impl ParticularSolution) {}
    takes(&p);
    takes(&tan_from(0.0));
}

#[test]
fn the_system_interface() {
    assert_eq!(Riccati.name(), "riccati");
    assert_eq!(Riccati.state_names(), vec!["x"]);
    assert_eq!(Riccati.input_names(), vec!["b0", "b1", "b2"]);
    assert!(Riccati.domain().check(&[1e300]).is_ok());
    assert!(Riccati.domain().check(&[f64::INFINITY]).is_err());
    let mut dx = [0.0];
    Riccati.rhs(&[2.0], &[1.0, -1.0, 0.5], &mut dx).unwrap();
    assert_eq!(dx[0], 1.0 - 2.0 + 2.0);
}

/// Found in review: the exact solution at a huge time is one closed-form
/// step (it used to take time proportional to t), an infinite time is an
/// error, and a reduction whose panels fall below the floating-point
/// resolution stops with an error instead of looping.
#[test]
fn huge_times_and_tiny_panels_are_handled() {
    let u = Controls::constant(&[(1.0, vec![1.0, 0.0, 1.0])]).unwrap();
    // x' = 1 + x^2 on [0, 1], extended past the end with the last segment.
    let x = Riccati.exact_projective(pt(0.0), &u, &[1e13]).unwrap();
    assert!(
        x[0].chordal_distance(&pt((1e13f64).tan())) < 1e-2,
        "{:?}",
        x[0]
    );
    // A hyperbolic segment over a long time: no overflow, the attracting
    // fixed point of x' = 1 - x^2 is x = 1.
    let v = Controls::constant(&[(1e6, vec![1.0, 0.0, -1.0])]).unwrap();
    let x = Riccati.exact_projective(pt(0.3), &v, &[1e6]).unwrap();
    assert!((x[0].x() - 1.0).abs() < 1e-12, "{:?}", x[0]);
    let e = Riccati
        .exact_projective(pt(0.0), &u, &[f64::INFINITY])
        .unwrap_err();
    assert!(e.to_string().contains("finite"), "{e}");
    let f = |_t: f64| [1e17, 0.0, 0.0];
    let b = Coefficients::smooth(&f);
    let x1 = |t: f64| ProjectivePoint::affine(1e17 * t);
    let opts = ReductionOptions {
        check_tol: None,
        ..ReductionOptions::default()
    };
    match GeneralSolution::from_one(&b, &x1, 1.0, &[2.0], &opts) {
        Err(SystemError::Domain { constraint, .. }) => {
            assert!(
                constraint.contains("floating-point resolution"),
                "{constraint}"
            )
        }
        other => panic!("{:?}", other.map(|g| g.panels())),
    }
}
