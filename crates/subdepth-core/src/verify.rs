//! Verification: the paper's constants against polygons refined for real.
//!
//! For each `k0`, [`verify_curves`] puts side by side the paper-mode `D_{k0}` (Table 1, eq. 15 on
//! the eq-4 mask), the sound `D_{k0}` (eq. 15 on the eq-7 `d`, `‖S_b^{k0}‖∞`), and the ratio
//! `‖Δf^{k0}‖∞ / ‖Δf^0‖∞` of the worst-case polygon ([`crate::worst_case`]) refined `k0` times
//! with rule (1) in exact arithmetic. A published constant below the attained ratio is not an
//! upper bound: the polygon is the proof. [`verify_surfaces`] does the same for Table 7 (the
//! shared-`j` value), the sound `F_{k0} G_{k0}` and the rank-one field refined with eq. (5).
//!
//! [`check_depth`] reads the paper's depth (Theorem 3) for a given `β` and `ε` as refinement
//! steps and as blocks of `k0` steps, computes a sound depth, and measures the distance to the
//! limit of the worst-case polygon (scaled to `‖Δf^0‖∞ = β`) at each of those levels.

use num_rational::BigRational;
use num_traits::{Signed, Zero};

use crate::bounds::gamma;
use crate::constants::{ConstantsError, Mode, check_k0, curve_constants, surface_constants};
use crate::depth::{DepthError, Rounding, SoundTail, paper_depth};
use crate::exact::Exact;
use crate::measure::limit_interval;
use crate::refine::{Polygon, RefineError, refine, refine_grid};
use crate::scheme::Scheme;
use crate::worst_case::{scaled, worst_field, worst_polygon};

/// Grids up to this many nodes at level `k0` are refined as grids with eq. (5); larger ones are
/// refined through their two rank-one factors with rule (1) (the same numbers: eq. 5's double
/// sum factorises on `g_i v_j`).
pub const MAX_GRID_NODES: usize = 1 << 16;

/// By default, polygons refined for the depth check hold at most this many points at their
/// deepest level (exact arithmetic; [`check_depth_capped`] takes another cap, at most
/// [`crate::refine::MAX_POINTS`]).
pub const MAX_DEPTH_POINTS: usize = 1 << 13;

/// The depth check refines at most this many levels past the depth it measures.
pub const DEPTH_EXTRA_LEVELS: u64 = 10;

/// Why a verification was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum VerifyError {
    /// A k0 problem.
    #[error(transparent)]
    Constants(#[from] ConstantsError),
    /// The worst-case polygon is too large to refine.
    #[error("k0 = {k0}: the worst-case polygon cannot be refined: {source}")]
    Refine {
        /// The k0.
        k0: usize,
        /// Why.
        source: RefineError,
    },
    /// `β ≤ 0` or `ε ≤ 0`.
    #[error("{0} must be positive")]
    NotPositive(&'static str),
    /// A depth that [`crate::depth`] refuses to report (too deep).
    #[error(transparent)]
    Depth(#[from] DepthError),
}

/// One row of the curve check.
#[derive(Clone, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct CurveCheck {
    /// Number of convolutions.
    pub k0: usize,
    /// Paper-mode `D_{k0}` (Table 1).
    pub paper: Exact,
    /// Sound `D_{k0}`.
    pub sound: Exact,
    /// `‖Δf^{k0}‖∞ / ‖Δf^0‖∞` of the worst-case polygon refined `k0` times, exactly.
    pub attained: Exact,
    /// `paper ≥ attained`: could the published number be an upper bound at all?
    pub paper_is_bound: bool,
    /// `attained = sound` (the sound constant is sharp).
    pub sound_attained: bool,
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
        if self.paper_is_bound {
            format!(
                "k0 = {}: the paper's D_{} = {} ≈ {:.5} is at least the attained {} ≈ {:.5}; it is not refuted by the worst-case polygon.",
                self.k0,
                self.k0,
                self.paper,
                self.paper.value(),
                self.attained,
                self.attained.value()
            )
        } else {
            format!(
                "k0 = {}: the published D_{} = {} ≈ {:.5} is NOT an upper bound: a closed polygon of {} points refined {} times has ||Δf^{}|| / ||Δf^0|| = {} ≈ {:.5} (the sound D_{}).",
                self.k0,
                self.k0,
                self.paper,
                self.paper.value(),
                self.polygon_points,
                self.k0,
                self.k0,
                self.attained,
                self.attained.value(),
                self.k0
            )
        }
    }
}

