//! `lie`: the command line of the lie-systems workspace.
//!
//! A thin layer over the library crates: it parses arguments, calls the
//! library and prints the result for a person or, with `--json`, as the
//! machine-readable fields of the design's command-line contract. Errors
//! go to standard error with a non-zero exit status; no input makes it
//! panic.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod algebra_cmd;
mod demo;
mod group_cmd;
mod resolve;

/// Lie systems and geometric control: algebras, groups, Wei–Norman,
/// reduction.
#[derive(Parser, Debug)]
#[command(name = "lie", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Analyse a Lie algebra: brackets, nilpotency, solvability, step,
    /// centre, derived and central series.
    Algebra(algebra_cmd::Args),
    /// Exact group laws of a nilpotent algebra in coordinates of the first or
    /// second kind: product, inverse, Ad, trivialised derivatives.
    Group(group_cmd::Args),
    /// Run the main job: the paper's two examples end to end, checked.
    Demo(demo::Args),
}

/// An error of a command: printed to stderr, exit status 1.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// An error of the algebra layer.
    #[error(transparent)]
    Core(#[from] lie_core::Error),
    /// An error of the group layer.
    #[error(transparent)]
    Group(#[from] lie_groups::GroupError),
    /// Arguments that do not fit together.
    #[error("{0}")]
    Usage(String),
    /// Output could not be written or serialised.
    #[error("cannot write output: {0}")]
    Output(String),
    /// A demo check failed.
    #[error("check failed: {0}")]
    Check(String),
    /// Standard output was closed (e.g. piped into `head`): stop quietly.
    #[error("standard output closed")]
    BrokenPipe,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Algebra(a) => algebra_cmd::run(&a),
        Command::Group(a) => group_cmd::run(&a),
        Command::Demo(a) => demo::run(&a),
    };
    match result {
        Ok(()) | Err(CliError::BrokenPipe) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Writes `text` to standard output; a closed pipe is reported as
/// [`CliError::BrokenPipe`] instead of a panic.
pub fn emit(text: &str) -> Result<(), CliError> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Err(CliError::BrokenPipe),
        Err(e) => Err(CliError::Output(e.to_string())),
    }
}

/// `println!` through [`emit`], returning early on a write error.
#[macro_export]
macro_rules! say {
    () => {
        $crate::emit("\n")?
    };
    ($($arg:tt)+) => {
        $crate::emit(&format!("{}\n", format_args!($($arg)+)))?
    };
}

/// Prints `value` as pretty JSON on stdout.
pub fn print_json<T: serde::Serialize>(value: &T) -> Result<(), CliError> {
    let s = serde_json::to_string_pretty(value).map_err(|e| CliError::Output(e.to_string()))?;
    emit(&(s + "\n"))
}
