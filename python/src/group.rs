//! `liesys.group(...)`: group laws in coordinates of the first or second
//! kind, vectorised over the leading axis.

use pyo3::prelude::*;
use pyo3::types::PyDict;

use lie_core::{LieAlgebra, Poly};
use lie_groups::{
    Coordinates, ExactGroup, GroupError, GroupLaw, MatrixRepresentation, NumericGroup,
};

use crate::algebra::{Algebra, resolve};
use crate::convert::{Rows, name_or_path, out_matrices, out_rows, pair, rows};
use crate::errors::{Kind, py_err, py_err_at};

/// The group law behind a [`Group`] (one per Python object: its size does
/// not matter).
#[allow(clippy::large_enum_variant)]
enum Law {
    /// The exact polynomial laws of a nilpotent algebra.
    Exact(ExactGroup),
    /// A faithful matrix representation (any algebra with a built-in one),
    /// with the reason there is no exact law.
    Numeric(NumericGroup, GroupError),
}

/// The simply connected group of a Lie algebra in coordinates of the first
/// kind (`g = exp(sum x_i a_i)`) or of the second kind (`g = exp(x_1 a_1)
/// ... exp(x_n a_n)`, in the written order).
///
/// Made by `liesys.group(name_or_spec, coords="first", order=None)`.
/// Nilpotent algebras get their exact polynomial laws (`law()` prints
/// them); others a faithful matrix representation where one is built in
/// (`se2`, `so3`, `sl2`, ...), numerically. Every method takes one
/// element, shape `(n,)`, or a batch, shape `(m, n)` (the leading axis),
/// and returns the same shape (`adjoint`: `(n, n)` or `(m, n, n)`);
/// `compose` broadcasts one element against a batch.
#[pyclass(name = "Group", module = "liesys", frozen)]
pub(crate) struct Group {
    law: Law,
    g: LieAlgebra,
}

/// Batches below this size run without releasing the GIL (the release
/// costs more than the work).
const DETACH_FROM: usize = 256;

impl Group {
    fn laws(&self) -> &(dyn GroupLaw<f64> + Sync) {
        match &self.law {
            Law::Exact(e) => e,
            Law::Numeric(n, _) => n,
        }
    }

    /// `f` on every row of `x`, the rows of the result of length `out`.
    fn map_rows<'py, F>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        what: &str,
        f: F,
    ) -> PyResult<(Rows, Vec<f64>)>
    where
        F: Fn(&(dyn GroupLaw<f64> + Sync), &[f64]) -> Result<Vec<f64>, GroupError> + Sync,
    {
        let r = rows(x, what, Some(self.g.dim()))?;
        let law = self.laws();
        let run = |r: &Rows| -> Result<Vec<f64>, (usize, GroupError)> {
            let mut data = Vec::new();
            for i in 0..r.m {
                data.extend(f(law, r.row(i)).map_err(|e| (i, e))?);
            }
            Ok(data)
        };
        let result = if r.m >= DETACH_FROM {
            py.detach(|| run(&r))
        } else {
            run(&r)
        };
        let data = result.map_err(|(i, e)| py_err_at(r.single, i, e))?;
        Ok((r, data))
    }
}

fn strings(v: &[Poly]) -> Vec<String> {
    v.iter().map(|p| p.to_string()).collect()
}

fn matrix(m: &[Vec<Poly>]) -> Vec<Vec<String>> {
    m.iter().map(|r| strings(r)).collect()
}

#[pymethods]
impl Group {
    /// The dimension `n`.
    #[getter]
    fn dim(&self) -> usize {
        self.g.dim()
    }

    /// The Lie algebra.
    #[getter]
    fn algebra(&self) -> Algebra {
        Algebra { g: self.g.clone() }
    }

