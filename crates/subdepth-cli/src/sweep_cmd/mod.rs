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
    #[arg(long, conflicts_with_all = ["a0", "a1", "rules", "merge"])]
    pub(crate) scheme: Option<String>,
    /// The m rules a0; a1; …; a_{m-1} of a scheme of any arity m ≥ 2 (semicolons between the
    /// rules, commas inside), exact expressions in the parameters.
    #[arg(
        long,
        conflicts_with_all = ["a0", "a1", "merge"],
        allow_hyphen_values = true,
        value_name = "A0; A1; ..."
    )]
    pub(crate) rules: Option<String>,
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
        rules: a.rules.clone(),
        pad: a.pad,
    }
    .spec()?;
    if spec.scheme.is_none() && spec.a0.is_none() && spec.rules.is_none() {
        return Err(
            "no scheme: give --scheme NAME, --a0/--a1 or --rules (or --merge FILES)".into(),
        );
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

mod plot;
mod report;

use plot::{plot, plot_ext};
use report::{csv, json, text};
