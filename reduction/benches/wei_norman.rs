//! Criterion benches of `lie-reduction`.
//!
//! - `derive_wei_norman/chained:12` and `derive_wei_norman/free-nilpotent:2,5`:
//!   deriving the exact Wei–Norman system (basis order, inputs `a1, a2`)
//!   from the structure constants (target: under 50 ms each);
//! - `derive_propagator/rigid-body/degree-{0,1}`: deriving and compiling
//!   the closed-form propagator of the rigid body's system
//!   (sist_vs_rb_two_oscil) for piecewise-constant and piecewise-linear
//!   controls;
//! - `propagate/rigid-body/exact`: exact propagation through one
//!   piecewise-constant segment with [`Propagator::propagate_into`] and
//!   preallocated buffers (target: under 100 ns), beside its baseline
//!   `propagate/rigid-body/dop853`, the adaptive Dormand–Prince 8(5,3)
//!   integration of the same Wei–Norman system through the same segment
//!   at `rtol = 1e-12`.
//!
//! - `propagate_segments/rigid-body/degree-2`: `10^3` piecewise-quadratic
//!   segments through [`Propagator::propagate_segments`] (the factored form,
//!   16 segments side by side), beside
//!   `propagate_segments/rigid-body/degree-2-one-by-one`, the same segments
//!   through [`Propagator::propagate_into`] one after the other; throughput
//!   in segments.
//!
//! Before the benches run, the operation count of the compiled rigid-body
//! propagator (factored, as executed, and the closed form compiled whole)
//! and the error of each propagation method on the benched segment
//! (against the paper's closed form (sol_vs__rb_two_oscil)) are printed.
//!
//! `cargo bench -p lie-reduction --bench wei_norman -- --warm-up-time 1 --measurement-time 3`.

use std::hint::black_box;

use criterion::{Criterion, Throughput};
use lie_core::{CompiledPolys, LieAlgebra, catalogue};
use lie_ode::{self as ode, Options};
use lie_reduction::PropagationScratch;
use lie_reduction::{Propagator, WeiNorman};

/// The benched segment: `b = (B1, B2)` for a duration `S`.
const B1: f64 = 0.7;
const B2: f64 = -0.3;
const S: f64 = 0.9;
const V0: [f64; 4] = [0.25, -0.5, 0.125, 1.0];

fn rigid_body() -> (LieAlgebra, WeiNorman) {
    let g = catalogue::rigid_body();
    let wn = WeiNorman::builder(&g)
        .inputs(&[0, 1])
        .build()
        .expect("the rigid body's system");
    (g, wn)
}

/// (sol_vs__rb_two_oscil) continued from `V0` through the segment with
/// constant controls: `v1 = w1 + b1 s`, `v2 = w2 + b2 s`,
/// `v3 = w3 + int b2 v1`, `v4 = w4 + int b2 v1 (v1/2 + v2)`.
fn closed_form() -> [f64; 4] {
    let [w1, w2, w3, w4] = V0;
    let (b1, b2, s) = (B1, B2, S);
    let v3 = w3 + b2 * (w1 * s + b1 * s * s / 2.0);
    // int_0^s b2 (w1 + b1 r) ((w1 + b1 r)/2 + w2 + b2 r) dr
    let (a0, a1) = (w1, b1);
    let (c0, c1) = (w1 / 2.0 + w2, b1 / 2.0 + b2);
    let v4 =
        w4 + b2 * (a0 * c0 * s + (a0 * c1 + a1 * c0) * s * s / 2.0 + a1 * c1 * s.powi(3) / 3.0);
    [w1 + b1 * s, w2 + b2 * s, v3, v4]
}

/// The baseline: the Wei–Norman system compiled once, integrated by DOP853
/// through the segment.
struct Baseline(CompiledPolys);

impl Baseline {
    fn new(wn: &WeiNorman) -> Baseline {
        let vars: Vec<_> = wn
            .v_vars()
            .iter()
            .chain(&wn.b_vars()[..2])
            .copied()
            .collect();
        Baseline(CompiledPolys::new(wn.equations(), &vars).expect("polynomial system"))
    }

    fn run(&self, opts: &Options) -> ode::Solution {
        let mut input = [0.0; 6];
        let rhs = |_t: f64, v: &[f64], dv: &mut [f64]| -> Result<(), String> {
            input[..4].copy_from_slice(v);
            input[4] = B1;
            input[5] = B2;
            self.0.eval_to(&input, dv);
            Ok(())
        };
        ode::integrate(rhs, 0.0, &V0, S, opts).expect("integration")
    }
}

fn tight() -> Options {
    Options {
        rtol: 1e-12,
        atol: 1e-12,
        ..Options::default()
    }
}

fn max_error(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
}

