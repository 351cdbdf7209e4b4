//! The fast propagation paths against the closed form they replace (the
//! exact propagation that is meant to run at least 100x faster than
//! Dormand–Prince).
//!
//! [`Propagator`] no longer evaluates the closed form `v(t0 + s) =
//! P(v(t0), c, s)` whole: it factors it through the group, `v(t0 + s) =
//! Q(U(a), v(t0))`, with `U = P(0, ., 1)` at the coordinates `a(c, s)` of
//! the rescaled inputs `s b_k(s tau)` (monomial or shifted Legendre basis;
//! weighted homogeneity) and `Q` the group product in Wei–Norman
//! coordinates; it compiles the three pieces (Horner factoring, shared
//! subexpressions), and [`Propagator::propagate_segments`] runs many
//! segments side by side and composes the runs by associativity. Here, for
//! the rigid body, `chained:4`, the Brockett integrator and the free
//! nilpotent algebras `free-nilpotent:2,3` and `free-nilpotent:3,2`, at
//! control degrees 0, 1 and 2:
//!
//! - *exactly, as polynomials over Q*: `U(a(c, s)) = P(0, c, s)` and
//!   `Q(P(0, c, s), w) = P(w, c, s)` (the factorisation `g(t0 + s) = U(s)
//!   g(t0)`), `Q(u, 0) = u`, `Q(0, w) = w`, and the time absent from `U`;
//! - *in `f64`, at random points* (proptest, bounded strategies):
//!   [`Propagator::propagate_into`] against the compiled closed form
//!   ([`Propagator::compiled`]), and [`Propagator::propagate_segments`]
//!   against segment-by-segment propagation, for segment counts below, at
//!   and above the lane threshold, and over several blocks;
//! - [`CompiledPolys`] (both forms: lanes and one point at a time) against
//!   [`Poly::eval_f64`] on the closed forms themselves;
//! - [`lie_systems::batch`] (reused buffers, pools, mixed control degrees,
//!   Fourier inputs, bad jobs) against [`lie_systems::LieSystem::solve`].

use std::collections::HashMap;
use std::sync::{Arc, LazyLock};

use lie_core::{CompiledPolys, Poly, Var, catalogue};
use lie_reduction::{LANES, PropagationScratch};
use lie_reduction::{Propagator, UPoly, WeiNorman};
use lie_systems::{
    Brockett, Chained, ControlSegment, ControlSystem, Controls, Input, RigidBody, batch,
};
use proptest::prelude::*;

/// The systems and degrees under test: `(name, degree, propagator)`.
static PROPAGATORS: LazyLock<Vec<(String, usize, Arc<Propagator>)>> = LazyLock::new(|| {
    let mut out = Vec::new();
    let systems: Vec<Box<dyn ControlSystem>> = vec![
        Box::new(RigidBody::new()),
        Box::new(Chained::new(4).expect("N >= 3")),
        Box::new(Brockett::new()),
    ];
    for s in &systems {
        let ls = s.exact().lie_system().expect("a Lie system");
        for degree in 0..=2 {
            out.push((
                s.name().to_string(),
                degree,
                ls.propagator(degree).expect("nilpotent"),
            ));
        }
    }
    for (name, generators) in [("free-nilpotent:2,3", 2), ("free-nilpotent:3,2", 3)] {
        let g = catalogue::by_name(name).expect("catalogue name");
        let inputs: Vec<usize> = (0..generators).collect();
        let wn = WeiNorman::builder(&g)
            .adapted_order()
            .inputs(&inputs)
            .build()
            .expect("nilpotent");
        for degree in 0..=2 {
            out.push((
                name.to_string(),
                degree,
                Arc::new(Propagator::new(&wn, degree).expect("by quadratures")),
            ));
        }
    }
    out
});

/// The number of inputs (the `c<k>_<d>` of the closed form; the inputs
/// are the first basis elements).
fn n_inputs(p: &Propagator) -> usize {
    let cf = p.closed_form();
    let mut k = 0;
    for q in &cf {
        for v in q.variables() {
            if let Some(rest) = v.name().strip_prefix('c') {
                let idx: usize = rest.split('_').next().unwrap().parse().unwrap();
                k = k.max(idx);
            }
        }
    }
    k
}

