//! The core's m-ary residue-class walk (`NormsJob::try_new_arity`, issue 12) against the slow
//! exact m-ary reference (`subdepth_tests::mary_reference`: the full k-fold mask by polynomial
//! products, then residue sums mod m^k), for random masks and schemes of arity 2-5, in the
//! backends the walk picks (exact i128, f64 with exact re-checks), several thread counts, and
//! split into parts and merged.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed};
use proptest::prelude::*;
use subdepth_core::Job;
use subdepth_core::convolution::{
    Backend, LevelNorms, NormsJob, class_coefficients_arity, max_k0, merge_levels_arity,
    sup_norms_arity,
};
use subdepth_tests::mary_reference::{
    MaryScheme, class_sums, difference_mask, paper_mask, shared_reference, sound_d, sound_f,
    sup_reference, symbol,
};

fn r(n: i64, d: i64) -> BigRational {
    BigRational::new(BigInt::from(n), BigInt::from(d))
}

/// The largest `k` with `m^k ≤ 2^bits`.
fn levels(m: usize, bits: u32) -> usize {
    (1..).take_while(|&k| m.pow(k) <= 1 << bits).count()
}

/// The base-m digits `e_1, e_2, …, e_k` of `r` (`e_1` lowest): the walk meets residues in the
/// lexicographic order of these (its first step chooses `e_1`).
fn digits(r: usize, m: usize, k: usize) -> Vec<usize> {
    (0..k).map(|l| (r / m.pow(l as u32)) % m).collect()
}

/// The reported residue attains the reference's sup, and no residue met earlier depth-first
/// attains it (the walk's "first met", which is not the smallest residue for `m > 2`).
fn check_first_residue(sums: &[BigRational], sup: &BigRational, residue: u64, m: usize, k: usize) {
    assert_eq!(
        &sums[residue as usize], sup,
        "the reported residue attains the sup"
    );
    let key = digits(residue as usize, m, k);
    for (q, s) in sums.iter().enumerate() {
        if s == sup {
            assert!(
                digits(q, m, k) >= key,
                "residue {q} attains it before {residue}"
            );
        }
    }
}

fn check_levels(levels: &[LevelNorms], d: &[BigRational], m: usize) {
    for l in levels {
        let sums = class_sums(d, m, l.k);
        let (sup, _) = sup_reference(d, m, l.k);
        assert_eq!(l.sup[0], sup, "m = {m} k = {}", l.k);
        check_first_residue(&sums, &l.sup[0], l.argmax[0], m, l.k);
    }
}

/// A mask of length `n`: general rationals (denominators up to `max_den`), or only 0 and 1
/// (many tied classes).
fn mask(
    n: std::ops::RangeInclusive<usize>,
    max_den: i64,
) -> impl Strategy<Value = Vec<BigRational>> {
    prop_oneof![
        proptest::collection::vec(
            (-(2 * max_den)..=2 * max_den, 1..=max_den).prop_map(|(a, b)| r(a, b)),
            n.clone()
        ),
        proptest::collection::vec((0i64..=1).prop_map(|a| r(a, 1)), n),
    ]
}

