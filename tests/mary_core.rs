//! The core's m-ary constants (issue 12) against the slow exact reference
//! `subdepth_tests::mary_reference` (full masks by polynomial products, residue sums mod m^k):
//! - random masks of arity 2-5: sound and paper `D_k`, `F_k`, `G_k`, sound `F_k G_k` and the
//!   shared-residue value equal the reference exactly, and the core's difference rules and
//!   masks equal the reference's (eq. 3 for arity m, division by `1 + … + z^{m−1}`);
//! - the ternary 2-point interpolating scheme gives `D_k = 3^-k` in both modes;
//! - bad rules (different lengths without pad, one rule, a rule not summing to 1, an empty rule)
//!   are refused by the core with an error naming the rule;
//! - every m-ary preset is a valid scheme whose rules the reference accepts, and its constants
//!   equal the reference's.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, pow};
use proptest::prelude::*;
use subdepth_core::constants::{ConstantsJob, Which, curve_constants, surface_constants};
use subdepth_core::difference::{
    difference_by_division, difference_rule_vecs, eq4_mask, eq7_d_mask, eq7_f_mask,
};
use subdepth_core::presets::MARY_PRESETS;
use subdepth_core::{Job, Mode, Pad, Scheme};
use subdepth_tests::mary_reference::{
    MaryScheme, difference_mask, difference_rules, paper_d, paper_mask, shared_reference, sound_d,
    sound_f, symbol,
};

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

fn arity_rules(max_t: usize, max_den: i64) -> impl Strategy<Value = Vec<Vec<BigRational>>> {
    (2usize..=5).prop_flat_map(move |m| rules(m, max_t, max_den))
}

/// The largest k with m^k ≤ 256: the reference's full masks stay small.
fn k_cap(m: usize) -> usize {
    let mut k = 0;
    while m.pow(k as u32 + 1) <= 256 {
        k += 1;
    }
    k
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]

    /// The core's curve and surface constants of a random scheme of arity 2-5 equal the slow
    /// reference's, in both modes, for every k0 up to m^k0 ≤ 256.
    #[test]
    fn m_ary_constants_equal_the_reference(rs in arity_rules(3, 9)) {
        let m = rs.len();
        let s = Scheme::from_rule_vecs(rs.clone(), Pad::Refuse).unwrap();
        let reference = MaryScheme::new(rs).unwrap();
        let k = k_cap(m).min(4);
        let sound = ConstantsJob::new(&s, Mode::Sound, k, Which::Both).unwrap().finish();
        let paper = ConstantsJob::new(&s, Mode::Paper, k, Which::Both).unwrap().finish();
        prop_assert_eq!(sound.arity, m);
        for level in 1..=k {
            let (d, _) = sound_d(&reference, level).unwrap();
            prop_assert_eq!(&sound.curve[level - 1].d.0, &d, "sound D_{} m={}", level, m);
            let (dp, _) = paper_d(&reference, level);
            prop_assert_eq!(&paper.curve[level - 1].d.0, &dp, "paper D_{} m={}", level, m);
            let f = sound_f(&reference, level);
            for c in [&sound, &paper] {
                let sc = &c.surface[level - 1];
                prop_assert_eq!(&sc.f.0, &f, "F_{} m={}", level, m);
                prop_assert_eq!(&sc.g.0, &d, "G_{} m={}", level, m);
                prop_assert_eq!(&sc.f_times_g.0, &(&f * &d));
            }
            prop_assert_eq!(&sound.surface[level - 1].fg.0, &(&f * &d));
            let shared = shared_reference(
                &symbol(&reference), &difference_mask(&reference).unwrap(), m, level);
            prop_assert_eq!(&paper.surface[level - 1].fg.0, &shared, "shared FG_{} m={}", level, m);
        }
    }

    /// The attaining residue the core reports is a residue mod m^k0 whose class sum is D_k0.
    #[test]
    fn reported_residue_attains_d(rs in arity_rules(3, 9)) {
        let m = rs.len();
        let s = Scheme::from_rule_vecs(rs.clone(), Pad::Refuse).unwrap();
        let k = k_cap(m).min(3);
        let c = curve_constants(&s, Mode::Sound, k).unwrap();
        let sums = subdepth_tests::mary_reference::class_sums(&eq7_d_mask(&s), m, k);
        let top = &c[k - 1];
        prop_assert!((top.residue as usize) < m.pow(k as u32));
        prop_assert_eq!(&sums[top.residue as usize], &top.d.0);
    }

    /// The core's difference rules and masks are the reference's (eq. 3 for arity m, its
    /// interleavings), and the exact division gives the same mask.
    #[test]
    fn difference_rules_and_masks_equal_the_reference(rs in arity_rules(4, 12)) {
        let s = Scheme::from_rule_vecs(rs.clone(), Pad::Refuse).unwrap();
        let reference = MaryScheme::new(rs.clone()).unwrap();
        prop_assert_eq!(difference_rule_vecs(&s), difference_rules(&reference));
        prop_assert_eq!(eq7_f_mask(&s), symbol(&reference));
        prop_assert_eq!(eq7_d_mask(&s), difference_mask(&reference).unwrap());
        prop_assert_eq!(eq4_mask(&s), paper_mask(&reference));
        prop_assert_eq!(difference_by_division(&rs).unwrap(), eq7_d_mask(&s));
    }
}

