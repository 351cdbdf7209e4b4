//! The coefficients `b(t) = (b0, b1, b2)` of a Riccati equation: smooth
//! in time, or a controls document smooth on each segment (split at the
//! breakpoints so that no integration or quadrature straddles a jump).

use std::fmt;

use crate::error::SystemError;
use crate::{Controls, ControlsError};

#[derive(Clone, Copy)]
enum Source<'a> {
    Smooth(&'a dyn Fn(f64) -> [f64; 3]),
    Controls(&'a Controls),
}

/// The coefficients `b(t) = (b0, b1, b2)` of a Riccati equation: a smooth
/// function of time ([`Coefficients::smooth`]), or a [`Controls`] document
/// with three inputs ([`Coefficients::controls`]), smooth on each segment
/// and evaluated in the segment's local time, so that integration and
/// quadrature never straddle a jump.
#[derive(Clone)]
pub struct Coefficients<'a> {
    source: Source<'a>,
    starts: Vec<f64>,
    end: f64,
}

impl fmt::Debug for Coefficients<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.source {
            Source::Smooth(_) => write!(f, "Coefficients::smooth(..)"),
            Source::Controls(c) => write!(f, "Coefficients::controls({c:?})"),
        }
    }
}

/// A piece of an interval on which the coefficients are smooth.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Piece {
    pub(crate) a: f64,
    pub(crate) b: f64,
    pub(crate) segment: Option<usize>,
}

impl<'a> Coefficients<'a> {
    /// Smooth coefficients on the whole line.
    pub fn smooth(f: &'a dyn Fn(f64) -> [f64; 3]) -> Coefficients<'a> {
        Coefficients {
            source: Source::Smooth(f),
            starts: Vec::new(),
            end: f64::INFINITY,
        }
    }

    /// The coefficients of a controls document on `[0, T]`.
    ///
    /// # Errors
    ///
    /// [`SystemError::Controls`] when the controls do not have three
    /// inputs.
    pub fn controls(c: &'a Controls) -> Result<Coefficients<'a>, SystemError> {
        c.check_arity(3)?;
        let mut starts = Vec::with_capacity(c.segments().len());
        let mut t = 0.0;
        for s in c.segments() {
            starts.push(t);
            t += s.duration();
        }
        Ok(Coefficients {
            source: Source::Controls(c),
            starts,
            end: t,
        })
    }

    /// The time span on which the coefficients are defined.
    pub fn span(&self) -> (f64, f64) {
        match self.source {
            Source::Smooth(_) => (f64::NEG_INFINITY, f64::INFINITY),
            Source::Controls(_) => (0.0, self.end),
        }
    }

    /// `b(t)` (left-continuous at the breakpoints of controls).
    ///
    /// # Errors
    ///
    /// [`SystemError::Controls`] naming the input when a value is not
    /// finite, or when `t` is outside [`Coefficients::span`].
    pub fn eval(&self, t: f64) -> Result<[f64; 3], SystemError> {
        let seg = match self.source {
            Source::Smooth(_) => None,
            Source::Controls(c) => Some(c.locate(t).0),
        };
        self.check_time(t)?;
        self.eval_on(seg, t)
    }

    pub(crate) fn check_time(&self, t: f64) -> Result<(), SystemError> {
        let (lo, hi) = self.span();
        let slack = 1e-12 * (1.0 + hi.abs().min(1e300));
        if !t.is_finite() || t < lo - slack || t > hi + slack {
            return Err(SystemError::Controls(ControlsError {
                segment: 0,
                input: 0,
                detail: format!(
                    "t = {t} is outside the time span [{lo}, {hi}] of the coefficients"
                ),
            }));
        }
        Ok(())
    }

    pub(crate) fn eval_on(&self, segment: Option<usize>, t: f64) -> Result<[f64; 3], SystemError> {
        let (b, seg) = match (self.source, segment) {
            (Source::Smooth(f), _) => (f(t), 0),
            (Source::Controls(c), Some(j)) => {
                let s = &c.segments()[j];
                let local = (t - self.starts[j]).clamp(0.0, s.duration());
                (
                    [
                        s.inputs()[0].eval(local),
                        s.inputs()[1].eval(local),
                        s.inputs()[2].eval(local),
                    ],
                    j + 1,
                )
            }
            (Source::Controls(c), None) => {
                let (j, local) = c.locate(t);
                let s = &c.segments()[j];
                (
                    [
                        s.inputs()[0].eval(local),
                        s.inputs()[1].eval(local),
                        s.inputs()[2].eval(local),
                    ],
                    j + 1,
                )
            }
        };
        if let Some(k) = b.iter().position(|v| !v.is_finite()) {
            return Err(SystemError::Controls(ControlsError {
                segment: seg,
                input: k + 1,
                detail: format!("b{k} = {} at t = {t} is not finite", b[k]),
            }));
        }
        Ok(b)
    }

    /// `[a, b]` (either direction) split at the breakpoints.
    pub(crate) fn pieces(&self, a: f64, b: f64) -> Result<Vec<Piece>, SystemError> {
        self.check_time(a)?;
        self.check_time(b)?;
        match self.source {
            Source::Smooth(_) => Ok(vec![Piece {
                a,
                b,
                segment: None,
            }]),
            Source::Controls(c) => {
                if a == b {
                    return Ok(vec![Piece {
                        a,
                        b,
                        segment: Some(c.locate(a).0),
                    }]);
                }
                let (lo, hi) = (a.min(b), a.max(b));
                let last = self.starts.len() - 1;
                let mut out = Vec::new();
                for (j, &s) in self.starts.iter().enumerate() {
                    // The first and last segments extend past the ends (by
                    // the slack of `check_time` at most).
                    let s = if j == 0 { f64::NEG_INFINITY } else { s };
                    let e = if j == last {
                        f64::INFINITY
                    } else {
                        self.starts[j + 1]
                    };
                    let (pa, pb) = (lo.max(s), hi.min(e));
                    if pb > pa {
                        out.push(Piece {
                            a: pa,
                            b: pb,
                            segment: Some(j),
                        });
                    }
                }
                if b < a {
                    out.reverse();
                    for p in &mut out {
                        std::mem::swap(&mut p.a, &mut p.b);
                    }
                }
                Ok(out)
            }
        }
    }
}
