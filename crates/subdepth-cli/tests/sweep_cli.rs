//! `subdepth sweep` and the rate bracket of `constants`, as a user runs them: every sample
//! equals what `constants` and `depth` say for that parameter, the minimiser is a sample of
//! least rate, shards concatenate to the whole sweep, the CSV has numeric columns, plots are
//! drawn, and oversized or malformed requests are refused by name.

mod common;

use std::collections::BTreeSet;
use std::str::FromStr;

use common::{run, tmp_path};
use num_rational::BigRational;
use serde_json::Value;

fn json(args: &[&str]) -> Value {
    let (code, out, err) = run(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{args:?}: {e}\n{out}"))
}

fn q(s: &str) -> BigRational {
    BigRational::from_str(s).unwrap()
}

/// Each sample's `D_k0` is `constants`' for that `w`, and its depth is `depth`'s, in both modes.
#[test]
fn samples_equal_constants_and_depth() {
    for mode in ["sound", "paper"] {
        let v = json(&[
            "sweep",
            "--scheme",
            "dlg4",
            "--param",
            "w=0:1/8:1/32",
            "--k0",
            "4",
            "--mode",
            mode,
            "--eps",
            "1e-6",
            "--beta",
            "1/10",
            "--json",
        ]);
        let samples = v["samples"].as_array().unwrap();
        assert_eq!(samples.len(), 5);
        for s in samples {
            let w = s["params"]["w"]["exact"].as_str().unwrap();
            let p = format!("w={w}");
            let c = json(&[
                "constants",
                "--scheme",
                "dlg4",
                "--param",
                &p,
                "--k0",
                "4",
                "--mode",
                mode,
                "--json",
            ]);
            assert_eq!(s["D"]["exact"], c["curve"][3]["D"]["exact"], "{mode} w={w}");
            let d = json(&[
                "depth", "--scheme", "dlg4", "--param", &p, "--k0", "4", "--mode", mode, "--beta",
                "1/10", "--eps", "1e-6", "--json",
            ]);
            assert_eq!(
                s["steps"], d["rows"][3]["depths"][0]["steps"],
                "{mode} w={w}"
            );
            assert_eq!(s["k"], d["rows"][3]["depths"][0]["k"], "{mode} w={w}");
            // The bracket is ordered, and its upper end is at most D_4^(1/4).
            let lo = s["bracket"]["lower"]["value"].as_f64().unwrap();
            let hi = s["bracket"]["upper"]["value"].as_f64().unwrap();
            let rate = s["rate"].as_f64().unwrap();
            assert!(lo <= hi && hi <= rate * (1.0 + 1e-9), "{lo} {hi} {rate}");
        }
    }
}

/// The reported minimiser is a sample of least `D_k0` (hence least rate), compared exactly.
#[test]
fn minimiser_is_a_least_sample() {
    let v = json(&[
        "sweep",
        "--scheme",
        "weissman6",
        "--param",
        "w=-1/100:1/50:1/400",
        "--k0",
        "5",
        "--json",
    ]);
    let samples = v["samples"].as_array().unwrap();
    let ds: Vec<BigRational> = samples
        .iter()
        .map(|s| q(s["D"]["exact"].as_str().unwrap()))
        .collect();
    let least = ds.iter().min().unwrap();
    let want: Vec<u64> = samples
        .iter()
        .zip(&ds)
        .filter(|(_, d)| *d == least)
        .map(|(s, _)| s["index"].as_u64().unwrap())
        .collect();
    let got: Vec<u64> = v["minimisers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_u64().unwrap())
        .collect();
    assert_eq!(got, want);
    assert!(!got.is_empty());
    // The published w = 3/400 of Tables 7 and 12 is listed.
    let published = v["published"].as_array().unwrap();
    assert!(
        published
            .iter()
            .any(|p| p["value"]["exact"] == "3/400" && p["name"] == "w"),
        "{published:?}"
    );
    let (_, text, _) = run(&[
        "sweep",
        "--scheme",
        "weissman6",
        "--param",
        "w=-1/100:1/50:1/400",
        "--k0",
        "5",
    ]);
    let best = &samples[got[0] as usize];
    let line = format!("(sample {})", best["index"]);
    assert!(
        text.contains("least rate among the samples") && text.contains(&line),
        "{text}"
    );
}

/// `--shard I/N --format jsonl` outputs concatenate to the unsharded sweep, and `--merge` of
/// them reproduces the unsharded `--json`.
#[test]
fn shards_concatenate() {
    let base = [
        "sweep",
        "--scheme",
        "dlg4",
        "--param",
        "w=0:1/8:1/64",
        "--k0",
        "5",
    ];
    let whole = |extra: &[&str]| {
        let mut a = base.to_vec();
        a.extend(extra);
        let (code, out, err) = run(&a);
        assert_eq!(code, 0, "{a:?}: {err}");
        out
    };
    let all: BTreeSet<String> = whole(&["--format", "jsonl"])
        .lines()
        .map(String::from)
        .collect();
    assert_eq!(all.len(), 9);
    let mut joined = BTreeSet::new();
    let mut files = Vec::new();
    for i in 0..3 {
        let shard = format!("{i}/3");
        let out = whole(&["--format", "jsonl", "--shard", &shard]);
        let path = tmp_path(&format!("shard{i}.jsonl"));
        std::fs::write(&path, &out).unwrap();
        files.push(path.to_string_lossy().into_owned());
        for l in out.lines() {
            assert!(joined.insert(l.to_string()), "a sample in two shards: {l}");
        }
    }
    assert_eq!(joined, all);
    // Every line describes itself.
    let line: Value = serde_json::from_str(all.iter().next().unwrap()).unwrap();
    assert_eq!(line["kind"], "subdepth-sweep-sample");
    assert_eq!(line["sweep"]["total"], 9);
    assert_eq!(line["sweep"]["axes"][0]["name"], "w");
    // --merge (files in reverse order) gives the unsharded JSON.
    let mut merge = vec!["sweep", "--json", "--merge"];
    merge.extend(files.iter().rev().map(String::as_str));
    let merged = json(&merge);
    let direct: Value = serde_json::from_str(&whole(&["--json"])).unwrap();
    assert_eq!(merged, direct);
    // --merge draws what it merged; a flag that would change the samples is refused there.
    let svg = tmp_path("merged.svg");
    let mut plot = vec!["sweep", "--merge"];
    plot.extend(files.iter().map(String::as_str));
    plot.extend(["--plot", svg.to_str().unwrap()]);
    let (code, _, err) = run(&plot);
    assert_eq!(code, 0, "{err}");
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    let (code, _, err) = run(&["sweep", "--merge", &files[0], "--k0", "7"]);
    assert_eq!(code, 2);
    assert!(err.contains("--k0"), "{err}");
    // A missing shard is reported, not hidden.
    let (code, _, err) = run(&["sweep", "--json", "--merge", &files[0], &files[2]]);
    assert_eq!(code, 0);
    assert!(err.contains("3 of 9 samples are missing"), "{err}");
}

/// The CSV parses: a header, one row per sample, every column numeric except `*_exact`.
#[test]
fn csv_has_numeric_columns() {
    let (code, out, err) = run(&[
        "sweep",
        "--scheme",
        "dlg4",
        "--param",
        "w=0:1/8:1/16",
        "--k0",
        "3",
        "--csv",
    ]);
    assert_eq!(code, 0, "{err}");
    let mut lines = out.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        head,
        [
            "index",
            "w",
            "w_exact",
            "k0",
            "D",
            "D_exact",
            "rate",
            "steps",
            "k",
            "rate_lower",
            "rate_upper"
        ]
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 3);
    for r in &rows {
        assert_eq!(r.len(), head.len());
        for (h, cell) in head.iter().zip(r) {
            if h.ends_with("_exact") {
                assert!(q(cell) >= q("0"), "{h}: {cell}");
            } else {
                let x: f64 = cell.parse().unwrap_or_else(|_| panic!("{h}: '{cell}'"));
                assert!(x.is_finite());
            }
        }
    }
    // The numeric D is the exact one rounded.
    let d: f64 = rows[1][4].parse().unwrap();
    let exact = subdepth_core_value(rows[1][5]);
    assert!((d - exact).abs() <= 1e-12 * exact.abs());
}

fn subdepth_core_value(s: &str) -> f64 {
    let v = q(s);
    num_traits::ToPrimitive::to_f64(&v).unwrap()
}

/// Plots: a line plot for one parameter, a heat map for two.
#[test]
fn plots_are_drawn() {
    let svg = tmp_path("sweep.svg");
    let (code, _, err) = run(&[
        "sweep",
        "--scheme",
        "dlg4",
        "--param",
        "w=0:1/8:1/80",
        "--k0",
        "4",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.len() > 5000);
    let png = tmp_path("heat.png");
    let (code, _, err) = run(&[
        "sweep",
        "--a0",
        "0, 1, 0, 0",
        "--a1",
        "-w, 1/2 + w - v, 1/2 + w + v, -w",
        "--param",
        "w=0:1/8:1/40",
        "--param",
        "v=-1/16:1/16:1/32",
        "--k0",
        "3",
        "--plot",
        png.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
}

#[test]
fn bad_requests_are_named() {
    let cases: [(&[&str], &str); 5] = [
        (
            &[
                "sweep",
                "--scheme",
                "dlg4",
                "--param",
                "w=0:1/8:1/80000",
                "--k0",
                "22",
            ],
            "split it with --shard I/N",
        ),
        (
            &["sweep", "--scheme", "dlg4", "--param", "w=0:1/8"],
            "FROM:TO:STEP",
        ),
        (
            &["sweep", "--scheme", "dlg4", "--param", "w=1:0:1/8"],
            "TO is below FROM",
        ),
        (&["sweep", "--scheme", "dlg4"], "nothing to sweep"),
        (
            &[
                "sweep",
                "--scheme",
                "dlg4",
                "--param",
                "w=0:1:1/2",
                "--shard",
                "2/2",
            ],
            "0 ≤ I < N",
        ),
    ];
    for (args, want) in cases {
        let (code, _, err) = run(args);
        assert_eq!(code, 2, "{args:?}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
}

/// `constants` shows the rate bracket in text and JSON (`rate`, an added field).
#[test]
fn constants_show_the_rate() {
    let v = json(&["constants", "--scheme", "chaikin", "--k0", "4", "--json"]);
    assert_eq!(v["rate"]["upper"]["exact"], "1/2");
    let lo = v["rate"]["lower"]["value"].as_f64().unwrap();
    assert!(lo <= 0.5 && lo > 0.499, "{lo}");
    let (code, out, _) = run(&["constants", "--scheme", "dlm3", "--k0", "6"]);
    assert_eq!(code, 0);
    assert!(out.contains("≤ ρ ≤"), "{out}");
}
