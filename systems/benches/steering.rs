//! Criterion benches of exact steering in `lie-systems` (the target: a
//! median time per solve under 50 microseconds).
//!
//! For each nilpotent system — `brockett`, `rigid-body`, `chained:3..6` and
//! the `kinematic-car` through its chained coordinates (wheelbases 1 and
//! 2.7) — a fixed set of random start/goal pairs ([`SeededRng`], the
//! plain xorshift64 from a fixed state; `[-1, 1]^n`, for the car `x, y` in `[-1, 1]` and `theta, phi` in
//! `[-1.2, 1.2]`):
//!
//! - `steer/<system>`: one [`Steerer::steer`] with the default
//!   options per iteration, cycling through [`BENCH_PAIRS`] pairs (the
//!   steerer is derived once, outside the loop);
//! - `exact-simulation/<system>`: the same-process baseline, one
//!   [`simulate`] with [`Method::Exact`] (`samples = 1`) of the controls
//!   found for those pairs.
//!
//! The setup (stderr) steers [`REPORT_PAIRS`] pairs per system, timing each
//! solve on its own, and prints the solved count, the worst exact endpoint
//! error (the steerer's own and an independent exact simulation), the
//! worst direct re-simulation error ([`Method::Direct`], `rtol = 1e-13`,
//! `atol = 1e-15`), and the median, p99 and largest time per solve.
//!
//! `cargo bench -p lie-systems --bench steering -- --warm-up-time 1 --measurement-time 3`

use std::hint::black_box;
use std::time::Instant;

use criterion::{Criterion, criterion_main};
use lie_systems::{
    Brockett, Chained, ControlSystem, Controls, KinematicCar, Method, RigidBody, SeededRng,
    SimOptions, SteerOptions, Steerer, simulate, wrap_angle,
};

/// Pairs per system in the criterion loops.
const BENCH_PAIRS: usize = 100;
/// Pairs per system in the setup's report.
const REPORT_PAIRS: usize = 1000;

fn systems() -> Vec<(&'static str, Box<dyn ControlSystem>)> {
    let mut out: Vec<(&'static str, Box<dyn ControlSystem>)> = vec![
        ("brockett", Box::new(Brockett::new())),
        ("rigid-body", Box::new(RigidBody::new())),
    ];
    for (name, n) in [
        ("chained:3", 3),
        ("chained:4", 4),
        ("chained:5", 5),
        ("chained:6", 6),
    ] {
        out.push((name, Box::new(Chained::new(n).expect("3 <= n <= 24"))));
    }
    out.push(("car:1", Box::new(KinematicCar::new(1.0).expect("l > 0"))));
    out.push(("car:2.7", Box::new(KinematicCar::new(2.7).expect("l > 0"))));
    out
}

