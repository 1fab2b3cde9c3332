//! `subdepth schemes`: the presets, their rules and equations.

use crate::args::SchemesArgs;
use subdepth_core::presets::PRESETS;

pub(crate) fn run(a: &SchemesArgs) -> Result<(), String> {
    if a.json {
        let list: Vec<serde_json::Value> = PRESETS
            .iter()
            .map(|p| {
                serde_json::json!({
                    "name": p.name,
                    "title": p.title,
                    "source": p.source,
                    "a0": p.a0,
                    "a1": p.a1,
                    "params": p.params.iter().map(|q| serde_json::json!({
                        "name": q.name, "default": q.default, "doc": q.doc
                    })).collect::<Vec<_>>(),
                })
            })
            .collect();
        println!(
            "{}",
            serde_json::to_string_pretty(&list).map_err(|e| e.to_string())?
        );
        return Ok(());
    }
    for p in PRESETS {
        println!("{:<10} {}", p.name, p.title);
        println!("{:<10} source: {}", "", p.source);
        println!("{:<10} a0 = ({})", "", p.a0.join(", "));
        println!("{:<10} a1 = ({})", "", p.a1.join(", "));
        for q in p.params {
            println!(
                "{:<10} parameter {} = {} ({})",
                "", q.name, q.default, q.doc
            );
        }
        println!();
    }
    Ok(())
}
