//! A subdivision scheme as its rules: `a0`, `a1` for a binary scheme (eq. 1), `a0 … a_{m−1}`
//! for arity `m ≥ 2` (`p^{k+1}_{m i + e} = Σ_j a_e[j] p^k_{i+j}`), checked against eq. (2).

use std::fmt;

mod rule;
pub use rule::{MAX_ARITY, MAX_RULE_LEN, Pad, Rule, SchemeError};

use num_rational::BigRational;
use num_traits::{One, Zero};

use crate::expr::{Bindings, format_exact, parse_expr, parse_value, split_list};
use crate::presets::{PresetError, preset};

/// A subdivision scheme of arity `m ≥ 2`: eq. (1) for `m = 2`,
/// `f^{k+1}_{2i+e} = Σ_{j=0}^{t} a_{e,j} f^k_{i+j}` for `e = 0, 1`, and in general
/// `f^{k+1}_{m i + e} = Σ_{j=0}^{t} a_e[j] f^k_{i+j}` for `e = 0 … m−1`.
///
/// Every rule has length `t + 1` and sums to 1 (eq. 2, for every rule); [`Scheme::new`]
/// (binary) and [`Scheme::from_rule_vecs`] (any arity) check them.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Scheme {
    rules: Vec<Vec<BigRational>>,
}

impl Scheme {
    /// Eq. (1)-(2): a binary scheme from two exact rules of equal length, each summing to 1.
    ///
    /// With `pad`, the shorter rule is extended with zeros at its end.
    ///
    /// ```
    /// use subdepth_core::{BigRational, Pad, Scheme};
    /// let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
    /// let chaikin = Scheme::new(vec![q(3, 4), q(1, 4)], vec![q(1, 4), q(3, 4)], Pad::Refuse).unwrap();
    /// assert_eq!(chaikin.t(), 1);
    /// let bad = Scheme::new(vec![q(1, 2)], vec![q(1, 1)], Pad::Refuse).unwrap_err();
    /// assert_eq!(bad.to_string(), "a0 sums to 1/2, but eq. (2) requires each rule to sum to 1");
    /// ```
    pub fn new(a0: Vec<BigRational>, a1: Vec<BigRational>, pad: Pad) -> Result<Self, SchemeError> {
        Scheme::from_rule_vecs(vec![a0, a1], pad)
    }

    /// Eq. (1)-(2) for arity `m = rules.len() ≥ 2`: the rules `a_0 … a_{m−1}` of
    /// `f^{k+1}_{m i + e} = Σ_j a_e[j] f^k_{i+j}`, each of length `t + 1` (or padded with zeros
    /// at the end with [`Pad::Zeros`]) and each summing to 1. Every error names the rule.
    ///
    /// ```
    /// use subdepth_core::{BigRational, Pad, Scheme};
    /// let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
    /// // The ternary 2-point interpolating scheme.
    /// let t2 = Scheme::from_rule_vecs(
    ///     vec![vec![q(1, 1), q(0, 1)], vec![q(2, 3), q(1, 3)], vec![q(1, 3), q(2, 3)]], Pad::Refuse,
    /// ).unwrap();
    /// assert_eq!(t2.arity(), 3);
    /// let bad = Scheme::from_rule_vecs(
    ///     vec![vec![q(1, 1)], vec![q(1, 1)], vec![q(2, 3)]], Pad::Refuse).unwrap_err();
    /// assert_eq!(bad.to_string(), "a2 sums to 2/3, but eq. (2) requires each rule to sum to 1");
    /// let one = Scheme::from_rule_vecs(vec![vec![q(1, 1)]], Pad::Refuse).unwrap_err();
    /// assert!(one.to_string().starts_with("1 rule(s) given"));
    /// ```
    pub fn from_rule_vecs(mut rules: Vec<Vec<BigRational>>, pad: Pad) -> Result<Self, SchemeError> {
        if rules.len() < 2 {
            return Err(SchemeError::TooFewRules(rules.len()));
        }
        if rules.len() > MAX_ARITY {
            return Err(SchemeError::TooManyRules(rules.len()));
        }
        for (e, r) in rules.iter().enumerate() {
            let rule = Rule::of(e);
            if r.is_empty() {
                return Err(SchemeError::EmptyRule { rule });
            }
            if r.len() > MAX_RULE_LEN {
                return Err(SchemeError::TooLong { rule, len: r.len() });
            }
        }
        let n = rules.iter().map(Vec::len).max().expect("two rules");
        if let Some(e) = rules.iter().position(|r| r.len() != rules[0].len()) {
            if pad == Pad::Refuse {
                return Err(if rules.len() == 2 {
                    SchemeError::LengthMismatch {
                        len0: rules[0].len(),
                        len1: rules[1].len(),
                    }
                } else {
                    SchemeError::RuleLengths {
                        first: Rule::Even,
                        first_len: rules[0].len(),
                        rule: Rule::of(e),
                        len: rules[e].len(),
                    }
                });
            }
            for r in &mut rules {
                r.resize(n, BigRational::zero());
            }
        }
        for (e, r) in rules.iter().enumerate() {
            let sum: BigRational = r.iter().sum();
            if !sum.is_one() {
                return Err(SchemeError::BadSum {
                    rule: Rule::of(e),
                    sum: format_exact(&sum),
                });
            }
        }
        Ok(Scheme { rules })
    }

