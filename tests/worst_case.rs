//! Sound-mode `D_{k0}` is attained: a polygon built from the signs of the worst residue class of
//! the true difference operator, refined for real with rule (1) in exact arithmetic, has
//! `max|Δf^{k0}| / max|Δf^0| = D_{k0}` exactly; and no polygon exceeds it.
//!
//! This fails if the sound operator were the wrong one (e.g. the eq-4 mask): for the 3-point
//! scheme the eq-4 value `1079/2048` at k0 = 4 is exceeded.

use num_rational::BigRational;
use num_traits::{One, Signed, Zero};
use proptest::prelude::*;
use subdepth_core::constants::curve_constants;
use subdepth_core::difference::eq7_d_mask;
use subdepth_core::presets::PRESETS;
use subdepth_core::{Mode, Scheme};
use subdepth_tests::{k_fold_mask, max_difference, refine_open};

/// Builds the worst open polygon for level `k` and residue `r` of the eq-7 mask, refines it `k`
/// times and returns `max|Δf^k| / max|Δf^0|`.
fn attained_ratio(s: &Scheme, k: usize, r: u64) -> BigRational {
    let t = s.t();
    let d7 = eq7_d_mask(s);
    let c = k_fold_mask(&d7, k);
    let m = 1usize << k;
    let off = 2 * t * (m - 1);
    // (S^k u)_J = Σ_n C_{J + off − 2^k n} u_n; choose J with J + off ≡ r and every class entry
    // at a non-negative n.
    let mut j = (c.len() + m).saturating_sub(off);
    while (j + off) % m != r as usize {
        j += 1;
    }
    let n_max = (j + off) / m;
    let mut u: Vec<BigRational> = (0..=n_max + t + 2)
        .map(|n| {
            let idx = (j + off) as i64 - (m * n) as i64;
            if idx >= 0 && (idx as usize) < c.len() && c[idx as usize].is_negative() {
                -BigRational::one()
            } else {
                BigRational::one()
            }
        })
        .collect();
    // Long enough that Δf^k_J exists at level k.
    loop {
        let mut len = u.len() + 1;
        for _ in 0..k {
            len = 2 * (len.saturating_sub(t));
        }
        if len > j + 1 {
            break;
        }
        u.push(BigRational::one());
    }
    let mut f = vec![BigRational::zero()];
    for x in &u {
        let next = f.last().unwrap() + x;
        f.push(next);
    }
    let before = max_difference(&f);
    for _ in 0..k {
        f = refine_open(s.a0(), s.a1(), &f);
    }
    let at_j = (&f[j + 1] - &f[j]).abs();
    let all = max_difference(&f);
    assert_eq!(at_j, all, "the chosen index attains the max");
    all / before
}

#[test]
fn every_preset_attains_its_sound_constants() {
    // The binary reference refinement (m-ary presets: tests/mary_soundness.rs).
    for p in PRESETS.iter().filter(|p| p.arity() == 2) {
        let s = p.scheme::<&str>(&[]).unwrap();
        for c in curve_constants(&s, Mode::Sound, 6).unwrap() {
            assert_eq!(
                attained_ratio(&s, c.k0, c.residue),
                c.d.0,
                "{} k0 = {}",
                p.name,
                c.k0
            );
        }
    }
}

#[test]
fn the_paper_constants_of_the_3_point_scheme_are_exceeded() {
    let s = subdepth_core::presets::preset("dlm3")
        .unwrap()
        .scheme::<&str>(&[])
        .unwrap();
    let paper = curve_constants(&s, Mode::Paper, 5).unwrap();
    let sound = curve_constants(&s, Mode::Sound, 5).unwrap();
    for k in [4usize, 5] {
        let attained = attained_ratio(&s, k, sound[k - 1].residue);
        assert!(attained > paper[k - 1].d.0, "k0 = {k}");
    }
    assert_eq!(
        attained_ratio(&s, 4, sound[3].residue),
        subdepth_core::expr::parse_value("39/64").unwrap()
    );
}

fn scheme_strategy() -> impl Strategy<Value = Scheme> {
    (1usize..=3).prop_flat_map(|t| {
        let r = || proptest::collection::vec((-24i64..=24, 1i64..=8), t);
        (r(), r()).prop_map(|(x, y)| {
            let rule = |v: Vec<(i64, i64)>| {
                let mut v: Vec<BigRational> = v
                    .into_iter()
                    .map(|(n, d)| BigRational::new(n.into(), d.into()))
                    .collect();
                let s: BigRational = v.iter().sum();
                v.push(BigRational::one() - s);
                v
            };
            Scheme::new(rule(x), rule(y), subdepth_core::Pad::Refuse).unwrap()
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn random_schemes_attain_their_sound_constants(s in scheme_strategy(), k in 1usize..=4) {
        let c = curve_constants(&s, Mode::Sound, k).unwrap();
        let last = c.last().unwrap();
        prop_assert_eq!(attained_ratio(&s, k, last.residue), last.d.0.clone());
    }

    /// No polygon beats the sound constant: random open polygons refined for real.
    #[test]
    fn random_polygons_never_exceed_the_sound_constant(
        s in scheme_strategy(),
        pts in proptest::collection::vec(-50i64..=50, 12..24),
        k in 1usize..=4,
    ) {
        let d = curve_constants(&s, Mode::Sound, k).unwrap();
        let mut f: Vec<BigRational> = pts.into_iter().map(|x| BigRational::from_integer(x.into())).collect();
        let before = max_difference(&f);
        prop_assume!(!before.is_zero());
        for level in 1..=k {
            f = refine_open(s.a0(), s.a1(), &f);
            if f.len() < 2 { break; }
            prop_assert!(max_difference(&f) <= &d[level - 1].d.0 * &before, "level {}", level);
        }
    }
}
