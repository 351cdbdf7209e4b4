//! The general solution `x(t) = Phi(g(t), x0)` of a Lie system.

use lie_core::Poly;
use lie_core::poly_map::substitute_all;
use lie_groups::Coordinates;
use lie_homogeneous::{Action, PolynomialAction};

use crate::error::ReductionError;
use crate::wei_norman::WeiNorman;

/// `Phi(-v, x0)`: the general solution as polynomials in `v1..vn` and the
/// state variables (standing for `x0`).
///
/// Section 2 of the paper: the solution of `x' = sum_a b_a(t) X_a(x)` from
/// any `x0` is `x(t) = Phi(g(t), x0)`, with `g(t)` the solution of
/// (eqingr) from the identity and `X_a` the fundamental fields of `Phi`.
/// With the Wei–Norman factorisation `g = prod exp(-v_a a_a)`, `g(t)` has
/// coordinates of the second kind `-v(t)` (in the factorisation's order),
/// so an action written in those coordinates gives the solution at once —
/// symbolically ([`general_solution`], the paper's formula after
/// (accion_rb_two_oscil_coord_can_2nd_class)) or numerically for a numeric
/// solution made of re-centred pieces ([`solve_on_space`]).
///
/// # Examples
///
/// ```
/// use lie_reduction::{general_solution, WeiNorman};
/// use lie_homogeneous::{action_from_fields, lie_closure, VectorField};
/// use lie_groups::Coordinates;
///
/// let s = ["x", "y", "z"];
/// let x1 = VectorField::parse(&s, &["1", "0", "-y"]).unwrap();
/// let x2 = VectorField::parse(&s, &["0", "1", "x"]).unwrap();
/// let c = lie_closure(&[x1, x2], 8).unwrap();
/// let phi = action_from_fields(&c.fields, &c.algebra, Coordinates::second(3)).unwrap();
/// let wn = WeiNorman::builder(&c.algebra).inputs(&[0, 1]).build().unwrap();
/// let sol = general_solution(&phi, &wn).unwrap();
/// assert_eq!(sol[0].to_string(), "v1 + x");
/// ```
///
/// # Errors
///
/// [`ReductionError::BadList`] if the action is not written in coordinates
/// of the second kind in the Wei–Norman order.
pub fn general_solution(
    action: &PolynomialAction,
    wn: &WeiNorman,
) -> Result<Vec<Poly>, ReductionError> {
    let want = Coordinates::Second {
        order: wn.order().to_vec(),
    };
    if action.group().coordinates() != &want {
        return Err(ReductionError::BadList {
            what: "action coordinates".into(),
            given: format!("{:?}", action.group().coordinates()),
            basis: wn.algebra().basis().join(","),
            reason: "the action must be in coordinates of the second kind in the Wei-Norman order"
                .into(),
        });
    }
    let minus_v: Vec<Poly> = wn.v_vars().iter().map(|&v| -&Poly::var(v)).collect();
    Ok(substitute_all(
        action.formulas(),
        action.group_vars(),
        &minus_v,
    ))
}

/// `Phi(g(v_m) ... g(v_1), x0) = Phi(g(v_m), ... Phi(g(v_1), x0))` for an
/// action in the second-kind coordinates of the factorisation, with
/// `g(v)` having coordinates `-v`.
pub fn solve_on_space<A: Action>(action: &A, pieces: &[&[f64]], x0: &[f64]) -> Vec<f64> {
    let mut x = x0.to_vec();
    for v in pieces {
        let g: Vec<f64> = v.iter().map(|a| -a).collect();
        x = action.act(&g, &x);
    }
    x
}
