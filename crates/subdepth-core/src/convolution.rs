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
//! The walk runs in exact integers (the mask over a common denominator) when an a-priori bound
//! proves that `i128` cannot overflow. Otherwise it runs in `f64` with a rigorous error bound,
//! keeps every class whose norm could be the maximum, and recomputes those exactly; if too many
//! classes tie, it falls back to an exact big-integer walk. The result is exact in every case.
//!
//! Several masks can be walked together (the surface case, eqs. 16-22): the same residue class
//! `j` of each, which also gives the paper's shared-`j` products of Table 7.

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};

/// The norms of one level `k` of the walk.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LevelNorms {
    /// The level `k` (number of convolutions, the paper's `k0`).
    pub k: usize,
    /// For each mask: `max_r Σ_n |C^{[k]}_{r+2^k n}|` (eqs. 15, 21, 22).
    pub sup: Vec<BigRational>,
    /// For each mask: a residue `r mod 2^k` attaining `sup`.
    pub argmax: Vec<u64>,
    /// With two or more masks: `max_r (Σ_n |C^{[k],0}_{r+2^k n}|)(Σ_n |C^{[k],1}_{r+2^k n}|)`
    /// for the first two, the shared-`j` product that reproduces Table 7, and a residue
    /// attaining it.
    pub shared: Option<(BigRational, u64)>,
}

/// Which arithmetic a [`NormsJob`] walked in (every result is exact whichever it was).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Backend {
    /// Exact `i128` integers over the common denominator (an a-priori bound proved no overflow).
    Int128,
    /// `f64` with a rigorous error bound, then exact re-computation of the candidate classes.
    FloatThenExact,
    /// As `FloatThenExact`, but too many classes tied: an exact big-integer walk followed.
    BigInt,
}

/// Where a [`NormsJob`] is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JobStatus {
    /// Still working: `fraction` of the work done so far (0..1).
    Running {
        /// Fraction done.
        fraction: f64,
    },
    /// Finished: [`NormsJob::result`] returns the norms.
    Done,
}

trait Scalar: Clone + Default + PartialOrd {
    fn unit() -> Self;
    fn mul_add(acc: &mut Self, a: &Self, b: &Self);
    fn add_abs(acc: &mut Self, x: &Self);
    fn product(a: &Self, b: &Self) -> Self;
}

impl Scalar for i128 {
    fn unit() -> Self {
        1
    }
    #[inline]
    fn mul_add(acc: &mut Self, a: &Self, b: &Self) {
        *acc += a * b;
    }
    #[inline]
    fn add_abs(acc: &mut Self, x: &Self) {
        *acc += x.abs();
    }
    fn product(a: &Self, b: &Self) -> Self {
        a * b
    }
}

impl Scalar for f64 {
    fn unit() -> Self {
        1.0
    }
    #[inline]
    fn mul_add(acc: &mut Self, a: &Self, b: &Self) {
        *acc += a * b;
    }
    #[inline]
    fn add_abs(acc: &mut Self, x: &Self) {
        *acc += x.abs();
    }
    fn product(a: &Self, b: &Self) -> Self {
        a * b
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
    fn product(a: &Self, b: &Self) -> Self {
        a * b
    }
}

/// One step of the class recursion: `(T_e w)_q = Σ_p d_{e+2q−p} w_p`.
fn apply<T: Scalar>(e: usize, d: &[T], w: &[T], out: &mut Vec<T>) {
    out.clear();
    let (ld, lw) = (d.len(), w.len());
    if ld == 0 || lw == 0 || lw + ld - 2 < e {
        return;
    }
    let n = (lw + ld - 2 - e) / 2 + 1;
    for q in 0..n {
        let s = e + 2 * q;
        let p_lo = s.saturating_sub(ld - 1);
        let p_hi = (lw - 1).min(s);
        let mut acc = T::default();
        for p in p_lo..=p_hi {
            T::mul_add(&mut acc, &d[s - p], &w[p]);
        }
        out.push(acc);
    }
}

fn l1<T: Scalar>(w: &[T]) -> T {
    let mut acc = T::default();
    for x in w {
        T::add_abs(&mut acc, x);
    }
    acc
}

/// An explicit-stack depth-first walk over the classes of levels `1..=k_max`.
struct Walk<T> {
    masks: Vec<Vec<T>>,
    k_max: usize,
    /// `frames[level][mask]`: the class vectors of the node at `level` on the current path.
    frames: Vec<Vec<Vec<T>>>,
    next: Vec<u8>,
    depth: usize,
    path: u64,
    done: bool,
    visited: u64,
}

impl<T: Scalar> Walk<T> {
    fn new(masks: Vec<Vec<T>>, k_max: usize) -> Self {
        let m = masks.len();
        let cap = masks.iter().map(Vec::len).max().unwrap_or(1) + 2;
        let mut frames = vec![vec![Vec::with_capacity(cap); m]; k_max + 1];
        for v in &mut frames[0] {
            v.push(T::unit());
        }
        Walk {
            masks,
            k_max,
            frames,
            next: vec![0; k_max + 1],
            depth: 0,
            path: 0,
            done: k_max == 0,
            visited: 0,
        }
    }

