//! The calculator's UI driven like a user would, natively, with `egui_kittest`: widgets are
//! found by their accessible labels, typed into and clicked.

use egui::{Key, Modifiers};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use subdepth_web::app::CalcApp;

fn harness_sized(app: CalcApp, w: f32, h: f32) -> Harness<'static, CalcApp> {
    Harness::builder()
        .with_size(egui::vec2(w, h))
        .with_max_steps(400)
        .build_ui_state(|ui, app: &mut CalcApp| app.ui(ui), app)
}

fn harness(app: CalcApp) -> Harness<'static, CalcApp> {
    harness_sized(app, 1400.0, 1600.0)
}

fn count(h: &Harness<'_, CalcApp>, text: &str) -> usize {
    h.query_all_by_label(text).count()
}

fn has_label(h: &Harness<'_, CalcApp>, text: &str) -> bool {
    count(h, text) > 0
}

fn has_containing(h: &Harness<'_, CalcApp>, text: &str) -> bool {
    h.query_all_by_label_contains(text).next().is_some()
}

/// Replaces the text of the field labelled `label` by `text`, with keys as a user would.
fn retype(h: &mut Harness<'_, CalcApp>, label: &str, text: &str) {
    h.get_by_label(label).focus();
    h.run();
    h.key_press_modifiers(Modifiers::COMMAND, Key::A);
    h.run();
    h.get_by_label(label).type_text(text);
    h.run();
}

fn tab(h: &mut Harness<'_, CalcApp>, name: &str) {
    h.get_by_label(name).click();
    h.run();
}

fn with_preset(name: &str) -> CalcApp {
    let mut app = CalcApp::default();
    app.settings
        .load_preset(subdepth_core::presets::preset(name).unwrap());
    app
}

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

#[test]
fn phone_width_is_one_column() {
    let mut h = harness_sized(CalcApp::default(), 390.0, 844.0);
    h.run();
    assert!(h.state().report().is_some());
    let a = h.get_by_label("a0[0]").rect();
    let tab = h.get_by_label("Constants").rect();
    assert!(tab.top() > a.bottom(), "results below the inputs");
    assert!(a.right() <= 390.0);
    // A rule entry's label and field stay on one line (they wrap together).
    let mut h = harness_sized(with_preset("dlg4"), 390.0, 844.0);
    h.run();
    for i in 0..4 {
        let label = h.get_by_value(&format!("a0[{i}]")).rect();
        let field = h.get_by_label(&format!("a0[{i}]")).rect();
        assert!(
            (label.center().y - field.center().y).abs() < 6.0,
            "a0[{i}]: {label:?} {field:?}"
        );
        assert!(field.right() <= 390.0);
    }
}

#[test]
fn wide_screen_is_two_panes() {
    let mut h = harness(CalcApp::default());
    h.run();
    let a = h.get_by_label("a0[0]").rect();
    let tab = h.get_by_label("Constants").rect();
    assert!(
        tab.left() > a.right() && tab.top() < 200.0,
        "results right of the inputs"
    );
}

#[test]
fn depth_table_is_the_cores() {
    let mut app = CalcApp::default();
    app.settings.eps = "1e-3, 1e-6".into();
    let mut h = harness(app);
    h.run();
    tab(&mut h, "Depth");
    let req = h.state().settings.depth_request(subdepth_core::Mode::Sound);
    let direct = req.run().unwrap();
    let shown = h.state().depth_report().expect("depth computed");
    assert_eq!(shown, &direct, "shown = computed by the core");
    assert!(has_label(&h, "ε = 1e-3") && has_label(&h, "ε = 1e-6"));
    let steps = direct.rows[0].depths[0].steps.expect("Chaikin contracts");
    assert!(has_label(&h, &steps.to_string()));
    h.get_by_label("Copy depth CSV").click();
    h.run();
    let csv = h.state().last_copy.clone().unwrap();
    let first = csv.lines().nth(1).unwrap();
    assert!(
        first.starts_with(&format!("1,1/2,0.5,{steps},{steps},")),
        "{csv}"
    );
}

