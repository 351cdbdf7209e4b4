//! # lie-reduction: the Wei–Norman method and the reduction theorem
//!
//! Section 3 of the paper, applied in Section 4. The solution of the
//! right-invariant equation `g' g^-1 = -sum_a b_a(t) a_a` (eqingr) from the
//! identity is factorised `g(t) = prod_(a in order) exp(-v_a(t) a_a)`; the
//! fundamental expression (eq_met_WN) gives the Wei–Norman system
//! `v' = M(v)^-1 b`. For a nilpotent algebra it is polynomial and, in an
//! adapted order, integrable by quadratures; for a solvable one with
//! closed-form factors it is integrable with integrating factors; for any
//! algebra it is integrated numerically. The reduction theorem
//! (teor_reduccion) splits the system into one on `G/H` and one on `H`.
//!
//! ## Start here
//!
//! | I want to … | start at … |
//! |---|---|
//! | derive the exact Wei–Norman system of a nilpotent algebra | [`WeiNorman::builder`] → [`WeiNorman`] |
//! | choose the product order and the inputs by name or index | [`WeiNormanBuilder`], [`BasisList`] |
//! | show the derivation's progress, stop it | [`WeiNormanBuilder::progress`] ([`lie_core::Progress`], [`ReductionError::Interrupted`]) |
//! | know whether (and in which sequence) it is solved by quadratures | [`WeiNorman::quadrature_sequence`], [`NoQuadratureSequence`], [`QuadratureObstacle`] |
//! | the closed-form system of `se2`, `aff1`, `sl2`, `so3` (exp, sin, cos) | [`ClosedFormWeiNorman`], its right-hand sides as expressions [`ClosedFormWeiNorman::equations`] |
//! | its solution by quadratures, as exponential polynomials | [`ClosedFormWeiNorman::solve_by_quadratures`], [`ExpPoly`], [`ExpTerm`] |
//! | the numeric right-hand side `M(v)^-1 b` and `det M(v)` for any algebra | [`NumericWeiNorman`] |
//! | integrate numerically, re-centring at chart singularities | [`integrate_numeric`], [`NumericOptions`], [`NumericSolution`], [`Piece`] |
//! | give controls (piecewise polynomial or Fourier), read or write a controls document | [`Controls`], [`ControlSegment`], [`Input`], [`InputKind`], [`ControlsError`] |
//! | propagate exactly (compiled closed form) | [`Propagator`], [`Propagator::integrate`] → [`ExactSolution`], [`FactoredForm`] |
//! | know the limits of exact propagation and controls | [`Propagator::work_estimate`] against [`Propagator::MAX_TERMS`] and [`Quadratures::work_estimate`] against [`Quadratures::MAX_WORK`] ([`ReductionError::WorkLimit`]), [`Controls::MAX_SEGMENTS`], [`Controls::MAX_DOCUMENT_BYTES`], [`WeiNorman::work_estimate`] and [`WeiNorman::MAX_WORK`] |
//! | propagate controls without allocating | [`Propagator::propagate_controls`], [`Propagator::propagate_segment_into`] |
//! | propagate many segments at once without allocating | [`Propagator::propagate_segments`], [`PropagationScratch`], [`LANES`] |
//! | one segment of high-degree polynomial controls, in `f64` | [`Quadratures`], [`Quadratures::segment`], [`UPoly`] (univariate polynomials in `f64`) |
//! | the solution `x(t) = Phi(g(t), x0)` on a homogeneous space | [`general_solution`], [`solve_on_space`] |
//! | reduce by a subgroup `H` (Theorem 1) | [`Reduction::builder`] → [`ReductionBuilder`], [`Reduction`] |
//! | show the reduction's progress, stop it | [`ReductionBuilder::progress`] ([`ReductionError::Interrupted`]) |
//! | the reduced generator on `H` numerically | [`reduced_generator`] |
//! | integrate `g' = A(t) g` on a matrix group (RKMK, Magnus, Crouch–Grossman) | [`integrate_group`], [`integrate_group_path`], [`integrate_lie_system`], [`GroupIntegrator`], [`IntegratorError`] |
//! | handle errors | [`ReductionError`] |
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
//! let wn = WeiNorman::builder(&car).inputs(&["a1", "a2"]).build().unwrap();
//! assert_eq!(wn.equations()[3], Poly::parse("b2*v1^2/2").unwrap());
//! assert_eq!(wn.quadrature_sequence(), Ok(vec![0, 1, 2, 3]));
//! let r = Reduction::builder(&car)
//!     .subgroup(&["a4"])
//!     .coordinates(Coordinates::First)
//!     .inputs(&["a1", "a2"])
//!     .build()
//!     .unwrap();
//! let d = Poly::parse("b1/2*(y1*y2/6 - y3) - b2*y1^2/12").unwrap();
//! assert_eq!(r.subgroup_system()[0], d);
//! ```

mod builder;
mod closed_form;
mod controls;
mod error;
mod exact;
mod exp_poly;
mod integrators;
mod numeric;
mod quadrature;
mod reduction;
mod sequence;
mod solution;
mod upoly;
mod wei_norman;

pub use builder::{BasisList, WeiNormanBuilder};
pub use closed_form::ClosedFormWeiNorman;
pub use controls::{ControlSegment, Controls, ControlsError, Input, InputKind};
pub use error::ReductionError;
pub use exact::ExactSolution;
pub use exp_poly::{ExpPoly, ExpTerm};
pub use integrators::{
    GroupIntegrator, IntegratorError, integrate_group, integrate_group_path, integrate_lie_system,
};
pub use numeric::{NumericOptions, NumericSolution, Piece, integrate_numeric};
pub use quadrature::{FactoredForm, LANES, PropagationScratch, Propagator, Quadratures};
pub use reduction::{Reduction, ReductionBuilder, reduced_generator};
pub use sequence::{NoQuadratureSequence, QuadratureObstacle};
pub use solution::{general_solution, solve_on_space};
pub use upoly::UPoly;
pub use wei_norman::{NumericWeiNorman, WeiNorman};
