//! Sparse multivariate polynomials over Q.
//!
//! A [`Poly`] is a finite sum `sum_m c_m m` of monomials `m = x1^e1 ...
//! xk^ek` in named [`Var`]s with [`Rational`] coefficients `c_m != 0`. It is
//! the symbolic engine of the workspace: the coefficients of group laws in
//! coordinates of the first and second kind, vector-field components, the
//! right-hand sides of Wei–Norman systems (eq. `eq_met_WN` of the paper) and
//! their solutions by quadratures are all `Poly`s.
//!
//! # Method index
//!
//! - ring operations: `+`, `-`, `*` on references and values,
//!   [`Poly::pow`], [`Poly::scale`];
//! - calculus: [`Poly::derivative`], [`Poly::integrate`] (antiderivative in
//!   one variable), [`Poly::integrate_between`];
//! - [`Poly::substitute`]: simultaneous substitution of polynomials for
//!   variables;
//! - evaluation: [`Poly::eval_f64`], [`Poly::eval_exact`], and
//!   [`crate::CompiledPolys`] for hot loops;
//! - syntax: [`Poly::parse`] and `Display` in the expression syntax of the
//!   design (`print` then `parse` is the identity).
//!
//! # Examples
//!
//! ```
//! use lie_core::{Poly, Var};
//!
//! let p = Poly::parse("x^2*y - 3/2*y + 1").unwrap();
//! let x = Var::new("x");
//! assert_eq!(p.derivative(x).to_string(), "2*x*y");
//! let q = Poly::parse(&p.to_string()).unwrap();
//! assert_eq!(p, q);
//! ```

use std::collections::{BTreeMap, HashMap};
use std::fmt;
use std::ops::{Add, Mul, Neg, Sub};

use crate::Error;
use crate::Rational;
use crate::Var;

/// A monomial `x1^e1 ... xk^ek`: variables sorted, exponents positive.
#[derive(Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct Monomial(Vec<(Var, u32)>);

impl Monomial {
    /// The monomial `1`.
    pub fn one() -> Monomial {
        Monomial(Vec::new())
    }

    /// The monomial `v`.
    pub fn var(v: Var) -> Monomial {
        Monomial(vec![(v, 1)])
    }

    /// A monomial from `(variable, exponent)` pairs in any order; zero
    /// exponents are dropped and repeated variables multiplied.
    pub fn from_pairs(pairs: impl IntoIterator<Item = (Var, u32)>) -> Monomial {
        let mut m = Monomial::one();
        for (v, e) in pairs {
            m = m.mul(&Monomial(if e > 0 { vec![(v, e)] } else { vec![] }));
        }
        m
    }

    /// The `(variable, exponent)` pairs, sorted by variable.
    pub fn pairs(&self) -> &[(Var, u32)] {
        &self.0
    }

    /// The total degree (saturating at `u32::MAX`).
    pub fn degree(&self) -> u32 {
        self.0.iter().fold(0u32, |d, &(_, e)| d.saturating_add(e))
    }

    /// The exponent of `v`.
    pub fn exponent(&self, v: Var) -> u32 {
        self.0.iter().find(|&&(w, _)| w == v).map_or(0, |&(_, e)| e)
    }

    /// Whether this is `1`.
    pub fn is_one(&self) -> bool {
        self.0.is_empty()
    }

    /// The product of two monomials.
    ///
    /// # Panics
    ///
    /// If an exponent passes `u32::MAX` (never silently wrapped); use
    /// [`Monomial::checked_mul`] or [`Poly::checked_mul`] where exponents
    /// come from input.
    pub fn mul(&self, other: &Monomial) -> Monomial {
        self.checked_mul(other)
            .expect("monomial exponent overflows u32 (use checked_mul)")
    }