    fn total(&self) -> u64 {
        (1u64 << (self.k_max + 1)) - 2
    }

    /// Visits up to `budget` nodes; `visit(level, path, vectors)`. Returns true when finished.
    fn run<V: FnMut(usize, u64, &[Vec<T>])>(&mut self, mut budget: u64, visit: &mut V) -> bool {
        while !self.done && budget > 0 {
            let e = self.next[self.depth];
            if e == 2 {
                if self.depth == 0 {
                    self.done = true;
                    break;
                }
                self.depth -= 1;
                continue;
            }
            self.next[self.depth] += 1;
            let child = self.depth + 1;
            let (lo, hi) = self.frames.split_at_mut(child);
            for (i, d) in self.masks.iter().enumerate() {
                apply(e as usize, d, &lo[self.depth][i], &mut hi[0][i]);
            }
            let mask = (1u64 << self.depth) - 1;
            let path = (self.path & mask) | ((e as u64) << self.depth);
            visit(child, path, &hi[0]);
            self.visited += 1;
            budget -= 1;
            if child < self.k_max {
                self.depth = child;
                self.path = path;
                self.next[child] = 0;
            }
        }
        self.done
    }
}

/// A mask over a common denominator: `d = coeffs / denom`.
#[derive(Clone, Debug)]
struct IntMask {
    coeffs: Vec<BigInt>,
    denom: BigInt,
}

impl IntMask {
    fn new(mask: &[BigRational]) -> Self {
        let denom = mask.iter().fold(BigInt::one(), |acc, x| acc.lcm(x.denom()));
        let coeffs = mask
            .iter()
            .map(|x| x.numer() * (&denom / x.denom()))
            .collect();
        IntMask { coeffs, denom }
    }
    /// `max(Σ_even |d|, Σ_odd |d|)` in integer units: the growth factor of `‖·‖₁` per level.
    fn growth(&self) -> BigInt {
        let mut s = [BigInt::zero(), BigInt::zero()];
        for (i, c) in self.coeffs.iter().enumerate() {
            s[i % 2] += c.abs();
        }
        let [a, b] = s;
        a.max(b)
    }
}

fn ratio(n: BigInt, d: &BigInt, k: usize) -> BigRational {
    BigRational::new(n, num_traits::pow(d.clone(), k))
}

/// Exact class vector of `mask` at level `k` for residue `r` (bits of `r`: `e_1` lowest), as
/// integers over `denom^k`.
fn class_ints(m: &IntMask, k: usize, r: u64) -> Vec<BigInt> {
    let mut w = vec![BigInt::one()];
    let mut out = Vec::new();
    for level in 0..k {
        let e = ((r >> level) & 1) as usize;
        apply(e, &m.coeffs, &w, &mut out);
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
    let m = IntMask::new(mask);
    let scale = num_traits::pow(m.denom.clone(), k);
    class_ints(&m, k, r)
        .into_iter()
        .map(|c| BigRational::new(c, scale.clone()))
        .collect()
}

#[derive(Clone, Debug)]
struct ExactBest<T> {
    sup: Vec<Option<(T, u64)>>,
    shared: Option<(T, u64)>,
}

fn exact_visitor<T: Scalar>(
    best: &mut [ExactBest<T>],
    paired: bool,
) -> impl FnMut(usize, u64, &[Vec<T>]) + '_ {
    move |level, path, vecs| {
        let b = &mut best[level - 1];
        let mut norms = Vec::with_capacity(vecs.len());
        for (i, v) in vecs.iter().enumerate() {
            let n = l1(v);
            if b.sup[i].as_ref().is_none_or(|(x, _)| n > *x) {
                b.sup[i] = Some((n.clone(), path));
            }
            norms.push(n);
        }
        if paired {
            let p = T::product(&norms[0], &norms[1]);
            if b.shared.as_ref().is_none_or(|(x, _)| p > *x) {
                b.shared = Some((p, path));
            }
        }
    }
}

/// Candidates of one quantity at one level in the floating-point pass.
#[derive(Clone, Debug, Default)]
struct Candidates {
    best: f64,
    list: Vec<(u64, f64)>,
    pruned_len: usize,
    overflow: bool,
    err: f64,
}

const MAX_CANDIDATES: usize = 1024;

impl Candidates {
    fn offer(&mut self, path: u64, v: f64, err: f64) {
        if self.overflow {
            return;
        }
        if v > self.best {
            self.best = v;
        }
        self.err = err;
        if v >= self.best - 2.0 * err {
            self.list.push((path, v));
            if self.list.len() > 2 * self.pruned_len + 64 {
                let cut = self.best - 2.0 * err;
                self.list.retain(|(_, x)| *x >= cut);
                self.pruned_len = self.list.len();
                if self.pruned_len > MAX_CANDIDATES {
                    self.overflow = true;
                    self.list.clear();
                }
            }
        }
    }

