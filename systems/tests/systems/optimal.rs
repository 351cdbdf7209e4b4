//! Minimum-energy steering ([`steer_optimal`]).
//!
//! - The Brockett integrator: the shooting (closed form switched off) and
//!   the closed form both give Dido's cost, computed here independently
//!   (the arc through the chord enclosing the required area, its angle by
//!   Newton's method on the area equation), on random pairs.
//! - First-order conditions along every returned extremal (rigid body,
//!   `chained:4`, the car in chained inputs, Brockett): `|u|`
//!   is constant (the Hamiltonian `|u|^2 / 2` is conserved), and the
//!   controls are the input components of the momentum integrated by the
//!   Lie–Poisson equation `mu_a' = sum_i mu_i c^b_(i a) mu_b` from the
//!   returned `momentum0` (RK4 here, from the structure constants); the
//!   central components of `momentum0` stay constant.
//! - The endpoint re-simulated by [`Method::Exact`] is the goal to
//!   `1e-10`; the cost is `int |u|^2` and never above the exact steering's
//!   on the same pair at the same horizon.
//! - Lifts on the circle: the rigid body's goal given as `theta` or
//!   `theta + 2 pi` gives the same optimum; allowing lifts never costs more
//!   than the nearest lift alone.
//! - The reduction by the centre: [`reduced_rigid_body`] on the lift the
//!   direct solution chose gives the same cost, controls and central
//!   momentum.
//! - The cost against an in-house direct transcription (piecewise-constant
//!   controls, Newton on its KKT system, Richardson's extrapolation in the
//!   segment count): never above any `J_N`, at most `1 + 1e-6` times the
//!   extrapolated limit (rigid body, car).
//! - Chained form (chained:4, the car, chained:5) converges on random pairs.
//! - Local optimality: `verified` on random pairs; the abnormal extremal
//!   of the Engel-type `chained:4` (`b1 = 0`) is reported as abnormal.
//! - Bad input: `T <= 0` or not finite, non-finite or wrong-length
//!   points, a car goal outside its domain, a system that is not nilpotent
//!   give typed errors.

use std::sync::LazyLock;

use nalgebra::{DMatrix, DVector};

use lie_systems::{
    Brockett, Chained, ControlSystem, Exact, KinematicCar, LocalOptimality, Method, OptimalOptions,
    OptimalResult, OptimalSteerer, ParameterError, RigidBody, SeededRng, SimOptions, SteerOptions,
    SystemError, Unicycle, control_energy, reduced_rigid_body, simulate, state_distance, steer,
    steer_optimal,
};

const EXACT_TOL: f64 = 1e-10;

// The systems are shared by the tests, so that each derives its exact
// propagator (and the steering's tables) once for the whole suite.
static RB: LazyLock<RigidBody> = LazyLock::new(RigidBody::new);
static C4: LazyLock<Chained> = LazyLock::new(|| Chained::new(4).unwrap());
static CAR: LazyLock<KinematicCar> = LazyLock::new(|| KinematicCar::new(1.0).unwrap());

fn points(rng: &mut SeededRng, n: usize, r: f64) -> (Vec<f64>, Vec<f64>) {
    let a = (0..n).map(|_| rng.uniform(-r, r)).collect();
    let b = (0..n).map(|_| rng.uniform(-r, r)).collect();
    (a, b)
}

/// Dido's cost, independently: `|dz| = c^2 g(theta)`,
/// `g = (2 theta - sin 2 theta) / (4 sin^2 theta)`, by Newton's method.
fn dido_cost(x0: &[f64], x1: &[f64], t: f64) -> f64 {
    let (dx, dy) = (x1[0] - x0[0], x1[1] - x0[1]);
    let dz = (x1[2] - x0[2] - x0[0] * x1[1] + x0[1] * x1[0]).abs();
    let c2 = dx * dx + dy * dy;
    let g = |th: f64| (2.0 * th - (2.0 * th).sin()) / (4.0 * th.sin().powi(2));
    let target = dz / c2;
    let mut th = 1.0f64;
    for _ in 0..200 {
        let h = 1e-7;
        let d = (g(th + h) - g(th - h)) / (2.0 * h);
        let next = (th - (g(th) - target) / d).clamp(1e-9, std::f64::consts::PI - 1e-9);
        if (next - th).abs() < 1e-15 {
            break;
        }
        th = next;
    }
    c2 * th * th / th.sin().powi(2) / t
}

