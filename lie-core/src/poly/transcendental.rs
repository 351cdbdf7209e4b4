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
use std::sync::{OnceLock, RwLock};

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
    scaled_atom(kind, v, 1)
}

/// The variable standing for the atom `kind` of `v / d` (`d >= 1`):
/// `sin(v/2)`, `exp(-v/3)`; for `d = 1` the same as [`atom`].
pub fn scaled_atom(kind: Atom, v: Var, d: u32) -> Var {
    let arg = if d == 1 {
        v.to_string()
    } else {
        format!("{v}/{d}")
    };
    let name = match kind {
        Atom::Exp => format!("exp({arg})"),
        Atom::ExpNeg => format!("exp(-{arg})"),
        Atom::Sin => format!("sin({arg})"),
        Atom::Cos => format!("cos({arg})"),
    };
    Var::new(&name)
}

/// The kind and underlying variable of an atom of a variable (angle
/// `v`, not `v / d`), or `None` for an ordinary variable.
pub fn parse_atom(v: Var) -> Option<(Atom, Var)> {
    match parse_scaled_atom(v) {
        Some((kind, x, 1)) => Some((kind, x)),
        _ => None,
    }
}

/// The kind, underlying variable and denominator `d` of an atom of
/// `v / d` ([`scaled_atom`]), or `None` for an ordinary variable.
pub fn parse_scaled_atom(v: Var) -> Option<(Atom, Var, u32)> {
    type Cache = RwLock<HashMap<Var, Option<(Atom, Var, u32)>>>;
    static CACHE: OnceLock<Cache> = OnceLock::new();
    let cache = CACHE.get_or_init(|| RwLock::new(HashMap::new()));
    if let Some(&hit) = cache.read().unwrap_or_else(|e| e.into_inner()).get(&v) {
        return hit;
    }
    let parsed = parse_atom_name(v.name());
    cache
        .write()
        .unwrap_or_else(|e| e.into_inner())
        .insert(v, parsed);
    parsed
}

fn parse_atom_name(n: &str) -> Option<(Atom, Var, u32)> {
    let inner = |prefix: &str| n.strip_prefix(prefix).and_then(|r| r.strip_suffix(')'));
    let (kind, arg) = if let Some(x) = inner("exp(-") {
        (Atom::ExpNeg, x)
    } else if let Some(x) = inner("exp(") {
        (Atom::Exp, x)
    } else if let Some(x) = inner("sin(") {
        (Atom::Sin, x)
    } else if let Some(x) = inner("cos(") {
        (Atom::Cos, x)
    } else {
        return None;
    };
    let (name, d) = match arg.split_once('/') {
        Some((name, d)) => (name, d.parse::<u32>().ok().filter(|&d| d >= 1)?),
        None => (arg, 1),
    };
    if !crate::poly::is_identifier(name) {
        return None;
    }
    Some((kind, Var::new(name), d))
}

/// `sin(k w)` and `cos(k w)` (`k >= 0`) as polynomials in `s = sin(w)`,
/// `c = cos(w)`, by the Chebyshev recurrences `c_(k+1) = 2 c c_k -
/// c_(k-1)`, `s_(k+1) = 2 c s_k - s_(k-1)`, reduced by [`simplify`].
pub fn multiple_angle(k: u32, s: &Poly, c: &Poly) -> (Poly, Poly) {
    let two_c = c.scale(&crate::Rational::from(2));
    let (mut s0, mut s1) = (Poly::zero(), s.clone());
    let (mut c0, mut c1) = (Poly::one(), c.clone());
    if k == 0 {
        return (s0, c0);
    }
    for _ in 1..k {
        let s2 = &(&two_c * &s1) - &s0;
        let c2 = &(&two_c * &c1) - &c0;
        s0 = std::mem::replace(&mut s1, simplify(&s2));
        c0 = std::mem::replace(&mut c1, simplify(&c2));
    }
    (s1, c1)
}

