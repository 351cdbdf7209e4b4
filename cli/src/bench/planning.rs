//! Rows of motion planning: per scene of `examples/scenes/`, over seeds,
//! the planner with its defaults (the balanced objective, improvement,
//! the wheels turning at standstill only at stops, `|dphi/ds| <= 2 rad/m`
//! certified, the lattice search first) beside RRT-Connect's first path
//! found, greedily shortened, without steering constraints (the planner before path quality was an
//! objective): success, median and slowest time, median length, gear
//! changes and peak `|dphi/ds|`; wheel turns at standstill away from stops
//! and 1 mm re-check failures are counted in the success row's task.
//! Every path found is re-checked at 1 mm spacing ([`Planner::recheck_legs`]).

use std::time::Instant;

use lie_systems::{PlanOptions, Planner, Scene, Standstill};

use super::BenchRow;
use crate::CliError;

/// The scenes (name, JSON).
pub(super) const SCENES: [(&str, &str); 4] = [
    (
        "parallel parking",
        include_str!("../../../examples/scenes/parallel-parking.json"),
    ),
    (
        "bay parking",
        include_str!("../../../examples/scenes/bay-parking.json"),
    ),
    (
        "three-point turn",
        include_str!("../../../examples/scenes/three-point-turn.json"),
    ),
    (
        "cluttered yard",
        include_str!("../../../examples/scenes/yard.json"),
    ),
];

/// The figures of one planner over seeds.
#[derive(Default)]
struct Figures {
    found: usize,
    times: Vec<f64>,
    lengths: Vec<f64>,
    cusps: Vec<f64>,
    rolling: Vec<f64>,
    rates: Vec<f64>,
    worst_error: f64,
    recheck_failures: usize,
    /// Paths found within [`TARGET_TIME`].
    in_time: usize,
}

/// The time a plan should take at most (s), as the targets count it.
const TARGET_TIME: f64 = 2.0;

fn median(v: &[f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let mut t = v.to_vec();
    t.sort_by(|a, b| a.total_cmp(b));
    t[t.len() / 2]
}

fn run_seeds(planner: &Planner, base: &PlanOptions, seeds: u64) -> Result<Figures, CliError> {
    let mut f = Figures::default();
    for seed in 0..seeds {
        let opts = PlanOptions {
            seed,
            ..base.clone()
        };
        let s = Instant::now();
        let r = planner.plan(&opts, &mut |_| {})?;
        let time = s.elapsed().as_secs_f64();
        f.times.push(time);
        if let (true, Some(q)) = (r.found, r.quality) {
            f.found += 1;
            f.in_time += usize::from(time <= TARGET_TIME);
            f.lengths.push(q.length);
            f.cusps.push(q.cusps as f64);
            f.rolling.push(q.rolling_turns as f64);
            f.rates.push(q.peak_steering_rate);
            f.worst_error = f.worst_error.max(r.final_error);
            if planner.recheck_legs(&r.legs, 1e-3)?.is_err() {
                f.recheck_failures += 1;
            }
        }
    }
    Ok(f)
}

/// Planning rows: each scene over `seeds` (default 20; 1 with `quick`, on
/// the parallel-parking scene only).
pub(super) fn planning_rows(
    quick: bool,
    seeds: Option<u64>,
    rows: &mut Vec<BenchRow>,
) -> Result<(), CliError> {
    let (default, scenes) = if quick { (1, 1) } else { (20, SCENES.len()) };
    let seeds = seeds.unwrap_or(default);
    let ours = PlanOptions::default();
    let baseline = PlanOptions {
        improve_iterations: 0,
        lattice_expansions: 0,
        standstill: Standstill::Anywhere,
        max_steering_rate: None,
        ..PlanOptions::default()
    };
    for (name, text) in &SCENES[..scenes] {
        let scene = Scene::from_json(text)?;
        let planner = Planner::new(scene)?;
        let a = run_seeds(&planner, &ours, seeds)?;
        let b = run_seeds(&planner, &baseline, seeds)?;
        let what = "ours: the defaults (balanced objective, improvement, standstill steering at stops, |dphi/ds| <= 2 certified); baseline: RRT-Connect's first path, greedily shortened, no steering constraints";
        let row = |task: String, ours: f64, base: f64, unit: &str| BenchRow {
            task,
            ours,
            baseline: base,
            unit: unit.into(),
            ratio: ours / base,
            our_error: None,
            baseline_error: None,
            ours_spread: None,
            baseline_spread: None,
        };
        let mut success = row(
            format!(
                "plan {name}: paths found over {seeds} seeds ({what}); re-checked at 1 mm: {} + {} in collision; wheel turns at standstill away from a cusp, the start or the goal, over all paths: {} + {}",
                a.recheck_failures,
                b.recheck_failures,
                a.rolling.iter().sum::<f64>(),
                b.rolling.iter().sum::<f64>()
            ),
            a.found as f64,
            b.found as f64,
            "plans",
        );
        success.our_error = Some(a.worst_error);
        success.baseline_error = Some(b.worst_error);
        rows.push(success);
        rows.push(row(
            format!("plan {name}: paths found within {TARGET_TIME} s over {seeds} seeds"),
            a.in_time as f64,
            b.in_time as f64,
            "plans",
        ));
        let max = |v: &[f64]| v.iter().copied().fold(f64::NAN, f64::max);
        rows.push(row(
            format!("plan {name}: median time per plan"),
            median(&a.times),
            median(&b.times),
            "s",
        ));
        rows.push(row(
            format!("plan {name}: slowest plan"),
            max(&a.times),
            max(&b.times),
            "s",
        ));
        rows.push(row(
            format!("plan {name}: median path length"),
            median(&a.lengths),
            median(&b.lengths),
            "m",
        ));
        rows.push(row(
            format!("plan {name}: median gear changes"),
            median(&a.cusps),
            median(&b.cusps),
            "cusps",
        ));
        rows.push(row(
            format!("plan {name}: median peak |dphi/ds| while moving (sampled)"),
            median(&a.rates),
            median(&b.rates),
            "rad/m",
        ));
    }
    Ok(())
}
