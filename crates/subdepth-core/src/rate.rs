//! The rate bracket: the asymptotic contraction rate `ρ = lim_k D_k^{1/k}` of the difference
//! operator, bracketed from both sides with exact arithmetic.
//!
//! # The class maps
//!
//! The residue-class walk of [`crate::convolution`] moves a class vector `w` (the coefficients
//! `C^{[k]}_{r + 2^k q}`, `q = 0, 1, …`) to level `k + 1` by one of two maps,
//! `(T_e w)_q = Σ_p d_{e + 2q − p} w_p` (`e = 0, 1`). With `L = |d|`, the space `R^L` (vectors of
//! length `L`, zero-padded) is invariant under both maps and nothing is cut off, so they are
//! `L × L` matrices, [`class_maps`]. Starting the walk at the unit vector `δ_p` instead of
//! `δ_0` gives the class `r − p` of the same level, shifted; so every column of the product
//! `T_w = T_{e_k} ⋯ T_{e_1}` is one class of level `k`, and
//!
//! `D_k = max_{|w| = k} ‖T_w‖_1` (the largest column sum, eq. 15),
//!
//! in the mode's mask (eq. 4 in paper mode, eq. 7 in sound mode). Hence `D_k` is
//! submultiplicative in both modes and `ρ = lim_k D_k^{1/k} = inf_k D_k^{1/k}` is the joint
//! spectral radius of `{T_0, T_1}`.
//!
//! # The bracket
//!
//! - **Upper**: `ρ ≤ min_{k ≤ K} D_k^{1/k}` (exact `D_k`; the k-th root rounded **up** to a
//!   dyadic rational).
//! - **Lower**: for every word `w` of length `j`, `ρ(T_w)^{1/j} ≤ ρ`, because
//!   `ρ(T_w)^m ≤ ‖T_w^m‖_1 ≤ D_{jm}`. A rigorous, exact lower bound of `ρ(T_w)`: the eigenvalues
//!   `λ_i` of `P = T_w` satisfy `|tr(P^n)| = |Σ λ_i^n| ≤ L ρ(P)^n`, so
//!   `ρ(P) ≥ (|tr(P^n)| / L)^{1/n}`, from the exact integer trace of `P^n` (`n = 2^p`). The root is
//!   rounded **down** to a dyadic rational. The maximum is taken over the Lyndon words (one per
//!   cyclic class of aperiodic words) of length `≤ max_len`. The factor `L^{1/n}` is the price of
//!   this simple route (for the default words of length 4 and `n = 256`, `L^{1/(4n)}` is below `0.5 %` for `L ≤ 128`); the bound is that
//!   tight only when the leading eigenvalues do not cancel in the trace; when they do (a complex
//!   pair, `±λ`), it stays valid but is loose.
//!
//! ```
//! use subdepth_core::rate::{rate_bracket, RateOptions};
//! use subdepth_core::convolution::sup_norms;
//! use num_rational::BigRational;
//! let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
//! // Chaikin's true difference mask: D_k = 2^-k, so ρ = 1/2.
//! let d = vec![q(0, 1), q(1, 4), q(1, 2), q(1, 4)];
//! let b = rate_bracket(&d, &sup_norms(&d, 4), &RateOptions::default());
//! assert!(b.lower.0 <= q(1, 2) && q(1, 2) <= b.upper.0);
//! assert!(b.upper.value() - b.lower.value() < 1e-3);
//! ```

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero, pow};

use crate::exact::Exact;

/// How much work the lower bound may do.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RateOptions {
    /// The longest word `e_1 … e_j` whose product's spectral radius is bounded (`≤ 8`).
    pub max_len: usize,
    /// `p` of the trace power `n = 2^p` (`≤ 12`).
    pub power_log2: u32,
}

impl Default for RateOptions {
    /// Words up to length 4, `n = 2^8`.
    fn default() -> Self {
        RateOptions {
            max_len: 4,
            power_log2: 8,
        }
    }
}

