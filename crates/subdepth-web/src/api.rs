//! The JSON interface behind `window.subdepth`: the same request and report shapes as the
//! CLI's `--json` (they are `subdepth_core::request`'s types), and the tables the UI shows.
//!
//! Nothing here panics or throws: a bad request gives `{"error": "…"}`.

use std::cell::RefCell;
use std::collections::BTreeMap;

use subdepth_core::request::{ConstantsReport, ConstantsRequest};

/// `{"error": message}` as JSON text.
pub fn error_json(message: &str) -> String {
    serde_json::json!({ "error": message }).to_string()
}

/// Runs a constants request given as JSON and returns the report as JSON (the shape of
/// `subdepth constants --json`), or `{"error": …}`.
///
/// ```
/// let out = subdepth_web::api::constants_json(r#"{"scheme": "chaikin", "k0": 2}"#);
/// assert!(out.contains(r#""exact":"1/4""#), "{out}");
/// let bad = subdepth_web::api::constants_json(r#"{"scheme": "nope"}"#);
/// assert!(bad.starts_with(r#"{"error":"#), "{bad}");
/// ```
pub fn constants_json(request: &str) -> String {
    let req: ConstantsRequest = match serde_json::from_str(request) {
        Ok(r) => r,
        Err(e) => return error_json(&format!("bad request: {e}")),
    };
    match req.run() {
        Ok(report) => to_json(&report),
        Err(e) => error_json(&e.to_string()),
    }
}

/// Runs a depth request (the core's `DepthRequest`) given as JSON (the shape of
/// `subdepth depth --json`), or `{"error": …}`.
pub fn depth_json(request: &str) -> String {
    crate::adapter::depth_json(request)
}

fn to_json<T: serde::Serialize>(v: &T) -> String {
    serde_json::to_string(v).unwrap_or_else(|e| error_json(&format!("cannot serialise: {e}")))
}

/// What the UI currently shows, as `window.subdepth.state()` returns it.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct ShownState {
    /// The permalink fragment of the settings the tables belong to.
    pub permalink: String,
    /// `"idle"`, `"running"`, `"done"`, `"error"` or `"cancelled"`.
    pub status: &'static str,
    /// The constants job: `"idle"`, `"running"`, `"done"`, `"error"` or `"cancelled"`.
    pub constants_status: &'static str,
    /// The depth job, the same words.
    pub depth_status: &'static str,
    /// Fraction done of the job shown in the progress bar (0..1), while running.
    pub fraction: Option<f64>,
    /// Its expected remaining time in milliseconds, once known.
    pub eta_ms: Option<f64>,
    /// The wall time of the constants job from its submission to its result (the engine's,
    /// without the frame that shows it), in milliseconds, once done.
    pub constants_took_ms: Option<f64>,
    /// The same for the depth job.
    pub depth_took_ms: Option<f64>,
    /// The result tab shown.
    pub tab: String,
    /// The last notice (toast) shown, e.g. "Copied the CSV table to the clipboard.".
    pub notice: Option<String>,
    /// The last text the page copied to the clipboard (CSV, LaTeX, JSON, permalink).
    pub copied: Option<String>,
    /// The errors shown at input fields, by field (`a1[1]`, `w`, `beta`, `eps`, `K`, `rules`).
    pub field_errors: BTreeMap<String, String>,
    /// Where widgets are on the screen, by stable name: `[x, y, width, height]` in CSS
    /// pixels (filled when `state()` is read).
    pub widgets: BTreeMap<String, [f32; 4]>,
    /// The request behind the constants table.
    pub request: Option<ConstantsRequest>,
    /// The constants table, exactly as [`constants_json`] would return it.
    pub constants: Option<ConstantsReport>,
    /// The request behind the depth table (the input of `subdepth depth --json`).
    pub depth_request: Option<serde_json::Value>,
    /// The depth table, in the shape of `subdepth depth --json`, once computed.
    pub depth: Option<serde_json::Value>,
    /// The error shown instead of the depth table, if any.
    pub depth_error: Option<String>,
    /// The error shown instead of the constants table, if any.
    pub error: Option<String>,
    /// The longest time one frame spent computing so far, in milliseconds (the page keeps it
    /// under ~16 ms by computing in slices).
    pub slice_ms_max: f64,
    /// The 90th percentile of those times, in milliseconds.
    pub slice_ms_p90: f64,
    /// How many frames computed.
    pub slices: usize,
    /// The longest depth-report assembly in milliseconds: `DepthJob::finish`, one call of the
    /// core that the page cannot slice (not counted in the slices above).
    pub depth_finish_ms_max: f64,
    /// The Explain panel of the selected row of the constants table (issue 14), if one is
    /// selected.
    pub explain: Option<crate::explain_panel::ExplainShown>,
    /// The Sweep tab's sweep (issue 14).
    pub sweep: Option<crate::sweep_panel::SweepShown>,
    /// The rate bracket shown with the constants table (the CLI's `constants` `rate` field).
    pub rate: Option<subdepth_core::rate::RateBracket>,
    /// The subdivision view's last refinement (filled when `state()` is read), once the tab
    /// was shown.
    pub subdivision: Option<SubdivisionShown>,
}

