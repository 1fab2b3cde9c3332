//! Named schemes: the five examples of the paper (eqs. 28-32) and the classic schemes a user expects.

use std::fmt;

use num_rational::BigRational;

use crate::expr::{Bindings, ExprError, parse_value};
use crate::scheme::{Pad, Scheme, SchemeError};

/// A free parameter of a preset, such as the tension `w` of eq. (31).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ParamSpec {
    /// The name used in the rules (`w`).
    pub name: &'static str,
    /// Its default value, as an exact expression.
    pub default: &'static str,
    /// What it means.
    pub doc: &'static str,
    /// A sensible interval `(low, high)` to explore, as exact expressions (the web page's slider
    /// range): for `dlg4` the C¹ interval `0 < w < (√5−1)/8 ≈ 0.1545` of its `doc`.
    pub range: (&'static str, &'static str),
}

/// A named scheme with its provenance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Preset {
    /// The stable name used by the CLI, the web page and permalinks.
    pub name: &'static str,
    /// A human title.
    pub title: &'static str,
    /// Where it comes from: an equation of the seed paper or a reference.
    pub source: &'static str,
    /// The rule `a0` as exact expressions.
    pub a0: &'static [&'static str],
    /// The rule `a1` as exact expressions.
    pub a1: &'static [&'static str],
    /// The rules `a2 … a_{m−1}` of a scheme of arity `m > 2`, as exact expressions (empty for a
    /// binary scheme); see [`Preset::arity`], [`Preset::rule_texts`].
    pub more_rules: &'static [&'static [&'static str]],
    /// Free parameters with defaults.
    pub params: &'static [ParamSpec],
    /// Parameter values the paper's tables used where they differ from the default
    /// (found by docs/PAPER-FINDINGS.md): `(table, name, value)`. For a preset of arity
    /// `m > 2` the table is the ternary paper's (docs/ternary-findings.md).
    pub paper_params: &'static [(u32, &'static str, &'static str)],
}

/// Why a preset could not be instantiated.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum PresetError {
    /// No preset has this name.
    #[error("unknown scheme '{name}' (known: {known})")]
    Unknown {
        /// The name asked for.
        name: String,
        /// The names that exist.
        known: String,
    },
    /// A parameter the preset does not have.
    #[error("scheme '{scheme}' has no parameter '{param}'{hint}")]
    UnknownParam {
        /// The preset.
        scheme: &'static str,
        /// The parameter given.
        param: String,
        /// What it does have.
        hint: String,
    },
    /// A parameter value that does not parse.
    #[error("parameter {param}: {source}")]
    BadValue {
        /// The parameter.
        param: String,
        /// Why.
        source: ExprError,
    },
    /// A `name=value` argument without `=`.
    #[error("parameter '{0}' must be written name=value")]
    Syntax(String),
    /// The instantiated rules are not a valid scheme (cannot happen for the defaults).
    #[error(transparent)]
    Scheme(#[from] SchemeError),
}

const W_DLG: ParamSpec = ParamSpec {
    name: "w",
    default: "1/16",
    doc: "tension; 1/16 gives the classic 4-point scheme, 0 < w < (√5−1)/8 gives C¹ limits",
    range: ("0", "0.1545"),
};
const W_WEISSMAN: ParamSpec = ParamSpec {
    name: "w",
    default: "3/256",
    doc: "tension; 3/256 gives the Deslauriers–Dubuc 6-point scheme",
    range: ("0", "1/25"),
};

const A_TERNARY3: ParamSpec = ParamSpec {
    name: "a",
    default: "2/9",
    doc: "the outer weight; 2/9 gives quadratic Lagrange interpolation, the ternary paper's Table 1 used 0.2778 (docs/ternary-findings.md); the family's C¹ range is not re-derived here",
    range: ("1/9", "1/3"),
};
const MU_HIDS: ParamSpec = ParamSpec {
    name: "mu",
    default: "1/12",
    doc: "tension; C² for 1/15 < mu < 1/9 (as quoted in the literature, not re-derived here), 1/27 gives cubic Lagrange (Lian's 3-ary 4-point scheme), 1/12 is the ternary paper's Table 1",
    range: ("0", "1/9"),
};

