//! The expression syntax, in and out.
//!
//! ```text
//! expr    := term (("+" | "-") term)*
//! term    := unary (("*" | "/") unary)*
//! unary   := ("+" | "-") unary | power
//! power   := atom ("^" exponent)?         exponent: an integer (>= 0 for polynomials)
//! atom    := integer | name | func "(" expr ")" | "(" expr ")"
//! func    := "sin" | "cos" | "tan" | "sec" | "exp"
//! name    := [A-Za-z_][A-Za-z0-9_]*
//! ```
//!
//! A function's argument must be a rational multiple `q x` of one
//! variable: `sin(x)`, `exp(-v)`, `cos(3*th/2)`; `sin(k w)`, `cos(k w)`
//! are expanded over the base angle `w = x / d` (`q = k / d`), `exp(k w)
//! = exp(w)^k` (see [`crate::transcendental`]), `tan = sin / cos`, `sec =
//! 1 / cos`. Rational numbers are written `p/q` (a division of integers).
//! [`parse_poly`] allows division by non-zero constants only, since the
//! result must be a polynomial (and no `tan`, `sec`, negative powers);
//! [`parse_expr`] builds an [`Expr`] and allows division by any
//! expression that is not identically zero. `^` binds tighter than unary
//! minus (`-x^2 = -(x^2)`).
//! Whitespace is ignored. Errors carry the 1-based column of the offending
//! character and say what was expected there.
//!
//! # Examples
//!
//! ```
//! use lie_core::{Poly, ParseError};
//!
//! let p = Poly::parse("x1 - a*x2 + a*b + c").unwrap();
//! assert_eq!(p.to_string(), "a*b - a*x2 + c + x1");
//!
//! let err = Poly::parse("x + * y").unwrap_err();
//! assert_eq!(err.column, 5);
//! assert!(err.to_string().contains("column 5"));
//! ```

use crate::transcendental::{Atom, atom_of_multiple, parse_scaled_atom};
use crate::{Expr, Poly, Rational, Var};

/// A syntax error in an expression.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("column {column}: {message}, found {} in '{}'", crate::error::snippet(found, None), crate::error::snippet(text, Some(*column)))]
pub struct ParseError {
    /// The whole expression.
    pub text: String,
    /// The 1-based column (in characters) of the offending token.
    pub column: usize,
    /// What was there (`end of input` at the end).
    pub found: String,
    /// What was wrong or expected.
    pub message: String,
}

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Num(String),
    Name(String),
    Op(char),
    End,
}

struct Lexer {
    toks: Vec<(Tok, usize)>,
}

use crate::arith::MAX_NUMBER_DIGITS;

fn lex(text: &str) -> Result<Lexer, ParseError> {
    let chars: Vec<char> = text.chars().collect();
    let mut toks = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let col = i + 1;
        if c.is_whitespace() {
            i += 1;
        } else if c.is_ascii_digit() {
            let s = i;
            while i < chars.len() && chars[i].is_ascii_digit() {
                i += 1;
            }
            if i < chars.len() && (chars[i] == '.' || chars[i] == 'e' || chars[i] == 'E') {
                return Err(ParseError {
                    text: text.to_string(),
                    column: i + 1,
                    found: format!("'{}'", chars[i]),
                    message: "decimal numbers are not exact: write a rational p/q".into(),
                });
            }
            if i - s > MAX_NUMBER_DIGITS {
                return Err(ParseError {
                    text: text.to_string(),
                    column: col,
                    found: format!("a number of {} digits", i - s),
                    message: format!(
                        "numbers have at most {MAX_NUMBER_DIGITS} digits (reading longer ones costs time quadratic in their length)"
                    ),
                });
            }
            toks.push((Tok::Num(chars[s..i].iter().collect()), col));
        } else if c.is_ascii_alphabetic() || c == '_' {
            let s = i;
            while i < chars.len() && (chars[i].is_ascii_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            toks.push((Tok::Name(chars[s..i].iter().collect()), col));
        } else if "+-*/^()".contains(c) {
            toks.push((Tok::Op(c), col));
            i += 1;
        } else {
            return Err(ParseError {
                text: text.to_string(),
                column: col,
                found: format!("'{c}'"),
                message:
                    "unexpected character (expected a number, a name, + - * / ^ or parentheses)"
                        .into(),
            });
        }
    }
    toks.push((Tok::End, chars.len() + 1));
    Ok(Lexer { toks })
}

/// What the parser builds: polynomials ([`parse_poly`], division by
/// non-zero constants only) or expressions ([`parse_expr`]).
trait Value: Sized {
    const EXPRESSIONS: bool;
    fn constant(c: Rational) -> Self;
    fn from_poly(p: Poly) -> Self;
    fn add(&self, o: &Self) -> Self;
    fn sub(&self, o: &Self) -> Self;
    /// `self * o`, or the error when the product would be too large.
    fn checked_mul(&self, o: &Self) -> Result<Self, crate::Error>;
    /// Whether a sum is within the size limits.
    fn check_size(&self) -> Result<(), crate::Error>;
    fn neg(&self) -> Self;
    /// `self / o`, or the message of the error.
    fn div(&self, o: &Self) -> Result<Self, String>;
    /// `self^e`, or the message of the error.
    fn powi(&self, e: i32) -> Result<Self, String>;
    /// The polynomial, if this is one.
    fn poly(&self) -> Option<Poly>;
    /// Functions read beyond [`FUNCTIONS`] (numeric values only).
    const EXTRA_FUNCTIONS: &'static [&'static str] = &[];
    /// `name(arg)` for any argument, when the value evaluates functions
    /// itself (numeric values); `None`: the exact rules of [`Parser::function`].
    fn apply(_name: &str, _arg: &Self) -> Option<Self> {
        None
    }
    /// `self^e` for an exponent that is an expression in parentheses
    /// (fractional powers, numeric values only); `None`: not supported.
    fn powf(&self, _e: &Self) -> Option<Self> {
        None
    }
}

