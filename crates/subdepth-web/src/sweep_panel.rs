//! The Sweep tab (issue 14): the rate `D_k0^{1/k0}` with its bracket and the depth (the page's
//! β and first ε) against a scheme parameter, computed in the background by the engine's
//! `sweep` job ([`crate::sweep_job`]; a worker of its own in the browser), drawn as the samples
//! arrive. The published parameter values and the minimiser are marked; hovering reads a
//! sample out, a click sets the parameter (and the page recomputes).

use subdepth_core::expr::{format_exact, parse_value};
use subdepth_core::presets::preset;
use subdepth_core::request::ParamValue;

use crate::app::CalcApp;
use crate::engine::{Engine, EngineRequest, JobKind, JobOutput, JobState};
use crate::plot;
use crate::sweep_chart;
use crate::sweep_job::{SweepOutput, SweepRequest};
use crate::widgets::{message_slot, place};

/// The k0 of a sweep unless the user sets another.
pub const DEFAULT_SWEEP_K0: usize = 8;

/// The sweep tab's state: the range fields, the range applied, and its own engine.
#[derive(Default)]
pub struct SweepState {
    engine: Engine,
    /// The scheme and parameter the fields were filled for.
    filled_for: Option<(Option<String>, String)>,
    /// The swept parameter.
    pub param: String,
    /// The fields as typed: from, to, step, k0.
    pub fields: [String; 4],
    /// The fields as applied (Enter or focus loss).
    pub applied: [String; 4],
    pinned: Option<String>,
    hover: Option<String>,
    /// A range from the permalink (`sweep=FROM:TO:STEP:K0`), applied when the fields are next
    /// filled for the scheme, instead of its default range.
    linked: Option<[String; 4]>,
    /// The last value a click on the chart set.
    pub set: Option<String>,
}

/// What `state().sweep` reports.
#[derive(Clone, Debug, serde::Serialize)]
pub struct SweepShown {
    /// `idle`, `running`, `done`, `error`, or `none` (no parameter to sweep).
    pub status: String,
    /// The swept parameter.
    pub param: String,
    /// The range applied, `FROM:TO:STEP`.
    pub range: String,
    /// Samples computed so far, and in all.
    pub samples: usize,
    /// The sweep's number of samples.
    pub total: usize,
    /// The parameter values of least rate, exactly.
    pub minimisers: Vec<String>,
    /// The published values in the range, exactly.
    pub published: Vec<String>,
    /// The value the last click on the chart set.
    pub set: Option<String>,
    /// The refusal or failure, if any.
    pub error: Option<String>,
}

/// Default range of a preset's parameter: dlg4's `w` over `[0, 1/8]` in steps of `1/400`;
/// otherwise the preset's documented range in 50 steps.
fn default_range(scheme: Option<&str>, param: &str) -> [String; 3] {
    if scheme == Some("dlg4") && param == "w" {
        return ["0".into(), "1/8".into(), "1/400".into()];
    }
    let spec = scheme
        .and_then(|n| preset(n).ok())
        .and_then(|p| p.params.iter().find(|q| q.name == param));
    let (from, to) = spec.map_or(("0", "1/8"), |q| q.range);
    let step = parse_value(&format!("(({to}) - ({from}))/50"));
    match (parse_value(from), parse_value(to), step) {
        (Ok(a), Ok(b), Ok(step)) if b > a => {
            [format_exact(&a), format_exact(&b), format_exact(&step)]
        }
        _ => ["0".into(), "1/8".into(), "1/400".into()],
    }
}

/// The permalink key of the sweep's range.
pub const LINK_KEY: &str = "sweep";

