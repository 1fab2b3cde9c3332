//! Re-deriving the paper's twelve tables (`subdepth reproduce`).
//!
//! - Tables 1 and 7: the paper-mode constants (`D_{k0}` of eq. 15 on the eq-4 mask, and the
//!   shared-`j` `F_{k0}G_{k0}`) of every row's preset with the parameters that table used
//!   ([`crate::presets::Preset::paper_scheme`]); a cell agrees when `|recomputed − published| ≤
//!   10^-5`, decided exactly.
//! - Depth tables 2-6 (8-12): the scheme of the table with that table's parameters (which equal
//!   Table 1's, resp. Table 7's, for the tensioned schemes), the paper-mode constants, and
//!   Theorem 3 (6). The paper never states β (ψ), so it is **fitted**: for each rounding rule
//!   every cell's published `k` holds exactly on an interval of `ln β`; a sweep over those
//!   intervals finds the stretch covered by the most of them, and the simplest fraction
//!   (Stern–Brocot) inside it is taken as β (curves: β with `P = γβ`; surfaces: ψ itself). The
//!   cells are then recomputed **exactly** with that β and counted.
//! - The ternary paper's tables ([`reproduce_ternary`], the `ternary` submodule): Table 1 in
//!   paper mode (the as-written interleaving of the m-ary eq. 3), a cell agreeing within one
//!   unit of its last printed digit; Tables 2-3 with one fitted constant `X = γβ` per table
//!   (its γ is not readable), round-to-nearest, `k` in blocks of `k0` steps.
//! - Per depth table, the sound-mode depths (refinement steps) for the same inputs: the fitted
//!   β of the nearest rule (surfaces: `β1 = β2 = β3 = ψ/(η + τ + ξ)`, the β for which the paper's
//!   ψ is the fitted one).

use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

use crate::bounds::{SurfaceCoefficients, gamma, sound_surface_factor};
use crate::constants::{Mode, curve_constants, surface_constants};
use crate::depth::{Rounding, SoundTail, paper_depth};
use crate::exact::Exact;
use crate::expr::parse_value;
use crate::presets::preset;
use crate::published::{PublishedTable, TableKind, tables};
use crate::scheme::Scheme;

mod ternary;
pub use ternary::reproduce_ternary;

/// The largest k0 any table has.
const K_MAX: usize = 5;

/// The constants of the tables' rows `k0 = 1..=5` in `mode`: `D_{k0}` (eq. 15) or, for
/// surfaces, the mode's `F_{k0}G_{k0}` (eqs. 21-22).
fn row_constants(s: &Scheme, mode: Mode, surface: bool) -> Vec<BigRational> {
    if surface {
        let c = surface_constants(s, mode, K_MAX).expect("k0 = 5");
        c.into_iter().map(|c| c.fg.0).collect()
    } else {
        let c = curve_constants(s, mode, K_MAX).expect("k0 = 5");
        c.into_iter().map(|c| c.d.0).collect()
    }
}

/// One row of a constants table, published beside recomputed.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ConstantsRowCheck {
    /// The preset.
    pub scheme: String,
    /// The row label as printed.
    pub label: String,
    /// The printed values.
    pub published: Vec<String>,
    /// The recomputed paper-mode values, exactly.
    pub recomputed: Vec<Exact>,
    /// Per cell: `|recomputed − published| ≤ 10^-5`.
    pub matched: Vec<bool>,
}

/// One row of a depth table under one fit.
#[derive(Clone, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct DepthRowCheck {
    /// The row's k0.
    pub k0: usize,
    /// The row's paper constant (`D_{k0}` or shared-`j` `F_{k0}G_{k0}`).
    pub constant: Exact,
    /// The printed depths.
    pub published: Vec<i64>,
    /// The recomputed paper-mode depths (blocks of k0 steps), `null` where none exists.
    pub recomputed: Vec<Option<u64>>,
    /// Per cell: equal.
    pub matched: Vec<bool>,
}

/// The best β (ψ) for one rounding rule.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RuleFit {
    /// The rounding rule.
    pub rule: Rounding,
    /// The fitted β (curves) or ψ (surfaces): the simplest fraction in the best interval.
    pub beta: Exact,
    /// The interval of β (ψ) values that match as many cells, as floats `[lo, hi]`.
    pub beta_range: [f64; 2],
    /// Cells that agree, recomputed exactly with `beta`.
    pub matched: usize,
    /// Cells in the table.
    pub cells: usize,
    /// The table recomputed with `beta`.
    pub rows: Vec<DepthRowCheck>,
}

