//! Property tests of `lie-systems`: the concrete controllable systems,
//! their controls and their simulation.
//!
//! What is checked, on bounded random inputs (proptest):
//!
//! - For random controls (piecewise constant, piecewise polynomial of degree
//!   at most 2, Fourier with `|omega| <= 6`; 1–3 segments of durations in
//!   `[0.1, 1]`, values in `[-1, 1]`) and random initial states, the exact
//!   solution (Wei–Norman plus the action) and the direct one (Dormand–Prince
//!   on the original equations) agree to `1e-9` at every sample, for
//!   `brockett`, `rigid-body` (angles compared modulo `2 pi`), `chained:3..6`,
//!   the `kinematic-car` with chained inputs, and the `unicycle` with
//!   piecewise-constant inputs.
//! - The car driven through the feedback (direct integration of the physical
//!   equations with `c = F(x) b`) equals the chained-form solution of
//!   [`Chained::new(4)`](Chained::new), started at the chained coordinates of
//!   `x0`, mapped back with [`Feedback::from_new`] (wheelbases 1 and 2.7).
//! - The change of coordinates round-trips: `from_new(to_new(x)) = x` on
//!   the domain and `to_new(from_new(z)) = z` on `R^4`.
//! - The pushforward (automatic differentiation through
//!   [`chained_coordinates`]) of [`new_input_fields`] is the chained-form
//!   fields `X1 = d_x1 + x2 d_x3 + x3 d_x4`, `X2 = d_x2`; the physical
//!   right-hand side with `c = physical_inputs(x, b)` pushes forward to
//!   `b1 X1 + b2 X2`.
//! - Angles of the rigid body and the unicycle are output in `(-pi, pi]` and
//!   agree modulo `2 pi` with the unwrapped solution.
//! - Bad input, one test each: controls of the wrong arity, non-finite values
//!   and non-positive durations, initial states outside the domain,
//!   trajectories that leave it, exact simulations a system does not have,
//!   unknown system names, initial states of the wrong length.

use std::f64::consts::{FRAC_PI_2, PI};
use std::sync::LazyLock;

use lie_reduction::UPoly;
use lie_systems::{
    Brockett, Chained, ControlSegment, ControlSystem, Controls, ControlsError, Feedback, Input,
    InputKind, KinematicCar, Method, NoExact, ParameterError, RigidBody, SimOptions, SystemError,
    Trajectory, Unicycle, chained_coordinates, new_input_fields, simulate, system_by_name,
    wrap_angle,
};
#[path = "spec_systems/mod.rs"]
mod spec_systems;

use num_dual::Dual64;
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

// ---------------------------------------------------------------------------
// Configuration, systems and strategies
// ---------------------------------------------------------------------------

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/proptest-regressions/systems_properties.txt"
        )))),
        ..ProptestConfig::default()
    }
}

// Building a system derives its closure, action and Wei–Norman system, and
// the propagators are cached inside it: build each once.
static BROCKETT: LazyLock<Brockett> = LazyLock::new(Brockett::new);
static RIGID_BODY: LazyLock<RigidBody> = LazyLock::new(RigidBody::new);
static CHAINED: LazyLock<Vec<Chained>> = LazyLock::new(|| {
    (3..=6)
        .map(|n| Chained::new(n).expect("3 <= n <= 24"))
        .collect()
});
static CARS: LazyLock<[KinematicCar; 2]> = LazyLock::new(|| {
    [
        KinematicCar::new(1.0).expect("positive wheelbase"),
        KinematicCar::new(2.7).expect("positive wheelbase"),
    ]
});

fn chained(n: usize) -> &'static Chained {
    &CHAINED[n - 3]
}

/// The kind of inputs on every segment.
#[derive(Clone, Copy, Debug)]
enum Family {
    Constant,
    Polynomial,
    Fourier,
}

fn family() -> impl Strategy<Value = Family> {
    prop_oneof![
        Just(Family::Constant),
        Just(Family::Polynomial),
        Just(Family::Fourier)
    ]
}

/// One input with values (coefficients) in `[-scale, scale]`.
fn input(family: Family, scale: f64) -> BoxedStrategy<Input> {
    match family {
        Family::Constant => (-1.0..=1.0f64)
            .prop_map(move |c| Input::Poly(UPoly::constant(c * scale)))
            .boxed(),
        Family::Polynomial => prop::collection::vec(-1.0..=1.0f64, 1..=3)
            .prop_map(move |c| Input::Poly(UPoly::new(c.iter().map(|a| a * scale).collect())))
            .boxed(),
        Family::Fourier => (
            -1.0..=1.0f64,
            prop::collection::vec((-6.0..=6.0f64, -1.0..=1.0f64, -1.0..=1.0f64), 1..=2),
        )
            .prop_map(move |(c0, terms)| Input::Fourier {
                c0: c0 * scale,
                terms: terms
                    .into_iter()
                    .map(|(w, a, b)| (w, a * scale, b * scale))
                    .collect(),
            })
            .boxed(),
    }
}

