//! The backends, thread counts and the error model against each other and against big integers;
//! the m-ary walk (arities 2-5) against a slow polynomial-product reference in every backend.

use std::collections::HashMap;

use ethnum::{I256, U256};
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

use super::check::error_model;
use super::job::Stage;
use super::scalar::{ExactScalar, IntMask, Prepared, l1, mul_wide};
use super::walk::{ExactAcc, Phase, Share, Walk, nodes, share_nodes, split_level};
use super::*;
use proptest::prelude::*;

fn q(n: i64, d: i64) -> BigRational {
    BigRational::new(n.into(), d.into())
}

fn weissman_like() -> Vec<BigRational> {
    vec![
        q(-3, 256),
        q(22, 256),
        q(128, 256),
        q(-22, 256),
        q(3, 256),
        q(1, 7),
    ]
}

/// A job forced into one backend (the a-priori choice would pick `i128` for small masks).
fn forced(masks: &[Vec<BigRational>], k: usize, backend: Backend) -> NormsJob {
    forced_arity(masks, k, backend, 2)
}

/// [`forced`] for a walk of arity `m`.
fn forced_arity(masks: &[Vec<BigRational>], k: usize, backend: Backend, m: usize) -> NormsJob {
    let mut job = NormsJob::try_new_arity(masks, k, m).unwrap();
    job.stage = match backend {
        Backend::FloatThenExact => job.float_stage(),
        Backend::Wide | Backend::BigInt => {
            let (ints, split, arity) = (&job.ints, job.split, job.arity);
            let share = Share::WHOLE;
            if backend == Backend::Wide {
                let m = ints.iter().map(|m| m.to::<I256>(arity)).collect();
                let acc = ExactAcc::new(masks.len(), k);
                Stage::Wide(Phase::new(m, k, arity, split, share, acc), Vec::new())
            } else {
                let m = ints.iter().map(|m| m.to::<BigInt>(arity)).collect();
                let acc = ExactAcc::new(masks.len(), k);
                Stage::Big(Phase::new(m, k, arity, split, share, acc), Vec::new())
            }
        }
        Backend::Int128 => return job,
    };
    job.backend = backend;
    job
}

fn run_stepped(mut job: NormsJob, budget: u64) -> Vec<LevelNorms> {
    while job.step(budget) != JobStatus::Done {}
    job.result().unwrap().to_vec()
}

/// The slow, obviously correct reference: `C^{[k]}(z) = d(z) d(z^m) … d(z^{m^{k−1}})` by full
/// polynomial products, then `Σ |C_i|` over each residue class `i mod m^k`, index `r`.
fn brute_sums(d: &[BigRational], m: usize, k: usize) -> Vec<BigRational> {
    let mut c = vec![BigRational::one()];
    let mut stride = 1usize;
    for _ in 0..k {
        let mut out = vec![BigRational::zero(); c.len() + (d.len() - 1) * stride];
        for (i, ci) in c.iter().enumerate() {
            for (n, dn) in d.iter().enumerate() {
                out[i + n * stride] += ci * dn;
            }
        }
        c = out;
        stride *= m;
    }
    let mut sums = vec![BigRational::zero(); stride];
    for (i, ci) in c.iter().enumerate() {
        sums[i % stride] += ci.abs();
    }
    sums
}

/// The largest value and, among the residues attaining it, the first in the walk's
/// depth-first order (found by sorting every residue, not by the walk's own comparison).
fn first_best(values: &[BigRational], m: usize) -> (BigRational, u64) {
    let best = values.iter().max().unwrap().clone();
    let k = (values.len() as f64).log(m as f64).round() as u32;
    assert_eq!(m.pow(k), values.len());
    // The walk meets e_1 = 0 first, then e_2 = 0, …: order by the digits e_1, e_2, … e_k.
    let digits = |r: usize| (0..k).map(|l| (r / m.pow(l)) % m).collect::<Vec<_>>();
    let r = (0..values.len())
        .filter(|&r| values[r] == best)
        .min_by_key(|&r| digits(r))
        .unwrap();
    (best, r as u64)
}

