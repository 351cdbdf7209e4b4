//! Lie-group integrators ([`lie_reduction::integrate_group`] and friends):
//! staying on the group (their measured orders are the unit tests of
//! `integrators.rs`), exactness for constant generators, agreement
//! with the Wei–Norman solution (same sign convention), and bad input.
//!
//! Run with `--nocapture` to see the measured errors, ratios and defects.

use lie_groups::MatrixRepresentation;
use lie_reduction::{
    GroupIntegrator, IntegratorError, integrate_group, integrate_group_path, integrate_lie_system,
};
use lie_reduction::{NumericOptions, NumericWeiNorman, ReductionError, integrate_numeric};
use nalgebra::DMatrix;

fn rep(name: &str) -> MatrixRepresentation {
    MatrixRepresentation::builtin(name).unwrap()
}

fn b_so3(t: f64) -> Vec<f64> {
    vec![t.cos(), (2.0 * t).sin(), 1.0 + t / 2.0]
}

fn b_sl2(t: f64) -> Vec<f64> {
    vec![1.0 + 0.5 * t.sin(), t.cos() - 0.3 * t, 0.8 + 0.4 * t * t]
}

fn orthogonality_defect(g: &DMatrix<f64>) -> f64 {
    let n = g.nrows();
    (g.transpose() * g - DMatrix::<f64>::identity(n, n)).norm()
}

#[test]
fn group_methods_stay_on_the_group_rk4_drifts() {
    let so3 = rep("so3");
    let sl2 = rep("sl2");
    let id3 = DMatrix::<f64>::identity(3, 3);
    let id2 = DMatrix::<f64>::identity(2, 2);
    for method in GroupIntegrator::ALL {
        // Many steps: 5000 on [0, 50].
        let g = integrate_lie_system(method, &so3, b_so3, &id3, 0.0, 50.0, 5000).unwrap();
        let orth = orthogonality_defect(&g);
        let d3 = (g.determinant() - 1.0).abs();
        let s = integrate_lie_system(method, &sl2, b_sl2, &id2, 0.0, 3.0, 5000).unwrap();
        let det = (s.determinant() - 1.0).abs();
        // Coarse: 100 steps on [0, 20].
        let c = integrate_lie_system(method, &so3, b_so3, &id3, 0.0, 20.0, 100).unwrap();
        let coarse = orthogonality_defect(&c);
        let cs = integrate_lie_system(method, &sl2, b_sl2, &id2, 0.0, 3.0, 30).unwrap();
        let coarse_det = (cs.determinant() - 1.0).abs();
        eprintln!(
            "{method:12} SO(3) |g^T g - I| = {orth:.1e} (|det - 1| = {d3:.1e}), SL(2) |det - 1| = {det:.1e}; coarse: SO(3) {coarse:.1e}, SL(2) {coarse_det:.1e}"
        );
        if method.stays_on_group() {
            for x in [orth, d3, det, coarse, coarse_det] {
                assert!(x < 1e-13, "{method}: defect {x:e}");
            }
        } else {
            assert!(coarse > 1e-10, "{method}: {coarse:e}");
            assert!(coarse_det > 1e-10, "{method}: {coarse_det:e}");
        }
    }
}

#[test]
fn constant_generator_matches_exp_t_a() {
    for name in ["so3", "sl2", "se2", "heisenberg", "kinematic-car"] {
        let r = rep(name);
        let n = r.generators().len();
        let x: Vec<f64> = (0..n).map(|i| 0.7 - 0.45 * i as f64).collect();
        let a = r.element(&x);
        let g0 = r.element(&vec![0.1; n]).exp();
        for t in [0.5, 2.0, -1.5] {
            let exact = (&a * t).exp() * &g0;
            for method in [GroupIntegrator::Magnus4, GroupIntegrator::Rkmk4] {
                let g = integrate_group(method, |_| a.clone(), &g0, 0.0, t, 64).unwrap();
                let err = (&g - &exact).amax() / exact.amax();
                assert!(err < 1e-13, "{name} {method} t = {t}: {err:e}");
            }
        }
    }
}

