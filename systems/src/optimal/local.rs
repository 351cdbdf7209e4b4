//! Second-order checks along an extremal: conjugate points (the Jacobian
//! of the exponential map `p0 -> x(t; p0)` becoming singular before the
//! horizon) and abnormality (the differential of the endpoint map in the
//! controls losing rank).

use super::extremal::HamiltonianFlow;
use super::shooting::transport_rows;
use crate::Controls;

/// Grid points of the conjugate-point scan.
const CONJUGATE_GRID: usize = 64;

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
/// the polynomial `controls` from `x0`: the rank of the transported rows
/// `<Q(t) e_j, X_i(x(t))>` ([`transport_rows`]), which span
/// `Phi(T, 0)^(-1) Phi(T, s) X_i(x(s))` over the sample times.
pub(crate) fn endpoint_rank(
    flow: &HamiltonianFlow,
    x0: &[f64],
    controls: &Controls,
) -> Option<usize> {
    let (m, _) = transport_rows(flow, x0, controls)?;
    let sv = crate::svd::bounded_svd(m, false)?.singular_values;
    let smax = sv.iter().fold(0.0f64, |a, &b| a.max(b));
    Some(sv.iter().filter(|&&v| v > RANK_TOL * smax).count())
}
