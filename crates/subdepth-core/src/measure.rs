//! Measurements of refined polygons and grids, level by level, with a rigorous limit estimate.
//!
//! For every level `k = 0..=L` of a refinement ([`crate::refine`]):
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

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::One;

use crate::bounds::{gamma, rule_norm};
use crate::constants::{Mode, curve_constants, surface_constants};
use crate::refine::{Coord, Grid, Polygon};
use crate::scheme::Scheme;

/// The largest `k0` tried for the tail factor.
pub const TAIL_K0: usize = 8;

/// The measurements of one level `k`.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct LevelMeasurement<V> {
    /// The level `k`.
    pub level: usize,
    /// Number of points (grid nodes) at this level.
    pub points: usize,
    /// `‖Δf^k‖∞` (curves); `max(‖Δ^1‖∞, ‖Δ^2‖∞)` (surfaces).
    pub diff_norm: V,
    /// Surfaces only: `[‖Δ^1‖∞, ‖Δ^2‖∞, ‖Δ^3‖∞]` of Theorem 4.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Vec::is_empty"))]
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
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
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

/// Measurements of every level of one refinement.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Measurements<V> {
    /// `"curve"` or `"surface"`.
    pub kind: &'static str,
    /// Theorem 1's `γ`.
    pub gamma: V,
    /// The deepest level `L`.
    pub deepest: usize,
    /// The tail bound beyond `L`, if a sound constant `< 1` exists for `k0 ≤ TAIL_K0`.
    pub tail: Option<TailBound<V>>,
    /// The bound used, in words.
    pub tail_formula: &'static str,
    /// Levels `0..=L`.
    pub levels: Vec<LevelMeasurement<V>>,
}

const CURVE_TAIL: &str = "||F^inf - F^L|| <= gamma * ||Delta f^L|| * (sum_{r<k0} D_r) / (1 - D_k0), sound D (eq. 15 on the eq-7 mask d)";
const SURFACE_TAIL: &str = "||F^inf - F^L|| <= gamma * min(A*||D1||+||D2||, ||D1||+A*||D2||) at L * (sum_{r<k0} F_r G_r) / (1 - F_k0 G_k0), A = max_e sum|a_e|";

/// The best geometric tail factor from contraction constants `c_1..c_K` (`c_0 = 1`).
fn tail_factor(c: &[BigRational]) -> Option<(usize, BigRational, BigRational)> {
    let one = BigRational::one();
    let mut best: Option<(usize, BigRational, BigRational)> = None;
    let mut partial = one.clone(); // Σ_{r<k0} c_r
    for (i, ck) in c.iter().enumerate() {
        if *ck < one {
            let f = &partial / (&one - ck);
            if best.as_ref().is_none_or(|(_, _, b)| f < *b) {
                best = Some((i + 1, ck.clone(), f));
            }
        }
        partial += ck;
    }
    best
}

/// `Σ_{j≥0} s_j` for curves (sound `D`), with its `k0` and `D_{k0}`.
pub fn curve_tail_factor(s: &Scheme) -> Option<(usize, BigRational, BigRational)> {
    let d: Vec<BigRational> = curve_constants(s, Mode::Sound, TAIL_K0)
        .expect("TAIL_K0 is valid")
        .into_iter()
        .map(|c| c.d.0)
        .collect();
    tail_factor(&d)
}

/// `Σ_{j≥0} s_j` for surfaces (sound `F G`), with its `k0` and `F_{k0} G_{k0}`.
pub fn surface_tail_factor(s: &Scheme) -> Option<(usize, BigRational, BigRational)> {
    let c: Vec<BigRational> = surface_constants(s, Mode::Sound, TAIL_K0)
        .expect("TAIL_K0 is valid")
        .into_iter()
        .map(|c| c.f_times_g.0)
        .collect();
    tail_factor(&c)
}

