//! `‖F^{fine} − F^{coarse}‖∞` of the piecewise-linear (curves) and bilinear (surfaces, eq. 5)
//! interpolants of two levels of one refinement, at the fine vertices: exact, since the
//! difference is linear between them.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::One;

use crate::refine::{Coord, Grid, Polygon};

/// Linear-interpolation weights of the level-`k` polygon (`n` points) at the level-`k+sh`
/// vertex `big` (parameter `big / m^sh` in level-`k` units): one or two `(index, weight)` pairs,
/// or `None` outside an open polygon.
fn weights<T: Coord>(
    big: usize,
    n: usize,
    closed: bool,
    fracs: &Fracs<T>,
) -> Option<Vec<(usize, T)>> {
    // `m^sh` in u128 when it fits (it need not: an open polygon may stay short for many levels,
    // and then every `big < m^sh`).
    let (i, rem) = match fracs.den {
        Some(den) => ((big as u128 / den) as usize, big as u128 % den),
        None => (0usize, big as u128),
    };
    if rem == 0 {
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
    let (x, one_minus_x) = fracs.get(rem);
    Some(vec![(i0, one_minus_x), (i1, x)])
}

/// `(r / m^sh, 1 − r / m^sh)`: a table for `r = 0..m^sh` built by exact steps when `m^sh` is
/// small, else computed on demand.
struct Fracs<T> {
    m: usize,
    sh: usize,
    /// `m^sh`, if it fits in a `u128`.
    den: Option<u128>,
    table: Vec<(T, T)>,
}

/// The largest `m^sh` whose fractions are tabulated.
const FRAC_TABLE_SIZE: u128 = 1 << 16;

impl<T: Coord> Fracs<T> {
    fn new(m: usize, sh: usize) -> Self {
        let den = u32::try_from(sh)
            .ok()
            .and_then(|e| (m as u128).checked_pow(e));
        let mut table = Vec::new();
        if let Some(size) = den.filter(|d| *d <= FRAC_TABLE_SIZE) {
            table.reserve(size as usize);
            if m == 2 {
                // Dyadic steps are exact in every `T` (also `f64`).
                let step = T::from_rational(&BigRational::new(BigInt::from(1), BigInt::from(size)));
                let mut x = T::zero();
                for _ in 0..size {
                    table.push((x.clone(), T::one() - x.clone()));
                    x = x + step.clone();
                }
            } else {
                // `r / m^sh` rounded once per entry (in `f64`), not accumulated.
                for r in 0..size {
                    let x = BigRational::new(BigInt::from(r), BigInt::from(size));
                    let one_minus = BigRational::one() - &x;
                    table.push((T::from_rational(&x), T::from_rational(&one_minus)));
                }
            }
        }
        Fracs { m, sh, den, table }
    }
    fn get(&self, r: u128) -> (T, T) {
        if let Some(v) = self.table.get(r as usize) {
            return v.clone();
        }
        let x = BigRational::new(
            BigInt::from(r),
            num_traits::pow(BigInt::from(self.m), self.sh),
        );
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

/// `‖F^{fine} − F^{coarse}‖∞` at the fine vertices, fine = coarse refined `sh` levels by a
/// scheme of arity `m`.
pub(super) fn curve_distance<T: Coord>(
    coarse: &Polygon<T>,
    fine: &Polygon<T>,
    m: usize,
    sh: usize,
) -> T {
    curve_distance_upto(coarse, fine, m, sh, fine.points.len())
}

/// [`curve_distance`] over the fine vertices of index `< upto` only.
pub(super) fn curve_distance_upto<T: Coord>(
    coarse: &Polygon<T>,
    fine: &Polygon<T>,
    m: usize,
    sh: usize,
    upto: usize,
) -> T {
    let n = coarse.points.len();
    let fracs = Fracs::<T>::new(m, sh);
    let mut best = T::zero();
    for (big, p) in fine.points.iter().enumerate().take(upto) {
        if let Some(w) = weights::<T>(big, n, coarse.closed, &fracs) {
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

/// `‖F^{fine} − F^{coarse}‖∞` of the bilinear interpolants at the fine nodes (arity `m`).
pub(super) fn grid_distance<T: Coord>(coarse: &Grid<T>, fine: &Grid<T>, m: usize, sh: usize) -> T {
    let fracs = Fracs::<T>::new(m, sh);
    let (wrap_i, wrap_j) = (coarse.closed.wraps_i(), coarse.closed.wraps_j());
    let mut best = T::zero();
    for bi in 0..fine.rows {
        let Some(wi) = weights::<T>(bi, coarse.rows, wrap_i, &fracs) else {
            continue;
        };
        for bj in 0..fine.cols {
            let Some(wj) = weights::<T>(bj, coarse.cols, wrap_j, &fracs) else {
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
