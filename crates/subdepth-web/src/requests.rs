//! What the [`crate::engine::Engine`] computes and what it gives back: the kinds of job, the
//! requests (the core's own request types, plus the subdivision view's refinement), the
//! results, and where a job is. These are the JSON shapes the workers read and post.

use serde::{Deserialize, Serialize};
use subdepth_core::Mode;
use subdepth_core::constants::Constants;
use subdepth_core::depth_request::{DepthReport, DepthRequest};
use subdepth_core::request::{ConstantsReport, ConstantsRequest, SchemeSpec};
use subdepth_core::verify::VerifyRequest;
use web_time::Duration;

/// Which job: the engine holds at most one of each, and a new request of a kind replaces it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JobKind {
    /// The refinement of a polygon ([`EngineRequest::Refine`]).
    Refine,
    /// The verification of the constants ([`EngineRequest::Verify`]).
    Verify,
    /// The constants table (`D_k0`, `F_k0`, `G_k0`; Lemmas 1-2, eqs. 15, 21-22).
    Constants,
    /// A depth table (Theorems 3/6) in the given mode: the page shows one mode and plots both,
    /// so the two modes are separate jobs.
    Depth(Mode),
    /// A parameter sweep ([`EngineRequest::Sweep`], the Sweep tab).
    Sweep,
    /// The rate bracket of a constants table ([`EngineRequest::Rate`]).
    Rate,
    /// The subdivision view's refinement of a large polygon ([`EngineRequest::View`]).
    View,
}

impl JobKind {
    /// The worker that runs this kind (when its walk is not split over the pool) when there
    /// are `lanes` workers: with three, constants, sound depth and paper depth have one each
    /// (refinement and verification share the constants' worker); with fewer, the kinds past
    /// the last worker share it, so with two the constants walk has a worker of its own. Jobs
    /// sharing a worker run one after another, quick ones first, the rest in submission order.
    ///
    /// ```
    /// use subdepth_web::engine::JobKind;
    /// use subdepth_core::Mode;
    /// assert_eq!(JobKind::Depth(Mode::Paper).lane(3), 2);
    /// assert_eq!(JobKind::Depth(Mode::Paper).lane(2), 1);
    /// assert_eq!(JobKind::Constants.lane(1), 0);
    /// ```
    pub fn lane(self, lanes: usize) -> usize {
        let i = match self {
            JobKind::Constants
            | JobKind::Refine
            | JobKind::Verify
            | JobKind::Sweep
            | JobKind::Rate
            | JobKind::View => 0,
            JobKind::Depth(Mode::Sound) => 1,
            JobKind::Depth(Mode::Paper) => 2,
        };
        i.min(lanes.max(1) - 1)
    }

    /// Whether this kind is interactive and short (refinement, verification): it runs before
    /// the walks that share its thread.
    pub fn is_quick(self) -> bool {
        matches!(self, JobKind::Refine | JobKind::Verify | JobKind::View)
    }
}

/// Refine a curve for drawing: levels `0..=levels` in `f64` with the core's measurements
/// (eq. 1; Theorem 1's bound beside the measured `‖F^{k+1} − F^k‖∞`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RefineRequest {
    /// The scheme.
    #[serde(flatten)]
    pub scheme: SchemeSpec,
    /// The control points.
    pub points: Vec<Vec<f64>>,
    /// A closed polygon.
    pub closed: bool,
    /// The deepest level wanted (an open polygon that runs out of points stops earlier).
    pub levels: usize,
}

/// One level of a refinement, measured by the core (`subdepth_core::measure`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RefineLevel {
    /// The level `k`.
    pub level: usize,
    /// Number of points.
    pub points: usize,
    /// `‖Δf^k‖∞`.
    pub diff_norm: f64,
    /// The measured `‖F^{k+1} − F^k‖∞` (none at the deepest level).
    pub step_norm: Option<f64>,
    /// Theorem 1's bound `γ ‖Δf^k‖∞`.
    pub step_bound: f64,
}

/// The result of a [`RefineRequest`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RefineOutput {
    /// The points of levels `0..=L`.
    pub levels: Vec<Vec<Vec<f64>>>,
    /// Their measurements.
    pub rows: Vec<RefineLevel>,
}