/// Bits after the binary point of the rounded roots.
const ROOT_BITS: usize = 32;

/// The bracket `lower ≤ ρ ≤ upper` of the joint spectral radius of the class maps (module docs).
#[derive(Clone, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RateBracket {
    /// A rational `≤ max_w (|tr(T_w^n)| / L)^{1/(n|w|)} ≤ ρ` (rounded down).
    pub lower: Exact,
    /// The word `e_1 … e_j` (as `"011"`; map indices `0-9a-f` for arity `m > 2`) attaining
    /// `lower`, or `null` when every trace vanished.
    pub lower_word: Option<String>,
    /// `n`, the power of the traces.
    pub power: u64,
    /// The longest word tried.
    pub max_len: usize,
    /// A rational `≥ min_k D_k^{1/k} ≥ ρ` (rounded up).
    pub upper: Exact,
    /// The `k` attaining `min_k D_k^{1/k}`.
    pub upper_k: usize,
    /// `D_{upper_k}`, exactly.
    pub upper_d: Exact,
}

/// The two class maps `T_0`, `T_1` of a mask as `L × L` matrices, `(T_e)_{q,p} = d_{e + 2q − p}`
/// (module docs): the maps of the residue-class walk of eq. (15).
///
/// ```
/// use subdepth_core::rate::class_maps;
/// use num_rational::BigRational;
/// let q = |n: i64| BigRational::from_integer(n.into());
/// let [t0, t1] = class_maps(&[q(1), q(2)]);
/// assert_eq!(t0, vec![vec![q(1), q(0)], vec![q(0), q(2)]]);
/// assert_eq!(t1, vec![vec![q(2), q(1)], vec![q(0), q(0)]]);
/// ```
pub fn class_maps(d: &[BigRational]) -> [Vec<Vec<BigRational>>; 2] {
    let [t0, t1]: [Vec<Vec<BigRational>>; 2] =
        maps_of(d, 2).try_into().expect("two maps for arity 2");
    [t0, t1]
}

/// The `m` class maps `T_0 … T_{m−1}` of the residue-class walk of an arity-`m` mask (eq. 15 for
/// arity `m`, residues mod `m^k`): `(T_e)_{q,p} = d_{e + m q − p}`, `L × L` with `L = |d|`
/// (`R^L` is invariant: `(T_e w)_q ≠ 0` needs `m q < 2L − 1`).
///
/// ```
/// use subdepth_core::rate::class_maps_of_arity;
/// use num_rational::BigRational;
/// let q = |n: i64| BigRational::from_integer(n.into());
/// let t = class_maps_of_arity(&[q(1), q(2), q(3)], 3);
/// assert_eq!(t.len(), 3);
/// assert_eq!(t[1][1], vec![q(0), q(0), q(3)]); // (T_1)_{1,p} = d_{4 − p}
/// ```
pub fn class_maps_of_arity(d: &[BigRational], m: usize) -> Vec<Vec<Vec<BigRational>>> {
    maps_of(d, m)
}

fn maps_of<T: Clone + Zero>(d: &[T], m: usize) -> Vec<Vec<Vec<T>>> {
    let l = d.len();
    let entry = |e: usize, q: usize, p: usize| -> T {
        let i = (e + m * q) as i64 - p as i64;
        if i >= 0 && (i as usize) < l {
            d[i as usize].clone()
        } else {
            T::zero()
        }
    };
    (0..m)
        .map(|e| {
            (0..l)
                .map(|q| (0..l).map(|p| entry(e, q, p)).collect())
                .collect()
        })
        .collect()
}

/// The Lyndon words over `{0, 1}` of lengths `1..=max_len`: one per cyclic class of aperiodic
/// words (every periodic product's spectral radius is that of one of them, up to powers).
pub fn lyndon_words(max_len: usize) -> Vec<Vec<u8>> {
    lyndon_words_over(2, max_len)
}

