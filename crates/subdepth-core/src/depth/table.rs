//! The typed depth table: rows `k0 = 1..=K`, one cell per ε, in either mode (Theorems 3 and 6
//! as printed, or the sound depth), from a scheme and [`DepthSettings`].

use num_rational::BigRational;
use num_traits::{One, Signed};

use super::{DepthError, Rounding, SoundTail, paper_depth};
use crate::bounds::{SurfaceCoefficients, gamma, sound_surface_factor};
use crate::constants::{Constants, ConstantsJob, Mode, Which, check_k0_for};
use crate::exact::Exact;
use crate::expr::format_exact;
use crate::job::Job;
use crate::scheme::Scheme;

pub use crate::geometry::Geometry;

/// The initial differences: a curve's β (Theorem 1) or a surface's `[β1, β2, β3]` (Theorem 4).
/// The variant says the geometry.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Betas {
    /// Theorem 1's `β = ‖Δf^0‖∞`.
    Curve(BigRational),
    /// Theorem 4's `β1, β2, β3`.
    Surface([BigRational; 3]),
}

impl Betas {
    /// Curve or surface.
    pub fn geometry(&self) -> Geometry {
        match self {
            Betas::Curve(_) => Geometry::Curve,
            Betas::Surface(_) => Geometry::Surface,
        }
    }

    /// `β` (curves) or `max(β1, β2, β3)` (surfaces).
    pub fn max(&self) -> &BigRational {
        match self {
            Betas::Curve(b) => b,
            Betas::Surface(bs) => bs.iter().max().expect("three"),
        }
    }

    /// The values, one for a curve, three for a surface.
    pub fn as_slice(&self) -> &[BigRational] {
        match self {
            Betas::Curve(b) => std::slice::from_ref(b),
            Betas::Surface(bs) => bs,
        }
    }
}

/// `{"curve": {"exact": …, "value": …}}` or `{"surface": [{…}, {…}, {…}]}`.
#[cfg(feature = "serde")]
impl serde::Serialize for Betas {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Betas::Curve(b) => s.serialize_newtype_variant("Betas", 0, "curve", &Exact(b.clone())),
            Betas::Surface(bs) => {
                let v = bs.clone().map(Exact);
                s.serialize_newtype_variant("Betas", 1, "surface", &v)
            }
        }
    }
}

/// What a depth table is asked for: its rows, its tolerances, the initial differences and
/// paper mode's rounding. The geometry is the variant of [`Betas`]; β is given (measure it from
/// a polygon with [`crate::beta::curve_beta`] or [`crate::beta::grid_betas`], whose
/// [`Closure`](crate::refine::Closure) says which wrap-around edges count).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DepthSettings {
    /// The largest k0: rows `k0 = 1..=K`.
    pub k0: usize,
    /// The tolerances ε, each `> 0`: one column each.
    pub eps: Vec<BigRational>,
    /// β (curve) or β1, β2, β3 (surface), each `≥ 0`.
    pub betas: Betas,
    /// How paper mode rounds Theorem 3/6's logarithm (ignored in sound mode).
    pub rounding: Rounding,
}

impl DepthSettings {
    /// A curve table: rows `1..=k0`, columns `eps`, with β; nearest rounding.
    pub fn curve(k0: usize, beta: BigRational, eps: Vec<BigRational>) -> Self {
        DepthSettings {
            k0,
            eps,
            betas: Betas::Curve(beta),
            rounding: Rounding::default(),
        }
    }

    /// A surface table: rows `1..=k0`, columns `eps`, with `[β1, β2, β3]`; nearest rounding.
    pub fn surface(k0: usize, betas: [BigRational; 3], eps: Vec<BigRational>) -> Self {
        DepthSettings {
            k0,
            eps,
            betas: Betas::Surface(betas),
            rounding: Rounding::default(),
        }
    }

    /// The same settings with paper mode's rounding `rounding`.
    pub fn with_rounding(mut self, rounding: Rounding) -> Self {
        self.rounding = rounding;
        self
    }
}

/// One cell of a [`DepthTable`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TableCell {
    /// A depth: `k` in the mode's unit (paper: blocks of `k0` steps, Theorem 3/6; sound:
    /// refinement steps), and `steps` refinement steps (`k · k0` in paper mode, `k` in sound).
    Depth {
        /// The mode's count.
        k: u64,
        /// Refinement steps.
        steps: u64,
    },
    /// No depth: the row's constants never drop below 1.
    NoDepth,
    /// The depth exceeds [`MAX_STEPS`](super::MAX_STEPS); no number is given.
    TooDeep,
}

impl TableCell {
    /// `k`, if there is a depth.
    pub fn k(&self) -> Option<u64> {
        match self {
            TableCell::Depth { k, .. } => Some(*k),
            _ => None,
        }
    }

    /// The refinement steps, if there is a depth.
    pub fn steps(&self) -> Option<u64> {
        match self {
            TableCell::Depth { steps, .. } => Some(*steps),
            _ => None,
        }
    }
}

