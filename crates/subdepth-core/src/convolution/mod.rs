//! Eqs. (8)-(22): the k0-fold convolution norms, by a walk over residue classes.
//!
//! For a mask `d` (the operator `(S u)_j = Σ_n d_{j−2n} u_n`, eq. 8), the k-fold operator has the
//! mask `C^{[k]}` of eq. (10), whose symbol is `d(z) d(z²) … d(z^{2^{k−1}})`, and eq. (15) is
//! `D_k = max_r Σ_n |C^{[k]}_{r + 2^k n}|` over the residues `r mod 2^k` (the set `Σ(k0, N)` of
//! eq. 13 holds one `j` of every residue). Writing `C^{[k]}(z) = C^{[k−1]}(z) · d(z^{2^{k−1}})`,
//! the class `r = r' + 2^{k−1} e` of level `k` is the image of the class `r'` of level `k−1`
//! under one of two fixed maps: `(T_e w)_q = Σ_p d_{e + 2q − p} w_p`. So a depth-first walk over
//! the binary tree of classes gives every level `1..=K` in one pass, in `O(K · |d|)` memory and
//! never materialises the `2^K`-long mask.
//!
//! **Any arity.** For an m-ary operator `(S u)_j = Σ_n d_{j − m n} u_n` (`m ≥ 2`, a scheme of
//! `m` rules), `C^{[k]}(z) = d(z) d(z^m) … d(z^{m^{k−1}})` and
//! `D_k = max_r Σ_n |C^{[k]}_{r + m^k n}|` over the residues `r mod m^k`. The class
//! `r = r' + m^{k−1} e` (`e = 0..m−1`) of level `k` is `T_e` applied to the class `r'` of level
//! `k − 1`, `(T_e w)_q = Σ_p d_{e + m q − p} w_p`: `m` maps per level, `m^k` classes at level
//! `k`, the same `O(K · |d|)` memory. Residues stay `u64` with base-`m` digits, `e_1` the
//! lowest (`r = Σ_l e_l m^{l−1}`), so at most [`max_levels`]`(m)` levels (`m^K ≤ 2^62`; 62 for
//! `m = 2`); requests are capped far lower by [`max_k0`] (`m^k ≤ 2^22` classes). Everything
//! below (backends, threads, parts) is the same for every arity; [`NormsJob::new`] and the
//! functions without `_arity` are the binary case.
//!
//! The walk runs in exact integers (the mask over a common denominator) when an a-priori bound
//! proves that `i128` cannot overflow; the shared product of two `i128` norms is compared
//! exactly in 256 bits. Otherwise it runs in `f64` with a rigorous error bound (see
//! `ErrorModel`: submultiplicative bounds `D_{a+b} ≤ D_a D_b` from exactly computed low levels
//! keep it tight), keeps every class whose norm could be the maximum, and recomputes those
//! exactly along their common prefixes; if too many classes tie, it walks again exactly in
//! 256-bit integers (big integers only past that bound). The result is exact in every case.
//!
//! Natively the tree of classes is split at a shallow level and the subtrees are walked on
//! several threads; their results are merged in depth-first order, so every thread count gives
//! the same norms and residues (the first class met depth-first: the smallest digit-reversed
//! residue, see [`walk_order`]). On `wasm32` the walk is single-threaded and stepped.
//!
//! Several masks can be walked together (the surface case, eqs. 16-22): the same residue class
//! `j` of each, which also gives the paper's shared-`j` products of Table 7.
//!
//! The files: `scalar` (the integer and float types, one step `T_e`, the a-priori bound),
//! `walk` (the depth-first walk, what it keeps, the split into subtrees and threads), `check`
//! (the `f64` error model and the exact re-check of candidates), `job` ([`NormsJob`] and its
//! stages), `parts` ([`NormsJob::part`] and [`merge_levels`], for workers sharing no memory).

use std::sync::atomic::{AtomicUsize, Ordering as AtomicOrdering};

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::One;

use crate::job::Job;

mod check;
mod job;
mod scalar;
mod walk;

pub use job::NormsJob;
use scalar::{IntMask, apply};

