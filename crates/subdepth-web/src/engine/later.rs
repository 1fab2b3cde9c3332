//! The main thread's share of the pool's work, spread over frames: merging a split walk's
//! parts, building its report, and posting the constants to the workers that build depth
//! tables from them. Each is queued as a [`Later`] and [`Engine::poll`] runs them in order
//! until its [`READ_BUDGET`] is spent (at least one per poll), so the frame in which the last
//! part arrives is not the frame that does all of it.

use std::collections::VecDeque;

use subdepth_core::request::{ConstantsReport, DEFAULT_K0};
use web_time::{Duration, Instant};

use super::{Change, Engine};
use crate::lanes::TextLane;
use crate::pool;
use crate::requests::{DepthFromRequest, EngineRequest, JobKind, JobOutput, JobState};
use crate::worker::Command;

/// What one [`Engine::poll`] may spend on the main thread reading the workers' messages and
/// running queued work; whatever is left waits for the next frame. One message or one queued
/// step that starts before the budget is spent runs to its end, so a poll takes at most this
/// plus one such step (a few milliseconds each). Short, because the page's main thread shares
/// the cores with the workers and the browser's rasteriser: a 5 ms budget still let one poll in
/// a CI run read 16.3 ms of wall time.
pub const READ_BUDGET: Duration = Duration::from_millis(2);

/// What one [`Engine::pump`] may spend (the same work between frames, in a task of its own):
/// longer than [`READ_BUDGET`], because no frame waits for it, and each step it leaves waits
/// for the next task, which with software rendering can come after a whole frame of 50-150 ms
/// (the last part of a split walk arrives, is merged and its constants posted to the depth
/// worker in one pump). Still far below a frame.
pub const PUMP_BUDGET: Duration = Duration::from_millis(8);

/// One step of main-thread work, for the job `kind` with id `id` (dropped if that job was
/// replaced or stopped in the meantime).
pub(super) enum Later {
    /// Every part of a split walk has arrived: merge them.
    Merge { kind: JobKind, id: u64 },
    /// Post a command to a lane (the serialisation of a depth table's constants is the cost).
    Send {
        kind: JobKind,
        id: u64,
        lane: usize,
        command: Command,
    },
    /// The constants job `id` ended with `report`: the depth jobs waiting for its walk get it.
    Follow {
        id: u64,
        report: Box<ConstantsReport>,
    },
}

/// The queue of [`Later`] steps, first in first out.
#[derive(Default)]
pub(super) struct Queue(VecDeque<Later>);

impl Queue {
    pub(super) fn push(&mut self, l: Later) {
        self.0.push_back(l);
    }

