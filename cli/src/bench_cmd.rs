//! `lie bench [--quick] [--seeds N] [--json]`: our methods beside their baselines.

use serde::Serialize;

use crate::bench::{self, BenchRow};

use crate::{CliError, emit, print_json};

/// Arguments of `lie bench`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Smaller sizes (seconds instead of tens of seconds).
    #[arg(long)]
    pub quick: bool,
    /// Seeds per scene of the planning rows (default 20; 1 with `--quick`).
    #[arg(long)]
    pub seeds: Option<u64>,
    /// Print JSON: rows of {task, ours, baseline, unit, ratio, our_error,
    /// baseline_error}.
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct Output {
    rows: Vec<BenchRow>,
}

fn num(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if x.abs() >= 1e4 || x.abs() < 1e-2 {
        format!("{x:.2e}")
    } else {
        format!("{x:.3}")
    }
}

/// Runs the command.
pub fn run(args: &Args) -> Result<(), CliError> {
    if args.seeds == Some(0) {
        return Err(CliError::Usage(
            "lie bench: --seeds expects at least 1 seed".into(),
        ));
    }
    let rows = bench::run(args.quick, args.seeds)?;
    if args.json {
        return print_json(&Output { rows });
    }
    let mut s = String::from("ours vs baseline, same inputs, same process (median ± spread)\n");
    for r in &rows {
        let spread = |v: Option<f64>| v.map(|d| format!(" ± {}", num(d))).unwrap_or_default();
        s += &format!(
            "- {}\n    ours {}{} {} | baseline {}{} {} | ratio {}",
            r.task,
            num(r.ours),
            spread(r.ours_spread),
            r.unit,
            num(r.baseline),
            spread(r.baseline_spread),
            r.unit,
            num(r.ratio)
        );
        if let (Some(a), Some(b)) = (r.our_error, r.baseline_error) {
            s += &format!(" | max error: ours {} vs baseline {}", num(a), num(b));
        } else if let Some(a) = r.our_error {
            s += &format!(" | worst endpoint error {}", num(a));
        }
        s += "\n";
    }
    emit(&s)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// No seed at all is refused by name, before anything runs.
    #[test]
    fn zero_seeds_are_refused() {
        let e = run(&Args {
            quick: true,
            seeds: Some(0),
            json: true,
        })
        .unwrap_err()
        .to_string();
        assert!(e.contains("--seeds expects at least 1"), "{e}");
    }
}
