//! Error bounds and subdivision depth: Theorems 2/3 (curves) and 5/6 (surfaces) as printed
//! (paper mode), and a bound that is a theorem (sound mode).
//!
//! Everything is exact rational arithmetic; `f64` only seeds searches that are then decided by
//! exact comparisons.
//!
//! # Paper mode
//!
//! Theorem 2 (5): `‖F^∞ − F^k‖∞ ≤ P · D^k / (1 − D)` with `P = γβ` (`P = ψ`) and `D = D_{k0}`
//! (`D = F_{k0}G_{k0}`) of the paper's constants; Theorem 3 (6): the depth is
//! `k = log_{1/D}(P / (ε (1 − D)))`, rounded. The paper's tables are reproduced by rounding to
//! the **nearest** integer ([`Rounding::Nearest`], the default); the theorems' `k ≥ …` asks for
//! the **ceiling** ([`Rounding::Ceiling`]). Rounding is decided exactly: with `X = P/(ε(1−D))`
//! and `b = 1/D`, `k ≥ m + 1/2` iff `X² ≥ b^{2m+1}`, and `k ≤ m` iff `X ≤ b^m`. A negative
//! logarithm (the polygon is already within ε by the formula) gives 0. Here `k` counts **blocks
//! of `k0` steps** (the convolution `C^{[k0]}` is `k0` refinements), so the number of refinement
//! steps is `k · k0`.
//!
//! # Sound mode
//!
//! With `F^k` the piecewise-linear curve through `f^k_i` at `i/2^k`, Theorem 1's identity gives
//! `‖F^{j+1} − F^j‖∞ ≤ γ ‖Δf^j‖∞ ≤ γ β ‖S^j‖∞`, where `S` is the true difference operator
//! (eq. 7's `d`), so `‖F^∞ − F^n‖∞ ≤ γ β Σ_{j≥n} s_j` for any `s_j ≥ ‖S^j‖∞`. The constants
//! `D_i = ‖S^i‖∞` (`i = 1..k0`, exact, [`crate::constants::curve_constants`] in sound mode;
//! `D_0 = 1`) are operator norms, hence submultiplicative.
//!
//! - **Baseline** (the issue's formula): `s_j = D_{k0}^{⌊j/k0⌋} D_{j mod k0}`; for
//!   `n = q k0 + r` its tail is, in closed form,
//!   `Σ_{j≥n} s_j = Σ_{i=r}^{k0−1} D_{k0}^q D_i + D_{k0}^{q+1}/(1 − D_{k0}) · Σ_{i=0}^{k0−1} D_i`.
//! - **Sharper**: `s_0 = 1`, `s_j = D_j` for `1 ≤ j ≤ k0`, and `s_j = min_{1≤i≤k0} D_i s_{j−i}`
//!   beyond. *Proof* that `s_j ≥ ‖S^j‖`: by induction, `‖S^j‖ ≤ ‖S^i‖ ‖S^{j−i}‖ ≤ D_i s_{j−i}`
//!   for every `i`. *Tail*: for any `k*` with `D_{k*} < 1`, every `j ≥ J`, written
//!   `J + i + m k*` with `0 ≤ i < k*`, has, for the **true** norms,
//!   `‖S^j‖ ≤ ‖S^{k*}‖^m ‖S^{J+i}‖ ≤ D_{k*}^m s_{J+i}` (submultiplicativity, and
//!   `s_{J+i} ≥ ‖S^{J+i}‖` as just shown), so
//!   `Σ_{j≥J} ‖S^j‖ ≤ (Σ_{i<k*} s_{J+i}) / (1 − D_{k*})`. Beyond `j = k0` the `s_j` are rounded
//!   **up** to 192-bit dyadic rationals, which keeps the numbers small; the rounding can make
//!   a computed `s_j` exceed `D_{k*} s_{j−k*}` (by up to a relative `2^−192`), so the tail is
//!   *not* argued through `s_j ≤ D_{k*} s_{j−k*}`: only `s_j ≥ ‖S^j‖` is used, and rounding up
//!   keeps it.
//! - The depth of row `k0` is the smallest `n` for which **some** valid bound is `≤ ε`: the
//!   sharper bound of row `k0`, the baseline of row `k0`, and everything row `k0 − 1` had. So it
//!   never grows with `k0` and is never above the baseline. Once the bound at `n` is `≤ ε`, so is
//!   the error at every `n' ≥ n` (the tail from `n` covers the tail from `n'`).
//! - Here `k` and `steps` are both refinement steps. A row none of whose `D_1..D_{k0}` is below
//!   1 has no depth (`None`), never a made-up number.
//!
//! Surfaces use the same machinery with `D_i = F_i G_i = ‖(S_b ⊗ S_a)^i‖∞` and the prefactor of
//! [`crate::bounds::sound_surface_factor`].

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero, pow};

