//! The computing side of the [`crate::engine`]: a [`Scheduler`] that holds at most one job of
//! each [`JobKind`] and advances them in slices of wall time ([`crate::slicing`]).
//!
//! The same scheduler runs in two places:
//!
//! - in each dedicated **Web Worker** of the pool (`web/worker.js` loads this very wasm and
//!   calls the `worker_*` functions below): the page's main thread only draws, and a slice of
//!   computation never delays a frame;
//! - natively (kittest tests, and as the page's fallback when no worker can be started), on the
//!   calling thread, one frame's budget per [`crate::engine::Engine::poll`].
//!
//! A job is a ladder of *stages*: a walk to `K ≥ 16` first runs the cheap walks to `k0 = 12` (and
//! to 16 when `K ≥ 20`), whose rows are posted at once as partial results, then the full walk.
//! Rows `1..=12` of a K = 22 walk therefore appear within milliseconds; the extra work is at
//! most `2^{-4} + 2^{-8}` of the full walk. Rows `k0 ≤ l` do not depend on `K` (each level of the
//! walk is its own maximum, eq. 15, and row `k0` of a depth table uses `D_1..D_{k0}` only), so a
//! partial table is exactly a prefix of the final one (tested below).
//!
//! Cancellation: a new request of a kind replaces the job of that kind; the old one is dropped
//! between two slices (a slice is at most [`SLICE`] of wall time in the worker), so changing `w`
//! while K = 20 walks never queues work.

use subdepth_core::constants::{Constants, ConstantsJob, Which};
use subdepth_core::depth_request::{DepthJob, DepthRequest};
use subdepth_core::request::{ConstantsReport, ConstantsRequest, DEFAULT_K0};
use web_time::{Duration, Instant};

use crate::requests::{
    DepthFromRequest, EngineRequest, JobKind, JobOutput, PartRequest, RefineLevel, RefineOutput,
    RefineRequest,
};
use crate::slicing::{JobTask, Ladder, OneShot, Step, Task};
pub use crate::wire::{Command, Update, WireState, refuse_command};

/// The wall time of one slice in the worker before it looks at its messages again (a new
/// request or a cancel waits at most this long).
pub const SLICE: Duration = Duration::from_millis(20);

/// The intermediate walks of a job to `K`: each `l` with `l + 4 ≤ K`, from `{12, 16}` (so the
/// extra work is at most 1/16 + 1/256 of the full walk).
///
/// ```
/// use subdepth_web::worker::ladder;
/// assert_eq!(ladder(10), Vec::<usize>::new());
/// assert_eq!(ladder(16), [12]);
/// assert_eq!(ladder(22), [12, 16]);
/// ```
pub fn ladder(k: usize) -> Vec<usize> {
    [12, 16].into_iter().filter(|l| l + 4 <= k).collect()
}

/// The share of a walk to `k0` in a ladder: proportional to the `2^{k0+1}` nodes walked.
fn stage_weight(k0: usize) -> f64 {
    2f64.powi(k0 as i32 + 1)
}

fn err(e: impl ToString) -> String {
    e.to_string()
}

