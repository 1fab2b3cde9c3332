//! Lower bounds on `‖F^∞ − F^n‖∞` for closed inputs too large to refine whole at level `n`:
//! refinement (rule 1) is local, so windows of consecutive points refine exactly on their own;
//! the tail beyond the deepest window level is the sound bound of Theorem 1 (curves) or the
//! sound surface factor (surfaces, eq. 5 on the rank-one `g ⊗ v`).

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

use super::rank_one::{hull, max_over_hull, numerators};
use super::reading::DepthReading;
use crate::bounds::{gamma, sound_surface_factor};
use crate::constants::{Mode, curve_constants, surface_constants};
use crate::depth::SoundTail;
use crate::refine::Polygon;
use crate::scheme::Scheme;

/// Window width (points) at each level of [`windowed_reading`], beyond `2t`.
pub const WINDOW_EXTRA: usize = 8;
/// Windows kept per level.
pub const WINDOW_BEAM: usize = 16;
/// Levels refined past the depth inside each window.
pub const WINDOW_LEVELS: usize = 12;
/// Windows refined past the depth (the best of the beam).
pub const WINDOW_FINAL: usize = 4;
/// Levels refined past the depth inside each window of a surface factor.
pub const SURFACE_WINDOW_LEVELS: usize = 6;
/// Windows per factor and score of a surface reading.
pub const SURFACE_WINDOW_FINAL: usize = 2;
/// The deepest depth measured in windows (exact numbers grow with the level).
pub const MAX_WINDOW_STEPS: u64 = 200;

/// Rule (1) once on a non-periodic window of integer numerators: `m (w − t)` values for the
/// `m` rules of an m-ary scheme.
fn window_step(rules: &[Vec<BigInt>], t: usize, v: &[BigInt]) -> Vec<BigInt> {
    let m = v.len().saturating_sub(t);
    let mut out = Vec::with_capacity(rules.len() * m);
    for i in 0..m {
        for rule in rules {
            let mut acc = BigInt::zero();
            for (k, a) in rule.iter().enumerate() {
                if !a.is_zero() {
                    acc += a * &v[i + k];
                }
            }
            out.push(acc);
        }
    }
    out
}

/// The largest difference of a window (where a depth claim fails first).
fn window_score(v: &[BigInt]) -> BigInt {
    v.windows(2)
        .map(|w| (&w[1] - &w[0]).abs())
        .max()
        .unwrap_or_else(BigInt::zero)
}

/// The largest value of a window.
fn window_sup(v: &[BigInt]) -> BigInt {
    v.iter().map(|x| x.abs()).max().unwrap_or_else(BigInt::zero)
}

/// The largest difference of a periodic sequence (wrap-around included).
fn periodic_diff(v: &[BigInt]) -> BigInt {
    let k = v.len();
    (0..k)
        .map(|i| (&v[(i + 1) % k] - &v[i]).abs())
        .max()
        .unwrap_or_else(BigInt::zero)
}

/// Rule (1)'s rules (all `m` of them) over their common denominator `d` (level-`k`
/// numerators over `q d^k`).
fn int_rules(s: &Scheme) -> (Vec<Vec<BigInt>>, BigInt) {
    use num_integer::Integer;
    let d = s
        .rules()
        .iter()
        .flatten()
        .fold(BigInt::one(), |l, x| l.lcm(x.denom()));
    let rules = s
        .rules()
        .iter()
        .map(|r| {
            r.iter()
                .map(|x| x.numer() * (&d / x.denom()))
                .collect::<Vec<BigInt>>()
        })
        .collect();
    (rules, d)
}

/// Levels refined past the depth inside each window for arity `m`: the largest `L ≤ levels`
/// with `m^L ≤ 2^levels` (binary: `levels` itself), so a window grows by about as much as a
/// binary one.
///
/// ```
/// use subdepth_core::verify::{WINDOW_LEVELS, window_levels};
/// assert_eq!(window_levels(2, WINDOW_LEVELS), 12);
/// assert_eq!(window_levels(3, WINDOW_LEVELS), 7); // 3^7 = 2187 ≤ 4096 < 3^8
/// ```
pub fn window_levels(m: usize, levels: usize) -> usize {
    let mut l = levels;
    while l > 1 && (m as u128).pow(l as u32) > 1u128 << levels {
        l -= 1;
    }
    l
}

