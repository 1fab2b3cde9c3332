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
//! **Arity `m`.** Everything above holds for a scheme of arity `m ≥ 2` with `F^k` through
//! `f^k_i` at `i/m^k`, γ of Theorem 1's m-ary analogue ([`crate::bounds`], with its proof) and
//! `D_i = ‖S^i‖∞` of the m-ary difference operator: a step is one m-ary refinement. Paper
//! mode for `m > 2` is refused ([`DepthError::PaperArity`]).
//!
//! Surfaces use the same machinery with `D_i = F_i G_i = ‖(S_b ⊗ S_a)^i‖∞` and the prefactor of
//! [`crate::bounds::sound_surface_factor`].

mod estimate;
mod paper;
mod sharp;
mod sound;
mod table;

pub use estimate::ln_rational;
pub use paper::{paper_bound, paper_depth};
pub use sound::{CellDepth, SoundTail};
pub use table::{
    Betas, DepthSettings, DepthTable, Geometry, TableCell, TableRow, depth_table, depth_table_from,
};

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

crate::named::named_values!(
    Rounding { Nearest => "nearest", Ceiling => "ceiling" } parse: UnknownRounding
);

impl Rounding {
    /// Both rules, nearest first.
    pub const ALL: [Rounding; 2] = [Rounding::Nearest, Rounding::Ceiling];
}

/// A rounding rule that is not `nearest` or `ceiling` (`Rounding::from_str`).
///
/// ```
/// use subdepth_core::depth::Rounding;
/// assert_eq!("ceiling".parse::<Rounding>(), Ok(Rounding::Ceiling));
/// assert_eq!("up".parse::<Rounding>().unwrap_err().to_string(),
///            "unknown rounding 'up' (expected nearest or ceiling)");
/// ```
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown rounding '{0}' (expected nearest or ceiling)")]
pub struct UnknownRounding(pub String);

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
    /// A paper-mode depth for a scheme of arity `m > 2`: the ternary paper's Theorem 1 (its γ)
    /// and its surface theorems are not readable (`docs/ternary-findings.md`), so no paper-mode
    /// number is made up; sound mode gives a valid depth for every arity. (Its printed Tables
    /// 2-3 are reproduced by [`crate::reproduce`] with one fitted constant `X = γβ` per table.)
    #[error(
        "paper-mode depth is not available for arity {arity} ({geometry}): the ternary paper's γ (Theorem 1) and surface theorems are not readable; use sound mode (a valid bound for every arity)"
    )]
    PaperArity {
        /// The scheme's arity `m`.
        arity: usize,
        /// Curve or surface.
        geometry: Geometry,
    },
    /// Constants of a scheme of another arity than the one given ([`depth_table_from`]).
    #[error("the constants are of arity {constants}, the scheme has arity {scheme}")]
    ArityMismatch {
        /// [`Constants::arity`](crate::Constants::arity).
        constants: usize,
        /// The scheme's arity.
        scheme: usize,
    },
    /// A bad k0 for the constants walk ([`depth_table`]).
    #[error(transparent)]
    Constants(#[from] crate::constants::ConstantsError),
}