/// 1–3 segments of durations in `[0.1, 1]`, `arity` inputs of `family`.
fn controls_of(family: Family, arity: usize, scale: f64) -> impl Strategy<Value = Controls> {
    prop::collection::vec(
        (
            0.1..=1.0f64,
            prop::collection::vec(input(family, scale), arity),
        ),
        1..=3,
    )
    .prop_map(|segments| {
        Controls::new(
            segments
                .into_iter()
                .map(|(duration, u)| ControlSegment::new(duration, u))
                .collect(),
            None,
        )
        .expect("the strategy builds valid controls")
    })
}

/// Controls of any family.
fn controls(arity: usize, scale: f64) -> impl Strategy<Value = Controls> {
    family().prop_flat_map(move |f| controls_of(f, arity, scale))
}

fn point(n: usize, r: f64) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-r..=r, n)
}

/// A car state with `|theta|, |phi| <= 0.5`.
fn car_state() -> impl Strategy<Value = Vec<f64>> {
    (-2.0..=2.0f64, -2.0..=2.0f64, -0.5..=0.5f64, -0.5..=0.5f64)
        .prop_map(|(x, y, th, ph)| vec![x, y, th, ph])
}

fn opts(method: Method) -> SimOptions {
    SimOptions::new(method)
}

/// The largest difference between two trajectories over all samples;
/// components in `angles` are compared modulo `2 pi`.
fn max_diff(a: &Trajectory, b: &Trajectory, angles: &[usize]) -> f64 {
    assert_eq!(a.t, b.t, "different sample times");
    assert_eq!(a.states.len(), b.states.len());
    let mut m = 0.0f64;
    for (x, y) in a.states.iter().zip(&b.states) {
        assert_eq!(x.len(), y.len());
        for (i, (p, q)) in x.iter().zip(y).enumerate() {
            let d = if angles.contains(&i) {
                wrap_angle(p - q).abs()
            } else {
                (p - q).abs()
            };
            // NaN must count as a failure.
            m = if d.is_nan() { f64::INFINITY } else { m.max(d) };
        }
    }
    m
}

fn exact_vs_direct(
    system: &dyn ControlSystem,
    x0: &[f64],
    u: &Controls,
    angles: &[usize],
) -> Result<f64, SystemError> {
    let exact = simulate(system, x0, u, &opts(Method::Exact))?;
    let direct = simulate(system, x0, u, &opts(Method::Direct))?;
    assert_eq!(exact.states.len(), 101);
    Ok(max_diff(&exact, &direct, angles))
}

/// `dPsi(x) v` by forward-mode automatic differentiation.
fn pushforward(l: f64, x: &[f64], v: &[f64]) -> [f64; 4] {
    let xd: Vec<Dual64> = x.iter().zip(v).map(|(&a, &b)| Dual64::new(a, b)).collect();
    chained_coordinates(l, &xd).map(|d| d.eps)
}

/// The chained-form fields `X1 = d_x1 + x2 d_x3 + x3 d_x4`, `X2 = d_x2`.
fn chained_fields(z: &[f64]) -> [[f64; 4]; 2] {
    [[1.0, 0.0, z[1], z[2]], [0.0, 1.0, 0.0, 0.0]]
}

fn assert_close(got: &[f64], want: &[f64], rel: f64, what: &str) {
    let scale = want.iter().fold(1.0f64, |m, w| m.max(w.abs()));
    assert_eq!(got.len(), want.len(), "{what}: lengths");
    assert!(
        approx::abs_diff_eq!(got, want, epsilon = rel * scale),
        "{what}: {got:?} vs {want:?}"
    );
}

// ---------------------------------------------------------------------------
// Exact against direct
// ---------------------------------------------------------------------------

const TOL: f64 = 1e-9;

