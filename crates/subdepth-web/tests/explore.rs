//! Issue 14's web half driven like a user would, natively (`egui_kittest`): a click on a row of
//! the `D_k0` table opens its Explain panel, Step advances the animation, the Sweep tab computes
//! and a click on its chart sets the parameter. The expected numbers are the paper's (Table 1,
//! PAPER-FINDINGS.md) or the core's `constants` for the same request, never the panel's own.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use subdepth_core::Mode;
use subdepth_core::request::{ConstantsRequest, SchemeSpec};
use subdepth_web::app::CalcApp;
use subdepth_web::model::Tab;

fn harness(app: CalcApp, w: f32, h: f32) -> Harness<'static, CalcApp> {
    Harness::builder()
        .with_size(egui::vec2(w, h))
        .with_max_steps(2000)
        .build_ui_state(|ui, app: &mut CalcApp| app.ui(ui), app)
}

fn with_preset(name: &str, mode: Mode) -> CalcApp {
    let mut app = CalcApp::default();
    app.settings
        .load_preset(subdepth_core::presets::preset(name).unwrap());
    app.settings.mode = mode;
    app
}

/// The widget places the page reports to `state().widgets`.
fn place(name: &str) -> egui::Rect {
    let s: serde_json::Value = serde_json::from_str(&subdepth_web::api::state_json()).unwrap();
    let r = &s["widgets"][name];
    let f = |i: usize| r[i].as_f64().unwrap_or_else(|| panic!("no widget {name}")) as f32;
    egui::Rect::from_min_size(egui::pos2(f(0), f(1)), egui::vec2(f(2), f(3)))
}

fn click_at(h: &mut Harness<'_, CalcApp>, pos: egui::Pos2) {
    h.event(egui::Event::PointerMoved(pos));
    h.step();
    for pressed in [true, false] {
        h.event(egui::Event::PointerButton {
            pos,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: Default::default(),
        });
        h.step();
    }
    h.run();
}

fn d_of(name: &str, mode: Mode, k0: usize) -> String {
    let r = ConstantsRequest {
        scheme: SchemeSpec {
            scheme: Some(name.into()),
            ..Default::default()
        },
        k0: Some(k0),
        mode: Some(mode),
        which: None,
    }
    .run()
    .unwrap();
    r.curve[k0 - 1].d.to_string()
}

#[test]
fn a_click_on_a_row_explains_it() {
    for (mode, want) in [(Mode::Paper, "1079/2048"), (Mode::Sound, "39/64")] {
        let mut h = harness(with_preset("dlm3", mode), 1400.0, 1600.0);
        h.run();
        assert!(h.state().explain_shown().is_none());
        click_at(&mut h, place("row-constants-4").center());
        let e = h.state().explain_shown().expect("row 4 selected");
        assert_eq!(e.k0, 4);
        assert_eq!(e.sum.as_deref(), Some(want), "{mode}");
        assert_eq!(want, d_of("dlm3", mode, 4));
        assert!(!e.animated);
        // The attaining class is marked in the class table.
        assert!(h.query_all_by_label_contains(" = max").next().is_some());
        if mode == Mode::Sound {
            assert!(
                h.query_all_by_label_contains("not an upper bound")
                    .next()
                    .is_some(),
                "the sound panel says why the paper's 1079/2048 differs"
            );
        }
    }
}

#[test]
fn step_advances_the_animation_and_large_rows_say_why() {
    let mut h = harness(with_preset("chaikin", Mode::Sound), 1400.0, 1600.0);
    h.run();
    click_at(&mut h, place("row-constants-3").center());
    let e = h.state().explain_shown().unwrap();
    assert_eq!((e.level, e.animated), (1, true));
    assert_eq!(e.sum.as_deref(), Some("1/8"));
    h.get_by_label("Step").click();
    h.run();
    assert_eq!(h.state().explain_shown().unwrap().level, 2);
    h.get_by_label("Step").click();
    h.run();
    assert_eq!(h.state().explain_shown().unwrap().level, 3);
    h.get_by_label("Step").click();
    h.run();
    assert_eq!(
        h.state().explain_shown().unwrap().level,
        1,
        "wraps after k0 = 3"
    );
    click_at(&mut h, place("row-constants-5").center());
    let e = h.state().explain_shown().unwrap();
    assert!(e.error.unwrap().contains("not explained"));
    assert!(
        h.query_all_by_label_contains("is not explained")
            .next()
            .is_some()
    );
}

