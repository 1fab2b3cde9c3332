//! Worst-case polygons and fields: inputs that attain the sound constants exactly.
//!
//! # Curves
//!
//! Rule (1) moves differences by `Δf^{k+1}_{2i+e} = Σ_m b_{e,m} Δf^k_{i+m}` (eq. 3). With the
//! eq-7 mask `d` (`d_{2s+e} = b_{e,t−s}`) one step is `(S u)_J = Σ_n d_{J+2t−2n} u_n`, and `k`
//! steps are `(S^k u)_J = Σ_n C_{J + 2t(2^k−1) − 2^k n} u_n` with `C` the k-fold mask of `d`
//! (eq. 10, symbol `Π_{i<k} d(z^{2^i})`). A level-`k` difference index `J` therefore reads the
//! residue class `r = (J + 2t(2^k − 1)) mod 2^k` of `C`. For the worst class `r` of eq. (15),
//! take `J ≡ r − 2t(2^k−1) (mod 2^k)` and `Δf^0_n = sign(C_{J + 2t(2^k−1) − 2^k n})` (`+1` where
//! `C` is 0): then `Δf^k_J = Σ_q |C_{r + 2^k q}| = D_k` while `‖Δf^0‖∞ = 1`, so the polygon
//! attains the sound `D_k = ‖S^k‖∞` exactly.
//!
//! For a scheme of arity `m` the same holds with `2` replaced by `m`:
//! `Δf^k_J = Σ_n C_{J + off − m^k n} Δf^0_n` with `off = t m (m^k − 1)/(m − 1)`, residues mod
//! `m^k` (`docs/ternary-findings.md`, *Worst case*).
//!
//! The polygon is closed, in `R^1`: its period `P = 2L` (`L` = length of the class) is long
//! enough for the class's window not to wrap onto itself, and the differences outside the window
//! are `∓1` or `0` so that they sum to zero over the period (a closed polygon's must).
//!
//! # Surfaces
//!
//! Under eq. (5) the direction-1 differences `Δ^1_{i,j} = f_{i+1,j} − f_{i,j}` evolve by
//! `S_b ⊗ S_a`. The rank-one field `f_{i,j} = g_i v_j`, with `Δg = u` the worst curve differences
//! for `d` and `v` the worst sequence for the eq-7 mask `f` (the scheme itself), has
//! `Δ^1 f^k = (S_b^k u) ⊗ (S_a^k v)`, which attains `G_k · F_k` at one node, with
//! `‖Δ^1 f^0‖∞ = 1`. So the separate-sup product `F_{k0} G_{k0}` is attained and any smaller
//! number (such as Table 7's shared-`j` value) is not an upper bound.

use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

use crate::constants::{ConstantsError, check_k0_for};
use crate::convolution::{NormsJob, class_coefficients};
use crate::difference::{eq7_d_mask, eq7_f_mask};
use crate::exact::Exact;
use crate::job::Job;
use crate::refine::{Grid, Polygon};
use crate::scheme::Scheme;

/// The largest `k0` for which worst-case inputs are built: the closed polygon has `P · 2^{k0}`
/// points at level `k0`, which must stay below [`crate::refine::MAX_POINTS`] to refine it.
pub const MAX_WORST_K0: usize = 16;

/// A sequence of `±1` (period `period`) that attains the k-fold norm of a mask at one index.
#[derive(Clone, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct WorstSequence {
    /// `k`.
    pub k0: usize,
    /// The worst residue class `r mod m^k` of the k-fold mask (eq. 15; `m = 2` binary).
    pub residue: u64,
    /// The level-`k` index `J` (mod `period · m^k`) where `|(S^k u)_J|` equals the norm.
    pub index: usize,
    /// The values `u_0..u_{P−1}` (one period).
    #[cfg_attr(feature = "serde", serde(serialize_with = "exact_list"))]
    pub values: Vec<BigRational>,
    /// The norm `Σ_q |C_{r + m^k q}|` attained.
    #[cfg_attr(feature = "serde", serde(serialize_with = "exact_one"))]
    pub norm: BigRational,
}

