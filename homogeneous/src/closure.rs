//! The Lie closure of a set of input fields.

use lie_core::{LieAlgebra, Poly, Progress, Rational, Var};

use crate::error::HomogeneousError;
use crate::span::FieldSpan;
use crate::vector_field::VectorField;

/// The result of [`lie_closure`].
#[derive(Clone, Debug)]
pub struct Closure {
    /// The basis fields `X1..Xd`, input fields first.
    pub fields: Vec<VectorField>,
    /// The algebra they span, basis names `X1..Xd`, with the vector-field
    /// bracket.
    pub algebra: LieAlgebra,
    /// For each field beyond the inputs, the pair `(i, k)` (0-based) whose
    /// bracket produced it.
    pub origin: Vec<Option<(usize, usize)>>,
}

/// The Lie closure of `inputs`, of dimension at most `bound`.
///
/// A system `x' = sum_a b_a(t) X_a(x)` is a Lie system when the input fields
/// generate a finite-dimensional Lie algebra of vector fields. The closure
/// is found by iterated brackets: the basis starts with the input fields;
/// each bracket `[X_i, X_k]` (`i < k`, taken in the order the basis grows)
/// is written as a constant-coefficient combination of the basis, which
/// gives the structure constants, or, if it is independent, appended to
/// the basis. The result is a [`LieAlgebra`] with basis `X1..Xd` (input
/// fields first) validated by lie-core, and the fields themselves.
/// For the rigid body's fields (vf_1st_real_pl_rb_2osc) this finds
/// `X_3 = 2(x1 + x2) d_theta`, `X_4 = 2 d_theta` and
/// (comm_camp_vec_rb_two_osc); for the car's chained form,
/// (comm_rels_Murr_Sas_lin).
///
/// # Examples
///
/// ```
/// use lie_homogeneous::{lie_closure, VectorField};
///
/// let s = ["x1", "x2", "x3", "x4"];
/// let x1 = VectorField::parse(&s, &["1", "0", "x2", "x3"]).unwrap();
/// let x2 = VectorField::parse(&s, &["0", "1", "0", "0"]).unwrap();
/// let c = lie_closure(&[x1, x2], 16).unwrap();
/// assert_eq!(c.fields[2].to_string(), "-d_x3");
/// assert_eq!(c.fields[3].to_string(), "d_x4");
/// assert_eq!(c.algebra.step(), Some(3));
///
/// // y d_x and x^2 d_y generate an infinite-dimensional algebra:
/// let s = ["x", "y"];
/// let a = VectorField::parse(&s, &["y", "0"]).unwrap();
/// let b = VectorField::parse(&s, &["0", "x^2"]).unwrap();
/// let e = lie_closure(&[a, b], 8).unwrap_err();
/// assert!(e.to_string().contains("do not close"));
/// ```
///
/// # Errors
///
/// [`HomogeneousError::NoFields`], [`HomogeneousError::StateMismatch`],
/// [`HomogeneousError::DependentInputs`] (naming the combination), and
/// [`HomogeneousError::NotClosed`] naming the bracket that left the span
/// when the dimension would exceed `bound`.
pub fn lie_closure(inputs: &[VectorField], bound: usize) -> Result<Closure, HomogeneousError> {
    lie_closure_with(inputs, bound, &Progress::new())
}

