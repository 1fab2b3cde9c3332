//! The calculator's UI: mask editor, settings, tables, plot. It holds no mathematics: every
//! number comes from `subdepth-core`; this file only lays them out.

use subdepth_core::Mode;
use subdepth_core::exact::to_f64;
use subdepth_core::expr::{Bindings, parse_expr, parse_value};
use subdepth_core::presets::PRESETS;
use subdepth_core::request::{ConstantsReport, ConstantsRequest};
use subdepth_core::scheme::Scheme;

use crate::adapter::{DepthTask, DepthView};
use crate::api::{ShownState, publish};
use crate::compute::{Computation, FRAME_BUDGET};
use crate::export;
use crate::model::{Kind, PAGE_MAX_K0, Settings};
use crate::plot;

/// The red of inline errors.
const ERROR: egui::Color32 = egui::Color32::from_rgb(230, 70, 60);

/// Problems with what the user typed, found before computing.
#[derive(Clone, Debug, PartialEq)]
pub struct Validation {
    /// Per entry of `a0`, its error.
    pub a0: Vec<Option<String>>,
    /// Per entry of `a1`, its error.
    pub a1: Vec<Option<String>>,
    /// Per parameter, its error.
    pub params: Vec<(String, String)>,
    /// The eq. (2) / length verdict of the core: `Ok(())` when the rules form a scheme.
    pub scheme: Result<(), String>,
}

impl Default for Validation {
    fn default() -> Self {
        Validation {
            a0: Vec::new(),
            a1: Vec::new(),
            params: Vec::new(),
            scheme: Ok(()),
        }
    }
}

impl Validation {
    /// Checks every field with the core's parser, so each bad field gets its own message.
    pub fn of(s: &Settings) -> Self {
        let mut b = Bindings::new();
        let mut params = Vec::new();
        for (k, v) in &s.params {
            match parse_value(v) {
                Ok(x) => {
                    b.insert(k.clone(), x);
                }
                Err(e) => params.push((k.clone(), format!("parameter {k}: {e}"))),
            }
        }
        let field = |rule: &str, texts: &[String]| -> Vec<Option<String>> {
            texts
                .iter()
                .enumerate()
                .map(|(i, t)| parse_expr(t, &b).err().map(|e| format!("{rule}[{i}]: {e}")))
                .collect()
        };
        let a0 = field("a0", &s.a0);
        let a1 = field("a1", &s.a1);
        let scheme = Scheme::parse(&s.a0, &s.a1, &b, false)
            .map(|_| ())
            .map_err(|e| e.to_string());
        Validation {
            a0,
            a1,
            params,
            scheme,
        }
    }
}

/// Text for the user after an action (copy, download).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Notice(pub String);

/// A depth table being computed, computed, or refused.
pub enum DepthState {
    /// Walking, in slices.
    Running(Box<DepthTask>),
    /// The table.
    Done(Box<DepthView>),
    /// Why there is no table (a bad ε or β, or a build without the depth module).
    Failed(String),
}

impl DepthState {
    fn start(req: &serde_json::Value) -> Self {
        match DepthTask::start(req) {
            Ok(t) => DepthState::Running(Box::new(t)),
            Err(e) => DepthState::Failed(e),
        }
    }

    /// Advances by about `budget` of wall time; true while running. `finish` gets the time of
    /// the last step, which assembles the report in one call of the core, when it happens.
    fn advance(
        &mut self,
        budget: web_time::Duration,
        chunk: &mut u64,
        finish: &mut web_time::Duration,
    ) -> bool {
        let DepthState::Running(task) = self else {
            return false;
        };
        let t0 = web_time::Instant::now();
        loop {
            let t = web_time::Instant::now();
            if let Some(done) = task.step(*chunk) {
                *finish += t.elapsed();
                *self = match done {
                    Ok(v) => DepthState::Done(Box::new(v)),
                    Err(e) => DepthState::Failed(e),
                };
                return false;
            }
            crate::compute::adapt_chunk(chunk, t.elapsed());
            if t0.elapsed() >= budget {
                return true;
            }
        }
    }

    /// The table, once computed.
    pub fn view(&self) -> Option<&DepthView> {
        match self {
            DepthState::Done(v) => Some(v),
            _ => None,
        }
    }
}

