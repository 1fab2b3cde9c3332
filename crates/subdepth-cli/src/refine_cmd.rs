//! `subdepth refine`: rule (1) on a polygon from a file, or eq. (5) on a grid (`--surface`);
//! points per level as CSV, JSON, SVG (curves) or a Wavefront OBJ quad mesh (surfaces).

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use num_rational::BigRational;
use subdepth_core::exact::to_f64;
use subdepth_core::expr::format_exact;
use subdepth_core::measure::{measure_curve, measure_surface};
use subdepth_core::polygon_file::{PolygonData, parse_curve, parse_polygon};
use subdepth_core::refine::{Closure, Coord, Grid, Polygon, refine, refine_grid};

use crate::args::{ClosedArg, SchemeArgs};

/// Output formats of `refine`.
#[derive(ValueEnum, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) enum Format {
    /// `level,index,parameter,x1,…,xN`, one row per point.
    #[default]
    Csv,
    /// One object: levels with their points and parameters, and the measurements.
    Json,
    /// The control polygons of every level drawn over each other (curves).
    Svg,
    /// A Wavefront OBJ quad mesh, one object per level (surfaces): vertices are `x1 x2 x3`
    /// (3-D points), `x1 x2 0` (2-D) or `u v x1` (1-D, over the parameters).
    Obj,
}

/// Arguments of `refine`.
#[derive(Args, Debug)]
pub(crate) struct RefineArgs {
    #[command(flatten)]
    pub(crate) scheme: SchemeArgs,
    /// The polygon: one point per line, coordinates separated by commas or spaces, # comments;
    /// one block of points (a blank line between points would make it a surface grid; use
    /// --surface for grids, whose rows are the blocks).
    #[arg(long, value_name = "FILE")]
    pub(crate) polygon: PathBuf,
    /// Number of refinement steps L (levels 0..L are written; at most 64, and at most 2^21
    /// points in all).
    #[arg(long, value_name = "L")]
    pub(crate) levels: usize,
    /// Periodic instead of open (an open direction loses t points per level at its end). Bare
    /// --closed: a closed curve, or a grid closed in both directions; for grids `rows` closes
    /// every row (each block), `cols` every column (the last block joins the first).
    #[arg(
        long,
        value_enum,
        value_name = "WHICH",
        num_args = 0..=1,
        default_missing_value = "both"
    )]
    pub(crate) closed: Option<ClosedArg>,
    /// The file is a surface grid (rows = blocks separated by blank lines): eq. (5), the
    /// tensor product of rule (1).
    #[arg(long)]
    pub(crate) surface: bool,
    /// csv (default), json, svg (curves) or obj (surfaces).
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
    let format = if a.json { Format::Json } else { a.format };
    let closure: Closure = a.closed.unwrap_or_default().into();
    if a.surface {
        return write(a, run_surface(a, &s, &info, &text, closure, format)?);
    }
    let closed = match closure {
        Closure::None => false,
        Closure::Both => true,
        c => {
            return Err(format!(
                "--closed {c} names a direction of a surface grid; a curve takes a bare --closed (add --surface for a grid)"
            ));
        }
    };
    if format == Format::Obj {
        return Err(
            "--format obj writes a surface mesh: add --surface and give a grid (use csv, json or svg for a curve)"
                .into(),
        );
    }
    let pts = parse_curve(&text).map_err(|e| match e {
        subdepth_core::polygon_file::PolygonError::NotACurve { .. } => {
            format!("{}: {e}, or add --surface for a grid", a.polygon.display())
        }
        e => format!("{}: {e}", a.polygon.display()),
    })?;
    let out = if a.exact {
        let p = Polygon::new(pts, closed).map_err(|e| e.to_string())?;
        let levels = refine(&s, &p, a.levels).map_err(|e| e.to_string())?;
        let f = |x: &BigRational| format_exact(x);
        match format {
            Format::Csv => csv(s.arity(), &levels, f),
            Format::Json => {
                let m = measure_curve(&s, &levels);
                let v = |x: &BigRational| serde_json::Value::String(format_exact(x));
                json(
                    s.arity(),
                    &info,
                    closed,
                    &levels,
                    v,
                    serde_json::to_value(&m),
                )?
            }
            Format::Svg => svg(s.arity(), &to_f64_levels(&levels), closed)?,
            Format::Obj => unreachable!("refused above"),
        }
    } else {
        let pf: Vec<Vec<f64>> = pts.iter().map(|p| p.iter().map(to_f64).collect()).collect();
        let p = Polygon::new(pf, closed).map_err(|e| e.to_string())?;
        let levels = refine(&s, &p, a.levels).map_err(|e| e.to_string())?;
        let f = |x: &f64| format!("{x}");
        match format {
            Format::Csv => csv(s.arity(), &levels, f),
            Format::Json => {
                let m = measure_curve(&s, &levels);
                let v = |x: &f64| serde_json::json!(x);
                json(
                    s.arity(),
                    &info,
                    closed,
                    &levels,
                    v,
                    serde_json::to_value(&m),
                )?
            }
            Format::Svg => svg(s.arity(), &levels, closed)?,
            Format::Obj => unreachable!("refused above"),
        }
    };
    write(a, out)
}

