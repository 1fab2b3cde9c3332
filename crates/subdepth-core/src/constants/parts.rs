//! Lemmas 1-2 over a share of the residue classes: the constants of one part of a split walk
//! ([`ConstantsJob::part`]) and their merge ([`Constants::merge`]), for a pool of workers that
//! share no memory (the web page's Web Workers post their part as JSON).
//!
//! Each of eqs. (15), (21), (22) and Table 7's shared-`j` value is a maximum over the residue
//! classes, so the whole walk's value is the maximum of the parts' values; `F · G` and the
//! mode's `FG` are recomputed from the merged values. See
//! [`NormsJob::part`](crate::convolution::NormsJob::part) for how the tree is dealt out.

use crate::convolution::{NormsError, better, better_arity};
use crate::exact::Exact;

use super::{Constants, ConstantsError, ConstantsJob, CurveConstant, Mode, SurfaceConstant, Which};

/// Which part of a split walk a [`Constants`] holds (JSON: `{"index", "count", "k_max",
/// "which"}`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PartInfo {
    /// The part, `0..count`.
    pub index: usize,
    /// The number of parts the walk was split into.
    pub count: usize,
    /// The `K` of the whole walk (`k0 = 1..=K`).
    pub k_max: usize,
    /// What the walk computes.
    pub which: Which,
    /// The arity `m` of the scheme (absent from the JSON for a binary scheme, read as 2).
    #[cfg_attr(
        feature = "serde",
        serde(default = "super::two", skip_serializing_if = "super::is_two")
    )]
    pub arity: usize,
}

impl ConstantsJob {
    /// The same job restricted to part `index` of `count` (`0 ≤ index < count`) of the tree of
    /// residue classes ([`NormsJob::part`](crate::convolution::NormsJob::part): the split is
    /// deterministic; for `K ≤ 12` part 0 walks everything and the others nothing). Its
    /// [`Job::finish`](crate::Job::finish) gives a [`Constants`] with
    /// [`part`](Constants::part) set, covering only its own classes;
    /// [`Job::progress`](crate::Job::progress) is the part's own fraction.
    /// [`Constants::merge`] of all `count` parts equals the unsplit job's result exactly.
    ///
    /// ```
    /// use subdepth_core::constants::{Constants, ConstantsJob, Which};
    /// use subdepth_core::{Job, Mode, Scheme};
    /// let s = Scheme::preset("dlm3")?;
    /// let job = || ConstantsJob::new(&s, Mode::Paper, 14, Which::Both);
    /// let parts = (0..4)
    ///     .map(|i| job()?.part(i, 4).map(Job::finish))
    ///     .collect::<Result<Vec<_>, _>>()?;
    /// assert_eq!(Constants::merge(parts)?, job()?.finish());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn part(mut self, index: usize, count: usize) -> Result<Self, ConstantsError> {
        self.job = self.job.part(index, count)?;
        self.part = Some(PartInfo {
            index,
            count,
            k_max: self.job.k_max(),
            which: self.which,
            arity: self.arity,
        });
        Ok(self)
    }
}

