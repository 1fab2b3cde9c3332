//! Progress on stderr for long computations, shown only when stderr is a terminal and the work
//! has already taken a moment (so quick commands and pipes print nothing extra).
//!
//! Two entry points: [`drive`] steps an incremental job (`ConstantsJob`, `NormsJob`, …) to its
//! end, and [`Progress`] is a bar over any count of items (tables, polygons, levels) for loops
//! that call [`Progress::inc`].

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use subdepth_core::convolution::JobStatus;

/// How long a computation runs before its bar appears.
const DELAY: Duration = Duration::from_millis(700);

/// A progress bar over `total` units that appears only once the work has run for a moment and
/// only when stderr is a terminal; it is cleared when dropped or [`finish`](Self::finish)ed.
pub(crate) struct Progress {
    label: String,
    total: u64,
    done: u64,
    start: Instant,
    tty: bool,
    bar: Option<indicatif::ProgressBar>,
}

impl Progress {
    /// A bar labelled `label` over `total` units.
    pub(crate) fn new(label: &str, total: u64) -> Self {
        Progress {
            label: label.to_string(),
            total: total.max(1),
            done: 0,
            start: Instant::now(),
            tty: std::io::stderr().is_terminal(),
            bar: None,
        }
    }

    /// `n` more units done.
    pub(crate) fn inc(&mut self, n: u64) {
        self.set(self.done + n);
    }

    /// Sets the fraction done (0..1).
    pub(crate) fn set_fraction(&mut self, fraction: f64) {
        self.set((fraction.clamp(0.0, 1.0) * self.total as f64) as u64);
    }

    fn set(&mut self, done: u64) {
        self.done = done.min(self.total);
        if self.tty && self.bar.is_none() && self.start.elapsed() > DELAY {
            let b = indicatif::ProgressBar::new(self.total);
            b.set_message(self.label.clone());
            if let Ok(style) =
                indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {percent}% ({eta} left)")
            {
                b.set_style(style);
            }
            self.bar = Some(b);
        }
        if let Some(b) = &self.bar {
            b.set_position(self.done);
        }
    }

    /// Clears the bar.
    pub(crate) fn finish(self) {}
}

impl Drop for Progress {
    fn drop(&mut self) {
        if let Some(b) = self.bar.take() {
            b.finish_and_clear();
        }
    }
}

/// Drives `step` to completion, drawing a progress bar when it takes more than a moment and
/// stderr is a terminal.
pub(crate) fn drive(label: &str, mut step: impl FnMut(u64) -> JobStatus) {
    let mut p = Progress::new(label, 1000);
    while let JobStatus::Running { fraction } = step(1 << 15) {
        p.set_fraction(fraction);
    }
    p.finish();
}
