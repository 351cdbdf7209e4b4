//! Path quality: the objective (length, gear changes, steering effort),
//! the rule on where the wheels may turn at standstill, and the measures
//! of a path computed from its controls.

use crate::gauss::unit_rule;
use crate::{Controls, Input};

use super::local::Local;
use super::planner::Planner;

/// What a path costs ([`PlanOptions::objective`](crate::PlanOptions::objective)):
/// `length + cusp_penalty * cusps + steering_weight * steering_effort`, in
/// metres (the length of the rear axle's path, the number of gear changes,
/// the total variation of the steering angle in radians).
///
/// # Examples
///
/// ```
/// use lie_systems::Objective;
///
/// assert_eq!(Objective::from_name("length").unwrap(), Objective::length());
/// assert!(Objective::from_name("cusps").unwrap().cusp_penalty > Objective::default().cusp_penalty);
/// assert!(Objective::from_name("fastest").is_none());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Objective {
    /// Metres a gear change costs.
    pub cusp_penalty: f64,
    /// Metres a radian of steering (moving or at standstill) costs.
    pub steering_weight: f64,
}

impl Default for Objective {
    /// The balanced objective: a gear change costs 1 m, a radian of
    /// steering 0.25 m.
    fn default() -> Self {
        Objective {
            cusp_penalty: 1.0,
            steering_weight: 0.25,
        }
    }
}

impl Objective {
    /// The names of [`Objective::from_name`].
    pub const NAMES: &'static [&'static str] = &["balanced", "length", "cusps", "steering"];

    /// Length only.
    pub fn length() -> Objective {
        Objective {
            cusp_penalty: 0.0,
            steering_weight: 0.0,
        }
    }

    /// Few gear changes first: a gear change costs 5 m.
    pub fn cusps() -> Objective {
        Objective {
            cusp_penalty: 5.0,
            steering_weight: 0.25,
        }
    }

    /// Little steering first: a radian of steering costs 2 m.
    pub fn steering() -> Objective {
        Objective {
            cusp_penalty: 1.0,
            steering_weight: 2.0,
        }
    }

    /// The objective of a name in [`Objective::NAMES`] (`balanced` is the
    /// default).
    pub fn from_name(name: &str) -> Option<Objective> {
        match name {
            "balanced" => Some(Objective::default()),
            "length" => Some(Objective::length()),
            "cusps" => Some(Objective::cusps()),
            "steering" => Some(Objective::steering()),
            _ => None,
        }
    }

    /// The cost of a path of these measures.
    pub fn cost(&self, length: f64, cusps: usize, steering_effort: f64) -> f64 {
        length + self.cusp_penalty * cusps as f64 + self.steering_weight * steering_effort
    }
}

/// Where the wheels may turn while the car stands
/// ([`PlanOptions::standstill`](crate::PlanOptions::standstill)).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Standstill {
    /// Anywhere along the path.
    Anywhere,
    /// Only where the car stops anyway: at a gear change (cusp), at the
    /// start and at the goal.
    #[default]
    AtStops,
    /// Never: the steering angle changes only while moving.
    Never,
}

impl Standstill {
    /// The names of [`Standstill::from_name`].
    pub const NAMES: &'static [&'static str] = &["anywhere", "stops", "never"];

    /// The rule of a name in [`Standstill::NAMES`].
    pub fn from_name(name: &str) -> Option<Standstill> {
        match name {
            "anywhere" => Some(Standstill::Anywhere),
            "stops" => Some(Standstill::AtStops),
            "never" => Some(Standstill::Never),
            _ => None,
        }
    }
}

/// The motion of one chained-form control segment.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Motion {
    /// Moving in gear `+1` (forwards, `b1 > 0`) or `-1`.
    Move(i8),
    /// Standing, the wheels turning (`b1 = 0`, `b2 != 0`).
    Turn,
    /// Standing still.
    Still,
}

/// What the path is known to do next to a local path: nothing (an end of
/// the whole path, where the car stands anyway), a gear, or unknown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Side {
    End,
    Gear(i8),
    Unknown,
}

