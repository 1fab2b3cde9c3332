//! The associated constants D_{k0} (Lemma 1, eq. 15) and F_{k0}, G_{k0} (Lemma 2, eqs. 21-22),
//! in paper and sound modes.
//!
//! | quantity | paper mode | sound mode (default) |
//! |---|---|---|
//! | curve `D_{k0}` | eq. (15) on the eq-4 mask (reproduces Table 1) | eq. (15) on the eq-7 `d`: `‖S_b^{k0}‖∞` of the true difference operator |
//! | `F_{k0}`, `G_{k0}` | eqs. (21), (22) on the eq-7 `f`, `d` | the same (they are `‖S_a^{k0}‖∞`, `‖S_b^{k0}‖∞`) |
//! | surface `FG` | `max_j` of the product at one shared `j` (reproduces Table 7) | `F_{k0} · G_{k0}` = `‖(S_b ⊗ S_a)^{k0}‖∞` |
//!
//! **Arity `m`.** The same table with the masks of the m-ary eqs. (3), (4), (7)
//! ([`crate::difference`]) and residues mod `m^{k0}`: `D_k = max_r Σ_n |C^{[k]}_{r + m^k n}|`,
//! `C^{[k]}(z) = d(z) d(z^m) … d(z^{m^{k−1}})`; k0 is capped by [`max_k0`]. Paper mode's curve
//! constant (the as-written interleaving) reproduces the ternary paper's Table 1. Its surface
//! convention is **unknown** (no surface table or theorem of the ternary paper is readable):
//! paper-mode `FG` for `m > 2` is the binary Table 7's shared-residue convention taken mod
//! `m^{k0}`, unverified; sound `F · G` is a valid bound for every arity.

use std::fmt;

use num_rational::BigRational;

use crate::convolution::{Backend, LevelNorms, NormsError, NormsJob};
use crate::difference::{eq4_mask, eq7_d_mask, eq7_f_mask};
use crate::exact::Exact;
use crate::job::{FINISH_BUDGET, Job, JobStatus};
use crate::scheme::Scheme;

mod parts;
pub use parts::PartInfo;

/// The largest k0 accepted for a binary scheme: the walk visits `2^{k0+1}` residue classes.
/// For arity `m` see [`max_k0`].
pub const MAX_K0: usize = 22;

/// The largest k0 accepted for arity `m` (the walk's cap, re-exported): the largest `k` with
/// `m^k ≤ 2^22`, so that level `k` of the walk has at most `2^22` residue classes mod `m^k`
/// (eq. 15 for arity `m`). m = 2: 22, 3: 13, 4: 11, 5: 9, 6: 8, 7: 7, 8: 7.
///
/// ```
/// use subdepth_core::constants::max_k0;
/// assert_eq!([2, 3, 4, 5, 6, 7, 8].map(max_k0), [22, 13, 11, 9, 8, 7, 7]);
/// ```
pub use crate::convolution::max_k0;

/// Which reading of the paper produced a number.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Mode {
    /// The mathematically valid bound (true difference operator, separate sups).
    #[default]
    Sound,
    /// The paper's numbers exactly as published, conventions included.
    Paper,
}

crate::named::named_values!(Mode { Sound => "sound", Paper => "paper" } parse: UnknownMode);

/// A mode that is not `sound` or `paper` (`Mode::from_str`).
///
/// ```
/// use subdepth_core::Mode;
/// assert_eq!("paper".parse::<Mode>(), Ok(Mode::Paper));
/// assert_eq!(Mode::Sound.to_string(), "sound");
/// assert_eq!("exact".parse::<Mode>().unwrap_err().to_string(),
///            "unknown mode 'exact' (expected sound or paper)");
/// ```
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown mode '{0}' (expected sound or paper)")]
pub struct UnknownMode(pub String);

