//! Numeric groups through faithful matrix representations.

use nalgebra::DMatrix;

use lie_core::LieAlgebra;

use crate::coordinates::{Coordinates, order_names};
use crate::error::{GroupError, LogFailure, NewtonFailure};
use crate::law::{GroupLaw, check_dim};
use crate::representation::{MatrixRepresentation, log_matrix};

/// A numeric group: a faithful representation with a choice of coordinates.
///
/// A [`NumericGroup`] is a [`MatrixRepresentation`] with a choice of
/// [`Coordinates`]; it gives the group law ([`GroupLaw<f64>`]) for any
/// algebra: composition by matrix products, the exponential by nalgebra's
/// matrix exponential, the logarithm near the identity by [`log_matrix`],
/// coordinates of the first kind by projecting the logarithm onto the
/// `A_i`, and coordinates of the second kind by Newton's method with the
/// left-trivialised derivative.
///
/// # Methods
///
/// - [`new`](Self::new): The group of `rep` in the coordinates `coords`
/// - [`representation`](Self::representation): The representation
/// - [`coordinates`](Self::coordinates): The coordinates
/// - [`dim`](Self::dim): The dimension
/// - [`matrix`](Self::matrix): The matrix of the element with coordinates `x`
/// - [`coordinates_of`](Self::coordinates_of): The coordinates of a group matrix (near the identity for the first kind; found by Newton's method for the second)
///
/// # Examples
///
/// ```
/// use lie_groups::{Coordinates, GroupLaw, MatrixRepresentation, NumericGroup};
///
/// let so3 = NumericGroup::new(MatrixRepresentation::builtin("so3").unwrap(), Coordinates::First);
/// let x = [0.1, -0.2, 0.3];
/// let y = [0.05, 0.1, -0.2];
/// let xy = so3.compose(&x, &y).unwrap();
/// // Associativity and inverses, numerically:
/// let back = so3.compose(&xy, &so3.inverse(&y).unwrap()).unwrap();
/// assert!((back[0] - x[0]).abs() < 1e-12 && (back[2] - x[2]).abs() < 1e-12);
/// ```
#[derive(Clone, Debug)]
pub struct NumericGroup {
    rep: MatrixRepresentation,
    coords: Coordinates,
}

impl NumericGroup {
    /// The group of `rep` in the coordinates `coords`.
    pub fn new(rep: MatrixRepresentation, coords: Coordinates) -> NumericGroup {
        NumericGroup { rep, coords }
    }

    /// The representation.
    pub fn representation(&self) -> &MatrixRepresentation {
        &self.rep
    }

    /// The coordinates.
    pub fn coordinates(&self) -> &Coordinates {
        &self.coords
    }

    /// The dimension.
    pub fn dim(&self) -> usize {
        self.rep.algebra().dim()
    }

    fn check(&self, what: &'static str, x: &[f64]) -> Result<(), GroupError> {
        if let Coordinates::Second { order } = &self.coords {
            Coordinates::second_with_order(self.rep.algebra(), order)?;
        }
        check_dim(what, self.dim(), x.len())?;
        if x.iter().any(|v| !v.is_finite()) {
            return Err(GroupError::NotFinite { what });
        }
        Ok(())
    }

    /// The matrix of the element with coordinates `x`.
    ///
    /// # Errors
    ///
    /// [`GroupError::Dimension`], [`GroupError::NotFinite`].
    pub fn matrix(&self, x: &[f64]) -> Result<DMatrix<f64>, GroupError> {
        self.check("x", x)?;
        Ok(match &self.coords {
            Coordinates::First => self.rep.element(x).exp(),
            Coordinates::Second { order } => {
                let m = self.rep.size();
                let mut out = DMatrix::identity(m, m);
                for &p in order {
                    if x[p] != 0.0 {
                        out *= (&self.rep.generators()[p] * x[p]).exp();
                    }
                }
                out
            }
        })
    }

    /// The coordinates of a group matrix (near the identity for the first
    /// kind; found by Newton's method for the second).
    ///
    /// # Errors
    ///
    /// [`GroupError::LogDomain`] outside the domain of the logarithm or when
    /// the matrix is not in the group, [`GroupError::SecondKindNotFound`]
    /// when Newton's method fails.
    pub fn coordinates_of(&self, m: &DMatrix<f64>) -> Result<Vec<f64>, GroupError> {
        let first = self.first_kind_of(m)?;
        match &self.coords {
            Coordinates::First => Ok(first),
            Coordinates::Second { order } => self.second_kind_of(m, order, first),
        }
    }

    fn first_kind_of(&self, m: &DMatrix<f64>) -> Result<Vec<f64>, GroupError> {
        let l = log_matrix(m)?;
        let (x, residual) = self.rep.coordinates(&l);
        if residual > 1e-8 * l.amax().max(1.0) {
            return Err(GroupError::LogDomain {
                reason: LogFailure::NotInAlgebra { residual },
            });
        }
        Ok(x)
    }

