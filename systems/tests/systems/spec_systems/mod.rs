//! Systems from spec files ([`SpecSystem`]): against their built-in twins
//! and direct integration, the `lie_form` checks, and bad input.

use std::sync::LazyLock;

use lie_core::{Rational, Spec, SpecParameter};
use lie_systems::{
    Brockett, ControlSystem, Controls, Feedback, KinematicCar, Method, NoExact, SpecSystem,
    SteerOptions, SystemError, resolve_system, simulate, steer,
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
