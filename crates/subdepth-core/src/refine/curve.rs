//! Curves: the control polygon of eq. (1) and its refinement, exactly or in `f64`.

use super::coord::Coord;
use super::size::{check_points, check_total, level_counts};
use super::{MAX_LEVELS, RefineError};
use crate::beta::max_edge;
use crate::scheme::Scheme;

/// A control polygon `f^k_i` (eq. 1): points in `R^N`, open or closed (periodic).
#[derive(Clone, Debug, PartialEq)]
pub struct Polygon<T> {
    /// The points `f^k_0, f^k_1, …`, each with `N` coordinates.
    pub points: Vec<Vec<T>>,
    /// Periodic (`f_{i+n} = f_i`) or open.
    pub closed: bool,
}

/// As `{"points": [[…], …], "closed": bool}`, each coordinate as its report (`{"exact", "value"}`
/// for exact polygons, a number for `f64`).
#[cfg(feature = "serde")]
impl<T: Coord> serde::Serialize for Polygon<T>
where
    T::Report: serde::Serialize,
{
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = s.serialize_struct("Polygon", 2)?;
        st.serialize_field("points", &super::coord::reports(&self.points))?;
        st.serialize_field("closed", &self.closed)?;
        st.end()
    }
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
pub(super) fn dist<T: Coord>(p: &[T], q: &[T]) -> T {
    let mut best = T::zero();
    for (x, y) in p.iter().zip(q) {
        let d = (x.clone() - y.clone()).abs();
        if d > best {
            best = d;
        }
    }
    best
}

/// Eq. (1), one step: `f^{k+1}_{2i+e} = Σ_{m=0}^{t} a_{e,m} f^k_{i+m}`; for a scheme of arity
/// `m`, `f^{k+1}_{m i + e} = Σ_j a_{e,j} f^k_{i+j}`, `e = 0..m−1`.
///
/// Closed polygons multiply their point count by `m`; open ones keep `m (n − t)` points (see the
/// module docs for their parameters).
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
/// Refused before any work if a level would exceed [`MAX_POINTS`](super::MAX_POINTS), all levels together
/// [`MAX_TOTAL_POINTS`](super::MAX_TOTAL_POINTS), `levels` [`MAX_LEVELS`], or an open polygon runs out of points.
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
    let counts = level_counts(p.points.len(), 1, s.t(), p.closed, s.arity(), levels)?;
    check_total(levels, counts.iter().copied())?;
    Ok(T::refine_levels(s, p, levels))
}

/// Eq. (1) in `f64` for drawing: the points of levels `0..=levels`, each a list of points.
///
/// This never fails: levels that cannot be computed (an open polygon that ran out of points, a
/// level above [`MAX_POINTS`](super::MAX_POINTS), or invalid input such as ragged points) are left out, so the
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
