//! The cases: every preset and closure on refined ramps, the refutation of an open measurement
//! of a closed grid, random convergent masks and inputs (proptest), and the request's `closed`
//! field.

use super::*;

/// Every preset, every closure, one ramp grid and one ramp curve each.
#[test]
fn every_preset_and_closure_holds_on_refined_ramps() {
    let mut checked = 0;
    let mut checked_mary = 0;
    for p in subdepth_core::presets::all_presets() {
        let before = checked;
        let (s, spec) = preset_spec(p.name);
        let (t, m) = (s.t(), s.arity());
        for c in CLOSURES {
            let rows = min_len(t, m, c.wraps_i()).max(4);
            let cols = min_len(t, m, c.wraps_j()).max(4);
            let input = Input {
                values: ramp(rows, cols, 3, -2, &[0, 1, -1, 2]),
                den: 4,
                closure: c,
                curve: false,
            };
            checked += check(&s, spec.clone(), &input).unwrap();
        }
        for c in [Closure::None, Closure::Both] {
            let n = min_len(t, m, c == Closure::Both).max(6);
            let input = Input {
                values: ramp(1, n, 0, 5, &[0, 2, -1]),
                den: 8,
                closure: c,
                curve: true,
            };
            checked += check(&s, spec.clone(), &input).unwrap();
        }
        if m > 2 {
            checked_mary += checked - before;
        }
    }
    assert!(checked >= 60, "only {checked} claims were refinable");
    // The ternary and quaternary presets (issue 12) are checked too, not only listed.
    assert!(
        checked_mary >= 20,
        "only {checked_mary} claims of arity m > 2 were refinable"
    );
}

/// The check is sharp enough to have caught issue 8: measured as open (β without the wrap edge)
/// the closed grid's depth 9 is refuted by the same reference.
#[test]
fn the_check_refutes_the_open_measurement_of_a_closed_grid() {
    let (s, _) = preset_spec("chaikin");
    let r = int_rules(&s);
    // Issue 8's grid, shortened to 3 equal points per row (eq. 5 keeps rows equal).
    let g = Level {
        v: (0..8).map(|i| vec![BigInt::from(i); 3]).collect(),
        den: BigInt::one(),
    };
    let mut levels = vec![g];
    for _ in 0..11 {
        let next = refine_grid(&r, levels.last().unwrap(), (true, true), false).unwrap();
        // Keep one column band small: eq. (5) keeps rows constant, so 3 columns suffice.
        let v = next.v.iter().map(|row| row[..3].to_vec()).collect();
        levels.push(Level { v, den: next.den });
    }
    let l = levels.len() - 1;
    let dn = diff_norms(&levels[l], (true, false));
    let sum = tail_sum(
        surface_constants(&s, Mode::Sound, K)
            .unwrap()
            .into_iter()
            .map(|c| c.fg.0)
            .collect(),
    )
    .unwrap();
    let tail = sound_surface_factor(&s, &dn[0], &dn[1]) * sum;
    // Every column is the same, so the 3 kept columns (read periodically) give the whole error.
    let err = error_in_domain(&levels[9], &levels[l], 2, l - 9, (true, true), r.t, false);
    assert!(err - tail > q(1, 1000), "depth 9 would not be refuted");
}

/// A random mask of arity 2, 3 or 4 (issue 12), each rule summing to 1.
fn random_scheme() -> impl Strategy<Value = Scheme> {
    (2usize..=4, 1usize..4)
        .prop_flat_map(|(m, t)| {
            proptest::collection::vec(proptest::collection::vec(-3i64..10, t), m)
        })
        .prop_map(|rules| {
            let mk = |r: &Vec<i64>| {
                let mut v: Vec<BigRational> = r.iter().map(|&x| q(x, 16)).collect();
                let s: BigRational = v.iter().sum();
                v.push(BigRational::one() - s);
                v
            };
            let rules: Vec<Vec<BigRational>> = rules.iter().map(mk).collect();
            Scheme::from_rule_vecs(rules, subdepth_core::Pad::Refuse).unwrap()
        })
}

/// Whether the sound constants of rows 1..K contract somewhere (curves or surfaces).
fn contracts(s: &Scheme, curve: bool) -> bool {
    let one = BigRational::one();
    if curve {
        curve_constants(s, Mode::Sound, K)
            .unwrap()
            .iter()
            .any(|c| c.d.0 < one)
    } else {
        surface_constants(s, Mode::Sound, K)
            .unwrap()
            .iter()
            .any(|c| c.fg.0 < one)
    }
}