/// What the subdivision view refined: the number of points of each level `0..=levels`
/// (closed: `m^k n` for arity `m`), or why it could not.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct SubdivisionShown {
    /// Points per level, level 0 first.
    pub points: Vec<usize>,
    /// The refinement's error, if it failed.
    pub error: Option<String>,
}

thread_local! {
    static SHOWN: RefCell<ShownState> = RefCell::new(ShownState { status: "idle", ..Default::default() });
    static PLACES: RefCell<BTreeMap<String, [f32; 4]>> = const { RefCell::new(BTreeMap::new()) };
    static SUBDIVISION: RefCell<Option<SubdivisionShown>> = const { RefCell::new(None) };
}

/// Records what the subdivision view refined (see [`ShownState::subdivision`]).
pub fn publish_subdivision(shown: SubdivisionShown) {
    SUBDIVISION.with(|s| *s.borrow_mut() = Some(shown));
}

/// Records what the UI shows (called by the app whenever its tables change).
pub fn publish(state: &ShownState) {
    SHOWN.with(|s| *s.borrow_mut() = state.clone());
}

/// Updates the permalink of the published state (every frame: it is never stale).
pub fn publish_permalink(permalink: &str) {
    SHOWN.with(|s| {
        let mut s = s.borrow_mut();
        if s.permalink != permalink {
            s.permalink = permalink.to_string();
        }
    });
}

/// Forgets the recorded widget places (at the start of a frame: only what is drawn is listed).
pub fn clear_places() {
    PLACES.with(|p| p.borrow_mut().clear());
}

/// Records a widget's screen rectangle under a stable name (see [`ShownState::widgets`]).
pub fn place(name: &str, rect: [f32; 4]) {
    PLACES.with(|p| {
        p.borrow_mut().insert(name.to_string(), rect);
    });
}

/// The last published [`ShownState`] as JSON, with the widgets' current places.
pub fn state_json() -> String {
    let mut s = SHOWN.with(|s| s.borrow().clone());
    s.widgets = PLACES.with(|p| p.borrow().clone());
    s.subdivision = SUBDIVISION.with(|p| p.borrow().clone());
    to_json(&s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_shape_as_the_report() {
        let req = r#"{"scheme": "dlm3", "k0": 5, "mode": "paper"}"#;
        let out: serde_json::Value = serde_json::from_str(&constants_json(req)).unwrap();
        assert_eq!(out["mode"], "paper");
        assert_eq!(out["curve"][3]["D"]["exact"], "1079/2048");
        let direct = serde_json::from_str::<ConstantsRequest>(req)
            .unwrap()
            .run()
            .unwrap();
        assert_eq!(out, serde_json::to_value(direct).unwrap());
    }

    #[test]
    fn errors_are_json() {
        for bad in [
            "not json",
            r#"{"scheme": "chaikin", "k0": 0}"#,
            r#"{"a0": ["3/4", "v"], "a1": ["1/4", "3/4"]}"#,
            r#"{"scheme": "chaikin", "mode": "loud"}"#,
            "[]",
        ] {
            let v: serde_json::Value = serde_json::from_str(&constants_json(bad)).unwrap();
            assert!(v["error"].is_string(), "{bad}: {v}");
        }
        let v: serde_json::Value = serde_json::from_str(&constants_json(
            r#"{"a0": ["3/4", "v"], "a1": ["1/4", "3/4"]}"#,
        ))
        .unwrap();
        assert_eq!(v["error"], "a0[1]: unknown name 'v' at column 1");
    }
}