/// [`lie_closure`] telling `progress` the brackets taken (of those known
/// so far, `d (d - 1) / 2` for the `d` fields found) and stopped with
/// [`HomogeneousError::Interrupted`] once its cancel flag is set; the
/// result is that of [`lie_closure`].
///
/// # Examples
///
/// ```
/// use std::sync::Arc;
/// use std::sync::atomic::AtomicBool;
/// use lie_core::Progress;
/// use lie_homogeneous::{lie_closure_with, HomogeneousError, VectorField};
///
/// let s = ["x", "y", "z"];
/// let x1 = VectorField::parse(&s, &["1", "0", "0"]).unwrap();
/// let x2 = VectorField::parse(&s, &["0", "1", "x"]).unwrap();
/// let stop = Progress::new().with_cancel(Arc::new(AtomicBool::new(true)));
/// let e = lie_closure_with(&[x1.clone(), x2.clone()], 8, &stop).unwrap_err();
/// assert!(matches!(e, HomogeneousError::Interrupted(_)));
/// assert_eq!(lie_closure_with(&[x1, x2], 8, &Progress::new()).unwrap().fields.len(), 3);
/// ```
///
/// # Errors
///
/// Those of [`lie_closure`], and [`HomogeneousError::Interrupted`].
pub fn lie_closure_with(
    inputs: &[VectorField],
    bound: usize,
    progress: &Progress,
) -> Result<Closure, HomogeneousError> {
    let Some(first) = inputs.first() else {
        return Err(HomogeneousError::NoFields);
    };
    let state: Vec<Var> = first.state().to_vec();
    let mut span = FieldSpan::new(&[]);
    let mut origin = Vec::new();
    for (k, f) in inputs.iter().enumerate() {
        if f.state() != state.as_slice() {
            return Err(HomogeneousError::StateMismatch {
                left: names(&state),
                right: names(f.state()),
            });
        }
        if let Some(c) = span.reduce_or_push(f) {
            return Err(HomogeneousError::DependentInputs {
                index: k + 1,
                combination: format!("X{} = {}", k + 1, combination_string(&c)),
            });
        }
        origin.push(None);
    }
    if span.fields().len() > bound {
        return Err(HomogeneousError::TooManyInputs {
            inputs: span.fields().len(),
            bound,
        });
    }
    // brackets[(i, k)] = coefficients of [X_i, X_k], filled as we go.
    let mut brackets: Vec<(usize, usize, Vec<Rational>)> = Vec::new();
    let mut k = 1;
    let mut taken = 0u64;
    progress.check()?;
    while k < span.fields().len() {
        for i in 0..k {
            let d = span.fields().len() as u64;
            progress.tick(taken, d * (d - 1) / 2)?;
            taken += 1;
            let b = span.fields()[i].bracket(&span.fields()[k])?;
            // One reduction against the echelon basis decides and appends.
            match span.reduce_or_push(&b) {
                Some(c) => brackets.push((i, k, c)),
                None => {
                    let d = span.fields().len() - 1;
                    if d >= bound {
                        return Err(HomogeneousError::NotClosed {
                            bound,
                            bracket: format!("[X{},X{}]", i + 1, k + 1),
                            field: b.to_string(),
                            dim: d,
                        });
                    }
                    let mut c = vec![Rational::ZERO; d + 1];
                    c[d] = Rational::ONE;
                    brackets.push((i, k, c));
                    origin.push(Some((i, k)));
                }
            }
        }
        k += 1;
    }
    let d = span.fields().len();
    let names: Vec<String> = (1..=d).map(|i| format!("X{i}")).collect();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let table: Vec<(usize, usize, Vec<Rational>)> = brackets
        .into_iter()
        .map(|(i, k, mut c)| {
            c.resize(d, Rational::ZERO);
            (i, k, c)
        })
        .collect();
    let algebra = LieAlgebra::from_brackets("closure", &refs, &table)?;
    Ok(Closure {
        fields: span.fields().to_vec(),
        algebra,
        origin,
    })
}

pub(crate) fn names(state: &[Var]) -> String {
    state
        .iter()
        .map(|v| v.name())
        .collect::<Vec<_>>()
        .join(", ")
}

fn combination_string(c: &[Rational]) -> String {
    let vars: Vec<Var> = (1..=c.len()).map(|i| Var::new(&format!("X{i}"))).collect();
    Poly::linear_form(c, &vars).to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dependent_and_mismatched_inputs() {
        let s = ["x", "y"];
        let a = VectorField::parse(&s, &["1", "y"]).unwrap();
        let b = a.scale(&Rational::from(3));
        let e = lie_closure(&[a.clone(), b], 8).unwrap_err();
        assert!(e.to_string().contains("X2 = 3*X1"), "{e}");
        let c = VectorField::parse(&["z"], &["1"]).unwrap();
        assert!(matches!(
            lie_closure(&[a, c], 8),
            Err(HomogeneousError::StateMismatch { .. })
        ));
        assert!(matches!(
            lie_closure(&[], 8),
            Err(HomogeneousError::NoFields)
        ));
    }

    #[test]
    fn not_closed_names_the_bracket() {
        let s = ["x", "y"];
        let a = VectorField::parse(&s, &["y", "0"]).unwrap();
        let b = VectorField::parse(&s, &["0", "x^2"]).unwrap();
        let e = lie_closure(&[a, b], 3).unwrap_err();
        match e {
            HomogeneousError::NotClosed { bracket, dim, .. } => {
                assert_eq!(dim, 3);
                assert!(bracket.starts_with("[X"), "{bracket}");
            }
            other => panic!("unexpected {other}"),
        }
    }
}