/// Every binary preset, in the order they are listed: the seed paper's eqs. (28)-(32) and the
/// classics. The presets of arity `m > 2` are [`MARY_PRESETS`]; [`all_presets`] lists both.
pub const PRESETS: &[Preset] = &[
    Preset {
        name: "chaikin",
        title: "Chaikin's 2-point corner cutting (quadratic B-spline)",
        source: "eq. (28); Chaikin 1974 [14]",
        a0: &["3/4", "1/4"],
        a1: &["1/4", "3/4"],
        more_rules: &[],
        params: &[],
        paper_params: &[],
    },
    Preset {
        name: "dlm3",
        title: "3-point approximating scheme as printed in eq. (29)",
        source: "eq. (29); Dyn, Levin, Micchelli 1990 [15]. Its rules are those of `bspline3` with the even and odd rules exchanged, which is why D_1 = 3/2",
        a0: &["0", "1/2", "1/2"],
        a1: &["1/8", "3/4", "1/8"],
        more_rules: &[],
        params: &[],
        paper_params: &[],
    },
    Preset {
        name: "dfh4",
        title: "4-point approximating scheme of Dyn, Floater, Hormann",
        source: "eq. (30); Dyn, Floater, Hormann 2004 [16]",
        a0: &["-7/128", "105/128", "35/128", "-5/128"],
        a1: &["-5/128", "35/128", "105/128", "-7/128"],
        more_rules: &[],
        params: &[],
        paper_params: &[],
    },
    Preset {
        name: "dlg4",
        title: "4-point interpolating scheme of Dyn, Levin, Gregory",
        source: "eq. (31); Dyn, Levin, Gregory 1987 [17]",
        a0: &["0", "1", "0", "0"],
        a1: &["-w", "1/2 + w", "1/2 + w", "-w"],
        more_rules: &[],
        params: &[W_DLG],
        paper_params: &[
            (1, "w", "0.154"),
            (5, "w", "0.154"),
            (7, "w", "3/40"),
            (11, "w", "3/40"),
        ],
    },
    Preset {
        name: "weissman6",
        title: "6-point interpolating scheme of Weissman",
        source: "eq. (32); Weissman 1990 [18]",
        a0: &["0", "0", "1", "0", "0", "0"],
        a1: &[
            "w",
            "-1/16 - 3w",
            "9/16 + 2w",
            "9/16 + 2w",
            "-1/16 - 3w",
            "w",
        ],
        more_rules: &[],
        params: &[W_WEISSMAN],
        paper_params: &[
            (1, "w", "0.0195"),
            (6, "w", "0.0195"),
            (7, "w", "3/400"),
            (12, "w", "3/400"),
        ],
    },
    Preset {
        name: "linear",
        title: "piecewise-linear interpolation (2-point)",
        source: "midpoint insertion; the limit is the control polygon itself (γ = 0)",
        a0: &["1", "0"],
        a1: &["1/2", "1/2"],
        more_rules: &[],
        params: &[],
        paper_params: &[],
    },
    Preset {
        name: "bspline3",
        title: "cubic B-spline (Lane–Riesenfeld), natural indexing",
        source: "Lane, Riesenfeld 1980: f_{2i} = (f_i + 6f_{i+1} + f_{i+2})/8, f_{2i+1} = (f_{i+1} + f_{i+2})/2",
        a0: &["1/8", "3/4", "1/8"],
        a1: &["0", "1/2", "1/2"],
        more_rules: &[],
        params: &[],
        paper_params: &[],
    },
    Preset {
        name: "bspline4",
        title: "quartic B-spline (Lane–Riesenfeld)",
        source: "symbol (1+z)^5/16 in natural indexing: a0 = (5, 10, 1)/16, a1 = (1, 10, 5)/16",
        a0: &["5/16", "10/16", "1/16"],
        a1: &["1/16", "10/16", "5/16"],
        more_rules: &[],
        params: &[],
        paper_params: &[],
    },
];

