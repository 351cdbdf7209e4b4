//! Typed groups on `SVector<f64, N>`: the [`TypedLieGroup`] trait.

use std::marker::PhantomData;
use std::sync::Arc;

use nalgebra::{DMatrix, SMatrix, SVector};

use lie_core::NamedAlgebra;

use crate::coordinates::Coordinates;
use crate::error::GroupError;
use crate::exact::ExactGroup;
use crate::law::GroupLaw;
use crate::numeric::NumericGroup;
use crate::representation::MatrixRepresentation;

fn to_svector<const N: usize>(v: Vec<f64>) -> SVector<f64, N> {
    SVector::<f64, N>::from_iterator(v)
}

fn to_smatrix<const N: usize>(m: DMatrix<f64>) -> SMatrix<f64, N, N> {
    SMatrix::<f64, N, N>::from_fn(|i, j| m[(i, j)])
}

/// A Lie group in coordinates, on `SVector<f64, N>`: an adapter over the
/// dynamic law [`TypedLieGroup::dynamic`].
///
/// [`TypedExactGroup<A, K>`](TypedExactGroup) is the group of the named
/// algebra `A` (a zero-sized [`NamedAlgebra`] such as
/// [`RigidBodyAlgebra`]) in coordinates of kind `K` ([`FirstKind`] or
/// [`SecondKind`], the latter in basis order). For nilpotent `A` its laws
/// are the exact polynomials of [`ExactGroup`], compiled once by
/// [`lie_core::CompiledPolys`] and evaluated without allocation;
/// [`TypedNumericGroup<A, K>`](TypedNumericGroup) gives any algebra with a
/// built-in matrix representation the same trait, numerically, through
/// [`NumericGroup`].
///
/// The trait is an adapter over the dynamic [`GroupLaw<f64>`] of the group
/// it wraps ([`TypedLieGroup::dynamic`]): the same operations (identity,
/// compose, inverse, exp, log, `Ad`, the trivialised derivatives), on
/// fixed-size vectors and matrices, with the size checked at compile time.
/// Everything that can fail for a numeric group returns a `Result`; for
/// exact groups it never fails.
///
/// [`RigidBodyAlgebra`]: lie_core::RigidBodyAlgebra
///
/// # Examples
///
/// ```
/// use lie_groups::{SecondKind, TypedExactGroup, TypedLieGroup};
/// use lie_core::RigidBodyAlgebra;
/// use nalgebra::SVector;
///
/// let g = TypedExactGroup::<RigidBodyAlgebra, SecondKind>::new().unwrap();
/// let x = SVector::<f64, 4>::new(1.0, 2.0, 3.0, 4.0);
/// let y = SVector::<f64, 4>::new(-0.5, 0.25, 1.0, 2.0);
/// let xy = g.compose(&x, &y).unwrap();
/// // The paper's law: c + c' - b a'.
/// assert_eq!(xy[2], 3.0 + 1.0 - 2.0 * -0.5);
/// let e = g.compose(&xy, &g.inverse(&xy).unwrap()).unwrap();
/// assert!(e.norm() < 1e-12);
/// // exp and log convert between the kinds.
/// let v = g.log(&x).unwrap();
/// assert!((g.exp(&v).unwrap() - x).norm() < 1e-12);
/// ```
pub trait TypedLieGroup<const N: usize> {
    /// The dynamic group this typed group wraps.
    type Dynamic: GroupLaw<f64>;

    /// The dynamic group (checks at compile time that `N` is the dimension
    /// of the algebra).
    fn dynamic(&self) -> &Self::Dynamic;

    /// The neutral element.
    fn identity(&self) -> SVector<f64, N> {
        SVector::zeros()
    }