/// What sound mode gives for a depth table's inputs.
#[derive(Clone, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SoundComparison {
    /// The β used (surfaces: `β1 = β2 = β3`).
    pub beta: Exact,
    /// The sound prefactor (`γβ`, or the sound surface factor).
    pub prefactor: Exact,
    /// Rows `k0 = 1..=5`: sound constants and depths in refinement steps.
    pub rows: Vec<SoundRow>,
}

/// One sound-mode row.
#[derive(Clone, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SoundRow {
    /// k0.
    pub k0: usize,
    /// The sound constant (`‖S^{k0}‖∞`, or `F_{k0}·G_{k0}`).
    pub constant: Exact,
    /// Refinement steps per ε (`null`: no depth).
    pub steps: Vec<Option<u64>>,
}

/// One table, published against recomputed.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct TableReport {
    /// Which paper: absent for the seed paper, `"ternary"` for the ternary paper
    /// ([`reproduce_ternary`]).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub paper: Option<String>,
    /// `false` when the available copy holds only part of the table (absent otherwise).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub complete: Option<bool>,
    /// Its number (1-12).
    pub table: u32,
    /// The caption as printed.
    pub caption: String,
    /// Published cells.
    pub cells: usize,
    /// Cells that agree (depth tables: under the best rule).
    pub matched: usize,
    /// The best rounding rule (depth tables; nearest on ties), else `null`.
    pub rule: Option<Rounding>,
    /// β (ψ for surfaces) of the best rule, else `null`.
    pub beta: Option<Exact>,
    /// The scheme of a depth table.
    pub scheme: Option<String>,
    /// The ε columns of a depth table, as printed.
    pub eps: Vec<String>,
    /// Constants tables: per-row checks.
    pub constants: Vec<ConstantsRowCheck>,
    /// Depth tables: one fit per rounding rule (nearest, ceiling).
    pub fits: Vec<RuleFit>,
    /// Depth tables: sound mode with the same inputs.
    pub sound: Option<SoundComparison>,
}

fn tol() -> BigRational {
    BigRational::new(1.into(), 100_000.into())
}

fn check_constants(t: &PublishedTable) -> TableReport {
    let surface = t.kind == TableKind::SurfaceConstants;
    let mut rows = Vec::new();
    for r in t.constants_rows() {
        let s = preset(&r.scheme)
            .expect("table presets exist")
            .paper_scheme(t.table);
        let values = row_constants(&s, Mode::Paper, surface);
        let matched = r
            .values
            .iter()
            .zip(&values)
            .map(|(p, v)| {
                parse_value(p)
                    .map(|p| (v - p).abs() <= tol())
                    .unwrap_or(false)
            })
            .collect();
        rows.push(ConstantsRowCheck {
            scheme: r.scheme.clone(),
            label: r.label.clone(),
            published: r.values.clone(),
            recomputed: values.into_iter().map(Exact).collect(),
            matched,
        });
    }
    let matched = rows
        .iter()
        .map(|r| r.matched.iter().filter(|m| **m).count())
        .sum();
    TableReport {
        paper: None,
        complete: None,
        table: t.table,
        caption: t.caption.clone(),
        cells: t.cells(),
        matched,
        rule: None,
        beta: None,
        scheme: None,
        eps: Vec::new(),
        constants: rows,
        fits: Vec::new(),
        sound: None,
    }
}

/// The simplest fraction (smallest denominator, then numerator) in the open interval
/// `(lo, hi)`, `0 ≤ lo < hi` (`hi = None` for +∞): the Stern–Brocot / continued-fraction search.
///
/// ```
/// use subdepth_core::reproduce::simplest_between;
/// use num_rational::BigRational;
/// let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
/// assert_eq!(simplest_between(&q(96, 1000), &q(98, 1000)), q(3, 31));
/// assert_eq!(simplest_between(&q(1, 3), &q(1, 2)), q(2, 5));
/// ```
pub fn simplest_between(lo: &BigRational, hi: &BigRational) -> BigRational {
    simplest_rec(lo, Some(hi))
}

fn simplest_rec(lo: &BigRational, hi: Option<&BigRational>) -> BigRational {
    let fl = lo.floor();
    let next = &fl + BigRational::one();
    if hi.is_none_or(|h| &next < h) {
        return next;
    }
    let hi = hi.expect("finite");
    // lo, hi in [fl, fl + 1]: fl + 1/x with x in (1/(hi − fl), 1/(lo − fl)).
    let a = (hi - &fl).recip();
    let frac = lo - &fl;
    let b = if frac.is_zero() {
        None
    } else {
        Some(frac.recip())
    };
    fl + simplest_rec(&a, b.as_ref()).recip()
}

