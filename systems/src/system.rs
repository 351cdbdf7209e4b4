//! The [`ControlSystem`] abstraction and simulation.
//!
//! A control system has named states with a domain, named inputs, and its
//! original equations `x' = f(x, u)`. Those that are Lie systems (the
//! Brockett integrator, the rigid body, the chained form) carry a
//! [`LieSystem`] and are solved exactly; the kinematic car carries a
//! feedback transformation and a change of coordinates to the chained form
//! ([`ControlSystem::feedback`]); the unicycle has its own closed form.
//!
//! [`simulate`] runs a system two ways on the same controls:
//! - [`Method::Exact`]: Wei–Norman by quadratures plus the action
//!   (`x(t) = Phi(-v(t), x0)`), through the chained coordinates for the car
//!   (inputs `chained`), mapped back to the physical state;
//! - [`Method::Direct`]: the adaptive Dormand–Prince 8(5,3) integrator of
//!   [`lie_ode`] on the original equations, segment by segment (for
//!   the car with chained inputs, the physical inputs are computed from the
//!   chained ones through the feedback at every evaluation).
//!
//! # Examples
//!
//! ```
//! use lie_systems::{Controls, Method, RigidBody, SimOptions, simulate};
//!
//! let rb = RigidBody::new();
//! let u = Controls::constant(&[(0.7, vec![1.0, -0.5]), (0.4, vec![-0.3, 1.2])]).unwrap();
//! let exact = simulate(&rb, &[0.1, 0.2, 0.3], &u, &SimOptions::new(Method::Exact)).unwrap();
//! let direct = simulate(&rb, &[0.1, 0.2, 0.3], &u, &SimOptions::new(Method::Direct)).unwrap();
//! let diff = exact.final_state().iter().zip(direct.final_state()).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
//! assert!(diff < 1e-9);
//! ```

use lie_ode::{self as ode, Options};

use crate::controls::{Controls, InputKind};
use crate::error::SystemError;
use crate::lie_system::LieSystem;

/// A feedback transformation with a change of coordinates that turns a
/// system into a Lie system (the car into the chained form).
pub trait Feedback: Send + Sync {
    /// The Lie system in the new coordinates.
    fn lie_system(&self) -> &LieSystem;
    /// The new coordinates of a physical state.
    ///
    /// # Errors
    ///
    /// [`SystemError::Domain`] outside the domain of the change.
    fn to_new(&self, x: &[f64]) -> Result<Vec<f64>, SystemError>;
    /// The physical state of new coordinates (the inverse change).
    #[allow(clippy::wrong_self_convention)] // "from the new coordinates", not a constructor
    fn from_new(&self, z: &[f64]) -> Vec<f64>;
    /// The physical inputs `c = F(x) b` for new inputs `b` at state `x`.
    fn physical_inputs(&self, x: &[f64], b: &[f64]) -> Vec<f64>;
    /// The domain on which the change and the feedback are valid.
    fn domain(&self) -> String;
}

/// A control system (see the module docs).
pub trait ControlSystem: Send + Sync {
    /// The name (as on the command line).
    fn name(&self) -> String;
    /// The state coordinate names.
    fn state_names(&self) -> Vec<String>;
    /// The (physical) input names.
    fn input_names(&self) -> Vec<String>;
    /// The domain, in words (e.g. `|theta| < pi/2, |phi| < pi/2`).
    fn domain(&self) -> String;
    /// `Ok` inside the domain; otherwise the violated constraint.
    ///
    /// # Errors
    ///
    /// The constraint, e.g. `|theta| < pi/2 (theta = 1.6)`.
    fn check_state(&self, x: &[f64]) -> Result<(), String>;
    /// The original equations `x' = f(x, u)`.
    ///
    /// # Errors
    ///
    /// The violated constraint when `x` is outside the domain.
    fn rhs(&self, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), String>;
    /// The domain constraint nearest to failing at `x` (used to name the
    /// constraint when a solution escapes towards the boundary), if the
    /// domain has one.
    fn nearest_constraint(&self, _x: &[f64]) -> Option<String> {
        None
    }
    /// The state coordinates that are angles on `S^1`.
    fn periodic_coordinates(&self) -> Vec<usize> {
        Vec::new()
    }
    /// Normalises a state for output (e.g. wraps angles on `S^1`).
    fn normalize(&self, _x: &mut [f64]) {}
    /// The Lie system, when the system is one in its own coordinates.
    fn lie_system(&self) -> Option<&LieSystem> {
        None
    }
    /// The feedback to a Lie system, if there is one.
    fn feedback(&self) -> Option<&dyn Feedback> {
        None
    }
    /// A closed-form steering method not given by
    /// [`ControlSystem::lie_system`] (the unicycle's turn–drive–turn): a
    /// function `(x0, x1, bound) -> controls`.
    fn closed_form_steering(&self) -> Option<ClosedFormSteering> {
        None
    }
    /// An exact solution not given by [`ControlSystem::lie_system`] (e.g.
    /// the unicycle's arcs), at `times`.
    ///
    /// # Errors
    ///
    /// [`SystemError::Unsupported`] when there is none for these controls.
    fn exact_states(
        &self,
        _x0: &[f64],
        _controls: &Controls,
        _times: &[f64],
    ) -> Result<Vec<Vec<f64>>, SystemError> {
        Err(SystemError::Unsupported(format!(
            "{} has no exact solution for these controls; use --method direct",
            self.name()
        )))
    }
}

