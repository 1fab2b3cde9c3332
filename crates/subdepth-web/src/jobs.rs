//! All of the page's computation plumbing in one place: which requests run, their progress
//! (fraction, ETA, the rows finished so far), cancelling, and the finished core reports. The
//! panels only read [`Phase`]s. The work itself is the [`crate::engine::Engine`]'s (Web Workers
//! in the browser, slices on the calling thread natively).

use subdepth_core::Mode;
use subdepth_core::request::{ConstantsReport, ConstantsRequest};
use subdepth_core::request::{DepthReport, DepthRequest};
use web_time::{Duration, Instant};

use crate::engine::{Engine, EngineRequest, JobKind, JobOutput, JobState};

/// Progress of a running job.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    /// Fraction done, 0..1, from the walk's own counter.
    pub fraction: f64,
    /// Time since the job started.
    pub elapsed: Duration,
    /// Expected time left, once a little is done.
    pub eta: Option<Duration>,
}

/// What a panel shows for one computation.
#[derive(Clone, Copy, Debug)]
pub enum Phase<'a, T> {
    /// Nothing asked.
    Idle,
    /// Computing, with the rows finished so far (a report for a smaller k0), if any.
    Running(Progress, Option<&'a T>),
    /// The core's report, and how long it took.
    Done(&'a T, Duration),
    /// The core refused the request: its message.
    Failed(&'a str),
    /// The user cancelled it; the rows finished before, if any.
    Cancelled(Option<&'a T>),
}

impl<'a, T> Phase<'a, T> {
    /// Whether the job is still computing.
    pub fn running(&self) -> bool {
        matches!(self, Phase::Running(..))
    }

    /// The wall time from submission to the result, once done.
    pub fn took(&self) -> Option<Duration> {
        match self {
            Phase::Done(_, t) => Some(*t),
            _ => None,
        }
    }

    /// The rows to show: the final report, or those finished so far.
    pub fn rows(&self) -> Option<&'a T> {
        match self {
            Phase::Done(r, _) => Some(r),
            Phase::Running(_, r) | Phase::Cancelled(r) => *r,
            _ => None,
        }
    }
}

/// Timing of the computing slices on the calling thread (`window.subdepth.state()` reports
/// them; with Web Workers they measure only the polling).
#[derive(Clone, Debug, Default)]
pub struct SliceStats {
    /// The longest computing slice of one frame.
    pub max: Duration,
    /// Every slice of the current computation, in ms.
    pub slices: Vec<f32>,
    /// Kept for the `state()` shape: the longest unsliced call (none any more).
    pub max_finish: Duration,
}

/// The page's computations: the constants table, the depth table of the chosen mode and of
/// the other mode (for the plot).
pub struct Jobs {
    engine: Engine,
    mode: Mode,
    /// Slice timing.
    pub stats: SliceStats,
}

impl Default for Jobs {
    fn default() -> Self {
        Jobs {
            engine: Engine::new(),
            mode: Mode::Sound,
            stats: SliceStats::default(),
        }
    }
}

fn other(mode: Mode) -> Mode {
    match mode {
        Mode::Sound => Mode::Paper,
        Mode::Paper => Mode::Sound,
    }
}

fn progress(p: &crate::engine::Progress) -> Progress {
    Progress {
        fraction: p.fraction,
        elapsed: p.elapsed,
        eta: p.eta,
    }
}

fn phase<'a, T>(
    state: &'a JobState,
    took: Option<Duration>,
    pick: impl Fn(&'a JobOutput) -> Option<&'a T>,
) -> Phase<'a, T> {
    match state {
        JobState::Idle => Phase::Idle,
        JobState::Running(p) => Phase::Running(progress(p), p.partial.as_ref().and_then(&pick)),
        JobState::Done(o) => match pick(o) {
            Some(r) => Phase::Done(r, took.unwrap_or_default()),
            None => Phase::Failed("unexpected result"),
        },
        JobState::Failed(e) => Phase::Failed(e),
        JobState::Cancelled(p) => Phase::Cancelled(p.as_ref().and_then(&pick)),
    }
}

impl Jobs {
    /// Asks for these requests: a changed request cancels its running job and starts anew
    /// (`None` for `other`: no second depth table). Returns true if anything restarted.
    pub fn submit(
        &mut self,
        constants: &ConstantsRequest,
        depth: &DepthRequest,
        other_req: Option<&DepthRequest>,
    ) -> bool {
        self.mode = depth.mode.unwrap_or_default();
        let mut changed = self
            .engine
            .submit(EngineRequest::Constants(constants.clone()));
        if changed {
            self.stats.slices.clear();
        }
        changed |= self.engine.submit(EngineRequest::Depth(depth.clone()));
        let quiet = JobKind::Depth(other(self.mode));
        self.engine.set_quiet(quiet, true);
        self.engine.set_quiet(JobKind::Depth(self.mode), false);
        match other_req {
            // The other mode's table (the plot's second line) waits until the shown tables are
            // done: its walk is as long as theirs, and on two cores it would take their CPU.
            // A stale one is cleared meanwhile, so the plot never draws it for new inputs.
            Some(o) if self.shown_running() => {
                let o = EngineRequest::Depth(o.clone());
                if self.engine.request(quiet) != Some(&o)
                    && !matches!(self.engine.state(quiet), JobState::Idle)
                {
                    self.engine.clear(quiet);
                }
            }
            Some(o) => {
                self.engine.submit(EngineRequest::Depth(o.clone()));
            }
            None => {
                let kind = JobKind::Depth(other(self.mode));
                if !matches!(self.engine.state(kind), JobState::Idle) {
                    self.engine.clear(kind);
                }
            }
        }
        changed
    }

    /// Stops every running job; each says "Cancelled" (keeping the rows finished) until its
    /// request changes or [`Jobs::restart`] is called. Returns true if something was running.
    pub fn cancel(&mut self) -> bool {
        let kinds = [
            JobKind::Constants,
            JobKind::Depth(Mode::Sound),
            JobKind::Depth(Mode::Paper),
        ];
        let running = kinds.iter().any(|k| self.engine.state(*k).is_running());
        for k in kinds {
            self.engine.cancel(k);
        }
        running
    }

    /// Starts the cancelled jobs again with the same requests.
    pub fn restart(&mut self) {
        for k in [
            JobKind::Constants,
            JobKind::Depth(Mode::Sound),
            JobKind::Depth(Mode::Paper),
        ] {
            if matches!(self.engine.state(k), JobState::Cancelled(_))
                && let Some(r) = self.engine.request(k).cloned()
            {
                self.engine.restart(r);
            }
        }
    }

    /// Brings the jobs up to date (one frame's budget of computing when on this thread).
    /// Returns true while anything runs.
    pub fn poll(&mut self) -> bool {
        let was = self.shown_running();
        let t0 = Instant::now();
        let repaint = self.engine.poll();
        let took = t0.elapsed();
        if was || self.shown_running() {
            self.stats.max = self.stats.max.max(took);
            self.stats.slices.push(took.as_secs_f32() * 1e3);
        }
        repaint
    }

    /// Between frames, when a worker's message arrived ([`Engine::pump`]). Returns whether
    /// work is left for another pump.
    pub fn pump(&mut self) -> bool {
        self.engine.pump()
    }

    /// Whether the constants or the chosen mode's depth table is computing.
    pub fn shown_running(&self) -> bool {
        self.constants().running() || self.depth().running()
    }

    /// The constants table.
    pub fn constants(&self) -> Phase<'_, ConstantsReport> {
        phase(
            self.engine.state(JobKind::Constants),
            self.engine.took(JobKind::Constants),
            JobOutput::constants,
        )
    }

    /// The depth table of the chosen mode.
    pub fn depth(&self) -> Phase<'_, DepthReport> {
        let k = JobKind::Depth(self.mode);
        phase(self.engine.state(k), self.engine.took(k), JobOutput::depth)
    }

    /// The depth table of the other mode (plot only).
    pub fn other(&self) -> Phase<'_, DepthReport> {
        let k = JobKind::Depth(other(self.mode));
        phase(self.engine.state(k), self.engine.took(k), JobOutput::depth)
    }

    /// The request of the depth table shown.
    pub fn depth_request(&self) -> Option<&DepthRequest> {
        match self.engine.request(JobKind::Depth(self.mode)) {
            Some(EngineRequest::Depth(r)) => Some(r),
            _ => None,
        }
    }

    /// The request of the constants table shown.
    pub fn constants_request(&self) -> Option<&ConstantsRequest> {
        match self.engine.request(JobKind::Constants) {
            Some(EngineRequest::Constants(r)) => Some(r),
            _ => None,
        }
    }

    /// Expected time of a constants walk to `k` of arity `m` for rules of length `len`
    /// ([`expected_walk_time`], with `m^k` classes as [`binary_k`]), calibrated by the last
    /// finished walk when it was long enough.
    pub fn expected(&self, k: usize, m: usize, len: usize) -> Duration {
        let last = match (self.constants(), self.constants_request()) {
            (Phase::Done(r, t), Some(_)) => Some((
                binary_k(r.k0, r.scheme.arity),
                r.scheme.a0.len().max(r.scheme.a1.len()),
                t,
            )),
            _ => None,
        };
        expected_walk_time(binary_k(k, m), len, last)
    }
}

