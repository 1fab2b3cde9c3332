//! `subdepth sweep`: `D_k0`, the rate `D_k0^(1/k0)`, the depth and the rate bracket against one
//! or two scheme parameters (the core's `sweep` module), samples computed in parallel on every
//! core; `--shard I/N` and `--format jsonl` for job arrays, `--merge` to put shards together;
//! `--plot` draws a line plot (one parameter) or a heat map (two).

use std::io::{BufRead, IsTerminal};
use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use clap::{Args, ValueEnum};
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use subdepth_core::exact::Exact;
use subdepth_core::explain::{DEFAULT_BETA, DEFAULT_EPS};
use subdepth_core::sweep::{
    LINE_KIND, Merged, Published, SweepError, SweepHeader, SweepLine, SweepSample, merge,
    minimisers,
};

use crate::args::{ModeArg, SchemeArgs};

/// How `sweep` writes its samples.
#[derive(ValueEnum, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) enum SweepFormat {
    /// A table (default).
    #[default]
    Text,
    /// One JSON object: the sweep, its samples, the minimisers and the published values.
    Json,
    /// CSV with numeric columns (exact values in the `*_exact` columns).
    Csv,
    /// One self-describing JSON line per sample (shards concatenate).
    Jsonl,
}

/// Arguments of `sweep`.
#[derive(Args, Debug)]
pub(crate) struct SweepArgs {
    /// A preset name (see `subdepth schemes`).
    #[arg(long, conflicts_with_all = ["a0", "a1", "merge"])]
    pub(crate) scheme: Option<String>,
    /// A parameter: NAME=FROM:TO:STEP to sweep it (one or two), NAME=VALUE to fix it; repeatable.
    #[arg(
        long = "param",
        value_name = "NAME=FROM:TO:STEP",
        conflicts_with = "merge"
    )]
    pub(crate) params: Vec<String>,
    /// The even rule a0 as comma-separated exact expressions in the parameters.
    #[arg(
        long,
        requires = "a1",
        allow_hyphen_values = true,
        conflicts_with = "merge"
    )]
    pub(crate) a0: Option<String>,
    /// The odd rule a1 as comma-separated exact expressions in the parameters.
    #[arg(long, requires = "a0", allow_hyphen_values = true)]
    pub(crate) a1: Option<String>,
    /// Pad the shorter hand-typed rule with zeros.
    #[arg(long, conflicts_with = "merge")]
    pub(crate) pad: bool,
    /// The number of convolutions k0.
    #[arg(
        long = "k0",
        value_name = "K",
        default_value_t = 5,
        conflicts_with = "merge"
    )]
    pub(crate) k0: usize,
    /// sound (default) or paper.
    #[arg(long, value_enum, default_value_t = ModeArg::Sound, conflicts_with = "merge")]
    pub(crate) mode: ModeArg,
    /// β, the largest difference of consecutive control points (exact expression).
    #[arg(long, default_value = DEFAULT_BETA, allow_hyphen_values = true, conflicts_with = "merge")]
    pub(crate) beta: String,
    /// The tolerance ε of the depth (exact expression, > 0).
    #[arg(long, default_value = DEFAULT_EPS, allow_hyphen_values = true, conflicts_with = "merge")]
    pub(crate) eps: String,
    /// text (default), json, csv or jsonl.
    #[arg(long, value_enum)]
    pub(crate) format: Option<SweepFormat>,
    /// Shorthand for --format json.
    #[arg(long, conflicts_with_all = ["format", "csv"])]
    pub(crate) json: bool,
    /// Shorthand for --format csv.
    #[arg(long, conflicts_with = "format")]
    pub(crate) csv: bool,
    /// Compute only the samples I, I+N, I+2N, … (0 ≤ I < N), for job arrays.
    #[arg(long, value_name = "I/N", conflicts_with = "merge")]
    pub(crate) shard: Option<String>,
    /// Merge --format jsonl outputs (of shards) instead of computing.
    #[arg(long, value_name = "FILES", num_args = 1..)]
    pub(crate) merge: Vec<PathBuf>,
    /// Draw the sweep: .svg or .png (a line plot for one parameter, a heat map for two).
    #[arg(long, value_name = "FILE")]
    pub(crate) plot: Option<PathBuf>,
    /// Skip the rate bracket of each sample.
    #[arg(long, conflicts_with = "merge")]
    pub(crate) no_bracket: bool,
    /// Worker threads (default: every core).
    #[arg(long)]
    pub(crate) threads: Option<usize>,
}

