//! `lie bench [--quick] [--json]`: our methods beside their baselines.

use serde::Serialize;

use crate::bench::{self, BenchRow};

use crate::{CliError, emit, print_json};

/// Arguments of `lie bench`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Smaller sizes (seconds instead of tens of seconds).
    #[arg(long)]
    pub quick: bool,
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
    let rows = bench::run(args.quick)?;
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