/// The interval of `ln P` on which a cell's paper depth equals `k` (`None` = unbounded).
fn cell_interval(ln_c: f64, ln_b: f64, k: i64, rule: Rounding) -> (Option<f64>, Option<f64>) {
    // L = (ln P − ln_c) / ln_b; nearest: k − 1/2 ≤ L < k + 1/2 (k = 0: L < 1/2);
    // ceiling: k − 1 < L ≤ k (k = 0: L ≤ 0).
    let (lo, hi) = match rule {
        Rounding::Nearest => (k as f64 - 0.5, k as f64 + 0.5),
        Rounding::Ceiling => (k as f64 - 1.0, k as f64),
    };
    let to = |l: f64| ln_c + l * ln_b;
    if k <= 0 {
        (None, Some(to(hi)))
    } else {
        (Some(to(lo)), Some(to(hi)))
    }
}

struct DepthInputs {
    scheme: Scheme,
    surface: bool,
    /// Paper constants `D_1..D_5` (or shared-j `FG`).
    constants: Vec<BigRational>,
    /// P = factor · β: γ for curves, 1 for surfaces (ψ is fitted directly).
    factor: BigRational,
    eps: Vec<BigRational>,
    rows: Vec<(usize, Vec<i64>)>,
}

impl DepthInputs {
    /// The published ε and rows of the depth table `t`, with what its cells are recomputed
    /// from.
    fn of_table(
        t: &PublishedTable,
        scheme: Scheme,
        surface: bool,
        constants: Vec<BigRational>,
        factor: BigRational,
    ) -> Self {
        DepthInputs {
            scheme,
            surface,
            constants,
            factor,
            eps: t
                .eps
                .iter()
                .map(|e| parse_value(e).expect("published ε parse"))
                .collect(),
            rows: t
                .depth_rows()
                .into_iter()
                .map(|r| (r.k0, r.depths))
                .collect(),
        }
    }
}

fn recompute(inp: &DepthInputs, beta: &BigRational, rule: Rounding) -> Vec<DepthRowCheck> {
    let p = &inp.factor * beta;
    inp.rows
        .iter()
        .map(|(k0, published)| {
            let d = &inp.constants[k0 - 1];
            let recomputed: Vec<Option<u64>> = inp
                .eps
                .iter()
                .map(|e| paper_depth(&p, d, e, rule).ok().flatten())
                .collect();
            let matched = recomputed
                .iter()
                .zip(published)
                .map(|(r, p)| r.map(|r| r as i64) == Some(*p))
                .collect();
            DepthRowCheck {
                k0: *k0,
                constant: Exact(d.clone()),
                published: published.clone(),
                recomputed,
                matched,
            }
        })
        .collect()
}

fn count(rows: &[DepthRowCheck]) -> usize {
    rows.iter()
        .map(|r| r.matched.iter().filter(|m| **m).count())
        .sum()
}

fn fit(inp: &DepthInputs, rule: Rounding, cells: usize) -> RuleFit {
    // Events on ln β.
    let ln_f = crate::depth::ln_rational(&inp.factor);
    let mut events: Vec<(f64, i32)> = Vec::new();
    let mut unbounded_below = 0i32;
    for (k0, published) in &inp.rows {
        let d = &inp.constants[k0 - 1];
        if d >= &BigRational::one() || !d.is_positive() {
            continue;
        }
        let ln_b = -crate::depth::ln_rational(d);
        for (e, &k) in inp.eps.iter().zip(published) {
            let c = e * (BigRational::one() - d);
            let ln_c = crate::depth::ln_rational(&c);
            let (lo, hi) = cell_interval(ln_c, ln_b, k, rule);
            match lo {
                Some(l) => events.push((l - ln_f, 1)),
                None => unbounded_below += 1,
            }
            if let Some(h) = hi {
                events.push((h - ln_f, -1));
            }
        }
    }
    events.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let mut cur = unbounded_below;
    let mut best: (i32, f64, f64) = (-1, f64::NAN, f64::NAN);
    for w in 0..events.len() {
        cur += events[w].1;
        if w + 1 < events.len() {
            let (a, b) = (events[w].0, events[w + 1].0);
            if b > a && (cur > best.0 || (cur == best.0 && b - a > best.2 - best.1)) {
                best = (cur, a, b);
            }
        }
    }
    let (lo, hi) = if best.0 < 0 {
        (-3.0f64, 0.0f64)
    } else {
        (best.1, best.2)
    };
    // Shrink inward a little so that float error at the ends cannot matter.
    let width = hi - lo;
    let (lo_s, hi_s) = (lo + width * 1e-6, hi - width * 1e-6);
    let to_q = |x: f64| BigRational::from_float(x.exp()).unwrap_or_else(BigRational::one);
    let beta = simplest_between(&to_q(lo_s), &to_q(hi_s));
    let rows = recompute(inp, &beta, rule);
    RuleFit {
        rule,
        beta: Exact(beta),
        beta_range: [lo.exp(), hi.exp()],
        matched: count(&rows),
        cells,
        rows,
    }
}

