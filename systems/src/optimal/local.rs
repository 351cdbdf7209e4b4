//! Second-order checks along an extremal: conjugate points (the Jacobian
//! of the exponential map `p0 -> x(t; p0)` becoming singular before the
//! horizon) and abnormality (the differential of the endpoint map in the
//! controls losing rank).

use super::extremal::{HamiltonianFlow, Integrator};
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
    conjugate_scan(flow, x0, p0, t, Integrator::Taylor)
}

/// A sign change of the scan at the shooting's accuracy next to a value
/// of `|det|` (relative) below this is checked on the flow to rounding:
/// near `t = 0` the determinant is tiny and the shooting's `1e-11` can
/// flip the sign of a value just above the noise level (a `chained:5`
/// extremal: `-3.4e-12` at `t = 4/64` where the flow to rounding has
/// `8.5e-14`, a conjugate point reported at `0.094` instead of `0.70`).
/// At a conjugate point away from `t = 0` the values next to the change
/// are far larger, so the check rarely runs.
const SUSPECT: f64 = 1e-8;

/// [`first_conjugate`] on the variational flow integrated `by` the Taylor
/// series to the shooting's accuracy or to rounding.
fn conjugate_scan(
    flow: &HamiltonianFlow,
    x0: &[f64],
    p0: &[f64],
    t: f64,
    by: Integrator,
) -> (Option<f64>, bool) {
    let times: Vec<f64> = (1..=CONJUGATE_GRID)
        .map(|m| t * m as f64 / CONJUGATE_GRID as f64)
        .collect();
    let Some(jacobians) = flow.sample_jacobians(x0, p0, &times, by) else {
        return (None, false);
    };
    // The determinant relative to the product of its column norms; values
    // below NOISE are undetermined (near t = 0 the columns of higher
    // brackets are of high order in t) and do not count.
    const NOISE: f64 = 1e-12;
    // The last value that counted.
    let mut last = 0.0f64;
    for (j, &tm) in jacobians.iter().zip(&times) {
        let norms: f64 = (0..j.ncols()).map(|c| j.column(c).norm()).product();
        let det = j.clone().determinant();
        let rel = if norms > 0.0 { det / norms } else { 0.0 };
        if rel.abs() < NOISE {
            continue;
        }
        if last != 0.0 && rel.signum() != last.signum() {
            let suspect = rel.abs().min(last.abs()) < SUSPECT;
            if suspect && by == Integrator::Taylor {
                return conjugate_scan(flow, x0, p0, t, Integrator::Rounding);
            }
            return (Some(tm), true);
        }
        last = rel;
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

#[cfg(test)]
mod tests {
    use super::super::extremal::tests::{flow_of, property_systems};
    use super::*;
    use proptest::prelude::*;
    use std::sync::LazyLock;

    /// The flows of the rigid body, `chained:4` and `chained:5`.
    static FLOWS: LazyLock<Vec<HamiltonianFlow>> = LazyLock::new(|| {
        property_systems()
            .iter()
            .map(|s| flow_of(s.as_ref()))
            .collect()
    });

    /// The costate `scale * direction` and start of the extremal on flow
    /// `which` (first coordinates, as many as it has).
    fn extremal(which: usize, x0: &[f64], direction: &[f64], scale: f64) -> (Vec<f64>, Vec<f64>) {
        let n = FLOWS[which].n();
        let p0 = direction[..n].iter().map(|v| v * scale).collect();
        (x0[..n].to_vec(), p0)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        /// The scan's answer (the first conjugate grid time before `T =
        /// 1`, or none) is that of the same scan on the variational flow
        /// to rounding, on random extremals of the rigid body, `chained:4`
        /// and `chained:5` (long enough that many have a conjugate point,
        /// see [`the_random_extremals_have_both_verdicts`]), whenever both
        /// integrate: so on 3 000 cases. (A scan to `1e-8`, for 1.5 times
        /// fewer steps, missed late conjugate points on a few of 3 000
        /// cases; to `1e-5` this test fails at once.)
        #[test]
        fn the_scan_has_the_verdict_of_the_scan_to_rounding(
            which in 0usize..3,
            x0 in prop::collection::vec(-1.0..1.0f64, 5),
            direction in prop::collection::vec(-1.0..1.0f64, 5),
            scale in 0.5..24.0f64,
        ) {
            let (x0, p0) = extremal(which, &x0, &direction, scale);
            let flow = &FLOWS[which];
            let scan = first_conjugate(flow, &x0, &p0, 1.0);
            let reference = conjugate_scan(flow, &x0, &p0, 1.0, Integrator::Rounding);
            if scan.1 && reference.1 {
                prop_assert_eq!(scan, reference);
            }
        }
    }

    /// Near `t = 0` the shooting's accuracy flips the sign of a tiny
    /// determinant on this `chained:5` extremal (found by the property
    /// test above against a scan to `1e-8`): the change it makes is
    /// checked on the flow to rounding ([`SUSPECT`]), which reports the
    /// conjugate point at `45/64` (`0.094` before the check).
    #[test]
    fn a_sign_change_among_tiny_determinants_is_checked_to_rounding() {
        let flow = &FLOWS[2];
        let x0 = [0.0, -0.25112245904611075, 0.0, 0.0, 0.0];
        let d = [
            0.0,
            0.8806743167170319,
            0.753881377476712,
            -0.5712105560629842,
            0.0,
        ];
        let p0: Vec<f64> = d.iter().map(|v| v * 8.27370120216224).collect();
        let reference = conjugate_scan(flow, &x0, &p0, 1.0, Integrator::Rounding);
        assert_eq!(reference, (Some(45.0 / 64.0), true));
        assert_eq!(first_conjugate(flow, &x0, &p0, 1.0), reference);
    }

    /// The property test's extremals are of both kinds on every flow:
    /// seeded draws from its ranges give both a conjugate point before
    /// `T = 1` and none, each scanned to the end.
    #[test]
    fn the_random_extremals_have_both_verdicts() {
        let mut rng = crate::SeededRng::from_state(0x5CA7_7013);
        for (which, flow) in FLOWS.iter().enumerate() {
            let (mut conjugate, mut clear) = (0, 0);
            for _ in 0..24 {
                let x0: Vec<f64> = (0..5).map(|_| rng.uniform(-1.0, 1.0)).collect();
                let d: Vec<f64> = (0..5).map(|_| rng.uniform(-1.0, 1.0)).collect();
                let (x0, p0) = extremal(which, &x0, &d, rng.uniform(0.5, 24.0));
                match first_conjugate(flow, &x0, &p0, 1.0) {
                    (Some(_), true) => conjugate += 1,
                    (None, true) => clear += 1,
                    (_, false) => {}
                }
            }
            assert!(
                conjugate >= 3 && clear >= 3,
                "flow {which}: {conjugate} / {clear}"
            );
        }
    }
}
