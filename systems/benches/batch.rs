//! Criterion benches of batch propagation (the target: two threads give at
//! least 1.7x one thread) and of the derivations' growth with the
//! dimension (Wei–Norman vs group law for `chained:N`).
//!
//! - `batch/<threads>`: the exact final states of 500 rigid-body
//!   trajectories of 100 piecewise-constant segments each, on a reusable
//!   rayon pool of 1 or 2 threads ([`batch::final_states_in`]: per-thread
//!   buffers, the propagator lent to the workers, no lock per job); the
//!   ratio of the two is the speed-up. On a shared machine compare it with
//!   the "machine reference" row of `lie bench`, measured in the same rounds.
//! - `derive/wei-norman/chained:N` and `derive/group-law/chained:N`,
//!   `N = 4, 8, 12`: [`WeiNorman::builder`] with an adapted order beside [`ExactGroup::new`] in
//!   coordinates of the second kind, on the same algebra.
//!
//! `cargo bench -p lie-systems --bench batch -- --warm-up-time 1 --measurement-time 3`

use std::hint::black_box;

use criterion::{Criterion, criterion_main};
use lie_core::catalogue;
use lie_groups::{Coordinates, ExactGroup};
use lie_reduction::WeiNorman;
use lie_systems::{Controls, RigidBody, SeededRng, batch};

fn benches(c: &mut Criterion) {
    let rb = RigidBody::new();
    let ls = rb.lie_system();
    // Deterministic pseudo-random values in `[-1, 1)`.
    let mut rng = SeededRng::from_state(0x1234_5678_9ABC_DEF1);
    let mut next = || rng.uniform(-1.0, 1.0);
    let jobs: Vec<(Vec<f64>, Controls)> = (0..500)
        .map(|_| {
            let pieces: Vec<(f64, Vec<f64>)> = (0..100)
                .map(|_| (0.1 + 0.05 * next(), vec![next(), next()]))
                .collect();
            let x0 = vec![next(), next(), next()];
            (x0, Controls::constant(&pieces).expect("valid controls"))
        })
        .collect();
    for threads in [1, 2] {
        let pool = batch::pool(threads).expect("a thread pool");
        c.bench_function(&format!("batch/{threads}"), |b| {
            b.iter(|| batch::final_states_in(&pool, ls, black_box(&jobs)))
        });
    }
    for n in [4, 8, 12] {
        let g = catalogue::chained(n).expect("N >= 3");
        c.bench_function(&format!("derive/wei-norman/chained:{n}"), |b| {
            b.iter(|| {
                WeiNorman::builder(black_box(&g))
                    .adapted_order()
                    .build()
                    .expect("nilpotent")
            })
        });
        c.bench_function(&format!("derive/group-law/chained:{n}"), |b| {
            b.iter(|| ExactGroup::new(black_box(&g), Coordinates::second(n)).expect("nilpotent"))
        });
    }
}

/// The group lives in a private module: `criterion_group!` defines a `pub fn`
/// without documentation, which the workspace's `missing_docs` would reject.
mod group {
    criterion::criterion_group!(benches, super::benches);
}

criterion_main!(group::benches);