/// The ring operations of a [`Value`], by the type's own operators.
macro_rules! ring_ops {
    () => {
        fn add(&self, o: &Self) -> Self {
            self + o
        }
        fn sub(&self, o: &Self) -> Self {
            self - o
        }
        fn neg(&self) -> Self {
            -self
        }
    };
}

impl Value for Poly {
    const EXPRESSIONS: bool = false;
    fn constant(c: Rational) -> Self {
        Poly::constant(c)
    }
    fn from_poly(p: Poly) -> Self {
        p
    }
    ring_ops!();
    fn checked_mul(&self, o: &Self) -> Result<Self, crate::Error> {
        Poly::checked_mul(self, o)
    }
    fn check_size(&self) -> Result<(), crate::Error> {
        Ok(())
    }
    fn div(&self, d: &Self) -> Result<Self, String> {
        let c = d.as_constant().ok_or_else(|| {
            format!(
                "division by the non-constant '{d}' (a polynomial may only be divided by a non-zero number)"
            )
        })?;
        let inv = c.recip().ok_or_else(|| "division by zero".to_string())?;
        Ok(self.scale(&inv))
    }
    fn powi(&self, e: i32) -> Result<Self, String> {
        self.checked_pow(e.unsigned_abs())
            .map_err(|e| e.to_string())
    }
    fn poly(&self) -> Option<Poly> {
        Some(self.clone())
    }
}

impl Value for Expr {
    const EXPRESSIONS: bool = true;
    fn constant(c: Rational) -> Self {
        Expr::constant(c)
    }
    fn from_poly(p: Poly) -> Self {
        Expr::from_poly(p)
    }
    ring_ops!();
    fn checked_mul(&self, o: &Self) -> Result<Self, crate::Error> {
        Expr::checked_mul(self, o)
    }
    fn check_size(&self) -> Result<(), crate::Error> {
        Expr::check_size(self)
    }
    fn div(&self, d: &Self) -> Result<Self, String> {
        Expr::div(self, d)
            .map_err(|_| format!("division by an expression that is identically zero ('{d}' = 0)"))
    }
    fn powi(&self, e: i32) -> Result<Self, String> {
        Expr::powi(self, e).map_err(|e| match e {
            crate::Error::PolynomialSize { .. } => e.to_string(),
            _ => "a negative power of an expression that is identically zero".to_string(),
        })
    }
    fn poly(&self) -> Option<Poly> {
        self.as_poly().cloned()
    }
}

/// The functions of the expression syntax.
const FUNCTIONS: [&str; 5] = ["sin", "cos", "tan", "sec", "exp"];

struct Parser<'a> {
    text: &'a str,
    toks: Vec<(Tok, usize)>,
    pos: usize,
    allowed: Option<&'a [Var]>,
    /// Open parentheses and unary signs (bounded by [`MAX_NESTING`]).
    depth: usize,
}

/// The deepest nesting of parentheses and unary signs the parser follows
/// (recursive descent: deeper input is an error, not a stack overflow).
const MAX_NESTING: usize = 256;

fn describe(t: &Tok) -> String {
    match t {
        Tok::Num(s) => format!("number '{s}'"),
        Tok::Name(s) => format!("name '{s}'"),
        Tok::Op(c) => format!("'{c}'"),
        Tok::End => "end of input".into(),
    }
}

impl<'a> Parser<'a> {
    fn peek(&self) -> &Tok {
        &self.toks[self.pos].0
    }

    fn col(&self) -> usize {
        self.toks[self.pos].1
    }

    fn err_here(&self, message: impl Into<String>) -> ParseError {
        ParseError {
            text: self.text.to_string(),
            column: self.col(),
            found: describe(self.peek()),
            message: message.into(),
        }
    }

    fn err_at(&self, column: usize, found: String, message: impl Into<String>) -> ParseError {
        ParseError {
            text: self.text.to_string(),
            column,
            found,
            message: message.into(),
        }
    }

    fn bump(&mut self) -> Tok {
        let t = self.toks[self.pos].0.clone();
        if self.pos + 1 < self.toks.len() {
            self.pos += 1;
        }
        t
    }

    fn check_allowed(&self, v: Var) -> Result<(), ParseError> {
        if let Some(allowed) = self.allowed {
            if !allowed.contains(&v) {
                let names: Vec<&str> = allowed.iter().map(|v| v.name()).collect();
                return Err(self.err_here(format!(
                    "unknown name (expected one of: {})",
                    names.join(", ")
                )));
            }
        }
        Ok(())
    }

    fn expr<V: Value>(&mut self) -> Result<V, ParseError> {
        let mut acc: V = self.term()?;
        loop {
            match self.peek() {
                Tok::Op(op @ ('+' | '-')) => {
                    let op = *op;
                    let col = self.col();
                    self.bump();
                    let rhs: V = self.term()?;
                    acc = if op == '+' {
                        acc.add(&rhs)
                    } else {
                        acc.sub(&rhs)
                    };
                    acc.check_size()
                        .map_err(|e| self.err_at(col, format!("'{op}'"), e.to_string()))?;
                }
                _ => return Ok(acc),
            }
        }
    }