    pub(super) fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl Engine {
    /// Whether the job `kind` is still the one with `id`, and running.
    fn current(&self, kind: JobKind, id: u64) -> bool {
        self.job(kind)
            .is_some_and(|j| j.id == id && j.state.is_running())
    }

    /// Runs queued steps until `deadline` (at least one when `first`). Returns what changed.
    pub(super) fn run_later(&mut self, deadline: Instant, mut first: bool) -> Change {
        let mut changed = Change::None;
        while first || Instant::now() < deadline {
            first = false;
            let Some(step) = self.later.0.pop_front() else {
                break;
            };
            changed = changed.max(self.run_step(step));
        }
        changed
    }

    fn run_step(&mut self, step: Later) -> Change {
        match step {
            Later::Send {
                kind,
                id,
                lane,
                command,
            } => {
                if self.current(kind, id) {
                    self.send(lane, command);
                }
                Change::None
            }
            Later::Follow { id, report } => {
                if self.job(JobKind::Constants).is_none_or(|j| j.id != id) {
                    return Change::None;
                }
                self.follow_constants(Some(*report));
                Change::Rows
            }
            Later::Merge { kind, id } => {
                if !self.current(kind, id) {
                    return Change::None;
                }
                self.merge_parts(kind);
                self.noticed(kind, Change::End)
            }
        }
    }

    /// Merges the parts of the split walk of `kind` (all arrived): a constants job ends with
    /// the merged report, a depth job's constants go to a worker to build its table.
    fn merge_parts(&mut self, kind: JobKind) {
        let Some(job) = self.job_mut(kind) else {
            return;
        };
        let parts = job.parts.take().into_iter().flatten().flatten().collect();
        let merged = match pool::merge(parts) {
            Ok(m) => m,
            Err(e) => {
                job.end(JobState::Failed(e));
                return;
            }
        };
        match job.request.clone() {
            EngineRequest::Constants(r) => {
                let report = r.scheme.resolve().map(|(_, info)| {
                    ConstantsReport::new(info, r.k0.unwrap_or(DEFAULT_K0), merged)
                });
                match report {
                    Ok(report) => {
                        let id = job.id;
                        job.end(JobState::Done(JobOutput::Constants(Box::new(
                            report.clone(),
                        ))));
                        self.later.push(Later::Follow {
                            id,
                            report: Box::new(report),
                        });
                    }
                    Err(e) => job.end(JobState::Failed(e.to_string())),
                }
            }
            EngineRequest::Depth(d) => {
                let id = job.id;
                job.set_running(1.0, None);
                let lane = job.lanes.first().copied().unwrap_or(0);
                let from = EngineRequest::DepthFrom(DepthFromRequest {
                    request: d,
                    constants: merged,
                    last: true,
                });
                self.later.push(Later::Send {
                    kind,
                    id,
                    lane,
                    command: super::submit(id, from),
                });
            }
            _ => job.end(JobState::Failed("not a split walk".into())),
        }
    }
}

impl Engine {
    /// Runs once, on the calling thread, every path the page's main thread takes for a pooled
    /// walk (the JSON of commands and updates both ways, the parts' merge, the report, the
    /// depth tables fed from the walk), on a small walk (Chaikin, `K` = [`pool::SPLIT_MIN_K`], a few milliseconds).
    ///
    /// The browser compiles a wasm function when it is first called; without this, that cost
    /// (tens of milliseconds for the decoders of the rows and parts) lands in the polls of the
    /// user's first long computation and stalls its frames. [`Engine::new`] calls it in the
    /// browser, while the page loads. Returns whether the small walk's constants and sound
    /// depth table came out and read back from their JSON unchanged.
    ///
    /// ```
    /// assert!(subdepth_web::engine::Engine::warm_up());
    /// ```
    pub fn warm_up() -> bool {
        let mut e = Engine::local_pool(2, Duration::from_secs(5));
        for lane in e.lanes.iter_mut() {
            *lane = Some(Box::new(TextLane::default()));
        }
        // The smallest walk the pool splits, of a short mask.
        let k = pool::SPLIT_MIN_K;
        let Ok(c) = serde_json::from_str::<subdepth_core::request::ConstantsRequest>(&format!(
            r#"{{"scheme": "chaikin", "k0": {k}}}"#
        )) else {
            return false;
        };
        let depth = |mode: &str| {
            serde_json::from_str::<subdepth_core::depth_request::DepthRequest>(&format!(
                r#"{{"scheme": "chaikin", "k0": {k}, "mode": "{mode}", "beta": "1/10", "eps": ["1e-3", "1e-6"]}}"#
            ))
        };
        e.submit(EngineRequest::Constants(c));
        for mode in ["sound", "paper"] {
            if let Ok(d) = depth(mode) {
                e.submit(EngineRequest::Depth(d));
            }
        }
        for _ in 0..10_000 {
            if !e.busy() {
                break;
            }
            e.poll();
        }
        // The walk above ends in merged parts, so the page has not yet read a constants report
        // or a depth table streamed as partial rows (a long walk's first rows): read both
        // through the same JSON once.
        let outputs: Vec<JobOutput> = [
            JobKind::Constants,
            JobKind::Depth(subdepth_core::Mode::Sound),
        ]
        .iter()
        .filter_map(|&k| match e.state(k) {
            JobState::Done(o) => Some(o.clone()),
            _ => None,
        })
        .collect();
        let updates: Vec<crate::worker::Update> = outputs
            .iter()
            .cloned()
            .map(|o| crate::worker::Update {
                kind: JobKind::Constants,
                id: 0,
                state: crate::worker::WireState::Running {
                    fraction: 0.5,
                    partial: Some(o),
                },
            })
            .collect();
        let read = serde_json::to_string(&updates)
            .ok()
            .and_then(|t| serde_json::from_str::<Vec<crate::worker::Update>>(&t).ok());
        super::reset_poll_stats();
        outputs.len() == 2 && read.is_some_and(|r| r == updates)
    }
}
