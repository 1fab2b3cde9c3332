//! The scheme-only factors of the error bounds: γ of Theorem 1, η, τ, ξ of Theorem 4 and the
//! prefactors `γβ` (curves) and `ψ` (surfaces) that multiply the convolution constants.
//!
//! # Theorem 1 for arity `m` (sound, both modes use it)
//!
//! Let `f^{k+1}_{m i + e} = Σ_{j=0}^{t} a_e[j] f^k_{i+j}` and let `F^k` be the piecewise-linear
//! curve through `f^k_i` at the parameter `i / m^k`; the fine vertex `m i + e` then sits at the
//! coarse parameter `i + e/m`, and every coarse vertex `i` is the fine vertex `m i`.
//!
//! *Claim.* `‖F^{k+1} − F^k‖∞ ≤ γ_m ‖Δf^k‖∞` with
//! `ã_e[l] = Σ_{j=l+1}^{t} a_e[j] − (e/m)·[l = 0]` for `l = 0 … max(t, 1) − 1` and
//! `γ_m = max_e Σ_l |ã_e[l]|` ([`a_tilde_rules`], [`gamma`]).
//!
//! *Proof.* On each coarse segment `[i, i + 1]` (a union of `m` fine segments) `F^k` is linear,
//! so `F^{k+1} − F^k` is linear on every fine segment and its sup over the common domain is
//! attained at a fine vertex `m i + e`. There `F^k(i + e/m) = f_i + (e/m) Δf_i`, and because
//! `Σ_j a_e[j] = 1` (eq. 2), `Σ_j a_e[j] f_{i+j} − f_i = Σ_j a_e[j] Σ_{l<j} Δf_{i+l}
//! = Σ_l (Σ_{j>l} a_e[j]) Δf_{i+l}`, so
//! `f^{k+1}_{m i + e} − F^k(i + e/m) = Σ_l ã_e[l] Δf^k_{i+l}`, whose size is at most
//! `Σ_l |ã_e[l]| · ‖Δf^k‖∞`. ∎ For `m = 2` this is exactly the binary `ã` below (the `−1/2` of
//! the odd rule is `−e/m` at `e = 1`).
//!
//! With `‖Δf^k‖∞ ≤ ‖S_b^k‖∞ β` (`S_b` the m-ary difference operator, whose k-fold ∞-norm is the
//! sound `D_k = max_r Σ_n |C^{[k]}_{r + m^k n}|` of [`crate::constants`]) the sound depth of
//! [`crate::depth`] carries over verbatim: `‖F^∞ − F^n‖∞ ≤ γ_m β Σ_{j≥n} ‖S_b^j‖∞`, the
//! geometric tail with `D_{k0}`, and each step of the depth is one m-ary refinement.
//!
//! # How Theorem 4 is read
//!
//! The seed text of Theorem 4 was extracted from a PDF and repeats the η lines several times.
//! The readable, non-repeated set is implemented here, with
//! `S_e = Σ_{r=1}^{t} |a_{e,r}|`, `A_e = Σ_{m=0}^{t} |a_{e,m}|` and
//! `T_e = Σ_{q=1}^{t−1} |ã_{e,q}|` (ã of Theorem 1; note the sums start at `q = 1` as printed):
//!
//! | | e = 0 … | |
//! |---|---|---|
//! | η1 = `|a00| (S0 + T0)` | η2 = `|a00| (S1 + T1) + 1/2` | η3 = `|a10| (S0 + T0)`, η4 = `|a10| (S1 + T1) + 1/4` |
//! | τ1 = `S0 + A0 T0` | τ2 = `S0 + A1 T0` | τ3 = `S1 + A0 T1 + 1/2`, τ4 = `S1 + A1 T1 + 1/2` |
//! | ξ1 = `S0 (S0 + T0)` | ξ2 = `S0 (S1 + T1)` | ξ3 = `S1 (S0 + T0)`, ξ4 = `S1 (S1 + T1) + 1/4` |
//!
//! and `η = max ηi`, `τ = max τi`, `ξ = max ξi`. These are the paper's numbers; whether they bound
//! anything is not claimed (the sound surface factor is [`sound_surface_factor`]).
//!
//! # The sound surface factor
//!
//! With `F^k` the piecewise-bilinear surface through `f^k_{i,j}` at `(i/2^k, j/2^k)`, `F^k`
//! restricted to a cell of level `k + 1` is still bilinear, so `F^{k+1} − F^k` is piecewise
//! bilinear on the fine grid and its sup is attained at fine vertices. At the fine vertex
//! `(2i + e1, 2j + e2)` it equals `((A_{e1} ⊗ A_{e2}) − (L_{e1} ⊗ L_{e2})) f^k`, where `A_e` is rule
//! `e` of eq. (1), `L_0 f = f_i` and `L_1 f = (f_i + f_{i+1})/2`. Splitting
//! `A⊗A − L⊗L = (A − L)⊗A + L⊗(A − L)` (or the mirror `(A − L)⊗L + A⊗(A − L)`) and using
//! `A_e − L_e = Σ_q ã_{e,q} Δ_{i+q}` (the identity behind Theorem 1, with `ã_{1,0}` carrying the
//! `−1/2`), and `‖L_e‖ = 1`:
//!
//! `‖F^{k+1} − F^k‖∞ ≤ max_{e1,e2} min( g_{e1} A_{e2} ‖Δ1 f^k‖ + g_{e2} ‖Δ2 f^k‖,
//!                                       g_{e1} ‖Δ1 f^k‖ + A_{e1} g_{e2} ‖Δ2 f^k‖ )`
//!
//! with `g_e = Σ_{q=0}^{t−1} |ã_{e,q}|`. The direction-1 differences evolve by `S_b ⊗ S_a`
//! (difference rule in direction 1, the scheme in direction 2), whose k-fold ∞-norm is exactly
//! `G_k F_k`; the direction-2 differences by `S_a ⊗ S_b`, the same norm. So
//! `‖Δ1 f^k‖ ≤ P_k β1`, `‖Δ2 f^k‖ ≤ P_k β2` with one `P_k ≥ ‖(S_b ⊗ S_a)^k‖∞`, and the factor
//! above evaluated at `(β1, β2)` multiplies `P_k`. β3 is not needed.

