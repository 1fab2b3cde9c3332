//! The number types refinement runs on: exact [`BigRational`] (on big integers over a common
//! denominator) and `f64` (for drawing), with one rule-(1) loop for both.

use std::fmt::Debug;

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

use super::Polygon;
use super::rule::{Rules, refine_seq};
use crate::exact::{Exact, to_f64};
use crate::scheme::Scheme;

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
    /// How [`super::refine`] runs once its input is validated: levels `0..=levels` of rule (1).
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
pub(super) trait Ring:
    Clone + Zero + std::ops::Add<Output = Self> + std::ops::Mul<Output = Self>
{
}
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
        let rules = s.rules();
        let d = lcm(&mut rules.iter().flat_map(|r| r.iter()));
        let q = lcm(&mut p.points.iter().flatten());
        let scale = |r: &[BigRational]| -> Vec<BigInt> {
            r.iter().map(|x| x.numer() * (&d / x.denom())).collect()
        };
        let rules = Rules {
            a: rules.iter().map(|r| scale(r)).collect(),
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

/// Points as their reports (for serialising polygons and grids).
#[cfg(feature = "serde")]
pub(super) fn reports<T: Coord>(points: &[Vec<T>]) -> Vec<Vec<T::Report>> {
    points
        .iter()
        .map(|p| p.iter().map(Coord::report).collect())
        .collect()
}
