//! `subdepth plot`: depth against ε (log axis), one line per k0, like the paper's Figures 1-2.
//!
//! Both modes are drawn in refinement steps (paper mode: `k · k0`), sound mode solid and paper
//! mode dashed, one colour per k0. SVG and PNG (chosen by the extension of `--out`).
//!
//! Fonts: plotters is built without its `ttf` feature (which needs fontconfig and freetype at
//! build time); text is laid out with `ab_glyph` from a TrueType font read at run time: the file
//! named by `SUBDEPTH_FONT`, else the first `.ttf` of the usual Debian locations
//! (`/usr/share/fonts`, `DejaVuSans.ttf` or `LiberationSans-Regular.ttf` preferred). Without any font the plot is
//! still drawn, without text, and a warning says so.

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use subdepth_core::Mode;
use subdepth_core::expr::parse_value;
use subdepth_core::request::{DepthReport, DepthRequest};

use crate::args::SchemeArgs;

/// Which modes to draw.
#[derive(ValueEnum, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) enum PlotMode {
    /// Both: sound solid, paper dashed (default).
    #[default]
    Both,
    /// Sound mode only.
    Sound,
    /// Paper mode only.
    Paper,
}

/// Arguments of `plot`.
#[derive(Args, Debug)]
pub(crate) struct PlotArgs {
    #[command(flatten)]
    pub(crate) scheme: SchemeArgs,
    /// β, the largest difference of consecutive control points (surfaces: β1 = β2 = β3), an exact expression.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) beta: String,
    /// The ε range LO:HI (exact expressions, 0 < LO < HI), e.g. 1e-12:1e-2.
    #[arg(long, value_name = "LO:HI", default_value = "1e-12:1e-2")]
    pub(crate) eps_range: String,
    /// Largest k0: one line per k0 = 1..K.
    #[arg(long = "k0", value_name = "K", default_value_t = 5)]
    pub(crate) k0: usize,
    /// sound, paper, or both (default).
    #[arg(long, value_enum, default_value_t = PlotMode::Both)]
    pub(crate) mode: PlotMode,
    /// Surfaces instead of curves.
    #[arg(long)]
    pub(crate) surface: bool,
    /// Samples along the ε axis.
    #[arg(long, default_value_t = 60)]
    pub(crate) samples: usize,
    /// Output file: .svg or .png.
    #[arg(long, value_name = "FILE")]
    pub(crate) out: PathBuf,
}

fn parse_range(text: &str) -> Result<(f64, f64), String> {
    let (lo, hi) = text
        .split_once(':')
        .ok_or_else(|| format!("--eps-range '{text}': expected LO:HI, e.g. 1e-12:1e-2"))?;
    let v = |s: &str| parse_value(s.trim()).map_err(|e| format!("--eps-range '{}': {e}", s.trim()));
    let (lo_q, hi_q) = (v(lo)?, v(hi)?);
    let zero = num_rational::BigRational::from_integer(0.into());
    if lo_q <= zero || hi_q <= lo_q {
        return Err(format!("--eps-range '{text}': need 0 < LO < HI"));
    }
    Ok((
        subdepth_core::exact::to_f64(&lo_q),
        subdepth_core::exact::to_f64(&hi_q),
    ))
}

fn find_font() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("SUBDEPTH_FONT") {
        return Some(PathBuf::from(p));
    }
    let preferred = [
        "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
        "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
        "/usr/share/fonts/TTF/DejaVuSans.ttf",
    ];
    for p in preferred {
        if Path::new(p).is_file() {
            return Some(PathBuf::from(p));
        }
    }
    fn walk(dir: &Path, depth: usize) -> Option<PathBuf> {
        let entries = std::fs::read_dir(dir).ok()?;
        let mut sub = Vec::new();
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                sub.push(p);
            } else if p.extension().is_some_and(|x| x.eq_ignore_ascii_case("ttf")) {
                return Some(p);
            }
        }
        if depth < 4 {
            for s in sub {
                if let Some(f) = walk(&s, depth + 1) {
                    return Some(f);
                }
            }
        }
        None
    }
    walk(Path::new("/usr/share/fonts"), 0)
}

/// Registers a font as "sans-serif"; false if none could be loaded.
pub(crate) fn register_font() -> bool {
    let Some(path) = find_font() else {
        return false;
    };
    let Ok(bytes) = std::fs::read(&path) else {
        return false;
    };
    let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
    plotters::style::register_font("sans-serif", FontStyle::Normal, bytes).is_ok()
}

struct Curve {
    mode: Mode,
    k0: usize,
    points: Vec<(f64, f64)>,
}