/// The atom `kind` of the angle `k w`, `w = v / d`, `k` an integer, as a
/// polynomial in the atoms of `w`: `sin(k w)`, `cos(k w)` by
/// [`multiple_angle`], `exp(k w) = exp(w)^k` (`exp(-w)^|k|` for `k < 0`).
pub fn atom_of_multiple(kind: Atom, v: Var, d: u32, k: i64) -> Poly {
    let ku = k.unsigned_abs() as u32;
    let neg = k < 0;
    match kind {
        Atom::Exp | Atom::ExpNeg => {
            let positive = (kind == Atom::Exp) != neg;
            let base = if positive { Atom::Exp } else { Atom::ExpNeg };
            Poly::var(scaled_atom(base, v, d)).pow(ku)
        }
        Atom::Sin | Atom::Cos => {
            let s = Poly::var(scaled_atom(Atom::Sin, v, d));
            let c = Poly::var(scaled_atom(Atom::Cos, v, d));
            let (sk, ck) = multiple_angle(ku, &s, &c);
            match (kind, neg) {
                (Atom::Sin, true) => -sk,
                (Atom::Sin, false) => sk,
                _ => ck,
            }
        }
    }
}

/// The derivative of an atom of `v / d` with respect to `v`:
/// `sin' = cos / d`, `cos' = -sin / d`, `exp(±v/d)' = ±exp(±v/d) / d`.
pub fn atom_derivative(kind: Atom, v: Var, d: u32) -> Poly {
    let inv = crate::Rational::new(1, d as i64);
    let p = match kind {
        Atom::Sin => Poly::var(scaled_atom(Atom::Cos, v, d)),
        Atom::Cos => -Poly::var(scaled_atom(Atom::Sin, v, d)),
        Atom::Exp => Poly::var(scaled_atom(Atom::Exp, v, d)),
        Atom::ExpNeg => -Poly::var(scaled_atom(Atom::ExpNeg, v, d)),
    };
    p.scale(&inv)
}

/// The total derivative of a polynomial in variables and atoms with
/// respect to `v`: the explicit part plus, for every atom `a` of `v / d`,
/// `dp/da * da/dv` ([`atom_derivative`]), reduced by [`simplify`].
pub fn total_derivative(p: &Poly, v: Var) -> Poly {
    let mut out = p.derivative(v);
    for a in p.variables() {
        if let Some((kind, x, d)) = parse_scaled_atom(a) {
            if x == v {
                out = &out + &(&p.derivative(a) * &atom_derivative(kind, x, d));
            }
        }
    }
    simplify(&out)
}

/// Applies `sin^2 = 1 - cos^2` and `exp(v) exp(-v) = 1` until no term has
/// `sin(v)^k` with `k >= 2` or both `exp(v)` and `exp(-v)`.
pub fn simplify(p: &Poly) -> Poly {
    let mut cur = p.clone();
    if !cur
        .variables()
        .into_iter()
        .any(|v| parse_scaled_atom(v).is_some())
    {
        return cur;
    }
    loop {
        let mut changed = false;
        let mut out = Poly::zero();
        for (m, c) in cur.terms() {
            let mut rewritten: Option<Poly> = None;
            for &(v, e) in m.pairs() {
                match parse_scaled_atom(v) {
                    Some((Atom::Sin, x, d)) if e >= 2 => {
                        let rest = m.shift(v, -2).expect("exponent >= 2");
                        let cos = Poly::var(scaled_atom(Atom::Cos, x, d));
                        let repl = &Poly::one() - &(&cos * &cos);
                        rewritten = Some(&Poly::term(c.clone(), rest) * &repl);
                        break;
                    }
                    Some((Atom::Exp, x, d)) => {
                        let neg = scaled_atom(Atom::ExpNeg, x, d);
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
        let (kind, x, d) = parse_scaled_atom(v).ok_or_else(missing)?;
        let xv = *vals.get(&x).ok_or_else(missing)? / d as f64;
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
