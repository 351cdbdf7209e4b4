//! Constant-coefficient linear (in)dependence of vector fields, decided
//! exactly.

use std::collections::HashMap;

use lie_core::linalg::{rank, solve_combination};
use lie_core::{Expr, Monomial, Rational};

use crate::vector_field::VectorField;

/// The constant-coefficient span of a list of fields on one state.
///
/// Fields `X_1..X_k` are independent over `R` (constant coefficients)
/// exactly when, over one common denominator `D` and common base angles,
/// the coefficient vectors of their numerators — one rational entry per
/// (component, monomial) pair — are: the reduced numerators are unique
/// (see [`lie_core::Expr`]) and their monomials are linearly independent
/// functions, so this is exact for elementary-function fields too. This is the notion
/// of the Lie closure: `X_3 = 2(x1 + x2) d_theta` and `X_4 = 2 d_theta` are
/// independent with constant coefficients although they are parallel at
/// every point (Section 4.1 of the paper).
///
/// # Methods
///
/// - [`new`](Self::new): The span of `fields` (all on the same state)
/// - [`fields`](Self::fields): The spanning fields, as given
/// - [`independent_count`](Self::independent_count): The dimension of the span
/// - [`coefficients`](Self::coefficients): Constants `c` with `x = sum_k c_k X_k`, or `None` if `x` is not in the span (unique when the fields are independent)
/// - [`push`](Self::push): Appends a field
///
/// # Examples
///
/// ```
/// use lie_homogeneous::{FieldSpan, VectorField};
/// use lie_core::Rational;
///
/// let s = ["x1", "x2", "theta"];
/// let x3 = VectorField::parse(&s, &["0", "0", "2*x1 + 2*x2"]).unwrap();
/// let x4 = VectorField::parse(&s, &["0", "0", "2"]).unwrap();
/// let span = FieldSpan::new(&[x3.clone(), x4.clone()]);
/// assert_eq!(span.independent_count(), 2);
/// let w = VectorField::parse(&s, &["0", "0", "x1 + x2 - 3"]).unwrap();
/// assert_eq!(span.coefficients(&w), Some(vec![Rational::new(1, 2), Rational::new(-3, 2)]));
/// let u = VectorField::parse(&s, &["0", "0", "x1"]).unwrap();
/// assert_eq!(span.coefficients(&u), None);
/// ```
#[derive(Clone, Debug)]
pub struct FieldSpan {
    fields: Vec<VectorField>,
}

/// The coefficient vectors of the fields' numerators over one common
/// denominator: one rational entry per (component, monomial) pair.
fn flatten(fields: &[&VectorField]) -> Vec<Vec<Rational>> {
    let all: Vec<Expr> = fields
        .iter()
        .flat_map(|f| f.components().iter().cloned())
        .collect();
    let (nums, _) = Expr::common_denominator(&all);
    let n = fields.first().map_or(0, |f| f.components().len());
    let mut index: HashMap<(usize, Monomial), usize> = HashMap::new();
    for (k, c) in nums.iter().enumerate() {
        for (m, _) in c.terms() {
            let next = index.len();
            index.entry((k % n.max(1), m.clone())).or_insert(next);
        }
    }
    nums.chunks(n.max(1))
        .map(|comps| {
            let mut v = vec![Rational::ZERO; index.len()];
            for (i, c) in comps.iter().enumerate() {
                for (m, coeff) in c.terms() {
                    v[index[&(i, m.clone())]] = coeff.clone();
                }
            }
            v
        })
        .collect()
}

impl FieldSpan {
    /// The span of `fields` (all on the same state).
    pub fn new(fields: &[VectorField]) -> FieldSpan {
        FieldSpan {
            fields: fields.to_vec(),
        }
    }

    /// The spanning fields, as given.
    pub fn fields(&self) -> &[VectorField] {
        &self.fields
    }

    /// The dimension of the span.
    pub fn independent_count(&self) -> usize {
        let refs: Vec<&VectorField> = self.fields.iter().collect();
        let flat = flatten(&refs);
        let width = flat.first().map_or(0, Vec::len);
        rank(&flat, width)
    }

    /// Constants `c` with `x = sum_k c_k X_k`, or `None` if `x` is not in
    /// the span (unique when the fields are independent).
    pub fn coefficients(&self, x: &VectorField) -> Option<Vec<Rational>> {
        let mut refs: Vec<&VectorField> = self.fields.iter().collect();
        refs.push(x);
        let mut flat = flatten(&refs);
        let target = flat.pop().expect("x was pushed");
        solve_combination(&flat, &target)
    }

    /// Appends a field.
    pub fn push(&mut self, x: VectorField) {
        self.fields.push(x);
    }
}
