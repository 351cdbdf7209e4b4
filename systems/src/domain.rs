//! The domain of a control system: where its equations are defined.

use std::fmt;

use crate::state::wrap_angle;

/// One constraint of a [`Domain`].
#[derive(Clone, Debug, PartialEq)]
pub enum Constraint {
    /// `lower < x_coordinate < upper`.
    Interval {
        /// The coordinate.
        coordinate: usize,
        /// Its name.
        name: String,
        /// The lower bound (excluded).
        lower: f64,
        /// The upper bound (excluded).
        upper: f64,
        /// The bound in words for a symmetric interval (`pi/2` in
        /// `|theta| < pi/2`).
        label: Option<String>,
    },
    /// `x_coordinate` finite (an affine chart); `hint` says what lies
    /// beyond it.
    Finite {
        /// The coordinate.
        coordinate: usize,
        /// Its name.
        name: String,
        /// What an infinite value means.
        hint: String,
    },
}

impl Constraint {
    /// The coordinate constrained.
    pub fn coordinate(&self) -> usize {
        match self {
            Constraint::Interval { coordinate, .. } | Constraint::Finite { coordinate, .. } => {
                *coordinate
            }
        }
    }

    /// The name of the coordinate constrained.
    pub fn name(&self) -> &str {
        match self {
            Constraint::Interval { name, .. } | Constraint::Finite { name, .. } => name,
        }
    }

    fn holds(&self, v: f64) -> bool {
        match self {
            Constraint::Interval { lower, upper, .. } => *lower < v && v < *upper,
            Constraint::Finite { .. } => v.is_finite(),
        }
    }

    /// How close `v` is to the boundary: `|v - centre| / half width` for
    /// an interval (1 on the boundary), 0 for a finite chart.
    fn closeness(&self, v: f64) -> f64 {
        match self {
            Constraint::Interval { lower, upper, .. } => {
                let half = 0.5 * (upper - lower);
                (v - 0.5 * (upper + lower)).abs() / half
            }
            Constraint::Finite { .. } => 0.0,
        }
    }
}

impl fmt::Display for Constraint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Constraint::Interval {
                name,
                lower,
                upper,
                label,
                ..
            } => match label {
                Some(l) if *lower == -*upper => write!(f, "|{name}| < {l}"),
                _ => write!(f, "{lower} < {name} < {upper}"),
            },
            Constraint::Finite { hint, .. } => write!(f, "{hint}"),
        }
    }
}

/// A state outside a [`Domain`]: the constraint violated and the value.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{}", violation_message(.constraint, *.value))]
pub struct DomainViolation {
    /// The violated constraint (its coordinate and bound).
    pub constraint: Constraint,
    /// The value of the coordinate.
    pub value: f64,
}

fn violation_message(c: &Constraint, value: f64) -> String {
    match c {
        Constraint::Interval { name, .. } => format!("{c} ({name} = {value})"),
        Constraint::Finite { name, hint, .. } => format!("{name} = {value}: {hint}"),
    }
}

/// The domain of a control system.
///
/// A state space here is a product of lines, circles and open intervals,
/// written in coordinates `x = (x_1, ..., x_n)`:
///
/// - a *periodic* coordinate is an angle on `S^1 = R / 2 pi Z`, shown in its
///   representative in `(-pi, pi]` ([`Domain::normalise`]);
/// - an *open interval* `lower < x_i < upper` (the car's `|theta| < pi/2`);
/// - a *finite chart* coordinate must be finite: the affine chart
///   `x = p / q` of the projective line, which misses the point `x = ∞`.
///
/// Every other coordinate ranges over `R`. [`Domain::check`] names the
/// first violated constraint with the coordinate, the bound and the value
/// ([`DomainViolation`]); [`Domain::nearest`] names the constraint nearest
/// to failing (used when a solution escapes towards the boundary).
///
/// # Methods
///
/// - [`new`](Self::new): The whole of `R^n` (no constraint), described in words (its [`Display`](fmt::Display))
/// - [`periodic`](Self::periodic): Marks coordinate `i` as an angle on `S^1`
/// - [`interval`](Self::interval): Restricts coordinate `i` (named `name`) to the open interval `(lower, upper)`; `label` writes a symmetric bound in words
/// - [`finite`](Self::finite): Requires coordinate `i` (named `name`) to be finite (an affine chart); `hint` says what lies beyond it
/// - [`periodic_coordinates`](Self::periodic_coordinates): The coordinates that are angles on `S^1`
/// - [`constraints`](Self::constraints): The constraints (intervals and charts)
/// - [`check`](Self::check): `Ok` inside the domain; otherwise the first violated constraint
/// - [`normalise`](Self::normalise): Wraps the periodic coordinates to `(-pi, pi]`
/// - [`nearest`](Self::nearest): The constraint nearest to failing at `x`, in words (used to name the constraint when a solution escapes towards the boundary); `None` without constraints
///
/// # Examples
///
/// ```
/// use lie_systems::Domain;
///
/// let half = std::f64::consts::FRAC_PI_2;
/// let d = Domain::new("R^2 x (-pi/2, pi/2)")
///     .interval(2, "theta", -half, half, Some("pi/2"));
/// assert!(d.check(&[0.0, 0.0, 1.0]).is_ok());
/// let e = d.check(&[0.0, 0.0, 1.6]).unwrap_err();
/// assert_eq!(e.to_string(), "|theta| < pi/2 (theta = 1.6)");
/// assert_eq!(d.to_string(), "R^2 x (-pi/2, pi/2)");
///
/// let s1 = Domain::new("R x S^1").periodic(1);
/// let mut x = [5.0, 4.0];
/// s1.normalise(&mut x);
/// assert!((x[1] - (4.0 - 2.0 * std::f64::consts::PI)).abs() < 1e-15);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Domain {
    description: String,
    periodic: Vec<usize>,
    constraints: Vec<Constraint>,
}