fn report() {
    let (_, wn) = rigid_body();
    for degree in [0, 1, 2] {
        let prop = Propagator::new(&wn, degree).expect("propagator");
        println!(
            "rigid-body propagator, degree {degree}: {} floating-point operations per segment \
             (factored: {}; the closed form compiled whole: {}, {} terms)",
            prop.operation_count(),
            prop.is_factored(),
            prop.compiled().operation_count(),
            prop.compiled().term_count(),
        );
    }
    let prop = Propagator::new(&wn, 0).expect("propagator");
    let exact = prop
        .propagate(&V0, &[vec![B1], vec![B2]], S)
        .expect("propagation");
    let reference = closed_form();
    let sol = Baseline::new(&wn).run(&tight());
    println!(
        "one segment: exact propagator error {:.1e}; dop853 (rtol 1e-12) error {:.1e} with {} evaluations",
        max_error(&exact, &reference),
        max_error(&sol.y, &reference),
        sol.evaluations
    );
}

fn derive_wei_norman(c: &mut Criterion) {
    for (name, dim) in [("chained:12", 12), ("free-nilpotent:2,5", 14)] {
        let g = catalogue::by_name(name).expect("catalogue name");
        assert_eq!(g.dim(), dim);
        c.bench_function(&format!("derive_wei_norman/{name}"), |b| {
            b.iter(|| {
                let wn = WeiNorman::builder(black_box(&g))
                    .inputs(&[0, 1])
                    .build()
                    .expect("derivation");
                assert!(wn.quadratures());
                wn
            })
        });
    }
}

fn derive_propagator(c: &mut Criterion) {
    let (_, wn) = rigid_body();
    for degree in [0, 1] {
        c.bench_function(
            &format!("derive_propagator/rigid-body/degree-{degree}"),
            |b| b.iter(|| Propagator::new(black_box(&wn), black_box(degree)).expect("propagator")),
        );
    }
}

fn propagate(c: &mut Criterion) {
    let (_, wn) = rigid_body();
    let prop = Propagator::new(&wn, 0).expect("propagator");
    let coefficients = vec![vec![B1], vec![B2]];
    let mut input = vec![0.0; prop.input_len()];
    let mut out = [0.0; 4];
    c.bench_function("propagate/rigid-body/exact", |b| {
        b.iter(|| {
            prop.propagate_into(
                black_box(&V0),
                black_box(&coefficients),
                black_box(S),
                &mut input,
                &mut out,
            );
            black_box(out[3])
        })
    });
    let opts = tight();
    let baseline = Baseline::new(&wn);
    c.bench_function("propagate/rigid-body/dop853", |b| {
        b.iter(|| baseline.run(black_box(&opts)).y[3])
    });
}

fn propagate_segments(c: &mut Criterion) {
    const COUNT: usize = 1000;
    let (_, wn) = rigid_body();
    let prop = Propagator::new(&wn, 2).expect("propagator");
    // Fixed pseudo-random segments: length in [1/2, 1], coefficients in [-1, 1].
    let mut state = 0x2545_F491_4F6C_DD1Du64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let segments: Vec<(f64, Vec<Vec<f64>>)> = (0..COUNT)
        .map(|_| {
            let s = 0.5 + 0.5 * next();
            let c = (0..2)
                .map(|_| (0..3).map(|_| 2.0 * next() - 1.0).collect())
                .collect();
            (s, c)
        })
        .collect();
    let mut group = c.benchmark_group("propagate_segments");
    group.throughput(Throughput::Elements(COUNT as u64));
    let mut work = PropagationScratch::default();
    let mut out = [0.0; 4];
    group.bench_function("rigid-body/degree-2", |b| {
        b.iter(|| {
            prop.propagate_segments(
                black_box(&V0),
                COUNT,
                |j, c| {
                    let (s, coefficients) = &segments[j];
                    for (chunk, p) in c.chunks_exact_mut(3).zip(coefficients) {
                        chunk.copy_from_slice(p);
                    }
                    *s
                },
                &mut work,
                &mut out,
            );
            black_box(out[3])
        })
    });
    let mut input = vec![0.0; prop.input_len()];
    group.bench_function("rigid-body/degree-2-one-by-one", |b| {
        b.iter(|| {
            let (mut v, mut next) = (V0, [0.0; 4]);
            for (s, coefficients) in &segments {
                prop.propagate_into(&v, coefficients, *s, &mut input, &mut next);
                std::mem::swap(&mut v, &mut next);
            }
            black_box(v[3])
        })
    });
    group.finish();
}

/// The group lives in a private module: `criterion_group!` defines a `pub fn`
/// without documentation, which the workspace's `missing_docs` would reject.
mod group {
    criterion::criterion_group!(
        benches,
        super::derive_wei_norman,
        super::derive_propagator,
        super::propagate,
        super::propagate_segments
    );
}

fn main() {
    report();
    group::benches();
    Criterion::default().configure_from_args().final_summary();
}
