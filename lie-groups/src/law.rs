//! The group law in coordinates, on dynamic vectors: the [`GroupLaw`] trait.

use nalgebra::DMatrix;

use lie_core::{Coefficient, LieAlgebra};

#[cfg(doc)]
use crate::coordinates::Coordinates;
use crate::error::GroupError;

/// The group law of a Lie group in coordinates, on vectors of `S`.
///
/// A Lie group `G` with Lie algebra `g` (basis `a_1, ..., a_n`), written
/// in coordinates of the first or second kind ([`Coordinates`]), has a law
/// on coordinate vectors `x in R^n`:
///
/// - the product `x y` and the inverse `x^-1`, with identity `0`;
/// - the exponential `exp(sum_i v_i a_i)` of an algebra element `v`, and
///   the logarithm, its inverse near the identity (the first-kind
///   coordinates of an element: in the first kind `exp` and `log` are the
///   identity map);
/// - the adjoint representation `Ad(x)` (column `j` the coefficients of
///   `Ad(x) a_j`);
/// - the right- and left-trivialised derivatives, `g' g^-1 = R(x) x'` and
///   `g^-1 g' = L(x) x'`, related by `R(x) = Ad(x) L(x)`.
///
/// The trait is generic over the scalar: [`ExactGroup`](crate::ExactGroup)
/// (the polynomial law of a nilpotent group) implements it over exact
/// [`Rational`](lie_core::Rational)s and over `f64` (through its compiled
/// polynomials); [`NumericGroup`](crate::NumericGroup) (a matrix group)
/// implements it over `f64`. The typed groups on `SVector<f64, N>`
/// ([`TypedLieGroup`](crate::TypedLieGroup)) are adapters over it.
///
/// Every method checks the length of its arguments
/// ([`GroupError::Dimension`]); the exact laws never fail otherwise.
///
/// # Examples
///
/// ```
/// use lie_core::{Rational, catalogue};
/// use lie_groups::{Coordinates, ExactGroup, GroupLaw};
///
/// let h = ExactGroup::new(&catalogue::heisenberg(), Coordinates::First).unwrap();
/// let q = |n: i64| Rational::from(n);
/// // The same law, exactly and in f64.
/// let xy = h.compose(&[q(1), q(0), q(0)], &[q(0), q(1), q(0)]).unwrap();
/// assert_eq!(xy, vec![q(1), q(1), Rational::new(1, 2)]);
/// let xy = h.compose(&[1.0, 0.0, 0.0], &[0.0, 1.0, 0.0]).unwrap();
/// assert_eq!(xy, vec![1.0, 1.0, 0.5]);
/// ```
pub trait GroupLaw<S> {
    /// The Lie algebra of the group.
    fn algebra(&self) -> &LieAlgebra;

    /// The dimension `n` of the group.
    fn dim(&self) -> usize {
        self.algebra().dim()
    }

    /// The identity, `0` in both kinds.
    fn identity(&self) -> Vec<S>
    where
        S: Coefficient,
    {
        vec![S::zero(); self.dim()]
    }

    /// The product `x y`.
    ///
    /// # Errors
    ///
    /// [`GroupError::Dimension`]; numeric groups also when the product
    /// leaves the chart.
    fn compose(&self, x: &[S], y: &[S]) -> Result<Vec<S>, GroupError>;

    /// The inverse `x^-1`.
    ///
    /// # Errors
    ///
    /// As [`GroupLaw::compose`].
    fn inverse(&self, x: &[S]) -> Result<Vec<S>, GroupError>;

    /// The coordinates of `exp(sum_i v_i a_i)`.
    ///
    /// # Errors
    ///
    /// As [`GroupLaw::compose`].
    fn exp(&self, v: &[S]) -> Result<Vec<S>, GroupError>;

    /// The algebra element `v` with `exp(v) = x` (its first-kind
    /// coordinates; near the identity for numeric groups).
    ///
    /// # Errors
    ///
    /// [`GroupError::Dimension`]; numeric groups also outside the domain of
    /// the logarithm.
    fn log(&self, x: &[S]) -> Result<Vec<S>, GroupError>;

    /// `Ad(x)`: entry `(i, j)` is the coefficient of `a_i` in `Ad(x) a_j`.
    ///
    /// # Errors
    ///
    /// As [`GroupLaw::compose`].
    fn adjoint(&self, x: &[S]) -> Result<DMatrix<S>, GroupError>;

    /// The right-trivialised derivative `R(x)`: `g' g^-1 = sum_i (R(x) x')_i
    /// a_i`.
    ///
    /// # Errors
    ///
    /// As [`GroupLaw::compose`].
    fn right_trivialized(&self, x: &[S]) -> Result<DMatrix<S>, GroupError>;

    /// The left-trivialised derivative `L(x)`: `g^-1 g' = sum_i (L(x) x')_i
    /// a_i`.
    ///
    /// # Errors
    ///
    /// As [`GroupLaw::compose`].
    fn left_trivialized(&self, x: &[S]) -> Result<DMatrix<S>, GroupError>;
}

/// Checks that `found` is the dimension `expected` of the group.
pub(crate) fn check_dim(
    what: &'static str,
    expected: usize,
    found: usize,
) -> Result<(), GroupError> {
    if found == expected {
        Ok(())
    } else {
        Err(GroupError::Dimension {
            what,
            expected,
            found,
        })
    }
}
