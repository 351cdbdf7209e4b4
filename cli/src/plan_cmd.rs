//! `lie plan [SYSTEM] --scene FILE [--svg out.svg] [--seed N]
//! [--objective balanced|length|cusps|steering] [--cusp-penalty M]
//! [--standstill anywhere|stops|never] [--max-steering-rate K|none]
//! [--max-time SECONDS|none] [--lattice-expansions N] [--recheck METRES] [--json]`.
//!
//! Reads a scene (DESIGN.md's JSON; a relative spec path in its
//! `vehicle.system` is relative to the scene file's directory; `SYSTEM`, a
//! built-in vehicle or a spec file, overrides its `vehicle.system`), plans with the library's lattice
//! search and RRT-Connect over exact steering ([`lie_systems::Planner`]), improves the path found
//! under the objective, prints the result (or
//! the contract's JSON fields with `--json`) and draws the scene, the path
//! and the footprint along it with `--svg` (a path across charts, in
//! legs, as one path in the scene's frame). On a terminal, and not in
//! `--json` mode, a progress bar shows the planner's iterations.

use std::io::IsTerminal;
use std::path::PathBuf;

use indicatif::{ProgressBar, ProgressStyle};

use std::time::Duration;

use lie_systems::{Objective, PlanError, PlanOptions, PlanProgress, Planner, Scene, Standstill};

use crate::{CliError, emit, print_json};

/// Arguments of `lie plan`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The vehicle to plan for: kinematic-car, unicycle, trailer or a spec
    /// file with a chained lie_form (overrides the scene's
    /// `vehicle.system`; default: the scene's vehicle, the car without one).
    pub system: Option<String>,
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
    #[arg(long, default_value_t = 150_000)]
    pub max_iterations: usize,
    /// The lattice search's budget: at most N poses expanded before
    /// RRT-Connect takes over (0: RRT-Connect only; default: the
    /// planner's). It hands over earlier: after N/15 when none came near
    /// the target, N/15 after its first final-connection try when it came
    /// near from afar.
    #[arg(long)]
    pub lattice_expansions: Option<usize>,
    /// What a path costs: balanced (a gear change 1 m, a radian of
    /// steering 0.25 m, besides the length), length, cusps (a gear change
    /// 5 m), steering (a radian 2 m).
    #[arg(long, default_value = "balanced")]
    pub objective: String,
    /// The cost of a gear change in metres (overrides the objective's).
    #[arg(long)]
    pub cusp_penalty: Option<f64>,
    /// Where the wheels may turn at standstill: anywhere, stops (at gear
    /// changes, the start and the goal), never.
    #[arg(long, default_value = "stops")]
    pub standstill: String,
    /// The certified bound on |dphi/ds| while moving, rad/m (`none`: no
    /// bound).
    #[arg(long, default_value = "2")]
    pub max_steering_rate: String,
    /// The planning time limit in seconds (`none`: no limit; default: the
    /// planner's, 10 s): when the search reaches it, no path is reported
    /// (with the limit named); when the improvement reaches it, the best
    /// path so far is returned, flagged.
    #[arg(long)]
    pub max_time: Option<String>,
    /// Re-check the path found independently at this spacing of footprint
    /// motion (metres, e.g. 0.001; the planner's `recheck`) and report it (the
    /// JSON's `recheck`: spacing, poses checked, the first pose in
    /// collision or null).
    #[arg(long)]
    pub recheck: Option<f64>,
    /// Print JSON: found, controls, path, final_error, min_clearance (and
    /// more).
    #[arg(long)]
    pub json: bool,
}

