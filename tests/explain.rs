//! `explain` (the step-by-step derivation of eqs. 3-15) against the slow reference: the k-fold
//! masks it writes out are the polynomial products of `subdepth_tests::k_fold_mask`, its class
//! sums are the reference's, and the published/true values of PAPER-FINDINGS.md come out.

use num_rational::BigRational;
use subdepth_core::Mode;
use subdepth_core::constants::curve_mask;
use subdepth_core::explain::{ExplainRequest, Explanation};
use subdepth_core::presets::{PRESETS, preset};
use subdepth_core::request::SchemeSpec;
use subdepth_tests::{class_sums, k_fold_mask};

fn q(n: i64, d: i64) -> BigRational {
    BigRational::new(n.into(), d.into())
}

fn explain(name: &str, mode: Mode, k0: usize) -> Explanation {
    ExplainRequest {
        scheme: SchemeSpec {
            scheme: Some(name.into()),
            ..Default::default()
        },
        k0: Some(k0),
        mode: Some(mode),
        ..Default::default()
    }
    .run()
    .unwrap()
}

fn exact(v: &[subdepth_core::Exact]) -> Vec<BigRational> {
    v.iter().map(|x| x.0.clone()).collect()
}

/// Chaikin, k0 = 2: `C^{[2]}` is the reference's product, and the class sums' max is
/// `D_2 = 1/4` (Chaikin contracts differences by exactly 1/2 per step).
#[test]
fn chaikin_k0_2_matches_the_slow_reference() {
    let s = preset("chaikin").unwrap().scheme::<&str>(&[]).unwrap();
    for mode in [Mode::Sound, Mode::Paper] {
        let e = explain("chaikin", mode, 2);
        let reference = k_fold_mask(&curve_mask(&s, mode), 2);
        assert_eq!(exact(&e.convolution[1].mask), reference, "{mode}");
        let sums: Vec<BigRational> = e.classes.iter().map(|c| c.sum.0.clone()).collect();
        assert_eq!(sums, class_sums(&curve_mask(&s, mode), 2), "{mode}");
        assert_eq!(sums.iter().max().unwrap(), &q(1, 4));
        assert_eq!(e.d_k0.0, q(1, 4));
    }
}

/// Every preset, both modes, k0 = 1..4: every level's mask and every class sum is the
/// reference's, and the marked classes are exactly those with the largest sum.
#[test]
fn every_preset_matches_the_slow_reference() {
    // The derivation is written for binary schemes (m-ary ones are refused by arity).
    for p in PRESETS.iter().filter(|p| p.arity() == 2) {
        let s = p.scheme::<&str>(&[]).unwrap();
        for mode in [Mode::Sound, Mode::Paper] {
            let e = explain(p.name, mode, 4);
            let d = curve_mask(&s, mode);
            for l in &e.convolution {
                assert_eq!(
                    exact(&l.mask),
                    k_fold_mask(&d, l.level),
                    "{} {mode}",
                    p.name
                );
            }
            let sums = class_sums(&d, 4);
            let max = sums.iter().max().unwrap().clone();
            for c in &e.classes {
                assert_eq!(c.sum.0, sums[c.residue as usize]);
                assert_eq!(c.attains, c.sum.0 == max);
            }
            assert_eq!(e.d_k0.0, max);
        }
    }
}

/// dlm3 (eq. 29), k0 = 4: Table 1 prints `D_4 = 1079/2048`; the true norm is `39/64`, attained
/// by a real polygon (PAPER-FINDINGS.md).
#[test]
fn dlm3_k0_4_paper_and_sound() {
    let paper = explain("dlm3", Mode::Paper, 4);
    let attaining: Vec<_> = paper.classes.iter().filter(|c| c.attains).collect();
    assert!(!attaining.is_empty());
    for c in attaining {
        assert_eq!(c.sum.0, q(1079, 2048));
    }
    let sound = explain("dlm3", Mode::Sound, 4);
    let best = sound.classes.iter().find(|c| c.attains).unwrap();
    assert_eq!(best.sum.0, q(39, 64));
    let why = sound.discrepancy.expect("the modes differ at k0 = 4");
    assert_eq!(why.paper.0, q(1079, 2048));
    assert_eq!(why.sound.0, q(39, 64));
    assert_eq!(why.measured.0, q(39, 64));
    assert!(why.paper_exceeded);
    // Refine the polygon again here, with the reference's plain rule (1) on a periodic copy.
    let s = preset("dlm3").unwrap().scheme::<&str>(&[]).unwrap();
    let f0: Vec<BigRational> = why.polygon.iter().map(|x| x.0.clone()).collect();
    let n = f0.len();
    let mut f: Vec<BigRational> = (0..n * 40).map(|i| f0[i % n].clone()).collect();
    for _ in 0..4 {
        f = subdepth_tests::refine_open(s.a0(), s.a1(), &f);
    }
    assert_eq!(subdepth_tests::max_difference(&f), q(39, 64));
}

/// Paper mode's depth is Theorem 3 with the block convention: steps = k · k0.
#[test]
fn paper_depth_counts_blocks() {
    let e = explain("chaikin", Mode::Paper, 2);
    let p = e.depth.paper.unwrap();
    assert_eq!(p.steps, p.k_nearest * 2);
    // γβ/(ε(1−D)) = (1/40)/(10^-6 · 3/4) = 10^5/3, log_4 of it = 7.51…: nearest 8, ceiling 8.
    assert_eq!(e.depth.prefactor.0, q(1, 40));
    assert_eq!(p.x.0, q(100_000, 3));
    assert_eq!((p.k_nearest, p.k_ceiling), (8, 8));
}
