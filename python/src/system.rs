//! `liesys.system(...)`: the concrete control systems, simulated exactly
//! or by direct integration, one trajectory or a batch (rayon, the GIL
//! released), and steered exactly.

use std::sync::OnceLock;

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use rayon::prelude::*;

use lie_reduction::Controls as LibControls;
use lie_systems::{
    ControlSystem, InputKind, Method, OptimalOptions, SimOptions, SteerOptions, SystemError, batch,
    physical_controls, resolve_system, simulate, steer, steer_optimal,
};

use crate::controls::{Controls, controls_of};
use crate::convert::{name_or_path, out_rows, out_states, pair, rows, vector};
use crate::errors::{Classify, Kind, py_err, py_err_at};

/// A control system `x' = f(x, u)` with named states and inputs, a domain
/// (periodic angles, open intervals) and what it knows about its exact
/// solution (a Lie system, a feedback to one, a closed form).
///
/// Made by `liesys.system(name, **params)`. States are `float64` arrays
/// of shape `(n,)`; batches have shape `(m, n)`.
#[pyclass(name = "System", module = "liesys", frozen)]
pub(crate) struct System {
    sys: Box<dyn ControlSystem>,
}

/// The rayon pool of every batch (rayon's default size), built once.
fn pool() -> PyResult<&'static rayon::ThreadPool> {
    static POOL: OnceLock<rayon::ThreadPool> = OnceLock::new();
    if let Some(p) = POOL.get() {
        return Ok(p);
    }
    let p = batch::pool(0).map_err(py_err)?;
    Ok(POOL.get_or_init(|| p))
}

fn method_of(method: &str) -> PyResult<Method> {
    match method {
        "exact" => Ok(Method::Exact),
        "direct" => Ok(Method::Direct),
        other => Err(Kind::Spec.err(format!("method must be 'exact' or 'direct', got '{other}'"))),
    }
}

fn inputs_of(inputs: Option<&str>) -> PyResult<Option<InputKind>> {
    match inputs {
        None => Ok(None),
        Some("chained") => Ok(Some(InputKind::Chained)),
        Some("physical") => Ok(Some(InputKind::Physical)),
        Some(other) => Err(Kind::Spec.err(format!(
            "inputs must be 'chained', 'physical' or None, got '{other}'"
        ))),
    }
}

/// The error of trajectory `i` of a batch, naming it.
fn job_err(i: usize, e: &SystemError) -> PyErr {
    e.kind().err(format!("trajectory {i}: {e}"))
}

impl System {
    /// The options of a simulation, as `lie simulate` builds them.
    fn options(
        &self,
        method: &str,
        samples: usize,
        inputs: Option<&str>,
        rtol: f64,
    ) -> PyResult<SimOptions> {
        let kind = inputs_of(inputs)?;
        SimOptions::new(method_of(method)?)
            .tolerances(rtol, rtol * 1e-2)
            .and_then(|o| o.samples(samples))
            .map(|o| o.inputs(kind))
            .map_err(py_err)
    }

    /// Checks the number of inputs of `c` (a `DimensionError`).
    fn check_arity(&self, c: &LibControls) -> PyResult<()> {
        c.check_arity(self.sys.input_names().len())
            .map_err(|e| Kind::Dimension.err(e.to_string()))
    }

    /// The final states of `jobs`, in parallel; the fast exact path of a
    /// Lie system when it applies.
    fn finals(
        &self,
        jobs: &[(Vec<f64>, LibControls)],
        opts: &SimOptions,
    ) -> PyResult<Vec<Result<Vec<f64>, SystemError>>> {
        let pool = pool()?;
        let sys = self.sys.as_ref();
        let ls = self.sys.exact().lie_system();
        if let (Method::Exact, Some(ls)) = (opts.method(), ls) {
            // Validate the starts as `simulate` does, then the compiled
            // closed forms in parallel, normalised into the domain.
            let checked: Vec<Result<(), SystemError>> = jobs
                .iter()
                .map(|(x0, _)| {
                    sys.domain().check(x0).map_err(|v| SystemError::Domain {
                        what: "initial state".into(),
                        state: x0.clone(),
                        constraint: v.to_string(),
                    })
                })
                .collect();
            if let Some((i, Err(e))) = checked.iter().enumerate().find(|(_, r)| r.is_err()) {
                return Err(job_err(i, e));
            }
            let mut out = batch::final_states_in(pool, ls, jobs);
            for s in out.iter_mut().flatten() {
                sys.domain().normalise(s);
            }
            return Ok(out);
        }
        Ok(pool.install(|| {
            jobs.par_iter()
                .map(|(x0, c)| simulate(sys, x0, c, opts).map(|t| t.final_state().to_vec()))
                .collect()
        }))
    }
}

