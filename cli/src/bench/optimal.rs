//! Rows of minimum-energy steering: time per solve against the exact
//! steering's on the same pairs, and the energy of both controls.

use std::time::Instant;

use lie_systems::{
    Brockett, Chained, ControlSystem, KinematicCar, OptimalOptions, OptimalSteerer, RigidBody,
    SeededRng, SteerOptions, Steerer, SystemError, control_energy,
};

use super::{BenchRow, median_mad};
use crate::CliError;

/// Random pairs of `system`: the car's angles inside `(-1, 1)`, the rest
/// in `[-r, r]`.
fn pairs(system: &dyn ControlSystem, count: usize, r: f64) -> Vec<(Vec<f64>, Vec<f64>)> {
    let n = system.state_names().len();
    let mut rng = SeededRng::from_state(0x0971_3A1B_5EED_0001);
    (0..count)
        .map(|_| {
            (
                (0..n).map(|_| rng.uniform(-r, r)).collect(),
                (0..n).map(|_| rng.uniform(-r, r)).collect(),
            )
        })
        .collect()
}

/// Minimum-energy steering beside the exact steering, per system
/// (`chained:5` only without `quick`: its solves are the slowest).
pub(super) fn optimal_rows(quick: bool, rows: &mut Vec<BenchRow>) -> Result<(), CliError> {
    let mut systems: Vec<(Box<dyn ControlSystem>, f64)> = vec![
        (Box::new(Brockett::new()), 1.0),
        (Box::new(RigidBody::new()), 1.0),
        (Box::new(Chained::new(4)?), 1.0),
        (Box::new(KinematicCar::new(1.0)?), 0.5),
    ];
    if !quick {
        systems.push((Box::new(Chained::new(5)?), 1.0));
    }
    let count = if quick { 1 } else { 20 };
    let opts = OptimalOptions {
        check_local: false,
        ..OptimalOptions::default()
    };
    for (system, r) in &systems {
        let optimal = OptimalSteerer::new(system.as_ref())?;
        let exact = Steerer::new(system.as_ref())?;
        let (mut t_opt, mut t_exact, mut ratios) = (Vec::new(), Vec::new(), Vec::new());
        let (mut costs, mut base_costs) = (Vec::new(), Vec::new());
        let (mut err_opt, mut err_exact) = (0.0f64, 0.0f64);
        let mut failed = 0;
        for (x0, x1) in pairs(system.as_ref(), count, *r) {
            let s = Instant::now();
            let o = match optimal.steer(&x0, &x1, &opts) {
                Ok(o) => o,
                Err(SystemError::OptimalFailed { .. }) => {
                    failed += 1;
                    continue;
                }
                Err(e) => return Err(e.into()),
            };
            t_opt.push(s.elapsed().as_secs_f64());
            let s = Instant::now();
            let e = exact.steer(&x0, &x1, &SteerOptions::default())?;
            t_exact.push(s.elapsed().as_secs_f64());
            err_opt = err_opt.max(o.error);
            err_exact = err_exact.max(e.error);
            // The exact steering's energy at the same horizon.
            let base = control_energy(&e.controls) * e.controls.total_time() / opts.horizon;
            costs.push(o.cost);
            base_costs.push(base);
            ratios.push(o.cost / base);
        }
        if t_opt.is_empty() {
            continue;
        }
        let (ours, ours_spread) = median_mad(t_opt);
        let (baseline, baseline_spread) = median_mad(t_exact);
        rows.push(BenchRow {
            task: format!(
                "{}: minimum-energy steering per solve (median of {} solved, {failed} not converged) vs exact steering per solve",
                system.name(),
                count - failed
            ),
            ours: ours * 1e6,
            baseline: baseline * 1e6,
            unit: "us".into(),
            ratio: ours / baseline,
            our_error: Some(err_opt),
            baseline_error: Some(err_exact),
            ours_spread: Some(ours_spread * 1e6),
            baseline_spread: Some(baseline_spread * 1e6),
        });
        let (ratio, _) = median_mad(ratios);
        let (ours, _) = median_mad(costs);
        let (baseline, _) = median_mad(base_costs);
        rows.push(BenchRow {
            task: format!(
                "{}: energy int |u|^2 of the minimum-energy controls vs the exact steering's, T = 1 (medians; ratio: median of per-pair ratios)",
                system.name()
            ),
            ours,
            baseline,
            unit: "energy".into(),
            ratio,
            our_error: Some(err_opt),
            baseline_error: Some(err_exact),
            ours_spread: None,
            baseline_spread: None,
        });
    }
    Ok(())
}
