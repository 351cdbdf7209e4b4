//! `lie plan kinematic-car --scene FILE [--svg out.svg] [--seed N] [--json]`.
//!
//! Reads a scene (DESIGN.md's JSON), plans with the library's RRT-Connect
//! over exact steering ([`lie_systems::Planner`]), prints the result (or
//! the contract's JSON fields with `--json`) and draws the scene, the path
//! and the footprint along it with `--svg`. On a terminal, and not in
//! `--json` mode, a progress bar shows the planner's iterations.

use std::io::IsTerminal;
use std::path::PathBuf;

use indicatif::{ProgressBar, ProgressStyle};

use lie_systems::{PlanError, PlanOptions, PlanProgress, Planner, Scene};

use crate::{CliError, emit, print_json};

/// Arguments of `lie plan`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The system to plan for (only `kinematic-car`).
    pub system: String,
    /// The scene file (JSON: car, start, goal, bounds, limits, obstacles).
    #[arg(long)]
    pub scene: PathBuf,
    /// Draw the scene, the path and the footprint along it to this SVG file.
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// The seed of the random samples.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The iteration budget.
    #[arg(long, default_value_t = 60_000)]
    pub max_iterations: usize,
    /// Print JSON: found, controls, path, final_error, min_clearance (and
    /// more).
    #[arg(long)]
    pub json: bool,
}

fn plan_err(e: PlanError) -> CliError {
    match e {
        PlanError::System(s) => CliError::System(s),
        other => CliError::Plan(other),
    }
}

/// Runs the command.
pub fn run(args: &Args) -> Result<(), CliError> {
    if args.system != "kinematic-car" {
        return Err(CliError::Usage(format!(
            "lie plan: unknown system '{}' (planning is available for kinematic-car)",
            args.system
        )));
    }
    let file = args.scene.display().to_string();
    let text = std::fs::read_to_string(&args.scene)
        .map_err(|e| CliError::Usage(format!("cannot read the scene {file}: {e}")))?;
    let scene =
        Scene::from_json(&text).map_err(|e| CliError::Usage(format!("scene {file}: {e}")))?;
    let planner = Planner::new(scene).map_err(|e| match e {
        PlanError::System(s) => CliError::System(s),
        other => CliError::Usage(format!("scene {file}: {other}")),
    })?;
    let opts = PlanOptions {
        seed: args.seed,
        max_iterations: args.max_iterations,
        ..PlanOptions::default()
    };
    let bar = (!args.json && std::io::stderr().is_terminal()).then(|| {
        let b = ProgressBar::new(opts.max_iterations as u64);
        b.set_style(
            ProgressStyle::with_template("planning {bar:40} {pos}/{len} iterations {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        b
    });
    let mut on_progress = |p: &PlanProgress| {
        if let Some(b) = &bar {
            b.set_position(p.iteration as u64);
            b.set_message(format!("nodes {} + {}", p.nodes[0], p.nodes[1]));
            if p.done {
                b.finish_and_clear();
            }
        }
    };
    let r = planner.plan(&opts, &mut on_progress).map_err(plan_err)?;
    if let Some(svg) = &args.svg {
        let title = if r.found {
            format!(
                "{file}: path found ({} segments)",
                r.controls.as_ref().map_or(0, |c| c.segments().len())
            )
        } else {
            format!("{file}: no path found")
        };
        planner.plot(svg, &title, &r, 24).map_err(plan_err)?;
    }
    if args.json {
        return print_json(&r.to_json());
    }
    let s = &r.stats;
    let mut out = if r.found {
        format!(
            "path found for {file} (seed {}): {} control segments through {} waypoints\n  final pose error {:.2e}, min clearance {:.4} m (certified >= {:.4} m), max |phi| {:.4}, max |theta| {:.4}\n",
            args.seed,
            r.controls.as_ref().map_or(0, |c| c.segments().len()),
            r.waypoints.len(),
            r.final_error,
            r.min_clearance,
            r.certified_clearance,
            r.max_phi,
            r.max_theta
        )
    } else {
        format!(
            "no path found for {file} (seed {}) within the budget\n",
            args.seed
        )
    };
    out += &format!(
        "  {} iterations, {} + {} tree nodes, {} steering calls, {} clearance queries, {:.3} s\n  explored x {:.2}..{:.2}, y {:.2}..{:.2}\n",
        s.iterations,
        s.nodes[0],
        s.nodes[1],
        s.steer_calls,
        s.clearance_queries,
        s.elapsed.as_secs_f64(),
        s.explored[0][0],
        s.explored[1][0],
        s.explored[0][1],
        s.explored[1][1]
    );
    if let Some(svg) = &args.svg {
        out += &format!("  picture: {}\n", svg.display());
    }
    emit(&out)
}
