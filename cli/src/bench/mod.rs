//! The benchmark suite behind `lie bench`: each of our methods beside a
//! baseline, in one process, on the same inputs (the random inputs and the
//! exact rational reference are in `inputs`).
//!
//! Every row reports our figure, the baseline's, their ratio and, where it
//! applies, the numerical error of each side. Times are medians over
//! repeated runs, with the spread (median absolute deviation) of each side
//! recorded too, because machines here are shared and one absolute time
//! means little. The rows:
//!
//! - exact propagation per piecewise-quadratic segment (segments of length
//!   1/2 to 1, coefficients multiples of 1/8 in `[-1, 1]`; 10^4 segments,
//!   10^3 with `quick`) vs the in-house Dormand–Prince 8(5,3) at rtol
//!   1e-10 on the same controls, for the rigid body and `chained:4`; ours is
//!   `batch::final_state`: the Wei–Norman closed form factored through
//!   the group, `v(t0 + s) = Q(U(a(c, s)), v(t0))`, compiled (Horner,
//!   shared subexpressions) and evaluated 16 segments side by side, see
//!   [`lie_reduction::Propagator::propagate_segments`], then the action.
//!   Errors against an exact rational reference (the unfactored closed
//!   form in rationals, segment by segment) on a 50-segment run;
//! - exact propagation vs its compiled operation count
//!   ([`lie_reduction::Propagator::operation_count`]: what one segment
//!   executes) at one operation per nanosecond;
//! - Wei–Norman derivation vs group-law derivation for `chained:N` and
//!   `free-nilpotent:2,S` over a range of sizes, and the fitted growth
//!   exponents in the dimension;
//! - the structure analysis of `lie algebra` (step, solvability, centre,
//!   the three series, the Killing form) of `chained:N` (N up to 400) and
//!   of abelian algebras (dimension up to 3000) vs one pass over their
//!   non-zero structure constants, and the fitted growth exponents in `N`
//!   (the table is sparse: the analysis costs what the non-zero entries
//!   cost);
//! - steering time per solve vs one exact simulation of its controls;
//! - batch propagation (`batch::final_states_in`, piecewise-constant
//!   controls) on 2 threads vs 1, the samples of the two alternating;
//! - beside it, the machine's own ceiling for that figure: the same number
//!   of jobs of pure arithmetic (no memory traffic, nothing shared) on the
//!   same two pools, measured in the same rounds, so that a speed-up below
//!   2x can be told apart from a machine that cannot give 2x at the time
//!   (others' work on a shared machine);
//! - elementary vector fields (full runs with SymPy installed): the car's
//!   flag to depth 4 in its original coordinates and the unicycle's Lie
//!   closure vs the same computations in SymPy
//!   (`python/bench/bench_fields_sympy.py`).
//!
//! Where the two sides of a row are timed, their samples alternate, so
//! that a load passing on the machine meets both, and each timed run
//! follows an untimed run of the same side.
//!
//! `lie bench --quick --json` runs the whole suite (the CLI tests check its
//! rows); [`run`] is the entry point.

mod fields;
mod inputs;
mod optimal;
mod planning;

use std::time::Instant;

use serde::Serialize;

use lie_core::catalogue;
use lie_groups::{Coordinates, ExactGroup};
use lie_reduction::WeiNorman;
use lie_systems::{
    Chained, ControlSystem, Controls, Method, RigidBody, SeededRng, SimOptions, SteerOptions,
    Steerer, batch, simulate, state_distance,
};

use rayon::prelude::*;

use optimal::optimal_rows;

use inputs::{exact_reference, random_controls, random_quadratic_controls};

use crate::CliError;

/// One row of the table.
#[derive(Clone, Debug, Serialize)]
pub(crate) struct BenchRow {
    /// What is measured.
    pub task: String,
    /// Our figure.
    pub ours: f64,
    /// The baseline's figure, same inputs, same process.
    pub baseline: f64,
    /// The unit of both figures.
    pub unit: String,
    /// `ours / baseline` (below 1: we are faster or smaller).
    pub ratio: f64,
    /// Our numerical error, where it applies.
    pub our_error: Option<f64>,
    /// The baseline's numerical error, where it applies.
    pub baseline_error: Option<f64>,
    /// Spread (median absolute deviation) of our timing, same unit.
    pub ours_spread: Option<f64>,
    /// Spread of the baseline's timing.
    pub baseline_spread: Option<f64>,
}

