//! The derivation of `D_{k0}`, γ, Theorem 2's bound and Theorem 3's depth, step by step and
//! exactly, as the paper writes it by hand (for teaching: `subdepth explain`).
//!
//! The steps, in the order of the paper:
//!
//! 1. the rules `a0`, `a1` (eq. 1, checked against eq. 2);
//! 2. the difference rules `b0`, `b1` (eq. 3) and their interleaving into the mask `d`: eq. (4)
//!    in paper mode (what Table 1 was computed with), eq. (7) in sound mode (the true difference
//!    operator, see [`crate::difference`]);
//! 3. the k-fold masks `C^{[1]}, …, C^{[k0]}` (eq. 10), each `C^{[k]}(z) = C^{[k−1]}(z) d(z^{2^{k−1}})`,
//!    by plain polynomial products (this module never uses the residue-class walk, so it is a
//!    second, independent computation of `D_{k0}`);
//! 4. the residue classes `r mod 2^{k0}` of `C^{[k0]}` with their absolute sums (eqs. 13-14) and
//!    their maximum `D_{k0}` (eq. 15), the attaining classes marked;
//! 5. γ of Theorem 1 from the coefficients `ã`;
//! 6. for one β and ε: Theorem 2's bound and Theorem 3's depth with the numbers substituted —
//!    paper mode as printed (`k` counts blocks of `k0` steps), sound mode with the bound the
//!    project proves ([`crate::depth`], in refinement steps);
//! 7. where the two modes' `D_{k0}` differ, why: the two masks, and the worst-case polygon of
//!    [`crate::worst_case`] refined exactly, which attains the sound value.
//!
//! ```
//! use subdepth_core::explain::ExplainRequest;
//! use subdepth_core::request::SchemeSpec;
//! let req = ExplainRequest {
//!     scheme: SchemeSpec { scheme: Some("chaikin".into()), ..Default::default() },
//!     k0: Some(2),
//!     ..Default::default()
//! };
//! let e = req.run().unwrap();
//! assert_eq!(e.d_k0.to_string(), "1/4");        // eq. (15)
//! assert_eq!(e.classes.len(), 4);               // r = 0, 1, 2, 3 mod 2^2
//! assert_eq!(e.gamma.gamma.to_string(), "1/4"); // Theorem 1
//! ```
//!
//! One file per part: `steps` (the step types), `convolution` (eqs. 10-15 by plain products)
//! and `depth` (Theorems 2-3 or the sound bound, and the two modes' discrepancy).

use num_rational::BigRational;

use crate::bounds::{a_tilde, a_tilde_sums, gamma};
use crate::constants::{Mode, curve_mask};
use crate::depth::DepthError;
use crate::difference::difference_rules;
use crate::exact::Exact;
use crate::request::{RequestError, SchemeInfo, SchemeSpec, parse_num};
use crate::scheme::Scheme;

mod convolution;
mod depth;
mod steps;

pub use convolution::{k_fold_masks, residue_classes};
use depth::{depth_step, discrepancy};
pub use steps::{
    ConvolutionLevel, DepthStep, DifferenceStep, Discrepancy, Explanation, GammaStep,
    PaperDepthStep, ResidueClass, SoundDepthStep,
};

/// The largest k0 explained: `C^{[k0]}` is written out coefficient by coefficient and its
/// `2^{k0}` residue classes one by one, which stops being readable beyond 4.
pub const MAX_EXPLAIN_K0: usize = 4;

/// The default β of an explanation (the sweep's default too): `1/10`.
pub const DEFAULT_BETA: &str = "1/10";
/// The default ε of an explanation: `10^-6`.
pub const DEFAULT_EPS: &str = "1e-6";

/// Rationals as [`Exact`]s.
fn ex(v: &[BigRational]) -> Vec<Exact> {
    v.iter().cloned().map(Exact).collect()
}

