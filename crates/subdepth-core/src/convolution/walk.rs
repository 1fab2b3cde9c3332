//! The walk over the m-ary tree of residue classes (eq. 10: the class `r' + m^{k−1} e`,
//! `e = 0..m−1`, of level `k` is `T_e` applied to the class `r'` of level `k − 1`; the binary
//! tree for `m = 2`): an explicit-stack depth-first walk, what it keeps of each class, and the
//! split of the tree into subtrees walked on several threads (or dealt out to the parts of
//! [`super::NormsJob::part`]).

use std::cmp::Ordering;

use super::levels_within;
use super::scalar::{ExactScalar, Prepared, Scalar, apply, l1};

/// An explicit-stack depth-first walk over the classes of levels `base + 1..=k_max` below one
/// class of level `base` (the whole tree when `base = 0`).
pub(super) struct Walk<T> {
    pub(super) base: usize,
    pub(super) k_max: usize,
    /// `frames[i][mask]`: the class vectors of the node at level `base + i` on the current path.
    pub(super) frames: Vec<Vec<Vec<T>>>,
    /// `next[i]`: the next digit `e` to take below the node at level `base + i` (`m`: done).
    pub(super) next: Vec<u32>,
    pub(super) depth: usize,
    /// `paths[i]`: the residue of the node at level `base + i` on the current path.
    pub(super) paths: Vec<u64>,
    /// `place[i] = m^{base+i}`: the weight of the digit taken below level `base + i`.
    pub(super) place: Vec<u64>,
    pub(super) arity: u32,
    pub(super) done: bool,
    pub(super) visited: u64,
}

impl<T: Scalar> Walk<T> {
    pub(super) fn new(
        root: Vec<Vec<T>>,
        base: usize,
        root_path: u64,
        k_max: usize,
        cap: usize,
        arity: usize,
    ) -> Self {
        let levels = k_max - base;
        let mut frames = vec![vec![Vec::with_capacity(cap); root.len()]; levels + 1];
        frames[0] = root;
        let mut paths = vec![0; levels + 1];
        paths[0] = root_path;
        // m^{base+i} ≤ m^{k_max−1}: fits, since k_max ≤ max_levels(m) (m^{k_max} ≤ 2^62).
        let first = (arity as u64).pow(base as u32);
        let place = (0..levels)
            .scan(first, |p, _| {
                let here = *p;
                *p = p.saturating_mul(arity as u64);
                Some(here)
            })
            .collect();
        Walk {
            base,
            k_max,
            frames,
            next: vec![0; levels + 1],
            depth: 0,
            paths,
            place,
            arity: arity as u32,
            done: levels == 0,
            visited: 0,
        }
    }

