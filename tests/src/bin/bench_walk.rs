//! Wall time of the constants walk for every preset, both modes, at K = 20, 21, 22: curves
//! only and curves + surfaces, the backend the walk used, the growth factor time(K)/time(K−1),
//! an optional numpy-float64 column, and the sound depth table at the largest K.
//!
//! `cargo run --release -p subdepth-tests --bin bench-walk -- [--ks 20,21,22] [--reps 5]
//! [--threads N] [--masks] [--numpy FILE]` (`scripts/bench-compare.sh` runs it). `--masks` prints
//! the walked masks as JSON (for `scripts/numpy_walk.py`) and stops; `--numpy FILE` reads that
//! script's `scheme mode K seconds` lines into the last column; `--schemes a,b` keeps those presets.
//! Median of `--reps` runs (default 5).
//!
//! `--mary` times the m-ary walk instead (issue 12): published ternary and quaternary schemes
//! (sound masks from the slow reference's exact division), curve `D_k` alone and with the
//! surface's `F_k` walked together, at the arity's cap `max_k0(m)` and one below.

use std::collections::HashMap;
use std::time::Instant;

use num_rational::BigRational;
use subdepth_core::Job;
use subdepth_core::bounds::gamma;
use subdepth_core::constants::{ConstantsJob, Mode, Which};
use subdepth_core::depth::SoundTail;
use subdepth_core::difference::{eq4_mask, eq7_d_mask, eq7_f_mask};
use subdepth_core::exact::to_f64;
use subdepth_core::presets::PRESETS;

fn arg(name: &str) -> Option<String> {
    let args: Vec<String> = std::env::args().collect();
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1).cloned())
}

/// The median wall time of `reps` runs (robust against the other jobs on a shared machine:
/// one slow run does not move it), and the last run's value.
fn best_of<T>(reps: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut times = Vec::new();
    let mut out = None;
    for _ in 0..reps.max(1) {
        let t = Instant::now();
        let v = f();
        times.push(t.elapsed().as_secs_f64());
        out = Some(v);
    }
    times.sort_by(f64::total_cmp);
    (times[times.len() / 2], out.expect("one run"))
}

fn main() {
    let ks: Vec<usize> = arg("--ks")
        .unwrap_or_else(|| "20,21,22".into())
        .split(',')
        .map(|k| k.trim().parse().expect("--ks: comma-separated integers"))
        .collect();
    let reps: usize = arg("--reps").map_or(5, |r| r.parse().expect("--reps: an integer"));
    let only: Option<Vec<String>> =
        arg("--schemes").map(|s| s.split(',').map(|x| x.trim().to_string()).collect());
    let threads = arg("--threads").map(|t| t.parse::<usize>().expect("--threads: an integer"));
    if let Some(t) = threads {
        subdepth_core::convolution::set_default_threads(t);
    }
    let modes = [Mode::Sound, Mode::Paper];
    if std::env::args().any(|a| a == "--masks") {
        // The masks each mode walks for curves + surfaces, as f64 (numpy's input).
        let mut out = Vec::new();
        for p in PRESETS {
            let s = p.scheme::<&str>(&[]).expect("preset");
            let f = |m: Vec<BigRational>| m.iter().map(to_f64).collect::<Vec<f64>>();
            for mode in modes {
                let curve = match mode {
                    Mode::Paper => eq4_mask(&s),
                    Mode::Sound => eq7_d_mask(&s),
                };
                out.push(serde_json::json!({
                    "scheme": p.name, "mode": mode.as_str(),
                    "f": f(eq7_f_mask(&s)), "d": f(eq7_d_mask(&s)), "curve": f(curve),
                }));
            }
        }
        println!("{}", serde_json::Value::Array(out));
        return;
    }
    let numpy: NumpyTimes = arg("--numpy")
        .and_then(|f| std::fs::read_to_string(f).ok())
        .map(|t| {
            t.lines()
                .filter_map(|l| {
                    let w: Vec<&str> = l.split_whitespace().collect();
                    Some((
                        (
                            w.first()?.to_string(),
                            w.get(1)?.to_string(),
                            w.get(2)?.parse().ok()?,
                        ),
                        w.get(3)?.parse().ok()?,
                    ))
                })
                .collect()
        })
        .unwrap_or_default();
    if std::env::args().any(|a| a == "--mary") {
        mary_table(reps);
        return;
    }
    let depth_only = std::env::args().any(|a| a == "--depth-only");
    let threads = subdepth_core::convolution::default_threads();
    if !depth_only {
        walk_table(&ks, reps, threads, &numpy, only.as_deref());
    }
    depth_table(&ks, reps);
}