proptest! {
    #![proptest_config(config(24))]

    #[test]
    fn brockett_exact_equals_direct(x0 in point(3, 2.0), u in controls(2, 1.0)) {
        let d = exact_vs_direct(&*BROCKETT, &x0, &u, &[]).unwrap();
        prop_assert!(d < TOL, "max difference {d:e}");
    }

    #[test]
    fn rigid_body_exact_equals_direct(
        x0 in (-2.0..=2.0f64, -2.0..=2.0f64, -PI..=PI).prop_map(|(a, b, c)| vec![a, b, c]),
        u in controls(2, 1.0),
    ) {
        let d = exact_vs_direct(&*RIGID_BODY, &x0, &u, &[2]).unwrap();
        prop_assert!(d < TOL, "max difference {d:e}");
    }

    /// Polynomial controls above the compiled closed form's degree (11 to
    /// 16, the minimum-energy controls' degree), which the exact
    /// propagation integrates by polynomial quadratures.
    #[test]
    fn high_degree_exact_equals_direct(
        which in 0usize..3,
        x0 in point(5, 1.0),
        u in prop::collection::vec(
            (0.1..=1.0f64, prop::collection::vec(prop::collection::vec(-1.0..=1.0f64, 12..=17), 2)),
            1..=2,
        ),
    ) {
        let u = Controls::new(
            u.into_iter()
                .map(|(duration, inputs)| {
                    let inputs = inputs
                        .into_iter()
                        .map(|c| Input::Poly(UPoly::new(c.iter().enumerate().map(|(j, a)| a / (j + 1) as f64).collect())))
                        .collect();
                    ControlSegment::new(duration, inputs)
                })
                .collect(),
            None,
        )
        .unwrap();
        prop_assert!(u.degree().unwrap() > 10);
        let (system, angles): (&dyn ControlSystem, &[usize]) = match which {
            0 => (&*RIGID_BODY, &[2]),
            1 => (chained(4), &[]),
            _ => (chained(5), &[]),
        };
        let n = system.state_names().len();
        let d = exact_vs_direct(system, &x0[..n], &u, angles).unwrap();
        prop_assert!(d < TOL, "{}: max difference {d:e}", system.name());
    }

    #[test]
    fn chained_exact_equals_direct(
        (n, x0) in (3usize..=6).prop_flat_map(|n| (Just(n), point(n, 1.0))),
        u in controls(2, 1.0),
    ) {
        let d = exact_vs_direct(chained(n), &x0, &u, &[]).unwrap();
        prop_assert!(d < TOL, "chained:{n}: max difference {d:e}");
    }

    #[test]
    fn car_chained_inputs_exact_equals_direct(
        which in 0usize..2,
        x0 in car_state(),
        u in controls(2, 0.3),
    ) {
        let car = &CARS[which];
        let exact = simulate(car, &x0, &u, &opts(Method::Exact)).unwrap();
        let direct = match simulate(car, &x0, &u, &opts(Method::Direct)) {
            Err(SystemError::LeftDomain { .. }) => None,
            other => Some(other.unwrap()),
        };
        prop_assume!(direct.is_some(), "the direct trajectory left the domain");
        let d = max_diff(&exact, &direct.unwrap(), &[]);
        prop_assert!(d < TOL, "l = {}: max difference {d:e}", car.wheelbase());
    }

    #[test]
    fn unicycle_exact_equals_direct(
        x0 in (-2.0..=2.0f64, -2.0..=2.0f64, -PI..=PI).prop_map(|(a, b, c)| vec![a, b, c]),
        u in controls_of(Family::Constant, 2, 1.0),
    ) {
        let d = exact_vs_direct(&Unicycle, &x0, &u, &[2]).unwrap();
        prop_assert!(d < TOL, "max difference {d:e}");
    }
}

// ---------------------------------------------------------------------------
// The feedback and the change of coordinates
// ---------------------------------------------------------------------------

proptest! {
    #![proptest_config(config(24))]

    /// Direct integration of (sist_Murr_Sas) with `c = F(x) b` is the chained
    /// form solved exactly from `Psi(x0)` and mapped back.
    #[test]
    fn car_through_feedback_is_chained_form_mapped_back(
        which in 0usize..2,
        x0 in car_state(),
        u in controls(2, 0.3),
    ) {
        let car = &CARS[which];
        let o = opts(Method::Direct).inputs(Some(InputKind::Chained));
        let direct = match simulate(car, &x0, &u, &o) {
            Err(SystemError::LeftDomain { .. }) => None,
            other => Some(other.unwrap()),
        };
        prop_assume!(direct.is_some(), "the direct trajectory left the domain");
        let direct = direct.unwrap();
        let z0 = car.to_new(&x0).unwrap();
        let chain = simulate(chained(4), &z0, &u, &opts(Method::Exact)).unwrap();
        let mapped = Trajectory {
            t: chain.t.clone(),
            states: chain.states.iter().map(|z| car.from_new(z).unwrap()).collect(),
        };
        let d = max_diff(&direct, &mapped, &[]);
        prop_assert!(d < TOL, "l = {}: max difference {d:e}", car.wheelbase());
    }
}