/// Median and median absolute deviation of `runs` timings of `f`, each
/// divided by `per` (seconds per unit).
fn time<F: FnMut()>(mut f: F, runs: usize, per: f64) -> (f64, f64) {
    median_mad(
        (0..runs.max(1))
            .map(|_| {
                let s = Instant::now();
                f();
                s.elapsed().as_secs_f64() / per
            })
            .collect(),
    )
}

/// Median and median absolute deviation (of a non-empty sample).
fn median_mad(mut t: Vec<f64>) -> (f64, f64) {
    t.sort_by(|a, b| a.total_cmp(b));
    let med = t[t.len() / 2];
    let mut dev: Vec<f64> = t.iter().map(|x| (x - med).abs()).collect();
    dev.sort_by(|a, b| a.total_cmp(b));
    (med, dev[dev.len() / 2])
}

fn propagation_rows(
    system: &dyn ControlSystem,
    quick: bool,
    rows: &mut Vec<BenchRow>,
) -> Result<(), CliError> {
    let ls = system.exact().lie_system().expect("a Lie system");
    let n = system.state_names().len();
    let mut rng = SeededRng::from_state(0x2545_F491_4F6C_DD1D);
    let segments = if quick { 1000 } else { 10_000 };
    let controls = random_quadratic_controls(&mut rng, segments)?;
    let x0: Vec<f64> = (0..n).map(|_| rng.grid(-1.0, 1.0, 8.0)).collect();
    let direct_opts = SimOptions::new(Method::Direct)
        .samples(1)?
        .tolerances(1e-10, 1e-12)?;
    let runs = if quick { 5 } else { 11 };
    // The two sides alternate (the baseline on the first five rounds), so
    // that a passing load on the shared machine meets both; each timed run
    // follows an untimed one of the same side, so that neither is timed
    // with caches the other has just filled.
    let (mut ours_t, mut base_t) = (Vec::new(), Vec::new());
    let mut ours_run = || {
        std::hint::black_box(batch::final_state(ls, &x0, &controls).expect("valid"));
    };
    let mut base_run = || {
        std::hint::black_box(simulate(system, &x0, &controls, &direct_opts).expect("valid"));
    };
    for r in 0..runs {
        ours_run();
        ours_t.push(time(&mut ours_run, 1, segments as f64).0);
        if r < 5 {
            base_run();
            base_t.push(time(&mut base_run, 1, segments as f64).0);
        }
    }
    let ((ours, ours_sd), (base, base_sd)) = (median_mad(ours_t), median_mad(base_t));
    // Errors on a shorter run against exact rational arithmetic.
    let short = random_quadratic_controls(&mut rng, 50)?;
    let reference = exact_reference(ls, &x0, &short)?;
    let mut exact = batch::final_state(ls, &x0, &short)?;
    system.domain().normalise(&mut exact);
    let direct = simulate(system, &x0, &short, &direct_opts)?;
    let mut reference_n = reference.clone();
    system.domain().normalise(&mut reference_n);
    let our_error = state_distance(system.domain().periodic_coordinates(), &exact, &reference_n);
    let base_error = state_distance(
        system.domain().periodic_coordinates(),
        direct.final_state(),
        &reference_n,
    );
    rows.push(BenchRow {
        task: format!(
            "{}: propagation per piecewise-quadratic segment, exact vs DOP853 rtol 1e-10",
            system.name()
        ),
        ours: ours * 1e9,
        baseline: base * 1e9,
        unit: "ns/segment".into(),
        ratio: ours / base,
        our_error: Some(our_error),
        baseline_error: Some(base_error),
        ours_spread: Some(ours_sd * 1e9),
        baseline_spread: Some(base_sd * 1e9),
    });
    // What one segment executes: the rescaled coefficients, the increment
    // and the group product (`Propagator::operation_count`).
    let ops = ls.propagator(2)?.operation_count() as f64;
    rows.push(BenchRow {
        task: format!(
            "{}: exact propagation vs its operation count at 1 op/ns",
            system.name()
        ),
        ours: ours * 1e9,
        baseline: ops,
        unit: "ns/segment".into(),
        ratio: ours * 1e9 / ops,
        our_error: None,
        baseline_error: None,
        ours_spread: Some(ours_sd * 1e9),
        baseline_spread: None,
    });
    Ok(())
}

