//! The m-ary slow reference (`subdepth_tests::mary_reference`, issue 12 groundwork):
//! - for m = 2 it gives exactly the binary reference's and the core's numbers, in both modes;
//! - the difference mask by exact division equals the difference rules of eq. (3) for arity m;
//! - the ternary 2-point interpolating scheme has `D_k = 3^-k`;
//! - for random masks of arity 2-5 the worst-case polygon, refined for real, attains `D_k` (k ≤ 4),
//!   and no random polygon exceeds it;
//! - the ternary paper's Tables 1-3 (`crates/subdepth-core/tables/ternary/`) cell by cell where
//!   the scheme is known (docs/ternary-findings.md lists what does not reproduce, and why).

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, ToPrimitive};
use proptest::prelude::*;
use subdepth_core::constants::{curve_constants, surface_constants};
use subdepth_core::difference::{eq4_mask, eq7_d_mask, eq7_f_mask};
use subdepth_core::presets::PRESETS;
use subdepth_core::{Mode, Scheme};
use subdepth_tests::mary_reference::{
    MaryError, MaryScheme, class_sums, difference_mask, difference_rules, divide_by_cyclotomic_sum,
    interleave_reversed, paper_d, paper_mask, q, refined_ratio, shared_reference, sound_d, sound_f,
    sound_fg, symbol, worst_case_refined,
};
use subdepth_tests::{shared_reference as binary_shared, sup_reference as binary_sup};

fn r(n: i64, d: i64) -> BigRational {
    BigRational::new(BigInt::from(n), BigInt::from(d))
}

fn binary(s: &Scheme) -> MaryScheme {
    MaryScheme::new(vec![s.a0().to_vec(), s.a1().to_vec()]).unwrap()
}

fn ternary_2point() -> MaryScheme {
    MaryScheme::parse("1, 0; 2/3, 1/3; 1/3, 2/3").unwrap()
}

// ---------------------------------------------------------------------------------------------
// m = 2: today's binary numbers

