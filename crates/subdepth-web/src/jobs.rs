//! All of the page's computation plumbing in one place: which requests run, their progress
//! (fraction, ETA, the rows finished so far), cancelling, and the finished core reports. The
//! panels only read [`Phase`]s. The work itself is the [`crate::engine::Engine`]'s (Web Workers
//! in the browser, slices on the calling thread natively).

use subdepth_core::Mode;
use subdepth_core::depth_request::{DepthReport, DepthRequest};
use subdepth_core::request::{ConstantsReport, ConstantsRequest};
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
        match other_req {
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

    /// Expected time of a constants walk to `k` for rules of length `len`: the last finished
    /// walk scaled by `2^(k − K)` (each step of K doubles the residue classes) and by the rule
    /// length; before any long enough walk, a measured rate (about 30 ms for weissman6 at
    /// K = 16 in wasm, issue 10's table).
    pub fn expected(&self, k: usize, len: usize) -> Duration {
        let last = match (self.constants(), self.constants_request()) {
            (Phase::Done(r, t), Some(_)) if t > Duration::from_millis(5) => {
                Some((r.k0, r.scheme.a0.len().max(r.scheme.a1.len()), t))
            }
            _ => None,
        };
        let (k_last, len_last, t_last) = last.unwrap_or((16, 6, Duration::from_millis(30)));
        let scale =
            2f64.powi(k as i32 - k_last as i32) * (len.max(1) as f64 / len_last.max(1) as f64);
        t_last.mul_f64(scale.clamp(0.0, 1e9))
    }
}
