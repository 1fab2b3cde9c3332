//! The difference rules (eq. 3, for every arity) and the interleaved masks of eq. (4) and
//! eq. (7).
//!
//! With `Δf^k_i = f^k_{i+1} − f^k_i`, the rules of a scheme of arity `m` (eq. 1 for `m = 2`)
//! give exactly `Δf^{k+1}_{m i + e} = Σ_{j=0}^{t} b_e[j] Δf^k_{i+j}` (`e = 0 … m−1`). As a
//! subdivision operator `(S u)_n = Σ_i d_{n − m i} u_i` this is the *reversed* interleaving of
//! eq. (7), `d_{m (t − j) + e} = b_e[j]`, up to a shift by a multiple of `m`, which permutes
//! residue classes and so changes no norm. The eq. (4) interleaving (as written,
//! `d_{m j + e} = b_e[j]`) is what the papers' tables were computed with (the binary Table 1,
//! the ternary paper's Table 1); it is the true operator only for `k0 = 1` or for schemes
//! symmetric in the right way (`docs/ternary-findings.md`).
//!
//! The same difference mask is the scheme's symbol divided exactly by `1 + z + … + z^{m−1}`
//! ([`difference_by_division`]): `Δ(S p)` has the symbol `z^{m−1} ã(z) / (1 + … + z^{m−1})`.
//! The crate builds the mask from the rules (eq. 3) and checks the division against it (tests).

use num_rational::BigRational;
use num_traits::{One, Zero};

use crate::expr::format_exact;
use crate::scheme::{Rule, Scheme};

/// Eq. (3) for arity `m` (`m = 2`: eq. 3 itself): the rules `b_0 … b_{m−1}` of the difference
/// scheme, `Δf^{k+1}_{m i + e} = Σ_j b_e[j] Δf^k_{i+j}`, each of length `t + 1`:
/// `b_e[j] = Σ_{l≤j} (a_e[l] − a_{e+1}[l])` for `e < m − 1` and
/// `b_{m−1}[j] = Σ_{l≤j} (a_{m−1}[l] − a_0[l − 1])` (because `Δf_{m i + m − 1}` reaches
/// `f_{m (i+1)}`, the next block's rule 0).
///
/// For `m = 2` this is eq. (3)'s `b_{0,j} = Σ_{l≤j} (a_{0,l} − a_{1,l})`,
/// `b_{1,j} = a_{0,j} − b_{0,j}`.
///
/// ```
/// use subdepth_core::{Scheme, difference::difference_rule_vecs};
/// let t2 = Scheme::parse_rules("1, 0; 2/3, 1/3; 1/3, 2/3", &Default::default(),
///                              Default::default()).unwrap();
/// let b = difference_rule_vecs(&t2);
/// let s = |r: &Vec<_>| r.iter().map(|x: &subdepth_core::BigRational| x.to_string()).collect::<Vec<_>>();
/// assert_eq!([s(&b[0]), s(&b[1]), s(&b[2])], [["1/3", "0"], ["1/3", "0"], ["1/3", "0"]]);
/// ```
pub fn difference_rule_vecs(s: &Scheme) -> Vec<Vec<BigRational>> {
    let m = s.arity();
    let a = s.rules();
    (0..m)
        .map(|e| {
            let mut acc = BigRational::zero();
            (0..=s.t())
                .map(|j| {
                    if e + 1 < m {
                        acc += &a[e][j] - &a[e + 1][j];
                    } else {
                        acc += &a[m - 1][j];
                        if j > 0 {
                            acc -= &a[0][j - 1];
                        }
                    }
                    acc.clone()
                })
                .collect()
        })
        .collect()
}

/// Eq. (3): `[b0, b1]`, the first two difference rules (all of them for a binary scheme:
/// `b_{0,m} = Σ_{l=0}^{m} (a_{0,l} − a_{1,l})`, `b_{1,m} = a_{0,m} − b_{0,m}`). For arity
/// `m > 2` see [`difference_rule_vecs`].
///
/// Each has length `t + 1` (`b_{0,t} = 0` by eq. 2).
///
/// ```
/// use subdepth_core::{presets::preset, difference::difference_rules};
/// let [b0, b1] = difference_rules(&preset("chaikin").unwrap().scheme::<&str>(&[]).unwrap());
/// assert_eq!(b0.iter().map(|x| x.to_string()).collect::<Vec<_>>(), ["1/2", "0"]);
/// assert_eq!(b1.iter().map(|x| x.to_string()).collect::<Vec<_>>(), ["1/4", "1/4"]);
/// ```
pub fn difference_rules(s: &Scheme) -> [Vec<BigRational>; 2] {
    let mut b = difference_rule_vecs(s).into_iter();
    let b0 = b.next().expect("at least two rules");
    let b1 = b.next().expect("at least two rules");
    [b0, b1]
}