/// Least-squares slope of `log y` against `log x`.
fn growth_exponent(points: &[(f64, f64)]) -> f64 {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .map(|(x, y)| (x.ln(), y.max(1e-12).ln()))
        .collect();
    let n = pts.len() as f64;
    let (sx, sy) = pts.iter().fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (mx, my) = (sx / n, sy / n);
    let (num, den) = pts.iter().fold((0.0, 0.0), |(a, b), (x, y)| {
        (a + (x - mx) * (y - my), b + (x - mx) * (x - mx))
    });
    if den > 0.0 { num / den } else { 0.0 }
}

fn derivation_rows(quick: bool, rows: &mut Vec<BenchRow>) -> Result<(), CliError> {
    let families: Vec<(&str, Vec<String>)> = vec![
        (
            "chained:N",
            (if quick {
                vec![4, 8, 12]
            } else {
                vec![4, 6, 8, 10, 12]
            })
            .into_iter()
            .map(|n| format!("chained:{n}"))
            .collect(),
        ),
        (
            "free-nilpotent:2,S",
            (if quick {
                vec![3, 4, 5]
            } else {
                vec![2, 3, 4, 5]
            })
            .into_iter()
            .map(|s| format!("free-nilpotent:2,{s}"))
            .collect(),
        ),
    ];
    let runs = if quick { 3 } else { 7 };
    for (family, names) in families {
        let mut wn_pts = Vec::new();
        let mut gl_pts = Vec::new();
        for name in &names {
            let g = catalogue::by_name(name)?;
            let (wn, wn_sd) = time(
                || {
                    std::hint::black_box(
                        WeiNorman::builder(&g)
                            .adapted_order()
                            .build()
                            .expect("nilpotent"),
                    );
                },
                runs,
                1.0,
            );
            let (gl, gl_sd) = time(
                || {
                    std::hint::black_box(
                        ExactGroup::new(&g, Coordinates::second(g.dim())).expect("nilpotent"),
                    );
                },
                runs,
                1.0,
            );
            wn_pts.push((g.dim() as f64, wn));
            gl_pts.push((g.dim() as f64, gl));
            rows.push(BenchRow {
                task: format!(
                    "{name} (dim {}): Wei-Norman derivation vs group-law derivation",
                    g.dim()
                ),
                ours: wn * 1e3,
                baseline: gl * 1e3,
                unit: "ms".into(),
                ratio: wn / gl,
                our_error: None,
                baseline_error: None,
                ours_spread: Some(wn_sd * 1e3),
                baseline_spread: Some(gl_sd * 1e3),
            });
        }
        rows.push(growth_row(
            format!("{family}: fitted growth exponent in the dimension, Wei-Norman vs group law"),
            &wn_pts,
            &gl_pts,
        ));
    }
    Ok(())
}

/// The row of the fitted growth exponents of two sides measured at the
/// same sizes.
fn growth_row(task: String, ours: &[(f64, f64)], baseline: &[(f64, f64)]) -> BenchRow {
    let (a, b) = (growth_exponent(ours), growth_exponent(baseline));
    BenchRow {
        task,
        ours: a,
        baseline: b,
        unit: "exponent".into(),
        ratio: a / b,
        our_error: None,
        baseline_error: None,
        ours_spread: None,
        baseline_spread: None,
    }
}

/// The structure theory `lie algebra` prints (step, solvability, centre,
/// the three series, the Killing form by its non-zero entries, as `lie
/// algebra` computes it) of `g`.
fn analyse(g: &lie_core::LieAlgebra) -> usize {
    let mut k = g.step().unwrap_or(0);
    k += usize::from(g.is_solvable());
    k += g.center().dim();
    k += g.derived_series().len() + g.lower_central_series().len();
    k += g.upper_central_series().len();
    k + g.killing_form_entries().len()
}

