//! The job: [`NormsJob`], its stages (exact `i128`; `f64` then exact re-checks; exact wide
//! integers) and the backend each uses.

use std::collections::HashSet;

use ethnum::I256;
use num_bigint::BigInt;
use num_rational::BigRational;

use super::check::{Candidates, FloatAcc, error_model, exact_norms_at, floats_ok};
use super::scalar::{ExactScalar, IntMask, Prepared, exact_backend, fits};
use super::walk::{ExactAcc, ExactBest, Phase, Share, share_nodes, split_level};
use super::{
    Backend, JobStatus, LevelNorms, MAX_ARITY, MAX_LEVELS, NormsError, default_threads, max_levels,
    ratio, walk_order,
};
use crate::job::{FINISH_BUDGET, Job};

pub(super) enum Stage {
    /// Not started: the stage is built on the first step (so that [`NormsJob::part`] costs
    /// nothing).
    Pending,
    Int(Phase<ExactAcc<i128>>),
    Float(Phase<FloatAcc>),
    Wide(Phase<ExactAcc<I256>>, Vec<LevelNorms>),
    Big(Phase<ExactAcc<BigInt>>, Vec<LevelNorms>),
    Finished,
}

/// An incremental, exact computation of the convolution norms of levels `1..=K` for one or
/// more masks walked together (the same residue class of each).
///
/// A [`Job`]: call [`Job::step`] with a budget of nodes until it reports [`JobStatus::Done`] (the
/// web page's worker does this a slice at a time; dropping the job cancels it), or
/// [`Job::finish`] at once.
/// Natively the walk splits the tree of classes at a shallow level and walks the subtrees on
/// [`default_threads`] threads ([`with_threads`](Self::with_threads) to choose); the result,
/// residues included, is the same for every number of threads. [`part`](Self::part) restricts
/// a job to a share of the tree, for workers that share no memory ([`merge_levels`](super::merge_levels) joins them).
///
/// ```
/// use subdepth_core::convolution::NormsJob;
/// use subdepth_core::{BigRational, Job};
/// let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
/// // Chaikin's true difference mask (eq. 7): every D_k is 2^-k.
/// let levels = NormsJob::new(&[vec![q(0, 1), q(1, 4), q(1, 2), q(1, 4)]], 3).finish();
/// assert_eq!(levels[2].sup[0], q(1, 8));
/// ```
pub struct NormsJob {
    pub(super) masks: Vec<Vec<BigRational>>,
    pub(super) ints: Vec<IntMask>,
    pub(super) k_max: usize,
    /// The number `m` of maps per level (the arity of the operator).
    pub(super) arity: usize,
    pub(super) threads: usize,
    /// The level the tree is split at (fixed by `k_max`, so that every part and every fallback
    /// walk deals out the same subtrees).
    pub(super) split: usize,
    pub(super) share: Share,
    pub(super) stage: Stage,
    pub(super) result: Option<Vec<LevelNorms>>,
    pub(super) backend: Backend,
}

impl std::fmt::Debug for NormsJob {
    /// The walk's shape and where it is (not its class vectors).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("NormsJob")
            .field("masks", &self.masks.len())
            .field("k_max", &self.k_max)
            .field("arity", &self.arity)
            .field("threads", &self.threads)
            .field("split", &self.split)
            .field("backend", &self.backend)
            .field("progress", &self.progress())
            .field("done", &self.result.is_some())
            .finish()
    }
}

impl Job for NormsJob {
    type Output = Vec<LevelNorms>;