/// One row of the surface check.
#[derive(Clone, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SurfaceCheck {
    /// Number of convolutions.
    pub k0: usize,
    /// Paper-mode surface constant: the shared-`j` value of Table 7.
    pub paper: Exact,
    /// Sound `F_{k0} G_{k0}`.
    pub sound: Exact,
    /// `‖Δ^1 f^{k0}‖∞ / ‖Δ^1 f^0‖∞` of the rank-one field refined `k0` times, exactly.
    pub attained: Exact,
    /// `paper ≥ attained`.
    pub paper_is_bound: bool,
    /// `attained = sound`.
    pub sound_attained: bool,
    /// `F_{k0}` (eq. 21).
    #[cfg_attr(feature = "serde", serde(rename = "F"))]
    pub f: Exact,
    /// `G_{k0}` (eq. 22).
    #[cfg_attr(feature = "serde", serde(rename = "G"))]
    pub g: Exact,
    /// `"grid"` (eq. 5 on the whole grid) or `"factored"` (rule 1 on both factors).
    pub method: &'static str,
    /// `[rows, cols]` of the level-0 grid.
    pub grid: [usize; 2],
}

impl SurfaceCheck {
    /// The verdict in plain words.
    pub fn statement(&self) -> String {
        if self.paper_is_bound {
            format!(
                "k0 = {}: the paper's F_{}G_{} = {} ≈ {:.5} is at least the attained {} ≈ {:.5}.",
                self.k0,
                self.k0,
                self.k0,
                self.paper,
                self.paper.value(),
                self.attained,
                self.attained.value()
            )
        } else {
            format!(
                "k0 = {}: the published F_{}G_{} = {} ≈ {:.5} is NOT an upper bound: a rank-one {}x{} grid refined {} times has ||Δ^1 f^{}|| / ||Δ^1 f^0|| = {} ≈ {:.5} (= F_{} · G_{}).",
                self.k0,
                self.k0,
                self.k0,
                self.paper,
                self.paper.value(),
                self.grid[0],
                self.grid[1],
                self.k0,
                self.k0,
                self.attained,
                self.attained.value(),
                self.k0,
                self.k0
            )
        }
    }
}

fn ratio(num: BigRational, den: BigRational) -> BigRational {
    if den.is_zero() {
        BigRational::zero()
    } else {
        num / den
    }
}

/// The curve check for `k0 = 1..=k_max` (see the module docs).
///
/// ```
/// use subdepth_core::{presets::preset, verify::verify_curves};
/// let s = preset("dlm3").unwrap().scheme::<&str>(&[]).unwrap();
/// let rows = verify_curves(&s, 5).unwrap();
/// assert_eq!(rows[3].attained.to_string(), "39/64");
/// assert!(!rows[3].paper_is_bound && !rows[4].paper_is_bound);
/// assert!(rows[0].paper_is_bound);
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
            k0,
            paper_is_bound: p.d >= attained,
            sound_attained: q.d == attained,
            paper: p.d,
            sound: q.d,
            attained,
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
/// assert!(!rows[1].paper_is_bound);          // Table 7's 0.40902 …
/// assert!(rows[1].attained.value() > 0.417); // … is exceeded by a real grid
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
        let nodes = (rows * cols).saturating_mul(1usize << (2 * k0).min(60));
        let (attained, method) = if nodes <= MAX_GRID_NODES {
            let levels = refine_grid(s, &w.grid(), k0).map_err(err)?;
            let a = ratio(
                levels[k0].diff_norms()[0].clone(),
                levels[0].diff_norms()[0].clone(),
            );
            (a, "grid")
        } else {
            // f = g ⊗ v: eq. (5) gives S^k g ⊗ S^k v, so Δ^1 f^k = Δ(S^k g) ⊗ S^k v.
            let gp =
                Polygon::new(w.g.iter().map(|x| vec![x.clone()]).collect(), true).map_err(err)?;
            let vp = Polygon::new(w.v.values.iter().map(|x| vec![x.clone()]).collect(), true)
                .map_err(err)?;
            let gl = refine(s, &gp, k0).map_err(err)?;
            let vl = refine(s, &vp, k0).map_err(err)?;
            let sup = |p: &Polygon<BigRational>| {
                p.points
                    .iter()
                    .map(|x| x[0].abs())
                    .max()
                    .unwrap_or_else(BigRational::zero)
            };
            let num = gl[k0].diff_norm() * sup(&vl[k0]);
            let den = gl[0].diff_norm() * sup(&vl[0]);
            (ratio(num, den), "factored")
        };
        let attained = Exact(attained);
        out.push(SurfaceCheck {
            k0,
            paper_is_bound: p.fg >= attained,
            sound_attained: q.fg == attained,
            paper: p.fg,
            sound: q.fg,
            attained,
            f: q.f,
            g: q.g,
            method,
            grid: [rows, cols],
        });
    }
    Ok(out)
}

