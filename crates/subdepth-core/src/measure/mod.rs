//! Measurements of refined polygons and grids, level by level, with a rigorous limit estimate.
//!
//! For every level `k = 0..=L` of a refinement ([`mod@crate::refine`]):
//!
//! - `diff_norm`: `‖Δf^k‖∞` (curves) or `max(‖Δ^1‖, ‖Δ^2‖)` of Theorem 4's differences
//!   (surfaces; all three are in `diffs`);
//! - `step_norm`: `‖F^{k+1} − F^k‖∞`, the max over level-`(k+1)` vertices of the distance to the
//!   piecewise-linear (bilinear) `F^k` (exact: `F^{k+1} − F^k` is piecewise linear with breaks at
//!   the level-`(k+1)` vertices), with Theorem 1's bound `step_bound = γ ‖Δf^k‖∞` beside it;
//! - `to_deepest`: `‖F^L − F^k‖∞` at the level-`L` vertices (again exact for these interpolants);
//! - `limit_upper` (and for closed polygons `limit_lower`): the distance to the limit
//!   `‖F^∞ − F^k‖∞ ∈ [to_deepest − tail, to_deepest + tail]`.
//!
//! # The tail bound used
//!
//! Curves: `‖F^∞ − F^L‖∞ ≤ Σ_{j≥0} ‖F^{L+j+1} − F^{L+j}‖∞ ≤ γ Σ_{j≥0} ‖Δf^{L+j}‖∞
//! ≤ γ ‖Δf^L‖∞ Σ_{j≥0} s_j`, where `s_j ≥ ‖S_b^j‖∞` comes from the *sound* constants
//! (eq. 15 on the eq-7 mask `d`, [`crate::constants::Mode::Sound`]) by sub-multiplicativity:
//! `s_{q k0 + r} = D_{k0}^q D_r` (`D_0 = 1`), so `Σ_j s_j = (Σ_{r<k0} D_r) / (1 − D_{k0})`; the
//! `k0 ≤ 8` with `D_{k0} < 1` that minimises this factor is used.
//!
//! Surfaces (eq. 5): with `A = max_e Σ_m |a_{e,m}|`, one step satisfies
//! `‖F^{k+1} − F^k‖∞ ≤ γ · min(A ‖Δ^1‖ + ‖Δ^2‖, ‖Δ^1‖ + A ‖Δ^2‖)` (refine along one direction,
//! then the other), and `Δ^1`, `Δ^2` evolve by `S_b ⊗ S_a`, `S_a ⊗ S_b`, whose `j`-th powers
//! have norm `F_j G_j`; so the tail is that step bound at level `L` times
//! `(Σ_{r<k0} F_r G_r) / (1 − F_{k0} G_{k0})`.
//!
//! Without a sound constant below 1 there is no tail bound, and only `to_deepest` is reported.
//!
//! # Arity
//!
//! Everything above holds for a scheme of any arity `m` ([`Scheme::arity`]): the vertices of
//! level `k` sit at `i / m^k` (Theorem 1's analogue in [`crate::bounds`] uses the same
//! parametrisation), the sound constants are those of residues mod `m^k`, and an open polygon's
//! limit domain is `[0, (n_L − m t/(m − 1))/m^L]` ([`limit_interval`]).

use num_rational::BigRational;

use crate::bounds::{gamma, rule_norm};
use crate::refine::{Coord, Grid, Polygon};
use crate::scheme::Scheme;

mod interpolation;
mod tail;

use interpolation::{curve_distance, grid_distance};
pub use tail::{curve_tail_factor, limit_interval, surface_tail_factor};

/// The largest `k0` tried for the tail factor.
pub const TAIL_K0: usize = 8;