#[test]
fn ternary_two_point_has_d_k_three_to_the_minus_k_in_both_modes() {
    let s =
        Scheme::parse_rules("1, 0; 2/3, 1/3; 1/3, 2/3", &Default::default(), Pad::Refuse).unwrap();
    for mode in [Mode::Sound, Mode::Paper] {
        let c = curve_constants(&s, mode, 13).unwrap();
        assert_eq!(c.len(), 13);
        for (k, ck) in c.iter().enumerate() {
            assert_eq!(ck.d.0, pow(r(1, 3), k + 1), "{mode} D_{}", k + 1);
        }
    }
    // The cap for arity 3 is 13 (3^13 ≤ 2^22 < 3^14), named in the error.
    let err = curve_constants(&s, Mode::Sound, 14)
        .unwrap_err()
        .to_string();
    assert!(err.contains("between 1 and 13 for arity 3"), "{err}");
}

#[test]
fn bad_arity_input_is_refused_naming_the_rule() {
    let b = Default::default();
    let err = |t: &str| {
        Scheme::parse_rules(t, &b, Pad::Refuse)
            .unwrap_err()
            .to_string()
    };
    assert_eq!(
        err("1, 0; 1/2, 1/2; 1/3, 1/3, 1/3"),
        "a0 has 2 entries and a2 has 3: eq. (1) takes every rule of length t+1 (pad the shorter with zeros to accept this)"
    );
    assert!(err("1, 0").starts_with("1 rule(s) given: a scheme needs at least 2 rules"));
    assert_eq!(
        err("1, 0; 1/2, 1/2; 1/3, 1/3"),
        "a2 sums to 2/3, but eq. (2) requires each rule to sum to 1"
    );
    assert_eq!(
        err("1, 0; 1/2, 1/2; "),
        "a2 is empty: a rule needs at least one coefficient"
    );
    assert_eq!(
        err("1, 0; 1/2, 1/2; 1/3, x"),
        "a2[1]: unknown name 'x' at column 2"
    );
    // With padding the shorter rules take zeros at their ends.
    let padded = Scheme::parse_rules("1; 1/2, 1/2; 1/3, 2/3", &b, Pad::Zeros).unwrap();
    assert_eq!(padded.rule(0), &[r(1, 1), r(0, 1)]);
    // m = 2 keeps the binary message.
    assert_eq!(
        err("1; 1/2, 1/2"),
        "a0 has 1 entries and a1 has 2: eq. (1) takes both of length t+1 (pad the shorter with zeros to accept this)"
    );
}