/// Linear-interpolation weights of the level-`k` polygon (`n` points) at the level-`k+sh`
/// vertex `big`: one or two `(index, weight)` pairs, or `None` outside an open polygon.
fn weights<T: Coord>(
    big: usize,
    sh: usize,
    n: usize,
    closed: bool,
    fracs: &Fracs<T>,
) -> Option<Vec<(usize, T)>> {
    // In u64 (also on 32-bit targets), with `sh ≤ MAX_LEVELS = 64`.
    let (i, m) = if sh >= 64 {
        (0usize, big as u64)
    } else {
        ((big as u64 >> sh) as usize, big as u64 & ((1u64 << sh) - 1))
    };
    if m == 0 {
        let i = if closed { i % n } else { i };
        return (i < n).then(|| vec![(i, T::one())]);
    }
    let (i0, i1) = if closed {
        (i % n, (i + 1) % n)
    } else {
        if i + 1 >= n {
            return None;
        }
        (i, i + 1)
    };
    let (x, one_minus_x) = fracs.get(m);
    Some(vec![(i0, one_minus_x), (i1, x)])
}

/// `(m / 2^sh, 1 − m / 2^sh)`: a table for `m = 0..2^sh` built by exact dyadic steps when
/// `2^sh` is small, else computed on demand (an open polygon may stay short for many levels).
struct Fracs<T> {
    sh: usize,
    table: Vec<(T, T)>,
}

/// The largest `sh` whose fractions are tabulated.
const FRAC_TABLE_SHIFT: usize = 16;

impl<T: Coord> Fracs<T> {
    fn new(sh: usize) -> Self {
        let mut table = Vec::new();
        if sh <= FRAC_TABLE_SHIFT {
            let step =
                T::from_rational(&BigRational::new(BigInt::from(1), BigInt::from(1u64) << sh));
            let mut x = T::zero();
            table.reserve(1 << sh);
            for _ in 0..(1usize << sh) {
                table.push((x.clone(), T::one() - x.clone()));
                x = x + step.clone();
            }
        }
        Fracs { sh, table }
    }
    fn get(&self, m: u64) -> (T, T) {
        if let Some(v) = self.table.get(m as usize) {
            return v.clone();
        }
        let x = BigRational::new(BigInt::from(m), BigInt::from(1u32) << self.sh);
        let one_minus = BigRational::one() - &x;
        (T::from_rational(&x), T::from_rational(&one_minus))
    }
}

