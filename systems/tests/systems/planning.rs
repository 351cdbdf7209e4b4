//! Motion planning for the kinematic car: scenes parse,
//! bad scenes are rejected with errors that name the field, a start in
//! collision is refused, a blocked workspace reports failure after its
//! budget, and the parallel-parking scene is solved for many seeds with
//! paths re-checked at 1 mm spacing by parry's intersection test.

use std::time::{Duration, Instant};

use lie_systems::{
    CollisionError, Controls, Method, Objective, PlanError, PlanOptions, PlanResult, Planner,
    PoseProblem, Scene, SceneProblem, SimOptions, Standstill, gears, simulate,
};

fn parking_scene() -> Scene {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/parallel-parking.json"
    ))
    .expect("examples/parallel-parking.json");
    Scene::from_json(&text).expect("the example scene parses")
}

fn check_parking(planner: &Planner, r: &PlanResult, seed: u64) {
    assert!(r.found, "seed {seed}: not found, {:?}", r.stats);
    assert!(
        r.final_error < 1e-6,
        "seed {seed}: final error {}",
        r.final_error
    );
    assert!(r.max_phi <= 0.6 + 1e-12, "seed {seed}: |phi| {}", r.max_phi);
    assert!(
        r.path.states.iter().all(|s| s[3].abs() <= 0.6 + 1e-9),
        "seed {seed}: phi along the path"
    );
    assert!(r.min_clearance > 0.0 && r.certified_clearance > 0.0);
    let end = planner.endpoint(r.controls.as_ref().unwrap()).unwrap();
    let goal = planner.scene().goal;
    assert!(
        end.iter().zip(&goal).all(|(a, b)| (a - b).abs() < 1e-6),
        "seed {seed}: {end:?}"
    );
    match planner.recheck(r.controls.as_ref().unwrap(), 1e-3).unwrap() {
        Ok(n) => assert!(n > 1000, "seed {seed}: only {n} poses re-checked"),
        Err(x) => panic!("seed {seed}: the path intersects an obstacle at {x:?}"),
    }
}

/// The parking scene over many seeds: at least 99 % find a path, and every
/// path found passes the 1 mm re-check (`check_parking`). An optimised
/// build runs the 100 seeds of the issue; a debug build (CI) runs the first
/// 6 (each plan takes seconds there), which must all succeed. Times per plan are reported by `lie plan`
/// and the figures in the notes, not asserted here.
#[test]
fn parallel_parking_over_seeds() {
    let planner = Planner::new(parking_scene()).unwrap();
    let seeds: u64 = if cfg!(debug_assertions) { 6 } else { 100 };
    let mut times = Vec::new();
    let mut ok = 0;
    let (mut min_clear, mut max_err) = (f64::INFINITY, 0.0f64);
    for seed in 0..seeds {
        let opts = PlanOptions {
            seed,
            ..PlanOptions::default()
        };
        let t = Instant::now();
        let r = planner.plan(&opts, &mut |_| {}).unwrap();
        times.push(t.elapsed());
        if r.found {
            check_parking(&planner, &r, seed);
            ok += 1;
            min_clear = min_clear.min(r.min_clearance);
            max_err = max_err.max(r.final_error);
        }
    }
    times.sort();
    println!(
        "success {ok}/{seeds}, median {:.3} s, max {:.3} s, min clearance {min_clear:.4}, max final error {max_err:.2e}",
        times[times.len() / 2].as_secs_f64(),
        times[times.len() - 1].as_secs_f64()
    );
    assert!(ok * 100 >= 99 * seeds, "{ok} of {seeds} seeds found a path");
    assert!(max_err < 1e-6, "final pose error {max_err:e}");
}

#[test]
fn the_example_scene_equals_the_built_in_one_and_round_trips() {
    let a = parking_scene();
    let b = Scene::parallel_parking();
    assert_eq!(a.to_json(), b.to_json());
    let c = Scene::from_json(&a.to_json().to_string()).unwrap();
    assert_eq!(c.to_json(), a.to_json());
    assert_eq!(a.obstacles.len(), 3);
    // The slot is 1.2 car lengths.
    let slot = (12.15 - 2.25) - (2.25 + 2.25);
    assert!((slot - 1.2 * a.car().length).abs() < 1e-12);
}

const GOOD: &str = r#"{
  "car": {"length": 4.5, "width": 1.8, "wheelbase": 2.7, "rear_overhang": 0.9},
  "start": [0, 0, 0, 0], "goal": [12, 3, 0, 0],
  "bounds": {"min": [-2, -4], "max": [20, 8]},
  "limits": {"phi_max": 0.6, "theta_max": 1.2},
  "obstacles": [{"cuboid": {"center": [8, -2], "half_extents": [1, 1], "angle": 0.3}},
                {"ball": {"center": [8, 4], "radius": 0.5}},
                {"polygon": {"points": [[14, -3], [16, -3], [15, -1]]}}]
}"#;

