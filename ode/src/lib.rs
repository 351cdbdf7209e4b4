//! # lie-ode: adaptive Dormand–Prince 8(5,3) integration with dense output
//!
//! The numerical ODE integrator of the lie-systems workspace, a leaf crate
//! used where an equation has no exact solution: numeric Wei–Norman
//! systems and reductions (`lie-reduction`), simulation of control systems
//! (`lie-systems`).
//!
//! ## Start here
//!
//! | I want to … | start at … |
//! |---|---|
//! | integrate `y' = f(t, y)` with error control | [`integrate`] |
//! | watch every accepted step, stop early | [`integrate_with`], [`Control`] |
//! | take equal steps without error control | [`integrate_fixed`] |
//! | set tolerances, step limits, dense output | [`Options`] |
//! | read the final state, statistics, `y(t)` between steps | [`Solution`] |
//! | know what went wrong, and when | [`OdeError`] |
//!
//! ## The method
//!
//! This crate is an in-house implementation of **DOP853**, the explicit
//! Runge–Kutta method of order 8 by Dormand and Prince (1980) in the form
//! given by E. Hairer, S. P. Nørsett and G. Wanner, *Solving Ordinary
//! Differential Equations I. Nonstiff Problems*, 2nd ed., Springer (1993),
//! Chapter II, and in their Fortran code `dop853.f`:
//!
//! - a 12-stage method of order 8 (the 13th evaluation, at the new point, is
//!   reused as the first stage of the next step: "first same as last");
//! - the error estimate combining the embedded 5th-order and 3rd-order
//!   estimators as in DOP853, `err = err5^2 / sqrt(err5^2 + 0.01 err3^2)`
//!   (in scaled RMS norms with `sc_i = atol + rtol max(|y_i|, |y_new,i|)`);
//! - the step-size controller `h_new = h / clamp(err^(1/8) / safety,
//!   1/fac_max, 1/fac_min)` (no step-size increase right after a rejection),
//!   the initial step size of Hairer's `HINIT`;
//! - the continuous extension of order 7 (dense output), which costs 3
//!   more evaluations per accepted step.
//!
//! The interface is dynamic and slice based: the right-hand side is a
//! closure `f(t, y, dy)` that writes `dy = y'(t)` and may refuse a point by
//! returning `Err(message)` (leaving a domain, approaching a chart
//! singularity); the integration then stops with [`OdeError::Rhs`], which
//! names the time. [`integrate_with`] also calls a hook after every
//! accepted step that may stop the integration ([`Control::Stop`]).
//! Integration backwards in time (`t1 < t0`) is supported everywhere.
//! [`integrate_fixed`] takes equal steps without error control (for
//! convergence studies and for problems whose step is known to be safe).
//!
//! No function of this crate panics, whatever its input: invalid input
//! and failures are reported as an [`OdeError`].
//!
//! # Examples
//!
//! ```
//! use lie_ode::{Options, OdeError};
//!
//! // The harmonic oscillator x'' = -x from x(0) = 1, x'(0) = 0.
//! let opts = Options { dense: true, ..Options::default() };
//! let sol = lie_ode::integrate(
//!     |_t, y, dy| {
//!         dy[0] = y[1];
//!         dy[1] = -y[0];
//!         Ok(())
//!     },
//!     0.0,
//!     &[1.0, 0.0],
//!     10.0,
//!     &opts,
//! )
//! .unwrap();
//! assert_eq!(sol.t, 10.0);
//! assert!((sol.y[0] - 10f64.cos()).abs() < 1e-9);
//! assert!((sol.y[1] + 10f64.sin()).abs() < 1e-9);
//!
//! // Dense output between the steps (7th-order continuous extension).
//! let y = sol.eval(2.5).unwrap();
//! assert!((y[0] - 2.5f64.cos()).abs() < 1e-9);
//! let samples = sol.sample(4); // t = 0, 2.5, 5, 7.5, 10
//! assert_eq!(samples.len(), 5);
//! assert_eq!(samples[4].0, 10.0);
//!
//! // The right-hand side may refuse a point; the error names the time.
//! let err = lie_ode::integrate(
//!     |t, y, dy| {
//!         if t > 1.0 {
//!             return Err("left the chart".to_string());
//!         }
//!         dy[0] = y[0];
//!         Ok(())
//!     },
//!     0.0,
//!     &[1.0],
//!     2.0,
//!     &Options::default(),
//! )
//! .unwrap_err();
//! assert!(matches!(err, OdeError::Rhs { t, .. } if t > 1.0));
//! ```

mod dense;
mod error;
mod solver;
mod stages;
mod step_control;
mod tableau;
#[cfg(test)]
mod tests;

pub use dense::Solution;
pub use error::OdeError;
pub use solver::{integrate, integrate_fixed, integrate_with};
pub use step_control::{Control, Options};