/// The whole `verify` result: `{"curve": […], "surface": […]}` (and the depth check if asked).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct VerifyReport {
    /// The curve rows, `k0 = 1..=K`.
    pub curve: Vec<CurveCheck>,
    /// The surface rows, `k0 = 1..=K` (empty unless asked for).
    pub surface: Vec<SurfaceCheck>,
    /// The depth check, if `β` and `ε` were given.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub depth: Option<DepthCheck>,
}

/// Runs the curve check, the surface check (with `surface`) and the depth check (with `β`, `ε`,
/// on polygons of at most `depth_points` points, see [`check_depth_capped`]).
pub fn verify(
    s: &Scheme,
    k_max: usize,
    surface: bool,
    beta_eps: Option<(&BigRational, &BigRational)>,
    depth_points: usize,
) -> Result<VerifyReport, VerifyError> {
    check_k0(k_max)?;
    let curve = verify_curves(s, k_max)?;
    let surface = if surface {
        verify_surfaces(s, k_max)?
    } else {
        Vec::new()
    };
    let depth = match beta_eps {
        Some((b, e)) => Some(check_depth_capped(s, k_max, b, e, depth_points)?),
        None => None,
    };
    Ok(VerifyReport {
        curve,
        surface,
        depth,
    })
}

/// A verification request, the JSON twin of `subdepth verify` for scripts and the web page:
/// `{"scheme": "dlm3", "k0": 5, "surface": true, "beta": "1/10", "eps": "2.4e-11"}`.
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default))]
pub struct VerifyRequest {
    /// The scheme.
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub scheme: crate::request::SchemeSpec,
    /// Largest k0 (default [`crate::request::DEFAULT_K0`]).
    pub k0: Option<usize>,
    /// Also check the surface constants.
    pub surface: bool,
    /// `β` for the depth check (exact text, e.g. `"1/10"` or `"1e-1"`).
    pub beta: Option<String>,
    /// `ε` for the depth check.
    pub eps: Option<String>,
    /// The depth check's point cap (default [`MAX_DEPTH_POINTS`]).
    pub depth_points: Option<usize>,
}

/// The result of a [`VerifyRequest`]: the scheme and the [`VerifyReport`] side by side
/// (`{"scheme": {…}, "curve": […], "surface": […], "depth": {…}}`).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct VerifyOutput {
    /// The scheme, exactly.
    pub scheme: crate::request::SchemeInfo,
    /// The checks.
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub report: VerifyReport,
}

impl VerifyRequest {
    /// Runs the request.
    ///
    /// ```
    /// use subdepth_core::{request::SchemeSpec, verify::VerifyRequest};
    /// let req = VerifyRequest {
    ///     scheme: SchemeSpec { scheme: Some("dlm3".into()), ..Default::default() },
    ///     k0: Some(4),
    ///     ..Default::default()
    /// };
    /// let out = req.run().unwrap();
    /// assert!(!out.report.curve[3].paper_is_bound);
    /// ```
    pub fn run(&self) -> Result<VerifyOutput, crate::request::RequestError> {
        use crate::request::RequestError;
        let (s, scheme) = self.scheme.resolve()?;
        let num = crate::request::parse_num;
        let be = match (&self.beta, &self.eps) {
            (Some(b), Some(e)) => Some((num("beta", b)?, num("eps", e)?)),
            (None, None) => None,
            _ => {
                return Err(RequestError::Invalid(
                    "the depth check needs both beta and eps".into(),
                ));
            }
        };
        let k0 = self.k0.unwrap_or(crate::request::DEFAULT_K0);
        let cap = self.depth_points.unwrap_or(MAX_DEPTH_POINTS);
        let report = verify(&s, k0, self.surface, be.as_ref().map(|(b, e)| (b, e)), cap)
            .map_err(|e| RequestError::Invalid(e.to_string()))?;
        Ok(VerifyOutput { scheme, report })
    }
}

