//! Local paths: chained-form trajectories under polynomial controls.
//!
//! Between two states the controls are the exact steering of the chained
//! form (reached through the vehicle's feedback): polynomial chained inputs
//! `b1, b2` on one or more segments. On a segment the chained state is a
//! polynomial in the local time `s` ([`UPoly`]): `z1' = b1`, `z2' = b2`,
//! `z_(k+1)' = b1 z_k` up to `z_n` (the chained form in `R^n`), integrated
//! exactly (to rounding) by products and antiderivatives. The goal tree stores its edges
//! time-reversed, `b(t) -> -b(T - t)`: the same path backwards.

use lie_reduction::UPoly;

use crate::{ControlSegment, Controls, ControlsError, Input, InputKind, SteerOptions, SystemError};

use super::error::PlanError;
use super::planner::Planner;
use super::search::PlanStats;
use super::vehicle::VehicleState;

/// One segment of a chained-form trajectory: its inputs and the chained
/// state as polynomials in the local time.
#[derive(Clone, Debug)]
pub(super) struct Seg {
    pub(super) dur: f64,
    pub(super) b: [UPoly; 2],
    /// `z1..zn`.
    pub(super) z: Vec<UPoly>,
}

/// A chained-form trajectory from `z0` under polynomial controls.
#[derive(Clone, Debug)]
pub(super) struct Local {
    pub(super) segs: Vec<Seg>,
}

/// Chained-form controls made of `segments`.
pub(super) fn chained(segments: Vec<ControlSegment>) -> Result<Controls, ControlsError> {
    Controls::new(segments, Some(InputKind::Chained))
}

impl Local {
    pub(super) fn new(z0: VehicleState, controls: &Controls) -> Result<Local, PlanError> {
        let mut z = z0;
        let mut segs = Vec::with_capacity(controls.segments().len());
        for (k, seg) in controls.segments().iter().enumerate() {
            if seg.inputs().len() != 2 {
                return Err(PlanError::System(SystemError::Controls(ControlsError {
                    segment: k + 1,
                    input: 0,
                    detail: "the chained form of the vehicle has two inputs".into(),
                })));
            }
            let mut b: [UPoly; 2] = Default::default();
            for i in 0..2 {
                b[i] = match &seg.inputs()[i] {
                    Input::Poly(p) if !p.coeffs().is_empty() => p.clone(),
                    _ => {
                        return Err(PlanError::System(SystemError::Controls(ControlsError {
                            segment: k + 1,
                            input: i + 1,
                            detail: "the planner's local paths are polynomial".into(),
                        })));
                    }
                };
            }
            let mut zs = vec![b[0].integrate_from(z[0]), b[1].integrate_from(z[1])];
            for k in 2..z.len() {
                let next = b[0].mul(&zs[k - 1]).integrate_from(z[k]);
                zs.push(next);
            }
            let d = seg.duration();
            for (zk, p) in z.iter_mut().zip(&zs) {
                *zk = p.eval(d);
            }
            segs.push(Seg { dur: d, b, z: zs });
        }
        Ok(Local { segs })
    }

    /// The chained state at local time `s` of segment `k`.
    pub(super) fn at(&self, k: usize, s: f64) -> VehicleState {
        let z = &self.segs[k].z;
        let mut out = VehicleState::zeros(z.len());
        for (o, p) in out.iter_mut().zip(z) {
            *o = p.eval(s);
        }
        out
    }

    pub(super) fn end(&self) -> Option<VehicleState> {
        self.segs.last().map(|g| {
            let k = self.segs.len() - 1;
            self.at(k, g.dur)
        })
    }

