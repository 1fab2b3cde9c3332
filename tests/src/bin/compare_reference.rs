//! Times the fast residue-class walk against the slow reference (full k-fold mask by
//! polynomial products, then residue sums) side by side, and prints the ratio.
//!
//! `cargo run --release -p subdepth-tests --bin compare-reference -- [K]` (default K = 12).

use std::time::Instant;

use subdepth_core::convolution::sup_norms;
use subdepth_core::difference::eq7_d_mask;
use subdepth_core::presets::PRESETS;
use subdepth_tests::sup_reference;

fn main() {
    let k: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(12);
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
        let t1 = Instant::now();
        let slow: Vec<_> = (1..=k).map(|j| sup_reference(&d, j)).collect();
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