/// One row `k0` of a [`DepthTable`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TableRow {
    /// Number of convolutions.
    pub k0: usize,
    /// The row's constant: `D_{k0}` (curves) or the mode's `F_{k0}G_{k0}` (surfaces).
    pub constant: Exact,
    /// Whether a depth exists in this row (paper: constant < 1; sound: some `D_i < 1`, `i ≤ k0`).
    pub contractive: bool,
    /// One cell per ε, in the order of [`DepthSettings::eps`] (0-based).
    pub cells: Vec<TableCell>,
}

/// Theorem 3/6 (paper mode) or the sound depth (module docs of [`crate::depth`]) for rows
/// `k0 = 1..=K` and each ε, with the numbers it was computed from. Rows are 1-based through
/// [`row`](Self::row), [`d`](Self::d) and [`steps`](Self::steps); the field
/// [`rows`](Self::rows) is the 0-based slice (`rows[k0 − 1]`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DepthTable {
    /// The mode of every number here.
    pub mode: Mode,
    /// Paper mode's rounding (`None` in sound mode).
    pub rounding: Option<Rounding>,
    /// γ of Theorem 1.
    pub gamma: Exact,
    /// β or β1, β2, β3, as given.
    pub betas: Betas,
    /// The factor in front of the constants: `γβ` (curves), `ψ = ηβ1 + τβ2 + ξβ3` (paper
    /// surfaces) or the sound surface factor ([`crate::bounds::sound_surface_factor`]).
    pub prefactor: Exact,
    /// The tolerances, one per column.
    pub eps: Vec<BigRational>,
    /// Rows `k0 = 1..=K`, 0-based: `rows[k0 − 1]`.
    pub rows: Vec<TableRow>,
}

impl DepthTable {
    /// Curve or surface.
    pub fn geometry(&self) -> Geometry {
        self.betas.geometry()
    }

    /// Row `k0` (1-based), if the table has it.
    pub fn row(&self, k0: usize) -> Option<&TableRow> {
        k0.checked_sub(1).and_then(|i| self.rows.get(i))
    }

    /// The constant of row `k0` (1-based): `D_{k0}` or the surface constant.
    pub fn d(&self, k0: usize) -> Option<&Exact> {
        self.row(k0).map(|r| &r.constant)
    }

    /// The refinement steps of row `k0` (1-based) for the `e`-th ε (0-based), if there is a
    /// depth.
    pub fn steps(&self, k0: usize, e: usize) -> Option<u64> {
        self.row(k0)?.cells.get(e)?.steps()
    }
}

/// The depth table of `scheme` in `mode`: walks the constants (eqs. 8-22) for `k0 = 1..=K`, then
/// applies Theorem 3/6 (paper) or the sound bound (sound) to every ε.
///
/// ```
/// use subdepth_core::{BigRational, DepthSettings, Mode, Scheme, TableCell, depth_table};
/// let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
/// let dlm3 = Scheme::preset("dlm3")?;
/// let settings = DepthSettings::curve(5, q(1, 30), vec![q(1, 1000)]);
/// let table = depth_table(&dlm3, Mode::Sound, &settings)?;
/// assert_eq!(table.d(1).unwrap().to_string(), "3/2"); // D_1 ≥ 1: no depth from k0 = 1 …
/// assert_eq!(table.row(1).unwrap().cells[0], TableCell::NoDepth);
/// assert!(table.steps(5, 0).is_some()); // … but D_3 < 1: a guaranteed depth by k0 = 5
/// let paper = depth_table(&dlm3, Mode::Paper, &settings)?;
/// let cell = paper.row(4).unwrap().cells[0];
/// assert_eq!(cell.steps(), cell.k().map(|k| 4 * k)); // paper mode counts blocks of k0 steps
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn depth_table(
    scheme: &Scheme,
    mode: Mode,
    settings: &DepthSettings,
) -> Result<DepthTable, DepthError> {
    check_k0_for(settings.k0, scheme.arity())?;
    check_paper_arity(scheme, mode, settings.betas.geometry())?;
    let which = match settings.betas.geometry() {
        Geometry::Curve => Which::Curve,
        Geometry::Surface => Which::Surface,
    };
    let constants = ConstantsJob::new(scheme, mode, settings.k0, which)?.finish();
    depth_table_from(scheme, &constants, settings)
}