/// A rational serialised as an [`Exact`] (`{"exact", "value"}`).
#[cfg(feature = "serde")]
fn exact_one<S: serde::Serializer>(x: &BigRational, s: S) -> Result<S::Ok, S::Error> {
    serde::Serialize::serialize(&Exact(x.clone()), s)
}

/// Rationals serialised as [`Exact`]s.
#[cfg(feature = "serde")]
fn exact_list<S: serde::Serializer>(xs: &[BigRational], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(xs.iter().map(|x| Exact(x.clone())))
}

fn sign(x: &BigRational) -> BigRational {
    if x.is_negative() {
        -BigRational::one()
    } else {
        BigRational::one()
    }
}

/// The worst residue class `r mod m^{k0}` of the k0-fold mask (eq. 15), its norm
/// `Σ_q |C_{r + m^{k0} q}|` and its coefficients `C_{r + m^{k0} q}`, `q = 0, 1, …`.
fn worst_class(mask: &[BigRational], m: usize, k0: usize) -> (u64, BigRational, Vec<BigRational>) {
    if m == 2 {
        let levels = NormsJob::new(&[mask.to_vec()], k0).finish();
        let l = levels.last().expect("k0 ≥ 1");
        let r = l.argmax[0];
        return (r, l.sup[0].clone(), class_coefficients(mask, k0, r));
    }
    mary_worst_class(mask, m, k0)
}

/// [`worst_class`] for arity `m > 2`: the k0-fold mask `C(z) = Π_{i<k0} d(z^{m^i})` (eq. 10 for
/// arity `m`) by full products on integers over the common denominator (`m^{k0} ≤ 2^16` here,
/// [`max_worst_k0`]), then the class sums; the first residue attaining the largest sum.
fn mary_worst_class(
    mask: &[BigRational],
    m: usize,
    k0: usize,
) -> (u64, BigRational, Vec<BigRational>) {
    use num_bigint::BigInt;
    use num_integer::Integer;
    let den = mask.iter().fold(BigInt::one(), |l, x| l.lcm(x.denom()));
    let ints: Vec<BigInt> = mask
        .iter()
        .map(|x| x.numer() * (&den / x.denom()))
        .collect();
    let mut c = vec![BigInt::one()];
    let mut stride = 1usize;
    for _ in 0..k0 {
        let mut out = vec![BigInt::zero(); c.len() + (ints.len() - 1) * stride];
        for (i, ci) in c.iter().enumerate().filter(|(_, x)| !x.is_zero()) {
            for (n, dn) in ints.iter().enumerate().filter(|(_, x)| !x.is_zero()) {
                out[i + n * stride] += ci * dn;
            }
        }
        c = out;
        stride *= m;
    }
    let big = stride;
    let mut sums = vec![BigInt::zero(); big];
    for (i, ci) in c.iter().enumerate() {
        sums[i % big] += ci.abs();
    }
    let mut r = 0;
    for (i, x) in sums.iter().enumerate() {
        if *x > sums[r] {
            r = i;
        }
    }
    let scale = num_traits::pow(den, k0);
    let class = c
        .iter()
        .skip(r)
        .step_by(big)
        .map(|x| BigRational::new(x.clone(), scale.clone()))
        .collect();
    (r as u64, BigRational::new(sums[r].clone(), scale), class)
}

/// The largest `k0` for which worst-case inputs of a scheme of arity `m ≥ 2` are built: the
/// largest `k` with `m^k ≤ 2^16` (binary: [`MAX_WORST_K0`] = 16; ternary 10; quaternary 8),
/// since the closed polygon has `P · m^{k0}` points at level `k0`.
///
/// ```
/// use subdepth_core::worst_case::max_worst_k0;
/// assert_eq!([2, 3, 4, 5].map(max_worst_k0), [16, 10, 8, 6]);
/// ```
pub fn max_worst_k0(m: usize) -> usize {
    let mut k = 0;
    let mut p = 1usize;
    while m >= 2 && p.saturating_mul(m) <= 1 << MAX_WORST_K0 {
        p *= m;
        k += 1;
    }
    k
}