/// The calculator.
pub struct CalcApp {
    /// What the user set.
    pub settings: Settings,
    /// Problems with a permalink that was opened.
    pub link_problems: Vec<String>,
    request: Option<ConstantsRequest>,
    computation: Computation,
    validation: Validation,
    validated: Option<Settings>,
    /// The last text copied (also handed to the clipboard).
    pub last_copy: Option<String>,
    /// The last file offered for download: (name, content).
    pub last_download: Option<(String, String)>,
    notice: Notice,
    theme_applied: Option<bool>,
    /// The depth request of the table shown, and its state (the mode chosen).
    depth_req: Option<serde_json::Value>,
    depth: DepthState,
    /// The same for the other mode, drawn dashed/solid beside it in the plot.
    other_req: Option<serde_json::Value>,
    other: DepthState,
    chunk: u64,
    /// Draw both modes in the depth plot.
    pub both_modes: bool,
    /// Index of the polygon point being dragged.
    dragging: Option<usize>,
    /// The longest computing slice of one frame.
    max_slice: web_time::Duration,
    /// Every computing slice of the current computation, in ms.
    slices: Vec<f32>,
    /// The longest depth-report assembly (one unsliced call of the core).
    max_finish: web_time::Duration,
    /// The subdivision view's centre and span, kept while dragging.
    view_box: Option<[f64; 3]>,
    /// The last refinement and what it was for.
    #[allow(clippy::type_complexity)]
    refined: Option<(
        (
            subdepth_core::request::SchemeSpec,
            Vec<Vec<f64>>,
            bool,
            usize,
        ),
        Result<crate::adapter::RefineView, String>,
    )>,
}

impl Default for CalcApp {
    fn default() -> Self {
        Self::new(Settings::default())
    }
}

impl CalcApp {
    /// An app showing `settings`.
    pub fn new(settings: Settings) -> Self {
        CalcApp {
            settings,
            link_problems: Vec::new(),
            request: None,
            computation: Computation::Failed(String::new()),
            validation: Validation::default(),
            validated: None,
            last_copy: None,
            last_download: None,
            notice: Notice::default(),
            theme_applied: None,
            depth_req: None,
            depth: DepthState::Failed(String::new()),
            other_req: None,
            other: DepthState::Failed(String::new()),
            chunk: 256,
            both_modes: true,
            dragging: None,
            view_box: None,
            max_slice: web_time::Duration::ZERO,
            slices: Vec::new(),
            max_finish: web_time::Duration::ZERO,
            refined: None,
        }
    }

    /// An app restored from a permalink fragment.
    pub fn from_fragment(fragment: &str) -> Self {
        let (s, problems) = Settings::from_fragment(fragment);
        let mut app = Self::new(s);
        app.link_problems = problems;
        app
    }

    /// The report currently shown, if the computation is done.
    pub fn report(&self) -> Option<&ConstantsReport> {
        self.computation.report()
    }

    /// The depth table shown, if computed.
    pub fn depth_view(&self) -> Option<&DepthView> {
        self.depth.view()
    }

    /// The permalink fragment of the current settings.
    pub fn fragment(&self) -> String {
        self.settings.to_fragment()
    }

    /// Starts a new computation when the settings changed, and advances the current one by at
    /// most one frame's budget. Returns true while computing.
    pub fn tick(&mut self) -> bool {
        if self.validated.as_ref() != Some(&self.settings) {
            self.validation = Validation::of(&self.settings);
            self.validated = Some(self.settings.clone());
        }
        let req = self.settings.constants_request();
        if self.request.as_ref() != Some(&req) {
            self.slices.clear();
            self.computation = Computation::start(&req);
            self.request = Some(req);
            self.publish();
        }
        let mode = self.settings.mode;
        let other_mode = match mode {
            Mode::Sound => Mode::Paper,
            Mode::Paper => Mode::Sound,
        };
        let dreq = self.settings.depth_request(mode);
        if self.depth_req.as_ref() != Some(&dreq) {
            self.depth = DepthState::start(&dreq);
            self.depth_req = Some(dreq);
            self.publish();
        }
        let oreq = self
            .both_modes
            .then(|| self.settings.depth_request(other_mode));
        if self.other_req != oreq {
            self.other = match &oreq {
                Some(r) => DepthState::start(r),
                None => DepthState::Failed(String::new()),
            };
            self.other_req = oreq;
        }
        // The constants first, then the depth table, then the other mode, in one frame budget.
        let t0 = web_time::Instant::now();
        let was_running = self.shown_running();
        let mut running = self.computation.advance(FRAME_BUDGET);
        let mut finish = web_time::Duration::ZERO;
        if !running {
            let left = FRAME_BUDGET.saturating_sub(t0.elapsed());
            running = self.depth.advance(left, &mut self.chunk, &mut finish);
        }
        if !running {
            let left = FRAME_BUDGET.saturating_sub(t0.elapsed());
            running = self.other.advance(left, &mut self.chunk, &mut finish);
        }
        // The walks are sliced here; the depth report's assembly is one call of the core.
        let took = t0.elapsed().saturating_sub(finish);
        if was_running || running {
            self.max_slice = self.max_slice.max(took);
            self.slices.push(took.as_secs_f32() * 1e3);
            self.max_finish = self.max_finish.max(finish);
        }
        if was_running && !self.shown_running() {
            self.publish();
        }
        running
    }

