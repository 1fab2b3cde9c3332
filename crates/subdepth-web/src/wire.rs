//! The messages between the [`crate::engine::Engine`] and a [`crate::worker::Scheduler`] (in a
//! Web Worker they are JSON text; natively they are passed as they are).

use serde::{Deserialize, Serialize};

use crate::requests::{EngineRequest, JobKind, JobOutput};

/// Where a job is, as the worker reports it (the engine turns it into a
/// [`crate::engine::JobState`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WireState {
    /// Still working.
    Running {
        /// Fraction of the job's work done (0..1), over all its stages.
        fraction: f64,
        /// New partial rows (a finished intermediate stage), `None` when unchanged since the last
        /// update.
        partial: Option<JobOutput>,
    },
    /// Finished.
    Done {
        /// The result.
        output: JobOutput,
        /// The result as the JSON text of the CLI's `--json` (the exact text
        /// `window.subdepth.constants`/`depth` give), when the request asked for it.
        text: Option<String>,
    },
    /// Refused or failed: the core's message.
    Failed {
        /// What and where.
        message: String,
    },
    /// Stopped by a cancel.
    Cancelled,
}

/// One message from the scheduler about one job.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Update {
    /// The job's kind.
    pub kind: JobKind,
    /// The id given at submission (the engine ignores updates of replaced jobs).
    pub id: u64,
    /// Its state.
    pub state: WireState,
}

/// A message to the scheduler (the worker's input, as JSON).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Command {
    /// Start `request` as job `id`, replacing (cancelling) the job of the same kind.
    Submit {
        /// The id updates will carry.
        id: u64,
        /// What to compute.
        request: Box<EngineRequest>,
        /// Also send the result as JSON text (for `window.subdepth.run`).
        #[serde(default)]
        text: bool,
    },
    /// Stop the job of `kind`, if any.
    Cancel {
        /// Which job.
        kind: JobKind,
    },
}

/// The answer to a command that does not parse: a `Failed` update for the submission's id
/// (a request with a bad field, e.g. `"mode": "loud"`), or nothing when no id can be read.
pub fn refuse_command(command: &str, error: &str) -> Vec<Update> {
    let v: serde_json::Value = serde_json::from_str(command).unwrap_or_default();
    let Some(id) = v["submit"]["id"].as_u64() else {
        return Vec::new();
    };
    let kind = match &v["submit"]["request"] {
        serde_json::Value::Object(m) if m.contains_key("depth") => {
            JobKind::Depth(Default::default())
        }
        serde_json::Value::Object(m) if m.contains_key("refine") => JobKind::Refine,
        serde_json::Value::Object(m) if m.contains_key("view") => JobKind::View,
        serde_json::Value::Object(m) if m.contains_key("verify") => JobKind::Verify,
        serde_json::Value::Object(m) if m.contains_key("sweep") => JobKind::Sweep,
        serde_json::Value::Object(m) if m.contains_key("rate") => JobKind::Rate,
        _ => JobKind::Constants,
    };
    vec![Update {
        kind,
        id,
        state: WireState::Failed {
            message: format!("bad request: {error}"),
        },
    }]
}