/// Every level of `levels` is the reference's: both sups with their first residues, and the
/// shared product with its first residue.
fn check_against_brute(levels: &[LevelNorms], masks: &[Vec<BigRational>], m: usize, k: usize) {
    assert_eq!(levels.len(), k);
    for l in levels {
        let sums: Vec<Vec<BigRational>> = masks.iter().map(|d| brute_sums(d, m, l.k)).collect();
        for (i, s) in sums.iter().enumerate() {
            let (v, r) = first_best(s, m);
            assert_eq!(
                (&l.sup[i], l.argmax[i]),
                (&v, r),
                "m = {m} k = {} mask {i}",
                l.k
            );
        }
        if masks.len() >= 2 {
            let prod: Vec<BigRational> = sums[0].iter().zip(&sums[1]).map(|(a, b)| a * b).collect();
            assert_eq!(
                l.shared,
                Some(first_best(&prod, m)),
                "m = {m} k = {} shared",
                l.k
            );
        }
    }
}

const BACKENDS: [Backend; 4] = [
    Backend::Int128,
    Backend::Wide,
    Backend::FloatThenExact,
    Backend::BigInt,
];

/// Arities 3-5, deep enough that the tree is split into `m^split` subtrees: every backend,
/// stepped in odd slices, on one and three threads, equals the polynomial-product reference,
/// residues included.
#[test]
fn mary_split_walk_matches_the_reference_in_every_backend() {
    let masks = vec![
        weissman_like(),
        vec![q(1, 3), q(-2, 5), q(7, 9), q(1, 2), q(0, 1), q(-1, 6)],
    ];
    for m in 3..=5 {
        let k = levels_within(m, 12) + 1;
        assert!(split_level(k, m) > 0, "m = {m}: the tree is split");
        let reference = NormsJob::try_new_arity(&masks, k, m).unwrap().finish();
        check_against_brute(&reference, &masks, m, k);
        for backend in BACKENDS {
            for threads in [1, 3] {
                let job = forced_arity(&masks, k, backend, m).with_threads(threads);
                assert_eq!(job.backend(), backend);
                assert_eq!(
                    run_stepped(job, 777),
                    reference,
                    "m = {m}: {backend:?} on {threads} threads"
                );
            }
        }
    }
}

/// The walk visits every residue of every level once, in the order [`walk_order`] sorts
/// them, and as many nodes as [`nodes`] (and every share as many as [`share_nodes`]) says.
#[test]
fn mary_walk_visits_every_class_once_in_walk_order() {
    for m in 2..=5 {
        let k = levels_within(m, 9);
        let d = vec![Prepared::new(vec![1i128, 2, 3], m, |x| *x == 0)];
        let mut seen: Vec<Vec<u64>> = vec![Vec::new(); k];
        let mut w = Walk::new(vec![vec![1i128]], 0, 0, k, 4, m);
        w.run(&d, u64::MAX, &mut |l, p, _| seen[l - 1].push(p));
        assert_eq!(w.visited, nodes(k, m));
        for (i, paths) in seen.iter().enumerate() {
            let mut sorted = paths.clone();
            sorted.sort_by_key(|&p| walk_order(p, m));
            assert_eq!(paths, &sorted, "m = {m} level {}", i + 1);
            sorted.sort_unstable();
            let all: Vec<u64> = (0..m.pow(i as u32 + 1) as u64).collect();
            assert_eq!(sorted, all, "m = {m} level {}", i + 1);
        }
        // A split tree: every share's visits, and the shares together cover every node once.
        let k = levels_within(m, 12) + 2;
        let split = split_level(k, m);
        let mut below = 0;
        for index in 0..3 {
            let share = Share { index, count: 3 };
            let dm = vec![Prepared::new(vec![1i128, 2, 3], m, |x| *x == 0)];
            let mut ph = Phase::new(dm, k, m, split, share, ExactAcc::<i128>::new(1, k));
            while !ph.step(1000, 1) {}
            assert_eq!(
                ph.visited,
                share_nodes(k, split, share, m),
                "m = {m} part {index}"
            );
            below += ph.visited - nodes(split, m);
        }
        assert_eq!(below + nodes(split, m), nodes(k, m), "m = {m}");
    }
}

