//! Exact rational numbers that never overflow.
//!
//! [`Rational`] stores small values as a reduced pair of `i64` and computes
//! with 128-bit intermediates; when a result does not fit it is promoted to
//! an arbitrary-precision [`BigRational`], and demoted again as soon as it
//! fits. Arithmetic is therefore exact for every input and never wraps: the
//! structure constants, polynomial coefficients and group laws of the
//! workspace are computed in this type.
//!
//! Every value has exactly one representation (small whenever it fits), so
//! equality and hashing are structural.
//!
//! # Examples
//!
//! ```
//! use lie_core::Rational;
//!
//! let a = Rational::new(1, 3);
//! let b = Rational::new(1, 6);
//! assert_eq!(&a + &b, Rational::new(1, 2));
//!
//! // No silent overflow: i64::MAX squared is exact.
//! let big = Rational::from(i64::MAX);
//! let sq = &big * &big;
//! assert_eq!(sq.to_string(), "85070591730234615847396907784232501249");
//! assert_eq!(&sq / &big, big);
//! ```

use std::cmp::Ordering;
use std::fmt;
use std::hash::{Hash, Hasher};
use std::ops::{Add, Div, Mul, Neg, Sub};
use std::str::FromStr;

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};

/// An exact rational number.
///
/// Small numerators and denominators live inline; larger ones are promoted
/// to [`BigRational`] automatically. Division by zero is the only failing
/// operation: the operators panic on it (like integer division), and
/// [`Rational::checked_div`] returns `None` instead.
#[derive(Clone)]
pub struct Rational(Repr);

#[derive(Clone)]
enum Repr {
    /// Reduced, `d > 0`.
    Small { n: i64, d: i64 },
    /// Reduced, and does not fit `Small`.
    Big(Box<BigRational>),
}

