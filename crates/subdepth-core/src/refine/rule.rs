//! Eq. (1) once along one sequence of points, for any arity `m`:
//! `f^{k+1}_{m i + e} = Σ_j a_{e,j} f^k_{i+j}` (`e = 0..m−1`): the step of a curve and of each
//! direction of the tensor product (5).

use num_rational::BigRational;

use super::coord::{Coord, Ring};
use super::size::next_count;
use crate::scheme::Scheme;

/// The `m` rules of eq. (1) converted once into `T`.
#[derive(Clone, Debug)]
pub(super) struct Rules<T> {
    /// `a_0 … a_{m−1}`, each of length `t + 1`.
    pub(super) a: Vec<Vec<T>>,
    pub(super) t: usize,
}

impl<T> Rules<T> {
    /// The arity `m`.
    pub(super) fn arity(&self) -> usize {
        self.a.len()
    }
}

impl<T: Coord> Rules<T> {
    pub(super) fn new(s: &Scheme) -> Self {
        let conv = |r: &[BigRational]| r.iter().map(T::from_rational).collect();
        Rules {
            a: s.rules().iter().map(|r| conv(r)).collect(),
            t: s.t(),
        }
    }
}

/// One application of rule (1) along a sequence of `n` points given by `get(i)`: `m` outputs per
/// window, `m n` points closed, `m (n − t)` open.
pub(super) fn refine_seq<'a, T: Ring + 'a>(
    rules: &Rules<T>,
    n: usize,
    closed: bool,
    dim: usize,
    get: impl Fn(usize) -> &'a [T],
) -> Vec<Vec<T>> {
    let t = rules.t;
    let m = rules.arity();
    let windows = next_count(n, t, closed, m).expect("checked by level_counts") / m;
    let mut out = Vec::with_capacity(m * windows);
    for i in 0..windows {
        for rule in &rules.a {
            let mut p = vec![T::zero(); dim];
            for (j, a) in rule.iter().enumerate() {
                if a.is_zero() {
                    continue;
                }
                for (x, y) in p.iter_mut().zip(get((i + j) % n)) {
                    *x = x.clone() + a.clone() * y.clone();
                }
            }
            out.push(p);
        }
    }
    out
}