impl SweepState {
    /// The applied range as the permalink writes it (`FROM:TO:STEP:K0`), or `None` while it is
    /// the scheme's default (the link stays short).
    pub fn link(&self) -> Option<String> {
        let (scheme, param) = self.filled_for.as_ref()?;
        let [a, b, c] = default_range(scheme.as_deref(), param);
        let default = [a, b, c, DEFAULT_SWEEP_K0.to_string()];
        let applied: Vec<&str> = self.applied.iter().map(|s| s.trim()).collect();
        (applied != default.iter().map(String::as_str).collect::<Vec<_>>())
            .then(|| applied.join(":"))
    }

    /// Takes a range from a permalink (`FROM:TO:STEP:K0`): it fills the fields the next time
    /// they are filled for a scheme. Four parts or an error naming what is wrong.
    pub fn set_link(&mut self, text: &str) -> Result<(), String> {
        let parts: Vec<&str> = text.split(':').map(str::trim).collect();
        match parts[..] {
            [a, b, c, k] if parts.iter().all(|p| !p.is_empty()) => {
                self.linked = Some([a.into(), b.into(), c.into(), k.into()]);
                self.filled_for = None;
                Ok(())
            }
            _ => Err(format!(
                "{LINK_KEY} must be FROM:TO:STEP:K0, e.g. 0:1/8:1/400:8 (got '{text}')"
            )),
        }
    }

    /// Asks for the rate bracket of the finished constants table `report` (the same table again
    /// does nothing).
    pub fn ask_rate(&mut self, report: &subdepth_core::request::ConstantsReport) {
        self.engine
            .submit(EngineRequest::Rate(Box::new(report.clone())));
    }

    /// The rate bracket of `report`, once computed.
    pub fn rate(
        &self,
        report: &subdepth_core::request::ConstantsReport,
    ) -> Option<subdepth_core::rate::RateBracket> {
        match self.engine.request(JobKind::Rate) {
            Some(EngineRequest::Rate(r)) if r.as_ref() == report => {}
            _ => return None,
        }
        self.engine
            .state(JobKind::Rate)
            .done()?
            .constants()?
            .rate
            .clone()
    }

    /// Computes the next slice (natively) or reads the worker; true while it should repaint.
    pub fn poll(&mut self) -> bool {
        self.engine.poll()
    }

    fn output(&self) -> Option<&SweepOutput> {
        match self.engine.state(JobKind::Sweep) {
            JobState::Done(JobOutput::Sweep(o)) => Some(o),
            JobState::Running(p) => match &p.partial {
                Some(JobOutput::Sweep(o)) => Some(o),
                _ => None,
            },
            _ => None,
        }
    }

    /// What `state().sweep` reports.
    pub fn shown(&self) -> SweepShown {
        let st = self.engine.state(JobKind::Sweep);
        let out = self.output();
        let value = |i: usize| {
            out.and_then(|o| o.samples.get(i))
                .and_then(|s| s.params.get(&self.param))
                .map(|v| v.to_string())
        };
        SweepShown {
            status: match st {
                _ if self.param.is_empty() => "none",
                JobState::Idle => "idle",
                JobState::Running(_) => "running",
                JobState::Done(JobOutput::Sweep(s)) if s.error.is_some() => "error",
                JobState::Done(_) => "done",
                JobState::Failed(_) => "error",
                JobState::Cancelled(_) => "cancelled",
            }
            .into(),
            param: self.param.clone(),
            range: self.applied[..3].join(":"),
            samples: out.map_or(0, |o| o.samples.len()),
            total: out.map_or(0, |o| o.header.total),
            minimisers: out
                .map(|o| o.minimisers.iter().filter_map(|&i| value(i)).collect())
                .unwrap_or_default(),
            published: out
                .map(|o| o.published.iter().map(|p| p.value.to_string()).collect())
                .unwrap_or_default(),
            set: self.set.clone(),
            error: st
                .error()
                .map(str::to_string)
                .or_else(|| out.and_then(|o| o.error.clone())),
        }
    }
}

