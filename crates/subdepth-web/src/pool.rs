//! The pool of Web Workers: a long walk is split into parts of the residue-class tree, one per
//! worker, and the parts' constants are merged on the page's main thread (a few comparisons per
//! level). The split and the merge are the core's (`ConstantsJob::part`, `Constants::merge`),
//! identical to one unsplit walk; this module holds the page's policy (when to split) and the
//! two calls.
//!
//! The depth table reuses a walk: a depth request whose walk is the constants table's (same
//! scheme, mode and `K`, a curve) waits for those constants and builds its table from them
//! ([`depth_from`], `DepthRequest::start_with`) instead of walking again.

use subdepth_core::Job;
use subdepth_core::constants::{Constants, ConstantsJob, Which};
use subdepth_core::depth_request::{DepthReport, DepthRequest};
use subdepth_core::request::{ConstantsReport, DEFAULT_K0};

use crate::requests::EngineRequest;

/// The smallest `K` whose walk is split over the pool: below it a walk takes a few
/// milliseconds and a split would cost more in messages than it saves.
pub const SPLIT_MIN_K: usize = 14;

/// The most workers the page starts.
pub const MAX_WORKERS: usize = 4;

/// Whether walks are split over the pool (false: each walk runs in one worker, as before the
/// core's `ConstantsJob::part`).
pub const SPLITS: bool = true;

/// Into how many parts to split `request`'s walk when `lanes` workers compute: all of them for
/// a constants or depth request of `K ≥` [`SPLIT_MIN_K`], else 1.
///
/// ```
/// use subdepth_web::pool::parts_for;
/// use subdepth_web::requests::EngineRequest;
/// let r = |k: usize| EngineRequest::Constants(
///     serde_json::from_str(&format!(r#"{{"scheme": "dlm3", "k0": {k}}}"#)).unwrap());
/// assert_eq!(parts_for(&r(8), 2), 1);
/// assert_eq!(parts_for(&r(20), 1), 1);
/// assert_eq!(parts_for(&r(20), 2), 2);
/// ```
pub fn parts_for(request: &EngineRequest, lanes: usize) -> usize {
    let k = match request {
        EngineRequest::Constants(r) => r.k0,
        EngineRequest::Depth(r) => r.k0,
        _ => return 1,
    }
    .unwrap_or(DEFAULT_K0);
    if SPLITS && lanes >= 2 && k >= SPLIT_MIN_K {
        lanes
    } else {
        1
    }
}

/// Part `index` of `of` of the walk `job` (`ConstantsJob::part`; the whole walk when `of` is 1).
pub fn part(job: ConstantsJob, index: usize, of: usize) -> Result<ConstantsJob, String> {
    job.part(index, of).map_err(|e| e.to_string())
}

/// The constants of the whole walk from those of its parts (`Constants::merge`: identical to
/// one unsplit walk).
pub fn merge(parts: Vec<Constants>) -> Result<Constants, String> {
    Constants::merge(parts).map_err(|e| e.to_string())
}

/// The depth table of `request` from its constants, walked elsewhere (Theorems 3 and 6; only
/// the table is built here).
pub fn depth_from(request: &DepthRequest, constants: Constants) -> Result<DepthReport, String> {
    request
        .start_with(constants)
        .map_err(|e| e.to_string())?
        .finish()
        .map_err(|e| e.to_string())
}

/// The constants of a constants report (the walk they came from, for [`depth_from`]).
pub fn constants_of(report: &ConstantsReport) -> Constants {
    Constants {
        mode: report.mode,
        arity: report.scheme.arity,
        curve: report.curve.clone(),
        surface: report.surface.clone(),
        part: None,
    }
}

/// Whether `depth` can take its constants from the constants request `constants`: the same
/// scheme, mode and `K`, and a walk of the depth's kind (a curve's `D_k0` from a walk of the
/// curves or of both; a surface's `F`, `G` from a walk of the surfaces or of both).
pub fn reuses(depth: &DepthRequest, constants: &EngineRequest) -> bool {
    let EngineRequest::Constants(c) = constants else {
        return false;
    };
    let walked = match c.which.unwrap_or(Which::Both) {
        Which::Both => true,
        Which::Curve => !depth.surface,
        Which::Surface => depth.surface,
    };
    walked
        && depth.scheme == c.scheme
        && depth.mode.unwrap_or_default() == c.mode.unwrap_or_default()
        && depth.k0.unwrap_or(DEFAULT_K0) == c.k0.unwrap_or(DEFAULT_K0)
}
