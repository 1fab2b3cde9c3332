//! The scheme editor: preset, parameters (a slider over the preset's range plus the exact
//! text), and the two rules, one field per coefficient with a fixed widget id, so that editing
//! a preset's rule keeps focus and moves nothing.

use subdepth_core::exact::to_f64;
use subdepth_core::expr::parse_value;
use subdepth_core::presets::all_presets;

use crate::app::CalcApp;
use crate::help::{Topic, symbol_label};
use crate::widgets::{mark_error, message_slot, place};

/// The slider range of a parameter: the preset's metadata, else −1..1.
pub fn param_range(preset: Option<&str>, name: &str) -> (f64, f64) {
    all_presets()
        .find(|p| Some(p.name) == preset)
        .and_then(|p| p.params.iter().find(|q| q.name == name))
        .and_then(|q| {
            let lo = parse_value(q.range.0).ok()?;
            let hi = parse_value(q.range.1).ok()?;
            Some((to_f64(&lo), to_f64(&hi)))
        })
        .unwrap_or((-1.0, 1.0))
}

/// A short exact decimal for a slider value (4 significant decimals after the point).
pub fn short_decimal(x: f64) -> String {
    let s = format!("{x:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s.is_empty() || s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

/// The largest arity the editor offers (the core takes any; the walk's cap on `K` falls
/// with `m`, to 7 at `m = 8`).
pub const MAX_ARITY: usize = 6;

/// `2 (binary)`, `3 (ternary)`, …
fn arity_name(m: usize) -> String {
    let word = match m {
        2 => "binary",
        3 => "ternary",
        4 => "quaternary",
        5 => "quinary",
        6 => "senary",
        _ => "m-ary",
    };
    format!("{m} ({word})")
}

/// The narrowest rule entry: its label (`a0[12]`) and a field wide enough for `-1/16 - 3w`.
const RULE_BLOCK_WIDTH: f32 = 120.0;

/// The widest a rule entry grows for a long coefficient (`-1/18 - mu/6`), before the pane's
/// width caps it.
const RULE_BLOCK_MAX: f32 = 300.0;

/// The block width of the rules' entries: wide enough for the widest label (`a2[11]`, small
/// text) beside the longest entry of `rules` (body text, with the field's margins), from
/// [`RULE_BLOCK_WIDTH`] to [`RULE_BLOCK_MAX`] and at most `room`.
fn rule_block_width(ui: &egui::Ui, rules: &[&[String]], room: f32) -> f32 {
    let style = ui.style();
    let (body, small) = (
        egui::TextStyle::Body.resolve(style),
        egui::TextStyle::Small.resolve(style),
    );
    let longest = rules.iter().map(|r| r.len()).max().unwrap_or(1);
    let label = format!(
        "a{}[{}]",
        rules.len().saturating_sub(1),
        longest.saturating_sub(1)
    );
    let (label, widest) = ui.ctx().fonts_mut(|f| {
        let mut width = |t: &str, font: &egui::FontId| {
            f.layout_no_wrap(t.to_owned(), font.clone(), egui::Color32::WHITE)
                .size()
                .x
        };
        let widest = rules
            .iter()
            .flat_map(|r| r.iter())
            .map(|t| width(t, &body))
            .fold(0.0, f32::max);
        (width(&label, &small), widest)
    });
    // The label's spacing (2 px) and the field's inner margins and frame.
    let margins = 2.0 + 2.0 * ui.spacing().button_padding.x + 12.0;
    (label + widest + margins)
        .clamp(RULE_BLOCK_WIDTH, RULE_BLOCK_MAX)
        .min(room.max(RULE_BLOCK_WIDTH))
}

impl CalcApp {
    pub(crate) fn scheme_editor(&mut self, ui: &mut egui::Ui) {
        let active = self.settings.active_preset();
        let named = self.settings.preset.clone();
        let shown = match (active, &named) {
            (Some(p), _) => p.name.to_string(),
            (None, Some(name)) => format!("{name} (edited)"),
            (None, None) => "typed by hand".to_string(),
        };
        ui.horizontal(|ui| {
            let label = ui.label("Preset:");
            let r = egui::ComboBox::from_id_salt("preset")
                .selected_text(shown)
                .width(170.0)
                .show_ui(ui, |ui| {
                    for p in all_presets() {
                        let text = match p.arity() {
                            2 => p.name.to_string(),
                            m => format!("{} (m = {m})", p.name),
                        };
                        if ui
                            .selectable_label(active.map(|a| a.name) == Some(p.name), text)
                            .on_hover_text(p.title)
                            .clicked()
                        {
                            self.settings.load_preset(p);
                        }
                    }
                })
                .response
                .labelled_by(label.id);
            place("preset", r.rect);
            // Always there (disabled when untouched), so editing moves nothing.
            let edited = active.is_none() && named.is_some();
            let revert = ui
                .add_enabled(edited, egui::Button::new("Revert"))
                .on_hover_text("Load the preset's rules again");
            if revert.clicked()
                && let Some(p) = all_presets().find(|p| Some(p.name) == named.as_deref())
            {
                let params = self.settings.params.clone();
                self.settings.load_preset(p);
                self.settings.params = params;
            }
        });
        // The preset's description stays while its rules are edited (same rows, same place).
        let preset = all_presets().find(|p| Some(p.name) == named.as_deref());
        let about = preset.map(|p| format!("{} — {}", p.title, p.source));
        message_slot(ui, 2, about.as_deref().map(|t| (t, false)));
        if let Some(p) = preset
            && !p.paper_params.is_empty()
        {
            ui.horizontal_wrapped(|ui| {
                ui.small("Paper's values:");
                let mut seen: Vec<(&str, &str)> = Vec::new();
                for (_, name, value) in p.paper_params {
                    if seen.contains(&(name, value)) {
                        continue;
                    }
                    seen.push((name, value));
                    let tables: Vec<String> = p
                        .paper_params
                        .iter()
                        .filter(|(_, n, v)| n == name && v == value)
                        .map(|(t, _, _)| t.to_string())
                        .collect();
                    if ui
                        .small_button(format!("{name} = {value} (Tables {})", tables.join(", ")))
                        .clicked()
                    {
                        self.settings
                            .params
                            .insert(name.to_string(), value.to_string());
                    }
                }
            });
        }
        self.params_ui(ui);
        self.arity_ui(ui);
        self.rules_ui(ui);
    }

    fn params_ui(&mut self, ui: &mut egui::Ui) {
        let names: Vec<String> = self.settings.params.keys().cloned().collect();
        for name in names {
            let (lo, hi) = param_range(self.settings.preset.as_deref(), &name);
            let err = self.errors.params.get(&name).cloned();
            ui.horizontal(|ui| {
                let label = symbol_label(ui, &name, &format!("{name} ="), Topic::Param);
                ui.label("=");
                let text = self.settings.params.get_mut(&name).expect("listed");
                let field = ui
                    .add(
                        egui::TextEdit::singleline(text)
                            .id(egui::Id::unique(("param", name.as_str())))
                            .desired_width(90.0),
                    )
                    .labelled_by(label.id);
                mark_error(ui, &field, err.is_some());
                place(&format!("param-{name}"), field.rect);
                let mut x = parse_value(text).map(|v| to_f64(&v)).unwrap_or(lo);
                let slider = ui.add(
                    egui::Slider::new(&mut x, lo..=hi)
                        .show_value(false)
                        .clamping(egui::SliderClamping::Never),
                );
                let slider_name = format!("{name} slider");
                slider.widget_info(|| {
                    egui::WidgetInfo::labeled(egui::Role::Slider, true, &slider_name)
                });
                place(&format!("slider-{name}"), slider.rect);
                let slider = slider.on_hover_text(format!(
                    "{name} from {} to {} (the preset's range); the text holds the exact value",
                    short_decimal(lo),
                    short_decimal(hi)
                ));
                if slider.changed() {
                    *text = short_decimal(x.clamp(lo, hi));
                }
            });
            message_slot(ui, 1, err.as_deref().map(|e| (e, true)));
        }
    }

    /// The arity `m`: how many rules (2: binary, 3: ternary, …). A change loads the first
    /// preset of that arity (or linear interpolation's `m` rules).
    fn arity_ui(&mut self, ui: &mut egui::Ui) {
        let m = self.settings.arity();
        ui.horizontal(|ui| {
            let label = symbol_label(ui, "m", "Arity m =", Topic::Rules);
            let mut chosen = m;
            let r = egui::ComboBox::from_id_salt("arity")
                .selected_text(arity_name(m))
                .width(130.0)
                .show_ui(ui, |ui| {
                    for a in 2..=MAX_ARITY {
                        let r = ui.selectable_value(&mut chosen, a, arity_name(a));
                        place(&format!("arity-{a}"), r.rect);
                    }
                })
                .response
                .labelled_by(label.id);
            place("arity", r.rect);
            if chosen != m {
                self.settings.set_arity(chosen);
            }
        });
    }

    fn rules_ui(&mut self, ui: &mut egui::Ui) {
        let m = self.settings.arity();
        // One block width for every rule's entries (columns line up across the rules),
        // measured from the entries but held while one of them is being edited, so typing
        // never moves the fields (the width follows once the edit ends).
        let held = egui::Id::unique("rule-width");
        let editing = self
            .settings
            .rules()
            .iter()
            .enumerate()
            .any(|(rule, texts)| {
                (0..texts.len())
                    .any(|i| ui.memory(|m| m.has_focus(egui::Id::unique(("rule", rule, i)))))
            });
        let width = match ui.data(|d| d.get_temp::<f32>(held)) {
            Some(w) if editing => w,
            _ => {
                let w = rule_block_width(ui, &self.settings.rules(), ui.available_width());
                ui.data_mut(|d| d.insert_temp(held, w));
                w
            }
        };
        for rule in 0..m {
            let name = format!("a{rule}");
            let what = match (m, rule) {
                (2, 0) => "even rule".to_string(),
                (2, _) => "odd rule".to_string(),
                _ => format!("points {m}i + {rule}"),
            };
            ui.horizontal(|ui| {
                symbol_label(ui, &format!("a_{rule}"), &name, Topic::Rules);
                ui.label(format!("({what})"));
            });
            let errors = self.errors.rule(rule).to_vec();
            let texts = self.settings.rule_mut(rule);
            // A grid of equal blocks (label and field), as many columns as fit the pane and
            // balanced over the rows (6 entries in 2 rows of 3, not 4 + 2); the + and − buttons
            // stay together after the last entry, or on a row of their own when there is no room.
            // (horizontal_wrapped measured each block by its own width and could split + from −.)
            let spacing = ui.spacing().item_spacing.x;
            let block = egui::vec2(width, ui.spacing().interact_size.y);
            let buttons_width = 2.0 * 26.0 + 2.0 * spacing;
            let fit = ((ui.available_width() + spacing) / (block.x + spacing)).floor() as usize;
            let n = texts.len().max(1);
            let rows = n.div_ceil(fit.max(1));
            let per_row = n.div_ceil(rows);
            let mut add_clicked = false;
            let mut remove_clicked = false;
            let len = texts.len();
            let chunks: Vec<(usize, usize)> = (0..len)
                .step_by(per_row)
                .map(|s| (s, (s + per_row).min(len)))
                .collect();
            let row_count = chunks.len();
            let last_count = chunks.last().map_or(0, |&(a, b)| b - a);
            let buttons_on_last = row_count > 0
                && last_count as f32 * (block.x + spacing) + buttons_width <= ui.available_width();
            let mut buttons = |ui: &mut egui::Ui| {
                let add = ui
                    .small_button("+")
                    .on_hover_text(format!("add an entry 0 at the end of {name}"));
                let add_name = format!("Add an entry to {name}");
                add.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Button, true, &add_name));
                place(&format!("{name}-add"), add.rect);
                add_clicked = add.clicked();
                let remove = ui
                    .add_enabled(len > 1, egui::Button::new("−").small())
                    .on_hover_text(format!("remove the last entry of {name}"));
                let remove_name = format!("Remove the last entry of {name}");
                remove.widget_info(|| {
                    egui::WidgetInfo::labeled(egui::Role::Button, len > 1, &remove_name)
                });
                remove_clicked = remove.clicked();
            };
            for (r, &(from, to)) in chunks.iter().enumerate() {
                ui.horizontal(|ui| {
                    for (i, t) in texts.iter_mut().enumerate().take(to).skip(from) {
                        let bad = errors.get(i).is_some_and(|e| e.is_some());
                        // Label and field as one block of a fixed width, so columns line up.
                        ui.allocate_ui_with_layout(
                            block,
                            egui::Layout::left_to_right(egui::Align::Center),
                            |ui| {
                                ui.set_min_width(block.x);
                                ui.spacing_mut().item_spacing.x = 2.0;
                                let label = ui.small(format!("{name}[{i}]"));
                                let r = ui
                                    .add(
                                        egui::TextEdit::singleline(t)
                                            .id(egui::Id::unique(("rule", rule, i)))
                                            .desired_width(ui.available_width()),
                                    )
                                    .labelled_by(label.id);
                                mark_error(ui, &r, bad);
                                place(&format!("{name}[{i}]"), r.rect);
                            },
                        );
                    }
                    if r + 1 == row_count && buttons_on_last {
                        buttons(ui);
                    }
                });
            }
            if row_count == 0 || !buttons_on_last {
                ui.horizontal(|ui| buttons(ui));
            }
            if add_clicked {
                texts.push("0".into());
            }
            if remove_clicked {
                texts.pop();
            }
            // The first bad entry's message, once, under its rule.
            let first = errors.iter().flatten().next().cloned();
            message_slot(ui, 1, first.as_deref().map(|e| (e, true)));
        }
        // The rules as a whole: eq. (1) lengths, eq. (2) sums; the pad button when unequal.
        ui.horizontal(|ui| {
            let pad = ui
                .add_enabled(self.errors.unequal, egui::Button::new("Pad with zeros"))
                .on_hover_text(
                    "Extend the shorter rule with zeros at its end (what the core's pad does)",
                );
            place("pad", pad.rect);
            if pad.clicked() {
                let n = self.settings.longest_rule();
                for e in 0..m {
                    self.settings.rule_mut(e).resize(n, "0".into());
                }
            }
        });
        let entry_errors = self.errors.entry_errors();
        let holds = if m == 2 {
            "Eq. (2) holds: Σ a0 = Σ a1 = 1.".to_string()
        } else {
            format!("Eq. (2) holds: every rule a0 … a{} sums to 1.", m - 1)
        };
        let verdict = match &self.errors.rules {
            Some(e) => Some((e.as_str(), true)),
            None if !entry_errors && self.errors.params.is_empty() => Some((holds.as_str(), false)),
            None => None,
        };
        let r = message_slot(ui, 2, verdict);
        place("rules-verdict", r.rect);
    }
}