/// Points of the domain `|theta|, |phi| < pi/2 - 1e-3`.
fn domain_point() -> impl Strategy<Value = Vec<f64>> {
    let a = FRAC_PI_2 - 1e-3;
    (-10.0..=10.0f64, -10.0..=10.0f64, -a..=a, -a..=a).prop_map(|(x, y, th, ph)| vec![x, y, th, ph])
}

proptest! {
    #![proptest_config(config(32))]

    #[test]
    fn from_new_inverts_to_new(which in 0usize..2, x in domain_point()) {
        let car = &CARS[which];
        let z = car.to_new(&x).unwrap();
        let back = car.from_new(&z).unwrap();
        for (i, (a, b)) in x.iter().zip(&back).enumerate() {
            prop_assert!((a - b).abs() <= 1e-12 * (1.0 + a.abs()), "component {i}: {x:?} -> {z:?} -> {back:?}");
        }
    }

    #[test]
    fn to_new_inverts_from_new(which in 0usize..2, z in point(4, 10.0)) {
        let car = &CARS[which];
        let x = car.from_new(&z).unwrap();
        prop_assert!(ControlSystem::domain(car).check(&x).is_ok(), "from_new({z:?}) = {x:?} is outside the domain");
        let back = car.to_new(&x).unwrap();
        for (i, (a, b)) in z.iter().zip(&back).enumerate() {
            prop_assert!((a - b).abs() <= 1e-12 * (1.0 + a.abs()), "component {i}: {z:?} -> {x:?} -> {back:?}");
        }
    }

    /// `dPsi(x) X_a(x) = X_a^chained(Psi(x))` for the new input fields.
    #[test]
    fn new_input_fields_push_forward_to_the_chained_fields(
        which in 0usize..2,
        x in (-3.0..=3.0f64, -3.0..=3.0f64, -1.2..=1.2f64, -1.2..=1.2f64).prop_map(|(a, b, c, d)| vec![a, b, c, d]),
    ) {
        let l = CARS[which].wheelbase();
        let z = chained_coordinates(l, &x);
        let want = chained_fields(&z);
        for (a, field) in new_input_fields(l, &x).iter().enumerate() {
            let got = pushforward(l, &x, field);
            assert_close(&got, &want[a], 1e-12, &format!("l = {l}, X{} at {x:?}", a + 1));
        }
    }

    /// The physical right-hand side with `c = physical_inputs(x, b)` pushes
    /// forward to `b1 X1 + b2 X2` at `Psi(x)`.
    #[test]
    fn feedback_gives_the_chained_form(
        which in 0usize..2,
        x in (-3.0..=3.0f64, -3.0..=3.0f64, -1.2..=1.2f64, -1.2..=1.2f64).prop_map(|(a, b, c, d)| vec![a, b, c, d]),
        b in point(2, 2.0),
    ) {
        let car = &CARS[which];
        let l = car.wheelbase();
        let c = car.physical_inputs(&x, &b);
        prop_assert_eq!(c.len(), 2);
        let mut dx = [0.0; 4];
        car.rhs(&x, &c, &mut dx).unwrap();
        let got = pushforward(l, &x, &dx);
        let z = chained_coordinates(l, &x);
        let f = chained_fields(&z);
        let want: Vec<f64> = (0..4).map(|i| b[0] * f[0][i] + b[1] * f[1][i]).collect();
        assert_close(&got, &want, 1e-12, &format!("l = {l}, x = {x:?}, b = {b:?}"));
    }
}

// ---------------------------------------------------------------------------
// Angle wrapping
// ---------------------------------------------------------------------------

fn in_half_open(a: f64) -> bool {
    a > -PI && a <= PI
}

/// `a` and `b` differ by a multiple of `2 pi` (to `tol`, relative to `|a|`).
fn same_angle(a: f64, b: f64, tol: f64) -> bool {
    let k = (a - b) / (2.0 * PI);
    (k - k.round()).abs() * 2.0 * PI <= tol * (1.0 + a.abs())
}

