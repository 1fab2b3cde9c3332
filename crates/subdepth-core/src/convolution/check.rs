//! The `f64` pass: a rigorous bound on its error (the [`ErrorModel`]), the classes that could
//! be the maximum (eq. 15) within that bound, and their exact re-computation along the
//! candidates' common prefixes.

use std::collections::{HashMap, HashSet};

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{Signed, Zero};

use super::NormsJob;
use super::scalar::{ExactScalar, IntMask, Prepared, apply, l1};
use super::walk::Acc;
use crate::job::Job;

/// Candidates of one quantity at one level in the floating-point pass.
#[derive(Clone, Debug, Default)]
pub(super) struct Candidates {
    pub(super) best: f64,
    pub(super) list: Vec<(u64, f64)>,
    pub(super) pruned_len: usize,
    pub(super) overflow: bool,
    /// The rigorous bound on `|computed − exact|` of this quantity at this level.
    pub(super) err: f64,
}

/// More candidates than this at one level send that level to an exact wide-integer walk.
pub(super) const MAX_CANDIDATES: usize = 4096;

impl Candidates {
    pub(super) fn with_err(err: f64) -> Self {
        Candidates {
            err,
            ..Candidates::default()
        }
    }

    #[inline]
    pub(super) fn offer(&mut self, path: u64, v: f64) {
        if self.overflow {
            return;
        }
        if v > self.best {
            self.best = v;
        }
        if v >= self.best - 2.0 * self.err {
            self.list.push((path, v));
            if self.list.len() > 2 * self.pruned_len + 64 {
                self.prune();
            }
        }
    }

    pub(super) fn prune(&mut self) {
        let cut = self.best - 2.0 * self.err;
        self.list.retain(|(_, x)| *x >= cut);
        self.pruned_len = self.list.len();
        if self.pruned_len > MAX_CANDIDATES {
            self.overflow = true;
            self.list = Vec::new();
        }
    }

    pub(super) fn absorb(&mut self, later: Candidates) {
        self.overflow |= later.overflow;
        if self.overflow {
            self.list = Vec::new();
            return;
        }
        self.best = self.best.max(later.best);
        self.list.extend(later.list);
        if self.list.len() > 2 * self.pruned_len + 64 {
            self.prune();
        }
    }

    /// Drops what the final best excludes; true if too many candidates remain.
    pub(super) fn finish(&mut self) -> bool {
        if !self.overflow {
            self.prune();
        }
        self.overflow
    }
}

pub(super) struct FloatAcc {
    /// `cands[level − 1][quantity]`: one per mask, then the shared product.
    pub(super) cands: Vec<Vec<Candidates>>,
    pub(super) masks: usize,
    pub(super) paired: bool,
}

impl Acc for FloatAcc {
    type T = f64;
    #[inline]
    fn visit(&mut self, level: usize, path: u64, vecs: &[Vec<f64>]) {
        let c = &mut self.cands[level - 1];
        let mut norms = [0.0f64; 2];
        for (i, v) in vecs.iter().enumerate() {
            let n = l1(v);
            c[i].offer(path, n);
            if i < 2 {
                norms[i] = n;
            }
        }
        if self.paired {
            c[self.masks].offer(path, norms[0] * norms[1]);
        }
    }

    fn absorb(&mut self, later: Self) {
        for (c, l) in self.cands.iter_mut().zip(later.cands) {
            for (a, b) in c.iter_mut().zip(l) {
                a.absorb(b);
            }
        }
    }

    fn fresh(&self) -> Self {
        FloatAcc {
            cands: self
                .cands
                .iter()
                .map(|c| c.iter().map(|x| Candidates::with_err(x.err)).collect())
                .collect(),
            masks: self.masks,
            paired: self.paired,
        }
    }
}