#[test]
fn scenes_parse_with_every_obstacle_kind() {
    let s = Scene::from_json(GOOD).unwrap();
    assert_eq!(s.obstacles.len(), 3);
    assert_eq!(s.start, [0.0; 4]);
    assert_eq!(s.limits.phi_max, 0.6);
    let planner = Planner::new(s).unwrap();
    let r = planner.plan(&PlanOptions::default(), &mut |_| {}).unwrap();
    assert!(r.found);
    assert!(r.final_error < 1e-9);
    assert!(
        planner
            .recheck(r.controls.as_ref().unwrap(), 1e-3)
            .unwrap()
            .is_ok()
    );
}

fn bad(edit: (&str, &str)) -> PlanError {
    assert!(GOOD.contains(edit.0), "{}", edit.0);
    match Scene::from_json(&GOOD.replace(edit.0, edit.1)) {
        Ok(_) => panic!("accepted: {} -> {}", edit.0, edit.1),
        Err(e) => e,
    }
}

/// A field of the scene that is missing or wrong, for the given reason.
fn field(e: &PlanError, reason: fn(&SceneProblem) -> bool) -> bool {
    matches!(e, PlanError::Scene { problem, .. } if reason(problem))
}

/// Geometry that parry cannot use, with the collision layer's reason.
fn geometry(e: &PlanError, reason: fn(&CollisionError) -> bool) -> bool {
    matches!(e, PlanError::Geometry { source, .. } if reason(source))
}

