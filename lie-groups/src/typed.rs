//! Typed groups on `SVector<f64, N>`: the [`LieGroup`] trait.
//!
//! [`Group<A, K>`](Group) is the group of the named algebra `A` (a
//! zero-sized [`NamedAlgebra`] such as [`RigidBodyAlgebra`]) in coordinates
//! of kind `K` ([`FirstKind`] or [`SecondKind`], the latter in basis
//! order). For nilpotent `A` its laws are the exact polynomials of
//! [`ExactGroup`], compiled once by [`lie_core::CompiledPolys`] and
//! evaluated without allocation; [`MatrixGroup<A, K>`](MatrixGroup) gives
//! any algebra with a built-in matrix representation the same trait,
//! numerically.
//!
//! The trait follows the small method set of sophus: identity, compose,
//! inverse, exp (algebra coordinates to group coordinates), log and the
//! adjoint matrix. Everything that can fail for a numeric group returns a
//! `Result`; for exact groups it never fails.
//!
//! [`RigidBodyAlgebra`]: lie_core::RigidBodyAlgebra
//!
//! # Examples
//!
//! ```
//! use lie_groups::{FirstKind, Group, LieGroup, SecondKind};
//! use lie_core::RigidBodyAlgebra;
//! use nalgebra::SVector;
//!
//! let g = Group::<RigidBodyAlgebra, SecondKind>::new().unwrap();
//! let x = SVector::<f64, 4>::new(1.0, 2.0, 3.0, 4.0);
//! let y = SVector::<f64, 4>::new(-0.5, 0.25, 1.0, 2.0);
//! let xy = g.product(&x, &y);
//! // The paper's law: c + c' - b a'.
//! assert_eq!(xy[2], 3.0 + 1.0 - 2.0 * -0.5);
//! let e = g.compose(&xy, &g.inverse(&xy).unwrap()).unwrap();
//! assert!(e.norm() < 1e-12);
//! // exp and log convert between the kinds.
//! let v = g.log(&x).unwrap();
//! assert!((g.exp(&v).unwrap() - x).norm() < 1e-12);
//! ```

use std::marker::PhantomData;
use std::sync::Arc;

use nalgebra::{SMatrix, SVector};

use lie_core::{CompiledPolys, NamedAlgebra};

use crate::coordinates::Coordinates;
use crate::error::GroupError;
use crate::exact::ExactGroup;
use crate::matrix::{MatrixRepresentation, NumericGroup};