impl CalcApp {
    /// The request of the applied range, or why there is none.
    fn sweep_request(&self) -> Result<SweepRequest, String> {
        let s = &self.sweep;
        let k0 = s.applied[3]
            .trim()
            .parse::<usize>()
            .map_err(|_| format!("k0 must be a whole number (got '{}')", s.applied[3].trim()))?;
        let mut scheme = self.settings.scheme_spec();
        scheme.params.insert(
            s.param.clone(),
            ParamValue::Text(format!(
                "{}:{}:{}",
                s.applied[0].trim(),
                s.applied[1].trim(),
                s.applied[2].trim()
            )),
        );
        let beta = match (self.settings.beta_from_polygon, self.depth_report()) {
            (true, Some(r)) => r.beta.exact_string(),
            _ => self.settings.beta.trim().to_string(),
        };
        Ok(SweepRequest {
            scheme,
            k0: Some(k0),
            mode: Some(self.settings.mode),
            beta: Some(beta),
            eps: self.settings.eps_list().into_iter().next(),
            bracket: Some(true),
        })
    }

    /// Fills the fields for the scheme's first parameter when the scheme changes; submits the
    /// sweep while the tab shows (the same request again does nothing).
    pub(crate) fn sweep_tick(&mut self) -> bool {
        let scheme = self.settings.active_preset().map(|p| p.name.to_string());
        let param = self
            .settings
            .params
            .keys()
            .next()
            .cloned()
            .unwrap_or_default();
        let key = (scheme.clone(), param.clone());
        if self.sweep.filled_for.as_ref() != Some(&key) {
            let [a, b, c] = default_range(scheme.as_deref(), &param);
            let k0 = DEFAULT_SWEEP_K0.to_string();
            self.sweep.fields = self.sweep.linked.take().unwrap_or([a, b, c, k0]);
            self.sweep.applied = self.sweep.fields.clone();
            self.sweep.param = param;
            self.sweep.filled_for = Some(key);
            self.sweep.pinned = None;
        }
        // The bracket once the tables are done (its worker would slow theirs down).
        if self.settings.kind == crate::model::Kind::Curve
            && !self.jobs.shown_running()
            && let Some(report) = self.report()
        {
            let report = report.clone();
            self.sweep.ask_rate(&report);
        }
        if self.settings.tab == crate::model::Tab::Sweep
            && !self.sweep.param.is_empty()
            && let Ok(req) = self.sweep_request()
        {
            self.sweep.engine.submit(EngineRequest::Sweep(req));
        }
        self.sweep.poll()
    }

    pub(crate) fn sweep_ui(&mut self, ui: &mut egui::Ui) {
        let name = self
            .settings
            .active_preset()
            .map_or("The typed rules", |p| p.name);
        if self.sweep.param.is_empty() {
            let text = format!(
                "{name} has no parameter, so there is nothing to sweep. Pick dlg4 or weissman6 (tension w), or type rules with a parameter."
            );
            message_slot(ui, 3, Some((&text, false)));
            return;
        }
        let p = self.sweep.param.clone();
        ui.horizontal_wrapped(|ui| {
            let labels = [
                format!("Sweep {p} from"),
                "to".into(),
                "step".into(),
                "k0 =".into(),
            ];
            for (i, (label, id)) in labels.iter().zip(["from", "to", "step", "k0"]).enumerate() {
                let l = ui.label(label);
                let width = if i == 3 { 36.0 } else { 70.0 };
                let r = ui
                    .add(
                        egui::TextEdit::singleline(&mut self.sweep.fields[i])
                            .id(egui::Id::unique(("sweep", id)))
                            .desired_width(width),
                    )
                    .labelled_by(l.id);
                place(&format!("sweep-{id}"), r.rect);
                if r.lost_focus() {
                    self.sweep.applied[i] = self.sweep.fields[i].clone();
                }
            }
        });
        let out = self.sweep.output().cloned();
        let error = self.sweep_request().err().or_else(|| {
            let st = self.sweep.engine.state(JobKind::Sweep);
            st.error()
                .map(str::to_string)
                .or_else(|| out.as_ref().and_then(|o| o.error.clone()))
        });
        let mode = self.settings.mode.as_str();
        let note = match (
            &error,
            self.sweep.engine.state(JobKind::Sweep).progress(),
            &out,
        ) {
            (Some(e), _, _) => e.clone(),
            (None, Some(pr), _) => format!(
                "Computing in the background ({mode} mode): {:.0} % of the samples",
                pr.fraction * 100.0
            ),
            (None, None, Some(o)) => format!(
                "{} samples, each exact ({mode} mode, k0 = {}, β = {}, ε = {}: the page's β and first ε).",
                o.samples.len(),
                o.header.k0,
                o.header.beta,
                o.header.eps
            ),
            _ => String::new(),
        };
        let r = message_slot(ui, 2, Some((&note, error.is_some())));
        place("sweep-note", r.rect);
        let Some(out) = out.filter(|o| !o.samples.is_empty()) else {
            return;
        };
        self.sweep_charts(ui, &out);
    }

