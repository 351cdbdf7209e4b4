//! Ctrl-C and progress bars for long work.
//!
//! [`install`] makes SIGINT set one process-wide cancel flag; every long
//! library call gets a [`lie_core::Progress`] holding it ([`progress`]),
//! checks it at its loop boundaries and returns its `Interrupted` error;
//! `main` then prints `interrupted` and exits with status 130, having
//! printed nothing of the result. Work that does not check the flag in
//! time is ended by a watchdog after [`GRACE`], with the same message and
//! status; a second Ctrl-C ends the process at once.

use std::io::IsTerminal;
use std::sync::Arc;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use lie_core::Progress;

/// How long the watchdog waits for the work to stop by itself.
pub const GRACE: Duration = Duration::from_secs(2);

/// Work shorter than this shows no bar.
const QUIET: Duration = Duration::from_secs(1);

/// The exit status of an interrupted command (128 + SIGINT).
pub const EXIT_STATUS: u8 = 130;

/// The message of an interrupted command.
pub const MESSAGE: &str = "interrupted";

fn flag() -> &'static Arc<AtomicBool> {
    static FLAG: OnceLock<Arc<AtomicBool>> = OnceLock::new();
    FLAG.get_or_init(|| Arc::new(AtomicBool::new(false)))
}

/// Whether Ctrl-C was pressed.
pub fn interrupted() -> bool {
    flag().load(Ordering::Relaxed)
}

/// Makes SIGINT set the cancel flag (a second one terminates at once) and
/// starts the watchdog. If the handler cannot be installed, Ctrl-C keeps
/// its default effect.
pub fn install() {
    let f = flag();
    // The first registered action runs first: when the flag is already set
    // (a second Ctrl-C), restore the default and terminate.
    let ok =
        signal_hook::flag::register_conditional_default(signal_hook::consts::SIGINT, f.clone())
            .and_then(|_| signal_hook::flag::register(signal_hook::consts::SIGINT, f.clone()));
    if ok.is_err() {
        return;
    }
    std::thread::spawn(|| {
        while !interrupted() {
            std::thread::sleep(Duration::from_millis(20));
        }
        std::thread::sleep(GRACE);
        eprintln!("{MESSAGE}");
        std::process::exit(i32::from(EXIT_STATUS));
    });
}

/// A progress bar that clears itself when dropped.
pub struct Bar(Option<ProgressBar>);

impl Drop for Bar {
    fn drop(&mut self) {
        if let Some(b) = &self.0 {
            b.finish_and_clear();
        }
    }
}

/// A progress handle with the cancel flag and, when `show` (not `--json`)
/// and standard error is a terminal, a bar labelled `label` that appears
/// once the work has taken more than a second.
pub fn progress(label: &str, show: bool) -> (Progress, Bar) {
    let p = Progress::new().with_cancel(flag().clone());
    if !(show && std::io::stderr().is_terminal()) {
        return (p, Bar(None));
    }
    let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::hidden());
    bar.set_style(
        ProgressStyle::with_template(&format!("{label} {{bar:40}} {{pos}}/{{len}} {{elapsed}}"))
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let start = Instant::now();
    let shown = AtomicBool::new(false);
    let b = bar.clone();
    let p = p.with_report(move |done, total| {
        if !shown.load(Ordering::Relaxed) {
            if start.elapsed() < QUIET {
                return;
            }
            shown.store(true, Ordering::Relaxed);
            b.set_draw_target(ProgressDrawTarget::stderr());
        }
        b.set_length(total);
        b.set_position(done);
    });
    (p, Bar(Some(bar)))
}
