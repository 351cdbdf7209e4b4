//! Conversions at the boundary: NumPy arrays of `float64` in and out
//! (vectorised over the leading axis), JSON values, exact rationals as
//! `fractions.Fraction`.

use numpy::ndarray::{Array2, Array3};
use numpy::{AllowTypeChange, IntoPyArray, PyArray1, PyArrayLikeDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyString;

use lie_core::Rational;

use crate::errors::Kind;

/// Vectors read from an array of shape `(n,)` (one vector) or `(m, n)`
/// (`m` vectors, the leading axis), row-major.
pub(crate) struct Rows {
    /// The entries, row after row.
    pub(crate) data: Vec<f64>,
    /// The number of rows.
    pub(crate) m: usize,
    /// The length of each row.
    pub(crate) n: usize,
    /// Whether the input was one vector (shape `(n,)`).
    pub(crate) single: bool,
}

impl Rows {
    /// Row `i`.
    pub(crate) fn row(&self, i: usize) -> &[f64] {
        &self.data[i * self.n..(i + 1) * self.n]
    }

    /// Row `i` of a batch paired with another ([`pair`]): row 0 of a single
    /// vector, broadcast.
    pub(crate) fn pick(&self, i: usize) -> &[f64] {
        self.row(if self.single { 0 } else { i })
    }

    /// The rows, each an owned vector.
    pub(crate) fn to_vecs(&self) -> Vec<Vec<f64>> {
        (0..self.m).map(|i| self.row(i).to_vec()).collect()
    }
}

/// Reads `obj` (an array or a nested sequence of numbers) as vectors of
/// length `n` (any length if `None`), finite.
///
/// Raises `SpecError` if it is not an array of numbers, `DimensionError`
/// for another shape, `DomainError` for a value that is not finite.
pub(crate) fn rows(obj: &Bound<'_, PyAny>, what: &str, n: Option<usize>) -> PyResult<Rows> {
    let a: PyArrayLikeDyn<'_, f64, AllowTypeChange> = obj
        .extract()
        .map_err(|e: PyErr| Kind::Spec.err(format!("{what} is not an array of numbers ({e})")))?;
    let shape = a.shape().to_vec();
    let (m, len, single) = match shape.as_slice() {
        [len] => (1, *len, true),
        [m, len] => (*m, *len, false),
        _ => {
            return Err(Kind::Dimension.err(format!(
                "{what} must have shape (n,) or (m, n), got {shape:?}"
            )));
        }
    };
    if let Some(n) = n
        && len != n
    {
        return Err(Kind::Dimension.err(format!(
            "expected {what} of length {n}, got {len} (shape {shape:?})"
        )));
    }
    let data: Vec<f64> = match a.as_slice() {
        Ok(s) => s.to_vec(),
        Err(_) => a.as_array().iter().copied().collect(),
    };
    if let Some(k) = data.iter().position(|x| !x.is_finite()) {
        let at = if single {
            format!("entry {k}")
        } else {
            format!("row {}, entry {}", k / len.max(1), k % len.max(1))
        };
        return Err(Kind::Domain.err(format!(
            "{what} has a value that is not finite ({at}: {})",
            data[k]
        )));
    }
    Ok(Rows {
        data,
        m,
        n: len,
        single,
    })
}

/// The number of rows of `a` and `b` taken together (one vector
/// broadcasts against a batch), and whether both are single vectors.
/// Raises `DimensionError` for two batches of different sizes.
pub(crate) fn pair(a: &Rows, b: &Rows, names: (&str, &str)) -> PyResult<(usize, bool)> {
    let m = match (a.single, b.single) {
        (true, true) => 1,
        (true, false) => b.m,
        (false, true) => a.m,
        (false, false) if a.m == b.m => a.m,
        (false, false) => {
            return Err(Kind::Dimension.err(format!(
                "{} and {} hold {} and {} rows: give as many of each, or one",
                names.0, names.1, a.m, b.m
            )));
        }
    };
    Ok((m, a.single && b.single))
}

/// One vector of length `n` (any if `None`): as [`rows`], shape `(n,)` only.
pub(crate) fn vector(obj: &Bound<'_, PyAny>, what: &str, n: Option<usize>) -> PyResult<Vec<f64>> {
    let r = rows(obj, what, n)?;
    if !r.single {
        return Err(Kind::Dimension.err(format!(
            "{what} must be one vector of shape (n,), got {} rows",
            r.m
        )));
    }
    Ok(r.data)
}

/// Vectors of length `n` as an array: `(n,)` if `single`, else `(m, n)`.
pub(crate) fn out_rows<'py>(
    py: Python<'py>,
    data: Vec<f64>,
    m: usize,
    n: usize,
    single: bool,
) -> PyResult<Bound<'py, PyAny>> {
    if single {
        return Ok(PyArray1::from_vec(py, data).into_any());
    }
    let a = Array2::from_shape_vec((m, n), data)
        .map_err(|e| Kind::Dimension.err(format!("cannot shape the result: {e}")))?;
    Ok(a.into_pyarray(py).into_any())
}

