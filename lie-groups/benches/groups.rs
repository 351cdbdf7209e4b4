//! Benchmarks of `lie-groups`.
//!
//! - `derive/free-nilpotent:2,6/{first,second}`: what `lie group
//!   free-nilpotent:2,6 --coords first|second` computes: the exact laws
//!   ([`ExactGroup::new`]: BCH at step 6, and for the second kind the
//!   conversions between the kinds), `Ad(x)` and `R(x)`. Target: < 1 s each.
//! - `compose/rigid-body/...`: one product of two elements of `G_4`. The
//!   compiled exact laws `TypedExactGroup<RigidBodyAlgebra, SecondKind>::compose`
//!   and `TypedExactGroup<RigidBodyAlgebra, FirstKind>::compose` (target:
//!   < 50 ns), beside the baseline `NumericGroup::compose` through the 4 x 4 matrix
//!   representation (matrix exponentials and a logarithm, plus Newton's
//!   method in the second kind) in the same run, and, as a diagnostic, the
//!   compiled product evaluated by `CompiledPolys::eval_into` into a scratch
//!   buffer the caller owns.
//!
//! Before the measurements the operation counts of the compiled products
//! are printed.
//!
//! Run: `cargo bench -p lie-groups --bench groups -- --warm-up-time 1
//! --measurement-time 3`.

use std::hint::black_box;

use criterion::Criterion;
use lie_core::{RigidBodyAlgebra, catalogue};
use lie_groups::{
    Coordinates, ExactGroup, FirstKind, GroupLaw, MatrixRepresentation, NumericGroup, SecondKind,
    TypedExactGroup, TypedLieGroup,
};
use nalgebra::SVector;

/// Two elements of `G_4` of moderate size (the same for every method).
const X: [f64; 4] = [0.3, -0.2, 0.15, 0.4];
const Y: [f64; 4] = [-0.25, 0.35, -0.1, 0.2];

fn derive(c: &mut Criterion) {
    let g = catalogue::by_name("free-nilpotent:2,6").expect("a catalogue algebra");
    let mut group = c.benchmark_group("derive/free-nilpotent:2,6");
    group.sample_size(10);
    for (name, coords) in [
        ("first", Coordinates::First),
        ("second", Coordinates::second(g.dim())),
    ] {
        group.bench_function(name, |b| {
            b.iter(|| {
                let e = ExactGroup::new(black_box(&g), coords.clone()).expect("nilpotent");
                let ad = e.adjoint_law().len();
                let r = e.right_trivialized_law().len();
                black_box((e, ad, r))
            })
        });
    }
    group.finish();
}

fn compose(c: &mut Criterion) {
    let second = TypedExactGroup::<RigidBodyAlgebra, SecondKind>::new().expect("nilpotent");
    let first = TypedExactGroup::<RigidBodyAlgebra, FirstKind>::new().expect("nilpotent");
    let rep = MatrixRepresentation::builtin("rigid-body").expect("built in");
    let numeric_second = NumericGroup::new(rep.clone(), Coordinates::second(4));
    let numeric_first = NumericGroup::new(rep, Coordinates::First);
    let (x, y) = (SVector::<f64, 4>::from(X), SVector::<f64, 4>::from(Y));

    // The two methods compute the same product.
    for (exact, numeric) in [
        (
            second.compose(&x, &y).expect("exact"),
            numeric_second.compose(&X, &Y).expect("near e"),
        ),
        (
            first.compose(&x, &y).expect("exact"),
            numeric_first.compose(&X, &Y).expect("near e"),
        ),
    ] {
        let err = exact
            .iter()
            .zip(&numeric)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-12, "exact and numeric products differ by {err:e}");
    }

    let mut group = c.benchmark_group("compose/rigid-body");
    group.bench_function(
        "TypedExactGroup<RigidBodyAlgebra, SecondKind>::compose",
        |b| b.iter(|| second.compose(black_box(&x), black_box(&y))),
    );
    group.bench_function(
        "TypedExactGroup<RigidBodyAlgebra, FirstKind>::compose",
        |b| b.iter(|| first.compose(black_box(&x), black_box(&y))),
    );
    // Diagnostic: the same compiled polynomials evaluated with a scratch
    // buffer owned by the caller (no per-call zeroing of stack buffers).
    let compiled = second.dynamic().compiled_compose();
    let mut scratch = vec![0.0; compiled.scratch_len()];
    let mut out = [0.0; 4];
    let xy: Vec<f64> = X.iter().chain(&Y).copied().collect();
    group.bench_function(
        "CompiledPolys::eval_into (second kind, caller scratch)",
        |b| {
            b.iter(|| {
                compiled.eval_into(black_box(&xy), &mut scratch, &mut out);
                black_box(out)
            })
        },
    );
    group.bench_function("NumericGroup::compose (second kind, baseline)", |b| {
        b.iter(|| numeric_second.compose(black_box(&X), black_box(&Y)))
    });
    group.bench_function("NumericGroup::compose (first kind, baseline)", |b| {
        b.iter(|| numeric_first.compose(black_box(&X), black_box(&Y)))
    });
    group.finish();
}

fn report_operation_counts() {
    let second = TypedExactGroup::<RigidBodyAlgebra, SecondKind>::new().expect("nilpotent");
    let first = TypedExactGroup::<RigidBodyAlgebra, FirstKind>::new().expect("nilpotent");
    println!(
        "operation count of the compiled rigid-body product: second kind {}, first kind {}",
        second.dynamic().compiled_compose().operation_count(),
        first.dynamic().compiled_compose().operation_count()
    );
}

fn main() {
    report_operation_counts();
    let mut c = Criterion::default().configure_from_args();
    derive(&mut c);
    compose(&mut c);
    c.final_summary();
}