/// One reading of a depth, measured on the worst-case polygon.
#[derive(Clone, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct DepthReading {
    /// Refinement steps `n`.
    pub steps: u64,
    /// The deepest level refined to enclose `‖F^∞ − F^n‖∞` (none if too large to refine).
    pub deepest: Option<usize>,
    /// Lower end of the enclosure of `‖F^∞ − F^n‖∞`.
    pub error_lower: Option<Exact>,
    /// Upper end of the enclosure.
    pub error_upper: Option<Exact>,
    /// `"refuted"` (error > ε proven), `"holds"` (error ≤ ε proven), `"inconclusive"`, or
    /// `"not measured"` (the polygon would exceed the point cap).
    pub verdict: &'static str,
}

/// The depth check of one `k0`.
#[derive(Clone, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct DepthRow {
    /// Number of convolutions.
    pub k0: usize,
    /// Theorem 3 with the paper's `D_{k0}`, rounded as the tables are: exactly the `k` that
    /// `subdepth depth --mode paper` prints ([`crate::depth::paper_depth`], nearest).
    pub paper_depth: Option<u64>,
    /// The paper's depth read as single refinement steps (as Theorem 2 writes `D_{k0}^k`).
    pub paper_as_steps: Option<DepthReading>,
    /// The paper's depth read as blocks of `k0` steps (what the convolution proves).
    pub paper_as_blocks: Option<DepthReading>,
    /// The sound depth of row `k0`: exactly the number `subdepth depth` (sound mode) prints,
    /// [`SoundTail::depth_table`] on the sound `D_1..D_{k0}` with the prefactor `γβ`.
    pub sound_depth: Option<u64>,
    /// The sound depth, measured.
    pub sound: Option<DepthReading>,
}

/// The depth check (curves) for `k0 = 1..=k_max`.
#[derive(Clone, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct DepthCheck {
    /// `β = ‖Δf^0‖∞` of the measured polygons.
    pub beta: Exact,
    /// The tolerance `ε`.
    pub eps: Exact,
    /// Theorem 1's `γ`.
    pub gamma: Exact,
    /// One row per `k0`.
    pub rows: Vec<DepthRow>,
}

fn measure_reading(
    s: &Scheme,
    p: &Polygon<BigRational>,
    steps: u64,
    eps: &BigRational,
    cap: usize,
) -> DepthReading {
    let n0 = p.points.len();
    // The deepest level that fits under the cap, at most DEPTH_EXTRA_LEVELS past `steps`.
    let fits = |l: u64| l < 40 && n0.checked_shl(l as u32).is_some_and(|n| n <= cap);
    let not_measured = DepthReading {
        steps,
        deepest: None,
        error_lower: None,
        error_upper: None,
        verdict: "not measured",
    };
    if !fits(steps) {
        return not_measured;
    }
    let mut l = steps;
    while l < steps + DEPTH_EXTRA_LEVELS && fits(l + 1) {
        l += 1;
    }
    let Ok(levels) = refine(s, p, l as usize) else {
        return not_measured;
    };
    let Some((lower, upper)) = limit_interval(s, &levels, steps as usize) else {
        return not_measured;
    };
    let verdict = if lower.as_ref().is_some_and(|x| x.0 > *eps) {
        "refuted"
    } else if upper.0 <= *eps {
        "holds"
    } else {
        "inconclusive"
    };
    DepthReading {
        steps,
        deepest: Some(l as usize),
        error_lower: lower,
        error_upper: Some(upper),
        verdict,
    }
}

