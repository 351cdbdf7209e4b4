//! Exact steering of the nilpotent systems.
//!
//! For each system — `brockett`, `rigid-body` (the angle compared modulo
//! `2 pi`), `chained:3..6` and the `kinematic-car` through its chained
//! coordinates (wheelbases 1 and 2.7) — random start/goal pairs from a
//! fixed-seed xorshift, in `[-1, 1]^n` (for the car `x, y` in `[-1, 1]` and
//! `theta, phi` in `[-1.2, 1.2]`):
//!
//! - every pair is solved by [`Steerer::steer`];
//! - the exact endpoint is the goal to rounding: [`SteerResult::error`],
//!   the distance of [`SteerResult::final_state`] to the goal, and an
//!   independent [`Method::Exact`] simulation of the returned controls are
//!   all below [`EXACT_TOL`];
//! - the controls re-simulated by the direct integrator
//!   ([`Method::Direct`], Dormand–Prince on the original equations, for the
//!   car through the feedback, `rtol = 1e-13`, `atol = 1e-15`) end within
//!   [`DIRECT_TOL`] of the goal.
//!
//! The 1000 pairs per system are run in every build: a debug
//! build (`opt-level = 1`) runs the whole file, with the exact and direct
//! re-simulation of every solution, in a few seconds.
//!
//! Also: a goal equal to the start, rigid-body goals given modulo `2 pi`,
//! and the car between the corners of the angle box (`|theta| = |phi| =
//! 1.2`).
//!
//! Input bounds: with `bound: Some(B)` the returned controls never exceed
//! `B` up to rounding (`B (1 + 1e-12)`, dense sampling of
//! [`Controls::eval`]) and still reach the goal, for every system (100
//! pairs, bounds 0.05 to 5); a bound above the coefficient bound of the
//! unbounded controls leaves them alone. For the car the bound is on the
//! chained inputs `b` (the controls returned).
//!
//! Bad input: a car start or goal outside the domain (`|theta| >= pi/2`,
//! `|phi| >= pi/2`) is [`SystemError::Domain`]; starts and goals of the
//! wrong length are [`SystemError::Dimension`]; non-finite coordinates are
//! [`SystemError::Domain`]; a non-positive or non-finite bound is an error;
//! the unicycle (not nilpotent) steers by its closed form (turn, drive,
//! turn), checked on random pairs with and without a bound.
//!
//! Two regression tests pin bugs of the steering found here (both fixed):
//! bounded controls that overshot the bound by one ulp, and ill-conditioned
//! rigid-body controls whose endpoint was off by `1e-9`.
//!
//! [`SteerResult::error`]: lie_systems::SteerResult::error
//! [`SteerResult::final_state`]: lie_systems::SteerResult::final_state

use std::f64::consts::{FRAC_PI_2, PI};
use std::sync::LazyLock;
use std::time::Instant;

use proptest::prelude::*;

use lie_systems::{
    Brockett, Chained, ControlSystem, Controls, Input, KinematicCar, LieSystemSteerer, Method,
    ParameterError, RigidBody, SeededRng, SimOptions, SteerOptions, SteerResult, Steerer,
    SystemError, Unicycle, simulate, state_distance, wrap_angle,
};

/// The exact endpoint error accepted (rounding level).
const EXACT_TOL: f64 = 1e-9;
/// The direct re-simulation error accepted.
const DIRECT_TOL: f64 = 1e-8;

// ---------------------------------------------------------------------------
// Systems, random pairs, checks
// ---------------------------------------------------------------------------

/// A system under test and its steering method.
struct Case {
    name: &'static str,
    system: &'static dyn ControlSystem,
    steerer: Steerer<'static>,
}

