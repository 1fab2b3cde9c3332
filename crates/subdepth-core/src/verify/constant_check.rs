//! The published constants against the attained ratios: Table 1's `D_{k0}` (eq. 15 on the eq-4
//! mask) and Table 7's shared-`j` `F_{k0} G_{k0}` beside the sound constants and the ratio
//! `‖Δf^{k0}‖∞ / ‖Δf^0‖∞` of the worst-case input refined `k0` times for real (rule 1, eq. 5).

use super::rank_one::{factors, sup};
use super::{MAX_GRID_NODES, VerifyError, ratio};
use crate::constants::{Mode, curve_constants, surface_constants};
use crate::exact::Exact;
use crate::refine::{refine, refine_grid};
use crate::scheme::Scheme;
use crate::worst_case::{worst_field, worst_polygon};

/// What every row of the constant check compares: the published constant, the sound one and the
/// ratio a worst-case input attains when refined for real (flattened into the row's JSON).
#[derive(Clone, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Comparison {
    /// Number of convolutions.
    pub k0: usize,
    /// Paper mode: `D_{k0}` of Table 1, or the shared-`j` value of Table 7.
    pub paper: Exact,
    /// Sound: `D_{k0}`, or `F_{k0} G_{k0}`.
    pub sound: Exact,
    /// The ratio of the worst-case input's differences after and before `k0` refinements, exactly.
    pub attained: Exact,
    /// `paper ≥ attained`: could the published number be an upper bound at all?
    pub paper_is_bound: bool,
    /// `attained = sound` (the sound constant is sharp).
    pub sound_attained: bool,
}

impl Comparison {
    /// Compares `paper` and `sound` with what the worst case `attained`.
    pub fn new(k0: usize, paper: Exact, sound: Exact, attained: Exact) -> Self {
        Comparison {
            k0,
            paper_is_bound: paper >= attained,
            sound_attained: sound == attained,
            paper,
            sound,
            attained,
        }
    }

    /// The verdict in plain words for the constant named `symbol` (e.g. `D_4`): `holds` is said
    /// after an unrefuted number, `refuted` (given the paper's value) explains the counterexample.
    fn statement(&self, symbol: &str, holds: &str, refuted: impl FnOnce(&str) -> String) -> String {
        let paper = format!("{} = {} ≈ {:.5}", symbol, self.paper, self.paper.value());
        if self.paper_is_bound {
            format!(
                "k0 = {}: the paper's {paper} is at least the attained {} ≈ {:.5}{holds}",
                self.k0,
                self.attained,
                self.attained.value()
            )
        } else {
            format!(
                "k0 = {}: the published {paper} is NOT an upper bound: {}",
                self.k0,
                refuted(&format!("{} ≈ {:.5}", self.attained, self.attained.value()))
            )
        }
    }
}

/// One row of the curve check (Table 1's `D_{k0}` against the worst-case polygon).
#[derive(Clone, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CurveCheck {
    /// Paper, sound and attained `D_{k0}`; the attained ratio is `‖Δf^{k0}‖∞ / ‖Δf^0‖∞` of the
    /// worst-case polygon refined `k0` times.
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub comparison: Comparison,
    /// The worst residue class of the eq-7 `d` (eq. 15).
    pub residue: u64,
    /// The level-`k0` difference index `J` where the maximum sits.
    pub index: usize,
    /// Points of the worst-case polygon at level 0.
    pub polygon_points: usize,
}

impl CurveCheck {
    /// The verdict in plain words.
    pub fn statement(&self) -> String {
        let k0 = self.comparison.k0;
        self.comparison.statement(
            &format!("D_{k0}"),
            "; it is not refuted by the worst-case polygon.",
            |attained| {
                format!(
                    "a closed polygon of {} points refined {k0} times has ||Δf^{k0}|| / ||Δf^0|| = {attained} (the sound D_{k0}).",
                    self.polygon_points
                )
            },
        )
    }
}

/// How a surface row was refined: eq. (5) on the whole grid, or rule (1) on both rank-one
/// factors (the same numbers: eq. 5's double sum factorises on `g_i v_j`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum SurfaceMethod {
    /// `"grid"`: eq. (5) on the whole grid (up to [`MAX_GRID_NODES`] nodes at level `k0`).
    Grid,
    /// `"factored"`: rule (1) on the factors `g` and `v`.
    Factored,
}

impl SurfaceMethod {
    /// The wire name: `"grid"` or `"factored"`.
    pub fn as_str(self) -> &'static str {
        match self {
            SurfaceMethod::Grid => "grid",
            SurfaceMethod::Factored => "factored",
        }
    }
}

