//! The constants `D_k0` (eq. 15) of a hand-typed mask, in both modes.
//!
//! `cargo run -p subdepth-core --example typed_mask`

use subdepth_core::{Mode, Pad, Scheme, SchemeError, curve_constants};

/// One row: `k0`, the paper's `D_k0`, the sound `D_k0`.
type Row = (usize, String, String);

/// The rows of the 3-point scheme (29), typed by hand.
fn rows() -> Result<Vec<Row>, Box<dyn std::error::Error>> {
    let s = Scheme::from_rules_with("0, 1/2, 1/2", "1/8, 3/4, 1/8", &[], Pad::Refuse)?;
    let paper = curve_constants(&s, Mode::Paper, 5)?;
    let sound = curve_constants(&s, Mode::Sound, 5)?;
    Ok(paper
        .iter()
        .zip(&sound)
        .map(|(p, q)| (p.k0, p.d.to_string(), q.d.to_string()))
        .collect())
}

/// A typing mistake is an error naming the rule, the entry and the column.
fn typo() -> SchemeError {
    Scheme::from_rules("0, 1/2, 1/2", "1/8, 3/4, 1/8 +").unwrap_err()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    println!("k0  paper D_k0       sound D_k0");
    for (k0, paper, sound) in rows()? {
        println!("{k0:<3} {paper:<16} {sound}");
    }
    println!("a typo: {}", typo());
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn matches_the_paper_and_the_findings() {
        let rows = super::rows().unwrap();
        // Table 1 (paper) and docs/PAPER-FINDINGS.md (the true operator's norms).
        let paper: Vec<&str> = rows.iter().map(|r| r.1.as_str()).collect();
        assert_eq!(paper, ["3/2", "33/32", "213/256", "1079/2048", "2997/8192"]);
        let sound: Vec<&str> = rows.iter().map(|r| r.2.as_str()).collect();
        assert_eq!(sound, ["3/2", "1", "13/16", "39/64", "121/256"]);
        assert!(super::typo().to_string().starts_with("a1[2]: "));
    }
}
