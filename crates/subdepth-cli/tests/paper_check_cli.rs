//! Paper-mode depth cells marked "not a bound" or "holds on the worst case" (issue 8).

mod common;

use common::{run, tmp_path};

/// Independent derivation: Chaikin on the open polygon (0, 1) keeps two points, and at
/// parameter 0 level n has `1/2 − 2^-(n+1)` while the limit is `1/2`, so
/// `‖F^∞ − F^n‖∞ ≥ 2^-(n+1)`. Theorem 3 with the ceiling at k0 = 5 (`D_5 = 1/32`, `γβ = 1/4`):
/// `log_32(1/4 / (2.5e-7 · 31/32)) = 3.995…`, so 4 blocks = 20 steps, where the error is at
/// least `2^-21 ≈ 4.77e-7 > ε`.
#[test]
fn chaikin_segment_paper_depth_is_marked_not_a_bound() {
    let file = tmp_path("segment.txt");
    std::fs::write(&file, "0\n1\n").unwrap();
    let f = file.to_str().unwrap();
    let args = [
        "depth",
        "--scheme",
        "chaikin",
        "--polygon",
        f,
        "--eps",
        "2.5e-7",
        "--mode",
        "paper",
        "--rounding",
        "ceiling",
    ];
    let (code, out, err) = run(&[&args[..], &["--json"]].concat());
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let cell = &v["rows"][4]["depths"][0];
    assert_eq!(
        (cell["k"].as_u64(), cell["steps"].as_u64()),
        (Some(4), Some(20))
    );
    assert_eq!(cell["check"]["verdict"], "not a bound", "{cell}");
    let lower = cell["check"]["error_lower"]["value"].as_f64().unwrap();
    assert!(lower > 2.5e-7 && lower <= 2f64.powi(-21), "{lower}");
    assert!(
        cell["check"]["proof"]
            .as_str()
            .unwrap()
            .contains("subdepth refine")
    );
    // k0 = 1: 21 steps, error 2^-22 ≈ 2.38e-7 ≤ ε: never marked "not a bound".
    let c1 = &v["rows"][0]["depths"][0];
    assert_eq!(c1["steps"], 21);
    assert_ne!(c1["check"]["verdict"], "not a bound");
    // Every "holds on the worst case" cell has its enclosure within ε.
    for row in v["rows"].as_array().unwrap() {
        let c = &row["depths"][0]["check"];
        if c["verdict"] == "holds on the worst case" {
            assert!(c["error_upper"]["value"].as_f64().unwrap() <= 2.5e-7);
        }
    }
    // The text marks the cell and says how to see it.
    let (code, out, _) = run(&args);
    assert_eq!(code, 0);
    assert!(out.contains("4 (20 steps) ✗"), "{out}");
    assert!(
        out.contains("k0 = 5, ε = 2.5e-7: 20 steps are NOT enough"),
        "{out}"
    );
    // Sound mode has no marks: its cells are theorems.
    let (_, out, _) = run(&[
        "depth",
        "--scheme",
        "chaikin",
        "--polygon",
        f,
        "--eps",
        "2.5e-7",
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v["rows"][4]["depths"][0].get("check").is_none());
}

/// On the worst-case polygons: Chaikin, β = 1/10. Its differences halve per step exactly and
/// γ = 1/4, so every input's error after n steps is at most `γβ Σ_{j≥n} 2^-j = 2^-n / 20`: a
/// cell with that bound ≤ ε must never be marked "not a bound", and a cell marked "holds" must
/// have its measured enclosure within ε.
#[test]
fn worst_case_checks_never_refute_a_true_bound() {
    let (code, out, err) = run(&[
        "depth",
        "--scheme",
        "chaikin",
        "--beta",
        "1/10",
        "--eps",
        "0.0008,0.01",
        "--mode",
        "paper",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let mut marked = 0;
    for row in v["rows"].as_array().unwrap() {
        for c in row["depths"].as_array().unwrap() {
            // Chaikin's error after n steps is at most γβ Σ_{j≥n} 2^-j = 2^{-n}/20.
            let n = c["steps"].as_u64().unwrap() as i32;
            let eps: f64 = c["eps"].as_str().unwrap().parse().unwrap();
            if let Some(x) = c.get("check") {
                marked += 1;
                if 2f64.powi(-n) / 20.0 <= eps {
                    assert_ne!(x["verdict"], "not a bound", "{c}");
                } else {
                    assert!(
                        x["verdict"] == "not a bound"
                            || x["error_upper"]["value"].as_f64().unwrap() <= eps
                    );
                }
            }
        }
    }
    assert!(marked > 0, "{out}");
}