use num_rational::BigRational;
use num_traits::{Signed, Zero};

use crate::scheme::Scheme;

fn half() -> BigRational {
    BigRational::new(1.into(), 2.into())
}

fn quarter() -> BigRational {
    BigRational::new(1.into(), 4.into())
}

fn abs_sum<'a>(xs: impl IntoIterator<Item = &'a BigRational>) -> BigRational {
    xs.into_iter().map(|x| x.abs()).sum()
}

/// Theorem 1 for arity `m` (module docs): the coefficients
/// `ã_e[l] = Σ_{j=l+1}^{t} a_e[j] − (e/m)·[l = 0]` for `e = 0 … m−1`, `l = 0 … max(t, 1) − 1`,
/// so that `f^{k+1}_{m i + e} − F^k(i + e/m) = Σ_l ã_e[l] Δf^k_{i+l}`.
///
/// For `m = 2` these are [`a_tilde`]'s rows.
///
/// ```
/// use subdepth_core::{Scheme, bounds::a_tilde_rules};
/// let t2 = Scheme::parse_rules("1, 0; 2/3, 1/3; 1/3, 2/3", &Default::default(),
///                              Default::default()).unwrap();
/// let rows: Vec<String> = a_tilde_rules(&t2).iter().map(|r| r[0].to_string()).collect();
/// assert_eq!(rows, ["0", "0", "0"]); // piecewise-linear interpolation: F^{k+1} = F^k
/// ```
pub fn a_tilde_rules(s: &Scheme) -> Vec<Vec<BigRational>> {
    let t = s.t();
    let m = s.arity();
    (0..m)
        .map(|e| {
            let a = s.rule(e);
            // `l < max(t, 1)`, not `l < t` as printed: see [`a_tilde`].
            (0..t.max(1))
                .map(|l| {
                    let mut v: BigRational = a[l + 1..].iter().sum();
                    if l == 0 {
                        v -= BigRational::new(e.into(), m.into());
                    }
                    v
                })
                .collect()
        })
        .collect()
}