#[test]
fn sweep_tab_computes_and_a_click_sets_w() {
    let mut app = with_preset("dlg4", Mode::Sound);
    app.settings.tab = Tab::Sweep;
    let mut h = harness(app, 1400.0, 1600.0);
    h.run();
    let s = h.state().sweep_shown();
    assert_eq!(s.status, "done", "{s:?}");
    assert_eq!(
        (s.samples, s.total, s.range.as_str()),
        (51, 51, "0:1/8:1/400")
    );
    assert!(s.published.contains(&"3/40".to_string()));
    assert!(!s.minimisers.is_empty());
    let chart = place("sweep-rate-chart");
    click_at(&mut h, chart.lerp_inside(egui::vec2(0.7, 0.5)));
    let w = h.state().sweep_shown().set.expect("a click sets w");
    assert_eq!(h.state().settings.params["w"], w);
    assert_ne!(w, "1/16");
    h.run();
    let r = h.state().report().expect("recomputed");
    assert_eq!(r.scheme.params["w"], w);
}

#[test]
fn sweep_without_a_parameter_says_so() {
    let mut app = with_preset("chaikin", Mode::Sound);
    app.settings.tab = Tab::Sweep;
    let mut h = harness(app, 390.0, 1600.0);
    h.run();
    assert_eq!(h.state().sweep_shown().status, "none");
    assert!(
        h.query_all_by_label_contains("has no parameter")
            .next()
            .is_some()
    );
}

#[test]
fn the_sweep_range_is_in_the_permalink() {
    // A range typed into the Sweep tab's fields is in the link, and the link restores it.
    let app = CalcApp::from_fragment("#scheme=dlg4&K=8&tab=sweep&sweep=0:1/16:1/160:6");
    assert!(app.link_problems.is_empty(), "{:?}", app.link_problems);
    let mut h = harness(app, 1400.0, 1600.0);
    h.run();
    let s = h.state().sweep_shown();
    assert_eq!(s.status, "done", "{s:?}");
    // 0, 1/160, …, 1/16: 11 samples, each its own walk to k0 = 6.
    assert_eq!(
        (s.range.as_str(), s.samples, s.total),
        ("0:1/16:1/160", 11, 11)
    );
    let link = h.state().fragment();
    assert!(
        link.contains("sweep=0%3A1%2F16%3A1%2F160%3A6") || link.contains("sweep=0:1/16:1/160:6"),
        "{link}"
    );
    let again = CalcApp::from_fragment(&link);
    let mut h2 = harness(again, 1400.0, 1600.0);
    h2.run();
    assert_eq!(h2.state().sweep_shown().range, "0:1/16:1/160");
    assert_eq!(h2.state().fragment(), link, "the link round-trips");
    // The default range writes no key (the link stays short).
    let mut h3 = harness(
        CalcApp::from_fragment("#scheme=dlg4&K=8&tab=sweep"),
        1400.0,
        1600.0,
    );
    h3.run();
    assert_eq!(h3.state().sweep_shown().range, "0:1/8:1/400");
    assert!(!h3.state().fragment().contains("sweep="));
    // A malformed range is a problem named in the link's report, and the default is used.
    let bad = CalcApp::from_fragment("#scheme=dlg4&sweep=0:1/8");
    assert_eq!(bad.link_problems.len(), 1);
    assert!(
        bad.link_problems[0].contains("FROM:TO:STEP:K0"),
        "{:?}",
        bad.link_problems
    );
}
