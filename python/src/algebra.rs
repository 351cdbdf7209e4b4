//! `liesys.algebra(...)`: a Lie algebra from structure constants, exact.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};

use lie_core::{LieAlgebra, Rational, Subspace};

use crate::convert::{fraction, name_or_path, rational};
use crate::errors::{Kind, py_err};

/// A finite-dimensional real Lie algebra given by exact structure
/// constants `[a_i, a_j] = sum_k c_ij^k a_k` over Q.
///
/// Made by `liesys.algebra(name_or_spec_path)`. Elements are given as an
/// expression in the basis names (`"2*a1 - a3/2"`), a dict basis-name ->
/// number, or a sequence of `dim` numbers; numbers are ints, `Fraction`s,
/// floats (taken exactly) or strings `"p/q"`. Results are exact: dicts
/// basis-name -> `fractions.Fraction` (zero coefficients left out).
#[pyclass(name = "Algebra", module = "liesys", frozen)]
pub(crate) struct Algebra {
    pub(crate) g: LieAlgebra,
}

/// The algebra of a built-in name or a spec file.
pub(crate) fn resolve(obj: &Bound<'_, PyAny>) -> PyResult<LieAlgebra> {
    lie_core::resolve_algebra(&name_or_path(obj)?).map_err(py_err)
}

impl Algebra {
    /// An element given as an expression, a dict or a sequence.
    fn parse(&self, obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<Rational>> {
        let g = &self.g;
        if let Ok(s) = obj.cast::<PyString>() {
            return g.parse_element(&s.to_cow()?).map_err(py_err);
        }
        if let Ok(d) = obj.cast::<PyDict>() {
            let mut v = vec![Rational::ZERO; g.dim()];
            for (k, c) in d.iter() {
                let name: String = k
                    .extract()
                    .map_err(|_| Kind::Spec.err(format!("{what}: the keys must be basis names")))?;
                let i = g.index_of(&name).map_err(py_err)?;
                v[i] = rational(&c, &format!("{what}[{name}]"))?;
            }
            return Ok(v);
        }
        let items: Vec<Bound<'_, PyAny>> = obj.try_iter().map_err(|_| {
            Kind::Spec.err(format!(
                "{what}: expected an expression, a dict basis-name -> number or a sequence of {} numbers",
                g.dim()
            ))
        })?
        .collect::<PyResult<_>>()?;
        if items.len() != g.dim() {
            return Err(Kind::Dimension.err(format!(
                "expected {what} of length {}, got {}",
                g.dim(),
                items.len()
            )));
        }
        items
            .iter()
            .enumerate()
            .map(|(i, c)| rational(c, &format!("{what}[{i}]")))
            .collect()
    }

    /// `v` as a dict basis-name -> Fraction of its non-zero coefficients.
    fn to_dict<'py>(&self, py: Python<'py>, v: &[Rational]) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, c) in self.g.basis().iter().zip(v) {
            if *c != Rational::ZERO {
                d.set_item(name, fraction(py, c)?)?;
            }
        }
        Ok(d)
    }

    fn dims(series: Vec<Subspace>) -> Vec<usize> {
        series.iter().map(Subspace::dim).collect()
    }
}

#[pymethods]
impl Algebra {
    /// The algebra's name.
    #[getter]
    fn name(&self) -> &str {
        self.g.name()
    }

    /// The dimension `n`.
    #[getter]
    fn dim(&self) -> usize {
        self.g.dim()
    }

    /// The basis names `a_1..a_n`, in order.
    #[getter]
    fn basis(&self) -> Vec<String> {
        self.g.basis().to_vec()
    }

