//! `lie simulate SYSTEM --x0 .. --controls FILE [--method exact|direct]
//! [--inputs chained|physical] [--samples N] [--svg FILE] [--json]`.

use std::path::PathBuf;

use serde::Serialize;

use lie_systems::{
    Controls, InputKind, Method, SimOptions, plot_car_path, plot_states, resolve_system, simulate,
};

use crate::{CliError, emit, print_json};

/// Arguments of `lie simulate`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// brockett, rigid-body, kinematic-car, chained:N, unicycle, riccati,
    /// or a TOML spec file with a `[system]`.
    pub system: String,
    /// The initial state, comma separated.
    #[arg(
        long,
        value_delimiter = ',',
        allow_hyphen_values = true,
        required = true
    )]
    pub x0: Vec<f64>,
    /// The controls document (JSON).
    #[arg(long)]
    pub controls: PathBuf,
    /// exact: Wei-Norman by quadratures plus the action; direct: adaptive
    /// Dormand-Prince on the original equations.
    #[arg(long, value_enum, default_value = "exact")]
    pub method: MethodArg,
    /// Which inputs the controls give (the car: chained, through the
    /// feedback, or physical).
    #[arg(long, value_enum)]
    pub inputs: Option<InputsArg>,
    /// Number of output intervals (samples + 1 states).
    #[arg(long, default_value_t = 100)]
    pub samples: usize,
    /// Relative tolerance of the direct method.
    #[arg(long, default_value_t = 1e-12)]
    pub rtol: f64,
    /// A value for a parameter of a spec system, e.g. `--param l=2.7`
    /// (repeatable; overrides the spec's value).
    #[arg(long = "param", value_name = "NAME=VALUE")]
    pub params: Vec<String>,
    /// The car's wheelbase.
    #[arg(long, default_value_t = 1.0)]
    pub wheelbase: f64,
    /// Write an SVG plot of the trajectory.
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// Print JSON: final, t, states.
    #[arg(long)]
    pub json: bool,
}

/// `--method`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum MethodArg {
    /// Exact.
    Exact,
    /// Direct numeric integration.
    Direct,
}

/// `--inputs`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum InputsArg {
    /// Chained-form inputs.
    Chained,
    /// Physical inputs.
    Physical,
}

#[derive(Serialize)]
struct Output<'a> {
    system: &'a str,
    method: &'static str,
    state_names: Vec<&'a str>,
    #[serde(rename = "final", serialize_with = "state_json")]
    final_state: Vec<f64>,
    t: Vec<f64>,
    #[serde(serialize_with = "states_json")]
    states: Vec<Vec<f64>>,
}

/// A state value in JSON: a number, or the string `"inf"` / `"-inf"` for
/// the Riccati equation's point at infinity (JSON has no infinite numbers;
/// a state is never `null`).
fn state_json<S: serde::Serializer>(x: &[f64], s: S) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq;
    let mut seq = s.serialize_seq(Some(x.len()))?;
    for &v in x {
        match v {
            v if v.is_finite() => seq.serialize_element(&v)?,
            v if v == f64::INFINITY => seq.serialize_element("inf")?,
            v if v == f64::NEG_INFINITY => seq.serialize_element("-inf")?,
            _ => seq.serialize_element("nan")?,
        }
    }
    seq.end()
}

fn states_json<S: serde::Serializer>(xs: &[Vec<f64>], s: S) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq;
    struct Row<'a>(&'a [f64]);
    impl Serialize for Row<'_> {
        fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            state_json(self.0, s)
        }
    }
    let mut seq = s.serialize_seq(Some(xs.len()))?;
    for x in xs {
        seq.serialize_element(&Row(x))?;
    }
    seq.end()
}

/// Runs the command.
pub fn run(args: &Args) -> Result<(), CliError> {
    let params = crate::closure_cmd::parse_params(&args.params)?;
    let system = resolve_system(&args.system, args.wheelbase, &params)?;
    let text = std::fs::read_to_string(&args.controls).map_err(|e| {
        CliError::Usage(format!(
            "cannot read the controls file '{}': {e}",
            args.controls.display()
        ))
    })?;
    let controls = Controls::from_json(&text)?;
    let (progress, _bar) = crate::interrupt::progress("simulating", !args.json);
    let opts = SimOptions::new(match args.method {
        MethodArg::Exact => Method::Exact,
        MethodArg::Direct => Method::Direct,
    })
    .tolerances(args.rtol, args.rtol * 1e-2)?
    .samples(args.samples)?
    .inputs(args.inputs.map(|k| match k {
        InputsArg::Chained => InputKind::Chained,
        InputsArg::Physical => InputKind::Physical,
    }))
    .with_progress(&progress);
    let traj = simulate(system.as_ref(), &args.x0, &controls, &opts)?;
    let names = system.state_names();
    if let Some(path) = &args.svg {
        let title = format!("{} ({})", system.name(), opts.method().name());
        match system.footprint() {
            Some(geometry) => plot_car_path(path, &title, &traj, &geometry, 12, &[])?,
            None => plot_states(path, &title, &traj, names)?,
        }
    }
    let out = Output {
        system: system.name(),
        method: opts.method().name(),
        state_names: names.to_vec(),
        final_state: traj.final_state().to_vec(),
        t: traj.t.clone(),
        states: traj.states.clone(),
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
    let mut s = format!(
        "{} simulated ({}) over t in [0, {}]\n  state ({}):\n  x(0) = ({})\n  x(T) = ({})\n",
        out.system,
        out.method,
        traj.t.last().copied().unwrap_or(0.0),
        names.join(", "),
        fmt(&args.x0),
        fmt(&out.final_state)
    );
    if let Some(p) = &args.svg {
        s += &format!("  plot written to {}\n", p.display());
    }
    emit(&s)
}