fn parse_shard(text: &str) -> Result<(usize, usize), String> {
    let bad = || SweepError::Shard(text.to_string()).to_string();
    let (i, n) = text.split_once('/').ok_or_else(bad)?;
    let i: usize = i.trim().parse().map_err(|_| bad())?;
    let n: usize = n.trim().parse().map_err(|_| bad())?;
    if n == 0 || i >= n {
        return Err(bad());
    }
    Ok((i, n))
}

fn format(a: &SweepArgs) -> SweepFormat {
    if a.json {
        SweepFormat::Json
    } else if a.csv {
        SweepFormat::Csv
    } else {
        a.format.unwrap_or_default()
    }
}

pub(crate) fn run(a: &SweepArgs) -> Result<(), String> {
    if let Some(p) = &a.plot {
        plot_ext(p)?;
    }
    let merged = if a.merge.is_empty() {
        compute(a)?
    } else {
        read_merge(&a.merge)?
    };
    if !merged.missing.is_empty() {
        eprintln!(
            "warning: {} of {} samples are missing (indices {}); the output has only the others",
            merged.missing.len(),
            merged.header.total,
            preview(&merged.missing)
        );
    }
    match format(a) {
        SweepFormat::Text => print!("{}", text(&merged)),
        SweepFormat::Json => println!("{}", json(&merged)?),
        SweepFormat::Csv => print!("{}", csv(&merged)),
        SweepFormat::Jsonl => {
            for s in &merged.samples {
                let line = SweepLine {
                    kind: LINE_KIND.into(),
                    sweep: merged.header.clone(),
                    sample: s.clone(),
                };
                println!(
                    "{}",
                    serde_json::to_string(&line).map_err(|e| e.to_string())?
                );
            }
        }
    }
    if let Some(p) = &a.plot {
        plot(&merged, p)?;
        eprintln!("wrote {}", p.display());
    }
    Ok(())
}

fn preview(v: &[usize]) -> String {
    let head: Vec<String> = v.iter().take(10).map(usize::to_string).collect();
    if v.len() > 10 {
        format!("{}, …", head.join(", "))
    } else {
        head.join(", ")
    }
}

fn compute(a: &SweepArgs) -> Result<Merged, String> {
    let spec = SchemeArgs {
        scheme: a.scheme.clone(),
        params: a.params.clone(),
        a0: a.a0.clone(),
        a1: a.a1.clone(),
        pad: a.pad,
    }
    .spec()?;
    if spec.scheme.is_none() && spec.a0.is_none() {
        return Err("no scheme: give --scheme NAME or --a0/--a1 (or --merge FILES)".into());
    }
    let mut header = SweepHeader::new(&spec, a.k0, a.mode.into(), &a.beta, &a.eps, !a.no_bracket)
        .map_err(|e| e.to_string())?;
    // The axes in the order the --param flags gave them (the first varies slowest).
    let pos = |name: &str| {
        a.params
            .iter()
            .position(|p| p.split_once('=').is_some_and(|(n, _)| n.trim() == name))
    };
    header.axes.sort_by_key(|x| pos(&x.name));
    let (si, sn) = match &a.shard {
        Some(s) => parse_shard(s)?,
        None => (0, 1),
    };
    let indices = header.shard(si, sn);
    header
        .check_work(indices.len())
        .map_err(|e| e.to_string())?;
    let samples = run_parallel(&header, &indices, a.threads)?;
    Ok(Merged {
        // A shard holds only its own samples: nothing is "missing" from it.
        missing: Vec::new(),
        header,
        samples,
    })
}