/// [`depth_table`] from constants computed elsewhere (a [`ConstantsJob`] of `scheme`, perhaps
/// merged from several workers), in their mode. They must cover rows `1..=K` of the geometry of
/// [`DepthSettings::betas`] ([`DepthError::NoSuchRow`] otherwise); levels beyond `K` are
/// ignored.
pub fn depth_table_from(
    scheme: &Scheme,
    constants: &Constants,
    settings: &DepthSettings,
) -> Result<DepthTable, DepthError> {
    let mode = constants.mode;
    if constants.arity != scheme.arity() {
        return Err(DepthError::ArityMismatch {
            constants: constants.arity,
            scheme: scheme.arity(),
        });
    }
    let k_max = settings.k0;
    let row_constants = row_constants(constants, settings.betas.geometry());
    if k_max == 0 || row_constants.len() < k_max {
        return Err(DepthError::NoSuchRow {
            k0: k_max,
            have: row_constants.len(),
        });
    }
    let row_constants = &row_constants[..k_max];
    check_paper_arity(scheme, mode, settings.betas.geometry())?;
    check_settings(settings)?;
    let g = gamma(scheme);
    let prefactor = prefactor(scheme, mode, &g, &settings.betas);
    let rows = match mode {
        Mode::Paper => paper_rows(row_constants, &prefactor, settings)?,
        Mode::Sound => sound_rows(row_constants, &prefactor, &settings.eps)?,
    };
    Ok(DepthTable {
        mode,
        rounding: (mode == Mode::Paper).then_some(settings.rounding),
        gamma: Exact(g),
        betas: settings.betas.clone(),
        prefactor: Exact(prefactor),
        eps: settings.eps.clone(),
        rows,
    })
}

/// [`DepthError::PaperArity`] for paper mode and arity `m > 2`.
fn check_paper_arity(scheme: &Scheme, mode: Mode, geometry: Geometry) -> Result<(), DepthError> {
    if mode == Mode::Paper && scheme.arity() > 2 {
        return Err(DepthError::PaperArity {
            arity: scheme.arity(),
            geometry,
        });
    }
    Ok(())
}

/// The constant of each row: `D_{k0}` (curves) or the mode's `FG` (surfaces).
fn row_constants(c: &Constants, geometry: Geometry) -> Vec<BigRational> {
    match geometry {
        Geometry::Curve => c.curve.iter().map(|x| x.d.0.clone()).collect(),
        Geometry::Surface => c.surface.iter().map(|x| x.fg.0.clone()).collect(),
    }
}

/// ε > 0 and β ≥ 0, each.
fn check_settings(settings: &DepthSettings) -> Result<(), DepthError> {
    if let Some(e) = settings.eps.iter().find(|e| !e.is_positive()) {
        return Err(DepthError::NonPositiveEps(format_exact(e)));
    }
    if let Some(b) = settings.betas.as_slice().iter().find(|b| b.is_negative()) {
        return Err(DepthError::NegativeBeta(format_exact(b)));
    }
    Ok(())
}

/// `γβ` (Theorem 2), `ψ` (Theorem 5, paper surfaces) or the sound surface factor.
fn prefactor(scheme: &Scheme, mode: Mode, g: &BigRational, betas: &Betas) -> BigRational {
    match (betas, mode) {
        (Betas::Curve(b), _) => g * b,
        (Betas::Surface(bs), Mode::Paper) => SurfaceCoefficients::new(scheme).psi(bs),
        (Betas::Surface(bs), Mode::Sound) => sound_surface_factor(scheme, &bs[0], &bs[1]),
    }
}

/// Theorem 3/6 on each row's constant, in blocks of `k0` steps.
fn paper_rows(
    constants: &[BigRational],
    prefactor: &BigRational,
    settings: &DepthSettings,
) -> Result<Vec<TableRow>, DepthError> {
    let one = BigRational::one();
    constants
        .iter()
        .zip(1..)
        .map(|(d, k0)| {
            let cells = settings
                .eps
                .iter()
                .map(|e| match paper_depth(prefactor, d, e, settings.rounding) {
                    Ok(Some(k)) => Ok(TableCell::Depth {
                        k,
                        steps: k * k0 as u64,
                    }),
                    Ok(None) => Ok(TableCell::NoDepth),
                    Err(DepthError::TooDeep(_)) => Ok(TableCell::TooDeep),
                    Err(e) => Err(e),
                })
                .collect::<Result<_, _>>()?;
            Ok(TableRow {
                k0,
                constant: Exact(d.clone()),
                contractive: d < &one,
                cells,
            })
        })
        .collect()
}

/// The sound depth of each row (refinement steps).
fn sound_rows(
    constants: &[BigRational],
    prefactor: &BigRational,
    eps: &[BigRational],
) -> Result<Vec<TableRow>, DepthError> {
    let one = BigRational::one();
    let tail = SoundTail::new(constants.to_vec());
    let cells = tail.depth_cells(constants.len(), prefactor, eps)?;
    Ok(cells
        .into_iter()
        .enumerate()
        .map(|(i, row)| TableRow {
            k0: i + 1,
            constant: Exact(constants[i].clone()),
            contractive: constants[..=i].iter().any(|d| d < &one),
            cells: row
                .into_iter()
                .map(|c| match c {
                    Ok(Some(n)) => TableCell::Depth { k: n, steps: n },
                    Ok(None) => TableCell::NoDepth,
                    Err(_) => TableCell::TooDeep,
                })
                .collect(),
        })
        .collect())
}