impl std::fmt::Display for SurfaceMethod {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One row of the surface check (Table 7's `F_{k0} G_{k0}` against the rank-one field).
#[derive(Clone, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SurfaceCheck {
    /// Paper (shared-`j`), sound and attained `F_{k0} G_{k0}`; the attained ratio is
    /// `‖Δ^1 f^{k0}‖∞ / ‖Δ^1 f^0‖∞` of the rank-one field refined `k0` times.
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub comparison: Comparison,
    /// `F_{k0}` (eq. 21).
    #[cfg_attr(feature = "serde", serde(rename = "F"))]
    pub f: Exact,
    /// `G_{k0}` (eq. 22).
    #[cfg_attr(feature = "serde", serde(rename = "G"))]
    pub g: Exact,
    /// How the field was refined (`"grid"` or `"factored"` on the wire).
    pub method: SurfaceMethod,
    /// `[rows, cols]` of the level-0 grid.
    pub grid: [usize; 2],
}

impl SurfaceCheck {
    /// The verdict in plain words.
    pub fn statement(&self) -> String {
        let k0 = self.comparison.k0;
        self.comparison.statement(&format!("F_{k0}G_{k0}"), ".", |attained| {
            format!(
                "a rank-one {}x{} grid refined {k0} times has ||Δ^1 f^{k0}|| / ||Δ^1 f^0|| = {attained} (= F_{k0} · G_{k0}).",
                self.grid[0], self.grid[1]
            )
        })
    }
}

/// The curve check for `k0 = 1..=k_max` (see the module docs).
///
/// ```
/// use subdepth_core::{presets::preset, verify::verify_curves};
/// let s = preset("dlm3").unwrap().scheme::<&str>(&[]).unwrap();
/// let rows = verify_curves(&s, 5).unwrap();
/// assert_eq!(rows[3].comparison.attained.to_string(), "39/64");
/// assert!(!rows[3].comparison.paper_is_bound && !rows[4].comparison.paper_is_bound);
/// assert!(rows[0].comparison.paper_is_bound);
/// ```
pub fn verify_curves(s: &Scheme, k_max: usize) -> Result<Vec<CurveCheck>, VerifyError> {
    let paper = curve_constants(s, Mode::Paper, k_max)?;
    let sound = curve_constants(s, Mode::Sound, k_max)?;
    let mut out = Vec::with_capacity(k_max);
    for (p, q) in paper.into_iter().zip(sound) {
        let k0 = p.k0;
        let w = worst_polygon(s, k0)?;
        let levels =
            refine(s, &w.polygon, k0).map_err(|source| VerifyError::Refine { k0, source })?;
        let attained = Exact(ratio(levels[k0].diff_norm(), levels[0].diff_norm()));
        out.push(CurveCheck {
            comparison: Comparison::new(k0, p.d, q.d, attained),
            residue: w.differences.residue,
            index: w.differences.index,
            polygon_points: w.polygon.points.len(),
        });
    }
    Ok(out)
}

/// The surface check for `k0 = 1..=k_max` (see the module docs).
///
/// ```
/// use subdepth_core::{presets::preset, verify::verify_surfaces};
/// let s = preset("dfh4").unwrap().scheme::<&str>(&[]).unwrap();
/// let rows = verify_surfaces(&s, 2).unwrap();
/// assert!(!rows[1].comparison.paper_is_bound);          // Table 7's 0.40902 …
/// assert!(rows[1].comparison.attained.value() > 0.417); // … is exceeded by a real grid
/// ```
pub fn verify_surfaces(s: &Scheme, k_max: usize) -> Result<Vec<SurfaceCheck>, VerifyError> {
    let paper = surface_constants(s, Mode::Paper, k_max)?;
    let sound = surface_constants(s, Mode::Sound, k_max)?;
    let mut out = Vec::with_capacity(k_max);
    for (p, q) in paper.into_iter().zip(sound) {
        let k0 = p.k0;
        let w = worst_field(s, k0)?;
        let (rows, cols) = (w.g.len(), w.v.values.len());
        let err = |source| VerifyError::Refine { k0, source };
        // Nodes at level k0: rows · cols · m^{2 k0} (saturating).
        let m = s.arity();
        let grow = (0..2 * k0).fold(1usize, |x, _| x.saturating_mul(m));
        let nodes = (rows * cols).saturating_mul(grow);
        let (attained, method) = if nodes <= MAX_GRID_NODES {
            let levels = refine_grid(s, &w.grid(), k0).map_err(err)?;
            let a = ratio(
                levels[k0].diff_norms()[0].clone(),
                levels[0].diff_norms()[0].clone(),
            );
            (a, SurfaceMethod::Grid)
        } else {
            // f = g ⊗ v: eq. (5) gives S^k g ⊗ S^k v, so Δ^1 f^k = Δ(S^k g) ⊗ S^k v.
            let (gp, vp) = factors(&w, k0)?;
            let gl = refine(s, &gp, k0).map_err(err)?;
            let vl = refine(s, &vp, k0).map_err(err)?;
            let num = gl[k0].diff_norm() * sup(&vl[k0]);
            let den = gl[0].diff_norm() * sup(&vl[0]);
            (ratio(num, den), SurfaceMethod::Factored)
        };
        let attained = Exact(attained);
        out.push(SurfaceCheck {
            comparison: Comparison::new(k0, p.fg, q.fg, attained),
            f: q.f,
            g: q.g,
            method,
            grid: [rows, cols],
        });
    }
    Ok(out)
}