/// The measurements of one level `k`.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LevelMeasurement<V> {
    /// The level `k`.
    pub level: usize,
    /// Number of points (grid nodes) at this level.
    pub points: usize,
    /// `‖Δf^k‖∞` (curves); `max(‖Δ^1‖∞, ‖Δ^2‖∞)` (surfaces).
    pub diff_norm: V,
    /// Surfaces only: `[‖Δ^1‖∞, ‖Δ^2‖∞, ‖Δ^3‖∞]` of Theorem 4.
    #[cfg_attr(
        feature = "serde",
        serde(default = "Vec::new", skip_serializing_if = "Vec::is_empty")
    )]
    pub diffs: Vec<V>,
    /// `‖F^{k+1} − F^k‖∞` (none at the deepest level).
    pub step_norm: Option<V>,
    /// Theorem 1: `γ ‖Δf^k‖∞` (surfaces: `γ · min(A‖Δ^1‖ + ‖Δ^2‖, ‖Δ^1‖ + A‖Δ^2‖)`).
    pub step_bound: V,
    /// `‖F^L − F^k‖∞` at the level-`L` vertices.
    pub to_deepest: V,
    /// `‖F^L − F^k‖∞ + tail`: an upper bound on `‖F^∞ − F^k‖∞`.
    pub limit_upper: Option<V>,
    /// `max(0, ‖F^L − F^k‖∞ − tail)`: a lower bound on `‖F^∞ − F^k‖∞` (closed only).
    pub limit_lower: Option<V>,
}

/// The bound on `‖F^∞ − F^L‖∞` (see the module docs).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TailBound<V> {
    /// The `k0` whose sound constant gave the factor.
    pub k0: usize,
    /// That constant: sound `D_{k0}` (curves) or `F_{k0} G_{k0}` (surfaces).
    pub contraction: V,
    /// `Σ_j s_j = (Σ_{r<k0} c_r) / (1 − c_{k0})`.
    pub factor: V,
    /// The tail: `step_bound(L) · factor`.
    pub tail: V,
}

pub use crate::geometry::Geometry;

impl Geometry {
    /// The tail bound used, in words (see the module docs).
    pub fn tail_formula(self) -> &'static str {
        match self {
            Geometry::Curve => CURVE_TAIL,
            Geometry::Surface => SURFACE_TAIL,
        }
    }
}

/// Measurements of every level of one refinement.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Measurements<V> {
    /// `"curve"` or `"surface"` on the wire.
    pub kind: Geometry,
    /// Theorem 1's `γ`.
    pub gamma: V,
    /// The deepest level `L`.
    pub deepest: usize,
    /// The tail bound beyond `L`, if a sound constant `< 1` exists for `k0 ≤ TAIL_K0`.
    pub tail: Option<TailBound<V>>,
    /// The bound used, in words ([`Geometry::tail_formula`]).
    pub tail_formula: String,
    /// Levels `0..=L`.
    pub levels: Vec<LevelMeasurement<V>>,
}

const CURVE_TAIL: &str = "||F^inf - F^L|| <= gamma * ||Delta f^L|| * (sum_{r<k0} D_r) / (1 - D_k0), sound D (eq. 15 on the eq-7 mask d)";
const SURFACE_TAIL: &str = "||F^inf - F^L|| <= gamma * min(A*||D1||+||D2||, ||D1||+A*||D2||) at L * (sum_{r<k0} F_r G_r) / (1 - F_k0 G_k0), A = max_e sum|a_e|";

/// One level's raw numbers: points, diff norm, the three surface diffs, step, bound, to-deepest.
struct Row<T> {
    points: usize,
    diff: T,
    diffs: Vec<T>,
    step: Option<T>,
    bound: T,
    deep: T,
}

/// The rows of `levels`: each level's points, diff norm, surface diffs and Theorem 1 bound
/// from `level`, its step to the next level and its distance to the deepest by `distance`
/// (`distance(coarse, fine, levels apart)`).
fn level_rows<L, T: Coord>(
    levels: &[L],
    level: impl Fn(&L) -> (usize, T, Vec<T>, T),
    distance: impl Fn(&L, &L, usize) -> T,
) -> Vec<Row<T>> {
    let deepest = levels.len() - 1;
    levels
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let (points, diff, diffs, bound) = level(p);
            let step = levels.get(k + 1).map(|q| distance(p, q, 1));
            let deep = if k == deepest {
                T::zero()
            } else {
                distance(p, &levels[deepest], deepest - k)
            };
            Row {
                points,
                diff,
                diffs,
                step,
                bound,
                deep,
            }
        })
        .collect()
}