    fn term<V: Value>(&mut self) -> Result<V, ParseError> {
        let mut acc: V = self.unary()?;
        loop {
            match self.peek() {
                Tok::Op('*') => {
                    self.bump();
                    let col = self.col();
                    let found = describe(self.peek());
                    let rhs: V = self.unary()?;
                    acc = acc
                        .checked_mul(&rhs)
                        .map_err(|e| self.err_at(col, found, e.to_string()))?;
                }
                Tok::Op('/') => {
                    self.bump();
                    let col = self.col();
                    let found = describe(self.peek());
                    let d: V = self.unary()?;
                    acc = acc.div(&d).map_err(|m| self.err_at(col, found, m))?;
                }
                _ => return Ok(acc),
            }
        }
    }

    /// Enters one level of nesting, or the error at the current column.
    fn nest(&mut self) -> Result<(), ParseError> {
        self.depth += 1;
        if self.depth > MAX_NESTING {
            return Err(self.err_here(format!(
                "nesting deeper than {MAX_NESTING} levels (parentheses, signs or functions); simplify the expression"
            )));
        }
        Ok(())
    }

    /// `f()` one level deeper (see [`Parser::nest`]).
    fn nested<T>(
        &mut self,
        f: impl FnOnce(&mut Self) -> Result<T, ParseError>,
    ) -> Result<T, ParseError> {
        self.nest()?;
        let out = f(self);
        self.depth -= 1;
        out
    }

    fn unary<V: Value>(&mut self) -> Result<V, ParseError> {
        if matches!(self.peek(), Tok::Op('-' | '+')) {
            return self.nested(Self::signed);
        }
        self.power()
    }

    fn signed<V: Value>(&mut self) -> Result<V, ParseError> {
        match self.peek() {
            Tok::Op('-') => {
                self.bump();
                Ok(self.unary::<V>()?.neg())
            }
            Tok::Op('+') => {
                self.bump();
                self.unary()
            }
            _ => self.power(),
        }
    }

    fn power<V: Value>(&mut self) -> Result<V, ParseError> {
        let base: V = self.atom()?;
        if let Tok::Op('^') = self.peek() {
            let col = self.col();
            self.bump();
            let neg = V::EXPRESSIONS && self.peek() == &Tok::Op('-');
            if neg {
                self.bump();
            }
            if self.peek() == &Tok::Op('(') {
                let ecol = self.col();
                let e: V = self.atom()?;
                let e = if neg { e.neg() } else { e };
                return base.powf(&e).ok_or_else(|| {
                    self.err_at(
                        ecol,
                        "'('".into(),
                        "expected an integer exponent after '^' (fractional powers are read only where values are numeric, as in a lie_form inverse)",
                    )
                });
            }
            match self.peek().clone() {
                Tok::Num(s) => {
                    let e: i32 = s
                        .parse()
                        .ok()
                        .filter(|&e| e <= 1000)
                        .ok_or_else(|| self.err_here("exponent too large (at most 1000)"))?;
                    self.bump();
                    if let Tok::Op('^') = self.peek() {
                        return Err(self
                            .err_here("ambiguous repeated power: write (a^b)^c with parentheses"));
                    }
                    base.powi(if neg { -e } else { e })
                        .map_err(|m| self.err_at(col, "'^'".into(), m))
                }
                _ if V::EXPRESSIONS => Err(self.err_here("expected an integer exponent after '^'")),
                _ => Err(self.err_here("expected a non-negative integer exponent after '^'")),
            }
        } else {
            Ok(base)
        }
    }

    /// `f(q*x)` for a function name `f`, the '(' next.
    fn function<V: Value>(&mut self, name: &str) -> Result<V, ParseError> {
        self.bump();
        self.bump();
        let col = self.col();
        let found = describe(self.peek());
        let arg: V = self.nested(Self::expr)?;
        if let Some(v) = V::apply(name, &arg) {
            if self.peek() != &Tok::Op(')') {
                return Err(self.err_here(format!("expected ')' to close {name}(...)")));
            }
            self.bump();
            return Ok(v);
        }
        let linear = arg.poly().and_then(|p| {
            let vars = p.variables();
            let [x] = vars.as_slice() else { return None };
            if parse_scaled_atom(*x).is_some() {
                return None;
            }
            let q = p.linear_coefficients(&[*x]).ok()?.pop()?;
            Some((*x, q))
        });
        let Some((x, q)) = linear else {
            let shown = arg
                .poly()
                .map_or_else(|| "a quotient".to_string(), |p| format!("'{p}'"));
            return Err(self.err_at(
                col,
                found,
                format!(
                    "{name}(...) takes a variable or a rational multiple of one (e.g. {name}(x), {name}(-x/2)); the argument {shown} is not linear in one variable"
                ),
            ));
        };
        if self.peek() != &Tok::Op(')') {
            return Err(self.err_here(format!("expected ')' to close {name}(...)")));
        }
        self.bump();
        let (k, d) = q.parts();
        let d: u32 = d.try_into().ok().filter(|&d| d <= 1000).ok_or_else(|| {
            self.err_at(
                col,
                "the argument".into(),
                "the angle's denominator is too large (at most 1000)",
            )
        })?;
        let k: i64 = k
            .try_into()
            .ok()
            .filter(|k: &i64| k.abs() <= 1000)
            .ok_or_else(|| {
                self.err_at(
                    col,
                    "the argument".into(),
                    "the angle's multiple is too large (at most 1000)",
                )
            })?;
        let at = |kind| V::from_poly(atom_of_multiple(kind, x, d, k));
        let zero_den = |m: String| self.err_at(col, found.clone(), m);
        match name {
            "sin" => Ok(at(Atom::Sin)),
            "cos" => Ok(at(Atom::Cos)),
            "exp" => Ok(at(Atom::Exp)),
            "tan" | "sec" if !V::EXPRESSIONS => Err(self.err_at(
                col - name.len() - 1,
                format!("name '{name}'"),
                format!("{name}(...) is not a polynomial (it is a quotient by cos)"),
            )),
            "tan" => at(Atom::Sin).div(&at(Atom::Cos)).map_err(zero_den),
            _ => V::constant(Rational::ONE)
                .div(&at(Atom::Cos))
                .map_err(zero_den),
        }
    }

