//! All of the page's computation plumbing in one place: which requests run, their progress
//! (fraction, ETA), cancelling, and the finished core reports. The panels only read [`Phase`]s.
//!
//! Today the walks run in slices on the calling thread (`compute.rs` and the core's
//! `DepthJob`); the worker engine (issue 10) replaces the inside of this module only.

use subdepth_core::convolution::JobStatus;
use subdepth_core::depth_request::{DepthJob, DepthReport, DepthRequest};
use subdepth_core::request::{ConstantsReport, ConstantsRequest};
use web_time::{Duration, Instant};

use crate::compute::{Computation, FRAME_BUDGET, adapt_chunk};

/// Progress of a running job.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    /// Fraction done, 0..1, from the walk's own counter.
    pub fraction: f64,
    /// Time since the job started.
    pub elapsed: Duration,
    /// Expected time left (elapsed × (1 − f) / f), once a little is done.
    pub eta: Option<Duration>,
}

/// What a panel shows for one computation.
#[derive(Clone, Copy, Debug)]
pub enum Phase<'a, T> {
    /// Nothing asked.
    Idle,
    /// Computing.
    Running(Progress),
    /// The core's report, and how long it took.
    Done(&'a T, Duration),
    /// The core refused the request: its message.
    Failed(&'a str),
    /// The user cancelled it.
    Cancelled,
}

impl<T> Phase<'_, T> {
    /// Whether the job is still computing.
    pub fn running(&self) -> bool {
        matches!(self, Phase::Running(_))
    }
}

enum Work {
    Constants(Box<Computation>),
    Depth(Box<DepthJob>),
}

enum State<T> {
    Idle,
    Running {
        work: Work,
        started: Instant,
        fraction: f64,
    },
    Done(Box<T>, Duration),
    Failed(String),
    Cancelled,
}

/// One kind of job: its request and state.
struct Slot<R, T> {
    req: Option<R>,
    state: State<T>,
}

impl<R: PartialEq + Clone, T> Slot<R, T> {
    fn new() -> Self {
        Slot {
            req: None,
            state: State::Idle,
        }
    }

    fn phase(&self) -> Phase<'_, T> {
        match &self.state {
            State::Idle => Phase::Idle,
            State::Running {
                started, fraction, ..
            } => {
                let elapsed = started.elapsed();
                let f = *fraction;
                let eta = (f > 0.02 && elapsed > Duration::from_millis(200))
                    .then(|| elapsed.mul_f64((1.0 - f) / f));
                Phase::Running(Progress {
                    fraction: f,
                    elapsed,
                    eta,
                })
            }
            State::Done(r, t) => Phase::Done(r, *t),
            State::Failed(e) => Phase::Failed(e),
            State::Cancelled => Phase::Cancelled,
        }
    }

    fn cancel(&mut self) -> bool {
        if matches!(self.state, State::Running { .. }) {
            self.state = State::Cancelled;
            return true;
        }
        false
    }
}

fn start_constants(req: &ConstantsRequest) -> State<ConstantsReport> {
    match Computation::start(req) {
        Computation::Failed(e) => State::Failed(e),
        c => State::Running {
            work: Work::Constants(Box::new(c)),
            started: Instant::now(),
            fraction: 0.0,
        },
    }
}

fn start_depth(req: &DepthRequest) -> State<DepthReport> {
    match req.start() {
        Ok(job) => State::Running {
            work: Work::Depth(Box::new(job)),
            started: Instant::now(),
            fraction: 0.0,
        },
        Err(e) => State::Failed(e.to_string()),
    }
}

/// Timing of the computing slices (`window.subdepth.state()` reports them).
#[derive(Clone, Debug, Default)]
pub struct SliceStats {
    /// The longest computing slice of one frame.
    pub max: Duration,
    /// Every slice of the current computation, in ms.
    pub slices: Vec<f32>,
    /// The longest depth-report assembly (`DepthJob::finish`, one unsliced call of the core).
    pub max_finish: Duration,
}

/// The page's computations: the constants table, the depth table of the chosen mode and of
/// the other mode (for the plot).
pub struct Jobs {
    constants: Slot<ConstantsRequest, ConstantsReport>,
    depth: Slot<DepthRequest, DepthReport>,
    other: Slot<DepthRequest, DepthReport>,
    chunk: u64,
    /// Slice timing.
    pub stats: SliceStats,
    /// The last finished constants walk: (K, rule length, time), to estimate the next.
    last_walk: Option<(usize, usize, Duration)>,
}

impl Default for Jobs {
    fn default() -> Self {
        Jobs {
            constants: Slot::new(),
            depth: Slot::new(),
            other: Slot::new(),
            chunk: 256,
            stats: SliceStats::default(),
            last_walk: None,
        }
    }
}

/// Advances one running state by about `budget`; true while running.
fn advance_constants(
    s: &mut Slot<ConstantsRequest, ConstantsReport>,
    budget: Duration,
    last: &mut Option<(usize, usize, Duration)>,
) -> bool {
    let State::Running {
        work: Work::Constants(c),
        started,
        fraction,
    } = &mut s.state
    else {
        return false;
    };
    let running = c.advance(budget);
    *fraction = c.fraction();
    if !running {
        let took = started.elapsed();
        let c = std::mem::replace(c.as_mut(), Computation::Failed(String::new()));
        s.state = match c {
            Computation::Done(r) => {
                let len = r.scheme.a0.len().max(r.scheme.a1.len());
                *last = Some((r.k0, len, took));
                State::Done(r, took)
            }
            Computation::Failed(e) => State::Failed(e),
            Computation::Running { .. } => State::Failed("the walk stopped early".into()),
        };
    }
    running
}