impl Constants {
    /// Joins the results of the `count` parts of one [`ConstantsJob`] ([`ConstantsJob::part`],
    /// in any order) into the whole walk's constants, identical to one unsplit walk: each of
    /// `D_{k0}` (eq. 15, with the residue the unsplit walk reports), `F_{k0}`, `G_{k0}`
    /// (eqs. 21-22) and the shared-`j` value (Table 7) is the maximum over the parts; `F · G`
    /// and `FG` (by mode) are recomputed from them.
    ///
    /// An error if the parts do not fit together: one without [`part`](Constants::part), a
    /// different mode, `K`, kind or number of parts, a part given twice or missing.
    pub fn merge(parts: Vec<Constants>) -> Result<Constants, ConstantsError> {
        let bad = |m: String| Err(mismatch(m));
        let Some(first) = parts.first() else {
            return bad("no parts".into());
        };
        let (mode, info) = match first.part {
            Some(info) => (first.mode, info),
            None => return bad("a result that is not a part (no `part`)".into()),
        };
        if parts.len() != info.count {
            return bad(format!("{} parts given, of {}", parts.len(), info.count));
        }
        let mut seen = vec![false; info.count];
        for p in &parts {
            let Some(i) = p.part else {
                return bad("a result that is not a part (no `part`)".into());
            };
            if p.mode != mode
                || i.arity != info.arity
                || p.arity != first.arity
                || i.count != info.count
                || i.k_max != info.k_max
                || i.which != info.which
            {
                return bad(format!(
                    "part {} is {} K = {} {:?} of {} (arity {}), part {} is {} K = {} {:?} of {} (arity {})",
                    info.index,
                    mode,
                    info.k_max,
                    info.which,
                    info.count,
                    info.arity,
                    i.index,
                    p.mode,
                    i.k_max,
                    i.which,
                    i.count,
                    i.arity
                ));
            }
            if i.index >= info.count || std::mem::replace(&mut seen[i.index], true) {
                return bad(format!("part {} given twice or out of range", i.index));
            }
        }
        let k_max = info.k_max;
        let mut curve: Vec<Option<CurveConstant>> = vec![None; k_max];
        let mut surface: Vec<Option<SurfaceConstant>> = vec![None; k_max];
        for p in parts {
            for c in p.curve {
                fold_level(&mut curve, c.k0, c, |b, c| {
                    // Ties go to the residue the unsplit walk of arity m meets first.
                    let wins = if info.arity == 2 {
                        better(&c.d, c.residue, &b.d, b.residue)
                    } else {
                        better_arity(&c.d, c.residue, &b.d, b.residue, info.arity)
                    };
                    if wins {
                        *b = c;
                    }
                })?;
            }
            for s in p.surface {
                fold_level(&mut surface, s.k0, s, |b, s| {
                    b.f = b.f.clone().max(s.f);
                    b.g = b.g.clone().max(s.g);
                    b.shared_j = b.shared_j.clone().max(s.shared_j);
                })?;
            }
        }
        let curve = match info.which {
            Which::Surface => Vec::new(),
            _ => every_level(curve, "curve")?,
        };
        let mut surface = match info.which {
            Which::Curve => Vec::new(),
            _ => every_level(surface, "surface")?,
        };
        for s in &mut surface {
            s.f_times_g = Exact(&s.f.0 * &s.g.0);
            s.fg = match mode {
                Mode::Paper => s.shared_j.clone(),
                Mode::Sound => s.f_times_g.clone(),
            };
        }
        Ok(Constants {
            mode,
            arity: info.arity,
            curve,
            surface,
            part: None,
        })
    }
}

/// Puts a part's constant of level `k0` into `slots` (index `k0 − 1`), combining it with what
/// another part gave for that level.
fn fold_level<T>(
    slots: &mut [Option<T>],
    k0: usize,
    item: T,
    combine: impl FnOnce(&mut T, T),
) -> Result<(), ConstantsError> {
    let k_max = slots.len();
    match slots.get_mut(k0.wrapping_sub(1)) {
        None => Err(mismatch(format!("k0 = {k0} is outside 1..={k_max}"))),
        Some(slot @ None) => {
            *slot = Some(item);
            Ok(())
        }
        Some(Some(b)) => {
            combine(b, item);
            Ok(())
        }
    }
}

/// The merged constants of every level, or which level no part covered.
fn every_level<T>(slots: Vec<Option<T>>, what: &str) -> Result<Vec<T>, ConstantsError> {
    slots
        .into_iter()
        .enumerate()
        .map(|(i, c)| {
            c.ok_or_else(|| {
                mismatch(format!(
                    "no part holds the {what} constant of k0 = {}",
                    i + 1
                ))
            })
        })
        .collect()
}

fn mismatch(what: String) -> ConstantsError {
    ConstantsError::Part(NormsError::PartsMismatch(what))
}
