//! The seam where the depth table and the refinement view plug in.
//!
//! The UI asks this module only, and reads the depth report through its JSON (the shape of
//! `subdepth depth --json`), so it never depends on the core's report types: the depth table
//! comes from the core's `depth_request` module, the subdivision view from `refine` and
//! `measure`.

use serde_json::Value;

/// One cell of a depth table.
#[derive(Clone, Debug, PartialEq)]
pub struct DepthCell {
    /// ε as given.
    pub eps: String,
    /// The theorem's `k` (paper: blocks of k0 steps; sound: steps), `None` where no depth exists.
    pub k: Option<u64>,
    /// Refinement steps, `None` where no depth exists.
    pub steps: Option<u64>,
}

/// One row `k0` of a depth table.
#[derive(Clone, Debug, PartialEq)]
pub struct DepthRow {
    /// Number of convolutions.
    pub k0: usize,
    /// The row's constant, exact.
    pub constant: String,
    /// The row's constant, decimal view.
    pub constant_value: f64,
    /// One cell per ε.
    pub depths: Vec<DepthCell>,
}

/// A depth table as the UI shows it, with the JSON the core produced.
#[derive(Clone, Debug, PartialEq)]
pub struct DepthView {
    /// The mode of every number (`"sound"` or `"paper"`).
    pub mode: String,
    /// What `k` counts, as the core says it.
    pub k_counts: String,
    /// γ, exact.
    pub gamma: String,
    /// β, exact.
    pub beta: String,
    /// Rows, `k0 = 1..=K`.
    pub rows: Vec<DepthRow>,
    /// The core's report as a JSON value (for `state()`).
    pub json: Value,
    /// The core's report serialised in its own field order, as `window.subdepth.depth`
    /// returns it.
    pub text: String,
}

/// One level of a refinement, measured by the core.
#[derive(Clone, Debug, PartialEq)]
pub struct LevelRow {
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

/// A refinement as the subdivision view draws it.
#[derive(Clone, Debug, PartialEq)]
pub struct RefineView {
    /// The points of levels `0..=L`.
    pub levels: Vec<Vec<Vec<f64>>>,
    /// Their measurements.
    pub rows: Vec<LevelRow>,
}

fn exact_of(v: &Value) -> String {
    v.get("exact")
        .and_then(Value::as_str)
        .map(str::to_string)
        .or_else(|| v.as_str().map(str::to_string))
        .unwrap_or_default()
}

impl DepthView {
    /// Reads a depth report in the JSON shape of `subdepth depth --json`:
    /// `{"mode", "gamma", "beta", "rows": [{"k0", "constant", "depths": [{"eps", "k", "steps"}]}]}`.
    pub fn from_json(json: Value, text: String) -> Result<Self, String> {
        let rows = json
            .get("rows")
            .and_then(Value::as_array)
            .ok_or("depth report without rows")?
            .iter()
            .map(|r| {
                let depths = r
                    .get("depths")
                    .and_then(Value::as_array)
                    .map(|cells| {
                        cells
                            .iter()
                            .map(|c| DepthCell {
                                eps: c.get("eps").and_then(Value::as_str).unwrap_or("").into(),
                                k: c.get("k").and_then(Value::as_u64),
                                steps: c.get("steps").and_then(Value::as_u64),
                            })
                            .collect()
                    })
                    .unwrap_or_default();
                let constant = r.get("constant").cloned().unwrap_or(Value::Null);
                DepthRow {
                    k0: r.get("k0").and_then(Value::as_u64).unwrap_or(0) as usize,
                    constant: exact_of(&constant),
                    constant_value: constant
                        .get("value")
                        .and_then(Value::as_f64)
                        .unwrap_or(f64::NAN),
                    depths,
                }
            })
            .collect();
        Ok(DepthView {
            mode: json
                .get("mode")
                .and_then(Value::as_str)
                .unwrap_or("?")
                .into(),
            k_counts: json
                .get("k_counts")
                .and_then(Value::as_str)
                .unwrap_or("")
                .into(),
            gamma: exact_of(json.get("gamma").unwrap_or(&Value::Null)),
            beta: exact_of(json.get("beta").unwrap_or(&Value::Null)),
            rows,
            json,
            text,
        })
    }
}

/// Whether this build has the depth computation.
pub const HAS_DEPTH: bool = true;

/// Whether this build has the refinement view.
pub const HAS_REFINE: bool = true;

/// A depth computation in progress (sliced like the constants walk): the core's `DepthJob`.
pub struct DepthTask {
    job: Option<subdepth_core::depth_request::DepthJob>,
    fraction: f64,
}

impl DepthTask {
    /// Validates a request in the JSON shape of `subdepth depth --json`'s input and prepares
    /// the computation.
    pub fn start(request: &Value) -> Result<Self, String> {
        let req: subdepth_core::depth_request::DepthRequest =
            serde_json::from_value(request.clone()).map_err(|e| format!("bad request: {e}"))?;
        let job = req.start().map_err(|e| e.to_string())?;
        Ok(DepthTask {
            job: Some(job),
            fraction: 0.0,
        })
    }