fn random_pairs(sys: &dyn ControlSystem, count: usize) -> Vec<(Vec<f64>, Vec<f64>)> {
    let n = sys.state_names().len();
    let car = sys.exact().feedback().is_some();
    let mut rng = SeededRng::from_state(0x2545_F491_4F6C_DD1D);
    let mut state = || {
        let mut x: Vec<f64> = (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect();
        if car {
            x[2] *= 1.2;
            x[3] *= 1.2;
        }
        x
    };
    (0..count).map(|_| (state(), state())).collect()
}

/// Max-norm distance, the periodic coordinates modulo `2 pi`.
fn dist(sys: &dyn ControlSystem, a: &[f64], b: &[f64]) -> f64 {
    let periodic = sys.domain().periodic_coordinates();
    a.iter()
        .zip(b)
        .enumerate()
        .map(|(i, (p, q))| {
            if periodic.contains(&i) {
                wrap_angle(p - q).abs()
            } else {
                (p - q).abs()
            }
        })
        .fold(0.0, f64::max)
}

fn sim_options(method: Method) -> SimOptions {
    SimOptions::new(method)
        .samples(1)
        .and_then(|o| o.tolerances(1e-13, 1e-15))
        .expect("valid options")
}

fn final_state(
    sys: &dyn ControlSystem,
    x0: &[f64],
    u: &Controls,
    opts: &SimOptions,
) -> Option<Vec<f64>> {
    simulate(sys, x0, u, opts)
        .ok()
        .map(|t| t.final_state().to_vec())
}

/// The setup's report for one system (see the module docs).
fn report(name: &str, sys: &dyn ControlSystem, steer: &Steerer<'_>) {
    let opts = SteerOptions::default();
    let (exact_opts, direct_opts) = (sim_options(Method::Exact), sim_options(Method::Direct));
    let mut times = Vec::with_capacity(REPORT_PAIRS);
    let (mut solved, mut reported, mut exact, mut direct) = (0, 0.0f64, 0.0f64, 0.0f64);
    for (x0, x1) in random_pairs(sys, REPORT_PAIRS) {
        let start = Instant::now();
        let r = steer.steer(black_box(&x0), black_box(&x1), &opts);
        times.push(start.elapsed().as_secs_f64());
        let Ok(r) = r else { continue };
        solved += 1;
        reported = reported.max(r.error);
        let e = final_state(sys, &x0, &r.controls, &exact_opts)
            .map_or(f64::INFINITY, |x| dist(sys, &x, &x1));
        let d = final_state(sys, &x0, &r.controls, &direct_opts)
            .map_or(f64::INFINITY, |x| dist(sys, &x, &x1));
        exact = exact.max(e);
        direct = direct.max(d);
    }
    times.sort_by(f64::total_cmp);
    let at = |q: f64| times[((times.len() - 1) as f64 * q).round() as usize] * 1e6;
    eprintln!(
        "{name:>10}: solved {solved}/{REPORT_PAIRS}; worst exact error {reported:.2e} (steerer), \
         {exact:.2e} (exact simulation); worst direct {direct:.2e}; per solve median {:.1} us, \
         p99 {:.1} us, max {:.1} us",
        at(0.5),
        at(0.99),
        at(1.0)
    );
}

fn steering(c: &mut Criterion) {
    let systems = systems();
    let steerers: Vec<Steerer<'_>> = systems
        .iter()
        .map(|(name, s)| Steerer::new(s.as_ref()).unwrap_or_else(|e| panic!("{name}: {e}")))
        .collect();
    eprintln!("steering, {REPORT_PAIRS} random pairs per system (default options):");
    for ((name, sys), steer) in systems.iter().zip(&steerers) {
        report(name, sys.as_ref(), steer);
    }

    let opts = SteerOptions::default();
    let exact_opts = sim_options(Method::Exact);
    for ((name, sys), steer) in systems.iter().zip(&steerers) {
        let sys = sys.as_ref();
        let pairs = random_pairs(sys, BENCH_PAIRS);
        let controls: Vec<Controls> = pairs
            .iter()
            .map(|(x0, x1)| {
                steer
                    .steer(x0, x1, &opts)
                    .unwrap_or_else(|e| panic!("{name}: {x0:?} -> {x1:?}: {e}"))
                    .controls
            })
            .collect();
        let mut i = 0;
        c.bench_function(&format!("steer/{name}"), |b| {
            b.iter(|| {
                let (x0, x1) = &pairs[i % BENCH_PAIRS];
                i += 1;
                steer.steer(black_box(x0), black_box(x1), &opts)
            })
        });
        let mut i = 0;
        c.bench_function(&format!("exact-simulation/{name}"), |b| {
            b.iter(|| {
                let k = i % BENCH_PAIRS;
                i += 1;
                simulate(
                    sys,
                    black_box(&pairs[k].0),
                    black_box(&controls[k]),
                    &exact_opts,
                )
            })
        });
    }
}

/// The group lives in a private module: `criterion_group!` defines a `pub fn`
/// without documentation, which the workspace's `missing_docs` would reject.
mod group {
    criterion::criterion_group!(benches, super::steering);
}

criterion_main!(group::benches);