/// Every preset of arity m > 2 is accepted by the reference and its constants (k ≤ 3) equal the
/// reference's in both modes.
#[test]
fn m_ary_presets_equal_the_reference() {
    let mut seen = 0;
    for p in MARY_PRESETS {
        seen += 1;
        let s = p.scheme::<&str>(&[]).unwrap();
        assert_eq!(s.arity(), p.arity(), "{}", p.name);
        let reference = MaryScheme::new(s.rules().to_vec()).unwrap();
        let sound = curve_constants(&s, Mode::Sound, 3).unwrap();
        let paper = curve_constants(&s, Mode::Paper, 3).unwrap();
        let surf = surface_constants(&s, Mode::Sound, 3).unwrap();
        for k in 1..=3 {
            assert_eq!(
                sound[k - 1].d.0,
                sound_d(&reference, k).unwrap().0,
                "{} D_{k}",
                p.name
            );
            assert_eq!(
                paper[k - 1].d.0,
                paper_d(&reference, k).0,
                "{} paper D_{k}",
                p.name
            );
            assert_eq!(surf[k - 1].f.0, sound_f(&reference, k), "{} F_{k}", p.name);
        }
    }
    assert!(seen >= 7, "the ternary and quaternary presets ({seen})");
}

/// The ternary paper's tables reproduce cell by cell: Table 1 20/20 (paper mode), Table 2 35/35
/// and the printed part of Table 3 21/21 (one fitted X = γβ per table, round-to-nearest), the
/// counts docs/ternary-findings.md measured with the slow reference; the ceiling rule does
/// worse (33/35 at best, 18/21 at best).
#[test]
fn ternary_tables_reproduce_cell_by_cell() {
    use subdepth_core::depth::Rounding;
    let r = subdepth_core::reproduce::reproduce_ternary(None);
    let counts: Vec<(u32, usize, usize)> =
        r.iter().map(|t| (t.table, t.matched, t.cells)).collect();
    assert_eq!(counts, [(1, 20, 20), (2, 35, 35), (3, 21, 21)]);
    assert_eq!(r[2].complete, Some(false));
    for t in &r[1..] {
        assert_eq!(t.rule, Some(Rounding::Nearest));
        let ceiling = t.fits.iter().find(|f| f.rule == Rounding::Ceiling).unwrap();
        assert!(ceiling.matched < t.cells, "table {}", t.table);
    }
    // Table 2's fitted X lies in the interval the findings give, [0.01486, 0.01650].
    let x = r[1].beta.as_ref().unwrap().value();
    assert!((0.01486..=0.01650).contains(&x), "{x}");
    // Table 2's scheme interpolates piecewise-linearly (γ = 0): its sound depth is 0.
    let sound = r[1].sound.as_ref().unwrap();
    assert!(
        sound
            .rows
            .iter()
            .all(|row| row.steps.iter().all(|s| *s == Some(0)))
    );
}

/// A split walk of arity 3 and 4 merges to the unsplit constants exactly (both modes, curve and
/// surface), and a part's JSON carries its arity through a round trip (binary parts' JSON has
/// no `arity`).
#[test]
fn m_ary_parts_merge_to_the_unsplit_walk() {
    use subdepth_core::Constants;
    for (name, k) in [("hids4", 9), ("dfh4-quaternary", 7)] {
        let s = Scheme::preset(name).unwrap();
        for mode in [Mode::Sound, Mode::Paper] {
            let job = || ConstantsJob::new(&s, mode, k, Which::Both).unwrap();
            let parts: Vec<Constants> = (0..3)
                .map(|i| {
                    let part = job().part(i, 3).unwrap().finish();
                    let json = serde_json::to_string(&part).unwrap();
                    let back: Constants = serde_json::from_str(&json).unwrap();
                    assert_eq!(back.arity, s.arity());
                    back
                })
                .collect();
            assert_eq!(
                Constants::merge(parts).unwrap(),
                job().finish(),
                "{name} {mode}"
            );
        }
    }
    let chaikin = Scheme::preset("chaikin").unwrap();
    let part = ConstantsJob::new(&chaikin, Mode::Sound, 3, Which::Both)
        .unwrap()
        .part(0, 2)
        .unwrap()
        .finish();
    let v = serde_json::to_value(&part).unwrap();
    assert!(v.get("arity").is_none() && v["part"].get("arity").is_none());
}