fn is_zero(u: &Input) -> bool {
    match u {
        Input::Poly(p) => p.coeffs().iter().all(|a| *a == 0.0),
        _ => false,
    }
}

/// The motions of the segments of chained controls (the planner's: `b1`
/// constant on a segment).
pub(super) fn motions(c: &Controls) -> Vec<Motion> {
    c.segments()
        .iter()
        .map(|g| {
            let u = g.inputs();
            if !is_zero(&u[0]) {
                let v = match &u[0] {
                    Input::Poly(p) => p.eval(0.5 * g.duration()),
                    _ => 1.0,
                };
                Motion::Move(if v < 0.0 { -1 } else { 1 })
            } else if !is_zero(&u[1]) {
                Motion::Turn
            } else {
                Motion::Still
            }
        })
        .collect()
}

/// The gear of the first (or, `last`, the last) moving segment.
pub(super) fn gear(m: &[Motion], last: bool) -> Option<i8> {
    let g = |x: &Motion| match x {
        Motion::Move(g) => Some(*g),
        _ => None,
    };
    if last {
        m.iter().rev().find_map(g)
    } else {
        m.iter().find_map(g)
    }
}

/// Gear changes and wheel turns at standstill of `m` between `before` and
/// `after`: `(cusps, turns, turns not at a stop)`. A turn is at a stop when
/// the gears before and after it differ or an end of the path is next to
/// it; a turn next to an unknown side counts as not at a stop.
pub(super) fn count(m: &[Motion], before: Side, after: Side) -> (usize, usize, usize) {
    let (mut cusps, mut turns, mut rolling) = (0, 0, 0);
    let mut prev = before;
    for (i, x) in m.iter().enumerate() {
        match x {
            Motion::Move(g) => {
                if let Side::Gear(p) = prev {
                    if p != *g {
                        cusps += 1;
                    }
                }
                prev = Side::Gear(*g);
            }
            Motion::Turn => {
                turns += 1;
                let next = gear(&m[i + 1..], false).map_or(after, Side::Gear);
                let at_stop = match (prev, next) {
                    (Side::End, _) | (_, Side::End) => true,
                    (Side::Gear(a), Side::Gear(b)) => a != b,
                    _ => false,
                };
                if !at_stop {
                    rolling += 1;
                }
            }
            Motion::Still => {}
        }
    }
    (cusps, turns, rolling)
}

impl Standstill {
    /// Whether the wheel turns of `m` between `before` and `after` obey the
    /// rule.
    pub(super) fn allows(&self, m: &[Motion], before: Side, after: Side) -> bool {
        match self {
            Standstill::Anywhere => true,
            Standstill::Never => !m.contains(&Motion::Turn),
            Standstill::AtStops => count(m, before, after).2 == 0,
        }
    }
}

/// The measures of a path found ([`PlanResult::quality`](crate::PlanResult::quality)),
/// computed from its controls.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathQuality {
    /// The length of the path of the reference point (the car's rear axle,
    /// the unicycle's axle, the trailer's axle) (m): `int |b1| sqrt(1 +
    /// tan^2 theta) dt`, `tan theta = z_(n-1)` (Gauss–Legendre on every
    /// segment).
    pub length: f64,
    /// Gear changes (cusps): sign changes of `b1` between moving segments.
    pub cusps: usize,
    /// Wheel turns at standstill (segments with `b1 = 0`, `b2 != 0`).
    pub standstill_turns: usize,
    /// Of those, the turns neither at a cusp nor at the start or the goal.
    pub rolling_turns: usize,
    /// The total variation of the steering angle (rad), moving and at
    /// standstill.
    pub steering_effort: f64,
    /// The largest `|dphi/ds|` while moving, at the sampled points (rad/m);
    /// the certified bound is [`PlanResult::certified_steering_rate`](crate::PlanResult::certified_steering_rate).
    pub peak_steering_rate: f64,
    /// The cost under the objective of the plan.
    pub cost: f64,
}

/// The points of the Gauss–Legendre rule ([`unit_rule`]) of the length on
/// each piece.
const GAUSS_NODES: usize = 5;

