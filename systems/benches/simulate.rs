//! Criterion benches of simulation in `lie-systems`: exact propagation
//! against direct integration on the same controls.
//!
//! The planar rigid body with two oscillators (syst_plan_rb_two_oscil) under
//! `10^4` piecewise-constant segments (durations in `[0.01, 0.1]`, values in
//! `[-1, 1]`, a fixed pseudo-random sequence), only the final state produced:
//!
//! - `rigid-body/exact`: [`simulate`] with [`Method::Exact`] and `samples =
//!   1` (Wei–Norman by quadratures, one compiled propagator step per
//!   segment, then the action `x(T) = Phi(-v(T), x0)`);
//! - `rigid-body/exact-solve-v`: the same through the [`LieSystem`] alone,
//!   `solve_v` with `times = [T]` and the action;
//! - `rigid-body/direct`: [`Method::Direct`] (adaptive Dormand–Prince 8(5,3)
//!   on the original equations, segment by segment) with `rtol = 1e-10`.
//!
//! The setup prints (stderr) the max-norm error of each final state (the
//! angle modulo `2 pi`) against three references: the closed form of each
//! constant segment accumulated with compensated sums (independent of both
//! methods), the direct solution at `rtol = 1e-13`, and the exact one.
//!
//! The target is the exact simulation under 2 ms:
//! `cargo bench -p lie-systems --bench simulate -- --warm-up-time 1 --measurement-time 5`.
//!
//! The row "propagation per piecewise-quadratic segment" of `lie bench`
//! has its benches here too, on the same kind of
//! inputs (`10^3` segments of length in `[1/2, 1]`, coefficients multiples of
//! `1/8` in `[-1, 1]`), with throughput in segments:
//!
//! - `quadratic/<system>/exact`: [`batch::final_state`] (the factored
//!   closed form, 16 segments side by side), for `rigid-body` and
//!   `chained:4`; target: at least 100x faster per segment than
//! - `quadratic/<system>/dop853`: [`simulate`] with [`Method::Direct`] at
//!   `rtol = 1e-10`, `atol = 1e-12` (the baseline, unchanged).
//!
//! [`LieSystem`]: lie_systems::LieSystem

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_main};
use lie_systems::{
    Chained, ControlSystem, Controls, Method, RigidBody, SeededRng, SimOptions, batch, simulate,
    wrap_angle,
};

const SEGMENTS: usize = 10_000;
const X0: [f64; 3] = [0.3, -0.2, 0.1];

fn controls() -> Controls {
    let mut rng = SeededRng::new(2024);
    let pieces: Vec<(f64, Vec<f64>)> = (0..SEGMENTS)
        .map(|_| {
            let d = rng.uniform(0.01, 0.1);
            (d, vec![rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)])
        })
        .collect();
    Controls::constant(&pieces).expect("valid controls")
}

fn options(method: Method, rtol: f64) -> SimOptions {
    SimOptions::new(method)
        .samples(1)
        .and_then(|o| o.tolerances(rtol, 1e-14))
        .expect("valid options")
}

fn final_state(rb: &RigidBody, u: &Controls, opts: &SimOptions) -> Vec<f64> {
    simulate(rb, &X0, u, opts)
        .expect("the rigid body is defined everywhere")
        .final_state()
        .to_vec()
}

/// An independent reference: on a segment with constant `b`, integrating
/// (syst_plan_rb_two_oscil) by hand, `x1(s) = x1 + b1 s`, `x2(s) = x2 + b2 s`
/// and `theta(s) = theta + b2 (x1^2 s + x1 b1 s^2 + b1^2 s^3 / 3) -
/// b1 (x2^2 s + x2 b2 s^2 + b2^2 s^3 / 3)`; accumulated over the segments
/// with compensated (Kahan–Babuska) sums.
fn closed_form_reference(u: &Controls) -> Vec<f64> {
    let mut x = [X0[0], X0[1], X0[2]];
    let mut comp = [0.0f64; 3];
    for seg in u.segments() {
        let s = seg.duration();
        let (b1, b2) = (seg.inputs()[0].eval(0.0), seg.inputs()[1].eval(0.0));
        let (x1, x2) = (x[0], x[1]);
        let dth = b2 * (x1 * x1 * s + x1 * b1 * s * s + b1 * b1 * s.powi(3) / 3.0)
            - b1 * (x2 * x2 * s + x2 * b2 * s * s + b2 * b2 * s.powi(3) / 3.0);
        for (i, d) in [b1 * s, b2 * s, dth].into_iter().enumerate() {
            let t = x[i] + d;
            comp[i] += if x[i].abs() >= d.abs() {
                (x[i] - t) + d
            } else {
                (d - t) + x[i]
            };
            x[i] = t;
        }
    }
    let mut out: Vec<f64> = (0..3).map(|i| x[i] + comp[i]).collect();
    out[2] = wrap_angle(out[2]);
    out
}

