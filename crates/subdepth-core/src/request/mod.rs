//! Requests and reports: the one JSON interface that the CLI's `--json`, the web page's
//! `window.subdepth` and scripts share — a thin adapter from strings to the typed functions.
//!
//! A request names the CLI's options as fields, e.g.
//! `{"scheme": "dlg4", "params": {"w": "3/40"}, "k0": 5, "mode": "paper"}` or
//! `{"a0": ["3/4", "1/4"], "a1": ["1/4", "3/4"]}`, or for any arity `m ≥ 2`
//! `{"rules": [["1", "0"], ["2/3", "1/3"], ["1/3", "2/3"]]}` (optionally with `"arity": 3`,
//! checked). Every report's `scheme` object carries `"arity"` (2 for a binary scheme) and, for
//! `m > 2`, `"rules"`.
//!
//! - [`constants`]: [`ConstantsRequest`] → [`ConstantsReport`] (Lemmas 1 and 2, over
//!   [`crate::constants::ConstantsJob`]), the JSON of `subdepth constants --json`;
//! - [`depth`]: [`DepthRequest`] → [`DepthReport`] (Theorems 3 and 6, over
//!   [`crate::depth::depth_table_from`]), the JSON of `subdepth depth --json`;
//! - [`verify`]: [`VerifyRequest`] → [`VerifyOutput`] (over [`crate::verify::verify`]), the JSON
//!   of `subdepth verify --json`.

pub mod constants;
#[cfg(feature = "serde")]
pub mod depth;
pub mod verify;

pub use constants::{ConstantsReport, ConstantsRequest, FirstContractive};
#[cfg(feature = "serde")]
pub use depth::{
    CellCheck, ConstantsMismatch, DepthCell, DepthJob, DepthReport, DepthRequest, KCounts,
    PolygonInput, ReportRow, Verdict,
};
pub use verify::{VerifyOutput, VerifyRequest};

use std::collections::BTreeMap;

use crate::constants::ConstantsError;
use crate::depth::DepthError;
use crate::expr::{ExprError, format_exact};
use crate::polygon_file::PolygonError;
use crate::presets::{PresetError, preset};
use crate::refine::Closure;
use crate::refine::RefineError;
use crate::scheme::{Scheme, SchemeError};
use crate::verify::VerifyError;

/// The default number of convolutions, as in the paper's tables.
pub const DEFAULT_K0: usize = 5;

/// A parameter value: an exact expression, or a JSON number (read through its shortest decimal).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(untagged))]
pub enum ParamValue {
    /// `"3/40"`, `"0.154"`.
    Text(String),
    /// `0.075` (its decimal text is read exactly).
    Number(f64),
}

impl ParamValue {
    /// The value as expression text.
    pub fn text(&self) -> String {
        match self {
            ParamValue::Text(s) => s.clone(),
            ParamValue::Number(x) => format!("{x}"),
        }
    }
}

/// Which scheme: a preset with parameters, or two rules typed by hand.
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default))]
pub struct SchemeSpec {
    /// A preset name (see [`crate::presets::PRESETS`]).
    pub scheme: Option<String>,
    /// Parameter values: bindings for a preset, or names used in hand-typed rules.
    pub params: BTreeMap<String, ParamValue>,
    /// The rule `a0` as expressions (instead of `scheme`).
    pub a0: Option<Vec<String>>,
    /// The rule `a1` as expressions (instead of `scheme`).
    pub a1: Option<Vec<String>>,
    /// Pad the shorter hand-typed rule with zeros instead of refusing it.
    pub pad: bool,
    /// The `m` rules `a_0 … a_{m−1}` of a hand-typed scheme of any arity `m ≥ 2`, each a list
    /// of expressions (`[["1", "0"], ["2/3", "1/3"], ["1/3", "2/3"]]`), instead of `scheme` or
    /// `a0`/`a1`. The CLI's `--rules "a0; a1; a2"` text becomes this list through
    /// [`crate::scheme::split_rules`]. Absent from the JSON when not given.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub rules: Option<Vec<Vec<String>>>,
    /// The arity `m` the request expects: checked against the scheme it names (a preset's,
    /// `a0`/`a1`'s 2 or the number of `rules`), [`RequestError::ArityMismatch`] otherwise.
    /// Absent from the JSON when not given.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub arity: Option<usize>,
}