/// A closed polygon's numerators refined whole (periodically) while at most 2^12 points and at
/// most `steps` levels: the values and the level reached.
fn refine_whole(
    rules: &[Vec<BigInt>],
    t: usize,
    mut full: Vec<BigInt>,
    steps: usize,
) -> (Vec<BigInt>, usize) {
    let mut level = 0;
    while level < steps && full.len() * rules.len() <= (1 << 12) {
        let n = full.len();
        let ext: Vec<BigInt> = (0..n + t).map(|i| full[i % n].clone()).collect();
        full = window_step(rules, t, &ext);
        level += 1;
    }
    (full, level)
}

/// Windows of `2t + 8` points of the periodic level-`m` values, followed down to level `steps`
/// keeping the [`WINDOW_BEAM`] best by `score`; the best `last` at the end.
fn follow_windows(
    rules: &[Vec<BigInt>],
    t: usize,
    full: &[BigInt],
    m: usize,
    steps: usize,
    score: fn(&[BigInt]) -> BigInt,
    last: usize,
) -> Vec<Vec<BigInt>> {
    let width = 2 * t + WINDOW_EXTRA;
    let n = full.len();
    let keep = |ws: &mut Vec<Vec<BigInt>>| {
        ws.sort_by_cached_key(|w| std::cmp::Reverse(score(w)));
        ws.truncate(WINDOW_BEAM);
    };
    let mut windows: Vec<Vec<BigInt>> = (0..n)
        .map(|i| (0..width).map(|k| full[(i + k) % n].clone()).collect())
        .collect();
    keep(&mut windows);
    for _ in m..steps {
        let mut children = Vec::with_capacity(rules.len() * windows.len());
        for w in &windows {
            let c = window_step(rules, t, w);
            // Children covering the refined window: at 0, width, 2 width, … and the last
            // `width` values (binary: the first and the last).
            let mut start = width;
            children.push(c[..width].to_vec());
            while start + width < c.len() {
                children.push(c[start..start + width].to_vec());
                start += width;
            }
            children.push(c[c.len() - width..].to_vec());
        }
        windows = children;
        keep(&mut windows);
    }
    windows.truncate(last);
    windows
}

/// A window refined `sh` more levels by the `m` rules, with the coarse window read at the fine
/// vertices (numerators over `den · m^sh`): `(fine, coarse upsampled)`, equally long.
fn window_pair(
    rules: &[Vec<BigInt>],
    t: usize,
    w: &[BigInt],
    sh: usize,
) -> (Vec<BigInt>, Vec<BigInt>) {
    let mut f = w.to_vec();
    for _ in 0..sh {
        f = window_step(rules, t, &f);
    }
    let big = (rules.len() as u64).pow(sh as u32);
    let mut up = Vec::with_capacity(f.len());
    for r in 0..f.len() {
        let (i, rho) = (r / big as usize, r as u64 % big);
        if i + 1 >= w.len() {
            break;
        }
        up.push(&w[i] * BigInt::from(big - rho) + &w[i + 1] * BigInt::from(rho));
    }
    f.truncate(up.len());
    (f, up)
}

/// `min_k c_k^{⌊j/k⌋} c_{j mod k}` (`c_0 = 1`): a bound on `‖S^j‖` from the submultiplicative
/// norms `c_1..c_K` of its powers.
fn power_bound(c: &[BigRational], j: usize) -> BigRational {
    let at = |i: usize| {
        if i == 0 {
            BigRational::one()
        } else {
            c[i - 1].clone()
        }
    };
    (1..=c.len())
        .map(|k| num_traits::pow(at(k), j / k) * at(j % k))
        .min()
        .expect("K ≥ 1")
}

/// A refusal to measure in windows above [`MAX_WINDOW_STEPS`].
fn too_deep(steps: u64) -> Option<DepthReading> {
    (steps > MAX_WINDOW_STEPS).then(|| {
        DepthReading::not_measured(
            steps,
            format!(
                "depth {steps} is above {MAX_WINDOW_STEPS} steps, the deepest measured in windows"
            ),
        )
    })
}

