//! Eq. (15) over a share of the residue classes: a walk split into parts that share no memory
//! (the web page's pool of Web Workers), and the merge that joins them.
//!
//! Every worker builds the same [`NormsJob`] from the same request, keeps [`NormsJob::part`]
//! `i` of `n`, and walks only that share of the tree of classes; [`merge_levels`] then takes,
//! level by level, the maximum of eq. (15) (and of the shared-`j` product) over the parts.
//! Since the walk breaks ties for the class it meets first in depth-first order, which is the
//! residue whose bit-reversal is smallest (bit `ℓ − 1` of `r` is the step `e_ℓ` taken at level
//! `ℓ`; for arity `m` the base-`m` digit-reversal, [`super::walk_order`]), the merge breaks ties
//! the same way and gives exactly what one unsplit walk gives.

use num_rational::BigRational;

use super::job::{Stage, choose_backend};
use super::walk::Share;
use super::{LevelNorms, NormsError, NormsJob};

impl NormsJob {
    /// The same walk restricted to part `index` of `count` (`0 ≤ index < count`) of the tree of
    /// residue classes of eq. (15); [`merge_levels`] joins the parts' results into exactly the
    /// unsplit walk's.
    ///
    /// The split is deterministic: the binary tree is split at level `split = min(8, K − 10)`
    /// for `K > 12`; part 0 keeps the classes of levels `1..=split` (every part walks those
    /// `2^{split+1} − 2` nodes to reach its subtrees, a negligible cost), and the `2^split`
    /// subtrees below are dealt out in contiguous ranges in depth-first order, part `i`
    /// getting subtrees `⌊i·2^split/n⌋..⌊(i+1)·2^split/n⌋` (so a part may get none when `n` is
    /// larger than `2^split`). For `K ≤ 12` the tree is not split: part 0 walks everything
    /// and the others nothing (their result is empty). For arity `m`
    /// ([`try_new_arity`](Self::try_new_arity)), with `L(b)` the largest `k` with
    /// `m^k ≤ 2^b`: `split = min(L(8), K − L(10))` for `K > L(12)`, `m^split` subtrees dealt
    /// out the same way (merge with [`merge_levels_arity`]). The result of a part lists only the
    /// levels it covers, each the maximum over its own classes; [`Job::progress`] is the
    /// part's own fraction. Calling it on a job already stepped starts the walk over.
    ///
    /// [`Job::progress`]: crate::Job::progress
    ///
    /// ```
    /// use subdepth_core::convolution::{merge_levels, NormsJob};
    /// use subdepth_core::{BigRational, Job};
    /// let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
    /// let mask = vec![q(-1, 16), q(0, 1), q(9, 16), q(1, 1), q(9, 16), q(0, 1), q(-1, 16)];
    /// let whole = NormsJob::new(&[mask.clone()], 14).finish();
    /// let parts = (0..3)
    ///     .map(|i| NormsJob::new(&[mask.clone()], 14).part(i, 3).map(Job::finish))
    ///     .collect::<Result<Vec<_>, _>>()?;
    /// assert_eq!(merge_levels(parts)?, whole);
    /// assert!(NormsJob::new(&[mask], 14).part(3, 3).is_err());
    /// # Ok::<(), subdepth_core::convolution::NormsError>(())
    /// ```
    pub fn part(mut self, index: usize, count: usize) -> Result<Self, NormsError> {
        if count == 0 || index >= count {
            return Err(NormsError::BadPart { index, count });
        }
        self.share = Share { index, count };
        self.stage = Stage::Pending;
        self.result = None;
        self.backend = choose_backend(&self.masks, &self.ints, self.k_max, self.arity);
        Ok(self)
    }

    /// `(index, count)` of this job's part ([`part`](Self::part)); `(0, 1)` for the whole tree.
    pub fn part_of(&self) -> (usize, usize) {
        (self.share.index, self.share.count)
    }
}

/// Does `(value, residue)` come before the best so far in the binary walk's order: larger, or
/// equal and met first depth-first (the smaller bit-reversed residue)? [`better_arity`] with
/// `m = 2`.
pub(crate) fn better<T: Ord>(value: &T, residue: u64, best: &T, best_residue: u64) -> bool {
    better_arity(value, residue, best, best_residue, 2)
}