    /// The product of two monomials, `None` if an exponent would pass
    /// `u32::MAX`.
    ///
    /// # Examples
    ///
    /// ```
    /// use lie_core::{Monomial, Var};
    ///
    /// let x = Var::new("x");
    /// let big = Monomial::from_pairs([(x, u32::MAX)]);
    /// assert!(big.checked_mul(&Monomial::var(x)).is_none());
    /// assert_eq!(Monomial::var(x).checked_mul(&Monomial::var(x)).unwrap().exponent(x), 2);
    /// ```
    pub fn checked_mul(&self, other: &Monomial) -> Option<Monomial> {
        let (a, b) = (&self.0, &other.0);
        let mut out = Vec::with_capacity(a.len() + b.len());
        let (mut i, mut j) = (0, 0);
        while i < a.len() && j < b.len() {
            match a[i].0.cmp(&b[j].0) {
                std::cmp::Ordering::Less => {
                    out.push(a[i]);
                    i += 1;
                }
                std::cmp::Ordering::Greater => {
                    out.push(b[j]);
                    j += 1;
                }
                std::cmp::Ordering::Equal => {
                    out.push((a[i].0, a[i].1.checked_add(b[j].1)?));
                    i += 1;
                    j += 1;
                }
            }
        }
        out.extend_from_slice(&a[i..]);
        out.extend_from_slice(&b[j..]);
        Some(Monomial(out))
    }

    /// This monomial with the exponent of `v` changed by `delta` (which must
    /// not make it negative); `None` if it would.
    pub fn shift(&self, v: Var, delta: i32) -> Option<Monomial> {
        let e = self.exponent(v) as i64 + delta as i64;
        if e < 0 {
            return None;
        }
        let mut out: Vec<(Var, u32)> = self.0.iter().copied().filter(|&(w, _)| w != v).collect();
        if e > 0 {
            let pos = out.partition_point(|&(w, _)| w < v);
            out.insert(pos, (v, e as u32));
        }
        Some(Monomial(out))
    }

    /// Compares for printing: higher total degree first, then by variable
    /// names in natural order with larger exponents of earlier names first.
    pub fn print_cmp(&self, other: &Monomial) -> std::cmp::Ordering {
        other.degree().cmp(&self.degree()).then_with(|| {
            let mut a = self.0.clone();
            let mut b = other.0.clone();
            a.sort_by(|x, y| x.0.name_cmp(y.0));
            b.sort_by(|x, y| x.0.name_cmp(y.0));
            for (p, q) in a.iter().zip(b.iter()) {
                let c = p.0.name_cmp(q.0);
                if c != std::cmp::Ordering::Equal {
                    return c;
                }
                let c = q.1.cmp(&p.1);
                if c != std::cmp::Ordering::Equal {
                    return c;
                }
            }
            b.len().cmp(&a.len())
        })
    }
}

impl fmt::Display for Monomial {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_empty() {
            return f.write_str("1");
        }
        let mut pairs = self.0.clone();
        pairs.sort_by(|x, y| x.0.name_cmp(y.0));
        for (k, (v, e)) in pairs.iter().enumerate() {
            if k > 0 {
                f.write_str("*")?;
            }
            if *e == 1 {
                write!(f, "{v}")?;
            } else {
                write!(f, "{v}^{e}")?;
            }
        }
        Ok(())
    }
}

impl fmt::Debug for Monomial {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

/// A sparse polynomial with rational coefficients in named variables.
///
/// Values are always normalised (no zero coefficients), so `==` is equality
/// of polynomials.
#[derive(Clone, PartialEq, Eq, Hash, Default)]
pub struct Poly {
    terms: BTreeMap<Monomial, Rational>,
}

impl Poly {
    /// The zero polynomial.
    pub fn zero() -> Poly {
        Poly::default()
    }

    /// The constant `c`.
    pub fn constant(c: Rational) -> Poly {
        let mut p = Poly::zero();
        p.add_term(Monomial::one(), c);
        p
    }

    /// The constant 1.
    pub fn one() -> Poly {
        Poly::constant(Rational::ONE)
    }

    /// The polynomial `v`.
    pub fn var(v: Var) -> Poly {
        Poly::term(Rational::ONE, Monomial::var(v))
    }

    /// The polynomial named `name` (a variable).
    pub fn named(name: &str) -> Poly {
        Poly::var(Var::new(name))
    }