/// Theorem 1: the coefficients `ã_{0,j} = Σ_{i=j+1}^{t} a_{0,i}`,
/// `ã_{1,0} = Σ_{i=1}^{t} a_{1,i} − 1/2`, `ã_{1,j} = Σ_{i=j+1}^{t} a_{1,i}` for
/// `j = 0..max(t, 1)−1` (for arity `m > 2`: the rows `e = 0, 1` of [`a_tilde_rules`]).
///
/// They express rule (1) against the polygon itself:
/// `f^{k+1}_{2i} − f^k_i = Σ_j ã_{0,j} Δf^k_{i+j}` and
/// `f^{k+1}_{2i+1} − (f^k_i + f^k_{i+1})/2 = Σ_j ã_{1,j} Δf^k_{i+j}`.
///
/// **Where this differs from the paper.** As printed, `j` runs over `0..t−1`, which is empty for
/// `t = 0` and so drops the odd row's `ã_{1,0} = −1/2`; but for `t = 0` the second identity reads
/// `f^{k+1}_{2i+1} − (f_i + f_{i+1})/2 = −Δf^k_i / 2`, so that term is needed for Theorem 1 to
/// hold. Both rows therefore always have at least the `j = 0` entry (`ã_{0,0} = 0` when `t = 0`).
/// For `t ≥ 1`, every scheme of the paper's tables, the coefficients are exactly the printed
/// ones, so paper mode still reproduces the tables.
///
/// ```
/// use subdepth_core::{presets::preset, bounds::a_tilde};
/// let [t0, t1] = a_tilde(&preset("chaikin").unwrap().scheme::<&str>(&[]).unwrap());
/// assert_eq!(t0[0].to_string(), "1/4");  // a_{0,1}
/// assert_eq!(t1[0].to_string(), "1/4");  // a_{1,1} − 1/2
/// ```
pub fn a_tilde(s: &Scheme) -> [Vec<BigRational>; 2] {
    let mut rows = a_tilde_rules(s).into_iter();
    let r0 = rows.next().expect("two rules");
    let r1 = rows.next().expect("two rules");
    [r0, r1]
}

/// Theorem 1 for arity `m`: `g_e = Σ_l |ã_e[l]|` for `e = 0 … m−1` ([`a_tilde_rules`]).
pub fn a_tilde_sum_vec(s: &Scheme) -> Vec<BigRational> {
    a_tilde_rules(s).iter().map(abs_sum).collect()
}

/// Theorem 1: `g_e = Σ_j |ã_{e,j}|` for `e = 0, 1` (over the `j` of [`a_tilde`]; for arity
/// `m > 2` the first two of [`a_tilde_sum_vec`]).
pub fn a_tilde_sums(s: &Scheme) -> [BigRational; 2] {
    let [t0, t1] = a_tilde(s);
    [abs_sum(&t0), abs_sum(&t1)]
}

