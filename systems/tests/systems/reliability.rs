//! No wrong answer with exit status 0: results that cannot be trusted are
//! errors, every reported error is recomputed from what is returned, and
//! overflow is an error naming its time and segment.
//!
//! - the Riccati equation's exact step has no cancellation: `x' = 1 + 10 x`
//!   over 3 s and 4 s agrees with its closed form `x(t) = (x0 + 1/10)
//!   e^(10 t) - 1/10` to rounding;
//! - steering: a goal too far for `f64` (Brockett to `z = 1e300`), a bound
//!   so small that the time-scaled coefficients underflow, a car goal at
//!   the edge of the domain are errors; a huge angle is reduced modulo
//!   `2 pi` first; whenever steering succeeds, the returned controls
//!   re-simulated reach the goal within the reported error;
//! - simulation: controls that overflow the state, durations whose sum
//!   overflows, are errors naming the segment; the output size is checked
//!   against its limit before the work (just under runs, just over is an
//!   error).

use lie_reduction::UPoly;
use lie_systems::ControlSystem;
use lie_systems::{
    Brockett, ControlSegment, Controls, Input, KinematicCar, Method, Riccati, RigidBody,
    SimOptions, SteerOptions, SystemError, Unicycle, simulate, state_distance, steer, wrap_angle,
};

/// Re-simulates steering controls exactly and returns the endpoint.
fn resimulate(system: &dyn ControlSystem, x0: &[f64], controls: &Controls) -> Vec<f64> {
    let opts = SimOptions::new(Method::Exact).samples(1).unwrap();
    simulate(system, x0, controls, &opts)
        .unwrap()
        .final_state()
        .to_vec()
}

#[test]
fn riccati_exact_step_has_no_cancellation() {
    let r = Riccati::new();
    for t in [3.0, 4.0] {
        let u = Controls::constant(&[(t, vec![1.0, 10.0, 0.0])]).unwrap();
        for x0 in [0.0, 0.3, -0.25] {
            let opts = SimOptions::new(Method::Exact).samples(4).unwrap();
            let traj = simulate(&r, &[x0], &u, &opts).unwrap();
            for (s, x) in traj.t.iter().zip(&traj.states) {
                let exact = (x0 + 0.1) * (10.0 * s).exp() - 0.1;
                let rel = (x[0] - exact).abs() / (1.0 + exact.abs());
                assert!(rel < 1e-12, "t = {s}: {} vs {exact} (rel {rel:e})", x[0]);
            }
        }
    }
    // The direct method agrees at 3 s (relative 1e-9: its tolerance).
    let u = Controls::constant(&[(3.0, vec![1.0, 10.0, 0.0])]).unwrap();
    let d = simulate(
        &r,
        &[0.0],
        &u,
        &SimOptions::new(Method::Direct).samples(1).unwrap(),
    )
    .unwrap();
    let e = simulate(
        &r,
        &[0.0],
        &u,
        &SimOptions::new(Method::Exact).samples(1).unwrap(),
    )
    .unwrap();
    let (a, b) = (d.final_state()[0], e.final_state()[0]);
    assert!((a - b).abs() / b.abs() < 1e-9, "{a} vs {b}");
}

#[test]
fn steering_to_a_goal_beyond_floating_point_is_an_error() {
    let b = Brockett::new();
    for z in [1e105, 1e200, 1e300] {
        match steer(
            &b,
            &[0.0, 0.0, 0.0],
            &[0.0, 0.0, z],
            &SteerOptions::default(),
        ) {
            Err(e) => assert!(
                matches!(
                    e,
                    SystemError::SteeringFailed { .. } | SystemError::SteeringInexact { .. }
                ),
                "{e}"
            ),
            Ok(r) => {
                assert!(r.error.is_finite());
                let end = resimulate(&b, &[0.0, 0.0, 0.0], &r.controls);
                assert!(state_distance(&[], &end, &[0.0, 0.0, z]) <= 1e-9 * z);
            }
        }
    }
}

