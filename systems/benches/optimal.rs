//! Criterion benches of minimum-energy steering ([`OptimalSteerer`]).
//!
//! For `brockett` (closed form), `rigid-body`, `chained:4`, the
//! `kinematic-car` (chained inputs) and `chained:5`, the random pairs of
//! `lie bench`
//! ([`SeededRng`] from a fixed state; `[-1, 1]^n`, `[-0.5, 0.5]^n` for the
//! car; pairs whose shooting does not converge are left out and counted):
//!
//! - `optimal/<system>`: one [`OptimalSteerer::steer`] (horizon 1, local
//!   checks off) per iteration, cycling through the pairs;
//! - `exact-steering/<system>`: the same-process baseline, one
//!   [`Steerer::steer`] on the same pairs.
//!
//! The setup (stderr) prints, per system, the quartiles and the maximum
//! of the time per solve over the pairs (each the median of five
//! solves), with the atlas of extremals ([`OptimalOptions::atlas`], the
//! default) and without it (the same-process baseline, interleaved), the
//! quartiles of their per-pair ratio, the pairs solved, the worst endpoint error, the median
//! energies of both controls at the same horizon and the median of their
//! per-pair ratio, and the median and total of the flow integrations per
//! solve ([`OptimalResult::work`](lie_systems::OptimalResult::work),
//! load-independent). `OPTIMAL_BENCH_SYSTEMS=rigid-body,car` restricts the
//! run to the systems whose names contain one of the words;
//! `OPTIMAL_BENCH_COSTS=1` also prints every solved pair's cost, its
//! integrations and its local optimality (one more solve with the checks
//! on), to compare two builds pair by pair.
//!
//! `cargo bench -p lie-systems --bench optimal -- --warm-up-time 1 --measurement-time 3`

use std::hint::black_box;
use std::time::Instant;

use criterion::{Criterion, criterion_main};
use lie_systems::{
    Brockett, Chained, ControlSystem, KinematicCar, OptimalOptions, OptimalSteerer, RigidBody,
    SeededRng, SteerOptions, Steerer, control_energy,
};

/// Pairs per system.
const PAIRS: usize = 20;

fn systems() -> Vec<(&'static str, Box<dyn ControlSystem>, f64)> {
    vec![
        ("brockett", Box::new(Brockett::new()), 1.0),
        ("rigid-body", Box::new(RigidBody::new()), 1.0),
        ("chained:4", Box::new(Chained::new(4).expect("n = 4")), 1.0),
        (
            "kinematic-car",
            Box::new(KinematicCar::new(1.0).expect("wheelbase 1")),
            0.5,
        ),
        ("chained:5", Box::new(Chained::new(5).expect("n = 5")), 1.0),
    ]
}