/// Theorem 1 (for arity `m`, its analogue in the module docs): `γ = max_e Σ_l |ã_e[l]|`, so
/// that `‖F^{k+1} − F^k‖∞ ≤ γ ‖Δf^k‖∞` for the piecewise-linear `F^k` through `f^k_i` at
/// `i/m^k` (`m = 2`: `γ = max(Σ_j |ã_{0,j}|, Σ_j |ã_{1,j}|)`).
///
/// The one γ of the crate: both modes, the depth tables, the measurements and the verification
/// use it. It keeps the odd row's `j = 0` term when `t = 0` (see [`a_tilde`]: the printed sum
/// over `j = 0..t−1` would give `γ = 0` there, which is not a bound); for `t ≥ 1` it is the
/// printed value.
///
/// ```
/// use subdepth_core::{presets::preset, bounds::gamma, scheme::Scheme};
/// use num_rational::BigRational;
/// let g = |n: &str| gamma(&preset(n).unwrap().scheme::<&str>(&[]).unwrap()).to_string();
/// assert_eq!(g("chaikin"), "1/4");
/// assert_eq!(g("linear"), "0"); // the limit is the polygon itself
/// // t = 0 (every point doubled): the odd midpoint is off by Δf/2.
/// let one = BigRational::from_integer(1.into());
/// let s = Scheme::new(vec![one.clone()], vec![one], subdepth_core::Pad::Refuse).unwrap();
/// assert_eq!(gamma(&s).to_string(), "1/2");
/// ```
pub fn gamma(s: &Scheme) -> BigRational {
    a_tilde_sum_vec(s)
        .into_iter()
        .max()
        .expect("at least two rules")
}

/// `A_e = Σ_j |a_e[j]|` for `e = 0 … m−1`: the ∞-norms of the rules.
pub fn rule_abs_sum_vec(s: &Scheme) -> Vec<BigRational> {
    s.rules().iter().map(abs_sum).collect()
}

/// `A_e = Σ_m |a_{e,m}|` for `e = 0, 1`: the ∞-norms of the two rules of eq. (1) (the first two
/// of [`rule_abs_sum_vec`] for arity `m > 2`).
pub fn rule_abs_sums(s: &Scheme) -> [BigRational; 2] {
    [abs_sum(s.a0()), abs_sum(s.a1())]
}

/// `max_e Σ_j |a_e[j]|`: the norm `‖S_a‖∞` of the scheme itself (every rule, any arity).
///
/// ```
/// use subdepth_core::{presets::preset, bounds::rule_norm};
/// let s = preset("chaikin").unwrap().scheme::<&str>(&[]).unwrap();
/// assert_eq!(rule_norm(&s).to_string(), "1"); // (3/4, 1/4) and (1/4, 3/4)
/// ```
pub fn rule_norm(s: &Scheme) -> BigRational {
    rule_abs_sum_vec(s)
        .into_iter()
        .max()
        .expect("at least two rules")
}

/// Theorem 4's η1..η4, τ1..τ4, ξ1..ξ4 and their maxima η, τ, ξ (read as in the module docs).
///
/// Binary only: its constants `1/2`, `1/4` are those of eq. (1). For arity `m > 2` the ternary
/// paper's surface theorem is not readable (`docs/ternary-findings.md`), so the depth refuses
/// paper-mode surfaces of arity `m > 2` ([`crate::depth::DepthError::PaperArity`]) instead of
/// using these.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SurfaceCoefficients {
    /// η1..η4.
    pub eta: [BigRational; 4],
    /// τ1..τ4.
    pub tau: [BigRational; 4],
    /// ξ1..ξ4.
    pub xi: [BigRational; 4],
}

fn max4(v: &[BigRational; 4]) -> BigRational {
    v.iter().max().expect("four").clone()
}