proptest! {
    #![proptest_config(config(64))]

    /// The hand-written right-hand sides of the systems given by their
    /// fields (Brockett, rigid body, chained form) are `sum_a u_a X_a(x)`
    /// of the fields their [`LieSystem`](lie_systems::LieSystem) holds.
    #[test]
    fn hand_written_rhs_is_the_sum_of_the_fields(
        x in point(6, 3.0),
        u in point(2, 2.0),
    ) {
        let mut systems: Vec<(&dyn ControlSystem, &lie_systems::LieSystem)> = vec![
            (&*BROCKETT, BROCKETT.lie_system()),
            (&*RIGID_BODY, RIGID_BODY.lie_system()),
        ];
        for n in 3..=6 {
            systems.push((chained(n), chained(n).lie_system().unwrap()));
        }
        for (system, lie) in systems {
            let n = system.state_names().len();
            prop_assert_eq!(system.state_names(), lie.state_names());
            let (mut hand, mut fields) = (vec![0.0; n], vec![0.0; n]);
            system.rhs(&x[..n], &u, &mut hand).unwrap();
            lie.rhs(&x[..n], &u, &mut fields);
            assert_close(&hand, &fields, 1e-14, system.name());
        }
    }
}

proptest! {
    #![proptest_config(config(24))]

    /// Large controls so that the angle winds several times.
    #[test]
    fn rigid_body_angle_is_wrapped(
        x0 in (-2.0..=2.0f64, -2.0..=2.0f64, -PI..=PI).prop_map(|(a, b, c)| vec![a, b, c]),
        u in controls(2, 3.0),
    ) {
        let rb = &*RIGID_BODY;
        let total = u.total_time();
        let raw = rb.lie_system().solve(&x0, &u, &[total]).unwrap();
        for method in [Method::Exact, Method::Direct] {
            let t = simulate(rb, &x0, &u, &opts(method)).unwrap();
            for s in &t.states {
                prop_assert!(in_half_open(s[2]), "{method:?}: theta = {} not in (-pi, pi]", s[2]);
            }
            let last = t.final_state()[2];
            prop_assert!(same_angle(raw[0][2], last, 1e-9), "{method:?}: {} vs unwrapped {}", last, raw[0][2]);
        }
    }

    #[test]
    fn unicycle_angle_is_wrapped(
        x0 in (-2.0..=2.0f64, -2.0..=2.0f64, -PI..=PI).prop_map(|(a, b, c)| vec![a, b, c]),
        u in controls_of(Family::Constant, 2, 5.0),
    ) {
        // theta(T) = theta0 + sum omega_j d_j.
        let raw = x0[2]
            + u.segments().iter().map(|s| s.duration() * s.inputs()[1].eval(0.0)).sum::<f64>();
        for method in [Method::Exact, Method::Direct] {
            let t = simulate(&Unicycle, &x0, &u, &opts(method)).unwrap();
            for s in &t.states {
                prop_assert!(in_half_open(s[2]), "{method:?}: theta = {} not in (-pi, pi]", s[2]);
            }
            let last = t.final_state()[2];
            prop_assert!(same_angle(raw, last, 1e-9), "{method:?}: {last} vs unwrapped {raw}");
        }
    }

    #[test]
    fn wrap_angle_lands_in_half_open_interval(a in -100.0..=100.0f64) {
        let w = wrap_angle(a);
        prop_assert!(in_half_open(w), "wrap_angle({a}) = {w}");
        prop_assert!(same_angle(a, w, 1e-14), "wrap_angle({a}) = {w}");
    }
}

#[test]
fn wrap_angle_at_the_ends_of_the_interval() {
    assert_eq!(wrap_angle(PI), PI);
    assert_eq!(
        wrap_angle(-PI),
        PI,
        "-pi is outside (-pi, pi]; it must map to pi"
    );
    assert_eq!(wrap_angle(0.0), 0.0);
    for a in [
        3.0 * PI,
        -3.0 * PI,
        2.0 * PI,
        -2.0 * PI,
        1e-300,
        -1e-300,
        -1e-17,
    ] {
        let w = wrap_angle(a);
        assert!(in_half_open(w), "wrap_angle({a}) = {w}");
        assert!(same_angle(a, w, 1e-14), "wrap_angle({a}) = {w}");
    }
    let mut x = [0.0, 0.0, -PI];
    RIGID_BODY.domain().normalise(&mut x);
    assert_eq!(x[2], PI);
    let mut x = [0.0, 0.0, -PI];
    Unicycle.domain().normalise(&mut x);
    assert_eq!(x[2], PI);
}

// ---------------------------------------------------------------------------
// Bad input
// ---------------------------------------------------------------------------

fn all_systems() -> Vec<&'static dyn ControlSystem> {
    vec![
        &*BROCKETT,
        &*RIGID_BODY,
        chained(3),
        chained(6),
        &CARS[0],
        &CARS[1],
        &Unicycle,
    ]
}