    fn atom<V: Value>(&mut self) -> Result<V, ParseError> {
        match self.peek().clone() {
            Tok::Num(s) => {
                let c: Rational = s.parse().map_err(|_| self.err_here("bad number"))?;
                self.bump();
                Ok(V::constant(c))
            }
            Tok::Name(s) if self.toks[self.pos + 1].0 == Tok::Op('(') => {
                if !FUNCTIONS.contains(&s.as_str()) && !V::EXTRA_FUNCTIONS.contains(&s.as_str()) {
                    let all: Vec<&str> = FUNCTIONS
                        .iter()
                        .chain(V::EXTRA_FUNCTIONS)
                        .copied()
                        .collect();
                    return Err(self.err_here(format!(
                        "unknown function '{s}' (the functions are {})",
                        all.join(", ")
                    )));
                }
                self.function(&s)
            }
            Tok::Name(s) => {
                let v = Var::new(&s);
                self.check_allowed(v)?;
                self.bump();
                Ok(V::from_poly(Poly::var(v)))
            }
            Tok::Op('(') => {
                let inner: V = self.nested(|p| {
                    p.bump();
                    p.expr()
                })?;
                match self.peek() {
                    Tok::Op(')') => {
                        self.bump();
                        Ok(inner)
                    }
                    _ => Err(self.err_here("expected ')' to close the parenthesis")),
                }
            }
            _ => Err(self.err_here("expected a number, a name or '('")),
        }
    }
}

fn parse_value<V: Value>(text: &str, allowed: Option<&[Var]>) -> Result<V, ParseError> {
    let lexer = lex(text)?;
    let mut p = Parser {
        text,
        toks: lexer.toks,
        pos: 0,
        allowed,
        depth: 0,
    };
    if p.peek() == &Tok::End {
        return Err(p.err_here("empty expression (expected a number, a name or '(')"));
    }
    let out: V = p.expr()?;
    match p.peek() {
        Tok::End => Ok(out),
        Tok::Op(')') => Err(p.err_here("unmatched ')'")),
        _ => Err(p.err_here("expected an operator (+ - * / ^) or the end")),
    }
}

/// Parses a polynomial; when `allowed` is given, every name must be one of
/// those variables (the error names the column of the first that is not).
///
/// # Errors
///
/// A [`ParseError`] with the column of the offending token.
pub fn parse_poly(text: &str, allowed: Option<&[Var]>) -> Result<Poly, ParseError> {
    parse_value(text, allowed)
}

/// Parses an elementary-function expression ([`Expr`]): the polynomial
/// syntax plus division by any expression that is not identically zero,
/// negative integer powers, and `tan`, `sec`; when `allowed` is given,
/// every name must be one of those variables.
///
/// # Errors
///
/// A [`ParseError`] with the column: an unknown function, a function of
/// an argument that is not a rational multiple of one variable, a
/// division by (or negative power of) an expression that is identically
/// zero.
///
/// # Examples
///
/// ```
/// use lie_core::{parse_expr, Var};
///
/// let th = [Var::new("th")];
/// let e = parse_expr("tan(th)^2 + 1", Some(&th)).unwrap();
/// assert_eq!(e, parse_expr("sec(th)^2", None).unwrap());
/// let err = parse_expr("log(th)", Some(&th)).unwrap_err();
/// assert_eq!(err.column, 1);
/// let err = parse_expr("sin(th^2)", Some(&th)).unwrap_err();
/// assert_eq!(err.column, 5);
/// let err = parse_expr("1/(sin(th)^2 + cos(th)^2 - 1)", Some(&th)).unwrap_err();
/// assert_eq!(err.column, 3);
/// ```
pub fn parse_expr(text: &str, allowed: Option<&[Var]>) -> Result<Expr, ParseError> {
    parse_value(text, allowed)
}

/// A numeric expression: the expression syntax plus `atan`, `sqrt`
/// and fractional powers `a^(p/q)` of any argument, for evaluation in
/// `f64` only (no canonical form, no zero test). A `lie_form`'s inverse
/// change of coordinates is one ([`parse_numeric`]).
///
/// # Examples
///
/// ```
/// use lie_core::{Var, parse_numeric};
///
/// let z = [Var::new("z2"), Var::new("z3")];
/// let phi = parse_numeric("atan(z2/(1 + z3^2)^(3/2))", Some(&z)).unwrap();
/// let v = phi.eval(&z, &[0.5, 0.0]);
/// assert!((v - 0.5f64.atan()).abs() < 1e-15);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct NumericExpr(Node);

