//! The page's whole state as plain data, its permalink (the URL fragment) and the core request
//! it stands for. Nothing here computes: every number comes from `subdepth-core`.

use std::collections::BTreeMap;

use subdepth_core::Mode;
use subdepth_core::constants::{MAX_K0, Which, max_k0};
use subdepth_core::presets::{Preset, all_presets, preset};
use subdepth_core::request::{ConstantsRequest, ParamValue, SchemeSpec};
use subdepth_core::request::{DepthRequest, PolygonInput};

pub use crate::fragment::{decode, encode};

/// The preset loaded when nothing else is asked for.
pub const DEFAULT_PRESET: &str = "chaikin";

/// The largest K the page offers without asking: the walk visits `2^(K+1)` residue classes, so
/// each step of K doubles the time. The core accepts up to [`MAX_K0`].
pub const PAGE_MAX_K0: usize = MAX_K0;

/// The most refinement levels the subdivision view draws.
pub const MAX_LEVELS: usize = 8;

/// K from which the page asks before walking: `2^(K+1)` residue classes take seconds.
pub const CONFIRM_K0: usize = 17;

/// Curves (`D_k0`) or surfaces (`F_k0`, `G_k0`, their constant).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    /// Curves: Lemma 1, `D_k0`.
    #[default]
    Curve,
    /// Tensor-product surfaces: Lemma 2, `F_k0`, `G_k0`.
    Surface,
}

impl Kind {
    /// `"curve"` or `"surface"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Kind::Curve => "curve",
            Kind::Surface => "surface",
        }
    }
}

/// The result tabs of the right-hand pane (wide screens) or below the inputs (phones).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Tab {
    /// The constants table (`D_k0` or `F_k0`, `G_k0`).
    #[default]
    Constants,
    /// The depth table (Theorems 1-6).
    Depth,
    /// The plots.
    Plot,
    /// The subdivision view (refined polygons, measured).
    Subdivision,
    /// The parameter sweep (rate and depth against a scheme parameter, issue 14).
    Sweep,
}

impl Tab {
    /// Every tab, in the order shown.
    pub const ALL: [Tab; 5] = [
        Tab::Constants,
        Tab::Depth,
        Tab::Plot,
        Tab::Subdivision,
        Tab::Sweep,
    ];

    /// The permalink key value and accessible name's stem.
    pub fn as_str(self) -> &'static str {
        match self {
            Tab::Constants => "constants",
            Tab::Depth => "depth",
            Tab::Plot => "plot",
            Tab::Subdivision => "subdivision",
            Tab::Sweep => "sweep",
        }
    }

    /// The tab's title.
    pub fn title(self) -> &'static str {
        match self {
            Tab::Constants => "Constants",
            Tab::Depth => "Depth",
            Tab::Plot => "Plot",
            Tab::Subdivision => "Subdivision",
            Tab::Sweep => "Sweep",
        }
    }
}

/// Everything the user can set; the permalink encodes all of it (old links, which lack the
/// newer keys, load with their defaults).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct Settings {
    /// The preset the rules came from (`None`: typed by hand).
    pub preset: Option<String>,
    /// The rule `a0`, one expression text per field.
    pub a0: Vec<String>,
    /// The rule `a1`, one expression text per field.
    pub a1: Vec<String>,
    /// The rules `a2 … a_{m−1}` of a scheme of arity `m > 2` (empty: a binary scheme).
    pub more_rules: Vec<Vec<String>>,
    /// Parameter values as exact expression texts (`w = "3/40"`).
    pub params: BTreeMap<String, String>,
    /// Largest k0.
    pub k0: usize,
    /// Paper or sound.
    pub mode: Mode,
    /// Curves or surfaces.
    pub kind: Kind,
    /// β of Theorem 1 (curves), or β1 = β2 = β3 of Theorem 4 (surfaces), as an expression.
    pub beta: String,
    /// The ε values of the depth table, comma separated.
    pub eps: String,
    /// Dark theme (else light).
    pub dark: bool,
    /// Take β from the control polygon (curves) instead of the β field.
    pub beta_from_polygon: bool,
    /// The control polygon of the subdivision view, `(x, y)` points.
    pub polygon: Vec<[f64; 2]>,
    /// Whether the polygon is closed.
    pub closed: bool,
    /// Levels of refinement shown.
    pub levels: usize,
    /// The result tab shown.
    pub tab: Tab,
    /// Draw the other mode beside the chosen one in the depth plot.
    pub both_modes: bool,
}