    /// Visits up to `budget` nodes; `visit(level, path, vectors)`. Returns true when finished.
    pub(super) fn run<V: FnMut(usize, u64, &[Vec<T>])>(
        &mut self,
        masks: &[Prepared<T>],
        mut budget: u64,
        visit: &mut V,
    ) -> bool {
        while !self.done && budget > 0 {
            let e = self.next[self.depth];
            if e == self.arity {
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
            for (i, d) in masks.iter().enumerate() {
                apply(e as usize, d, &lo[self.depth][i], &mut hi[0][i]);
            }
            let level = self.base + self.depth;
            // r = r' + m^{level} e (for m = 2: the bit `e` at position `level`).
            let path = self.paths[self.depth] + u64::from(e) * self.place[self.depth];
            visit(level + 1, path, &hi[0]);
            self.visited += 1;
            budget -= 1;
            if level + 1 < self.k_max {
                self.depth = child;
                self.paths[child] = path;
                self.next[child] = 0;
            }
        }
        self.done
    }
}

/// What a walk keeps of the classes it visits; accumulators of consecutive parts of the
/// depth-first order are merged with [`Acc::absorb`], so a split walk gives what one walk gives.
pub(super) trait Acc: Send + Sized {
    type T: Scalar;
    fn visit(&mut self, level: usize, path: u64, vecs: &[Vec<Self::T>]);
    /// Merges the accumulator of a part of the walk that comes after this one.
    fn absorb(&mut self, later: Self);
    /// An empty accumulator of the same shape.
    fn fresh(&self) -> Self;
}

#[derive(Clone, Debug)]
pub(super) struct ExactBest<T> {
    pub(super) sup: Vec<Option<(T, u64)>>,
    /// The two norms whose product is the largest, and where.
    pub(super) shared: Option<(T, T, u64)>,
}

pub(super) struct ExactAcc<T> {
    pub(super) best: Vec<ExactBest<T>>,
    pub(super) paired: bool,
}

impl<T: ExactScalar> ExactAcc<T> {
    pub(super) fn new(m: usize, k_max: usize) -> Self {
        ExactAcc {
            best: vec![
                ExactBest {
                    sup: vec![None; m],
                    shared: None
                };
                k_max
            ],
            paired: m >= 2,
        }
    }
}

impl<T: ExactScalar> Acc for ExactAcc<T> {
    type T = T;
    #[inline]
    fn visit(&mut self, level: usize, path: u64, vecs: &[Vec<T>]) {
        let b = &mut self.best[level - 1];
        let mut first = [T::default(), T::default()];
        for (i, v) in vecs.iter().enumerate() {
            let n = l1(v);
            if b.sup[i].as_ref().is_none_or(|(x, _)| n > *x) {
                b.sup[i] = Some((n.clone(), path));
            }
            if i < 2 {
                first[i] = n;
            }
        }
        if self.paired {
            let [a, c] = first;
            if b.shared
                .as_ref()
                .is_none_or(|(x, y, _)| T::cmp_products(&a, &c, x, y) == Ordering::Greater)
            {
                b.shared = Some((a, c, path));
            }
        }
    }

    fn absorb(&mut self, later: Self) {
        for (b, l) in self.best.iter_mut().zip(later.best) {
            for (s, ls) in b.sup.iter_mut().zip(l.sup) {
                if let Some((n, p)) = ls
                    && s.as_ref().is_none_or(|(x, _)| n > *x)
                {
                    *s = Some((n, p));
                }
            }
            if let Some((a, c, p)) = l.shared
                && b.shared
                    .as_ref()
                    .is_none_or(|(x, y, _)| T::cmp_products(&a, &c, x, y) == Ordering::Greater)
            {
                b.shared = Some((a, c, p));
            }
        }
    }

    fn fresh(&self) -> Self {
        ExactAcc::new(
            self.best.first().map_or(0, |b| b.sup.len()),
            self.best.len(),
        )
    }
}

/// The level at which the tree is split into independent subtrees (`m^split` of them): for
/// `m = 2`, `min(8, K − 10)` when `K > 12`, else no split. For any arity, with `L(b)` the
/// largest `k` with `m^k ≤ 2^b`: `min(L(8), K − L(10))` when `K > L(12)` (at most 256 subtrees
/// of at least `2^10` classes each, a tree of more than `2^12` classes), else 0.
pub(crate) fn split_level(k_max: usize, arity: usize) -> usize {
    if k_max > levels_within(arity, 12) {
        (k_max - levels_within(arity, 10)).min(levels_within(arity, 8))
    } else {
        0
    }
}

/// Which share of the tree of classes a walk covers: part `index` of `count` (see
/// [`NormsJob::part`]). Part 0 owns the levels `1..=split` (the top of the tree, which every
/// part walks to find its subtrees); the `2^split` subtrees below are dealt out in contiguous
/// ranges in depth-first order.
///
/// Its `range` takes the number of subtrees, `m^split`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Share {
    pub(crate) index: usize,
    pub(crate) count: usize,
}

impl Share {
    /// The whole tree.
    pub(crate) const WHOLE: Share = Share { index: 0, count: 1 };

    /// The subtrees (indices in depth-first order) of this share, of `subtrees` in all.
    pub(super) fn range(self, subtrees: usize) -> std::ops::Range<usize> {
        self.index * subtrees / self.count..(self.index + 1) * subtrees / self.count
    }
}