/// `m` random rules of length `t + 1`, the last entry of each fixing its sum to 1 (eq. 2).
fn scheme(max_t: usize, max_den: i64) -> impl Strategy<Value = MaryScheme> {
    (2usize..=5, 1..=max_t).prop_flat_map(move |(m, t)| {
        let entry = (-(2 * max_den)..=2 * max_den, 1..=max_den).prop_map(|(a, b)| r(a, b));
        proptest::collection::vec(proptest::collection::vec(entry, t..=t), m..=m).prop_map(
            |mut rs| {
                for rule in &mut rs {
                    let s: BigRational = rule.iter().sum();
                    rule.push(BigRational::one() - s);
                }
                MaryScheme::new(rs).unwrap()
            },
        )
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]

    /// Random masks of arity 2-5: D_k and its residue (first met depth-first) at every level,
    /// on 1 and 3 threads; the class coefficients sum to the reference's class sums.
    #[test]
    fn walk_equals_the_mary_reference(
        (m, k) in (2usize..=5).prop_flat_map(|m| (Just(m), 1..=levels(m, 8))),
        d in mask(1..=8, 16),
        threads in 1usize..=3,
    ) {
        let job = NormsJob::try_new_arity(std::slice::from_ref(&d), k, m).unwrap();
        prop_assert_eq!(job.arity(), m);
        let levels = job.with_threads(threads).finish();
        prop_assert_eq!(levels.len(), k);
        check_levels(&levels, &d, m);
        prop_assert_eq!(
            sup_norms_arity(&d, m, k),
            levels.iter().map(|l| l.sup[0].clone()).collect::<Vec<_>>()
        );
        let sums = class_sums(&d, m, k);
        for (q, s) in sums.iter().enumerate() {
            let c = class_coefficients_arity(&d, m, k, q as u64);
            prop_assert_eq!(&c.iter().map(|x| x.abs()).sum::<BigRational>(), s);
        }
    }

    /// Large denominators push the a-priori bound past i128: the f64 pass with exact
    /// re-checks gives the exact answer for arity m as well.
    #[test]
    fn float_backend_equals_the_mary_reference(
        (m, k) in (3usize..=5).prop_flat_map(|m| (Just(m), Just(levels(m, 8)))),
        d in proptest::collection::vec((-60_000i64..=60_000, 1i64..=30_000).prop_map(|(a, b)| r(a, b)), 3..=6),
    ) {
        let job = NormsJob::try_new_arity(std::slice::from_ref(&d), k, m).unwrap();
        prop_assume!(job.backend() != Backend::Int128);
        check_levels(&job.finish(), &d, m);
    }

    /// Random m-ary schemes walked as the surface case does (the scheme's symbol and its
    /// difference mask together): D_k = sound D_k, F_k, and the shared-j product.
    #[test]
    fn scheme_masks_walked_together_equal_the_reference(s in scheme(3, 9), k in 1usize..=4) {
        let m = s.arity();
        prop_assume!(m.pow(k as u32) <= 256);
        let (f, d) = (symbol(&s), difference_mask(&s).unwrap());
        let levels = NormsJob::try_new_arity(&[f.clone(), d.clone()], k, m).unwrap().finish();
        for l in &levels {
            prop_assert_eq!(&l.sup[0], &sound_f(&s, l.k));
            prop_assert_eq!(&l.sup[1], &sound_d(&s, l.k).unwrap().0);
            let (shared, residue) = l.shared.clone().unwrap();
            prop_assert_eq!(&shared, &shared_reference(&f, &d, m, l.k));
            let prod: Vec<BigRational> = class_sums(&f, m, l.k)
                .into_iter()
                .zip(class_sums(&d, m, l.k))
                .map(|(a, b)| a * b)
                .collect();
            check_first_residue(&prod, &shared, residue, m, l.k);
        }
        let paper = NormsJob::try_new_arity(&[paper_mask(&s)], k, m).unwrap().finish();
        check_levels(&paper, &paper_mask(&s), m);
    }
}

/// Issue 12's check: the ternary 2-point interpolating scheme (rules `(1, 0), (2/3, 1/3),
/// (1/3, 2/3)`) has `D_k = 3^-k`, here up to the ternary cap `max_k0(3) = 13` (the residues of
/// the first six levels checked against the reference); so does the dual 2-point approximating
/// scheme.
#[test]
fn ternary_two_point_schemes_have_d_k_three_to_the_minus_k() {
    assert_eq!(max_k0(3), 13);
    for rules in ["1, 0; 2/3, 1/3; 1/3, 2/3", "5/6, 1/6; 1/2, 1/2; 1/6, 5/6"] {
        let s = MaryScheme::parse(rules).unwrap();
        let d = difference_mask(&s).unwrap();
        let k = if rules.starts_with('1') { 13 } else { 9 };
        let levels = NormsJob::try_new_arity(std::slice::from_ref(&d), k, 3)
            .unwrap()
            .finish();
        for l in &levels {
            let expect = BigRational::new(BigInt::one(), BigInt::from(3u64.pow(l.k as u32)));
            assert_eq!(l.sup[0], expect, "{rules}: D_{}", l.k);
            assert!(l.argmax[0] < 3u64.pow(l.k as u32));
        }
        check_levels(&levels[..6], &d, 3);
    }
}

/// Published ternary and quaternary schemes: the walk equals the reference, and the parts of a
/// split walk (arities 3-5, deep enough to split, 1-5 parts on 1-2 threads, merged in any
/// order) give exactly the unsplit walk, residues and shared products included.
#[test]
fn published_schemes_and_merged_parts_equal_the_unsplit_walk() {
    let published = [
        "1, 0; 2/3, 1/3; 1/3, 2/3",
        "10/27, 16/27, 1/27; 4/27, 19/27, 4/27; 1/27, 16/27, 10/27",
        // HIDS ternary 4-point at μ = 1/12.
        "0, 1, 0, 0; -5/72, 55/72, 25/72, -1/24; -1/24, 25/72, 55/72, -5/72",
        // DFH quaternary 4-point (cubic Lagrange at 1/8, 3/8, 5/8, 7/8).
        "-35/1024, 945/1024, 135/1024, -21/1024; -65/1024, 715/1024, 429/1024, -55/1024; \
         -55/1024, 429/1024, 715/1024, -65/1024; -21/1024, 135/1024, 945/1024, -35/1024",
        // A quinary scheme: the 5-ary linear B-spline (interpolating 2-point).
        "1, 0; 4/5, 1/5; 3/5, 2/5; 2/5, 3/5; 1/5, 4/5",
    ];
    for rules in published {
        let s = MaryScheme::parse(rules).unwrap();
        let m = s.arity();
        let (f, d) = (symbol(&s), difference_mask(&s).unwrap());
        let masks = vec![f.clone(), d.clone()];
        let small = levels(m, 8);
        let levels_small = NormsJob::try_new_arity(&masks, small, m).unwrap().finish();
        for l in &levels_small {
            assert_eq!(l.sup[0], sound_f(&s, l.k), "{rules}: F_{}", l.k);
            assert_eq!(l.sup[1], sound_d(&s, l.k).unwrap().0, "{rules}: D_{}", l.k);
        }
        // Past the split depth (more than 2^12 classes).
        let k = levels(m, 12) + 1;
        let job = || NormsJob::try_new_arity(&masks, k, m).unwrap();
        let whole = job().with_threads(1).finish();
        assert_eq!(job().with_threads(4).finish(), whole, "{rules}: 4 threads");
        assert_eq!(&whole[..small], &levels_small[..], "{rules}");
        for n in 1..=5 {
            let mut parts: Vec<Vec<LevelNorms>> = (0..n)
                .map(|i| job().part(i, n).unwrap().with_threads(1 + i % 2).finish())
                .collect();
            assert_eq!(
                merge_levels_arity(parts.clone(), m).unwrap(),
                whole,
                "{rules}: {n} parts"
            );
            parts.reverse();
            assert_eq!(
                merge_levels_arity(parts, m).unwrap(),
                whole,
                "{rules}: {n} parts reversed"
            );
        }
    }
}

/// m = 2 through the arity API is the binary walk, result for result.
#[test]
fn arity_two_is_the_binary_walk() {
    let d = vec![
        r(-1, 16),
        r(0, 1),
        r(9, 16),
        r(1, 1),
        r(9, 16),
        r(0, 1),
        r(-1, 16),
    ];
    let f = vec![r(1, 4), r(3, 4), r(3, 4), r(1, 4)];
    let masks = vec![f, d];
    for k in [5, 14] {
        let binary = NormsJob::new(&masks, k).finish();
        let arity = NormsJob::try_new_arity(&masks, k, 2).unwrap();
        assert_eq!(arity.total_nodes(), NormsJob::new(&masks, k).total_nodes());
        assert_eq!(arity.finish(), binary);
    }
}
