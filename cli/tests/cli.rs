//! End-to-end tests of the `lie` binary: the JSON contract of
//! `lie algebra`, spec files, error messages and exit codes, the demo.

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

fn json(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = lie(args);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).expect("valid JSON")
}

#[test]
fn algebra_json_has_the_contract_fields() {
    let v = json(&["algebra", "rigid-body", "--json"]);
    assert_eq!(v["dim"], 4);
    assert_eq!(v["basis"], serde_json::json!(["a1", "a2", "a3", "a4"]));
    let brackets = v["brackets"].as_array().unwrap();
    assert_eq!(brackets.len(), 3);
    assert_eq!(
        brackets[2],
        serde_json::json!({"left": "a2", "right": "a3", "value": "a4"})
    );
    assert_eq!(v["nilpotent"], true);
    assert_eq!(v["solvable"], true);
    assert_eq!(v["step"], 3);
    assert_eq!(v["center"], serde_json::json!(["a4"]));
    assert_eq!(v["derived_series"], serde_json::json!([4, 2, 0]));
    assert_eq!(v["lower_central_series"], serde_json::json!([4, 2, 1, 0]));
}

#[test]
fn non_nilpotent_step_is_null() {
    let v = json(&["algebra", "sl2", "--json"]);
    assert_eq!(v["step"], serde_json::Value::Null);
    assert_eq!(v["nilpotent"], false);
    assert_eq!(v["solvable"], false);
    assert_eq!(v["center"], serde_json::json!([]));
    let v = json(&["algebra", "free-nilpotent:2,5", "--json"]);
    assert_eq!(v["dim"], 14);
    assert_eq!(
        v["lower_central_series"],
        serde_json::json!([14, 12, 11, 9, 6, 0])
    );
}

#[test]
fn spec_files_and_their_errors() {
    let dir = std::env::temp_dir().join(format!("lie-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("h.toml");
    std::fs::write(
        &good,
        "basis = [\"p\", \"q\", \"z\"]\n[brackets]\n\"[p,q]\" = \"z\"\n",
    )
    .unwrap();
    let v = json(&["algebra", good.to_str().unwrap(), "--json"]);
    assert_eq!(v["step"], 2);
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        "basis = [\"p\", \"q\"]\n[brackets]\n\"[p,q]\" = \"p +* q\"\n",
    )
    .unwrap();
    let (code, out, err) = lie(&["algebra", bad.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(out.is_empty());
    assert!(
        err.contains("bad.toml:3:15:") && err.contains("in [p,q]"),
        "{err}"
    );
    let (code, _, err) = lie(&["algebra", "/no/such/file.toml"]);
    assert_eq!(code, 1);
    assert!(
        err.contains("unknown algebra '/no/such/file.toml'"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_catalogue_parameters() {
    for (arg, msg) in [
        ("chained:2", "N >= 3"),
        ("free-nilpotent:0,3", "at least one generator"),
        ("free-nilpotent:2", "comma-separated"),
        ("nonsense", "unknown algebra"),
    ] {
        let (code, _, err) = lie(&["algebra", arg]);
        assert_eq!(code, 1, "{arg}");
        assert!(err.contains(msg), "{arg}: {err}");
        assert!(!err.contains("panicked"), "{arg}: {err}");
    }
}

#[test]
fn human_output_names_the_structure() {
    let (code, out, _) = lie(&["algebra", "heisenberg"]);
    assert_eq!(code, 0);
    assert!(out.contains("[a1,a2] = a3"), "{out}");
    assert!(out.contains("nilpotent: yes (step 2)"), "{out}");
}

#[test]
fn demo_runs_and_checks() {
    let (code, out, err) = lie(&["demo"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.matches("... ok").count() >= 8, "{out}");
    assert!(!out.contains("failed"), "{out}");
}
