//! The expression syntax, in and out.
//!
//! ```text
//! expr    := term (("+" | "-") term)*
//! term    := unary (("*" | "/") unary)*
//! unary   := ("+" | "-") unary | power
//! power   := atom ("^" exponent)?         exponent: a non-negative integer
//! atom    := integer | name | "(" expr ")"
//! name    := [A-Za-z_][A-Za-z0-9_]*
//! ```
//!
//! `exp`, `sin` and `cos` of a name or of its negative are atoms (see
//! [`crate::transcendental`]): `exp(v)`, `exp(-v)`, `sin(-v) = -sin(v)`.
//! Rational numbers are written `p/q` (a division of integers); division is
//! allowed by non-zero constants only, since the result must be a
//! polynomial. `^` binds tighter than unary minus (`-x^2 = -(x^2)`).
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

use crate::Poly;
use crate::Rational;
use crate::Var;

/// A syntax error in an expression.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("column {column}: {message}, found {found} in '{text}'")]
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

    fn bump(&mut self) -> Tok {
        let t = self.toks[self.pos].0.clone();
        if self.pos + 1 < self.toks.len() {
            self.pos += 1;
        }
        t
    }

    fn expr(&mut self) -> Result<Poly, ParseError> {
        let mut acc = self.term()?;
        loop {
            match self.peek() {
                Tok::Op('+') => {
                    self.bump();
                    acc = &acc + &self.term()?;
                }
                Tok::Op('-') => {
                    self.bump();
                    acc = &acc - &self.term()?;
                }
                _ => return Ok(acc),
            }
        }
    }

    fn term(&mut self) -> Result<Poly, ParseError> {
        let mut acc = self.unary()?;
        loop {
            match self.peek() {
                Tok::Op('*') => {
                    self.bump();
                    let col = self.col();
                    let rhs = self.unary()?;
                    acc = acc.checked_mul(&rhs).map_err(|e| self.err_at(col, e))?;
                }
                Tok::Op('/') => {
                    self.bump();
                    let col = self.col();
                    let found = describe(self.peek());
                    let d = self.unary()?;
                    let c = d.as_constant().ok_or_else(|| ParseError {
                        text: self.text.to_string(),
                        column: col,
                        found: found.clone(),
                        message: format!(
                            "division by the non-constant '{d}' (a polynomial may only be divided by a non-zero number)"
                        ),
                    })?;
                    let inv = c.recip().ok_or_else(|| ParseError {
                        text: self.text.to_string(),
                        column: col,
                        found,
                        message: "division by zero".into(),
                    })?;
                    acc = acc.scale(&inv);
                }
                _ => return Ok(acc),
            }
        }
    }

    fn err_at(&self, column: usize, e: crate::Error) -> ParseError {
        ParseError {
            text: self.text.to_string(),
            column,
            found: describe(self.peek()),
            message: e.to_string(),
        }
    }

    /// Enters one level of nesting, or the error at the current column.
    fn nest(&mut self) -> Result<(), ParseError> {
        self.depth += 1;
        if self.depth > MAX_NESTING {
            return Err(self.err_here(format!(
                "nesting deeper than {MAX_NESTING} levels (parentheses or signs); simplify the expression"
            )));
        }
        Ok(())
    }

    fn unary(&mut self) -> Result<Poly, ParseError> {
        if matches!(self.peek(), Tok::Op('-' | '+')) {
            self.nest()?;
            let out = self.signed();
            self.depth -= 1;
            return out;
        }
        self.power()
    }

    fn signed(&mut self) -> Result<Poly, ParseError> {
        match self.peek() {
            Tok::Op('-') => {
                self.bump();
                Ok(-self.unary()?)
            }
            Tok::Op('+') => {
                self.bump();
                self.unary()
            }
            _ => self.power(),
        }
    }

    fn power(&mut self) -> Result<Poly, ParseError> {
        let base = self.atom()?;
        if let Tok::Op('^') = self.peek() {
            self.bump();
            match self.peek().clone() {
                Tok::Num(s) => {
                    let e: u32 = s
                        .parse()
                        .ok()
                        .filter(|&e| e <= 1000)
                        .ok_or_else(|| self.err_here("exponent too large (at most 1000)"))?;
                    let col = self.col();
                    self.bump();
                    if let Tok::Op('^') = self.peek() {
                        return Err(self
                            .err_here("ambiguous repeated power: write (a^b)^c with parentheses"));
                    }
                    base.checked_pow(e).map_err(|err| self.err_at(col, err))
                }
                _ => Err(self.err_here("expected a non-negative integer exponent after '^'")),
            }
        } else {
            Ok(base)
        }
    }

    fn atom(&mut self) -> Result<Poly, ParseError> {
        match self.peek().clone() {
            Tok::Num(s) => {
                let c: Rational = s.parse().map_err(|_| self.err_here("bad number"))?;
                self.bump();
                Ok(Poly::constant(c))
            }
            Tok::Name(s)
                if matches!(s.as_str(), "exp" | "sin" | "cos")
                    && self.toks[self.pos + 1].0 == Tok::Op('(') =>
            {
                self.bump();
                self.bump();
                let neg = if self.peek() == &Tok::Op('-') {
                    self.bump();
                    true
                } else {
                    false
                };
                let Tok::Name(x) = self.peek().clone() else {
                    return Err(self.err_here(format!("{s}(...) takes a variable or its negative")));
                };
                if let Some(allowed) = self.allowed {
                    if !allowed.contains(&Var::new(&x)) {
                        let names: Vec<&str> = allowed.iter().map(|v| v.name()).collect();
                        return Err(self.err_here(format!(
                            "unknown name (expected one of: {})",
                            names.join(", ")
                        )));
                    }
                }
                self.bump();
                if self.peek() != &Tok::Op(')') {
                    return Err(self.err_here(format!(
                        "{s}(...) takes a variable or its negative; expected ')'"
                    )));
                }
                self.bump();
                use crate::transcendental::{Atom, atom};
                let v = Var::new(&x);
                Ok(match (s.as_str(), neg) {
                    ("exp", false) => Poly::var(atom(Atom::Exp, v)),
                    ("exp", true) => Poly::var(atom(Atom::ExpNeg, v)),
                    ("sin", false) => Poly::var(atom(Atom::Sin, v)),
                    ("sin", true) => -Poly::var(atom(Atom::Sin, v)),
                    _ => Poly::var(atom(Atom::Cos, v)),
                })
            }
            Tok::Name(s) => {
                let v = Var::new(&s);
                if let Some(allowed) = self.allowed {
                    if !allowed.contains(&v) {
                        let names: Vec<&str> = allowed.iter().map(|v| v.name()).collect();
                        return Err(self.err_here(format!(
                            "unknown name (expected one of: {})",
                            names.join(", ")
                        )));
                    }
                }
                self.bump();
                Ok(Poly::var(v))
            }
            Tok::Op('(') => {
                self.nest()?;
                self.bump();
                let inner = self.expr();
                self.depth -= 1;
                let inner = inner?;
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

/// Parses a polynomial; when `allowed` is given, every name must be one of
/// those variables (the error names the column of the first that is not).
///
/// # Errors
///
/// A [`ParseError`] with the column of the offending token.
pub fn parse_poly(text: &str, allowed: Option<&[Var]>) -> Result<Poly, ParseError> {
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
    let out = p.expr()?;
    match p.peek() {
        Tok::End => Ok(out),
        Tok::Op(')') => Err(p.err_here("unmatched ')'")),
        _ => Err(p.err_here("expected an operator (+ - * / ^) or the end")),
    }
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
            ("sin(x + 1)", 7, "takes a variable"),
            ("exp(2)", 5, "takes a variable"),
        ];
        for (text, col, msg) in cases {
            let e = parse_poly(text, None).unwrap_err();
            assert_eq!(e.column, col, "{text}: {e}");
            assert!(e.to_string().contains(msg), "{text}: {e}");
        }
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
