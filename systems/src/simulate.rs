//! Simulation: the exact solution and the direct integration of a
//! [`ControlSystem`] on the same controls.

use lie_core::Progress;
use lie_ode::{self as ode, Options};

use crate::domain::{Constraint, Domain};
use crate::error::{NoExact, ParameterError, SystemError};
use crate::system::{ControlSystem, Exact, Feedback};
use crate::{Controls, InputKind};

/// The most sample values (`(samples + 1) * (states + 1)` numbers) one
/// simulation returns by default ([`SimOptions::max_sample_values`] sets
/// another): 2^25 numbers, 256 MiB of `f64`s (and several times that as
/// JSON). The samples are output points only (the accuracy does not depend
/// on them), so a larger request is an error asking for fewer.
pub const MAX_SAMPLE_VALUES: u64 = 1 << 25;

/// How to simulate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Wei–Norman by quadratures plus the action.
    Exact,
    /// Adaptive Dormand–Prince on the original equations.
    Direct,
}

impl Method {
    /// `exact` or `direct`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Exact => "exact",
            Method::Direct => "direct",
        }
    }
}

/// Options of [`simulate`]: validated by their builders.
///
/// # Examples
///
/// ```
/// use lie_systems::{Method, ParameterError, SimOptions, SystemError};
///
/// let o = SimOptions::new(Method::Direct).tolerances(1e-10, 1e-12).unwrap().samples(20).unwrap();
/// assert_eq!((o.rtol(), o.atol(), o.sample_count()), (1e-10, 1e-12, 20));
/// let e = SimOptions::new(Method::Direct).tolerances(-1.0, 1e-12).unwrap_err();
/// assert!(matches!(e, SystemError::Parameter(ParameterError::Tolerance { .. })));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct SimOptions {
    method: Method,
    inputs: Option<InputKind>,
    samples: usize,
    max_values: u64,
    rtol: f64,
    atol: f64,
    progress: Progress,
}

impl SimOptions {
    /// Defaults for a method: 100 samples, rtol 1e-12, atol 1e-14, the
    /// inputs the controls document gives.
    pub fn new(method: Method) -> SimOptions {
        SimOptions {
            method,
            inputs: None,
            samples: 100,
            max_values: MAX_SAMPLE_VALUES,
            rtol: 1e-12,
            atol: 1e-14,
            progress: Progress::new(),
        }
    }

    /// With `samples + 1` equally spaced output times.
    ///
    /// # Errors
    ///
    /// [`ParameterError::Samples`] for `samples = 0` or `samples + 1`
    /// not representable ([`simulate`] checks the size of the output
    /// against [`MAX_SAMPLE_VALUES`] before it starts).
    pub fn samples(mut self, samples: usize) -> Result<SimOptions, SystemError> {
        if samples == 0 || samples == usize::MAX {
            return Err(ParameterError::Samples(samples).into());
        }
        self.samples = samples;
        Ok(self)
    }

    /// With another limit on the output size (`(samples + 1) * (states +
    /// 1)` numbers; default [`MAX_SAMPLE_VALUES`]), for an expert with the
    /// memory to spare.
    #[must_use]
    pub fn max_sample_values(mut self, limit: u64) -> SimOptions {
        self.max_values = limit;
        self
    }

