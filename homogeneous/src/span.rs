//! Constant-coefficient linear (in)dependence of vector fields, decided
//! exactly and incrementally.

use std::collections::HashMap;

use lie_core::transcendental::{parse_scaled_atom, simplify};
use lie_core::{Expr, Monomial, Poly, Rational, Var};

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
/// The span is kept incrementally: a *frame* (the common base angles and
/// denominator `D` of the fields so far) and an echelon basis over Q of
/// the coefficient vectors, each row with its combination of the fields. A
/// new field whose angles are the frame's and whose denominator divides
/// `D` is written over `D` and reduced against the rows (one pass, the
/// cost of one row per basis field); a coefficient vector with a monomial
/// no row has is independent at once. Only a field that needs a larger
/// frame (a new denominator factor or angle) rebuilds the rows.
///
/// # Methods
///
/// - [`new`](Self::new): The span of `fields` (all on the same state)
/// - [`fields`](Self::fields): The spanning fields, as given
/// - [`independent_count`](Self::independent_count): The dimension of the span
/// - [`coefficients`](Self::coefficients): Constants `c` with `x = sum_k c_k X_k`, or `None` if `x` is not in the span (unique when the fields are independent)
/// - [`push`](Self::push): Appends a field
/// - [`reduce_or_push`](Self::reduce_or_push): The coefficients of `x` if it is in the span, else appends `x` (one reduction for both)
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
/// let mut span = FieldSpan::new(&[x3.clone(), x4.clone()]);
/// assert_eq!(span.independent_count(), 2);
/// let w = VectorField::parse(&s, &["0", "0", "x1 + x2 - 3"]).unwrap();
/// assert_eq!(span.coefficients(&w), Some(vec![Rational::new(1, 2), Rational::new(-3, 2)]));
/// let u = VectorField::parse(&s, &["0", "0", "x1"]).unwrap();
/// assert_eq!(span.coefficients(&u), None);
/// // One reduction decides and, for an independent field, appends it.
/// assert_eq!(span.reduce_or_push(&u), None);
/// assert_eq!(span.independent_count(), 3);
/// ```
#[derive(Clone, Debug)]
pub struct FieldSpan {
    fields: Vec<VectorField>,
    frame: Frame,
}

/// The common base angles and denominator of the fields, the column of
/// each (component, monomial) pair, and the echelon rows.
#[derive(Clone, Debug, Default)]
struct Frame {
    /// For each variable with atoms, the `d` of its base angle `x / d`.
    angles: HashMap<Var, u32>,
    /// The common denominator `D = prod f^k`.
    den: Vec<(Poly, u32)>,
    columns: HashMap<(usize, Monomial), usize>,
    rows: Vec<Row>,
}

/// A row of the echelon basis: sparse entries, its pivot column (zero in
/// every later row), and its combination of the fields.
#[derive(Clone, Debug)]
struct Row {
    entries: HashMap<usize, Rational>,
    pivot: usize,
    combination: Vec<Rational>,
}

/// The base angles of the atoms of `exprs`, `x -> d` (lcm over them).
fn angles_of<'a>(exprs: impl IntoIterator<Item = &'a Expr>) -> HashMap<Var, u32> {
    let mut out = HashMap::new();
    for e in exprs {
        for v in e.variables() {
            if let Some((_, x, d)) = parse_scaled_atom(v) {
                let e = out.entry(x).or_insert(1);
                *e = lcm(*e, d);
            }
        }
    }
    out
}

fn lcm(a: u32, b: u32) -> u32 {
    let (mut x, mut y) = (a, b);
    while y != 0 {
        (x, y) = (y, x % y);
    }
    a / x * b
}

impl Frame {
    /// The numerators of `x` over this frame, if it fits: its angles are
    /// the frame's and its denominator divides `D` factor by factor.
    fn numerators(&self, x: &VectorField) -> Option<Vec<Poly>> {
        x.components()
            .iter()
            .map(|c| {
                // Each component on its own: its atoms over the frame's angles.
                let angles = angles_of(std::iter::once(c));
                if angles.iter().any(|(v, d)| self.angles.get(v) != Some(d)) {
                    return None;
                }
                let mut n = c.numerator().clone();
                let mine = c.denominator_factors();
                for (f, k) in mine {
                    if !self.den.iter().any(|(g, j)| g == f && j >= k) {
                        return None;
                    }
                }
                let mut multiplied = false;
                for (g, j) in &self.den {
                    let have = mine.iter().find(|(f, _)| f == g).map_or(0, |(_, k)| *k);
                    if *j > have {
                        n = &n * &g.pow(j - have);
                        multiplied = true;
                    }
                }
                Some(if multiplied { simplify(&n) } else { n })
            })
            .collect()
    }

    /// The sparse coefficient vector of numerators, or `None` when a
    /// monomial has no column yet (then no row can produce it).
    fn vector(&self, nums: &[Poly]) -> Option<HashMap<usize, Rational>> {
        let mut v = HashMap::new();
        for (i, p) in nums.iter().enumerate() {
            for (m, c) in p.terms() {
                let col = self.columns.get(&(i, m.clone()))?;
                v.insert(*col, c.clone());
            }
        }
        Some(v)
    }

