//! The expression parser never panics or hangs, and agrees with exact arithmetic on random
//! well-formed input.

use num_bigint::BigInt;
use num_rational::BigRational;
use proptest::prelude::*;
use subdepth_core::expr::{Bindings, parse_expr};

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_text_never_panics(s in "\\PC{0,40}") {
        let _ = parse_expr(&s, &Bindings::new());
    }

    #[test]
    fn operator_soup_never_panics(s in "[0-9.eE+*/^()w -]{0,40}") {
        let mut b = Bindings::new();
        b.insert("w".into(), BigRational::new(1.into(), 16.into()));
        let _ = parse_expr(&s, &b);
    }

    /// `p/q ± r/s` typed as text gives the exact rational.
    #[test]
    fn fractions_are_exact(p in -10_000i64..10_000, q in 1i64..10_000, r in -10_000i64..10_000, s in 1i64..10_000) {
        let text = format!("{p}/{q} - ({r})/{s}");
        let expect = BigRational::new(BigInt::from(p), BigInt::from(q)) - BigRational::new(BigInt::from(r), BigInt::from(s));
        prop_assert_eq!(parse_expr(&text, &Bindings::new()).unwrap(), expect);
    }

    /// Decimals with exponents are read exactly: `m.f e x` = (m·10^len(f) + f) · 10^(x − len(f)).
    #[test]
    fn decimals_are_exact(m in 0u32..1000, f in 0u32..1000, x in -30i32..30) {
        let text = format!("{m}.{f:03}e{x}");
        let mantissa = BigInt::from(m) * 1000 + BigInt::from(f);
        let e = x - 3;
        let ten = BigInt::from(10);
        let expect = if e >= 0 {
            BigRational::from_integer(mantissa * ten.pow(e as u32))
        } else {
            BigRational::new(mantissa, ten.pow((-e) as u32))
        };
        prop_assert_eq!(parse_expr(&text, &Bindings::new()).unwrap(), expect);
    }
}

#[test]
fn huge_inputs_are_refused_quickly() {
    let b = Bindings::new();
    assert!(parse_expr("1e1000000", &b).is_err());
    assert!(parse_expr(&"(".repeat(100_000), &b).is_err());
    assert!(parse_expr(&"-".repeat(5000), &b).is_err());
    assert!(parse_expr("(2^1000)^1000", &b).is_err());
    assert!(parse_expr(&"9".repeat(20_000), &b).is_err());
    let long_product = vec!["999999999"; 2000].join("*");
    assert!(parse_expr(&long_product, &b).is_err());
}
