//! Verify a published constant: Table 1's `D_4` of the 3-point scheme (29) is exceeded by a
//! real polygon, refined exactly.
//!
//! `cargo run -p subdepth-core --example verify_published`

use subdepth_core::refine::refine;
use subdepth_core::worst_case::worst_polygon;
use subdepth_core::{BigRational, Mode, Scheme, curve_constants};

/// `(published D_4, what the worst-case polygon reaches after 4 steps)`.
fn check() -> Result<(BigRational, BigRational), Box<dyn std::error::Error>> {
    let dlm3 = Scheme::preset("dlm3")?;
    let published = curve_constants(&dlm3, Mode::Paper, 4)?[3].d.0.clone();
    let worst = worst_polygon(&dlm3, 4)?;
    let levels = refine(&dlm3, &worst.polygon, 4)?;
    let reached = levels[4].diff_norm() / levels[0].diff_norm();
    Ok((published, reached))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (published, reached) = check()?;
    println!("Table 1 prints D_4 = {published}; a real polygon reaches ‖Δf^4‖/‖Δf^0‖ = {reached}");
    if reached > published {
        println!("so the published constant is not an upper bound.");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn table_one_d4_is_exceeded() {
        let (published, reached) = super::check().unwrap();
        // docs/PAPER-FINDINGS.md: 1079/2048 printed, 39/64 attained.
        assert_eq!(published.to_string(), "1079/2048");
        assert_eq!(reached.to_string(), "39/64");
    }
}