/// The Lyndon words over `{0, …, m−1}` (`2 ≤ m ≤ 16`) of lengths `1..=max_len`, at most
/// `m^max_len ≤ 2^20` words enumerated.
///
/// ```
/// use subdepth_core::rate::lyndon_words_over;
/// // Necklace counts of aperiodic ternary words: 3, 3, 8.
/// let w = lyndon_words_over(3, 3);
/// assert_eq!((1..=3).map(|j| w.iter().filter(|x| x.len() == j).count()).collect::<Vec<_>>(), [3, 3, 8]);
/// ```
pub fn lyndon_words_over(m: usize, max_len: usize) -> Vec<Vec<u8>> {
    let m = m.clamp(2, 16);
    let mut out = Vec::new();
    let mut count = 1usize;
    for j in 1..=max_len {
        count = count.saturating_mul(m);
        if count > 1 << 20 {
            break;
        }
        for code in 0..count {
            let mut c = code;
            let w: Vec<u8> = (0..j)
                .map(|_| {
                    let e = (c % m) as u8;
                    c /= m;
                    e
                })
                .collect();
            let smaller_than_rotations = (1..j).all(|s| {
                let rot: Vec<u8> = w[s..].iter().chain(&w[..s]).copied().collect();
                w < rot
            });
            if smaller_than_rotations {
                out.push(w);
            }
        }
    }
    out
}

type Mat = Vec<Vec<BigInt>>;

fn mat_mul(a: &Mat, b: &Mat) -> Mat {
    let n = a.len();
    let mut c = vec![vec![BigInt::zero(); n]; n];
    for i in 0..n {
        for (k, aik) in a[i].iter().enumerate() {
            if aik.is_zero() {
                continue;
            }
            for j in 0..n {
                if !b[k][j].is_zero() {
                    c[i][j] += aik * &b[k][j];
                }
            }
        }
    }
    c
}

/// The letter of a map index in a word: `0-9`, then `a-f`.
fn letter(e: u8) -> char {
    char::from_digit(u32::from(e), 16).expect("m ≤ 16")
}

/// `tr(A²)` without forming `A²`.
fn trace_of_square(a: &Mat) -> BigInt {
    let mut t = BigInt::zero();
    for (i, row) in a.iter().enumerate() {
        for (k, aik) in row.iter().enumerate() {
            let aki = &a[k][i];
            if !aik.is_zero() && !aki.is_zero() {
                t += aik * aki;
            }
        }
    }
    t
}

/// `floor(x^{1/k})` for `x ≥ 0`, as a dyadic rational with [`ROOT_BITS`] bits: a lower bound.
fn root_down(x: &BigRational, k: usize) -> BigRational {
    if !x.is_positive() {
        return BigRational::zero();
    }
    let scale = BigInt::one() << (ROOT_BITS * k);
    let xs = (x.numer() * &scale).div_floor(x.denom());
    let a = xs.nth_root(k as u32);
    BigRational::new(a, BigInt::one() << ROOT_BITS)
}

/// `x^{1/k}` rounded up to a dyadic rational with [`ROOT_BITS`] bits: an upper bound.
fn root_up(x: &BigRational, k: usize) -> BigRational {
    if !x.is_positive() {
        return BigRational::zero();
    }
    let scale = BigInt::one() << (ROOT_BITS * k);
    let xs = (x.numer() * &scale).div_ceil(x.denom());
    let mut a = xs.nth_root(k as u32);
    if pow(a.clone(), k) < xs {
        a += 1u32;
    }
    BigRational::new(a, BigInt::one() << ROOT_BITS)
}

/// `min_k D_k^{1/k}` decided exactly (`D_a^{1/a} < D_b^{1/b}` iff `D_a^b < D_b^a`): the `k`.
fn best_k(norms: &[BigRational]) -> usize {
    let mut best = 1usize;
    for k in 2..=norms.len() {
        let (a, b) = (best, k);
        if pow(norms[b - 1].clone(), a) < pow(norms[a - 1].clone(), b) {
            best = k;
        }
    }
    best
}