/// Computes the samples on `threads` workers (default: every core), with a progress bar when
/// stderr is a terminal; the first error stops the others.
fn run_parallel(
    h: &SweepHeader,
    indices: &[usize],
    threads: Option<usize>,
) -> Result<Vec<SweepSample>, String> {
    let workers = threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .clamp(1, 256)
        .min(indices.len().max(1));
    let next = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    let results: Mutex<Vec<Option<SweepSample>>> = Mutex::new(vec![None; indices.len()]);
    let error: Mutex<Option<String>> = Mutex::new(None);
    let bar = (std::io::stderr().is_terminal() && indices.len() > 1).then(|| {
        let b = indicatif::ProgressBar::new(indices.len() as u64);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "sweeping {pos}/{len} samples [{bar:40}] {percent}% ({eta} left)",
        ) {
            b.set_style(style);
        }
        b
    });
    std::thread::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|| {
                loop {
                    if stop.load(Ordering::Relaxed) {
                        break;
                    }
                    let slot = next.fetch_add(1, Ordering::Relaxed);
                    let Some(&index) = indices.get(slot) else {
                        break;
                    };
                    match h.sample(index) {
                        Ok(s) => {
                            results.lock().expect("no poisoning")[slot] = Some(s);
                            if let Some(b) = &bar {
                                b.inc(1);
                            }
                        }
                        Err(e) => {
                            stop.store(true, Ordering::Relaxed);
                            error
                                .lock()
                                .expect("no poisoning")
                                .get_or_insert(e.to_string());
                        }
                    }
                }
            });
        }
    });
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    if let Some(e) = error.into_inner().expect("no poisoning") {
        return Err(e);
    }
    Ok(results
        .into_inner()
        .expect("no poisoning")
        .into_iter()
        .map(|s| s.expect("every sample computed"))
        .collect())
}

fn read_merge(files: &[PathBuf]) -> Result<Merged, String> {
    let mut lines = Vec::new();
    for f in files {
        let file = std::fs::File::open(f).map_err(|e| format!("--merge {}: {e}", f.display()))?;
        for (n, line) in std::io::BufReader::new(file).lines().enumerate() {
            let line = line.map_err(|e| format!("{}:{}: {e}", f.display(), n + 1))?;
            if line.trim().is_empty() {
                continue;
            }
            let l: SweepLine = serde_json::from_str(&line).map_err(|e| {
                format!(
                    "{}:{}: not a sweep line of `subdepth sweep --format jsonl`: {e}",
                    f.display(),
                    n + 1
                )
            })?;
            lines.push(l);
        }
    }
    merge(lines).map_err(|e| e.to_string())
}

fn axis_text(h: &SweepHeader) -> String {
    h.axes
        .iter()
        .map(|a| {
            format!(
                "{} = {} … {} step {} ({} values)",
                a.name, a.from, a.to, a.step, a.count
            )
        })
        .collect::<Vec<_>>()
        .join(" × ")
}

fn short(x: &Exact) -> String {
    let s = x.to_string();
    if s.len() <= 24 {
        s
    } else {
        format!("({} digits)", s.len())
    }
}

