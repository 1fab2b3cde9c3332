//! The backends, thread counts and the error model against each other and against big integers.

use std::collections::HashMap;

use ethnum::{I256, U256};
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed};

use super::check::error_model;
use super::job::Stage;
use super::scalar::{ExactScalar, IntMask, Prepared, l1, mul_wide};
use super::walk::{ExactAcc, Phase, Share, Walk};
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
    let mut job = NormsJob::new(masks, k);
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

    /// The rigorous f64 error bound holds at every class of every level.
    #[test]
    fn error_model_bounds_the_float_walk(
        mask in proptest::collection::vec((-40i64..=40, 1i64..=37), 2..=8),
    ) {
        let mask: Vec<BigRational> = mask.into_iter().map(|(n, d)| q(n, d)).collect();
        let k = 12;
        let ints = vec![IntMask::new(&mask)];
        let model = error_model(std::slice::from_ref(&mask), &ints, k, 2);
        let fm = vec![Prepared::new(mask.iter().map(crate::exact::to_f64).collect(), 2, |x| *x == 0.0)];
        let bm = vec![ints[0].to::<BigInt>(2)];
        let mut floats = HashMap::new();
        let mut w = Walk::new(vec![vec![1.0]], 0, 0, k, 10, 2);
        w.run(&fm, u64::MAX, &mut |l, p, v| { floats.insert((l, p), l1(&v[0])); });
        let mut exact = HashMap::new();
        let mut w = Walk::new(vec![vec![BigInt::one()]], 0, 0, k, 10, 2);
        w.run(&bm, u64::MAX, &mut |l, p, v| { exact.insert((l, p), l1(&v[0])); });
        for ((l, p), f) in &floats {
            let e = ratio(exact[&(*l, *p)].clone(), &ints[0].denom, *l);
            let diff = (BigRational::from_float(*f).unwrap() - e).abs();
            let err = BigRational::from_float(model.norm[0][l - 1]).unwrap();
            prop_assert!(diff <= err, "level {} class {}: {} > {}", l, p, diff, err);
        }
    }
}
