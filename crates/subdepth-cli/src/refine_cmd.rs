//! `subdepth refine`: rule (1) on a polygon from a file; points per level as CSV, JSON or SVG.

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use num_rational::BigRational;
use subdepth_core::exact::to_f64;
use subdepth_core::expr::format_exact;
use subdepth_core::measure::measure_curve;
use subdepth_core::polygon::parse_curve;
use subdepth_core::refine::{Polygon, refine};

use crate::args::SchemeArgs;

/// Output formats of `refine`.
#[derive(ValueEnum, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) enum Format {
    /// `level,index,parameter,x1,…,xN`, one row per point.
    #[default]
    Csv,
    /// One object: levels with their points and parameters, and the measurements.
    Json,
    /// The control polygons of every level drawn over each other.
    Svg,
}

/// Arguments of `refine`.
#[derive(Args, Debug)]
pub(crate) struct RefineArgs {
    #[command(flatten)]
    pub(crate) scheme: SchemeArgs,
    /// The polygon: one point per line, coordinates separated by commas or spaces, # comments;
    /// one block of points (a blank line between points would make it a surface grid).
    #[arg(long, value_name = "FILE")]
    pub(crate) polygon: PathBuf,
    /// Number of refinement steps L (levels 0..L are written).
    #[arg(long, value_name = "L")]
    pub(crate) levels: usize,
    /// The polygon is closed (periodic); otherwise open, losing t points per level at the end.
    #[arg(long)]
    pub(crate) closed: bool,
    /// csv (default), json or svg.
    #[arg(long, value_enum, default_value_t = Format::Csv)]
    pub(crate) format: Format,
    /// Same as --format json.
    #[arg(long, conflicts_with = "format")]
    pub(crate) json: bool,
    /// Write exact rationals (csv, json) and exact measurements instead of f64.
    #[arg(long)]
    pub(crate) exact: bool,
    /// Write to FILE instead of stdout.
    #[arg(long, short = 'o', value_name = "FILE")]
    pub(crate) output: Option<PathBuf>,
}

pub(crate) fn run(a: &RefineArgs) -> Result<(), String> {
    let (s, info) = a.scheme.spec()?.resolve().map_err(|e| e.to_string())?;
    let text = std::fs::read_to_string(&a.polygon)
        .map_err(|e| format!("cannot read {}: {e}", a.polygon.display()))?;
    let pts = parse_curve(&text).map_err(|e| format!("{}: {e}", a.polygon.display()))?;
    let format = if a.json { Format::Json } else { a.format };
    let out = if a.exact {
        let p = Polygon::new(pts, a.closed).map_err(|e| e.to_string())?;
        let levels = refine(&s, &p, a.levels).map_err(|e| e.to_string())?;
        let f = |x: &BigRational| format_exact(x);
        match format {
            Format::Csv => csv(&levels, f),
            Format::Json => {
                let m = measure_curve(&s, &levels);
                let v = |x: &BigRational| serde_json::Value::String(format_exact(x));
                json(&info, a.closed, &levels, v, serde_json::to_value(&m))?
            }
            Format::Svg => svg(&to_f64_levels(&levels), a.closed)?,
        }
    } else {
        let pf: Vec<Vec<f64>> = pts.iter().map(|p| p.iter().map(to_f64).collect()).collect();
        let p = Polygon::new(pf, a.closed).map_err(|e| e.to_string())?;
        let levels = refine(&s, &p, a.levels).map_err(|e| e.to_string())?;
        let f = |x: &f64| format!("{x}");
        match format {
            Format::Csv => csv(&levels, f),
            Format::Json => {
                let m = measure_curve(&s, &levels);
                let v = |x: &f64| serde_json::json!(x);
                json(&info, a.closed, &levels, v, serde_json::to_value(&m))?
            }
            Format::Svg => svg(&levels, a.closed)?,
        }
    };
    match &a.output {
        Some(path) => {
            std::fs::write(path, out).map_err(|e| format!("cannot write {}: {e}", path.display()))
        }
        None => {
            print!("{out}");
            Ok(())
        }
    }
}

fn to_f64_levels(levels: &[Polygon<BigRational>]) -> Vec<Polygon<f64>> {
    levels
        .iter()
        .map(|p| Polygon {
            points: p
                .points
                .iter()
                .map(|q| q.iter().map(to_f64).collect())
                .collect(),
            closed: p.closed,
        })
        .collect()
}