impl SurfaceCoefficients {
    /// Theorem 4: η1..η4, τ1..τ4, ξ1..ξ4 of a scheme.
    ///
    /// ```
    /// use subdepth_core::{presets::preset, bounds::SurfaceCoefficients};
    /// let c = SurfaceCoefficients::new(&preset("chaikin").unwrap().scheme::<&str>(&[]).unwrap());
    /// // t = 1: T_e are empty sums; S0 = 1/4, S1 = 3/4, |a00| = 3/4, |a10| = 1/4.
    /// assert_eq!(c.eta_max().to_string(), "17/16");   // η2 = 3/4 · 3/4 + 1/2
    /// assert_eq!(c.tau_max().to_string(), "5/4");     // τ3 = 3/4 + 1/2
    /// assert_eq!(c.xi_max().to_string(), "13/16");    // ξ4 = 9/16 + 1/4
    /// ```
    pub fn new(s: &Scheme) -> Self {
        let t = s.t();
        let [at0, at1] = a_tilde(s);
        let sr = |e: usize| abs_sum(&s.rule(e)[1..]);
        let tq = |v: &Vec<BigRational>| -> BigRational {
            if t >= 2 {
                abs_sum(&v[1..t])
            } else {
                BigRational::zero()
            }
        };
        let [a0, a1] = rule_abs_sums(s);
        let (s0, s1) = (sr(0), sr(1));
        let (t0, t1) = (tq(&at0), tq(&at1));
        let a00 = s.a0()[0].abs();
        let a10 = s.a1()[0].abs();
        let p0 = &s0 + &t0;
        let p1 = &s1 + &t1;
        SurfaceCoefficients {
            eta: [
                &a00 * &p0,
                &a00 * &p1 + half(),
                &a10 * &p0,
                &a10 * &p1 + quarter(),
            ],
            tau: [
                &s0 + &a0 * &t0,
                &s0 + &a1 * &t0,
                &s1 + &a0 * &t1 + half(),
                &s1 + &a1 * &t1 + half(),
            ],
            xi: [&s0 * &p0, &s0 * &p1, &s1 * &p0, &s1 * &p1 + quarter()],
        }
    }
    /// η = max ηi.
    pub fn eta_max(&self) -> BigRational {
        max4(&self.eta)
    }
    /// τ = max τi.
    pub fn tau_max(&self) -> BigRational {
        max4(&self.tau)
    }
    /// ξ = max ξi.
    pub fn xi_max(&self) -> BigRational {
        max4(&self.xi)
    }
    /// Theorem 4 / Theorem 6: `ψ = η β1 + τ β2 + ξ β3` (paper mode).
    pub fn psi(&self, betas: &[BigRational; 3]) -> BigRational {
        self.eta_max() * &betas[0] + self.tau_max() * &betas[1] + self.xi_max() * &betas[2]
    }
}

/// Sound surface factor (module docs; for arity `m` the same argument with `L_e f =
/// f_i + (e/m) Δf_i`, still a convex combination of norm 1, and `e1, e2 = 0 … m−1`): a `c`
/// with `‖F^{k+1} − F^k‖∞ ≤ c · P_k` whenever `‖Δ1 f^k‖∞ ≤ P_k β1` and `‖Δ2 f^k‖∞ ≤ P_k β2`:
/// `c = max_{e1,e2} min(g_{e1} A_{e2} β1 + g_{e2} β2, g_{e1} β1 + A_{e1} g_{e2} β2)`
/// (`g_e` of [`a_tilde_sum_vec`], `A_e` of [`rule_abs_sum_vec`]).
///
/// ```
/// use subdepth_core::{presets::preset, bounds::sound_surface_factor};
/// use num_rational::BigRational;
/// let s = preset("chaikin").unwrap().scheme::<&str>(&[]).unwrap();
/// let one = BigRational::from_integer(1.into());
/// // g_0 = g_1 = 1/4, A_e = 1: c = 1/4 + 1/4.
/// assert_eq!(sound_surface_factor(&s, &one, &one).to_string(), "1/2");
/// ```
pub fn sound_surface_factor(s: &Scheme, beta1: &BigRational, beta2: &BigRational) -> BigRational {
    let g = a_tilde_sum_vec(s);
    let a = rule_abs_sum_vec(s);
    let mut best = BigRational::zero();
    for e1 in 0..s.arity() {
        for e2 in 0..s.arity() {
            let split1 = &g[e1] * &a[e2] * beta1 + &g[e2] * beta2;
            let split2 = &g[e1] * beta1 + &a[e1] * &g[e2] * beta2;
            let c = split1.min(split2);
            if c > best {
                best = c;
            }
        }
    }
    best
}
