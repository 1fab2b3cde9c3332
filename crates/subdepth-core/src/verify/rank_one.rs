//! The rank-one field `f_{i,j} = g_i v_j` of the surface checks (eq. 5 on `g ⊗ v` is
//! `S^k g ⊗ S^k v`), and `‖F^L − F^n‖∞` of its bilinear interpolants computed exactly through a
//! convex hull (see the parent module's docs).

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

use super::VerifyError;
use crate::refine::Polygon;
use crate::scheme::Scheme;
use crate::worst_case::{WorstField, scaled, worst_field};

/// The two factors `g`, `v` of a rank-one worst-case field as closed curves in `R^1`.
pub(super) fn factors(
    w: &WorstField,
    k0: usize,
) -> Result<(Polygon<BigRational>, Polygon<BigRational>), VerifyError> {
    let curve = |xs: &[BigRational]| {
        Polygon::new(xs.iter().map(|x| vec![x.clone()]).collect(), true)
            .map_err(|source| VerifyError::Refine { k0, source })
    };
    Ok((curve(&w.g)?, curve(&w.v.values)?))
}

/// The rank-one worst-case field of one `k0` as two closed curves, scaled by the largest `λ`
/// with `‖Δ^t (λ f)‖∞ ≤ β_t` for `t = 1, 2, 3` (`f = g ⊗ v`; `Δ^3` is `Δ^1` shifted, so
/// `‖Δ^3 f‖ = ‖Δ^1 f‖`): the field then satisfies the hypothesis of a depth claim (Theorem 6)
/// for `β1, β2, β3`.
pub(crate) fn scaled_field(
    s: &Scheme,
    k0: usize,
    betas: &[BigRational; 3],
) -> Result<(Polygon<BigRational>, Polygon<BigRational>), VerifyError> {
    let (g, v) = factors(&worst_field(s, k0)?, k0)?;
    let d1 = g.diff_norm() * sup(&v);
    let d2 = sup(&g) * v.diff_norm();
    let lambda = [(&betas[0], &d1), (&betas[1], &d2), (&betas[2], &d1)]
        .into_iter()
        .filter(|(_, d)| d.is_positive())
        .map(|(b, d)| b / d)
        .min()
        .unwrap_or_else(BigRational::zero);
    Ok((scaled(&g, &lambda), v))
}

/// `‖p‖∞` of a polygon's points.
pub(super) fn sup(p: &Polygon<BigRational>) -> BigRational {
    p.points
        .iter()
        .flatten()
        .map(|x| x.abs())
        .max()
        .unwrap_or_else(BigRational::zero)
}

/// A scalar polygon's values as integer numerators over one common denominator.
pub(super) fn numerators(p: &Polygon<BigRational>) -> (Vec<BigInt>, BigInt) {
    use num_integer::Integer;
    let den = p
        .points
        .iter()
        .fold(BigInt::one(), |l, x| l.lcm(x[0].denom()));
    let nums = p
        .points
        .iter()
        .map(|x| x[0].numer() * (&den / x[0].denom()))
        .collect();
    (nums, den)
}

/// The level-`n` closed polygon with numerators `c` read at the level-`n + sh` vertices of an
/// m-ary refinement (`w = m^sh` per edge): numerators over `den · m^sh`.
fn upsampled(c: &[BigInt], w: u64) -> Vec<BigInt> {
    let n = c.len();
    let mut out = Vec::with_capacity(n * w as usize);
    for i in 0..n {
        let (a, b) = (&c[i], &c[(i + 1) % n]);
        for r in 0..w {
            out.push(a * BigInt::from(w - r) + b * BigInt::from(r));
        }
    }
    out
}

/// The vertices of the convex hull of `pts` (Andrew's monotone chain, exact).
pub(super) fn hull(mut pts: Vec<(BigInt, BigInt)>) -> Vec<(BigInt, BigInt)> {
    pts.sort();
    pts.dedup();
    if pts.len() <= 2 {
        return pts;
    }
    let cross = |o: &(BigInt, BigInt), a: &(BigInt, BigInt), b: &(BigInt, BigInt)| {
        (&a.0 - &o.0) * (&b.1 - &o.1) - (&a.1 - &o.1) * (&b.0 - &o.0)
    };
    let chain = |it: &mut dyn Iterator<Item = &(BigInt, BigInt)>| {
        let mut h: Vec<(BigInt, BigInt)> = Vec::new();
        for p in it {
            while h.len() >= 2 && !cross(&h[h.len() - 2], &h[h.len() - 1], p).is_positive() {
                h.pop();
            }
            h.push(p.clone());
        }
        h.pop();
        h
    };
    let mut lower = chain(&mut pts.iter());
    let upper = chain(&mut pts.iter().rev());
    lower.extend(upper);
    lower
}