/// Why an explanation was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ExplainError {
    /// `k0` outside `1..=MAX_EXPLAIN_K0`.
    #[error(
        "explain writes C^[k0] and its 2^k0 residue classes out one by one: k0 must be between 1 and {MAX_EXPLAIN_K0} (got {0}); use `subdepth constants --k0 {0}` for the numbers alone"
    )]
    BadK0(usize),
    /// A scheme of arity `m > 2`: the derivation is written for the binary rules `a0`, `a1`
    /// (eqs. 3-15 with two rules, Theorem 1's `ã`).
    #[error(
        "explain writes the binary derivation (eqs. 3-15 with the two rules a0, a1 and Theorem 1's a~): a scheme of arity {0} is not explained; `subdepth constants` and `subdepth depth` compute its numbers"
    )]
    Arity(usize),
    /// β negative or ε not positive.
    #[error(transparent)]
    Depth(#[from] DepthError),
    /// A request problem (scheme, numbers).
    #[error(transparent)]
    Request(#[from] RequestError),
}

/// The derivation of `D_{k0}` (eqs. 3-15), γ (Theorem 1) and the bound and depth (Theorems 2-3,
/// or the sound bound) for one β and ε, in `mode` (module docs).
pub fn explain(
    s: &Scheme,
    info: SchemeInfo,
    mode: Mode,
    k0: usize,
    beta: &BigRational,
    eps: &BigRational,
) -> Result<Explanation, ExplainError> {
    if s.arity() != 2 {
        return Err(ExplainError::Arity(s.arity()));
    }
    if !(1..=MAX_EXPLAIN_K0).contains(&k0) {
        return Err(ExplainError::BadK0(k0));
    }
    let [b0, b1] = difference_rules(s);
    let mask = curve_mask(s, mode);
    let levels = k_fold_masks(&mask, k0);
    let (classes, d_k0) = residue_classes(&levels[k0 - 1], k0);
    let attaining = classes
        .iter()
        .filter(|c| c.attains)
        .map(|c| c.residue)
        .collect();
    let [t0, t1] = a_tilde(s);
    let [g0, g1] = a_tilde_sums(s);
    let depth = depth_step(s, mode, k0, &d_k0, beta, eps)?;
    Ok(Explanation {
        mode,
        k0,
        scheme: info,
        a0: ex(s.a0()),
        a1: ex(s.a1()),
        difference: DifferenceStep {
            b0: ex(&b0),
            b1: ex(&b1),
            interleaving: match mode {
                Mode::Paper => "eq. (4)".into(),
                Mode::Sound => "eq. (7)".into(),
            },
            mask: ex(&mask),
        },
        convolution: levels
            .iter()
            .enumerate()
            .map(|(i, c)| ConvolutionLevel {
                level: i + 1,
                stride: 1 << i,
                mask: ex(c),
            })
            .collect(),
        classes,
        d_k0: Exact(d_k0),
        attaining,
        gamma: GammaStep {
            a_tilde0: ex(&t0),
            a_tilde1: ex(&t1),
            sums: [Exact(g0), Exact(g1)],
            gamma: Exact(gamma(s)),
        },
        depth,
        discrepancy: discrepancy(s, k0)?,
    })
}

/// A request for an [`Explanation`] (the CLI's `explain`), every field optional but the scheme.
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default))]
pub struct ExplainRequest {
    /// The scheme.
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub scheme: SchemeSpec,
    /// k0 (default 2, at most [`MAX_EXPLAIN_K0`]).
    pub k0: Option<usize>,
    /// Mode (default sound).
    pub mode: Option<Mode>,
    /// β (default [`DEFAULT_BETA`]).
    pub beta: Option<String>,
    /// ε (default [`DEFAULT_EPS`]).
    pub eps: Option<String>,
}

impl ExplainRequest {
    /// Validates the request and writes the derivation.
    pub fn run(&self) -> Result<Explanation, ExplainError> {
        let (s, info) = self.scheme.resolve()?;
        let beta = parse_num("beta", self.beta.as_deref().unwrap_or(DEFAULT_BETA))?;
        let eps = parse_num("eps", self.eps.as_deref().unwrap_or(DEFAULT_EPS))?;
        explain(
            &s,
            info,
            self.mode.unwrap_or_default(),
            self.k0.unwrap_or(2),
            &beta,
            &eps,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constants::curve_constants;
    use crate::presets::preset;
    use num_traits::One;

    fn run(name: &str, mode: Mode, k0: usize) -> Explanation {
        ExplainRequest {
            scheme: SchemeSpec {
                scheme: Some(name.into()),
                ..Default::default()
            },
            k0: Some(k0),
            mode: Some(mode),
            ..Default::default()
        }
        .run()
        .unwrap()
    }

    /// The polynomial products agree with the residue-class walk, for every preset and mode.
    #[test]
    fn classes_agree_with_the_walk() {
        for p in crate::presets::all_presets() {
            let s = p.scheme::<&str>(&[]).unwrap();
            if s.arity() > 2 {
                // The derivation is binary: an m-ary preset is refused, naming its arity.
                let e = ExplainRequest {
                    scheme: SchemeSpec {
                        scheme: Some(p.name.into()),
                        ..Default::default()
                    },
                    ..Default::default()
                };
                assert_eq!(e.run().unwrap_err(), ExplainError::Arity(s.arity()));
                continue;
            }
            for mode in [Mode::Paper, Mode::Sound] {
                let walk = curve_constants(&s, mode, MAX_EXPLAIN_K0).unwrap();
                for k0 in 1..=MAX_EXPLAIN_K0 {
                    let e = run(p.name, mode, k0);
                    assert_eq!(e.d_k0, walk[k0 - 1].d, "{} {mode} k0={k0}", p.name);
                    assert!(e.attaining.contains(&walk[k0 - 1].residue));
                }
            }
        }
    }

    /// Sound depth: the bound at the depth is ≤ ε and the bound one step earlier is not.
    #[test]
    fn sound_depth_is_the_first_step_under_eps() {
        for name in ["chaikin", "dfh4", "dlg4", "bspline3"] {
            let e = run(name, Mode::Sound, 3);
            let s = e.depth.sound.unwrap();
            assert!(s.bound.0 <= e.depth.eps.0, "{name}");
            if let Some(b) = s.bound_before {
                assert!(b.0 > e.depth.eps.0, "{name}");
            }
        }
    }

    #[test]
    fn k0_is_capped() {
        let s = preset("chaikin").unwrap().scheme::<&str>(&[]).unwrap();
        let info = SchemeSpec {
            scheme: Some("chaikin".into()),
            ..Default::default()
        }
        .resolve()
        .unwrap()
        .1;
        let one = BigRational::one();
        let err = explain(&s, info, Mode::Sound, 5, &one, &one).unwrap_err();
        assert!(err.to_string().contains("between 1 and 4 (got 5)"), "{err}");
    }
}
