//! `subdepth verify`: the paper's constants against worst-case polygons refined for real.

use std::path::PathBuf;

use clap::Args;
use subdepth_core::polygon_file::{write_grid, write_polygon};
use subdepth_core::request::SchemeInfo;
use subdepth_core::verify::{
    DepthCheck, DepthCheckRow, DepthReading, ReadingMethod, Verdict, VerifyOutput, VerifyReport,
    VerifyRequest,
};
use subdepth_core::worst_case::{worst_field, worst_polygon};

use crate::args::SchemeArgs;
use crate::output::{print_json, print_scheme, rule_flags};

/// Arguments of `verify`.
#[derive(Args, Debug)]
pub(crate) struct VerifyArgs {
    #[command(flatten)]
    pub(crate) scheme: SchemeArgs,
    /// Largest k0: every k0 = 1..K is checked (default 5, as the paper).
    #[arg(long = "k0", value_name = "K", default_value_t = 5)]
    pub(crate) k0: usize,
    /// Also check the surface constants (Table 7) with rank-one fields and eq. (5).
    #[arg(long)]
    pub(crate) surface: bool,
    /// Print one JSON object: {"curve": [...], "surface": [...], ...}.
    #[arg(long)]
    pub(crate) json: bool,
    /// Write the worst-case polygon (the proof) to FILE: of the first k0 whose paper constant is
    /// not an upper bound, else of the largest k0. With --surface: the worst-case closed grid
    /// (rank-one `g_i v_j`, rows separated by blank lines) of the first k0 whose paper surface
    /// constant is not an upper bound, which attains the sound `F_k0 G_k0`.
    #[arg(long, value_name = "FILE")]
    pub(crate) emit_polygon: Option<PathBuf>,
    /// Check the depth claims for this β = ||Δf^0|| (exact: 1/10, 0.1, 1e-1).
    #[arg(long, value_name = "B", requires = "eps", allow_hyphen_values = true)]
    pub(crate) beta: Option<String>,
    /// The tolerance ε of the depth check (exact: 2.4e-11).
    #[arg(long, value_name = "E", requires = "beta", allow_hyphen_values = true)]
    pub(crate) eps: Option<String>,
    /// The depth check refines the polygon to at most N points (exact; at most 2^20). Larger
    /// values give tighter error enclosures and take longer.
    #[arg(long, value_name = "N", default_value_t = subdepth_core::verify::MAX_DEPTH_POINTS)]
    pub(crate) depth_points: usize,
}

