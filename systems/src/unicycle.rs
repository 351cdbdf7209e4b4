//! The unicycle on `SE(2)`.
//!
//! `x' = v cos(theta), y' = v sin(theta), theta' = omega`: the left action
//! of `SE(2)` on itself. For piecewise-constant inputs its solution is
//! exact in closed form: on a segment of length `s` the path is an arc,
//! `theta(s) = theta0 + omega s` and `(x, y)(s) = (x0, y0) + v s
//! sinc(omega s / 2) (cos, sin)(theta0 + omega s / 2)` (a straight line when
//! `omega = 0`). The angle is wrapped to `(-pi, pi]` on output.
//!
//! # Examples
//!
//! ```
//! use lie_systems::{Controls, Method, SimOptions, Unicycle, simulate};
//!
//! let u = Controls::constant(&[(std::f64::consts::PI, vec![1.0, 1.0])]).unwrap();
//! let t = simulate(&Unicycle, &[0.0, 0.0, 0.0], &u, &SimOptions::new(Method::Exact)).unwrap();
//! // Half a circle of radius 1: ends at (0, 2), heading pi.
//! let x = t.final_state();
//! assert!(x[0].abs() < 1e-15 && (x[1] - 2.0).abs() < 1e-15);
//! ```

use crate::controls::{Controls, Input};
use crate::error::SystemError;
use crate::rigid_body::wrap_angle;
use crate::system::ControlSystem;

/// The unicycle (see the module docs).
#[derive(Clone, Copy, Debug, Default)]
pub struct Unicycle;

fn sinc(a: f64) -> f64 {
    if a.abs() < 1e-4 {
        1.0 - a * a / 6.0
    } else {
        a.sin() / a
    }
}

/// The state after local time `s` under constant `(v, omega)` from `x`.
pub fn arc(x: &[f64], v: f64, omega: f64, s: f64) -> [f64; 3] {
    let mid = x[2] + omega * s / 2.0;
    let r = v * s * sinc(omega * s / 2.0);
    [x[0] + r * mid.cos(), x[1] + r * mid.sin(), x[2] + omega * s]
}

impl ControlSystem for Unicycle {
    fn name(&self) -> String {
        "unicycle".into()
    }
    fn state_names(&self) -> Vec<String> {
        vec!["x".into(), "y".into(), "theta".into()]
    }
    fn input_names(&self) -> Vec<String> {
        vec!["v".into(), "omega".into()]
    }
    fn domain(&self) -> String {
        "R^2 x S^1 (theta wrapped to (-pi, pi])".into()
    }
    fn check_state(&self, _x: &[f64]) -> Result<(), String> {
        Ok(())
    }
    fn rhs(&self, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), String> {
        dx[0] = u[0] * x[2].cos();
        dx[1] = u[0] * x[2].sin();
        dx[2] = u[1];
        Ok(())
    }
    fn periodic_coordinates(&self) -> Vec<usize> {
        vec![2]
    }
    fn normalize(&self, x: &mut [f64]) {
        x[2] = wrap_angle(x[2]);
    }
    fn exact_states(
        &self,
        x0: &[f64],
        controls: &Controls,
        times: &[f64],
    ) -> Result<Vec<Vec<f64>>, SystemError> {
        controls.check_arity(2)?;
        let mut consts = Vec::new();
        for (j, s) in controls.segments.iter().enumerate() {
            let mut c = [0.0; 2];
            for (k, u) in s.u.iter().enumerate() {
                match u {
                    Input::Poly(p) if p.len() == 1 => c[k] = p[0],
                    _ => {
                        return Err(SystemError::Unsupported(format!(
                            "the unicycle's exact solution needs piecewise-constant inputs (segment {}, input {} is not constant); use --method direct",
                            j + 1,
                            k + 1
                        )));
                    }
                }
            }
            consts.push(c);
        }
        let mut out = Vec::with_capacity(times.len());
        let mut x = x0.to_vec();
        let mut start = 0.0;
        let mut ti = 0;
        for (j, s) in controls.segments.iter().enumerate() {
            let last = j + 1 == controls.segments.len();
            let end = start + s.duration;
            while ti < times.len() && (times[ti] <= end || last) {
                let local = (times[ti] - start).clamp(0.0, s.duration);
                out.push(arc(&x, consts[j][0], consts[j][1], local).to_vec());
                ti += 1;
            }
            x = arc(&x, consts[j][0], consts[j][1], s.duration).to_vec();
            start = end;
        }
        Ok(out)
    }
}
