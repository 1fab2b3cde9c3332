//! Refine a closed polygon exactly (eq. 1) and watch its differences contract.
//!
//! `cargo run -p subdepth-core --example refine_measure`

use subdepth_core::refine::{Polygon, refine};
use subdepth_core::{BigRational, Scheme};

/// `‖Δf^k‖∞` for k = 0..=levels of Chaikin's scheme on the closed zig-zag 0, 1, 0, 1.
fn difference_norms(levels: usize) -> Result<Vec<BigRational>, Box<dyn std::error::Error>> {
    let chaikin = Scheme::preset("chaikin")?;
    let q = |n: i64| vec![BigRational::from_integer(n.into())];
    let zigzag = Polygon::new(vec![q(0), q(1), q(0), q(1)], true)?;
    Ok(refine(&chaikin, &zigzag, levels)?
        .iter()
        .map(Polygon::diff_norm)
        .collect())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    for (k, n) in difference_norms(6)?.iter().enumerate() {
        println!("level {k}: ‖Δf^{k}‖∞ = {n}");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use subdepth_core::BigRational;

    #[test]
    fn chaikin_halves_the_zigzag() {
        // By hand: Chaikin's new differences are Δ_i/2 and (Δ_i + Δ_{i+1})/4; on the zig-zag
        // (Δ = ±1 alternating) the largest is exactly half the old one at every level.
        let got = super::difference_norms(5).unwrap();
        let want: Vec<BigRational> = (0..=5)
            .map(|k| BigRational::new(1.into(), (1i64 << k).into()))
            .collect();
        assert_eq!(got, want);
    }
}
