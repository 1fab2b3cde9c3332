//! The rate bracket `lower ≤ ρ ≤ upper` (core `rate`): exact for Chaikin, ordered on random
//! masks (with `D_k` from the slow reference), and the lower bound never exceeds the growth of
//! `‖Δf^k‖∞` that a worst-case polygon, refined for real, shows.

use num_rational::BigRational;
use num_traits::pow;
use proptest::prelude::*;
use subdepth_core::Mode;
use subdepth_core::constants::{curve_constants, curve_mask};
use subdepth_core::presets::preset;
use subdepth_core::rate::{RateOptions, rate_bracket, rate_bracket_of_arity};
use subdepth_core::refine::refine;
use subdepth_core::worst_case::worst_polygon;
use subdepth_tests::sup_reference_levels;

fn q(n: i64, d: i64) -> BigRational {
    BigRational::new(n.into(), d.into())
}

/// Chaikin: `D_k = 2^-k` exactly, so `ρ = 1/2`; the bracket is `[1/2, 1/2]` up to the rounding
/// of the trace bound (`L^{1/(n|w|)}`, here below 0.2 %).
#[test]
fn chaikin_bracket_is_one_half() {
    let s = preset("chaikin").unwrap().scheme::<&str>(&[]).unwrap();
    for mode in [Mode::Sound, Mode::Paper] {
        let d = curve_mask(&s, mode);
        let norms = sup_reference_levels(&d, 6);
        assert_eq!(norms[5], q(1, 64));
        let b = rate_bracket(&d, &norms, &RateOptions::default());
        assert_eq!(b.upper.0, q(1, 2), "{mode}");
        assert!(b.lower.0 <= q(1, 2), "{mode}");
        assert!(b.lower.value() > 0.499, "{mode}: {}", b.lower.value());
    }
}

/// For every preset in sound mode, the worst-case polygon of each k (refined exactly) grows its
/// differences by `D_k ≥ ρ^k ≥ lower^k`: the lower bound is below what real polygons show.
#[test]
fn lower_bound_is_below_real_growth() {
    for p in subdepth_core::presets::all_presets() {
        let s = p.scheme::<&str>(&[]).unwrap();
        let norms: Vec<BigRational> = curve_constants(&s, Mode::Sound, 6)
            .unwrap()
            .into_iter()
            .map(|c| c.d.0)
            .collect();
        // Every arity: the bracket of the scheme's own m class maps.
        let b = rate_bracket_of_arity(
            &curve_mask(&s, Mode::Sound),
            s.arity(),
            &norms,
            &RateOptions::default(),
        );
        assert!(b.lower.0 <= b.upper.0, "{}", p.name);
        for k in 1..=6 {
            let w = worst_polygon(&s, k).unwrap();
            let levels = refine(&s, &w.polygon, k).unwrap();
            let growth = levels[k].diff_norm() / levels[0].diff_norm();
            assert!(
                pow(b.lower.0.clone(), k) <= growth,
                "{} k={k}: lower {} but growth^(1/k) = {}",
                p.name,
                b.lower.value(),
                subdepth_core::exact::to_f64(&growth).powf(1.0 / k as f64)
            );
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    /// Random masks (any signs, not only difference masks): lower ≤ upper, with `D_k` from the
    /// slow reference's polynomial products.
    #[test]
    fn lower_below_upper_on_random_masks(
        nums in prop::collection::vec(-16i64..=16, 2..7),
        den in 4i64..=32,
        k_max in 1usize..=5,
    ) {
        let d: Vec<BigRational> = nums.iter().map(|&n| q(n, den)).collect();
        let norms = sup_reference_levels(&d, k_max);
        let b = rate_bracket(&d, &norms, &RateOptions { max_len: 3, power_log2: 5 });
        prop_assert!(b.lower.0 <= b.upper.0, "lower {} > upper {}", b.lower, b.upper);
        // And the upper bound is at least every D_k^{1/k}'s minimum: upper^k ≥ D_k at upper_k.
        prop_assert!(pow(b.upper.0.clone(), b.upper_k) >= norms[b.upper_k - 1]);
    }
}

/// In both modes the class maps are those of the mode's mask: over all words of length k, the
/// largest column sum of `T_{e_k} ⋯ T_{e_1}` is the mode's `D_k` (dlm3, where the modes differ).
#[test]
fn class_maps_give_the_modes_constants() {
    use num_traits::{Signed, Zero};
    use subdepth_core::rate::class_maps;
    let s = preset("dlm3").unwrap().scheme::<&str>(&[]).unwrap();
    for mode in [Mode::Paper, Mode::Sound] {
        let d = curve_mask(&s, mode);
        let maps = class_maps(&d);
        let l = d.len();
        let dk: Vec<BigRational> = curve_constants(&s, mode, 4)
            .unwrap()
            .into_iter()
            .map(|c| c.d.0)
            .collect();
        let mul = |a: &Vec<Vec<BigRational>>, b: &Vec<Vec<BigRational>>| -> Vec<Vec<BigRational>> {
            (0..l)
                .map(|i| {
                    (0..l)
                        .map(|j| (0..l).map(|k| &a[i][k] * &b[k][j]).sum())
                        .collect()
                })
                .collect()
        };
        for k in 1..=4usize {
            let mut best = BigRational::zero();
            for r in 0..(1u32 << k) {
                let mut p = maps[(r & 1) as usize].clone();
                for level in 1..k {
                    p = mul(&maps[((r >> level) & 1) as usize], &p);
                }
                for j in 0..l {
                    let col: BigRational = p.iter().map(|row| row[j].abs()).sum();
                    if col > best {
                        best = col;
                    }
                }
            }
            assert_eq!(best, dk[k - 1], "{mode} k={k}");
        }
    }
    assert_eq!(
        curve_constants(&s, Mode::Paper, 4).unwrap()[3].d.0,
        q(1079, 2048)
    );
}