    /// The single term `c * m`.
    pub fn term(c: Rational, m: Monomial) -> Poly {
        let mut p = Poly::zero();
        p.add_term(m, c);
        p
    }

    /// Adds `c * m` in place.
    pub fn add_term(&mut self, m: Monomial, c: Rational) {
        if c.is_zero() {
            return;
        }
        match self.terms.entry(m) {
            std::collections::btree_map::Entry::Vacant(e) => {
                e.insert(c);
            }
            std::collections::btree_map::Entry::Occupied(mut e) => {
                let s = e.get() + &c;
                if s.is_zero() {
                    e.remove();
                } else {
                    *e.get_mut() = s;
                }
            }
        }
    }

    /// Adds `c * q` in place.
    pub fn add_scaled(&mut self, c: &Rational, q: &Poly) {
        if c.is_zero() {
            return;
        }
        for (m, d) in &q.terms {
            self.add_term(m.clone(), c * d);
        }
    }

    /// The terms, as `(monomial, coefficient)` in storage order.
    pub fn terms(&self) -> impl Iterator<Item = (&Monomial, &Rational)> {
        self.terms.iter()
    }

    /// The number of terms.
    pub fn n_terms(&self) -> usize {
        self.terms.len()
    }

    /// Whether this is the zero polynomial.
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// The constant value, if the polynomial is constant.
    pub fn as_constant(&self) -> Option<Rational> {
        match self.terms.len() {
            0 => Some(Rational::ZERO),
            1 => self.terms.get(&Monomial::one()).cloned(),
            _ => None,
        }
    }

    /// The coefficient of the monomial `m` (zero if absent).
    pub fn coefficient(&self, m: &Monomial) -> Rational {
        self.terms.get(m).cloned().unwrap_or(Rational::ZERO)
    }

    /// The total degree (`None` for zero).
    pub fn degree(&self) -> Option<u32> {
        self.terms.keys().map(Monomial::degree).max()
    }

    /// The degree in the variable `v` (0 for zero).
    pub fn degree_in(&self, v: Var) -> u32 {
        self.terms.keys().map(|m| m.exponent(v)).max().unwrap_or(0)
    }

    /// The variables that occur, in natural name order.
    pub fn variables(&self) -> Vec<Var> {
        let mut vs: Vec<Var> = self
            .terms
            .keys()
            .flat_map(|m| m.0.iter().map(|&(v, _)| v))
            .collect();
        vs.sort_by(|a, b| a.name_cmp(*b));
        vs.dedup();
        vs
    }

    /// Whether `v` occurs.
    pub fn contains_var(&self, v: Var) -> bool {
        self.terms.keys().any(|m| m.exponent(v) > 0)
    }

    /// `c * self`.
    pub fn scale(&self, c: &Rational) -> Poly {
        if c.is_zero() {
            return Poly::zero();
        }
        Poly {
            terms: self.terms.iter().map(|(m, d)| (m.clone(), c * d)).collect(),
        }
    }

    /// The most terms [`Poly::checked_pow`] and [`Poly::checked_mul`]
    /// build (estimated before the work): 2 million.
    pub const MAX_TERMS: u64 = 2_000_000;

    /// `self * other`, or [`Error::PolynomialSize`] if an exponent would
    /// pass `u32::MAX` or the product could have more than
    /// [`Poly::MAX_TERMS`] terms (checked before the work).
    ///
    /// # Errors
    ///
    /// [`Error::PolynomialSize`].
    pub fn checked_mul(&self, other: &Poly) -> Result<Poly, Error> {
        self.check_mul_size(other)?;
        Ok(self * other)
    }

