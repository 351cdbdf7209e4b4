//! `lie steer SYSTEM --from .. --to .. [--wheelbase L] [--bound B] [--json]`.

use serde::Serialize;

use lie_systems::{SteerOptions, steer, system_by_name};

use crate::{CliError, emit, print_json};

/// Arguments of `lie steer`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// brockett, rigid-body, kinematic-car, chained:N, unicycle.
    pub system: String,
    /// The start state, comma separated.
    #[arg(
        long,
        value_delimiter = ',',
        allow_hyphen_values = true,
        required = true
    )]
    pub from: Vec<f64>,
    /// The goal state, comma separated.
    #[arg(
        long,
        value_delimiter = ',',
        allow_hyphen_values = true,
        required = true
    )]
    pub to: Vec<f64>,
    /// The car's wheelbase.
    #[arg(long, default_value_t = 1.0)]
    pub wheelbase: f64,
    /// A bound on every |input| (met by slowing down in time).
    #[arg(long)]
    pub bound: Option<f64>,
    /// Print JSON: controls, final, error.
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct Output<'a> {
    system: &'a str,
    controls: serde_json::Value,
    #[serde(rename = "final")]
    final_state: Vec<f64>,
    error: f64,
}

/// Runs the command.
pub fn run(args: &Args) -> Result<(), CliError> {
    let system = system_by_name(&args.system, args.wheelbase)?;
    let opts = SteerOptions {
        bound: args.bound,
        ..SteerOptions::default()
    };
    let r = steer(system.as_ref(), &args.from, &args.to, &opts)?;
    let out = Output {
        system: system.name(),
        controls: r.controls.to_json(),
        final_state: r.final_state.clone(),
        error: r.error,
    };
    if args.json {
        return print_json(&out);
    }
    let fmt = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.12}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let s = format!(
        "{} steered exactly from ({}) to ({})\n  final ({}), error {:.2e}\n  controls: {}\n",
        out.system,
        fmt(&args.from),
        fmt(&args.to),
        fmt(&out.final_state),
        out.error,
        out.controls
    );
    emit(&s)
}
