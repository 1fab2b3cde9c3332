//! The `subdepth` binary: JSON contract, exit codes, one-line errors, and no panic on any input.

mod common;

use proptest::prelude::*;
use serde_json::Value;

use common::run;

fn exact_d(json: &Value) -> Vec<String> {
    json["curve"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["D"]["exact"].as_str().unwrap().to_string())
        .collect()
}

#[test]
fn dlm3_sound_json_gives_the_true_norms() {
    let (code, out, _) = run(&["constants", "--scheme", "dlm3", "--k0", "6", "--json"]);
    assert_eq!(code, 0);
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["mode"], "sound");
    // docs/PAPER-FINDINGS.md: D_1..D_6 of the true operator.
    assert_eq!(
        exact_d(&v),
        ["3/2", "1", "13/16", "39/64", "121/256", "185/512"]
    );
    assert_eq!(v["scheme"]["a0"], serde_json::json!(["0", "1/2", "1/2"]));
    assert_eq!(v["curve"][3]["D"]["value"].as_f64().unwrap(), 0.609375);
    let s = &v["surface"][0];
    for key in ["F", "G", "FG"] {
        assert!(
            s[key]["exact"].is_string() && s[key]["value"].is_number(),
            "{key}"
        );
    }
    assert_eq!(v["first_contractive"]["curve"], 3);
}

#[test]
fn which_walks_one_kind_and_leaves_the_other_empty() {
    let json = |which: &str| -> Value {
        let (code, out, err) = run(&[
            "constants",
            "--scheme",
            "dlm3",
            "--k0",
            "6",
            "--which",
            which,
            "--json",
        ]);
        assert_eq!(code, 0, "{err}");
        serde_json::from_str(&out).unwrap()
    };
    let (both, curve, surface) = (json("both"), json("curve"), json("surface"));
    // Both: the default, and the same D_k0 (PAPER-FINDINGS.md) the curve-only walk gives.
    assert_eq!(exact_d(&curve), exact_d(&both));
    assert_eq!(exact_d(&both)[5], "185/512");
    assert_eq!(curve["surface"], serde_json::json!([]));
    assert_eq!(curve["first_contractive"]["surface"], Value::Null);
    assert_eq!(curve["first_contractive"]["curve"], 3);
    assert_eq!(surface["surface"], both["surface"]);
    assert_eq!(surface["surface"].as_array().unwrap().len(), 6);
    assert_eq!(surface["curve"], serde_json::json!([]));
    // The rate bracket is of the curve constants: none without them.
    assert!(curve["rate"].is_object() && surface["rate"].is_null());
    // The human output prints only the kind walked.
    let (_, text, _) = run(&["constants", "--scheme", "dlm3", "--which", "curve"]);
    assert!(text.contains("Curves (Lemma 1") && !text.contains("Surfaces"));
    let (_, text, _) = run(&["constants", "--scheme", "dlm3", "--which", "surface"]);
    assert!(!text.contains("Curves (Lemma 1") && text.contains("Surfaces"));
    // An unknown kind is a one-line error naming the possible values.
    let (code, _, err) = run(&["constants", "--scheme", "dlm3", "--which", "sideways"]);
    assert_eq!(code, 2);
    assert!(err.contains("curve, surface, both"), "{err}");
}

#[test]
fn dlm3_paper_json_reproduces_table_1() {
    let (code, out, _) = run(&[
        "constants",
        "--scheme",
        "dlm3",
        "--k0",
        "6",
        "--json",
        "--mode",
        "paper",
    ]);
    assert_eq!(code, 0);
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["mode"], "paper");
    // docs/PAPER-FINDINGS.md: D_1..D_5 = 3/2, 33/32, 213/256, 1079/2048, 2997/8192.
    assert_eq!(
        exact_d(&v)[..5],
        ["3/2", "33/32", "213/256", "1079/2048", "2997/8192"]
    );
}

#[test]
fn hand_typed_mask_and_parameters() {
    let (code, out, _) = run(&[
        "constants",
        "--a0",
        "0, 1, 0, 0",
        "--a1",
        "-w, 1/2+w, 1/2+w, -w",
        "--param",
        "w=1/16",
        "--k0",
        "1",
        "--json",
    ]);
    assert_eq!(code, 0, "{out}");
    let v: Value = serde_json::from_str(&out).unwrap();
    // Sound D_1 of the 4-point scheme with w = 1/16: max(Σ|b0|, Σ|b1|) = 5/8.
    assert_eq!(exact_d(&v), ["5/8"]);
    assert_eq!(v["scheme"]["params"]["w"], "1/16");
}