/// The scheme a result was computed for, as exact strings.
#[derive(Clone, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SchemeInfo {
    /// The preset, if one was named.
    #[cfg_attr(
        feature = "serde",
        serde(skip_serializing_if = "Option::is_none", default)
    )]
    pub name: Option<String>,
    /// Parameter values used, exactly.
    #[cfg_attr(
        feature = "serde",
        serde(skip_serializing_if = "BTreeMap::is_empty", default)
    )]
    pub params: BTreeMap<String, String>,
    /// `a0`, exact strings.
    pub a0: Vec<String>,
    /// `a1`, exact strings.
    pub a1: Vec<String>,
    /// The arity `m` (number of rules): 2 for a binary scheme. In every report's `scheme`
    /// object (also binary); read as 2 when absent.
    #[cfg_attr(feature = "serde", serde(default = "two"))]
    pub arity: usize,
    /// Every rule `a_0 … a_{m−1}`, exact strings, for arity `m > 2` only (absent from a binary
    /// scheme's JSON, whose rules are `a0` and `a1`).
    #[cfg_attr(
        feature = "serde",
        serde(skip_serializing_if = "Option::is_none", default)
    )]
    pub rules: Option<Vec<Vec<String>>>,
}

#[cfg(feature = "serde")]
fn two() -> usize {
    2
}

impl SchemeInfo {
    /// The rules as the CLI flags that give them again, each value in `quote`s:
    /// `--a0 '3/4, 1/4' --a1 '1/4, 3/4'` for a binary scheme, `--rules '1, 0; 2/3, 1/3; 1/3, 2/3'`
    /// for arity `m > 2`.
    ///
    /// ```
    /// use subdepth_core::request::SchemeSpec;
    /// let spec = SchemeSpec { scheme: Some("ternary2".into()), ..Default::default() };
    /// let (_, info) = spec.resolve().unwrap();
    /// assert_eq!(info.rule_flags('"'), r#"--rules "1, 0; 2/3, 1/3; 1/3, 2/3""#);
    /// ```
    pub fn rule_flags(&self, quote: char) -> String {
        match &self.rules {
            Some(rules) => {
                let text: Vec<String> = rules.iter().map(|r| r.join(", ")).collect();
                format!("--rules {quote}{}{quote}", text.join("; "))
            }
            None => format!(
                "--a0 {quote}{}{quote} --a1 {quote}{}{quote}",
                self.a0.join(", "),
                self.a1.join(", ")
            ),
        }
    }

    /// The info of `scheme` (exact strings, `arity`, `rules` for `m > 2`), with a preset name
    /// and parameter values if any.
    pub fn of(scheme: &Scheme, name: Option<String>, params: BTreeMap<String, String>) -> Self {
        let [a0, a1] = scheme.exact_strings();
        SchemeInfo {
            name,
            params,
            a0,
            a1,
            arity: scheme.arity(),
            rules: (scheme.arity() > 2).then(|| scheme.exact_rule_strings()),
        }
    }

    /// The scheme back from its exact strings (`rules` when present, else `a0`, `a1`), or
    /// `None` if they are not a valid scheme (they always are for an info made by
    /// [`SchemeInfo::of`]).
    pub fn scheme(&self) -> Option<Scheme> {
        let b = crate::expr::Bindings::new();
        let pad = crate::scheme::Pad::Refuse;
        match &self.rules {
            Some(rules) => Scheme::parse_rule_texts(rules, &b, pad).ok(),
            None => Scheme::parse(&self.a0, &self.a1, &b, pad).ok(),
        }
    }
}

