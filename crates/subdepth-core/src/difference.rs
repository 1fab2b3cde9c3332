//! The difference rules `b0`, `b1` (eq. 3) and the interleaved masks of eq. (4) and eq. (7).
//!
//! With `Δf^k_i = f^k_{i+1} − f^k_i`, rule (1) gives exactly
//! `Δf^{k+1}_{2i+e} = Σ_{m=0}^{t} b_{e,m} Δf^k_{i+m}` (e = 0, 1). As a subdivision operator
//! `(S u)_j = Σ_n d_{j−2n} u_n` this is the *reversed* interleaving of eq. (7), up to an even shift,
//! which permutes residue classes and so changes no norm. The eq. (4) interleaving is what the
//! paper's Table 1 was computed with; it is the true operator only for k0 = 1 or for schemes
//! symmetric in the right way.

use num_rational::BigRational;
use num_traits::Zero;

use crate::scheme::Scheme;

/// Eq. (3): `b_{0,m} = Σ_{l=0}^{m} (a_{0,l} − a_{1,l})`, `b_{1,m} = a_{0,m} − b_{0,m}`.
///
/// Returns `[b0, b1]`, each of length `t + 1` (`b_{0,t} = 0` by eq. 2).
///
/// ```
/// use subdepth_core::{presets::preset, difference::difference_rules};
/// let [b0, b1] = difference_rules(&preset("chaikin").unwrap().scheme::<&str>(&[]).unwrap());
/// assert_eq!(b0.iter().map(|x| x.to_string()).collect::<Vec<_>>(), ["1/2", "0"]);
/// assert_eq!(b1.iter().map(|x| x.to_string()).collect::<Vec<_>>(), ["1/4", "1/4"]);
/// ```
pub fn difference_rules(s: &Scheme) -> [Vec<BigRational>; 2] {
    let mut b0 = Vec::with_capacity(s.t() + 1);
    let mut acc = BigRational::zero();
    for (x, y) in s.a0().iter().zip(s.a1()) {
        acc += x - y;
        b0.push(acc.clone());
    }
    let b1 = s.a0().iter().zip(&b0).map(|(a, b)| a - b).collect();
    [b0, b1]
}

/// Interleaves two rules as in eq. (4): `(r0_0, r1_0, r0_1, r1_1, …)`.
pub fn interleave(r0: &[BigRational], r1: &[BigRational]) -> Vec<BigRational> {
    r0.iter()
        .zip(r1)
        .flat_map(|(x, y)| [x.clone(), y.clone()])
        .collect()
}

/// Interleaves two rules reversed, as in eq. (7): `(r0_t, r1_t, r0_{t−1}, r1_{t−1}, …)`.
pub fn interleave_reversed(r0: &[BigRational], r1: &[BigRational]) -> Vec<BigRational> {
    r0.iter()
        .rev()
        .zip(r1.iter().rev())
        .flat_map(|(x, y)| [x.clone(), y.clone()])
        .collect()
}

/// Eq. (4): the curve mask `d_{2m} = b_{0,m}`, `d_{2m+1} = b_{1,m}` (paper mode, Table 1).
pub fn eq4_mask(s: &Scheme) -> Vec<BigRational> {
    let [b0, b1] = difference_rules(s);
    interleave(&b0, &b1)
}

/// Eq. (7): the mask `f_{2r} = a_{0,t−r}`, `f_{2r+1} = a_{1,t−r}` of the scheme itself.
///
/// It is the mask of rule (1) as an operator `(S u)_j = Σ_n f_{j−2n} u_n` (up to an even shift).
pub fn eq7_f_mask(s: &Scheme) -> Vec<BigRational> {
    interleave_reversed(s.a0(), s.a1())
}

/// Eq. (7): the mask `d_{2s} = b_{0,t−s}`, `d_{2s+1} = b_{1,t−s}`: the true difference operator.
pub fn eq7_d_mask(s: &Scheme) -> Vec<BigRational> {
    let [b0, b1] = difference_rules(s);
    interleave_reversed(&b0, &b1)
}
