//! # lie-core: exact Lie algebras from structure constants
//!
//! The foundation of the lie-systems workspace, which implements the theory
//! of *Motion on Lie groups and its applications in Control Theory*
//! (Cariñena, Clemente-Gallardo, Ramos): Lie systems `x' = sum_a b_a(t)
//! X_a(x)` whose vector fields close on a finite-dimensional Lie algebra.
//! Everything the later crates derive — group laws, fundamental fields,
//! Wei–Norman systems (eq. `eq_met_WN`), reductions (Theorem 1,
//! `teor_reduccion`) — comes out of the structure constants by the exact
//! computations of this crate.
//!
//! ## What is here
//!
//! - [`Rational`]: exact rationals that never overflow (inline `i64` pairs,
//!   promoted to big integers when needed);
//! - [`Poly`]: sparse multivariate polynomials over Q in named [`Var`]s,
//!   with derivative, integration, substitution, evaluation, and the
//!   expression syntax (module [`parse`]); [`CompiledPolys`] evaluates
//!   polynomial maps in `f64` without allocation;
//! - [`Subspace`] and exact linear algebra over Q (module [`linalg`]);
//! - [`LieAlgebra`]: validated structure constants (antisymmetry and Jacobi
//!   on every triple), brackets over [`Rational`], `f64` and [`Poly`]
//!   coefficients, `ad`, the Killing form, the derived / lower / upper
//!   central series, centre, nilpotency, solvability, step (module
//!   [`series`]), subalgebras, ideals and quotients (module [`quotient`]);
//! - the [`catalogue`] of named algebras (`heisenberg`, `rigid-body`,
//!   `kinematic-car`, `chained:N`, `free-nilpotent:G,S` on a Lyndon basis,
//!   `se2`, `so3`, `sl2`, `aff1`) and zero-sized [`NamedAlgebra`] types for
//!   them;
//! - [`Spec`] files in TOML with located errors, and the [`Analysis`]
//!   report that `lie algebra` prints.
//!
//! ## The paper's two examples
//!
//! ```
//! use lie_core::catalogue;
//!
//! // Planar rigid body with two oscillators, (comm_lie_alg_rb_two_osc):
//! let g4 = catalogue::rigid_body();
//! let z = g4.center();
//! assert_eq!(z.dim(), 1);
//! assert_eq!(g4.format_element(&z.basis()[0]), "a4");
//! // g4 / z is the Heisenberg algebra h(3):
//! assert_eq!(g4.quotient(&z).unwrap(), catalogue::heisenberg());
//!
//! // Kinematic car in chained form, (comm_lie_alg_kin_car_feed):
//! let car = catalogue::kinematic_car();
//! assert_eq!(car.quotient(&car.center()).unwrap(), catalogue::heisenberg());
//! ```

pub mod algebra;
pub mod analysis;
pub mod catalogue;
pub mod compiled;
pub mod error;
pub mod free_nilpotent;
pub mod linalg;
pub mod malcev;
pub mod named;
pub mod ode;
pub mod paper;
pub mod parse;
pub mod poly;
pub mod poly_map;
pub mod quotient;
pub mod rational;
pub mod series;
pub mod spec;
pub mod transcendental;
pub mod var;

pub use algebra::{Builder, Coefficient, LieAlgebra};
pub use analysis::{Analysis, BracketEntry};
pub use compiled::CompiledPolys;
pub use error::Error;
pub use linalg::Subspace;
pub use named::{
    Aff1Algebra, ChainedAlgebra, HeisenbergAlgebra, KinematicCarAlgebra, NamedAlgebra,
    RigidBodyAlgebra, Se2Algebra, Sl2Algebra, So3Algebra,
};
pub use parse::ParseError;
pub use poly::{Monomial, Poly};
pub use rational::Rational;
pub use spec::{Spec, SystemSpec};
pub use var::Var;
