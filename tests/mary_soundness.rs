//! Issue 12: refinement, worst cases and the sound constants for schemes of every arity, checked
//! against the slow m-ary reference (`subdepth_tests::mary_reference`), never against the core's
//! own output:
//! - the core's open refinement (curves, eq. 1 with m rules; grids, eq. 5's tensor product) equals
//!   the reference's, and closed refinement equals the open refinement of the periodic extension;
//! - for m = 3, 4 every sound `D_k` is attained by the core's worst-case polygon refined exactly
//!   (the ratio `‖Δf^k‖ / ‖Δf^0‖` equals the reference's `D_k`), every sound `F_k G_k` by the
//!   core's worst field, and random polygons (open and closed) never exceed `D_k`;
//! - the measurements of real m-ary refinements keep Theorem 1 (`‖F^{k+1} − F^k‖ ≤ γ ‖Δf^k‖`,
//!   with the parameters `i / m^k`), for curves and grids, and their limit enclosures are
//!   ordered;
//! - the ternary 2-point interpolating scheme `1, 0; 2/3, 1/3; 1/3, 2/3` has `D_k = 3^{-k}`
//!   (it inserts points on the segments, so every difference is a third of its parent).

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Zero};
use proptest::prelude::*;
use subdepth_core::measure::{measure_curve, measure_surface};
use subdepth_core::refine::{Closure, Grid, Polygon, refine, refine_grid};
use subdepth_core::worst_case::{worst_field, worst_polygon};
use subdepth_core::{Pad, Scheme};
use subdepth_tests::mary_reference::{self as reference, MaryScheme};

fn r(n: i64, d: i64) -> BigRational {
    BigRational::new(BigInt::from(n), BigInt::from(d))
}

fn rational(max_den: i64) -> impl Strategy<Value = BigRational> {
    (-(max_den * 2)..=(max_den * 2), 1..=max_den).prop_map(|(n, d)| r(n, d))
}

/// `m` random rules of length `t + 1`, the last entry of each fixing its sum to 1 (eq. 2).
fn rules(m: usize, max_t: usize, max_den: i64) -> impl Strategy<Value = Vec<Vec<BigRational>>> {
    (1..=max_t).prop_flat_map(move |t| {
        proptest::collection::vec(proptest::collection::vec(rational(max_den), t..=t), m..=m)
            .prop_map(|mut rs| {
                for rule in &mut rs {
                    let s: BigRational = rule.iter().sum();
                    rule.push(BigRational::one() - s);
                }
                rs
            })
    })
}

/// The same rules as the core's scheme and as the reference's.
fn both(rs: Vec<Vec<BigRational>>) -> (Scheme, MaryScheme) {
    let s = Scheme::from_rule_vecs(rs.clone(), Pad::Refuse).expect("rules sum to 1");
    (s, MaryScheme::new(rs).expect("rules sum to 1"))
}

fn curve(values: &[BigRational], closed: bool) -> Polygon<BigRational> {
    Polygon::new(values.iter().map(|x| vec![x.clone()]).collect(), closed).unwrap()
}

fn values(p: &Polygon<BigRational>) -> Vec<BigRational> {
    p.points.iter().map(|x| x[0].clone()).collect()
}

