//! What `window.subdepth.state()` reports ([`crate::api::ShownState`]): the app publishes it
//! whenever what it shows changes (the permalink and progress are refreshed every frame).

use crate::api::{ShownState, publish};
use crate::app::CalcApp;
use crate::jobs::Phase;

impl CalcApp {
    /// What the Explain panel shows (`state().explain`), if a row is selected.
    pub fn explain_shown(&self) -> Option<crate::explain_panel::ExplainShown> {
        self.explain.shown()
    }

    /// What the Sweep tab shows (`state().sweep`).
    pub fn sweep_shown(&self) -> crate::sweep_panel::SweepShown {
        self.sweep.shown()
    }

    pub(crate) fn status_word<T>(p: &Phase<'_, T>) -> &'static str {
        match p {
            Phase::Idle => "idle",
            Phase::Running(..) => "running",
            Phase::Done(..) => "done",
            Phase::Failed(_) => "error",
            Phase::Cancelled(_) => "cancelled",
        }
    }

    /// Publishes what `window.subdepth.state()` returns, when it changed (the permalink and
    /// progress are refreshed every frame).
    pub(crate) fn publish(&mut self) {
        let rate = self.rate_shown();
        let c = self.jobs.constants();
        let d = self.jobs.depth();
        let (cs, ds) = (Self::status_word(&c), Self::status_word(&d));
        let fragment = self.fragment();
        let progress = match (&c, &d) {
            (Phase::Running(p, _), _) | (_, Phase::Running(p, _)) => Some(*p),
            _ => None,
        };
        let explain = self.explain.shown();
        let sweep = self.sweep.shown();
        let extra = serde_json::to_string(&(&explain, &sweep, &rate)).unwrap_or_default();
        let key = (fragment.clone(), cs, ds, extra);
        if self.published.as_ref() == Some(&key) && progress.is_none() {
            crate::api::publish_permalink(&fragment);
            return;
        }
        let status = match (cs, ds) {
            ("error", _) => "error",
            ("running", _) | (_, "running") => "running",
            ("cancelled", _) | (_, "cancelled") => "cancelled",
            ("idle", _) => "idle",
            _ => "done",
        };
        let mut field_errors = std::collections::BTreeMap::new();
        let e = &self.errors;
        for r in 0..self.settings.arity() {
            for (i, m) in e.rule(r).iter().enumerate() {
                if let Some(m) = m {
                    field_errors.insert(format!("a{r}[{i}]"), m.clone());
                }
            }
        }
        for (k, m) in &e.params {
            field_errors.insert(k.clone(), m.clone());
        }
        for (k, m) in [
            ("rules", &e.rules),
            ("beta", &e.beta),
            ("eps", &e.eps),
            ("K", &e.k),
        ] {
            if let Some(m) = m {
                field_errors.insert(k.into(), m.clone());
            }
        }
        let stats = &self.jobs.stats;
        publish(&ShownState {
            permalink: fragment,
            status,
            constants_status: cs,
            depth_status: ds,
            fraction: progress.map(|p| p.fraction),
            eta_ms: progress.and_then(|p| p.eta).map(|d| d.as_secs_f64() * 1e3),
            constants_took_ms: c.took().map(|t| t.as_secs_f64() * 1e3),
            depth_took_ms: d.took().map(|t| t.as_secs_f64() * 1e3),
            tab: self.settings.tab.as_str().into(),
            notice: self.toast.as_ref().map(|t| t.0.clone()),
            copied: self.last_copy.clone(),
            field_errors,
            request: self.jobs.constants_request().cloned(),
            constants: self.report().cloned(),
            depth_request: self
                .jobs
                .depth_request()
                .and_then(|r| serde_json::to_value(r).ok()),
            depth: self
                .depth_report()
                .and_then(|r| serde_json::to_value(r).ok()),
            depth_error: match d {
                Phase::Failed(e) => Some(e.to_string()),
                _ => None,
            },
            error: match c {
                Phase::Failed(e) => Some(e.to_string()),
                _ => None,
            },
            slice_ms_max: stats.max.as_secs_f64() * 1e3,
            slice_ms_p90: {
                let mut v = stats.slices.clone();
                v.sort_by(f32::total_cmp);
                v.get(v.len() * 9 / 10).copied().unwrap_or(0.0) as f64
            },
            slices: stats.slices.len(),
            depth_finish_ms_max: stats.max_finish.as_secs_f64() * 1e3,
            widgets: Default::default(),
            explain,
            sweep: Some(sweep),
            subdivision: None,
            rate,
        });
        self.published = Some(key);
    }
}