fn max_dist_to<'a, T: Coord + 'a>(target: &[T], terms: impl Iterator<Item = (T, &'a [T])>) -> T {
    let mut v = vec![T::zero(); target.len()];
    for (w, p) in terms {
        for (x, y) in v.iter_mut().zip(p) {
            *x = x.clone() + w.clone() * y.clone();
        }
    }
    let mut best = T::zero();
    for (a, b) in target.iter().zip(v) {
        let d = (a.clone() - b).abs();
        if d > best {
            best = d;
        }
    }
    best
}

/// `‖F^{fine} − F^{coarse}‖∞` at the fine vertices, fine = coarse refined `sh` levels.
fn curve_distance<T: Coord>(coarse: &Polygon<T>, fine: &Polygon<T>, sh: usize) -> T {
    curve_distance_upto(coarse, fine, sh, fine.points.len())
}

/// [`curve_distance`] over the fine vertices of index `< upto` only.
fn curve_distance_upto<T: Coord>(
    coarse: &Polygon<T>,
    fine: &Polygon<T>,
    sh: usize,
    upto: usize,
) -> T {
    let n = coarse.points.len();
    let fracs = Fracs::<T>::new(sh);
    let mut best = T::zero();
    for (big, p) in fine.points.iter().enumerate().take(upto) {
        if let Some(w) = weights::<T>(big, sh, n, coarse.closed, &fracs) {
            let d = max_dist_to(
                p,
                w.into_iter().map(|(i, x)| (x, coarse.points[i].as_slice())),
            );
            if d > best {
                best = d;
            }
        }
    }
    best
}

fn grid_distance<T: Coord>(coarse: &Grid<T>, fine: &Grid<T>, sh: usize) -> T {
    let fracs = Fracs::<T>::new(sh);
    let (wrap_i, wrap_j) = (coarse.closed.wraps_i(), coarse.closed.wraps_j());
    let mut best = T::zero();
    for bi in 0..fine.rows {
        let Some(wi) = weights::<T>(bi, sh, coarse.rows, wrap_i, &fracs) else {
            continue;
        };
        for bj in 0..fine.cols {
            let Some(wj) = weights::<T>(bj, sh, coarse.cols, wrap_j, &fracs) else {
                continue;
            };
            let terms = wi.iter().flat_map(|(i, x)| {
                wj.iter()
                    .map(move |(j, y)| (x.clone() * y.clone(), coarse.at(*i, *j)))
            });
            let d = max_dist_to(fine.at(bi, bj), terms);
            if d > best {
                best = d;
            }
        }
    }
    best
}

/// One level's raw numbers: points, diff norm, the three surface diffs, step, bound, to-deepest.
struct Row<T> {
    points: usize,
    diff: T,
    diffs: Vec<T>,
    step: Option<T>,
    bound: T,
    deep: T,
}

fn assemble<T: Coord>(
    kind: &'static str,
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
            let Row {
                points,
                diff,
                diffs,
                step,
                bound,
                deep,
            } = r;
            let upper = tail.as_ref().map(|t| (deep.clone() + t.3.clone()).report());
            let lower = tail.as_ref().filter(|_| closed).map(|t| {
                let l = deep.clone() - t.3.clone();
                if l < T::zero() { T::zero() } else { l }.report()
            });
            LevelMeasurement {
                level,
                points,
                diff_norm: diff.report(),
                diffs: diffs.iter().map(Coord::report).collect(),
                step_norm: step.map(|s| s.report()),
                step_bound: bound.report(),
                to_deepest: deep.report(),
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
        tail_formula: if kind == "curve" {
            CURVE_TAIL
        } else {
            SURFACE_TAIL
        },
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
    let deepest = levels.len() - 1;
    let closed = levels[0].closed;
    let rows = levels
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let diff = p.diff_norm();
            let step = levels.get(k + 1).map(|q| curve_distance(p, q, 1));
            let deep = if k == deepest {
                T::zero()
            } else {
                curve_distance(p, &levels[deepest], deepest - k)
            };
            let bound = g.clone() * diff.clone();
            Row {
                points: p.points.len(),
                diff,
                diffs: Vec::new(),
                step,
                bound,
                deep,
            }
        })
        .collect();
    assemble("curve", g, curve_tail_factor(s), closed, rows)
}

/// Measures the levels `0..=L` of a surface refinement (as returned by
/// [`crate::refine::refine_grid`]).
pub fn measure_surface<T: Coord>(s: &Scheme, levels: &[Grid<T>]) -> Measurements<T::Report> {
    assert!(!levels.is_empty(), "at least level 0");
    let g = T::from_rational(&gamma(s));
    let a = T::from_rational(&rule_norm(s));
    let deepest = levels.len() - 1;
    // The lower end needs the whole limit surface's domain: both directions periodic.
    let closed = levels[0].closed == crate::polygon::Closure::Both;
    let rows = levels
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let diffs = p.diff_norms();
            let diff = if diffs[0] > diffs[1] {
                diffs[0].clone()
            } else {
                diffs[1].clone()
            };
            let step = levels.get(k + 1).map(|q| grid_distance(p, q, 1));
            let deep = if k == deepest {
                T::zero()
            } else {
                grid_distance(p, &levels[deepest], deepest - k)
            };
            let b1 = a.clone() * diffs[0].clone() + diffs[1].clone();
            let b2 = diffs[0].clone() + a.clone() * diffs[1].clone();
            let bound = g.clone() * if b1 < b2 { b1 } else { b2 };
            Row {
                points: p.points.len(),
                diff,
                diffs: diffs.to_vec(),
                step,
                bound,
                deep,
            }
        })
        .collect();
    assemble("surface", g, surface_tail_factor(s), closed, rows)
}

