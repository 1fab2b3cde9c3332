//! The names of a scheme's rules (`a0`, `a1`, … `a_{m−1}`), what to do with rules of different
//! lengths, and why a scheme was refused.

use std::borrow::Cow;
use std::fmt;
use std::hash::{Hash, Hasher};

use crate::expr::ExprError;

/// Which rule of eq. (1) (or of its m-ary form `p^{k+1}_{m i + e} = Σ_j a_e[j] p^k_{i+j}`) an
/// entry belongs to: `a_e`.
///
/// The binary rules keep their names [`Rule::Even`] (`a0`) and [`Rule::Odd`] (`a1`); the rules
/// `a2, a3, …` of a scheme of arity `m > 2` are [`Rule::Index`]. Build one from its index with
/// [`Rule::of`]; equality and hashing go by the index, so `Rule::Index(0) == Rule::Even`.
///
/// ```
/// use subdepth_core::Rule;
/// assert_eq!(Rule::of(0), Rule::Even);
/// assert_eq!(Rule::of(2).to_string(), "a2");
/// assert_eq!(Rule::Odd.index(), 1);
/// assert_eq!(Rule::Index(1), Rule::Odd);
/// ```
#[derive(Clone, Copy, Debug)]
pub enum Rule {
    /// `a0`: the rule for the points `f^{k+1}_{m i}` (the even points of a binary scheme).
    Even,
    /// `a1`: the rule for the points `f^{k+1}_{m i + 1}` (the odd points of a binary scheme).
    Odd,
    /// `a_e` for any `e` (used for `e ≥ 2`; [`Rule::of`] gives `Even`/`Odd` for 0 and 1).
    Index(usize),
}

impl Rule {
    /// The rule `a_e`: `Even` for 0, `Odd` for 1, `Index(e)` beyond.
    pub fn of(e: usize) -> Rule {
        match e {
            0 => Rule::Even,
            1 => Rule::Odd,
            _ => Rule::Index(e),
        }
    }

    /// The index `e` of `a_e`.
    pub fn index(self) -> usize {
        match self {
            Rule::Even => 0,
            Rule::Odd => 1,
            Rule::Index(e) => e,
        }
    }

    /// `a0`, `a1`, `a2`, …
    pub fn name(self) -> Cow<'static, str> {
        match self.index() {
            0 => Cow::Borrowed("a0"),
            1 => Cow::Borrowed("a1"),
            e => Cow::Owned(format!("a{e}")),
        }
    }
}

impl PartialEq for Rule {
    fn eq(&self, other: &Rule) -> bool {
        self.index() == other.index()
    }
}

impl Eq for Rule {}

impl Hash for Rule {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.index().hash(state);
    }
}

impl fmt::Display for Rule {
    /// `a0`, `a1`, … as eq. (1) names the rules.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}

/// What [`Scheme::new`](crate::Scheme::new) and
/// [`Scheme::from_rule_vecs`](crate::Scheme::from_rule_vecs) do with rules of different lengths.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Pad {
    /// Refuse them ([`SchemeError::LengthMismatch`], [`SchemeError::RuleLengths`]): eq. (1)
    /// takes every rule of length `t + 1`.
    #[default]
    Refuse,
    /// Extend the shorter rules with zeros at their end.
    Zeros,
}

/// The longest rule accepted (t + 1 ≤ 64).
pub const MAX_RULE_LEN: usize = 64;

/// The largest arity `m` accepted (the walk visits `m^{k0}` classes; see
/// [`crate::constants::max_k0`]).
pub const MAX_ARITY: usize = 32;

/// Why a scheme was refused. Every variant names the rule it is about.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum SchemeError {
    /// An entry that does not parse, with its rule and index (`a1[2]: unknown name 'v' at column 7`).
    #[error("{rule}[{index}]: {source}")]
    Entry {
        /// The rule.
        rule: Rule,
        /// 0-based index of the entry in its rule.
        index: usize,
        /// What was wrong with it.
        source: ExprError,
    },
    /// A rule with no entries.
    #[error("{rule} is empty: a rule needs at least one coefficient")]
    EmptyRule {
        /// The rule.
        rule: Rule,
    },
    /// The two rules of a binary scheme have different lengths and padding was not asked for.
    #[error(
        "a0 has {len0} entries and a1 has {len1}: eq. (1) takes both of length t+1 (pad the shorter with zeros to accept this)"
    )]
    LengthMismatch {
        /// Length of `a0`.
        len0: usize,
        /// Length of `a1`.
        len1: usize,
    },
    /// Two rules of a scheme of arity `m > 2` have different lengths and padding was not asked
    /// for (`first` is `a0`, `rule` the first rule whose length differs from it).
    #[error(
        "{first} has {first_len} entries and {rule} has {len}: eq. (1) takes every rule of length t+1 (pad the shorter with zeros to accept this)"
    )]
    RuleLengths {
        /// The rule compared against (`a0`).
        first: Rule,
        /// Its length.
        first_len: usize,
        /// The rule whose length differs.
        rule: Rule,
        /// Its length.
        len: usize,
    },
    /// Fewer than two rules: a scheme of arity `m` has `m ≥ 2` rules.
    #[error(
        "{0} rule(s) given: a scheme needs at least 2 rules (a0; a1; …), one per residue mod m"
    )]
    TooFewRules(usize),
    /// More rules than [`MAX_ARITY`].
    #[error("{0} rules given: arity at most {MAX_ARITY} is supported")]
    TooManyRules(usize),
    /// Eq. (2) fails: a rule does not sum to 1.
    #[error("{rule} sums to {sum}, but eq. (2) requires each rule to sum to 1")]
    BadSum {
        /// The rule.
        rule: Rule,
        /// Its exact sum.
        sum: String,
    },
    /// A parameter value given to [`Scheme::from_rules_with`](crate::Scheme::from_rules_with)
    /// that does not parse.
    #[error("parameter {name}: {source}")]
    Param {
        /// The parameter's name.
        name: String,
        /// What was wrong with its value.
        source: ExprError,
    },
    /// More coefficients than [`MAX_RULE_LEN`].
    #[error("{rule} has {len} entries; at most {MAX_RULE_LEN} are supported")]
    TooLong {
        /// The rule.
        rule: Rule,
        /// Its length.
        len: usize,
    },
}
