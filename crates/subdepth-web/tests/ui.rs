//! The calculator's UI driven like a user would, natively, with `egui_kittest`: widgets are
//! found by their accessible labels, typed into and clicked.

mod common;
use common::*;

#[test]
fn chaikin_table_by_default() {
    let mut h = harness(CalcApp::default());
    h.run();
    let r = h.state().report().expect("computed");
    let d: Vec<String> = r.curve.iter().map(|c| c.d.exact_string()).collect();
    assert_eq!(d, ["1/2", "1/4", "1/8", "1/16", "1/32"]);
    for v in ["1/2", "1/4", "1/8", "1/16", "1/32"] {
        assert!(has_label(&h, v), "table cell {v} is shown");
    }
    assert!(has_label(
        &h,
        "D_k0 (Lemma 1, eq. 15) of chaikin, sound mode"
    ));
    assert!(has_label(&h, "D_k0 exact (sound)"));
    assert!(has_label(&h, "Eq. (2) holds: Σ a0 = Σ a1 = 1."));
}

#[test]
fn paper_mode_by_radio_button() {
    let mut h = harness(with_preset("dlm3"));
    h.run();
    assert!(has_label(&h, "39/64"), "sound D_4 of dlm3");
    h.get_by_label("paper").click();
    h.run();
    // dlm3 in paper mode: Table 1's D_4 = 1079/2048 (PAPER-FINDINGS.md).
    assert!(has_label(&h, "1079/2048"), "paper D_4 of dlm3");
    assert!(has_label(&h, "D_k0 exact (paper)"));
    assert!(h.state().fragment().contains("mode=paper"));
}

#[test]
fn typing_into_a_presets_rule_keeps_focus_and_layout() {
    let mut app = with_preset("dlg4");
    app.settings.params.insert("w".into(), "3/40".into());
    let mut h = harness(app);
    h.run();
    let before_a0 = h.get_by_label("a0[1]").rect();
    let before_b = h.get_by_label("β").rect();
    h.get_by_label("a1[1]").focus();
    h.run();
    h.key_press(Key::End);
    h.run();
    // One key at a time, as a person types: the preset turns "edited" after the first.
    for c in [" ", "+", " ", "1"] {
        h.get_by_label("a1[1]").type_text(c);
        h.run();
        assert!(
            h.get_by_label("a1[1]").is_focused(),
            "focus kept after '{c}'"
        );
    }
    assert_eq!(h.state().settings.a1[1], "1/2 + w + 1");
    assert_eq!(h.state().settings.a0[1], "1", "nothing landed elsewhere");
    assert!(
        h.state().settings.active_preset().is_none(),
        "dlg4 (edited)"
    );
    assert_eq!(
        h.get_by_label("a0[1]").rect(),
        before_a0,
        "the rows above stay"
    );
    assert_eq!(h.get_by_label("β").rect(), before_b, "nothing below moves");
    // Now a1 sums to 2: the core's eq. (2) message, once.
    assert_eq!(
        h.query_all_by_label_contains("eq. (2) requires").count(),
        1,
        "one message"
    );
}

#[test]
fn an_entry_error_is_shown_once_at_its_rule() {
    let mut h = harness(CalcApp::default());
    h.run();
    retype(&mut h, "a1[1]", "3/4 + v");
    assert_eq!(count(&h, "a1[1]: unknown name 'v' at column 7"), 1);
    assert!(h.state().report().is_none());
    assert!(has_label(
        &h,
        "No constants table: see the field marked in red."
    ));
    retype(&mut h, "a1[1]", "3/4");
    retype(&mut h, "a0[0]", "1/2");
    retype(&mut h, "a0[1]", "1/2");
    let r = h.state().report().expect("computed");
    assert_eq!(r.scheme.a0, ["1/2", "1/2"]);
    assert!(r.scheme.name.is_none(), "typed by hand");
    assert!(h.state().fragment().starts_with("a0=1/2;1/2&a1=1/4;3/4"));
}

#[test]
fn unequal_rules_can_be_padded() {
    let mut h = harness(CalcApp::default());
    h.run();
    h.get_by_label("Add an entry to a0").click();
    h.run();
    assert_eq!(h.state().settings.a0.len(), 3);
    assert!(
        has_containing(&h, "a0 has 3 entries and a1 has 2"),
        "the core's eq. (1) message"
    );
    h.get_by_label("Pad with zeros").click();
    h.run();
    assert_eq!(h.state().settings.a1, ["1/4", "3/4", "0"]);
    assert!(!has_containing(&h, "a0 has 3 entries"));
}

#[test]
fn beta_error_is_at_the_beta_field() {
    let mut h = harness(CalcApp::default());
    h.run();
    retype(&mut h, "β", "abc");
    let msg = h.state().field_errors().beta.clone().expect("β error");
    assert!(msg.contains("beta 'abc'"), "{msg}");
    assert_eq!(count(&h, &msg), 1, "shown once");
    let field = h.get_by_label("β").rect();
    let err = h.get_by_label(&msg).rect();
    assert!(
        err.top() >= field.bottom() - 1.0 && err.top() - field.bottom() < 40.0,
        "right under the β field"
    );
    tab(&mut h, "Depth");
    assert!(has_label(
        &h,
        "No depth table: see the field marked in red."
    ));
    assert_eq!(count(&h, &msg), 1, "not repeated in the depth tab");
}