/// The exact re-simulation of the controls ends at the goal.
fn check_endpoint(system: &dyn ControlSystem, x0: &[f64], x1: &[f64], r: &OptimalResult) {
    assert!(r.error < EXACT_TOL, "{} error {}", system.name(), r.error);
    let sim = simulate(system, x0, &r.controls, &SimOptions::new(Method::Exact)).unwrap();
    let d = state_distance(
        system.domain().periodic_coordinates(),
        sim.final_state(),
        x1,
    );
    assert!(
        d < EXACT_TOL,
        "{}: re-simulated distance {d}",
        system.name()
    );
}

/// The energy of the exact steering's controls at the horizon `t`.
fn baseline(system: &dyn ControlSystem, x0: &[f64], x1: &[f64], t: f64) -> f64 {
    let e = steer(system, x0, x1, &SteerOptions::default()).unwrap();
    control_energy(&e.controls) * e.controls.total_time() / t
}

/// |u| constant, and u equal to the Lie–Poisson momentum from momentum0.
fn check_first_order(system: &dyn ControlSystem, r: &OptimalResult) {
    let ls = match system.exact() {
        Exact::LieSystem(ls) => ls,
        Exact::Feedback(fb) => fb.lie_system(),
        _ => unreachable!("nilpotent systems only"),
    };
    let alg = ls.algebra();
    let (d, k) = (alg.dim(), ls.n_inputs());
    let c: Vec<Vec<Vec<f64>>> = (0..d)
        .map(|i| {
            (0..d)
                .map(|a| {
                    (0..d)
                        .map(|b| alg.structure_constant(i, a, b).to_f64())
                        .collect()
                })
                .collect()
        })
        .collect();
    let f = |mu: &[f64]| -> Vec<f64> {
        (0..d)
            .map(|a| {
                (0..k)
                    .map(|i| mu[i] * (0..d).map(|b| c[i][a][b] * mu[b]).sum::<f64>())
                    .sum()
            })
            .collect()
    };
    let t = r.controls.total_time();
    let steps = 4000;
    let h = t / steps as f64;
    let mut mu = r.momentum0.clone();
    let scale = 1.0 + mu.iter().fold(0.0f64, |m, a| m.max(a.abs()));
    let u0 = r.controls.eval(0.0);
    let e0: f64 = u0.iter().map(|a| a * a).sum();
    for (i, u) in u0.iter().enumerate() {
        assert!(
            (u - mu[i]).abs() < 1e-9 * scale,
            "u(0) = {u0:?}, mu0 = {mu:?}"
        );
    }
    for s in 0..steps {
        let k1 = f(&mu);
        let m2: Vec<f64> = mu.iter().zip(&k1).map(|(a, b)| a + h / 2.0 * b).collect();
        let k2 = f(&m2);
        let m3: Vec<f64> = mu.iter().zip(&k2).map(|(a, b)| a + h / 2.0 * b).collect();
        let k3 = f(&m3);
        let m4: Vec<f64> = mu.iter().zip(&k3).map(|(a, b)| a + h * b).collect();
        let k4 = f(&m4);
        for a in 0..d {
            mu[a] += h / 6.0 * (k1[a] + 2.0 * k2[a] + 2.0 * k3[a] + k4[a]);
        }
        if (s + 1) % 400 == 0 {
            let tt = (s + 1) as f64 * h;
            let u = r.controls.eval(tt);
            let e: f64 = u.iter().map(|a| a * a).sum();
            assert!(
                (e - e0).abs() < 1e-9 * (1.0 + e0),
                "|u|^2 {e} vs {e0} at {tt}"
            );
            for i in 0..k {
                assert!(
                    (u[i] - mu[i]).abs() < 1e-7 * scale,
                    "{}: u{i}({tt}) = {} vs mu = {}",
                    system.name(),
                    u[i],
                    mu[i]
                );
            }
        }
    }
    // The centre's momentum is constant.
    for z in 0..d {
        if (0..d).all(|a| (0..d).all(|b| c[z][a][b] == 0.0)) {
            assert!((mu[z] - r.momentum0[z]).abs() < 1e-12 * scale);
        }
    }
    assert!((r.cost - t * e0).abs() < 1e-9 * (1.0 + r.cost));
}

