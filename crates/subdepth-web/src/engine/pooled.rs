//! The pool's side of the [`Engine`]: depth jobs that wait for the constants table's walk
//! ([`pool::reuses`]) and the parts of a split walk ([`pool::parts_for`]), merged here.

use subdepth_core::constants::Constants;
use subdepth_core::depth_request::DepthRequest;
use subdepth_core::request::ConstantsReport;

use super::later::Later;
use super::{Change, Engine, submit};
use crate::pool;
use crate::requests::{DepthFromRequest, EngineRequest, JobKind, JobState};

impl Engine {
    /// Depth jobs waiting for a constants walk that was replaced or stopped start again (on
    /// the new walk, or on their own).
    pub(super) fn reattach(&mut self) {
        let waiting: Vec<EngineRequest> = self
            .jobs
            .iter()
            .filter(|j| j.attached && j.state.is_running())
            .map(|j| j.request.clone())
            .collect();
        for r in waiting {
            self.start(r);
        }
    }

    /// Gives the depth jobs waiting for the constants walk its rows so far (`report`): each
    /// builds its table from them in a worker (rows for a smaller `k0` are shown while the
    /// walk goes on). The posts are queued ([`Later::Send`]), one per poll budget.
    pub(super) fn feed(&mut self, only: JobKind, report: &ConstantsReport) {
        let n = self.lanes.len();
        let mut sends = Vec::new();
        for j in self.jobs.iter_mut() {
            if !(j.attached
                && j.state.is_running()
                && (only == JobKind::Constants || only == j.kind))
            {
                continue;
            }
            let EngineRequest::Depth(d) = &j.request else {
                continue;
            };
            let k = j.k();
            let request = DepthRequest {
                k0: Some(report.k0.min(k)),
                ..d.clone()
            };
            let from = EngineRequest::DepthFrom(DepthFromRequest {
                request,
                constants: pool::constants_of(report),
                last: report.k0 >= k,
            });
            let lane = j.kind.lane(n);
            if !j.lanes.contains(&lane) {
                j.lanes.push(lane);
            }
            sends.push(Later::Send {
                kind: j.kind,
                id: j.id,
                lane,
                command: submit(j.id, from),
            });
        }
        for s in sends {
            self.later.push(s);
        }
    }

    /// After an update of the constants job: the depth jobs waiting for its walk follow its
    /// progress, get its rows, or start on their own if it failed.
    pub(super) fn follow_constants(&mut self, rows: Option<ConstantsReport>) {
        let (fraction, failed) = match self.job(JobKind::Constants) {
            Some(c) => (
                c.state.progress().map_or(1.0, |p| p.fraction),
                matches!(c.state, JobState::Failed(_)),
            ),
            None => return,
        };
        if failed {
            self.reattach();
            return;
        }
        for j in self.jobs.iter_mut() {
            if j.attached && j.state.is_running() {
                j.set_running(fraction, None);
            }
        }
        if let Some(r) = rows {
            self.feed(JobKind::Constants, &r);
        }
    }

    /// A part of a split walk arrived; once all have, their merge is queued
    /// ([`Later::Merge`]: it ends a constants job, or its constants go to a worker to build a
    /// depth job's table). Only the percentage changes here.
    pub(super) fn part_done(&mut self, kind: JobKind, lane: usize, c: Constants) -> Change {
        let Some(job) = self.job_mut(kind) else {
            return Change::None;
        };
        let Some(pos) = job.lanes.iter().position(|&l| l == lane) else {
            return Change::None;
        };
        let Some(parts) = job.parts.as_mut() else {
            return Change::None;
        };
        parts[pos] = Some(c);
        job.fractions[pos] = 1.0;
        if parts.iter().any(Option::is_none) {
            let f = job.fraction();
            job.set_running(f, None);
            return Change::Progress;
        }
        let id = job.id;
        self.later.push(Later::Merge { kind, id });
        Change::Progress
    }
}