fn published_text(p: &[Published]) -> String {
    p.iter()
        .map(|x| {
            format!(
                "{} = {} (Table{} {})",
                x.name,
                x.value,
                if x.tables.len() > 1 { "s" } else { "" },
                x.tables
                    .iter()
                    .map(u32::to_string)
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}

fn text(m: &Merged) -> String {
    use std::fmt::Write as _;
    let h = &m.header;
    let k0 = h.k0;
    let mut o = String::new();
    let name = h.scheme.clone().unwrap_or_else(|| "hand-typed".into());
    let _ = writeln!(
        o,
        "sweep: {name}, {}, k0 = {k0}, {} mode, β = {}, ε = {} ({} samples{})",
        axis_text(h),
        h.mode,
        h.beta,
        h.eps,
        m.samples.len(),
        if m.samples.len() < h.total {
            format!(" of {}", h.total)
        } else {
            String::new()
        }
    );
    let mut head = String::new();
    for a in &h.axes {
        let _ = write!(head, "{:>12} ", a.name);
    }
    let _ = writeln!(
        o,
        "{head}{:>26} {:>12} {:>10} {:>8}  ρ bracket",
        format!("D_{k0} exact"),
        format!("D_{k0}"),
        format!("D^(1/{k0})"),
        "steps"
    );
    for s in &m.samples {
        let mut row = String::new();
        for a in &h.axes {
            let _ = write!(row, "{:>12} ", s.params[&a.name].to_string());
        }
        let steps = s.steps.map_or_else(|| "-".to_string(), |n| n.to_string());
        let br = s.bracket.as_ref().map_or_else(String::new, |b| {
            format!("[{:.5}, {:.5}]", b.lower.value(), b.upper.value())
        });
        let _ = writeln!(
            o,
            "{row}{:>26} {:>12.6e} {:>10.6} {:>8}  {br}",
            short(&s.d),
            s.d.value(),
            s.rate,
            steps
        );
    }
    for i in minimisers(&m.samples) {
        let s = &m.samples[i];
        let _ = writeln!(
            o,
            "least rate among the samples: {} (sample {}): D_{k0} = {} ≈ {:.6e}, D_{k0}^(1/{k0}) ≈ {:.6}",
            s.params
                .iter()
                .map(|(k, v)| format!("{k} = {v}"))
                .collect::<Vec<_>>()
                .join(", "),
            s.index,
            s.d,
            s.d.value(),
            s.rate
        );
    }
    let p = h.published();
    if !p.is_empty() {
        let _ = writeln!(o, "published values: {}", published_text(&p));
    }
    o
}

fn json(m: &Merged) -> Result<String, String> {
    let mins: Vec<usize> = minimisers(&m.samples)
        .into_iter()
        .map(|i| m.samples[i].index)
        .collect();
    let v = serde_json::json!({
        "sweep": m.header,
        "samples": m.samples,
        "minimisers": mins,
        "published": m.header.published(),
        "missing": m.missing,
    });
    serde_json::to_string(&v).map_err(|e| e.to_string())
}

fn csv(m: &Merged) -> String {
    use std::fmt::Write as _;
    let h = &m.header;
    let mut o = String::from("index");
    for a in &h.axes {
        let _ = write!(o, ",{0},{0}_exact", a.name);
    }
    o.push_str(",k0,D,D_exact,rate,steps,k,rate_lower,rate_upper\n");
    for s in &m.samples {
        let _ = write!(o, "{}", s.index);
        for a in &h.axes {
            let v = &s.params[&a.name];
            let _ = write!(o, ",{:e},{}", v.value(), v);
        }
        let opt = |x: Option<u64>| x.map_or_else(String::new, |n| n.to_string());
        let (lo, hi) = s
            .bracket
            .as_ref()
            .map_or((String::new(), String::new()), |b| {
                (
                    format!("{:e}", b.lower.value()),
                    format!("{:e}", b.upper.value()),
                )
            });
        let _ = writeln!(
            o,
            ",{},{:e},{},{:e},{},{},{lo},{hi}",
            h.k0,
            s.d.value(),
            s.d,
            s.rate,
            opt(s.steps),
            opt(s.k)
        );
    }
    o
}

fn plot_ext(p: &std::path::Path) -> Result<bool, String> {
    match p
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
        .as_deref()
    {
        Some("svg") => Ok(true),
        Some("png") => Ok(false),
        _ => Err(format!(
            "--plot {}: the file name must end in .svg or .png",
            p.display()
        )),
    }
}

fn plot(m: &Merged, path: &std::path::Path) -> Result<(), String> {
    if m.samples.is_empty() {
        return Err("nothing to plot: no samples".into());
    }
    let svg = plot_ext(path)?;
    let text = crate::plot_cmd::register_font();
    if !text {
        eprintln!(
            "warning: no TrueType font found (set SUBDEPTH_FONT=/path/font.ttf); the plot has no text"
        );
    }
    let size = (900u32, 700u32);
    let r = if svg {
        let root = SVGBackend::new(path, size).into_drawing_area();
        draw(root, m, text)
    } else {
        let root = BitMapBackend::new(path, size).into_drawing_area();
        draw(root, m, text)
    };
    r.map_err(|e| format!("cannot draw {}: {e}", path.display()))
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    m: &Merged,
    text: bool,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    root.fill(&WHITE).map_err(e)?;
    if m.header.axes.len() == 1 {
        draw_line(&root, m, text)?;
    } else {
        draw_heat(&root, m, text)?;
    }
    root.present().map_err(e)?;
    Ok(())
}

fn range(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    if !lo.is_finite() {
        (0.0, 1.0)
    } else if hi - lo < 1e-12 {
        (lo - 0.5, hi + 0.5)
    } else {
        (lo, hi)
    }
}

fn title(m: &Merged) -> String {
    let h = &m.header;
    format!(
        "{}: D_{}^(1/{}) [{} mode, exact at each sample]",
        h.scheme.clone().unwrap_or_else(|| "hand-typed".into()),
        h.k0,
        h.k0,
        h.mode
    )
}

fn draw_line<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    m: &Merged,
    text: bool,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    let h = &m.header;
    let axis = &h.axes[0].name;
    let xs: Vec<f64> = m.samples.iter().map(|s| s.params[axis].value()).collect();
    let (x0, x1) = range(xs.iter().copied());
    let pad = (x1 - x0) * 0.02;
    let (x0, x1) = (x0 - pad, x1 + pad);
    let mut ys: Vec<f64> = m.samples.iter().map(|s| s.rate).collect();
    for s in &m.samples {
        if let Some(b) = &s.bracket {
            ys.push(b.lower.value());
            ys.push(b.upper.value());
        }
    }
    let (y0, y1) = range(ys.into_iter());
    let ypad = (y1 - y0) * 0.08;
    let (top, bottom) = root.split_vertically(440);
    let published = h.published();
    let mins = minimisers(&m.samples);
    {
        let mut b = ChartBuilder::on(&top);
        b.margin(15);
        if text {
            b.caption(title(m), ("sans-serif", 20))
                .x_label_area_size(35)
                .y_label_area_size(60);
        }
        let mut chart = b
            .build_cartesian_2d(x0..x1, (y0 - ypad)..(y1 + ypad))
            .map_err(e)?;
        let mut mesh = chart.configure_mesh();
        if text {
            mesh.x_desc(axis.as_str()).y_desc("rate per step");
        } else {
            mesh.x_labels(0).y_labels(0);
        }
        mesh.draw().map_err(e)?;
        let pts: Vec<(f64, f64)> = xs
            .iter()
            .zip(&m.samples)
            .map(|(&x, s)| (x, s.rate))
            .collect();
        let blue = ShapeStyle::from(&BLUE).stroke_width(2);
        let s = chart
            .draw_series(LineSeries::new(pts.clone(), blue))
            .map_err(e)?;
        if text {
            s.label(format!("D_{0}^(1/{0})", h.k0))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], blue));
        }
        if pts.len() <= 400 {
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 2, BLUE.filled())))
                .map_err(e)?;
        }
        if m.samples.iter().any(|s| s.bracket.is_some()) {
            let grey = ShapeStyle::from(&RGBColor(120, 120, 120)).stroke_width(1);
            for (which, label) in [(0, "ρ bracket (lower, upper)"), (1, "")] {
                let line: Vec<(f64, f64)> = xs
                    .iter()
                    .zip(&m.samples)
                    .filter_map(|(&x, s)| {
                        s.bracket.as_ref().map(|b| {
                            (
                                x,
                                if which == 0 {
                                    b.lower.value()
                                } else {
                                    b.upper.value()
                                },
                            )
                        })
                    })
                    .collect();
                let s = chart
                    .draw_series(DashedLineSeries::new(line, 5, 3, grey))
                    .map_err(e)?;
                if text && !label.is_empty() {
                    s.label(label).legend(move |(x, y)| {
                        DashedPathElement::new(vec![(x, y), (x + 20, y)], 5, 3, grey)
                    });
                }
            }
        }
        let green = ShapeStyle::from(&RGBColor(0, 140, 60)).stroke_width(2);
        for p in &published {
            let x = p.value.value();
            if x < x0 || x > x1 {
                continue;
            }
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(x, y0 - ypad), (x, y1 + ypad)],
                    8,
                    4,
                    green,
                ))
                .map_err(e)?;
            if text {
                chart
                    .draw_series(std::iter::once(Text::new(
                        format!("{} = {} (Table {})", p.name, p.value, p.tables[0]),
                        (x, y1 + ypad * 0.5),
                        ("sans-serif", 14).into_font().color(&RGBColor(0, 110, 50)),
                    )))
                    .map_err(e)?;
            }
        }
        for &i in &mins {
            let p = (xs[i], m.samples[i].rate);
            chart
                .draw_series(std::iter::once(Circle::new(p, 6, RED.filled())))
                .map_err(e)?;
            if text {
                chart
                    .draw_series(std::iter::once(Text::new(
                        format!("least: {} = {}", axis, m.samples[i].params[axis]),
                        (p.0, p.1 - ypad * 0.6),
                        ("sans-serif", 14).into_font().color(&RED),
                    )))
                    .map_err(e)?;
            }
        }
        if text {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .position(SeriesLabelPosition::LowerRight)
                .draw()
                .map_err(e)?;
        }
    }
    let depth: Vec<(f64, f64)> = xs
        .iter()
        .zip(&m.samples)
        .filter_map(|(&x, s)| s.steps.map(|n| (x, n as f64)))
        .collect();
    let (_, dmax) = range(depth.iter().map(|p| p.1).chain(std::iter::once(0.0)));
    let mut b = ChartBuilder::on(&bottom);
    b.margin(15);
    if text {
        b.caption(
            format!("depth for β = {}, ε = {} (refinement steps)", h.beta, h.eps),
            ("sans-serif", 16),
        )
        .x_label_area_size(35)
        .y_label_area_size(60);
    }
    let mut chart = b
        .build_cartesian_2d(x0..x1, 0f64..(dmax * 1.08 + 1.0))
        .map_err(e)?;
    let mut mesh = chart.configure_mesh();
    if text {
        mesh.x_desc(axis.as_str()).y_desc("steps");
    } else {
        mesh.x_labels(0).y_labels(0);
    }
    mesh.draw().map_err(e)?;
    chart
        .draw_series(LineSeries::new(
            depth.clone(),
            ShapeStyle::from(&BLACK).stroke_width(2),
        ))
        .map_err(e)?;
    Ok(())
}

