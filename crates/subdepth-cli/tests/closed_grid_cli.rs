//! Issue 8: `depth --surface --closed` on a grid measures the wrap-around edges, and the depth
//! it reports holds when the grid is refined periodically for real.

mod common;

use common::{run, tmp_path};

/// The issue's grid: 8 rows (blocks) of 4 equal points, row `i` at height `i`.
fn issue_grid() -> std::path::PathBuf {
    let text: String = (0..8).map(|i| format!("{i}\n{i}\n{i}\n{i}\n\n")).collect();
    let p = tmp_path("issue8-grid.txt");
    std::fs::write(&p, text).unwrap();
    p
}

fn depth_json(file: &str, closed: Option<&str>) -> serde_json::Value {
    let mut args = vec![
        "depth",
        "--scheme",
        "chaikin",
        "--surface",
        "--polygon",
        file,
        "--eps",
        "1e-3",
        "--k0",
        "5",
        "--json",
    ];
    if let Some(c) = closed {
        args.push("--closed");
        if !c.is_empty() {
            args.push(c);
        }
    }
    let (code, out, err) = run(&args);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&out).unwrap()
}

fn steps(v: &serde_json::Value) -> Vec<u64> {
    v["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["depths"][0]["steps"].as_u64().unwrap())
        .collect()
}

fn betas(v: &serde_json::Value) -> Vec<String> {
    v["betas"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b["exact"].as_str().unwrap().to_string())
        .collect()
}

/// Expected values, derived by hand: Chaikin has `a0 = (3/4, 1/4)`, `a1 = (1/4, 3/4)`, so
/// `g_0 = g_1 = 1/4` (Theorem 1's ã sums) and `A_0 = A_1 = 1`, and the sound surface factor is
/// `c = max min(g A β1 + g β2, g β1 + A g β2) = (β1 + β2)/4`. Its difference rule is
/// `(1/2, 1/2)` and the scheme has norm 1, so `F_k G_k = 2^-k` and `Σ_{j≥n} F_j G_j = 2^{1−n}`
/// (the sound tail is exact here). The wrap edge `7 → 0` has length 7: closed, `β = (7, 0, 7)`,
/// `c = 7/4`, and `7/4 · 2^{1−n} ≤ 10^-3 ⇔ 2^{n−1} ≥ 1750 ⇔ n ≥ 12`; open, `β = (1, 0, 1)`,
/// `c = 1/4`, `2^{n−1} ≥ 250 ⇔ n ≥ 9`.
#[test]
fn closed_grid_counts_the_wrap_edges() {
    let file = issue_grid();
    let f = file.to_str().unwrap();
    let closed = depth_json(f, Some(""));
    assert_eq!(closed["closed"], true);
    assert_eq!(betas(&closed), ["7", "0", "7"]);
    assert_eq!(closed["prefactor"]["exact"], "7/4");
    assert_eq!(steps(&closed), [12; 5]);
    // `--closed both` is the bare flag; `cols` closes the columns (the last block joins the
    // first), which is where this grid's wrap edge is; `rows` closes each block, which adds
    // only zero-length edges here.
    assert_eq!(steps(&depth_json(f, Some("both"))), [12; 5]);
    let cols = depth_json(f, Some("cols"));
    assert_eq!(
        (betas(&cols), steps(&cols)),
        (vec!["7".into(), "0".into(), "7".into()], vec![12; 5])
    );
    assert_eq!(cols["closed"], "cols");
    let rows = depth_json(f, Some("rows"));
    assert_eq!(
        (betas(&rows), steps(&rows)),
        (vec!["1".into(), "0".into(), "1".into()], vec![9; 5])
    );
    let open = depth_json(f, None);
    assert_eq!(open["closed"], false);
    assert_eq!(betas(&open), ["1", "0", "1"]);
    assert_eq!(steps(&open), [9; 5]);
    // Text output says the wrap edges were measured.
    let (code, out, _) = run(&[
        "depth",
        "--scheme",
        "chaikin",
        "--surface",
        "--polygon",
        f,
        "--closed",
        "cols",
        "--eps",
        "1e-3",
    ]);
    assert_eq!(code, 0);
    assert!(out.contains("β1, β2, β3 = 7, 0, 7 (closed: cols"), "{out}");
    // A bad value is an error naming the flag; --closed with --beta is refused, not ignored.
    let (code, _, err) = run(&[
        "depth",
        "--scheme",
        "chaikin",
        "--surface",
        "--polygon",
        f,
        "--closed",
        "ring",
        "--eps",
        "1e-3",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("--closed"), "{err}");
    let (code, _, err) = run(&[
        "depth", "--scheme", "chaikin", "--beta", "1", "--closed", "--eps", "1e-3",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("closed"), "{err}");
}

/// Chaikin on the closed curve `g_i = i` (`i = 0..8`), exactly in integers: `N^k = 4^k f^k`.
fn chaikin_levels(levels: usize) -> Vec<Vec<i128>> {
    let mut out = vec![(0..8).map(i128::from).collect::<Vec<_>>()];
    for _ in 0..levels {
        let c = out.last().unwrap();
        let n = c.len();
        let mut next = Vec::with_capacity(2 * n);
        for i in 0..n {
            let (a, b) = (c[i], c[(i + 1) % n]);
            next.push(3 * a + b);
            next.push(a + 3 * b);
        }
        out.push(next);
    }
    out
}

/// `‖F^L − F^n‖∞` at the level-`L` vertices, times `4^L 2^L` (exact: `F^L − F^n` is piecewise
/// linear with breaks at those vertices).
fn scaled_distance(levels: &[Vec<i128>], n: usize) -> i128 {
    let l = levels.len() - 1;
    let (fine, coarse) = (&levels[l], &levels[n]);
    let sh = l - n;
    let mut best = 0i128;
    for (m, x) in fine.iter().enumerate() {
        let (i, r) = (m >> sh, (m & ((1 << sh) - 1)) as i128);
        let (a, b) = (coarse[i], coarse[(i + 1) % coarse.len()]);
        let interp = ((1i128 << sh) - r) * a + r * b; // F^n · 2^sh 4^n
        let d = x * (1i128 << l) - interp * (1i128 << (2 * sh)) * (1i128 << n);
        best = best.max(d.abs());
    }
    best
}

/// The issue's grid refined periodically for real. Its rows are equal, so `f_{i,j} = g_i` and,
/// since both rules sum to 1, eq. (5) keeps it constant along `j`: `F^k(x, y) = G^k(x)` with
/// `G^k` the closed curve `g` refined `k` times (checked below on the library's grid
/// refinement). Exact integers, independently of the library: Theorem 1 gives
/// `‖G^{k+1} − G^k‖ ≤ ‖Δg^k‖/4` and Chaikin's differences halve at least (`Δ_{2i} = Δ_i/2`,
/// `Δ_{2i+1} = (Δ_i + Δ_{i+1})/4`), so `‖G^∞ − G^L‖ ≤ ‖Δg^L‖/2 =: T`, and
/// `‖G^∞ − G^n‖ ∈ [E_n − T, E_n + T]` with `E_n = ‖G^L − G^n‖`.
#[test]
fn closed_grid_depth_holds_and_the_open_depth_is_refuted() {
    use num_rational::BigRational;
    use subdepth_core::presets::preset;
    use subdepth_core::refine::{Grid, refine_grid};

    let l = 16usize;
    let levels = chaikin_levels(l);
    // The library's periodic grid refinement of the issue's grid agrees with the curve.
    let s = preset("chaikin").unwrap().scheme::<&str>(&[]).unwrap();
    let pts: Vec<Vec<BigRational>> = (0..8)
        .flat_map(|i| (0..4).map(move |_| vec![BigRational::from_integer(i.into())]))
        .collect();
    let g = Grid::new(8, 4, pts, true).unwrap();
    let gl = refine_grid(&s, &g, 3).unwrap();
    assert_eq!(gl[3].rows, levels[3].len());
    for (i, x) in levels[3].iter().enumerate() {
        for j in 0..gl[3].cols {
            let want = BigRational::new((*x).into(), 64.into());
            assert_eq!(gl[3].at(i, j)[0], want, "node ({i}, {j})");
        }
    }
    // T · 4^L 2^L = max |ΔN^L| 2^L / 2.
    let fine = &levels[l];
    let dmax = (0..fine.len())
        .map(|i| (fine[(i + 1) % fine.len()] - fine[i]).abs())
        .max()
        .unwrap();
    let tail = dmax * (1i128 << l) / 2; // dmax is even: 2^L divides cleanly either way
    let scale = (1i128 << (2 * l)) * (1i128 << l); // 4^L 2^L
    let e12 = scaled_distance(&levels, 12);
    let e9 = scaled_distance(&levels, 9);
    // ε = 1/1000: upper(12) ≤ ε and lower(9) > ε, compared exactly.
    assert!(1000 * (e12 + tail) <= scale, "depth 12 is not within ε");
    assert!(
        1000 * (e9 - tail) > scale,
        "the open-grid depth 9 is not refuted"
    );
    // The issue's number: ‖F^∞ − F^9‖ ≥ 5.1e-3.
    assert!(10_000 * (e9 - tail) >= 51 * scale);
}