    /// With the relative and absolute tolerances of the direct method.
    ///
    /// # Errors
    ///
    /// [`ParameterError::Tolerance`] unless both are positive and finite.
    pub fn tolerances(mut self, rtol: f64, atol: f64) -> Result<SimOptions, SystemError> {
        for (name, value) in [("rtol", rtol), ("atol", atol)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(ParameterError::Tolerance { name, value }.into());
            }
        }
        self.rtol = rtol;
        self.atol = atol;
        Ok(self)
    }

    /// With a progress handle: the direct method tells it the simulated
    /// time in thousandths of the total, and [`simulate`] returns
    /// [`SystemError::Interrupted`] once its cancel flag is set (checked
    /// between the phases and after every step of the direct method).
    /// The default handle does neither; the result never depends on it.
    ///
    /// # Examples
    ///
    /// ```
    /// use std::sync::Arc;
    /// use std::sync::atomic::AtomicBool;
    /// use lie_core::Progress;
    /// use lie_systems::{Controls, Method, RigidBody, SimOptions, SystemError, simulate};
    ///
    /// let rb = RigidBody::new();
    /// let u = Controls::constant(&[(1.0, vec![1.0, 0.5])]).unwrap();
    /// let stop = Progress::new().with_cancel(Arc::new(AtomicBool::new(true)));
    /// let o = SimOptions::new(Method::Direct).with_progress(&stop);
    /// let e = simulate(&rb, &[0.0, 0.0, 0.0], &u, &o).unwrap_err();
    /// assert!(matches!(e, SystemError::Interrupted(_)));
    /// ```
    #[must_use]
    pub fn with_progress(mut self, progress: &Progress) -> SimOptions {
        self.progress = progress.clone();
        self
    }

    /// With the kind of inputs the controls give (default: the document's,
    /// else chained for systems with a feedback, physical otherwise).
    #[must_use]
    pub fn inputs(mut self, inputs: Option<InputKind>) -> SimOptions {
        self.inputs = inputs;
        self
    }

    /// The method.
    pub fn method(&self) -> Method {
        self.method
    }

    /// The kind of inputs, if set.
    pub fn input_kind(&self) -> Option<InputKind> {
        self.inputs
    }

    /// The number of output intervals.
    pub fn sample_count(&self) -> usize {
        self.samples
    }

    /// The relative tolerance of the direct method.
    pub fn rtol(&self) -> f64 {
        self.rtol
    }

    /// The absolute tolerance of the direct method.
    pub fn atol(&self) -> f64 {
        self.atol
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

/// Simulates `system` from `x0` under `controls`.
///
/// [`simulate`] runs a system two ways:
/// - [`Method::Exact`]: Wei–Norman by quadratures plus the action
///   (`x(t) = Phi(-v(t), x0)`), through the chained coordinates for the car
///   (inputs `chained`), mapped back to the physical state; or the system's
///   own closed form ([`Exact`]);
/// - [`Method::Direct`]: the adaptive Dormand–Prince 8(5,3) integrator of
///   [`lie_ode`] on the original equations, segment by segment (for
///   the car with chained inputs, the physical inputs are computed from the
///   chained ones through the feedback at every evaluation).
///
/// # Examples
///
/// ```
/// use lie_systems::{Controls, Method, RigidBody, SimOptions, simulate};
///
/// let rb = RigidBody::new();
/// let u = Controls::constant(&[(0.7, vec![1.0, -0.5]), (0.4, vec![-0.3, 1.2])]).unwrap();
/// let exact = simulate(&rb, &[0.1, 0.2, 0.3], &u, &SimOptions::new(Method::Exact)).unwrap();
/// let direct = simulate(&rb, &[0.1, 0.2, 0.3], &u, &SimOptions::new(Method::Direct)).unwrap();
/// let diff = exact.final_state().iter().zip(direct.final_state()).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
/// assert!(diff < 1e-9);
/// ```
///
/// # Errors
///
/// [`SystemError::Domain`] for an initial state outside the domain,
/// [`SystemError::Controls`] for controls of the wrong arity,
/// [`SystemError::LeftDomain`] (time and constraint) when the direct
/// solution leaves the domain, [`SystemError::NoExact`] for an exact
/// simulation the system does not have, [`SystemError::NoChainedForm`] for
/// chained inputs to a system without a chained form.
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
            found: x0.len(),
        });
    }
    if let Some(x) = x0.iter().find(|x| !x.is_finite()) {
        return Err(SystemError::Domain {
            what: "initial state".into(),
            state: x0.to_vec(),
            constraint: format!("every coordinate must be finite (found {x})"),
        });
    }
    system.domain().check(x0).map_err(|v| SystemError::Domain {
        what: "initial state".into(),
        state: x0.to_vec(),
        constraint: v.to_string(),
    })?;
    // Controls built in code (not parsed) are validated here too: non-finite
    // coefficients or durations are a `Controls` error naming the segment.
    let exact = system.exact();
    let feedback = exact.feedback();
    let kind = opts
        .inputs
        .or(controls.kind())
        .unwrap_or(if feedback.is_some() {
            InputKind::Chained
        } else {
            InputKind::Physical
        });
    // The chained form's own inputs are its chained inputs.
    let kind = if system.inputs_are_chained() {
        InputKind::Physical
    } else {
        kind
    };
    if kind == InputKind::Chained && feedback.is_none() && exact.lie_system().is_none() {
        return Err(SystemError::NoChainedForm {
            system: system.name().into(),
        });
    }
    check_work(n, controls, opts)?;
    opts.progress.check()?;
    let times = sample_times(controls.total_time(), opts.samples);
    let mut states = match (opts.method, exact, kind) {
        (Method::Exact, Exact::Feedback(fb), InputKind::Chained) => {
            let ls = fb.lie_system();
            controls.check_arity(ls.n_inputs())?;
            let z0 = fb.to_new(x0)?;
            ls.solve(&z0, controls, &times)?
                .iter()
                .zip(&times)
                .map(|(z, &t)| {
                    fb.from_new(z).map_err(|e| match e {
                        SystemError::InverseFailed { z, .. } => {
                            SystemError::InverseFailed { z, t: Some(t) }
                        }
                        other => other,
                    })
                })
                .collect::<Result<_, _>>()?
        }
        (Method::Exact, Exact::Feedback(_), InputKind::Physical) => {
            return Err(NoExact::PhysicalInputs {
                system: system.name().into(),
            }
            .into());
        }
        (Method::Exact, Exact::LieSystem(ls), _) => {
            controls.check_arity(ls.n_inputs())?;
            ls.solve(x0, controls, &times)?
        }
        (Method::Exact, Exact::ClosedForm(c), _) => c.states(x0, controls, &times)?,
        (Method::Exact, Exact::None, _) => {
            return Err(NoExact::System {
                system: system.name().into(),
                reason: system.no_exact_reason().map_or_else(
                    || "it is not a Lie system and has no feedback to one".into(),
                    str::to_string,
                ),
            }
            .into());
        }
        (Method::Direct, _, kind) => {
            let arity = match (feedback, kind) {
                (Some(f), InputKind::Chained) => f.lie_system().n_inputs(),
                _ => system.input_names().len(),
            };
            controls.check_arity(arity)?;
            let feedback = match kind {
                InputKind::Chained => feedback,
                InputKind::Physical => None,
            };
            direct(system, feedback, x0, controls, &times, opts)?
        }
    };
    opts.progress.check()?;
    check_finite(system.domain(), controls, &times, &states)?;
    // (A closed form may pass through points its affine chart excludes, as
    // the Riccati equation passes through poles; a feedback's inverse maps
    // into its own domain.)
    let own_coordinates = opts.method == Method::Exact && exact.lie_system().is_some();
    for (s, &t) in states.iter_mut().zip(&times) {
        system.domain().normalise(s);
        // Direct integration stops where it leaves the domain; an exact
        // solution (a Lie system in the system's own coordinates) does
        // not, so its samples are checked: the first outside is an error
        // with its time.
        if own_coordinates {
            if let Err(v) = system.domain().check(s) {
                return Err(SystemError::LeftDomain {
                    t,
                    constraint: v.to_string(),
                });
            }
        }
    }
    Ok(Trajectory { t: times, states })
}