/// A blue → green → yellow colour for `t ∈ [0, 1]` (viridis-like).
fn colour(t: f64) -> RGBColor {
    let stops = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = t.clamp(0.0, 1.0) * (stops.len() - 1) as f64;
    let i = (t.floor() as usize).min(stops.len() - 2);
    let f = t - i as f64;
    let (a, b) = (stops[i], stops[i + 1]);
    let mix = |x: f64, y: f64| (x + (y - x) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

fn draw_heat<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    m: &Merged,
    text: bool,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    let h = &m.header;
    let (ax, ay) = (&h.axes[0], &h.axes[1]);
    let step = |a: &subdepth_core::sweep::Axis| {
        subdepth_core::exact::to_f64(&subdepth_core::expr::parse_value(&a.step).expect("exact"))
    };
    let (sx, sy) = (step(ax), step(ay));
    let pt = |s: &SweepSample| (s.params[&ax.name].value(), s.params[&ay.name].value());
    let (x0, x1) = range(m.samples.iter().map(|s| pt(s).0));
    let (y0, y1) = range(m.samples.iter().map(|s| pt(s).1));
    let (r0, r1) = range(m.samples.iter().map(|s| s.rate));
    let (main, side) = root.split_horizontally(760);
    let mut b = ChartBuilder::on(&main);
    b.margin(15);
    if text {
        b.caption(
            format!("{} (colour: low = dark)", title(m)),
            ("sans-serif", 18),
        )
        .x_label_area_size(40)
        .y_label_area_size(60);
    }
    let mut chart = b
        .build_cartesian_2d(
            (x0 - sx / 2.0)..(x1 + sx / 2.0),
            (y0 - sy / 2.0)..(y1 + sy / 2.0),
        )
        .map_err(e)?;
    let mut mesh = chart.configure_mesh();
    mesh.disable_mesh();
    if text {
        mesh.x_desc(ax.name.as_str()).y_desc(ay.name.as_str());
    } else {
        mesh.x_labels(0).y_labels(0);
    }
    mesh.draw().map_err(e)?;
    chart
        .draw_series(m.samples.iter().map(|s| {
            let (x, y) = pt(s);
            let t = (s.rate - r0) / (r1 - r0);
            Rectangle::new(
                [(x - sx / 2.0, y - sy / 2.0), (x + sx / 2.0, y + sy / 2.0)],
                colour(t).filled(),
            )
        }))
        .map_err(e)?;
    for p in h.published() {
        let v = p.value.value();
        let green = ShapeStyle::from(&RGBColor(0, 200, 80)).stroke_width(2);
        let line = if p.name == ax.name {
            vec![(v, y0 - sy / 2.0), (v, y1 + sy / 2.0)]
        } else {
            vec![(x0 - sx / 2.0, v), (x1 + sx / 2.0, v)]
        };
        chart
            .draw_series(DashedLineSeries::new(line, 8, 4, green))
            .map_err(e)?;
    }
    for i in minimisers(&m.samples) {
        let (x, y) = pt(&m.samples[i]);
        chart
            .draw_series(std::iter::once(Cross::new((x, y), 7, RED.stroke_width(3))))
            .map_err(e)?;
    }
    // The colour scale: a bar with its values written beside it (drawn as text, so the
    // labels do not depend on the font's measured width).
    let mut b = ChartBuilder::on(&side);
    b.margin_top(60)
        .margin_bottom(55)
        .margin_left(5)
        .margin_right(5);
    let mut scale = b.build_cartesian_2d(0f64..3.0, r0..r1).map_err(e)?;
    let n = 100;
    scale
        .draw_series((0..n).map(|i| {
            let a = r0 + (r1 - r0) * i as f64 / n as f64;
            let b = r0 + (r1 - r0) * (i + 1) as f64 / n as f64;
            Rectangle::new([(0.0, a), (1.0, b)], colour(i as f64 / n as f64).filled())
        }))
        .map_err(e)?;
    if text {
        let ticks = 5;
        scale
            .draw_series((0..=ticks).map(|i| {
                let v = r0 + (r1 - r0) * i as f64 / ticks as f64;
                Text::new(format!("{v:.4}"), (1.15, v), ("sans-serif", 13).into_font())
            }))
            .map_err(e)?;
    }
    Ok(())
}