/// The task of a request: the scheduler's one dispatch. A new kind of request is one arm here
/// (a core [`subdepth_core::Job`] wrapped by [`JobTask::boxed`], or a [`OneShot`]).
pub fn task(request: &EngineRequest) -> Result<Box<dyn Task>, String> {
    match request {
        EngineRequest::Constants(r) => constants_task(r, true),
        EngineRequest::Depth(r) => depth_task(r, true),
        EngineRequest::Refine(r) => {
            let r = r.clone();
            Ok(OneShot::boxed(move || {
                refine(&r).map(|o| JobOutput::Refine(Box::new(o)))
            }))
        }
        EngineRequest::View(r) => {
            let r = r.clone();
            Ok(OneShot::boxed(move || {
                crate::adapter::refine_curve(&r.scheme, &r.points, r.closed, r.levels)
                    .map(|v| JobOutput::View(Box::new(v)))
            }))
        }
        EngineRequest::Verify(r) => {
            let r = r.clone();
            Ok(OneShot::boxed(move || {
                let out = r.run().map_err(err)?;
                Ok(JobOutput::Verify(serde_json::to_string(&out).map_err(err)?))
            }))
        }
        EngineRequest::Sweep(r) => {
            crate::sweep_job::SweepJob::new(r).map(crate::sweep_job::SweepJob::task)
        }
        EngineRequest::Rate(r) => {
            let r = (**r).clone();
            Ok(OneShot::boxed(move || {
                Ok(JobOutput::Constants(Box::new(r.with_rate())))
            }))
        }
        EngineRequest::Part(p) => part_task(p),
        EngineRequest::DepthFrom(d) => {
            let d = d.clone();
            Ok(OneShot::boxed(move || depth_from(&d)))
        }
    }
}

/// A constants walk to K: the ladder's stages (when `with_ladder`), then the full walk.
fn constants_task(req: &ConstantsRequest, with_ladder: bool) -> Result<Box<dyn Task>, String> {
    let k = req.k0.unwrap_or(DEFAULT_K0);
    let mut ks = if with_ladder { ladder(k) } else { Vec::new() };
    ks.push(k);
    let stages = ks
        .into_iter()
        .map(|k0| {
            let r = ConstantsRequest {
                k0: Some(k0),
                ..req.clone()
            };
            let (job, info, _, k0) = r.start().map_err(err)?;
            let t = JobTask::boxed(job, move |c| {
                Ok(JobOutput::Constants(Box::new(ConstantsReport::new(
                    info, k0, c,
                ))))
            });
            Ok((t, stage_weight(k0)))
        })
        .collect::<Result<Vec<_>, String>>()?;
    Ok(Ladder::boxed(stages))
}

fn depth_job_task(job: DepthJob) -> Box<dyn Task> {
    JobTask::boxed(job, |r| {
        r.map(|r| JobOutput::Depth(Box::new(r))).map_err(err)
    })
}

/// A depth job to K: the ladder's stages (when `with_ladder`), then the full request.
fn depth_task(req: &DepthRequest, with_ladder: bool) -> Result<Box<dyn Task>, String> {
    let k = req.k0.unwrap_or(DEFAULT_K0);
    // The full request first: its refusal (a bad ε, β or K) is the job's, even when a smaller
    // stage would have run.
    let full = req.start().map_err(err)?;
    let mut stages = Vec::new();
    for k0 in if with_ladder { ladder(k) } else { Vec::new() } {
        let r = DepthRequest {
            k0: Some(k0),
            ..req.clone()
        };
        stages.push((depth_job_task(r.start().map_err(err)?), stage_weight(k0)));
    }
    stages.push((depth_job_task(full), stage_weight(k)));
    Ok(Ladder::boxed(stages))
}

/// The constants walk behind a constants or depth request (for a depth request: the curve or
/// the surface masks of its mode, as [`DepthRequest::start`] walks them).
pub fn walk_of(request: &EngineRequest) -> Result<ConstantsJob, String> {
    match request {
        EngineRequest::Constants(r) => r.start().map(|(job, ..)| job).map_err(err),
        EngineRequest::Depth(r) => {
            r.start().map_err(err)?; // the request's own refusal first
            let (scheme, _) = r.scheme.resolve().map_err(err)?;
            let which = if r.surface {
                Which::Surface
            } else {
                Which::Curve
            };
            let k0 = r.k0.unwrap_or(DEFAULT_K0);
            ConstantsJob::new(&scheme, r.mode.unwrap_or_default(), k0, which).map_err(err)
        }
        _ => Err("only a constants or a depth request has a walk to split".into()),
    }
}