#[derive(Clone, Debug, PartialEq)]
enum Node {
    Const(f64),
    Poly(Poly),
    /// Input `i` of a [`CompiledNumeric`].
    Input(usize),
    Neg(Box<Node>),
    Bin(char, Box<Node>, Box<Node>),
    Powi(Box<Node>, i32),
    Func(&'static str, Box<Node>),
}

impl Node {
    /// The number of nodes of the tree.
    fn size(&self) -> usize {
        match self {
            Node::Const(_) | Node::Poly(_) | Node::Input(_) => 1,
            Node::Neg(a) | Node::Powi(a, _) | Node::Func(_, a) => 1 + a.size(),
            Node::Bin(_, l, r) => 1 + l.size() + r.size(),
        }
    }

    /// The value, with `poly` the value of a polynomial leaf and `x` the
    /// inputs.
    fn eval(&self, x: &[f64], poly: &dyn Fn(&Poly) -> f64) -> f64 {
        match self {
            Node::Const(c) => *c,
            Node::Poly(p) => poly(p),
            Node::Input(i) => x[*i],
            Node::Neg(a) => -a.eval(x, poly),
            Node::Bin(op, a, b) => {
                let (a, b) = (a.eval(x, poly), b.eval(x, poly));
                match op {
                    '+' => a + b,
                    '-' => a - b,
                    '*' => a * b,
                    '/' => a / b,
                    _ => a.powf(b),
                }
            }
            Node::Powi(a, e) => a.eval(x, poly).powi(*e),
            Node::Func(f, a) => {
                let a = a.eval(x, poly);
                match *f {
                    "sin" => a.sin(),
                    "cos" => a.cos(),
                    "tan" => a.tan(),
                    "sec" => a.cos().recip(),
                    "exp" => a.exp(),
                    "atan" => a.atan(),
                    _ => a.sqrt(),
                }
            }
        }
    }

    /// The same tree with every polynomial leaf written out over
    /// `resolve` (the node of a variable).
    fn resolve(&self, resolve: &dyn Fn(Var) -> Option<Node>) -> Result<Node, Var> {
        let b = |a: &Node| a.resolve(resolve).map(Box::new);
        Ok(match self {
            Node::Const(_) | Node::Input(_) => self.clone(),
            Node::Poly(p) => poly_node(p, &|v| resolve(v).ok_or(v))?,
            Node::Neg(a) => Node::Neg(b(a)?),
            Node::Bin(op, l, r) => Node::Bin(*op, b(l)?, b(r)?),
            Node::Powi(a, e) => Node::Powi(b(a)?, *e),
            Node::Func(f, a) => Node::Func(f, b(a)?),
        })
    }
}

/// `p` as a tree: the sum of its terms `c * prod v^e`, each variable the
/// node `leaf(v)`. The sum is a balanced tree (depth `log2` of the number
/// of terms), so that evaluating a derived polynomial of many terms never
/// recurses deeply.
fn poly_node(p: &Poly, leaf: &dyn Fn(Var) -> Result<Node, Var>) -> Result<Node, Var> {
    let mut terms: Vec<Node> = Vec::new();
    for (m, c) in p.sorted_terms() {
        let mut term: Option<Node> = (!c.is_one() || m.is_one()).then(|| Node::Const(c.to_f64()));
        for &(v, e) in m.pairs() {
            let f = leaf(v)?;
            let f = if e == 1 {
                f
            } else {
                Node::Powi(Box::new(f), e as i32)
            };
            term = Some(match term {
                None => f,
                Some(t) => Node::Bin('*', Box::new(t), Box::new(f)),
            });
        }
        terms.push(term.unwrap_or(Node::Const(1.0)));
    }
    while terms.len() > 1 {
        let mut next = Vec::with_capacity(terms.len().div_ceil(2));
        let mut it = terms.into_iter();
        while let Some(a) = it.next() {
            next.push(match it.next() {
                Some(b) => Node::Bin('+', Box::new(a), Box::new(b)),
                None => a,
            });
        }
        terms = next;
    }
    Ok(terms.pop().unwrap_or(Node::Const(0.0)))
}

/// `p` with `cos(w)^2 = 1 - sin(w)^2` for the atoms `(s, c)` of one base
/// angle, where that gives fewer terms (the other reduction of
/// `sin^2 + cos^2 = 1`: no power of `cos(w)` above one).
fn fewer_terms(p: &Poly, s: Var, c: Var) -> Poly {
    let one_minus_s2 = &Poly::one() - &Poly::var(s).pow(2);
    let mut out = Poly::zero();
    for (m, k) in p.terms() {
        let e = m.exponent(c);
        let rest = m
            .shift(c, -((e - e % 2) as i32))
            .unwrap_or_else(|| m.clone());
        let t = Poly::term(k.clone(), rest);
        out = &out + &(&t * &one_minus_s2.pow(e / 2));
    }
    if out.n_terms() < p.n_terms() {
        out
    } else {
        p.clone()
    }
}

/// `p` for evaluation: for each base angle `w` (atoms `s = sin(w)`, `c =
/// cos(w)`), every exact factor `c^2 - 1` taken out as `-s^2`, the rest in
/// the form with fewer terms ([`fewer_terms`]).
fn evaluation_form(p: &Poly) -> Poly {
    let mut p = p.clone();
    for c in p.variables() {
        let Some((Atom::Cos, x, d)) = parse_scaled_atom(c) else {
            continue;
        };
        let s = crate::transcendental::scaled_atom(Atom::Sin, x, d);
        let c2_minus_1 = &Poly::var(c).pow(2) - &Poly::one();
        let mut k = 0;
        while let Some(q) = (p.degree_in(c) >= 2)
            .then(|| super::expr::div_exact(&p, &c2_minus_1))
            .flatten()
        {
            p = q;
            k += 1;
        }
        // What is left of `1 - cos(w)`, which cancels near `w = 0`, is
        // taken out as `2 sin(w/2)^2` (when `2d` has a name).
        let mut j = 0;
        let half = d
            .checked_mul(2)
            .map(|d2| crate::transcendental::scaled_atom(Atom::Sin, x, d2));
        if half.is_some() {
            let c_minus_1 = &Poly::var(c) - &Poly::one();
            while let Some(q) = (p.degree_in(c) >= 1)
                .then(|| super::expr::div_exact(&p, &c_minus_1))
                .flatten()
            {
                p = q;
                j += 1;
            }
        }
        let minus_s2 = -&Poly::var(s).pow(2);
        p = &fewer_terms(&p, s, c) * &minus_s2.pow(k);
        if let Some(h) = half {
            let h2 = Poly::var(h).pow(2);
            let minus_2h2 = -&(&h2 + &h2);
            p = &p * &minus_2h2.pow(j);
        }
    }
    p
}

impl NumericExpr {
    /// The most nodes a parsed numeric expression may have (each `+`, `*`,
    /// function, power or leaf is a node); a longer text is a
    /// [`ParseError`] naming the limit. It keeps parsing and evaluation
    /// (which recurses through the tree) within milliseconds and a small
    /// stack.
    pub const MAX_NODES: usize = 4096;

