//! Control polygons and grids, and the β of Theorems 1 and 4 measured from them.
//!
//! Points live in `R^N` for any `N ≥ 1`. The default norm is the max norm, exact; the Euclidean
//! norm is available as a rigorous rational upper bound (every bound of this crate holds for any
//! norm on `R^N`, since the schemes act coordinate-wise with scalar coefficients).
//!
//! # The polygon file format
//!
//! The one reader of the crate (`depth --polygon`, `refine --polygon`) and its writer
//! (`verify --emit-polygon`):
//!
//! ```text
//! # a unit square (comments run from '#' to the end of the line)
//! 0, 0
//! 1 0        # commas, spaces or tabs separate coordinates
//! 1, 1
//! 0 1/1      # exact values: integers, decimals (read exactly), p/q, 2.4e-11
//! ```
//!
//! - One point per line; coordinates separated by commas and/or white space, each an exact
//!   expression ([`crate::expr::parse_value`]: `1/3`, `0.25`, `-2e-3`, `1/2 + 1/3` without
//!   spaces); every point has the same number of coordinates (at least one).
//! - `#` starts a comment. A comment-only line is ignored.
//! - **Blocks.** A truly blank line (nothing but white space) ends a block of points. Blank lines
//!   before the first point, after the last, and repeated blank lines are harmless. A file with
//!   **one** block is a curve ([`PolygonData::Curve`]); a file with **several** blocks is a
//!   surface grid whose rows are the blocks ([`PolygonData::Grid`], all rows equally long).
//!   Commands that take a curve ([`parse_curve`]) refuse a file with several blocks and name the
//!   line where the second one starts, rather than silently joining the rows.
//! - Errors name the line and column (both 1-based).
//!
//! # Closed grids
//!
//! In a grid file, row `i` is the `i`-th block and `p_{i,j}` the `j`-th point of that block.
//! Which directions wrap around is a [`Closure`]: `rows` closes every **row** (each block is a
//! closed curve: `j` wraps, `p_{i,n−1} → p_{i,0}`), `cols` closes every **column** (the last
//! block is followed by the first: `i` wraps, `p_{m−1,j} → p_{0,j}`), `both` makes a torus. A
//! cylinder whose blocks are rings is `rows`; one whose blocks are the generating lines is
//! `cols`. β1, β2, β3 of Theorem 4 then include the wrap-around edges of every closed direction
//! ([`grid_betas`]), and refinement is periodic in exactly those directions
//! ([`crate::refine::Grid`]).

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{Signed, Zero};

use crate::expr::{format_exact, parse_value};

/// A point of `R^N`.
pub type Point = Vec<BigRational>;

/// Why a polygon was refused; the message names the line and column where it applies.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum PolygonError {
    /// A coordinate that does not parse.
    #[error("line {line}, column {column}: coordinate '{text}': {reason}")]
    BadCoordinate {
        /// 1-based line.
        line: usize,
        /// 1-based column of the coordinate.
        column: usize,
        /// The coordinate text.
        text: String,
        /// Why it does not parse.
        reason: String,
    },
    /// A point with a different dimension than the first one.
    #[error(
        "line {line}, column {column}: point has {found} coordinates, but the first point has {expected}"
    )]
    Ragged {
        /// 1-based line.
        line: usize,
        /// 1-based column of the first coordinate beyond or of the point.
        column: usize,
        /// Coordinates found.
        found: usize,
        /// Coordinates expected.
        expected: usize,
    },
    /// A grid row of a different length than the first row.
    #[error("line {line}: grid row {row} has {found} points, but the first row has {expected}")]
    RaggedRow {
        /// 1-based line where the row starts.
        line: usize,
        /// 1-based row number.
        row: usize,
        /// Points found.
        found: usize,
        /// Points expected.
        expected: usize,
    },
    /// A file of several blocks (a surface grid) where a curve was asked for.
    #[error(
        "line {line}: a blank line starts a second block of points, so this file is a surface grid of {rows} rows; a curve takes one block: remove the blank lines between its points"
    )]
    NotACurve {
        /// 1-based line where the second block starts.
        line: usize,
        /// Number of blocks (grid rows).
        rows: usize,
    },
    /// No points at all.
    #[error("the polygon is empty: give at least two points")]
    Empty,
    /// Too few points to have a difference.
    #[error("{0}")]
    TooSmall(String),
}