    /// The vector with new columns for new monomials.
    fn vector_extending(&mut self, nums: &[Poly]) -> HashMap<usize, Rational> {
        let mut v = HashMap::new();
        for (i, p) in nums.iter().enumerate() {
            for (m, c) in p.terms() {
                let next = self.columns.len();
                let col = *self.columns.entry((i, m.clone())).or_insert(next);
                v.insert(col, c.clone());
            }
        }
        v
    }

    /// Reduces `v` against the rows; returns the multiples of the rows'
    /// combinations taken (the coefficients when `v` reduces to zero).
    fn reduce(&self, v: &mut HashMap<usize, Rational>, n_fields: usize) -> Vec<Rational> {
        let mut c = vec![Rational::ZERO; n_fields];
        for row in &self.rows {
            let Some(a) = v.get(&row.pivot).cloned() else {
                continue;
            };
            let alpha = &a / &row.entries[&row.pivot];
            for (col, e) in &row.entries {
                let slot = v.entry(*col).or_insert(Rational::ZERO);
                *slot = &*slot - &(&alpha * e);
                if slot.is_zero() {
                    v.remove(col);
                }
            }
            for (ck, rk) in c.iter_mut().zip(&row.combination) {
                if !rk.is_zero() {
                    *ck = &*ck + &(&alpha * rk);
                }
            }
        }
        c
    }

    /// Adds the reduced, non-zero `v` (field `index` minus `taken`) as a row.
    fn add_row(&mut self, v: HashMap<usize, Rational>, index: usize, taken: Vec<Rational>) {
        let pivot = *v.keys().min().expect("a non-zero vector");
        let mut combination: Vec<Rational> = taken.iter().map(|c| -c).collect();
        combination.resize(index + 1, Rational::ZERO);
        combination[index] = Rational::ONE;
        self.rows.push(Row {
            entries: v,
            pivot,
            combination,
        });
    }
}

impl FieldSpan {
    /// The span of `fields` (all on the same state).
    pub fn new(fields: &[VectorField]) -> FieldSpan {
        let mut span = FieldSpan {
            fields: fields.to_vec(),
            frame: Frame::default(),
        };
        span.rebuild();
        span
    }

    /// The frame of all fields, and the rows from scratch; the
    /// coefficients of the last field if it is in the span of the others.
    fn rebuild(&mut self) -> Option<Vec<Rational>> {
        let all: Vec<Expr> = self
            .fields
            .iter()
            .flat_map(|f| f.components().iter().cloned())
            .collect();
        let (nums, den) = Expr::common_denominator(&all);
        let mut frame = Frame {
            angles: angles_of(&all),
            den,
            ..Frame::default()
        };
        let n = self
            .fields
            .first()
            .map_or(1, |f| f.components().len().max(1));
        let mut last = None;
        for (k, comps) in nums.chunks(n).enumerate() {
            let mut v = frame.vector_extending(comps);
            let taken = frame.reduce(&mut v, k);
            if v.is_empty() {
                last = Some(taken);
            } else {
                frame.add_row(v, k, taken);
                last = None;
            }
        }
        self.frame = frame;
        last
    }

    /// The spanning fields, as given.
    pub fn fields(&self) -> &[VectorField] {
        &self.fields
    }

    /// The dimension of the span.
    pub fn independent_count(&self) -> usize {
        self.frame.rows.len()
    }

    /// Constants `c` with `x = sum_k c_k X_k`, or `None` if `x` is not in
    /// the span (unique when the fields are independent).
    pub fn coefficients(&self, x: &VectorField) -> Option<Vec<Rational>> {
        match self.frame.numerators(x) {
            Some(nums) => {
                let mut v = self.frame.vector(&nums)?;
                let c = self.frame.reduce(&mut v, self.fields.len());
                v.is_empty().then_some(c)
            }
            None => self.clone().reduce_or_push(x),
        }
    }

    /// Appends a field (dependent or not, as [`FieldSpan::new`] keeps it).
    pub fn push(&mut self, x: VectorField) {
        if self.reduce_or_push(&x).is_some() {
            self.fields.push(x);
        }
    }

    /// The coefficients of `x` (as [`FieldSpan::coefficients`]) if it is
    /// in the span (then `x` is not appended); otherwise appends `x` and
    /// returns `None`. One reduction serves both.
    pub fn reduce_or_push(&mut self, x: &VectorField) -> Option<Vec<Rational>> {
        let n = self.fields.len();
        let Some(nums) = self.frame.numerators(x) else {
            // A larger frame: rebuilt with x; if x is in the span it leaves
            // the fields again (the larger frame stays valid).
            self.fields.push(x.clone());
            let c = self.rebuild();
            if c.is_some() {
                self.fields.pop();
            }
            return c;
        };
        let mut v = self.frame.vector_extending(&nums);
        let taken = self.frame.reduce(&mut v, n);
        if v.is_empty() {
            return Some(taken);
        }
        self.frame.add_row(v, n, taken);
        self.fields.push(x.clone());
        None
    }
}
