//! Progress reports and cancellation of long work.

use std::fmt;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// Long work was stopped through its [`Progress`] handle's cancel flag
/// (in the command line, by Ctrl-C).
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("interrupted")]
pub struct Interrupted;

/// A callback told `(done, total)` steps of a piece of long work.
type Report = Arc<dyn Fn(u64, u64) + Send + Sync>;

/// The handle long work (exact derivations, closures, simulations) is
/// given: a shared cancel flag it checks at natural loop boundaries, and
/// an optional callback it tells how far it is.
///
/// The default handle never cancels and reports to nobody, so the work
/// runs exactly as without it; the results never depend on the handle. A
/// caller that wants to stop the work sets the flag (from another thread,
/// or a signal handler); the work then returns its crate's `Interrupted`
/// error at the next check, with no partial result. The callback is told
/// `(done, total)` in the work's own units (columns, brackets, steps),
/// `total` being the best estimate known at the time.
///
/// # Examples
///
/// ```
/// use std::sync::Arc;
/// use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
/// use lie_core::{Interrupted, Progress};
///
/// let seen = Arc::new(AtomicU64::new(0));
/// let s = seen.clone();
/// let flag = Arc::new(AtomicBool::new(false));
/// let p = Progress::new()
///     .with_cancel(flag.clone())
///     .with_report(move |done, _total| s.store(done, Ordering::Relaxed));
/// assert_eq!(p.tick(3, 10), Ok(()));
/// assert_eq!(seen.load(Ordering::Relaxed), 3);
/// flag.store(true, Ordering::Relaxed);
/// assert_eq!(p.check(), Err(Interrupted));
/// assert_eq!(Progress::new().check(), Ok(()));
/// ```
#[derive(Clone, Default)]
pub struct Progress {
    cancel: Option<Arc<AtomicBool>>,
    report: Option<Report>,
}

impl fmt::Debug for Progress {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Progress")
            .field("cancelled", &self.is_cancelled())
            .field("reports", &self.report.is_some())
            .finish()
    }
}

impl PartialEq for Progress {
    /// Handles compare equal when they share the same flag and callback
    /// (or both have none): options holding one stay comparable.
    fn eq(&self, other: &Progress) -> bool {
        let flag = match (&self.cancel, &other.cancel) {
            (None, None) => true,
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            _ => false,
        };
        let report = match (&self.report, &other.report) {
            (None, None) => true,
            (Some(a), Some(b)) => std::ptr::addr_eq(Arc::as_ptr(a), Arc::as_ptr(b)),
            _ => false,
        };
        flag && report
    }
}

impl Progress {
    /// A handle that never cancels and reports to nobody.
    pub fn new() -> Progress {
        Progress::default()
    }

    /// With a cancel flag: once it is `true`, [`Progress::check`] fails.
    pub fn with_cancel(mut self, flag: Arc<AtomicBool>) -> Progress {
        self.cancel = Some(flag);
        self
    }

    /// With a callback told `(done, total)` by [`Progress::tick`].
    pub fn with_report(mut self, report: impl Fn(u64, u64) + Send + Sync + 'static) -> Progress {
        self.report = Some(Arc::new(report));
        self
    }

    /// Whether the cancel flag is set.
    pub fn is_cancelled(&self) -> bool {
        self.cancel
            .as_ref()
            .is_some_and(|f| f.load(Ordering::Relaxed))
    }

    /// `Err(Interrupted)` once the cancel flag is set.
    ///
    /// # Errors
    ///
    /// [`Interrupted`] when the flag is set.
    pub fn check(&self) -> Result<(), Interrupted> {
        if self.is_cancelled() {
            Err(Interrupted)
        } else {
            Ok(())
        }
    }

    /// Tells the callback `(done, total)`, then [`Progress::check`]s.
    ///
    /// # Errors
    ///
    /// [`Interrupted`] when the flag is set.
    pub fn tick(&self, done: u64, total: u64) -> Result<(), Interrupted> {
        if let Some(r) = &self.report {
            r(done, total);
        }
        self.check()
    }
}
