//! Issue 8's property: a sound depth is a theorem. For random open and closed curves and grids
//! (closed per direction), every preset (of every arity: issue 12) and random convergent masks
//! (binary, ternary and quaternary), the depth that
//! `DepthRequest` reports (β measured from the input, wrap-around edges included) holds when
//! the input is refined for real — periodically where closed — with a rigorous tail bound.
//!
//! The refinement and the measurements here are a slow, obviously correct reference written
//! for this file: exact big integers over a common denominator, one rule-(1) sum per point,
//! eq. (5) as rule (1) along `i` then along `j`. For a claimed depth `n`, refine to a level
//! `L > n` and measure `E = ‖F^L − F^n‖∞` at the level-`L` vertices that lie in the limit's
//! domain (all of them in a closed direction; in an open one, with `t ≥ 1`, the level-`L`
//! vertices up to index `n_L − 2t`, since the domain `[0, (n_k − 1)/2^k]` shrinks by
//! `(2t − 1)/2^{k+1}` per level to `[0, (n_L − 2t)/2^L]`; for arity `m`, vertices at `i/m^k`,
//! the domain `[0, (n_L − m t/(m − 1))/m^L]`, up to index `n_L − ⌈m t/(m − 1)⌉`). With
//! `T ≥ ‖F^∞ − F^L‖∞` the
//! sound tail from level `L` (curves: `γ ‖Δf^L‖ Σ_j s_j`; surfaces: the sound surface factor at
//! level `L`'s `‖Δ^1‖`, `‖Δ^2‖` times `Σ_j s_j` of `F_j G_j`), `‖F^∞ − F^n‖∞ ≥ E − T`, so the
//! claim `‖F^∞ − F^n‖∞ ≤ ε` is refuted if `E − T > ε`: the test asserts it never is. It also
//! checks β (β1, β2, β3) against an independent computation with the wrap-around edges.
//! (A tail `T` that is too large only weakens the check; the deterministic cases below show
//! the check is sharp enough to refute the open-grid depth of issue 8's closed grid.)

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};
use proptest::prelude::*;
use subdepth_core::Mode;
use subdepth_core::bounds::{gamma, sound_surface_factor};
use subdepth_core::constants::{curve_constants, surface_constants};
use subdepth_core::depth::SoundTail;
use subdepth_core::expr::format_exact;
use subdepth_core::presets::preset;
use subdepth_core::refine::Closure;
use subdepth_core::request::SchemeSpec;
use subdepth_core::request::{DepthRequest, PolygonInput};
use subdepth_core::scheme::Scheme;

/// The largest level (points of a curve, nodes of a grid) refined here.
const CURVE_BUDGET: usize = 1 << 12;
const GRID_BUDGET: usize = 1 << 14;
/// Rows k0 = 1..K of the depth table.
const K: usize = 4;

fn q(n: i64, d: i64) -> BigRational {
    BigRational::new(n.into(), d.into())
}

/// The `m` rules over a common denominator `d`: `a_{e,j} = ints[e][j] / d`.
struct IntRules {
    ints: Vec<Vec<BigInt>>,
    d: BigInt,
    t: usize,
    /// The arity `m` (number of rules).
    m: usize,
}

fn int_rules(s: &Scheme) -> IntRules {
    use num_integer::Integer;
    let d = s
        .rules()
        .iter()
        .flatten()
        .fold(BigInt::one(), |l, x| l.lcm(x.denom()));
    let conv = |r: &Vec<BigRational>| r.iter().map(|x| x.numer() * (&d / x.denom())).collect();
    IntRules {
        ints: s.rules().iter().map(conv).collect(),
        d,
        t: s.t(),
        m: s.arity(),
    }
}

/// Rule (1) once on integer numerators (the denominator gains a factor `d`); `None` when an
/// open sequence is too short.
fn step(r: &IntRules, v: &[BigInt], closed: bool) -> Option<Vec<BigInt>> {
    let n = v.len();
    let m = if closed {
        n
    } else if n > r.t {
        n - r.t
    } else {
        return None;
    };
    let mut out = Vec::with_capacity(r.m * m);
    for i in 0..m {
        for rule in &r.ints {
            let mut acc = BigInt::zero();
            for (k, a) in rule.iter().enumerate() {
                acc += a * &v[(i + k) % n];
            }
            out.push(acc);
        }
    }
    Some(out)
}