pub(crate) fn run(a: &VerifyArgs) -> Result<(), String> {
    // The library's request does the scheme, the numbers and the checks, as for `depth`.
    let req = VerifyRequest {
        scheme: a.scheme.spec()?,
        k0: Some(a.k0),
        surface: a.surface,
        beta: a.beta.clone(),
        eps: a.eps.clone(),
        depth_points: Some(a.depth_points),
    };
    let VerifyOutput {
        scheme: info,
        report,
    } = req.run().map_err(|e| e.to_string())?;

    let mut emitted = None;
    if let (Some(path), true) = (&a.emit_polygon, a.surface) {
        let k0 = report
            .surface
            .iter()
            .find(|c| !c.comparison.paper_is_bound)
            .map_or(a.k0, |c| c.comparison.k0);
        let (s, _) = req.scheme.resolve().map_err(|e| e.to_string())?;
        let w = worst_field(&s, k0).map_err(|e| e.to_string())?;
        let g = w.grid();
        let rows: Vec<Vec<Vec<_>>> = (0..g.rows)
            .map(|i| (0..g.cols).map(|j| g.at(i, j).to_vec()).collect())
            .collect();
        let row = &report.surface[k0 - 1];
        let (j1, j2) = w.index();
        let scheme_arg = info
            .name
            .as_ref()
            .map_or_else(|| rule_flags(&info), |n| format!("--scheme {n}"));
        let comments = [
            format!(
                "worst-case closed grid for {scheme_arg}, k0 = {k0} (subdepth verify --surface): {} rows (blocks) of {} points",
                g.rows, g.cols
            ),
            "f_ij = g_i v_j: Δg = the signs of the worst class of the eq-7 d, v = that of the eq-7 f (the scheme)".into(),
            format!(
                "refined {k0} times with eq. (5), periodic in both directions: ||Δ^1 f^{k0}|| / ||Δ^1 f^0|| = {} = F_{k0} G_{k0} = {} · {} (sound); the paper's F_{k0}G_{k0} = {}",
                row.comparison.attained, row.f, row.g, row.comparison.paper
            ),
            format!("the maximum sits at the level-{k0} node ({j1}, {j2}) (row, column)"),
            format!(
                "check: subdepth refine {scheme_arg} --surface --polygon FILE --levels {k0} --closed --exact --json"
            ),
        ];
        let refs: Vec<&str> = comments.iter().map(String::as_str).collect();
        std::fs::write(path, write_grid(&rows, &refs))
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        emitted = Some((path.clone(), k0, "grid"));
    } else if let Some(path) = &a.emit_polygon {
        let k0 = report
            .curve
            .iter()
            .find(|c| !c.comparison.paper_is_bound)
            .map_or(a.k0, |c| c.comparison.k0);
        let (s, _) = req.scheme.resolve().map_err(|e| e.to_string())?;
        let w = worst_polygon(&s, k0).map_err(|e| e.to_string())?;
        let name = info.name.clone().unwrap_or_else(|| rule_flags(&info));
        let row = &report.curve[k0 - 1];
        let comments = [
            format!("worst-case closed polygon for {name}, k0 = {k0} (subdepth verify)"),
            format!(
                "its differences are the signs of residue class {} of the {k0}-fold true difference mask (eq-7 d)",
                w.differences.residue
            ),
            format!(
                "refined {k0} times with rule (1): ||Δf^{k0}|| / ||Δf^0|| = {} (sound D_{k0}); the paper's D_{k0} = {}",
                row.comparison.attained, row.comparison.paper
            ),
            format!(
                "the maximum sits at the level-{k0} difference J = {} (f_{{J+1}} - f_J)",
                w.differences.index
            ),
            format!(
                "check: subdepth refine {} --polygon FILE --levels {k0} --closed --format json",
                info.name
                    .as_ref()
                    .map_or(name.clone(), |n| format!("--scheme {n}"))
            ),
        ];
        let refs: Vec<&str> = comments.iter().map(String::as_str).collect();
        std::fs::write(path, write_polygon(&w.polygon.points, &refs))
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        emitted = Some((path.clone(), k0, "polygon"));
    }

    if a.json {
        // The same object as the library's `VerifyRequest` answers (`{"scheme", "curve", …}`).
        return print_json(&VerifyOutput {
            scheme: info,
            report,
        });
    }
    print_human(&info, &report);
    if let Some((p, k0, what)) = emitted {
        println!();
        if what == "grid" {
            println!(
                "wrote the worst-case grid of k0 = {k0} to {} (closed in both directions; refine it with --surface --closed)",
                p.display()
            );
        } else {
            println!(
                "wrote the worst-case polygon of k0 = {k0} to {} (a closed polygon; refine it with --closed)",
                p.display()
            );
        }
    }
    Ok(())
}

fn print_human(info: &SchemeInfo, r: &VerifyReport) {
    print_scheme(info);
    println!();
    println!("Curves: the worst-case closed polygon refined k0 times with rule (1), exactly");
    println!(
        "{:>4}  {:>10}  {:>10}  {:>10}  {:<8}  attained exactly",
        "k0", "paper D", "sound D", "attained", "bound?"
    );
    for c in &r.curve {
        println!(
            "{}  {}",
            comparison_cells(&c.comparison),
            c.comparison.attained
        );
    }
    let bad: Vec<_> = r
        .curve
        .iter()
        .filter(|c| !c.comparison.paper_is_bound)
        .collect();
    if bad.is_empty() {
        println!(
            "Every paper-mode D_k0 for k0 <= {} is at least the ratio a real polygon attains.",
            r.curve.len()
        );
    } else {
        let ks: Vec<String> = bad
            .iter()
            .map(|c| format!("D_{}", c.comparison.k0))
            .collect();
        println!(
            "Not upper bounds: the paper's {} (use --emit-polygon FILE for the proof).",
            ks.join(", ")
        );
        for c in bad {
            println!("  {}", c.statement());
        }
    }
    if !r.surface.is_empty() {
        println!();
        println!("Surfaces: the rank-one field g_i v_j refined k0 times with eq. (5), exactly");
        println!(
            "{:>4}  {:>10}  {:>10}  {:>10}  {:<8}  {:<8}  attained exactly",
            "k0", "paper FG", "sound F·G", "attained", "bound?", "method"
        );
        for c in &r.surface {
            println!(
                "{}  {:<8}  {}",
                comparison_cells(&c.comparison),
                c.method,
                c.comparison.attained
            );
        }
        let bad: Vec<_> = r
            .surface
            .iter()
            .filter(|c| !c.comparison.paper_is_bound)
            .collect();
        if bad.is_empty() {
            println!("Every paper-mode surface constant checked is at least the attained ratio.");
        } else {
            for c in bad {
                println!("  {}", c.statement());
            }
        }
    }
    if let Some(d) = &r.depth {
        println!();
        print_depth(d);
    }
}