/// One walk over levels `1..=k_max` (or the part of it given by a [`Share`]): the top `split`
/// levels, then the subtrees below each class of level `split` in depth-first order, one at a
/// time or several in parallel.
pub(super) struct Phase<A: Acc> {
    pub(super) masks: Vec<Prepared<A::T>>,
    pub(super) k_max: usize,
    pub(super) arity: usize,
    pub(super) split: usize,
    pub(super) cap: usize,
    pub(super) top: Option<Walk<A::T>>,
    /// Does this share keep the classes of the top levels?
    pub(super) owns_top: bool,
    /// The share's subtrees, `roots[range]` once the top walk is done.
    pub(super) range: std::ops::Range<usize>,
    pub(super) roots: Vec<(u64, Vec<Vec<A::T>>)>,
    pub(super) next_root: usize,
    pub(super) current: Option<(Walk<A::T>, A)>,
    pub(super) acc: A,
    pub(super) visited: u64,
    pub(super) total: u64,
}

impl<A: Acc> Phase<A> {
    /// The walk of `share` of the tree of levels `1..=k_max`, `arity` maps per level (the
    /// masks are prepared for it), split at `split ≤ k_max`.
    pub(super) fn new(
        masks: Vec<Prepared<A::T>>,
        k_max: usize,
        arity: usize,
        split: usize,
        share: Share,
        acc: A,
    ) -> Self {
        debug_assert!(masks.iter().all(|m| m.arity() == arity));
        let split = split.min(k_max);
        let cap = masks.iter().map(|m| m.len).max().unwrap_or(1) + 2;
        let unit = vec![vec![A::T::unit()]; masks.len()];
        let owns_top = share.index == 0;
        let (top, roots, range) = if split == 0 {
            let range = if owns_top { 0..1 } else { 0..0 };
            (None, vec![(0, unit)], range)
        } else {
            let range = share.range(subtrees(split, arity));
            let top = Walk::new(unit, 0, 0, split, cap, arity);
            (Some(top), Vec::new(), range)
        };
        Phase {
            masks,
            k_max,
            arity,
            split,
            cap,
            top,
            owns_top,
            next_root: range.start,
            total: share_nodes(k_max, split, share, arity),
            range,
            roots,
            current: None,
            acc,
            visited: 0,
        }
    }

    pub(super) fn fraction(&self) -> f64 {
        if self.total == 0 {
            1.0
        } else {
            self.visited as f64 / self.total as f64
        }
    }

    pub(super) fn subtree(&mut self, i: usize) -> Walk<A::T> {
        let (path, root) = std::mem::take(&mut self.roots[i]);
        Walk::new(root, self.split, path, self.k_max, self.cap, self.arity)
    }

    /// Advances by about `budget` nodes (exactly at most `budget` with one thread or an unsplit
    /// tree; with more threads, whole subtrees, at least one per thread). Returns true when the
    /// walk is complete.
    pub(super) fn step(&mut self, budget: u64, threads: usize) -> bool {
        let mut budget = budget.max(1);
        if let Some(top) = &mut self.top {
            let (split, acc, roots) = (self.split, &mut self.acc, &mut self.roots);
            let (owns_top, range) = (self.owns_top, self.range.clone());
            let before = top.visited;
            let done = top.run(&self.masks, budget, &mut |level, path, vecs| {
                if owns_top {
                    acc.visit(level, path, vecs);
                }
                if level == split {
                    // Only this share's subtrees keep their vectors.
                    let keep = range.contains(&roots.len());
                    roots.push((path, if keep { vecs.to_vec() } else { Vec::new() }));
                }
            });
            self.visited += top.visited - before;
            budget -= top.visited - before;
            if !done {
                return false;
            }
            self.top = None;
        }
        self.roots.truncate(self.range.end);
        loop {
            if self.current.is_none() {
                if self.next_root >= self.roots.len() {
                    return true;
                }
                if threads > 1 && self.split > 0 && !cfg!(target_arch = "wasm32") {
                    self.parallel_batch(budget, threads);
                    return self.next_root >= self.roots.len();
                }
                if budget == 0 {
                    return false;
                }
                let w = self.subtree(self.next_root);
                self.next_root += 1;
                self.current = Some((w, self.acc.fresh()));
            }
            let (walk, acc) = self.current.as_mut().expect("a current subtree");
            let before = walk.visited;
            let done = walk.run(&self.masks, budget, &mut |l, p, v| acc.visit(l, p, v));
            self.visited += walk.visited - before;
            budget -= walk.visited - before;
            if done {
                let (_, acc) = self.current.take().expect("a current subtree");
                self.acc.absorb(acc);
            } else {
                return false;
            }
        }
    }

