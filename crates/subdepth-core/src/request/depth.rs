//! The depth request and report: the JSON shared by `subdepth depth --json` and the web page.
//!
//! A request (every field optional except the scheme and `eps`):
//!
//! ```json
//! {"scheme": "chaikin", "beta": "0.097", "eps": ["0.0008", "2.4e-11"],
//!  "k0": 5, "mode": "paper", "surface": false, "rounding": "nearest"}
//! ```
//!
//! `beta` may be replaced by `polygon`: a curve as points `[["0","0"],["1","0"],…]`, a surface as
//! a grid `[[["0","0","0"],…],…]`, or the text of a polygon file (see [`crate::polygon_file`]); and
//! `norm` is `"max"` (default) or `"euclidean"`. For a surface, `beta` sets `β1 = β2 = β3`, or
//! `betas: ["b1","b2","b3"]` gives them separately.
//!
//! `closed` ([`Closure`]) says which wrap-around edges β measures: `true` or `"both"` (a closed
//! curve, `p_0 − p_{n−1}`; a grid closed in both directions), `false` or `"none"` (default), and
//! for grids `"rows"` (every row, i.e. every block of the file or inner list of `polygon`, is
//! closed: `p_{i,0} − p_{i,n−1}`) or `"cols"` (every column is closed: the last row joins the
//! first, `p_{0,j} − p_{m−1,j}`). It only applies to a `polygon`: with `beta`/`betas` given,
//! or `"rows"`/`"cols"` on a curve, the request is refused rather than the flag ignored.
//!
//! The sound bound holds for every closure: eq. (5) is the same local rule on a periodic
//! direction (indices mod the period), the difference fields `Δ^1`, `Δ^2` of a periodic grid
//! still evolve by `S_b ⊗ S_a` and `S_a ⊗ S_b` (their norms on periodic sequences are at most
//! the norms on all bounded sequences, `F_k G_k`), and the step identity of
//! [`crate::bounds::sound_surface_factor`] is local; what changes is that `β1`, `β2` must
//! include the wrap-around differences, as [`crate::beta::grid_betas`] does here.
//!
//! The report:
//!
//! ```json
//! {"mode": "paper", "gamma": {"exact": "1/4", "value": 0.25}, "beta": {…},
//!  "rows": [{"k0": 1, "constant": {…}, "depths": [{"eps": "0.0008", "k": 6, "steps": 6}]}]}
//! ```
//!
//! `steps` is the number of refinement steps: `k · k0` in paper mode (where `k` counts blocks of
//! `k0` steps, Theorem 3/6), `k` in sound mode. `k` and `steps` are `null` where no depth exists
//! (the row's constants never drop below 1).
//!
//! # Paper-mode cells checked on real inputs
//!
//! Paper-mode depths are often not bounds (Theorem 2 itself fails, not only its rounding). With
//! `"check": true` (the CLI's `depth` sets it), every paper-mode cell that can be checked gets
//! a `check` object ([`CellCheck`]): its `steps` are measured, exactly, on
//! the given polygon (curves, if one was given) and on the worst-case input of its row
//! ([`crate::worst_case`]: the polygon scaled to `‖Δf^0‖ = β`, or the rank-one field scaled to
//! `β1, β2, β3`), refined up to 10 levels past the depth with at most 2^12 points, with the
//! rigorous enclosure of `‖F^∞ − F^n‖∞` of [`crate::measure::limit_interval`]. The verdict is
//! `"not a bound"` when some input's error provably exceeds ε (with `proof`: how to get the
//! refuting input) or `"holds on the worst case"` when the worst-case input's error is provably
//! within ε; cells that cannot be decided have no `check`. Sound-mode cells never have one
//! (they are theorems).
//!
//! ```
//! use subdepth_core::request::DepthRequest;
//! let req: DepthRequest = serde_json::from_str(
//!     r#"{"scheme": "chaikin", "beta": "0.097", "eps": ["0.0008"], "k0": 2, "mode": "paper"}"#,
//! ).unwrap();
//! let report = req.run().unwrap();
//! assert_eq!(report.rows[0].depths[0].k, Some(6));
//! assert_eq!(report.rows[1].depths[0].steps, Some(2 * report.rows[1].depths[0].k.unwrap()));
//! let json = serde_json::to_value(&report).unwrap();
//! assert_eq!(json["gamma"]["exact"], "1/4");
//! ```

