//! `liesys.Controls`: the validated controls model of the library.

use pyo3::prelude::*;
use pyo3::types::{PyAny, PyDict, PyType};

use lie_reduction::Controls as LibControls;

use crate::convert::{json_to_py, out_rows, py_to_json_text, rows};
use crate::errors::{Kind, py_err};

/// Controls `u(t)`: segments of a duration each, every input on a segment
/// a constant, a polynomial `c0 + c1 s + ...` or a Fourier series in the
/// local time `s` of the segment.
///
/// `Controls(doc)` reads the controls document (a dict or JSON text, as
/// `lie simulate --controls` reads: `{"segments": [{"duration": 0.5, "u":
/// [1.0, {"poly": [0.0, 2.0]}]}], "inputs": "chained"}`);
/// `Controls.constant([(duration, [u1, u2]), ...])` and
/// `Controls.polynomial([(duration, [[c0, c1, ...], ...]), ...])` build
/// them directly. Raises `SpecError` for a document that is not valid
/// (naming the segment and the input).
#[pyclass(name = "Controls", module = "liesys", frozen)]
#[derive(Clone)]
pub(crate) struct Controls {
    pub(crate) c: LibControls,
}

#[pymethods]
impl Controls {
    #[new]
    fn new(doc: &Bound<'_, PyAny>) -> PyResult<Controls> {
        let text = py_to_json_text(doc, "the controls")?;
        Ok(Controls {
            c: LibControls::from_json(&text).map_err(py_err)?,
        })
    }

    /// Piecewise-constant controls from `(duration, [u1, u2, ...])` pairs.
    #[classmethod]
    fn constant(_cls: &Bound<'_, PyType>, pieces: Vec<(f64, Vec<f64>)>) -> PyResult<Controls> {
        Ok(Controls {
            c: LibControls::constant(&pieces).map_err(py_err)?,
        })
    }

    /// Piecewise-polynomial controls from `(duration, coefficients)` pairs,
    /// `coefficients[k][d]` the coefficient of `s^d` of input `k`.
    #[classmethod]
    fn polynomial(
        _cls: &Bound<'_, PyType>,
        pieces: Vec<(f64, Vec<Vec<f64>>)>,
    ) -> PyResult<Controls> {
        Ok(Controls {
            c: LibControls::polynomial(pieces).map_err(py_err)?,
        })
    }

    /// The controls document as a dict (`Controls(c.to_dict())` gives the
    /// same controls back).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.c.to_json())
    }

    /// The controls document as JSON text.
    fn to_json(&self) -> String {
        self.c.to_json().to_string()
    }

    /// The inputs at time `t`: shape `(k,)` for a number, `(len(t), k)` for
    /// a 1-d array of times (left-continuous at the breakpoints). Raises
    /// `DomainError` for a time outside `[0, total_time]`.
    fn sample<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let (times, single) = match t.extract::<f64>() {
            Ok(x) => (vec![x], true),
            Err(_) => {
                let r = rows(t, "t", None)?;
                if !r.single {
                    return Err(Kind::Dimension.err(format!(
                        "t must be a number or a 1-d array of times, got {} rows",
                        r.m
                    )));
                }
                (r.data, false)
            }
        };
        let total = self.c.total_time();
        let k = self.c.arity();
        let mut data = Vec::with_capacity(times.len() * k);
        for &s in &times {
            if !(0.0..=total).contains(&s) {
                return Err(Kind::Domain.err(format!(
                    "t = {s} is outside the controls' time interval [0, {total}]"
                )));
            }
            data.extend(self.c.eval(s));
        }
        if single {
            return out_rows(py, data, 1, k, true);
        }
        out_rows(py, data, times.len(), k, false)
    }

    /// The total duration.
    #[getter]
    fn total_time(&self) -> f64 {
        self.c.total_time()
    }

    /// The number of inputs.
    #[getter]
    fn arity(&self) -> usize {
        self.c.arity()
    }

    /// The number of segments.
    #[getter]
    fn n_segments(&self) -> usize {
        self.c.segments().len()
    }

    /// The breakpoints `0 = t_0 < t_1 < ... < t_k = total_time`.
    #[getter]
    fn breakpoints(&self) -> Vec<f64> {
        let mut t = vec![0.0];
        for s in self.c.segments() {
            t.push(t[t.len() - 1] + s.duration());
        }
        t
    }

    /// `"chained"`, `"physical"` or `None` (which inputs the document says
    /// it gives).
    #[getter]
    fn inputs(&self) -> Option<&'static str> {
        self.c.kind().map(|k| match k {
            lie_reduction::InputKind::Chained => "chained",
            lie_reduction::InputKind::Physical => "physical",
        })
    }

    /// The largest polynomial degree of an input, `None` with a Fourier
    /// input.
    #[getter]
    fn degree(&self) -> Option<usize> {
        self.c.degree()
    }

    fn __eq__(&self, other: &Controls) -> bool {
        self.c == other.c
    }

    fn __repr__(&self) -> String {
        format!("liesys.Controls({})", self.c.to_json())
    }
}

/// A `Controls` or a controls document (dict or JSON text).
pub(crate) fn controls_of(obj: &Bound<'_, PyAny>) -> PyResult<LibControls> {
    if let Ok(c) = obj.cast::<Controls>() {
        return Ok(c.get().c.clone());
    }
    if obj.cast::<PyDict>().is_ok() || obj.extract::<String>().is_ok() {
        return Controls::new(obj).map(|c| c.c);
    }
    Err(Kind::Spec.err("expected a liesys.Controls or a controls document (a dict or JSON text)"))
}
