//! A check for demos: the superposition formulas `x(t) = Phi(g(t), x0)`
//! against direct integration (and the exact Möbius solution).

use std::fmt;

use lie_ode::Options;

use super::coefficients::Coefficients;
use super::general::{GeneralSolution, ReductionOptions};
use super::paths::integrate_projective;
use super::points::ProjectivePoint;
use crate::Controls;
use crate::Riccati;
use crate::error::{ParameterError, SystemError};

/// The agreement of a superposition formula with direct integration
/// ([`superposition_check`]).
#[derive(Clone, Debug, PartialEq)]
pub struct SuperpositionReport {
    /// The number of particular solutions used.
    pub known: usize,
    /// The sample times.
    pub t: Vec<f64>,
    /// `x(t)` from the superposition formula.
    pub superposition: Vec<ProjectivePoint>,
    /// `x(t)` by DOP853 in homogeneous coordinates.
    pub direct: Vec<ProjectivePoint>,
    /// The relative tolerance of the direct integrations.
    pub rtol: f64,
    /// The largest chordal distance between the two.
    pub max_error_vs_direct: f64,
    /// The largest chordal distance of the superposition to the exact
    /// (Möbius) solution, for piecewise-constant controls.
    pub max_error_vs_exact: Option<f64>,
    /// How many times the direct solution passes through `x = ∞`.
    pub pole_crossings: usize,
}

impl SuperpositionReport {
    /// Whether both errors are at most `tol` and the path went through at
    /// least one pole.
    pub fn passed(&self, tol: f64) -> bool {
        self.max_error_vs_direct <= tol
            && self.max_error_vs_exact.is_none_or(|e| e <= tol)
            && self.pole_crossings > 0
    }
}

impl fmt::Display for SuperpositionReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let t1 = self.t.last().copied().unwrap_or(0.0);
        write!(
            f,
            "riccati: superposition from {} particular solution(s) ({} quadrature(s)) vs DOP853 on (p, q) (rtol {:.0e}) on [{}, {}], {} samples, {} pole crossing(s): max chordal error {:.2e}",
            self.known,
            3 - self.known.min(3),
            self.rtol,
            self.t.first().copied().unwrap_or(0.0),
            t1,
            self.t.len(),
            self.pole_crossings,
            self.max_error_vs_direct,
        )?;
        if let Some(e) = self.max_error_vs_exact {
            write!(f, ", vs exact {e:.2e}")?;
        }
        if let (Some(s), Some(d)) = (self.superposition.last(), self.direct.last()) {
            write!(f, "; x({t1}) = {s} (superposition), {d} (direct)")?;
        }
        Ok(())
    }
}

/// Solves the Riccati equation with coefficients `controls` from `x0` over
/// `[0, T]` two ways and compares them at `samples + 1` times: the
/// superposition formula from the particular solutions starting at
/// `initials` (1 to 3 points; each integrated by [`integrate_projective`]
/// at `rtol`), and direct integration of `x0` at the same `rtol`; for
/// piecewise-constant controls also against the exact Möbius solution.
///
/// # Errors
///
/// [`ParameterError::ParticularSolutions`] for 0 or more than 3 initial points, and
/// the errors of the integrations and reductions.
pub fn superposition_check(
    controls: &Controls,
    x0: ProjectivePoint,
    initials: &[ProjectivePoint],
    samples: usize,
    rtol: f64,
) -> Result<SuperpositionReport, SystemError> {
    if initials.is_empty() || initials.len() > 3 {
        return Err(ParameterError::ParticularSolutions(initials.len()).into());
    }
    let b = Coefficients::controls(controls)?;
    let total = controls.total_time();
    let times = crate::sample_times(total, samples);
    let opts = Options {
        rtol,
        atol: rtol * 1e-2,
        max_steps: 1_000_000,
        ..Options::default()
    };
    let paths = initials
        .iter()
        .map(|&p| integrate_projective(&b, 0.0, p, total, &opts))
        .collect::<Result<Vec<_>, _>>()?;
    let g = match paths.as_slice() {
        [a] => GeneralSolution::from_one(&b, a, 0.0, &times, &ReductionOptions::default())?,
        [a, c] => GeneralSolution::from_two(&b, a, c, 0.0, &times, &ReductionOptions::default())?,
        [a, c, d] => GeneralSolution::from_three(a, c, d, 0.0, &times)?,
        _ => unreachable!("checked above"),
    };
    let superposition = g.solve(x0);
    let direct = integrate_projective(&b, 0.0, x0, total, &opts)?.sample(&times)?;
    let max_error_vs_direct = superposition
        .iter()
        .zip(&direct)
        .fold(0.0f64, |m, (a, b)| m.max(a.chordal_distance(b)));
    let max_error_vs_exact = match Riccati.exact_projective(x0, controls, &times) {
        Ok(exact) => Some(
            superposition
                .iter()
                .zip(&exact)
                .fold(0.0f64, |m, (a, b)| m.max(a.chordal_distance(b))),
        ),
        Err(SystemError::NoExact(_)) => None,
        Err(e) => return Err(e),
    };
    let pole_crossings = direct
        .windows(2)
        .filter(|w| (w[0].q > 0.0) != (w[1].q > 0.0) && w[0].q != 0.0)
        .count();
    Ok(SuperpositionReport {
        known: initials.len(),
        t: times,
        superposition,
        direct,
        rtol,
        max_error_vs_direct,
        max_error_vs_exact,
        pole_crossings,
    })
}

/// The demo case: `x' = 1 + x^2` on `[0, 3]` from `x0 = 0` (`x = tan t`, a
/// pole at `t = pi/2`), with the particular solutions from `1`, `-1`, `2`
/// (the first `known` of them), 300 samples, rtol `1e-12`.
///
/// # Errors
///
/// As [`superposition_check`].
pub fn pole_example(known: usize) -> Result<SuperpositionReport, SystemError> {
    let u = Controls::constant(&[(3.0, vec![1.0, 0.0, 1.0])])?;
    let initials = [1.0, -1.0, 2.0]
        .iter()
        .take(known)
        .map(|&x| ProjectivePoint::affine(x))
        .collect::<Result<Vec<_>, _>>()?;
    superposition_check(&u, ProjectivePoint::affine(0.0)?, &initials, 300, 1e-12)
}
