//! Criterion benches of the exact structure theory of `lie-core`.
//!
//! - `build/free-nilpotent:2,6`: building the 23-dimensional free nilpotent
//!   algebra on two generators of step 6 from the catalogue (Lyndon basis,
//!   structure constants, validation of antisymmetry and Jacobi);
//! - `analysis/free-nilpotent:2,6` and `analysis/chained:12`: building the
//!   algebra from the catalogue *and* its full structure (brackets, series,
//!   centre, nilpotent / solvable, step, Killing form), i.e. what
//!   `lie algebra` computes.
//!
//! Each should be well under 100 ms in release:
//! `cargo bench -p lie-core --bench analysis -- --warm-up-time 1 --measurement-time 3`.

use std::hint::black_box;

use criterion::{Criterion, criterion_main};
use lie_core::{LieAlgebra, catalogue};

fn build(c: &mut Criterion) {
    c.bench_function("build/free-nilpotent:2,6", |b| {
        b.iter(|| {
            let g = catalogue::by_name(black_box("free-nilpotent:2,6")).expect("valid name");
            assert_eq!(g.dim(), 23);
            g
        })
    });
}

fn analysis(c: &mut Criterion) {
    for (name, dim) in [("free-nilpotent:2,6", 23), ("chained:12", 12)] {
        c.bench_function(&format!("analysis/{name}"), |b| {
            b.iter(|| {
                let g = catalogue::by_name(black_box(name)).expect("valid name");
                assert_eq!(g.dim(), dim);
                structure(&g)
            })
        });
    }
}

/// Everything `lie algebra` reports, computed by the algebra.
fn structure(g: &LieAlgebra) -> impl Sized + use<> {
    (
        g.nonzero_brackets(),
        g.step(),
        g.is_solvable(),
        g.center(),
        g.derived_series(),
        g.lower_central_series(),
        g.upper_central_series(),
        g.killing_form(),
    )
}

/// The group lives in a private module: `criterion_group!` defines a `pub fn`
/// without documentation, which the workspace's `missing_docs` would reject.
mod group {
    criterion::criterion_group!(benches, super::build, super::analysis);
}

criterion_main!(group::benches);
