//! Issue 12 end to end: `constants`, `depth`, `verify`, `refine` (and the refusals of `explain`)
//! for ternary and quaternary schemes, given as presets and as typed masks (`--rules`), and
//! the bad inputs that must exit 2 naming the rule.
//!
//! Every expected number is derived here by hand, not read from the tool:
//! - the ternary 2-point interpolating scheme `1, 0; 2/3, 1/3; 1/3, 2/3` inserts the points at
//!   the thirds of each segment, so every difference is a third of its parent: `D_k = 3^{-k}`,
//!   attained by every polygon, and (being its own limit, `F^k = F^∞`) its depth is 0;
//! - HIDS ternary 4-point at `μ = 1/12`: the difference rules of eq. (3) for arity 3 are
//!   `b0 = (5, 22, −3, 0)/72`, `b1 = (−2, 28, −2, 0)/72`, `b2 = (−3, 22, 5, 0)/72`, so
//!   `D_1 = max_e Σ|b_e| = 32/72 = 4/9`;
//! - DFH quaternary 4-point (cubic Lagrange at 1/8 … 7/8, `/1024`): `b0 = (30, 260, −34, 0)`,
//!   `b1 = (−10, 276, −10, 0)`, `b2 = (−34, 260, 30, 0)`, `b3 = (−21, 149, 149, −21)`, so
//!   `D_1 = 340/1024 = 85/256`.

mod common;

use common::{run, tmp_path};

const TERNARY2: &str = "1, 0; 2/3, 1/3; 1/3, 2/3";
const HIDS_1_12: &str = "0, 1, 0, 0; -5/72, 55/72, 25/72, -1/24; -1/24, 25/72, 55/72, -5/72";