/// Why constants were not computed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ConstantsError {
    /// `k0 = 0`, or above [`MAX_K0`].
    #[error(
        "k0 must be between 1 and {MAX_K0} (got {0}); the walk visits 2^(k0+1) residue classes"
    )]
    BadK0(usize),
    /// `k0 = 0`, or above [`max_k0`] for a scheme of arity `m > 2`.
    #[error(
        "k0 must be between 1 and {max} for arity {arity} (got {k0}); the walk visits {arity}^k0 residue classes, at most 2^22"
    )]
    BadK0Arity {
        /// The k0 asked for.
        k0: usize,
        /// The scheme's arity `m`.
        arity: usize,
        /// [`max_k0`]`(m)`.
        max: usize,
    },
    /// A part that does not exist ([`ConstantsJob::part`]), or parts that do not fit together
    /// ([`Constants::merge`]): [`NormsError::BadPart`], [`NormsError::PartsMismatch`].
    #[error(transparent)]
    Part(#[from] NormsError),
}

/// Checks `1 ≤ k ≤ MAX_K0` (a binary scheme; [`check_k0_for`] for any arity).
pub fn check_k0(k: usize) -> Result<(), ConstantsError> {
    if (1..=MAX_K0).contains(&k) {
        Ok(())
    } else {
        Err(ConstantsError::BadK0(k))
    }
}

/// Checks `1 ≤ k ≤ max_k0(arity)`; for `arity = 2` exactly [`check_k0`] (same error).
///
/// ```
/// use subdepth_core::constants::check_k0_for;
/// assert!(check_k0_for(13, 3).is_ok());
/// assert_eq!(check_k0_for(14, 3).unwrap_err().to_string(),
///     "k0 must be between 1 and 13 for arity 3 (got 14); the walk visits 3^k0 residue classes, at most 2^22");
/// ```
pub fn check_k0_for(k: usize, arity: usize) -> Result<(), ConstantsError> {
    if arity == 2 {
        return check_k0(k);
    }
    let max = max_k0(arity);
    if (1..=max).contains(&k) {
        Ok(())
    } else {
        Err(ConstantsError::BadK0Arity { k0: k, arity, max })
    }
}

/// Lemma 1 / eq. (15): one curve constant `D_{k0}`.
#[derive(Clone, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CurveConstant {
    /// Number of convolutions.
    pub k0: usize,
    /// `D_{k0}`.
    #[cfg_attr(feature = "serde", serde(rename = "D"))]
    pub d: Exact,
    /// A residue class `r mod m^{k0}` of the mask that attains it (`m = 2`: `mod 2^{k0}`).
    pub residue: u64,
}

/// Lemma 2 / eqs. (21)-(22): the surface constants of one k0.
#[derive(Clone, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SurfaceConstant {
    /// Number of convolutions.
    pub k0: usize,
    /// Eq. (21): `F_{k0}` of the eq-7 mask `f` (the scheme itself).
    #[cfg_attr(feature = "serde", serde(rename = "F"))]
    pub f: Exact,
    /// Eq. (22): `G_{k0}` of the eq-7 mask `d` (the difference scheme).
    #[cfg_attr(feature = "serde", serde(rename = "G"))]
    pub g: Exact,
    /// The mode's surface constant: the shared-`j` max (paper) or `F · G` (sound).
    #[cfg_attr(feature = "serde", serde(rename = "FG"))]
    pub fg: Exact,
    /// `F · G` (equal to `FG` in sound mode).
    pub f_times_g: Exact,
    /// The shared-`j` maximum of Table 7 (equal to `FG` in paper mode).
    pub shared_j: Exact,
}

/// What to compute.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Which {
    /// Curves only (`D_{k0}`).
    Curve,
    /// Surfaces only (`F`, `G`, `FG`).
    Surface,
    /// Both.
    Both,
}

/// All constants for `k0 = 1..=K` in one mode, with their provenance.
#[derive(Clone, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Constants {
    /// The mode that produced every number here.
    pub mode: Mode,
    /// The arity `m` of the scheme (residues are mod `m^{k0}`). Absent from the JSON for a
    /// binary scheme (read as 2), present for `m > 2`.
    #[cfg_attr(
        feature = "serde",
        serde(default = "two", skip_serializing_if = "is_two")
    )]
    pub arity: usize,
    /// Curve constants, `k0 = 1..=K` (empty if not asked for).
    pub curve: Vec<CurveConstant>,
    /// Surface constants, `k0 = 1..=K` (empty if not asked for).
    pub surface: Vec<SurfaceConstant>,
    /// Set only on the result of one part of a split walk ([`ConstantsJob::part`]), whose
    /// `curve` and `surface` then hold only the levels it covers, each the maximum over its
    /// own classes; [`Constants::merge`] joins the parts. Absent from the JSON otherwise.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub part: Option<PartInfo>,
}

