//! Paper mode reproduces Table 1 and Table 7 cell by cell (within 1e-5 of the printed five
//! decimals), with the parameters docs/PAPER-FINDINGS.md found, and the exact values it lists.

use num_rational::BigRational;
use subdepth_core::constants::{curve_constants, surface_constants};
use subdepth_core::expr::parse_value;
use subdepth_core::presets::preset;
use subdepth_core::published::{TableKind, table};
use subdepth_core::{Mode, Scheme};

fn q(s: &str) -> BigRational {
    parse_value(s).unwrap()
}

/// The parameters docs/PAPER-FINDINGS.md found for each table (not read from the presets, so that a
/// wrong preset default would fail here).
fn scheme_for(table: u32, name: &str) -> Scheme {
    let w = match (table, name) {
        (1, "dlg4") => Some("77/500"),
        (1, "weissman6") => Some("39/2000"),
        (7, "dlg4") => Some("3/40"),
        (7, "weissman6") => Some("3/400"),
        _ => None,
    };
    let p = preset(name).unwrap();
    match w {
        Some(w) => p.scheme(&[("w", w)]).unwrap(),
        None => p.scheme::<&str>(&[]).unwrap(),
    }
}

#[test]
fn table_1_reproduces_in_paper_mode() {
    let t = table(1).unwrap();
    assert_eq!(t.kind, TableKind::CurveConstants);
    let mut cells = 0;
    for row in t.constants_rows() {
        let d = curve_constants(&scheme_for(1, &row.scheme), Mode::Paper, 5).unwrap();
        for (c, printed) in d.iter().zip(&row.values) {
            let printed: f64 = printed.parse().unwrap();
            assert!(
                (c.d.value() - printed).abs() <= 1e-5,
                "Table 1, {} D_{}: computed {} = {:.7}, printed {printed}",
                row.scheme,
                c.k0,
                c.d,
                c.d.value()
            );
            cells += 1;
        }
    }
    assert_eq!(cells, 25);
}

#[test]
fn table_7_reproduces_with_the_shared_j_maximum() {
    let t = table(7).unwrap();
    let mut cells = 0;
    for row in t.constants_rows() {
        let s = surface_constants(&scheme_for(7, &row.scheme), Mode::Paper, 5).unwrap();
        for (c, printed) in s.iter().zip(&row.values) {
            let printed: f64 = printed.parse().unwrap();
            assert!(
                (c.fg.value() - printed).abs() <= 1e-5,
                "Table 7, {} k0={}: computed {:.7}, printed {printed}",
                row.scheme,
                c.k0,
                c.fg.value()
            );
            cells += 1;
        }
    }
    assert_eq!(cells, 25);
}

#[test]
fn exact_values_from_the_findings() {
    let dlm3 = scheme_for(1, "dlm3");
    let paper: Vec<BigRational> = curve_constants(&dlm3, Mode::Paper, 5)
        .unwrap()
        .into_iter()
        .map(|c| c.d.0)
        .collect();
    let expect: Vec<BigRational> = ["3/2", "33/32", "213/256", "1079/2048", "2997/8192"]
        .iter()
        .map(|s| q(s))
        .collect();
    assert_eq!(paper, expect);

    let sound: Vec<BigRational> = curve_constants(&dlm3, Mode::Sound, 6)
        .unwrap()
        .into_iter()
        .map(|c| c.d.0)
        .collect();
    let expect: Vec<BigRational> = ["3/2", "1", "13/16", "39/64", "121/256", "185/512"]
        .iter()
        .map(|s| q(s))
        .collect();
    assert_eq!(sound, expect);

    let dfh4 = scheme_for(1, "dfh4");
    assert_eq!(
        curve_constants(&dfh4, Mode::Paper, 2).unwrap()[1].d.0,
        q("3017/8192")
    );
}

#[test]
fn table_7_is_not_the_product_of_separate_sups() {
    // docs/PAPER-FINDINGS.md: scheme (30) at k0 = 2, product 0.41715, published 0.40902.
    let s = surface_constants(&scheme_for(7, "dfh4"), Mode::Paper, 2).unwrap();
    assert!((s[1].f_times_g.value() - 0.41715).abs() < 1e-5);
    assert!((s[1].shared_j.value() - 0.40902).abs() < 1e-5);
    let sound = surface_constants(&scheme_for(7, "dfh4"), Mode::Sound, 2).unwrap();
    assert_eq!(sound[1].fg, s[1].f_times_g);
}

#[test]
fn presets_carry_the_parameters_the_tables_used() {
    let w = |t, name: &str| preset(name).unwrap().paper_scheme(t).a1()[0].clone();
    assert_eq!(w(1, "dlg4"), -q("77/500"));
    assert_eq!(w(7, "dlg4"), -q("3/40"));
    assert_eq!(w(1, "weissman6"), q("39/2000"));
    assert_eq!(w(7, "weissman6"), q("3/400"));
}
