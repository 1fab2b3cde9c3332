//! A binary subdivision scheme as two rules `a0`, `a1` (eq. 1), checked against eq. (2).

use num_rational::BigRational;
use num_traits::{One, Zero};

use crate::expr::{Bindings, ExprError, format_exact, parse_expr, split_list};

/// Which of the two rules of eq. (1) an entry belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rule {
    /// `a0`: the rule for the even points `f^{k+1}_{2i}`.
    Even,
    /// `a1`: the rule for the odd points `f^{k+1}_{2i+1}`.
    Odd,
}

impl Rule {
    /// `a0` or `a1`.
    pub fn name(self) -> &'static str {
        match self {
            Rule::Even => "a0",
            Rule::Odd => "a1",
        }
    }
}

/// Why a scheme was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum SchemeError {
    /// An entry that does not parse, with its rule and index (`a1[2]: unknown name 'v' at column 7`).
    #[error("{rule}[{index}]: {source}")]
    Entry {
        /// `a0` or `a1`.
        rule: &'static str,
        /// 0-based index of the entry in its rule.
        index: usize,
        /// What was wrong with it.
        source: ExprError,
    },
    /// A rule with no entries.
    #[error("{rule} is empty: a rule needs at least one coefficient")]
    EmptyRule {
        /// `a0` or `a1`.
        rule: &'static str,
    },
    /// The two rules have different lengths and padding was not asked for.
    #[error(
        "a0 has {len0} entries and a1 has {len1}: eq. (1) takes both of length t+1 (pad the shorter with zeros to accept this)"
    )]
    LengthMismatch {
        /// Length of `a0`.
        len0: usize,
        /// Length of `a1`.
        len1: usize,
    },
    /// Eq. (2) fails: a rule does not sum to 1.
    #[error("{rule} sums to {sum}, but eq. (2) requires each rule to sum to 1")]
    BadSum {
        /// `a0` or `a1`.
        rule: &'static str,
        /// Its exact sum.
        sum: String,
    },
    /// More coefficients than [`MAX_RULE_LEN`].
    #[error("{rule} has {len} entries; at most {MAX_RULE_LEN} are supported")]
    TooLong {
        /// `a0` or `a1`.
        rule: &'static str,
        /// Its length.
        len: usize,
    },
}

/// The longest rule accepted (t + 1 ≤ 64).
pub const MAX_RULE_LEN: usize = 64;

/// A binary scheme (eq. 1): `f^{k+1}_{2i+e} = Σ_{m=0}^{t} a_{e,m} f^k_{i+m}` for `e = 0, 1`.
///
/// Both rules have length `t + 1` and sum to 1 (eq. 2); [`Scheme::new`] checks both.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Scheme {
    a0: Vec<BigRational>,
    a1: Vec<BigRational>,
}

impl Scheme {
    /// Eq. (1)-(2): a scheme from two exact rules of equal length, each summing to 1.
    ///
    /// With `pad`, the shorter rule is extended with zeros at its end.
    ///
    /// ```
    /// use subdepth_core::Scheme;
    /// use num_rational::BigRational;
    /// let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
    /// let chaikin = Scheme::new(vec![q(3, 4), q(1, 4)], vec![q(1, 4), q(3, 4)], false).unwrap();
    /// assert_eq!(chaikin.t(), 1);
    /// let bad = Scheme::new(vec![q(1, 2)], vec![q(1, 1)], false).unwrap_err();
    /// assert_eq!(bad.to_string(), "a0 sums to 1/2, but eq. (2) requires each rule to sum to 1");
    /// ```
    pub fn new(
        mut a0: Vec<BigRational>,
        mut a1: Vec<BigRational>,
        pad: bool,
    ) -> Result<Self, SchemeError> {
        for (rule, r) in [(Rule::Even, &a0), (Rule::Odd, &a1)] {
            if r.is_empty() {
                return Err(SchemeError::EmptyRule { rule: rule.name() });
            }
            if r.len() > MAX_RULE_LEN {
                return Err(SchemeError::TooLong {
                    rule: rule.name(),
                    len: r.len(),
                });
            }
        }
        if a0.len() != a1.len() {
            if !pad {
                return Err(SchemeError::LengthMismatch {
                    len0: a0.len(),
                    len1: a1.len(),
                });
            }
            let n = a0.len().max(a1.len());
            a0.resize(n, BigRational::zero());
            a1.resize(n, BigRational::zero());
        }
        for (rule, r) in [(Rule::Even, &a0), (Rule::Odd, &a1)] {
            let sum: BigRational = r.iter().sum();
            if !sum.is_one() {
                return Err(SchemeError::BadSum {
                    rule: rule.name(),
                    sum: format_exact(&sum),
                });
            }
        }
        Ok(Scheme { a0, a1 })
    }

    /// Parses both rules from entry texts, with names bound by `params`.
    ///
    /// ```
    /// use subdepth_core::{Scheme, expr::Bindings};
    /// let err = Scheme::parse(&["0", "1", "0", "0"], &["-w", "1/2+w", "1/2 + v", "-w"],
    ///                         &Bindings::new(), false).unwrap_err();
    /// assert_eq!(err.to_string(), "a1[0]: unknown name 'w' at column 2");
    /// ```
    pub fn parse<S: AsRef<str>>(
        a0: &[S],
        a1: &[S],
        params: &Bindings,
        pad: bool,
    ) -> Result<Self, SchemeError> {
        let parse_rule = |rule: Rule, texts: &[S]| -> Result<Vec<BigRational>, SchemeError> {
            texts
                .iter()
                .enumerate()
                .map(|(index, t)| {
                    parse_expr(t.as_ref(), params).map_err(|source| SchemeError::Entry {
                        rule: rule.name(),
                        index,
                        source,
                    })
                })
                .collect()
        };
        let r0 = parse_rule(Rule::Even, a0)?;
        let r1 = parse_rule(Rule::Odd, a1)?;
        Scheme::new(r0, r1, pad)
    }

    /// Parses both rules from comma-separated lists (`"3/4, 1/4"`).
    pub fn parse_lists(
        a0: &str,
        a1: &str,
        params: &Bindings,
        pad: bool,
    ) -> Result<Self, SchemeError> {
        Scheme::parse(&split_list(a0), &split_list(a1), params, pad)
    }

    /// The rule `a0` of eq. (1).
    pub fn a0(&self) -> &[BigRational] {
        &self.a0
    }
    /// The rule `a1` of eq. (1).
    pub fn a1(&self) -> &[BigRational] {
        &self.a1
    }
    /// The rule `a_e` for `e = 0, 1`.
    pub fn rule(&self, e: usize) -> &[BigRational] {
        if e == 0 { &self.a0 } else { &self.a1 }
    }
    /// `t` of eq. (1): each rule has `t + 1` coefficients.
    pub fn t(&self) -> usize {
        self.a0.len() - 1
    }
    /// The rules as exact strings, `[a0, a1]`.
    pub fn exact_strings(&self) -> [Vec<String>; 2] {
        [
            self.a0.iter().map(format_exact).collect(),
            self.a1.iter().map(format_exact).collect(),
        ]
    }
}