/// The most refinement steps (sound) or blocks (paper) a depth may have before
/// [`DepthError::TooDeep`] is reported instead of a number.
pub const MAX_STEPS: u64 = 100_000;

/// How Theorem 3/6's logarithm becomes an integer (paper mode).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Rounding {
    /// Round to the nearest integer, halves up: reproduces the paper's tables (default).
    #[default]
    Nearest,
    /// The smallest integer `≥` the logarithm, as the theorems' `k ≥ …` states.
    Ceiling,
}

impl Rounding {
    /// `"nearest"` or `"ceiling"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Rounding::Nearest => "nearest",
            Rounding::Ceiling => "ceiling",
        }
    }
    /// Both rules, nearest first.
    pub const ALL: [Rounding; 2] = [Rounding::Nearest, Rounding::Ceiling];
}

impl std::fmt::Display for Rounding {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Why a depth was not computed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum DepthError {
    /// ε must be positive.
    #[error("ε must be positive (got {0})")]
    NonPositiveEps(String),
    /// β (or ψ, γβ) must not be negative.
    #[error("β must not be negative (got {0})")]
    NegativeBeta(String),
    /// The depth exceeds [`MAX_STEPS`].
    #[error("the depth for ε = {0} exceeds {MAX_STEPS} steps; no number is reported")]
    TooDeep(String),
}

fn ln_int(n: &BigInt) -> f64 {
    let b = n.bits();
    if b < 1000 {
        n.to_f64().unwrap_or(f64::INFINITY).ln()
    } else {
        let shift = b - 64;
        (n >> shift).to_f64().unwrap_or(1.0).ln() + shift as f64 * std::f64::consts::LN_2
    }
}

/// `ln x` for a positive rational, as an `f64` estimate (also beyond `f64`'s range).
pub fn ln_rational(x: &BigRational) -> f64 {
    ln_int(&x.numer().abs()) - ln_int(x.denom())
}

fn check_inputs(prefactor: &BigRational, eps: &BigRational) -> Result<(), DepthError> {
    if !eps.is_positive() {
        return Err(DepthError::NonPositiveEps(crate::expr::format_exact(eps)));
    }
    if prefactor.is_negative() {
        return Err(DepthError::NegativeBeta(crate::expr::format_exact(
            prefactor,
        )));
    }
    Ok(())
}

/// Theorem 2 / Theorem 5 (paper mode): `P · D^k / (1 − D)`, or `None` unless `0 ≤ D < 1`.
///
/// ```
/// use subdepth_core::depth::paper_bound;
/// use num_rational::BigRational;
/// let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
/// assert_eq!(paper_bound(&q(1, 40), &q(1, 2), 3).unwrap(), q(1, 160));
/// assert_eq!(paper_bound(&q(1, 40), &q(3, 2), 3), None);
/// ```
pub fn paper_bound(prefactor: &BigRational, d: &BigRational, k: u64) -> Option<BigRational> {
    if d.is_negative() || d >= &BigRational::one() {
        return None;
    }
    Some(prefactor * pow(d.clone(), k as usize) / (BigRational::one() - d))
}

/// Theorem 3 / Theorem 6 (paper mode): the depth `k` in **blocks of `k0` steps**,
/// `log_{1/D}(P / (ε (1 − D)))` rounded by `rounding` and decided exactly; `Ok(None)` when
/// `D ≥ 1` (no contraction, no depth).
///
/// ```
/// use subdepth_core::depth::{paper_depth, Rounding};
/// use subdepth_core::expr::parse_value;
/// let v = |s: &str| parse_value(s).unwrap();
/// // Table 2, D_1 = 1/2, γ = 1/4, β = 0.097: log2(0.02425/(0.0008·0.5)) = 5.92…
/// let p = v("1/4") * v("0.097");
/// assert_eq!(paper_depth(&p, &v("1/2"), &v("0.0008"), Rounding::Nearest).unwrap(), Some(6));
/// assert_eq!(paper_depth(&p, &v("1/2"), &v("0.0008"), Rounding::Ceiling).unwrap(), Some(6));
/// assert_eq!(paper_depth(&p, &v("3/2"), &v("0.0008"), Rounding::Nearest).unwrap(), None);
/// assert!(paper_depth(&p, &v("1/2"), &v("0"), Rounding::Nearest).is_err());
/// ```
pub fn paper_depth(
    prefactor: &BigRational,
    d: &BigRational,
    eps: &BigRational,
    rounding: Rounding,
) -> Result<Option<u64>, DepthError> {
    check_inputs(prefactor, eps)?;
    if d.is_negative() || d >= &BigRational::one() {
        return Ok(None);
    }
    if prefactor.is_zero() || d.is_zero() {
        return Ok(Some(0));
    }
    let x = prefactor / (eps * (BigRational::one() - d));
    let b = d.recip();
    let est = ln_rational(&x) / ln_rational(&b);
    if est > MAX_STEPS as f64 + 2.0 {
        return Err(DepthError::TooDeep(crate::expr::format_exact(eps)));
    }
    let powb = |e: i64| -> BigRational {
        if e >= 0 {
            pow(b.clone(), e as usize)
        } else {
            pow(d.clone(), (-e) as usize)
        }
    };
    let k = match rounding {
        Rounding::Nearest => {
            // The m with b^{2m−1} ≤ X² < b^{2m+1}, clamped at 0.
            let x2 = &x * &x;
            let mut m = est.round().max(0.0) as i64;
            while m > 0 && x2 < powb(2 * m - 1) {
                m -= 1;
            }
            while x2 >= powb(2 * m + 1) {
                m += 1;
            }
            m
        }
        Rounding::Ceiling => {
            // The smallest m ≥ 0 with X ≤ b^m.
            let mut m = est.ceil().max(0.0) as i64;
            while m > 0 && x <= powb(m - 1) {
                m -= 1;
            }
            while x > powb(m) {
                m += 1;
            }
            m
        }
    };
    if k as u64 > MAX_STEPS {
        return Err(DepthError::TooDeep(crate::expr::format_exact(eps)));
    }
    Ok(Some(k as u64))
}

/// Rounds a positive rational up to a dyadic rational with about `bits` significant bits
/// (unchanged when its denominator is already small).
fn round_up(x: BigRational, bits: u64) -> BigRational {
    if x.denom().bits() <= bits || x.is_zero() {
        return x;
    }
    let mag = x.numer().bits() as i64 - x.denom().bits() as i64;
    let e = (bits as i64 - mag).max(0) as usize;
    let scaled: BigInt = x.numer() << e;
    let (quo, rem) = num_integer::Integer::div_rem(&scaled, x.denom());
    let up = if rem.is_zero() { quo } else { quo + 1u32 };
    BigRational::new(up, BigInt::one() << e)
}

/// The sound-mode tail bounds `Σ_{j≥n} ‖S^j‖∞` from the exact norms `D_i = ‖S^i‖∞` (module
/// docs): the baseline closed form and the sharper submultiplicative bound.
#[derive(Clone, Debug)]
pub struct SoundTail {
    /// `D_1, D_2, …` (index 0 is `D_1`).
    norms: Vec<BigRational>,
}

impl SoundTail {
    /// From the exact operator norms `D_1..D_K` (they must be submultiplicative norms of the
    /// powers of one operator, as the sound-mode constants are).
    pub fn new(norms: Vec<BigRational>) -> Self {
        SoundTail { norms }
    }