/// `‖F^∞ − F^k‖∞` enclosed from the deepest level `L` of `levels` alone:
/// `[‖F^L − F^k‖∞ − tail, ‖F^L − F^k‖∞ + tail]` (the lower end clamped at 0), or `None` without
/// a sound tail bound. Cheaper than [`measure_curve`] when only one level matters.
///
/// The lower end needs vertices where the limit exists: every vertex of a closed polygon; for
/// an open polygon with `t ≥ 1`, whose parameter domain `[0, (n_k − 1)/2^k]` shrinks by
/// `(2t − 1)/2^{k+1}` per level to `[0, (n_L − 2t)/2^L]`, the level-`L` vertices of index
/// `≤ n_L − 2t`; otherwise (`t = 0`, or no such vertex) it is `None`.
///
/// ```
/// use subdepth_core::{presets::preset, refine::{Polygon, refine}, measure::limit_interval};
/// use num_rational::BigRational;
/// let s = preset("chaikin").unwrap().scheme::<&str>(&[]).unwrap();
/// // The open polygon (0, 1): at parameter 0, F^n = 1/2 − 2^-(n+1) → 1/2.
/// let q = |n: i64| vec![BigRational::from_integer(n.into())];
/// let p = Polygon::new(vec![q(0), q(1)], false).unwrap();
/// let (lo, hi) = limit_interval(&s, &refine(&s, &p, 12).unwrap(), 2).unwrap();
/// let exact = BigRational::new(1.into(), 8.into());
/// assert!(lo.unwrap().0 <= exact && exact <= hi.0);
/// ```
///
/// ```
/// use subdepth_core::{presets::preset, refine::{Polygon, refine}, measure::limit_interval};
/// let s = preset("chaikin").unwrap().scheme::<&str>(&[]).unwrap();
/// let p = Polygon::new(vec![vec![0.0], vec![1.0], vec![0.0], vec![1.0]], true).unwrap();
/// let (lo, hi) = limit_interval(&s, &refine(&s, &p, 8).unwrap(), 2).unwrap();
/// assert!(0.0 < lo.unwrap() && lo.unwrap() <= hi);
/// ```
pub fn limit_interval<T: Coord>(
    s: &Scheme,
    levels: &[Polygon<T>],
    k: usize,
) -> Option<(Option<T::Report>, T::Report)> {
    let deepest = levels.len().checked_sub(1)?;
    if k > deepest {
        return None;
    }
    let (_, _, f) = curve_tail_factor(s)?;
    let g = T::from_rational(&gamma(s));
    let tail = g * levels[deepest].diff_norm() * T::from_rational(&f);
    let deep = if k == deepest {
        T::zero()
    } else {
        curve_distance(&levels[k], &levels[deepest], deepest - k)
    };
    let t = s.t();
    let n_l = levels[deepest].points.len();
    let inside = if levels[0].closed {
        Some(deep.clone())
    } else if t >= 1 && n_l >= 2 * t {
        Some(if k == deepest {
            T::zero()
        } else {
            curve_distance_upto(&levels[k], &levels[deepest], deepest - k, n_l - 2 * t + 1)
        })
    } else {
        None
    };
    let lower = inside.map(|d| {
        let l = d - tail.clone();
        if l < T::zero() { T::zero() } else { l }.report()
    });
    Some((lower, (deep + tail).report()))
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
/// `rows × cols` nodes; `closed` a [`crate::polygon::Closure`] or a `bool` for both directions).
///
/// ```
/// use subdepth_core::{presets::preset, measure::measure_grid_f64};
/// let s = preset("chaikin").unwrap().scheme::<&str>(&[]).unwrap();
/// let pts: Vec<Vec<f64>> = (0..16).map(|k| vec![(k % 3) as f64]).collect();
/// let m = measure_grid_f64(&s, 4, 4, &pts, true, 3).unwrap();
/// assert_eq!(m.kind, "surface");
/// assert!(m.theorem1_violations().is_empty());
/// ```
pub fn measure_grid_f64(
    scheme: &Scheme,
    rows: usize,
    cols: usize,
    points: &[Vec<f64>],
    closed: impl Into<crate::polygon::Closure>,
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tail_factor_picks_the_smallest() {
        let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
        // c = (3/2, 1/2): k0 = 2 gives (1 + 3/2)/(1/2) = 5.
        let (k0, _, f) = tail_factor(&[q(3, 2), q(1, 2)]).unwrap();
        assert_eq!((k0, f), (2, q(5, 1)));
        assert!(tail_factor(&[q(1, 1)]).is_none());
        assert!(tail_factor(&[q(0, 1)]).is_some());
    }
}
