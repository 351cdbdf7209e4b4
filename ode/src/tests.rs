//! Numerical tests of the integrators: exactness on polynomials, measured
//! orders, accuracy on problems with known solutions, dense output,
//! backwards integration, the hook, and the errors.

use crate::*;

type Rhs = fn(f64, &[f64], &mut [f64]) -> Result<(), String>;

fn decay(_t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), String> {
    dy[0] = -y[0];
    Ok(())
}

fn cos_growth(t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), String> {
    dy[0] = t.cos() * y[0];
    Ok(())
}

fn oscillator(_t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), String> {
    dy[0] = y[1];
    dy[1] = -y[0];
    Ok(())
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// The test problems with exact solutions: (name, rhs, y0, exact).
/// A test problem: name, right-hand side, initial state, exact solution.
type Problem = (&'static str, Rhs, Vec<f64>, fn(f64) -> Vec<f64>);

fn problems() -> Vec<Problem> {
    vec![
        ("y' = -y", decay, vec![1.0], |t| vec![(-t).exp()]),
        ("y' = cos(t) y", cos_growth, vec![1.0], |t| {
            vec![t.sin().exp()]
        }),
        ("harmonic oscillator", oscillator, vec![1.0, 0.0], |t| {
            vec![t.cos(), -t.sin()]
        }),
    ]
}

/// `y_k' = t^k` for `k = 0..=8` from `y(t0) = 0`.
fn monomials(t: f64, _y: &[f64], dy: &mut [f64]) -> Result<(), String> {
    for (k, d) in dy.iter_mut().enumerate() {
        *d = t.powi(k as i32);
    }
    Ok(())
}

fn monomial_exact(t0: f64, t: f64) -> Vec<f64> {
    (0..9)
        .map(|k| (t.powi(k + 1) - t0.powi(k + 1)) / f64::from(k + 1))
        .collect()
}

#[test]
fn fixed_steps_are_exact_on_polynomials_of_degree_seven() {
    let (t0, t1) = (0.5, 3.0);
    // Three big steps (h = 5/6).
    let sol = integrate_fixed(monomials, t0, &[0.0; 9], t1, 3, true).unwrap();
    let exact = monomial_exact(t0, t1);
    for k in 0..=7 {
        let rel = (sol.y[k] - exact[k]).abs() / exact[k].abs();
        assert!(rel < 1e-14, "y' = t^{k}: relative error {rel:e}");
    }
    // t^8 needs order 9: not exact.
    let rel = (sol.y[8] - exact[8]).abs() / exact[8].abs();
    assert!(rel > 1e-9, "y' = t^8 should not be exact ({rel:e})");
    // Backwards as well.
    let back = integrate_fixed(monomials, t1, &exact, t0, 3, false).unwrap();
    for k in 0..=7 {
        assert!(
            back.y[k].abs() < 1e-12 * exact[k].abs(),
            "back t^{k}: {}",
            back.y[k]
        );
    }
    // A general polynomial of degree 7 in a scalar equation.
    let p = |t: f64| {
        [3.0, -2.0, 0.5, 1.25, -0.75, 0.3, -0.2, 0.125]
            .iter()
            .rev()
            .fold(0.0, |acc, c| acc * t + c)
    };
    let big_p = |t: f64| {
        [3.0, -2.0, 0.5, 1.25, -0.75, 0.3, -0.2, 0.125]
            .iter()
            .enumerate()
            .map(|(k, c)| c * t.powi(k as i32 + 1) / (k as f64 + 1.0))
            .sum::<f64>()
    };
    let sol = integrate_fixed(
        |t, _y, dy| {
            dy[0] = p(t);
            Ok(())
        },
        -1.0,
        &[2.0],
        2.0,
        2,
        false,
    )
    .unwrap();
    let exact = 2.0 + big_p(2.0) - big_p(-1.0);
    assert!(
        (sol.y[0] - exact).abs() < 1e-13 * exact.abs(),
        "{} vs {exact}",
        sol.y[0]
    );
}

#[test]
fn dense_output_is_exact_on_polynomials_of_degree_seven_in_y() {
    // y' = t^k, k <= 6: y has degree <= 7, reproduced by the order-7
    // continuous extension; k = 7 is not.
    let (t0, t1) = (0.25, 2.25);
    let sol = integrate_fixed(monomials, t0, &[0.0; 9], t1, 2, true).unwrap();
    let mut worst_k7: f64 = 0.0;
    for i in 0..=40 {
        let t = t0 + (t1 - t0) * f64::from(i) / 40.0;
        let y = sol.eval(t).unwrap();
        let ex = monomial_exact(t0, t);
        for k in 0..=6 {
            let err = (y[k] - ex[k]).abs();
            assert!(err < 1e-13 * (1.0 + ex[k].abs()), "t^{k} at {t}: {err:e}");
        }
        worst_k7 = worst_k7.max((y[7] - ex[7]).abs());
    }
    assert!(
        worst_k7 > 1e-9,
        "t^7 should not be exact in the dense output"
    );
}

/// log2 of the ratios of successive errors at `t1` under step halving.
fn observed_orders(
    f: Rhs,
    y0: &[f64],
    exact: fn(f64) -> Vec<f64>,
    t1: f64,
    ns: &[usize],
) -> Vec<f64> {
    let errs: Vec<f64> = ns
        .iter()
        .map(|&n| {
            let sol = integrate_fixed(f, 0.0, y0, t1, n, false).unwrap();
            max_diff(&sol.y, &exact(t1))
        })
        .collect();
    errs.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

#[test]
fn measured_order_is_eight() {
    let cases: [(usize, f64, &[usize]); 3] = [
        (0, 10.0, &[5, 10, 20, 40]),
        (1, 10.0, &[10, 20, 40]),
        (2, 20.0, &[20, 40, 80, 160]),
    ];
    let probs = problems();
    for (p, t1, ns) in cases {
        let (name, f, ref y0, exact) = probs[p];
        let orders = observed_orders(f, y0, exact, t1, ns);
        for q in &orders {
            assert!((q - 8.0).abs() < 0.8, "{name}: observed orders {orders:?}");
        }
    }
}

#[test]
fn dense_output_has_order_seven() {
    // Local errors of one step from the exact value: O(h^9) at the end
    // of the step (order 8), O(h^8) inside it (continuous extension of
    // order 7).
    let (t0, theta) = (0.3f64, 0.5);
    let mut end = Vec::new();
    let mut mid = Vec::new();
    for h in [0.4, 0.2, 0.1] {
        let y0 = [t0.sin().exp()];
        let sol = integrate_fixed(cos_growth, t0, &y0, t0 + h, 1, true).unwrap();
        end.push((sol.y[0] - (t0 + h).sin().exp()).abs());
        let tm = t0 + theta * h;
        mid.push((sol.eval(tm).unwrap()[0] - tm.sin().exp()).abs());
    }
    let q = |e: &[f64]| -> Vec<f64> { e.windows(2).map(|w| (w[0] / w[1]).log2()).collect() };
    let (qe, qm) = (q(&end), q(&mid));
    for o in &qe {
        // About 8.6 here (9 asymptotically): clearly above the 8 of the
        // dense output.
        assert!(
            *o > 8.4 && *o < 9.9,
            "local order at the end {qe:?} ({end:?})"
        );
    }
    for o in &qm {
        assert!(
            (o - 8.0).abs() < 0.4,
            "local order of the dense output {qm:?} ({mid:?})"
        );
    }
    // Globally, at midpoints of fixed steps, the dense error decays like
    // h^8 as well.
    let (_, f, y0, exact) = problems().swap_remove(2);
    let errs: Vec<f64> = [20usize, 40, 80]
        .iter()
        .map(|&n| {
            let sol = integrate_fixed(f, 0.0, &y0, 20.0, n, true).unwrap();
            let h = 20.0 / n as f64;
            (0..n)
                .map(|i| {
                    let t = (i as f64 + 0.5) * h;
                    max_diff(&sol.eval(t).unwrap(), &exact(t))
                })
                .fold(0.0, f64::max)
        })
        .collect();
    for w in errs.windows(2) {
        let o = (w[0] / w[1]).log2();
        assert!((o - 8.0).abs() < 0.8, "global dense order {o} ({errs:?})");
    }
}

#[test]
fn adaptive_oscillator_is_accurate() {
    let sol = integrate(oscillator, 0.0, &[1.0, 0.0], 20.0, &Options::default()).unwrap();
    assert_eq!(sol.t, 20.0);
    let err = max_diff(&sol.y, &[20f64.cos(), -20f64.sin()]);
    assert!(err < 1e-8, "error {err:e}");
    assert!(sol.accepted_steps < 200, "{} steps", sol.accepted_steps);
    // 12 evaluations per step plus the first two (f(t0) and HINIT).
    assert_eq!(
        sol.evaluations,
        2 + 12 * sol.accepted_steps + 11 * sol.rejected_steps
    );
}

#[test]
fn tolerance_proportionality() {
    // On the oscillator the global error follows the tolerance closely
    // (about 3 tol here); on y' = cos(t) y it stays within 100 tol.
    let mut last = f64::INFINITY;
    for tol in [1e-6, 1e-8, 1e-10, 1e-12, 1e-13] {
        let opts = Options {
            rtol: tol,
            atol: tol,
            ..Options::default()
        };
        let sol = integrate(oscillator, 0.0, &[1.0, 0.0], 20.0, &opts).unwrap();
        let err = max_diff(&sol.y, &[20f64.cos(), -20f64.sin()]);
        assert!(
            err < 10.0 * tol && err > 0.1 * tol,
            "tol {tol:e}: error {err:e}"
        );
        assert!(err < last, "tol {tol:e}: error {err:e} not below {last:e}");
        last = err;
        let sol = integrate(cos_growth, 0.0, &[1.0], 10.0, &opts).unwrap();
        let err = (sol.y[0] - 10f64.sin().exp()).abs();
        assert!(err < 100.0 * tol, "tol {tol:e}: error {err:e}");
    }
}

fn arenstorf(_t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), String> {
    let mu = 0.012277471;
    let mup = 1.0 - mu;
    let d1 = ((y[0] + mu).powi(2) + y[1].powi(2)).powf(1.5);
    let d2 = ((y[0] - mup).powi(2) + y[1].powi(2)).powf(1.5);
    dy[0] = y[2];
    dy[1] = y[3];
    dy[2] = y[0] + 2.0 * y[3] - mup * (y[0] + mu) / d1 - mu * (y[0] - mup) / d2;
    dy[3] = y[1] - 2.0 * y[2] - mup * y[1] / d1 - mu * y[1] / d2;
    Ok(())
}

#[test]
#[allow(clippy::excessive_precision)] // the published initial value and period
fn arenstorf_orbit_closes() {
    let y0 = [0.994, 0.0, 0.0, -2.00158510637908252240537862224];
    let period = 17.0652165601579625588917206249;
    let opts = Options {
        rtol: 1e-12,
        atol: 1e-12,
        ..Options::default()
    };
    let sol = integrate(arenstorf, 0.0, &y0, period, &opts).unwrap();
    let err = max_diff(&sol.y[..2], &y0[..2]);
    assert!(err < 1e-6, "orbit does not close: {err:e}");
    assert!(sol.accepted_steps < 1000, "{} steps", sol.accepted_steps);
    // At the default tolerances, with dense output.
    let opts = Options {
        dense: true,
        ..Options::default()
    };
    let sol = integrate(arenstorf, 0.0, &y0, period, &opts).unwrap();
    assert!(max_diff(&sol.y[..2], &y0[..2]) < 1e-4);
    assert!(sol.accepted_steps < 1000, "{} steps", sol.accepted_steps);
    assert_eq!(sol.sample(100).len(), 101);
}

#[test]
fn van_der_pol_runs() {
    let vdp = |_t: f64, y: &[f64], dy: &mut [f64]| -> Result<(), String> {
        let mu = 5.0;
        dy[0] = y[1];
        dy[1] = mu * (1.0 - y[0] * y[0]) * y[1] - y[0];
        Ok(())
    };
    let sol = integrate(vdp, 0.0, &[2.0, 0.0], 30.0, &Options::default()).unwrap();
    assert!(sol.accepted_steps < 5000, "{} steps", sol.accepted_steps);
    let fine = Options {
        rtol: 1e-13,
        atol: 1e-13,
        ..Options::default()
    };
    let reference = integrate(vdp, 0.0, &[2.0, 0.0], 30.0, &fine).unwrap();
    let err = max_diff(&sol.y, &reference.y);
    assert!(err < 1e-6, "difference to the fine solution {err:e}");
}

#[test]
fn dense_output_is_accurate_between_steps() {
    let opts = Options {
        dense: true,
        ..Options::default()
    };
    let sol = integrate(oscillator, 0.0, &[1.0, 0.0], 20.0, &opts).unwrap();
    assert!(sol.has_dense_output());
    assert_eq!(sol.t_start(), Some(0.0));
    // 15 evaluations per accepted step with the dense output.
    assert_eq!(
        sol.evaluations,
        2 + 15 * sol.accepted_steps + 11 * sol.rejected_steps
    );
    let d = sol.dense.as_ref().unwrap();
    let mut worst: f64 = 0.0;
    for w in d.times.windows(2) {
        for theta in [0.25, 0.5, 0.75] {
            let t = w[0] + theta * (w[1] - w[0]);
            let y = sol.eval(t).unwrap();
            worst = worst.max(max_diff(&y, &[t.cos(), -t.sin()]));
        }
        // Continuous at the step points.
        let y = sol.eval(w[1]).unwrap();
        assert!(max_diff(&y, &[w[1].cos(), -w[1].sin()]) < 1e-8);
    }
    assert!(worst < 1e-8, "dense error {worst:e}");
    let samples = sol.sample(400);
    assert_eq!(samples.len(), 401);
    assert_eq!(samples[0].0, 0.0);
    assert_eq!(samples[400].0, 20.0);
    for (t, y) in &samples {
        assert!(max_diff(y, &[t.cos(), -t.sin()]) < 1e-8);
    }
    // Outside the interval, or a wrong dimension: nothing.
    assert!(sol.eval(-1e-9).is_none());
    assert!(sol.eval(20.0 + 1e-9).is_none());
    assert!(sol.eval(f64::NAN).is_none());
    let mut out = [0.0; 3];
    assert!(!sol.eval_into(1.0, &mut out));
    let mut out = [0.0; 2];
    assert!(sol.eval_into(1.0, &mut out));
    assert!(max_diff(&out, &[1f64.cos(), -1f64.sin()]) < 1e-8);
    // Without dense output.
    let plain = integrate(oscillator, 0.0, &[1.0, 0.0], 1.0, &Options::default()).unwrap();
    assert!(!plain.has_dense_output());
    assert!(plain.eval(0.5).is_none());
    assert!(plain.sample(10).is_empty());
    assert_eq!(plain.t_start(), None);
}

#[test]
fn integrates_backwards() {
    let grow = |_t: f64, y: &[f64], dy: &mut [f64]| -> Result<(), String> {
        dy[0] = y[0];
        Ok(())
    };
    let e2 = 2f64.exp();
    let opts = Options {
        dense: true,
        ..Options::default()
    };
    let sol = integrate(grow, 2.0, &[e2], 0.0, &opts).unwrap();
    assert_eq!(sol.t, 0.0);
    assert!((sol.y[0] - 1.0).abs() < 1e-9, "{}", sol.y[0]);
    let y = sol.eval(1.0).unwrap();
    assert!((y[0] - 1f64.exp()).abs() < 1e-9);
    assert!(sol.eval(2.5).is_none());
    assert!(sol.eval(-0.5).is_none());
    let s = sol.sample(2);
    assert_eq!(
        s.iter().map(|p| p.0).collect::<Vec<_>>(),
        vec![2.0, 1.0, 0.0]
    );
    // Oscillator forth and back.
    let fwd = integrate(oscillator, 0.0, &[1.0, 0.0], 20.0, &Options::default()).unwrap();
    let back = integrate(oscillator, 20.0, &fwd.y, 0.0, &Options::default()).unwrap();
    assert!(max_diff(&back.y, &[1.0, 0.0]) < 1e-8);
    // Fixed steps backwards.
    let fixed = integrate_fixed(grow, 2.0, &[e2], 0.0, 40, true).unwrap();
    assert!((fixed.y[0] - 1.0).abs() < 1e-12);
    assert!((fixed.eval(0.3).unwrap()[0] - 0.3f64.exp()).abs() < 1e-10);
}

#[test]
fn h_max_and_h0_are_respected() {
    let opts = Options {
        h_max: 0.1,
        h0: Some(1e-3),
        dense: true,
        ..Options::default()
    };
    let sol = integrate(oscillator, 0.0, &[1.0, 0.0], 20.0, &opts).unwrap();
    let d = sol.dense.as_ref().unwrap();
    assert!((d.hs[0] - 1e-3).abs() < 1e-18);
    assert!(d.hs.iter().all(|h| h.abs() <= 0.1 + 1e-15));
    assert!(sol.accepted_steps >= 200);
}

#[test]
fn trivial_interval_and_empty_state() {
    let sol = integrate(
        oscillator,
        1.0,
        &[1.0, 2.0],
        1.0,
        &Options {
            dense: true,
            ..Options::default()
        },
    )
    .unwrap();
    assert_eq!(
        (sol.t, sol.y.clone(), sol.evaluations),
        (1.0, vec![1.0, 2.0], 0)
    );
    assert_eq!(sol.eval(1.0), Some(vec![1.0, 2.0]));
    assert_eq!(sol.sample(3).len(), 4);
    let none = |_t: f64, _y: &[f64], _dy: &mut [f64]| -> Result<(), String> { Ok(()) };
    let sol = integrate(none, 0.0, &[], 5.0, &Options::default()).unwrap();
    assert_eq!(sol.t, 5.0);
    assert!(sol.y.is_empty());
    let sol = integrate_fixed(none, 0.0, &[], 5.0, 3, true).unwrap();
    assert_eq!(sol.t, 5.0);
    assert_eq!(sol.eval(2.0), Some(vec![]));
}

#[test]
fn hook_stops_the_integration() {
    let opts = Options {
        dense: true,
        ..Options::default()
    };
    let mut calls = 0;
    let sol = integrate_with(oscillator, 0.0, &[1.0, 0.0], 20.0, &opts, |t, y| {
        calls += 1;
        assert!(t > 0.0);
        if y[0] < 0.0 {
            Control::Stop
        } else {
            Control::Continue
        }
    })
    .unwrap();
    assert!(sol.stopped);
    assert_eq!(calls, sol.accepted_steps);
    assert!(
        sol.t > std::f64::consts::FRAC_PI_2 && sol.t < 4.0,
        "{}",
        sol.t
    );
    assert!(sol.y[0] < 0.0);
    assert!(max_diff(&sol.y, &[sol.t.cos(), -sol.t.sin()]) < 1e-9);
    assert!(sol.eval(sol.t).is_some());
    assert!(sol.eval(sol.t + 0.01).is_none());
    // Stopping on the step that reaches t1 is not an early stop.
    let sol = integrate_with(oscillator, 0.0, &[1.0, 0.0], 1.0, &opts, |t, _| {
        if t == 1.0 {
            Control::Stop
        } else {
            Control::Continue
        }
    })
    .unwrap();
    assert!(!sol.stopped);
    assert_eq!(sol.t, 1.0);
    // Not stopped: a full run with the hook always continuing.
    let sol = integrate_with(oscillator, 0.0, &[1.0, 0.0], 2.0, &opts, |_, _| {
        Control::Continue
    })
    .unwrap();
    assert!(!sol.stopped);
    assert_eq!(sol.t, 2.0);
}

// ----- Error paths -----

#[test]
fn rejects_invalid_input() {
    let o = Options::default();
    let e = integrate(oscillator, 0.0, &[1.0, f64::NAN], 1.0, &o).unwrap_err();
    assert!(
        matches!(e, OdeError::NonFiniteInitialState { index: 1, .. }),
        "{e}"
    );
    assert!(e.to_string().contains("component 1"), "{e}");
    let e = integrate_fixed(oscillator, 0.0, &[f64::INFINITY, 0.0], 1.0, 3, false).unwrap_err();
    assert!(
        matches!(e, OdeError::NonFiniteInitialState { index: 0, .. }),
        "{e}"
    );
    let e = integrate(oscillator, 0.0, &[1.0, 0.0], f64::NAN, &o).unwrap_err();
    assert!(matches!(e, OdeError::NonFiniteInterval { .. }), "{e}");
    let e = integrate(oscillator, f64::NEG_INFINITY, &[1.0, 0.0], 0.0, &o).unwrap_err();
    assert!(matches!(e, OdeError::NonFiniteInterval { .. }), "{e}");
    let cases: Vec<(Options, &str)> = vec![
        (
            Options {
                rtol: f64::NAN,
                ..o.clone()
            },
            "rtol",
        ),
        (
            Options {
                rtol: -1e-3,
                ..o.clone()
            },
            "rtol",
        ),
        (
            Options {
                atol: f64::INFINITY,
                ..o.clone()
            },
            "atol",
        ),
        (
            Options {
                atol: -1.0,
                ..o.clone()
            },
            "atol",
        ),
        (
            Options {
                atol: 0.0,
                rtol: 0.0,
                ..o.clone()
            },
            "atol",
        ),
        (
            Options {
                h0: Some(0.0),
                ..o.clone()
            },
            "h0",
        ),
        (
            Options {
                h0: Some(f64::NAN),
                ..o.clone()
            },
            "h0",
        ),
        (
            Options {
                h_max: 0.0,
                ..o.clone()
            },
            "h_max",
        ),
        (
            Options {
                h_max: f64::NAN,
                ..o.clone()
            },
            "h_max",
        ),
        (
            Options {
                safety: 1.5,
                ..o.clone()
            },
            "safety",
        ),
        (
            Options {
                fac_min: 1.0,
                ..o.clone()
            },
            "fac_min",
        ),
        (
            Options {
                fac_max: f64::INFINITY,
                ..o.clone()
            },
            "fac_max",
        ),
    ];
    for (opts, which) in cases {
        let e = integrate(oscillator, 0.0, &[1.0, 0.0], 1.0, &opts).unwrap_err();
        match &e {
            OdeError::InvalidOption { name, .. } => assert_eq!(*name, which, "{e}"),
            _ => panic!("expected InvalidOption({which}), got {e}"),
        }
        assert!(e.to_string().contains(which));
    }
    let e = integrate_fixed(oscillator, 0.0, &[1.0, 0.0], 1.0, 0, false).unwrap_err();
    assert!(
        matches!(e, OdeError::InvalidOption { name: "steps", .. }),
        "{e}"
    );
}

#[test]
fn rhs_error_names_the_time() {
    let refuse = |t: f64, _y: &[f64], dy: &mut [f64]| -> Result<(), String> {
        if t > 1.5 {
            return Err(format!("chart singularity near t = {t}"));
        }
        dy[0] = 1.0;
        Ok(())
    };
    for e in [
        integrate(refuse, 0.0, &[0.0], 3.0, &Options::default()).unwrap_err(),
        integrate_fixed(refuse, 0.0, &[0.0], 3.0, 7, false).unwrap_err(),
    ] {
        match &e {
            OdeError::Rhs { t, message } => {
                assert!(*t > 1.5 && *t <= 3.0, "{e}");
                assert!(message.contains("chart singularity"));
            }
            _ => panic!("expected Rhs, got {e}"),
        }
        assert!(e.to_string().contains("t = "), "{e}");
    }
    // Refusal at the very first point.
    let e = integrate(
        |_, _, _| Err("no".into()),
        0.25,
        &[0.0],
        3.0,
        &Options::default(),
    )
    .unwrap_err();
    assert_eq!(
        e,
        OdeError::Rhs {
            t: 0.25,
            message: "no".into()
        }
    );
}

#[test]
fn too_many_steps() {
    let opts = Options {
        max_steps: 5,
        ..Options::default()
    };
    let e = integrate(oscillator, 0.0, &[1.0, 0.0], 100.0, &opts).unwrap_err();
    match e {
        OdeError::TooManySteps { t, max_steps } => {
            assert_eq!(max_steps, 5);
            assert!(t > 0.0 && t < 100.0, "{t}");
        }
        _ => panic!("expected TooManySteps, got {e}"),
    }
}

#[test]
fn step_size_underflow_at_finite_escape() {
    // y' = y^2, y(0) = 1: y = 1 / (1 - t) escapes at t = 1.
    let square = |_t: f64, y: &[f64], dy: &mut [f64]| -> Result<(), String> {
        dy[0] = y[0] * y[0];
        Ok(())
    };
    let e = integrate(square, 0.0, &[1.0], 2.0, &Options::default()).unwrap_err();
    match e {
        OdeError::StepSizeUnderflow { t, h } => {
            assert!((t - 1.0).abs() < 1e-6, "{t}");
            assert!(h.abs() < 1e-12, "{h}");
        }
        _ => panic!("expected StepSizeUnderflow, got {e}"),
    }
    // Backwards from y(0) = -1: y = -1 / (1 + t) escapes at t = -1.
    let e = integrate(square, 0.0, &[-1.0], -2.0, &Options::default()).unwrap_err();
    assert!(
        matches!(e, OdeError::StepSizeUnderflow { t, .. } if (t + 1.0).abs() < 1e-6),
        "{e}"
    );
}

#[test]
fn non_finite_derivative() {
    // At the initial point.
    let nan = |_t: f64, _y: &[f64], dy: &mut [f64]| -> Result<(), String> {
        dy[1] = f64::NAN;
        Ok(())
    };
    let e = integrate(nan, 0.5, &[1.0, 0.0], 1.0, &Options::default()).unwrap_err();
    assert_eq!(e, OdeError::NonFiniteDerivative { t: 0.5, index: 1 });
    let e = integrate_fixed(nan, 0.5, &[1.0, 0.0], 1.0, 4, false).unwrap_err();
    assert_eq!(e, OdeError::NonFiniteDerivative { t: 0.5, index: 1 });
    // Later: the derivative is NaN beyond t = 0.5.
    let sqrt = |t: f64, _y: &[f64], dy: &mut [f64]| -> Result<(), String> {
        dy[0] = 1.0;
        dy[1] = if t > 0.5 { f64::NAN } else { 1.0 };
        Ok(())
    };
    let e = integrate_fixed(sqrt, 0.0, &[0.0, 0.0], 1.0, 3, false).unwrap_err();
    assert!(
        matches!(e, OdeError::NonFiniteDerivative { t, index: 1 } if t > 0.5 && t < 0.7),
        "{e}"
    );
    // The adaptive integrator shrinks its steps towards t = 0.5 and
    // reports the non-finite derivative there.
    let e = integrate(sqrt, 0.0, &[0.0, 0.0], 1.0, &Options::default()).unwrap_err();
    assert!(
        matches!(e, OdeError::NonFiniteDerivative { t, index: 1 } if (t - 0.5).abs() < 1e-9),
        "{e}"
    );
}

#[test]
fn non_finite_trial_stages_are_rejected_not_fatal() {
    // y' = -sqrt(y) ... defined for y >= 0 only: y = (1 - t/2)^2 reaches
    // 0 at t = 2; trial stages that overshoot below zero give NaN and
    // are retried. Stop before the root.
    let f = |_t: f64, y: &[f64], dy: &mut [f64]| -> Result<(), String> {
        dy[0] = -y[0].sqrt();
        Ok(())
    };
    let opts = Options {
        h0: Some(1.9),
        ..Options::default()
    };
    let sol = integrate(f, 0.0, &[1.0], 1.9, &opts).unwrap();
    assert!(sol.rejected_steps >= 1);
    assert!((sol.y[0] - 0.05f64.powi(2)).abs() < 1e-9, "{}", sol.y[0]);
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
    #[test]
    fn never_panics(
        y0 in proptest::collection::vec(proptest::num::f64::ANY, 0..3),
        t0 in proptest::num::f64::ANY,
        t1 in proptest::num::f64::ANY,
        rtol in proptest::num::f64::ANY,
        atol in proptest::num::f64::ANY,
        h0 in proptest::option::of(proptest::num::f64::ANY),
        h_max in proptest::num::f64::ANY,
        dense in proptest::bool::ANY,
        steps in 0usize..5,
    ) {
        let f = |t: f64, y: &[f64], dy: &mut [f64]| -> Result<(), String> {
            for (d, v) in dy.iter_mut().zip(y) {
                *d = v * v - t;
            }
            Ok(())
        };
        let opts = Options { rtol, atol, h0, h_max, max_steps: 500, dense, ..Options::default() };
        if let Ok(sol) = integrate(f, t0, &y0, t1, &opts) {
            let _ = sol.eval(0.5 * (t0 + t1));
            let _ = sol.sample(3);
        }
        let _ = integrate_fixed(f, t0, &y0, t1, steps, dense);
    }
}
