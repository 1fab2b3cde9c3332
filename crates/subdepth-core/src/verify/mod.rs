//! Verification: the paper's constants against polygons refined for real.
//!
//! For each `k0`, [`verify_curves`] puts side by side the paper-mode `D_{k0}` (Table 1, eq. 15 on
//! the eq-4 mask), the sound `D_{k0}` (eq. 15 on the eq-7 `d`, `‖S_b^{k0}‖∞`), and the ratio
//! `‖Δf^{k0}‖∞ / ‖Δf^0‖∞` of the worst-case polygon ([`crate::worst_case`]) refined `k0` times
//! with rule (1) in exact arithmetic. A published constant below the attained ratio is not an
//! upper bound: the polygon is the proof. [`verify_surfaces`] does the same for Table 7 (the
//! shared-`j` value), the sound `F_{k0} G_{k0}` and the rank-one field refined with eq. (5).
//!
//! [`check_depth`] reads the paper's depth (Theorem 3) for a given `β` and `ε` as refinement
//! steps and as blocks of `k0` steps, computes a sound depth, and measures the distance to the
//! limit of the worst-case polygon (scaled to `‖Δf^0‖∞ = β`) at each of those levels.
//! [`check_surface_depth`] does the same for surfaces (Theorem 6 with `β1 = β2 = β3 = β`) on
//! the rank-one worst-case field `λ g_i v_j`, scaled so that its largest difference is `β`.
//!
//! Schemes of every arity `m ≥ 2` are verified the same way (worst cases of residues mod `m^k`,
//! polygons growing by `m` per level, so `k0 ≤` [`crate::worst_case::max_worst_k0`]`(m)`:
//! [`VerifyError::WorstK0`]); inputs too large to refine whole are read in windows that grow
//! by `m` per level ([`window_levels`]).
//!
//! The module, one file per job:
//!
//! - `constant_check`: the constants of Tables 1 and 7 against the attained ratios
//!   ([`CurveCheck`], [`SurfaceCheck`]);
//! - `depth_check`: the depth claims of Theorems 3 and 6 ([`DepthCheck`], [`DepthCheckRow`]);
//! - `reading`: one depth read on one input, `‖F^∞ − F^n‖∞` enclosed ([`DepthReading`],
//!   [`Verdict`]);
//! - `windows`: the lower bound for inputs too large to refine whole ([`windowed_reading`]);
//! - `rank_one`: the rank-one field `g ⊗ v` and its exact distances (below).
//!
//! # Measuring a rank-one field
//!
//! Eq. (5) on `f_{i,j} = g_i v_j` (both closed) gives `f^k = g^k ⊗ v^k` with `g^k`, `v^k` the
//! curves refined by rule (1), and the bilinear `F^k(x, y) = G^k(x) V^k(y)`. At the level-`L`
//! vertices `(x_a, y_b)`, `F^L − F^n = G^L_a V^L_b − G^n(x_a) V^n(y_b)`; for each `a` its
//! largest absolute value over `b` is attained at a vertex of the convex hull of the points
//! `(V^L_b, V^n(y_b))` (a linear function of the point), so `‖F^L − F^n‖∞` costs
//! `O(N log N + N H)` for `N` points per factor and `H` hull vertices instead of `N²`. The tail
//! beyond `L` is [`crate::bounds::sound_surface_factor`] at `‖Δ^1 f^L‖ = ‖Δg^L‖ ‖v^L‖`,
//! `‖Δ^2 f^L‖ = ‖g^L‖ ‖Δv^L‖`, times `Σ_j s_j` of the sound `F_j G_j`.

use num_rational::BigRational;
use num_traits::Zero;

use crate::constants::{ConstantsError, check_k0_for};
use crate::depth::DepthError;
use crate::geometry::Geometry;
use crate::refine::RefineError;
use crate::scheme::Scheme;

mod constant_check;
mod depth_check;
mod rank_one;
mod reading;
mod windows;

pub use constant_check::{
    Comparison, CurveCheck, SurfaceCheck, SurfaceMethod, verify_curves, verify_surfaces,
};
pub use depth_check::{
    DepthCheck, DepthCheckRow, check_depth, check_depth_capped, check_surface_depth,
};
pub(crate) use rank_one::scaled_field;
pub use reading::{DepthReading, ReadingMethod, Verdict};
pub(crate) use reading::{measure_reading, measure_surface_reading};
pub use windows::{
    MAX_WINDOW_STEPS, SURFACE_WINDOW_FINAL, SURFACE_WINDOW_LEVELS, WINDOW_BEAM, WINDOW_EXTRA,
    WINDOW_FINAL, WINDOW_LEVELS, window_levels, windowed_reading, windowed_surface_reading,
};

/// Grids up to this many nodes at level `k0` are refined as grids with eq. (5); larger ones are
/// refined through their two rank-one factors with rule (1) (the same numbers: eq. 5's double
/// sum factorises on `g_i v_j`).
pub const MAX_GRID_NODES: usize = 1 << 16;

/// By default, polygons refined for the depth check hold at most this many points at their
/// deepest level (exact arithmetic; [`check_depth_capped`] takes another cap, at most
/// [`crate::refine::MAX_POINTS`]).
pub const MAX_DEPTH_POINTS: usize = 1 << 13;

/// The depth check refines at most this many levels past the depth it measures.
pub const DEPTH_EXTRA_LEVELS: u64 = 10;