#[test]
fn brockett_is_dido_in_closed_form_and_by_shooting() {
    let b = Brockett::new();
    let mut rng = SeededRng::new(7);
    let shooting = OptimalOptions {
        closed_form: false,
        ..OptimalOptions::default()
    };
    for _ in 0..6 {
        let (x0, x1) = points(&mut rng, 3, 1.0);
        let t = rng.uniform(0.5, 2.0);
        let expect = dido_cost(&x0, &x1, t);
        let opts = OptimalOptions {
            horizon: t,
            ..OptimalOptions::default()
        };
        let closed = steer_optimal(&b, &x0, &x1, &opts).unwrap();
        check_endpoint(&b, &x0, &x1, &closed);
        assert!(
            (closed.cost - expect).abs() < 1e-9 * expect,
            "{} vs {expect}",
            closed.cost
        );
        assert_eq!(closed.local_optimality, LocalOptimality::Verified);
        check_first_order(&b, &closed);
        let shot = steer_optimal(
            &b,
            &x0,
            &x1,
            &OptimalOptions {
                horizon: t,
                ..shooting.clone()
            },
        )
        .unwrap();
        check_endpoint(&b, &x0, &x1, &shot);
        assert!(
            (shot.cost - expect).abs() < 1e-8 * expect,
            "{} vs {expect}",
            shot.cost
        );
        check_first_order(&b, &shot);
        assert!(shot.cost <= baseline(&b, &x0, &x1, t) * (1.0 + 1e-9));
    }
}

#[test]
fn nilpotent_systems_satisfy_the_first_order_conditions() {
    // One pair per system (the solves are the slow part of this suite in
    // a debug build), each solved.
    let systems: [(&dyn ControlSystem, f64); 3] = [(&*RB, 0.8), (&*C4, 0.5), (&*CAR, 0.5)];
    let mut rng = SeededRng::new(11);
    for (sys, r) in systems {
        let n = sys.state_names().len();
        for _ in 0..1 {
            let (x0, x1) = points(&mut rng, n, r);
            let res = steer_optimal(sys, &x0, &x1, &OptimalOptions::default())
                .unwrap_or_else(|e| panic!("{}: {e}", sys.name()));
            check_endpoint(sys, &x0, &x1, &res);
            check_first_order(sys, &res);
            let base = baseline(sys, &x0, &x1, 1.0);
            assert!(
                res.cost <= base * (1.0 + 1e-9),
                "{}: {} > {base}",
                sys.name(),
                res.cost
            );
            assert_eq!(
                res.baseline_cost.map(|c| (c - base).abs() < 1e-9 * base),
                Some(true)
            );
            // A generic pair is not abnormal, and the scan ran.
            assert!(
                matches!(
                    res.local_optimality,
                    LocalOptimality::Verified | LocalOptimality::ConjugatePoint { .. }
                ),
                "{}: {:?}",
                sys.name(),
                res.local_optimality
            );
        }
    }
}

/// A `chained:5` pair (the eighth of 100 fresh pairs in `[-1, 1]^5`, seed
/// 12 345) from which no start of the first round converges, nor any of
/// them again with the second round's smaller stages: the second round's
/// further starts on larger scales solve it (with four starts in both
/// rounds it was `OptimalFailed`).
#[test]
fn the_second_round_s_further_starts_solve_a_hard_chained_5_pair() {
    let c5 = Chained::new(5).unwrap();
    let x0 = [
        -0.011024380306627002,
        0.9642241556808095,
        0.31651296224818615,
        -0.8471624842280878,
        -0.11910376135037803,
    ];
    let x1 = [
        0.273456894136906,
        0.09744423455406359,
        0.9890189778208938,
        -0.7980511571220663,
        -0.7860937603401139,
    ];
    let opts = OptimalOptions {
        check_local: false,
        ..OptimalOptions::default()
    };
    let res = steer_optimal(&c5, &x0, &x1, &opts).unwrap_or_else(|e| panic!("{e}"));
    assert!(res.error < EXACT_TOL, "{}", res.error);
    assert!(res.cost <= res.baseline_cost.unwrap() * (1.0 + 1e-9));
}