#[test]
fn controls_of_the_wrong_arity() {
    for arity in [1usize, 3] {
        let u = Controls::constant(&[(0.5, vec![0.1; arity])]).unwrap();
        for system in all_systems() {
            let x0 = vec![0.0; system.state_names().len()];
            for method in [Method::Exact, Method::Direct] {
                match simulate(system, &x0, &u, &opts(method)) {
                    Err(SystemError::Controls(ControlsError { detail, .. })) => {
                        assert!(detail.contains('2'), "{}: {detail}", system.name());
                    }
                    other => panic!(
                        "{} {method:?} with {arity} inputs: {other:?}",
                        system.name()
                    ),
                }
            }
        }
    }
    // The car with physical inputs needs two as well.
    let u = Controls::constant(&[(0.5, vec![0.1])]).unwrap();
    let o = opts(Method::Direct).inputs(Some(InputKind::Physical));
    assert!(matches!(
        simulate(&CARS[0], &[0.0; 4], &u, &o),
        Err(SystemError::Controls(..))
    ));
}

#[test]
fn non_finite_control_values() {
    // JSON has no NaN or infinity literals; a number out of range, a NaN
    // literal and a string are all rejected as controls errors.
    for text in [
        r#"{"segments": [{"duration": 1, "u": [1e999, 0]}]}"#,
        r#"{"segments": [{"duration": 1, "u": [NaN, 0]}]}"#,
        r#"{"segments": [{"duration": 1, "u": [{"poly": [0, -1e400]}, 0]}]}"#,
        r#"{"segments": [{"duration": 1e999, "u": [0, 0]}]}"#,
        r#"{"segments": [{"duration": 1, "u": [0, {"fourier": {"c0": 0, "terms": [[1e999, 1, 0]]}}]}]}"#,
    ] {
        match Controls::from_json(text) {
            Err(ControlsError { .. }) => {}
            other => panic!("{text}: {other:?}"),
        }
    }
    // Through the programmatic constructors.
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        match Controls::constant(&[(1.0, vec![0.0, 0.0]), (1.0, vec![0.0, bad])]) {
            Err(ControlsError { segment, input, .. }) => {
                assert_eq!((segment, input), (2, 2), "{bad}");
            }
            other => panic!("{bad}: {other:?}"),
        }
        let c = Controls::new(
            vec![ControlSegment::new(
                1.0,
                vec![
                    Input::Poly(UPoly::new(vec![0.0, bad])),
                    Input::Fourier {
                        c0: 0.0,
                        terms: vec![(1.0, 0.0, 0.0)],
                    },
                ],
            )],
            None,
        );
        assert!(
            matches!(
                c,
                Err(ControlsError {
                    segment: 1,
                    input: 1,
                    ..
                })
            ),
            "{bad}"
        );
        let c = Controls::new(
            vec![ControlSegment::new(
                1.0,
                vec![
                    Input::Poly(UPoly::constant(0.0)),
                    Input::Fourier {
                        c0: 0.0,
                        terms: vec![(bad, 1.0, 0.0)],
                    },
                ],
            )],
            None,
        );
        assert!(
            matches!(
                c,
                Err(ControlsError {
                    segment: 1,
                    input: 2,
                    ..
                })
            ),
            "{bad}"
        );
    }
}

#[test]
fn zero_and_negative_durations() {
    for d in ["0", "-0.5", "-0.0"] {
        let text = format!(
            r#"{{"segments": [{{"duration": 1, "u": [1, 0]}}, {{"duration": {d}, "u": [1, 0]}}]}}"#
        );
        match Controls::from_json(&text) {
            Err(e @ ControlsError { segment: 2, .. }) => {
                assert!(e.to_string().contains("segment 2"), "{e}");
            }
            other => panic!("duration {d}: {other:?}"),
        }
    }
    for d in [0.0, -1.0, f64::NAN] {
        assert!(
            matches!(
                Controls::constant(&[(d, vec![1.0, 0.0])]),
                Err(ControlsError { segment: 1, .. })
            ),
            "duration {d}"
        );
    }
}