#[test]
fn large_k_runs_in_slices_with_progress_and_cancels() {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1400.0, 1200.0))
        .with_max_steps(100_000)
        .build_ui_state(
            |ui, (app, frames): &mut (CalcApp, usize)| {
                app.ui(ui);
                *frames += 1;
            },
            (CalcApp::from_fragment("#scheme=weissman6&K=14"), 0),
        );
    while h.state().0.report().is_none() && h.state().1 < 100_000 {
        h.step();
    }
    let (app, frames) = h.state();
    assert_eq!(app.report().expect("finishes").curve.len(), 14);
    assert!(*frames > 2, "computed in {frames} frames");
    // A long walk shows its percentage; Cancel stops it and says so.
    let mut h = Harness::builder()
        .with_size(egui::vec2(1400.0, 1200.0))
        .with_max_steps(10)
        .build_ui_state(
            |ui, app: &mut CalcApp| app.ui(ui),
            CalcApp::from_fragment("#scheme=weissman6&K=20"),
        );
    h.step();
    h.step();
    assert!(
        h.query_all_by_label_contains("Computing the constants (sound, K = 20):")
            .next()
            .is_some(),
        "progress with a percentage"
    );
    // The first rows stream in before the walk ends (the engine walks to k0 = 12 first).
    for _ in 0..2000 {
        if has_containing(&h, "so far; rows up to K = 20") {
            break;
        }
        h.step();
    }
    assert!(
        has_containing(&h, "Rows k0 = 1..12 so far")
            || has_containing(&h, "Rows k0 = 1..16 so far"),
        "streamed rows"
    );
    assert!(
        has_label(&h, "D_k0 exact (sound)"),
        "the partial table is drawn"
    );
    assert!(h.state().report().is_none(), "still running");
    h.get_by_label("Cancel").click();
    h.step();
    h.step();
    assert!(has_label(&h, "Cancelled: the tables below are incomplete."));
    assert!(has_containing(&h, "of K = 20 were computed."), "rows kept");
    assert!(h.state().report().is_none());
    h.get_by_label("Compute again").click();
    h.step();
    h.step();
    assert!(
        h.query_all_by_label("Cancel").next().is_some(),
        "running again"
    );
}

#[test]
fn subdivision_view_measures_each_level() {
    let mut app = CalcApp::default();
    app.settings.levels = 3;
    let mut h = harness(app);
    h.run();
    tab(&mut h, "Subdivision");
    assert!(
        has_containing(&h, "against Theorem 1's bound"),
        "measurement table"
    );
    // Chaikin on the closed pentagon: 5, 10, 20, 40 points.
    for n in ["5", "10", "20", "40"] {
        assert!(has_label(&h, n), "level with {n} points");
    }
    assert!(
        has_label(&h, "— (deepest level)"),
        "the blank cell says why"
    );
    h.get_by_label("closed polygon").click();
    h.run();
    assert!(h.state().fragment().contains("closed=0"));
}

#[test]
fn dragged_point_stays_under_the_cursor_and_clicks_add_points() {
    let mut h = harness(CalcApp::default());
    h.run();
    tab(&mut h, "Subdivision");
    h.run();
    let view = h.get_by_label("Reset polygon").rect(); // the canvas is below the buttons
    let _ = view;
    let state_rect = |h: &Harness<'_, CalcApp>, name: &str| -> egui::Rect {
        let s: serde_json::Value = serde_json::from_str(&subdepth_web::api::state_json()).unwrap();
        let r = &s["widgets"][name];
        let _ = h;
        egui::Rect::from_min_size(
            egui::pos2(r[0].as_f64().unwrap() as f32, r[1].as_f64().unwrap() as f32),
            egui::vec2(r[2].as_f64().unwrap() as f32, r[3].as_f64().unwrap() as f32),
        )
    };
    let canvas = state_rect(&h, "subdivision");
    // Where point 1 = (1, 0) is: the fitted view of the default pentagon.
    let pts = h.state().settings.polygon.clone();
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in &pts {
        for d in 0..2 {
            lo[d] = lo[d].min(p[d]);
            hi[d] = hi[d].max(p[d]);
        }
    }
    let span = (hi[0] - lo[0]).max(hi[1] - lo[1]) * 1.3;
    let c = [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0];
    let scale = canvas.width().min(canvas.height()) as f64 / span;
    let screen = |p: [f64; 2]| {
        canvas.center()
            + egui::vec2(
                ((p[0] - c[0]) * scale) as f32,
                (-(p[1] - c[1]) * scale) as f32,
            )
    };
    let start = screen(pts[1]);
    h.hover_at(start);
    h.run();
    h.drag_at(start);
    h.run();
    let end = start + egui::vec2(30.0, -20.0);
    for k in 1..=5 {
        h.hover_at(start + (end - start) * (k as f32 / 5.0));
        h.run();
    }
    h.drop_at(end);
    h.run();
    let moved = h.state().settings.polygon[1];
    let back = screen(moved);
    assert!(
        back.distance(end) < 2.0,
        "the point is under the cursor after release: {back:?} vs {end:?}"
    );
    assert!(
        h.state().settings.beta_from_polygon,
        "β from the edited polygon, by default"
    );
    // A click on empty space adds a point there.
    let n = h.state().settings.polygon.len();
    let empty = canvas.left_top() + egui::vec2(20.0, 20.0);
    h.hover_at(empty);
    h.run();
    h.drag_at(empty);
    h.run();
    h.drop_at(empty);
    h.run();
    assert_eq!(h.state().settings.polygon.len(), n + 1);
}

