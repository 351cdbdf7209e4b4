//! Batch propagation: many trajectories at once, in parallel.
//!
//! Monte Carlo studies and planners propagate many initial states under
//! many controls. [`final_states`] computes the exact final state of each
//! `(x0, controls)` pair with the compiled closed forms of a
//! [`LieSystem`] (no sampling), in parallel over a rayon pool of the
//! requested size; results come back in input order, one `Result` each,
//! so one bad input does not spoil the batch.
//!
//! Each trajectory goes through
//! [`Propagator::propagate_controls`](lie_reduction::Propagator::propagate_controls)
//! (the factored closed form, 16 segments side by side) in one pass over
//! its controls, through the propagator of the controls' degree. The buffers live per thread and are
//! reused from job to job and call to call; the batch's propagator is
//! fetched once and lent to the workers, so jobs take no lock and share
//! nothing mutable.
//!
//! # Examples
//!
//! ```
//! use lie_systems::{batch, Controls, RigidBody};
//!
//! let rb = RigidBody::new();
//! let ls = rb.lie_system();
//! let u = Controls::constant(&[(1.0, vec![1.0, 0.5])]).unwrap();
//! let jobs = vec![(vec![0.0, 0.0, 0.0], u.clone()), (vec![1.0, 0.0, 0.0], u)];
//! let out = batch::final_states(ls, &jobs, 2).unwrap();
//! assert_eq!(out.len(), 2);
//! assert!((out[0].as_ref().unwrap()[0] - 1.0).abs() < 1e-15);
//! ```

use std::cell::RefCell;
use std::sync::Arc;

use lie_reduction::PropagationScratch;
use lie_reduction::Propagator;
use rayon::prelude::*;

use crate::Controls;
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
    Worker::new(None).final_state(system, x0, controls)
}

thread_local! {
    /// The buffers of this thread's last worker, kept for the next one (so
    /// repeated calls and rayon's many small pieces do not allocate).
    static SCRATCH: RefCell<(PropagationScratch, Vec<f64>, Vec<f64>)> = RefCell::default();
}

/// The buffers and propagators of one worker, reused from job to job.
struct Worker<'a> {
    /// The propagator shared by the batch, and its degree.
    preset: Option<(usize, &'a Propagator)>,
    /// Other propagators by degree, fetched from the system on first use.
    props: Vec<Option<Arc<Propagator>>>,
    scratch: PropagationScratch,
    /// The Wei–Norman `v` of the last job.
    v: Vec<f64>,
    /// `v = 0`, the start of every job.
    origin: Vec<f64>,
}

impl Drop for Worker<'_> {
    fn drop(&mut self) {
        let buffers = (
            std::mem::take(&mut self.scratch),
            std::mem::take(&mut self.v),
            std::mem::take(&mut self.origin),
        );
        // (Not during thread teardown, when the slot may be gone.)
        let _ = SCRATCH.try_with(|s| *s.borrow_mut() = buffers);
    }
}

impl<'a> Worker<'a> {
    fn new(preset: Option<(usize, &'a Propagator)>) -> Worker<'a> {
        let (scratch, v, origin) = SCRATCH
            .try_with(|s| std::mem::take(&mut *s.borrow_mut()))
            .unwrap_or_default();
        Worker {
            preset,
            props: Vec::new(),
            scratch,
            v,
            origin,
        }
    }

    /// Makes sure the propagator of `degree` is at hand.
    fn fetch(&mut self, system: &LieSystem, degree: usize) -> Result<(), SystemError> {
        if matches!(self.preset, Some((d, _)) if d == degree) {
            return Ok(());
        }
        if self.props.len() <= degree {
            self.props.resize(degree + 1, None);
        }
        if self.props[degree].is_none() {
            self.props[degree] = Some(system.propagator(degree)?);
        }
        Ok(())
    }

    /// Propagates through the fetched propagator of `degree`, from `v = 0`
    /// into `self.v`.
    fn run(
        &mut self,
        system: &LieSystem,
        degree: usize,
        controls: &Controls,
    ) -> Result<(), SystemError> {
        let prop = match self.preset {
            Some((d, p)) if d == degree => p,
            _ => self.props[degree].as_deref().expect("fetched"),
        };
        let d = system.algebra().dim();
        self.origin.clear();
        self.origin.resize(d, 0.0);
        self.v.resize(d, 0.0);
        prop.propagate_controls(&self.origin, controls, &mut self.scratch, &mut self.v)?;
        Ok(())
    }

    /// [`final_state`], through the propagator of the controls' largest
    /// degree.
    fn final_state(
        &mut self,
        system: &LieSystem,
        x0: &[f64],
        controls: &Controls,
    ) -> Result<Vec<f64>, SystemError> {
        controls.check_arity(system.n_inputs())?;
        if x0.len() != system.state().len() {
            return Err(SystemError::Dimension {
                what: "x0".into(),
                expected: system.state().len(),
                found: x0.len(),
            });
        }
        match controls.degree() {
            Some(d) => {
                self.fetch(system, d)?;
                self.run(system, d, controls)?;
                Ok(system.point(&self.v, x0))
            }
            None => {
                let t = controls.total_time();
                Ok(system.solve(x0, controls, &[t])?.remove(0))
            }
        }
    }
}

/// [`final_state`] for every `(x0, controls)` job, on `threads` threads
/// (`0`: rayon's default), in input order.
///
/// # Errors
///
/// [`SystemError::ThreadPool`] if the thread pool cannot be built; each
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
/// [`SystemError::ThreadPool`] if the pool cannot be built.
pub fn pool(threads: usize) -> Result<rayon::ThreadPool, SystemError> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| SystemError::ThreadPool(e.to_string()))
}

/// [`final_states`] on an existing pool.
///
/// The propagator of the first job's degree is derived once, before the
/// parallel section, and lent to every worker; each worker keeps its
/// buffers (from one call to the next, per thread) and any other
/// propagator it needs, so the jobs share nothing mutable, take no lock
/// and allocate only their results.
pub fn final_states_in(
    pool: &rayon::ThreadPool,
    system: &LieSystem,
    jobs: &[(Vec<f64>, Controls)],
) -> Vec<Result<Vec<f64>, SystemError>> {
    // The first job's propagator, derived (or fetched) here, once, and
    // lent to every worker: no lock and no reference count per job.
    let shared = jobs
        .first()
        .and_then(|(_, c)| c.degree())
        .and_then(|d| Some((d, system.propagator(d).ok()?)));
    let preset = shared.as_ref().map(|(d, p)| (*d, &**p));
    pool.install(|| {
        jobs.par_iter()
            .with_min_len(4)
            .map_init(
                || Worker::new(preset),
                |worker, (x0, c)| worker.final_state(system, x0, c),
            )
            .collect()
    })
}
