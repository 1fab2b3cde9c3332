//! The tables as text to copy: CSV, LaTeX (booktabs) and JSON. Values are the core's exact
//! strings and its `f64` views; nothing is recomputed here.

use subdepth_core::request::ConstantsReport;

use crate::model::Kind;

/// A table as header and rows of cells (exact and decimal columns side by side).
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// Caption: what and in which mode.
    pub caption: String,
    /// Column titles (plain text).
    pub header: Vec<String>,
    /// Column titles for LaTeX (math).
    pub latex_header: Vec<String>,
    /// The cells.
    pub rows: Vec<Vec<String>>,
}

/// The decimal view of a value, as the tables show it.
pub fn decimal(v: f64) -> String {
    if v == 0.0 || (1e-4..1e6).contains(&v.abs()) {
        format!("{v:.6}")
    } else {
        format!("{v:.6e}")
    }
}

/// The constants table of `report` for curves or surfaces.
pub fn constants_table(report: &ConstantsReport, kind: Kind) -> Table {
    let mode = report.mode.as_str();
    match kind {
        Kind::Curve => Table {
            caption: format!("D_k0 (Lemma 1, eq. 15), {mode} mode"),
            header: vec![
                "k0".into(),
                format!("D_k0 exact ({mode})"),
                format!("D_k0 ({mode})"),
            ],
            latex_header: vec![
                "$k_0$".into(),
                format!("$D_{{k_0}}$ exact ({mode})"),
                format!("$D_{{k_0}}$ ({mode})"),
            ],
            rows: report
                .curve
                .iter()
                .map(|c| vec![c.k0.to_string(), c.d.exact_string(), decimal(c.d.value())])
                .collect(),
        },
        Kind::Surface => Table {
            caption: format!("F_k0, G_k0 and their constant (Lemma 2, eqs. 21-22), {mode} mode"),
            header: vec![
                "k0".into(),
                format!("F_k0 ({mode})"),
                format!("G_k0 ({mode})"),
                format!("FG exact ({mode})"),
                format!("FG ({mode})"),
            ],
            latex_header: vec![
                "$k_0$".into(),
                format!("$F_{{k_0}}$ ({mode})"),
                format!("$G_{{k_0}}$ ({mode})"),
                format!("$F_{{k_0}}G_{{k_0}}$ exact ({mode})"),
                format!("$F_{{k_0}}G_{{k_0}}$ ({mode})"),
            ],
            rows: report
                .surface
                .iter()
                .map(|c| {
                    vec![
                        c.k0.to_string(),
                        c.f.exact_string(),
                        c.g.exact_string(),
                        c.fg.exact_string(),
                        decimal(c.fg.value()),
                    ]
                })
                .collect(),
        },
    }
}

/// The depth table of `view`: rows k0, columns ε; paper-mode cells show `k × k0 = steps`.
pub fn depth_table(view: &crate::adapter::DepthView) -> Table {
    let mode = view.mode.as_str();
    let eps: Vec<String> = view
        .rows
        .first()
        .map(|r| r.depths.iter().map(|c| c.eps.clone()).collect())
        .unwrap_or_default();
    let mut header = vec!["k0".to_string(), format!("constant ({mode})")];
    header.extend(eps.iter().map(|e| format!("ε = {e}")));
    let mut latex_header = vec!["$k_0$".to_string(), format!("constant ({mode})")];
    latex_header.extend(eps.iter().map(|e| format!("$\\varepsilon = {e}$")));
    let rows = view
        .rows
        .iter()
        .map(|r| {
            let mut row = vec![r.k0.to_string(), r.constant.clone()];
            row.extend(r.depths.iter().map(|c| match (c.k, c.steps) {
                (Some(k), Some(steps)) if mode == "paper" => format!("{k} × {} = {steps}", r.k0),
                (_, Some(steps)) => steps.to_string(),
                _ => "—".to_string(),
            }));
            row
        })
        .collect();
    Table {
        caption: format!(
            "Subdivision depth (refinement steps), {mode} mode, γ = {}, β = {}",
            view.gamma, view.beta
        ),
        header,
        latex_header,
        rows,
    }
}

fn csv_cell(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// RFC 4180 CSV with a header line.
pub fn to_csv(t: &Table) -> String {
    let mut out = String::new();
    for line in std::iter::once(&t.header).chain(&t.rows) {
        out.push_str(
            &line
                .iter()
                .map(|c| csv_cell(c))
                .collect::<Vec<_>>()
                .join(","),
        );
        out.push('\n');
    }
    out
}

fn latex_escape(s: &str) -> String {
    s.replace('\\', "\\textbackslash{}")
        .replace('_', "\\_")
        .replace('%', "\\%")
        .replace('&', "\\&")
        .replace('#', "\\#")
}

/// A LaTeX `table` with booktabs rules; exact fractions as `p/q` in math mode.
pub fn to_latex(t: &Table) -> String {
    let cols = "r".repeat(t.header.len());
    let mut out = String::new();
    out.push_str("% \\usepackage{booktabs}\n\\begin{table}\n\\centering\n");
    out.push_str(&format!("\\caption{{{}}}\n", latex_escape(&t.caption)));
    out.push_str(&format!("\\begin{{tabular}}{{{cols}}}\n\\toprule\n"));
    out.push_str(&t.latex_header.join(" & "));
    out.push_str(" \\\\\n\\midrule\n");
    for r in &t.rows {
        let cells: Vec<String> = r.iter().map(|c| format!("${c}$")).collect();
        out.push_str(&cells.join(" & "));
        out.push_str(" \\\\\n");
    }
    out.push_str("\\bottomrule\n\\end{tabular}\n\\end{table}\n");
    out
}

/// The report as pretty JSON (the shape of `subdepth constants --json`).
pub fn to_json(report: &ConstantsReport) -> String {
    serde_json::to_string_pretty(report).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;
    use subdepth_core::request::ConstantsRequest;

    fn chaikin() -> ConstantsReport {
        serde_json::from_str::<ConstantsRequest>(r#"{"scheme": "chaikin", "k0": 3}"#)
            .unwrap()
            .run()
            .unwrap()
    }

    #[test]
    fn csv_and_latex() {
        let t = constants_table(&chaikin(), Kind::Curve);
        let csv = to_csv(&t);
        assert_eq!(
            csv,
            "k0,D_k0 exact (sound),D_k0 (sound)\n1,1/2,0.500000\n2,1/4,0.250000\n3,1/8,0.125000\n"
        );
        let tex = to_latex(&t);
        assert!(tex.contains("\\toprule") && tex.contains("\\bottomrule"));
        assert!(tex.contains("$2$ & $1/4$ & $0.250000$ \\\\"), "{tex}");
        assert!(tex.contains("sound mode"));
        let s = constants_table(&chaikin(), Kind::Surface);
        assert_eq!(s.rows.len(), 3);
        assert!(to_json(&chaikin()).contains("\"mode\": \"sound\""));
    }
}