impl Constants {
    /// The first k0 with `D_{k0} < 1`, if any.
    pub fn first_contractive_curve(&self) -> Option<usize> {
        self.curve.iter().find(|c| c.d.0 < one()).map(|c| c.k0)
    }
    /// The first k0 whose surface constant is `< 1`, if any.
    pub fn first_contractive_surface(&self) -> Option<usize> {
        self.surface.iter().find(|c| c.fg.0 < one()).map(|c| c.k0)
    }
}

#[cfg(feature = "serde")]
fn two() -> usize {
    2
}

#[cfg(feature = "serde")]
fn is_two(m: &usize) -> bool {
    *m == 2
}

fn one() -> num_rational::BigRational {
    num_rational::BigRational::from_integer(1.into())
}

/// The mask whose eq. (15) gives the curve constant of `mode`: eq. (4) in paper mode, eq. (7)'s
/// `d` in sound mode (for arity `m`, the as-written and the reversed interleaving of the m-ary
/// eq. 3, [`crate::difference`]).
pub fn curve_mask(s: &Scheme, mode: Mode) -> Vec<num_rational::BigRational> {
    match mode {
        Mode::Paper => eq4_mask(s),
        Mode::Sound => eq7_d_mask(s),
    }
}

/// An incremental computation of [`Constants`]: one walk over the residue classes of every
/// mask needed (eq-7 `f` and `d`, and in paper mode the eq-4 mask), so the surface and curve
/// constants cost one pass. A [`Job`]: step it, or [`Job::finish`] at once.
///
/// ```
/// use subdepth_core::constants::{ConstantsJob, Which};
/// use subdepth_core::{Job, Mode, Scheme};
/// let s = Scheme::preset("dlm3").unwrap();
/// let paper = ConstantsJob::new(&s, Mode::Paper, 5, Which::Curve).unwrap().finish();
/// assert_eq!(paper.curve[3].d.to_string(), "1079/2048");
/// let sound = ConstantsJob::new(&s, Mode::Sound, 5, Which::Curve).unwrap().finish();
/// assert_eq!(sound.curve[3].d.to_string(), "39/64");
/// ```
pub struct ConstantsJob {
    mode: Mode,
    arity: usize,
    which: Which,
    job: NormsJob,
    /// Index of the curve mask among the walked masks.
    curve_index: usize,
    /// Set by [`ConstantsJob::part`].
    part: Option<PartInfo>,
}

impl fmt::Debug for ConstantsJob {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("ConstantsJob")
            .field("mode", &self.mode)
            .field("which", &self.which)
            .field("backend", &self.backend())
            .field("progress", &self.progress())
            .finish_non_exhaustive()
    }
}

impl Job for ConstantsJob {
    type Output = Constants;

    /// Advances by at most `budget` class nodes (with more than one thread, by whole subtrees;
    /// see [`NormsJob`]).
    fn step(&mut self, budget: u64) -> JobStatus {
        self.job.step(budget)
    }

    fn progress(&self) -> f64 {
        self.job.progress()
    }

    fn finish(mut self) -> Constants {
        while self.step(FINISH_BUDGET) != JobStatus::Done {}
        self.result().expect("a finished walk has its constants")
    }
}