/// Why a request was refused. The message says what and where; the variants wrap the typed
/// errors of the functions the request calls.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum RequestError {
    /// Both a preset and hand-typed rules.
    #[error("give either a preset (scheme) or the rules a0 and a1, not both")]
    PresetAndRules,
    /// Neither a preset nor rules.
    #[error("no scheme: give a preset (scheme) or both rules a0 and a1")]
    NoScheme,
    /// One rule of a hand-typed scheme without the other.
    #[error("both rules are needed: a0 and a1 (a hand-typed scheme)")]
    MissingRule,
    /// A preset and a list of rules.
    #[error("give either a preset (scheme) or rules, not both")]
    PresetAndRuleList,
    /// A list of rules and `a0`/`a1` too.
    #[error("give either rules (any arity) or a0 and a1 (binary), not both")]
    RulesAndA0A1,
    /// The `arity` asked for is not the scheme's.
    #[error("arity {given} was asked for, but the scheme has {rules} rules (arity {rules})")]
    ArityMismatch {
        /// The `arity` field.
        given: usize,
        /// The number of rules of the scheme.
        rules: usize,
    },
    /// A preset problem (unknown name or parameter).
    #[error(transparent)]
    Preset(#[from] PresetError),
    /// A rule problem (bad entry, eq. 2).
    #[error(transparent)]
    Scheme(#[from] SchemeError),
    /// A k0 problem.
    #[error(transparent)]
    Constants(#[from] ConstantsError),
    /// A depth that cannot be computed (Theorems 3 and 6).
    #[error(transparent)]
    Depth(#[from] DepthError),
    /// A polygon or grid that was refused (its file format, or β of it).
    #[error(transparent)]
    Polygon(#[from] PolygonError),
    /// A refinement that was refused.
    #[error(transparent)]
    Refine(#[from] RefineError),
    /// A verification that was refused.
    #[error(transparent)]
    Verify(#[from] VerifyError),
    /// A numeric field (`beta`, `eps`, a coordinate) that does not parse.
    #[error("{field} '{text}': {source}")]
    Number {
        /// The field, e.g. `"eps"` or `"polygon point 3"`.
        field: String,
        /// Its text.
        text: String,
        /// What is wrong with it.
        source: ExprError,
    },
    /// No ε at all.
    #[error("no ε given (eps)")]
    NoEps,
    /// An ε that is not positive (its text).
    #[error("ε must be positive (got '{0}')")]
    NonPositiveEps(String),
    /// A β that is negative (its text).
    #[error("β must not be negative (got '{0}')")]
    NegativeBeta(String),
    /// Not exactly one of `beta`, `betas`, `polygon`.
    #[error("give exactly one of beta, betas (surfaces) or polygon")]
    BetaSource,
    /// `betas` of a curve, or not three of them.
    #[error("betas takes three values [β1, β2, β3] and only for a surface")]
    BadBetas,
    /// `closed` with β given directly (it would change nothing).
    #[error(
        "closed ({0}) changes how β is measured from a polygon; with beta or betas given it would change nothing: give polygon or drop closed"
    )]
    ClosedWithoutPolygon(Closure),
    /// `"rows"` or `"cols"` on a curve.
    #[error(
        "closed: '{0}' names a direction of a surface grid; a curve is closed with true (or \"both\"), open with false"
    )]
    ClosureOnCurve(Closure),
    /// A curve's polygon text with several blocks (a grid) without `surface`.
    #[error("{0}, or add surface for a surface")]
    NotACurve(PolygonError),
    /// A surface request given a curve.
    #[error("a surface needs a grid: rows of points separated by blank lines")]
    SurfaceNeedsGrid,
    /// A curve request given a grid.
    #[error("the polygon is a grid (rows separated by blank lines): add surface for a surface")]
    GridNeedsSurface,
    /// A verification's depth check with only one of β and ε.
    #[error("the depth check needs both beta and eps")]
    BetaWithoutEps,
    /// Constants computed elsewhere do not fit the depth request
    /// ([`DepthRequest::start_with`]).
    #[cfg(feature = "serde")]
    #[error(transparent)]
    Mismatch(#[from] ConstantsMismatch),
}

/// A numeric request field (`beta`, `eps`, a coordinate) as an exact value, the error naming the
/// field and the text: the one number reader of the depth and verification requests.
pub(crate) fn parse_num(what: &str, text: &str) -> Result<num_rational::BigRational, RequestError> {
    crate::expr::parse_value(text).map_err(|source| RequestError::Number {
        field: what.to_string(),
        text: text.to_string(),
        source,
    })
}

impl SchemeSpec {
    /// The `pad` field as the [`Pad`](crate::scheme::Pad) rule for unequal rules.
    pub fn pad_rule(&self) -> crate::scheme::Pad {
        if self.pad {
            crate::scheme::Pad::Zeros
        } else {
            crate::scheme::Pad::Refuse
        }
    }

    /// Builds the scheme this spec names.
    ///
    /// ```
    /// use subdepth_core::request::SchemeSpec;
    /// let spec = SchemeSpec { scheme: Some("chaikin".into()), ..Default::default() };
    /// assert_eq!(spec.resolve().unwrap().1.a0, ["3/4", "1/4"]);
    /// // Any arity: m rules (here the ternary 2-point interpolating scheme).
    /// let rules = subdepth_core::scheme::split_rules("1, 0; 2/3, 1/3; 1/3, 2/3");
    /// let spec = SchemeSpec { rules: Some(rules), arity: Some(3), ..Default::default() };
    /// let (scheme, info) = spec.resolve().unwrap();
    /// assert_eq!((scheme.arity(), info.arity), (3, 3));
    /// assert_eq!(info.rules.unwrap()[2], ["1/3", "2/3"]);
    /// ```
    pub fn resolve(&self) -> Result<(Scheme, SchemeInfo), RequestError> {
        let texts: Vec<(String, String)> = self
            .params
            .iter()
            .map(|(k, v)| (k.clone(), v.text()))
            .collect();
        let hand_bindings = || -> Result<crate::expr::Bindings, RequestError> {
            let mut b = crate::expr::Bindings::new();
            for (k, v) in &texts {
                let value =
                    crate::expr::parse_value(v).map_err(|source| PresetError::BadValue {
                        param: k.clone(),
                        source,
                    })?;
                b.insert(k.clone(), value);
            }
            Ok(b)
        };
        let (scheme, name, bindings) = match (&self.scheme, &self.a0, &self.a1, &self.rules) {
            (Some(_), _, _, Some(_)) => return Err(RequestError::PresetAndRuleList),
            (None, Some(_), _, Some(_)) | (None, _, Some(_), Some(_)) => {
                return Err(RequestError::RulesAndA0A1);
            }
            (None, None, None, Some(rules)) => {
                let b = hand_bindings()?;
                (
                    Scheme::parse_rule_texts(rules, &b, self.pad_rule())?,
                    None,
                    b,
                )
            }
            (Some(name), None, None, None) => {
                let p = preset(name)?;
                let b = p.bindings(&texts)?;
                (p.scheme(&texts)?, Some(p.name.to_string()), b)
            }
            (None, Some(a0), Some(a1), None) => {
                let b = hand_bindings()?;
                (Scheme::parse(a0, a1, &b, self.pad_rule())?, None, b)
            }
            (Some(_), _, _, None) => {
                return Err(RequestError::PresetAndRules);
            }
            (None, None, None, None) => {
                return Err(RequestError::NoScheme);
            }
            (None, _, _, None) => {
                return Err(RequestError::MissingRule);
            }
        };
        if let Some(given) = self.arity
            && given != scheme.arity()
        {
            return Err(RequestError::ArityMismatch {
                given,
                rules: scheme.arity(),
            });
        }
        let params = bindings
            .iter()
            .map(|(k, v)| (k.clone(), format_exact(v)))
            .collect();
        let info = SchemeInfo::of(&scheme, name, params);
        Ok((scheme, info))
    }
}