/// Every system and steerer, built once, in a fixed order, by whichever
/// test comes first.
///
/// Variables of the polynomial engine are ordered by interning order, which
/// fixes the order of the terms of every compiled polynomial and so the
/// rounding of every exact evaluation. Tests run in parallel threads: if
/// each built its own systems, that order (and the last bits of every
/// result, up to `1e-9` for the ill-conditioned rigid-body controls) would
/// change from run to run. Here every system, steerer and the propagator of
/// every control degree they use are derived before any test runs, so each
/// run computes the same numbers.
static CASES: LazyLock<Vec<Case>> = LazyLock::new(|| {
    let leak = |s: Box<dyn ControlSystem>| -> &'static dyn ControlSystem { Box::leak(s) };
    let systems: [(&'static str, &'static dyn ControlSystem); 8] = [
        ("brockett", leak(Box::new(Brockett::new()))),
        ("rigid-body", leak(Box::new(RigidBody::new()))),
        ("chained:3", leak(Box::new(Chained::new(3).unwrap()))),
        ("chained:4", leak(Box::new(Chained::new(4).unwrap()))),
        ("chained:5", leak(Box::new(Chained::new(5).unwrap()))),
        ("chained:6", leak(Box::new(Chained::new(6).unwrap()))),
        ("car:1", leak(Box::new(KinematicCar::new(1.0).unwrap()))),
        ("car:2.7", leak(Box::new(KinematicCar::new(2.7).unwrap()))),
    ];
    systems
        .into_iter()
        .map(|(name, system)| {
            let steerer = Steerer::new(system).unwrap_or_else(|e| panic!("{name}: {e}"));
            let lie = match system.exact().feedback() {
                Some(fb) => fb.lie_system(),
                None => system.exact().lie_system().unwrap(),
            };
            for d in 0..=steerer.polynomial().expect("polynomial steering").degree() {
                lie.propagator(d).unwrap();
            }
            Case {
                name,
                system,
                steerer,
            }
        })
        .collect()
});

fn case(name: &str) -> &'static Case {
    CASES
        .iter()
        .find(|c| c.name == name)
        .unwrap_or_else(|| panic!("unknown test system {name}"))
}

/// The system called `name` (see [`CASES`]).
fn system(name: &str) -> &'static dyn ControlSystem {
    case(name).system
}

/// Its steering method.
fn steerer(name: &str) -> &'static Steerer<'static> {
    &case(name).steerer
}

/// Every system of the issue.
const SYSTEMS: [&str; 8] = [
    "brockett",
    "rigid-body",
    "chained:3",
    "chained:4",
    "chained:5",
    "chained:6",
    "car:1",
    "car:2.7",
];

/// The number of random pairs per system: the 1000, in every
/// build (a debug build with `opt-level = 1` runs the whole file, steering
/// plus exact and direct re-simulation of every solution, in a few
/// seconds).
const PAIRS: usize = 1000;

fn is_car(name: &str) -> bool {
    name.starts_with("car:")
}