    /// The value at `values` of the variables `vars` (a variable not in
    /// `vars` is NaN).
    pub fn eval(&self, vars: &[Var], values: &[f64]) -> f64 {
        self.0.eval(&[], &|p: &Poly| {
            p.eval_with(|v| {
                vars.iter()
                    .position(|w| *w == v)
                    .map_or(f64::NAN, |i| values[i])
            })
        })
    }

    /// An exact expression ([`Expr`], `N / prod f^k`) in a form for
    /// evaluation: the canonical numerator keeps at most one power of
    /// each `sin`, and a difference such as `3 cos(p)^2 - 3` cancels in
    /// `f64` where `cos(p)` is near one. Each polynomial (the numerator
    /// and each denominator factor) is instead written, for each base
    /// angle `w`, with every exact factor `cos(w)^2 - 1` taken out as
    /// `-sin(w)^2` (`3 cos(p)^2 - 3 = -3 sin(p)^2`, found by exact
    /// division), every exact factor `cos(w) - 1` left as `-2 sin(w/2)^2`,
    /// and the rest with `cos(w)^2 = 1 - sin(w)^2` wherever that
    /// gives fewer terms; the atoms are evaluated as `sin(x/d)`,
    /// `cos(x/d)`, `exp(±x/d)`.
    ///
    /// # Examples
    ///
    /// ```
    /// use lie_core::{Expr, NumericExpr, Var};
    ///
    /// // Canonically 3 - 3 cos(p)^2, which is 0 in f64 at p = 1e-9.
    /// let e = Expr::parse("3*sin(p)^2").unwrap();
    /// let p = [Var::new("p")];
    /// assert_eq!(e.eval_f64(&p, &[1e-9]).unwrap(), 0.0);
    /// let exact = 3.0 * 1e-9f64.sin().powi(2);
    /// let n = NumericExpr::from_expr(&e);
    /// assert!((n.eval(&p, &[1e-9]) - exact).abs() <= 1e-15 * exact);
    /// ```
    pub fn from_expr(e: &Expr) -> NumericExpr {
        let leaf = |v: Var| -> Result<Node, Var> {
            let x = |x: Var| Box::new(Node::Poly(Poly::var(x)));
            Ok(match parse_scaled_atom(v) {
                None => Node::Poly(Poly::var(v)),
                Some((kind, x0, d)) => {
                    let w = if d == 1 {
                        x(x0)
                    } else {
                        Box::new(Node::Bin('/', x(x0), Box::new(Node::Const(f64::from(d)))))
                    };
                    match kind {
                        Atom::Sin => Node::Func("sin", w),
                        Atom::Cos => Node::Func("cos", w),
                        Atom::Exp => Node::Func("exp", w),
                        Atom::ExpNeg => Node::Func("exp", Box::new(Node::Neg(w))),
                    }
                }
            })
        };
        let tree = |p: &Poly| match poly_node(&evaluation_form(p), &leaf) {
            Ok(n) => n,
            Err(_) => unreachable!("every leaf has a node"),
        };
        let mut out = tree(e.numerator());
        for (f, k) in e.denominator_factors() {
            let f = tree(f);
            let f = if *k == 1 {
                f
            } else {
                Node::Powi(Box::new(f), *k as i32)
            };
            out = Node::Bin('/', Box::new(out), Box::new(f));
        }
        NumericExpr(out)
    }
}

impl std::fmt::Display for NumericExpr {
    /// Fully parenthesized, for messages (constants are printed as
    /// decimals, which the syntax does not read).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        fn go(n: &Node, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            match n {
                Node::Const(c) => write!(f, "{c}"),
                Node::Poly(p) => write!(f, "({p})"),
                Node::Input(i) => write!(f, "input{i}"),
                Node::Neg(a) => {
                    write!(f, "-(")?;
                    go(a, f)?;
                    write!(f, ")")
                }
                Node::Bin(op, a, b) => {
                    write!(f, "(")?;
                    go(a, f)?;
                    write!(f, " {op} ")?;
                    if *op == '^' {
                        write!(f, "(")?;
                    }
                    go(b, f)?;
                    if *op == '^' {
                        write!(f, ")")?;
                    }
                    write!(f, ")")
                }
                Node::Powi(a, e) => {
                    write!(f, "(")?;
                    go(a, f)?;
                    write!(f, ")^{e}")
                }
                Node::Func(name, a) => {
                    write!(f, "{name}(")?;
                    go(a, f)?;
                    write!(f, ")")
                }
            }
        }
        go(&self.0, f)
    }
}

