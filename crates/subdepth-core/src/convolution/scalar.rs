//! The arithmetic of the walk: the scalar types (exact `i128`, 256-bit and big integers, and
//! `f64`), one step `T_e` of the class recursion of eq. (10) for `m` maps per level, and the
//! a-priori bound that picks the narrowest exact type.

use std::cmp::Ordering;

use ethnum::{I256, U256};
use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};

use super::Backend;

pub(super) trait Scalar: Clone + Default + PartialOrd + Send + Sync {
    fn unit() -> Self;
    fn mul_add(acc: &mut Self, a: &Self, b: &Self);
    fn add_abs(acc: &mut Self, x: &Self);
}

/// An exact integer type of the walk.
pub(super) trait ExactScalar: Scalar + Ord {
    fn to_big(&self) -> BigInt;
    fn from_big(x: &BigInt) -> Option<Self>;
    /// `a·b` against `c·d` for non-negative values below the walk's bound, exactly.
    fn cmp_products(a: &Self, b: &Self, c: &Self, d: &Self) -> Ordering;
}

/// The machine-number scalars: `+=` of a product and of an absolute value, as written.
macro_rules! machine_scalar {
    ($($t:ty => $unit:expr),* $(,)?) => {$(
        impl Scalar for $t {
            fn unit() -> Self {
                $unit
            }
            #[inline]
            fn mul_add(acc: &mut Self, a: &Self, b: &Self) {
                *acc += *a * *b;
            }
            #[inline]
            fn add_abs(acc: &mut Self, x: &Self) {
                *acc += x.abs();
            }
        }
    )*};
}

machine_scalar!(i128 => 1, I256 => I256::ONE, f64 => 1.0);

impl ExactScalar for i128 {
    fn to_big(&self) -> BigInt {
        BigInt::from(*self)
    }
    fn from_big(x: &BigInt) -> Option<Self> {
        x.to_i128()
    }
    #[inline]
    fn cmp_products(a: &Self, b: &Self, c: &Self, d: &Self) -> Ordering {
        // Norms are below 2^126: the products are below 2^252 and exact in 256 bits.
        let p = |x: &i128, y: &i128| U256::new(x.unsigned_abs()) * U256::new(y.unsigned_abs());
        p(a, b).cmp(&p(c, d))
    }
}

/// The exact 512-bit product of two 256-bit integers, as `(high, low)` halves.
pub(super) fn mul_wide(a: U256, b: U256) -> (U256, U256) {
    let (ah, al) = a.into_words();
    let (bh, bl) = b.into_words();
    let ll = U256::new(al) * U256::new(bl);
    let lh = U256::new(al) * U256::new(bh);
    let hl = U256::new(ah) * U256::new(bl);
    let hh = U256::new(ah) * U256::new(bh);
    // a·b = hh·2^256 + (lh + hl)·2^128 + ll.
    let (mid, carry_mid) = lh.overflowing_add(hl);
    let (mid_hi, mid_lo) = mid.into_words();
    let (lo, carry_lo) = ll.overflowing_add(U256::from_words(mid_lo, 0));
    let hi = hh
        + U256::new(mid_hi)
        + U256::new(u128::from(carry_lo))
        + U256::from_words(u128::from(carry_mid), 0);
    (hi, lo)
}

impl ExactScalar for I256 {
    fn to_big(&self) -> BigInt {
        let (hi, lo) = self.into_words();
        (BigInt::from(hi) << 128u32) + BigInt::from(lo as u128)
    }
    fn from_big(x: &BigInt) -> Option<Self> {
        let hi: BigInt = x >> 128u32; // floor
        let lo: BigInt = x - (&hi << 128u32);
        Some(I256::from_words(hi.to_i128()?, lo.to_u128()? as i128))
    }
    #[inline]
    fn cmp_products(a: &Self, b: &Self, c: &Self, d: &Self) -> Ordering {
        mul_wide(a.unsigned_abs(), b.unsigned_abs())
            .cmp(&mul_wide(c.unsigned_abs(), d.unsigned_abs()))
    }
}

impl Scalar for BigInt {
    fn unit() -> Self {
        BigInt::one()
    }
    fn mul_add(acc: &mut Self, a: &Self, b: &Self) {
        if !a.is_zero() && !b.is_zero() {
            *acc += a * b;
        }
    }
    fn add_abs(acc: &mut Self, x: &Self) {
        if x.is_negative() {
            *acc -= x;
        } else {
            *acc += x;
        }
    }
}

impl ExactScalar for BigInt {
    fn to_big(&self) -> BigInt {
        self.clone()
    }
    fn from_big(x: &BigInt) -> Option<Self> {
        Some(x.clone())
    }
    fn cmp_products(a: &Self, b: &Self, c: &Self, d: &Self) -> Ordering {
        (a * b).cmp(&(c * d))
    }
}

/// A mask prepared for [`apply`] with arity `m`: its coefficients split by residue mod `m`,
/// each part without its leading and trailing zeros (interpolatory masks are mostly zeros).
#[derive(Clone, Debug)]
pub(super) struct Prepared<T> {
    /// `d.len()`.
    pub(super) len: usize,
    /// `parts[π] = (j0, [d_{m j+π} for j = j0, j0 + 1, …])`, `π = 0..m` (`(0, [])` if that
    /// residue holds only zeros).
    pub(super) parts: Vec<(usize, Vec<T>)>,
}