#[pymethods]
impl System {
    /// The name (as on the command line).
    #[getter]
    fn name(&self) -> &str {
        self.sys.name()
    }

    /// The state coordinate names.
    #[getter]
    fn state_names(&self) -> Vec<String> {
        self.sys
            .state_names()
            .iter()
            .map(|s| s.to_string())
            .collect()
    }

    /// The (physical) input names.
    #[getter]
    fn input_names(&self) -> Vec<String> {
        self.sys
            .input_names()
            .iter()
            .map(|s| s.to_string())
            .collect()
    }

    /// The number of states `n`.
    #[getter]
    fn dim(&self) -> usize {
        self.sys.state_names().len()
    }

    /// The domain, in words (periodic coordinates, intervals).
    #[getter]
    fn domain(&self) -> String {
        self.sys.domain().to_string()
    }

    /// The right-hand side `f(x, u)`: `x` of shape `(n,)` or `(m, n)`, `u`
    /// of shape `(k,)` or `(m, k)` (one of them may be one against a
    /// batch); the result has the shape of the batch. Raises `DomainError`
    /// outside the domain.
    fn rhs<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        u: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self.dim();
        let xs = rows(x, "x", Some(n))?;
        let us = rows(u, "u", Some(self.sys.input_names().len()))?;
        let (m, single) = pair(&xs, &us, ("x", "u"))?;
        let mut data = vec![0.0; m * n];
        for (i, dx) in data.chunks_mut(n.max(1)).enumerate().take(m) {
            self.sys
                .rhs(xs.pick(i), us.pick(i), dx)
                .map_err(|e| py_err_at(single, i, e))?;
        }
        out_rows(py, data, m, n, single)
    }

    /// Simulates from `x0` under `controls` (a `Controls` or a controls
    /// document): `method="exact"` (Wei–Norman by quadratures and the
    /// action, the feedback, or a closed form) or `"direct"` (adaptive
    /// Dormand–Prince on `f(x, u)` with `rtol`, `atol = rtol / 100`).
    /// Returns `(t, x)`: `samples + 1` times, shape `(samples + 1,)`, and
    /// the states there, shape `(samples + 1, n)`. `inputs` says which
    /// inputs the controls give (`"chained"` or `"physical"`, for the car).
    #[pyo3(signature = (x0, controls, method = "exact", samples = 100, inputs = None, rtol = 1e-12))]
    #[allow(clippy::too_many_arguments)] // the keyword arguments of the Python method
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        x0: &Bound<'py, PyAny>,
        controls: &Bound<'py, PyAny>,
        method: &str,
        samples: usize,
        inputs: Option<&str>,
        rtol: f64,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let x0 = vector(x0, "x0", Some(self.dim()))?;
        let c = controls_of(controls)?;
        self.check_arity(&c)?;
        let opts = self.options(method, samples, inputs, rtol)?;
        let sys = self.sys.as_ref();
        let traj = py
            .detach(|| simulate(sys, &x0, &c, &opts))
            .map_err(py_err)?;
        let t = numpy::PyArray1::from_vec(py, traj.t.clone()).into_any();
        let x = out_states(py, &traj.states)?;
        PyTuple::new(py, [t, x])
    }

    /// The final states of many trajectories at once: `x0s` of shape `(m,
    /// n)`, `controls_list` a list of `m` controls (or one for all);
    /// returns shape `(m, n)`. Runs in parallel (rayon) with the GIL
    /// released; the exact method of a Lie system uses the compiled closed
    /// forms (no sampling). An error names the trajectory.
    #[pyo3(signature = (x0s, controls_list, method = "exact", inputs = None, rtol = 1e-12))]
    fn simulate_batch<'py>(
        &self,
        py: Python<'py>,
        x0s: &Bound<'py, PyAny>,
        controls_list: &Bound<'py, PyAny>,
        method: &str,
        inputs: Option<&str>,
        rtol: f64,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self.dim();
        let starts = rows(x0s, "x0s", Some(n))?;
        let m = starts.m;
        let controls: Vec<LibControls> = match controls_of(controls_list) {
            Ok(c) => vec![c; m],
            Err(_) => {
                let list: Vec<Bound<'py, PyAny>> = controls_list
                    .try_iter()
                    .map_err(|_| {
                        Kind::Spec.err("controls_list must be a list of controls, or one controls")
                    })?
                    .collect::<PyResult<_>>()?;
                if list.len() != m {
                    return Err(Kind::Dimension
                        .err(format!("{m} initial states but {} controls", list.len())));
                }
                list.iter().map(controls_of).collect::<PyResult<_>>()?
            }
        };
        for c in &controls {
            self.check_arity(c)?;
        }
        let opts = self.options(method, 1, inputs, rtol)?;
        let jobs: Vec<(Vec<f64>, LibControls)> =
            starts.to_vecs().into_iter().zip(controls).collect();
        let results = py.detach(|| self.finals(&jobs, &opts))?;
        let mut data = Vec::with_capacity(m * n);
        for (i, r) in results.into_iter().enumerate() {
            data.extend(r.map_err(|e| job_err(i, &e))?);
        }
        out_rows(py, data, m, n, starts.single)
    }

    /// Exact steering from `x_from` to `x_to`: the controls of the
    /// library's exact method (Newton on the endpoint map of polynomial
    /// controls, or a closed form), every `|input|` at most `bound` if one
    /// is given (met by slowing down in time). The car (a system with a
    /// `lie_form`) is steered in its chained inputs; `inputs="physical"`
    /// gives the controls in its physical inputs instead (through the
    /// feedback, as `lie steer --inputs physical`: they reach the goal by
    /// direct integration; a bound met by the chained inputs does not
    /// bound the physical ones). `optimal=True` gives the minimum-energy controls on
    /// `[0, horizon]` (default horizon 1): normal extremals of Pontryagin's
    /// principle found by shooting (a closed form for Brockett), reaching
    /// the goal to `1e-10`; not with `bound`; `NoSolutionError` where the
    /// shooting does not converge or the system is not nilpotent;
    /// `exhaustive=True` tries every start of the shooting on every lift
    /// and keeps the cheapest (slower; by default a lift stops at its first
    /// local minimum not above the exact steering's cost); `atlas=False`
    /// does not start the shooting of a chained-form system (`chained:4`,
    /// `chained:5`, the car) from the stored atlas of extremals.
    #[pyo3(signature = (x_from, x_to, optimal = false, bound = None, horizon = None, inputs = None, exhaustive = false, atlas = true))]
    #[allow(clippy::too_many_arguments)]
    fn steer(
        &self,
        py: Python<'_>,
        x_from: &Bound<'_, PyAny>,
        x_to: &Bound<'_, PyAny>,
        optimal: bool,
        bound: Option<f64>,
        horizon: Option<f64>,
        inputs: Option<&str>,
        exhaustive: bool,
        atlas: bool,
    ) -> PyResult<Controls> {
        let physical = match inputs_of(inputs)? {
            Some(InputKind::Physical) if optimal => {
                return Err(Kind::Parameter
                    .err("inputs='physical' applies to the exact steering, not to optimal=True"));
            }
            kind => kind == Some(InputKind::Physical),
        };
        let n = self.dim();
        let a = vector(x_from, "x_from", Some(n))?;
        let b = vector(x_to, "x_to", Some(n))?;
        let sys = self.sys.as_ref();
        if optimal {
            if bound.is_some() {
                return Err(Kind::Parameter.err(
                    "bound applies to the exact steering; optimal=True takes a horizon instead",
                ));
            }
            let opts = OptimalOptions {
                horizon: horizon.unwrap_or(1.0),
                exhaustive,
                atlas,
                ..OptimalOptions::default()
            };
            let r = py
                .detach(|| steer_optimal(sys, &a, &b, &opts))
                .map_err(py_err)?;
            return Ok(Controls { c: r.controls });
        }
        if horizon.is_some() {
            return Err(Kind::Parameter.err("horizon applies to optimal=True only"));
        }
        if exhaustive {
            return Err(Kind::Parameter.err("exhaustive applies to optimal=True only"));
        }
        if !atlas {
            return Err(Kind::Parameter.err("atlas applies to optimal=True only"));
        }
        let opts = SteerOptions {
            bound,
            ..SteerOptions::default()
        };
        let c = py
            .detach(|| {
                let r = steer(sys, &a, &b, &opts)?;
                if physical {
                    physical_controls(sys, &a, &r.controls)
                } else {
                    Ok(r.controls)
                }
            })
            .map_err(py_err)?;
        Ok(Controls { c })
    }

    fn __repr__(&self) -> String {
        format!(
            "liesys.System('{}', states={:?}, inputs={:?})",
            self.sys.name(),
            self.sys.state_names(),
            self.sys.input_names()
        )
    }
}