/// Numeric expressions ([`NumericExpr`]) in variables `x_1..x_n`, with
/// named constants, compiled once for `f64` evaluation: every variable is
/// resolved to its input position or its constant when compiled, and an
/// evaluation walks the trees as written (no string work, no lookup).
///
/// This is how a spec's expressions are evaluated: the fields,
/// coordinates and feedback as written ([`crate::SystemSpec::written_fields`]),
/// the inverse, and the derived ones in their evaluation form
/// ([`NumericExpr::from_expr`]).
///
/// # Examples
///
/// ```
/// use lie_core::{CompiledNumeric, Var, parse_numeric};
///
/// let (x, l) = (Var::new("x"), Var::new("l"));
/// let e = [parse_numeric("atan(x)/l", None).unwrap(), parse_numeric("x^(1/2)", None).unwrap()];
/// let c = CompiledNumeric::new(&e, &[x], &[(l, 2.0)]).unwrap();
/// assert_eq!(c.eval(&[4.0]), vec![4f64.atan() / 2.0, 2.0]);
/// assert!(CompiledNumeric::new(&e, &[x], &[]).is_err());
/// ```
#[derive(Clone, Debug)]
pub struct CompiledNumeric {
    outputs: Vec<Node>,
}

impl CompiledNumeric {
    /// Compiles `exprs` over the inputs `vars` (in that order), each
    /// variable of `constants` replaced by its value.
    ///
    /// # Errors
    ///
    /// [`crate::Error::MissingVariable`] if an expression uses a variable
    /// that is neither an input nor a constant.
    pub fn new(
        exprs: &[NumericExpr],
        vars: &[Var],
        constants: &[(Var, f64)],
    ) -> Result<CompiledNumeric, crate::Error> {
        let resolve = |v: Var| {
            vars.iter()
                .position(|w| *w == v)
                .map(Node::Input)
                .or_else(|| {
                    constants
                        .iter()
                        .find(|(w, _)| *w == v)
                        .map(|(_, c)| Node::Const(*c))
                })
        };
        let outputs = exprs
            .iter()
            .map(|e| {
                e.0.resolve(&resolve)
                    .map_err(|v| crate::Error::MissingVariable {
                        name: v.name().to_string(),
                        expression: e.to_string(),
                    })
            })
            .collect::<Result<_, _>>()?;
        Ok(CompiledNumeric { outputs })
    }

    /// The number of outputs.
    pub fn n_outputs(&self) -> usize {
        self.outputs.len()
    }

    /// Evaluates at `x` into `out`.
    ///
    /// # Panics
    ///
    /// If `x` is shorter than the inputs or `out` than the outputs.
    pub fn eval_into(&self, x: &[f64], out: &mut [f64]) {
        assert!(
            out.len() >= self.outputs.len(),
            "{} outputs into a buffer of {}",
            self.outputs.len(),
            out.len()
        );
        let no_poly = |_: &Poly| f64::NAN;
        for (o, n) in out.iter_mut().zip(&self.outputs) {
            *o = n.eval(x, &no_poly);
        }
    }

    /// Evaluates at `x` (allocating).
    pub fn eval(&self, x: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.outputs.len()];
        self.eval_into(x, &mut out);
        out
    }
}

fn bin(op: char, a: &NumericExpr, b: &NumericExpr) -> NumericExpr {
    NumericExpr(Node::Bin(op, Box::new(a.0.clone()), Box::new(b.0.clone())))
}

impl Value for NumericExpr {
    const EXPRESSIONS: bool = true;
    const EXTRA_FUNCTIONS: &'static [&'static str] = &["atan", "sqrt"];
    fn constant(c: Rational) -> Self {
        NumericExpr(Node::Const(c.to_f64()))
    }
    fn from_poly(p: Poly) -> Self {
        NumericExpr(Node::Poly(p))
    }
    fn add(&self, o: &Self) -> Self {
        bin('+', self, o)
    }
    fn sub(&self, o: &Self) -> Self {
        bin('-', self, o)
    }
    fn checked_mul(&self, o: &Self) -> Result<Self, crate::Error> {
        let p = bin('*', self, o);
        p.check_size()?;
        Ok(p)
    }
    fn check_size(&self) -> Result<(), crate::Error> {
        let n = self.0.size();
        if n > NumericExpr::MAX_NODES {
            return Err(crate::Error::PolynomialSize {
                what: "expression nodes",
                requested: n as u64,
                limit: NumericExpr::MAX_NODES as u64,
            });
        }
        Ok(())
    }
    fn neg(&self) -> Self {
        NumericExpr(Node::Neg(Box::new(self.0.clone())))
    }
    fn div(&self, o: &Self) -> Result<Self, String> {
        let q = bin('/', self, o);
        q.check_size().map_err(|e| e.to_string())?;
        Ok(q)
    }
    fn powi(&self, e: i32) -> Result<Self, String> {
        Ok(NumericExpr(Node::Powi(Box::new(self.0.clone()), e)))
    }
    fn poly(&self) -> Option<Poly> {
        None
    }
    fn apply(name: &str, arg: &Self) -> Option<Self> {
        let f = FUNCTIONS
            .iter()
            .chain(Self::EXTRA_FUNCTIONS)
            .find(|f| **f == name)?;
        Some(NumericExpr(Node::Func(f, Box::new(arg.0.clone()))))
    }
    fn powf(&self, e: &Self) -> Option<Self> {
        Some(bin('^', self, e))
    }
}

