//! Rows of elementary vector fields: the paper's car in its original
//! coordinates (its flag to depth 4) and the unicycle's Lie closure, ours
//! beside the same computations in SymPy (`python/bench/bench_fields_sympy.py`,
//! run when `python3` has SymPy; not in `--quick`, so never in CI).

use std::process::Command;

use lie_homogeneous::{VectorField, controllability, lie_closure};

use super::{BenchRow, time};
use crate::CliError;

fn field(state: &[&str], comps: &[&str]) -> Result<VectorField, CliError> {
    Ok(VectorField::parse(state, comps)?)
}

/// The SymPy figures `(car flag, unicycle closure)` in seconds, or `None`
/// without python3 and SymPy.
fn sympy_seconds() -> Option<(f64, f64)> {
    let script = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../python/bench/bench_fields_sympy.py"
    );
    let out = Command::new("python3")
        .args([script, "--runs", "3"])
        .output()
        .ok()?;
    if !out.status.success() {
        return None;
    }
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).ok()?;
    Some((
        v["car_flag_depth4_s"].as_f64()?,
        v["unicycle_closure_s"].as_f64()?,
    ))
}

/// The car's flag to depth 4 and the unicycle's closure, timed (median of
/// 11), beside SymPy's when it is installed (full runs only).
pub(super) fn field_rows(quick: bool, rows: &mut Vec<BenchRow>) -> Result<(), CliError> {
    if quick {
        return Ok(());
    }
    let Some((car_sympy, unicycle_sympy)) = sympy_seconds() else {
        return Ok(());
    };
    let s = ["x", "y", "theta", "phi"];
    let car = [
        field(&s, &["1", "tan(theta)", "tan(phi)*sec(theta)", "0"])?,
        field(&s, &["0", "0", "0", "1"])?,
    ];
    let u = ["x", "y", "th"];
    let unicycle = [
        field(&u, &["cos(th)", "sin(th)", "0"])?,
        field(&u, &["0", "0", "1"])?,
    ];
    let mut failure = None;
    let (car_t, car_mad) = time(
        || {
            if let Err(e) = controllability(&car, 4, None) {
                failure = Some(e);
            }
        },
        11,
        1.0,
    );
    let (uni_t, uni_mad) = time(
        || {
            if let Err(e) = lie_closure(&unicycle, 64) {
                failure = Some(e);
            }
        },
        11,
        1.0,
    );
    if let Some(e) = failure {
        return Err(e.into());
    }
    for (task, ours, spread, baseline) in [
        (
            "kinematic car, original coordinates: flag to depth 4 (generic growth vector), vs SymPy",
            car_t,
            car_mad,
            car_sympy,
        ),
        (
            "unicycle: Lie closure (se(2)), vs SymPy",
            uni_t,
            uni_mad,
            unicycle_sympy,
        ),
    ] {
        rows.push(BenchRow {
            task: task.into(),
            ours,
            baseline,
            unit: "s".into(),
            ratio: ours / baseline,
            our_error: None,
            baseline_error: None,
            ours_spread: Some(spread),
            baseline_spread: None,
        });
    }
    Ok(())
}