#[test]
fn a_bound_that_underflows_the_controls_is_an_error() {
    let b = Brockett::new();
    let (x0, x1) = ([0.0, 0.0, 0.0], [0.5, -0.3, 0.8]);
    for bound in [1e-300, 1e-200] {
        let opts = SteerOptions {
            bound: Some(bound),
            ..SteerOptions::default()
        };
        let e = steer(&b, &x0, &x1, &opts).unwrap_err();
        assert!(
            matches!(e, SystemError::SteeringInexact { .. }),
            "bound {bound}: {e}"
        );
        assert!(e.to_string().contains("--bound"), "{e}");
    }
    // A moderate bound: the error is that of the controls as returned.
    let opts = SteerOptions {
        bound: Some(0.05),
        ..SteerOptions::default()
    };
    let r = steer(&b, &x0, &x1, &opts).unwrap();
    let end = resimulate(&b, &x0, &r.controls);
    let err = state_distance(&[], &end, &x1);
    assert!(err < 1e-9 && r.error < 1e-9, "{err} {}", r.error);
}

#[test]
fn the_error_of_time_scaled_controls_is_recomputed_from_them() {
    // Scaled controls rebuilt at unit duration give the same endpoint as
    // the returned ones: the reported error is theirs.
    let b = Brockett::new();
    let (x0, x1) = ([0.1, 0.2, -0.3], [1.0, -1.0, 2.0]);
    let opts = SteerOptions {
        bound: Some(1e-6),
        ..SteerOptions::default()
    };
    match steer(&b, &x0, &x1, &opts) {
        Ok(r) => {
            let end = resimulate(&b, &x0, &r.controls);
            assert!(state_distance(&[], &end, &x1) <= r.error.max(1e-9));
        }
        Err(e) => assert!(matches!(e, SystemError::SteeringInexact { .. }), "{e}"),
    }
}

#[test]
fn car_goals_at_the_edge_of_the_domain_are_errors_not_misses() {
    let car = KinematicCar::new(1.0).unwrap();
    let x0 = [0.0, 0.0, 0.0, 0.0];
    for theta in [
        std::f64::consts::FRAC_PI_2 - 3e-16,
        std::f64::consts::FRAC_PI_2 - 1e-12,
    ] {
        let x1 = [1.0, 1.0, theta, 0.0];
        match steer(&car, &x0, &x1, &SteerOptions::default()) {
            Err(e) => assert!(
                matches!(
                    e,
                    SystemError::SteeringInexact { .. } | SystemError::SteeringFailed { .. }
                ),
                "{e}"
            ),
            Ok(r) => {
                // Whatever is returned is inside the domain and accurate.
                assert!(car.domain().check(&r.final_state).is_ok());
                assert!(state_distance(&[], &r.final_state, &x1) < 1e-6);
            }
        }
    }
}

#[test]
fn huge_angles_are_reduced_before_steering() {
    let rb = RigidBody::new();
    let x0 = [0.0, 0.0, 0.0];
    let x1 = [0.0, 0.0, 1e10];
    let r = steer(&rb, &x0, &x1, &SteerOptions::default()).unwrap();
    let end = resimulate(&rb, &x0, &r.controls);
    let goal = [0.0, 0.0, wrap_angle(1e10)];
    let err = state_distance(&[2], &end, &goal);
    assert!(err < 1e-9, "true error {err}, reported {}", r.error);
    assert!(r.error < 1e-9);
}

