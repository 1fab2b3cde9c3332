//! Rule (1) on real polygons and its tensor product (5) on real grids, exactly or in `f64`,
//! for schemes of any arity `m ≥ 2` (`m` rules, `f^{k+1}_{m i + e} = Σ_j a_{e,j} f^k_{i+j}`).
//! Below, `2` is `m` for an m-ary scheme.
//!
//! # Parametrisation
//!
//! As in Theorem 1, the vertex `f^k_i` of level `k` sits at parameter `i / 2^k` (`i / m^k`),
//! and `F^k` is the piecewise-linear polygon through the vertices (the bilinear interpolant for
//! grids).
//!
//! - **Closed** (periodic) polygons of `n` points: indices are taken mod `n · 2^k`; level `k`
//!   has `n · 2^k` points and `f^{k+1}_{2i+e} = Σ_m a_{e,m} f^k_{(i+m) mod n_k}`.
//! - **Open** polygons: level `k+1` keeps only the points whose whole stencil exists:
//!   `f^{k+1}_{2i+e}` for `0 ≤ i ≤ n_k − 1 − t`, so `n_{k+1} = 2 (n_k − t)`. Indices are *not*
//!   shifted: `f^{k+1}_{2i}` keeps parameter `2i / 2^{k+1} = i / 2^k`, so the `t` points lost per
//!   level are lost at the right end, and the parameter domain of level `k` is
//!   `[0, (n_k − 1) / 2^k]` (nested for `t ≥ 1`). For arity `m`: `n_{k+1} = m (n_k − t)`.
//!
//! Grids (eq. 5) use the same conventions in each direction: `f^k_{i,j}` at `(i, j) / 2^k`,
//! each direction closed or open on its own ([`Closure`]: a torus, a cylinder either way, or an
//! open patch). Eq. (5) is the same local rule in every case; a closed direction takes its
//! indices mod its length.
//!
//! # Norms
//!
//! Points live in `R^N`; every norm here is the max over points of the max over coordinates
//! (`‖·‖∞` of `R^N` as well as over the index), so Theorem 1 applies coordinate by coordinate.
//!
//! # Size
//!
//! Every request is refused before any work if a level would hold more than [`MAX_POINTS`]
//! points (grid nodes count as points; [`RefineError::TooManyPoints`]), if all levels together
//! would hold more than [`MAX_TOTAL_POINTS`] ([`RefineError::TooMuchOutput`]), or if more than
//! [`MAX_LEVELS`] levels are asked for ([`RefineError::TooManyLevels`]; an open polygon of
//! `2t` points keeps `2t` points forever, so the point caps alone do not bound the work). The
//! caps count points, so they hold for every arity: a closed level grows like `m^k`, and the
//! counts are computed (saturating) before any work.

//! # Layout
//!
//! - `coord`: the number types ([`Coord`]: exact rationals, `f64`);
//! - `rule`: eq. (1) once along one sequence, shared by curves and by both directions of eq. (5);
//! - `size`: the caps, checked before any work;
//! - `curve`: [`Polygon`] and [`refine`] (eq. 1);
//! - `grid`: [`Grid`] and [`refine_grid`] (eq. 5);
//! - `closure`: which directions are periodic ([`Closure`]).

mod closure;
mod coord;
mod curve;
mod grid;
mod rule;
mod size;

pub use closure::Closure;
pub use coord::Coord;
pub use curve::{Polygon, refine, refine_f64, refine_step, try_refine_f64};
pub use grid::{Grid, refine_grid};

/// The largest number of points (or grid nodes) one level may hold: `2^20`.
pub const MAX_POINTS: usize = 1 << 20;

/// The largest number of points (or grid nodes) all levels of one refinement may hold
/// together: `2^21` (a closed polygon at the per-level cap fits).
pub const MAX_TOTAL_POINTS: usize = 1 << 21;

/// The most refinement steps one request may ask for: 64 (a closed polygon reaches
/// [`MAX_POINTS`] after at most 20; only open polygons that stop growing get further).
pub const MAX_LEVELS: usize = 64;