type NumpyTimes = HashMap<(String, String, usize), f64>;

fn walk_table(
    ks: &[usize],
    reps: usize,
    threads: usize,
    numpy: &NumpyTimes,
    only: Option<&[String]>,
) {
    let modes = [Mode::Sound, Mode::Paper];
    println!(
        "constants walk, wall time in ms (median of {reps}), {threads} thread(s); growth = time(K)/time(K-1) of curves+surfaces"
    );
    println!(
        "{:<10} {:<6} {:>3} {:>10} {:>16} {:>12} {:>7} {:>12}",
        "scheme", "mode", "K", "curve", "curve+surface", "backend", "growth", "numpy f64"
    );
    let mut worst_growth = (0.0f64, String::new());
    let mut worst_k22 = (0.0f64, String::new());
    for p in PRESETS {
        if only.is_some_and(|o| !o.iter().any(|n| n == p.name)) {
            continue;
        }
        let s = p.scheme::<&str>(&[]).expect("preset");
        for mode in modes {
            let mut prev: Option<f64> = None;
            for &k in ks {
                let (tc, _) = best_of(reps, || {
                    ConstantsJob::new(&s, mode, k, Which::Curve)
                        .expect("k")
                        .finish()
                });
                let (tb, backend) = best_of(reps, || {
                    let mut job = ConstantsJob::new(&s, mode, k, Which::Both).expect("k");
                    while job.step(1 << 16) != subdepth_core::convolution::JobStatus::Done {}
                    job.backend()
                });
                let growth = prev.map(|t| tb / t);
                if let Some(g) = growth
                    && g > worst_growth.0
                {
                    worst_growth = (g, format!("{} {} K = {k}", p.name, mode));
                }
                if k == 22 && tb > worst_k22.0 {
                    worst_k22 = (tb, format!("{} {}", p.name, mode));
                }
                prev = Some(tb);
                let np = numpy
                    .get(&(p.name.to_string(), mode.as_str().to_string(), k))
                    .map_or("-".to_string(), |t| format!("{:.1}", t * 1e3));
                println!(
                    "{:<10} {:<6} {:>3} {:>10.1} {:>16.1} {:>12} {:>7} {:>12}",
                    p.name,
                    mode.as_str(),
                    k,
                    tc * 1e3,
                    tb * 1e3,
                    backend.as_str(),
                    growth.map_or("-".into(), |g| format!("{g:.2}")),
                    np
                );
            }
        }
    }
    println!(
        "largest growth: {:.2} ({}); slowest curves+surfaces at K = 22: {:.0} ms ({})",
        worst_growth.0,
        worst_growth.1,
        worst_k22.0 * 1e3,
        worst_k22.1
    );
}

