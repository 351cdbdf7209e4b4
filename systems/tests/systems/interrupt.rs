//! Long work stops at its next check once its `Progress` handle's cancel
//! flag is set: the exact Wei–Norman derivation, the exact group laws, the
//! reduction, the Lie closure and the simulation each return their crate's
//! typed `Interrupted` error (a flag set before, or set by the progress callback
//! mid-way), and a handle that is never cancelled changes no result.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use lie_core::{LieAlgebra, Progress, catalogue};
use lie_groups::{Coordinates, ExactGroup, GroupError};
use lie_homogeneous::{HomogeneousError, VectorField, lie_closure, lie_closure_with};
use lie_reduction::{Reduction, ReductionError, WeiNorman};
use lie_systems::{Brockett, Controls, KinematicCar, Method, SimOptions, SystemError, simulate};

/// A handle whose callback sets the flag at its `after`-th report, and
/// counts the reports (checking `done <= total`).
fn stop_after(after: u64) -> (Progress, Arc<AtomicU64>) {
    let flag = Arc::new(AtomicBool::new(false));
    let seen = Arc::new(AtomicU64::new(0));
    let (f, s) = (flag.clone(), seen.clone());
    let p = Progress::new()
        .with_cancel(flag)
        .with_report(move |done, total| {
            assert!(done <= total, "{done} of {total}");
            if s.fetch_add(1, Ordering::Relaxed) + 1 >= after {
                f.store(true, Ordering::Relaxed);
            }
        });
    (p, seen)
}

fn cancelled() -> Progress {
    Progress::new().with_cancel(Arc::new(AtomicBool::new(true)))
}

#[test]
fn wei_norman_derivation_stops_mid_way() {
    let g = catalogue::by_name("chained:12").unwrap();
    let (p, seen) = stop_after(3);
    let e = WeiNorman::builder(&g).progress(&p).build().unwrap_err();
    assert!(matches!(e, ReductionError::Interrupted(_)), "{e}");
    assert_eq!(e.to_string(), "interrupted");
    // It stopped at the third column of twelve.
    assert_eq!(seen.load(Ordering::Relaxed), 3);
    let e = WeiNorman::builder(&g)
        .progress(&cancelled())
        .build()
        .unwrap_err();
    assert!(matches!(e, ReductionError::Interrupted(_)), "{e}");
    let (p, seen) = stop_after(u64::MAX);
    let with = WeiNorman::builder(&g).progress(&p).build().unwrap();
    let without = WeiNorman::builder(&g).build().unwrap();
    assert_eq!(with.equations(), without.equations());
    assert_eq!(seen.load(Ordering::Relaxed), 12);
}

#[test]
fn exact_group_laws_stop_mid_way() {
    let g = catalogue::by_name("chained:6").unwrap();
    for coords in [Coordinates::First, Coordinates::second(g.dim())] {
        let (p, seen) = stop_after(2);
        let e = ExactGroup::with_progress(&g, coords.clone(), &p).unwrap_err();
        assert!(matches!(e, GroupError::Interrupted(_)), "{e}");
        assert_eq!(seen.load(Ordering::Relaxed), 2);
        let e = ExactGroup::with_progress(&g, coords.clone(), &cancelled()).unwrap_err();
        assert!(matches!(e, GroupError::Interrupted(_)), "{e}");
        let (p, _) = stop_after(u64::MAX);
        let with = ExactGroup::with_progress(&g, coords.clone(), &p).unwrap();
        let without = ExactGroup::new(&g, coords).unwrap();
        assert_eq!(with.compose_law(), without.compose_law());
    }
}

#[test]
fn lie_closure_stops_mid_way() {
    // The chained form on R^6: d_x1 + x2 d_x3 + ... and d_x2 close on a
    // six-dimensional algebra after several brackets.
    let s = ["x1", "x2", "x3", "x4", "x5", "x6"];
    let x1 = VectorField::parse(&s, &["1", "0", "x2", "x3", "x4", "x5"]).unwrap();
    let x2 = VectorField::parse(&s, &["0", "1", "0", "0", "0", "0"]).unwrap();
    let fields = [x1, x2];
    let (p, seen) = stop_after(4);
    let e = lie_closure_with(&fields, 16, &p).unwrap_err();
    assert!(matches!(e, HomogeneousError::Interrupted(_)), "{e}");
    assert_eq!(seen.load(Ordering::Relaxed), 4);
    let e = lie_closure_with(&fields, 16, &cancelled()).unwrap_err();
    assert!(matches!(e, HomogeneousError::Interrupted(_)), "{e}");
    let (p, _) = stop_after(u64::MAX);
    let with = lie_closure_with(&fields, 16, &p).unwrap();
    assert_eq!(with.algebra, lie_closure(&fields, 16).unwrap().algebra);
    assert_eq!(with.fields.len(), 6);
}

#[test]
fn simulation_stops_mid_way() {
    let car = KinematicCar::new(1.0).unwrap();
    let u = Controls::constant(&[(2.0, vec![1.0, 0.3]), (2.0, vec![0.5, -0.2])]).unwrap();
    let x0 = [0.0, 0.0, 0.0, 0.0];
    for method in [Method::Direct, Method::Exact] {
        let o = SimOptions::new(method).with_progress(&cancelled());
        let e = simulate(&car, &x0, &u, &o).unwrap_err();
        assert!(matches!(e, SystemError::Interrupted(_)), "{method:?}: {e}");
        let (p, _) = stop_after(u64::MAX);
        let with = simulate(&car, &x0, &u, &SimOptions::new(method).with_progress(&p)).unwrap();
        let without = simulate(&car, &x0, &u, &SimOptions::new(method)).unwrap();
        assert_eq!(with.states, without.states);
    }
    // The direct method reports its time and stops after the step at which
    // the flag is set.
    let (p, seen) = stop_after(5);
    let o = SimOptions::new(Method::Direct).with_progress(&p);
    let e = simulate(&Brockett::new(), &[0.0, 0.0, 0.0], &u, &o).unwrap_err();
    assert!(matches!(e, SystemError::Interrupted(_)), "{e}");
    assert_eq!(seen.load(Ordering::Relaxed), 5);
}