    /// Parses both rules from entry texts, with names bound by `params`.
    ///
    /// ```
    /// use subdepth_core::{Pad, Scheme, expr::Bindings};
    /// let err = Scheme::parse(&["0", "1", "0", "0"], &["-w", "1/2+w", "1/2 + v", "-w"],
    ///                         &Bindings::new(), Pad::Refuse).unwrap_err();
    /// assert_eq!(err.to_string(), "a1[0]: unknown name 'w' at column 2");
    /// ```
    pub fn parse<S: AsRef<str>>(
        a0: &[S],
        a1: &[S],
        params: &Bindings,
        pad: Pad,
    ) -> Result<Self, SchemeError> {
        let r0 = parse_rule(Rule::Even, a0, params)?;
        let r1 = parse_rule(Rule::Odd, a1, params)?;
        Scheme::new(r0, r1, pad)
    }

    /// Parses `m` rules from entry texts (`rules[e][j]` is the text of `a_e[j]`), with names
    /// bound by `params`; the m-ary [`Scheme::parse`].
    ///
    /// ```
    /// use subdepth_core::{Pad, Scheme, expr::Bindings};
    /// let rules = [vec!["1", "0"], vec!["2/3", "1/3"], vec!["1/3", "v"]];
    /// let err = Scheme::parse_rule_texts(&rules, &Bindings::new(), Pad::Refuse).unwrap_err();
    /// assert_eq!(err.to_string(), "a2[1]: unknown name 'v' at column 1");
    /// ```
    pub fn parse_rule_texts<S: AsRef<str>, R: AsRef<[S]>>(
        rules: &[R],
        params: &Bindings,
        pad: Pad,
    ) -> Result<Self, SchemeError> {
        let parsed = rules
            .iter()
            .enumerate()
            .map(|(e, texts)| parse_rule(Rule::of(e), texts.as_ref(), params))
            .collect::<Result<Vec<_>, _>>()?;
        Scheme::from_rule_vecs(parsed, pad)
    }

    /// Parses `m` rules written as one text, `"a0; a1; a2"`: semicolons between rules, commas
    /// between the entries of a rule ([`split_rules`]); names bound by `params`.
    ///
    /// ```
    /// use subdepth_core::{Pad, Scheme, expr::Bindings};
    /// let b = Bindings::new();
    /// let t2 = Scheme::parse_rules("1, 0; 2/3, 1/3; 1/3, 2/3", &b, Pad::Refuse).unwrap();
    /// assert_eq!(t2.to_string(), "a0 = (1, 0); a1 = (2/3, 1/3); a2 = (1/3, 2/3)");
    /// let err = Scheme::parse_rules("1, 0; 2/3, 1/3; 1/3, 2 v", &b, Pad::Refuse).unwrap_err();
    /// assert_eq!(err.to_string(), "a2[1]: unknown name 'v' at column 4");
    /// let err = Scheme::parse_rules("1, 0; ; 1/3, 2/3", &b, Pad::Refuse).unwrap_err();
    /// assert_eq!(err.to_string(), "a1 is empty: a rule needs at least one coefficient");
    /// let err = Scheme::parse_rules("1, 0; 1/2, 1/2; 1/3, 1/3, 1/3", &b, Pad::Refuse).unwrap_err();
    /// assert!(err.to_string().starts_with("a0 has 2 entries and a2 has 3"));
    /// ```
    pub fn parse_rules(text: &str, params: &Bindings, pad: Pad) -> Result<Self, SchemeError> {
        Scheme::parse_rule_texts(&split_rules(text), params, pad)
    }

