//! Tests of the rate bracket: the class maps are the walk (binary and arity m), roots round
//! outward, Lyndon word counts.
use super::*;
use crate::convolution::{class_coefficients, sup_norms};

fn q(n: i64, d: i64) -> BigRational {
    BigRational::new(n.into(), d.into())
}

fn apply(m: &[Vec<BigRational>], v: &[BigRational]) -> Vec<BigRational> {
    m.iter()
        .map(|row| row.iter().zip(v).map(|(a, b)| a * b).sum())
        .collect()
}

/// The matrices are the walk's maps: column 0 of `T_w` is the class `r(w)` of level `|w|`
/// (`class_coefficients`), and the largest column sum over all words of length k is `D_k`.
#[test]
fn products_are_the_walk() {
    let d = vec![
        q(-3, 16),
        q(1, 2),
        q(9, 16),
        q(1, 4),
        q(-1, 8),
        q(0, 1),
        q(-1, 32),
    ];
    let maps = class_maps(&d);
    let l = d.len();
    let norms = sup_norms(&d, 5);
    for k in 1..=5usize {
        let mut best = BigRational::zero();
        for r in 0..(1u64 << k) {
            let mut cols: Vec<Vec<BigRational>> = (0..l)
                .map(|p| {
                    (0..l)
                        .map(|i| if i == p { q(1, 1) } else { q(0, 1) })
                        .collect()
                })
                .collect();
            for level in 0..k {
                let e = ((r >> level) & 1) as usize;
                for c in &mut cols {
                    *c = apply(&maps[e], c);
                }
            }
            let mut class = class_coefficients(&d, k, r);
            class.resize(l, q(0, 1));
            assert_eq!(cols[0], class, "k={k} r={r}");
            for c in &cols {
                let s: BigRational = c.iter().map(|x| x.abs()).sum();
                if s > best {
                    best = s;
                }
            }
        }
        assert_eq!(best, norms[k - 1], "k={k}");
    }
}

/// The same for arity 3 and 4, against full polynomial products `Π_{i<k} d(z^{m^i})`:
/// column 0 of `T_w` (`e_1` the lowest base-m digit of `r`) is the class `r mod m^k`, and
/// the largest column sum over the words of length `k` is `D_k`.
#[test]
fn products_are_the_walk_of_arity_m() {
    for (m, d) in [
        (
            3usize,
            vec![
                q(1, 9),
                q(-2, 9),
                q(1, 3),
                q(2, 3),
                q(1, 9),
                q(0, 1),
                q(-1, 9),
            ],
        ),
        (
            4,
            vec![
                q(1, 4),
                q(1, 2),
                q(-1, 8),
                q(1, 8),
                q(1, 4),
                q(0, 1),
                q(-1, 4),
                q(1, 8),
            ],
        ),
    ] {
        let maps = class_maps_of_arity(&d, m);
        let l = d.len();
        for k in 1..=3usize {
            // C^{[k]} by full products.
            let mut c = vec![q(1, 1)];
            let mut stride = 1;
            for _ in 0..k {
                let mut out = vec![q(0, 1); c.len() + (l - 1) * stride];
                for (i, ci) in c.iter().enumerate() {
                    for (n, dn) in d.iter().enumerate() {
                        out[i + n * stride] += ci * dn;
                    }
                }
                c = out;
                stride *= m;
            }
            let big = stride;
            let mut best_full = q(0, 1);
            let mut best_maps = q(0, 1);
            for r in 0..big {
                let mut class: Vec<BigRational> = c.iter().skip(r).step_by(big).cloned().collect();
                let sum: BigRational = class.iter().map(|x| x.abs()).sum();
                best_full = best_full.max(sum);
                let mut cols: Vec<Vec<BigRational>> = (0..l)
                    .map(|p| {
                        (0..l)
                            .map(|i| if i == p { q(1, 1) } else { q(0, 1) })
                            .collect()
                    })
                    .collect();
                let mut digits = r;
                for _ in 0..k {
                    let e = digits % m;
                    digits /= m;
                    for col in &mut cols {
                        *col = apply(&maps[e], col);
                    }
                }
                class.resize(l, q(0, 1));
                assert_eq!(cols[0], class, "m={m} k={k} r={r}");
                for col in &cols {
                    best_maps = best_maps.max(col.iter().map(|x| x.abs()).sum());
                }
            }
            assert_eq!(best_maps, best_full, "m={m} k={k}");
        }
    }
}

#[test]
fn roots_round_outward() {
    let two = q(2, 1);
    let lo = root_down(&two, 2);
    let hi = root_up(&two, 2);
    assert!(&lo * &lo <= two && two <= &hi * &hi);
    assert!(hi.clone() - lo < q(1, 1 << 30));
    assert_eq!(root_up(&q(1, 4), 2), q(1, 2));
    assert_eq!(root_down(&q(1, 4), 2), q(1, 2));
}

#[test]
fn lyndon_words_count() {
    // Necklace counts of aperiodic binary words: 2, 1, 2, 3, 6.
    let w = lyndon_words(5);
    let count = |j: usize| w.iter().filter(|x| x.len() == j).count();
    assert_eq!((1..=5).map(count).collect::<Vec<_>>(), [2, 1, 2, 3, 6]);
}
