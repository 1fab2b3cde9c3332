//! The calculator's UI driven like a user would, natively, with `egui_kittest`: widgets are
//! found by their accessible labels.

use egui::{Key, Modifiers};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use subdepth_web::app::CalcApp;

fn harness(app: CalcApp) -> Harness<'static, CalcApp> {
    Harness::builder()
        .with_size(egui::vec2(1000.0, 2400.0))
        .with_max_steps(400)
        .build_ui_state(|ui, app: &mut CalcApp| app.ui(ui), app)
}

fn has_label(h: &Harness<'_, CalcApp>, text: &str) -> bool {
    h.query_all_by_label(text).next().is_some()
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
    assert!(has_label(&h, "D_k0 (Lemma 1, eq. 15), sound mode"));
    assert!(has_label(&h, "D_k0 exact (sound)"));
    assert!(has_label(&h, "eq. (2) holds: Σ a0 = Σ a1 = 1"));
}

#[test]
fn paper_mode_by_radio_button() {
    let mut app = CalcApp::default();
    app.settings
        .load_preset(subdepth_core::presets::preset("dlm3").unwrap());
    let mut h = harness(app);
    h.run();
    assert!(has_label(&h, "39/64"), "sound D_4 of dlm3");
    h.get_by_label("paper").click();
    h.run();
    assert!(has_label(&h, "1079/2048"), "paper D_4 of dlm3");
    assert!(has_label(&h, "D_k0 exact (paper)"));
    assert!(h.state().fragment().contains("mode=paper"));
}

#[test]
fn typing_a_mask_updates_the_table_and_errors_point_at_the_field() {
    let mut h = harness(CalcApp::default());
    h.run();
    // A bad entry: the message names the rule, the index and the column.
    retype(&mut h, "a1[1]", "3/4 + v");
    assert!(
        has_label(&h, "a1[1]: unknown name 'v' at column 7"),
        "inline error at the field"
    );
    assert!(has_label(&h, "a1[1]: unknown name 'v' at column 7") && h.state().report().is_none());
    // Fixing it to a rule that breaks eq. (2).
    retype(&mut h, "a1[1]", "1/2");
    assert!(
        h.query_all_by_label_contains("a1 sums to 3/4")
            .next()
            .is_some(),
        "eq. (2) check"
    );
    // Typed by hand: the request is then the rules, not the preset.
    retype(&mut h, "a1[1]", "3/4");
    retype(&mut h, "a0[0]", "1/2");
    retype(&mut h, "a0[1]", "1/2");
    let r = h.state().report().expect("computed");
    assert_eq!(r.scheme.a0, ["1/2", "1/2"]);
    assert!(r.scheme.name.is_none(), "typed by hand");
    assert!(h.state().fragment().starts_with("a0=1/2;1/2&a1=1/4;3/4"));
}

#[test]
fn parameter_text_changes_the_scheme() {
    let mut app = CalcApp::default();
    app.settings
        .load_preset(subdepth_core::presets::preset("dlg4").unwrap());
    let mut h = harness(app);
    h.run();
    retype(&mut h, "w =", "3/40");
    let r = h.state().report().expect("computed");
    assert_eq!(r.scheme.params["w"], "3/40");
    assert_eq!(r.scheme.name.as_deref(), Some("dlg4"));
    h.get_by_label("w = 0.154 (Tables 1, 5)").click();
    h.run();
    assert_eq!(h.state().report().unwrap().scheme.params["w"], "77/500");
    retype(&mut h, "w =", "3/");
    assert!(
        h.query_all_by_label_contains("parameter w:")
            .next()
            .is_some()
    );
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
    h.get_by_label("Download SVG").click();
    h.run();
    let (name, svg) = h.state().last_download.clone().expect("downloaded");
    assert_eq!(name, "subdepth-plot.svg");
    assert!(svg.starts_with("<svg") && svg.contains("(sound)"), "{svg}");
}

#[test]
fn permalink_restores_and_reports_problems() {
    let mut h = harness(CalcApp::from_fragment("#scheme=dlm3&mode=paper&K=6"));
    h.run();
    let r = h.state().report().expect("computed");
    assert_eq!(r.curve[3].d.exact_string(), "1079/2048");
    assert_eq!(r.k0, 6);
    let mut h = harness(CalcApp::from_fragment("#scheme=nope"));
    h.run();
    assert!(
        h.query_all_by_label_contains("Permalink: unknown scheme 'nope'")
            .next()
            .is_some()
    );
}

#[test]
fn phone_width_renders() {
    let mut h = Harness::builder()
        .with_size(egui::vec2(360.0, 740.0))
        .with_max_steps(400)
        .build_ui_state(|ui, app: &mut CalcApp| app.ui(ui), CalcApp::default());
    h.run();
    assert!(h.state().report().is_some());
    assert!(has_label(&h, "Copy permalink"));
}

#[test]
fn depth_table_is_the_cores_or_says_why_not() {
    let mut app = CalcApp::default();
    app.settings.eps = "1e-3, 1e-6".into();
    let mut h = harness(app);
    h.run();
    let req = h.state().settings.depth_request(subdepth_core::Mode::Sound);
    let direct = subdepth_web::api::depth_json(&req.to_string());
    if subdepth_web::adapter::HAS_DEPTH {
        let view = h.state().depth_view().expect("depth computed");
        assert_eq!(view.text, direct, "shown = computed by the core");
        assert_eq!(view.rows.len(), 5);
        assert!(has_label(&h, "ε = 1e-3") && has_label(&h, "ε = 1e-6"));
        let steps = view.rows[0].depths[0].steps.expect("Chaikin contracts");
        assert!(h.query_all_by_label(&steps.to_string()).next().is_some());
        h.get_by_label("Copy depth LaTeX").click();
        h.run();
        assert!(
            h.state()
                .last_copy
                .as_deref()
                .unwrap_or("")
                .contains("\\toprule")
        );
    } else {
        assert!(direct.contains("error"));
        assert!(h.state().depth_view().is_none());
    }
}

#[test]
fn large_k_runs_in_slices_with_progress() {
    // Count the frames the computation takes: more than one, so the page stays responsive.
    let mut h = Harness::builder()
        .with_size(egui::vec2(1000.0, 2400.0))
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
    let r = app.report().expect("finishes");
    assert_eq!(r.curve.len(), 14);
    assert!(*frames > 2, "computed in {frames} frames");
}

#[test]
fn subdivision_view_measures_each_level() {
    let mut app = CalcApp::default();
    app.settings.levels = 3;
    let mut h = harness(app);
    h.run();
    if subdepth_web::adapter::HAS_REFINE {
        assert!(
            h.query_all_by_label_contains("Measured").next().is_some(),
            "measurement table"
        );
        // Chaikin on the closed pentagon: 5, 10, 20, 40 points.
        for n in ["5", "10", "20", "40"] {
            assert!(has_label(&h, n), "level with {n} points");
        }
        h.get_by_label("closed polygon").click();
        h.run();
        assert!(h.state().fragment().contains("closed=0"));
    }
}