/// Why a refinement was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum RefineError {
    /// No points.
    #[error("the polygon has no points")]
    Empty,
    /// Points of dimension 0.
    #[error("points need at least one coordinate")]
    NoCoordinates,
    /// A point whose dimension differs from the first point's.
    #[error("point {index} has {dim} coordinates but point 0 has {expected}")]
    Ragged {
        /// 0-based index of the point (row-major for grids).
        index: usize,
        /// Its number of coordinates.
        dim: usize,
        /// The first point's.
        expected: usize,
    },
    /// A level would exceed [`MAX_POINTS`].
    #[error(
        "level {level} would hold {points} points, above the cap of {cap} (2^20): ask for fewer levels or a smaller polygon"
    )]
    TooManyPoints {
        /// The first level too large.
        level: usize,
        /// Its number of points (saturating).
        points: usize,
        /// [`MAX_POINTS`].
        cap: usize,
    },
    /// An open polygon too short for the stencil (`t + 1` points are needed per step).
    #[error(
        "an open polygon of {points} points at level {level} is too short for one more step: rule (1) needs t + 1 = {needed} consecutive points"
    )]
    TooShort {
        /// The level that could not be refined.
        level: usize,
        /// Its number of points (in the direction that ran out, for grids).
        points: usize,
        /// `t + 1`.
        needed: usize,
    },
    /// All levels together would exceed [`MAX_TOTAL_POINTS`].
    #[error(
        "levels 0..={levels} would hold {points} points in all, above the cap of {cap} (2^21): ask for fewer levels or a smaller polygon"
    )]
    TooMuchOutput {
        /// The last level asked for.
        levels: usize,
        /// Points of levels `0..=levels` together (saturating).
        points: usize,
        /// [`MAX_TOTAL_POINTS`].
        cap: usize,
    },
    /// More than [`MAX_LEVELS`] levels.
    #[error("{levels} levels asked for, above the cap of {cap}: ask for at most {cap}")]
    TooManyLevels {
        /// Levels asked for.
        levels: usize,
        /// [`MAX_LEVELS`].
        cap: usize,
    },
    /// A grid whose row count times column count does not match its data.
    #[error("a grid of {rows} x {cols} nodes needs {expected} points, got {got}")]
    GridShape {
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
        /// `rows · cols`.
        expected: usize,
        /// Points given.
        got: usize,
    },
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bounds::gamma;
    use crate::measure::measure_curve;
    use crate::scheme::Scheme;
    use num_rational::BigRational;

    fn q(n: i64, d: i64) -> BigRational {
        BigRational::new(n.into(), d.into())
    }

    #[test]
    fn t_zero_scheme_keeps_theorem_1() {
        // a0 = a1 = (1): every point is doubled; the odd midpoint error is −Δ/2.
        let s = Scheme::new(vec![q(1, 1)], vec![q(1, 1)], crate::scheme::Pad::Refuse).unwrap();
        assert_eq!(gamma(&s), q(1, 2));
        for closed in [true, false] {
            let p =
                Polygon::new(vec![vec![q(0, 1)], vec![q(3, 1)], vec![q(1, 1)]], closed).unwrap();
            let m = measure_curve(&s, &refine(&s, &p, 3).unwrap());
            assert!(m.theorem1_violations().is_empty(), "closed = {closed}");
        }
    }

    #[test]
    fn open_polygons_measure_inside_their_domain() {
        let s = crate::presets::preset("dfh4")
            .unwrap()
            .scheme::<&str>(&[])
            .unwrap();
        let pts: Vec<Vec<f64>> = (0..12).map(|i| vec![f64::from(i * i % 7)]).collect();
        let p = Polygon::new(pts, false).unwrap();
        let l = refine(&s, &p, 3).unwrap();
        assert_eq!(
            l.iter().map(|x| x.points.len()).collect::<Vec<_>>(),
            [12, 18, 30, 54]
        );
        let m = measure_curve(&s, &l);
        assert!(m.theorem1_violations().is_empty());
        assert!(
            m.levels
                .iter()
                .all(|x| x.limit_lower.is_none() && x.limit_upper.is_some())
        );
    }

    #[test]
    fn refusals_are_clear() {
        let s = crate::presets::preset("chaikin")
            .unwrap()
            .scheme::<&str>(&[])
            .unwrap();
        let ragged = Polygon::new(vec![vec![0.0, 1.0], vec![2.0]], true).unwrap_err();
        assert_eq!(
            ragged.to_string(),
            "point 1 has 1 coordinates but point 0 has 2"
        );
        let dfh4 = crate::presets::preset("dfh4")
            .unwrap()
            .scheme::<&str>(&[])
            .unwrap();
        let p = Polygon::new(vec![vec![0.0]; 4], false).unwrap(); // 4 points, then 2(4 − 3) = 2
        let short = refine(&dfh4, &p, 2).unwrap_err();
        assert!(
            short.to_string().contains("level 1 is too short"),
            "{short}"
        );
        assert!(refine_f64(&s, &[], true, 3).is_empty());
    }

    #[cfg(feature = "serde")]
    #[test]
    fn polygons_grids_and_worst_polygons_serialise_with_exact_values() {
        let p = Polygon::new(vec![vec![q(1, 3)], vec![q(1, 2)]], true).unwrap();
        let v = serde_json::to_value(&p).unwrap();
        assert_eq!(v["closed"], true);
        assert_eq!(v["points"][0][0]["exact"], "1/3");
        let g = Grid::new(1, 2, vec![vec![0.5], vec![0.25]], Closure::Rows).unwrap();
        let v = serde_json::to_value(&g).unwrap();
        assert_eq!((v["rows"].clone(), v["cols"].clone()), (1.into(), 2.into()));
        assert_eq!(v["points"][1][0], 0.25);
        assert_eq!(v["closed"], "rows");
        let s = crate::presets::preset("dlm3")
            .unwrap()
            .scheme::<&str>(&[])
            .unwrap();
        let w = crate::worst_case::worst_polygon(&s, 4).unwrap();
        let v = serde_json::to_value(&w).unwrap();
        assert_eq!(v["d"]["exact"], "39/64");
        assert_eq!(v["differences"]["norm"]["exact"], "39/64");
        let n = w.polygon.points.len();
        assert_eq!(v["polygon"]["points"].as_array().unwrap().len(), n);
    }
}