/// The norms of one level `k` of the walk.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LevelNorms {
    /// The level `k` (number of convolutions, the paper's `k0`).
    pub k: usize,
    /// For each mask: `max_r Σ_n |C^{[k]}_{r+2^k n}|` (eqs. 15, 21, 22); for a walk of arity
    /// `m`, `max_r Σ_n |C^{[k]}_{r+m^k n}|`.
    pub sup: Vec<BigRational>,
    /// For each mask: a residue `r mod 2^k` (`mod m^k` for arity `m`) attaining `sup`: the
    /// first one the depth-first walk meets, whatever the backend, the number of threads or
    /// parts, i.e. the one with the smallest [`walk_order`] (for `m = 2` the smallest
    /// bit-reversed residue).
    pub argmax: Vec<u64>,
    /// With two or more masks: `max_r (Σ_n |C^{[k],0}_{r+2^k n}|)(Σ_n |C^{[k],1}_{r+2^k n}|)`
    /// for the first two (`m^k` for arity `m`), the shared-`j` product that reproduces Table 7,
    /// and a residue attaining it (chosen as `argmax`).
    pub shared: Option<(BigRational, u64)>,
}

/// Which arithmetic a [`NormsJob`] walked in (every result is exact whichever it was).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Backend {
    /// Exact `i128` integers over the common denominator (an a-priori bound proved no overflow;
    /// the shared product is compared in 256 bits).
    Int128,
    /// Exact 256-bit integers (the `i128` bound failed, the 256-bit one holds): used when the
    /// `f64` pass leaves too many tied classes.
    Wide,
    /// `f64` with a rigorous error bound, then exact re-computation of the candidate classes.
    FloatThenExact,
    /// As `Wide`, but past 256 bits: an exact big-integer walk.
    BigInt,
}

impl Backend {
    /// A short name: `i128`, `i256`, `float+exact` or `bigint`.
    pub fn as_str(self) -> &'static str {
        match self {
            Backend::Int128 => "i128",
            Backend::Wide => "i256",
            Backend::FloatThenExact => "float+exact",
            Backend::BigInt => "bigint",
        }
    }
}

pub use crate::job::JobStatus;

mod parts;
pub(crate) use parts::better;
// For the m-ary merge of `Constants` parts (`constants/parts.rs`).
#[allow(unused_imports)]
pub(crate) use parts::better_arity;
pub use parts::{merge_levels, merge_levels_arity};

/// The most levels a binary [`NormsJob`] walks (residues are `u64` paths): [`max_levels`]`(2)`.
pub const MAX_LEVELS: usize = 62;

/// The largest arity `m` a [`NormsJob`] walks ([`NormsError::BadArity`] past it): far above
/// every published scheme (`m ≤ 8` or so), and small enough that a split tree keeps a few
/// hundred subtrees and `max_k0(m) ≥ 4`.
pub const MAX_ARITY: usize = 64;

/// The largest `k` with `m^k ≤ 2^bits` (0 for `m < 2`).
pub(crate) fn levels_within(arity: usize, bits: u32) -> usize {
    if arity < 2 {
        return 0;
    }
    let (limit, m) = (1u128 << bits, arity as u128);
    let (mut k, mut p) = (0usize, m);
    while p <= limit {
        k += 1;
        p *= m;
    }
    k
}

/// The most levels a [`NormsJob`] of arity `m` walks: the largest `K` with `m^K ≤ 2^62`, so
/// that residues `r < m^K` (base-`m` digits in a `u64`), `m^K` and the node count
/// `m + … + m^K < 2 m^K` all fit in 64 bits. [`MAX_LEVELS`] = 62 for `m = 2`; 39 for `m = 3`,
/// 31 for `m = 4`, 26 for `m = 5`; 0 for `m < 2`.
///
/// ```
/// use subdepth_core::convolution::{MAX_LEVELS, max_levels};
/// assert_eq!(max_levels(2), MAX_LEVELS);
/// assert_eq!(max_levels(3), 39);
/// ```
pub fn max_levels(arity: usize) -> usize {
    levels_within(arity, 62)
}

/// The cap on `k0` for requests of arity `m`: the largest `k` with `m^k ≤ 2^22`, so the
/// deepest level never has more than `2^22` residue classes (about `2^23` nodes walked), the
/// binary [`crate::constants::MAX_K0`] = 22 for every arity. Per `m`: 2 → 22, 3 → 13, 4 → 11,
/// 5 → 9, 6 → 8, 7 → 7, 8 → 7, 16 → 5, 64 → 3; 0 for `m < 2`.
///
/// ```
/// use subdepth_core::convolution::max_k0;
/// assert_eq!(max_k0(2), subdepth_core::constants::MAX_K0);
/// assert_eq!((max_k0(3), max_k0(4), max_k0(5)), (13, 11, 9));
/// ```
pub fn max_k0(arity: usize) -> usize {
    levels_within(arity, crate::constants::MAX_K0 as u32)
}