#[test]
fn initial_state_outside_the_car_domain() {
    let cases: [([f64; 4], &str); 5] = [
        ([0.0, 0.0, FRAC_PI_2, 0.0], "theta"),
        ([0.0, 0.0, -2.0, 0.0], "theta"),
        ([0.0, 0.0, 0.0, FRAC_PI_2], "phi"),
        ([0.0, 0.0, 0.3, -1.6], "phi"),
        ([0.0, 0.0, 0.0, f64::NAN], "finite"),
    ];
    let u = Controls::constant(&[(0.5, vec![0.1, 0.1])]).unwrap();
    for car in &*CARS {
        for (x0, name) in cases {
            for method in [Method::Exact, Method::Direct] {
                for kind in [InputKind::Chained, InputKind::Physical] {
                    let o = opts(method).inputs(Some(kind));
                    match simulate(car, &x0, &u, &o) {
                        Err(SystemError::Domain {
                            constraint, state, ..
                        }) => {
                            assert!(constraint.contains(name), "{x0:?}: {constraint}");
                            assert_eq!(state.len(), 4);
                        }
                        other => panic!("{x0:?} {method:?} {kind:?}: {other:?}"),
                    }
                }
            }
        }
        // to_new refuses the same states.
        for (x0, _) in &cases[..4] {
            assert!(
                matches!(car.to_new(x0), Err(SystemError::Domain { .. })),
                "{x0:?}"
            );
        }
    }
}

/// `phi' = c2 = 1` from `phi = 0` (and `c1 = 0`): `|phi|` reaches `pi/2` at
/// `t = pi/2`.
fn steer_phi_past_the_boundary() -> Result<Trajectory, SystemError> {
    let u = Controls::from_json(
        r#"{"inputs": "physical", "segments": [{"duration": 2.0, "u": [0.0, 1.0]}]}"#,
    )
    .unwrap();
    simulate(&CARS[0], &[0.0; 4], &u, &opts(Method::Direct))
}

#[test]
fn trajectory_that_leaves_the_domain_through_phi() {
    match steer_phi_past_the_boundary() {
        Err(SystemError::LeftDomain { t, constraint }) => {
            assert!(constraint.contains("|phi| < pi/2"), "{constraint}");
            // Not before the crossing, not after the end.
            assert!((FRAC_PI_2..=2.0).contains(&t), "t = {t}");
        }
        other => panic!("{other:?}"),
    }
    // Stopping short of the boundary is fine.
    let u = Controls::from_json(
        r#"{"inputs": "physical", "segments": [{"duration": 1.5, "u": [0.0, 1.0]}]}"#,
    )
    .unwrap();
    let t = simulate(&CARS[0], &[0.0; 4], &u, &opts(Method::Direct)).unwrap();
    assert!((t.final_state()[3] - 1.5).abs() < 1e-12);
}