#[test]
fn every_system_is_factored_and_cheaper() {
    for (name, degree, p) in PROPAGATORS.iter() {
        assert!(p.is_factored(), "{name} degree {degree}");
        let (factored, whole) = (p.operation_count(), p.compiled().operation_count());
        // The factored form pays for rescaling the coefficients (one
        // product per coefficient at least); beyond constant controls it is
        // the cheaper, by far at degree 2.
        assert!(
            factored <= whole + n_inputs(p) * (degree + 1),
            "{name} degree {degree}: {factored} vs {whole}"
        );
        if *degree > 0 {
            assert!(
                factored < whole,
                "{name} degree {degree}: {factored} vs {whole}"
            );
        }
    }
    let rigid = &PROPAGATORS[2].2;
    assert!(3 * rigid.operation_count() < 2 * rigid.compiled().operation_count());
}

fn at_zero(n: usize) -> HashMap<Var, Poly> {
    (1..=n)
        .map(|i| (Var::new(&format!("w{i}")), Poly::zero()))
        .collect()
}

#[test]
fn the_increment_is_the_closed_form_from_zero_exactly() {
    for (name, degree, p) in PROPAGATORS.iter() {
        let closed = p.closed_form();
        let f = p.factored_form().expect("factored");
        let from_zero: Vec<Poly> = closed
            .iter()
            .map(|q| q.substitute(&at_zero(closed.len())))
            .collect();
        // U(a(c, s)) = P(0, c, s): the time scaled out (weighted
        // homogeneity) and the change of basis, in rationals.
        let d1 = degree + 1;
        let a: HashMap<Var, Poly> = f
            .coefficients
            .iter()
            .enumerate()
            .map(|(j, q)| (Var::new(&format!("a{}_{}", j / d1 + 1, j % d1)), q.clone()))
            .collect();
        let composed: Vec<Poly> = f.increment.iter().map(|q| q.substitute(&a)).collect();
        assert_eq!(composed, from_zero, "{name} degree {degree}");
        // The top coefficient is c_(k,d) s^(d+1) in both bases.
        let top = Poly::parse(&format!("c1_{degree}*s^{d1}")).unwrap();
        assert_eq!(f.coefficients[*degree], top, "{name} degree {degree}");
        // The time does not occur in U.
        assert!(f.increment.iter().all(|q| !q.contains_var(Var::new("s"))));
        if *degree > 0 && name == "rigid-body" {
            assert!(f.legendre, "the Legendre basis is the shorter here");
        }
    }
}

#[test]
fn the_factored_form_is_the_closed_form_exactly() {
    for (name, degree, p) in PROPAGATORS.iter() {
        let closed = p.closed_form();
        let n = closed.len();
        let f = p.factored_form().expect("factored");
        let u: HashMap<Var, Poly> = (1..=n)
            .map(|i| {
                (
                    Var::new(&format!("u{i}")),
                    closed[i - 1].substitute(&at_zero(n)),
                )
            })
            .collect();
        let composed: Vec<Poly> = f.product.iter().map(|q| q.substitute(&u)).collect();
        assert_eq!(composed, closed, "{name} degree {degree}");
        // Q(u, 0) = u and Q(0, w) = w: the identity is 0.
        let u0: HashMap<Var, Poly> = (1..=n)
            .map(|j| (Var::new(&format!("u{j}")), Poly::zero()))
            .collect();
        for (i, qi) in f.product.iter().enumerate() {
            assert_eq!(
                qi.substitute(&at_zero(n)),
                Poly::named(&format!("u{}", i + 1))
            );
            assert_eq!(qi.substitute(&u0), Poly::named(&format!("w{}", i + 1)));
        }
    }
}

#[test]
fn horner_programs_agree_with_term_by_term_evaluation() {
    for (name, degree, p) in PROPAGATORS.iter() {
        let closed = p.closed_form();
        let mut vars: Vec<Var> = closed.iter().flat_map(|q| q.variables()).collect();
        vars.sort();
        vars.dedup();
        let c = CompiledPolys::new(&closed, &vars).unwrap();
        // Horner: about two operations per term; expanded: a product per
        // monomial, a multiply-add per term.
        assert!(
            c.lane_operation_count() <= 3 * c.term_count(),
            "{name} {degree}"
        );
        assert!(
            c.lane_operation_count() <= c.operation_count(),
            "{name} {degree}"
        );
        let x: Vec<f64> = (0..vars.len())
            .map(|i| ((i * 37 % 17) as f64 - 8.0) / 8.0)
            .collect();
        let got = c.eval(&x);
        let mut lanes = vec![[0.0; 3]; vars.len()];
        for (i, l) in lanes.iter_mut().enumerate() {
            *l = [x[i], 0.5 * x[i], -x[i]];
        }
        let mut scratch = vec![[0.0; 3]; c.scratch_len()];
        let mut out = vec![[0.0; 3]; closed.len()];
        c.eval_lanes(&lanes, &mut scratch, &mut out);
        let half: Vec<f64> = x.iter().map(|v| 0.5 * v).collect();
        let neg: Vec<f64> = x.iter().map(|v| -v).collect();
        for (k, q) in closed.iter().enumerate() {
            let want = q.eval_f64(&vars, &x).unwrap();
            let tol = 1e-13 * want.abs().max(1.0);
            assert!(
                (got[k] - want).abs() <= tol,
                "{name} {degree}: {} vs {want}",
                got[k]
            );
            assert!((out[k][0] - want).abs() <= tol, "{name} {degree}");
            for (l, pt) in [(1, &half), (2, &neg)] {
                let want = q.eval_f64(&vars, pt).unwrap();
                assert!((out[k][l] - want).abs() <= 1e-13 * want.abs().max(1.0));
            }
        }
    }
}