/// Chained form (chained:4, the car, chained:5) converges on random pairs: the
/// Heisenberg start carried up the tower of quotients, then the
/// continuation.
#[test]
fn chained_form_converges_on_random_pairs() {
    let mut rng = SeededRng::new(29);
    let c5 = Chained::new(5).unwrap();
    for (sys, r, count) in [
        (&*C4 as &dyn ControlSystem, 1.0, 4),
        (&*CAR, 0.5, 2),
        (&c5, 1.0, 2),
    ] {
        let s = OptimalSteerer::new(sys).unwrap();
        let opts = OptimalOptions {
            check_local: false,
            ..OptimalOptions::default()
        };
        for _ in 0..count {
            let (x0, x1) = points(&mut rng, sys.state_names().len(), r);
            let res = s
                .steer(&x0, &x1, &opts)
                .unwrap_or_else(|e| panic!("{}: {e}", sys.name()));
            assert!(res.error < EXACT_TOL, "{}: {}", sys.name(), res.error);
            assert!(res.cost <= res.baseline_cost.unwrap() * (1.0 + 1e-9));
        }
    }
}

/// The atlas of extremals (on by default) starts `chained:4` and the car
/// near the solution: on random pairs it reaches the minimum the search
/// without it reaches, verified, in fewer integrations over the pairs,
/// and its starts are the first that converge (the work of a solve from
/// the atlas is a few continuation stages). `minima` lists the returned
/// extremal's cost first.
#[test]
fn the_atlas_starts_the_chained_form_near_the_minimum() {
    let mut rng = SeededRng::new(31);
    for (sys, r) in [(&*C4 as &dyn ControlSystem, 1.0), (&*CAR, 0.5)] {
        let s = OptimalSteerer::new(sys).unwrap();
        let with = OptimalOptions::default();
        let without = OptimalOptions {
            atlas: false,
            ..OptimalOptions::default()
        };
        let (mut work_with, mut work_without) = (0, 0);
        for _ in 0..4 {
            let (x0, x1) = points(&mut rng, sys.state_names().len(), r);
            let a = s.steer(&x0, &x1, &with).unwrap();
            let b = s.steer(&x0, &x1, &without).unwrap();
            assert!(
                (a.cost - b.cost).abs() <= 1e-9 * b.cost,
                "{}: {} vs {}",
                sys.name(),
                a.cost,
                b.cost
            );
            assert_eq!(a.local_optimality, LocalOptimality::Verified);
            assert!(a.error < EXACT_TOL);
            let first = a.minima.first().expect("the returned extremal is listed").0;
            assert!(
                (first - a.cost).abs() <= 1e-9 * a.cost,
                "{first} vs {}",
                a.cost
            );
            work_with += a.work;
            work_without += b.work;
        }
        assert!(
            2 * work_with < work_without,
            "{}: {work_with} vs {work_without}",
            sys.name()
        );
    }
}

#[test]
fn the_rigid_body_picks_the_cheapest_lift() {
    let rb = &*RB;
    let solver = OptimalSteerer::new(rb).unwrap();
    let mut rng = SeededRng::new(3);
    let two_pi = 2.0 * std::f64::consts::PI;
    // One pair: each solve is seconds in a debug build.
    for _ in 0..1 {
        let (x0, mut x1) = points(&mut rng, 3, 1.0);
        x1[2] = x0[2] + rng.uniform(2.5, 3.1);
        let a = solver.steer(&x0, &x1, &OptimalOptions::default()).unwrap();
        let mut y1 = x1.clone();
        y1[2] -= two_pi;
        let b = solver.steer(&x0, &y1, &OptimalOptions::default()).unwrap();
        assert!((a.cost - b.cost).abs() < 1e-9 * a.cost);
        check_endpoint(rb, &x0, &x1, &a);
        let nearest = OptimalOptions {
            lifts: 0,
            ..OptimalOptions::default()
        };
        let c = solver.steer(&x0, &x1, &nearest).unwrap();
        assert!(a.cost <= c.cost * (1.0 + 1e-12));
        // The lift is a lift of the goal.
        let k = (a.lift[2] - x1[2]) / two_pi;
        assert!((k - k.round()).abs() < 1e-9);
    }
}