    /// `D_i` with `D_0 = 1`.
    fn d(&self, i: usize) -> BigRational {
        if i == 0 {
            BigRational::one()
        } else {
            self.norms[i - 1].clone()
        }
    }

    /// The baseline tail `Σ_{j≥n} D_{k0}^{⌊j/k0⌋} D_{j mod k0}` in closed form, or `None` unless
    /// `D_{k0} < 1`.
    ///
    /// ```
    /// use subdepth_core::depth::SoundTail;
    /// use num_rational::BigRational;
    /// let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
    /// let t = SoundTail::new(vec![q(1, 2), q(1, 4)]);
    /// // Chaikin: Σ_{j≥3} 2^-j = 1/4.
    /// assert_eq!(t.baseline_tail(2, 3).unwrap(), q(1, 4));
    /// assert_eq!(t.baseline_tail(1, 0).unwrap(), q(2, 1));
    /// ```
    pub fn baseline_tail(&self, k0: usize, n: u64) -> Option<BigRational> {
        let dk = self.d(k0);
        if dk >= BigRational::one() {
            return None;
        }
        let qd = (n / k0 as u64) as usize;
        let r = (n % k0 as u64) as usize;
        let dq = pow(dk.clone(), qd);
        let mut within = BigRational::zero();
        for i in r..k0 {
            within += self.d(i);
        }
        let mut all = BigRational::zero();
        for i in 0..k0 {
            all += self.d(i);
        }
        let one = BigRational::one();
        Some(&dq * within + &dq * &dk / (one - &dk) * all)
    }

