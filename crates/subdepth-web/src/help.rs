//! Explanations: the "what this computes" text, one tooltip per symbol and column header (each
//! citing the equation or theorem it comes from), and mathematical notation with real sub- and
//! superscripts (`D_{k0}`, `‖F^{k+1} − F^k‖∞`) laid out with egui's `LayoutJob`.

use egui::text::{LayoutJob, TextFormat};

/// A symbol or header the page explains.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Topic {
    /// The rules a0, a1.
    Rules,
    /// A parameter such as w.
    Param,
    /// K, the largest k0.
    K,
    /// k0.
    K0,
    /// `D_k0`.
    D,
    /// `F_k0`, `G_k0`.
    FG,
    /// β.
    Beta,
    /// γ.
    Gamma,
    /// ε.
    Eps,
    /// The depth (refinement steps).
    Depth,
    /// Sound mode.
    Sound,
    /// Paper mode.
    Paper,
    /// ‖Δf^k‖∞.
    DiffNorm,
    /// ‖F^{k+1} − F^k‖∞.
    StepNorm,
    /// γ‖Δf^k‖∞.
    StepBound,
}

impl Topic {
    /// The explanation, with its source in the paper.
    pub fn text(self) -> &'static str {
        match self {
            Topic::Rules => {
                "Eq. (1): the refined points are f^{k+1}_{2i} = Σ_j a0[j] f^k_{i+j} (even rule) and f^{k+1}_{2i+1} = Σ_j a1[j] f^k_{i+j} (odd rule). Eq. (2): each rule sums to 1. A scheme of arity m (ternary m = 3, quaternary m = 4, …) has m rules a0 … a(m−1): f^{k+1}_{m i + e} = Σ_j a_e[j] f^k_{i+j}; the walk then visits m^k residue classes per level."
            }
            Topic::Param => {
                "A free parameter of the preset's rules (eqs. 31-32: the tension w). The slider explores the preset's range; the text is the exact value used."
            }
            Topic::K => {
                "The largest k0 computed: rows k0 = 1..K. The walk visits 2^(K+1) residue classes, so each +1 doubles the time."
            }
            Topic::K0 => {
                "k0: the number of convolutions of the difference mask (eqs. 8-15); Theorems 2-3 take k0 refinement steps at a time."
            }
            Topic::D => {
                "D_{k0} (Lemma 1, eq. 15): the contraction factor of k0 steps, ||Δf^{k+k0}||∞ ≤ D_{k0} ||Δf^k||∞. Below 1 it yields a depth."
            }
            Topic::FG => {
                "F_{k0}, G_{k0} (Lemma 2, eqs. 16-22): the contraction factors of the tensor-product surface in its two directions."
            }
            Topic::Beta => {
                "β (Theorem 1): the largest difference ||Δf^0||∞ between neighbouring control points, in the units of the control points. Surfaces: β1 = β2 = β3 (Theorem 4)."
            }
            Topic::Gamma => {
                "γ (Theorem 1): ||F^{k+1} − F^k||∞ ≤ γ ||Δf^k||∞ — how far one refinement step moves the polygon, per unit of difference."
            }
            Topic::Eps => {
                "ε: the allowed distance between the refined polygon and the limit curve, in the units of the control points (Theorems 1-3)."
            }
            Topic::Depth => {
                "The subdivision depth (Theorems 1-6): the number of refinement steps after which the polygon is within ε of the limit."
            }
            Topic::Sound => {
                "Sound mode: the norms of the true difference operator; every depth is a valid upper bound (the default)."
            }
            Topic::Paper => {
                "Paper mode: the paper's formulas exactly, reproducing Tables 1-12; for k0 ≥ 2 these are not always bounds."
            }
            Topic::DiffNorm => {
                "||Δf^k||∞: the largest difference between neighbouring points of level k, measured on the polygon drawn."
            }
            Topic::StepNorm => {
                "||F^{k+1} − F^k||∞: how far level k+1 is from level k (as piecewise-linear curves), measured."
            }
            Topic::StepBound => {
                "γ||Δf^k||∞: Theorem 1's bound on the measured step; the measured value never exceeds it."
            }
        }
    }

    /// The symbol, in [`math`] notation.
    pub fn symbol(self) -> &'static str {
        match self {
            Topic::Rules => "a_0, a_1",
            Topic::Param => "w",
            Topic::K => "K",
            Topic::K0 => "k_0",
            Topic::D => "D_{k_0}",
            Topic::FG => "F_{k_0} G_{k_0}",
            Topic::Beta => "β",
            Topic::Gamma => "γ",
            Topic::Eps => "ε",
            Topic::Depth => "depth",
            Topic::Sound => "sound",
            Topic::Paper => "paper",
            Topic::DiffNorm => "‖Δf^k‖_∞",
            Topic::StepNorm => "‖F^{k+1} − F^k‖_∞",
            Topic::StepBound => "γ‖Δf^k‖_∞",
        }
    }
}

