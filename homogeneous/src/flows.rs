//! Actions recovered from vector fields by integrating and composing flows.

use std::collections::HashMap;

use lie_core::poly_map::substitute_all;
use lie_core::{LieAlgebra, Poly, Var};
use lie_groups::{Coordinates, ExactGroup};

use crate::action::PolynomialAction;
use crate::error::HomogeneousError;
use crate::vector_field::VectorField;

/// The flow `Fl_t(x)` of the field with components `components` on
/// `state` (components may contain other variables as parameters), as
/// polynomials in the state variables (the initial point), the parameters
/// and `t`.
///
/// # Errors
///
/// [`HomogeneousError::FlowNotPolynomial`] if Picard iteration does not
/// reach a fixed point within its bounds.
pub fn flow(components: &[Poly], state: &[Var], t: Var) -> Result<Vec<Poly>, HomogeneousError> {
    let n = state.len();
    let mut x: Vec<Poly> = state.iter().map(|&v| Poly::var(v)).collect();
    let max_iter = 4 * n + 8;
    for _ in 0..max_iter {
        let fx = substitute_all(components, state, &x);
        let next: Vec<Poly> = (0..n)
            .map(|i| &Poly::var(state[i]) + &fx[i].integrate(t))
            .collect();
        if next == x {
            return Ok(x);
        }
        if next.iter().any(|p| p.degree_in(t) > 64) {
            break;
        }
        x = next;
    }
    Err(HomogeneousError::FlowNotPolynomial {
        field: crate::vector_field::format_field(
            &components
                .iter()
                .cloned()
                .map(lie_core::Expr::from)
                .collect::<Vec<_>>(),
            state,
        ),
    })
}

/// Names for group coordinates that do not clash with the state: `g1..gn`,
/// or another prefix if those are taken.
pub fn group_coordinate_names(state: &[Var], n: usize) -> Vec<Var> {
    for prefix in ["g", "p", "q", "w", "grp"] {
        let v = Var::indexed(prefix, n);
        if v.iter().all(|x| !state.contains(x)) {
            return v;
        }
    }
    Var::indexed("group_coordinate_", n)
}

/// The action whose fundamental fields are `fields` (a basis of `algebra`,
/// `fields[a]` for `a_a`), in the given coordinates on the group; group
/// coordinates are named by [`group_coordinate_names`].
///
/// Conversely to fundamental fields (Section 2 of the paper), complete
/// fields `X_1..X_n` closing on `g` with `[X_a, X_b] = X_[a_a, a_b]` are the
/// fundamental fields of the action obtained by integrating their flows:
/// since `X_a(x) = d/dt Phi(exp(-t a_a), x)`, `Phi(exp(s a_a), x) =
/// Fl^(X_a)_(-s)(x)`. In coordinates of the second kind, a left action
/// composes these (the paper does this for (accion_rb_two_oscil) and for
/// the car):
///
/// ```text
/// Phi(exp(x_(p_1) a_(p_1)) ... exp(x_(p_n) a_(p_n)), m)
///     = Fl^(X_(p_1))_(-x_(p_1)) ∘ ... ∘ Fl^(X_(p_n))_(-x_(p_n)) (m),
/// ```
///
/// and in coordinates of the first kind `Phi(exp(sum x_i a_i), m) =
/// Fl^(sum x_i X_i)_(-1)(m)`. Flows are integrated exactly by Picard
/// iteration, which terminates for the triangular polynomial fields of
/// nilpotent systems; the action is then checked against the axioms
/// ([`PolynomialAction::new`]) and its fundamental fields against the input
/// fields before it is returned.
///
/// # Examples
///
/// ```
/// use lie_homogeneous::{action_from_fields, lie_closure, VectorField};
/// use lie_groups::Coordinates;
///
/// let s = ["x1", "x2", "theta"];
/// let x1 = VectorField::parse(&s, &["1", "0", "-x2^2"]).unwrap();
/// let x2 = VectorField::parse(&s, &["0", "1", "x1^2"]).unwrap();
/// let c = lie_closure(&[x1, x2], 8).unwrap();
/// let phi = action_from_fields(&c.fields, &c.algebra, Coordinates::second(4)).unwrap();
/// assert_eq!(phi.formulas()[0].to_string(), "-g1 + x1");
/// ```
///
/// # Errors
///
/// [`HomogeneousError::FlowNotPolynomial`] when a flow is not polynomial,
/// the errors of [`ExactGroup::new`] (the algebra must be nilpotent), and
/// [`HomogeneousError::ActionAxiom`] / [`HomogeneousError::BracketRelation`]
/// if the fields do not realise the algebra.
pub fn action_from_fields(
    fields: &[VectorField],
    algebra: &LieAlgebra,
    coords: Coordinates,
) -> Result<PolynomialAction, HomogeneousError> {
    let n = algebra.dim();
    if fields.len() != n {
        return Err(HomogeneousError::Dimension {
            what: "fields (one per basis element)".into(),
            expected: n,
            got: fields.len(),
        });
    }
    let state = fields[0].state().to_vec();
    let gv = group_coordinate_names(&state, n);
    let t = Var::new("__flow_t");
    let group = ExactGroup::new(algebra, coords.clone())?;
    let formulas = match &coords {
        Coordinates::First => {
            // Flow of sum_i g_i X_i for time -1.
            let mut comps = vec![Poly::zero(); state.len()];
            for (f, &g) in fields.iter().zip(&gv) {
                for (c, fc) in comps.iter_mut().zip(&f.polynomials()?) {
                    *c = &*c + &(fc * &Poly::var(g));
                }
            }
            let fl = flow(&comps, &state, t)?;
            fl.iter()
                .map(|p| p.substitute_one(t, &Poly::constant(-lie_core::Rational::ONE)))
                .collect()
        }
        Coordinates::Second { order } => {
            let mut phi: Vec<Poly> = state.iter().map(|&v| Poly::var(v)).collect();
            // Apply Fl^(X_(p_n)) first: phi = F_(p_k) ∘ phi for k = n..1.
            for &p in order.iter().rev() {
                let fl = flow(&fields[p].polynomials()?, &state, t)?;
                let mut map = HashMap::new();
                map.insert(t, -&Poly::var(gv[p]));
                let fk: Vec<Poly> = fl.iter().map(|q| q.substitute(&map)).collect();
                phi = substitute_all(&fk, &state, &phi);
            }
            phi
        }
    };
    let action = PolynomialAction::new(group, &state, &gv, formulas)?;
    for (a, (got, want)) in action.fundamental_fields().iter().zip(fields).enumerate() {
        if got != want {
            return Err(HomogeneousError::BracketRelation {
                a: a + 1,
                b: a + 1,
                detail: format!(
                    "the fundamental field of a_{} is {got}, not the input {want}",
                    a + 1
                ),
            });
        }
    }
    action.check_bracket_relations()?;
    Ok(action)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_fields_have_no_polynomial_flow() {
        let x = Var::new("x");
        let e = flow(&[Poly::var(x)], &[x], Var::new("t")).unwrap_err();
        assert!(e.to_string().contains("not polynomial"), "{e}");
    }

    #[test]
    fn triangular_flow() {
        let s = Var::indexed("x", 2);
        let t = Var::new("t");
        let fl = flow(&[Poly::one(), Poly::var(s[0])], &s, t).unwrap();
        assert_eq!(fl[1], Poly::parse("x2 + x1*t + t^2/2").unwrap());
    }
}