/// The planner's options from the arguments.
fn options(args: &Args) -> Result<PlanOptions, CliError> {
    let usage = |what: &str, value: &str, known: &[&str]| {
        CliError::Usage(format!(
            "lie plan: unknown {what} '{value}' (known: {})",
            known.join(", ")
        ))
    };
    let mut objective = Objective::from_name(&args.objective)
        .ok_or_else(|| usage("objective", &args.objective, Objective::NAMES))?;
    if let Some(p) = args.cusp_penalty {
        objective.cusp_penalty = p;
    }
    let standstill = Standstill::from_name(&args.standstill)
        .ok_or_else(|| usage("--standstill rule", &args.standstill, Standstill::NAMES))?;
    let max_steering_rate = match args.max_steering_rate.as_str() {
        "none" => None,
        v => Some(v.parse::<f64>().map_err(|_| {
            CliError::Usage(format!(
                "lie plan: --max-steering-rate expects a number of rad/m or 'none' (got '{v}')"
            ))
        })?),
    };
    let defaults = PlanOptions::default();
    let max_time = match args.max_time.as_deref() {
        None => defaults.max_time,
        Some("none") => None,
        Some(v) => match v.parse::<f64>() {
            Ok(t) if (0.0..=1e9).contains(&t) => Some(Duration::from_secs_f64(t)),
            _ => {
                return Err(CliError::Usage(format!(
                    "lie plan: --max-time expects seconds in [0, 1e9] or 'none' (got {v})"
                )));
            }
        },
    };
    Ok(PlanOptions {
        seed: args.seed,
        lattice_expansions: args
            .lattice_expansions
            .unwrap_or(defaults.lattice_expansions),
        max_iterations: args.max_iterations,
        objective,
        standstill,
        max_steering_rate,
        max_time,
        ..defaults
    })
}

fn plan_err(e: PlanError) -> CliError {
    match e {
        PlanError::System(s) => CliError::System(s),
        other => CliError::Plan(other),
    }
}