/// Part `index` of `of` of a walk; the first part may run the ladder's cheap walks first.
fn part_task(p: &PartRequest) -> Result<Box<dyn Task>, String> {
    let job = crate::pool::part(walk_of(&p.walk)?, p.index, p.of)?;
    let part = JobTask::boxed(job, |c: Constants| Ok(JobOutput::Part(Box::new(c))));
    if !p.ladder {
        return Ok(part);
    }
    let k = match p.walk.as_ref() {
        EngineRequest::Constants(r) => r.k0,
        EngineRequest::Depth(r) => r.k0,
        _ => None,
    }
    .unwrap_or(DEFAULT_K0);
    let mut stages = Vec::new();
    for k0 in ladder(k) {
        let rung = match p.walk.as_ref() {
            EngineRequest::Constants(r) => constants_task(
                &ConstantsRequest {
                    k0: Some(k0),
                    ..r.clone()
                },
                false,
            )?,
            EngineRequest::Depth(r) => depth_task(
                &DepthRequest {
                    k0: Some(k0),
                    ..r.clone()
                },
                false,
            )?,
            _ => unreachable!("walk_of accepted it"),
        };
        stages.push((rung, stage_weight(k0)));
    }
    stages.push((part, stage_weight(k) / p.of.max(1) as f64));
    Ok(Ladder::boxed(stages))
}

/// A depth table from constants already walked.
fn depth_from(d: &DepthFromRequest) -> Result<JobOutput, String> {
    crate::pool::depth_from(&d.request, d.constants.clone()).map(|r| JobOutput::Depth(Box::new(r)))
}

/// The levels `0..=levels` of a curve (`f64`, for drawing) with the core's measurements; an
/// open polygon that runs out of points stops at the deepest level that exists.
pub fn refine(r: &RefineRequest) -> Result<RefineOutput, String> {
    use subdepth_core::refine::{Polygon, refine};
    let (scheme, _) = r.scheme.resolve().map_err(err)?;
    let p = Polygon::new(r.points.clone(), r.closed).map_err(err)?;
    let mut l = r.levels;
    let polys = loop {
        match refine(&scheme, &p, l) {
            Ok(v) => break v,
            Err(_) if l > 0 => l -= 1,
            Err(e) => return Err(e.to_string()),
        }
    };
    let m = subdepth_core::measure::measure_curve(&scheme, &polys);
    Ok(RefineOutput {
        levels: polys.into_iter().map(|q| q.points).collect(),
        rows: m
            .levels
            .iter()
            .map(|row| RefineLevel {
                level: row.level,
                points: row.points,
                diff_norm: row.diff_norm,
                step_norm: row.step_norm,
                step_bound: row.step_bound,
            })
            .collect(),
    })
}

struct Slot {
    kind: JobKind,
    id: u64,
    text: bool,
    quick: bool,
    task: Box<dyn Task>,
}

/// Holds at most one job per [`JobKind`] and advances them; see the module docs.
pub struct Scheduler {
    slots: Vec<Slot>,
    /// Work units per core `step` call, adapted to keep one call near half a millisecond.
    chunk: u64,
}

impl Default for Scheduler {
    fn default() -> Self {
        Scheduler {
            slots: Vec::new(),
            chunk: 256,
        }
    }
}

impl Scheduler {
    /// An empty scheduler.
    pub fn new() -> Self {
        Self::default()
    }

    /// Handles one command; returns the updates it causes at once (a refusal, a cancel).
    pub fn command(&mut self, c: Command) -> Vec<Update> {
        match c {
            Command::Submit { id, request, text } => self.submit(id, *request, text),
            Command::Cancel { kind } => self.cancel(kind),
        }
    }

    /// Starts `request` as job `id`, dropping the job of the same kind. A request the core
    /// refuses gives its `Failed` update at once.
    pub fn submit(&mut self, id: u64, request: EngineRequest, text: bool) -> Vec<Update> {
        let kind = request.kind();
        self.slots.retain(|s| s.kind != kind);
        match task(&request) {
            Ok(task) => {
                self.slots.push(Slot {
                    kind,
                    id,
                    text,
                    quick: request.is_quick(),
                    task,
                });
                // Quick jobs first, then submission order (ids grow).
                self.slots.sort_by_key(|s| (!s.quick, s.id));
                Vec::new()
            }
            Err(message) => vec![Update {
                kind,
                id,
                state: WireState::Failed { message },
            }],
        }
    }