/// The limits checked before a simulation starts: the size of the output
/// ([`MAX_SAMPLE_VALUES`]) and a total duration that is finite.
fn check_work(n: usize, controls: &Controls, opts: &SimOptions) -> Result<(), SystemError> {
    let values = (opts.samples as u64)
        .saturating_add(1)
        .saturating_mul(n as u64 + 1);
    if values > opts.max_values {
        return Err(SystemError::Limit {
            what: "the output size (samples + 1) x (states + 1)",
            requested: values,
            limit: opts.max_values,
            instead: "ask for fewer --samples (they are output points: the accuracy does not depend on them)",
        });
    }
    let total = controls.total_time();
    if !total.is_finite() {
        let mut start = 0.0f64;
        let segment = controls
            .segments()
            .iter()
            .position(|s| {
                start += s.duration();
                !start.is_finite()
            })
            .map_or(0, |j| j + 1);
        return Err(SystemError::NonFinite {
            what: "total duration",
            t: total,
            segment,
        });
    }
    Ok(())
}

/// The first sample that is NaN, or infinite in a coordinate that is not
/// an affine chart (the Riccati equation's `x` is infinite at a pole, which
/// the exact method passes through), is an error naming its time and
/// segment: overflow is never returned as a result.
fn check_finite(
    domain: &Domain,
    controls: &Controls,
    times: &[f64],
    states: &[Vec<f64>],
) -> Result<(), SystemError> {
    let chart = |i: usize| {
        domain
            .constraints()
            .iter()
            .any(|c| matches!(c, Constraint::Finite { coordinate, .. } if *coordinate == i))
    };
    let bad = states.iter().position(|x| {
        x.iter()
            .enumerate()
            .any(|(i, v)| v.is_nan() || (v.is_infinite() && !chart(i)))
    });
    if let Some(k) = bad {
        let t = times.get(k).copied().unwrap_or(f64::NAN);
        return Err(SystemError::NonFinite {
            what: "state",
            t,
            segment: controls.locate(t).0 + 1,
        });
    }
    Ok(())
}

