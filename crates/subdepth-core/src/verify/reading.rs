//! One depth read on one input: `‖F^∞ − F^n‖∞` of a polygon (or rank-one field) enclosed from
//! a deeper level `L` and the sound tail beyond it (Theorem 1, [`crate::measure`]), compared with
//! `ε`.

use num_rational::BigRational;
use num_traits::Zero;

use super::rank_one::{rank_one_distance, sup};
use super::windows::{windowed_reading, windowed_surface_reading};
use super::{DEPTH_EXTRA_LEVELS, clamp_at_zero};
use crate::bounds::sound_surface_factor;
use crate::exact::Exact;
use crate::measure::limit_interval;
use crate::refine::{Polygon, refine};
use crate::scheme::Scheme;

/// What a reading proves about a depth claim `‖F^∞ − F^n‖∞ ≤ ε`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Verdict {
    /// `"refuted"`: the error is proven larger than `ε`.
    Refuted,
    /// `"holds"`: the error is proven at most `ε`.
    Holds,
    /// `"inconclusive"`: `ε` lies inside the enclosure.
    Inconclusive,
    /// `"not measured"`: the reading's `note` says why.
    #[cfg_attr(feature = "serde", serde(rename = "not measured"))]
    NotMeasured,
}

impl Verdict {
    /// The wire name (`"refuted"`, `"holds"`, `"inconclusive"`, `"not measured"`).
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Refuted => "refuted",
            Verdict::Holds => "holds",
            Verdict::Inconclusive => "inconclusive",
            Verdict::NotMeasured => "not measured",
        }
    }

    /// The verdict of an enclosure `[lower, upper]` of the error against `ε` (a missing end
    /// proves nothing on its side).
    pub fn of_enclosure(
        lower: Option<&BigRational>,
        upper: Option<&BigRational>,
        eps: &BigRational,
    ) -> Verdict {
        if lower.is_some_and(|x| x > eps) {
            Verdict::Refuted
        } else if upper.is_some_and(|x| x <= eps) {
            Verdict::Holds
        } else {
            Verdict::Inconclusive
        }
    }
}

impl std::fmt::Display for Verdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// How a reading was measured.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum ReadingMethod {
    /// `"full"`: every point of the deepest level, both ends of the enclosure.
    Full,
    /// `"windows"`: periodic refinement of the small worst-case input in windows, a lower bound
    /// only ([`windowed_reading`]).
    Windows,
    /// `"none"`: not measured.
    None,
}

impl ReadingMethod {
    /// The wire name (`"full"`, `"windows"`, `"none"`).
    pub fn as_str(self) -> &'static str {
        match self {
            ReadingMethod::Full => "full",
            ReadingMethod::Windows => "windows",
            ReadingMethod::None => "none",
        }
    }
}

impl std::fmt::Display for ReadingMethod {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One reading of a depth, measured on the worst-case polygon.
#[derive(Clone, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DepthReading {
    /// Refinement steps `n`.
    pub steps: u64,
    /// The deepest level refined to enclose `‖F^∞ − F^n‖∞` (none if too large to refine).
    pub deepest: Option<usize>,
    /// Lower end of the enclosure of `‖F^∞ − F^n‖∞`.
    pub error_lower: Option<Exact>,
    /// Upper end of the enclosure.
    pub error_upper: Option<Exact>,
    /// What the enclosure proves against `ε`.
    pub verdict: Verdict,
    /// How it was measured.
    pub method: ReadingMethod,
    /// Why the reading is not measured, or what limits it.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub note: Option<String>,
}

impl DepthReading {
    /// A reading of `steps` that was not measured, and why.
    pub(super) fn not_measured(steps: u64, why: String) -> DepthReading {
        DepthReading {
            steps,
            deepest: None,
            error_lower: None,
            error_upper: None,
            verdict: Verdict::NotMeasured,
            method: ReadingMethod::None,
            note: Some(why),
        }
    }

    /// A windowed reading: the lower bound `lower` (clamped at 0) from `deepest`, which refutes
    /// or proves nothing.
    pub(super) fn windows(
        steps: u64,
        deepest: usize,
        lower: BigRational,
        eps: &BigRational,
        note: String,
    ) -> DepthReading {
        let lower = clamp_at_zero(lower);
        DepthReading {
            steps,
            deepest: Some(deepest),
            verdict: Verdict::of_enclosure(Some(&lower), None, eps),
            error_lower: Some(Exact(lower)),
            error_upper: None,
            method: ReadingMethod::Windows,
            note: Some(note),
        }
    }
}

