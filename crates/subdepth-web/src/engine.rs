//! The page's computation engine: every computation the UI shows (the constants `D_k0`,
//! `F_k0`, `G_k0`, the depth tables, the refinement of a polygon, the verification) goes
//! through one [`Engine`]. The UI only draws and submits requests.
//!
//! - In the browser (wasm32) the jobs run in a **pool of dedicated Web Workers**
//!   (`lanes::WorkerLane`, `web/worker.js`), one per core
//!   (`navigator.hardwareConcurrency`, at most [`pool::MAX_WORKERS`]), each with the same wasm;
//!   the main thread never computes, so a frame is never delayed by a walk however large `K`
//!   is. A long walk is split into one part of the residue-class tree per worker
//!   ([`pool::parts_for`]); the parts' constants are merged here. A depth table of the constants
//!   table's walk is built from those constants ([`pool::reuses`]), not walked again. No
//!   `SharedArrayBuffer` is needed.
//! - Natively (kittest tests), and in a browser that cannot start a worker, the same
//!   [`crate::worker::Scheduler`] runs on the calling thread ([`LocalLane`]), [`FRAME_BUDGET`]
//!   per [`Engine::poll`], as the page did before the workers; [`Engine::local_pool`] runs
//!   several, to test the pool natively.
//!
//! Use it once per frame:
//!
//! ```
//! use subdepth_web::engine::{Engine, EngineRequest, JobKind, JobState};
//! let mut engine = Engine::new();
//! let req: subdepth_core::request::ConstantsRequest =
//!     serde_json::from_str(r#"{"scheme": "dlm3", "k0": 6, "mode": "paper"}"#).unwrap();
//! // Every frame: submit what the settings ask for (the same request again does nothing) …
//! engine.submit(EngineRequest::Constants(req.clone()));
//! assert!(engine.submit(EngineRequest::Constants(req.clone())) == false);
//! // … then poll, and repaint while it says so.
//! while engine.poll() {}
//! let JobState::Done(out) = engine.state(JobKind::Constants) else { panic!() };
//! assert_eq!(out.constants().unwrap().curve[3].d.to_string(), "1079/2048");
//! ```
//!
//! A new request of a kind cancels the running job of that kind (the worker drops it between
//! two slices of at most [`crate::worker::SLICE`]; updates of a replaced job are ignored by id),
//! so changing `w` while K = 20 walks never queues work. While a job runs, its state carries the
//! fraction done, an ETA, and the rows finished so far ([`Progress::partial`]: the walk to
//! `k0 = 12` comes first, so `D_1..D_12` show within milliseconds even at K = 22).

use subdepth_core::constants::Constants;
use subdepth_core::request::DEFAULT_K0;
use web_time::{Duration, Instant};

use crate::lanes::{Lane, LocalLane};
use crate::pool;
pub use crate::requests::{
    DepthFromRequest, EngineRequest, JobKind, JobOutput, JobState, PartRequest, Progress,
    RefineLevel, RefineOutput, RefineRequest,
};
use crate::worker::Command;

/// Time spent computing per frame when the engine computes on the calling thread (natively,
/// or without a worker); the rest of a 16 ms frame is for drawing.
pub const FRAME_BUDGET: Duration = Duration::from_millis(6);

mod later;
mod pooled;
mod repaint;
mod updates;

pub use later::{PUMP_BUDGET, READ_BUDGET};

/// "At once": the shortest delay of a repaint request. egui draws two frames for an immediate
/// request (`request_repaint`) and one for a delayed one, and the second would draw the same
/// tables again.
pub const NEXT_FRAME: Duration = Duration::from_millis(1);

/// What an update changed, by how soon the page should draw it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Change {
    /// Nothing (a stale or ignored update).
    None,
    /// A percentage: drawn within [`PROGRESS_REPAINT`].
    Progress,
    /// New rows of a running job: drawn within [`ROWS_REPAINT`].
    Rows,
    /// A job ended (or a merge finished it): drawn at once.
    End,
}

impl Change {
    /// How soon a frame should show it (an end: at once).
    fn repaint_after(self) -> Duration {
        match self {
            Change::End => NEXT_FRAME,
            Change::Rows => ROWS_REPAINT,
            Change::None | Change::Progress => PROGRESS_REPAINT,
        }
    }
}

use repaint::POLL_STATS;
#[cfg(target_arch = "wasm32")]
pub(crate) use repaint::arrived;
pub use repaint::{
    PROGRESS_REPAINT, PollStats, ROWS_REPAINT, poll_stats, reset_poll_stats, set_pump,
    set_repaint_context,
};