/// Pieces of a segment in the quadrature and in the sampled measures.
const PIECES: usize = 16;

impl Planner {
    /// `|dphi/ds|` at local time `s` of segment `k` of a moving segment:
    /// `l |b2 (1 + z3^2) - 3 b1 z2^2 z3| / (|b1| (1 + z3^2)^3 (1 + f^2))`,
    /// `f = tan phi = l z2 / (1 + z3^2)^(3/2)`.
    pub(super) fn steering_rate(&self, loc: &Local, k: usize, s: f64) -> f64 {
        let g = &loc.segs[k];
        if !self.vehicle.has_angle() {
            return 0.0;
        }
        let l = self.vehicle.scale();
        let (b1, b2) = (g.b[0].eval(s), g.b[1].eval(s));
        let (z2, z3) = (g.z[1].eval(s), g.z[2].eval(s));
        let q = 1.0 + z3 * z3;
        let f = l * z2 / q.powf(1.5);
        l * (b2 * q - 3.0 * b1 * z2 * z2 * z3).abs() / (b1.abs() * q.powi(3) * (1.0 + f * f))
    }

    /// The measures of the path `loc` (from the start to the goal) under
    /// `objective`.
    pub(super) fn quality(
        &self,
        loc: &Local,
        controls: &Controls,
        objective: &Objective,
    ) -> PathQuality {
        let m = motions(controls);
        let (cusps, turns, rolling) = count(&m, Side::End, Side::End);
        let (mut length, mut effort, mut peak) = (0.0, 0.0, 0.0f64);
        let rule = unit_rule(GAUSS_NODES);
        for (k, g) in loc.segs.iter().enumerate() {
            let h = g.dur / PIECES as f64;
            let moving = matches!(m[k], Motion::Move(_));
            let angle = |x: super::vehicle::VehicleState| x.get(3).copied().unwrap_or(0.0);
            let mut phi0 = angle(self.physical(&loc.at(k, 0.0)));
            for p in 0..PIECES {
                let a = p as f64 * h;
                if moving {
                    for &(x, w) in rule {
                        let z3 = g.z[g.z.len() - 2].eval(a + x * h);
                        length += w * h * g.b[0].eval(a + x * h).abs() * (1.0 + z3 * z3).sqrt();
                    }
                    peak = peak.max(self.steering_rate(loc, k, a + 0.5 * h));
                }
                let phi1 = angle(self.physical(&loc.at(k, a + h)));
                effort += (phi1 - phi0).abs();
                phi0 = phi1;
            }
        }
        PathQuality {
            length,
            cusps,
            standstill_turns: turns,
            rolling_turns: rolling,
            steering_effort: effort,
            peak_steering_rate: peak,
            cost: objective.cost(length, cusps, effort),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn turns_are_at_stops_between_different_gears_or_at_an_end() {
        use Motion::*;
        let m = [Turn, Move(1), Turn, Move(-1), Turn, Move(-1), Turn];
        // The first and last turns are at the ends, the second at a cusp,
        // the third between two reverse segments.
        assert_eq!(count(&m, Side::End, Side::End), (1, 4, 1));
        // Arriving forwards, the first turn is between two forward moves;
        // the last is next to an unknown side.
        assert_eq!(count(&m, Side::Gear(1), Side::Unknown), (1, 4, 3));
        // Arriving in reverse, the first move is a cusp; leaving in
        // reverse, the last turn is between two reverse moves.
        assert_eq!(count(&m, Side::Gear(-1), Side::Gear(-1)), (2, 4, 2));
        assert!(!Standstill::AtStops.allows(&m, Side::End, Side::End));
        assert!(Standstill::Anywhere.allows(&m, Side::End, Side::End));
        let ok = [Turn, Move(1), Turn, Move(-1)];
        assert!(Standstill::AtStops.allows(&ok, Side::End, Side::End));
        assert!(!Standstill::Never.allows(&ok, Side::End, Side::End));
        assert!(Standstill::Never.allows(&[Move(1), Still, Move(-1)], Side::End, Side::End));
    }
}
