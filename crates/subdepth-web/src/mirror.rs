//! The DOM mirror of the results: the same tables the canvas shows, as plain HTML (one
//! `<table>` per result with a `<caption>`), for screen readers, copy-paste and the text view.
//! Built from the app's state only; the web module writes it into the page.

use crate::app::CalcApp;
use crate::export::{self, Table};
use crate::jobs::Phase;

/// Escapes text for HTML.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn table_html(id: &str, t: &Table) -> String {
    let mut out = format!(
        "<table id=\"mirror-{id}\"><caption>{}</caption><thead><tr>",
        escape(&t.caption)
    );
    for c in &t.columns {
        out.push_str(&format!(
            "<th scope=\"col\" title=\"{}\">{}</th>",
            escape(c.topic.text()),
            escape(&c.name)
        ));
    }
    out.push_str("</tr></thead><tbody>");
    for r in &t.rows {
        out.push_str("<tr>");
        for (i, c) in r.iter().enumerate() {
            if i == 0 {
                out.push_str(&format!("<th scope=\"row\">{}</th>", escape(c)));
            } else {
                out.push_str(&format!("<td>{}</td>", escape(c)));
            }
        }
        out.push_str("</tr>");
    }
    out.push_str("</tbody></table>");
    out
}

fn phase_text<T>(what: &str, p: &Phase<'_, T>) -> Option<String> {
    match p {
        Phase::Idle => Some(format!("No {what} yet.")),
        Phase::Running(pr, _) => Some(format!(
            "Computing the {what}: {:.0} %.",
            pr.fraction * 100.0
        )),
        Phase::Failed(e) => Some(format!("No {what}: {e}")),
        Phase::Cancelled(_) => Some(format!("The {what} was cancelled.")),
        Phase::Done(..) => None,
    }
}

/// The mirror's HTML: a status line (`role="status"`), the field errors, the constants table
/// and the depth table of what the canvas shows.
pub fn html(app: &CalcApp) -> String {
    let mut out = String::from("<h2>subdepth results</h2>");
    let mut notes = Vec::new();
    let e = app.field_errors();
    for m in
        e.a0.iter()
            .chain(&e.a1)
            .chain(e.more.iter().flatten())
            .flatten()
    {
        notes.push(m.clone());
    }
    notes.extend(e.params.values().cloned());
    notes.extend(
        [&e.rules, &e.beta, &e.eps, &e.k]
            .into_iter()
            .flatten()
            .cloned(),
    );
    let c = app.jobs.constants();
    let d = app.jobs.depth();
    notes.extend(phase_text("constants table", &c));
    notes.extend(phase_text("depth table", &d));
    out.push_str("<div role=\"status\">");
    for n in &notes {
        out.push_str(&format!("<p>{}</p>", escape(n)));
    }
    out.push_str("</div>");
    // The rows shown: the final tables, or the rows finished so far.
    if let Some(r) = c.rows() {
        out.push_str(&table_html(
            "constants",
            &export::constants_table(r, app.settings.kind),
        ));
    }
    if let Some(r) = d.rows() {
        out.push_str(&table_html("depth", &export::depth_table(r)));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mirror_holds_the_shown_tables() {
        let mut app = CalcApp::default();
        while app.tick() {}
        let h = html(&app);
        assert!(h.contains("<table id=\"mirror-constants\">"), "{h}");
        assert!(h.contains("<td>1/32</td>"), "D_5 of Chaikin");
        assert!(h.contains("<table id=\"mirror-depth\">"));
        assert!(h.contains("<th scope=\"col\" title=\"ε: "));
        app.settings.beta = "abc".into();
        while app.tick() {}
        let h = html(&app);
        assert!(
            h.contains("beta &#39;abc&#39;") || h.contains("beta 'abc'"),
            "{h}"
        );
        assert!(!h.contains("mirror-depth"));
    }
}