fn gcd_u128(mut a: u128, mut b: u128) -> u128 {
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

impl Rational {
    /// Zero.
    pub const ZERO: Rational = Rational(Repr::Small { n: 0, d: 1 });
    /// One.
    pub const ONE: Rational = Rational(Repr::Small { n: 1, d: 1 });

    /// The reduced fraction `n / d`.
    ///
    /// # Panics
    ///
    /// If `d == 0`.
    pub fn new(n: i64, d: i64) -> Rational {
        assert!(d != 0, "Rational::new: zero denominator");
        Self::from_i128(n as i128, d as i128)
    }

    /// The reduced fraction `n / d` from 128-bit parts (`d != 0`).
    fn from_i128(n: i128, d: i128) -> Rational {
        debug_assert!(d != 0);
        if n == 0 {
            return Rational::ZERO;
        }
        let neg = (n < 0) != (d < 0);
        let (un, ud) = (n.unsigned_abs(), d.unsigned_abs());
        let g = gcd_u128(un, ud);
        let (un, ud) = (un / g, ud / g);
        // i64::MIN (numerator 2^63 with a minus sign) fits too: every value
        // that fits must be stored inline, so that equality and hashing are
        // structural.
        let fits_n = un <= i64::MAX as u128 || (neg && un == 1u128 << 63);
        if fits_n && ud <= i64::MAX as u128 {
            let n = if neg {
                (-(un as i128)) as i64
            } else {
                un as i64
            };
            return Rational(Repr::Small { n, d: ud as i64 });
        }
        let mut bn = BigInt::from(un);
        if neg {
            bn = -bn;
        }
        Rational(Repr::Big(Box::new(BigRational::new_raw(
            bn,
            BigInt::from(ud),
        ))))
    }

    /// Converts a (reduced) big rational, demoting it when it fits.
    pub fn from_big(r: BigRational) -> Rational {
        let r = if r.denom().is_negative() {
            BigRational::new_raw(-r.numer().clone(), -r.denom().clone())
        } else {
            r
        };
        match (r.numer().to_i64(), r.denom().to_i64()) {
            (Some(n), Some(d)) => Rational(Repr::Small { n, d }),
            _ => Rational(Repr::Big(Box::new(r))),
        }
    }

    /// This number as a [`BigRational`].
    pub fn to_big(&self) -> BigRational {
        match &self.0 {
            Repr::Small { n, d } => BigRational::new_raw(BigInt::from(*n), BigInt::from(*d)),
            Repr::Big(b) => (**b).clone(),
        }
    }

    /// The integer `n`.
    pub fn from_integer(n: i64) -> Rational {
        Rational(Repr::Small { n, d: 1 })
    }

    /// Whether this is zero.
    pub fn is_zero(&self) -> bool {
        matches!(self.0, Repr::Small { n: 0, .. })
    }

    /// Whether this is one.
    pub fn is_one(&self) -> bool {
        matches!(self.0, Repr::Small { n: 1, d: 1 })
    }

    /// Whether this is an integer.
    pub fn is_integer(&self) -> bool {
        match &self.0 {
            Repr::Small { d, .. } => *d == 1,
            Repr::Big(b) => b.is_integer(),
        }
    }

    /// Whether this is strictly negative.
    pub fn is_negative(&self) -> bool {
        match &self.0 {
            Repr::Small { n, .. } => *n < 0,
            Repr::Big(b) => b.is_negative(),
        }
    }

    /// The absolute value.
    pub fn abs(&self) -> Rational {
        if self.is_negative() {
            -self
        } else {
            self.clone()
        }
    }

    /// The numerator (sign included) and the positive denominator, as big
    /// integers.
    pub fn parts(&self) -> (BigInt, BigInt) {
        match &self.0 {
            Repr::Small { n, d } => (BigInt::from(*n), BigInt::from(*d)),
            Repr::Big(b) => (b.numer().clone(), b.denom().clone()),
        }
    }

    /// The nearest `f64` (exact when representable).
    pub fn to_f64(&self) -> f64 {
        match &self.0 {
            Repr::Small { n, d } => {
                if *d == 1 {
                    *n as f64
                } else {
                    *n as f64 / *d as f64
                }
            }
            Repr::Big(b) => b.to_f64().unwrap_or(f64::NAN),
        }
    }

    /// `1 / self`, or `None` for zero.
    pub fn recip(&self) -> Option<Rational> {
        if self.is_zero() {
            return None;
        }
        Some(match &self.0 {
            Repr::Small { n, d } => Rational::from_i128(*d as i128, *n as i128),
            Repr::Big(b) => Rational::from_big(b.recip()),
        })
    }

    /// `self / rhs`, or `None` when `rhs` is zero.
    pub fn checked_div(&self, rhs: &Rational) -> Option<Rational> {
        rhs.recip().map(|r| self * &r)
    }

    /// `self^e` for an integer exponent (negative exponents invert; `None`
    /// for a negative power of zero).
    pub fn pow(&self, e: i32) -> Option<Rational> {
        let base = if e < 0 { self.recip()? } else { self.clone() };
        let mut e = e.unsigned_abs();
        let mut acc = Rational::ONE;
        let mut b = base;
        while e > 0 {
            if e & 1 == 1 {
                acc = &acc * &b;
            }
            e >>= 1;
            if e > 0 {
                b = &b * &b;
            }
        }
        Some(acc)
    }

    /// The least common multiple of the denominators of `values` (1 if
    /// empty).
    pub fn common_denominator<'a>(values: impl IntoIterator<Item = &'a Rational>) -> BigInt {
        values
            .into_iter()
            .fold(BigInt::one(), |acc, v| acc.lcm(&v.parts().1))
    }

    /// Whether the value is stored inline (small); exposed for tests of the
    /// promotion logic.
    pub fn is_small(&self) -> bool {
        matches!(self.0, Repr::Small { .. })
    }
}

impl Default for Rational {
    fn default() -> Self {
        Rational::ZERO
    }
}

impl From<i64> for Rational {
    fn from(n: i64) -> Self {
        Rational::from_integer(n)
    }
}

impl From<i32> for Rational {
    fn from(n: i32) -> Self {
        Rational::from_integer(n as i64)
    }
}

impl From<BigInt> for Rational {
    fn from(n: BigInt) -> Self {
        Rational::from_big(BigRational::from_integer(n))
    }
}