    /// The product `x y`.
    ///
    /// # Errors
    ///
    /// Numeric groups: when the product leaves the chart.
    fn compose(
        &self,
        x: &SVector<f64, N>,
        y: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>, GroupError> {
        self.dynamic()
            .compose(x.as_slice(), y.as_slice())
            .map(to_svector)
    }

    /// The inverse `x^-1`.
    ///
    /// # Errors
    ///
    /// Numeric groups: when the inverse leaves the chart.
    fn inverse(&self, x: &SVector<f64, N>) -> Result<SVector<f64, N>, GroupError> {
        self.dynamic().inverse(x.as_slice()).map(to_svector)
    }

    /// The coordinates of `exp(sum_i v_i a_i)`.
    ///
    /// # Errors
    ///
    /// Numeric groups: when the element is outside the chart.
    fn exp(&self, v: &SVector<f64, N>) -> Result<SVector<f64, N>, GroupError> {
        self.dynamic().exp(v.as_slice()).map(to_svector)
    }

    /// The algebra element `v` with `exp(v) = x` (near the identity for
    /// numeric groups).
    ///
    /// # Errors
    ///
    /// Outside the domain of the logarithm.
    fn log(&self, x: &SVector<f64, N>) -> Result<SVector<f64, N>, GroupError> {
        self.dynamic().log(x.as_slice()).map(to_svector)
    }

    /// `Ad(x)`: entry `(i, j)` is the coefficient of `a_i` in `Ad(x) a_j`.
    ///
    /// # Errors
    ///
    /// Numeric groups: for a singular matrix.
    fn adjoint(&self, x: &SVector<f64, N>) -> Result<SMatrix<f64, N, N>, GroupError> {
        self.dynamic().adjoint(x.as_slice()).map(to_smatrix)
    }

    /// The right-trivialised derivative `R(x)`, `g' g^-1 = R(x) x'`.
    ///
    /// # Errors
    ///
    /// As [`TypedLieGroup::adjoint`].
    fn right_trivialized(&self, x: &SVector<f64, N>) -> Result<SMatrix<f64, N, N>, GroupError> {
        self.dynamic()
            .right_trivialized(x.as_slice())
            .map(to_smatrix)
    }

    /// The left-trivialised derivative `L(x)`, `g^-1 g' = L(x) x'`.
    ///
    /// # Errors
    ///
    /// As [`TypedLieGroup::adjoint`].
    fn left_trivialized(&self, x: &SVector<f64, N>) -> Result<SMatrix<f64, N, N>, GroupError> {
        self.dynamic()
            .left_trivialized(x.as_slice())
            .map(to_smatrix)
    }
}

/// A kind of coordinates at the type level.
pub trait Kind: Copy + Default + Send + Sync + 'static {
    /// The coordinates for an algebra of dimension `n`.
    fn coordinates(n: usize) -> Coordinates;
}

/// Coordinates of the first kind, `exp(sum x_i a_i)`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct FirstKind;

/// Coordinates of the second kind in basis order,
/// `exp(x_1 a_1) ... exp(x_n a_n)`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct SecondKind;

impl Kind for FirstKind {
    fn coordinates(_n: usize) -> Coordinates {
        Coordinates::First
    }
}

impl Kind for SecondKind {
    fn coordinates(n: usize) -> Coordinates {
        Coordinates::second(n)
    }
}

/// The exact group of a nilpotent named algebra, typed (see the module
/// docs).
#[derive(Clone, Debug)]
pub struct TypedExactGroup<A, K> {
    exact: Arc<ExactGroup>,
    _marker: PhantomData<(A, K)>,
}

impl<A: NamedAlgebra, K: Kind> TypedExactGroup<A, K> {
    /// Derives and compiles the laws (do it once and keep the group).
    ///
    /// # Errors
    ///
    /// [`GroupError::NotNilpotent`] if `A` is not nilpotent (use
    /// [`TypedNumericGroup`]).
    pub fn new() -> Result<Self, GroupError> {
        let g = A::algebra();
        let exact = ExactGroup::new(g, K::coordinates(g.dim()))?;
        // Compile the laws the trait evaluates now rather than on first use.
        exact.compiled_compose();
        exact.compiled_inverse();
        exact.compiled_exp();
        exact.compiled_log();
        exact.compiled_adjoint();
        Ok(TypedExactGroup {
            exact: Arc::new(exact),
            _marker: PhantomData,
        })
    }