/// As [`better`] for the walk of arity `m`: equal values go to the residue met first
/// depth-first, the smaller digit-reversed one ([`walk_order`](super::walk_order)).
pub(crate) fn better_arity<T: Ord>(
    value: &T,
    residue: u64,
    best: &T,
    best_residue: u64,
    arity: usize,
) -> bool {
    match value.cmp(best) {
        std::cmp::Ordering::Greater => true,
        std::cmp::Ordering::Equal => {
            super::walk_order(residue, arity) < super::walk_order(best_residue, arity)
        }
        std::cmp::Ordering::Less => false,
    }
}

/// Joins the results of the parts of one walk ([`NormsJob::part`], in any order) into the
/// norms of the whole walk: at each level `k`, eq. (15)'s `max_r` (and the shared-`j`
/// maximum) over the parts, ties broken as the unsplit walk breaks them, so the result equals
/// the unsplit walk's exactly, residues included.
///
/// An error if the parts do not fit together: a level of `1..=K` that no part covers (a part
/// missing), or levels with different numbers of masks.
///
/// For binary walks ([`NormsJob::new`]); [`merge_levels_arity`] for any arity.
pub fn merge_levels(parts: Vec<Vec<LevelNorms>>) -> Result<Vec<LevelNorms>, NormsError> {
    merge_levels_arity(parts, 2)
}

/// [`merge_levels`] for the parts of a walk of arity `m` ([`NormsJob::try_new_arity`]): the
/// same maximum of eq. (15)'s m-ary analogue over the parts, ties broken for the residue the
/// unsplit m-ary walk meets first (the smallest digit-reversed one), so again exactly the
/// unsplit walk's result. `arity = 2` is [`merge_levels`].
///
/// ```
/// use subdepth_core::convolution::{merge_levels_arity, NormsJob};
/// use subdepth_core::{BigRational, Job};
/// let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
/// let mask = vec![q(-1, 9), q(1, 3), q(2, 3), q(1, 3), q(-1, 9), q(1, 27)];
/// let job = || NormsJob::try_new_arity(&[mask.clone()], 9, 3);
/// let whole = job()?.finish();
/// let parts = (0..4)
///     .map(|i| job()?.part(i, 4).map(Job::finish))
///     .collect::<Result<Vec<_>, _>>()?;
/// assert_eq!(merge_levels_arity(parts, 3)?, whole);
/// # Ok::<(), subdepth_core::convolution::NormsError>(())
/// ```
pub fn merge_levels_arity(
    parts: Vec<Vec<LevelNorms>>,
    arity: usize,
) -> Result<Vec<LevelNorms>, NormsError> {
    if !(2..=super::MAX_ARITY).contains(&arity) {
        return Err(NormsError::BadArity(arity));
    }
    let k_max = parts.iter().flatten().map(|l| l.k).max().unwrap_or(0);
    let mut merged: Vec<Option<LevelNorms>> = vec![None; k_max];
    for level in parts.into_iter().flatten() {
        let slot = &mut merged[level.k - 1];
        let Some(m) = slot else {
            *slot = Some(level);
            continue;
        };
        if m.sup.len() != level.sup.len() || m.shared.is_some() != level.shared.is_some() {
            return Err(NormsError::PartsMismatch(format!(
                "level {} has {} masks in one part and {} in another",
                level.k,
                m.sup.len(),
                level.sup.len()
            )));
        }
        for (i, (s, r)) in level.sup.into_iter().zip(level.argmax).enumerate() {
            if better_arity(&s, r, &m.sup[i], m.argmax[i], arity) {
                m.sup[i] = s;
                m.argmax[i] = r;
            }
        }
        if let (Some((s, r)), Some((best, best_r))) = (level.shared, m.shared.as_mut())
            && better_arity::<BigRational>(&s, r, best, *best_r, arity)
        {
            *best = s;
            *best_r = r;
        }
    }
    merged
        .into_iter()
        .enumerate()
        .map(|(i, l)| {
            l.ok_or_else(|| {
                NormsError::PartsMismatch(format!(
                    "no part covers level {} (a part missing?)",
                    i + 1
                ))
            })
        })
        .collect()
}
