//! `lie controllability SPEC [--at X] [--depth K] [--param NAME=VALUE]...
//! [--json]`: the flag of the input fields of a spec's `[system]`, its
//! generic growth vector, and at a point the ranks, the Lie algebra rank
//! condition, the degree of nonholonomy and the brackets achieving the rank.

use serde::Serialize;

use lie_homogeneous::controllability;

use crate::closure_cmd::{exact_number, system_fields};
use crate::{CliError, emit, print_json};

/// Arguments of `lie controllability`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A TOML spec file with a `[system]` table (state and fields).
    pub spec: String,
    /// A point, its coordinates comma-separated (integers, p/q or decimals,
    /// read exactly): ranks there instead of at generic points.
    #[arg(long, allow_hyphen_values = true)]
    pub at: Option<String>,
    /// The longest brackets to take (default: the dimension of the state).
    #[arg(long)]
    pub depth: Option<usize>,
    /// A value for a parameter of the `[system]`, e.g. `--param l=1/2`.
    #[arg(long = "param", value_name = "NAME=VALUE")]
    pub params: Vec<String>,
    /// Print JSON: state, point, generic_growth_vector, growth_vector, rank,
    /// controllable, degree, brackets.
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct BracketOut {
    name: String,
    field: Vec<String>,
}

#[derive(Serialize)]
struct Output {
    state: Vec<String>,
    point: Option<Vec<f64>>,
    generic_growth_vector: Vec<usize>,
    growth_vector: Option<Vec<usize>>,
    rank: usize,
    controllable: bool,
    degree: Option<usize>,
    brackets: Vec<BracketOut>,
}

/// Runs the command.
pub fn run(args: &Args) -> Result<(), CliError> {
    let (state, fields) = system_fields(&args.spec, &args.params)?;
    let point = args
        .at
        .as_ref()
        .map(|s| {
            s.split(',')
                .map(|c| exact_number(c, "--at"))
                .collect::<Result<Vec<_>, _>>()
        })
        .transpose()?;
    if let Some(p) = &point {
        if p.len() != state.len() {
            return Err(CliError::Usage(format!(
                "--at has {} coordinates but the state has {} ({})",
                p.len(),
                state.len(),
                state.join(", ")
            )));
        }
    }
    let depth = args.depth.unwrap_or(state.len().max(1));
    if depth == 0 {
        return Err(CliError::Usage("--depth must be at least 1".into()));
    }
    let c = controllability(&fields, depth, point.as_deref())?;
    let out = Output {
        state: state.clone(),
        point: point
            .as_ref()
            .map(|p| p.iter().map(lie_core::Rational::to_f64).collect()),
        generic_growth_vector: c.generic_growth_vector.clone(),
        growth_vector: c.growth_vector.clone(),
        rank: c.rank,
        controllable: c.controllable,
        degree: c.degree,
        brackets: c
            .brackets
            .iter()
            .map(|b| BracketOut {
                name: b.name.clone(),
                field: b.field.component_strings(),
            })
            .collect(),
    };
    if args.json {
        return print_json(&out);
    }
    let list = |v: &[usize]| {
        v.iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut s = format!(
        "Controllability of {} input field(s) on ({}), dimension {}\n",
        fields.len(),
        state.join(", "),
        state.len()
    );
    s += &format!(
        "  generic growth vector: ({})\n",
        list(&c.generic_growth_vector)
    );
    let place = match (&point, &c.growth_vector) {
        (Some(p), Some(g)) => {
            let coords: Vec<String> = p.iter().map(ToString::to_string).collect();
            s += &format!(
                "  growth vector at ({}): ({})\n",
                coords.join(", "),
                list(g)
            );
            "at the point"
        }
        _ => "generically",
    };
    s += &format!(
        "  rank {} {place}: {}\n",
        c.rank,
        if c.controllable {
            "the Lie algebra rank condition holds (controllable)"
        } else {
            "the Lie algebra rank condition fails (not controllable)"
        }
    );
    if let Some(d) = c.degree {
        s += &format!("  degree of nonholonomy: {d}\n");
    }
    s += "  brackets spanning the flag:\n";
    for b in &c.brackets {
        s += &format!("    {} = {}\n", b.name, b.field);
    }
    emit(&s)
}