fn sound_for(inp: &DepthInputs, fitted: &BigRational) -> SoundComparison {
    let (beta, prefactor, constants): (BigRational, BigRational, Vec<BigRational>) = if inp.surface
    {
        let c = SurfaceCoefficients::new(&inp.scheme);
        let sum = c.eta_max() + c.tau_max() + c.xi_max();
        let beta = if sum.is_zero() {
            BigRational::zero()
        } else {
            fitted / sum
        };
        let pre = sound_surface_factor(&inp.scheme, &beta, &beta);
        (beta, pre, row_constants(&inp.scheme, Mode::Sound, true))
    } else {
        let pre = gamma(&inp.scheme) * fitted;
        (
            fitted.clone(),
            pre,
            row_constants(&inp.scheme, Mode::Sound, false),
        )
    };
    sound_comparison(constants, beta, prefactor, &inp.eps)
}

/// The sound depth table (Theorem 3 with the true `D_k0`) beside a published one: rows
/// `k0 = 1..=K_MAX` of `constants`, with the prefactor `γβ` used.
pub(crate) fn sound_comparison(
    constants: Vec<BigRational>,
    beta: BigRational,
    prefactor: BigRational,
    eps: &[BigRational],
) -> SoundComparison {
    let table = SoundTail::new(constants.clone())
        .depth_table(K_MAX, &prefactor, eps)
        .unwrap_or_else(|_| vec![vec![None; eps.len()]; K_MAX]);
    SoundComparison {
        beta: Exact(beta),
        prefactor: Exact(prefactor),
        rows: table
            .into_iter()
            .enumerate()
            .map(|(i, steps)| SoundRow {
                k0: i + 1,
                constant: Exact(constants[i].clone()),
                steps,
            })
            .collect(),
    }
}

fn check_depth(t: &PublishedTable) -> TableReport {
    let surface = t.kind == TableKind::SurfaceDepth;
    let name = t.scheme.clone().expect("depth tables name their scheme");
    let scheme = preset(&name).expect("preset").paper_scheme(t.table);
    let constants = row_constants(&scheme, Mode::Paper, surface);
    let factor = if surface {
        BigRational::one()
    } else {
        gamma(&scheme)
    };
    let inp = DepthInputs::of_table(t, scheme, surface, constants, factor);
    let cells = t.cells();
    let fits: Vec<RuleFit> = Rounding::ALL.iter().map(|&r| fit(&inp, r, cells)).collect();
    let best = fits
        .iter()
        .max_by_key(|f| (f.matched, f.rule == Rounding::Nearest))
        .expect("two fits");
    let sound = sound_for(&inp, &fits[0].beta.0);
    TableReport {
        paper: None,
        complete: None,
        table: t.table,
        caption: t.caption.clone(),
        cells,
        matched: best.matched,
        rule: Some(best.rule),
        beta: Some(best.beta.clone()),
        scheme: Some(name),
        eps: t.eps.clone(),
        constants: Vec::new(),
        fits: fits.clone(),
        sound: Some(sound),
    }
}

/// Reproduces one published table.
pub fn reproduce_table(t: &PublishedTable) -> TableReport {
    match t.kind {
        TableKind::CurveConstants | TableKind::SurfaceConstants => check_constants(t),
        TableKind::CurveDepth | TableKind::SurfaceDepth => check_depth(t),
    }
}

/// Reproduces Tables 1-12 (or only `which`).
///
/// ```
/// let r = subdepth_core::reproduce::reproduce(Some(2));
/// assert_eq!(r.len(), 1);
/// assert!(r[0].matched >= 29);
/// ```
pub fn reproduce(which: Option<u32>) -> Vec<TableReport> {
    tables()
        .iter()
        .filter(|t| which.is_none_or(|w| w == t.table))
        .map(reproduce_table)
        .collect()
}
