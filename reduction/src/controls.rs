//! Piecewise-polynomial controls `b_a(t)`.
//!
//! The exact integration by quadratures takes controls that are polynomial
//! on each segment: segment `j` lasts `duration_j > 0`, and on it input `k`
//! is `c_(k,0) + c_(k,1) s + ... ` in the local time `s in [0, duration_j]`.
//! Piecewise-constant controls are the degree-0 case. Every value is checked
//! (finite, right arity, positive durations) with an error naming the
//! segment.
//!
//! # Examples
//!
//! ```
//! use lie_reduction::PiecewisePolynomial;
//!
//! let u = PiecewisePolynomial::constant(&[(0.5, vec![1.0, -0.3]), (1.0, vec![0.0, 2.0])], 2).unwrap();
//! assert_eq!(u.total_time(), 1.5);
//! assert_eq!(u.eval(0.75).unwrap(), vec![0.0, 2.0]);
//! assert!(PiecewisePolynomial::constant(&[(0.0, vec![1.0, 0.0])], 2).is_err());
//! ```

use crate::error::ReductionError;

/// One segment: a duration and, per input, the polynomial coefficients in
/// the local time.
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    /// The duration (positive).
    pub duration: f64,
    /// `coefficients[k][d]`: coefficient of `s^d` of input `k`.
    pub coefficients: Vec<Vec<f64>>,
}

/// Piecewise-polynomial controls (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct PiecewisePolynomial {
    inputs: usize,
    segments: Vec<Segment>,
}

impl PiecewisePolynomial {
    /// Validated controls with `inputs` inputs.
    ///
    /// # Errors
    ///
    /// [`ReductionError::Controls`] naming the segment: no segments, a
    /// non-positive or non-finite duration, a wrong number of inputs, a
    /// non-finite coefficient.
    pub fn new(
        segments: Vec<Segment>,
        inputs: usize,
    ) -> Result<PiecewisePolynomial, ReductionError> {
        if segments.is_empty() {
            return Err(ReductionError::Controls {
                segment: 0,
                detail: "there are no segments".into(),
            });
        }
        for (j, s) in segments.iter().enumerate() {
            let bad = |detail: String| ReductionError::Controls {
                segment: j + 1,
                detail,
            };
            if !(s.duration.is_finite() && s.duration > 0.0) {
                return Err(bad(format!(
                    "the duration {} is not positive and finite",
                    s.duration
                )));
            }
            if s.coefficients.len() != inputs {
                return Err(bad(format!(
                    "{} inputs given, the system has {inputs}",
                    s.coefficients.len()
                )));
            }
            for (k, c) in s.coefficients.iter().enumerate() {
                if let Some(x) = c.iter().find(|x| !x.is_finite()) {
                    return Err(bad(format!(
                        "input {} has the non-finite coefficient {x}",
                        k + 1
                    )));
                }
            }
        }
        Ok(PiecewisePolynomial { inputs, segments })
    }

    /// Piecewise-constant controls from `(duration, values)` pairs.
    ///
    /// # Errors
    ///
    /// As [`PiecewisePolynomial::new`].
    pub fn constant(
        pieces: &[(f64, Vec<f64>)],
        inputs: usize,
    ) -> Result<PiecewisePolynomial, ReductionError> {
        let segments = pieces
            .iter()
            .map(|(d, u)| Segment {
                duration: *d,
                coefficients: u.iter().map(|&x| vec![x]).collect(),
            })
            .collect();
        PiecewisePolynomial::new(segments, inputs)
    }

    /// The number of inputs.
    pub fn inputs(&self) -> usize {
        self.inputs
    }

    /// The segments.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// The total duration.
    pub fn total_time(&self) -> f64 {
        self.segments.iter().map(|s| s.duration).sum()
    }

    /// The highest polynomial degree used.
    pub fn degree(&self) -> usize {
        self.segments
            .iter()
            .flat_map(|s| s.coefficients.iter().map(|c| c.len().saturating_sub(1)))
            .max()
            .unwrap_or(0)
    }

    /// The segment containing `t` and the local time in it (the last
    /// segment for `t` at the very end).
    pub fn locate(&self, t: f64) -> Option<(usize, f64)> {
        if !(0.0..=self.total_time()).contains(&t) {
            return None;
        }
        let mut start = 0.0;
        for (j, s) in self.segments.iter().enumerate() {
            if t <= start + s.duration || j + 1 == self.segments.len() {
                return Some((j, (t - start).clamp(0.0, s.duration)));
            }
            start += s.duration;
        }
        None
    }

    /// The input values at time `t` (`None` outside `[0, total_time]`).
    pub fn eval(&self, t: f64) -> Option<Vec<f64>> {
        let (j, s) = self.locate(t)?;
        Some(
            self.segments[j]
                .coefficients
                .iter()
                .map(|c| c.iter().rev().fold(0.0, |acc, a| acc * s + a))
                .collect(),
        )
    }
}