mod beta;
mod check;
mod report;

pub use report::{CellCheck, DepthCell, DepthReport, KCounts, ReportRow, Verdict};

use num_rational::BigRational;

use crate::beta::Norm;
use crate::constants::{Constants, ConstantsJob, Mode, Which, check_k0_for};
use crate::depth::{
    Betas, DepthError, DepthSettings, Geometry, Rounding, TableCell, depth_table_from,
};
use crate::exact::Exact;
use crate::expr::format_exact;
use crate::job::{Job, JobStatus};
use crate::refine::Closure;
use crate::request::{DEFAULT_K0, RequestError, SchemeInfo, SchemeSpec, parse_num};
use check::{Checker, PaperCheck};

/// A control polygon given inline.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(untagged))]
pub enum PolygonInput {
    /// The text of a polygon file.
    Text(String),
    /// A curve: points, each a list of coordinates (exact expressions).
    Curve(Vec<Vec<String>>),
    /// A surface: rows of points.
    Grid(Vec<Vec<Vec<String>>>),
}

/// A depth request (the CLI's `depth`).
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default))]
pub struct DepthRequest {
    /// The scheme.
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub scheme: SchemeSpec,
    /// β given directly (for a surface: β1 = β2 = β3 = β).
    pub beta: Option<String>,
    /// `[β1, β2, β3]` of a surface, given directly.
    pub betas: Option<Vec<String>>,
    /// The control polygon or grid to measure β from.
    pub polygon: Option<PolygonInput>,
    /// Which wrap-around edges β measures (module docs): `true`/`"both"`, `false`/`"none"`,
    /// `"rows"`, `"cols"`.
    pub closed: Closure,
    /// The norm on `R^N` (default max).
    pub norm: Option<Norm>,
    /// The tolerances ε (exact expressions, each `> 0`).
    pub eps: Vec<String>,
    /// Largest k0 (default 5): rows `k0 = 1..=K`.
    pub k0: Option<usize>,
    /// sound (default) or paper.
    pub mode: Option<Mode>,
    /// Surfaces (Theorems 4-6) instead of curves (Theorems 1-3).
    pub surface: bool,
    /// Paper mode's rounding (default nearest).
    pub rounding: Option<Rounding>,
    /// Paper mode: check each cell on real inputs (module docs); default off (it refines
    /// polygons exactly, which takes a moment).
    pub check: Option<bool>,
}

impl DepthRequest {
    /// Validates the request and prepares the constants walk ([`DepthJob`]).
    pub fn start(&self) -> Result<DepthJob, RequestError> {
        let setup = self.setup()?;
        let which = match setup.geometry {
            Geometry::Curve => Which::Curve,
            Geometry::Surface => Which::Surface,
        };
        let job = ConstantsJob::new(&setup.scheme, setup.mode, setup.k0, which)?;
        Ok(DepthJob {
            walk: Walk::Running(Box::new(job)),
            setup,
        })
    }