    /// The dynamic exact group this typed group wraps (also
    /// [`TypedLieGroup::dynamic`]).
    pub fn dynamic(&self) -> &ExactGroup {
        &self.exact
    }

    fn map<const N: usize>(
        &self,
        c: &lie_core::CompiledPolys,
        x: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        let mut out = SVector::<f64, N>::zeros();
        c.eval_to(x.as_slice(), out.as_mut_slice());
        out
    }
}

/// The compiled exact law, evaluated without allocation (the same
/// programs as [`ExactGroup`]'s [`GroupLaw<f64>`]).
impl<A: NamedAlgebra, K: Kind, const N: usize> TypedLieGroup<N> for TypedExactGroup<A, K> {
    type Dynamic = ExactGroup;

    fn dynamic(&self) -> &ExactGroup {
        const {
            assert!(
                N == A::DIM,
                "the vector size must be the dimension of the algebra"
            )
        };
        TypedExactGroup::dynamic(self)
    }
    #[inline]
    fn compose(
        &self,
        x: &SVector<f64, N>,
        y: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>, GroupError> {
        let mut out = SVector::<f64, N>::zeros();
        TypedLieGroup::<N>::dynamic(self)
            .compiled_compose()
            .eval_parts_to(&[x.as_slice(), y.as_slice()], out.as_mut_slice());
        Ok(out)
    }
    fn inverse(&self, x: &SVector<f64, N>) -> Result<SVector<f64, N>, GroupError> {
        Ok(self.map(TypedLieGroup::<N>::dynamic(self).compiled_inverse(), x))
    }
    fn exp(&self, v: &SVector<f64, N>) -> Result<SVector<f64, N>, GroupError> {
        Ok(self.map(TypedLieGroup::<N>::dynamic(self).compiled_exp(), v))
    }
    fn log(&self, x: &SVector<f64, N>) -> Result<SVector<f64, N>, GroupError> {
        Ok(self.map(TypedLieGroup::<N>::dynamic(self).compiled_log(), x))
    }
}

/// The numeric group of a named algebra through its built-in matrix
/// representation (any algebra that has one: `se2`, `so3`, `sl2`, `aff1`,
/// the nilpotent ones), typed.
#[derive(Clone, Debug)]
pub struct TypedNumericGroup<A, K> {
    group: NumericGroup,
    _marker: PhantomData<(A, K)>,
}

impl<A: NamedAlgebra, K: Kind> TypedNumericGroup<A, K> {
    /// The group of `A`'s built-in representation.
    ///
    /// # Errors
    ///
    /// [`GroupError::NoRepresentation`] when there is none.
    pub fn new() -> Result<Self, GroupError> {
        let g = A::algebra();
        let rep = MatrixRepresentation::builtin(g.name())?;
        Ok(TypedNumericGroup {
            group: NumericGroup::new(rep, K::coordinates(g.dim())),
            _marker: PhantomData,
        })
    }

    /// The dynamic numeric group this typed group wraps (also
    /// [`TypedLieGroup::dynamic`]).
    pub fn dynamic(&self) -> &NumericGroup {
        &self.group
    }
}

impl<A: NamedAlgebra, K: Kind, const N: usize> TypedLieGroup<N> for TypedNumericGroup<A, K> {
    type Dynamic = NumericGroup;

    fn dynamic(&self) -> &NumericGroup {
        const {
            assert!(
                N == A::DIM,
                "the vector size must be the dimension of the algebra"
            )
        };
        TypedNumericGroup::dynamic(self)
    }
}