/// The parameter `i / 2^k` of vertex `f^k_i`, exactly.
fn parameter(level: usize, i: usize) -> String {
    let d = 1u128 << level.min(100);
    format_exact(&BigRational::new((i as u128).into(), d.into()))
}

fn csv<T>(levels: &[Polygon<T>], f: impl Fn(&T) -> String) -> String {
    let dim = levels[0].points.first().map_or(0, Vec::len);
    let mut out = String::from("level,index,parameter");
    for c in 1..=dim {
        let _ = write!(out, ",x{c}");
    }
    out.push('\n');
    for (k, p) in levels.iter().enumerate() {
        for (i, q) in p.points.iter().enumerate() {
            let _ = write!(out, "{k},{i},{}", parameter(k, i));
            for x in q {
                let _ = write!(out, ",{}", f(x));
            }
            out.push('\n');
        }
    }
    out
}

fn json<T>(
    info: &subdepth_core::request::SchemeInfo,
    closed: bool,
    levels: &[Polygon<T>],
    f: impl Fn(&T) -> serde_json::Value,
    measurements: serde_json::Result<serde_json::Value>,
) -> Result<String, String> {
    let lv: Vec<serde_json::Value> = levels
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let pts: Vec<Vec<serde_json::Value>> = p
                .points
                .iter()
                .map(|q| q.iter().map(&f).collect())
                .collect();
            let params: Vec<String> = (0..p.points.len()).map(|i| parameter(k, i)).collect();
            serde_json::json!({"level": k, "points": pts, "parameters": params})
        })
        .collect();
    let v = serde_json::json!({
        "scheme": info,
        "closed": closed,
        "levels": lv,
        "measurements": measurements.map_err(|e| e.to_string())?,
    });
    Ok(format!(
        "{}\n",
        serde_json::to_string(&v).map_err(|e| e.to_string())?
    ))
}

/// Every level's control polygon over each other: 1-D points against their parameter, otherwise
/// the first two coordinates. Coarse levels light, fine levels dark.
fn svg(levels: &[Polygon<f64>], closed: bool) -> Result<String, String> {
    use plotters::prelude::*;
    let dim = levels[0].dim();
    let xy = |k: usize, i: usize, p: &[f64]| -> (f64, f64) {
        if dim == 1 {
            (i as f64 / (1u64 << k.min(62)) as f64, p[0])
        } else {
            (p[0], p[1])
        }
    };
    let mut lines: Vec<Vec<(f64, f64)>> = Vec::new();
    for (k, p) in levels.iter().enumerate() {
        let mut l: Vec<(f64, f64)> = p
            .points
            .iter()
            .enumerate()
            .map(|(i, q)| xy(k, i, q))
            .collect();
        if closed && !p.points.is_empty() {
            let first = if dim == 1 {
                (
                    p.points.len() as f64 / (1u64 << k.min(62)) as f64,
                    p.points[0][0],
                )
            } else {
                l[0]
            };
            l.push(first);
        }
        lines.push(l);
    }
    let all = lines.iter().flatten();
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in all {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    let pad = |a: f64, b: f64| {
        let w = (b - a).abs().max(1e-9) * 0.05;
        (a - w, b + w)
    };
    let ((mut x0, mut x1), (mut y0, mut y1)) = (pad(x0, x1), pad(y0, y1));
    if dim >= 2 {
        // Same scale on both axes (the plot area is 760 x 560).
        let (w, h) = (x1 - x0, y1 - y0);
        if w / 760.0 > h / 560.0 {
            let grow = (w * 560.0 / 760.0 - h) / 2.0;
            (y0, y1) = (y0 - grow, y1 + grow);
        } else {
            let grow = (h * 760.0 / 560.0 - w) / 2.0;
            (x0, x1) = (x0 - grow, x1 + grow);
        }
    }
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (800, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let mut chart = ChartBuilder::on(&root)
            .margin(20)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| e.to_string())?;
        let n = lines.len().max(2) - 1;
        for (k, l) in lines.into_iter().enumerate() {
            let t = k as f64 / n as f64;
            let shade = (200.0 * (1.0 - t)) as u8;
            let color = RGBColor(shade, shade, 255 - (155.0 * t) as u8);
            let width = if k + 1 == levels.len() { 2 } else { 1 };
            chart
                .draw_series(LineSeries::new(l, color.stroke_width(width)))
                .map_err(|e| e.to_string())?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(out)
}