impl PartialEq for Rational {
    fn eq(&self, other: &Self) -> bool {
        match (&self.0, &other.0) {
            (Repr::Small { n: a, d: b }, Repr::Small { n: c, d: e }) => a == c && b == e,
            (Repr::Big(a), Repr::Big(b)) => a == b,
            _ => false,
        }
    }
}

impl Eq for Rational {}

impl Hash for Rational {
    fn hash<H: Hasher>(&self, state: &mut H) {
        match &self.0 {
            Repr::Small { n, d } => {
                0u8.hash(state);
                n.hash(state);
                d.hash(state);
            }
            Repr::Big(b) => {
                1u8.hash(state);
                b.hash(state);
            }
        }
    }
}

impl Ord for Rational {
    fn cmp(&self, other: &Self) -> Ordering {
        match (&self.0, &other.0) {
            (Repr::Small { n: a, d: b }, Repr::Small { n: c, d: e }) => {
                (*a as i128 * *e as i128).cmp(&(*c as i128 * *b as i128))
            }
            _ => self.to_big().cmp(&other.to_big()),
        }
    }
}

impl PartialOrd for Rational {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Add for &Rational {
    type Output = Rational;
    fn add(self, rhs: &Rational) -> Rational {
        match (&self.0, &rhs.0) {
            (Repr::Small { n: a, d: b }, Repr::Small { n: c, d: e }) => {
                if b == e {
                    Rational::from_i128(*a as i128 + *c as i128, *b as i128)
                } else {
                    let (a, b, c, e) = (*a as i128, *b as i128, *c as i128, *e as i128);
                    // |a e| + |c b| < 2^127: cannot overflow.
                    Rational::from_i128(a * e + c * b, b * e)
                }
            }
            _ => Rational::from_big(self.to_big() + rhs.to_big()),
        }
    }
}

impl Sub for &Rational {
    type Output = Rational;
    fn sub(self, rhs: &Rational) -> Rational {
        self + &(-rhs)
    }
}

impl Mul for &Rational {
    type Output = Rational;
    fn mul(self, rhs: &Rational) -> Rational {
        match (&self.0, &rhs.0) {
            (Repr::Small { n: a, d: b }, Repr::Small { n: c, d: e }) => {
                if *a == 0 || *c == 0 {
                    return Rational::ZERO;
                }
                Rational::from_i128(*a as i128 * *c as i128, *b as i128 * *e as i128)
            }
            _ => Rational::from_big(self.to_big() * rhs.to_big()),
        }
    }
}

impl Div for &Rational {
    type Output = Rational;
    /// # Panics
    ///
    /// On division by zero; use [`Rational::checked_div`] to avoid it.
    fn div(self, rhs: &Rational) -> Rational {
        self.checked_div(rhs)
            .expect("Rational division by zero (use checked_div)")
    }
}

impl Neg for &Rational {
    type Output = Rational;
    fn neg(self) -> Rational {
        match &self.0 {
            Repr::Small { n, d } => match n.checked_neg() {
                Some(m) => Rational(Repr::Small { n: m, d: *d }),
                None => Rational::from_i128(-(*n as i128), *d as i128),
            },
            Repr::Big(b) => Rational::from_big(-(**b).clone()),
        }
    }
}

impl Neg for Rational {
    type Output = Rational;
    fn neg(self) -> Rational {
        -&self
    }
}

macro_rules! forward_owned {
    ($($tr:ident $m:ident),*) => {$(
        impl $tr for Rational {
            type Output = Rational;
            fn $m(self, rhs: Rational) -> Rational { (&self).$m(&rhs) }
        }
        impl $tr<&Rational> for Rational {
            type Output = Rational;
            fn $m(self, rhs: &Rational) -> Rational { (&self).$m(rhs) }
        }
    )*};
}
forward_owned!(Add add, Sub sub, Mul mul, Div div);

impl std::iter::Sum for Rational {
    fn sum<I: Iterator<Item = Rational>>(iter: I) -> Rational {
        iter.fold(Rational::ZERO, |a, b| &a + &b)
    }
}

impl fmt::Display for Rational {
    /// `n` for integers, `n/d` otherwise (the expression syntax).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.0 {
            Repr::Small { n, d } => {
                if *d == 1 {
                    write!(f, "{n}")
                } else {
                    write!(f, "{n}/{d}")
                }
            }
            Repr::Big(b) => {
                if b.is_integer() {
                    write!(f, "{}", b.numer())
                } else {
                    write!(f, "{}/{}", b.numer(), b.denom())
                }
            }
        }
    }
}