/// `max |α_a p − β_a q|` over the pairs `(α_a, β_a) = (a x, b y)` of `rows` and the vertices
/// `(p, q)` of the convex hull `h` of the column points: the largest `|G^L_a V^L_b − G^n(x_a) V^n(y_b)|` (times a common denominator),
/// attained at a hull vertex since it is linear in `(V^L_b, V^n(y_b))`.
pub(super) fn max_over_hull<'a>(
    rows: impl Iterator<Item = (&'a BigInt, &'a BigInt)>,
    h: &[(BigInt, BigInt)],
    x: &BigInt,
    y: &BigInt,
) -> BigInt {
    let mut best = BigInt::zero();
    for (a, b) in rows {
        let (alpha, beta) = (a * x, b * y);
        for (p, q) in h {
            let d = (&alpha * p - &beta * q).abs();
            if d > best {
                best = d;
            }
        }
    }
    best
}

/// `‖F^L − F^n‖∞` at the level-`L` vertices for the rank-one `F^k = G^k ⊗ V^k` (module docs),
/// exactly, in integers over one denominator.
pub(super) fn rank_one_distance(
    gn: &Polygon<BigRational>,
    gl: &Polygon<BigRational>,
    vn: &Polygon<BigRational>,
    vl: &Polygon<BigRational>,
    m: usize,
    sh: usize,
) -> BigRational {
    let (gn, dgn) = numerators(gn);
    let (gl, dgl) = numerators(gl);
    let (vn, dvn) = numerators(vn);
    let (vl, dvl) = numerators(vl);
    // G^L_a V^L_b − G^n(x_a) V^n(y_b) = (A P X − B Q Y) / (dgl dvl X), X = dgn dvn (m^sh)².
    // (The levels were refined, so `m^sh` points per edge fit in memory and in a u64.)
    let w = (m as u64).pow(sh as u32);
    let x: BigInt = &dgn * &dvn * BigInt::from(w) * BigInt::from(w);
    let y = &dgl * &dvl;
    let gu = upsampled(&gn, w);
    let h = hull(vl.into_iter().zip(upsampled(&vn, w)).collect());
    let best = max_over_hull(gl.iter().zip(&gu), &h, &x, &y);
    BigRational::new(best, y * x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets::preset;
    use crate::refine::refine;

    fn q(n: i64, d: i64) -> BigRational {
        BigRational::new(n.into(), d.into())
    }

    #[test]
    fn rank_one_distance_is_the_brute_force_maximum() {
        // ‖F^L − F^n‖ over all pairs of level-L vertices, by brute force, against the hull.
        for name in ["chaikin", "dfh4", "dlm3"] {
            let s = preset(name).unwrap().scheme::<&str>(&[]).unwrap();
            let (g, v) = scaled_field(&s, 2, &[q(1, 3), q(1, 3), q(1, 3)]).unwrap();
            let (gl, vl) = (refine(&s, &g, 3).unwrap(), refine(&s, &v, 3).unwrap());
            for n in 0..3 {
                let sh = 3 - n;
                let lin = |c: &Polygon<BigRational>, m: usize| {
                    let len = c.points.len();
                    let (i, r) = (m >> sh, (m & ((1 << sh) - 1)) as i64);
                    let w = q(r, 1 << sh);
                    &c.points[i % len][0] * (q(1, 1) - &w) + &c.points[(i + 1) % len][0] * w
                };
                let mut brute = BigRational::zero();
                for (a, x) in gl[3].points.iter().enumerate() {
                    for (b, y) in vl[3].points.iter().enumerate() {
                        let d = (&x[0] * &y[0] - lin(&gl[n], a) * lin(&vl[n], b)).abs();
                        brute = brute.max(d);
                    }
                }
                assert_eq!(
                    rank_one_distance(&gl[n], &gl[3], &vl[n], &vl[3], 2, sh),
                    brute,
                    "{name} n = {n}"
                );
            }
        }
    }
}
