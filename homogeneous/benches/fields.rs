//! Criterion benches of elementary vector fields in `lie-homogeneous`.
//!
//! - `fields/car-flag-depth-4`: the paper's car in its original
//!   coordinates, `Y1 = d_x + tan(theta) d_y + tan(phi) sec(theta)
//!   d_theta`, `Y2 = d_phi`: its flag to depth 4 (generic growth vector
//!   (2, 3, 4)) by [`controllability`];
//! - `fields/unicycle-closure`: the unicycle's Lie closure (se(2)) by
//!   [`lie_closure`];
//! - `fields/car-not-closing-64`: the car's closure up to 64 fields, the
//!   error naming the bracket that leaves the span (the incremental span).
//!
//! The same computations in SymPy: `python3
//! python/bench/bench_fields_sympy.py` (and `lie bench` puts both side by
//! side when SymPy is installed).
//!
//! `cargo bench -p lie-homogeneous --bench fields -- --warm-up-time 1 --measurement-time 3`.

use std::hint::black_box;

use criterion::Criterion;
use lie_homogeneous::{VectorField, controllability, lie_closure};

fn fields(c: &mut Criterion) {
    let s = ["x", "y", "theta", "phi"];
    let car = [
        VectorField::parse(&s, &["1", "tan(theta)", "tan(phi)*sec(theta)", "0"]).unwrap(),
        VectorField::parse(&s, &["0", "0", "0", "1"]).unwrap(),
    ];
    let u = ["x", "y", "th"];
    let unicycle = [
        VectorField::parse(&u, &["cos(th)", "sin(th)", "0"]).unwrap(),
        VectorField::parse(&u, &["0", "0", "1"]).unwrap(),
    ];
    let mut group = c.benchmark_group("fields");
    group.bench_function("car-flag-depth-4", |b| {
        b.iter(|| {
            black_box(
                controllability(&car, 4, None)
                    .unwrap()
                    .generic_growth_vector,
            )
        })
    });
    group.bench_function("unicycle-closure", |b| {
        b.iter(|| black_box(lie_closure(&unicycle, 64).unwrap().fields.len()))
    });
    group.bench_function("car-not-closing-64", |b| {
        b.iter(|| black_box(lie_closure(&car, 64).unwrap_err()))
    });
    group.finish();
}

/// The group lives in a private module: `criterion_group!` defines a `pub fn`
/// without documentation, which the workspace's `missing_docs` would reject.
mod group {
    criterion::criterion_group!(benches, super::fields);
}

fn main() {
    group::benches();
    criterion::Criterion::default()
        .configure_from_args()
        .final_summary();
}