    /// The size check of [`Poly::checked_mul`], before the work.
    pub(crate) fn check_mul_size(&self, other: &Poly) -> Result<(), Error> {
        let terms = (self.terms.len() as u64).saturating_mul(other.terms.len() as u64);
        if terms > Poly::MAX_TERMS {
            return Err(Error::PolynomialSize {
                what: "terms",
                requested: terms,
                limit: Poly::MAX_TERMS,
            });
        }
        let max_exp = |p: &Poly| {
            p.terms
                .keys()
                .flat_map(|m| m.0.iter().map(|&(_, e)| e as u64))
                .max()
                .unwrap_or(0)
        };
        let exp = max_exp(self) + max_exp(other);
        if exp > u32::MAX as u64 {
            return Err(Error::PolynomialSize {
                what: "degree",
                requested: exp,
                limit: u32::MAX as u64,
            });
        }
        Ok(())
    }

    /// `self^e`, or [`Error::PolynomialSize`] if an exponent would pass
    /// `u32::MAX` or the power could have more than [`Poly::MAX_TERMS`]
    /// terms: with `t` terms in `v` variables of degree `d`, at most
    /// `min(C(t - 1 + e, e), C(v + d e, v))` (checked before the work).
    ///
    /// # Errors
    ///
    /// [`Error::PolynomialSize`].
    ///
    /// # Examples
    ///
    /// ```
    /// use lie_core::{Error, Poly};
    ///
    /// let x = Poly::parse("x").unwrap();
    /// let p = x.checked_pow(1000).unwrap().checked_pow(1000).unwrap();
    /// assert_eq!(p.degree(), Some(1_000_000));
    /// let e = p.checked_pow(1_000_000).unwrap_err();
    /// assert!(matches!(e, Error::PolynomialSize { what: "degree", .. }));
    /// ```
    pub fn checked_pow(&self, e: u32) -> Result<Poly, Error> {
        self.check_pow_size(e)?;
        Ok(self.pow(e))
    }

    /// The size check of [`Poly::checked_pow`], before the work.
    pub(crate) fn check_pow_size(&self, e: u32) -> Result<(), Error> {
        let max_exp = self
            .terms
            .keys()
            .flat_map(|m| m.0.iter().map(|&(_, x)| x as u64))
            .max()
            .unwrap_or(0);
        let exp = max_exp * e as u64;
        if exp > u32::MAX as u64 {
            return Err(Error::PolynomialSize {
                what: "degree",
                requested: exp,
                limit: u32::MAX as u64,
            });
        }
        let t = self.terms.len() as u64;
        if t > 1 && e > 1 {
            let v = self.variables().len() as u64;
            let d = (self.degree().unwrap_or(0) as u64).saturating_mul(e as u64);
            let est = binomial_capped(t - 1 + e as u64, e as u64)
                .min(binomial_capped(v.saturating_add(d), v));
            if est > Poly::MAX_TERMS {
                return Err(Error::PolynomialSize {
                    what: "terms",
                    requested: est,
                    limit: Poly::MAX_TERMS,
                });
            }
        }
        Ok(())
    }

    /// `self^e`.
    ///
    /// # Panics
    ///
    /// If an exponent passes `u32::MAX`; use [`Poly::checked_pow`] where
    /// the exponent comes from input.
    pub fn pow(&self, e: u32) -> Poly {
        let mut acc = Poly::one();
        let mut base = self.clone();
        let mut e = e;
        while e > 0 {
            if e & 1 == 1 {
                acc = &acc * &base;
            }
            e >>= 1;
            if e > 0 {
                base = &base * &base;
            }
        }
        acc
    }

    /// The partial derivative with respect to `v`.
    pub fn derivative(&self, v: Var) -> Poly {
        let mut out = Poly::zero();
        for (m, c) in &self.terms {
            let e = m.exponent(v);
            if e > 0 {
                let m2 = m.shift(v, -1).expect("exponent is positive");
                out.add_term(m2, c * &Rational::from_integer(e as i64));
            }
        }
        out
    }

    /// The antiderivative in `v` that vanishes at `v = 0`:
    /// `x^k -> x^(k+1) / (k+1)`.
    pub fn integrate(&self, v: Var) -> Poly {
        let mut out = Poly::zero();
        for (m, c) in &self.terms {
            let e = m.exponent(v);
            let m2 = m.shift(v, 1).expect("raising an exponent");
            out.add_term(m2, c / &Rational::from_integer(e as i64 + 1));
        }
        out
    }