/// Length of a direction after one step of an m-ary scheme: `m n` closed, `m (n − t)` open.
fn next_len(n: usize, t: usize, m: usize, closed: bool) -> Option<usize> {
    if closed {
        Some(m * n)
    } else if n > t {
        Some(m * (n - t))
    } else {
        None
    }
}

/// A scalar grid `v[i][j]` (a curve is one row with `wrap_i = false` and no `i` refinement).
#[derive(Clone)]
struct Level {
    v: Vec<Vec<BigInt>>,
    /// Common denominator.
    den: BigInt,
}

fn refine_grid(r: &IntRules, g: &Level, wrap: (bool, bool), curve: bool) -> Option<Level> {
    let (rows, cols) = (g.v.len(), g.v[0].len());
    // Along j (within each row).
    let mut h: Vec<Vec<BigInt>> = Vec::with_capacity(rows);
    for row in &g.v {
        h.push(step(r, row, wrap.1)?);
    }
    let mut den = &g.den * &r.d;
    if curve {
        return Some(Level { v: h, den });
    }
    // Along i (within each column).
    let c2 = h[0].len();
    let r2 = next_len(rows, r.t, r.m, wrap.0)?;
    let mut out = vec![vec![BigInt::zero(); c2]; r2];
    for j in 0..c2 {
        let col: Vec<BigInt> = h.iter().map(|row| row[j].clone()).collect();
        for (i, x) in step(r, &col, wrap.0)?.into_iter().enumerate() {
            out[i][j] = x;
        }
    }
    den *= &r.d;
    let _ = cols;
    Some(Level { v: out, den })
}

/// `max |x_{k+1} − x_k|` along one direction of integer numerators.
fn max_diff(v: &[BigInt], wrap: bool) -> BigInt {
    let n = v.len();
    let e = if wrap { n } else { n.saturating_sub(1) };
    (0..e)
        .map(|k| (&v[(k + 1) % n] - &v[k]).abs())
        .max()
        .unwrap_or_else(BigInt::zero)
}

/// `[‖Δ^1‖, ‖Δ^2‖]` (exact) of a level: Δ^1 along `i`, Δ^2 along `j`.
fn diff_norms(l: &Level, wrap: (bool, bool)) -> [BigRational; 2] {
    let rows = l.v.len();
    let d2 = l.v.iter().map(|r| max_diff(r, wrap.1)).max().unwrap();
    let d1 = (0..l.v[0].len())
        .map(|j| {
            max_diff(
                &l.v.iter().map(|r| r[j].clone()).collect::<Vec<_>>(),
                wrap.0,
            )
        })
        .max()
        .unwrap();
    let _ = rows;
    [
        BigRational::new(d1, l.den.clone()),
        BigRational::new(d2, l.den.clone()),
    ]
}

/// Interpolation of a coarse direction of length `n` at fine index `big` (`sh` levels finer,
/// arity `m`): `(i0, w0, i1, w1)` with integer weights over `m^sh`, or `None` outside the
/// coarse polygon.
fn interp(
    big: usize,
    m: usize,
    sh: usize,
    n: usize,
    wrap: bool,
) -> Option<(usize, i64, usize, i64)> {
    let w = (m as i64).pow(sh as u32);
    let (i, r) = (big / w as usize, (big % w as usize) as i64);
    if wrap {
        return Some((i % n, w - r, (i + 1) % n, r));
    }
    if r == 0 {
        return (i < n).then_some((i, w, i, 0));
    }
    (i + 1 < n).then_some((i, w - r, i + 1, r))
}

/// `max |F^L − F^n|` over the fine vertices in the limit's domain (module docs).
fn error_in_domain(
    coarse: &Level,
    fine: &Level,
    m: usize,
    sh: usize,
    wrap: (bool, bool),
    t: usize,
    curve: bool,
) -> BigRational {
    let lost = (m * t).div_ceil(m - 1);
    let in_domain = |x: usize, n_fine: usize, w: bool| w || (t >= 1 && x + lost <= n_fine);
    let (fr, fc) = (fine.v.len(), fine.v[0].len());
    let (cr, cc) = (coarse.v.len(), coarse.v[0].len());
    let scale_den = num_traits::pow(BigInt::from(m), if curve { sh } else { 2 * sh });
    // F^n = Σ w x / (den_n 2^{sh or 2 sh}); F^L = y / den_L. Compare over den_L · 2^…:
    // den_L = den_n · ratio.
    let ratio = &fine.den / &coarse.den;
    let mut best = BigInt::zero();
    for a in 0..fr {
        let wi = if curve {
            Some((0, 1i64, 0, 0i64))
        } else {
            if !in_domain(a, fr, wrap.0) {
                continue;
            }
            interp(a, m, sh, cr, wrap.0)
        };
        let Some((i0, u0, i1, u1)) = wi else { continue };
        for b in 0..fc {
            if !in_domain(b, fc, wrap.1) {
                continue;
            }
            let Some((j0, v0, j1, v1)) = interp(b, m, sh, cc, wrap.1) else {
                continue;
            };
            let mut s = BigInt::zero();
            for (i, u) in [(i0, u0), (i1, u1)] {
                for (j, v) in [(j0, v0), (j1, v1)] {
                    if u != 0 && v != 0 {
                        s += &coarse.v[i][j] * BigInt::from(u * v);
                    }
                }
            }
            let d = (&fine.v[a][b] * &scale_den - s * &ratio).abs();
            if d > best {
                best = d;
            }
        }
    }
    BigRational::new(best, &fine.den * scale_den)
}

