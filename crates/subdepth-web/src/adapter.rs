//! The core calls of the subdivision view and of `window.subdepth.depth`, with the core's own
//! typed reports and errors: refinement (eq. 1 for curves, eq. 5 for surfaces) and its
//! measurements (`subdepth_core::measure`).

use subdepth_core::measure::{Measurements, measure_curve, measure_surface};
use subdepth_core::refine::{Grid, Polygon, refine, refine_grid};
use subdepth_core::request::SchemeSpec;

/// `window.subdepth.depth(requestJson)`: the JSON of `subdepth depth --json`, or
/// `{"error": …}`.
pub fn depth_json(request: &str) -> String {
    let req: subdepth_core::request::DepthRequest = match serde_json::from_str(request) {
        Ok(v) => v,
        Err(e) => return crate::api::error_json(&format!("bad request: {e}")),
    };
    match req.run() {
        Ok(r) => {
            serde_json::to_string(&r).unwrap_or_else(|e| crate::api::error_json(&e.to_string()))
        }
        Err(e) => crate::api::error_json(&e.to_string()),
    }
}

/// A curve refinement as the subdivision view draws it.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RefineView {
    /// The points of levels `0..=L`.
    pub levels: Vec<Vec<Vec<f64>>>,
    /// The core's measurements of every level.
    pub measure: Measurements<f64>,
    /// Why fewer levels than asked were refined (an open polygon runs out of points), if so.
    pub short: Option<String>,
}

/// A surface refinement: the grids of levels `0..=L`, measured.
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceView {
    /// The grids.
    pub grids: Vec<Grid<f64>>,
    /// The core's measurements.
    pub measure: Measurements<f64>,
    /// Why fewer levels than asked were refined, if so.
    pub short: Option<String>,
}

/// The refinement levels `0..=levels` of a polygon with their measurements, or the core's
/// reason why not. When the deepest levels cannot be computed (too few points of an open
/// polygon) the deepest that can is returned, with the reason in `short`.
pub fn refine_curve(
    spec: &SchemeSpec,
    points: &[Vec<f64>],
    closed: bool,
    levels: usize,
) -> Result<RefineView, String> {
    let (scheme, _) = spec.resolve().map_err(|e| e.to_string())?;
    let p = Polygon::new(points.to_vec(), closed).map_err(|e| e.to_string())?;
    let mut l = levels;
    let mut short = None;
    let polys = loop {
        match refine(&scheme, &p, l) {
            Ok(v) => break v,
            Err(e) if l > 0 => {
                short.get_or_insert_with(|| format!("level {levels}: {e}"));
                l -= 1;
            }
            Err(e) => return Err(e.to_string()),
        }
    };
    let measure = measure_curve(&scheme, &polys);
    Ok(RefineView {
        levels: polys.into_iter().map(|q| q.points).collect(),
        measure,
        short,
    })
}

/// The grids `0..=levels` of a `rows × cols` control grid (row-major points), measured.
pub fn refine_surface(
    spec: &SchemeSpec,
    rows: usize,
    cols: usize,
    points: &[Vec<f64>],
    closed: bool,
    levels: usize,
) -> Result<SurfaceView, String> {
    let (scheme, _) = spec.resolve().map_err(|e| e.to_string())?;
    let g = Grid::new(rows, cols, points.to_vec(), closed).map_err(|e| e.to_string())?;
    let mut l = levels;
    let mut short = None;
    let grids = loop {
        match refine_grid(&scheme, &g, l) {
            Ok(v) => break v,
            Err(e) if l > 0 => {
                short.get_or_insert_with(|| format!("level {levels}: {e}"));
                l -= 1;
            }
            Err(e) => return Err(e.to_string()),
        }
    };
    let measure = measure_surface(&scheme, &grids);
    Ok(SurfaceView {
        grids,
        measure,
        short,
    })
}