/// Parses a [`NumericExpr`]: the expression syntax with `atan`, `sqrt`
/// and fractional powers `a^(p/q)`, every function of any argument; when
/// `allowed` is given, every name must be one of those variables.
///
/// # Errors
///
/// A [`ParseError`] with the column of the offending token.
pub fn parse_numeric(text: &str, allowed: Option<&[Var]>) -> Result<NumericExpr, ParseError> {
    parse_value(text, allowed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn precedence_and_associativity() {
        let p = |s: &str| parse_poly(s, None).unwrap();
        assert_eq!(p("-x^2"), -p("x*x"));
        assert_eq!(p("1/2*x"), p("x/2"));
        assert_eq!(p("2 - 3 - 4"), p("-5"));
        assert_eq!(p("12/3/2"), p("2"));
        assert_eq!(p("(x+y)^2"), p("x^2 + 2*x*y + y^2"));
        assert_eq!(p("x^0"), p("1"));
        assert_eq!(p("--x"), p("x"));
    }

    #[test]
    fn long_numeric_expressions_are_refused_at_their_node_limit() {
        let x = [Var::new("x")];
        // Just under: 1000 terms (about 2000 nodes) parse and evaluate.
        let ok = vec!["x"; 1000].join("+");
        let e = parse_numeric(&ok, Some(&x)).unwrap();
        assert_eq!(e.eval(&x, &[0.5]), 500.0);
        // Just over, and far over: an error at a column, quickly, not a
        // quadratic parse or a deep recursion.
        for n in [NumericExpr::MAX_NODES, 200_000] {
            let long = vec!["x"; n].join("*");
            let err = parse_numeric(&long, Some(&x)).unwrap_err();
            assert!(err.to_string().contains("expression nodes"), "{err}");
        }
    }

    #[test]
    fn errors_carry_columns() {
        let cases = [
            ("x +", 4, "expected a number"),
            ("(x + 1", 7, "')'"),
            ("x + 1)", 6, "unmatched"),
            ("x / y", 5, "non-constant"),
            ("x / (1 - 1)", 5, "division by zero"),
            ("2x", 2, "expected an operator"),
            ("x ^ y", 5, "exponent"),
            ("x ^ -1", 5, "exponent"),
            ("x $ 1", 3, "unexpected character"),
            ("0.5*x", 2, "decimal"),
            ("", 1, "empty"),
            ("x^2^3", 4, "ambiguous"),
            ("sin(x + 1)", 5, "takes a variable"),
            ("exp(2)", 5, "takes a variable"),
            ("sin(x*y)", 5, "not linear"),
            ("log(x)", 1, "unknown function"),
            ("tan(x)", 1, "not a polynomial"),
        ];
        for (text, col, msg) in cases {
            let e = parse_poly(text, None).unwrap_err();
            assert_eq!(e.column, col, "{text}: {e}");
            assert!(e.to_string().contains(msg), "{text}: {e}");
        }
    }

    #[test]
    fn numeric_expressions() {
        let v = [Var::new("a"), Var::new("b")];
        let n = |s: &str| parse_numeric(s, Some(&v)).unwrap().eval(&v, &[0.25, 4.0]);
        assert!((n("atan(a) + sqrt(b)") - (0.25f64.atan() + 2.0)).abs() < 1e-15);
        assert!((n("b^(3/2)") - 8.0).abs() < 1e-14);
        assert!((n("b^-(1/2)") - 0.5).abs() < 1e-15);
        assert!(
            (n("sin(a*b) + tan(a) + sec(a) + exp(-b) - 1/b^2")
                - (1f64.sin() + 0.25f64.tan() + 1.0 / 0.25f64.cos() + (-4f64).exp() - 1.0 / 16.0))
                .abs()
                < 1e-14
        );
        let e = parse_numeric("log(a)", Some(&v)).unwrap_err();
        assert!(e.message.contains("atan, sqrt"), "{e}");
        let e = parse_numeric("a + c", Some(&v)).unwrap_err();
        assert_eq!(e.column, 5);
        // Exact expressions still refuse fractional powers and atan.
        let e = parse_expr("a^(1/2)", None).unwrap_err();
        assert!(e.message.contains("fractional"), "{e}");
        assert!(parse_expr("atan(a)", None).is_err());
    }

    #[test]
    fn restricted_names() {
        let vars = [Var::new("x1"), Var::new("x2")];
        assert!(parse_poly("x1*x2", Some(&vars)).is_ok());
        let e = parse_poly("x1 + theta", Some(&vars)).unwrap_err();
        assert_eq!(e.column, 6);
        assert!(e.to_string().contains("x1, x2"), "{e}");
    }
}