/// The sound `Σ_{j≥0} s_j` from the norms of rows 1..K, if some norm is below 1.
fn tail_sum(norms: Vec<BigRational>) -> Option<BigRational> {
    SoundTail::new(norms).sharp_tail(K, 0)
}

/// One input: a curve (`rows == 1`, `curve`) or a grid, integer values over `den`.
#[derive(Clone, Debug)]
struct Input {
    values: Vec<Vec<i64>>,
    den: i64,
    closure: Closure,
    curve: bool,
}

impl Input {
    fn wrap(&self) -> (bool, bool) {
        if self.curve {
            (false, self.closure == Closure::Both)
        } else {
            (self.closure.wraps_i(), self.closure.wraps_j())
        }
    }
    fn point(&self, i: usize, j: usize) -> BigRational {
        q(self.values[i][j], self.den)
    }
    /// β (curves) or `[β1, β2, β3]`, computed here from the definitions with the wrap edges.
    fn betas(&self) -> Vec<BigRational> {
        let (wi, wj) = self.wrap();
        let (m, n) = (self.values.len(), self.values[0].len());
        let ri = if wi { m } else { m - 1 };
        let cj = if wj { n } else { n - 1 };
        let mut b = vec![BigRational::zero(); 3];
        for i in 0..m {
            for j in 0..n {
                let (i1, j1) = ((i + 1) % m, (j + 1) % n);
                if i < ri {
                    b[0] = b[0]
                        .clone()
                        .max((self.point(i1, j) - self.point(i, j)).abs());
                }
                if j < cj {
                    b[1] = b[1]
                        .clone()
                        .max((self.point(i, j1) - self.point(i, j)).abs());
                }
                if i < ri && j < cj {
                    b[2] = b[2]
                        .clone()
                        .max((self.point(i1, j1) - self.point(i, j1)).abs());
                }
            }
        }
        if self.curve { vec![b[1].clone()] } else { b }
    }
}