/// A lower bound on `‖F^∞ − F^n‖∞` of a closed polygon too large to refine whole at level
/// `n`: refinement is local (level-`m+1` points `2i+e` read level-`m` points `i..i+t`), so a
/// window of `w` consecutive level-`m` points gives `2(w − t)` level-`m+1` points exactly. The
/// polygon is refined whole while it is small (2^12 points), then [`WINDOW_BEAM`] windows of
/// `2t + 8` points are followed down, keeping at each level the children with the largest
/// differences (a heuristic for *where*; every number is exact). At level `n` the best
/// [`WINDOW_FINAL`] windows are refined [`WINDOW_LEVELS`] more levels and
/// `E = max |F^{n+L} − F^n|` is taken over their level-`n+L` vertices (exact: `F^{n+L} − F^n`
/// is linear between them). With the sound tail `‖F^∞ − F^{n+L}‖∞ ≤ γ ‖Δf^m‖ Σ_{i≥n+L−m} s_i`
/// (Theorem 1) from the last level `m` refined whole ([`SoundTail::sharp_tail`] on eight sound
/// `D_k`), `‖F^∞ − F^n‖∞ ≥ E − tail`. It proves "refuted" or nothing: there is no upper end.
/// For arity `m` the windows grow by `m` per level (`m (w − t)` points) and are refined
/// [`window_levels`]`(m, WINDOW_LEVELS)` levels past the depth, read at `i / m^k`.
///
/// ```
/// use subdepth_core::{presets::preset, verify::{windowed_reading, ReadingMethod, Verdict}};
/// use subdepth_core::{worst_case::{scaled, worst_polygon}, expr::parse_value};
/// let s = preset("chaikin").unwrap().scheme::<&str>(&[]).unwrap();
/// let p = scaled(&worst_polygon(&s, 5).unwrap().polygon, &parse_value("1/10").unwrap());
/// // Table 2's D_5 row read as 6 single steps, for ε = 2.4e-11: far from enough.
/// let r = windowed_reading(&s, &p, 6, &parse_value("2.4e-11").unwrap());
/// assert_eq!((r.verdict, r.method), (Verdict::Refuted, ReadingMethod::Windows));
/// ```
pub fn windowed_reading(
    s: &Scheme,
    p: &Polygon<BigRational>,
    steps: u64,
    eps: &BigRational,
) -> DepthReading {
    let none = |why: &str| DepthReading::not_measured(steps, why.into());
    if let Some(r) = too_deep(steps) {
        return r;
    }
    if p.dim() != 1 || !p.closed {
        return none("windows take a closed polygon in R^1");
    }
    let (t, m) = (s.t(), s.arity());
    let sh = window_levels(m, WINDOW_LEVELS);
    let deepest = steps as usize + sh;
    let Ok(norms) = curve_constants(s, Mode::Sound, 8) else {
        return none("no sound constants");
    };
    let sound_tail = SoundTail::new(norms.into_iter().map(|c| c.d.0).collect());
    if sound_tail.sharp_tail(8, 0).is_none() {
        return none("no sound constant D_k0 < 1 (k0 <= 8) bounds the tail");
    }
    // Integer rules over their common denominator d; level-m numerators over q d^m.
    let (rules, d) = int_rules(s);
    let (nums, q) = numerators(p);
    let (full, level) = refine_whole(&rules, t, nums, steps as usize);
    // The tail beyond level n + L from the last whole level m, measured exactly:
    // Σ_{j≥n+L} ‖Δf^j‖ ≤ ‖Δf^m‖ Σ_{i≥n+L−m} ‖S^i‖.
    let dm = BigRational::new(periodic_diff(&full), &q * num_traits::pow(d.clone(), level));
    let tail = gamma(s)
        * dm
        * sound_tail
            .sharp_tail(8, (deepest - level) as u64)
            .expect("contractive");
    // Windows of the periodic level, the largest differences first, followed to level n; each
    // refined L levels and measured inside it. F^n at fine relative index r is
    // ((2^sh − ρ) c_i + ρ c_{i+1}) / (q d^n 2^sh), i = r >> sh; F^{n+L} = f_r / (q d^{n+L}).
    // Common denominator q d^{n+L} 2^sh.
    let windows = follow_windows(
        &rules,
        t,
        &full,
        level,
        steps as usize,
        window_score,
        WINDOW_FINAL,
    );
    let dl = num_traits::pow(d.clone(), sh);
    let ml = num_traits::pow(BigInt::from(m), sh);
    let mut best = BigInt::zero();
    for w in &windows {
        let (fine, coarse) = window_pair(&rules, t, w, sh);
        for (x, c) in fine.iter().zip(coarse) {
            let diff = (x * &ml - c * &dl).abs();
            if diff > best {
                best = diff;
            }
        }
    }
    let den = q * num_traits::pow(d, deepest) * ml;
    DepthReading::windows(
        steps,
        deepest,
        BigRational::new(best, den) - &tail,
        eps,
        format!(
            "too large to refine whole: {WINDOW_FINAL} windows refined exactly to level {deepest} (a lower bound only)"
        ),
    )
}