/// A random state: `[-1, 1]^n`, for the car `theta, phi` in `[-1.2, 1.2]`.
fn random_state(name: &str, rng: &mut SeededRng) -> Vec<f64> {
    let n = system(name).state_names().len();
    let mut x: Vec<f64> = (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect();
    if is_car(name) {
        x[2] *= 1.2;
        x[3] *= 1.2;
    }
    x
}

/// `count` random start/goal pairs for `name` (the seed depends on `salt`
/// only, so every system gets the same stream).
fn random_pairs(name: &str, count: usize, salt: u64) -> Vec<(Vec<f64>, Vec<f64>)> {
    let mut rng = SeededRng::from_state(0x2545_F491_4F6C_DD1D ^ salt);
    (0..count)
        .map(|_| (random_state(name, &mut rng), random_state(name, &mut rng)))
        .collect()
}

/// Max-norm distance, angles (the system's periodic coordinates) modulo
/// `2 pi`.
fn dist(sys: &dyn ControlSystem, a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    state_distance(sys.domain().periodic_coordinates(), a, b)
}

fn final_state(
    sys: &dyn ControlSystem,
    x0: &[f64],
    controls: &Controls,
    method: Method,
) -> Vec<f64> {
    let opts = SimOptions::new(method)
        .samples(1)
        .and_then(|o| o.tolerances(1e-13, 1e-15))
        .unwrap();
    simulate(sys, x0, controls, &opts)
        .unwrap_or_else(|e| {
            panic!(
                "{} from {x0:?}: {method:?} simulation failed: {e}",
                sys.name()
            )
        })
        .final_state()
        .to_vec()
}

/// The worst errors over a set of pairs.
#[derive(Debug, Default, Clone, Copy)]
struct Worst {
    /// `SteerResult::error`.
    reported: f64,
    /// `final_state` against the goal.
    final_state: f64,
    /// An independent exact simulation against the goal.
    exact: f64,
    /// The direct re-simulation against the goal.
    direct: f64,
}

impl Worst {
    fn max(self, o: Worst) -> Worst {
        Worst {
            reported: self.reported.max(o.reported),
            final_state: self.final_state.max(o.final_state),
            exact: self.exact.max(o.exact),
            direct: self.direct.max(o.direct),
        }
    }
}

/// Checks one solution: its exact endpoint (reported, returned, and
/// re-simulated exactly) at rounding level and the direct re-simulation
/// within [`DIRECT_TOL`].
fn check_solution(name: &str, x0: &[f64], x1: &[f64], r: &SteerResult) -> Worst {
    let sys = system(name);
    let exact = final_state(sys, x0, &r.controls, Method::Exact);
    let direct = final_state(sys, x0, &r.controls, Method::Direct);
    let w = Worst {
        reported: r.error,
        final_state: dist(sys, &r.final_state, x1),
        exact: dist(sys, &exact, x1),
        direct: dist(sys, &direct, x1),
    };
    let ctx = || format!("{name}: {x0:?} -> {x1:?}: {w:?}, controls {:?}", r.controls);
    assert!(w.reported < EXACT_TOL, "reported error: {}", ctx());
    assert!(w.final_state < EXACT_TOL, "final_state: {}", ctx());
    assert!(w.exact < EXACT_TOL, "exact re-simulation: {}", ctx());
    assert!(w.direct < DIRECT_TOL, "direct re-simulation: {}", ctx());
    w
}

/// Steers `count` random pairs of `name` with `opts`, checks each, and
/// returns the worst errors.
fn check_random_pairs(name: &str, count: usize, opts: &SteerOptions) -> Worst {
    let steer = steerer(name);
    let start = Instant::now();
    let mut worst = Worst::default();
    for (x0, x1) in random_pairs(name, count, 7) {
        let r = steer
            .steer(&x0, &x1, opts)
            .unwrap_or_else(|e| panic!("{name}: {x0:?} -> {x1:?} not solved: {e}"));
        worst = worst.max(check_solution(name, &x0, &x1, &r));
    }
    eprintln!(
        "{name}: {count} pairs solved in {:.2} s (with re-simulation); worst {worst:?}",
        start.elapsed().as_secs_f64()
    );
    worst
}

// ---------------------------------------------------------------------------
// Random pairs: every one solved, exact and direct endpoints checked
// ---------------------------------------------------------------------------

macro_rules! random_pair_tests {
    ($($test:ident => $name:literal),* $(,)?) => {$(
        #[test]
        fn $test() {
            check_random_pairs($name, PAIRS, &SteerOptions::default());
        }
    )*};
}

random_pair_tests! {
    random_pairs_brockett => "brockett",
    random_pairs_rigid_body => "rigid-body",
    random_pairs_chained_3 => "chained:3",
    random_pairs_chained_4 => "chained:4",
    random_pairs_chained_5 => "chained:5",
    random_pairs_chained_6 => "chained:6",
    random_pairs_car_wheelbase_1 => "car:1",
    random_pairs_car_wheelbase_2_7 => "car:2.7",
}

/// The angle of the rigid body is on `S^1`: goals that differ by `2 pi`
/// are the same goal, and the returned state is wrapped to `(-pi, pi]`.
#[test]
fn rigid_body_goal_modulo_two_pi() {
    let steer = steerer("rigid-body");
    let x0 = [0.2, -0.4, 3.0];
    for goal in [
        [-0.5, 0.3, -3.0],
        [-0.5, 0.3, -3.0 + 2.0 * PI],
        [0.1, 0.9, 7.0],
    ] {
        let r = steer.steer(&x0, &goal, &SteerOptions::default()).unwrap();
        assert!(r.error < EXACT_TOL, "{goal:?}: {}", r.error);
        assert!(
            r.final_state[2] > -PI && r.final_state[2] <= PI,
            "{:?}",
            r.final_state
        );
        check_solution("rigid-body", &x0, &goal, &r);
    }
}

/// A goal equal to the start (and the origin to itself) is solved, with
/// the endpoint exact.
#[test]
fn goal_equal_to_the_start() {
    for name in SYSTEMS {
        let sys = system(name);
        let steer = steerer(name);
        let n = sys.state_names().len();
        let x = random_pairs(name, 1, 3)[0].0.clone();
        for x0 in [x, vec![0.0; n]] {
            let r = steer
                .steer(&x0, &x0, &SteerOptions::default())
                .unwrap_or_else(|e| panic!("{name}: {x0:?} to itself: {e}"));
            check_solution(name, &x0, &x0, &r);
        }
    }
}

/// The car near the edges of the sampled box: `|theta| = |phi| = 1.2`
/// at start and goal, every sign combination.
#[test]
fn car_corners_of_the_angle_box() {
    for name in ["car:1", "car:2.7"] {
        let steer = steerer(name);
        let mut worst = Worst::default();
        for signs in 0..16u32 {
            let s = |b: u32| if signs & (1 << b) == 0 { 1.2 } else { -1.2 };
            let x0 = [-1.0, 1.0, s(0), s(1)];
            let x1 = [1.0, -1.0, s(2), s(3)];
            let r = steer
                .steer(&x0, &x1, &SteerOptions::default())
                .unwrap_or_else(|e| panic!("{name}: {x0:?} -> {x1:?}: {e}"));
            worst = worst.max(check_solution(name, &x0, &x1, &r));
        }
        eprintln!("{name} corners: worst {worst:?}");
    }
}

// ---------------------------------------------------------------------------
// Input bounds
// ---------------------------------------------------------------------------

/// The largest `|u_k(t)|` over a dense sampling of the controls (every
/// segment sampled at 400 points, ends included).
fn peak(controls: &Controls) -> f64 {
    let mut start = 0.0;
    let mut m = 0.0f64;
    for seg in controls.segments() {
        for i in 0..=400 {
            let s = seg.duration() * i as f64 / 400.0;
            // Through Controls::eval (global time) and the segment itself
            // (local time, so both ends of every segment are seen).
            for u in controls.eval(start + s) {
                m = m.max(u.abs());
            }
            for u in seg.inputs() {
                m = m.max(u.eval(s).abs());
            }
        }
        start += seg.duration();
    }
    m
}

/// `max_k sum_j |c_(k,j)| T^j` over the segments: a bound on `|u_k|` from
/// the polynomial coefficients.
fn coefficient_bound(controls: &Controls) -> f64 {
    controls
        .segments()
        .iter()
        .flat_map(|seg| {
            seg.inputs().iter().map(move |u| match u {
                Input::Poly(p) => p
                    .coeffs()
                    .iter()
                    .enumerate()
                    .map(|(j, a)| a.abs() * seg.duration().powi(j as i32))
                    .sum::<f64>(),
                Input::Fourier { .. } => panic!("steering returns polynomial controls"),
            })
        })
        .fold(0.0, f64::max)
}

#[test]
fn bounds_are_respected_and_the_goal_still_reached() {
    for name in SYSTEMS {
        let steer = steerer(name);
        let count = 100;
        let mut ratio = 0.0f64;
        let mut active = 0;
        for (i, (x0, x1)) in random_pairs(name, count, 11).into_iter().enumerate() {
            let free = steer.steer(&x0, &x1, &SteerOptions::default()).unwrap();
            let free_peak = peak(&free.controls);
            for b in [0.05, 0.3, 1.0, 5.0] {
                let opts = SteerOptions {
                    bound: Some(b),
                    ..SteerOptions::default()
                };
                let r = steer
                    .steer(&x0, &x1, &opts)
                    .unwrap_or_else(|e| panic!("{name} pair {i}, bound {b}: {e}"));
                let p = peak(&r.controls);
                // Up to rounding: see bound_is_never_exceeded_even_by_rounding.
                assert!(
                    p <= b * (1.0 + 1e-12),
                    "{name} pair {i}: bound {b} exceeded: peak {p}, controls {:?}",
                    r.controls
                );
                ratio = ratio.max(p / b);
                check_solution(name, &x0, &x1, &r);
                if free_peak > b {
                    active += 1;
                    assert!(
                        r.controls.total_time() > free.controls.total_time(),
                        "{name} pair {i}: the bound {b} is active but the time is not longer"
                    );
                }
                if coefficient_bound(&free.controls) <= b {
                    // Not active (the steerer scales by the coefficient
                    // bound, which may exceed the true peak): the same
                    // controls as without a bound.
                    assert_eq!(r.controls, free.controls, "{name} pair {i}, bound {b}");
                }
            }
        }
        assert!(active > 0, "{name}: no bound was active");
        eprintln!("{name}: {active} active bounds, largest peak / bound {ratio}");
    }
}

/// Regression (steering, found by the bounds test; fixed by scaling time a
/// hair above `peak / B`): the time-scaled controls could exceed the bound
/// by one ulp. The scaling makes `sum_j |c_j| T^j = B`
/// exactly in real arithmetic, but the rounded coefficients `c_j / T^(j+1)`
/// evaluated in floating point reach `B (1 + 2^-52)` (30 of 6000
/// Brockett cases with bounds 0.05 to 5, also the rigid body, `chained:3`
/// and the car).
#[test]
fn bound_is_never_exceeded_even_by_rounding() {
    let steer = steerer("brockett");
    let x0 = [-0.613071583291517, 0.7381305948030321, 0.886570958359971];
    let x1 = [0.529455362069799, 0.40763116163819313, 0.34729200850544095];
    let opts = SteerOptions {
        bound: Some(0.3),
        ..SteerOptions::default()
    };
    let r = steer.steer(&x0, &x1, &opts).unwrap();
    let p = peak(&r.controls);
    assert!(
        p <= 0.3,
        "peak {p:e} exceeds the bound 0.3: {:?}",
        r.controls
    );
}

/// Regression (steering, found by the random pairs of the bench's seed;
/// fixed: among converged starts the steerer now prefers small controls):
/// for some
/// rigid-body goals Newton's method (here from the straight-line guess,
/// without restarts) converges to controls with coefficients in the
/// hundreds (the largest `sum_j |c_(k,j)|` is 879; its median over random
/// pairs is about 11). Then
/// `theta' = x1^2 b2 - x2^2 b1` integrates terms of size `~1e6` that cancel
/// to `O(1)`, and the endpoint is no longer determined to rounding: the
/// steerer's own endpoint is `7.5e-12` from the goal, an independent exact
/// simulation of the same controls `1.1e-9`, the direct one `8.5e-10`
/// (and the last bits move with the order of the polynomial terms, see
/// [`CASES`]). Over the bench's 1000 pairs the worst independent exact
/// error is this one, `1.07e-9`, and the worst direct one `1.45e-9`. A fix would prefer small controls (e.g. keep solving
/// from other starts and return the smallest-norm solution, or damp the
/// steps towards small coefficients).
#[test]
fn rigid_body_controls_are_well_conditioned() {
    let name = "rigid-body";
    let x0 = [-0.5443959451453511, 0.425252151238819, -0.9574466801528909];
    let x1 = [
        -0.15636676432404317,
        0.30287288815319124,
        -0.12595083926352757,
    ];
    let r = steerer(name)
        .steer(&x0, &x1, &SteerOptions::default())
        .unwrap();
    let sys = system(name);
    let exact = final_state(sys, &x0, &r.controls, Method::Exact);
    let size = coefficient_bound(&r.controls);
    let e = dist(sys, &exact, &x1);
    assert!(
        e < 1e-10 && size < 100.0,
        "independent exact endpoint {e:.2e} from the goal (steerer: {:.2e}); \
         coefficient bound {size:.1}: {:?}",
        r.error,
        r.controls
    );
}

// ---------------------------------------------------------------------------
// Bad input
// ---------------------------------------------------------------------------

#[test]
fn car_outside_the_domain_is_a_domain_error() {
    for name in ["car:1", "car:2.7"] {
        let steer = steerer(name);
        let inside = [0.0, 0.0, 0.3, -0.2];
        let outside = [
            [1.0, 1.0, FRAC_PI_2, 0.0],
            [1.0, 1.0, -FRAC_PI_2, 0.0],
            [1.0, 1.0, 2.0, 0.0],
            [1.0, 1.0, -3.5, 0.0],
            [1.0, 1.0, 0.0, FRAC_PI_2],
            [1.0, 1.0, 0.0, -1.6],
        ];
        for bad in outside {
            match steer.steer(&inside, &bad, &SteerOptions::default()) {
                Err(SystemError::Domain { what, state, .. }) => {
                    assert_eq!(what, "goal");
                    assert_eq!(state, bad.to_vec());
                }
                other => panic!("{name}: goal {bad:?}: expected a domain error, got {other:?}"),
            }
            match steer.steer(&bad, &inside, &SteerOptions::default()) {
                Err(SystemError::Domain { what, .. }) => assert_eq!(what, "start"),
                other => panic!("{name}: start {bad:?}: expected a domain error, got {other:?}"),
            }
        }
        // Just inside the boundary is accepted.
        let near = [1.0, 1.0, FRAC_PI_2 - 1e-3, 0.0];
        assert!(
            steer
                .steer(&inside, &near, &SteerOptions::default())
                .is_ok()
        );
    }
}

#[test]
fn wrong_lengths_are_dimension_errors() {
    for name in SYSTEMS {
        let sys = system(name);
        let n = sys.state_names().len();
        let steer = steerer(name);
        let ok = vec![0.1; n];
        for len in [0, n - 1, n + 1] {
            let bad = vec![0.1; len];
            match steer.steer(&bad, &ok, &SteerOptions::default()) {
                Err(SystemError::Dimension {
                    expected, found, ..
                }) => {
                    assert_eq!((expected, found), (n, len), "{name}");
                }
                other => panic!("{name}: start of length {len}: {other:?}"),
            }
            match steer.steer(&ok, &bad, &SteerOptions::default()) {
                Err(SystemError::Dimension {
                    expected, found, ..
                }) => {
                    assert_eq!((expected, found), (n, len), "{name}");
                }
                other => panic!("{name}: goal of length {len}: {other:?}"),
            }
        }
    }
    // The bare steerer too (the car's: chained coordinates, length 4).
    let s = LieSystemSteerer::new(system("brockett").exact().lie_system().unwrap(), &[]).unwrap();
    assert!(matches!(
        s.steer(&[0.0; 2], &[0.0; 3], &SteerOptions::default()),
        Err(SystemError::Dimension {
            expected: 3,
            found: 2,
            ..
        })
    ));
    let c =
        LieSystemSteerer::new_chained(system("chained:5").exact().lie_system().unwrap()).unwrap();
    assert!(matches!(
        c.steer(&[0.0; 5], &[0.0; 6], &SteerOptions::default()),
        Err(SystemError::Dimension {
            expected: 5,
            found: 6,
            ..
        })
    ));
}

#[test]
fn non_finite_coordinates_are_domain_errors() {
    for name in SYSTEMS {
        let sys = system(name);
        let n = sys.state_names().len();
        let steer = steerer(name);
        let ok = vec![0.1; n];
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for k in 0..n {
                let mut bad = ok.clone();
                bad[k] = v;
                for (x0, x1, what) in [(&bad, &ok, "start"), (&ok, &bad, "goal")] {
                    match steer.steer(x0, x1, &SteerOptions::default()) {
                        Err(SystemError::Domain { what: w, .. }) => assert_eq!(w, what, "{name}"),
                        other => panic!("{name}: {what} {bad:?}: {other:?}"),
                    }
                }
            }
        }
    }
    let s = LieSystemSteerer::new(system("brockett").exact().lie_system().unwrap(), &[]).unwrap();
    assert!(matches!(
        s.steer(&[0.0, f64::NAN, 0.0], &[0.0; 3], &SteerOptions::default()),
        Err(SystemError::Domain { .. })
    ));
}