#[test]
fn phone_tables_are_reachable_by_scrolling() {
    let mut app = CalcApp::default();
    app.settings.tab = subdepth_web::model::Tab::Depth;
    let mut h = harness_sized(app, 390.0, 844.0);
    h.run();
    for _ in 0..60 {
        let b = h.get_by_label("Copy depth CSV").rect();
        if b.bottom() < 844.0 {
            break;
        }
        h.hover_at(egui::pos2(195.0, 300.0));
        h.event(egui::Event::MouseWheel {
            unit: egui::MouseWheelUnit::Point,
            delta: egui::vec2(0.0, -120.0),
            phase: egui::TouchPhase::Move,
            modifiers: Modifiers::NONE,
            source: egui::MouseWheelSource::Unknown,
        });
        h.run();
    }
    let b = h.get_by_label("Copy depth CSV").rect();
    assert!(
        b.bottom() < 844.0,
        "the end of the depth tab is reachable: {b:?}"
    );
}

#[test]
fn phone_tables_scroll_sideways() {
    let mut app = CalcApp::default();
    app.settings.tab = subdepth_web::model::Tab::Depth;
    let mut h = harness_sized(app, 390.0, 2000.0);
    h.run();
    let place = |name: &str| -> egui::Rect {
        let s: serde_json::Value = serde_json::from_str(&subdepth_web::api::state_json()).unwrap();
        let r = &s["widgets"][name];
        egui::Rect::from_min_size(
            egui::pos2(r[0].as_f64().unwrap() as f32, r[1].as_f64().unwrap() as f32),
            egui::vec2(r[2].as_f64().unwrap() as f32, r[3].as_f64().unwrap() as f32),
        )
    };
    let view = place("table-depth-view");
    assert!(
        view.right() <= 390.0,
        "the table's viewport fits the screen: {view:?}"
    );
    assert!(
        place("table-depth-last").right() > 390.0,
        "the last column starts off screen"
    );
    // Sideways wheel (a trackpad swipe) over the table.
    for _ in 0..20 {
        let last = place("table-depth-last");
        if last.right() <= 390.0 {
            break;
        }
        h.hover_at(egui::pos2(200.0, last.center().y));
        h.event(egui::Event::MouseWheel {
            unit: egui::MouseWheelUnit::Point,
            delta: egui::vec2(-60.0, 0.0),
            phase: egui::TouchPhase::Move,
            modifiers: Modifiers::NONE,
            source: egui::MouseWheelSource::Unknown,
        });
        h.run();
    }
    assert!(
        place("table-depth-last").right() <= 390.0,
        "reached by scrolling sideways: {:?}",
        place("table-depth-last")
    );
}

/// On a touch screen (as the browser reports before any touch) the first drag of the page
/// scrolls it; on a desktop without touches a mouse drag selects nothing and scrolls nothing.
#[test]
fn phone_page_scrolls_by_dragging_on_a_touch_screen() {
    for touch in [false, true] {
        let mut h = harness_sized(CalcApp::from_fragment("#scheme=weissman6"), 390.0, 844.0);
        subdepth_web::widgets::set_touch_screen(&h.ctx, touch);
        h.run();
        let before = h.get_by_label("K (largest k0)").rect();
        let x = 200.0;
        h.drag_at(egui::pos2(x, 700.0));
        h.run();
        for y in [650.0, 550.0, 450.0, 350.0, 300.0] {
            h.hover_at(egui::pos2(x, y));
            h.run();
        }
        h.drop_at(egui::pos2(x, 300.0));
        h.run();
        let moved = before.top() - h.get_by_label("K (largest k0)").rect().top();
        if touch {
            assert!(
                (300.0..=500.0).contains(&moved),
                "scrolled by the drag: {moved}"
            );
        } else {
            assert!(moved.abs() < 1.0, "no drag-to-scroll with a mouse: {moved}");
        }
    }
}
