//! Exact solutions for given controls: the compiled propagator of
//! [`crate::quadrature`] applied segment after segment.
//!
//! For controls polynomial on each segment (of degree at most the
//! propagator's), `v` at the end of segment `j` is the closed form
//! `v_(j+1) = F(v_j, c_j, duration_j)`; [`Propagator::integrate`] keeps
//! every `v_j`, so that [`ExactSolution::eval`] gives `v(t)` exactly at any
//! `t` by one more evaluation in the segment containing `t`;
//! [`Propagator::propagate_controls`] only computes the final `v`, many
//! segments at a time and without allocation.
//!
//! # Examples
//!
//! ```
//! use lie_core::catalogue;
//! use lie_reduction::{Controls, Propagator, WeiNorman};
//!
//! let wn = WeiNorman::builder(&catalogue::rigid_body()).inputs(&[0, 1]).build().unwrap();
//! let prop = Propagator::new(&wn, 0).unwrap();
//! let u = Controls::constant(&[(1.0, vec![1.0, 1.0])]).unwrap();
//! assert_eq!(prop.integrate(&u).unwrap().eval(1.0).unwrap(), vec![1.0, 1.0, 0.5, 0.5]);
//! ```

use crate::controls::{ControlSegment, Controls};
use crate::error::ReductionError;
use crate::quadrature::{PropagationScratch, Propagator};

impl Propagator {
    /// Checks that `controls` fit: the system's number of inputs, every
    /// input polynomial of degree at most the propagator's.
    fn check_controls(&self, controls: &Controls) -> Result<(), ReductionError> {
        if controls.arity() != self.inputs.len() {
            return Err(ReductionError::Controls {
                segment: 0,
                detail: format!(
                    "{} inputs given, the system has {}",
                    controls.arity(),
                    self.inputs.len()
                ),
            });
        }
        for (j, seg) in controls.segments().iter().enumerate() {
            match seg.degree() {
                None => {
                    return Err(ReductionError::Controls {
                        segment: j + 1,
                        detail: "the exact propagator takes polynomial inputs, not Fourier series"
                            .into(),
                    });
                }
                Some(d) if d > self.degree => {
                    return Err(ReductionError::Controls {
                        segment: j + 1,
                        detail: format!("degree {d} above the propagator's {}", self.degree),
                    });
                }
                Some(_) => {}
            }
        }
        Ok(())
    }

    /// `v` after local time `s` of the polynomial segment `seg` (of degree
    /// at most the propagator's; other inputs count as zero) from `v0`, into
    /// `out`; `input` is a work buffer of [`Propagator::input_len`] values.
    /// No allocation.
    ///
    /// # Panics
    ///
    /// If a slice is too short.
    #[inline]
    pub fn propagate_segment_into(
        &self,
        v0: &[f64],
        seg: &ControlSegment,
        s: f64,
        input: &mut [f64],
        out: &mut [f64],
    ) {
        seg.coefficients_into(self.degree + 1, self.coefficient_area(input));
        self.step(v0, s, input, out);
    }

    /// `v` at the end of the piecewise-polynomial `controls` from `v0`, into
    /// `out`, through [`Propagator::propagate_segments`] (no allocation once
    /// `work` is big enough).
    ///
    /// # Errors
    ///
    /// [`ReductionError::Controls`] if the controls have the wrong arity, a
    /// Fourier input or a degree above the propagator's;
    /// [`ReductionError::Dimension`] for a `v0` or `out` of the wrong size.
    pub fn propagate_controls(
        &self,
        v0: &[f64],
        controls: &Controls,
        work: &mut PropagationScratch,
        out: &mut [f64],
    ) -> Result<(), ReductionError> {
        for (what, len) in [("v0", v0.len()), ("out", out.len())] {
            if len != self.n {
                return Err(ReductionError::Dimension {
                    what: what.into(),
                    expected: self.n,
                    got: len,
                });
            }
        }
        if controls.arity() != self.inputs.len() {
            return self.check_controls(controls);
        }
        let d1 = self.degree + 1;
        let segments = controls.segments();
        // The degrees are checked on the way (one pass over the controls);
        // on a segment that does not fit, the full check names it.
        let mut fits = true;
        self.propagate_segments(
            v0,
            segments.len(),
            |j, c| {
                let seg = &segments[j];
                fits &= seg.degree().is_some_and(|d| d < d1);
                seg.coefficients_into(d1, c);
                seg.duration()
            },
            work,
            out,
        );
        if fits {
            Ok(())
        } else {
            self.check_controls(controls)
        }
    }

    /// The exact solution for piecewise-polynomial controls from `v(0) = 0`.
    ///
    /// # Errors
    ///
    /// [`ReductionError::Controls`] if the controls have the wrong arity, a
    /// Fourier input or a degree above the propagator's.
    pub fn integrate(&self, controls: &Controls) -> Result<ExactSolution, ReductionError> {
        self.check_controls(controls)?;
        let mut input = vec![0.0; self.input_len()];
        let mut v = vec![0.0; self.n];
        let mut starts = Vec::with_capacity(controls.segments().len());
        let mut next = vec![0.0; self.n];
        for seg in controls.segments() {
            starts.push(v.clone());
            self.propagate_segment_into(&v, seg, seg.duration(), &mut input, &mut next);
            std::mem::swap(&mut v, &mut next);
        }
        Ok(ExactSolution {
            propagator: self.clone(),
            controls: controls.clone(),
            starts,
            end: v,
        })
    }
}

/// The exact Wei–Norman solution for given controls: `v(t)` at any time.
#[derive(Clone, Debug)]
pub struct ExactSolution {
    propagator: Propagator,
    controls: Controls,
    starts: Vec<Vec<f64>>,
    end: Vec<f64>,
}

impl ExactSolution {
    /// `v` at the final time.
    pub fn final_v(&self) -> &[f64] {
        &self.end
    }

    /// `v` at the start of each segment.
    pub fn segment_starts(&self) -> &[Vec<f64>] {
        &self.starts
    }

    /// `v(t)`, exactly, for `t` in `[0, total time]` (`None` outside).
    pub fn eval(&self, t: f64) -> Option<Vec<f64>> {
        if !(0.0..=self.controls.total_time()).contains(&t) {
            return None;
        }
        let (j, s) = self.controls.locate(t);
        let mut input = vec![0.0; self.propagator.input_len()];
        let mut out = vec![0.0; self.propagator.n];
        self.propagator.propagate_segment_into(
            &self.starts[j],
            &self.controls.segments()[j],
            s,
            &mut input,
            &mut out,
        );
        Some(out)
    }

    /// The controls.
    pub fn controls(&self) -> &Controls {
        &self.controls
    }
}
