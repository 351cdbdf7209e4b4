//! Polynomial maps `Q^n -> Q^m`: composition and inversion.
//!
//! A polynomial map is a list of [`Poly`]s in variables `vars`. The maps
//! that arise from nilpotent groups — changes between coordinates of the
//! first and second kind, the factorisation `g = g_1(y) h(z)` of a
//! quotient, flows of triangular fields — are *unipotent*: `F(x) = x +
//! N(x)` with `N` of degree at least 2. [`invert_near_identity`] inverts
//! such a map exactly when its inverse is polynomial: by triangular
//! back-substitution when some equation's nonlinear part only involves
//! already solved unknowns (always the case in an adapted order), and
//! otherwise by a bounded fixed-point iteration `x = z - N(x)` whose result
//! is verified.
//!
//! # Examples
//!
//! ```
//! use lie_core::{Poly, Var};
//! use lie_core::poly_map::{invert_near_identity, compose};
//!
//! let x = Var::indexed("x", 2);
//! let f = vec![Poly::parse("x1").unwrap(), Poly::parse("x2 + x1^2").unwrap()];
//! let inv = invert_near_identity(&f, &x, 4).unwrap();
//! assert_eq!(inv[1].to_string(), "-x1^2 + x2");
//! let id = compose(&f, &x, &inv);
//! assert_eq!(id, vec![Poly::parse("x1").unwrap(), Poly::parse("x2").unwrap()]);
//! ```

use std::collections::HashMap;

use crate::Poly;
use crate::Var;

/// Substitutes `values[i]` for `vars[i]`, simultaneously, in every
/// polynomial.
pub fn substitute_all(polys: &[Poly], vars: &[Var], values: &[Poly]) -> Vec<Poly> {
    let map: HashMap<Var, Poly> = vars.iter().copied().zip(values.iter().cloned()).collect();
    polys.iter().map(|p| p.substitute(&map)).collect()
}

/// The composition `outer ∘ inner`: `outer` is a map in `vars`, and
/// `inner[i]` is substituted for `vars[i]`.
pub fn compose(outer: &[Poly], vars: &[Var], inner: &[Poly]) -> Vec<Poly> {
    substitute_all(outer, vars, inner)
}

/// The inverse of `F(x) = x + N(x)` (`N` without constant or linear terms),
/// written in the same variables, or `None` when no polynomial inverse is
/// found. `degree_hint` bounds the fixed-point iteration (the nilpotency
/// step of the group the map comes from is a good value).
pub fn invert_near_identity(f: &[Poly], vars: &[Var], degree_hint: usize) -> Option<Vec<Poly>> {
    let n = vars.len();
    let nonlinear: Vec<Poly> = f
        .iter()
        .zip(vars)
        .map(|(t, &v)| t - &Poly::var(v))
        .collect();
    // Fresh names for the new unknowns, so substitutions cannot collide.
    let z: Vec<Var> = (1..=n)
        .map(|i| Var::new(&format!("__inverse_z{i}")))
        .collect();
    let back: HashMap<Var, Var> = z.iter().copied().zip(vars.iter().copied()).collect();
    let mut solved: HashMap<Var, Poly> = HashMap::new();
    let mut pending: Vec<usize> = (0..n).collect();
    while !pending.is_empty() {
        let pos = pending.iter().position(|&i| {
            nonlinear[i]
                .variables()
                .iter()
                .all(|v| solved.contains_key(v) || !vars.contains(v))
        });
        match pos {
            Some(k) => {
                let i = pending.remove(k);
                let sol = &Poly::var(z[i]) - &nonlinear[i].substitute(&solved);
                solved.insert(vars[i], sol);
            }
            None => return fixed_point(&nonlinear, vars, &z, &back, degree_hint),
        }
    }
    Some(vars.iter().map(|v| solved[v].rename(&back)).collect())
}

fn fixed_point(
    nonlinear: &[Poly],
    vars: &[Var],
    z: &[Var],
    back: &HashMap<Var, Var>,
    degree_hint: usize,
) -> Option<Vec<Poly>> {
    let n = vars.len();
    let mut x: Vec<Poly> = z.iter().map(|&v| Poly::var(v)).collect();
    let bound = (degree_hint.max(1) as u32) * (n as u32) + 1;
    for _ in 0..=bound {
        let map: HashMap<Var, Poly> = vars.iter().copied().zip(x.iter().cloned()).collect();
        let next: Vec<Poly> = (0..n)
            .map(|i| &Poly::var(z[i]) - &nonlinear[i].substitute(&map))
            .collect();
        if next.iter().any(|p| p.degree().unwrap_or(0) > bound) {
            return None;
        }
        if next == x {
            let ok = (0..n).all(|i| {
                let t = &Poly::var(vars[i]) + &nonlinear[i];
                t.substitute(&map) == Poly::var(z[i])
            });
            return ok.then(|| x.iter().map(|p| p.rename(back)).collect());
        }
        x = next;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(s: &str) -> Poly {
        Poly::parse(s).unwrap()
    }

    #[test]
    fn triangular_in_a_permuted_order() {
        // x1 + x2^2 and x2 + x3^2, x3: triangular in the order x3, x2, x1.
        let x = Var::indexed("x", 3);
        let f = vec![p("x1 + x2^2"), p("x2 + x3^2"), p("x3")];
        let inv = invert_near_identity(&f, &x, 4).unwrap();
        assert_eq!(compose(&f, &x, &inv), vec![p("x1"), p("x2"), p("x3")]);
        assert_eq!(compose(&inv, &x, &f), vec![p("x1"), p("x2"), p("x3")]);
    }

    #[test]
    fn non_polynomial_inverse_is_refused() {
        // x1 - x1*x2, x2: the inverse has x1 / (1 - x2).
        let x = Var::indexed("x", 2);
        let f = vec![p("x1 - x1*x2"), p("x2")];
        assert!(invert_near_identity(&f, &x, 3).is_none());
    }

    #[test]
    fn parameters_are_kept() {
        // Other variables (parameters) may appear in the nonlinear part.
        let x = Var::indexed("x", 2);
        let f = vec![p("x1 + s*x2^2"), p("x2")];
        let inv = invert_near_identity(&f, &x, 2).unwrap();
        assert_eq!(inv[0], p("x1 - s*x2^2"));
    }
}
