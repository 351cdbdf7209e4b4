//! Sequences of quadratures.

use std::fmt;

use crate::error::ReductionError;

/// Why an equation `v_k'` cannot be solved by a quadrature at its turn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum QuadratureObstacle {
    /// `v_k'` depends on another `v_j` that no quadrature finds before it.
    DependsOnLater,
    /// `v_k'` depends on `v_k` itself (the exact nilpotent system, where
    /// each equation must be a plain quadrature).
    SelfDependent,
    /// `v_k'` is not affine in `v_k` (or its coefficient of `v_k` involves
    /// `v_k`).
    NonLinear,
    /// `v_k` enters an atom (`exp`, `sin`, `cos`) of its own equation.
    InAtom,
    /// The denominator `det M(v)` depends on `v_k`.
    InDenominator,
}

impl QuadratureObstacle {
    /// The obstacle of `v_k'` depending on `v_j` for the exact systems.
    pub(crate) fn depending_on(k: usize, j: usize) -> QuadratureObstacle {
        if k == j {
            QuadratureObstacle::SelfDependent
        } else {
            QuadratureObstacle::DependsOnLater
        }
    }
}

/// No sequence of quadratures solves the system: equation `v_k'`
/// (`equation = k`, a basis index) is blocked by `v_j` (`blocked_by = j`,
/// equal to `k` when the obstacle is `v_k` itself).
///
/// A Wei–Norman system `v' = f(v, b(t))` is integrable by quadratures when
/// its unknowns can be found one at a time: a sequence `k_1, k_2, ...` of
/// the basis indices such that `v_(k_i)'` involves only `v_(k_1) ..
/// v_(k_(i-1))` (then `v_(k_i)` is one quadrature) or, for the closed-form
/// systems, is `alpha v_(k_i) + beta` with `alpha`, `beta` in those (one
/// integrating factor). [`WeiNorman::quadrature_sequence`] and
/// [`ClosedFormWeiNorman::quadrature_sequence`] find such a sequence, or
/// name with a [`NoQuadratureSequence`] the equation that blocks it and why.
///
/// [`WeiNorman::quadrature_sequence`]: crate::WeiNorman::quadrature_sequence
/// [`ClosedFormWeiNorman::quadrature_sequence`]: crate::ClosedFormWeiNorman::quadrature_sequence
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct NoQuadratureSequence {
    /// The basis index `k` of the blocked equation `v_k'`.
    pub equation: usize,
    /// The basis index `j` of the `v_j` that blocks it.
    pub blocked_by: usize,
    /// Why.
    pub reason: QuadratureObstacle,
}

impl fmt::Display for NoQuadratureSequence {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (k, j) = (self.equation + 1, self.blocked_by + 1);
        match self.reason {
            QuadratureObstacle::DependsOnLater => write!(
                f,
                "v{k}' depends on v{j}, which no quadrature finds before it"
            ),
            QuadratureObstacle::SelfDependent => write!(f, "v{k}' depends on v{k} itself"),
            QuadratureObstacle::NonLinear
            | QuadratureObstacle::InAtom
            | QuadratureObstacle::InDenominator => {
                write!(f, "v{k}' is not linear in v{k} or has it in an atom")
            }
        }
    }
}

impl std::error::Error for NoQuadratureSequence {}

impl NoQuadratureSequence {
    /// The error of integrating by quadratures in the product order `order`
    /// (basis names), with a suggestion `hint`.
    pub(crate) fn into_error(self, order: String, hint: String) -> ReductionError {
        ReductionError::NotByQuadratures {
            order,
            var: self.equation + 1,
            depends: self.blocked_by + 1,
            reason: self.reason,
            hint,
        }
    }
}

/// Schedules the equations one at a time: at each turn the first `k` of
/// `preference` not yet scheduled for which `blocker(k, done)` is `None`.
/// When no equation can go next, the error is the first blocked one of that
/// turn (in `preference`).
pub(crate) fn schedule(
    preference: &[usize],
    blocker: impl Fn(usize, &[usize]) -> Option<(usize, QuadratureObstacle)>,
) -> Result<Vec<usize>, NoQuadratureSequence> {
    let mut done: Vec<usize> = Vec::with_capacity(preference.len());
    while done.len() < preference.len() {
        let mut stuck = None;
        let next = preference.iter().copied().find(|&k| {
            if done.contains(&k) {
                return false;
            }
            match blocker(k, &done) {
                Some((j, reason)) => {
                    stuck.get_or_insert(NoQuadratureSequence {
                        equation: k,
                        blocked_by: j,
                        reason,
                    });
                    false
                }
                None => true,
            }
        });
        match next {
            Some(k) => done.push(k),
            None => return Err(stuck.expect("some equation is left")),
        }
    }
    Ok(done)
}