fn assemble<T: Coord>(
    kind: Geometry,
    gamma: T,
    factor: Option<(usize, BigRational, BigRational)>,
    closed: bool,
    rows: Vec<Row<T>>,
) -> Measurements<T::Report> {
    let deepest = rows.len() - 1;
    let tail = factor.map(|(k0, c, f)| {
        let f = T::from_rational(&f);
        let tail = rows[deepest].bound.clone() * f.clone();
        (k0, T::from_rational(&c), f, tail)
    });
    let levels = rows
        .into_iter()
        .enumerate()
        .map(|(level, r)| {
            let upper = tail
                .as_ref()
                .map(|t| (r.deep.clone() + t.3.clone()).report());
            let lower = tail.as_ref().filter(|_| closed).map(|t| {
                let l = r.deep.clone() - t.3.clone();
                if l < T::zero() { T::zero() } else { l }.report()
            });
            LevelMeasurement {
                level,
                points: r.points,
                diff_norm: r.diff.report(),
                diffs: r.diffs.iter().map(Coord::report).collect(),
                step_norm: r.step.map(|s| s.report()),
                step_bound: r.bound.report(),
                to_deepest: r.deep.report(),
                limit_upper: upper,
                limit_lower: lower,
            }
        })
        .collect();
    Measurements {
        kind,
        gamma: gamma.report(),
        deepest,
        tail: tail.map(|(k0, c, f, t)| TailBound {
            k0,
            contraction: c.report(),
            factor: f.report(),
            tail: t.report(),
        }),
        tail_formula: kind.tail_formula().to_string(),
        levels,
    }
}

/// Measures the levels `0..=L` of a curve refinement (as returned by [`crate::refine::refine`]).
///
/// ```
/// use subdepth_core::{presets::preset, refine::{Polygon, refine}, measure::measure_curve};
/// let s = preset("chaikin").unwrap().scheme::<&str>(&[]).unwrap();
/// let p = Polygon::new(vec![vec![0.0], vec![1.0], vec![0.0], vec![1.0]], true).unwrap();
/// let m = measure_curve(&s, &refine(&s, &p, 6).unwrap());
/// assert_eq!(m.levels[0].diff_norm, 1.0);
/// assert_eq!(m.levels[1].diff_norm, 0.5);            // Chaikin halves the differences
/// let l0 = &m.levels[0];
/// assert!(l0.step_norm.unwrap() <= l0.step_bound);  // Theorem 1
/// assert!(l0.limit_lower.unwrap() <= l0.limit_upper.unwrap());
/// ```
pub fn measure_curve<T: Coord>(s: &Scheme, levels: &[Polygon<T>]) -> Measurements<T::Report> {
    assert!(!levels.is_empty(), "at least level 0");
    let g = T::from_rational(&gamma(s));
    let closed = levels[0].closed;
    let m = s.arity();
    let rows = level_rows(
        levels,
        |p| {
            let diff = p.diff_norm();
            (p.points.len(), diff.clone(), Vec::new(), g.clone() * diff)
        },
        |c, f, sh| curve_distance(c, f, m, sh),
    );
    assemble(Geometry::Curve, g, curve_tail_factor(s), closed, rows)
}

/// Measures the levels `0..=L` of a surface refinement (as returned by
/// [`crate::refine::refine_grid`]).
pub fn measure_surface<T: Coord>(s: &Scheme, levels: &[Grid<T>]) -> Measurements<T::Report> {
    assert!(!levels.is_empty(), "at least level 0");
    let g = T::from_rational(&gamma(s));
    let a = T::from_rational(&rule_norm(s));
    let m = s.arity();
    // The lower end needs the whole limit surface's domain: both directions periodic.
    let closed = levels[0].closed == crate::refine::Closure::Both;
    let rows = level_rows(
        levels,
        |p| {
            let diffs = p.diff_norms();
            let diff = if diffs[0] > diffs[1] {
                diffs[0].clone()
            } else {
                diffs[1].clone()
            };
            let b1 = a.clone() * diffs[0].clone() + diffs[1].clone();
            let b2 = diffs[0].clone() + a.clone() * diffs[1].clone();
            let bound = g.clone() * if b1 < b2 { b1 } else { b2 };
            (p.points.len(), diff, diffs.to_vec(), bound)
        },
        |c, f, sh| grid_distance(c, f, m, sh),
    );
    assemble(Geometry::Surface, g, surface_tail_factor(s), closed, rows)
}