fn advance_depth(
    s: &mut Slot<DepthRequest, DepthReport>,
    budget: Duration,
    chunk: &mut u64,
    finish: &mut Duration,
) -> bool {
    let State::Running {
        work: Work::Depth(job),
        started,
        fraction,
    } = &mut s.state
    else {
        return false;
    };
    let t0 = Instant::now();
    loop {
        let t = Instant::now();
        match job.step(*chunk) {
            JobStatus::Running { fraction: f } => *fraction = f,
            JobStatus::Done => {
                let took = started.elapsed();
                let State::Running {
                    work: Work::Depth(job),
                    ..
                } = std::mem::replace(&mut s.state, State::Idle)
                else {
                    unreachable!("matched above")
                };
                let tf = Instant::now();
                s.state = match job.finish() {
                    Ok(r) => State::Done(Box::new(r), took),
                    Err(e) => State::Failed(e.to_string()),
                };
                *finish += tf.elapsed();
                return false;
            }
        }
        adapt_chunk(chunk, t.elapsed());
        if t0.elapsed() >= budget {
            return true;
        }
    }
}

impl Jobs {
    /// Asks for these requests: a changed request cancels its running job and starts anew
    /// (`None` for `other`: no second depth table). Returns true if anything restarted.
    pub fn submit(
        &mut self,
        constants: &ConstantsRequest,
        depth: &DepthRequest,
        other: Option<&DepthRequest>,
    ) -> bool {
        let mut changed = false;
        if self.constants.req.as_ref() != Some(constants) {
            self.constants.state = start_constants(constants);
            self.constants.req = Some(constants.clone());
            self.stats.slices.clear();
            changed = true;
        }
        if self.depth.req.as_ref() != Some(depth) {
            self.depth.state = start_depth(depth);
            self.depth.req = Some(depth.clone());
            changed = true;
        }
        if self.other.req.as_ref() != other {
            self.other.state = match other {
                Some(r) => start_depth(r),
                None => State::Idle,
            };
            self.other.req = other.cloned();
        }
        changed
    }

    /// Stops every running job; each says "Cancelled" until its request changes or
    /// [`Jobs::restart`] is called. Returns true if something was running.
    pub fn cancel(&mut self) -> bool {
        let a = self.constants.cancel();
        let b = self.depth.cancel();
        let c = self.other.cancel();
        a || b || c
    }

    /// Starts the cancelled jobs again with the same requests.
    pub fn restart(&mut self) {
        if let (State::Cancelled, Some(r)) = (&self.constants.state, &self.constants.req) {
            self.constants.state = start_constants(r);
        }
        for s in [&mut self.depth, &mut self.other] {
            if let (State::Cancelled, Some(r)) = (&s.state, &s.req) {
                s.state = start_depth(r);
            }
        }
    }

    /// Advances the running jobs by at most one frame's budget, constants first. Returns
    /// true while anything runs.
    pub fn poll(&mut self) -> bool {
        let was = self.shown_running();
        let t0 = Instant::now();
        let mut finish = Duration::ZERO;
        let mut running = advance_constants(&mut self.constants, FRAME_BUDGET, &mut self.last_walk);
        if !running {
            let left = FRAME_BUDGET.saturating_sub(t0.elapsed());
            running = advance_depth(&mut self.depth, left, &mut self.chunk, &mut finish);
        }
        if !running {
            let left = FRAME_BUDGET.saturating_sub(t0.elapsed());
            running = advance_depth(&mut self.other, left, &mut self.chunk, &mut finish);
        }
        let took = t0.elapsed().saturating_sub(finish);
        if was || running {
            self.stats.max = self.stats.max.max(took);
            self.stats.slices.push(took.as_secs_f32() * 1e3);
            self.stats.max_finish = self.stats.max_finish.max(finish);
        }
        running
    }

    /// Whether the constants or the chosen mode's depth table is computing.
    pub fn shown_running(&self) -> bool {
        self.constants().running() || self.depth().running()
    }

    /// The constants table.
    pub fn constants(&self) -> Phase<'_, ConstantsReport> {
        self.constants.phase()
    }

    /// The depth table of the chosen mode.
    pub fn depth(&self) -> Phase<'_, DepthReport> {
        self.depth.phase()
    }

    /// The depth table of the other mode (plot only).
    pub fn other(&self) -> Phase<'_, DepthReport> {
        self.other.phase()
    }

    /// The request of the depth table shown.
    pub fn depth_request(&self) -> Option<&DepthRequest> {
        self.depth.req.as_ref()
    }

    /// The request of the constants table shown.
    pub fn constants_request(&self) -> Option<&ConstantsRequest> {
        self.constants.req.as_ref()
    }

    /// Expected time of a constants walk to `k` for rules of length `len`: the last finished
    /// walk scaled by `2^(k − K)` (each step of K doubles the residue classes) and by the rule
    /// length; before any walk, a measured rate of this machine class (about 30 ms for
    /// weissman6 at K = 16 in wasm).
    pub fn expected(&self, k: usize, len: usize) -> Duration {
        let (k_last, len_last, t_last) = self
            .last_walk
            .filter(|(_, _, t)| *t > Duration::from_millis(5))
            .unwrap_or((16, 6, Duration::from_millis(30)));
        let scale =
            2f64.powi(k as i32 - k_last as i32) * (len.max(1) as f64 / len_last.max(1) as f64);
        t_last.mul_f64(scale.clamp(0.0, 1e9))
    }
}