/// The published schemes of arity `m > 2` (ternary, quaternary), in the order they are listed
/// (`docs/ternary-findings.md`, "Published ternary / quaternary schemes"). They are kept apart
/// from [`PRESETS`] (the binary presets, whose list is a contract of the binary tools); every
/// lookup by name ([`preset`], [`all_presets`]) sees both.
pub const MARY_PRESETS: &[Preset] = &[
    Preset {
        name: "ternary2",
        title: "ternary 2-point interpolating (piecewise-linear, m = 3)",
        source: "piecewise-linear interpolation at thirds; the ternary paper's Table 1 row 1 (Khan et al., Mathematics 2020, 8(5), 817; its dual scheme has the same numbers)",
        a0: &["1", "0"],
        a1: &["2/3", "1/3"],
        more_rules: &[&["1/3", "2/3"]],
        params: &[],
        paper_params: &[],
    },
    Preset {
        name: "ternary2-dual",
        title: "ternary 2-point dual approximating (m = 3)",
        source: "symbol (1+z)(1+z+z²)²/6; D_k = 3^-k like ternary2 (source to confirm, docs/ternary-findings.md)",
        a0: &["5/6", "1/6"],
        a1: &["1/2", "1/2"],
        more_rules: &[&["1/6", "5/6"]],
        params: &[],
        paper_params: &[],
    },
    Preset {
        name: "ternary3",
        title: "ternary 3-point interpolating with outer weight a (m = 3)",
        source: "symmetric ternary 3-point interpolating family a_0 = (a, 4/3 − 2a, a − 1/3), a_1 = (0, 1, 0), a_2 = a_0 reversed; the ternary paper's Table 1 row 2 ([30]) at a = 0.2778",
        a0: &["a", "4/3 - 2a", "a - 1/3"],
        a1: &["0", "1", "0"],
        more_rules: &[&["a - 1/3", "4/3 - 2a", "a"]],
        params: &[A_TERNARY3],
        paper_params: &[(1, "a", "0.2778")],
    },
    Preset {
        name: "ternary-bspline3",
        title: "ternary cubic B-spline (member of the Hassan–Dodgson 3-point approximating family, m = 3)",
        source: "Hassan, Dodgson, Ternary and three-point univariate subdivision schemes, 2003 (the cubic B-spline member; the family's parametrisation is not in the stored corpus)",
        a0: &["10/27", "16/27", "1/27"],
        a1: &["4/27", "19/27", "4/27"],
        more_rules: &[&["1/27", "16/27", "10/27"]],
        params: &[],
        paper_params: &[],
    },
    Preset {
        name: "hids4",
        title: "Hassan–Ivrissimtzis–Dodgson–Sabin ternary 4-point interpolating, tension mu (m = 3)",
        source: "Hassan, Ivrissimtzis, Dodgson, Sabin, An interpolating 4-point C² ternary stationary subdivision scheme, CAGD 19 (2002); the ternary paper's Table 1 row 4 ([6]) at mu = 1/12",
        a0: &["0", "1", "0", "0"],
        a1: &[
            "-1/18 - mu/6",
            "13/18 + mu/2",
            "7/18 - mu/2",
            "-1/18 + mu/6",
        ],
        more_rules: &[&[
            "-1/18 + mu/6",
            "7/18 - mu/2",
            "13/18 + mu/2",
            "-1/18 - mu/6",
        ]],
        params: &[MU_HIDS],
        paper_params: &[(1, "mu", "1/12")],
    },
    Preset {
        name: "dfh4-ternary",
        title: "ternary 4-point approximating of the Dyn–Floater–Hormann family (cubic, m = 3)",
        source: "cubic Lagrange weights at 1/6, 1/2, 5/6 (Dyn, Floater, Hormann 2004, the m = 3 member of the family of eq. 30); the ternary paper's Table 1 row 3 ([8])",
        a0: &["-55/1296", "385/432", "77/432", "-35/1296"],
        a1: &["-1/16", "9/16", "9/16", "-1/16"],
        more_rules: &[&["-35/1296", "77/432", "385/432", "-55/1296"]],
        params: &[],
        paper_params: &[],
    },
    Preset {
        name: "lian4-ternary",
        title: "Lian's 3-ary 4-point interpolating (cubic Lagrange, m = 3)",
        source: "Lian, On a-ary subdivision for curve design: I. 4-point and 6-point interpolatory schemes, AAM 2008 (a = 3; equal to hids4 at mu = 1/27; the identity is to confirm)",
        a0: &["0", "1", "0", "0"],
        a1: &["-5/81", "20/27", "10/27", "-4/81"],
        more_rules: &[&["-4/81", "10/27", "20/27", "-5/81"]],
        params: &[],
        paper_params: &[],
    },
    Preset {
        name: "dfh4-quaternary",
        title: "quaternary 4-point approximating of the Dyn–Floater–Hormann family (cubic, m = 4)",
        source: "cubic Lagrange weights at 1/8, 3/8, 5/8, 7/8 (Dyn, Floater, Hormann 2004, the m = 4 member)",
        a0: &["-35/1024", "945/1024", "135/1024", "-21/1024"],
        a1: &["-65/1024", "715/1024", "429/1024", "-55/1024"],
        more_rules: &[
            &["-55/1024", "429/1024", "715/1024", "-65/1024"],
            &["-21/1024", "135/1024", "945/1024", "-35/1024"],
        ],
        params: &[],
        paper_params: &[],
    },
    Preset {
        name: "lian4-quaternary",
        title: "Lian's 4-ary 4-point interpolating (cubic Lagrange, m = 4)",
        source: "cubic Lagrange weights at 0, 1/4, 1/2, 3/4; Lian, AAM 2008 (a = 4; the identity is to confirm)",
        a0: &["0", "1", "0", "0"],
        a1: &["-7/128", "105/128", "35/128", "-5/128"],
        more_rules: &[
            &["-1/16", "9/16", "9/16", "-1/16"],
            &["-5/128", "35/128", "105/128", "-7/128"],
        ],
        params: &[],
        paper_params: &[],
    },
];

