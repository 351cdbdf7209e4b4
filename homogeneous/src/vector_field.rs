//! Vector fields with elementary-function components and their bracket.
//!
//! A component is a [`lie_core::Expr`]: a rational function over Q of the
//! state coordinates and of `sin`, `cos`, `exp` of rational multiples of
//! them (`tan`, `sec` and negative powers included), with an exact zero
//! test; polynomial fields are the case of denominator 1. Brackets are
//! computed exactly, and two fields are equal exactly when their
//! components are equal as functions.

use std::fmt;

use num_dual::DualNum;

use lie_core::transcendental::{Atom, parse_scaled_atom};
use lie_core::{Expr, Poly, Rational, Var};

use crate::action::eval_poly;
use crate::error::HomogeneousError;

/// A vector field with elementary-function components.
///
/// A [`VectorField`] `X = sum_i X^i(x) d/dx^i` has components [`Expr`]
/// (polynomials, or rational functions of the state coordinates and of
/// `sin`, `cos`, `tan`, `sec`, `exp` of rational multiples of them) over
/// named state coordinates. The bracket is the design's (and the
/// paper's) `[X, Y]^i = X^j d_j Y^i - Y^j d_j X^i`; with the fundamental
/// fields `X_a(x) = d/dt Phi(exp(-t a_a), x)` it gives
/// `[X_a, X_b] = X_[a_a, a_b]`.
///
/// # Methods
///
/// - [`new`](Self::new): The field with the given components along the state coordinates
/// - [`parse`](Self::parse): Parses components in the expression syntax
/// - [`zero`](Self::zero): The zero field on `state`
/// - [`state`](Self::state): The state coordinates
/// - [`components`](Self::components): The components `X^i`
/// - [`polynomials`](Self::polynomials): The components as polynomials, if they are
/// - [`is_zero`](Self::is_zero): Whether this is the zero field
/// - [`apply`](Self::apply): The Lie derivative `X(f) = X^j d_j f` of a function
/// - [`bracket`](Self::bracket): The bracket `[X, Y]^i = X(Y^i) - Y(X^i)`
/// - [`scale`](Self::scale): `c X`
/// - [`add`](Self::add): `X + Y`
/// - [`combination`](Self::combination): `sum_k c_k X_k` (all on `state`)
/// - [`eval`](Self::eval): The value at a point
/// - [`eval_dual`](Self::eval_dual): The value at a point over a dual-number type (num-dual), e.g. a [`num_dual::Dual64`] point `x + eps d` gives the directional derivatives of the components along `d` in its `eps` parts
/// - [`component_strings`](Self::component_strings): The components as strings in the expression syntax
///
/// # Examples
///
/// The input fields of the planar rigid body with two oscillators,
/// (vf_1st_real_pl_rb_2osc), and their bracket `X_3 = 2 (x1 + x2) d_theta`:
///
/// ```
/// use lie_homogeneous::VectorField;
///
/// let state = ["x1", "x2", "theta"];
/// let x1 = VectorField::parse(&state, &["1", "0", "-x2^2"]).unwrap();
/// let x2 = VectorField::parse(&state, &["0", "1", "x1^2"]).unwrap();
/// let x3 = x1.bracket(&x2).unwrap();
/// assert_eq!(x3.to_string(), "(2*x1 + 2*x2)*d_theta");
/// assert_eq!(x3.eval(&[1.0, 2.0, 0.5]).unwrap(), vec![0.0, 0.0, 6.0]);
/// ```
///
/// The unicycle, `cos(th) d_x + sin(th) d_y` and `d_th`:
///
/// ```
/// use lie_homogeneous::VectorField;
///
/// let s = ["x", "y", "th"];
/// let x1 = VectorField::parse(&s, &["cos(th)", "sin(th)", "0"]).unwrap();
/// let x2 = VectorField::parse(&s, &["0", "0", "1"]).unwrap();
/// let x3 = x2.bracket(&x1).unwrap();
/// assert_eq!(x3, VectorField::parse(&s, &["-sin(th)", "cos(th)", "0"]).unwrap());
/// assert_eq!(x3.to_string(), "-sin(th)*d_x + cos(th)*d_y");
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct VectorField {
    state: Vec<Var>,
    components: Vec<Expr>,
}