/// What to compute: the core's own request types (the JSON inputs of the CLI's `--json`).
///
/// As JSON (the worker's input, and `window.subdepth.run`): `{"constants": {…}}`,
/// `{"depth": {…}}`, `{"refine": {…}}`, `{"verify": {…}}`, `{"sweep": {…}}` or `{"rate": {…}}`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EngineRequest {
    /// The constants table: [`ConstantsReport`].
    Constants(ConstantsRequest),
    /// A depth table: [`DepthReport`]; its kind is `Depth(mode)` of the request's mode.
    Depth(DepthRequest),
    /// A refinement: [`RefineOutput`].
    Refine(RefineRequest),
    /// The subdivision view's refinement, as it draws it (points and the core's measurements
    /// of every level): [`JobOutput::View`]. The view computes small ones itself and sends
    /// those too large for one frame here.
    View(RefineRequest),
    /// A verification: the JSON of `subdepth_core::verify::VerifyOutput`.
    Verify(VerifyRequest),
    /// A parameter sweep: [`crate::sweep_job::SweepOutput`], streamed sample by sample.
    Sweep(crate::sweep_job::SweepRequest),
    /// The rate bracket of a finished constants table (`ConstantsReport::with_rate`, as the
    /// CLI's `constants` prints it; the walk is not repeated): [`JobOutput::Constants`] with
    /// `rate` filled.
    Rate(Box<ConstantsReport>),
    /// Part of a walk of the pool ([`crate::pool`]): one worker's share of the residue-class
    /// tree of a constants or depth request; gives [`JobOutput::Part`].
    Part(PartRequest),
    /// A depth table from constants already walked (the pool's merged parts, or the constants
    /// table of the same walk): gives [`JobOutput::Depth`].
    DepthFrom(DepthFromRequest),
}

/// One part of a walk split over the pool's workers ([`EngineRequest::Part`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PartRequest {
    /// The whole request (a constants or a depth request) whose walk is split.
    pub walk: Box<EngineRequest>,
    /// Which part, `0..of`.
    pub index: usize,
    /// Into how many parts the class tree is split.
    pub of: usize,
    /// Run the request's cheap intermediate walks first (to `k0 = 12`, 16; [`crate::worker::ladder`])
    /// and post their rows: the first part does, so rows stream as without the pool.
    pub ladder: bool,
}

/// A depth table from given constants ([`EngineRequest::DepthFrom`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DepthFromRequest {
    /// The depth request (its `k0` is the number of constants used).
    pub request: DepthRequest,
    /// `D_1..D_{k0}` (or the surface constants) of the request's walk.
    pub constants: Constants,
    /// Whether this is the request's final table (else rows for a smaller `k0`, shown while the
    /// rest is computed).
    pub last: bool,
}

impl EngineRequest {
    /// The kind of job this request is (a depth request's mode decides which depth job).
    pub fn kind(&self) -> JobKind {
        match self {
            EngineRequest::Constants(_) => JobKind::Constants,
            EngineRequest::Depth(r) => JobKind::Depth(r.mode.unwrap_or_default()),
            EngineRequest::Refine(_) => JobKind::Refine,
            EngineRequest::Verify(_) => JobKind::Verify,
            EngineRequest::Sweep(_) => JobKind::Sweep,
            EngineRequest::Rate(_) => JobKind::Rate,
            EngineRequest::View(_) => JobKind::View,
            EngineRequest::Part(p) => p.walk.kind(),
            EngineRequest::DepthFrom(d) => JobKind::Depth(d.request.mode.unwrap_or_default()),
        }
    }

    /// Whether this request is short and runs before the walks sharing its worker: refinement,
    /// verification, and a depth table from constants already walked.
    pub fn is_quick(&self) -> bool {
        self.kind().is_quick() || matches!(self, EngineRequest::DepthFrom(_))
    }
}