    fn sweep_charts(&mut self, ui: &mut egui::Ui, out: &SweepOutput) {
        let p = self.sweep.param.clone();
        let current = self
            .settings
            .params
            .get(&p)
            .and_then(|v| parse_value(v).ok())
            .map(|v| (format_exact(&v), subdepth_core::exact::to_f64(&v)));
        let charts = sweep_chart::figures(out, &p, current);
        if !charts.least.is_empty() {
            let r = message_slot(ui, 2, Some((&charts.least, false)));
            place("sweep-least", r.rect);
        }
        // The read-out of the last frame's pointer (or of the last click), above the charts.
        let readout = self.sweep.hover.clone().or(self.sweep.pinned.clone());
        let hint = "Hover for a sample's values; click (or tap) to set the parameter.";
        let r = message_slot(ui, 2, Some((readout.as_deref().unwrap_or(hint), false)));
        place("sweep-readout", r.rect);
        let xs = &charts.xs;
        let figs = [
            (charts.rate_line, "sweep-rate-chart", &charts.rate),
            (charts.depth_line, "sweep-depth-chart", &charts.depth),
        ];
        let mut hover = None;
        let mut click = None;
        let w = ui.available_width().clamp(200.0, 1000.0);
        for (line, id, fig) in figs {
            let h = (w * 0.5).clamp(200.0, 380.0);
            let (rect, resp) = ui.allocate_exact_size(egui::vec2(w, h), egui::Sense::click());
            place(id, rect);
            let drawn = plot::paint(ui.painter(), rect, fig, self.settings.dark);
            // The sample nearest to the pointer in x, on the chart's main line.
            let nearest = |pos: egui::Pos2| {
                drawn
                    .iter()
                    .filter(|(d, _)| d.series == line)
                    .min_by(|a, b| (a.1.x - pos.x).abs().total_cmp(&(b.1.x - pos.x).abs()))
                    .and_then(|(d, _)| xs.iter().position(|x| *x == d.point.0))
            };
            if let Some(pos) = resp.hover_pos() {
                hover = nearest(pos);
            }
            if resp.clicked()
                && let Some(pos) = resp.interact_pointer_pos()
            {
                click = nearest(pos);
            }
            sweep_chart::legend(ui, fig);
        }
        if let Some(i) = click
            && let Some(v) = out.samples[i].params.get(&p)
        {
            let v = v.to_string();
            self.settings.params.insert(p.clone(), v.clone());
            self.sweep.pinned = Some(sweep_chart::describe(out, &p, i));
            self.sweep.set = Some(v.clone());
            self.notify(format!("{p} = {v}: the tables recompute."));
        }
        let hover = hover.map(|i| sweep_chart::describe(out, &p, i));
        if hover != self.sweep.hover {
            self.sweep.hover = hover;
            ui.ctx().request_repaint();
        }
    }
}