/// The benchmark's cost of one residue class per rule entry: weissman6 (6 entries) at K = 20
/// takes about 0.5 s natively and its walk visits about 2^21 classes, i.e. 0.5 s / (2^21 · 6)
/// ≈ 40 ns (issue 10's table: about 30 ms at K = 16 in wasm, the same rate).
pub const CLASS_COST_PER_ENTRY: Duration = Duration::from_nanos(40);

/// A finished walk calibrates the estimate only when it visited at least this many residue
/// classes (2^15, K ≥ 14): a shorter one is dominated by start-up costs (a K = 2 walk that took
/// 0.4 s while the worker compiled its wasm once predicted "1866 min" for K = 20).
pub const CALIBRATION_MIN_CLASSES: f64 = 32768.0;

/// A calibrated cost is kept within this factor of [`CLASS_COST_PER_ENTRY`] either way, so one
/// odd run (a busy machine) cannot make the note absurd.
pub const CALIBRATION_MAX_FACTOR: f64 = 8.0;

/// The residue classes a constants walk to `k` visits: 2^(k+1) (each step of K doubles them).
fn walk_classes(k: usize) -> f64 {
    2f64.powi(k.min(1000) as i32 + 1)
}

/// A walk of arity `m` to `k` as the `K` of a binary walk of as many classes
/// (`m^k = 2^(k log₂ m)`), for [`expected_walk_time`].
pub fn binary_k(k: usize, m: usize) -> usize {
    (k as f64 * (m.max(2) as f64).log2()).round() as usize
}