/// Which norm on `R^N` measures differences.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Norm {
    /// `max_c |x_c|`, exact (default).
    #[default]
    Max,
    /// `sqrt(Σ x_c²)`, as a rational upper bound within a relative `2^-64`.
    Euclidean,
}

/// Which directions of a grid are closed (periodic), or whether a curve is (module docs,
/// *Closed grids*): `i` is the row index (the block of the polygon file), `j` the index within
/// a row.
///
/// `From<bool>`: `true` is [`Closure::Both`] (a closed curve; a grid closed in both directions),
/// `false` is [`Closure::None`]. In JSON a closure is written and read as `true`/`false` (for
/// `both`/`none`) or one of the strings `"none"`, `"rows"`, `"cols"`, `"both"`.
///
/// ```
/// use subdepth_core::polygon::Closure;
/// let c: Closure = "rows".parse().unwrap();
/// assert!(c.wraps_j() && !c.wraps_i());
/// assert_eq!(Closure::from(true), Closure::Both);
/// assert!("ring".parse::<Closure>().unwrap_err().contains("rows, cols, both or none"));
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Closure {
    /// Open in both directions (an open curve).
    #[default]
    None,
    /// Every row closed: `j` wraps (`p_{i,n−1} → p_{i,0}`).
    Rows,
    /// Every column closed: `i` wraps (`p_{m−1,j} → p_{0,j}`).
    Cols,
    /// Closed in both directions (a torus; a closed curve).
    Both,
}

impl Closure {
    /// Whether the row index `i` wraps (columns are closed): Δ¹ and Δ³ gain wrap edges.
    pub fn wraps_i(self) -> bool {
        matches!(self, Closure::Cols | Closure::Both)
    }
    /// Whether the index `j` within a row wraps (rows are closed): Δ² gains wrap edges.
    pub fn wraps_j(self) -> bool {
        matches!(self, Closure::Rows | Closure::Both)
    }
    /// From the two directions: `i` wraps, `j` wraps.
    pub fn from_wraps(wrap_i: bool, wrap_j: bool) -> Self {
        match (wrap_i, wrap_j) {
            (false, false) => Closure::None,
            (false, true) => Closure::Rows,
            (true, false) => Closure::Cols,
            (true, true) => Closure::Both,
        }
    }
    /// `"none"`, `"rows"`, `"cols"` or `"both"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Closure::None => "none",
            Closure::Rows => "rows",
            Closure::Cols => "cols",
            Closure::Both => "both",
        }
    }
}

impl From<bool> for Closure {
    fn from(closed: bool) -> Self {
        if closed { Closure::Both } else { Closure::None }
    }
}

impl std::fmt::Display for Closure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::str::FromStr for Closure {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim() {
            "none" | "false" => Ok(Closure::None),
            "rows" => Ok(Closure::Rows),
            "cols" => Ok(Closure::Cols),
            "both" | "true" => Ok(Closure::Both),
            other => Err(format!(
                "closed: '{other}' is not one of rows, cols, both or none (rows closes every row, i.e. every block of the grid; cols closes every column, i.e. the last block joins the first)"
            )),
        }
    }
}

#[cfg(feature = "serde")]
impl serde::Serialize for Closure {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Closure::None => s.serialize_bool(false),
            Closure::Both => s.serialize_bool(true),
            c => s.serialize_str(c.as_str()),
        }
    }
}

#[cfg(feature = "serde")]
impl<'de> serde::Deserialize<'de> for Closure {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(serde::Deserialize)]
        #[serde(untagged)]
        enum Repr {
            Bool(bool),
            Text(String),
        }
        match Repr::deserialize(d)? {
            Repr::Bool(b) => Ok(b.into()),
            Repr::Text(t) => t.parse().map_err(serde::de::Error::custom),
        }
    }
}

/// A parsed polygon file: a curve's points, or a surface's grid (rows of points).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PolygonData {
    /// Points `p_0, p_1, …`.
    Curve(Vec<Point>),
    /// Rows `p_{i,0}, p_{i,1}, …` for `i = 0, 1, …`.
    Grid(Vec<Vec<Point>>),
}

