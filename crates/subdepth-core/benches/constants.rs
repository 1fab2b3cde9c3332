//! Criterion benchmarks: `D_1..D_K` of every preset (sound and paper), the K = 20 target
//! for `weissman6`, and the m-ary walk (issue 12) at the ternary and quaternary caps.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use subdepth_core::Job;
use subdepth_core::constants::{ConstantsJob, Mode, Which};
use subdepth_core::presets::PRESETS;

fn presets(c: &mut Criterion) {
    let mut g = c.benchmark_group("curve_constants_k12");
    for p in PRESETS {
        let s = p.scheme::<&str>(&[]).unwrap();
        for mode in [Mode::Sound, Mode::Paper] {
            g.bench_function(format!("{}/{}", p.name, mode), |b| {
                b.iter(|| {
                    ConstantsJob::new(black_box(&s), mode, 12, Which::Curve)
                        .unwrap()
                        .finish()
                })
            });
        }
    }
    g.finish();
    let mut g = c.benchmark_group("surface_constants_k12");
    for p in PRESETS {
        let s = p.scheme::<&str>(&[]).unwrap();
        g.bench_function(p.name, |b| {
            b.iter(|| {
                ConstantsJob::new(black_box(&s), Mode::Paper, 12, Which::Surface)
                    .unwrap()
                    .finish()
            })
        });
    }
    g.finish();
}

fn weissman_k20(c: &mut Criterion) {
    let s = subdepth_core::presets::preset("weissman6")
        .unwrap()
        .scheme(&[("w", "3/256")])
        .unwrap();
    let mut g = c.benchmark_group("target");
    g.sample_size(10);
    g.bench_function("weissman6_sound_D1_to_D20", |b| {
        b.iter(|| {
            ConstantsJob::new(black_box(&s), Mode::Sound, 20, Which::Curve)
                .unwrap()
                .finish()
        })
    });
    g.finish();
}

/// The symbol `ã(z) = Σ_e Σ_j a_e[j] z^{m (t − j) + e}` of m rules (the reversed interleaving).
fn symbol(rules: &[&[(i64, i64)]]) -> Vec<subdepth_core::BigRational> {
    let (m, t) = (rules.len(), rules[0].len() - 1);
    let mut c = vec![subdepth_core::BigRational::default(); m * (t + 1)];
    for (e, rule) in rules.iter().enumerate() {
        for (j, &(n, d)) in rule.iter().enumerate() {
            c[m * (t - j) + e] = subdepth_core::BigRational::new(n.into(), d.into());
        }
    }
    c
}

/// The m-ary walk of `F_1..F_K` at `K = max_k0(m)`: the HIDS ternary 4-point scheme at
/// `μ = 1/12` (`3^13` classes) and the DFH quaternary 4-point scheme (`4^11`).
fn mary(c: &mut Criterion) {
    use subdepth_core::convolution::{NormsJob, max_k0};
    let hids: &[&[(i64, i64)]] = &[
        &[(0, 1), (1, 1), (0, 1), (0, 1)],
        &[(-5, 72), (55, 72), (25, 72), (-1, 24)],
        &[(-1, 24), (25, 72), (55, 72), (-5, 72)],
    ];
    let dfh: &[&[(i64, i64)]] = &[
        &[(-35, 1024), (945, 1024), (135, 1024), (-21, 1024)],
        &[(-65, 1024), (715, 1024), (429, 1024), (-55, 1024)],
        &[(-55, 1024), (429, 1024), (715, 1024), (-65, 1024)],
        &[(-21, 1024), (135, 1024), (945, 1024), (-35, 1024)],
    ];
    let mut g = c.benchmark_group("mary_walk");
    g.sample_size(10);
    for (name, rules) in [("hids12_ternary", hids), ("dfh4_quaternary", dfh)] {
        let (f, m) = (symbol(rules), rules.len());
        g.bench_function(format!("{name}_F1_to_F{}", max_k0(m)), |b| {
            b.iter(|| {
                NormsJob::try_new_arity(black_box(std::slice::from_ref(&f)), max_k0(m), m)
                    .unwrap()
                    .finish()
            })
        });
    }
    g.finish();
}

criterion_group!(benches, presets, weissman_k20, mary);
criterion_main!(benches);