    /// Advances by at most `budget` class nodes; `Some` when finished.
    pub fn step(&mut self, budget: u64) -> Option<Result<DepthView, String>> {
        use subdepth_core::convolution::JobStatus;
        let job = self.job.as_mut()?;
        match job.step(budget) {
            JobStatus::Running { fraction } => {
                self.fraction = fraction;
                None
            }
            JobStatus::Done => {
                let job = self.job.take()?;
                Some(job.finish().map_err(|e| e.to_string()).and_then(|report| {
                    let text = serde_json::to_string(&report).map_err(|e| e.to_string())?;
                    let json = serde_json::to_value(&report).map_err(|e| e.to_string())?;
                    DepthView::from_json(json, text)
                }))
            }
        }
    }

    /// Fraction done (0..1).
    pub fn fraction(&self) -> f64 {
        self.fraction
    }
}

/// `window.subdepth.depth(requestJson)`.
pub fn depth_json(request: &str) -> String {
    let req: Value = match serde_json::from_str(request) {
        Ok(v) => v,
        Err(e) => return crate::api::error_json(&format!("bad request: {e}")),
    };
    let mut task = match DepthTask::start(&req) {
        Ok(t) => t,
        Err(e) => return crate::api::error_json(&e),
    };
    loop {
        if let Some(done) = task.step(1 << 16) {
            return match done {
                Ok(v) => v.text,
                Err(e) => crate::api::error_json(&e),
            };
        }
    }
}

/// The refinement levels `0..=levels` of a polygon (`f64`) with their measurements, or why not.
pub fn refine(
    spec: &subdepth_core::request::SchemeSpec,
    points: &[Vec<f64>],
    closed: bool,
    levels: usize,
) -> Result<RefineView, String> {
    use subdepth_core::refine::{Polygon, refine};
    let (scheme, _) = spec.resolve().map_err(|e| e.to_string())?;
    let p = Polygon::new(points.to_vec(), closed).map_err(|e| e.to_string())?;
    // The deepest level that fits (an open polygon runs out of points).
    let mut l = levels;
    let polys = loop {
        match refine(&scheme, &p, l) {
            Ok(v) => break v,
            Err(_) if l > 0 => l -= 1,
            Err(e) => return Err(e.to_string()),
        }
    };
    let m = subdepth_core::measure::measure_curve(&scheme, &polys);
    Ok(RefineView {
        levels: polys.into_iter().map(|q| q.points).collect(),
        rows: m
            .levels
            .iter()
            .map(|r| LevelRow {
                level: r.level,
                points: r.points,
                diff_norm: r.diff_norm,
                step_norm: r.step_norm,
                step_bound: r.step_bound,
            })
            .collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_documented_shape() {
        let json: Value = serde_json::from_str(
            r#"{"mode": "paper", "k_counts": "blocks of k0 steps",
                "gamma": {"exact": "1/4", "value": 0.25}, "beta": {"exact": "97/1000", "value": 0.097},
                "rows": [{"k0": 1, "constant": {"exact": "1/2", "value": 0.5},
                          "depths": [{"eps": "0.0008", "k": 6, "steps": 6}, {"eps": "1e-30", "k": null, "steps": null}]}]}"#,
        )
        .unwrap();
        let v = DepthView::from_json(json, String::new()).unwrap();
        assert_eq!(v.mode, "paper");
        assert_eq!(v.gamma, "1/4");
        assert_eq!(v.rows[0].constant, "1/2");
        assert_eq!(v.rows[0].depths[0].steps, Some(6));
        assert_eq!(v.rows[0].depths[1].k, None);
        assert!(DepthView::from_json(serde_json::json!({}), String::new()).is_err());
    }

    #[test]
    fn depth_is_the_cli_json() {
        let req = r#"{"scheme": "chaikin", "beta": "0.097", "eps": ["0.0008"], "k0": 2, "mode": "paper"}"#;
        let out = depth_json(req);
        let direct = serde_json::from_str::<subdepth_core::depth_request::DepthRequest>(req)
            .unwrap()
            .run()
            .unwrap();
        assert_eq!(out, serde_json::to_string(&direct).unwrap());
        let v: Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["rows"][0]["depths"][0]["k"], 6);
    }

    #[test]
    fn surface_depth_from_the_pages_request() {
        let s = crate::model::Settings {
            kind: crate::model::Kind::Surface,
            ..Default::default()
        };
        for mode in [subdepth_core::Mode::Sound, subdepth_core::Mode::Paper] {
            let v: Value =
                serde_json::from_str(&depth_json(&s.depth_request(mode).to_string())).unwrap();
            assert_eq!(v["surface"], true, "{v}");
            assert_eq!(v["rows"].as_array().map(Vec::len), Some(5), "{v}");
        }
    }

    #[test]
    fn refine_measures() {
        let spec = subdepth_core::request::SchemeSpec {
            scheme: Some("chaikin".into()),
            ..Default::default()
        };
        let tri = vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![0.0, 1.0]];
        let v = refine(&spec, &tri, true, 3).unwrap();
        assert_eq!(
            v.levels.iter().map(Vec::len).collect::<Vec<_>>(),
            [3, 6, 12, 24]
        );
        assert_eq!(v.rows.len(), 4);
        assert!(v.rows[0].step_norm.unwrap() <= v.rows[0].step_bound + 1e-12);
    }

    #[test]
    fn missing_features_are_errors_not_panics() {
        let v: Value = serde_json::from_str(&depth_json(r#"{"scheme": "chaikin"}"#)).unwrap();
        assert!(v["error"].is_string());
        let v: Value = serde_json::from_str(&depth_json("nope")).unwrap();
        assert!(v["error"].is_string());
    }
}
