//! The drivers: adaptive integration with an optional step hook, and
//! integration with equal steps.

use crate::dense::Solution;
use crate::error::OdeError;
use crate::stages::Work;
use crate::step_control::{Control, Options, check_options, initial_step};
use crate::tableau::UROUND;

/// Integrates `y' = f(t, y)` from `(t0, y0)` to `t1` with adaptive steps.
///
/// `f(t, y, dy)` writes the derivative into `dy` (which arrives filled with
/// zeros) and returns `Ok(())`, or refuses the point with `Err(message)`;
/// the integration then stops at once with [`OdeError::Rhs`] naming the
/// time. Every evaluation point counts, including the trial stages of a
/// step that would be rejected and the probe of the initial step size.
/// For a softer refusal, write a NaN into `dy` instead: a step with a
/// non-finite stage is rejected and retried with a smaller step
/// ([`OdeError::NonFiniteDerivative`] is reported only if the step size
/// then underflows).
/// `t1 < t0` integrates backwards; `t1 == t0` returns `y0` at once.
///
/// # Errors
///
/// See [`OdeError`]: invalid input, step-size underflow, too many steps,
/// non-finite derivatives, refusals of the right-hand side.
pub fn integrate<F>(
    f: F,
    t0: f64,
    y0: &[f64],
    t1: f64,
    opts: &Options,
) -> Result<Solution, OdeError>
where
    F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), String>,
{
    integrate_with(f, t0, y0, t1, opts, |_, _| Control::Continue)
}

/// Like [`integrate`], calling `on_step(t, y)` after every accepted step
/// (not at `t0`). When it returns [`Control::Stop`], the integration ends
/// there: the [`Solution`] holds that time and state, `stopped` is set
/// (unless that step reached `t1`), and the dense output covers the
/// interval integrated so far. This is the place to watch, for example,
/// the approach to a chart singularity and re-centre.
///
/// # Errors
///
/// As [`integrate`].
pub fn integrate_with<F, H>(
    mut f: F,
    t0: f64,
    y0: &[f64],
    t1: f64,
    opts: &Options,
    mut on_step: H,
) -> Result<Solution, OdeError>
where
    F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), String>,
    H: FnMut(f64, &[f64]) -> Control,
{
    check_problem(t0, y0, t1)?;
    check_options(opts)?;
    let n = y0.len();
    let mut work = Work::new(n);
    let mut sol = Solution::start(t0, y0, opts.dense);
    if t0 == t1 {
        return Ok(sol);
    }
    let posneg = if t1 > t0 { 1.0 } else { -1.0 };
    let h_max = opts.h_max.min((t1 - t0).abs());
    let (rtol, atol) = (opts.rtol, opts.atol);

    let mut t = t0;
    let mut y = y0.to_vec();
    // k[0] = f(t0, y0).
    if let Some(index) = work.eval(&mut f, 0, t, &y, &mut sol.evaluations)? {
        return Err(OdeError::NonFiniteDerivative { t, index });
    }
    let mut h = match opts.h0 {
        Some(h0) => posneg * h0.min(h_max),
        None => initial_step(
            &mut f,
            &mut work,
            t,
            &y,
            posneg,
            h_max,
            opts,
            &mut sol.evaluations,
        )?,
    };

    // DOP853 uses no step-size stabilisation (beta = 0).
    let expo = 1.0 / 8.0;
    let mut reject = false;
    // Time and component of the last non-finite stage since the last
    // accepted step: reported if the step size underflows.
    let mut nonfinite: Option<(f64, usize)> = None;
    let mut steps = 0usize;
    loop {
        if steps >= opts.max_steps {
            return Err(OdeError::TooManySteps {
                t,
                max_steps: opts.max_steps,
            });
        }
        if 0.1 * h.abs() <= t.abs() * UROUND || h.abs() < f64::MIN_POSITIVE {
            return Err(match nonfinite {
                Some((t, index)) => OdeError::NonFiniteDerivative { t, index },
                None => OdeError::StepSizeUnderflow { t, h },
            });
        }
        let mut last = false;
        if (t + 1.01 * h - t1) * posneg > 0.0 {
            h = t1 - t;
            last = true;
        }
        steps += 1;

        let mut err = f64::INFINITY;
        let mut bad = work.stages(&mut f, t, &y, h, &mut sol.evaluations)?;
        if bad.is_none() {
            err = work.error_norm(&y, h, rtol, atol);
        }
        let t_new = if last { t1 } else { t + h };
        if bad.is_none() && err <= 1.0 {
            // Evaluation at the new point (first stage of the next step),
            // and the extra stages of the dense output.
            bad = work.eval_new(&mut f, t_new, &mut sol.evaluations)?;
            if bad.is_none() && opts.dense {
                bad = work.dense_stages(&mut f, t, &y, h, &mut sol.evaluations)?;
            }
        }
        if let Some(b) = bad {
            // A non-finite stage: reject and retry with a smaller step.
            nonfinite = Some(b);
            sol.rejected_steps += 1;
            reject = true;
            h *= opts.fac_min;
            continue;
        }
        let fac11 = err.powf(expo);
        let hnew;
        if err <= 1.0 {
            // Accepted step.
            sol.accepted_steps += 1;
            nonfinite = None;
            if let Some(d) = sol.dense.as_mut() {
                work.push_dense(d, &y, h, t_new);
            }
            work.k.swap(0, 12);
            std::mem::swap(&mut y, &mut work.ynew);
            t = t_new;
            if on_step(t, &y) == Control::Stop {
                sol.stopped = !last;
                break;
            }
            if last {
                break;
            }
            let fac = (fac11 / opts.safety).clamp(1.0 / opts.fac_max, 1.0 / opts.fac_min);
            let mut hn = h / fac;
            if hn.abs() > h_max {
                hn = posneg * h_max;
            }
            if reject {
                hn = posneg * hn.abs().min(h.abs());
            }
            reject = false;
            hnew = hn;
        } else {
            // Rejected step.
            hnew = h / (1.0 / opts.fac_min).min(fac11 / opts.safety);
            reject = true;
            sol.rejected_steps += 1;
        }
        h = hnew;
    }
    sol.t = t;
    sol.y = y;
    Ok(sol)
}

