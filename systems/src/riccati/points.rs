//! Points of the projective line and Möbius maps.

use std::fmt;

use nalgebra::{Matrix2, Vector2};

use crate::error::SystemError;

/// A point of the projective line `RP^1`, held as a unit homogeneous
/// vector `(p, q)` (`p^2 + q^2 = 1`), `x = p / q`; `q = 0` is `x = ∞`.
///
/// The sign of the representative is kept as given (so that a continuous
/// curve of representatives stays continuous); two points are equal as
/// points when [`ProjectivePoint::chordal_distance`] is zero.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProjectivePoint {
    pub(crate) p: f64,
    pub(crate) q: f64,
}

impl ProjectivePoint {
    /// The point at infinity, `(1, 0)`.
    pub const INFINITY: ProjectivePoint = ProjectivePoint { p: 1.0, q: 0.0 };

    /// The point with homogeneous coordinates `(p, q)` (normalised).
    ///
    /// # Errors
    ///
    /// [`SystemError::Domain`] if a coordinate is not finite or both are
    /// zero.
    pub fn new(p: f64, q: f64) -> Result<ProjectivePoint, SystemError> {
        let n = p.hypot(q);
        if !(p.is_finite() && q.is_finite()) || n == 0.0 || !n.is_finite() {
            return Err(SystemError::Domain {
                what: "homogeneous point (p, q)".into(),
                state: vec![p, q],
                constraint: "p and q must be finite and not both zero".into(),
            });
        }
        Ok(ProjectivePoint { p: p / n, q: q / n })
    }

    /// The point of affine coordinate `x`; `±∞` gives [`Self::INFINITY`].
    ///
    /// # Errors
    ///
    /// [`SystemError::Domain`] for NaN.
    pub fn affine(x: f64) -> Result<ProjectivePoint, SystemError> {
        if x.is_nan() {
            return Err(SystemError::Domain {
                what: "point x".into(),
                state: vec![x],
                constraint: "x must be a number (or ±inf for the point at infinity)".into(),
            });
        }
        if x.is_infinite() {
            return Ok(ProjectivePoint::INFINITY);
        }
        ProjectivePoint::new(x, 1.0)
    }

    /// The first homogeneous coordinate of the unit representative.
    pub fn p(&self) -> f64 {
        self.p
    }

    /// The second homogeneous coordinate of the unit representative.
    pub fn q(&self) -> f64 {
        self.q
    }

    /// The unit representative as a vector.
    pub fn vector(&self) -> Vector2<f64> {
        Vector2::new(self.p, self.q)
    }

    /// The affine coordinate `p / q` (`f64::INFINITY` at `∞`).
    pub fn x(&self) -> f64 {
        if self.q == 0.0 {
            f64::INFINITY
        } else {
            self.p / self.q
        }
    }

    /// Whether this is exactly the point at infinity.
    pub fn is_infinity(&self) -> bool {
        self.q == 0.0
    }

    /// The representative `-(p, q)` (the same point).
    pub fn flipped(&self) -> ProjectivePoint {
        ProjectivePoint {
            p: -self.p,
            q: -self.q,
        }
    }

    /// The chordal distance `|p1 q2 - p2 q1|` in `[0, 1]`: the sine of the
    /// angle between the lines, `|x - y| / sqrt((1 + x^2)(1 + y^2))` in
    /// affine terms. It is regular at `∞` and is the metric in which the
    /// tests compare solutions through poles.
    pub fn chordal_distance(&self, other: &ProjectivePoint) -> f64 {
        (self.p * other.q - self.q * other.p).abs()
    }

    /// The representative of this point closest to `reference` (this one or
    /// its negative), with the cosine of the angle between them.
    pub(crate) fn aligned_with(&self, reference: &ProjectivePoint) -> (ProjectivePoint, f64) {
        let d = self.p * reference.p + self.q * reference.q;
        if d < 0.0 {
            (self.flipped(), -d)
        } else {
            (*self, d)
        }
    }
}

impl fmt::Display for ProjectivePoint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.q == 0.0 {
            write!(f, "inf")
        } else {
            write!(f, "{}", self.p / self.q)
        }
    }
}