/// A Lie group in coordinates, on `SVector<f64, N>`.
pub trait LieGroup<const N: usize> {
    /// The neutral element.
    fn identity(&self) -> SVector<f64, N>;
    /// The product `x y`.
    ///
    /// # Errors
    ///
    /// Numeric groups: when the product leaves the chart.
    fn compose(
        &self,
        x: &SVector<f64, N>,
        y: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>, GroupError>;
    /// The inverse `x^-1`.
    ///
    /// # Errors
    ///
    /// Numeric groups: when the inverse leaves the chart.
    fn inverse(&self, x: &SVector<f64, N>) -> Result<SVector<f64, N>, GroupError>;
    /// The coordinates of `exp(sum_i v_i a_i)`.
    ///
    /// # Errors
    ///
    /// Numeric groups: when the element is outside the chart.
    fn exp(&self, v: &SVector<f64, N>) -> Result<SVector<f64, N>, GroupError>;
    /// The algebra element `v` with `exp(v) = x` (near the identity for
    /// numeric groups).
    ///
    /// # Errors
    ///
    /// Outside the domain of the logarithm.
    fn log(&self, x: &SVector<f64, N>) -> Result<SVector<f64, N>, GroupError>;
    /// `Ad(x)`: entry `(i, j)` is the coefficient of `a_i` in `Ad(x) a_j`.
    ///
    /// # Errors
    ///
    /// Numeric groups: for a singular matrix.
    fn adjoint(&self, x: &SVector<f64, N>) -> Result<SMatrix<f64, N, N>, GroupError>;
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

/// The exact group of a nilpotent named algebra (see the module docs).
#[derive(Clone, Debug)]
pub struct Group<A, K> {
    exact: Arc<ExactGroup>,
    product: CompiledPolys,
    inverse: CompiledPolys,
    exp: CompiledPolys,
    log: CompiledPolys,
    adjoint: CompiledPolys,
    _marker: PhantomData<(A, K)>,
}

impl<A: NamedAlgebra, K: Kind> Group<A, K> {
    /// Derives and compiles the laws (do it once and keep the group).
    ///
    /// # Errors
    ///
    /// [`GroupError::NotNilpotent`] if `A` is not nilpotent (use
    /// [`MatrixGroup`]).
    pub fn new() -> Result<Self, GroupError> {
        let g = A::algebra();
        let exact = ExactGroup::new(g, K::coordinates(g.dim()))?;
        let flat: Vec<_> = exact.adjoint().into_iter().flatten().collect();
        Ok(Group {
            product: exact.compiled_product(),
            inverse: exact.compile_in_x(exact.inverse()),
            exp: exact.compile_in_x(exact.from_first_kind()),
            log: exact.compile_in_x(exact.to_first_kind()),
            adjoint: exact.compile_in_x(&flat),
            exact: Arc::new(exact),
            _marker: PhantomData,
        })
    }

    /// The symbolic laws.
    pub fn exact(&self) -> &ExactGroup {
        &self.exact
    }

    /// The compiled product (inputs `x1..xn, y1..yn`), e.g. to report its
    /// operation count.
    pub fn compiled_product(&self) -> &CompiledPolys {
        &self.product
    }

    /// `x y`, infallibly (the exact law).
    #[inline]
    pub fn product<const N: usize>(
        &self,
        x: &SVector<f64, N>,
        y: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        const {
            assert!(
                N == A::DIM,
                "the vector size must be the dimension of the algebra"
            )
        };
        let mut out = SVector::<f64, N>::zeros();
        self.product
            .eval_parts_to(&[x.as_slice(), y.as_slice()], out.as_mut_slice());
        out
    }

    fn map<const N: usize>(&self, c: &CompiledPolys, x: &SVector<f64, N>) -> SVector<f64, N> {
        const {
            assert!(
                N == A::DIM,
                "the vector size must be the dimension of the algebra"
            )
        };
        let mut out = SVector::<f64, N>::zeros();
        c.eval_to(x.as_slice(), out.as_mut_slice());
        out
    }
}

impl<A: NamedAlgebra, K: Kind, const N: usize> LieGroup<N> for Group<A, K> {
    fn identity(&self) -> SVector<f64, N> {
        SVector::zeros()
    }
    fn compose(
        &self,
        x: &SVector<f64, N>,
        y: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>, GroupError> {
        Ok(self.product(x, y))
    }
    fn inverse(&self, x: &SVector<f64, N>) -> Result<SVector<f64, N>, GroupError> {
        Ok(self.map(&self.inverse, x))
    }
    fn exp(&self, v: &SVector<f64, N>) -> Result<SVector<f64, N>, GroupError> {
        Ok(self.map(&self.exp, v))
    }
    fn log(&self, x: &SVector<f64, N>) -> Result<SVector<f64, N>, GroupError> {
        Ok(self.map(&self.log, x))
    }
    fn adjoint(&self, x: &SVector<f64, N>) -> Result<SMatrix<f64, N, N>, GroupError> {
        const {
            assert!(
                N == A::DIM,
                "the vector size must be the dimension of the algebra"
            )
        };
        let flat = self.adjoint.eval(x.as_slice());
        // Row-major flattening of entries [i][j].
        Ok(SMatrix::<f64, N, N>::from_fn(|i, j| flat[i * N + j]))
    }
}

/// The numeric group of a named algebra through its built-in matrix
/// representation (any algebra that has one: `se2`, `so3`, `sl2`, `aff1`,
/// the nilpotent ones).
#[derive(Clone, Debug)]
pub struct MatrixGroup<A, K> {
    group: NumericGroup,
    _marker: PhantomData<(A, K)>,
}

impl<A: NamedAlgebra, K: Kind> MatrixGroup<A, K> {
    /// The group of `A`'s built-in representation.
    ///
    /// # Errors
    ///
    /// [`GroupError::NoRepresentation`] when there is none.
    pub fn new() -> Result<Self, GroupError> {
        let g = A::algebra();
        let rep = MatrixRepresentation::builtin(g.name())?;
        Ok(MatrixGroup {
            group: NumericGroup::new(rep, K::coordinates(g.dim())),
            _marker: PhantomData,
        })
    }

    /// The dynamic numeric group.
    pub fn numeric(&self) -> &NumericGroup {
        &self.group
    }
}

fn to_svector<const N: usize>(v: Vec<f64>) -> SVector<f64, N> {
    SVector::<f64, N>::from_iterator(v)
}

impl<A: NamedAlgebra, K: Kind, const N: usize> LieGroup<N> for MatrixGroup<A, K> {
    fn identity(&self) -> SVector<f64, N> {
        SVector::zeros()
    }
    fn compose(
        &self,
        x: &SVector<f64, N>,
        y: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>, GroupError> {
        const {
            assert!(
                N == A::DIM,
                "the vector size must be the dimension of the algebra"
            )
        };
        self.group
            .compose(x.as_slice(), y.as_slice())
            .map(to_svector)
    }
    fn inverse(&self, x: &SVector<f64, N>) -> Result<SVector<f64, N>, GroupError> {
        const {
            assert!(
                N == A::DIM,
                "the vector size must be the dimension of the algebra"
            )
        };
        self.group.inverse(x.as_slice()).map(to_svector)
    }
    fn exp(&self, v: &SVector<f64, N>) -> Result<SVector<f64, N>, GroupError> {
        const {
            assert!(
                N == A::DIM,
                "the vector size must be the dimension of the algebra"
            )
        };
        let m = self.group.representation().element(v.as_slice()).exp();
        self.group.coordinates_of(&m).map(to_svector)
    }
    fn log(&self, x: &SVector<f64, N>) -> Result<SVector<f64, N>, GroupError> {
        const {
            assert!(
                N == A::DIM,
                "the vector size must be the dimension of the algebra"
            )
        };
        let m = self.group.matrix(x.as_slice())?;
        let l = crate::matrix::log_matrix(&m)?;
        let (v, _) = self.group.representation().coordinates(&l);
        Ok(to_svector(v))
    }
    fn adjoint(&self, x: &SVector<f64, N>) -> Result<SMatrix<f64, N, N>, GroupError> {
        const {
            assert!(
                N == A::DIM,
                "the vector size must be the dimension of the algebra"
            )
        };
        let a = self.group.adjoint(x.as_slice())?;
        Ok(SMatrix::<f64, N, N>::from_fn(|i, j| a[(i, j)]))
    }
}
