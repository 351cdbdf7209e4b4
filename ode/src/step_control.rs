//! Step-size control: the options of the integrator, their validation, the
//! initial step of Hairer's `HINIT` and DOP853's error measure.
//!
//! A step of size `h` is accepted when the scaled error `err <= 1`, where
//! `err = err5^2 / sqrt(err5^2 + 0.01 err3^2)` combines the embedded 5th-
//! and 3rd-order estimators in RMS norms scaled by `sc_i = atol + rtol
//! max(|y_i|, |y_new,i|)`; the next step is `h / clamp(err^(1/8) / safety,
//! 1/fac_max, 1/fac_min)`, with no increase right after a rejection.

use crate::error::OdeError;
use crate::stages::Work;
use crate::tableau::coef;

/// Options of the adaptive integrator.
///
/// The defaults are those of `dop853.f` except for the tolerances:
/// `rtol = 1e-10`, `atol = 1e-12`, automatic first step, no step-size
/// limit, `max_steps = 100_000`, no dense output, `safety = 0.9`,
/// `fac_min = 0.333`, `fac_max = 6`.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Relative tolerance (`>= 0`, finite).
    pub rtol: f64,
    /// Absolute tolerance (`>= 0`, finite; `rtol` and `atol` not both 0).
    pub atol: f64,
    /// Magnitude of the first trial step (`> 0`, finite); `None` chooses it
    /// as Hairer's `HINIT` does. The sign is that of `t1 - t0`.
    pub h0: Option<f64>,
    /// Largest step magnitude (`> 0`; `f64::INFINITY` for no limit).
    pub h_max: f64,
    /// Largest number of attempted (accepted or rejected) steps.
    pub max_steps: usize,
    /// Keep the 7th-order dense output (3 extra evaluations per step).
    pub dense: bool,
    /// Safety factor of the step-size controller (in `(0, 1]`).
    pub safety: f64,
    /// Smallest ratio `h_new / h` (in `(0, 1)`).
    pub fac_min: f64,
    /// Largest ratio `h_new / h` (`> 1`, finite).
    pub fac_max: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            rtol: 1e-10,
            atol: 1e-12,
            h0: None,
            h_max: f64::INFINITY,
            max_steps: 100_000,
            dense: false,
            safety: 0.9,
            fac_min: 0.333,
            fac_max: 6.0,
        }
    }
}

/// What the step hook of [`integrate_with`](crate::integrate_with) asks the integrator to do.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    /// Go on with the next step.
    Continue,
    /// Stop after this step; [`Solution::stopped`](crate::Solution::stopped) is then `true`.
    Stop,
}

pub(crate) fn check_options(o: &Options) -> Result<(), OdeError> {
    let bad = |name, value, requirement| {
        Err(OdeError::InvalidOption {
            name,
            value,
            requirement,
        })
    };
    if !(o.rtol.is_finite() && o.rtol >= 0.0) {
        return bad("rtol", o.rtol, "finite and >= 0");
    }
    if !(o.atol.is_finite() && o.atol >= 0.0) {
        return bad("atol", o.atol, "finite and >= 0");
    }
    if o.rtol == 0.0 && o.atol == 0.0 {
        return bad("atol", o.atol, "> 0 when rtol = 0");
    }
    if let Some(h0) = o.h0 {
        if !(h0.is_finite() && h0 > 0.0) {
            return bad("h0", h0, "finite and > 0");
        }
    }
    if o.h_max.is_nan() || o.h_max <= 0.0 {
        return bad("h_max", o.h_max, "> 0");
    }
    if !(o.safety > 0.0 && o.safety <= 1.0) {
        return bad("safety", o.safety, "in (0, 1]");
    }
    if !(o.fac_min > 0.0 && o.fac_min < 1.0) {
        return bad("fac_min", o.fac_min, "in (0, 1)");
    }
    if !(o.fac_max > 1.0 && o.fac_max.is_finite()) {
        return bad("fac_max", o.fac_max, "finite and > 1");
    }
    Ok(())
}

/// Hairer's `HINIT`: a first step from the sizes of `y0`, `f(t0, y0)` and
/// an estimate of the second derivative (one extra evaluation).
#[allow(clippy::too_many_arguments)]
pub(crate) fn initial_step<F>(
    f: &mut F,
    work: &mut Work,
    t: f64,
    y: &[f64],
    posneg: f64,
    h_max: f64,
    opts: &Options,
    nfev: &mut usize,
) -> Result<f64, OdeError>
where
    F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), String>,
{
    let n = y.len().max(1) as f64;
    let scale = |yi: f64| (opts.atol + opts.rtol * yi.abs()).max(f64::MIN_POSITIVE);
    let mut dnf = 0.0;
    let mut dny = 0.0;
    for (&yi, &fi) in y.iter().zip(&work.k[0]) {
        let sk = scale(yi);
        dnf += (fi / sk).powi(2);
        dny += (yi / sk).powi(2);
    }
    let (dnf, dny) = (dnf / n, dny / n);
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 || !(dny / dnf).is_finite() {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(h_max);
    // Explicit Euler step and the difference of the derivatives.
    for ((ti, &yi), &fi) in work.ytmp.iter_mut().zip(y).zip(&work.k[0]) {
        *ti = yi + posneg * h * fi;
    }
    let ytmp = work.ytmp.clone();
    let nonfinite = work.eval(f, 1, t + posneg * h, &ytmp, nfev)?.is_some();
    let mut der2 = 0.0;
    for ((&yi, &f0), &f1) in y.iter().zip(&work.k[0]).zip(&work.k[1]) {
        der2 += ((f1 - f0) / scale(yi)).powi(2);
    }
    let der2 = (der2 / n).sqrt() / h;
    let der12 = der2.max(dnf.sqrt());
    let h1 = if nonfinite || !der12.is_finite() {
        h * 1e-3
    } else if der12 <= 1e-15 {
        (h * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(1.0 / 8.0)
    };
    let h = (100.0 * h).min(h1).min(h_max);
    Ok(posneg * h.max(f64::MIN_POSITIVE))
}

impl Work {
    /// DOP853's error measure of the step just computed (`<= 1`: accept).
    pub(crate) fn error_norm(&self, y: &[f64], h: f64, rtol: f64, atol: f64) -> f64 {
        let n = y.len();
        if n == 0 {
            return 0.0;
        }
        let mut err5 = 0.0;
        let mut err3 = 0.0;
        for (i, (&yi, &yn)) in y.iter().zip(&self.ynew).enumerate() {
            let sk = (atol + rtol * yi.abs().max(yn.abs())).max(f64::MIN_POSITIVE);
            let mut e3 = 0.0;
            let mut e5 = 0.0;
            for j in 0..12 {
                let kj = self.k[j][i];
                e3 += (coef::B[j] - coef::BHH[j]) * kj;
                e5 += coef::ER[j] * kj;
            }
            err3 += (e3 / sk).powi(2);
            err5 += (e5 / sk).powi(2);
        }
        let mut deno = err5 + 0.01 * err3;
        if deno <= 0.0 {
            deno = 1.0;
        }
        let err = h.abs() * err5 * (1.0 / (n as f64 * deno)).sqrt();
        if err.is_nan() { f64::INFINITY } else { err }
    }
}
