//! Systems from spec files ([`SpecSystem`]): against their built-in twins
//! and direct integration, the `lie_form` checks, and bad input.

use std::sync::LazyLock;

use lie_core::{Rational, Spec, SpecParameter};
use lie_systems::{
    Brockett, Chained, ControlSystem, Controls, Feedback, InputKind, KinematicCar, Method, NoExact,
    RigidBody, SpecSystem, SteerOptions, SystemError, Unicycle, chained_coordinates,
    physical_controls, resolve_system, simulate, state_distance, steer,
};
use proptest::prelude::*;

use super::{TOL, car_state, config, controls, exact_vs_direct, max_diff, opts};

fn example(name: &str) -> String {
    format!("{}/../examples/systems/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn text(name: &str) -> String {
    std::fs::read_to_string(example(name)).expect("the example exists")
}

fn build(text: &str, params: &[(String, Rational)]) -> Result<SpecSystem, SystemError> {
    SpecSystem::new(&Spec::parse(text, "t.toml")?, params)
}

fn wheelbase(l: &str) -> Vec<(String, Rational)> {
    vec![SpecParameter::parse_assignment(&format!("l={l}")).unwrap()]
}

static CAR_SPECS: LazyLock<[SpecSystem; 2]> = LazyLock::new(|| {
    let t = text("kinematic-car.toml");
    [
        build(&t, &[]).unwrap(),
        build(&t, &wheelbase("2.7")).unwrap(),
    ]
});
/// The car specs without their feedback: it is derived.
static DERIVED_CARS: LazyLock<[SpecSystem; 2]> = LazyLock::new(|| {
    let t = text("kinematic-car.toml");
    let start = t.find("feedback = ").unwrap();
    let end = start + t[start..].find("]]").unwrap() + 2;
    let without = format!("{}{}", &t[..start], &t[end..]);
    [
        build(&without, &[]).unwrap(),
        build(&without, &wheelbase("2.7")).unwrap(),
    ]
});
static TRAILER: LazyLock<SpecSystem> = LazyLock::new(|| build(&text("trailer.toml"), &[]).unwrap());
static CARS: LazyLock<[KinematicCar; 2]> = LazyLock::new(|| {
    [
        KinematicCar::new(1.0).unwrap(),
        KinematicCar::new(2.7).unwrap(),
    ]
});

const BROCKETT: &str = "[system]\nstate = [\"x\", \"y\", \"z\"]\nfields = [[\"1\", \"0\", \"-y\"], [\"0\", \"1\", \"x\"]]\n";

proptest! {
    #![proptest_config(config(6))]

    /// The car spec through its lie_form equals the built-in car (exact,
    /// chained inputs), and direct integration of its physical equations
    /// with the feedback applied.
    #[test]
    fn car_spec_agrees_with_the_built_in_car(x0 in car_state(), u in controls(2, 0.5), which in 0..2usize) {
        let spec = &CAR_SPECS[which];
        let car = &CARS[which];
        let ours = match simulate(spec, &x0, &u, &opts(Method::Exact)) {
            Err(SystemError::LeftDomain { .. } | SystemError::NonFinite { .. }) => return Ok(()),
            r => r.unwrap(),
        };
        let theirs = simulate(car, &x0, &u, &opts(Method::Exact)).unwrap();
        prop_assert!(max_diff(&ours, &theirs, &[]) < 1e-12, "spec vs built-in");
        match exact_vs_direct(spec, &x0, &u, &[]) {
            Ok(d) => prop_assert!(d < TOL, "exact vs direct {d}"),
            Err(SystemError::LeftDomain { .. }) => {}
            Err(e) => return Err(TestCaseError::fail(e.to_string())),
        }
    }

    /// The trailer (derived feedback, Newton inverse): exact through the
    /// lie_form against direct integration of its physical equations.
    #[test]
    fn trailer_exact_agrees_with_direct(x0 in car_state(), u in controls(2, 0.4)) {
        match exact_vs_direct(&*TRAILER, &x0, &u, &[]) {
            Ok(d) => prop_assert!(d < TOL, "exact vs direct {d}"),
            Err(SystemError::LeftDomain { .. } | SystemError::NonFinite { .. }) => {}
            Err(e) => return Err(TestCaseError::fail(e.to_string())),
        }
    }

    /// The Brockett spec is a Lie system and equals the built-in Brockett.
    #[test]
    fn brockett_spec_agrees(x0 in prop::collection::vec(-1.0..1.0f64, 3), u in controls(2, 1.0)) {
        let spec = build(BROCKETT, &[]).unwrap();
        prop_assert!(spec.exact().lie_system().is_some());
        let ours = simulate(&spec, &x0, &u, &opts(Method::Exact)).unwrap();
        let theirs = simulate(&Brockett::new(), &x0, &u, &opts(Method::Exact)).unwrap();
        prop_assert!(max_diff(&ours, &theirs, &[]) < 1e-12);
        prop_assert!(exact_vs_direct(&spec, &x0, &u, &[]).unwrap() < TOL);
    }
}

#[test]
fn physical_inputs_of_the_car_spec_match_the_built_in_feedback() {
    for (spec, car) in CAR_SPECS.iter().zip(CARS.iter()) {
        let fb = spec.exact().feedback().expect("a lie_form");
        for x in [[0.3, -0.2, 0.4, -0.3], [1.0, 2.0, -1.2, 1.1]] {
            let b = [0.7, -1.3];
            let (ours, theirs) = (fb.physical_inputs(&x, &b), car.physical_inputs(&x, &b));
            for (p, q) in ours.iter().zip(&theirs) {
                assert!((p - q).abs() < 1e-12, "{ours:?} vs {theirs:?}");
            }
            let z = fb.to_new(&x).unwrap();
            let written = chained_coordinates(car.wheelbase(), &x);
            for (p, q) in z.iter().zip(&written) {
                assert!(
                    (p - q).abs() <= 1e-15 * (1.0 + q.abs()),
                    "{z:?} vs {written:?}"
                );
            }
            let back = fb.from_new(&z).unwrap();
            for (p, q) in back.iter().zip(&x) {
                assert!((p - q).abs() < 1e-12);
            }
        }
        // Physical inputs: direct integration of the original equations.
        let u = Controls::from_json(
            r#"{"inputs": "physical", "segments": [{"duration": 1.0, "u": [0.5, 0.2]}]}"#,
        )
        .unwrap();
        let a = simulate(spec, &[0.0, 0.0, 0.1, 0.0], &u, &opts(Method::Direct)).unwrap();
        let b = simulate(car, &[0.0, 0.0, 0.1, 0.0], &u, &opts(Method::Direct)).unwrap();
        assert!(max_diff(&a, &b, &[]) < 1e-12);
    }
}

#[test]
fn derived_feedback_equals_the_given_one() {
    let given = &CAR_SPECS[0];
    let t = text("kinematic-car.toml");
    let start = t.find("feedback = ").unwrap();
    let end = start + t[start..].find("]]").unwrap() + 2;
    let without = format!("{}{}", &t[..start], &t[end..]);
    let derived = build(&without, &[]).unwrap();
    assert_eq!(derived.feedback_matrix(), given.feedback_matrix());
    // Without the inverse too: Newton's method gives the same states.
    let istart = without.find("inverse = ").unwrap();
    let bare = &without[..istart];
    let newton = build(bare, &[]).unwrap();
    let u = Controls::from_json(
        &std::fs::read_to_string(format!(
            "{}/../examples/controls-car.json",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap(),
    )
    .unwrap();
    let x0 = [0.0, 0.0, 0.1, 0.0];
    let a = simulate(&newton, &x0, &u, &opts(Method::Exact)).unwrap();
    let b = simulate(given, &x0, &u, &opts(Method::Exact)).unwrap();
    assert!(max_diff(&a, &b, &[]) < 1e-10, "{}", max_diff(&a, &b, &[]));
}

#[test]
fn a_wrong_lie_form_is_rejected_naming_input_and_component() {
    let t = text("kinematic-car.toml");
    let wrong = t.replace("\"tan(theta)\", \"y\"]", "\"tan(theta)\", \"y + x\"]");
    let e = build(&wrong, &[]).unwrap_err().to_string();
    assert!(e.contains("new input j = 1, component 4 (z4)"), "{e}");
    assert!(e.starts_with("t.toml:17:2:"), "{e}");
    let wrong = t.replace(
        "\"l*cos(theta)^3*cos(phi)^2\"",
        "\"l*cos(theta)^3*cos(phi)\"",
    );
    let e = build(&wrong, &[]).unwrap_err().to_string();
    assert!(e.contains("new input j = 2, component 2 (z2)"), "{e}");
    // No feedback exists: z1' would have to follow the steering rate.
    let start = t.find("feedback = ").unwrap();
    let end = start + t[start..].find("]]").unwrap() + 2;
    let none = format!("{}{}", &t[..start], &t[end..])
        .replace("coordinates = [\"x\"", "coordinates = [\"phi\"");
    let e = build(&none, &[]).unwrap_err().to_string();
    assert!(e.contains("no feedback"), "{e}");
}

#[test]
fn an_inverse_that_is_not_the_inverse_is_an_error_at_the_start() {
    let t = text("kinematic-car.toml").replace("\"atan(z3)\"", "\"atan(z3)/2\"");
    let sys = build(&t, &[]).unwrap();
    let u = Controls::constant(&[(1.0, vec![1.0, 0.0])]).unwrap();
    let e = simulate(&sys, &[0.0, 0.0, 0.4, 0.0], &u, &opts(Method::Exact)).unwrap_err();
    assert!(e.to_string().contains("inverse is not the inverse"), "{e}");
}

/// `x' = u / x` on `x > 0` with the `lie_form` `z = x^2`, `z' = b`
/// (feedback `beta = 1/2` derived, no `inverse`): driving `z` below 0
/// leaves the image of `F`, where Newton's method has nothing to converge
/// to; the error names `z` and the time.
#[test]
fn a_state_without_a_preimage_is_an_error_with_its_time() {
    let t = "[system]\nstate = [\"x\"]\nfields = [[\"1/x\"]]\n[system.domain]\nx = [0, 10]\n\
             [lie_form]\nstate = [\"z\"]\ncoordinates = [\"x^2\"]\nfields = [[\"1\"]]\n";
    let sys = build(t, &[]).unwrap();
    let u = Controls::constant(&[(1.0, vec![-2.0])]).unwrap();
    let e = simulate(&sys, &[1.0], &u, &opts(Method::Exact)).unwrap_err();
    let SystemError::InverseFailed { z, t: Some(t) } = &e else {
        panic!("{e}");
    };
    assert!(z[0] < 0.0 && *t > 0.5 && *t <= 1.0, "{e}");
    assert!(e.to_string().contains("cannot be inverted"), "{e}");
    // Up to z = 0.04 (x = 0.2) it is fine: the same run, shorter.
    let u = Controls::constant(&[(0.48, vec![-2.0])]).unwrap();
    let x = simulate(&sys, &[1.0], &u, &opts(Method::Exact)).unwrap();
    assert!(
        (x.final_state()[0] - 0.2).abs() < 1e-9,
        "{:?}",
        x.final_state()
    );
}

/// An exact solution in the system's own coordinates (`x' = u`, a Lie
/// system) that leaves the domain `0 < x < 10` is reported with the time
/// of the first sample outside, as direct integration reports its exit.
#[test]
fn an_exact_solution_leaving_the_domain_is_an_error_with_its_time() {
    let t = "[system]\nstate = [\"x\"]\nfields = [[\"1\"]]\n[system.domain]\nx = [0, 10]\n";
    let sys = build(t, &[]).unwrap();
    let u = Controls::constant(&[(1.0, vec![-2.0])]).unwrap();
    let e = simulate(&sys, &[1.0], &u, &opts(Method::Exact)).unwrap_err();
    let SystemError::LeftDomain { t, .. } = e else {
        panic!("{e}");
    };
    assert!((0.5..=0.51).contains(&t), "{t}");
    let SystemError::LeftDomain { t: direct, .. } =
        simulate(&sys, &[1.0], &u, &opts(Method::Direct)).unwrap_err()
    else {
        panic!("direct integration leaves the domain too");
    };
    assert!((direct - 0.5).abs() < 1e-6, "{direct}");
}

#[test]
fn steering_the_trailer_re_simulated_directly() {
    let x0 = [0.0, 0.0, 0.0, 0.0];
    let x1 = [1.0, 0.4, 0.2, -0.1];
    let r = steer(&*TRAILER, &x0, &x1, &SteerOptions::default()).unwrap();
    let d = simulate(&*TRAILER, &x0, &r.controls, &opts(Method::Direct)).unwrap();
    let err = d
        .final_state()
        .iter()
        .zip(&x1)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(err < 1e-7, "{:?}", d.final_state());
}

#[test]
fn fields_that_do_not_close_have_no_exact_solution_but_integrate_directly() {
    let t = "name = \"nc\"\n[system]\nstate = [\"x\", \"y\"]\nfields = [[\"y\", \"0\"], [\"0\", \"x^2\"]]\n";
    let sys = build(t, &[]).unwrap();
    let u = Controls::constant(&[(1.0, vec![1.0, 0.5])]).unwrap();
    let e = simulate(&sys, &[1.0, 1.0], &u, &opts(Method::Exact)).unwrap_err();
    assert!(
        matches!(e, SystemError::NoExact(NoExact::System { .. })),
        "{e}"
    );
    assert!(e.to_string().contains("--method direct"), "{e}");
    assert!(
        e.to_string().contains("do not close within dimension 64"),
        "{e}"
    );
    let d = simulate(&sys, &[1.0, 1.0], &u, &opts(Method::Direct)).unwrap();
    // x' = y, y' = x^2 / 2 from (1, 1): y^2 - x^3/3 is conserved... times 1/2.
    let [x, y] = [d.final_state()[0], d.final_state()[1]];
    assert!(((y * y - x * x * x / 3.0) - (1.0 - 1.0 / 3.0)).abs() < 1e-9);
}

#[test]
fn periodic_coordinates_wrap_and_domain_exits_have_a_time() {
    let t = "[system]\nstate = [\"x\", \"y\", \"th\"]\nperiodic = [\"th\"]\nfields = [[\"cos(th)\", \"sin(th)\", \"0\"], [\"0\", \"0\", \"1\"]]\n";
    let sys = build(t, &[]).unwrap();
    let u = Controls::constant(&[(4.0, vec![0.0, 1.0])]).unwrap();
    let d = simulate(&sys, &[0.0, 0.0, 0.0], &u, &opts(Method::Direct)).unwrap();
    let th = d.final_state()[2];
    assert!(
        (th - (4.0 - 2.0 * std::f64::consts::PI)).abs() < 1e-9,
        "{th}"
    );
    // The car's steering angle driven past pi/2.
    let u = Controls::from_json(
        r#"{"inputs": "physical", "segments": [{"duration": 2.0, "u": [0.0, 1.0]}]}"#,
    )
    .unwrap();
    let e = simulate(
        &CAR_SPECS[0],
        &[0.0, 0.0, 0.0, 0.0],
        &u,
        &opts(Method::Direct),
    )
    .unwrap_err();
    let SystemError::LeftDomain { t, constraint } = &e else {
        panic!("{e}")
    };
    assert!(
        (t - std::f64::consts::FRAC_PI_2).abs() < 1e-6 && constraint.contains("phi"),
        "{e}"
    );
}

#[test]
fn bad_input_is_a_clear_error() {
    let car = &CAR_SPECS[0];
    let u = Controls::constant(&[(1.0, vec![1.0, 0.0])]).unwrap();
    let e = simulate(car, &[0.0, 0.0, 0.1], &u, &opts(Method::Exact)).unwrap_err();
    assert!(
        matches!(
            e,
            SystemError::Dimension {
                expected: 4,
                found: 3,
                ..
            }
        ),
        "{e}"
    );
    let u3 = Controls::constant(&[(1.0, vec![1.0, 0.0, 2.0])]).unwrap();
    let e = simulate(car, &[0.0; 4], &u3, &opts(Method::Direct)).unwrap_err();
    assert!(matches!(e, SystemError::Controls(_)), "{e}");
    let e = simulate(car, &[0.0, 0.0, 1.6, 0.0], &u, &opts(Method::Direct)).unwrap_err();
    assert!(
        matches!(e, SystemError::Domain { .. }) && e.to_string().contains("theta"),
        "{e}"
    );
    let e = build(&text("kinematic-car.toml"), &[("m".into(), Rational::ONE)]).unwrap_err();
    assert!(e.to_string().contains("'m' is not a parameter"), "{e}");
    let e = SpecParameter::parse_assignment("l=two").unwrap_err();
    assert!(e.to_string().contains("'two' is not a number"), "{e}");
    let e = SpecParameter::parse_assignment("l").unwrap_err();
    assert!(e.to_string().contains("NAME=VALUE"), "{e}");
    assert!(resolve_system("brockett", 1.0, &wheelbase("2")).is_err());
    let sys = resolve_system(&example("trailer.toml"), 1.0, &[]).unwrap();
    assert_eq!(sys.input_names(), ["v", "w"]);
    let e = SpecSystem::new(&Spec::parse("basis = [\"a\"]\n", "a.toml").unwrap(), &[])
        .err()
        .unwrap();
    assert!(e.to_string().contains("no [system]"), "{e}");
}

// ---------------------------------------------------------------------------
// The built-in systems are their specs
// ---------------------------------------------------------------------------

/// The built-in systems with the spec each is made of, read afresh from
/// `examples/systems/` (or generated, for the chained form).
static BUILT_INS: LazyLock<Vec<(Box<dyn ControlSystem>, SpecSystem)>> = LazyLock::new(|| {
    let mut v: Vec<(Box<dyn ControlSystem>, SpecSystem)> = vec![
        (
            Box::new(Brockett::new()),
            build(&text("brockett.toml"), &[]).unwrap(),
        ),
        (
            Box::new(RigidBody::new()),
            build(&text("rigid-body.toml"), &[]).unwrap(),
        ),
        (
            Box::new(Unicycle),
            build(&text("unicycle.toml"), &[]).unwrap(),
        ),
        (
            Box::new(KinematicCar::new(1.0).unwrap()),
            build(&text("kinematic-car.toml"), &[]).unwrap(),
        ),
        (
            Box::new(KinematicCar::new(2.7).unwrap()),
            build(&text("kinematic-car.toml"), &wheelbase("2.7")).unwrap(),
        ),
    ];
    for n in [3, 4, 6] {
        v.push((
            Box::new(Chained::new(n).unwrap()),
            build(&Chained::spec_text(n), &[]).unwrap(),
        ));
    }
    v
});

proptest! {
    #![proptest_config(config(32))]

    /// The right-hand side each built-in writes out is `sum_i u_i Y_i(x)`
    /// of its spec's fields.
    #[test]
    fn built_in_rhs_is_its_specs_fields(x in prop::collection::vec(-1.2..1.2f64, 6), u in prop::collection::vec(-2.0..2.0f64, 2)) {
        for (sys, spec) in BUILT_INS.iter() {
            let n = spec.state_names().len();
            let (mut ours, mut theirs) = (vec![0.0; n], vec![0.0; n]);
            sys.rhs(&x[..n], &u, &mut ours).unwrap();
            spec.rhs(&x[..n], &u, &mut theirs).unwrap();
            for (a, b) in ours.iter().zip(&theirs) {
                prop_assert!((a - b).abs() <= 1e-13 * (1.0 + b.abs()), "{}: {ours:?} vs {theirs:?}", sys.name());
            }
        }
    }

    /// The car's feedback, given in its spec (evaluated as written) or
    /// derived (evaluated in the form of [`lie_core::NumericExpr::from_expr`]),
    /// is the paper's (feedback_Kinem_car) for a general wheelbase, entry
    /// by entry to a relative `4e-15`, also where the steering angle
    /// nears 0 and the canonical form `(3 cos^2(phi) sin(theta) - 3
    /// sin(theta)) / (cos^2(theta) l)` cancels.
    #[test]
    fn the_car_feedback_is_the_papers(x in car_state(), digits in -12.0..0.0f64, near in any::<bool>(), which in 0..2usize) {
        let mut x = x;
        if near {
            x[3] = x[3].signum() * 10f64.powf(digits);
        }
        let l = CARS[which].wheelbase();
        let (th, ph) = (x[2], x[3]);
        // beta[i][j]: physical input i, new input j.
        let paper = [
            [1.0, 0.0],
            [-3.0 * ph.sin().powi(2) * th.sin() / (th.cos().powi(2) * l), l * th.cos().powi(3) * ph.cos().powi(2)],
        ];
        for (name, sys) in [("given", &CAR_SPECS[which]), ("derived", &DERIVED_CARS[which])] {
            let fb = sys.exact().feedback().unwrap();
            for j in 0..2 {
                let mut e = [0.0; 2];
                e[j] = 1.0;
                let ours = fb.physical_inputs(&x, &e);
                for i in 0..2 {
                    let want: f64 = paper[i][j];
                    prop_assert!((ours[i] - want).abs() <= 4e-15 * want.abs(), "{name} beta_{}{} at {x:?}: {} vs {want}", i + 1, j + 1, ours[i]);
                }
            }
        }
    }
}

#[test]
fn built_in_systems_keep_their_names_and_domains() {
    let expected = [
        ("brockett", "R^3"),
        ("rigid-body", "R^2 x S^1 (theta wrapped to (-pi, pi])"),
        ("unicycle", "R^2 x S^1 (theta wrapped to (-pi, pi])"),
        ("kinematic-car", "R^2 x (-pi/2, pi/2) x (-pi/2, pi/2)"),
        ("kinematic-car", "R^2 x (-pi/2, pi/2) x (-pi/2, pi/2)"),
        ("chained:3", "R^3"),
        ("chained:4", "R^4"),
        ("chained:6", "R^6"),
    ];
    for ((sys, spec), (name, domain)) in BUILT_INS.iter().zip(expected) {
        assert_eq!(sys.name(), name);
        assert_eq!(sys.domain().to_string(), domain);
        assert_eq!(sys.domain(), spec.domain());
        assert_eq!(sys.state_names(), spec.state_names());
        assert_eq!(sys.input_names(), spec.input_names());
    }
    assert_eq!(RigidBody::new().domain().periodic_coordinates(), &[2]);
    let e = ControlSystem::domain(&KinematicCar::new(1.0).unwrap())
        .check(&[0.0, 0.0, 1.6, 0.0])
        .unwrap_err();
    assert_eq!(e.to_string(), "|theta| < pi/2 (theta = 1.6)");
    // The exact capability comes from the spec too.
    assert!(Brockett::new().exact().lie_system().is_some());
    assert!(
        Chained::new(5)
            .unwrap()
            .exact()
            .lie_system()
            .unwrap()
            .is_chained_form()
    );
    assert!(KinematicCar::new(1.0).unwrap().exact().feedback().is_some());
}

/// Steering controls in the physical inputs, integrated directly from the
/// start: the largest distance of the endpoint to the goal.
fn physical_miss(sys: &dyn ControlSystem, x0: &[f64], x1: &[f64]) -> f64 {
    let r = steer(sys, x0, x1, &SteerOptions::default()).unwrap();
    let c = physical_controls(sys, x0, &r.controls).unwrap();
    assert_eq!(c.kind(), Some(InputKind::Physical));
    assert_eq!(c.arity(), sys.input_names().len());
    let d = simulate(
        sys,
        x0,
        &c,
        &opts(Method::Direct).inputs(Some(InputKind::Physical)),
    )
    .unwrap();
    state_distance(sys.domain().periodic_coordinates(), d.final_state(), x1)
}

#[test]
fn steering_in_physical_inputs_reaches_the_goal_directly() {
    let cases: [(&dyn ControlSystem, [f64; 4], [f64; 4]); 4] = [
        (&CARS[0], [0.0; 4], [1.0, 0.5, 0.2, 0.1]),
        (&CARS[1], [0.3, -0.2, 0.1, -0.2], [1.5, 0.4, -0.3, 0.2]),
        (&CAR_SPECS[1], [0.0; 4], [1.0, 0.5, 0.2, 0.1]),
        (&*TRAILER, [0.0; 4], [1.0, 0.4, 0.2, -0.1]),
    ];
    for (k, (sys, x0, x1)) in cases.into_iter().enumerate() {
        let miss = physical_miss(sys, &x0, &x1);
        assert!(miss < 1e-9, "case {k}, {}: {miss:e}", sys.name());
    }
    // A Lie system's inputs are physical already.
    let b = Brockett::new();
    let r = steer(&b, &[0.0; 3], &[1.0, 0.5, 0.2], &SteerOptions::default()).unwrap();
    let c = physical_controls(&b, &[0.0; 3], &r.controls).unwrap();
    assert_eq!(c.segments(), r.controls.segments());
}

#[test]
fn physical_controls_reject_bad_input() {
    let car = &CARS[0];
    let r = steer(
        car,
        &[0.0; 4],
        &[1.0, 0.5, 0.2, 0.1],
        &SteerOptions::default(),
    )
    .unwrap();
    let three = Controls::constant(&[(1.0, vec![1.0, 0.0, 0.0])]).unwrap();
    assert!(matches!(
        physical_controls(car, &[0.0; 4], &three),
        Err(SystemError::Controls(_))
    ));
    let e = physical_controls(car, &[0.0, 0.0, 1.6, 0.0], &r.controls).unwrap_err();
    assert!(matches!(e, SystemError::Domain { .. }), "{e}");
}

/// The Brockett (Heisenberg) system in the coordinates `(a, b, c)`, `z =
/// (a, b, c + sin(a))`, with the second input doubled: fields that are not
/// polynomial, a `lie_form` that is not in chained form, and a derived
/// feedback `beta_22 = 1/2`.
const BENT_BROCKETT: &str = r#"
name = "bent brockett"
[system]
state = ["a", "b", "c"]
fields = [["1", "0", "-b - cos(a)"], ["0", "2", "2*a"]]
[lie_form]
state = ["z1", "z2", "z3"]
coordinates = ["a", "b", "c + sin(a)"]
fields = [["1", "0", "-z2"], ["0", "1", "z1"]]
inverse = ["z1", "z2", "z3 - sin(z1)"]
"#;

#[test]
fn a_lie_form_that_is_not_chained_steers_by_the_general_method() {
    let sys = build(BENT_BROCKETT, &[]).unwrap();
    let fb = sys.exact().feedback().expect("through the lie_form");
    assert!(!fb.lie_system().is_chained_form());
    assert_eq!(sys.feedback_matrix().unwrap()[1][1].to_string(), "1/2");
    let (x0, x1) = ([0.1, -0.2, 0.3], [0.8, 0.4, -0.5]);
    let r = steer(&sys, &x0, &x1, &SteerOptions::default()).unwrap();
    assert!(r.error < 1e-12, "{}", r.error);
    assert_eq!(r.controls.kind(), Some(InputKind::Chained));
    let d = simulate(&sys, &x0, &r.controls, &opts(Method::Direct)).unwrap();
    assert!(
        state_distance(&[], d.final_state(), &x1) < 1e-9,
        "{:?}",
        d.final_state()
    );
    assert!(physical_miss(&sys, &x0, &x1) < 1e-9);
}

#[test]
fn no_exact_steering_names_the_reason() {
    let cases = [
        // x^3 d_x with d_x: brackets of ever higher degree.
        (
            "[system]\nstate = [\"x\"]\nfields = [[\"1\"], [\"x^3\"]]\n",
            "do not close within dimension 64",
        ),
        // d_x and x d_x: the affine algebra of the line.
        (
            "[system]\nstate = [\"x\"]\nfields = [[\"1\"], [\"x\"]]\n",
            "2-dimensional algebra that is not nilpotent",
        ),
        (
            &text("unicycle.toml"),
            "3-dimensional algebra that is not nilpotent",
        ),
        (
            "[system]\nstate = [\"x\"]\nfields = [[\"1\"], [\"tan(x)\"]]\n",
            "not polynomial",
        ),
    ];
    for (t, reason) in cases {
        let sys = build(t, &[]).unwrap();
        let e = steer(
            &sys,
            &[0.0; 3][..sys.state_names().len()],
            &[0.5; 3][..sys.state_names().len()],
            &SteerOptions::default(),
        )
        .unwrap_err();
        assert!(matches!(e, SystemError::NoSteering { .. }), "{e}");
        let m = e.to_string();
        assert!(m.contains(reason) && m.contains("no [lie_form]"), "{m}");
    }
}

/// [`BENT_BROCKETT`] with the second field multiplied by `a`: the derived
/// feedback `beta_22 = 1/(2a)` has a pole at `a = 0`.
fn pole() -> SpecSystem {
    let t = BENT_BROCKETT.replace(r#"["0", "2", "2*a"]"#, r#"["0", "2*a", "2*a^2"]"#);
    assert_ne!(t, BENT_BROCKETT);
    build(&t, &[]).unwrap()
}

#[test]
fn physical_controls_through_a_pole_of_the_feedback_hit_the_limit() {
    let sys = pole();
    let (x0, x1) = ([-0.5, 0.0, 0.0], [0.5, 0.2, 0.1]);
    let r = steer(&sys, &x0, &x1, &SteerOptions::default()).unwrap();
    let e = physical_controls(&sys, &x0, &r.controls).unwrap_err();
    assert!(matches!(e, SystemError::Limit { limit: 16384, .. }), "{e}");
    assert!(e.to_string().contains("shorter segments"), "{e}");
    // Exactly at the pole the feedback is not finite: x0 on a = 0.
    let u = Controls::constant(&[(1.0, vec![0.0, 1.0])])
        .unwrap()
        .with_kind(Some(InputKind::Chained));
    let e = physical_controls(&sys, &[0.0, 0.0, 0.0], &u).unwrap_err();
    assert!(
        matches!(
            e,
            SystemError::NonFinite {
                what: "physical input",
                segment: 1,
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn the_domain_is_described_in_words() {
    let t = "[system]\nstate = [\"a\", \"b\", \"c\", \"d\", \"e\"]\nperiodic = [\"a\", \"c\"]\nfields = [[\"1\", \"0\", \"0\", \"0\", \"0\"]]\n[system.domain]\nd = [-1, 2.5]\ne = [-0.7853981633974483, 0.7853981633974483]\n";
    let sys = build(t, &[]).unwrap();
    assert_eq!(
        sys.domain().to_string(),
        "S^1 x R x S^1 x (-1, 2.5) x (-pi/4, pi/4) (a, c wrapped to (-pi, pi])"
    );
    let x = [0.0, 0.0, 0.0, 0.0, 0.8];
    assert_eq!(
        sys.domain().check(&x).unwrap_err().to_string(),
        "|e| < pi/4 (e = 0.8)"
    );
    let x = [0.0, 0.0, 0.0, 3.0, 0.0];
    assert_eq!(
        sys.domain().check(&x).unwrap_err().to_string(),
        "-1 < d < 2.5 (d = 3)"
    );
}
