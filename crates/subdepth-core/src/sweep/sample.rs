//! One sample of a sweep: `D_{k0}` (eq. 15), its rate, the depth (Theorem 3 or the sound
//! bound) and the rate bracket at one point of the axes, with the header that describes it.

use std::collections::BTreeMap;

use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

use crate::bounds::gamma;
use crate::constants::{MAX_K0, Mode, check_k0, curve_constants, curve_mask};
use crate::depth::{DepthError, Rounding, SoundTail, paper_depth};
use crate::exact::Exact;
use crate::expr::{format_exact, parse_value};
use crate::presets::preset;
use crate::rate::{RateBracket, rate_bracket_of_arity};
use crate::request::{ParamValue, RequestError, SchemeSpec};

use super::{Axis, MAX_SAMPLES, MAX_SWEEP_NODES, Published, SWEEP_RATE_OPTIONS, SweepError};

/// Everything that defines a sweep: written into every line of its output.
#[derive(Clone, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SweepHeader {
    /// The preset, if one was named.
    pub scheme: Option<String>,
    /// Hand-typed `a0` (expressions in the parameters), if no preset.
    pub a0: Option<Vec<String>>,
    /// Hand-typed `a1`, if no preset.
    pub a1: Option<Vec<String>>,
    /// The hand-typed rules `a_0 … a_{m−1}` of a scheme of any arity (expressions in the
    /// parameters), if neither a preset nor `a0`/`a1`; absent from the JSON otherwise.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub rules: Option<Vec<Vec<String>>>,
    /// Pad the shorter hand-typed rule with zeros.
    pub pad: bool,
    /// Parameters held fixed, exactly.
    pub fixed: BTreeMap<String, String>,
    /// The swept parameters (one or two).
    pub axes: Vec<Axis>,
    /// The number of convolutions.
    pub k0: usize,
    /// The mode of every number.
    pub mode: Mode,
    /// β, exactly.
    pub beta: String,
    /// ε, exactly.
    pub eps: String,
    /// The number of samples of the whole sweep.
    pub total: usize,
    /// Whether each sample carries the rate bracket.
    pub bracket: bool,
}

/// One sample of a sweep, exact.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SweepSample {
    /// Its index in the sweep (`0..total`; grids: first axis slowest).
    pub index: usize,
    /// The swept parameters' values.
    pub params: BTreeMap<String, Exact>,
    /// Eq. (15): `D_{k0}` in the mode.
    #[cfg_attr(feature = "serde", serde(rename = "D"))]
    pub d: Exact,
    /// `D_{k0}^{1/k0}`, the contraction per step that `D_{k0}` certifies (an `f64`; samples are
    /// compared through the exact `D`).
    pub rate: f64,
    /// The depth in refinement steps (`k · k0` in paper mode), `null` when none exists.
    pub steps: Option<u64>,
    /// The depth as the mode counts it (paper: blocks of k0 steps, Theorem 3; sound: steps).
    pub k: Option<u64>,
    /// Why there is no depth (no `D_i < 1`, or deeper than the cap).
    pub no_depth: Option<String>,
    /// The rate bracket of [`crate::rate`] (with [`SWEEP_RATE_OPTIONS`]), if asked for.
    pub bracket: Option<RateBracket>,
}

/// One line of `--format jsonl`: the sample with its sweep, self-describing.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SweepLine {
    /// Always [`LINE_KIND`](super::LINE_KIND).
    pub kind: String,
    /// The sweep it belongs to.
    pub sweep: SweepHeader,
    /// The sample.
    pub sample: SweepSample,
}

fn fmt_params(p: &[(String, BigRational)]) -> String {
    p.iter()
        .map(|(k, v)| format!("{k} = {}", format_exact(v)))
        .collect::<Vec<_>>()
        .join(", ")
}