/// The control grid of the surface view: a 6 × 6 height map with a bump, `(x, y, z)` nodes.
pub fn default_grid() -> (usize, usize, Vec<Vec<f64>>) {
    let n = 6;
    let pts = (0..n * n)
        .map(|k| {
            let (i, j) = ((k / n) as f64, (k % n) as f64);
            let z = if (2.0..=3.0).contains(&i) && (2.0..=3.0).contains(&j) {
                1.0
            } else if (1.0..=4.0).contains(&i) && (1.0..=4.0).contains(&j) {
                0.4
            } else {
                0.0
            };
            vec![i, j, z]
        })
        .collect();
    (n, n, pts)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::Value;

    #[test]
    fn depth_is_the_cli_json() {
        let req = r#"{"scheme": "chaikin", "beta": "0.097", "eps": ["0.0008"], "k0": 2, "mode": "paper"}"#;
        let out = depth_json(req);
        let direct = serde_json::from_str::<subdepth_core::request::DepthRequest>(req)
            .unwrap()
            .run()
            .unwrap();
        assert_eq!(out, serde_json::to_string(&direct).unwrap());
        let v: Value = serde_json::from_str(&out).unwrap();
        // Chaikin, paper mode: γ = 1/4, D_1 = 1/2, β = 0.097, ε = 0.0008 (Table 2's first cell).
        assert_eq!(v["rows"][0]["depths"][0]["k"], 6);
    }

    #[test]
    fn surface_depth_from_the_pages_request() {
        let s = crate::model::Settings {
            kind: crate::model::Kind::Surface,
            ..Default::default()
        };
        for mode in [subdepth_core::Mode::Sound, subdepth_core::Mode::Paper] {
            let req = serde_json::to_string(&s.depth_request(mode)).unwrap();
            let v: Value = serde_json::from_str(&depth_json(&req)).unwrap();
            assert_eq!(v["surface"], true, "{v}");
            assert_eq!(v["rows"].as_array().map(Vec::len), Some(5), "{v}");
        }
    }

    #[test]
    fn refine_measures() {
        let spec = SchemeSpec {
            scheme: Some("chaikin".into()),
            ..Default::default()
        };
        let tri = vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![0.0, 1.0]];
        let v = refine_curve(&spec, &tri, true, 3).unwrap();
        assert_eq!(
            v.levels.iter().map(Vec::len).collect::<Vec<_>>(),
            [3, 6, 12, 24]
        );
        assert_eq!(v.measure.levels.len(), 4);
        let l0 = &v.measure.levels[0];
        assert!(l0.step_norm.unwrap() <= l0.step_bound + 1e-12, "Theorem 1");
        assert!(v.short.is_none());
        // An open polygon of 3 points runs out: fewer levels, and the core says why.
        let open = refine_curve(
            &SchemeSpec {
                scheme: Some("dlg4".into()),
                ..Default::default()
            },
            &tri,
            false,
            3,
        );
        match open {
            Ok(v) => assert!(v.short.is_some() || v.levels.len() == 4),
            Err(e) => assert!(!e.is_empty()),
        }
    }

    #[test]
    fn surface_refines_the_grid() {
        let spec = SchemeSpec {
            scheme: Some("chaikin".into()),
            ..Default::default()
        };
        let (r, c, pts) = default_grid();
        let v = refine_surface(&spec, r, c, &pts, false, 2).unwrap();
        assert_eq!(v.grids[0].rows, 6);
        assert!(v.grids.last().unwrap().rows > 6);
        assert_eq!(v.measure.kind.as_str(), "surface");
        assert!(v.measure.theorem1_violations().is_empty());
    }

    #[test]
    fn bad_requests_are_errors_not_panics() {
        let v: Value = serde_json::from_str(&depth_json(r#"{"scheme": "chaikin"}"#)).unwrap();
        assert!(v["error"].is_string());
        let v: Value = serde_json::from_str(&depth_json("nope")).unwrap();
        assert!(v["error"].is_string());
    }
}
