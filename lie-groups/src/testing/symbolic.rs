//! The exact group laws against the axioms as polynomial identities, once
//! per group (no sampling).

use std::collections::HashMap;

use lie_core::{Poly, Var};

use super::scalar::{Mat, mat_exp, mat_mul};
use crate::exact::ExactGroup;

fn var_map(from: &[Var], to: &[Poly]) -> HashMap<Var, Poly> {
    from.iter().copied().zip(to.iter().cloned()).collect()
}

fn subst(polys: &[Poly], map: &HashMap<Var, Poly>) -> Vec<Poly> {
    polys.iter().map(|p| p.substitute(map)).collect()
}

fn vars(v: &[Var]) -> Vec<Poly> {
    v.iter().map(|&w| Poly::var(w)).collect()
}

/// The product as a function of two fresh argument vectors `u`, `w`:
/// returns `(u, w, product(u, w))`.
fn law_in_fresh_vars(g: &ExactGroup, tag: &str) -> (Vec<Var>, Vec<Var>, Vec<Poly>) {
    let n = g.dim();
    let u = Var::indexed(&format!("__{tag}u"), n);
    let w = Var::indexed(&format!("__{tag}w"), n);
    let rename: HashMap<Var, Var> = g
        .x_vars()
        .iter()
        .copied()
        .zip(u.iter().copied())
        .chain(g.y_vars().iter().copied().zip(w.iter().copied()))
        .collect();
    let law = g.compose_law().iter().map(|p| p.rename(&rename)).collect();
    (u, w, law)
}

/// Identity, inverse and associativity as polynomial identities.
///
/// # Panics
///
/// When an identity fails (the message names the group and the identity).
pub fn check_group_laws_symbolic(label: &str, g: &ExactGroup) {
    let (x, y) = (vars(g.x_vars()), vars(g.y_vars()));
    let zero = vec![Poly::zero(); g.dim()];
    let (u, w, law) = law_in_fresh_vars(g, "a");
    let at = |a: &[Poly], b: &[Poly]| {
        let mut m = var_map(&u, a);
        m.extend(var_map(&w, b));
        subst(&law, &m)
    };
    assert_eq!(at(&x, &zero), x, "{label}: x * 0 = x");
    assert_eq!(at(&zero, &y), y, "{label}: 0 * y = y");
    assert_eq!(at(&x, g.inverse_law()), zero, "{label}: x * x^-1 = 0");
    assert_eq!(at(g.inverse_law(), &x), zero, "{label}: x^-1 * x = 0");
    let z: Vec<Poly> = vars(&Var::indexed("__az", g.dim()));
    let xy = at(&x, &y);
    let yz = at(&y, &z);
    assert_eq!(at(&xy, &z), at(&x, &yz), "{label}: (x y) z = x (y z)");
}

/// `to_first_kind(from_first_kind(x)) = x` and the reverse, exactly.
///
/// # Panics
///
/// When an identity fails (the message names the group and the identity).
pub fn check_kinds_round_trip_symbolic(label: &str, g: &ExactGroup) {
    let x = vars(g.x_vars());
    let back = subst(g.to_first_kind(), &var_map(g.x_vars(), g.from_first_kind()));
    assert_eq!(back, x, "{label}: to_first(from_first(x)) = x");
    let forth = subst(g.from_first_kind(), &var_map(g.x_vars(), g.to_first_kind()));
    assert_eq!(forth, x, "{label}: from_first(to_first(x)) = x");
}

/// `Ad(from_first_kind(X)) = exp(ad X)` and `Ad(x y) = Ad(x) Ad(y)` as
/// polynomial matrices.
///
/// # Panics
///
/// When an identity fails (the message names the group and the identity).
pub fn check_adjoint_symbolic(label: &str, g: &ExactGroup) {
    let x = vars(g.x_vars());
    let ad = g.adjoint_law();
    let ad_exp: Mat<Poly> = ad
        .iter()
        .map(|row| subst(row, &var_map(g.x_vars(), g.from_first_kind())))
        .collect();
    assert_eq!(
        ad_exp,
        mat_exp(&g.algebra().ad_of(&x)),
        "{label}: Ad(exp X) = exp(ad X)"
    );
    let ad_y: Mat<Poly> = ad
        .iter()
        .map(|row| subst(row, &var_map(g.x_vars(), &vars(g.y_vars()))))
        .collect();
    let ad_xy: Mat<Poly> = ad
        .iter()
        .map(|row| subst(row, &var_map(g.x_vars(), g.compose_law())))
        .collect();
    assert_eq!(ad_xy, mat_mul(ad, &ad_y), "{label}: Ad(x y) = Ad(x) Ad(y)");
}

/// The trivialised derivatives from the law itself: with `q(y) = y x^-1`
/// (resp. `x^-1 y`) in first-kind coordinates, `R(x)_ij = d q_i / d y_j`
/// (resp. `L(x)_ij`) at `y = x`.
///
/// # Panics
///
/// When an identity fails (the message names the group and the identity).
pub fn check_trivialized_symbolic(label: &str, g: &ExactGroup) {
    let n = g.dim();
    let (xv, yv) = (g.x_vars(), g.y_vars());
    let y = vars(yv);
    let (u, w, law) = law_in_fresh_vars(g, "t");
    let diagonal = var_map(yv, &vars(xv));
    let derive = |a: &[Poly], b: &[Poly]| -> Mat<Poly> {
        let mut m = var_map(&u, a);
        m.extend(var_map(&w, b));
        let quotient = subst(&law, &m);
        let first = subst(g.to_first_kind(), &var_map(xv, &quotient));
        (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| first[i].derivative(yv[j]).substitute(&diagonal))
                    .collect()
            })
            .collect()
    };
    assert_eq!(
        derive(&y, g.inverse_law()),
        g.right_trivialized_law(),
        "{label}: R(x) = d/dy log(y x^-1) at y = x"
    );
    assert_eq!(
        derive(g.inverse_law(), &y),
        g.left_trivialized_law(),
        "{label}: L(x) = d/dy log(x^-1 y) at y = x"
    );
}
