//! # lie-groups: Lie groups in coordinates of the first and second kind
//!
//! Section 2 of the paper works on a Lie group `G` with Lie algebra `g`;
//! Section 4 writes the groups `G_4` and `\bar G_4` of its examples in
//! canonical coordinates of the first kind,
//! `g = exp(a a_1 + b a_2 + c a_3 + d a_4)`, and of the second kind,
//! `g = exp(a a_1) exp(b a_2) exp(c a_3) exp(d a_4)`. This crate derives
//! those coordinates for any algebra:
//!
//! - [`ExactGroup`]: for every nilpotent algebra, the exact polynomial
//!   composition law, inverse, `Ad(g)`, the right- and left-trivialised
//!   derivatives `g' g^-1` and `g^-1 g'`, and the conversions between the
//!   kinds, in any order of the second kind that admits a polynomial chart
//!   (with a clear error naming an adapted order otherwise);
//! - [`bch`]: the Baker–Campbell–Hausdorff series, computed in the free Lie
//!   algebra, never typed in;
//! - [`MatrixRepresentation`] and [`NumericGroup`]: numeric laws for any
//!   algebra through a faithful matrix representation (built in for `se2`,
//!   `so3`, `sl2`, `aff1`, `heisenberg`, the chained forms and the paper's
//!   algebras, checked against the brackets), with the matrix exponential of
//!   nalgebra and a logarithm near the identity;
//! - [`LieGroup`]: a small trait on `SVector<f64, N>`, implemented by the
//!   compiled exact groups [`Group<A, K>`](Group) (e.g.
//!   `Group<RigidBodyAlgebra, SecondKind>`) and the numeric
//!   [`MatrixGroup<A, K>`](MatrixGroup).
//!
//! # Examples
//!
//! The adjoint representation of `G_4` in coordinates of the first kind,
//! (Adjoint_G_rb_two_oscil), with `(a, b, c, d) = (x1, x2, x3, x4)`:
//!
//! ```
//! use lie_groups::{Coordinates, ExactGroup};
//! use lie_core::{catalogue, Poly};
//!
//! let group = ExactGroup::new(&catalogue::rigid_body(), Coordinates::First).unwrap();
//! let ad = group.adjoint();
//! let p = |s: &str| Poly::parse(s).unwrap();
//! assert_eq!(ad[2][0], p("-x2"));
//! assert_eq!(ad[3][0], p("-x2*(x1 + x2)/2 - x3"));
//! assert_eq!(ad[3][1], p("x1*(x1 + x2)/2 - x3"));
//! assert_eq!(ad[3][2], p("x1 + x2"));
//! ```

pub mod bch;
pub mod coordinates;
pub mod error;
pub mod exact;
pub mod matrix;
pub mod typed;

pub use coordinates::Coordinates;
pub use error::GroupError;
pub use exact::ExactGroup;
pub use matrix::{MatrixRepresentation, NumericGroup, log_matrix};
pub use typed::{FirstKind, Group, Kind, LieGroup, MatrixGroup, SecondKind};