#[test]
fn binary_presets_give_the_binary_numbers_in_both_modes() {
    for p in PRESETS.iter().filter(|p| p.arity() == 2) {
        let s = p.scheme::<&str>(&[]).unwrap();
        let m = binary(&s);
        assert_eq!(difference_mask(&m).unwrap(), eq7_d_mask(&s), "{}", p.name);
        assert_eq!(paper_mask(&m), eq4_mask(&s), "{}", p.name);
        assert_eq!(symbol(&m), eq7_f_mask(&s), "{}", p.name);
        let sound = curve_constants(&s, Mode::Sound, 5).unwrap();
        let paper = curve_constants(&s, Mode::Paper, 5).unwrap();
        let surf_sound = surface_constants(&s, Mode::Sound, 4).unwrap();
        let surf_paper = surface_constants(&s, Mode::Paper, 4).unwrap();
        for k in 1..=5 {
            let (d, _) = sound_d(&m, k).unwrap();
            assert_eq!(d, binary_sup(&eq7_d_mask(&s), k), "{} k={k}", p.name);
            assert_eq!(d, sound[k - 1].d.0, "{} sound D_{k}", p.name);
            assert_eq!(paper_d(&m, k).0, paper[k - 1].d.0, "{} paper D_{k}", p.name);
        }
        for k in 1..=4 {
            let c = &surf_sound[k - 1];
            assert_eq!(sound_f(&m, k), c.f.0, "{} F_{k}", p.name);
            assert_eq!(sound_fg(&m, k).unwrap(), c.fg.0, "{} FG_{k}", p.name);
            let shared = shared_reference(&symbol(&m), &difference_mask(&m).unwrap(), 2, k);
            assert_eq!(shared, surf_paper[k - 1].fg.0, "{} shared FG_{k}", p.name);
            assert_eq!(
                shared,
                binary_shared(&eq7_f_mask(&s), &eq7_d_mask(&s), k),
                "{} shared FG_{k} vs the binary reference",
                p.name
            );
        }
    }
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

fn mary(max_t: usize, max_den: i64) -> impl Strategy<Value = MaryScheme> {
    (2usize..=5).prop_flat_map(move |m| {
        rules(m, max_t, max_den).prop_map(|rs| MaryScheme::new(rs).unwrap())
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn random_binary_masks_match_the_binary_reference(rs in rules(2, 4, 12), k in 1usize..=5) {
        let s = Scheme::new(rs[0].clone(), rs[1].clone(), subdepth_core::Pad::Refuse).unwrap();
        let m = binary(&s);
        prop_assert_eq!(sound_d(&m, k).unwrap().0, binary_sup(&eq7_d_mask(&s), k));
        prop_assert_eq!(paper_d(&m, k).0, binary_sup(&eq4_mask(&s), k));
        prop_assert_eq!(sound_f(&m, k), binary_sup(&eq7_f_mask(&s), k));
        let core = curve_constants(&s, Mode::Sound, k).unwrap();
        prop_assert_eq!(&sound_d(&m, k).unwrap().0, &core[k - 1].d.0);
    }

    /// The exact division of the symbol and eq. (3)'s recursion for arity m agree coefficient
    /// for coefficient; the divided mask sums to 1 (B(1) = a(1)/m = 1).
    #[test]
    fn division_equals_the_difference_rules(s in mary(4, 12)) {
        let b = difference_mask(&s).unwrap();
        prop_assert_eq!(&b, &interleave_reversed(&difference_rules(&s)));
        prop_assert!(b.iter().sum::<BigRational>().is_one());
    }

    /// Every sound D_k (k ≤ 4) of a random m-ary scheme is attained by the worst-case polygon of
    /// its residue class refined k times for real.
    #[test]
    fn worst_case_polygon_attains_sound_d(s in mary(3, 8), k in 1usize..=4) {
        let m = s.arity();
        prop_assume!(m.pow(k as u32) <= 256);
        let (d, residue) = sound_d(&s, k).unwrap();
        let (at_j, all, before) = worst_case_refined(&s, k, residue).unwrap();
        prop_assert!(before.is_one());
        prop_assert_eq!(&at_j, &all, "the chosen index attains the max");
        prop_assert_eq!(all, d);
    }

    /// No polygon beats sound D_k: random polygons refined for real stay within D_k.
    #[test]
    fn random_polygons_stay_within_sound_d(
        s in mary(3, 8),
        f in proptest::collection::vec(rational(9), 8..=14),
        k in 1usize..=3,
    ) {
        let (d, _) = sound_d(&s, k).unwrap();
        if let Some(ratio) = refined_ratio(&s, &f, k) {
            prop_assert!(ratio <= d, "ratio {} > D_{} = {}", ratio, k, d);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Ternary facts

#[test]
fn ternary_two_point_has_d_k_three_to_the_minus_k() {
    let s = ternary_2point();
    for k in 1..=6 {
        let expect = BigRational::new(BigInt::one(), BigInt::from(3u32.pow(k as u32)));
        assert_eq!(sound_d(&s, k).unwrap().0, expect, "sound D_{k}");
        assert_eq!(paper_d(&s, k).0, expect, "paper D_{k}");
        // Every residue class sums to the same 3^-k: the difference mask is z³ (1 + z + z²)/3.
        let sums = class_sums(&difference_mask(&s).unwrap(), 3, k);
        assert!(sums.iter().all(|x| x == &expect));
    }
    assert_eq!(
        difference_mask(&s).unwrap(),
        vec![r(0, 1), r(0, 1), r(0, 1), r(1, 3), r(1, 3), r(1, 3)]
    );
}

#[test]
fn ternary_cubic_b_spline_symbol_divides_and_contracts_by_a_third() {
    // (1 + z + z²)^4 / 27: its difference mask is (1 + z + z²)^3 / 27 (up to the shift z²),
    // whose k-fold classes all sum to 3^-k as well (positive mask, each class of the k-fold
    // product sums to 3^-k · 1 by the partition of unity of the next factor).
    let s = MaryScheme::parse("10/27, 16/27, 1/27; 4/27, 19/27, 4/27; 1/27, 16/27, 10/27").unwrap();
    let b = difference_mask(&s).unwrap();
    let expect: Vec<BigRational> = [0, 0, 1, 3, 6, 7, 6, 3, 1]
        .iter()
        .map(|&n| r(n, 27))
        .collect();
    assert_eq!(b, expect);
    for k in 1..=4 {
        assert_eq!(sound_d(&s, k).unwrap().0, r(1, 3i64.pow(k as u32)));
    }
}

#[test]
fn bad_rules_are_refused_naming_the_rule() {
    assert_eq!(
        MaryScheme::new(vec![vec![r(1, 1)]]),
        Err(MaryError::TooFewRules(1))
    );
    assert_eq!(
        MaryScheme::new(vec![vec![r(1, 1)], vec![]]),
        Err(MaryError::EmptyRule(1))
    );
    assert_eq!(
        MaryScheme::new(vec![vec![r(1, 1), r(0, 1)], vec![r(1, 1)], vec![r(1, 1)]]),
        Err(MaryError::RuleLength {
            rule: 1,
            len: 1,
            expected: 2
        })
    );
    let e = MaryScheme::parse("1, 0; 2/3, 1/3; 1/3, 1/3").unwrap_err();
    assert!(e.contains("rule a2") && e.contains("2/3"), "{e}");
    // A polynomial not divisible by 1 + z + z²: the remainder is reported.
    match divide_by_cyclotomic_sum(&[r(1, 1), r(1, 1)], 3) {
        Err(MaryError::NotDivisible { remainder }) => {
            assert_eq!(remainder, vec![r(1, 1), r(1, 1)])
        }
        other => panic!("expected NotDivisible, got {other:?}"),
    }
    // And a divisible one gives the exact quotient: (1 + z + z²)(2 − z) = 2 + z + z² − z³.
    assert_eq!(
        divide_by_cyclotomic_sum(&[r(2, 1), r(1, 1), r(1, 1), r(-1, 1)], 3).unwrap(),
        vec![r(2, 1), r(-1, 1)]
    );
}

// ---------------------------------------------------------------------------------------------
// The ternary paper's tables (exactly as printed) against the reference

fn table(name: &str) -> toml::Table {
    let text = match name {
        "table01" => include_str!("../crates/subdepth-core/tables/ternary/table01.toml"),
        "table02" => include_str!("../crates/subdepth-core/tables/ternary/table02.toml"),
        "table03" => include_str!("../crates/subdepth-core/tables/ternary/table03.toml"),
        _ => unreachable!(),
    };
    text.parse().unwrap()
}

fn str_of<'a>(t: &'a toml::Table, key: &str) -> &'a str {
    t.get(key).and_then(|v| v.as_str()).unwrap_or("")
}

/// Printed value as f64 and the half-width that rounding or truncation to its digits allows.
fn printed(s: &str) -> (f64, f64) {
    let digits = s.split_once('.').map_or(0, |(_, f)| f.len());
    (s.parse().unwrap(), 10f64.powi(-(digits as i32)))
}

#[test]
fn ternary_table_1_identified_rows_reproduce_in_paper_mode() {
    let t = table("table01");
    assert_eq!(t["arity"].as_integer(), Some(3));
    let mut reproduced = 0;
    let mut identified_rows = 0;
    for row in t["rows"].as_array().unwrap() {
        let row = row.as_table().unwrap();
        let values: Vec<&str> = row["values"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_str().unwrap())
            .collect();
        assert_eq!(values.len(), 5);
        if !row["identified"].as_bool().unwrap() {
            assert!(row.get("rules").is_none());
            continue;
        }
        identified_rows += 1;
        let s = MaryScheme::parse(str_of(row, "rules")).unwrap();
        assert_eq!(s.arity(), 3);
        for (k, v) in (1..=5).zip(&values) {
            let (p, tol) = printed(v);
            let (d, _) = paper_d(&s, k);
            let got = d.to_f64().unwrap();
            assert!(
                (got - p).abs() <= tol,
                "Table 1, {} D_{k}: paper mode {d} = {got:.7}, printed {v}",
                str_of(row, "scheme")
            );
            reproduced += 1;
        }
    }
    assert_eq!(
        identified_rows, 4,
        "the rows docs/ternary-findings.md identifies"
    );
    assert_eq!(reproduced, 20);
}

#[test]
fn table_1_paper_numbers_are_bounds_but_not_tight_from_k_2() {
    // Rows 2-4 of Table 1 (3-point [30], 4-point [8], HIDS [6]): the sound constant is attained
    // by a worst-case polygon refined for real and lies below the printed (paper-mode) value for
    // k ≥ 2, equal at k = 1. (Row 1 has D_k = 3^-k in both conventions.)
    let t = table("table01");
    for row in &t["rows"].as_array().unwrap()[1..] {
        let row = row.as_table().unwrap();
        let name = str_of(row, "scheme");
        let s = MaryScheme::parse(str_of(row, "rules")).unwrap();
        for k in 1..=4 {
            let (sound, residue) = sound_d(&s, k).unwrap();
            let (at_j, all, before) = worst_case_refined(&s, k, residue).unwrap();
            assert!(
                before.is_one() && at_j == all && all == sound,
                "{name} k = {k}"
            );
            let paper = paper_d(&s, k).0;
            if k == 1 {
                assert_eq!(sound, paper, "{name}");
            } else {
                assert!(
                    sound < paper,
                    "{name} k = {k}: sound {sound} vs paper {paper}"
                );
            }
        }
    }
}

#[test]
fn exact_values_of_the_identified_rows() {
    let t = table("table01");
    let rows = t["rows"].as_array().unwrap();
    let scheme =
        |i: usize| MaryScheme::parse(str_of(rows[i].as_table().unwrap(), "rules")).unwrap();
    // 4-point [8]: D_1 = 143/324 (the printed 0.441358).
    assert_eq!(paper_d(&scheme(2), 1).0, r(143, 324));
    // HIDS at mu = 1/12: D_1 = 4/9 in both modes; sound D_2 = 17/108.
    assert_eq!(sound_d(&scheme(3), 1).unwrap().0, r(4, 9));
    assert_eq!(sound_d(&scheme(3), 2).unwrap().0, r(17, 108));
    // 3-point [30] at a = 0.2778: D_1 = 2083/3750 = 0.5554666…
    assert_eq!(paper_d(&scheme(1), 1).0, r(2083, 3750));
    // The first row is not pinned down by its numbers: the dual 2-point approximating scheme
    // (5/6, 1/6), (1/2, 1/2), (1/6, 5/6) has D_k = 3^-k in both modes too.
    let dual = MaryScheme::parse("5/6, 1/6; 1/2, 1/2; 1/6, 5/6").unwrap();
    for k in 1..=5 {
        let third = r(1, 3i64.pow(k as u32));
        assert_eq!(sound_d(&dual, k).unwrap().0, third);
        assert_eq!(paper_d(&dual, k).0, third);
    }
}

/// Theorem 3's analogue read as the tables do: `k = round(log_{1/D}(X / (ε (1 − D))))` with one
/// constant `X = γβ` per table (neither γ's ternary formula nor β is in the available copy).
fn depth(x: f64, eps: f64, d: f64) -> i64 {
    ((x / (eps * (1.0 - d))).ln() / (1.0 / d).ln()).round() as i64
}

fn depth_rows(t: &toml::Table) -> (Vec<f64>, Vec<(usize, Vec<i64>)>) {
    let eps = t["eps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap().parse().unwrap())
        .collect();
    let rows = t["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            let r = r.as_table().unwrap();
            let k0 = r["k0"].as_integer().unwrap() as usize;
            let d = r["depths"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_integer().unwrap())
                .collect();
            (k0, d)
        })
        .collect();
    (eps, rows)
}

#[test]
fn ternary_table_2_reproduces_with_the_exact_constants_and_one_fitted_x() {
    // X = 1/64 lies in the interval [0.01486, 0.01650] where all 35 cells agree (found by a scan;
    // docs/ternary-findings.md). The constants are the reference's exact D_k = 3^-k.
    let t = table("table02");
    assert_eq!(str_of(&t, "scheme"), "ternary2");
    let s = ternary_2point();
    let (eps, rows) = depth_rows(&t);
    let mut cells = 0;
    for (k0, depths) in rows {
        let d = sound_d(&s, k0).unwrap().0.to_f64().unwrap();
        for (e, &printed) in eps.iter().zip(&depths) {
            assert_eq!(
                depth(1.0 / 64.0, *e, d),
                printed,
                "Table 2, D_{k0}, eps {e}"
            );
            cells += 1;
        }
    }
    assert_eq!(cells, 35);
}

#[test]
fn ternary_table_3_printed_rows_reproduce_with_one_fitted_x() {
    // The constants are the reference's paper-mode D_k of Table 1's row 2 (the 3-point scheme at
    // a = 0.2778); X = 1/15 lies in [0.06332, 0.06790] where all 21 printed cells agree. The copy
    // ends before the D4 and D5 rows.
    let t = table("table03");
    assert!(!t["complete"].as_bool().unwrap());
    let t1 = table("table01");
    let row = t1["rows"].as_array().unwrap()[1].as_table().unwrap();
    assert_eq!(str_of(row, "scheme"), str_of(&t, "scheme"));
    let s = MaryScheme::parse(str_of(row, "rules")).unwrap();
    let (eps, rows) = depth_rows(&t);
    let mut cells = 0;
    for (k0, depths) in rows {
        let d = paper_d(&s, k0).0.to_f64().unwrap();
        for (e, &printed) in eps.iter().zip(&depths) {
            assert_eq!(
                depth(1.0 / 15.0, *e, d),
                printed,
                "Table 3, D_{k0}, eps {e}"
            );
            cells += 1;
        }
    }
    assert_eq!(cells, 21);
}

#[test]
fn ternary_two_point_polygon_is_its_own_limit() {
    // The 2-point interpolating scheme inserts points on the segments, so the piecewise-linear
    // polygon never changes: F^k = F^∞ and every depth of Table 2 is trivially sound. Checked
    // on a polygon: each new point lies on its segment at 1/3, 2/3.
    let s = ternary_2point();
    let f: Vec<BigRational> = [0, 3, -6, 9].iter().map(|&n| r(n, 1)).collect();
    let g = subdepth_tests::mary_reference::refine_open(&s, &f);
    for (i, w) in f.windows(2).enumerate() {
        for e in 0..3 {
            let t = r(e as i64, 3);
            assert_eq!(g[3 * i + e], &w[0] + (&w[1] - &w[0]) * t);
        }
    }
    assert_eq!(g.len(), 9);
    assert_eq!(q("-0.25").unwrap(), r(-1, 4));
}

// ---------------------------------------------------------------------------------------------
// The published ternary / quaternary masks listed in docs/ternary-findings.md (input for the
// future presets): every rule sums to 1, the symbol divides by 1 + z + … + z^{m−1}, the rules
// are in the right order (a polygon sampled from a line refines to the same line sampled m
// times as densely), and the Lagrange-based ones reproduce cubics.

/// `(name, rules, reproduces cubics)`.
const PUBLISHED: &[(&str, &str, bool)] = &[
    (
        "ternary 2-point interpolating",
        "1, 0; 2/3, 1/3; 1/3, 2/3",
        false,
    ),
    (
        "ternary 2-point dual approximating",
        "5/6, 1/6; 1/2, 1/2; 1/6, 5/6",
        false,
    ),
    (
        "ternary 3-point interpolating, a = 2/9 (quadratic Lagrange)",
        "2/9, 8/9, -1/9; 0, 1, 0; -1/9, 8/9, 2/9",
        false,
    ),
    (
        "ternary 3-point interpolating, a = 0.2778 (ternary Table 1)",
        "0.2778, 5833/7500, -833/15000; 0, 1, 0; -833/15000, 5833/7500, 0.2778",
        false,
    ),
    (
        "ternary cubic B-spline",
        "10/27, 16/27, 1/27; 4/27, 19/27, 4/27; 1/27, 16/27, 10/27",
        false,
    ),
    (
        "HIDS ternary 4-point, mu = 1/12",
        "0, 1, 0, 0; -5/72, 55/72, 25/72, -1/24; -1/24, 25/72, 55/72, -5/72",
        false,
    ),
    (
        "HIDS ternary 4-point, mu = 1/15",
        "0, 1, 0, 0; -1/15, 34/45, 16/45, -2/45; -2/45, 16/45, 34/45, -1/15",
        false,
    ),
    (
        "HIDS ternary 4-point, mu = 1/9",
        "0, 1, 0, 0; -2/27, 7/9, 1/3, -1/27; -1/27, 1/3, 7/9, -2/27",
        false,
    ),
    (
        "HIDS mu = 1/27 = Lian 3-ary 4-point (cubic Lagrange)",
        "0, 1, 0, 0; -5/81, 20/27, 10/27, -4/81; -4/81, 10/27, 20/27, -5/81",
        true,
    ),
    (
        "DFH ternary 4-point (cubic Lagrange at 1/6, 1/2, 5/6)",
        "-55/1296, 385/432, 77/432, -35/1296; -1/16, 9/16, 9/16, -1/16; -35/1296, 77/432, 385/432, -55/1296",
        true,
    ),
    (
        "DFH quaternary 4-point (cubic Lagrange at (2e+1)/8)",
        "-35/1024, 945/1024, 135/1024, -21/1024; -65/1024, 715/1024, 429/1024, -55/1024; -55/1024, 429/1024, 715/1024, -65/1024; -21/1024, 135/1024, 945/1024, -35/1024",
        true,
    ),
    (
        "Lian 4-ary 4-point interpolating (cubic Lagrange at e/4)",
        "0, 1, 0, 0; -7/128, 105/128, 35/128, -5/128; -1/16, 9/16, 9/16, -1/16; -5/128, 35/128, 105/128, -7/128",
        true,
    ),
];

#[test]
fn published_masks_are_valid_m_ary_schemes() {
    for &(name, rules, cubic) in PUBLISHED {
        let s = MaryScheme::parse(rules).unwrap_or_else(|e| panic!("{name}: {e}"));
        let m = s.arity();
        let b = difference_mask(&s).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(b, interleave_reversed(&difference_rules(&s)), "{name}");
        // Sound D_k < 1 for some k ≤ 3: the difference scheme contracts.
        assert!(
            (1..=3).any(|k| sound_d(&s, k).unwrap().0 < BigRational::one()),
            "{name}: no contraction"
        );
        // A line refines to the line: f_i = i gives f^1_n = (n + shift)/m with one shift.
        let line: Vec<BigRational> = (0..12).map(|i| r(i, 1)).collect();
        let g = subdepth_tests::mary_reference::refine_open(&s, &line);
        let mm = r(m as i64, 1);
        let shift = &g[0] * &mm;
        for (n, x) in g.iter().enumerate() {
            assert_eq!(x * &mm - &shift, r(n as i64, 1), "{name}: linear, n = {n}");
        }
        if cubic {
            let cube: Vec<BigRational> = (0..12).map(|i| r(i * i * i, 1)).collect();
            let g3 = subdepth_tests::mary_reference::refine_open(&s, &cube);
            for (n, x) in g3.iter().enumerate() {
                let p = (r(n as i64, 1) + &shift) / &mm;
                assert_eq!(x, &(&p * &p * &p), "{name}: cubic, n = {n}");
            }
        }
    }
}

#[test]
fn the_seed_papers_swapped_rules_fail_the_order_check() {
    // The order check above is not vacuous: the ternary cubic B-spline with rules 0 and 2
    // exchanged (as the seed paper's scheme (29) exchanges the binary B-spline's) is still a
    // valid mask (sums 1, divides), but a line no longer refines to a line.
    let s = MaryScheme::parse("1/27, 16/27, 10/27; 4/27, 19/27, 4/27; 10/27, 16/27, 1/27").unwrap();
    assert!(difference_mask(&s).is_ok());
    let line: Vec<BigRational> = (0..8).map(|i| r(i, 1)).collect();
    let g = subdepth_tests::mary_reference::refine_open(&s, &line);
    let steps: Vec<BigRational> = g.windows(2).map(|w| &w[1] - &w[0]).collect();
    assert!(steps.iter().any(|d| d != &steps[0]));
}

// ---------------------------------------------------------------------------------------------
// Surfaces: the sound F_k · G_k is attained by a rank-one field refined for real

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    /// `p[a][b] = g_a · f_b` with `g` the worst polygon of values for the scheme (F_k) and `f` the
    /// worst polygon of differences (G_k = D_k): after k tensor-product refinements the largest
    /// difference along the second direction is exactly `F_k · G_k · max|Δ_2 p|`.
    #[test]
    fn rank_one_field_attains_sound_fg(
        s in (2usize..=4).prop_flat_map(|m| rules(m, 2, 6).prop_map(|rs| MaryScheme::new(rs).unwrap())),
        k in 1usize..=2,
    ) {
        let m = s.arity();
        let (fk, rf) = subdepth_tests::mary_reference::sup_reference(&symbol(&s), m, k);
        let (gk, rg) = sound_d(&s, k).unwrap();
        let (at, max) = subdepth_tests::mary_reference::worst_case_values(&s, k, rf);
        prop_assert_eq!(&at, &max);
        prop_assert_eq!(&at, &fk);
        // Build g (values) and f (a polygon with the worst differences) as in the 1-D cases.
        let (at_d, all_d, before_d) = worst_case_refined(&s, k, rg).unwrap();
        prop_assert!(before_d.is_one() && at_d == all_d && all_d == gk);
        let (g, _) = subdepth_tests::mary_reference::worst_value_polygon(&s, k, rf);
        let (f, _) = subdepth_tests::mary_reference::worst_difference_polygon(&s, k, rg).unwrap();
        let mut p: Vec<Vec<BigRational>> =
            g.iter().map(|ga| f.iter().map(|fb| ga * fb).collect()).collect();
        let before = subdepth_tests::mary_reference::max_difference_2(&p);
        for _ in 0..k {
            p = subdepth_tests::mary_reference::refine_grid_open(&s, &p);
        }
        let after = subdepth_tests::mary_reference::max_difference_2(&p);
        prop_assert_eq!(after / before, sound_fg(&s, k).unwrap());
    }
}