impl ConstantsJob {
    /// Prepares the walk for `k0 = 1..=k_max` (at most [`max_k0`] of the scheme's arity `m`):
    /// the masks of eqs. (4), (7) for arity `m`, walked over residues mod `m^k`
    /// (`D_k = max_r Σ_n |C^{[k]}_{r + m^k n}|`, `C^{[k]}(z) = d(z) d(z^m) … d(z^{m^{k−1}})`).
    ///
    /// ```
    /// use subdepth_core::constants::{ConstantsJob, Which};
    /// use subdepth_core::{Job, Mode, Scheme};
    /// let t2 = Scheme::parse_rules("1, 0; 2/3, 1/3; 1/3, 2/3", &Default::default(),
    ///                              Default::default()).unwrap();
    /// let err = ConstantsJob::new(&t2, Mode::Sound, 14, Which::Curve).unwrap_err();
    /// assert!(err.to_string().starts_with("k0 must be between 1 and 13 for arity 3"));
    /// ```
    pub fn new(s: &Scheme, mode: Mode, k_max: usize, which: Which) -> Result<Self, ConstantsError> {
        let arity = s.arity();
        check_k0_for(k_max, arity)?;
        let (masks, curve_index) = match (which, mode) {
            (Which::Curve, _) => (vec![curve_mask(s, mode)], 0),
            (_, Mode::Sound) => (vec![eq7_f_mask(s), eq7_d_mask(s)], 1),
            (_, Mode::Paper) => (vec![eq7_f_mask(s), eq7_d_mask(s), eq4_mask(s)], 2),
        };
        Ok(ConstantsJob {
            mode,
            arity,
            which,
            job: walk(&masks, k_max, arity)?,
            curve_index,
            part: None,
        })
    }

    /// Walks on `n` threads ([`NormsJob::with_threads`]; the default is
    /// [`crate::convolution::default_threads`]). The constants do not depend on it.
    pub fn with_threads(mut self, n: usize) -> Self {
        self.job.set_threads(n);
        self
    }

    /// Sets the number of threads for the rest of the walk (see [`with_threads`](Self::with_threads)).
    pub fn set_threads(&mut self, n: usize) {
        self.job.set_threads(n);
    }

    /// The arithmetic the walk uses ([`NormsJob::backend`]); every result is exact whichever.
    pub fn backend(&self) -> Backend {
        self.job.backend()
    }

    /// The constants, once [`Job::step`] reported [`JobStatus::Done`].
    pub fn result(&self) -> Option<Constants> {
        self.job.result().map(|levels| self.assemble(levels))
    }

    fn assemble(&self, levels: &[LevelNorms]) -> Constants {
        let curve = if self.which == Which::Surface {
            Vec::new()
        } else {
            levels
                .iter()
                .map(|l| CurveConstant {
                    k0: l.k,
                    d: Exact(l.sup[self.curve_index].clone()),
                    residue: l.argmax[self.curve_index],
                })
                .collect()
        };
        let surface = if self.which == Which::Curve {
            Vec::new()
        } else {
            levels
                .iter()
                .map(|l| {
                    let f = l.sup[0].clone();
                    let g = l.sup[1].clone();
                    let prod = &f * &g;
                    let shared = l.shared.as_ref().expect("two masks").0.clone();
                    let fg = match self.mode {
                        Mode::Paper => shared.clone(),
                        Mode::Sound => prod.clone(),
                    };
                    SurfaceConstant {
                        k0: l.k,
                        f: Exact(f),
                        g: Exact(g),
                        fg: Exact(fg),
                        f_times_g: Exact(prod),
                        shared_j: Exact(shared),
                    }
                })
                .collect()
        };
        Constants {
            mode: self.mode,
            arity: self.arity,
            curve,
            surface,
            part: self.part,
        }
    }
}

/// The residue-class walk of `masks` for arity `m` ([`NormsJob`]).
fn walk(
    masks: &[Vec<BigRational>],
    k_max: usize,
    arity: usize,
) -> Result<NormsJob, ConstantsError> {
    Ok(NormsJob::try_new_arity(masks, k_max, arity)?)
}

/// Curve constants `D_1..D_K` (eq. 15) in `mode`.
pub fn curve_constants(
    s: &Scheme,
    mode: Mode,
    k_max: usize,
) -> Result<Vec<CurveConstant>, ConstantsError> {
    Ok(ConstantsJob::new(s, mode, k_max, Which::Curve)?
        .finish()
        .curve)
}

/// Surface constants `F`, `G`, `FG` for `k0 = 1..=K` (eqs. 21-22) in `mode`.
pub fn surface_constants(
    s: &Scheme,
    mode: Mode,
    k_max: usize,
) -> Result<Vec<SurfaceConstant>, ConstantsError> {
    Ok(ConstantsJob::new(s, mode, k_max, Which::Surface)?
        .finish()
        .surface)
}
