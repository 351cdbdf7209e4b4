//! Distances between states with angle coordinates.

use std::f64::consts::PI;

/// Wraps an angle to `(-pi, pi]`.
///
/// # Examples
///
/// ```
/// use lie_systems::wrap_angle;
///
/// assert_eq!(wrap_angle(std::f64::consts::PI), std::f64::consts::PI);
/// assert!((wrap_angle(4.0) - (4.0 - 2.0 * std::f64::consts::PI)).abs() < 1e-15);
/// ```
pub fn wrap_angle(a: f64) -> f64 {
    let mut w = a.rem_euclid(2.0 * PI);
    if w > PI {
        w -= 2.0 * PI;
    }
    w
}

/// `a - b` coordinate by coordinate, the coordinates in `periodic` (angles)
/// reduced modulo `2 pi` to `(-pi, pi]`.
///
/// # Examples
///
/// ```
/// let d = lie_systems::state_difference(&[1], &[1.0, 3.0], &[0.5, -3.0]);
/// assert_eq!(d[0], 0.5);
/// assert!((d[1] - (6.0 - 2.0 * std::f64::consts::PI)).abs() < 1e-15);
/// ```
pub fn state_difference(periodic: &[usize], a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter()
        .zip(b)
        .enumerate()
        .map(|(i, (x, y))| {
            let d = x - y;
            if periodic.contains(&i) {
                wrap_angle(d)
            } else {
                d
            }
        })
        .collect()
}

/// The largest `|component|` of [`state_difference`]; NaN if any component
/// is NaN (a NaN is never dropped as `f64::max` would drop it).
///
/// # Examples
///
/// ```
/// let d = lie_systems::state_distance(&[], &[1.0, f64::NAN], &[0.0, 0.0]);
/// assert!(d.is_nan());
/// ```
pub fn state_distance(periodic: &[usize], a: &[f64], b: &[f64]) -> f64 {
    max_abs(&state_difference(periodic, a, b))
}

/// `max_k |a_k - b_k| / (1 + max_k |b_k|)`: how far `a` is from `b`
/// relative to `b`'s size (NaN if either holds a NaN).
pub(crate) fn relative_distance(a: &[f64], b: &[f64]) -> f64 {
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    max_abs(&d) / (1.0 + max_abs(b))
}

/// The largest `|v|` of `values` (0 for none), NaN if any is NaN.
pub(crate) fn max_abs(values: &[f64]) -> f64 {
    values.iter().fold(0.0f64, |m, v| {
        if m.is_nan() || v.is_nan() {
            f64::NAN
        } else {
            m.max(v.abs())
        }
    })
}