fn optimal(c: &mut Criterion) {
    let opts = OptimalOptions {
        check_local: false,
        ..OptimalOptions::default()
    };
    let only = std::env::var("OPTIMAL_BENCH_SYSTEMS").ok();
    let print_costs = std::env::var_os("OPTIMAL_BENCH_COSTS").is_some();
    for (name, sys, r) in systems() {
        if only.as_ref().is_some_and(|o| {
            !o.split(',')
                .map(str::trim)
                .any(|w| !w.is_empty() && name.contains(w))
        }) {
            continue;
        }
        let sys = sys.as_ref();
        let n = sys.state_names().len();
        let mut rng = SeededRng::from_state(0x0971_3A1B_5EED_0001);
        let pairs: Vec<(Vec<f64>, Vec<f64>)> = (0..PAIRS)
            .map(|_| {
                (
                    (0..n).map(|_| rng.uniform(-r, r)).collect(),
                    (0..n).map(|_| rng.uniform(-r, r)).collect(),
                )
            })
            .collect();
        let opt = OptimalSteerer::new(sys).expect("a nilpotent system");
        let exact = Steerer::new(sys).expect("a nilpotent system");
        let mut worst = 0.0f64;
        let (mut ratios, mut costs, mut base_costs) = (Vec::new(), Vec::new(), Vec::new());
        let mut solved = Vec::new();
        let mut times = Vec::new();
        let mut listing = Vec::new();
        let (mut works, mut work_list, mut local_list) = (Vec::new(), Vec::new(), Vec::new());
        let uncharted = OptimalOptions {
            atlas: false,
            ..opts.clone()
        };
        let (mut times_off, mut time_ratios) = (Vec::new(), Vec::new());
        for (i, (x0, x1)) in pairs.iter().enumerate() {
            // The median of five solves of the pair, with the atlas and
            // without, interleaved.
            let time = |o: &OptimalOptions| {
                let s = Instant::now();
                let _ = black_box(opt.steer(x0, x1, o));
                s.elapsed().as_secs_f64()
            };
            let (mut on, mut off): (Vec<f64>, Vec<f64>) =
                (0..5).map(|_| (time(&opts), time(&uncharted))).unzip();
            on.sort_by(|a, b| a.total_cmp(b));
            off.sort_by(|a, b| a.total_cmp(b));
            times.push(on[2]);
            times_off.push(off[2]);
            time_ratios.push(on[2] / off[2]);
            let Ok(o) = opt.steer(x0, x1, &opts) else {
                listing.push(format!("{i}:-"));
                work_list.push(format!("{i}:-"));
                local_list.push(format!("{i}:-"));
                continue;
            };
            solved.push((x0.clone(), x1.clone()));
            let e = exact
                .steer(x0, x1, &SteerOptions::default())
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            worst = worst.max(o.error);
            let base = control_energy(&e.controls) * e.controls.total_time();
            ratios.push(o.cost / base);
            costs.push(o.cost);
            // The shortest form that reads back to the same f64.
            listing.push(format!("{i}:{:e}", o.cost));
            works.push(o.work as f64);
            work_list.push(format!("{i}:{}", o.work));
            if print_costs {
                let checked = OptimalOptions {
                    check_local: true,
                    ..opts.clone()
                };
                let local = opt
                    .steer(x0, x1, &checked)
                    .map_or_else(|e| format!("error {e}"), |r| r.local_optimality.to_string());
                local_list.push(format!("{i}:{local}"));
            }
            base_costs.push(base);
        }
        if solved.is_empty() {
            eprintln!("{name}: no pair solved");
            continue;
        }
        if print_costs {
            eprintln!("{name}: costs {}", listing.join(" "));
            eprintln!("{name}: integrations {}", work_list.join(" "));
            eprintln!("{name}: local optimality {}", local_list.join(", "));
        }
        let median = |mut v: Vec<f64>| {
            v.sort_by(|a, b| a.total_cmp(b));
            v[v.len() / 2]
        };
        let quartiles = |times: &[f64]| {
            let mut t = times.to_vec();
            t.sort_by(|a, b| a.total_cmp(b));
            [
                t[t.len() / 4],
                t[t.len() / 2],
                t[3 * t.len() / 4],
                t[t.len() - 1],
            ]
        };
        for (label, t) in [("", &times), (" without the atlas", &times_off)] {
            let q = quartiles(t);
            eprintln!(
                "{name}: time per solve{label} over the {PAIRS} pairs, ms: quartiles {:.3} / {:.3} (median) / {:.3}, max {:.3}",
                q[0] * 1e3,
                q[1] * 1e3,
                q[2] * 1e3,
                q[3] * 1e3
            );
        }
        let mut r = time_ratios.clone();
        r.sort_by(|a, b| a.total_cmp(b));
        eprintln!(
            "{name}: time with the atlas / without, per pair: quartiles {:.3} / {:.3} (median) / {:.3}",
            r[r.len() / 4],
            r[r.len() / 2],
            r[3 * r.len() / 4]
        );
        eprintln!(
            "{name}: flow integrations per solve: median {}, total {}",
            median(works.clone()),
            works.iter().sum::<f64>()
        );
        eprintln!(
            "{name}: {} of {PAIRS} solved, worst endpoint error {worst:.2e}, median energy optimal {:.4} vs exact steering {:.4}, median ratio {:.4}",
            solved.len(),
            median(costs),
            median(base_costs),
            median(ratios)
        );
        let pairs = solved;
        let count = pairs.len();
        let mut i = 0;
        c.bench_function(&format!("optimal/{name}"), |b| {
            b.iter(|| {
                let (x0, x1) = &pairs[i % count];
                i += 1;
                opt.steer(black_box(x0), black_box(x1), &opts)
            })
        });
        let mut i = 0;
        c.bench_function(&format!("exact-steering/{name}"), |b| {
            b.iter(|| {
                let (x0, x1) = &pairs[i % count];
                i += 1;
                exact.steer(black_box(x0), black_box(x1), &SteerOptions::default())
            })
        });
    }
}

/// The group lives in a private module: `criterion_group!` defines a `pub fn`
/// without documentation, which the workspace's `missing_docs` would reject.
mod group {
    criterion::criterion_group!(benches, super::optimal);
}

criterion_main!(group::benches);