    /// Drops what the final best excludes; true if too many candidates remain.
    fn finish(&mut self) -> bool {
        let cut = self.best - 2.0 * self.err;
        self.list.retain(|(_, x)| *x >= cut);
        if self.list.len() > MAX_CANDIDATES {
            self.overflow = true;
            self.list.clear();
        }
        self.overflow
    }
}

/// Rigorous bounds on the error of the `f64` walk, per level (index `k − 1`).
struct ErrorModel {
    /// `|n̂ − ‖w_k‖₁| ≤ err[k−1]` for every class norm of each mask.
    norm: Vec<Vec<f64>>,
    /// The same for the shared product.
    product: Vec<f64>,
}

fn error_model(masks: &[Vec<BigRational>], k_max: usize) -> ErrorModel {
    let u = f64::EPSILON / 2.0;
    let mut norm = Vec::with_capacity(masks.len());
    let mut bounds = Vec::with_capacity(masks.len());
    for mask in masks {
        let m = IntMask::new(mask);
        // c = growth / denom, rounded up generously.
        let c =
            crate::exact::to_f64(&BigRational::new(m.growth(), m.denom.clone())) * (1.0 + 8.0 * u);
        let n = mask.len().max(2) as f64;
        let gamma = n * u / (1.0 - n * u);
        let g = gamma * (1.0 + u) + u;
        let mut per = Vec::with_capacity(k_max);
        let mut per_bound = Vec::with_capacity(k_max);
        for k in 1..=k_max {
            let kf = k as f64;
            let ck = c.powi(k as i32) * (1.0 + 4.0 * kf * u);
            let e = kf * g * (1.0 + g).powi(k as i32) * ck;
            // Underflow: every operation may also lose up to the smallest subnormal.
            let tiny = f64::from_bits(1) * n * n * kf * c.max(1.0).powi(k as i32) * 4.0;
            let err = (e + gamma * (ck + e) + tiny) * 2.0;
            per.push(err);
            per_bound.push(ck + err);
        }
        norm.push(per);
        bounds.push(per_bound);
    }
    let product = if masks.len() >= 2 {
        (0..k_max)
            .map(|i| {
                let (ef, ed) = (norm[0][i], norm[1][i]);
                let (bf, bd) = (bounds[0][i], bounds[1][i]);
                (ef * bd + ed * bf + ef * ed + 4.0 * u * bf * bd) * 2.0
            })
            .collect()
    } else {
        Vec::new()
    };
    ErrorModel { norm, product }
}

enum Stage {
    Int(Walk<i128>, Vec<ExactBest<i128>>),
    Float(Walk<f64>, Vec<Vec<Candidates>>, Box<ErrorModel>),
    Big(Walk<BigInt>, Vec<ExactBest<BigInt>>, Vec<LevelNorms>),
    Finished,
}

/// An incremental, exact computation of the convolution norms of levels `1..=K` for one or
/// more masks walked together (the same residue class of each).
///
/// Call [`step`](Self::step) with a budget of nodes until it reports [`JobStatus::Done`] (the
/// web page does this a slice per frame; dropping the job cancels it), or [`run`](Self::run).
///
/// ```
/// use subdepth_core::convolution::NormsJob;
/// use num_rational::BigRational;
/// let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
/// // Chaikin's true difference mask (eq. 7): every D_k is 2^-k.
/// let levels = NormsJob::new(&[vec![q(0, 1), q(1, 4), q(1, 2), q(1, 4)]], 3).run();
/// assert_eq!(levels[2].sup[0], q(1, 8));
/// ```
pub struct NormsJob {
    masks: Vec<Vec<BigRational>>,
    ints: Vec<IntMask>,
    k_max: usize,
    stage: Stage,
    result: Option<Vec<LevelNorms>>,
    total: u64,
    visited_before: u64,
    backend: Backend,
}

impl NormsJob {
    /// Prepares the walk for levels `1..=k_max` (`k_max ≤ 62`; callers cap it lower, see
    /// [`crate::constants::MAX_K0`]). The first two masks must have the same length for the
    /// shared product to pair the same `j` of eq. (20) (eq. 7 gives that).
    pub fn new(masks: &[Vec<BigRational>], k_max: usize) -> Self {
        assert!(k_max <= 62, "k_max {k_max} exceeds 62");
        assert!(!masks.is_empty(), "at least one mask");
        let ints: Vec<IntMask> = masks.iter().map(|m| IntMask::new(m)).collect();
        let paired = masks.len() >= 2;
        // Does every intermediate integer stay below 2^126? Class ℓ1 norms grow by at most
        // `growth` per level, partial sums and entries are bounded by the norm, and the shared
        // product by the product of norms.
        let limit = BigInt::one() << 126u32;
        let pows: Vec<BigInt> = ints
            .iter()
            .map(|m| num_traits::pow(m.growth().max(BigInt::one()), k_max))
            .collect();
        let fits = pows.iter().all(|p| *p < limit)
            && (!paired || &pows[0] * &pows[1] < limit)
            && ints
                .iter()
                .all(|m| m.coeffs.iter().all(|c| c.abs() < limit));
        let backend = if fits || k_max == 0 {
            Backend::Int128
        } else {
            Backend::FloatThenExact
        };
        let stage = if fits || k_max == 0 {
            let m: Vec<Vec<i128>> = ints
                .iter()
                .map(|m| {
                    m.coeffs
                        .iter()
                        .map(|c| c.to_i128().expect("checked"))
                        .collect()
                })
                .collect();
            Stage::Int(Walk::new(m, k_max), empty_best(masks.len(), k_max))
        } else {
            let m: Vec<Vec<f64>> = masks
                .iter()
                .map(|m| m.iter().map(crate::exact::to_f64).collect())
                .collect();
            let cands = vec![vec![Candidates::default(); masks.len() + usize::from(paired)]; k_max];
            Stage::Float(
                Walk::new(m, k_max),
                cands,
                Box::new(error_model(masks, k_max)),
            )
        };
        let total = if k_max == 0 {
            0
        } else {
            (1u64 << (k_max + 1)) - 2
        };
        NormsJob {
            masks: masks.to_vec(),
            ints,
            k_max,
            stage,
            result: None,
            total,
            visited_before: 0,
            backend,
        }
    }