    fn second_kind_of(
        &self,
        m: &DMatrix<f64>,
        order: &[usize],
        start: Vec<f64>,
    ) -> Result<Vec<f64>, GroupError> {
        let n = self.dim();
        let mut x = start;
        let minv = m.clone().try_inverse().ok_or(GroupError::LogDomain {
            reason: LogFailure::Singular,
        })?;
        let mut last = f64::INFINITY;
        let not_found = |reason: NewtonFailure| GroupError::SecondKindNotFound {
            order: order_names(self.rep.algebra(), order),
            reason,
        };
        for _ in 0..60 {
            let gx = self.matrix(&x)?;
            // Once Newton has moved, a residual outside the logarithm's
            // domain means the iteration left the chart.
            let err = self.first_kind_of(&(&minv * &gx)).map_err(|e| match e {
                GroupError::LogDomain { reason } => not_found(NewtonFailure::LeftChart(reason)),
                other => other,
            })?;
            let size = err.iter().fold(0.0f64, |a, b| a.max(b.abs()));
            last = size;
            if size < 1e-14 {
                return Ok(x);
            }
            let l = self.trivialized(&x, false)?;
            let rhs = nalgebra::DVector::from_vec(err);
            let dx = l
                .lu()
                .solve(&rhs)
                .ok_or_else(|| not_found(NewtonFailure::SingularChart))?;
            for i in 0..n {
                x[i] -= dx[i];
            }
        }
        if last < 1e-11 {
            return Ok(x);
        }
        Err(not_found(NewtonFailure::Stalled { residual: last }))
    }

    fn conjugation_matrix(&self, g: &DMatrix<f64>, gi: &DMatrix<f64>) -> DMatrix<f64> {
        let n = self.dim();
        let mut out = DMatrix::zeros(n, n);
        for j in 0..n {
            let (c, _) = self.rep.coordinates(&(g * &self.rep.generators()[j] * gi));
            for i in 0..n {
                out[(i, j)] = c[i];
            }
        }
        out
    }

    fn trivialized(&self, x: &[f64], right: bool) -> Result<DMatrix<f64>, GroupError> {
        self.check("x", x)?;
        let n = self.dim();
        let m = self.rep.size();
        match &self.coords {
            Coordinates::First => {
                // R = sum_k ad^k/(k+1)!, L = sum_k (-ad)^k/(k+1)! through the
                // numeric ad matrix; converge the series to rounding.
                let ad = nalgebra::DMatrix::from_fn(n, n, |i, j| {
                    let mut s = 0.0;
                    for (k, xk) in x.iter().enumerate() {
                        s += xk * self.rep.algebra().structure_constant(k, j, i).to_f64();
                    }
                    s
                });
                let ad = if right { ad } else { -ad };
                let mut term = DMatrix::<f64>::identity(n, n);
                let mut sum = term.clone();
                for k in 1..200 {
                    term = &term * &ad / (k + 1) as f64;
                    sum += &term;
                    if term.amax() < 1e-17 * sum.amax() {
                        break;
                    }
                }
                Ok(sum)
            }
            Coordinates::Second { order } => {
                let mut out = DMatrix::zeros(n, n);
                for (k, &p) in order.iter().enumerate() {
                    let mut h = DMatrix::<f64>::identity(m, m);
                    let range: Vec<usize> = if right {
                        order[..k].to_vec()
                    } else {
                        order[k + 1..].iter().rev().copied().collect()
                    };
                    for &q in &range {
                        let t = if right { x[q] } else { -x[q] };
                        h *= (&self.rep.generators()[q] * t).exp();
                    }
                    let hi = h
                        .clone()
                        .try_inverse()
                        .expect("exponentials are invertible");
                    let (c, _) = self.rep.coordinates(&(&h * &self.rep.generators()[p] * hi));
                    for i in 0..n {
                        out[(i, p)] = c[i];
                    }
                }
                Ok(out)
            }
        }
    }
}

/// The numeric law: matrix products, the matrix exponential and
/// logarithm, Newton's method for the second kind.
impl GroupLaw<f64> for NumericGroup {
    fn algebra(&self) -> &LieAlgebra {
        self.rep.algebra()
    }
    fn compose(&self, x: &[f64], y: &[f64]) -> Result<Vec<f64>, GroupError> {
        let m = self.matrix(x)? * self.matrix(y)?;
        self.coordinates_of(&m)
    }
    fn inverse(&self, x: &[f64]) -> Result<Vec<f64>, GroupError> {
        match &self.coords {
            Coordinates::First => {
                self.check("x", x)?;
                Ok(x.iter().map(|v| -v).collect())
            }
            Coordinates::Second { .. } => {
                let m = self.matrix(x)?.try_inverse().ok_or(GroupError::LogDomain {
                    reason: LogFailure::Singular,
                })?;
                self.coordinates_of(&m)
            }
        }
    }
    fn exp(&self, v: &[f64]) -> Result<Vec<f64>, GroupError> {
        self.check("v", v)?;
        self.coordinates_of(&self.rep.element(v).exp())
    }
    fn log(&self, x: &[f64]) -> Result<Vec<f64>, GroupError> {
        self.first_kind_of(&self.matrix(x)?)
    }
    fn adjoint(&self, x: &[f64]) -> Result<DMatrix<f64>, GroupError> {
        let g = self.matrix(x)?;
        let gi = g.clone().try_inverse().ok_or(GroupError::LogDomain {
            reason: LogFailure::Singular,
        })?;
        Ok(self.conjugation_matrix(&g, &gi))
    }
    fn right_trivialized(&self, x: &[f64]) -> Result<DMatrix<f64>, GroupError> {
        self.trivialized(x, true)
    }
    fn left_trivialized(&self, x: &[f64]) -> Result<DMatrix<f64>, GroupError> {
        self.trivialized(x, false)
    }
}