/// `m` square `n x n` matrices as an array: `(n, n)` if `single`, else
/// `(m, n, n)`; `data` holds them one after another, row-major.
pub(crate) fn out_matrices<'py>(
    py: Python<'py>,
    data: Vec<f64>,
    m: usize,
    n: usize,
    single: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let shaped = |e: numpy::ndarray::ShapeError| {
        Kind::Dimension.err(format!("cannot shape the result: {e}"))
    };
    if single {
        let a = Array2::from_shape_vec((n, n), data).map_err(shaped)?;
        return Ok(a.into_pyarray(py).into_any());
    }
    let a = Array3::from_shape_vec((m, n, n), data).map_err(shaped)?;
    Ok(a.into_pyarray(py).into_any())
}

/// States (rows of equal length) as a `(k, n)` array.
pub(crate) fn out_states<'py>(py: Python<'py>, states: &[Vec<f64>]) -> PyResult<Bound<'py, PyAny>> {
    let n = states.first().map_or(0, Vec::len);
    let data: Vec<f64> = states.iter().flatten().copied().collect();
    out_rows(py, data, states.len(), n, false)
}

static JSON_LOADS: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static JSON_DUMPS: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static FRACTION: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

fn cached<'py>(
    py: Python<'py>,
    cell: &'static PyOnceLock<Py<PyAny>>,
    module: &str,
    name: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let f = cell.get_or_try_init(py, || -> PyResult<Py<PyAny>> {
        Ok(py.import(module)?.getattr(name)?.unbind())
    })?;
    Ok(f.bind(py).clone())
}

/// A JSON value as Python objects (dicts, lists, numbers, strings, None).
pub(crate) fn json_to_py<'py>(
    py: Python<'py>,
    v: &serde_json::Value,
) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(v)
        .map_err(|e| Kind::Other.err(format!("cannot serialise a result: {e}")))?;
    cached(py, &JSON_LOADS, "json", "loads")?.call1((text,))
}

/// A Python object (a dict of a JSON document) as JSON text; a `str` is
/// taken as JSON text already. Raises `SpecError` if it is not JSON.
pub(crate) fn py_to_json_text(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<String> {
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(s.to_cow()?.into_owned());
    }
    let dumps = cached(obj.py(), &JSON_DUMPS, "json", "dumps")?;
    let text = dumps
        .call1((obj,))
        .map_err(|e| Kind::Spec.err(format!("{what} is not a JSON document ({e})")))?;
    text.extract::<String>()
}

/// A rational as a `fractions.Fraction`.
pub(crate) fn fraction<'py>(py: Python<'py>, q: &Rational) -> PyResult<Bound<'py, PyAny>> {
    cached(py, &FRACTION, "fractions", "Fraction")?.call1((q.to_string(),))
}

/// A Python number (int, `Fraction`, float, or a string `p/q`) as an
/// exact rational (a float exactly, as `Fraction(float)` does).
pub(crate) fn rational(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Rational> {
    let f = cached(obj.py(), &FRACTION, "fractions", "Fraction")?
        .call1((obj,))
        .map_err(|e| Kind::Spec.err(format!("{what}: not a finite rational number ({e})")))?;
    let text: String = f.str()?.extract()?;
    text.parse::<Rational>()
        .map_err(|e| Kind::Spec.err(format!("{what}: {e}")))
}

/// A built-in name or a spec-file path: a `str` or an `os.PathLike`.
pub(crate) fn name_or_path(obj: &Bound<'_, PyAny>) -> PyResult<String> {
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(s.to_cow()?.into_owned());
    }
    let path = obj
        .py()
        .import("os")?
        .getattr("fspath")?
        .call1((obj,))
        .map_err(|e| Kind::Spec.err(format!("expected a name or a path ({e})")))?;
    path.extract::<String>()
}