impl VectorField {
    /// The field with the given components along the state coordinates.
    ///
    /// # Errors
    ///
    /// [`HomogeneousError::FieldLength`] for the wrong number of components,
    /// [`HomogeneousError::UnknownName`] for a variable that is not a state
    /// coordinate (nor an atom of one).
    pub fn new<C: Into<Expr>>(
        state: &[Var],
        components: Vec<C>,
    ) -> Result<VectorField, HomogeneousError> {
        let components: Vec<Expr> = components.into_iter().map(Into::into).collect();
        let names = || {
            state
                .iter()
                .map(|v| v.name())
                .collect::<Vec<_>>()
                .join(", ")
        };
        let mut seen = std::collections::HashSet::with_capacity(state.len());
        if let Some((k, v)) = state.iter().enumerate().find(|(_, v)| !seen.insert(**v)) {
            return Err(HomogeneousError::RepeatedState {
                name: v.name().to_string(),
                position: k + 1,
                state: names(),
            });
        }
        if components.len() != state.len() {
            return Err(HomogeneousError::FieldLength {
                index: 1,
                expected: state.len(),
                got: components.len(),
                state: names(),
            });
        }
        for (k, c) in components.iter().enumerate().filter(|(_, c)| !c.is_zero()) {
            if let Some(v) = c.base_variables().into_iter().find(|v| !seen.contains(v)) {
                return Err(HomogeneousError::UnknownName {
                    index: 1,
                    component: k + 1,
                    name: v.name().to_string(),
                    state: names(),
                });
            }
        }
        Ok(VectorField {
            state: state.to_vec(),
            components,
        })
    }

    /// The field with these components along a state already checked by
    /// [`VectorField::new`] (distinct coordinates), each component in the
    /// state variables: no check, so that `n` fields on one state cost
    /// their components, not `n` checks of the state.
    pub(crate) fn on_checked_state(state: &[Var], components: Vec<Expr>) -> VectorField {
        VectorField {
            state: state.to_vec(),
            components,
        }
    }

    /// Parses components in the expression syntax.
    ///
    /// # Errors
    ///
    /// As [`VectorField::new`], and [`lie_core::Error::Parse`] with the
    /// column.
    pub fn parse(state: &[&str], components: &[&str]) -> Result<VectorField, HomogeneousError> {
        let vars: Vec<Var> = state.iter().map(|s| Var::new(s)).collect();
        VectorField::new(&vars, vec![Expr::zero(); vars.len()])?;
        if components.len() != vars.len() {
            return Err(HomogeneousError::FieldLength {
                index: 1,
                expected: vars.len(),
                got: components.len(),
                state: state.join(", "),
            });
        }
        let mut comps = Vec::with_capacity(components.len());
        for (k, c) in components.iter().enumerate() {
            let p =
                lie_core::parse_expr(c, Some(&vars)).map_err(|source| lie_core::Error::Parse {
                    context: format!("component {} ({})", k + 1, state[k]),
                    source,
                })?;
            comps.push(p);
        }
        VectorField::new(&vars, comps)
    }

    /// The zero field on `state`.
    pub fn zero(state: &[Var]) -> VectorField {
        VectorField {
            state: state.to_vec(),
            components: vec![Expr::zero(); state.len()],
        }
    }

    /// The state coordinates.
    pub fn state(&self) -> &[Var] {
        &self.state
    }

    /// The components `X^i`.
    pub fn components(&self) -> &[Expr] {
        &self.components
    }

    /// The components as polynomials.
    ///
    /// # Errors
    ///
    /// [`HomogeneousError::NotPolynomial`] naming the first component that
    /// is not a polynomial.
    pub fn polynomials(&self) -> Result<Vec<Poly>, HomogeneousError> {
        self.components
            .iter()
            .enumerate()
            .map(|(i, c)| {
                c.as_poly()
                    .cloned()
                    .ok_or_else(|| HomogeneousError::NotPolynomial {
                        field: self.to_string(),
                        component: i + 1,
                    })
            })
            .collect()
    }

