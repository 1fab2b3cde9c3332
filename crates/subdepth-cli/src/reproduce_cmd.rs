//! `subdepth reproduce`: the paper's Tables 1-12, published beside recomputed; with
//! `--paper ternary` the ternary paper's Tables 1-3 (as far as its copy goes).

use clap::{Args, ValueEnum};
use subdepth_core::reproduce::{TableReport, reproduce, reproduce_ternary};

use crate::output::print_json;
use crate::progress::Progress;

/// Arguments of `reproduce`.
#[derive(Args, Debug)]
pub(crate) struct ReproduceArgs {
    /// Only this table (1-12; with `--paper ternary`, 1-3).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=12))]
    pub(crate) table: Option<u32>,
    /// Which paper's tables: `seed` (the binary paper, Tables 1-12, the default) or `ternary`
    /// (Khan et al., Mathematics 2020, 8(5), 817: Tables 1-3 as far as its copy goes).
    #[arg(long, value_enum, default_value_t = Paper::Seed)]
    pub(crate) paper: Paper,
    /// Print one JSON object `{"tables": […]}`.
    #[arg(long)]
    pub(crate) json: bool,
}

/// The paper whose tables `reproduce` checks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum Paper {
    /// The seed paper (binary schemes, Tables 1-12).
    Seed,
    /// The ternary paper (Tables 1-3 of its available copy).
    Ternary,
}

pub(crate) fn run(a: &ReproduceArgs) -> Result<(), String> {
    if a.paper == Paper::Ternary {
        return run_ternary(a);
    }
    let which: Vec<u32> = a.table.map_or_else(|| (1..=12).collect(), |t| vec![t]);
    let mut bar = Progress::new("reproducing tables", which.len() as u64);
    let mut tables = Vec::new();
    for t in which {
        tables.extend(reproduce(Some(t)));
        bar.inc(1);
    }
    bar.finish();
    if a.json {
        let v = serde_json::json!({ "tables": tables });
        return print_json(&v);
    }
    for t in &tables {
        print_table(t);
        println!();
    }
    println!("Summary (✓ agrees, ✗ differs; depth tables under the best rounding rule)");
    for t in &tables {
        println!("Table {}: {}/{} cells", t.table, t.matched, t.cells);
    }
    Ok(())
}

/// `--paper ternary`: the ternary paper's tables, in the same layout.
fn run_ternary(a: &ReproduceArgs) -> Result<(), String> {
    if let Some(n) = a.table
        && n > 3
    {
        return Err(format!(
            "--paper ternary has Tables 1-3 (the available copy ends inside Table 3), not {n}"
        ));
    }
    let tables = reproduce_ternary(a.table);
    if a.json {
        let v = serde_json::json!({ "paper": "ternary", "tables": tables });
        return print_json(&v);
    }
    for t in &tables {
        print_table(t);
        println!();
    }
    println!(
        "Summary, ternary paper (✓ agrees, ✗ differs; depth tables under the best rounding rule, X = γβ fitted)"
    );
    for t in &tables {
        let part = if t.complete == Some(false) {
            " (the printed part)"
        } else {
            ""
        };
        println!("Table {}: {}/{} cells{part}", t.table, t.matched, t.cells);
    }
    Ok(())
}

fn mark(ok: bool) -> &'static str {
    if ok { "✓" } else { "✗" }
}

fn print_table(t: &TableReport) {
    let ternary = t.paper.as_deref() == Some("ternary");
    if ternary {
        println!("== Ternary paper, Table {}", t.table);
    } else {
        println!("== Table {}: {}", t.table, t.caption);
    }
    if !t.constants.is_empty() {
        if ternary {
            println!(
                "   published / recomputed (paper mode, as-written eq. 3 mask; agree within one unit of the last printed digit)"
            );
        } else {
            println!("   published / recomputed (paper mode, agree within 1e-5)");
        }
        for r in &t.constants {
            print!("   {:<22}", r.label);
            for ((p, v), m) in r.published.iter().zip(&r.recomputed).zip(&r.matched) {
                print!("  {p}/{:.5}{}", v.value(), mark(*m));
            }
            println!();
        }
        return;
    }
    let scheme = t.scheme.as_deref().unwrap_or("?");
    println!("   scheme {scheme}, ε = {}", t.eps.join(", "));
    for f in &t.fits {
        println!(
            "   rule {:<8} best {} = {} ≈ {:.5} (any in [{:.5}, {:.5}) matches as many): {}/{} cells",
            f.rule.as_str(),
            if ternary {
                "X = γβ"
            } else if t.table >= 8 {
                "ψ"
            } else {
                "β"
            },
            f.beta,
            f.beta.value(),
            f.beta_range[0],
            f.beta_range[1],
            f.matched,
            f.cells
        );
    }
    if let Some(best) = t.fits.iter().find(|f| Some(f.rule) == t.rule) {
        println!(
            "   published/recomputed with the {} rule (paper mode; k = blocks of k0 steps):",
            best.rule
        );
        for r in &best.rows {
            print!("   k0={} (D={:.5})", r.k0, r.constant.value());
            for ((p, v), m) in r.published.iter().zip(&r.recomputed).zip(&r.matched) {
                let v = v.map_or("-".to_string(), |v| v.to_string());
                print!("  {p}/{v}{}", mark(*m));
            }
            println!();
        }
    }
    if let Some(s) = &t.sound {
        println!(
            "   sound mode, same inputs (β = {} ≈ {:.5}; refinement steps, guaranteed):",
            s.beta,
            s.beta.value()
        );
        for r in &s.rows {
            print!("   k0={} (‖·‖={:.5})", r.k0, r.constant.value());
            for v in &r.steps {
                print!("  {}", v.map_or("no depth".to_string(), |v| v.to_string()));
            }
            println!();
        }
    }
}
