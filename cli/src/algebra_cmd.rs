//! `lie algebra ALGEBRA [--json]`.

use lie_core::Analysis;

use crate::{CliError, print_json, resolve};

/// Arguments of `lie algebra`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A built-in name (heisenberg, rigid-body, kinematic-car, chained:N,
    /// free-nilpotent:G,S, se2, so3, sl2, aff1) or a TOML spec file.
    pub algebra: String,
    /// Print JSON: dim, basis, brackets, nilpotent, solvable, step, center,
    /// derived_series, lower_central_series (and more).
    #[arg(long)]
    pub json: bool,
}

/// Runs the command.
pub fn run(args: &Args) -> Result<(), CliError> {
    let g = resolve::algebra(&args.algebra)?;
    let a = Analysis::of(&g);
    if args.json {
        print_json(&a)
    } else {
        crate::emit(&a.to_string())
    }
}