/// `m^k ≤ 256`: the reference's full products stay small.
fn small_k(m: usize) -> usize {
    (1..=4).filter(|k| m.pow(*k as u32) <= 256).max().unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// Open curves: `m (n − t)` points per level, each `Σ_j a_e[j] f_{i+j}`, as the reference.
    #[test]
    fn open_refinement_is_the_references(
        rs in (2usize..=5).prop_flat_map(|m| rules(m, 3, 8)),
        extra in 1usize..=6,
        seed in proptest::collection::vec(-6i64..=6, 12),
    ) {
        let (s, mr) = both(rs);
        let n = s.t() + 1 + extra;
        let f: Vec<BigRational> = (0..n).map(|i| r(seed[i % seed.len()], 1)).collect();
        let levels = refine(&s, &curve(&f, false), 2).unwrap();
        let once = reference::refine_open(&mr, &f);
        prop_assert_eq!(once.len(), s.arity() * (n - s.t()));
        prop_assert_eq!(&values(&levels[1]), &once);
        prop_assert_eq!(&values(&levels[2]), &reference::refine_open(&mr, &once));
    }

    /// Closed curves: `m n` points, the open refinement of `f_0 … f_{n−1}, f_0 … f_{t−1}`.
    #[test]
    fn closed_refinement_is_the_periodic_open_one(
        rs in (2usize..=5).prop_flat_map(|m| rules(m, 3, 8)),
        n in 1usize..=7,
        seed in proptest::collection::vec(-6i64..=6, 7),
    ) {
        let (s, mr) = both(rs);
        let f: Vec<BigRational> = (0..n).map(|i| r(seed[i], 1)).collect();
        let closed = refine(&s, &curve(&f, true), 1).unwrap();
        let periodic: Vec<BigRational> = (0..n + s.t()).map(|i| f[i % n].clone()).collect();
        let open = reference::refine_open(&mr, &periodic);
        prop_assert_eq!(closed[1].points.len(), s.arity() * n);
        prop_assert_eq!(values(&closed[1]), open);
    }

    /// Open grids: eq. (5)'s tensor product of two copies of the m-ary scheme, as the reference.
    #[test]
    fn open_grid_refinement_is_the_references(
        rs in (2usize..=4).prop_flat_map(|m| rules(m, 2, 6)),
        seed in proptest::collection::vec(-4i64..=4, 25),
    ) {
        let (s, mr) = both(rs);
        let (rows, cols) = (s.t() + 2, s.t() + 3);
        let p: Vec<Vec<BigRational>> = (0..rows)
            .map(|a| (0..cols).map(|b| r(seed[(a * cols + b) % seed.len()], 1)).collect())
            .collect();
        let g = Grid::new(rows, cols, p.iter().flatten().map(|x| vec![x.clone()]).collect(), Closure::None).unwrap();
        let levels = refine_grid(&s, &g, 1).unwrap();
        let want = reference::refine_grid_open(&mr, &p);
        prop_assert_eq!((levels[1].rows, levels[1].cols), (want.len(), want[0].len()));
        let got: Vec<BigRational> = levels[1].points.iter().map(|x| x[0].clone()).collect();
        let want: Vec<BigRational> = want.into_iter().flatten().collect();
        prop_assert_eq!(got, want);
    }

    /// Every sound `D_k` of arity 3 and 4 is attained by the worst-case polygon refined exactly.
    #[test]
    fn worst_polygon_attains_the_references_sound_d(
        rs in (3usize..=4).prop_flat_map(|m| rules(m, 3, 8)),
        k in 1usize..=4,
    ) {
        let (s, mr) = both(rs);
        let k = k.min(small_k(s.arity()));
        let (d, _) = reference::sound_d(&mr, k).unwrap();
        let w = worst_polygon(&s, k).unwrap();
        prop_assert_eq!(&w.d.0, &d);
        let levels = refine(&s, &w.polygon, k).unwrap();
        prop_assert!(levels[0].diff_norm().is_one());
        prop_assert_eq!(levels[k].diff_norm(), d.clone());
        // At the index the construction names (`off = t m (m^k − 1)/(m − 1)` placed it there).
        let f = values(&levels[k]);
        let j = w.differences.index % f.len();
        let at = &f[(j + 1) % f.len()] - &f[j];
        prop_assert_eq!(num_traits::Signed::abs(&at), d);
    }

    /// No random polygon, open or closed, of arity 3 or 4 exceeds the sound `D_k`.
    #[test]
    fn random_polygons_stay_within_the_references_sound_d(
        rs in (3usize..=4).prop_flat_map(|m| rules(m, 3, 8)),
        k in 1usize..=3,
        closed in any::<bool>(),
        seed in proptest::collection::vec(-9i64..=9, 14),
    ) {
        let (s, mr) = both(rs);
        let k = k.min(small_k(s.arity()));
        let (d, _) = reference::sound_d(&mr, k).unwrap();
        let n = if closed { 5 } else { 14 };
        let f: Vec<BigRational> = (0..n).map(|i| r(seed[i], 1)).collect();
        let p = curve(&f, closed);
        let before = p.diff_norm();
        prop_assume!(!before.is_zero());
        // Open polygons must keep points through k levels.
        let Ok(levels) = refine(&s, &p, k) else { return Ok(()); };
        prop_assume!(levels[k].points.len() >= 2);
        let ratio = levels[k].diff_norm() / before;
        prop_assert!(ratio <= d, "ratio {} above D_{} = {}", ratio, k, d);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 10, ..ProptestConfig::default() })]

    /// Theorem 1 on real m-ary refinements: every measured step `‖F^{k+1} − F^k‖∞` (at the
    /// level-`k+1` vertices, parameters `i / m^{k+1}`) is at most `γ ‖Δf^k‖∞`, open or closed,
    /// curves and grids; the limit enclosures are ordered.
    #[test]
    fn measured_m_ary_steps_keep_theorem_1(
        rs in (3usize..=4).prop_flat_map(|m| rules(m, 3, 8)),
        closed in any::<bool>(),
        seed in proptest::collection::vec(-9i64..=9, 16),
    ) {
        let (s, _) = both(rs);
        let n = if closed { 4 } else { 12 };
        let f: Vec<BigRational> = (0..n).map(|i| r(seed[i], 1)).collect();
        let levels = refine(&s, &curve(&f, closed), 3).unwrap();
        let m = measure_curve(&s, &levels);
        prop_assert!(m.theorem1_violations().is_empty(), "{:?}", m.levels);
        for l in &m.levels {
            if let (Some(lo), Some(hi)) = (&l.limit_lower, &l.limit_upper) {
                prop_assert!(lo.0 <= hi.0);
            }
        }
        let side = if closed { 3 } else { 2 * s.t() + 2 };
        let pts: Vec<Vec<BigRational>> = (0..side * side).map(|i| vec![r(seed[i % 16], 1)]).collect();
        let g = Grid::new(side, side, pts, closed).unwrap();
        let levels = refine_grid(&s, &g, 2).unwrap();
        let m = measure_surface(&s, &levels);
        prop_assert!(m.theorem1_violations().is_empty(), "{:?}", m.levels);
    }

    /// Every sound `F_k G_k` of arity 3 and 4 is attained by the rank-one worst field refined
    /// exactly with eq. (5) (largest first-direction difference, as `G_k = D_k` acts along `i`).
    #[test]
    fn worst_field_attains_the_references_sound_fg(
        rs in (3usize..=4).prop_flat_map(|m| rules(m, 2, 6)),
        k in 1usize..=2,
    ) {
        let (s, mr) = both(rs);
        let fg = reference::sound_fg(&mr, k).unwrap();
        let w = worst_field(&s, k).unwrap();
        prop_assert_eq!(&w.fg.0, &fg);
        let levels = refine_grid(&s, &w.grid(), k).unwrap();
        let before = levels[0].diff_norms()[0].clone();
        prop_assert_eq!(levels[k].diff_norms()[0].clone() / before, fg);
    }
}