impl Domain {
    /// The whole of `R^n` (no constraint), described in words (its
    /// [`Display`](fmt::Display)).
    pub fn new(description: &str) -> Domain {
        Domain {
            description: description.into(),
            periodic: Vec::new(),
            constraints: Vec::new(),
        }
    }

    /// Marks coordinate `i` as an angle on `S^1`.
    #[must_use]
    pub fn periodic(mut self, i: usize) -> Domain {
        self.periodic.push(i);
        self
    }

    /// Restricts coordinate `i` (named `name`) to the open interval
    /// `(lower, upper)`; `label` writes a symmetric bound in words.
    #[must_use]
    pub fn interval(
        mut self,
        i: usize,
        name: &str,
        lower: f64,
        upper: f64,
        label: Option<&str>,
    ) -> Domain {
        self.constraints.push(Constraint::Interval {
            coordinate: i,
            name: name.into(),
            lower,
            upper,
            label: label.map(Into::into),
        });
        self
    }

    /// Requires coordinate `i` (named `name`) to be finite (an affine
    /// chart); `hint` says what lies beyond it.
    #[must_use]
    pub fn finite(mut self, i: usize, name: &str, hint: &str) -> Domain {
        self.constraints.push(Constraint::Finite {
            coordinate: i,
            name: name.into(),
            hint: hint.into(),
        });
        self
    }

    /// The coordinates that are angles on `S^1`.
    pub fn periodic_coordinates(&self) -> &[usize] {
        &self.periodic
    }

    /// The constraints (intervals and charts).
    pub fn constraints(&self) -> &[Constraint] {
        &self.constraints
    }

    /// `Ok` inside the domain; otherwise the first violated constraint.
    /// Coordinates beyond the length of `x` are not checked.
    ///
    /// # Errors
    ///
    /// The [`DomainViolation`].
    pub fn check(&self, x: &[f64]) -> Result<(), DomainViolation> {
        for c in &self.constraints {
            match x.get(c.coordinate()) {
                Some(&v) if !c.holds(v) => {
                    return Err(DomainViolation {
                        constraint: c.clone(),
                        value: v,
                    });
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// Wraps the periodic coordinates to `(-pi, pi]`.
    pub fn normalise(&self, x: &mut [f64]) {
        for &i in &self.periodic {
            if let Some(v) = x.get_mut(i) {
                *v = wrap_angle(*v);
            }
        }
    }

    /// The constraint nearest to failing at `x`, in words (used to name
    /// the constraint when a solution escapes towards the boundary); `None`
    /// without constraints.
    pub fn nearest(&self, x: &[f64]) -> Option<String> {
        let mut best: Option<(&Constraint, f64)> = None;
        for c in &self.constraints {
            let v = x.get(c.coordinate()).copied().unwrap_or(f64::NAN);
            let k = c.closeness(v);
            if best.is_none_or(|(_, b)| k > b) {
                best = Some((c, k));
            }
        }
        best.map(|(c, _)| match c {
            Constraint::Interval { name, .. } => format!(
                "{c} ({name} reaches {} as the solution escapes)",
                x.get(c.coordinate()).copied().unwrap_or(f64::NAN)
            ),
            Constraint::Finite { .. } => c.to_string(),
        })
    }
}

impl fmt::Display for Domain {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.description)
    }
}
