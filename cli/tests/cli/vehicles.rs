//! `lie plan` for other vehicles: the scene's `vehicle` field, the
//! `SYSTEM` argument that overrides it, and the errors that name the field.

use super::{lie, scene};

#[test]
fn the_scene_names_the_vehicle_and_the_argument_overrides_it() {
    let corridor = scene("unicycle-corridor.json");
    let (code, out, err) = lie(&["plan", "--scene", &corridor, "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["found"], true, "{v}");
    assert!(v["final_error"].as_f64().unwrap() < 1e-6);
    // The unicycle's states have 3 coordinates.
    assert_eq!(v["waypoints"][0].as_array().unwrap().len(), 3);
    // The same, named on the command line.
    let (code, out, err) = lie(&["plan", "unicycle", "--scene", &corridor]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("path found"), "{out}");
    // Overridden by a system the scene does not fit: the field is named.
    let (code, _, err) = lie(&["plan", "kinematic-car", "--scene", &corridor]);
    assert_eq!(code, 1);
    assert!(
        err.contains("with the system kinematic-car") && err.contains("`car.wheelbase`: missing"),
        "{err}"
    );
    let (code, _, err) = lie(&["plan", "bicycle", "--scene", &corridor]);
    assert_eq!(code, 1);
    assert!(
        err.contains("vehicle.system") && err.contains("unknown system"),
        "{err}"
    );
    // A car scene with the unicycle: the unicycle has no wheelbase.
    let parking = scene("parallel-parking.json");
    let (code, _, err) = lie(&["plan", "unicycle", "--scene", &parking]);
    assert_eq!(code, 1);
    assert!(
        err.contains("`car.wheelbase`") && err.contains("unknown field"),
        "{err}"
    );
}

/// A relative spec path in a scene is relative to the scene file's
/// directory, not to the working directory.
#[test]
fn a_relative_spec_path_is_the_scenes_neighbour() {
    let dir = std::env::temp_dir().join(format!("lie-cli-vehicles-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let spec = format!(
        "{}/../examples/systems/differential-drive.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::copy(&spec, dir.join("drive.toml")).unwrap();
    let corridor = std::fs::read_to_string(scene("unicycle-corridor.json")).unwrap();
    let text = corridor.replace(r#""system": "unicycle""#, r#""system": "drive.toml""#);
    assert_ne!(text, corridor);
    let path = dir.join("corridor.json");
    std::fs::write(&path, text).unwrap();
    let (code, out, err) = lie(&["plan", "--scene", path.to_str().unwrap(), "--json"]);
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["found"], true, "{v}");
}
