//! What the engine costs the page's main thread ([`PollStats`]) and when a worker's message
//! wakes the page to repaint.

use serde::Serialize;
use web_time::Duration;

/// How often a page waiting for a worker repaints to show the percentage and ETA (new rows and
/// results repaint at once). Once a second: drawing a frame costs little on a GPU, but with
/// software rendering (~100-250 ms a frame on a loaded 2-core machine) more frequent repaints
/// would take the worker's core.
pub const PROGRESS_REPAINT: Duration = Duration::from_millis(1000);

/// How soon new rows of a running job are drawn: rows that arrive within this time share one
/// frame (a walk's ladder and its parts bring rows in several messages), and an end is drawn at
/// once. With software rendering each frame drawn during a walk costs its workers ~50 ms of CPU.
pub const ROWS_REPAINT: Duration = Duration::from_millis(250);

thread_local! {
    pub(super) static REPAINT: std::cell::RefCell<Option<egui::Context>> = const { std::cell::RefCell::new(None) };
}

/// Lets the workers' messages wake `ctx` (the web page registers its context once): then
/// [`super::Engine::poll`] no longer asks for a repaint every frame while a worker computes.
pub fn set_repaint_context(ctx: &egui::Context) {
    REPAINT.with(|r| *r.borrow_mut() = Some(ctx.clone()));
}

/// Whether a worker's message changes more than the percentage: rows, a result, an end.
#[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
pub(super) fn wakes(message: &str) -> bool {
    ["\"partial\":{", "\"done\"", "\"failed\"", "\"cancelled\""]
        .iter()
        .any(|k| message.contains(k))
}

thread_local! {
    static PUMP: std::cell::RefCell<Option<Box<dyn Fn()>>> = const { std::cell::RefCell::new(None) };
}

/// Asks the registered repaint context for a frame within `after`; false if none is registered
/// (natively and in tests without one, the caller repaints every frame instead).
pub(super) fn ask_frame(after: Duration) -> bool {
    REPAINT.with(|r| match r.borrow().as_ref() {
        Some(ctx) => {
            ctx.request_repaint_after(after);
            true
        }
        None => false,
    })
}

/// Registers how the web page schedules a [`super::Engine::pump`] of its engine in a task of
/// its own, soon (the engine lives in the app, which only the page can reach from an event).
/// Workers' messages then are read as they arrive, not at the next frame.
pub fn set_pump(schedule: impl Fn() + 'static) {
    PUMP.with(|p| *p.borrow_mut() = Some(Box::new(schedule)));
}

/// Schedules a pump if the page registered one; false if not (then only frames read).
pub(super) fn pump_soon() -> bool {
    PUMP.with(|p| match p.borrow().as_ref() {
        Some(schedule) => {
            schedule();
            true
        }
        None => false,
    })
}

/// A worker's message arrived: a pump reads it soon, or, without one, a frame does (asked for
/// when the message [`wakes`]; only then is the message scanned).
#[cfg(target_arch = "wasm32")]
pub(crate) fn arrived(message: &str) {
    if !pump_soon() && wakes(message) {
        ask_frame(super::NEXT_FRAME);
    }
}

/// What [`super::Engine::poll`] cost the calling thread (the page's main thread): with workers only
/// reading their messages, without them also the computing slices. `window.subdepth.engineStats()`
/// returns it as JSON.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct PollStats {
    /// Calls of `poll` while a job was running.
    pub polls: u64,
    /// The longest call, in milliseconds.
    pub max_ms: f64,
    /// All calls together, in milliseconds.
    pub total_ms: f64,
}

impl PollStats {
    pub(super) fn record(&mut self, took: Duration, busy: bool) {
        let ms = took.as_secs_f64() * 1e3;
        if busy || ms > 0.5 {
            self.polls += 1;
            self.max_ms = self.max_ms.max(ms);
            self.total_ms += ms;
        }
    }
}

thread_local! {
    pub(super) static POLL_STATS: std::cell::RefCell<PollStats> = std::cell::RefCell::new(PollStats::default());
}

/// The [`PollStats`] of this thread's engines since the last [`reset_poll_stats`].
pub fn poll_stats() -> PollStats {
    POLL_STATS.with(|s| s.borrow().clone())
}

/// Starts the [`PollStats`] afresh.
pub fn reset_poll_stats() {
    POLL_STATS.with(|s| *s.borrow_mut() = PollStats::default());
}
