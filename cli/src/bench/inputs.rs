//! The random inputs of the suite and the exact rational reference its
//! errors are measured against.

use std::collections::HashMap;

use lie_core::{Poly, Rational, Var};
use lie_systems::{Controls, Input, LieSystem, SeededRng};

use crate::CliError;

/// Piecewise-quadratic controls on longer segments: trajectories of high
/// degree in time, which no fixed-order Runge-Kutta method integrates
/// exactly.
pub(super) fn random_quadratic_controls(
    rng: &mut SeededRng,
    segments: usize,
) -> Result<Controls, CliError> {
    Ok(rng.dyadic_controls(segments, 2, 2, [0.5, 1.0])?)
}

/// Piecewise-constant controls on short segments (dyadic values).
pub(super) fn random_controls(rng: &mut SeededRng, segments: usize) -> Result<Controls, CliError> {
    Ok(rng.dyadic_controls(segments, 2, 0, [0.0625, 0.25])?)
}

/// The exact final state in rational arithmetic (controls and `x0` must
/// be dyadic, as those of [`random_controls`] are).
pub(super) fn exact_reference(
    ls: &LieSystem,
    x0: &[f64],
    controls: &Controls,
) -> Result<Vec<f64>, CliError> {
    let degree = controls.degree().ok_or_else(|| {
        CliError::Check("the rational reference needs polynomial controls".into())
    })?;
    let prop = ls.propagator(degree)?;
    let closed = prop.closed_form();
    let d = closed.len();
    let q = |x: f64| -> Rational {
        let scaled = (x * 1024.0).round() as i64;
        Rational::new(scaled, 1024)
    };
    let mut v: Vec<Rational> = vec![Rational::ZERO; d];
    let inputs = ls.wei_norman().inputs().to_vec();
    for seg in controls.segments() {
        let mut map: HashMap<Var, Rational> = HashMap::new();
        for (i, vi) in v.iter().enumerate() {
            map.insert(Var::new(&format!("w{}", i + 1)), vi.clone());
        }
        for (k, &a) in inputs.iter().enumerate() {
            let coeffs = match &seg.inputs()[k] {
                Input::Poly(p) => p.coeffs(),
                Input::Fourier { .. } => &[],
            };
            for j in 0..=degree {
                map.insert(
                    Var::new(&format!("c{}_{j}", a + 1)),
                    q(coeffs.get(j).copied().unwrap_or(0.0)),
                );
            }
        }
        map.insert(Var::new("s"), q(seg.duration()));
        v = closed
            .iter()
            .map(|p| p.eval_exact(&map).as_constant().expect("all variables set"))
            .collect();
    }
    let action = ls.action();
    let mut map: HashMap<Var, Rational> = HashMap::new();
    for (g, vi) in action.group_vars().iter().zip(&v) {
        map.insert(*g, -vi);
    }
    for (s, x) in action.state().iter().zip(x0) {
        map.insert(*s, q(*x));
    }
    Ok(action
        .formulas()
        .iter()
        .map(|p: &Poly| {
            p.eval_exact(&map)
                .as_constant()
                .expect("all variables set")
                .to_f64()
        })
        .collect())
}
