//! The reduction stops at its next check once its `Progress` handle's
//! cancel flag is set, in every stage (the group's laws, the matrix laws,
//! the reduction's own loops), with the typed `Interrupted` error; a
//! handle that is never cancelled changes no result.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use lie_core::{LieAlgebra, Progress, catalogue};
use lie_groups::Coordinates;
use lie_reduction::{Reduction, ReductionError};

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
        // The group's Lyndon words, 3 n columns and the reduction's own
        // 5 + 6 + 6 + 1 steps, at least.
        assert!(reports > 3 * 6 + 18, "{reports}");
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
        let stop = Progress::new().with_cancel(Arc::new(AtomicBool::new(true)));
        let e = reduce(&g, coords, &stop).unwrap_err();
        assert!(matches!(e, ReductionError::Interrupted(_)), "{e}");
    }
}