    /// `"first"` or `"second"`.
    #[getter]
    fn coords(&self) -> &'static str {
        self.coordinates().kind_name()
    }

    /// The order of the product of exponentials, as basis names (the basis
    /// order for coordinates of the first kind).
    #[getter]
    fn order(&self) -> Vec<String> {
        self.coordinates()
            .order(self.g.dim())
            .iter()
            .map(|&i| self.g.basis()[i].clone())
            .collect()
    }

    /// Whether the laws are the exact polynomial ones (a nilpotent algebra).
    #[getter]
    fn is_exact(&self) -> bool {
        matches!(self.law, Law::Exact(_))
    }

    /// The identity, shape `(n,)`.
    fn identity<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        out_rows(py, self.laws().identity(), 1, self.g.dim(), true)
    }

    /// The product `x y`: shapes `(n,)` or `(m, n)`, one of them may be a
    /// single element against a batch.
    fn compose<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        y: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self.g.dim();
        let a = rows(x, "x", Some(n))?;
        let b = rows(y, "y", Some(n))?;
        let (m, single) = pair(&a, &b, ("x", "y"))?;
        let law = self.laws();
        let run = || -> Result<Vec<f64>, (usize, GroupError)> {
            let mut data = Vec::with_capacity(m * n);
            for i in 0..m {
                data.extend(law.compose(a.pick(i), b.pick(i)).map_err(|e| (i, e))?);
            }
            Ok(data)
        };
        let data = if m >= DETACH_FROM {
            py.detach(run)
        } else {
            run()
        };
        let data = data.map_err(|(i, e)| py_err_at(single, i, e))?;
        out_rows(py, data, m, n, single)
    }

    /// The inverse `x^-1`, same shape as `x`.
    fn inverse<'py>(&self, py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let (r, data) = self.map_rows(py, x, "x", |l, v| l.inverse(v))?;
        out_rows(py, data, r.m, r.n, r.single)
    }

    /// The coordinates of `exp(sum v_i a_i)`, same shape as `v`.
    fn exp<'py>(&self, py: Python<'py>, v: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let (r, data) = self.map_rows(py, v, "v", |l, v| l.exp(v))?;
        out_rows(py, data, r.m, r.n, r.single)
    }

    /// The algebra element `v` with `exp(v) = x`, same shape as `x`
    /// (`DomainError` where the logarithm is not defined).
    fn log<'py>(&self, py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let (r, data) = self.map_rows(py, x, "x", |l, v| l.log(v))?;
        out_rows(py, data, r.m, r.n, r.single)
    }

    /// `Ad(x)` as a matrix (column `j` is `Ad(x) a_j`): `(n, n)` for one
    /// element, `(m, n, n)` for a batch.
    fn adjoint<'py>(&self, py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let (r, data) = self.map_rows(py, x, "x", |l, v| l.adjoint(v).map(row_major))?;
        out_matrices(py, data, r.m, r.n, r.single)
    }

    /// The right-trivialised derivative `R(x)`, `g' g^-1 = sum_i (R(x)
    /// x')_i a_i`: `(n, n)` or `(m, n, n)`.
    fn right_trivialized<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (r, data) = self.map_rows(py, x, "x", |l, v| l.right_trivialized(v).map(row_major))?;
        out_matrices(py, data, r.m, r.n, r.single)
    }

    /// The left-trivialised derivative `L(x)`, `g^-1 g' = sum_i (L(x)
    /// x')_i a_i`: `(n, n)` or `(m, n, n)`.
    fn left_trivialized<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (r, data) = self.map_rows(py, x, "x", |l, v| l.left_trivialized(v).map(row_major))?;
        out_matrices(py, data, r.m, r.n, r.single)
    }

    /// The exact laws as strings in the expression syntax, the content of
    /// `lie group --json`: `algebra`, `coords`, `order`, `product` (`n`
    /// expressions in `x1..xn, y1..yn`), `inverse`, `adjoint`,
    /// `right_trivialized`, `left_trivialized`, `to_first_kind`,
    /// `from_first_kind`.
    ///
    /// Raises `NoSolutionError` when the algebra is not nilpotent (no
    /// polynomial laws).
    fn law<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let e = match &self.law {
            Law::Exact(e) => e,
            Law::Numeric(_, why) => return Err(py_err(why.clone())),
        };
        e.check_dense_matrices().map_err(py_err)?;
        let d = PyDict::new(py);
        d.set_item("algebra", self.g.name())?;
        d.set_item("coords", self.coords())?;
        d.set_item("order", self.order())?;
        d.set_item("product", strings(e.compose_law()))?;
        d.set_item("inverse", strings(e.inverse_law()))?;
        d.set_item("adjoint", matrix(e.adjoint_law()))?;
        d.set_item("right_trivialized", matrix(e.right_trivialized_law()))?;
        d.set_item("left_trivialized", matrix(e.left_trivialized_law()))?;
        d.set_item("to_first_kind", strings(e.to_first_kind()))?;
        d.set_item("from_first_kind", strings(e.from_first_kind()))?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "liesys.Group('{}', coords='{}', order={:?}, exact={})",
            self.g.name(),
            self.coords(),
            self.order(),
            self.is_exact()
        )
    }
}

impl Group {
    fn coordinates(&self) -> &Coordinates {
        match &self.law {
            Law::Exact(e) => e.coordinates(),
            Law::Numeric(n, _) => n.coordinates(),
        }
    }
}

/// The entries of a square matrix, row after row.
fn row_major(m: nalgebra::DMatrix<f64>) -> Vec<f64> {
    let n = m.nrows();
    let mut out = Vec::with_capacity(n * m.ncols());
    for i in 0..n {
        for j in 0..m.ncols() {
            out.push(m[(i, j)]);
        }
    }
    out
}

/// The group of an algebra (a built-in name or a spec file) in coordinates
/// of the first kind (`coords="first"`) or of the second kind
/// (`coords="second"`, the product in `order`, basis names; default the
/// basis order).
///
/// Raises `SpecError` for a bad name, coords or order, `NoSolutionError`
/// for an algebra that is neither nilpotent nor has a built-in matrix
/// representation.
#[pyfunction]
#[pyo3(signature = (name_or_spec, coords = "first", order = None))]
pub(crate) fn group(
    name_or_spec: &Bound<'_, PyAny>,
    coords: &str,
    order: Option<Vec<String>>,
) -> PyResult<Group> {
    let name = name_or_path(name_or_spec)?;
    let g = resolve(name_or_spec)?;
    let coordinates = match (coords, &order) {
        ("first", Some(_)) => {
            return Err(Kind::Spec.err("order only applies to coords='second'"));
        }
        ("first", None) => Coordinates::First,
        ("second", None) => Coordinates::second(g.dim()),
        ("second", Some(names)) => {
            let names: Vec<&str> = names.iter().map(|s| s.trim()).collect();
            Coordinates::second_from_names(&g, &names).map_err(py_err)?
        }
        (other, _) => {
            return Err(
                Kind::Spec.err(format!("coords must be 'first' or 'second', got '{other}'"))
            );
        }
    };
    let law = match ExactGroup::new(&g, coordinates.clone()) {
        Ok(e) => Law::Exact(e),
        Err(why @ GroupError::NotNilpotent { .. }) => {
            let rep = MatrixRepresentation::builtin(&name).map_err(py_err)?;
            Law::Numeric(NumericGroup::new(rep, coordinates), why)
        }
        Err(e) => return Err(py_err(e)),
    };
    Ok(Group { law, g })
}