/// Parses the text format of the module docs. One block of points is a [`PolygonData::Curve`];
/// several blocks separated by blank lines are a [`PolygonData::Grid`] (all rows equally long).
///
/// ```
/// use subdepth_core::polygon::{parse_polygon, PolygonData};
/// let p = parse_polygon("# a square\n0, 0\n1 0\n1,1\n0 1\n").unwrap();
/// assert!(matches!(p, PolygonData::Curve(ref v) if v.len() == 4));
/// let err = parse_polygon("0 0\n1 0 2\n").unwrap_err();
/// assert_eq!(err.to_string(), "line 2, column 5: point has 3 coordinates, but the first point has 2");
/// ```
pub fn parse_polygon(text: &str) -> Result<PolygonData, PolygonError> {
    let mut blocks = parse_blocks(text)?;
    match blocks.len() {
        0 => Err(PolygonError::Empty),
        1 => Ok(PolygonData::Curve(blocks.pop().expect("one").1)),
        _ => {
            let expected = blocks[0].1.len();
            for (row, (line, b)) in blocks.iter().enumerate() {
                if b.len() != expected {
                    return Err(PolygonError::RaggedRow {
                        line: *line,
                        row: row + 1,
                        found: b.len(),
                        expected,
                    });
                }
            }
            Ok(PolygonData::Grid(blocks.into_iter().map(|b| b.1).collect()))
        }
    }
}

/// Parses a curve: the text format of the module docs with exactly one block of points (blank
/// lines only before the first point or after the last). A file of several blocks is refused
/// with [`PolygonError::NotACurve`], which names where the second block starts.
///
/// ```
/// use subdepth_core::polygon::parse_curve;
/// let pts = parse_curve("\n# square\n0, 0\n1 0\n1,1 # top right\n0 1/2\n\n").unwrap();
/// assert_eq!(pts.len(), 4);
/// assert_eq!(pts[3][1].to_string(), "1/2");
/// assert_eq!(parse_curve("0 2.4e-11\n").unwrap()[0][1].to_string(), "3/125000000000");
/// let err = parse_curve("0 0\n1 x\n").unwrap_err();
/// assert!(err.to_string().starts_with("line 2, column 3: coordinate 'x'"));
/// let err = parse_curve("0 0\n1 0\n\n1 1\n").unwrap_err();
/// assert!(err.to_string().starts_with("line 4: a blank line starts a second block of points"));
/// ```
pub fn parse_curve(text: &str) -> Result<Vec<Point>, PolygonError> {
    let mut blocks = parse_blocks(text)?;
    match blocks.len() {
        0 => Err(PolygonError::Empty),
        1 => Ok(blocks.pop().expect("one").1),
        rows => Err(PolygonError::NotACurve {
            line: blocks[1].0,
            rows,
        }),
    }
}

/// The blocks of points of a polygon file, each with the line it starts on.
fn parse_blocks(text: &str) -> Result<Vec<(usize, Vec<Point>)>, PolygonError> {
    let mut blocks: Vec<(usize, Vec<Point>)> = Vec::new();
    let mut current: Vec<Point> = Vec::new();
    let mut current_start = 0usize;
    let mut dim: Option<usize> = None;
    for (ln, raw) in text.lines().enumerate() {
        let line = ln + 1;
        let content = raw.split('#').next().unwrap_or("");
        if content.trim().is_empty() {
            // A comment-only line does not separate rows; a truly blank one does.
            if raw.trim().is_empty() && !current.is_empty() {
                blocks.push((current_start, std::mem::take(&mut current)));
            }
            continue;
        }
        let mut coords = Vec::new();
        let mut cols = Vec::new();
        let mut start: Option<usize> = None;
        let chars: Vec<(usize, char)> = content.char_indices().collect();
        for (idx, &(_, c)) in chars.iter().enumerate() {
            let sep = c == ',' || c.is_whitespace();
            match (sep, start) {
                (false, None) => start = Some(idx),
                (true, Some(s)) => {
                    coords.push(chars[s..idx].iter().map(|x| x.1).collect::<String>());
                    cols.push(s + 1);
                    start = None;
                }
                _ => {}
            }
        }
        if let Some(s) = start {
            coords.push(chars[s..].iter().map(|x| x.1).collect::<String>());
            cols.push(s + 1);
        }
        let mut point = Vec::with_capacity(coords.len());
        for (text, &column) in coords.iter().zip(&cols) {
            let v = parse_value(text).map_err(|e| PolygonError::BadCoordinate {
                line,
                column,
                text: text.clone(),
                reason: e.to_string(),
            })?;
            point.push(v);
        }
        match dim {
            None => dim = Some(point.len()),
            Some(d) if d != point.len() => {
                let column = if point.len() > d {
                    cols[d]
                } else {
                    cols.last().copied().unwrap_or(1)
                };
                return Err(PolygonError::Ragged {
                    line,
                    column,
                    found: point.len(),
                    expected: d,
                });
            }
            _ => {}
        }
        if current.is_empty() {
            current_start = line;
        }
        current.push(point);
    }
    if !current.is_empty() {
        blocks.push((current_start, current));
    }
    Ok(blocks)
}

