//! Rule (1) on real polygons and its tensor product (5) on real grids, exactly or in `f64`.
//!
//! # Parametrisation
//!
//! As in Theorem 1, the vertex `f^k_i` of level `k` sits at parameter `i / 2^k`, and `F^k` is
//! the piecewise-linear polygon through the vertices (the bilinear interpolant for grids).
//!
//! - **Closed** (periodic) polygons of `n` points: indices are taken mod `n · 2^k`; level `k`
//!   has `n · 2^k` points and `f^{k+1}_{2i+e} = Σ_m a_{e,m} f^k_{(i+m) mod n_k}`.
//! - **Open** polygons: level `k+1` keeps only the points whose whole stencil exists:
//!   `f^{k+1}_{2i+e}` for `0 ≤ i ≤ n_k − 1 − t`, so `n_{k+1} = 2 (n_k − t)`. Indices are *not*
//!   shifted: `f^{k+1}_{2i}` keeps parameter `2i / 2^{k+1} = i / 2^k`, so the `t` points lost per
//!   level are lost at the right end, and the parameter domain of level `k` is
//!   `[0, (n_k − 1) / 2^k]` (nested for `t ≥ 1`).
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
//! `2t` points keeps `2t` points forever, so the point caps alone do not bound the work).

use std::fmt::Debug;

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

use crate::exact::{Exact, to_f64};
use crate::polygon::{Closure, max_edge, max_grid_edges};
use crate::scheme::Scheme;

/// The largest number of points (or grid nodes) one level may hold: `2^20`.
pub const MAX_POINTS: usize = 1 << 20;

/// The largest number of points (or grid nodes) all levels of one refinement may hold
/// together: `2^21` (a closed polygon at the per-level cap fits).
pub const MAX_TOTAL_POINTS: usize = 1 << 21;

/// The most refinement steps one request may ask for: 64 (a closed polygon reaches
/// [`MAX_POINTS`] after at most 20; only open polygons that stop growing get further).
pub const MAX_LEVELS: usize = 64;

/// A number the refinement runs on: exact [`BigRational`] or `f64` (for drawing).
///
/// One implementation of rule (1), eq. (5) and the measurements serves both.
pub trait Coord: Clone + PartialOrd + Debug + Signed {
    /// How a value of this type appears in a serialised report ([`Exact`] or `f64`).
    type Report: Clone + Debug + PartialEq;
    /// The coefficient `q` (a mask entry) in this type.
    fn from_rational(q: &BigRational) -> Self;
    /// The value for a report.
    fn report(&self) -> Self::Report;
    /// How [`refine`] runs once its input is validated: levels `0..=levels` of rule (1).
    ///
    /// The default applies rule (1) in `Self`. Exact rationals override it to run the *same*
    /// rule-(1) code on big integers over a common denominator (`f^k = N^k / (Q D^k)`, `D` the
    /// rules' common denominator), which avoids a gcd per operation.
    fn refine_levels(s: &Scheme, p: &Polygon<Self>, levels: usize) -> Vec<Polygon<Self>> {
        refine_levels_in(
            &Rules::<Self>::new(s),
            p,
            levels,
            |x| x.clone(),
            |x| x.clone(),
        )
    }
}

/// What rule (1) needs of a number: a ring.
trait Ring: Clone + Zero + std::ops::Add<Output = Self> + std::ops::Mul<Output = Self> {}
impl<T: Clone + Zero + std::ops::Add<Output = T> + std::ops::Mul<Output = T>> Ring for T {}

/// Levels `0..=levels` of rule (1) computed in the ring `R` with `rules`, converting the points
/// in (`into`) and out (`out_of(value, level)`).
fn refine_levels_in<T: Clone, R: Ring>(
    rules: &Rules<R>,
    p: &Polygon<T>,
    levels: usize,
    into: impl Fn(&T) -> R,
    out_of: impl Fn(&R) -> T,
) -> Vec<Polygon<T>> {
    let dim = p.points.first().map_or(0, Vec::len);
    let mut cur: Vec<Vec<R>> = p
        .points
        .iter()
        .map(|q| q.iter().map(&into).collect())
        .collect();
    let mut out = vec![p.clone()];
    for _ in 0..levels {
        let next = refine_seq(rules, cur.len(), p.closed, dim, |i| &cur[i]);
        cur = next;
        out.push(Polygon {
            points: cur
                .iter()
                .map(|q| q.iter().map(&out_of).collect())
                .collect(),
            closed: p.closed,
        });
    }
    out
}