/// Runs the command.
pub fn run(args: &Args) -> Result<(), CliError> {
    let file = args.scene.display().to_string();
    let text = std::fs::read_to_string(&args.scene)
        .map_err(|e| CliError::Usage(format!("cannot read the scene {file}: {e}")))?;
    let scene_err = |e: PlanError| CliError::Usage(format!("scene {file}: {e}"));
    let mut v: serde_json::Value = serde_json::from_str(&text).map_err(|e| {
        scene_err(PlanError::Json {
            line: e.line(),
            column: e.column(),
            message: e.to_string(),
        })
    })?;
    // A relative spec path in the scene is the scene file's neighbour.
    if let Some(system) = v.pointer_mut("/vehicle/system") {
        if let Some(name) = system.as_str() {
            let rel = std::path::Path::new(name);
            let dir = args.scene.parent().unwrap_or(std::path::Path::new(""));
            if !lie_systems::Vehicle::NAMES.contains(&name) && rel.is_relative() {
                *system = serde_json::json!(dir.join(rel).display().to_string());
            }
        }
    }
    let scene = match &args.system {
        None => Scene::from_value(&v).map_err(scene_err)?,
        Some(system) => {
            // The vehicle's system replaced.
            let given = v.get("vehicle").is_some();
            if let Some(o) = v.as_object_mut() {
                if given || system != "kinematic-car" {
                    let vehicle = o.entry("vehicle").or_insert_with(|| serde_json::json!({}));
                    if let Some(vo) = vehicle.as_object_mut() {
                        vo.insert("system".into(), serde_json::json!(system));
                    }
                }
            }
            Scene::from_value(&v).map_err(|e| {
                CliError::Usage(format!("scene {file} with the system {system}: {e}"))
            })?
        }
    };
    let planner = Planner::new(scene).map_err(|e| match e {
        PlanError::System(s) => CliError::System(s),
        other => CliError::Usage(format!("scene {file}: {other}")),
    })?;
    let opts = options(args)?;
    if let Some(h) = args.recheck {
        if !(h.is_finite() && h > 0.0) {
            return Err(CliError::Usage(format!(
                "lie plan: --recheck expects a positive spacing in metres (got {h})"
            )));
        }
    }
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
    let limit = opts.max_time.map_or(0.0, |t| t.as_secs_f64());
    let recheck = match (args.recheck, &r.controls) {
        (Some(h), Some(_)) if r.found => {
            Some((h, planner.recheck_legs(&r.legs, h).map_err(plan_err)?))
        }
        _ => None,
    };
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
        let mut v = r.to_json();
        if let Some((h, check)) = &recheck {
            v["recheck"] = match check {
                Ok(n) => serde_json::json!({"spacing": h, "poses": n, "collision": null}),
                Err(x) => serde_json::json!({"spacing": h, "poses": null, "collision": x.to_vec()}),
            };
        }
        return print_json(&v);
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
    } else if r.time_limit_hit {
        format!(
            "no path found for {file} (seed {}): the time limit of {} s was hit\n",
            args.seed, limit
        )
    } else {
        format!(
            "no path found for {file} (seed {}) within the budget\n",
            args.seed
        )
    };
    if r.legs.len() > 1 || r.legs.first().is_some_and(|l| l.0 != 0.0) {
        let charts: Vec<String> = r.legs.iter().map(|l| format!("{:.4}", l.0)).collect();
        out += &format!(
            "  {} legs, in the charts of the headings {} rad (each the scene turned by minus that)\n",
            r.legs.len(),
            charts.join(", ")
        );
    }
    if let Some(q) = &r.quality {
        out += &format!(
            "  length {:.3} m, {} gear changes, {} wheel turns at standstill ({} not at a stop), steering {:.3} rad, |dphi/ds| <= {:.3} rad/m (certified), cost {:.3} (first path {:.3})\n",
            q.length,
            q.cusps,
            q.standstill_turns,
            q.rolling_turns,
            q.steering_effort,
            r.certified_steering_rate,
            q.cost,
            r.first_cost
        );
        if r.time_limit_hit {
            out += &format!(
                "  the time limit of {} s was hit while improving: the best path so far\n",
                limit
            );
        }
    }
    out += &format!(
        "  {} lattice expansions, {} iterations, {} + {} nodes, {} steering calls, {} clearance queries, {:.3} s\n",
        s.lattice_expansions,
        s.iterations,
        s.nodes[0],
        s.nodes[1],
        s.steer_calls,
        s.clearance_queries,
        s.elapsed.as_secs_f64(),
    );
    // Nothing explored (the driver's turn across charts searches no tree):
    // no box to print.
    if s.explored[0][0] <= s.explored[1][0] {
        out += &format!(
            "  explored x {:.2}..{:.2}, y {:.2}..{:.2}\n",
            s.explored[0][0], s.explored[1][0], s.explored[0][1], s.explored[1][1]
        );
    }
    match &recheck {
        Some((h, Ok(n))) => {
            out += &format!("  re-checked at {h} m: {n} poses, none in collision\n")
        }
        Some((h, Err(x))) => {
            out += &format!("  re-checked at {h} m: in collision at {:?}\n", x.to_vec())
        }
        None => {}
    }
    if let Some(svg) = &args.svg {
        out += &format!("  picture: {}\n", svg.display());
    }
    emit(&out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(max_time: Option<&str>, recheck: Option<f64>) -> Args {
        Args {
            system: None,
            scene: PathBuf::from(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../examples/scenes/three-point-turn.json"
            )),
            svg: None,
            seed: 1,
            max_iterations: 150_000,
            lattice_expansions: None,
            objective: "balanced".into(),
            cusp_penalty: None,
            standstill: "stops".into(),
            max_steering_rate: "2".into(),
            max_time: max_time.map(String::from),
            recheck,
            json: true,
        }
    }

    /// `--max-time`: the planner's default limit without it, none with
    /// `none`, the seconds given, and a clear error for anything else.
    #[test]
    fn the_time_limit_defaults_to_the_planners() {
        let t = |v: Option<&str>| options(&args(v, None)).map(|o| o.max_time);
        assert_eq!(t(None).unwrap(), Some(PlanOptions::DEFAULT_MAX_TIME));
        assert_eq!(t(Some("none")).unwrap(), None);
        assert_eq!(t(Some("2.5")).unwrap(), Some(Duration::from_millis(2500)));
        for bad in ["-1", "soon", "1e10"] {
            let e = t(Some(bad)).unwrap_err().to_string();
            assert!(e.contains("--max-time expects seconds"), "{bad}: {e}");
        }
    }

    /// `--recheck` with a spacing that is not a positive length is refused
    /// by name.
    #[test]
    fn a_bad_recheck_spacing_is_refused() {
        for bad in [0.0, -1.0, f64::NAN] {
            let e = run(&args(None, Some(bad))).unwrap_err().to_string();
            assert!(
                e.contains("--recheck expects a positive spacing"),
                "{bad}: {e}"
            );
        }
    }
}