fn direct(
    system: &dyn ControlSystem,
    feedback: Option<&dyn Feedback>,
    x0: &[f64],
    controls: &Controls,
    times: &[f64],
    opts: &SimOptions,
) -> Result<Vec<Vec<f64>>, SystemError> {
    let domain = system.domain();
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
    for (j, seg) in controls.segments().iter().enumerate() {
        let last = j + 1 == controls.segments().len();
        let end = start + seg.duration();
        let rhs = |t: f64, y: &[f64], dy: &mut [f64]| -> Result<(), String> {
            let s = t - start;
            let u: Vec<f64> = seg.inputs().iter().map(|u| u.eval(s)).collect();
            let u = match feedback {
                Some(f) => {
                    domain.check(y).map_err(|v| v.to_string())?;
                    f.physical_inputs(y, &u)
                }
                None => u,
            };
            system.rhs(y, &u, dy).map_err(|e| e.to_string())
        };
        let mut last_step = (start, x.clone());
        let progress = &opts.progress;
        let total = controls.total_time();
        let result = ode::integrate_with(&rhs, start, &x, end, &ode_opts, |t, y| {
            last_step = (t, y.to_vec());
            let done = if total > 0.0 {
                (t / total * 1000.0) as u64
            } else {
                1000
            };
            match progress.tick(done.min(1000), 1000) {
                Ok(()) => ode::Control::Continue,
                Err(_) => ode::Control::Stop,
            }
        });
        progress.check()?;
        let sol = match result {
            Ok(sol) => sol,
            Err(e) => {
                let (t_fail, message) = match &e {
                    ode::OdeError::Rhs { t, message } => (*t, Some(message.clone())),
                    ode::OdeError::StepSizeUnderflow { t, .. } => (*t, None),
                    _ => return Err(SystemError::Integration(e)),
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
                        Ok(s) if domain.check(&s.y).is_ok() => {
                            lo = mid;
                            y_lo = s.y;
                        }
                        _ => hi = mid,
                    }
                }
                let constraint = message
                    .filter(|m| !m.is_empty())
                    .or_else(|| domain.nearest(&y_lo))
                    .unwrap_or_else(|| format!("the solution escapes (domain {domain})"));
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