impl Coord for BigRational {
    type Report = Exact;
    fn from_rational(q: &BigRational) -> Self {
        q.clone()
    }
    fn report(&self) -> Exact {
        Exact(self.clone())
    }
    fn refine_levels(s: &Scheme, p: &Polygon<Self>, levels: usize) -> Vec<Polygon<Self>> {
        use num_integer::Integer;
        let lcm = |xs: &mut dyn Iterator<Item = &BigRational>| {
            xs.fold(BigInt::one(), |l, x| l.lcm(x.denom()))
        };
        let d = lcm(&mut s.a0().iter().chain(s.a1()));
        let q = lcm(&mut p.points.iter().flatten());
        let scale = |r: &[BigRational]| -> Vec<BigInt> {
            r.iter().map(|x| x.numer() * (&d / x.denom())).collect()
        };
        let rules = Rules {
            a: [scale(s.a0()), scale(s.a1())],
            t: s.t(),
        };
        let mut level_den = vec![q.clone()];
        for k in 0..levels {
            let next = &level_den[k] * &d;
            level_den.push(next);
        }
        // Every level shares one denominator; `out_of` cannot see the level, so convert after.
        let ints = refine_levels_in(
            &rules,
            &Polygon {
                points: p
                    .points
                    .iter()
                    .map(|pt| {
                        pt.iter()
                            .map(|x| x * BigRational::from(q.clone()))
                            .collect()
                    })
                    .collect(),
                closed: p.closed,
            },
            levels,
            |x: &BigRational| x.to_integer(),
            |n: &BigInt| BigRational::from(n.clone()),
        );
        ints.into_iter()
            .zip(level_den)
            .map(|(lvl, den)| Polygon {
                points: lvl
                    .points
                    .into_iter()
                    .map(|pt| pt.into_iter().map(|x| x / &den).collect())
                    .collect(),
                closed: lvl.closed,
            })
            .collect()
    }
}

impl Coord for f64 {
    type Report = f64;
    fn from_rational(q: &BigRational) -> Self {
        to_f64(q)
    }
    fn report(&self) -> f64 {
        *self
    }
}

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

/// A control polygon `f^k_i` (eq. 1): points in `R^N`, open or closed (periodic).
#[derive(Clone, Debug, PartialEq)]
pub struct Polygon<T> {
    /// The points `f^k_0, f^k_1, …`, each with `N` coordinates.
    pub points: Vec<Vec<T>>,
    /// Periodic (`f_{i+n} = f_i`) or open.
    pub closed: bool,
}

/// The two rules of eq. (1) converted once into `T`.
#[derive(Clone, Debug)]
struct Rules<T> {
    a: [Vec<T>; 2],
    t: usize,
}

impl<T: Coord> Rules<T> {
    fn new(s: &Scheme) -> Self {
        let conv = |r: &[BigRational]| r.iter().map(T::from_rational).collect();
        Rules {
            a: [conv(s.a0()), conv(s.a1())],
            t: s.t(),
        }
    }
}

fn check_points<T>(points: &[Vec<T>]) -> Result<usize, RefineError> {
    let first = points.first().ok_or(RefineError::Empty)?;
    let dim = first.len();
    if dim == 0 {
        return Err(RefineError::NoCoordinates);
    }
    for (index, p) in points.iter().enumerate() {
        if p.len() != dim {
            return Err(RefineError::Ragged {
                index,
                dim: p.len(),
                expected: dim,
            });
        }
    }
    Ok(dim)
}

/// The number of points of the next level: `2n` closed, `2(n − t)` open (`None` if too short).
fn next_count(n: usize, t: usize, closed: bool) -> Option<usize> {
    if closed {
        Some(2 * n)
    } else if n > t {
        Some(2 * (n - t))
    } else {
        None
    }
}