/// The analysis of `chained:N` and of the abelian algebra of dimension `N`
/// at growing `N`, against one pass over the non-zero structure constants
/// (reading the table), and the fitted growth exponents of both.
fn analysis_rows(quick: bool, rows: &mut Vec<BenchRow>) -> Result<(), CliError> {
    let sizes: Vec<usize> = if quick {
        vec![20, 40, 80]
    } else {
        vec![50, 100, 200, 400]
    };
    let abelian_sizes: Vec<usize> = if quick {
        vec![100, 200, 400]
    } else {
        vec![375, 750, 1500, 3000]
    };
    let runs = if quick { 3 } else { 5 };
    let abelian = |n: usize| -> Result<lie_core::LieAlgebra, CliError> {
        let names: Vec<String> = (1..=n).map(|i| format!("e{i}")).collect();
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        Ok(lie_core::LieAlgebra::from_brackets(
            &format!("abelian:{n}"),
            &refs,
            &[],
        )?)
    };
    for family in ["chained:N", "abelian:N"] {
        let mut ours_pts = Vec::new();
        let mut base_pts = Vec::new();
        let list = if family == "chained:N" {
            &sizes
        } else {
            &abelian_sizes
        };
        for &n in list {
            let g = if family == "chained:N" {
                catalogue::chained(n)?
            } else {
                abelian(n)?
            };
            let (ours, ours_sd) = time(
                || {
                    std::hint::black_box(analyse(&g));
                },
                runs,
                1.0,
            );
            let (base, base_sd) = time(
                || {
                    std::hint::black_box(g.nonzero_brackets().len() + g.dim());
                },
                runs,
                1.0,
            );
            ours_pts.push((n as f64, ours));
            base_pts.push((n as f64, base.max(1e-9)));
            rows.push(BenchRow {
                task: format!(
                    "{} (dim {n}): structure analysis vs one pass over the non-zero structure constants",
                    g.name()
                ),
                ours: ours * 1e3,
                baseline: base * 1e3,
                unit: "ms".into(),
                ratio: ours / base.max(1e-9),
                our_error: None,
                baseline_error: None,
                ours_spread: Some(ours_sd * 1e3),
                baseline_spread: Some(base_sd * 1e3),
            });
        }
        rows.push(growth_row(
            format!(
                "{family}: fitted growth exponent in N, structure analysis vs reading the table"
            ),
            &ours_pts,
            &base_pts,
        ));
    }
    Ok(())
}