impl<T: Scalar> Prepared<T> {
    /// Splits `d` for the `arity` maps `T_0 … T_{m−1}` (`arity ≥ 1`).
    pub(super) fn new(d: Vec<T>, arity: usize, zero: impl Fn(&T) -> bool) -> Self {
        let part = |pi: usize| {
            let c: Vec<&T> = d.iter().skip(pi).step_by(arity).collect();
            match c.iter().position(|x| !zero(x)) {
                None => (0, Vec::new()),
                Some(first) => {
                    let last = c.iter().rposition(|x| !zero(x)).map_or(first, |i| i + 1);
                    (first, c[first..last].iter().map(|x| (*x).clone()).collect())
                }
            }
        };
        Prepared {
            len: d.len(),
            parts: (0..arity).map(part).collect(),
        }
    }

    /// The arity `m` the mask was split for.
    pub(super) fn arity(&self) -> usize {
        self.parts.len()
    }
}

/// One step of the class recursion, `e < m`: `(T_e w)_q = Σ_p d_{e+mq−p} w_p` (for `m = 2` the
/// binary `d_{e+2q−p}`), as one `out[q] += d_{e+mq−p} w_p` sweep over `q` per `p` (the
/// coefficients of one residue mod `m` are contiguous; each `out[q]` is still a plain sum of
/// its products).
pub(super) fn apply<T: Scalar>(e: usize, d: &Prepared<T>, w: &[T], out: &mut Vec<T>) {
    out.clear();
    let m = d.arity();
    let (ld, lw) = (d.len, w.len());
    if ld == 0 || lw == 0 || lw + ld - 2 < e {
        return;
    }
    // The largest q with a term: e + m q − p ≤ ld − 1 for p ≤ lw − 1.
    let n = (lw + ld - 2 - e) / m + 1;
    out.resize(n, T::default());
    // e + m q − p = m j + π with π = (e − p) mod m and q = j + s, s = (p + π − e)/m ≥ 0:
    // from p = 0 (π = e, s = 0), each next p lowers π by one, wrapping to m − 1 with s + 1.
    let (mut pi, mut s) = (e, 0usize);
    for wp in w {
        let (j0, part) = &d.parts[pi];
        if !part.is_empty() {
            let start = s + j0;
            for (o, dv) in out[start..start + part.len()].iter_mut().zip(part) {
                T::mul_add(o, dv, wp);
            }
        }
        if pi == 0 {
            pi = m - 1;
            s += 1;
        } else {
            pi -= 1;
        }
    }
}

pub(super) fn l1<T: Scalar>(w: &[T]) -> T {
    let mut acc = T::default();
    for x in w {
        T::add_abs(&mut acc, x);
    }
    acc
}

/// A mask over a common denominator: `d = coeffs / denom`.
#[derive(Clone, Debug)]
pub(super) struct IntMask {
    pub(super) coeffs: Vec<BigInt>,
    pub(super) denom: BigInt,
}

impl IntMask {
    pub(super) fn new(mask: &[BigRational]) -> Self {
        let denom = mask.iter().fold(BigInt::one(), |acc, x| acc.lcm(x.denom()));
        let coeffs = mask
            .iter()
            .map(|x| x.numer() * (&denom / x.denom()))
            .collect();
        IntMask { coeffs, denom }
    }
    /// `max_π Σ_{i ≡ π mod m} |d_i|` in integer units (for `m = 2`: `max(Σ_even |d|, Σ_odd |d|)`):
    /// the largest column sum of every map `T_e`, so the growth factor of `‖·‖₁` per level.
    pub(super) fn growth(&self, arity: usize) -> BigInt {
        let mut s = vec![BigInt::zero(); arity.max(1)];
        for (i, c) in self.coeffs.iter().enumerate() {
            s[i % arity.max(1)] += c.abs();
        }
        s.into_iter().max().unwrap_or_default()
    }
    pub(super) fn to<T: ExactScalar>(&self, arity: usize) -> Prepared<T> {
        let c = self
            .coeffs
            .iter()
            .map(|c| T::from_big(c).expect("bound checked"))
            .collect();
        Prepared::new(c, arity, |x| *x == T::default())
    }
}

/// Does every intermediate integer of an exact walk of `k_max` levels with `arity` maps per
/// level stay below `2^bits`? Class `ℓ1` norms grow by at most `growth` per level (the number
/// of maps enters only through `growth`, the residue-class sums mod `m` of the mask); entries
/// and partial sums are bounded by `growth` times the parent's norm.
pub(super) fn fits(ints: &[IntMask], k_max: usize, bits: u32, arity: usize) -> bool {
    let limit = BigInt::one() << bits;
    ints.iter().all(|m| {
        num_traits::pow(m.growth(arity).max(BigInt::one()), k_max.max(1)) < limit
            && m.coeffs.iter().all(|c| c.abs() < limit)
    })
}

/// The exact backend past `i128` for `k` levels: 256-bit integers where they provably fit.
pub(super) fn exact_backend(ints: &[IntMask], k: usize, arity: usize) -> Backend {
    if fits(ints, k, 254, arity) {
        Backend::Wide
    } else {
        Backend::BigInt
    }
}