/// The control system of a name: `brockett`, `rigid-body`,
/// `kinematic-car` (parameter `wheelbase`, default 1), `chained:N`,
/// `unicycle`, `riccati`; or of a spec file with a `[system]`, whose
/// parameters are given as keywords (`l=2.7`, or `params={"l": 2.7}`;
/// numbers or strings such as `"1/2"`, read exactly).
///
/// Raises `SpecError` for an unknown name, a spec error or a parameter
/// the spec does not declare, `ParameterError` for a parameter out of
/// range or not known.
#[pyfunction]
#[pyo3(signature = (name_or_spec_path, **params))]
pub(crate) fn system(
    name_or_spec_path: &Bound<'_, PyAny>,
    params: Option<&Bound<'_, PyDict>>,
) -> PyResult<System> {
    let name = name_or_path(name_or_spec_path)?;
    let is_file = std::path::Path::new(&name).is_file()
        && matches!(
            lie_systems::system_by_name(&name, 1.0),
            Err(SystemError::UnknownSystem { .. })
        );
    let mut wheelbase = 1.0;
    let mut values: Vec<(String, lie_core::Rational)> = Vec::new();
    let mut take = |key: String, v: &Bound<'_, PyAny>| -> PyResult<()> {
        if is_file {
            let text = match v.extract::<String>() {
                Ok(s) => s,
                Err(_) => v
                    .extract::<f64>()
                    .map_err(|_| {
                        Kind::Parameter.err(format!("the parameter {key} must be a number"))
                    })?
                    .to_string(),
            };
            let (n, q) = lie_core::SpecParameter::parse_assignment(&format!("{key}={text}"))
                .map_err(py_err)?;
            values.push((n, q));
            return Ok(());
        }
        match key.as_str() {
            "wheelbase" => {
                wheelbase = v
                    .extract::<f64>()
                    .map_err(|_| Kind::Parameter.err("the wheelbase must be a number"))?;
                Ok(())
            }
            other => Err(Kind::Parameter.err(format!(
                "unknown parameter '{other}' (systems take: wheelbase, for kinematic-car; spec files take their [system] parameters)"
            ))),
        }
    };
    if let Some(p) = params {
        for (k, v) in p.iter() {
            let key: String = k.extract()?;
            if key == "params" {
                if let Ok(d) = v.cast::<PyDict>() {
                    for (k2, v2) in d.iter() {
                        take(k2.extract()?, &v2)?;
                    }
                    continue;
                }
            }
            take(key, &v)?;
        }
    }
    resolve_system(&name, wheelbase, &values)
        .map(|sys| System { sys })
        .map_err(py_err)
}
