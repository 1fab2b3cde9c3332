//! The settings: K (a number field, applied on Enter or focus loss, with − and +, and a confirmation with the expected time
//! before an expensive walk), the mode, curves or surfaces, β and the ε values, each with its
//! error in a slot of its own.

use subdepth_core::Mode;
use subdepth_core::constants::{check_k0_for, max_k0};

use crate::app::{CalcApp, seconds};
use crate::help::{Topic, symbol_label};
use crate::jobs::binary_k;
use crate::model::{CONFIRM_K0, Kind};
use crate::widgets::{mark_error, message_slot, place};

impl CalcApp {
    /// Asks for K = `k`: at once when cheap, after a confirmation when `k ≥ CONFIRM_K0`.
    pub(crate) fn ask_k(&mut self, k: usize) {
        self.k_text = k.to_string();
        let m = self.settings.arity();
        if binary_k(k, m) >= CONFIRM_K0 && k > self.settings.k0 && k <= max_k0(m) {
            self.k_pending = Some(k);
        } else {
            self.k_pending = None;
            self.settings.k0 = k;
            self.k_text_for = Some(k);
        }
    }

    pub(crate) fn settings_ui(&mut self, ui: &mut egui::Ui) {
        // K: the text is what the user typed; the setting changes only when it is valid.
        if self.k_text_for != Some(self.settings.k0) {
            self.k_text = self.settings.k0.to_string();
            self.k_text_for = Some(self.settings.k0);
        }
        let mut k_error: Option<String> = None;
        let m = self.settings.arity();
        let cap = max_k0(m);
        ui.horizontal(|ui| {
            let label = symbol_label(ui, "K", "K (largest k0)", Topic::K);
            ui.label("(largest k0) =");
            let minus = ui.add_enabled(self.settings.k0 > 1, egui::Button::new("−"));
            minus.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Button, true, "K − 1"));
            place("K-minus", minus.rect);
            if minus.clicked() {
                let k = self.settings.k0 - 1;
                self.ask_k(k);
            }
            let field = ui
                .add(
                    egui::TextEdit::singleline(&mut self.k_text)
                        .id(egui::Id::unique("K"))
                        .desired_width(44.0),
                )
                .labelled_by(label.id);
            place("K", field.rect);
            let plus = ui.add_enabled(self.settings.k0 < cap, egui::Button::new("+"));
            plus.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Button, true, "K + 1"));
            place("K-plus", plus.rect);
            if plus.clicked() {
                let k = self.settings.k0 + 1;
                self.ask_k(k);
            }
            // The typed K applies when the edit is committed (Enter or focus loss), never on a
            // keystroke: typing "20" passes through "2", which must not start a walk.
            let committed = field.lost_focus();
            let typed = self.k_text.trim().parse::<usize>();
            match typed {
                Ok(k) if k != self.settings.k0 && Some(k) != self.k_pending => {
                    match check_k0_for(k, m) {
                        Ok(()) if committed => self.ask_k(k),
                        Ok(()) => {}
                        Err(e) => {
                            k_error = Some(format!(
                                "{e}: K = {k} is above the cap, nothing is computed for it"
                            ))
                        }
                    }
                }
                Ok(_) => {}
                Err(_) if self.k_text.trim().is_empty() => {}
                Err(_) => {
                    k_error = Some(format!(
                        "K must be a whole number from 1 to {cap} (got '{}')",
                        self.k_text.trim()
                    ))
                }
            }
            mark_error(ui, &field, k_error.is_some() || self.errors.k.is_some());
        });
        // One slot: the K error, or the confirmation of an expensive walk, or the cost.
        let len = self.settings.longest_rule();
        if let Some(k) = self.k_pending {
            let t = self.jobs.expected(k, m, len);
            ui.horizontal_wrapped(|ui| {
                let ok = ui.button(format!("Compute K = {k}"));
                place("K-confirm", ok.rect);
                if ok.clicked() {
                    self.settings.k0 = k;
                    self.k_pending = None;
                }
                let no = ui.button(format!("Keep K = {}", self.settings.k0));
                if no.clicked() {
                    self.k_pending = None;
                    self.k_text_for = None;
                }
            });
            let text = if m == 2 {
                format!(
                    "K = {k} walks 2^{} residue classes: about {} here (each +1 doubles it). It can be cancelled.",
                    k + 1,
                    seconds(t)
                )
            } else {
                format!(
                    "K = {k} walks about {m}^{k} residue classes: about {} here (each +1 multiplies it by {m}). It can be cancelled.",
                    seconds(t)
                )
            };
            message_slot(ui, 2, Some((&text, false)));
        } else {
            let err = k_error.or(self.errors.k.clone());
            let note = if m == 2 {
                format!(
                    "Each +1 doubles the time; K ≥ {CONFIRM_K0} asks first. The core's cap is {cap}."
                )
            } else {
                format!(
                    "Arity {m}: each +1 multiplies the time by {m}; the core's cap is {cap} ({m}^K classes at most 2^22)."
                )
            };
            let r = message_slot(
                ui,
                2,
                Some(match &err {
                    Some(e) => (e.as_str(), true),
                    None => (note.as_str(), false),
                }),
            );
            place("K-slot", r.rect);
            // The height of the confirmation's buttons, so that nothing below moves.
            ui.add_space(ui.spacing().interact_size.y + ui.spacing().item_spacing.y);
        }
        ui.horizontal_wrapped(|ui| {
            symbol_label(ui, "Mode:", "Mode:", Topic::Sound);
            let r = ui
                .radio_value(&mut self.settings.mode, Mode::Sound, "sound")
                .on_hover_text(Topic::Sound.text());
            place("mode-sound", r.rect);
            let r = ui
                .radio_value(&mut self.settings.mode, Mode::Paper, "paper")
                .on_hover_text(Topic::Paper.text());
            place("mode-paper", r.rect);
        });
        ui.horizontal_wrapped(|ui| {
            ui.label("Kind:");
            ui.radio_value(&mut self.settings.kind, Kind::Curve, "curve (D_k0)")
                .on_hover_text(Topic::D.text());
            ui.radio_value(
                &mut self.settings.kind,
                Kind::Surface,
                "surface (F_k0, G_k0)",
            )
            .on_hover_text(Topic::FG.text());
        });
        let from_polygon = self.settings.beta_from_polygon && self.settings.kind == Kind::Curve;
        ui.horizontal(|ui| {
            let label = symbol_label(
                ui,
                if self.settings.kind == Kind::Curve {
                    "β"
                } else {
                    "β_1 = β_2 = β_3"
                },
                "β",
                Topic::Beta,
            );
            ui.label("=");
            let field = ui
                .add_enabled(
                    !from_polygon,
                    egui::TextEdit::singleline(&mut self.settings.beta)
                        .id(egui::Id::unique("beta"))
                        .desired_width(110.0),
                )
                .labelled_by(label.id);
            mark_error(ui, &field, self.errors.beta.is_some());
            place("beta", field.rect);
            ui.small("in the units of the control points");
        });
        let beta_note =
            from_polygon.then_some("β is measured from the polygon of the Subdivision tab.");
        let r = message_slot(
            ui,
            2,
            self.errors
                .beta
                .as_deref()
                .map(|e| (e, true))
                .or(beta_note.map(|n| (n, false))),
        );
        place("beta-error", r.rect);
        ui.horizontal(|ui| {
            let label = symbol_label(ui, "ε", "ε values", Topic::Eps);
            ui.label("values:");
            let field = ui
                .add(
                    egui::TextEdit::singleline(&mut self.settings.eps)
                        .id(egui::Id::unique("eps"))
                        .desired_width(ui.available_width().min(260.0)),
                )
                .labelled_by(label.id);
            mark_error(ui, &field, self.errors.eps.is_some());
            place("eps", field.rect);
        });
        let r = message_slot(
            ui,
            2,
            Some(match &self.errors.eps {
                Some(e) => (e.as_str(), true),
                None => (
                    "Comma separated, e.g. 1e-3, 2^-20, 1/1000; in the units of the control points.",
                    false,
                ),
            }),
        );
        place("eps-error", r.rect);
    }
}