/// The Wei–Norman solution `g = g(v_m) ... g(v_1)`,
/// `g(v) = prod_(a in order) exp(-v_a A_a)`, is the same group element.
#[test]
fn agrees_with_wei_norman() {
    for (name, b) in [("so3", b_so3 as fn(f64) -> Vec<f64>), ("sl2", b_sl2)] {
        let r = rep(name);
        let wn = NumericWeiNorman::builder(r.algebra()).build().unwrap();
        let mut opts = NumericOptions::default();
        opts.ode.rtol = 1e-13;
        opts.ode.atol = 1e-14;
        let sol = integrate_numeric(&wn, b, 2.0, &opts).unwrap();
        let m = r.size();
        let mut g = DMatrix::<f64>::identity(m, m);
        for piece in sol.pieces() {
            let mut p = DMatrix::<f64>::identity(m, m);
            for &k in wn.order() {
                p *= (&r.generators()[k] * -piece.v[k]).exp();
            }
            g = p * g;
        }
        let id = DMatrix::<f64>::identity(m, m);
        for method in [
            GroupIntegrator::Magnus4,
            GroupIntegrator::Rkmk4,
            GroupIntegrator::CrouchGrossman3,
        ] {
            let h = integrate_lie_system(method, &r, b, &id, 0.0, 2.0, 2000).unwrap();
            let err = (&h - &g).amax();
            assert!(err < 1e-9, "{name} {method}: {err:e}");
        }
    }
}

#[test]
fn path_variant() {
    let so3 = rep("so3");
    let a = |t: f64| -so3.element(&b_so3(t));
    let id = DMatrix::<f64>::identity(3, 3);
    let path =
        integrate_group_path(GroupIntegrator::CrouchGrossman3, a, &id, 0.0, 2.0, 40).unwrap();
    assert_eq!(path.len(), 41);
    assert_eq!(path[40].0, 2.0);
    let last = integrate_group(GroupIntegrator::CrouchGrossman3, a, &id, 0.0, 2.0, 40).unwrap();
    assert_eq!(path[40].1, last);
    for (t, g) in &path {
        assert!(orthogonality_defect(g) < 1e-13, "t = {t}");
    }
}

#[test]
fn bad_input_is_an_error() {
    let so3 = rep("so3");
    let id = DMatrix::<f64>::identity(3, 3);
    let a = |t: f64| -so3.element(&b_so3(t));
    for method in GroupIntegrator::ALL {
        assert_eq!(
            integrate_group(method, a, &id, 0.0, 1.0, 0),
            Err(IntegratorError::NoSteps)
        );
        for (t0, t1) in [(f64::NAN, 1.0), (0.0, f64::NEG_INFINITY)] {
            let e = integrate_group(method, a, &id, t0, t1, 10).unwrap_err();
            assert!(matches!(e, IntegratorError::NotFinite { .. }), "{e}");
        }
        let e = integrate_group(method, a, &DMatrix::zeros(3, 2), 0.0, 1.0, 10).unwrap_err();
        assert_eq!(e, IntegratorError::NotSquare { rows: 3, cols: 2 });
        let mut bad = id.clone();
        bad[(2, 0)] = f64::INFINITY;
        let e = integrate_group(method, a, &bad, 0.0, 1.0, 10).unwrap_err();
        assert!(matches!(e, IntegratorError::NotFinite { .. }), "{e}");
        // A(t) of another size than g0.
        let e = integrate_group(method, a, &DMatrix::identity(4, 4), 0.0, 1.0, 10).unwrap_err();
        assert!(
            matches!(
                e,
                IntegratorError::SizeMismatch {
                    size: 4,
                    rows: 3,
                    cols: 3,
                    ..
                }
            ),
            "{e}"
        );
        // Through ReductionError with `?`.
        let f = || -> Result<DMatrix<f64>, ReductionError> {
            Ok(integrate_lie_system(
                method,
                &so3,
                |_| vec![0.0; 2],
                &id,
                0.0,
                1.0,
                10,
            )?)
        };
        assert!(matches!(f(), Err(ReductionError::Controls { .. })));
    }
}