impl fmt::Debug for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

/// The most digits of the numerator or the denominator of a rational that
/// [`Rational::from_str`] (and the expression syntax) reads: reading a
/// decimal number costs time quadratic in its length (a megabyte of digits
/// is a minute).
pub(crate) const MAX_NUMBER_DIGITS: usize = 10_000;

/// The error of [`Rational::from_str`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "'{}' is not a rational number (expected an integer or p/q with q != 0, of at most 10000 digits each)",
    crate::error::snippet(text, None)
)]
pub struct ParseRationalError {
    /// The text that failed to parse.
    pub text: String,
}

impl FromStr for Rational {
    type Err = ParseRationalError;
    /// Parses `n` or `p/q` (optional leading `-`, at most 10,000 digits
    /// each).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let err = || ParseRationalError {
            text: s.to_string(),
        };
        let t = s.trim();
        let (p, q) = match t.split_once('/') {
            Some((p, q)) => (p.trim(), q.trim()),
            None => (t, "1"),
        };
        if p.len().max(q.len()) > MAX_NUMBER_DIGITS + 1 {
            return Err(err());
        }
        let p: BigInt = p.parse().map_err(|_| err())?;
        let q: BigInt = q.parse().map_err(|_| err())?;
        if q.is_zero() {
            return Err(err());
        }
        Ok(Rational::from_big(BigRational::new(p, q)))
    }
}

impl Zero for Rational {
    fn zero() -> Self {
        Rational::ZERO
    }
    fn is_zero(&self) -> bool {
        Rational::is_zero(self)
    }
}

impl One for Rational {
    fn one() -> Self {
        Rational::ONE
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reduces_and_normalises_sign() {
        assert_eq!(Rational::new(2, -4), Rational::new(-1, 2));
        assert_eq!(Rational::new(0, -5), Rational::ZERO);
        assert_eq!(Rational::new(-3, -9).to_string(), "1/3");
    }

    #[test]
    fn promotes_and_demotes() {
        let m = Rational::from(i64::MIN);
        let n = -&m;
        assert!(!n.is_small());
        assert_eq!(&n + &m, Rational::ZERO);
        assert!((&n + &m).is_small());
        let back = &n - &Rational::ONE;
        assert_eq!(back, Rational::from(i64::MAX));
        assert!(back.is_small());
    }

    #[test]
    fn parse_errors_name_the_text() {
        let e = "1/0".parse::<Rational>().unwrap_err();
        assert!(e.to_string().contains("'1/0'"));
        assert!("x".parse::<Rational>().is_err());
        assert_eq!("-6/4".parse::<Rational>().unwrap(), Rational::new(-3, 2));
    }

    #[test]
    fn checked_division_and_powers() {
        assert!(Rational::ONE.checked_div(&Rational::ZERO).is_none());
        assert_eq!(Rational::new(2, 3).pow(-2), Some(Rational::new(9, 4)));
        assert_eq!(Rational::ZERO.pow(-1), None);
        assert_eq!(Rational::new(-1, 2).pow(3), Some(Rational::new(-1, 8)));
    }

    #[test]
    fn ordering_is_numeric() {
        let mut v = vec![
            Rational::new(1, 2),
            Rational::new(-7, 3),
            Rational::new(1, 3),
        ];
        v.sort();
        assert_eq!(
            v,
            vec![
                Rational::new(-7, 3),
                Rational::new(1, 3),
                Rational::new(1, 2)
            ]
        );
        let big = &Rational::from(i64::MAX) * &Rational::from(4);
        assert!(big > Rational::from(i64::MAX));
    }
}
