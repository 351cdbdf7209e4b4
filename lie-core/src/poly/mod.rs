//! Polynomials over Q: named variables, sparse multivariate polynomials,
//! the expression syntax, polynomial maps `Q^n -> Q^m`, polynomials in
//! `exp`, `sin`, `cos` of variables, and compiled `f64` evaluation.
//!
//! A polynomial `p = sum_m c_m x^m` has finitely many monomials `x^m =
//! x_1^(m_1) ... x_k^(m_k)` with coefficients `c_m` in Q. Group laws in
//! coordinates of the first and second kind, vector-field components,
//! Wei–Norman right-hand sides and their solutions by quadratures are all
//! polynomials (or polynomials in `exp`/`sin`/`cos` atoms beyond the
//! nilpotent case). Vector fields with trigonometric, exponential and
//! rational coefficients are [`Expr`]s: quotients of such polynomials,
//! with an exact zero test.

mod compiled;
mod expr;
mod parse;
pub mod poly_map;
mod polynomial;
pub mod transcendental;
mod var;

pub use compiled::{CompiledExprs, CompiledPolys};
pub use expr::Expr;
pub use parse::{CompiledNumeric, NumericExpr, ParseError, parse_expr, parse_numeric, parse_poly};
pub use polynomial::{Monomial, Poly};
pub use var::Var;
pub(crate) use var::is_identifier;