    /// The arithmetic the walk uses (so far: a tie-heavy float pass switches to big integers).
    pub fn backend(&self) -> Backend {
        self.backend
    }

    /// Advances by at most `budget` class nodes (each costs `O(|d|²)`).
    pub fn step(&mut self, budget: u64) -> JobStatus {
        let paired = self.masks.len() >= 2;
        let finished = match &mut self.stage {
            Stage::Finished => return JobStatus::Done,
            Stage::Int(walk, best) => {
                let mut v = exact_visitor(best, paired);
                walk.run(budget, &mut v)
            }
            Stage::Float(walk, cands, model) => {
                let mut visit = |level: usize, path: u64, vecs: &[Vec<f64>]| {
                    let c = &mut cands[level - 1];
                    let mut norms = [0.0f64; 2];
                    for (i, v) in vecs.iter().enumerate() {
                        let n = l1(v);
                        c[i].offer(path, n, model.norm[i][level - 1]);
                        if i < 2 {
                            norms[i] = n;
                        }
                    }
                    if paired {
                        c[vecs.len()].offer(path, norms[0] * norms[1], model.product[level - 1]);
                    }
                };
                let done = walk.run(budget, &mut visit);
                if done {
                    self.visited_before = walk.visited;
                }
                done
            }
            Stage::Big(walk, best, _) => {
                let mut v = exact_visitor(best, paired);
                walk.run(budget, &mut v)
            }
        };
        if finished {
            match self.stage {
                Stage::Int(..) => {
                    let levels = self.finish_exact_int();
                    self.result = Some(levels);
                }
                Stage::Float(..) => self.verify_candidates(),
                Stage::Big(..) => self.finish_big(),
                Stage::Finished => {}
            }
        }
        if matches!(self.stage, Stage::Finished) {
            JobStatus::Done
        } else {
            JobStatus::Running {
                fraction: self.fraction(),
            }
        }
    }

