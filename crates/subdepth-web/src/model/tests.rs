use super::*;

#[test]
fn fragment_round_trip() {
    let mut s = Settings::default();
    s.load_preset(preset("dlg4").unwrap());
    s.params.insert("w".into(), "3/40".into());
    s.mode = Mode::Paper;
    s.k0 = 7;
    s.kind = Kind::Surface;
    s.eps = "1e-3, 2.4e-11".into();
    s.dark = false;
    s.beta_from_polygon = true;
    s.polygon = vec![[0.0, 0.5], [1.25, -3.0]];
    s.closed = false;
    s.levels = 6;
    let f = s.to_fragment();
    assert!(f.starts_with("scheme=dlg4&p.w=3/40&mode=paper&K=7"), "{f}");
    let (t, problems) = Settings::from_fragment(&format!("#{f}"));
    assert!(problems.is_empty(), "{problems:?}");
    assert_eq!(t, s);
}

#[test]
fn every_preset_loads_untouched() {
    for p in all_presets() {
        let (s, problems) = Settings::from_fragment(&format!("scheme={}", p.name));
        assert!(problems.is_empty(), "{}: {problems:?}", p.name);
        assert_eq!(
            s.active_preset().map(|q| q.name),
            Some(p.name),
            "{}",
            p.name
        );
        assert_eq!(s.arity(), p.arity(), "{}", p.name);
    }
}

#[test]
fn arity_in_permalinks() {
    // A ternary preset: its link names the arity, and loading it gives three rules.
    let (s, problems) = Settings::from_fragment("scheme=ternary2&K=8");
    assert!(problems.is_empty(), "{problems:?}");
    assert_eq!(s.arity(), 3);
    assert_eq!(s.rules()[2], ["1/3", "2/3"]);
    assert!(s.to_fragment().contains("arity=3"), "{}", s.to_fragment());
    let spec = s.scheme_spec();
    assert_eq!(spec.scheme.as_deref(), Some("ternary2"));
    // Typed quaternary rules survive the link, as `rules` in the request.
    let mut t = Settings::default();
    t.set_arity(5);
    assert_eq!(t.arity(), 5);
    assert_eq!(t.rules()[0], ["1", "0"]);
    assert_eq!(t.rules()[3], ["2/5", "3/5"]);
    t.rule_mut(4)[0] = "1/5 + 0*x".into();
    let (u, problems) = Settings::from_fragment(&t.to_fragment());
    assert!(problems.is_empty(), "{problems:?}");
    assert_eq!(u.rules(), t.rules());
    let rules = u.scheme_spec().rules.expect("hand-typed m-ary rules");
    assert_eq!(rules.len(), 5);
    assert!(u.scheme_spec().a0.is_none());
    // An arity that does not match the rules is reported, and the rules win.
    let (v, problems) = Settings::from_fragment("a0=1;0&a1=1/2;1/2&arity=3");
    assert_eq!(v.arity(), 2);
    assert!(problems[0].contains("arity=3"), "{problems:?}");
    // K above the arity's cap is refused by name.
    let (_, problems) = Settings::from_fragment("scheme=ternary2&K=14");
    assert!(problems[0].contains("for arity 3"), "{problems:?}");
    // Back to binary: the default preset.
    t.set_arity(2);
    assert_eq!((t.arity(), t.preset.as_deref()), (2, Some(DEFAULT_PRESET)));
}

#[test]
fn typed_rules_round_trip() {
    let mut s = Settings {
        a0: vec!["3/4".into(), "1/4 + 0*x".into()],
        a1: vec!["1/4".into(), "3/4".into()],
        ..Default::default()
    };
    s.params.insert("x".into(), "2^-3".into());
    let f = s.to_fragment();
    let (t, problems) = Settings::from_fragment(&f);
    assert!(problems.is_empty());
    assert_eq!(t.a0, s.a0);
    assert_eq!(t.params, s.params);
    assert_eq!(t.scheme_spec().a0.unwrap(), s.a0);
}

#[test]
fn the_constants_request_walks_the_kind_shown() {
    let mut s = Settings::default();
    assert_eq!(s.kind, Kind::Curve);
    let v = serde_json::to_value(s.constants_request()).unwrap();
    assert_eq!(v["which"], "curve");
    s.kind = Kind::Surface;
    let v = serde_json::to_value(s.constants_request()).unwrap();
    assert_eq!(v["which"], "surface");
    // The depth table of the kind shown reuses that walk.
    let c = crate::requests::EngineRequest::Constants(s.constants_request());
    assert!(crate::pool::reuses(&s.depth_request(s.mode), &c));
}

#[test]
fn depth_request_shape() {
    let mut s = Settings {
        eps: "1e-3, 2^-20".into(),
        ..Default::default()
    };
    let r = s.depth_request(Mode::Paper);
    assert_eq!(r.scheme.scheme.as_deref(), Some("chaikin"));
    assert_eq!(r.mode, Some(Mode::Paper));
    assert_eq!(r.eps, ["1e-3", "2^-20"]);
    assert_eq!(r.beta.as_deref(), Some("1/10"));
    assert!(r.scheme.a0.is_none());
    let v = serde_json::to_value(&r).unwrap();
    assert_eq!(v["scheme"], "chaikin");
    assert_eq!(v["eps"], serde_json::json!(["1e-3", "2^-20"]));
    s.beta_from_polygon = true;
    let v = serde_json::to_value(s.depth_request(Mode::Sound)).unwrap();
    assert_eq!(v["polygon"][1], serde_json::json!(["1", "0"]));
    assert_eq!(v["closed"], true);
    assert!(v["beta"].is_null());
}

#[test]
fn old_links_load_and_new_keys_round_trip() {
    // A link written before the tabs existed.
    let (s, problems) = Settings::from_fragment(
        "scheme=dlg4&p.w=3/40&mode=paper&K=7&kind=curve&beta=1/10&eps=1e-3&poly=0,0;1,0&closed=1&levels=4&theme=dark",
    );
    assert!(problems.is_empty(), "{problems:?}");
    assert_eq!((s.tab, s.both_modes, s.k0), (Tab::Constants, true, 7));
    let t = Settings {
        tab: Tab::Plot,
        both_modes: false,
        ..s
    };
    let (u, problems) = Settings::from_fragment(&t.to_fragment());
    assert!(problems.is_empty(), "{problems:?}");
    assert_eq!(u, t);
    // The struct is also plain serde data.
    let json = serde_json::to_string(&t).unwrap();
    assert_eq!(serde_json::from_str::<Settings>(&json).unwrap(), t);
}

#[test]
fn bad_fragment_reports() {
    let (s, problems) = Settings::from_fragment("scheme=nope&mode=x&K=99");
    assert_eq!(problems.len(), 3, "{problems:?}");
    assert_eq!(s.preset.as_deref(), Some(DEFAULT_PRESET));
}
