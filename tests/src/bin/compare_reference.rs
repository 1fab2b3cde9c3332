//! Times the fast residue-class walk against the slow reference (full k-fold mask by
//! polynomial products, then residue sums) side by side, and prints the ratio.
//!
//! `cargo run --release -p subdepth-tests --bin compare-reference -- [K] [--fast-only]`
//! (default K = 12; `--fast-only` skips the reference, which needs `2^K`-long masks).

use std::time::Instant;

use subdepth_core::convolution::sup_norms;
use subdepth_core::difference::eq7_d_mask;
use subdepth_core::presets::PRESETS;
use subdepth_tests::sup_reference_levels;

fn main() {
    let k: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(12);
    let fast_only = std::env::args().any(|a| a == "--fast-only");
    println!("D_1..D_{k} (sound mode), fast walk vs slow reference, single thread");
    println!(
        "{:<10} {:>12} {:>14} {:>10}  agree",
        "scheme", "fast (ms)", "reference (ms)", "ratio"
    );
    for p in PRESETS {
        let s = p.scheme::<&str>(&[]).expect("preset");
        let d = eq7_d_mask(&s);
        let t0 = Instant::now();
        let fast = sup_norms(&d, k);
        let fast_t = t0.elapsed().as_secs_f64();
        if fast_only {
            println!("{:<10} {:>12.3}", p.name, fast_t * 1e3);
            continue;
        }
        let t1 = Instant::now();
        let slow = sup_reference_levels(&d, k);
        let slow_t = t1.elapsed().as_secs_f64();
        println!(
            "{:<10} {:>12.3} {:>14.1} {:>10.0}  {}",
            p.name,
            fast_t * 1e3,
            slow_t * 1e3,
            slow_t / fast_t,
            if fast == slow { "yes" } else { "NO" }
        );
        assert_eq!(fast, slow, "{}: fast and reference disagree", p.name);
    }
}
