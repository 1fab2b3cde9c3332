//! Surfaces end to end (issue 8): `verify --surface` emits the worst-case grid and checks the
//! surface depth claims; `refine --surface` refines grids, open or closed per direction, to
//! csv, json and Wavefront OBJ; `refine` bounds its work.

mod common;

use common::{run, tmp_path};

fn json(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = run(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&out).unwrap()
}

/// The emitted grid, refined exactly by `refine --surface`, reaches the sound surface constant
/// that `verify` names. Independently of the code: PAPER-FINDINGS.md measured dfh4's separate-sup
/// product at k0 = 2 as 0.41715 against Table 7's published 0.40902.
#[test]
fn dfh4_emitted_grid_refines_to_the_sound_surface_constant() {
    let file = tmp_path("dfh4-grid.txt");
    let f = file.to_str().unwrap();
    let (code, out, err) = run(&[
        "verify",
        "--scheme",
        "dfh4",
        "--surface",
        "--emit-polygon",
        f,
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("wrote the worst-case grid of k0 = 2"), "{out}");
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(text.contains("k0 = 2"), "{text}");
    // The file format's multi-block form: several blocks of equally many points.
    let blocks: Vec<usize> = text
        .split("\n\n")
        .map(|b| b.lines().filter(|l| !l.starts_with('#')).count())
        .collect();
    assert!(
        blocks.len() >= 2 && blocks.iter().all(|&n| n == blocks[0] && n >= 2),
        "{blocks:?}"
    );

    let v = json(&[
        "verify",
        "--scheme",
        "dfh4",
        "--surface",
        "--k0",
        "2",
        "--json",
    ]);
    let sound = v["surface"][1]["sound"]["exact"]
        .as_str()
        .unwrap()
        .to_string();
    assert!((v["surface"][1]["sound"]["value"].as_f64().unwrap() - 0.41715).abs() < 5e-6);
    assert_eq!(v["surface"][1]["paper_is_bound"], false);

    let r = json(&[
        "refine",
        "--scheme",
        "dfh4",
        "--surface",
        "--polygon",
        f,
        "--levels",
        "2",
        "--closed",
        "--exact",
        "--json",
    ]);
    assert_eq!(r["closed"], "both");
    let levels = &r["measurements"]["levels"];
    assert_eq!(levels[0]["diffs"][0]["exact"], "1");
    assert_eq!(levels[2]["diffs"][0]["exact"].as_str().unwrap(), sound);
    // Each level has rows · cols points, 4 times as many per level on a torus.
    let n0 = r["levels"][0]["rows"].as_u64().unwrap() * r["levels"][0]["cols"].as_u64().unwrap();
    assert_eq!(levels[2]["points"].as_u64().unwrap(), 16 * n0);
}

/// `verify --surface --json` with β and ε has a surface depth-claim row per k0 for every
/// preset, whose sound depth is exactly what `depth --surface` prints, and which is never
/// refuted on the worst-case field.
#[test]
fn verify_json_has_surface_depth_rows_for_every_preset() {
    for name in [
        "chaikin",
        "dlm3",
        "dfh4",
        "dlg4",
        "weissman6",
        "linear",
        "bspline3",
        "bspline4",
    ] {
        let v = json(&[
            "verify",
            "--scheme",
            name,
            "--surface",
            "--k0",
            "2",
            "--beta",
            "1/10",
            "--eps",
            "1e-3",
            "--depth-points",
            "2048",
            "--json",
        ]);
        let rows = v["depth"]["surface"].as_array().unwrap();
        assert_eq!(rows.len(), 2, "{name}");
        let d = json(&[
            "depth",
            "--scheme",
            name,
            "--surface",
            "--k0",
            "2",
            "--beta",
            "1/10",
            "--eps",
            "1e-3",
            "--json",
        ]);
        for (row, drow) in rows.iter().zip(d["rows"].as_array().unwrap()) {
            assert_eq!(row["sound_depth"], drow["depths"][0]["steps"], "{name}");
            if !row["sound"].is_null() {
                assert_ne!(row["sound"]["verdict"], "refuted", "{name}: {row}");
            }
        }
        // The curve rows are still there, under their old name.
        assert_eq!(v["depth"]["rows"].as_array().unwrap().len(), 2);
        // Every reading says how it was measured, and why not when it was not.
        for row in rows {
            for key in ["paper_as_steps", "paper_as_blocks", "sound"] {
                let r = &row[key];
                if r.is_null() {
                    continue;
                }
                assert!(["full", "windows", "none"].contains(&r["method"].as_str().unwrap()));
                if r["verdict"] == "not measured" {
                    assert!(r["note"].is_string(), "{name}: {r}");
                }
            }
        }
    }
    // Chaikin k0 = 2: Theorem 6's depth read as single steps is refuted by the real field.
    let v = json(&[
        "verify",
        "--scheme",
        "chaikin",
        "--surface",
        "--k0",
        "2",
        "--beta",
        "1/10",
        "--eps",
        "1e-4",
        "--json",
    ]);
    assert_eq!(
        v["depth"]["surface"][1]["paper_as_steps"]["verdict"],
        "refuted"
    );
}

/// A strict reader of the OBJ subset written: `o`, `v x y z`, `f a b c d` with 1-based indices.
fn parse_obj(text: &str) -> (usize, Vec<[usize; 4]>, usize) {
    let (mut verts, mut faces, mut objects) = (0usize, Vec::new(), 0usize);
    for line in text.lines() {
        let mut it = line.split_whitespace();
        match it.next() {
            None => {}
            Some("#") => {}
            Some(c) if c.starts_with('#') => {}
            Some("o") => objects += 1,
            Some("v") => {
                let xs: Vec<f64> = it.map(|x| x.parse().expect("vertex coordinate")).collect();
                assert_eq!(xs.len(), 3, "{line}");
                assert!(xs.iter().all(|x| x.is_finite()));
                verts += 1;
            }
            Some("f") => {
                let ids: Vec<usize> = it.map(|x| x.parse().expect("face index")).collect();
                assert_eq!(ids.len(), 4, "quads: {line}");
                for &i in &ids {
                    assert!(
                        i >= 1 && i <= verts,
                        "index {i} of {verts} vertices: {line}"
                    );
                }
                faces.push([ids[0], ids[1], ids[2], ids[3]]);
            }
            Some(other) => panic!("unexpected OBJ statement {other}"),
        }
    }
    (verts, faces, objects)
}

#[test]
fn refine_surface_writes_csv_json_and_obj_open_or_closed() {
    // 3 rows of 4 points in R^3.
    let file = tmp_path("grid3x4.txt");
    let mut text = String::new();
    for i in 0..3 {
        for j in 0..4 {
            text.push_str(&format!("{j} {i} {}\n", (i * j) % 3));
        }
        text.push('\n');
    }
    std::fs::write(&file, text).unwrap();
    let f = file.to_str().unwrap();
    // Chaikin (t = 1): open 3 x 4 → 4 x 6 → 6 x 10; rows closed (j wraps): 3 x 4 → 4 x 8 → 6 x 16.
    type Case<'a> = (&'a [&'a str], [(usize, usize); 3], (bool, bool));
    let cases: [Case; 4] = [
        (&[], [(3, 4), (4, 6), (6, 10)], (false, false)),
        (
            &["--closed", "rows"],
            [(3, 4), (4, 8), (6, 16)],
            (false, true),
        ),
        (
            &["--closed", "cols"],
            [(3, 4), (6, 6), (12, 10)],
            (true, false),
        ),
        (&["--closed"], [(3, 4), (6, 8), (12, 16)], (true, true)),
    ];
    for (extra, sizes, (wi, wj)) in cases {
        let mut args = vec![
            "refine",
            "--scheme",
            "chaikin",
            "--surface",
            "--polygon",
            f,
            "--levels",
            "2",
            "--format",
            "obj",
        ];
        args.extend_from_slice(extra);
        let (code, out, err) = run(&args);
        assert_eq!(code, 0, "{err}");
        let (verts, faces, objects) = parse_obj(&out);
        assert_eq!(objects, 3);
        assert_eq!(
            verts,
            sizes.iter().map(|(r, c)| r * c).sum::<usize>(),
            "{extra:?}"
        );
        let quads: usize = sizes
            .iter()
            .map(|&(r, c)| (if wi { r } else { r - 1 }) * (if wj { c } else { c - 1 }))
            .sum();
        assert_eq!(faces.len(), quads, "{extra:?}");
        // Faces of a level use that level's vertices only, four distinct ones.
        let mut base = 1;
        let mut fi = faces.iter();
        for &(r, c) in &sizes {
            let n = (if wi { r } else { r - 1 }) * (if wj { c } else { c - 1 });
            for q in fi.by_ref().take(n) {
                assert!(q.iter().all(|&i| i >= base && i < base + r * c), "{q:?}");
                let mut s = q.to_vec();
                s.sort_unstable();
                s.dedup();
                assert_eq!(s.len(), 4);
            }
            base += r * c;
        }
        // csv: one row per node and level, numeric columns.
        let mut args = args.clone();
        args.truncate(args.len() - extra.len() - 2);
        args.extend_from_slice(extra);
        let (code, out, _) = run(&args);
        assert_eq!(code, 0);
        let lines: Vec<&str> = out.lines().collect();
        assert_eq!(lines[0], "level,i,j,u,v,x1,x2,x3");
        assert_eq!(lines.len() - 1, verts);
        for l in &lines[1..] {
            let cols: Vec<&str> = l.split(',').collect();
            assert_eq!(cols.len(), 8);
            for c in &cols[5..] {
                c.parse::<f64>().expect("numeric coordinate");
            }
        }
    }
    // Refusals name what is wrong.
    let (code, _, err) = run(&[
        "refine",
        "--scheme",
        "chaikin",
        "--surface",
        "--polygon",
        f,
        "--levels",
        "2",
        "--format",
        "svg",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("obj"), "{err}");
    let curve = tmp_path("curve2.txt");
    std::fs::write(&curve, "0 0\n1 0\n").unwrap();
    let c = curve.to_str().unwrap();
    let (code, _, err) = run(&[
        "refine",
        "--scheme",
        "chaikin",
        "--polygon",
        c,
        "--levels",
        "2",
        "--closed",
        "rows",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("--closed rows"), "{err}");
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
    assert!(err.contains("--surface"), "{err}");
}

/// Bounded work: an open polygon of two points keeps two points at every level, so only a
/// level cap stops `--levels 1000000` (it used to run out of memory).
#[test]
fn refine_levels_are_capped() {
    let curve = tmp_path("two.txt");
    std::fs::write(&curve, "0\n1\n").unwrap();
    let c = curve.to_str().unwrap();
    for exact in [false, true] {
        let mut args = vec![
            "refine",
            "--scheme",
            "chaikin",
            "--polygon",
            c,
            "--levels",
            "1000000",
        ];
        if exact {
            args.push("--exact");
        }
        let (code, _, err) = run(&args);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains("cap of 64"), "{err}");
    }
    // 64 levels are fine, and the parameters stay exact there: i / 2^64.
    let (code, out, err) = run(&[
        "refine",
        "--scheme",
        "chaikin",
        "--polygon",
        c,
        "--levels",
        "64",
    ]);
    assert_eq!(code, 0, "{err}");
    let last = out.lines().last().unwrap();
    assert!(last.starts_with("64,1,1/18446744073709551616,"), "{last}");
    // A closed polygon hits the per-level point cap first.
    let (code, _, err) = run(&[
        "refine",
        "--scheme",
        "chaikin",
        "--polygon",
        c,
        "--levels",
        "30",
        "--closed",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("above the cap"), "{err}");
}