#[test]
fn the_reduced_rigid_body_gives_the_direct_solution() {
    let rb = &*RB;
    let mut rng = SeededRng::new(5);
    // One pair: each solve is seconds in a debug build.
    for _ in 0..1 {
        let (x0, x1) = points(&mut rng, 3, 1.0);
        // Every start on every lift, as the reduced shooting tries every
        // start: on this pair the default search stops at its first local
        // minimum (10.29, verified), the exhaustive one finds the cheaper
        // 8.66 that the reduction finds too.
        let exhaustive = OptimalOptions {
            exhaustive: true,
            ..OptimalOptions::default()
        };
        let direct = steer_optimal(rb, &x0, &x1, &exhaustive).unwrap();
        let first = steer_optimal(rb, &x0, &x1, &OptimalOptions::default()).unwrap();
        assert!(
            direct.cost <= first.cost * (1.0 + 1e-12),
            "{} vs {}",
            direct.cost,
            first.cost
        );
        assert!(direct.cost < 8.7, "{}", direct.cost);
        let red = reduced_rigid_body(rb, &x0, &direct.lift, &OptimalOptions::default()).unwrap();
        assert!(red.error < EXACT_TOL, "{}", red.error);
        assert!(
            (red.cost - direct.cost).abs() < 1e-8 * direct.cost,
            "{} vs {}",
            red.cost,
            direct.cost
        );
        assert!(
            (red.central_momentum - direct.momentum0[3]).abs()
                < 1e-7 * (1.0 + red.central_momentum.abs())
        );
        for j in 0..=10 {
            let t = j as f64 / 10.0;
            let (a, b) = (red.controls.eval(t), direct.controls.eval(t));
            for i in 0..2 {
                assert!(
                    (a[i] - b[i]).abs() < 1e-7 * (1.0 + a[i].abs()),
                    "{a:?} vs {b:?}"
                );
            }
        }
        assert!((x0[2] + red.quadrature - direct.lift[2]).abs() < 1e-10);
        assert_eq!(direct.local_optimality, LocalOptimality::Verified);
    }
}

#[test]
fn an_abnormal_extremal_is_reported() {
    let r = steer_optimal(
        &*C4,
        &[0.0; 4],
        &[0.0, 1.0, 0.0, 0.0],
        &OptimalOptions::default(),
    )
    .unwrap();
    assert!(r.error < EXACT_TOL);
    assert!((r.cost - 1.0).abs() < 1e-9, "{}", r.cost);
    assert!(
        matches!(
            r.local_optimality,
            LocalOptimality::Abnormal { rank: 3, dim: 4 }
        ),
        "{:?}",
        r.local_optimality
    );
}

#[test]
fn bad_input_is_a_typed_error() {
    let rb = &*RB;
    let s = OptimalSteerer::new(rb).unwrap();
    for t in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let opts = OptimalOptions {
            horizon: t,
            ..OptimalOptions::default()
        };
        let e = s.steer(&[0.0; 3], &[1.0; 3], &opts).unwrap_err();
        assert!(
            matches!(e, SystemError::Parameter(ParameterError::Horizon(_))),
            "{e}"
        );
        assert!(matches!(
            reduced_rigid_body(rb, &[0.0; 3], &[1.0; 3], &opts),
            Err(SystemError::Parameter(ParameterError::Horizon(_)))
        ));
    }
    // The lifts: at the limit the rigid body steers (the far lifts are
    // out of reach), above it a typed error names the value and the limit.
    let (x0, x1) = ([0.1, -0.2, 0.3], [0.4, 0.2, -0.5]);
    let at_limit = OptimalOptions {
        lifts: OptimalOptions::MAX_LIFTS,
        check_local: false,
        ..OptimalOptions::default()
    };
    let r = s.steer(&x0, &x1, &at_limit).unwrap();
    assert!(r.error < EXACT_TOL, "{}", r.error);
    for lifts in [OptimalOptions::MAX_LIFTS + 1, usize::MAX] {
        let over = OptimalOptions {
            lifts,
            ..OptimalOptions::default()
        };
        let e = s.steer(&x0, &x1, &over).unwrap_err();
        assert_eq!(
            e,
            SystemError::Parameter(ParameterError::Lifts {
                value: lifts,
                limit: OptimalOptions::MAX_LIFTS
            })
        );
        assert!(e.to_string().contains(&lifts.to_string()), "{e}");
    }
    // The starts: at the limit the rigid body steers, above it a typed
    // error (before anything is allocated).
    let at_limit = OptimalOptions {
        starts: OptimalOptions::MAX_STARTS,
        check_local: false,
        ..OptimalOptions::default()
    };
    let r = s.steer(&x0, &x1, &at_limit).unwrap();
    assert!(r.error < EXACT_TOL, "{}", r.error);
    for starts in [OptimalOptions::MAX_STARTS + 1, usize::MAX] {
        let over = OptimalOptions {
            starts,
            ..OptimalOptions::default()
        };
        let e = s.steer(&x0, &x1, &over).unwrap_err();
        assert_eq!(
            e,
            SystemError::Parameter(ParameterError::Starts {
                value: starts,
                limit: OptimalOptions::MAX_STARTS
            })
        );
        assert!(e.to_string().contains(&starts.to_string()), "{e}");
    }
    let opts = OptimalOptions::default();
    assert!(matches!(
        s.steer(&[0.0; 2], &[1.0; 3], &opts),
        Err(SystemError::Dimension { .. })
    ));
    assert!(matches!(
        s.steer(&[0.0; 3], &[f64::NAN, 0.0, 0.0], &opts),
        Err(SystemError::Domain { .. })
    ));
    assert!(matches!(
        steer_optimal(&*CAR, &[0.0; 4], &[1.0, 0.0, 2.0, 0.0], &opts),
        Err(SystemError::Domain { .. })
    ));
    assert!(matches!(
        OptimalSteerer::new(&Unicycle),
        Err(SystemError::NoOptimal { .. })
    ));
}

