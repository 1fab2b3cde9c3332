//! `subdepth schemes`: the presets, their rules and equations, and the arity of each (the text
//! lists `arity: m` and the rules `a2 …` for `m > 2`, so a binary preset's lines are as before;
//! the JSON has `"arity"` and `"rules"` for every preset).

use crate::args::SchemesArgs;
use subdepth_core::presets::all_presets;

pub(crate) fn run(a: &SchemesArgs) -> Result<(), String> {
    if a.json {
        let list: Vec<serde_json::Value> = all_presets()
            .map(|p| {
                serde_json::json!({
                    "name": p.name,
                    "title": p.title,
                    "source": p.source,
                    "a0": p.a0,
                    "a1": p.a1,
                    "arity": p.arity(),
                    "rules": p.rule_texts(),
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
    for p in all_presets() {
        println!("{:<10} {}", p.name, p.title);
        println!("{:<10} source: {}", "", p.source);
        if p.arity() > 2 {
            println!("{:<10} arity: {}", "", p.arity());
        }
        for (e, rule) in p.rule_texts().iter().enumerate() {
            println!("{:<10} a{e} = ({})", "", rule.join(", "));
        }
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