    /// Whether a table shown (constants or depth) is still being computed.
    fn shown_running(&self) -> bool {
        matches!(self.computation, Computation::Running { .. })
            || matches!(self.depth, DepthState::Running(_))
    }

    /// The longest time one frame spent computing so far.
    pub fn max_slice(&self) -> web_time::Duration {
        self.max_slice
    }

    fn publish(&self) {
        let (status, error) = match &self.computation {
            Computation::Failed(e) => ("error", Some(e.clone())),
            _ if self.shown_running() => ("running", None),
            _ => ("done", None),
        };
        publish(&ShownState {
            permalink: self.fragment(),
            status,
            request: self.request.clone(),
            constants: self.report().cloned(),
            depth_request: self.depth_req.clone(),
            depth: self.depth.view().map(|v| v.json.clone()),
            depth_error: match &self.depth {
                DepthState::Failed(e) => Some(e.clone()),
                _ => None,
            },
            error,
            slice_ms_max: self.max_slice.as_secs_f64() * 1e3,
            slice_ms_p90: {
                let mut v = self.slices.clone();
                v.sort_by(f32::total_cmp);
                v.get(v.len() * 9 / 10).copied().unwrap_or(0.0) as f64
            },
            slices: self.slices.len(),
            depth_finish_ms_max: self.max_finish.as_secs_f64() * 1e3,
        });
    }

    fn copy(&mut self, ctx: &egui::Context, what: &str, text: String) {
        ctx.copy_text(text.clone());
        self.last_copy = Some(text);
        self.notice = Notice(format!("Copied the {what} to the clipboard."));
    }

    fn download(&mut self, name: &str, mime: &str, content: String) {
        #[cfg(target_arch = "wasm32")]
        crate::web::download(name, mime, &content);
        let _ = mime;
        self.notice = Notice(format!("Downloaded {name}."));
        self.last_download = Some((name.to_string(), content));
    }