    /// Validates the request and takes its constants from `constants`, computed elsewhere (for
    /// instance merged from several workers): a [`DepthJob`] whose walk is already done, so
    /// [`Job::finish`] only builds the depth tables (Theorems 3 and 6).
    ///
    /// The constants must be of the request's mode and cover its rows: the curve constants
    /// `D_1..D_{k0}` (eq. 15) for a curve request, the surface constants (eqs. 21-22) for a
    /// surface one; levels beyond the request's `k0` are ignored. Otherwise the error
    /// ([`RequestError::Mismatch`]) names what does not fit.
    ///
    /// ```
    /// use subdepth_core::constants::{ConstantsJob, Which};
    /// use subdepth_core::request::DepthRequest;
    /// use subdepth_core::{Job, Mode, Scheme};
    /// let req: DepthRequest = serde_json::from_str(
    ///     r#"{"scheme": "chaikin", "beta": "0.097", "eps": ["0.0008"], "k0": 3}"#).unwrap();
    /// let c = ConstantsJob::new(&Scheme::preset("chaikin")?, Mode::Sound, 4, Which::Both)?.finish();
    /// assert_eq!(req.start_with(c)?.finish()?, req.run()?);
    /// let paper = ConstantsJob::new(&Scheme::preset("chaikin")?, Mode::Paper, 4, Which::Both)?;
    /// let err = req.start_with(paper.finish()).unwrap_err();
    /// assert!(err.to_string().contains("paper"));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn start_with(&self, constants: Constants) -> Result<DepthJob, RequestError> {
        let setup = self.setup()?;
        let mismatch = |m| Err(RequestError::Mismatch(m));
        if constants.mode != setup.mode {
            return mismatch(ConstantsMismatch::Mode {
                request: setup.mode,
                constants: constants.mode,
            });
        }
        let have = match setup.geometry {
            Geometry::Curve => constants.curve.len(),
            Geometry::Surface => constants.surface.len(),
        };
        if have < setup.k0 {
            return mismatch(ConstantsMismatch::Levels {
                geometry: setup.geometry,
                k0: setup.k0,
                have,
            });
        }
        let mut constants = constants;
        constants.curve.truncate(setup.k0);
        constants.surface.truncate(setup.k0);
        Ok(DepthJob {
            walk: Walk::Done(constants),
            setup,
        })
    }

    /// Everything of a [`DepthJob`] but the walk, validated.
    fn setup(&self) -> Result<Setup, RequestError> {
        let (scheme, info) = self.scheme.resolve()?;
        let mode = self.mode.unwrap_or_default();
        let k0 = self.k0.unwrap_or(DEFAULT_K0);
        check_k0_for(k0, scheme.arity())?;
        let geometry = if self.surface {
            Geometry::Surface
        } else {
            Geometry::Curve
        };
        if mode == Mode::Paper && scheme.arity() > 2 {
            return Err(crate::depth::DepthError::PaperArity {
                arity: scheme.arity(),
                geometry,
            }
            .into());
        }
        if self.eps.is_empty() {
            return Err(RequestError::NoEps);
        }
        let mut eps = Vec::new();
        for e in &self.eps {
            let v = parse_num("eps", e)?;
            if !num_traits::Signed::is_positive(&v) {
                return Err(RequestError::NonPositiveEps(e.trim().to_string()));
            }
            eps.push((e.trim().to_string(), v));
        }
        let betas = self.betas()?;
        let check = mode == Mode::Paper && self.check.unwrap_or(false);
        let user_curve = if check && !self.surface {
            self.curve_polygon()?
        } else {
            None
        };
        Ok(Setup {
            scheme,
            info,
            closed: self.closed,
            mode,
            k0,
            geometry,
            eps,
            betas,
            rounding: self.rounding.unwrap_or_default(),
            check: check.then_some(PaperCheck { user_curve }),
        })
    }

    /// Computes the report to the end.
    pub fn run(&self) -> Result<DepthReport, RequestError> {
        self.start()?.finish()
    }
}

/// A depth computation in progress: the constants walk, then the depth tables.
pub struct DepthJob {
    walk: Walk,
    setup: Setup,
}

/// The constants of a [`DepthJob`]: still to walk, or given ([`DepthRequest::start_with`]).
enum Walk {
    Running(Box<ConstantsJob>),
    Done(Constants),
}

/// A validated depth request: everything the report needs besides the constants.
struct Setup {
    scheme: crate::scheme::Scheme,
    info: SchemeInfo,
    closed: Closure,
    mode: Mode,
    k0: usize,
    geometry: Geometry,
    eps: Vec<(String, BigRational)>,
    betas: Betas,
    rounding: Rounding,
    check: Option<PaperCheck>,
}