/// A preset (by index) or a random convergent mask (its sound constants contract by `k0 = K`).
fn any_scheme(curve: bool) -> impl Strategy<Value = (Scheme, SchemeSpec)> {
    prop_oneof![
        // Every preset, binary and of arity m > 2.
        {
            let names: Vec<&'static str> = subdepth_core::presets::all_presets()
                .map(|p| p.name)
                .collect();
            (0..names.len()).prop_map(move |i| preset_spec(names[i]))
        },
        random_scheme()
            .prop_filter("contracts within K", move |s| contracts(s, curve))
            .prop_map(|s| {
                let spec = mask_spec(&s);
                (s, spec)
            }),
    ]
}

fn any_input(t: usize, m: usize, curve: bool) -> impl Strategy<Value = Input> {
    (
        0..4usize,
        0..3usize,
        0..3usize,
        -4i64..5,
        -4i64..5,
        proptest::collection::vec(-3i64..4, 1..6),
        1i64..9,
    )
        .prop_map(move |(c, er, ec, a, b, noise, den)| {
            let closure = if curve {
                [Closure::None, Closure::Both][c % 2]
            } else {
                CLOSURES[c]
            };
            let (wi, wj) = if curve {
                (false, closure == Closure::Both)
            } else {
                (closure.wraps_i(), closure.wraps_j())
            };
            let rows = if curve { 1 } else { min_len(t, m, wi) + er };
            let cols = min_len(t, m, wj) + ec + if curve { 3 } else { 0 };
            Input {
                values: ramp(rows, cols, a, b, &noise),
                den,
                closure,
                curve,
            }
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn sound_curve_depths_hold_when_refined(
        (s, spec, input) in any_scheme(true).prop_flat_map(|(s, spec)| {
            let (t, m) = (s.t(), s.arity());
            (Just(s), Just(spec), any_input(t, m, true))
        })
    ) {
        check(&s, spec, &input)?;
    }

    #[test]
    fn sound_surface_depths_hold_when_refined(
        (s, spec, input) in any_scheme(false).prop_flat_map(|(s, spec)| {
            let (t, m) = (s.t(), s.arity());
            (Just(s), Just(spec), any_input(t, m, false))
        })
    ) {
        check(&s, spec, &input)?;
    }
}

/// The request's `closed` takes `true`/`false` (as before) and the direction names; bad values
/// and directions on a curve are errors that say what to write; the report says what was used.
#[test]
fn request_closed_field_shapes() {
    let grid = r#"[[["0"],["0"]],[["1"],["1"]],[["5"],["5"]]]"#;
    let run = |closed: &str, polygon: &str, surface: bool| {
        let text = format!(
            r#"{{"scheme": "chaikin", "polygon": {polygon}, "closed": {closed}, "eps": ["1e-3"], "k0": 1, "surface": {surface}}}"#
        );
        serde_json::from_str::<DepthRequest>(&text)
            .map_err(|e| e.to_string())
            .and_then(|r| r.run().map_err(|e| e.to_string()))
    };
    let b1 = |closed: &str| {
        let rep = run(closed, grid, true).unwrap();
        let v = serde_json::to_value(&rep).unwrap();
        (rep.betas.unwrap()[0].to_string(), v["closed"].clone())
    };
    // Rows 0, 1, 5 (blocks): only closing the columns (i wraps) adds the 5 → 0 edge.
    assert_eq!(b1("false"), ("4".into(), serde_json::json!(false)));
    assert_eq!(b1(r#""none""#), ("4".into(), serde_json::json!(false)));
    assert_eq!(b1(r#""rows""#), ("4".into(), serde_json::json!("rows")));
    assert_eq!(b1(r#""cols""#), ("5".into(), serde_json::json!("cols")));
    assert_eq!(b1(r#""both""#), ("5".into(), serde_json::json!(true)));
    assert_eq!(b1("true"), ("5".into(), serde_json::json!(true)));
    let err = run(r#""ring""#, grid, true).unwrap_err();
    assert!(err.contains("rows, cols, both or none"), "{err}");
    let curve = r#"[["0"],["1"],["5"]]"#;
    assert_eq!(run("true", curve, false).unwrap().beta.to_string(), "5");
    let err = run(r#""rows""#, curve, false).unwrap_err();
    assert!(err.contains("a curve is closed with true"), "{err}");
}
