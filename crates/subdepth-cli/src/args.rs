//! Command-line arguments (clap), shared by every subcommand.

use clap::{Args, Parser, Subcommand, ValueEnum};
use subdepth_core::Mode;
use subdepth_core::presets::parse_param_arg;
use subdepth_core::request::{ParamValue, SchemeSpec};

/// Exact subdivision depth of binary subdivision schemes (Shahzad et al., Symmetry 2020).
#[derive(Parser, Debug)]
#[command(name = "subdepth", version, about, long_about = None)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Command,
    /// Threads for the residue-class walks (default: every core, or `RAYON_NUM_THREADS` /
    /// `SUBDEPTH_THREADS` when set). Results are the same for every count.
    #[arg(long, global = true, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub(crate) threads: Option<u32>,
}

#[derive(Subcommand, Debug)]
pub(crate) enum Command {
    /// List the preset schemes, their rules and equations.
    Schemes(SchemesArgs),
    /// The constants `D_k0` (eq. 15) and `F_k0`, `G_k0` (eqs. 21-22) for k0 = 1..K.
    Constants(ConstantsArgs),
    /// Error bounds and subdivision depth (Theorems 1-6) for tolerances ε.
    Depth(crate::depth_cmd::DepthArgs),
    /// Re-derive the paper's Tables 1-12 (published vs recomputed).
    Reproduce(crate::reproduce_cmd::ReproduceArgs),
    /// Plot depth against ε (log axis), one line per k0, sound solid and paper dashed.
    Plot(crate::plot_cmd::PlotArgs),
    /// Check the paper's constants against worst-case polygons refined for real.
    Verify(crate::verify_cmd::VerifyArgs),
    /// Refine a polygon from a file with rule (1); points per level as csv, json or svg.
    Refine(crate::refine_cmd::RefineArgs),
    /// The derivation of `D_k0`, γ and the depth step by step (eqs. 3-15, Theorems 1-3): text, LaTeX or JSON.
    Explain(crate::explain_cmd::ExplainArgs),
    /// `D_k0`, its rate and the depth against one or two parameters, exact at each sample (sharded, plotted).
    Sweep(crate::sweep_cmd::SweepArgs),
}

/// Arguments of `schemes`.
#[derive(Args, Debug)]
pub(crate) struct SchemesArgs {
    /// Print JSON instead of text.
    #[arg(long)]
    pub(crate) json: bool,
}

/// Which scheme: a preset, two hand-typed binary rules, or m hand-typed rules of any arity.
#[derive(Args, Debug, Clone)]
pub(crate) struct SchemeArgs {
    /// A preset name (see `subdepth schemes`).
    #[arg(long, conflicts_with_all = ["a0", "a1", "rules"], required_unless_present_any = ["a0", "a1", "rules"])]
    pub(crate) scheme: Option<String>,
    /// The m rules a0; a1; …; a_{m-1} of a scheme of any arity m ≥ 2, semicolons between the
    /// rules and commas inside ("1, 0; 2/3, 1/3; 1/3, 2/3": the ternary 2-point scheme).
    #[arg(long, conflicts_with_all = ["a0", "a1"], allow_hyphen_values = true, value_name = "A0; A1; ...")]
    pub(crate) rules: Option<String>,
    /// A parameter value, name=VALUE (exact expression), repeatable.
    #[arg(long = "param", value_name = "NAME=VALUE")]
    pub(crate) params: Vec<String>,
    /// The even rule a0 as comma-separated exact expressions ("3/4, 1/4").
    #[arg(long, requires = "a1", allow_hyphen_values = true)]
    pub(crate) a0: Option<String>,
    /// The odd rule a1 as comma-separated exact expressions ("1/4, 3/4").
    #[arg(long, requires = "a0", allow_hyphen_values = true)]
    pub(crate) a1: Option<String>,
    /// Pad the shorter hand-typed rule with zeros.
    #[arg(long)]
    pub(crate) pad: bool,
}

impl SchemeArgs {
    /// The request-level scheme spec.
    pub(crate) fn spec(&self) -> Result<SchemeSpec, String> {
        let mut params = std::collections::BTreeMap::new();
        for p in &self.params {
            let (n, v) = parse_param_arg(p).map_err(|e| e.to_string())?;
            params.insert(n, ParamValue::Text(v));
        }
        let split = |s: &Option<String>| s.as_deref().map(subdepth_core::expr::split_list);
        Ok(SchemeSpec {
            scheme: self.scheme.clone(),
            params,
            a0: split(&self.a0),
            a1: split(&self.a1),
            rules: self
                .rules
                .as_deref()
                .map(subdepth_core::scheme::split_rules),
            pad: self.pad,
            ..Default::default()
        })
    }
}

/// The mode flag.
#[derive(ValueEnum, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) enum ModeArg {
    /// The mathematically valid bound (default).
    #[default]
    Sound,
    /// The paper's numbers as published.
    Paper,
}

impl From<ModeArg> for Mode {
    fn from(m: ModeArg) -> Mode {
        match m {
            ModeArg::Sound => Mode::Sound,
            ModeArg::Paper => Mode::Paper,
        }
    }
}

/// Arguments of `constants`.
#[derive(Args, Debug)]
pub(crate) struct ConstantsArgs {
    #[command(flatten)]
    pub(crate) scheme: SchemeArgs,
    /// Largest k0 (default 5, as the paper).
    #[arg(long = "k0", value_name = "K", default_value_t = 5)]
    pub(crate) k0: usize,
    /// sound (default) or paper.
    #[arg(long, value_enum, default_value_t = ModeArg::Sound)]
    pub(crate) mode: ModeArg,
    /// Which constants: curves (`D_k0`), surfaces (F, G, FG) or both (default). A curve-only walk
    /// takes about half the time; the other table is then empty.
    #[arg(long, value_enum, default_value_t = WhichArg::Both)]
    pub(crate) which: WhichArg,
    /// Print one JSON object.
    #[arg(long)]
    pub(crate) json: bool,
}

/// `--which curve|surface|both` of `constants`.
#[derive(ValueEnum, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) enum WhichArg {
    /// `D_k0` only (Lemma 1).
    Curve,
    /// F, G, FG only (Lemma 2).
    Surface,
    /// Both (the default).
    #[default]
    Both,
}

impl From<WhichArg> for subdepth_core::constants::Which {
    fn from(w: WhichArg) -> Self {
        use subdepth_core::constants::Which;
        match w {
            WhichArg::Curve => Which::Curve,
            WhichArg::Surface => Which::Surface,
            WhichArg::Both => Which::Both,
        }
    }
}

/// `--closed [rows|cols|both|none]`: which wrap-around edges a polygon or grid has. A bare
/// `--closed` is `both` (a closed curve; a grid closed in both directions). In a grid file,
/// row i is the i-th block of points: `rows` closes every row (each block is a closed curve),
/// `cols` closes every column (the last block joins the first).
#[derive(ValueEnum, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) enum ClosedArg {
    /// Open (the default without --closed).
    #[default]
    None,
    /// Every row (block of the file) is closed: its last point joins its first.
    Rows,
    /// Every column is closed: the last block joins the first.
    Cols,
    /// Closed in both directions (a torus); for a curve: closed.
    Both,
}

impl From<ClosedArg> for subdepth_core::refine::Closure {
    fn from(c: ClosedArg) -> Self {
        use subdepth_core::refine::Closure;
        match c {
            ClosedArg::None => Closure::None,
            ClosedArg::Rows => Closure::Rows,
            ClosedArg::Cols => Closure::Cols,
            ClosedArg::Both => Closure::Both,
        }
    }
}
