//! γ, the sound depth and the request layer for schemes of arity m (issue 12):
//! - Theorem 1's m-ary analogue: one refinement moves the piecewise-linear curve by at most
//!   `γ_m ‖Δf‖∞` (random schemes of arity 2-5, random polygons), and the polygon of the signs of
//!   the worst rule's `ã` attains it exactly;
//! - the sound depth's two ingredients hold for real ternary and quaternary refinement:
//!   `‖F^{j+1} − F^j‖∞ ≤ γ ‖Δf^j‖∞ ≤ γ D_j β`;
//! - requests of arity m (JSON `rules`) resolve to the m-ary scheme, reports carry `arity`,
//!   binary reports keep their shape plus `"arity": 2`, paper-mode depth of arity 3 is refused.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};
use proptest::prelude::*;
use subdepth_core::bounds::{a_tilde_rules, gamma};
use subdepth_core::request::{ConstantsRequest, DepthRequest, RequestError};
use subdepth_core::{DepthSettings, Mode, Pad, Scheme, curve_constants, depth_table};
use subdepth_tests::mary_reference::{MaryScheme, max_difference, refine_open};

fn r(n: i64, d: i64) -> BigRational {
    BigRational::new(BigInt::from(n), BigInt::from(d))
}

fn rational(max_den: i64) -> impl Strategy<Value = BigRational> {
    (-(max_den * 2)..=(max_den * 2), 1..=max_den).prop_map(|(n, d)| r(n, d))
}

