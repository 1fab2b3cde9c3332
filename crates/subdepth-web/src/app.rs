//! The calculator's frame: the top bar, the responsive layout (inputs left and result tabs
//! right on wide screens, one column on a phone), the progress/status slot, toasts, and what
//! `window.subdepth.state()` reports. The panels live in their own modules (`editor`,
//! `settings_panel`, `tables`, `plot_panel`, `subdivision`, `help`); no mathematics here.

use subdepth_core::Mode;
use subdepth_core::request::ConstantsReport;
use subdepth_core::request::DepthReport;
use web_time::{Duration, Instant};

use crate::help::Topic;
use crate::jobs::{Jobs, Phase};
use crate::model::{Settings, Tab};
use crate::validate::FieldErrors;
use crate::widgets::{self, message_slot, place};

/// Screens at least this wide (points) get the two-pane layout.
pub const WIDE: f32 = 860.0;

/// How long a toast stays.
const TOAST: Duration = Duration::from_millis(3500);

/// The calculator.
pub struct CalcApp {
    /// What the user set (the permalink encodes it).
    pub settings: Settings,
    /// Problems with a permalink that was opened.
    pub link_problems: Vec<String>,
    pub(crate) jobs: Jobs,
    pub(crate) errors: FieldErrors,
    validated: Option<Settings>,
    /// The last text copied (also handed to the clipboard).
    pub last_copy: Option<String>,
    /// The last file offered for download: (name, content).
    pub last_download: Option<(String, String)>,
    /// The last notice, and since when it shows (a toast: it covers, never moves, widgets).
    pub(crate) toast: Option<(String, Instant)>,
    theme_applied: Option<bool>,
    /// The explanation pinned by a click (or tap) on a symbol.
    pub(crate) pinned: Option<Topic>,
    pub(crate) plot: crate::plot_panel::PlotState,
    pub(crate) sub: crate::subdivision::SubdivisionState,
    /// Show the results as text (the DOM mirror) on the page.
    pub text_view: bool,
    /// The K field's text, and the K it was written for.
    pub(crate) k_text: String,
    pub(crate) k_text_for: Option<usize>,
    /// An expensive K waiting for the user's confirmation.
    pub(crate) k_pending: Option<usize>,
    pub(crate) published: Option<(String, &'static str, &'static str, String)>,
    /// The Explain panel of the constants table (issue 14).
    pub(crate) explain: crate::explain_panel::ExplainState,
    /// The Sweep tab (issue 14).
    pub(crate) sweep: crate::sweep_panel::SweepState,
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
            jobs: Jobs::default(),
            errors: FieldErrors::default(),
            validated: None,
            last_copy: None,
            last_download: None,
            toast: None,
            theme_applied: None,
            pinned: None,
            plot: Default::default(),
            sub: Default::default(),
            text_view: false,
            k_text: String::new(),
            k_text_for: None,
            k_pending: None,
            published: None,
            explain: Default::default(),
            sweep: Default::default(),
        }
    }

    /// An app restored from a permalink fragment.
    pub fn from_fragment(fragment: &str) -> Self {
        let (s, mut problems) = Settings::from_fragment(fragment);
        let mut app = Self::new(s);
        let linked = crate::fragment::pairs(fragment)
            .into_iter()
            .find(|(k, _)| k == crate::sweep_panel::LINK_KEY);
        if let Some((_, range)) = linked
            && let Err(e) = app.sweep.set_link(&range)
        {
            problems.push(e);
        }
        app.link_problems = problems;
        app
    }

    /// The constants report shown, once computed.
    pub fn report(&self) -> Option<&ConstantsReport> {
        match self.jobs.constants() {
            Phase::Done(r, _) => Some(r),
            _ => None,
        }
    }

    /// The depth table shown (the chosen mode), once computed.
    pub fn depth_report(&self) -> Option<&DepthReport> {
        match self.jobs.depth() {
            Phase::Done(r, _) => Some(r),
            _ => None,
        }
    }

    /// The depth table of the other mode, once computed (drawn beside it in the plot).
    pub fn other_report(&self) -> Option<&DepthReport> {
        match self.jobs.other() {
            Phase::Done(r, _) => Some(r),
            _ => None,
        }
    }

    /// The field errors shown.
    pub fn field_errors(&self) -> &FieldErrors {
        &self.errors
    }

    /// The permalink fragment of the current settings.
    pub fn fragment(&self) -> String {
        let mut f = self.settings.to_fragment();
        // The sweep's range, when it is not the scheme's default.
        if let Some(range) = self.sweep.link() {
            f.push_str(&format!(
                "&{}={}",
                crate::sweep_panel::LINK_KEY,
                crate::fragment::encode(&range)
            ));
        }
        f
    }

    /// The longest time one frame spent computing so far.
    pub fn max_slice(&self) -> Duration {
        self.jobs.stats.max
    }

    /// Cancels the running computations (the Cancel button).
    pub fn cancel(&mut self) {
        if self.jobs.cancel() {
            self.publish();
        }
    }

    /// Validates the fields, submits the requests (a changed one cancels and restarts its job)
    /// and advances the jobs by at most one frame's budget. Returns true while computing.
    pub fn tick(&mut self) -> bool {
        if self.validated.as_ref() != Some(&self.settings) {
            self.errors = FieldErrors::of(&self.settings);
            self.validated = Some(self.settings.clone());
        }
        let mode = self.settings.mode;
        let other_mode = match mode {
            Mode::Sound => Mode::Paper,
            Mode::Paper => Mode::Sound,
        };
        let creq = self.settings.constants_request();
        let dreq = self.settings.depth_request(mode);
        let oreq = self
            .settings
            .both_modes
            .then(|| self.settings.depth_request(other_mode));
        self.jobs.submit(&creq, &dreq, oreq.as_ref());
        let running = self.jobs.poll();
        let sweeping = self.sweep_tick();
        self.publish();
        running || sweeping
    }

    /// Between frames, when a worker's message arrived: the tables' engine reads it and takes
    /// the next steps ([`crate::engine::Engine::pump`]). Returns whether work is left.
    pub fn pump(&mut self) -> bool {
        self.jobs.pump()
    }

    /// Copies `text` and says so in a toast.
    pub(crate) fn copy(&mut self, ctx: &egui::Context, what: &str, text: String) {
        ctx.copy_text(text.clone());
        self.last_copy = Some(text);
        self.notify(format!("Copied the {what} to the clipboard."));
    }

    /// Offers a file download and says so in a toast.
    pub(crate) fn download(&mut self, name: &str, mime: &str, content: String) {
        #[cfg(target_arch = "wasm32")]
        crate::web::download(name, mime, &content);
        let _ = mime;
        self.notify(format!("Downloaded {name}."));
        self.last_download = Some((name.to_string(), content));
    }

    pub(crate) fn notify(&mut self, text: String) {
        self.toast = Some((text, Instant::now()));
        self.published = None;
    }

    fn apply_style(&mut self, ctx: &egui::Context) {
        if self.theme_applied == Some(self.settings.dark) {
            return;
        }
        ctx.set_theme(if self.settings.dark {
            egui::Theme::Dark
        } else {
            egui::Theme::Light
        });
        // Text at least 13 px; labels do not catch a swipe as a text selection, so a drag
        // that starts on text scrolls (copying is what the Copy buttons and the text view
        // are for).
        for theme in [egui::Theme::Dark, egui::Theme::Light] {
            ctx.style_mut_of(theme, |style| {
                use egui::{FontFamily::Proportional, FontId, TextStyle};
                style.text_styles = [
                    (TextStyle::Heading, FontId::new(21.0, Proportional)),
                    (TextStyle::Body, FontId::new(15.0, Proportional)),
                    (
                        TextStyle::Monospace,
                        FontId::new(14.0, egui::FontFamily::Monospace),
                    ),
                    (TextStyle::Button, FontId::new(15.0, Proportional)),
                    (TextStyle::Small, FontId::new(13.0, Proportional)),
                ]
                .into();
                style.interaction.selectable_labels = false;
                style.spacing.item_spacing = egui::vec2(8.0, 6.0);
                style.spacing.interact_size.y = 26.0;
                style.spacing.scroll.bar_width = 10.0;
            });
        }
        self.theme_applied = Some(self.settings.dark);
    }

    /// The whole page.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        self.apply_style(&ctx);
        crate::api::clear_places();
        if self.tick() {
            ctx.request_repaint();
        }
        egui::CentralPanel::default().show(ui, |ui| {
            self.top_bar(ui);
            ui.separator();
            let width = ui.available_width();
            if width >= WIDE {
                self.two_panes(ui);
            } else {
                egui::ScrollArea::vertical()
                    .id_salt("page")
                    .scroll_source(crate::widgets::scroll_source(ui))
                    .auto_shrink([false, false])
                    .show(ui, |ui| {
                        self.inputs(ui);
                        ui.separator();
                        self.results(ui);
                    });
            }
        });
        self.toast_ui(&ctx);
        // Inputs edited in this frame (K confirmed, w typed): submit now, not in the next
        // frame's tick, so the workers start while this frame is drawn and its first rows can
        // be in the next one (with software rendering a frame is 50-100 ms).
        if self.validated.as_ref() != Some(&self.settings) && self.tick() {
            ctx.request_repaint();
        }
    }

    fn two_panes(&mut self, ui: &mut egui::Ui) {
        let avail = ui.available_rect_before_wrap();
        let left_w = (avail.width() * 0.36).clamp(360.0, 470.0);
        let left = egui::Rect::from_min_size(avail.min, egui::vec2(left_w, avail.height()));
        let right = egui::Rect::from_min_max(egui::pos2(left.max.x + 12.0, avail.min.y), avail.max);
        ui.scope_builder(egui::UiBuilder::new().max_rect(left), |ui| {
            egui::ScrollArea::vertical()
                .id_salt("inputs")
                .scroll_source(crate::widgets::scroll_source(ui))
                .auto_shrink([false, false])
                .show(ui, |ui| {
                    ui.set_width(left_w - 14.0);
                    self.inputs(ui);
                });
        });
        ui.painter().vline(
            left.max.x + 5.0,
            avail.y_range(),
            ui.visuals().widgets.noninteractive.bg_stroke,
        );
        ui.scope_builder(egui::UiBuilder::new().max_rect(right), |ui| {
            egui::ScrollArea::vertical()
                .id_salt("results")
                .scroll_source(crate::widgets::scroll_source(ui))
                .auto_shrink([false, false])
                .show(ui, |ui| {
                    ui.set_width(right.width() - 14.0);
                    self.results(ui);
                });
        });
        ui.allocate_rect(avail, egui::Sense::hover());
    }

    fn top_bar(&mut self, ui: &mut egui::Ui) {
        let wide = ui.available_width() >= WIDE;
        ui.horizontal_wrapped(|ui| {
            ui.heading("subdepth");
            if wide {
                ui.label("subdivision depth calculator");
                ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                    self.top_buttons(ui);
                });
            } else {
                self.top_buttons(ui);
            }
        });
    }

    fn top_buttons(&mut self, ui: &mut egui::Ui) {
        let theme = if self.settings.dark {
            "Light theme"
        } else {
            "Dark theme"
        };
        if ui.button(theme).clicked() {
            self.settings.dark = !self.settings.dark;
        }
        let r = ui
            .toggle_value(&mut self.text_view, "Text view")
            .on_hover_text(
                "Show the results as plain HTML tables (for screen readers and copying)",
            );
        place("text-view", r.rect);
        let r = ui.button("Copy permalink");
        place("copy-permalink", r.rect);
        if r.clicked() {
            let full = crate::platform_url(&format!("#{}", self.fragment()));
            self.copy(&ui.ctx().clone(), "permalink", full);
        }
    }

    /// The left pane (or the top of the phone's column): explanation, scheme, settings.
    pub(crate) fn inputs(&mut self, ui: &mut egui::Ui) {
        let problems = self.link_problems.join("; ");
        if !problems.is_empty() {
            message_slot(ui, 2, Some((&format!("Permalink: {problems}"), true)));
        }
        egui::CollapsingHeader::new("What this computes")
            .id_salt("about")
            .default_open(false)
            .show(ui, |ui| {
                ui.label(crate::help::ABOUT);
            });
        ui.add_space(4.0);
        ui.strong("Scheme");
        self.scheme_editor(ui);
        ui.add_space(6.0);
        ui.strong("Settings");
        self.settings_ui(ui);
    }

    /// The right pane (or the bottom of the phone's column): status, tabs, the tab.
    pub(crate) fn results(&mut self, ui: &mut egui::Ui) {
        self.status_ui(ui);
        ui.horizontal_wrapped(|ui| {
            for t in Tab::ALL {
                let r = ui.selectable_value(&mut self.settings.tab, t, t.title());
                place(&format!("tab-{}", t.as_str()), r.rect);
            }
        });
        // The pinned explanation (a tap on a symbol), in a slot of fixed height.
        let pinned = self.pinned.map(|t| t.text());
        let r = message_slot(
            ui,
            3,
            pinned.map(|t| (t, false)).or(Some((
                "Hover or tap a symbol or column header for what it means.",
                false,
            ))),
        );
        place("help-slot", r.rect);
        ui.separator();
        match self.settings.tab {
            Tab::Constants => self.constants_ui(ui),
            Tab::Depth => self.depth_ui(ui),
            Tab::Plot => self.plot_ui(ui),
            Tab::Subdivision => self.subdivision_ui(ui),
            Tab::Sweep => self.sweep_ui(ui),
        }
    }

    /// One fixed-height line: progress (percentage, ETA, Cancel), or what was done, or
    /// "Cancelled".
    fn status_ui(&mut self, ui: &mut egui::Ui) {
        let h = 30.0;
        let w = ui.available_width();
        let (rect, _) = ui.allocate_exact_size(egui::vec2(w, h), egui::Sense::hover());
        let mut child = ui.new_child(
            egui::UiBuilder::new()
                .max_rect(rect)
                .layout(egui::Layout::left_to_right(egui::Align::Center)),
        );
        let ui = &mut child;
        let running = match (self.jobs.constants(), self.jobs.depth()) {
            (Phase::Running(p, _), _) => Some(("constants", p)),
            (_, Phase::Running(p, _)) => Some(("depth table", p)),
            _ => None,
        };
        let mode = self.settings.mode.as_str();
        if let Some((what, p)) = running {
            let cancel = ui.button("Cancel");
            place("cancel", cancel.rect);
            if cancel.clicked() {
                self.cancel();
                return;
            }
            let eta = match p.eta {
                Some(t) => format!(", about {} left", seconds(t)),
                None => String::new(),
            };
            let text = format!(
                "Computing the {what} ({mode}, K = {}): {:.0} %{eta}",
                self.settings.k0,
                p.fraction * 100.0
            );
            let bar = ui.add(
                egui::ProgressBar::new(p.fraction as f32)
                    .text(text.clone())
                    .desired_width(ui.available_width()),
            );
            bar.widget_info(|| {
                egui::WidgetInfo::labeled(egui::Role::ProgressIndicator, true, &text)
            });
            place("progress", bar.rect);
            return;
        }
        let cancelled = matches!(self.jobs.constants(), Phase::Cancelled(_))
            || matches!(self.jobs.depth(), Phase::Cancelled(_));
        if cancelled {
            let again = ui.button("Compute again");
            place("compute-again", again.rect);
            ui.colored_label(
                widgets::ERROR,
                "Cancelled: the tables below are incomplete.",
            );
            if again.clicked() {
                self.jobs.restart();
            }
            return;
        }
        let text = match (self.jobs.constants(), self.jobs.depth()) {
            (Phase::Done(_, t1), Phase::Done(_, t2)) => {
                format!(
                    "Done in {} ({mode} mode, K = {}).",
                    seconds(t1 + t2),
                    self.settings.k0
                )
            }
            (Phase::Done(_, t1), _) => format!("Constants done in {} ({mode} mode).", seconds(t1)),
            (Phase::Failed(_), _) if self.errors.any() => {
                "Nothing computed: fix the field marked in red.".to_string()
            }
            (Phase::Failed(e), _) => format!("Nothing computed: {e}"),
            _ => String::new(),
        };
        ui.label(text);
    }

    fn toast_ui(&mut self, ctx: &egui::Context) {
        let Some((text, since)) = self.toast.clone() else {
            return;
        };
        if since.elapsed() > TOAST {
            self.toast = None;
            self.published = None;
            return;
        }
        ctx.request_repaint_after(Duration::from_millis(250));
        egui::Area::new(egui::Id::unique("toast"))
            .order(egui::Order::Foreground)
            .anchor(egui::Align2::CENTER_BOTTOM, egui::vec2(0.0, -24.0))
            .interactable(false)
            .show(ctx, |ui| {
                egui::Frame::popup(ui.style()).show(ui, |ui| {
                    ui.label(text);
                });
            });
    }
}

/// A duration for people: `0.42 s`, `12 s`, `3 min 20 s`.
pub fn seconds(d: Duration) -> String {
    let s = d.as_secs_f64();
    if s < 10.0 {
        format!("{s:.2} s")
    } else if s < 120.0 {
        format!("{s:.0} s")
    } else {
        format!("{} min {} s", (s / 60.0) as u64, (s % 60.0) as u64)
    }
}