/// The panel text: what the page computes, in five sentences.
pub const ABOUT: &str = "A binary subdivision scheme refines a polygon again and again (eq. 1); the polygons converge to a limit curve or surface. \
This page computes, exactly, how many refinement steps are enough to be within ε of the limit — the subdivision depth (Theorems 1-6). \
1. Pick a preset or type the two rules a0, a1. 2. Set β, the largest difference between neighbouring control points, and the ε values (both in the units of the control points). \
3. Read the constants D_{k0} (Lemma 1) and the depth table; every number says its mode: sound (valid bounds, the default) or paper (the published tables). \
Hover or tap any symbol or column header for its definition.";

/// Lays out `text` with sub- and superscripts: `x_1`, `x_{k0}`, `x^2`, `x^{k+1}` (one character
/// or a braced group), in `size` points and `color`.
pub fn math(text: &str, size: f32, color: egui::Color32) -> LayoutJob {
    let mut job = LayoutJob::default();
    let normal = TextFormat {
        font_id: egui::FontId::proportional(size),
        color,
        ..Default::default()
    };
    let script = |raise: bool| TextFormat {
        font_id: egui::FontId::proportional((size * 0.72).round()),
        color,
        valign: if raise {
            egui::Align::TOP
        } else {
            egui::Align::BOTTOM
        },
        ..Default::default()
    };
    // The bundled font has no '‖': two tight '|' instead.
    let text = text.replace('‖', "||");
    let chars: Vec<char> = text.chars().collect();
    let mut i = 0;
    let mut run = String::new();
    while i < chars.len() {
        let c = chars[i];
        if (c == '_' || c == '^') && i + 1 < chars.len() {
            if !run.is_empty() {
                job.append(&std::mem::take(&mut run), 0.0, normal.clone());
            }
            let (group, next) = if chars[i + 1] == '{' {
                let end = chars[i + 2..]
                    .iter()
                    .position(|&x| x == '}')
                    .map(|p| i + 2 + p)
                    .unwrap_or(chars.len());
                (
                    chars[i + 2..end.min(chars.len())]
                        .iter()
                        .collect::<String>(),
                    end + 1,
                )
            } else {
                (chars[i + 1].to_string(), i + 2)
            };
            // A script inside a script (`D_{k_0}`) is set at the same script level: `k0`.
            job.append(&group.replace(['_', '^'], ""), 0.0, script(c == '^'));
            i = next;
        } else {
            run.push(c);
            i += 1;
        }
    }
    if !run.is_empty() {
        job.append(&run, 0.0, normal);
    }
    job
}

/// `text` in [`math`] notation as plain text for accessible names and copying: braces dropped
/// (`D_{k_0}` → `D_k0`, `‖Δf^k‖_∞` → `‖Δf^k‖∞`).
pub fn plain(text: &str) -> String {
    let mut out = String::new();
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '_' | '^' => {
                out.push(c);
                if chars.peek() == Some(&'{') {
                    chars.next();
                    for d in chars.by_ref() {
                        if d == '}' {
                            break;
                        }
                        if d != '_' {
                            out.push(d);
                        }
                    }
                }
            }
            _ => out.push(c),
        }
    }
    out.replace("_∞", "∞")
}

/// A label in [`math`] notation whose accessible name is `name`, with the topic's tooltip on
/// hover; a click (or tap) reports the topic so that the page can pin the explanation.
pub fn symbol_label(ui: &mut egui::Ui, notation: &str, name: &str, topic: Topic) -> egui::Response {
    let size = ui
        .style()
        .text_styles
        .get(&egui::TextStyle::Body)
        .map(|f| f.size)
        .unwrap_or(15.0);
    let color = ui.visuals().text_color();
    let job = math(notation, size, color);
    let resp = ui
        .add(egui::Label::new(job).sense(egui::Sense::click()))
        .on_hover_text(topic.text());
    let name = name.to_string();
    resp.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Label, true, &name));
    resp
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scripts_are_laid_out_apart() {
        let job = math("‖F^{k+1} − F^k‖_∞", 15.0, egui::Color32::WHITE);
        let texts: Vec<&str> = job
            .sections
            .iter()
            .map(|s| &job.text[s.byte_range.start.0..s.byte_range.end.0])
            .collect();
        assert_eq!(texts, ["||F", "k+1", " − F", "k", "||", "∞"]);
        assert_eq!(job.sections[1].format.valign, egui::Align::TOP);
        assert_eq!(job.sections[5].format.valign, egui::Align::BOTTOM);
        assert_eq!(plain("D_{k_0}"), "D_k0");
        let d = math("D_{k_0}", 15.0, egui::Color32::WHITE);
        assert_eq!(&d.text, "Dk0");
        assert_eq!(plain("‖F^{k+1} − F^k‖_∞"), "‖F^k+1 − F^k‖∞");
    }
}