/// The surface twin of [`windowed_reading`] for the rank-one field `g ⊗ v` (both closed, in
/// `R^1`): each factor is refined whole while small (level `m`), then followed in windows (by
/// largest difference and by largest value, [`SURFACE_WINDOW_FINAL`] of each) to level `n` and
/// refined [`SURFACE_WINDOW_LEVELS`] more; `E` is the largest `|G^{n+L}_a V^{n+L}_b − G^n(x_a) V^n(y_b)|` over
/// the window pairs' vertices (convex hull per window pair, as in the module docs). The tail
/// beyond `M = n + L` is the sound surface factor at the rigorous `‖Δ^1 f^M‖ ≤ ‖Δg^m‖ D_{M−m}
/// ‖v^m‖ F_{M−m}` and `‖Δ^2 f^M‖ ≤ ‖g^m‖ F_{M−m} ‖Δv^m‖ D_{M−m}` (`D`, `F` bounded by products
/// of the eight sound constants; `D = G` is the difference operator's norm, `F` the scheme's)
/// times `Σ_j s_j` of the sound `F_j G_j`. A lower bound only: "refuted" or "inconclusive".
pub fn windowed_surface_reading(
    s: &Scheme,
    field: &(Polygon<BigRational>, Polygon<BigRational>),
    steps: u64,
    eps: &BigRational,
) -> DepthReading {
    if let Some(r) = too_deep(steps) {
        return r;
    }
    let none = |why: &str| DepthReading::not_measured(steps, why.into());
    let Ok(c) = surface_constants(s, Mode::Sound, 8) else {
        return none("no sound constants");
    };
    let Some(sum) = (1..=8)
        .filter_map(|k| SoundTail::new(c.iter().map(|x| x.fg.0.clone()).collect()).sharp_tail(k, 0))
        .min()
    else {
        return none("no sound F_k G_k < 1 (k <= 8) bounds the tail");
    };
    let fs: Vec<BigRational> = c.iter().map(|x| x.f.0.clone()).collect();
    let gs: Vec<BigRational> = c.iter().map(|x| x.g.0.clone()).collect();
    let (t, n) = (s.t(), steps as usize);
    let sh = window_levels(s.arity(), SURFACE_WINDOW_LEVELS);
    let (rules, d) = int_rules(s);
    let (gp, qg) = numerators(&field.0);
    let (vp, qv) = numerators(&field.1);
    let (g_full, mg) = refine_whole(&rules, t, gp, n);
    let (v_full, mv) = refine_whole(&rules, t, vp, n);
    // Rigorous sizes at level M from the whole levels m.
    let m_big = n + sh;
    let over =
        |x: BigInt, q: &BigInt, m: usize| BigRational::new(x, q * num_traits::pow(d.clone(), m));
    let dg = over(periodic_diff(&g_full), &qg, mg) * power_bound(&gs, m_big - mg);
    let gsup = over(window_sup(&g_full), &qg, mg) * power_bound(&fs, m_big - mg);
    let dv = over(periodic_diff(&v_full), &qv, mv) * power_bound(&gs, m_big - mv);
    let vsup = over(window_sup(&v_full), &qv, mv) * power_bound(&fs, m_big - mv);
    let tail = sound_surface_factor(s, &(&dg * &vsup), &(&gsup * &dv)) * sum;
    // Windows of each factor, by largest difference and by largest value.
    let pick = |full: &[BigInt], m: usize| {
        let k = SURFACE_WINDOW_FINAL;
        let mut w = follow_windows(&rules, t, full, m, n, window_score, k);
        w.extend(follow_windows(&rules, t, full, m, n, window_sup, k));
        w.into_iter()
            .map(|w| window_pair(&rules, t, &w, sh))
            .collect::<Vec<_>>()
    };
    let gw = pick(&g_full, mg);
    let vw = pick(&v_full, mv);
    // G^M V^M − G^n V^n over the common denominator qg qv d^{2M} m^{2 sh}:
    // gF vF m^{2 sh} − gU vU d^{2 sh}.
    let x = num_traits::pow(BigInt::from(s.arity()), 2 * sh);
    let y = num_traits::pow(d.clone(), 2 * sh);
    let mut best = BigInt::zero();
    for (vf, vu) in &vw {
        let h = hull(vf.iter().cloned().zip(vu.iter().cloned()).collect());
        for (gf, gu) in &gw {
            best = best.max(max_over_hull(gf.iter().zip(gu), &h, &x, &y));
        }
    }
    let den = qg * qv * num_traits::pow(d, 2 * m_big) * &x;
    DepthReading::windows(
        steps,
        m_big,
        BigRational::new(best, den) - &tail,
        eps,
        format!(
            "too large to refine whole: {} window pairs refined exactly to level {m_big} (a lower bound only)",
            gw.len() * vw.len()
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets::preset;
    use crate::verify::reading::{ReadingMethod, measure_reading, measure_surface_reading};
    use crate::verify::scaled_field;
    use crate::worst_case::{scaled, worst_polygon};

    fn q(n: i64, d: i64) -> BigRational {
        BigRational::new(n.into(), d.into())
    }

    /// The windowed reading's lower end, checked to lie below the full reading's upper end.
    fn lower_within(name: &str, full: &DepthReading, win: DepthReading) -> BigRational {
        assert_eq!(
            (full.method, win.method),
            (ReadingMethod::Full, ReadingMethod::Windows),
            "{name}"
        );
        let lo = win.error_lower.unwrap().0;
        assert!(lo <= full.error_upper.as_ref().unwrap().0, "{name}");
        lo
    }

    #[test]
    fn windows_give_a_lower_bound_within_the_full_enclosure() {
        // Where the whole polygon fits, the windowed lower bound lies below the full upper end,
        // and for Chaikin (whose worst case is a zigzag everywhere) it is close to the full
        // lower end.
        // Ternary and quaternary schemes too: windows of m (w − t) points (issue 12).
        for (name, steps) in [
            ("chaikin", 7u64),
            ("dfh4", 6),
            ("bspline3", 7),
            ("hids4", 4),
            ("ternary-bspline3", 4),
            ("dfh4-quaternary", 3),
        ] {
            let s = preset(name).unwrap().scheme::<&str>(&[]).unwrap();
            let p = scaled(&worst_polygon(&s, 3).unwrap().polygon, &q(1, 10));
            let eps = q(1, 1_000_000_000);
            let full = measure_reading(&s, &p, steps, &eps, 1 << 16);
            let lo = lower_within(name, &full, windowed_reading(&s, &p, steps, &eps));
            if name == "chaikin" {
                let flo = full.error_lower.unwrap().0;
                assert!(lo.is_positive() && &lo * q(2, 1) >= flo, "{name}");
            }
            if s.arity() > 2 {
                // Not vacuous: the m-ary windows see a positive distance to the limit.
                assert!(lo.is_positive(), "{name}");
            }
        }
    }

    #[test]
    fn surface_windows_give_a_lower_bound_within_the_full_enclosure() {
        for (name, steps) in [("chaikin", 5u64), ("dfh4", 4), ("hids4", 2)] {
            let s = preset(name).unwrap().scheme::<&str>(&[]).unwrap();
            let field = scaled_field(&s, 2, &[q(1, 10), q(1, 10), q(1, 10)]).unwrap();
            let eps = q(1, 1_000_000_000);
            let tail = SoundTail::new(
                surface_constants(&s, Mode::Sound, 8)
                    .unwrap()
                    .into_iter()
                    .map(|c| c.fg.0)
                    .collect(),
            );
            let sum = (1..=8).filter_map(|k| tail.sharp_tail(k, 0)).min();
            let full = measure_surface_reading(&s, &field, sum.as_ref(), steps, &eps, 1 << 12);
            let win = windowed_surface_reading(&s, &field, steps, &eps);
            assert!(lower_within(name, &full, win).is_positive(), "{name}");
        }
    }
}