    /// `int_lo^hi self dv`, with polynomial limits.
    pub fn integrate_between(&self, v: Var, lo: &Poly, hi: &Poly) -> Poly {
        let f = self.integrate(v);
        &f.substitute_one(v, hi) - &f.substitute_one(v, lo)
    }

    /// Substitutes `q` for `v`.
    pub fn substitute_one(&self, v: Var, q: &Poly) -> Poly {
        let mut map = HashMap::new();
        map.insert(v, q.clone());
        self.substitute(&map)
    }

    /// Substitutes, simultaneously, `map[v]` for every variable `v` in
    /// `map`; other variables stay.
    pub fn substitute(&self, map: &HashMap<Var, Poly>) -> Poly {
        let mut powers: HashMap<(Var, u32), Poly> = HashMap::new();
        let mut out = Poly::zero();
        for (m, c) in &self.terms {
            let mut kept = Vec::new();
            let mut factor = Poly::constant(c.clone());
            for &(v, e) in &m.0 {
                match map.get(&v) {
                    Some(q) => {
                        let p = powers.entry((v, e)).or_insert_with(|| q.pow(e));
                        factor = &factor * &*p;
                    }
                    None => kept.push((v, e)),
                }
            }
            let kept = Monomial(kept);
            for (m2, d) in factor.terms {
                out.add_term(m2.mul(&kept), d);
            }
        }
        out
    }

    /// Renames variables (a substitution of variables for variables).
    pub fn rename(&self, map: &HashMap<Var, Var>) -> Poly {
        let mut out = Poly::zero();
        for (m, c) in &self.terms {
            let m2 = Monomial::from_pairs(
                m.0.iter()
                    .map(|&(v, e)| (map.get(&v).copied().unwrap_or(v), e)),
            );
            out.add_term(m2, c.clone());
        }
        out
    }

    /// Evaluates in `f64`, with `value(v)` the value of each variable.
    pub fn eval_with(&self, value: impl Fn(Var) -> f64) -> f64 {
        let mut sum = 0.0;
        for (m, c) in &self.terms {
            let mut t = c.to_f64();
            for &(v, e) in &m.0 {
                t *= value(v).powi(e as i32);
            }
            sum += t;
        }
        sum
    }

    /// Evaluates in `f64` at the point `vars[i] = values[i]`.
    ///
    /// # Errors
    ///
    /// [`crate::Error::MissingVariable`] naming a variable of the polynomial
    /// that has no value.
    pub fn eval_f64(&self, vars: &[Var], values: &[f64]) -> Result<f64, crate::Error> {
        for v in self.variables() {
            if !vars.contains(&v) {
                return Err(crate::Error::MissingVariable {
                    name: v.name().to_string(),
                    expression: self.to_string(),
                });
            }
        }
        Ok(self.eval_with(|v| {
            let i = vars.iter().position(|&w| w == v).expect("checked above");
            values.get(i).copied().unwrap_or(f64::NAN)
        }))
    }

    /// Evaluates exactly at rational values of (some of) the variables; the
    /// result is a polynomial in the remaining ones.
    pub fn eval_exact(&self, map: &HashMap<Var, Rational>) -> Poly {
        let sub: HashMap<Var, Poly> = map
            .iter()
            .map(|(&v, c)| (v, Poly::constant(c.clone())))
            .collect();
        self.substitute(&sub)
    }

    /// The coefficients of a homogeneous linear form in `vars`.
    ///
    /// # Errors
    ///
    /// [`crate::Error::NotLinear`] if the polynomial has a term that is not
    /// a rational multiple of one of `vars`.
    pub fn linear_coefficients(&self, vars: &[Var]) -> Result<Vec<Rational>, crate::Error> {
        let mut out = vec![Rational::ZERO; vars.len()];
        for (m, c) in &self.terms {
            let idx = match m.0.as_slice() {
                [(v, 1)] => vars.iter().position(|w| w == v),
                _ => None,
            };
            match idx {
                Some(i) => out[i] = c.clone(),
                None => {
                    return Err(crate::Error::NotLinear {
                        expression: self.to_string(),
                        term: Poly::term(c.clone(), m.clone()).to_string(),
                        allowed: vars.iter().map(|v| v.name().to_string()).collect(),
                    });
                }
            }
        }
        Ok(out)
    }

