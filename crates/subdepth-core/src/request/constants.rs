//! The constants request (Lemmas 1 and 2): [`ConstantsRequest`] → [`ConstantsReport`], the JSON
//! of `subdepth constants --json`, over [`ConstantsJob`].

use crate::constants::{
    Constants, ConstantsJob, CurveConstant, Mode, SurfaceConstant, Which, curve_mask,
};
use crate::job::Job;
use crate::rate::{RateBracket, RateOptions, rate_bracket_of_arity};

use super::{DEFAULT_K0, RequestError, SchemeInfo, SchemeSpec};

/// A request for the constants of Lemma 1 and Lemma 2 (the CLI's `constants`).
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default))]
pub struct ConstantsRequest {
    /// The scheme.
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub scheme: SchemeSpec,
    /// Largest k0 (default [`DEFAULT_K0`]).
    pub k0: Option<usize>,
    /// Mode (default sound).
    pub mode: Option<Mode>,
    /// Which constants to walk for: curves (`D_{k0}`, Lemma 1), surfaces (`F`, `G`, `FG`,
    /// Lemma 2) or both (the default). A curve-only walk applies one mask per class instead of
    /// three, so it takes about half the time; the report's other list is then empty and its
    /// `first_contractive` entry `null`.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub which: Option<Which>,
}

/// The first k0 at which the constants drop below 1.
#[derive(Clone, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FirstContractive {
    /// First k0 with `D_{k0} < 1`, or null.
    pub curve: Option<usize>,
    /// First k0 with the surface constant `< 1`, or null.
    pub surface: Option<usize>,
}

/// The result of a [`ConstantsRequest`]: the CLI's `constants --json` object.
#[derive(Clone, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ConstantsReport {
    /// The mode of every number here.
    pub mode: Mode,
    /// The scheme, exactly.
    pub scheme: SchemeInfo,
    /// The largest k0 computed.
    pub k0: usize,
    /// `D_{k0}`, `k0 = 1..=K` (eq. 15).
    pub curve: Vec<CurveConstant>,
    /// `F`, `G`, `FG`, `k0 = 1..=K` (eqs. 21-22).
    pub surface: Vec<SurfaceConstant>,
    /// Where the constants first drop below 1.
    pub first_contractive: FirstContractive,
    /// The bracket of the curve rate `ρ = lim D_k^{1/k}` of the mode's difference operator
    /// ([`crate::rate`]): `null` until [`ConstantsReport::with_rate`] computed it (the CLI's
    /// `constants` always does).
    #[cfg_attr(feature = "serde", serde(default))]
    pub rate: Option<RateBracket>,
}

impl ConstantsRequest {
    /// Validates the request and prepares the (incremental) computation.
    pub fn start(&self) -> Result<(ConstantsJob, SchemeInfo, Mode, usize), RequestError> {
        let (scheme, info) = self.scheme.resolve()?;
        let mode = self.mode.unwrap_or_default();
        let k0 = self.k0.unwrap_or(DEFAULT_K0);
        let job = ConstantsJob::new(&scheme, mode, k0, self.which.unwrap_or(Which::Both))?;
        Ok((job, info, mode, k0))
    }

    /// Computes the report to the end.
    ///
    /// ```
    /// use subdepth_core::request::{ConstantsRequest, SchemeSpec};
    /// let req = ConstantsRequest {
    ///     scheme: SchemeSpec { scheme: Some("dlm3".into()), ..Default::default() },
    ///     k0: Some(6),
    ///     ..Default::default()
    /// };
    /// let r = req.run().unwrap();
    /// assert_eq!(r.curve[5].d.to_string(), "185/512");
    /// assert_eq!(r.surface.len(), 6);
    ///
    /// // The curves alone: the same D_k0, no surface constants.
    /// use subdepth_core::constants::Which;
    /// let curves = ConstantsRequest { which: Some(Which::Curve), ..req }.run().unwrap();
    /// assert_eq!(curves.curve, r.curve);
    /// assert!(curves.surface.is_empty() && curves.first_contractive.surface.is_none());
    /// ```
    pub fn run(&self) -> Result<ConstantsReport, RequestError> {
        let (job, info, _, k0) = self.start()?;
        Ok(ConstantsReport::new(info, k0, job.finish()))
    }
}

impl ConstantsReport {
    /// Assembles the report from computed constants.
    pub fn new(scheme: SchemeInfo, k0: usize, c: Constants) -> Self {
        let first_contractive = FirstContractive {
            curve: c.first_contractive_curve(),
            surface: c.first_contractive_surface(),
        };
        ConstantsReport {
            mode: c.mode,
            scheme,
            k0,
            curve: c.curve,
            surface: c.surface,
            first_contractive,
            rate: None,
        }
    }

    /// Adds the rate bracket of the curve constants ([`crate::rate::rate_bracket`] with
    /// [`RateOptions::default`]): `ρ` of the mode's difference mask (eq. 4 in paper mode, eq. 7 in
    /// sound mode), below by periodic products of its class maps, above by
    /// `min_{k ≤ K} D_k^{1/k}`; for a scheme of arity `m > 2` with its `m` class maps
    /// ([`crate::rate::rate_bracket_of_arity`]). Leaves it `null` without curve constants.
    ///
    /// ```
    /// use subdepth_core::request::{ConstantsRequest, SchemeSpec};
    /// let req = ConstantsRequest {
    ///     scheme: SchemeSpec { scheme: Some("chaikin".into()), ..Default::default() },
    ///     ..Default::default()
    /// };
    /// let report = req.run().unwrap();
    /// assert!(report.rate.is_none()); // the walk alone; the bracket is extra work
    /// let rate = report.with_rate().rate.unwrap();
    /// assert!(rate.lower.value() > 0.499 && rate.upper.to_string() == "1/2");
    /// ```
    pub fn with_rate(mut self) -> Self {
        if self.curve.is_empty() {
            return self;
        }
        // The m class maps of the scheme's arity (`crate::rate::rate_bracket_of_arity`).
        let Some(s) = self.scheme.scheme() else {
            return self;
        };
        let norms: Vec<_> = self.curve.iter().map(|c| c.d.0.clone()).collect();
        self.rate = Some(rate_bracket_of_arity(
            &curve_mask(&s, self.mode),
            s.arity(),
            &norms,
            &RateOptions::default(),
        ));
        self
    }
}
