//! Hostile but fair input to the `lie` binary: each case ends with exit
//! status 1 and a message that names what is wrong (never "panicked",
//! never a signal), or with a right answer, in bounded time. The inputs are
//! small: they trip the limits at once rather than run long.

use std::path::PathBuf;
use std::process::Command;
use std::time::{Duration, Instant};

/// Runs `lie` and returns (exit status, stdout, stderr); a signal is a
/// failure, and every run must end within 60 s.
fn lie(args: &[&str]) -> (i32, String, String) {
    let t0 = Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_lie"))
        .args(args)
        .output()
        .expect("the lie binary runs");
    assert!(
        t0.elapsed() < Duration::from_secs(60),
        "{args:?} ran too long"
    );
    let code = out
        .status
        .code()
        .unwrap_or_else(|| panic!("{args:?} died by a signal"));
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    (code, String::from_utf8_lossy(&out.stdout).into_owned(), err)
}

/// A clean error: exit status 1 and a message containing `needle`.
pub(crate) fn fails_with(args: &[&str], needle: &str) {
    let (code, _, err) = lie(args);
    assert_eq!(code, 1, "{args:?}: {err}");
    assert!(
        err.contains(needle),
        "{args:?}: expected '{needle}' in: {err}"
    );
}

fn file(name: &str, text: &str) -> String {
    let dir: PathBuf = std::env::temp_dir().join(format!("lie-hostile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

fn controls(segments: &str) -> String {
    format!(r#"{{"segments": [{segments}]}}"#)
}

#[test]
fn steering_beyond_floating_point_is_an_error() {
    fails_with(
        &["steer", "brockett", "--from", "0,0,0", "--to", "0,0,1e300"],
        "steer",
    );
    fails_with(
        &[
            "steer",
            "brockett",
            "--from",
            "0,0,0",
            "--to",
            "0.5,-0.3,0.8",
            "--bound",
            "1e-300",
        ],
        "--bound",
    );
    // Found by the numeric-argument fuzzer: a goal of 1e241 once made the
    // Newton step's SVD spin on a non-finite Jacobian for minutes.
    fails_with(
        &[
            "steer",
            "rigid-body",
            "--from",
            "37,2,-4.4e-60",
            "--to",
            "528,1.05e241,1.8e135",
        ],
        "did not converge",
    );
}

#[test]
fn steering_near_the_domain_edge_is_an_error_not_a_miss() {
    // theta = pi/2 - 3e-16: the chained coordinate tan(theta) is 3e15.
    fails_with(
        &[
            "steer",
            "kinematic-car",
            "--from",
            "0,0,0,0",
            "--to",
            "1,1,1.5707963267948963,0",
        ],
        "steering",
    );
}

#[test]
fn huge_angles_steer_modulo_two_pi() {
    let (code, out, err) = lie(&[
        "steer",
        "rigid-body",
        "--from",
        "0,0,0",
        "--to",
        "0,0,1e10",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v["error"].as_f64().unwrap() < 1e-9, "{v}");
    let theta = v["final"][2].as_f64().unwrap();
    let goal = 1e10f64.rem_euclid(2.0 * std::f64::consts::PI);
    let d = (theta - goal).rem_euclid(2.0 * std::f64::consts::PI);
    assert!(
        d.min(2.0 * std::f64::consts::PI - d) < 1e-9,
        "{theta} vs {goal}"
    );
}

#[test]
fn the_riccati_exact_method_is_right_over_long_times() {
    // Over 4 s it once printed inf, over 3 s it was off by 1.7e-4.
    for t in [3, 4] {
        let c = file(
            &format!("riccati{t}.json"),
            &controls(&format!(r#"{{"duration": {t}, "u": [1, 10, 0]}}"#)),
        );
        let (code, out, err) = lie(&[
            "simulate",
            "riccati",
            "--x0",
            "0",
            "--controls",
            &c,
            "--json",
        ]);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        let x = v["final"][0].as_f64().expect("a number, not null");
        let exact = 0.1 * ((10.0 * f64::from(t)).exp() - 1.0);
        assert!((x - exact).abs() / exact < 1e-12, "{x} vs {exact}");
    }
}

#[test]
fn the_riccati_pole_is_the_string_inf_in_json_never_null() {
    // x' = x^2 from x = 1: x = 1 / (1 - t), the pole at the sample t = 1.
    let c = file("pole.json", &controls(r#"{"duration": 2, "u": [0, 0, 1]}"#));
    let (code, out, err) = lie(&[
        "simulate",
        "riccati",
        "--x0",
        "1",
        "--controls",
        &c,
        "--samples",
        "2",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(!out.contains("null"), "{out}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["states"][1][0], "inf", "{v}");
    assert_eq!(v["states"][2][0].as_f64(), Some(-1.0), "{v}");
    assert_eq!(v["final"][0].as_f64(), Some(-1.0), "{v}");
}

#[test]
fn overflow_is_an_error_naming_the_segment() {
    let c = file(
        "huge.json",
        &controls(r#"{"duration": 1, "u": [1, 0]}, {"duration": 1, "u": [1e200, 1e200]}"#),
    );
    fails_with(
        &["simulate", "brockett", "--x0", "0,0,0", "--controls", &c],
        "segment 2",
    );
    let c = file(
        "long.json",
        &controls(r#"{"duration": 1e308, "u": [1, 0]}, {"duration": 1e308, "u": [1, 0]}"#),
    );
    fails_with(
        &["simulate", "brockett", "--x0", "0,0,0", "--controls", &c],
        "segment 2",
    );
    let c = file(
        "unicycle.json",
        &controls(r#"{"duration": 1, "u": [1e155, 1]}"#),
    );
    let (code, out, err) = lie(&[
        "simulate",
        "unicycle",
        "--x0",
        "1e155,1e155,0",
        "--controls",
        &c,
        "--json",
    ]);
    if code == 0 {
        assert!(!out.contains("null"), "{out}");
    } else {
        assert_eq!(code, 1, "{err}");
    }
}

#[test]
fn sample_counts_are_limited_before_the_work() {
    let c = file("one.json", &controls(r#"{"duration": 1, "u": [1, 0]}"#));
    for n in ["1000000000", "18446744073709551615"] {
        fails_with(
            &[
                "simulate",
                "brockett",
                "--x0",
                "0,0,0",
                "--controls",
                &c,
                "--samples",
                n,
            ],
            "--samples",
        );
    }
}

#[test]
fn controls_documents_are_limited_in_size() {
    let text = format!(
        "{}{}",
        " ".repeat(1 << 26),
        controls(r#"{"duration": 1, "u": [1, 0]}"#)
    );
    let c = file("big.json", &text);
    fails_with(
        &["simulate", "brockett", "--x0", "0,0,0", "--controls", &c],
        "split the controls",
    );
}

#[test]
fn expressions_nested_too_deep_or_with_huge_exponents_are_errors() {
    let deep = format!("{}a3{}", "(".repeat(100_000), ")".repeat(100_000));
    let spec = format!(
        "name = \"deep\"\nbasis = [\"a1\", \"a2\", \"a3\"]\n[brackets]\n\"[a1,a2]\" = \"{deep}\"\n"
    );
    fails_with(&["algebra", &file("deep.toml", &spec)], "nesting");
    let spec = "name = \"pow\"\nbasis = [\"a1\", \"a2\", \"a3\"]\n[brackets]\n\"[a1,a2]\" = \"(((a3^1000)^1000)^1000)^5\"\n";
    fails_with(&["algebra", &file("pow.toml", spec)], "too large");
}

#[test]
fn far_obstacles_are_rejected_by_name() {
    let scene = r#"{"car": {"length": 4.5, "width": 1.8, "wheelbase": 2.7, "rear_overhang": 0.9},
      "start": [11.0, 3.7, 0.0, 0.0], "goal": [5.85, 1.1, 0.0, 0.0],
      "bounds": {"min": [-2.0, 0.0], "max": [20.0, 7.5]},
      "limits": {"phi_max": 0.6, "theta_max": 1.2},
      "obstacles": [{"ball": {"center": [1e300, 1e300], "radius": 1.0}}]}"#;
    fails_with(
        &[
            "plan",
            "kinematic-car",
            "--scene",
            &file("scene.json", scene),
        ],
        "obstacles[0].ball.center",
    );
    let ok = scene.replace(
        "[1e300, 1e300], \"radius\": 1.0",
        "[15.0, 6.5], \"radius\": 0.3",
    );
    fails_with(
        &[
            "plan",
            "kinematic-car",
            "--scene",
            &file("scene2.json", &ok),
            "--max-iterations",
            "100000000000",
        ],
        "iterations",
    );
}

#[test]
fn exact_derivations_beyond_their_limits_are_errors() {
    fails_with(&["group", "chained:30"], "limit");
    let zeros = ["0"; 24].join(",");
    let goal = ["0.1"; 24].join(",");
    fails_with(
        &["steer", "chained:24", "--from", &zeros, "--to", &goal],
        "limit",
    );
    // Degree 200 controls on chained:10: beyond the compiled closed form's
    // degree, propagated by polynomial quadratures; degree 5000 on both
    // inputs is beyond their work limit.
    let x0 = ["0"; 10].join(",");
    let of_degree = |d: usize| {
        let poly = format!("{{\"poly\": [{}]}}", vec!["0.01"; d + 1].join(","));
        file(
            &format!("deg{d}.json"),
            &controls(&format!(r#"{{"duration": 1, "u": [{poly}, {poly}]}}"#)),
        )
    };
    let c = of_degree(200);
    let (code, out, err) = lie(&["simulate", "chained:10", "--x0", &x0, "--controls", &c]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("x(T)"), "{out}");
    let c = of_degree(5000);
    fails_with(
        &["simulate", "chained:10", "--x0", &x0, "--controls", &c],
        "--method direct",
    );
    // A flag to depth 2^32: it stops where it is complete (the car, at
    // depth 3), and where it cannot be (two translations of R^3) it is
    // refused by its bracket count before any work; the numeric-argument
    // fuzzer found it running on.
    let car = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/kinematic-car.toml"
    );
    let (code, out, err) = lie(&[
        "controllability",
        car,
        "--at",
        "0,0,0,0",
        "--depth",
        "4294967296",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("controllable"), "{out}");
    let planar = file(
        "planar.toml",
        "name = \"planar\"\n[system]\nstate = [\"x\", \"y\", \"z\"]\nfields = [[\"1\", \"0\", \"0\"], [\"0\", \"1\", \"0\"]]\n",
    );
    fails_with(
        &[
            "controllability",
            &planar,
            "--at",
            "0,0,0",
            "--depth",
            "4294967296",
        ],
        "--depth",
    );
}

#[test]
fn large_algebras_are_analysed_at_the_cost_of_their_entries() {
    // An abelian spec of dimension 2000 (every bracket zero) and
    // chained:400: the analysis, the reduction and the Wei-Norman system
    // answer (in about a second in a debug build); the dense matrices of
    // `lie group` are refused by their entry count before they are built.
    let basis: Vec<String> = (1..=2000).map(|i| format!("\"a{i}\"")).collect();
    let spec = file(
        "abelian-2000.toml",
        &format!("name = \"ab\"\nbasis = [{}]\n", basis.join(", ")),
    );
    let (code, out, err) = lie(&["algebra", &spec]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("dimension 2000"), "{}", &out[..200]);
    let (code, out, err) = lie(&["reduce", &spec, "--subgroup", "a1"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("y1999' = -b2000") && out.contains("z1' = -b1"),
        "{err}"
    );
    let (code, out, err) = lie(&["wei-norman", &spec]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("v2000' = b2000"), "{err}");
    fails_with(&["group", &spec], "3 n^2 = 12000000 entries");
    let (code, out, err) = lie(&["algebra", "chained:400"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("dimension 400"), "{}", &out[..200]);
    let (code, _, err) = lie(&["wei-norman", "chained:60", "--json"]);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn large_simulations_huge_controls_and_many_segments_are_clean_errors() {
    // chained:20 and chained:24 simulations: the exact group law's limit,
    // before any work (they once aborted on memory), with what to do at
    // the command line; the direct method needs only the fields, and runs
    // (it once stopped on the exact group law's limit too).
    let c = file("c20.json", &controls(r#"{"duration": 1, "u": [1, 0.2]}"#));
    for n in [20, 24] {
        let x0 = vec!["0"; n].join(",");
        let system = format!("chained:{n}");
        let exact = ["simulate", &system, "--x0", &x0, "--controls", &c];
        fails_with(&exact, "limit of 50000000");
        fails_with(&exact, "use --method direct");
        let direct = [&exact[..], &["--method", "direct", "--json"]].concat();
        let (code, out, err) = lie(&direct);
        assert_eq!(code, 0, "{err}");
        assert!(out.contains("\"final\": ["), "{out}");
        // Its own inputs are the chained ones: asked for by flag or by the
        // document, the same run.
        let (code, _, err) = lie(&exact);
        assert_eq!(code, 1, "{err}");
        assert!(!err.contains("lie_form"), "{err}");
        let flagged = [&direct[..], &["--inputs", "chained"]].concat();
        let (code, out_flag, err) = lie(&flagged);
        assert_eq!((code, &out_flag), (0, &out), "{err}");
        let doc = file(
            "c20-chained.json",
            r#"{"inputs": "chained", "segments": [{"duration": 1, "u": [1, 0.2]}]}"#,
        );
        let by_doc = [
            "simulate",
            &system,
            "--x0",
            &x0,
            "--controls",
            &doc,
            "--method",
            "direct",
            "--json",
        ];
        let (code, out_doc, err) = lie(&by_doc);
        assert_eq!((code, &out_doc), (0, &out), "{err}");
    }
    // Controls of size 1e300: the overflow is named with its time.
    let c = file(
        "e300.json",
        &controls(r#"{"duration": 1, "u": [1e300, 1e300]}"#),
    );
    fails_with(
        &["simulate", "brockett", "--x0", "0,0,0", "--controls", &c],
        "segment 1",
    );
    // More segments than Controls::MAX_SEGMENTS, in a document under the
    // size limit.
    let seg = r#"{"duration":1,"u":[1,0]}"#;
    let text = format!(r#"{{"segments":[{}]}}"#, vec![seg; (1 << 20) + 1].join(","));
    fails_with(
        &[
            "simulate",
            "brockett",
            "--x0",
            "0,0,0",
            "--controls",
            &file("segments.json", &text),
        ],
        "MAX_SEGMENTS",
    );
}

/// The CLI's numeric arguments, fuzzed: every subcommand that takes
/// numbers gets huge, tiny, non-finite, negative and malformed ones, and
/// each run answers with exit status 0, or 1 with a message (2 with
/// clap's usage message for an argument that is not a number of its
/// type), never a panic or a signal, within the time `lie` allows. A few
/// hundred cases in CI; `LIE_FUZZ_CASES` raises the count.
mod numeric_arguments {
    use super::{controls, file};
    use std::process::{Command, Stdio};
    use std::time::{Duration, Instant};

    /// Runs `lie`, killing it past 30 s of its processor time (on Linux;
    /// of wall time elsewhere), or 10 minutes of wall time: a hang is a
    /// failure, not a stuck test, and a run starved by a loaded machine
    /// (a long run at low priority) is not a hang. Returns (exit status,
    /// stdout, stderr), or why it failed. The binary is this build's, or
    /// the one `LIE_BIN` names (a copy that a long run outside CI keeps
    /// while the tree is rebuilt).
    fn lie(args: &[&str]) -> Result<(i32, String, String), String> {
        use std::io::Read;
        let bin = std::env::var_os("LIE_BIN")
            .unwrap_or_else(|| std::ffi::OsString::from(env!("CARGO_BIN_EXE_lie")));
        let mut child = Command::new(bin)
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| e.to_string())?;
        // The pipes are drained while the child runs: an output larger than
        // a pipe's buffer would otherwise block it (a false hang).
        let drain = |mut r: Box<dyn Read + Send>| {
            std::thread::spawn(move || {
                let mut v = Vec::new();
                let _ = r.read_to_end(&mut v);
                String::from_utf8_lossy(&v).into_owned()
            })
        };
        let out = drain(Box::new(child.stdout.take().expect("piped")));
        let err = drain(Box::new(child.stderr.take().expect("piped")));
        let t0 = Instant::now();
        let status = loop {
            if let Some(s) = child.try_wait().map_err(|e| e.to_string())? {
                break s;
            }
            let used = cpu_time(child.id()).unwrap_or_else(|| t0.elapsed());
            if used > Duration::from_secs(30) || t0.elapsed() > Duration::from_secs(600) {
                let _ = child.kill();
                let _ = child.wait();
                return Err(format!(
                    "{args:?} ran past 30 s ({used:.1?} of processor time, {:.1?} in all)",
                    t0.elapsed()
                ));
            }
            std::thread::sleep(Duration::from_millis(5));
        };
        let code = status
            .code()
            .ok_or_else(|| format!("{args:?} died by a signal"))?;
        let (out, err) = (
            out.join().unwrap_or_default(),
            err.join().unwrap_or_default(),
        );
        if err.contains("panicked") {
            return Err(format!("{args:?}: {err}"));
        }
        Ok((code, out, err))
    }

    /// The processor time (user and system) process `pid` has used, from
    /// `/proc/PID/stat` (Linux, clock ticks of 1/100 s); `None` elsewhere.
    fn cpu_time(pid: u32) -> Option<Duration> {
        let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
        // Fields after the command name (which may hold spaces), in
        // parentheses: utime and stime are the 14th and 15th fields.
        let rest = &stat[stat.rfind(')')? + 2..];
        let f: Vec<&str> = rest.split_whitespace().collect();
        let ticks: u64 = f.get(11)?.parse::<u64>().ok()? + f.get(12)?.parse::<u64>().ok()?;
        Some(Duration::from_millis(ticks * 10))
    }

    use lie_core::testing::fuzz;
    use proptest::prelude::*;

    /// A number as a user might type it: extreme, non-finite, malformed.
    fn number() -> impl Strategy<Value = String> {
        let fixed = prop::sample::select(vec![
            "0",
            "-0",
            "1",
            "-1",
            "2",
            "3",
            "7",
            "0.5",
            "1e300",
            "-1e300",
            "1e-300",
            "5e-324",
            "1.7976931348623157e308",
            "1e309",
            "NaN",
            "nan",
            "inf",
            "-inf",
            "infinity",
            "18446744073709551615",
            "18446744073709551616",
            "-18446744073709551616",
            "4294967296",
            "1/0",
            "abc",
            "",
            "0x10",
            "1e",
            "--",
            "1,2",
            "3.141592653589793",
        ])
        .prop_map(str::to_string);
        prop_oneof![
            3 => fixed,
            1 => any::<f64>().prop_map(|x| format!("{x:e}")),
            1 => (-1000i64..1000).prop_map(|k| k.to_string()),
        ]
    }

    fn list(n: usize) -> impl Strategy<Value = String> {
        prop::collection::vec(number(), n).prop_map(|v| v.join(","))
    }

    fn s(v: &[&str]) -> Vec<String> {
        v.iter().map(|x| x.to_string()).collect()
    }

    /// A `lie` command line with fuzzed numbers in its numeric arguments.
    fn command() -> impl Strategy<Value = Vec<String>> {
        let brockett = file(
            "fuzz-brockett.json",
            &controls(r#"{"duration": 1, "u": [1, -0.5]}"#),
        );
        let riccati = file(
            "fuzz-riccati.json",
            &controls(r#"{"duration": 2, "u": [1, 0, 1]}"#),
        );
        let car = file(
            "fuzz-car.json",
            &controls(r#"{"duration": 1, "u": [1, 0.2]}"#),
        );
        let examples = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples");
        let unicycle = format!("{examples}/unicycle.toml");
        let car_spec = format!("{examples}/kinematic-car.toml");
        prop_oneof![
            (list(3), number(), number()).prop_map(move |(x0, n, r)| {
                s(&[
                    "simulate",
                    "brockett",
                    "--x0",
                    &x0,
                    "--controls",
                    &brockett,
                    "--samples",
                    &n,
                    "--rtol",
                    &r,
                    "--json",
                ])
            }),
            (number(), prop::sample::select(vec!["exact", "direct"])).prop_map(move |(x0, m)| {
                s(&[
                    "simulate",
                    "riccati",
                    "--x0",
                    &x0,
                    "--controls",
                    &riccati,
                    "--method",
                    m,
                    "--json",
                ])
            }),
            (list(4), number()).prop_map(move |(x0, w)| {
                s(&[
                    "simulate",
                    "kinematic-car",
                    "--x0",
                    &x0,
                    "--controls",
                    &car,
                    "--wheelbase",
                    &w,
                ])
            }),
            (list(3), list(3), number()).prop_map(|(a, b, bound)| {
                s(&[
                    "steer", "brockett", "--from", &a, "--to", &b, "--bound", &bound, "--json",
                ])
            }),
            (list(3), list(3)).prop_map(|(a, b)| s(&[
                "steer",
                "rigid-body",
                "--from",
                &a,
                "--to",
                &b
            ])),
            (list(4), list(4), number()).prop_map(|(a, b, w)| {
                s(&[
                    "steer",
                    "kinematic-car",
                    "--from",
                    &a,
                    "--to",
                    &b,
                    "--wheelbase",
                    &w,
                ])
            }),
            number().prop_map(move |d| s(&["closure", &unicycle, "--max-dim", &d])),
            (list(4), number()).prop_map(move |(at, d)| {
                s(&[
                    "controllability",
                    &car_spec,
                    "--at",
                    &at,
                    "--depth",
                    &d,
                    "--json",
                ])
            }),
            // Dimensions up to 40 (the construction of chained:N itself is
            // not what is fuzzed here): the derivations' limits answer.
            (
                prop_oneof![
                    prop::sample::select(vec![
                        "-1",
                        "0",
                        "1",
                        "2",
                        "1e300",
                        "NaN",
                        "inf",
                        "abc",
                        "",
                        "18446744073709551616"
                    ])
                    .prop_map(str::to_string),
                    (-5i64..40).prop_map(|k| k.to_string()),
                ],
                prop::sample::select(vec!["group", "wei-norman"]),
            )
                .prop_map(|(n, cmd)| s(&[cmd, &format!("chained:{n}")])),
        ]
    }

    /// The fields of the JSON outputs that are absent values, written
    /// `null` by design, not numbers lost to overflow: `controllability`'s
    /// `degree` of nonholonomy when the rank is not full within the depth.
    const OPTIONAL: [&str; 1] = ["\"degree\": null"];

    /// No `null` in the output but the documented absent values.
    fn no_null_number(out: &str) -> bool {
        let mut rest = out.to_string();
        for field in OPTIONAL {
            rest = rest.replace(field, "");
        }
        !rest.contains("null")
    }

    #[test]
    fn numeric_arguments_are_answered_cleanly() {
        fuzz(file!(), "CLI numeric arguments", 48, command(), |args| {
            let refs: Vec<&str> = args.iter().map(String::as_str).collect();
            let (code, out, err) = lie(&refs).map_err(TestCaseError::fail)?;
            match code {
                0 => prop_assert!(
                    !out.contains("NaN") && no_null_number(&out),
                    "{args:?}: {out}"
                ),
                1 => prop_assert!(!err.trim().is_empty(), "{args:?}: no message"),
                2 => prop_assert!(err.contains("error:"), "{args:?}: {err}"),
                c => prop_assert!(false, "{args:?}: exit status {c}: {err}"),
            }
            Ok(())
        });
    }
}

/// Ctrl-C during a long derivation: the run ends with "interrupted", exit
/// status 130 and no output, in bounded time (the library stops at its
/// next check; the command line's watchdog ends any work that does not).
#[test]
fn ctrl_c_ends_a_long_derivation_cleanly() {
    use std::io::Read;
    use std::process::Stdio;
    // Close to `WeiNorman::MAX_WORK`: seconds of work even in an optimised
    // build, so the signal arrives during the derivation.
    let mut child = Command::new(env!("CARGO_BIN_EXE_lie"))
        .args(["wei-norman", "chained:118", "--json"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the lie binary runs");
    std::thread::sleep(Duration::from_millis(700));
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(kill.success());
    let t0 = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait") {
            break s;
        }
        if t0.elapsed() > Duration::from_secs(20) {
            let _ = child.kill();
            panic!("lie did not stop within 20 s of Ctrl-C");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let (mut out, mut err) = (String::new(), String::new());
    child
        .stdout
        .take()
        .unwrap()
        .read_to_string(&mut out)
        .unwrap();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    assert_eq!(status.code(), Some(130), "{status:?}: {err}");
    assert_eq!(err.trim(), "interrupted", "{err}");
    assert!(out.is_empty(), "partial output: {out}");
}

/// A megabyte of input (a spec, a controls document, a scene; an argument
/// of 100 kB, near the system's limit for one argument) gives an error of
/// a few hundred bytes that still says what and where.
#[test]
fn huge_inputs_give_short_messages() {
    let big = "x".repeat(1 << 20);
    let short = |args: &[&str], needle: &str| {
        let (code, out, err) = lie(args);
        assert_ne!(code, 0, "{}", &out[..out.len().min(200)]);
        assert!(err.len() < 2_000, "{} bytes: {}", err.len(), &err[..300]);
        assert!(err.contains(needle), "expected '{needle}' in: {err}");
    };
    let spec = file(
        "big.toml",
        &format!("basis = [\"a\", \"b\"]\n[brackets]\n\"[a,b]\" = \"a + {big} *+ b\"\n"),
    );
    short(&["algebra", &spec], "big.toml:3:");
    let key = file("big-key.toml", &format!("{big} = 1\n"));
    short(&["algebra", &key], "characters left out");
    let doc = file(
        "big.json",
        &controls(&format!(r#"{{"duration": 1, "u": ["{big}"]}}"#)),
    );
    short(
        &[
            "simulate",
            "kinematic-car",
            "--x0",
            "0,0,0,0",
            "--controls",
            &doc,
        ],
        "error",
    );
    let scene = file("big-scene.json", &format!(r#"{{"{big}": 1}}"#));
    short(&["plan", "kinematic-car", "--scene", &scene], "scene");
    let arg = "9".repeat(100_000);
    short(
        &[
            "simulate",
            "kinematic-car",
            "--x0",
            &arg,
            "--controls",
            &doc,
        ],
        "characters left out",
    );
    short(&["algebra", &big[..100_000]], "…");
}
