//! Batch propagation: many trajectories at once, in parallel.
//!
//! Monte Carlo studies and planners propagate many initial states under
//! many controls. [`final_states`] computes the exact final state of each
//! `(x0, controls)` pair with the compiled closed forms of a
//! [`LieSystem`] (no sampling, no allocation inside a segment), in
//! parallel over a rayon pool of the requested size; results come back in
//! input order, one `Result` each, so one bad input does not spoil the
//! batch.
//!
//! # Examples
//!
//! ```
//! use lie_systems::{batch, Controls, ControlSystem, RigidBody};
//!
//! let rb = RigidBody::new();
//! let ls = rb.lie_system().unwrap();
//! let u = Controls::constant(&[(1.0, vec![1.0, 0.5])]).unwrap();
//! let jobs = vec![(vec![0.0, 0.0, 0.0], u.clone()), (vec![1.0, 0.0, 0.0], u)];
//! let out = batch::final_states(ls, &jobs, 2).unwrap();
//! assert_eq!(out.len(), 2);
//! assert!((out[0].as_ref().unwrap()[0] - 1.0).abs() < 1e-15);
//! ```

use rayon::prelude::*;

use crate::controls::{Controls, Input};
use crate::error::SystemError;
use crate::lie_system::LieSystem;

/// The exact final state of `x0` under piecewise-polynomial `controls`,
/// through the compiled propagators (Fourier inputs go through
/// [`LieSystem::solve`]).
///
/// # Errors
///
/// As [`LieSystem::solve`].
pub fn final_state(
    system: &LieSystem,
    x0: &[f64],
    controls: &Controls,
) -> Result<Vec<f64>, SystemError> {
    controls.check_arity(system.n_inputs())?;
    if x0.len() != system.state().len() {
        return Err(SystemError::Dimension {
            what: "x0".into(),
            expected: system.state().len(),
            got: x0.len(),
        });
    }
    let polynomial = controls
        .segments
        .iter()
        .all(|s| s.u.iter().all(|u| matches!(u, Input::Poly(_))));
    if !polynomial {
        let t = controls.total_time();
        return Ok(system.solve(x0, controls, &[t])?.remove(0));
    }
    let degree = controls
        .segments
        .iter()
        .flat_map(|s| s.u.iter())
        .map(|u| match u {
            Input::Poly(c) => c.len() - 1,
            Input::Fourier { .. } => 0,
        })
        .max()
        .unwrap_or(0);
    let prop = system.propagator(degree)?;
    let d = system.algebra().dim();
    let mut v = vec![0.0; d];
    let mut next = vec![0.0; d];
    let mut input = vec![0.0; prop.input_len()];
    let mut coeffs: Vec<Vec<f64>> = vec![Vec::new(); system.n_inputs()];
    for seg in &controls.segments {
        for (c, u) in coeffs.iter_mut().zip(&seg.u) {
            if let Input::Poly(p) = u {
                c.clone_from(p);
            }
        }
        prop.propagate_into(&v, &coeffs, seg.duration, &mut input, &mut next);
        std::mem::swap(&mut v, &mut next);
    }
    Ok(system.point(&v, x0))
}

/// [`final_state`] for every `(x0, controls)` job, on `threads` threads
/// (`0`: rayon's default), in input order.
///
/// # Errors
///
/// [`SystemError::Unsupported`] if the thread pool cannot be built; each
/// job carries its own result.
pub fn final_states(
    system: &LieSystem,
    jobs: &[(Vec<f64>, Controls)],
    threads: usize,
) -> Result<Vec<Result<Vec<f64>, SystemError>>, SystemError> {
    Ok(final_states_in(&pool(threads)?, system, jobs))
}

/// A rayon pool with `threads` threads (`0`: rayon's default), to reuse
/// across calls of [`final_states_in`].
///
/// # Errors
///
/// [`SystemError::Unsupported`] if the pool cannot be built.
pub fn pool(threads: usize) -> Result<rayon::ThreadPool, SystemError> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| SystemError::Unsupported(format!("cannot build a thread pool: {e}")))
}

/// [`final_states`] on an existing pool.
pub fn final_states_in(
    pool: &rayon::ThreadPool,
    system: &LieSystem,
    jobs: &[(Vec<f64>, Controls)],
) -> Vec<Result<Vec<f64>, SystemError>> {
    // Derive the propagators once, outside the parallel section.
    if let Some((x0, c)) = jobs.first() {
        let _ = final_state(system, x0, c);
    }
    pool.install(|| {
        jobs.par_iter()
            .with_min_len(64)
            .map(|(x0, c)| final_state(system, x0, c))
            .collect()
    })
}