#[test]
fn the_lazily_derived_matrix_laws_stop_mid_way() {
    // Ad, R and L (3 n columns), derived on demand with a handle.
    let g = catalogue::by_name("chained:6").unwrap();
    for coords in [Coordinates::First, Coordinates::second(6)] {
        let group = ExactGroup::new(&g, coords.clone()).unwrap();
        let e = group.derive_matrices(&cancelled()).unwrap_err();
        assert!(matches!(e, GroupError::Interrupted(_)), "{e}");
        let (p, seen) = stop_after(8);
        let e = group.derive_matrices(&p).unwrap_err();
        assert!(matches!(e, GroupError::Interrupted(_)), "{e}");
        assert_eq!(seen.load(Ordering::Relaxed), 8);
        // Not cancelled: the laws are those derived on first use. `Ad`
        // was complete when the flag stopped the run above at the eighth
        // column, so only `R` and `L` are derived now.
        let (p, seen) = stop_after(u64::MAX);
        group.derive_matrices(&p).unwrap();
        assert_eq!(seen.load(Ordering::Relaxed), 2 * 6 + 1);
        let fresh = ExactGroup::new(&g, coords).unwrap();
        assert_eq!(group.adjoint_law(), fresh.adjoint_law());
        assert_eq!(group.right_trivialized_law(), fresh.right_trivialized_law());
        assert_eq!(group.left_trivialized_law(), fresh.left_trivialized_law());
    }
}

#[test]
fn the_closure_of_a_spec_system_stops_mid_way() {
    let spec = lie_core::Spec::from_file(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/chained-form.toml"
    )))
    .unwrap();
    let e = lie_systems::SpecSystem::algebra_with(&spec, &[], &cancelled()).unwrap_err();
    assert!(matches!(e, SystemError::Interrupted(_)), "{e}");
    let (p, seen) = stop_after(2);
    let e = lie_systems::SpecSystem::algebra_with(&spec, &[], &p).unwrap_err();
    assert!(matches!(e, SystemError::Interrupted(_)), "{e}");
    assert_eq!(seen.load(Ordering::Relaxed), 2);
    let (p, _) = stop_after(u64::MAX);
    let with = lie_systems::SpecSystem::algebra_with(&spec, &[], &p).unwrap();
    assert_eq!(with, lie_systems::SpecSystem::algebra(&spec, &[]).unwrap());
    assert_eq!(with.dim(), 4);
}

/// The reduction of `g` by its last basis element.
fn reduce(g: &LieAlgebra, coords: Coordinates, p: &Progress) -> Result<Reduction, ReductionError> {
    Reduction::builder(g)
        .subgroup(&[g.dim() - 1])
        .coordinates(coords)
        .progress(p)
        .build()
}

#[test]
fn the_reduction_stops_at_every_report() {
    let g = catalogue::by_name("chained:6").unwrap();
    for coords in [Coordinates::First, Coordinates::second(g.dim())] {
        let (p, seen) = stop_after(u64::MAX);
        let with = reduce(&g, coords.clone(), &p).unwrap();
        let reports = seen.load(Ordering::Relaxed);
        // The reduction's own steps: a tick before each, from none done, then
        // the last with all of them done.
        let ticks = Arc::new(std::sync::Mutex::new(Vec::new()));
        let t = ticks.clone();
        let recorder =
            Progress::new().with_report(move |done, total| t.lock().unwrap().push((done, total)));
        let with_ticks = reduce(&g, coords.clone(), &recorder).unwrap();
        let steps = (with_ticks.inputs().len()
            + with_ticks.quotient().complement().len()
            + 1
            + g.dim()
            + with_ticks.quotient().subgroup().len()
            + 1) as u64;
        let ticks = ticks.lock().unwrap().clone();
        let own: Vec<(u64, u64)> = ticks.iter().copied().filter(|&(_, t)| t == steps).collect();
        assert_eq!(own, (0..=steps).map(|d| (d, steps)).collect::<Vec<_>>());
        assert_eq!(ticks.last(), Some(&(steps, steps)));
        // The group's Lyndon words, 2 n columns (Ad and R) and the reduction's own
        // 5 + 6 + 6 + 1 steps, at least.
        assert!(reports > 2 * 6 + 18, "{reports}");
        let without = Reduction::builder(&g)
            .subgroup(&[5])
            .coordinates(coords.clone())
            .build()
            .unwrap();
        assert_eq!(with.quotient_system(), without.quotient_system());
        assert_eq!(with.subgroup_system(), without.subgroup_system());
        // Stopped at its k-th report, in whichever stage, it returns the
        // typed error there and reports no more.
        for k in 1..=reports {
            let (p, seen) = stop_after(k);
            let e = reduce(&g, coords.clone(), &p).unwrap_err();
            assert!(matches!(e, ReductionError::Interrupted(_)), "{k}: {e}");
            assert_eq!(e.to_string(), "interrupted");
            assert_eq!(seen.load(Ordering::Relaxed), k);
        }
        let e = reduce(&g, coords, &cancelled()).unwrap_err();
        assert!(matches!(e, ReductionError::Interrupted(_)), "{e}");
    }
}