/// The depth claims for `β`, `ε` against the worst-case polygon of each `k0`, scaled so that
/// `‖Δf^0‖∞ = β` (see the module docs).
///
/// ```
/// use subdepth_core::{presets::preset, verify::check_depth, expr::parse_value};
/// let s = preset("chaikin").unwrap().scheme::<&str>(&[]).unwrap();
/// // β = 1/10, ε = 2.4e-11 as in Table 2.
/// let (beta, eps) = (parse_value("1/10").unwrap(), parse_value("24/1000000000000").unwrap());
/// let c = check_depth(&s, 5, &beta, &eps).unwrap();
/// let row = &c.rows[4];
/// assert_eq!(row.paper_depth, Some(6));                                // Table 2's D_5 row
/// assert_eq!(row.paper_as_steps.as_ref().unwrap().verdict, "refuted"); // 6 steps are not enough
/// ```
pub fn check_depth(
    s: &Scheme,
    k_max: usize,
    beta: &BigRational,
    eps: &BigRational,
) -> Result<DepthCheck, VerifyError> {
    check_depth_capped(s, k_max, beta, eps, MAX_DEPTH_POINTS)
}

/// [`check_depth`] with polygons of up to `max_points` points (capped at
/// [`crate::refine::MAX_POINTS`]): deeper levels give tighter enclosures, at a cost.
pub fn check_depth_capped(
    s: &Scheme,
    k_max: usize,
    beta: &BigRational,
    eps: &BigRational,
    max_points: usize,
) -> Result<DepthCheck, VerifyError> {
    let cap = max_points.min(crate::refine::MAX_POINTS);
    if !beta.is_positive() {
        return Err(VerifyError::NotPositive("beta"));
    }
    if !eps.is_positive() {
        return Err(VerifyError::NotPositive("eps"));
    }
    let g = gamma(s);
    let paper = curve_constants(s, Mode::Paper, k_max)?;
    let sound: Vec<BigRational> = curve_constants(s, Mode::Sound, k_max)?
        .into_iter()
        .map(|c| c.d.0)
        .collect();
    // The same functions, on the same numbers, as `depth` (curves, β given, one ε).
    let prefactor = &g * beta;
    let sound_depths =
        SoundTail::new(sound).depth_table(k_max, &prefactor, std::slice::from_ref(eps))?;
    let mut rows = Vec::new();
    for (p, sd) in paper.iter().zip(&sound_depths) {
        let k0 = p.k0;
        let w = worst_polygon(s, k0)?;
        let poly = scaled(&w.polygon, beta);
        let pd = paper_depth(&prefactor, &p.d.0, eps, Rounding::Nearest)?;
        let sd = sd[0];
        // Readings of equal depth are measured once.
        let mut seen: Vec<DepthReading> = Vec::new();
        let mut read = |n: u64| {
            if let Some(r) = seen.iter().find(|r| r.steps == n) {
                return r.clone();
            }
            let r = measure_reading(s, &poly, n, eps, cap);
            seen.push(r.clone());
            r
        };
        rows.push(DepthRow {
            k0,
            paper_depth: pd,
            paper_as_steps: pd.map(&mut read),
            paper_as_blocks: pd.map(|n| read(n * k0 as u64)),
            sound_depth: sd,
            sound: sd.map(&mut read),
        });
    }
    Ok(DepthCheck {
        beta: Exact(beta.clone()),
        eps: Exact(eps.clone()),
        gamma: Exact(g),
        rows,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets::preset;

    fn q(n: i64, d: i64) -> BigRational {
        BigRational::new(n.into(), d.into())
    }

    #[test]
    fn depth_claims_are_the_depth_modules_numbers() {
        // Chaikin: γ = 1/4, paper D_1 = 1/2; β = 1/10, ε = 1/1000: log_2(0.025 / 0.0005) = 5.64,
        // so 6 blocks; sound: Σ_{j≥n} 2^-j = 2^{1-n}, γβ 2^{1-n} ≤ 1/1000 first at n = 6.
        let s = preset("chaikin").unwrap().scheme::<&str>(&[]).unwrap();
        let c = check_depth(&s, 2, &q(1, 10), &q(1, 1000)).unwrap();
        assert_eq!(c.rows[0].paper_depth, Some(6));
        assert_eq!(c.rows[0].sound_depth, Some(6));
        assert_eq!(c.rows[1].sound_depth, Some(6));
        // A scheme whose D_1 is not below 1 has no depth in that row, in both modes.
        let s = preset("dlm3").unwrap().scheme::<&str>(&[]).unwrap();
        let c = check_depth(&s, 1, &q(1, 10), &q(1, 1000)).unwrap();
        assert_eq!(c.rows[0].sound_depth, None);
    }
}