fn reading(r: &Option<DepthReading>) -> String {
    match r {
        None => "-".into(),
        Some(r) => {
            let range = match (&r.error_lower, &r.error_upper) {
                (Some(l), Some(u)) => format!(" error in [{:.3e}, {:.3e}]", l.value(), u.value()),
                (None, Some(u)) => format!(" error <= {:.3e}", u.value()),
                (Some(l), None) => format!(" error >= {:.3e}", l.value()),
                _ => String::new(),
            };
            let how = match (r.method, &r.note) {
                (ReadingMethod::Windows, _) => " (windows: lower bound only)".to_string(),
                (_, Some(n)) if r.verdict == Verdict::NotMeasured => format!(" ({n})"),
                _ => String::new(),
            };
            format!("{} steps: {}{range}{how}", r.steps, r.verdict)
        }
    }
}

/// The rows of a depth check, with why a row has no paper or no sound depth.
fn print_rows(rows: &[DepthCheckRow], no_paper: &str, no_sound: &str) {
    for row in rows {
        println!("  k0 = {}:", row.k0);
        match row.paper_depth {
            Some(k) => {
                println!("    paper depth k = {k}");
                println!("      read as steps:  {}", reading(&row.paper_as_steps));
                println!("      read as blocks: {}", reading(&row.paper_as_blocks));
            }
            None => println!("    paper depth: none ({no_paper})"),
        }
        match row.sound_depth {
            Some(k) => println!("    sound depth {k}: {}", reading(&row.sound)),
            None => println!("    sound depth: none ({no_sound})"),
        }
    }
}

fn print_depth(d: &DepthCheck) {
    println!(
        "Depth claims (Theorem 3) for beta = {} and eps = {} (gamma = {}), measured on the worst-case polygon with ||Δf^0|| = beta:",
        d.beta, d.eps, d.gamma
    );
    print_rows(&d.rows, "paper D_k0 >= 1", "sound D_k0 >= 1");
    if !d.surface.is_empty() {
        println!(
            "Surface depth claims (Theorem 6, beta1 = beta2 = beta3 = beta), measured on the rank-one worst-case field with largest difference beta:"
        );
        print_rows(
            &d.surface,
            "paper FG_k0 >= 1",
            "sound F_i G_i >= 1 for i <= k0",
        );
    }
    println!(
        "  refuted = the polygon's distance to its limit provably exceeds eps; holds = provably within eps;"
    );
    println!(
        "  inconclusive = neither; a polygon too large for --depth-points points is refined exactly in windows, which gives a lower bound only;"
    );
    println!("  not measured = no reading (the reason is given).");
}

/// The columns every row of the constant check starts with: `k0`, the paper's and the sound
/// constant, the attained ratio (decimals) and whether the paper's number can be a bound.
fn comparison_cells(c: &subdepth_core::verify::Comparison) -> String {
    format!(
        "{:>4}  {:>10.5}  {:>10.5}  {:>10.5}  {:<8}",
        c.k0,
        c.paper.value(),
        c.sound.value(),
        c.attained.value(),
        if c.paper_is_bound { "yes" } else { "NO" }
    )
}