/// The ternary 2-point interpolating scheme inserts the points at thirds of each segment, so
/// every difference is a third of its parent: `D_k = 3^{-k}`, attained by every polygon.
#[test]
fn ternary_two_point_contracts_by_a_third_per_level() {
    let s =
        Scheme::parse_rules("1, 0; 2/3, 1/3; 1/3, 2/3", &Default::default(), Pad::Refuse).unwrap();
    for k in 1..=6usize {
        let third_k = r(1, 3i64.pow(k as u32));
        let w = worst_polygon(&s, k).unwrap();
        assert_eq!(w.d.0, third_k, "k = {k}");
        let levels = refine(&s, &w.polygon, k).unwrap();
        assert_eq!(
            levels[k].points.len(),
            w.polygon.points.len() * 3usize.pow(k as u32)
        );
        assert_eq!(levels[k].diff_norm(), third_k, "k = {k}");
    }
    // A closed square: level 1 is the square with its edges cut in thirds.
    let sq = curve(&[r(0, 1), r(3, 1), r(6, 1), r(3, 1)], true);
    let l = refine(&s, &sq, 1).unwrap();
    let want: Vec<BigRational> = [0, 1, 2, 3, 4, 5, 6, 5, 4, 3, 2, 1]
        .iter()
        .map(|x| r(*x, 1))
        .collect();
    assert_eq!(values(&l[1]), want);
}