#[cfg(target_arch = "wasm32")]
thread_local! {
    /// Whether [`Engine::warm_up`] has run on this thread.
    static WARMED: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// A job of the engine (at most one per kind).
struct EngineJob {
    id: u64,
    kind: JobKind,
    request: EngineRequest,
    state: JobState,
    submitted: Instant,
    /// Wall time from submission to the end (done, failed), once ended.
    took: Option<Duration>,
    /// The lanes computing it (a split walk: one part each, in part order).
    lanes: Vec<usize>,
    /// The fraction done on each of `lanes`.
    fractions: Vec<f64>,
    /// A split walk's parts received so far.
    parts: Option<Vec<Option<Constants>>>,
    /// A depth job waiting for the constants job's walk ([`pool::reuses`]).
    attached: bool,
}

impl EngineJob {
    fn fraction(&self) -> f64 {
        if self.fractions.is_empty() {
            0.0
        } else {
            self.fractions.iter().sum::<f64>() / self.fractions.len() as f64
        }
    }

    /// `K` of a constants or depth request.
    fn k(&self) -> usize {
        match &self.request {
            EngineRequest::Constants(r) => r.k0,
            EngineRequest::Depth(r) => r.k0,
            _ => None,
        }
        .unwrap_or(DEFAULT_K0)
    }

    fn set_running(&mut self, fraction: f64, partial: Option<JobOutput>) {
        let elapsed = self.submitted.elapsed();
        let old = match &mut self.state {
            JobState::Running(p) => p.partial.take(),
            _ => None,
        };
        let eta = (fraction > 0.01 && elapsed > Duration::from_millis(30))
            .then(|| elapsed.mul_f64((1.0 - fraction) / fraction));
        self.state = JobState::Running(Progress {
            fraction,
            elapsed,
            eta,
            partial: partial.or(old),
        });
    }

    fn end(&mut self, state: JobState) {
        self.took = Some(self.submitted.elapsed());
        self.state = state;
    }
}

/// The computation engine; see the module docs.
pub struct Engine {
    jobs: Vec<EngineJob>,
    next_id: u64,
    /// Computing time per poll for the lanes on this thread.
    budget: Duration,
    lanes: Vec<Option<Box<dyn Lane>>>,
    /// Whether a missing lane is started as a Web Worker (else on this thread).
    workers: bool,
    /// Main-thread work queued for the next polls.
    later: later::Queue,
    /// Kinds whose rows and ends need no frame of their own ([`Engine::set_quiet`]).
    quiet: Vec<JobKind>,
}

impl Default for Engine {
    fn default() -> Self {
        Self::new()
    }
}

impl Engine {
    /// An engine with no jobs: in the browser it computes in a pool of Web Workers (started at
    /// the first request), natively on the calling thread.
    pub fn new() -> Self {
        #[cfg(target_arch = "wasm32")]
        let (lanes, workers) = (crate::lanes::worker_count(), true);
        #[cfg(not(target_arch = "wasm32"))]
        let (lanes, workers) = (1, false);
        #[cfg(target_arch = "wasm32")]
        if WARMED.with(|w| !w.replace(true)) {
            Engine::warm_up();
        }
        Engine {
            jobs: Vec::new(),
            next_id: 1,
            budget: FRAME_BUDGET,
            lanes: (0..lanes).map(|_| None).collect(),
            workers,
            later: Default::default(),
            quiet: Vec::new(),
        }
    }

    /// An engine with at most `n` workers in the browser (natively, as [`Engine::new`]): for a
    /// panel whose jobs are occasional, so that it does not start a whole pool.
    pub fn with_lanes(n: usize) -> Self {
        let mut e = Self::new();
        let n = n.clamp(1, e.lanes.len().max(1));
        e.lanes.truncate(n);
        e
    }

    /// An engine that computes on the calling thread only, `budget` per [`poll`](Self::poll).
    pub fn on_this_thread(budget: Duration) -> Self {
        Self::local_pool(1, budget)
    }

    /// An engine with a pool of `n` schedulers on the calling thread (the browser's pool of
    /// workers, run in turn): splits and merges walks exactly as the page does.
    pub fn local_pool(n: usize, budget: Duration) -> Self {
        Engine {
            jobs: Vec::new(),
            next_id: 1,
            budget,
            lanes: (0..n.max(1)).map(|_| None).collect(),
            workers: false,
            quiet: Vec::new(),
            later: Default::default(),
        }
    }

    /// How many lanes (workers in the browser) compute.
    pub fn lanes(&self) -> usize {
        self.lanes.len()
    }

    fn job(&self, kind: JobKind) -> Option<&EngineJob> {
        self.jobs.iter().find(|j| j.kind == kind)
    }

    fn job_mut(&mut self, kind: JobKind) -> Option<&mut EngineJob> {
        self.jobs.iter_mut().find(|j| j.kind == kind)
    }

    /// Lane `i`, started if needed (a worker that cannot start leaves the engine computing on
    /// this thread).
    fn lane(&mut self, i: usize) -> &mut Box<dyn Lane> {
        if self.lanes[i].is_none() {
            let lane: Box<dyn Lane> = self.spawn();
            self.lanes[i] = Some(lane);
        }
        self.lanes[i].as_mut().expect("started")
    }

    fn spawn(&mut self) -> Box<dyn Lane> {
        #[cfg(target_arch = "wasm32")]
        if self.workers {
            match crate::lanes::WorkerLane::spawn() {
                Ok(l) => return Box::new(l),
                Err(e) => {
                    log::warn!("cannot start a Web Worker ({e:?}); computing on the page");
                    self.workers = false;
                }
            }
        }
        let _ = self.workers;
        Box::new(LocalLane::default())
    }

    fn send(&mut self, lane: usize, c: Command) {
        self.lane(lane).send(c);
    }

    /// Starts `request`, cancelling the running job of its kind. Returns false (and does
    /// nothing) when `request` equals the current request of its kind, whatever its state, so
    /// calling this every frame with the settings' request is cheap, and a cancelled job stays
    /// cancelled until the request changes (or [`restart`](Self::restart)).
    pub fn submit(&mut self, request: EngineRequest) -> bool {
        if self
            .job(request.kind())
            .is_some_and(|j| j.request == request)
        {
            return false;
        }
        self.start(request);
        true
    }

    /// Marks the jobs of `kind` as not on screen (the page's other-mode depth table, which only
    /// the plot draws): their new rows wait for the percentage's repaint and their end for the
    /// rows' ([`PROGRESS_REPAINT`], [`ROWS_REPAINT`]), so they add no frames while the shown
    /// tables compute.
    pub fn set_quiet(&mut self, kind: JobKind, quiet: bool) {
        self.quiet.retain(|k| *k != kind);
        if quiet {
            self.quiet.push(kind);
        }
    }

    /// How soon `change` to a job of `kind` needs a frame (one step later for a quiet kind).
    fn noticed(&self, kind: JobKind, change: Change) -> Change {
        if !self.quiet.contains(&kind) {
            return change;
        }
        match change {
            Change::End => Change::Rows,
            Change::Rows => Change::Progress,
            c => c,
        }
    }

    /// Starts `request` even if it equals the current one (e.g. after a cancel).
    pub fn restart(&mut self, request: EngineRequest) {
        self.start(request);
    }

    fn start(&mut self, request: EngineRequest) {
        let kind = request.kind();
        let id = self.next_id;
        self.next_id += 1;
        let old_lanes = self.job(kind).map(|j| j.lanes.clone()).unwrap_or_default();
        self.jobs.retain(|j| j.kind != kind);
        let mut job = EngineJob {
            id,
            kind,
            request: request.clone(),
            state: JobState::Running(Progress {
                fraction: 0.0,
                elapsed: Duration::ZERO,
                eta: None,
                partial: None,
            }),
            submitted: Instant::now(),
            took: None,
            lanes: Vec::new(),
            fractions: Vec::new(),
            parts: None,
            attached: false,
        };
        let n = self.lanes.len();
        let reuse = match &request {
            EngineRequest::Depth(d) => self
                .job(JobKind::Constants)
                .filter(|c| {
                    pool::reuses(d, &c.request)
                        && matches!(c.state, JobState::Running(_) | JobState::Done(_))
                })
                .map(|c| c.state.shown().and_then(JobOutput::constants).cloned()),
            _ => None,
        };
        let parts = pool::parts_for(&request, n);
        if let Some(shown) = reuse {
            job.attached = true;
            self.jobs.push(job);
            if let Some(report) = shown {
                self.feed(kind, &report);
            }
        } else if parts > 1 {
            for i in 0..parts {
                let part = EngineRequest::Part(PartRequest {
                    walk: Box::new(request.clone()),
                    index: i,
                    of: parts,
                    ladder: i == 0,
                });
                self.send(i, submit(id, part));
            }
            job.lanes = (0..parts).collect();
            job.fractions = vec![0.0; parts];
            job.parts = Some(vec![None; parts]);
            self.jobs.push(job);
        } else {
            let lane = kind.lane(n);
            self.send(lane, submit(id, request));
            job.lanes = vec![lane];
            job.fractions = vec![0.0];
            self.jobs.push(job);
        }
        // Lanes of the replaced job that the new one does not use drop it.
        let new_lanes = self.job(kind).map(|j| j.lanes.clone()).unwrap_or_default();
        for l in old_lanes {
            if !new_lanes.contains(&l) {
                self.send(l, Command::Cancel { kind });
            }
        }
        if kind == JobKind::Constants {
            self.reattach();
        }
        // Refusals come back at once from a lane on this thread.
        self.read(Duration::ZERO, Instant::now());
    }

    /// Stops the job of `kind` (its state becomes `Cancelled`, keeping the rows finished so far).
    /// Nothing happens if it is not running.
    pub fn cancel(&mut self, kind: JobKind) {
        let Some(job) = self.job_mut(kind) else {
            return;
        };
        let JobState::Running(p) = &mut job.state else {
            return;
        };
        let partial = p.partial.take();
        job.state = JobState::Cancelled(partial);
        let lanes = job.lanes.clone();
        for l in lanes {
            self.send(l, Command::Cancel { kind });
        }
        // A depth job waiting for this walk stops with it (keeping its rows).
        if kind == JobKind::Constants {
            let waiting: Vec<JobKind> = self
                .jobs
                .iter()
                .filter(|j| j.attached && j.state.is_running())
                .map(|j| j.kind)
                .collect();
            for k in waiting {
                self.cancel(k);
            }
        }
    }

    /// Brings the states up to date: computes one frame's budget when computing on this thread,
    /// reads the workers' messages otherwise. Call it once per frame; returns true when the UI
    /// should repaint (something changed, or a job is still running).
    pub fn poll(&mut self) -> bool {
        let (change, left) = self.advance(None, READ_BUDGET);
        if self.lanes.iter().flatten().any(|l| l.busy_here()) || (left && !repaint::pump_soon()) {
            return true;
        }
        if change == Change::None && !self.busy() {
            return false;
        }
        // Jobs in workers: with a repaint context, an end is drawn in the next frame, new rows
        // within ROWS_REPAINT and the percentage every PROGRESS_REPAINT, so the page does not
        // draw continuously while a walk runs; without one, repaint every frame.
        !repaint::ask_frame(change.repaint_after())
    }

    /// Between frames, when a worker's message arrived: the work of a [`poll`](Self::poll)
    /// (reading the messages, merging the parts of a split walk, posting the constants to the
    /// worker that builds a depth table from them), within [`PUMP_BUDGET`], without computing
    /// on this thread. So a chain of steps does not wait one frame per step: with
    /// software rendering a frame can take 50-150 ms. Asks for a repaint as
    /// [`poll`](Self::poll) does; returns whether work is left (to pump again in a later task).
    pub fn pump(&mut self) -> bool {
        let (change, left) = self.advance(Some(Duration::ZERO), PUMP_BUDGET);
        if change != Change::None {
            repaint::ask_frame(change.repaint_after());
        }
        left
    }

    /// One budget of main-thread work: queued steps, the lanes' messages, more queued steps.
    /// A lane on this thread computes for `local` (its share of the frame budget when `None`),
    /// the rest stops after `budget`. Returns what changed and whether work is left.
    fn advance(&mut self, local: Option<Duration>, budget: Duration) -> (Change, bool) {
        let t0 = Instant::now();
        let deadline = t0 + budget;
        let here = self
            .lanes
            .iter()
            .flatten()
            .filter(|l| l.busy_here())
            .count();
        let local = local.unwrap_or(self.budget / here.max(1) as u32);
        // Queued work first (one step at least, so it cannot starve), then the lanes'
        // messages, then more queued work while the budget lasts.
        let mut change = self.run_later(deadline, true);
        change = change.max(self.read(local, deadline));
        change = change.max(self.run_later(deadline, false));
        POLL_STATS.with(|s| s.borrow_mut().record(t0.elapsed(), self.busy()));
        let left = !self.later.is_empty() || self.lanes.iter().flatten().any(|l| l.pending());
        (change, left)
    }

    /// Whether any job is running.
    pub fn busy(&self) -> bool {
        self.jobs.iter().any(|j| j.state.is_running())
    }

    /// The state of the job of `kind`.
    pub fn state(&self, kind: JobKind) -> &JobState {
        static IDLE: JobState = JobState::Idle;
        self.job(kind).map_or(&IDLE, |j| &j.state)
    }

    /// The request behind [`state`](Self::state), if one was submitted.
    pub fn request(&self, kind: JobKind) -> Option<&EngineRequest> {
        self.job(kind).map(|j| &j.request)
    }

    /// The wall time the job of `kind` took from submission to its result (done or failed).
    pub fn took(&self, kind: JobKind) -> Option<Duration> {
        self.job(kind).and_then(|j| j.took)
    }

    /// Forgets the job of `kind` (cancelling it): its state becomes `Idle`.
    pub fn clear(&mut self, kind: JobKind) {
        self.cancel(kind);
        self.jobs.retain(|j| j.kind != kind);
    }

    /// Runs until no job is running (natively; on the web this would block the page, so there it
    /// only computes the jobs on this thread).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn run_until_idle(&mut self) {
        while self.busy() {
            self.poll();
        }
    }
}

fn submit(id: u64, request: EngineRequest) -> Command {
    Command::Submit {
        id,
        request: Box::new(request),
        text: false,
    }
}

#[cfg(test)]
mod tests;