/// Why a verification was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum VerifyError {
    /// A k0 problem.
    #[error(transparent)]
    Constants(#[from] ConstantsError),
    /// The worst-case polygon is too large to refine.
    #[error("k0 = {k0}: the worst-case polygon cannot be refined: {source}")]
    Refine {
        /// The k0.
        k0: usize,
        /// Why.
        source: RefineError,
    },
    /// `β ≤ 0` or `ε ≤ 0`.
    #[error("{0} must be positive")]
    NotPositive(&'static str),
    /// A depth that [`crate::depth`] refuses to report (too deep).
    #[error(transparent)]
    Depth(#[from] DepthError),
    /// A `k0` above [`crate::worst_case::max_worst_k0`] for a scheme of arity `m > 2`: the
    /// worst-case polygon of row `k0` is refined to `m^{k0}` times its length.
    #[error(
        "verify refines a worst-case polygon k0 times, growing it by {arity}^k0: k0 must be at most {max} for arity {arity} (got {k0}); `subdepth constants` computes the constants further"
    )]
    WorstK0 {
        /// The largest k0 asked for.
        k0: usize,
        /// The scheme's arity `m`.
        arity: usize,
        /// [`crate::worst_case::max_worst_k0`]`(m)`.
        max: usize,
    },
}

/// `num / den`, or 0 for a zero `den` (a constant polygon attains nothing).
fn ratio(num: BigRational, den: BigRational) -> BigRational {
    if den.is_zero() {
        BigRational::zero()
    } else {
        num / den
    }
}

/// `max(0, x)`: the lower end of an enclosure `[E − tail, E + tail]` of a norm.
fn clamp_at_zero(x: BigRational) -> BigRational {
    use num_traits::Signed;
    if x.is_negative() {
        BigRational::zero()
    } else {
        x
    }
}

/// The whole `verify` result: `{"curve": […], "surface": […]}` (and the depth check if asked).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct VerifyReport {
    /// The curve rows, `k0 = 1..=K`.
    pub curve: Vec<CurveCheck>,
    /// The surface rows, `k0 = 1..=K` (empty unless asked for).
    pub surface: Vec<SurfaceCheck>,
    /// The depth check, if `β` and `ε` were given.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub depth: Option<DepthCheck>,
}

/// Runs the curve check, with [`Geometry::Surface`] the surface check too, and the depth check
/// (with `β`, `ε`, on polygons of at most `depth_points` points, see [`check_depth_capped`]).
///
/// ```
/// use subdepth_core::{Geometry, Scheme, verify};
/// let report = verify(&Scheme::preset("dlm3")?, 4, Geometry::Curve, None, 0)?;
/// // Table 1's D_4 = 1079/2048 is not an upper bound: a real polygon attains 39/64.
/// assert!(!report.curve[3].comparison.paper_is_bound);
/// assert_eq!(report.curve[3].comparison.attained.to_string(), "39/64");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn verify(
    s: &Scheme,
    k_max: usize,
    geometry: Geometry,
    beta_eps: Option<(&BigRational, &BigRational)>,
    depth_points: usize,
) -> Result<VerifyReport, VerifyError> {
    let m = s.arity();
    check_k0_for(k_max, m)?;
    let max = crate::worst_case::max_worst_k0(m);
    if m > 2 && k_max > max {
        return Err(VerifyError::WorstK0 {
            k0: k_max,
            arity: m,
            max,
        });
    }
    let curve = verify_curves(s, k_max)?;
    let surface = geometry == Geometry::Surface;
    let surfaces = if surface {
        verify_surfaces(s, k_max)?
    } else {
        Vec::new()
    };
    let depth = match beta_eps {
        Some((b, e)) => {
            let mut d = check_depth_capped(s, k_max, b, e, depth_points)?;
            if surface {
                d.surface = check_surface_depth(s, k_max, b, e, depth_points)?;
            }
            Some(d)
        }
        None => None,
    };
    Ok(VerifyReport {
        curve,
        surface: surfaces,
        depth,
    })
}

mod request;
pub use request::{VerifyOutput, VerifyRequest};

#[cfg(all(test, feature = "serde"))]
mod tests {
    use super::*;
    use crate::presets::preset;

    #[test]
    fn a_report_round_trips_through_json_with_its_wire_names() {
        let s = preset("dfh4").unwrap().scheme::<&str>(&[]).unwrap();
        let beta = BigRational::new(1.into(), 10.into());
        let eps = BigRational::new(1.into(), 1000.into());
        let r = verify(&s, 2, Geometry::Surface, Some((&beta, &eps)), 1 << 10).unwrap();
        let text = serde_json::to_string(&r).unwrap();
        // The wire strings of the enums, as `verify --json` has always written them.
        assert!(text.contains(r#""method":"grid""#), "{text}");
        assert!(text.contains(r#""method":"full""#), "{text}");
        assert!(text.contains(r#""verdict":"#), "{text}");
        let back: VerifyReport = serde_json::from_str(&text).unwrap();
        assert_eq!(back, r);
        for (v, wire) in [
            (Verdict::Refuted, "refuted"),
            (Verdict::Holds, "holds"),
            (Verdict::Inconclusive, "inconclusive"),
            (Verdict::NotMeasured, "not measured"),
        ] {
            assert_eq!(serde_json::to_value(v).unwrap(), wire);
            assert_eq!(v.to_string(), wire);
        }
        assert_eq!(
            serde_json::to_value(SurfaceMethod::Factored).unwrap(),
            "factored"
        );
        assert_eq!(
            serde_json::to_value(ReadingMethod::Windows).unwrap(),
            "windows"
        );
    }
}