/// The worst sequence for the k0-fold operator
/// `(S^{k0} u)_J = Σ_n C_{J + off − m^{k0} n} u_n`, `off = t m (m^{k0} − 1)/(m − 1)`
/// (binary: `2t(2^{k0}−1)`), of an eq-7 mask (length `m(t+1)`) of arity `m`; with `balance`, the
/// values outside the window make the period sum to 0 (needed for differences of a closed
/// polygon).
fn worst_sequence(
    mask: &[BigRational],
    t: usize,
    m: usize,
    k0: usize,
    balance: bool,
) -> WorstSequence {
    let (r, norm, c) = worst_class(mask, m, k0);
    let len = c.len().max(1);
    let period = if balance { 2 * len } else { len };
    let big = (m as i128).pow(k0 as u32);
    let shift = t as i128 * m as i128 * (big - 1) / (m as i128 - 1);
    let j = (r as i128 - shift).rem_euclid(big);
    let base = (j + shift - r as i128) / big; // n = base − q reads C_{r + m^k q}
    let mut values = vec![BigRational::zero(); period];
    let mut used = vec![false; period];
    let mut sum = BigRational::zero();
    for (q, cq) in c.iter().enumerate() {
        let n = (base - q as i128).rem_euclid(period as i128) as usize;
        values[n] = sign(cq);
        used[n] = true;
        sum += &values[n];
    }
    if balance {
        // Σ over the window is an integer s with |s| ≤ len ≤ free slots: put −sign(s) in |s| of them.
        let fill = -sign(&sum);
        let mut left = sum.abs();
        for (v, u) in values.iter_mut().zip(&used) {
            if !*u && left.is_positive() {
                *v = fill.clone();
                left -= BigRational::one();
            }
        }
    } else {
        for (v, u) in values.iter_mut().zip(&used) {
            if !*u {
                *v = BigRational::one();
            }
        }
    }
    WorstSequence {
        k0,
        residue: r,
        index: j as usize,
        values,
        norm,
    }
}

/// Checks `k0` for the worst-case inputs of `s` ([`check_k0_for`], then [`max_worst_k0`] of its
/// arity) and returns the arity.
fn check_worst_k0(s: &Scheme, k0: usize) -> Result<usize, ConstantsError> {
    let m = s.arity();
    check_k0_for(k0, m)?;
    if k0 > max_worst_k0(m) {
        if m == 2 {
            return Err(ConstantsError::BadK0(k0));
        }
        return Err(ConstantsError::BadK0Arity {
            k0,
            arity: m,
            max: max_worst_k0(m),
        });
    }
    Ok(m)
}

/// A worst-case closed polygon (see the module docs).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct WorstPolygon {
    /// The sequence of level-0 differences and where it attains the norm.
    pub differences: WorstSequence,
    /// The closed polygon in `R^1`: `f_0 = 0`, `f_{n+1} = f_n + u_n`.
    pub polygon: Polygon<BigRational>,
    /// The sound `D_{k0}` (eq. 15 on the eq-7 `d`) it attains.
    pub d: Exact,
}

/// The closed polygon that attains the sound `D_{k0}` exactly: `‖Δf^{k0}‖∞ / ‖Δf^0‖∞ = D_{k0}`.
///
/// ```
/// use subdepth_core::{presets::preset, refine::refine, worst_case::worst_polygon};
/// let s = preset("dlm3").unwrap().scheme::<&str>(&[]).unwrap();
/// let w = worst_polygon(&s, 4).unwrap();
/// assert_eq!(w.d.to_string(), "39/64"); // the paper's Table 1 prints 1079/2048 ≈ 0.52686
/// let levels = refine(&s, &w.polygon, 4).unwrap();
/// assert_eq!(levels[4].diff_norm(), w.d.0);
/// ```
pub fn worst_polygon(s: &Scheme, k0: usize) -> Result<WorstPolygon, ConstantsError> {
    let m = check_worst_k0(s, k0)?;
    let u = worst_sequence(&eq7_d_mask(s), s.t(), m, k0, true);
    let polygon = Polygon {
        points: cumulative(&u.values).into_iter().map(|x| vec![x]).collect(),
        closed: true,
    };
    Ok(WorstPolygon {
        d: Exact(u.norm.clone()),
        differences: u,
        polygon,
    })
}