#[test]
fn exact_car_with_physical_inputs_is_unsupported() {
    let u = Controls::constant(&[(0.5, vec![0.1, 0.1])]).unwrap();
    let o = opts(Method::Exact).inputs(Some(InputKind::Physical));
    assert!(matches!(
        simulate(&CARS[0], &[0.0; 4], &u, &o),
        Err(SystemError::NoExact(NoExact::PhysicalInputs { .. }))
    ));
    // Also when the document says so.
    let u = Controls::from_json(
        r#"{"inputs": "physical", "segments": [{"duration": 0.5, "u": [0.1, 0.1]}]}"#,
    )
    .unwrap();
    match simulate(&CARS[1], &[0.0; 4], &u, &opts(Method::Exact)) {
        Err(e @ SystemError::NoExact(NoExact::PhysicalInputs { .. })) => {
            assert!(e.to_string().contains("chained"), "{e}")
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn exact_unicycle_needs_a_constant_turn_rate() {
    for text in [
        r#"{"segments": [{"duration": 0.5, "u": [1, 0]}, {"duration": 0.5, "u": [1, {"poly": [1, 2]}]}]}"#,
        r#"{"segments": [{"duration": 0.5, "u": [1, {"fourier": {"c0": 0, "terms": [[1, 1, 0]]}}]}]}"#,
    ] {
        let u = Controls::from_json(text).unwrap();
        match simulate(&Unicycle, &[0.0; 3], &u, &opts(Method::Exact)) {
            Err(SystemError::NoExact(
                NoExact::TurnRate { segment: 2 }
                | NoExact::Fourier {
                    segment: 1,
                    input: 2,
                },
            )) => {}
            other => panic!("{text}: {other:?}"),
        }
        // The direct method handles them.
        assert!(simulate(&Unicycle, &[0.0; 3], &u, &opts(Method::Direct)).is_ok());
    }
    // A polynomial speed under a constant turn rate is solved exactly
    // (the quadratures are exponential polynomials).
    let u = Controls::from_json(
        r#"{"segments": [{"duration": 1.5, "u": [{"poly": [1, -2, 0.5]}, 0.7]}, {"duration": 0.5, "u": [{"poly": [0, 3]}, 0]}]}"#,
    )
    .unwrap();
    let d = exact_vs_direct(&Unicycle, &[0.3, -0.2, 1.0], &u, &[2]).unwrap();
    assert!(d < 1e-9, "{d}");
    // And the unicycle has no chained form.
    let u = Controls::constant(&[(0.5, vec![1.0, 0.0])]).unwrap();
    let o = opts(Method::Direct).inputs(Some(InputKind::Chained));
    assert!(matches!(
        simulate(&Unicycle, &[0.0; 3], &u, &o),
        Err(SystemError::NoChainedForm { .. })
    ));
}

#[test]
fn system_names() {
    for (name, dim) in [
        ("brockett", 3),
        ("rigid-body", 3),
        ("kinematic-car", 4),
        ("unicycle", 3),
        ("chained:3", 3),
        ("chained:7", 7),
    ] {
        match system_by_name(name, 1.0) {
            Ok(s) => assert_eq!(s.state_names().len(), dim, "{name}"),
            Err(e) => panic!("{name}: {e}"),
        }
    }
    for name in [
        "bicycle",
        "chained:2",
        "chained:0",
        "chained:x",
        "chained:",
        "Brockett",
        "",
    ] {
        match system_by_name(name, 1.0) {
            Err(e @ (SystemError::UnknownSystem { .. } | SystemError::Parameter(_))) => {
                assert!(!e.to_string().is_empty(), "{name}")
            }
            Err(other) => panic!("{name}: {other}"),
            Ok(s) => panic!("{name} accepted as {}", s.name()),
        }
    }
    for l in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(
            matches!(
                system_by_name("kinematic-car", l),
                Err(SystemError::Parameter(ParameterError::Wheelbase(_)))
            ),
            "l = {l}"
        );
    }
}

#[test]
fn initial_state_of_the_wrong_length() {
    let u = Controls::constant(&[(0.5, vec![0.1, 0.1])]).unwrap();
    for system in all_systems() {
        let n = system.state_names().len();
        for len in [0, n - 1, n + 1] {
            let x0 = vec![0.1; len];
            for method in [Method::Exact, Method::Direct] {
                match simulate(system, &x0, &u, &opts(method)) {
                    Err(SystemError::Dimension {
                        expected, found, ..
                    }) => {
                        assert_eq!((expected, found), (n, len), "{}", system.name());
                    }
                    other => panic!(
                        "{} {method:?}, x0 of length {len}: {other:?}",
                        system.name()
                    ),
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------
// Regression tests for library bugs found while writing these tests (both
// fixed: the crossing is now located by bisection).
// ---------------------------------------------------------------------------

/// Regression (fixed): the time in `LeftDomain` used to be the time of the
/// first refused Runge–Kutta stage, not the time the trajectory leaves the
/// domain. Here `phi(t) = t` exactly, the crossing is at `pi/2 = 1.5708`,
/// and the error said `t = 1.716` (a trial stage of a long step).
#[test]
fn left_domain_time_is_the_crossing_time() {
    match steer_phi_past_the_boundary() {
        Err(SystemError::LeftDomain { t, .. }) => {
            assert!(
                (t - FRAC_PI_2).abs() < 1e-3,
                "reported t = {t}, the crossing is at pi/2"
            );
        }
        other => panic!("{other:?}"),
    }
}

/// Regression (fixed): a trajectory that runs into `|theta| = pi/2` used to
/// be reported as `SystemError::Integration("step size underflow ...")`,
/// not as `LeftDomain` naming the constraint `|theta| < pi/2`. With `c = (1, 0)`
/// and `phi = 1.2`, `theta' = tan(1.2) sec(theta)`, so `sin(theta(t)) =
/// tan(1.2) t` reaches 1 at `t = 1 / tan(1.2) = 0.3888` with an infinite
/// derivative: the steps shrink to nothing before any stage lands outside
/// the domain. (The time in the underflow message is right.)
#[test]
fn theta_boundary_is_reported_as_leaving_the_domain() {
    let t_cross = 1.0 / 1.2f64.tan();
    let u = Controls::constant(&[(1.0, vec![1.0, 0.0])]).unwrap();
    let o = opts(Method::Direct).inputs(Some(InputKind::Physical));
    match simulate(&CARS[0], &[0.0, 0.0, 0.0, 1.2], &u, &o) {
        Err(SystemError::LeftDomain { t, constraint }) => {
            assert!(constraint.contains("theta"), "{constraint}");
            assert!((t - t_cross).abs() < 1e-3, "t = {t}, crossing at {t_cross}");
        }
        other => panic!("expected LeftDomain naming |theta| < pi/2, got {other:?}"),
    }
}