    /// The linear combination `sum_i coeffs[i] * vars[i]`.
    pub fn linear_form(coeffs: &[Rational], vars: &[Var]) -> Poly {
        let mut p = Poly::zero();
        for (c, &v) in coeffs.iter().zip(vars) {
            p.add_term(Monomial::var(v), c.clone());
        }
        p
    }

    /// The terms in printing order (see [`Monomial::print_cmp`]).
    pub fn sorted_terms(&self) -> Vec<(&Monomial, &Rational)> {
        let mut t: Vec<_> = self.terms.iter().collect();
        t.sort_by(|a, b| a.0.print_cmp(b.0));
        t
    }

    /// Parses the expression syntax (see [`parse_poly`](crate::parse_poly)).
    ///
    /// # Errors
    ///
    /// [`crate::ParseError`] with the column of the offending text.
    pub fn parse(text: &str) -> Result<Poly, crate::ParseError> {
        crate::parse_poly(text, None)
    }
}

impl fmt::Display for Poly {
    /// Prints an expanded sum of monomials, e.g. `3*x^2*y/2 - x + 1/3`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.terms.is_empty() {
            return f.write_str("0");
        }
        for (k, (m, c)) in self.sorted_terms().into_iter().enumerate() {
            let neg = c.is_negative();
            match (k, neg) {
                (0, true) => f.write_str("-")?,
                (0, false) => {}
                (_, true) => f.write_str(" - ")?,
                (_, false) => f.write_str(" + ")?,
            }
            let a = c.abs();
            if m.is_one() {
                write!(f, "{a}")?;
                continue;
            }
            let (num, den) = a.parts();
            if num != num_bigint::BigInt::from(1) {
                write!(f, "{num}*")?;
            }
            write!(f, "{m}")?;
            if den != num_bigint::BigInt::from(1) {
                write!(f, "/{den}")?;
            }
        }
        Ok(())
    }
}

impl fmt::Debug for Poly {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Poly({self})")
    }
}

impl std::str::FromStr for Poly {
    type Err = crate::ParseError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Poly::parse(s)
    }
}

impl From<Rational> for Poly {
    fn from(c: Rational) -> Self {
        Poly::constant(c)
    }
}

impl From<Var> for Poly {
    fn from(v: Var) -> Self {
        Poly::var(v)
    }
}

impl Add for &Poly {
    type Output = Poly;
    fn add(self, rhs: &Poly) -> Poly {
        let (big, small) = if self.n_terms() >= rhs.n_terms() {
            (self, rhs)
        } else {
            (rhs, self)
        };
        let mut out = big.clone();
        for (m, c) in &small.terms {
            out.add_term(m.clone(), c.clone());
        }
        out
    }
}

impl Sub for &Poly {
    type Output = Poly;
    fn sub(self, rhs: &Poly) -> Poly {
        let mut out = self.clone();
        for (m, c) in &rhs.terms {
            out.add_term(m.clone(), -c);
        }
        out
    }
}

impl Mul for &Poly {
    type Output = Poly;
    fn mul(self, rhs: &Poly) -> Poly {
        let mut acc: HashMap<Monomial, Rational> = HashMap::new();
        for (m1, c1) in &self.terms {
            for (m2, c2) in &rhs.terms {
                let m = m1.mul(m2);
                let c = c1 * c2;
                match acc.get_mut(&m) {
                    Some(s) => *s = &*s + &c,
                    None => {
                        acc.insert(m, c);
                    }
                }
            }
        }
        Poly {
            terms: acc.into_iter().filter(|(_, c)| !c.is_zero()).collect(),
        }
    }
}