    /// Drops the job of `kind`; a `Cancelled` update if there was one.
    pub fn cancel(&mut self, kind: JobKind) -> Vec<Update> {
        let mut out = Vec::new();
        self.slots.retain(|s| {
            if s.kind == kind {
                out.push(Update {
                    kind,
                    id: s.id,
                    state: WireState::Cancelled,
                });
            }
            s.kind != kind
        });
        out
    }

    /// Whether any job is unfinished.
    pub fn busy(&self) -> bool {
        !self.slots.is_empty()
    }

    /// Advances the jobs (quick ones first, then in submission order) for about `budget` of
    /// wall time (at least one core step). Returns one update per job advanced: its progress,
    /// new partial rows, or its end.
    pub fn run(&mut self, budget: Duration) -> Vec<Update> {
        let deadline = Instant::now() + budget;
        let mut out = Vec::new();
        let mut i = 0;
        while i < self.slots.len() {
            let slot = &mut self.slots[i];
            let (state, finished) = match slot.task.advance(&mut self.chunk, deadline) {
                Step::Running { fraction, partial } => {
                    (WireState::Running { fraction, partial }, false)
                }
                Step::Done(Ok(output)) => (done_state(output, slot.text), true),
                Step::Done(Err(message)) => (WireState::Failed { message }, true),
            };
            out.push(Update {
                kind: slot.kind,
                id: slot.id,
                state,
            });
            if finished {
                self.slots.remove(i);
            } else {
                i += 1;
            }
            if Instant::now() >= deadline {
                break;
            }
        }
        out
    }
}

fn done_state(output: JobOutput, text: bool) -> WireState {
    let text = text.then(|| output.json_text());
    WireState::Done { output, text }
}

/// The functions `web/worker.js` calls: the scheduler of this worker, driven by JSON messages.
#[cfg(target_arch = "wasm32")]
pub mod exports {
    use std::cell::RefCell;

    use wasm_bindgen::prelude::*;

    use super::{Command, SLICE, Scheduler, Update};

    thread_local! {
        static SCHEDULER: RefCell<Scheduler> = RefCell::new(Scheduler::new());
    }

    fn to_text(updates: &[Update]) -> String {
        serde_json::to_string(updates).unwrap_or_else(|_| "[]".to_string())
    }

    /// Handles one command (JSON of [`Command`]); returns the updates it causes (JSON array).
    #[wasm_bindgen]
    pub fn worker_command(command: &str) -> String {
        match serde_json::from_str::<Command>(command) {
            Ok(c) => SCHEDULER.with(|s| to_text(&s.borrow_mut().command(c))),
            Err(e) => to_text(&super::refuse_command(command, &e.to_string())),
        }
    }

    /// Runs one slice (at most [`SLICE`], or `budget_ms` if smaller) and returns its updates
    /// (JSON array).
    #[wasm_bindgen]
    pub fn worker_run(budget_ms: f64) -> String {
        let budget = web_time::Duration::from_secs_f64((budget_ms / 1e3).max(0.0)).min(SLICE);
        SCHEDULER.with(|s| to_text(&s.borrow_mut().run(budget)))
    }

    /// Whether the worker has unfinished jobs.
    #[wasm_bindgen]
    pub fn worker_busy() -> bool {
        SCHEDULER.with(|s| s.borrow().busy())
    }

    /// The wasm module of this instance, for starting workers that share its compiled code.
    #[wasm_bindgen]
    pub fn wasm_module() -> JsValue {
        wasm_bindgen::module()
    }
}

#[cfg(test)]
mod tests;
