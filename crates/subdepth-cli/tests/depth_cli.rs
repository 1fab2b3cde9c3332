//! `subdepth depth`, `reproduce` and `plot`: exit codes, one-line errors, JSON shapes.

mod common;

use common::{run, tmp_path};

fn one_line_error(args: &[&str], needle: &str) {
    let (code, out, err) = run(args);
    assert_eq!(code, 2, "{args:?}: stdout {out} stderr {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    assert!(err.starts_with("error: "), "{err}");
    assert!(err.contains(needle), "{args:?}: {err} lacks {needle}");
}

fn tmp(name: &str, text: &str) -> std::path::PathBuf {
    let p = tmp_path(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn depth_json_has_the_issue_shape() {
    let (code, out, err) = run(&[
        "depth",
        "--scheme",
        "chaikin",
        "--beta",
        "0.1",
        "--eps",
        "0.0008,2.40e-11",
        "--mode",
        "paper",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["mode"], "paper");
    assert_eq!(v["gamma"]["exact"], "1/4");
    assert_eq!(v["beta"]["exact"], "1/10");
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 5);
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(row["k0"], i + 1);
        assert!(row["constant"]["exact"].is_string());
        assert!(row["constant"]["value"].is_number());
        let d = row["depths"].as_array().unwrap();
        assert_eq!(d[0]["eps"], "0.0008");
        assert_eq!(d[1]["eps"], "2.40e-11");
        let k = d[1]["k"].as_u64().unwrap();
        assert_eq!(d[1]["steps"].as_u64().unwrap(), k * (i as u64 + 1));
    }
    // Table 2 as printed, row k0 = 1 and row k0 = 5 at ε = 2.40e-11.
    assert_eq!(rows[0]["depths"][1]["k"], 31);
    assert_eq!(rows[4]["depths"][1]["k"], 6);
}

#[test]
fn depth_sound_reports_no_depth_as_null() {
    let (code, out, err) = run(&[
        "depth", "--scheme", "dlm3", "--beta", "1/30", "--eps", "1e-3", "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["mode"], "sound");
    assert!(v["rows"][0]["depths"][0]["k"].is_null());
    assert!(v["rows"][0]["depths"][0]["steps"].is_null());
    assert!(v["rows"][1]["depths"][0]["k"].is_null());
    let n3 = v["rows"][2]["depths"][0]["steps"].as_u64().unwrap();
    let n5 = v["rows"][4]["depths"][0]["steps"].as_u64().unwrap();
    assert!(n5 <= n3);
    // Human output says so in words.
    let (code, out, _) = run(&[
        "depth", "--scheme", "dlm3", "--beta", "1/30", "--eps", "1e-3",
    ]);
    assert_eq!(code, 0);
    assert!(out.contains("no depth"));
}

#[test]
fn depth_from_polygon_files() {
    let p = tmp("square.txt", "# a closed square\n0, 0\n1 0\n\n");
    let (code, out, err) = run(&[
        "depth",
        "--scheme",
        "chaikin",
        "--polygon",
        p.to_str().unwrap(),
        "--eps",
        "1e-3",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["beta"]["exact"], "1");
    let g = tmp("grid.txt", "0 0 0\n1 0 0\n\n0 1 0\n1 1 1/2\n");
    let (code, out, err) = run(&[
        "depth",
        "--scheme",
        "chaikin",
        "--polygon",
        g.to_str().unwrap(),
        "--eps",
        "1e-3",
        "--surface",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["surface"], true);
    assert_eq!(v["betas"].as_array().unwrap().len(), 3);
}

#[test]
fn bad_input_gives_one_line_errors() {
    one_line_error(
        &[
            "depth", "--scheme", "chaikin", "--beta", "0.1", "--eps", "0",
        ],
        "positive",
    );
    one_line_error(
        &[
            "depth", "--scheme", "chaikin", "--beta", "-1", "--eps", "1e-3",
        ],
        "negative",
    );
    one_line_error(
        &[
            "depth", "--scheme", "chaikin", "--beta", "1/", "--eps", "1e-3",
        ],
        "beta",
    );
    let ragged = tmp("ragged.txt", "0 0\n1 0 2\n");
    one_line_error(
        &[
            "depth",
            "--scheme",
            "chaikin",
            "--polygon",
            ragged.to_str().unwrap(),
            "--eps",
            "1e-3",
        ],
        "line 2, column 5",
    );
    let bad = tmp("bad.txt", "0 0\n1 x\n");
    one_line_error(
        &[
            "depth",
            "--scheme",
            "chaikin",
            "--polygon",
            bad.to_str().unwrap(),
            "--eps",
            "1e-3",
        ],
        "line 2, column 3",
    );
    // A curve file with a blank line between points is two blocks (a grid): named, not joined.
    let split = tmp("split.txt", "0 0\n1 0\n\n1 1\n");
    one_line_error(
        &[
            "depth",
            "--scheme",
            "chaikin",
            "--polygon",
            split.to_str().unwrap(),
            "--eps",
            "1e-3",
        ],
        "line 4: a blank line starts a second block of points, so this file is a surface grid of 2 rows; a curve takes one block: remove the blank lines between its points, or add surface for a surface",
    );
    let empty = tmp("empty.txt", "# nothing\n\n");
    one_line_error(
        &[
            "depth",
            "--scheme",
            "chaikin",
            "--polygon",
            empty.to_str().unwrap(),
            "--eps",
            "1e-3",
        ],
        "empty",
    );
    one_line_error(
        &[
            "depth",
            "--scheme",
            "chaikin",
            "--polygon",
            "/nonexistent/p.txt",
            "--eps",
            "1e-3",
        ],
        "cannot read",
    );
    one_line_error(&["reproduce", "--table", "13"], "13");
    one_line_error(
        &[
            "plot", "--scheme", "chaikin", "--beta", "0.1", "--out", "x.pdf",
        ],
        ".svg or .png",
    );
    one_line_error(
        &[
            "plot",
            "--scheme",
            "chaikin",
            "--beta",
            "0.1",
            "--eps-range",
            "1e-2:1e-12",
            "--out",
            "x.svg",
        ],
        "0 < LO < HI",
    );
}

#[test]
fn no_contraction_is_no_depth_not_a_number() {
    let (code, out, err) = run(&[
        "depth", "--a0", "2,-1", "--a1", "-1,2", "--beta", "1", "--eps", "1e-3", "--k0", "3",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for row in v["rows"].as_array().unwrap() {
        assert!(row["depths"][0]["k"].is_null(), "{row}");
    }
}

#[test]
fn reproduce_summary_agrees_with_the_core() {
    let (code, out, err) = run(&["reproduce"]);
    assert_eq!(code, 0, "{err}");
    for t in subdepth_core::reproduce::reproduce(None) {
        let line = format!("Table {}: {}/{} cells", t.table, t.matched, t.cells);
        assert_eq!(
            out.lines().filter(|l| *l == line).count(),
            1,
            "missing summary line {line}"
        );
    }
    // docs/PAPER-FINDINGS.md's counts, read from the command's own summary.
    for (n, want, cells) in [
        (1, 25, 25),
        (2, 29, 30),
        (3, 18, 21),
        (4, 29, 30),
        (5, 34, 35),
        (6, 34, 35),
        (7, 25, 25),
        (8, 30, 30),
        (9, 21, 21),
        (10, 29, 30),
        (11, 29, 30),
        (12, 29, 30),
    ] {
        let line = out
            .lines()
            .find(|l| l.starts_with(&format!("Table {n}: ")))
            .unwrap();
        let got: usize = line
            .split(": ")
            .nth(1)
            .unwrap()
            .split('/')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        assert!(got >= want, "{line}");
        assert!(line.ends_with(&format!("/{cells} cells")), "{line}");
    }
    assert!(out.contains('✓') && out.contains('✗'));
}

#[test]
fn reproduce_json_shape() {
    let (code, out, err) = run(&["reproduce", "--table", "4", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let t = &v["tables"][0];
    assert_eq!(t["table"], 4);
    assert_eq!(t["cells"], 30);
    assert!(t["matched"].as_u64().unwrap() >= 29);
    assert_eq!(t["rule"], "nearest");
    assert!(t["beta"]["exact"].is_string());
    assert_eq!(t["fits"].as_array().unwrap().len(), 2);
}

#[test]
fn plot_writes_svg() {
    let dir = std::env::temp_dir().join(format!("subdepth-plot-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("depth.svg");
    let (code, _, err) = run(&[
        "plot",
        "--scheme",
        "dfh4",
        "--beta",
        "0.09",
        "--eps-range",
        "1e-8:1e-2",
        "--samples",
        "12",
        "--k0",
        "3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(svg.starts_with("<svg") || svg.contains("<svg"));
    // Sound solid and paper dashed: the dashed series is drawn as many short segments.
    assert!(svg.matches("<polyline").count() + svg.matches("<line").count() >= 6);
}