/// The rate bracket of a mask (module docs), given its exact `D_1..D_K` (eq. 15 on the same
/// mask, `K ≥ 1`).
///
/// # Panics
///
/// If `norms` is empty.
pub fn rate_bracket(d: &[BigRational], norms: &[BigRational], opts: &RateOptions) -> RateBracket {
    rate_bracket_of_arity(d, 2, norms, opts)
}

/// [`rate_bracket`] for a mask of arity `m` (`2 ≤ m ≤ 16`; `norms` the `D_k` of eq. 15 with
/// residues mod `m^k`): the joint spectral radius of the `m` maps of [`class_maps_of_arity`].
/// The words are cut to the longest length `j ≤ opts.max_len` with `m^j ≤ 2^{max_len}`, so the
/// lower bound costs about as much as the binary one (`max_len` in the result says how long).
///
/// ```
/// use subdepth_core::rate::{rate_bracket_of_arity, RateOptions};
/// use num_rational::BigRational;
/// let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
/// // The ternary 2-point scheme's difference mask: every class sums to 1/3, D_k = 3^-k, ρ = 1/3.
/// let d = vec![q(0, 1), q(0, 1), q(0, 1), q(1, 3), q(1, 3), q(1, 3)];
/// let norms = vec![q(1, 3), q(1, 9)];
/// let b = rate_bracket_of_arity(&d, 3, &norms, &RateOptions::default());
/// assert!(b.lower.0 <= q(1, 3) && q(1, 3) <= b.upper.0);
/// assert_eq!(b.upper_k, 1);
/// ```
///
/// # Panics
///
/// If `norms` is empty.
pub fn rate_bracket_of_arity(
    d: &[BigRational],
    m: usize,
    norms: &[BigRational],
    opts: &RateOptions,
) -> RateBracket {
    assert!(!norms.is_empty(), "at least D_1");
    let m = m.clamp(2, 16);
    let k = best_k(norms);
    let upper = root_up(&norms[k - 1], k);
    let mut max_len = opts.max_len.clamp(1, 8);
    while max_len > 1 && m.pow(max_len as u32) > 1 << opts.max_len.clamp(1, 8) {
        max_len -= 1;
    }
    let p = opts.power_log2.clamp(1, 12);
    let n = 1u64 << p;
    // Integer matrices M_e = den · T_e.
    let den = d.iter().fold(BigInt::one(), |acc, x| acc.lcm(x.denom()));
    let ints: Vec<BigInt> = d.iter().map(|x| x.numer() * (&den / x.denom())).collect();
    let maps: Vec<Mat> = maps_of(&ints, m);
    let dim = BigInt::from(d.len().max(1));
    let mut lower = BigRational::zero();
    let mut lower_word = None;
    for w in lyndon_words_over(m, max_len) {
        // T_w = T_{e_j} ⋯ T_{e_1}: e_1 is applied first.
        let mut prod = maps[w[0] as usize].clone();
        for &e in &w[1..] {
            prod = mat_mul(&maps[e as usize], &prod);
        }
        let mut a = prod;
        for _ in 1..p {
            a = mat_mul(&a, &a);
        }
        let t = trace_of_square(&a).abs();
        if t.is_zero() {
            continue;
        }
        // ρ(T_w)^{1/j} ≥ (t / dim)^{1/(n j)} / den.
        let j = w.len();
        let x = BigRational::new(t, dim.clone());
        let b = root_down(&x, n as usize * j) / BigRational::from(den.clone());
        if b > lower {
            lower = b;
            lower_word = Some(w.iter().map(|e| letter(*e)).collect());
        }
    }
    RateBracket {
        lower: Exact(lower),
        lower_word,
        power: n,
        max_len,
        upper: Exact(upper),
        upper_k: k,
        upper_d: Exact(norms[k - 1].clone()),
    }
}

#[cfg(test)]
mod tests;
