//! Planning for other car-like vehicles: the unicycle, the car with a
//! trailer and the car from its spec file each plan a scene whose path is
//! re-checked independently (the exact simulation through the vehicle's
//! feedback, every body's footprint at most 1 mm of motion apart); bad
//! vehicles give errors that name the field.

use lie_reduction::UPoly;
use lie_systems::{
    CarGeometry, ControlSegment, Controls, Exact, Input, InputKind, Method, PlanError, PlanOptions,
    Planner, Scene, SceneProblem, SimOptions, Standstill, Vehicle, VehicleKind, VehicleState,
    World, simulate,
};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

fn example_scene(name: &str) -> Scene {
    let path = format!("{}/../examples/scenes/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).expect("the example scene exists");
    Scene::from_json(&text).expect("the example scene parses")
}

fn spec_path(name: &str) -> String {
    format!("{}/../examples/systems/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// The path of `controls` re-simulated exactly through the vehicle's own
/// feedback, segment by segment, each body's footprint tested against the
/// obstacles and the bounds by parry, at samples so fine that every corner
/// of every body moves at most 1 mm over every two consecutive steps
/// (measured on the samples: the sampling doubles until it holds, so a
/// cusp between two samples, where the corners go out and back, is
/// resolved too). Independent of the planner's bounds. Returns the poses
/// checked.
fn recheck_independently(planner: &Planner, controls: &Controls) -> usize {
    let scene = planner.scene();
    let v = planner.vehicle();
    let worlds: Vec<World> = v
        .bodies()
        .iter()
        .map(|b| World::new(b, scene.obstacles.clone(), scene.bounds))
        .collect();
    let corners = |s: &[f64]| -> Vec<(f64, f64)> {
        let (p, k) = v.poses(&VehicleState::new(s).unwrap());
        v.bodies()
            .iter()
            .zip(&p[..k])
            .flat_map(|(b, p)| b.corners(p[0], p[1], p[2]))
            .collect()
    };
    let moved = |a: &[(f64, f64)], b: &[(f64, f64)]| {
        a.iter()
            .zip(b)
            .map(|(p, q)| (q.0 - p.0).hypot(q.1 - p.1))
            .fold(0.0, f64::max)
    };
    let mut x = scene.start.to_vec();
    let mut checked = 0;
    for seg in controls.segments() {
        let one = Controls::new(vec![seg.clone()], controls.kind()).unwrap();
        let mut n = 64;
        let fine = loop {
            let sim = simulate(
                v.dynamics(),
                &x,
                &one,
                &SimOptions::new(Method::Exact).samples(n).unwrap(),
            )
            .unwrap();
            let c: Vec<Vec<(f64, f64)>> = sim.states.iter().map(|s| corners(s)).collect();
            let ok = c
                .windows(3)
                .all(|w| moved(&w[0], &w[1]) + moved(&w[1], &w[2]) <= 1e-3);
            if ok {
                break sim;
            }
            assert!(n < 1 << 20, "the segment needs more than 2^20 samples");
            n *= 2;
        };
        for s in &fine.states {
            let (p, k) = v.poses(&VehicleState::new(s).unwrap());
            for (w, p) in worlds.iter().zip(&p[..k]) {
                assert!(
                    !w.intersects(p[0], p[1], p[2]),
                    "a body at {p:?} (state {s:?}) intersects an obstacle"
                );
                checked += 1;
            }
        }
        x = fine.final_state().to_vec();
    }
    let goal = &scene.goal;
    assert!(
        x.iter().zip(goal).all(|(a, b)| (a - b).abs() < 1e-6),
        "the re-simulated end {x:?} is not the goal {goal:?}"
    );
    checked
}

fn plan_and_check(scene: Scene, kind: VehicleKind, seeds: u64) {
    let planner = Planner::new(scene).unwrap();
    assert_eq!(planner.vehicle().kind(), kind);
    for seed in 0..seeds {
        let opts = PlanOptions {
            seed,
            ..PlanOptions::default()
        };
        let r = planner.plan(&opts, &mut |_| {}).unwrap();
        assert!(r.found, "{kind:?}, seed {seed}: not found, {:?}", r.stats);
        assert!(r.final_error < 1e-6, "final error {}", r.final_error);
        assert!(r.certified_clearance > 0.0);
        let c = r.controls.as_ref().unwrap();
        let q = r.quality.unwrap();
        assert!(q.cost <= r.first_cost + 1e-12);
        assert!(planner.recheck(c, 1e-3).unwrap().is_ok());
        let n = recheck_independently(&planner, c);
        assert!(n > 1000, "{kind:?}: only {n} poses re-checked");
        let end = planner.endpoint(c).unwrap();
        assert!(
            end.iter()
                .zip(&planner.scene().goal)
                .all(|(a, b)| (a - b).abs() < 1e-6)
        );
    }
}

#[test]
fn the_unicycle_plans_the_corridor() {
    let scene = example_scene("unicycle-corridor.json");
    assert_eq!(scene.start.len(), 3);
    let again = Scene::from_json(&scene.to_json().to_string()).unwrap();
    assert_eq!(again.to_json(), scene.to_json());
    plan_and_check(scene, VehicleKind::Unicycle, 2);
}

/// A segment that moves little for most of its time and fast at its end
/// is re-checked at the spacing where it moves: a ball passed only there
/// is found at the coarse spacing of 0.5 m too (samples evenly in time
/// would be at `x` = 0, 0.002, 0.11, 2).
#[test]
fn the_recheck_samples_where_the_motion_is() {
    let scene = Scene::from_json(
        r#"{"vehicle": {"system": "unicycle"},
            "car": {"length": 0.6, "width": 0.5, "rear_overhang": 0.3},
            "start": [0, 0, 0], "goal": [0, 0, 0],
            "bounds": {"min": [-5, -5], "max": [5, 5]},
            "limits": {"phi_max": 0.8, "theta_max": 1.2},
            "obstacles": [{"ball": {"center": [1.0, 0.0], "radius": 0.1}}]}"#,
    )
    .unwrap();
    let planner = Planner::new(scene).unwrap();
    // x = 2 (t / 10)^10: 0.11 m at t = 7.5, the last 1.9 m in the last
    // quarter.
    let mut b1 = vec![0.0; 10];
    b1[9] = 20.0 / 1e10;
    let u = Controls::new(
        vec![ControlSegment::new(
            10.0,
            vec![
                Input::Poly(UPoly::new(b1)),
                Input::Poly(UPoly::new(vec![0.0])),
            ],
        )],
        Some(InputKind::Chained),
    )
    .unwrap();
    assert!((planner.endpoint(&u).unwrap()[0] - 2.0).abs() < 1e-12);
    for spacing in [0.5, 0.1, 1e-3] {
        let hit = planner.recheck(&u, spacing).unwrap().unwrap_err();
        assert!((hit[0] - 1.0).abs() < 0.45, "{hit:?}");
    }
}

/// Every extension along a random arc, under every standstill rule: a
/// refused arc of the unicycle (which has no steering angle to ease) is
/// dropped, not eased.
#[test]
fn the_unicycle_extends_along_arcs_under_every_standstill_rule() {
    let planner = Planner::new(example_scene("unicycle-corridor.json")).unwrap();
    for standstill in [Standstill::Never, Standstill::AtStops, Standstill::Anywhere] {
        let opts = PlanOptions {
            local_rate: 1.0,
            standstill,
            ..PlanOptions::default()
        };
        let r = planner.plan(&opts, &mut |_| {}).unwrap();
        assert!(r.found, "{standstill:?}: {:?}", r.stats);
        assert!(
            planner
                .recheck(r.controls.as_ref().unwrap(), 1e-3)
                .unwrap()
                .is_ok()
        );
    }
}

#[test]
fn the_trailer_plans_the_yard_with_both_bodies_checked() {
    let scene = example_scene("trailer-yard.json");
    assert_eq!(scene.vehicle.bodies().len(), 2);
    assert_eq!(scene.vehicle.scale(), 3.0);
    let again = Scene::from_json(&scene.to_json().to_string()).unwrap();
    assert_eq!(again.to_json(), scene.to_json());
    assert_eq!(again.vehicle.bodies(), scene.vehicle.bodies());
    plan_and_check(scene, VehicleKind::Trailer, 1);
}

const CAR: &str = r#"{
  "vehicle": {"system": "SPEC", "parameters": {"l": 2.7}},
  "car": {"length": 4.5, "width": 1.8, "rear_overhang": 0.9},
  "start": [0, 0, 0, 0], "goal": [12, 3, 0, 0],
  "bounds": {"min": [-2, -4], "max": [20, 8]},
  "limits": {"phi_max": 0.6, "theta_max": 1.2},
  "obstacles": [{"ball": {"center": [8, 0], "radius": 1.0}}]
}"#;

fn car_scene(edit: (&str, &str)) -> Result<Scene, PlanError> {
    let text = CAR.replace("SPEC", &spec_path("kinematic-car.toml"));
    assert!(text.contains(edit.0), "{}", edit.0);
    Scene::from_json(&text.replace(edit.0, edit.1))
}

#[test]
fn the_car_from_its_spec_file_plans_with_the_wheelbase_of_the_scene() {
    let scene = car_scene(("", "")).unwrap();
    assert_eq!(scene.vehicle.kind(), VehicleKind::Car);
    assert!((scene.vehicle.scale() - 2.7).abs() < 1e-12);
    assert!((scene.car().wheelbase - 2.7).abs() < 1e-12);
    // The round trip keeps the vehicle.
    let again = Scene::from_json(&scene.to_json().to_string()).unwrap();
    assert_eq!(again.to_json(), scene.to_json());
    plan_and_check(scene, VehicleKind::Car, 1);
    // Without the parameter, no silent default: the spec's placeholder
    // wheelbase is refused, naming the parameter.
    let e = car_scene((r#", "parameters": {"l": 2.7}"#, "")).unwrap_err();
    assert!(
        matches!(
            field_of(&e),
            ("vehicle.parameters.l", SceneProblem::Required { .. })
        ),
        "{e}"
    );
}

/// A wheelbase or hitch length that no decimal of 12 digits is, given as
/// the footprint's wheelbase (the plain car, the built-in car, the car's
/// spec file) or as the parameter (the car's spec file, the trailer), is
/// the vehicle's scale exactly.
#[test]
fn wheelbases_of_every_digit_are_the_scale() {
    let spec = spec_path("kinematic-car.toml");
    for l in [std::f64::consts::SQRT_2, std::f64::consts::E, 1.0 / 3.0] {
        let with = |vehicle: &str, wheelbase: bool| {
            let mut text = CAR.replace(
                r#""vehicle": {"system": "SPEC", "parameters": {"l": 2.7}},"#,
                vehicle,
            );
            if wheelbase {
                text = text.replace(
                    r#""width": 1.8,"#,
                    &format!(r#""width": 1.8, "wheelbase": {l},"#),
                );
            }
            Scene::from_json(&text).unwrap()
        };
        let parameter = format!(r#""parameters": {{"l": {l}}}"#);
        let scenes = [
            with("", true),
            with(r#""vehicle": {"system": "kinematic-car"},"#, true),
            with(
                &format!(r#""vehicle": {{"system": "kinematic-car", {parameter}}},"#),
                false,
            ),
            with(
                &format!(r#""vehicle": {{"system": "kinematic-car", {parameter}}},"#),
                true,
            ),
            with(
                &format!(r#""vehicle": {{"system": "{spec}", {parameter}}},"#),
                false,
            ),
            with(
                &format!(r#""vehicle": {{"system": "{spec}", {parameter}}},"#),
                true,
            ),
        ];
        for scene in scenes {
            assert_eq!(scene.vehicle.scale(), l, "{}", scene.to_json());
            assert_eq!(scene.car().wheelbase, l);
            Planner::new(scene).unwrap();
        }
        let trailer = Vehicle::new("trailer", &[("d".into(), l)], body(), Some(body())).unwrap();
        assert_eq!(trailer.scale(), l);
    }
}

fn field_of(e: &PlanError) -> (&str, &SceneProblem) {
    match e {
        PlanError::Scene { field, problem } => (field, problem),
        other => panic!("not a scene field error: {other}"),
    }
}

#[test]
fn bad_vehicles_give_errors_that_name_the_field() {
    let unicycle = std::fs::read_to_string(spec_path("../scenes/unicycle-corridor.json")).unwrap();
    let bad = |from: &str, to: &str| {
        assert!(unicycle.contains(from), "{from}");
        Scene::from_json(&unicycle.replace(from, to)).unwrap_err()
    };
    let e = bad(r#""system": "unicycle""#, r#""system": "bicycle""#);
    assert!(matches!(
        field_of(&e),
        ("vehicle.system", SceneProblem::UnknownSystem { .. })
    ));
    assert!(e.to_string().contains("unknown system"), "{e}");
    // The SE(2) unicycle spec has no lie_form.
    let e = bad(
        r#""system": "unicycle""#,
        &format!(r#""system": "{}""#, spec_path("unicycle.toml")),
    );
    assert!(
        matches!(
            field_of(&e),
            ("vehicle.system", SceneProblem::NotChained { .. })
        ),
        "{e}"
    );
    assert!(e.to_string().contains("lie_form"), "{e}");
    // Brockett's fields are a Lie system themselves.
    let e = bad(
        r#""system": "unicycle""#,
        &format!(r#""system": "{}""#, spec_path("brockett.toml")),
    );
    assert!(
        matches!(
            field_of(&e),
            ("vehicle.system", SceneProblem::NotChained { .. })
        ),
        "{e}"
    );
    let e = bad(r#""system": "unicycle""#, r#""system": 3"#);
    assert!(
        matches!(
            field_of(&e),
            ("vehicle.system", SceneProblem::WrongType { .. })
        ),
        "{e}"
    );
    let e = bad(
        r#""system": "unicycle""#,
        r#""system": "unicycle", "wheels": 2"#,
    );
    assert_eq!(field_of(&e).0, "vehicle.wheels");
    let e = bad("[1.0, 1.0, 0.0]", "[1.0, 1.0, 0.0, 0.0]");
    assert!(
        matches!(
            field_of(&e),
            ("start", SceneProblem::Dimension { expected: 3, .. })
        ),
        "{e}"
    );
    let e = bad(
        r#""system": "unicycle""#,
        r#""system": "unicycle", "parameters": {"l": 2}"#,
    );
    assert_eq!(field_of(&e).0, "vehicle.parameters.l", "{e}");
    let e = bad(
        r#""system": "unicycle""#,
        r#""system": "unicycle", "trailer": {"length": 1, "width": 1, "rear_overhang": 0.1}"#,
    );
    assert_eq!(field_of(&e).0, "vehicle.trailer", "{e}");
    // The trailer without its footprint, and with one that is not valid.
    let e = bad(
        r#""system": "unicycle""#,
        r#""system": "trailer", "parameters": {"d": 2}"#,
    );
    assert!(
        matches!(field_of(&e), ("vehicle.trailer", SceneProblem::Missing)),
        "{e}"
    );
    let e = bad(
        r#""system": "unicycle""#,
        r#""system": "trailer", "trailer": {"length": 1, "width": 1, "rear_overhang": 1.5}"#,
    );
    assert!(
        matches!(
            field_of(&e),
            (
                "vehicle.trailer.rear_overhang",
                SceneProblem::RearOverhang { .. }
            )
        ),
        "{e}"
    );
    // No silent defaults: the built-in car without its wheelbase, the
    // trailer without its hitch length.
    let e = bad(r#""system": "unicycle""#, r#""system": "kinematic-car""#);
    assert!(
        matches!(
            field_of(&e),
            ("car.wheelbase", SceneProblem::Required { .. })
        ),
        "{e}"
    );
    assert!(e.to_string().contains("`l`"), "{e}");
    let e = bad(
        r#""system": "unicycle""#,
        r#""system": "trailer", "trailer": {"length": 1, "width": 1, "rear_overhang": 0.1}"#,
    );
    assert!(
        matches!(
            field_of(&e),
            ("vehicle.parameters.d", SceneProblem::Required { .. })
        ),
        "{e}"
    );
    // A wheelbase where it means nothing: the unicycle's, the trailer's.
    let e = bad(r#""width": 0.5,"#, r#""width": 0.5, "wheelbase": 0.4,"#);
    assert!(
        matches!(
            field_of(&e),
            ("car.wheelbase", SceneProblem::UnknownField { .. })
        ),
        "{e}"
    );
    let e = bad(
        r#""system": "unicycle""#,
        r#""system": "trailer", "parameters": {"d": 2}, "trailer": {"length": 1, "width": 1, "wheelbase": 0.5, "rear_overhang": 0.1}"#,
    );
    assert!(
        matches!(
            field_of(&e),
            (
                "vehicle.trailer.wheelbase",
                SceneProblem::UnknownField { .. }
            )
        ),
        "{e}"
    );
    // A wheelbase against the spec's.
    let e = car_scene((r#""width": 1.8,"#, r#""width": 1.8, "wheelbase": 2.5,"#)).unwrap_err();
    assert!(
        matches!(
            field_of(&e),
            ("car.wheelbase", SceneProblem::Wheelbase { .. })
        ),
        "{e}"
    );
    assert!(e.to_string().contains("2.7"), "{e}");
    let e = car_scene(("2.7}", "-1}")).unwrap_err();
    assert_eq!(field_of(&e).0, "vehicle.parameters.l", "{e}");
}

/// The kind comes from the spec's fields, not from the footprints given:
/// the trailer's spec file without the trailer's footprint, and the car's
/// with one, are refused naming `vehicle.trailer`.
#[test]
fn the_spec_file_tells_the_car_from_the_trailer() {
    let trailer = spec_path("trailer.toml");
    let car = spec_path("kinematic-car.toml");
    let d = [("d".to_string(), 2.0)];
    let l = [("l".to_string(), 2.0)];
    let v = Vehicle::new(&trailer, &d, body(), Some(body())).unwrap();
    assert_eq!(v.kind(), VehicleKind::Trailer);
    assert_eq!(v.bodies().len(), 2);
    let e = Vehicle::new(&trailer, &d, body(), None).unwrap_err();
    assert!(
        matches!(field_of(&e), ("vehicle.trailer", SceneProblem::Missing)),
        "{e}"
    );
    let v = Vehicle::new(&car, &l, body(), None).unwrap();
    assert_eq!(v.kind(), VehicleKind::Car);
    let e = Vehicle::new(&car, &l, body(), Some(body())).unwrap_err();
    assert!(
        matches!(
            field_of(&e),
            ("vehicle.trailer", SceneProblem::UnknownField { .. })
        ),
        "{e}"
    );
    // The same distribution, so the same chained form, but neither: the
    // tractor turns while driving (its heading's rate -sin(psi)/d).
    let spec = std::fs::read_to_string(&trailer).unwrap();
    let turning = spec.replace(
        r#""sin(psi)/d", "-sin(psi)/d"]"#,
        r#""sin(psi)/d", "-2*sin(psi)/d"]"#,
    );
    assert_ne!(turning, spec);
    let dir = std::env::temp_dir().join(format!("lie-vehicles-kind-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("turning.toml");
    std::fs::write(&path, turning).unwrap();
    let e = Vehicle::new(path.to_str().unwrap(), &d, body(), Some(body())).unwrap_err();
    std::fs::remove_dir_all(&dir).ok();
    assert!(
        matches!(
            field_of(&e),
            ("vehicle.system", SceneProblem::NotChained { .. })
        ),
        "{e}"
    );
    assert!(e.to_string().contains("hitch angle"), "{e}");
}

/// A spec whose lie_form is the chained form in verified coordinates that
/// are not a unicycle's (`y` shifted) is refused: the planner's map would
/// not be the spec's.
#[test]
fn a_chained_lie_form_in_other_coordinates_is_refused() {
    let spec = std::fs::read_to_string(spec_path("differential-drive.toml")).unwrap();
    let shifted = spec
        .replace(
            r#"coordinates = ["x", "tan(theta)", "y"]"#,
            r#"coordinates = ["x", "tan(theta)", "y + 1"]"#,
        )
        .replace(
            r#"inverse = ["z1", "z3", "atan(z2)"]"#,
            r#"inverse = ["z1", "z3 - 1", "atan(z2)"]"#,
        );
    assert_ne!(shifted, spec);
    let dir = std::env::temp_dir().join(format!("lie-vehicles-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("shifted.toml");
    std::fs::write(&path, shifted).unwrap();
    let body = CarGeometry {
        length: 0.6,
        width: 0.5,
        wheelbase: f64::NAN,
        rear_overhang: 0.3,
    };
    let e = Vehicle::new(path.to_str().unwrap(), &[], body, None).unwrap_err();
    std::fs::remove_dir_all(&dir).ok();
    assert!(
        matches!(
            field_of(&e),
            ("vehicle.system", SceneProblem::NotChained { .. })
        ),
        "{e}"
    );
    assert!(e.to_string().contains("x, tan(theta), y"), "{e}");
    // The spec as shipped is accepted.
    let v = Vehicle::new(&spec_path("differential-drive.toml"), &[], body, None).unwrap();
    assert_eq!(v.kind(), VehicleKind::Unicycle);
}

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/proptest-regressions/vehicles.txt"
        )))),
        ..ProptestConfig::default()
    }
}

fn body() -> CarGeometry {
    CarGeometry {
        length: 2.0,
        width: 1.6,
        wheelbase: f64::NAN,
        rear_overhang: 0.5,
    }
}

/// The planners of the three vehicles in free space, from a start of
/// each.
fn free_planners() -> Vec<Planner> {
    let v = [
        (r#""vehicle": {"system": "unicycle"}"#, "[0.5, -0.3, 0.2]"),
        (
            r#""vehicle": {"system": "trailer", "parameters": {"d": 2.5},
                "trailer": {"length": 3, "width": 1.6, "rear_overhang": 1}}"#,
            "[0.5, -0.3, 0.2, -0.1]",
        ),
        (
            r#""vehicle": {"system": "kinematic-car", "parameters": {"l": 2.7}}"#,
            "[0.5, -0.3, 0.2, -0.1]",
        ),
    ];
    v.iter()
        .map(|(vehicle, start)| {
            let scene = Scene::from_json(&format!(
                r#"{{{vehicle}, "car": {{"length": 2, "width": 1.6, "rear_overhang": 0.5}},
                    "start": {start}, "goal": {start},
                    "bounds": {{"min": [-50, -50], "max": [50, 50]}},
                    "limits": {{"phi_max": 1.2, "theta_max": 1.4}}}}"#
            ))
            .unwrap();
            Planner::new(scene).unwrap()
        })
        .collect()
}

proptest! {
    #![proptest_config(config(24))]

    /// The maps between physical and chained states are the specs'
    /// coordinates and invert each other, for every vehicle and scale.
    #[test]
    fn the_maps_are_the_specs_and_invert(
        x in prop::array::uniform4(-1.2..1.2f64),
        p in 0.5..5.0f64,
        kind in 0usize..3,
    ) {
        let (system, param, trailer) = [
            ("unicycle", None, None),
            ("trailer", Some("d"), Some(body())),
            ("kinematic-car", Some("l"), None),
        ][kind];
        let params: Vec<(String, f64)> = param.iter().map(|n| (n.to_string(), p)).collect();
        let v = Vehicle::new(system, &params, body(), trailer).unwrap();
        // The parameter given is the scale, to the bit.
        prop_assert_eq!(v.scale(), if param.is_some() { p } else { 1.0 });
        let x = VehicleState::new(&[4.0 * x[0], -3.0 * x[1], x[2], x[3]][..v.dim()]).unwrap();
        let Exact::Feedback(f) = v.dynamics().exact() else { panic!("a lie_form") };
        let z = v.to_chained(&x);
        let want = f.to_new(&x).unwrap();
        for (a, b) in z.iter().zip(&want) {
            prop_assert!((a - b).abs() <= 1e-12 * (1.0 + b.abs()), "{z:?} {want:?}");
        }
        let back = v.from_chained(&z);
        for (a, b) in back.iter().zip(&x) {
            prop_assert!((a - b).abs() <= 1e-12, "{back:?} {x:?}");
        }
    }

    /// Along the exact simulation of the trailer's spec under random
    /// chained controls, the tractor's reference point (the hitch, as
    /// [`Vehicle::poses`] puts it) moves along the tractor's heading
    /// `theta + psi` (central differences of the samples).
    #[test]
    fn the_hitch_moves_along_the_tractors_heading(
        b1 in prop::collection::vec(-1.0..1.0f64, 1..3),
        b2 in prop::collection::vec(-0.4..0.4f64, 1..3),
        d in 0.5..4.0f64,
    ) {
        let v = Vehicle::new("trailer", &[("d".into(), d)], body(), Some(body())).unwrap();
        let u = Controls::new(
            vec![ControlSegment::new(1.0, vec![Input::Poly(UPoly::new(b1)), Input::Poly(UPoly::new(b2))])],
            Some(InputKind::Chained),
        )
        .unwrap();
        let n = 2000;
        let sim = simulate(
            v.dynamics(),
            &[0.5, -0.3, 0.2, -0.1],
            &u,
            &SimOptions::new(Method::Exact).samples(n).unwrap(),
        )
        .unwrap();
        let hitch = |s: &[f64]| v.poses(&VehicleState::new(s).unwrap()).0[1];
        for w in sim.states.windows(3) {
            let (a, m, b) = (hitch(&w[0]), hitch(&w[1]), hitch(&w[2]));
            prop_assert!((m[2] - (w[1][2] + w[1][3])).abs() < 1e-15);
            let (vx, vy) = (b[0] - a[0], b[1] - a[1]);
            let speed = vx.hypot(vy);
            let across = vx * m[2].sin() - vy * m[2].cos();
            prop_assert!(
                across.abs() <= 1e-5 * speed + 1e-9,
                "the hitch moves across the heading: {across} of {speed}"
            );
        }
    }

    /// The planner's exact polynomial evaluation of the chained form in
    /// `R^n` (its endpoint) is the exact simulation through the vehicle's
    /// feedback, for random polynomial chained controls.
    #[test]
    fn local_paths_are_the_exact_solution(
        b1 in prop::collection::vec(-1.0..1.0f64, 2),
        b2 in prop::collection::vec(prop::array::uniform2(-0.3..0.3f64), 2),
        dur in prop::collection::vec(0.2..1.0f64, 2),
    ) {
        for planner in free_planners() {
            let segments = (0..2)
                .map(|k| ControlSegment::new(dur[k], vec![
                    Input::Poly(UPoly::new(vec![b1[k]])),
                    Input::Poly(UPoly::new(b2[k].to_vec())),
                ]))
                .collect();
            let u = Controls::new(segments, Some(InputKind::Chained)).unwrap();
            let end = planner.endpoint(&u).unwrap();
            let start = planner.scene().start;
            let sim = simulate(planner.vehicle().dynamics(), &start, &u, &SimOptions::new(Method::Exact)).unwrap();
            for (a, b) in end.iter().zip(sim.final_state()) {
                prop_assert!((a - b).abs() < 1e-9, "{:?}: {end:?} {:?}", planner.vehicle().kind(), sim.final_state());
            }
        }
    }
}
