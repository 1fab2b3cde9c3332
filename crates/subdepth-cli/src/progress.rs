//! Progress on stderr for long walks, shown only when stderr is a terminal.

use std::io::IsTerminal;

use subdepth_core::convolution::JobStatus;

/// Drives `step` to completion, drawing a progress bar when it takes more than a moment and
/// stderr is a terminal.
pub(crate) fn drive(label: &str, mut step: impl FnMut(u64) -> JobStatus) {
    let start = std::time::Instant::now();
    let tty = std::io::stderr().is_terminal();
    let mut bar: Option<indicatif::ProgressBar> = None;
    loop {
        match step(1 << 15) {
            JobStatus::Done => break,
            JobStatus::Running { fraction } => {
                if tty && bar.is_none() && start.elapsed().as_millis() > 300 {
                    let b = indicatif::ProgressBar::new(1000);
                    b.set_message(label.to_string());
                    if let Ok(style) = indicatif::ProgressStyle::with_template(
                        "{msg} [{bar:40}] {percent}% ({eta} left)",
                    ) {
                        b.set_style(style);
                    }
                    bar = Some(b);
                }
                if let Some(b) = &bar {
                    b.set_position((fraction * 1000.0) as u64);
                }
            }
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
}
