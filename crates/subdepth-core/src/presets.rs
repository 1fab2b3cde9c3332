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
    /// (found by docs/PAPER-FINDINGS.md): `(table, name, value)`.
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

/// Every preset, in the order they are listed.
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

/// Looks a preset up by its stable name.
pub fn preset(name: &str) -> Result<&'static Preset, PresetError> {
    PRESETS
        .iter()
        .find(|p| p.name == name)
        .ok_or_else(|| PresetError::Unknown {
            name: name.to_string(),
            known: PRESETS
                .iter()
                .map(|p| p.name)
                .collect::<Vec<_>>()
                .join(", "),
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
        for p in PRESETS {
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
