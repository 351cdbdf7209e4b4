//! `lie steer SYSTEM --from .. --to .. [--wheelbase L] [--bound B]
//! [--inputs chained|physical] [--optimal [--horizon T] [--exhaustive] [--no-atlas]] [--json]`.

use serde::Serialize;

use lie_systems::{
    ControlSystem, Controls, InputKind, Method, OptimalOptions, SimOptions, SteerOptions,
    physical_controls, resolve_system, simulate, state_distance, steer, steer_optimal,
};

use crate::simulate_cmd::InputsArg;
use crate::{CliError, emit, print_json};

/// Arguments of `lie steer`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// brockett, rigid-body, kinematic-car, chained:N, unicycle, or a TOML
    /// spec file with a `[system]` (nilpotent, or with a `lie_form`).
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
    /// A value for a parameter of a spec system, e.g. `--param l=2.7`
    /// (repeatable; overrides the spec's value).
    #[arg(long = "param", value_name = "NAME=VALUE")]
    pub params: Vec<String>,
    /// The car's wheelbase.
    #[arg(long, default_value_t = 1.0)]
    pub wheelbase: f64,
    /// A bound on every |input| (met by slowing down in time).
    #[arg(long)]
    pub bound: Option<f64>,
    /// The inputs of the controls: chained (the inputs of the feedback's
    /// Lie system, the default) or physical (through the feedback along the
    /// exact trajectory, piecewise polynomial; re-simulated directly and
    /// reported).
    #[arg(long, value_enum)]
    pub inputs: Option<InputsArg>,
    /// Minimum-energy controls (Pontryagin normal extremals) instead of
    /// the exact polynomial steering.
    #[arg(long)]
    pub optimal: bool,
    /// The horizon T of --optimal (default 1).
    #[arg(long, requires = "optimal")]
    pub horizon: Option<f64>,
    /// With --optimal: try every start of the shooting on every lift and
    /// keep the cheapest extremal (slower; by default a lift stops at its
    /// first local minimum not above the exact steering's cost).
    #[arg(long, requires = "optimal")]
    pub exhaustive: bool,
    /// With --optimal: do not start the shooting of a chained-form system
    /// (chained:4, chained:5, the car) from the stored atlas of extremals.
    #[arg(long, requires = "optimal")]
    pub no_atlas: bool,
    /// Print JSON: controls, final, error (and cost, momentum0,
    /// local_optimality with --optimal).
    #[arg(long)]
    pub json: bool,
}

/// A state for a person: 12 decimals, comma separated.
fn fmt(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:.12}"))
        .collect::<Vec<_>>()
        .join(", ")
}

#[derive(Serialize)]
struct OptimalOutput<'a> {
    system: &'a str,
    controls: serde_json::Value,
    #[serde(rename = "final")]
    final_state: Vec<f64>,
    error: f64,
    horizon: f64,
    cost: f64,
    momentum0: Vec<f64>,
    local_optimality: String,
    baseline_cost: Option<f64>,
}

