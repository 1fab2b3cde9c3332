//! `subdepth explain` as a user runs it: the JSON holds the derivation, the LaTeX compiles with
//! pdflatex (installed by `scripts/setup-tex.sh`, which `scripts/test.sh` runs first), bad input
//! is refused with a message that names it.

mod common;

use std::process::Command;

use common::{run, tmp_path};

/// The LaTeX handout is a complete document that pdflatex compiles without errors, for both
/// modes and a case with a "why the paper differs" section.
#[test]
fn latex_compiles_with_pdflatex() {
    let have = Command::new("pdflatex").arg("--version").output();
    assert!(
        have.is_ok_and(|o| o.status.success()),
        "pdflatex is missing: run scripts/setup-tex.sh (scripts/test.sh does)"
    );
    for (i, args) in [
        vec!["--scheme", "dlm3", "--k0", "4"],
        vec!["--scheme", "dlm3", "--k0", "4", "--mode", "paper"],
        vec!["--scheme", "dlg4", "--param", "w=3/40", "--k0", "3"],
        vec!["--a0", "1", "--a1", "1", "--k0", "1"],
    ]
    .into_iter()
    .enumerate()
    {
        let mut full = vec!["explain"];
        full.extend(&args);
        full.extend(["--format", "latex"]);
        let (code, tex, err) = run(&full);
        assert_eq!(code, 0, "{args:?}: {err}");
        assert!(tex.starts_with("\\documentclass") && tex.trim_end().ends_with("\\end{document}"));
        assert!(tex.contains("booktabs") && tex.contains("amsmath"));
        let path = tmp_path(&format!("explain{i}.tex"));
        std::fs::write(&path, &tex).unwrap();
        let dir = path.parent().unwrap();
        let out = Command::new("pdflatex")
            .args(["-interaction=nonstopmode", "-halt-on-error"])
            .arg(&path)
            .current_dir(dir)
            .output()
            .unwrap();
        let log = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{args:?}: pdflatex failed:\n{log}");
        let pdf = dir.join(format!("explain{i}.pdf"));
        assert!(std::fs::metadata(&pdf).unwrap().len() > 1000);
    }
}

/// The JSON derivation: dlm3 k0 = 4 gives Table 1's 1079/2048 in paper mode and the true 39/64
/// in sound mode, whose attaining class is marked.
#[test]
fn json_dlm3_k0_4() {
    for (mode, want) in [("paper", "1079/2048"), ("sound", "39/64")] {
        let (code, out, err) = run(&[
            "explain", "--scheme", "dlm3", "--k0", "4", "--mode", mode, "--format", "json",
        ]);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["mode"], mode);
        assert_eq!(v["D"]["exact"], want);
        let classes = v["classes"].as_array().unwrap();
        assert_eq!(classes.len(), 16);
        let marked: Vec<_> = classes.iter().filter(|c| c["attains"] == true).collect();
        assert!(!marked.is_empty());
        assert!(marked.iter().all(|c| c["sum"]["exact"] == want));
    }
}

/// The text shows each step with the attaining class marked.
#[test]
fn text_chaikin() {
    let (code, out, err) = run(&["explain", "--scheme", "chaikin", "--k0", "2"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("d = (0, 1/4, 1/2, 1/4)"), "{out}");
    assert!(
        out.contains("(0, 0, 0, 1/16, 1/8, 3/16, 1/4, 3/16, 1/8, 1/16)"),
        "{out}"
    );
    assert!(out.contains("D_2 = max_r = 1/4"), "{out}");
    assert!(out.contains("<== max"));
    assert!(out.contains("= max(1/4, 1/4) = 1/4"), "{out}");
}

#[test]
fn bad_input_is_named() {
    let (code, _, err) = run(&["explain", "--scheme", "chaikin", "--k0", "7"]);
    assert_eq!(code, 2);
    assert!(err.contains("k0 must be between 1 and 4 (got 7)"), "{err}");
    let (code, _, err) = run(&["explain", "--scheme", "chaikin", "--eps", "0"]);
    assert_eq!(code, 2);
    assert!(err.contains("ε must be positive"), "{err}");
    let (code, _, err) = run(&["explain", "--scheme", "chaikin", "--beta", "1/"]);
    assert_eq!(code, 2);
    assert!(err.contains("beta '1/'"), "{err}");
}
