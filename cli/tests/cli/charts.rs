//! `lie plan` across charts: the three-point turn's JSON has its legs (the
//! chart of each and its controls), re-checked in the scene; a path in the
//! scene's own chart is one leg with chart 0.

use std::process::Command;

fn lie(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_lie"))
        .args(args)
        .output()
        .expect("the lie binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn scene(name: &str) -> String {
    format!("{}/../examples/scenes/{name}", env!("CARGO_MANIFEST_DIR"))
}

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
    assert_eq!(legs.len(), 2, "{}", v["legs"]);
    let charts: Vec<f64> = legs.iter().map(|l| l["chart"].as_f64().unwrap()).collect();
    assert!(charts[0] > 0.3 && charts[1] > charts[0] + 0.8, "{charts:?}");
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
    assert!(
        text.contains("2 legs, in the charts of the headings"),
        "{text}"
    );
}