fn run_optimal(args: &Args) -> Result<(), CliError> {
    if args.bound.is_some() {
        return Err(CliError::Usage(
            "--bound does not apply to --optimal (the horizon sets the speed)".into(),
        ));
    }
    if args.inputs == Some(InputsArg::Physical) {
        return Err(CliError::Usage(
            "--inputs physical does not apply to --optimal (its controls are in the Lie system's inputs)".into(),
        ));
    }
    let params = crate::closure_cmd::parse_params(&args.params)?;
    let system = resolve_system(&args.system, args.wheelbase, &params)?;
    let opts = OptimalOptions {
        horizon: args.horizon.unwrap_or(1.0),
        exhaustive: args.exhaustive,
        atlas: !args.no_atlas,
        ..OptimalOptions::default()
    };
    let r = steer_optimal(system.as_ref(), &args.from, &args.to, &opts)?;
    let out = OptimalOutput {
        system: system.name(),
        controls: r.controls.to_json(),
        final_state: r.final_state.clone(),
        error: r.error,
        horizon: opts.horizon,
        cost: r.cost,
        momentum0: r.momentum0.clone(),
        local_optimality: r.local_optimality.to_string(),
        baseline_cost: r.baseline_cost,
    };
    if args.json {
        return print_json(&out);
    }
    let base = r
        .baseline_cost
        .map(|b| format!(" (exact steering: {b:.6})"))
        .unwrap_or_default();
    let s = format!(
        "{} steered with minimum energy from ({}) to ({}) over T = {}\n  final ({}), error {:.2e}\n  cost {:.12}{base}\n  momentum0 ({})\n  local optimality: {}\n  controls: {}\n",
        out.system,
        fmt(&args.from),
        fmt(&args.to),
        opts.horizon,
        fmt(&out.final_state),
        out.error,
        out.cost,
        fmt(&out.momentum0),
        out.local_optimality,
        out.controls
    );
    emit(&s)
}

#[derive(Serialize)]
struct Output<'a> {
    system: &'a str,
    controls: serde_json::Value,
    #[serde(rename = "final")]
    final_state: Vec<f64>,
    error: f64,
    /// With `--inputs physical`: the physical controls integrated directly.
    #[serde(skip_serializing_if = "Option::is_none")]
    direct: Option<Direct>,
}

/// The direct re-simulation of physical controls.
#[derive(Serialize)]
struct Direct {
    #[serde(rename = "final")]
    final_state: Vec<f64>,
    error: f64,
}

/// Runs the command.
pub fn run(args: &Args) -> Result<(), CliError> {
    if args.optimal {
        return run_optimal(args);
    }
    let params = crate::closure_cmd::parse_params(&args.params)?;
    let system = resolve_system(&args.system, args.wheelbase, &params)?;
    let opts = SteerOptions {
        bound: args.bound,
        ..SteerOptions::default()
    };
    let r = steer(system.as_ref(), &args.from, &args.to, &opts)?;
    let physical = match args.inputs {
        Some(InputsArg::Physical) => Some(physical(system.as_ref(), args, &r.controls)?),
        _ => None,
    };
    let out = Output {
        system: system.name(),
        controls: physical
            .as_ref()
            .map_or_else(|| r.controls.to_json(), |p| p.controls.to_json()),
        final_state: r.final_state.clone(),
        error: r.error,
        direct: physical.as_ref().map(|p| Direct {
            final_state: p.final_state.clone(),
            error: p.error,
        }),
    };
    if args.json {
        return print_json(&out);
    }
    let mut s = format!(
        "{} steered exactly from ({}) to ({})\n  final ({}), error {:.2e}\n",
        out.system,
        fmt(&args.from),
        fmt(&args.to),
        fmt(&out.final_state),
        out.error,
    );
    if let Some(d) = &out.direct {
        s.push_str(&format!(
            "  physical controls re-simulated directly: final ({}), error {:.2e}\n",
            fmt(&d.final_state),
            d.error
        ));
    }
    s.push_str(&format!("  controls: {}\n", out.controls));
    emit(&s)
}

/// The steering controls in the physical inputs, re-simulated directly.
struct Physical {
    controls: Controls,
    final_state: Vec<f64>,
    error: f64,
}

fn physical(
    system: &dyn ControlSystem,
    args: &Args,
    chained: &Controls,
) -> Result<Physical, CliError> {
    let controls = physical_controls(system, &args.from, chained)?;
    let opts = SimOptions::new(Method::Direct)
        .samples(1)?
        .inputs(Some(InputKind::Physical));
    let t = simulate(system, &args.from, &controls, &opts)?;
    let final_state = t.final_state().to_vec();
    let error = state_distance(
        system.domain().periodic_coordinates(),
        &final_state,
        &args.to,
    );
    Ok(Physical {
        controls,
        final_state,
        error,
    })
}