/// The exact class norms (integers over `denom^k`) of every mask at the classes `wanted`
/// (`(level, residue)`), by one walk through their common prefixes only: the prefix of level
/// `j` of the class `(k, r)` is `(j, r mod m^j)`, and `(j + 1, r' + m^j e)` is the child `e` of
/// `(j, r')` (the masks are prepared for arity `m`).
pub(super) fn exact_norms_at<T: ExactScalar>(
    masks: &[Prepared<T>],
    wanted: &HashSet<(usize, u64)>,
) -> HashMap<(usize, u64), Vec<BigInt>> {
    let m = masks.first().map_or(2, Prepared::arity) as u64;
    let mut needed = HashSet::new();
    for &(k, p) in wanted {
        let mut place = 1u64;
        for j in 1..=k {
            // m^j ≤ m^k ≤ 2^62: no overflow.
            place *= m;
            needed.insert((j, p % place));
        }
    }
    let mut out = HashMap::with_capacity(wanted.len());
    let unit = vec![vec![T::unit()]; masks.len()];
    let mut stack: Vec<(usize, u64, u64, Vec<Vec<T>>)> = vec![(0, 0, 1, unit)];
    while let Some((level, path, place, w)) = stack.pop() {
        for e in 0..m {
            let key = (level + 1, path + e * place);
            if !needed.contains(&key) {
                continue;
            }
            let child: Vec<Vec<T>> = masks
                .iter()
                .zip(&w)
                .map(|(d, v)| {
                    let mut o = Vec::new();
                    apply(e as usize, d, v, &mut o);
                    o
                })
                .collect();
            if wanted.contains(&key) {
                out.insert(key, child.iter().map(|v| l1(v).to_big()).collect());
            }
            // m^{level+1} ≤ 2^62 whenever level + 1 < k for a wanted class of level k.
            stack.push((key.0, key.1, place.saturating_mul(m), child));
        }
    }
    out
}

/// Rigorous bounds on the error of the `f64` walk, per level (index `k − 1`).
///
/// With `ŵ_j` the computed class vector of level `j` and `w_j` the exact one, each step makes
/// `ŵ_j = T ŵ_{j−1} + δ_j` with `‖δ_j‖₁ ≤ γ c ‖ŵ_{j−1}‖₁` (`γ = γ_{n+2}` for `n`-term dot
/// products of rounded coefficients, `c` the per-level `ℓ1` growth), and the exact maps carry
/// `δ_j` to level `k` with `ℓ1→ℓ1` norm at most `D_{k−j}`: the columns of the composed map
/// `T_{e_k}⋯T_{e_{j+1}}` are residue classes of `C^{[k−j]}`. So
/// `‖ŵ_k − w_k‖₁ ≤ E_k = Σ_j U_{k−j} γ c (U_{j−1} + E_{j−1})` for any `U_m ≥ D_m`. `U_m` is the
/// exact `D_m` (rounded up) for small `m`, then the submultiplicative `min_a U_a U_{m−a}`
/// (`D_m = ‖S^m‖∞`): far below the a-priori `c^m`.
///
/// Nothing here assumes two maps per level; for arity `m`: `c` is the largest residue-class
/// sum of `|d|` mod `m` (the largest column sum of every `T_e`, as for `m = 2`); a dot product
/// `(T_e ŵ)_q` has at most `⌈|d|/m⌉ ≤ |d| ≤ n` terms; a class vector has at most
/// `max(1, |d| − 1) ≤ n` entries (`L ≤ |d| − 1` gives `⌊(L + |d| − 2)/m⌋ + 1 ≤ |d| − 1`), so
/// the `f64` `ℓ1` sum has `γ_n` relative error;
/// one step makes at most `n²` products (the underflow term); the composed maps are residue
/// classes of `C^{[k−j]}` mod `m^{k−j}`, so `D_{k−j}` of arity `m` bounds them. The factors
/// `2` are a safety margin on the whole bound, and the candidates keep everything within
/// twice the bound of the best (two computed values, each off by at most the bound).
/// `U_m` uses the exact levels `1..=L` with `m^L ≤ 2^10` ([`model_levels`]).
pub(super) struct ErrorModel {
    /// `|n̂ − ‖w_k‖₁| ≤ norm[mask][k−1]` for every class norm.
    pub(super) norm: Vec<Vec<f64>>,
    /// The same for the shared product.
    pub(super) product: Vec<f64>,
}

