//! Structured fuzzing of the scene format: random scenes (valid-but-extreme
//! numbers, wrong types, unknown fields, huge or degenerate obstacles) give
//! `Ok` or a typed [`PlanError`](lie_systems::PlanError), never a panic.
//! `LIE_FUZZ_CASES` raises the number of cases (default 1000).

use lie_core::testing::fuzz;
use lie_systems::Scene;
use proptest::prelude::*;
use serde_json::{Value, json};

fn num() -> impl Strategy<Value = Value> {
    prop_oneof![
        4 => (-20.0f64..20.0).prop_map(|x| json!(x)),
        1 => prop::sample::select(vec![0.0, -1.0, 1e300, -1e300, 1e12, 1e13, 5e-324]).prop_map(|x| json!(x)),
        1 => Just(json!("x")),
        1 => Just(Value::Null),
    ]
}

fn pair() -> impl Strategy<Value = Value> {
    prop_oneof![
        6 => (num(), num()).prop_map(|(a, b)| json!([a, b])),
        1 => Just(json!([1.0])),
        1 => num(),
    ]
}

fn obstacle() -> impl Strategy<Value = Value> {
    prop_oneof![
        (pair(), pair(), num())
            .prop_map(|(c, h, a)| json!({"cuboid": {"center": c, "half_extents": h, "angle": a}})),
        (pair(), num()).prop_map(|(c, r)| json!({"ball": {"center": c, "radius": r}})),
        prop::collection::vec(pair(), 0..6).prop_map(|p| json!({"polygon": {"points": p}})),
        Just(json!({"ball": {}, "cuboid": {}})),
        Just(json!({"star": {}})),
    ]
}

fn scene() -> impl Strategy<Value = Value> {
    (
        (num(), num(), num(), num()),
        prop::collection::vec(num(), 4),
        prop::collection::vec(num(), 4),
        (pair(), pair()),
        (num(), num()),
        prop::collection::vec(obstacle(), 0..5),
    )
        .prop_map(|((l, w, wb, ro), s, g, (mn, mx), (pm, tm), obs)| {
            json!({
                "car": {"length": l, "width": w, "wheelbase": wb, "rear_overhang": ro},
                "start": s, "goal": g,
                "bounds": {"min": mn, "max": mx},
                "limits": {"phi_max": pm, "theta_max": tm},
                "obstacles": obs,
            })
        })
}

#[test]
fn scenes_parse_or_fail_cleanly() {
    fuzz(
        file!(),
        "scene",
        1000,
        (scene(), 0usize..400),
        |(doc, cut)| {
            let text = doc.to_string();
            if let Ok(s) = Scene::from_json(&text) {
                // A valid scene builds its collision world and outlines.
                let _ = s.world();
                prop_assert!(
                    s.outlines()
                        .iter()
                        .flatten()
                        .all(|(x, y)| x.is_finite() && y.is_finite())
                );
            }
            let cut = cut.min(text.len());
            if text.is_char_boundary(cut) {
                let _ = Scene::from_json(&text[..cut]);
            }
            Ok(())
        },
    );
}