/// The position of `residue` in the depth-first order of the walk of arity `m` among the
/// residues of one level: its base-`m` digits reversed (`e_1`, the step taken at level 1,
/// becomes the most significant), over [`max_levels`]`(m)` digits; for `m = 2`
/// `residue.reverse_bits()`. The walk, its parts and [`merge_levels_arity`] break ties for the
/// smaller value.
///
/// ```
/// use subdepth_core::convolution::walk_order;
/// // Level 2 of a ternary walk meets r = 0, 3, 6, 1, 4, 7, 2, 5, 8 in this order.
/// let mut r: Vec<u64> = (0..9).collect();
/// r.sort_by_key(|&r| walk_order(r, 3));
/// assert_eq!(r, [0, 3, 6, 1, 4, 7, 2, 5, 8]);
/// ```
pub fn walk_order(residue: u64, arity: usize) -> u64 {
    if arity == 2 {
        return residue.reverse_bits();
    }
    let m = arity.max(2) as u64;
    let (mut r, mut key) = (residue, 0u64);
    for _ in 0..max_levels(arity) {
        key = key.wrapping_mul(m).wrapping_add(r % m);
        r /= m;
    }
    key
}

/// Why a [`NormsJob`] was not built.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum NormsError {
    /// More than [`MAX_LEVELS`] levels asked for.
    #[error("k_max must be at most {MAX_LEVELS} (got {0}); residues are 64-bit paths")]
    TooDeep(usize),
    /// No mask to walk.
    #[error("at least one mask is needed")]
    NoMasks,
    /// An arity `m < 2` or above [`MAX_ARITY`] ([`NormsJob::try_new_arity`]).
    #[error("the arity must be between 2 and {MAX_ARITY} (got {0})")]
    BadArity(usize),
    /// More than [`max_levels`]`(arity)` levels asked for, `arity > 2` (binary: [`TooDeep`](Self::TooDeep)).
    #[error(
        "k_max must be at most {max} for arity {arity} (got {k_max}); residues are 64-bit paths (arity^k_max <= 2^62)"
    )]
    TooDeepForArity {
        /// The levels asked for.
        k_max: usize,
        /// The arity `m`.
        arity: usize,
        /// [`max_levels`]`(arity)`.
        max: usize,
    },
    /// A part `index` of `count` with `index ≥ count` or `count = 0` ([`NormsJob::part`]).
    #[error("part {index} of {count} does not exist (parts are 0..count, count at least 1)")]
    BadPart {
        /// The part asked for.
        index: usize,
        /// The number of parts.
        count: usize,
    },
    /// Parts that do not come from one job ([`merge_levels`]): what does not fit.
    #[error("the parts do not fit together: {0}")]
    PartsMismatch(String),
}

static DEFAULT_THREADS: AtomicUsize = AtomicUsize::new(0);

/// Sets the number of threads new jobs use by default (`0`: automatic, see
/// [`default_threads`]). The CLI's `--threads N` calls this once.
pub fn set_default_threads(n: usize) {
    DEFAULT_THREADS.store(n, AtomicOrdering::Relaxed);
}

