//! The solution of an integration and its dense output.
//!
//! DOP853's continuous extension of order 7: on an accepted step from
//! `(t, y)` of size `h`, `u(t + s h) = r0 + s (r1 + (1-s) (r2 + s (r3 +
//! (1-s) (r4 + s (r5 + (1-s) (r6 + s r7))))))` with coefficients `r_m` from
//! the 16 stages (3 of them evaluated for the dense output alone); `u` is
//! exact at both ends of the step and has local error `O(h^8)`.

use crate::stages::Work;
use crate::tableau::{DENSE_COEFFS, coef};

/// The result of an integration: final state, statistics, and (when asked
/// for) the dense output.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// Final time (`t1`, or the time of the step after which the hook of
    /// [`integrate_with`](crate::integrate_with) stopped the integration).
    pub t: f64,
    /// State at [`Solution::t`].
    pub y: Vec<f64>,
    /// Number of accepted steps.
    pub accepted_steps: usize,
    /// Number of rejected steps (error test failed or non-finite stage).
    pub rejected_steps: usize,
    /// Number of right-hand side evaluations.
    pub evaluations: usize,
    /// Whether the hook of [`integrate_with`](crate::integrate_with) stopped the integration
    /// before `t1`.
    pub stopped: bool,
    pub(crate) dense: Option<Dense>,
}

/// Piecewise polynomial dense output: `times` has one entry more than
/// there are steps; step `i` covers `[times[i], times[i + 1]]`, was taken
/// with step `hs[i]` and has `8 n` coefficients at `coeffs[8 n i ..]`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Dense {
    pub(crate) n: usize,
    pub(crate) times: Vec<f64>,
    pub(crate) hs: Vec<f64>,
    pub(crate) coeffs: Vec<f64>,
    pub(crate) y0: Vec<f64>,
}

impl Dense {
    fn new(t0: f64, y0: &[f64]) -> Self {
        Dense {
            n: y0.len(),
            times: vec![t0],
            hs: Vec::new(),
            coeffs: Vec::new(),
            y0: y0.to_vec(),
        }
    }

    pub(crate) fn eval_into(&self, t: f64, out: &mut [f64]) -> bool {
        let n = self.n;
        if out.len() != n || !t.is_finite() {
            return false;
        }
        let (first, last) = match (self.times.first(), self.times.last()) {
            (Some(&a), Some(&b)) => (a, b),
            _ => return false,
        };
        let (lo, hi) = if first <= last {
            (first, last)
        } else {
            (last, first)
        };
        if t < lo || t > hi {
            return false;
        }
        if self.hs.is_empty() {
            out.copy_from_slice(&self.y0);
            return true;
        }
        let dir = if last >= first { 1.0 } else { -1.0 };
        // Number of breakpoints at or before t in the direction of
        // integration; the step is the one starting at the last of them.
        let idx = self.times.partition_point(|&ti| (ti - t) * dir <= 0.0);
        let step = idx.saturating_sub(1).min(self.hs.len() - 1);
        let s = (t - self.times[step]) / self.hs[step];
        let s1 = 1.0 - s;
        let r = &self.coeffs[DENSE_COEFFS * n * step..DENSE_COEFFS * n * (step + 1)];
        for (i, o) in out.iter_mut().enumerate() {
            let c = |m: usize| r[m * n + i];
            let par = c(4) + s * (c(5) + s1 * (c(6) + s * c(7)));
            *o = c(0) + s * (c(1) + s1 * (c(2) + s * (c(3) + s1 * par)));
        }
        true
    }
}

impl Solution {
    /// The solution at the start `(t0, y0)`, before any step, with an empty
    /// dense output when `dense`.
    pub(crate) fn start(t0: f64, y0: &[f64], dense: bool) -> Solution {
        Solution {
            t: t0,
            y: y0.to_vec(),
            accepted_steps: 0,
            rejected_steps: 0,
            evaluations: 0,
            stopped: false,
            dense: dense.then(|| Dense::new(t0, y0)),
        }
    }

    /// Whether the solution carries a dense output ([`Options::dense`](crate::Options::dense)).
    pub fn has_dense_output(&self) -> bool {
        self.dense.is_some()
    }

    /// Initial time of the integration, if the dense output was kept.
    pub fn t_start(&self) -> Option<f64> {
        self.dense.as_ref().and_then(|d| d.times.first().copied())
    }

    /// The state at time `t` from the 7th-order continuous extension of
    /// DOP853 (local error `O(h^8)`; exact at the step points).
    ///
    /// `None` without dense output or when `t` lies outside the interval
    /// integrated (either direction of integration is fine).
    pub fn eval(&self, t: f64) -> Option<Vec<f64>> {
        let d = self.dense.as_ref()?;
        let mut out = vec![0.0; d.n];
        d.eval_into(t, &mut out).then_some(out)
    }

    /// Like [`Solution::eval`], writing into `out`, without allocating.
    /// Returns `false` (and leaves `out` unspecified) without dense output,
    /// when `t` lies outside the interval integrated, or when `out` does
    /// not have the dimension of the state.
    pub fn eval_into(&self, t: f64, out: &mut [f64]) -> bool {
        self.dense.as_ref().is_some_and(|d| d.eval_into(t, out))
    }

    /// `n + 1` equally spaced pairs `(t, y(t))` from the initial to the
    /// final time (both included exactly; for `n = 0` only the initial
    /// point). Empty without dense output.
    pub fn sample(&self, n: usize) -> Vec<(f64, Vec<f64>)> {
        let Some(d) = self.dense.as_ref() else {
            return Vec::new();
        };
        let (Some(&a), Some(&b)) = (d.times.first(), d.times.last()) else {
            return Vec::new();
        };
        let mut out = Vec::with_capacity(n.min(1 << 16) + 1);
        for i in 0..=n {
            let t = if i == 0 {
                a
            } else if i == n {
                b
            } else {
                a + (b - a) * (i as f64 / n as f64)
            };
            let mut y = vec![0.0; d.n];
            if d.eval_into(t, &mut y) {
                out.push((t, y));
            }
        }
        out
    }
}

impl Work {
    /// Appends the dense-output coefficients of the accepted step from
    /// `(t, y)` of size `h` ending at `t_new` (`ynew`, `k[12]` and, for
    /// the dense output, `k[13..16]` are set).
    pub(crate) fn push_dense(&self, d: &mut Dense, y: &[f64], h: f64, t_new: f64) {
        let n = y.len();
        let base = d.coeffs.len();
        d.coeffs.resize(base + DENSE_COEFFS * n, 0.0);
        let r = &mut d.coeffs[base..];
        for i in 0..n {
            let ydiff = self.ynew[i] - y[i];
            let bspl = h * self.k[0][i] - ydiff;
            r[i] = y[i];
            r[n + i] = ydiff;
            r[2 * n + i] = bspl;
            r[3 * n + i] = ydiff - h * self.k[12][i] - bspl;
            for (m, dm) in coef::D.iter().enumerate() {
                let mut acc = 0.0;
                for (j, &dj) in dm.iter().enumerate() {
                    if dj != 0.0 {
                        acc += dj * self.k[j][i];
                    }
                }
                r[(4 + m) * n + i] = h * acc;
            }
        }
        d.times.push(t_new);
        d.hs.push(h);
    }
}