#[test]
fn bad_scenes_are_rejected_naming_the_field() {
    let e = Scene::from_json("{\"car\": ").unwrap_err();
    assert!(matches!(e, PlanError::Json { line: 1, .. }), "{e}");
    let e = Scene::from_json("[1, 2]").unwrap_err();
    assert!(
        matches!(
            &e,
            PlanError::Scene {
                problem: SceneProblem::WrongType {
                    expected: "an object",
                    ..
                },
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("object"));
    type Kind = fn(&PlanError) -> bool;
    let cases: &[((&str, &str), &str, Kind)] = &[
        (("\"start\": [0, 0, 0, 0], ", ""), "`start`: missing", |e| {
            field(e, |p| *p == SceneProblem::Missing)
        }),
        (
            ("[0, 0, 0, 0]", "[0, 0, 0]"),
            "`start`: expected 4 numbers",
            |e| {
                field(e, |p| {
                    matches!(p, SceneProblem::Dimension { expected: 4, .. })
                })
            },
        ),
        (("[12, 3, 0, 0]", "[12, \"a\", 0, 0]"), "`goal[1]`", |e| {
            field(e, |p| matches!(p, SceneProblem::WrongType { .. }))
        }),
        (
            ("\"length\": 4.5", "\"length\": -4.5"),
            "`car.length`: must be positive",
            |e| field(e, |p| matches!(p, SceneProblem::NotPositive { .. })),
        ),
        (
            ("\"wheelbase\": 2.7, ", ""),
            "`car.wheelbase`: missing",
            |e| field(e, |p| *p == SceneProblem::Missing),
        ),
        (
            ("\"rear_overhang\": 0.9", "\"rear_overhang\": 5"),
            "`car.rear_overhang`",
            |e| field(e, |p| matches!(p, SceneProblem::RearOverhang { .. })),
        ),
        (("\"max\": [20, 8]", "\"max\": [-3, 8]"), "`bounds`", |e| {
            geometry(e, |c| matches!(c, CollisionError::EmptyBounds { .. }))
        }),
        (
            ("\"phi_max\": 0.6", "\"phi_max\": 1.6"),
            "`limits.phi_max`",
            |e| field(e, |p| matches!(p, SceneProblem::AngleLimit { .. })),
        ),
        (
            ("\"theta_max\": 1.2", "\"theta_max\": 0"),
            "`limits.theta_max`",
            |e| field(e, |p| matches!(p, SceneProblem::AngleLimit { .. })),
        ),
        (
            ("\"half_extents\": [1, 1]", "\"half_extents\": [1, 0]"),
            "obstacles[0].cuboid",
            |e| {
                geometry(e, |c| {
                    matches!(c, CollisionError::NonPositiveHalfExtents { .. })
                })
            },
        ),
        (
            ("\"radius\": 0.5", "\"radius\": -1"),
            "obstacles[1].ball.radius",
            |e| geometry(e, |c| matches!(c, CollisionError::NonPositiveRadius { .. })),
        ),
        (
            ("[[14, -3], [16, -3], [15, -1]]", "[[14, -3], [16, -3]]"),
            "at least 3 points",
            |e| {
                geometry(e, |c| {
                    matches!(c, CollisionError::TooFewPoints { found: 2 })
                })
            },
        ),
        (
            (
                "[[14, -3], [16, -3], [15, -1]]",
                "[[14, -3], [16, -3], [18, -3]]",
            ),
            "degenerate",
            |e| geometry(e, |c| matches!(c, CollisionError::ZeroArea)),
        ),
        (
            (
                "[[14, -3], [16, -3], [15, -1]]",
                "[[14, -3], [18, -3], [16, -2], [18, -1], [14, -1]]",
            ),
            "not convex",
            |e| geometry(e, |c| matches!(c, CollisionError::NotConvex { .. })),
        ),
        (("{\"ball\"", "{\"disc\""), "unknown obstacle", |e| {
            field(e, |p| *p == SceneProblem::UnknownShape)
        }),
        (("\"limits\"", "\"limit\""), "`limit`: unknown field", |e| {
            field(e, |p| matches!(p, SceneProblem::UnknownField { .. }))
        }),
        (
            ("\"angle\": 0.3", "\"angle\": 0.3, \"spin\": 1"),
            "obstacles[0].cuboid.spin",
            |e| field(e, |p| matches!(p, SceneProblem::UnknownField { .. })),
        ),
    ];
    for (edit, want, kind) in cases {
        let e = bad(*edit);
        assert!(kind(&e), "{edit:?}: {e:?}");
        let msg = e.to_string();
        assert!(msg.contains(want), "{edit:?}: {msg}");
    }
}

#[test]
fn a_start_or_goal_in_collision_or_outside_is_refused() {
    let s =
        Scene::from_json(&GOOD.replace("\"start\": [0, 0, 0, 0]", "\"start\": [6.5, -2, 0, 0]"))
            .unwrap();
    let e = Planner::new(s).unwrap_err();
    assert!(
        matches!(
            e,
            PlanError::Pose {
                what: "start",
                problem: PoseProblem::Collision { obstacle: Some(0) },
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("collision with obstacle 0"), "{e}");
    let s = Scene::from_json(&GOOD.replace("[12, 3, 0, 0]", "[18, 3, 0, 0]")).unwrap();
    let e = Planner::new(s).unwrap_err();
    assert!(
        matches!(
            e,
            PlanError::Pose {
                what: "goal",
                problem: PoseProblem::OutsideBounds { .. },
                ..
            }
        ),
        "{e}"
    );
    let e = e.to_string();
    assert!(
        e.contains("goal") && e.contains("outside the bounds"),
        "{e}"
    );
    let s = Scene::from_json(&GOOD.replace("[12, 3, 0, 0]", "[12, 3, 0, 0.7]")).unwrap();
    let e = Planner::new(s).unwrap_err();
    assert!(
        matches!(
            e,
            PlanError::Pose {
                problem: PoseProblem::Phi { .. },
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("phi_max"), "{e}");
    // Beyond theta_max the goal is planned across charts, unless no four
    // legs of 1.5 theta_max turn the heading that far.
    let s = Scene::from_json(&GOOD.replace("[12, 3, 0, 0]", "[12, 3, 1.3, 0]")).unwrap();
    assert!(Planner::new(s).is_ok());
    let s = Scene::from_json(&GOOD.replace("[12, 3, 0, 0]", "[12, 3, 7.3, 0]")).unwrap();
    let e = Planner::new(s).unwrap_err();
    assert!(
        matches!(
            e,
            PlanError::Pose {
                what: "goal",
                problem: PoseProblem::Turn { .. },
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("theta_max"), "{e}");
}

#[test]
fn a_blocked_workspace_reports_failure_with_what_was_explored() {
    // A wall across the whole workspace between start and goal.
    let text = GOOD.replace(
        "\"obstacles\": [",
        "\"obstacles\": [{\"cuboid\": {\"center\": [6, 2], \"half_extents\": [0.3, 7]}},",
    );
    let planner = Planner::new(Scene::from_json(&text).unwrap()).unwrap();
    let mut calls = 0;
    let opts = PlanOptions {
        max_iterations: 3000,
        ..PlanOptions::default()
    };
    let r = planner.plan(&opts, &mut |_| calls += 1).unwrap();
    assert!(!r.found);
    assert!(r.controls.is_none() && r.path.states.is_empty());
    assert_eq!(r.stats.iterations, 3000);
    assert!(
        r.stats.nodes[0] > 10 && r.stats.nodes[1] > 10,
        "{:?}",
        r.stats
    );
    // The start tree stays left of the wall, the goal tree right of it.
    assert!(r.stats.explored[0][0] < 0.0 && r.stats.explored[1][0] > 12.0);
    assert!(calls >= 2);
    let j = r.to_json();
    assert_eq!(j["found"], false);
    assert!(j["stats"]["nodes"][0].as_u64().unwrap() > 10);
    // A time budget stops it too.
    let opts = PlanOptions {
        max_time: Some(Duration::from_millis(50)),
        ..PlanOptions::default()
    };
    let t = Instant::now();
    assert!(!planner.plan(&opts, &mut |_| {}).unwrap().found);
    assert!(t.elapsed() < Duration::from_secs(5));
}

#[test]
fn unusable_options_are_typed_errors() {
    let planner = Planner::new(Scene::from_json(GOOD).unwrap()).unwrap();
    let opts = PlanOptions {
        margin: -1.0,
        ..PlanOptions::default()
    };
    let e = planner.plan(&opts, &mut |_| {}).unwrap_err();
    assert!(matches!(e, PlanError::InvalidMargin(m) if m == -1.0), "{e}");
    let opts = PlanOptions {
        step: 0.0,
        ..PlanOptions::default()
    };
    let e = planner.plan(&opts, &mut |_| {}).unwrap_err();
    assert!(matches!(e, PlanError::InvalidStep(_)), "{e}");
    assert_eq!(
        e.to_string(),
        "planner option: step must be positive (got 0)"
    );
    let opts = PlanOptions {
        lattice_expansions: PlanOptions::MAX_ITERATIONS + 1,
        ..PlanOptions::default()
    };
    let e = planner.plan(&opts, &mut |_| {}).unwrap_err();
    assert!(
        matches!(e, PlanError::InvalidExpansions(n) if n == PlanOptions::MAX_ITERATIONS + 1),
        "{e}"
    );
    assert!(e.to_string().contains("--lattice-expansions"), "{e}");
}

/// The lattice search parks the car in a roomy slot (1.5 car lengths,
/// the goal 1.2 m from the curb: both ends have 1 m of clearance, so the
/// way out does not apply) without RRT-Connect, and the path passes the
/// 1 mm re-check and the rules; with no lattice budget RRT-Connect still
/// parks it in the parallel slot.
#[test]
fn the_lattice_search_parks_in_a_roomy_slot_and_rrt_connect_is_the_fallback() {
    let text = parking_scene()
        .to_json()
        .to_string()
        .replace("[12.15,1.1]", "[13.5,1.1]")
        .replace("[11.0,3.7,0.0,0.0]", "[11.0,4.0,0.0,0.0]")
        .replace("[5.85,1.1,0.0,0.0]", "[6.525,2.3,0.0,0.0]");
    assert!(
        text.contains("[13.5,1.1]") && text.contains("[6.525,2.3,"),
        "{text}"
    );
    let roomy = Planner::new(Scene::from_json(&text).unwrap()).unwrap();
    let r = roomy.plan(&PlanOptions::default(), &mut |_| {}).unwrap();
    check_parking(&roomy, &r, 1);
    assert!(r.stats.iterations == 0 && r.stats.lattice_expansions > 0);
    let q = r.quality.unwrap();
    assert_eq!(q.rolling_turns, 0);
    assert!(r.certified_steering_rate <= 2.0 + 1e-9);
    let m = measured(&roomy, r.controls.as_ref().unwrap());
    assert_eq!(
        (m.0, m.1, m.2),
        (q.cusps, q.standstill_turns, q.rolling_turns)
    );
    let planner = Planner::new(parking_scene()).unwrap();
    let rrt = PlanOptions {
        lattice_expansions: 0,
        ..PlanOptions::default()
    };
    let r = planner.plan(&rrt, &mut |_| {}).unwrap();
    check_parking(&planner, &r, 1);
    assert!(r.stats.lattice_expansions == 0 && r.stats.iterations > 0);
}

/// The lattice search gives up when it has not come near the target
/// within a fifteenth of its budget (here after its first expansion:
/// the goal is 30 m away), and RRT-Connect finds the path.
#[test]
fn the_lattice_search_gives_up_far_from_the_target() {
    let planner = Planner::new(
        Scene::from_json(
            r#"{"car": {"length": 4.5, "width": 1.8, "wheelbase": 2.7, "rear_overhang": 0.9},
                "start": [0, 0, 0, 0], "goal": [30, 0, 0, 0],
                "bounds": {"min": [-5, -10], "max": [35, 10]},
                "limits": {"phi_max": 0.6, "theta_max": 1.2},
                "obstacles": [{"ball": {"center": [15, 0], "radius": 1.0}}]}"#,
        )
        .unwrap(),
    )
    .unwrap();
    let opts = PlanOptions {
        lattice_expansions: 15,
        improve_iterations: 0,
        ..PlanOptions::default()
    };
    let r = planner.plan(&opts, &mut |_| {}).unwrap();
    assert!(r.found, "{:?}", r.stats);
    assert_eq!(r.stats.lattice_expansions, 1, "{:?}", r.stats);
    assert!(r.stats.iterations > 0);
}

/// A scene of `examples/scenes/`.
fn example_scene(name: &str) -> Scene {
    let path = format!("{}/../examples/scenes/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).expect("the example scene exists");
    Scene::from_json(&text).expect("the example scene parses")
}

/// Measured on the simulated path, segment by segment, independently of
/// the planner's own measures: gear changes, wheel turns at standstill,
/// those of them away from a cusp, the start and the goal, and the largest
/// `|dphi| / ds` over steps of at most 1 mm of footprint motion.
fn measured(planner: &Planner, controls: &Controls) -> (usize, usize, usize, f64) {
    let car = planner.vehicle().dynamics();
    let reach = planner.world().footprint().reach();
    let mut x = planner.scene().start.to_vec();
    // The motions: Some(gear) moving, None turning at standstill.
    let mut events: Vec<Option<i8>> = Vec::new();
    let mut peak = 0.0f64;
    for seg in controls.segments() {
        let one = Controls::new(vec![seg.clone()], controls.kind()).unwrap();
        let sim = |n: usize| {
            simulate(
                car,
                &x,
                &one,
                &SimOptions::new(Method::Exact).samples(n).unwrap(),
            )
            .unwrap()
        };
        let coarse = sim(64);
        let motion: f64 = coarse
            .states
            .windows(2)
            .map(|w| {
                (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]) + reach * (w[1][2] - w[0][2]).abs()
            })
            .sum();
        let fine = sim(((motion / 1e-3).ceil() as usize).clamp(64, 400_000));
        let g = gears(&fine);
        let moving: Vec<i8> = g[1..].iter().copied().filter(|&v| v != 0).collect();
        if moving.is_empty() {
            let dphi = fine.final_state()[3] - x[3];
            if dphi.abs() > 1e-12 {
                events.push(None);
            }
        } else {
            assert!(
                moving.iter().all(|&v| v == moving[0]),
                "one gear per segment"
            );
            assert_eq!(
                moving.len(),
                g.len() - 1,
                "a moving segment moves throughout"
            );
            events.push(Some(moving[0]));
            for w in fine.states.windows(2) {
                let ds = (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]);
                peak = peak.max((w[1][3] - w[0][3]).abs() / ds);
            }
        }
        x = fine.final_state().to_vec();
    }
    let gears_only: Vec<i8> = events.iter().flatten().copied().collect();
    let cusps = gears_only.windows(2).filter(|w| w[0] != w[1]).count();
    let mut turns = 0;
    let mut rolling = 0;
    for (i, e) in events.iter().enumerate() {
        if e.is_none() {
            turns += 1;
            let before = events[..i].iter().rev().find_map(|e| *e);
            let after = events[i + 1..].iter().find_map(|e| *e);
            if let (Some(a), Some(b)) = (before, after) {
                if a == b {
                    rolling += 1;
                }
            }
        }
    }
    (cusps, turns, rolling, peak)
}

/// The improved plans of the parking scene, over a few seeds: the cost is
/// never above the first path's, the gear changes and wheel turns counted
/// on the simulated path match the plan's measures, the wheels turn at
/// standstill only at cusps, the start or the goal, and `|dphi/ds| <= 2`
/// holds at 1 mm footprint motion.
#[test]
fn improved_paths_cost_no_more_than_the_first_and_a_car_can_follow_them() {
    let planner = Planner::new(parking_scene()).unwrap();
    for seed in 0..3 {
        let opts = PlanOptions {
            seed,
            ..PlanOptions::default()
        };
        let r = planner.plan(&opts, &mut |_| {}).unwrap();
        check_parking(&planner, &r, seed);
        let q = r.quality.unwrap();
        assert!(
            q.cost <= r.first_cost,
            "seed {seed}: {} > {}",
            q.cost,
            r.first_cost
        );
        assert!(q.cost.is_finite() && q.length > 5.0, "seed {seed}: {q:?}");
        let (cusps, turns, rolling, peak) = measured(&planner, r.controls.as_ref().unwrap());
        assert_eq!((cusps, turns), (q.cusps, q.standstill_turns), "seed {seed}");
        assert_eq!((rolling, q.rolling_turns), (0, 0), "seed {seed}");
        assert!(peak <= 2.0 * (1.0 + 1e-6), "seed {seed}: |dphi/ds| {peak}");
        assert!(r.certified_steering_rate <= 2.0 * (1.0 + 1e-6));
        assert!(
            q.peak_steering_rate <= r.certified_steering_rate * (1.0 + 1e-9),
            "seed {seed}: sampled {} above the certified bound {}",
            q.peak_steering_rate,
            r.certified_steering_rate
        );
        let j = r.to_json();
        assert_eq!(j["quality"]["cusps"], q.cusps);
        assert_eq!(j["time_limit_hit"], false);
    }
}

/// Without the rules (wheels turning anywhere, no bound on the steering
/// rate) the first path found is the one of the planner's search, and the
/// rules are what make the difference: the rate is not bounded by itself.
#[test]
fn the_steering_rules_are_options() {
    let planner = Planner::new(parking_scene()).unwrap();
    let free = PlanOptions {
        standstill: Standstill::Anywhere,
        max_steering_rate: None,
        improve_iterations: 0,
        ..PlanOptions::default()
    };
    let mut peaks = Vec::new();
    for seed in 0..3 {
        let r = planner
            .plan(
                &PlanOptions {
                    seed,
                    ..free.clone()
                },
                &mut |_| {},
            )
            .unwrap();
        check_parking(&planner, &r, seed);
        peaks.push(measured(&planner, r.controls.as_ref().unwrap()).3);
    }
    assert!(peaks.iter().any(|&p| p > 2.0), "{peaks:?}");
    // Never: no wheel turns at standstill at all.
    let never = PlanOptions {
        standstill: Standstill::Never,
        ..PlanOptions::default()
    };
    let r = planner.plan(&never, &mut |_| {}).unwrap();
    if let Some(q) = r.quality {
        assert_eq!(q.standstill_turns, 0);
        assert_eq!(measured(&planner, r.controls.as_ref().unwrap()).1, 0);
    }
}

/// Every scene of `examples/scenes/` is solved at a small seed count, every
/// path re-checked at 1 mm (the three-point turn, planned across charts,
/// in its own test below).
#[test]
fn every_example_scene_is_solved() {
    for name in ["parallel-parking.json", "bay-parking.json", "yard.json"] {
        let planner = Planner::new(example_scene(name)).unwrap();
        for seed in 0..2 {
            let r = planner
                .plan(
                    &PlanOptions {
                        seed,
                        ..PlanOptions::default()
                    },
                    &mut |_| {},
                )
                .unwrap();
            assert!(r.found, "{name}, seed {seed}: {:?}", r.stats);
            assert!(r.final_error < 1e-6, "{name}: {}", r.final_error);
            let q = r.quality.unwrap();
            assert!(
                q.cost <= r.first_cost && q.rolling_turns == 0,
                "{name}: {q:?}"
            );
            assert!(
                planner.recheck_legs(&r.legs, 1e-3).unwrap().is_ok(),
                "{name}, seed {seed}: the path intersects an obstacle"
            );
        }
    }
    // The yard has more than 50 obstacles.
    assert!(example_scene("yard.json").obstacles.len() > 50);
}

#[test]
fn the_time_limit_is_reported() {
    let planner = Planner::new(parking_scene()).unwrap();
    let opts = PlanOptions {
        max_time: Some(Duration::ZERO),
        ..PlanOptions::default()
    };
    let r = planner.plan(&opts, &mut |_| {}).unwrap();
    assert!(!r.found && r.time_limit_hit);
    assert_eq!(r.to_json()["time_limit_hit"], true);
    // Only the direct connection is tried (two local paths): the way out,
    // its ring and the lattice stop before their first certification.
    assert!(r.stats.local_paths <= 2, "{:?}", r.stats);
}

#[test]
fn a_footprint_that_fits_nowhere_and_bad_objectives_are_refused() {
    let text = GOOD.replace("\"width\": 1.8", "\"width\": 40");
    let e = Planner::new(Scene::from_json(&text).unwrap()).unwrap_err();
    assert!(
        matches!(
            e,
            PlanError::Pose {
                what: "start",
                problem: PoseProblem::OutsideBounds { .. },
                ..
            }
        ),
        "{e}"
    );
    let planner = Planner::new(Scene::from_json(GOOD).unwrap()).unwrap();
    let opts = PlanOptions {
        max_steering_rate: Some(0.0),
        ..PlanOptions::default()
    };
    let e = planner.plan(&opts, &mut |_| {}).unwrap_err();
    assert!(matches!(e, PlanError::InvalidSteeringRate(_)), "{e}");
    assert!(e.to_string().contains("steering rate"), "{e}");
    let opts = PlanOptions {
        objective: Objective {
            cusp_penalty: -1.0,
            ..Objective::default()
        },
        ..PlanOptions::default()
    };
    let e = planner.plan(&opts, &mut |_| {}).unwrap_err();
    assert!(
        matches!(
            e,
            PlanError::InvalidObjective {
                name: "cusp_penalty",
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("cusp_penalty"), "{e}");
}

// The way out of the parallel slot (parking like a driver).

/// The parallel-parking slot is planned by the way out in at most five
/// gear changes and under 9 m, for a few seeds: certified, re-checked at
/// 1 mm, the gear changes and wheel turns counted on the simulated path
/// equal to the plan's, the wheels turning at standstill only at stops and
/// `|dphi/ds| <= 2` while moving; the cost never above the first path's.
#[test]
fn the_parallel_slot_is_left_like_a_driver() {
    let planner = Planner::new(parking_scene()).unwrap();
    for seed in [1, 7] {
        let opts = PlanOptions {
            seed,
            ..PlanOptions::default()
        };
        let r = planner.plan(&opts, &mut |_| {}).unwrap();
        check_parking(&planner, &r, seed);
        assert_eq!(r.stats.iterations, 0, "seed {seed}: no RRT-Connect");
        // The way out's path: no lattice search ran.
        assert_eq!(r.stats.lattice_expansions, 0, "seed {seed}: the way out");
        assert!(r.final_error < 1e-9, "seed {seed}: {}", r.final_error);
        let q = r.quality.unwrap();
        assert!(q.cusps <= 5 && q.length < 9.0, "seed {seed}: {q:?}");
        assert!(q.cost <= r.first_cost, "seed {seed}: {q:?}");
        let (cusps, turns, rolling, peak) = measured(&planner, r.controls.as_ref().unwrap());
        assert_eq!((cusps, turns, rolling), (q.cusps, q.standstill_turns, 0));
        assert!(peak <= 2.0 + 1e-3, "seed {seed}: {peak}");
    }
}

// Bay and yard within the time limit (RRT-Connect grown on the lattice).

/// The yard's seed 70: its improvement once joined two legs across a
/// wheel turn at standstill away from a stop, and its first path did not
/// re-certify as one at the heading limit, so no path was reported; a
/// join that breaks the standstill rule over the whole path is not kept,
/// and the path is found, re-checked at 1 mm, within the default limit;
/// the lattice hands over to RRT-Connect soon after it came near the goal.
#[test]
fn the_yard_seed_whose_improvement_broke_the_rule_is_solved() {
    let planner = Planner::new(example_scene("yard.json")).unwrap();
    let opts = PlanOptions {
        seed: 70,
        ..PlanOptions::default()
    };
    let r = planner.plan(&opts, &mut |_| {}).unwrap();
    assert!(r.found && !r.time_limit_hit, "{:?}", r.stats);
    // The lattice crossed the yard, came near the goal (which faces a
    // wall) beside it, and handed over to RRT-Connect a fifteenth of its
    // budget (100 of 1500) after its first try, long before the budget.
    assert!(r.stats.iterations > 0, "{:?}", r.stats);
    assert_eq!(r.stats.lattice_expansions, 135, "{:?}", r.stats);
    let q = r.quality.unwrap();
    assert!(q.cost <= r.first_cost && q.rolling_turns == 0, "{q:?}");
    assert!(r.final_error < 1e-6, "{}", r.final_error);
    assert!(
        planner
            .recheck(r.controls.as_ref().unwrap(), 1e-3)
            .unwrap()
            .is_ok()
    );
}

// Planning across charts: the three-point turn.

/// The three-point turn of `examples/scenes/`: the car turned round by pi
/// in a street 7.5 m wide, out of reach of one chart of the chained form
/// (`theta_max = 1.2`), is turned as a driver does, a leg per chart: moves
/// at full lock until blocked, then the rest in the goal's chart; in a
/// debug build at a few seeds every path is found, certified (clearance,
/// `|phi|`, `|dphi/ds|` on each leg, the wheels turning at standstill only
/// at stops over the joined path), re-checked at 1 mm in the scene itself,
/// ends at the goal within 1e-6 and needs two to four gear changes (at
/// least two: the street is narrower than the car's turning circle), one
/// at each pose between legs (a stop), as counted on the simulated path.
#[test]
fn the_three_point_turn_is_planned_across_charts() {
    let planner = Planner::new(example_scene("three-point-turn.json")).unwrap();
    let goal = planner.scene().goal;
    assert!(goal[2] > 3.1 && planner.scene().start[2] == 0.0);
    for seed in 0..2 {
        // No time limit: the plan of a seed does not depend on the load.
        let opts = PlanOptions {
            seed,
            max_time: None,
            ..PlanOptions::default()
        };
        let r = planner.plan(&opts, &mut |_| {}).unwrap();
        assert!(r.found, "seed {seed}: {:?}", r.stats);
        assert!((2..=4).contains(&r.legs.len()), "seed {seed}");
        // The charts turn with the heading, from about 0 to about pi.
        let alphas: Vec<f64> = r.legs.iter().map(|l| l.0).collect();
        assert!(alphas.windows(2).all(|w| w[0] < w[1]), "{alphas:?}");
        assert!(
            alphas[0] < 1.0 && *alphas.last().unwrap() > 2.0,
            "{alphas:?}"
        );
        assert!(r.final_error < 1e-6, "seed {seed}: {}", r.final_error);
        let end = planner.endpoint_legs(&r.legs).unwrap();
        assert!(
            end.iter().zip(&goal).all(|(a, b)| (a - b).abs() < 1e-6),
            "seed {seed}: {end:?}"
        );
        let last = r.path.states.last().unwrap();
        assert!(last.iter().zip(&goal).all(|(a, b)| (a - b).abs() < 1e-6));
        assert!(r.certified_clearance > 0.0 && r.max_phi <= 0.6 + 1e-12);
        assert!(r.max_theta <= 1.2 + 1e-12);
        assert!(r.certified_steering_rate <= 2.0 + 1e-9);
        let q = r.quality.unwrap();
        assert!((2..=4).contains(&q.cusps), "seed {seed}: {q:?}");
        assert!(q.rolling_turns == 0 && q.cost <= r.first_cost, "{q:?}");
        let (cusps, turns, rolling, _) = measured(&planner, r.controls.as_ref().unwrap());
        assert_eq!((cusps, turns, rolling), (q.cusps, q.standstill_turns, 0));
        // A gear change at each pose between legs: the gear of the
        // simulated path before the leg's end and after it differ.
        let g = gears(&r.path);
        let mut end = 0.0;
        for (_, c) in &r.legs[..r.legs.len() - 1] {
            end += c.total_time();
            let at = |t: f64| r.path.t.iter().position(|&s| s > t).unwrap();
            let i = at(end + 1e-9);
            let before = g[..i].iter().rev().find(|&&v| v != 0);
            let after = g[i..].iter().find(|&&v| v != 0);
            assert!(
                before.is_some() && before != after,
                "seed {seed} at t = {end}"
            );
        }
        // The joined controls are the legs' in turn.
        let segments: usize = r.legs.iter().map(|(_, c)| c.segments().len()).sum();
        assert_eq!(r.controls.as_ref().unwrap().segments().len(), segments);
        match planner.recheck_legs(&r.legs, 1e-3).unwrap() {
            Ok(n) => assert!(n > 1000, "seed {seed}: only {n} poses"),
            Err(x) => panic!("seed {seed}: in collision at {x:?}"),
        }
        // The heading runs from 0 to pi along the path.
        let th: Vec<f64> = r.path.states.iter().map(|s| s[2]).collect();
        assert!(th.iter().all(|t| (-0.5..3.7).contains(t)), "seed {seed}");
    }
}

/// A path across charts re-checked at 1 mm fails where the path in the
/// scene's frame meets an obstacle: the legs of the turn re-checked in a
/// street with a post where the car passes.
#[test]
fn a_path_across_charts_is_rechecked_in_the_scene() {
    let scene = example_scene("three-point-turn.json");
    let planner = Planner::new(scene.clone()).unwrap();
    let opts = PlanOptions {
        max_time: None,
        ..PlanOptions::default()
    };
    let r = planner.plan(&opts, &mut |_| {}).unwrap();
    assert!(r.found);
    // A post under the middle of the car where it stands across the
    // street (the heading nearest pi/2), away from the start and the goal.
    let across = r
        .path
        .states
        .iter()
        .min_by(|a, b| {
            let d = |s: &Vec<f64>| (s[2] - std::f64::consts::FRAC_PI_2).abs();
            d(a).total_cmp(&d(b))
        })
        .unwrap();
    let (c, s) = (across[2].cos(), across[2].sin());
    let post = [across[0] + 1.35 * c, across[1] + 1.35 * s];
    let mut v = scene.to_json();
    v["obstacles"]
        .as_array_mut()
        .unwrap()
        .push(serde_json::json!({"ball": {"center": post, "radius": 0.1}}));
    let blocked = Planner::new(Scene::from_value(&v).unwrap()).unwrap();
    let x = blocked.recheck_legs(&r.legs, 1e-3).unwrap().unwrap_err();
    assert!(blocked.world().intersects(x[0], x[1], x[2]), "{x:?}");
}

/// A goal whose heading no sequence of charts reaches within the limits
/// is refused with the turn and its limit named: the turn by 7.3 rad,
/// beyond four legs of 1.5 x 1.2 rad.
#[test]
fn a_turn_beyond_the_charts_is_refused() {
    let mut scene = example_scene("three-point-turn.json");
    scene.goal[2] = 7.3;
    let e = Planner::new(scene.clone()).unwrap_err();
    match &e {
        PlanError::Pose {
            what: "goal",
            problem: PoseProblem::Turn { value, max },
            ..
        } => assert!((value - 7.3).abs() < 1e-12 && (max - 7.2).abs() < 1e-9),
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("turns the heading by 7.3"), "{e}");
    // The same pose turned the other way round is two legs.
    scene.goal[2] = -std::f64::consts::PI;
    assert!(Planner::new(scene).is_ok());
}
