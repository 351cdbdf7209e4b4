//! The stages of one DOP853 step: `k_s = f(t + c_s h, y + h sum_j a_sj
//! k_j)`, the 8th-order solution and the extra stages of the dense output,
//! with a stage that is not finite reported as `(time, component)`.

use crate::error::OdeError;
use crate::tableau::{STAGES, coef};

/// Stage storage and scratch vectors.
pub(crate) struct Work {
    pub(crate) k: Vec<Vec<f64>>,
    pub(crate) ytmp: Vec<f64>,
    pub(crate) ynew: Vec<f64>,
}

impl Work {
    pub(crate) fn new(n: usize) -> Self {
        Work {
            k: vec![vec![0.0; n]; STAGES],
            ytmp: vec![0.0; n],
            ynew: vec![0.0; n],
        }
    }

    /// `k[s] = f(t, y)`; `Ok(Some(i))` if component `i` is not finite.
    pub(crate) fn eval<F>(
        &mut self,
        f: &mut F,
        s: usize,
        t: f64,
        y: &[f64],
        nfev: &mut usize,
    ) -> Result<Option<usize>, OdeError>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), String>,
    {
        let out = &mut self.k[s];
        out.fill(0.0);
        *nfev += 1;
        f(t, y, out).map_err(|message| OdeError::Rhs { t, message })?;
        Ok(out.iter().position(|v| !v.is_finite()))
    }

    /// `k[12] = f(t_new, ynew)`; the time and component if not finite.
    pub(crate) fn eval_new<F>(
        &mut self,
        f: &mut F,
        t_new: f64,
        nfev: &mut usize,
    ) -> Result<Option<(f64, usize)>, OdeError>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), String>,
    {
        let ynew = std::mem::take(&mut self.ynew);
        let r = self.eval(f, 12, t_new, &ynew, nfev);
        self.ynew = ynew;
        Ok(r?.map(|i| (t_new, i)))
    }

    /// `ytmp = y + h sum_j a_sj k_j` for stage `s`.
    fn stage_state(&mut self, s: usize, y: &[f64], h: f64) {
        let row = coef::A[s];
        for (i, (ti, &yi)) in self.ytmp.iter_mut().zip(y).enumerate() {
            let mut acc = 0.0;
            for &(j, a) in row {
                acc += a * self.k[j][i];
            }
            *ti = yi + h * acc;
        }
    }

    /// Evaluates stages `range` at `t + c_s h`; the first non-finite stage
    /// is returned as `(time, component)`.
    fn run_stages<F>(
        &mut self,
        f: &mut F,
        range: std::ops::Range<usize>,
        t: f64,
        y: &[f64],
        h: f64,
        nfev: &mut usize,
    ) -> Result<Option<(f64, usize)>, OdeError>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), String>,
    {
        for s in range {
            self.stage_state(s, y, h);
            let ts = t + coef::C[s] * h;
            if let Some(i) = self.ytmp.iter().position(|v| !v.is_finite()) {
                return Ok(Some((ts, i)));
            }
            let ytmp = std::mem::take(&mut self.ytmp);
            let r = self.eval(f, s, ts, &ytmp, nfev);
            self.ytmp = ytmp;
            if let Some(i) = r? {
                return Ok(Some((ts, i)));
            }
        }
        Ok(None)
    }

    /// Stages 1..=11 of a step from `(t, y)` with `k[0] = f(t, y)`, and the
    /// 8th-order solution in `ynew`.
    pub(crate) fn stages<F>(
        &mut self,
        f: &mut F,
        t: f64,
        y: &[f64],
        h: f64,
        nfev: &mut usize,
    ) -> Result<Option<(f64, usize)>, OdeError>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), String>,
    {
        if let Some(bad) = self.run_stages(f, 1..12, t, y, h, nfev)? {
            return Ok(Some(bad));
        }
        // Row 12 of A is B.
        self.stage_state(12, y, h);
        std::mem::swap(&mut self.ytmp, &mut self.ynew);
        Ok(self
            .ynew
            .iter()
            .position(|v| !v.is_finite())
            .map(|i| (t + h, i)))
    }

    /// The three extra stages of the dense output (needs `k[12]`).
    pub(crate) fn dense_stages<F>(
        &mut self,
        f: &mut F,
        t: f64,
        y: &[f64],
        h: f64,
        nfev: &mut usize,
    ) -> Result<Option<(f64, usize)>, OdeError>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), String>,
    {
        self.run_stages(f, 13..16, t, y, h, nfev)
    }
}
