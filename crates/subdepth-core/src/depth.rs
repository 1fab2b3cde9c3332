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
    /// A row `k0` that the norms given do not have (`k0 = 0` or beyond `D_K`).
    #[error("no row k0 = {k0}: the norms given are D_1..D_{have}")]
    NoSuchRow {
        /// The row asked for.
        k0: usize,
        /// How many norms there are.
        have: usize,
    },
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

    /// Whether `1 ≤ k0 ≤ K`.
    fn has_row(&self, k0: usize) -> bool {
        (1..=self.norms.len()).contains(&k0)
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
    ///
    /// `None` also when `k0` is 0 or beyond the norms given.
    pub fn baseline_tail(&self, k0: usize, n: u64) -> Option<BigRational> {
        if !self.has_row(k0) {
            return None;
        }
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

    /// The smallest `n` with `baseline_tail(k0, n) ≤ target`, or `None` unless `D_{k0} < 1`;
    /// [`DepthError::NoSuchRow`] for `k0 = 0` or beyond the norms given.
    ///
    /// ```
    /// use subdepth_core::depth::{DepthError, SoundTail};
    /// use num_rational::BigRational;
    /// let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
    /// let t = SoundTail::new(vec![q(1, 2)]);
    /// assert_eq!(t.baseline_depth(1, &q(1, 4)), Ok(Some(3)));
    /// assert_eq!(t.baseline_tail(2, 0), None);
    /// assert!(matches!(t.baseline_depth(2, &q(1, 4)), Err(DepthError::NoSuchRow { k0: 2, .. })));
    /// ```
    pub fn baseline_depth(
        &self,
        k0: usize,
        target: &BigRational,
    ) -> Result<Option<u64>, DepthError> {
        if !self.has_row(k0) {
            return Err(DepthError::NoSuchRow {
                k0,
                have: self.norms.len(),
            });
        }
        if self.d(k0) >= BigRational::one() {
            return Ok(None);
        }
        let ok = |n: u64| self.baseline_tail(k0, n).expect("contractive") <= *target;
        least_step(ok, target)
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
    /// // Rows the norms do not have: no bound, no panic.
    /// assert_eq!(t.sharp_tail(4, 3), None);
    /// assert_eq!(t.sharp_tail(0, 3), None);
    /// ```
    ///
    /// `None` also when `k0` is 0 or beyond the norms given.
    pub fn sharp_tail(&self, k0: usize, n: u64) -> Option<BigRational> {
        if !self.has_row(k0) {
            return None;
        }
        let mut s = SharpSeq::new(self, k0);
        s.tail(n as usize)
    }

    /// Sound depths (refinement steps) of rows `k0 = 1..=k_max` for each target `ε/P`, with the
    /// prefactor `P` (γβ or the sound surface factor): `out[k0−1][e]`.
    ///
    /// An error if any depth exceeds [`MAX_STEPS`]; [`depth_cells`](Self::depth_cells) reports
    /// that per cell instead.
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
        self.depth_cells(k_max, prefactor, eps)?
            .into_iter()
            .map(|row| row.into_iter().collect())
            .collect()
    }

    /// As [`depth_table`](Self::depth_table), but a depth beyond [`MAX_STEPS`] is that cell's
    /// `Err(DepthError::TooDeep)`, not an error for the whole table (`Ok(None)`: no
    /// `D_1..D_{k0}` below 1). The outer error is for bad input (ε ≤ 0, `P < 0`).
    ///
    /// Exact: `f64` estimates (with a margin far above their rounding error) only skip exact
    /// comparisons whose outcome they already decide.
    ///
    /// ```
    /// use subdepth_core::depth::{DepthError, SoundTail};
    /// use num_rational::BigRational;
    /// let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
    /// // D_1 = 1 − 10^-6: the tail from n is 10^6 (1 − 10^-6)^n.
    /// let t = SoundTail::new(vec![q(999_999, 1_000_000)]);
    /// let cells = t.depth_cells(1, &q(1, 1), &[q(2_000_000, 1), q(1, 1000)]).unwrap();
    /// assert_eq!(cells[0][0], Ok(Some(0)));
    /// // About 2·10^7 steps for ε = 10^-3: beyond MAX_STEPS, so no number for that cell only.
    /// assert!(matches!(cells[0][1], Err(DepthError::TooDeep(_))));
    /// ```
    #[allow(clippy::type_complexity)]
    pub fn depth_cells(
        &self,
        k_max: usize,
        prefactor: &BigRational,
        eps: &[BigRational],
    ) -> Result<Vec<Vec<Result<Option<u64>, DepthError>>>, DepthError> {
        for e in eps {
            check_inputs(prefactor, e)?;
        }
        let too_deep = |e: &BigRational| DepthError::TooDeep(crate::expr::format_exact(e));
        let mut out = Vec::with_capacity(k_max);
        let mut best: Vec<Option<u64>> = vec![None; eps.len()];
        // Cells known to exceed MAX_STEPS by every bound tried so far.
        let mut deep: Vec<bool> = vec![false; eps.len()];
        let targets: Vec<BigRational> = if prefactor.is_zero() {
            Vec::new()
        } else {
            eps.iter().map(|e| e / prefactor).collect()
        };
        for k0 in 1..=k_max.min(self.norms.len()) {
            if prefactor.is_zero() {
                out.push(vec![Ok(Some(0)); eps.len()]);
                continue;
            }
            // Baseline of this row.
            let baseline = BaselineRow::new(self, k0);
            for ((b, t), dp) in best.iter_mut().zip(&targets).zip(deep.iter_mut()) {
                match baseline.depth(t) {
                    Ok(Some(n)) => *b = Some(b.map_or(n, |m| m.min(n))),
                    Ok(None) => {}
                    Err(_) => *dp = true,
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
                let thresholds: Vec<Vec<(usize, BigRational, f64, f64)>> = targets
                    .iter()
                    .map(|t| {
                        contractive
                            .iter()
                            .map(|&k| {
                                let th = t * (BigRational::one() - self.d(k));
                                let (f, l) = (approx(&th), ln_pos(&th));
                                (k, th, f, l)
                            })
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
                        let mut acc = 0.0f64;
                        let mut acc_ok = true;
                        let mut lns: Vec<f64> = Vec::new();
                        let mut kk = 0usize;
                        let mut hit = false;
                        for (k, th, thf, ln_th) in &thresholds[e] {
                            while kk < *k {
                                let (v, ok) = seq.get_f64(n as usize + kk);
                                acc += v;
                                acc_ok &= ok;
                                lns.push(seq.get_ln(n as usize + kk));
                                kk += 1;
                            }
                            // |acc − Σ| and |thf − th| are below 1e-13 relative: a 1e-9 gap decides.
                            let decided = (acc_ok && acc.is_normal() && thf.is_normal())
                                .then(|| {
                                    if acc <= thf * (1.0 - 1e-9) {
                                        Some(true)
                                    } else if acc >= thf * (1.0 + 1e-9) {
                                        Some(false)
                                    } else {
                                        None
                                    }
                                })
                                .flatten()
                                .or_else(|| {
                                    // Past f64's range: the logarithms, with a margin that
                                    // grows with the length of their recursion.
                                    let l = log_sum_exp(&lns);
                                    let m = ln_margin(n as usize + kk, l, *ln_th);
                                    (l.is_finite() && ln_th.is_finite())
                                        .then_some(if l < ln_th - m {
                                            Some(true)
                                        } else if l > ln_th + m {
                                            Some(false)
                                        } else {
                                            None
                                        })
                                        .flatten()
                                });
                            let le = decided.unwrap_or_else(|| {
                                let mut sum = BigRational::zero();
                                for i in 0..*k {
                                    sum += seq.get(n as usize + i);
                                }
                                sum <= *th
                            });
                            if le {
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
            }
            let row = best
                .iter()
                .zip(&deep)
                .zip(eps)
                .map(|((b, &dp), e)| match b {
                    Some(n) => Ok(Some(*n)),
                    None if contractive.is_empty() && !dp => Ok(None),
                    None => Err(too_deep(e)),
                })
                .collect();
            out.push(row);
        }
        Ok(out)
    }
}

/// An `f64` estimate of a rational (num-rational rounds it correctly), NaN if none.
fn approx(x: &BigRational) -> f64 {
    x.to_f64().unwrap_or(f64::NAN)
}

/// `ln x` for `x > 0`, `−∞` for 0, NaN below.
fn ln_pos(x: &BigRational) -> f64 {
    if x.is_positive() {
        ln_rational(x)
    } else if x.is_zero() {
        f64::NEG_INFINITY
    } else {
        f64::NAN
    }
}

/// `ln Σ e^{l_i}`.
fn log_sum_exp(l: &[f64]) -> f64 {
    let m = l.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b));
    if !m.is_finite() {
        return m;
    }
    m + l.iter().map(|x| (x - m).exp()).sum::<f64>().ln()
}

/// A bound far above the error of `ln` estimates built by a recursion of `j` steps: each step
/// adds a few ulps of the logarithms' size.
fn ln_margin(j: usize, a: f64, b: f64) -> f64 {
    1e-12 * (j as f64 + 10.0) * (1.0 + a.abs() + b.abs())
}

/// [`SoundTail::baseline_depth`] for one row, with the row's sums computed once and `f64`
/// logarithms deciding each `tail(n) ≤ target` except near equality (decided exactly).
struct BaselineRow {
    /// `D_{k0}`, `None` unless `< 1`.
    dk: Option<BigRational>,
    k0: usize,
    /// `c_r = Σ_{i=r}^{k0−1} D_i + D_{k0}/(1 − D_{k0}) · Σ_{i<k0} D_i`: `tail(q k0 + r) = D_{k0}^q c_r`.
    c: Vec<BigRational>,
    ln_c: Vec<f64>,
    ln_dk: f64,
}

impl BaselineRow {
    fn new(t: &SoundTail, k0: usize) -> Self {
        let dk = t.d(k0);
        if dk >= BigRational::one() {
            return BaselineRow {
                dk: None,
                k0,
                c: Vec::new(),
                ln_c: Vec::new(),
                ln_dk: f64::NAN,
            };
        }
        let all: BigRational = (0..k0).map(|i| t.d(i)).sum();
        let geo = &dk / (BigRational::one() - &dk) * all;
        let mut c = vec![BigRational::zero(); k0];
        let mut within = BigRational::zero();
        for r in (0..k0).rev() {
            within += t.d(r);
            c[r] = &within + &geo;
        }
        let ln = |x: &BigRational| {
            if x.is_positive() {
                ln_rational(x)
            } else {
                f64::NAN
            }
        };
        BaselineRow {
            ln_c: c.iter().map(ln).collect(),
            ln_dk: ln(&dk),
            dk: Some(dk),
            k0,
            c,
        }
    }

    fn ok(&self, dk: &BigRational, n: u64, target: &BigRational, ln_t: f64) -> bool {
        let q = n / self.k0 as u64;
        let r = (n % self.k0 as u64) as usize;
        let l = q as f64 * self.ln_dk + self.ln_c[r];
        if l.is_finite() && ln_t.is_finite() {
            let margin = 1e-9 * (1.0 + l.abs() + ln_t.abs());
            if l < ln_t - margin {
                return true;
            }
            if l > ln_t + margin {
                return false;
            }
        }
        pow(dk.clone(), q as usize) * &self.c[r] <= *target
    }

    /// The same search as [`SoundTail::baseline_depth`].
    fn depth(&self, target: &BigRational) -> Result<Option<u64>, DepthError> {
        let Some(dk) = &self.dk else {
            return Ok(None);
        };
        let ln_t = if target.is_positive() {
            ln_rational(target)
        } else {
            f64::NAN
        };
        let ok = |n: u64| self.ok(dk, n, target, ln_t);
        least_step(ok, target)
    }
}

/// The sequence `s_j` of the sharper bound for one row, grown on demand. Each step's `min` is
/// chosen on `f64` estimates (relative error far below the 1e-9 margin) and decided exactly
/// only near ties; the exact `s_j` are computed when asked for, by the same recipe
/// `s_j = round_up(D_i s_{j−i})`, so they are exactly the values of the plain recursion.
struct SharpSeq<'a> {
    tail: &'a SoundTail,
    k0: usize,
    /// `D_0..D_{k0}` and their estimates.
    d: Vec<BigRational>,
    df: Vec<f64>,
    /// Exact `s_j`, once computed.
    s: Vec<Option<BigRational>>,
    /// The `i` of `s_j = round_up(D_i s_{j−i})` for `j > k0`.
    recipe: Vec<usize>,
    /// `(estimate, whether it is a normal f64)` of each `s_j`.
    sf: Vec<(f64, bool)>,
    /// `ln D_i` and estimates of `ln s_j` (for values past `f64`'s range).
    dln: Vec<f64>,
    ln: Vec<f64>,
}

impl<'a> SharpSeq<'a> {
    fn new(tail: &'a SoundTail, k0: usize) -> Self {
        let d: Vec<BigRational> = (0..=k0).map(|i| tail.d(i)).collect();
        let df: Vec<f64> = d.iter().map(approx).collect();
        let sf = df.iter().map(|&f| (f, f.is_normal())).collect();
        let dln: Vec<f64> = d.iter().map(ln_pos).collect();
        SharpSeq {
            tail,
            k0,
            s: d.iter().cloned().map(Some).collect(),
            recipe: vec![0; k0 + 1],
            d,
            df,
            sf,
            ln: dln.clone(),
            dln,
        }
    }

    fn exact(&mut self, j: usize) -> BigRational {
        self.grow(j);
        let mut chain = Vec::new();
        let mut x = j;
        while self.s[x].is_none() {
            chain.push(x);
            x -= self.recipe[x];
        }
        while let Some(y) = chain.pop() {
            let i = self.recipe[y];
            let v = round_up(
                &self.d[i] * self.s[y - i].as_ref().expect("computed below"),
                192,
            );
            self.s[y] = Some(v);
        }
        self.s[j].clone().expect("computed")
    }

    fn grow(&mut self, j: usize) {
        while self.s.len() <= j {
            let n = self.s.len();
            let est: Vec<Option<f64>> = (1..=self.k0)
                .map(|i| {
                    let (sv, ok) = self.sf[n - i];
                    let p = self.df[i] * sv;
                    (ok && self.df[i].is_normal() && p.is_normal()).then_some(p)
                })
                .collect();
            let all_ok = est.iter().all(Option::is_some);
            let lo = est.iter().flatten().fold(f64::INFINITY, |a, &b| a.min(b));
            let est_ln: Vec<f64> = (1..=self.k0)
                .map(|i| self.dln[i] + self.ln[n - i])
                .collect();
            let ln_ok = est_ln.iter().all(|x| x.is_finite());
            let lo_ln = est_ln.iter().fold(f64::INFINITY, |a, &b| a.min(b));
            let m = ln_margin(n, lo_ln, 0.0);
            let near: Vec<usize> = (1..=self.k0)
                .zip(est.iter().zip(&est_ln))
                .filter(|(_, (e, l))| {
                    if all_ok {
                        e.is_some_and(|p| p <= lo * (1.0 + 1e-9))
                    } else {
                        !ln_ok || **l <= lo_ln + m
                    }
                })
                .map(|(i, _)| i)
                .collect();
            // Placeholders so `exact` can recurse below `n`.
            self.s.push(None);
            self.recipe.push(near[0]);
            self.sf.push((f64::NAN, false));
            self.ln.push(f64::NAN);
            if near.len() == 1 {
                let i = near[0];
                let f = self.df[i] * self.sf[n - i].0;
                self.sf[n] = (f, all_ok && f.is_normal());
                self.ln[n] = est_ln[i - 1];
            } else {
                // The exact minimum of D_i s_{n−i}, compared by cross-multiplying numerators
                // and denominators (no reduction), the first one on ties.
                let mut best: Option<(BigInt, BigInt, usize)> = None;
                for &i in &near {
                    let e = self.exact(n - i);
                    let num = self.d[i].numer() * e.numer();
                    let den = self.d[i].denom() * e.denom();
                    if best
                        .as_ref()
                        .is_none_or(|(bn, bd, _)| &num * bd < bn * &den)
                    {
                        best = Some((num, den, i));
                    }
                }
                let (num, den, i) = best.expect("k0 ≥ 1");
                let v = round_up(BigRational::new(num, den), 192);
                let f = approx(&v);
                self.recipe[n] = i;
                self.sf[n] = (f, f.is_normal());
                self.ln[n] = ln_pos(&v);
                self.s[n] = Some(v);
            }
        }
    }
    fn get(&mut self, j: usize) -> BigRational {
        self.exact(j)
    }
    fn get_f64(&mut self, j: usize) -> (f64, bool) {
        self.grow(j);
        self.sf[j]
    }
    fn get_ln(&mut self, j: usize) -> f64 {
        self.grow(j);
        self.ln[j]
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

/// The least `n ≥ 0` with `ok(n)`, for a predicate that is monotone in `n` (a tail bound that
/// only shrinks as `n` grows): doubling, then bisection. `TooDeep` past [`MAX_STEPS`].
fn least_step(ok: impl Fn(u64) -> bool, target: &BigRational) -> Result<Option<u64>, DepthError> {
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