#[test]
fn overflowing_states_are_errors_naming_the_segment() {
    let b = Brockett::new();
    let u = Controls::constant(&[(1.0, vec![1.0, 0.0]), (1.0, vec![1e200, 1e200])]).unwrap();
    for method in [Method::Exact, Method::Direct] {
        let e = simulate(&b, &[0.0, 0.0, 0.0], &u, &SimOptions::new(method)).unwrap_err();
        match e {
            SystemError::NonFinite { segment, t, .. } => {
                assert_eq!(segment, 2, "{method:?}");
                assert!(t > 1.0 && t <= 2.0);
            }
            SystemError::LeftDomain { .. } | SystemError::Integration(_) => {
                assert_eq!(method, Method::Direct);
            }
            other => panic!("{method:?}: {other}"),
        }
    }
    // The unicycle far away: x y products overflow in its closed form.
    let u = Controls::constant(&[(1.0, vec![1e155, 1.0])]).unwrap();
    let r = simulate(
        &Unicycle,
        &[1e155, 1e155, 0.0],
        &u,
        &SimOptions::new(Method::Exact),
    );
    if let Ok(t) = r {
        assert!(t.states.iter().flatten().all(|v| v.is_finite()));
    }
}

#[test]
fn durations_whose_sum_overflows_are_errors() {
    let e = Controls::constant(&[(1e308, vec![1.0, 0.0]), (1e308, vec![1.0, 0.0])]).unwrap_err();
    assert_eq!(e.segment, 2, "{e}");
    // One huge segment: the states overflow.
    let u = Controls::constant(&[(1e308, vec![1e10, 1e10])]).unwrap();
    let e = simulate(
        &Brockett::new(),
        &[0.0, 0.0, 0.0],
        &u,
        &SimOptions::new(Method::Exact),
    )
    .unwrap_err();
    assert!(
        matches!(e, SystemError::NonFinite { segment: 1, .. }),
        "{e}"
    );
}

#[test]
fn the_output_size_is_checked_before_the_work() {
    let b = Brockett::new();
    let u = Controls::constant(&[(1.0, vec![1.0, 0.5])]).unwrap();
    // Just under the limit on a lowered limit: runs; just over: an error
    // naming the limit.
    let under = SimOptions::new(Method::Exact)
        .samples(999)
        .unwrap()
        .max_sample_values(4000);
    assert_eq!(simulate(&b, &[0.0; 3], &u, &under).unwrap().t.len(), 1000);
    let over = SimOptions::new(Method::Exact)
        .samples(1000)
        .unwrap()
        .max_sample_values(4000);
    let e = simulate(&b, &[0.0; 3], &u, &over).unwrap_err();
    assert!(
        matches!(
            e,
            SystemError::Limit {
                requested: 4004,
                limit: 4000,
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("--samples"), "{e}");
    // The default limit: a billion samples and usize::MAX are errors at
    // once, never an allocation.
    let big = SimOptions::new(Method::Exact)
        .samples(1_000_000_000)
        .unwrap();
    assert!(matches!(
        simulate(&b, &[0.0; 3], &u, &big),
        Err(SystemError::Limit { .. })
    ));
    assert!(SimOptions::new(Method::Exact).samples(usize::MAX).is_err());
}

#[test]
fn time_scaled_coefficients_round_trip() {
    // A segment of duration T with coefficients q_j = c_j / T^(j+1) has the
    // endpoint of c on [0, 1].
    let b = Brockett::new();
    let c = [vec![0.3, -0.2, 0.1], vec![0.5, 0.25, -0.4]];
    let t: f64 = 7.5;
    let scaled: Vec<Input> = c
        .iter()
        .map(|q| {
            Input::Poly(UPoly::new(
                q.iter()
                    .enumerate()
                    .map(|(j, a)| a / t.powi(j as i32 + 1))
                    .collect(),
            ))
        })
        .collect();
    let a = Controls::new(vec![ControlSegment::new(t, scaled)], None).unwrap();
    let unit = Controls::polynomial(vec![(1.0, c.to_vec())]).unwrap();
    let x0 = [0.1, 0.2, 0.3];
    let (ea, eu) = (resimulate(&b, &x0, &a), resimulate(&b, &x0, &unit));
    assert!(state_distance(&[], &ea, &eu) < 1e-12);
}