    /// Parses both rules from comma-separated lists (`"3/4, 1/4"`).
    pub fn parse_lists(
        a0: &str,
        a1: &str,
        params: &Bindings,
        pad: Pad,
    ) -> Result<Self, SchemeError> {
        Scheme::parse(&split_list(a0), &split_list(a1), params, pad)
    }

    /// The arity `m`: the number of rules (2 for eq. 1).
    pub fn arity(&self) -> usize {
        self.rules.len()
    }
    /// The rules `a_0 … a_{m−1}`.
    pub fn rules(&self) -> &[Vec<BigRational>] {
        &self.rules
    }
    /// The rule `a0` of eq. (1).
    pub fn a0(&self) -> &[BigRational] {
        &self.rules[0]
    }
    /// The rule `a1` of eq. (1).
    pub fn a1(&self) -> &[BigRational] {
        &self.rules[1]
    }
    /// The rule `a_e` for `e = 0 … m−1`.
    ///
    /// # Panics
    ///
    /// If `e ≥ m` ([`arity`](Self::arity)).
    pub fn rule(&self, e: usize) -> &[BigRational] {
        match self.rules.get(e) {
            Some(r) => r,
            None => panic!(
                "Scheme::rule({e}): a scheme of arity {} has the rules a0..a{}",
                self.arity(),
                self.arity() - 1
            ),
        }
    }
    /// `t` of eq. (1): each rule has `t + 1` coefficients.
    pub fn t(&self) -> usize {
        self.rules[0].len() - 1
    }
    /// The first two rules as exact strings, `[a0, a1]` (all of a binary scheme; for `m > 2`
    /// see [`exact_rule_strings`](Self::exact_rule_strings)).
    pub fn exact_strings(&self) -> [Vec<String>; 2] {
        [
            self.rules[0].iter().map(format_exact).collect(),
            self.rules[1].iter().map(format_exact).collect(),
        ]
    }
    /// Every rule as exact strings, `[a0, a1, …, a_{m−1}]`.
    pub fn exact_rule_strings(&self) -> Vec<Vec<String>> {
        self.rules
            .iter()
            .map(|r| r.iter().map(format_exact).collect())
            .collect()
    }

    /// A preset by its stable name (`subdepth schemes` lists them), with its default parameters.
    ///
    /// ```
    /// use subdepth_core::Scheme;
    /// let chaikin = Scheme::preset("chaikin").unwrap(); // eq. (28)
    /// assert_eq!(chaikin.to_string(), "a0 = (3/4, 1/4); a1 = (1/4, 3/4)");
    /// assert!(Scheme::preset("nope").unwrap_err().to_string().contains("chaikin"));
    /// ```
    pub fn preset(name: &str) -> Result<Scheme, PresetError> {
        Scheme::preset_with(name, &[])
    }

    /// A preset with some parameters set (`[("w", "3/40")]`); the others keep their defaults.
    ///
    /// ```
    /// use subdepth_core::Scheme;
    /// let dlg4 = Scheme::preset_with("dlg4", &[("w", "3/40")]).unwrap(); // eq. (31)
    /// assert_eq!(dlg4.exact_strings()[1], ["-3/40", "23/40", "23/40", "-3/40"]);
    /// ```
    pub fn preset_with(name: &str, params: &[(&str, &str)]) -> Result<Scheme, PresetError> {
        preset(name)?.scheme(params)
    }

