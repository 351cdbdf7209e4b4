//! End-to-end tests of the `lie` binary: the JSON contract of
//! `lie algebra`, spec files, error messages and exit codes, the demo.

use super::hostile::fails_with;
use super::lie;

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
    let dir = std::env::temp_dir().join(format!("lie-cli-demo-{}", std::process::id()));
    let (code, out, err) = lie(&["demo", "--out", dir.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.matches("... ok").count() >= 8, "{out}");
    assert!(!out.contains("failed"), "{out}");
    for f in ["rigid-body.svg", "kinematic-car.svg"] {
        assert!(dir.join(f).exists(), "{f}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

fn example(name: &str) -> String {
    format!("{}/../examples/{name}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn group_json_has_the_contract_fields() {
    let v = json(&["group", "rigid-body", "--coords", "second", "--json"]);
    let product = v["product"].as_array().unwrap();
    assert_eq!(product.len(), 4);
    // The paper's law c + c' - b a' (Section 4.1), derived.
    assert_eq!(product[2], "-x2*y1 + x3 + y3");
    assert_eq!(v["inverse"].as_array().unwrap().len(), 4);
    assert_eq!(v["adjoint"].as_array().unwrap().len(), 4);
    assert_eq!(v["right_trivialized"][3].as_array().unwrap().len(), 4);
    let v = json(&[
        "group",
        "heisenberg",
        "--coords",
        "second",
        "--order",
        "a3,a2,a1",
        "--json",
    ]);
    assert_eq!(v["order"], serde_json::json!(["a3", "a2", "a1"]));
}

#[test]
fn group_errors() {
    for (args, msg) in [
        (vec!["group", "sl2"], "numeric laws are available"),
        (
            vec![
                "group",
                "rigid-body",
                "--coords",
                "second",
                "--order",
                "a1,a1,a2,a3",
            ],
            "appears twice",
        ),
        (
            vec![
                "group",
                "rigid-body",
                "--coords",
                "second",
                "--order",
                "a1,a2,a3",
            ],
            "missing a4",
        ),
        (
            vec![
                "group",
                "rigid-body",
                "--coords",
                "second",
                "--order",
                "a1,a2,a3,b",
            ],
            "'b' is not a basis element",
        ),
        (
            vec!["group", "rigid-body", "--order", "a1,a2,a3,a4"],
            "--order only applies",
        ),
    ] {
        let (code, _, err) = lie(&args);
        assert_eq!(code, 1, "{args:?}");
        assert!(err.contains(msg), "{args:?}: {err}");
    }
}

#[test]
fn closure_of_the_paper_fields() {
    let v = json(&["closure", &example("rigid-body.toml"), "--json"]);
    assert_eq!(v["dim"], 4);
    assert_eq!(v["fields"][2], serde_json::json!(["0", "0", "2*x1 + 2*x2"]));
    assert_eq!(v["fields"][3], serde_json::json!(["0", "0", "2"]));
    assert_eq!(v["brackets"].as_array().unwrap().len(), 3);
    assert_eq!(v["step"], 3);
    let v = json(&["closure", &example("chained-form.toml"), "--json"]);
    assert_eq!(v["fields"][2], serde_json::json!(["0", "0", "-1", "0"]));
    let (code, _, err) = lie(&["closure", &example("not-closing.toml"), "--max-dim", "8"]);
    assert_eq!(code, 1);
    assert!(err.contains("do not close") && err.contains("[X"), "{err}");
}

#[test]
fn wei_norman_and_reduce() {
    let v = json(&["wei-norman", "rigid-body", "--inputs", "a1,a2", "--json"]);
    assert_eq!(v["order"], serde_json::json!(["a1", "a2", "a3", "a4"]));
    assert_eq!(v["equations"][3], "b2*v1^2/2 + b2*v1*v2");
    assert_eq!(v["quadratures"], true);
    let v = json(&[
        "wei-norman",
        "rigid-body",
        "--order",
        "a4,a3,a2,a1",
        "--inputs",
        "a1,a2",
        "--json",
    ]);
    assert_eq!(v["quadratures"], false);
    let v = json(&[
        "reduce",
        "kinematic-car",
        "--subgroup",
        "a4",
        "--inputs",
        "a1,a2",
        "--json",
    ]);
    assert_eq!(
        v["quotient_coordinates"],
        serde_json::json!(["y1", "y2", "y3"])
    );
    assert_eq!(v["subgroup_coordinates"], serde_json::json!(["z1"]));
    assert_eq!(v["quotient_system"][0], "-b1");
    assert_eq!(v["fundamental_fields"].as_array().unwrap().len(), 4);
    let (code, _, err) = lie(&["reduce", "rigid-body", "--subgroup", "a1,a2"]);
    assert_eq!(code, 1);
    assert!(err.contains("not a subalgebra"), "{err}");
    // ad(b) has the eigenvalue -2: no closed form, only the numeric RHS.
    let dir = std::env::temp_dir().join(format!("lie-cli-wn-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let spec = dir.join("aff2.toml");
    std::fs::write(
        &spec,
        "basis = [\"a\", \"b\"]\n[brackets]\n\"[a,b]\" = \"2*a\"\n",
    )
    .unwrap();
    let (code, _, err) = lie(&["wei-norman", spec.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(
        err.contains("numeric right-hand side") && err.contains("ad(b)"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn simulate_exact_and_direct_agree() {
    let controls = example("controls-rigid-body.json");
    let a = json(&[
        "simulate",
        "rigid-body",
        "--x0",
        "0.1,0.2,0.3",
        "--controls",
        &controls,
        "--json",
    ]);
    let b = json(&[
        "simulate",
        "rigid-body",
        "--x0",
        "0.1,0.2,0.3",
        "--controls",
        &controls,
        "--method",
        "direct",
        "--json",
    ]);
    let fa = a["final"].as_array().unwrap();
    let fb = b["final"].as_array().unwrap();
    for (x, y) in fa.iter().zip(fb) {
        assert!((x.as_f64().unwrap() - y.as_f64().unwrap()).abs() < 1e-9);
    }
    assert_eq!(a["t"].as_array().unwrap().len(), 101);
    assert_eq!(a["states"].as_array().unwrap().len(), 101);
}

#[test]
fn simulate_errors() {
    let car = example("controls-car.json");
    let (code, _, err) = lie(&[
        "simulate",
        "kinematic-car",
        "--x0",
        "0,0,1.7,0",
        "--controls",
        &car,
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("|theta| < pi/2"), "{err}");
    let (code, _, err) = lie(&["simulate", "brockett", "--x0", "0,0", "--controls", &car]);
    assert_eq!(code, 1);
    assert!(err.contains("expected the initial state"), "{err}");
    let (code, _, err) = lie(&["simulate", "car", "--x0", "0,0", "--controls", &car]);
    assert_eq!(code, 1);
    assert!(err.contains("unknown system"), "{err}");
    let (code, _, err) = lie(&[
        "simulate",
        "brockett",
        "--x0",
        "0,0,0",
        "--controls",
        "/no/such.json",
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("cannot read the controls file"), "{err}");
}

#[test]
fn simulate_writes_svg() {
    let dir = std::env::temp_dir().join(format!("lie-cli-svg-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("car.svg");
    let (code, _, err) = lie(&[
        "simulate",
        "kinematic-car",
        "--x0",
        "0,0,0,0",
        "--controls",
        &example("controls-car.json"),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        text.starts_with("<svg") && text.contains("<polyline"),
        "{}",
        &text[..200.min(text.len())]
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn steer_reaches_the_goal_exactly() {
    let v = json(&[
        "steer",
        "kinematic-car",
        "--from",
        "0,0,0,0",
        "--to",
        "1,0.5,0.2,0.1",
        "--wheelbase",
        "2.7",
        "--json",
    ]);
    assert!(v["error"].as_f64().unwrap() < 1e-10, "{v}");
    assert_eq!(v["controls"]["inputs"], "chained");
    let v = json(&[
        "steer",
        "rigid-body",
        "--from",
        "0,0,0",
        "--to",
        "0,0,1",
        "--bound",
        "0.5",
        "--json",
    ]);
    assert!(v["error"].as_f64().unwrap() < 1e-10, "{v}");
    let (code, out, err) = lie(&[
        "steer", "unicycle", "--from", "0,0,0", "--to", "1,1,1", "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v["error"].as_f64().unwrap() < 1e-13, "{v}");
    assert_eq!(
        v["controls"]["segments"].as_array().unwrap().len(),
        3,
        "{v}"
    );
    let (code, _, err) = lie(&["steer", "unicycle", "--from", "0,0", "--to", "1,1,1"]);
    assert_eq!(code, 1);
    assert!(err.contains("start"), "{err}");
    let (code, _, err) = lie(&[
        "steer",
        "kinematic-car",
        "--from",
        "0,0,0,0",
        "--to",
        "1,1,1.6,0",
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("|theta| < pi/2"), "{err}");
}

#[test]
fn bench_rows_have_the_contract_fields() {
    let v = json(&["bench", "--quick", "--json"]);
    let rows = v["rows"].as_array().unwrap();
    assert!(rows.len() >= 10);
    for r in rows {
        for f in [
            "task",
            "ours",
            "baseline",
            "unit",
            "ratio",
            "our_error",
            "baseline_error",
        ] {
            assert!(r.get(f).is_some(), "missing {f} in {r}");
        }
        assert!(
            r["ours"].as_f64().unwrap() > 0.0 && r["baseline"].as_f64().unwrap() > 0.0,
            "{r}"
        );
    }
    // The exact propagation is exact: its error is far below the baseline's.
    let prop = &rows[0];
    assert!(
        prop["our_error"].as_f64().unwrap() * 100.0 < prop["baseline_error"].as_f64().unwrap(),
        "{prop}"
    );
}

#[test]
fn wei_norman_closed_forms_beyond_nilpotent() {
    let v = json(&["wei-norman", "so3", "--json"]);
    assert_eq!(v["denominator"], "cos(v2)");
    assert!(
        v["equations"][2].as_str().unwrap().ends_with("/(cos(v2))"),
        "{v}"
    );
    let v = json(&["wei-norman", "se2", "--json"]);
    assert_eq!(v["equations"][1], "b2*cos(v1) - b3*sin(v1)");
    assert_eq!(v["quadratures"], true);
    let v = json(&["wei-norman", "sl2", "--json"]);
    assert_eq!(v["equations"][0], "b3*v1^2 + b2*v1 + b1");
}

#[test]
fn simulate_riccati_through_a_pole() {
    // x' = 1 + x^2 from 0: x = tan t, a pole at pi/2, finite again at t = 3.
    let controls = example("controls-riccati.json");
    let v = json(&[
        "simulate",
        "riccati",
        "--x0",
        "0",
        "--controls",
        &controls,
        "--samples",
        "4",
        "--json",
    ]);
    let x = v["final"][0].as_f64().unwrap();
    assert!((x - 3f64.tan()).abs() < 1e-12, "{v}");
    let (code, _, err) = lie(&[
        "simulate",
        "riccati",
        "--x0",
        "0",
        "--controls",
        &controls,
        "--method",
        "direct",
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("leaves the domain at t = 1.5707"), "{err}");
    assert!(err.contains("pole"), "{err}");
}

#[test]
fn steer_optimal_reports_cost_momentum_and_local_optimality() {
    let v = json(&[
        "steer",
        "brockett",
        "--from",
        "0,0,0",
        "--to",
        "1,0,0.5",
        "--optimal",
        "--horizon",
        "2",
        "--json",
    ]);
    assert!(v["error"].as_f64().unwrap() < 1e-10);
    // Dido: the arc over the chord 1 enclosing the area 1/4, cost L^2 / T.
    let cost = v["cost"].as_f64().unwrap();
    assert!(cost > 0.5 && cost <= v["baseline_cost"].as_f64().unwrap() * (1.0 + 1e-9));
    assert_eq!(v["momentum0"].as_array().unwrap().len(), 3);
    assert_eq!(v["local_optimality"], "verified");
    assert!(v["controls"]["segments"].is_array());
    let steer = ["steer", "rigid-body", "--from", "0,0,0", "--to", "1,0,0"];
    fails_with(
        &[&steer[..], &["--optimal", "--horizon", "0"]].concat(),
        "horizon",
    );
    let unicycle = [
        "steer",
        "unicycle",
        "--from",
        "0,0,0",
        "--to",
        "1,0,0",
        "--optimal",
    ];
    fails_with(&unicycle, "minimum-energy");
    fails_with(
        &[
            "steer",
            "kinematic-car",
            "--from",
            "0,0,0,0",
            "--to",
            "1,0.5,0.2,0",
            "--optimal",
            "--inputs",
            "physical",
        ],
        "--inputs physical does not apply",
    );
    // The cost of `--optimal` from `from` to `to`, reached to 1e-10.
    let cost = |system: &str, from: &str, to: &str, extra: &[&str]| {
        let mut args = vec![
            "steer",
            system,
            "--from",
            from,
            "--to",
            to,
            "--optimal",
            "--json",
        ];
        args.extend_from_slice(extra);
        let v = json(&args);
        assert!(v["error"].as_f64().unwrap() < 1e-10);
        v["cost"].as_f64().unwrap()
    };
    // Every start on every lift: never dearer than the default search,
    // and on this pair it reaches the cheaper minimum (8.665) that the
    // default search, stopping at its first local minimum (10.29), misses.
    let run = |extra: &[&str]| {
        cost(
            "rigid-body",
            "0.6003,-0.9361,0.4447",
            "0.3633,-0.3513,-0.1175",
            extra,
        )
    };
    let every = run(&["--exhaustive"]);
    assert!(every <= run(&[]) * (1.0 + 1e-9));
    assert!(every < 8.7, "{every}");
    // A usage error (exit status 2): --exhaustive needs --optimal.
    let (code, _, err) = lie(&[&steer[..], &["--exhaustive"]].concat());
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--optimal"), "{err}");
    // chained:4 from the atlas of extremals and without it: the same
    // minimum on this pair; --no-atlas needs --optimal too.
    let chained =
        |extra: &[&str]| cost("chained:4", "0.3,-0.7,0.2,0.9", "-0.4,0.5,-0.6,0.1", extra);
    let (charted, uncharted) = (chained(&[]), chained(&["--no-atlas"]));
    assert!(
        (charted - uncharted).abs() <= 1e-9 * uncharted,
        "{charted} vs {uncharted}"
    );
    let (code, _, err) = lie(&[&steer[..], &["--no-atlas"]].concat());
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--optimal"), "{err}");
}

#[test]
fn closure_of_elementary_fields() {
    let v = json(&["closure", &example("unicycle.toml"), "--json"]);
    assert_eq!(v["dim"], 3);
    assert_eq!(v["solvable"], true);
    assert_eq!(v["nilpotent"], false);
    assert_eq!(v["derived_series"], serde_json::json!([3, 2, 0]));
    assert_eq!(
        v["fields"][0],
        serde_json::json!(["cos(th)", "sin(th)", "0"])
    );
    let (code, _, err) = lie(&["closure", &example("kinematic-car.toml"), "--max-dim", "8"]);
    assert_eq!(code, 1);
    assert!(
        err.contains("do not close") && err.contains("the bracket [X"),
        "{err}"
    );
}

#[test]
fn controllability_json_has_the_contract_fields() {
    let car = example("kinematic-car.toml");
    let v = json(&["controllability", &car, "--json"]);
    assert_eq!(v["state"], serde_json::json!(["x", "y", "theta", "phi"]));
    assert_eq!(v["point"], serde_json::Value::Null);
    assert_eq!(v["growth_vector"], serde_json::Value::Null);
    assert_eq!(v["generic_growth_vector"], serde_json::json!([2, 3, 4]));
    assert_eq!(v["rank"], 4);
    assert_eq!(v["controllable"], true);
    assert_eq!(v["degree"], 3);
    let names: Vec<&str> = v["brackets"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["X1", "X2", "[X1,X2]", "[X1,[X1,X2]]"]);
    assert_eq!(v["brackets"][3]["field"][1], "1/(cos(phi)^2*cos(theta)^3)");
    let v = json(&[
        "controllability",
        &car,
        "--at",
        "0,0,0.5,-1/3",
        "--param",
        "l=2",
        "--json",
    ]);
    assert_eq!(v["point"], serde_json::json!([0.0, 0.0, 0.5, -1.0 / 3.0]));
    assert_eq!(v["growth_vector"], serde_json::json!([2, 3, 4]));
    let (code, out, _) = lie(&["controllability", &car]);
    assert_eq!(code, 0);
    assert!(out.contains("generic growth vector: (2, 3, 4)"), "{out}");
}

#[test]
fn controllability_errors_name_the_place() {
    let dir = std::env::temp_dir().join(format!("lie-cli-ctrl-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let write = |name: &str, body: &str| {
        let p = dir.join(name);
        std::fs::write(&p, body).unwrap();
        p.to_str().unwrap().to_string()
    };
    let flat = write(
        "flat.toml",
        "[system]\nstate = [\"x\", \"y\", \"z\"]\nfields = [[\"1\", \"0\", \"0\"], [\"0\", \"1\", \"0\"]]\n",
    );
    let v = json(&["controllability", &flat, "--at", "0,0,0", "--json"]);
    assert_eq!(v["rank"], 2);
    assert_eq!(v["controllable"], false);
    assert_eq!(v["growth_vector"], serde_json::json!([2]));
    let cases = [
        (
            "unknown.toml",
            "fields = [[\"log(x)\", \"0\"]]",
            "unknown.toml:3:13:",
            "unknown function",
        ),
        (
            "nonlinear.toml",
            "fields = [[\"sin(x*y)\", \"0\"]]",
            "nonlinear.toml:3:17:",
            "not linear",
        ),
        (
            "zero.toml",
            "fields = [[\"1/(x - x)\", \"0\"]]",
            "zero.toml:3:15:",
            "identically zero",
        ),
        (
            "param.toml",
            "parameters = [\"l\"]\nfields = [[\"1/l\", \"0\"]]",
            "param.toml:3:15:",
            "'l' has no value",
        ),
    ];
    for (name, body, place, msg) in cases {
        let path = write(name, &format!("[system]\nstate = [\"x\", \"y\"]\n{body}\n"));
        for cmd in ["closure", "controllability"] {
            let (code, out, err) = lie(&[cmd, &path]);
            assert_eq!(code, 1, "{cmd} {name}");
            assert!(out.is_empty());
            assert!(
                err.contains(place) && err.contains(msg),
                "{cmd} {name}: {err}"
            );
        }
    }
    let (code, _, err) = lie(&["controllability", &flat, "--at", "0,1"]);
    assert_eq!(code, 1);
    assert!(err.contains("--at has 2 coordinates"), "{err}");
    let (code, _, err) = lie(&["controllability", &flat, "--at", "0,x,1"]);
    assert_eq!(code, 1);
    assert!(err.contains("'x' is not a number"), "{err}");
}

/// A system the catalogue does not have, from its spec file through every
/// command: the trailer (derived feedback, Newton inverse).
#[test]
fn a_spec_system_through_every_command() {
    let trailer = example("systems/trailer.toml");
    let controls = example("systems/controls-trailer.json");
    let exact = json(&[
        "simulate",
        &trailer,
        "--x0",
        "0,0,0,0",
        "--controls",
        &controls,
        "--samples",
        "10",
        "--json",
    ]);
    let direct = json(&[
        "simulate",
        &trailer,
        "--x0",
        "0,0,0,0",
        "--controls",
        &controls,
        "--method",
        "direct",
        "--samples",
        "10",
        "--json",
    ]);
    assert_eq!(
        exact["state_names"],
        serde_json::json!(["x", "y", "theta", "psi"])
    );
    for (a, b) in exact["final"]
        .as_array()
        .unwrap()
        .iter()
        .zip(direct["final"].as_array().unwrap())
    {
        assert!(
            (a.as_f64().unwrap() - b.as_f64().unwrap()).abs() < 1e-8,
            "{exact} vs {direct}"
        );
    }
    let s = json(&[
        "steer",
        &trailer,
        "--from",
        "0,0,0,0",
        "--to",
        "1,0.4,0.2,-0.1",
        "--json",
    ]);
    assert!(s["error"].as_f64().unwrap() < 1e-8, "{s}");
    // A hitch twice as long: --param.
    let (code, out, err) = lie(&[
        "steer",
        &trailer,
        "--from",
        "0,0,0,0",
        "--to",
        "1,0.4,0.2,-0.1",
        "--param",
        "d=2",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with("trailer steered exactly"), "{out}");
    // Its algebra: the closure of the chained form (the lie_form fields).
    let g = json(&["wei-norman", &trailer, "--json"]);
    assert_eq!(g["order"].as_array().unwrap().len(), 4, "{g}");
    let (code, out, err) = lie(&["reduce", &trailer, "--subgroup", "X4"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("X4"), "{out}");
    let (code, _, err) = lie(&["group", &trailer, "--coords", "second"]);
    assert_eq!(code, 0, "{err}");
    let car = example("systems/kinematic-car.toml");
    let v = json(&[
        "simulate",
        &car,
        "--x0",
        "0,0,0.1,0",
        "--controls",
        &example("controls-car.json"),
        "--param",
        "l=2.7",
        "--json",
    ]);
    let w = json(&[
        "simulate",
        "kinematic-car",
        "--wheelbase",
        "2.7",
        "--x0",
        "0,0,0.1,0",
        "--controls",
        &example("controls-car.json"),
        "--json",
    ]);
    for (a, b) in v["final"]
        .as_array()
        .unwrap()
        .iter()
        .zip(w["final"].as_array().unwrap())
    {
        assert!(
            (a.as_f64().unwrap() - b.as_f64().unwrap()).abs() < 1e-10,
            "{v} vs {w}"
        );
    }
}

#[test]
fn spec_system_errors() {
    let nc = example("not-closing.toml");
    let dir = std::env::temp_dir().join(format!("lie-cli-spec-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let u = dir.join("u.json");
    std::fs::write(&u, r#"{"segments": [{"duration": 1.0, "u": [1.0, 0.5]}]}"#).unwrap();
    let u = u.display().to_string();
    let (code, _, err) = lie(&["simulate", &nc, "--x0", "1,1", "--controls", &u]);
    assert_eq!(code, 1);
    assert!(err.contains("use --method direct"), "{err}");
    let (code, _, err) = lie(&[
        "simulate",
        &nc,
        "--x0",
        "1,1",
        "--controls",
        &u,
        "--method",
        "direct",
    ]);
    assert_eq!(code, 0, "{err}");
    let trailer = example("systems/trailer.toml");
    let cases: [(&[&str], &str); 5] = [
        (&["--x0", "0,0,0"], "length 4"),
        (&["--x0", "0,0,2,0"], "outside the domain"),
        (
            &["--x0", "0,0,0,0", "--param", "q=1"],
            "'q' is not a parameter",
        ),
        (
            &["--x0", "0,0,0,0", "--param", "d=x"],
            "'x' is not a number",
        ),
        (&["--x0", "0,0,0,0", "--param", "d"], "NAME=VALUE"),
    ];
    for (extra, msg) in cases {
        let mut args = vec!["simulate", trailer.as_str(), "--controls", &u];
        args.extend_from_slice(extra);
        let (code, _, err) = lie(&args);
        assert_eq!(code, 1, "{args:?}");
        assert!(err.contains(msg), "{args:?}: {err}");
    }
    let (code, _, err) = lie(&["steer", &nc, "--from", "0,0", "--to", "1,1"]);
    assert_eq!(code, 1);
    assert!(err.contains("exact steering is not available"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn plan_reports_the_path_quality_the_time_limit_and_bad_options() {
    let scene = example("scenes/bay-parking.json");
    let v = json(&["plan", "kinematic-car", "--scene", &scene, "--json"]);
    assert_eq!(v["found"], true, "{}", v["stats"]);
    assert_eq!(v["time_limit_hit"], false);
    let q = &v["quality"];
    assert!(
        q["cost"].as_f64().unwrap() <= v["first_cost"].as_f64().unwrap(),
        "{v}"
    );
    assert_eq!(q["rolling_turns"], 0);
    assert!(v["certified_steering_rate"].as_f64().unwrap() <= 2.0 + 1e-6);
    let (code, out, err) = lie(&[
        "plan",
        "kinematic-car",
        "--scene",
        &scene,
        "--objective",
        "length",
        "--cusp-penalty",
        "3",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("gear changes") && out.contains("certified"),
        "{out}"
    );
    // The time limit hit before a path is found is named.
    let (code, out, err) = lie(&[
        "plan",
        "kinematic-car",
        "--scene",
        &scene,
        "--max-time",
        "0",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("time limit of 0 s was hit"), "{out}");
    let v = json(&[
        "plan",
        "kinematic-car",
        "--scene",
        &scene,
        "--max-time",
        "0",
        "--json",
    ]);
    assert_eq!(
        (v["found"].clone(), v["time_limit_hit"].clone()),
        (false.into(), true.into())
    );
    for (args, want) in [
        (
            &["--objective", "fastest"][..],
            "unknown objective 'fastest' (known: balanced",
        ),
        (
            &["--standstill", "sometimes"][..],
            "known: anywhere, stops, never",
        ),
        (
            &["--max-steering-rate", "fast"][..],
            "expects a number of rad/m or 'none'",
        ),
        (
            &["--max-steering-rate=-1"][..],
            "steering rate bound must be positive",
        ),
        (&["--max-time=-1"][..], "--max-time expects seconds"),
        (&["--cusp-penalty=-2"][..], "cusp_penalty must be >= 0"),
        (
            &["--lattice-expansions", "10000001"][..],
            "use a smaller --lattice-expansions",
        ),
    ] {
        let mut a = vec!["plan", "kinematic-car", "--scene", &scene];
        a.extend_from_slice(args);
        let (code, _, err) = lie(&a);
        assert_ne!(code, 0, "{args:?}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
}

#[test]
fn steer_in_physical_inputs_reaches_the_goal_when_re_simulated_directly() {
    let dir = std::env::temp_dir().join(format!("lie-steer-physical-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let trailer = example("systems/trailer.toml");
    for (k, system) in ["kinematic-car", trailer.as_str()].into_iter().enumerate() {
        let to = [1.0, 0.5, 0.2, 0.1];
        let v = json(&[
            "steer",
            system,
            "--from",
            "0,0,0,0",
            "--to",
            "1,0.5,0.2,0.1",
            "--inputs",
            "physical",
            "--json",
        ]);
        assert_eq!(v["controls"]["inputs"], "physical", "{v}");
        assert!(v["direct"]["error"].as_f64().unwrap() < 1e-9, "{v}");
        // The document, simulated directly by `lie simulate`, reaches the goal.
        let file = dir.join(format!("controls-{k}.json"));
        std::fs::write(&file, v["controls"].to_string()).unwrap();
        let s = json(&[
            "simulate",
            system,
            "--x0",
            "0,0,0,0",
            "--controls",
            file.to_str().unwrap(),
            "--method",
            "direct",
            "--json",
        ]);
        let reached = s["final"].as_array().unwrap();
        for (a, b) in reached.iter().zip(to) {
            assert!((a.as_f64().unwrap() - b).abs() < 1e-9, "{s}");
        }
    }
    let (code, out, err) = lie(&[
        "steer",
        "kinematic-car",
        "--from",
        "0,0,0,0",
        "--to",
        "1,0.5,0.2,0.1",
        "--wheelbase",
        "2.7",
        "--inputs",
        "physical",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("physical controls re-simulated directly")
            && out.contains("\"inputs\":\"physical\""),
        "{out}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn steer_without_an_exact_method_names_the_reason() {
    let dir = std::env::temp_dir().join(format!("lie-steer-reason-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cases = [
        (
            "[system]\nstate = [\"x\"]\nfields = [[\"1\"], [\"x^3\"]]\n",
            "do not close within dimension 64",
        ),
        (
            "[system]\nstate = [\"x\"]\nfields = [[\"1\"], [\"x\"]]\n",
            "not nilpotent",
        ),
        (
            "[system]\nstate = [\"x\"]\nfields = [[\"1\"], [\"tan(x)\"]]\n",
            "not polynomial",
        ),
    ];
    for (k, (text, reason)) in cases.into_iter().enumerate() {
        let file = dir.join(format!("s{k}.toml"));
        std::fs::write(&file, text).unwrap();
        let (code, _, err) = lie(&["steer", file.to_str().unwrap(), "--from", "0", "--to", "1"]);
        assert_eq!(code, 1);
        assert!(
            err.contains(reason) && err.contains("no [lie_form]"),
            "{err}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}