    fn fraction(&self) -> f64 {
        let (visited, total) = match &self.stage {
            Stage::Int(w, _) => (w.visited, w.total()),
            Stage::Float(w, _, _) => (w.visited, w.total()),
            // The exact fallback walk repeats the work: show it as the second half.
            Stage::Big(w, _, _) => (w.visited + self.total, 2 * self.total),
            Stage::Finished => return 1.0,
        };
        if total == 0 {
            1.0
        } else {
            visited as f64 / total as f64
        }
    }

    /// Runs to the end.
    pub fn run(mut self) -> Vec<LevelNorms> {
        while self.step(1 << 16) != JobStatus::Done {}
        self.result.take().expect("finished")
    }

    /// The norms once [`step`](Self::step) reported [`JobStatus::Done`].
    pub fn result(&self) -> Option<&[LevelNorms]> {
        self.result.as_deref()
    }

    /// The number of class nodes the walk visits in all (`2^{K+1} − 2`).
    pub fn total_nodes(&self) -> u64 {
        self.total
    }

    fn finish_exact_int(&mut self) -> Vec<LevelNorms> {
        let Stage::Int(_, best) = std::mem::replace(&mut self.stage, Stage::Finished) else {
            unreachable!()
        };
        let to_big = |b: &ExactBest<i128>| ExactBest {
            sup: b
                .sup
                .iter()
                .map(|s| s.as_ref().map(|(x, p)| (BigInt::from(*x), *p)))
                .collect(),
            shared: b.shared.as_ref().map(|(x, p)| (BigInt::from(*x), *p)),
        };
        let big: Vec<ExactBest<BigInt>> = best.iter().map(to_big).collect();
        self.levels_from_best(&big)
    }

    fn levels_from_best(&self, best: &[ExactBest<BigInt>]) -> Vec<LevelNorms> {
        best.iter()
            .enumerate()
            .map(|(i, b)| {
                let k = i + 1;
                let (sup, argmax) = b
                    .sup
                    .iter()
                    .zip(&self.ints)
                    .map(|(s, m)| {
                        let (n, p) = s.clone().expect("every level visited");
                        (ratio(n, &m.denom, k), p)
                    })
                    .unzip();
                let shared = b.shared.as_ref().map(|(n, p)| {
                    let den = &self.ints[0].denom * &self.ints[1].denom;
                    (ratio(n.clone(), &den, k), *p)
                });
                LevelNorms {
                    k,
                    sup,
                    argmax,
                    shared,
                }
            })
            .collect()
    }