/// The number of threads a new [`NormsJob`] walks with: the value given to
/// [`set_default_threads`], else the `SUBDEPTH_THREADS` or `RAYON_NUM_THREADS` environment
/// variable, else every core. Always 1 on `wasm32` (no threads there; the job is stepped).
pub fn default_threads() -> usize {
    if cfg!(target_arch = "wasm32") {
        return 1;
    }
    let set = DEFAULT_THREADS.load(AtomicOrdering::Relaxed);
    if set > 0 {
        return set;
    }
    for var in ["SUBDEPTH_THREADS", "RAYON_NUM_THREADS"] {
        if let Some(n) = std::env::var(var)
            .ok()
            .and_then(|v| v.trim().parse::<usize>().ok())
            .filter(|&n| n > 0)
        {
            return n;
        }
    }
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// `n / d^k`: an integer norm of level `k` over the mask's common denominator.
fn ratio(n: BigInt, d: &BigInt, k: usize) -> BigRational {
    BigRational::new(n, num_traits::pow(d.clone(), k))
}

/// Exact class vector of `mask` at level `k` for residue `r` of arity `m` (base-`m` digits of
/// `r`, `e_1` lowest: `r mod m^k`), as integers over `denom^k`.
fn class_ints(m: &IntMask, k: usize, r: u64, arity: usize) -> Vec<BigInt> {
    let d = m.to::<BigInt>(arity);
    let mut w = vec![BigInt::one()];
    let mut out = Vec::new();
    let mut rest = r;
    for _ in 0..k {
        let e = (rest % arity as u64) as usize;
        rest /= arity as u64;
        apply(e, &d, &w, &mut out);
        std::mem::swap(&mut w, &mut out);
    }
    w
}

/// The coefficients `C^{[k]}_{r + 2^k q}`, `q = 0, 1, …`, of the residue class `r` of the k-fold
/// mask (eq. 10), exactly. Their absolute sum is the class's term of eq. (15).
///
/// ```
/// use subdepth_core::convolution::class_coefficients;
/// use num_rational::BigRational;
/// let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
/// // d = (1, 1): C^{[2]}(z) = (1 + z)(1 + z²) = 1 + z + z² + z³, class 3 holds only z³.
/// assert_eq!(class_coefficients(&[q(1, 1), q(1, 1)], 2, 3), vec![q(1, 1)]);
/// ```
pub fn class_coefficients(mask: &[BigRational], k: usize, r: u64) -> Vec<BigRational> {
    class_coefficients_arity(mask, 2, k, r)
}

/// The m-ary analogue of [`class_coefficients`]: `C^{[k]}_{r + m^k q}`, `q = 0, 1, …`, with
/// `C^{[k]}(z) = d(z) d(z^m) … d(z^{m^{k−1}})` and `m = arity`, exactly (`r` is taken
/// `mod m^k`). Their absolute sum is the class's term of `D_k = max_r Σ_n |C^{[k]}_{r+m^k n}|`.
///
/// ```
/// use subdepth_core::convolution::class_coefficients_arity;
/// use num_rational::BigRational;
/// let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
/// // d = (1, 2): C^{[2]}(z) = (1 + 2z)(1 + 2z³) = 1 + 2z + 2z³ + 4z⁴; mod 9, class 4 is 4z⁴.
/// assert_eq!(class_coefficients_arity(&[q(1, 1), q(2, 1)], 3, 2, 4), vec![q(4, 1)]);
/// assert_eq!(class_coefficients_arity(&[q(1, 1), q(2, 1)], 3, 2, 2), vec![]);
/// ```
///
/// # Panics
///
/// If `arity < 2` (a caller's bug; [`NormsJob::try_new_arity`] checks requests).
pub fn class_coefficients_arity(
    mask: &[BigRational],
    arity: usize,
    k: usize,
    r: u64,
) -> Vec<BigRational> {
    assert!(arity >= 2, "the arity must be at least 2 (got {arity})");
    let m = IntMask::new(mask);
    let scale = num_traits::pow(m.denom.clone(), k);
    class_ints(&m, k, r, arity)
        .into_iter()
        .map(|c| BigRational::new(c, scale.clone()))
        .collect()
}

/// The sups of eq. (15) for one mask, levels `1..=k_max`, exactly.
///
/// ```
/// use subdepth_core::convolution::sup_norms;
/// use num_rational::BigRational;
/// let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
/// let d = sup_norms(&[q(1, 2), q(1, 4), q(0, 1), q(1, 4)], 2);
/// assert_eq!(d, vec![q(1, 2), q(1, 4)]);
/// ```
///
/// # Panics
///
/// If `k_max > 62` ([`NormsJob::try_new`]).
pub fn sup_norms(mask: &[BigRational], k_max: usize) -> Vec<BigRational> {
    sup_norms_arity(mask, 2, k_max)
}

/// The m-ary analogue of [`sup_norms`]: `D_k = max_r Σ_n |C^{[k]}_{r+m^k n}|` over
/// `r mod m^k`, levels `1..=k_max`, exactly (`m = arity`).
///
/// ```
/// use subdepth_core::convolution::sup_norms_arity;
/// use num_rational::BigRational;
/// let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
/// // The ternary 2-point interpolating scheme's difference mask: D_k = 3^-k.
/// let d = sup_norms_arity(&[q(1, 3), q(1, 3), q(1, 3)], 3, 3);
/// assert_eq!(d, vec![q(1, 3), q(1, 9), q(1, 27)]);
/// ```
///
/// # Panics
///
/// If the arity or `k_max` is out of range ([`NormsJob::try_new_arity`] returns the error).
pub fn sup_norms_arity(mask: &[BigRational], arity: usize, k_max: usize) -> Vec<BigRational> {
    NormsJob::try_new_arity(&[mask.to_vec()], k_max, arity)
        .unwrap_or_else(|e| panic!("{e}"))
        .finish()
        .into_iter()
        .map(|l| l.sup.into_iter().next().expect("one mask"))
        .collect()
}

#[cfg(test)]
mod tests;