    /// The smallest `n` with `baseline_tail(k0, n) ≤ target`, or `None` unless `D_{k0} < 1`.
    pub fn baseline_depth(
        &self,
        k0: usize,
        target: &BigRational,
    ) -> Result<Option<u64>, DepthError> {
        if self.d(k0) >= BigRational::one() {
            return Ok(None);
        }
        let ok = |n: u64| self.baseline_tail(k0, n).expect("contractive") <= *target;
        if ok(0) {
            return Ok(Some(0));
        }
        let mut hi = 1u64;
        while !ok(hi) {
            if hi > MAX_STEPS {
                return Err(DepthError::TooDeep(crate::expr::format_exact(target)));
            }
            hi *= 2;
        }
        let mut lo = hi / 2; // !ok(lo)
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            if ok(mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Ok(Some(hi))
    }

    /// The sharper bound of row `k0` at `n`: `min_{k*} (Σ_{i<k*} s_{n+i}) / (1 − D_{k*})` over
    /// `k* ≤ k0` with `D_{k*} < 1` (module docs), or `None` if there is no such `k*`.
    ///
    /// ```
    /// use subdepth_core::depth::SoundTail;
    /// use num_rational::BigRational;
    /// let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
    /// // ‖S^j‖ = (1/2)^j exactly: the tail from 3 is 1/4, and the bound is exact.
    /// let t = SoundTail::new(vec![q(1, 2), q(1, 4), q(1, 8)]);
    /// assert_eq!(t.sharp_tail(3, 3).unwrap(), q(1, 4));
    /// ```
    pub fn sharp_tail(&self, k0: usize, n: u64) -> Option<BigRational> {
        let mut s = SharpSeq::new(self, k0);
        s.tail(n as usize)
    }

    /// Sound depths (refinement steps) of rows `k0 = 1..=k_max` for each target `ε/P`, with the
    /// prefactor `P` (γβ or the sound surface factor): `out[k0−1][e]`.
    ///
    /// ```
    /// use subdepth_core::depth::SoundTail;
    /// use num_rational::BigRational;
    /// let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
    /// // dlm3 in sound mode: D_1 = 3/2, D_2 = 1, D_3 = 13/16: rows 1 and 2 have no depth.
    /// let t = SoundTail::new(vec![q(3, 2), q(1, 1), q(13, 16)]);
    /// let rows = t.depth_table(3, &q(1, 100), &[q(1, 1000)]).unwrap();
    /// assert_eq!(rows[0][0], None);
    /// assert_eq!(rows[1][0], None);
    /// assert!(rows[2][0].is_some());
    /// ```
    pub fn depth_table(
        &self,
        k_max: usize,
        prefactor: &BigRational,
        eps: &[BigRational],
    ) -> Result<Vec<Vec<Option<u64>>>, DepthError> {
        for e in eps {
            check_inputs(prefactor, e)?;
        }
        let mut out: Vec<Vec<Option<u64>>> = Vec::with_capacity(k_max);
        let mut best: Vec<Option<u64>> = vec![None; eps.len()];
        for k0 in 1..=k_max.min(self.norms.len()) {
            if prefactor.is_zero() {
                out.push(vec![Some(0); eps.len()]);
                continue;
            }
            let targets: Vec<BigRational> = eps.iter().map(|e| e / prefactor).collect();
            // Baseline of this row.
            for (b, t) in best.iter_mut().zip(&targets) {
                if let Some(n) = self.baseline_depth(k0, t)? {
                    *b = Some(b.map_or(n, |m| m.min(n)));
                }
            }
            // Sharper bound of this row, scanned up to the best known depth.
            let contractive: Vec<usize> = (1..=k0)
                .filter(|&i| self.d(i) < BigRational::one())
                .collect();
            if !contractive.is_empty() {
                let limit = best
                    .iter()
                    .map(|b| b.unwrap_or(MAX_STEPS + 1))
                    .max()
                    .unwrap_or(0);
                let thresholds: Vec<Vec<(usize, BigRational)>> = targets
                    .iter()
                    .map(|t| {
                        contractive
                            .iter()
                            .map(|&k| (k, t * (BigRational::one() - self.d(k))))
                            .collect()
                    })
                    .collect();
                let mut seq = SharpSeq::new(self, k0);
                let mut n = 0u64;
                while n < limit && n <= MAX_STEPS {
                    let mut open = false;
                    for (e, b) in best.iter_mut().enumerate() {
                        if b.is_some_and(|m| m <= n) {
                            continue;
                        }
                        open = true;
                        let mut acc = BigRational::zero();
                        let mut kk = 0usize;
                        let mut hit = false;
                        for (k, th) in &thresholds[e] {
                            while kk < *k {
                                acc += seq.get(n as usize + kk);
                                kk += 1;
                            }
                            if acc <= *th {
                                hit = true;
                                break;
                            }
                        }
                        if hit {
                            *b = Some(n);
                        }
                    }
                    if !open {
                        break;
                    }
                    n += 1;
                }
                for (b, e) in best.iter().zip(eps) {
                    if b.is_none() {
                        return Err(DepthError::TooDeep(crate::expr::format_exact(e)));
                    }
                }
            }
            out.push(best.clone());
        }
        Ok(out)
    }
}

/// The sequence `s_j` of the sharper bound for one row, grown on demand.
struct SharpSeq<'a> {
    tail: &'a SoundTail,
    k0: usize,
    s: Vec<BigRational>,
}

impl<'a> SharpSeq<'a> {
    fn new(tail: &'a SoundTail, k0: usize) -> Self {
        let mut s = vec![BigRational::one()];
        for i in 1..=k0 {
            s.push(tail.d(i));
        }
        SharpSeq { tail, k0, s }
    }
    fn get(&mut self, j: usize) -> BigRational {
        while self.s.len() <= j {
            let n = self.s.len();
            let mut best: Option<BigRational> = None;
            for i in 1..=self.k0 {
                let c = self.tail.d(i) * &self.s[n - i];
                if best.as_ref().is_none_or(|b| &c < b) {
                    best = Some(c);
                }
            }
            self.s.push(round_up(best.expect("k0 ≥ 1"), 192));
        }
        self.s[j].clone()
    }
    fn tail(&mut self, n: usize) -> Option<BigRational> {
        let mut best: Option<BigRational> = None;
        let mut acc = BigRational::zero();
        for k in 1..=self.k0 {
            acc += self.get(n + k - 1);
            let dk = self.tail.d(k);
            if dk < BigRational::one() {
                let b = &acc / (BigRational::one() - dk);
                if best.as_ref().is_none_or(|x| &b < x) {
                    best = Some(b);
                }
            }
        }
        best
    }
}