#[test]
fn arity_caps() {
    assert_eq!(max_levels(2), MAX_LEVELS);
    assert_eq!(max_k0(2), crate::constants::MAX_K0);
    for m in 2..=MAX_ARITY {
        let p = |e: usize| (m as u128).pow(e as u32);
        let (l, k) = (max_levels(m), max_k0(m));
        assert!(p(l) <= 1 << 62 && p(l + 1) > 1 << 62, "m = {m}");
        assert!(p(k) <= 1 << 22 && p(k + 1) > 1 << 22, "m = {m}");
        assert!(k >= 3 && k < l, "m = {m}");
        assert!(nodes(l, m) < 1 << 63, "m = {m}");
    }
    assert_eq!(
        (1..=8).map(max_k0).collect::<Vec<_>>(),
        [0, 22, 13, 11, 9, 8, 7, 7]
    );
    assert_eq!(max_levels(1), 0);
}

/// Every backend, stepped in odd slices, on one and several threads, agrees with the
/// exact `i128` walk, residues included.
#[test]
fn backends_and_threads_agree() {
    let masks = vec![
        weissman_like(),
        vec![q(1, 3), q(-2, 5), q(7, 9), q(1, 2), q(0, 1), q(-1, 6)],
    ];
    let k = 14; // deep enough to split the tree into subtrees
    let reference = NormsJob::new(&masks, k).with_threads(1).finish();
    assert_eq!(reference.len(), k);
    for backend in [
        Backend::Int128,
        Backend::Wide,
        Backend::FloatThenExact,
        Backend::BigInt,
    ] {
        for threads in [1, 3] {
            let job = forced(&masks, k, backend).with_threads(threads);
            assert_eq!(
                run_stepped(job, 777),
                reference,
                "{backend:?} on {threads} threads"
            );
        }
    }
}

