//! How the [`Engine`] takes the lanes' updates: reading each lane (a worker's messages within
//! the poll's budget) and applying each update to its job.

use web_time::{Duration, Instant};

use super::{Change, Engine};
use crate::requests::{JobKind, JobOutput, JobState};
use crate::worker::{Update, WireState};

impl Engine {
    /// Takes every lane's updates: a lane on this thread first computes for `local`; a
    /// worker's messages are read until `deadline` (the rest wait for the next poll). A lane
    /// that stopped fails its running jobs (the next request starts a new one).
    pub(super) fn read(&mut self, local: Duration, deadline: Instant) -> Change {
        let mut changed = Change::None;
        for i in 0..self.lanes.len() {
            let Some(lane) = self.lanes[i].as_mut() else {
                continue;
            };
            let budget = if lane.busy_here() {
                local
            } else {
                deadline.saturating_duration_since(Instant::now())
            };
            let (updates, dead) = lane.take(budget);
            for u in updates {
                changed = changed.max(self.apply(i, u));
            }
            if let Some(why) = dead {
                self.lanes[i] = None;
                for job in self.jobs.iter_mut() {
                    if job.lanes.contains(&i) && job.state.is_running() {
                        job.end(JobState::Failed(format!("the computation stopped: {why}")));
                        changed = Change::End;
                    }
                }
            }
        }
        changed
    }

    /// Applies an update from lane `lane` (ignored unless it belongs to the current job of its
    /// kind). Returns what changed: a new percentage, rows, or an end (see [`Change`]: the
    /// page does not draw a frame for each worker's progress message).
    pub(super) fn apply(&mut self, lane: usize, u: Update) -> Change {
        let kind = u.kind;
        let Some(job) = self.job_mut(kind) else {
            return Change::None;
        };
        if job.id != u.id || !job.state.is_running() {
            return Change::None;
        }
        let mut fed = None;
        let mut shown = Change::End;
        // A job's first rows are drawn at once (D_1..D_12 within tens of milliseconds); later
        // rows share frames.
        let rows = if matches!(&job.state, JobState::Running(p) if p.partial.is_none()) {
            Change::End
        } else {
            Change::Rows
        };
        match u.state {
            WireState::Running { fraction, partial } => {
                shown = if partial.is_some() {
                    rows
                } else {
                    Change::Progress
                };
                if let Some(pos) = job.lanes.iter().position(|&l| l == lane)
                    && pos < job.fractions.len()
                {
                    job.fractions[pos] = fraction;
                }
                fed = partial.as_ref().and_then(JobOutput::constants).cloned();
                let f = job.fraction();
                job.set_running(f, partial);
            }
            WireState::Done { output, .. } => match output {
                JobOutput::Part(c) => return self.part_done(kind, lane, *c),
                JobOutput::Depth(r) if r.rows.len() < job.k() => {
                    let f = job.fraction();
                    job.set_running(f, Some(JobOutput::Depth(r)));
                    shown = rows;
                }
                output => {
                    fed = output.constants().cloned();
                    job.end(JobState::Done(output));
                }
            },
            WireState::Failed { message } => job.end(JobState::Failed(message)),
            WireState::Cancelled => job.state = JobState::Cancelled(None),
        }
        if kind == JobKind::Constants {
            self.follow_constants(fed);
        }
        self.noticed(kind, shown)
    }
}