#[test]
fn k_says_its_cap_and_asks_before_a_long_walk() {
    let mut h = harness(CalcApp::default());
    h.run();
    retype(&mut h, "K (largest k0)", "30");
    h.key_press(Key::Enter);
    h.run();
    assert_eq!(h.state().settings.k0, 5, "no silent clamp");
    assert!(
        has_containing(&h, "k0 must be between 1 and 22"),
        "the core's cap"
    );
    retype(&mut h, "K (largest k0)", "19");
    h.key_press(Key::Enter);
    h.run();
    assert_eq!(h.state().settings.k0, 5, "waits for the confirmation");
    assert!(has_containing(
        &h,
        "K = 19 walks 2^20 residue classes: about"
    ));
    h.get_by_label("Keep K = 5").click();
    h.run();
    assert_eq!(
        h.get_by_label("K (largest k0)").value().as_deref(),
        Some("5")
    );
    h.get_by_label("K + 1").click();
    h.run();
    assert_eq!(h.state().settings.k0, 6);
}

/// Typing "20" passes through "2": the K field applies its text only when the edit is committed
/// (Enter or focus loss), so no K = 2 walk starts on the way, and K = 20 still asks first.
#[test]
fn k_applies_when_the_edit_is_committed() {
    let mut h = harness(CalcApp::default());
    h.run();
    h.get_by_label("K (largest k0)").focus();
    h.run();
    h.key_press_modifiers(Modifiers::COMMAND, Key::A);
    h.run();
    h.get_by_label("K (largest k0)").type_text("2");
    h.run();
    assert_eq!(
        h.state().settings.k0,
        5,
        "no walk for the intermediate K = 2"
    );
    assert_eq!(
        h.state().report().map(|r| r.k0),
        Some(5),
        "the K = 5 table stays"
    );
    h.get_by_label("K (largest k0)").type_text("0");
    h.run();
    assert_eq!(h.state().settings.k0, 5, "not applied while typing");
    assert!(!has_containing(&h, "K = 20 walks"), "no confirmation yet");
    h.key_press(Key::Enter);
    h.run();
    assert_eq!(
        h.state().settings.k0,
        5,
        "K = 20 waits for the confirmation"
    );
    assert!(has_containing(
        &h,
        "K = 20 walks 2^21 residue classes: about"
    ));
    h.get_by_label("Keep K = 5").click();
    h.run();
    // A cheap K applies on Enter at once.
    retype(&mut h, "K (largest k0)", "7");
    assert_eq!(h.state().settings.k0, 5, "still typing");
    h.key_press(Key::Enter);
    h.run();
    assert_eq!(h.state().settings.k0, 7, "applied on Enter");
}

/// weissman6's 6-entry rules at desktop and phone widths: the entries form aligned columns
/// with full rows (balanced), each field inside the window, and + and − stay together on
/// the row of the last entry or on a row of their own (never − alone on a row).
#[test]
fn six_point_rules_wrap_cleanly() {
    for (w, h) in [
        (1400.0, 1000.0),
        (1280.0, 900.0),
        (1100.0, 900.0),
        (900.0, 900.0),
        (390.0, 844.0),
    ] {
        let mut hs = harness_sized(CalcApp::from_fragment("#scheme=weissman6"), w, h);
        hs.run();
        for name in ["a0", "a1"] {
            let field = |i: usize| hs.get_by_label(&format!("{name}[{i}]")).rect();
            let rects: Vec<egui::Rect> = (0..6).map(field).collect();
            let per_row = rects
                .iter()
                .filter(|r| (r.top() - rects[0].top()).abs() < 1.0)
                .count();
            assert!(
                per_row >= 1 && 6 % per_row == 0 || per_row >= 4,
                "{w}: {per_row} per row"
            );
            for (i, r) in rects.iter().enumerate() {
                let first = rects[i % per_row];
                assert!(
                    (r.left() - first.left()).abs() < 0.5,
                    "{w} {name}[{i}] aligned in its column"
                );
                assert!(r.right() <= w, "{w} {name}[{i}] inside the window");
                assert!(r.width() >= 70.0, "{w} {name}[{i}] wide enough");
            }
            let add = hs.get_by_label(&format!("Add an entry to {name}")).rect();
            let remove = hs
                .get_by_label(&format!("Remove the last entry of {name}"))
                .rect();
            assert!(
                (add.center().y - remove.center().y).abs() < 1.0,
                "{w} {name}: + and − together"
            );
            let last = rects[5];
            let on_last = (add.center().y - last.center().y).abs() < 4.0;
            let own_row = add.top() >= last.bottom() && add.left() <= rects[0].left() + 1.0;
            assert!(
                on_last || own_row,
                "{w} {name}: the buttons after the last entry: {add:?} {last:?}"
            );
        }
    }
}

