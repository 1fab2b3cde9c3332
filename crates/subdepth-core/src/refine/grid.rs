//! Surfaces: the grid of eq. (5) and its refinement, the tensor product of rule (1) along `i`
//! and then along `j`.

use super::closure::Closure;
use super::coord::Coord;
use super::curve::dist;
use super::rule::{Rules, refine_seq};
use super::size::{check_points, check_total, level_counts};
use super::{MAX_POINTS, RefineError};
use crate::beta::max_grid_edges;
use crate::scheme::Scheme;

/// A grid `f^k_{i,j}` of points in `R^N` (eq. 5), row-major: node `(i, j)` is
/// `points[i * cols + j]`; `i` is the first direction (rule index `p` in eq. 5), `j` the second.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid<T> {
    /// Number of nodes in the first direction (`i`).
    pub rows: usize,
    /// Number of nodes in the second direction (`j`).
    pub cols: usize,
    /// The nodes, row-major.
    pub points: Vec<Vec<T>>,
    /// Which directions are periodic: [`Closure::wraps_i`] for the first (`i`, rows of the
    /// polygon file), [`Closure::wraps_j`] for the second (`j`, within a row).
    pub closed: Closure,
}

/// As `{"rows", "cols", "points": [[…], …] (row-major), "closed"}`, each coordinate as its
/// report (`{"exact", "value"}` for exact grids, a number for `f64`).
#[cfg(feature = "serde")]
impl<T: Coord> serde::Serialize for Grid<T>
where
    T::Report: serde::Serialize,
{
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = s.serialize_struct("Grid", 4)?;
        st.serialize_field("rows", &self.rows)?;
        st.serialize_field("cols", &self.cols)?;
        st.serialize_field("points", &super::coord::reports(&self.points))?;
        st.serialize_field("closed", &self.closed)?;
        st.end()
    }
}

impl<T: Coord> Grid<T> {
    /// A grid, checking its shape and that every node has the same positive dimension.
    /// `closed` is a [`Closure`] or a `bool` (`true`: both directions, `false`: neither).
    pub fn new(
        rows: usize,
        cols: usize,
        points: Vec<Vec<T>>,
        closed: impl Into<Closure>,
    ) -> Result<Self, RefineError> {
        let closed = closed.into();
        if rows.checked_mul(cols) != Some(points.len()) {
            return Err(RefineError::GridShape {
                rows,
                cols,
                expected: rows.saturating_mul(cols),
                got: points.len(),
            });
        }
        check_points(&points)?;
        Ok(Grid {
            rows,
            cols,
            points,
            closed,
        })
    }

    /// Node `(i, j)`.
    pub fn at(&self, i: usize, j: usize) -> &[T] {
        &self.points[i * self.cols + j]
    }

    /// The differences of Theorem 4, `[‖Δ^1‖∞, ‖Δ^2‖∞, ‖Δ^3‖∞]`:
    /// `Δ^1_{i,j} = f_{i+1,j} − f_{i,j}`, `Δ^2_{i,j} = f_{i,j+1} − f_{i,j}`,
    /// `Δ^3_{i,j} = f_{i+1,j+1} − f_{i,j+1}` (wrapping in each closed direction).
    pub fn diff_norms(&self) -> [T; 3] {
        max_grid_edges(
            self.rows,
            self.cols,
            self.closed,
            |i, j| self.at(i, j),
            |a, b| dist(b, a),
        )
    }
}

/// Eq. (5), `levels` steps: the grids of levels `0..=levels`, periodic in the directions
/// `g.closed` names and open (losing `t` nodes per level at the far end) in the others.
///
/// Eq. (5) is `f^{k+1}_{2i+e1, 2j+e2} = Σ_p Σ_q a_{e1,p} a_{e2,q} f^k_{i+p, j+q}` (for arity
/// `m`: `f^{k+1}_{m i+e1, m j+e2}`, `e1, e2 = 0..m−1`, the tensor product of two copies of the
/// m-ary scheme); its double sum factorises, so each step applies rule (1) along `i` (for every `j`) and then along `j`:
/// the same numbers, `O(t)` instead of `O(t²)` work per node.
///
/// ```
/// use subdepth_core::{presets::preset, refine::{Grid, refine_grid}};
/// let s = preset("chaikin").unwrap().scheme::<&str>(&[]).unwrap();
/// let g = Grid::new(2, 2, vec![vec![0.0], vec![0.0], vec![0.0], vec![4.0]], false).unwrap();
/// let l = refine_grid(&s, &g, 1).unwrap();
/// assert_eq!((l[1].rows, l[1].cols), (2, 2));
/// assert_eq!(l[1].at(0, 0), [0.25]); // (3/4, 1/4) ⊗ (3/4, 1/4) picks 1/16 of 4
/// // A cylinder: rows closed (j wraps), columns open.
/// let c = Grid::new(2, 3, vec![vec![1.0]; 6], subdepth_core::refine::Closure::Rows).unwrap();
/// let l = refine_grid(&s, &c, 2).unwrap();
/// assert_eq!((l[2].rows, l[2].cols), (2, 12));
/// ```
pub fn refine_grid<T: Coord>(
    s: &Scheme,
    g: &Grid<T>,
    levels: usize,
) -> Result<Vec<Grid<T>>, RefineError> {
    let dim = check_points(&g.points)?;
    let t = s.t();
    let (wrap_i, wrap_j) = (g.closed.wraps_i(), g.closed.wraps_j());
    let m = s.arity();
    let rows = level_counts(g.rows, 1, t, wrap_i, m, levels)?;
    let cols = level_counts(g.cols, 1, t, wrap_j, m, levels)?;
    check_total(
        levels,
        rows.iter().zip(&cols).map(|(r, c)| r.saturating_mul(*c)),
    )?;
    for (level, (r, c)) in rows.iter().zip(&cols).enumerate() {
        let total = r.saturating_mul(*c);
        if total > MAX_POINTS {
            return Err(RefineError::TooManyPoints {
                level,
                points: total,
                cap: MAX_POINTS,
            });
        }
    }
    let rules = Rules::<T>::new(s);
    let mut out = vec![g.clone()];
    for _ in 0..levels {
        let cur = out.last().expect("level 0");
        let (r, c) = (cur.rows, cur.cols);
        // Along i, column by column: half[j][i2].
        let mut half: Vec<Vec<Vec<T>>> = Vec::with_capacity(c);
        for j in 0..c {
            half.push(refine_seq(&rules, r, wrap_i, dim, |i| cur.at(i, j)));
        }
        let r2 = half.first().map_or(0, Vec::len);
        // Along j, row by row.
        let half = &half;
        let points: Vec<Vec<T>> = (0..r2)
            .flat_map(|i| refine_seq(&rules, c, wrap_j, dim, move |j| &half[j][i]))
            .collect();
        let c2 = points.len() / r2.max(1);
        out.push(Grid {
            rows: r2,
            cols: c2,
            points,
            closed: g.closed,
        });
    }
    Ok(out)
}