    /// The controls up to local time `s` of segment `k` (`None` if empty).
    pub(super) fn prefix(&self, k: usize, s: f64) -> Option<Controls> {
        let inputs = |g: &Seg| vec![Input::Poly(g.b[0].clone()), Input::Poly(g.b[1].clone())];
        let mut segments: Vec<ControlSegment> = self.segs[..k]
            .iter()
            .map(|g| ControlSegment::new(g.dur, inputs(g)))
            .collect();
        if s > 0.0 {
            segments.push(ControlSegment::new(s, inputs(&self.segs[k])));
        }
        chained(segments).ok()
    }
}

impl Local {
    /// The controls from local time `s` of segment `k` to the end (`None`
    /// if empty).
    pub(super) fn suffix(&self, k: usize, s: f64) -> Option<Controls> {
        let inputs = |g: &Seg| vec![Input::Poly(g.b[0].clone()), Input::Poly(g.b[1].clone())];
        let g = &self.segs[k];
        let mut segments = Vec::new();
        if s < g.dur {
            segments.push(ControlSegment::new(
                g.dur - s,
                vec![Input::Poly(g.b[0].shift(s)), Input::Poly(g.b[1].shift(s))],
            ));
        }
        segments.extend(
            self.segs[k + 1..]
                .iter()
                .map(|g| ControlSegment::new(g.dur, inputs(g))),
        );
        if segments.is_empty() {
            return None;
        }
        chained(segments).ok()
    }

    /// The controls of segment `k` from local time `s0` to `s1` (`None` if
    /// empty).
    pub(super) fn piece(&self, k: usize, s0: f64, s1: f64) -> Option<Controls> {
        let g = &self.segs[k];
        let u = vec![Input::Poly(g.b[0].shift(s0)), Input::Poly(g.b[1].shift(s0))];
        chained(vec![ControlSegment::new(s1 - s0, u)]).ok()
    }
}

/// The time-reversed controls `-b(T - t)`: the same path, backwards.
pub(super) fn reversed(c: &Controls) -> Option<Controls> {
    let segments = c
        .segments()
        .iter()
        .rev()
        .map(|g| {
            let u = g
                .inputs()
                .iter()
                .map(|u| match u {
                    Input::Poly(p) => Input::Poly(p.shift(g.duration()).reflect().scale(-1.0)),
                    other => other.clone(),
                })
                .collect();
            ControlSegment::new(g.duration(), u)
        })
        .collect();
    chained(segments).ok()
}

/// The controls of `parts`, one after the other.
pub(super) fn concat(parts: &[Controls]) -> Result<Controls, ControlsError> {
    chained(
        parts
            .iter()
            .flat_map(|c| c.segments().iter().cloned())
            .collect(),
    )
}

impl Planner {
    /// The local path from `a` to `b`: with `wheels = Some((pa, pb))`, the
    /// wheels first turn in place from `a`'s steering angle to `pa` (`b1 =
    /// 0`, `b2` constant: an exact chained control that does not move the
    /// car's footprint, but turns the trailer's tractor about the hitch),
    /// the exact steering goes to `b` with steering angle `pb`,
    /// and the wheels turn in place to `b`'s (`None` for a vehicle without
    /// a steering angle).
    pub(super) fn steer(
        &self,
        a: &VehicleState,
        b: &VehicleState,
        wheels: Option<(f64, f64)>,
        stats: &mut PlanStats,
    ) -> Option<Local> {
        let Some((pa, pb)) = wheels else {
            return self.steer_plain(a, b, stats);
        };
        if !self.vehicle.has_angle() {
            return None;
        }
        let (mut a2, mut b2) = (*a, *b);
        (a2[3], b2[3]) = (pa, pb);
        let mid = self.steer_plain(&a2, &b2, stats)?;
        let mut parts = Vec::new();
        let za = self.z(a);
        let turn = |from: &VehicleState, to: &VehicleState| {
            chained(vec![ControlSegment::constant(
                1.0,
                &[0.0, self.z(to)[1] - self.z(from)[1]],
            )])
            .ok()
        };
        if pa != a[3] {
            parts.push(turn(a, &a2)?);
        }
        parts.push(mid.prefix(mid.segs.len(), 0.0)?);
        if pb != b[3] {
            parts.push(turn(&b2, b)?);
        }
        Local::new(za, &concat(&parts).ok()?).ok()
    }

