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
//! ## Start here
//!
//! | I want to … | start at … |
//! |---|---|
//! | compute exactly in Q, without overflow | [`Rational`] ([`ParseRationalError`] when parsing) |
//! | row-reduce, take kernels, ranks, inverses over Q | [`linalg`] |
//! | work with a subspace of `Q^n` (span, sum, intersection, annihilator; sparse vectors) | [`Subspace`] ([`Subspace::span_sparse`], [`Subspace::reduce_sparse`], [`Subspace::annihilator`]), [`SparseVector`] |
//! | name a polynomial variable | [`Var`] |
//! | build, differentiate, integrate, substitute polynomials over Q | [`Poly`], [`Monomial`] |
//! | multiply or raise polynomials from input without overflow | [`Poly::checked_mul`], [`Poly::checked_pow`], [`Monomial::checked_mul`], [`Poly::MAX_TERMS`] ([`Error::PolynomialSize`]) |
//! | parse the expression syntax | [`parse_poly`], [`Poly::parse`], [`ParseError`] |
//! | compose or invert polynomial maps `Q^n -> Q^m` | [`poly_map`] |
//! | use `exp`, `sin`, `cos` of variables in polynomials | [`transcendental`] |
//! | rational functions of variables and `sin`, `cos`, `tan`, `sec`, `exp`, with an exact zero test | [`Expr`], [`parse_expr`] |
//! | evaluate `atan`, `sqrt`, fractional powers numerically (a `lie_form` inverse) | [`NumericExpr`], [`parse_numeric`] |
//! | evaluate a spec's expressions as written, or an [`Expr`] without cancellation | [`CompiledNumeric`], [`NumericExpr::from_expr`] |
//! | evaluate polynomial maps in `f64` in hot loops | [`CompiledPolys`] |
//! | evaluate elementary-function expressions in `f64` in hot loops | [`CompiledExprs`] |
//! | define a Lie algebra by brackets or structure constants | [`LieAlgebra::builder`] ([`Builder`]), [`LieAlgebra::from_brackets`], [`LieAlgebra::from_structure_constants`] |
//! | bracket elements over Q, `f64` or polynomials | [`LieAlgebra::bracket`], [`Coefficient`]; sparse vectors, at the cost of their non-zero entries: [`LieAlgebra::bracket_sparse`] (checked by [`LieAlgebra::check_sparse`]); the sparse table of structure constants: [`LieAlgebra::bracket_table`] |
//! | find a basis element or several by name | [`LieAlgebra::index_of`], [`LieAlgebra::indices_of`] |
//! | `ad`, the Killing form, a change of basis | [`LieAlgebra::ad`], [`LieAlgebra::killing_form`] ([`LieAlgebra::killing_form_entries`] sparse), [`LieAlgebra::change_basis`] |
//! | the series, centre, nilpotent / solvable, step | [`LieAlgebra::lower_central_series`], [`LieAlgebra::center`], [`LieAlgebra::is_nilpotent`], [`LieAlgebra::is_solvable`], [`LieAlgebra::step`] |
//! | subalgebras, ideals, quotients | [`LieAlgebra::subspace`], [`LieAlgebra::is_ideal`], [`LieAlgebra::quotient`] |
//! | an adapted (Malcev-type) ordering of the basis | [`LieAlgebra::malcev_order`], [`LieAlgebra::is_adapted_order`] |
//! | the 2-cocycle of a central extension, coboundaries | [`LieAlgebra::central_extension_cocycle`] ([`CentralExtension`]), [`LieAlgebra::is_cocycle`], [`LieAlgebra::is_coboundary`], [`LieAlgebra::cohomologous`] |
//! | a free nilpotent algebra on a Lyndon basis | [`free_nilpotent`] |
//! | a named algebra (`heisenberg`, `rigid-body`, `se2`, ...) | [`catalogue`] |
//! | a named algebra as a zero-sized type | [`NamedAlgebra`], [`named_algebra!`], [`HeisenbergAlgebra`], [`RigidBodyAlgebra`], [`KinematicCarAlgebra`], [`ChainedAlgebra`], [`Se2Algebra`], [`So3Algebra`], [`Sl2Algebra`], [`Aff1Algebra`] |
//! | read an algebra (and a Lie system) from a TOML file | [`Spec`], [`SystemSpec`], [`SpecParameter`], [`SystemSpec::fields_with`] |
//! | a control system's domain, inputs and `lie_form` in a spec | [`SpecInterval`], [`LieFormSpec`], [`SystemSpec::parameter_values`], [`SpecParameter::parse_assignment`] |
//! | resolve a built-in name or a spec-file path | [`resolve_algebra`] |
//! | compare a derivation with the formula the paper prints | [`paper`] ([`paper::Printed`], [`paper::find`]) |
//! | match on what went wrong | [`Error`] (inputs echoed as a [`snippet`] of at most [`MAX_SNIPPET`] characters; [`capped_message`] for other libraries' messages) |
//! | show progress of long work, stop it (Ctrl-C) | [`Progress`] ([`Interrupted`]) |
//! | fuzz an input format (feature `testing`; `LIE_FUZZ_CASES` cases) | `testing::fuzz`, `testing::fuzz_cases_from` |
//!
//! ## The mathematics
//!
//! A Lie algebra `g` with basis `a_1..a_n` is given by structure constants
//! `[a_i, a_j] = sum_k c_ij^k a_k` over Q, antisymmetric and satisfying the
//! Jacobi identity; both are checked on construction. Its structure theory
//! is exact linear algebra over Q: the derived series `g^(k+1) =
//! [g^(k), g^(k)]` and lower central series `g_(k+1) = [g, g_k]` decide
//! solvability and nilpotency (the step is the last `s` with `g_s != 0`),
//! the centre is the kernel of `ad`, and ideals give quotients with
//! `[x + i, y + i] = [x, y] + i`. A central element `z` makes `g` a central
//! extension of `g / <z>` by its 2-cocycle `ω(x, y)` = the `z`-coefficient of
//! `[x, y]`; two extensions are equivalent when their cocycles differ by a
//! coboundary `f([x, y])`.
//!
//! The crate is organised in three areas: exact arithmetic (rationals,
//! linear algebra over Q), polynomials over Q (with the expression syntax,
//! polynomial maps and the compiled evaluator), and Lie algebras (structure
//! constants, series, quotients, adapted orderings, cocycles, free
//! nilpotent algebras, the catalogue), plus spec files.
//!
//! # Examples
//!
//! The paper's two examples:
//!
//! ```
//! use lie_core::{Rational, catalogue, linalg};
//!
//! // Planar rigid body with two oscillators, (comm_lie_alg_rb_two_osc):
//! let g4 = catalogue::rigid_body();
//! let z = g4.center();
//! assert_eq!(z.dim(), 1);
//! assert_eq!(g4.format_element(&z.basis()[0]), "a4");
//! assert_eq!(g4.step(), Some(3));
//! // g4 / z is the Heisenberg algebra h(3):
//! assert_eq!(g4.quotient(&z).unwrap(), catalogue::heisenberg());
//!
//! // Kinematic car in chained form, (comm_lie_alg_kin_car_feed):
//! let car = catalogue::kinematic_car();
//! assert_eq!(car.quotient(&car.center()).unwrap(), catalogue::heisenberg());
//!
//! // Both are central extensions of h(3) by <a4>, and not equivalent ones:
//! let a4 = linalg::unit(4, 3);
//! let e1 = g4.central_extension_cocycle(&a4).unwrap();
//! let e2 = car.central_extension_cocycle(&a4).unwrap();
//! assert_eq!(e1.quotient, e2.quotient);
//! assert!(!e1.quotient.cohomologous(&e1.cocycle, &e2.cocycle).unwrap());
//! assert_eq!(e1.cocycle[1][2], Rational::from(1)); // ω(a2, a3) = 1
//! ```

mod algebra;
mod arith;
mod error;
pub mod paper;
mod poly;
mod progress;
mod resolve;
mod spec;
#[cfg(feature = "testing")]
pub mod testing;

pub use algebra::{
    Aff1Algebra, Builder, CentralExtension, ChainedAlgebra, Coefficient, HeisenbergAlgebra,
    KinematicCarAlgebra, LieAlgebra, NamedAlgebra, RigidBodyAlgebra, Se2Algebra, Sl2Algebra,
    So3Algebra, catalogue, free_nilpotent,
};
pub use arith::{ParseRationalError, Rational, SparseVector, Subspace, linalg};
pub use error::{Error, MAX_MESSAGE_LINE, MAX_SNIPPET, capped_message, snippet};
pub use poly::{
    CompiledExprs, CompiledNumeric, CompiledPolys, Expr, Monomial, NumericExpr, ParseError, Poly,
    Var, parse_expr, parse_numeric, parse_poly, poly_map, transcendental,
};
pub use progress::{Interrupted, Progress};
pub use resolve::resolve_algebra;
pub use spec::{LieFormSpec, Spec, SpecInterval, SpecParameter, SystemSpec};
