//! Polynomials in `exp`, `sin` and `cos` of variables.
//!
//! Beyond nilpotent algebras the Wei–Norman right-hand sides involve
//! `exp(±v)`, `sin(v)` and `cos(v)` (for `se2`, `aff1`, `sl2`, `so3` in
//! their standard bases). They are represented as ordinary [`Poly`]s whose
//! variables include *atoms*: variables named `exp(v)`, `exp(-v)`,
//! `sin(v)` and `cos(v)` for a variable `v` ([`atom`]). [`simplify`]
//! applies the identities `sin(v)^2 = 1 - cos(v)^2` and `exp(v) exp(-v) =
//! 1`, so that equal expressions print alike, and [`eval_atoms`] evaluates
//! such a polynomial from the values of the underlying variables. The
//! expression syntax reads these atoms back: `exp`, `sin` and `cos` of a
//! name or of its negative ([`parse_poly`](crate::parse_poly)).
//!
//! # Examples
//!
//! ```
//! use lie_core::transcendental::{Atom, atom, simplify, eval_atoms};
//! use lie_core::{Poly, Var};
//!
//! let v = Var::new("v");
//! let s = Poly::var(atom(Atom::Sin, v));
//! let c = Poly::var(atom(Atom::Cos, v));
//! let one = simplify(&(&(&s * &s) + &(&c * &c)));
//! assert_eq!(one, Poly::one());
//! let p = Poly::parse("exp(v)*exp(-v) + sin(v)^2").unwrap();
//! assert_eq!(simplify(&p).to_string(), "-cos(v)^2 + 2");
//! let x = eval_atoms(&Poly::parse("cos(v)").unwrap(), &[v], &[0.0]).unwrap();
//! assert_eq!(x, 1.0);
//! ```

use std::collections::HashMap;

use crate::Var;
use crate::{Monomial, Poly};

/// The kinds of atoms.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Atom {
    /// `exp(v)`.
    Exp,
    /// `exp(-v)`.
    ExpNeg,
    /// `sin(v)`.
    Sin,
    /// `cos(v)`.
    Cos,
}

/// The variable standing for the atom `kind` of `v`.
pub fn atom(kind: Atom, v: Var) -> Var {
    let name = match kind {
        Atom::Exp => format!("exp({v})"),
        Atom::ExpNeg => format!("exp(-{v})"),
        Atom::Sin => format!("sin({v})"),
        Atom::Cos => format!("cos({v})"),
    };
    Var::new(&name)
}

/// The kind and underlying variable of an atom, or `None` for an ordinary
/// variable.
pub fn parse_atom(v: Var) -> Option<(Atom, Var)> {
    let n = v.name();
    let inner = |prefix: &str| n.strip_prefix(prefix).and_then(|r| r.strip_suffix(')'));
    if let Some(x) = inner("exp(-") {
        return Some((Atom::ExpNeg, Var::new(x)));
    }
    if let Some(x) = inner("exp(") {
        return Some((Atom::Exp, Var::new(x)));
    }
    if let Some(x) = inner("sin(") {
        return Some((Atom::Sin, Var::new(x)));
    }
    if let Some(x) = inner("cos(") {
        return Some((Atom::Cos, Var::new(x)));
    }
    None
}

/// Applies `sin^2 = 1 - cos^2` and `exp(v) exp(-v) = 1` until no term has
/// `sin(v)^k` with `k >= 2` or both `exp(v)` and `exp(-v)`.
pub fn simplify(p: &Poly) -> Poly {
    let mut cur = p.clone();
    loop {
        let mut changed = false;
        let mut out = Poly::zero();
        for (m, c) in cur.terms() {
            let mut rewritten: Option<Poly> = None;
            for &(v, e) in m.pairs() {
                match parse_atom(v) {
                    Some((Atom::Sin, x)) if e >= 2 => {
                        let rest = m.shift(v, -2).expect("exponent >= 2");
                        let cos = Poly::var(atom(Atom::Cos, x));
                        let repl = &Poly::one() - &(&cos * &cos);
                        rewritten = Some(&Poly::term(c.clone(), rest) * &repl);
                        break;
                    }
                    Some((Atom::Exp, x)) => {
                        let neg = atom(Atom::ExpNeg, x);
                        let k = m.exponent(neg).min(e);
                        if k > 0 {
                            let rest = m
                                .shift(v, -(k as i32))
                                .and_then(|r| r.shift(neg, -(k as i32)))
                                .expect("exponents >= k");
                            rewritten = Some(Poly::term(c.clone(), rest));
                            break;
                        }
                    }
                    _ => {}
                }
            }
            match rewritten {
                Some(r) => {
                    changed = true;
                    out = &out + &r;
                }
                None => out.add_term(m.clone(), c.clone()),
            }
        }
        cur = out;
        if !changed {
            return cur;
        }
    }
}

/// Evaluates a polynomial with atoms at `vars[i] = values[i]`.
///
/// # Errors
///
/// [`crate::Error::MissingVariable`] for a variable (or an atom's
/// variable) without a value.
pub fn eval_atoms(p: &Poly, vars: &[Var], values: &[f64]) -> Result<f64, crate::Error> {
    let mut vals: HashMap<Var, f64> = vars.iter().copied().zip(values.iter().copied()).collect();
    for v in p.variables() {
        if vals.contains_key(&v) {
            continue;
        }
        let missing = || crate::Error::MissingVariable {
            name: v.name().to_string(),
            expression: p.to_string(),
        };
        let (kind, x) = parse_atom(v).ok_or_else(missing)?;
        let xv = *vals.get(&x).ok_or_else(missing)?;
        let value = match kind {
            Atom::Exp => xv.exp(),
            Atom::ExpNeg => (-xv).exp(),
            Atom::Sin => xv.sin(),
            Atom::Cos => xv.cos(),
        };
        vals.insert(v, value);
    }
    Ok(p.eval_with(|v| vals[&v]))
}

/// Whether a monomial involves atoms only of the given variables.
pub fn monomial_atoms(m: &Monomial) -> Vec<(Atom, Var)> {
    m.pairs()
        .iter()
        .filter_map(|&(v, _)| parse_atom(v))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identities() {
        let p = Poly::parse("sin(x)^4 + 2*sin(x)^2*cos(x)^2 + cos(x)^4").unwrap();
        assert_eq!(simplify(&p), Poly::one());
        let p = Poly::parse("exp(x)^3*exp(-x)^2").unwrap();
        assert_eq!(simplify(&p).to_string(), "exp(x)");
        assert!(eval_atoms(&Poly::parse("sin(y)").unwrap(), &[Var::new("x")], &[1.0]).is_err());
    }
}