fn rules(max_t: usize, max_den: i64) -> impl Strategy<Value = Vec<Vec<BigRational>>> {
    (2usize..=5, 1..=max_t).prop_flat_map(move |(m, t)| {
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

/// `max |f^{1}_{m i + e} − F^0(i + e/m)|` over the fine vertices of one refinement: the sup of
/// `F^1 − F^0` (both piecewise linear on the fine grid).
fn step_sup(s: &MaryScheme, f: &[BigRational]) -> BigRational {
    let m = s.arity();
    let fine = refine_open(s, f);
    let mut sup = BigRational::zero();
    for (n, x) in fine.iter().enumerate() {
        let (i, e) = (n / m, n % m);
        let coarse = &f[i] + (&f[i + 1] - &f[i]) * r(e as i64, m as i64);
        sup = sup.max((x - coarse).abs());
    }
    sup
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn gamma_bounds_one_refinement_and_is_attained(
        rs in rules(4, 9),
        pts in proptest::collection::vec(-20i64..=20, 6..12),
    ) {
        let s = Scheme::from_rule_vecs(rs.clone(), Pad::Refuse).unwrap();
        let m = MaryScheme::new(rs).unwrap();
        let g = gamma(&s);
        let f: Vec<BigRational> = pts.iter().map(|&x| r(x, 1)).collect();
        prop_assert!(step_sup(&m, &f) <= &g * max_difference(&f));
        // Attained: Δf_l = sign(ã_e[l]) for the rule e with the largest Σ|ã_e|.
        let tilde = a_tilde_rules(&s);
        let e = (0..s.arity())
            .max_by_key(|&e| tilde[e].iter().map(|x| x.abs()).sum::<BigRational>())
            .unwrap();
        let mut worst = vec![BigRational::zero()];
        for x in &tilde[e] {
            let step = if x.is_negative() { -BigRational::one() } else { BigRational::one() };
            let next = worst.last().unwrap() + step;
            worst.push(next);
        }
        while worst.len() < s.t() + 2 {
            let next = worst.last().unwrap() + BigRational::one();
            worst.push(next);
        }
        let fine = refine_open(&m, &worst);
        let ar = s.arity();
        let coarse = &worst[0] + (&worst[1] - &worst[0]) * r(e as i64, ar as i64);
        prop_assert_eq!((&fine[e] - coarse).abs(), g);
    }
}

/// For ternary and quaternary presets and a fixed polygon: every one of the first refinements
/// satisfies `‖F^{j+1} − F^j‖∞ ≤ γ ‖Δf^j‖∞ ≤ γ D_j β` with the sound `D_j` (`D_0 = 1`).
#[test]
fn sound_depth_ingredients_hold_for_real_m_ary_refinement() {
    let pts = [0i64, 3, -2, 5, 1, -4, 2, 6, -1, 0, 3];
    for name in [
        "hids4",
        "dfh4-ternary",
        "ternary3",
        "dfh4-quaternary",
        "lian4-quaternary",
    ] {
        let s = Scheme::preset(name).unwrap();
        let m = MaryScheme::new(s.rules().to_vec()).unwrap();
        let g = gamma(&s);
        let d = curve_constants(&s, Mode::Sound, 3).unwrap();
        let mut f: Vec<BigRational> = pts.iter().map(|&x| r(x, 1)).collect();
        let beta = max_difference(&f);
        for j in 0..3 {
            let dj = if j == 0 {
                BigRational::one()
            } else {
                d[j - 1].d.0.clone()
            };
            let diff = max_difference(&f);
            assert!(diff <= &dj * &beta, "{name}: ‖Δf^{j}‖ ≤ D_{j} β");
            assert!(step_sup(&m, &f) <= &g * &diff, "{name} step {j}");
            f = refine_open(&m, &f);
        }
    }
}

#[test]
fn m_ary_requests_resolve_and_report_their_arity() {
    let req: ConstantsRequest = serde_json::from_str(
        r#"{"rules": [["1", "0"], ["2/3", "1/3"], ["1/3", "2/3"]], "arity": 3, "k0": 4}"#,
    )
    .unwrap();
    let rep = req.run().unwrap();
    assert_eq!(rep.scheme.arity, 3);
    for (k, c) in rep.curve.iter().enumerate() {
        assert_eq!(c.d.0, r(1, 3i64.pow(k as u32 + 1)));
    }
    let v = serde_json::to_value(&rep).unwrap();
    assert_eq!(v["scheme"]["arity"], 3);
    assert_eq!(v["scheme"]["rules"][2], serde_json::json!(["1/3", "2/3"]));
    // Binary: the same shape as before plus "arity": 2, no "rules".
    let bin: ConstantsRequest = serde_json::from_str(r#"{"scheme": "chaikin", "k0": 2}"#).unwrap();
    let v = serde_json::to_value(bin.run().unwrap()).unwrap();
    assert_eq!(v["scheme"]["arity"], 2);
    assert!(v["scheme"].get("rules").is_none());
    assert_eq!(v["scheme"]["a0"], serde_json::json!(["3/4", "1/4"]));
    // A preset of arity 4 by name.
    let q: ConstantsRequest =
        serde_json::from_str(r#"{"scheme": "dfh4-quaternary", "k0": 2}"#).unwrap();
    assert_eq!(q.run().unwrap().scheme.arity, 4);
}

#[test]
fn m_ary_requests_refuse_bad_input_by_name() {
    let err = |json: &str| -> String {
        let req: ConstantsRequest = serde_json::from_str(json).unwrap();
        req.run().unwrap_err().to_string()
    };
    assert_eq!(
        err(r#"{"rules": [["1", "0"], ["1/2", "1/2"], ["1/3", "1/3"]]}"#),
        "a2 sums to 2/3, but eq. (2) requires each rule to sum to 1"
    );
    assert!(
        err(r#"{"rules": [["1", "0"], ["1/2", "1/2"], ["1"]]}"#)
            .starts_with("a0 has 2 entries and a2 has 1")
    );
    assert!(err(r#"{"rules": [["1"]]}"#).starts_with("1 rule(s) given"));
    assert_eq!(
        err(r#"{"rules": [["1", "0"], [], ["1/3", "2/3"]]}"#),
        "a1 is empty: a rule needs at least one coefficient"
    );
    assert_eq!(
        err(r#"{"rules": [["1", "0"], ["2/3", "1/3"], ["1/3", "2/3"]], "arity": 2}"#),
        "arity 2 was asked for, but the scheme has 3 rules (arity 3)"
    );
    assert!(
        err(r#"{"rules": [["1", "0"], ["2/3", "1/3"], ["1/3", "2/3"]], "k0": 14}"#)
            .contains("between 1 and 13 for arity 3")
    );
    assert_eq!(
        err(r#"{"scheme": "chaikin", "rules": [["1"], ["1"]]}"#),
        RequestError::PresetAndRuleList.to_string()
    );
}

#[test]
fn depth_of_arity_3_is_sound_only() {
    let req = |mode: &str| -> DepthRequest {
        serde_json::from_str(&format!(
            r#"{{"scheme": "hids4", "beta": "1", "eps": ["1e-4"], "mode": "{mode}"}}"#
        ))
        .unwrap()
    };
    let paper = req("paper").run().expect_err("refused").to_string();
    assert!(
        paper.starts_with("paper-mode depth is not available for arity 3"),
        "{paper}"
    );
    let sound = req("sound").run().unwrap();
    assert!(sound.rows.iter().any(|row| row.depths[0].steps.is_some()));
    // The typed table agrees, and refuses paper mode the same way.
    let s = Scheme::preset("hids4").unwrap();
    let settings = DepthSettings::curve(5, r(1, 1), vec![r(1, 10_000)]);
    assert!(depth_table(&s, Mode::Paper, &settings).is_err());
    let t = depth_table(&s, Mode::Sound, &settings).unwrap();
    for (row, rep) in t.rows.iter().zip(&sound.rows) {
        assert_eq!(row.cells[0].steps(), rep.depths[0].steps);
    }
}

/// The sound surface factor for arity m (the m-ary form of the bound in `bounds`): one
/// tensor-product refinement of a random grid moves the piecewise-bilinear surface by at most
/// `c(β1, β2)` with `β1`, `β2` the grid's largest differences along each direction (`P_0 = 1`).
#[test]
fn sound_surface_factor_bounds_one_m_ary_tensor_refinement() {
    use subdepth_core::bounds::sound_surface_factor;
    use subdepth_tests::mary_reference::refine_grid_open;
    let vals = [
        3i64, -1, 4, 1, -5, 9, 2, -6, 5, 3, -5, 8, 9, -7, 9, 3, 2, -3, 8, 4, 6, -2, 6, 4,
    ];
    for name in [
        "hids4",
        "dfh4-ternary",
        "ternary-bspline3",
        "ternary3",
        "dfh4-quaternary",
    ] {
        let s = Scheme::preset(name).unwrap();
        let m = MaryScheme::new(s.rules().to_vec()).unwrap();
        let ar = s.arity();
        let (rows, cols) = (6, 7);
        let p: Vec<Vec<BigRational>> = (0..rows)
            .map(|a| {
                (0..cols)
                    .map(|b| r(vals[(a * 5 + b * 3) % vals.len()] * (1 + a as i64), 1))
                    .collect()
            })
            .collect();
        let b_rows = p.iter().map(|row| max_difference(row)).max().unwrap();
        let b_cols = (0..cols)
            .map(|b| max_difference(&p.iter().map(|row| row[b].clone()).collect::<Vec<_>>()))
            .max()
            .unwrap();
        let fine = refine_grid_open(&m, &p);
        let mut sup = BigRational::zero();
        for (aa, row) in fine.iter().enumerate() {
            for (bb, x) in row.iter().enumerate() {
                let (a, e1, b, e2) = (aa / ar, aa % ar, bb / ar, bb % ar);
                let (u, v) = (r(e1 as i64, ar as i64), r(e2 as i64, ar as i64));
                let one = BigRational::one();
                let bil = (&one - &u) * (&one - &v) * &p[a][b]
                    + (&one - &u) * &v * &p[a][b + 1]
                    + &u * (&one - &v) * &p[a + 1][b]
                    + &u * &v * &p[a + 1][b + 1];
                sup = sup.max((x - bil).abs());
            }
        }
        let c = sound_surface_factor(&s, &b_cols, &b_rows);
        assert!(sup <= c, "{name}: {sup} > {c}");
    }
}