/// Writes a curve's exact points as polygon-file text (one block, so [`parse_curve`] reads it
/// back), after `#`-prefixed comment lines.
///
/// ```
/// use subdepth_core::polygon::{parse_curve, write_polygon};
/// let pts = parse_curve("0 1/2\n-1 3\n").unwrap();
/// let text = write_polygon(&pts, &["two points"]);
/// assert_eq!(text, "# two points\n0 1/2\n-1 3\n");
/// assert_eq!(parse_curve(&text).unwrap(), pts);
/// ```
pub fn write_polygon(points: &[Point], comments: &[&str]) -> String {
    let mut out = String::new();
    for c in comments {
        for l in c.lines() {
            out.push_str("# ");
            out.push_str(l);
            out.push('\n');
        }
    }
    for p in points {
        out.push_str(&point_strings(p).join(" "));
        out.push('\n');
    }
    out
}

/// Writes a grid's exact points as polygon-file text: one block per row, rows separated by a
/// blank line, so [`parse_polygon`] reads it back as a [`PolygonData::Grid`]; after
/// `#`-prefixed comment lines.
///
/// ```
/// use subdepth_core::polygon::{parse_polygon, write_grid, PolygonData};
/// let PolygonData::Grid(g) = parse_polygon("0\n1/2\n\n1\n3\n").unwrap() else { panic!() };
/// let text = write_grid(&g, &["a 2 x 2 grid"]);
/// assert_eq!(text, "# a 2 x 2 grid\n0\n1/2\n\n1\n3\n");
/// assert_eq!(parse_polygon(&text).unwrap(), PolygonData::Grid(g));
/// ```
pub fn write_grid(rows: &[Vec<Point>], comments: &[&str]) -> String {
    let mut out = write_polygon(&[], comments);
    for (i, r) in rows.iter().enumerate() {
        if i > 0 {
            out.push('\n');
        }
        out.push_str(&write_polygon(r, &[]));
    }
    out
}

/// A rational `r ≥ sqrt(x)` (equal when `x` is the square of a rational), within a relative
/// `2^-64` of it. `x ≥ 0`.
///
/// ```
/// use subdepth_core::polygon::sqrt_upper;
/// use num_rational::BigRational;
/// let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
/// assert_eq!(sqrt_upper(&q(9, 4)), q(3, 2));
/// let r = sqrt_upper(&q(2, 1));
/// assert!(&r * &r >= q(2, 1) && r < q(141422, 100000));
/// ```
pub fn sqrt_upper(x: &BigRational) -> BigRational {
    if x.is_zero() || x.is_negative() {
        return BigRational::zero();
    }
    let (p, q) = (x.numer(), x.denom());
    let (sp, sq) = (p.sqrt(), q.sqrt());
    if &(&sp * &sp) == p && &(&sq * &sq) == q {
        return BigRational::new(sp, sq);
    }
    // sqrt(p/q) = sqrt(p q · 4^s) / (q 2^s).
    let shift = 64 + (p.bits().max(q.bits()) as usize);
    let m: BigInt = (p * q) << (2 * shift);
    let r = m.sqrt() + 1u32;
    BigRational::new(r, q << shift)
}