/// The direct transcription of `min int |u|^2` with `segments`
/// piecewise-constant controls and the endpoint constraint `x(T) = goal`
/// (exact propagation of the Lie system), solved by Newton's method on its
/// KKT system `2 h u = A^T lambda`, `c(u) = 0` (`A = dc/du` by central
/// differences, the Hessian of `lambda . c` by differences of `A^T
/// lambda`), from the piecewise means of `init`. The optimum found, or
/// `None` if it did not converge.
mod transcription {
    use lie_systems::{ControlSegment, Controls, LieSystem};
    use nalgebra::{DMatrix, DVector};

    fn endpoint(ls: &LieSystem, z0: &[f64], u: &[f64], k: usize, h: f64) -> Vec<f64> {
        let segs = u
            .chunks(k)
            .map(|c| ControlSegment::constant(h, c))
            .collect();
        let controls = Controls::new(segs, None).unwrap();
        ls.solve(z0, &controls, &[controls.total_time()])
            .unwrap()
            .remove(0)
    }

    /// `dc/du` at `u` (central differences).
    fn jacobian(ls: &LieSystem, z0: &[f64], u: &[f64], k: usize, h: f64) -> DMatrix<f64> {
        let (n, m) = (z0.len(), u.len());
        let mut a = DMatrix::zeros(n, m);
        for q in 0..m {
            let e = 1e-6 * (1.0 + u[q].abs());
            let mut up = u.to_vec();
            up[q] += e;
            let mut dn = u.to_vec();
            dn[q] -= e;
            let (xp, xm) = (endpoint(ls, z0, &up, k, h), endpoint(ls, z0, &dn, k, h));
            for r in 0..n {
                a[(r, q)] = (xp[r] - xm[r]) / (2.0 * e);
            }
        }
        a
    }

