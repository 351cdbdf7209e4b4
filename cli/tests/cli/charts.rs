//! `lie plan` across charts: the three-point turn's JSON has its legs (the
//! chart of each and its controls), re-checked in the scene; a path in the
//! scene's own chart is one leg with chart 0.

use super::{lie, scene};

fn segments(controls: &serde_json::Value) -> usize {
    controls["segments"].as_array().map_or(0, Vec::len)
}

#[test]
fn the_json_of_a_path_across_charts_has_its_legs() {
    let turn = scene("three-point-turn.json");
    // No time limit: the plan does not depend on the load.
    let (code, out, err) = lie(&[
        "plan",
        "--scene",
        &turn,
        "--json",
        "--recheck",
        "0.001",
        "--max-time",
        "none",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["found"], true, "{v}");
    let legs = v["legs"].as_array().unwrap();
    assert!((2..=4).contains(&legs.len()), "{}", v["legs"]);
    // The charts turn with the car, towards the goal's heading.
    let charts: Vec<f64> = legs.iter().map(|l| l["chart"].as_f64().unwrap()).collect();
    assert!(charts.windows(2).all(|w| w[1] > w[0] + 0.3), "{charts:?}");
    assert!(charts[charts.len() - 1] > 1.8, "{charts:?}");
    let n: usize = legs.iter().map(|l| segments(&l["controls"])).sum();
    assert!(n > 0);
    assert_eq!(segments(&v["controls"]), n);
    assert!(
        v["quality"]["cusps"].as_u64().unwrap() >= 2,
        "{}",
        v["quality"]
    );
    assert!(v["final_error"].as_f64().unwrap() < 1e-6);
    assert!(v["recheck"]["collision"].is_null(), "{}", v["recheck"]);
    assert!(v["recheck"]["poses"].as_u64().unwrap() > 1000);
    // The path ends at the goal, turned round.
    let last = v["path"].as_array().unwrap().last().unwrap().clone();
    assert!((last[2].as_f64().unwrap() - std::f64::consts::PI).abs() < 1e-6);
}

#[test]
fn a_path_in_the_scenes_own_chart_is_one_leg() {
    let parking = scene("parallel-parking.json");
    let (code, out, err) = lie(&["plan", "--scene", &parking, "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["found"], true);
    let legs = v["legs"].as_array().unwrap();
    assert_eq!(legs.len(), 1);
    assert_eq!(legs[0]["chart"], 0.0);
    assert_eq!(legs[0]["controls"], v["controls"]);
    // The text names the legs only across charts.
    let (_, text, _) = lie(&["plan", "--scene", &parking]);
    assert!(!text.contains("legs"), "{text}");
    let turn = scene("three-point-turn.json");
    let (_, text, _) = lie(&["plan", "--scene", &turn, "--max-time", "none"]);
    let n: usize = text
        .lines()
        .find(|l| l.contains(" legs, in the charts of the headings"))
        .and_then(|l| l.split_whitespace().next()?.parse().ok())
        .unwrap_or(0);
    assert!((2..=4).contains(&n), "{text}");
    // The driver's turn grows no tree: no explored box is printed.
    assert!(
        !text.contains("explored") && !text.contains("inf"),
        "{text}"
    );
}