/// Expected time of a constants walk to `k` for rules of length `len`: classes × entries ×
/// the cost per class and entry, which is [`CLASS_COST_PER_ENTRY`] or, when `last` (K, rule
/// length, time taken of a finished walk) visited at least [`CALIBRATION_MIN_CLASSES`], that
/// walk's own rate, bounded by [`CALIBRATION_MAX_FACTOR`].
///
/// ```
/// use subdepth_web::jobs::expected_walk_time;
/// use web_time::Duration;
/// // weissman6 at K = 20: the benchmark's half second.
/// let t = expected_walk_time(20, 6, None);
/// assert!(t > Duration::from_millis(250) && t < Duration::from_secs(1));
/// ```
pub fn expected_walk_time(
    k: usize,
    len: usize,
    last: Option<(usize, usize, Duration)>,
) -> Duration {
    let base = CLASS_COST_PER_ENTRY.as_secs_f64();
    let cost = match last {
        Some((k_last, len_last, t)) if walk_classes(k_last) >= CALIBRATION_MIN_CLASSES => {
            let measured = t.as_secs_f64() / (walk_classes(k_last) * len_last.max(1) as f64);
            measured.clamp(base / CALIBRATION_MAX_FACTOR, base * CALIBRATION_MAX_FACTOR)
        }
        _ => base,
    };
    Duration::from_secs_f64((walk_classes(k) * len.max(1) as f64 * cost).min(1e9))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn secs(t: Duration) -> f64 {
        t.as_secs_f64()
    }

    #[test]
    fn the_other_modes_table_waits_for_the_shown_ones_and_a_stale_one_goes() {
        let mut jobs = Jobs::default();
        let c = |w: &str| -> ConstantsRequest {
            serde_json::from_str(&format!(
                r#"{{"scheme": "dlg4", "params": {{"w": "{w}"}}, "k0": 12, "which": "curve"}}"#
            ))
            .unwrap()
        };
        let d = |w: &str, mode: &str| -> DepthRequest {
            serde_json::from_str(&format!(
                r#"{{"scheme": "dlg4", "params": {{"w": "{w}"}}, "k0": 12, "mode": "{mode}", "beta": "1", "eps": ["1e-6"]}}"#
            ))
            .unwrap()
        };
        let submit = |jobs: &mut Jobs, w: &str| {
            jobs.submit(&c(w), &d(w, "sound"), Some(&d(w, "paper")));
        };
        submit(&mut jobs, "3/40");
        assert!(jobs.shown_running());
        assert!(matches!(jobs.other(), Phase::Idle));
        // The page submits every frame; the other table starts once the shown ones are done.
        while jobs.shown_running() {
            submit(&mut jobs, "3/40");
            jobs.poll();
            assert!(matches!(jobs.other(), Phase::Idle));
        }
        submit(&mut jobs, "3/40");
        while jobs.poll() {}
        let paper = d("3/40", "paper").run().unwrap();
        assert!(matches!(jobs.other(), Phase::Done(r, _) if *r == paper));
        // New inputs: the old other table is gone at once (the plot must not draw it), and the
        // new one comes after the shown tables.
        submit(&mut jobs, "1/16");
        assert!(matches!(jobs.other(), Phase::Idle));
        while jobs.shown_running() || jobs.other().running() || matches!(jobs.other(), Phase::Idle)
        {
            submit(&mut jobs, "1/16");
            jobs.poll();
        }
        assert!(
            matches!(jobs.other(), Phase::Done(r, _) if *r == d("1/16", "paper").run().unwrap())
        );
    }

    #[test]
    fn estimate_is_the_benchmarks_rate_without_a_long_walk() {
        // weissman6 K = 20: about 0.5 s natively (the benchmark); within a factor 2.
        let t = secs(expected_walk_time(20, 6, None));
        assert!((0.25..=1.0).contains(&t), "{t} s");
        // The review's case: a K = 2 walk that took 0.43 s (start-up). The old estimate scaled
        // it by 2^18 to 1866 min; a walk that short does not calibrate.
        let t = secs(expected_walk_time(
            20,
            6,
            Some((2, 6, Duration::from_millis(427))),
        ));
        assert!((0.25..=1.0).contains(&t), "{t} s");
    }

    #[test]
    fn a_long_walk_calibrates_the_estimate() {
        // wasm twice as slow as native: 60 ms for weissman6 at K = 16 → 16 × 60 ms at K = 20.
        let t = secs(expected_walk_time(
            20,
            6,
            Some((16, 6, Duration::from_millis(60))),
        ));
        assert!((t - 0.96).abs() < 0.01, "{t} s");
        // The same rate from a walk of 4-point rules carries over to 6 entries.
        let t = secs(expected_walk_time(
            20,
            6,
            Some((16, 4, Duration::from_millis(40))),
        ));
        assert!((t - 0.96).abs() < 0.01, "{t} s");
        // Each +1 doubles; twice the entries, twice the time.
        let a = secs(expected_walk_time(18, 6, None));
        assert!((secs(expected_walk_time(19, 6, None)) / a - 2.0).abs() < 1e-9);
        assert!((secs(expected_walk_time(18, 12, None)) / a - 2.0).abs() < 1e-9);
    }

    #[test]
    fn an_odd_walk_moves_the_estimate_by_a_bounded_factor() {
        let base = secs(expected_walk_time(20, 6, None));
        let slow = secs(expected_walk_time(
            20,
            6,
            Some((16, 6, Duration::from_secs(100))),
        ));
        assert!((slow / base - CALIBRATION_MAX_FACTOR).abs() < 1e-9);
        let fast = secs(expected_walk_time(20, 6, Some((16, 6, Duration::ZERO))));
        assert!((base / fast - CALIBRATION_MAX_FACTOR).abs() < 1e-9);
    }
}
