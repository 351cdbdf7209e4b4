//! The minimum-energy problem of the Brockett integrator in closed form
//! (Dido's problem).
//!
//! Left translation by the start, `(xi, eta, zeta) = (x - x0, y - y0,
//! z - z0 - x0 y + y0 x)`, keeps the equations (`zeta' = xi u2 - eta u1`),
//! so the problem is to go from the origin to `(dx, dy, dz)` with
//! `dz = z1 - z0 - x0 y1 + y0 x1`. Along a planar curve from the origin,
//! `zeta(T) = int xi d eta - eta d xi` is twice the signed area between the
//! curve and its chord, and `int |u|^2 >= L^2 / T` with equality at constant
//! speed: the optimum is the shortest curve enclosing the area `|dz| / 2`
//! over the chord `c = |(dx, dy)|`, a circular arc (Dido). With half
//! central angle `theta in (0, pi)`, `|dz| = c^2 (2 theta - sin 2 theta) /
//! (4 sin^2 theta)` (increasing in `theta`, solved by bisection to
//! rounding), length `L = c theta / sin theta`, cost `L^2 / T`; the controls
//! turn at the constant rate `omega = 2 theta / T` (the central momentum
//! `mu_3`), counter-clockwise when `dz > 0`. `c = 0` is the full circle
//! (cost `2 pi |dz| / T`), `dz = 0` the straight chord.

use crate::{ControlSegment, Controls, Input};
use lie_reduction::UPoly;

/// The Dido arc from `x0` to `x1` over `[0, t]`: controls, the turning
/// rate `omega`, the speed and the initial heading.
pub(crate) struct DidoArc {
    pub controls: Controls,
    pub omega: f64,
    pub speed: f64,
    pub heading: f64,
}

/// `(2 theta - sin 2 theta) / (4 sin^2 theta)`, the area ratio of the arc.
fn area_ratio(theta: f64) -> f64 {
    let s = theta.sin();
    (2.0 * theta - (2.0 * theta).sin()) / (4.0 * s * s)
}

/// The optimal arc (see the module docs).
pub(crate) fn dido(x0: &[f64], x1: &[f64], t: f64) -> DidoArc {
    let (dx, dy) = (x1[0] - x0[0], x1[1] - x0[1]);
    let dz = x1[2] - x0[2] - x0[0] * x1[1] + x0[1] * x1[0];
    let c = dx.hypot(dy);
    let sgn = if dz >= 0.0 { 1.0 } else { -1.0 };
    let (theta, length) = if dz == 0.0 {
        (0.0, c)
    } else if c == 0.0 {
        let r = (dz.abs() / (2.0 * std::f64::consts::PI)).sqrt();
        (std::f64::consts::PI, 2.0 * std::f64::consts::PI * r)
    } else {
        let target = dz.abs() / (c * c);
        let (mut lo, mut hi) = (0.0f64, std::f64::consts::PI);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if area_ratio(mid) < target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let theta = 0.5 * (lo + hi);
        (theta, c * theta / theta.sin())
    };
    let speed = length / t;
    let omega = sgn * 2.0 * theta / t;
    let heading = if c == 0.0 {
        0.0
    } else {
        dy.atan2(dx) - sgn * theta
    };
    let (s, co) = heading.sin_cos();
    let inputs = if omega == 0.0 {
        vec![
            Input::Poly(UPoly::constant(speed * co)),
            Input::Poly(UPoly::constant(speed * s)),
        ]
    } else {
        // v cos(h + w t) = -v sin h sin(w t) + v cos h cos(w t), and
        // v sin(h + w t) = v cos h sin(w t) + v sin h cos(w t).
        vec![
            Input::Fourier {
                c0: 0.0,
                terms: vec![(omega, -speed * s, speed * co)],
            },
            Input::Fourier {
                c0: 0.0,
                terms: vec![(omega, speed * co, speed * s)],
            },
        ]
    };
    let controls = Controls::new(vec![ControlSegment::new(t, inputs)], None)
        .expect("the arc's controls are finite");
    DidoArc {
        controls,
        omega,
        speed,
        heading,
    }
}