/// Refines in `f64` and measures: the one call the web page's teaching view needs.
///
/// ```
/// use subdepth_core::{presets::preset, measure::measure_f64};
/// let s = preset("dfh4").unwrap().scheme::<&str>(&[]).unwrap();
/// let pts = vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![1.0, 1.0], vec![0.0, 1.0]];
/// let m = measure_f64(&s, &pts, true, 5).unwrap();
/// assert_eq!(m.deepest, 5);
/// assert!(m.tail.is_some());
/// ```
pub fn measure_f64(
    scheme: &Scheme,
    points: &[Vec<f64>],
    closed: bool,
    levels: usize,
) -> Result<Measurements<f64>, crate::refine::RefineError> {
    let p = Polygon::new(points.to_vec(), closed)?;
    let l = crate::refine::refine(scheme, &p, levels)?;
    Ok(measure_curve(scheme, &l))
}

/// Eq. (5) in `f64` and measured: the surface twin of [`measure_f64`] (`points` row-major,
/// `rows × cols` nodes; `closed` a [`crate::refine::Closure`] or a `bool` for both directions).
///
/// ```
/// use subdepth_core::{presets::preset, measure::measure_grid_f64};
/// let s = preset("chaikin").unwrap().scheme::<&str>(&[]).unwrap();
/// let pts: Vec<Vec<f64>> = (0..16).map(|k| vec![(k % 3) as f64]).collect();
/// let m = measure_grid_f64(&s, 4, 4, &pts, true, 3).unwrap();
/// assert_eq!(m.kind.as_str(), "surface");
/// assert!(m.theorem1_violations().is_empty());
/// ```
pub fn measure_grid_f64(
    scheme: &Scheme,
    rows: usize,
    cols: usize,
    points: &[Vec<f64>],
    closed: impl Into<crate::refine::Closure>,
    levels: usize,
) -> Result<Measurements<f64>, crate::refine::RefineError> {
    let g = Grid::new(rows, cols, points.to_vec(), closed)?;
    let l = crate::refine::refine_grid(scheme, &g, levels)?;
    Ok(measure_surface(scheme, &l))
}

impl<V: PartialOrd> Measurements<V> {
    /// The levels whose measured step exceeds Theorem 1's bound (should be none).
    pub fn theorem1_violations(&self) -> Vec<usize> {
        self.levels
            .iter()
            .filter(|l| l.step_norm.as_ref().is_some_and(|s| *s > l.step_bound))
            .map(|l| l.level)
            .collect()
    }
}

#[cfg(all(test, feature = "serde"))]
mod tests {
    use super::*;
    use crate::exact::Exact;
    use crate::presets::preset;

    #[test]
    fn measurements_round_trip_through_json_with_their_wire_names() {
        let s = preset("chaikin").unwrap().scheme::<&str>(&[]).unwrap();
        let pts: Vec<Vec<f64>> = (0..16).map(|k| vec![(k % 3) as f64]).collect();
        let m = measure_grid_f64(&s, 4, 4, &pts, true, 2).unwrap();
        let text = serde_json::to_string(&m).unwrap();
        assert!(text.contains(r#""kind":"surface""#), "{text}");
        assert_eq!(serde_json::from_str::<Measurements<f64>>(&text).unwrap(), m);
        // Exact measurements of a curve: the numbers come back as the same rationals.
        let p = Polygon::new(
            vec![
                vec![BigRational::from_integer(0.into())],
                vec![BigRational::from_integer(1.into())],
            ],
            false,
        )
        .unwrap();
        let m = measure_curve(&s, &crate::refine::refine(&s, &p, 3).unwrap());
        let text = serde_json::to_string(&m).unwrap();
        assert!(text.contains(r#""kind":"curve""#), "{text}");
        assert_eq!(
            serde_json::from_str::<Measurements<Exact>>(&text).unwrap(),
            m
        );
    }
}
