//! # lie-reduction: the Wei–Norman method and the reduction theorem
//!
//! Section 3 of the paper, applied in Section 4:
//!
//! - [`WeiNorman`]: the Wei–Norman system `v' = M(v)^-1 b` derived exactly
//!   from the fundamental expression (eq_met_WN), for any order; whether it
//!   is integrable by quadratures in that order; an adapted order that
//!   makes it so ([`WeiNorman::auto`]); [`NumericWeiNorman`] for any
//!   algebra, with `det M(v)`;
//! - [`Propagator`]: exact integration by quadratures for
//!   piecewise-polynomial controls ([`PiecewisePolynomial`]), compiled;
//! - [`integrate_numeric`]: adaptive Dormand–Prince integration for any
//!   algebra, re-centring the factorisation at chart singularities;
//! - [`general_solution`], [`solve_on_space`]: `x(t) = Phi(g(t), x0)` on a
//!   homogeneous space;
//! - [`Reduction`]: Theorem 1 (teor_reduccion), the systems on `G/H` and on
//!   `H`, and the reconstruction `g = g_1 h`; [`reduced_generator`] for
//!   the numeric case.
//!
//! # Examples
//!
//! The car in chained form, (sist_vs_Murr_Sas), and its reduction by the
//! centre, (Lie_syst_ideal_red_kin_car_feed):
//!
//! ```
//! use lie_reduction::{Reduction, WeiNorman};
//! use lie_groups::Coordinates;
//! use lie_core::{catalogue, Poly};
//!
//! let car = catalogue::kinematic_car();
//! let wn = WeiNorman::new(&car, None, Some(&[0, 1])).unwrap();
//! assert_eq!(wn.equations()[3], Poly::parse("b2*v1^2/2").unwrap());
//! let r = Reduction::new(&car, &[3], Coordinates::First, Some(&[0, 1])).unwrap();
//! let d = Poly::parse("b1/2*(y1*y2/6 - y3) - b2*y1^2/12").unwrap();
//! assert_eq!(r.subgroup_system()[0], d);
//! ```

pub mod closed_form;
pub mod controls;
pub mod error;
pub mod exp_poly;
pub mod integrators;
pub mod numeric;
pub mod quadrature;
pub mod reduction;
pub mod solution;
pub mod upoly;
pub mod wei_norman;

pub use closed_form::ClosedFormWeiNorman;
pub use controls::{PiecewisePolynomial, Segment};
pub use error::ReductionError;
pub use exp_poly::ExpPoly;
pub use numeric::{NumericOptions, NumericSolution, Piece, integrate_numeric};
pub use quadrature::{
    ExactSolution, FactoredForm, LANES, PropagationScratch, Propagator, quadrature_segment,
};
pub use reduction::{Reduction, reduced_generator};
pub use solution::{general_solution, solve_on_space};
pub use upoly::UPoly;
pub use wei_norman::{NumericWeiNorman, WeiNorman, indices_of};
