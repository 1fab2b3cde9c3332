//! The tail `‖F^∞ − F^L‖∞` beyond the deepest level refined (Theorem 1 with the sound
//! constants, eq. 15 on the eq-7 mask; `F_j G_j` for surfaces) and the limit enclosure it gives.

use num_rational::BigRational;
use num_traits::One;

use super::TAIL_K0;
use super::interpolation::{curve_distance, curve_distance_upto};
use crate::bounds::gamma;
use crate::constants::{Mode, curve_constants, surface_constants};
use crate::refine::{Coord, Polygon};
use crate::scheme::Scheme;

/// The best geometric tail factor from contraction constants `c_1..c_K` (`c_0 = 1`).
pub(super) fn tail_factor(c: &[BigRational]) -> Option<(usize, BigRational, BigRational)> {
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
    let c = curve_constants(s, Mode::Sound, TAIL_K0).expect("TAIL_K0 is valid");
    tail_factor(&c.into_iter().map(|c| c.d.0).collect::<Vec<_>>())
}

/// `Σ_{j≥0} s_j` for surfaces (sound `F G`), with its `k0` and `F_{k0} G_{k0}`.
pub fn surface_tail_factor(s: &Scheme) -> Option<(usize, BigRational, BigRational)> {
    let c = surface_constants(s, Mode::Sound, TAIL_K0).expect("TAIL_K0 is valid");
    tail_factor(&c.into_iter().map(|c| c.f_times_g.0).collect::<Vec<_>>())
}

/// `‖F^∞ − F^k‖∞` enclosed from the deepest level `L` of `levels` alone:
/// `[‖F^L − F^k‖∞ − tail, ‖F^L − F^k‖∞ + tail]` (the lower end clamped at 0), or `None` without
/// a sound tail bound. Cheaper than [`super::measure_curve`] when only one level matters.
///
/// The lower end needs vertices where the limit exists: every vertex of a closed polygon; for
/// an open polygon with `t ≥ 1`, whose parameter domain `[0, (n_k − 1)/2^k]` shrinks by
/// `(2t − 1)/2^{k+1}` per level to `[0, (n_L − 2t)/2^L]`, the level-`L` vertices of index
/// `≤ n_L − 2t`; otherwise (`t = 0`, or no such vertex) it is `None`. For arity `m` the domain
/// `[0, (n_k − 1)/m^k]` shrinks by `(t − 1 + 1/m)/m^k` per level to
/// `[0, (n_L − m t/(m − 1))/m^L]`: the vertices of index `≤ n_L − ⌈m t/(m − 1)⌉`.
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
    let m = s.arity();
    let tail = g * levels[deepest].diff_norm() * T::from_rational(&f);
    let deep = if k == deepest {
        T::zero()
    } else {
        curve_distance(&levels[k], &levels[deepest], m, deepest - k)
    };
    let t = s.t();
    let n_l = levels[deepest].points.len();
    // The limit's domain ends at `(n_L − m t/(m − 1)) / m^L`: vertices of index `≤ n_L − lost`.
    let lost = (m * t).div_ceil(m - 1);
    let inside = if levels[0].closed {
        Some(deep.clone())
    } else if t >= 1 && n_l >= lost {
        Some(if k == deepest {
            T::zero()
        } else {
            curve_distance_upto(&levels[k], &levels[deepest], m, deepest - k, n_l - lost + 1)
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