    /// Advances by at most `budget` class nodes (each costs `O(|d|²/m)`); with more than one
    /// thread and a split tree (`K > 12` for `m = 2`), by whole subtrees of
    /// `m + … + m^{K−split}` nodes, at least one per thread.
    fn step(&mut self, budget: u64) -> JobStatus {
        if matches!(self.stage, Stage::Pending) {
            self.stage = self.first_stage();
        }
        let threads = self.threads;
        let finished = match &mut self.stage {
            Stage::Finished => return JobStatus::Done,
            Stage::Pending => false,
            Stage::Int(p) => p.step(budget, threads),
            Stage::Float(p) => p.step(budget, threads),
            Stage::Wide(p, _) => p.step(budget, threads),
            Stage::Big(p, _) => p.step(budget, threads),
        };
        if finished {
            match std::mem::replace(&mut self.stage, Stage::Finished) {
                Stage::Int(p) => self.result = Some(self.levels_from_best(&to_big(p.acc))),
                Stage::Float(p) => self.verify_candidates(p.acc),
                Stage::Wide(p, partial) => self.finish_exact(to_big(p.acc), partial),
                Stage::Big(p, partial) => self.finish_exact(to_big(p.acc), partial),
                Stage::Finished | Stage::Pending => {}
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

    fn progress(&self) -> f64 {
        self.fraction()
    }

    fn finish(mut self) -> Vec<LevelNorms> {
        while self.step(FINISH_BUDGET) != JobStatus::Done {}
        self.result.take().expect("a finished walk has its norms")
    }
}

impl NormsJob {
    /// Prepares the walk for levels `1..=k_max` (callers cap it lower, see
    /// [`crate::constants::MAX_K0`]). The first two masks must have the same length for the
    /// shared product to pair the same `j` of eq. (20) (eq. 7 gives that).
    ///
    /// # Panics
    ///
    /// If `k_max > 62` or `masks` is empty; [`try_new`](Self::try_new) returns an error instead.
    pub fn new(masks: &[Vec<BigRational>], k_max: usize) -> Self {
        Self::try_new(masks, k_max).unwrap_or_else(|e| panic!("{e}"))
    }

    /// As [`new`](Self::new), with an error for `k_max > 62` or no masks.
    ///
    /// ```
    /// use subdepth_core::convolution::{NormsError, NormsJob};
    /// assert_eq!(NormsJob::try_new(&[], 3).err(), Some(NormsError::NoMasks));
    /// ```
    pub fn try_new(masks: &[Vec<BigRational>], k_max: usize) -> Result<Self, NormsError> {
        Self::try_new_arity(masks, k_max, 2)
    }

    /// The walk for masks of an m-ary operator `(S u)_j = Σ_n d_{j − m n} u_n`, `m = arity`:
    /// eq. (15)'s analogue `D_k = max_r Σ_n |C^{[k]}_{r + m^k n}|` over `r mod m^k`, with
    /// `C^{[k]}(z) = d(z) d(z^m) … d(z^{m^{k−1}})`, by the walk over the m-ary tree of classes
    /// (`m` maps `T_e` per level, `m^k` classes at level `k`). `arity = 2` is
    /// [`try_new`](Self::try_new), result for result.
    ///
    /// Errors: [`NormsError::BadArity`] unless `2 ≤ arity ≤` [`MAX_ARITY`];
    /// [`NormsError::TooDeep`] (`m = 2`) or [`NormsError::TooDeepForArity`] for
    /// `k_max >` [`max_levels`]`(arity)`; [`NormsError::NoMasks`]. Callers cap `k_max` far
    /// lower: [`max_k0`](super::max_k0) keeps `m^{k_max} ≤ 2^22` classes.
    ///
    /// ```
    /// use subdepth_core::convolution::NormsJob;
    /// use subdepth_core::{BigRational, Job};
    /// let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
    /// // The ternary 2-point interpolating scheme's difference mask, z²ã(z)/(1 + z + z²) with
    /// // rules (1, 0), (2/3, 1/3), (1/3, 2/3): (1/3, 1/3, 1/3), and D_k = 3^-k.
    /// let d = vec![q(1, 3), q(1, 3), q(1, 3)];
    /// let job = NormsJob::try_new_arity(&[d], 4, 3)?;
    /// assert_eq!(job.arity(), 3);
    /// let levels = job.finish();
    /// assert_eq!(levels[3].sup[0], q(1, 81));
    /// assert!(levels[3].argmax[0] < 81); // a residue mod 3^4
    /// # Ok::<(), subdepth_core::convolution::NormsError>(())
    /// ```
    pub fn try_new_arity(
        masks: &[Vec<BigRational>],
        k_max: usize,
        arity: usize,
    ) -> Result<Self, NormsError> {
        if !(2..=MAX_ARITY).contains(&arity) {
            return Err(NormsError::BadArity(arity));
        }
        if arity == 2 && k_max > MAX_LEVELS {
            return Err(NormsError::TooDeep(k_max));
        }
        if k_max > max_levels(arity) {
            return Err(NormsError::TooDeepForArity {
                k_max,
                arity,
                max: max_levels(arity),
            });
        }
        if masks.is_empty() {
            return Err(NormsError::NoMasks);
        }
        let ints: Vec<IntMask> = masks.iter().map(|m| IntMask::new(m)).collect();
        let backend = choose_backend(masks, &ints, k_max, arity);
        Ok(NormsJob {
            masks: masks.to_vec(),
            ints,
            k_max,
            arity,
            threads: default_threads(),
            split: split_level(k_max, arity),
            share: Share::WHOLE,
            stage: Stage::Pending,
            result: None,
            backend,
        })
    }

    /// The stage the walk starts in, for its backend.
    pub(super) fn first_stage(&self) -> Stage {
        let (k_max, split, share, arity) = (self.k_max, self.split, self.share, self.arity);
        match self.backend {
            Backend::Int128 => {
                let m = self.ints.iter().map(|m| m.to::<i128>(arity)).collect();
                let acc = ExactAcc::new(self.masks.len(), k_max);
                Stage::Int(Phase::new(m, k_max, arity, split, share, acc))
            }
            Backend::FloatThenExact => self.float_stage(),
            Backend::Wide | Backend::BigInt => self.exact_stage(k_max, Vec::new()).1,
        }
    }

    pub(super) fn float_stage(&self) -> Stage {
        let (masks, k_max, arity) = (&self.masks, self.k_max, self.arity);
        let model = error_model(masks, &self.ints, k_max, arity);
        let paired = masks.len() >= 2;
        let cands = (0..k_max)
            .map(|i| {
                let mut c: Vec<Candidates> = model
                    .norm
                    .iter()
                    .map(|e| Candidates::with_err(e[i]))
                    .collect();
                if paired {
                    c.push(Candidates::with_err(model.product[i]));
                }
                c
            })
            .collect();
        let acc = FloatAcc {
            cands,
            masks: masks.len(),
            paired,
        };
        let m = masks
            .iter()
            .map(|m| {
                let f = m.iter().map(crate::exact::to_f64).collect();
                Prepared::new(f, arity, |x| *x == 0.0)
            })
            .collect();
        Stage::Float(Phase::new(m, k_max, arity, self.split, self.share, acc))
    }

    /// An exact walk of (this job's share of) levels `1..=k` in the narrowest integers past
    /// `i128` that fit, split where the whole job is split.
    pub(super) fn exact_stage(&self, k: usize, partial: Vec<LevelNorms>) -> (Backend, Stage) {
        let (ints, split, share, arity) = (&self.ints, self.split, self.share, self.arity);
        match exact_backend(ints, k, arity) {
            Backend::Wide => {
                let m = ints.iter().map(|m| m.to::<I256>(arity)).collect();
                let phase = Phase::new(m, k, arity, split, share, ExactAcc::new(ints.len(), k));
                (Backend::Wide, Stage::Wide(phase, partial))
            }
            _ => {
                let m = ints.iter().map(|m| m.to::<BigInt>(arity)).collect();
                let phase = Phase::new(m, k, arity, split, share, ExactAcc::new(ints.len(), k));
                (Backend::BigInt, Stage::Big(phase, partial))
            }
        }
    }

    /// Walks on `n` threads (at least 1; 1 on `wasm32` whatever `n`).
    pub fn with_threads(mut self, n: usize) -> Self {
        self.set_threads(n);
        self
    }

    /// Sets the number of threads for the rest of the walk (see [`with_threads`](Self::with_threads)).
    pub fn set_threads(&mut self, n: usize) {
        self.threads = if cfg!(target_arch = "wasm32") {
            1
        } else {
            n.max(1)
        };
    }

    /// The number of threads the walk uses.
    pub fn threads(&self) -> usize {
        self.threads
    }

    /// The arithmetic the walk uses (so far: a tie-heavy float pass switches to wide integers).
    pub fn backend(&self) -> Backend {
        self.backend
    }

    pub(super) fn fraction(&self) -> f64 {
        match &self.stage {
            Stage::Int(p) => p.fraction(),
            Stage::Float(p) => p.fraction(),
            // The exact fallback walk repeats the work: show it as the second half.
            Stage::Wide(p, _) => 0.5 + 0.5 * p.fraction(),
            Stage::Big(p, _) => 0.5 + 0.5 * p.fraction(),
            Stage::Pending => 0.0,
            Stage::Finished => 1.0,
        }
    }

    /// The norms once [`Job::step`] reported [`JobStatus::Done`].
    pub fn result(&self) -> Option<&[LevelNorms]> {
        self.result.as_deref()
    }

    /// The number of class nodes the walk visits in all (`m + m² + … + m^K` for the whole
    /// tree, `2^{K+1} − 2` for `m = 2`; for a [`part`](Self::part), the top
    /// `m + … + m^split` plus its subtrees).
    pub fn total_nodes(&self) -> u64 {
        share_nodes(self.k_max, self.split, self.share, self.arity)
    }

    /// The number of levels `K` walked.
    pub fn k_max(&self) -> usize {
        self.k_max
    }

    /// The arity `m`: the number of maps `T_e` per level, residues mod `m^k` (2 for
    /// [`new`](Self::new) and [`try_new`](Self::try_new)).
    pub fn arity(&self) -> usize {
        self.arity
    }

    /// The levels this walk covered (a part may not cover every level).
    pub(super) fn levels_from_best(&self, best: &[ExactBest<BigInt>]) -> Vec<LevelNorms> {
        best.iter()
            .enumerate()
            .filter(|(_, b)| b.sup.iter().all(Option::is_some))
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
                let shared = b.shared.as_ref().map(|(a, c, p)| {
                    let den = &self.ints[0].denom * &self.ints[1].denom;
                    (ratio(a * c, &den, k), *p)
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

    /// After the `f64` pass: exact norms of the candidate classes (one walk through their
    /// common prefixes); levels with too many candidates go to an exact wide-integer walk.
    pub(super) fn verify_candidates(&mut self, acc: FloatAcc) {
        let mut cands = acc.cands;
        let m = self.masks.len();
        let paired = m >= 2;
        let mut need_exact = 0usize;
        let mut wanted = HashSet::new();
        for (i, per) in cands.iter_mut().enumerate() {
            let mut overflow = false;
            for c in per.iter_mut() {
                overflow |= c.finish();
            }
            if overflow {
                need_exact = i + 1;
            } else {
                for c in per.iter() {
                    wanted.extend(c.list.iter().map(|(p, _)| (i + 1, *p)));
                }
            }
        }
        let arity = self.arity;
        let exact = if fits(&self.ints, self.k_max, 254, arity) {
            let masks: Vec<Prepared<I256>> = self.ints.iter().map(|m| m.to(arity)).collect();
            exact_norms_at(&masks, &wanted)
        } else {
            let masks: Vec<Prepared<BigInt>> = self.ints.iter().map(|m| m.to(arity)).collect();
            exact_norms_at(&masks, &wanted)
        };
        // Ties go to the class the depth-first walk meets first (the lowest digit-reversed
        // path, bit-reversed for m = 2).
        let order = |p: u64| std::cmp::Reverse(walk_order(p, arity));
        let mut levels = Vec::with_capacity(self.k_max);
        for (i, per) in cands.iter().enumerate() {
            let k = i + 1;
            if per.iter().any(|c| c.overflow) {
                continue;
            }
            if per.iter().any(|c| c.list.is_empty()) {
                continue; // a level this part does not cover
            }
            let norms = |p: u64| &exact[&(k, p)];
            let mut sup = Vec::with_capacity(m);
            let mut argmax = Vec::with_capacity(m);
            for (mi, im) in self.ints.iter().enumerate() {
                let (n, p) = per[mi]
                    .list
                    .iter()
                    .map(|(p, _)| (&norms(*p)[mi], *p))
                    .max_by(|a, b| a.0.cmp(b.0).then(order(a.1).cmp(&order(b.1))))
                    .expect("a candidate at every level");
                sup.push(ratio(n.clone(), &im.denom, k));
                argmax.push(p);
            }
            let shared = paired.then(|| {
                let (n, p) = per[m]
                    .list
                    .iter()
                    .map(|(p, _)| (&norms(*p)[0] * &norms(*p)[1], *p))
                    .max_by(|a, b| a.0.cmp(&b.0).then(order(a.1).cmp(&order(b.1))))
                    .expect("a candidate at every level");
                let den = &self.ints[0].denom * &self.ints[1].denom;
                (ratio(n, &den, k), p)
            });
            levels.push(LevelNorms {
                k,
                sup,
                argmax,
                shared,
            });
        }
        if need_exact == 0 {
            self.result = Some(levels);
            self.stage = Stage::Finished;
        } else {
            let (backend, stage) = self.exact_stage(need_exact, levels);
            self.backend = backend;
            self.stage = stage;
        }
    }

    pub(super) fn finish_exact(&mut self, best: Vec<ExactBest<BigInt>>, partial: Vec<LevelNorms>) {
        let mut levels = self.levels_from_best(&best);
        // Levels the f64 pass verified beyond the exact walk's depth.
        levels.extend(partial.into_iter().filter(|l| l.k > best.len()));
        levels.sort_by_key(|l| l.k);
        self.result = Some(levels);
    }
}

pub(super) fn to_big<T: ExactScalar>(acc: ExactAcc<T>) -> Vec<ExactBest<BigInt>> {
    acc.best
        .into_iter()
        .map(|b| ExactBest {
            sup: b
                .sup
                .into_iter()
                .map(|s| s.map(|(x, p)| (x.to_big(), p)))
                .collect(),
            shared: b.shared.map(|(a, c, p)| (a.to_big(), c.to_big(), p)),
        })
        .collect()
}

/// The backend a walk of `k_max` levels starts in: `i128` where an a-priori bound proves it
/// exact, else `f64` with exact re-checks where the mask's floats are faithful, else exact wide
/// integers.
pub(super) fn choose_backend(
    masks: &[Vec<BigRational>],
    ints: &[IntMask],
    k_max: usize,
    arity: usize,
) -> Backend {
    if k_max == 0 || fits(ints, k_max, 126, arity) {
        Backend::Int128
    } else if floats_ok(masks) {
        Backend::FloatThenExact
    } else {
        exact_backend(ints, k_max, arity)
    }
}