/// Point counts of levels `0..=levels` (one direction), checked against the cap and the stencil.
fn level_counts(
    n0: usize,
    other: usize,
    t: usize,
    closed: bool,
    levels: usize,
) -> Result<Vec<usize>, RefineError> {
    if levels > MAX_LEVELS {
        return Err(RefineError::TooManyLevels {
            levels,
            cap: MAX_LEVELS,
        });
    }
    let mut counts = vec![n0];
    let mut n = n0;
    for level in 1..=levels {
        n = next_count(n, t, closed).ok_or(RefineError::TooShort {
            level: level - 1,
            points: n,
            needed: t + 1,
        })?;
        let total = n.saturating_mul(other);
        if total > MAX_POINTS {
            return Err(RefineError::TooManyPoints {
                level,
                points: total,
                cap: MAX_POINTS,
            });
        }
        counts.push(n);
    }
    Ok(counts)
}

/// Refuses a refinement whose levels together exceed [`MAX_TOTAL_POINTS`].
fn check_total(levels: usize, counts: impl Iterator<Item = usize>) -> Result<(), RefineError> {
    let points = counts.fold(0usize, usize::saturating_add);
    if points > MAX_TOTAL_POINTS {
        return Err(RefineError::TooMuchOutput {
            levels,
            points,
            cap: MAX_TOTAL_POINTS,
        });
    }
    Ok(())
}

/// One application of rule (1) along a sequence of `n` points given by `get(i)`.
fn refine_seq<'a, T: Ring + 'a>(
    rules: &Rules<T>,
    n: usize,
    closed: bool,
    dim: usize,
    get: impl Fn(usize) -> &'a [T],
) -> Vec<Vec<T>> {
    let t = rules.t;
    let m = next_count(n, t, closed).expect("checked by level_counts") / 2;
    let mut out = Vec::with_capacity(2 * m);
    for i in 0..m {
        for rule in &rules.a {
            let mut p = vec![T::zero(); dim];
            for (mm, a) in rule.iter().enumerate() {
                if a.is_zero() {
                    continue;
                }
                for (x, y) in p.iter_mut().zip(get((i + mm) % n)) {
                    *x = x.clone() + a.clone() * y.clone();
                }
            }
            out.push(p);
        }
    }
    out
}

impl<T: Coord> Polygon<T> {
    /// A polygon, checking that every point has the same positive number of coordinates.
    pub fn new(points: Vec<Vec<T>>, closed: bool) -> Result<Self, RefineError> {
        check_points(&points)?;
        Ok(Polygon { points, closed })
    }

    /// `N`, the number of coordinates of each point.
    pub fn dim(&self) -> usize {
        self.points.first().map_or(0, Vec::len)
    }

    /// `‖Δf^k‖∞ = max_i ‖f_{i+1} − f_i‖∞` (the wrap-around edge included when closed).
    pub fn diff_norm(&self) -> T {
        max_edge(&self.points, self.closed, |a, b| dist(b, a))
    }
}

/// `‖p − q‖∞` in `R^N`.
fn dist<T: Coord>(p: &[T], q: &[T]) -> T {
    let mut best = T::zero();
    for (x, y) in p.iter().zip(q) {
        let d = (x.clone() - y.clone()).abs();
        if d > best {
            best = d;
        }
    }
    best
}

/// Eq. (1), one step: `f^{k+1}_{2i+e} = Σ_{m=0}^{t} a_{e,m} f^k_{i+m}`.
///
/// Closed polygons double their point count; open ones keep `2 (n − t)` points (see the module
/// docs for their parameters).
///
/// ```
/// use subdepth_core::{presets::preset, refine::{Polygon, refine_step}};
/// let chaikin = preset("chaikin").unwrap().scheme::<&str>(&[]).unwrap();
/// let p = Polygon::new(vec![vec![0.0], vec![4.0], vec![8.0]], false).unwrap();
/// let q = refine_step(&chaikin, &p).unwrap();
/// assert_eq!(q.points, vec![vec![1.0], vec![3.0], vec![5.0], vec![7.0]]);
/// ```
pub fn refine_step<T: Coord>(s: &Scheme, p: &Polygon<T>) -> Result<Polygon<T>, RefineError> {
    Ok(refine(s, p, 1)?.pop().expect("two levels"))
}

