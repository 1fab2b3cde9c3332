//! Output shared by the subcommands: one-line JSON and the scheme header of the human reports.

use subdepth_core::request::SchemeInfo;

/// Prints `v` as one line of JSON (the `--json` contract of every command).
pub(crate) fn print_json<T: serde::Serialize>(v: &T) -> Result<(), String> {
    println!("{}", serde_json::to_string(v).map_err(|e| e.to_string())?);
    Ok(())
}

/// The scheme header of a human-readable report: name (or `hand-typed`), parameters, rules.
pub(crate) fn print_scheme(info: &SchemeInfo) {
    match &info.name {
        Some(n) => println!("scheme: {n}"),
        None => println!("scheme: hand-typed"),
    }
    for (k, v) in &info.params {
        println!("  {k} = {v}");
    }
    match &info.rules {
        // Arity m > 2: every rule, and the arity.
        Some(rules) => {
            println!("  arity m = {}", info.arity);
            for (e, r) in rules.iter().enumerate() {
                println!("  a{e} = ({})", r.join(", "));
            }
        }
        None => {
            println!("  a0 = ({})", info.a0.join(", "));
            println!("  a1 = ({})", info.a1.join(", "));
        }
    }
}

/// The scheme as the flags that name it again: `--a0 '…' --a1 '…'` for a binary scheme,
/// `--rules '…; …; …'` for arity `m > 2`.
pub(crate) fn rule_flags(info: &SchemeInfo) -> String {
    info.rule_flags('\'')
}

/// The rate bracket of `constants` and `sweep` (core `rate`): `lower ≤ ρ ≤ upper`, rounded outward.
pub(crate) fn print_rate(b: &subdepth_core::rate::RateBracket, mode: subdepth_core::Mode) {
    println!();
    println!(
        "Rate (curves) [{mode} mode]: {:.6} ≤ ρ ≤ {:.6}   (ρ = lim D_k^(1/k): the contraction per step no k0 can beat)",
        b.lower.value(),
        b.upper.value()
    );
    println!(
        "  above: min_k D_k^(1/k) at k = {} (D_{} = {}), rounded up to {}",
        b.upper_k, b.upper_k, b.upper_d, b.upper
    );
    match &b.lower_word {
        Some(w) => println!(
            "  below: ρ(T_w)^(1/|w|) for the class-map product w = {w}, from the exact trace of T_w^{} (words up to length {}), rounded down",
            b.power, b.max_len
        ),
        None => println!(
            "  below: 0 (every trace of the products up to length {} vanished)",
            b.max_len
        ),
    }
}