fn write(a: &RefineArgs, out: String) -> Result<(), String> {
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

/// `m^k` as an `f64` for drawing (binary: `2^min(k, 62)`, as before).
fn scale(m: usize, k: usize) -> f64 {
    if m == 2 {
        (1u64 << k.min(62)) as f64
    } else {
        (m as f64).powi(k.min(1000) as i32)
    }
}

/// The parameter `i / m^k` of vertex `f^k_i` of an m-ary scheme, exactly (any level).
fn parameter(m: usize, level: usize, i: usize) -> String {
    let base = BigRational::from_integer(m.into());
    format_exact(&(BigRational::from_integer(i.into()) / num_traits::pow(base, level)))
}

/// `refine --surface`: eq. (5) on the grid of the file, open or closed per direction.
fn run_surface(
    a: &RefineArgs,
    s: &subdepth_core::scheme::Scheme,
    info: &subdepth_core::request::SchemeInfo,
    text: &str,
    closure: Closure,
    format: Format,
) -> Result<String, String> {
    let name = a.polygon.display();
    let rows = match parse_polygon(text).map_err(|e| format!("{name}: {e}"))? {
        PolygonData::Grid(g) => g,
        PolygonData::Curve(_) => {
            return Err(format!(
                "{name}: one block of points is a curve; a surface grid has its rows separated by blank lines (drop --surface for a curve)"
            ));
        }
    };
    if format == Format::Svg {
        return Err("--format svg draws curves: use obj (or csv, json) for a surface".into());
    }
    let (r, c) = (rows.len(), rows[0].len());
    let pts: Vec<Vec<BigRational>> = rows.into_iter().flatten().collect();
    if a.exact {
        let g = Grid::new(r, c, pts, closure).map_err(|e| e.to_string())?;
        let levels = refine_grid(s, &g, a.levels).map_err(|e| e.to_string())?;
        surface_out(info, s, &levels, format, |x: &BigRational| {
            serde_json::Value::String(format_exact(x))
        })
    } else {
        let pf: Vec<Vec<f64>> = pts.iter().map(|p| p.iter().map(to_f64).collect()).collect();
        let g = Grid::new(r, c, pf, closure).map_err(|e| e.to_string())?;
        let levels = refine_grid(s, &g, a.levels).map_err(|e| e.to_string())?;
        surface_out(info, s, &levels, format, |x: &f64| serde_json::json!(x))
    }
}

fn surface_out<T: Coord + ToF64>(
    info: &subdepth_core::request::SchemeInfo,
    s: &subdepth_core::scheme::Scheme,
    levels: &[Grid<T>],
    format: Format,
    f: impl Fn(&T) -> serde_json::Value,
) -> Result<String, String>
where
    T::Report: serde::Serialize,
{
    let text = |v: serde_json::Value| match v {
        serde_json::Value::String(s) => s,
        v => v.to_string(),
    };
    match format {
        Format::Csv => {
            let m = s.arity();
            let dim = levels[0].points.first().map_or(0, Vec::len);
            let mut out = String::from("level,i,j,u,v");
            for c in 1..=dim {
                let _ = write!(out, ",x{c}");
            }
            out.push('\n');
            for (k, g) in levels.iter().enumerate() {
                for i in 0..g.rows {
                    for j in 0..g.cols {
                        let _ = write!(
                            out,
                            "{k},{i},{j},{},{}",
                            parameter(m, k, i),
                            parameter(m, k, j)
                        );
                        for x in g.at(i, j) {
                            let _ = write!(out, ",{}", text(f(x)));
                        }
                        out.push('\n');
                    }
                }
            }
            Ok(out)
        }
        Format::Json => {
            let m = measure_surface(s, levels);
            let lv: Vec<serde_json::Value> = levels
                .iter()
                .enumerate()
                .map(|(k, g)| {
                    let pts: Vec<Vec<Vec<serde_json::Value>>> = (0..g.rows)
                        .map(|i| {
                            (0..g.cols)
                                .map(|j| g.at(i, j).iter().map(&f).collect())
                                .collect()
                        })
                        .collect();
                    serde_json::json!({"level": k, "rows": g.rows, "cols": g.cols, "points": pts})
                })
                .collect();
            let v = serde_json::json!({
                "scheme": info,
                "surface": true,
                "closed": levels[0].closed.as_str(),
                "levels": lv,
                "measurements": serde_json::to_value(&m).map_err(|e| e.to_string())?,
            });
            Ok(format!(
                "{}\n",
                serde_json::to_string(&v).map_err(|e| e.to_string())?
            ))
        }
        Format::Obj => obj(s.arity(), levels),
        Format::Svg => unreachable!("refused by run_surface"),
    }
}

/// `f64` for drawing, from either number type.
trait ToF64 {
    fn to_f64(&self) -> f64;
}
impl ToF64 for f64 {
    fn to_f64(&self) -> f64 {
        *self
    }
}
impl ToF64 for BigRational {
    fn to_f64(&self) -> f64 {
        to_f64(self)
    }
}

/// A Wavefront OBJ mesh: one `o level_k` per level, its vertices row-major and one quad `f`
/// per grid cell (wrapping in each closed direction), indices 1-based and global.
fn obj<T: Coord + ToF64>(m: usize, levels: &[Grid<T>]) -> Result<String, String> {
    let dim = levels[0].points.first().map_or(0, Vec::len);
    if dim > 3 {
        return Err(format!(
            "--format obj writes 3-D vertices: the points have {dim} coordinates (at most 3)"
        ));
    }
    let mut out = String::from("# subdepth refine --surface: one object per level, quads\n");
    let mut base = 1usize;
    for (k, g) in levels.iter().enumerate() {
        let _ = writeln!(out, "o level_{k}");
        for i in 0..g.rows {
            for j in 0..g.cols {
                let p: Vec<f64> = g.at(i, j).iter().map(ToF64::to_f64).collect();
                let (x, y, z) = match dim {
                    1 => (i as f64 / scale(m, k), j as f64 / scale(m, k), p[0]),
                    2 => (p[0], p[1], 0.0),
                    _ => (p[0], p[1], p[2]),
                };
                let _ = writeln!(out, "v {x} {y} {z}");
            }
        }
        let ri = if g.closed.wraps_i() {
            g.rows
        } else {
            g.rows.saturating_sub(1)
        };
        let cj = if g.closed.wraps_j() {
            g.cols
        } else {
            g.cols.saturating_sub(1)
        };
        let id = |i: usize, j: usize| base + (i % g.rows) * g.cols + (j % g.cols);
        for i in 0..ri {
            for j in 0..cj {
                let _ = writeln!(
                    out,
                    "f {} {} {} {}",
                    id(i, j),
                    id(i + 1, j),
                    id(i + 1, j + 1),
                    id(i, j + 1)
                );
            }
        }
        base += g.rows * g.cols;
    }
    Ok(out)
}

fn csv<T>(m: usize, levels: &[Polygon<T>], f: impl Fn(&T) -> String) -> String {
    let dim = levels[0].points.first().map_or(0, Vec::len);
    let mut out = String::from("level,index,parameter");
    for c in 1..=dim {
        let _ = write!(out, ",x{c}");
    }
    out.push('\n');
    for (k, p) in levels.iter().enumerate() {
        for (i, q) in p.points.iter().enumerate() {
            let _ = write!(out, "{k},{i},{}", parameter(m, k, i));
            for x in q {
                let _ = write!(out, ",{}", f(x));
            }
            out.push('\n');
        }
    }
    out
}

fn json<T>(
    m: usize,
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
            let params: Vec<String> = (0..p.points.len()).map(|i| parameter(m, k, i)).collect();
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
fn svg(m: usize, levels: &[Polygon<f64>], closed: bool) -> Result<String, String> {
    use plotters::prelude::*;
    let dim = levels[0].dim();
    let xy = |k: usize, i: usize, p: &[f64]| -> (f64, f64) {
        if dim == 1 {
            (i as f64 / scale(m, k), p[0])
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
                (p.points.len() as f64 / scale(m, k), p.points[0][0])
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
