//! Paper-mode cells checked on real inputs (module docs of [`super`]): the cell's steps
//! measured exactly on the given curve and on the worst-case input of its row.

use num_rational::BigRational;

use super::{CellCheck, Verdict};
use crate::constants::{Mode, surface_constants};
use crate::depth::{Betas, SoundTail};
use crate::expr::format_exact;
use crate::refine::Polygon;
use crate::request::SchemeInfo;
use crate::scheme::Scheme;
use crate::verify::{
    DepthReading, Verdict as Reading, measure_reading, measure_surface_reading, scaled_field,
};
use crate::worst_case::{scaled, worst_polygon};

/// What the paper-mode cell check measures besides the worst cases.
pub(super) struct PaperCheck {
    pub(super) user_curve: Option<Polygon<BigRational>>,
}

/// Points at the deepest level of a paper-mode cell check.
const CHECK_POINTS: usize = 1 << 12;

/// The scheme as command-line arguments (for the `proof` of a [`CellCheck`]).
fn scheme_args(info: &SchemeInfo) -> String {
    match &info.name {
        Some(n) => {
            let mut s = format!("--scheme {n}");
            for (k, v) in &info.params {
                s.push_str(&format!(" --param {k}={v}"));
            }
            s
        }
        None => info.rule_flags('"'),
    }
}

/// Checks the paper-mode cells of one request (module docs of [`super`]).
pub(super) struct Checker<'a> {
    pub(super) scheme: &'a Scheme,
    pub(super) info: &'a SchemeInfo,
    /// The given curve, if the request has one, to refine as well.
    pub(super) user_curve: Option<&'a Polygon<BigRational>>,
    pub(super) betas: &'a Betas,
}

/// A [`CellCheck`] from the reading that decided it.
fn cell_check(
    r: &DepthReading,
    verdict: Verdict,
    input: String,
    proof: Option<String>,
) -> CellCheck {
    CellCheck {
        verdict,
        input,
        deepest: r.deepest.unwrap_or(0),
        error_lower: r.error_lower.clone(),
        error_upper: r.error_upper.clone(),
        proof,
    }
}

impl Checker<'_> {
    /// The check of the cell of row `k0` whose depth is `steps` refinement steps for ε
    /// (`eps_text` as given), or `None` when undecided.
    pub(super) fn cell(
        &self,
        k0: usize,
        steps: u64,
        eps_text: &str,
        eps: &BigRational,
    ) -> Option<CellCheck> {
        match self.betas {
            Betas::Curve(beta) => self
                .given_curve(steps, eps)
                .or_else(|| self.worst_curve(k0, beta, steps, eps_text, eps)),
            Betas::Surface(bs) => self.worst_grid(k0, bs, steps, eps),
        }
    }

    /// The given curve refuting the cell, if it does.
    fn given_curve(&self, steps: u64, eps: &BigRational) -> Option<CellCheck> {
        let p = self.user_curve?;
        let r = measure_reading(self.scheme, p, steps, eps, CHECK_POINTS);
        (r.verdict == Reading::Refuted).then(|| {
            let proof = format!(
                "the given polygon itself: subdepth refine {} --polygon FILE --levels {}{} --exact --json",
                scheme_args(self.info),
                r.deepest.unwrap_or(0),
                if p.closed { " --closed" } else { "" }
            );
            cell_check(
                &r,
                Verdict::NotABound,
                "the given polygon".into(),
                Some(proof),
            )
        })
    }

    /// The worst-case closed polygon of row `k0` ([`crate::worst_case`]), scaled to β.
    fn worst_curve(
        &self,
        k0: usize,
        beta: &BigRational,
        steps: u64,
        eps_text: &str,
        eps: &BigRational,
    ) -> Option<CellCheck> {
        let w = worst_polygon(self.scheme, k0).ok()?;
        let poly = scaled(&w.polygon, beta);
        let r = measure_reading(self.scheme, &poly, steps, eps, CHECK_POINTS);
        let input = format!("the worst-case closed polygon of k0 = {k0}, scaled to β");
        let proof = || {
            format!(
                "subdepth verify {} --k0 {k0} --beta {} --eps {eps_text} --emit-polygon FILE",
                scheme_args(self.info),
                format_exact(beta)
            )
        };
        verdict_check(&r, input, proof)
    }

    /// The rank-one worst-case closed grid of row `k0`, scaled to β1, β2, β3.
    fn worst_grid(
        &self,
        k0: usize,
        bs: &[BigRational; 3],
        steps: u64,
        eps: &BigRational,
    ) -> Option<CellCheck> {
        let field = scaled_field(self.scheme, k0, bs).ok()?;
        let fg: Vec<BigRational> = surface_constants(self.scheme, Mode::Sound, 8)
            .ok()?
            .into_iter()
            .map(|c| c.fg.0)
            .collect();
        let tail = SoundTail::new(fg);
        let sum = (1..=8).filter_map(|k| tail.sharp_tail(k, 0)).min();
        let r =
            measure_surface_reading(self.scheme, &field, sum.as_ref(), steps, eps, CHECK_POINTS);
        let input =
            format!("the rank-one worst-case closed grid of k0 = {k0}, scaled to β1, β2, β3");
        let proof = || {
            format!(
                "subdepth verify {} --surface --k0 {k0} --emit-polygon FILE (the grid of k0 = {k0}; scale it to β1, β2, β3)",
                scheme_args(self.info)
            )
        };
        verdict_check(&r, input, proof)
    }
}

/// A worst-case reading as a cell check: refuted (with the command that writes the refuting
/// input) or holding; `None` when undecided.
fn verdict_check(
    r: &DepthReading,
    input: String,
    proof: impl FnOnce() -> String,
) -> Option<CellCheck> {
    match r.verdict {
        Reading::Refuted => Some(cell_check(r, Verdict::NotABound, input, Some(proof()))),
        Reading::Holds => Some(cell_check(r, Verdict::HoldsOnWorstCase, input, None)),
        _ => None,
    }
}
