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
    println!("  a0 = ({})", info.a0.join(", "));
    println!("  a1 = ({})", info.a1.join(", "));
}