/// Eq. (1), `levels` steps: the polygons of levels `0..=levels` (level 0 is `p` itself).
///
/// Refused before any work if a level would exceed [`MAX_POINTS`], all levels together
/// [`MAX_TOTAL_POINTS`], `levels` [`MAX_LEVELS`], or an open polygon runs out of points.
///
/// ```
/// use subdepth_core::{presets::preset, refine::{Polygon, refine}};
/// let chaikin = preset("chaikin").unwrap().scheme::<&str>(&[]).unwrap();
/// // Two points of an open polygon stay two points at every level: the level cap answers.
/// let p = Polygon::new(vec![vec![0.0], vec![1.0]], false).unwrap();
/// let err = refine(&chaikin, &p, 1_000_000).unwrap_err();
/// assert!(err.to_string().contains("above the cap of 64"), "{err}");
/// ```
///
/// ```
/// use subdepth_core::{presets::preset, refine::{Polygon, refine}};
/// use num_rational::BigRational;
/// let dlm3 = preset("dlm3").unwrap().scheme::<&str>(&[]).unwrap();
/// let q = |n: i64| vec![BigRational::from_integer(n.into())];
/// let square = Polygon::new(vec![q(0), q(1), q(0), q(1)], true).unwrap();
/// let levels = refine(&dlm3, &square, 3).unwrap();
/// assert_eq!(levels[3].points.len(), 32);
/// ```
pub fn refine<T: Coord>(
    s: &Scheme,
    p: &Polygon<T>,
    levels: usize,
) -> Result<Vec<Polygon<T>>, RefineError> {
    check_points(&p.points)?;
    let counts = level_counts(p.points.len(), 1, s.t(), p.closed, levels)?;
    check_total(levels, counts.iter().copied())?;
    Ok(T::refine_levels(s, p, levels))
}

/// Eq. (1) in `f64` for drawing: the points of levels `0..=levels`, each a list of points.
///
/// This never fails: levels that cannot be computed (an open polygon that ran out of points, a
/// level above [`MAX_POINTS`], or invalid input such as ragged points) are left out, so the
/// result may hold fewer than `levels + 1` levels (none for invalid input). Use
/// [`try_refine_f64`] to learn why.
///
/// ```
/// use subdepth_core::{presets::preset, refine::refine_f64};
/// let s = preset("chaikin").unwrap().scheme::<&str>(&[]).unwrap();
/// let tri = vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![0.0, 1.0]];
/// let levels = refine_f64(&s, &tri, true, 2);
/// assert_eq!(levels.iter().map(Vec::len).collect::<Vec<_>>(), [3, 6, 12]);
/// assert_eq!(levels[1][0], vec![0.25, 0.0]);
/// ```
pub fn refine_f64(
    scheme: &Scheme,
    points: &[Vec<f64>],
    closed: bool,
    levels: usize,
) -> Vec<Vec<Vec<f64>>> {
    let Ok(p) = Polygon::new(points.to_vec(), closed) else {
        return Vec::new();
    };
    // The deepest level that fits.
    let mut l = levels.min(MAX_LEVELS);
    loop {
        match refine(scheme, &p, l) {
            Ok(v) => return v.into_iter().map(|q| q.points).collect(),
            Err(_) if l > 0 => l -= 1,
            Err(_) => return Vec::new(),
        }
    }
}

/// [`refine_f64`] with the reason when some level cannot be computed.
pub fn try_refine_f64(
    scheme: &Scheme,
    points: &[Vec<f64>],
    closed: bool,
    levels: usize,
) -> Result<Vec<Vec<Vec<f64>>>, RefineError> {
    let p = Polygon::new(points.to_vec(), closed)?;
    Ok(refine(scheme, &p, levels)?
        .into_iter()
        .map(|q| q.points)
        .collect())
}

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
/// Eq. (5) is `f^{k+1}_{2i+e1, 2j+e2} = Σ_p Σ_q a_{e1,p} a_{e2,q} f^k_{i+p, j+q}`; its double
/// sum factorises, so each step applies rule (1) along `i` (for every `j`) and then along `j`:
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
/// let c = Grid::new(2, 3, vec![vec![1.0]; 6], subdepth_core::polygon::Closure::Rows).unwrap();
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
    let rows = level_counts(g.rows, 1, t, wrap_i, levels)?;
    let cols = level_counts(g.cols, 1, t, wrap_j, levels)?;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bounds::gamma;
    use crate::measure::measure_curve;

    fn q(n: i64, d: i64) -> BigRational {
        BigRational::new(n.into(), d.into())
    }

    #[test]
    fn t_zero_scheme_keeps_theorem_1() {
        // a0 = a1 = (1): every point is doubled; the odd midpoint error is −Δ/2.
        let s = Scheme::new(vec![q(1, 1)], vec![q(1, 1)], false).unwrap();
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
}