    /// The whole page.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        if self.theme_applied != Some(self.settings.dark) {
            ctx.set_theme(if self.settings.dark {
                egui::Theme::Dark
            } else {
                egui::Theme::Light
            });
            self.theme_applied = Some(self.settings.dark);
        }
        if self.tick() {
            ctx.request_repaint();
        }
        egui::CentralPanel::default().show(ui, |ui| {
            self.top_bar(ui);
            ui.separator();
            egui::ScrollArea::vertical()
                .auto_shrink([false, false])
                .show(ui, |ui| {
                    ui.set_max_width(ui.available_width().min(980.0));
                    for p in &self.link_problems {
                        ui.colored_label(ERROR, format!("Permalink: {p}"));
                    }
                    egui::CollapsingHeader::new("Scheme")
                        .default_open(true)
                        .show(ui, |ui| self.scheme_editor(ui));
                    egui::CollapsingHeader::new("Settings")
                        .default_open(true)
                        .show(ui, |ui| self.settings_ui(ui));
                    egui::CollapsingHeader::new("Constants")
                        .default_open(true)
                        .show(ui, |ui| self.constants_ui(ui));
                    egui::CollapsingHeader::new("Depth table")
                        .default_open(true)
                        .show(ui, |ui| self.depth_ui(ui));
                    egui::CollapsingHeader::new("Plot")
                        .default_open(true)
                        .show(ui, |ui| self.plot_ui(ui));
                    egui::CollapsingHeader::new("Subdivision")
                        .default_open(true)
                        .show(ui, |ui| self.subdivision_ui(ui));
                    ui.add_space(8.0);
                    ui.small(
                        "Method: Shahzad, Khan, Ghaffar, Mustafa, Nisar, Baleanu, Symmetry 2020, 12, 66. \
                         All numbers are exact rationals from subdepth-core.",
                    );
                });
        });
    }

    fn top_bar(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            ui.heading("subdepth");
            ui.label("subdivision depth calculator");
            let theme = if self.settings.dark {
                "Light theme"
            } else {
                "Dark theme"
            };
            if ui.button(theme).clicked() {
                self.settings.dark = !self.settings.dark;
            }
            if ui.button("Copy permalink").clicked() {
                let link = format!("#{}", self.fragment());
                let full = crate::platform_url(&link);
                self.copy(&ui.ctx().clone(), "permalink", full);
            }
        });
        if !self.notice.0.is_empty() {
            ui.small(&self.notice.0);
        }
    }

    fn scheme_editor(&mut self, ui: &mut egui::Ui) {
        let active = self.settings.active_preset();
        let shown = match (active, &self.settings.preset) {
            (Some(p), _) => p.name.to_string(),
            (None, Some(name)) => format!("{name} (edited)"),
            (None, None) => "typed by hand".to_string(),
        };
        ui.horizontal_wrapped(|ui| {
            let label = ui.label("Preset:");
            egui::ComboBox::from_id_salt("preset")
                .selected_text(shown)
                .show_ui(ui, |ui| {
                    for p in PRESETS {
                        if ui
                            .selectable_label(active.map(|a| a.name) == Some(p.name), p.name)
                            .on_hover_text(p.title)
                            .clicked()
                        {
                            self.settings.load_preset(p);
                        }
                    }
                })
                .response
                .labelled_by(label.id);
        });
        if let Some(p) = active {
            ui.small(format!("{} — {}", p.title, p.source));
            // The values the paper's tables used (found by recomputing them), one click each.
            if !p.paper_params.is_empty() {
                ui.horizontal_wrapped(|ui| {
                    ui.small("Paper's values:");
                    let mut seen: Vec<(&str, &str)> = Vec::new();
                    for (_, name, value) in p.paper_params {
                        let tables: Vec<String> = p
                            .paper_params
                            .iter()
                            .filter(|(_, n, v)| n == name && v == value)
                            .map(|(t, _, _)| t.to_string())
                            .collect();
                        if seen.contains(&(name, value)) {
                            continue;
                        }
                        seen.push((name, value));
                        if ui
                            .small_button(format!(
                                "{name} = {value} (Tables {})",
                                tables.join(", ")
                            ))
                            .clicked()
                        {
                            self.settings
                                .params
                                .insert(name.to_string(), value.to_string());
                        }
                    }
                });
            }
        }
        // Parameters: a slider for exploring, an exact text for the value used.
        let names: Vec<String> = self.settings.params.keys().cloned().collect();
        for name in names {
            ui.horizontal_wrapped(|ui| {
                let label = ui.label(format!("{name} ="));
                let text = self.settings.params.get_mut(&name).expect("listed");
                let bad = self.validation.params.iter().any(|(k, _)| *k == name);
                ui.add(
                    egui::TextEdit::singleline(text)
                        .desired_width(90.0)
                        .text_color_opt(bad.then_some(ERROR)),
                )
                .labelled_by(label.id);
                let mut x = parse_value(text).map(|v| to_f64(&v)).unwrap_or(0.0);
                let hi = (x.abs() * 2.0).max(0.25);
                let slider = ui
                    .add(egui::Slider::new(&mut x, -hi..=hi).show_value(false))
                    .on_hover_text(format!("slider for {name}"));
                if slider.changed() {
                    *text = short_decimal(x);
                }
            });
        }
        for (_, e) in &self.validation.params {
            ui.colored_label(ERROR, e);
        }
        // The two rules, one field per coefficient.
        for rule in 0..2 {
            let name = if rule == 0 { "a0" } else { "a1" };
            let what = if rule == 0 { "even rule" } else { "odd rule" };
            ui.label(format!("{name} ({what})"));
            ui.horizontal_wrapped(|ui| {
                let errors = if rule == 0 {
                    self.validation.a0.clone()
                } else {
                    self.validation.a1.clone()
                };
                let texts = if rule == 0 {
                    &mut self.settings.a0
                } else {
                    &mut self.settings.a1
                };
                for (i, t) in texts.iter_mut().enumerate() {
                    let bad = errors.get(i).is_some_and(|e| e.is_some());
                    let label = ui.small(format!("{name}[{i}]"));
                    ui.add(
                        egui::TextEdit::singleline(t)
                            .desired_width(64.0)
                            .text_color_opt(bad.then_some(ERROR)),
                    )
                    .labelled_by(label.id);
                }
                if ui
                    .small_button("+")
                    .on_hover_text(format!("add an entry to {name}"))
                    .clicked()
                {
                    texts.push("0".into());
                }
                if texts.len() > 1
                    && ui
                        .small_button("−")
                        .on_hover_text(format!("remove the last entry of {name}"))
                        .clicked()
                {
                    texts.pop();
                }
            });
            let errors = if rule == 0 {
                &self.validation.a0
            } else {
                &self.validation.a1
            };
            for e in errors.iter().flatten() {
                ui.colored_label(ERROR, e);
            }
        }
        let entry_errors = self
            .validation
            .a0
            .iter()
            .chain(&self.validation.a1)
            .any(|e| e.is_some());
        match &self.validation.scheme {
            Ok(()) => {
                ui.label("eq. (2) holds: Σ a0 = Σ a1 = 1");
            }
            Err(e) if !entry_errors => {
                ui.colored_label(ERROR, format!("eq. (2) check: {e}"));
            }
            Err(_) => {}
        }
    }

    fn settings_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            let label = ui.label("K (max k0):");
            ui.add(egui::DragValue::new(&mut self.settings.k0).range(1..=PAGE_MAX_K0))
                .labelled_by(label.id);
        });
        ui.small(format!(
            "K is capped at {PAGE_MAX_K0}: the walk visits 2^(K+1) residue classes, so each +1 doubles the time."
        ));
        ui.horizontal_wrapped(|ui| {
            ui.label("Mode:");
            ui.radio_value(&mut self.settings.mode, Mode::Sound, "sound")
                .on_hover_text("valid bounds: the true difference operator");
            ui.radio_value(&mut self.settings.mode, Mode::Paper, "paper")
                .on_hover_text("the paper's numbers exactly as published (Tables 1 and 7)");
        });
        ui.small(match self.settings.mode {
            Mode::Sound => "Sound mode: the norms of the true difference operator, valid upper bounds.",
            Mode::Paper => "Paper mode: reproduces the published tables; for k0 ≥ 2 these are not always bounds.",
        });
        ui.horizontal_wrapped(|ui| {
            ui.label("Kind:");
            ui.radio_value(&mut self.settings.kind, Kind::Curve, "curve (D_k0)");
            ui.radio_value(
                &mut self.settings.kind,
                Kind::Surface,
                "surface (F_k0, G_k0)",
            );
        });
        ui.horizontal_wrapped(|ui| {
            let label = ui.label(if self.settings.kind == Kind::Curve {
                "β:"
            } else {
                "β (β1 = β2 = β3):"
            });
            ui.add(egui::TextEdit::singleline(&mut self.settings.beta).desired_width(90.0))
                .labelled_by(label.id);
            let label = ui.label("ε values:");
            ui.add(egui::TextEdit::singleline(&mut self.settings.eps).desired_width(220.0))
                .labelled_by(label.id);
        });
    }

    fn constants_ui(&mut self, ui: &mut egui::Ui) {
        match &self.computation {
            Computation::Failed(e) => {
                ui.colored_label(ERROR, e);
                return;
            }
            Computation::Running { .. } => {
                ui.add(
                    egui::ProgressBar::new(self.computation.fraction() as f32)
                        .show_percentage()
                        .text(format!("computing k0 = 1..{} …", self.settings.k0)),
                );
                return;
            }
            Computation::Done(_) => {}
        }
        let Some(report) = self.report().cloned() else {
            return;
        };
        let table = export::constants_table(&report, self.settings.kind);
        ui.strong(&table.caption);
        show_table(ui, "constants", &table);
        let fc = match self.settings.kind {
            Kind::Curve => report.first_contractive.curve,
            Kind::Surface => report.first_contractive.surface,
        };
        ui.small(match fc {
            Some(k) => format!("First contractive k0 ({} mode): {k}", report.mode),
            None => format!(
                "No k0 ≤ {} is contractive ({} mode): no depth bound from these constants.",
                report.k0, report.mode
            ),
        });
        ui.horizontal_wrapped(|ui| {
            let ctx = ui.ctx().clone();
            if ui.button("Copy CSV").clicked() {
                self.copy(&ctx, "CSV table", export::to_csv(&table));
            }
            if ui.button("Copy LaTeX").clicked() {
                self.copy(&ctx, "LaTeX table", export::to_latex(&table));
            }
            if ui.button("Copy JSON").clicked() {
                self.copy(&ctx, "JSON report", export::to_json(&report));
            }
        });
    }

    fn depth_ui(&mut self, ui: &mut egui::Ui) {
        let view = match &self.depth {
            DepthState::Failed(e) => {
                if crate::adapter::HAS_DEPTH {
                    ui.colored_label(ERROR, e);
                } else {
                    ui.small(e);
                }
                return;
            }
            DepthState::Running(t) => {
                ui.add(
                    egui::ProgressBar::new(t.fraction() as f32)
                        .show_percentage()
                        .text("computing the depth table …"),
                );
                return;
            }
            DepthState::Done(v) => v.as_ref().clone(),
        };
        let table = export::depth_table(&view);
        ui.strong(&table.caption);
        ui.small(format!(
            "γ = {}, β = {}; {} mode: k counts {}. A cell reads k × k0 = steps in paper mode.",
            view.gamma, view.beta, view.mode, view.k_counts
        ));
        show_table(ui, "depth", &table);
        ui.horizontal_wrapped(|ui| {
            let ctx = ui.ctx().clone();
            if ui.button("Copy depth CSV").clicked() {
                self.copy(&ctx, "depth CSV", export::to_csv(&table));
            }
            if ui.button("Copy depth LaTeX").clicked() {
                self.copy(&ctx, "depth LaTeX", export::to_latex(&table));
            }
            if ui.button("Copy depth JSON").clicked() {
                let json = serde_json::to_string_pretty(&view.json).unwrap_or_default();
                self.copy(&ctx, "depth JSON", json);
            }
        });
    }

    fn subdivision_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            ui.checkbox(&mut self.settings.closed, "closed polygon");
            let label = ui.label("levels:");
            ui.add(
                egui::DragValue::new(&mut self.settings.levels).range(0..=crate::model::MAX_LEVELS),
            )
            .labelled_by(label.id);
            if ui.button("Add point").clicked() && self.settings.polygon.len() < 64 {
                let last = *self.settings.polygon.last().unwrap_or(&[0.0, 0.0]);
                let first = *self.settings.polygon.first().unwrap_or(&[1.0, 0.0]);
                self.settings.polygon.push([
                    round3((last[0] + first[0]) / 2.0 + 0.2),
                    round3((last[1] + first[1]) / 2.0 - 0.2),
                ]);
            }
            if self.settings.polygon.len() > 2 && ui.button("Remove point").clicked() {
                self.settings.polygon.pop();
            }
            if ui.button("Reset polygon").clicked() {
                self.settings.polygon = crate::model::default_polygon();
            }
        });
        if self.settings.kind == Kind::Curve {
            ui.checkbox(
                &mut self.settings.beta_from_polygon,
                "use this polygon's β for the depth table",
            );
        }
        ui.small("Drag the points. The refined polygons are drawn level by level.");
        let w = ui.available_width().clamp(200.0, 900.0);
        let h = (w * 0.7).clamp(180.0, 480.0);
        let (rect, resp) = ui.allocate_exact_size(egui::vec2(w, h), egui::Sense::click_and_drag());
        let painter = ui.painter_at(rect);
        let visuals = ui.visuals().clone();
        painter.rect_filled(rect, 4.0, visuals.extreme_bg_color);
        // The view: the polygon's bounding box, fixed while dragging so that the point follows.
        let pts = &self.settings.polygon;
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in pts {
            for d in 0..2 {
                lo[d] = lo[d].min(p[d]);
                hi[d] = hi[d].max(p[d]);
            }
        }
        let view = match (self.dragging, self.view_box) {
            (Some(_), Some(v)) => v,
            _ => {
                let span = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-6) * 1.3;
                let v = [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0, span];
                self.view_box = Some(v);
                v
            }
        };
        let scale = (rect.width().min(rect.height()) as f64) / view[2];
        let to_screen = |p: [f64; 2]| {
            rect.center()
                + egui::vec2(
                    ((p[0] - view[0]) * scale) as f32,
                    (-(p[1] - view[1]) * scale) as f32,
                )
        };
        let to_world = |q: egui::Pos2| {
            let d = q - rect.center();
            [view[0] + d.x as f64 / scale, view[1] - d.y as f64 / scale]
        };
        // Refinement levels, from the core.
        let spec = self.settings.scheme_spec();
        let pts_f: Vec<Vec<f64>> = pts.iter().map(|p| p.to_vec()).collect();
        let key = (
            spec.clone(),
            pts_f.clone(),
            self.settings.closed,
            self.settings.levels,
        );
        if self.refined.as_ref().map(|r| &r.0) != Some(&key) {
            let r =
                crate::adapter::refine(&spec, &pts_f, self.settings.closed, self.settings.levels);
            self.refined = Some((key, r));
        }
        let refined = self
            .refined
            .as_ref()
            .map(|r| r.1.clone())
            .expect("just set");
        match &refined {
            Ok(view) => {
                let levels = &view.levels;
                let n = levels.len().max(1);
                for (k, level) in levels.iter().enumerate().skip(1) {
                    let t = k as f32 / n as f32;
                    let color = egui::Color32::from_rgb(
                        (60.0 + 180.0 * t) as u8,
                        (120.0 + 60.0 * t) as u8,
                        (230.0 - 150.0 * t) as u8,
                    );
                    let mut line: Vec<egui::Pos2> = level
                        .iter()
                        .filter(|p| p.len() >= 2)
                        .map(|p| to_screen([p[0], p[1]]))
                        .collect();
                    if self.settings.closed
                        && let Some(&f) = line.first()
                    {
                        line.push(f);
                    }
                    painter.add(egui::Shape::line(line, egui::Stroke::new(1.0 + t, color)));
                }
            }
            Err(e) => {
                painter.text(
                    rect.left_top() + egui::vec2(8.0, 8.0),
                    egui::Align2::LEFT_TOP,
                    e,
                    egui::FontId::proportional(12.0),
                    visuals.weak_text_color(),
                );
            }
        }
        // The control polygon and its handles.
        let fg = visuals.text_color();
        let mut ctrl: Vec<egui::Pos2> = pts.iter().map(|p| to_screen(*p)).collect();
        if self.settings.closed
            && let Some(&f) = ctrl.first()
        {
            ctrl.push(f);
        }
        painter.add(egui::Shape::dashed_line(
            &ctrl,
            egui::Stroke::new(1.0, fg),
            6.0,
            4.0,
        ));
        for (i, p) in pts.iter().enumerate() {
            let r = if self.dragging == Some(i) { 7.0 } else { 5.0 };
            painter.circle_filled(to_screen(*p), r, egui::Color32::from_rgb(230, 120, 40));
        }
        if resp.drag_started()
            && let Some(pos) = resp.interact_pointer_pos()
        {
            self.dragging = pts
                .iter()
                .enumerate()
                .map(|(i, p)| (i, to_screen(*p).distance(pos)))
                .filter(|(_, d)| *d < 18.0)
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(i, _)| i);
        }
        if resp.dragged()
            && let (Some(i), Some(pos)) = (self.dragging, resp.interact_pointer_pos())
        {
            let w = to_world(pos);
            self.settings.polygon[i] = [round3(w[0]), round3(w[1])];
        }
        if resp.drag_stopped() {
            self.dragging = None;
        }
        if let Ok(view) = &refined {
            self.measurements_ui(ui, view);
        }
    }

    /// The core's per-level measurements beside Theorem 1's bound, with the depth marked.
    fn measurements_ui(&self, ui: &mut egui::Ui, view: &crate::adapter::RefineView) {
        // The depth of the first ε: the fewest refinement steps over the rows of the table.
        let mark = self.depth.view().and_then(|d| {
            let eps = d.rows.first()?.depths.first()?.eps.clone();
            let (steps, k0) = d
                .rows
                .iter()
                .filter_map(|r| Some((r.depths.first()?.steps?, r.k0)))
                .min()?;
            Some((steps as usize, k0, eps, d.mode.clone()))
        });
        ui.strong("Measured ||F^{k+1} − F^k||∞ against Theorem 1's bound γ||Δf^k||∞");
        egui::ScrollArea::horizontal()
            .id_salt("measure-scroll")
            .show(ui, |ui| {
                egui::Grid::new("measure").striped(true).show(ui, |ui| {
                    for h in [
                        "k",
                        "points",
                        "||Δf^k||∞",
                        "||F^{k+1} − F^k||∞",
                        "γ||Δf^k||∞",
                        "",
                    ] {
                        ui.strong(h);
                    }
                    ui.end_row();
                    for r in &view.rows {
                        ui.label(r.level.to_string());
                        ui.label(r.points.to_string());
                        ui.label(export::decimal(r.diff_norm));
                        ui.label(r.step_norm.map(export::decimal).unwrap_or_default());
                        ui.label(export::decimal(r.step_bound));
                        match &mark {
                            Some((steps, k0, eps, mode)) if *steps == r.level => {
                                ui.label(format!("<- depth for ε = {eps} ({mode}, k0 = {k0})"));
                            }
                            _ => {
                                ui.label("");
                            }
                        }
                        ui.end_row();
                    }
                });
            });
        if let Some((steps, _, eps, _)) = &mark
            && *steps >= view.rows.len()
        {
            ui.small(format!(
                "The depth for ε = {eps} is {steps} steps, deeper than the levels drawn."
            ));
        }
    }

    /// The figure the plot section shows.
    pub fn figure(&self) -> Option<plot::Figure> {
        if let Some(view) = self.depth.view() {
            let mut series = depth_series(view);
            if let Some(other) = self.other.view() {
                series.extend(depth_series(other));
            }
            return Some(plot::Figure {
                title: format!(
                    "Depth against ε ({})",
                    if self.other.view().is_some() {
                        "solid: sound mode, dashed: paper mode".to_string()
                    } else {
                        format!("{} mode", view.mode)
                    }
                ),
                x_label: "ε (log scale)".into(),
                y_label: "refinement steps".into(),
                log_x: true,
                log_y: false,
                series,
            });
        }
        let report = self.report()?;
        let mode = report.mode.as_str();
        let points: Vec<(f64, f64)> = match self.settings.kind {
            Kind::Curve => report
                .curve
                .iter()
                .map(|c| (c.k0 as f64, c.d.value()))
                .collect(),
            Kind::Surface => report
                .surface
                .iter()
                .map(|c| (c.k0 as f64, c.fg.value()))
                .collect(),
        };
        let name = match self.settings.kind {
            Kind::Curve => "D_k0",
            Kind::Surface => "F_k0 G_k0",
        };
        Some(plot::Figure {
            title: format!("{name} against k0 ({mode} mode)"),
            x_label: "k0".into(),
            y_label: format!("{name} (log scale)"),
            log_x: false,
            log_y: true,
            series: vec![plot::Series {
                label: format!("{name} ({mode})"),
                points,
                dashed: report.mode == Mode::Paper,
                color: 0,
            }],
        })
    }

    fn plot_ui(&mut self, ui: &mut egui::Ui) {
        let Some(fig) = self.figure() else {
            ui.small("The plot appears when the constants are computed.");
            return;
        };
        let w = ui.available_width().clamp(200.0, 900.0);
        let h = (w * 0.6).clamp(180.0, 420.0);
        let (rect, _) = ui.allocate_exact_size(egui::vec2(w, h), egui::Sense::hover());
        plot::paint(ui.painter(), rect, &fig, self.settings.dark);
        if crate::adapter::HAS_DEPTH {
            ui.checkbox(&mut self.both_modes, "also draw the other mode");
        }
        if ui.button("Download SVG").clicked() {
            let svg = plot::to_svg(&fig, (800, 500));
            self.download("subdepth-plot.svg", "image/svg+xml", svg);
        }
    }
}