    /// Eq. (1)-(2) from two comma-separated rules of exact expressions (`"3/4, 1/4"`), of
    /// equal length and without parameters.
    ///
    /// ```
    /// use subdepth_core::Scheme;
    /// let s = Scheme::from_rules("3/4, 1/4", "1/4, 3/4").unwrap();
    /// assert_eq!(s, Scheme::preset("chaikin").unwrap());
    /// let err = Scheme::from_rules("1/2, 1/2", "1/4, 3/4 + v").unwrap_err();
    /// assert_eq!(err.to_string(), "a1[1]: unknown name 'v' at column 8");
    /// ```
    pub fn from_rules(a0: &str, a1: &str) -> Result<Scheme, SchemeError> {
        Scheme::from_rules_with(a0, a1, &[], Pad::Refuse)
    }

    /// Like [`Scheme::from_rules`], with named parameters (`[("w", "1/16")]`) the entries may
    /// use, and a choice of what to do with rules of different lengths.
    ///
    /// ```
    /// use subdepth_core::{Pad, Scheme};
    /// let dlg4 = Scheme::from_rules_with(
    ///     "0, 1, 0, 0", "-w, 1/2 + w, 1/2 + w, -w", &[("w", "1/16")], Pad::Refuse).unwrap();
    /// assert_eq!(dlg4.t(), 3);
    /// let padded = Scheme::from_rules_with("1", "1/2, 1/2", &[], Pad::Zeros).unwrap();
    /// assert_eq!(padded.exact_strings()[0], ["1", "0"]);
    /// ```
    pub fn from_rules_with(
        a0: &str,
        a1: &str,
        params: &[(&str, &str)],
        pad: Pad,
    ) -> Result<Scheme, SchemeError> {
        let mut bindings = Bindings::new();
        for (name, value) in params {
            let v = parse_value(value).map_err(|source| SchemeError::Param {
                name: (*name).to_string(),
                source,
            })?;
            bindings.insert((*name).to_string(), v);
        }
        Scheme::parse_lists(a0, a1, &bindings, pad)
    }
}

/// The entries of one rule parsed from their texts, errors naming the rule and the entry.
fn parse_rule<S: AsRef<str>>(
    rule: Rule,
    texts: &[S],
    params: &Bindings,
) -> Result<Vec<BigRational>, SchemeError> {
    texts
        .iter()
        .enumerate()
        .map(|(index, t)| {
            parse_expr(t.as_ref(), params).map_err(|source| SchemeError::Entry {
                rule,
                index,
                source,
            })
        })
        .collect()
}

/// Splits `"a0; a1; a2"` into the entry texts of each rule: `;` between rules, `,` between
/// entries ([`split_list`]: commas inside parentheses do not split). A rule of blank text has
/// no entries (so that [`Scheme::parse_rules`] reports it as empty, naming it).
///
/// ```
/// use subdepth_core::scheme::split_rules;
/// assert_eq!(split_rules("1, 0; 2/3, 1/3"), [vec!["1", " 0"], vec![" 2/3", " 1/3"]]);
/// assert_eq!(split_rules("1; ;2"), [vec!["1"], vec![], vec!["2"]]);
/// ```
pub fn split_rules(text: &str) -> Vec<Vec<String>> {
    text.split(';')
        .map(|r| {
            if r.trim().is_empty() {
                Vec::new()
            } else {
                split_list(r)
            }
        })
        .collect()
}

impl fmt::Display for Scheme {
    /// The rules of eq. (1), exactly: `a0 = (3/4, 1/4); a1 = (1/4, 3/4)` (and `; a2 = (…)` …
    /// for arity `m > 2`).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (e, r) in self.exact_rule_strings().iter().enumerate() {
            if e > 0 {
                f.write_str("; ")?;
            }
            write!(f, "a{e} = ({})", r.join(", "))?;
        }
        Ok(())
    }
}

/// Serialises as `{"a0": ["3/4", "1/4"], "a1": ["1/4", "3/4"]}` (exact strings, the CLI's
/// shape), with `"a2"`, … for arity `m > 2`.
#[cfg(feature = "serde")]
impl serde::Serialize for Scheme {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let rules = self.exact_rule_strings();
        let mut st = serializer.serialize_map(Some(rules.len()))?;
        for (e, r) in rules.iter().enumerate() {
            st.serialize_entry(&format!("a{e}"), r)?;
        }
        st.end()
    }
}