    pub(super) fn optimum(
        ls: &LieSystem,
        z0: &[f64],
        goal: &[f64],
        t: f64,
        segments: usize,
        init: &Controls,
    ) -> Option<f64> {
        let k = ls.n_inputs();
        let n = z0.len();
        let h = t / segments as f64;
        // Piecewise means of the start (Gauss–Legendre, 3 points).
        let mut u: Vec<f64> = Vec::with_capacity(segments * k);
        for j in 0..segments {
            let mid = (j as f64 + 0.5) * h;
            let off = h / 2.0 * (0.6f64).sqrt();
            let (a, b, c) = (init.eval(mid - off), init.eval(mid), init.eval(mid + off));
            for i in 0..k {
                u.push((5.0 * a[i] + 8.0 * b[i] + 5.0 * c[i]) / 18.0);
            }
        }
        let m = u.len();
        // The first multiplier: least squares on 2 h u = A^T lambda.
        let a = jacobian(ls, z0, &u, k, h);
        let mut lambda = (&a * a.transpose())
            .lu()
            .solve(&(&a * DVector::from_column_slice(&u) * (2.0 * h)))?;
        for _ in 0..30 {
            let x = endpoint(ls, z0, &u, k, h);
            let c = DVector::from_iterator(n, x.iter().zip(goal).map(|(a, b)| a - b));
            let a = jacobian(ls, z0, &u, k, h);
            let uv = DVector::from_column_slice(&u);
            let grad = &uv * (2.0 * h) - a.transpose() * &lambda;
            if grad.amax() < 1e-8 * (1.0 + uv.amax()) && c.amax() < 1e-13 {
                return Some(h * u.iter().map(|v| v * v).sum::<f64>());
            }
            // The Hessian of the Lagrangian: 2 h I - d(A^T lambda)/du.
            let mut hess = DMatrix::identity(m, m) * (2.0 * h);
            for q in 0..m {
                let e = 1e-4 * (1.0 + u[q].abs());
                let mut up = u.clone();
                up[q] += e;
                let mut dn = u.clone();
                dn[q] -= e;
                let gp = jacobian(ls, z0, &up, k, h).transpose() * &lambda;
                let gm = jacobian(ls, z0, &dn, k, h).transpose() * &lambda;
                let col = (gp - gm) / (2.0 * e);
                for r in 0..m {
                    hess[(r, q)] -= col[r];
                }
            }
            let mut kkt = DMatrix::zeros(m + n, m + n);
            kkt.view_mut((0, 0), (m, m)).copy_from(&hess);
            kkt.view_mut((0, m), (m, n)).copy_from(&(-a.transpose()));
            kkt.view_mut((m, 0), (n, m)).copy_from(&a);
            let mut rhs = DVector::zeros(m + n);
            rhs.rows_mut(0, m).copy_from(&(-grad));
            rhs.rows_mut(m, n).copy_from(&(-c));
            let d = kkt.lu().solve(&rhs)?;
            for q in 0..m {
                u[q] += d[q];
            }
            lambda += d.rows(m, n);
        }
        None
    }
}

/// The transcription's segment counts.
const SEGMENTS: [usize; 3] = [8, 12, 16];

/// `J_N` of the direct transcription at `N = 8, 12, 16` started from the
/// returned controls: every `J_N` is an upper bound of the optimum
/// (piecewise-constant controls are admissible), above the returned cost;
/// `J_N = J + a h^2 + b h^4 + O(h^6)`, and Richardson's extrapolation
/// (the three `J_N` solved for `J`) gives the transcription's limit: the
/// returned cost is at most `1 + 1e-6` times it (the target), and
/// the limit closes nearly all of the gap between `J_16` and the cost.
#[test]
fn the_cost_is_the_converged_direct_transcriptions() {
    // The rigid body, and the car (its chained form is chained:4).
    let systems: [(&dyn ControlSystem, f64); 2] = [(&*RB, 0.8), (&*CAR, 0.4)];
    let mut rng = SeededRng::new(23);
    for (sys, r) in systems {
        let n = sys.state_names().len();
        let (x0, x1) = points(&mut rng, n, r);
        let res = steer_optimal(sys, &x0, &x1, &OptimalOptions::default()).unwrap();
        let (ls, z0) = match sys.exact() {
            Exact::LieSystem(ls) => (ls, x0.clone()),
            Exact::Feedback(fb) => (fb.lie_system(), fb.to_new(&x0).unwrap()),
            _ => unreachable!("nilpotent systems only"),
        };
        let j: Vec<f64> = SEGMENTS
            .iter()
            .map(|&m| transcription::optimum(ls, &z0, &res.lift, 1.0, m, &res.controls).unwrap())
            .collect();
        for (m, jm) in SEGMENTS.iter().zip(&j) {
            assert!(
                res.cost <= jm * (1.0 + 1e-9),
                "{}: cost {} above J_{m} = {jm}",
                sys.name(),
                res.cost
            );
        }
        // J_N = J + a h^2 + b h^4: three equations for (J, a, b).
        let rows = DMatrix::from_fn(3, 3, |r, c| (1.0 / SEGMENTS[r] as f64).powi(2 * c as i32));
        let limit = rows.lu().solve(&DVector::from_column_slice(&j)).unwrap()[0];
        // The target: at most 1 + 1e-6 times the transcription's limit;
        // and the extrapolation closes (nearly all of) the gap of J_16.
        assert!(
            res.cost <= limit * (1.0 + 1e-6),
            "{}: cost {} above the transcription's limit {limit} (J = {j:?})",
            sys.name(),
            res.cost
        );
        assert!(
            limit - res.cost <= 1e-2 * (j[2] - res.cost),
            "{}: the transcription's limit {limit} does not approach the cost {} (J = {j:?})",
            sys.name(),
            res.cost
        );
    }
}