/// `f_0 = 0`, `f_{n+1} = f_n + u_n` for `n < P − 1` (the last difference closes the polygon).
fn cumulative(u: &[BigRational]) -> Vec<BigRational> {
    let mut f = Vec::with_capacity(u.len());
    let mut acc = BigRational::zero();
    for x in u {
        f.push(acc.clone());
        acc += x;
    }
    f
}

/// The rank-one field `f_{i,j} = g_i v_j` that attains `F_{k0} · G_{k0}` (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct WorstField {
    /// `u = Δg`: worst for the eq-7 `d` (period `rows`, sums to 0).
    pub u: WorstSequence,
    /// `v`: worst for the eq-7 `f`, the scheme itself (period `cols`).
    pub v: WorstSequence,
    /// `g`, the cumulative sums of `u` (`g_0 = 0`).
    pub g: Vec<BigRational>,
    /// `F_{k0}` (eq. 21), attained by `v`.
    pub f: Exact,
    /// `G_{k0}` (eq. 22), attained by `u`.
    pub g_norm: Exact,
    /// `F_{k0} · G_{k0}`, attained by `Δ^1` of the field.
    pub fg: Exact,
}

impl WorstField {
    /// The closed grid `f_{i,j} = g_i v_j` (`rows × cols`, in `R^1`).
    pub fn grid(&self) -> Grid<BigRational> {
        let mut points = Vec::with_capacity(self.g.len() * self.v.values.len());
        for gi in &self.g {
            for vj in &self.v.values {
                points.push(vec![gi * vj]);
            }
        }
        Grid {
            rows: self.g.len(),
            cols: self.v.values.len(),
            points,
            closed: crate::refine::Closure::Both,
        }
    }

    /// The level-`k0` node `(J1, J2)` where `|Δ^1 f^{k0}|` equals `F_{k0} G_{k0}`.
    pub fn index(&self) -> (usize, usize) {
        (self.u.index, self.v.index)
    }
}

/// The rank-one field that attains the sound surface constant `F_{k0} G_{k0}`.
///
/// ```
/// use subdepth_core::{presets::preset, refine::refine_grid, worst_case::worst_field};
/// let s = preset("dfh4").unwrap().scheme::<&str>(&[]).unwrap();
/// let w = worst_field(&s, 2).unwrap();
/// let levels = refine_grid(&s, &w.grid(), 2).unwrap();
/// assert_eq!(levels[2].diff_norms()[0], w.fg.0); // above Table 7's 0.40902
/// assert!(w.fg.value() > 0.40902);
/// ```
pub fn worst_field(s: &Scheme, k0: usize) -> Result<WorstField, ConstantsError> {
    let m = check_worst_k0(s, k0)?;
    let u = worst_sequence(&eq7_d_mask(s), s.t(), m, k0, true);
    let v = worst_sequence(&eq7_f_mask(s), s.t(), m, k0, false);
    let fg = &u.norm * &v.norm;
    Ok(WorstField {
        g: cumulative(&u.values),
        f: Exact(v.norm.clone()),
        g_norm: Exact(u.norm.clone()),
        fg: Exact(fg),
        u,
        v,
    })
}

/// Scales a polygon by `c` (a worst-case polygon with `‖Δf^0‖∞ = c`).
pub fn scaled(p: &Polygon<BigRational>, c: &BigRational) -> Polygon<BigRational> {
    Polygon {
        points: p
            .points
            .iter()
            .map(|q| q.iter().map(|x| x * c).collect())
            .collect(),
        closed: p.closed,
    }
}