impl Neg for &Poly {
    type Output = Poly;
    fn neg(self) -> Poly {
        self.scale(&-Rational::ONE)
    }
}

impl Neg for Poly {
    type Output = Poly;
    fn neg(self) -> Poly {
        -&self
    }
}

macro_rules! forward_owned_poly {
    ($($tr:ident $m:ident),*) => {$(
        impl $tr for Poly {
            type Output = Poly;
            fn $m(self, rhs: Poly) -> Poly { (&self).$m(&rhs) }
        }
        impl $tr<&Poly> for Poly {
            type Output = Poly;
            fn $m(self, rhs: &Poly) -> Poly { (&self).$m(rhs) }
        }
    )*};
}
forward_owned_poly!(Add add, Sub sub, Mul mul);

impl std::iter::Sum for Poly {
    fn sum<I: Iterator<Item = Poly>>(iter: I) -> Poly {
        iter.fold(Poly::zero(), |mut a, b| {
            for (m, c) in b.terms {
                a.add_term(m, c);
            }
            a
        })
    }
}

/// `C(n, k)`, saturating at `u64::MAX` (estimates only).
fn binomial_capped(n: u64, k: u64) -> u64 {
    let k = k.min(n.saturating_sub(k));
    let mut c: u128 = 1;
    for i in 0..k as u128 {
        c = c.saturating_mul(n as u128 - i) / (i + 1);
        if c >= u64::MAX as u128 {
            return u64::MAX;
        }
    }
    c as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(s: &str) -> Poly {
        Poly::parse(s).unwrap()
    }

    #[test]
    fn printing_is_expanded_and_ordered() {
        assert_eq!(p("(x+1)^2").to_string(), "x^2 + 2*x + 1");
        assert_eq!(
            p("-3*x^2*y/2 + x10 - x2").to_string(),
            "-3*x^2*y/2 - x2 + x10"
        );
        assert_eq!(p("0*x").to_string(), "0");
        assert_eq!(p("1/2 - y/3").to_string(), "-y/3 + 1/2");
    }

    #[test]
    fn calculus() {
        let x = Var::new("x");
        let f = p("3*x^2*y + x + 5");
        assert_eq!(f.derivative(x), p("6*x*y + 1"));
        assert_eq!(f.integrate(x), p("x^3*y + x^2/2 + 5*x"));
        assert_eq!(f.integrate(x).derivative(x), f);
        let t = Var::new("t");
        assert_eq!(p("t").integrate_between(t, &p("0"), &p("s")), p("s^2/2"));
    }

    #[test]
    fn substitution_is_simultaneous() {
        let (x, y) = (Var::new("x"), Var::new("y"));
        let mut m = HashMap::new();
        m.insert(x, p("y"));
        m.insert(y, p("x"));
        assert_eq!(p("x^2 + 2*y").substitute(&m), p("y^2 + 2*x"));
    }

    #[test]
    fn evaluation_and_missing_variables() {
        let (x, y) = (Var::new("x"), Var::new("y"));
        let f = p("x^2*y - 1/4");
        assert_eq!(f.eval_f64(&[x, y], &[2.0, 3.0]).unwrap(), 11.75);
        let e = f.eval_f64(&[x], &[2.0]).unwrap_err();
        assert!(
            matches!(&e, crate::Error::MissingVariable { name, .. } if name == "y"),
            "{e}"
        );
    }

    #[test]
    fn linear_coefficients_reject_nonlinear_terms() {
        let vars = [Var::new("a1"), Var::new("a2")];
        assert_eq!(
            p("2*a1 - a2/3").linear_coefficients(&vars).unwrap(),
            vec![Rational::from(2), Rational::new(-1, 3)]
        );
        let e = p("a1*a2 + a1").linear_coefficients(&vars).unwrap_err();
        assert!(
            matches!(&e, crate::Error::NotLinear { term, .. } if term == "a1*a2"),
            "{e}"
        );
        assert!(p("a3").linear_coefficients(&vars).is_err());
        assert!(p("1 + a1").linear_coefficients(&vars).is_err());
    }
}