    /// Walks the next subtrees on `threads` threads and merges them in depth-first order.
    pub(super) fn parallel_batch(&mut self, budget: u64, threads: usize) {
        let m = self.arity;
        let per = nodes(self.k_max, m) - nodes(self.split, m);
        let per = (per / subtrees(self.split, m) as u64).max(1);
        let remaining = self.roots.len() - self.next_root;
        let n = ((budget / per) as usize).max(threads).min(remaining);
        let start = self.next_root;
        let walks: Vec<Slot<A>> = (start..start + n)
            .map(|i| std::sync::Mutex::new(Some((self.subtree(i), self.acc.fresh()))))
            .collect();
        run_parallel(&walks, &self.masks, threads);
        for slot in walks {
            let (walk, acc) = slot
                .into_inner()
                .unwrap_or_else(|e| e.into_inner())
                .expect("walked");
            self.visited += walk.visited;
            self.acc.absorb(acc);
        }
        self.next_root += n;
    }
}

/// One subtree's walk and what it keeps, handed to whichever thread takes it.
pub(super) type Slot<A> = std::sync::Mutex<Option<(Walk<<A as Acc>::T>, A)>>;

/// Runs every walk to its end, `threads` at a time.
#[cfg(not(target_arch = "wasm32"))]
pub(super) fn run_parallel<A: Acc>(walks: &[Slot<A>], masks: &[Prepared<A::T>], threads: usize) {
    use std::sync::atomic::{AtomicUsize, Ordering as AtomicOrdering};
    let next = AtomicUsize::new(0);
    let work = || {
        loop {
            let i = next.fetch_add(1, AtomicOrdering::Relaxed);
            let Some(slot) = walks.get(i) else { break };
            let mut guard = slot.lock().unwrap_or_else(|e| e.into_inner());
            if let Some((walk, acc)) = guard.as_mut() {
                walk.run(masks, u64::MAX, &mut |l, p, v| acc.visit(l, p, v));
            }
        }
    };
    std::thread::scope(|s| {
        for _ in 1..threads.min(walks.len()) {
            s.spawn(work);
        }
        work();
    });
}

/// No threads on `wasm32`: every walk in turn.
#[cfg(target_arch = "wasm32")]
pub(super) fn run_parallel<A: Acc>(walks: &[Slot<A>], masks: &[Prepared<A::T>], _threads: usize) {
    for slot in walks {
        let mut guard = slot.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((walk, acc)) = guard.as_mut() {
            walk.run(masks, u64::MAX, &mut |l, p, v| acc.visit(l, p, v));
        }
    }
}

/// The number of class nodes a walk of `share` visits: the top `nodes(split)` and its subtrees
/// of `(nodes(k_max) − nodes(split)) / m^split` nodes each.
pub(super) fn share_nodes(k_max: usize, split: usize, share: Share, arity: usize) -> u64 {
    let split = split.min(k_max);
    if split == 0 {
        return if share.index == 0 {
            nodes(k_max, arity)
        } else {
            0
        };
    }
    let n = subtrees(split, arity);
    let per = (nodes(k_max, arity) - nodes(split, arity)) / n as u64;
    nodes(split, arity) + per * share.range(n).len() as u64
}

/// The number of class nodes of levels `1..=k`: `m + m² + … + m^k` (`2^{k+1} − 2` for
/// `m = 2`). Below `2 m^k ≤ 2^63` for `k ≤ max_levels(m)`.
pub(super) fn nodes(k: usize, arity: usize) -> u64 {
    if arity == 2 {
        return if k == 0 { 0 } else { (1u64 << (k + 1)) - 2 };
    }
    let (mut total, mut level) = (0u64, 1u64);
    for _ in 0..k {
        level = level.saturating_mul(arity as u64);
        total = total.saturating_add(level);
    }
    total
}

/// The number of subtrees below the split level, `m^split` (small: `m^split ≤ 2^8`).
pub(super) fn subtrees(split: usize, arity: usize) -> usize {
    arity.pow(split as u32)
}