/// Every preset: [`PRESETS`] (binary), then [`MARY_PRESETS`] (arity `m > 2`).
///
/// ```
/// use subdepth_core::presets::all_presets;
/// let ternary: Vec<&str> = all_presets().filter(|p| p.arity() == 3).map(|p| p.name).collect();
/// assert!(ternary.contains(&"hids4"));
/// ```
pub fn all_presets() -> impl Iterator<Item = &'static Preset> {
    PRESETS.iter().chain(MARY_PRESETS)
}

/// Looks a preset up by its stable name (binary or of arity `m > 2`).
pub fn preset(name: &str) -> Result<&'static Preset, PresetError> {
    all_presets()
        .find(|p| p.name == name)
        .ok_or_else(|| PresetError::Unknown {
            name: name.to_string(),
            known: all_presets().map(|p| p.name).collect::<Vec<_>>().join(", "),
        })
}

impl Preset {
    /// The arity `m`: 2 plus the number of [`more_rules`](Self::more_rules).
    pub fn arity(&self) -> usize {
        2 + self.more_rules.len()
    }

    /// Every rule's texts, `[a0, a1, a2, …]`.
    pub fn rule_texts(&self) -> Vec<&'static [&'static str]> {
        let mut r = vec![self.a0, self.a1];
        r.extend_from_slice(self.more_rules);
        r
    }

    /// The bindings of this preset's parameters: defaults overridden by `overrides`
    /// (`("w", "3/40")`).
    pub fn bindings<S: AsRef<str>>(&self, overrides: &[(S, S)]) -> Result<Bindings, PresetError> {
        let mut b = Bindings::new();
        for p in self.params {
            b.insert(
                p.name.to_string(),
                parse_value(p.default).expect("preset defaults parse"),
            );
        }
        for (name, value) in overrides {
            let name = name.as_ref();
            if !self.params.iter().any(|p| p.name == name) {
                let hint = if self.params.is_empty() {
                    " (it has none)".to_string()
                } else {
                    format!(
                        " (it has: {})",
                        self.params
                            .iter()
                            .map(|p| p.name)
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                };
                return Err(PresetError::UnknownParam {
                    scheme: self.name,
                    param: name.to_string(),
                    hint,
                });
            }
            let v = parse_value(value.as_ref()).map_err(|source| PresetError::BadValue {
                param: name.to_string(),
                source,
            })?;
            b.insert(name.to_string(), v);
        }
        Ok(b)
    }

    /// The scheme with default parameters overridden by `overrides`.
    ///
    /// ```
    /// use subdepth_core::presets::preset;
    /// let s = preset("dlg4").unwrap().scheme(&[("w", "0.154")]).unwrap();
    /// assert_eq!(s.exact_strings()[1], ["-77/500", "327/500", "327/500", "-77/500"]);
    /// ```
    pub fn scheme<S: AsRef<str>>(&self, overrides: &[(S, S)]) -> Result<Scheme, PresetError> {
        let b = self.bindings(overrides)?;
        Ok(Scheme::parse_rule_texts(
            &self.rule_texts(),
            &b,
            Pad::Refuse,
        )?)
    }

    /// The parameter values the given table of the paper used (docs/PAPER-FINDINGS.md), else defaults.
    pub fn paper_scheme(&self, table: u32) -> Scheme {
        let overrides: Vec<(&str, &str)> = self
            .paper_params
            .iter()
            .filter(|(t, _, _)| *t == table)
            .map(|(_, n, v)| (*n, *v))
            .collect();
        self.scheme(&overrides).expect("paper parameters are valid")
    }
}

/// Parses `name=value` into its two parts.
pub fn parse_param_arg(arg: &str) -> Result<(String, String), PresetError> {
    let (n, v) = arg
        .split_once('=')
        .ok_or_else(|| PresetError::Syntax(arg.to_string()))?;
    Ok((n.trim().to_string(), v.trim().to_string()))
}

impl fmt::Display for Preset {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {} [{}]", self.name, self.title, self.source)
    }
}

/// The exact value of a parameter's default.
pub fn default_value(p: &ParamSpec) -> BigRational {
    parse_value(p.default).expect("preset defaults parse")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every parameter's range parses, is a proper interval, and holds the default and every
    /// value the paper's tables used (so the page's slider reaches them).
    #[test]
    fn ranges_hold_the_default_and_the_papers_values() {
        for p in all_presets() {
            for q in p.params {
                let lo = parse_value(q.range.0).expect("range low parses");
                let hi = parse_value(q.range.1).expect("range high parses");
                assert!(lo < hi, "{}: {:?}", p.name, q.range);
                let inside = |v: &BigRational| &lo <= v && v <= &hi;
                assert!(
                    inside(&default_value(q)),
                    "{}: default {}",
                    p.name,
                    q.default
                );
                for (_, name, value) in p.paper_params.iter().filter(|(_, n, _)| *n == q.name) {
                    let v = parse_value(value).expect("paper value parses");
                    assert!(inside(&v), "{}: {name} = {value}", p.name);
                }
            }
        }
    }
}