/// Why constants computed elsewhere do not fit a depth request
/// ([`DepthRequest::start_with`]).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ConstantsMismatch {
    /// The constants were computed in another mode.
    #[error(
        "the constants given are {constants}-mode numbers, but the request asks for {request} mode"
    )]
    Mode {
        /// The request's mode.
        request: Mode,
        /// The constants' mode.
        constants: Mode,
    },
    /// The constants cover fewer levels than the request's rows (none: not computed for
    /// this geometry).
    #[error(
        "the request needs the {geometry} constants of k0 = 1..={k0}, but the constants given have {have} {geometry} levels"
    )]
    Levels {
        /// Curve or surface, as the request asks.
        geometry: Geometry,
        /// The request's largest k0.
        k0: usize,
        /// How many levels of that geometry the constants have.
        have: usize,
    },
}

impl std::fmt::Debug for DepthJob {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DepthJob")
            .field("scheme", &self.setup.info)
            .field("mode", &self.setup.mode)
            .field("k0", &self.setup.k0)
            .field("geometry", &self.setup.geometry)
            .field("walk_given", &matches!(self.walk, Walk::Done(_)))
            .field("progress", &self.progress())
            .finish_non_exhaustive()
    }
}

impl Job for DepthJob {
    type Output = Result<DepthReport, RequestError>;

    /// Advances the constants walk by at most `budget` class nodes (done at once when the
    /// constants were given).
    fn step(&mut self, budget: u64) -> JobStatus {
        match &mut self.walk {
            Walk::Running(job) => job.step(budget),
            Walk::Done(_) => JobStatus::Done,
        }
    }

    fn progress(&self) -> f64 {
        match &self.walk {
            Walk::Running(job) => job.progress(),
            Walk::Done(_) => 1.0,
        }
    }

    /// The report: the rest of the constants walk, then the depth tables.
    fn finish(self) -> Result<DepthReport, RequestError> {
        let c = match self.walk {
            Walk::Running(job) => job.finish(),
            Walk::Done(c) => c,
        };
        build_report(&self.setup, &c)
    }
}

/// The report of a validated request from its constants: the typed table
/// ([`depth_table_from`]) in the JSON's strings, with the paper-mode cell checks.
fn build_report(setup: &Setup, c: &Constants) -> Result<DepthReport, RequestError> {
    let settings = DepthSettings {
        k0: setup.k0,
        eps: setup.eps.iter().map(|(_, v)| v.clone()).collect(),
        betas: setup.betas.clone(),
        rounding: setup.rounding,
    };
    let table = depth_table_from(&setup.scheme, c, &settings)?;
    let checker = setup.check.as_ref().map(|pc| Checker {
        scheme: &setup.scheme,
        info: &setup.info,
        user_curve: pc.user_curve.as_ref(),
        betas: &setup.betas,
    });
    let rows = table
        .rows
        .iter()
        .map(|row| ReportRow {
            k0: row.k0,
            constant: row.constant.clone(),
            contractive: row.contractive,
            depths: row
                .cells
                .iter()
                .zip(&setup.eps)
                .map(|(cell, (text, v))| DepthCell {
                    eps: text.clone(),
                    k: cell.k(),
                    steps: cell.steps(),
                    reason: (*cell == TableCell::TooDeep)
                        .then(|| DepthError::TooDeep(format_exact(v)).to_string()),
                    check: match (&checker, cell.steps()) {
                        (Some(ch), Some(n)) => ch.cell(row.k0, n, text, v),
                        _ => None,
                    },
                })
                .collect(),
        })
        .collect();
    let surface = table.geometry() == Geometry::Surface;
    Ok(DepthReport {
        mode: table.mode,
        rounding: table.rounding,
        surface,
        closed: setup.closed,
        scheme: setup.info.clone(),
        k_counts: KCounts::of(table.mode),
        gamma: table.gamma,
        beta: Exact(table.betas.max().clone()),
        betas: surface.then(|| table.betas.as_slice().iter().cloned().map(Exact).collect()),
        prefactor: table.prefactor,
        rows,
    })
}