/// Interleaves two rules as in eq. (4): `(r0_0, r1_0, r0_1, r1_1, …)`.
pub fn interleave(r0: &[BigRational], r1: &[BigRational]) -> Vec<BigRational> {
    r0.iter()
        .zip(r1)
        .flat_map(|(x, y)| [x.clone(), y.clone()])
        .collect()
}

/// Interleaves two rules reversed, as in eq. (7): `(r0_t, r1_t, r0_{t−1}, r1_{t−1}, …)`.
pub fn interleave_reversed(r0: &[BigRational], r1: &[BigRational]) -> Vec<BigRational> {
    r0.iter()
        .rev()
        .zip(r1.iter().rev())
        .flat_map(|(x, y)| [x.clone(), y.clone()])
        .collect()
}

/// Eq. (4) for arity `m`: `m` rules of equal length interleaved as written,
/// `c_{m j + e} = r_e[j]` (for two rules, [`interleave`]).
///
/// ```
/// use subdepth_core::{BigRational, difference::interleave_rules};
/// let q = |n: i64| BigRational::from_integer(n.into());
/// let c = interleave_rules(&[vec![q(1), q(2)], vec![q(3), q(4)], vec![q(5), q(6)]]);
/// assert_eq!(c, [q(1), q(3), q(5), q(2), q(4), q(6)]);
/// ```
pub fn interleave_rules(rules: &[Vec<BigRational>]) -> Vec<BigRational> {
    let len = rules.first().map_or(0, Vec::len);
    (0..len)
        .flat_map(|j| rules.iter().map(move |r| r[j].clone()))
        .collect()
}

/// Eq. (7) for arity `m`: `m` rules of equal length interleaved reversed,
/// `c_{m (t − j) + e} = r_e[j]` (for two rules, [`interleave_reversed`]).
///
/// ```
/// use subdepth_core::{BigRational, difference::interleave_rules_reversed};
/// let q = |n: i64| BigRational::from_integer(n.into());
/// let c = interleave_rules_reversed(&[vec![q(1), q(2)], vec![q(3), q(4)], vec![q(5), q(6)]]);
/// assert_eq!(c, [q(2), q(4), q(6), q(1), q(3), q(5)]);
/// ```
pub fn interleave_rules_reversed(rules: &[Vec<BigRational>]) -> Vec<BigRational> {
    let len = rules.first().map_or(0, Vec::len);
    (0..len)
        .rev()
        .flat_map(|j| rules.iter().map(move |r| r[j].clone()))
        .collect()
}

/// Eq. (4): the curve mask `d_{2m} = b_{0,m}`, `d_{2m+1} = b_{1,m}` (paper mode, Table 1); for
/// arity `m` the as-written interleaving `d_{m j + e} = b_e[j]` (paper mode, the ternary
/// paper's Table 1).
pub fn eq4_mask(s: &Scheme) -> Vec<BigRational> {
    interleave_rules(&difference_rule_vecs(s))
}

/// Eq. (7): the mask `f_{2r} = a_{0,t−r}`, `f_{2r+1} = a_{1,t−r}` of the scheme itself; for
/// arity `m`, `f_{m (t − j) + e} = a_e[j]`: the scheme's symbol `ã(z)`.
///
/// It is the mask of rule (1) as an operator `(S u)_n = Σ_i f_{n − m i} u_i` (up to a shift by
/// a multiple of `m`).
pub fn eq7_f_mask(s: &Scheme) -> Vec<BigRational> {
    interleave_rules_reversed(s.rules())
}

/// Eq. (7): the mask `d_{2s} = b_{0,t−s}`, `d_{2s+1} = b_{1,t−s}`: the true difference
/// operator; for arity `m`, `d_{m (t − j) + e} = b_e[j]` (equal to
/// [`difference_by_division`] of the rules, tested).
pub fn eq7_d_mask(s: &Scheme) -> Vec<BigRational> {
    interleave_rules_reversed(&difference_rule_vecs(s))
}

/// Why the difference mask could not be divided out ([`difference_by_division`]).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum DivisionError {
    /// Eq. (2) fails for a rule, so the symbol does not vanish at the m-th roots of unity `≠ 1`
    /// (reported first, by name, whenever it is the cause).
    #[error(
        "{rule} sums to {sum}, not 1 (eq. 2): the symbol is not divisible by 1 + z + … + z^(m−1)"
    )]
    RuleSum {
        /// The rule.
        rule: Rule,
        /// Its exact sum.
        sum: String,
    },
    /// A polynomial that `1 + z + … + z^{m−1}` does not divide: the remainder's coefficients.
    #[error("not divisible by 1 + z + … + z^({m_minus_1}): remainder ({remainder})")]
    NotDivisible {
        /// `m − 1`.
        m_minus_1: usize,
        /// The remainder (degree below `m − 1`), exact strings joined by `, `.
        remainder: String,
    },
    /// Fewer than two rules, or rules of different lengths.
    #[error("the rules must be at least two, of one length")]
    Shape,
}

