//! `subdepth verify` and `subdepth refine` end to end.

mod common;

use common::{run, tmp_path};

#[test]
fn dlm3_k0_5_states_which_paper_constants_are_not_bounds() {
    let (code, out, err) = run(&["verify", "--scheme", "dlm3", "--k0", "5"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("Not upper bounds: the paper's D_4, D_5"),
        "{out}"
    );
    assert!(out.contains("the published D_4 = 1079/2048 ≈ 0.52686 is NOT an upper bound"));
    assert!(out.contains("39/64"));
    assert!(out.contains("the published D_5 = 2997/8192"));
    assert!(!out.contains("D_3 = 213/256 ≈ 0.83203 is NOT"));
}

#[test]
fn verify_json_has_the_contract_shape() {
    let (code, out, err) = run(&[
        "verify",
        "--scheme",
        "dfh4",
        "--k0",
        "2",
        "--surface",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let c = &v["curve"][1];
    assert_eq!(c["k0"], 2);
    for key in ["paper", "sound", "attained"] {
        assert!(
            c[key]["exact"].is_string() && c[key]["value"].is_number(),
            "{key}"
        );
    }
    assert!(c["paper_is_bound"].is_boolean());
    let s = &v["surface"][1];
    assert_eq!(s["k0"], 2);
    assert_eq!(s["paper_is_bound"], false);
    assert!((s["paper"]["value"].as_f64().unwrap() - 0.40902).abs() < 1e-5);
    assert_eq!(s["attained"], s["sound"]);
    // Without --surface the list is empty but present.
    let (_, out, _) = run(&["verify", "--scheme", "chaikin", "--k0", "1", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["surface"].as_array().unwrap().len(), 0);
}

#[test]
fn emitted_polygon_refines_to_the_attained_ratio() {
    let file = tmp_path("dlm3.txt");
    let (code, _, err) = run(&[
        "verify",
        "--scheme",
        "dlm3",
        "--k0",
        "5",
        "--emit-polygon",
        file.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(text.contains("k0 = 4"), "{text}"); // the first k0 that is not a bound
    let (code, out, err) = run(&[
        "refine",
        "--scheme",
        "dlm3",
        "--polygon",
        file.to_str().unwrap(),
        "--levels",
        "4",
        "--closed",
        "--exact",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let levels = &v["measurements"]["levels"];
    assert_eq!(levels[0]["diff_norm"]["exact"], "1");
    assert_eq!(levels[4]["diff_norm"]["exact"], "39/64");
}

#[test]
fn refine_formats_and_errors() {
    let file = tmp_path("square.txt");
    std::fs::write(&file, "# square\n0, 0\n1 0\n1,1\n0 1\n").unwrap();
    let f = file.to_str().unwrap();
    let (code, out, _) = run(&[
        "refine",
        "--scheme",
        "chaikin",
        "--polygon",
        f,
        "--levels",
        "2",
        "--closed",
    ]);
    assert_eq!(code, 0);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "level,index,parameter,x1,x2");
    assert_eq!(lines.len(), 1 + 4 + 8 + 16);
    assert_eq!(lines[5], "1,0,0,0.25,0");
    let (code, out, _) = run(&[
        "refine",
        "--scheme",
        "chaikin",
        "--polygon",
        f,
        "--levels",
        "3",
        "--format",
        "svg",
    ]);
    assert_eq!(code, 0);
    assert!(out.starts_with("<svg") && out.matches("<polyline").count() == 4);

    std::fs::write(&file, "0 0\n1 0\n1 1 2\n").unwrap();
    let (code, _, err) = run(&[
        "refine",
        "--scheme",
        "chaikin",
        "--polygon",
        f,
        "--levels",
        "1",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("line 3, column 5"), "{err}");
    assert_eq!(err.lines().count(), 1);

    // A blank line between points makes a surface grid: refine takes curves and says so.
    std::fs::write(&file, "\n0 0\n1 0\n\n1 1\n0 1\n\n").unwrap();
    let (code, _, err) = run(&[
        "refine",
        "--scheme",
        "chaikin",
        "--polygon",
        f,
        "--levels",
        "1",
    ]);
    assert_eq!(code, 2);
    assert!(
        err.contains("line 5: a blank line starts a second block of points, so this file is a surface grid of 2 rows"),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1);

    std::fs::write(&file, "0\n1\n").unwrap();
    let (code, _, err) = run(&[
        "refine",
        "--scheme",
        "dfh4",
        "--polygon",
        f,
        "--levels",
        "1",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("too short"), "{err}");
}

#[test]
fn depth_claims_for_table_2() {
    let (code, out, err) = run(&[
        "verify", "--scheme", "chaikin", "--k0", "5", "--beta", "0.1", "--eps", "2.4e-11", "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let row = &v["depth"]["rows"][4];
    assert_eq!(row["paper_depth"], 6);
    assert_eq!(row["paper_as_steps"]["verdict"], "refuted");
    assert!(row["sound_depth"].as_u64().unwrap() > 30);
}

#[test]
fn verify_accepts_hand_typed_rules() {
    let (code, out, err) = run(&[
        "verify",
        "--a0",
        "0, 1/2, 1/2",
        "--a1",
        "1/8, 3/4, 1/8",
        "--k0",
        "4",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("scheme: hand-typed"));
    assert!(out.contains("Not upper bounds: the paper's D_4"), "{out}");
    let (code, _, err) = run(&["verify", "--scheme", "dlm3", "--k0", "0"]);
    assert_eq!(code, 2);
    assert!(err.starts_with("error: k0 must be between 1 and"), "{err}");
    let (code, _, err) = run(&["verify", "--scheme", "dlm3", "--beta", "0.1", "--eps", "-1"]);
    assert_eq!(code, 2);
    assert!(err.contains("eps must be positive"), "{err}");
    // Numbers are read as `depth` reads them: the error names the field and the text.
    let (code, _, err) = run(&[
        "verify", "--scheme", "dlm3", "--beta", "1/", "--eps", "1e-3",
    ]);
    assert_eq!(code, 2);
    assert!(err.starts_with("error: beta '1/': "), "{err}");
    assert_eq!(err.lines().count(), 1);
}

/// The depth claims `verify` checks are the numbers `depth` prints: the paper's `k` (blocks, nearest
/// rounding) and the sound depth (steps), row by row, including the rows without a depth.
#[test]
fn verify_depth_claims_are_the_numbers_depth_prints() {
    for scheme in ["dlm3", "chaikin"] {
        let common = [
            "--scheme", scheme, "--k0", "4", "--beta", "0.1", "--eps", "2.4e-11",
        ];
        let mut args = vec!["verify", "--json", "--depth-points", "64"];
        args.extend(common);
        let (code, out, err) = run(&args);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        let rows = v["depth"]["rows"].as_array().unwrap();
        assert_eq!(rows.len(), 4);
        for (mode, field) in [("paper", "paper_depth"), ("sound", "sound_depth")] {
            let mut args = vec!["depth", "--json", "--mode", mode];
            args.extend(common);
            let (code, out, err) = run(&args);
            assert_eq!(code, 0, "{err}");
            let d: serde_json::Value = serde_json::from_str(&out).unwrap();
            let depth_rows = d["rows"].as_array().unwrap();
            assert_eq!(depth_rows.len(), 4);
            for (r, dr) in rows.iter().zip(depth_rows) {
                assert_eq!(r["k0"], dr["k0"]);
                assert_eq!(
                    r[field], dr["depths"][0]["k"],
                    "{scheme} {mode} k0 = {}",
                    r["k0"]
                );
            }
            if scheme == "dlm3" && mode == "sound" {
                // Sound D_1 = 3/2, D_2 = 1: no depth in rows 1 and 2, in both commands.
                assert!(rows[0][field].is_null() && rows[1][field].is_null());
            }
        }
    }
}