    /// Whether this is the zero field.
    pub fn is_zero(&self) -> bool {
        self.components.iter().all(Expr::is_zero)
    }

    fn same_state(&self, other: &VectorField) -> Result<(), HomogeneousError> {
        if self.state == other.state {
            Ok(())
        } else {
            let names = |s: &[Var]| s.iter().map(|v| v.name()).collect::<Vec<_>>().join(", ");
            Err(HomogeneousError::StateMismatch {
                left: names(&self.state),
                right: names(&other.state),
            })
        }
    }

    /// The Lie derivative `X(f) = X^j d_j f` of a function.
    pub fn apply(&self, f: &Expr) -> Expr {
        let mut out = Expr::zero();
        for (c, &v) in self.components.iter().zip(&self.state) {
            if !c.is_zero() {
                let d = f.derivative(v);
                if !d.is_zero() {
                    out = &out + &(c * &d);
                }
            }
        }
        out
    }

    /// The bracket `[X, Y]^i = X(Y^i) - Y(X^i)`.
    ///
    /// # Errors
    ///
    /// [`HomogeneousError::StateMismatch`] for fields on different states.
    pub fn bracket(&self, other: &VectorField) -> Result<VectorField, HomogeneousError> {
        self.same_state(other)?;
        let components = self
            .components
            .iter()
            .zip(&other.components)
            .map(|(xi, yi)| &self.apply(yi) - &other.apply(xi))
            .collect();
        Ok(VectorField {
            state: self.state.clone(),
            components,
        })
    }

    /// `c X`.
    pub fn scale(&self, c: &Rational) -> VectorField {
        VectorField {
            state: self.state.clone(),
            components: self.components.iter().map(|p| p.scale(c)).collect(),
        }
    }

    /// `X + Y`.
    ///
    /// # Errors
    ///
    /// [`HomogeneousError::StateMismatch`].
    pub fn add(&self, other: &VectorField) -> Result<VectorField, HomogeneousError> {
        self.same_state(other)?;
        Ok(VectorField {
            state: self.state.clone(),
            components: self
                .components
                .iter()
                .zip(&other.components)
                .map(|(a, b)| a + b)
                .collect(),
        })
    }

    /// `sum_k c_k X_k` (all on `state`).
    ///
    /// # Errors
    ///
    /// [`HomogeneousError::StateMismatch`].
    pub fn combination(
        state: &[Var],
        coeffs: &[Rational],
        fields: &[VectorField],
    ) -> Result<VectorField, HomogeneousError> {
        let mut out = VectorField::zero(state);
        for (c, f) in coeffs.iter().zip(fields) {
            if !c.is_zero() {
                out = out.add(&f.scale(c))?;
            }
        }
        Ok(out)
    }

    /// The value at a point.
    ///
    /// # Errors
    ///
    /// [`HomogeneousError::Dimension`] for a point of the wrong length.
    pub fn eval(&self, x: &[f64]) -> Result<Vec<f64>, HomogeneousError> {
        self.check_point(x.len())?;
        Ok(self
            .components
            .iter()
            .map(|c| eval_expr(c, &self.state, x))
            .collect())
    }

    /// The value at a point over a dual-number type (num-dual), e.g. a
    /// [`num_dual::Dual64`] point `x + eps d` gives the directional
    /// derivatives of the components along `d` in its `eps` parts.
    ///
    /// # Errors
    ///
    /// [`HomogeneousError::Dimension`] for a point of the wrong length.
    pub fn eval_dual<D: DualNum<Primitive = f64>>(
        &self,
        x: &[D],
    ) -> Result<Vec<D>, HomogeneousError> {
        self.check_point(x.len())?;
        Ok(self
            .components
            .iter()
            .map(|c| eval_expr(c, &self.state, x))
            .collect())
    }

    fn check_point(&self, len: usize) -> Result<(), HomogeneousError> {
        if len == self.state.len() {
            Ok(())
        } else {
            Err(HomogeneousError::Dimension {
                what: "point".into(),
                expected: self.state.len(),
                got: len,
            })
        }
    }