fn steering_rows(quick: bool, rows: &mut Vec<BenchRow>) -> Result<(), CliError> {
    let systems: Vec<Box<dyn ControlSystem>> = vec![
        Box::new(RigidBody::new()),
        Box::new(Chained::new(4)?),
        Box::new(Chained::new(6)?),
    ];
    let pairs = if quick { 50 } else { 300 };
    for system in &systems {
        let steerer = Steerer::new(system.as_ref())?;
        let n = system.state_names().len();
        let mut rng = SeededRng::from_state(0x9E37_79B9_7F4A_7C15);
        let jobs: Vec<(Vec<f64>, Vec<f64>)> = (0..pairs)
            .map(|_| {
                (
                    (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect(),
                    (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect(),
                )
            })
            .collect();
        let mut solve_times = Vec::new();
        let mut sim_times = Vec::new();
        let mut worst: f64 = 0.0;
        let opts = SimOptions::new(Method::Exact).samples(1)?;
        for (x0, x1) in &jobs {
            let s = Instant::now();
            let r = steerer.steer(x0, x1, &SteerOptions::default())?;
            solve_times.push(s.elapsed().as_secs_f64());
            worst = worst.max(r.error);
            let s = Instant::now();
            std::hint::black_box(simulate(system.as_ref(), x0, &r.controls, &opts)?);
            sim_times.push(s.elapsed().as_secs_f64());
        }
        solve_times.sort_by(|a, b| a.total_cmp(b));
        sim_times.sort_by(|a, b| a.total_cmp(b));
        let (ours, base) = (solve_times[pairs / 2], sim_times[pairs / 2]);
        rows.push(BenchRow {
            task: format!("{}: exact steering per solve (median of {pairs}) vs one exact simulation of its controls", system.name()),
            ours: ours * 1e6,
            baseline: base * 1e6,
            unit: "us".into(),
            ratio: ours / base,
            our_error: Some(worst),
            baseline_error: None,
            ours_spread: None,
            baseline_spread: None,
        });
    }
    Ok(())
}

fn batch_rows(quick: bool, rows: &mut Vec<BenchRow>) -> Result<(), CliError> {
    let rb = RigidBody::new();
    let ls = rb.lie_system();
    let mut rng = SeededRng::from_state(77);
    let count = if quick { 400 } else { 2000 };
    let jobs: Vec<(Vec<f64>, Controls)> = (0..count)
        .map(|_| {
            Ok((
                (0..3).map(|_| rng.grid(-1.0, 1.0, 8.0)).collect(),
                random_controls(&mut rng, 100)?,
            ))
        })
        .collect::<Result<_, CliError>>()?;
    let runs = if quick { 5 } else { 9 };
    // Each sample repeats the batch so that it lasts a few milliseconds
    // (thread wake-up is then negligible), and the one- and two-thread
    // samples alternate, so that both see the same machine: it is shared,
    // and a load that comes and goes would otherwise favour one side.
    let reps = if quick { 4 } else { 2 };
    let (p1, p2) = (batch::pool(1)?, batch::pool(2)?);
    let mut samples: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
    // The machine's own ceiling, measured alongside: the same split of a
    // pure arithmetic loop (no memory traffic, nothing shared) into jobs.
    let arithmetic = |job: u64| {
        let mut x = [job as f64, 1.0, 2.0, 3.0];
        for _ in 0..20_000 {
            for v in x.iter_mut() {
                *v = *v * 0.999_999 + 1e-7;
            }
        }
        x.iter().sum::<f64>()
    };
    let mut reference: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
    for _ in 0..runs {
        for (k, p) in [&p1, &p2].into_iter().enumerate() {
            let run = || {
                for _ in 0..reps {
                    std::hint::black_box(batch::final_states_in(p, ls, &jobs));
                }
            };
            run();
            samples[k].push(time(run, 1, (count * reps) as f64).0);
            let run = || {
                p.install(|| {
                    std::hint::black_box(
                        (0..count)
                            .into_par_iter()
                            .with_min_len(32)
                            .map(|j| arithmetic(j as u64))
                            .sum::<f64>(),
                    )
                });
            };
            run();
            reference[k].push(time(run, 1, count as f64).0);
        }
    }
    let [one, two] = samples;
    let ((one, one_sd), (two, two_sd)) = (median_mad(one), median_mad(two));
    let [r_one, r_two] = reference;
    let ((r_one, r_one_sd), (r_two, r_two_sd)) = (median_mad(r_one), median_mad(r_two));
    rows.push(BenchRow {
        task: format!("rigid-body: batch propagation of {count} trajectories x 100 segments, 2 threads vs 1 (ratio < 1: speed-up {:.2}x)", one / two),
        ours: two * 1e6,
        baseline: one * 1e6,
        unit: "us/trajectory".into(),
        ratio: two / one,
        our_error: None,
        baseline_error: None,
        ours_spread: Some(two_sd * 1e6),
        baseline_spread: Some(one_sd * 1e6),
    });
    rows.push(BenchRow {
        task: format!("machine reference: {count} jobs of pure arithmetic, 2 threads vs 1, alongside the batch (ratio < 1: speed-up {:.2}x)", r_one / r_two),
        ours: r_two * 1e6,
        baseline: r_one * 1e6,
        unit: "us/job".into(),
        ratio: r_two / r_one,
        our_error: None,
        baseline_error: None,
        ours_spread: Some(r_two_sd * 1e6),
        baseline_spread: Some(r_one_sd * 1e6),
    });
    Ok(())
}

/// Runs the whole suite (`quick`: smaller sizes, for tests and CI;
/// `seeds`: per scene of the planning rows).
///
/// # Errors
///
/// Any error of the methods measured (none are expected).
pub(crate) fn run(quick: bool, seeds: Option<u64>) -> Result<Vec<BenchRow>, CliError> {
    let mut rows = Vec::new();
    propagation_rows(&RigidBody::new(), quick, &mut rows)?;
    propagation_rows(&Chained::new(4)?, quick, &mut rows)?;
    derivation_rows(quick, &mut rows)?;
    analysis_rows(quick, &mut rows)?;
    steering_rows(quick, &mut rows)?;
    batch_rows(quick, &mut rows)?;
    optimal_rows(quick, &mut rows)?;
    fields::field_rows(quick, &mut rows)?;
    planning::planning_rows(quick, seeds, &mut rows)?;
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn growth_exponent_of_a_power_law() {
        let pts: Vec<(f64, f64)> = [2.0f64, 4.0, 8.0]
            .iter()
            .map(|&x| (x, 3.0 * x.powf(2.5)))
            .collect();
        assert!((growth_exponent(&pts) - 2.5).abs() < 1e-12);
    }

    #[test]
    fn the_rational_reference_agrees_with_the_compiled_closed_form() {
        let rb = RigidBody::new();
        let ls = rb.lie_system();
        let mut rng = SeededRng::from_state(5);
        let c = random_controls(&mut rng, 20).unwrap();
        let x0 = [0.5, -0.25, 0.125];
        let exact = batch::final_state(ls, &x0, &c).unwrap();
        let reference = exact_reference(ls, &x0, &c).unwrap();
        for (a, b) in exact.iter().zip(&reference) {
            assert!((a - b).abs() < 1e-12, "{a} vs {b}");
        }
    }
}