impl SweepHeader {
    /// A sweep from a scheme spec whose parameters of the form `FROM:TO:STEP` are its axes
    /// (one or two), the others fixed; checks the scheme at the first sample, k0 and the sample
    /// count.
    pub fn new(
        spec: &SchemeSpec,
        k0: usize,
        mode: Mode,
        beta: &str,
        eps: &str,
        bracket: bool,
    ) -> Result<SweepHeader, SweepError> {
        check_k0(k0).map_err(RequestError::from)?;
        let mut axes = Vec::new();
        let mut fixed = BTreeMap::new();
        for (name, v) in &spec.params {
            let text = v.text();
            if text.contains(':') {
                axes.push(Axis::parse(name, &text)?);
            } else {
                let value = parse_value(&text).map_err(|e| SweepError::Axis {
                    name: name.clone(),
                    text: text.clone(),
                    why: e.to_string(),
                })?;
                fixed.insert(name.clone(), format_exact(&value));
            }
        }
        if axes.is_empty() {
            let hint = match spec.scheme.as_deref().map(preset) {
                Some(Ok(p)) if !p.params.is_empty() => format!(
                    " ({} has {})",
                    p.name,
                    p.params
                        .iter()
                        .map(|x| x.name)
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
                Some(Ok(p)) => format!(
                    " ({} has no parameter: sweep a hand-typed mask with --a0/--a1 or --rules)",
                    p.name
                ),
                _ => String::new(),
            };
            return Err(SweepError::Axes(format!(
                "nothing to sweep: give a parameter range, e.g. --param w=0:1/8:1/800{hint}"
            )));
        }
        if axes.len() > 2 {
            return Err(SweepError::Axes(format!(
                "{} swept parameters; a sweep has one (a line) or two (a grid)",
                axes.len()
            )));
        }
        let total = axes.iter().try_fold(1usize, |acc, a| {
            acc.checked_mul(a.count).filter(|&t| t <= MAX_SAMPLES)
        });
        let total = total.ok_or_else(|| {
            SweepError::TooLarge(format!(
                "{} samples; a sweep has at most {MAX_SAMPLES}",
                axes.iter()
                    .map(|a| a.count.to_string())
                    .collect::<Vec<_>>()
                    .join(" × ")
            ))
        })?;
        let beta_v = crate::request::parse_num("beta", beta)?;
        let eps_v = crate::request::parse_num("eps", eps)?;
        if beta_v.is_negative() {
            return Err(RequestError::NegativeBeta(beta.trim().to_string()).into());
        }
        if !eps_v.is_positive() {
            return Err(RequestError::NonPositiveEps(eps.trim().to_string()).into());
        }
        let h = SweepHeader {
            scheme: spec.scheme.clone(),
            a0: spec.a0.clone(),
            a1: spec.a1.clone(),
            rules: spec.rules.clone(),
            pad: spec.pad,
            fixed,
            axes,
            k0,
            mode,
            beta: format_exact(&beta_v),
            eps: format_exact(&eps_v),
            total,
            bracket,
        };
        h.spec(0)?.resolve()?;
        Ok(h)
    }

    /// The indices of shard `i` of `n`: `i, i + n, i + 2n, … < total`.
    pub fn shard(&self, i: usize, n: usize) -> Vec<usize> {
        (i..self.total).step_by(n.max(1)).collect()
    }

    /// Refuses more than [`MAX_SWEEP_NODES`] class nodes for `count` samples in one process.
    pub fn check_work(&self, count: usize) -> Result<(), SweepError> {
        let per = (1u64 << (self.k0 + 1)) - 2;
        let work = (count as u64).saturating_mul(per);
        if work > MAX_SWEEP_NODES {
            return Err(SweepError::TooLarge(format!(
                "{count} samples at k0 = {} visit {count} × (2^{} − 2) = {work} residue classes, more than the {MAX_SWEEP_NODES} one process may (k0 ≤ {MAX_K0}); split it with --shard I/N across processes or lower k0",
                self.k0,
                self.k0 + 1
            )));
        }
        Ok(())
    }

    /// The swept values of sample `index`.
    pub fn params(&self, index: usize) -> Vec<(String, BigRational)> {
        let mut out = Vec::with_capacity(2);
        let mut rest = index;
        let mut idx = vec![0usize; self.axes.len()];
        for (j, a) in self.axes.iter().enumerate().rev() {
            idx[j] = rest % a.count;
            rest /= a.count;
        }
        for (a, i) in self.axes.iter().zip(idx) {
            out.push((a.name.clone(), a.value(i)));
        }
        out
    }

    fn spec(&self, index: usize) -> Result<SchemeSpec, SweepError> {
        if index >= self.total {
            return Err(SweepError::Merge(format!(
                "sample index {index} is outside the sweep's 0..{}",
                self.total
            )));
        }
        let mut params: BTreeMap<String, ParamValue> = self
            .fixed
            .iter()
            .map(|(k, v)| (k.clone(), ParamValue::Text(v.clone())))
            .collect();
        for (k, v) in self.params(index) {
            params.insert(k, ParamValue::Text(format_exact(&v)));
        }
        Ok(SchemeSpec {
            scheme: self.scheme.clone(),
            params,
            a0: self.a0.clone(),
            a1: self.a1.clone(),
            rules: self.rules.clone(),
            pad: self.pad,
            ..Default::default()
        })
    }

    /// Computes sample `index` exactly: `D_1..D_{k0}` (eq. 15, the mode's mask), the depth (paper:
    /// Theorem 3 rounded to nearest, `k` blocks; sound: [`SoundTail::depth_table`]) and, if asked,
    /// the rate bracket.
    pub fn sample(&self, index: usize) -> Result<SweepSample, SweepError> {
        let swept = self.params(index);
        let fail = |why: String| SweepError::Sample {
            index,
            params: fmt_params(&swept),
            why,
        };
        let (s, _) = self
            .spec(index)?
            .resolve()
            .map_err(|e| fail(e.to_string()))?;
        let norms: Vec<BigRational> = curve_constants(&s, self.mode, self.k0)
            .map_err(|e| fail(e.to_string()))?
            .into_iter()
            .map(|c| c.d.0)
            .collect();
        let d = norms[self.k0 - 1].clone();
        let beta = parse_value(&self.beta).expect("stored exactly");
        let eps = parse_value(&self.eps).expect("stored exactly");
        let p = gamma(&s) * beta;
        let one = BigRational::one();
        let too_deep = |e: DepthError| match e {
            DepthError::TooDeep(_) => Ok(None),
            other => Err(fail(other.to_string())),
        };
        let (k, steps, no_depth) = match self.mode {
            Mode::Paper => match paper_depth(&p, &d, &eps, Rounding::Nearest).or_else(too_deep)? {
                Some(k) => (Some(k), Some(k * self.k0 as u64), None),
                None if d >= one => (None, None, Some(format!("D_{} ≥ 1", self.k0))),
                None => (None, None, Some(deep_note())),
            },
            Mode::Sound => {
                if !norms.iter().any(|x| x < &one) {
                    (None, None, Some(format!("no D_i < 1 for i ≤ {}", self.k0)))
                } else {
                    let tail = SoundTail::new(norms.clone());
                    match tail
                        .depth_table(self.k0, &p, std::slice::from_ref(&eps))
                        .map(|t| t[self.k0 - 1][0])
                        .or_else(too_deep)?
                    {
                        Some(n) => (Some(n), Some(n), None),
                        None => (None, None, Some(deep_note())),
                    }
                }
            }
        };
        let bracket = self.bracket.then(|| {
            let mask = curve_mask(&s, self.mode);
            rate_bracket_of_arity(&mask, s.arity(), &norms, &SWEEP_RATE_OPTIONS)
        });
        let rate = if d.is_zero() {
            0.0
        } else {
            crate::exact::to_f64(&d).powf(1.0 / self.k0 as f64)
        };
        Ok(SweepSample {
            index,
            params: swept.into_iter().map(|(k, v)| (k, Exact(v))).collect(),
            d: Exact(d),
            rate,
            steps,
            k,
            no_depth,
            bracket,
        })
    }

    /// The parameter values the paper's tables used for the swept parameters of a preset
    /// (`presets::Preset::paper_params`): `(name, value, tables)`, e.g. dlg4's `w = 3/40` of
    /// Tables 7 and 11.
    pub fn published(&self) -> Vec<Published> {
        let Some(Ok(p)) = self.scheme.as_deref().map(preset) else {
            return Vec::new();
        };
        let mut out: Vec<Published> = Vec::new();
        for (table, name, value) in p.paper_params {
            if !self.axes.iter().any(|a| a.name == *name) {
                continue;
            }
            let v = parse_value(value).expect("preset values parse");
            match out.iter_mut().find(|x| x.name == *name && x.value.0 == v) {
                Some(x) => x.tables.push(*table),
                None => out.push(Published {
                    name: name.to_string(),
                    value: Exact(v),
                    tables: vec![*table],
                }),
            }
        }
        out
    }
}

fn deep_note() -> String {
    format!(
        "deeper than {} steps: not reported",
        crate::depth::MAX_STEPS
    )
}