/// Exact long division of `p(z) = Σ p_i z^i` by `1 + z + … + z^{m−1}`, `m ≥ 2`: the quotient,
/// or the non-zero remainder as an error.
///
/// ```
/// use subdepth_core::{BigRational, difference::divide_by_cyclotomic_sum};
/// let q = |n: i64| BigRational::from_integer(n.into());
/// // (1 + z + z²)(2 − z) = 2 + z + z² − z³
/// assert_eq!(divide_by_cyclotomic_sum(&[q(2), q(1), q(1), q(-1)], 3).unwrap(), [q(2), q(-1)]);
/// assert!(divide_by_cyclotomic_sum(&[q(1), q(1)], 3).is_err());
/// ```
pub fn divide_by_cyclotomic_sum(
    p: &[BigRational],
    m: usize,
) -> Result<Vec<BigRational>, DivisionError> {
    if m < 2 {
        return Err(DivisionError::Shape);
    }
    let mut r: Vec<BigRational> = p.to_vec();
    if r.len() < m {
        r.resize(m, BigRational::zero());
    }
    let qlen = r.len() - (m - 1);
    let mut quotient = vec![BigRational::zero(); qlen];
    for i in (0..qlen).rev() {
        let c = r[i + m - 1].clone();
        if c.is_zero() {
            continue;
        }
        for x in &mut r[i..i + m] {
            *x -= &c;
        }
        quotient[i] = c;
    }
    let remainder = &r[..m - 1];
    if remainder.iter().any(|x| !x.is_zero()) {
        return Err(DivisionError::NotDivisible {
            m_minus_1: m - 1,
            remainder: remainder
                .iter()
                .map(format_exact)
                .collect::<Vec<_>>()
                .join(", "),
        });
    }
    Ok(quotient)
}

/// The sound difference mask by the issue's construction: the symbol `ã(z)` of the rules
/// ([`interleave_rules_reversed`]) times `z^{m−1}`, divided exactly by `1 + z + … + z^{m−1}`,
/// padded to length `m (t + 1)`. For a [`Scheme`] it equals [`eq7_d_mask`] coefficient for
/// coefficient; for raw rules, a rule that does not sum to 1 is named
/// ([`DivisionError::RuleSum`]).
///
/// ```
/// use subdepth_core::{BigRational, difference::difference_by_division};
/// let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
/// let t2 = vec![vec![q(1, 1), q(0, 1)], vec![q(2, 3), q(1, 3)], vec![q(1, 3), q(2, 3)]];
/// let b = difference_by_division(&t2).unwrap();
/// assert_eq!(b, [q(0, 1), q(0, 1), q(0, 1), q(1, 3), q(1, 3), q(1, 3)]);
/// let bad = vec![vec![q(1, 1)], vec![q(1, 1)], vec![q(2, 3)]];
/// assert_eq!(difference_by_division(&bad).unwrap_err().to_string(),
///            "a2 sums to 2/3, not 1 (eq. 2): the symbol is not divisible by 1 + z + … + z^(m−1)");
/// ```
pub fn difference_by_division(
    rules: &[Vec<BigRational>],
) -> Result<Vec<BigRational>, DivisionError> {
    let m = rules.len();
    let len = rules.first().map_or(0, Vec::len);
    if m < 2 || len == 0 || rules.iter().any(|r| r.len() != len) {
        return Err(DivisionError::Shape);
    }
    for (e, r) in rules.iter().enumerate() {
        let sum: BigRational = r.iter().sum();
        if !sum.is_one() {
            return Err(DivisionError::RuleSum {
                rule: Rule::of(e),
                sum: format_exact(&sum),
            });
        }
    }
    let quotient = divide_by_cyclotomic_sum(&interleave_rules_reversed(rules), m)?;
    let mut b = vec![BigRational::zero(); m - 1];
    b.extend(quotient);
    b.resize(m * len, BigRational::zero());
    Ok(b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets::all_presets;

    /// For every preset (binary and m-ary), the division gives the eq-3 mask, and for binary
    /// presets the m-ary construction equals the binary eq. (3)/(4)/(7) formulas.
    #[test]
    fn division_equals_the_rules_for_every_preset() {
        for p in all_presets() {
            let s = p.scheme::<&str>(&[]).expect("preset");
            assert_eq!(
                difference_by_division(s.rules()).expect("divides"),
                eq7_d_mask(&s),
                "{}",
                p.name
            );
            if s.arity() == 2 {
                let mut b0 = Vec::new();
                let mut acc = BigRational::zero();
                for (x, y) in s.a0().iter().zip(s.a1()) {
                    acc += x - y;
                    b0.push(acc.clone());
                }
                let b1: Vec<BigRational> = s.a0().iter().zip(&b0).map(|(a, b)| a - b).collect();
                assert_eq!(eq4_mask(&s), interleave(&b0, &b1), "{}", p.name);
                assert_eq!(eq7_d_mask(&s), interleave_reversed(&b0, &b1), "{}", p.name);
                assert_eq!(eq7_f_mask(&s), interleave_reversed(s.a0(), s.a1()));
            }
        }
    }
}