/// The norm of a difference vector.
pub fn norm(v: &[BigRational], n: Norm) -> BigRational {
    match n {
        Norm::Max => v
            .iter()
            .map(|x| x.abs())
            .max()
            .unwrap_or_else(BigRational::zero),
        Norm::Euclidean => sqrt_upper(&v.iter().map(|x| x * x).sum()),
    }
}

fn diff_norm(a: &Point, b: &Point, n: Norm) -> BigRational {
    let d: Vec<BigRational> = a.iter().zip(b).map(|(x, y)| y - x).collect();
    norm(&d, n)
}

/// Theorem 1: `β = max_i ‖Δp_i^0‖ = max_i ‖p_{i+1} − p_i‖` (and `‖p_0 − p_{n−1}‖` for a closed
/// polygon).
///
/// ```
/// use subdepth_core::polygon::{parse_polygon, curve_beta, Norm, PolygonData};
/// let PolygonData::Curve(p) = parse_polygon("0 0\n3 4\n3 5").unwrap() else { panic!() };
/// assert_eq!(curve_beta(&p, false, Norm::Max).unwrap().to_string(), "4");
/// assert_eq!(curve_beta(&p, false, Norm::Euclidean).unwrap().to_string(), "5");
/// assert_eq!(curve_beta(&p, true, Norm::Max).unwrap().to_string(), "5");
/// ```
pub fn curve_beta(points: &[Point], closed: bool, n: Norm) -> Result<BigRational, PolygonError> {
    if points.is_empty() {
        return Err(PolygonError::Empty);
    }
    if points.len() < 2 {
        return Err(PolygonError::TooSmall(
            "the polygon has one point: β needs at least two".into(),
        ));
    }
    check_dims(points.iter())?;
    Ok(max_edge(points, closed, |a, b| diff_norm(a, b, n)))
}

/// `max_i dist(p_i, p_{i+1})` over the edges of a polygon (with the closing edge
/// `p_{n−1} → p_0` when `closed`), `0` for fewer than two points: the β of Theorem 1 here and
/// [`crate::refine::Polygon::diff_norm`] at every level, in any number type.
pub(crate) fn max_edge<P, T: PartialOrd + Zero>(
    points: &[P],
    closed: bool,
    dist: impl Fn(&P, &P) -> T,
) -> T {
    let n = points.len();
    let edges = if closed { n } else { n.saturating_sub(1) };
    let mut best = T::zero();
    for i in 0..edges {
        let d = dist(&points[i], &points[(i + 1) % n]);
        if d > best {
            best = d;
        }
    }
    best
}

/// The three edge maxima of Theorem 4 on a `rows × cols` grid (node `(i, j)` is `at(i, j)`),
/// wrapping in `i` and/or `j` as `closed` says: `max dist(p_{i,j}, p_{i+1,j})`,
/// `max dist(p_{i,j}, p_{i,j+1})` and, as printed, `max dist(p_{i,j+1}, p_{i+1,j+1})`. The β1,
/// β2, β3 of [`grid_betas`] and [`crate::refine::Grid::diff_norms`] at every level.
pub(crate) fn max_grid_edges<'a, P: ?Sized + 'a, T: PartialOrd + Zero>(
    rows: usize,
    cols: usize,
    closed: Closure,
    at: impl Fn(usize, usize) -> &'a P,
    dist: impl Fn(&P, &P) -> T,
) -> [T; 3] {
    // Differences exist for i < ri (p_{i+1,j} exists) and j < cj (p_{i,j+1} exists).
    let ri = if closed.wraps_i() {
        rows
    } else {
        rows.saturating_sub(1)
    };
    let cj = if closed.wraps_j() {
        cols
    } else {
        cols.saturating_sub(1)
    };
    let mut out = [T::zero(), T::zero(), T::zero()];
    let mut upd = |k: usize, d: T| {
        if d > out[k] {
            out[k] = d;
        }
    };
    for i in 0..rows {
        for j in 0..cols {
            let (i1, j1) = ((i + 1) % rows, (j + 1) % cols);
            if i < ri {
                upd(0, dist(at(i, j), at(i1, j)));
            }
            if j < cj {
                upd(1, dist(at(i, j), at(i, j1)));
            }
            if i < ri && j < cj {
                upd(2, dist(at(i, j1), at(i1, j1)));
            }
        }
    }
    out
}