/// `a - b` coordinate by coordinate, the coordinates in `periodic` (angles)
/// reduced modulo `2 pi` to `(-pi, pi]`.
///
/// # Examples
///
/// ```
/// let d = lie_systems::system::state_difference(&[1], &[1.0, 3.0], &[0.5, -3.0]);
/// assert_eq!(d[0], 0.5);
/// assert!((d[1] - (6.0 - 2.0 * std::f64::consts::PI)).abs() < 1e-15);
/// ```
pub fn state_difference(periodic: &[usize], a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter()
        .zip(b)
        .enumerate()
        .map(|(i, (x, y))| {
            let d = x - y;
            if periodic.contains(&i) {
                crate::rigid_body::wrap_angle(d)
            } else {
                d
            }
        })
        .collect()
}

/// The largest `|component|` of [`state_difference`].
pub fn state_distance(periodic: &[usize], a: &[f64], b: &[f64]) -> f64 {
    state_difference(periodic, a, b)
        .iter()
        .fold(0.0f64, |m, d| m.max(d.abs()))
}

/// A closed-form steering method: controls from `x0` to `x1`, with every
/// `|input|` at most the bound if one is given.
pub type ClosedFormSteering = fn(&[f64], &[f64], Option<f64>) -> Result<Controls, SystemError>;

/// How to simulate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Wei–Norman by quadratures plus the action.
    Exact,
    /// Adaptive Dormand–Prince on the original equations.
    Direct,
}

/// Options of [`simulate`].
#[derive(Clone, Debug)]
pub struct SimOptions {
    /// The method.
    pub method: Method,
    /// Which inputs the controls give (default: the document's, else
    /// chained for systems with a feedback, physical otherwise).
    pub inputs: Option<InputKind>,
    /// Output samples: `samples + 1` equally spaced times.
    pub samples: usize,
    /// Relative tolerance of the direct method.
    pub rtol: f64,
    /// Absolute tolerance of the direct method.
    pub atol: f64,
}

impl SimOptions {
    /// Defaults for a method: 100 samples, rtol 1e-12, atol 1e-14.
    pub fn new(method: Method) -> SimOptions {
        SimOptions {
            method,
            inputs: None,
            samples: 100,
            rtol: 1e-12,
            atol: 1e-14,
        }
    }
}

/// A simulated trajectory.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// The sample times.
    pub t: Vec<f64>,
    /// The states at those times.
    pub states: Vec<Vec<f64>>,
}

impl Trajectory {
    /// The last state.
    pub fn final_state(&self) -> &[f64] {
        self.states.last().map_or(&[], Vec::as_slice)
    }
}

/// Equally spaced sample times on `[0, total]`.
pub fn sample_times(total: f64, samples: usize) -> Vec<f64> {
    let n = samples.max(1);
    (0..=n).map(|i| total * i as f64 / n as f64).collect()
}