fn depth_table(ks: &[usize], reps: usize) {
    // The sound depth tables (s_j products over D_1..D_K and the tail sums), curves and
    // surfaces, for four tolerances.
    let k = *ks.iter().max().unwrap_or(&22);
    let eps: Vec<BigRational> = ["1/1000", "1/1000000", "1/1000000000", "1/1000000000000"]
        .iter()
        .map(|e| e.parse().expect("rational"))
        .collect();
    let beta: BigRational = "1/30".parse().expect("rational");
    println!();
    println!("sound depth table, k0 = 1..{k}, 4 tolerances, ms (median of {reps})");
    println!("{:<10} {:>10} {:>10}", "scheme", "curve", "surface");
    for p in PRESETS {
        let s = p.scheme::<&str>(&[]).expect("preset");
        let c = ConstantsJob::new(&s, Mode::Sound, k, Which::Both)
            .expect("k")
            .finish();
        let d: Vec<BigRational> = c.curve.iter().map(|c| c.d.0.clone()).collect();
        let fg: Vec<BigRational> = c.surface.iter().map(|c| c.fg.0.clone()).collect();
        let pre = gamma(&s) * &beta;
        let time = |norms: &[BigRational]| {
            best_of(reps, || {
                SoundTail::new(norms.to_vec())
                    .depth_table(k, &pre, &eps)
                    .map(|t| t.len())
            })
            .0
        };
        println!(
            "{:<10} {:>10.1} {:>10.1}",
            p.name,
            time(&d) * 1e3,
            time(&fg) * 1e3
        );
    }
}

/// Published m-ary schemes (rules as in `docs/ternary-findings.md`).
const MARY: &[(&str, &str)] = &[
    ("t-2point", "1, 0; 2/3, 1/3; 1/3, 2/3"),
    (
        "t-bspline3",
        "10/27, 16/27, 1/27; 4/27, 19/27, 4/27; 1/27, 16/27, 10/27",
    ),
    (
        "t-hids12",
        "0, 1, 0, 0; -5/72, 55/72, 25/72, -1/24; -1/24, 25/72, 55/72, -5/72",
    ),
    (
        "t-dfh4",
        "-55/1296, 385/432, 77/432, -35/1296; -1/16, 9/16, 9/16, -1/16; -35/1296, 77/432, 385/432, -55/1296",
    ),
    (
        "q-dfh4",
        "-35/1024, 945/1024, 135/1024, -21/1024; -65/1024, 715/1024, 429/1024, -55/1024; \
         -55/1024, 429/1024, 715/1024, -65/1024; -21/1024, 135/1024, 945/1024, -35/1024",
    ),
    (
        "q-lian4",
        "0, 1, 0, 0; -7/128, 105/128, 35/128, -5/128; -1/16, 9/16, 9/16, -1/16; -5/128, 35/128, 105/128, -7/128",
    ),
];

fn mary_table(reps: usize) {
    use subdepth_core::convolution::{NormsJob, max_k0};
    use subdepth_tests::mary_reference::{MaryScheme, difference_mask, symbol};
    let threads = subdepth_core::convolution::default_threads();
    println!("m-ary walk (sound masks), wall time in ms (median of {reps}), {threads} thread(s)");
    println!(
        "{:<11} {:>2} {:>3} {:>10} {:>10} {:>16} {:>12}",
        "scheme", "m", "K", "nodes", "curve", "curve+surface", "backend"
    );
    for (name, rules) in MARY {
        let s = MaryScheme::parse(rules).expect("published rules");
        let m = s.arity();
        let (f, d) = (symbol(&s), difference_mask(&s).expect("divides"));
        let cap = max_k0(m);
        for k in [cap - 1, cap] {
            let job = |masks: &[Vec<BigRational>]| {
                NormsJob::try_new_arity(masks, k, m).expect("k within the cap")
            };
            let nodes = job(std::slice::from_ref(&d)).total_nodes();
            let (tc, _) = best_of(reps, || job(std::slice::from_ref(&d)).finish());
            let (tb, backend) = best_of(reps, || {
                let mut j = job(&[f.clone(), d.clone()]);
                while j.step(1 << 16) != subdepth_core::convolution::JobStatus::Done {}
                j.backend()
            });
            println!(
                "{:<11} {:>2} {:>3} {:>10} {:>10.1} {:>16.1} {:>12}",
                name,
                m,
                k,
                nodes,
                tc * 1e3,
                tb * 1e3,
                backend.as_str()
            );
        }
    }
}