/// One line per k0 of a depth table: refinement steps against ε (the core's ε text read as a
/// float only to place the point).
fn depth_series(view: &DepthView) -> Vec<plot::Series> {
    view.rows
        .iter()
        .map(|r| plot::Series {
            label: format!("k0 = {} ({})", r.k0, view.mode),
            points: r
                .depths
                .iter()
                .filter_map(|c| {
                    let eps = parse_value(&c.eps).ok().map(|v| to_f64(&v))?;
                    Some((eps, c.steps? as f64))
                })
                .collect(),
            dashed: view.mode == "paper",
            color: r.k0.saturating_sub(1),
        })
        .collect()
}

/// Rounds a dragged coordinate to 3 decimals, so that the permalink stays short and exact.
fn round3(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}

/// A short exact decimal for a slider value (4 significant decimals).
fn short_decimal(x: f64) -> String {
    let s = format!("{x:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s.is_empty() || s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

/// Draws a table (header row and cells) in a horizontally scrolling striped grid.
fn show_table(ui: &mut egui::Ui, id: &str, table: &export::Table) {
    egui::ScrollArea::horizontal()
        .id_salt(format!("{id}-scroll"))
        .show(ui, |ui| {
            egui::Grid::new(id)
                .striped(true)
                .num_columns(table.header.len())
                .show(ui, |ui| {
                    for h in &table.header {
                        ui.strong(h);
                    }
                    ui.end_row();
                    for r in &table.rows {
                        for c in r {
                            ui.label(c);
                        }
                        ui.end_row();
                    }
                });
        });
}