/// Integrates `y' = f(t, y)` from `(t0, y0)` to `t1` with `steps` equal
/// steps of DOP853 and no error control; with `dense`, the 7th-order dense
/// output is kept as well.
///
/// # Errors
///
/// Invalid input ([`OdeError::InvalidOption`] with name `steps` when
/// `steps == 0` and `t1 != t0`), non-finite derivatives (at once: there is
/// no step to shrink) and refusals of the right-hand side.
pub fn integrate_fixed<F>(
    mut f: F,
    t0: f64,
    y0: &[f64],
    t1: f64,
    steps: usize,
    dense: bool,
) -> Result<Solution, OdeError>
where
    F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), String>,
{
    check_problem(t0, y0, t1)?;
    let n = y0.len();
    let mut sol = Solution::start(t0, y0, dense);
    if t0 == t1 {
        return Ok(sol);
    }
    if steps == 0 {
        return Err(OdeError::InvalidOption {
            name: "steps",
            value: 0.0,
            requirement: "at least 1",
        });
    }
    let mut work = Work::new(n);
    let mut y = y0.to_vec();
    let mut t = t0;
    if let Some(index) = work.eval(&mut f, 0, t, &y, &mut sol.evaluations)? {
        return Err(OdeError::NonFiniteDerivative { t, index });
    }
    let span = t1 - t0;
    for i in 1..=steps {
        let t_new = if i == steps {
            t1
        } else {
            t0 + span * (i as f64 / steps as f64)
        };
        let h = t_new - t;
        let mut bad = work.stages(&mut f, t, &y, h, &mut sol.evaluations)?;
        if bad.is_none() {
            bad = work.eval_new(&mut f, t_new, &mut sol.evaluations)?;
        }
        if bad.is_none() && dense {
            bad = work.dense_stages(&mut f, t, &y, h, &mut sol.evaluations)?;
        }
        if let Some((t, index)) = bad {
            return Err(OdeError::NonFiniteDerivative { t, index });
        }
        if let Some(d) = sol.dense.as_mut() {
            work.push_dense(d, &y, h, t_new);
        }
        work.k.swap(0, 12);
        std::mem::swap(&mut y, &mut work.ynew);
        t = t_new;
        sol.accepted_steps += 1;
    }
    sol.t = t;
    sol.y = y;
    Ok(sol)
}

pub(crate) fn check_problem(t0: f64, y0: &[f64], t1: f64) -> Result<(), OdeError> {
    if !t0.is_finite() || !t1.is_finite() {
        return Err(OdeError::NonFiniteInterval { t0, t1 });
    }
    if let Some((index, &value)) = y0.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(OdeError::NonFiniteInitialState { index, value });
    }
    Ok(())
}