/// Simulates `system` from `x0` under `controls` (see the module docs).
///
/// # Errors
///
/// [`SystemError::Domain`] for an initial state outside the domain,
/// [`SystemError::Controls`] for controls of the wrong arity,
/// [`SystemError::LeftDomain`] (time and constraint) when the direct
/// solution leaves the domain, [`SystemError::Unsupported`] for an exact
/// simulation the system does not have.
pub fn simulate(
    system: &dyn ControlSystem,
    x0: &[f64],
    controls: &Controls,
    opts: &SimOptions,
) -> Result<Trajectory, SystemError> {
    let n = system.state_names().len();
    if x0.len() != n {
        return Err(SystemError::Dimension {
            what: format!("the initial state ({})", system.state_names().join(", ")),
            expected: n,
            got: x0.len(),
        });
    }
    if let Some(x) = x0.iter().find(|x| !x.is_finite()) {
        return Err(SystemError::Domain {
            what: "initial state".into(),
            state: x0.to_vec(),
            constraint: format!("every coordinate must be finite (found {x})"),
        });
    }
    system
        .check_state(x0)
        .map_err(|constraint| SystemError::Domain {
            what: "initial state".into(),
            state: x0.to_vec(),
            constraint,
        })?;
    // Controls built in code (not parsed) are validated here too: non-finite
    // coefficients or durations are a `Controls` error naming the segment.
    controls.check()?;
    let kind = opts
        .inputs
        .or(controls.inputs)
        .unwrap_or(if system.feedback().is_some() {
            InputKind::Chained
        } else {
            InputKind::Physical
        });
    if kind == InputKind::Chained && system.feedback().is_none() && system.lie_system().is_none() {
        return Err(SystemError::Unsupported(format!(
            "{} has no chained form; give physical inputs",
            system.name()
        )));
    }
    let times = sample_times(controls.total_time(), opts.samples);
    let mut states = match (opts.method, system.feedback(), kind) {
        (Method::Exact, Some(fb), InputKind::Chained) => {
            let ls = fb.lie_system();
            controls.check_arity(ls.n_inputs())?;
            let z0 = fb.to_new(x0)?;
            ls.solve(&z0, controls, &times)?
                .iter()
                .map(|z| fb.from_new(z))
                .collect()
        }
        (Method::Exact, Some(_), InputKind::Physical) => {
            return Err(SystemError::Unsupported(format!(
                "the exact solution of {} goes through the chained form: give chained inputs (--inputs chained), or use --method direct",
                system.name()
            )));
        }
        (Method::Exact, None, _) => match system.lie_system() {
            Some(ls) => {
                controls.check_arity(ls.n_inputs())?;
                ls.solve(x0, controls, &times)?
            }
            None => system.exact_states(x0, controls, &times)?,
        },
        (Method::Direct, fb, kind) => {
            let arity = match (fb, kind) {
                (Some(f), InputKind::Chained) => f.lie_system().n_inputs(),
                _ => system.input_names().len(),
            };
            controls.check_arity(arity)?;
            let feedback = match kind {
                InputKind::Chained => fb,
                InputKind::Physical => None,
            };
            direct(system, feedback, x0, controls, &times, opts)?
        }
    };
    for s in &mut states {
        system.normalize(s);
    }
    Ok(Trajectory { t: times, states })
}

fn direct(
    system: &dyn ControlSystem,
    feedback: Option<&dyn Feedback>,
    x0: &[f64],
    controls: &Controls,
    times: &[f64],
    opts: &SimOptions,
) -> Result<Vec<Vec<f64>>, SystemError> {
    let mut out = Vec::with_capacity(times.len());
    let mut x = x0.to_vec();
    let mut start = 0.0;
    let mut ti = 0;
    let ode_opts = Options {
        rtol: opts.rtol,
        atol: opts.atol,
        dense: true,
        max_steps: 1_000_000,
        ..Options::default()
    };
    for (j, seg) in controls.segments.iter().enumerate() {
        let last = j + 1 == controls.segments.len();
        let end = start + seg.duration;
        let rhs = |t: f64, y: &[f64], dy: &mut [f64]| -> Result<(), String> {
            let s = t - start;
            let u: Vec<f64> = seg.u.iter().map(|u| u.eval(s)).collect();
            let u = match feedback {
                Some(f) => {
                    system.check_state(y)?;
                    f.physical_inputs(y, &u)
                }
                None => u,
            };
            system.rhs(y, &u, dy)
        };
        let mut last_step = (start, x.clone());
        let result = ode::integrate_with(&rhs, start, &x, end, &ode_opts, |t, y| {
            last_step = (t, y.to_vec());
            ode::Control::Continue
        });
        let sol = match result {
            Ok(sol) => sol,
            Err(e) => {
                let (t_fail, message) = match &e {
                    ode::OdeError::Rhs { t, message } => (*t, Some(message.clone())),
                    ode::OdeError::StepSizeUnderflow { t, .. } => (*t, None),
                    other => return Err(SystemError::Integration(other.to_string())),
                };
                // Locate where the solution leaves the domain (or escapes to
                // its boundary) by bisection between the last accepted step
                // and the failure.
                let (t_last, y_last) = last_step.clone();
                let (mut lo, mut hi) = (t_last, t_fail.max(t_last));
                let mut y_lo = y_last.clone();
                for _ in 0..60 {
                    if hi - lo <= 1e-12 * (1.0 + hi.abs()) {
                        break;
                    }
                    let mid = 0.5 * (lo + hi);
                    match ode::integrate(&rhs, t_last, &y_last, mid, &ode_opts) {
                        Ok(s) if system.check_state(&s.y).is_ok() => {
                            lo = mid;
                            y_lo = s.y;
                        }
                        _ => hi = mid,
                    }
                }
                let constraint = message
                    .filter(|m| !m.is_empty())
                    .or_else(|| system.nearest_constraint(&y_lo))
                    .unwrap_or_else(|| {
                        format!("the solution escapes (domain {})", system.domain())
                    });
                return Err(SystemError::LeftDomain { t: hi, constraint });
            }
        };
        while ti < times.len() && (times[ti] <= end || last) {
            let t = times[ti].clamp(start, end);
            out.push(sol.eval(t).unwrap_or_else(|| sol.y.clone()));
            ti += 1;
        }
        x = sol.y.clone();
        start = end;
    }
    Ok(out)
}