/// Points of level `l` of a polygon of `n0` points refined by an m-ary scheme (closed:
/// `n0 m^l`; open: `m (n − t)` per level), `None` when it overflows or an open polygon runs
/// out of points.
fn points_at(n0: usize, t: usize, m: usize, closed: bool, l: u64) -> Option<usize> {
    let mut n = n0;
    for _ in 0..l {
        n = if closed {
            n.checked_mul(m)?
        } else if n > t {
            m.checked_mul(n - t)?
        } else {
            return None;
        };
        if n > crate::refine::MAX_POINTS {
            return Some(n);
        }
    }
    Some(n)
}

/// The deepest level `l ≥ steps` that `fits`, at most [`DEPTH_EXTRA_LEVELS`] past `steps`.
fn deepest_fitting(steps: u64, fits: impl Fn(u64) -> bool) -> u64 {
    let mut l = steps;
    while l < steps + DEPTH_EXTRA_LEVELS && fits(l + 1) {
        l += 1;
    }
    l
}

/// Reads the depth `steps` on the polygon `p`: the enclosure of [`limit_interval`] from the
/// deepest level under `cap` points; closed polygons too large for that go to
/// [`windowed_reading`].
pub(crate) fn measure_reading(
    s: &Scheme,
    p: &Polygon<BigRational>,
    steps: u64,
    eps: &BigRational,
    cap: usize,
) -> DepthReading {
    let n0 = p.points.len();
    let fits = |l: u64| {
        (l as usize) <= crate::refine::MAX_LEVELS
            && points_at(n0, s.t(), s.arity(), p.closed, l).is_some_and(|n| n <= cap)
    };
    if !fits(steps) {
        if p.closed {
            return windowed_reading(s, p, steps, eps);
        }
        return DepthReading::not_measured(
            steps,
            format!("the polygon would exceed {cap} points at level {steps} (--depth-points)"),
        );
    }
    let l = deepest_fitting(steps, fits);
    let Ok(levels) = refine(s, p, l as usize) else {
        return DepthReading::not_measured(
            steps,
            format!("the polygon cannot be refined {l} times"),
        );
    };
    let Some((lower, upper)) = limit_interval(s, &levels, steps as usize) else {
        return DepthReading::not_measured(
            steps,
            "no sound constant D_k0 < 1 (k0 <= 8) bounds the tail".into(),
        );
    };
    DepthReading {
        steps,
        deepest: Some(l as usize),
        verdict: Verdict::of_enclosure(lower.as_ref().map(|x| &x.0), Some(&upper.0), eps),
        error_lower: lower,
        error_upper: Some(upper),
        method: ReadingMethod::Full,
        note: None,
    }
}

/// The surface twin of [`measure_reading`] for the rank-one `field = (g, v)`: the hull distance
/// of the parent module's docs plus the sound surface factor times `sum = Σ_j s_j`; fields too
/// large go to [`windowed_surface_reading`].
pub(crate) fn measure_surface_reading(
    s: &Scheme,
    field: &(Polygon<BigRational>, Polygon<BigRational>),
    sum: Option<&BigRational>,
    steps: u64,
    eps: &BigRational,
    cap: usize,
) -> DepthReading {
    let n0 = field.0.points.len().max(field.1.points.len());
    let m = s.arity();
    let fits = |l: u64| {
        l < 40
            && u32::try_from(l)
                .ok()
                .and_then(|l| m.checked_pow(l))
                .and_then(|g| n0.checked_mul(g))
                .is_some_and(|n| n <= cap)
    };
    let Some(sum) = sum else {
        return DepthReading::not_measured(steps, "no sound F_k G_k < 1 bounds the tail".into());
    };
    if !fits(steps) {
        return windowed_surface_reading(s, field, steps, eps);
    }
    let l = deepest_fitting(steps, fits);
    let (Ok(gl), Ok(vl)) = (
        refine(s, &field.0, l as usize),
        refine(s, &field.1, l as usize),
    ) else {
        return DepthReading::not_measured(steps, format!("the field cannot be refined {l} times"));
    };
    let (n, l) = (steps as usize, l as usize);
    let dist = if n == l {
        BigRational::zero()
    } else {
        rank_one_distance(&gl[n], &gl[l], &vl[n], &vl[l], m, l - n)
    };
    let d1 = gl[l].diff_norm() * sup(&vl[l]);
    let d2 = sup(&gl[l]) * vl[l].diff_norm();
    let tail = sound_surface_factor(s, &d1, &d2) * sum;
    let lower = clamp_at_zero(&dist - &tail);
    let upper = dist + tail;
    DepthReading {
        steps,
        deepest: Some(l),
        verdict: Verdict::of_enclosure(Some(&lower), Some(&upper), eps),
        error_lower: Some(Exact(lower)),
        error_upper: Some(Exact(upper)),
        method: ReadingMethod::Full,
        note: None,
    }
}