    /// Exact steering in chained coordinates.
    fn steer_plain(
        &self,
        a: &VehicleState,
        b: &VehicleState,
        stats: &mut PlanStats,
    ) -> Option<Local> {
        stats.steer_calls += 1;
        let opts = SteerOptions::default();
        let (za, zb) = (self.z(a), self.z(b));
        // The chained form in R^n is invariant under translations of z1
        // and zn and under the dilations z1 -> z1 / mu, zk -> mu^(n-1-k)
        // zk (k = 2..n; for n = 4: (z1 / mu, mu z2, z3, z4 / mu)) with
        // inputs (b1 / mu, mu^(n-3) b2): steer the translated, dilated
        // problem with |dz1| = 1, on which the steering is one polynomial
        // segment, and map the controls back.
        let n = za.len();
        let d = zb[0] - za[0];
        let mu = d.abs().clamp(1e-3, 1.0);
        let power = |k: usize| mu.powi(n as i32 - 1 - k as i32);
        let (mut wa, mut wb) = (za, zb);
        (wa[0], wb[0]) = (0.0, d / mu);
        for k in 2..n {
            (wa[k - 1], wb[k - 1]) = (za[k - 1] * power(k), zb[k - 1] * power(k));
        }
        (wa[n - 1], wb[n - 1]) = (0.0, (zb[n - 1] - za[n - 1]) / mu);
        let b2_scale = mu.powi(n as i32 - 3);
        let scaled = |c: &Controls| {
            let segments = c
                .segments()
                .iter()
                .map(|g| {
                    let u = g
                        .inputs()
                        .iter()
                        .enumerate()
                        .map(|(i, u)| match u {
                            Input::Poly(p) => {
                                let f = if i == 0 { mu } else { 1.0 / b2_scale };
                                Input::Poly(p.scale(f))
                            }
                            other => other.clone(),
                        })
                        .collect();
                    ControlSegment::new(g.duration(), u)
                })
                .collect();
            Controls::new(segments, c.kind()).ok()
        };
        let r = self.steerer.steer(&wa, &wb, &opts);
        match r
            .ok()
            .and_then(|r| scaled(&r.controls))
            .and_then(|c| Local::new(za, &c).ok())
        {
            Some(l) => Some(l),
            None => {
                stats.steer_failures += 1;
                None
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Feedback, KinematicCar, Method, SimOptions, chained_coordinates, simulate};

    #[test]
    fn polynomial_evaluation_matches_the_exact_simulation() {
        let car = KinematicCar::new(2.7).unwrap();
        let u = Controls::from_json(
            r#"{"inputs": "chained", "segments": [{"duration": 1.5, "u": [1.2, {"poly": [0.1, -0.3, 0.2]}]},
                                                    {"duration": 0.7, "u": [-0.8, {"poly": [0.05]}]}]}"#,
        )
        .unwrap();
        let x0 = [1.0, 2.0, 0.2, -0.1];
        let sim = simulate(&car, &x0, &u, &SimOptions::new(Method::Exact)).unwrap();
        let z0 = chained_coordinates(2.7, &x0);
        let loc = Local::new(z0.into(), &u).unwrap();
        let z = loc.end().unwrap();
        let back = car.from_new(&z).unwrap();
        for (a, b) in back.iter().zip(sim.final_state()) {
            assert!((a - b).abs() < 1e-12, "{back:?} {:?}", sim.final_state());
        }
        // Reversal: back to x0.
        let rev = Local::new(z, &reversed(&u).unwrap()).unwrap();
        let z1 = rev.end().unwrap();
        for (a, b) in z1.iter().zip(&z0) {
            assert!((a - b).abs() < 1e-12);
        }
    }
}