#[test]
fn human_output_names_the_mode_and_contraction() {
    let (code, out, _) = run(&["constants", "--scheme", "dlm3", "--k0", "2"]);
    assert_eq!(code, 0);
    assert!(out.contains("mode: sound"), "{out}");
    assert!(out.contains("no D_k0 < 1 for k0 ≤ 2"), "{out}");
    assert!(out.contains("13/16") || !out.contains("k0 = 3"));
}

fn assert_one_line_error(args: &[&str], needle: &str) {
    let (code, out, err) = run(args);
    assert_eq!(code, 2, "{args:?}: stdout {out}");
    assert!(out.is_empty(), "{args:?}: nothing on stdout");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "{args:?}: one line, got {err:?}");
    assert!(lines[0].starts_with("error: "), "{err}");
    assert!(
        lines[0].contains(needle),
        "{args:?}: {err:?} should mention {needle:?}"
    );
}

#[test]
fn invalid_input_is_one_clear_line_with_status_2() {
    assert_one_line_error(
        &["constants", "--a0", "1/2, 1/2", "--a1", "1/4, 3/4 + v"],
        "a1[1]: unknown name 'v' at column 8",
    );
    assert_one_line_error(
        &["constants", "--a0", "1/2, 1/3", "--a1", "1/4, 3/4"],
        "a0 sums to 5/6",
    );
    assert_one_line_error(
        &["constants", "--a0", "1/0, 1", "--a1", "1, 0"],
        "division by zero",
    );
    assert_one_line_error(&["constants", "--scheme", "nope"], "unknown scheme 'nope'");
    assert_one_line_error(
        &["constants", "--scheme", "chaikin", "--param", "w=1"],
        "no parameter 'w'",
    );
    assert_one_line_error(
        &["constants", "--scheme", "dlg4", "--param", "w"],
        "name=value",
    );
    assert_one_line_error(
        &["constants", "--scheme", "chaikin", "--k0", "0"],
        "between 1 and 22",
    );
    assert_one_line_error(
        &["constants", "--scheme", "chaikin", "--k0", "23"],
        "between 1 and 22",
    );
    assert_one_line_error(
        &["constants", "--scheme", "chaikin", "--k0", "x"],
        "invalid value",
    );
    assert_one_line_error(
        &["constants", "--a0", "1", "--a1", "1, 0"],
        "a0 has 1 entries and a1 has 2",
    );
    assert_one_line_error(&["constants"], "required");
}

/// Clap's errors keep what they say is missing or possible, still on one line.
#[test]
fn argument_errors_name_what_is_missing_and_possible() {
    assert_one_line_error(&["constants"], "--scheme");
    assert_one_line_error(&["constants"], "--a0 and --a1");
    assert_one_line_error(
        &["constants", "--scheme", "chaikin", "--mode", "foo"],
        "[possible values: sound, paper]",
    );
    assert_one_line_error(&["constants", "--a0", "1/2, 1/2"], "--a1");
    assert_one_line_error(
        &["constants", "--scheme", "chaikin", "--threads", "0"],
        "--threads",
    );
}

#[test]
fn padding_is_explicit() {
    let (code, out, _) = run(&[
        "constants",
        "--a0",
        "1",
        "--a1",
        "1/2, 1/2",
        "--pad",
        "--k0",
        "1",
        "--json",
    ]);
    assert_eq!(code, 0);
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["scheme"]["a0"], serde_json::json!(["1", "0"]));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// Arbitrary text in every argument: status 0 or 2, never a panic, one line on error.
    #[test]
    fn arbitrary_arguments_never_panic(
        a0 in "[0-9a-z+*/^(). ,-]{0,24}",
        a1 in "\\PC{0,16}",
        k in "[0-9x-]{0,3}",
        param in "[a-z=0-9/.]{0,8}",
    ) {
        let (code, _, err) = run(&["constants", "--a0", &a0, "--a1", &a1, "--k0", &k, "--param", &param]);
        prop_assert!(code == 0 || code == 2, "status {} for {:?} {:?}: {}", code, a0, a1, err);
        prop_assert!(!err.contains("panicked"), "{}", err);
        if code == 2 {
            prop_assert_eq!(err.lines().count(), 1, "{}", err);
        }
    }
}