/// Checks every depth claim of the sound table's row K that can be refined within the budget;
/// returns how many claims were checked.
fn check(scheme: &Scheme, spec: SchemeSpec, input: &Input) -> Result<usize, TestCaseError> {
    let (wi, wj) = input.wrap();
    let curve = input.curve;
    let norms: Vec<BigRational> = if curve {
        curve_constants(scheme, Mode::Sound, K)
            .unwrap()
            .into_iter()
            .map(|c| c.d.0)
            .collect()
    } else {
        surface_constants(scheme, Mode::Sound, K)
            .unwrap()
            .into_iter()
            .map(|c| c.fg.0)
            .collect()
    };
    let Some(sum) = tail_sum(norms) else {
        return Ok(0); // no contraction within K: no depth to check
    };
    let betas = input.betas();
    let bmax = betas.iter().max().unwrap().clone();
    if bmax.is_zero() {
        return Ok(0);
    }
    // ε = β_max 2^-m for m = -3..14: the deepest claims that fit the budget get checked.
    let eps: Vec<String> = (-3i32..=14)
        .map(|m| {
            let p = BigRational::from_integer(BigInt::from(1u64) << m.unsigned_abs());
            format_exact(&if m < 0 { &bmax * p } else { &bmax / p })
        })
        .collect();
    let pts = |i: usize| -> Vec<Vec<String>> {
        (0..input.values[i].len())
            .map(|j| vec![format_exact(&input.point(i, j))])
            .collect()
    };
    let polygon = if curve {
        PolygonInput::Curve(pts(0))
    } else {
        PolygonInput::Grid((0..input.values.len()).map(pts).collect())
    };
    let report = DepthRequest {
        scheme: spec,
        polygon: Some(polygon),
        closed: input.closure,
        eps: eps.clone(),
        k0: Some(K),
        surface: !curve,
        ..Default::default()
    }
    .run();
    let report = match report {
        Ok(r) => r,
        // Too deep for some ε (an error, never a number): nothing to refine.
        Err(e) if e.to_string().contains("exceeds") => return Ok(0),
        Err(e) => return Err(TestCaseError::fail(e.to_string())),
    };
    // β as measured by the library equals the definition with the wrap edges.
    let got: Vec<BigRational> = match &report.betas {
        Some(b) => b.iter().map(|x| x.0.clone()).collect(),
        None => vec![report.beta.0.clone()],
    };
    prop_assert_eq!(&got, &betas, "β of {:?}", input);

    // Refine for real as deep as the budget allows.
    let r = int_rules(scheme);
    let den0 = BigInt::from(input.den);
    let mut levels = vec![Level {
        v: input
            .values
            .iter()
            .map(|row| row.iter().map(|&x| BigInt::from(x)).collect())
            .collect(),
        den: den0,
    }];
    let budget = if curve { CURVE_BUDGET } else { GRID_BUDGET };
    loop {
        let last = levels.last().unwrap();
        let (m, n) = (last.v.len(), last.v[0].len());
        let nm = if curve {
            Some(1)
        } else {
            next_len(m, r.t, r.m, wi)
        };
        let (Some(nm), Some(nn)) = (nm, next_len(n, r.t, r.m, wj)) else {
            break;
        };
        if nm * nn > budget || levels.len() > 24 {
            break;
        }
        let next = refine_grid(&r, last, (wi, wj), curve).unwrap();
        levels.push(next);
    }
    let l = levels.len() - 1;
    let fine = &levels[l];
    let dn = diff_norms(fine, (wi, wj));
    let tail = if curve {
        gamma(scheme) * &dn[1] * &sum
    } else {
        sound_surface_factor(scheme, &dn[0], &dn[1]) * &sum
    };
    let mut checked = 0;
    let row = &report.rows[K - 1];
    for (cell, e) in row.depths.iter().zip(&eps) {
        let Some(n) = cell.steps else { continue };
        let n = n as usize;
        if n >= l {
            continue;
        }
        let e = subdepth_core::expr::parse_value(e).unwrap();
        let err = error_in_domain(&levels[n], fine, r.m, l - n, (wi, wj), r.t, curve);
        let lower = &err - &tail;
        prop_assert!(
            lower <= e,
            "refuted: depth {} for ε = {} but ‖F^∞ − F^{}‖ ≥ {} (level {} − tail {}) on {:?}",
            n,
            e,
            n,
            lower,
            l,
            tail,
            input
        );
        checked += 1;
    }
    Ok(checked)
}

fn preset_spec(name: &str) -> (Scheme, SchemeSpec) {
    (
        preset(name).unwrap().scheme::<&str>(&[]).unwrap(),
        SchemeSpec {
            scheme: Some(name.into()),
            ..Default::default()
        },
    )
}

fn mask_spec(s: &Scheme) -> SchemeSpec {
    if s.arity() > 2 {
        return SchemeSpec {
            rules: Some(s.exact_rule_strings()),
            ..Default::default()
        };
    }
    SchemeSpec {
        a0: Some(s.a0().iter().map(format_exact).collect()),
        a1: Some(s.a1().iter().map(format_exact).collect()),
        ..Default::default()
    }
}

/// A ramp `a i + b j` plus noise: closed directions then have a long wrap-around edge.
fn ramp(rows: usize, cols: usize, a: i64, b: i64, noise: &[i64]) -> Vec<Vec<i64>> {
    (0..rows)
        .map(|i| {
            (0..cols)
                .map(|j| a * i as i64 + b * j as i64 + noise[(i * 7 + j * 3) % noise.len()])
                .collect()
        })
        .collect()
}

/// The smallest length an open direction of an m-ary scheme needs to keep refining:
/// `⌈m t/(m − 1)⌉ + 1` (binary `2t + 1`; then one more, …).
fn min_len(t: usize, m: usize, closed: bool) -> usize {
    if closed {
        3
    } else {
        (m * t).div_ceil(m - 1) + 1
    }
}

const CLOSURES: [Closure; 4] = [Closure::None, Closure::Rows, Closure::Cols, Closure::Both];

#[path = "soundness/cases.rs"]
mod cases;