/// Max-norm distance, the angle (component 2) modulo `2 pi`.
fn error(a: &[f64], b: &[f64]) -> f64 {
    (0..3)
        .map(|i| {
            let d = a[i] - b[i];
            if i == 2 { wrap_angle(d).abs() } else { d.abs() }
        })
        .fold(0.0, f64::max)
}

fn rigid_body(c: &mut Criterion) {
    let rb = RigidBody::new();
    let u = controls();
    let total = u.total_time();
    let exact_opts = options(Method::Exact, 1e-12);
    let direct_opts = options(Method::Direct, 1e-10);

    // Accuracy, once, in the setup.
    let exact = final_state(&rb, &u, &exact_opts);
    let direct = final_state(&rb, &u, &direct_opts);
    let reference = final_state(&rb, &u, &options(Method::Direct, 1e-13));
    let ls = rb.lie_system();
    let raw = ls.solve(&X0, &u, &[total]).expect("valid controls");
    eprintln!(
        "rigid-body, {SEGMENTS} segments, T = {total:.3}: final state {exact:?} \
         (unwrapped theta = {:.6})",
        raw[0][2]
    );
    let closed = closed_form_reference(&u);
    eprintln!(
        "  error vs the closed form per segment: exact {:.3e}, direct rtol 1e-10 {:.3e}, direct rtol 1e-13 {:.3e}",
        error(&exact, &closed),
        error(&direct, &closed),
        error(&reference, &closed)
    );
    eprintln!(
        "  error vs direct rtol 1e-13: exact {:.3e}, direct rtol 1e-10 {:.3e}",
        error(&exact, &reference),
        error(&direct, &reference)
    );
    eprintln!(
        "  error vs exact: direct rtol 1e-10 {:.3e}, direct rtol 1e-13 {:.3e}",
        error(&direct, &exact),
        error(&reference, &exact)
    );

    c.bench_function("rigid-body/exact", |b| {
        b.iter(|| final_state(&rb, black_box(&u), &exact_opts))
    });
    c.bench_function("rigid-body/exact-solve-v", |b| {
        b.iter(|| {
            let v = ls.solve_v(black_box(&u), &[total]).expect("valid controls");
            ls.point(&v[0], &X0)
        })
    });
    c.bench_function("rigid-body/direct", |b| {
        b.iter(|| final_state(&rb, black_box(&u), &direct_opts))
    });
}

/// Piecewise-quadratic controls: `count` segments of length in `[1/2, 1]`,
/// coefficients multiples of `1/8` in `[-1, 1]` (as in `lie bench`).
fn quadratic_controls(count: usize) -> Controls {
    SeededRng::from_state(0x2545_F491_4F6C_DD1D)
        .dyadic_controls(count, 2, 2, [0.5, 1.0])
        .expect("valid controls")
}

fn quadratic(c: &mut Criterion) {
    const COUNT: usize = 1000;
    let u = quadratic_controls(COUNT);
    let systems: Vec<Box<dyn ControlSystem>> = vec![
        Box::new(RigidBody::new()),
        Box::new(Chained::new(4).expect("N >= 3")),
    ];
    let direct_opts = SimOptions::new(Method::Direct)
        .samples(1)
        .and_then(|o| o.tolerances(1e-10, 1e-12))
        .expect("valid options");
    let mut group = c.benchmark_group("quadratic");
    group.throughput(Throughput::Elements(COUNT as u64));
    for system in &systems {
        let ls = system.exact().lie_system().expect("a Lie system");
        let x0: Vec<f64> = X0
            .iter()
            .chain(&[0.4])
            .take(system.state_names().len())
            .copied()
            .collect();
        let name = system.name();
        group.bench_function(format!("{name}/exact"), |b| {
            b.iter(|| batch::final_state(ls, black_box(&x0), black_box(&u)).expect("valid"))
        });
        group.bench_function(format!("{name}/dop853"), |b| {
            b.iter(|| {
                simulate(system.as_ref(), black_box(&x0), black_box(&u), &direct_opts)
                    .expect("valid")
            })
        });
    }
    group.finish();
}

/// The group lives in a private module: `criterion_group!` defines a `pub fn`
/// without documentation, which the workspace's `missing_docs` would reject.
mod group {
    criterion::criterion_group!(benches, super::rigid_body, super::quadratic);
}

criterion_main!(group::benches);