fn check_dims<'a>(mut pts: impl Iterator<Item = &'a Point>) -> Result<(), PolygonError> {
    let Some(first) = pts.next() else {
        return Err(PolygonError::Empty);
    };
    if first.is_empty() {
        return Err(PolygonError::TooSmall(
            "points need at least one coordinate".into(),
        ));
    }
    for (i, p) in pts.enumerate() {
        if p.len() != first.len() {
            return Err(PolygonError::Ragged {
                line: i + 2,
                column: 1,
                found: p.len(),
                expected: first.len(),
            });
        }
    }
    Ok(())
}

/// Theorem 4: `β_t = max_{i,j} ‖Δ^{0,t}_{i,j}‖` for a grid `p_{i,j}` (row `i`, column `j`), with
/// `Δ^1 = p_{i+1,j} − p_{i,j}`, `Δ^2 = p_{i,j+1} − p_{i,j}` and, as printed,
/// `Δ^3 = p_{i+1,j+1} − p_{i,j+1}`. Returns `[β1, β2, β3]`.
///
/// Every closed direction ([`Closure`]) adds its wrap-around edges: with `i` wrapping, `Δ^1` and
/// `Δ^3` also take `i = rows − 1` (`p_{0,j} − p_{rows−1,j}`); with `j` wrapping, `Δ^2` also takes
/// `j = cols − 1` and `Δ^3` reads column `0` as column `cols`.
///
/// ```
/// use subdepth_core::polygon::{parse_polygon, grid_betas, Closure, Norm, PolygonData};
/// let PolygonData::Grid(g) = parse_polygon("0 0 0\n0 1 0\n\n1 0 0\n1 1 3").unwrap() else { panic!() };
/// let b = grid_betas(&g, Closure::None, Norm::Max).unwrap();
/// assert_eq!([b[0].to_string(), b[1].to_string(), b[2].to_string()], ["3", "3", "3"]);
/// // Three rows of two equal points at heights 0, 1, 5: the wrap edge 5 → 0 is the largest.
/// let PolygonData::Grid(g) = parse_polygon("0\n0\n\n1\n1\n\n5\n5").unwrap() else { panic!() };
/// let s = |b: [_; 3]| b.map(|x: num_rational::BigRational| x.to_string());
/// assert_eq!(s(grid_betas(&g, Closure::None, Norm::Max).unwrap()), ["4", "0", "4"]);
/// assert_eq!(s(grid_betas(&g, Closure::Rows, Norm::Max).unwrap()), ["4", "0", "4"]);
/// assert_eq!(s(grid_betas(&g, Closure::Cols, Norm::Max).unwrap()), ["5", "0", "5"]);
/// assert_eq!(s(grid_betas(&g, Closure::Both, Norm::Max).unwrap()), ["5", "0", "5"]);
/// ```
pub fn grid_betas(
    grid: &[Vec<Point>],
    closed: Closure,
    n: Norm,
) -> Result<[BigRational; 3], PolygonError> {
    if grid.is_empty() || grid[0].is_empty() {
        return Err(PolygonError::Empty);
    }
    for (row, r) in grid.iter().enumerate() {
        if r.len() != grid[0].len() {
            return Err(PolygonError::RaggedRow {
                line: 0,
                row: row + 1,
                found: r.len(),
                expected: grid[0].len(),
            });
        }
    }
    if grid.len() < 2 || grid[0].len() < 2 {
        return Err(PolygonError::TooSmall(
            "a surface grid needs at least 2 rows of at least 2 points".into(),
        ));
    }
    check_dims(grid.iter().flatten())?;
    Ok(max_grid_edges(
        grid.len(),
        grid[0].len(),
        closed,
        |i, j| &grid[i][j],
        |a, b| diff_norm(a, b, n),
    ))
}

/// A point as exact strings (for reports).
pub fn point_strings(p: &Point) -> Vec<String> {
    p.iter().map(format_exact).collect()
}