pub(crate) fn det2(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// The cross ratio `(a, b; c, d) = (a - c)(b - d) / ((a - d)(b - c))`, in
/// homogeneous form `det(A, C) det(B, D) / (det(A, D) det(B, C))` (regular
/// when some of the points are `∞`; `±inf` or NaN when two points
/// coincide). For the Riccati equation, `(x(t), x1(t); x2(t), x3(t))` is
/// constant.
pub fn cross_ratio(
    a: &ProjectivePoint,
    b: &ProjectivePoint,
    c: &ProjectivePoint,
    d: &ProjectivePoint,
) -> f64 {
    let (a, b, c, d) = (a.vector(), b.vector(), c.vector(), d.vector());
    det2(&a, &c) * det2(&b, &d) / (det2(&a, &d) * det2(&b, &c))
}

/// A Möbius map of the projective line: an element of `SL(2, R)` up to
/// sign (the matrix is kept with determinant 1), acting by
/// `x -> (m11 x + m12) / (m21 x + m22)`.
///
/// A point of `RP^1` is a unit homogeneous vector `(p, q)`, `x = p / q`; a
/// Möbius map is a matrix of `SL(2, R)` up to sign acting linearly on
/// `(p, q)`, i.e. by `x -> (m11 x + m12) / (m21 x + m22)`, determined by the
/// images of three distinct points; the cross ratio is its invariant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mobius(pub(crate) Matrix2<f64>);

impl Mobius {
    /// The identity.
    pub fn identity() -> Mobius {
        Mobius(Matrix2::identity())
    }

    /// The map of an invertible matrix, scaled to determinant `±1`.
    ///
    /// # Errors
    ///
    /// [`SystemError::Domain`] for non-finite or singular matrices.
    pub fn new(m: Matrix2<f64>) -> Result<Mobius, SystemError> {
        let det = m.determinant();
        if !m.iter().all(|v| v.is_finite()) || det == 0.0 || !det.is_finite() {
            return Err(SystemError::Domain {
                what: "Möbius matrix".into(),
                state: m.iter().copied().collect(),
                constraint: "finite and invertible".into(),
            });
        }
        Ok(Mobius(m / det.abs().sqrt()))
    }

    /// The matrix (determinant `±1`).
    pub fn matrix(&self) -> &Matrix2<f64> {
        &self.0
    }

    /// `Phi(g, x)`: the image of a point (the representative `M u`,
    /// normalised).
    pub fn apply(&self, x: ProjectivePoint) -> ProjectivePoint {
        let v = self.0 * x.vector();
        let n = v.norm();
        ProjectivePoint {
            p: v[0] / n,
            q: v[1] / n,
        }
    }

    /// The composition `self ∘ other`.
    pub fn compose(&self, other: &Mobius) -> Mobius {
        Mobius(self.0 * other.0)
    }

    /// The inverse map.
    pub fn inverse(&self) -> Mobius {
        let m = &self.0;
        let det = m.determinant();
        Mobius(Matrix2::new(m[(1, 1)], -m[(0, 1)], -m[(1, 0)], m[(0, 0)]) / det)
    }

    /// The distance to another map as elements of `PSL(2)`: the smaller of
    /// `max|M - N|` and `max|M + N|`.
    pub fn distance(&self, other: &Mobius) -> f64 {
        (self.0 - other.0).amax().min((self.0 + other.0).amax())
    }

    /// The map sending three distinct points `from` to three distinct
    /// points `to`. With `N(P1, P2, P3) = [l1 P1 | l2 P2]`, where
    /// `l1 P1 + l2 P2 = P3` (so `N` maps `∞, 0, 1` to `P1, P2, P3`), the map
    /// is `N(to) N(from)^-1`; it does not depend on the representatives.
    ///
    /// # Errors
    ///
    /// [`SystemError::Domain`] naming the pair when two of the points of
    /// either triple coincide (chordal distance below `1e-12`): the map is
    /// then not determined.
    pub fn from_three_points(
        from: [ProjectivePoint; 3],
        to: [ProjectivePoint; 3],
    ) -> Result<Mobius, SystemError> {
        let n_from = frame3(&from, "the source points")?;
        let n_to = frame3(&to, "the target points")?;
        let inv = n_from
            .try_inverse()
            .ok_or_else(|| singular_triple(&from, "the source points"))?;
        Mobius::new(n_to * inv)
    }
}

pub(crate) const SEPARATION: f64 = 1e-12;

pub(crate) fn singular_triple(pts: &[ProjectivePoint; 3], what: &str) -> SystemError {
    SystemError::Domain {
        what: what.into(),
        state: pts.iter().map(ProjectivePoint::x).collect(),
        constraint: "three distinct points of the projective line".into(),
    }
}

pub(crate) fn frame3(pts: &[ProjectivePoint; 3], what: &str) -> Result<Matrix2<f64>, SystemError> {
    for (i, j) in [(0, 1), (0, 2), (1, 2)] {
        let d = pts[i].chordal_distance(&pts[j]);
        if d.is_nan() || d < SEPARATION {
            return Err(SystemError::Domain {
                what: format!("{what} (x{}, x{})", i + 1, j + 1),
                state: vec![pts[i].x(), pts[j].x()],
                constraint: format!(
                    "they must be distinct points of the projective line; they coincide (chordal distance {d:.1e} < {SEPARATION:.0e}), so the superposition formula is singular"
                ),
            });
        }
    }
    let (p1, p2, p3) = (pts[0].vector(), pts[1].vector(), pts[2].vector());
    let d12 = det2(&p1, &p2);
    let l1 = det2(&p3, &p2) / d12;
    let l2 = det2(&p1, &p3) / d12;
    Ok(Matrix2::from_columns(&[p1 * l1, p2 * l2]))
}