fn json(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = run(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{args:?}: {e}: {out}"))
}

fn third_power(k: u32) -> String {
    format!("1/{}", 3u64.pow(k))
}

#[test]
fn constants_of_the_typed_ternary_two_point_scheme_are_powers_of_a_third() {
    let v = json(&["constants", "--rules", TERNARY2, "--k0", "8", "--json"]);
    assert_eq!(v["scheme"]["arity"], 3);
    assert_eq!(v["scheme"]["rules"][2][1], "2/3");
    let curve = v["curve"].as_array().unwrap();
    assert_eq!(curve.len(), 8);
    for (k, c) in (1..).zip(curve) {
        assert_eq!(c["D"]["exact"], third_power(k), "k0 = {k}");
    }
    // The preset is the same scheme.
    let p = json(&["constants", "--scheme", "ternary2", "--k0", "8", "--json"]);
    assert_eq!(p["curve"], v["curve"]);
}

#[test]
fn constants_of_hids_and_the_quaternary_dfh_scheme_match_the_hand_derivation() {
    let typed = json(&["constants", "--rules", HIDS_1_12, "--k0", "2", "--json"]);
    assert_eq!(typed["curve"][0]["D"]["exact"], "4/9");
    let preset = json(&["constants", "--scheme", "hids4", "--k0", "2", "--json"]);
    assert_eq!(preset["curve"], typed["curve"]);
    let q = json(&[
        "constants",
        "--scheme",
        "dfh4-quaternary",
        "--k0",
        "1",
        "--json",
    ]);
    assert_eq!(q["scheme"]["arity"], 4);
    assert_eq!(q["curve"][0]["D"]["exact"], "85/256");
    // The human report names the arity and every rule.
    let (code, out, err) = run(&["constants", "--scheme", "dfh4-quaternary", "--k0", "1"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("arity m = 4"), "{out}");
    assert!(
        out.contains("a3 = (-21/1024, 135/1024, 945/1024, -35/1024)"),
        "{out}"
    );
}

#[test]
fn depth_of_the_ternary_two_point_scheme_is_zero() {
    // F^k = F^∞ for a piecewise-linear interpolating scheme: no refinement is needed.
    for spec in [["--scheme", "ternary2"], ["--rules", TERNARY2]] {
        let mut args = vec![
            "depth", "--k0", "3", "--beta", "1/10", "--eps", "1e-9", "--json",
        ];
        args.extend(spec);
        let v = json(&args);
        assert_eq!(v["gamma"]["exact"], "0");
        for row in v["rows"].as_array().unwrap() {
            assert_eq!(row["depths"][0]["steps"], 0, "{row}");
        }
    }
}

#[test]
fn depth_of_hids_is_the_same_for_preset_and_typed_mask_and_grows_as_eps_shrinks() {
    let run_depth = |spec: [&str; 2]| {
        let mut args = vec![
            "depth", "--k0", "2", "--beta", "1/10", "--eps", "1e-3", "--eps", "1e-6", "--json",
        ];
        args.extend(spec);
        json(&args)
    };
    let p = run_depth(["--scheme", "hids4"]);
    let t = run_depth(["--rules", HIDS_1_12]);
    assert_eq!(p["rows"], t["rows"]);
    for row in p["rows"].as_array().unwrap() {
        let (a, b) = (&row["depths"][0]["steps"], &row["depths"][1]["steps"]);
        assert!(a.as_u64().unwrap() < b.as_u64().unwrap(), "{row}");
    }
}

#[test]
fn verify_attains_the_sound_constants_of_ternary_and_quaternary_schemes() {
    let v = json(&["verify", "--rules", TERNARY2, "--k0", "4", "--json"]);
    for (k, c) in (1..).zip(v["curve"].as_array().unwrap()) {
        assert_eq!(c["attained"]["exact"], third_power(k), "k0 = {k}");
        assert_eq!(c["sound_attained"], true);
    }
    let v = json(&[
        "verify",
        "--scheme",
        "hids4",
        "--k0",
        "2",
        "--surface",
        "--json",
    ]);
    assert_eq!(v["curve"][0]["attained"]["exact"], "4/9");
    for c in v["curve"].as_array().unwrap() {
        assert_eq!(c["sound_attained"], true, "{c}");
    }
    for c in v["surface"].as_array().unwrap() {
        assert_eq!(c["sound_attained"], true, "{c}");
    }
    let v = json(&[
        "verify",
        "--scheme",
        "dfh4-quaternary",
        "--k0",
        "2",
        "--json",
    ]);
    assert_eq!(v["curve"][0]["attained"]["exact"], "85/256");
    assert_eq!(v["curve"][1]["sound_attained"], true);
}

#[test]
fn verify_emits_a_ternary_worst_polygon_that_refine_reproduces() {
    let path = tmp_path("ternary-worst.txt");
    let p = path.to_str().unwrap();
    let (code, _, err) = run(&[
        "verify",
        "--scheme",
        "hids4",
        "--k0",
        "2",
        "--emit-polygon",
        p,
    ]);
    assert_eq!(code, 0, "{err}");
    let v = json(&[
        "refine",
        "--scheme",
        "hids4",
        "--polygon",
        p,
        "--levels",
        "2",
        "--closed",
        "--exact",
        "--json",
    ]);
    // 17/108 = D_2 of HIDS at μ = 1/12 (docs/ternary-findings.md, the slow reference's value).
    assert_eq!(
        v["measurements"]["levels"][2]["diff_norm"]["exact"],
        "17/108"
    );
    assert_eq!(v["measurements"]["levels"][0]["diff_norm"]["exact"], "1");
}

#[test]
fn refine_cuts_a_closed_polygon_in_thirds() {
    let path = tmp_path("zigzag.txt");
    std::fs::write(&path, "0\n3\n6\n3\n").unwrap();
    let (code, out, err) = run(&[
        "refine",
        "--rules",
        TERNARY2,
        "--polygon",
        path.to_str().unwrap(),
        "--levels",
        "1",
        "--closed",
        "--exact",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    let level1: Vec<(String, String)> = out
        .lines()
        .filter(|l| l.starts_with("1,"))
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f[2].to_string(), f[3].to_string())
        })
        .collect();
    let want: Vec<(String, String)> = [0, 1, 2, 3, 4, 5, 6, 5, 4, 3, 2, 1]
        .iter()
        .enumerate()
        .map(|(i, x)| {
            let p = if i % 3 == 0 {
                (i / 3).to_string()
            } else {
                format!("{i}/3")
            };
            (p, x.to_string())
        })
        .collect();
    assert_eq!(level1, want);
}

#[test]
fn refine_keeps_m_times_n_minus_t_points_of_an_open_polygon() {
    let path = tmp_path("open8.txt");
    std::fs::write(&path, "0 0\n1 2\n2 1\n3 3\n4 0\n5 1\n6 2\n7 0\n").unwrap();
    let v = json(&[
        "refine",
        "--scheme",
        "dfh4-quaternary",
        "--polygon",
        path.to_str().unwrap(),
        "--levels",
        "2",
        "--json",
    ]);
    // t = 3: 8 → 4 (8 − 3) = 20 → 4 (20 − 3) = 68 points, at parameters i / 4^k.
    let levels = v["levels"].as_array().unwrap();
    let counts: Vec<usize> = levels
        .iter()
        .map(|l| l["points"].as_array().unwrap().len())
        .collect();
    assert_eq!(counts, [8, 20, 68]);
    assert_eq!(levels[2]["parameters"][5], "5/16");
}

#[test]
fn bad_arity_input_exits_2_naming_the_rule() {
    for (rules, says) in [
        ("1, 0; 1; 1/2, 1/2", "a1 has 1"),
        ("1, 0", "1 rule(s)"),
        ("1, 0; 2/3, 1/3; 1/3, 1/3", "a2 sums to 2/3"),
        ("1, 0; ; 1/3, 2/3", "a1 is empty"),
        ("1, 0; 2/3, x; 1/3, 2/3", "a1[1]"),
    ] {
        for cmd in ["constants", "depth", "verify"] {
            let mut args = vec![cmd, "--rules", rules];
            if cmd == "depth" {
                args.extend(["--beta", "1/10", "--eps", "1e-3"]);
            }
            let (code, out, err) = run(&args);
            assert_eq!(code, 2, "{args:?}: {out}");
            assert!(err.contains(says), "{args:?}: {err}");
        }
    }
    // Rules of different lengths are accepted with --pad (the shorter padded with zeros).
    let v = json(&[
        "constants",
        "--rules",
        "1, 0; 1; 1/2, 1/2",
        "--pad",
        "--k0",
        "1",
        "--json",
    ]);
    assert_eq!(v["scheme"]["rules"][1], serde_json::json!(["1", "0"]));
    // --rules with --a0/--a1 is refused.
    let (code, _, err) = run(&["constants", "--rules", TERNARY2, "--a0", "1", "--a1", "1"]);
    assert_eq!(code, 2);
    assert!(err.contains("--rules") && err.contains("--a0"), "{err}");
}

#[test]
fn explain_refuses_an_m_ary_scheme_naming_its_arity() {
    let (code, _, err) = run(&["explain", "--scheme", "hids4"]);
    assert_eq!(code, 2);
    assert!(err.contains("arity 3"), "{err}");
}

#[test]
fn verify_caps_k0_per_arity_and_says_so() {
    // 3^10 ≤ 2^16 < 3^11: the worst-case polygon of row 11 would grow by 3^11.
    let (code, _, err) = run(&["verify", "--scheme", "ternary2", "--k0", "11"]);
    assert_eq!(code, 2);
    assert!(err.contains("at most 10 for arity 3 (got 11)"), "{err}");
}

#[test]
fn plot_of_a_ternary_scheme_draws_the_sound_lines_and_says_why_not_paper() {
    let path = tmp_path("hids4.svg");
    let (code, _, err) = run(&[
        "plot",
        "--scheme",
        "hids4",
        "--k0",
        "2",
        "--beta",
        "1/10",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("paper-mode depth is not available for arity 3"),
        "{err}"
    );
    let svg = std::fs::read_to_string(&path).unwrap();
    assert!(
        svg.starts_with("<svg") && svg.contains("<polyline"),
        "{svg}"
    );
}

#[test]
fn sweep_of_the_hids_tension_matches_the_hand_derivation_for_preset_and_typed_rules() {
    // μ = 1/15: a1 = (−6, 68, 32, −4)/90, so b0 = (6, 28, −4, 0)/90, b1 = (−2, 34, −2, 0)/90,
    // b2 = (−4, 28, 6, 0)/90 and D_1 = 38/90 = 19/45; μ = 1/12: 4/9 (module docs).
    let hids = "0, 1, 0, 0; -1/18 - mu/6, 13/18 + mu/2, 7/18 - mu/2, -1/18 + mu/6; \
                -1/18 + mu/6, 7/18 - mu/2, 13/18 + mu/2, -1/18 - mu/6";
    let mut ds = Vec::new();
    for spec in [["--scheme", "hids4"], ["--rules", hids]] {
        let mut args = vec![
            "sweep",
            "--param",
            "mu=1/15:1/12:1/60",
            "--k0",
            "1",
            "--format",
            "json",
        ];
        args.extend(spec);
        let v = json(&args);
        let d: Vec<String> = v["samples"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x["D"]["exact"].as_str().unwrap().to_string())
            .collect();
        assert_eq!(d.first().map(String::as_str), Some("19/45"), "{v}");
        assert_eq!(d.last().map(String::as_str), Some("4/9"), "{v}");
        ds.push(d);
    }
    assert_eq!(ds[0], ds[1]);
}