#[test]
fn non_positive_or_non_finite_bounds_are_errors() {
    for name in SYSTEMS {
        let sys = system(name);
        let n = sys.state_names().len();
        let steer = steerer(name);
        let (x0, x1) = (vec![0.1; n], vec![-0.2; n]);
        for b in [0.0, -0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let opts = SteerOptions {
                bound: Some(b),
                ..SteerOptions::default()
            };
            match steer.steer(&x0, &x1, &opts) {
                Err(SystemError::Parameter(ParameterError::InputBound(v))) => {
                    assert!(
                        v == b || (v.is_nan() && b.is_nan()),
                        "{name}, bound {b}: {v}"
                    );
                }
                other => panic!("{name}: bound {b}: expected an error, got {other:?}"),
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// The unicycle steers in closed form (turn, drive, turn): the exact
    /// Wei–Norman solution of its controls reaches the goal to rounding,
    /// direct integration agrees, and a bound is met.
    #[test]
    fn the_unicycle_steers_in_closed_form(
        x0 in proptest::collection::vec(-2.0f64..2.0, 3),
        x1 in proptest::collection::vec(-2.0f64..2.0, 3),
        bound in proptest::option::of(0.1f64..3.0),
    ) {
        let steerer = Steerer::new(&Unicycle).unwrap();
        prop_assert!(steerer.polynomial().is_none());
        let opts = SteerOptions { bound, ..SteerOptions::default() };
        let r = steerer.steer(&x0, &x1, &opts).unwrap();
        prop_assert!(r.error < 1e-13, "error {}", r.error);
        if let Some(b) = bound {
            for seg in r.controls.segments() {
                for u in seg.inputs() {
                    if let Input::Poly(p) = u {
                        let c = p.coeffs();
                        prop_assert!(c[0].abs() <= b * (1.0 + 1e-12), "{c:?} over {b}");
                    }
                }
            }
        }
        let o = SimOptions::new(Method::Direct).tolerances(1e-12, 1e-13).unwrap();
        let d = simulate(&Unicycle, &x0, &r.controls, &o).unwrap();
        let f = d.final_state();
        for i in 0..3 {
            let e = if i == 2 { wrap_angle(f[i] - x1[i]) } else { f[i] - x1[i] };
            prop_assert!(e.abs() < 1e-9, "direct: {f:?} vs {x1:?}");
        }
    }
}

#[test]
fn unicycle_steering_rejects_bad_input() {
    let steerer = Steerer::new(&Unicycle).unwrap();
    let opts = SteerOptions::default();
    for (x0, x1) in [
        (vec![0.0, f64::NAN, 0.0], vec![1.0, 1.0, 1.0]),
        (vec![0.0, 0.0], vec![1.0, 1.0, 1.0]),
    ] {
        assert!(steerer.steer(&x0, &x1, &opts).is_err(), "{x0:?}");
    }
    for b in [0.0, -1.0, f64::INFINITY] {
        let o = SteerOptions {
            bound: Some(b),
            ..SteerOptions::default()
        };
        match steerer.steer(&[0.0; 3], &[1.0, 1.0, 1.0], &o) {
            // The same error as the other systems' steering.
            Err(SystemError::Parameter(ParameterError::InputBound(v))) => assert_eq!(v, b),
            other => panic!("bound {b}: {other:?}"),
        }
    }
    // Start = goal: a rest segment, error zero.
    let r = steerer.steer(&[0.5; 3], &[0.5; 3], &opts).unwrap();
    assert_eq!(r.error, 0.0);
}