fn close(a: &[f64], b: &[f64], tol: f64) -> Result<(), TestCaseError> {
    for (x, y) in a.iter().zip(b) {
        prop_assert!(
            lie_tests::support::close(*x, *y, tol),
            "{a:?} vs {b:?} (tolerance {tol:e})"
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(lie_tests::support::config(64))]

    #[test]
    fn propagate_into_is_the_compiled_closed_form(
        which in 0..15usize,
        v0 in prop::collection::vec(-2.0..2.0f64, 14),
        c in prop::collection::vec(-2.0..2.0f64, 9),
        s in 0.0..1.5f64,
    ) {
        let (_, degree, p) = &PROPAGATORS[which];
        let n = p.closed_form().len();
        let k = n_inputs(p);
        let d1 = degree + 1;
        let coefficients: Vec<Vec<f64>> = (0..k).map(|i| c[i * d1..(i + 1) * d1].to_vec()).collect();
        let mut input = vec![0.0; p.input_len()];
        let mut out = vec![0.0; n];
        p.propagate_into(&v0[..n], &coefficients, s, &mut input, &mut out);
        let mut x: Vec<f64> = v0[..n].to_vec();
        x.extend(coefficients.iter().flatten());
        x.push(s);
        let want = p.compiled().eval(&x);
        close(&out, &want, 1e-12)?;
        // The checked entry point gives the same.
        prop_assert_eq!(p.propagate(&v0[..n], &coefficients, s).unwrap(), out);
    }

    #[test]
    fn propagate_segments_is_segment_by_segment(
        which in 0..15usize,
        v0 in prop::collection::vec(-1.0..1.0f64, 14),
        count in 0..(5 * LANES),
        seed in any::<u64>(),
    ) {
        let (_, degree, p) = &PROPAGATORS[which];
        let n = p.closed_form().len();
        let k = n_inputs(p);
        let d1 = degree + 1;
        let value = |j: usize, i: usize| {
            let h = (seed ^ (j as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15))
                .wrapping_mul(i as u64 * 2 + 1)
                .rotate_left(17);
            (h >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let segs: Vec<(f64, Vec<f64>)> = (0..count)
            .map(|j| (0.25 + 0.5 * value(j, 99).abs(), (0..k * d1).map(|i| value(j, i)).collect()))
            .collect();
        let mut work = PropagationScratch::default();
        let mut fast = vec![0.0; n];
        p.propagate_segments(&v0[..n], count, |j, c| {
            c.copy_from_slice(&segs[j].1);
            segs[j].0
        }, &mut work, &mut fast);
        let mut v = v0[..n].to_vec();
        let mut next = vec![0.0; n];
        let mut input = vec![0.0; p.input_len()];
        for (s, c) in &segs {
            let coefficients: Vec<Vec<f64>> = c.chunks(d1).map(<[f64]>::to_vec).collect();
            p.propagate_into(&v, &coefficients, *s, &mut input, &mut next);
            std::mem::swap(&mut v, &mut next);
        }
        let scale = v.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        close(&fast, &v, 1e-12 * scale)?;
        // The scratch is reusable, across propagators too.
        let mut again = vec![0.0; n];
        p.propagate_segments(&v0[..n], count, |j, c| {
            c.copy_from_slice(&segs[j].1);
            segs[j].0
        }, &mut work, &mut again);
        prop_assert_eq!(again, fast);
    }
}

#[test]
fn long_runs_go_through_several_blocks() {
    // Blocks of 1024 segments, a last block of 20 (one segment at a time)
    // or of 976 (in lanes).
    let (_, _, p) = &PROPAGATORS[2];
    let segs: Vec<(f64, [f64; 6])> = (0..3000)
        .map(|j| {
            let x = (j as f64 * 0.618_033_988_75).fract();
            (0.5 + 0.5 * x, [x - 0.5, 0.25, -x, 0.5 - x, x * x, -0.125])
        })
        .collect();
    for count in [1024, 1025, 2068, 3000] {
        let mut work = PropagationScratch::default();
        let mut fast = vec![0.0; 4];
        p.propagate_segments(
            &[0.5, -0.25, 0.125, 1.0],
            count,
            |j, c| {
                c.copy_from_slice(&segs[j].1);
                segs[j].0
            },
            &mut work,
            &mut fast,
        );
        let (mut v, mut next) = (vec![0.5, -0.25, 0.125, 1.0], vec![0.0; 4]);
        let mut input = vec![0.0; p.input_len()];
        for (s, c) in &segs[..count] {
            let coefficients = [c[..3].to_vec(), c[3..].to_vec()];
            p.propagate_into(&v, &coefficients, *s, &mut input, &mut next);
            std::mem::swap(&mut v, &mut next);
        }
        let scale = v.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        for (a, b) in fast.iter().zip(&v) {
            assert!((a - b).abs() <= 1e-11 * scale, "{count}: {fast:?} vs {v:?}");
        }
    }
}

#[test]
fn batch_of_mixed_degrees_and_fourier_inputs_matches_solve() {
    let rb = RigidBody::new();
    let ls = rb.lie_system();
    let seg = ControlSegment::new;
    let poly = |c: &[f64]| Input::Poly(UPoly::new(c.to_vec()));
    // The first segment is constant, later ones quadratic: the degree is
    // found while propagating, and the job redone at degree 2.
    let mut mixed: Vec<ControlSegment> = vec![seg(0.5, vec![poly(&[1.0]), poly(&[-0.5])])];
    for j in 0..60 {
        let a = j as f64 / 60.0;
        mixed.push(seg(0.25, vec![poly(&[a, -a, 0.5]), poly(&[0.25, a])]));
    }
    let fourier = vec![
        seg(0.5, vec![poly(&[1.0]), poly(&[0.0, 1.0])]),
        seg(
            1.0,
            vec![
                Input::Fourier {
                    c0: 0.5,
                    terms: vec![(2.0, 1.0, -0.5)],
                },
                poly(&[0.25]),
            ],
        ),
    ];
    let jobs: Vec<(Vec<f64>, Controls)> = [mixed, fourier]
        .into_iter()
        .map(|segments| {
            (
                vec![0.25, -0.5, 1.0],
                Controls::new(segments, None).unwrap(),
            )
        })
        .collect();
    for threads in [1, 2] {
        let out = batch::final_states(ls, &jobs, threads).unwrap();
        for ((x0, u), got) in jobs.iter().zip(&out) {
            let got = got.as_ref().unwrap();
            let want = &ls.solve(x0, u, &[u.total_time()]).unwrap()[0];
            let single = batch::final_state(ls, x0, u).unwrap();
            for ((a, b), c) in got.iter().zip(want).zip(&single) {
                assert!(
                    (a - b).abs() < 1e-12 * (1.0 + b.abs()),
                    "{got:?} vs {want:?}"
                );
                assert_eq!(a.to_bits(), c.to_bits());
            }
        }
    }
    // Bad jobs carry their own errors.
    let bad = vec![(vec![0.0; 2], jobs[0].1.clone()), jobs[1].clone()];
    let out = batch::final_states(ls, &bad, 2).unwrap();
    assert!(out[0].is_err() && out[1].is_ok());
}

#[test]
fn batch_with_reused_scratch_matches_solve() {
    let rb = RigidBody::new();
    let ls = rb.lie_system();
    let jobs: Vec<(Vec<f64>, Controls)> = (0..50)
        .map(|i| {
            let pieces: Vec<(f64, Vec<f64>)> = (0..(i % 40 + 1))
                .map(|j| {
                    let a = ((i * 7 + j * 3) % 11) as f64 / 11.0 - 0.5;
                    (0.25 + 0.01 * j as f64, vec![a, 0.5 - a])
                })
                .collect();
            (
                vec![0.1 * i as f64, -0.2, 0.3],
                Controls::constant(&pieces).unwrap(),
            )
        })
        .collect();
    let pool = batch::pool(2).unwrap();
    let out = batch::final_states_in(&pool, ls, &jobs);
    for ((x0, u), got) in jobs.iter().zip(&out) {
        let got = got.as_ref().unwrap();
        let want = &ls.solve(x0, u, &[u.total_time()]).unwrap()[0];
        for (a, b) in got.iter().zip(want) {
            assert!(
                (a - b).abs() < 1e-12 * (1.0 + b.abs()),
                "{got:?} vs {want:?}"
            );
        }
    }
}