    /// The components as strings in the expression syntax.
    pub fn component_strings(&self) -> Vec<String> {
        self.components.iter().map(|c| c.to_string()).collect()
    }
}

/// The value of an expression at `state = x` over a dual-number type: the
/// atoms first, from their variables, then the numerator and denominator.
pub(crate) fn eval_expr<D: DualNum<Primitive = f64>>(e: &Expr, state: &[Var], x: &[D]) -> D {
    let mut vars: Vec<Var> = state.to_vec();
    let mut vals: Vec<D> = x.to_vec();
    for v in e.variables() {
        if let Some((kind, base, d)) = parse_scaled_atom(v) {
            if let Some(i) = state.iter().position(|&w| w == base) {
                let w = x[i].clone() / d as f64;
                vars.push(v);
                vals.push(match kind {
                    Atom::Sin => w.sin(),
                    Atom::Cos => w.cos(),
                    Atom::Exp => w.exp(),
                    Atom::ExpNeg => (-w).exp(),
                });
            }
        }
    }
    let mut out = eval_poly(e.numerator(), &vars, &vals);
    for (f, k) in e.denominator_factors() {
        out /= eval_poly(f, &vars, &vals).powi(*k as i32);
    }
    out
}

/// Writes `sum_i c_i d_(v_i)` in the field notation of [`VectorField`]'s
/// `Display` (components may involve other variables, e.g. parameters).
pub(crate) fn format_field(components: &[Expr], state: &[Var]) -> String {
    format_components(components.iter().zip(state))
}

/// [`format_field`] of the components listed with their variables (the
/// zero ones may be left out).
pub(crate) fn format_components<'a>(
    components: impl Iterator<Item = (&'a Expr, &'a Var)>,
) -> String {
    let mut out = String::new();
    for (c, v) in components {
        if c.is_zero() {
            continue;
        }
        let s = c.to_string();
        let (sign, body) = match s.strip_prefix('-') {
            Some(rest) if c.n_terms() == 1 => ("-", rest.to_string()),
            _ => ("+", s.clone()),
        };
        if out.is_empty() {
            if sign == "-" {
                out.push('-');
            }
        } else {
            out += &format!(" {sign} ");
        }
        if body == "1" {
            out += &format!("d_{v}");
        } else if c.n_terms() == 1 {
            out += &format!("{body}*d_{v}");
        } else {
            out += &format!("({body})*d_{v}");
        }
    }
    if out.is_empty() {
        out.push('0');
    }
    out
}

impl fmt::Display for VectorField {
    /// `X^1*d_x1 + ...`, e.g. `d_x1 - x2^2*d_theta`; `0` for zero.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&format_field(&self.components, &self.state))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_fields() {
        let e = VectorField::parse(&["x", "y"], &["1"]).unwrap_err();
        assert!(matches!(e, HomogeneousError::FieldLength { .. }), "{e}");
        let e = VectorField::parse(&["x", "y"], &["1", "z"]).unwrap_err();
        assert!(
            e.to_string().contains("'z'") || e.to_string().contains("unknown name"),
            "{e}"
        );
        let a = VectorField::parse(&["x"], &["1"]).unwrap();
        let b = VectorField::parse(&["y"], &["1"]).unwrap();
        let e = VectorField::parse(&["x", "x"], &["1", "x"]).unwrap_err();
        assert!(
            matches!(e, HomogeneousError::RepeatedState { position: 2, .. }),
            "{e}"
        );
        assert!(matches!(
            a.bracket(&b),
            Err(HomogeneousError::StateMismatch { .. })
        ));
        assert!(a.eval(&[1.0, 2.0]).is_err());
    }

    #[test]
    fn display() {
        let f = VectorField::parse(&["x1", "x2", "theta"], &["1", "0", "-x2^2"]).unwrap();
        assert_eq!(f.to_string(), "d_x1 - x2^2*d_theta");
        let g = VectorField::parse(&["x"], &["0"]).unwrap();
        assert_eq!(g.to_string(), "0");
        let h = VectorField::parse(&["x", "y"], &["-1", "-y"]).unwrap();
        assert_eq!(h.to_string(), "-d_x - y*d_y");
    }
}
