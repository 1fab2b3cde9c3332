//! The ternary paper's tables (Khan, Mustafa, Shahzad, Baleanu, Al-Qurashi, *Mathematics* 2020,
//! 8(5), 817) re-derived cell by cell (`subdepth reproduce --paper ternary`).
//!
//! - Table 1 (curve constants `D_1..D_5`): each row's identified scheme (the rules stored in
//!   the table file; the paper's masks are not in its available copy) in paper mode, the
//!   as-written interleaving of the m-ary eq. (3) ([`crate::difference::eq4_mask`]); a cell
//!   agrees when `|recomputed − printed|` is at most one unit of the printed value's last digit
//!   (the table prints six decimals, one cell five), decided exactly. A row without rules is
//!   not reproduced (every cell counts as not agreeing).
//! - Tables 2-3 (curve depth): Table 1's constants of the table's scheme, Theorem 3's analogue
//!   as the tables read (`docs/ternary-findings.md`): `k = log_{1/D}(X / (ε (1 − D)))` in blocks
//!   of `k0` steps with one constant `X = γβ` per table, **fitted** exactly as the seed paper's
//!   β ([`super::simplest_between`] in the best interval), per rounding rule. The paper's γ is
//!   not readable, so `X` is fitted whole.
//! - The sound comparison: the sound depth (refinement steps, a valid bound) for the same
//!   prefactor `γβ = X` with the crate's m-ary γ ([`crate::bounds::gamma`]): `β = X / γ`; when
//!   `γ = 0` (the interpolating 2-point scheme, whose polygon is its own limit) the sound
//!   prefactor is 0 and every sound depth 0, with `β = X` reported.

use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

use super::{ConstantsRowCheck, DepthInputs, SoundComparison, TableReport, fit, row_constants};
use crate::bounds::gamma;
use crate::constants::Mode;
use crate::depth::Rounding;
use crate::exact::Exact;
use crate::expr::{Bindings, parse_value};
use crate::published::{ConstantsRow, PublishedTable, TableKind, ternary_tables};
use crate::scheme::{Pad, Scheme};

/// Reproduces the ternary paper's tables (all, or only Table `which`): Table 1 20/20,
/// Table 2 35/35 and Table 3 21/21 cells (the copy ends inside Table 3).
///
/// ```
/// let r = subdepth_core::reproduce::reproduce_ternary(Some(1));
/// assert_eq!((r[0].matched, r[0].cells), (20, 20));
/// assert_eq!(r[0].paper.as_deref(), Some("ternary"));
/// ```
pub fn reproduce_ternary(which: Option<u32>) -> Vec<TableReport> {
    let all = ternary_tables();
    let table1 = all
        .iter()
        .find(|t| t.kind == TableKind::CurveConstants)
        .cloned();
    all.iter()
        .filter(|t| which.is_none_or(|w| w == t.table))
        .map(|t| match t.kind {
            TableKind::CurveDepth => check_depth(t, table1.as_ref()),
            _ => check_constants(t),
        })
        .collect()
}

/// The identified scheme of a row, from its stored rules.
fn scheme_of(row: &ConstantsRow) -> Option<Scheme> {
    let rules = row.rules.as_deref()?;
    Scheme::parse_rules(rules, &Bindings::new(), Pad::Refuse).ok()
}

/// One unit of the last printed digit of `text` (`"0.11107"` → `10^-5`).
fn last_digit(text: &str) -> BigRational {
    let digits = text.trim().split_once('.').map_or(0, |(_, f)| f.len());
    BigRational::new(
        1.into(),
        num_traits::pow(num_bigint::BigInt::from(10), digits),
    )
}

fn report(t: &PublishedTable) -> TableReport {
    TableReport {
        paper: t.paper.clone(),
        complete: t.complete,
        table: t.table,
        caption: t.caption.clone(),
        cells: t.cells(),
        matched: 0,
        rule: None,
        beta: None,
        scheme: t.scheme.clone(),
        eps: t.eps.clone(),
        constants: Vec::new(),
        fits: Vec::new(),
        sound: None,
    }
}

fn check_constants(t: &PublishedTable) -> TableReport {
    let mut out = report(t);
    for r in t.constants_rows() {
        let values = scheme_of(&r)
            .map(|s| row_constants(&s, Mode::Paper, false))
            .unwrap_or_default();
        let matched: Vec<bool> = r
            .values
            .iter()
            .enumerate()
            .map(|(i, p)| match (values.get(i), parse_value(p)) {
                (Some(v), Ok(p)) => (v - p).abs() <= last_digit(&r.values[i]),
                _ => false,
            })
            .collect();
        out.matched += matched.iter().filter(|m| **m).count();
        out.constants.push(ConstantsRowCheck {
            scheme: r.scheme.clone(),
            label: r.label.clone(),
            published: r.values.clone(),
            recomputed: values.into_iter().map(Exact).collect(),
            matched,
        });
    }
    out
}

fn check_depth(t: &PublishedTable, table1: Option<&PublishedTable>) -> TableReport {
    let mut out = report(t);
    let name = t.scheme.clone().unwrap_or_default();
    let Some(scheme) = table1
        .into_iter()
        .flat_map(|t1| t1.constants_rows())
        .find(|r| r.scheme == name)
        .and_then(|r| scheme_of(&r))
    else {
        return out; // no identified scheme: nothing reproduces
    };
    let constants = row_constants(&scheme, Mode::Paper, false);
    let inp = DepthInputs::of_table(t, scheme, false, constants, BigRational::one());
    let fits: Vec<_> = Rounding::ALL
        .iter()
        .map(|&r| fit(&inp, r, out.cells))
        .collect();
    let best = fits
        .iter()
        .max_by_key(|f| (f.matched, f.rule == Rounding::Nearest))
        .expect("two fits");
    out.matched = best.matched;
    out.rule = Some(best.rule);
    out.beta = Some(best.beta.clone());
    out.sound = Some(sound_for(&inp, &fits[0].beta.0));
    out.fits = fits;
    out
}

/// The sound depths for the prefactor `γβ = X` (module docs).
fn sound_for(inp: &DepthInputs, x: &BigRational) -> SoundComparison {
    let g = gamma(&inp.scheme);
    let (beta, prefactor) = if g.is_positive() {
        (x / &g, x.clone())
    } else {
        (x.clone(), BigRational::zero())
    };
    let constants = row_constants(&inp.scheme, Mode::Sound, false);
    super::sound_comparison(constants, beta, prefactor, &inp.eps)
}