/// The control polygon shown first: a pentagon.
pub fn default_polygon() -> Vec<[f64; 2]> {
    vec![[0.0, 0.0], [1.0, 0.0], [1.3, 0.8], [0.5, 1.3], [-0.2, 0.8]]
}

impl Default for Settings {
    fn default() -> Self {
        let mut s = Settings {
            preset: None,
            a0: Vec::new(),
            a1: Vec::new(),
            more_rules: Vec::new(),
            params: BTreeMap::new(),
            k0: subdepth_core::request::DEFAULT_K0,
            mode: Mode::Sound,
            kind: Kind::Curve,
            beta: "1/10".into(),
            eps: "1e-3, 1e-5, 1e-7, 1e-9, 1e-11".into(),
            dark: true,
            beta_from_polygon: false,
            polygon: default_polygon(),
            closed: true,
            levels: 4,
            tab: Tab::Constants,
            both_modes: true,
        };
        s.load_preset(preset(DEFAULT_PRESET).expect("default preset exists"));
        s
    }
}

impl Settings {
    /// Replaces the rules and parameters with those of `p` (defaults).
    pub fn load_preset(&mut self, p: &Preset) {
        self.k0 = self.k0.min(max_k0(p.arity()));
        self.preset = Some(p.name.to_string());
        self.a0 = p.a0.iter().map(|s| s.to_string()).collect();
        self.a1 = p.a1.iter().map(|s| s.to_string()).collect();
        self.more_rules = p
            .more_rules
            .iter()
            .map(|r| r.iter().map(|s| s.to_string()).collect())
            .collect();
        self.params = p
            .params
            .iter()
            .map(|q| (q.name.to_string(), q.default.to_string()))
            .collect();
    }