    /// After the `f64` pass: exact norms of the candidate classes; levels with too many
    /// candidates go to an exact big-integer walk.
    fn verify_candidates(&mut self) {
        let Stage::Float(_, mut cands, _) = std::mem::replace(&mut self.stage, Stage::Finished)
        else {
            unreachable!()
        };
        let paired = self.masks.len() >= 2;
        let mut levels = Vec::with_capacity(self.k_max);
        let mut need_big = 0usize;
        for (i, per) in cands.iter_mut().enumerate() {
            let k = i + 1;
            let mut overflow = false;
            for c in per.iter_mut() {
                overflow |= c.finish();
            }
            if overflow {
                need_big = k;
                levels.push(None);
                continue;
            }
            let mut memo: std::collections::HashMap<(u64, usize), BigInt> = Default::default();
            let mut norm_of = |mask: usize, path: u64, ints: &[IntMask]| -> BigInt {
                memo.entry((path, mask))
                    .or_insert_with(|| l1(&class_ints(&ints[mask], k, path)))
                    .clone()
            };
            let mut sup = Vec::new();
            let mut argmax = Vec::new();
            for (mi, m) in self.ints.iter().enumerate() {
                let (n, p) = per[mi]
                    .list
                    .iter()
                    .map(|(p, _)| (norm_of(mi, *p, &self.ints), *p))
                    .max_by(|a, b| a.0.cmp(&b.0).then(b.1.cmp(&a.1)))
                    .expect("a candidate at every level");
                sup.push(ratio(n, &m.denom, k));
                argmax.push(p);
            }
            let shared = paired.then(|| {
                let (n, p) = per[self.masks.len()]
                    .list
                    .iter()
                    .map(|(p, _)| (norm_of(0, *p, &self.ints) * norm_of(1, *p, &self.ints), *p))
                    .max_by(|a, b| a.0.cmp(&b.0).then(b.1.cmp(&a.1)))
                    .expect("a candidate at every level");
                let den = &self.ints[0].denom * &self.ints[1].denom;
                (ratio(n, &den, k), p)
            });
            levels.push(Some(LevelNorms {
                k,
                sup,
                argmax,
                shared,
            }));
        }
        if need_big == 0 {
            self.result = Some(levels.into_iter().map(|l| l.expect("verified")).collect());
            self.stage = Stage::Finished;
        } else {
            let m: Vec<Vec<BigInt>> = self.ints.iter().map(|m| m.coeffs.clone()).collect();
            let partial: Vec<LevelNorms> = levels.into_iter().flatten().collect();
            self.backend = Backend::BigInt;
            self.stage = Stage::Big(
                Walk::new(m, need_big),
                empty_best(self.masks.len(), need_big),
                partial,
            );
        }
    }

    fn finish_big(&mut self) {
        let Stage::Big(_, best, partial) = std::mem::replace(&mut self.stage, Stage::Finished)
        else {
            unreachable!()
        };
        let mut levels = self.levels_from_best(&best);
        // Levels the f64 pass verified beyond the exact walk's depth.
        levels.extend(partial.into_iter().filter(|l| l.k > best.len()));
        levels.sort_by_key(|l| l.k);
        self.result = Some(levels);
    }
}

fn empty_best<T: Clone>(m: usize, k_max: usize) -> Vec<ExactBest<T>> {
    vec![
        ExactBest {
            sup: vec![None; m],
            shared: None
        };
        k_max
    ]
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
pub fn sup_norms(mask: &[BigRational], k_max: usize) -> Vec<BigRational> {
    NormsJob::new(&[mask.to_vec()], k_max)
        .run()
        .into_iter()
        .map(|l| l.sup.into_iter().next().expect("one mask"))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64, d: i64) -> BigRational {
        BigRational::new(n.into(), d.into())
    }

    /// The walk in f64 with verification must agree with the exact integer walk.
    #[test]
    fn float_path_matches_int_path() {
        let mask = vec![
            q(-3, 256),
            q(22, 256),
            q(128, 256),
            q(-22, 256),
            q(3, 256),
            q(1, 7),
        ];
        let m = IntMask::new(&mask);
        let ints: Vec<i128> = m.coeffs.iter().map(|c| c.to_i128().unwrap()).collect();
        let mut best = empty_best::<i128>(1, 8);
        let mut w = Walk::new(vec![ints], 8);
        {
            let mut v = exact_visitor(&mut best, false);
            while !w.run(1000, &mut v) {}
        }
        let mut job = NormsJob::new(std::slice::from_ref(&mask), 8);
        // Force the float stage.
        let fm: Vec<Vec<f64>> = vec![mask.iter().map(crate::exact::to_f64).collect()];
        job.stage = Stage::Float(
            Walk::new(fm, 8),
            vec![vec![Candidates::default(); 1]; 8],
            Box::new(error_model(std::slice::from_ref(&mask), 8)),
        );
        while job.step(777) != JobStatus::Done {}
        let res = job.result().unwrap();
        for (k, b) in best.iter().enumerate() {
            let (n, _) = b.sup[0].unwrap();
            assert_eq!(res[k].sup[0], ratio(BigInt::from(n), &m.denom, k + 1));
        }
    }
}
