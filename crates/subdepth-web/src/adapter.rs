//! The seam where the depth table (issue 3) and the refinement view (issue 4) plug in.
//!
//! The UI asks this module only; when `subdepth_core::depth` and `subdepth_core::refine` land,
//! only this file changes. Until then each function says plainly that the feature is missing.

/// One row of a depth table: `k0`, its constant, and per ε the depth.
#[derive(Clone, Debug, PartialEq)]
pub struct DepthRow {
    /// Number of convolutions.
    pub k0: usize,
    /// The constant of that row, exact text.
    pub constant: String,
    /// Per ε: (ε text, depth k in refinement steps, as text).
    pub depths: Vec<(String, String)>,
}

/// A depth table as the UI shows it, with the JSON the core produced.
#[derive(Clone, Debug, PartialEq)]
pub struct DepthView {
    /// The mode of every number.
    pub mode: String,
    /// Rows, `k0 = 1..=K`.
    pub rows: Vec<DepthRow>,
    /// The core's report, as `window.subdepth.depth` returns it.
    pub json: serde_json::Value,
}

/// Whether this build has the depth computation.
pub const HAS_DEPTH: bool = false;

/// The depth table for a request in the JSON shape of issue 3's `DepthRequest`.
pub fn depth(_request: &serde_json::Value) -> Result<DepthView, String> {
    Err("the depth table is not in this build yet (subdepth-core has no depth module)".into())
}

/// `window.subdepth.depth(requestJson)`.
pub fn depth_json(request: &str) -> String {
    let req: serde_json::Value = match serde_json::from_str(request) {
        Ok(v) => v,
        Err(e) => return crate::api::error_json(&format!("bad request: {e}")),
    };
    match depth(&req) {
        Ok(v) => v.json.to_string(),
        Err(e) => crate::api::error_json(&e),
    }
}