    /// The preset named in [`Settings::preset`], if its rules are still untouched.
    pub fn active_preset(&self) -> Option<&'static Preset> {
        let p = all_presets().find(|p| Some(p.name) == self.preset.as_deref())?;
        let same =
            |a: &[&str], b: &[String]| a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x == y);
        let rules = self.rules();
        (p.arity() == rules.len() && p.rule_texts().iter().zip(&rules).all(|(a, b)| same(a, b)))
            .then_some(p)
    }

    /// The arity `m`: the number of rules (2 for a binary scheme).
    pub fn arity(&self) -> usize {
        2 + self.more_rules.len()
    }

    /// Every rule, `[a0, a1, a2, …]`.
    pub fn rules(&self) -> Vec<&[String]> {
        let mut r = vec![self.a0.as_slice(), self.a1.as_slice()];
        r.extend(self.more_rules.iter().map(Vec::as_slice));
        r
    }

    /// The number of entries of the longest rule: what Pad with zeros extends the others to,
    /// and the mask length the walk's cost estimate counts.
    pub fn longest_rule(&self) -> usize {
        self.rules().iter().map(|r| r.len()).max().unwrap_or(1)
    }

    /// The rule `a_e` (`e < arity`), to edit.
    pub fn rule_mut(&mut self, e: usize) -> &mut Vec<String> {
        match e {
            0 => &mut self.a0,
            1 => &mut self.a1,
            _ => &mut self.more_rules[e - 2],
        }
    }

    /// Switches to arity `m` (at least 2; nothing happens if it is the current one): loads
    /// the first preset of that arity, or, without one, the `m`-ary piecewise-linear
    /// interpolating rules `a_e = ((m − e)/m, e/m)` to edit.
    pub fn set_arity(&mut self, m: usize) {
        let m = m.max(2);
        if m == self.arity() {
            return;
        }
        let first = if m == 2 {
            preset(DEFAULT_PRESET).ok()
        } else {
            all_presets().find(|p| p.arity() == m)
        };
        if let Some(p) = first {
            self.load_preset(p);
            return;
        }
        let rule = |e: usize| -> Vec<String> {
            let w = |n: usize| match n {
                0 => "0".to_string(),
                n if n == m => "1".to_string(),
                n => format!("{n}/{m}"),
            };
            vec![w(m - e), w(e)]
        };
        self.k0 = self.k0.min(max_k0(m));
        self.preset = None;
        self.params.clear();
        self.a0 = rule(0);
        self.a1 = rule(1);
        self.more_rules = (2..m).map(rule).collect();
    }

    /// The scheme as the core's request spec: a preset with parameters if the rules are the
    /// preset's, else the typed rules.
    pub fn scheme_spec(&self) -> SchemeSpec {
        let params = self
            .params
            .iter()
            .map(|(k, v)| (k.clone(), ParamValue::Text(v.clone())))
            .collect();
        match self.active_preset() {
            Some(p) => SchemeSpec {
                scheme: Some(p.name.to_string()),
                params,
                ..Default::default()
            },
            None if self.arity() == 2 => SchemeSpec {
                scheme: None,
                params,
                a0: Some(self.a0.clone()),
                a1: Some(self.a1.clone()),
                pad: false,
                ..Default::default()
            },
            None => SchemeSpec {
                scheme: None,
                params,
                rules: Some(self.rules().iter().map(|r| r.to_vec()).collect()),
                pad: false,
                ..Default::default()
            },
        }
    }

    /// The constants request for the current settings.
    pub fn constants_request(&self) -> ConstantsRequest {
        ConstantsRequest {
            scheme: self.scheme_spec(),
            k0: Some(self.k0),
            mode: Some(self.mode),
            // Only the kind the tables show: a curve's walk applies one mask per class instead
            // of three (about half the time); choosing the other kind walks again.
            which: Some(match self.kind {
                Kind::Curve => Which::Curve,
                Kind::Surface => Which::Surface,
            }),
        }
    }

    /// The ε values as typed, one text per value.
    pub fn eps_list(&self) -> Vec<String> {
        subdepth_core::expr::split_list(&self.eps)
            .into_iter()
            .map(|e| e.trim().to_string())
            .filter(|e| !e.is_empty())
            .collect()
    }

    /// The depth request (the input of `subdepth depth --json`) for `mode`.
    pub fn depth_request(&self, mode: Mode) -> DepthRequest {
        let from_polygon = self.beta_from_polygon && self.kind == Kind::Curve;
        DepthRequest {
            scheme: self.scheme_spec(),
            beta: (!from_polygon).then(|| self.beta.trim().to_string()),
            polygon: from_polygon.then(|| {
                PolygonInput::Curve(
                    self.polygon
                        .iter()
                        .map(|p| p.iter().map(|x| format!("{x}")).collect())
                        .collect(),
                )
            }),
            closed: (from_polygon && self.closed).into(),
            eps: self.eps_list(),
            k0: Some(self.k0),
            mode: Some(mode),
            surface: self.kind == Kind::Surface,
            ..Default::default()
        }
    }

    /// The permalink fragment (without `#`): `scheme=dlm3&mode=paper&K=5&…`.
    pub fn to_fragment(&self) -> String {
        let mut parts: Vec<(String, String)> = Vec::new();
        match self.active_preset() {
            Some(p) => parts.push(("scheme".into(), p.name.into())),
            None => {
                for (e, r) in self.rules().iter().enumerate() {
                    parts.push((format!("a{e}"), r.join(";")));
                }
            }
        }
        if self.arity() != 2 {
            parts.push(("arity".into(), self.arity().to_string()));
        }
        for (k, v) in &self.params {
            parts.push((format!("p.{k}"), v.clone()));
        }
        parts.push(("mode".into(), self.mode.as_str().into()));
        parts.push(("K".into(), self.k0.to_string()));
        parts.push(("kind".into(), self.kind.as_str().into()));
        parts.push(("beta".into(), self.beta.clone()));
        parts.push(("eps".into(), self.eps.clone()));
        if self.beta_from_polygon {
            parts.push(("betafrom".into(), "polygon".into()));
        }
        parts.push((
            "poly".into(),
            self.polygon
                .iter()
                .map(|p| format!("{},{}", p[0], p[1]))
                .collect::<Vec<_>>()
                .join(";"),
        ));
        parts.push(("closed".into(), if self.closed { "1" } else { "0" }.into()));
        parts.push(("levels".into(), self.levels.to_string()));
        parts.push((
            "theme".into(),
            if self.dark { "dark" } else { "light" }.into(),
        ));
        if self.tab != Tab::default() {
            parts.push(("tab".into(), self.tab.as_str().into()));
        }
        if !self.both_modes {
            parts.push(("both".into(), "0".into()));
        }
        parts
            .iter()
            .map(|(k, v)| format!("{}={}", encode(k), encode(v)))
            .collect::<Vec<_>>()
            .join("&")
    }

    /// Reads a permalink fragment (with or without `#`). Unknown keys are ignored; what is
    /// missing keeps its default. Returns the settings and the problems found, if any.
    pub fn from_fragment(fragment: &str) -> (Settings, Vec<String>) {
        let mut s = Settings::default();
        let mut problems = Vec::new();
        let pairs = crate::fragment::pairs(fragment);
        let get = |key: &str| pairs.iter().find(|(k, _)| k == key).map(|(_, v)| v.clone());
        if let Some(name) = get("scheme") {
            match preset(&name) {
                Ok(p) => s.load_preset(p),
                Err(e) => problems.push(e.to_string()),
            }
        } else if let (Some(a0), Some(a1)) = (get("a0"), get("a1")) {
            let split =
                |r: String| -> Vec<String> { r.split(';').map(|x| x.trim().to_string()).collect() };
            s.preset = None;
            s.params.clear();
            s.a0 = split(a0);
            s.a1 = split(a1);
            s.more_rules = (2..)
                .map_while(|e| get(&format!("a{e}")))
                .map(split)
                .collect();
        }
        if let Some(m) = get("arity") {
            match m.trim().parse::<usize>() {
                Ok(m) if m == s.arity() => {}
                Ok(m) => problems.push(format!(
                    "arity={m}, but the link's scheme has {} rules (a0 … a{}); using its rules",
                    s.arity(),
                    s.arity() - 1
                )),
                Err(_) => problems.push(format!("arity '{m}' is not a whole number")),
            }
        }
        for (k, v) in &pairs {
            if let Some(name) = k.strip_prefix("p.") {
                s.params.insert(name.to_string(), v.clone());
            }
        }
        if let Some(m) = get("mode") {
            match m.parse::<Mode>() {
                Ok(m) => s.mode = m,
                Err(e) => problems.push(e.to_string()),
            }
        }
        if let Some(k) = get("K") {
            match k.parse::<usize>() {
                Ok(k) if (1..=max_k0(s.arity())).contains(&k) => s.k0 = k,
                _ => problems.push(format!(
                    "K must be 1..={} for arity {} (got '{k}')",
                    max_k0(s.arity()),
                    s.arity()
                )),
            }
        }
        match get("kind").as_deref() {
            Some("surface") => s.kind = Kind::Surface,
            Some("curve") | None => {}
            Some(other) => problems.push(format!("unknown kind '{other}' (curve or surface)")),
        }
        if let Some(b) = get("beta") {
            s.beta = b;
        }
        if let Some(e) = get("eps") {
            s.eps = e;
        }
        s.beta_from_polygon = get("betafrom").as_deref() == Some("polygon");
        if let Some(p) = get("poly") {
            let pts: Option<Vec<[f64; 2]>> = p
                .split(';')
                .map(|xy| {
                    let (x, y) = xy.split_once(',')?;
                    let (x, y) = (x.trim().parse().ok()?, y.trim().parse().ok()?);
                    (f64::is_finite(x) && f64::is_finite(y)).then_some([x, y])
                })
                .collect();
            match pts {
                Some(pts) if pts.len() >= 2 && pts.len() <= 64 => s.polygon = pts,
                _ => problems.push(format!("poly must be 2 to 64 points x,y;x,y;… (got '{p}')")),
            }
        }
        if let Some(c) = get("closed") {
            s.closed = c != "0";
        }
        if let Some(l) = get("levels") {
            match l.parse::<usize>() {
                Ok(l) if l <= MAX_LEVELS => s.levels = l,
                _ => problems.push(format!("levels must be 0..={MAX_LEVELS} (got '{l}')")),
            }
        }
        if let Some(t) = get("theme") {
            s.dark = t != "light";
        }
        if let Some(t) = get("tab") {
            match Tab::ALL.iter().find(|x| x.as_str() == t) {
                Some(x) => s.tab = *x,
                None => problems.push(format!(
                    "unknown tab '{t}' (constants, depth, plot, subdivision or sweep)"
                )),
            }
        }
        if let Some(b) = get("both") {
            s.both_modes = b != "0";
        }
        (s, problems)
    }
}

#[cfg(test)]
mod tests;