    /// An element (an expression, a dict or a sequence) as a dict
    /// basis-name -> Fraction of its non-zero coefficients.
    fn element<'py>(&self, py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
        let v = self.parse(x, "x")?;
        self.to_dict(py, &v)
    }

    /// The bracket `[a, b]` as a dict basis-name -> Fraction.
    fn bracket<'py>(
        &self,
        py: Python<'py>,
        a: &Bound<'py, PyAny>,
        b: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let x = self.parse(a, "a")?;
        let y = self.parse(b, "b")?;
        let z = self.g.try_bracket(&x, &y).map_err(py_err)?;
        self.to_dict(py, &z)
    }

    /// The non-zero brackets `[a_i, a_j]`, `i < j`, as dicts `{"left",
    /// "right", "value"}` with `value` an expression in the basis names.
    #[getter]
    fn brackets<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let g = &self.g;
        let out = PyList::empty(py);
        for (i, j, v) in g.nonzero_brackets() {
            let d = PyDict::new(py);
            d.set_item("left", &g.basis()[i])?;
            d.set_item("right", &g.basis()[j])?;
            d.set_item("value", g.format_element(&v))?;
            out.append(d)?;
        }
        Ok(out)
    }

    /// Whether the algebra is nilpotent.
    #[getter]
    fn is_nilpotent(&self) -> bool {
        self.g.is_nilpotent()
    }

    /// Whether the algebra is solvable.
    #[getter]
    fn is_solvable(&self) -> bool {
        self.g.is_solvable()
    }

    /// The nilpotency step (the last `s` with `g_s != 0`), `None` if the
    /// algebra is not nilpotent.
    #[getter]
    fn step(&self) -> Option<usize> {
        self.g.step()
    }

    /// A basis of the centre, each element a dict basis-name -> Fraction.
    fn center<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.g
            .center()
            .basis()
            .iter()
            .map(|v| self.to_dict(py, v))
            .collect()
    }

    /// The dimensions of the lower central series `g_1 = g`, `g_(k+1) =
    /// [g, g_k]`, down to where it stops.
    #[getter]
    fn lower_central_series(&self) -> Vec<usize> {
        Algebra::dims(self.g.lower_central_series())
    }

    /// The dimensions of the derived series `g^(0) = g`, `g^(k+1) =
    /// [g^(k), g^(k)]`, down to where it stops.
    #[getter]
    fn derived_series(&self) -> Vec<usize> {
        Algebra::dims(self.g.derived_series())
    }

    /// The dimensions of the upper central series (the centre, then the
    /// preimages of the centres of the quotients).
    #[getter]
    fn upper_central_series(&self) -> Vec<usize> {
        Algebra::dims(self.g.upper_central_series())
    }

    /// The Killing form `B(a_i, a_j) = tr(ad a_i ad a_j)` as an `n x n`
    /// list of Fractions.
    fn killing_form<'py>(&self, py: Python<'py>) -> PyResult<Vec<Vec<Bound<'py, PyAny>>>> {
        self.g
            .killing_form()
            .iter()
            .map(|r| r.iter().map(|c| fraction(py, c)).collect())
            .collect()
    }

    /// The matrix of `ad(x)` (column `j` holds `[x, a_j]`) as an `n x n`
    /// list of Fractions; `x` an element as for `bracket`.
    fn ad<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<Vec<Vec<Bound<'py, PyAny>>>> {
        let v = self.parse(x, "x")?;
        self.g
            .ad_of(&v)
            .iter()
            .map(|r| r.iter().map(|c| fraction(py, c)).collect())
            .collect()
    }

    fn __repr__(&self) -> String {
        format!(
            "liesys.Algebra('{}', dim={}, basis={:?})",
            self.g.name(),
            self.g.dim(),
            self.g.basis()
        )
    }
}

/// The Lie algebra of a built-in name (`heisenberg`, `rigid-body`,
/// `kinematic-car`, `chained:N`, `free-nilpotent:G,S`, `se2`, `so3`,
/// `sl2`, `aff1`) or a TOML spec file (a `str` or an `os.PathLike`).
///
/// Raises `SpecError` for an unknown name or a spec file that does not
/// parse (with its file, line and column).
#[pyfunction]
pub(crate) fn algebra(name_or_spec_path: &Bound<'_, PyAny>) -> PyResult<Algebra> {
    Ok(Algebra {
        g: resolve(name_or_spec_path)?,
    })
}