/// The smallest `f64` not below `x`.
pub(super) fn f64_up(x: &BigRational) -> f64 {
    let mut f = crate::exact::to_f64(x);
    while f.is_finite() && BigRational::from_float(f).is_some_and(|g| g < *x) {
        f = f.next_up();
    }
    f
}

/// Levels computed exactly first, for the [`ErrorModel`]'s `U_m`: the binary walk's 10, and
/// for arity `m` the largest `L` with `m^L ≤ 2^10` (about as many classes).
pub(super) fn model_levels(arity: usize) -> usize {
    super::levels_within(arity, 10).max(1)
}

pub(super) fn error_model(
    masks: &[Vec<BigRational>],
    ints: &[IntMask],
    k_max: usize,
    arity: usize,
) -> ErrorModel {
    let u = f64::EPSILON / 2.0;
    let up = 1.0 + 8.0 * u;
    let levels = model_levels(arity);
    let exact_levels = if k_max > levels {
        NormsJob::try_new_arity(masks, levels, arity)
            .map(|j| j.with_threads(1).finish())
            .ok()
    } else {
        None
    };
    let mut norm = Vec::with_capacity(masks.len());
    let mut bounds = Vec::with_capacity(masks.len());
    for (mi, (mask, m)) in masks.iter().zip(ints).enumerate() {
        let c = f64_up(&BigRational::new(m.growth(arity), m.denom.clone()));
        let n = mask.len().max(2) as f64;
        let gamma = |n: f64| n * u / (1.0 - n * u) * up;
        let g = gamma(n + 2.0);
        // U_0 = 1, U_m ≥ D_m.
        let mut bound = vec![1.0f64];
        for k in 1..=k_max {
            let mut b = c.powi(k as i32) * (1.0 + 4.0 * k as f64 * u);
            if let Some(levels) = &exact_levels
                && let Some(l) = levels.get(k - 1)
            {
                b = b.min(f64_up(&l.sup[mi]));
            }
            for a in 1..k {
                b = b.min(bound[a] * bound[k - a] * up);
            }
            bound.push(b);
        }
        // Underflow: every product may lose up to the smallest subnormal.
        let tiny = f64::from_bits(1) * n * n * 4.0;
        let mut e = vec![0.0f64];
        for k in 1..=k_max {
            let mut acc = 0.0;
            for j in 1..=k {
                acc += bound[k - j] * (g * c * (bound[j - 1] + e[j - 1]) + tiny);
            }
            e.push(acc * up);
        }
        let per: Vec<f64> = (1..=k_max)
            .map(|k| (e[k] + gamma(n) * (bound[k] + e[k])) * 2.0)
            .collect();
        norm.push(per);
        bounds.push(bound);
    }
    let product = if masks.len() >= 2 {
        (0..k_max)
            .map(|i| {
                let (ef, ed) = (norm[0][i], norm[1][i]);
                let (bf, bd) = (bounds[0][i + 1] + ef, bounds[1][i + 1] + ed);
                (ef * bd + ed * bf + ef * ed + 4.0 * u * bf * bd) * 2.0
            })
            .collect()
    } else {
        Vec::new()
    };
    ErrorModel { norm, product }
}

/// Is every coefficient's `f64` within `2u` of it (relative), so that the error model holds?
pub(super) fn floats_ok(masks: &[Vec<BigRational>]) -> bool {
    let u2 = BigRational::from_float(f64::EPSILON).expect("finite");
    masks.iter().flatten().all(|x| {
        let f = crate::exact::to_f64(x);
        if x.is_zero() {
            return f == 0.0;
        }
        f.is_normal() && BigRational::from_float(f).is_some_and(|g| (g - x).abs() <= &u2 * x.abs())
    })
}