fn curves(a: &PlotArgs, eps: &[String], xs: &[f64]) -> Result<Vec<Curve>, String> {
    let arity = a
        .scheme
        .spec()?
        .resolve()
        .map_err(|e| e.to_string())?
        .0
        .arity();
    let modes: Vec<Mode> = match a.mode {
        // Paper-mode depth exists for binary schemes only (the ternary paper's γ is not
        // readable): both modes of an m-ary scheme plot the sound lines, and say so.
        PlotMode::Both if arity > 2 => {
            eprintln!(
                "note: paper-mode depth is not available for arity {arity}: plotting the sound lines only"
            );
            vec![Mode::Sound]
        }
        PlotMode::Both => vec![Mode::Sound, Mode::Paper],
        PlotMode::Sound => vec![Mode::Sound],
        PlotMode::Paper => vec![Mode::Paper],
    };
    let mut out = Vec::new();
    for mode in modes {
        let req = DepthRequest {
            scheme: a.scheme.spec()?,
            beta: Some(a.beta.clone()),
            eps: eps.to_vec(),
            k0: Some(a.k0),
            mode: Some(mode),
            surface: a.surface,
            ..Default::default()
        };
        let report: DepthReport = req.run().map_err(|e| e.to_string())?;
        for row in &report.rows {
            let points: Vec<(f64, f64)> = row
                .depths
                .iter()
                .zip(xs)
                .filter_map(|(c, &x)| c.steps.map(|s| (x, s as f64)))
                .collect();
            if !points.is_empty() {
                out.push(Curve {
                    mode,
                    k0: row.k0,
                    points,
                });
            }
        }
    }
    Ok(out)
}

pub(crate) fn run(a: &PlotArgs) -> Result<(), String> {
    let (lo, hi) = parse_range(&a.eps_range)?;
    let ext = a
        .out
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase());
    if !matches!(ext.as_deref(), Some("svg") | Some("png")) {
        return Err(format!(
            "--out {}: the file name must end in .svg or .png",
            a.out.display()
        ));
    }
    let n = a.samples.clamp(2, 1000);
    let xs: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 / (n - 1) as f64;
            (lo.ln() + t * (hi.ln() - lo.ln())).exp()
        })
        .collect();
    let eps: Vec<String> = xs.iter().map(|x| format!("{x:e}")).collect();
    let data = curves(a, &eps, &xs)?;
    if data.is_empty() {
        return Err(
            "no depth for any k0 in this range: the constants never drop below 1".to_string(),
        );
    }
    let text = register_font();
    if !text {
        eprintln!(
            "warning: no TrueType font found (set SUBDEPTH_FONT=/path/font.ttf); the plot has no text"
        );
    }
    let size = (900u32, 600u32);
    let result = if ext.as_deref() == Some("svg") {
        let root = SVGBackend::new(&a.out, size).into_drawing_area();
        draw(root, a, &data, (lo, hi), text)
    } else {
        let root = BitMapBackend::new(&a.out, size).into_drawing_area();
        draw(root, a, &data, (lo, hi), text)
    };
    result.map_err(|e| format!("cannot draw {}: {e}", a.out.display()))?;
    eprintln!("wrote {}", a.out.display());
    Ok(())
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    a: &PlotArgs,
    data: &[Curve],
    (lo, hi): (f64, f64),
    text: bool,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    root.fill(&WHITE).map_err(e)?;
    let ymax = data
        .iter()
        .flat_map(|c| c.points.iter().map(|p| p.1))
        .fold(1.0f64, f64::max)
        * 1.05;
    let name = a
        .scheme
        .scheme
        .clone()
        .unwrap_or_else(|| "hand-typed".into());
    let mut builder = ChartBuilder::on(&root);
    builder.margin(15);
    if text {
        builder
            .caption(
                format!(
                    "{} {}: depth vs ε (β = {}; solid sound, dashed paper)",
                    name,
                    if a.surface { "surface" } else { "curve" },
                    a.beta
                ),
                ("sans-serif", 20),
            )
            .x_label_area_size(45)
            .y_label_area_size(55);
    }
    let mut chart = builder
        .build_cartesian_2d((lo..hi).log_scale(), 0f64..ymax)
        .map_err(e)?;
    if text {
        chart
            .configure_mesh()
            .x_desc("ε (log scale)")
            .y_desc("refinement steps")
            .x_label_formatter(&|x| format!("{x:.0e}"))
            .draw()
            .map_err(e)?;
    } else {
        chart
            .configure_mesh()
            .disable_x_mesh()
            .disable_y_mesh()
            .x_labels(0)
            .y_labels(0)
            .draw()
            .map_err(e)?;
    }
    for c in data {
        let colour = Palette99::pick(c.k0 - 1).to_rgba();
        let style = ShapeStyle::from(&colour).stroke_width(2);
        let label = format!("k0 = {} ({})", c.k0, c.mode);
        match c.mode {
            Mode::Sound => {
                let s = chart
                    .draw_series(LineSeries::new(c.points.clone(), style))
                    .map_err(e)?;
                if text {
                    s.label(label)
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
                }
            }
            Mode::Paper => {
                let s = chart
                    .draw_series(DashedLineSeries::new(c.points.clone(), 6, 4, style))
                    .map_err(e)?;
                if text {
                    s.label(label).legend(move |(x, y)| {
                        DashedPathElement::new(vec![(x, y), (x + 20, y)], 5, 3, style)
                    });
                }
            }
        }
    }
    if text {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(e)?;
    }
    root.present().map_err(e)?;
    Ok(())
}
