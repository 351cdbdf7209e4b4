//! Second-order checks along an extremal: conjugate points (the Jacobian
//! of the exponential map `p0 -> x(t; p0)` becoming singular before the
//! horizon) and abnormality (the differential of the endpoint map in the
//! controls losing rank).

use nalgebra::DMatrix;

use super::extremal::HamiltonianFlow;
use super::shooting::{exact_v, head, tail};
use crate::lie_system::LieSystem;
use crate::{Controls, InputKind};

/// Grid points of the conjugate-point scan.
const CONJUGATE_GRID: usize = 64;

/// Sample times of the endpoint differential.
const RANK_SAMPLES: usize = 12;

/// Relative singular value below which the endpoint differential is
/// rank-deficient.
const RANK_TOL: f64 = 1e-7;

/// The first grid time in `(0, t]` at which `det dx(s)/dp0` has changed
/// sign (a conjugate point of odd multiplicity in the last grid interval),
/// if any.
/// `None` in the first slot means no conjugate point was found; the second
/// is `false` when the flow could not be integrated.
pub(crate) fn first_conjugate(
    flow: &HamiltonianFlow,
    x0: &[f64],
    p0: &[f64],
    t: f64,
) -> (Option<f64>, bool) {
    let times: Vec<f64> = (1..=CONJUGATE_GRID)
        .map(|m| t * m as f64 / CONJUGATE_GRID as f64)
        .collect();
    let Some(jacobians) = flow.sample_jacobians(x0, p0, &times) else {
        return (None, false);
    };
    // The determinant relative to the product of its column norms; values
    // below NOISE are undetermined (near t = 0 the columns of higher
    // brackets are of high order in t) and do not count.
    const NOISE: f64 = 1e-12;
    let mut sign = 0.0;
    for (j, &tm) in jacobians.iter().zip(&times) {
        let norms: f64 = (0..j.ncols()).map(|c| j.column(c).norm()).product();
        let det = j.clone().determinant();
        let rel = if norms > 0.0 { det / norms } else { 0.0 };
        if rel.abs() < NOISE {
            continue;
        }
        if sign == 0.0 {
            sign = rel.signum();
        } else if rel.signum() != sign {
            return (Some(tm), true);
        }
    }
    (None, true)
}

/// The rank of the differential of the endpoint map in the controls at
/// `controls` from `x0` (and the state dimension): the span of
/// `Phi(T, s) X_i(x(s))` over the sample times, `Phi(T, s)` the derivative
/// of the exact flow from `s` to `T` in the state.
pub(crate) fn endpoint_rank(ls: &LieSystem, x0: &[f64], controls: &Controls) -> Option<usize> {
    let n = ls.state().len();
    let k = ls.n_inputs();
    let t = controls.total_time();
    let plain = controls.clone().with_kind(None::<InputKind>);
    let mut cols: Vec<Vec<f64>> = Vec::new();
    for q in 0..RANK_SAMPLES {
        let s = t * (q as f64 + 0.5) / RANK_SAMPLES as f64;
        let v_rest = exact_v(ls, &tail(&plain, s)?).ok()?;
        let xs = ls.point(&exact_v(ls, &head(&plain, s)?).ok()?, x0);
        let mut fields = vec![0.0; n];
        let mut phi = DMatrix::zeros(n, n);
        for l in 0..n {
            let h = 1e-6 * (1.0 + xs[l].abs());
            let mut a = xs.clone();
            a[l] += h;
            let mut b = xs.clone();
            b[l] -= h;
            let (ya, yb) = (ls.point(&v_rest, &a), ls.point(&v_rest, &b));
            for r in 0..n {
                phi[(r, l)] = (ya[r] - yb[r]) / (2.0 * h);
            }
        }
        for i in 0..k {
            let mut u = vec![0.0; k];
            u[i] = 1.0;
            ls.rhs(&xs, &u, &mut fields);
            let col = &phi * nalgebra::DVector::from_column_slice(&fields);
            cols.push(col.iter().copied().collect());
        }
    }
    let m = DMatrix::from_fn(n, cols.len(), |r, c| cols[c][r]);
    let sv = m.singular_values();
    let smax = sv.iter().fold(0.0f64, |a, &b| a.max(b));
    Some(sv.iter().filter(|&&v| v > RANK_TOL * smax).count())
}