#[test]
fn long_entries_are_shown_whole_and_typing_moves_nothing() {
    // hids4's a1 has entries like `-1/18 - mu/6`, wider than the narrowest field.
    for (w, hgt) in [(1400.0, 1000.0), (390.0, 844.0)] {
        let mut h = harness_sized(CalcApp::from_fragment("#scheme=hids4&p.mu=1/12"), w, hgt);
        h.run();
        let font = egui::TextStyle::Body.resolve(&h.ctx.global_style());
        let ctx = h.ctx.clone();
        let text_width = |t: &str| {
            ctx.fonts_mut(|f| {
                f.layout_no_wrap(t.to_string(), font.clone(), egui::Color32::WHITE)
                    .size()
                    .x
            })
        };
        let widest = text_width("-1/18 - mu/6");
        let fields: Vec<egui::Rect> = (0..4)
            .map(|i| h.get_by_label(&format!("a1[{i}]")).rect())
            .collect();
        for (i, r) in fields.iter().enumerate() {
            assert!(r.width() >= widest + 4.0, "{w}: a1[{i}] {r:?} < {widest}");
            assert!(r.right() <= w, "{w}: a1[{i}] inside the window");
            assert!(
                (r.width() - fields[0].width()).abs() < 0.5,
                "{w}: equal widths"
            );
            // The other rules' columns line up with these.
            let a0 = h.get_by_label(&format!("a0[{i}]")).rect();
            assert!((a0.width() - r.width()).abs() < 0.5, "{w}: a0[{i}] as wide");
        }
        // Typing a longer entry: the fields and what is below them stay where they are.
        let below = h.get_by_label("β").rect();
        h.get_by_label("a1[0]").focus();
        h.run();
        h.key_press(Key::End);
        h.run();
        for c in " + 1/1000".chars() {
            h.get_by_label("a1[0]").type_text(&c.to_string());
            h.run();
        }
        assert!(h.get_by_label("a1[0]").is_focused());
        assert_eq!(
            h.get_by_label("a1[3]").rect(),
            fields[3],
            "{w}: a1[3] stays"
        );
        assert_eq!(
            h.get_by_label("β").rect(),
            below,
            "{w}: nothing below moves"
        );
        // Once the edit ends, the fields widen to show the longer entry whole.
        h.key_press(Key::Escape);
        h.run();
        h.run();
        assert!(!h.get_by_label("a1[0]").is_focused());
        let longer = text_width("-1/18 - mu/6 + 1/1000");
        let r = h.get_by_label("a1[0]").rect();
        assert!(r.width() >= longer + 4.0, "{w}: {r:?} < {longer}");
        assert!(r.right() <= w, "{w}: inside the window");
    }
}

#[test]
fn copying_moves_no_widget() {
    let mut h = harness(CalcApp::default());
    h.run();
    let b = h.get_by_label("Copy JSON").rect();
    let t = h.get_by_label("Depth").rect();
    h.get_by_label("Copy CSV").click();
    h.run();
    let csv = h.state().last_copy.clone().expect("copied");
    assert!(csv.starts_with("k0,D_exact,D\n1,1/2,0.5\n"), "{csv}");
    assert!(
        has_label(&h, "Copied the CSV table to the clipboard."),
        "a toast"
    );
    assert_eq!(h.get_by_label("Copy JSON").rect(), b);
    assert_eq!(h.get_by_label("Depth").rect(), t);
}

#[test]
fn surfaces_and_copy_latex() {
    let mut h = harness(CalcApp::default());
    h.run();
    h.get_by_label("surface (F_k0, G_k0)").click();
    h.run();
    assert!(has_label(&h, "FG exact (sound)"));
    h.get_by_label("Copy LaTeX").click();
    h.run();
    let tex = h.state().last_copy.clone().expect("copied");
    assert!(
        tex.contains("\\toprule") && tex.contains("sound mode"),
        "{tex}"
    );
    tab(&mut h, "Plot");
    h.get_by_label("Download SVG").click();
    h.run();
    let (name, svg) = h.state().last_download.clone().expect("downloaded");
    assert_eq!(name, "subdepth-plot.svg");
    // The title names the scheme, the mode and β.
    assert!(
        svg.starts_with("<svg") && svg.contains("chaikin, sound mode"),
        "{svg}"
    );
    assert!(svg.contains("β = 1/10"), "{svg}");
}

#[test]
fn permalink_restores_and_reports_problems() {
    let mut h = harness(CalcApp::from_fragment(
        "#scheme=dlm3&mode=paper&K=6&tab=depth",
    ));
    h.run();
    let r = h.state().report().expect("computed");
    assert_eq!(r.curve[3].d.exact_string(), "1079/2048");
    assert_eq!(r.k0, 6);
    assert!(h.state().depth_report().is_some());
    assert!(has_label(&h, "Copy depth CSV"), "the depth tab is open");
    let mut h = harness(CalcApp::from_fragment("#scheme=nope"));
    h.run();
    assert!(has_containing(&h, "Permalink: unknown scheme 'nope'"));
}