#[test]
fn bad_requests_are_errors() {
    assert_eq!(NormsJob::try_new(&[], 3).err(), Some(NormsError::NoMasks));
    assert_eq!(
        NormsJob::try_new(&[vec![q(1, 2)]], 63).err(),
        Some(NormsError::TooDeep(63))
    );
    let d = [vec![q(1, 2)]];
    assert_eq!(
        NormsJob::try_new_arity(&d, 63, 2).err(),
        Some(NormsError::TooDeep(63))
    );
    for m in [0, 1, MAX_ARITY + 1] {
        assert_eq!(
            NormsJob::try_new_arity(&d, 3, m).err(),
            Some(NormsError::BadArity(m))
        );
        assert_eq!(
            merge_levels_arity(Vec::new(), m),
            Err(NormsError::BadArity(m))
        );
    }
    let e = NormsJob::try_new_arity(&d, 40, 3).err().unwrap();
    assert_eq!(
        e,
        NormsError::TooDeepForArity {
            k_max: 40,
            arity: 3,
            max: 39
        }
    );
    assert!(
        e.to_string().contains("at most 39 for arity 3 (got 40)"),
        "{e}"
    );
    assert!(NormsJob::try_new_arity(&d, 39, 3).is_ok());
    assert_eq!(
        NormsJob::try_new_arity(&[], 3, 3).err(),
        Some(NormsError::NoMasks)
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// The 512-bit product is the big-integer product.
    #[test]
    fn mul_wide_is_exact(a in any::<[u128; 2]>(), b in any::<[u128; 2]>()) {
        let (x, y) = (U256::from_words(a[0], a[1]), U256::from_words(b[0], b[1]));
        let (hi, lo) = mul_wide(x, y);
        let big = |v: U256| {
            let (h, l) = v.into_words();
            (BigInt::from(h) << 128u32) + BigInt::from(l)
        };
        prop_assert_eq!((big(hi) << 256u32) + big(lo), big(x) * big(y));
    }

    /// I256 round-trips through big integers.
    #[test]
    fn i256_round_trip(hi in any::<i128>(), lo in any::<u128>()) {
        let x = I256::from_words(hi, lo as i128);
        prop_assert_eq!(I256::from_big(&x.to_big()), Some(x));
    }

    /// The rigorous f64 error bound holds at every class of every level, for arities 2-4
    /// (deep enough that the model uses its exact low levels).
    #[test]
    fn error_model_bounds_the_float_walk(
        mask in proptest::collection::vec((-40i64..=40, 1i64..=37), 2..=8),
        m in 2usize..=4,
    ) {
        let mask: Vec<BigRational> = mask.into_iter().map(|(n, d)| q(n, d)).collect();
        let k = levels_within(m, 12);
        prop_assert!(k > super::check::model_levels(m));
        let ints = vec![IntMask::new(&mask)];
        let model = error_model(std::slice::from_ref(&mask), &ints, k, m);
        let fm = vec![Prepared::new(mask.iter().map(crate::exact::to_f64).collect(), m, |x| *x == 0.0)];
        let bm = vec![ints[0].to::<BigInt>(m)];
        let mut floats = HashMap::new();
        let mut w = Walk::new(vec![vec![1.0]], 0, 0, k, 10, m);
        w.run(&fm, u64::MAX, &mut |l, p, v| { floats.insert((l, p), l1(&v[0])); });
        let mut exact = HashMap::new();
        let mut w = Walk::new(vec![vec![BigInt::one()]], 0, 0, k, 10, m);
        w.run(&bm, u64::MAX, &mut |l, p, v| { exact.insert((l, p), l1(&v[0])); });
        for ((l, p), f) in &floats {
            let e = ratio(exact[&(*l, *p)].clone(), &ints[0].denom, *l);
            let diff = (BigRational::from_float(*f).unwrap() - e).abs();
            let err = BigRational::from_float(model.norm[0][l - 1]).unwrap();
            prop_assert!(diff <= err, "level {} class {}: {} > {}", l, p, diff, err);
        }
    }
}

/// `n` mask entries: general rationals, or (as often) only `0, 1` and a sign (masks full of
/// tied classes, so that the residue each backend reports is tested, not only the value).
fn entries(n: usize) -> impl Strategy<Value = Vec<BigRational>> {
    prop_oneof![
        proptest::collection::vec((-24i64..=24, 1i64..=11).prop_map(|(n, d)| q(n, d)), n..=n),
        proptest::collection::vec((0i64..=1).prop_map(|n| q(n, 1)), n..=n),
        proptest::collection::vec((-1i64..=1).prop_map(|n| q(n, 2)), n..=n),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]

    /// Random pairs of masks of arity 2-5: every backend on one and three threads equals the
    /// polynomial-product reference (both sups, their first residues in the walk's order, the
    /// shared product); and `class_coefficients_arity` sums to the reference's class sums.
    #[test]
    fn mary_walk_matches_the_reference(
        (m, k, masks) in (2usize..=5).prop_flat_map(|m| {
            let n = 1usize..=7;
            (Just(m), 1..=levels_within(m, 8), n.prop_flat_map(|n| {
                proptest::collection::vec(entries(n), 2..=2)
            }))
        }),
    ) {
        for backend in BACKENDS {
            for threads in [1, 3] {
                let job = forced_arity(&masks, k, backend, m).with_threads(threads);
                check_against_brute(&run_stepped(job, 41), &masks, m, k);
            }
        }
        let sums = brute_sums(&masks[0], m, k);
        for (r, s) in sums.iter().enumerate() {
            let c = class_coefficients_arity(&masks[0], m, k, r as u64);
            prop_assert_eq!(&c.iter().map(|x| x.abs()).sum::<BigRational>(), s);
        }
    }
}