/// A result (or the partial result of a running job): the core's typed reports.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JobOutput {
    /// The constants table (the CLI's `constants --json`).
    Constants(Box<ConstantsReport>),
    /// A depth table (the CLI's `depth --json`).
    Depth(Box<DepthReport>),
    /// A refinement.
    Refine(Box<RefineOutput>),
    /// The subdivision view's refinement.
    View(Box<crate::adapter::RefineView>),
    /// A verification, as its JSON text (`VerifyOutput` has no `Deserialize`).
    Verify(String),
    /// The constants of one part of a split walk ([`EngineRequest::Part`]), to be merged.
    Part(Box<Constants>),
    /// A sweep (the samples so far while it runs).
    Sweep(Box<crate::sweep_job::SweepOutput>),
}

impl JobOutput {
    /// The constants report, if this is one.
    pub fn constants(&self) -> Option<&ConstantsReport> {
        match self {
            JobOutput::Constants(r) => Some(r),
            _ => None,
        }
    }

    /// The depth report, if this is one.
    pub fn depth(&self) -> Option<&DepthReport> {
        match self {
            JobOutput::Depth(r) => Some(r),
            _ => None,
        }
    }

    /// The subdivision view's refinement, if this is one.
    pub fn view(&self) -> Option<&crate::adapter::RefineView> {
        match self {
            JobOutput::View(r) => Some(r),
            _ => None,
        }
    }

    /// The refinement, if this is one.
    pub fn refine(&self) -> Option<&RefineOutput> {
        match self {
            JobOutput::Refine(r) => Some(r),
            _ => None,
        }
    }

    /// The result as JSON text: for constants and depth exactly what `window.subdepth.constants`
    /// and `depth` (and the CLI's `--json`) give.
    pub fn json_text(&self) -> String {
        let r = match self {
            JobOutput::Constants(r) => serde_json::to_string(r),
            JobOutput::Depth(r) => serde_json::to_string(r),
            JobOutput::Refine(r) => serde_json::to_string(r),
            JobOutput::View(r) => serde_json::to_string(r),
            JobOutput::Verify(text) => return text.clone(),
            JobOutput::Part(c) => serde_json::to_string(c),
            JobOutput::Sweep(r) => serde_json::to_string(r),
        };
        r.unwrap_or_else(|e| {
            serde_json::json!({ "error": format!("cannot serialise: {e}") }).to_string()
        })
    }
}

/// How far a running job is.
#[derive(Clone, Debug, PartialEq)]
pub struct Progress {
    /// Fraction of the work done (0..1), from the walk's own node counter.
    pub fraction: f64,
    /// Wall time since the request was submitted, at the last update.
    pub elapsed: Duration,
    /// Expected time left, once enough is done to tell (`elapsed · (1 − f) / f`).
    pub eta: Option<Duration>,
    /// The rows finished so far: a report for a smaller `k0` whose rows are exactly the first
    /// rows of the final one (`None` until the first stage ends).
    pub partial: Option<JobOutput>,
}

/// Where a job of one kind is.
#[derive(Clone, Debug, PartialEq, Default)]
pub enum JobState {
    /// Nothing was submitted.
    #[default]
    Idle,
    /// Computing.
    Running(Progress),
    /// Finished.
    Done(JobOutput),
    /// Refused (bad input: the core's message, naming what and where) or failed.
    Failed(String),
    /// Stopped by [`crate::engine::Engine::cancel`], with the rows finished before.
    Cancelled(Option<JobOutput>),
}

impl JobState {
    /// Whether the job is computing.
    pub fn is_running(&self) -> bool {
        matches!(self, JobState::Running(_))
    }

    /// The progress, while running.
    pub fn progress(&self) -> Option<&Progress> {
        match self {
            JobState::Running(p) => Some(p),
            _ => None,
        }
    }

    /// The final result, once done.
    pub fn done(&self) -> Option<&JobOutput> {
        match self {
            JobState::Done(o) => Some(o),
            _ => None,
        }
    }

    /// What to show: the final result, or the rows finished so far (running or cancelled).
    pub fn shown(&self) -> Option<&JobOutput> {
        match self {
            JobState::Done(o) => Some(o),
            JobState::Running(p) => p.partial.as_ref(),
            JobState::Cancelled(p) => p.as_ref(),
            _ => None,
        }
    }

    /// The error message, if refused or failed.
    pub fn error(&self) -> Option<&str> {
        match self {
            JobState::Failed(m) => Some(m),
            _ => None,
        }
    }
}
